/*
 * Dense output accuracy inside the steps.
 *
 * The local interpolation error is measured against the exact solution through the step's
 * start point (t0, y0), at theta = 0.1 .. 0.9 of every step, max over the run; halving the
 * step four times gives the observed order of that error:
 *   - dopri5 (Hairer's 4th-order continuous extension): local error O(h^5), observed order in
 *     [4.7, 5.3] (measured 4.87 .. 5.05);
 *   - rk4 (cubic Hermite through y and f at both ends): local error O(h^4), observed order in
 *     [3.8, 4.2] (measured 3.92 .. 4.05).
 * Windows as in test_order.c: asymptotic step ranges (p settled within 0.15 of its limit), the
 * smallest error at least 100 times above round-off (about 1e-16 relative).
 * Problems with a closed-form solution through any point: y' = -y + sin t (T = 10 s) and the
 * nonlinear y' = y^2, y(0) = 1 (T = 0.5 s, y from 1 to 2).
 * Also: the dense output reproduces the step's end points to round-off (4 ulp of |y|).
 */
#include <float.h>
#include <math.h>
#include <stdio.h>

#include "integ_common.h"

static double runDense(const char *plugin, const char *param, int square, int N, int *fails)
{
	const double T = square ? 0.5 : 10.0;
	double h = T / N;
	itInteg it;
	itSys s;
	if (it_Open(&it, plugin, 1, 1, &param, &h) != 0) {
		++*fails;
		return NAN;
	}
	it_SysInit(&s, 1, square ? it_SquareRhs : it_LinearRhs);
	double y[1] = {1.0}, t = 0.0, emax = 0.0, endErr = 0.0;
	*fails += IT_CHECK(it.vt->start(it.inst, &s.sys, t, y) == 0, "start");
	while (t != T) {
		double tp = t, yp = y[0], yq[1];
		if (it.vt->step(it.inst, &s.sys, T, &t, y) != 0) {
			*fails += IT_CHECK(0, "%s: step failed at t = %g", plugin, t);
			break;
		}
		for (int k = 1; k < 10; ++k) {
			double tq = tp + (t - tp) * k / 10.0;
			it.vt->interpolate(it.inst, tq, yq);
			double ye = square ? it_SquareExact(tp, yp, tq) : it_LinearExact(tp, yp, tq);
			emax = fmax(emax, fabs(yq[0] - ye));
		}
		it.vt->interpolate(it.inst, tp, yq);
		endErr = fmax(endErr, fabs(yq[0] - yp) / fmax(fabs(yp), 1e-300));
		it.vt->interpolate(it.inst, t, yq);
		endErr = fmax(endErr, fabs(yq[0] - y[0]) / fmax(fabs(y[0]), 1e-300));
	}
	*fails += IT_CHECK(endErr <= 4.0 * DBL_EPSILON,
	                   "%s: dense output misses a step end by %.3e relative", plugin, endErr);
	it_Close(&it);
	return emax;
}

static int orderCase(const char *plugin, const char *param, int square, int n0, double pLo, double pHi)
{
	int fails = 0;
	double prev = 0.0;
	printf("%s dense output, local error on %s:\n", plugin, square ? "y'=y^2, T=0.5" : "y'=-y+sin t, T=10");
	for (int r = 0; r < 4; ++r) {
		int N = n0 << r;
		double e = runDense(plugin, param, square, N, &fails);
		if (r == 0) {
			printf("  N = %5d  max interior error = %.3e\n", N, e);
		} else {
			double p = log2(prev / e);
			printf("  N = %5d  max interior error = %.3e  observed order = %.3f\n", N, e, p);
			fails += IT_CHECK(p >= pLo && p <= pHi, "%s: dense order %.3f outside [%.1f, %.1f]",
			                  plugin, p, pLo, pHi);
		}
		prev = e;
	}
	return fails;
}

int main(void)
{
	int fails = 0;
	/* dopri5 linear: h = 0.0625 .. 0.0078 s, errors 6e-10 .. 1.8e-14 */
	fails += orderCase("dopri5", "fixed_step", 0, 160, 4.7, 5.3);
	/* dopri5 y^2: h = 0.025 .. 0.003125 s, errors 7e-9 .. 2.5e-13 */
	fails += orderCase("dopri5", "fixed_step", 1, 20, 4.7, 5.3);
	/* rk4 linear: h = 0.0625 .. 0.0078 s, errors 3.7e-8 .. 9e-12 */
	fails += orderCase("rk4", "step", 0, 160, 3.8, 4.2);
	/* rk4 y^2: h = 0.0125 .. 0.0016 s, errors 4.6e-8 .. 1.2e-11 */
	fails += orderCase("rk4", "step", 1, 40, 3.8, 4.2);
	if (fails)
		fprintf(stderr, "%d check(s) failed\n", fails);
	return fails ? 1 : 0;
}
