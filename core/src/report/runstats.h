/* Statistics of a Monte Carlo runs.csv table (the layout of mc/row.c): moments of an outcome
 * column over the successful runs, and failure counts with Clopper-Pearson intervals. */
#ifndef SS_RUNSTATS_H
#define SS_RUNSTATS_H

#include "mc/mc.h"
#include "report/csvtable.h"

/** Moments of column col over the rows whose status is "ok" (NaN cells ignored). The run
 *  index comes from the "index" column (row number when absent). */
void ssRunStats_Column(const ssCsvTable *runs, int col, ssMoments *m);

typedef struct ssFailureStats {
	long runs;        /**< rows */
	long failedRuns;  /**< status != ok */
	long failures;    /**< failed runs plus runs that violated a requirement */
	double p, lo, hi; /**< failures / runs, two-sided 95 % Clopper-Pearson interval */
} ssFailureStats;

/** Failure probability: a run fails when its status is not ok or any req.* column says
 *  "fail". reqCol >= 0: only that requirement column (a failed run, which has no verdict,
 *  counts as not meeting it). */
void ssRunStats_Failures(const ssCsvTable *runs, int reqCol, ssFailureStats *f);

/** 1 when the row's status is "ok". */
int ssRunStats_RowOk(const ssCsvTable *runs, int row);

#endif
