/*
 * The Monte Carlo campaign driver. `jobs` forked worker processes, each kept for many runs
 * (a fork per run cost more than a run): the driver sends a worker a run index over its
 * command pipe; the worker applies run i's sample to its copy of the scenario, simulates,
 * and sends back over its result pipe the runs.csv row and the envelope samples. The driver writes the rows in
 * index order (one write() per whole row, fsync per chunk of SS_MC_CHUNK rows), accumulates
 * the envelope in index order, and checkpoints the envelope atomically at every chunk
 * boundary, so a campaign killed at any moment resumes to the same files. A child that
 * crashes, exits early or exceeds the run timeout costs its run only (a failed row); a new
 * worker takes its place.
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

static void onInterrupt(int sig) { ssMcInterruptSignal = sig; }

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
					fprintf(stderr, "stagesep mc: warning: run %ld does not replay its runs.csv row identically\n",
					        index);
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
			long n = (long)c->env.T * c->env.K;
			for (long i = 0; i < n; ++i) ssMoments_Add(&c->env.acc[i], p->env[i], index);
		}
		free(p->row);
		free(p->env);
		memset(p, 0, sizeof *p);
		c->next++;
		if (c->next % SS_MC_CHUNK == 0 || c->next == c->N) {
			if (fsync(c->runsFd) != 0 || ssMcCheckpoint_Write(c, c->next) != 0) {
				ssDiag_Add(c->diag, SS_DIAG_ERROR, c->ckptPath, 0, 0, NULL,
				           "cannot write the checkpoint: %s", strerror(errno));
				return -1;
			}
		}
		if (c->opt->stopAfter > 0 && c->rowsThisRun >= c->opt->stopAfter) return 1;
	}
	return 0;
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
	opt->report = NULL;
}

int ssMc_RunCampaign(ssScenario *s, const ssMcOptions *opt, ssMcResult *res, ssDiag *diag)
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
	c.W = 4 * c.J + 16;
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
	c.pend = calloc((size_t)c.W, sizeof *c.pend);
	c.slots = calloc((size_t)c.J, sizeof *c.slots);
	char *header = ssMc_RunsHeader(s);
	int rc = -1;
	if (!c.runsPath || !c.ckptPath || !c.envPath || !c.summaryPath || !c.pend || !c.slots ||
	    !header || ssMcEnvelope_Init(&c.env, s) != 0) {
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
		c.runsFd = open(c.runsPath, O_WRONLY | O_APPEND | O_CREAT | O_TRUNC, 0666);
		if (c.runsFd >= 0 && (ssMcCampaign_WriteAll(c.runsFd, header, strlen(header)) != 0 ||
		                      fsync(c.runsFd) != 0 || ssMcCheckpoint_Write(&c, 0) != 0)) {
			ssDiag_Add(diag, SS_DIAG_ERROR, c.runsPath, 0, 0, NULL, "cannot write: %s",
			           strerror(errno));
			goto out;
		}
	}
	if (c.runsFd < 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, c.runsPath, 0, 0, NULL, "cannot open: %s", strerror(errno));
		goto out;
	}
	c.t0 = ssMcCampaign_Now();
	/* a write to a worker that just died must fail with EPIPE, not kill the driver */
	void (*oldPipe)(int) = signal(SIGPIPE, SIG_IGN);
	/* no SA_RESTART: the signal wakes the driver's poll() */
	struct sigaction onSig, oldInt, oldTerm;
	memset(&onSig, 0, sizeof onSig);
	onSig.sa_handler = onInterrupt;
	sigemptyset(&onSig.sa_mask);
	sigaction(SIGINT, &onSig, &oldInt);
	sigaction(SIGTERM, &onSig, &oldTerm);
	int lr = ssMcPool_Run(&c);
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
			rc = ssMcCheckpoint_Write(&c, c.next) == 0 ? 2 : -1;
			if (rc < 0)
				ssDiag_Add(diag, SS_DIAG_ERROR, c.ckptPath, 0, 0, NULL, "cannot write the checkpoint: %s",
				           strerror(errno));
		}
		goto out;
	}
	ssMcProgress_Draw(&c, 1);
	if (c.mismatches > 0)
		fprintf(stderr, "stagesep mc: warning: %ld resumed runs did not replay identically "
		        "(plugins or build changed?)\n", c.mismatches);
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
	for (int j = 0; c.slots && j < c.J; ++j) free(c.slots[j].buf);
	free(c.pend);
	free(c.slots);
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
