/*
 * One ssShapes shared by several geometries (contact.h: built once per scenario, read-only
 * to the runs). Two geometries over the same shapes, queried in alternation at different
 * poses, must each answer exactly (bit for bit: distance, points, normal, contacts) what a
 * geometry with shapes of its own answers at the same poses in the same order: nothing a
 * query does reaches the shared shapes or the other geometry. A fresh geometry over the
 * shapes after all the queries answers the first pose as the first query did.
 * The scene has every kind of part the shapes hold differently: a tube (analytic), a box and
 * a sphere (ODE primitives: each geometry has its own ODE geoms), a hull and a non-convex
 * STL mesh (triangle shell: arrays shared).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "sstmp.h"
#include "sststl.h"

#include "geomtest.h"

/* 24 poses per sequence (apart and overlapping, both counted below): a query costs up to
 * tens of ms here (the shell's triangles and the parts against the tube, escape depths) */
enum { POSES = 24, MAXC = 16 };

typedef struct Answer {
	ssClearance c;
	int n;
	ssContact k[MAXC];
} Answer;

/* deterministic poses of the upper body around the skirt: from well apart to overlapping */
static void pose(unsigned *seed, double pos[3], double dcm[3][3])
{
	double u[6];
	for (int i = 0; i < 6; ++i) {
		*seed = *seed * 1664525u + 1013904223u;
		u[i] = (double)(*seed >> 8) / 16777216.0 - 0.5; /* [-0.5, 0.5) */
	}
	pos[0] = 3.0 + 1.6 * u[0];
	pos[1] = 0.5 * u[1];
	pos[2] = 0.5 * u[2];
	double e[3] = {u[3], 0.4 * u[4], 0.4 * u[5]};
	gt_euler(e, dcm);
}

static void ask(ssGeometry *g, const double pos[3], const double dcm[3][3], Answer *a)
{
	double P[2][3] = {{0, 0, 0}, {pos[0], pos[1], pos[2]}}, R[2][3][3];
	gt_eye(R[0]);
	memcpy(R[1], dcm, sizeof R[1]);
	memset(a, 0, sizeof *a);
	a->n = ssGeometry_Query(g, (const double(*)[3])P, (const double(*)[3][3])R, &a->c, a->k, MAXC);
}

static int same(const Answer *x, const Answer *y)
{
	return memcmp(&x->c, &y->c, sizeof x->c) == 0 && x->n == y->n &&
	       memcmp(x->k, y->k, sizeof x->k[0] * (size_t)(x->n > 0 ? x->n : 0)) == 0;
}

static void test_shared(void **st)
{
	(void)st;
	const char *dir = sst_mkdtemp("shapes_");
	char stl[4096];
	snprintf(stl, sizeof stl, "%s/bell.stl", dir);
	assert_int_equal(sst_writeNozzleStl(stl, 8, 1), 32);
	static const double hullPts[4][3] = {{0, 0, 0}, {0.2, 0, 0}, {0, 0.2, 0}, {0, 0, 0.2}};
	ssGeomPart lower[2] = {gt_part(SS_SHAPE_TUBE, 0.6, 0.62, 1.0), gt_part(SS_SHAPE_BOX, 0.2, 0.2, 0.2)};
	lower[0].position[0] = 2.0;
	lower[1].position[0] = 2.6;
	lower[1].position[1] = 0.75;
	ssGeomPart upper[3] = {gt_part(SS_SHAPE_MESH, 0, 0, 0), gt_part(SS_SHAPE_SPHERE, 0.1, 0, 0),
	                       gt_part(SS_SHAPE_HULL, 0, 0, 0)};
	upper[0].file = stl;
	upper[0].position[0] = -0.95;
	upper[1].position[0] = -0.4;
	upper[1].position[2] = 0.55;
	upper[2].pointCount = 4;
	upper[2].points = (double *)hullPts;
	upper[2].position[0] = -0.3;
	upper[2].position[1] = -0.6;
	gtScene *own = gt_scene(2, lower, 3, upper);  /* shapes of its own */
	gtScene *own2 = gt_scene(2, lower, 3, upper); /* the second sequence's reference */
	ssDiag d;
	ssDiag_Init(&d);
	ssShapes *shared = ssShapes_Build(&own->s, &d);
	ssDiag_Print(&d, stderr);
	ssDiag_Free(&d);
	assert_non_null(shared);
	ssGeometry *g1 = ssGeometry_Create(shared), *g2 = ssGeometry_Create(shared);
	assert_non_null(g1);
	assert_non_null(g2);
	unsigned seedP = 12345u, seedQ = 777u;
	int differ = 0, overlaps = 0;
	Answer firstP;
	for (int i = 0; i < POSES; ++i) {
		double p[3], P[3][3], q[3], Q[3][3];
		pose(&seedP, p, P);
		pose(&seedQ, q, Q);
		Answer a1, a2, r1, r2;
		ask(g1, p, P, &a1);
		ask(g2, q, Q, &a2);
		ask(own->g, p, P, &r1);
		ask(own2->g, q, Q, &r2);
		if (i == 0) firstP = r1;
		differ += !same(&a1, &r1) + !same(&a2, &r2);
		overlaps += (r1.c.distance <= 0) + (r2.c.distance <= 0);
	}
	printf("%s %d poses x 2 sequences over shared shapes: %d answers differ from own shapes' (%d overlaps)\n",
	       differ == 0 ? "ok  " : "FAIL", POSES, differ, overlaps);
	assert_int_equal(differ, 0);
	assert_true(overlaps > 0 && overlaps < 2 * POSES); /* both regimes, contacts included */
	ssGeometry *g3 = ssGeometry_Create(shared);
	assert_non_null(g3);
	unsigned seed = 12345u;
	double p[3], P[3][3];
	pose(&seed, p, P);
	Answer a3;
	ask(g3, p, P, &a3);
	assert_true(same(&a3, &firstP));
	ssGeometry_Destroy(g1);
	ssGeometry_Destroy(g2);
	ssGeometry_Destroy(g3);
	ssShapes_Destroy(shared);
	gt_free(own);
	gt_free(own2);
}

int main(void)
{
	const struct CMUnitTest tests[] = {cmocka_unit_test(test_shared)};
	ssContact_InitProcess();
	return sst_finish(cmocka_run_group_tests(tests, NULL, NULL));
}
