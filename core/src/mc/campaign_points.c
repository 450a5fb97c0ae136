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
 */
#include "mc/campaign.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct PointKind {
	ssScenario *s;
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

static unsigned char *failedPoint(void *context, int64_t task, const unsigned char *in, size_t inLen,
                                  const char *why, size_t *outLen)
{
	(void)task;
	(void)in;
	(void)inLen;
	PointKind *pk = context;
	size_t len = sizeof(ssRunOutcome) + (size_t)pk->O * sizeof(double);
	unsigned char *msg = calloc(1, len);
	if (!msg) return NULL;
	ssRunOutcome run;
	memset(&run, 0, sizeof run);
	run.status = SS_RUN_FAILED;
	snprintf(run.message, sizeof run.message, "%s", why);
	memcpy(msg, &run, sizeof run);
	for (int k = 0; k < pk->O; ++k) {
		double nan = NAN;
		memcpy(msg + sizeof run + (size_t)k * sizeof nan, &nan, sizeof nan);
	}
	*outLen = len;
	return msg;
}

int ssMc_PointTaskKind(ssScenario *s, ssMcTaskKind *kind)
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

void ssMc_PointTaskKindFree(ssMcTaskKind *kind)
{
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

long ssMc_RunPoints(ssScenario *s, const double *values, long count, const ssMcPointsOptions *opt,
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
	ssMcPool *pool = NULL;
	ssMcRanks *ranks = NULL;
	if (!col.have) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory");
		goto out;
	}
	long cores = sysconf(_SC_NPROCESSORS_ONLN);
	int J = opt->jobs > 0 ? opt->jobs : (cores > 0 ? (int)cores : 1);
	if (J > 256) J = 256;
	ssMcRanksBegin b;
	memset(&b, 0, sizeof b);
	b.type = SS_MC_TASK_POINT;
	b.jobs = opt->jobs;
	b.dispersions = pk->D;
	b.runTimeout = opt->runTimeout;
	memcpy(b.hash, s->hash, sizeof b.hash);
	int refused = 0;
	ranks = ssMcRanks_Begin(&b, s, collect, &col, &refused, diag);
	if (refused) goto out;
	int local = J;
	if (ranks) local = opt->rootJobs > 0 ? opt->rootJobs : opt->rootJobs < 0 ? 0 : J;
	if (local > count) local = (int)count;
	if (local > 0) {
		pool = ssMcPool_Create(local, opt->runTimeout, &kind, collect, &col);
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
	size_t inLen = (size_t)pk->D * sizeof(double);
	while (col.received < count) {
		while (dispatch < count) {
			const double *in = values + dispatch * pk->D;
			int r;
			if (pool && ssMcPool_Idle(pool) > 0)
				r = ssMcPool_Start(pool, dispatch, in, inLen);
			else if (ranks && ssMcRanks_Idle(ranks) > 0)
				r = ssMcRanks_Start(ranks, dispatch, in, inLen);
			else
				break;
			if (r != 0) {
				ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "cannot start a worker process: %s", strerror(errno));
				goto out;
			}
			dispatch++;
		}
		int busy = pool ? ssMcPool_Busy(pool) : 0;
		if (ranks && ssMcRanks_Wait(ranks, busy ? 0.0 : 0.25) != 0) goto out;
		if (busy && ssMcPool_Wait(pool, ranks ? 0.001 : 0.25) < 0) {
			ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "waiting for the workers: %s", strerror(errno));
			goto out;
		}
	}
	rc = col.failed;
out:
	ssMcPool_Destroy(pool);
	ssMcRanks_End(ranks);
	free(col.have);
	ssMc_PointTaskKindFree(&kind);
	return rc;
}
