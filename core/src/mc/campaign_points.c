/*
 * ssMc_RunPoints: the scenario run at given points (sets of dispersion values), over this
 * process's worker processes and, under mpirun, the other ranks: the distribution the
 * campaign uses, for the analysis campaigns (sensitivity, worst case, sweeps, Sobol'
 * designs, rare-event levels). A point's result is what ssMc_RunAtValues gives for it in
 * this process, bit for bit (the same function runs in the worker), so it never depends on
 * where it ran.
 *
 * Task: input = dispersionCount doubles; result = the ssRunOutcome bytes followed by
 * ssMc_OutcomeCount doubles (every rank runs the same build: the struct travels as it is).
 *
 * ssMc_RunTexts: the same distribution for variants of the scenario's text (sweeps). Task:
 * input = the text; result = ssMcTextOutcome, outcomeCount then requirementCount doubles.
 */
#include "mc/campaign.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct PointKind {
	int isText; /* 0 (see TextKind) */
	const ssScenario *s;
	int D, O;
} PointKind;

static int runPoint(void *context, int64_t task, const unsigned char *in, size_t inLen, unsigned char **out,
                    size_t *outLen)
{
	(void)task;
	PointKind *pk = context;
	size_t len = sizeof(ssRunOutcome) + (size_t)pk->O * sizeof(double);
	unsigned char *msg = calloc(1, len);
	double *values = malloc(((size_t)pk->D + 1) * sizeof *values);
	if (!msg || !values) {
		free(msg);
		free(values);
		return -1;
	}
	ssRunOutcome run;
	double *outcomes = malloc(((size_t)pk->O + 1) * sizeof *outcomes);
	if (!outcomes) {
		free(msg);
		free(values);
		return -1;
	}
	if (inLen != (size_t)pk->D * sizeof(double)) {
		memset(&run, 0, sizeof run);
		run.status = SS_RUN_FAILED;
		snprintf(run.message, sizeof run.message, "a point of %zu bytes, not %d values", inLen, pk->D);
		for (int k = 0; k < pk->O; ++k) outcomes[k] = NAN;
	} else {
		if (inLen) memcpy(values, in, inLen);
		ssMc_RunAtValues(pk->s, values, &run, outcomes);
	}
	memcpy(msg, &run, sizeof run);
	if (pk->O) memcpy(msg + sizeof run, outcomes, (size_t)pk->O * sizeof(double));
	free(values);
	free(outcomes);
	*out = msg;
	*outLen = len;
	return 0;
}

/* What stands for a result its worker never sent (both kinds of task): the result's header,
 * filled in by the caller as failed, then `values` NaN. NULL when memory ran out. */
static unsigned char *packFailed(const void *header, size_t headerSize, int values, size_t *outLen)
{
	size_t len = headerSize + (size_t)values * sizeof(double);
	unsigned char *msg = calloc(1, len);
	if (!msg) return NULL;
	memcpy(msg, header, headerSize);
	for (int k = 0; k < values; ++k) {
		double nan = NAN;
		memcpy(msg + headerSize + (size_t)k * sizeof nan, &nan, sizeof nan);
	}
	*outLen = len;
	return msg;
}

static unsigned char *failedPoint(void *context, int64_t task, const unsigned char *in, size_t inLen,
                                  const char *why, size_t *outLen)
{
	(void)task;
	(void)in;
	(void)inLen;
	PointKind *pk = context;
	ssRunOutcome run;
	memset(&run, 0, sizeof run);
	run.status = SS_RUN_FAILED;
	snprintf(run.message, sizeof run.message, "%s", why);
	return packFailed(&run, sizeof run, pk->O, outLen);
}

int ssMc_PointTaskKind(const ssScenario *s, ssMcTaskKind *kind)
{
	PointKind *pk = calloc(1, sizeof *pk);
	if (!pk) return -1;
	pk->s = s;
	pk->D = s->dispersionCount;
	pk->O = ssMc_OutcomeCount(s);
	kind->context = pk;
	kind->run = runPoint;
	kind->failed = failedPoint;
	kind->inWorker = NULL;
	return 0;
}

/* ---- scenario texts ------------------------------------------------------------------ */

typedef struct TextKind {
	int isText; /* first member of both kinds' contexts: ssMc_PointTaskKindFree tells them apart */
	ssRegistry *reg;
	char *path;
	ssLoadOptions lopt;
	int O, R;
} TextKind;

void ssMc_RunText(ssRegistry *reg, const char *path, const ssLoadOptions *lopt, const char *text, size_t len,
                  int outcomeCount, int requirementCount, ssMcTextOutcome *result, double *outcomes,
                  double *reqValues)
{
	memset(result, 0, sizeof *result);
	for (int k = 0; k < outcomeCount; ++k) outcomes[k] = NAN;
	for (int r = 0; reqValues && r < requirementCount; ++r) reqValues[r] = NAN;
	ssDiag d;
	ssDiag_Init(&d);
	ssScenario *s = ssLoadScenarioText(text, len, path, reg, lopt, &d);
	if (!s) {
		result->state = 2;
		snprintf(result->message, sizeof result->message, "the scenario does not load with this value");
		for (int k = 0; k < d.count; ++k)
			if (d.items[k].level == SS_DIAG_ERROR) {
				snprintf(result->message, sizeof result->message, "does not load: %s%s%s",
				         d.items[k].path ? d.items[k].path : "", d.items[k].path ? ": " : "", d.items[k].message);
				break;
			}
		ssDiag_Free(&d);
		return;
	}
	ssDiag_Free(&d);
	if (ssMc_OutcomeCount(s) != outcomeCount || s->requirementCount != requirementCount) {
		result->state = 3;
		snprintf(result->message, sizeof result->message,
		         "the value changes the outcome columns (bodies, geometry, requirements)");
		ssScenario_Destroy(s);
		return;
	}
	double *nominal = calloc((size_t)s->dispersionCount + 1, sizeof *nominal);
	ssRunOutcome *run = calloc(1, sizeof *run);
	if (!nominal || !run) {
		result->state = 1;
		snprintf(result->message, sizeof result->message, "out of memory");
	} else {
		for (int k = 0; k < s->dispersionCount; ++k) nominal[k] = s->dispersions[k].nominal;
		ssMc_RunAtValues(s, nominal, run, outcomes);
		if (run->status != SS_RUN_OK) {
			result->state = 1;
			snprintf(result->message, sizeof result->message, "%.*s", (int)strnlen(run->message, sizeof run->message),
			         run->message);
		}
		for (int r = 0; reqValues && r < requirementCount; ++r)
			reqValues[r] = result->state ? NAN : ssMc_RequirementValue(&s->requirements[r], run, r);
	}
	free(nominal);
	free(run);
	ssScenario_Destroy(s);
}

static int runTextTask(void *context, int64_t task, const unsigned char *in, size_t inLen, unsigned char **out,
                       size_t *outLen)
{
	(void)task;
	TextKind *tk = context;
	size_t len = sizeof(ssMcTextOutcome) + (size_t)(tk->O + tk->R) * sizeof(double);
	unsigned char *msg = calloc(1, len);
	double *values = malloc((size_t)(tk->O + tk->R + 1) * sizeof *values);
	char *text = malloc(inLen + 1);
	if (!msg || !values || !text) {
		free(msg);
		free(values);
		free(text);
		return -1;
	}
	memcpy(text, in, inLen);
	text[inLen] = 0;
	ssMcTextOutcome result;
	ssMc_RunText(tk->reg, tk->path, &tk->lopt, text, inLen, tk->O, tk->R, &result, values, values + tk->O);
	memcpy(msg, &result, sizeof result);
	memcpy(msg + sizeof result, values, (size_t)(tk->O + tk->R) * sizeof(double));
	free(values);
	free(text);
	*out = msg;
	*outLen = len;
	return 0;
}

static unsigned char *failedTextTask(void *context, int64_t task, const unsigned char *in, size_t inLen,
                                     const char *why, size_t *outLen)
{
	(void)task;
	(void)in;
	(void)inLen;
	TextKind *tk = context;
	ssMcTextOutcome result;
	memset(&result, 0, sizeof result);
	result.state = 1;
	snprintf(result.message, sizeof result.message, "%s", why);
	return packFailed(&result, sizeof result, tk->O + tk->R, outLen);
}

int ssMc_TextTaskKind(ssRegistry *reg, const char *path, const ssLoadOptions *lopt, int outcomes,
                      int requirements, ssMcTaskKind *kind)
{
	TextKind *tk = calloc(1, sizeof *tk);
	if (!tk) return -1;
	tk->isText = 1;
	tk->reg = reg;
	tk->path = strdup(path);
	tk->lopt = lopt ? *lopt : ssDefaultLoadOptions();
	tk->O = outcomes;
	tk->R = requirements;
	if (!tk->path) {
		free(tk);
		return -1;
	}
	kind->context = tk;
	kind->run = runTextTask;
	kind->failed = failedTextTask;
	kind->inWorker = NULL;
	return 0;
}

void ssMc_PointTaskKindFree(ssMcTaskKind *kind)
{
	if (kind->context && ((const TextKind *)kind->context)->isText) free(((TextKind *)kind->context)->path);
	free(kind->context);
	kind->context = NULL;
}

/* The caller's arrays, filled as results come in (in any order: each has its place). */
typedef struct Collect {
	const PointKind *pk;
	long count;
	long received, failed;
	uint8_t *have;
	ssRunOutcome *runs;
	double *outcomes;
} Collect;

static int collect(void *context, int64_t task, const unsigned char *out, size_t outLen)
{
	Collect *c = context;
	if (task < 0 || task >= c->count || c->have[task]) return 0;
	ssRunOutcome run;
	size_t want = sizeof run + (size_t)c->pk->O * sizeof(double);
	if (outLen != want) {
		memset(&run, 0, sizeof run);
		run.status = SS_RUN_FAILED;
		snprintf(run.message, sizeof run.message, "worker sent an incomplete result");
		for (int k = 0; k < c->pk->O; ++k) c->outcomes[task * c->pk->O + k] = NAN;
	} else {
		memcpy(&run, out, sizeof run);
		if (c->pk->O) memcpy(&c->outcomes[task * c->pk->O], out + sizeof run, (size_t)c->pk->O * sizeof(double));
	}
	if (c->runs) c->runs[task] = run;
	c->have[task] = 1;
	c->received++;
	if (run.status != SS_RUN_OK) c->failed++;
	return 0;
}

void ssMc_DefaultPointsOptions(ssMcPointsOptions *opt)
{
	memset(opt, 0, sizeof *opt);
	opt->jobs = 0;
	opt->runTimeout = 0.0;
}

/* Task i's input: *len bytes; *owned set when the caller must free the returned bytes. */
typedef const void *(*TaskInput)(void *context, long i, size_t *len, int *owned);

/* Hands tasks 0..count-1 to this process's workers and the serving ranks (b: what they need
 * to compute them) until *received reaches count (done() counts them). 0, or -1 (diag). */
static int distribute(const ssScenario *s, const ssMcTaskKind *kind, const ssMcRanksBegin *b, long count,
                      TaskInput input, void *inputContext, ssMcPoolDone done, void *doneContext,
                      const long *received, const ssMcPointsOptions *opt, ssDiag *diag)
{
	int rc = -1;
	ssMcPool *pool = NULL;
	long cores = sysconf(_SC_NPROCESSORS_ONLN);
	int J = opt->jobs > 0 ? opt->jobs : (cores > 0 ? (int)cores : 1);
	if (J > 256) J = 256;
	int refused = 0;
	ssMcRanks *ranks = ssMcRanks_Begin(b, s, done, doneContext, &refused, diag);
	if (refused) return -1;
	int local = J;
	if (ranks) local = opt->rootJobs > 0 ? opt->rootJobs : opt->rootJobs < 0 ? 0 : J;
	if (local > count) local = (int)count;
	if (local > 0) {
		/* the geometry's shapes built before the workers are forked: they inherit them (STL
		 * meshes read once per campaign); a failure is left to the runs, which report it */
		if (s) (void)ssSimulate_Prepare(s, NULL);
		pool = ssMcPool_Create(local, opt->runTimeout, kind, done, doneContext);
		if (!pool) {
			ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory");
			goto out;
		}
	}
	if (!pool && !ranks) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "no worker processes to run the points on");
		goto out;
	}
	long dispatch = 0;
	while (*received < count) {
		while (dispatch < count) {
			int toPool = pool && ssMcPool_Idle(pool) > 0;
			if (!toPool && !(ranks && ssMcRanks_Idle(ranks) > 0)) break;
			size_t inLen = 0;
			int owned = 0;
			const void *in = input(inputContext, dispatch, &inLen, &owned);
			if (!in) {
				ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory");
				goto out;
			}
			int r = toPool ? ssMcPool_Start(pool, dispatch, in, inLen) : ssMcRanks_Start(ranks, dispatch, in, inLen);
			int err = errno;
			if (owned) free((void *)in);
			if (r != 0) {
				ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "cannot start a worker process: %s", strerror(err));
				goto out;
			}
			dispatch++;
		}
		int busy = pool ? ssMcPool_Busy(pool) : 0;
		if (ranks && ssMcRanks_Wait(ranks, busy ? 0.0 : 0.25) != 0) {
			ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s",
			           ssMcInterruptSignal ? "interrupted" : "the MPI ranks stopped answering");
			goto out;
		}
		if (busy && ssMcPool_Wait(pool, ranks ? 0.001 : 0.25) < 0) {
			ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "waiting for the workers: %s", strerror(errno));
			goto out;
		}
	}
	rc = 0;
out:
	ssMcPool_Destroy(pool);
	ssMcRanks_End(ranks);
	return rc;
}

typedef struct PointInput {
	const double *values;
	int D;
} PointInput;

static const void *pointInput(void *context, long i, size_t *len, int *owned)
{
	const PointInput *pi = context;
	*len = (size_t)pi->D * sizeof(double);
	*owned = 0;
	return pi->D ? (const void *)(pi->values + i * pi->D) : (const void *)"";
}

long ssMc_RunPoints(const ssScenario *s, const double *values, long count, const ssMcPointsOptions *opt,
                    ssRunOutcome *runs, double *outcomes, ssDiag *diag)
{
	if (count <= 0) return 0;
	ssMcPointsOptions defaults;
	if (!opt) {
		ssMc_DefaultPointsOptions(&defaults);
		opt = &defaults;
	}
	ssMcTaskKind kind;
	if (ssMc_PointTaskKind(s, &kind) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory");
		return -1;
	}
	const PointKind *pk = kind.context;
	Collect col = {pk, count, 0, 0, calloc((size_t)count, 1), runs, outcomes};
	long rc = -1;
	if (!col.have) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory");
		goto out;
	}
	ssMcRanksBegin b;
	memset(&b, 0, sizeof b);
	b.type = SS_MC_TASK_POINT;
	b.jobs = opt->jobs;
	b.dispersions = pk->D;
	b.runTimeout = opt->runTimeout;
	memcpy(b.hash, s->hash, sizeof b.hash);
	PointInput pi = {values, pk->D};
	if (distribute(s, &kind, &b, count, pointInput, &pi, collect, &col, &col.received, opt, diag) == 0)
		rc = col.failed;
out:
	free(col.have);
	ssMc_PointTaskKindFree(&kind);
	return rc;
}

/* ---- ssMc_RunTexts -------------------------------------------------------------------- */

typedef struct TextCollect {
	long count, received, failed;
	int O, R;
	uint8_t *have;
	ssMcTextOutcome *results;
	double *outcomes, *reqValues;
} TextCollect;

static int collectText(void *context, int64_t task, const unsigned char *out, size_t outLen)
{
	TextCollect *c = context;
	if (task < 0 || task >= c->count || c->have[task]) return 0;
	ssMcTextOutcome *res = &c->results[task];
	double *o = c->outcomes + task * c->O;
	size_t want = sizeof *res + (size_t)(c->O + c->R) * sizeof(double);
	if (outLen != want) {
		memset(res, 0, sizeof *res);
		res->state = 1;
		snprintf(res->message, sizeof res->message, "worker sent an incomplete result");
		for (int k = 0; k < c->O; ++k) o[k] = NAN;
		for (int r = 0; c->reqValues && r < c->R; ++r) c->reqValues[task * c->R + r] = NAN;
	} else {
		memcpy(res, out, sizeof *res);
		res->message[sizeof res->message - 1] = 0;
		if (c->O) memcpy(o, out + sizeof *res, (size_t)c->O * sizeof(double));
		if (c->reqValues && c->R)
			memcpy(c->reqValues + task * c->R, out + sizeof *res + (size_t)c->O * sizeof(double),
			       (size_t)c->R * sizeof(double));
	}
	c->have[task] = 1;
	c->received++;
	if (res->state != 0) c->failed++;
	return 0;
}

typedef struct TextInput {
	ssMcTextMaker make;
	void *context;
} TextInput;

static const void *textInput(void *context, long i, size_t *len, int *owned)
{
	const TextInput *ti = context;
	*owned = 1;
	return ti->make(ti->context, i, len);
}

long ssMc_RunTexts(const ssScenario *base, const ssLoadOptions *lopt, ssRegistry *reg, long count,
                   ssMcTextMaker text, void *context, int outcomeCount, int requirementCount,
                   const ssMcPointsOptions *opt, ssMcTextOutcome *results, double *outcomes,
                   double *reqValues, ssDiag *diag)
{
	if (count <= 0) return 0;
	ssMcPointsOptions defaults;
	if (!opt) {
		ssMc_DefaultPointsOptions(&defaults);
		opt = &defaults;
	}
	ssLoadOptions lo = lopt ? *lopt : ssDefaultLoadOptions();
	ssMcTaskKind kind;
	if (ssMc_TextTaskKind(reg, base->path, &lo, outcomeCount, requirementCount, &kind) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory");
		return -1;
	}
	TextCollect col = {count, 0, 0, outcomeCount, requirementCount, calloc((size_t)count, 1), results, outcomes,
	                   reqValues};
	long rc = -1;
	if (!col.have) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory");
		goto out;
	}
	ssMcRanksBegin b;
	memset(&b, 0, sizeof b);
	b.type = SS_MC_TASK_TEXT;
	b.jobs = opt->jobs;
	b.dispersions = base->dispersionCount;
	b.runTimeout = opt->runTimeout;
	b.outcomes = outcomeCount;
	b.requirements = requirementCount;
	b.strictUnits = lo.strictUnits;
	b.maxHistoryBytes = lo.maxHistoryBytes;
	memcpy(b.hash, base->hash, sizeof b.hash);
	TextInput ti = {text, context};
	if (distribute(base, &kind, &b, count, textInput, &ti, collectText, &col, &col.received, opt, diag) == 0)
		rc = col.failed;
out:
	free(col.have);
	ssMc_PointTaskKindFree(&kind);
	return rc;
}
