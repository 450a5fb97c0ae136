/*
 * Screening an existing campaign (issue 11; docs/analysis.md): which inputs drive each
 * outcome, by rank regression (Spearman, standardised rank regression coefficients SRRC,
 * partial rank correlation coefficients PRCC, R^2 of the rank regression), and for each
 * requirement with failures which inputs separate failing from passing runs (Mann-Whitney
 * rank-sum: AUC = P(x of a failing run > x of a passing run), z, two-sided p). Works on
 * runs.csv alone, no run is made.
 */
#ifndef SS_SCREEN_H
#define SS_SCREEN_H

#include <stdio.h>

#include "report/csvtable.h"

typedef struct ssScreenOutcome {
	int column;
	long rows;
	double r2;              /**< of the rank regression on every input */
	double *spearman, *srrc, *prcc; /**< per input */
} ssScreenOutcome;

typedef struct ssScreenRequirement {
	int column;             /**< req.<name> */
	long fail, pass;
	double *auc, *z, *p;    /**< per input */
	double *failMedian, *passMedian;
} ssScreenRequirement;

typedef struct ssScreenResult {
	int inputCount;
	int *inputs;            /**< runs.csv columns of the sampled inputs */
	int outcomeCount;
	ssScreenOutcome *outcomes;
	int requirementCount;
	ssScreenRequirement *requirements;
	long rows, okRows;
} ssScreenResult;

/** Screens table t (a runs.csv): outcomes by column name (names NULL: every value.* column,
 *  min_clearance, each max_tipoff, rel.final_distance, rel.final_speed). Returns 0, -1 with
 *  why (no sampled input, an unknown outcome). */
int ssScreen_Compute(const ssCsvTable *t, const char *const *names, int nameCount, ssScreenResult *res,
                     char *why, size_t whySize);
/** DIR/screening.csv and DIR/failures.csv. 0 or -1 (errno). */
int ssScreen_Write(const ssCsvTable *t, const ssScreenResult *res, const char *dir);
void ssScreen_Print(const ssCsvTable *t, const ssScreenResult *res, FILE *out);
void ssScreen_Free(ssScreenResult *res);

#endif
