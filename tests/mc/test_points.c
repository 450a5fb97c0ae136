/*
 * ssMc_RunPoints on this machine's worker processes (the entry point the analysis campaigns
 * use): every point's outcomes and ssRunOutcome equal ssMc_RunAtValues in this process bit
 * for bit, in any order of completion (2 workers); a point that crashes its worker and one
 * that hangs past the run timeout fail alone, with the reason in the message; the
 * remaining points are unaffected. The MPI side is in test_mpi.c.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mc/mc.h"
#include "plugin/registry.h"

#include "probe_scenario.h"
#include "sstmp.h"

#include "sstcheck.h"

int main(void)
{
	setenv("STAGESEP_PLUGIN_PATH", SS_PLUGIN_DIR, 1);
	ssDiag diag;
	ssDiag_Init(&diag);
	ssRegistry *reg = ssCreateRegistry(1);
	char *path = sst_mkstemp("points_", ".yaml");
	writeProbeScenario(path, "points_test", 5.0, -5.0, 24);
	ssScenario *s = ssLoadScenario(path, reg, &diag);
	if (!s) {
		ssDiag_Print(&diag, stderr);
		return 1;
	}
	int D = s->dispersionCount, O = ssMc_OutcomeCount(s), trigger = -1;
	for (int k = 0; k < D; ++k)
		if (strstr(s->dispersions[k].path, "trigger")) trigger = k;
	CHECK(trigger >= 0, "no probe.trigger dispersion");
	/* points: nominal, moves of 0.3 tol up and down, a crash (trigger 10 > 5), a hang
	 * (trigger -10 < -5) */
	enum { P = 9, CRASH = 4, HANG = 6 };
	double *values = calloc((size_t)(P * D), sizeof *values);
	double *got = calloc((size_t)(P * O), sizeof *got), *want = calloc((size_t)O, sizeof *want);
	ssRunOutcome *runs = calloc(P, sizeof *runs), *one = calloc(1, sizeof *one);
	for (int i = 0; i < P; ++i)
		for (int k = 0; k < D; ++k) {
			const ssDispersion *d = &s->dispersions[k];
			values[i * D + k] = d->nominal + (i == 0 ? 0.0 : 0.3 * (double)((i + k) % 3 - 1) * d->tol);
			if (k == trigger) values[i * D + k] = i == CRASH ? 10.0 : i == HANG ? -10.0 : 0.0;
		}
	ssMcPointsOptions po;
	ssMc_DefaultPointsOptions(&po);
	po.jobs = 2;
	/* a run here takes milliseconds (about a second under ASan on a loaded machine) */
	po.runTimeout = 8.0;
	long failed = ssMc_RunPoints(s, values, P, &po, runs, got, &diag);
	ssDiag_Print(&diag, stderr);
	CHECK(failed == 2, "%ld failed points, expected 2 (the crash and the hang)", failed);
	for (int i = 0; i < P; ++i) {
		if (i == CRASH || i == HANG) {
			const char *want1 = i == CRASH ? "worker crashed: signal 6" : "timed out after 8 s";
			CHECK(runs[i].status != SS_RUN_OK && strstr(runs[i].message, want1),
			      "point %d: status %d, message '%s' (expected '%s')", i, (int)runs[i].status, runs[i].message, want1);
			for (int j = 0; j < O; ++j) CHECK(isnan(got[i * O + j]), "failed point %d: outcome %d not NaN", i, j);
			continue;
		}
		int rc = ssMc_RunAtValues(s, values + i * D, one, want);
		CHECK(rc == 0, "point %d failed in process: %s", i, one->message);
		CHECK(memcmp(got + i * O, want, (size_t)O * sizeof *want) == 0, "point %d: outcomes differ from ssMc_RunAtValues", i);
		CHECK(memcmp(&runs[i], one, sizeof *one) == 0, "point %d: ssRunOutcome differs from ssMc_RunAtValues", i);
	}
	/* no points: nothing runs; NULL runs is allowed */
	CHECK(ssMc_RunPoints(s, values, 0, &po, NULL, got, &diag) == 0, "zero points");
	CHECK(ssMc_RunPoints(s, values, 2, NULL, NULL, got, &diag) == 0, "defaults, runs NULL");
	free(values);
	free(got);
	free(want);
	free(runs);
	free(one);
	ssDiag_Free(&diag);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	remove(path);
	free(path);
	if (failures) {
		fprintf(stderr, "%d failure(s)\n", failures);
		return sst_finish(failures);
	}
	printf("ok   %d points over 2 workers equal ssMc_RunAtValues bit for bit; a crash and a hang fail alone\n", P);
	return sst_finish(0);
}
