/*
 * Sobol' indices: the estimators (Saltelli 2010 first order, Jansen total, bootstrap
 * intervals) on the Ishigami function f = sin x1 + a sin^2 x2 + b x3^4 sin x1, x_i uniform
 * on [-pi, pi], a = 7, b = 0.1, whose indices are known in closed form (Ishigami & Homma
 * 1990; Saltelli et al. 2008, 4.5):
 *     V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2,  V1 = (1 + b pi^4/5)^2 / 2,  V2 = a^2/8,
 *     V3 = 0,  V13 = 8 b^2 pi^8 / 225,  S_i = V_i / V,  ST1 = (V1 + V13)/V, ST2 = S2, ST3 = V13/V.
 * At N = 10^4 each analytic value must lie in its 95 % bootstrap interval, and the interval
 * must be narrower than 0.1 (so the check means something). The samples come from the test's
 * own generator (splitmix64), not the project's. Then `mc --sampling sobol` on the analytic
 * spring case: N (k + 2) runs and sensitivity.json.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "analysis/sobol.h"

static int failures = 0;
#define CHECK(cond, ...)                                                          \
	do {                                                                          \
		if (!(cond)) {                                                            \
			++failures;                                                           \
			fprintf(stderr, "%s:%d: FAILED %s: ", __FILE__, __LINE__, #cond);     \
			fprintf(stderr, __VA_ARGS__);                                         \
			fputc('\n', stderr);                                                  \
		}                                                                         \
	} while (0)

static uint64_t state = 0x1234567887654321ULL;
static double uniform(void)
{
	uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
	z ^= z >> 31;
	return ((z >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

static const double A = 7.0, B = 0.1;
static double ishigami(const double *x) { return sin(x[0]) + A * pow(sin(x[1]), 2) + B * pow(x[2], 4) * sin(x[0]); }

static int run(const char *cmd)
{
	int st = system(cmd);
	return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

int main(void)
{
	enum { K = 3 };
	const long N = 10000;
	double *a = malloc(N * K * sizeof *a), *b = malloc(N * K * sizeof *b);
	double *fA = malloc(N * sizeof *fA), *fB = malloc(N * sizeof *fB), *fAB = malloc(K * N * sizeof *fAB);
	if (!a || !b || !fA || !fB || !fAB) return 1;
	for (long j = 0; j < N * K; ++j) a[j] = M_PI * (2 * uniform() - 1), b[j] = M_PI * (2 * uniform() - 1);
	for (long j = 0; j < N; ++j) {
		fA[j] = ishigami(a + j * K);
		fB[j] = ishigami(b + j * K);
		for (int i = 0; i < K; ++i) {
			double x[K];
			memcpy(x, a + j * K, sizeof x);
			x[i] = b[j * K + i];
			fAB[i * N + j] = ishigami(x);
		}
	}
	double pi4 = pow(M_PI, 4), pi8 = pow(M_PI, 8);
	double V = A * A / 8 + B * pi4 / 5 + B * B * pi8 / 18 + 0.5;
	double V1 = 0.5 * pow(1 + B * pi4 / 5, 2), V2 = A * A / 8, V13 = 8 * B * B * pi8 / 225;
	double s1[K] = {V1 / V, V2 / V, 0.0}, st[K] = {(V1 + V13) / V, V2 / V, V13 / V};
	ssSobolIndex idx[K];
	long used = 0;
	double var = NAN;
	CHECK(ssSobol_Estimate(fA, fB, fAB, N, K, 500, 7, idx, &used, &var) == 0, "estimate");
	CHECK(used == N, "every row used (%ld)", used);
	printf("V %.4f (analytic %.4f)\n", var, V);
	for (int i = 0; i < K; ++i) {
		printf("x%d: S1 %.4f [%.4f, %.4f] analytic %.4f; ST %.4f [%.4f, %.4f] analytic %.4f\n", i + 1, idx[i].s1,
		       idx[i].s1Lo, idx[i].s1Hi, s1[i], idx[i].st, idx[i].stLo, idx[i].stHi, st[i]);
		CHECK(idx[i].s1Lo <= s1[i] && s1[i] <= idx[i].s1Hi, "S%d: analytic %.4f outside [%.4f, %.4f]", i + 1, s1[i],
		      idx[i].s1Lo, idx[i].s1Hi);
		CHECK(idx[i].stLo <= st[i] && st[i] <= idx[i].stHi, "ST%d: analytic %.4f outside [%.4f, %.4f]", i + 1, st[i],
		      idx[i].stLo, idx[i].stHi);
		CHECK(idx[i].s1Hi - idx[i].s1Lo < 0.1 && idx[i].stHi - idx[i].stLo < 0.1, "intervals narrower than 0.1");
	}
	/* a row with a NaN is left out, not propagated */
	fA[5] = NAN;
	ssSobol_Estimate(fA, fB, fAB, N, K, 0, 7, idx, &used, NULL);
	CHECK(used == N - 1 && isfinite(idx[0].s1), "NaN row left out (%ld rows)", used);
	free(a), free(b), free(fA), free(fB), free(fAB);

	/* the command on the analytic spring case of test_sensitivity (5 parameters) */
	char cmd[2048];
	FILE *f = fopen("sobol_springs.yaml", "w");
	if (f) {
		fprintf(f, "name: sobol_springs\ntime: {end: 0.4 s, output_step: 10 ms}\n"
		           "bodies:\n  - name: lower\n    mass: {nominal: 2000 kg, tol: 200 kg}\n"
		           "    inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2}\n"
		           "    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
		           "  - name: upper\n    mass: {nominal: 500 kg, tol: 50 kg}\n"
		           "    inertia: {Ix: 50 kg m^2, Iy: 200 kg m^2, Iz: 200 kg m^2}\n"
		           "    initial: {position: [3 m, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
		           "relative: [lower, upper]\nmechanisms:\n  - plugin: spring\n    name: springs\n    count: 3\n"
		           "    body_a: lower\n    body_b: upper\n    stiffness: {nominal: 22500 N/m, tol: 5 %%}\n"
		           "    stroke: 0.05 m\n    radius: 0 m\n    x_a: 2.5 m\n    x_b: -0.5 m\n");
		fclose(f);
	}
	snprintf(cmd, sizeof cmd, "rm -rf sobol_out && \"%s\" mc sobol_springs.yaml --sampling sobol -n 64 -o sobol_out "
	         "--outcome rel.final_speed > sobol_stdout.txt", SS_TOOL);
	CHECK(run(cmd) == 0, "mc --sampling sobol exits 0");
	CHECK(run("grep -q '\"runs\": 448' sobol_out/sensitivity.json") == 0, "N (k + 2) = 64 x 7 runs");
	CHECK(run("grep -q 'mechanisms.springs.stiffness\\[2\\]' sobol_out/sensitivity.json") == 0, "indices per copy");
	CHECK(run("grep -q 'plot .idx' sobol_out/figures/sobol_rel.final_speed.gp") == 0, "bar chart script");
	snprintf(cmd, sizeof cmd, "\"%s\" mc sobol_springs.yaml --sampling sobol -n 4 2>/dev/null", SS_TOOL);
	CHECK(run(cmd) == 2, "a base of 4: exit 2");
	if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
	return failures ? 1 : 0;
}
