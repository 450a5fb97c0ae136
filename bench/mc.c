/*
 * Benchmark of Monte Carlo campaigns (issue 5):
 *  1. runs per second on a scenario (default examples/paper_cold.yaml) with 1 and 2 worker
 *     processes, and the scaling efficiency (rate_2 / (2 rate_1));
 *  2. peak resident memory of the campaign driver at N = 1000 and N = 100000 runs of a tiny
 *     scenario (one output step: the run itself costs nothing, so this is also the driver's
 *     throughput ceiling: fork, pipe, row, envelope); it should not grow with N (runs.csv
 *     grows on disk, not in memory).
 * Each campaign runs in a child process so its peak RSS (VmHWM) is its own.
 *
 *   bench_mc [SCENARIO] [RUNS_FOR_RATE] [N_SMALL] [N_LARGE]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "sstmp.h"
#include "stagesep/stagesep.h"

typedef struct Figures {
	double seconds;
	long runs, failed;
	long peakKiB;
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

int main(int argc, char **argv)
{
	const char *scenario = argc > 1 ? argv[1] : SS_SOURCE_DIR "/examples/paper_cold.yaml";
	long rateRuns = argc > 2 ? atol(argv[2]) : 8;
	long nSmall = argc > 3 ? atol(argv[3]) : 1000, nLarge = argc > 4 ? atol(argv[4]) : 100000;
	const char *tmp = sst_mkdtemp("mc_");
	char out[512];

	printf("Monte Carlo campaign benchmark\n");
	printf("scenario %s, %ld runs per measurement\n", scenario, rateRuns);
	Figures f1, f2;
	snprintf(out, sizeof out, "%s/rate1", tmp);
	if (campaign(scenario, rateRuns, 1, out, &f1) != 0) return 1;
	snprintf(out, sizeof out, "%s/rate2", tmp);
	if (campaign(scenario, rateRuns, 2, out, &f2) != 0) return 1;
	double r1 = (double)f1.runs / f1.seconds, r2 = (double)f2.runs / f2.seconds;
	printf("  -j 1: %.3f runs/s (%.2f s per run, %ld failed)\n", r1, 1.0 / r1, f1.failed);
	printf("  -j 2: %.3f runs/s (%ld failed)\n", r2, f2.failed);
	printf("  scaling efficiency with 2 workers: %.0f %%\n", 100.0 * r2 / (2.0 * r1));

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
