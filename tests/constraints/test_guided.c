/*
 * guide_pin end to end (ssLoadScenario + ssSimulate in-process, history kept in doubles):
 *
 *  1. lateral: Table 1 stages spinning at 6 pi rad/s, an axial push pair and a lateral load
 *     with a moment on the upper stage (test plugin ctest_load). While the pin engages, the
 *     upper pin point stays on the lower stage's pin axis and the relative rotation stays zero
 *     (1e-9 m, 1e-9 rad, computed from the body states, independently of the plugin); linear
 *     momentum follows the external impulse; after the release the bodies separate laterally.
 *  2. release: a known axial push F on each body through the CGs and equal and opposite
 *     couples (held by the pin's rotation rows). Release at t = sqrt(2 L / a), a = F (1/mA +
 *     1/mB), located to 1e-9 s; after it the couples spin the bodies up at M / I (analytic).
 *  3. tumble: no load, both bodies tumbling as one; linear and angular momentum and kinetic
 *     energy are conserved while the free axial degree of freedom slides under the
 *     centrifugal load.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "e2e_common.h"

static void sub3(const double a[3], const double b[3], double o[3])
{
	for (int i = 0; i < 3; ++i)
		o[i] = a[i] - b[i];
}

static double dot3(const double a[3], const double b[3])
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static double norm3(const double a[3])
{
	return sqrt(dot3(a, a));
}

static void cross3(const double a[3], const double b[3], double o[3])
{
	double r[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
	memcpy(o, r, sizeof r);
}

static void point_of(const ctBody *b, const double d[3], double p[3])
{
	for (int i = 0; i < 3; ++i)
		p[i] = b->r[i] + b->C[i][0] * d[0] + b->C[i][1] * d[1] + b->C[i][2] * d[2];
}

/* lateral offset of B's pin point from A's pin axis, and relative rotation angle (sin) */
static void joint_errors(const ctBody *A, const ctBody *B, const double dA[3], const double dB[3],
                         double *lateral, double *angle)
{
	double pA[3], pB[3], e[3], n[3] = {A->C[0][0], A->C[1][0], A->C[2][0]};
	point_of(A, dA, pA);
	point_of(B, dB, pB);
	sub3(pB, pA, e);
	double ax = dot3(e, n), lat[3];
	for (int i = 0; i < 3; ++i)
		lat[i] = e[i] - ax * n[i];
	*lateral = norm3(lat);
	/* Q = CA^T CB; |vex(Q - Q^T)| / 2 = sin(angle): exact near 0 (acos of the trace is not) */
	double Q[3][3];
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j)
			Q[i][j] = A->C[0][i] * B->C[0][j] + A->C[1][i] * B->C[1][j] + A->C[2][i] * B->C[2][j];
	double v[3] = {0.5 * (Q[2][1] - Q[1][2]), 0.5 * (Q[0][2] - Q[2][0]), 0.5 * (Q[1][0] - Q[0][1])};
	*angle = norm3(v);
}

#define BODIES_TABLE1(rateLower, rateUpper, velUpper, prodA, prodB)                                     \
	"bodies:\n"                                                                                          \
	"  - name: lower\n"                                                                                  \
	"    mass: 2000 kg\n"                                                                                \
	"    inertia: {Ix: 2500, Iy: 25000, Iz: 25000, " prodA "}\n"                                         \
	"    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: " rateLower "}\n"  \
	"  - name: upper\n"                                                                                  \
	"    mass: 500 kg\n"                                                                                 \
	"    inertia: {Ix: 50, Iy: 200, Iz: 200, " prodB "}\n"                                               \
	"    initial: {position: [2, 0, 0], velocity: " velUpper ", euler: [0, 0, 0], rate: " rateUpper "}\n"

static const double kMassA = 2000.0, kMassB = 500.0;

/* ---- 1. lateral load, spinning stages ----------------------------------------------- */
static void test_guided_lateral(void **state)
{
	(void)state;
	static const char yaml[] =
		"name: ctest_guided_lateral\n"
		"plugin_paths: [test_plugins]\n"
		"time: {end: 0.4 s, output_step: 1 ms}\n"
		"integrator: {plugin: dopri5, rtol: 1e-11, atol: 1e-13}\n" BODIES_TABLE1(
			"[18.84955592153876, 0, 0]", "[18.84955592153876, 0, 0]", "[0, 0, 0]",
			"Ixy: 30, Ixz: -20, Iyz: 15", "Ixy: 4, Ixz: 3, Iyz: -2") "mechanisms:\n"
		"  - plugin: guide_pin\n"
		"    name: pin\n"
		"    body_a: lower\n"
		"    body_b: upper\n"
		"    point_a: [1, 0, 0]\n"
		"    point_b: [-1, 0, 0]\n"
		"    length: 0.05 m\n"
		"forces:\n"
		"  - plugin: ctest_load\n"
		"    name: push_lower\n"
		"    body: lower\n"
		"    force: [-1000, 0, 0]\n"
		"  - plugin: ctest_load\n"
		"    name: load_upper\n"
		"    body: upper\n"
		"    force: [1000, 300, -200]\n"
		"    point: [0.3, 0.1, 0.05]\n"
		"    moment: [5, 20, -10]\n";
	ctRun run;
	assert_int_equal(ct_run_yaml("guided_lateral.yaml", yaml, &run), 0);
	int cT = ct_col(&run, "time"), cEng = ct_col(&run, "pin.engaged");
	int cLat = ct_col(&run, "pin.lateral_error"), cAng = ct_col(&run, "pin.angle_error");
	assert_true(cT >= 0 && cEng >= 0 && cLat >= 0 && cAng >= 0);
	const double dA[3] = {1, 0, 0}, dB[3] = {-1, 0, 0};
	const double Fext[3] = {0.0, 300.0, -200.0}; /* sum of the E-fixed loads */
	int engaged = 0, released = 0;
	double maxLat = 0, maxAng = 0, maxDP = 0, Pscale = 0;
	for (int i = 0; i < run.rows; ++i) {
		ctBody A, B;
		assert_int_equal(ct_body_at(&run, "lower", i, &A), 0);
		assert_int_equal(ct_body_at(&run, "upper", i, &B), 0);
		double t = ct_val(&run, i, cT), lat, ang;
		joint_errors(&A, &B, dA, dB, &lat, &ang);
		double P[3], dP[3];
		for (int k = 0; k < 3; ++k) {
			P[k] = kMassA * A.vE[k] + kMassB * B.vE[k];
			dP[k] = P[k] - Fext[k] * t; /* P(0) = 0 */
		}
		double ps = kMassA * norm3(A.vE) + kMassB * norm3(B.vE);
		if (ps > Pscale)
			Pscale = ps;
		if (norm3(dP) > maxDP)
			maxDP = norm3(dP);
		if (ct_val(&run, i, cEng) > 0.5) {
			engaged++;
			if (lat > maxLat)
				maxLat = lat;
			if (ang > maxAng)
				maxAng = ang;
			/* the plugin's own channels agree */
			assert_true(ct_val(&run, i, cLat) <= 1e-9);
			assert_true(ct_val(&run, i, cAng) <= 1e-9);
		} else {
			released++;
		}
	}
	fprintf(stderr, "lateral: %d engaged samples, %d released; max lateral %.3g m, max angle %.3g rad, "
	        "max momentum defect %.3g N s (scale %.3g)\n", engaged, released, maxLat, maxAng, maxDP, Pscale);
	/* Tolerance (required by issue 3): 1e-9 m and 1e-9 rad. The rows hold the joint exactly at
	 * the acceleration level, so the violation comes only from the integration error of the
	 * relative motion (rtol 1e-11 on positions of ~2 m: ~2e-11 m per step) and is pulled back
	 * by the Baumgarte term (time constant 20 ms); 1e-9 is 50 times the per-step error. */
	assert_true(engaged > 50 && released > 50);
	assert_true(maxLat <= 1e-9);
	assert_true(maxAng <= 1e-9);
	/* Linear momentum: P(t) = (sum of E-fixed external forces) t; the constraint forces are
	 * internal. Tolerance: 1e-9 of the momentum scale sum m |v|: the velocities carry the
	 * integrator's relative error (rtol 1e-11), accumulated over ~1e3 steps at most. */
	assert_true(maxDP <= 1e-9 * Pscale);
	/* after the release the lateral load moves the upper stage off the axis: the rows are gone */
	ctBody A, B;
	ct_body_at(&run, "lower", run.rows - 1, &A);
	ct_body_at(&run, "upper", run.rows - 1, &B);
	double lat, ang;
	joint_errors(&A, &B, dA, dB, &lat, &ang);
	fprintf(stderr, "lateral: final (released) lateral offset %.3g m, angle %.3g rad\n", lat, ang);
	assert_true(lat > 1e-4 && ang > 1e-4);
	ct_run_free(&run);
}

/* ---- 2. release at the analytic time ------------------------------------------------ */
static void test_guided_release_time(void **state)
{
	(void)state;
	static const char yaml[] =
		"name: ctest_guided_release\n"
		"plugin_paths: [test_plugins]\n"
		"time: {end: 0.5 s, output_step: 1 ms}\n"
		"integrator: {plugin: dopri5, rtol: 1e-11, atol: 1e-13}\n" BODIES_TABLE1(
			"[0, 0, 0]", "[0, 0, 0]", "[0, 0, 0]", "Ixy: 0, Ixz: 0, Iyz: 0",
			"Ixy: 0, Ixz: 0, Iyz: 0") "mechanisms:\n"
		"  - plugin: guide_pin\n"
		"    name: pin\n"
		"    body_a: lower\n"
		"    body_b: upper\n"
		"    length: 10 cm\n"
		"forces:\n"
		"  - plugin: ctest_load\n"
		"    name: push_lower\n"
		"    body: lower\n"
		"    force: [-1000, 0, 0]\n"
		"    moment: [0, 400, -300]\n"
		"  - plugin: ctest_load\n"
		"    name: push_upper\n"
		"    body: upper\n"
		"    force: [1000, 0, 0]\n"
		"    moment: [0, -400, 300]\n";
	ctRun run;
	assert_int_equal(ct_run_yaml("guided_release.yaml", yaml, &run), 0);
	const double F = 1000.0, L = 0.1, a = F * (1.0 / kMassA + 1.0 / kMassB);
	const double tRel = sqrt(2.0 * L / a);
	int cT = ct_col(&run, "time"), cRel = ct_col(&run, "pin.release_time"), cEng = ct_col(&run, "pin.engaged");
	int cDx = ct_col(&run, "rel.dx");
	int cq[2] = {ct_col(&run, "lower.q"), ct_col(&run, "upper.q")};
	int cr[2] = {ct_col(&run, "lower.r"), ct_col(&run, "upper.r")};
	assert_true(cT >= 0 && cRel >= 0 && cEng >= 0 && cDx >= 0 && cq[0] >= 0 && cq[1] >= 0);
	int last = run.rows - 1;
	double tLocated = ct_val(&run, last, cRel);
	fprintf(stderr, "release: located %.15g s, analytic %.15g s, difference %.3g s\n", tLocated, tRel,
	        tLocated - tRel);
	/* Tolerance 1e-9 s (issue 3). The travel is quadratic in t, which dopri5 and its dense
	 * output reproduce exactly, and the host brackets the event to 1e-13 s. */
	assert_true(fabs(tLocated - tRel) <= 1e-9);
	/* analytic rates: zero while the pin holds the couples, M / I (t - tRel) after */
	const double qdot[2] = {400.0 / 25000.0, -400.0 / 200.0}, rdot[2] = {-300.0 / 25000.0, 300.0 / 200.0};
	double maxHeld = 0, maxFree = 0;
	for (int i = 0; i < run.rows; ++i) {
		double t = ct_val(&run, i, cT);
		int eng = ct_val(&run, i, cEng) > 0.5;
		assert_true(eng == (t < tLocated));
		for (int b = 0; b < 2; ++b) {
			double q = ct_val(&run, i, cq[b]), r = ct_val(&run, i, cr[b]);
			if (eng) {
				maxHeld = fmax(maxHeld, fmax(fabs(q), fabs(r)));
			} else {
				double dq = q - qdot[b] * (t - tRel), dr = r - rdot[b] * (t - tRel);
				maxFree = fmax(maxFree, fmax(fabs(dq), fabs(dr)));
			}
		}
	}
	fprintf(stderr, "release: max rate while held %.3g rad/s, max deviation from M/I (t - tRel) after %.3g rad/s\n",
	        maxHeld, maxFree);
	/* Tolerances: held, the rotation rows cancel the couples exactly (rounding, ~1e-16 rad/s^2);
	 * free, the rates grow linearly (exact for the integrator) from the located release, whose
	 * 1e-9 s error times the largest M/I (2 rad/s^2) gives 2e-9 rad/s: bound 1e-8 rad/s. */
	assert_true(maxHeld <= 1e-9);
	assert_true(maxFree <= 1e-8);
	/* CG separation: the E-fixed pushes act at the CGs, so dx = 2 + a t^2 / 2 throughout */
	double tEnd = ct_val(&run, last, cT);
	double dx = ct_val(&run, last, cDx);
	fprintf(stderr, "release: rel.dx(%.3g s) = %.15g m, analytic %.15g m\n", tEnd, dx, 2.0 + 0.5 * a * tEnd * tEnd);
	/* Tolerance: exact polynomial motion; 1e-9 m covers rounding over ~1e3 steps */
	assert_true(fabs(dx - (2.0 + 0.5 * a * tEnd * tEnd)) <= 1e-9);
	ct_run_free(&run);
}

/* ---- 3. torque-free tumble: conservation ---------------------------------------------- */
static void inertia_e(const ctBody *b, const double IB[3][3], double IE[3][3])
{
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j) {
			double s = 0;
			for (int k = 0; k < 3; ++k)
				for (int l = 0; l < 3; ++l)
					s += b->C[i][k] * IB[k][l] * b->C[j][l];
			IE[i][j] = s;
		}
}

static void test_guided_tumble_conservation(void **state)
{
	(void)state;
	/* common rate w = (2, 0.3, -0.2) rad/s; upper velocity w x (2, 0, 0) = (0, -0.4, -0.6) m/s */
	static const char yaml[] =
		"name: ctest_guided_tumble\n"
		"plugin_paths: [test_plugins]\n"
		"time: {end: 1 s, output_step: 2 ms}\n"
		"integrator: {plugin: dopri5, rtol: 1e-11, atol: 1e-13}\n" BODIES_TABLE1(
			"[2, 0.3, -0.2]", "[2, 0.3, -0.2]", "[0, -0.4, -0.6]", "Ixy: 30, Ixz: -20, Iyz: 15",
			"Ixy: 4, Ixz: 3, Iyz: -2") "mechanisms:\n"
		"  - plugin: guide_pin\n"
		"    name: pin\n"
		"    body_a: lower\n"
		"    body_b: upper\n"
		"    length: 10 m\n";
	ctRun run;
	assert_int_equal(ct_run_yaml("guided_tumble.yaml", yaml, &run), 0);
	const double IA[3][3] = {{2500, -30, 20}, {-30, 25000, -15}, {20, -15, 25000}};
	const double IBb[3][3] = {{50, -4, -3}, {-4, 200, 2}, {-3, 2, 200}};
	const double dz[3] = {0, 0, 0};
	int cTr = ct_col(&run, "pin.travel");
	assert_true(cTr >= 0);
	double P0[3] = {0}, H0[3] = {0}, T0 = 0, maxDP = 0, maxDH = 0, maxDT = 0, maxLat = 0, maxAng = 0;
	double Pscale = 0, Hscale = 0;
	for (int i = 0; i < run.rows; ++i) {
		ctBody b[2];
		assert_int_equal(ct_body_at(&run, "lower", i, &b[0]), 0);
		assert_int_equal(ct_body_at(&run, "upper", i, &b[1]), 0);
		double P[3] = {0}, H[3] = {0}, T = 0, ps = 0, hs = 0;
		for (int k = 0; k < 2; ++k) {
			double m = k ? kMassB : kMassA, IE[3][3], Iw[3], rxv[3];
			inertia_e(&b[k], k ? IBb : IA, IE);
			for (int j = 0; j < 3; ++j)
				Iw[j] = IE[j][0] * b[k].wE[0] + IE[j][1] * b[k].wE[1] + IE[j][2] * b[k].wE[2];
			cross3(b[k].r, b[k].vE, rxv);
			for (int j = 0; j < 3; ++j) {
				P[j] += m * b[k].vE[j];
				H[j] += m * rxv[j] + Iw[j];
			}
			T += 0.5 * m * dot3(b[k].vE, b[k].vE) + 0.5 * dot3(b[k].wE, Iw);
			ps += m * norm3(b[k].vE);
			hs += m * norm3(rxv) + norm3(Iw);
		}
		if (i == 0) {
			memcpy(P0, P, sizeof P);
			memcpy(H0, H, sizeof H);
			T0 = T;
		}
		double d[3];
		sub3(P, P0, d);
		maxDP = fmax(maxDP, norm3(d));
		sub3(H, H0, d);
		maxDH = fmax(maxDH, norm3(d));
		maxDT = fmax(maxDT, fabs(T - T0));
		Pscale = fmax(Pscale, ps);
		Hscale = fmax(Hscale, hs);
		double lat, ang;
		joint_errors(&b[0], &b[1], dz, dz, &lat, &ang);
		maxLat = fmax(maxLat, lat);
		maxAng = fmax(maxAng, ang);
	}
	double travel = ct_val(&run, run.rows - 1, cTr);
	fprintf(stderr, "tumble: travel %.6g m; |dP| %.3g (scale %.3g), |dH| %.3g (scale %.3g), |dT| %.3g (T0 %.6g); "
	        "lateral %.3g m, angle %.3g rad\n", travel, maxDP, Pscale, maxDH, Hscale, maxDT, T0, maxLat, maxAng);
	/* the free axial degree of freedom does move (centrifugal load): the test is not static */
	assert_true(fabs(travel) > 1e-3);
	/* Tolerances: constraint 1e-9 m / rad as in test 1. Invariants: relative 1e-9 of their scale:
	 * ideal constraint forces do no work and are internal, so P, H and T change only by the
	 * integration error (rtol 1e-11 per step, a few hundred steps) and by the work of the
	 * Baumgarte term, which is proportional to the violation (< 1e-9). */
	assert_true(maxLat <= 1e-9 && maxAng <= 1e-9);
	assert_true(maxDP <= 1e-9 * Pscale);
	assert_true(maxDH <= 1e-9 * Hscale);
	assert_true(maxDT <= 1e-9 * T0);
	ct_run_free(&run);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_guided_lateral),
		cmocka_unit_test(test_guided_release_time),
		cmocka_unit_test(test_guided_tumble_conservation),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
