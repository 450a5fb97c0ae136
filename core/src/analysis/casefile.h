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

#endif
