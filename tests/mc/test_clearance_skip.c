/*
 * Certified skipping of clearance queries (docs/contact.md, "Skipping queries"): the minimum
 * clearance, its time, the contact flag and the first-contact time of a run are the same
 * with skipping as with every query made, on dispersed paper_cold runs (a tilting nozzle
 * leaving a skirt, record mode) and on examples/recontact.yaml (penalty contact force). The
 * test also requires that skipping did skip (else it would test nothing).
 *
 * Tolerance: skipping leaves out only queries whose result cannot be below the minimum so
 * far nor reach zero, so the reported values are the same to the bit as long as a query is a
 * function of the pose alone. 1e-9 m and 1e-9 s allow for query warm starts (a query seeded
 * by the previous one agrees with a cold one to the clearance's accuracy, 1e-9 m,
 * docs/contact.md); a skipped step that hid a minimum or a contact is off by the step's
 * clearance change, millimetres, or by a whole step in time.
 *
 *   mc_clearance_skip [RUNS]   (default 24 paper_cold runs)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mc/mc.h"
#include "plugin/registry.h"

#include "sstcheck.h"

static const double kTolClearance = 1e-9, kTolTime = 1e-9;

static void compareRuns(const char *file, long runs)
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
	long steps = 0, skipped = 0, queriesOn = 0, queriesOff = 0;
	double worstC = 0, worstT = 0, worstTc = 0;
	int contacts = 0;
	for (long i = 0; i < runs; ++i) {
		ssRunOutcome on, off;
		char *rowOn = NULL, *rowOff = NULL;
		ssSim_SetClearanceSkipping(1);
		int a = ssMc_RunOne(s, s->mcSeed, i, runs, s->mcSampling, NULL, &on, &rowOn, &diag);
		ssSim_SetClearanceSkipping(0);
		int b = ssMc_RunOne(s, s->mcSeed, i, runs, s->mcSampling, NULL, &off, &rowOff, &diag);
		ssSim_SetClearanceSkipping(1);
		CHECK(a == 0 && b == 0 && on.status == SS_RUN_OK && off.status == SS_RUN_OK, "%s run %ld failed: %s %s", file, i,
		      on.message, off.message);
		CHECK(on.hasGeometry && off.hasGeometry, "%s has no geometry", file);
		double dc = fabs(on.minClearance - off.minClearance), dt = fabs(on.tMinClearance - off.tMinClearance);
		worstC = fmax(worstC, dc);
		worstT = fmax(worstT, dt);
		CHECK(dc <= kTolClearance && dt <= kTolTime, "%s run %ld: min clearance %.17g m at %.17g s with skipping, %.17g m at %.17g s without",
		      file, i, on.minClearance, on.tMinClearance, off.minClearance, off.tMinClearance);
		CHECK(on.contact == off.contact, "%s run %ld: contact %d with skipping, %d without", file, i, on.contact, off.contact);
		if (on.contact && off.contact) {
			contacts++;
			double dtc = fabs(on.tContact - off.tContact);
			worstTc = fmax(worstTc, dtc);
			CHECK(dtc <= kTolTime, "%s run %ld: first contact at %.17g s with skipping, %.17g s without", file, i,
			      on.tContact, off.tContact);
		}
		steps += on.work.steps;
		skipped += on.work.skippedSteps;
		queriesOn += on.work.queries;
		queriesOff += off.work.queries;
		CHECK(off.work.skippedSteps == 0, "the switch did not turn skipping off");
		free(rowOn);
		free(rowOff);
	}
	printf("%s: %ld runs, %d with contact; %ld of %ld steps skipped (%.0f %%), queries %ld -> %ld;"
	       " largest difference: min clearance %.3g m, its time %.3g s, contact time %.3g s\n",
	       file, runs, contacts, skipped, steps, steps ? 100.0 * (double)skipped / (double)steps : 0.0, queriesOff,
	       queriesOn, worstC, worstT, worstTc);
	CHECK(skipped > 0, "%s: no step was skipped, so this test tests nothing", file);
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
	long runs = argc > 1 ? atol(argv[1]) : 24;
#endif
	compareRuns(SS_SOURCE_DIR "/examples/paper_cold.yaml", runs);
	compareRuns(SS_SOURCE_DIR "/examples/recontact.yaml", 1);
	printf("%s\n", failures ? "FAILED" : "ok");
	return failures ? 1 : 0;
}
