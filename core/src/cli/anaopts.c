#include "cli/anaopts.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cliutil.h"
#include "cli/commands.h"
#include "plugin/registry.h"

int ssAnaOpts_Init(ssAnaOpts *opts, const char *command, void (*help)(FILE *out), unsigned accepted, int argc)
{
	memset(opts, 0, sizeof *opts);
	opts->command = command;
	opts->help = help;
	opts->accepted = accepted;
	opts->jobsMin = 0;
	opts->jobsMax = 4096;
	/* at most one --outcome per argument */
	opts->outcomes = calloc((size_t)(argc > 0 ? argc : 0) + 1, sizeof *opts->outcomes);
	return opts->outcomes ? 0 : -1;
}

void ssAnaOpts_Free(ssAnaOpts *opts)
{
	free(opts->outcomes);
	opts->outcomes = NULL;
	opts->outcomeCount = 0;
}

int ssAnaOpts_Quit(ssAnaOpts *opts, int how)
{
	if (how == SS_ANAOPT_HELP && opts->help) opts->help(stdout);
	if (how == SS_ANAOPT_USAGE && opts->help) opts->help(stderr);
	ssAnaOpts_Free(opts);
	return how == SS_ANAOPT_HELP ? SS_EXIT_OK : SS_EXIT_INPUT;
}

int ssAnaOpts_Refuse(ssAnaOpts *opts, const char *why, const char *text)
{
	fprintf(stderr, "%s: %s, not '%s'\n", opts->command, why, text);
	ssAnaOpts_Free(opts);
	return SS_EXIT_INPUT;
}

static int accepts(const ssAnaOpts *opts, unsigned bit) { return (opts->accepted & bit) != 0; }

int ssAnaOpts_Parse(ssAnaOpts *opts, int argc, char **argv, int *i)
{
	const char *a = argv[*i];
	int more = *i + 1 < argc;
	if (!strcmp(a, "--help") || !strcmp(a, "-h")) return SS_ANAOPT_HELP;
	if (accepts(opts, SS_ANAOPT_OUTDIR) && !strcmp(a, "-o") && more) {
		opts->outDir = argv[++*i];
	} else if (accepts(opts, SS_ANAOPT_OUTCOME) && !strcmp(a, "--outcome") && more) {
		opts->outcomes[opts->outcomeCount++] = argv[++*i];
	} else if (accepts(opts, SS_ANAOPT_JOBS) && (!strcmp(a, "-j") || !strcmp(a, "--jobs")) && more) {
		long j;
		const char *text = argv[++*i];
		if (ssCli_ParseLong(text, &j) != 0 || j < opts->jobsMin || j > opts->jobsMax) {
			if (opts->jobsMin == 0)
				fprintf(stderr, "%s: -j needs a worker count in [0, %ld] (0: one per core), not '%s'\n",
				        opts->command, opts->jobsMax, text);
			else
				fprintf(stderr, "%s: -j needs a worker count in [%ld, %ld], not '%s'\n", opts->command,
				        opts->jobsMin, opts->jobsMax, text);
			return SS_ANAOPT_BAD;
		}
		opts->jobs = j;
		opts->haveJobs = 1;
	} else if (accepts(opts, SS_ANAOPT_QUIET) && (!strcmp(a, "--quiet") || !strcmp(a, "-q"))) {
		opts->quiet = 1;
	} else if (accepts(opts, SS_ANAOPT_STRICT) && !strcmp(a, "--strict-units")) {
		opts->strictUnits = 1;
	} else if (accepts(opts, SS_ANAOPT_NOPLOT) && !strcmp(a, "--no-plot")) {
		opts->noPlot = 1;
	} else {
		return SS_ANAOPT_OTHER;
	}
	return SS_ANAOPT_TAKEN;
}

int ssAnaOpts_Rest(ssAnaOpts *opts, const char *arg)
{
	const char *what = accepts(opts, SS_ANAOPT_SCENARIO) ? "scenario" : "campaign folder";
	if (arg[0] == '-' && arg[1]) {
		fprintf(stderr, "%s: unknown or incomplete option '%s' (see --help)\n", opts->command, arg);
		return -1;
	}
	if (opts->path) {
		fprintf(stderr, "%s: one %s only ('%s' is extra)\n", opts->command, what, arg);
		return -1;
	}
	opts->path = arg;
	return 0;
}

ssScenario *ssAnaOpts_Load(ssAnaOpts *opts, double maxHistoryBytes, const char *suffix, char *defaultDir,
                           size_t defaultDirSize, ssRegistry **reg)
{
	ssDiag diag;
	ssDiag_Init(&diag);
	*reg = ssCreateRegistry(1);
	ssLoadOptions lopt = ssDefaultLoadOptions();
	lopt.strictUnits = opts->strictUnits;
	if (maxHistoryBytes != 0) lopt.maxHistoryBytes = maxHistoryBytes;
	ssScenario *s = ssLoadScenarioWith(opts->path, *reg, &lopt, &diag);
	ssDiag_Print(&diag, stderr); /* the refusal, or the warnings */
	ssDiag_Free(&diag);
	if (!s) {
		ssRegistry_Destroy(*reg);
		*reg = NULL;
		return NULL;
	}
	if (!opts->outDir && suffix) {
		snprintf(defaultDir, defaultDirSize, "%s.%s", s->name ? s->name : "stagesep", suffix);
		opts->outDir = defaultDir;
	}
	return s;
}
