/*
 * Campaigns over MPI ranks (issue 13), through the tool under mpirun on this machine
 * (--oversubscribe: 3 ranks on fewer cores; --allow-run-as-root when run as root):
 *  - runs.csv, envelope.csv and summary.json of `mpirun -n 3 stagesep mc -j 1` are
 *    byte-identical to `stagesep mc -j 1` without MPI;
 *  - a sample that crashes its worker on a serving rank (rank 0 runs nothing:
 *    --rank0-jobs 0) costs that run only: one failed row naming the signal, the other
 *    rows and files identical to the local campaign with the same crash;
 *  - kill -9 of mpirun in mid-campaign, then --resume under mpirun: files identical to the
 *    uninterrupted local campaign;
 *  - ssMc_RunPoints under mpirun with all points on the serving ranks (this program started
 *    by mpirun, --points-child) gives each point's ssMc_RunAtValues result bit for bit, a
 *    crashing point fails alone;
 *  - a sweep (texts of the scenario, loaded by whichever rank runs them) and a sensitivity
 *    budget under mpirun -n 3 -j 1: sweep.csv and budget.csv byte-identical to -j 1 alone.
 * Skips (exit 77) when the tool was built without MPI.
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "mc/mc.h"
#include "plugin/registry.h"
#include "util/fsutil.h"

#ifndef SS_MPIEXEC
int main(void)
{
	printf("skipped: stagesep was built without MPI (STAGESEP_MPI: install libopenmpi-dev and "
	       "openmpi-bin, scripts/install-deps.sh, and configure again)\n");
	return 77;
}
#else

#include "probe_scenario.h"
#include "sstmp.h"

#include "sstcheck.h"

/* Runs: 24 for the identity and crash checks (about 8 per rank, handed out dynamically: out of
 * index order); for the kill, enough that mpirun dies with a checkpointed 64-run chunk behind
 * and many runs ahead: the kill is sent once a quarter of the rows are in runs.csv, and the
 * rows arrive a 64-run chunk at a time, so with 160 runs of the optimised build the last 32
 * could finish before the kill landed (the check failed once under load): 640 there. The
 * sanitizer build (-O0 + ASan, several times slower) keeps 160, and 12 runs for the first
 * two checks (about 4 per rank). */
#if defined(__SANITIZE_ADDRESS__)
enum { N = 12, NKILL = 160 };
#else
enum { N = 24, NKILL = 640 };
#endif
static const char *kSeed = "91";
static char dir[256];

static void writeScenario(const char *path, double crashAbove, double hangBelow, int runs)
{
	writeProbeScenario(path, "mpi_test", crashAbove, hangBelow, runs);
}

/* Runs argv (NULL-terminated, argv[0] a path) with output to dir/tool.log; returns its exit
 * status, or with pidOut: does not wait, gives the pid. */
static int launch(pid_t *pidOut, const char *const *args)
{
	pid_t pid = fork();
	if (pid == 0) {
		setpgid(0, 0);
		char log[300];
		snprintf(log, sizeof log, "%s/tool.log", dir);
		int fd = open(log, O_WRONLY | O_CREAT | O_APPEND, 0644);
		if (fd >= 0) {
			dup2(fd, 1);
			dup2(fd, 2);
		}
		execv(args[0], (char *const *)args);
		_exit(127);
	}
	if (pidOut) {
		*pidOut = pid;
		return 0;
	}
	int st = 0;
	waitpid(pid, &st, 0);
	return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

/* The tool alone (local) or under `mpirun -n ranks` (ranks > 0). */
static int tool(pid_t *pidOut, int ranks, const char *const *args)
{
	const char *argv[48];
	int n = 0;
	char rankText[16];
	if (ranks > 0) {
		snprintf(rankText, sizeof rankText, "%d", ranks);
		argv[n++] = SS_MPIEXEC;
		if (geteuid() == 0) argv[n++] = "--allow-run-as-root";
		argv[n++] = "--oversubscribe";
		argv[n++] = "-n";
		argv[n++] = rankText;
	}
	argv[n++] = SS_TOOL;
	for (; *args && n < 47; ++args) argv[n++] = *args;
	argv[n] = NULL;
	return launch(pidOut, argv);
}

static char *slurp(const char *d, const char *name, size_t *size)
{
	char *p = ssPathJoin(d, name);
	char *text = ssReadFile(p, size);
	free(p);
	return text;
}

static int sameFile(const char *a, const char *b, const char *name)
{
	size_t na = 0, nb = 0;
	char *x = slurp(a, name, &na), *y = slurp(b, name, &nb);
	int same = x && y && na == nb && memcmp(x, y, na) == 0;
	free(x);
	free(y);
	return same;
}

static int countLines(const char *path)
{
	size_t n = 0;
	char *t = ssReadFile(path, &n);
	int c = 0;
	for (size_t i = 0; t && i < n; ++i) c += t[i] == '\n';
	free(t);
	return c;
}

static int countFailedRows(const char *d, const char *must)
{
	size_t n = 0;
	char *t = slurp(d, "runs.csv", &n);
	int failed = 0;
	for (char *line = t ? strchr(t, '\n') : NULL; line && line[1]; line = strchr(line + 1, '\n')) {
		char *comma = strchr(line + 1, ',');
		char *end = strchr(line + 1, '\n');
		if (comma && !strncmp(comma + 1, "failed", 6)) {
			failed++;
			if (must && end) {
				*end = 0;
				CHECK(strstr(comma, must) != NULL, "failed row without '%s': %.200s", must, line + 1);
				*end = '\n';
			}
		}
	}
	free(t);
	return failed;
}

static void nap(double s)
{
	struct timespec ts = {(time_t)s, (long)((s - (double)(time_t)s) * 1e9)};
	nanosleep(&ts, NULL);
}

/* ---- ssMc_RunPoints under mpirun: this program on every rank ---------------------------- */

static int pointsChild(const char *scen)
{
	int rank = ssMc_DistributedInit(NULL, NULL);
	if (rank < 0) return 3;
	if (rank > 0) return ssMc_DistributedServe();
	int status = 1;
	ssDiag diag;
	ssDiag_Init(&diag);
	ssRegistry *reg = ssCreateRegistry(1);
	ssScenario *s = ssLoadScenario(scen, reg, &diag);
	if (!s || ssMc_DistributedRanks() != 3) {
		fprintf(stderr, "points child: %s\n", s ? "not 3 ranks" : "cannot load the scenario");
		ssMc_DistributedFinish(3);
		return 3;
	}
	int D = s->dispersionCount, O = ssMc_OutcomeCount(s), trigger = -1;
	for (int k = 0; k < D; ++k)
		if (strstr(s->dispersions[k].path, "trigger")) trigger = k;
	enum { P = 7, CRASH = 5 };
	double *values = calloc((size_t)(P * D), sizeof *values);
	double *got = calloc((size_t)(P * O), sizeof *got), *want = calloc((size_t)O, sizeof *want);
	ssRunOutcome *runs = calloc(P, sizeof *runs), *one = calloc(1, sizeof *one);
	for (int i = 0; i < P; ++i)
		for (int k = 0; k < D; ++k) {
			const ssDispersion *d = &s->dispersions[k];
			values[i * D + k] = d->nominal + (i == 0 ? 0.0 : 0.3 * (double)((i + k) % 3 - 1) * d->tol);
			if (k == trigger) values[i * D + k] = i == CRASH ? 10.0 : 0.0; /* crash_above is 5 */
		}
	ssMcPointsOptions po;
	ssMc_DefaultPointsOptions(&po);
	po.jobs = 1;
	po.rootJobs = -1; /* every point on ranks 1 and 2 */
	long failed = ssMc_RunPoints(s, values, P, &po, runs, got, &diag);
	int bad = 0;
	if (failed != 1) {
		fprintf(stderr, "points child: %ld failed points, not 1\n", failed);
		ssDiag_Print(&diag, stderr);
		bad++;
	}
	for (int i = 0; i < P; ++i) {
		if (i == CRASH) {
			if (runs[i].status == SS_RUN_OK || !strstr(runs[i].message, "worker crashed")) {
				fprintf(stderr, "points child: point %d should have crashed its worker: '%s'\n", i, runs[i].message);
				bad++;
			}
			continue;
		}
		int rc = ssMc_RunAtValues(s, values + i * D, one, want);
		if (rc != 0 || memcmp(got + i * O, want, (size_t)O * sizeof *want) != 0 ||
		    memcmp(&runs[i], one, sizeof *one) != 0) {
			fprintf(stderr, "points child: point %d differs from ssMc_RunAtValues in rank 0\n", i);
			bad++;
		}
	}
	status = bad ? 1 : 0;
	free(values);
	free(got);
	free(want);
	free(runs);
	free(one);
	ssDiag_Free(&diag);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssMc_DistributedFinish(status);
	return status;
}

int main(int argc, char **argv)
{
	setenv("STAGESEP_PLUGIN_PATH", SS_PLUGIN_DIR, 1);
	if (argc == 3 && !strcmp(argv[1], "--points-child")) return pointsChild(argv[2]);
	if (access(SS_TOOL, X_OK) != 0 || access(SS_MPIEXEC, X_OK) != 0) {
		printf("skipped: no tool at %s or no mpiexec at %s\n", SS_TOOL, SS_MPIEXEC);
		return 77;
	}
	char *made = sst_mkdtemp("mpi_");
	snprintf(dir, sizeof dir, "%s", made);
	free(made);
	/* mpirun keeps its session folder in $TMPDIR and leaves it behind when it is killed (the
	 * kill check below): in this test's folder it goes when the test passes, never in /tmp */
	setenv("TMPDIR", sst_tmpDir(), 1);
	char ok[300], crash[300], killScen[300];
	snprintf(ok, sizeof ok, "%s/ok.yaml", dir);
	snprintf(crash, sizeof crash, "%s/crash.yaml", dir);
	snprintf(killScen, sizeof killScen, "%s/kill.yaml", dir);
	writeScenario(ok, 1e300, -1e300, N);
	writeScenario(killScen, 1e300, -1e300, NKILL);

	/* the crash threshold: between the largest and second largest draw of probe.trigger */
	ssDiag diag;
	ssDiag_Init(&diag);
	ssRegistry *reg = ssCreateRegistry(1);
	ssScenario *s = ssLoadScenario(ok, reg, &diag);
	if (!s) {
		ssDiag_Print(&diag, stderr);
		return 1;
	}
	int trigger = -1;
	for (int k = 0; k < s->dispersionCount; ++k)
		if (strstr(s->dispersions[k].path, "trigger")) trigger = k;
	double first = -HUGE_VAL, second = -HUGE_VAL;
	double *v = calloc((size_t)s->dispersionCount, sizeof *v);
	for (long i = 0; i < N; ++i) {
		ssMc_Draw(s, strtoull(kSeed, NULL, 10), i, N, SS_SAMPLING_MC, v, &diag);
		double t = v[trigger];
		if (t > first) {
			second = first;
			first = t;
		} else if (t > second) {
			second = t;
		}
	}
	free(v);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssDiag_Free(&diag);
	writeScenario(crash, 0.5 * (first + second), -1e300, N);

	static const char *const files[] = {"runs.csv", "envelope.csv", "summary.json"};
	char A[300], B[300], C[300], Cm[300], K[300], Kref[300];
	snprintf(A, sizeof A, "%s/local", dir);
	snprintf(B, sizeof B, "%s/mpi3", dir);
	snprintf(C, sizeof C, "%s/crash_local", dir);
	snprintf(Cm, sizeof Cm, "%s/crash_mpi3", dir);
	snprintf(K, sizeof K, "%s/killed", dir);
	snprintf(Kref, sizeof Kref, "%s/kill_local", dir);
	char n[16], nk[16];
	snprintf(n, sizeof n, "%d", N);
	snprintf(nk, sizeof nk, "%d", NKILL);

	/* 1. identical files: 3 ranks (each 1 worker, rank 0's too) against -j 1 alone */
	int ra = tool(NULL, 0, (const char *[]){"mc", ok, "-n", n, "--seed", kSeed, "-j", "1", "-o", A, "--quiet", NULL});
	int rb = tool(NULL, 3, (const char *[]){"mc", ok, "-n", n, "--seed", kSeed, "-j", "1", "-o", B, "--quiet", NULL});
	CHECK(ra == 0, "local campaign: exit status %d", ra);
	CHECK(rb == 0, "mpirun -n 3 campaign: exit status %d (see %s/tool.log)", rb, dir);
	for (int f = 0; f < 3; ++f) CHECK(sameFile(A, B, files[f]), "%s differs between -j 1 and mpirun -n 3", files[f]);
	printf("%s 1. mpirun -n 3: runs.csv, envelope.csv, summary.json byte-identical to -j 1\n", failures ? "FAIL" : "ok  ");

	/* 2. a crash on a serving rank: rank 0 runs nothing, so the crashing run ran elsewhere */
	int before = failures;
	int rc = tool(NULL, 0, (const char *[]){"mc", crash, "-n", n, "--seed", kSeed, "-j", "1", "-o", C, "--quiet", NULL});
	int rcm = tool(NULL, 3, (const char *[]){"mc", crash, "-n", n, "--seed", kSeed, "-j", "1", "--rank0-jobs", "0", "-o",
	                                         Cm, "--quiet", NULL});
	CHECK(rc == 3, "local campaign with a crash: exit status %d (3: runs failed)", rc);
	CHECK(rcm == 3, "mpirun campaign with a crash: exit status %d (3: runs failed)", rcm);
	CHECK(countFailedRows(Cm, "worker crashed: signal 6") == 1, "the crash should cost exactly one run");
	for (int f = 0; f < 3; ++f) CHECK(sameFile(C, Cm, files[f]), "%s differs (crash, local vs mpirun)", files[f]);
	printf("%s 2. a crashing sample on a serving rank costs its run only\n", failures > before ? "FAIL" : "ok  ");

	/* 3. kill -9 of mpirun mid-campaign, then --resume under mpirun */
	before = failures;
	int rk = tool(NULL, 0, (const char *[]){"mc", killScen, "-n", nk, "--seed", kSeed, "-j", "1", "-o", Kref, "--quiet", NULL});
	CHECK(rk == 0, "local reference for the kill: exit status %d", rk);
	pid_t pid = 0;
	tool(&pid, 3, (const char *[]){"mc", killScen, "-n", nk, "--seed", kSeed, "-j", "1", "-o", K, "--quiet", NULL});
	char runsPath[320];
	snprintf(runsPath, sizeof runsPath, "%s/runs.csv", K);
	int lines = 0;
	for (int i = 0; i < 6000 && (lines = countLines(runsPath)) < 1 + NKILL / 4; ++i) nap(0.02);
	kill(pid, SIGKILL);
	int st = 0;
	waitpid(pid, &st, 0);
	lines = countLines(runsPath);
	printf("mpirun killed with %d of %d rows in runs.csv\n", lines - 1, NKILL);
	CHECK(lines - 1 < NKILL, "the kill should come before the end (%d rows)", lines - 1);
	/* the ranks die with mpirun (PDEATHSIG); a resume started while one still held the
	 * folder would be refused as in use: try a few times */
	int rr = 2;
	for (int attempt = 0; attempt < 20 && rr == 2; ++attempt) {
		if (attempt) nap(0.25);
		rr = tool(NULL, 3, (const char *[]){"mc", killScen, "-j", "1", "-o", K, "--quiet", "--resume", NULL});
	}
	CHECK(rr == 0, "resume under mpirun after kill -9: exit status %d", rr);
	for (int f = 0; f < 3; ++f) CHECK(sameFile(Kref, K, files[f]), "%s differs after kill -9 of mpirun and --resume", files[f]);
	kill(-pid, SIGKILL); /* anything of the killed job still alive */
	printf("%s 3. kill -9 of mpirun, --resume under mpirun: files identical\n", failures > before ? "FAIL" : "ok  ");

	/* Ctrl-C under mpirun is not checked here: whether rank 0's resume message gets out
	 * through mpirun depends on how fast mpirun tears the job down (measured by hand with
	 * SIGINT to mpirun: 4 of 5 tries printed it, docs/montecarlo.md), so a check would be
	 * flaky; check 3 shows the resume works without it. */

	/* 4. ssMc_RunPoints over the serving ranks */
	before = failures;
	char self[4096];
	ssize_t len = readlink("/proc/self/exe", self, sizeof self - 1);
	if (len > 0) {
		self[len] = 0;
		char pointsScen[300];
		snprintf(pointsScen, sizeof pointsScen, "%s/points.yaml", dir);
		writeScenario(pointsScen, 5.0, -1e300, N);
		const char *argv4[12];
		int k = 0;
		argv4[k++] = SS_MPIEXEC;
		if (geteuid() == 0) argv4[k++] = "--allow-run-as-root";
		argv4[k++] = "--oversubscribe";
		argv4[k++] = "-n";
		argv4[k++] = "3";
		argv4[k++] = self;
		argv4[k++] = "--points-child";
		argv4[k++] = pointsScen;
		argv4[k] = NULL;
		int rp = launch(NULL, argv4);
		CHECK(rp == 0, "ssMc_RunPoints under mpirun -n 3: status %d (see %s/tool.log)", rp, dir);
	} else {
		CHECK(0, "cannot find this program's path");
	}
	printf("%s 4. ssMc_RunPoints over the serving ranks equals ssMc_RunAtValues\n", failures > before ? "FAIL" : "ok  ");

	/* 5. a sweep (scenario texts, not dispersion values) over the ranks: every point on
	 * ranks 1 and 2 is impossible to force from the command, so the check is the result:
	 * sweep.csv under mpirun -n 3 -j 1 (6 points over 3 ranks, out of order) is
	 * byte-identical to -j 1 alone (one point after the other in one process) */
	before = failures;
	char Sw[300], Swm[300];
	snprintf(Sw, sizeof Sw, "%s/sweep_local", dir);
	snprintf(Swm, sizeof Swm, "%s/sweep_mpi3", dir);
	const char *sweepArgs[] = {"sweep", ok, "--param", "mechanisms.springs.stiffness", "--from", "18000 N/m", "--to",
	                           "27000 N/m", "--steps", "6", "-j", "1", "--no-plot", "--quiet", "-o", NULL, NULL};
	sweepArgs[15] = Sw;
	int rs = tool(NULL, 0, sweepArgs);
	sweepArgs[15] = Swm;
	int rsm = tool(NULL, 3, sweepArgs);
	CHECK(rs == 0, "local sweep: exit status %d", rs);
	CHECK(rsm == 0, "mpirun -n 3 sweep: exit status %d (see %s/tool.log)", rsm, dir);
	char swCsv[320];
	snprintf(swCsv, sizeof swCsv, "%s/sweep.csv", Sw);
	CHECK(countLines(swCsv) == 7, "sweep.csv has %d lines, not a header and 6 points", countLines(swCsv));
	CHECK(sameFile(Sw, Swm, "sweep.csv"), "sweep.csv differs between -j 1 and mpirun -n 3");
	printf("%s 5. sweep under mpirun -n 3: sweep.csv byte-identical to -j 1\n", failures > before ? "FAIL" : "ok  ");

	/* 6. a sensitivity budget (ssMc_RunPoints through the analyses' ssAna_RunPoints, -j 1
	 * per rank) under mpirun -n 3: budget.csv byte-identical to -j 1 alone */
	before = failures;
	char Se[300], Sem[300];
	snprintf(Se, sizeof Se, "%s/sens_local", dir);
	snprintf(Sem, sizeof Sem, "%s/sens_mpi3", dir);
	const char *sensArgs[] = {"sensitivity", ok, "-j", "1", "--no-plot", "--quiet", "-o", NULL, NULL};
	sensArgs[7] = Se;
	int rse = tool(NULL, 0, sensArgs);
	sensArgs[7] = Sem;
	int rsem = tool(NULL, 3, sensArgs);
	CHECK(rse == 0, "local sensitivity: exit status %d", rse);
	CHECK(rsem == 0, "mpirun -n 3 sensitivity: exit status %d (see %s/tool.log)", rsem, dir);
	CHECK(sameFile(Se, Sem, "budget.csv"), "budget.csv differs between -j 1 and mpirun -n 3");
	printf("%s 6. sensitivity under mpirun -n 3: budget.csv byte-identical to -j 1\n", failures > before ? "FAIL" : "ok  ");

	if (!failures) printf("all MPI checks passed\n");
	return sst_finish(failures);
}
#endif
