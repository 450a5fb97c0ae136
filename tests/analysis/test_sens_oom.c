/*
 * No abort() in library code (issue 11 / the project's error policy): ssSens_Compute
 * running out of memory returns -2 with an "out of memory" diagnostic and leaves a result
 * that ssSens_Free takes, where it used to abort(). The test links with
 * -Wl,--wrap=calloc: the wrapper fails the chosen call and passes every other one on. Each
 * of the budget's own allocations before its first run (2 + P for the parameter list, 1 for
 * the outcome list, 19 for the tables and scratch of ssSens_Compute: counted from
 * sensitivity.c, P parameters) fails in turn; none of them reaches a run, so the test is
 * fast. A wrong count shows: the last one would reach the nominal run and not return -2.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/anaout.h"
#include "analysis/sensitivity.h"
#include "mc/mc.h"
#include "plugin/registry.h"
#include "sstest.h"

void *__real_calloc(size_t n, size_t size);
void *__wrap_calloc(size_t n, size_t size);

/* -1: no failure; n >= 0: the n-th calloc from now fails (and only that one) */
static long failAt = -1, calls;

void *__wrap_calloc(size_t n, size_t size)
{
	if (failAt >= 0 && calls++ == failAt) return NULL;
	return __real_calloc(n, size);
}

int main(void)
{
	ssRegistry *reg = ssCreateRegistry(0);
	ssRegistry_AddFolder(reg, SS_PLUGIN_DIR);
	ssScenario *s = sst_load(SS_SOURCE_DIR "/examples/paper_spring.yaml", reg);
	if (!s) return 1;
	ssAna_SetJobs(1); /* in this process: nothing is forked */
	ssSensParam *params = NULL;
	int P = ssSens_Params(s, &params);
	ssSens_FreeParams(params, P);
	SST_CHECK(P > 0, "paper_spring has dispersed parameters (%d)", P);
	long own = 2 + P + 1 + 19, refused = 0;
	for (long n = 0; n < own; ++n) {
		ssSensResult r;
		ssDiag d;
		ssDiag_Init(&d);
		calls = 0;
		failAt = n;
		int rc = ssSens_Compute(s, NULL, 0, 0.1, &r, &d);
		failAt = -1;
		int said = d.count > 0 && strstr(d.items[0].message, "out of memory") != NULL;
		if (rc == -2 && said) ++refused;
		else
			SST_CHECK(0, "allocation %ld failing: rc %d (want -2), message '%s'", n, rc,
			          d.count ? d.items[0].message : "(none)");
		ssSens_Free(&r);
		ssDiag_Free(&d);
	}
	printf("ok   each of the budget's %ld allocations before its first run failed in turn: %ld times -2\n", own,
	       refused);
	/* ssAna_RunPoints without memory for the outcomes: every point failed, with the reason
	 * (it aborted) */
	{
		int nd = s->dispersionCount, no = ssMc_OutcomeCount(s), nr = s->requirementCount;
		double *values = calloc((size_t)nd * 3 + 1, sizeof *values);
		double *outcomes = calloc((size_t)no * 3 + 1, sizeof *outcomes);
		double *reqs = calloc((size_t)nr * 3 + 1, sizeof *reqs);
		int failed[3] = {0, 0, 0};
		char message[128];
		if (values && outcomes && reqs) {
			for (int i = 0; i < 3; ++i)
				for (int k = 0; k < nd; ++k) values[(size_t)i * nd + k] = s->dispersions[k].nominal;
			calls = 0;
			failAt = 0;
			long bad = ssAna_RunPoints(s, 3, values, outcomes, reqs, failed, message, sizeof message, 1);
			failAt = -1;
			SST_CHECK(bad == 3 && failed[0] && failed[2] && strstr(message, "out of memory"),
			          "RunPoints out of memory: %ld failed, '%s'", bad, message);
		}
		free(values), free(outcomes), free(reqs);
	}
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	printf("%s\n", sst_failures ? "FAILED" : "all ok");
	return sst_failures ? 1 : 0;
}
