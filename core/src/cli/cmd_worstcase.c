/* stagesep worstcase SCENARIO [--sigma K] [-o DIR] (docs/analysis.md) */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/anaout.h"
#include "analysis/worstcase.h"
#include "cli/cliutil.h"
#include "cli/commands.h"
#include "util/fsutil.h"

static void help(FILE *out)
{
	fprintf(out,
	        "usage: stagesep worstcase SCENARIO [--sigma K] [-o DIR] [--max-runs N] [--quiet]\n"
	        "  For each requirement, the combination of parameter values within K sigma that makes\n"
	        "  it worst: from the sign-stacked corner (every parameter at the end of its range where\n"
	        "  the margin is lower, judged one at a time) a bounded pattern search inside the box;\n"
	        "  then, for a requirement that holds at the nominal point but fails at the worst case,\n"
	        "  the sigma level where it starts to fail (bisection along the worst direction).\n"
	        "  Runs: 1 + 2 per parameter + 1 per requirement, plus the search and bisection.\n"
	        "  --sigma K       the range: nominal +- K standard deviations (the paper: 'equivalent to\n"
	        "                  large sigma values, possibly 9 or 10'); default: each parameter's\n"
	        "                  tolerance (its sigma level). Uniform ones stay in their support\n"
	        "  -o DIR          result folder (default: <scenario name>.worstcase): worstcase.csv,\n"
	        "                  worstcase_params.csv, worstcase_<requirement>.yaml and worstcase.yaml\n"
	        "                  (the tightest requirement), each replayed exactly by\n"
	        "                  stagesep run SCENARIO --case FILE\n"
	        "  --max-runs N    runs of the local search per requirement (default 20 per parameter)\n"
	        "  -j N            worker processes (0, the default: one per core; 1: in this process); under\n"
	        "                  mpirun the other ranks' workers too\n"
	        "  --quiet         no table on stdout\n"
	        "  --strict-units  a dimensional value written as a bare number is an error\n"
	        "exit status: 0 every requirement holds at its worst case, 1 one fails there (or at the\n"
	        "             nominal point), 2 bad input, 3 the nominal run failed or internal failure\n");
}

int ssCmd_Worstcase(int argc, char **argv)
{
	const char *path = NULL, *outDir = NULL;
	int quiet = 0, strictUnits = 0;
	ssWcOptions opt;
	ssWc_DefaultOptions(&opt);
	for (int i = 1; i < argc; ++i) {
		const char *a = argv[i];
		int more = i + 1 < argc;
		if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
			help(stdout);
			return SS_EXIT_OK;
		} else if (!strcmp(a, "-o") && more) {
			outDir = argv[++i];
		} else if (!strcmp(a, "--sigma") && more) {
			char *end;
			opt.sigma = strtod(argv[++i], &end);
			if (*end || !(opt.sigma > 0) || opt.sigma > 20) {
				fprintf(stderr, "stagesep worstcase: --sigma needs a sigma level in (0, 20], not '%s'\n", argv[i]);
				return SS_EXIT_INPUT;
			}
		} else if (!strcmp(a, "--max-runs") && more) {
			if (ssCli_ParseLong(argv[++i], &opt.maxRuns) != 0 || opt.maxRuns < 1) {
				fprintf(stderr, "stagesep worstcase: --max-runs needs a run count >= 1, not '%s'\n", argv[i]);
				return SS_EXIT_INPUT;
			}
		} else if ((!strcmp(a, "-j") || !strcmp(a, "--jobs")) && more) {
			long j;
			if (ssCli_ParseLong(argv[++i], &j) != 0 || j < 0 || j > 4096) {
				fprintf(stderr, "stagesep worstcase: -j needs a worker count >= 0 (0: one per core), not '%s'\n", argv[i]);
				return SS_EXIT_INPUT;
			}
			ssAna_SetJobs((int)j);
		} else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
			quiet = 1;
		} else if (!strcmp(a, "--strict-units")) {
			strictUnits = 1;
		} else if (a[0] == '-' && a[1]) {
			fprintf(stderr, "stagesep worstcase: unknown or incomplete option '%s' (see --help)\n", a);
			return SS_EXIT_INPUT;
		} else if (!path) {
			path = a;
		} else {
			fprintf(stderr, "stagesep worstcase: one scenario only ('%s' is extra)\n", a);
			return SS_EXIT_INPUT;
		}
	}
	if (!path) {
		help(stderr);
		return SS_EXIT_INPUT;
	}
	ssDiag diag;
	ssDiag_Init(&diag);
	ssRegistry *reg = ssCreateRegistry(1);
	ssLoadOptions lopt = ssDefaultLoadOptions();
	lopt.strictUnits = strictUnits;
	ssScenario *s = ssLoadScenarioWith(path, reg, &lopt, &diag);
	ssDiag_Print(&diag, stderr);
	ssDiag_Free(&diag);
	if (!s) {
		ssRegistry_Destroy(reg);
		return SS_EXIT_INPUT;
	}
	ssDiag_Init(&diag);
	int status = SS_EXIT_OK;
	ssWcResult res;
	memset(&res, 0, sizeof res);
	char defaultDir[512];
	if (!outDir) {
		snprintf(defaultDir, sizeof defaultDir, "%s.worstcase", s->name ? s->name : "stagesep");
		outDir = defaultDir;
	}
	if (ssMkdirP(outDir) != 0) {
		fprintf(stderr, "stagesep worstcase: cannot create %s: %s\n", outDir, strerror(errno));
		status = SS_EXIT_INPUT;
		goto done;
	}
	double t0 = ssAna_Now();
	int rc = ssWc_Compute(s, &opt, &res, &diag);
	ssDiag_Print(&diag, stderr);
	if (rc < 0) {
		status = SS_EXIT_INPUT;
		goto done;
	}
	if (rc == 1) {
		fprintf(stderr, "stagesep worstcase: the nominal run failed: %s\n", res.message);
		status = SS_EXIT_INTERNAL;
		goto done;
	}
	if (ssWc_Write(s, &res, outDir) != 0) {
		fprintf(stderr, "stagesep worstcase: cannot write the results in %s: %s\n", outDir, strerror(errno));
		status = SS_EXIT_INPUT;
		goto done;
	}
	if (!quiet) {
		ssWc_Print(s, &res, outDir, stdout);
		printf("\n%d parameters, %d requirements, %ld runs (%ld failed), %.1f s; range: %s; results in %s\n",
		       res.paramCount, res.requirementCount, res.runs, res.failedRuns, (ssAna_Now() - t0) / 1e3,
		       opt.sigma > 0 ? "--sigma" : "the scenario's tolerances", outDir);
	}
	if (res.failedRuns > 0)
		fprintf(stderr, "stagesep worstcase: %ld of %ld runs failed (never taken as a worst case); first: %s\n",
		        res.failedRuns, res.runs, res.message);
	for (int r = 0; r < res.requirementCount; ++r)
		if (res.req[r].verdict == SS_WC_FAILS_WORST || res.req[r].verdict == SS_WC_FAILS_NOMINAL)
			status = SS_EXIT_REQUIREMENT;
done:
	ssWc_Free(&res);
	ssDiag_Free(&diag);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	return status;
}
