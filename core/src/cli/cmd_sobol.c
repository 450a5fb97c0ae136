/* stagesep mc SCENARIO --sampling sobol [-n N] [--seed S] [-o DIR] (docs/analysis.md) */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/anaout.h"
#include "analysis/sobol.h"
#include "cli/cliutil.h"
#include "cli/commands.h"
#include "util/fsutil.h"

static void help(FILE *out)
{
	fprintf(out,
	        "usage: stagesep mc SCENARIO --sampling sobol [-n N] [--seed S] [-o DIR] [--outcome NAME ...]\n"
	        "                  [--bootstrap B] [--no-plot] [--quiet] [--strict-units]\n"
	        "  Sobol' indices by Saltelli's scheme: base matrices A and B of N runs each (two\n"
	        "  independent Latin hypercubes of the dispersions) and, per parameter, A with that\n"
	        "  parameter from B: N (k + 2) runs for k parameters. First-order (Saltelli 2010) and\n"
	        "  total (Jansen) indices of each outcome per parameter, 95 %% bootstrap intervals.\n"
	        "  -n N            base sample size (default 1024)\n"
	        "  --seed S        seed (default: the scenario's monte_carlo.seed, else 1)\n"
	        "  -o DIR          result folder (default: <scenario name>.sobol): sensitivity.json, figures/\n"
	        "  --outcome NAME  as in `stagesep sensitivity` (repeatable; default: every requirement's\n"
	        "                  value, min_clearance, each body's max_tipoff, rel.final_distance/speed)\n"
	        "  -j N            worker processes (0, the default: one per core; 1: in this process); under\n"
	        "                  mpirun the other ranks' workers too\n"
	        "  --bootstrap B   bootstrap resamples for the intervals (default 200)\n"
	        "exit status: 0 success, 2 bad input, 3 runs failed (their rows are left out)\n");
}

int ssCmd_McSobol(int argc, char **argv)
{
	const char *path = NULL, *outDir = NULL;
	long N = 1024, bootstrap = 200;
	uint64_t seed = 0;
	int haveSeed = 0, quiet = 0, strictUnits = 0, noPlot = 0, status = SS_EXIT_OK;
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
		} else if (!strcmp(a, "--sampling") && more) {
			++i; /* sobol: how we got here */
		} else if ((!strcmp(a, "-n") || !strcmp(a, "--runs")) && more) {
			if (ssCli_ParseLong(argv[++i], &N) != 0 || N < 16 || N > 10000000) {
				fprintf(stderr, "stagesep mc: -n needs a base size in [16, 1e7] for sobol, not '%s'\n", argv[i]);
				free(names);
				return SS_EXIT_INPUT;
			}
		} else if (!strcmp(a, "--seed") && more) {
			if (ssCli_ParseU64(argv[++i], &seed) != 0) {
				fprintf(stderr, "stagesep mc: --seed needs an unsigned integer, not '%s'\n", argv[i]);
				free(names);
				return SS_EXIT_INPUT;
			}
			haveSeed = 1;
		} else if (!strcmp(a, "--bootstrap") && more) {
			if (ssCli_ParseLong(argv[++i], &bootstrap) != 0 || bootstrap < 0 || bootstrap > 100000) {
				fprintf(stderr, "stagesep mc: --bootstrap needs a count in [0, 100000], not '%s'\n", argv[i]);
				free(names);
				return SS_EXIT_INPUT;
			}
		} else if (!strcmp(a, "-o") && more) {
			outDir = argv[++i];
		} else if (!strcmp(a, "--outcome") && more) {
			names[nameCount++] = argv[++i];
		} else if (!strcmp(a, "--no-plot")) {
			noPlot = 1;
		} else if ((!strcmp(a, "-j") || !strcmp(a, "--jobs")) && more) {
			long j;
			if (ssCli_ParseLong(argv[++i], &j) != 0 || j < 0 || j > 4096) {
				fprintf(stderr, "stagesep mc: -j needs a worker count >= 0 (0: one per core), not '%s'\n", argv[i]);
				free(names);
				return SS_EXIT_INPUT;
			}
			ssAna_SetJobs((int)j);
		} else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
			quiet = 1;
		} else if (!strcmp(a, "--strict-units")) {
			strictUnits = 1;
		} else if (a[0] == '-' && a[1]) {
			fprintf(stderr, "stagesep mc: option '%s' is not one of --sampling sobol's (see --sampling sobol --help)\n", a);
			free(names);
			return SS_EXIT_INPUT;
		} else if (!path) {
			path = a;
		} else {
			fprintf(stderr, "stagesep mc: one scenario only ('%s' is extra)\n", a);
			free(names);
			return SS_EXIT_INPUT;
		}
	}
	if (!path) {
		help(stderr);
		free(names);
		return SS_EXIT_INPUT;
	}
	ssDiag diag;
	ssDiag_Init(&diag);
	ssRegistry *reg = ssCreateRegistry(1);
	ssLoadOptions lopt = ssDefaultLoadOptions();
	lopt.strictUnits = strictUnits;
	lopt.maxHistoryBytes = -1; /* no history is written */
	ssScenario *s = ssLoadScenarioWith(path, reg, &lopt, &diag);
	ssDiag_Print(&diag, stderr);
	ssDiag_Free(&diag);
	if (!s) {
		ssRegistry_Destroy(reg);
		free(names);
		return SS_EXIT_INPUT;
	}
	if (!haveSeed) seed = s->mcSeed;
	ssDiag_Init(&diag);
	char defaultDir[512];
	if (!outDir) {
		snprintf(defaultDir, sizeof defaultDir, "%s.sobol", s->name ? s->name : "stagesep");
		outDir = defaultDir;
	}
	ssSobolResult res;
	memset(&res, 0, sizeof res);
	ssFigureList figs = {0, 0, NULL};
	char *json = NULL;
	if (ssMkdirP(outDir) != 0) {
		fprintf(stderr, "stagesep mc: cannot create %s: %s\n", outDir, strerror(errno));
		status = SS_EXIT_INPUT;
		goto done;
	}
	for (int k = 0; k < s->dispersionCount; ++k)
		if (s->dispersions[k].group && s->dispersions[k].rho != 0) {
			fprintf(stderr, "stagesep mc: warning: %s is correlated (group %s): Sobol' indices assume independent "
			                "inputs, so its index mixes its own effect with its group's\n",
			        s->dispersions[k].path, s->dispersions[k].group);
			break;
		}
	double t0 = ssAna_Now();
	if (ssSobol_Run(s, N, seed, (int)bootstrap, names, nameCount, &res, &diag) != 0) {
		ssDiag_Print(&diag, stderr);
		status = SS_EXIT_INPUT;
		goto done;
	}
	double seconds = (ssAna_Now() - t0) / 1e3;
	json = ssPathJoin(outDir, "sensitivity.json");
	if (!json || ssSobol_WriteJson(s, &res, json) != 0) {
		fprintf(stderr, "stagesep mc: cannot write %s: %s\n", json ? json : outDir, strerror(errno));
		status = SS_EXIT_INPUT;
		goto done;
	}
	if (!noPlot) {
		char why[600];
		if (ssSobol_WriteFigures(s, &res, outDir, &figs) != 0)
			fprintf(stderr, "stagesep mc: cannot write the figures in %s: %s\n", outDir, strerror(errno));
		else if (ssAna_Render(outDir, &figs, why, sizeof why) < figs.count)
			fprintf(stderr, "stagesep mc: warning: %s\n", why[0] ? why : "a figure did not render");
	}
	if (!quiet) {
		ssSobol_Print(s, &res, stdout);
		printf("\n%d parameters, N = %ld, %ld runs (%ld failed), %.1f s; results in %s (sensitivity.json%s)\n",
		       res.paramCount, N, res.runs, res.failedRuns, seconds, outDir, figs.count ? ", figures/" : "");
	}
	if (res.failedRuns > 0) {
		fprintf(stderr, "stagesep mc: %ld of %ld runs failed; their rows are left out; first: %s\n", res.failedRuns,
		        res.runs, res.message);
		status = SS_EXIT_INTERNAL;
	}
done:
	free(json);
	ssFigureList_Free(&figs);
	ssSobol_Free(&res);
	ssDiag_Free(&diag);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	free(names);
	return status;
}
