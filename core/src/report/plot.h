/*
 * Figures from a result folder: one gnuplot script per figure, written into DIR/figures
 * (editable; render.sh re-renders them all), rendered to PNG (and SVG) by running gnuplot
 * as a child process. Scripts read the folder's CSV files by column name, relative to the
 * figures folder, and convert units in their `using` expressions (rad -> deg, rad/s ->
 * deg/s, clearance m -> cm).
 */
#ifndef SS_PLOT_H
#define SS_PLOT_H

#include "util/diag.h"

typedef enum ssResultKind {
	SS_RESULT_UNKNOWN = 0,
	SS_RESULT_SINGLE,   /**< history.csv + summary.json */
	SS_RESULT_MC,       /**< runs.csv and/or envelope.csv */
	SS_RESULT_COMPARE,  /**< compare.csv + one subfolder per scenario */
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
} ssPlotOptions;

ssPlotOptions ssDefaultPlotOptions(void);

/** Requirement limits found in a folder's summary.json (NaN when the folder states none). SI. */
typedef struct ssReqLimits {
	double minClearance; /**< m */
	double maxTipoff;    /**< rad/s */
	double maxConing;    /**< rad */
} ssReqLimits;

void ssReport_ReadLimits(const char *dir, ssReqLimits *lim);

/** Writes DIR/figures/<name>.gp for every figure the folder supports, and render.sh.
 *  Returns the number of scripts, or -1 (reason in diag). */
int ssPlot_WriteScripts(const char *dir, ssResultKind kind, const ssPlotOptions *opt,
                        ssFigureList *figs, ssDiag *diag);

/** Runs gnuplot on every script of figs (in DIR/figures). Returns the number rendered, or
 *  -1 when gnuplot is missing (a clear message in diag). */
int ssPlot_Render(const char *dir, const ssPlotOptions *opt, ssFigureList *figs, ssDiag *diag);

#endif
