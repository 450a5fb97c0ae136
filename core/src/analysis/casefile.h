/*
 * Case files: the values of every dispersed parameter of one analysis point (a worst case),
 * so that `stagesep run SCENARIO --case FILE` replays it through the same per-run function
 * (ssMc_RunAtValuesWith) and gives exactly the analysis' value. YAML:
 *
 *     case:
 *       scenario_hash: <sha256 of the scenario file>
 *       values:                       # SI, %.17g
 *         bodies.lower.mass: 2012.5
 *         mechanisms.springs.stiffness[2]: 23000
 *
 * A parameter left out keeps its nominal. docs/analysis.md.
 */
#ifndef SS_CASEFILE_H
#define SS_CASEFILE_H

#include "scenario/scenario.h"
#include "util/diag.h"

/** Writes the case file: a comment block (comment, may be NULL; lines kept) then values[k]
 *  for each dispersion k with a nonzero spread. Returns 0 or -1 (errno). */
int ssCase_Write(const char *path, const ssScenario *s, const double *values, const char *comment);

/** Reads a case file for s: values[k] gets the file's value of dispersion k, else its
 *  nominal. Every problem (not a case file, unknown parameter, not a number, duplicate)
 *  goes to diag with file:line:column; a case of another scenario file is a warning.
 *  Returns 0 or -1. */
int ssCase_Read(const char *path, const ssScenario *s, double *values, ssDiag *diag);

/** Reads the sampled values of the row whose index column is `index` from a runs.csv (mc's
 *  format: mc, mc --sampling sobol) for s: values[k] gets the column named as dispersion k
 *  (every dispersion of s must have one). Problems (not a runs.csv, a missing column, no
 *  such row, a value that is not a number) go to diag with file:line:column. Returns 0 or
 *  -1. */
int ssCase_ReadRunsRow(const char *path, long index, const ssScenario *s, double *values, ssDiag *diag);

/** Splits "FILE.csv:I" (a run of a runs.csv) into *index and the length of FILE.csv; 0 when
 *  spec is not of that form (then it is a case file). */
int ssCase_RunsRowSpec(const char *spec, size_t *pathLength, long *index);

#endif
