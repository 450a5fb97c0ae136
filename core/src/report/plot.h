/*
 * Figures from a result folder: one gnuplot script per figure, written into DIR/figures
 * (editable; render.sh re-renders them all), rendered to PNG (and SVG) by running gnuplot
 * as a child process. Scripts read the folder's CSV files by column name, relative to the
 * figures folder, and convert units in their `using` expressions (rad -> deg, rad/s ->
 * deg/s, clearance m -> cm).
 */
#ifndef SS_PLOT_H
#define SS_PLOT_H

#include <stddef.h>

#include "report/csvtable.h"
#include "util/diag.h"

typedef enum ssResultKind {
	SS_RESULT_UNKNOWN = 0,
	SS_RESULT_SINGLE,   /**< history.csv + summary.json */
	SS_RESULT_MC,       /**< runs.csv and/or envelope.csv */
	SS_RESULT_COMPARE,  /**< compare.csv + one subfolder per scenario */
	SS_RESULT_RARE,     /**< rare.json (stagesep rare) */
} ssResultKind;

/** What kind of result folder dir is, judged by the files in it. */
ssResultKind ssResult_Detect(const char *dir);
const char *ssResult_KindName(ssResultKind k);

typedef struct ssFigure {
	char name[96];    /**< file stem: figures/<name>.gp, .png, .svg */
	char title[200];
	int rendered;     /**< 1 when the PNG was produced */
} ssFigure;

typedef struct ssFigureList {
	int count, capacity;
	ssFigure *items;
} ssFigureList;

void ssFigureList_Free(ssFigureList *l);

typedef struct ssPlotOptions {
	const char *gnuplot; /**< program; NULL: $STAGESEP_GNUPLOT or "gnuplot" on PATH */
	double timeout;      /**< s of wall time per script (default 60) */
	int svg;             /**< also SVG (default 1) */
	int render;          /**< run gnuplot (default 1); 0: scripts only */
	int width, height;   /**< PNG size in pixels (default 1000 x 700) */
	int jobs;            /**< gnuplot processes at once (default 2) */
} ssPlotOptions;

ssPlotOptions ssDefaultPlotOptions(void);

/** One requirement as summary.json states it (SI). */
typedef struct ssReqLimit {
	char name[64];  /**< the scenario's name of the requirement */
	char kind[32];  /**< "min_clearance", "max_tipoff_rate", "max_coning", "min_distance", ... */
	char body[64];  /**< the body it applies to; "" every body (or not a per-body kind) */
	double limit;   /**< SI: m, rad/s, rad */
	double at;      /**< s, the time of a min_distance requirement; NaN when not given */
} ssReqLimit;

#define SS_MAX_REQ_LIMITS 32

/** Requirement limits found in a folder's summary.json. */
typedef struct ssReqLimits {
	int count;
	ssReqLimit items[SS_MAX_REQ_LIMITS];
} ssReqLimits;

/** Reads them (none when dir has no summary.json). Returns 0, or -1 when memory ran out
 *  (then the limits are not known: a figure drawn without them would hide a requirement). */
int ssReport_ReadLimits(const char *dir, ssReqLimits *lim);

/** The strictest limit of the given kind that applies to body (NULL or "": a quantity of no
 *  body, such as clearance; then only requirements without a body count). NaN when none.
 *  which (may be NULL) receives the requirement. */
double ssReqLimits_For(const ssReqLimits *lim, const char *kind, const char *body, const ssReqLimit **which);

/** How many runs a campaign folder holds and how many were asked for: done from
 *  summary.json's runs.total (else the rows of runs.csv), requested from its campaign.runs
 *  (else, when the campaign stopped before writing summary.json, from the resume
 *  checkpoint); -1 when unknown. interrupted: fewer runs than requested, or no summary.json. */
void ssReport_CampaignRuns(const char *dir, long *done, long *requested, int *interrupted);

/** "500 runs", "412 of 1000 runs, interrupted", for titles and report.md. */
void ssReport_CampaignNote(const char *dir, char *out, size_t n);

/** Spearman's rank correlation (ties get their average rank) of columns a and b of a
 *  runs.csv table over the successful runs where both are finite; NaN with fewer than 3. */
double ssReport_Spearman(const ssCsvTable *t, int a, int b);

/** Writes DIR/figures/<name>.gp for every figure the folder supports, and render.sh.
 *  Returns the number of scripts, or -1 (reason in diag). */
int ssPlot_WriteScripts(const char *dir, ssResultKind kind, const ssPlotOptions *opt,
                        ssFigureList *figs, ssDiag *diag);

/** A rare-event folder's figure script (report/rareplot.c): figures/rare_levels.gp from
 *  rare.json and levels.csv for subset simulation (none for FORM and IS). Returns the
 *  number of scripts (0 or 1), or -1 (diag). */
int ssPlot_RareScripts(const char *dir, const ssPlotOptions *opt, ssFigureList *figs, ssDiag *diag);

/** Runs gnuplot on every script of figs (in DIR/figures). Returns the number rendered, or
 *  -1 when gnuplot is missing (a clear message in diag). */
int ssPlot_Render(const char *dir, const ssPlotOptions *opt, ssFigureList *figs, ssDiag *diag);

#endif
