/*
 * Variance-based (Sobol') global sensitivity (issue 11; docs/analysis.md): Saltelli's
 * scheme, N (k + 2) runs: base matrices A and B (the two halves of one 2d-dimensional
 * Sobol' low-discrepancy point set, GSL's gsl_qrng_sobol with a random digital shift, when
 * 2d fits its 40 dimensions; else two independent Latin hypercubes of the scenario's
 * dispersions, drawn by mc's own sampler), and for each parameter i the matrix AB_i (A with
 * parameter i taken from B). Estimators (Saltelli et al. 2010, Table 2):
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

/** The base samples A and B. */
typedef enum ssSobolBase {
	SS_SOBOL_BASE_AUTO = 0,   /**< the Sobol' sequence when it is built in and fits, else LHS (a warning) */
	SS_SOBOL_BASE_SEQUENCE,   /**< the Sobol' sequence; refused (bad input) when it cannot be had */
	SS_SOBOL_BASE_LHS,        /**< two independent Latin hypercubes (mc's sampler) */
} ssSobolBase;

const char *ssSobol_BaseName(ssSobolBase base);

/** Dimensions of the Sobol' sequence built in (GSL's gsl_qrng_sobol: 40), 0 when the
 *  build has no GSL. The design takes 2 d of them, d the independent variables of the
 *  scenario's dispersions. */
int ssSobol_SequenceMaxDim(void);

/**
 * Points 0 .. N-1 of the dim-dimensional Sobol' sequence (point 0 is the origin, then GSL's
 * points in order), each coordinate digitally shifted (XOR of its 30 bits) by a shift drawn
 * from seed and centred in its cell of width 2^-30: u[j * dim + v] in (0, 1), never 0 or 1.
 * A digital shift keeps the net property of the first 2^m points, and different seeds give
 * independent randomisations of the same point set (which is what an estimator's spread
 * over seeds measures). Returns 0, -1 when dim exceeds ssSobol_SequenceMaxDim(), -2 out of
 * memory.
 */
int ssSobol_SequencePoints(int dim, long N, uint64_t seed, double *u);

typedef struct ssSobolOptions {
	long base;                /**< N */
	uint64_t seed;
	int bootstrap;            /**< resamples for the intervals */
	ssSobolBase sampling;     /**< the base samples */
	const char *runsPath;     /**< runs.csv of the design (mc's format; index: the design point,
	                               A rows 0..N-1, B N..2N-1, AB_i 2N + i N + j), NULL: none */
} ssSobolOptions;

void ssSobol_DefaultOptions(ssSobolOptions *o);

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
	ssSobolBase sampling;     /**< the base samples used: SS_SOBOL_BASE_SEQUENCE or _LHS */
	int dim;                  /**< independent variables per base row (the sequence's 2 dim) */
	char message[256];
} ssSobolResult;

/** Runs the N (k + 2) design of s and estimates the indices of the outcomes (names NULL:
 *  the default set of ssSens_Outcomes). Returns 0, -1 on bad input, -2 out of memory, -3
 *  runs.csv could not be written (diag; res holds what was made, for ssSobol_Free; a
 *  runs.csv is written atomically: after a failure an earlier one is intact). */
int ssSobol_Run(const ssScenario *s, const ssSobolOptions *opt, const char *const *names, int nameCount,
                ssSobolResult *res, ssDiag *diag);

/** DIR/sensitivity.json. 0 or -1 (errno). */
int ssSobol_WriteJson(const ssScenario *s, const ssSobolResult *res, const char *path);
/** Bar charts DIR/figures/sobol_<outcome>.gp (S_i and ST_i with their intervals). */
int ssSobol_WriteFigures(const ssScenario *s, const ssSobolResult *res, const char *dir, ssFigureList *figs);
/** The table of indices; 0, or -1 out of memory (part printed). */
int ssSobol_Print(const ssScenario *s, const ssSobolResult *res, FILE *out);
void ssSobol_Free(ssSobolResult *res);

#endif
