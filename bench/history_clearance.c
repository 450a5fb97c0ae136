/*
 * Benchmark: what history.csv's clearance column costs a `stagesep run` (one nominal run,
 * history written to /dev/null as `run` formats it), the column made four ways, interleaved
 * run by run so that the machine's load falls on all of them alike. The rows go to a counter,
 * not printed, so that the differences are the clearance column's alone (the first line,
 * `printed`, is a whole `run`'s cost: the certified column printed to /dev/null at %.12g):
 *   none       no recorder (no history at all: the physics and the outcome)
 *   quadratic  the recorder without a clearance tolerance: the quadratic through each queried
 *              step's values (history.csv before results_history_clearance)
 *   certified  the recorder `run` uses (ssCsvRecorder_Make): a query certified to
 *              SS_SAMPLE_CLEARANCE_TOLERANCE at every sample
 *   exact      ssSim_SetSampleClearance(EXACT): an exact query at every sample
 * Prints the median and best wall time of each and the sample queries a run made. Not a
 * test (shared machines are noisy: compare within one run).
 *
 *   bench_history_clearance [RUNS] [SCENARIO...]   (default 21 runs of every example)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "output/runfolder.h"
#include "plugin/registry.h"
#include "scenario/scenario.h"
#include "sim/sim.h"

static double now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int byValue(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

enum { WAYS = 5 };
static const char *const kWay[WAYS] = {"printed", "none", "quadratic", "certified", "exact"};

static int countRow(void *context, const double *values)
{
	(void)values;
	++*(long *)context;
	return 0;
}

static void bench(const char *path, int runs)
{
	ssDiag d;
	ssDiag_Init(&d);
	ssRegistry *reg = ssCreateRegistry(1);
	ssScenario *s = ssLoadScenario(path, reg, &d);
	if (!s) {
		ssDiag_Print(&d, stderr);
		exit(1);
	}
	FILE *devnull = fopen("/dev/null", "w");
	double *times = malloc(sizeof(double) * (size_t)(WAYS * runs));
	long queries[WAYS] = {0}, rows = 0;
	for (int i = 0; i < runs; ++i)
		for (int w = 0; w < WAYS; ++w) {
			ssCsvRecorder csv;
			ssRecorder rec = ssCsvRecorder_Make(&csv, devnull, 12);
			long counted = 0;
			if (w > 0) { /* the recorder `run` uses, its rows counted instead of printed */
				rec.context = &counted;
				rec.header = NULL;
				rec.row = countRow;
			}
			if (w == 2) rec.clearanceTolerance = 0;
			ssRunOptions opt = ssDefaultRunOptions();
			opt.quiet = 1;
			ssRunOutcome out;
			ssSim_SetSampleClearance(w == 4 ? SS_SAMPLE_CLEARANCE_EXACT : SS_SAMPLE_CLEARANCE_FAST);
			double a = now();
			int rc = ssSimulate(s, &opt, w == 1 ? NULL : &rec, &out, &d);
			times[w * runs + i] = now() - a;
			ssSim_SetSampleClearance(SS_SAMPLE_CLEARANCE_FAST);
			if (rc != 0 || out.status != SS_RUN_OK) {
				ssDiag_Print(&d, stderr);
				fprintf(stderr, "%s: run failed: %s\n", path, out.message);
				exit(1);
			}
			queries[w] = out.work.sampleQueries;
			if (w == 3) rows = counted;
		}
	const char *name = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
	printf("%s (%ld samples)\n", name, rows);
	double medianNone = 0;
	for (int w = 0; w < WAYS; ++w) {
		double *t = times + w * runs;
		qsort(t, (size_t)runs, sizeof *t, byValue);
		double median = t[runs / 2];
		if (w == 0) { /* printed: before none */
			printf("  %-10s median %8.3f ms  best %8.3f ms  (a whole run with history.csv)\n", kWay[w], median * 1e3,
			       t[0] * 1e3);
			continue;
		}
		if (w == 1) medianNone = median;
		printf("  %-10s median %8.3f ms  best %8.3f ms  (+%7.3f ms over none)  sample queries %6ld\n", kWay[w],
		       median * 1e3, t[0] * 1e3, (median - medianNone) * 1e3, queries[w]);
	}
	free(times);
	fclose(devnull);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssDiag_Free(&d);
}

int main(int argc, char **argv)
{
	int runs = argc > 1 ? atoi(argv[1]) : 21;
	if (runs < 1) runs = 1;
	if (argc > 2) {
		for (int i = 2; i < argc; ++i) bench(argv[i], runs);
		return 0;
	}
	const char *examples[] = {"paper_cold", "paper_spring", "paper_hot", "fairing",
	                          "guided_spring", "recontact", "rare_recontact", "strapon"};
	for (size_t i = 0; i < sizeof examples / sizeof *examples; ++i) {
		char path[512];
		snprintf(path, sizeof path, "%s/examples/%s.yaml", SS_SOURCE_DIR, examples[i]);
		bench(path, runs);
	}
	return 0;
}
