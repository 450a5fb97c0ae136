/* stagesep: command-line front end. One tool, subcommands (docs/cli.md). */
#include <stdio.h>
#include <string.h>

#include "cli/cliutil.h"
#include "cli/commands.h"
#include "mc/mc.h"
#include "sim/sim.h"

/* The plugins' messages during a run: the tool prints them (the library never does). */
static void printRunLog(void *context, ssLogLevel level, const char *instanceName, const char *message)
{
	(void)context;
	static const char *const names[] = {"debug", "info", "warning", "error"};
	fprintf(stderr, "%s: %s: %s\n", instanceName ? instanceName : "plugin",
	        names[level >= 0 && level <= 3 ? level : 1], message);
}


typedef struct Command {
	const char *name;
	int (*fn)(int, char **);
	const char *summary;
} Command;

static const Command commands[] = {
	{"run", ssCmd_Run, "one run of a scenario (nominal, or Monte Carlo sample I)"},
	{"mc", ssCmd_Mc, "Monte Carlo campaign over the scenario's dispersions"},
	{"sensitivity", ssCmd_Sensitivity, "partial-derivative error budget at the nominal point"},
	{"rare", ssCmd_Rare, "rare failure probability: subset simulation, FORM, importance sampling"},
	{"worstcase", ssCmd_Worstcase, "worst combination of the parameters within K sigma, per requirement"},
	{"sweep", ssCmd_Sweep, "nominal runs over one or two parameters' ranges (sweep.csv, figures)"},
	{"screen", ssCmd_Screen, "what drives each outcome and each failure of a campaign (ranks)"},
	{"compare", ssCmd_Compare, "several scenarios (mechanisms) side by side"},
	{"validate", ssCmd_Validate, "check scenario files and print every problem"},
	{"plugins", ssCmd_Plugins, "list the installed plugins, or describe one"},
	{"schema", ssCmd_Schema, "print the JSON Schema of the scenario format"},
	{"plot", ssCmd_Plot, "render figures and report.md from a result folder"},
};

static void usage(FILE *out)
{
	fprintf(out, "usage: stagesep <command> [options]   (stagesep <command> --help for each)\n\ncommands:\n");
	/* the summaries in one column, however long the longest name */
	int width = 0;
	for (size_t i = 0; i < sizeof commands / sizeof *commands; ++i)
		if ((int)strlen(commands[i].name) > width) width = (int)strlen(commands[i].name);
	for (size_t i = 0; i < sizeof commands / sizeof *commands; ++i)
		fprintf(out, "  %-*s  %s\n", width, commands[i].name, commands[i].summary);
	fprintf(out, "\nexit status: 0 success, 1 requirements not met, 2 bad input, 3 internal or plugin failure\n");
}

static int runCommand(int argc, char **argv);

/* Under mpirun/srun every rank starts here: rank 0 runs the command, the others serve its
 * campaigns (mc/mc.h, Distribution) and never print or write results. */
int main(int argc, char **argv)
{
	/* every rank: the other ranks run campaign runs too, whose plugins log as before */
	ssSetDefaultRunLog(printRunLog, NULL);
	/* the campaigns' warnings and progress bar (also those compare runs) */
	ssMessage_SetDefaultLog(ssCli_PrintMessage, (void *)&ssCliMcMessages);
	int rank = ssMc_DistributedInit(&argc, &argv);
	if (rank < 0) {
		fprintf(stderr, "stagesep: MPI_Init failed (started by mpirun/srun?)\n");
		return SS_EXIT_INTERNAL;
	}
	if (rank > 0) return ssMc_DistributedServe();
	int status = runCommand(argc, argv);
	ssMc_DistributedFinish(status);
	return status;
}

static int runCommand(int argc, char **argv)
{
	if (argc < 2) {
		usage(stderr);
		return SS_EXIT_INPUT;
	}
	if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
		usage(stdout);
		return SS_EXIT_OK;
	}
	if (!strcmp(argv[1], "--version") || !strcmp(argv[1], "version")) {
		printf("stagesep %s (plugin ABI %u)\n", SS_VERSION, 1u);
		return SS_EXIT_OK;
	}
	for (size_t i = 0; i < sizeof commands / sizeof *commands; ++i)
		if (!strcmp(argv[1], commands[i].name)) {
			return commands[i].fn(argc - 1, argv + 1);
		}
	const char *names[sizeof commands / sizeof *commands];
	for (size_t i = 0; i < sizeof commands / sizeof *commands; ++i) names[i] = commands[i].name;
	const char *near = ssCli_Nearest(argv[1], names, (int)(sizeof commands / sizeof *commands));
	if (near) {
		fprintf(stderr, "stagesep: unknown command '%s'; did you mean '%s'?\n", argv[1], near);
		fprintf(stderr, "  (stagesep --help lists the commands)\n");
	} else {
		fprintf(stderr, "stagesep: unknown command '%s'\n", argv[1]);
		usage(stderr);
	}
	return SS_EXIT_INPUT;
}
