/*
 * report.md of a result folder: what was run, the results (a single run's quantities, or
 * the Table 3 style statistics of a campaign: mean -3 sigma, mean, mean +3 sigma, min, max
 * of the 12 degrees of freedom and of the separation measures), the requirement verdicts
 * with failure probabilities and their 95 % intervals, and the figures. Values are shown in
 * the paper's units (deg, deg/s, cm) where they read better; the CSV/JSON files stay SI.
 */
#ifndef SS_REPORT_H
#define SS_REPORT_H

#include <stdio.h>

#include "report/plot.h"
#include "util/diag.h"

/** Writes DIR/report.md for a folder of the given kind, linking the rendered figures.
 *  Returns 0 or -1 (diag). */
int ssReport_Write(const char *dir, ssResultKind kind, const ssFigureList *figs, ssDiag *diag);

/** The rare-event section of report.md (report/rareplot.c): the analysis' rare.md. */
void ssReport_WriteRare(FILE *fp, const char *dir);

enum {
	SS_REPORT_OK = 0,
	SS_REPORT_NOT_RESULT = 1, /**< the folder holds no result files */
	SS_REPORT_NO_GNUPLOT = 2, /**< scripts and report written, gnuplot missing */
	SS_REPORT_FAILED = 3,     /**< a script failed to render, or I/O failure */
};

/** The whole of `stagesep plot DIR`: detects the folder kind, writes the scripts, renders
 *  them (unless opt->render is 0) and writes report.md. figs receives the figures (may be
 *  NULL). Returns one of SS_REPORT_*. */
int ssReport_Make(const char *dir, const ssPlotOptions *opt, ssFigureList *figs, ssDiag *diag);

/** Display conversion of an SI unit: the factor and the label ("rad/s" -> 180/pi, "deg/s";
 *  "m" with preferCm -> 100, "cm"; anything else -> 1, unchanged). */
double ssReport_DisplayUnit(const char *unit, int preferCm, const char **label);

#endif
