/*
 * Helpers for tests that run scenarios through the core: write a scenario from text, load
 * it, run it into memory, read columns by name; and for tests that drive the `stagesep`
 * tool: run a command and keep its output, write an input file, report a check; where a
 * test writes: sstmp.h (its own folder in the build tree, removed when it passes). Header-only
 * (static functions), so each test executable takes what it uses.
 */
#ifndef SS_TEST_H
#define SS_TEST_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "scenario/scenario.h"
#include "sim/sim.h"
#include "sstmp.h"

static int sst_failures;

#define SST_CHECK(cond, ...)                                                         \
	do {                                                                             \
		if (!(cond)) {                                                               \
			fprintf(stderr, "%s:%d: CHECK FAILED: %s: ", __FILE__, __LINE__, #cond); \
			fprintf(stderr, __VA_ARGS__);                                            \
			fprintf(stderr, "\n");                                                   \
			sst_failures++;                                                          \
		}                                                                            \
	} while (0)

/** Checks |got - want| <= tol and prints both either way (so the log shows the margin). */
#define SST_NEAR(got, want, tol, what)                                                              \
	do {                                                                                            \
		double g_ = (got), w_ = (want), t_ = (tol);                                                 \
		int ok_ = fabs(g_ - w_) <= t_;                                                              \
		fprintf(ok_ ? stdout : stderr, "%s %s: got %.17g want %.17g |err| %.3g tol %.3g\n",          \
		        ok_ ? "ok  " : "FAIL", what, g_, w_, fabs(g_ - w_), t_);                             \
		if (!ok_) sst_failures++;                                                                   \
	} while (0)

typedef struct sstRun {
	int cols;
	char **names;
	int rows, cap;
	double *data;
	ssRunOutcome out;
} sstRun;

static inline int sst_header(void *c, int n, const char *const *names)
{
	sstRun *r = c;
	r->cols = n;
	r->names = calloc((size_t)n, sizeof *r->names);
	for (int i = 0; i < n; ++i) r->names[i] = strdup(names[i]);
	return 0;
}

static inline int sst_row(void *c, const double *v)
{
	sstRun *r = c;
	if (r->rows == r->cap) {
		r->cap = r->cap ? 2 * r->cap : 256;
		r->data = realloc(r->data, sizeof(double) * (size_t)r->cap * (size_t)r->cols);
	}
	memcpy(r->data + (size_t)r->rows * (size_t)r->cols, v, sizeof(double) * (size_t)r->cols);
	r->rows++;
	return 0;
}

static inline void sst_free(sstRun *r)
{
	for (int i = 0; i < r->cols; ++i) free(r->names[i]);
	free(r->names);
	free(r->data);
	memset(r, 0, sizeof *r);
}

/** Column index by exact name ("lower.p[rad/s]"), -1 when absent. */
static inline int sst_col(const sstRun *r, const char *name)
{
	for (int i = 0; i < r->cols; ++i)
		if (!strcmp(r->names[i], name)) return i;
	fprintf(stderr, "no column '%s'\n", name);
	return -1;
}

static inline double sst_at(const sstRun *r, int row, int col) { return r->data[(size_t)row * (size_t)r->cols + (size_t)col]; }

/** Writes text to a new .yaml file in the test's folder (sstmp.h); returns its path
 *  (malloc'd). A test that cannot write it stops (exit 1). */
static inline char *sst_write_temp(const char *text)
{
	char *path = sst_mkstemp("sstest_", ".yaml");
	FILE *fp = fopen(path, "wb");
	size_t n = strlen(text);
	if (!fp || fwrite(text, 1, n, fp) != n || fclose(fp) != 0) {
		fprintf(stderr, "FAIL: cannot write %s\n", path);
		exit(1);
	}
	return path;
}

/** Loads a scenario, printing diagnostics; NULL on failure. */
static inline ssScenario *sst_load(const char *path, ssRegistry *reg)
{
	ssDiag d;
	ssDiag_Init(&d);
	ssScenario *s = ssLoadScenario(path, reg, &d);
	ssDiag_Print(&d, stderr);
	ssDiag_Free(&d);
	return s;
}

/** Runs s, keeping every output row. Returns 0 when the run succeeded. */
static inline int sst_run(const ssScenario *s, sstRun *r)
{
	memset(r, 0, sizeof *r);
	ssRecorder rec = {.context = r, .header = sst_header, .row = sst_row};
	ssDiag d;
	ssDiag_Init(&d);
	ssRunOptions opt = ssDefaultRunOptions();
	opt.quiet = 1;
	int rc = ssSimulate(s, &opt, &rec, &r->out, &d);
	ssDiag_Print(&d, stderr);
	ssDiag_Free(&d);
	if (rc != 0) return -1;
	if (r->out.status != SS_RUN_OK) fprintf(stderr, "run failed: %s\n", r->out.message);
	return r->out.status == SS_RUN_OK ? 0 : -1;
}

/** Overwrites value idx of parameter `param` of plugin use u (integrator or model). */
static inline int sst_set(ssPluginUse *u, const char *param, int idx, double v)
{
	const ssPluginDescriptor *d = u->plugin->desc;
	for (int i = 0; i < d->paramCount; ++i)
		if (!strcmp(d->params[i].name, param) && idx < u->realCount[i]) {
			u->real[i][idx] = v;
			return 0;
		}
	fprintf(stderr, "no parameter %s[%d] in %s\n", param, idx, d->name);
	sst_failures++;
	return -1;
}

/* ---- driving the tool ------------------------------------------------------------------ */

/** Prints "ok"/"FAIL what"; on a failure also the output that shows why, and counts it. */
static inline void sst_check(int ok, const char *what, const char *output)
{
	printf("%s %s\n", ok ? "ok  " : "FAIL", what);
	if (!ok) {
		printf("---- output:\n%s----\n", output ? output : "");
		sst_failures++;
	}
}

/* The exit status of a pclose()d command: its own, or 128 + the signal that ended it. */
static inline int sst_status(int st)
{
	if (st == -1) return -1;
	return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
}

/** Runs a shell command, its output (stdout and stderr as the command redirects them) into
 *  out (cut at outSize - 1 bytes; out may be NULL); returns its exit status, -1 when it could
 *  not start. The rest of a long output is read and dropped, so the command never dies of a
 *  closed pipe (SIGPIPE) because the buffer was full. */
static inline int sst_sh(const char *cmd, char *out, size_t outSize)
{
	FILE *p = popen(cmd, "r");
	if (!p) return -1;
	size_t n = out ? fread(out, 1, outSize - 1, p) : 0;
	if (out) out[n] = 0;
	char sink[4096];
	while (fread(sink, 1, sizeof sink, p) > 0) {
	}
	return sst_status(pclose(p));
}

/** Runs `stagesep ARGS` (SS_TOOL, no STAGESEP_PLUGIN_PATH) with a wall-clock limit of
 *  seconds; *output gets all it printed (stdout + stderr, a new string). Returns its exit
 *  status, 124 when it had to be killed. */
static inline int sst_runTool(int seconds, const char *args, char **output)
{
	char cmd[2048];
	snprintf(cmd, sizeof cmd, "unset STAGESEP_PLUGIN_PATH; timeout -s KILL %d '%s' %s 2>&1", seconds, SS_TOOL, args);
	FILE *p = popen(cmd, "r");
	if (!p) {
		fprintf(stderr, "popen failed: %s\n", cmd);
		exit(1);
	}
	size_t cap = 1 << 16, n = 0, got;
	char *out = malloc(cap);
	if (!out) exit(1);
	while ((got = fread(out + n, 1, cap - n - 1, p)) > 0) {
		n += got;
		if (n + 1 >= cap) {
			char *bigger = realloc(out, cap *= 2);
			if (!bigger) exit(1);
			out = bigger;
		}
	}
	out[n] = 0;
	*output = out;
	int rc = sst_status(pclose(p));
	return rc == 137 ? 124 : rc; /* timeout -s KILL ends with the killed command's status */
}

/** Writes n bytes to the file name; a test that cannot write its input stops (exit 1). */
static inline void sst_writeBytes(const char *name, const char *bytes, size_t n)
{
	FILE *fp = fopen(name, "wb");
	if (!fp || fwrite(bytes, 1, n, fp) != n || fclose(fp) != 0) {
		fprintf(stderr, "cannot write %s\n", name);
		exit(1);
	}
}

static inline void sst_writeText(const char *name, const char *text) { sst_writeBytes(name, text, strlen(text)); }

#endif
