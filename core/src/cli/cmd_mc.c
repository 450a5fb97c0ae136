/* stagesep mc SCENARIO [-n N] [--seed S] [-j JOBS] [-o DIR] [--resume] ... (docs/montecarlo.md) */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "cli/cliutil.h"
#include "cli/commands.h"
#include "mc/mc.h"

static void help(FILE *out)
{
	fprintf(out,
	        "usage: stagesep mc SCENARIO [-n N] [--seed S] [-j JOBS] [-o DIR] [--resume [--retry-failed]]\n"
	        "                   [--sampling mc|lhs|sobol] [--timeout SEC] [--overwrite] [--quiet]\n"
	        "  Monte Carlo campaign over the scenario's dispersions. Writes DIR/runs.csv (one row\n"
	        "  per run), DIR/envelope.csv (per output time statistics) and DIR/summary.json\n"
	        "  (statistics, percentiles, requirement probabilities, the paper's Table 3), and\n"
	        "  prints Table 3 (mean -3 sd / mean / mean +3 sd of the final states).\n"
	        "  -n N            runs (default: monte_carlo.runs of the scenario, else 1000)\n"
	        "  --seed S        seed of the random streams (default: monte_carlo.seed)\n"
	        "  -j JOBS         worker processes (default: one per core); results never depend on it\n"
	        "  -o DIR          result folder (default: <scenario name>.mc)\n"
	        "  --sampling M    mc (plain Monte Carlo) or lhs (Latin hypercube); sobol: Sobol' indices\n"
	        "                  by Saltelli's scheme (stagesep mc --sampling sobol --help)\n"
	        "  --timeout SEC   wall time per run before its worker is killed (default:\n"
	        "                  monte_carlo.run_timeout, else none)\n"
	        "  --resume        continue an interrupted campaign in DIR (same scenario and settings)\n"
	        "  --retry-failed  with --resume: run the failed runs (crash, timeout, failure) again,\n"
	        "                  and every run after the first of them (the envelope is a sum in\n"
	        "                  run order); the results equal a campaign where they succeeded\n"
	        "  --overwrite     replace a campaign already in DIR\n"
	        "  --rank0-jobs K  under mpirun: rank 0's own worker processes (default: as -j; 0:\n"
	        "                  none, rank 0 only hands out the runs and writes the results)\n"
	        "  --quiet         no table on stdout, no progress bar\n"
	        "  --strict-units  a dimensional value written as a bare number is an error\n"
	        "                  (without it: a warning, the number taken as SI)\n"
	        "  Ctrl-C (SIGINT) or SIGTERM stops the campaign at the next whole run: the runs\n"
	        "  done so far stay in DIR/runs.csv, checkpointed, and the command that resumes it\n"
	        "  is printed (exit status 130, or 143 for SIGTERM).\n"
	        "  Replay run I alone with: stagesep run SCENARIO --sample I --seed S [--runs N]\n"
	        "  On a cluster: mpirun -n R stagesep mc ... (rank 0 writes DIR; every rank runs -j\n"
	        "  workers; the files are identical to -j 1 on one machine; docs/montecarlo.md)\n"
	        "exit status: 0 success, 1 a requirement failed in some run, 2 bad input or an output\n"
	        "             folder that cannot be written or is in use,\n"
	        "             3 runs failed (crash, timeout, non-finite state) or internal failure\n");
}

/* Reads the settings a campaign folder was started with (its checkpoint header). */
typedef struct CkptPeek {
	char magic[8];
	uint64_t seed;
	int64_t runs;
	int32_t sampling;
} CkptPeek;

static int peekCampaign(const char *dir, CkptPeek *p)
{
	char path[4096];
	snprintf(path, sizeof path, "%s/.envelope.ckpt", dir);
	FILE *fp = fopen(path, "rb");
	if (!fp) return -1;
	int ok = fread(p, sizeof *p, 1, fp) == 1 && memcmp(p->magic, "SSMCENV2", 8) == 0;
	fclose(fp);
	return ok ? 0 : -1;
}

/* How to resume an interrupted campaign (ssMcOptions.interrupted, or after the return). */
typedef struct ResumeNote {
	const char *path, *outDir, *jobsText, *timeoutText;
	long total;
	int printed;
} ResumeNote;

static void printResume(void *context, long runs, int signal)
{
	ResumeNote *n = context;
	n->printed = 1;
	/* one buffer, one write: under mpirun stderr is a pipe that may close at any moment */
	char buf[8192];
	FILE *m = fmemopen(buf, sizeof buf, "w");
	if (!m) return;
	fprintf(m,
	        "\nstagesep mc: interrupted (%s) after %ld of %ld runs; they are in %s/runs.csv "
	        "(checkpointed; no envelope.csv or summary.json yet)\nresume with:\n  ",
	        signal == SIGTERM ? "SIGTERM" : "SIGINT", runs, n->total, n->outDir);
	if (ssMc_DistributedRanks() > 1) fprintf(m, "mpirun -n %d ", ssMc_DistributedRanks());
	fputs("stagesep mc ", m);
	ssCli_PrintShellWord(m, n->path);
	fputs(" -o ", m);
	ssCli_PrintShellWord(m, n->outDir);
	fputs(" --resume", m);
	if (n->jobsText) {
		fputs(" -j ", m);
		ssCli_PrintShellWord(m, n->jobsText);
	}
	if (n->timeoutText) {
		fputs(" --timeout ", m);
		ssCli_PrintShellWord(m, n->timeoutText);
	}
	fputc('\n', m);
	long len = ftell(m);
	fclose(m);
	if (len > 0 && write(2, buf, (size_t)len) < 0) { /* nothing more to do */
	}
}

int ssCmd_Mc(int argc, char **argv)
{
	const char *path = NULL, *outDir = NULL, *samplingText = NULL;
	long runs = -1, jobs = 0, stopAfter = 0, rank0Jobs = -1;
	uint64_t seed = 0;
	double timeout = -1.0;
	int haveSeed = 0, resume = 0, overwrite = 0, quiet = 0, strictUnits = 0, retryFailed = 0;
	/* --sampling sobol is a design of its own (Saltelli's scheme: cli/cmd_sobol.c) */
	for (int i = 1; i + 1 < argc; ++i)
		if (!strcmp(argv[i], "--sampling") && !strcasecmp(argv[i + 1], "sobol")) return ssCmd_McSobol(argc, argv);
	const char *jobsText = NULL, *timeoutText = NULL; /* as given, for the resume command */
	for (int i = 1; i < argc; ++i) {
		const char *a = argv[i];
		int more = i + 1 < argc;
		if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
			help(stdout);
			return SS_EXIT_OK;
		} else if ((!strcmp(a, "-n") || !strcmp(a, "--runs")) && more) {
			if (ssCli_ParseLong(argv[++i], &runs) != 0 || runs < 1) {
				fprintf(stderr, "stagesep mc: -n needs a number of runs >= 1, not '%s'\n", argv[i]);
				return SS_EXIT_INPUT;
			}
		} else if (!strcmp(a, "--seed") && more) {
			if (ssCli_ParseU64(argv[++i], &seed) != 0) {
				fprintf(stderr, "stagesep mc: --seed needs an unsigned integer, not '%s'\n", argv[i]);
				return SS_EXIT_INPUT;
			}
			haveSeed = 1;
		} else if ((!strcmp(a, "-j") || !strcmp(a, "--jobs")) && more) {
			jobsText = argv[i + 1];
			if (ssCli_ParseLong(argv[++i], &jobs) != 0 || jobs < 1 || jobs > 256) {
				fprintf(stderr, "stagesep mc: -j needs a worker count in 1..256, not '%s'\n", argv[i]);
				return SS_EXIT_INPUT;
			}
		} else if (!strcmp(a, "--rank0-jobs") && more) {
			if (ssCli_ParseLong(argv[++i], &rank0Jobs) != 0 || rank0Jobs < 0 || rank0Jobs > 256) {
				fprintf(stderr, "stagesep mc: --rank0-jobs needs a worker count in 0..256, not '%s'\n", argv[i]);
				return SS_EXIT_INPUT;
			}
		} else if (!strcmp(a, "-o") && more) {
			outDir = argv[++i];
		} else if (!strcmp(a, "--sampling") && more) {
			samplingText = argv[++i];
			if (strcasecmp(samplingText, "mc") && strcasecmp(samplingText, "lhs")) {
				fprintf(stderr, "stagesep mc: --sampling is mc, lhs or sobol, not '%s'\n", samplingText);
				return SS_EXIT_INPUT;
			}
		} else if (!strcmp(a, "--timeout") && more) {
			char *end;
			timeoutText = argv[i + 1];
			timeout = strtod(argv[++i], &end);
			if (*end || !(timeout > 0.0)) {
				fprintf(stderr, "stagesep mc: --timeout needs seconds > 0, not '%s'\n", argv[i]);
				return SS_EXIT_INPUT;
			}
		} else if (!strcmp(a, "--stop-after") && more) { /* testing: as if killed after K rows */
			if (ssCli_ParseLong(argv[++i], &stopAfter) != 0 || stopAfter < 1) {
				fprintf(stderr, "stagesep mc: --stop-after needs a row count >= 1\n");
				return SS_EXIT_INPUT;
			}
		} else if (!strcmp(a, "--resume")) {
			resume = 1;
		} else if (!strcmp(a, "--retry-failed")) {
			retryFailed = 1;
		} else if (!strcmp(a, "--overwrite")) {
			overwrite = 1;
		} else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
			quiet = 1;
		} else if (!strcmp(a, "--strict-units")) {
			strictUnits = 1;
		} else if (a[0] == '-' && a[1]) {
			fprintf(stderr, "stagesep mc: unknown or incomplete option '%s' (see --help)\n", a);
			return SS_EXIT_INPUT;
		} else if (!path) {
			path = a;
		} else {
			fprintf(stderr, "stagesep mc: one scenario only ('%s' is extra)\n", a);
			return SS_EXIT_INPUT;
		}
	}
	if (!path) {
		help(stderr);
		return SS_EXIT_INPUT;
	}
	if (retryFailed && !resume) {
		fprintf(stderr, "stagesep mc: --retry-failed needs --resume (it heals an existing campaign)\n");
		return SS_EXIT_INPUT;
	}
	if (resume && overwrite) {
		fprintf(stderr, "stagesep mc: --resume and --overwrite exclude each other\n");
		return SS_EXIT_INPUT;
	}
	ssDiag diag;
	ssDiag_Init(&diag);
	ssRegistry *reg = ssCreateRegistry(1);
	ssLoadOptions lopt = ssDefaultLoadOptions();
	lopt.strictUnits = strictUnits;
	lopt.maxHistoryBytes = -1; /* a campaign writes no history.csv (its envelope grid is bounded) */
	ssScenario *s = ssLoadScenarioWith(path, reg, &lopt, &diag);
	if (!s) {
		ssDiag_Print(&diag, stderr);
		ssDiag_Free(&diag);
		ssRegistry_Destroy(reg);
		return SS_EXIT_INPUT;
	}
	ssDiag_Print(&diag, stderr); /* warnings */
	ssDiag_Free(&diag);
	ssDiag_Init(&diag);
	ssMcOptions opt;
	ssMc_DefaultOptions(&opt, s);
	char defaultDir[512];
	if (!outDir) {
		snprintf(defaultDir, sizeof defaultDir, "%s.mc", s->name ? s->name : "stagesep");
		outDir = defaultDir;
	}
	opt.outDir = outDir;
	CkptPeek peek;
	if (resume && peekCampaign(outDir, &peek) == 0) {
		/* settings not given again come from the campaign being resumed */
		if (runs < 0) runs = (long)peek.runs;
		if (!haveSeed) {
			seed = peek.seed;
			haveSeed = 1;
		}
		if (!samplingText) samplingText = peek.sampling == SS_SAMPLING_LHS ? "lhs" : "mc";
	}
	if (runs > 0) opt.runs = runs;
	if (haveSeed) opt.seed = seed;
	if (samplingText) opt.sampling = strcasecmp(samplingText, "lhs") ? SS_SAMPLING_MC : SS_SAMPLING_LHS;
	if (timeout > 0.0) opt.runTimeout = timeout;
	opt.jobs = (int)jobs;
	opt.rootJobs = rank0Jobs < 0 ? 0 : rank0Jobs == 0 ? -1 : (int)rank0Jobs;
	opt.resume = resume;
	opt.retryFailed = retryFailed;
	opt.overwrite = overwrite;
	opt.progress = quiet ? 0 : -1;
	opt.report = quiet ? NULL : stdout;
	opt.stopAfter = stopAfter;
	if (s->dispersionCount == 0)
		fprintf(stderr, "stagesep mc: warning: %s has no dispersions; every run is the nominal one\n",
		        path);
	/* the resume message goes out as soon as the driver sees the signal: under mpirun the
	 * job may be torn down before the campaign returns */
	ResumeNote resumeNote = {path, outDir, jobsText, timeoutText, opt.runs, 0};
	opt.interrupted = printResume;
	opt.interruptedContext = &resumeNote;
	ssMcResult res;
	int rc = ssMc_RunCampaign(s, &opt, &res, &diag);
	ssDiag_Print(&diag, stderr);
	int status;
	if (rc < 0)
		status = ssDiag_HasErrors(&diag) ? SS_EXIT_INPUT : SS_EXIT_INTERNAL;
	else if (rc == 2)
		status = 128 + res.interruptSignal; /* the shell's convention for a signal */
	else if (rc > 0)
		status = SS_EXIT_INTERNAL; /* stopped early on purpose */
	else if (!res.requirementsMet)
		status = SS_EXIT_REQUIREMENT;
	else if (res.failed > 0)
		status = SS_EXIT_INTERNAL;
	else
		status = SS_EXIT_OK;
	if (rc == 2 && !resumeNote.printed) printResume(&resumeNote, res.runs, res.interruptSignal);
	if (rc == 0 && !quiet) {
		int ranks = ssMc_DistributedRanks();
		printf("\n%ld runs (%ld ok, %ld failed) in %.1f s", res.runs, res.ok, res.failed, res.seconds);
		if (ranks > 1) printf(" over %d MPI ranks", ranks);
		printf("; results in %s\n", outDir);
	}
	ssDiag_Free(&diag);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	return status;
}
