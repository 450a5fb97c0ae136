/*
 * Certified skipping of clearance queries (docs/contact.md, "Skipping queries"): the minimum
 * clearance, its time, the contact flag and the first-contact time of a run are the same
 * with skipping as with every query made, on dispersed paper_cold and paper_spring runs (a
 * tilting nozzle leaving a skirt, record mode; paper_spring's clearance falls for 0.7 s, so
 * most of its minimum-candidate steps are deferred), on examples/recontact.yaml (penalty
 * contact force) and on paper_cold with a mesh nozzle (convex, and an open shell; 2 runs
 * each, 1 under the sanitizers: its queries cost ~50x a frustum's). Each run three times:
 * every query made, skipping that decides at each step (ssSim_SetClearanceDeferral(0)), and
 * skipping with deferred steps (the default); without a recorder and with an envelope-like
 * one (rows every 20 ms: a step with one sample is still skipped, the sample queried). The test also requires that skipping did skip, that steps
 * were deferred and that some were evaluated at the run's end (else it would test nothing).
 *
 * Tolerance: skipping leaves out only queries whose result cannot be below the minimum so
 * far nor reach zero, and a deferred step is evaluated whenever the run's minimum is not
 * below its lower bound, so the minimum is the same value. Bit for bit without deferral (as
 * long as a query is a function of the pose alone); a deferred step's values come from the
 * polynomial through its stored poses, which is the dense output to round-off (~1e-15 m
 * in the clearance). 1e-9 m allows for query warm starts besides (a query seeded by the
 * previous one agrees with a cold one to the clearance's accuracy, 1e-9 m, docs/contact.md).
 * The minimum's time: a value perturbed by d moves a minimum of curvature c'' by up to
 * sqrt(2 d / c''); with d ~ 1e-15 m and c'' >= 0.01 m/s^2 (these minima: millimetres over
 * 0.1 s, c'' ~ 0.2 m/s^2) that is <= 5e-7 s, so 1e-6 s (seen: 2e-9 s). The first contact's
 * time stays 1e-9 s: a step that might hold a contact is never deferred. A skipped step that
 * hid a minimum or a contact is off by the step's clearance change, millimetres, or by a
 * whole step (milliseconds) in time.
 *
 *   mc_clearance_skip [RUNS]   (default 48 runs of paper_cold and of paper_spring)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mc/mc.h"
#include "plugin/registry.h"

#include "sstmp.h" /* before sstcheck.h: its sst_finish(failures) would shadow the global */
#include "sstcheck.h"
#include "sststl.h"

static const double kTolClearance = 1e-9, kTolMinTime = 1e-6, kTolContactTime = 1e-9;

static int countRow(void *context, const double *values)
{
	(void)values;
	++*(long *)context;
	return 0;
}

/* One run: mode 0 every query, 1 skipping deciding at each step, 2 with deferred steps */
static int runIn(int mode, const ssScenario *s, long i, long runs, const ssRecorder *rec, ssRunOutcome *out, ssDiag *diag)
{
	char *row = NULL;
	ssSim_SetClearanceSkipping(mode > 0);
	ssSim_SetClearanceDeferral(mode > 1);
	int rc = ssMc_RunOneSampled(s, s->mcSeed, i, runs, s->mcSampling, rec, rec ? 0.02 : 0.0, out, &row, diag);
	ssSim_SetClearanceSkipping(1);
	ssSim_SetClearanceDeferral(1);
	free(row);
	return rc;
}

static void compareRuns(const char *file, long runs, int wantDeferred)
{
	ssDiag diag;
	ssDiag_Init(&diag);
	ssRegistry *reg = ssCreateRegistry(1);
	ssScenario *s = ssLoadScenario(file, reg, &diag);
	if (!s) {
		ssDiag_Print(&diag, stderr);
		ssRegistry_Destroy(reg);
		ssDiag_Free(&diag);
		failures++;
		return;
	}
	for (int sampled = 0; sampled < 2; ++sampled) {
		long rows = 0;
		/* as the envelope's recorder: its samples in skipped steps are tolerant queries, and
		 * the deferred steps' bounds from them must allow for that */
		ssRecorder counter = {.context = &rows, .row = countRow, .skipChannels = 1,
		                      .clearanceTolerance = SS_SAMPLE_CLEARANCE_TOLERANCE};
		const ssRecorder *rec = sampled ? &counter : NULL;
		long steps = 0, skipped = 0, deferred = 0, resolved = 0, queries[3] = {0, 0, 0};
		double worstC[3] = {0, 0, 0}, worstT[3] = {0, 0, 0}, worstTc = 0;
		int contacts = 0;
		for (long i = 0; i < runs; ++i) {
			ssRunOutcome o[3];
			for (int m = 0; m < 3; ++m) {
				int rc = runIn(m, s, i, runs, rec, &o[m], &diag);
				CHECK(rc == 0 && o[m].status == SS_RUN_OK, "%s run %ld (mode %d) failed: %s", file, i, m, o[m].message);
				CHECK(o[m].hasGeometry, "%s has no geometry", file);
				queries[m] += o[m].work.queries;
			}
			const ssRunOutcome *off = &o[0];
			CHECK(off->work.skippedSteps == 0, "the switch did not turn skipping off");
			CHECK(o[1].work.deferredSteps == 0, "the switch did not turn deferral off");
			for (int m = 1; m < 3; ++m) {
				const ssRunOutcome *on = &o[m];
				double dc = fabs(on->minClearance - off->minClearance), dt = fabs(on->tMinClearance - off->tMinClearance);
				worstC[m] = fmax(worstC[m], dc);
				worstT[m] = fmax(worstT[m], dt);
				CHECK(dc <= kTolClearance && dt <= kTolMinTime,
				      "%s run %ld (mode %d): min clearance %.17g m at %.17g s with skipping, %.17g m at %.17g s without",
				      file, i, m, on->minClearance, on->tMinClearance, off->minClearance, off->tMinClearance);
				CHECK(on->contact == off->contact, "%s run %ld (mode %d): contact %d with skipping, %d without", file, i, m,
				      on->contact, off->contact);
				if (on->contact && off->contact) {
					contacts += m == 2;
					double dtc = fabs(on->tContact - off->tContact);
					worstTc = fmax(worstTc, dtc);
					CHECK(dtc <= kTolContactTime, "%s run %ld (mode %d): first contact at %.17g s with skipping, %.17g s without",
					      file, i, m, on->tContact, off->tContact);
				}
			}
			steps += o[2].work.steps;
			skipped += o[2].work.skippedSteps;
			deferred += o[2].work.deferredSteps;
			resolved += o[2].work.resolvedSteps;
		}
		printf("%s%s: %ld runs, %d with contact; %ld of %ld steps skipped (%.0f %%), %ld deferred, %ld of them"
		       " evaluated at the end; queries %ld -> %ld (no deferral) -> %ld; largest difference without deferral:"
		       " min clearance %.3g m, its time %.3g s; with: %.3g m, %.3g s; contact time %.3g s\n",
		       file, sampled ? " (rows every 20 ms)" : "", runs, contacts, skipped, steps,
		       steps ? 100.0 * (double)skipped / (double)steps : 0.0, deferred, resolved, queries[0], queries[1],
		       queries[2], worstC[1], worstT[1], worstC[2], worstT[2], worstTc);
		CHECK(skipped > 0, "%s: no step was skipped, so this test tests nothing", file);
		CHECK(!wantDeferred || (deferred > 0 && resolved > 0),
		      "%s: no step deferred or none evaluated at the end, so deferral is not tested", file);
		CHECK(!sampled || rows > 0, "%s: the recorder got no rows", file);
	}
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssDiag_Free(&diag);
}

int main(int argc, char **argv)
{
#if defined(__SANITIZE_ADDRESS__)
	/* memory safety of the same code on fewer runs: each run costs ~10x under -O0 + ASan */
	long runs = argc > 1 ? atol(argv[1]) : 4;
#else
	long runs = argc > 1 ? atol(argv[1]) : 48;
#endif
	compareRuns(SS_SOURCE_DIR "/examples/paper_cold.yaml", runs, 1);
	compareRuns(SS_SOURCE_DIR "/examples/paper_spring.yaml", runs, 1);
	compareRuns(SS_SOURCE_DIR "/examples/recontact.yaml", 1, 0);
	/* paper_cold with its nozzle a 64-triangle mesh, convex (a hull) and an open shell: a
	 * mesh part is bounded by the ball about its vertices (no spin reduction) */
	const char *dir = sst_mkdtemp("skipmesh_");
	const long meshRuns = runs > 4 ? 2 : 1;
	for (int shell = 0; shell < 2; ++shell) {
		char stl[4096];
		snprintf(stl, sizeof stl, "%s/nozzle%d.stl", dir, shell);
		CHECK(sst_writeNozzleStl(stl, 16, shell) == 64, "cannot write %s", stl);
		char *mesh = sst_writeMeshScenario(SS_SOURCE_DIR "/examples/paper_cold.yaml", dir, shell ? "shell.yaml" : "hull.yaml",
		                                   shell ? "nozzle1.stl" : "nozzle0.stl", NULL);
		CHECK(mesh != NULL, "cannot write the mesh scenario");
		if (mesh) compareRuns(mesh, meshRuns, 0);
		free(mesh);
	}
	printf("%s\n", failures ? "FAILED" : "ok");
	return sst_finish(failures);
}
