/*
 * stagesep rare on a scenario (issue 17, docs/rare_events.md): the limit state of one
 * requirement, g(u) = the requirement's margin (ssRunOutcome.requirementMargin, SI) of the
 * run at the dispersion values of standard normal point u (mc/stdnormal.h), evaluated
 * through ssMc_RunAtValues (the per-run function of a campaign); the journal of every run
 * (samples.csv, which --resume reads back), the failing runs with their inputs
 * (failures.csv), rare.json, levels.csv, rare.md (the analysis' text), then the figure of
 * the estimate per level and report.md as `stagesep plot DIR` makes them (report/rareplot.c).
 */
#ifndef SS_RARE_SCENARIO_H
#define SS_RARE_SCENARIO_H

#include <stdio.h>

#include "analysis/rare.h"
#include "scenario/scenario.h"
#include "util/diag.h"
#include "util/message.h"

typedef struct ssRareScenarioOptions {
	const char *requirement; /**< name; NULL: the scenario's only requirement */
	ssRareOptions estimator;
	const char *outDir;
	int resume;              /**< reuse the runs of samples.csv in outDir (same seed, method,
	                              scenario and requirement), run only the missing ones */
	int progress;            /**< 1: a progress line per batch to log */
	ssMessageLog log;        /**< where the progress line goes (the library prints nothing) */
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
int ssRare_RunScenario(const ssScenario *s, const ssRareScenarioOptions *opt,
                       ssRareScenarioResult *res, ssDiag *diag);

void ssRare_FreeScenarioResult(ssRareScenarioResult *res);

/**
 * One run of an analysis' journal, to replay it (`stagesep run SCENARIO --replay DIR:TAG`,
 * `stagesep rare --replay TAG`): finds the row of dir/samples.csv whose first four fields
 * are tag ("S,3,12,7", "F,1,-1,0", "I,0,41,0") and gives its parameter values (SI, the
 * dispersions of s in their order: values[k] for dispersion k) and its margin (SI; NaN for a
 * failed run). The row's values columns must name s's dispersions (another scenario's
 * journal is refused); a journal of another version of the file (dir/resume.key's
 * scenario_sha256) is a warning. Returns 0, or -1 with a message in diag naming the file.
 */
int ssRare_ReadJournalRun(const char *dir, const char *tag, const ssScenario *s, double *values,
                          double *margin, ssDiag *diag);

#endif
