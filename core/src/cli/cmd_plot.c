/* stagesep plot DIR [--gnuplot PROG] [--no-svg] [--scripts-only] [--timeout S] [-j N] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/commands.h"
#include "report/report.h"

static void help(FILE *out)
{
	fprintf(out,
	        "usage: stagesep plot DIR [--gnuplot PROG] [--no-svg] [--scripts-only] [--timeout S] [-j N]\n"
	        "  Figures and report.md from a result folder (a run, a Monte Carlo campaign, a\n"
	        "  comparison or a rare-event analysis, told apart by its files). The gnuplot scripts\n"
	        "  go to DIR/figures (editable; sh DIR/figures/render.sh renders them again), then PNG\n"
	        "  and SVG files.\n"
	        "  --gnuplot PROG   the gnuplot program (default: $STAGESEP_GNUPLOT, else gnuplot on PATH)\n"
	        "  --no-svg         PNG only\n"
	        "  --scripts-only   write the scripts and report.md, render nothing\n"
	        "  --timeout S      wall-time limit per figure in seconds (default 60)\n"
	        "  -j N             gnuplot processes at once (default 2, at most 8)\n"
	        "exit status: 0 success, 2 not a result folder, 3 gnuplot missing or a figure failed\n");
}

int ssCmd_Plot(int argc, char **argv)
{
	const char *dir = NULL;
	ssPlotOptions opt = ssDefaultPlotOptions();
	for (int i = 1; i < argc; ++i) {
		const char *a = argv[i];
		if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
			help(stdout);
			return SS_EXIT_OK;
		} else if (!strcmp(a, "--gnuplot") && i + 1 < argc) {
			opt.gnuplot = argv[++i];
		} else if (!strcmp(a, "--no-svg")) {
			opt.svg = 0;
		} else if (!strcmp(a, "--scripts-only")) {
			opt.render = 0;
		} else if (!strcmp(a, "--timeout") && i + 1 < argc) {
			char *end = NULL;
			opt.timeout = strtod(argv[++i], &end);
			if (!end || *end || !(opt.timeout > 0)) {
				fprintf(stderr, "stagesep plot: --timeout needs a positive number of seconds, not '%s'\n", argv[i]);
				return SS_EXIT_INPUT;
			}
		} else if ((!strcmp(a, "-j") || !strcmp(a, "--jobs")) && i + 1 < argc) {
			char *end = NULL;
			long j = strtol(argv[++i], &end, 10);
			if (!end || *end || j < 1 || j > 8) {
				fprintf(stderr, "stagesep plot: -j needs a number of processes from 1 to 8, not '%s'\n", argv[i]);
				return SS_EXIT_INPUT;
			}
			opt.jobs = (int)j;
		} else if (a[0] == '-') {
			fprintf(stderr, "stagesep plot: unknown option '%s'\n", a);
			help(stderr);
			return SS_EXIT_INPUT;
		} else if (!dir) {
			dir = a;
		} else {
			fprintf(stderr, "stagesep plot: one folder only ('%s' is extra)\n", a);
			return SS_EXIT_INPUT;
		}
	}
	if (!dir) {
		help(stderr);
		return SS_EXIT_INPUT;
	}
	ssDiag diag;
	ssDiag_Init(&diag);
	ssFigureList figs = {0};
	int st = ssReport_Make(dir, &opt, &figs, &diag);
	ssDiag_Print(&diag, stderr);
	int rendered = 0;
	for (int i = 0; i < figs.count; ++i) rendered += figs.items[i].rendered;
	if (st != SS_REPORT_NOT_RESULT)
		printf("%s: %d figure scripts in %s/figures, %d rendered; report in %s/report.md\n", dir, figs.count, dir,
		       rendered, dir);
	ssFigureList_Free(&figs);
	ssDiag_Free(&diag);
	switch (st) {
	case SS_REPORT_OK: return SS_EXIT_OK;
	case SS_REPORT_NOT_RESULT: return SS_EXIT_INPUT;
	default: return SS_EXIT_INTERNAL;
	}
}
