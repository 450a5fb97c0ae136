/*
 * The campaign driver end to end, through the stagesep tool:
 *  - summary.json, runs.csv and envelope.csv bit-identical for -j 1 and -j 2;
 *  - a plugin that crashes on one sample and hangs on another (mc_probe) costs exactly
 *    those two runs (failed rows naming the signal and the timeout), the campaign completes;
 *    with -j 1 the run after each of them was waiting in the worker's command pipe
 *    (mc/campaign_pool.c), so this also checks that a waiting run goes whole to the
 *    replacement worker (with this seed: crash at run 2, hang at run 6, of 12);
 *  - each run's row replays exactly through ssMc_RunOne (what `run --sample` uses);
 *  - --resume after a stop at a fixed row and after kill -9 of the driver at a random moment
 *    (plus a torn last row) ends with files identical to the uninterrupted campaign.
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

#include "probe_scenario.h"
#include "sstmp.h"

#include "sstcheck.h"

enum { N = 12 };
static const char *kSeed = "77";
static char dir[256];

static void writeScenario(const char *path, double crashAbove, double hangBelow)
{
	writeProbeScenario(path, "mc_probe_test", crashAbove, hangBelow, N);
}

/* Runs the tool with arguments (NULL-terminated); returns its exit status. pid_out: when
 * not NULL, do not wait, return 0 and give the pid (the child leads its own group). */
static int tool(pid_t *pidOut, const char *const *args)
{
	const char *argv[32];
	int n = 0;
	argv[n++] = SS_TOOL;
	for (; *args && n < 31; ++args) argv[n++] = *args;
	argv[n] = NULL;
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
		execv(SS_TOOL, (char *const *)argv);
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

/* Line `k` (0 = header) of a text, as a new string with its '\n'. */
static char *lineOf(const char *text, int k)
{
	const char *p = text;
	for (int i = 0; i < k && p; ++i) {
		p = strchr(p, '\n');
		if (p) ++p;
	}
	if (!p || !*p) return NULL;
	const char *e = strchr(p, '\n');
	size_t n = e ? (size_t)(e - p + 1) : strlen(p);
	char *r = malloc(n + 1);
	memcpy(r, p, n);
	r[n] = 0;
	return r;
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

int main(void)
{
	setenv("STAGESEP_PLUGIN_PATH", SS_PLUGIN_DIR, 1);
	if (access(SS_TOOL, X_OK) != 0) {
		fprintf(stderr, "no tool at %s\n", SS_TOOL);
		return 77;
	}
	snprintf(dir, sizeof dir, "%s", sst_mkdtemp("campaign_"));
	char scen[300];
	snprintf(scen, sizeof scen, "%s/probe.yaml", dir);

	/* 1. the draws of probe.trigger decide which run crashes (largest) and hangs (smallest) */
	writeScenario(scen, 1e300, -1e300);
	ssDiag diag;
	ssDiag_Init(&diag);
	ssRegistry *reg = ssCreateRegistry(1);
	ssScenario *s = ssLoadScenario(scen, reg, &diag);
	if (!s) {
		ssDiag_Print(&diag, stderr);
		return 1;
	}
	int kt = -1;
	for (int k = 0; k < s->dispersionCount; ++k) {
		const char *p = s->dispersions[k].path;
		if (p && strlen(p) >= 7 && !strcmp(p + strlen(p) - 7, "trigger")) kt = k;
	}
	CHECK(kt >= 0, "no dispersion for probe.trigger");
	if (kt < 0) return 1;
	double v[64], t[N];
	for (long i = 0; i < N; ++i) {
		ssMc_Draw(s, 77, i, N, SS_SAMPLING_MC, v, &diag);
		t[i] = v[kt];
	}
	long imax = 0, imin = 0;
	for (long i = 1; i < N; ++i) {
		if (t[i] > t[imax]) imax = i;
		if (t[i] < t[imin]) imin = i;
	}
	double second = -HUGE_VAL, secondLow = HUGE_VAL;
	for (long i = 0; i < N; ++i) {
		if (i != imax && t[i] > second) second = t[i];
		if (i != imin && t[i] < secondLow) secondLow = t[i];
	}
	ssScenario_Destroy(s);
	writeScenario(scen, 0.5 * (t[imax] + second), 0.5 * (t[imin] + secondLow));
	s = ssLoadScenario(scen, reg, &diag);
	if (!s) {
		ssDiag_Print(&diag, stderr);
		return 1;
	}
	printf("crash at run %ld, hang at run %ld\n", imax, imin);

	/* 2. -j 1 and -j 2 */
	char A[300], B[300], C[300], D[300];
	snprintf(A, sizeof A, "%s/A", dir);
	snprintf(B, sizeof B, "%s/B", dir);
	snprintf(C, sizeof C, "%s/C", dir);
	snprintf(D, sizeof D, "%s/D", dir);
	const char *n = "12", *timeout = "2";
	int ra = tool(NULL, (const char *[]){"mc", scen, "-n", n, "--seed", kSeed, "-j", "1", "-o", A, "--timeout", timeout, "--quiet", NULL});
	int rb = tool(NULL, (const char *[]){"mc", scen, "-n", n, "--seed", kSeed, "-j", "2", "-o", B, "--timeout", timeout, "--quiet", NULL});
	/* failed runs (a crash, a timeout) make exit status 3; the requirement holds */
	CHECK(ra == 3 && rb == 3, "exit statuses %d and %d, want 3 (runs failed)", ra, rb);
	const char *files[] = {"runs.csv", "summary.json", "envelope.csv"};
	for (int f = 0; f < 3; ++f) CHECK(sameFile(A, B, files[f]), "%s differs between -j 1 and -j 2", files[f]);

	/* 3. exactly the two chosen runs failed, for the stated reasons; the campaign is whole */
	size_t sz;
	char *runs = slurp(A, "runs.csv", &sz);
	CHECK(runs && countLines(A) >= 0, "runs.csv");
	int failedRows = 0, rows = 0;
	for (int i = 1; runs; ++i) {
		char *l = lineOf(runs, i);
		if (!l) break;
		rows++;
		long idx = strtol(l, NULL, 10);
		int failed = strstr(l, ",failed,") != NULL;
		failedRows += failed;
		if (idx == imax) CHECK(failed && strstr(l, "signal 6"), "run %ld should be a crash: %.200s", idx, l);
		else if (idx == imin) CHECK(failed && strstr(l, "timed out"), "run %ld should be a timeout: %.200s", idx, l);
		else CHECK(!failed, "run %ld failed: %.300s", idx, l);
		free(l);
	}
	CHECK(rows == N && failedRows == 2, "%d rows, %d failed", rows, failedRows);
	char *sum = slurp(A, "summary.json", &sz);
	CHECK(sum && strstr(sum, "\"failed\": 2"), "summary.json does not count 2 failures");
	free(sum);

	/* 4. replay: ssMc_RunOne gives each successful run's row bit for bit */
	for (long i = 0; i < N; ++i) {
		if (i == imax || i == imin) continue;
		ssRunOutcome out;
		char *row = NULL;
		ssDiag d2;
		ssDiag_Init(&d2);
		int rc = ssMc_RunOne(s, 77, i, N, SS_SAMPLING_MC, NULL, &out, &row, &d2);
		char *want = lineOf(runs, (int)i + 1);
		CHECK(rc == 0 && row && want && !strcmp(row, want), "replay of run %ld differs:\n%s%s", i,
		      row ? row : "(none)\n", want ? want : "(none)\n");
		free(row);
		free(want);
		ssDiag_Free(&d2);
	}

	/* 5. resume after a stop at a fixed row (5: inside the first chunk, so the envelope is
	 *    rebuilt by replaying) */
	int rc1 = tool(NULL, (const char *[]){"mc", scen, "-n", n, "--seed", kSeed, "-j", "2", "-o", C, "--timeout", timeout, "--quiet", "--stop-after", "5", NULL});
	char cr[320];
	snprintf(cr, sizeof cr, "%s/runs.csv", C);
	CHECK(rc1 == 3 && countLines(cr) == 6, "stopped campaign: status %d, %d lines", rc1, countLines(cr));
	int rc2 = tool(NULL, (const char *[]){"mc", scen, "-j", "2", "-o", C, "--timeout", timeout, "--quiet", "--resume", NULL});
	CHECK(rc2 == 3, "resumed campaign exit status %d", rc2);
	for (int f = 0; f < 3; ++f) CHECK(sameFile(A, C, files[f]), "%s differs after --resume", files[f]);

	/* 6. kill -9 of the driver at an arbitrary moment, plus a torn last row */
	pid_t pid;
	tool(&pid, (const char *[]){"mc", scen, "-n", n, "--seed", kSeed, "-j", "2", "-o", D, "--timeout", timeout, "--quiet", NULL});
	char dr[320];
	snprintf(dr, sizeof dr, "%s/runs.csv", D);
	for (int w = 0; w < 2000 && countLines(dr) < 4; ++w) {
		struct timespec ts = {0, 5000000};
		nanosleep(&ts, NULL);
	}
	kill(pid, SIGKILL);
	waitpid(pid, NULL, 0);
	int before = countLines(dr);
	FILE *fp = fopen(dr, "a");
	if (fp) {
		fputs("999,ok,1.25", fp); /* a row cut short by the kill */
		fclose(fp);
	}
	int rc3 = tool(NULL, (const char *[]){"mc", scen, "-j", "2", "-o", D, "--timeout", timeout, "--quiet", "--resume", NULL});
	CHECK(rc3 == 3, "resume after kill -9: exit status %d", rc3);
	printf("killed with %d complete lines in runs.csv\n", before);
	for (int f = 0; f < 3; ++f) CHECK(sameFile(A, D, files[f]), "%s differs after kill -9 and --resume", files[f]);
	kill(-pid, SIGKILL); /* workers of the killed driver, if any survived */

	/* 7. an existing campaign is not overwritten by accident */
	int rc4 = tool(NULL, (const char *[]){"mc", scen, "-n", n, "-o", A, "--quiet", NULL});
	CHECK(rc4 == 2, "starting over an existing campaign must be refused (status %d)", rc4);
	/* resuming with other settings than the campaign's is refused, and leaves it intact */
	int rc5 = tool(NULL, (const char *[]){"mc", scen, "--seed", "78", "-o", A, "--resume", "--quiet", NULL});
	CHECK(rc5 == 2, "resume with another seed must be refused (status %d)", rc5);
	int rc6 = tool(NULL, (const char *[]){"mc", scen, "-n", "13", "-o", A, "--resume", "--quiet", NULL});
	CHECK(rc6 == 2, "resume with another N must be refused (status %d)", rc6);
	CHECK(sameFile(A, B, "runs.csv") && sameFile(A, B, "summary.json"), "a refused resume changed the campaign");
	/* bad options */
	int rc7 = tool(NULL, (const char *[]){"mc", scen, "-n", "0", "--quiet", NULL});
	int rc8 = tool(NULL, (const char *[]){"mc", scen, "--sampling", "halton", "--quiet", NULL});
	int rc9 = tool(NULL, (const char *[]){"mc", scen, "-j", "0", "--quiet", NULL});
	CHECK(rc7 == 2 && rc8 == 2 && rc9 == 2, "bad options: statuses %d %d %d, want 2", rc7, rc8, rc9);

	free(runs);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssDiag_Free(&diag);
	if (!failures) printf("mc campaign: all checks passed\n");
	return sst_finish(failures);
}
