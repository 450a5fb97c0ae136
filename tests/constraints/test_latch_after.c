/*
 * latch `after:`: the stages stay latched until the named instance's forcing is over (its
 * last breakpoint) plus after_delay. Two pyro bolts fire at t0 + delay_i with a 0.5 ms
 * pulse: the last breakpoint is 10 ms + 5 ms + 0.5 ms, so with after_delay 1 ms the
 * release event comes at 16.5 ms (located on the dense output to 1e-13 s; 1e-12 s checked).
 * A name that is not an earlier instance is refused at setup.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>

#include "e2e_common.h"

static const char *scenario(const char *after)
{
	static char yaml[3000];
	snprintf(yaml, sizeof yaml,
	         "name: ctest_latch_after\n"
	         "time: {end: 50 ms, output_step: 1 ms}\n"
	         "integrator: {plugin: dopri5, rtol: 1e-10, atol: 1e-12}\n"
	         "bodies:\n"
	         "  - {name: lower, mass: 2000 kg, inertia: {Ix: 2500, Iy: 25000, Iz: 25000}}\n"
	         "  - {name: upper, mass: 500 kg, inertia: {Ix: 50, Iy: 200, Iz: 200}, initial: {position: [3, 0, 0]}}\n"
	         "mechanisms:\n"
	         "  - {plugin: pyro_bolt, name: bolts, count: 2, body_a: lower, body_b: upper, impulse: 17 N s,\n"
	         "     t0: 10 ms, delay: [2 ms, 5 ms], rise: 0.25 ms, duration: 0.5 ms, radius: 0.6 m}\n"
	         "  - {plugin: latch, name: latch, body_a: lower, body_b: upper, after: %s, after_delay: 1 ms}\n",
	         after);
	return yaml;
}

static void test_release_after_bolts(void **state)
{
	(void)state;
	ctRun run;
	assert_int_equal(ct_run_yaml("latch_after.yaml", scenario("bolts"), &run), 0);
	int c = ct_col(&run, "latch.release_time");
	assert_true(c >= 0);
	double t = ct_val(&run, run.rows - 1, c);
	printf("release at %.15g s (want 0.0165)\n", t);
	assert_true(fabs(t - 0.0165) < 1e-12);
	ct_run_free(&run);
}

static void test_unknown_instance_refused(void **state)
{
	(void)state;
	ctRun run;
	assert_int_not_equal(ct_run_yaml("latch_after_bad.yaml", scenario("bolz"), &run), 0);
	ct_run_free(&run);
}

int main(void)
{
	const struct CMUnitTest tests[] = {cmocka_unit_test(test_release_after_bolts),
	                                   cmocka_unit_test(test_unknown_instance_refused)};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
