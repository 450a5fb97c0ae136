/* stagesep run SCENARIO [-o DIR] [--sample I --seed S] [--timeout SEC] [--max-steps N] [--quiet] */
#define _GNU_SOURCE /* dladdr */
#include <dlfcn.h>
#include <errno.h>
#include <execinfo.h>
#include <limits.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli/commands.h"
#include "cli/cliutil.h"
#include "analysis/casefile.h"
#include "analysis/rare_scenario.h"
#include "mc/mc.h"
#include "output/runfolder.h"
#include "util/fsutil.h"

static void help(FILE *out)
{
	fprintf(out,
	        "usage: stagesep run SCENARIO [-o DIR] [--sample I [--seed S] [--runs N] [--sampling M] | --case FILE | --replay RAREDIR:TAG] [--timeout SEC] [--max-steps N] [--quiet]\n"
	        "  Runs the scenario once and writes DIR/history.csv and DIR/summary.json.\n"
	        "  -o DIR       result folder (default: <scenario name>.run)\n"
	        "  --sample I   run Monte Carlo sample I of the scenario's dispersions (0-based)\n"
	        "  --seed S     the campaign's seed (default: the scenario's monte_carlo.seed, else 1)\n"
	        "  --runs N     the campaign's size, needed to replay a Latin hypercube sample\n"
	        "  --case FILE  run at the parameter values of a case file (stagesep worstcase writes\n"
	        "               them): the analysis' run bit for bit; DIR/case.csv holds its runs.csv row\n"
	        "  --case RUNS.csv:I  run at the sampled values of run I of a runs.csv (mc --sampling\n"
	        "               sobol's design, whose runs are not a campaign's draws): that run bit for bit\n"
	        "  --replay RAREDIR:TAG  run at the parameter values of one run of a `stagesep rare`\n"
	        "               journal (RAREDIR/samples.csv; TAG: its row's first four fields, e.g.\n"
	        "               S,3,12,7): the analysis' run bit for bit, its margin is the journal's\n"
	        "  --sampling M the campaign's sampling, mc or lhs (default: monte_carlo.sampling), when\n"
	        "               the campaign was run with mc --sampling\n"
	        "  --timeout SEC  wall time before the run is stopped (default: monte_carlo.run_timeout,\n"
	        "               else none)\n"
	        "  --max-steps N  integrator steps before the run is given up as hopeless (default:\n"
	        "               time.max_steps, else 1e7; 0: no limit)\n"
	        "  --in-process   run in this process (for a debugger): a crashing plugin then takes\n"
	        "               the tool down with it\n"
	        "  --quiet      no summary on stdout\n"
	        "  --strict-units  a dimensional value written as a bare number is an error\n"
	        "  --max-history-mb N  refuse a history.csv estimated above N MB (default 1074, 1 GiB)\n"
	        "  The run itself happens in a child process: a plugin that crashes, aborts, calls\n"
	        "  exit() or never returns ends with exit status 3 and a message naming the plugin.\n"
	        "exit status: 0 success, 1 a requirement not met, 2 bad input or an output folder that\n"
	        "             cannot be written or is in use, 3 run or plugin failure\n");
}

/* ---- supervision: the run in a child process, so that a plugin fault costs the run only ---- */

/* Shared between the supervisor and the run's process (an anonymous shared mapping). */
typedef struct RunWatch {
	ssRunProgress progress;
	volatile sig_atomic_t finished; /* the run's process did its work and is exiting normally */
	volatile sig_atomic_t located;  /* pluginFile holds the plugin that was executing */
	volatile sig_atomic_t viaExit;  /* exit() was called before the work was done */
	volatile sig_atomic_t status;   /* the command's exit status, once finished */
	char pluginFile[PATH_MAX];
} RunWatch;

static RunWatch *watch;               /* in the run's process */
static const ssScenario *watchedScenario;

/* Finds the innermost stack frame inside one of the scenario's plugin files. Called from a
 * signal handler of a process that is about to die: backtrace and dladdr are not strictly
 * async-signal-safe, but backtrace is preloaded at start, and the worst case is a missing name. */
static void locatePlugin(void)
{
	if (!watch || !watchedScenario || watch->located) return;
	void *frames[128];
	int n = backtrace(frames, 128);
	for (int i = 0; i < n; ++i) {
		Dl_info info;
		if (!dladdr(frames[i], &info) || !info.dli_fname) continue;
		for (int m = -1; m < watchedScenario->modelCount; ++m) {
			const ssPluginUse *u = m < 0 ? &watchedScenario->integrator : &watchedScenario->models[m];
			if (!u->plugin || strcmp(u->plugin->file, info.dli_fname) != 0) continue;
			snprintf(watch->pluginFile, sizeof watch->pluginFile, "%s", u->plugin->file);
			watch->located = 1;
			return;
		}
	}
}

static void onFault(int sig)
{
	locatePlugin();
	signal(sig, SIG_DFL);
	raise(sig);
}

static void onProbe(int sig)
{
	(void)sig;
	locatePlugin(); /* the supervisor kills this process next */
}

static void onExitCall(void)
{
	if (watch && !watch->finished) {
		watch->viaExit = 1;
		locatePlugin();
	}
}

/* In the run's process: handlers that note which plugin faulted, on a stack of their own
 * (a plugin recursing without end overflows the normal one). */
static void becomeWatched(RunWatch *w, const ssScenario *s, long maxSteps)
{
	watch = w;
	watchedScenario = s;
	void *warm[2];
	backtrace(warm, 2); /* loads the unwinder now, not inside a signal handler */
	static char altStack[1 << 16];
	stack_t st = {.ss_sp = altStack, .ss_size = sizeof altStack, .ss_flags = 0};
	sigaltstack(&st, NULL);
	struct sigaction sa;
	memset(&sa, 0, sizeof sa);
	sigemptyset(&sa.sa_mask);
	sa.sa_flags = SA_ONSTACK;
	sa.sa_handler = onFault;
	const int faults[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP, SIGSYS};
	for (size_t i = 0; i < sizeof faults / sizeof *faults; ++i) sigaction(faults[i], &sa, NULL);
	sa.sa_handler = onProbe;
	sigaction(SIGUSR1, &sa, NULL);
	atexit(onExitCall);
	ssSetDefaultRunLimits(maxSteps, &w->progress);
}

static volatile sig_atomic_t forwardedSignal;
static volatile pid_t runChild;

static void forwardSignal(int sig)
{
	forwardedSignal = sig;
	if (runChild > 0) kill(runChild, sig);
}

static double monotonicSeconds(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* "plugin 'x' (instance 'a', file F)" for the plugin file the run was executing, or a note
 * that no plugin frame was found. */
static void describePlugin(const ssScenario *s, const RunWatch *w, char *buf, size_t size)
{
	if (!w->located) {
		snprintf(buf, size, "stagesep's core or a library it uses (no plugin was on the stack)");
		return;
	}
	const char *plugin = NULL;
	char instances[512] = "";
	for (int m = -1; m < s->modelCount; ++m) {
		const ssPluginUse *u = m < 0 ? &s->integrator : &s->models[m];
		if (!u->plugin || strcmp(u->plugin->file, w->pluginFile) != 0) continue;
		plugin = u->plugin->desc->name;
		size_t n = strlen(instances);
		snprintf(instances + n, sizeof instances - n, "%s'%s'", n ? " or " : "", u->name ? u->name : plugin);
	}
	snprintf(buf, size, "plugin '%s' (instance %s, file %s)", plugin ? plugin : "?", instances, w->pluginFile);
}

/* Removes what a dead run's process left: its temporary files, and results of an earlier run
 * in the folder (history.csv, sample.csv) that would otherwise pass for this run's; writes a
 * summary.json saying the run failed and why. */
static void cleanAfterDeath(const ssScenario *s, const char *dir, pid_t child, const char *message, double tReached)
{
	static const char *const names[] = {"history.csv", "summary.json", "sample.csv"};
	for (size_t i = 0; i < sizeof names / sizeof *names; ++i) {
		char *path = ssPathJoin(dir, names[i]);
		if (!path) continue;
		size_t n = strlen(path) + 32;
		char *tmp = malloc(n);
		if (tmp) {
			snprintf(tmp, n, "%s.tmp.%ld", path, (long)child);
			unlink(tmp);
			free(tmp);
		}
		if (i != 1) unlink(path);
		free(path);
	}
	ssDiag diag;
	ssDiag_Init(&diag);
	if (ssWriteFailedSummary(s, dir, message, tReached, &diag) != 0) ssDiag_Print(&diag, stderr);
	ssDiag_Free(&diag);
}

/* Forks the run. In the child returns -1 (the caller then runs as usual and calls
 * runDone() before returning). In the supervisor waits for the child (at most timeout
 * seconds of wall time when > 0) and returns the command's exit status: the child's own,
 * or 3 with a message when it crashed, aborted, called exit() or ran out of time. */
static int superviseRun(const ssScenario *s, const char *dir, double timeout, long maxSteps)
{
	RunWatch *w = mmap(NULL, sizeof *w, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
	int alive[2];
	if (w == MAP_FAILED || pipe(alive) != 0) {
		fprintf(stderr, "stagesep run: cannot set up the run's process: %s\n", strerror(errno));
		return SS_EXIT_INTERNAL;
	}
	memset(w, 0, sizeof *w);
	fflush(stdout);
	fflush(stderr);
	pid_t pid = fork();
	if (pid < 0) {
		fprintf(stderr, "stagesep run: cannot start the run's process: %s\n", strerror(errno));
		return SS_EXIT_INTERNAL;
	}
	if (pid == 0) {
		close(alive[0]); /* alive[1] stays open until this process ends: the supervisor sees EOF */
		becomeWatched(w, s, maxSteps);
		return -1;
	}
	close(alive[1]);
	runChild = pid;
	struct sigaction sa, oldInt, oldTerm, oldHup;
	memset(&sa, 0, sizeof sa);
	sigemptyset(&sa.sa_mask);
	sa.sa_handler = forwardSignal;
	sigaction(SIGINT, &sa, &oldInt);
	sigaction(SIGTERM, &sa, &oldTerm);
	sigaction(SIGHUP, &sa, &oldHup);
	double start = monotonicSeconds();
	int timedOut = 0;
	for (;;) {
		struct pollfd pfd = {.fd = alive[0], .events = POLLIN};
		int waitMs = -1;
		if (timeout > 0) {
			double left = start + timeout - monotonicSeconds();
			if (left <= 0) {
				timedOut = 1;
				break;
			}
			waitMs = (int)(left * 1000.0) + 1;
		}
		int r = poll(&pfd, 1, waitMs);
		if (r < 0 && errno == EINTR) continue;
		if (r != 0) break; /* EOF: the run's process ended (or poll failed: wait for it) */
	}
	if (timedOut) {
		kill(pid, SIGUSR1); /* the child notes which plugin it is in */
		for (int i = 0; i < 100 && !w->located; ++i) {
			struct timespec ts = {0, 10 * 1000 * 1000};
			nanosleep(&ts, NULL);
		}
		kill(pid, SIGKILL);
	}
	int status = 0;
	while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
	}
	close(alive[0]);
	runChild = 0;
	sigaction(SIGINT, &oldInt, NULL);
	sigaction(SIGTERM, &oldTerm, NULL);
	sigaction(SIGHUP, &oldHup, NULL);

	int result;
	char where[PATH_MAX + 1024], message[2 * PATH_MAX + 4096];
	describePlugin(s, w, where, sizeof where);
	double tReached = w->progress.t;
	long steps = w->progress.steps;
	if (WIFEXITED(status) && w->finished) {
		result = WEXITSTATUS(status);
		message[0] = 0;
	} else if (w->finished && !timedOut) {
		/* the results were complete; something at exit (a plugin's destructor) failed */
		fprintf(stderr, "stagesep run: warning: the run's process was killed (%s) after writing its results, in %s\n",
		        WIFSIGNALED(status) ? strsignal(WTERMSIG(status)) : "ended abnormally", where);
		result = w->status;
		message[0] = 0;
	} else if (timedOut) {
		double frac = s->tEnd > 0 ? tReached / s->tEnd : 0;
		snprintf(message, sizeof message,
		         "the run was stopped after %g s of wall time at t = %.9g s of %.9g s (%.0f %% of the simulated time, "
		         "%ld integrator steps%s); it was executing %s. %s",
		         timeout, tReached, s->tEnd, 100.0 * frac, steps, steps > 0 ? "" : ", none completed", where,
		         w->located && strcmp(where, "") && steps > 0 && s->integrator.plugin &&
		                 strcmp(w->pluginFile, s->integrator.plugin->file) == 0
		             ? "The integrator was working: the step size is likely tiny, a stiff model (a very large "
		               "stiffness or damping, a tiny time constant) or a step-size underflow."
		             : "A plugin that does not return (an endless loop), or a stiff model (a very large stiffness "
		               "or damping, a tiny time constant) forcing tiny steps; raise --timeout if the run is just long.");
		result = SS_EXIT_INTERNAL;
	} else if (WIFSIGNALED(status) && forwardedSignal && WTERMSIG(status) == forwardedSignal) {
		snprintf(message, sizeof message, "the run was interrupted (signal %d, %s) at t = %.9g s", WTERMSIG(status),
		         strsignal(WTERMSIG(status)), tReached);
		result = 128 + WTERMSIG(status);
	} else if (WIFSIGNALED(status)) {
		snprintf(message, sizeof message,
		         "the run's process was killed by signal %d (%s) in %s, after t = %.9g s (the last completed step, "
		         "%ld steps)",
		         WTERMSIG(status), strsignal(WTERMSIG(status)), where, tReached, steps);
		result = SS_EXIT_INTERNAL;
	} else if (w->viaExit) {
		snprintf(message, sizeof message,
		         "%s called exit(%d) during the run, after t = %.9g s (the last completed step, %ld steps): a plugin "
		         "must return an error instead of ending the process",
		         where, WIFEXITED(status) ? WEXITSTATUS(status) : -1, tReached, steps);
		result = SS_EXIT_INTERNAL;
	} else {
		snprintf(message, sizeof message,
		         "the run's process ended (status %d) before finishing, after t = %.9g s; it was last in %s",
		         WIFEXITED(status) ? WEXITSTATUS(status) : -1, tReached, where);
		result = SS_EXIT_INTERNAL;
	}
	if (message[0]) {
		fprintf(stderr, "stagesep run: run failed: %s\n", message);
		cleanAfterDeath(s, dir, pid, message, tReached);
	}
	munmap(w, sizeof *w);
	return result;
}

/* In the run's process: the work is done, the exit that follows is ours. */
static void runDone(int status)
{
	if (watch) {
		watch->status = status;
		watch->finished = 1;
	}
	fflush(stdout);
	fflush(stderr);
}

/* Monte Carlo replay: the campaign's own per-run function, so the row is the campaign's. */
typedef struct SampleRun {
	ssScenario *s;
	uint64_t seed;
	long index, runs;
	char *row;
} SampleRun;

static int sampleRun(void *context, const ssRecorder *rec, ssRunOutcome *out, ssDiag *diag)
{
	SampleRun *r = context;
	return ssMc_RunOne(r->s, r->seed, r->index, r->runs, r->s->mcSampling, rec, out, &r->row, diag);
}

/* A case file's point: the analysis commands' per-run function, so the row is theirs. */
typedef struct CaseRun {
	ssScenario *s;
	const double *values;
	char *row;
} CaseRun;

static int caseRun(void *context, const ssRecorder *rec, ssRunOutcome *out, ssDiag *diag)
{
	CaseRun *r = context;
	int no = ssMc_OutcomeCount(r->s);
	double *outcomes = calloc((size_t)no + 1, sizeof *outcomes);
	if (outcomes) ssMc_RunAtValuesWith(r->s, r->values, rec, out, outcomes, &r->row);
	free(outcomes);
	if (!outcomes || !r->row) {
		ssDiag_Add(diag, SS_DIAG_ERROR, r->s->path, 0, 0, NULL, "out of memory while running the case");
		return -1;
	}
	return 0;
}

/* DIR/sample.csv (DIR/case.csv): the runs.csv header and this run's row, to compare with the
 * campaign (the analysis). */
static int writeSampleRow(const ssScenario *s, const char *dir, const char *file, const char *row, ssDiag *diag)
{
	char *path = ssPathJoin(dir, file), *header = ssMc_RunsHeader(s);
	ssAtomicFile af;
	FILE *fp = ssAtomic_Open(&af, path);
	int rc = -1;
	if (fp && header) {
		fputs(header, fp);
		if (header[0] && header[strlen(header) - 1] != '\n') fputc('\n', fp);
		fputs(row, fp);
		if (row[0] && row[strlen(row) - 1] != '\n') fputc('\n', fp);
		rc = ssAtomic_Commit(&af);
	} else if (fp) {
		ssAtomic_Abort(&af);
	}
	if (rc != 0) ssDiag_Add(diag, SS_DIAG_ERROR, path, 0, 0, NULL, "cannot write the sample row");
	free(path);
	free(header);
	return rc;
}

int ssCmd_Run(int argc, char **argv)
{
	const char *path = NULL, *outDir = NULL, *casePath = NULL, *replaySpec = NULL;
	double *caseValues = NULL;
	long sample = -1, runs = -1;
	uint64_t seed = 0;
	int haveSeed = 0, quiet = 0, strictUnits = 0, inProcess = 0;
	double timeout = -1.0;
	long maxSteps = 0; /* 0: the default limit */
	double maxHistoryMb = 0; /* 0: the default limit */
	const char *samplingText = NULL; /* --sampling: the campaign's, when mc overrode the scenario's */
	for (int i = 1; i < argc; ++i) {
		const char *a = argv[i];
		if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
			help(stdout);
			return SS_EXIT_OK;
		} else if (!strcmp(a, "-o") && i + 1 < argc) {
			outDir = argv[++i];
		} else if (!strcmp(a, "--sample") && i + 1 < argc) {
			if (ssCli_ParseLong(argv[++i], &sample) != 0 || sample < 0) {
				fprintf(stderr, "stagesep run: --sample needs a run index >= 0, not '%s'\n", argv[i]);
				return SS_EXIT_INPUT;
			}
		} else if (!strcmp(a, "--case") && i + 1 < argc) {
			casePath = argv[++i];
		} else if (!strcmp(a, "--replay") && i + 1 < argc) {
			replaySpec = argv[++i];
			const char *colon = strrchr(replaySpec, ':');
			if (!colon || colon == replaySpec || !colon[1]) {
				fprintf(stderr, "stagesep run: --replay takes RAREDIR:TAG (the folder of `stagesep rare -o` and "
				                "a run's tag, e.g. out.rare:S,3,12,7), not '%s'\n", replaySpec);
				return SS_EXIT_INPUT;
			}
		} else if (!strcmp(a, "--runs") && i + 1 < argc) {
			if (ssCli_ParseLong(argv[++i], &runs) != 0 || runs < 1) {
				fprintf(stderr, "stagesep run: --runs needs a count >= 1, not '%s'\n", argv[i]);
				return SS_EXIT_INPUT;
			}
		} else if (!strcmp(a, "--sampling") && i + 1 < argc) {
			samplingText = argv[++i];
			if (strcasecmp(samplingText, "mc") && strcasecmp(samplingText, "lhs")) {
				fprintf(stderr, "stagesep run: --sampling is mc or lhs, not '%s'\n", samplingText);
				return SS_EXIT_INPUT;
			}
		} else if (!strcmp(a, "--seed") && i + 1 < argc) {
			if (ssCli_ParseU64(argv[++i], &seed) != 0) {
				fprintf(stderr, "stagesep run: --seed needs an unsigned integer, not '%s'\n", argv[i]);
				return SS_EXIT_INPUT;
			}
			haveSeed = 1;
		} else if (!strcmp(a, "--timeout") && i + 1 < argc) {
			char *end;
			timeout = strtod(argv[++i], &end);
			if (*end || !(timeout > 0.0) || !isfinite(timeout)) {
				fprintf(stderr, "stagesep run: --timeout needs seconds > 0, not '%s'\n", argv[i]);
				return SS_EXIT_INPUT;
			}
		} else if (!strcmp(a, "--max-steps") && i + 1 < argc) {
			if (ssCli_ParseLong(argv[++i], &maxSteps) != 0 || maxSteps < 0) {
				fprintf(stderr, "stagesep run: --max-steps needs a step count >= 0, not '%s'\n", argv[i]);
				return SS_EXIT_INPUT;
			}
			if (maxSteps == 0) maxSteps = -1; /* no limit */
		} else if (!strcmp(a, "--in-process")) {
			inProcess = 1;
		} else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
			quiet = 1;
		} else if (!strcmp(a, "--strict-units")) {
			strictUnits = 1;
		} else if (!strcmp(a, "--max-history-mb") && i + 1 < argc) {
			char *end = NULL;
			maxHistoryMb = strtod(argv[++i], &end);
			if (end == argv[i] || *end || !(maxHistoryMb > 0)) {
				fprintf(stderr, "stagesep run: --max-history-mb takes a positive number of megabytes\n");
				return SS_EXIT_INPUT;
			}
		} else if (a[0] == '-') {
			fprintf(stderr, "stagesep run: unknown option '%s'\n", a);
			help(stderr);
			return SS_EXIT_INPUT;
		} else if (!path) {
			path = a;
		} else {
			fprintf(stderr, "stagesep run: one scenario only ('%s' is extra); use compare for several\n", a);
			return SS_EXIT_INPUT;
		}
	}
	if (!path) {
		help(stderr);
		return SS_EXIT_INPUT;
	}
	ssDiag diag;
	ssDiag_Init(&diag);
	ssRegistry *reg = ssCreateRegistry(1);
	ssLoadOptions lopt = ssDefaultLoadOptions();
	lopt.strictUnits = strictUnits;
	lopt.maxHistoryBytes = maxHistoryMb * 1e6;
	ssScenario *s = ssLoadScenarioWith(path, reg, &lopt, &diag);
	if (!s) {
		ssDiag_Print(&diag, stderr);
		ssDiag_Free(&diag);
		ssRegistry_Destroy(reg);
		return SS_EXIT_INPUT;
	}
	if ((casePath != NULL) + (sample >= 0) + (replaySpec != NULL) > 1) {
		fprintf(stderr, "stagesep run: --case, --sample and --replay are different runs: give one\n");
		ssScenario_Destroy(s);
		ssRegistry_Destroy(reg);
		ssDiag_Free(&diag);
		return SS_EXIT_INPUT;
	}
	if (casePath || replaySpec) {
		caseValues = calloc((size_t)s->dispersionCount + 1, sizeof *caseValues);
		int read = -1;
		size_t runsPathLength = 0;
		long runsRow = -1;
		if (caseValues && casePath && ssCase_RunsRowSpec(casePath, &runsPathLength, &runsRow)) {
			/* run I of a runs.csv (mc --sampling sobol's design, or a campaign's): its values */
			char *runsPath = strndup(casePath, runsPathLength);
			read = runsPath ? ssCase_ReadRunsRow(runsPath, runsRow, s, caseValues, &diag) : -1;
			if (read == 0 && !quiet) printf("replaying run %ld of %s\n", runsRow, runsPath);
			free(runsPath);
		} else if (caseValues && casePath) {
			read = ssCase_Read(casePath, s, caseValues, &diag);
		} else if (caseValues) {
			/* a rare-event run: the same per-run function as the analysis' (ssMc_RunAtValues) */
			const char *colon = strrchr(replaySpec, ':');
			char *rareDir = strndup(replaySpec, (size_t)(colon - replaySpec));
			double journalMargin;
			read = rareDir ? ssRare_ReadJournalRun(rareDir, colon + 1, s, caseValues, &journalMargin, &diag) : -1;
			if (read == 0 && !quiet)
				printf("replaying run %s of %s: the journal's margin %.17g (SI)\n", colon + 1, rareDir, journalMargin);
			free(rareDir);
		}
		if (read != 0) {
			ssDiag_Print(&diag, stderr);
			ssDiag_Free(&diag);
			free(caseValues);
			ssScenario_Destroy(s);
			ssRegistry_Destroy(reg);
			return SS_EXIT_INPUT;
		}
	}
	if (samplingText) s->mcSampling = strcasecmp(samplingText, "lhs") ? SS_SAMPLING_MC : SS_SAMPLING_LHS;
	if (sample >= 0) {
		if (!haveSeed) seed = s->mcSeed;
		if (runs < 0) runs = s->mcRuns > 0 ? s->mcRuns : 1;
		if (sample >= runs) {
			fprintf(stderr, "stagesep run: --sample %ld is outside the campaign's %ld runs (give --runs N)\n", sample,
			        runs);
			free(caseValues);
	ssScenario_Destroy(s);
			ssRegistry_Destroy(reg);
			return SS_EXIT_INPUT;
		}
	}
	char defaultDir[512];
	if (!outDir) {
		snprintf(defaultDir, sizeof defaultDir, "%s.run", s->name ? s->name : "stagesep");
		outDir = defaultDir;
	}
	/* One writer per result folder; a folder that cannot be made or locked is refused before
	 * anything runs (exit 2, as in mc). */
	if (ssMkdirP(outDir) != 0) {
		fprintf(stderr, "%s: error: cannot create the output folder: %s\n", outDir, strerror(errno));
		free(caseValues);
	ssScenario_Destroy(s);
		ssRegistry_Destroy(reg);
		ssDiag_Free(&diag);
		return SS_EXIT_INPUT;
	}
	int lockFd = ssLockResultFolder(outDir, &diag);
	if (lockFd < 0) {
		ssDiag_Print(&diag, stderr);
		free(caseValues);
	ssScenario_Destroy(s);
		ssRegistry_Destroy(reg);
		ssDiag_Free(&diag);
		return SS_EXIT_INPUT;
	}
	if (timeout <= 0 && s->mcRunTimeout > 0) timeout = s->mcRunTimeout;
	if (!inProcess) {
		ssDiag_Print(&diag, stderr); /* the scenario's warnings, before the run */
		ssDiag_Free(&diag);
		ssDiag_Init(&diag);
		int supervised = superviseRun(s, outDir, timeout, maxSteps);
		if (supervised >= 0) {
			close(lockFd);
			ssDiag_Free(&diag);
			free(caseValues);
	ssScenario_Destroy(s);
			ssRegistry_Destroy(reg);
			return supervised;
		}
		/* the run's process continues here */
	} else {
		ssSetDefaultRunLimits(maxSteps, NULL);
	}
	ssRunOptions opt = ssDefaultRunOptions();
	opt.quiet = quiet;
	ssRunOutcome out;
	int rc;
	char *row = NULL;
	if (sample >= 0) {
		SampleRun sr = {s, seed, sample, runs, NULL};
		rc = ssWriteRunFolderWith(s, outDir, sampleRun, &sr, sample, seed, &out, &diag);
		row = sr.row;
		if (rc == 0 && row) rc = writeSampleRow(s, outDir, "sample.csv", row, &diag);
	} else if (caseValues) {
		CaseRun cr = {s, caseValues, NULL};
		rc = ssWriteRunFolderWith(s, outDir, caseRun, &cr, -1, 0, &out, &diag);
		row = cr.row;
		if (rc == 0 && row) rc = writeSampleRow(s, outDir, "case.csv", row, &diag);
	} else {
		rc = ssWriteRunFolder(s, outDir, &opt, -1, 0, &out, &diag);
	}
	free(row);
	ssDiag_Print(&diag, stderr);
	int status = SS_EXIT_OK;
	if (rc == SS_RUNFOLDER_IO_ERROR) {
		status = SS_EXIT_INPUT; /* the output folder could not be written (full, unwritable): as in mc */
	} else if (rc != 0) {
		status = ssDiag_HasErrors(&diag) && diag.items[0].line > 0 ? SS_EXIT_INPUT : SS_EXIT_INTERNAL;
		/* a plugin refusing its parameters is bad input; anything else is internal */
		for (int i = 0; i < diag.count; ++i)
			if (strstr(diag.items[i].message, "refused")) status = SS_EXIT_INPUT;
	} else if (out.status != SS_RUN_OK) {
		fprintf(stderr, "stagesep run: run failed: %s\n", out.message);
		status = SS_EXIT_INTERNAL;
	} else {
		for (int r = 0; r < out.requirementCount; ++r)
			if (!out.requirementPass[r]) status = SS_EXIT_REQUIREMENT;
	}
	if (rc == 0 && !quiet) ssCli_PrintRunSummary(stdout, s, &out, outDir);
	ssDiag_Free(&diag);
	free(caseValues);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	runDone(status);
	return status;
}
