/*
 * Helpers for the contact tests: two-body scenarios built in memory (no parser), poses,
 * rotations. Header-only (static functions).
 */
#ifndef SS_TEST_GEOMTEST_H
#define SS_TEST_GEOMTEST_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "body/rigidbody.h"
#include "contact/contact.h"

#define GT_PI 3.14159265358979323846

typedef struct gtScene {
	ssScenario s;
	ssBodyDef bodies[2];
	ssGeomPart parts[2][4];
	ssGeometry *g;
	double pos[2][3];
	double dcm[2][3][3];
} gtScene;

static inline ssGeomPart gt_part(ssShapeKind kind, double d0, double d1, double d2)
{
	ssGeomPart p;
	memset(&p, 0, sizeof p);
	p.name = (char *)"part";
	p.kind = kind;
	p.dims[0] = d0;
	p.dims[1] = d1;
	p.dims[2] = d2;
	return p;
}

static inline void gt_eye(double R[3][3])
{
	memset(R, 0, 9 * sizeof(double));
	R[0][0] = R[1][1] = R[2][2] = 1;
}

static inline void gt_euler(const double e[3], double R[3][3])
{
	double q[4], M[3][3];
	ssQuat_FromEuler(e, q);
	ssQuat_ToDcm(q, M);
	memcpy(R, M, sizeof M);
}

/** Rotation by angle about unit axis (Rodrigues). */
static inline void gt_axis_angle(const double ax[3], double ang, double R[3][3])
{
	double n = sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
	double x = ax[0] / n, y = ax[1] / n, z = ax[2] / n, c = cos(ang), s = sin(ang), t = 1 - c;
	double M[3][3] = {{t * x * x + c, t * x * y - s * z, t * x * z + s * y},
	                  {t * x * y + s * z, t * y * y + c, t * y * z - s * x},
	                  {t * x * z - s * y, t * y * z + s * x, t * z * z + c}};
	memcpy(R, M, sizeof M);
}

/** Two bodies with na and nb parts; body poses identity at the origin until set. Aborts
 *  when the geometry cannot be built. */
static inline gtScene *gt_scene(int na, const ssGeomPart *pa, int nb, const ssGeomPart *pb)
{
	gtScene *t = calloc(1, sizeof *t);
	t->s.path = (char *)"test.yaml";
	t->s.bodyCount = 2;
	t->s.bodies = t->bodies;
	t->bodies[0].name = (char *)"lower";
	t->bodies[1].name = (char *)"upper";
	for (int i = 0; i < na; ++i)
		t->parts[0][i] = pa[i];
	for (int i = 0; i < nb; ++i)
		t->parts[1][i] = pb[i];
	t->bodies[0].partCount = na;
	t->bodies[0].parts = t->parts[0];
	t->bodies[1].partCount = nb;
	t->bodies[1].parts = t->parts[1];
	gt_eye(t->dcm[0]);
	gt_eye(t->dcm[1]);
	ssDiag d;
	ssDiag_Init(&d);
	ssContact_InitThread();
	t->g = ssCreateGeometry(&t->s, &d);
	ssDiag_Print(&d, stderr);
	ssDiag_Free(&d);
	if (!t->g) {
		fprintf(stderr, "ssCreateGeometry failed\n");
		abort();
	}
	return t;
}

static inline void gt_free(gtScene *t)
{
	if (t) {
		ssGeometry_Destroy(t->g);
		free(t);
	}
}

static inline double gt_query(gtScene *t, ssClearance *c)
{
	ssClearance tmp;
	if (!c)
		c = &tmp;
	ssGeometry_Query(t->g, (const double(*)[3])t->pos, (const double(*)[3][3])t->dcm, c, NULL, 0);
	return c->distance;
}

static inline void gt_set(gtScene *t, int b, double x, double y, double z)
{
	t->pos[b][0] = x;
	t->pos[b][1] = y;
	t->pos[b][2] = z;
}

#endif
