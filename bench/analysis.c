/*
 * Benchmark of the analysis methods (issue 11) on a scenario (default
 * examples/paper_cold.yaml): runs used and wall time of the partial-derivative budget
 * (sensitivity), the worst case of every requirement (worstcase) and a Sobol' design of
 * base N (default 2^10 = 1024: N (k + 2) runs), each over the campaign's workers
 * (jobs: default 0, one per core). Prints figures; not a test.
 *
 *   bench_analysis [SCENARIO] [SOBOL_BASE] [JOBS]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "analysis/anaout.h"
#include "analysis/sensitivity.h"
#include "analysis/sobol.h"
#include "analysis/worstcase.h"
#include "plugin/registry.h"
#include "scenario/scenario.h"

static double cpuSeconds(void) { return (double)clock() / CLOCKS_PER_SEC; }

int main(int argc, char **argv)
{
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
	ssDiag_Init(&d);
	rc = ssSobol_Run(s, base, 1, 200, NULL, 0, &so, &d);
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
