/*
 * Clearance query cost: a nozzle (frustum) inside an inter-stage skirt (tube), the case the
 * tube's meridian search exists for. Prints microseconds per ssGeometry_Query for a few
 * poses (coaxial, offset, offset and tilted, nozzle leaving the skirt, in contact) and the
 * GJK / libccd calls per query.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "body/rigidbody.h"
#include "contact/contact.h"
#include "scenario/scenario.h"
#include "sim/sim.h"

static double now(void)
{
	struct timespec t;
	clock_gettime(CLOCK_MONOTONIC, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(void)
{
	ssGeomPart parts[2];
	memset(parts, 0, sizeof parts);
	parts[0].name = (char *)"skirt";
	parts[0].kind = SS_SHAPE_TUBE;
	parts[0].dims[0] = 0.6;
	parts[0].dims[1] = 0.62;
	parts[0].dims[2] = 2.0;
	parts[1].name = (char *)"nozzle";
	parts[1].kind = SS_SHAPE_FRUSTUM;
	parts[1].dims[0] = 0.45; /* exit (back) */
	parts[1].dims[1] = 0.2;  /* throat side (front) */
	parts[1].dims[2] = 0.8;
	ssBodyDef bodies[2];
	memset(bodies, 0, sizeof bodies);
	bodies[0].name = (char *)"lower";
	bodies[0].partCount = 1;
	bodies[0].parts = &parts[0];
	bodies[1].name = (char *)"upper";
	bodies[1].partCount = 1;
	bodies[1].parts = &parts[1];
	ssScenario s;
	memset(&s, 0, sizeof s);
	s.path = (char *)"bench";
	s.bodyCount = 2;
	s.bodies = bodies;
	ssContact_InitThread();
	ssDiag d;
	ssDiag_Init(&d);
	ssGeometry *g = ssCreateGeometry(&s, &d);
	ssDiag_Print(&d, stderr);
	ssDiag_Free(&d);
	if (!g)
		return 1;
	struct {
		const char *name;
		double pos[3], euler[3];
	} cases[] = {
		{"coaxial", {0.3, 0, 0}, {0, 0, 0}},
		{"offset 3 cm", {0.3, 0.02, -0.0224}, {0, 0, 0}},
		{"offset + tilt 0.05 rad", {0.3, 0.02, 0.01}, {0.1, 0.05, -0.03}},
		{"half out of the skirt", {1.2, 0.02, 0.01}, {0.0, 0.02, 0.01}},
		{"touching the wall (overlap)", {0.3, 0.16, 0.0}, {0, 0, 0}},
	};
	double pos[2][3] = {{0, 0, 0}, {0, 0, 0}}, dcm[2][3][3];
	memset(dcm, 0, sizeof dcm);
	for (int k = 0; k < 3; ++k)
		dcm[0][k][k] = 1;
	printf("bench clearance: frustum (r 0.45/0.2 m, 0.8 m) inside tube (0.6/0.62 m, 2 m)\n");
	printf("%-30s %12s %14s %8s %8s\n", "case", "us/query", "clearance[m]", "gjk/q", "ccd/q");
	for (size_t c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
		double q[4];
		ssQuat_FromEuler(cases[c].euler, q);
		ssQuat_ToDcm(q, dcm[1]);
		memcpy(pos[1], cases[c].pos, sizeof pos[1]);
		ssGeometryStats s0, s1;
		ssGeometry_Stats(g, &s0);
		ssClearance cl;
		ssContact ct[8];
		int reps = 0;
		double t0 = now(), t1;
		do {
			for (int i = 0; i < 50; ++i)
				ssGeometry_Query(g, (const double(*)[3])pos, (const double(*)[3][3])dcm, &cl, ct, 8);
			reps += 50;
			t1 = now();
		} while (t1 - t0 < 0.3);
		ssGeometry_Stats(g, &s1);
		printf("%-30s %12.2f %14.9f %8.1f %8.1f\n", cases[c].name, 1e6 * (t1 - t0) / reps, cl.distance,
		       (double)(s1.gjkCalls - s0.gjkCalls) / reps, (double)(s1.penetrationCalls - s0.penetrationCalls) / reps);
	}
	ssGeometry_Destroy(g);
	/* the clearance's share of a whole run: examples/paper_spring.yaml with its geometry,
	 * against the same run with the geometry taken away (best of several, no recording) */
	{
		ssDiag d2;
		ssDiag_Init(&d2);
		ssRegistry *reg = ssCreateRegistry(1);
		ssScenario *sc = ssLoadScenario(SS_SOURCE_DIR "/examples/paper_spring.yaml", reg, &d2);
		if (sc) {
			ssRunOptions opt = ssDefaultRunOptions();
			opt.quiet = 1;
			ssRunOutcome out;
			double tGeo = 1e30, tNo = 1e30;
			for (int rep = 0; rep < 20; ++rep) {
				double t0 = now();
				ssSimulate(sc, &opt, NULL, &out, &d2);
				tGeo = fmin(tGeo, now() - t0);
			}
			int keep[SS_MAX_BODIES];
			for (int b = 0; b < sc->bodyCount; ++b) {
				keep[b] = sc->bodies[b].partCount;
				sc->bodies[b].partCount = 0;
			}
			for (int rep = 0; rep < 20; ++rep) {
				double t0 = now();
				ssSimulate(sc, &opt, NULL, &out, &d2);
				tNo = fmin(tNo, now() - t0);
			}
			for (int b = 0; b < sc->bodyCount; ++b) sc->bodies[b].partCount = keep[b];
			printf("paper_spring run: %.2f ms with geometry, %.2f ms without: clearance is %.0f %% of the run\n",
			       tGeo * 1e3, tNo * 1e3, 100.0 * (tGeo - tNo) / tGeo);
			ssScenario_Destroy(sc);
		} else {
			ssDiag_Print(&d2, stderr);
		}
		ssRegistry_Destroy(reg);
		ssDiag_Free(&d2);
	}
	return 0;
}
