/*
 * Variance-based (Sobol') global sensitivity (issue 11; docs/analysis.md): Saltelli's
 * scheme, N (k + 2) runs: base matrices A and B (two independent Latin hypercubes of the
 * scenario's dispersions, drawn by mc's own sampler), and for each parameter i the matrix
 * AB_i (A with parameter i taken from B). Estimators (Saltelli et al. 2010, Table 2):
 *     first order  S_i  = mean((f_B - f0) (f_ABi - f_A)) / V    (f0: the mean over A and B;
 *                                                                centred, see sobol.c)
 *     total        ST_i = mean((f_A - f_ABi)^2) / (2 V)            (Jansen 1999)
 * with V the variance of f over A and B together; 95 % intervals by bootstrap over the N
 * rows (percentiles). The indices assume independent inputs.
 */
#ifndef SS_SOBOL_H
#define SS_SOBOL_H

#include <stdint.h>
#include <stdio.h>

#include "analysis/sensitivity.h"
#include "scenario/scenario.h"
#include "util/diag.h"

typedef struct ssSobolIndex {
	double s1, s1Lo, s1Hi;   /**< first order and its 95 % bootstrap interval */
	double st, stLo, stHi;   /**< total */
} ssSobolIndex;

/**
 * The estimators on given model values: fA[N], fB[N], fAB[i * N + j] (parameter i, row j).
 * Rows where any of the k + 2 values is not finite are left out (*used: the rows kept).
 * bootstrap resamples (>= 0; 0: no intervals, NaN) from seed. out[k]; *variance: V (used and
 * variance may be NULL). Returns 0, or -1 out of memory (then every index is NaN).
 */
int ssSobol_Estimate(const double *fA, const double *fB, const double *fAB, long N, int k, int bootstrap,
                     uint64_t seed, ssSobolIndex *out, long *used, double *variance);

typedef struct ssSobolResult {
	int paramCount;
	ssSensParam *params;
	int outcomeCount;
	ssSensOutcome *outcomes;
	long base;                /**< N */
	ssSobolIndex *index;      /**< [o * paramCount + p] */
	double *variance, *mean;  /**< per outcome (SI) */
	long *rowsUsed;           /**< per outcome */
	long runs, failedRuns;
	int bootstrap;
	uint64_t seed;
	char message[256];
} ssSobolResult;

/** Runs the N (k + 2) design of s and estimates the indices of the outcomes (names NULL:
 *  the default set of ssSens_Outcomes). Returns 0, -1 on bad input, -2 out of memory (diag;
 *  res holds what was made, for ssSobol_Free). */
int ssSobol_Run(ssScenario *s, long N, uint64_t seed, int bootstrap, const char *const *names, int nameCount,
                ssSobolResult *res, ssDiag *diag);

/** DIR/sensitivity.json. 0 or -1 (errno). */
int ssSobol_WriteJson(const ssScenario *s, const ssSobolResult *res, const char *path);
/** Bar charts DIR/figures/sobol_<outcome>.gp (S_i and ST_i with their intervals). */
int ssSobol_WriteFigures(const ssScenario *s, const ssSobolResult *res, const char *dir, ssFigureList *figs);
/** The table of indices; 0, or -1 out of memory (part printed). */
int ssSobol_Print(const ssScenario *s, const ssSobolResult *res, FILE *out);
void ssSobol_Free(ssSobolResult *res);

#endif
