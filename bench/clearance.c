/*
 * Clearance query cost (issue 12): CPU microseconds per ssGeometry_Query per shape pair and
 * per path (the machine is shared: CPU time, not wall time, so a loaded machine does not
 * inflate the figures), with the path counters of ssGeometryStats per query:
 *   sor  solid of revolution against a tube, exact INNER/BEYOND class
 *   bore other convex part against a tube, bore / beyond-end path
 *   gen  GJK meridian search; dep escape depth (overlap); rim rim circle term values
 * and the clearance's share of a paper_spring run.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "body/rigidbody.h"
#include "contact/contact.h"
#include "scenario/scenario.h"
#include "sim/sim.h"

static double cpuNow(void)
{
	struct timespec t;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct Case {
	const char *name;
	double pos[3], euler[3];
} Case;

/* one body pair: lower part a (at rest at the origin), upper part b at the cases' poses */
static void runPair(const char *title, ssGeomPart a, ssGeomPart b, const Case *cases, int n)
{
	ssGeomPart parts[2] = {a, b};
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
	ssDiag d;
	ssDiag_Init(&d);
	ssGeometry *g = ssCreateGeometry(&s, &d);
	ssDiag_Print(&d, stderr);
	ssDiag_Free(&d);
	if (!g)
		return;
	printf("%s\n", title);
	printf("  %-30s %10s %14s %6s %5s %5s %5s %5s %7s\n", "case", "us/query", "clearance[m]", "gjk", "sor", "bore", "gen",
	       "dep", "rim");
	double pos[2][3] = {{0, 0, 0}, {0, 0, 0}}, dcm[2][3][3];
	memset(dcm, 0, sizeof dcm);
	for (int k = 0; k < 3; ++k)
		dcm[0][k][k] = 1;
	for (int c = 0; c < n; ++c) {
		double q[4];
		ssQuat_FromEuler(cases[c].euler, q);
		ssQuat_ToDcm(q, dcm[1]);
		memcpy(pos[1], cases[c].pos, sizeof pos[1]);
		ssGeometryStats s0, s1;
		ssGeometry_Stats(g, &s0);
		ssClearance cl;
		int reps = 0;
		double t0 = cpuNow(), t1;
		do {
			for (int i = 0; i < 10; ++i)
				ssGeometry_Query(g, (const double(*)[3])pos, (const double(*)[3][3])dcm, &cl, NULL, 0);
			reps += 10;
			t1 = cpuNow();
		} while (t1 - t0 < 0.2);
		ssGeometry_Stats(g, &s1);
		double r = reps;
		printf("  %-30s %10.2f %14.9f %6.1f %5.1f %5.1f %5.1f %5.1f %7.1f\n", cases[c].name, 1e6 * (t1 - t0) / reps,
		       cl.distance, (s1.gjkCalls - s0.gjkCalls) / r, (s1.tubeSor - s0.tubeSor) / r,
		       (s1.tubeBore - s0.tubeBore) / r, (s1.tubeGeneral - s0.tubeGeneral) / r,
		       (s1.tubeDepth - s0.tubeDepth) / r, (s1.rimEvals - s0.rimEvals) / r);
	}
	ssGeometry_Destroy(g);
}

static ssGeomPart part(ssShapeKind kind, double d0, double d1, double d2, const char *name)
{
	ssGeomPart p;
	memset(&p, 0, sizeof p);
	p.name = (char *)name;
	p.kind = kind;
	p.dims[0] = d0;
	p.dims[1] = d1;
	p.dims[2] = d2;
	return p;
}

int main(void)
{
	ssContact_InitThread();
	/* the paper's skirt (tube 0.6/0.62 m, 1 m) and nozzle (frustum 0.45/0.25 m, 0.9 m), the
	 * nozzle centre at x along the skirt's axis (skirt from -0.5 to 0.5 m) */
	ssGeomPart skirt = part(SS_SHAPE_TUBE, 0.6, 0.62, 1.0, "skirt");
	const Case nozzle[] = {
		{"inside, coaxial", {0.0, 0, 0}, {0, 0, 0}},
		{"inside, offset 3 cm", {0.0, 0.02, -0.0224}, {0, 0, 0}},
		{"inside, offset + tilt 0.05", {0.0, 0.02, 0.01}, {0.1, 0.05, -0.03}},
		{"front past the end, tilt 0.01", {0.2, 0.01, 0.0}, {0.0, 0.01, 0.005}},
		{"exit past the end, tilt 0.02", {0.8, 0.02, 0.01}, {0.0, 0.02, 0.01}},
		{"all beyond the end, tilt 0.1", {1.3, 0.02, 0.01}, {0.0, 0.1, 0.05}},
		{"outside the skirt (general)", {0.0, 1.3, 0.0}, {0, 0, 0}},
		{"through the wall (depth)", {0.0, 0.16, 0.0}, {0, 0, 0}},
	};
	runPair("frustum nozzle (0.45/0.25 m, 0.9 m) against the tube skirt (0.6/0.62 m, 1 m)", skirt,
	        part(SS_SHAPE_FRUSTUM, 0.45, 0.25, 0.9, "nozzle"), nozzle, (int)(sizeof nozzle / sizeof nozzle[0]));
	const Case box[] = {
		{"inside, offset + tilt 0.05", {0.0, 0.02, 0.01}, {0.1, 0.05, -0.03}},
		{"all beyond the end, tilt 0.1", {1.0, 0.02, 0.01}, {0.0, 0.1, 0.05}},
		{"outside the skirt (general)", {0.0, 1.2, 0.0}, {0, 0, 0}},
		{"through the wall (depth)", {0.0, 0.3, 0.0}, {0, 0, 0}},
	};
	runPair("box (0.6 x 0.5 x 0.5 m) against the tube skirt", skirt, part(SS_SHAPE_BOX, 0.6, 0.5, 0.5, "box"), box,
	        (int)(sizeof box / sizeof box[0]));
	const Case conv[] = {
		{"apart, tilted 0.1 rad", {1.0, 0.05, 0.0}, {0.1, 0.05, 0.0}},
		{"overlap 0.1 m", {0.85, 0.0, 0.0}, {0.0, 0.0, 0.0}},
	};
	runPair("cylinder (0.4 m, 1 m) against a frustum (0.45/0.25 m, 0.9 m)", part(SS_SHAPE_CYLINDER, 0.4, 1.0, 0, "cyl"),
	        part(SS_SHAPE_FRUSTUM, 0.45, 0.25, 0.9, "nozzle"), conv, 2);
	/* the boxes' own cases: conv's positions put two 0.6 m boxes 0.25 m apart in its "overlap" */
	const Case boxes[] = {
		{"apart 0.25 m, tilted", {0.85, 0.05, 0.0}, {0.1, 0.05, 0.0}},
		{"overlap 0.1 m", {0.5, 0.0, 0.0}, {0.0, 0.0, 0.0}},
	};
	runPair("box (0.6 x 0.5 x 0.5 m) against a box", part(SS_SHAPE_BOX, 0.6, 0.5, 0.5, "a"),
	        part(SS_SHAPE_BOX, 0.6, 0.5, 0.5, "b"), boxes, 2);
	/* the general meridian search (branch and bound): a lid over the skirt's open end */
	const Case lid[] = {
		{"over the open end, face-parallel", {0.7, 0.0, 0.0}, {0, 0, 0}},
		{"offset, tilted (outer cylinder)", {0.72, 0.3, 0.1}, {0.3, 0.04, 0.02}},
	};
	runPair("large box (0.3 x 1.6 x 1.6 m) over the skirt's open end", skirt, part(SS_SHAPE_BOX, 0.3, 1.6, 1.6, "lid"), lid,
	        2);
	/* a sphere (closed form) and a capsule (rim terms in its meridian form) beyond the end:
	 * their rim circle terms are constant in azimuth when coaxial */
	const Case ball[] = {
		{"on the axis beyond the end", {0.75, 0, 0}, {0, 0, 0}},
		{"in the bore, offset", {0.0, 0.1, 0.05}, {0, 0, 0}},
	};
	runPair("sphere (0.1 m) against the skirt", skirt, part(SS_SHAPE_SPHERE, 0.1, 0, 0, "ball"), ball, 2);
	const Case caps[] = {
		{"coaxial beyond the end", {1.0, 0, 0}, {0, 0, 0}},
		{"beyond the end, tilt 0.05", {1.0, 0.01, 0}, {0, 0.05, 0.02}},
	};
	runPair("capsule (0.1 m, 0.3 m) against the skirt", skirt, part(SS_SHAPE_CAPSULE, 0.1, 0.3, 0, "cap"), caps, 2);
	const Case tt[] = {{"coaxial, apart 0.1 m", {1.1, 0.0, 0.0}, {0.0, 0.0, 0.0}}};
	runPair("tube against tube (64 wedge pieces)", skirt, part(SS_SHAPE_TUBE, 0.5, 0.55, 1.0, "tube2"), tt, 1);

	/* the clearance's share of a whole run: examples/paper_spring.yaml with its geometry,
	 * against the same run with the geometry taken away (CPU time, least of several) */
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
				double t0 = cpuNow();
				ssSimulate(sc, &opt, NULL, &out, &d2);
				tGeo = fmin(tGeo, cpuNow() - t0);
			}
			int keep[SS_MAX_BODIES];
			for (int b = 0; b < sc->bodyCount; ++b) {
				keep[b] = sc->bodies[b].partCount;
				sc->bodies[b].partCount = 0;
			}
			for (int rep = 0; rep < 20; ++rep) {
				double t0 = cpuNow();
				ssSimulate(sc, &opt, NULL, &out, &d2);
				tNo = fmin(tNo, cpuNow() - t0);
			}
			for (int b = 0; b < sc->bodyCount; ++b) sc->bodies[b].partCount = keep[b];
			printf("paper_spring run (CPU): %.3f ms with geometry, %.3f ms without: clearance is %.0f %% of the run\n",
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
