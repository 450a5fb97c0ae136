/*
 * The aero plugin through the ABI (dlopen'ed from the build's plugin folder, fakehost.h):
 *  1. constant coefficients: force and moment equal q S C exactly (to rounding), with the
 *     body rolled/pitched/yawed, a sideslipping air velocity and a moment reference point
 *     off the CG (moment transfer r x F);
 *  2. air data: alpha, beta, airspeed computed here from the air velocity in body axes;
 *     Mach and q from the plugin's own density and speed of sound, which must be the US
 *     1976 values (tests/aero/test_atmosphere.c checks those against the table);
 *  3. a coefficient table in (Mach, alpha, beta): values trilinear in the variables, so the
 *     multilinear interpolation must reproduce the function exactly at any inner point;
 *     outside the table the run is refused, with clamp the edge value is held;
 *  4. proximity increments in (dx, dr, azimuth) of another body: a 3 x 2 x 2 table whose
 *     interpolated value at one point is computed by hand below;
 *  5. damping derivatives: L = rho V S b^2 Clp p / 4 and likewise for M (chord), N;
 *  6. a table that is not a full grid, or a proximity body without a table: refused.
 * Tolerance 1e-12 relative: each value is a handful of floating-point operations away from
 * the oracle (a wrong sign, axis or reference length is an O(1) error).
 */
#include "fakehost.h"

static int failures;

static void near(const char *what, double got, double want, double relTol)
{
	double tol = relTol * fmax(1.0, fabs(want));
	int ok = fabs(got - want) <= tol;
	printf("%s %s: got %.15g want %.15g\n", ok ? "ok  " : "FAIL", what, got, want);
	if (!ok) failures++;
}

/* x_E = C x_B for 3-2-1 angles, written independently of the plugin */
static void eulerDcm(double phi, double th, double psi, double C[3][3])
{
	double cf = cos(phi), sf = sin(phi), ct = cos(th), st = sin(th), cp = cos(psi), sp = sin(psi);
	C[0][0] = ct * cp;
	C[0][1] = sf * st * cp - cf * sp;
	C[0][2] = cf * st * cp + sf * sp;
	C[1][0] = ct * sp;
	C[1][1] = sf * st * sp + cf * cp;
	C[1][2] = cf * st * sp - sf * cp;
	C[2][0] = -st;
	C[2][1] = sf * ct;
	C[2][2] = cf * ct;
}

static ssBodyState rotatedBody(double phi, double th, double psi, const double vE[3])
{
	ssBodyState b = fh_body(2000.0, 2500.0, 25000.0, 25000.0, 0.0, 0.0, 0.0);
	eulerDcm(phi, th, psi, b.dcm);
	for (int k = 0; k < 3; ++k) b.velocityE[k] = vE[k];
	/* body-axis velocity, for completeness (the plugin reads velocityE) */
	for (int i = 0; i < 3; ++i) b.velocity[i] = b.dcm[0][i] * vE[0] + b.dcm[1][i] * vE[1] + b.dcm[2][i] * vE[2];
	return b;
}

enum { CHM, CHQ, CHA, CHB, CHH, CHV, CHRHO };

static int openAero(fhConfig *f)
{
	if (fh_open(f, "aero", 1) != 0) return -1;
	fh_set_body(f, "body", 0);
	fh_set(f, "ref_area", 3.0);
	fh_set(f, "ref_length", 2.0);
	fh_set(f, "altitude", 20000.0);
	return 0;
}

static void testConstant(void)
{
	fhConfig f;
	if (openAero(&f) != 0) {
		failures++;
		return;
	}
	fh_set(&f, "ref_span", 1.5);
	fh_set(&f, "c_axial", 0.3);
	fh_set(&f, "c_side", -0.05);
	fh_set(&f, "c_normal", 0.2);
	fh_set(&f, "c_roll", 0.01);
	fh_set(&f, "c_pitch", -0.04);
	fh_set(&f, "c_yaw", 0.02);
	fh_set_vec(&f, "moment_ref", 1.2, -0.1, 0.05);
	fh_set_vec(&f, "velocity", 800.0, 0.0, -300.0); /* E moves at 800 m/s forward, climbing (E z down) */
	fh_set_vec(&f, "wind", 0.0, 20.0, 0.0);
	if (!fh_create(&f)) {
		printf("FAIL create: %s\n", f.err);
		failures++;
		return;
	}
	const double vE[3] = {5.0, -2.0, 1.0};
	ssBodyState b[2] = {rotatedBody(0.3, 0.1, -0.2, vE), fh_body(500, 50, 200, 200, 5, 0, 0)};
	ssWrench w[2];
	double ch[10];
	if (fh_eval(&f, 0.0, b, NULL, NULL, w, ch) != 0) {
		printf("FAIL evaluate\n");
		failures++;
		fh_close(&f);
		return;
	}
	/* air velocity: E's velocity + the body's - wind, into body axes with C^T */
	double vaE[3] = {800.0 + 5.0, 0.0 - 2.0 - 20.0, -300.0 + 1.0}, vaB[3];
	for (int i = 0; i < 3; ++i) vaB[i] = b[0].dcm[0][i] * vaE[0] + b[0].dcm[1][i] * vaE[1] + b[0].dcm[2][i] * vaE[2];
	double V = sqrt(vaB[0] * vaB[0] + vaB[1] * vaB[1] + vaB[2] * vaB[2]);
	near("airspeed", ch[CHV], V, 1e-13);
	near("alpha = atan2(w, u)", ch[CHA], atan2(vaB[2], vaB[0]), 1e-13);
	near("beta = asin(v / V)", ch[CHB], asin(vaB[1] / V), 1e-13);
	/* altitude: 20 km + up . (r + velocity t) with up = -z, r = 0, t = 0 */
	near("altitude", ch[CHH], 20000.0, 1e-13);
	/* US 1976 at 20 km (Table I): rho 8.8910e-2 kg/m^3, Cs 295.07 m/s, 4 digits */
	near("density (US 1976, 20 km)", ch[CHRHO], 8.8910e-2, 5e-6); /* half a unit of the 4th digit */
	double a = V / ch[CHM];
	near("speed of sound (US 1976, 20 km)", a, 295.07, 0.05 / 295.07);
	double q = 0.5 * ch[CHRHO] * V * V;
	near("q = rho V^2 / 2", ch[CHQ], q, 1e-13);
	double S = 3.0, bS = 1.5, c = 2.0;
	double F[3] = {-q * S * 0.3, q * S * -0.05, -q * S * 0.2};
	const double r[3] = {1.2, -0.1, 0.05};
	double M[3] = {q * S * bS * 0.01 + r[1] * F[2] - r[2] * F[1], q * S * c * -0.04 + r[2] * F[0] - r[0] * F[2],
	               q * S * bS * 0.02 + r[0] * F[1] - r[1] * F[0]};
	const char *fn[3] = {"Fx = -q S CA", "Fy = q S CY", "Fz = -q S CN"};
	const char *mn[3] = {"Mx = q S b Cl + (r x F)x", "My = q S c Cm + (r x F)y", "Mz = q S b Cn + (r x F)z"};
	for (int k = 0; k < 3; ++k) {
		near(fn[k], w[0].force[k], F[k], 1e-13);
		near(mn[k], w[0].moment[k], M[k], 1e-13);
		near("nothing on the other body", fabs(w[1].force[k]) + fabs(w[1].moment[k]), 0.0, 0.0);
	}
	fh_close(&f);
}

/* the trilinear function the table samples: CA = 0.2 + 0.1 M - 0.5 alpha + 0.3 beta + 0.05 M alpha,
 * the others fixed multiples of it */
static double fCA(double M, double al, double be)
{
	return 0.2 + 0.1 * M - 0.5 * al + 0.3 * be + 0.05 * M * al;
}

static void testTable(void)
{
	const double Ms[2] = {1.0, 4.0}, als[3] = {-0.2, 0.0, 0.2}, bes[2] = {-0.1, 0.1};
	double rows[12][9];
	int n = 0;
	/* rows in a scrambled order: the plugin must sort them into the grid */
	for (int ib = 1; ib >= 0; --ib)
		for (int ia = 0; ia < 3; ++ia)
			for (int im = 1; im >= 0; --im) {
				double v = fCA(Ms[im], als[ia], bes[ib]);
				double row[9] = {Ms[im], als[ia], bes[ib], v, 2 * v, 3 * v, 4 * v, 5 * v, 6 * v};
				memcpy(rows[n++], row, sizeof row);
			}
	for (int clamp = 0; clamp < 2; ++clamp) {
		fhConfig f;
		if (openAero(&f) != 0) {
			failures++;
			return;
		}
		fh_set_table(&f, "coefficients", 12, 9, &rows[0][0]);
		if (clamp) fh_set(&f, "clamp", 1.0);
		if (!fh_create(&f)) {
			printf("FAIL create: %s\n", f.err);
			failures++;
			return;
		}
		/* alpha = 0.1, beta = 0.05 from a velocity (u, v, w) with E = B, near Mach 2 */
		double V = 650.0, al = 0.1, be = 0.05;
		double vE[3] = {V * cos(al) * cos(be), V * sin(be), V * sin(al) * cos(be)};
		ssBodyState b[2] = {rotatedBody(0, 0, 0, vE), fh_body(500, 50, 200, 200, 5, 0, 0)};
		ssWrench w[2];
		double ch[10];
		int rc = fh_eval(&f, 0.0, b, NULL, NULL, w, ch);
		if (rc != 0) {
			printf("FAIL evaluate inside the table\n");
			failures++;
			fh_close(&f);
			return;
		}
		near("table: alpha", ch[CHA], al, 1e-13);
		near("table: beta", ch[CHB], be, 1e-13);
		double CA = fCA(ch[CHM], al, be), q = ch[CHQ], S = 3.0, L = 2.0;
		near("table: Fx = -q S CA(M, alpha, beta) (trilinear reproduced)", w[0].force[0], -q * S * CA, 1e-12);
		near("table: Fy = q S CY", w[0].force[1], q * S * 2 * CA, 1e-12);
		near("table: Fz = -q S CN", w[0].force[2], -q * S * 3 * CA, 1e-12);
		near("table: Mx = q S L Cl", w[0].moment[0], q * S * L * 4 * CA, 1e-12);
		near("table: My = q S L Cm", w[0].moment[1], q * S * L * 5 * CA, 1e-12);
		near("table: Mz = q S L Cn", w[0].moment[2], q * S * L * 6 * CA, 1e-12);
		/* Mach 5 (beyond 4): refused, or held at Mach 4 with clamp */
		double v5 = 5.0 * V / ch[CHM];
		double vE5[3] = {v5 * cos(al) * cos(be), v5 * sin(be), v5 * sin(al) * cos(be)};
		ssBodyState b5[2] = {rotatedBody(0, 0, 0, vE5), b[1]};
		rc = fh_eval(&f, 0.0, b5, NULL, NULL, w, ch);
		if (!clamp) {
			printf("%s Mach 5 outside [1, 4] refused (rc %d)\n", rc != 0 ? "ok  " : "FAIL", rc);
			if (rc == 0) failures++;
		} else {
			near("clamp: Fx at Mach 5 uses CA(4, alpha, beta)", w[0].force[0], -ch[CHQ] * S * fCA(4.0, al, be), 1e-12);
		}
		fh_close(&f);
	}
	/* a missing grid point: refused at create */
	fhConfig f;
	if (openAero(&f) != 0) return;
	fh_set_table(&f, "coefficients", 11, 9, &rows[0][0]);
	void *inst = fh_create(&f);
	printf("%s 11 of 12 grid points refused: %s\n", inst == NULL ? "ok  " : "FAIL", f.err);
	if (inst) failures++;
	fh_close(&f);
}

static void testProximity(void)
{
	/* dx {0, 2, 4} m, dr {1, 3} m, azimuth {0, pi/2}; dCN = value, the others 0 except dCm = -value */
	const double dxs[3] = {0, 2, 4}, drs[2] = {1, 3}, azs[2] = {0, FH_PI / 2};
	const double val[3][2][2] = {{{0.10, 0.20}, {0.30, 0.40}}, {{0.50, 0.60}, {0.70, 0.80}}, {{0.90, 1.00}, {1.10, 1.30}}};
	double rows[12][9];
	int n = 0;
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 2; ++j)
			for (int k = 0; k < 2; ++k) {
				double row[9] = {dxs[i], drs[j], azs[k], 0, 0, val[i][j][k], 0, -val[i][j][k], 0};
				memcpy(rows[n++], row, sizeof row);
			}
	fhConfig f;
	if (openAero(&f) != 0) {
		failures++;
		return;
	}
	fh_set_body(&f, "proximity_body", 1);
	fh_set_table(&f, "proximity_increments", 12, 9, &rows[0][0]);
	fh_set_vec(&f, "proximity_other_point", -0.5, 0, 0);
	fh_set(&f, "c_normal", 0.05);
	if (!fh_create(&f)) {
		printf("FAIL create: %s\n", f.err);
		failures++;
		return;
	}
	/* the other body's point at dx = 3, dr = 1.5, azimuth 30 deg in body 0's axes (E = B):
	 * its CG at (3.5, 1.5 cos 30, 1.5 sin 30) so that its point (-0.5, 0, 0) is at dx = 3 */
	const double vE[3] = {-400.0, 0.0, 0.0};
	ssBodyState b[2] = {rotatedBody(0, 0, 0, vE),
	                    fh_body(500, 50, 200, 200, 3.5, 1.5 * cos(FH_PI / 6), 1.5 * sin(FH_PI / 6))};
	ssWrench w[2];
	double ch[10];
	if (fh_eval(&f, 0.0, b, NULL, NULL, w, ch) != 0) {
		printf("FAIL evaluate\n");
		failures++;
		fh_close(&f);
		return;
	}
	near("proximity dx", ch[7], 3.0, 1e-13);
	near("proximity dr", ch[8], 1.5, 1e-13);
	near("proximity azimuth", ch[9], FH_PI / 6, 1e-13);
	/* by hand: weights dx 3 in [2, 4] -> 0.5; dr 1.5 in [1, 3] -> 0.25; az 30 in [0, 90] -> 1/3.
	 * dx = 2 plane: (1-.25)(1-1/3) .50 + (1-.25)(1/3) .60 + .25 (2/3) .70 + .25 (1/3) .80
	 *             = .25 + .15 + .116667 + .066667 = .583333
	 * dx = 4 plane: .75 (2/3) .90 + .75 (1/3) 1.00 + .25 (2/3) 1.10 + .25 (1/3) 1.30
	 *             = .45 + .25 + .183333 + .108333 = .991667
	 * dCN = (.583333 + .991667) / 2 = .7875 */
	double dCN = 0.7875, q = ch[CHQ], S = 3.0, L = 2.0;
	near("proximity: Fz = -q S (CN + dCN), dCN hand-computed 0.7875", w[0].force[2], -q * S * (0.05 + dCN), 1e-12);
	near("proximity: My = q S L dCm", w[0].moment[1], q * S * L * -dCN, 1e-12);
	/* the azimuth is periodic: the other body a hair below azimuth 0 (-1e-13 rad) is at 0 in a
	 * table over [0, 90] deg, not at 360 deg outside it; at -90 deg (= 270 deg) it is outside
	 * the table and refused */
	b[1].position[1] = 1.5;
	b[1].position[2] = -1.5e-13;
	int rc0 = fh_eval(&f, 0.0, b, NULL, NULL, w, ch);
	printf("%s azimuth -1e-13 rad inside a [0, 90] deg table (rc %d)\n", rc0 == 0 ? "ok  " : "FAIL", rc0);
	if (rc0 != 0) failures++;
	near("azimuth -1e-13 rad taken as 0", ch[9], 0.0, 1e-9);
	b[1].position[1] = 0.0;
	b[1].position[2] = -1.5;
	rc0 = fh_eval(&f, 0.0, b, NULL, NULL, w, ch);
	printf("%s azimuth -90 deg outside a [0, 90] deg table refused (rc %d)\n", rc0 != 0 ? "ok  " : "FAIL", rc0);
	if (rc0 == 0) failures++;
	/* beyond dr = 3: refused */
	b[1].position[1] = 1.5 * cos(FH_PI / 6);
	b[1].position[2] = 1.5 * sin(FH_PI / 6);
	b[1].position[1] = 4.0;
	int rc = fh_eval(&f, 0.0, b, NULL, NULL, w, ch);
	printf("%s radial offset outside [1, 3] m refused (rc %d)\n", rc != 0 ? "ok  " : "FAIL", rc);
	if (rc == 0) failures++;
	fh_close(&f);
	/* a proximity body without increments: refused */
	if (openAero(&f) != 0) return;
	fh_set_body(&f, "proximity_body", 1);
	void *inst = fh_create(&f);
	printf("%s proximity_body without proximity_increments refused: %s\n", inst == NULL ? "ok  " : "FAIL", f.err);
	if (inst) failures++;
	fh_close(&f);
}

static void testDamping(void)
{
	fhConfig f;
	if (openAero(&f) != 0) {
		failures++;
		return;
	}
	fh_set(&f, "ref_span", 1.5);
	fh_set(&f, "ref_chord", 4.0);
	fh_set(&f, "clp", -0.3);
	fh_set(&f, "cmq", -2.0);
	fh_set(&f, "cnr", -1.5);
	fh_set_vec(&f, "air_rotation", 0.0, 0.0, 0.01);
	if (!fh_create(&f)) {
		printf("FAIL create: %s\n", f.err);
		failures++;
		return;
	}
	const double vE[3] = {300.0, 0.0, 0.0};
	ssBodyState b[2] = {rotatedBody(0, 0, 0, vE), fh_body(500, 50, 200, 200, 5, 0, 0)};
	b[0].rate[0] = 0.5;
	b[0].rate[1] = -0.2;
	b[0].rate[2] = 0.1;
	ssWrench w[2];
	double ch[10];
	fh_eval(&f, 0.0, b, NULL, NULL, w, ch);
	double k = 0.25 * ch[CHRHO] * 300.0 * 3.0;
	near("damping L = rho V S b^2 Clp p / 4", w[0].moment[0], k * 1.5 * 1.5 * -0.3 * 0.5, 1e-13);
	near("damping M = rho V S c^2 Cmq q / 4", w[0].moment[1], k * 4.0 * 4.0 * -2.0 * -0.2, 1e-13);
	near("damping N on r - air rotation", w[0].moment[2], k * 1.5 * 1.5 * -1.5 * (0.1 - 0.01), 1e-13);
	near("no force from damping", fabs(w[0].force[0]) + fabs(w[0].force[1]) + fabs(w[0].force[2]), 0.0, 0.0);
	fh_close(&f);
}

int main(void)
{
	(void)fh_set_text; /* fakehost helpers this test does not need */
	(void)fh_set_copy;
	testConstant();
	testTable();
	testProximity();
	testDamping();
	return failures ? 1 : 0;
}
