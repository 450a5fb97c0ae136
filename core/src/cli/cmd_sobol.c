/* stagesep mc SCENARIO --sampling sobol [-n N] [--seed S] [-o DIR] (docs/analysis.md) */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "analysis/anaout.h"
#include "analysis/sobol.h"
#include "cli/anaopts.h"
#include "cli/cliutil.h"
#include "cli/commands.h"
#include "util/fsutil.h"

static void help(FILE *out)
{
	fprintf(out,
	        "usage: stagesep mc SCENARIO --sampling sobol [-n N] [--seed S] [--base sobol|lhs] [-o DIR]\n"
	        "                  [--outcome NAME ...] [--bootstrap B] [--no-plot] [--quiet] [--strict-units]\n"
	        "  Sobol' indices by Saltelli's scheme: base matrices A and B of N runs each and, per\n"
	        "  parameter, A with that parameter from B: N (k + 2) runs for k parameters. First-order\n"
	        "  (Saltelli 2010) and total (Jansen) indices of each outcome per parameter, 95 %% bootstrap\n"
	        "  intervals.\n"
	        "  -n N            base sample size (default 1024; a power of 2 suits the Sobol' sequence)\n"
	        "  --base B        sobol: A and B are the two halves of a digitally shifted Sobol' sequence\n"
	        "                  (GSL; at most 20 independent dispersions); lhs: two independent Latin\n"
	        "                  hypercubes. Default: sobol when it fits, else lhs with a warning\n"
	        "  --seed S        seed of the shift or the hypercubes and of the bootstrap (default: the\n"
	        "                  scenario's monte_carlo.seed, else 1)\n"
	        "  -o DIR          result folder (default: <scenario name>.sobol): sensitivity.json, runs.csv\n"
	        "                  (every run of the design), figures/\n"
	        "  --outcome NAME  as in `stagesep sensitivity` (repeatable; default: every requirement's\n"
	        "                  value, min_clearance, each body's max_tipoff, rel.final_distance/speed)\n"
	        "  -j N            worker processes (0, the default: one per core; 1: in this process); under\n"
	        "                  mpirun the other ranks' workers too\n"
	        "  --bootstrap B   bootstrap resamples for the intervals (default 200)\n"
	        "exit status: 0 success, 2 bad input, 3 runs failed (their rows are left out)\n");
}

int ssCmd_McSobol(int argc, char **argv)
{
	long N = 1024, bootstrap = 200;
	ssSobolBase base = SS_SOBOL_BASE_AUTO;
	uint64_t seed = 0;
	int haveSeed = 0, status = SS_EXIT_OK;
	ssAnaOpts o;
	if (ssAnaOpts_Init(&o, "stagesep mc", help,
	                   SS_ANAOPT_OUTDIR | SS_ANAOPT_OUTCOME | SS_ANAOPT_JOBS | SS_ANAOPT_QUIET | SS_ANAOPT_STRICT |
	                           SS_ANAOPT_NOPLOT | SS_ANAOPT_SCENARIO,
	                   argc) != 0)
		return SS_EXIT_INTERNAL;
	for (int i = 1; i < argc; ++i) {
		const char *a = argv[i];
		int more = i + 1 < argc;
		int got = ssAnaOpts_Parse(&o, argc, argv, &i);
		if (got == SS_ANAOPT_TAKEN) continue;
		if (got != SS_ANAOPT_OTHER) return ssAnaOpts_Quit(&o, got);
		const char *bad = NULL;
		if (!strcmp(a, "--sampling") && more) {
			++i; /* sobol: how we got here */
		} else if ((!strcmp(a, "-n") || !strcmp(a, "--runs")) && more) {
			if (ssCli_ParseLong(argv[++i], &N) != 0 || N < 16 || N > 10000000)
				bad = "-n needs a base size in [16, 1e7] for sobol";
		} else if (!strcmp(a, "--seed") && more) {
			if (ssCli_ParseU64(argv[++i], &seed) != 0) bad = "--seed needs an unsigned integer";
			haveSeed = 1;
		} else if (!strcmp(a, "--base") && more) {
			++i;
			if (!strcasecmp(argv[i], "sobol"))
				base = SS_SOBOL_BASE_SEQUENCE;
			else if (!strcasecmp(argv[i], "lhs"))
				base = SS_SOBOL_BASE_LHS;
			else
				bad = "--base is sobol or lhs";
		} else if (!strcmp(a, "--bootstrap") && more) {
			if (ssCli_ParseLong(argv[++i], &bootstrap) != 0 || bootstrap < 0 || bootstrap > 100000)
				bad = "--bootstrap needs a count in [0, 100000]";
		} else if (a[0] == '-' && a[1]) {
			fprintf(stderr, "stagesep mc: option '%s' is not one of --sampling sobol's (see --sampling sobol --help)\n", a);
			return ssAnaOpts_Quit(&o, SS_ANAOPT_BAD);
		} else if (ssAnaOpts_Rest(&o, a) != 0) {
			return ssAnaOpts_Quit(&o, SS_ANAOPT_BAD);
		}
		if (bad) return ssAnaOpts_Refuse(&o, bad, argv[i]);
	}
	if (!o.path) return ssAnaOpts_Quit(&o, SS_ANAOPT_USAGE);
	if (o.haveJobs) ssAna_SetJobs((int)o.jobs);
	ssRegistry *reg;
	char defaultDir[512];
	ssScenario *s = ssAnaOpts_Load(&o, -1 /* no history is written */, "sobol", defaultDir, sizeof defaultDir, &reg);
	if (!s) {
		ssAnaOpts_Free(&o);
		return SS_EXIT_INPUT;
	}
	const char *outDir = o.outDir;
	const char **names = o.outcomes;
	int nameCount = o.outcomeCount, quiet = o.quiet, noPlot = o.noPlot;
	ssDiag diag;
	if (!haveSeed) seed = s->mcSeed;
	ssDiag_Init(&diag);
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
	ssSobolOptions so;
	ssSobol_DefaultOptions(&so);
	so.base = N;
	so.seed = seed;
	so.bootstrap = (int)bootstrap;
	so.sampling = base;
	char *runsPath = ssPathJoin(outDir, "runs.csv");
	so.runsPath = runsPath;
	int rc = runsPath ? ssSobol_Run(s, &so, names, nameCount, &res, &diag) : -2;
	free(runsPath);
	ssDiag_Print(&diag, stderr); /* errors, or the warning of a base that fell back to LHS */
	if (rc != 0) {
		status = rc == -2 ? SS_EXIT_INTERNAL : SS_EXIT_INPUT; /* -2: out of memory; -3: runs.csv unwritable */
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
		if (ssSobol_Print(s, &res, stdout) != 0) {
			fprintf(stderr, "stagesep mc: out of memory (the printed table)\n");
			status = SS_EXIT_INTERNAL;
			goto done;
		}
		printf("\n%d parameters, N = %ld, base samples: %s, %ld runs (%ld failed), %.1f s; results in %s "
		       "(sensitivity.json, runs.csv%s); replay run I: stagesep run SCENARIO --case %s/runs.csv:I\n",
		       res.paramCount, N,
		       res.sampling == SS_SOBOL_BASE_SEQUENCE ? "Sobol' sequence" : "Latin hypercubes", res.runs,
		       res.failedRuns, seconds, outDir, figs.count ? ", figures/" : "", outDir);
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
	ssAnaOpts_Free(&o);
	return status;
}
