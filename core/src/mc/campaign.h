/*
 * Private to the campaign driver (mc/campaign*.c): the state one ssMc_RunCampaign call
 * shares between its parts, one concept per file:
 *   campaign.c             the driver: options, setup, rows written in index order
 *   campaign_pool.c        the worker processes and the loop that hands them run indices
 *   campaign_envelope.c    the envelope grid, the workers' recorder, envelope.csv
 *   campaign_checkpoint.c  the checkpoint and --resume (runs.csv read back)
 *   campaign_progress.c    the progress bar on stderr
 * Not installed, not used outside mc/.
 */
#ifndef SS_MC_CAMPAIGN_H
#define SS_MC_CAMPAIGN_H

#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <sys/types.h>

#include "mc/mc.h"

#define MSG_MAGIC 0x53534d4352554e31ull /* "SSMCRUN1" */
#define CKPT_MAGIC "SSMCENV2"

typedef struct MsgHead {
	uint64_t magic;
	int64_t index;
	int32_t ok;
	int32_t rowLen;
	int64_t envCount;
} MsgHead;

typedef struct Slot {
	pid_t pid;   /* the worker, 0 when none */
	int cmdFd;   /* driver -> worker: run indices (int64) */
	int resFd;   /* worker -> driver: results */
	int busy;    /* a run is in progress */
	long index;
	double start;
	unsigned char *buf;
	size_t len, cap;
} Slot;

typedef struct Pending {
	int filled;
	int ok;
	char *row;
	double *env; /* T * K samples or NULL */
} Pending;

typedef struct Envelope {
	int T, K;
	double dt;
	char **names; /* history column names, "rel.distance[m]" */
	ssMoments *acc; /* T * K */
} Envelope;

typedef struct Campaign {
	ssScenario *s;
	const ssMcOptions *opt;
	ssDiag *diag;
	long N;
	int J, W;
	Envelope env;
	int runsFd;
	char *runsPath, *ckptPath, *envPath, *summaryPath, *scratchPath;
	long next;       /* next index to flush */
	long dispatch;   /* next index to start */
	long replayEnd;  /* indices below are already in runs.csv: envelope only */
	FILE *replayFp;  /* reads runs.csv rows [next, replayEnd) for comparison */
	long mismatches;
	Pending *pend;
	Slot *slots;
	long rowsThisRun, failedSoFar;
	double t0, lastDraw;
	int progress;
} Campaign;

/* Set by SIGINT/SIGTERM while a campaign runs: the driver stops at the next row boundary,
 * checkpoints what it has, and says how to resume (cli/cmd_mc.c). Defined in campaign.c. */
extern volatile sig_atomic_t ssMcInterruptSignal;

/* campaign.c */
double ssMcCampaign_Now(void);
int ssMcCampaign_WriteAll(int fd, const void *data, size_t n);
int ssMcCampaign_ReadAll(int fd, void *data, size_t n);
/** Is a row a failed one? ("index,failed,...") */
int ssMcCampaign_RowFailed(const char *row);
/** Writes the pending rows that are next in index order; 1 after opt->stopAfter rows. */
int ssMcCampaign_FlushReady(Campaign *c);

/* campaign_envelope.c */
int ssMcEnvelope_Init(Envelope *e, const ssScenario *s);
void ssMcEnvelope_Free(Envelope *e);
/** The recorder a worker uses: samples the envelope columns at the output times. */
typedef struct EnvRec {
	const Envelope *e;
	int timeCol;
	int *map;      /* K history column indices (-1: absent) */
	double *data;  /* T * K, NaN where not sampled */
	uint8_t *seen; /* T */
	long lastK;    /* grid index of the previous row (rows come in time order) */
	double lastOff;/* its distance from that grid time, s */
} EnvRec;
int ssMcEnvelope_Header(void *ctx, int n, const char *const *cols);
int ssMcEnvelope_Row(void *ctx, const double *v);
/** Writes envelope.csv atomically from the accumulated moments. Returns 0 or -1 (diag). */
int ssMcEnvelope_WriteCsv(const Envelope *e, const ssScenario *s, const char *path, ssDiag *diag);

/* campaign_checkpoint.c */
typedef struct CkptHead {
	char magic[8];
	uint64_t seed;
	int64_t runs;
	int32_t sampling;
	int32_t T, K;
	int32_t pad;
	char hash[65];
	char pad2[7];
	int64_t next; /* the envelope includes runs [0, next) */
} CkptHead;
int ssMcCheckpoint_Write(Campaign *c, long next);
int ssMcCheckpoint_ReadHead(const char *path, CkptHead *h, FILE **keep);
/** --resume: checks the checkpoint against the campaign, reads the envelope back, cuts a
 *  partial row (and with retryFailed the rows from the first failed one), sets next,
 *  dispatch, replayEnd/replayFp and opens runsFd. Returns 0 or -1 (diag). */
int ssMcCheckpoint_Resume(Campaign *c, const char *header);

/* campaign_progress.c */
void ssMcProgress_Draw(Campaign *c, int final);

/* campaign_pool.c */
/** Runs the campaign's remaining indices over the worker processes. 0 done, 1 stopped after
 *  opt->stopAfter rows, 2 interrupted, -1 failure (diag). */
int ssMcPool_Run(Campaign *c);

#endif
