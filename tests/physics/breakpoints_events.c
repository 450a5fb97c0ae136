/*
 * Breakpoints and event location.
 * 1. A force switched on at t = 0.123456 s (testkit plugin): with the switch declared as a
 *    breakpoint the integrator steps onto it and the motion x(t) = F/(2m) (t - t_on)^2 is
 *    integrated with round-off error only (both integrators are exact for quadratics);
 *    without the breakpoint, the same integrator stepping across the jump is measurably
 *    wrong (shows the test can fail).
 * 2. An event (the CG crossing x = x_e under constant acceleration) located on dopri5's
 *    dense output: the run stops at the analytic crossing time to 1e-12 s.
 */
#include "sstest.h"

#define STEPSCENARIO \
	"name: breakpoint\n" \
	"time: {end: 1 s, output_step: 0.5 s}\n" \
	"integrator: {plugin: %s}\n" \
	"bodies:\n" \
	"  - {name: block, mass: 10 kg, inertia: {Ix: 1, Iy: 1, Iz: 1}}\n" \
	"forces:\n" \
	"  - {plugin: testkit, body: block, force: [100, 0, 0], t_on: 0.123456 s, declare_breakpoint: %s}\n"

static double finalX(ssRegistry *reg, const char *integrator, const char *declare, double step)
{
	char text[2048];
	snprintf(text, sizeof text, STEPSCENARIO, integrator, declare);
	char *path = sst_write_temp(text);
	ssScenario *s = sst_load(path, reg);
	double x = NAN;
	if (s) {
		if (step > 0) sst_set(&s->integrator, "step", 0, step);
		sstRun r;
		if (sst_run(s, &r) == 0) x = r.out.final[0].position[0];
		sst_free(&r);
		ssScenario_Destroy(s);
	}
	unlink(path);
	free(path);
	return x;
}

int main(void)
{
	setenv("STAGESEP_PLUGIN_PATH", SS_TESTKIT_DIR, 1);
	ssRegistry *reg = ssCreateRegistry(1);
	const double tOn = 0.123456, a = 100.0 / 10.0;
	const double exact = 0.5 * a * (1.0 - tOn) * (1.0 - tOn);
	/* Round-off only: x ~ 3.8 m accumulated over at most a few hundred steps of ~1e-16
	 * relative error each: 1e-12 m is generous and still 1e4 times below the error of
	 * stepping across. */
	SST_NEAR(finalX(reg, "rk4", "true", 0.01), exact, 1e-12, "rk4 h=10 ms, breakpoint declared: x(1 s) (m)");
	SST_NEAR(finalX(reg, "dopri5", "true", 0), exact, 1e-12, "dopri5, breakpoint declared: x(1 s) (m)");
	double across = finalX(reg, "rk4", "false", 0.01);
	SST_CHECK(fabs(across - exact) > 1e-8,
	          "stepping across the jump must show an error (else this test cannot fail): err %.3g", fabs(across - exact));
	printf("info rk4 stepping across the jump: error %.3g m\n", fabs(across - exact));

	/* event: x(t) = v0 t + a t^2 / 2 crosses x_e at t_e = (-v0 + sqrt(v0^2 + 2 a x_e)) / a */
	const char *ev =
		"name: event\n"
		"time: {end: 5 s, output_step: 0.1 s}\n"
		"integrator: {plugin: dopri5, rtol: 1e-8, atol: 1e-10}\n"
		"bodies:\n"
		"  - {name: block, mass: 10 kg, inertia: {Ix: 1, Iy: 1, Iz: 1}, initial: {velocity: [0.5, 0, 0]}}\n"
		"forces:\n"
		"  - {plugin: testkit, body: block, force: [30, 0, 0], event_x: 1.2345678 m}\n";
	char *path = sst_write_temp(ev);
	ssScenario *s = sst_load(path, reg);
	SST_CHECK(s != NULL, "event scenario loads");
	if (s) {
		sstRun r;
		SST_CHECK(sst_run(s, &r) == 0, "event run succeeds");
		double v0 = 0.5, acc = 3.0, xe = 1.2345678;
		double te = (-v0 + sqrt(v0 * v0 + 2 * acc * xe)) / acc;
		/* the dense output of dopri5 is exact for a quadratic; the crossing is located to
		 * 1e-13 s on it (EVENT_TIME_TOL), so 1e-12 s holds with margin */
		SST_NEAR(r.out.tFinal, te, 1e-12, "event located (s)");
		SST_NEAR(r.out.final[0].position[0], xe, 1e-11, "position at the event (m)");
		int ct = sst_col(&r, "time[s]");
		SST_NEAR(sst_at(&r, r.rows - 1, ct), te, 1e-12, "history ends at the event (s)");
		sst_free(&r);
		ssScenario_Destroy(s);
	}
	unlink(path);
	free(path);
	ssRegistry_Destroy(reg);
	return sst_finish(sst_failures);
}
