/*
 * The tables of `stagesep compare` from runs already made (compare/compare.c makes them):
 * DIR/compare.csv (one row per scenario, SI, %.17g), DIR/compare.md and an aligned table on
 * the terminal (paper units: deg, deg/s, cm).
 */
#ifndef SS_COMPARE_TABLES_H
#define SS_COMPARE_TABLES_H

#include <stdint.h>
#include <stdio.h>

#include "report/csvtable.h"
#include "scenario/scenario.h"
#include "sim/sim.h"
#include "util/diag.h"

/** Scenarios in one comparison, at most. */
#define SS_COMPARE_MAX 16

/** One scenario of a comparison and what was made of it. Filled by the caller, read only. */
typedef struct ssCompareEntry {
	const char *path;  /**< the scenario file */
	ssScenario *s;     /**< the parsed scenario (owned by the caller) */
	char name[128];    /**< the scenario's name in the tables, unique */
	char folder[160];  /**< its run folder's name inside outDir, unique */
	char *dir;        /**< outDir/folder (owned by the caller) */
	int ran;          /**< 1: the nominal run's folder was written, out is valid */
	ssRunOutcome out; /**< the nominal run's outcome */
	int mcDone;       /**< 1: the campaign finished and runs is its runs.csv */
	ssCsvTable runs;
} ssCompareEntry;

/** What the tables say about the campaigns. */
typedef struct ssCompareTablesSpec {
	const char *outDir;  /**< where compare.csv and compare.md go */
	long mcRuns;         /**< > 0: the campaigns' size (their section is written) */
	int haveSeed;        /**< 1: the seed below was given for every campaign */
	uint64_t seed;
	FILE *table;         /**< the aligned terminal table (NULL: none) */
} ssCompareTablesSpec;

/** Writes compare.csv, compare.md and (spec->table) the terminal table for the n entries;
 *  warn: the vehicle differences to state (nwarn of them). Returns 0, or -1 with diag. */
int ssCompareTables_Write(const ssCompareEntry *e, int n, const ssCompareTablesSpec *spec, char warn[][512], int nwarn,
                          ssDiag *diag);

#endif
