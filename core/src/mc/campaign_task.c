/*
 * One campaign run as a task of the worker pool or of a serving MPI rank: the worker applies
 * run i's sample to its copy of the scenario, simulates, and returns the runs.csv row and
 * the envelope samples (MsgHead + row + T * K doubles); the driver turns a result, or the
 * failure that stands for one, into the pending row of index i. Every process that runs a
 * task builds the same bytes from (scenario, seed, N, sampling, i) alone, which is why
 * results never depend on where a run ran.
 */
#include "mc/campaign.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The row of a run that did not finish, with its drawn values (NaN if undrawable). */
static char *failedRow(Campaign *c, long index, const char *why)
{
	double *vals = malloc((size_t)(c->s->dispersionCount + 1) * sizeof *vals);
	if (!vals) return NULL;
	ssDiag tmp;
	ssDiag_Init(&tmp);
	if (ssMc_Draw(c->s, c->opt->seed, index, c->N, c->opt->sampling, vals, &tmp) != 0)
		for (int k = 0; k < c->s->dispersionCount; ++k) vals[k] = NAN;
	ssDiag_Free(&tmp);
	char *row = ssMc_FormatRow(c->s, index, vals, NULL, NULL, why);
	free(vals);
	return row;
}

static unsigned char *pack(long index, int ok, const char *row, const double *env, size_t envCount,
                           size_t *len)
{
	MsgHead h;
	memset(&h, 0, sizeof h);
	h.magic = MSG_MAGIC;
	h.index = index;
	h.ok = ok;
	h.rowLen = (int32_t)strlen(row);
	h.envCount = (int64_t)envCount;
	*len = sizeof h + (size_t)h.rowLen + envCount * sizeof(double);
	unsigned char *msg = malloc(*len);
	if (!msg) return NULL;
	memcpy(msg, &h, sizeof h);
	memcpy(msg + sizeof h, row, (size_t)h.rowLen);
	if (envCount) memcpy(msg + sizeof h + (size_t)h.rowLen, env, envCount * sizeof(double));
	return msg;
}

static int runTask(void *context, int64_t index, const unsigned char *in, size_t inLen, unsigned char **out,
                   size_t *outLen)
{
	(void)in;
	(void)inLen;
	Campaign *c = context;
	Envelope *e = &c->env;
	size_t n = (size_t)e->T * (size_t)e->K;
	EnvRec er;
	er.e = e;
	er.map = malloc((size_t)e->K * sizeof *er.map);
	er.data = malloc((n ? n : 1) * sizeof *er.data);
	er.seen = calloc((size_t)e->T, 1);
	int rcOut = -1;
	if (!er.map || !er.data || !er.seen) goto done;
	er.timeCol = -1;
	er.lastK = -1;
	er.lastOff = HUGE_VAL;
	for (size_t i = 0; i < n; ++i) er.data[i] = NAN;
	/* the envelope needs no plugin channels nor attitude angles, and its clearance to
	 * SS_SAMPLE_CLEARANCE_TOLERANCE */
	ssRecorder rec = {&er, ssMcEnvelope_Header, ssMcEnvelope_Row, 1, SS_SAMPLE_CLEARANCE_TOLERANCE, 1};
	ssRunOutcome out1;
	char *row = NULL;
	ssDiag d;
	ssDiag_Init(&d);
	int rc = ssMc_RunOneSampled(c->s, c->opt->seed, (long)index, c->N, c->opt->sampling, &rec, e->dt, &out1, &row,
	                            &d);
	if (rc != 0 || !row) {
		char msg[512];
		snprintf(msg, sizeof msg, "%s", d.count > 0 && d.items[0].message ? d.items[0].message : "run could not start");
		free(row);
		row = failedRow(c, (long)index, msg);
		out1.status = SS_RUN_FAILED;
	}
	ssDiag_Free(&d);
	if (row) {
		int ok = out1.status == SS_RUN_OK;
		*out = pack((long)index, ok, row, er.data, ok ? n : 0, outLen);
		rcOut = *out ? 0 : -1;
	}
	free(row);
done:
	free(er.map);
	free(er.data);
	free(er.seen);
	return rcOut;
}

static unsigned char *failedTask(void *context, int64_t index, const unsigned char *in, size_t inLen,
                                 const char *why, size_t *outLen)
{
	(void)in;
	(void)inLen;
	Campaign *c = context;
	char *row = failedRow(c, (long)index, why);
	if (!row) return NULL;
	unsigned char *msg = pack((long)index, 0, row, NULL, 0, outLen);
	free(row);
	return msg;
}

static void closeDriverFiles(void *context)
{
	Campaign *c = context;
	if (c->runsFd >= 0) close(c->runsFd);
}

void ssMcCampaign_TaskKind(Campaign *c, ssMcTaskKind *kind)
{
	kind->context = c;
	kind->run = runTask;
	kind->failed = failedTask;
	kind->inWorker = closeDriverFiles;
}

int ssMcCampaign_Accept(void *campaign, int64_t index, const unsigned char *msg, size_t len)
{
	Campaign *c = campaign;
	if (index < c->next || index >= c->dispatch) return 0; /* not asked for (a stale result) */
	Pending *p = &c->pend[index % c->W];
	if (p->filled) return 0;
	memset(p, 0, sizeof *p);
	MsgHead h;
	int complete = 0;
	if (msg && len >= sizeof h) {
		memcpy(&h, msg, sizeof h);
		complete = h.magic == MSG_MAGIC && h.index == index && h.rowLen >= 0 && h.envCount >= 0 &&
		           len == sizeof h + (size_t)h.rowLen + (size_t)h.envCount * sizeof(double);
	}
	if (!complete) {
		p->row = failedRow(c, (long)index, "worker sent an incomplete result");
		p->ok = 0;
	} else {
		p->row = malloc((size_t)h.rowLen + 1);
		if (p->row) {
			memcpy(p->row, msg + sizeof h, (size_t)h.rowLen);
			p->row[h.rowLen] = 0;
		}
		p->ok = h.ok;
		if (h.envCount == (int64_t)c->env.T * c->env.K && h.envCount > 0) {
			p->env = malloc((size_t)h.envCount * sizeof(double));
			if (p->env) memcpy(p->env, msg + sizeof h + (size_t)h.rowLen, (size_t)h.envCount * sizeof(double));
		}
	}
	p->filled = 1;
	return 0;
}
