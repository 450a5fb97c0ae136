/* stagesep sensitivity SCENARIO [-o DIR] [--outcome NAME ...] (docs/analysis.md) */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/anaout.h"
#include "analysis/sensitivity.h"
#include "cli/anaopts.h"
#include "cli/commands.h"
#include "util/fsutil.h"

static void help(FILE *out)
{
	fprintf(out,
	        "usage: stagesep sensitivity SCENARIO [-o DIR] [--outcome NAME ...] [--step H] [--campaign DIR]\n"
	        "  Partial-derivative error budget at the nominal point: for every dispersed\n"
	        "  parameter (each copy separately, shared draws as one) the derivative of each\n"
	        "  outcome by central differences with steps H and H/2 standard deviations\n"
	        "  (Richardson-combined; flagged nonlinear, kink, undefined or failed when the\n"
	        "  checks say so), contribution = |derivative| x tolerance, combined directly\n"
	        "  within correlation groups and root-sum-square otherwise. 1 + 4 runs per\n"
	        "  parameter, each the same per-run function as `mc`.\n"
	        "  -o DIR          result folder for budget.csv, report.md and figures/ (default:\n"
	        "                  <scenario name>.sensitivity)\n"
	        "  --campaign DIR  a campaign of the same scenario (`stagesep mc -o DIR`): its standard\n"
	        "                  deviation of each outcome beside the budget's linear one-sigma\n"
	        "                  spread, with a verdict on whether the linear budget explains it\n"
	        "  --no-plot       no bar charts (figures/budget_<outcome>.gp and .png)\n"
	        "  --outcome NAME  an outcome to analyse (repeatable): a runs.csv outcome column\n"
	        "                  (rel.final_speed, min_clearance, upper.max_tipoff, ...) or a\n"
	        "                  requirement's name; default: every requirement's value,\n"
	        "                  min_clearance, each body's max_tipoff and max_coning,\n"
	        "                  rel.final_distance, rel.final_speed and each body's 12 final\n"
	        "                  states (x y z phi_unwrapped theta psi_unwrapped u v w p q r)\n"
	        "  --step H        the larger step in standard deviations (default 0.1)\n"
	        "  -j N            worker processes (0, the default: one per core; 1: in this process); under\n"
	        "                  mpirun the other ranks' workers too\n"
	        "  --quiet         no table on stdout\n"
	        "  --strict-units  a dimensional value written as a bare number is an error\n"
	        "exit status: 0 success, 2 bad input or an output folder that cannot be written,\n"
	        "             3 a run failed (its derivatives are flagged 'failed') or internal failure\n");
}

int ssCmd_Sensitivity(int argc, char **argv)
{
	const char *campaignDir = NULL;
	int status = SS_EXIT_OK;
	double step = 0.1;
	ssAnaOpts o;
	if (ssAnaOpts_Init(&o, "stagesep sensitivity", help,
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
		if (!strcmp(a, "--campaign") && more) {
			campaignDir = argv[++i];
		} else if (!strcmp(a, "--step") && more) {
			char *end;
			step = strtod(argv[++i], &end);
			if (*end || !(step > 0.0) || step > 3.0)
				return ssAnaOpts_Refuse(&o, "--step needs standard deviations in (0, 3]", argv[i]);
		} else if (ssAnaOpts_Rest(&o, a) != 0) {
			return ssAnaOpts_Quit(&o, SS_ANAOPT_BAD);
		}
	}
	if (!o.path) return ssAnaOpts_Quit(&o, SS_ANAOPT_USAGE);
	if (o.haveJobs) ssAna_SetJobs((int)o.jobs);
	ssRegistry *reg;
	char defaultDir[512];
	ssScenario *s = ssAnaOpts_Load(&o, 0, "sensitivity", defaultDir, sizeof defaultDir, &reg);
	if (!s) {
		ssAnaOpts_Free(&o);
		return SS_EXIT_INPUT;
	}
	const char *path = o.path, *outDir = o.outDir;
	const char **names = o.outcomes;
	int nameCount = o.outcomeCount, quiet = o.quiet, noPlot = o.noPlot;
	ssDiag diag;
	ssDiag_Init(&diag);
	ssSensResult res;
	char *csv = NULL;
	ssSensCampaign *cmp = NULL;
	ssFigureList figs = {0, 0, NULL};
	if (s->dispersionCount == 0) {
		fprintf(stderr, "stagesep sensitivity: %s has no dispersions: no parameter to differentiate\n", path);
		status = SS_EXIT_INPUT;
		memset(&res, 0, sizeof res);
		goto done;
	}
	/* the folder first, so a bad -o costs no runs */
	if (ssMkdirP(outDir) != 0) {
		fprintf(stderr, "stagesep sensitivity: cannot create %s: %s\n", outDir, strerror(errno));
		status = SS_EXIT_INPUT;
		memset(&res, 0, sizeof res);
		goto done;
	}
	int rc = ssSens_Compute(s, names, nameCount, step, &res, &diag);
	ssDiag_Print(&diag, stderr);
	if (rc < 0) {
		status = rc == -2 ? SS_EXIT_INTERNAL : SS_EXIT_INPUT; /* -2: out of memory */
		goto done;
	}
	if (rc == 1) {
		fprintf(stderr, "stagesep sensitivity: the nominal run failed: %s\n", res.nominalMessage);
		status = SS_EXIT_INTERNAL;
		goto done;
	}
	csv = ssPathJoin(outDir, "budget.csv");
	if (!csv || ssSens_WriteCsv(s, &res, csv) != 0) {
		fprintf(stderr, "stagesep sensitivity: cannot write %s: %s\n", csv ? csv : outDir, strerror(errno));
		status = SS_EXIT_INPUT;
		goto done;
	}
	if (campaignDir) {
		cmp = calloc((size_t)res.outcomeCount + 1, sizeof *cmp);
		char why[600];
		if (!cmp || ssSens_CompareCampaign(s, &res, campaignDir, cmp, why, sizeof why) != 0) {
			fprintf(stderr, "stagesep sensitivity: --campaign %s: %s\n", campaignDir, cmp ? why : "out of memory");
			status = SS_EXIT_INPUT;
			goto done;
		}
	}
	if (!noPlot) {
		char why[600];
		if (ssSens_WriteFigures(s, &res, outDir, &figs) != 0) {
			fprintf(stderr, "stagesep sensitivity: cannot write the figures in %s: %s\n", outDir, strerror(errno));
		} else if (ssAna_Render(outDir, &figs, why, sizeof why) < figs.count) {
			fprintf(stderr, "stagesep sensitivity: warning: %s\n", why[0] ? why : "a figure did not render");
		}
	}
	if (ssSens_WriteReport(s, &res, cmp, campaignDir, outDir, &figs) != 0) {
		fprintf(stderr, "stagesep sensitivity: cannot write %s/report.md: %s\n", outDir, strerror(errno));
		status = SS_EXIT_INPUT;
		goto done;
	}
	if (!quiet) {
		ssSens_PrintTable(s, &res, stdout);
		if (cmp) ssSens_PrintCampaign(&res, cmp, campaignDir, stdout);
		printf("\n%d parameters, %d outcomes, %ld runs (%ld failed); step %g and %g sd; results in %s "
		       "(budget.csv, report.md%s)\n",
		       res.paramCount, res.outcomeCount, res.runs, res.failedRuns, step, step / 2, outDir,
		       figs.count ? ", figures/" : "");
	}
	if (res.failedRuns > 0) {
		fprintf(stderr, "stagesep sensitivity: %ld of %ld runs failed; their derivatives are flagged 'failed'\n",
		        res.failedRuns, res.runs);
		status = SS_EXIT_INTERNAL;
	}
done:
	free(csv);
	free(cmp);
	ssFigureList_Free(&figs);
	ssSens_Free(&res);
	ssDiag_Free(&diag);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssAnaOpts_Free(&o);
	return status;
}
