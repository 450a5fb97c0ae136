/*
 * The Monte Carlo campaign driver. Runs are tasks (mc/campaign_task.c) handed out by index,
 * one at a time, to whichever has room: this process's `jobs` worker processes
 * (mc/campaign_pool.c) and, under mpirun, the other ranks' workers (mc/campaign_ranks.c).
 * Each result is the runs.csv row and the envelope samples. The driver writes the rows in
 * index order (one write() per whole row, an fsync at most once a second), accumulates
 * the envelope in index order, and checkpoints the envelope atomically after such an fsync,
 * so a campaign killed at any moment resumes to the same files, and nothing
 * depends on which worker or rank ran a run. A worker that crashes, exits early or exceeds
 * the run timeout costs its run only (a failed row); a new worker takes its place.
 * summary.json is computed from runs.csv alone at the end (mc/summary.c).
 * The parts live in their own files (mc/campaign.h lists them).
 */
#include "mc/campaign.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "output/runfolder.h"
#include "util/fsutil.h"

volatile sig_atomic_t ssMcInterruptSignal;

void ssMc_OnInterrupt(int sig) { ssMcInterruptSignal = sig; }

int ssMc_InterruptSignal(void) { return (int)ssMcInterruptSignal; }

double ssMcCampaign_Now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int ssMcCampaign_WriteAll(int fd, const void *data, size_t n)
{
	const char *p = data;
	while (n > 0) {
		ssize_t w = write(fd, p, n);
		if (w < 0) {
			if (errno == EINTR) continue;
			return -1;
		}
		p += w;
		n -= (size_t)w;
	}
	return 0;
}

/* Is a row a failed one? ("index,failed,...") */
int ssMcCampaign_RowFailed(const char *row)
{
	const char *c = strchr(row, ',');
	return c && strncmp(c + 1, "failed", 6) == 0;
}

int ssMcCampaign_FlushReady(Campaign *c)
{
	while (c->next < c->N && c->pend[c->next % c->W].filled) {
		Pending *p = &c->pend[c->next % c->W];
		long index = c->next;
		if (!p->row) {
			ssDiag_Add(c->diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory at run %ld", index);
			return -1;
		}
		if (index < c->replayEnd) {
			/* already in runs.csv (resumed): compare, and feed the envelope */
			char *line = NULL;
			size_t cap = 0;
			ssize_t got = c->replayFp ? getline(&line, &cap, c->replayFp) : -1;
			if (got < 0 || strcmp(line, p->row) != 0) {
				if (c->mismatches++ < 5)
					ssMessage_Send(&c->opt->log, SS_MESSAGE_WARNING,
					               "run %ld does not replay its runs.csv row identically", index);
			}
			free(line);
		} else {
			if (ssMcCampaign_WriteAll(c->runsFd, p->row, strlen(p->row)) != 0) {
				ssDiag_Add(c->diag, SS_DIAG_ERROR, c->runsPath, 0, 0, NULL, "cannot write: %s",
				           strerror(errno));
				return -1;
			}
			c->rowsThisRun++;
		}
		if (ssMcCampaign_RowFailed(p->row)) c->failedSoFar++;
		if (p->ok && p->env) {
			ssMcEnvelope_Add(&c->env, p->env, index);
		}
		free(p->row);
		free(p->env);
		memset(p, 0, sizeof *p);
		c->next++;
		/* Durability by time: runs.csv is fsynced (and the checkpoint replaced, when it
		 * covers at least ckptEvery more runs) once SS_MC_SYNC_SECONDS have passed since the
		 * last time, and at the end. A killed process loses nothing (every row is written at
		 * once); a machine that loses power loses at most that last second of rows, and a
		 * resume replays at most the runs since the checkpoint. Each fsync stalls the driver
		 * for milliseconds to tens of them, longer than a run: done every 64 rows, they cost
		 * a 1000-run paper_cold campaign 37 fsyncs and 0.16 s of its 1.7 s. */
		double now = ssMcCampaign_Now();
		if (c->next == c->N || now - c->syncedAt >= SS_MC_SYNC_SECONDS) {
			int ckpt = c->next == c->N || c->next - c->ckptNext >= c->ckptEvery;
			if (fsync(c->runsFd) != 0 || (ckpt && ssMcCheckpoint_Write(c, c->next, 1) != 0)) {
				ssDiag_Add(c->diag, SS_DIAG_ERROR, c->ckptPath, 0, 0, NULL,
				           "cannot write the checkpoint: %s", strerror(errno));
				return -1;
			}
			if (ckpt) c->ckptNext = c->next;
			c->syncedAt = ssMcCampaign_Now();
		}
		if (c->opt->stopAfter > 0 && c->rowsThisRun >= c->opt->stopAfter) return 1;
	}
	return 0;
}

/* Hands run indices to this process's workers and to the other ranks (dynamically: whoever
 * has room takes the next index), never more than W ahead of the next row to write, and
 * writes the rows in index order as they complete. 0 done, 1 stopped after opt->stopAfter
 * rows, 2 interrupted, -1 failure (diag). */
static int campaignLoop(Campaign *c)
{
	int rc = 0;
	for (;;) {
		while (c->dispatch < c->N && c->dispatch < c->next + c->W) {
			int r;
			if (c->pool && ssMcPool_Idle(c->pool) > 0)
				r = ssMcPool_Start(c->pool, c->dispatch, NULL, 0);
			else if (c->pool && !c->ranks && ssMcPool_QueueRoom(c->pool) > 0 &&
			         c->N - c->dispatch > ssMcPool_Workers(c->pool))
				/* a second run waits in a busy worker's pipe, so that no worker waits for the
				 * driver between runs (a row write, an fsync, the checkpoint); not for the last
				 * runs, which go to whichever worker is idle first */
				r = ssMcPool_StartQueued(c->pool, c->dispatch, NULL, 0);
			else if (c->ranks && ssMcRanks_Idle(c->ranks) > 0)
				r = ssMcRanks_Start(c->ranks, c->dispatch, NULL, 0);
			else
				break;
			if (r != 0) {
				if (ssMcInterruptSignal) return 2; /* under mpirun: a signalled rank is gone */
				ssDiag_Add(c->diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "cannot start a worker process: %s",
				           strerror(errno));
				return -1;
			}
			c->dispatch++;
		}
		int f = ssMcCampaign_FlushReady(c);
		if (f != 0) return f < 0 ? -1 : 1;
		if (ssMcInterruptSignal) return 2;
		ssMcProgress_Draw(c, 0);
		if (c->next >= c->N) break;
		int busy = c->pool ? ssMcPool_Busy(c->pool) : 0;
		if (c->ranks && ssMcRanks_Wait(c->ranks, busy ? 0.0 : 0.25) != 0) return ssMcInterruptSignal ? 2 : -1;
		/* with ranks, the pipes are polled briefly so that their results keep flowing too */
		if (busy && ssMcPool_Wait(c->pool, c->ranks ? 0.001 : 0.25) < 0) {
			ssDiag_Add(c->diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "waiting for the workers: %s", strerror(errno));
			return -1;
		}
	}
	return rc;
}

static int fileExists(const char *path)
{
	struct stat st;
	return stat(path, &st) == 0;
}

void ssMc_DefaultOptions(ssMcOptions *opt, const ssScenario *s)
{
	memset(opt, 0, sizeof *opt);
	opt->runs = s && s->mcRuns > 0 ? s->mcRuns : 1000;
	opt->seed = s ? s->mcSeed : 0;
	opt->sampling = s ? s->mcSampling : SS_SAMPLING_MC;
	opt->runTimeout = s && s->mcRunTimeout > 0.0 ? s->mcRunTimeout : 0.0;
	opt->jobs = 0;
	opt->outDir = "mc";
	opt->progress = -1;
	opt->log = ssMessage_DefaultLog();
	opt->report = NULL;
}

int ssMc_RunCampaign(const ssScenario *s, const ssMcOptions *opt, ssMcResult *res, ssDiag *diag)
{
	memset(res, 0, sizeof *res);
	double tStart = ssMcCampaign_Now();
	if (ssMcInterruptSignal) { /* an earlier campaign of this process was interrupted: stop all */
		res->interruptSignal = (int)ssMcInterruptSignal;
		return 2;
	}
	Campaign c;
	memset(&c, 0, sizeof c);
	c.s = s;
	c.opt = opt;
	c.diag = diag;
	c.N = opt->runs;
	c.runsFd = -1;
	if (c.N < 1) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "the number of runs must be positive");
		return -1;
	}
	long cores = sysconf(_SC_NPROCESSORS_ONLN);
	c.J = opt->jobs > 0 ? opt->jobs : (cores > 0 ? (int)cores : 1);
	if (c.J > 256) c.J = 256;
	c.progress = opt->progress < 0 ? isatty(2) : opt->progress;
	if (ssMkdirP(opt->outDir) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, opt->outDir, 0, 0, NULL, "cannot create the folder: %s",
		           strerror(errno));
		return -1;
	}
	/* one writer per folder: a second campaign (--resume, --overwrite) or run is refused */
	int lockFd = ssLockResultFolder(opt->outDir, diag);
	if (lockFd < 0) return -1;
	c.runsPath = ssPathJoin(opt->outDir, "runs.csv");
	c.ckptPath = ssPathJoin(opt->outDir, ".envelope.ckpt");
	c.envPath = ssPathJoin(opt->outDir, "envelope.csv");
	c.summaryPath = ssPathJoin(opt->outDir, "summary.json");
	char *header = ssMc_RunsHeader(s);
	int rc = -1;
	if (!c.runsPath || !c.ckptPath || !c.envPath || !c.summaryPath || !header ||
	    ssMcEnvelope_Init(&c.env, s) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory");
		goto out;
	}
	/* the envelope's percentiles: exact, from the extreme values of each cell (their count
	 * grows with the runs: 0.135 % of them), within a stated memory limit */
	double tailBytes = 0;
	int tails = ssMcEnvelope_InitTails(&c.env, c.N, SS_MC_ENVELOPE_TAIL_LIMIT, &tailBytes);
	if (tails < 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory for the envelope's percentiles (%.0f MB)",
		           tailBytes / 1e6);
		goto out;
	}
	if (tails > 0)
		ssDiag_Add(diag, SS_DIAG_WARNING, NULL, 0, 0, NULL,
		           "envelope.csv has no p0.135/p99.865 columns: for %ld runs at %d times of %d quantities they would "
		           "take %.0f MB, over the limit of %.0f MB (a coarser monte_carlo.envelope_step or fewer runs per "
		           "campaign brings it under); its min/max and mean -+ 3 sd columns are kept",
		           c.N, c.env.T, c.env.K, tailBytes / 1e6, (double)SS_MC_ENVELOPE_TAIL_LIMIT / 1e6);
	/* a checkpoint carries the tails: beyond a chunk's worth of 4 kB per run, checkpoints
	 * come every several chunks (a resume then replays at most that many runs) so that
	 * checkpointing writes at most about 4 kB per run whatever the campaign's size */
	double ckptBytes = (double)c.env.T * c.env.K * ((double)c.env.tailCap * 2.0 * sizeof(double) + 4.0);
	double chunks = ceil(ckptBytes / (4096.0 * SS_MC_CHUNK));
	c.ckptEvery = SS_MC_CHUNK * (long)(chunks > 1 ? chunks : 1);
	ssMcCampaign_TaskKind(&c, &c.kind);
	/* under mpirun the other ranks serve this campaign (they load the scenario themselves) */
	ssMcRanksBegin b;
	memset(&b, 0, sizeof b);
	b.type = SS_MC_TASK_RUN;
	b.jobs = opt->jobs;
	b.seed = opt->seed;
	b.runs = c.N;
	b.sampling = (int32_t)opt->sampling;
	b.envT = c.env.T;
	b.envK = c.env.K;
	b.dispersions = s->dispersionCount;
	b.runTimeout = opt->runTimeout;
	memcpy(b.hash, s->hash, sizeof b.hash);
	int refused = 0;
	c.ranks = ssMcRanks_Begin(&b, s, ssMcCampaign_Accept, &c, &refused, diag);
	if (refused) goto out;
	int localJobs = c.J;
	if (c.ranks) localJobs = opt->rootJobs > 0 ? opt->rootJobs : opt->rootJobs < 0 ? 0 : c.J;
	if (localJobs > 256) localJobs = 256;
	/* the window of runs started ahead of the next row to write: room for every worker */
	c.W = 4 * localJobs + 2 * (c.ranks ? ssMcRanks_Idle(c.ranks) : 0) + 16;
	c.pend = calloc((size_t)c.W, sizeof *c.pend);
	if (localJobs > 0) {
		/* the geometry's shapes built before the workers are forked: they inherit them (STL
		 * meshes read once per campaign); a failure is left to the runs, which report it */
		(void)ssSimulate_Prepare(s, NULL);
		c.pool = ssMcPool_Create(localJobs, opt->runTimeout, &c.kind, ssMcCampaign_Accept, &c);
	}
	if (!c.pend || (localJobs > 0 && !c.pool)) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory");
		goto out;
	}
	if (opt->resume && fileExists(c.runsPath)) {
		if (ssMcCheckpoint_Resume(&c, header) != 0) goto out;
	} else {
		if (fileExists(c.runsPath) && !opt->overwrite) {
			ssDiag_Add(diag, SS_DIAG_ERROR, c.runsPath, 0, 0, NULL,
			           "a campaign exists in this folder: use --resume to continue it or "
			           "--overwrite to replace it");
			goto out;
		}
		unlink(c.runsPath);
		unlink(c.ckptPath);
		unlink(c.envPath);
		unlink(c.summaryPath);
		/* the header and the first checkpoint (the settings, no runs) unsynced: the first
		 * timed sync covers them, and a resume without them starts from run 0 anyway */
		c.runsFd = open(c.runsPath, O_WRONLY | O_APPEND | O_CREAT | O_TRUNC, 0666);
		if (c.runsFd >= 0 && (ssMcCampaign_WriteAll(c.runsFd, header, strlen(header)) != 0 ||
		                      ssMcCheckpoint_Write(&c, 0, 0) != 0)) {
			ssDiag_Add(diag, SS_DIAG_ERROR, c.runsPath, 0, 0, NULL, "cannot write: %s",
			           strerror(errno));
			goto out;
		}
	}
	if (c.runsFd < 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, c.runsPath, 0, 0, NULL, "cannot open: %s", strerror(errno));
		goto out;
	}
	c.t0 = c.syncedAt = ssMcCampaign_Now();
	c.ckptNext = c.next;
	/* a write to a worker that just died must fail with EPIPE, not kill the driver */
	void (*oldPipe)(int) = signal(SIGPIPE, SIG_IGN);
	/* no SA_RESTART: the signal wakes the driver's poll() */
	struct sigaction onSig, oldInt, oldTerm;
	memset(&onSig, 0, sizeof onSig);
	onSig.sa_handler = ssMc_OnInterrupt;
	sigemptyset(&onSig.sa_mask);
	sigaction(SIGINT, &onSig, &oldInt);
	sigaction(SIGTERM, &onSig, &oldTerm);
	int lr = campaignLoop(&c);
	if (lr == 2 && opt->interrupted) opt->interrupted(opt->interruptedContext, c.next, (int)ssMcInterruptSignal);
	/* the workers and ranks stop before the files are finished (nothing more to run) */
	ssMcPool_Destroy(c.pool);
	c.pool = NULL;
	ssMcRanks_End(c.ranks);
	c.ranks = NULL;
	sigaction(SIGINT, &oldInt, NULL);
	sigaction(SIGTERM, &oldTerm, NULL);
	signal(SIGPIPE, oldPipe);
	if (c.replayFp) fclose(c.replayFp);
	c.replayFp = NULL;
	if (fsync(c.runsFd) != 0) lr = -1;
	if (lr != 0) {
		ssMcProgress_Draw(&c, 1);
		if (lr == 1) { /* stopped on purpose (testing) */
			res->runs = c.next;
			rc = 1;
		} else if (lr == 2) { /* interrupted: keep every whole row written so far */
			res->runs = c.next;
			res->interruptSignal = (int)ssMcInterruptSignal;
			rc = ssMcCheckpoint_Write(&c, c.next, 1) == 0 ? 2 : -1;
			if (rc < 0)
				ssDiag_Add(diag, SS_DIAG_ERROR, c.ckptPath, 0, 0, NULL, "cannot write the checkpoint: %s",
				           strerror(errno));
		}
		goto out;
	}
	ssMcProgress_Draw(&c, 1);
	if (c.mismatches > 0)
		ssMessage_Send(&opt->log, SS_MESSAGE_WARNING,
		               "%ld resumed runs did not replay identically (plugins or build changed?)",
		               c.mismatches);
	if (ssMcEnvelope_WriteCsv(&c.env, s, c.envPath, diag) != 0) goto out;
	close(c.runsFd);
	c.runsFd = -1;
	if (ssMc_WriteSummary(s, opt, c.runsPath, c.summaryPath, res, diag) != 0) goto out;
	rc = 0;
out:
	if (c.runsFd >= 0) close(c.runsFd);
	if (c.replayFp) fclose(c.replayFp);
	for (int i = 0; c.pend && i < c.W; ++i) {
		free(c.pend[i].row);
		free(c.pend[i].env);
	}
	ssMcPool_Destroy(c.pool);
	ssMcRanks_End(c.ranks);
	free(c.pend);
	free(header);
	ssMcEnvelope_Free(&c.env);
	free(c.runsPath);
	free(c.ckptPath);
	free(c.envPath);
	free(c.summaryPath);
	close(lockFd);
	res->seconds = ssMcCampaign_Now() - tStart;
	return rc;
}
