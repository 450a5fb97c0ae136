/* stagesep sweep SCENARIO --param PATH --from A --to B --steps N [--param ...] [-o DIR]
 * (docs/analysis.md) */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "analysis/anaout.h"
#include "analysis/sweep.h"
#include "cli/cliutil.h"
#include "cli/commands.h"
#include "mc/mc.h"
#include "util/fsutil.h"
#include "util/units.h"

static void help(FILE *out)
{
	fprintf(out,
	        "usage: stagesep sweep SCENARIO --param PATH --from A --to B --steps N\n"
	        "                      [--param PATH2 --from A2 --to B2 --steps N2] [-o DIR]\n"
	        "                      [--outcome NAME ...] [-j JOBS] [--no-plot] [--quiet] [--strict-units]\n"
	        "  Steps one scenario value (two for a grid) from A to B and makes a nominal run at\n"
	        "  every point, the value written into the scenario at its place.\n"
	        "  --param PATH    the value's scenario path: list items by name\n"
	        "                  (mechanisms.springs.stiffness, bodies.upper.inertia.Ixz,\n"
	        "                  bodies.upper.mass), an item of a per-copy list with [i]; a dispersed\n"
	        "                  value's nominal. --from/--to/--steps belong to the --param before them\n"
	        "  --from A --to B the range with its unit ('20000 N/m', '2.5 deg'; without a unit:\n"
	        "                  the unit the scenario writes the value in)\n"
	        "  --steps N       points from A to B, both included (>= 2; at most 10000 in all)\n"
	        "  -o DIR          result folder (default: <scenario name>.sweep): sweep.csv, figures/\n"
	        "  --outcome NAME  an outcome to draw (repeatable): a runs.csv outcome column or a\n"
	        "                  requirement's name; default: every requirement's value, min_clearance,\n"
	        "                  each body's max_tipoff, rel.final_distance and rel.final_speed\n"
	        "  -j JOBS         worker processes for the points (default: one per online core; per\n"
	        "                  rank under mpirun, where the ranks run points too); the results do\n"
	        "                  not depend on JOBS or the ranks\n"
	        "  --no-plot       no figures\n"
	        "exit status: 0 success, 2 bad input, 3 a point's run failed (it stays in sweep.csv as\n"
	        "             failed with its message)\n");
}

static int parseValue(const char *text, double *v, char *unit, size_t unitSize)
{
	const char *u;
	if (ssUnits_Split(text, v, &u) != 0) return -1;
	if (*u && !ssUnits_IsValid(u)) return -2;
	snprintf(unit, unitSize, "%s", u);
	return 0;
}

static int findOutcome(const ssScenario *s, const char *name)
{
	int no = ssMc_OutcomeCount(s);
	for (int k = 0; k < no; ++k) {
		char col[256];
		ssMc_OutcomeName(s, k, col, sizeof col);
		size_t n = strcspn(col, "[");
		if (!strcasecmp(col, name) || (strlen(name) == n && !strncasecmp(col, name, n))) return k;
	}
	const char *bare = !strncasecmp(name, "value.", 6) ? name + 6 : name;
	for (int r = 0; r < s->requirementCount; ++r)
		if (s->requirements[r].name && !strcasecmp(bare, s->requirements[r].name)) return -1 - r;
	return SS_MC_BODY_COLUMNS * 1000; /* none */
}

int ssCmd_Sweep(int argc, char **argv)
{
	const char *path = NULL, *outDir = NULL;
	ssSweepAxis axes[SS_SWEEP_MAX_AXES];
	memset(axes, 0, sizeof axes);
	char fromUnit[SS_SWEEP_MAX_AXES][64] = {"", ""}, toUnit[SS_SWEEP_MAX_AXES][64] = {"", ""};
	int haveFrom[2] = {0, 0}, haveTo[2] = {0, 0};
	int axisCount = 0, quiet = 0, strictUnits = 0, noPlot = 0;
	const char **names = calloc((size_t)argc + 1, sizeof *names);
	int nameCount = 0;
	if (!names) return SS_EXIT_INTERNAL;
	int status = SS_EXIT_OK;
#define BAD(...)                                                   \
	do {                                                           \
		fprintf(stderr, "stagesep sweep: " __VA_ARGS__);           \
		fputc('\n', stderr);                                       \
		free(names);                                               \
		return SS_EXIT_INPUT;                                      \
	} while (0)
	for (int i = 1; i < argc; ++i) {
		const char *a = argv[i];
		int more = i + 1 < argc;
		int ax = axisCount - 1;
		if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
			help(stdout);
			free(names);
			return SS_EXIT_OK;
		} else if (!strcmp(a, "-o") && more) {
			outDir = argv[++i];
		} else if (!strcmp(a, "--param") && more) {
			if (axisCount == SS_SWEEP_MAX_AXES) BAD("two --param at most (a grid)");
			axes[axisCount++].path = argv[++i];
		} else if ((!strcmp(a, "--from") || !strcmp(a, "--to")) && more) {
			if (ax < 0) BAD("%s before any --param: it belongs to the --param before it", a);
			int from = !strcmp(a, "--from");
			double v;
			int rc = parseValue(argv[++i], &v, from ? fromUnit[ax] : toUnit[ax], 64);
			if (rc == -1) BAD("%s needs a number with its unit ('20000 N/m'), not '%s'", a, argv[i]);
			if (rc == -2) BAD("%s '%s': unknown unit", a, argv[i]);
			if (from) axes[ax].from = v, haveFrom[ax] = 1;
			else axes[ax].to = v, haveTo[ax] = 1;
		} else if (!strcmp(a, "--steps") && more) {
			long n;
			if (ax < 0) BAD("--steps before any --param: it belongs to the --param before it");
			if (ssCli_ParseLong(argv[++i], &n) != 0 || n < 2 || n > 10000)
				BAD("--steps needs a number of points in [2, 10000], not '%s'", argv[i]);
			axes[ax].steps = (int)n;
		} else if (!strcmp(a, "--outcome") && more) {
			names[nameCount++] = argv[++i];
		} else if ((!strcmp(a, "-j") || !strcmp(a, "--jobs")) && more) {
			long j;
			if (ssCli_ParseLong(argv[++i], &j) != 0 || j < 0 || j > 4096)
				BAD("-j needs a worker count >= 0 (0: one per core), not '%s'", argv[i]);
			ssAna_SetJobs((int)j);
		} else if (!strcmp(a, "--no-plot")) {
			noPlot = 1;
		} else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
			quiet = 1;
		} else if (!strcmp(a, "--strict-units")) {
			strictUnits = 1;
		} else if (a[0] == '-' && a[1]) {
			BAD("unknown or incomplete option '%s' (see --help)", a);
		} else if (!path) {
			path = a;
		} else {
			BAD("one scenario only ('%s' is extra)", a);
		}
	}
	if (!path || axisCount == 0) {
		help(stderr);
		free(names);
		return SS_EXIT_INPUT;
	}
	long points = 1;
	for (int a = 0; a < axisCount; ++a) {
		if (!haveFrom[a] || !haveTo[a] || axes[a].steps < 2)
			BAD("--param %s needs --from, --to and --steps after it", axes[a].path);
		if (fromUnit[a][0] && toUnit[a][0] && strcmp(fromUnit[a], toUnit[a]))
			BAD("--param %s: --from and --to in the same unit please ('%s' and '%s')", axes[a].path, fromUnit[a],
			    toUnit[a]);
		snprintf(axes[a].unit, sizeof axes[a].unit, "%.63s", fromUnit[a][0] ? fromUnit[a] : toUnit[a]);
		points *= axes[a].steps;
	}
	if (points > 10000) BAD("%ld points: at most 10000", points);
	if (axisCount == 2 && !strcmp(axes[0].path, axes[1].path)) BAD("the two --param are the same value");

	size_t len = 0;
	char why[256];
	if (ssFile_CheckRegular(path, 16u << 20, why, sizeof why) != 0) BAD("%s: %s", path, why);
	char *text = ssReadFile(path, &len);
	if (!text) BAD("%s: %s", path, strerror(errno));
	ssDiag diag;
	ssDiag_Init(&diag);
	for (int a = 0; a < axisCount; ++a) {
		char given[64];
		snprintf(given, sizeof given, "%s", axes[a].unit);
		if (ssSweep_Resolve(text, len, path, &axes[a], &diag) != 0) {
			status = SS_EXIT_INPUT;
			break;
		}
		const char *ou;
		double ov;
		if (given[0] && ssUnits_Split(axes[a].original, &ov, &ou) == 0 && *ou && !ssUnits_AreConvertible(given, ou)) {
			ssDiag_Add(&diag, SS_DIAG_ERROR, path, axes[a].line, axes[a].column, axes[a].path,
			           "--from/--to in '%s', which does not convert to the value's unit '%s'", given, ou);
			status = SS_EXIT_INPUT;
			break;
		}
	}
	if (axisCount == 2 && status == SS_EXIT_OK && axes[0].offset == axes[1].offset) {
		ssDiag_Add(&diag, SS_DIAG_ERROR, path, axes[0].line, axes[0].column, axes[1].path,
		           "the two --param name the same value");
		status = SS_EXIT_INPUT;
	}
	ssDiag_Print(&diag, stderr);
	ssDiag_Free(&diag);
	if (status != SS_EXIT_OK) {
		free(text);
		free(names);
		return status;
	}
	ssDiag_Init(&diag);
	ssRegistry *reg = ssCreateRegistry(1);
	ssLoadOptions lopt = ssDefaultLoadOptions();
	lopt.strictUnits = strictUnits;
	ssSweepResult res;
	memset(&res, 0, sizeof res);
	ssFigureList figs = {0, 0, NULL};
	int *which = NULL;
	char defaultDir[512];
	double t0 = ssAna_Now();
	int rc = ssSweep_Run(path, text, len, reg, &lopt, axes, axisCount, &res, &diag);
	ssDiag_Print(&diag, stderr);
	if (rc != 0) {
		status = rc == -2 ? SS_EXIT_INTERNAL : SS_EXIT_INPUT; /* -2: out of memory */
		goto done;
	}
	const ssScenario *s = res.first;
	if (!outDir) {
		snprintf(defaultDir, sizeof defaultDir, "%s.sweep", s->name ? s->name : "stagesep");
		outDir = defaultDir;
	}
	which = calloc((size_t)(nameCount + res.outcomeCount + res.requirementCount + 4), sizeof *which);
	if (!which) {
		status = SS_EXIT_INTERNAL;
		goto done;
	}
	int nw = 0;
	for (int i = 0; i < nameCount; ++i) {
		int w = findOutcome(s, names[i]);
		if (w == SS_MC_BODY_COLUMNS * 1000) {
			fprintf(stderr, "stagesep sweep: --outcome '%s' is neither a runs.csv outcome column nor a requirement\n",
			        names[i]);
			status = SS_EXIT_INPUT;
			goto done;
		}
		which[nw++] = w;
	}
	if (nameCount == 0) {
		for (int r = 0; r < res.requirementCount; ++r) which[nw++] = -1 - r;
		const char *defaults[] = {"min_clearance", "rel.final_distance", "rel.final_speed"};
		for (int i = 0; i < 3; ++i) {
			int w = findOutcome(s, defaults[i]);
			if (w != SS_MC_BODY_COLUMNS * 1000) which[nw++] = w;
		}
		for (int b = 0; b < s->bodyCount; ++b) which[nw++] = b * SS_MC_BODY_COLUMNS + 12;
	}
	if (ssMkdirP(outDir) != 0 || ssSweep_WriteCsv(axes, &res, outDir) != 0) {
		fprintf(stderr, "stagesep sweep: cannot write %s/sweep.csv: %s\n", outDir, strerror(errno));
		status = SS_EXIT_INPUT;
		goto done;
	}
	if (!noPlot) {
		if (ssSweep_WriteFigures(axes, &res, which, nw, outDir, &figs) != 0)
			fprintf(stderr, "stagesep sweep: cannot write the figures in %s: %s\n", outDir, strerror(errno));
		else if (ssAna_Render(outDir, &figs, why, sizeof why) < figs.count)
			fprintf(stderr, "stagesep sweep: warning: %s\n", why[0] ? why : "a figure did not render");
	}
	if (!quiet) {
		/* each requirement: where it fails */
		for (int r = 0; r < res.requirementCount; ++r) {
			const ssRequirement *q = &s->requirements[r];
			long fails = 0, ok = 0;
			for (long i = 0; i < res.points; ++i) {
				if (res.failed[i]) continue;
				double m = ssRequirement_Margin(q, res.reqValues[(size_t)i * res.requirementCount + r]);
				++ok;
				fails += !isnan(m) && m < 0;
			}
			printf("requirement %s: fails at %ld of %ld points\n", q->name, fails, ok);
		}
		if (axisCount == 1) {
			printf("\n%16s", "");
			for (int k = 0; k < nw; ++k) {
				char col[256];
				if (which[k] >= 0) ssMc_OutcomeName(s, which[k], col, sizeof col);
				else snprintf(col, sizeof col, "value.%s", s->requirements[-1 - which[k]].name);
				printf(" %18.18s", col);
			}
			printf("\n");
			for (long i = 0; i < res.points; ++i) {
				printf("%11.6g %-4.4s", ssSweep_Value(&axes[0], (int)i), axes[0].unit);
				for (int k = 0; k < nw; ++k) {
					int w = which[k];
					double v = res.failed[i] ? NAN
					           : w >= 0 ? res.outcomes[(size_t)i * res.outcomeCount + w]
					                    : res.reqValues[(size_t)i * res.requirementCount + (-1 - w)];
					printf(" %18.8g", v);
				}
				printf("%s\n", res.failed[i] ? "  failed" : "");
			}
			printf("(SI units; sweep.csv has every outcome)\n");
		}
		printf("\n%ld points (%ld failed), %.1f s; results in %s (sweep.csv%s)\n", res.points, res.failedPoints,
		       (ssAna_Now() - t0) / 1e3, outDir, figs.count ? ", figures/" : "");
	}
	if (res.failedPoints > 0) {
		for (long i = 0; i < res.points; ++i)
			if (res.failed[i]) {
				fprintf(stderr, "stagesep sweep: %ld of %ld points failed; first (point %ld): %s\n", res.failedPoints,
				        res.points, i, res.messages[i] ? res.messages[i] : "?");
				break;
			}
		status = SS_EXIT_INTERNAL;
	}
done:
	free(which);
	ssFigureList_Free(&figs);
	ssSweep_Free(&res);
	ssDiag_Free(&diag);
	ssRegistry_Destroy(reg);
	free(text);
	free(names);
	return status;
#undef BAD
}
