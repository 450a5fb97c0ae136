/*
 * Worst case of each requirement within K sigma (issue 11; docs/analysis.md): the paper's
 * "every parameter at its most adverse value, the worst combination". Start: the
 * sign-stacked corner (each parameter at the end of its range where the requirement's
 * margin is lower, judged one parameter at a time); then a bounded pattern search inside the
 * box, because the response is not linear; then, for a requirement that fails only at the
 * worst case, the sigma level where it starts to fail (bisection on K along the worst
 * direction). Every run goes through ssAna_RunPoints (the per-run function of mc), so the
 * worst case replays exactly with `stagesep run SCENARIO --case worstcase.yaml`.
 */
#ifndef SS_WORSTCASE_H
#define SS_WORSTCASE_H

#include <stdio.h>

#include "analysis/sensitivity.h"
#include "scenario/scenario.h"
#include "util/diag.h"

/** Local-search runs per active parameter of a requirement (the default budget). */
#define SS_WC_RUNS_PER_ACTIVE 20L
/** A parameter whose effect alone on a requirement's margin (either end against the
 *  nominal) is below this fraction of the largest one stays at its corner end. */
#define SS_WC_ACTIVE_FRACTION 1e-3

typedef struct ssWcOptions {
	double sigma;      /**< K; <= 0: each parameter's own tolerance (its sigma level) */
	long maxRuns;      /**< local-search runs per requirement; <= 0: SS_WC_RUNS_PER_ACTIVE per
	                        active parameter */
	double minStep;    /**< smallest search step as a fraction of a parameter's range (1/64) */
} ssWcOptions;

void ssWc_DefaultOptions(ssWcOptions *o);

/** Verdict of one requirement. */
typedef enum ssWcVerdict {
	SS_WC_PASSES = 0,      /**< holds at the worst case found */
	SS_WC_FAILS_WORST,     /**< holds at the nominal point, fails at the worst case */
	SS_WC_FAILS_NOMINAL,   /**< fails already at the nominal point */
	SS_WC_UNDEFINED,       /**< no margin (not applicable at every point tried, or runs failed) */
} ssWcVerdict;

typedef struct ssWcRequirement {
	double nominalValue, nominalMargin;   /**< SI */
	double cornerValue, cornerMargin;     /**< the sign-stacked corner */
	double worstValue, worstMargin;       /**< after the local search */
	double *cornerT, *worstT;             /**< per parameter, in its standard deviations */
	double *worstValues;                  /**< per dispersion, SI: the case file's values */
	ssWcVerdict verdict;
	double failSigma;     /**< FAILS_WORST: the sigma level where the margin crosses 0 along
	                           the worst direction (an upper bound of the first failure);
	                           NaN otherwise */
	long searchRuns;      /**< runs of the local search and the bisection */
	int improvements;     /**< accepted moves of the local search */
	int patternMoves;     /**< of them, pattern moves (the previous move repeated: one run) */
	int activeParams;     /**< parameters the search moves (the rest stay at their corner) */
	long failedRuns;      /**< of its runs */
} ssWcRequirement;

typedef struct ssWcResult {
	int paramCount;
	ssSensParam *params;
	double *tLo, *tHi;    /**< per parameter: its range in standard deviations */
	int requirementCount;
	ssWcRequirement *req;
	double sigma;         /**< K used (<= 0: tolerance level) */
	long runs, failedRuns;
	char message[256];    /**< the first failed run's message */
} ssWcResult;

/** Computes the worst case of every requirement of s. Returns 0, 1 when the nominal run
 *  failed (res->message), -1 on bad input (no requirement, no dispersion: diag), -2 out of
 *  memory (diag; res holds what was made, for ssWc_Free). */
int ssWc_Compute(const ssScenario *s, const ssWcOptions *opt, ssWcResult *res, ssDiag *diag);

const char *ssWc_VerdictName(ssWcVerdict v);

/** Writes DIR/worstcase.csv (one row per requirement), DIR/worstcase_params.csv (per
 *  requirement and parameter: nominal, corner and worst values) and the case files
 *  DIR/worstcase_<requirement>.yaml, plus DIR/worstcase.yaml for the requirement with the
 *  least relative margin. Returns 0 or -1 (errno). */
int ssWc_Write(const ssScenario *s, const ssWcResult *res, const char *dir);

/** The table on stdout in the scenario's units. 0, or -1 out of memory (part printed). */
int ssWc_Print(const ssScenario *s, const ssWcResult *res, const char *dir, FILE *out);

void ssWc_Free(ssWcResult *res);

#endif
