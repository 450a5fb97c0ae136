/*
 * `stagesep compare`: several scenarios (mechanisms on one vehicle) side by side. Each
 * scenario gets its own run folder DIR/<name>/ (history.csv, summary.json, written by
 * ssWriteRunFolder exactly as `stagesep run` does) and, with a Monte Carlo size, its
 * campaign in DIR/<name>/mc/ (ssMc_RunCampaign). report/compare_tables.h then tabulates
 * them: DIR/compare.csv, DIR/compare.md and the terminal table.
 */
#ifndef SS_COMPARE_H
#define SS_COMPARE_H

#include <stdint.h>
#include <stdio.h>

#include "report/compare_tables.h" /* SS_COMPARE_MAX */
#include "scenario/scenario.h"
#include "util/diag.h"

typedef struct ssCompareOptions {
	int count;                 /**< scenarios (2 .. SS_COMPARE_MAX; 1 is allowed) */
	const char *const *paths;  /**< scenario files */
	const char *outDir;        /**< result folder */
	long mcRuns;               /**< > 0: also a Monte Carlo campaign of this size per scenario */
	int haveSeed;              /**< 1: seed below, else each scenario's monte_carlo.seed */
	uint64_t seed;
	int jobs;                  /**< campaign workers (<= 0: one per core) */
	FILE *table;               /**< aligned table (NULL: none) */
	FILE *log;                 /**< progress and warnings (NULL: none) */
} ssCompareOptions;

typedef struct ssCompareResult {
	int scenarios;
	int failedRuns;            /**< nominal runs that failed or could not start */
	int requirementsNotMet;    /**< scenarios with a requirement not met (nominal or in a campaign) */
	int vehicleDifferences;    /**< scenarios whose vehicle differs from the first one's */
	int campaignsFailed;
	int folderRefused;         /**< 1: a result folder could not be made or was in use (exit 2, as run) */
	int interruptSignal;       /**< SIGINT or SIGTERM when a campaign was interrupted, else 0 */
	char interruptedName[64];  /**< the scenario whose campaign was interrupted */
	long interruptedRuns;      /**< runs that campaign had done (in its runs.csv) */
	char interruptedDir[512];  /**< that campaign's folder (DIR/<name>/mc) */
} ssCompareResult;

/** Runs the comparison. Returns 0 when the tables were written, 2 when SIGINT or SIGTERM
 *  interrupted a campaign (res says which; the scenarios after it are not run and no
 *  tables are written), -1 on bad input, I/O failure or a result folder another stagesep
 *  holds (diag; a scenario that does not parse is bad input). The result folder and each
 *  scenario's run folder are locked as `stagesep run` locks its folder. */
int ssCompare_Run(const ssCompareOptions *opt, ssCompareResult *res, ssDiag *diag);

/**
 * Compares the vehicles of two scenarios: the bodies (count, names, mass, inertia tensor)
 * and their geometry (parts: shape, dimensions, placement). Numbers are equal when they
 * agree to 1e-9 relative (the same value written in other units converts with rounding).
 * Returns the number of differences and describes the first ones in msg ("; "-separated).
 */
int ssCompare_VehicleDiff(const ssScenario *a, const ssScenario *b, char *msg, size_t size);

#endif
