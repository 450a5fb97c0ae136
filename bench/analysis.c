/*
 * Benchmark of the analysis methods (issue 11) on a scenario (default
 * examples/paper_cold.yaml): runs used and wall time of the partial-derivative budget
 * (sensitivity), the worst case of every requirement (worstcase) and a Sobol' design of
 * base N (default 2^10 = 1024: N (k + 2) runs), each over the campaign's workers
 * (jobs: default 0, one per core). Prints figures; not a test. First, without any run: the
 * spread of the Sobol' estimators on the Ishigami function over 50 seeds, with the Sobol'
 * sequence and with Latin hypercube base samples at the same N (the reason for the sequence).
 *
 *   bench_analysis [SCENARIO] [SOBOL_BASE] [JOBS]
 *   bench_analysis --base-spread          (the Ishigami comparison alone)
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "analysis/anaout.h"
#include "analysis/sensitivity.h"
#include "analysis/sobol.h"
#include "analysis/worstcase.h"
#include "mc/mc.h"
#include "plugin/registry.h"
#include "scenario/scenario.h"

static double cpuSeconds(void) { return (double)clock() / CLOCKS_PER_SEC; }

/* ---- the base samples: estimator spread on the Ishigami function ---------------------- */

static double ishigami(const double *x) { return sin(x[0]) + 7.0 * pow(sin(x[1]), 2) + 0.1 * pow(x[2], 4) * sin(x[0]); }

/* A Latin hypercube of N points in 2 K dimensions (each coordinate: one point per stratum
 * of width 1/N, strata in a random order, uniform within), from seed: the textbook design,
 * as mc's sampler draws it (mc/sample.c) */
static void latinHypercube(int dim, long N, uint64_t seed, double *u)
{
	for (int v = 0; v < dim; ++v)
		for (long j = 0; j < N; ++j) {
			uint64_t w[4];
			ssMc_Philox(seed, 0x62656e63686c6873ULL, (uint64_t)v, (uint64_t)j, 0, 0, w);
			u[(size_t)j * dim + v] = ((double)ssMc_Permute(seed, (uint64_t)v, 0, (uint64_t)j, (uint64_t)N) + ssMc_U01(w[0])) / N;
		}
}

/* sd over `reps` seeds of the six Ishigami indices (S1..S3, ST1..ST3) at base N */
static int ishigamiSpread(int sequence, long N, int reps, double sd[6])
{
	enum { K = 3 };
	double *u = malloc((size_t)N * 2 * K * sizeof *u), *f = malloc((size_t)N * (K + 2) * sizeof *f);
	double sum[6] = {0}, sum2[6] = {0};
	int rc = u && f ? 0 : -1;
	for (int r = 0; r < reps && rc == 0; ++r) {
		uint64_t seed = 1000 + (uint64_t)r;
		if (sequence) {
			if (ssSobol_SequencePoints(2 * K, N, seed, u) != 0) rc = -1;
		} else {
			latinHypercube(2 * K, N, seed, u);
		}
		for (long j = 0; j < N && rc == 0; ++j) {
			double a[K], b[K], x[K];
			for (int i = 0; i < K; ++i) {
				a[i] = M_PI * (2 * u[(size_t)j * 2 * K + i] - 1);
				b[i] = M_PI * (2 * u[(size_t)j * 2 * K + K + i] - 1);
			}
			f[j] = ishigami(a);
			f[N + j] = ishigami(b);
			for (int i = 0; i < K; ++i) {
				memcpy(x, a, sizeof x);
				x[i] = b[i];
				f[(2 + i) * N + j] = ishigami(x);
			}
		}
		ssSobolIndex idx[K];
		if (rc == 0 && ssSobol_Estimate(f, f + N, f + 2 * N, N, K, 0, 1, idx, NULL, NULL) != 0) rc = -1;
		for (int i = 0; i < K && rc == 0; ++i) {
			double v[2] = {idx[i].s1, idx[i].st};
			for (int q = 0; q < 2; ++q) {
				sum[3 * q + i] += v[q];
				sum2[3 * q + i] += v[q] * v[q];
			}
		}
	}
	for (int i = 0; i < 6; ++i) sd[i] = sqrt(fmax(0.0, (sum2[i] - sum[i] * sum[i] / reps) / (reps - 1)));
	free(u), free(f);
	return rc;
}

static void baseSpread(void)
{
	if (ssSobol_SequenceMaxDim() < 6) {
		printf("base samples: no Sobol' sequence in this build (GSL not found): no comparison\n");
		return;
	}
	enum { REPS = 50 };
	printf("Sobol' estimators on the Ishigami function (a = 7, b = 0.1): sd of each index over %d seeds\n", REPS);
	printf("%-6s %-28s %8s %8s %8s %8s %8s %8s\n", "N", "base samples", "S1", "S2", "S3", "ST1", "ST2", "ST3");
	static const long bases[] = {256, 1024, 4096};
	for (int n = 0; n < 3; ++n)
		for (int sequence = 0; sequence < 2; ++sequence) {
			double sd[6];
			if (ishigamiSpread(sequence, bases[n], REPS, sd) != 0) {
				printf("%-6ld %-28s (failed)\n", bases[n], sequence ? "Sobol' sequence" : "Latin hypercubes");
				continue;
			}
			printf("%-6ld %-28s %8.4f %8.4f %8.4f %8.4f %8.4f %8.4f\n", bases[n],
			       sequence ? "Sobol' sequence (shifted)" : "Latin hypercubes", sd[0], sd[1], sd[2], sd[3], sd[4],
			       sd[5]);
		}
}

int main(int argc, char **argv)
{
	if (argc > 1 && !strcmp(argv[1], "--base-spread")) { /* the estimator spread alone (no run) */
		baseSpread();
		return 0;
	}
	const char *path = argc > 1 ? argv[1] : SS_SOURCE_DIR "/examples/paper_cold.yaml";
	long base = argc > 2 ? atol(argv[2]) : 1024;
	int jobs = argc > 3 ? atoi(argv[3]) : 0;
	ssAna_SetJobs(jobs);
	ssRegistry *reg = ssCreateRegistry(1);
	ssDiag d;
	ssDiag_Init(&d);
	ssScenario *s = ssLoadScenario(path, reg, &d);
	ssDiag_Print(&d, stderr);
	ssDiag_Free(&d);
	if (!s) {
		ssRegistry_Destroy(reg);
		return 2;
	}
	baseSpread();
	printf("\n");
	printf("bench_analysis: %s, %d dispersions, %d requirements, jobs %d (0: one per core)\n", path,
	       s->dispersionCount, s->requirementCount, jobs);
	printf("%-34s %10s %10s %12s %14s\n", "method", "runs", "failed", "wall [s]", "wall/run [ms]");

	double t0 = ssAna_Now(), c0 = cpuSeconds();
	ssSensResult sr;
	ssDiag_Init(&d);
	int rc = ssSens_Compute(s, NULL, 0, 0.1, &sr, &d);
	ssDiag_Free(&d);
	double w = (ssAna_Now() - t0) / 1e3;
	if (rc >= 0)
		printf("%-34s %10ld %10ld %12.2f %14.3f\n", "sensitivity (1 + 4 P)", sr.runs, sr.failedRuns, w,
		       1e3 * w / (double)sr.runs);
	ssSens_Free(&sr);

	t0 = ssAna_Now();
	ssWcResult wr;
	ssDiag_Init(&d);
	rc = ssWc_Compute(s, NULL, &wr, &d);
	ssDiag_Free(&d);
	w = (ssAna_Now() - t0) / 1e3;
	if (rc >= 0)
		printf("%-34s %10ld %10ld %12.2f %14.3f\n", "worstcase (tolerance range)", wr.runs, wr.failedRuns, w,
		       1e3 * w / (double)wr.runs);
	ssWc_Free(&wr);

	t0 = ssAna_Now();
	ssSobolResult so;
	ssSobolOptions sopt;
	ssSobol_DefaultOptions(&sopt);
	sopt.base = base;
	ssDiag_Init(&d);
	rc = ssSobol_Run(s, &sopt, NULL, 0, &so, &d);
	ssDiag_Free(&d);
	w = (ssAna_Now() - t0) / 1e3;
	char label[64];
	snprintf(label, sizeof label, "sobol N = %ld (N (k + 2))", base);
	if (rc >= 0)
		printf("%-34s %10ld %10ld %12.2f %14.3f\n", label, so.runs, so.failedRuns, w, 1e3 * w / (double)so.runs);
	ssSobol_Free(&so);
	printf("(CPU of this process, without the workers: %.2f s)\n", cpuSeconds() - c0);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	return 0;
}
