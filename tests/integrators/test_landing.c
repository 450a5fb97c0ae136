/*
 * Landing on tLimit and failures.
 *
 * (d) Landing: for rk4 and dopri5 (adaptive and fixed step), stepping to a sequence of
 *     limits that are not multiples of the step (0.1, 1/3, 0.123456789, 1, 2.5 s, without
 *     restarting in between) must never go past a limit and must end on it bit for bit
 *     (t == tLimit compared with memcmp: no tolerance, the ABI promises exactness).
 *     A call with tLimit == t does nothing and succeeds; tLimit < t is refused.
 * (e) Failures return nonzero and leave the caller's (t, y) at the last accepted step:
 *     - the derivative returns nonzero for t > 0.5 s (both integrators);
 *     - the derivative fails at the start time: start() refuses;
 *     - the derivative writes NaN but returns 0: the non-finite stage is caught;
 *     - dopri5 on y' = y^2, y(0) = 1 towards t = 2 s (blow-up at t = 1 s): the step size
 *       collapses below 1e-14 |t| and step() fails within 1e-6 s of the blow-up;
 *       the test bounds the number of calls (10^6) so a method that never fails is caught;
 *     - create() refuses out-of-range parameters (step 0, rtol 0, fixed_step 1e-10).
 * Also: two instances stepped alternately give bit-identical results to one alone (no state
 * shared between instances).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "integ_common.h"

static int landing(const char *plugin, const char *param, double value)
{
	int fails = 0;
	itInteg it;
	itSys s;
	if (it_Open(&it, plugin, 4, param ? 1 : 0, &param, &value) != 0)
		return 1;
	it_SysInit(&s, 4, it_KeplerRhs);
	double y[4], t = 0.0;
	it_KeplerInit(0.5, y);
	fails += IT_CHECK(it.vt->start(it.inst, &s.sys, t, y) == 0, "start");
	const double limits[] = {0.1, 1.0 / 3.0, 0.123456789 + 0.3, 1.0, 2.5};
	long steps = 0;
	for (size_t k = 0; k < sizeof limits / sizeof limits[0]; ++k) {
		const double L = limits[k];
		while (t != L && steps < 100000) {
			if (it.vt->step(it.inst, &s.sys, L, &t, y) != 0) {
				fails += IT_CHECK(0, "%s: step failed at t = %.17g", plugin, t);
				break;
			}
			++steps;
			fails += IT_CHECK(t <= L, "%s: t = %.17g went past tLimit %.17g", plugin, t, L);
			if (t > L)
				break;
		}
		fails += IT_CHECK(memcmp(&t, &L, sizeof t) == 0, "%s: ended at %.17g, not on %.17g",
		                  plugin, t, L);
	}
	/* tLimit == t: nothing; tLimit < t: refused */
	double y2[4];
	memcpy(y2, y, sizeof y);
	double t2 = t;
	fails += IT_CHECK(it.vt->step(it.inst, &s.sys, t, &t2, y2) == 0 && t2 == t &&
	                      memcmp(y, y2, sizeof y) == 0,
	                  "%s: a step to tLimit == t changed something", plugin);
	fails += IT_CHECK(it.vt->step(it.inst, &s.sys, t - 0.1, &t2, y2) != 0 && t2 == t,
	                  "%s: a step backwards was not refused", plugin);
	printf("%s %s=%g: landed exactly on all limits in %ld steps\n", plugin, param ? param : "(defaults)",
	       param ? value : 0.0, steps);
	it_Close(&it);
	return fails;
}

static int derivativeFailure(const char *plugin)
{
	int fails = 0;
	itInteg it;
	itSys s;
	if (it_Open(&it, plugin, 1, 0, NULL, NULL) != 0)
		return 1;
	it_SysInit(&s, 1, it_LinearRhs);
	s.failAfter = 0.5;
	double y[1] = {1.0}, t = 0.0;
	fails += IT_CHECK(it.vt->start(it.inst, &s.sys, t, y) == 0, "start");
	int rc = 0;
	long k = 0;
	double tGood = t, yGood = y[0];
	for (; k < 100000 && t < 1.0; ++k) {
		rc = it.vt->step(it.inst, &s.sys, 1.0, &t, y);
		if (rc != 0)
			break;
		tGood = t;
		yGood = y[0];
	}
	printf("%s: derivative failing after t = 0.5 s: step returned %d at t = %.6g\n", plugin, rc, t);
	fails += IT_CHECK(rc != 0, "%s: a failing derivative was not reported", plugin);
	fails += IT_CHECK(t == tGood && y[0] == yGood && t <= 0.5,
	                  "%s: a failed step changed (t, y) or accepted t > 0.5", plugin);
	it_Close(&it);

	/* failure at the start */
	if (it_Open(&it, plugin, 1, 0, NULL, NULL) != 0)
		return fails + 1;
	it_SysInit(&s, 1, it_LinearRhs);
	s.failAfter = -1.0;
	y[0] = 1.0;
	fails += IT_CHECK(it.vt->start(it.inst, &s.sys, 0.0, y) != 0, "%s: start ignored a failing derivative", plugin);
	it_Close(&it);

	/* NaN with a zero return code, from the 20th call on */
	if (it_Open(&it, plugin, 1, 0, NULL, NULL) != 0)
		return fails + 1;
	it_SysInit(&s, 1, it_LinearRhs);
	s.nanAfterCall = 20;
	y[0] = 1.0;
	t = 0.0;
	fails += IT_CHECK(it.vt->start(it.inst, &s.sys, t, y) == 0, "start");
	rc = 0;
	for (k = 0; k < 1000 && rc == 0 && t < 1.0; ++k)
		rc = it.vt->step(it.inst, &s.sys, 1.0, &t, y);
	fails += IT_CHECK(rc != 0 && isfinite(y[0]), "%s: a NaN derivative went unnoticed (y = %g)", plugin, y[0]);
	it_Close(&it);
	return fails;
}

static int underflow(void)
{
	int fails = 0;
	itInteg it;
	itSys s;
	if (it_Open(&it, "dopri5", 1, 0, NULL, NULL) != 0)
		return 1;
	it_SysInit(&s, 1, it_SquareRhs);
	double y[1] = {1.0}, t = 0.0;
	fails += IT_CHECK(it.vt->start(it.inst, &s.sys, t, y) == 0, "start");
	int rc = 0;
	long k = 0;
	for (; k < 1000000 && rc == 0 && t < 2.0; ++k)
		rc = it.vt->step(it.inst, &s.sys, 2.0, &t, y);
	ssIntegratorStats st;
	it.vt->stats(it.inst, &st);
	printf("dopri5 on y'=y^2 towards the blow-up at t = 1: step returned %d after %ld steps at "
	       "t = %.15g (1 - t = %.3e), y = %.3e, rejected %ld\n", rc, st.steps, t, 1.0 - t, y[0], st.rejected);
	fails += IT_CHECK(rc != 0, "no failure reported before the singularity");
	/* The numerical solution blows up where the exact one does, to within its global error:
	 * the blow-up time is 1/y0, and the accepted steps carry a relative error of order
	 * rtol = 1e-8 in 1/y, so the failure time must be within 1e-6 s (100 rtol) of 1 s and y
	 * must be huge (> 1e8: the collapse comes from the singularity, not from an early failure). */
	fails += IT_CHECK(fabs(t - 1.0) < 1e-6 && y[0] > 1e8, "failed at t = %.17g, y = %g, not at the blow-up", t, y[0]);
	it_Close(&it);
	return fails;
}

/* Two instances stepped alternately give bit-identical results to one stepped alone: no
 * state is shared between instances (the ABI forbids mutable globals). */
static int independent(const char *plugin)
{
	int fails = 0;
	itInteg a, b;
	itSys sa, sb;
	double ref[4], y[4], yb[1] = {1.0}, t = 0.0, tb = 0.0;
	if (it_Open(&a, plugin, 4, 0, NULL, NULL) != 0)
		return 1;
	it_SysInit(&sa, 4, it_KeplerRhs);
	it_KeplerInit(0.5, y);
	fails += IT_CHECK(it_Integrate(&a, &sa, 0.0, y, 2.0, ref, 100000) == 0, "alone");
	it_Close(&a);
	if (it_Open(&a, plugin, 4, 0, NULL, NULL) != 0 || it_Open(&b, plugin, 1, 0, NULL, NULL) != 0)
		return fails + 1;
	it_SysInit(&sa, 4, it_KeplerRhs);
	it_SysInit(&sb, 1, it_LinearRhs);
	it_KeplerInit(0.5, y);
	fails += IT_CHECK(a.vt->start(a.inst, &sa.sys, t, y) == 0 && b.vt->start(b.inst, &sb.sys, tb, yb) == 0, "start");
	for (long k = 0; k < 100000 && t != 2.0; ++k) {
		if (a.vt->step(a.inst, &sa.sys, 2.0, &t, y) != 0 || b.vt->step(b.inst, &sb.sys, 50.0, &tb, yb) != 0) {
			fails += IT_CHECK(0, "interleaved step failed");
			break;
		}
	}
	fails += IT_CHECK(memcmp(y, ref, sizeof ref) == 0, "%s: interleaved instances differ from one alone", plugin);
	it_Close(&a);
	it_Close(&b);
	return fails;
}

static int refused(const char *plugin, const char *param, double value)
{
	itInteg it;
	int ok = it_Open(&it, plugin, 1, 1, &param, &value) != 0;
	it_Close(&it); /* closes whatever it_Open got to (the handle) */
	return IT_CHECK(ok, "%s accepted %s = %g", plugin, param, value);
}

int main(void)
{
	int fails = 0;
	fails += landing("rk4", "step", 0.01);
	fails += landing("rk4", "step", 0.07);
	fails += landing("dopri5", NULL, 0.0);
	fails += landing("dopri5", "rtol", 1e-4);
	fails += landing("dopri5", "fixed_step", 0.03);
	fails += derivativeFailure("rk4");
	fails += derivativeFailure("dopri5");
	fails += underflow();
	fails += independent("rk4");
	fails += independent("dopri5");
	printf("expected refusals follow:\n");
	fails += refused("rk4", "step", 0.0);
	fails += refused("rk4", "step", 1e-9);
	fails += refused("dopri5", "rtol", 0.0);
	fails += refused("dopri5", "fixed_step", 1e-10);
	if (fails)
		fprintf(stderr, "%d check(s) failed\n", fails);
	return fails ? 1 : 0;
}
