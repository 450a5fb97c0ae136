/*
 * The geometry is built once per scenario (issues 12 and 14: "a campaign parses once and
 * re-builds nothing per run"): the shapes, STL meshes included, are built by the first run
 * (or by the campaign before it forks its workers) and kept in the scenario. The oracle is
 * the file system: once the shapes are built, the STL file is renamed away, so any later
 * read of it fails the run ("cannot read STL file").
 *   - a run after the rename succeeds, with the same outcome and history bit for bit as the
 *     run that read the file;
 *   - a campaign of 4 runs on 2 workers after the rename: every run succeeds, and runs.csv
 *     is byte-identical to that of the same campaign on a scenario loaded anew with the file
 *     in place (its first run reads it);
 *   - the file is really away: a scenario loaded anew then is refused, naming the file.
 * Before the shapes were kept (each run built its geometry from the file) the run and the
 * campaign after the rename failed: "cannot read STL file".
 * paper_cold with its nozzle as a closed convex mesh of 64 triangles (a hull; about 0.2-0.4
 * s per run).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mc/mc.h"
#include "plugin/registry.h"
#include "sstest.h"
#include "sststl.h"

static int sameRun(const sstRun *a, const sstRun *b)
{
	const ssRunOutcome *x = &a->out, *y = &b->out;
	int same = a->rows == b->rows && a->cols == b->cols && a->rows > 0 &&
	           memcmp(a->data, b->data, sizeof(double) * (size_t)a->rows * (size_t)a->cols) == 0;
	same = same && x->tFinal == y->tFinal && x->minClearance == y->minClearance && x->tMinClearance == y->tMinClearance &&
	       memcmp(x->nearestA, y->nearestA, sizeof x->nearestA) == 0 &&
	       memcmp(x->nearestB, y->nearestB, sizeof x->nearestB) == 0 && x->finalDistance == y->finalDistance &&
	       x->stats.steps == y->stats.steps;
	return same;
}

static int campaign(const ssScenario *s, const char *dir, ssMcResult *res)
{
	ssMcOptions opt;
	ssMc_DefaultOptions(&opt, s);
	opt.runs = 4;
	opt.jobs = 2;
	opt.outDir = dir;
	opt.progress = 0;
	opt.report = NULL;
	ssDiag d;
	ssDiag_Init(&d);
	int rc = ssMc_RunCampaign(s, &opt, res, &d);
	ssDiag_Print(&d, stderr);
	ssDiag_Free(&d);
	return rc;
}

int main(void)
{
	const char *dir = sst_mkdtemp("once_");
	char stl[4096], away[4096], runsA[4096], runsB[4096];
	snprintf(stl, sizeof stl, "%s/nozzle.stl", dir);
	snprintf(away, sizeof away, "%s/nozzle.stl.away", dir);
	SST_CHECK(sst_writeNozzleStl(stl, 16, 0) == 64, "cannot write %s", stl);
	char *path = sst_writeMeshScenario(SS_SOURCE_DIR "/examples/paper_cold.yaml", dir, "mesh.yaml", "nozzle.stl", NULL);
	SST_CHECK(path != NULL, "cannot write the scenario");
	ssRegistry *reg = ssCreateRegistry(1);
	ssScenario *s = path ? sst_load(path, reg) : NULL;
	SST_CHECK(s != NULL, "cannot load %s", path ? path : "?");
	if (!s) return sst_finish(1);

	sstRun first, again;
	SST_CHECK(sst_run(s, &first) == 0, "the first run failed");
	SST_CHECK(first.out.hasGeometry && first.out.minClearance > 0 && first.out.minClearance < 0.2,
	          "the first run's clearance %g m is not the nozzle's in the skirt", first.out.minClearance);
	SST_CHECK(rename(stl, away) == 0, "cannot rename %s", stl);
	SST_CHECK(sst_run(s, &again) == 0, "a run after the STL was renamed away failed: it read the file again");
	SST_CHECK(sameRun(&first, &again), "the second run differs from the first");
	printf("%s runs before and after the STL is gone: %d rows bit-identical, min clearance %.17g m\n",
	       sameRun(&first, &again) ? "ok  " : "FAIL", again.rows, again.out.minClearance);
	sst_free(&first);
	sst_free(&again);

	/* a campaign on 2 workers with the file away */
	ssMcResult res;
	snprintf(runsA, sizeof runsA, "%s/away", dir);
	SST_CHECK(campaign(s, runsA, &res) == 0 && res.runs == 4 && res.ok == 4,
	          "the campaign without the file: %ld of %ld runs ok", res.ok, res.runs);

	/* the file is really away: a scenario loaded anew now is refused, naming it (the parser
	 * checks that a mesh file can be read) */
	{
		ssDiag d;
		ssDiag_Init(&d);
		ssScenario *fresh = ssLoadScenario(path, reg, &d);
		char text[2048] = "";
		FILE *mem = fmemopen(text, sizeof text - 1, "w");
		if (mem) {
			ssDiag_Print(&d, mem);
			fclose(mem);
		}
		SST_CHECK(!fresh && strstr(text, "nozzle.stl") != NULL,
		          "a scenario loaded without its STL file was not refused ('%s'): the oracle is void", text);
		printf("%s a scenario loaded anew without the file is refused: %s", !fresh ? "ok  " : "FAIL", text);
		ssDiag_Free(&d);
		ssScenario_Destroy(fresh);
	}

	/* the same campaign on a scenario loaded anew with the file back */
	SST_CHECK(rename(away, stl) == 0, "cannot rename %s back", away);
	ssScenario *fresh = sst_load(path, reg);
	snprintf(runsB, sizeof runsB, "%s/present", dir);
	SST_CHECK(fresh && campaign(fresh, runsB, &res) == 0 && res.ok == 4, "the campaign with the file failed");
	ssScenario_Destroy(fresh);
	char fa[4200], fb[4200];
	snprintf(fa, sizeof fa, "%s/runs.csv", runsA);
	snprintf(fb, sizeof fb, "%s/runs.csv", runsB);
	size_t na = 0, nb = 0;
	char *a = ssReadFile(fa, &na), *b = ssReadFile(fb, &nb);
	int same = a && b && na == nb && na > 0 && memcmp(a, b, na) == 0;
	SST_CHECK(same, "runs.csv without the file (%zu bytes) differs from runs.csv with it (%zu bytes)", na, nb);
	printf("%s campaign runs.csv with and without the STL file: %zu and %zu bytes, %s\n", same ? "ok  " : "FAIL", na, nb,
	       same ? "identical" : "different");
	free(a);
	free(b);

	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	free(path);
	return sst_finish(sst_failures);
}
