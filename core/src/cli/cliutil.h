/* Small helpers shared by the subcommands. */
#ifndef SS_CLIUTIL_H
#define SS_CLIUTIL_H

#include <stdint.h>
#include <stdio.h>

#include "sim/sim.h"
#include "util/message.h"

/** Parses a whole decimal integer; returns 0 or -1. */
int ssCli_ParseLong(const char *s, long *out);
int ssCli_ParseU64(const char *s, uint64_t *out);
/**
 * The candidate closest to word (Levenshtein distance, case-insensitive) when it is close
 * enough to be a typo of it (at most max(2, len/3) edits, fewer than len), else NULL.
 */
const char *ssCli_Nearest(const char *word, const char *const *candidates, int n);
/** Prints s quoted for a POSIX shell when it needs quoting ('it''s' style), else as is. */
void ssCli_PrintShellWord(FILE *out, const char *s);
/** The short summary `stagesep run` prints, in the paper's units (cm, deg, deg/s). */
void ssCli_PrintRunSummary(FILE *out, const ssScenario *s, const ssRunOutcome *o, const char *dir);

/** How the tool prints the library's messages (util/message.h) on stderr: lines start with
 *  linePrefix ("stagesep mc: "), the progress line with progressPrefix. */
typedef struct ssCliMessageStyle {
	const char *linePrefix;
	const char *progressPrefix;
} ssCliMessageStyle;
extern const ssCliMessageStyle ssCliMcMessages;   /**< campaigns: "stagesep mc: ", the bar bare */
extern const ssCliMessageStyle ssCliRareMessages; /**< rare: "stagesep rare: " on both */
/** An ssMessageFn; context: a const ssCliMessageStyle *. Warnings read "PREFIXwarning: TEXT",
 *  the progress line is redrawn in place ("\r") with room to erase a longer one. */
void ssCli_PrintMessage(void *context, ssMessageKind kind, const char *text);

#endif
