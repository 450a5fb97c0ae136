/*
 * Breakpoints at the integrator level: a constant acceleration a = 3 m/s^2 switches on at
 * tb = 0.123456 s (x' = v, v' = a H(t - tb), x(0) = 0.5 m, v(0) = 0.25 m/s). The exact
 * solution is piecewise polynomial of degree <= 2 in t, which rk4 and dopri5 integrate exactly
 * on each smooth piece, so the only error left when the integrator steps ONTO the breakpoint
 * is round-off.
 *
 * Onto: step with tLimit = tb until t == tb, then start() again at tb (as the host does) and
 *   go on to T = 1 s. As the host must, the derivative of the interval before tb evaluates the
 *   forcing as its left limit (the stages at t == tb see "off": the forcing's time is clamped
 *   to nextafter(tb, 0) within that interval); after the restart it sees "on". start() must
 *   refresh dopri5's FSAL stage, or the first step after tb would use the "off" derivative.
 *   Required: |error| <= 1e-12 in x and v. Justification: values are O(1), each of at most
 *   1000 steps adds a rounding error of a few 1e-16, so the worst case is ~4e-13.
 * Across: the same forcing integrated with tLimit = T and no restart. The step that contains
 *   tb has a jump in f inside it: rk4 (step 1e-3 s) is off by O(a h) = 1e-3; dopri5 shrinks its
 *   steps around the jump but accepts steps whose error estimate misjudges the jump (measured
 *   2.4e-7 at rtol 1e-8).
 *   Required: error > 1e-6 (rk4) and > 1e-9 (dopri5, rtol 1e-8), i.e. well above the onto
 *   bound, which shows the comparison can fail.
 * The test also prints (does not require) what a host that lands on tb but evaluates the
 * forcing at t == tb as "on" in the step before gets: an O(a h) error again.
 */
#include <math.h>
#include <stdio.h>

#include "integ_common.h"

#define TB 0.123456
#define ACC 3.0
#define X0 0.5
#define V0 0.25

/* mode: 0 = pure forcing H(t - tb) (right-continuous, as a plugin writes it);
 *       1 = before tb, evaluated as the left limit; 2 = after tb */
static int forcedRhs(const itSys *s, double t, const double *y, double *f)
{
	int mode = (int)s->param[0];
	double tf = t;
	if (mode == 1)
		tf = fmin(t, nextafter(TB, 0.0));
	else if (mode == 2)
		tf = fmax(t, TB);
	f[0] = y[1];
	f[1] = tf >= TB ? ACC : 0.0;
	return 0;
}

static void exact(double t, double *y)
{
	double d = t > TB ? t - TB : 0.0;
	y[0] = X0 + V0 * t + 0.5 * ACC * d * d;
	y[1] = V0 + ACC * d;
}

/* how: 0 across, 1 onto with left limit, 2 onto naive */
static double run(const char *plugin, const char *param, double value, int how, int *fails)
{
	itInteg it;
	itSys s;
	if (it_Open(&it, plugin, 2, param ? 1 : 0, &param, &value) != 0) {
		++*fails;
		return NAN;
	}
	it_SysInit(&s, 2, forcedRhs);
	const double T = 1.0;
	double y[2] = {X0, V0}, t = 0.0, ye[2];
	s.param[0] = how == 1 ? 1 : 0;
	*fails += IT_CHECK(it.vt->start(it.inst, &s.sys, t, y) == 0, "start");
	if (how != 0) {
		while (t != TB)
			if (it.vt->step(it.inst, &s.sys, TB, &t, y) != 0) {
				*fails += IT_CHECK(0, "step failed");
				break;
			}
		s.param[0] = how == 1 ? 2 : 0;
		*fails += IT_CHECK(it.vt->start(it.inst, &s.sys, t, y) == 0, "restart");
	}
	while (t != T)
		if (it.vt->step(it.inst, &s.sys, T, &t, y) != 0) {
			*fails += IT_CHECK(0, "step failed");
			break;
		}
	exact(T, ye);
	it_Close(&it);
	return it_MaxDiff(y, ye, 2);
}

static int check(const char *plugin, const char *param, double value, double acrossMin)
{
	int fails = 0;
	double onto = run(plugin, param, value, 1, &fails);
	double across = run(plugin, param, value, 0, &fails);
	double naive = run(plugin, param, value, 2, &fails);
	printf("%s %s: error stepping onto tb %.3e, across %.3e, (onto, stages at tb 'on': %.3e)\n",
	       plugin, param ? param : "defaults", onto, across, naive);
	fails += IT_CHECK(onto <= 1e-12, "%s: onto the breakpoint error %.3e > 1e-12", plugin, onto);
	fails += IT_CHECK(across > acrossMin, "%s: across the breakpoint error %.3e not above %.0e",
	                  plugin, across, acrossMin);
	return fails;
}

int main(void)
{
	int fails = 0;
	fails += check("rk4", "step", 1e-3, 1e-6);
	fails += check("rk4", "step", 1e-2, 1e-6);
	fails += check("dopri5", NULL, 0.0, 1e-9);
	fails += check("dopri5", "fixed_step", 1e-2, 1e-6);
	if (fails)
		fprintf(stderr, "%d check(s) failed\n", fails);
	return fails ? 1 : 0;
}
