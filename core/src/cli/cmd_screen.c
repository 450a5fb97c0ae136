/* stagesep screen DIR [--outcome NAME ...] [-o OUT] (docs/analysis.md) */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/screen.h"
#include "cli/commands.h"
#include "util/fsutil.h"

static void help(FILE *out)
{
	fprintf(out,
	        "usage: stagesep screen DIR [--outcome NAME ...] [-o OUT] [--quiet]\n"
	        "  What drives each outcome of an existing campaign (DIR: a `stagesep mc` folder), from\n"
	        "  runs.csv alone: Spearman, standardised rank regression (SRRC) and partial rank\n"
	        "  correlation (PRCC) coefficients per sampled input, the rank regression's R^2; and for\n"
	        "  every requirement with failures, which inputs separate failing from passing runs\n"
	        "  (Mann-Whitney rank-sum: AUC, z, p, medians). No run is made.\n"
	        "  --outcome NAME  a runs.csv column (repeatable; default: each requirement's value,\n"
	        "                  min_clearance, each max_tipoff, rel.final_distance, rel.final_speed)\n"
	        "  -o OUT          where screening.csv and failures.csv go (default: DIR)\n"
	        "exit status: 0 success, 2 bad input (no runs.csv, no sampled input, unknown outcome)\n");
}

int ssCmd_Screen(int argc, char **argv)
{
	const char *dir = NULL, *outDir = NULL;
	int quiet = 0, status = SS_EXIT_OK;
	const char **names = calloc((size_t)argc + 1, sizeof *names);
	int nameCount = 0;
	if (!names) return SS_EXIT_INTERNAL;
	for (int i = 1; i < argc; ++i) {
		const char *a = argv[i];
		int more = i + 1 < argc;
		if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
			help(stdout);
			free(names);
			return SS_EXIT_OK;
		} else if (!strcmp(a, "-o") && more) {
			outDir = argv[++i];
		} else if (!strcmp(a, "--outcome") && more) {
			names[nameCount++] = argv[++i];
		} else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
			quiet = 1;
		} else if (a[0] == '-' && a[1]) {
			fprintf(stderr, "stagesep screen: unknown or incomplete option '%s' (see --help)\n", a);
			free(names);
			return SS_EXIT_INPUT;
		} else if (!dir) {
			dir = a;
		} else {
			fprintf(stderr, "stagesep screen: one campaign folder only ('%s' is extra)\n", a);
			free(names);
			return SS_EXIT_INPUT;
		}
	}
	if (!dir) {
		help(stderr);
		free(names);
		return SS_EXIT_INPUT;
	}
	if (!outDir) outDir = dir;
	char *runs = ssPathJoin(dir, "runs.csv");
	ssCsvTable t;
	memset(&t, 0, sizeof t);
	ssScreenResult res;
	memset(&res, 0, sizeof res);
	char why[400];
	if (!runs || ssCsv_Read(runs, &t, why, sizeof why) != 0) {
		fprintf(stderr, "stagesep screen: %s: %s (give the folder of `stagesep mc`)\n", runs ? runs : dir,
		        runs ? why : "out of memory");
		status = SS_EXIT_INPUT;
		goto done;
	}
	if (ssScreen_Compute(&t, names, nameCount, &res, why, sizeof why) != 0) {
		fprintf(stderr, "stagesep screen: %s: %s\n", runs, why);
		status = SS_EXIT_INPUT;
		goto done;
	}
	if (ssMkdirP(outDir) != 0 || ssScreen_Write(&t, &res, outDir) != 0) {
		fprintf(stderr, "stagesep screen: cannot write in %s: %s\n", outDir, strerror(errno));
		status = SS_EXIT_INPUT;
		goto done;
	}
	if (!quiet) {
		ssScreen_Print(&t, &res, stdout);
		printf("\n%ld runs (%ld used), %d sampled inputs, %d outcomes; results in %s (screening.csv, failures.csv)\n",
		       res.rows, res.okRows, res.inputCount, res.outcomeCount, outDir);
	}
done:
	ssScreen_Free(&res);
	ssCsv_Free(&t);
	free(runs);
	free(names);
	return status;
}
