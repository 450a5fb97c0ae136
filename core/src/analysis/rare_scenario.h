/*
 * stagesep rare on a scenario (issue 17, docs/rare_events.md): the limit state of one
 * requirement, g(u) = the requirement's margin (ssRunOutcome.requirementMargin, SI) of the
 * run at the dispersion values of standard normal point u (mc/stdnormal.h), evaluated
 * through ssMc_RunAtValues (the per-run function of a campaign); the journal of every run
 * (samples.csv, which --resume reads back), the failing runs with their inputs
 * (failures.csv), rare.json, levels.csv, the figure of the estimate per level and
 * report.md.
 */
#ifndef SS_RARE_SCENARIO_H
#define SS_RARE_SCENARIO_H

#include <stdio.h>

#include "analysis/rare.h"
#include "scenario/scenario.h"
#include "util/diag.h"

typedef struct ssRareScenarioOptions {
	const char *requirement; /**< name; NULL: the scenario's only requirement */
	ssRareOptions estimator;
	const char *outDir;
	int resume;              /**< reuse the runs of samples.csv in outDir (same seed, method,
	                              scenario and requirement), run only the missing ones */
	int progress;            /**< 1: a line per batch on stderr */
	int render;              /**< render the figure with gnuplot (0: script only) */
	int jobs;                /**< workers for each batch of runs (ssMc_RunPoints, MPI ranks
	                              included); 1 without MPI ranks: in this process */
} ssRareScenarioOptions;

typedef struct ssRareScenarioResult {
	ssRareResult estimate;
	int requirement;         /**< index in the scenario */
	long reusedRuns;         /**< runs taken from the journal (--resume) */
	int figureRendered;
	char verdict[256];       /**< "P(fail) = 2.1e-06, CoV 0.28, 6000 runs, subset simulation" */
} ssRareScenarioResult;

/**
 * Runs the analysis and writes its files. Returns 0 (res filled; res->estimate.converged
 * tells whether the method met its criterion), 1 when interrupted (SIGINT/SIGTERM; the
 * journal holds every finished run, --resume continues), -1 on bad input or I/O (diag).
 */
int ssRare_RunScenario(ssScenario *s, const ssRareScenarioOptions *opt,
                       ssRareScenarioResult *res, ssDiag *diag);

void ssRare_FreeScenarioResult(ssRareScenarioResult *res);

#endif
