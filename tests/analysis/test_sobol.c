/*
 * Sobol' indices: the estimators (Saltelli 2010 first order, Jansen total, bootstrap
 * intervals) on the Ishigami function f = sin x1 + a sin^2 x2 + b x3^4 sin x1, x_i uniform
 * on [-pi, pi], a = 7, b = 0.1, whose indices are known in closed form (Ishigami & Homma
 * 1990; Saltelli et al. 2008, 4.5):
 *     V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2,  V1 = (1 + b pi^4/5)^2 / 2,  V2 = a^2/8,
 *     V3 = 0,  V13 = 8 b^2 pi^8 / 225,  S_i = V_i / V,  ST1 = (V1 + V13)/V, ST2 = S2, ST3 = V13/V.
 * At N = 10^4 each analytic value must lie in its 95 % bootstrap interval, and the interval
 * must be narrower than 0.1 (so the check means something), for samples from the test's own
 * generator (splitmix64) and for the design's base samples (the two halves of the
 * digitally shifted Sobol' sequence); the sequence itself is checked for its net property
 * by counting points in cells. Then `mc --sampling sobol` on the analytic spring case: N
 * (k + 2) runs and sensitivity.json, the base samples it says it used, the fallback to
 * Latin hypercubes (a warning) beyond the sequence's 40 dimensions.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "analysis/sobol.h"

#include "sstcheck.h"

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

/* The estimators on the Ishigami function over base samples a, b (N x K, in [-pi, pi]):
 * every analytic index inside its bootstrap interval, intervals narrower than 0.1. */
static void checkIshigami(const char *what, const double *a, const double *b, long N)
{
	enum { K = 3 };
	double *fA = malloc(N * sizeof *fA), *fB = malloc(N * sizeof *fB), *fAB = malloc(K * N * sizeof *fAB);
	if (!fA || !fB || !fAB) {
		CHECK(0, "memory");
		free(fA), free(fB), free(fAB);
		return;
	}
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
	printf("%s: V %.4f (analytic %.4f)\n", what, var, V);
	for (int i = 0; i < K; ++i) {
		printf("  x%d: S1 %.4f [%.4f, %.4f] analytic %.4f; ST %.4f [%.4f, %.4f] analytic %.4f\n", i + 1, idx[i].s1,
		       idx[i].s1Lo, idx[i].s1Hi, s1[i], idx[i].st, idx[i].stLo, idx[i].stHi, st[i]);
		CHECK(idx[i].s1Lo <= s1[i] && s1[i] <= idx[i].s1Hi, "%s S%d: analytic %.4f outside [%.4f, %.4f]", what, i + 1,
		      s1[i], idx[i].s1Lo, idx[i].s1Hi);
		CHECK(idx[i].stLo <= st[i] && st[i] <= idx[i].stHi, "%s ST%d: analytic %.4f outside [%.4f, %.4f]", what, i + 1,
		      st[i], idx[i].stLo, idx[i].stHi);
		CHECK(idx[i].s1Hi - idx[i].s1Lo < 0.1 && idx[i].stHi - idx[i].stLo < 0.1, "intervals narrower than 0.1");
	}
	/* a row with a NaN is left out, not propagated */
	fA[5] = NAN;
	ssSobol_Estimate(fA, fB, fAB, N, K, 0, 7, idx, &used, NULL);
	CHECK(used == N - 1 && isfinite(idx[0].s1), "NaN row left out (%ld rows)", used);
	free(fA), free(fB), free(fAB);
}

/* The net property the Sobol' points must have (Sobol' 1967; a digital shift keeps it): of
 * the first 2^m points, every one-dimensional interval [i 2^-m, (i + 1) 2^-m) of every
 * coordinate holds exactly one, and for the first two coordinates (t = 0) every box of
 * 2^-a x 2^-(m - a) does too. Counted here, independently of GSL. */
static void checkNet(int dim, int m, uint64_t seed)
{
	long n = 1L << m;
	double *u = malloc((size_t)n * dim * sizeof *u);
	int *count = calloc((size_t)n, sizeof *count);
	if (!u || !count) {
		CHECK(0, "memory");
		free(u), free(count);
		return;
	}
	CHECK(ssSobol_SequencePoints(dim, n, seed, u) == 0, "the %d-dimensional sequence", dim);
	int bad1 = 0, bad2 = 0, outside = 0;
	for (int v = 0; v < dim; ++v) {
		memset(count, 0, (size_t)n * sizeof *count);
		for (long j = 0; j < n; ++j) {
			double x = u[(size_t)j * dim + v];
			outside += !(x > 0 && x < 1);
			long cell = (long)(x * n);
			if (cell >= 0 && cell < n) ++count[cell];
		}
		for (long c = 0; c < n; ++c) bad1 += count[c] != 1;
	}
	for (int a = 0; a <= m; ++a) {
		memset(count, 0, (size_t)n * sizeof *count);
		for (long j = 0; j < n; ++j) {
			long c0 = (long)(u[(size_t)j * dim] * (1L << a)), c1 = (long)(u[(size_t)j * dim + 1] * (1L << (m - a)));
			++count[c0 * (1L << (m - a)) + c1];
		}
		for (long c = 0; c < n; ++c) bad2 += count[c] != 1;
	}
	printf("sequence: %d dimensions, 2^%d points (seed %llu): %d coordinates outside (0, 1), %d one-dimensional and "
	       "%d two-dimensional cells not holding exactly one point\n",
	       dim, m, (unsigned long long)seed, outside, bad1, bad2);
	CHECK(outside == 0 && bad1 == 0 && bad2 == 0, "the net property (seed %llu)", (unsigned long long)seed);
	free(u), free(count);
}

int main(void)
{
	enum { K = 3 };
	const long N = 10000;
	double *a = malloc(N * K * sizeof *a), *b = malloc(N * K * sizeof *b);
	if (!a || !b) return 1;
	/* the samples this test has always drawn: a 95 % interval misses 1 time in 20, so with
	 * six indices about one stream in four misses one somewhere; this stream is kept as it
	 * was (another would need another fixed seed, never a wider tolerance) */
	for (long j = 0; j < N * K; ++j) a[j] = M_PI * (2 * uniform() - 1), b[j] = M_PI * (2 * uniform() - 1);
	checkIshigami("independent uniform samples (the test's own generator)", a, b, N);
	int haveSequence = ssSobol_SequenceMaxDim() >= 2 * K;
	if (haveSequence) {
		/* the design's base samples: A and B the two halves of one 6-dimensional point */
		double *u = malloc((size_t)N * 2 * K * sizeof *u);
		if (u && ssSobol_SequencePoints(2 * K, N, 11, u) == 0) {
			for (long j = 0; j < N; ++j)
				for (int i = 0; i < K; ++i) {
					a[j * K + i] = -M_PI + 2 * M_PI * u[(size_t)j * 2 * K + i];
					b[j * K + i] = -M_PI + 2 * M_PI * u[(size_t)j * 2 * K + K + i];
				}
			checkIshigami("Sobol' sequence base samples (digitally shifted)", a, b, N);
		} else {
			CHECK(0, "the 6-dimensional Sobol' sequence of 10^4 points");
		}
		free(u);
		checkNet(40, 10, 1);
		checkNet(7, 12, 12345);
		CHECK(ssSobol_SequencePoints(ssSobol_SequenceMaxDim() + 1, 4, 1, a) == -1, "beyond the sequence's dimensions: -1");
	} else {
		printf("skipped: no Sobol' sequence in this build (GSL not found)\n");
	}
	free(a), free(b);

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
	if (haveSequence)
		CHECK(run("grep -q '\"base_samples\": \"sobol\"' sobol_out/sensitivity.json") == 0,
		      "5 parameters: the Sobol' sequence by default");
	/* runs.csv: one row per run in mc's format; a run of the design (AB_2, row 3: index
	 * 2 N + 2 N + 3 = 259) replays through run --case runs.csv:I to the same row bit for bit
	 * (every number %.17g), the index column aside */
	CHECK(run("test $(wc -l < sobol_out/runs.csv) -eq 449 && head -1 sobol_out/runs.csv | grep -q '^index,status,'") == 0,
	      "runs.csv: the header and 448 rows");
	snprintf(cmd, sizeof cmd, "rm -rf sobol_replay && \"%s\" run sobol_springs.yaml --case sobol_out/runs.csv:259 "
	         "-o sobol_replay --quiet && tail -1 sobol_replay/case.csv | cut -d, -f2- > sobol_replayed.txt && "
	         "grep '^259,' sobol_out/runs.csv | cut -d, -f2- > sobol_design.txt && test -s sobol_design.txt && "
	         "cmp sobol_replayed.txt sobol_design.txt", SS_TOOL);
	CHECK(run(cmd) == 0, "run 259 of the design replays exactly with run --case runs.csv:259");
	snprintf(cmd, sizeof cmd, "\"%s\" run sobol_springs.yaml --case sobol_out/runs.csv:448 -o sobol_replay --quiet "
	         "2> sobol_replay_err.txt", SS_TOOL);
	CHECK(run(cmd) == 2 && run("grep -q 'runs.csv:449:1: .*no run with index 448' sobol_replay_err.txt") == 0,
	      "a run the design does not have: exit 2, located");
	snprintf(cmd, sizeof cmd, "rm -rf sobol_lhs && \"%s\" mc sobol_springs.yaml --sampling sobol -n 16 --base lhs "
	         "-o sobol_lhs --outcome rel.final_speed --quiet", SS_TOOL);
	CHECK(run(cmd) == 0 && run("grep -q '\"base_samples\": \"lhs\"' sobol_lhs/sensitivity.json") == 0,
	      "--base lhs: Latin hypercubes");
	/* 21 stiffness copies and two masses: 2 x 23 dimensions, beyond the sequence's 40 */
	f = fopen("sobol_many.yaml", "w");
	if (f) {
		fprintf(f, "name: sobol_many\ntime: {end: 0.2 s, output_step: 20 ms}\n"
		           "bodies:\n  - name: lower\n    mass: {nominal: 2000 kg, tol: 200 kg}\n"
		           "    inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2}\n"
		           "    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
		           "  - name: upper\n    mass: {nominal: 500 kg, tol: 50 kg}\n"
		           "    inertia: {Ix: 50 kg m^2, Iy: 200 kg m^2, Iz: 200 kg m^2}\n"
		           "    initial: {position: [3 m, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
		           "relative: [lower, upper]\nmechanisms:\n  - plugin: spring\n    name: springs\n    count: 21\n"
		           "    body_a: lower\n    body_b: upper\n    stiffness: {nominal: 3000 N/m, tol: 5 %%}\n"
		           "    stroke: 0.05 m\n    radius: 0 m\n    x_a: 2.5 m\n    x_b: -0.5 m\n");
		fclose(f);
	}
	snprintf(cmd, sizeof cmd, "\"%s\" mc sobol_many.yaml --sampling sobol -n 16 --base sobol -o sobol_many "
	         "2> sobol_many_err.txt", SS_TOOL);
	CHECK(run(cmd) == 2 && run("grep -q 'use --base lhs' sobol_many_err.txt") == 0,
	      "--base sobol beyond the sequence's dimensions: exit 2, saying why");
	snprintf(cmd, sizeof cmd, "rm -rf sobol_many && \"%s\" mc sobol_many.yaml --sampling sobol -n 16 -o sobol_many "
	         "--outcome rel.final_speed --quiet 2> sobol_many_err.txt", SS_TOOL);
	CHECK(run(cmd) == 0 && run("grep -q 'Latin hypercubes instead' sobol_many_err.txt") == 0 &&
	          run("grep -q '\"base_samples\": \"lhs\"' sobol_many/sensitivity.json") == 0,
	      "by default beyond the sequence's dimensions: Latin hypercubes with a warning");
	if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
	return failures ? 1 : 0;
}
