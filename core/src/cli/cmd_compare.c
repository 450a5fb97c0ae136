/* stagesep compare A.yaml B.yaml [C.yaml ...] [-n N] [--seed S] [-j JOBS] [-o DIR] [--no-plot] */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cliutil.h"
#include "cli/commands.h"
#include "compare/compare.h"
#include "report/report.h"

static void help(FILE *out)
{
	fprintf(out,
	        "usage: stagesep compare A.yaml B.yaml [C.yaml ...] [-n N] [--seed S] [-j JOBS] [-o DIR]\n"
	        "                        [--no-plot] [--quiet]\n"
	        "  Runs each scenario and shows the results side by side: separation time, relative\n"
	        "  velocity at the end, maximum tip-off rate and coning per stage, minimum clearance\n"
	        "  and its time, the first contact; with -n, each scenario's Monte Carlo statistics\n"
	        "  (mean +- 3 sigma, failure probability with its 95 %% interval).\n"
	        "  Writes DIR/compare.csv (SI), DIR/compare.md, one run folder per scenario\n"
	        "  (DIR/<name>/, with DIR/<name>/mc/ for -n), figures and DIR/report.md.\n"
	        "  -o DIR      result folder (default: compare.out)\n"
	        "  -n N        also a Monte Carlo campaign of N runs per scenario\n"
	        "  --seed S    the campaigns' seed (default: each scenario's monte_carlo.seed)\n"
	        "  -j JOBS     campaign worker processes (default: one per core)\n"
	        "  --no-plot   no figures (stagesep plot DIR makes them later)\n"
	        "  --quiet     no table on stdout\n"
	        "exit status: 0 success, 1 a requirement not met, 2 bad input, 3 run or plugin failure\n");
}

int ssCmd_Compare(int argc, char **argv)
{
	const char **paths = calloc((size_t)argc + 1, sizeof *paths);
	if (!paths) return SS_EXIT_INTERNAL;
	int np = 0, plot = 1, quiet = 0;
	ssCompareOptions opt;
	memset(&opt, 0, sizeof opt);
	opt.outDir = "compare.out";
	int status = SS_EXIT_OK;
	for (int i = 1; i < argc; ++i) {
		const char *a = argv[i];
		if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
			help(stdout);
			free(paths);
			return SS_EXIT_OK;
		} else if (!strcmp(a, "-o") && i + 1 < argc) {
			opt.outDir = argv[++i];
		} else if (!strcmp(a, "-n") && i + 1 < argc) {
			if (ssCli_ParseLong(argv[++i], &opt.mcRuns) != 0 || opt.mcRuns < 1) {
				fprintf(stderr, "stagesep compare: -n needs a number of runs >= 1, not '%s'\n", argv[i]);
				status = SS_EXIT_INPUT;
			}
		} else if (!strcmp(a, "--seed") && i + 1 < argc) {
			if (ssCli_ParseU64(argv[++i], &opt.seed) != 0) {
				fprintf(stderr, "stagesep compare: --seed needs an unsigned integer, not '%s'\n", argv[i]);
				status = SS_EXIT_INPUT;
			}
			opt.haveSeed = 1;
		} else if (!strcmp(a, "-j") && i + 1 < argc) {
			long j = 0;
			if (ssCli_ParseLong(argv[++i], &j) != 0 || j < 1 || j > 4096) {
				fprintf(stderr, "stagesep compare: -j needs a number of workers >= 1, not '%s'\n", argv[i]);
				status = SS_EXIT_INPUT;
			}
			opt.jobs = (int)j;
		} else if (!strcmp(a, "--no-plot")) {
			plot = 0;
		} else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
			quiet = 1;
		} else if (a[0] == '-') {
			fprintf(stderr, "stagesep compare: unknown option '%s'\n", a);
			help(stderr);
			status = SS_EXIT_INPUT;
		} else {
			paths[np++] = a;
		}
	}
	if (status == SS_EXIT_OK && np < 1) {
		help(stderr);
		status = SS_EXIT_INPUT;
	}
	if (status == SS_EXIT_OK && np > SS_COMPARE_MAX) {
		fprintf(stderr, "stagesep compare: at most %d scenarios, not %d\n", SS_COMPARE_MAX, np);
		status = SS_EXIT_INPUT;
	}
	if (status != SS_EXIT_OK) {
		free(paths);
		return status;
	}
	if (np == 1) fprintf(stderr, "stagesep compare: warning: one scenario only; nothing to compare it with\n");
	opt.count = np;
	opt.paths = paths;
	opt.table = quiet ? NULL : stdout;
	opt.log = quiet ? NULL : stderr;
	ssDiag diag;
	ssDiag_Init(&diag);
	ssCompareResult res;
	int rc = ssCompare_Run(&opt, &res, &diag);
	ssDiag_Print(&diag, stderr);
	if (rc == 2) {
		/* as mc: the shell's status for the signal, and where it stopped */
		status = 128 + res.interruptSignal;
		fprintf(stderr,
		        "\nstagesep compare: interrupted (%s) during the Monte Carlo campaign of %s, after %ld of %ld "
		        "runs (in %s); the scenarios after it were not run and compare.csv was not written.\n"
		        "Run the same command again to compare (the campaigns start over).\n",
		        res.interruptSignal == SIGTERM ? "SIGTERM" : "SIGINT", res.interruptedName, res.interruptedRuns,
		        opt.mcRuns, res.interruptedDir);
	} else if (rc != 0) {
		/* a scenario that does not parse is bad input; otherwise I/O or internal */
		status = SS_EXIT_INTERNAL;
		for (int i = 0; i < diag.count; ++i)
			if (diag.items[i].level == SS_DIAG_ERROR && diag.items[i].line > 0) status = SS_EXIT_INPUT;
		if (res.scenarios == 0 && ssDiag_HasErrors(&diag)) status = SS_EXIT_INPUT;
		if (res.folderRefused) status = SS_EXIT_INPUT; /* as run and mc: a folder in use is exit 2 */
	} else {
		if (plot) {
			ssDiag pd;
			ssDiag_Init(&pd);
			ssPlotOptions po = ssDefaultPlotOptions();
			int st = ssReport_Make(opt.outDir, &po, NULL, &pd);
			if (st == SS_REPORT_NO_GNUPLOT)
				fprintf(stderr, "stagesep compare: warning: no figures: gnuplot not found (Debian: gnuplot-nox); "
				                "stagesep plot %s renders them later\n",
				        opt.outDir);
			else
				ssDiag_Print(&pd, stderr);
			ssDiag_Free(&pd);
		}
		if (!quiet) printf("\nresults in %s (compare.csv, compare.md%s)\n", opt.outDir, plot ? ", report.md, figures/" : "");
		if (res.failedRuns > 0 || res.campaignsFailed > 0) status = SS_EXIT_INTERNAL;
		else if (res.requirementsNotMet > 0) status = SS_EXIT_REQUIREMENT;
	}
	ssDiag_Free(&diag);
	free(paths);
	return status;
}
