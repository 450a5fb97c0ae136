/*
 * The public interface (include/stagesep/stagesep.h) over the core's own modules: it only
 * translates, so what a program embedding stagesep gets is exactly what the tool does.
 */
#include "stagesep/stagesep.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mc/mc.h"
#include "output/runfolder.h"
#include "plugin/registry.h"
#include "scenario/scenario.h"
#include "sim/sim.h"
#include "util/diag.h"

ssDiag *ssDiag_New(void)
{
	ssDiag *d = malloc(sizeof *d);
	if (d) ssDiag_Init(d);
	return d;
}

void ssDiag_Delete(ssDiag *d)
{
	if (!d) return;
	ssDiag_Free(d);
	free(d);
}

int ssDiag_Count(const ssDiag *d) { return d ? d->count : 0; }

const char *ssDiag_Message(const ssDiag *d, int i)
{
	return d && i >= 0 && i < d->count ? d->items[i].message : NULL;
}

int ssRunToFolder(const ssScenario *s, const char *dir, ssRunSummary *summary, ssDiag *diag)
{
	memset(summary, 0, sizeof *summary);
	ssRunOptions opt = ssDefaultRunOptions();
	ssRunOutcome *out = calloc(1, sizeof *out); /* large: not on the caller's stack */
	if (!out) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory before the run");
		return -1;
	}
	int rc = ssWriteRunFolder(s, dir, &opt, -1, 0, out, diag);
	if (rc == 0) {
		summary->completed = out->status == SS_RUN_OK;
		summary->requirementsMet = summary->completed;
		for (int i = 0; i < s->requirementCount && i < SS_MAX_REQUIREMENTS; ++i)
			summary->requirementsMet &= out->requirementPass[i] == 1;
		summary->tFinal = out->tFinal;
		summary->hasGeometry = out->hasGeometry;
		summary->minClearance = out->hasGeometry ? out->minClearance : NAN;
		summary->tMinClearance = out->hasGeometry ? out->tMinClearance : NAN;
		snprintf(summary->message, sizeof summary->message, "%s", summary->completed ? "" : out->message);
	}
	free(out);
	return rc == 0 ? 0 : -1;
}

int ssRunCampaign(const ssScenario *s, const ssCampaignSettings *settings, ssCampaignSummary *summary,
                  ssDiag *diag)
{
	memset(summary, 0, sizeof *summary);
	ssMcOptions opt;
	ssMc_DefaultOptions(&opt, s);
	if (settings->runs > 0) opt.runs = settings->runs;
	if (settings->seed) opt.seed = settings->seed;
	opt.jobs = settings->jobs;
	opt.outDir = settings->outDir;
	opt.overwrite = settings->overwrite;
	opt.progress = 0; /* the library prints nothing */
	ssMcResult res;
	int rc = ssMc_RunCampaign(s, &opt, &res, diag);
	summary->runs = res.runs;
	summary->ok = res.ok;
	summary->failed = res.failed;
	summary->requirementsMet = res.requirementsMet;
	summary->seconds = res.seconds;
	return rc;
}
