/* stagesep screen DIR [--outcome NAME ...] [-o OUT] (docs/analysis.md) */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/screen.h"
#include "cli/anaopts.h"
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
	int status = SS_EXIT_OK;
	ssAnaOpts o;
	if (ssAnaOpts_Init(&o, "stagesep screen", help, SS_ANAOPT_OUTDIR | SS_ANAOPT_OUTCOME | SS_ANAOPT_QUIET, argc) != 0)
		return SS_EXIT_INTERNAL;
	for (int i = 1; i < argc; ++i) {
		int got = ssAnaOpts_Parse(&o, argc, argv, &i);
		if (got == SS_ANAOPT_TAKEN) continue;
		if (got != SS_ANAOPT_OTHER) return ssAnaOpts_Quit(&o, got);
		if (ssAnaOpts_Rest(&o, argv[i]) != 0) return ssAnaOpts_Quit(&o, SS_ANAOPT_BAD);
	}
	if (!o.path) return ssAnaOpts_Quit(&o, SS_ANAOPT_USAGE);
	const char *dir = o.path, *outDir = o.outDir ? o.outDir : o.path;
	const char **names = o.outcomes;
	int nameCount = o.outcomeCount, quiet = o.quiet;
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
	int rc = ssScreen_Compute(&t, names, nameCount, &res, why, sizeof why);
	if (rc != 0) {
		fprintf(stderr, "stagesep screen: %s: %s\n", runs, why);
		status = rc == -2 ? SS_EXIT_INTERNAL : SS_EXIT_INPUT; /* -2: out of memory */
		goto done;
	}
	if (ssMkdirP(outDir) != 0 || ssScreen_Write(&t, &res, outDir) != 0) {
		fprintf(stderr, "stagesep screen: cannot write in %s: %s\n", outDir, strerror(errno));
		status = SS_EXIT_INPUT;
		goto done;
	}
	if (!quiet) {
		if (ssScreen_Print(&t, &res, stdout) != 0) {
			fprintf(stderr, "stagesep screen: out of memory (the printed tables)\n");
			status = SS_EXIT_INTERNAL;
			goto done;
		}
		printf("\n%ld runs (%ld used), %d sampled inputs, %d outcomes; results in %s (screening.csv, failures.csv)\n",
		       res.rows, res.okRows, res.inputCount, res.outcomeCount, outDir);
	}
done:
	ssScreen_Free(&res);
	ssCsv_Free(&t);
	free(runs);
	ssAnaOpts_Free(&o);
	return status;
}
