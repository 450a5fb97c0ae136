/*
 * dopri5 adaptive: the global error follows the tolerance, the step-size limit holds, and
 * the statistics are honest.
 *
 * (1) Tolerance proportionality. With rtol = atol = tol, DOPRI5's local extrapolation (the
 *     error estimate is O(h^5) ~ tol, the propagated solution's local error O(h^6)) makes the
 *     global error proportional to tol: e = C tol. On the linear y' = -y + sin t (T = 10 s,
 *     contractive, C about 0.3) the test requires for tol = 1e-6 .. 1e-12:
 *       - the least-squares slope of log e against log tol in [0.9, 1.1] (measured 1.01);
 *       - every e / tol within a factor 2 of their geometric mean (measured 0.27 .. 0.34);
 *       - e <= tol (the problem damps errors: the global error stays below the local tolerance).
 *     On Kepler e = 0.5 over T = 20 (3.2 orbits, non-contractive: the phase error grows
 *     linearly, C about 175) for tol = 1e-10 .. 1e-13: slope in [0.9, 1.1] (measured 1.0) and
 *     e / tol within a factor 2 of the mean (measured 170 .. 180). At tol >= 1e-9 the step
 *     sizes are outside the asymptotic regime (slopes 0.6 .. 1.9 measured) and are not tested.
 * (2) Kepler e = 0.9 at tol = 1e-6 (a hard pericentre passage) needs rejected steps; stats()
 *     must count them and its evaluation count must equal the calls the test counted:
 *     2 at start (f and HINIT's Euler probe) + 6 per attempted step (FSAL).
 * (3) h_max = 0.01 s: no accepted step longer than 0.01 s (checked on every step; the limit is
 *     exact, so the check has no tolerance beyond one ulp of t).
 */
#include <math.h>
#include <stdio.h>

#include "integ_common.h"

static int runTol(int kepler, double e, double T, double tol, double *err, ssIntegratorStats *st,
                  long *calls)
{
	const char *names[2] = {"rtol", "atol"};
	const double vals[2] = {tol, tol};
	const int n = kepler ? 4 : 1;
	itInteg it;
	itSys s;
	if (it_Open(&it, "dopri5", n, 2, names, vals) != 0)
		return -1;
	it_SysInit(&s, n, kepler ? it_KeplerRhs : it_LinearRhs);
	double y0[4], y[4], ye[4];
	if (kepler) {
		it_KeplerInit(e, y0);
		it_KeplerExact(e, T, ye);
	} else {
		y0[0] = 1.0;
		ye[0] = it_LinearExact(0.0, 1.0, T);
	}
	int rc = it_Integrate(&it, &s, 0.0, y0, T, y, 1000000);
	*err = it_MaxDiff(y, ye, n);
	it.vt->stats(it.inst, st);
	*calls = s.calls;
	it_Close(&it);
	return rc;
}

static int proportionality(int kepler, double e, double T, double tolHi, int decades)
{
	int fails = 0;
	double lx[16], ly[16], ratio[16];
	printf("dopri5 rtol = atol = tol on %s:\n", kepler ? "Kepler e=0.5, T=20" : "y'=-y+sin t, T=10");
	double tol = tolHi;
	for (int k = 0; k < decades; ++k, tol /= 10.0) {
		double err;
		ssIntegratorStats st;
		long calls;
		int rc = runTol(kepler, e, T, tol, &err, &st, &calls);
		fails += IT_CHECK(rc == 0, "tol %g: integration failed (%d)", tol, rc);
		fails += IT_CHECK(st.evaluations == calls, "stats %ld evaluations, counted %ld", st.evaluations, calls);
		fails += IT_CHECK(st.evaluations == 2 + 6 * (st.steps + st.rejected),
		                  "evaluations %ld != 2 + 6 (steps %ld + rejected %ld)", st.evaluations,
		                  st.steps, st.rejected);
		printf("  tol = %.0e  error = %.3e  error/tol = %7.3f  steps %ld  rejected %ld  evals %ld\n",
		       tol, err, err / tol, st.steps, st.rejected, st.evaluations);
		lx[k] = log10(tol);
		ly[k] = log10(err);
		ratio[k] = err / tol;
		if (!kepler)
			fails += IT_CHECK(err <= tol, "linear problem: error %.3e above tol %.0e", err, tol);
	}
	double mx = 0, my = 0, lmean = 0;
	for (int k = 0; k < decades; ++k) {
		mx += lx[k] / decades;
		my += ly[k] / decades;
		lmean += log(ratio[k]) / decades;
	}
	double sxy = 0, sxx = 0;
	for (int k = 0; k < decades; ++k) {
		sxy += (lx[k] - mx) * (ly[k] - my);
		sxx += (lx[k] - mx) * (lx[k] - mx);
	}
	double slope = sxy / sxx, gmean = exp(lmean);
	printf("  slope d log(error) / d log(tol) = %.3f, geometric mean error/tol = %.3f\n", slope, gmean);
	fails += IT_CHECK(slope >= 0.9 && slope <= 1.1, "slope %.3f outside [0.9, 1.1]", slope);
	for (int k = 0; k < decades; ++k)
		fails += IT_CHECK(ratio[k] >= 0.5 * gmean && ratio[k] <= 2.0 * gmean,
		                  "error/tol %.3f not within a factor 2 of %.3f", ratio[k], gmean);
	return fails;
}

static int rejections(void)
{
	int fails = 0;
	double err;
	ssIntegratorStats st;
	long calls;
	int rc = runTol(1, 0.9, 20.0, 1e-6, &err, &st, &calls);
	printf("Kepler e=0.9, tol 1e-6: steps %ld rejected %ld evaluations %ld (counted %ld)\n", st.steps,
	       st.rejected, st.evaluations, calls);
	fails += IT_CHECK(rc == 0, "integration failed (%d)", rc);
	fails += IT_CHECK(st.rejected > 0, "no rejected step on e = 0.9");
	fails += IT_CHECK(st.evaluations == calls, "stats %ld evaluations, counted %ld", st.evaluations, calls);
	fails += IT_CHECK(st.evaluations == 2 + 6 * (st.steps + st.rejected), "evaluation count");
	return fails;
}

static int stepLimit(void)
{
	int fails = 0;
	const char *names[1] = {"h_max"};
	const double hmax = 0.01;
	itInteg it;
	itSys s;
	if (it_Open(&it, "dopri5", 1, 1, names, &hmax) != 0)
		return 1;
	it_SysInit(&s, 1, it_LinearRhs);
	double y[1] = {1.0}, t = 0.0, T = 10.0, hLong = 0.0;
	fails += IT_CHECK(it.vt->start(it.inst, &s.sys, t, y) == 0, "start");
	long steps = 0;
	while (t != T && steps < 100000) {
		double tp = t;
		if (it.vt->step(it.inst, &s.sys, T, &t, y) != 0) {
			fails += IT_CHECK(0, "step failed at t = %g", t);
			break;
		}
		hLong = fmax(hLong, t - tp);
		++steps;
	}
	printf("h_max = 0.01 s: %ld steps, longest %.17g s\n", steps, hLong);
	fails += IT_CHECK(hLong <= hmax * (1.0 + 1e-15) + 2e-15 * T, "a step of %.17g s > h_max", hLong);
	fails += IT_CHECK(steps >= 1000, "%ld steps cannot cover 10 s with h <= 0.01 s", steps);
	it_Close(&it);
	return fails;
}

int main(void)
{
	int fails = 0;
	fails += proportionality(0, 0.0, 10.0, 1e-6, 7);
	fails += proportionality(1, 0.5, 20.0, 1e-10, 4);
	fails += rejections();
	fails += stepLimit();
	if (fails)
		fprintf(stderr, "%d check(s) failed\n", fails);
	return fails ? 1 : 0;
}
