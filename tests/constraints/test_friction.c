/*
 * guide_pin friction end to end. Two stages on a pin along the common axis; the upper one is
 * pushed along the axis by P and sideways by Q, the sideways force acting at the combined
 * CG (x = 0.6 m in E at the start). The stages' transverse inertias are 1e12 kg m^2 so that
 * the small moment that appears as the upper stage slides (its load point moves past the
 * combined CG) turns them by less than 1e-12 rad: the pair translates. The pin then carries the
 * lateral load |F| = Q mA / (mA + mB) on the upper stage (exact: the pair shares one lateral
 * acceleration), and friction mu |F| opposes the sliding, equal and opposite on the stages:
 *   a_rel = (P - f) / mB - f / mA,   f = mu Q mA / (mA + mB),
 * so the pin length L is reached at t = sqrt(2 L / a_rel). With friction_velocity 1e-9 m/s
 * the tanh regularisation ramps up within ~1e-10 s; its effect on the release time is
 * below 1e-9 s. The run without friction gives sqrt(2 L mB / P) (control: they must differ
 * by far more than the tolerance, so the check can fail).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>

#include "e2e_common.h"

static double releaseTime(double mu)
{
	char yaml[3000];
	snprintf(yaml, sizeof yaml,
	         "name: ctest_friction\n"
	         "plugin_paths: [test_plugins]\n"
	         "time: {end: 1 s, output_step: 10 ms}\n"
	         "integrator: {plugin: dopri5, rtol: 1e-11, atol: 1e-13}\n"
	         "bodies:\n"
	         "  - {name: lower, mass: 2000 kg, inertia: {Ix: 2500, Iy: 1e12, Iz: 1e12}}\n"
	         "  - {name: upper, mass: 500 kg, inertia: {Ix: 50, Iy: 1e12, Iz: 1e12}, initial: {position: [3, 0, 0]}}\n"
	         "mechanisms:\n"
	         "  - {plugin: guide_pin, name: pin, body_a: lower, body_b: upper, point_a: [2.5, 0, 0],\n"
	         "     point_b: [-0.5, 0, 0], length: 0.1 m, friction: %.17g, friction_velocity: 1e-9 m/s}\n"
	         "forces:\n"
	         "  - {plugin: ctest_load, name: push, body: upper, force: [2000, 0, 0], point: [0, 0, 0]}\n"
	         "  - {plugin: ctest_load, name: side, body: upper, force: [0, 1000, 0], point: [-2.4, 0, 0]}\n",
	         mu);
	ctRun run;
	if (ct_run_yaml("friction.yaml", yaml, &run) != 0) return NAN;
	int c = ct_col(&run, "pin.release_time");
	double t = c >= 0 ? ct_val(&run, run.rows - 1, c) : NAN;
	ct_run_free(&run);
	return t;
}

static void test_pin_friction(void **state)
{
	(void)state;
	const double mA = 2000, mB = 500, P = 2000, Q = 1000, L = 0.1, mu = 0.3;
	double f = mu * Q * mA / (mA + mB);
	double aRel = (P - f) / mB - f / mA;
	double want = sqrt(2 * L / aRel), wantFree = sqrt(2 * L * mB / P);
	double got = releaseTime(mu), gotFree = releaseTime(0.0);
	printf("release with friction %.15g s (analytic %.15g), without %.15g s (analytic %.15g)\n", got, want, gotFree,
	       wantFree);
	assert_true(fabs(got - want) < 1e-9);
	assert_true(fabs(gotFree - wantFree) < 1e-9);
	assert_true(fabs(want - wantFree) > 1e-3); /* friction visibly delays the release */
}

int main(void)
{
	const struct CMUnitTest tests[] = {cmocka_unit_test(test_pin_friction)};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
