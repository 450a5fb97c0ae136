/*
 * Partial-derivative error budget (issue 11, first part; docs/analysis.md): central
 * differences of the per-run outcomes at the nominal point, checked by step halving, and
 * the paper's combination: correlated parameters added directly, uncorrelated ones
 * root-sum-square. Every run goes through ssMc_RunAtValues, the same per-run function as
 * a Monte Carlo run.
 */
#ifndef SS_SENSITIVITY_H
#define SS_SENSITIVITY_H

#include <stdio.h>

#include "report/plot.h"
#include "scenario/scenario.h"
#include "util/diag.h"

/** Quality of one derivative. */
typedef enum ssSensFlag {
	SS_SENS_OK = 0,
	SS_SENS_NONLINEAR,  /**< the h and h/2 central differences disagree beyond the tolerance */
	SS_SENS_KINK,       /**< forward and backward slopes differ by an amount that does not
	                         shrink with the step: the outcome is not smooth here */
	SS_SENS_UNDEFINED,  /**< the outcome is not defined (NaN) in one of the runs */
	SS_SENS_FAILED,     /**< one of the runs failed */
} ssSensFlag;

/** Relative disagreement of the two central differences above which a derivative is
 *  flagged nonlinear (and the kink test's threshold on the one-sided slopes). */
#define SS_SENS_REL_TOL 1e-2
/** Disagreements smaller than this fraction of the outcome's total budget are not flagged
 *  (a parameter that hardly matters may have a noisy, irrelevant derivative). */
#define SS_SENS_BUDGET_FLOOR 1e-3

/** One perturbed parameter: the dispersions that share one draw (shared copies), moved
 *  together, each by the same multiple of its own standard deviation. */
typedef struct ssSensParam {
	int first;          /**< index of its first dispersion in the scenario */
	int memberCount;
	int *members;       /**< dispersion indices */
	double sd;          /**< SI standard deviation of the first member (uniform: halfWidth/sqrt 3) */
	double tol;         /**< SI tolerance of the first member at its sigma level */
} ssSensParam;

/** One analysed outcome. */
typedef struct ssSensOutcome {
	int column;         /**< runs.csv outcome column, or -1 for a requirement's value */
	int requirement;    /**< requirement index when column < 0 */
	char name[160];     /**< without the unit: "rel.final_speed", "value.clearance" */
	char unit[32];      /**< SI unit */
	char userUnit[32];  /**< unit of the stdout table */
	double userScale;   /**< value_user = value_SI / userScale */
	double nominal;     /**< SI value of the nominal run */
} ssSensOutcome;

typedef struct ssSensResult {
	int paramCount, outcomeCount;
	ssSensParam *params;
	ssSensOutcome *outcomes;
	/* [p * outcomeCount + o] */
	double *derivative;    /**< Richardson-extrapolated, outcome SI per parameter SI */
	double *derivativeH;   /**< central difference with step h */
	double *derivativeH2;  /**< central difference with step h/2 */
	double *contribution;  /**< |derivative| x tol (outcome SI); NaN when not computed */
	ssSensFlag *flag;
	double *total;         /**< per outcome: the combined budget (SI) */
	int *excluded;         /**< per outcome: parameters left out of the total (not finite) */
	double *linearSd;      /**< per outcome: one-sigma spread of the linearised outcome under
	                            mc's sampling model (groups: the common factor's part adds
	                            linearly), SI; what a campaign's standard deviation is compared to */
	double relStep;        /**< h in standard deviations */
	long runs;             /**< simulations made (1 + 4 per parameter) */
	long failedRuns;
	char nominalMessage[256]; /**< why the nominal run failed, else empty */
} ssSensResult;

/**
 * Computes the budget of scenario s. outcomeNames (nameCount of them, NULL/0: the default
 * set: every requirement's value, min_clearance, each body's max_tipoff and max_coning, the
 * final relative distance and speed, and the 12 final states of every body (x y z,
 * phi_unwrapped theta psi_unwrapped, u v w, p q r: the paper's Table 3)) name runs.csv
 * outcome columns with or without their "[unit]", or "value.<requirement>" / a
 * requirement's name. relStep: h in standard deviations (> 0).
 * Returns 0 (runs may have failed: res->failedRuns, flags), 1 when the nominal run failed
 * (res->nominalMessage), -1 on bad input, -2 out of memory (diag; res is then safe to
 * ssSens_Free).
 */
int ssSens_Compute(const ssScenario *s, const char *const *outcomeNames, int nameCount,
                   double relStep, ssSensResult *res, ssDiag *diag);

/** The parameters of s as the budget groups them (shared draws as one, fixed values left
 *  out): *params gets a new array (ssSens_FreeParams). Returns the count, -1 out of memory. */
int ssSens_Params(const ssScenario *s, ssSensParam **params);
void ssSens_FreeParams(ssSensParam *params, int count);
/** The outcomes as ssSens_Compute selects them, but for the default set (names NULL/0)
 *  without the 12 final states per body (mc --sampling sobol's default): *outcomes gets a
 *  new array (free). Returns the count, or -1 on an unknown name or out of memory (diag). */
int ssSens_Outcomes(const ssScenario *s, const char *const *names, int nameCount, ssSensOutcome **outcomes,
                    ssDiag *diag);
/** SI standard deviation of a dispersion (uniform: half width / sqrt 3; fixed: 0). */
double ssSens_Sd(const ssDispersion *d);

/** Display name of parameter p (its dispersion path; shared copies: the path with [*]). */
const char *ssSens_ParamName(const ssScenario *s, const ssSensParam *p, char *buf, size_t size);
const char *ssSens_FlagName(ssSensFlag f);
/** order[paramCount]: the parameters of outcome o by decreasing contribution (non-finite last). */
void ssSens_Rank(const ssSensResult *res, int o, int *order);

/** Writes budget.csv (SI). Returns 0 or -1 (errno). */
int ssSens_WriteCsv(const ssScenario *s, const ssSensResult *res, const char *path);
/** The ranked table per outcome, in the table units (requirements: the scenario's units;
 *  angles and rates: deg, deg/s). */
void ssSens_PrintTable(const ssScenario *s, const ssSensResult *res, FILE *out);

void ssSens_Free(ssSensResult *res);

/* ---- the budget beside a campaign, figures, report.md (analysis/sensreport.c) ---- */

/** Relative allowance of the campaign verdict beyond the sampling interval of the campaign's
 *  standard deviation: a linear budget within 10 % of the Monte Carlo spread explains it. */
#define SS_SENS_EXPLAIN_TOL 0.10

/** One outcome of a campaign beside the budget. */
typedef struct ssSensCampaign {
	int found;          /**< the campaign has the outcome's column */
	long n;             /**< successful runs with a finite value */
	double mean, sd;    /**< SI */
	double sdLo, sdHi;  /**< 95 % interval of the campaign's sd (normal approximation with the
	                         sample's kurtosis) */
	double ratio;       /**< linear one-sigma spread / campaign sd */
	int explained;      /**< 1 explained, 0 not, -1 no verdict (too few runs, no column) */
	char verdict[320];
} ssSensCampaign;

/**
 * Reads DIR/runs.csv of a campaign of the same scenario and fills cmp[outcomeCount]: the
 * campaign's spread of each outcome and the verdict on whether the linear budget explains
 * it. Returns 0, or -1 with why (no runs.csv, a campaign of another scenario).
 */
int ssSens_CompareCampaign(const ssScenario *s, const ssSensResult *res, const char *dir,
                           ssSensCampaign *cmp, char *why, size_t whySize);
/** Prints the comparison table. */
void ssSens_PrintCampaign(const ssSensResult *res, const ssSensCampaign *cmp, const char *dir,
                          FILE *out);

/** Writes the bar charts (DIR/figures/budget_<outcome>.gp: the contributions ranked, flagged
 *  ones in another colour, the total beside) and adds them to figs. Returns 0 or -1. */
int ssSens_WriteFigures(const ssScenario *s, const ssSensResult *res, const char *dir,
                        ssFigureList *figs);
/** Writes DIR/report.md: the budget section (ranked tables in the table units, totals, flags,
 *  the campaign verdicts when cmp is not NULL, the figures that rendered). Returns 0 or -1. */
int ssSens_WriteReport(const ssScenario *s, const ssSensResult *res, const ssSensCampaign *cmp,
                       const char *campaignDir, const char *dir, const ssFigureList *figs);

#endif
