/*
 * No abort() in library code (issue 11 / the project's error policy): the analyses running
 * out of memory return an error with an "out of memory" diagnostic and leave a result that
 * their Free takes, where they used to abort(). The test links with -Wl,--wrap=calloc (and
 * wraps ssMc_RunAtValues and ssMc_RunText, the per-run functions): the calloc wrapper fails
 * the chosen call outside a run and passes every other one on.
 *
 * ssSens_Compute: each of the budget's own allocations before its first run (2 + P for the
 * parameter list, 1 for the outcome list, 19 for the tables and scratch: counted from
 * sensitivity.c, P parameters) fails in turn; a wrong count shows (the last one would reach
 * the nominal run and not return -2).
 *
 * ssWc_Compute, ssSobol_Run, ssSweep_Run, ssScreen_Compute and the Print functions: every
 * calloc they make outside a run (theirs and their helpers') fails in turn, n = 0, 1, 2, ...
 * until a call completes without reaching the n-th one: each failing call must return the
 * out-of-memory code with the message, or (a helper with a fallback: the scenario loader
 * sorting its warnings) exactly the undisturbed result; the call that completes must give
 * exactly that result too (so no failure was swallowed into a different result).
 * Allocations inside a run are the simulator's (tests/scenario, tests/core); a run failing
 * is counted as a failed run, which the last ssAna_RunPoints check covers.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/anaout.h"
#include "analysis/screen.h"
#include "analysis/sensitivity.h"
#include "analysis/sobol.h"
#include "analysis/sweep.h"
#include "analysis/worstcase.h"
#include "mc/mc.h"
#include "plugin/registry.h"
#include "report/csvtable.h"
#include "sstest.h"

void *__real_calloc(size_t n, size_t size);
void *__wrap_calloc(size_t n, size_t size);
int __real_ssMc_RunAtValues(ssScenario *s, const double *values, ssRunOutcome *out, double *outcomes);
int __wrap_ssMc_RunAtValues(ssScenario *s, const double *values, ssRunOutcome *out, double *outcomes);
void __real_ssMc_RunText(ssRegistry *reg, const char *path, const ssLoadOptions *lopt, const char *text, size_t len,
                         int outcomeCount, int requirementCount, ssMcTextOutcome *result, double *outcomes,
                         double *reqValues);
void __wrap_ssMc_RunText(ssRegistry *reg, const char *path, const ssLoadOptions *lopt, const char *text, size_t len,
                         int outcomeCount, int requirementCount, ssMcTextOutcome *result, double *outcomes,
                         double *reqValues);

/* -1: no failure; n >= 0: the n-th calloc from now outside a run fails (and only that one) */
static long failAt = -1, calls;
static int inRun; /* inside a per-run function: its allocations are neither counted nor failed */

void *__wrap_calloc(size_t n, size_t size)
{
	if (!inRun && failAt >= 0 && calls++ == failAt) {
		errno = ENOMEM;
		return NULL;
	}
	return __real_calloc(n, size);
}

int __wrap_ssMc_RunAtValues(ssScenario *s, const double *values, ssRunOutcome *out, double *outcomes)
{
	++inRun;
	int rc = __real_ssMc_RunAtValues(s, values, out, outcomes);
	--inRun;
	return rc;
}

void __wrap_ssMc_RunText(ssRegistry *reg, const char *path, const ssLoadOptions *lopt, const char *text, size_t len,
                         int outcomeCount, int requirementCount, ssMcTextOutcome *result, double *outcomes,
                         double *reqValues)
{
	++inRun;
	__real_ssMc_RunText(reg, path, lopt, text, len, outcomeCount, requirementCount, result, outcomes, reqValues);
	--inRun;
}

static int saysOutOfMemory(const ssDiag *d)
{
	for (int i = 0; i < d->count; ++i)
		if (d->items[i].message && strstr(d->items[i].message, "out of memory")) return 1;
	return 0;
}

/* Appends v to a result's fingerprint: the bytes of every number, so "the same result"
 * means bit for bit (NaN included). */
typedef struct Print {
	double v[4096];
	int n;
} Print;
static void put(Print *p, double v)
{
	if (p->n < (int)(sizeof p->v / sizeof p->v[0])) p->v[p->n++] = v;
}
static int samePrint(const Print *a, const Print *b)
{
	return a->n == b->n && memcmp(a->v, b->v, (size_t)a->n * sizeof a->v[0]) == 0;
}

/* One analysis call under test: runs it with whatever failAt is set, returns its code,
 * fills *print from a successful result, and *oom when it reported out of memory. */
typedef int (*Attempt)(void *context, Print *print, int *oom);

/* Every allocation outside a run failing in turn (see the top). Returns how many failed. */
static long failEach(const char *name, Attempt attempt, void *context, long limit)
{
	Print want, got;
	int oom = 0;
	memset(&want, 0, sizeof want);
	failAt = -1;
	int rc0 = attempt(context, &want, &oom);
	SST_CHECK(rc0 == 0 && !oom, "%s: the undisturbed call returns %d", name, rc0);
	long n = 0, tolerated = 0;
	for (; n < limit; ++n) {
		memset(&got, 0, sizeof got);
		oom = 0;
		calls = 0;
		failAt = n;
		int rc = attempt(context, &got, &oom);
		int fired = calls > n;
		failAt = -1;
		if (!fired) {
			SST_CHECK(rc == 0 && samePrint(&want, &got),
			          "%s: after the %ld allocations the complete call returns %d and the same result (%d)", name, n,
			          rc, samePrint(&want, &got));
			break;
		}
		if (rc == 0 && samePrint(&want, &got)) {
			/* a helper that has a fallback without the memory (the loader sorts its
			 * warnings by file position when it can): the same result, so no harm */
			++tolerated;
			continue;
		}
		SST_CHECK(rc != 0 && oom, "%s: allocation %ld failing: rc %d, out-of-memory message %s", name, n, rc,
		          oom ? "given" : "missing");
	}
	SST_CHECK(n < limit, "%s: more than %ld allocations (the call never completed)", name, limit);
	printf("ok   %s: each of its %ld allocations outside the runs failed in turn: an out-of-memory error "
	       "(%ld times) or the same result (%ld times: a helper's fallback)\n",
	       name, n, n - tolerated, tolerated);
	return n;
}

/* ---- the analyses ---------------------------------------------------------------------- */

static ssScenario *springs;

static int attemptWorstcase(void *context, Print *print, int *oom)
{
	(void)context;
	ssWcOptions opt;
	ssWc_DefaultOptions(&opt);
	opt.maxRuns = 12; /* a short search: the allocations are the same kinds */
	ssWcResult r;
	ssDiag d;
	ssDiag_Init(&d);
	int rc = ssWc_Compute(springs, &opt, &r, &d);
	*oom = rc == -2 && saysOutOfMemory(&d);
	if (rc == 0) {
		put(print, (double)r.runs);
		for (int q = 0; q < r.requirementCount; ++q) {
			const ssWcRequirement *w = &r.req[q];
			put(print, w->cornerMargin), put(print, w->worstMargin), put(print, w->failSigma);
			put(print, (double)w->verdict), put(print, (double)w->searchRuns);
			for (int p = 0; p < r.paramCount; ++p) put(print, w->worstT[p]);
		}
		FILE *null = fopen("/dev/null", "w");
		if (null) {
			/* the table's allocation too: it fails as an error, not a crash */
			if (ssWc_Print(springs, &r, "oom.worstcase", null) != 0) {
				*oom = 1;
				rc = -2;
			}
			fclose(null);
		}
	}
	ssWc_Free(&r);
	ssDiag_Free(&d);
	return rc;
}

static int attemptSobol(void *context, Print *print, int *oom)
{
	(void)context;
	ssSobolResult r;
	ssDiag d;
	ssDiag_Init(&d);
	ssSobolOptions opt;
	ssSobol_DefaultOptions(&opt);
	opt.base = 8;
	opt.seed = 3;
	opt.bootstrap = 20;
	int rc = ssSobol_Run(springs, &opt, NULL, 0, &r, &d);
	*oom = rc == -2 && saysOutOfMemory(&d);
	if (rc == 0) {
		put(print, (double)r.runs);
		for (int o = 0; o < r.outcomeCount; ++o) {
			put(print, r.variance[o]), put(print, (double)r.rowsUsed[o]);
			for (int p = 0; p < r.paramCount; ++p) {
				const ssSobolIndex *x = &r.index[(size_t)o * r.paramCount + p];
				put(print, x->s1), put(print, x->st), put(print, x->s1Lo), put(print, x->stHi);
			}
		}
		FILE *null = fopen("/dev/null", "w");
		if (null) {
			if (ssSobol_Print(springs, &r, null) != 0) {
				*oom = 1;
				rc = -2;
			}
			fclose(null);
		}
	}
	ssSobol_Free(&r);
	ssDiag_Free(&d);
	return rc;
}

typedef struct SweepCase {
	ssRegistry *reg;
	const char *path;
	char *text;
	size_t len;
	ssSweepAxis axis;
} SweepCase;

static int attemptSweep(void *context, Print *print, int *oom)
{
	SweepCase *c = context;
	ssLoadOptions lopt = ssDefaultLoadOptions();
	ssSweepResult r;
	ssDiag d;
	ssDiag_Init(&d);
	ssSweepAxis axis = c->axis;
	int rc = ssSweep_Run(c->path, c->text, c->len, c->reg, &lopt, &axis, 1, &r, &d);
	/* the first point loads inside ssSweep_Run: the loader's own out-of-memory is bad input
	 * to it (-1), with the same message */
	*oom = rc < 0 && saysOutOfMemory(&d);
	if (rc == 0) {
		put(print, (double)r.points), put(print, (double)r.failedPoints);
		for (long i = 0; i < r.points * r.outcomeCount; ++i) put(print, r.outcomes[i]);
		for (long i = 0; i < r.points * r.requirementCount; ++i) put(print, r.reqValues[i]);
	}
	ssSweep_Free(&r);
	ssDiag_Free(&d);
	return rc;
}

static int attemptScreen(void *context, Print *print, int *oom)
{
	const ssCsvTable *t = context;
	ssScreenResult r;
	char why[256] = "";
	int rc = ssScreen_Compute(t, NULL, 0, &r, why, sizeof why);
	*oom = rc == -2 && strstr(why, "out of memory") != NULL;
	if (rc == 0) {
		for (int o = 0; o < r.outcomeCount; ++o) {
			put(print, r.outcomes[o].r2);
			for (int i = 0; i < r.inputCount; ++i) put(print, r.outcomes[o].srrc[i]), put(print, r.outcomes[o].prcc[i]);
		}
		for (int q = 0; q < r.requirementCount; ++q) {
			put(print, (double)r.requirements[q].nodeCount);
			for (int i = 0; i < r.inputCount; ++i) put(print, r.requirements[q].auc[i]);
		}
		FILE *null = fopen("/dev/null", "w");
		if (null) {
			if (ssScreen_Print(t, &r, null) != 0) {
				*oom = 1;
				rc = -2;
			}
			fclose(null);
		}
	}
	ssScreen_Free(&r);
	return rc;
}

/* the analytic spring case of test_worstcase (two rigid bodies, three springs on the CG
 * line), with a limit between the nominal distance (3.231 m) and the corner's (3.213 m), so
 * the worst case fails and the bisection runs too */
static const char *springText =
    "name: oom_springs\n"
    "time: {end: 0.4 s, output_step: 20 ms}\n"
    "bodies:\n"
    "  - name: lower\n"
    "    mass: {nominal: 2000 kg, tol: 200 kg}\n"
    "    inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2}\n"
    "    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
    "  - name: upper\n"
    "    mass: {nominal: 500 kg, tol: 50 kg}\n"
    "    inertia: {Ix: 50 kg m^2, Iy: 200 kg m^2, Iz: 200 kg m^2}\n"
    "    initial: {position: [3 m, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
    "relative: [lower, upper]\n"
    "mechanisms:\n"
    "  - plugin: spring\n"
    "    name: springs\n"
    "    count: 3\n"
    "    body_a: lower\n"
    "    body_b: upper\n"
    "    stiffness: {nominal: 22500 N/m, tol: 5 %}\n"
    "    stroke: 0.05 m\n"
    "    radius: 0 m\n"
    "    x_a: 2.5 m\n"
    "    x_b: -0.5 m\n"
    "requirements:\n"
    "  - {name: distance, min_distance: 3.22 m, at: 0.4 s}\n";

int main(void)
{
	ssRegistry *reg = ssCreateRegistry(0);
	ssRegistry_AddFolder(reg, SS_PLUGIN_DIR);
	ssScenario *s = sst_load(SS_SOURCE_DIR "/examples/paper_spring.yaml", reg);
	if (!s) return 1;
	ssAna_SetJobs(1); /* in this process: nothing is forked */
	ssSensParam *params = NULL;
	int P = ssSens_Params(s, &params);
	ssSens_FreeParams(params, P);
	SST_CHECK(P > 0, "paper_spring has dispersed parameters (%d)", P);
	long own = 2 + P + 1 + 19, refused = 0;
	for (long n = 0; n < own; ++n) {
		ssSensResult r;
		ssDiag d;
		ssDiag_Init(&d);
		calls = 0;
		failAt = n;
		int rc = ssSens_Compute(s, NULL, 0, 0.1, &r, &d);
		failAt = -1;
		int said = d.count > 0 && strstr(d.items[0].message, "out of memory") != NULL;
		if (rc == -2 && said) ++refused;
		else
			SST_CHECK(0, "allocation %ld failing: rc %d (want -2), message '%s'", n, rc,
			          d.count ? d.items[0].message : "(none)");
		ssSens_Free(&r);
		ssDiag_Free(&d);
	}
	printf("ok   each of the budget's %ld allocations before its first run failed in turn: %ld times -2\n", own,
	       refused);
	/* ssAna_RunPoints without memory for the outcomes: -1 (not a count of failed runs, so
	 * no analysis goes on with runs never made), every point marked failed, the reason */
	{
		int nd = s->dispersionCount, no = ssMc_OutcomeCount(s), nr = s->requirementCount;
		double *values = calloc((size_t)nd * 3 + 1, sizeof *values);
		double *outcomes = calloc((size_t)no * 3 + 1, sizeof *outcomes);
		double *reqs = calloc((size_t)nr * 3 + 1, sizeof *reqs);
		int failed[3] = {0, 0, 0};
		char message[128];
		if (values && outcomes && reqs) {
			for (int i = 0; i < 3; ++i)
				for (int k = 0; k < nd; ++k) values[(size_t)i * nd + k] = s->dispersions[k].nominal;
			calls = 0;
			failAt = 0;
			long bad = ssAna_RunPoints(s, 3, values, outcomes, reqs, failed, message, sizeof message, 1);
			failAt = -1;
			SST_CHECK(bad == -1 && failed[0] && failed[2] && strstr(message, "out of memory"),
			          "RunPoints out of memory: %ld failed, '%s'", bad, message);
		}
		free(values), free(outcomes), free(reqs);
	}
	ssScenario_Destroy(s);

	/* worstcase, Sobol', sweep and screen on the analytic springs */
	sst_writeText("oom_springs.yaml", springText);
	springs = sst_load("oom_springs.yaml", reg);
	SST_CHECK(springs != NULL, "the spring scenario loads");
	if (springs) {
		failEach("ssWc_Compute + ssWc_Print", attemptWorstcase, NULL, 400);
		failEach("ssSobol_Run + ssSobol_Print", attemptSobol, NULL, 200);
		SweepCase sc = {reg, "oom_springs.yaml", (char *)springText, strlen(springText), {0}};
		sc.axis.path = "mechanisms.springs.stiffness";
		sc.axis.from = 20000;
		sc.axis.to = 25000;
		sc.axis.steps = 3;
		ssDiag d;
		ssDiag_Init(&d);
		int resolved = ssSweep_Resolve(sc.text, sc.len, sc.path, &sc.axis, &d);
		ssDiag_Print(&d, stderr);
		ssDiag_Free(&d);
		SST_CHECK(resolved == 0, "the sweep's path resolves");
		/* the loader's allocations of every point's text are inside the run wrapper; those of
		 * the first point are not (ssSweep_Run loads it itself): many, hence the limit */
		if (resolved == 0) failEach("ssSweep_Run", attemptSweep, &sc, 20000);
		ssScenario_Destroy(springs);
	}
	/* a made-up campaign: y = x1 + x2 / 2, failing when x1 > 0.8 (test_screen's first case) */
	FILE *csv = fopen("oom_runs.csv", "w");
	if (csv) {
		fprintf(csv, "index,status,a.x1,a.x2,a.x3,value.r[m],req.r,message\n");
		for (int i = 0; i < 60; ++i) {
			double x1 = fmod(0.618034 * i, 1.0), x2 = fmod(0.414214 * i + 0.1, 1.0), x3 = fmod(0.732051 * i + 0.2, 1.0);
			fprintf(csv, "%d,ok,%.17g,%.17g,%.17g,%.17g,%s,\n", i, x1, x2, x3, x1 + 0.5 * x2, x1 > 0.8 ? "fail" : "pass");
		}
		fclose(csv);
	}
	ssCsvTable t;
	char why[256];
	memset(&t, 0, sizeof t);
	SST_CHECK(ssCsv_Read("oom_runs.csv", &t, why, sizeof why) == 0, "the made-up campaign reads: %s", why);
	if (t.rows > 0) failEach("ssScreen_Compute + ssScreen_Print", attemptScreen, &t, 400);
	ssCsv_Free(&t);
	ssRegistry_Destroy(reg);
	printf("%s\n", sst_failures ? "FAILED" : "all ok");
	return sst_failures ? 1 : 0;
}
