/*
 * The exact fast paths of convex-against-tube clearance (cvxTubeBore: bore wall, rim, tilted
 * rim) against the general meridian search, which test_clearance.c verifies against closed
 * forms. A frustum and a cylinder nozzle (the examples' parts), a sphere (closed form) and a
 * capsule (bore path; its rim circle terms in its meridian form) at random offsets, tilts and
 * axial positions: deep inside the skirt, sticking out of its end, wholly beyond it, and
 * beyond the other end. Both must give the same signed distance to 1e-9 m (the accuracy
 * the general search itself is verified to), and their nearest points must be as far apart
 * as the distance says.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "body/rigidbody.h"
#include "contact/contact.h"

static double rnd(unsigned *s)
{
	*s = *s * 1103515245u + 12345u;
	return ((*s >> 8) & 0xffffff) / (double)0x1000000;
}

int main(void)
{
	int failures = 0, compared = 0, cases = 0;
	/* frustum, cylinder, sphere (radius 0.4 m), capsule (radius 0.3 m, segment 0.6 m) */
	for (int shape = 0; shape < 4; ++shape) {
		ssGeomPart parts[2];
		memset(parts, 0, sizeof parts);
		parts[0].name = (char *)"skirt";
		parts[0].kind = SS_SHAPE_TUBE;
		parts[0].dims[0] = 0.6;
		parts[0].dims[1] = 0.62;
		parts[0].dims[2] = 1.0;
		parts[1].name = (char *)"nozzle";
		parts[1].kind = shape == 0 ? SS_SHAPE_FRUSTUM : shape == 1 ? SS_SHAPE_CYLINDER : shape == 2 ? SS_SHAPE_SPHERE : SS_SHAPE_CAPSULE;
		parts[1].dims[0] = shape < 2 ? 0.45 : shape == 2 ? 0.4 : 0.3;
		parts[1].dims[1] = shape == 0 ? 0.25 : shape == 1 ? 0.9 : 0.6;
		parts[1].dims[2] = 0.9;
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
		s.path = (char *)"test";
		s.bodyCount = 2;
		s.bodies = bodies;
		ssContact_InitProcess();
		ssContact_InitThread();
		ssDiag d;
		ssDiag_Init(&d);
		ssGeometry *g = ssCreateGeometry(&s, &d);
		ssDiag_Free(&d);
		if (!g) return 1;
		unsigned seed = 12345u + (unsigned)shape;
		for (int i = 0; i < 400; ++i) {
			/* axial position of the nozzle's centre: from deep inside (0) to well beyond the
			 * skirt's end at +0.5 m (1.6), and a few beyond the other end */
			double x = (i % 10 == 0) ? -1.2 - 0.3 * rnd(&seed) : 1.6 * rnd(&seed);
			double off = 0.1 * rnd(&seed), az = 6.283185307179586 * rnd(&seed);
			double tilt = (i % 3 == 0) ? 0.0 : 0.08 * (rnd(&seed) - 0.5);
			double euler[3] = {6.28 * rnd(&seed), tilt, (i % 3 == 0) ? 0.0 : 0.08 * (rnd(&seed) - 0.5)};
			double pos[2][3] = {{0, 0, 0}, {x, off * cos(az), off * sin(az)}}, dcm[2][3][3], q[4];
			memset(dcm, 0, sizeof dcm);
			for (int k = 0; k < 3; ++k) dcm[0][k][k] = 1;
			ssQuat_FromEuler(euler, q);
			ssQuat_ToDcm(q, dcm[1]);
			ssClearance fast, slow;
			ssContact_SetTubeFastPaths(1);
			ssGeometry_Query(g, (const double(*)[3])pos, (const double(*)[3][3])dcm, &fast, NULL, 0);
			ssContact_SetTubeFastPaths(0);
			ssGeometry_Query(g, (const double(*)[3])pos, (const double(*)[3][3])dcm, &slow, NULL, 0);
			ssContact_SetTubeFastPaths(1);
			cases++;
			if (slow.distance <= 0) continue; /* overlap: both take the general depth path */
			compared++;
			double gap = 0;
			for (int k = 0; k < 3; ++k) gap += (fast.pointB[k] - fast.pointA[k]) * (fast.pointB[k] - fast.pointA[k]);
			gap = sqrt(gap);
			if (fabs(fast.distance - slow.distance) > 1e-9 || fabs(gap - fast.distance) > 1e-9) {
				failures++;
				printf("FAIL shape %d case %d x %.4f off %.4f tilt %.4f/%.4f: fast %.12f general %.12f points %.12f\n",
				       shape, i, x, off, euler[1], euler[2], fast.distance, slow.distance, gap);
			}
		}
		ssGeometry_Destroy(g);
	}
	printf("%d poses, %d compared (clear of the skirt), %d failures\n", cases, compared, failures);
	return failures || compared < 400 ? 1 : 0;
}
