/*
 * One error policy (issue 14): the library never prints; what plugins log during a run goes
 * to the log callback of the run options. The paper's hot separation (its engine logs its
 * nozzle state at creation, at info level), shortened to 5 ms, is run in-process three times
 * with stderr redirected to a file:
 *  - with a log callback: the engine's "nozzle:" line arrives, from instance 'main_engine', at
 *    info level, and nothing reaches stderr;
 *  - quiet: no info line arrives (quiet passes errors only);
 *  - with no callback (the library's default): the run is the same and stderr stays empty.
 */
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "plugin/registry.h"
#include "scenario/scenario.h"
#include "sim/sim.h"
#include "sstest.h"

typedef struct Seen {
	int lines, nozzleLines, infoFromEngine;
} Seen;

static void collect(void *context, ssLogLevel level, const char *instanceName, const char *message)
{
	Seen *seen = context;
	seen->lines++;
	if (strncmp(message, "nozzle:", 7) == 0) {
		seen->nozzleLines++;
		seen->infoFromEngine += level == SS_LOG_INFO && instanceName && !strcmp(instanceName, "main_engine");
	}
}

/* Runs s with opt, stderr into a file; returns the bytes that reached stderr (-1: no run). */
static long runCapturingStderr(const ssScenario *s, ssRunOptions *opt, const char *file)
{
	fflush(stderr);
	int saved = dup(2), fd = open(file, O_WRONLY | O_CREAT | O_TRUNC, 0644);
	if (saved < 0 || fd < 0 || dup2(fd, 2) < 0) return -1;
	close(fd);
	ssRunOutcome out;
	ssDiag d;
	ssDiag_Init(&d);
	ssRecorder rec = {0};
	int rc = ssSimulate(s, opt, &rec, &out, &d);
	fflush(stderr);
	dup2(saved, 2);
	close(saved);
	ssDiag_Print(&d, stderr);
	ssDiag_Free(&d);
	if (rc != 0 || out.status != SS_RUN_OK) return -1;
	FILE *fp = fopen(file, "rb");
	if (!fp) return -1;
	fseek(fp, 0, SEEK_END);
	long n = ftell(fp);
	fclose(fp);
	return n;
}

int main(void)
{
	ssRegistry *reg = ssCreateRegistry(0);
	ssRegistry_AddFolder(reg, SS_PLUGIN_DIR);
	ssScenario *s = sst_load(SS_SOURCE_DIR "/examples/paper_hot.yaml", reg);
	if (!s) return 1;
	s->tEnd = 0.005; /* the engine logs at creation: a few steps are enough */

	Seen seen = {0};
	ssRunOptions opt = ssDefaultRunOptions();
	opt.log = collect;
	opt.logContext = &seen;
	long err = runCapturingStderr(s, &opt, "runlog_stderr.txt");
	SST_CHECK(err == 0, "with a log callback nothing reaches stderr (got %ld bytes)", err);
	SST_CHECK(seen.nozzleLines == 1 && seen.infoFromEngine == 1,
	          "the engine's nozzle line arrives once, at info level, from 'main_engine' (%d lines, %d as info)",
	          seen.nozzleLines, seen.infoFromEngine);
	printf("callback: %d messages, %d nozzle line(s); stderr %ld bytes\n", seen.lines, seen.nozzleLines, err);

	Seen quiet = {0};
	opt.logContext = &quiet;
	opt.quiet = 1;
	err = runCapturingStderr(s, &opt, "runlog_stderr.txt");
	SST_CHECK(err == 0 && quiet.nozzleLines == 0, "quiet: no info line (%d), stderr %ld bytes", quiet.nozzleLines, err);

	ssRunOptions none = ssDefaultRunOptions();
	SST_CHECK(none.log == NULL, "the library's default is no log");
	err = runCapturingStderr(s, &none, "runlog_stderr.txt");
	SST_CHECK(err == 0, "with no callback the library printed nothing (got %ld bytes)", err);
	remove("runlog_stderr.txt");

	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	printf("%s\n", sst_failures ? "FAILED" : "ok");
	return sst_finish(sst_failures);
}
