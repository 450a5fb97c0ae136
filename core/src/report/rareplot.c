/*
 * The figure and report.md of a rare-event result folder (`stagesep rare`, docs/rare_events.md),
 * from its files alone, so that `stagesep rare` and `stagesep plot DIR` write the same:
 * figures/rare_levels.gp (subset simulation: P(margin <= b) against the level threshold b
 * with its 95 % band, from levels.csv) and report.md (the analysis' own text, rare.md,
 * which `rare` writes with the scenario at hand).
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/jsonread.h"
#include "report/plot.h"
#include "report/report.h"
#include "util/fsutil.h"
#include "util/grow.h"

/* text for a double-quoted gnuplot string: quotes and backslashes left out */
static void gpText(char *out, size_t size, const char *in)
{
	size_t n = 0;
	for (; in && *in && n + 1 < size; ++in)
		if (*in != '"' && *in != '\\' && *in != '\n') out[n++] = *in;
	out[n] = 0;
}

static int exists(const char *dir, const char *name)
{
	char *p = ssPathJoin(dir, name);
	FILE *f = p ? fopen(p, "r") : NULL;
	free(p);
	if (f) fclose(f);
	return f != NULL;
}

int ssPlot_RareScripts(const char *dir, const ssPlotOptions *opt, ssFigureList *figs, ssDiag *diag)
{
	char *jp = ssPathJoin(dir, "rare.json");
	struct fy_document *doc = jp ? ssJsonRead_File(jp) : NULL;
	if (!doc) {
		ssDiag_Add(diag, SS_DIAG_ERROR, jp ? jp : dir, 0, 0, NULL, "cannot read the rare-event results (rare.json)");
		free(jp);
		return -1;
	}
	free(jp);
	struct fy_node *r = ssJsonRead_Root(doc);
	const char *method = ssJsonRead_String(r, "/method");
	int made = 0;
	/* FORM and importance sampling have no levels: their results are the tables of report.md */
	if (method && !strcmp(method, "subset") && exists(dir, "levels.csv")) {
		char req[160], unit[64];
		gpText(req, sizeof req, ssJsonRead_String(r, "/requirement"));
		gpText(unit, sizeof unit, ssJsonRead_String(r, "/margin_unit"));
		double runs = NAN, perLevel = NAN, p0 = NAN;
		ssJsonRead_Number(r, "/runs", &runs);
		ssJsonRead_Number(r, "/per_level", &perLevel);
		ssJsonRead_Number(r, "/p0", &p0);
		char *gp = ssPathJoin(dir, "figures/rare_levels.gp");
		char *figDir = ssPathJoin(dir, "figures");
		FILE *f = NULL;
		if (gp && figDir && ssMkdirP(figDir) == 0) f = fopen(gp, "w");
		if (!f) {
			ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s: cannot write: %s", gp ? gp : dir, strerror(errno));
			free(gp);
			free(figDir);
			ssJsonRead_Free(doc);
			return -1;
		}
		fprintf(f,
		        "# stagesep figure: subset simulation, P(margin <= b) per level with its 95 %%\n"
		        "# band (lognormal with the level's CoV). Written by `stagesep rare` / `stagesep plot`; edit freely.\n"
		        "# Re-render here with: gnuplot rare_levels.gp\n"
		        "do for [fmt in \"png%s\"] {\n  reset\n"
		        "  if (fmt eq \"png\") {\n"
		        "    set terminal pngcairo size %d,%d noenhanced font \"sans,11\"\n"
		        "    set output \"rare_levels.png\"\n"
		        "  } else {\n"
		        "    set terminal svg size %d,%d dynamic noenhanced font \"sans,11\"\n"
		        "    set output \"rare_levels.svg\"\n"
		        "  }\n"
		        "  set datafile separator \",\"\n"
		        "  set datafile columnheaders\n"
		        "  set style fill transparent solid 0.35 noborder\n"
		        "  set logscale y\n"
		        "  set format y \"%%.0e\"\n"
		        "  set grid\n"
		        "  set key top right\n"
		        "  set title \"%s: P(margin <= b) by subset simulation (%.0f runs, N = %.0f per level, p0 = %g)\"\n"
		        "  set xlabel \"level threshold b: margin of %s [%s] (failure: margin < 0)\"\n"
		        "  set ylabel \"P(margin <= b)\"\n"
		        "  set arrow from 0, graph 0 to 0, graph 1 nohead dashtype 2 lc rgb \"#aa0000\"\n"
		        "  plot \"../levels.csv\" using 2:5:6 with filledcurves lc rgb \"#4477aa\" title \"95 %% band\", \\\n"
		        "       \"\" using 2:3 with linespoints pt 7 lc rgb \"#223355\" title \"estimate per level\"\n"
		        "  unset output\n"
		        "}\n",
		        opt->svg ? " svg" : "", opt->width > 0 ? opt->width : 1000, opt->height > 0 ? opt->height : 700,
		        opt->width > 0 ? opt->width : 1000, opt->height > 0 ? opt->height : 700, req, runs, perLevel, p0, req,
		        unit);
		int bad = fclose(f) != 0;
		free(gp);
		free(figDir);
		if (bad) {
			ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s/figures/rare_levels.gp: cannot write", dir);
			ssJsonRead_Free(doc);
			return -1;
		}
		if (SS_GROW(figs->items, figs->capacity, figs->count + 1L, 4) != 0) {
			ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory");
			ssJsonRead_Free(doc);
			return -1;
		}
		ssFigure *fig = &figs->items[figs->count++];
		memset(fig, 0, sizeof *fig);
		snprintf(fig->name, sizeof fig->name, "rare_levels");
		snprintf(fig->title, sizeof fig->title, "P(margin <= b) per subset level, with its 95 %% band");
		made = 1;
	}
	ssJsonRead_Free(doc);
	return made;
}

void ssReport_WriteRare(FILE *fp, const char *dir)
{
	char *mp = ssPathJoin(dir, "rare.md");
	size_t size = 0;
	char *md = mp ? ssReadFile(mp, &size) : NULL;
	free(mp);
	if (md) {
		fwrite(md, 1, size, fp);
		free(md);
		return;
	}
	/* an older folder: the verdict from rare.json */
	char *jp = ssPathJoin(dir, "rare.json");
	struct fy_document *doc = jp ? ssJsonRead_File(jp) : NULL;
	free(jp);
	const char *verdict = doc ? ssJsonRead_String(ssJsonRead_Root(doc), "/verdict") : NULL;
	fprintf(fp, "# Rare failure probability\n\n## Verdict\n\n**%s**\n\nrare.md is missing: see rare.json.\n",
	        verdict ? verdict : "rare.json is unreadable");
	if (doc) ssJsonRead_Free(doc);
}
