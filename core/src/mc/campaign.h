/*
 * Private to the campaign driver (mc/campaign*.c): the state one ssMc_RunCampaign call
 * shares between its parts, one concept per file:
 *   campaign.c             the driver: options, setup, rows written in index order
 *   campaign_task.c        one run as a task: what a worker computes and sends back
 *   campaign_pool.c        the worker processes (any kind of task)
 *   campaign_ranks.c       the other MPI ranks as workers (rank 0 hands out, the others serve)
 *   campaign_points.c      ssMc_RunPoints: analysis points over the same workers and ranks
 *   campaign_envelope.c    the envelope grid, the workers' recorder, envelope.csv
 *   campaign_checkpoint.c  the checkpoint and --resume (runs.csv read back)
 *   campaign_progress.c    the progress bar (to the options' message log)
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

/* The result of one campaign run, as a worker sends it: this head, the row (rowLen bytes,
 * no terminating 0), envCount envelope samples (T * K doubles, or 0 for a failed run). */
typedef struct MsgHead {
	uint64_t magic;
	int64_t index;
	int32_t ok;
	int32_t rowLen;
	int64_t envCount;
} MsgHead;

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
	/* The tails of every (time, quantity) cell, for the exact percentiles p0.135 and p99.865
	 * of envelope.csv: the tailCap smallest and the tailCap largest values so far (heaps; a
	 * set of values, so the result depends on neither the order nor the worker or rank count).
	 * tailCap is what the campaign's run count needs (ssMcEnvelope_InitTails); 0: not kept
	 * (the memory they would take is over the limit, or the recorder of a serving rank). */
	int tailCap;
	int32_t *tailN; /* T * K: values in each tail, min(acc.n, tailCap) */
	double *tailLo; /* T * K * tailCap: max-heaps of the smallest values */
	double *tailHi; /* T * K * tailCap: min-heaps of the largest values */
} Envelope;

/* ---- tasks and the worker pool (campaign_pool.c) ------------------------------------ */

/** What a worker computes. context is the caller's (inherited by the forked workers). */
typedef struct ssMcTaskKind {
	void *context;
	/** In a worker: computes `task` from its input; *out is malloc'd (the caller frees it).
	 *  Returns 0, or -1 when even a failed result cannot be made (the worker exits). */
	int (*run)(void *context, int64_t task, const unsigned char *in, size_t inLen, unsigned char **out,
	           size_t *outLen);
	/** In the driver: the result that stands for a task whose worker crashed, timed out or
	 *  sent garbage (why says which); malloc'd, NULL when out of memory. */
	unsigned char *(*failed)(void *context, int64_t task, const unsigned char *in, size_t inLen,
	                         const char *why, size_t *outLen);
	/** In a new worker, first: closes the driver's files it must not hold (may be NULL). */
	void (*inWorker)(void *context);
} ssMcTaskKind;

/** A finished task's result (the pool owns the bytes: copy what is kept). Nonzero stops
 *  the caller (ssMcPool_Wait returns it). */
typedef int (*ssMcPoolDone)(void *context, int64_t task, const unsigned char *out, size_t outLen);

typedef struct ssMcPool ssMcPool;
ssMcPool *ssMcPool_Create(int jobs, double runTimeout, const ssMcTaskKind *kind, ssMcPoolDone done,
                          void *doneContext);
int ssMcPool_Idle(const ssMcPool *p);
int ssMcPool_Busy(const ssMcPool *p);
/** Hands a task to an idle worker (forking one when needed). 0, or -1 (errno). */
int ssMcPool_Start(ssMcPool *p, int64_t task, const void *in, size_t inLen);
/** How many busy workers can take a second task now (ssMcPool_StartQueued). */
int ssMcPool_QueueRoom(const ssMcPool *p);
/** The pool's worker count (jobs). */
int ssMcPool_Workers(const ssMcPool *p);
/** As ssMcPool_Start, or, when no worker is idle, a second task for a busy worker: it waits
 *  in the worker's command pipe and starts as soon as the first ends, without a round trip
 *  through the driver (its run timeout counts from then). For small inputs only (the pipe
 *  holds both commands). 0, or -1 (errno; EBUSY: no room). */
int ssMcPool_StartQueued(ssMcPool *p, int64_t task, const void *in, size_t inLen);
/** Waits up to maxWait s for results (done() is called for each, timeouts enforced).
 *  Returns 0, the first nonzero done() return, or -1 (poll failed). */
int ssMcPool_Wait(ssMcPool *p, double maxWait);
/** Kills the workers (their tasks are dropped) and frees the pool. */
void ssMcPool_Destroy(ssMcPool *p);

/* ---- the other MPI ranks (campaign_ranks.c) ------------------------------------------ */

enum { SS_MC_TASK_RUN = 1, SS_MC_TASK_POINT = 2, SS_MC_TASK_TEXT = 3 };

/** What the serving ranks need to compute a kind of task: they load the scenario from
 *  scenarioPath themselves and check its hash. */
typedef struct ssMcRanksBegin {
	int32_t type;        /* SS_MC_TASK_RUN or SS_MC_TASK_POINT */
	int32_t jobs;        /* worker processes per rank (<= 0: one per core) */
	uint64_t seed;
	int64_t runs;
	int32_t sampling;
	int32_t envT, envK;  /* the envelope layout the ranks must agree with */
	int32_t dispersions;
	double runTimeout;
	/* SS_MC_TASK_TEXT: the texts' expected columns and load options */
	int32_t outcomes, requirements;
	int32_t strictUnits, pad;
	double maxHistoryBytes;
	char hash[65];
} ssMcRanksBegin;

typedef struct ssMcRanks ssMcRanks;
/** NULL when there are no other ranks (no MPI, or one rank), or when a rank refused (diag
 *  has an error then: *failed = 1). */
ssMcRanks *ssMcRanks_Begin(const ssMcRanksBegin *b, const ssScenario *s, ssMcPoolDone done,
                           void *doneContext, int *failed, ssDiag *diag);
/** How many more tasks the ranks take now. */
int ssMcRanks_Idle(const ssMcRanks *r);
/** Sends a task to the rank with the most room. 0 or -1. */
int ssMcRanks_Start(ssMcRanks *r, int64_t task, const void *in, size_t inLen);
/** Receives results for up to maxWait s (returns after the first burst); done() for each.
 *  Returns 0 or the first nonzero done() return. */
int ssMcRanks_Wait(ssMcRanks *r, double maxWait);
/** Ends the kind of task on every rank (work in progress dropped) and frees r. */
void ssMcRanks_End(ssMcRanks *r);

/* ---- the campaign ------------------------------------------------------------------- */

/* The driver fsyncs runs.csv and replaces the checkpoint at most this often (s), and at the
 * end: what a machine crash may lose, and what a resume may have to replay (campaign.c). */
#define SS_MC_SYNC_SECONDS 1.0

typedef struct Campaign {
	const ssScenario *s;
	const ssMcOptions *opt;
	ssDiag *diag;
	long N;
	int J, W;
	Envelope env;
	long ckptEvery; /* least runs between checkpoints: SS_MC_CHUNK, or a multiple of it when
	                 * the envelope's tails make a checkpoint large */
	long ckptNext;  /* the runs the last checkpoint covers */
	double syncedAt; /* when runs.csv was last fsynced (ssMcCampaign_Now, s) */
	int runsFd;
	char *runsPath, *ckptPath, *envPath, *summaryPath, *scratchPath;
	long next;       /* next index to flush */
	long dispatch;   /* next index to start */
	long replayEnd;  /* indices below are already in runs.csv: envelope only */
	FILE *replayFp;  /* reads runs.csv rows [next, replayEnd) for comparison */
	long mismatches;
	Pending *pend;
	ssMcPool *pool;   /* this process's workers (NULL: none) */
	ssMcRanks *ranks; /* the other MPI ranks (NULL: none) */
	ssMcTaskKind kind;
	long rowsThisRun, failedSoFar;
	double t0, lastDraw;
	int progress;
} Campaign;

/* Set by SIGINT/SIGTERM while a campaign runs: the driver stops at the next row boundary,
 * checkpoints what it has, and says how to resume (cli/cmd_mc.c). Defined in campaign.c. */
extern volatile sig_atomic_t ssMcInterruptSignal;

/* campaign_points.c: the task kind "run at these values" (context allocated: free it) */
int ssMc_PointTaskKind(const ssScenario *s, ssMcTaskKind *kind);
void ssMc_PointTaskKindFree(ssMcTaskKind *kind);
/* ... and "load this text as path and run it at its nominal values" (context allocated:
 * ssMc_PointTaskKindFree frees it) */
int ssMc_TextTaskKind(ssRegistry *reg, const char *path, const ssLoadOptions *lopt, int outcomes,
                      int requirements, ssMcTaskKind *kind);

/* campaign.c */
double ssMcCampaign_Now(void);
int ssMcCampaign_WriteAll(int fd, const void *data, size_t n);
int ssMcCampaign_ReadAll(int fd, void *data, size_t n);
/** Is a row a failed one? ("index,failed,...") */
int ssMcCampaign_RowFailed(const char *row);
/** Writes the pending rows that are next in index order; 1 after opt->stopAfter rows. */
int ssMcCampaign_FlushReady(Campaign *c);

/* campaign_task.c */
/** The task kind "run index i of campaign c" (c->s, opt seed/sampling, N, env). */
void ssMcCampaign_TaskKind(Campaign *c, ssMcTaskKind *kind);
/** The driver's side: a run's result (from a worker or a rank) into c->pend. Returns 0. */
int ssMcCampaign_Accept(void *campaign, int64_t index, const unsigned char *msg, size_t len);

/* campaign_envelope.c */
int ssMcEnvelope_Init(Envelope *e, const ssScenario *s);
/** The memory the envelope's tails may take (bytes): beyond it envelope.csv has no percentile
 *  columns (a warning says so and what would bring it under). */
#define SS_MC_ENVELOPE_TAIL_LIMIT ((size_t)256 << 20)
/** Allocates the tails for the percentiles of a campaign of `runs` runs (the driver only).
 *  0 kept; 1 not kept (over limitBytes; *needBytes says how much they would take); -1 out
 *  of memory. */
int ssMcEnvelope_InitTails(Envelope *e, long runs, size_t limitBytes, double *needBytes);
/** One run's samples (T * K, NaN where not sampled) into the moments and the tails. */
void ssMcEnvelope_Add(Envelope *e, const double *samples, long index);
/** Empties the accumulators (moments and tails). */
void ssMcEnvelope_Reset(Envelope *e);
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
	int32_t tailCap; /* the envelope tails after the moments (0: none; was padding) */
	char hash[65];
	char pad2[7];
	int64_t next; /* the envelope includes runs [0, next) */
} CkptHead;
/* durable: fsynced before the rename (the first checkpoint, with no runs, is not: a reader
 * that finds it unreadable starts the envelope from run 0, as it would without it) */
int ssMcCheckpoint_Write(Campaign *c, long next, int durable);
int ssMcCheckpoint_ReadHead(const char *path, CkptHead *h, FILE **keep);
/** --resume: checks the checkpoint against the campaign, reads the envelope back, cuts a
 *  partial row (and with retryFailed the rows from the first failed one), sets next,
 *  dispatch, replayEnd/replayFp and opens runsFd. Returns 0 or -1 (diag). */
int ssMcCheckpoint_Resume(Campaign *c, const char *header);

/* campaign_progress.c */
void ssMcProgress_Draw(Campaign *c, int final);

#endif
