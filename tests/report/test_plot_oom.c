/*
 * `stagesep plot` when memory runs out (issue 16): an allocation that fails anywhere while
 * the figures are made is reported (an error naming the figure, a nonzero status, which the
 * tool turns into exit 3), never a figure written without a part (a curve whose reduction was
 * skipped, a clause missing from its script, a key placed over the data).
 *
 * The test links the core with malloc, calloc and realloc wrapped (-Wl,--wrap: the core's
 * own calls go through the wrappers below, the C library's internal ones do not). On two real
 * result folders (a run of paper_spring, a 12-run campaign of paper_cold) it counts the
 * allocations ssPlot_WriteScripts makes, then fails one of them at a time (the k-th, for k
 * spread over all of them) and every one larger than a size (the large row-sized arrays
 * that fail first on a real machine). Oracle, for each: either the call fails with an error
 * in the diagnostics, or it succeeds and writes exactly the files of the reference call,
 * byte for byte. A skipped reduction would write different data files; a lost clause a
 * different script.
 */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "report/report.h"
#include "sstest.h"
#include "util/fsutil.h"

/* ---- the allocation wrappers ------------------------------------------------------------ */

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t m);
void *__real_realloc(void *p, size_t n);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t m);
void *__wrap_realloc(void *p, size_t n);

static long allocCount;   /* allocations since the counter was reset */
static long failAt = -1;  /* fail this one (1-based; the next ones succeed again), -1: none */
static size_t failAbove;  /* fail every allocation of more bytes than this, 0: none */
static long failedCount;  /* allocations made to fail */

static int shouldFail(size_t bytes)
{
	++allocCount;
	if (allocCount == failAt || (failAbove > 0 && bytes > failAbove)) {
		++failedCount;
		return 1;
	}
	return 0;
}

void *__wrap_malloc(size_t n) { return shouldFail(n) ? NULL : __real_malloc(n); }
void *__wrap_calloc(size_t n, size_t m) { return shouldFail(n * m) ? NULL : __real_calloc(n, m); }
void *__wrap_realloc(void *p, size_t n) { return shouldFail(n) ? NULL : __real_realloc(p, n); }

/* ---- the figures folder as text ---------------------------------------------------------- */

/* every file of dir/figures, "name\n<bytes>\n" in name order: a new string */
static char *snapshot(const char *dir)
{
	char *fd = ssPathJoin(dir, "figures");
	struct dirent **list = NULL;
	int n = fd ? scandir(fd, &list, NULL, alphasort) : -1;
	size_t cap = 1 << 20, len = 0;
	char *out = __real_malloc(cap);
	if (!out) exit(1);
	out[0] = 0;
	for (int i = 0; i < n; ++i) {
		char *p = ssPathJoin(fd, list[i]->d_name);
		struct stat st;
		if (p && stat(p, &st) == 0 && S_ISREG(st.st_mode)) {
			size_t size = 0;
			char *text = ssReadFile(p, &size);
			size_t need = len + strlen(list[i]->d_name) + size + 4;
			if (need > cap) {
				while (cap < need) cap *= 2;
				out = __real_realloc(out, cap);
				if (!out) exit(1);
			}
			len += (size_t)sprintf(out + len, "%s\n", list[i]->d_name);
			if (text) memcpy(out + len, text, size);
			len += size;
			out[len++] = '\n';
			out[len] = 0;
			free(text);
		}
		free(p);
		free(list[i]);
	}
	free(list);
	free(fd);
	return out;
}

/* Writes the figure scripts of dir (its figures/ made anew); the figure count or -1, and
 * whether the diagnostics hold an error. */
static int writeScripts(const char *dir, int *hasError)
{
	/* the test's own clean-up allocates with the injection off (an armed failAt = 1 made
	 * this path NULL: UBSan's nonnull check in lstat) */
	long keepAt = failAt;
	size_t keepAbove = failAbove;
	failAt = -1;
	failAbove = 0;
	char *fd = ssPathJoin(dir, "figures");
	failAt = keepAt;
	failAbove = keepAbove;
	if (!fd || sst_removeTree(fd) != 0) {
		fprintf(stderr, "FAIL: cannot clear %s/figures\n", dir);
		exit(1);
	}
	free(fd);
	ssPlotOptions opt = ssDefaultPlotOptions();
	ssFigureList figs = {0};
	ssDiag diag;
	ssDiag_Init(&diag);
	allocCount = 0;
	failedCount = 0;
	int rc = ssPlot_WriteScripts(dir, ssResult_Detect(dir), &opt, &figs, &diag);
	long made = allocCount;
	failAt = -1;
	failAbove = 0;
	*hasError = ssDiag_HasErrors(&diag);
	ssDiag_Free(&diag);
	ssFigureList_Free(&figs);
	allocCount = made;
	return rc;
}

static void checkFolder(const char *dir, const char *what, int samples)
{
	int err = 0;
	int want = writeScripts(dir, &err);
	long total = allocCount;
	printf("%s: %ld allocations in one call\n", what, total);
	char *ref = snapshot(dir);
	char msg[400];
	snprintf(msg, sizeof msg, "%s: the reference call writes %d figures (%ld allocations), no error", what, want, total);
	sst_check(want > 0 && !err, msg, NULL);
	if (want <= 0) {
		free(ref);
		return;
	}
	long failedCalls = 0, goodCalls = 0, bad = 0;
	/* one allocation at a time: k spread evenly over [1, total], and the last few */
	for (int i = 0; i < samples + 8; ++i) {
		long k = i < samples ? 1 + (long)((double)i * (double)(total - 1) / (double)(samples - 1)) : total - (i - samples);
		if (k < 1) continue;
		failAt = k;
		int rc = writeScripts(dir, &err);
		if (rc < 0) {
			failedCalls++;
			if (!err && bad++ < 5) printf("FAIL %s: allocation %ld failed: status %d but no error reported\n", what, k, rc);
		} else {
			goodCalls++;
			char *got = snapshot(dir);
			if ((rc != want || strcmp(got, ref) != 0) && bad++ < 5)
				printf("FAIL %s: allocation %ld failed, yet the call succeeded with %d figures (want %d) and %s files\n",
				       what, k, rc, want, strcmp(got, ref) ? "different" : "the same");
			free(got);
		}
	}
	/* every large allocation at once (the row-sized arrays of the reduction, the tables) */
	static const size_t above[] = {1 << 20, 1 << 16, 1 << 12};
	for (size_t i = 0; i < sizeof above / sizeof *above; ++i) {
		failAbove = above[i];
		int rc = writeScripts(dir, &err);
		if (rc < 0) {
			failedCalls++;
			if (!err && bad++ < 5) printf("FAIL %s: allocations over %zu B failed: status %d, no error\n", what, above[i], rc);
		} else {
			goodCalls++;
			char *got = snapshot(dir);
			if ((rc != want || strcmp(got, ref) != 0) && bad++ < 5)
				printf("FAIL %s: allocations over %zu B failed, yet the call succeeded with different figures\n", what,
				       above[i]);
			free(got);
		}
	}
	snprintf(msg, sizeof msg,
	         "%s: every failed allocation is an error or changes nothing (%ld calls failed with an error, %ld "
	         "unaffected)",
	         what, failedCalls, goodCalls);
	sst_check(bad == 0, msg, NULL);
	/* the check can fail: most of the failed allocations must have made the call fail */
	snprintf(msg, sizeof msg, "%s: failed allocations do reach the figure code (%ld of %ld calls failed)", what,
	         failedCalls, failedCalls + goodCalls);
	sst_check(failedCalls > (failedCalls + goodCalls) / 2, msg, NULL);
	free(ref);
}

int main(void)
{
	const char *dir = sst_mkdtemp("oom_");
	char cmd[9000], out[8192], single[4200], mc[4200];
	snprintf(single, sizeof single, "%s/spring", dir);
	snprintf(mc, sizeof mc, "%s/cold", dir);
	snprintf(cmd, sizeof cmd, "'%s' run '%s/examples/paper_spring.yaml' -o '%s' --quiet 2>&1", SS_TOOL, SS_SOURCE_DIR,
	         single);
	int st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 0 || st == 1, "a run of paper_spring", out);
	snprintf(cmd, sizeof cmd, "'%s' mc '%s/examples/paper_cold.yaml' -n 12 -j 1 -o '%s' --quiet 2>&1", SS_TOOL,
	         SS_SOURCE_DIR, mc);
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 0 || st == 1, "a 12-run campaign of paper_cold", out);
	/* the sanitizer build runs the same checks on fewer allocations (each call is slower) */
#if defined(__SANITIZE_ADDRESS__)
	int samples = 8;
#else
	int samples = 30;
#endif
	if (!sst_failures) {
		checkFolder(single, "single run", samples);
		checkFolder(mc, "campaign", samples);
	}
	return sst_finish(sst_failures);
}
