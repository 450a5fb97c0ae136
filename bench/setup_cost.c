/*
 * Benchmark: what a run's setup costs next to the run (issue 12: "nothing re-parsed, re-read
 * or re-built per run that does not change"). For paper_cold, paper_spring and paper_cold
 * with its nozzle as an STL mesh (convex: a hull; not convex: a triangle shell), parsed once
 * as in a campaign:
 *   parse      ssLoadScenario
 *   setup      ssSimulate_Check: a run's setup and teardown without the integration (plugins
 *              and integrator created, geometry set up, one clearance query), the first call
 *              and the mean of the later ones
 *   build      ssCreateGeometry + ssGeometry_Destroy: building the geometry from the scenario
 *              alone (STL read, mesh classified, bounding balls): what every run's setup
 *              did before the shapes were kept in the scenario
 *   geometry   ssGeometry_Create + ssGeometry_Destroy over the scenario's shapes: what a
 *              run's setup does now
 *   run        ssSimulate of the nominal run (no history), mean
 * and the setup's share of a run. Then the geometry build alone for larger meshes (a CAD
 * nozzle has 1e4-1e5 triangles). Prints figures; not a test (shared machines are noisy).
 *
 *   bench_setup_cost [RUNS]      (RUNS of paper_cold/paper_spring, default 20; meshes: 2)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "contact/contact.h"
#include "scenario/scenario.h"
#include "sim/sim.h"
#include "sstmp.h"
#include "sststl.h"

static double now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int bench(const char *label, const char *path, int runs, int setups)
{
	ssDiag d;
	ssDiag_Init(&d);
	ssRegistry *reg = ssCreateRegistry(1);
	double t0 = now();
	ssScenario *s = ssLoadScenario(path, reg, &d);
	double tParse = now() - t0;
	if (!s) {
		ssDiag_Print(&d, stderr);
		return -1;
	}
	ssSetupCheck chk;
	t0 = now();
	int rc = ssSimulate_Check(s, &chk, &d);
	double tFirst = now() - t0;
	t0 = now();
	for (int i = 0; i < setups && rc == 0; ++i) rc = ssSimulate_Check(s, &chk, &d);
	double tSetup = (now() - t0) / setups;
	ssContact_InitThread();
	t0 = now();
	for (int i = 0; i < setups && rc == 0; ++i) {
		ssGeometry *g = ssCreateGeometry(s, &d);
		if (!g) rc = -1;
		ssGeometry_Destroy(g);
	}
	double tBuild = (now() - t0) / setups;
	const ssShapes *shapes = ssShapes_OfScenario(s, &d);
	t0 = now();
	for (int i = 0; i < setups && rc == 0 && shapes; ++i) {
		ssGeometry *g = ssGeometry_Create(shapes);
		if (!g) rc = -1;
		ssGeometry_Destroy(g);
	}
	double tGeometry = (now() - t0) / setups;
	ssRunOptions opt = ssDefaultRunOptions();
	opt.quiet = 1;
	ssRunOutcome out;
	t0 = now();
	for (int i = 0; i < runs && rc == 0; ++i)
		if (ssSimulate(s, &opt, NULL, &out, &d) != 0 || out.status != SS_RUN_OK) rc = -1;
	double tRun = (now() - t0) / runs;
	if (rc != 0) {
		ssDiag_Print(&d, stderr);
	} else {
		printf("%-20s parse %7.2f ms  setup first %7.1f us later %7.1f us  build %7.1f us  geometry %6.2f us"
		       "  run %8.2f ms  setup/run %5.2f %%\n",
		       label, tParse * 1e3, tFirst * 1e6, tSetup * 1e6, tBuild * 1e6, tGeometry * 1e6, tRun * 1e3,
		       100 * tSetup / tRun);
	}
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssDiag_Free(&d);
	return rc;
}

/* the geometry build alone for a nozzle mesh of 4 * segments triangles */
static int buildOnly(const char *dir, int segments, int shell)
{
	char stl[64], yaml[64];
	snprintf(stl, sizeof stl, "n%d_%d.stl", segments, shell);
	snprintf(yaml, sizeof yaml, "n%d_%d.yaml", segments, shell);
	char *stlPath = malloc(strlen(dir) + sizeof stl + 2);
	sprintf(stlPath, "%s/%s", dir, stl);
	int tris = sst_writeNozzleStl(stlPath, segments, shell);
	char *path = sst_writeMeshScenario(SS_SOURCE_DIR "/examples/paper_cold.yaml", dir, yaml, stl, NULL);
	free(stlPath);
	if (tris < 0 || !path) return -1;
	ssDiag d;
	ssDiag_Init(&d);
	ssRegistry *reg = ssCreateRegistry(1);
	ssScenario *s = ssLoadScenario(path, reg, &d);
	free(path);
	int rc = s ? 0 : -1;
	double best = 1e30, bestRun = 1e30;
	for (int i = 0; i < 3 && rc == 0; ++i) {
		double t0 = now();
		ssGeometry *g = ssCreateGeometry(s, &d);
		double e = now() - t0;
		if (!g) rc = -1;
		ssGeometry_Destroy(g);
		if (e < best) best = e;
	}
	const ssShapes *shapes = rc == 0 ? ssShapes_OfScenario(s, &d) : NULL;
	for (int i = 0; i < 3 && shapes; ++i) {
		double t0 = now();
		ssGeometry *g = ssGeometry_Create(shapes);
		double e = now() - t0;
		if (!g) rc = -1;
		ssGeometry_Destroy(g);
		if (e < bestRun) bestRun = e;
	}
	if (!shapes) rc = -1;
	if (rc == 0)
		printf("  %-6s mesh %5d triangles: build (STL read, classified) %9.3f ms, a run's geometry over the built "
		       "shapes %6.2f us (best of 3)\n",
		       shell ? "shell" : "convex", tris, best * 1e3, bestRun * 1e6);
	else ssDiag_Print(&d, stderr);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssDiag_Free(&d);
	return rc;
}

int main(int argc, char **argv)
{
	int runs = argc > 1 ? atoi(argv[1]) : 20;
	if (runs < 1) runs = 1;
	ssContact_InitProcess();
	int rc = 0;
	rc |= bench("paper_cold", SS_SOURCE_DIR "/examples/paper_cold.yaml", runs, 10 * runs);
	rc |= bench("paper_spring", SS_SOURCE_DIR "/examples/paper_spring.yaml", runs, 10 * runs);
	const char *dir = sst_mkdtemp("setup_");
	for (int shell = 0; shell < 2; ++shell) {
		/* 16 segments: 64 triangles, a run of a few seconds (hull and shell queries are the
		 * slow general paths) */
		char stl[64], *stlPath = malloc(strlen(dir) + sizeof stl + 2);
		snprintf(stl, sizeof stl, "nozzle_%s.stl", shell ? "shell" : "convex");
		sprintf(stlPath, "%s/%s", dir, stl);
		int tris = sst_writeNozzleStl(stlPath, 16, shell);
		free(stlPath);
		char *path = sst_writeMeshScenario(SS_SOURCE_DIR "/examples/paper_cold.yaml", dir,
		                                   shell ? "shell.yaml" : "convex.yaml", stl, NULL);
		char label[64];
		snprintf(label, sizeof label, "paper_cold %s %d", shell ? "shell" : "hull", tris);
		rc |= tris < 0 || !path || bench(label, path, 2, 20) != 0;
		free(path);
	}
	printf("the nozzle mesh alone (paper_cold):\n");
	for (int shell = 0; shell < 2; ++shell)
		for (int segments = 16; segments <= 2048; segments *= 8) rc |= buildOnly(dir, segments, shell);
	return sst_finish(rc != 0);
}
