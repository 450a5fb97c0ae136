/* Small helpers shared by the subcommands. */
#ifndef SS_CLIUTIL_H
#define SS_CLIUTIL_H

#include <stdint.h>
#include <stdio.h>

#include "sim/sim.h"

/** Parses a whole decimal integer; returns 0 or -1. */
int ssCli_ParseLong(const char *s, long *out);
int ssCli_ParseU64(const char *s, uint64_t *out);
/** The short summary `stagesep run` prints, in the paper's units (cm, deg, deg/s). */
void ssCli_PrintRunSummary(FILE *out, const ssScenario *s, const ssRunOutcome *o, const char *dir);

#endif
