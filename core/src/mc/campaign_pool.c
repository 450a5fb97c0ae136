/*
 * The campaign's worker processes: `jobs` forked workers, each kept for many runs (a fork per
 * run cost more than a run). The driver sends a worker a run index over its command pipe; the
 * worker applies run i's sample to its copy of the scenario, simulates, and sends back over
 * its result pipe the runs.csv row and the envelope samples. A worker that crashes, exits
 * early or exceeds the run timeout costs its run only (a failed row); a new worker takes its
 * place.
 */
#include "mc/campaign.h"

#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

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

/* The worker: runs indices from cmdFd until EOF, one result message each on resFd. */
static void workerLoop(Campaign *c, int cmdFd, int resFd)
{
	Envelope *e = &c->env;
	size_t n = (size_t)e->T * (size_t)e->K;
	EnvRec er;
	er.e = e;
	er.map = malloc((size_t)e->K * sizeof *er.map);
	er.data = malloc((n ? n : 1) * sizeof *er.data);
	er.seen = calloc((size_t)e->T, 1);
	if (!er.map || !er.data || !er.seen) _exit(70);
	int64_t index;
	while (ssMcCampaign_ReadAll(cmdFd, &index, sizeof index) == 0 && index >= 0) {
		er.timeCol = -1;
		er.lastK = -1;
		er.lastOff = HUGE_VAL;
		for (size_t i = 0; i < n; ++i) er.data[i] = NAN;
		memset(er.seen, 0, (size_t)e->T);
		ssRecorder rec = {&er, ssMcEnvelope_Header, ssMcEnvelope_Row, 1}; /* the envelope needs no plugin channels */
		ssRunOutcome out;
		char *row = NULL;
		ssDiag d;
		ssDiag_Init(&d);
		int rc = ssMc_RunOneSampled(c->s, c->opt->seed, (long)index, c->N, c->opt->sampling, &rec, e->dt, &out,
		                            &row, &d);
		if (rc != 0 || !row) {
			char msg[512];
			snprintf(msg, sizeof msg, "%s",
			         d.count > 0 && d.items[0].message ? d.items[0].message : "run could not start");
			double *vals = malloc((size_t)(c->s->dispersionCount + 1) * sizeof *vals);
			if (!vals) _exit(70);
			ssDiag tmp;
			ssDiag_Init(&tmp);
			if (ssMc_Draw(c->s, c->opt->seed, (long)index, c->N, c->opt->sampling, vals, &tmp) != 0)
				for (int k = 0; k < c->s->dispersionCount; ++k) vals[k] = NAN;
			ssDiag_Free(&tmp);
			free(row);
			row = ssMc_FormatRow(c->s, (long)index, vals, NULL, NULL, msg);
			free(vals);
			out.status = SS_RUN_FAILED;
		}
		ssDiag_Free(&d);
		MsgHead h;
		memset(&h, 0, sizeof h);
		h.magic = MSG_MAGIC;
		h.index = index;
		h.ok = out.status == SS_RUN_OK;
		h.rowLen = (int32_t)strlen(row);
		h.envCount = h.ok ? (int64_t)n : 0;
		if (ssMcCampaign_WriteAll(resFd, &h, sizeof h) != 0 || ssMcCampaign_WriteAll(resFd, row, (size_t)h.rowLen) != 0 ||
		    (h.envCount && ssMcCampaign_WriteAll(resFd, er.data, n * sizeof *er.data) != 0))
			_exit(71);
		free(row);
	}
	_exit(0);
}

static int spawnWorker(Campaign *c, Slot *sl)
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
		if (c->runsFd >= 0) close(c->runsFd);
		for (int j = 0; j < c->J; ++j)
			if (c->slots[j].pid > 0) {
				close(c->slots[j].cmdFd);
				close(c->slots[j].resFd);
			}
		signal(SIGPIPE, SIG_DFL);
		/* Ctrl-C reaches the whole process group: the driver alone decides (it kills us) */
		signal(SIGINT, SIG_IGN);
		signal(SIGTERM, SIG_DFL);
		workerLoop(c, cmd[0], res[1]);
		_exit(0);
	}
	close(cmd[0]);
	close(res[1]);
	sl->pid = pid;
	sl->cmdFd = cmd[1];
	sl->resFd = res[0];
	sl->busy = 0;
	sl->len = 0;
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

static int startRun(Campaign *c, Slot *sl, long index)
{
	for (int attempt = 0; attempt < 2; ++attempt) {
		if (sl->pid == 0 && spawnWorker(c, sl) != 0) return -1;
		int64_t i64 = index;
		if (ssMcCampaign_WriteAll(sl->cmdFd, &i64, sizeof i64) == 0) {
			sl->busy = 1;
			sl->index = index;
			sl->start = ssMcCampaign_Now();
			sl->len = 0;
			return 0;
		}
		reapWorker(sl); /* it died while idle: take a new one */
	}
	return -1;
}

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

/* A run ended: its complete message arrived (status -1), or its worker died or was killed
 * (status from waitpid, or killedWhy). Turns it into a pending result. */
static void finishRun(Campaign *c, Slot *sl, int status, const char *killedWhy)
{
	sl->busy = 0;
	Pending *p = &c->pend[sl->index % c->W];
	memset(p, 0, sizeof *p);
	char why[256] = "";
	const MsgHead *h = (const MsgHead *)sl->buf;
	int complete = sl->len >= sizeof *h && h->magic == MSG_MAGIC && h->index == sl->index &&
	               sl->len == sizeof *h + (size_t)h->rowLen + (size_t)h->envCount * sizeof(double);
	if (killedWhy)
		snprintf(why, sizeof why, "%s", killedWhy);
	else if (status >= 0 && WIFSIGNALED(status))
		snprintf(why, sizeof why, "worker crashed: signal %d (%s)", WTERMSIG(status),
		         strsignal(WTERMSIG(status)));
	else if (status >= 0 && WIFEXITED(status) && WEXITSTATUS(status) != 0)
		snprintf(why, sizeof why, "worker exited with status %d", WEXITSTATUS(status));
	else if (!complete)
		snprintf(why, sizeof why, "worker sent an incomplete result");
	if (why[0]) {
		p->row = failedRow(c, sl->index, why);
		p->ok = 0;
	} else {
		p->row = malloc((size_t)h->rowLen + 1);
		if (p->row) {
			memcpy(p->row, sl->buf + sizeof *h, (size_t)h->rowLen);
			p->row[h->rowLen] = 0;
		}
		p->ok = h->ok;
		if (h->envCount == (int64_t)c->env.T * c->env.K && h->envCount > 0) {
			p->env = malloc((size_t)h->envCount * sizeof(double));
			if (p->env)
				memcpy(p->env, sl->buf + sizeof *h + (size_t)h->rowLen,
				       (size_t)h->envCount * sizeof(double));
		}
	}
	p->filled = 1;
	sl->len = 0;
}

static int readSlot(Campaign *c, Slot *sl)
{
	if (sl->cap - sl->len < 65536) {
		size_t cap = sl->cap ? sl->cap * 2 : 262144;
		unsigned char *b = realloc(sl->buf, cap);
		if (!b) return -1;
		sl->buf = b;
		sl->cap = cap;
	}
	ssize_t r = read(sl->resFd, sl->buf + sl->len, sl->cap - sl->len);
	if (r < 0 && (errno == EINTR || errno == EAGAIN)) return 0;
	if (r <= 0) { /* the worker died: its run (if any) failed */
		int status = reapWorker(sl);
		if (sl->busy) finishRun(c, sl, status, NULL);
		return 0;
	}
	sl->len += (size_t)r;
	const MsgHead *h = (const MsgHead *)sl->buf;
	if (sl->busy && sl->len >= sizeof *h) {
		size_t need = sizeof *h + (size_t)(h->rowLen > 0 ? h->rowLen : 0) +
		              (size_t)(h->envCount > 0 ? h->envCount : 0) * sizeof(double);
		if (h->magic != MSG_MAGIC || sl->len > need) { /* garbage: stop this worker */
			kill(sl->pid, SIGKILL);
			reapWorker(sl);
			finishRun(c, sl, -1, "worker sent a malformed result");
		} else if (sl->len == need) {
			finishRun(c, sl, -1, NULL);
		}
	}
	return 0; /* poll again before reading more: keeps every worker moving */
}

static void killAll(Campaign *c)
{
	for (int j = 0; j < c->J; ++j) {
		Slot *sl = &c->slots[j];
		if (sl->pid <= 0) continue;
		kill(sl->pid, SIGKILL);
		reapWorker(sl);
		sl->busy = 0;
	}
}

int ssMcPool_Run(Campaign *c)
{
	struct pollfd *pfd = calloc((size_t)c->J, sizeof *pfd);
	int *who = calloc((size_t)c->J, sizeof *who);
	if (!pfd || !who) {
		free(pfd);
		free(who);
		return -1;
	}
	int rc = 0;
	for (;;) {
		/* start runs on free slots, never more than W ahead of the next row to write */
		for (int j = 0; j < c->J; ++j) {
			Slot *sl = &c->slots[j];
			if (sl->busy || c->dispatch >= c->N || c->dispatch >= c->next + c->W) continue;
			if (startRun(c, sl, c->dispatch) != 0) {
				ssDiag_Add(c->diag, SS_DIAG_ERROR, NULL, 0, 0, NULL,
				           "cannot start a worker process: %s", strerror(errno));
				rc = -1;
				goto done;
			}
			c->dispatch++;
		}
		int f = ssMcCampaign_FlushReady(c);
		if (f != 0) {
			rc = f < 0 ? -1 : 1;
			goto done;
		}
		if (ssMcInterruptSignal) {
			rc = 2;
			goto done;
		}
		ssMcProgress_Draw(c, 0);
		if (c->next >= c->N) break;
		int np = 0;
		double now = ssMcCampaign_Now(), wait = 0.25;
		for (int j = 0; j < c->J; ++j) {
			Slot *sl = &c->slots[j];
			if (!sl->busy) continue;
			if (c->opt->runTimeout > 0.0) {
				double left = sl->start + c->opt->runTimeout - now;
				if (left < wait) wait = left > 0.0 ? left : 0.0;
			}
			pfd[np].fd = sl->resFd;
			pfd[np].events = POLLIN;
			pfd[np].revents = 0;
			who[np++] = j;
		}
		if (np == 0) continue; /* results pending flush only: loop starts more */
		int pr = poll(pfd, (nfds_t)np, (int)(wait * 1000.0) + 1);
		if (pr < 0 && errno != EINTR) {
			rc = -1;
			goto done;
		}
		for (int i = 0; i < np && pr > 0; ++i)
			if (pfd[i].revents & (POLLIN | POLLHUP | POLLERR)) readSlot(c, &c->slots[who[i]]);
		if (c->opt->runTimeout > 0.0) {
			now = ssMcCampaign_Now();
			for (int j = 0; j < c->J; ++j) {
				Slot *sl = &c->slots[j];
				if (!sl->busy || now - sl->start <= c->opt->runTimeout) continue;
				kill(sl->pid, SIGKILL);
				reapWorker(sl);
				char why[128];
				snprintf(why, sizeof why, "timed out after %g s of wall time (worker killed)",
				         c->opt->runTimeout);
				finishRun(c, sl, -1, why);
			}
		}
	}
done:
	killAll(c);
	free(pfd);
	free(who);
	return rc;
}
