/*
 * Benchmark of Monte Carlo campaigns (issues 5 and 12):
 *  1. per scenario (default examples/paper_cold.yaml and examples/paper_spring.yaml) the cost
 *     of a run split the way a worker spends it, CPU per run in one process:
 *     physics (the run with the geometry taken away), clearance (the run with geometry, no
 *     envelope, minus the physics; its queries per run, and with the contact profile on the
 *     part pairs and microseconds per pair by the path that answered them), envelope and
 *     output (the worker's envelope recorder at the envelope step, minus the run without it;
 *     the three interleaved, least of 5 each);
 *  2. campaigns of the same runs with 1 and 2 worker processes: runs/s (wall) and the CPU of
 *     the driver and of the workers per run (getrusage); IPC + driver is their sum less the
 *     worker's own run cost of 1. (fork, pipes, messages, rows, the envelope's accumulation);
 *  3. peak resident memory of the campaign driver at N = 1000 and N = 100000 runs of a tiny
 *     scenario (one output step: the run itself costs nothing, so this is also the driver's
 *     throughput ceiling: fork, pipe, row, envelope); it grows with N only by summary.json's
 *     numeric columns, kept in memory for the percentiles up to 64 MiB (mc/summary.c; beyond
 *     that a scratch file), not by runs.csv (which grows on disk).
 * Each campaign runs in a child process so its peak RSS (VmHWM) and CPU are its own. CPU
 * figures are the ones to compare on a shared machine; wall times carry its load.
 *
 *   bench_mc [RUNS] [N_SMALL] [N_LARGE] [SCENARIO...]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "contact/contact.h"
#include "mc/campaign.h"
#include "mc/mc.h"
#include "plugin/registry.h"
#include "scenario/scenario.h"
#include "sim/sim.h"
#include "sstmp.h"
#include "stagesep/stagesep.h"

#include "benchutil.h"

typedef struct Figures {
	double seconds;
	long runs, failed;
	long peakKiB;
	double driverCpu, workerCpu; /* s, the campaign's process and its reaped workers */
} Figures;

static long vmHwmKiB(void)
{
	FILE *fp = fopen("/proc/self/status", "r");
	if (!fp) return -1;
	char line[256];
	long v = -1;
	while (fgets(line, sizeof line, fp))
		if (!strncmp(line, "VmHWM:", 6)) v = strtol(line + 6, NULL, 10);
	fclose(fp);
	return v;
}

static double tvSeconds(struct timeval t) { return (double)t.tv_sec + 1e-6 * (double)t.tv_usec; }

/* One campaign in a child process; its figures come back over a pipe. */
static int campaign(const char *scenario, long runs, int jobs, const char *outDir, Figures *f)
{
	int p[2];
	if (pipe(p) != 0) return -1;
	fflush(stdout); /* or the child's first flush prints our buffer again */
	pid_t pid = fork();
	if (pid == 0) {
		close(p[0]);
		Figures r = {0};
		ssDiag *d = ssDiag_New();
		ssRegistry *reg = ssCreateRegistry(1);
		ssScenario *s = d ? ssLoadScenario(scenario, reg, d) : NULL;
		if (!s) {
			if (d) ssDiag_Print(d, stderr);
			_exit(1);
		}
		ssCampaignSettings settings = {.runs = runs, .jobs = jobs, .outDir = outDir, .overwrite = 1};
		ssCampaignSummary res;
		if (ssRunCampaign(s, &settings, &res, d) != 0) {
			ssDiag_Print(d, stderr);
			_exit(1);
		}
		r.seconds = res.seconds;
		r.runs = res.runs;
		r.failed = res.failed;
		r.peakKiB = vmHwmKiB();
		struct rusage self, kids;
		getrusage(RUSAGE_SELF, &self);
		getrusage(RUSAGE_CHILDREN, &kids);
		r.driverCpu = tvSeconds(self.ru_utime) + tvSeconds(self.ru_stime);
		r.workerCpu = tvSeconds(kids.ru_utime) + tvSeconds(kids.ru_stime);
		if (write(p[1], &r, sizeof r) != (ssize_t)sizeof r) _exit(1);
		_exit(0);
	}
	close(p[1]);
	ssize_t got = read(p[0], f, sizeof *f);
	close(p[0]);
	int st = 0;
	waitpid(pid, &st, 0);
	return got == (ssize_t)sizeof *f && WIFEXITED(st) && WEXITSTATUS(st) == 0 ? 0 : -1;
}

/* One run as campaign_task.c's worker makes it: with env, through the envelope recorder at
 * the envelope step (the same allocations per run); without, no recorder. */
static int oneRun(ssScenario *s, long index, long runs, const Envelope *env, ssRunOutcome *out)
{
	char *row = NULL;
	ssDiag d;
	ssDiag_Init(&d);
	int rc;
	if (env) {
		size_t n = (size_t)env->T * (size_t)env->K;
		EnvRec er;
		er.e = env;
		er.map = malloc((size_t)env->K * sizeof *er.map);
		er.data = malloc((n ? n : 1) * sizeof *er.data);
		er.seen = calloc((size_t)env->T, 1);
		if (!er.map || !er.data || !er.seen) {
			fprintf(stderr, "out of memory\n");
			exit(1);
		}
		er.timeCol = -1;
		er.lastK = -1;
		er.lastOff = HUGE_VAL;
		for (size_t i = 0; i < n; ++i) er.data[i] = NAN;
		ssRecorder rec = {&er, ssMcEnvelope_Header, ssMcEnvelope_Row, 1, SS_SAMPLE_CLEARANCE_TOLERANCE, 1};
		rc = ssMc_RunOneSampled(s, s->mcSeed, index, runs, s->mcSampling, &rec, env->dt, out, &row, &d);
		free(er.map);
		free(er.data);
		free(er.seen);
	} else {
		rc = ssMc_RunOneSampled(s, s->mcSeed, index, runs, s->mcSampling, NULL, 0.0, out, &row, &d);
	}
	free(row);
	if (rc != 0 || out->status != SS_RUN_OK) {
		fprintf(stderr, "run %ld failed: %s\n", index, rc ? "setup" : out->message);
		ssDiag_Print(&d, stderr);
		exit(1);
	}
	ssDiag_Free(&d);
	return 0;
}

typedef struct RunWith {
	ssScenario *s;
	const Envelope *env;
} RunWith;

static void runWith(void *context, long index, long runs, ssRunOutcome *out)
{
	const RunWith *r = context;
	oneRun(r->s, index, runs, r->env, out);
}

/* CPU s per run over `runs` dispersed runs (one repetition); its work */
static double perRun(ssScenario *s, long runs, const Envelope *env, ssClearanceWork *work)
{
	RunWith r = {s, env};
	return ssBench_PerRun(1, runs, runWith, &r, work);
}

static void scenarioFigures(const char *path, long runs, const char *tmp, int index)
{
	ssDiag d;
	ssDiag_Init(&d);
	ssRegistry *reg = ssCreateRegistry(1);
	ssScenario *s = ssLoadScenario(path, reg, &d);
	Envelope env;
	memset(&env, 0, sizeof env);
	if (!s || ssMcEnvelope_Init(&env, s) != 0) {
		ssDiag_Print(&d, stderr);
		exit(1);
	}
	ssClearanceWork w, we;
	memset(&w, 0, sizeof w);
	memset(&we, 0, sizeof we);
	/* the three variants interleaved, least of REPS each: on a shared machine the CPU time of
	 * the same work drifts with the load (cache, clock), and the split is a difference */
	enum { REPS = 5 };
	int keep[SS_MAX_BODIES];
	double tGeo = 1e30, tEnv = 1e30, tPhys = 1e30;
	for (int rep = 0; rep < REPS; ++rep) {
		tGeo = fmin(tGeo, perRun(s, runs, NULL, &w));
		tEnv = fmin(tEnv, perRun(s, runs, &env, &we));
		for (int b = 0; b < s->bodyCount; ++b) {
			keep[b] = s->bodies[b].partCount;
			s->bodies[b].partCount = 0;
		}
		tPhys = fmin(tPhys, perRun(s, runs, NULL, NULL));
		for (int b = 0; b < s->bodyCount; ++b) s->bodies[b].partCount = keep[b];
	}
	/* the paths, profiled (a clock read per part pair: not in the timings above) */
	ssContact_ResetProfile();
	ssContact_SetProfiling(1);
	for (long i = 0; i < runs; ++i) {
		ssRunOutcome out;
		oneRun(s, i, runs, NULL, &out);
	}
	ssContact_SetProfiling(0);
	ssContactProfile prof;
	ssContact_GetProfile(&prof);

	const double R = (double)runs;
	printf("%s, %ld dispersed runs; CPU per run in one process (least of %d, interleaved):\n", path, runs, REPS);
	printf("  physics (geometry taken away)   %7.3f ms\n", 1e3 * tPhys);
	printf("  clearance                       %7.3f ms  (ratio with/without geometry %.2f)\n", 1e3 * (tGeo - tPhys),
	       tGeo / tPhys);
	printf("    %.0f queries per run, %.2f us per query; %.0f %% of %.0f steps skipped\n", (double)w.queries / R,
	       w.queries ? 1e6 * (tGeo - tPhys) * R / (double)w.queries : 0.0,
	       w.steps ? 100.0 * (double)w.skippedSteps / (double)w.steps : 0.0, (double)w.steps / R);
	printf("    profiled (wall, clock per pair): %.2f us per query;", prof.queries ? 1e6 * prof.querySeconds / (double)prof.queries : 0.0);
	for (int k = 0; k < SS_PATH_COUNT; ++k)
		if (prof.pairs[k])
			printf(" %s %.1f pairs/run %.2f us", ssContact_PathName((ssContactPath)k), (double)prof.pairs[k] / R,
			       1e6 * prof.pairSeconds[k] / (double)prof.pairs[k]);
	printf("\n");
	printf("  envelope + output               %7.3f ms  (%.0f %% of the physics; %d envelope times x %d columns,"
	       " step %.3g s; %.0f more queries per run, %.0f at samples, each certified to %.0e m)\n",
	       1e3 * (tEnv - tGeo), 100.0 * (tEnv - tGeo) / tPhys, env.T, env.K, env.dt,
	       (double)(we.queries - w.queries) / R, (double)we.sampleQueries / R, SS_SAMPLE_CLEARANCE_TOLERANCE);
	printf("  a worker's run                  %7.3f ms\n", 1e3 * tEnv);
	for (int jobs = 1; jobs <= 2; ++jobs) {
		char out[600];
		snprintf(out, sizeof out, "%s/s%d_j%d", tmp, index, jobs);
		Figures f;
		if (campaign(path, runs, jobs, out, &f) != 0) {
			fprintf(stderr, "campaign failed\n");
			exit(1);
		}
		double cpu = (f.driverCpu + f.workerCpu) / (double)f.runs;
		printf("  campaign -j %d: %7.1f runs/s wall (%ld failed); CPU per run: workers %.3f ms, driver %.3f ms;"
		       " IPC + driver %.3f ms\n",
		       jobs, (double)f.runs / f.seconds, f.failed, 1e3 * f.workerCpu / (double)f.runs,
		       1e3 * f.driverCpu / (double)f.runs, 1e3 * (cpu - tEnv));
	}
	ssMcEnvelope_Free(&env);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssDiag_Free(&d);
}

int main(int argc, char **argv)
{
	long runs = argc > 1 ? atol(argv[1]) : 200;
	long nSmall = argc > 2 ? atol(argv[2]) : 1000, nLarge = argc > 3 ? atol(argv[3]) : 100000;
	const char *tmp = sst_mkdtemp("mc_");
	char out[512];
	setvbuf(stdout, NULL, _IOLBF, 0);
	ssContact_InitThread();

	printf("Monte Carlo campaign benchmark\n");
	if (argc > 4)
		for (int i = 4; i < argc; ++i) scenarioFigures(argv[i], runs, tmp, i);
	else {
		scenarioFigures(SS_SOURCE_DIR "/examples/paper_cold.yaml", runs, tmp, 0);
		scenarioFigures(SS_SOURCE_DIR "/examples/paper_spring.yaml", runs, tmp, 1);
	}

	/* a tiny scenario: two bodies, two dispersed masses, one output step */
	char tiny[512];
	snprintf(tiny, sizeof tiny, "%s/tiny.yaml", tmp);
	FILE *fp = fopen(tiny, "w");
	if (!fp) return 1;
	fprintf(fp, "name: tiny\n"
	            "time: {end: 1 ms, output_step: 1 ms}\n"
	            "integrator: {plugin: rk4, step: 1 ms}\n"
	            "bodies:\n"
	            "  - {name: a, mass: {nominal: 2000 kg, tol: 2 kg}, inertia: {Ix: 2500, Iy: 25000, Iz: 25000, Ixy: 0, Ixz: 0, Iyz: 0},\n"
	            "     initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}}\n"
	            "  - {name: b, mass: {nominal: 500 kg, tol: 2 kg}, inertia: {Ix: 50, Iy: 200, Iz: 200, Ixy: 0, Ixz: 0, Iyz: 0},\n"
	            "     initial: {position: [3, 0, 0], velocity: [1, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}}\n");
	fclose(fp);
	printf("peak driver memory (VmHWM), tiny scenario, -j 2:\n");
	long ns[2] = {nSmall, nLarge};
	for (int k = 0; k < 2; ++k) {
		Figures fm;
		snprintf(out, sizeof out, "%s/mem%d", tmp, k);
		if (campaign(tiny, ns[k], 2, out, &fm) != 0) return 1;
		char rp[600];
		snprintf(rp, sizeof rp, "%s/runs.csv", out);
		FILE *r = fopen(rp, "rb");
		long size = 0;
		if (r) {
			fseek(r, 0, SEEK_END);
			size = ftell(r);
			fclose(r);
		}
		printf("  N = %6ld: %6ld KiB peak RSS, %.1f s (%.0f runs/s, driver ceiling), runs.csv %.1f MB\n",
		       ns[k], fm.peakKiB, fm.seconds, (double)fm.runs / fm.seconds, (double)size / 1e6);
	}
	return sst_finish(0);
}
