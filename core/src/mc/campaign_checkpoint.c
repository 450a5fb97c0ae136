/*
 * The campaign's checkpoint (.envelope.ckpt: the settings, the scenario hash and the envelope
 * accumulators over runs [0, next): the moments, then the tails when the campaign keeps them;
 * replaced atomically at most once a second and every c->ckptEvery runs at most: campaign.c) and
 * --resume: runs.csv read back and checked, a partial last row cut, the rows after the
 * checkpoint replayed for the envelope and compared.
 */
#include "mc/campaign.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "util/fsutil.h"

int ssMcCheckpoint_Write(Campaign *c, long next, int durable)
{
	ssAtomicFile af;
	FILE *fp = ssAtomic_Open(&af, c->ckptPath);
	if (!fp) return -1;
	CkptHead h;
	memset(&h, 0, sizeof h);
	memcpy(h.magic, CKPT_MAGIC, 8);
	h.seed = c->opt->seed;
	h.runs = c->N;
	h.sampling = (int32_t)c->opt->sampling;
	h.T = c->env.T;
	h.K = c->env.K;
	h.tailCap = c->env.tailCap;
	memcpy(h.hash, c->s->hash, sizeof h.hash);
	h.next = next;
	size_t n = (size_t)c->env.T * (size_t)c->env.K, nt = n * (size_t)c->env.tailCap;
	if (fwrite(&h, sizeof h, 1, fp) != 1 || fwrite(c->env.acc, sizeof *c->env.acc, n, fp) != n ||
	    (nt > 0 && (fwrite(c->env.tailN, sizeof *c->env.tailN, n, fp) != n ||
	                fwrite(c->env.tailLo, sizeof *c->env.tailLo, nt, fp) != nt ||
	                fwrite(c->env.tailHi, sizeof *c->env.tailHi, nt, fp) != nt))) {
		ssAtomic_Abort(&af);
		return -1;
	}
	return durable ? ssAtomic_Commit(&af) : ssAtomic_CommitUnsynced(&af);
}

int ssMcCheckpoint_ReadHead(const char *path, CkptHead *h, FILE **keep)
{
	FILE *fp = fopen(path, "rb");
	if (!fp) return -1;
	if (fread(h, sizeof *h, 1, fp) != 1 || memcmp(h->magic, CKPT_MAGIC, 8) != 0) {
		fclose(fp);
		return -2;
	}
	if (keep)
		*keep = fp;
	else
		fclose(fp);
	return 0;
}

/* Reads runs.csv for a resume: checks the header, counts whole rows (checking their
 * indices), cuts off a trailing partial line. Returns the row count or -1. */
static long scanRuns(Campaign *c, const char *header, long *offsetOfRow, long wantRow)
{
	FILE *fp = fopen(c->runsPath, "rb");
	if (!fp) return -1;
	char *line = NULL;
	size_t cap = 0;
	ssize_t got = getline(&line, &cap, fp);
	if (got < 0 || strcmp(line, header) != 0) {
		ssDiag_Add(c->diag, SS_DIAG_ERROR, c->runsPath, 1, 1, NULL,
		           "its header does not match this scenario's runs.csv columns: not resuming");
		free(line);
		fclose(fp);
		return -1;
	}
	long good = (long)got, rows = 0;
	*offsetOfRow = -1;
	while ((got = getline(&line, &cap, fp)) > 0) {
		if (line[got - 1] != '\n') break; /* partial last line */
		char *end = NULL;
		long idx = strtol(line, &end, 10);
		if (end == line || *end != ',' || idx != rows) {
			ssDiag_Add(c->diag, SS_DIAG_ERROR, c->runsPath, (int)(rows + 2), 1, NULL,
			           "row %ld has index %ld: not resuming", rows, idx);
			free(line);
			fclose(fp);
			return -1;
		}
		if (rows == wantRow) *offsetOfRow = good;
		good += (long)got;
		rows++;
	}
	if (rows == wantRow) *offsetOfRow = good;
	free(line);
	fclose(fp);
	struct stat st;
	if (stat(c->runsPath, &st) == 0 && st.st_size > good) {
		if (truncate(c->runsPath, (off_t)good) != 0) return -1; /* drop the partial row */
	}
	return rows;
}

/* --retry-failed: the first failed row of runs.csv (its index, and its byte offset in
 * *offset) and the number of failed rows; -1 when none is failed. */
static long firstFailedRow(const char *runsPath, long *offset, long *failedCount)
{
	FILE *fp = fopen(runsPath, "rb");
	*failedCount = 0;
	if (!fp) return -1;
	char *line = NULL;
	size_t cap = 0;
	ssize_t got = getline(&line, &cap, fp); /* the header */
	long pos = got > 0 ? (long)got : 0, index = 0, first = -1;
	while (got > 0 && (got = getline(&line, &cap, fp)) > 0) {
		if (ssMcCampaign_RowFailed(line)) {
			if (first < 0) {
				first = index;
				*offset = pos;
			}
			(*failedCount)++;
		}
		pos += (long)got;
		index++;
	}
	free(line);
	fclose(fp);
	return first;
}

int ssMcCheckpoint_Resume(Campaign *c, const char *header)
{
	long existing = 0, ckptNext = 0;
	CkptHead h;
	FILE *cf = NULL;
	int hr = ssMcCheckpoint_ReadHead(c->ckptPath, &h, &cf);
	if (hr == 0) {
		const char *why = NULL;
		if (memcmp(h.hash, c->s->hash, sizeof h.hash) != 0)
			why = "the scenario file changed since the campaign started";
		else if (h.seed != c->opt->seed)
			why = "the seed differs from the campaign's";
		else if (h.runs != c->N)
			why = "the number of runs differs from the campaign's";
		else if (h.sampling != (int32_t)c->opt->sampling)
			why = "the sampling method differs from the campaign's";
		else if (h.T != c->env.T || h.K != c->env.K)
			why = "the envelope layout differs";
		if (why) {
			ssDiag_Add(c->diag, SS_DIAG_ERROR, c->ckptPath, 0, 0, NULL, "cannot resume: %s "
			           "(campaign: seed %llu, %lld runs, sampling %s)", why,
			           (unsigned long long)h.seed, (long long)h.runs,
			           h.sampling == SS_SAMPLING_LHS ? "lhs" : "mc");
			fclose(cf);
			return -1;
		}
		size_t n = (size_t)c->env.T * (size_t)c->env.K, nt = n * (size_t)c->env.tailCap;
		/* unreadable accumulators, or tails of another size (a checkpoint written before
		 * the envelope kept them): rebuild the envelope from run 0 (the runs are replayed) */
		if (h.tailCap != c->env.tailCap || fread(c->env.acc, sizeof *c->env.acc, n, cf) != n ||
		    (nt > 0 && (fread(c->env.tailN, sizeof *c->env.tailN, n, cf) != n ||
		                fread(c->env.tailLo, sizeof *c->env.tailLo, nt, cf) != nt ||
		                fread(c->env.tailHi, sizeof *c->env.tailHi, nt, cf) != nt))) {
			ssMcEnvelope_Reset(&c->env);
			h.next = 0;
		}
		fclose(cf);
		ckptNext = (long)h.next;
	}
	long offset = -1;
	existing = scanRuns(c, header, &offset, ckptNext);
	if (existing < 0) return -1;
	if (existing > c->N) {
		ssDiag_Add(c->diag, SS_DIAG_ERROR, c->runsPath, 0, 0, NULL,
		           "has %ld rows, more than the campaign's %ld runs", existing, c->N);
		return -1;
	}
	if (c->opt->retryFailed) {
		/* Rows from the first failed one on are cut and run again: the envelope (a running
		 * sum in index order) then equals a campaign in which those runs succeeded, which
		 * costs the rows after it too (their envelope samples are not stored). */
		long cut = 0, failedCount = 0, first = firstFailedRow(c->runsPath, &cut, &failedCount);
		if (first >= 0) {
			if (truncate(c->runsPath, (off_t)cut) != 0) {
				ssDiag_Add(c->diag, SS_DIAG_ERROR, c->runsPath, 0, 0, NULL, "cannot cut the failed rows: %s",
				           strerror(errno));
				return -1;
			}
			ssMessage_Send(&c->opt->log, SS_MESSAGE_NOTE, "retrying %ld failed run%s: runs %ld to %ld are run again",
			               failedCount, failedCount == 1 ? "" : "s", first, c->N - 1);
			existing = first;
		}
	}
	if (ckptNext > existing) { /* a checkpoint ahead of the rows: rebuild from 0 */
		ssMcEnvelope_Reset(&c->env);
		ckptNext = 0;
		existing = scanRuns(c, header, &offset, 0);
		if (existing < 0) return -1;
	}
	c->replayEnd = existing;
	c->next = c->dispatch = ckptNext;
	if (ckptNext < existing) {
		c->replayFp = fopen(c->runsPath, "rb");
		if (!c->replayFp || fseek(c->replayFp, offset, SEEK_SET) != 0) {
			ssDiag_Add(c->diag, SS_DIAG_ERROR, c->runsPath, 0, 0, NULL, "cannot read it back");
			return -1;
		}
	}
	/* failures already written before the checkpoint, for the progress display */
	c->failedSoFar = 0;
	c->runsFd = open(c->runsPath, O_WRONLY | O_APPEND);
	return 0;
}
