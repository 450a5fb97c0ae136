/*
 * Embedding stagesep: load a scenario, run its nominal case into a result folder, print how
 * the run ended. Only <stagesep/stagesep.h>: the core's types are opaque to this program.
 * Usage: embed SCENARIO OUTDIR   (exit 0: the run completed, 1: it failed, 2: bad input)
 */
#include <stagesep/stagesep.h>

#include <stdio.h>

#ifndef EMBED_PLUGIN_DIR
#define EMBED_PLUGIN_DIR "" /* only STAGESEP_PLUGIN_PATH and the default folder then */
#endif

int main(int argc, char **argv)
{
	if (argc != 3) {
		fprintf(stderr, "usage: %s SCENARIO OUTDIR\n", argv[0]);
		return 2;
	}
	ssDiag *diag = ssDiag_New();
	ssRegistry *reg = ssCreateRegistry(1);
	if (!diag || !reg || (EMBED_PLUGIN_DIR[0] && ssRegistry_AddFolder(reg, EMBED_PLUGIN_DIR) != 0)) {
		fprintf(stderr, "out of memory\n");
		return 2;
	}
	int rc = 2;
	ssScenario *scenario = ssLoadScenario(argv[1], reg, diag);
	if (scenario) {
		ssRunSummary summary;
		if (ssRunToFolder(scenario, argv[2], &summary, diag) == 0) {
			printf("status %s\n", summary.completed ? "ok" : "failed");
			printf("requirements_met %d\n", summary.requirementsMet);
			printf("t_final %.17g\n", summary.tFinal);
			if (summary.hasGeometry) /* m and s; the least clearance is the answer most runs are for */
				printf("min_clearance %.17g\nt_min_clearance %.17g\n", summary.minClearance,
				       summary.tMinClearance);
			if (!summary.completed) printf("message %s\n", summary.message);
			rc = summary.completed ? 0 : 1;
		}
		ssScenario_Destroy(scenario);
	}
	ssDiag_Print(diag, stderr); /* warnings too, on success */
	ssRegistry_Destroy(reg);
	ssDiag_Delete(diag);
	return rc;
}
