/*
 * The Monte Carlo envelope's clearance at its sample times (docs/montecarlo.md, "envelope"):
 * the worker's recorder asks SS_SAMPLE_CLEARANCE_TOLERANCE, so every sample gets a query
 * whose search stops once its value is certified within that tolerance above the minimum
 * (ssGeometry_SetSearchTolerance), not an exact query nor the quadratic through the step's
 * values. Dispersed paper_cold and paper_spring runs (a nozzle inside, then beyond, its
 * skirt: the bore, rim and beyond-the-end paths), each sampled every 20 ms three ways:
 *  - EXACT (ssSim_SetSampleClearance): an exact query at every sample, the reference (it
 *    shares the searches but not the tolerance, which is the shortcut under test);
 *  - the envelope's recorder, as a worker runs it;
 *  - a recorder without a tolerance (history.csv's until results_history_clearance): the
 *    quadratic in queried steps (its
 *    error against EXACT is printed, not bounded: docs/montecarlo.md states what was seen).
 *
 * Tolerances:
 *  - envelope - EXACT in [-1e-12, SS_SAMPLE_CLEARANCE_TOLERANCE + 1e-12] m at every sample:
 *    the tolerant search returns a value it reached (never below the true clearance), at
 *    most the tolerance above it; the exact search is within 1e-12 m above the true value
 *    (docs/contact.md's bound for these paths), hence the 1e-12 m on both sides.
 *  - Every other column bit-identical in the three (they never use the clearance).
 *  - The tolerance must have been used: some envelope value above EXACT by more than
 *    1e-12 m (else the tolerant search is not being tested).
 *
 *   mc_envelope_clearance [RUNS]   (default 12 runs of each)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mc/mc.h"
#include "plugin/registry.h"
#include "sim/columns.h"

#include "sstcheck.h"

static const double kTolExact = 1e-12;

enum { MAX_ROWS = 512, MAX_COLS = 256 };

/* The rows of one run, all columns; clearanceCol from the header. */
typedef struct Rows {
	int cols, clearanceCol, count;
	double v[MAX_ROWS][MAX_COLS];
} Rows;

static int keepHeader(void *context, int n, const char *const *columns)
{
	Rows *r = context;
	r->cols = n < MAX_COLS ? n : MAX_COLS;
	r->clearanceCol = -1;
	const char *want = ssHist_Name(SS_HC_CLEARANCE);
	size_t base = strcspn(want, "[");
	for (int i = 0; i < r->cols; ++i)
		if (strncmp(columns[i], want, base) == 0 && columns[i][base] == '[') r->clearanceCol = i;
	return 0;
}

static int keepRow(void *context, const double *values)
{
	Rows *r = context;
	if (r->count < MAX_ROWS) memcpy(r->v[r->count], values, sizeof(double) * (size_t)r->cols);
	r->count++;
	return 0;
}

/* mode 0 EXACT, 1 the envelope's recorder, 2 the history's (no tolerance) */
static int runIn(int mode, const ssScenario *s, long i, long runs, Rows *rows, ssRunOutcome *out, ssDiag *diag)
{
	memset(rows, 0, sizeof *rows);
	ssRecorder rec = {rows, keepHeader, keepRow, 1, mode == 2 ? 0.0 : SS_SAMPLE_CLEARANCE_TOLERANCE, 0};
	char *row = NULL;
	ssSim_SetSampleClearance(mode == 0 ? SS_SAMPLE_CLEARANCE_EXACT : SS_SAMPLE_CLEARANCE_FAST);
	int rc = ssMc_RunOneSampled(s, s->mcSeed, i, runs, s->mcSampling, &rec, 0.02, out, &row, diag);
	ssSim_SetSampleClearance(SS_SAMPLE_CLEARANCE_FAST);
	free(row);
	return rc;
}

static void compareRuns(const char *file, long runs)
{
	ssDiag diag;
	ssDiag_Init(&diag);
	ssRegistry *reg = ssCreateRegistry(1);
	ssScenario *s = ssLoadScenario(file, reg, &diag);
	Rows *rows = malloc(3 * sizeof *rows);
	if (!s || !rows) {
		ssDiag_Print(&diag, stderr);
		failures++;
		free(rows);
		ssScenario_Destroy(s);
		ssRegistry_Destroy(reg);
		ssDiag_Free(&diag);
		return;
	}
	double searchLo = 0, searchHi = 0, quadWorst = 0;
	long samples = 0, loosened = 0;
	for (long i = 0; i < runs; ++i) {
		ssRunOutcome o[3];
		for (int m = 0; m < 3; ++m) {
			int rc = runIn(m, s, i, runs, &rows[m], &o[m], &diag);
			CHECK(rc == 0 && o[m].status == SS_RUN_OK, "%s run %ld (mode %d) failed: %s", file, i, m, o[m].message);
		}
		const Rows *ex = &rows[0];
		CHECK(ex->clearanceCol >= 0 && ex->count > 50 && ex->count <= MAX_ROWS,
		      "%s run %ld: %d rows, clearance column %d", file, i, ex->count, ex->clearanceCol);
		for (int m = 1; m < 3; ++m)
			CHECK(rows[m].count == ex->count && rows[m].cols == ex->cols, "%s run %ld (mode %d): %d rows of %d, not %d of %d",
			      file, i, m, rows[m].count, rows[m].cols, ex->count, ex->cols);
		if (ex->clearanceCol < 0 || rows[1].count != ex->count || rows[2].count != ex->count || ex->count > MAX_ROWS)
			continue;
		for (int k = 0; k < ex->count; ++k) {
			const int cc = ex->clearanceCol;
			const double exact = ex->v[k][cc], search = rows[1].v[k][cc], quadratic = rows[2].v[k][cc];
			const double ds = search - exact;
			samples++;
			loosened += ds > kTolExact;
			searchLo = fmin(searchLo, ds);
			searchHi = fmax(searchHi, ds);
			quadWorst = fmax(quadWorst, fabs(quadratic - exact));
			CHECK(ds >= -kTolExact && ds <= SS_SAMPLE_CLEARANCE_TOLERANCE + kTolExact,
			      "%s run %ld t = %.9g s: envelope sample %.17g m, exact %.17g m (difference %.3g m)", file, i,
			      ex->v[k][0], search, exact, ds);
			for (int m = 1; m < 3; ++m)
				for (int c = 0; c < ex->cols; ++c)
					if (c != cc && memcmp(&rows[m].v[k][c], &ex->v[k][c], sizeof(double)) != 0) {
						CHECK(0, "%s run %ld t = %.9g s (mode %d): column %d is %.17g, %.17g with exact samples", file, i,
						      ex->v[k][0], m, c, rows[m].v[k][c], ex->v[k][c]);
						break;
					}
		}
	}
	printf("%s: %ld runs, %ld samples; envelope - exact in [%.3g, %.3g] m (%ld samples above by > 1e-12 m);"
	       " history's quadratic - exact: largest %.3g m\n",
	       file, runs, samples, searchLo, searchHi, loosened, quadWorst);
	CHECK(loosened > 0, "%s: the tolerant search never stopped above the exact value: the tolerance is not tested", file);
	free(rows);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssDiag_Free(&diag);
}

int main(int argc, char **argv)
{
#if defined(__SANITIZE_ADDRESS__)
	/* memory safety of the same code on fewer runs: each run costs ~10x under -O0 + ASan */
	long runs = argc > 1 ? atol(argv[1]) : 2;
#else
	long runs = argc > 1 ? atol(argv[1]) : 12;
#endif
	compareRuns(SS_SOURCE_DIR "/examples/paper_cold.yaml", runs);
	compareRuns(SS_SOURCE_DIR "/examples/paper_spring.yaml", runs);
	printf("%s\n", failures ? "FAILED" : "ok");
	return failures ? 1 : 0;
}
