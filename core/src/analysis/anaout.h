/*
 * What the analysis commands (sensitivity, worstcase, sweep, sobol, screening) share: the
 * batch of runs at given parameter values (every run through ssMc_RunAtValues, the per-run
 * function of `mc`), gnuplot scripts in the style of `stagesep plot` and their rendering,
 * and small output helpers. docs/analysis.md.
 */
#ifndef SS_ANAOUT_H
#define SS_ANAOUT_H

#include <stdio.h>

#include "report/plot.h"
#include "scenario/scenario.h"
#include "util/fsutil.h"

/**
 * Runs `count` points: point i has the dispersion values values[i * dispersionCount ..]
 * (SI). outcomes[i * ssMc_OutcomeCount(s) ..] receives the runs.csv outcome columns (NaN
 * for a failed run), requirementValues[i * requirementCount ..] (may be NULL) each
 * requirement's value (ssMc_RequirementValue), failed[i] (may be NULL) 1 for a failed run;
 * message (may be NULL) the first failed run's message. jobs: 1 in this process (a
 * scenario changed in memory, which worker ranks could not load), else over the campaign's
 * workers and ranks (ssMc_RunPoints, 0: one worker per core); every point is
 * ssMc_RunAtValues bit for bit either way. Returns the number of failed runs, or -1 out of
 * memory (no run made: every point marked failed, NaN outcomes, the reason in message), so
 * that an analysis stops with an error instead of going on with runs it never made.
 */
long ssAna_RunPoints(const ssScenario *s, long count, const double *values, double *outcomes,
                     double *requirementValues, int *failed, char *message, size_t messageSize, int jobs);

/** Receives point i's runs.csv row (ssMc_FormatRow: the format of mc's runs.csv, its index
 *  column firstIndex + i), in point order; nonzero stops the runs (a write error). */
typedef int (*ssAnaRowSink)(void *context, long point, const char *row);

/** ssAna_RunPoints that also hands each point's runs.csv row to sink (when not NULL).
 *  Returns as ssAna_RunPoints, and -1 too when a row could not be formatted (out of memory:
 *  message says so) or the sink refused one (message: "the row could not be written"). */
long ssAna_RunPointsRows(const ssScenario *s, long count, const double *values, double *outcomes,
                         double *requirementValues, int *failed, char *message, size_t messageSize, int jobs,
                         long firstIndex, ssAnaRowSink sink, void *context);

/** The jobs the analyses (sensitivity, worstcase, sobol) hand ssAna_RunPoints: set by the
 *  command's -j (default 0: one worker per core; 1: in this process). */
void ssAna_SetJobs(int jobs);
int ssAna_Jobs(void);

/** Opens DIR/figures/<name>.gp (the folder is made) with a comment line. The caller writes
 *  its data blocks ($name << EOD, which gnuplot accepts at the top level only), then
 *  ssAna_GpLoop, the plot commands, and ssAna_GpEnd. NULL on failure (errno). */
FILE *ssAna_GpBegin(const char *dir, const char *name, ssAtomicFile *af);
/** The rendering loop in the style of `stagesep plot`: PNG then SVG, 1000 x 700, sans 11. */
void ssAna_GpLoop(FILE *fp, const char *name);
/** Closes the do-for loop of the header and commits the file. 0 or -1. */
int ssAna_GpEnd(FILE *fp, ssAtomicFile *af);

/** Adds a figure to figs (name: file stem; title). */
void ssAna_FigureAdd(ssFigureList *figs, const char *name, const char *title);

/**
 * Renders figs in DIR/figures with gnuplot (STAGESEP_GNUPLOT or gnuplot on PATH). Returns
 * the number rendered; when gnuplot is missing or a figure fails, why says so (the scripts
 * stay, to be rendered later) and the return is smaller than figs->count.
 */
int ssAna_Render(const char *dir, ssFigureList *figs, char *why, size_t whySize);

/** A gnuplot string literal of text (double-quoted, escaped) into buf. */
const char *ssAna_GpQuote(char *buf, size_t size, const char *text);

/** Display unit of an SI unit for tables and figures: rad -> deg, rad/s -> deg/s, others
 *  unchanged; returns the scale (value_display = value_SI / scale). */
double ssAna_DisplayUnit(const char *siUnit, char *unit, size_t unitSize);

/** A file name stem from text: letters, digits, '-', '_' and '.', others '_'. */
void ssAna_Stem(char *out, size_t size, const char *text);

/** Milliseconds of wall time since an arbitrary origin (monotonic clock). */
double ssAna_Now(void);

#endif
