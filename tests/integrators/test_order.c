/*
 * Measured order of convergence of the fixed-step methods (global error at the end time).
 *
 * rk4 (parameter step) and dopri5 with fixed_step (error control off, the propagated
 * 5th-order solution) integrate with step sizes halved four times; the observed order of
 * each halving, p = log2(e(h) / e(h/2)), must lie in [3.8, 4.2] for rk4 and [4.7, 5.3] for
 * dopri5. The step ranges were chosen in the asymptotic regime: the next term of the error
 * expansion (relative size O(h)) moves p by less than 0.15 there (the observed p approaches 4
 * and 5 monotonically from above, see docs/integrators.md), and the smallest error (1e-11 rk4,
 * 1e-13 dopri5) stays 100 times above the round-off floor (about 1e-15 after N steps of
 * 1e-16 relative error each), which would otherwise flatten p. A method of one order less or
 * more gives p off by 1, well outside the windows.
 *
 * Problems: the linear y' = -y + sin t (T = 10 s) and the nonlinear Kepler 2-body problem,
 * eccentricity 0.5, over T = 5 (exact solution from Kepler's equation).
 * It also checks that the evaluation counts in stats() are honest: the test counts the
 * derivative calls itself (rk4: 1 + 4 per step; dopri5: 1 + 6 per step with FSAL).
 */
#include <math.h>
#include <stdio.h>

#include "integ_common.h"

typedef struct Case {
	const char *plugin;
	const char *param;
	int kepler;
	int n0;        /* steps of the coarsest run; then 2, 4, 8 times as many */
	int runs;
	double pLo, pHi;
	long evalsStart, evalsPerStep;
} Case;

static int runCase(const Case *c)
{
	int fails = 0;
	const int n = c->kepler ? 4 : 1;
	const double T = c->kepler ? 5.0 : 10.0;
	const double e = 0.5;
	double prev = 0.0;
	printf("%s on %s:\n", c->plugin, c->kepler ? "Kepler e=0.5, T=5" : "y'=-y+sin t, T=10");
	for (int r = 0; r < c->runs; ++r) {
		int N = c->n0 << r;
		double h = T / N;
		itInteg it;
		itSys s;
		if (it_Open(&it, c->plugin, n, 1, &c->param, &h) != 0)
			return 1;
		it_SysInit(&s, n, c->kepler ? it_KeplerRhs : it_LinearRhs);
		double y0[4], y[4], ye[4];
		if (c->kepler) {
			it_KeplerInit(e, y0);
			it_KeplerExact(e, T, ye);
		} else {
			y0[0] = 1.0;
			ye[0] = it_LinearExact(0.0, 1.0, T);
		}
		int rc = it_Integrate(&it, &s, 0.0, y0, T, y, 10L * N);
		fails += IT_CHECK(rc == 0, "%s: integration failed (%d)", c->plugin, rc);
		ssIntegratorStats st;
		it.vt->stats(it.inst, &st);
		double err = it_MaxDiff(y, ye, n);
		double p = prev > 0.0 ? log2(prev / err) : NAN;
		if (r > 0)
			printf("  N = %5d  h = %.6f s  error = %.3e  observed order = %.3f  (evals %ld)\n",
			       N, h, err, p, st.evaluations);
		else
			printf("  N = %5d  h = %.6f s  error = %.3e  (evals %ld)\n", N, h, err, st.evaluations);
		fails += IT_CHECK(st.steps == N, "steps %ld != %d", st.steps, N);
		fails += IT_CHECK(st.rejected == 0, "rejected %ld in fixed-step mode", st.rejected);
		fails += IT_CHECK(st.evaluations == s.calls, "stats says %ld evaluations, counted %ld",
		                  st.evaluations, s.calls);
		fails += IT_CHECK(st.evaluations == c->evalsStart + c->evalsPerStep * N,
		                  "evaluations %ld != %ld + %ld * %d", st.evaluations, c->evalsStart,
		                  c->evalsPerStep, N);
		if (r > 0)
			fails += IT_CHECK(p >= c->pLo && p <= c->pHi, "%s: observed order %.3f outside [%.1f, %.1f]",
			                  c->plugin, p, c->pLo, c->pHi);
		prev = err;
		it_Close(&it);
	}
	return fails;
}

int main(void)
{
	const Case cases[] = {
		/* rk4, linear: h = 0.0625 .. 0.0078 s, errors 4.5e-8 .. 1e-11 */
		{"rk4", "step", 0, 160, 4, 3.8, 4.2, 1, 4},
		/* rk4, Kepler: h = 0.0156 .. 0.00195, errors 8e-7 .. 1.7e-10 */
		{"rk4", "step", 1, 320, 4, 3.8, 4.2, 1, 4},
		/* dopri5 fixed, linear: h = 0.125 .. 0.0156 s, errors 4e-9 .. 1.1e-13 */
		{"dopri5", "fixed_step", 0, 80, 4, 4.7, 5.3, 1, 6},
		/* dopri5 fixed, Kepler: h = 0.0156 .. 0.0039, errors 3.3e-9 .. 2.6e-12; one halving
		 * more reaches 1e-13 where round-off already pulls p to 4.7 */
		{"dopri5", "fixed_step", 1, 320, 3, 4.7, 5.3, 1, 6},
	};
	int fails = 0;
	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i)
		fails += runCase(&cases[i]);
	if (fails)
		fprintf(stderr, "%d check(s) failed\n", fails);
	return fails ? 1 : 0;
}
