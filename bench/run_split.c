/*
 * Per-run cost split of a Monte Carlo run as a worker does it (issue 12): for each scenario
 * (default examples/paper_cold.yaml and examples/paper_spring.yaml) R dispersed runs through
 * ssMc_RunOne, CPU time per run with the geometry and with it taken away (the physics), the
 * clearance queries per run and their share (profiling on: the queries' own time), the
 * contact paths used per run (ssGeometryStats is per geometry object, so these are counted
 * by the run outcome's work record: queries, skipped steps). CPU time: the machine is shared.
 * Campaign-level figures (runs/s with 1 and 2 workers, IPC and driver) are bench_mc's.
 *
 *   bench_run_split [RUNS] [SCENARIO...]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "mc/mc.h"
#include "plugin/registry.h"
#include "scenario/scenario.h"
#include "sim/sim.h"

#include "benchutil.h"

typedef struct RunOf {
	ssScenario *s;
	ssDiag *d;
} RunOf;

/* one dispersed run as a worker makes it, without a recorder */
static void runOne(void *context, long i, long runs, ssRunOutcome *out)
{
	const RunOf *r = context;
	char *row = NULL;
	if (ssMc_RunOne(r->s, r->s->mcSeed, i, runs, r->s->mcSampling, NULL, out, &row, r->d) != 0 || out->status != SS_RUN_OK) {
		fprintf(stderr, "run %ld failed: %s\n", i, out->message);
		exit(1);
	}
	free(row);
}

/* CPU s per run over runs (least of 3 repetitions); work summed over one repetition */
static double perRun(ssScenario *s, long runs, ssClearanceWork *work, ssDiag *d)
{
	RunOf r = {s, d};
	return ssBench_PerRun(3, runs, runOne, &r, work);
}

static void split(const char *path, long runs)
{
	ssDiag d;
	ssDiag_Init(&d);
	ssRegistry *reg = ssCreateRegistry(1);
	ssScenario *s = ssLoadScenario(path, reg, &d);
	if (!s) {
		ssDiag_Print(&d, stderr);
		exit(1);
	}
	ssClearanceWork w;
	ssSim_SetProfiling(0);
	double tGeo = perRun(s, runs, &w, &d);
	ssSim_SetProfiling(1);
	ssClearanceWork wp;
	perRun(s, runs, &wp, &d);
	ssSim_SetProfiling(0);
	int keep[SS_MAX_BODIES];
	for (int b = 0; b < s->bodyCount; ++b) {
		keep[b] = s->bodies[b].partCount;
		s->bodies[b].partCount = 0;
	}
	double tNo = perRun(s, runs, NULL, &d);
	for (int b = 0; b < s->bodyCount; ++b) s->bodies[b].partCount = keep[b];
	double q = (double)w.queries / (double)runs;
	printf("%s, %ld dispersed runs (CPU, least of 3):\n", path, runs);
	printf("  run with geometry %.3f ms, without %.3f ms (physics): ratio %.2f, clearance %.3f ms per run\n", tGeo * 1e3,
	       tNo * 1e3, tGeo / tNo, (tGeo - tNo) * 1e3);
	printf("  %.0f queries per run (%.0f for output samples), %.1f us per query (run difference / queries;"
	       " profiled: %.1f us), %.0f %% of %ld steps skipped\n",
	       q, (double)w.sampleQueries / (double)runs, q > 0 ? 1e6 * (tGeo - tNo) / q : 0.0,
	       wp.queries > 0 ? 1e6 * wp.querySeconds / (double)wp.queries : 0.0,
	       w.steps ? 100.0 * (double)w.skippedSteps / (double)w.steps : 0.0, w.steps / runs);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssDiag_Free(&d);
}

int main(int argc, char **argv)
{
	long runs = argc > 1 ? atol(argv[1]) : 100;
	if (argc > 2) {
		for (int i = 2; i < argc; ++i) split(argv[i], runs);
	} else {
		split(SS_SOURCE_DIR "/examples/paper_cold.yaml", runs);
		split(SS_SOURCE_DIR "/examples/paper_spring.yaml", runs);
	}
	return 0;
}
