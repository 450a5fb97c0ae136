/*
 * Rare failure probabilities (issue 17, docs/rare_events.md): subset simulation (Au and
 * Beck 2001), the FORM design point (improved HL-RF, Zhang and Der Kiureghian 1995) and
 * importance sampling around it, on a limit state g(u) of independent standard normal
 * variables u (mc/stdnormal.h maps the scenario's dispersions there). Failure is g < 0.
 *
 * The estimators only see g through a batch callback: every point they ask for carries a
 * tag (method, level, chain, step) that, with the seed, fixes the point exactly, so a run
 * can be replayed, a batch can be spread over workers and an interrupted analysis resumed
 * from a journal of evaluated tags (analysis/rare_scenario.c).
 */
#ifndef SS_RARE_H
#define SS_RARE_H

#include <stdint.h>

typedef enum ssRareMethod {
	SS_RARE_SUBSET = 0,
	SS_RARE_FORM = 1,
	SS_RARE_IS = 2, /**< FORM, then importance sampling around its design point */
} ssRareMethod;

/** The identity of one evaluation. Subset simulation: level, chain (level 0: the sample),
 *  step in the chain. FORM: level = iteration, chain = -1 at the iterate, 2 j / 2 j + 1 for
 *  the -h / +h points of component j, -2 for a line-search trial; step = trial number.
 *  Importance sampling: chain = sample. */
typedef struct ssRareTag {
	char method;  /**< 'S', 'F' or 'I' */
	int level;
	long chain;
	long step;
} ssRareTag;

/**
 * Evaluates g at `count` points (u: count x dim, row-major) into g[count]. NaN means the run
 * failed; the estimators count such a point as a failure (conservative) and report how many
 * there were. Returns 0, or nonzero to stop the analysis (interrupted, I/O error).
 */
typedef int (*ssRareLimitFn)(void *ctx, int count, int dim, const double *u,
                             const ssRareTag *tags, double *g);

#define SS_RARE_MAX_LEVELS 40

typedef struct ssRareOptions {
	ssRareMethod method;
	long perLevel;        /**< subset: samples per level N; importance sampling: samples */
	double p0;            /**< subset: level probability (0.1); N p0 and 1 / p0 integers */
	uint64_t seed;
	int maxLevels;        /**< subset: at most this many levels (<= SS_RARE_MAX_LEVELS) */
	double proposalSd;    /**< subset: starting scale lambda of the adaptive conditional
	                           sampling proposal (0.6; proposal sd = min(1, lambda x the
	                           seeds' spread), adapted toward acceptance 0.44) */
	double gradientStep;  /**< FORM: central-difference step in standard deviations (0.05) */
	int maxIterations;    /**< FORM: iterations (50) */
	double tolerance;     /**< FORM: on |g| / |g(0)| and on the design point's distance from
	                           the gradient's line through it, in standard deviations (1e-3) */
} ssRareOptions;

void ssRare_DefaultOptions(ssRareOptions *opt);

/** One level of subset simulation. */
typedef struct ssRareLevel {
	double threshold;      /**< b_i: the level's intermediate failure domain is g <= b_i
	                            (the last level: g < 0) */
	double conditional;    /**< P(F_i | F_{i-1}) (p0 except at the last level) */
	double gamma;          /**< chain-correlation factor of that estimate (0 at level 0) */
	double cov;            /**< its coefficient of variation */
	double estimate;       /**< P(F_i) = product of the conditionals so far */
	double estimateCov;    /**< CoV of estimate (independent levels: root-sum-square) */
	double acceptance;     /**< fraction of the chain moves accepted to make this level's
	                            samples (NaN at level 0) */
	long runs;             /**< new evaluations at this level */
} ssRareLevel;

typedef struct ssRareResult {
	ssRareMethod method;
	int dim;
	double probability;    /**< the method's estimate of P(g < 0) */
	double cov;            /**< its coefficient of variation (FORM: NaN, not a sampling method) */
	long runs;             /**< evaluations of g made */
	long undefinedRuns;    /**< of which returned NaN (counted as failures) */
	long failures;         /**< evaluated points with g < 0 or NaN */
	int converged;         /**< subset: reached g < 0 within maxLevels; FORM: met the tolerance */
	/* subset simulation */
	int levelCount;
	ssRareLevel level[SS_RARE_MAX_LEVELS];
	long perLevel;
	double p0;
	/* FORM (also the first part of importance sampling) */
	double beta;           /**< reliability index (negative when the nominal point fails) */
	double pForm;          /**< Phi(-beta) */
	double *designPoint;   /**< u*, dim */
	double *alpha;         /**< unit vector -grad g / |grad g| at u* (importance: alpha^2) */
	double gNominal;       /**< g(0) */
	double gDesign;        /**< g(u*) */
	int iterations;
	long formRuns;
	/* importance sampling */
	long isRuns;
	long isFailures;
	char message[256];     /**< why a method did not converge or stopped */
} ssRareResult;

/**
 * Runs opt->method on g. Returns 0 (res filled; res->converged says whether the method met
 * its criterion), 1 when the callback stopped it (res holds what was done), -1 on bad
 * options or out of memory (res->message).
 */
int ssRare_Estimate(ssRareLimitFn g, void *ctx, int dim, const ssRareOptions *opt,
                    ssRareResult *res);

void ssRare_FreeResult(ssRareResult *res);

/** "subset", "form", "is". */
const char *ssRare_MethodName(ssRareMethod m);

/** The standard normal point of subset-simulation level 0 sample i / importance-sampling
 *  offset i (component j), as the estimators draw it: for replaying a single run. */
double ssRare_StreamNormal(uint64_t seed, char method, int level, long chain, long step, int j,
                           int word);

#endif
