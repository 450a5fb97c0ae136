/*
 * End-to-end physics of the mechanism plugins through the core: ssLoadScenario + ssSimulate
 * on scenario files written by the test, with the dopri5 integrator plugin.
 *
 * Integrator setting for every case: dopri5, rtol 1e-10, atol 1e-12. Its step control keeps
 * the local error of every state below ~rtol relative; the runs here take 1e2..1e3 steps, so
 * the global error of any state is bounded by ~N rtol <= 1e-7 relative (in practice far
 * less: errors of a stable, smooth problem do not all add up). Where a check has no
 * truncation error at all (piecewise-linear forcing, integrated exactly by any Runge-Kutta
 * method of order >= 2 between the breakpoints the host steps onto), the tolerance is set by
 * rounding only.
 *
 * Bodies (paper Table 1): lower 2000 kg, Ix 2500, Iy = Iz 25000 kg m^2 at the origin; upper
 * 500 kg, Ix 50, Iy = Iz 200 kg m^2, CG at x = +3 m. Mechanisms sit at the interface plane,
 * x = +1.5 m in the lower frame and -1.5 m in the upper frame.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plugin/registry.h"
#include "scenario/scenario.h"
#include "sim/sim.h"
#include "sstest.h"
#include "util/diag.h"

#define PI 3.14159265358979323846
#define G0 9.80665

static const double mLo = 2000, IxLo = 2500, ItLo = 25000;
static const double mUp = 500, IxUp = 50, ItUp = 200;

/* ------------------------------------------------------------------ running */

/* the in-memory history recorder of tests/common/sstest.h */
typedef sstRun History;


/** Column index of a name without its unit ("upper.q"), or fails the test. */
static int col(const History *h, const char *name)
{
	size_t l = strlen(name);
	for (int i = 0; i < h->cols; ++i)
		if (strncmp(h->names[i], name, l) == 0 && h->names[i][l] == '[')
			return i;
	fail_msg("history has no column %s", name);
	return -1;
}

static double at(const History *h, int row, int c) { return h->data[(size_t)row * (size_t)h->cols + (size_t)c]; }

/* The scenario text: a common head (bodies) and the test's mechanism block. */
#define K_HEAD \
	"name: %s\n" \
	"time: {end: %.17g, output_step: %.17g}\n" \
	"integrator: {plugin: dopri5, rtol: 1e-10, atol: 1e-12}\n" \
	"bodies:\n" \
	"  - name: lower\n" \
	"    mass: 2000\n" \
	"    inertia: {Ix: 2500, Iy: 25000, Iz: 25000, Ixy: 0, Ixz: 0, Iyz: 0}\n" \
	"    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [%.17g, 0, 0]}\n" \
	"  - name: upper\n" \
	"    mass: 500\n" \
	"    inertia: {Ix: 50, Iy: 200, Iz: 200, Ixy: 0, Ixz: 0, Iyz: 0}\n" \
	"    initial: {position: [3, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [%.17g, 0, 0]}\n" \
	"relative: [lower, upper]\n"

typedef struct Run {
	ssRunOutcome out;
	History h;
	ssScenario *s;
	ssRegistry *reg;
} Run;

/** Writes and runs a scenario; returns 0, or 77 when the core cannot run it (skip). */
static int run_case(Run *r, const char *name, double tEnd, double dtOut, double spin, const char *mech)
{
	memset(r, 0, sizeof *r);
	char path[512];
	snprintf(path, sizeof path, "e2e_%s.yaml", name);
	FILE *f = fopen(path, "w");
	assert_non_null(f);
	fprintf(f, K_HEAD, name, tEnd, dtOut, spin, spin);
	fputs(mech, f);
	fclose(f);
	r->reg = ssCreateRegistry(0);
	ssRegistry_AddFolder(r->reg, SS_PLUGIN_DIR);
	ssDiag diag;
	ssDiag_Init(&diag);
	if (!ssRegistry_Find(r->reg, "dopri5", &diag)) {
		fprintf(stderr, "dopri5 not built: skipping\n");
		ssDiag_Free(&diag);
		return 77;
	}
	r->s = ssLoadScenario(path, r->reg, &diag);
	if (!r->s) {
		ssDiag_Print(&diag, stderr);
		ssDiag_Free(&diag);
		fail_msg("scenario %s does not load", path);
	}
	ssRunOptions opt = ssDefaultRunOptions();
	opt.quiet = 1;
	ssRecorder rec = {&r->h, sst_header, sst_row, 0, 0, 0};
	int rc = ssSimulate(r->s, &opt, &rec, &r->out, &diag);
	if (rc != 0 || r->out.status != SS_RUN_OK) {
		ssDiag_Print(&diag, stderr);
		fail_msg("run %s failed: %s", name, r->out.message);
	}
	ssDiag_Free(&diag);
	assert_true(r->h.rows > 2);
	return 0;
}

static void run_free(Run *r)
{
	sst_free(&r->h);
	if (r->s)
		ssScenario_Destroy(r->s);
	if (r->reg)
		ssRegistry_Destroy(r->reg);
}

/* ------------------------------------------------------------------ momentum */

static void euler_dcm(double phi, double th, double psi, double R[3][3])
{
	double cf = cos(phi), sf = sin(phi), ct = cos(th), st = sin(th), cp = cos(psi), sp = sin(psi);
	R[0][0] = ct * cp, R[0][1] = sf * st * cp - cf * sp, R[0][2] = cf * st * cp + sf * sp;
	R[1][0] = ct * sp, R[1][1] = sf * st * sp + cf * cp, R[1][2] = cf * st * sp - sf * cp;
	R[2][0] = -st, R[2][1] = sf * ct, R[2][2] = cf * ct;
}

/* Total linear momentum P and angular momentum H about E's origin at history row i, plus
 * the scales the errors are relative to: S_P = sum m |v| and S_H = sum (|r| |m v| + |I w|).
 * S_H bounds each term's magnitude, so a relative error e in the states gives an error of
 * at most ~2 e S_H in H (even where r x m v itself vanishes, as for motion along the axis). */
static void momentum(const History *h, int i, double P[3], double H[3], double *SP, double *SH)
{
	static const char *names[2] = {"lower", "upper"};
	const double m[2] = {mLo, mUp}, Ix[2] = {IxLo, IxUp}, It[2] = {ItLo, ItUp};
	memset(P, 0, 3 * sizeof *P);
	memset(H, 0, 3 * sizeof *H);
	*SP = *SH = 0;
	for (int b = 0; b < 2; ++b) {
		char nm[64];
		double s[12];
		static const char *q[12] = {"x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"};
		for (int k = 0; k < 12; ++k) {
			snprintf(nm, sizeof nm, "%s.%s", names[b], q[k]);
			s[k] = at(h, i, col(h, nm));
		}
		double R[3][3], vE[3], hB[3], hE[3];
		euler_dcm(s[3], s[4], s[5], R);
		hB[0] = Ix[b] * s[9], hB[1] = It[b] * s[10], hB[2] = It[b] * s[11];
		for (int k = 0; k < 3; ++k) {
			vE[k] = R[k][0] * s[6] + R[k][1] * s[7] + R[k][2] * s[8];
			hE[k] = R[k][0] * hB[0] + R[k][1] * hB[1] + R[k][2] * hB[2];
		}
		double rxv[3] = {m[b] * (s[1] * vE[2] - s[2] * vE[1]), m[b] * (s[2] * vE[0] - s[0] * vE[2]),
		                 m[b] * (s[0] * vE[1] - s[1] * vE[0])};
		for (int k = 0; k < 3; ++k) {
			P[k] += m[b] * vE[k];
			H[k] += rxv[k] + hE[k];
		}
		*SP += m[b] * sqrt(vE[0] * vE[0] + vE[1] * vE[1] + vE[2] * vE[2]);
		*SH += sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]) * m[b] *
		           sqrt(vE[0] * vE[0] + vE[1] * vE[1] + vE[2] * vE[2]) +
		       sqrt(hE[0] * hE[0] + hE[1] * hE[1] + hE[2] * hE[2]);
	}
}

/* Momentum conservation over the whole history. The bodies start at rest translationally,
 * so P must stay 0 and H at its initial value. Tolerance 1e-7 of the scale: every term is a
 * product of states each carrying a global error <= ~1e-7 relative (see the top). */
static void check_momentum(const History *h)
{
	double P0[3], H0[3], SP, SH;
	momentum(h, 0, P0, H0, &SP, &SH);
	double maxP = 0, maxH = 0, scaleP = 0, scaleH = SH;
	for (int i = 0; i < h->rows; ++i) {
		double P[3], H[3];
		momentum(h, i, P, H, &SP, &SH);
		if (SP > scaleP)
			scaleP = SP;
		if (SH > scaleH)
			scaleH = SH;
		for (int k = 0; k < 3; ++k) {
			maxP = fmax(maxP, fabs(P[k] - P0[k]));
			maxH = fmax(maxH, fabs(H[k] - H0[k]));
		}
	}
	printf("    momentum drift: |dP| %.3e of %.3e N s, |dH| %.3e of %.3e N m s\n", maxP, scaleP, maxH, scaleH);
	assert_true(scaleP > 0);
	if (maxP > 1e-7 * scaleP)
		fail_msg("linear momentum drift %.3e > 1e-7 x %.3e", maxP, scaleP);
	if (maxH > 1e-7 * scaleH)
		fail_msg("angular momentum drift %.3e > 1e-7 x %.3e", maxH, scaleH);
}

/* ------------------------------------------------------------------ springs */

/* Four unequal springs ON the line through both CGs (radius 0): no moment at all; energy
 * 0.5 mu v^2 = sum 0.5 k_i s_i^2 gives the final relative velocity. Both bodies spin at
 * p = 6 pi rad/s as in the paper (it must not matter). */
static void test_spring_cg_line(void **state)
{
	(void)state;
	const double k[4] = {2.0e4, 2.5e4, 3.0e4, 1.5e4}, s0[4] = {0.05, 0.04, 0.05, 0.03};
	const char *mech = "mechanisms:\n"
	                   "  - plugin: spring\n"
	                   "    name: springs\n"
	                   "    count: 4\n"
	                   "    body_a: lower\n"
	                   "    body_b: upper\n"
	                   "    stiffness: [2.0e4, 2.5e4, 3.0e4, 1.5e4]\n"
	                   "    stroke: [0.05, 0.04, 0.05, 0.03]\n"
	                   "    radius: 0\n"
	                   "    x_a: 1.5\n"
	                   "    x_b: -1.5\n";
	Run r;
	if (run_case(&r, "spring_cg_line", 0.4, 1e-3, 6 * PI, mech) == 77)
		skip();
	double mu = mLo * mUp / (mLo + mUp), E = 0;
	for (int i = 0; i < 4; ++i)
		E += k[i] * s0[i] * s0[i];
	double want = sqrt(E / mu);
	double got = r.out.final[1].velocity[0] - r.out.final[0].velocity[0];
	printf("    relative velocity %.15g m/s, energy predicts %.15g (rel %.2e); core's axial %.15g\n", got, want,
	       (got - want) / want, r.out.finalAxialVelocity);
	/* 1e-7: global error bound of a state at rtol 1e-10 (top of file) */
	assert_true(fabs(got - want) <= 1e-7 * want);
	assert_true(fabs(r.out.finalAxialVelocity - want) <= 1e-7 * want);
	/* every spring ran out its stroke: its force channel ends at 0 */
	int last = r.h.rows - 1;
	for (int i = 0; i < 4; ++i) {
		char nm[32];
		snprintf(nm, sizeof nm, "springs.force_%d", i);
		assert_true(at(&r.h, last, col(&r.h, nm)) == 0.0);
		snprintf(nm, sizeof nm, "springs.extension_%d", i);
		assert_true(at(&r.h, last, col(&r.h, nm)) > s0[i]);
	}
	/* no moment: no tip-off (exactly zero lateral forcing; 1e-12 rad/s covers rounding) */
	assert_true(r.out.maxTipoff[0] < 1e-12 && r.out.maxTipoff[1] < 1e-12);
	check_momentum(&r.h);
	run_free(&r);
}

/* Four equal springs at 90 degrees, radius 0.5 m: symmetric, so the same energy result and
 * no tip-off, with the paper's spin. */
static void test_spring_symmetric(void **state)
{
	(void)state;
	const char *mech = "mechanisms:\n"
	                   "  - plugin: spring\n"
	                   "    name: springs\n"
	                   "    count: 4\n"
	                   "    body_a: lower\n"
	                   "    body_b: upper\n"
	                   "    stiffness: 22500\n"
	                   "    stroke: 0.05\n"
	                   "    radius: 0.5\n"
	                   "    azimuth: 0.7853981633974483\n"
	                   "    x_a: 1.5\n"
	                   "    x_b: -1.5\n";
	Run r;
	if (run_case(&r, "spring_symmetric", 0.3, 1e-3, 6 * PI, mech) == 77)
		skip();
	double mu = mLo * mUp / (mLo + mUp), want = sqrt(4 * 22500 * 0.05 * 0.05 / mu); /* 0.75 m/s */
	double got = r.out.final[1].velocity[0] - r.out.final[0].velocity[0];
	printf("    relative velocity %.15g m/s, energy predicts %.15g (rel %.2e), max tip-off %.2e %.2e rad/s\n", got,
	       want, (got - want) / want, r.out.maxTipoff[0], r.out.maxTipoff[1]);
	assert_true(fabs(got - want) <= 1e-7 * want);
	/* the four moments cancel to rounding (sum of d cos(az_i) ~ 1e-16 d): the tip-off the
	 * integration can produce is ~1e-16 x d F T / I ~ 1e-15 rad/s; 1e-10 also allows the
	 * error-driven wobble of the spinning states at rtol 1e-10 */
	assert_true(r.out.maxTipoff[0] < 1e-10 && r.out.maxTipoff[1] < 1e-10);
	check_momentum(&r.h);
	run_free(&r);
}

/* Unequal springs at radius d: the tip-off they cause. Small-angle estimate (bodies
 * translate only, all springs extend together): mu s'' = K (s0 - s), K = sum k_i, so spring
 * i delivers J_i = k_i s0 sqrt(mu / K) over the quarter period T = (pi/2) sqrt(mu/K), and
 *     delta omega_b = I_b^-1 sum r_bi x (J_i x_hat),  delta omega_a = -I_a^-1 sum r_ai x (J_i x_hat).
 * What the estimate neglects: the RELATIVE rotation theta of the two bodies during the
 * stroke changes each spring's extension by ~ d theta, and so the force difference that
 * drives the rotation; relative to it this is
 *     eps = d theta / (s0 dk/k) ~ d^2 k T^2 / 2 (1/I_a + 1/I_b) = pi^2 d^2 mu / 32 (1/I_a + 1/I_b)
 * (independent of k). The springs are shared, so the same eps applies to both bodies' rates.
 * With d = 0.1 m it is 6.2e-3 (the upper stage's I = 200 dominates). Tolerance: 3 eps
 * relative (the neglected term, with a factor 3 for the cruder parts of the order
 * estimate), i.e. 1.9 % for both bodies. No spin here: spin
 * would turn the tip-off into precession and the estimate is for the rates right after the
 * stroke. */
static void test_spring_tipoff(void **state)
{
	(void)state;
	const double k0 = 22500, s0 = 0.05, d = 0.1, xa = 1.5, xb = -1.5;
	const double fac[4] = {1.05, 1.03, 0.95, 1.0}; /* azimuths 0, 90, 180, 270 deg */
	char mech[1024];
	snprintf(mech, sizeof mech,
	         "mechanisms:\n"
	         "  - plugin: spring\n"
	         "    name: springs\n"
	         "    count: 4\n"
	         "    body_a: lower\n"
	         "    body_b: upper\n"
	         "    stiffness: [%.17g, %.17g, %.17g, %.17g]\n"
	         "    stroke: %g\n"
	         "    radius: %g\n"
	         "    azimuth: 0\n"
	         "    x_a: %g\n"
	         "    x_b: %g\n",
	         k0 * fac[0], k0 * fac[1], k0 * fac[2], k0 * fac[3], s0, d, xa, xb);
	Run r;
	if (run_case(&r, "spring_tipoff", 0.25, 1e-3, 0.0, mech) == 77)
		skip();
	double mu = mLo * mUp / (mLo + mUp), K = 0;
	for (int i = 0; i < 4; ++i)
		K += k0 * fac[i];
	double Mb[3] = {0, 0, 0}, Ma[3] = {0, 0, 0};
	for (int i = 0; i < 4; ++i) {
		double az = i * PI / 2, J = k0 * fac[i] * s0 * sqrt(mu / K);
		double ry = d * cos(az), rz = d * sin(az);
		/* r x (J, 0, 0) = (0, rz J, -ry J); on a the force is -J */
		Mb[1] += rz * J, Mb[2] -= ry * J;
		Ma[1] -= rz * J, Ma[2] += ry * J;
	}
	double wb[2] = {Mb[1] / ItUp, Mb[2] / ItUp}, wa[2] = {Ma[1] / ItLo, Ma[2] / ItLo};
	double epsU = PI * PI * d * d * mu / 32 * (1 / ItUp + 1 / ItLo), epsL = epsU;
	const double *gb = &r.out.final[1].rate[1], *ga = &r.out.final[0].rate[1];
	for (int k = 0; k < 2; ++k) {
		printf("    upper %c: %.6e rad/s, estimate %.6e (rel %.2e, bound %.2e); lower %.6e vs %.6e (rel %.2e, bound "
		       "%.2e)\n",
		       "qr"[k], gb[k], wb[k], (gb[k] - wb[k]) / wb[k], 3 * epsU, ga[k], wa[k], (ga[k] - wa[k]) / wa[k],
		       3 * epsL);
		assert_true(fabs(gb[k] - wb[k]) <= 3 * epsU * fabs(wb[k]));
		assert_true(fabs(ga[k] - wa[k]) <= 3 * epsL * fabs(wa[k]));
	}
	/* Roll: the springs act along a's x axis, so in b's frame they have lateral parts only
	 * through the relative tilt theta <= |delta omega_b| T; the roll moment they can make is
	 * at most theta d sum F, so |p_b| <= theta d sum J_i / Ix_b (2.3e-4 rad/s here). A moment
	 * bug (a wrong cross product) would give ~ d sum J / Ix = 0.6 rad/s. */
	double sumJ = 0;
	for (int i = 0; i < 4; ++i)
		sumJ += k0 * fac[i] * s0 * sqrt(mu / K);
	double T = PI / 2 * sqrt(mu / K), theta = hypot(wb[0], wb[1]) * T;
	printf("    roll rates: upper %.3e lower %.3e rad/s (bound %.2e)\n", r.out.final[1].rate[0], r.out.final[0].rate[0],
	       theta * d * sumJ / IxUp);
	assert_true(fabs(r.out.final[1].rate[0]) <= theta * d * sumJ / IxUp);
	assert_true(fabs(r.out.final[0].rate[0]) <= theta * d * sumJ / IxLo);
	check_momentum(&r.h);
	run_free(&r);
}

/* ------------------------------------------------------------------ rockets */

/* A rocket through the CG of the upper stage: delta v = I / m. The thrust is piecewise
 * linear between the breakpoints the host steps onto, and with zero rates u' = F(t)/m has no
 * other term: any Runge-Kutta method of order >= 2 integrates it exactly. Tolerance 1e-10
 * relative: rounding only (~1e-16 per step over < 1e3 steps), far below any profile or
 * breakpoint error (a missed kink costs ~1e-3). */
static void test_rocket_cg(void **state)
{
	(void)state;
	const char *mech = "mechanisms:\n"
	                   "  - plugin: solid_rocket\n"
	                   "    name: ullage\n"
	                   "    preset: ullage\n"
	                   "    body: upper\n"
	                   "    impulse: 500\n"
	                   "    t0: 0.01\n"
	                   "    t1: 0.02\n"
	                   "    t2: 0.2\n"
	                   "    t3: 0.22\n"
	                   "    alpha: 0.3\n";
	Run r;
	if (run_case(&r, "rocket_cg", 0.3, 1e-3, 0.0, mech) == 77)
		skip();
	double want = 500.0 / mUp, got = r.out.final[1].velocity[0];
	printf("    delta v %.15g m/s, I/m %.15g (rel %.2e)\n", got, want, (got - want) / want);
	assert_true(fabs(got - want) <= 1e-10 * want);
	assert_true(fabs(r.out.final[0].velocity[0]) == 0.0);
	run_free(&r);
}

/* An offset rocket: upper stage, radius 0.5 m at azimuth 0, thrust along +x. Its moment is
 * about body z only, M_z = -d T(t); with Iy = Iz and rotation about z only, omega x I omega =
 * 0, so r' = M_z / Iz exactly and delta r = -d I / Iz (= -1.25 rad/s). Same exactness
 * argument and tolerance as above. */
static void test_rocket_offset(void **state)
{
	(void)state;
	const char *mech = "mechanisms:\n"
	                   "  - plugin: solid_rocket\n"
	                   "    name: rocket\n"
	                   "    body: upper\n"
	                   "    impulse: 500\n"
	                   "    t0: 0.01\n"
	                   "    t1: 0.02\n"
	                   "    t2: 0.2\n"
	                   "    t3: 0.22\n"
	                   "    alpha: 0.3\n"
	                   "    station: -1.0\n"
	                   "    radius: 0.5\n"
	                   "    azimuth: 0\n";
	Run r;
	if (run_case(&r, "rocket_offset", 0.3, 1e-3, 0.0, mech) == 77)
		skip();
	double want = -0.5 * 500.0 / ItUp, got = r.out.final[1].rate[2];
	printf("    delta r %.15g rad/s, I^-1 int r x F %.15g (rel %.2e)\n", got, want, (got - want) / want);
	assert_true(fabs(got - want) <= 1e-10 * fabs(want));
	assert_true(fabs(r.out.final[1].rate[0]) < 1e-13 && fabs(r.out.final[1].rate[1]) < 1e-13);
	run_free(&r);
}

/* ------------------------------------------------------------------ bolts */

#define K_BOLTS "mechanisms:\n" \
                            "  - plugin: pyro_bolt\n" \
                            "    name: bolts\n" \
                            "    count: 6\n" \
                            "    body_a: lower\n" \
                            "    body_b: upper\n" \
                            "    impulse: 100\n" \
                            "    t0: 0.001\n" \
                            "    delay: %s\n" \
                            "    rise: 1.0e-4\n" \
                            "    duration: 4.0e-4\n" \
                            "    radius: 0.6\n" \
                            "    azimuth: 0.1\n" \
                            "    x_a: 1.5\n" \
                            "    x_b: -1.5\n"

/* Six equal bolts at 60 degrees fired together: their moments cancel. Tip-off < 1e-12 rad/s:
 * the residual moment is rounding, ~1e-16 x d x sum F, giving ~1e-16 x 0.6 x 600 / 200 ~
 * 2e-16 rad/s. Relative velocity: 6 I / mu exactly (piecewise-linear forcing, as above). */
static void test_bolts_symmetric(void **state)
{
	(void)state;
	char mech[1024];
	snprintf(mech, sizeof mech, K_BOLTS, "0");
	Run r;
	if (run_case(&r, "bolts_symmetric", 0.004, 1e-4, 0.0, mech) == 77)
		skip();
	printf("    max tip-off lower %.3e upper %.3e rad/s\n", r.out.maxTipoff[0], r.out.maxTipoff[1]);
	assert_true(r.out.maxTipoff[0] < 1e-12 && r.out.maxTipoff[1] < 1e-12);
	double mu = mLo * mUp / (mLo + mUp), want = 600.0 / mu;
	double got = r.out.final[1].velocity[0] - r.out.final[0].velocity[0];
	assert_true(fabs(got - want) <= 1e-10 * want);
	check_momentum(&r.h);
	run_free(&r);
}

/* Bolt 5 late by 1 ms. Between the pulses (bolts 0-4 over 1.0-1.4 ms, bolt 5 over
 * 2.0-2.4 ms) each body carries the angular impulse of the five bolts, which is minus bolt
 * 5's: delta omega_b = -I_b^-1 r_b5 x (I x_hat), delta omega_a = +I_a^-1 r_a5 x (I x_hat),
 * magnitude d I / I_t = 0.3 rad/s for the upper stage.
 * Neglected: the force line is body a's (the bolt sits on a), so it follows a's rotation:
 * (1) its tilt theta_a gives the force on b a lateral part theta_a F with the axial lever
 * arm |x_b| from b's CG; (2) a's rotation moves the line's lateral position by |x_a|
 * theta_a. Relative to the moment arm d this is at most (|x_a| + |x_b|) / d * theta_a with
 * theta_a <= delta omega_a * duration = 1.95e-3 x 4e-4: 3.9e-6 for the upper stage (for a
 * itself the force stays on its own x axis and point: exact). b's own rotation leaves the
 * moment unchanged to first order (r and F rotate together, the axis is along M), second
 * order is (0.3 x 4e-4)^2 ~ 1e-8, the rtol 1e-10 global error smaller still. Tolerance:
 * 3 x 3.9e-6 = 1.2e-5 relative for the upper stage; 1e-8 for the lower (integration
 * error only). After bolt 5 fires, the angular impulses cancel again up to the same
 * first-order terms: the remaining tip-off must be below 1e-3 of the mid-phase rate. */
static void test_bolt_late(void **state)
{
	(void)state;
	char mech[1024];
	snprintf(mech, sizeof mech, K_BOLTS, "[0, 0, 0, 0, 0, 0.001]");
	Run r;
	if (run_case(&r, "bolt_late", 0.004, 1e-4, 0.0, mech) == 77)
		skip();
	int row = -1, ct = col(&r.h, "time");
	for (int i = 0; i < r.h.rows; ++i)
		if (fabs(at(&r.h, i, ct) - 1.7e-3) < 1e-9)
			row = i;
	assert_true(row >= 0);
	double az5 = 0.1 + 5 * PI / 3, d = 0.6, J = 100;
	double ry = d * cos(az5), rz = d * sin(az5);
	double wb[2] = {-rz * J / ItUp, ry * J / ItUp}, wa[2] = {rz * J / ItLo, -ry * J / ItLo};
	double gb[2] = {at(&r.h, row, col(&r.h, "upper.q")), at(&r.h, row, col(&r.h, "upper.r"))};
	double ga[2] = {at(&r.h, row, col(&r.h, "lower.q")), at(&r.h, row, col(&r.h, "lower.r"))};
	double nb = hypot(wb[0], wb[1]), na = hypot(wa[0], wa[1]);
	for (int k = 0; k < 2; ++k) {
		printf("    t = 1.7 ms: upper %c %.10e (pred %.10e), lower %.10e (pred %.10e)\n", "qr"[k], gb[k], wb[k], ga[k],
		       wa[k]);
		assert_true(fabs(gb[k] - wb[k]) <= 1.2e-5 * nb);
		assert_true(fabs(ga[k] - wa[k]) <= 1e-8 * na);
	}
	double finU = hypot(r.out.final[1].rate[1], r.out.final[1].rate[2]);
	double finL = hypot(r.out.final[0].rate[1], r.out.final[0].rate[2]);
	printf("    final tip-off upper %.3e lower %.3e rad/s (mid-phase %.3e %.3e)\n", finU, finL, nb, na);
	assert_true(finU < 1e-3 * nb && finL < 1e-3 * na);
	check_momentum(&r.h);
	run_free(&r);
}

/* ------------------------------------------------------------------ residual thrust */

/* Tail-off with mass flow on the lower stage: F = F0 exp(-t/tau), mdot = F/(isp g0). With
 * the thrust along x through the CG, u' = F/m(t) and m' = -F/(isp g0), so
 *     u(t) = isp g0 ln(m0 / m(t))  (the rocket equation), m(t) = m0 - F0 tau (1 - e^-t/tau)/(isp g0).
 * The forcing is smooth after t0 = 0: tolerance 1e-7 relative (global error bound at rtol
 * 1e-10, top of file). */
static void test_residual_rocket_equation(void **state)
{
	(void)state;
	const double F0 = 20000, tau = 0.2, isp = 100;
	const char *mech = "forces:\n"
	                   "  - plugin: residual_thrust\n"
	                   "    name: tailoff\n"
	                   "    body: lower\n"
	                   "    f0: 20000\n"
	                   "    t0: 0\n"
	                   "    tau: 0.2\n"
	                   "    isp: 100\n";
	Run r;
	if (run_case(&r, "residual", 1.0, 1e-2, 0.0, mech) == 77)
		skip();
	int ct = col(&r.h, "time"), cm = col(&r.h, "lower.mass"), cu = col(&r.h, "lower.u");
	double maxErrU = 0, maxErrM = 0;
	for (int i = 0; i < r.h.rows; ++i) {
		double t = at(&r.h, i, ct);
		double m = mLo - F0 * tau * -expm1(-t / tau) / (isp * G0);
		double u = isp * G0 * log(mLo / m);
		maxErrM = fmax(maxErrM, fabs(at(&r.h, i, cm) - m));
		maxErrU = fmax(maxErrU, fabs(at(&r.h, i, cu) - u));
	}
	double uEnd = isp * G0 * log(mLo / (mLo - F0 * tau * -expm1(-1.0 / tau) / (isp * G0)));
	printf("    rocket equation: max |du| %.3e of %.6f m/s, max |dm| %.3e kg\n", maxErrU, uEnd, maxErrM);
	assert_true(maxErrU <= 1e-7 * uEnd);
	/* the mass is the plugin's closed form, evaluated by the host: rounding only */
	assert_true(maxErrM <= 1e-12 * mLo);
	run_free(&r);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_spring_cg_line), cmocka_unit_test(test_spring_symmetric),
		cmocka_unit_test(test_spring_tipoff),  cmocka_unit_test(test_rocket_cg),
		cmocka_unit_test(test_rocket_offset),  cmocka_unit_test(test_bolts_symmetric),
		cmocka_unit_test(test_bolt_late),      cmocka_unit_test(test_residual_rocket_equation),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
