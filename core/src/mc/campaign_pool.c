/*
 * The worker processes of a campaign: `jobs` forked workers, each kept for many tasks (a fork
 * per run cost more than a run). The driver sends a worker a task (its number and input
 * bytes) over the worker's command pipe; the worker computes it (ssMcTaskKind.run) and sends
 * the result bytes back over its result pipe. A worker that crashes, exits early, sends
 * garbage or exceeds the run timeout costs its task only: the kind's failed() stands in for
 * the result, and a new worker takes its place. The pool knows nothing of what a task is
 * (a Monte Carlo run index, a point of an analysis, ...).
 *
 * Pipes: command {int64 task, int64 inLen, in bytes} (task < 0: exit); result
 * {uint64 POOL_MAGIC, int64 task, int64 outLen, out bytes}, sent with one write.
 *
 * A worker may hold a second task (ssMcPool_StartQueued): its command waits in the pipe
 * while the first runs, so the worker goes on without waiting for the driver (which may be
 * busy writing rows or in an fsync). The second task's run timeout counts from the first
 * one's result. When a worker dies, times out or sends garbage, its first task fails and the
 * waiting one goes to the worker that replaces it: it had not started, so its result is the
 * one it would have had.
 */
#include "mc/campaign.h"
#include "util/grow.h"

#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif
#include <sys/types.h>
#include <sys/uio.h>
#include <sys/wait.h>
#include <unistd.h>

#define POOL_MAGIC 0x53534d43504f4f4cull /* "SSMCPOOL" */

typedef struct ResultHead {
	uint64_t magic;
	int64_t task;
	int64_t len;
} ResultHead;

/* the tasks a worker holds: the first runs, the second waits in the command pipe */
enum { POOL_DEPTH = 2 };

typedef struct SlotTask {
	int64_t task;
	unsigned char *in; /* its input, kept for failed() and for a replacement worker */
	size_t inLen;
	double start; /* when it started running (the previous task's result), for the timeout */
} SlotTask;

typedef struct Slot {
	pid_t pid;   /* the worker, 0 when none */
	int cmdFd;   /* driver -> worker: tasks */
	int resFd;   /* worker -> driver: results */
	int busy;    /* tasks held: 0 .. POOL_DEPTH, t[0] the running one */
	SlotTask t[POOL_DEPTH];
	unsigned char *buf;
	size_t len, cap;
} Slot;

struct ssMcPool {
	int J;
	double runTimeout;
	const ssMcTaskKind *kind;
	ssMcPoolDone done;
	void *doneContext;
	Slot *slots;
	struct pollfd *pfd;
	int *who;
	int doneRc; /* first nonzero return of done() */
};

/* Writes a then b with as few write() calls as the pipe allows (one when they fit): the
 * driver wakes once per result, not for its head and then for its body. */
static int writeAll2(int fd, const void *a, size_t na, const void *b, size_t nb)
{
	struct iovec v[2] = {{(void *)a, na}, {(void *)b, nb}};
	int first = 0;
	while (first < 2) {
		ssize_t w = writev(fd, v + first, 2 - first);
		if (w < 0) {
			if (errno == EINTR) continue;
			return -1;
		}
		size_t done = (size_t)w;
		while (first < 2 && done >= v[first].iov_len) {
			done -= v[first].iov_len;
			++first;
		}
		if (first < 2) {
			v[first].iov_base = (char *)v[first].iov_base + done;
			v[first].iov_len -= done;
		}
	}
	return 0;
}

int ssMcCampaign_ReadAll(int fd, void *data, size_t n)
{
	unsigned char *p = data;
	while (n > 0) {
		ssize_t r = read(fd, p, n);
		if (r < 0 && errno == EINTR) continue;
		if (r <= 0) return -1;
		p += r;
		n -= (size_t)r;
	}
	return 0;
}

/* The worker: computes tasks from cmdFd until EOF or a negative task, one result each. */
static void workerLoop(const ssMcTaskKind *kind, int cmdFd, int resFd)
{
	int64_t head[2];
	unsigned char *in = NULL;
	size_t inCap = 0;
	while (ssMcCampaign_ReadAll(cmdFd, head, sizeof head) == 0 && head[0] >= 0) {
		size_t inLen = head[1] > 0 ? (size_t)head[1] : 0;
		if (SS_GROW_SIZE(in, inCap, inLen, 4096) != 0) _exit(70);
		if (inLen && ssMcCampaign_ReadAll(cmdFd, in, inLen) != 0) _exit(71);
		unsigned char *out = NULL;
		size_t outLen = 0;
		if (kind->run(kind->context, head[0], in, inLen, &out, &outLen) != 0 || !out) _exit(70);
		ResultHead h = {POOL_MAGIC, head[0], (int64_t)outLen};
		if (writeAll2(resFd, &h, sizeof h, out, outLen) != 0) _exit(71);
		free(out);
	}
	_exit(0);
}

static int spawnWorker(ssMcPool *p, Slot *sl)
{
	int cmd[2], res[2];
	if (pipe(cmd) != 0) return -1;
	if (pipe(res) != 0) {
		close(cmd[0]);
		close(cmd[1]);
		return -1;
	}
	fflush(stdout);
	fflush(stderr);
	pid_t parent = getpid();
	pid_t pid = fork();
	if (pid < 0) {
		close(cmd[0]);
		close(cmd[1]);
		close(res[0]);
		close(res[1]);
		return -1;
	}
	if (pid == 0) {
#ifdef __linux__
		/* a worker never outlives its driver (kill -9 of the driver, then --resume) */
		prctl(PR_SET_PDEATHSIG, SIGKILL);
		if (getppid() != parent) _exit(72);
#else
		(void)parent;
#endif
		close(cmd[1]);
		close(res[0]);
		if (p->kind->inWorker) p->kind->inWorker(p->kind->context);
		for (int j = 0; j < p->J; ++j)
			if (p->slots[j].pid > 0) {
				close(p->slots[j].cmdFd);
				close(p->slots[j].resFd);
			}
		signal(SIGPIPE, SIG_DFL);
		/* Ctrl-C reaches the whole process group: the driver alone decides (it kills us) */
		signal(SIGINT, SIG_IGN);
		signal(SIGTERM, SIG_DFL);
		workerLoop(p->kind, cmd[0], res[1]);
		_exit(0);
	}
	close(cmd[0]);
	close(res[1]);
	sl->pid = pid;
	sl->cmdFd = cmd[1];
	sl->resFd = res[0];
	sl->len = 0; /* the slot's tasks (sl->busy) stay: a replacement worker gets them */
	return 0;
}

/* Reaps a worker that ended or was killed; returns its wait status. */
static int reapWorker(Slot *sl)
{
	int status = 0;
	while (waitpid(sl->pid, &status, 0) < 0 && errno == EINTR) {
	}
	close(sl->cmdFd);
	close(sl->resFd);
	sl->pid = 0;
	return status;
}

ssMcPool *ssMcPool_Create(int jobs, double runTimeout, const ssMcTaskKind *kind, ssMcPoolDone done,
                          void *doneContext)
{
	ssMcPool *p = calloc(1, sizeof *p);
	if (!p) return NULL;
	p->J = jobs > 0 ? jobs : 1;
	p->runTimeout = runTimeout;
	p->kind = kind;
	p->done = done;
	p->doneContext = doneContext;
	p->slots = calloc((size_t)p->J, sizeof *p->slots);
	p->pfd = calloc((size_t)p->J, sizeof *p->pfd);
	p->who = calloc((size_t)p->J, sizeof *p->who);
	if (!p->slots || !p->pfd || !p->who) {
		ssMcPool_Destroy(p);
		return NULL;
	}
	return p;
}

int ssMcPool_Idle(const ssMcPool *p)
{
	int n = 0;
	for (int j = 0; j < p->J; ++j) n += !p->slots[j].busy;
	return n;
}

int ssMcPool_Busy(const ssMcPool *p) { return p->J - ssMcPool_Idle(p); }

int ssMcPool_QueueRoom(const ssMcPool *p)
{
	int n = 0;
	for (int j = 0; j < p->J; ++j) n += p->slots[j].pid > 0 && p->slots[j].busy > 0 && p->slots[j].busy < POOL_DEPTH;
	return n;
}

int ssMcPool_Workers(const ssMcPool *p) { return p->J; }

static int sendCommand(Slot *sl, int64_t task, const unsigned char *in, size_t inLen)
{
	int64_t head[2] = {task, (int64_t)inLen};
	return ssMcCampaign_WriteAll(sl->cmdFd, head, sizeof head) == 0 &&
	               (!inLen || ssMcCampaign_WriteAll(sl->cmdFd, in, inLen) == 0)
	           ? 0
	           : -1;
}

/* Hands a task to sl: an idle slot gets a worker if it has none (a new one when the old died
 * while idle); a busy one queues it. A write to a busy worker that just died still queues
 * the task: the death is seen on its result pipe, and the task goes to its replacement. */
static int startOn(ssMcPool *p, Slot *sl, int64_t task, const void *in, size_t inLen)
{
	unsigned char *copy = malloc(inLen ? inLen : 1);
	if (!copy) return -1;
	if (inLen) memcpy(copy, in, inLen);
	SlotTask *t = &sl->t[sl->busy];
	if (sl->busy > 0) {
		(void)sendCommand(sl, task, copy, inLen);
		*t = (SlotTask){task, copy, inLen, 0.0};
		sl->busy++;
		return 0;
	}
	for (int attempt = 0; attempt < 2; ++attempt) {
		if (sl->pid == 0 && spawnWorker(p, sl) != 0) break;
		if (sendCommand(sl, task, copy, inLen) == 0) {
			*t = (SlotTask){task, copy, inLen, ssMcCampaign_Now()};
			sl->busy = 1;
			sl->len = 0;
			return 0;
		}
		reapWorker(sl); /* it died while idle: take a new one */
	}
	free(copy);
	return -1;
}

int ssMcPool_Start(ssMcPool *p, int64_t task, const void *in, size_t inLen)
{
	for (int j = 0; j < p->J; ++j)
		if (!p->slots[j].busy) return startOn(p, &p->slots[j], task, in, inLen);
	errno = EBUSY;
	return -1;
}

int ssMcPool_StartQueued(ssMcPool *p, int64_t task, const void *in, size_t inLen)
{
	for (int j = 0; j < p->J; ++j)
		if (!p->slots[j].busy) return startOn(p, &p->slots[j], task, in, inLen);
	for (int j = 0; j < p->J; ++j)
		if (p->slots[j].pid > 0 && p->slots[j].busy < POOL_DEPTH) return startOn(p, &p->slots[j], task, in, inLen);
	errno = EBUSY;
	return -1;
}

/* The running task t[0] ended: its complete result is at the start of sl->buf (why NULL),
 * or it failed (why says how). The waiting task, if any, becomes the running one. */
static void finishTask(ssMcPool *p, Slot *sl, const char *why)
{
	SlotTask t = sl->t[0];
	for (int i = 1; i < sl->busy; ++i) sl->t[i - 1] = sl->t[i];
	sl->busy--;
	if (sl->busy > 0) sl->t[0].start = ssMcCampaign_Now();
	const ResultHead *h = (const ResultHead *)sl->buf;
	int rc;
	if (why) {
		size_t len = 0;
		unsigned char *out = p->kind->failed(p->kind->context, t.task, t.in, t.inLen, why, &len);
		rc = p->done(p->doneContext, t.task, out, len);
		free(out);
	} else {
		rc = p->done(p->doneContext, t.task, sl->buf + sizeof *h, (size_t)h->len);
	}
	free(t.in);
	if (rc != 0 && p->doneRc == 0) p->doneRc = rc;
}

/* sl's worker is gone (reaped): its running task failed (why), and the tasks that waited
 * for it go to a new worker, as if just started there; if none can be started they fail. */
static void workerLost(ssMcPool *p, Slot *sl, const char *why)
{
	sl->len = 0;
	if (sl->busy == 0) return;
	finishTask(p, sl, why);
	if (sl->busy == 0) return;
	int resent = spawnWorker(p, sl) == 0;
	for (int i = 0; i < sl->busy && resent; ++i) resent = sendCommand(sl, sl->t[i].task, sl->t[i].in, sl->t[i].inLen) == 0;
	if (resent) {
		sl->t[0].start = ssMcCampaign_Now();
		return;
	}
	if (sl->pid > 0) {
		kill(sl->pid, SIGKILL);
		reapWorker(sl);
	}
	char lost[300];
	snprintf(lost, sizeof lost, "no worker could take the run after %s", why);
	while (sl->busy > 0) finishTask(p, sl, lost);
}

/* Why a worker that ended took its task with it (its wait status). */
static void deathReason(int status, int gotAll, char *why, size_t size)
{
	if (WIFSIGNALED(status))
		snprintf(why, size, "worker crashed: signal %d (%s)", WTERMSIG(status), strsignal(WTERMSIG(status)));
	else if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
		snprintf(why, size, "worker exited with status %d", WEXITSTATUS(status));
	else
		snprintf(why, size, "worker sent an incomplete result");
	(void)gotAll;
}

static int readSlot(ssMcPool *p, Slot *sl)
{
	/* room for a 64 KiB read */
	if (SS_GROW_SIZE(sl->buf, sl->cap, sl->len + 65536, 262144) != 0) return -1;
	ssize_t r = read(sl->resFd, sl->buf + sl->len, sl->cap - sl->len);
	if (r < 0 && (errno == EINTR || errno == EAGAIN)) return 0;
	if (r <= 0) { /* the worker died: its running task (if any) failed */
		int status = reapWorker(sl);
		char why[256];
		deathReason(status, 0, why, sizeof why);
		workerLost(p, sl, why);
		return 0;
	}
	sl->len += (size_t)r;
	/* the complete results in the buffer, in order (a worker holding a second task may have
	 * sent its result right after the first's) */
	while (sl->len >= sizeof(ResultHead)) {
		ResultHead h;
		memcpy(&h, sl->buf, sizeof h);
		if (!sl->busy || h.magic != POOL_MAGIC || h.task != sl->t[0].task || h.len < 0) {
			/* garbage, or a result for no task: stop this worker */
			kill(sl->pid, SIGKILL);
			reapWorker(sl);
			workerLost(p, sl, "worker sent a malformed result");
			return 0;
		}
		size_t need = sizeof h + (size_t)h.len;
		if (sl->len < need) break;
		finishTask(p, sl, NULL);
		memmove(sl->buf, sl->buf + need, sl->len - need);
		sl->len -= need;
	}
	return 0; /* poll again before reading more: keeps every worker moving */
}

int ssMcPool_Wait(ssMcPool *p, double maxWait)
{
	int np = 0;
	double now = ssMcCampaign_Now(), wait = maxWait;
	for (int j = 0; j < p->J; ++j) {
		Slot *sl = &p->slots[j];
		if (!sl->busy) continue;
		if (p->runTimeout > 0.0) {
			double left = sl->t[0].start + p->runTimeout - now;
			if (left < wait) wait = left > 0.0 ? left : 0.0;
		}
		p->pfd[np].fd = sl->resFd;
		p->pfd[np].events = POLLIN;
		p->pfd[np].revents = 0;
		p->who[np++] = j;
	}
	if (np == 0) return 0;
	int pr = poll(p->pfd, (nfds_t)np, (int)(wait * 1000.0) + (wait > 0.0));
	if (pr < 0 && errno != EINTR) return -1;
	for (int i = 0; i < np && pr > 0; ++i)
		if (p->pfd[i].revents & (POLLIN | POLLHUP | POLLERR)) readSlot(p, &p->slots[p->who[i]]);
	if (p->runTimeout > 0.0) {
		now = ssMcCampaign_Now();
		for (int j = 0; j < p->J; ++j) {
			Slot *sl = &p->slots[j];
			if (!sl->busy || now - sl->t[0].start <= p->runTimeout) continue;
			kill(sl->pid, SIGKILL);
			reapWorker(sl);
			char why[128];
			snprintf(why, sizeof why, "timed out after %g s of wall time (worker killed)", p->runTimeout);
			workerLost(p, sl, why);
		}
	}
	int rc = p->doneRc;
	p->doneRc = 0;
	return rc;
}

void ssMcPool_Destroy(ssMcPool *p)
{
	if (!p) return;
	for (int j = 0; p->slots && j < p->J; ++j) {
		Slot *sl = &p->slots[j];
		if (sl->pid > 0) {
			kill(sl->pid, SIGKILL);
			reapWorker(sl);
		}
		free(sl->buf);
		for (int i = 0; i < sl->busy; ++i) free(sl->t[i].in);
	}
	free(p->slots);
	free(p->pfd);
	free(p->who);
	free(p);
}
