/*
 * Campaigns over MPI ranks (issue 13). Rank 0 runs the command; every other rank serves it:
 * for each campaign (or batch of analysis points or of a sweep's scenario texts) rank 0 sends BEGIN (what to compute and
 * the scenario's path and SHA-256), each serving rank loads the scenario itself, checks the
 * hash, starts its own worker processes (-j per rank) and answers READY with how many
 * workers it has. Rank 0 then hands out tasks dynamically: a rank holds at most twice its
 * workers' count of tasks, and gets the next index each time it returns a result, so a rank
 * that is faster or has more cores takes more. Results (the same bytes a local worker sends)
 * go back to rank 0, the only process that writes files or prints; it accumulates them in
 * index order exactly as for local workers, so the files do not depend on the ranks. END
 * stops the ranks' work (ENDED answers it after the rank's last result), QUIT lets them exit.
 *
 * A worker process that crashes on a serving rank costs its run only (the rank sends the
 * failed row); a rank that dies takes the job down (MPI semantics), the checkpoint stays.
 */
#include "mc/campaign.h"

#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

#include "plugin/registry.h"
#include "util/grow.h"

#ifdef SS_HAVE_MPI
#include <mpi.h>

enum {
	TAG_BEGIN = 11,  /* 0 -> r: ssMcRanksBegin + scenario path */
	TAG_READY = 12,  /* r -> 0: ReadyMsg */
	TAG_TASK = 13,   /* 0 -> r: {campaign id, task} + input */
	TAG_RESULT = 14, /* r -> 0: {campaign id, task} + result */
	TAG_END = 15,    /* 0 -> r: {campaign id} */
	TAG_ENDED = 16,  /* r -> 0: {campaign id} */
	TAG_QUIT = 17    /* 0 -> r: exit */
};

typedef struct ReadyMsg {
	int64_t id;
	int32_t workers; /* 0: refused, error says why */
	int32_t pad;
	char error[1024];
} ReadyMsg;

static int mpiActive, mpiRank, mpiSize = 1;

/* A serving rank that gets SIGINT/SIGTERM (Ctrl-C or scancel: mpirun signals every rank)
 * stays a moment before it exits, so that rank 0, signalled too, can say how to resume
 * before mpirun sees a rank gone and tears the job down with its output. */
static volatile sig_atomic_t serveSignal;
static double serveSignalAt;
static void onServeSignal(int sig) { serveSignal = sig; }
enum { SERVE_GRACE_MS = 1500 };
static void serveSignalCheck(void)
{
	if (!serveSignal) return;
	if (serveSignalAt == 0.0) serveSignalAt = ssMcCampaign_Now();
	if (ssMcCampaign_Now() - serveSignalAt >= SERVE_GRACE_MS / 1000.0) _exit(128 + (int)serveSignal);
}
static int64_t lastCampaignId;
static ssMcTraffic traffic; /* rank 0: everything exchanged with the serving ranks */

/* Are we started by mpirun/srun? Only then is MPI initialised: a plain `stagesep mc` never
 * touches MPI (a singleton MPI_Init would be slow and, as root, refused by OpenMPI). */
static int launchedByMpi(void)
{
	static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"};
	for (size_t i = 0; i < sizeof vars / sizeof *vars; ++i)
		if (getenv(vars[i])) return 1;
	return 0;
}

int ssMc_DistributedInit(int *argc, char ***argv)
{
	if (mpiActive || !launchedByMpi()) return 0;
	/* the workers are forked processes that never call MPI (they only compute and _exit) */
	setenv("OMPI_MCA_mpi_warn_on_fork", "0", 0);
	if (MPI_Init(argc, argv) != MPI_SUCCESS) return -1;
	mpiActive = 1;
	/* a call that fails (a rank killed by Ctrl-C or scancel) returns its error instead of
	 * aborting this process at once: rank 0 then still says how to resume */
	MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
	MPI_Comm_rank(MPI_COMM_WORLD, &mpiRank);
	MPI_Comm_size(MPI_COMM_WORLD, &mpiSize);
#ifdef __linux__
	/* a rank never outlives its launcher: after kill -9 of mpirun, no orphan keeps the
	 * result folder locked or computing (the campaign resumes from its checkpoint) */
	pid_t parent = getppid();
	prctl(PR_SET_PDEATHSIG, SIGKILL);
	if (getppid() != parent) _exit(72);
#endif
	return mpiRank;
}

int ssMc_DistributedRanks(void) { return mpiActive ? mpiSize : 1; }

int ssMc_DistributedRank(void) { return mpiActive ? mpiRank : 0; }

int ssMc_DistributedBuilt(void) { return 1; }

void ssMc_DistributedFinish(int exitStatus)
{
	if (!mpiActive) return;
	if (ssMcInterruptSignal) {
		/* interrupted (Ctrl-C, scancel: mpirun signals every rank): the serving ranks may be
		 * gone already, so no goodbye; the checkpoint is written */
		MPI_Abort(MPI_COMM_WORLD, exitStatus);
	}
	if (mpiRank == 0)
		for (int r = 1; r < mpiSize; ++r) MPI_Send(NULL, 0, MPI_BYTE, r, TAG_QUIT, MPI_COMM_WORLD);
	MPI_Finalize();
	mpiActive = 0;
}

static void napSeconds(double s)
{
	struct timespec ts = {(time_t)s, (long)((s - (double)(time_t)s) * 1e9)};
	nanosleep(&ts, NULL);
}

/* ---- rank 0 -------------------------------------------------------------------------- */

struct ssMcRanks {
	int64_t id;
	int *room;        /* per rank: tasks it may still take */
	int *capacity;
	ssMcPoolDone done;
	void *doneContext;
	unsigned char *buf;
	size_t cap;
	int next;         /* round-robin start */
};

static int ensure(unsigned char **buf, size_t *cap, size_t need)
{
	return ssGrowSize(buf, cap, need, 1, 65536);
}

ssMcRanks *ssMcRanks_Begin(const ssMcRanksBegin *b, const ssScenario *s, ssMcPoolDone done,
                           void *doneContext, int *failed, ssDiag *diag)
{
	*failed = 0;
	if (!mpiActive || mpiSize < 2 || mpiRank != 0) return NULL;
	ssMcRanks *r = calloc(1, sizeof *r);
	if (!r) goto oom;
	r->id = ++lastCampaignId;
	r->room = calloc((size_t)mpiSize, sizeof *r->room);
	r->capacity = calloc((size_t)mpiSize, sizeof *r->capacity);
	r->done = done;
	r->doneContext = doneContext;
	if (!r->room || !r->capacity) goto oom;
	/* the serving ranks read the scenario from the same file (a shared file system) */
	char *abs = realpath(s->path, NULL);
	const char *path = abs ? abs : s->path;
	size_t pathLen = strlen(path);
	size_t len = sizeof *b + sizeof r->id + pathLen;
	if (ensure(&r->buf, &r->cap, len) != 0) {
		free(abs);
		goto oom;
	}
	memcpy(r->buf, b, sizeof *b);
	memcpy(r->buf + sizeof *b, &r->id, sizeof r->id);
	memcpy(r->buf + sizeof *b + sizeof r->id, path, pathLen);
	free(abs);
	for (int k = 1; k < mpiSize; ++k) MPI_Send(r->buf, (int)len, MPI_BYTE, k, TAG_BEGIN, MPI_COMM_WORLD);
	traffic.bytesSent += (double)len * (mpiSize - 1);
	traffic.messagesSent += mpiSize - 1;
	int refused = 0;
	for (int k = 1; k < mpiSize; ++k) {
		ReadyMsg m;
		MPI_Recv(&m, (int)sizeof m, MPI_BYTE, k, TAG_READY, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
		traffic.bytesReceived += sizeof m;
		traffic.messagesReceived++;
		m.error[sizeof m.error - 1] = 0;
		if (m.workers <= 0) {
			ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, NULL, "MPI rank %d cannot take part: %s", k, m.error);
			refused = 1;
		}
		r->capacity[k] = m.workers > 0 ? m.workers : 0;
		r->room[k] = 2 * r->capacity[k];
	}
	if (refused) {
		ssMcRanks_End(r);
		*failed = 1;
		return NULL;
	}
	return r;
oom:
	ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory");
	if (r) {
		free(r->room);
		free(r->capacity);
		free(r->buf);
		free(r);
	}
	*failed = 1;
	return NULL;
}

int ssMcRanks_Idle(const ssMcRanks *r)
{
	int n = 0;
	for (int k = 1; k < mpiSize; ++k) n += r->room[k];
	return n;
}

int ssMcRanks_Start(ssMcRanks *r, int64_t task, const void *in, size_t inLen)
{
	int best = -1;
	for (int i = 0; i < mpiSize - 1; ++i) {
		int k = 1 + (r->next + i) % (mpiSize - 1);
		if (r->room[k] > 0 && (best < 0 || r->room[k] > r->room[best])) best = k;
	}
	if (best < 0) {
		errno = EBUSY;
		return -1;
	}
	r->next = best % (mpiSize - 1); /* the next search starts after it */
	size_t len = 2 * sizeof(int64_t) + inLen;
	if (ensure(&r->buf, &r->cap, len) != 0) return -1;
	int64_t head[2] = {r->id, task};
	memcpy(r->buf, head, sizeof head);
	if (inLen) memcpy(r->buf + sizeof head, in, inLen);
	if (MPI_Send(r->buf, (int)len, MPI_BYTE, best, TAG_TASK, MPI_COMM_WORLD) != MPI_SUCCESS) {
		errno = EPIPE; /* the rank is gone */
		return -1;
	}
	r->room[best]--;
	traffic.bytesSent += (double)len;
	traffic.messagesSent++;
	traffic.tasks++;
	return 0;
}

int ssMcRanks_Wait(ssMcRanks *r, double maxWait)
{
	double t0 = ssMcCampaign_Now();
	int got = 0;
	for (;;) {
		int flag = 0;
		MPI_Status st;
		if (MPI_Iprobe(MPI_ANY_SOURCE, TAG_RESULT, MPI_COMM_WORLD, &flag, &st) != MPI_SUCCESS) return -1;
		if (ssMcInterruptSignal) return -1; /* the caller stops: the ranks got the signal too */
		if (!flag) {
			if (got || ssMcCampaign_Now() - t0 >= maxWait) return 0;
			napSeconds(maxWait > 0.0 ? 2e-4 : 0.0);
			continue;
		}
		int count = 0;
		MPI_Get_count(&st, MPI_BYTE, &count);
		if (ensure(&r->buf, &r->cap, (size_t)count + 1) != 0) return -1;
		if (MPI_Recv(r->buf, count, MPI_BYTE, st.MPI_SOURCE, TAG_RESULT, MPI_COMM_WORLD, MPI_STATUS_IGNORE) !=
		    MPI_SUCCESS)
			return -1;
		traffic.bytesReceived += count;
		traffic.messagesReceived++;
		got++;
		if ((size_t)count < 2 * sizeof(int64_t)) continue;
		int64_t head[2];
		memcpy(head, r->buf, sizeof head);
		if (head[0] != r->id) continue; /* an earlier campaign's */
		r->room[st.MPI_SOURCE]++;
		int rc = r->done(r->doneContext, head[1], r->buf + sizeof head, (size_t)count - sizeof head);
		if (rc != 0) return rc;
	}
}

void ssMcRanks_End(ssMcRanks *r)
{
	if (!r) return;
	if (ssMcInterruptSignal) goto freeOnly; /* the ranks were signalled too: no exchange */
	for (int k = 1; k < mpiSize; ++k) MPI_Send(&r->id, (int)sizeof r->id, MPI_BYTE, k, TAG_END, MPI_COMM_WORLD);
	/* drain: every result a rank sent before its ENDED (messages between two ranks keep
	 * their order), so that no send is left blocked and no stale result is read later */
	for (int k = 1; k < mpiSize; ++k) {
		for (;;) {
			MPI_Status st;
			int flag = 0;
			MPI_Iprobe(k, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
			if (!flag) {
				napSeconds(2e-4);
				continue;
			}
			int count = 0;
			MPI_Get_count(&st, MPI_BYTE, &count);
			if (ensure(&r->buf, &r->cap, (size_t)count + 1) != 0) break;
			MPI_Recv(r->buf, count, MPI_BYTE, k, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
			if (st.MPI_TAG == TAG_ENDED) break;
		}
	}
freeOnly:
	free(r->room);
	free(r->capacity);
	free(r->buf);
	free(r);
}

void ssMc_DistributedTraffic(ssMcTraffic *t) { *t = traffic; }

/* ---- the serving ranks ----------------------------------------------------------------- */

/* A result on its way to rank 0. Sent with MPI_Isend: a serving rank never blocks in a
 * send, so it always takes rank 0's next message (a blocking send of a large result while
 * rank 0 blocks sending it a large task would deadlock). */
typedef struct Outgoing {
	MPI_Request request;
	unsigned char *bytes;
} Outgoing;

typedef struct Queued {
	int64_t task;
	unsigned char *in; /* owned copy of the task's input */
	size_t len;
} Queued;

typedef struct Serve {
	int64_t id;
	int rank;
	unsigned char *buf;
	size_t cap;
	Outgoing *out;
	int outCount, outCap;
	/* tasks received, not yet given to a worker, oldest first */
	Queued *queue;
	int queued, queueCap;
} Serve;

/* Frees the sends that completed (all of them, waiting, when wait is set). */
static void reapSends(Serve *sv, int wait)
{
	int kept = 0;
	for (int i = 0; i < sv->outCount; ++i) {
		int done = 1;
		if (wait)
			MPI_Wait(&sv->out[i].request, MPI_STATUS_IGNORE);
		else
			MPI_Test(&sv->out[i].request, &done, MPI_STATUS_IGNORE);
		if (done)
			free(sv->out[i].bytes);
		else
			sv->out[kept++] = sv->out[i];
	}
	sv->outCount = kept;
}

/* A worker's result (or a failure standing for one) goes to rank 0 as it is. */
static int sendResult(void *context, int64_t task, const unsigned char *out, size_t outLen)
{
	Serve *sv = context;
	size_t len = 2 * sizeof(int64_t) + outLen;
	if (SS_GROW(sv->out, sv->outCap, sv->outCount + 1L, 16) != 0) return -1;
	unsigned char *bytes = malloc(len);
	if (!bytes) return -1;
	int64_t head[2] = {sv->id, task};
	memcpy(bytes, head, sizeof head);
	if (outLen) memcpy(bytes + sizeof head, out, outLen);
	Outgoing *o = &sv->out[sv->outCount++];
	o->bytes = bytes;
	MPI_Isend(bytes, (int)len, MPI_BYTE, 0, TAG_RESULT, MPI_COMM_WORLD, &o->request);
	return 0;
}

/* The scenario a serving rank loaded last (kept across campaigns of one command). */
typedef struct Loaded {
	char *path;
	ssRegistry *reg;
	ssScenario *s;
} Loaded;

static ssScenario *loadScenario(Loaded *ld, const char *path, const char *hash, char *error, size_t errorSize)
{
	if (ld->s && ld->path && !strcmp(ld->path, path) && !memcmp(ld->s->hash, hash, 64)) return ld->s;
	if (ld->s) ssScenario_Destroy(ld->s);
	if (ld->reg) ssRegistry_Destroy(ld->reg);
	free(ld->path);
	memset(ld, 0, sizeof *ld);
	ssDiag d;
	ssDiag_Init(&d);
	ld->reg = ssCreateRegistry(1);
	ssLoadOptions lo = ssDefaultLoadOptions();
	lo.maxHistoryBytes = -1; /* as `mc` loads it: no history is written */
	ld->s = ld->reg ? ssLoadScenarioWith(path, ld->reg, &lo, &d) : NULL;
	if (!ld->s) {
		const char *why = "out of memory";
		for (int i = 0; i < d.count; ++i)
			if (d.items[i].level == SS_DIAG_ERROR) {
				why = d.items[i].message;
				break;
			}
		snprintf(error, errorSize, "cannot load %s: %s", path, why);
	} else if (memcmp(ld->s->hash, hash, 64) != 0) {
		snprintf(error, errorSize, "%s differs from rank 0's file (SHA-256 %.12s..., rank 0 %.12s...): every rank "
		         "must read the same scenario", path, ld->s->hash, hash);
		ssScenario_Destroy(ld->s);
		ld->s = NULL;
	}
	ssDiag_Free(&d);
	if (!ld->s) {
		if (ld->reg) ssRegistry_Destroy(ld->reg);
		ld->reg = NULL;
		return NULL;
	}
	ld->path = strdup(path);
	return ld->s;
}

static int pushTask(Serve *sv, int64_t task, const unsigned char *in, size_t inLen)
{
	if (SS_GROW(sv->queue, sv->queueCap, sv->queued + 1L, 64) != 0) return -1;
	unsigned char *copy = malloc(inLen ? inLen : 1);
	if (!copy) return -1;
	if (inLen) memcpy(copy, in, inLen);
	sv->queue[sv->queued] = (Queued){task, copy, inLen};
	sv->queued++;
	return 0;
}

/* One campaign on a serving rank: tasks from rank 0 until END. */
static int serveCampaign(Serve *sv, Loaded *ld, const ssMcRanksBegin *b, const char *path)
{
	ReadyMsg ready;
	memset(&ready, 0, sizeof ready);
	ready.id = sv->id;
	char hash[65];
	memcpy(hash, b->hash, sizeof hash);
	hash[64] = 0;
	ssScenario *s = loadScenario(ld, path, hash, ready.error, sizeof ready.error);
	Campaign c;
	memset(&c, 0, sizeof c);
	ssMcOptions opt;
	memset(&opt, 0, sizeof opt);
	ssMcTaskKind kind;
	memset(&kind, 0, sizeof kind);
	int envOk = 0;
	if (s) {
		opt.runs = b->runs;
		opt.seed = b->seed;
		opt.sampling = (ssSampling)b->sampling;
		opt.runTimeout = b->runTimeout;
		c.s = s;
		c.opt = &opt;
		c.N = b->runs;
		c.runsFd = -1;
		if (b->type == SS_MC_TASK_RUN) {
			envOk = ssMcEnvelope_Init(&c.env, s) == 0;
			if (!envOk)
				snprintf(ready.error, sizeof ready.error, "out of memory");
			else if (c.env.T != b->envT || c.env.K != b->envK) {
				snprintf(ready.error, sizeof ready.error, "its envelope layout (%d x %d) differs from rank 0's (%d x %d)",
				         c.env.T, c.env.K, b->envT, b->envK);
				envOk = 0;
			}
			if (envOk) ssMcCampaign_TaskKind(&c, &kind);
		} else if (b->type == SS_MC_TASK_POINT) {
			if (s->dispersionCount != b->dispersions)
				snprintf(ready.error, sizeof ready.error, "%d dispersions, rank 0 has %d", s->dispersionCount,
				         b->dispersions);
			else
				envOk = ssMc_PointTaskKind(s, &kind) == 0;
		} else if (b->type == SS_MC_TASK_TEXT) {
			/* variants of the file just checked (a sweep): each task's text loads as it */
			ssLoadOptions lo = ssDefaultLoadOptions();
			lo.strictUnits = b->strictUnits;
			lo.maxHistoryBytes = b->maxHistoryBytes;
			envOk = ssMc_TextTaskKind(ld->reg, path, &lo, b->outcomes, b->requirements, &kind) == 0;
			if (!envOk) snprintf(ready.error, sizeof ready.error, "out of memory");
		}
	}
	long cores = sysconf(_SC_NPROCESSORS_ONLN);
	int jobs = b->jobs > 0 ? b->jobs : (cores > 0 ? (int)cores : 1);
	if (jobs > 256) jobs = 256;
	/* this rank's workers inherit the geometry's shapes (STL read once per rank) */
	if (envOk && s) (void)ssSimulate_Prepare(s, NULL);
	ssMcPool *pool = envOk ? ssMcPool_Create(jobs, b->runTimeout, &kind, sendResult, sv) : NULL;
	if (envOk && !pool) snprintf(ready.error, sizeof ready.error, "out of memory");
	ready.workers = pool ? jobs : 0;
	MPI_Send(&ready, (int)sizeof ready, MPI_BYTE, 0, TAG_READY, MPI_COMM_WORLD);
	int rc = 0;
	for (int ended = 0; !ended;) {
		serveSignalCheck();
		/* everything rank 0 sent, then the workers */
		for (;;) {
			int flag = 0;
			MPI_Status st;
			MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
			if (!flag) break;
			int count = 0;
			MPI_Get_count(&st, MPI_BYTE, &count);
			if (ensure(&sv->buf, &sv->cap, (size_t)count + 1) != 0) return -1;
			MPI_Recv(sv->buf, count, MPI_BYTE, 0, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
			if (st.MPI_TAG == TAG_END) {
				ended = 1;
				break;
			}
			if (st.MPI_TAG == TAG_TASK && (size_t)count >= 2 * sizeof(int64_t)) {
				int64_t head[2];
				memcpy(head, sv->buf, sizeof head);
				if (head[0] == sv->id &&
				    pushTask(sv, head[1], sv->buf + sizeof head, (size_t)count - sizeof head) != 0)
					return -1;
			}
		}
		if (ended) break;
		reapSends(sv, 0);
		while (pool && sv->queued > 0 && ssMcPool_Idle(pool) > 0) {
			if (ssMcPool_Start(pool, sv->queue[0].task, sv->queue[0].in, sv->queue[0].len) != 0) {
				/* no worker process: the run fails (rank 0 must not wait for it) */
				char why[256];
				snprintf(why, sizeof why, "MPI rank %d cannot start a worker process: %s", sv->rank, strerror(errno));
				size_t len = 0;
				unsigned char *res = kind.failed(kind.context, sv->queue[0].task, sv->queue[0].in, sv->queue[0].len, why, &len);
				int sr = res ? sendResult(sv, sv->queue[0].task, res, len) : -1;
				free(res);
				if (sr != 0) {
					rc = -1;
					break;
				}
			}
			free(sv->queue[0].in);
			memmove(sv->queue, sv->queue + 1, (size_t)(sv->queued - 1) * sizeof *sv->queue);
			sv->queued--;
		}
		if (rc != 0) break;
		if (pool && ssMcPool_Busy(pool) > 0) {
			if (ssMcPool_Wait(pool, 0.002) < 0) {
				rc = -1;
				break;
			}
		} else {
			napSeconds(5e-4);
		}
	}
	ssMcPool_Destroy(pool);
	for (int i = 0; i < sv->queued; ++i) free(sv->queue[i].in);
	sv->queued = 0;
	if (b->type == SS_MC_TASK_RUN && c.env.names) ssMcEnvelope_Free(&c.env);
	if (kind.context && (b->type == SS_MC_TASK_POINT || b->type == SS_MC_TASK_TEXT)) ssMc_PointTaskKindFree(&kind);
	reapSends(sv, 1); /* every result before ENDED (rank 0 drains them until ENDED) */
	MPI_Send(&sv->id, (int)sizeof sv->id, MPI_BYTE, 0, TAG_ENDED, MPI_COMM_WORLD);
	return rc;
}

int ssMc_DistributedServe(void)
{
	if (!mpiActive || mpiRank == 0) return 0;
	struct sigaction sa;
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = onServeSignal;
	sigemptyset(&sa.sa_mask);
	sigaction(SIGINT, &sa, NULL);
	sigaction(SIGTERM, &sa, NULL);
	Serve sv;
	memset(&sv, 0, sizeof sv);
	sv.rank = mpiRank;
	Loaded ld;
	memset(&ld, 0, sizeof ld);
	int status = 0;
	for (;;) {
		int flag = 0;
		MPI_Status st;
		MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
		serveSignalCheck();
		if (!flag) { /* idle between campaigns: no busy spinning on a shared node */
			napSeconds(1e-3);
			continue;
		}
		int count = 0;
		MPI_Get_count(&st, MPI_BYTE, &count);
		if (ensure(&sv.buf, &sv.cap, (size_t)count + 1) != 0) {
			status = 3;
			break;
		}
		MPI_Recv(sv.buf, count, MPI_BYTE, 0, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
		if (st.MPI_TAG == TAG_QUIT) break;
		if (st.MPI_TAG != TAG_BEGIN || (size_t)count < sizeof(ssMcRanksBegin) + sizeof(int64_t)) continue;
		ssMcRanksBegin b;
		memcpy(&b, sv.buf, sizeof b);
		memcpy(&sv.id, sv.buf + sizeof b, sizeof sv.id);
		size_t pathLen = (size_t)count - sizeof b - sizeof sv.id;
		char *path = malloc(pathLen + 1);
		if (!path) {
			status = 3;
			break;
		}
		memcpy(path, sv.buf + sizeof b + sizeof sv.id, pathLen);
		path[pathLen] = 0;
		if (serveCampaign(&sv, &ld, &b, path) != 0) status = 3;
		free(path);
	}
	if (ld.s) ssScenario_Destroy(ld.s);
	if (ld.reg) ssRegistry_Destroy(ld.reg);
	free(ld.path);
	free(sv.buf);
	free(sv.queue);
	free(sv.out);
	MPI_Finalize();
	mpiActive = 0;
	return status;
}

#else /* without MPI: one process, no ranks */

int ssMc_DistributedInit(int *argc, char ***argv)
{
	(void)argc;
	(void)argv;
	return 0;
}
int ssMc_DistributedRanks(void) { return 1; }
int ssMc_DistributedRank(void) { return 0; }
void ssMc_DistributedFinish(int exitStatus) { (void)exitStatus; }
int ssMc_DistributedBuilt(void) { return 0; }
int ssMc_DistributedServe(void) { return 0; }

ssMcRanks *ssMcRanks_Begin(const ssMcRanksBegin *b, const ssScenario *s, ssMcPoolDone done,
                           void *doneContext, int *failed, ssDiag *diag)
{
	(void)b;
	(void)s;
	(void)done;
	(void)doneContext;
	(void)diag;
	*failed = 0;
	return NULL;
}
int ssMcRanks_Idle(const ssMcRanks *r)
{
	(void)r;
	return 0;
}
int ssMcRanks_Start(ssMcRanks *r, int64_t task, const void *in, size_t inLen)
{
	(void)r;
	(void)task;
	(void)in;
	(void)inLen;
	errno = ENOSYS;
	return -1;
}
int ssMcRanks_Wait(ssMcRanks *r, double maxWait)
{
	(void)r;
	(void)maxWait;
	return 0;
}
void ssMcRanks_End(ssMcRanks *r) { (void)r; }
void ssMc_DistributedTraffic(ssMcTraffic *t) { memset(t, 0, sizeof *t); }

#endif
