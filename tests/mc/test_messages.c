/*
 * The library prints nothing (issue 14, one error policy): a campaign's progress bar, its
 * replay warnings and the rare-event progress line go to the message log of the options
 * (util/message.h), never to stderr. The test captures them with its own log while the
 * process' stderr is a file, then checks that
 *  - the file stayed empty (with a log set and with none);
 *  - the log got the progress line's last state ("6/6 runs") as SS_MESSAGE_PROGRESS_END;
 *  - a resumed campaign whose runs.csv row was altered warns about exactly that run
 *    (SS_MESSAGE_WARNING, "run 1 does not replay") and once more with the count.
 */
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mc/mc.h"
#include "plugin/registry.h"
#include "sstest.h"
#include "util/fsutil.h"

enum { RUNS = 6 };

static const char *kScenario =
	"name: messages\n"
	"time: {end: 0.05 s, output_step: 10 ms}\n"
	"integrator: {plugin: rk4, step: 1 ms}\n"
	"bodies:\n"
	"  - name: lower\n"
	"    mass: {nominal: 2000 kg, tol: 2 kg}\n"
	"    inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2, Ixy: 0 kg m^2, Ixz: 0 kg m^2, Iyz: 0 kg m^2}\n"
	"    initial: {position: [0 m, 0 m, 0 m], velocity: [0 m/s, 0 m/s, 0 m/s], euler: [0 deg, 0 deg, 0 deg], rate: [0 deg/s, 0 deg/s, 0 deg/s]}\n"
	"  - name: upper\n"
	"    mass: {nominal: 500 kg, tol: 2 kg}\n"
	"    inertia: {Ix: 50 kg m^2, Iy: 200 kg m^2, Iz: 200 kg m^2, Ixy: 0 kg m^2, Ixz: 0 kg m^2, Iyz: 0 kg m^2}\n"
	"    initial: {position: [3 m, 0 m, 0 m], velocity: [1 m/s, 0 m/s, 0 m/s], euler: [0 deg, 0 deg, 0 deg], rate: [0 deg/s, 0 deg/s, 0 deg/s]}\n"
	"monte_carlo: {runs: 6, seed: 3, sampling: mc}\n";

typedef struct Captured {
	int lines, warnings, progress, progressEnds;
	char lastEnd[256];
	char firstWarning[256];
} Captured;

static void capture(void *context, ssMessageKind kind, const char *text)
{
	Captured *c = context;
	switch (kind) {
	case SS_MESSAGE_NOTE: c->lines++; break;
	case SS_MESSAGE_WARNING:
		if (c->warnings++ == 0) snprintf(c->firstWarning, sizeof c->firstWarning, "%s", text ? text : "");
		break;
	case SS_MESSAGE_PROGRESS: c->progress++; break;
	case SS_MESSAGE_PROGRESS_END:
		c->progressEnds++;
		snprintf(c->lastEnd, sizeof c->lastEnd, "%s", text ? text : "");
		break;
	}
}

static long fileSize(const char *path)
{
	struct stat st;
	return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

/* Changes the last character before the newline of data row `row` (0 = the first run) of
 * runs.csv: the message column, so the row no longer replays identically. */
static int alterRow(const char *runsPath, int row)
{
	FILE *fp = fopen(runsPath, "r+b");
	if (!fp) return -1;
	char buf[1 << 16];
	size_t n = fread(buf, 1, sizeof buf - 1, fp);
	buf[n] = 0;
	char *p = strchr(buf, '\n'); /* end of the header */
	for (int r = 0; p && r < row; ++r) p = strchr(p + 1, '\n');
	char *end = p ? strchr(p + 1, '\n') : NULL;
	if (!end || end == p + 1) {
		fclose(fp);
		return -1;
	}
	/* an extra character in the message field: the row text differs, the CSV stays valid */
	size_t at = (size_t)(end - buf);
	memmove(end + 1, end, n - at + 1);
	*end = 'x';
	rewind(fp);
	int ok = fwrite(buf, 1, n + 1, fp) == n + 1;
	return fclose(fp) == 0 && ok ? 0 : -1;
}

static int campaign(const ssScenario *s, const char *dir, int resume, long stopAfter, ssMessageLog log)
{
	ssMcOptions opt;
	ssMc_DefaultOptions(&opt, s);
	opt.runs = RUNS;
	opt.jobs = 1;
	opt.outDir = dir;
	opt.overwrite = !resume;
	opt.resume = resume;
	opt.progress = 1;
	opt.stopAfter = stopAfter;
	opt.log = log;
	ssMcResult res;
	ssDiag d;
	ssDiag_Init(&d);
	int rc = ssMc_RunCampaign((ssScenario *)s, &opt, &res, &d);
	ssDiag_Free(&d);
	return rc;
}

int main(void)
{
	char *scen = sst_write_temp(kScenario);
	ssRegistry *reg = ssCreateRegistry(1);
	ssScenario *s = sst_load(scen, reg);
	if (!s) return 1;
	char *errPath = sst_mkstemp("stderr_", ".txt");
	fflush(stderr);
	int savedErr = dup(2);
	int fd = open(errPath, O_WRONLY | O_TRUNC);
	if (savedErr < 0 || fd < 0 || dup2(fd, 2) < 0) {
		perror("redirecting stderr");
		return 1;
	}
	close(fd);

	Captured a = {0}, b = {0};
	char *dirA = sst_mkdtemp("full_"), *dirB = sst_mkdtemp("resumed_"), *dirC = sst_mkdtemp("nolog_");
	int rcA = campaign(s, dirA, 0, 0, (ssMessageLog){capture, &a});
	/* a campaign stopped after 3 rows, one row altered, resumed: runs 0..2 are replayed */
	int rcStop = campaign(s, dirB, 0, 3, (ssMessageLog){capture, &b});
	char *runs = ssPathJoin(dirB, "runs.csv");
	int altered = runs ? alterRow(runs, 1) : -1;
	memset(&b, 0, sizeof b);
	int rcB = campaign(s, dirB, 1, 0, (ssMessageLog){capture, &b});
	/* no log at all: the messages are dropped, not printed */
	int rcC = campaign(s, dirC, 0, 0, (ssMessageLog){NULL, NULL});
	fflush(stderr);
	dup2(savedErr, 2);
	close(savedErr);

	long printed = fileSize(errPath);
	SST_CHECK(printed == 0, "the library wrote %ld bytes to stderr (kept in %s)", printed, errPath);
	SST_CHECK(rcA == 0 && rcC == 0, "campaigns: status %d and %d", rcA, rcC);
	SST_CHECK(rcStop == 1, "the campaign stopped after 3 rows: status %d", rcStop);
	SST_CHECK(altered == 0, "could not alter run 1's row of %s", runs ? runs : "(out of memory)");
	SST_CHECK(rcB == 0, "resumed campaign: status %d", rcB);

	char want[64];
	snprintf(want, sizeof want, "%d/%d runs, 0 failed", RUNS, RUNS);
	SST_CHECK(a.progressEnds == 1 && strstr(a.lastEnd, want) != NULL, "progress end %d times, last '%s' (want '%s')",
	          a.progressEnds, a.lastEnd, want);
	SST_CHECK(a.warnings == 0 && a.lines == 0, "an uninterrupted campaign warned %d times, noted %d lines",
	          a.warnings, a.lines);
	/* one warning naming run 1, then the count of runs that did not replay */
	SST_CHECK(b.warnings == 2 && strstr(b.firstWarning, "run 1 does not replay") != NULL,
	          "resumed campaign: %d warnings, first '%s'", b.warnings, b.firstWarning);
	SST_CHECK(b.progressEnds == 1 && strstr(b.lastEnd, want) != NULL, "resumed progress end '%s'", b.lastEnd);
	printf("%s library messages reach the log only (%d progress states, warning '%s')\n",
	       sst_failures ? "FAIL" : "ok  ", a.progress, b.firstWarning);
	free(runs);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	return sst_finish(sst_failures);
}
