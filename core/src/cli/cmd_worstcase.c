/* stagesep worstcase SCENARIO [--sigma K] [-o DIR] (docs/analysis.md) */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/anaout.h"
#include "analysis/worstcase.h"
#include "cli/anaopts.h"
#include "cli/cliutil.h"
#include "cli/commands.h"
#include "util/fsutil.h"

static void help(FILE *out)
{
	fprintf(out,
	        "usage: stagesep worstcase SCENARIO [--sigma K] [-o DIR] [--max-runs N] [--quiet]\n"
	        "  For each requirement, the combination of parameter values within K sigma that makes\n"
	        "  it worst: from the sign-stacked corner (every parameter at the end of its range where\n"
	        "  the margin is lower, judged one at a time) a bounded pattern search inside the box\n"
	        "  over the parameters that matter to it (effect >= 1e-3 of the largest); a correlation\n"
	        "  group is searched in rare's independent standard normals, so the worst case keeps\n"
	        "  the scenario's correlations;\n"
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
	        "  --max-runs N    runs of the local search per requirement (default 20 per active\n"
	        "                  parameter)\n"
	        "  -j N            worker processes (0, the default: one per core; 1: in this process); under\n"
	        "                  mpirun the other ranks' workers too\n"
	        "  --quiet         no table on stdout\n"
	        "  --strict-units  a dimensional value written as a bare number is an error\n"
	        "exit status: 0 every requirement holds at its worst case, 1 one fails there (or at the\n"
	        "             nominal point), 2 bad input, 3 the nominal run failed or internal failure\n");
}

int ssCmd_Worstcase(int argc, char **argv)
{
	ssWcOptions opt;
	ssWc_DefaultOptions(&opt);
	ssAnaOpts o;
	if (ssAnaOpts_Init(&o, "stagesep worstcase", help,
	                   SS_ANAOPT_OUTDIR | SS_ANAOPT_JOBS | SS_ANAOPT_QUIET | SS_ANAOPT_STRICT | SS_ANAOPT_SCENARIO,
	                   argc) != 0)
		return SS_EXIT_INTERNAL;
	for (int i = 1; i < argc; ++i) {
		const char *a = argv[i];
		int more = i + 1 < argc;
		int got = ssAnaOpts_Parse(&o, argc, argv, &i);
		if (got == SS_ANAOPT_TAKEN) continue;
		if (got != SS_ANAOPT_OTHER) return ssAnaOpts_Quit(&o, got);
		const char *bad = NULL;
		if (!strcmp(a, "--sigma") && more) {
			char *end;
			opt.sigma = strtod(argv[++i], &end);
			if (*end || !(opt.sigma > 0) || opt.sigma > 20) bad = "--sigma needs a sigma level in (0, 20]";
		} else if (!strcmp(a, "--max-runs") && more) {
			if (ssCli_ParseLong(argv[++i], &opt.maxRuns) != 0 || opt.maxRuns < 1)
				bad = "--max-runs needs a run count >= 1";
		} else if (ssAnaOpts_Rest(&o, a) != 0) {
			return ssAnaOpts_Quit(&o, SS_ANAOPT_BAD);
		}
		if (bad) return ssAnaOpts_Refuse(&o, bad, argv[i]);
	}
	if (!o.path) return ssAnaOpts_Quit(&o, SS_ANAOPT_USAGE);
	if (o.haveJobs) ssAna_SetJobs((int)o.jobs);
	ssRegistry *reg;
	char defaultDir[512];
	ssScenario *s = ssAnaOpts_Load(&o, 0, "worstcase", defaultDir, sizeof defaultDir, &reg);
	if (!s) {
		ssAnaOpts_Free(&o);
		return SS_EXIT_INPUT;
	}
	const char *outDir = o.outDir;
	int quiet = o.quiet;
	ssDiag diag;
	ssDiag_Init(&diag);
	int status = SS_EXIT_OK;
	ssWcResult res;
	memset(&res, 0, sizeof res);
	if (ssMkdirP(outDir) != 0) {
		fprintf(stderr, "stagesep worstcase: cannot create %s: %s\n", outDir, strerror(errno));
		status = SS_EXIT_INPUT;
		goto done;
	}
	double t0 = ssAna_Now();
	int rc = ssWc_Compute(s, &opt, &res, &diag);
	ssDiag_Print(&diag, stderr);
	if (rc < 0) {
		status = rc == -2 ? SS_EXIT_INTERNAL : SS_EXIT_INPUT; /* -2: out of memory */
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
		if (ssWc_Print(s, &res, outDir, stdout) != 0) {
			fprintf(stderr, "stagesep worstcase: out of memory (the printed table)\n");
			status = SS_EXIT_INTERNAL;
			goto done;
		}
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
	ssAnaOpts_Free(&o);
	return status;
}
