/*
 * Screening an existing campaign (issue 11; docs/analysis.md): which inputs drive each
 * outcome, by rank regression (Spearman, standardised rank regression coefficients SRRC,
 * partial rank correlation coefficients PRCC, R^2 of the rank regression), and for each
 * requirement with failures which inputs separate failing from passing runs (Mann-Whitney
 * rank-sum: AUC = P(x of a failing run > x of a passing run), z, two-sided p) and which
 * input ranges lead to failures (a shallow classification tree: CART with the Gini
 * impurity, depth <= 3, leaves of at least 1 % of the runs). Works on runs.csv alone, no
 * run is made.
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

/** One node of a requirement's classification tree (CART, Gini impurity). */
typedef struct ssScreenNode {
	int parent;             /**< -1 at the root */
	int side;               /**< 0 root, -1: input <= the parent's threshold, +1: > */
	int depth;
	int input;              /**< the split's input index (into inputs), -1 for a leaf */
	double threshold;       /**< the split: input <= threshold goes left */
	int left, right;        /**< children, -1 for a leaf */
	long runs, failing;
} ssScreenNode;

#define SS_SCREEN_TREE_DEPTH 3
/** The tree's smallest leaf: this fraction of the runs, at least SS_SCREEN_TREE_MIN_LEAF. */
#define SS_SCREEN_TREE_LEAF_FRACTION 0.01
#define SS_SCREEN_TREE_MIN_LEAF 5

typedef struct ssScreenRequirement {
	int column;             /**< req.<name> */
	long fail, pass;
	double *auc, *z, *p;    /**< per input */
	double *failMedian, *passMedian;
	int nodeCount;          /**< the classification tree of failing against passing runs */
	ssScreenNode *nodes;    /**< nodes[0] the root; none when nothing fails or passes */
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
 *  why (no sampled input, an unknown outcome), -2 out of memory (why; res holds what was
 *  made, for ssScreen_Free). */
int ssScreen_Compute(const ssCsvTable *t, const char *const *names, int nameCount, ssScreenResult *res,
                     char *why, size_t whySize);
/** The rule of node n of r's tree ("a.x1 > 0.8 and a.x2 <= 0.3"; "all runs" at the root). */
const char *ssScreen_NodeRule(const ssCsvTable *t, const ssScreenResult *res, const ssScreenRequirement *r, int n,
                              char *buf, size_t size);
/** DIR/screening.csv, DIR/failures.csv and DIR/failure_tree.csv. 0 or -1 (errno). */
int ssScreen_Write(const ssCsvTable *t, const ssScreenResult *res, const char *dir);
/** The tables on out; 0, or -1 out of memory (part printed). */
int ssScreen_Print(const ssCsvTable *t, const ssScreenResult *res, FILE *out);
void ssScreen_Free(ssScreenResult *res);

#endif
