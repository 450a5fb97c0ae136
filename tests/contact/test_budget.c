/*
 * The clearance's 1-D searches (rim circle terms: circMin; the rim radii in the bore:
 * rimMaxRho) stop at a budget of values. A search stopped there is counted:
 * ssGeometryStats.searchCapped, the run outcome's work.cappedSearches, and a WARNING line in
 * the run summary (docs/contact.md, "Search budgets"). The budget is lowered through the
 * test hook ssContact_SetSearchBudget so that the paths are reached; with the default
 * budgets nothing is counted on these poses and runs.
 *
 * The value then kept: rimMaxRho returns the bound of the rim's largest radius, so its
 * clearance errs low; circMin the best value found, an upper bound of the term. Checked
 * against the same query with the default budget (exact to 1e-12 m, test_oracle.c).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cliutil.h"
#include "geomtest.h"
#include "mc/mc.h"
#include "plugin/registry.h"

#include "sstcheck.h"

/* one pose of the paper's nozzle against its skirt, exact and with the budget `budget` */
static void posePair(gtScene *t, const char *what, double x, double tilt, int budget, int low)
{
	gt_set(t, 1, x, 0.03, -0.02);
	const double e[3] = {0.4, tilt, 0.5 * tilt};
	gt_euler(e, t->dcm[1]);
	ssGeometryStats s0, s1, s2;
	ssGeometry_Stats(t->g, &s0);
	ssContact_SetSearchBudget(0);
	double exact = gt_query(t, NULL);
	ssGeometry_Stats(t->g, &s1);
	ssContact_SetSearchBudget(budget);
	double capped = gt_query(t, NULL);
	ssContact_SetSearchBudget(0);
	ssGeometry_Stats(t->g, &s2);
	printf("%-28s exact %.15f m, budget %d: %.15f m, capped searches %ld\n", what, exact, budget, capped,
	       s2.searchCapped - s1.searchCapped);
	CHECK(exact > 0, "%s: the pose should be apart (%.17g)", what, exact);
	CHECK(s1.searchCapped == s0.searchCapped, "%s: a search counted as capped with the default budget", what);
	CHECK(s2.searchCapped > s1.searchCapped, "%s: the budget of %d values was not reached or not counted", what, budget);
	if (low)
		CHECK(capped <= exact + 1e-12, "%s: the capped value %.17g is above the exact %.17g", what, capped, exact);
	else
		CHECK(capped >= exact - 1e-12, "%s: the capped value %.17g is below the exact %.17g", what, capped, exact);
}

static void runLevel(void)
{
	ssDiag d;
	ssDiag_Init(&d);
	ssRegistry *reg = ssCreateRegistry(1);
	ssScenario *s = ssLoadScenario(SS_SOURCE_DIR "/examples/paper_spring.yaml", reg, &d);
	if (!s) {
		ssDiag_Print(&d, stderr);
		failures++;
		return;
	}
	ssRunOutcome exact, capped;
	char *row = NULL;
	ssContact_SetSearchBudget(0);
	int a = ssMc_RunOne(s, s->mcSeed, 3, 10, s->mcSampling, NULL, &exact, &row, &d);
	free(row);
	row = NULL;
	ssContact_SetSearchBudget(7);
	int b = ssMc_RunOne(s, s->mcSeed, 3, 10, s->mcSampling, NULL, &capped, &row, &d);
	ssContact_SetSearchBudget(0);
	free(row);
	CHECK(a == 0 && b == 0 && exact.status == SS_RUN_OK && capped.status == SS_RUN_OK, "paper_spring run failed");
	printf("paper_spring run 3: min clearance %.15f m exact, %.15f m at budget 7 (%ld capped searches)\n",
	       exact.minClearance, capped.minClearance, capped.work.cappedSearches);
	CHECK(exact.work.cappedSearches == 0, "default budget: %ld capped searches counted", exact.work.cappedSearches);
	CHECK(capped.work.cappedSearches > 0, "budget 7: no capped search counted in the run outcome");
	/* the run summary says so (and says nothing when no search was capped) */
	for (int k = 0; k < 2; ++k) {
		FILE *f = tmpfile();
		ssCli_PrintRunSummary(f, s, k ? &capped : &exact, "out");
		rewind(f);
		char line[512];
		int warned = 0;
		while (fgets(line, sizeof line, f))
			warned |= strncmp(line, "WARNING", 7) == 0 && strstr(line, "clearance searches stopped") != NULL;
		fclose(f);
		CHECK(warned == k, "run summary %s the capped-search warning", k ? "lacks" : "has");
	}
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssDiag_Free(&d);
}

int main(void)
{
	ssContact_InitProcess();
	ssGeomPart skirt = gt_part(SS_SHAPE_TUBE, 0.6, 0.62, 1.0), nozzle = gt_part(SS_SHAPE_FRUSTUM, 0.45, 0.25, 0.9);
	gtScene *t = gt_scene(1, &skirt, 1, &nozzle);
	/* BEYOND (nozzle wholly past the skirt's end, tilted): rim circle terms (circMin's 6
	 * seeds plus splits, about 10 values since its second-order bound; 7 leave one split) */
	posePair(t, "beyond the end, tilt 0.2", 0.98, 0.2, 7, 0);
	/* INNER with the exit inside and the throat end out: rim radii (rimMaxRho: 17 samples per
	 * rim, a budget of 5 stops the first split) */
	posePair(t, "in the bore, tilt 0.08", 0.3, 0.08, 5, 1);
	gt_free(t);
	runLevel();
	if (failures) fprintf(stderr, "%d failures\n", failures);
	return failures ? 1 : 0;
}
