/*
 * latch end to end: two Table 1 stages (with products of inertia, spinning at 2 rad/s)
 * latched at their CGs' common axis, an E-fixed force at an offset point plus a body-frame
 * moment on the upper stage only. Reference: a one-body scenario of the merged rigid body
 * (mass 2500 kg, CG at x = 0.4 m, inertia about it by the parallel axis theorem) under the
 * same load. Before the release the two stages must move as that body; at t_release = 0.3 s
 * (an event, located to 1e-9 s) they come apart: the unloaded lower stage then keeps its
 * momentum, the upper one accelerates at F / mB.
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

static const char kLatched[] =
	"name: ctest_latch\n"
	"plugin_paths: [test_plugins]\n"
	"time: {end: 0.5 s, output_step: 1 ms}\n"
	"integrator: {plugin: dopri5, rtol: 1e-11, atol: 1e-13}\n"
	"bodies:\n"
	"  - name: lower\n"
	"    mass: 2000 kg\n"
	"    inertia: {Ix: 2500, Iy: 25000, Iz: 25000, Ixy: 30, Ixz: -20, Iyz: 15}\n"
	"    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [2, 0, 0]}\n"
	"  - name: upper\n"
	"    mass: 500 kg\n"
	"    inertia: {Ix: 50, Iy: 200, Iz: 200, Ixy: 4, Ixz: 3, Iyz: -2}\n"
	"    initial: {position: [2, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [2, 0, 0]}\n"
	"mechanisms:\n"
	"  - plugin: latch\n"
	"    name: latch\n"
	"    body_a: lower\n"
	"    body_b: upper\n"
	"    t_release: 300 ms\n"
	"forces:\n"
	"  - plugin: ctest_load\n"
	"    name: load\n"
	"    body: upper\n"
	"    force: [200, 500, -300]\n"
	"    point: [0.4, 0.2, -0.1]\n"
	"    moment: [10, -20, 30]\n";

/* merged body: m = 2500 kg, CG (0.4, 0, 0); the CG offsets are along x only, so the parallel
 * axis terms add m x^2 to Iy and Iz and nothing to Ix or the products:
 * Iy = 25000 + 200 + 2000 * 0.4^2 + 500 * 1.6^2 = 26800. The load point (0.4, 0.2, -0.1) of
 * the upper stage is (2.0, 0.2, -0.1) from the merged CG. */
static const char kMerged[] =
	"name: ctest_latch_merged\n"
	"plugin_paths: [test_plugins]\n"
	"time: {end: 0.3 s, output_step: 1 ms}\n"
	"integrator: {plugin: dopri5, rtol: 1e-11, atol: 1e-13}\n"
	"bodies:\n"
	"  - name: merged\n"
	"    mass: 2500 kg\n"
	"    inertia: {Ix: 2550, Iy: 26800, Iz: 26800, Ixy: 34, Ixz: -17, Iyz: 13}\n"
	"    initial: {position: [0.4, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [2, 0, 0]}\n"
	"forces:\n"
	"  - plugin: ctest_load\n"
	"    name: load\n"
	"    body: merged\n"
	"    force: [200, 500, -300]\n"
	"    point: [2.0, 0.2, -0.1]\n"
	"    moment: [10, -20, 30]\n";

static void test_latch_moves_as_merged_body(void **state)
{
	(void)state;
	ctRun two, one;
	assert_int_equal(ct_run_yaml("latch_two.yaml", kLatched, &two), 0);
	assert_int_equal(ct_run_yaml("latch_merged.yaml", kMerged, &one), 0);
	int cT2 = ct_col(&two, "time"), cT1 = ct_col(&one, "time"), cL = ct_col(&two, "latch.latched");
	int cRel = ct_col(&two, "latch.release_time");
	const char *rc[3] = {"p", "q", "r"};
	assert_true(cT2 >= 0 && cT1 >= 0 && cL >= 0 && cRel >= 0);
	const double tRel = 0.3;
	double maxDr = 0, maxDC = 0, maxDw = 0;
	int compared = 0;
	for (int i = 0; i < one.rows && i < two.rows; ++i) {
		double t = ct_val(&one, i, cT1);
		assert_true(fabs(ct_val(&two, i, cT2) - t) <= 1e-12);
		if (t >= tRel - 1e-12)
			break;
		assert_true(ct_val(&two, i, cL) > 0.5);
		ctBody A, B, M;
		assert_int_equal(ct_body_at(&two, "lower", i, &A), 0);
		assert_int_equal(ct_body_at(&two, "upper", i, &B), 0);
		assert_int_equal(ct_body_at(&one, "merged", i, &M), 0);
		for (int k = 0; k < 3; ++k) {
			double c = (2000.0 * A.r[k] + 500.0 * B.r[k]) / 2500.0;
			maxDr = fmax(maxDr, fabs(c - M.r[k]));
			for (int j = 0; j < 3; ++j)
				maxDC = fmax(maxDC, fmax(fabs(A.C[k][j] - M.C[k][j]), fabs(B.C[k][j] - M.C[k][j])));
		}
		for (int k = 0; k < 3; ++k) {
			char n[32];
			snprintf(n, sizeof n, "merged.%s", rc[k]);
			double wm = ct_val(&one, i, ct_col(&one, n));
			snprintf(n, sizeof n, "lower.%s", rc[k]);
			double wa = ct_val(&two, i, ct_col(&two, n));
			snprintf(n, sizeof n, "upper.%s", rc[k]);
			double wb = ct_val(&two, i, ct_col(&two, n));
			maxDw = fmax(maxDw, fmax(fabs(wa - wm), fabs(wb - wm)));
		}
		compared++;
	}
	fprintf(stderr, "latch: %d samples compared: max |CG - merged| %.3g m, max |C - C_merged| %.3g, "
	        "max |w - w_merged| %.3g rad/s\n", compared, maxDr, maxDC, maxDw);
	/* Tolerances: two independent integrations (rtol 1e-11, atol 1e-13, a few hundred steps)
	 * of the same motion; each carries a global error ~1e-10 of the state scale (positions
	 * ~0.1 m, attitude 1, rates 2 rad/s). 1e-8 bounds their difference with margin; a wrong
	 * inertia coupling or a missing velocity product term would show at the 1e-4 level. */
	assert_true(compared >= 290);
	assert_true(maxDr <= 1e-8);
	assert_true(maxDC <= 1e-8);
	assert_true(maxDw <= 1e-8);

	/* release time: the event located to 1e-9 s */
	double tLocated = ct_val(&two, two.rows - 1, cRel);
	fprintf(stderr, "latch: release located at %.15g s\n", tLocated);
	assert_true(fabs(tLocated - tRel) <= 1e-9);
	/* after the release: the lower stage is unloaded (its E velocity stays constant), the upper
	 * one accelerates at F / mB (E-fixed force) */
	int i1 = -1;
	for (int i = 0; i < two.rows; ++i)
		if (ct_val(&two, i, cT2) > tRel + 5e-3) {
			i1 = i;
			break;
		}
	assert_true(i1 > 0);
	int i2 = two.rows - 1;
	ctBody A1, A2, B1, B2;
	ct_body_at(&two, "lower", i1, &A1);
	ct_body_at(&two, "lower", i2, &A2);
	ct_body_at(&two, "upper", i1, &B1);
	ct_body_at(&two, "upper", i2, &B2);
	double dt = ct_val(&two, i2, cT2) - ct_val(&two, i1, cT2);
	const double F[3] = {200, 500, -300};
	double dvA = 0, dvB = 0;
	for (int k = 0; k < 3; ++k) {
		dvA = fmax(dvA, fabs(A2.vE[k] - A1.vE[k]));
		dvB = fmax(dvB, fabs(B2.vE[k] - B1.vE[k] - F[k] / 500.0 * dt));
	}
	fprintf(stderr, "latch: after release |dv lower| %.3g m/s, |dv upper - F dt / m| %.3g m/s\n", dvA, dvB);
	/* Tolerance: velocities ~0.2 m/s carried with rtol 1e-11 over ~100 steps: 1e-9 m/s */
	assert_true(dvA <= 1e-9);
	assert_true(dvB <= 1e-9);
	ct_run_free(&two);
	ct_run_free(&one);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_latch_moves_as_merged_body),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
