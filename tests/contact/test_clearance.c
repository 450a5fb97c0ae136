/*
 * Clearance (signed minimum distance) between body geometries against analytic distances.
 *
 * Tolerances: exact primitive pairs (sphere, box, capsule, cylinder, frustum, tube through
 * its meridian search) must agree with the closed-form distance to 1e-9 m. GJK stops when
 * its upper and lower bounds are within 1e-12 m + 1e-12 |d|, so for the metre-sized shapes
 * here the expected error is ~1e-12 m; 1e-9 m leaves room for rounding in the pose
 * arithmetic without hiding a wrong feature (a wrong feature is off by >= 1e-3 m here).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "geomtest.h"

#define TOL_EXACT 1e-9

static void near(double got, double want, double tol, const char *what)
{
	int ok = fabs(got - want) <= tol;
	printf("%s %-44s got %.15g want %.15g |err| %.2e tol %.1e\n", ok ? "ok  " : "FAIL", what, got, want,
	       fabs(got - want), tol);
	assert_true(ok);
}

/* --- sphere-sphere ------------------------------------------------------------------ */
static void test_sphere_sphere(void **st)
{
	(void)st;
	ssGeomPart a = gt_part(SS_SHAPE_SPHERE, 0.5, 0, 0), b = gt_part(SS_SHAPE_SPHERE, 0.3, 0, 0);
	b.position[0] = 0.2; /* part offset in body B */
	gtScene *t = gt_scene(1, &a, 1, &b);
	assert_non_null(t);
	double e[3] = {0.3, -0.2, 0.7};
	gt_euler(e, t->dcm[1]);
	gt_set(t, 1, 1.7, 0.4, -0.2);
	/* sphere B centre: pos + dcm * (0.2, 0, 0) */
	double c[3];
	for (int k = 0; k < 3; ++k)
		c[k] = t->pos[1][k] + t->dcm[1][k][0] * 0.2;
	double dc = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
	ssClearance cl;
	near(gt_query(t, &cl), dc - 0.8, TOL_EXACT, "sphere-sphere distance");
	for (int k = 0; k < 3; ++k) {
		near(cl.pointA[k], 0.5 * c[k] / dc, TOL_EXACT, "sphere-sphere nearest point A");
		near(cl.pointB[k], c[k] - 0.3 * c[k] / dc, TOL_EXACT, "sphere-sphere nearest point B");
		near(cl.normal[k], c[k] / dc, TOL_EXACT, "sphere-sphere normal A->B");
	}
	/* overlap: depth = r1 + r2 - d exactly (MPR along the centre line) */
	gt_set(t, 1, 0.35, 0.1, 0.05);
	for (int k = 0; k < 3; ++k)
		c[k] = t->pos[1][k] + t->dcm[1][k][0] * 0.2;
	dc = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
	near(gt_query(t, &cl), dc - 0.8, TOL_EXACT, "sphere-sphere penetration (negative)");
	for (int k = 0; k < 3; ++k)
		/* the depth is minimised over directions; it is flat (quadratic) at the optimum, so
		 * the direction is resolved only to ~sqrt(1e-16) = 1e-8 rad: 1e-7 */
		near(cl.normal[k], c[k] / dc, 1e-7, "sphere-sphere penetration normal");
	gt_free(t);
}

/* --- box-box: face, edge and vertex closest features -------------------------------- */
static void test_box_box(void **st)
{
	(void)st;
	ssGeomPart a = gt_part(SS_SHAPE_BOX, 1.0, 2.0, 3.0), b = gt_part(SS_SHAPE_BOX, 0.5, 0.5, 0.5);
	gtScene *t = gt_scene(1, &a, 1, &b);
	assert_non_null(t);
	const double h = 0.25;
	/* face-face: B beside A's +x face, offset laterally inside the face */
	gt_set(t, 1, 0.5 + h + 0.1234, 0.3, -0.4);
	near(gt_query(t, NULL), 0.1234, TOL_EXACT, "box-box face-face");
	/* edge of B (rotated 45 deg about z) against A's +x face */
	double Rz[3][3], ax[3] = {0, 0, 1};
	gt_axis_angle(ax, GT_PI / 4, Rz);
	memcpy(t->dcm[1], Rz, sizeof Rz);
	gt_set(t, 1, 0.5 + h * sqrt(2.0) + 0.0567, 0.2, 0.1);
	near(gt_query(t, NULL), 0.0567, TOL_EXACT, "box-box edge-face");
	/* vertex of B (its diagonal (1,1,1) turned onto +x) against A's +x face */
	double n1[3] = {1, 1, 1}, x[3] = {1, 0, 0}, axv[3] = {n1[1] * x[2] - n1[2] * x[1], n1[2] * x[0] - n1[0] * x[2],
	                                                      n1[0] * x[1] - n1[1] * x[0]};
	double Rv[3][3];
	gt_axis_angle(axv, acos(1 / sqrt(3.0)), Rv);
	memcpy(t->dcm[1], Rv, sizeof Rv);
	gt_set(t, 1, 0.5 + h * sqrt(3.0) + 0.0321, -0.1, 0.2);
	near(gt_query(t, NULL), 0.0321, TOL_EXACT, "box-box vertex-face");
	/* vertex-vertex and edge-edge of axis-aligned boxes offset diagonally */
	gt_eye(t->dcm[1]);
	gt_set(t, 1, 0.5 + h + 0.03, 1.0 + h + 0.04, 1.5 + h + 0.12);
	near(gt_query(t, NULL), sqrt(0.03 * 0.03 + 0.04 * 0.04 + 0.12 * 0.12), TOL_EXACT, "box-box vertex-vertex");
	gt_set(t, 1, 0.5 + h + 0.03, 1.0 + h + 0.04, 0.2);
	near(gt_query(t, NULL), 0.05, TOL_EXACT, "box-box edge-edge (parallel edges)");
	/* crossed edges: B turned 45 deg about x, its edge along x crosses A's edge along z */
	double Rx[3][3], axx[3] = {1, 0, 0};
	gt_axis_angle(axx, GT_PI / 4, Rx);
	memcpy(t->dcm[1], Rx, sizeof Rx);
	gt_set(t, 1, 0.3, 1.0 + h * sqrt(2.0) + 0.07, 0.0);
	near(gt_query(t, NULL), 0.07, TOL_EXACT, "box-box edge-face (45 deg about x)");
	/* penetration: axis-aligned overlap by 0.1 along x (minimal axis), EPA exact */
	gt_eye(t->dcm[1]);
	gt_set(t, 1, 0.5 + h - 0.1, 0.2, 0.3);
	ssClearance cl;
	near(gt_query(t, &cl), -0.1, TOL_EXACT, "box-box penetration depth");
	near(cl.normal[0], 1.0, 1e-9, "box-box penetration normal x");
	gt_free(t);
}

/* --- cylinder-cylinder parallel and crossed; capsule --------------------------------- */
static void test_cylinders(void **st)
{
	(void)st;
	ssGeomPart a = gt_part(SS_SHAPE_CYLINDER, 0.3, 2.0, 0), b = gt_part(SS_SHAPE_CYLINDER, 0.2, 1.0, 0);
	gtScene *t = gt_scene(1, &a, 1, &b);
	assert_non_null(t);
	/* parallel axes 0.7 apart in a direction inside the y-z plane */
	double th = 0.4;
	gt_set(t, 1, 0.3, 0.7 * cos(th), 0.7 * sin(th));
	near(gt_query(t, NULL), 0.2, TOL_EXACT, "cylinder-cylinder parallel (side-side)");
	/* coaxial, end to end */
	gt_set(t, 1, 1.0 + 0.5 + 0.0765, 0, 0);
	near(gt_query(t, NULL), 0.0765, TOL_EXACT, "cylinder-cylinder coaxial (cap-cap)");
	/* crossed: B along y, common perpendicular along z */
	double R[3][3], ax[3] = {0, 0, 1};
	gt_axis_angle(ax, GT_PI / 2, R);
	memcpy(t->dcm[1], R, sizeof R);
	gt_set(t, 1, 0.1, 0.05, 0.3 + 0.2 + 0.0432);
	near(gt_query(t, NULL), 0.0432, TOL_EXACT, "cylinder-cylinder crossed (side-side)");
	/* crossed at 30 deg about the common perpendicular */
	double ax2[3] = {0, 0, 1};
	gt_axis_angle(ax2, GT_PI / 6, R);
	memcpy(t->dcm[1], R, sizeof R);
	gt_set(t, 1, 0.1, 0.05, 0.3 + 0.2 + 0.0211);
	near(gt_query(t, NULL), 0.0211, TOL_EXACT, "cylinder-cylinder crossed 30 deg");
	gt_free(t);

	/* capsule against a sphere off its segment's end: distance to the end point */
	ssGeomPart c = gt_part(SS_SHAPE_CAPSULE, 0.1, 1.0, 0), s = gt_part(SS_SHAPE_SPHERE, 0.2, 0, 0);
	t = gt_scene(1, &c, 1, &s);
	assert_non_null(t);
	gt_set(t, 1, 0.9, 0.3, 0.2);
	double d = sqrt(0.4 * 0.4 + 0.3 * 0.3 + 0.2 * 0.2) - 0.3;
	near(gt_query(t, NULL), d, TOL_EXACT, "capsule-sphere");
	gt_free(t);
}

/* --- frustum (nozzle) inside a tube (skirt), offset and tilted ------------------------ */

/* Largest distance from the x axis over a circle (centre c, radius rho, unit in-plane u, w):
 * dense sampling then golden-section refinement on the best sample. */
static double rimMaxRadius(const double c[3], double rho, const double u[3], const double w[3])
{
	const int N = 20000;
	double bestPhi = 0, best = -1;
	for (int i = 0; i < N; ++i) {
		double ph = 2 * GT_PI * i / N;
		double y = c[1] + rho * (u[1] * cos(ph) + w[1] * sin(ph)), z = c[2] + rho * (u[2] * cos(ph) + w[2] * sin(ph));
		double r = hypot(y, z);
		if (r > best) {
			best = r;
			bestPhi = ph;
		}
	}
	double a = bestPhi - 2 * GT_PI / N, b = bestPhi + 2 * GT_PI / N;
	for (int it = 0; it < 200; ++it) {
		double x1 = b - 0.6180339887498949 * (b - a), x2 = a + 0.6180339887498949 * (b - a);
		double r1 = hypot(c[1] + rho * (u[1] * cos(x1) + w[1] * sin(x1)), c[2] + rho * (u[2] * cos(x1) + w[2] * sin(x1)));
		double r2 = hypot(c[1] + rho * (u[1] * cos(x2) + w[1] * sin(x2)), c[2] + rho * (u[2] * cos(x2) + w[2] * sin(x2)));
		if (r1 > r2)
			b = x2;
		else
			a = x1;
		if (r1 > best)
			best = r1;
		if (r2 > best)
			best = r2;
	}
	return best;
}

/* Clearance of a frustum wholly inside the bore (axially within the tube): the inner wall is
 * the nearest feature, at ri - (max radius over the frustum), the max being on a rim since the
 * radius is convex and the frustum is the hull of its two rims. */
static double frustumBoreClearance(const gtScene *t, double r0, double r1, double len, double ri)
{
	const ssGeomPart *p = &t->parts[1][0];
	double Rp[3][3], Rw[3][3], pw[3];
	gt_euler(p->euler, Rp);
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j)
			Rw[i][j] = t->dcm[1][i][0] * Rp[0][j] + t->dcm[1][i][1] * Rp[1][j] + t->dcm[1][i][2] * Rp[2][j];
	for (int i = 0; i < 3; ++i)
		pw[i] = t->pos[1][i] + t->dcm[1][i][0] * p->position[0] + t->dcm[1][i][1] * p->position[1] +
		        t->dcm[1][i][2] * p->position[2];
	double best = 0;
	for (int e = 0; e < 2; ++e) {
		double x = e ? len / 2 : -len / 2, rho = e ? r1 : r0;
		double c[3] = {pw[0] + Rw[0][0] * x, pw[1] + Rw[1][0] * x, pw[2] + Rw[2][0] * x};
		double u[3] = {Rw[0][1], Rw[1][1], Rw[2][1]}, w[3] = {Rw[0][2], Rw[1][2], Rw[2][2]};
		double r = rimMaxRadius(c, rho, u, w);
		if (r > best)
			best = r;
	}
	return ri - best;
}

static void test_frustum_in_tube(void **st)
{
	(void)st;
	const double ri = 0.6, ro = 0.62, L = 2.0, r0 = 0.2, r1 = 0.45, len = 0.8;
	ssGeomPart skirt = gt_part(SS_SHAPE_TUBE, ri, ro, L), noz = gt_part(SS_SHAPE_FRUSTUM, r0, r1, len);
	noz.position[0] = -0.3;
	gtScene *t = gt_scene(1, &skirt, 1, &noz);
	assert_non_null(t);
	/* coaxial: ri - r1 */
	near(gt_query(t, NULL), ri - r1, TOL_EXACT, "frustum in tube, coaxial");
	/* offset laterally */
	gt_set(t, 1, 0.1, 0.05, -0.03);
	near(gt_query(t, NULL), ri - r1 - hypot(0.05, 0.03), TOL_EXACT, "frustum in tube, offset");
	/* offset and tilted (part euler and body attitude) */
	t->parts[1][0].euler[0] = 0.2;
	t->parts[1][0].euler[1] = 0.05;
	t->parts[1][0].euler[2] = 0.08;
	ssGeometry_Destroy(t->g);
	ssDiag d;
	ssDiag_Init(&d);
	t->g = ssCreateGeometry(&t->s, &d);
	ssDiag_Free(&d);
	assert_non_null(t->g);
	double eb[3] = {0.01, -0.03, 0.02};
	gt_euler(eb, t->dcm[1]);
	gt_set(t, 1, 0.15, 0.02, 0.04);
	ssClearance cl;
	double ref = frustumBoreClearance(t, r0, r1, len, ri);
	near(gt_query(t, &cl), ref, TOL_EXACT, "frustum in tube, offset and tilted");
	/* the nearest point on the tube lies on its inner wall */
	near(hypot(cl.pointA[1], cl.pointA[2]), ri, 1e-9, "nearest point on the inner wall");
	/* tilted the other way: the small rim becomes the closest feature on the other side */
	double eb2[3] = {0.0, 0.12, -0.1};
	gt_euler(eb2, t->dcm[1]);
	gt_set(t, 1, 0.0, -0.02, 0.01);
	ref = frustumBoreClearance(t, r0, r1, len, ri);
	near(gt_query(t, NULL), ref, TOL_EXACT, "frustum in tube, strong tilt");
	gt_free(t);
}

/* --- tube exterior and end: sphere outside, and on the axis beyond the open end ------- */
static void test_tube_outside(void **st)
{
	(void)st;
	const double ri = 0.6, ro = 0.62, L = 2.0, rs = 0.1;
	ssGeomPart skirt = gt_part(SS_SHAPE_TUBE, ri, ro, L), s = gt_part(SS_SHAPE_SPHERE, rs, 0, 0);
	gtScene *t = gt_scene(1, &skirt, 1, &s);
	assert_non_null(t);
	gt_set(t, 1, 0.3, 0.5, 0.7);
	near(gt_query(t, NULL), hypot(0.5, 0.7) - ro - rs, TOL_EXACT, "sphere outside tube (outer wall)");
	/* on the axis beyond the end: nearest feature is the inner rim circle */
	gt_set(t, 1, 1.0 + 0.25, 0, 0);
	near(gt_query(t, NULL), hypot(0.25, ri) - rs, TOL_EXACT, "sphere on axis beyond the end (inner rim)");
	/* beyond the end, facing the annulus: distance to the end face */
	gt_set(t, 1, 1.0 + 0.3, 0.61 * cos(1.0), 0.61 * sin(1.0));
	near(gt_query(t, NULL), 0.3 - rs, TOL_EXACT, "sphere facing the end annulus");
	gt_free(t);
}

/* --- rim circle terms constant in azimuth (issue 12): a sphere or capsule coaxial with the
 * tube beyond its end is equally far from every point of the rim circle. The 3-D lower bounds
 * of circMin droop there and pruned nothing: 4000 point GJKs (1-4 ms) and the budget warning.
 * Now a sphere is closed form and a capsule uses its meridian form (exact bounds when
 * coaxial): no search reaches its budget, few values, and the value is the closed form. */

/* distance from (u, r) to the capsule segment |u| <= h on the axis, less its radius */
static double capsuleMeridian(double u, double r, double h, double rc)
{
	double du = u < -h ? u + h : (u > h ? u - h : 0);
	return sqrt(du * du + r * r) - rc;
}

/* min over the inner rim circle (x = xe, radius ri, about the x axis) of the distance to a
 * capsule with centre c, unit axis a: dense samples and a golden section on the best one */
static double capsuleRimBrute(double xe, double ri, const double c[3], const double a[3], double h, double rc)
{
	const int N = 20000;
	double best = HUGE_VAL, tb = 0;
#define CAPF(th)                                                                                    \
	({                                                                                             \
		double p_[3] = {xe - c[0], ri * cos(th) - c[1], ri * sin(th) - c[2]};                     \
		double u_ = p_[0] * a[0] + p_[1] * a[1] + p_[2] * a[2];                                    \
		double w_[3] = {p_[0] - u_ * a[0], p_[1] - u_ * a[1], p_[2] - u_ * a[2]};                 \
		capsuleMeridian(u_, sqrt(w_[0] * w_[0] + w_[1] * w_[1] + w_[2] * w_[2]), h, rc);         \
	})
	for (int i = 0; i < N; ++i) {
		double th = 2 * GT_PI * i / N, f = CAPF(th);
		if (f < best)
			best = f, tb = th;
	}
	double lo = tb - 2 * GT_PI / N, hi = tb + 2 * GT_PI / N;
	for (int it = 0; it < 100; ++it) {
		double x1 = hi - 0.6180339887498949 * (hi - lo), x2 = lo + 0.6180339887498949 * (hi - lo);
		double f1 = CAPF(x1), f2 = CAPF(x2);
		if (f1 < f2)
			hi = x2;
		else
			lo = x1;
		best = fmin(best, fmin(f1, f2));
	}
#undef CAPF
	return best;
}

static void constantRimCase(gtScene *t, const char *what, double want, long maxRimValues)
{
	ssGeometryStats s0, s1;
	ssGeometry_Stats(t->g, &s0);
	double got = gt_query(t, NULL);
	ssGeometry_Stats(t->g, &s1);
	long values = s1.rimEvals - s0.rimEvals, capped = s1.searchCapped - s0.searchCapped;
	printf("     %-44s %ld rim values, %ld capped searches\n", what, values, capped);
	near(got, want, TOL_EXACT, what);
	assert_int_equal(capped, 0);
	assert_true(values <= maxRimValues);
}

static void test_constant_rim_term(void **st)
{
	(void)st;
	const double ri = 0.6, ro = 0.62, L = 2.0, H = 1.0, rs = 0.1;
	ssGeomPart skirt = gt_part(SS_SHAPE_TUBE, ri, ro, L), s = gt_part(SS_SHAPE_SPHERE, rs, 0, 0);
	gtScene *t = gt_scene(1, &skirt, 1, &s);
	assert_non_null(t);
	/* a sphere (its body rotated: the part's frame does not matter) on the axis and just off
	 * it beyond the end: hypot(z - H, ri - rho) - rs; no search at all */
	double e[3] = {0.3, -1.1, 2.0};
	gt_euler(e, t->dcm[1]);
	const double offs[3] = {0, 1e-9, 1e-4};
	for (int i = 0; i < 3; ++i) {
		gt_set(t, 1, H + 0.25, offs[i] * cos(0.7), offs[i] * sin(0.7));
		char what[96];
		snprintf(what, sizeof what, "sphere beyond the end, %g m off the axis", offs[i]);
		constantRimCase(t, what, hypot(0.25, ri - offs[i]) - rs, 0);
	}
	gt_free(t);
	/* a capsule (radius 0.1 m, segment 0.3 m) coaxial beyond the end, and nearly so: the
	 * seed samples settle the coaxial one (its bounds are exact); the tilted one against a dense
	 * brute force of the rim circle term (the nearest tube feature: the capsule is wholly
	 * beyond the end and inside the bore's radius) */
	const double rc = 0.1, hc = 0.15;
	ssGeomPart cap = gt_part(SS_SHAPE_CAPSULE, rc, 2 * hc, 0);
	t = gt_scene(1, &skirt, 1, &cap);
	assert_non_null(t);
	gt_set(t, 1, H + 0.5, 0, 0);
	constantRimCase(t, "capsule coaxial beyond the end", hypot(0.5 - hc, ri) - rc, 24);
	const double tilts[2] = {1e-3, 0.05};
	for (int i = 0; i < 2; ++i) {
		double e2[3] = {0.2, tilts[i], -0.5 * tilts[i]};
		gt_euler(e2, t->dcm[1]);
		gt_set(t, 1, H + 0.5, 1e-3, -2e-3);
		double a[3] = {t->dcm[1][0][0], t->dcm[1][1][0], t->dcm[1][2][0]}, c[3] = {t->pos[1][0], t->pos[1][1], t->pos[1][2]};
		char what[96];
		snprintf(what, sizeof what, "capsule beyond the end, tilt %g rad", tilts[i]);
		constantRimCase(t, what, capsuleRimBrute(H, ri, c, a, hc, rc), 200);
	}
	gt_free(t);
}

/* --- continuity through zero: a sphere moving radially out through the bore wall ------ */
static void test_continuity(void **st)
{
	(void)st;
	const double ri = 0.6, ro = 0.7, L = 2.0, rs = 0.1;
	ssGeomPart skirt = gt_part(SS_SHAPE_TUBE, ri, ro, L), s = gt_part(SS_SHAPE_SPHERE, rs, 0, 0);
	gtScene *t = gt_scene(1, &skirt, 1, &s);
	assert_non_null(t);
	const double th = 0.37, ds = 1e-4;
	double prev = 0, maxErr = 0;
	int signChanges = 0;
	for (int k = 0; k <= 1000; ++k) {
		double rc = 0.45 + k * ds; /* 0.45 .. 0.55: crosses contact at rc = ri - rs = 0.5 */
		gt_set(t, 1, 0.1, rc * cos(th), rc * sin(th));
		double v = gt_query(t, NULL);
		/* a sphere against the bore: the gap (or overshoot) is ri - rs - rc on both sides
		 * while the overshoot (here <= 5 cm) is below the wall thickness (10 cm) and the
		 * centre stays in the bore (docs/contact.md: deeper is not continuous) */
		double ref = ri - rs - rc;
		if (fabs(v - ref) > maxErr)
			maxErr = fabs(v - ref);
		if (k > 0) {
			/* a signed distance is 1-Lipschitz in a translation */
			if (!(fabs(v - prev) <= ds * (1 + 1e-9) + 1e-9))
				printf("jump at rc %.6f: %.12g -> %.12g\n", rc, prev, v);
			assert_true(fabs(v - prev) <= ds * (1 + 1e-9) + 1e-9);
			if ((v > 0) != (prev > 0))
				++signChanges;
		}
		prev = v;
	}
	/* depth side: libccd's MPR on a sphere against the flat wedge face converges to its
	 * 1e-12 tolerance; 1e-9 m as for the exact pairs */
	near(maxErr, 0, TOL_EXACT, "bore wall: signed clearance vs ri - rs - rc (max error)");
	assert_int_equal(signChanges, 1);

	/* a box sliding into a box: signed distance linear through zero */
	gt_free(t);
	ssGeomPart a = gt_part(SS_SHAPE_BOX, 1, 1, 1), b = gt_part(SS_SHAPE_BOX, 0.4, 0.4, 0.4);
	t = gt_scene(1, &a, 1, &b);
	assert_non_null(t);
	maxErr = 0;
	for (int k = 0; k <= 200; ++k) {
		double x = 0.75 - 0.1 + k * 1e-3; /* gap from -0.05 to +0.15 */
		gt_set(t, 1, x, 0.1, -0.05);
		double v = gt_query(t, NULL), ref = x - 0.7;
		if (fabs(v - ref) > maxErr)
			maxErr = fabs(v - ref);
	}
	near(maxErr, 0, TOL_EXACT, "box-box signed distance through zero (max error)");
	gt_free(t);
}

/* --- contacts: ODE manifold for native pairs, libccd point otherwise ------------------- */
static void test_contacts(void **st)
{
	(void)st;
	ssGeomPart a = gt_part(SS_SHAPE_SPHERE, 0.5, 0, 0), b = gt_part(SS_SHAPE_SPHERE, 0.3, 0, 0);
	gtScene *t = gt_scene(1, &a, 1, &b);
	assert_non_null(t);
	gt_set(t, 1, 0.6, 0.3, 0.2);
	ssClearance cl;
	ssContact c[8];
	int n = ssGeometry_Query(t->g, (const double(*)[3])t->pos, (const double(*)[3][3])t->dcm, &cl, c, 8);
	assert_int_equal(n, 1);
	double d = sqrt(0.36 + 0.09 + 0.04);
	near(c[0].depth, 0.8 - d, 1e-12, "ODE sphere-sphere contact depth");
	near(c[0].normal[0], 0.6 / d, 1e-12, "ODE contact normal from A to B (x)");
	assert_int_equal(c[0].bodyA, 0);
	assert_int_equal(c[0].bodyB, 1);
	/* separated: no contacts */
	gt_set(t, 1, 2, 0, 0);
	n = ssGeometry_Query(t->g, (const double(*)[3])t->pos, (const double(*)[3][3])t->dcm, &cl, c, 8);
	assert_int_equal(n, 0);
	gt_free(t);

	/* frustum (libccd) into a box: one contact, depth = analytic */
	ssGeomPart bx = gt_part(SS_SHAPE_BOX, 1, 1, 1), fr = gt_part(SS_SHAPE_FRUSTUM, 0.1, 0.2, 0.4);
	t = gt_scene(1, &bx, 1, &fr);
	assert_non_null(t);
	gt_set(t, 1, 0.5 + 0.2 - 0.01, 0, 0); /* small end face (x = -0.2 in the part) 1 cm inside A's +x face */
	n = ssGeometry_Query(t->g, (const double(*)[3])t->pos, (const double(*)[3][3])t->dcm, &cl, c, 8);
	assert_int_equal(n, 1);
	near(c[0].depth, 0.01, 1e-9, "libccd frustum-box contact depth");
	near(c[0].normal[0], 1.0, 1e-9, "libccd contact normal from A to B");
	near(cl.distance, -0.01, 1e-9, "clearance = -depth");
	gt_free(t);
}

/* --- tube against tube: wedge pieces of the first, conservative by the tessellation bound */
static void test_tube_tube(void **st)
{
	(void)st;
	const double ri = 0.6, ro = 0.62, r2i = 0.3, r2o = 0.5;
	ssGeomPart a = gt_part(SS_SHAPE_TUBE, ri, ro, 2.0), b = gt_part(SS_SHAPE_TUBE, r2i, r2o, 1.0);
	gtScene *t = gt_scene(1, &a, 1, &b);
	gt_set(t, 1, 0.2, 0.03, -0.04);
	double exact = ri - r2o - 0.05;
	/* bound (docs/contact.md): the first tube's pieces intrude by at most ri (1 - cos(pi/N)) */
	double bound = ri * (1 - cos(GT_PI / SS_TUBE_PIECES));
	double v = gt_query(t, NULL);
	printf("tube-tube: got %.12f exact %.12f bound %.3g\n", v, exact, bound);
	assert_true(v <= exact + 1e-9 && v >= exact - bound - 1e-9);
	gt_free(t);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_sphere_sphere), cmocka_unit_test(test_box_box),
		cmocka_unit_test(test_cylinders),     cmocka_unit_test(test_frustum_in_tube),
		cmocka_unit_test(test_tube_outside),  cmocka_unit_test(test_continuity),
		cmocka_unit_test(test_contacts),      cmocka_unit_test(test_tube_tube),
		cmocka_unit_test(test_constant_rim_term),
	};
	ssContact_InitProcess();
	return cmocka_run_group_tests(tests, NULL, NULL);
}
