/*
 * Parameter sweeps (issue 11; docs/analysis.md): one or two scenario values stepped over a
 * range, each point a nominal run of the scenario with that value written into its text at
 * the value's place (so any scalar can be swept, dispersed or not, with its units); the
 * run goes through ssAna_RunPoints, the per-run function of mc.
 */
#ifndef SS_SWEEP_H
#define SS_SWEEP_H

#include <stddef.h>

#include "plugin/registry.h"
#include "report/plot.h"
#include "scenario/scenario.h"
#include "util/diag.h"

#define SS_SWEEP_MAX_AXES 2

typedef struct ssSweepAxis {
	const char *path;    /**< "mechanisms.springs.stiffness", "bodies.upper.inertia.Ixz", "x[2]" */
	double from, to;     /**< in unit */
	int steps;           /**< points, from and to included (>= 2) */
	char unit[64];       /**< the unit the values are written in ("" for a bare number) */
	/* resolved by ssSweep_Resolve */
	size_t offset, length; /**< the value's bytes in the scenario text */
	int line, column;
	char original[160];  /**< the value as written */
} ssSweepAxis;

/** Finds axis->path in the scenario text (named list items by their name: bodies.upper,
 *  mechanisms.springs; a dispersion's nominal; a per-copy list with [i]) and the bytes of
 *  its value. When axis->unit is empty the original's unit is used. Returns 0 or -1 (diag,
 *  naming the keys available where the path stops). */
int ssSweep_Resolve(const char *text, size_t len, const char *file, ssSweepAxis *axis, ssDiag *diag);

/** The value of axis a at step i. */
double ssSweep_Value(const ssSweepAxis *a, int i);

typedef struct ssSweepResult {
	int axisCount;
	long points;           /**< product of the steps; point = i0 + steps0 * i1 */
	int outcomeCount, requirementCount;
	double *outcomes;      /**< points x outcomeCount (runs.csv columns), NaN for a failed point */
	double *reqValues;     /**< points x requirementCount */
	int *failed;           /**< 1 failed run, 2 the point's scenario did not load */
	char **messages;       /**< per point, NULL when it succeeded */
	long failedPoints;
	ssScenario *first;     /**< the scenario of point 0 (names, units, limits) */
} ssSweepResult;

/**
 * Runs every point. Returns 0, -1 when the first point's scenario does not load (bad
 * input: its diagnostics in diag), -2 out of memory (diag; res holds what was made, for
 * ssSweep_Free).
 */
int ssSweep_Run(const char *path, const char *text, size_t len, ssRegistry *reg,
                const ssLoadOptions *lopt, ssSweepAxis *axes, int axisCount, ssSweepResult *res,
                ssDiag *diag);

/** Writes DIR/sweep.csv: the axis values (in their units), status, every outcome column,
 *  each requirement's value and verdict, the message. 0 or -1 (errno). */
int ssSweep_WriteCsv(const ssSweepAxis *axes, const ssSweepResult *res, const char *dir);

/** Figure scripts of the outcomes (columns of sweep.csv by runs.csv index, or -1 - r for
 *  requirement r's value): against the parameter with the requirement limit drawn, or a
 *  contour map for two parameters with the limit as a contour. Adds them to figs. */
int ssSweep_WriteFigures(const ssSweepAxis *axes, const ssSweepResult *res, const int *which, int whichCount,
                         const char *dir, ssFigureList *figs);

void ssSweep_Free(ssSweepResult *res);

#endif
