/* stagesep rare SCENARIO --requirement NAME [--method subset|form|is] [-n N] [-o DIR]
 * (docs/rare_events.md) */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "analysis/rare_scenario.h"
#include "cli/commands.h"

static void help(FILE *out)
{
	fprintf(out,
	        "usage: stagesep rare SCENARIO [--requirement NAME] [--method subset|form|is] [-n N]\n"
	        "                    [-o DIR] [--seed S] [--p0 P] [--resume] [--quiet]\n"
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
	        "  -o DIR              result folder (default: <scenario name>.rare): rare.json,\n"
	        "                      samples.csv (every run), failures.csv, levels.csv, report.md,\n"
	        "                      figures/rare_levels.png\n"
	        "  --resume            reuse the runs already in DIR/samples.csv (same settings)\n"
	        "  --no-render         write the figure's gnuplot script without rendering it\n"
	        "  --quiet             no progress and no summary on stdout\n"
	        "  --strict-units      a dimensional value written as a bare number is an error\n"
	        "exit status: 0 the estimate was made, 1 no converged estimate (see the message),\n"
	        "             2 bad input or an output folder that cannot be written,\n"
	        "             3 internal failure or interrupted (--resume continues)\n");
}

static int parseLong(const char *text, long *out)
{
	char *end;
	errno = 0;
	long v = strtol(text, &end, 10);
	if (errno || *end || end == text) return -1;
	*out = v;
	return 0;
}

int ssCmd_Rare(int argc, char **argv)
{
	const char *path = NULL, *outDir = NULL, *requirement = NULL;
	int quiet = 0, strictUnits = 0, resume = 0, render = 1, seedGiven = 0;
	ssRareOptions est;
	ssRare_DefaultOptions(&est);
	for (int i = 1; i < argc; ++i) {
		const char *a = argv[i];
		int more = i + 1 < argc;
		if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
			help(stdout);
			return SS_EXIT_OK;
		} else if (!strcmp(a, "-o") && more) {
			outDir = argv[++i];
		} else if (!strcmp(a, "--requirement") && more) {
			requirement = argv[++i];
		} else if (!strcmp(a, "--method") && more) {
			const char *m = argv[++i];
			if (!strcmp(m, "subset")) est.method = SS_RARE_SUBSET;
			else if (!strcmp(m, "form")) est.method = SS_RARE_FORM;
			else if (!strcmp(m, "is")) est.method = SS_RARE_IS;
			else {
				fprintf(stderr, "stagesep rare: --method is subset, form or is, not '%s'\n", m);
				return SS_EXIT_INPUT;
			}
		} else if (!strcmp(a, "-n") && more) {
			long n;
			if (parseLong(argv[++i], &n) != 0 || n < 10 || n > 100000000) {
				fprintf(stderr, "stagesep rare: -n needs a whole number of samples in [10, 1e8], not '%s'\n", argv[i]);
				return SS_EXIT_INPUT;
			}
			est.perLevel = n;
		} else if (!strcmp(a, "--p0") && more) {
			char *end;
			double p = strtod(argv[++i], &end);
			if (*end || !(p > 0.0 && p <= 0.5)) {
				fprintf(stderr, "stagesep rare: --p0 needs a probability in (0, 0.5], not '%s'\n", argv[i]);
				return SS_EXIT_INPUT;
			}
			est.p0 = p;
		} else if (!strcmp(a, "--seed") && more) {
			long v;
			if (parseLong(argv[++i], &v) != 0 || v < 0) {
				fprintf(stderr, "stagesep rare: --seed needs a whole number >= 0, not '%s'\n", argv[i]);
				return SS_EXIT_INPUT;
			}
			est.seed = (uint64_t)v;
			seedGiven = 1;
		} else if (!strcmp(a, "--resume")) {
			resume = 1;
		} else if (!strcmp(a, "--no-render")) {
			render = 0;
		} else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
			quiet = 1;
		} else if (!strcmp(a, "--strict-units")) {
			strictUnits = 1;
		} else if (a[0] == '-' && a[1]) {
			fprintf(stderr, "stagesep rare: unknown or incomplete option '%s' (see --help)\n", a);
			return SS_EXIT_INPUT;
		} else if (!path) {
			path = a;
		} else {
			fprintf(stderr, "stagesep rare: one scenario only ('%s' is extra)\n", a);
			return SS_EXIT_INPUT;
		}
	}
	if (!path) {
		help(stderr);
		return SS_EXIT_INPUT;
	}
	if (est.method == SS_RARE_SUBSET) {
		long nc = (long)floor(est.p0 * (double)est.perLevel + 0.5);
		if (nc < 1 || est.perLevel % nc != 0 || fabs(est.p0 * (double)est.perLevel - (double)nc) > 1e-9) {
			fprintf(stderr, "stagesep rare: subset simulation needs N p0 and 1/p0 whole numbers "
			                "(-n %ld, --p0 %g): e.g. -n 1000 --p0 0.1\n",
			        est.perLevel, est.p0);
			return SS_EXIT_INPUT;
		}
	}
	ssDiag diag;
	ssDiag_Init(&diag);
	ssRegistry *reg = ssCreateRegistry(1);
	ssLoadOptions lopt = ssDefaultLoadOptions();
	lopt.strictUnits = strictUnits;
	lopt.maxHistoryBytes = -1.0; /* the runs keep no history */
	ssScenario *s = ssLoadScenarioWith(path, reg, &lopt, &diag);
	ssDiag_Print(&diag, stderr);
	ssDiag_Free(&diag);
	if (!s) {
		ssRegistry_Destroy(reg);
		return SS_EXIT_INPUT;
	}
	if (!seedGiven && s->mcSeed) est.seed = s->mcSeed;
	char defaultDir[512];
	if (!outDir) {
		snprintf(defaultDir, sizeof defaultDir, "%s.rare", s->name ? s->name : "stagesep");
		outDir = defaultDir;
	}
	ssRareScenarioOptions opt;
	memset(&opt, 0, sizeof opt);
	opt.requirement = requirement;
	opt.estimator = est;
	opt.outDir = outDir;
	opt.resume = resume;
	opt.progress = !quiet && isatty(2);
	opt.render = render;
	ssDiag_Init(&diag);
	ssRareScenarioResult res;
	int rc = ssRare_RunScenario(s, &opt, &res, &diag);
	ssDiag_Print(&diag, stderr);
	int status;
	if (rc < 0) {
		status = SS_EXIT_INPUT;
	} else if (rc == 1) {
		fprintf(stderr, "stagesep rare: interrupted after %ld runs; the finished runs are in %s/samples.csv "
		                "(--resume continues)\n", res.estimate.runs, outDir);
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
