/* stagesep rare SCENARIO --requirement NAME [--method subset|form|is] [-n N] [-o DIR]
 * (docs/rare_events.md) */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "analysis/rare_scenario.h"
#include "cli/anaopts.h"
#include "cli/cliutil.h"
#include "cli/commands.h"
#include "mc/mc.h"
#include "mc/stdnormal.h"
#include "output/runfolder.h"
#include "util/fsutil.h"

static void help(FILE *out)
{
	fprintf(out,
	        "usage: stagesep rare SCENARIO [--requirement NAME] [--method subset|form|is] [-n N]\n"
	        "                    [-o DIR] [-j JOBS] [--seed S] [--p0 P] [--resume] [--quiet]\n"
	        "  Probability that a requirement fails when it is far too rare for a plain Monte\n"
	        "  Carlo campaign: the requirement's margin as a function of the dispersions mapped\n"
	        "  to independent standard normals (docs/rare_events.md).\n"
	        "  --requirement NAME  the requirement (default: the scenario's only one)\n"
	        "  --method subset     subset simulation (Au and Beck 2001, adaptive conditional\n"
	        "                      sampling): P(fail), its CoV with the chain correlation, levels\n"
	        "  --method form       FORM: the design point (most probable failure point), beta,\n"
	        "                      P_FORM = Phi(-beta), no sampling (1 + 2 d runs per iteration)\n"
	        "  --method is         FORM, then importance sampling of N runs around its design point\n"
	        "  -n N                samples per level (subset) or importance samples (default 1000)\n"
	        "  --p0 P              subset level probability (default 0.1; N P and 1/P whole)\n"
	        "  --seed S            random seed (default: the scenario's monte_carlo.seed, else 1)\n"
	        "  -j JOBS             worker processes for each batch of runs (default: one per\n"
	        "                      online core); the result does not depend on JOBS\n"
	        "  -o DIR              result folder (default: <scenario name>.rare): rare.json,\n"
	        "                      samples.csv (every run), failures.csv, levels.csv, report.md,\n"
	        "                      figures/rare_levels.png\n"
	        "  --resume            reuse the runs already in DIR/samples.csv (same settings)\n"
	        "  --replay TAG        rerun one run of DIR/samples.csv (TAG: its first four fields,\n"
	        "                      e.g. S,3,12,7 or F,2,-1,0) with history.csv and summary.json\n"
	        "                      in DIR/replay (or --replay-dir OUT), as `run` writes them\n"
	        "  --no-render         write the figure's gnuplot script without rendering it\n"
	        "  --quiet             no progress and no summary on stdout\n"
	        "  --strict-units      a dimensional value written as a bare number is an error\n"
	        "exit status: 0 the estimate was made, 1 no converged estimate (see the message),\n"
	        "             2 bad input or an output folder that cannot be written,\n"
	        "             3 internal failure or interrupted (--resume continues)\n");
}

/* Reruns the journal's run `tag` into a run folder (history.csv, summary.json), as `run`
 * writes one, and prints its margin beside the journal's. */
static int replay(ssScenario *s, const char *dir, const char *tag, const char *outDir, int quiet,
                  const char *requirement)
{
	int req = -1; /* the analysed requirement: named, or the only one */
	for (int r = 0; r < s->requirementCount; ++r)
		if (requirement ? !strcmp(s->requirements[r].name, requirement) : s->requirementCount == 1) req = r;
	ssDiag diag;
	ssDiag_Init(&diag);
	int status = SS_EXIT_INPUT;
	double journalMargin = NAN;
	double *values = calloc((size_t)s->dispersionCount + 1, sizeof *values);
	if (!values || ssRare_ReadJournalRun(dir, tag, s, values, &journalMargin, &diag) != 0) {
		ssDiag_Print(&diag, stderr);
		goto done;
	}
	ssDiag_Print(&diag, stderr);
	ssDiag_Free(&diag);
	ssDiag_Init(&diag);
	if (ssMkdirP(outDir) != 0) {
		fprintf(stderr, "stagesep rare: cannot create %s: %s\n", outDir, strerror(errno));
		goto done;
	}
	ssRunOptions opt = ssDefaultRunOptions();
	opt.quiet = 1;
	opt.values = values; /* the journal row's values, applied to the run's own copies */
	ssRunOutcome out;
	int rc = ssWriteRunFolder(s, outDir, &opt, -1, 0, &out, &diag);
	ssDiag_Print(&diag, stderr);
	if (rc != 0) {
		status = rc == SS_RUNFOLDER_IO_ERROR ? SS_EXIT_INPUT : SS_EXIT_INTERNAL;
		goto done;
	}
	if (!quiet) ssCli_PrintRunSummary(stdout, s, &out, outDir);
	status = SS_EXIT_OK;
	if (out.status != SS_RUN_OK) {
		fprintf(stderr, "stagesep rare: the replayed run failed: %s\n", out.message);
		status = SS_EXIT_INTERNAL;
	} else {
		for (int r = 0; r < out.requirementCount; ++r)
			if (!out.requirementPass[r]) status = SS_EXIT_REQUIREMENT;
		if (!quiet) {
			printf("replay of %s: margins (SI) now", tag);
			for (int r = 0; r < out.requirementCount; ++r)
				printf(" %s %.17g", s->requirements[r].name, out.requirementMargin[r]);
			printf("; the journal's margin %.17g\n", journalMargin);
			if (req >= 0 && req < out.requirementCount)
				printf("replay margin %.17g journal %.17g\n", out.requirementMargin[req], journalMargin);
		}
	}
done:
	free(values);
	ssDiag_Free(&diag);
	return status;
}

int ssCmd_Rare(int argc, char **argv)
{
	const char *requirement = NULL, *replayTag = NULL, *replayDir = NULL;
	int resume = 0, render = 1, seedGiven = 0;
	ssRareOptions est;
	ssRare_DefaultOptions(&est);
	ssAnaOpts o;
	if (ssAnaOpts_Init(&o, "stagesep rare", help,
	                   SS_ANAOPT_OUTDIR | SS_ANAOPT_JOBS | SS_ANAOPT_QUIET | SS_ANAOPT_STRICT | SS_ANAOPT_SCENARIO,
	                   argc) != 0)
		return SS_EXIT_INTERNAL;
	o.jobsMin = 1;
	o.jobsMax = 64;
	for (int i = 1; i < argc; ++i) {
		const char *a = argv[i];
		int more = i + 1 < argc;
		int got = ssAnaOpts_Parse(&o, argc, argv, &i);
		if (got == SS_ANAOPT_TAKEN) continue;
		if (got != SS_ANAOPT_OTHER) return ssAnaOpts_Quit(&o, got);
		const char *bad = NULL;
		if (!strcmp(a, "--requirement") && more) {
			requirement = argv[++i];
		} else if (!strcmp(a, "--method") && more) {
			const char *m = argv[++i];
			if (!strcmp(m, "subset")) est.method = SS_RARE_SUBSET;
			else if (!strcmp(m, "form")) est.method = SS_RARE_FORM;
			else if (!strcmp(m, "is")) est.method = SS_RARE_IS;
			else bad = "--method is subset, form or is";
		} else if (!strcmp(a, "-n") && more) {
			long n;
			if (ssCli_ParseLong(argv[++i], &n) != 0 || n < 10 || n > 100000000)
				bad = "-n needs a whole number of samples in [10, 1e8]";
			else
				est.perLevel = n;
		} else if (!strcmp(a, "--p0") && more) {
			char *end;
			double p = strtod(argv[++i], &end);
			if (*end || !(p > 0.0 && p <= 0.5)) bad = "--p0 needs a probability in (0, 0.5]";
			else est.p0 = p;
		} else if (!strcmp(a, "--seed") && more) {
			long v;
			if (ssCli_ParseLong(argv[++i], &v) != 0 || v < 0) {
				bad = "--seed needs a whole number >= 0";
			} else {
				est.seed = (uint64_t)v;
				seedGiven = 1;
			}
		} else if (!strcmp(a, "--replay") && more) {
			replayTag = argv[++i];
		} else if (!strcmp(a, "--replay-dir") && more) {
			replayDir = argv[++i];
		} else if (!strcmp(a, "--resume")) {
			resume = 1;
		} else if (!strcmp(a, "--no-render")) {
			render = 0;
		} else if (ssAnaOpts_Rest(&o, a) != 0) {
			return ssAnaOpts_Quit(&o, SS_ANAOPT_BAD);
		}
		if (bad) return ssAnaOpts_Refuse(&o, bad, argv[i]);
	}
	if (!o.path) return ssAnaOpts_Quit(&o, SS_ANAOPT_USAGE);
	if (est.method == SS_RARE_SUBSET) {
		long nc = (long)floor(est.p0 * (double)est.perLevel + 0.5);
		if (nc < 1 || est.perLevel % nc != 0 || fabs(est.p0 * (double)est.perLevel - (double)nc) > 1e-9) {
			fprintf(stderr, "stagesep rare: subset simulation needs N p0 and 1/p0 whole numbers "
			                "(-n %ld, --p0 %g): e.g. -n 1000 --p0 0.1\n",
			        est.perLevel, est.p0);
			return ssAnaOpts_Quit(&o, SS_ANAOPT_BAD);
		}
	}
	ssRegistry *reg;
	char defaultDir[512];
	ssScenario *s = ssAnaOpts_Load(&o, -1.0 /* the runs keep no history */, "rare", defaultDir, sizeof defaultDir, &reg);
	ssAnaOpts_Free(&o); /* no --outcome: nothing of it is used below */
	if (!s) return SS_EXIT_INPUT;
	if (!seedGiven && s->mcSeed) est.seed = s->mcSeed;
	const char *outDir = o.outDir;
	int quiet = o.quiet;
	long jobs = o.haveJobs ? o.jobs : sysconf(_SC_NPROCESSORS_ONLN);
	ssDiag diag;
	if (replayTag) {
		char out[1024];
		snprintf(out, sizeof out, "%s/replay", outDir);
		int st = replay(s, outDir, replayTag, replayDir ? replayDir : out, quiet, requirement);
		ssScenario_Destroy(s);
		ssRegistry_Destroy(reg);
		return st;
	}
	ssRareScenarioOptions opt;
	memset(&opt, 0, sizeof opt);
	opt.requirement = requirement;
	opt.estimator = est;
	opt.outDir = outDir;
	opt.resume = resume;
	opt.progress = !quiet && isatty(2);
	opt.log = (ssMessageLog){ssCli_PrintMessage, (void *)&ssCliRareMessages};
	opt.render = render;
	opt.jobs = jobs > 0 ? (int)jobs : 1;
	ssDiag_Init(&diag);
	ssRareScenarioResult res;
	int rc = ssRare_RunScenario(s, &opt, &res, &diag);
	ssDiag_Print(&diag, stderr);
	int status;
	if (rc < 0) {
		status = SS_EXIT_INPUT;
	} else if (rc == 1) {
		fprintf(stderr, "stagesep rare: interrupted; every finished run is in %s/samples.csv "
		                "(--resume continues from them)\n", outDir);
		status = SS_EXIT_INTERNAL;
	} else {
		const ssRareResult *e = &res.estimate;
		if (!quiet) {
			printf("%s: %s\n", s->requirements[res.requirement].name, res.verdict);
			if (e->designPoint && isfinite(e->beta))
				printf("FORM: beta %.4g, P_FORM %.3g, design point in %s/report.md and rare.json\n",
				       e->beta, e->pForm, outDir);
			if (res.reusedRuns) printf("%ld runs reused from the journal\n", res.reusedRuns);
			printf("results in %s\n", outDir);
		}
		if (e->message[0]) fprintf(stderr, "stagesep rare: %s\n", e->message);
		status = e->converged ? SS_EXIT_OK : SS_EXIT_REQUIREMENT;
	}
	ssRare_FreeScenarioResult(&res);
	ssDiag_Free(&diag);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	return status;
}
