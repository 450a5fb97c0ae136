/* The options every analysis subcommand (sensitivity, mc --sampling sobol, worstcase, rare,
 * screen) reads the same way, and the scenario loading they share: one parser, so a flag
 * means the same thing and is refused with the same message in each of them. */
#ifndef SS_ANAOPTS_H
#define SS_ANAOPTS_H

#include <stdio.h>

#include "scenario/scenario.h"

/** Which of the shared options a command accepts (bit set). */
enum {
	SS_ANAOPT_OUTDIR = 1 << 0,      /**< -o DIR */
	SS_ANAOPT_OUTCOME = 1 << 1,     /**< --outcome NAME (repeatable) */
	SS_ANAOPT_JOBS = 1 << 2,        /**< -j/--jobs N within [jobsMin, jobsMax] */
	SS_ANAOPT_QUIET = 1 << 3,       /**< --quiet/-q */
	SS_ANAOPT_STRICT = 1 << 4,      /**< --strict-units */
	SS_ANAOPT_NOPLOT = 1 << 5,      /**< --no-plot */
	SS_ANAOPT_SCENARIO = 1 << 6,    /**< the positional argument is a scenario (else a folder) */
};

/** What ssAnaOpts_Parse made of argv[*i]. */
enum {
	SS_ANAOPT_TAKEN = 0, /**< a shared option, consumed (with its value) */
	SS_ANAOPT_OTHER = 1, /**< not a shared option: the command's own, or ssAnaOpts_Rest's */
	SS_ANAOPT_HELP = 2,  /**< -h/--help */
	SS_ANAOPT_BAD = 3,   /**< refused; the message is printed */
	SS_ANAOPT_USAGE = 4, /**< for ssAnaOpts_Quit: no scenario given (the usage goes to stderr) */
};

typedef struct ssAnaOpts {
	const char *command; /**< "stagesep sensitivity": the prefix of every message */
	void (*help)(FILE *out); /**< the command's usage text */
	unsigned accepted;   /**< SS_ANAOPT_* bits */
	long jobsMin, jobsMax;
	const char *path;    /**< the scenario (or campaign folder) */
	const char *outDir;  /**< -o, NULL when not given */
	const char **outcomes; /**< --outcome names, outcomeCount of them */
	int outcomeCount;
	int quiet, strictUnits, noPlot;
	int haveJobs;
	long jobs;
} ssAnaOpts;

/** Prepares opts for argc arguments; returns 0, -1 out of memory. Free with ssAnaOpts_Free. */
int ssAnaOpts_Init(ssAnaOpts *opts, const char *command, void (*help)(FILE *out), unsigned accepted, int argc);
void ssAnaOpts_Free(ssAnaOpts *opts);
/** Reads argv[*i] (advancing *i past a value); SS_ANAOPT_TAKEN/OTHER/HELP/BAD. */
int ssAnaOpts_Parse(ssAnaOpts *opts, int argc, char **argv, int *i);
/**
 * Ends the command's option reading: frees opts and returns its exit status for `how`
 * (SS_ANAOPT_HELP: the usage on stdout, 0; SS_ANAOPT_USAGE: the usage on stderr, 2;
 * SS_ANAOPT_BAD: 2).
 */
int ssAnaOpts_Quit(ssAnaOpts *opts, int how);
/** Prints "<command>: <why>, not '<text>'", frees opts and returns 2 (bad input). */
int ssAnaOpts_Refuse(ssAnaOpts *opts, const char *why, const char *text);
/** For an argument no one took: the positional one, else an 'unknown option' or 'one
 * only' refusal. Returns 0 or -1 (message printed). */
int ssAnaOpts_Rest(ssAnaOpts *opts, const char *arg);
/**
 * Loads opts->path with --strict-units and maxHistoryBytes (0: the default, -1: no history
 * is written), prints the diagnostics, and sets opts->outDir to "<scenario name>.<suffix>"
 * (in defaultDir) when -o was not given. NULL when the scenario does not load; *reg is then
 * destroyed and NULL.
 */
ssScenario *ssAnaOpts_Load(ssAnaOpts *opts, double maxHistoryBytes, const char *suffix, char *defaultDir,
                           size_t defaultDirSize, ssRegistry **reg);

#endif
