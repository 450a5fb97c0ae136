/*
 * Campaigns over MPI ranks (issue 13): runs per second of one campaign (default
 * examples/paper_cold.yaml, 48 runs, -j 1 per rank) with 1, 2 and 4 ranks under mpirun on
 * this machine, and what rank 0 exchanged with the serving ranks per run (messages, bytes
 * each way), the figures docs/montecarlo.md scales to 1000 ranks. Ranks beyond the online
 * cores are oversubscribed (said in the output). Also rank 0's own CPU time per run (its
 * workers are child processes, not counted): handing out, receiving, writing the row and
 * accumulating the envelope, the work that bounds how many ranks one rank 0 can feed.
 * Without MPI it prints why and exits 0.
 *
 *   bench_mc_ranks [SCENARIO] [RUNS]
 * It starts itself under mpirun (--rank-child) for each rank count.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "mc/mc.h"
#include "plugin/registry.h"
#include "scenario/scenario.h"
#include "sstmp.h"

static double now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Under mpirun: rank 0 runs the campaign and prints one line of figures. */
static int rankChild(const char *scenario, long runs, const char *outDir)
{
	int rank = ssMc_DistributedInit(NULL, NULL);
	if (rank < 0) return 3;
	if (rank > 0) return ssMc_DistributedServe();
	ssDiag d;
	ssDiag_Init(&d);
	ssRegistry *reg = ssCreateRegistry(1);
	ssScenario *s = ssLoadScenario(scenario, reg, &d);
	if (!s) {
		ssDiag_Print(&d, stderr);
		ssMc_DistributedFinish(2);
		return 2;
	}
	ssMcOptions opt;
	ssMc_DefaultOptions(&opt, s);
	opt.runs = runs;
	opt.jobs = 1;
	opt.outDir = outDir;
	opt.overwrite = 1;
	opt.progress = 0;
	ssMcResult res;
	struct rusage r0, r1;
	getrusage(RUSAGE_SELF, &r0);
	double t0 = now();
	int rc = ssMc_RunCampaign(s, &opt, &res, &d);
	double wall = now() - t0;
	getrusage(RUSAGE_SELF, &r1);
	double cpu = (double)(r1.ru_utime.tv_sec - r0.ru_utime.tv_sec + r1.ru_stime.tv_sec - r0.ru_stime.tv_sec) +
	             1e-6 * (double)(r1.ru_utime.tv_usec - r0.ru_utime.tv_usec + r1.ru_stime.tv_usec - r0.ru_stime.tv_usec);
	ssMcTraffic tr;
	ssMc_DistributedTraffic(&tr);
	if (rc != 0) ssDiag_Print(&d, stderr);
	/* figures: ranks wall runs failed tasks-to-ranks msgs-sent msgs-received bytes-sent bytes-received */
	printf("FIGURES %d %.6f %ld %ld %ld %ld %ld %.0f %.0f %.6f\n", ssMc_DistributedRanks(), wall, res.runs, res.failed,
	       tr.tasks, tr.messagesSent, tr.messagesReceived, tr.bytesSent, tr.bytesReceived, cpu);
	fflush(stdout);
	ssDiag_Free(&d);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssMc_DistributedFinish(rc == 0 ? 0 : 3);
	return rc == 0 ? 0 : 3;
}

int main(int argc, char **argv)
{
	if (argc == 5 && !strcmp(argv[1], "--rank-child")) return rankChild(argv[2], atol(argv[3]), argv[4]);
	if (!ssMc_DistributedBuilt()) {
		printf("bench_mc_ranks: stagesep was built without MPI (STAGESEP_MPI); nothing to measure\n");
		return 0;
	}
	const char *scenario = argc > 1 ? argv[1] : SS_SOURCE_DIR "/examples/paper_cold.yaml";
	long runs = argc > 2 ? atol(argv[2]) : 48;
	char self[4096];
	ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
	if (n <= 0) return 1;
	self[n] = 0;
	long cores = sysconf(_SC_NPROCESSORS_ONLN);
	const char *outDir = sst_mkdtemp("ranks_");
	printf("campaign of %ld runs of %s, -j 1 per rank (rank 0 runs a worker too), %ld online cores\n", runs, scenario,
	       cores);
	printf("%6s %10s %10s %10s %10s %12s %12s %14s %12s\n", "ranks", "wall [s]", "runs/s", "speed-up", "msgs/run",
	       "B/run 0->r", "B/run r->0", "rank-0 CPU/run", "rank-0 load");
	static const int rankCounts[] = {1, 2, 4};
	double base = 0.0;
	for (size_t i = 0; i < sizeof rankCounts / sizeof *rankCounts; ++i) {
		char cmd[8192];
		snprintf(cmd, sizeof cmd, "mpirun %s --oversubscribe -n %d '%s' --rank-child '%s' %ld '%s/mc' 2>/dev/null",
		         geteuid() == 0 ? "--allow-run-as-root" : "", rankCounts[i], self, scenario, runs, outDir);
		FILE *p = popen(cmd, "r");
		if (!p) return 1;
		char line[512];
		int ranks = 0;
		double wall = 0, bs = 0, br = 0, cpu = 0;
		long done = 0, failed = 0, tasks = 0, ms = 0, mr = 0;
		int got = 0;
		while (fgets(line, sizeof line, p))
			if (sscanf(line, "FIGURES %d %lf %ld %ld %ld %ld %ld %lf %lf %lf", &ranks, &wall, &done, &failed, &tasks,
			           &ms, &mr, &bs, &br, &cpu) == 10)
				got = 1;
		int st = pclose(p);
		if (!got || st != 0) {
			printf("%6d  failed (mpirun status %d)\n", rankCounts[i], st);
			continue;
		}
		double rate = (double)done / wall;
		if (i == 0) base = rate;
		double perTask = tasks > 0 ? 1.0 / (double)tasks : 0.0;
		printf("%6d %10.2f %10.2f %10.2f %10.2f %12.1f %12.1f %11.0f us %10.2f %%%s\n", ranks, wall, rate,
		       base > 0 ? rate / base : 0.0, (double)(ms + mr) * perTask, bs * perTask, br * perTask,
		       1e6 * cpu / (double)(done > 0 ? done : 1), 100.0 * cpu / wall,
		       rankCounts[i] > cores ? "   (oversubscribed: more ranks than cores)" : "");
		if (failed) printf("       %ld runs failed\n", failed);
	}
	printf("msgs/run and bytes/run count only the runs handed to serving ranks (rank 0's own\n"
	       "worker runs cross no network); the BEGIN/READY/END handshake per campaign is included.\n"
	       "rank-0 CPU/run: rank 0's own user+system time per run (setup and summary.json included),\n"
	       "not its workers'; rank-0 load: that time over the wall time, in %% of one core (with\n"
	       "serving ranks mostly its polling for results). Wall figures on a shared machine depend\n"
	       "on its other load.\n");
	return sst_finish(0);
}
