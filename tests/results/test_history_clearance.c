/*
 * history.csv's clearance column (docs/montecarlo.md, "history.csv's clearance column"): the
 * recorder `stagesep run` writes history.csv with (ssCsvRecorder_Make) asks for a query
 * certified to SS_SAMPLE_CLEARANCE_TOLERANCE at every sample. Nominal paper_cold at its own
 * 0.25 ms output step (8000 samples; the nozzle exit leaves the skirt at t = 0.44 s, where
 * the nearest feature changes inside a step) and paper_spring at its 1 ms, each run three ways:
 *  - EXACT (ssSim_SetSampleClearance): an exact query at every sample, the oracle (it shares
 *    the searches, not the shortcut under test: the search tolerance);
 *  - the run's recorder as ssCsvRecorder_Make makes it (its rows kept instead of printed);
 *  - the same recorder with clearanceTolerance 0: the quadratic through each queried step's
 *    start, middle and end values that history.csv had before. It must break the bound
 *    somewhere on paper_cold, else this test could not tell the quadratic from the query.
 *
 * Tolerances:
 *  - run - EXACT in [-1e-12, SS_SAMPLE_CLEARANCE_TOLERANCE + 1e-12] m at every sample: the
 *    tolerant search returns a value it reached (never below the true clearance) at most the
 *    tolerance above it; the exact search is within 1e-12 m above the true value
 *    (docs/contact.md's bound for these paths), hence 1e-12 m on both sides.
 *  - The same sample times, and the outcome's minimum clearance, its time and first contact
 *    bit-identical: they never come from samples (summary.json must not move).
 *
 *   results_history_clearance
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "output/runfolder.h"
#include "plugin/registry.h"
#include "scenario/scenario.h"
#include "sim/columns.h"
#include "sim/sim.h"

#include "sstcheck.h"

static const double kTolExact = 1e-12;

/* t and clearance of every row of one run */
typedef struct Rows {
	int clearanceCol, count, capacity;
	double *t, *clearance;
} Rows;

static int keepHeader(void *context, int n, const char *const *columns)
{
	Rows *r = context;
	r->clearanceCol = -1;
	const char *want = ssHist_Name(SS_HC_CLEARANCE);
	size_t base = strcspn(want, "[");
	for (int i = 0; i < n; ++i)
		if (strncmp(columns[i], want, base) == 0 && columns[i][base] == '[') r->clearanceCol = i;
	return 0;
}

static int keepRow(void *context, const double *values)
{
	Rows *r = context;
	if (r->count == r->capacity) {
		int cap = r->capacity ? 2 * r->capacity : 1024;
		double *t = realloc(r->t, sizeof(double) * (size_t)cap);
		if (!t) return -1;
		r->t = t;
		double *c = realloc(r->clearance, sizeof(double) * (size_t)cap);
		if (!c) return -1;
		r->clearance = c;
		r->capacity = cap;
	}
	r->t[r->count] = values[0];
	r->clearance[r->count] = r->clearanceCol >= 0 ? values[r->clearanceCol] : NAN;
	r->count++;
	return 0;
}

/* mode 0 EXACT, 1 the run's recorder, 2 the run's recorder without its tolerance */
static int runIn(int mode, const ssScenario *s, Rows *rows, ssRunOutcome *out, ssDiag *diag)
{
	ssCsvRecorder csv;
	ssRecorder rec = ssCsvRecorder_Make(&csv, NULL, 12);
	rec.context = rows;
	rec.header = keepHeader;
	rec.row = keepRow;
	if (mode == 2) rec.clearanceTolerance = 0;
	ssRunOptions opt = ssDefaultRunOptions();
	ssSim_SetSampleClearance(mode == 0 ? SS_SAMPLE_CLEARANCE_EXACT : SS_SAMPLE_CLEARANCE_FAST);
	int rc = ssSimulate(s, &opt, &rec, out, diag);
	ssSim_SetSampleClearance(SS_SAMPLE_CLEARANCE_FAST);
	return rc;
}

static void compareRuns(const char *file, int quadraticMustFail)
{
	ssDiag diag;
	ssDiag_Init(&diag);
	ssRegistry *reg = ssCreateRegistry(1);
	ssScenario *s = ssLoadScenario(file, reg, &diag);
	Rows rows[3];
	memset(rows, 0, sizeof rows);
	ssRunOutcome o[3];
	int ok = s != NULL;
	if (!s) ssDiag_Print(&diag, stderr);
	for (int m = 0; ok && m < 3; ++m) {
		int rc = runIn(m, s, &rows[m], &o[m], &diag);
		CHECK(rc == 0 && o[m].status == SS_RUN_OK, "%s (mode %d) failed: %s", file, m, o[m].message);
		CHECK(rows[m].clearanceCol >= 0 && rows[m].count == rows[0].count && rows[m].count > 100,
		      "%s (mode %d): %d rows, clearance column %d (exact: %d rows)", file, m, rows[m].count,
		      rows[m].clearanceCol, rows[0].count);
		ok = ok && rc == 0 && rows[m].clearanceCol >= 0 && rows[m].count == rows[0].count;
	}
	CHECK(ok, "%s: not compared", file);
	if (ok) {
		double lo = 0, hi = 0, tHi = 0, quadWorst = 0, tQuad = 0;
		long beyond = 0;
		for (int k = 0; k < rows[0].count; ++k) {
			const double exact = rows[0].clearance[k], d = rows[1].clearance[k] - exact;
			const double dq = fabs(rows[2].clearance[k] - exact);
			CHECK(rows[1].t[k] == rows[0].t[k] && rows[2].t[k] == rows[0].t[k], "%s row %d: t %.17g, %.17g, %.17g",
			      file, k, rows[0].t[k], rows[1].t[k], rows[2].t[k]);
			CHECK(d >= -kTolExact && d <= SS_SAMPLE_CLEARANCE_TOLERANCE + kTolExact,
			      "%s t = %.9g s: history sample %.17g m, exact %.17g m (difference %.3g m)", file, rows[0].t[k],
			      rows[1].clearance[k], exact, d);
			lo = fmin(lo, d);
			if (d > hi) hi = d, tHi = rows[0].t[k];
			if (dq > quadWorst) quadWorst = dq, tQuad = rows[0].t[k];
			beyond += dq > SS_SAMPLE_CLEARANCE_TOLERANCE + kTolExact;
		}
		for (int m = 1; m < 3; ++m) {
			CHECK(memcmp(&o[m].minClearance, &o[0].minClearance, sizeof(double)) == 0 &&
			          memcmp(&o[m].tMinClearance, &o[0].tMinClearance, sizeof(double)) == 0,
			      "%s (mode %d): minimum %.17g m at %.17g s, exact samples: %.17g m at %.17g s", file, m,
			      o[m].minClearance, o[m].tMinClearance, o[0].minClearance, o[0].tMinClearance);
			CHECK(o[m].contact == o[0].contact && memcmp(&o[m].tContact, &o[0].tContact, sizeof(double)) == 0,
			      "%s (mode %d): contact %d at %.17g s, exact samples: %d at %.17g s", file, m, o[m].contact,
			      o[m].tContact, o[0].contact, o[0].tContact);
		}
		printf("%s: %d samples; history - exact in [%.3g, %.3g] m (largest at t = %.6g s); the old quadratic -"
		       " exact: largest %.3g m at t = %.6g s, %ld samples beyond the bound\n",
		       file, rows[0].count, lo, hi, tHi, quadWorst, tQuad, beyond);
		if (quadraticMustFail)
			CHECK(beyond > 0, "%s: the quadratic never broke the bound: the test cannot tell it from the query", file);
	}
	for (int m = 0; m < 3; ++m) {
		free(rows[m].t);
		free(rows[m].clearance);
	}
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssDiag_Free(&diag);
}

int main(void)
{
	compareRuns(SS_SOURCE_DIR "/examples/paper_cold.yaml", 1);
#if !defined(__SANITIZE_ADDRESS__)
	/* under -O0 + ASan (each run ~10x slower) paper_cold alone covers the same code */
	compareRuns(SS_SOURCE_DIR "/examples/paper_spring.yaml", 0);
#endif
	printf("%s\n", failures ? "FAILED" : "ok");
	return failures ? 1 : 0;
}
