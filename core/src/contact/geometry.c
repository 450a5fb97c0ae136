/*
 * Building the stage geometry from the scenario (issue 4): every part's shape checked and
 * turned into a convex support function, a tube or a triangle shell (STL meshes), with its
 * bounding ball, once per scenario (ssShapes); a run's ssGeometry copies the parts (their
 * arrays shared) and makes its own ODE geoms for the shapes ODE collides natively.
 */
#include <math.h>
#include <ode/ode.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "body/rigidbody.h"
#include "contact/contact_internal.h"

static void ballOfPoints(const double *p, int n, double c[3], double *rad)
{
	c[0] = c[1] = c[2] = 0;
	for (int i = 0; i < n; ++i)
		for (int k = 0; k < 3; ++k)
			c[k] += p[3 * i + k] / n;
	double r2 = 0;
	for (int i = 0; i < n; ++i) {
		double d[3] = {p[3 * i] - c[0], p[3 * i + 1] - c[1], p[3 * i + 2] - c[2]};
		if (dot3(d, d) > r2)
			r2 = dot3(d, d);
	}
	*rad = sqrt(r2);
}

/* A triangle soup is convex when every vertex lies on the inner side (towards the
 * centroid) of every triangle's plane, to 1e-9 of the mesh size. */
static int meshIsConvex(const double *tri, int ntri, const double c[3], double size)
{
	for (int t = 0; t < ntri; ++t) {
		const double *a = tri + 9 * t, *b = a + 3, *cc = a + 6;
		double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, ac[3] = {cc[0] - a[0], cc[1] - a[1], cc[2] - a[2]};
		double n[3] = {ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2], ab[0] * ac[1] - ab[1] * ac[0]};
		double nn = norm3(n);
		if (!(nn > 0))
			continue; /* degenerate triangle */
		for (int k = 0; k < 3; ++k)
			n[k] /= nn;
		double dc[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
		double sc = dot3(n, dc);
		if (sc > 0)
			for (int k = 0; k < 3; ++k)
				n[k] = -n[k];
		for (int v = 0; v < 3 * ntri; ++v) {
			const double *q = tri + 3 * v;
			double dq[3] = {q[0] - a[0], q[1] - a[1], q[2] - a[2]};
			if (dot3(n, dq) > 1e-9 * size)
				return 0;
		}
	}
	return 1;
}

static int buildPart(GPart *P, const ssGeomPart *gp, int bi, int pi, const ssScenario *s, ssDiag *diag)
{
	char path[96];
	snprintf(path, sizeof path, "bodies[%d].geometry[%d]", bi, pi);
#define PART_ERR(...)                                                                            \
	do {                                                                                         \
		ssDiag_Add(diag, SS_DIAG_ERROR, s->path, gp->loc.line, gp->loc.column, path, __VA_ARGS__); \
		return -1;                                                                               \
	} while (0)
	memset(P, 0, sizeof *P);
	P->index = pi;
	P->name = gp->name;
	P->kind = gp->kind;
	double q[4];
	ssQuat_FromEuler(gp->euler, q);
	ssQuat_ToDcm(q, P->Rp);
	memcpy(P->pp, gp->position, sizeof P->pp);
	const double *d = gp->dims;
	ssCvx *cv = &P->cvx;
	P->mode = PM_CONVEX;
	switch (gp->kind) {
	case SS_SHAPE_SPHERE:
		if (!(d[0] > 0))
			PART_ERR("sphere radius must be > 0 (got %g m)", d[0]);
		cv->kind = SS_CVX_SPHERE;
		cv->a = d[0];
		cv->curved = 1;
		P->br = d[0];
		break;
	case SS_SHAPE_BOX:
		if (!(d[0] > 0 && d[1] > 0 && d[2] > 0))
			PART_ERR("box lengths must be > 0");
		cv->kind = SS_CVX_BOX;
		cv->a = d[0] / 2;
		cv->b = d[1] / 2;
		cv->c = d[2] / 2;
		P->br = 0.5 * sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
		break;
	case SS_SHAPE_CAPSULE:
		if (!(d[0] > 0 && d[1] >= 0))
			PART_ERR("capsule needs radius > 0 and length >= 0");
		cv->kind = SS_CVX_CAPSULE;
		cv->a = d[0];
		cv->h = d[1] / 2;
		cv->curved = 1;
		P->br = d[0] + d[1] / 2;
		P->odeAxisZ = 1;
		break;
	case SS_SHAPE_CYLINDER:
		if (!(d[0] > 0 && d[1] > 0))
			PART_ERR("cylinder needs radius > 0 and length > 0");
		cv->kind = SS_CVX_CYLINDER;
		cv->a = d[0];
		cv->h = d[1] / 2;
		cv->curved = 1;
		P->br = hypot(d[0], d[1] / 2);
		P->odeAxisZ = 1;
		break;
	case SS_SHAPE_FRUSTUM:
		if (!(d[0] >= 0 && d[1] >= 0 && d[0] + d[1] > 0 && d[2] > 0))
			PART_ERR("frustum needs radii >= 0 (not both 0) and length > 0");
		cv->kind = SS_CVX_FRUSTUM;
		cv->a = d[0];
		cv->b = d[1];
		cv->h = d[2] / 2;
		cv->curved = 1;
		P->br = hypot(fmax(d[0], d[1]), d[2] / 2);
		break;
	case SS_SHAPE_TUBE:
		if (!(d[0] >= 0 && d[1] > d[0] && d[2] > 0))
			PART_ERR("tube needs 0 <= inner_radius < outer_radius and length > 0");
		if (d[0] == 0) { /* a solid cylinder */
			cv->kind = SS_CVX_CYLINDER;
			cv->a = d[1];
			cv->h = d[2] / 2;
			cv->curved = 1;
		} else {
			P->mode = PM_TUBE;
			P->tube.ri = d[0];
			P->tube.ro = d[1];
			P->tube.h = d[2] / 2;
		}
		P->br = hypot(d[1], d[2] / 2);
		break;
	case SS_SHAPE_HULL:
		if (gp->pointCount < 1 || !gp->points)
			PART_ERR("hull needs at least one point");
		P->npts = gp->pointCount;
		P->pts = malloc(sizeof(double) * 3 * (size_t)P->npts);
		if (!P->pts)
			PART_ERR("out of memory");
		memcpy(P->pts, gp->points, sizeof(double) * 3 * (size_t)P->npts);
		cv->kind = SS_CVX_POINTS;
		cv->pts = P->pts;
		cv->npts = P->npts;
		ballOfPoints(P->pts, P->npts, P->bc, &P->br);
		break;
	case SS_SHAPE_MESH: {
		char err[512];
		if (!gp->file)
			PART_ERR("mesh needs a file");
		int n = ssContact_LoadStl(gp->file, &P->tri, err, sizeof err);
		if (n < 0)
			PART_ERR("%s", err);
		P->ntri = n;
		P->npts = 3 * n;
		P->pts = P->tri; /* the vertices, 3 per triangle */
		ballOfPoints(P->pts, P->npts, P->bc, &P->br);
		if (meshIsConvex(P->tri, n, P->bc, 2 * P->br + 1e-300)) {
			cv->kind = SS_CVX_POINTS;
			cv->pts = P->pts;
			cv->npts = P->npts;
		} else {
			P->mode = PM_SHELL;
			P->triBall = malloc(sizeof(double) * 4 * (size_t)n);
			if (!P->triBall)
				PART_ERR("out of memory");
			for (int t = 0; t < n; ++t)
				ballOfPoints(P->tri + 9 * t, 3, P->triBall + 4 * t, P->triBall + 4 * t + 3);
		}
		break;
	}
	default:
		PART_ERR("unknown shape kind %d", (int)gp->kind);
	}
#undef PART_ERR
	return 0;
}

void ssShapes_Destroy(ssShapes *sh)
{
	if (!sh)
		return;
	for (int b = 0; b < sh->bodyCount; ++b) {
		GBody *B = &sh->bodies[b];
		for (int i = 0; i < B->partCount; ++i) {
			GPart *P = &B->parts[i];
			if (P->tri)
				free(P->tri);
			else
				free(P->pts);
			free(P->triBall);
		}
		free(B->parts);
	}
	free(sh->bodies);
	free(sh);
}

static void destroyBuilt(ssScenarioBuilt *self) { ssShapes_Destroy((ssShapes *)self); }

#define BUILD_OOM(what) ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, "geometry", "out of memory building %s", what)

ssShapes *ssShapes_Build(const ssScenario *s, ssDiag *diag)
{
	int any = 0;
	for (int b = 0; b < s->bodyCount; ++b)
		any += s->bodies[b].partCount > 0;
	if (!any)
		return NULL;
	ssShapes *sh = calloc(1, sizeof *sh);
	if (!sh) {
		BUILD_OOM("the geometry");
		return NULL;
	}
	sh->built.destroy = destroyBuilt;
	sh->bodyCount = s->bodyCount;
	sh->bodies = calloc((size_t)s->bodyCount, sizeof *sh->bodies);
	if (!sh->bodies) {
		BUILD_OOM("the geometry");
		free(sh);
		return NULL;
	}
	int fail = 0;
	for (int b = 0; b < s->bodyCount; ++b) { /* every body's problems are reported */
		const ssBodyDef *bd = &s->bodies[b];
		GBody *B = &sh->bodies[b];
		if (bd->partCount <= 0)
			continue;
		B->parts = calloc((size_t)bd->partCount, sizeof *B->parts);
		if (!B->parts) {
			BUILD_OOM("the parts");
			fail = 1;
			break;
		}
		B->partCount = bd->partCount;
		for (int i = 0; i < bd->partCount; ++i)
			if (buildPart(&B->parts[i], &bd->parts[i], b, i, s, diag) != 0)
				fail = 1;
	}
	if (fail) {
		ssShapes_Destroy(sh);
		return NULL;
	}
	return sh;
}

int ssShapes_PartBall(const ssShapes *sh, int body, int part, double centreB[3], double *radius)
{
	if (!sh || body < 0 || body >= sh->bodyCount || part < 0 || part >= sh->bodies[body].partCount)
		return -1;
	const GPart *P = &sh->bodies[body].parts[part];
	for (int k = 0; k < 3; ++k)
		centreB[k] = P->pp[k] + P->Rp[k][0] * P->bc[0] + P->Rp[k][1] * P->bc[1] + P->Rp[k][2] * P->bc[2];
	*radius = P->br;
	return 0;
}

const ssShapes *ssShapes_OfScenario(const ssScenario *s, ssDiag *diag)
{
	/* the scenario is const to its users; builtGeometry is the one field written after the
	 * parse, once, atomically (scenario.h) */
	ssScenario *cache = (ssScenario *)s;
	ssScenarioBuilt *have = atomic_load_explicit(&cache->builtGeometry, memory_order_acquire);
	if (have)
		return (const ssShapes *)have;
	ssShapes *sh = ssShapes_Build(s, diag);
	if (!sh)
		return NULL;
	ssScenarioBuilt *expected = NULL;
	if (!atomic_compare_exchange_strong_explicit(&cache->builtGeometry, &expected, &sh->built, memory_order_acq_rel,
	                                             memory_order_acquire)) {
		ssShapes_Destroy(sh); /* another thread's build came first */
		return (const ssShapes *)expected;
	}
	return sh;
}

void ssGeometry_Destroy(ssGeometry *g)
{
	if (!g)
		return;
	for (int b = 0; b < g->bodyCount; ++b) {
		GBody *B = &g->bodies[b];
		free(B->parts); /* the copies: their arrays are the shapes' */
		if (B->space)
			dSpaceDestroy(B->space); /* destroys its geoms (cleanup mode on) */
	}
	free(g->bodies);
	free(g->pairs);
	free(g->pairSlot);
	ssShapes_Destroy(g->ownShapes);
	free(g);
}

/* ODE's own geom for the primitives ODE collides natively (sphere, box, capsule, cylinder);
 * the sizes come back exactly from the support parameters (halving and doubling are exact) */
static dGeomID createOdeGeom(const GPart *P, dSpaceID space)
{
	const ssCvx *cv = &P->cvx;
	switch (P->kind) {
	case SS_SHAPE_SPHERE:
		return dCreateSphere(space, cv->a);
	case SS_SHAPE_BOX:
		return dCreateBox(space, 2 * cv->a, 2 * cv->b, 2 * cv->c);
	case SS_SHAPE_CAPSULE:
		return dCreateCapsule(space, cv->a, 2 * cv->h);
	case SS_SHAPE_CYLINDER:
		return dCreateCylinder(space, cv->a, 2 * cv->h);
	default:
		return NULL;
	}
}

ssGeometry *ssGeometry_Create(const ssShapes *sh)
{
	ssContact_InitProcess();
	ssGeometry *g = calloc(1, sizeof *g);
	if (!g)
		return NULL;
	g->shapes = sh;
	g->bodyCount = sh->bodyCount;
	g->bodies = calloc((size_t)sh->bodyCount, sizeof *g->bodies);
	if (!g->bodies) {
		free(g);
		return NULL;
	}
	int fail = 0;
	for (int b = 0; b < sh->bodyCount && !fail; ++b) {
		const GBody *S = &sh->bodies[b];
		GBody *B = &g->bodies[b];
		if (S->partCount <= 0)
			continue;
		B->space = dSimpleSpaceCreate(0);
		B->parts = malloc(sizeof *B->parts * (size_t)S->partCount);
		if (!B->space || !B->parts) {
			fail = 1;
			break;
		}
		memcpy(B->parts, S->parts, sizeof *B->parts * (size_t)S->partCount);
		B->partCount = S->partCount;
		for (int i = 0; i < B->partCount; ++i) {
			GPart *P = &B->parts[i];
			P->geom = createOdeGeom(P, B->space);
			if (!P->geom && (P->kind == SS_SHAPE_SPHERE || P->kind == SS_SHAPE_BOX || P->kind == SS_SHAPE_CAPSULE ||
			                 P->kind == SS_SHAPE_CYLINDER))
				fail = 1;
		}
	}
	long cap = 0;
	for (int a = 0; a < g->bodyCount; ++a)
		for (int b = a + 1; b < g->bodyCount; ++b)
			cap += (long)g->bodies[a].partCount * g->bodies[b].partCount;
	g->pairCap = (int)cap;
	g->pairs = malloc(sizeof *g->pairs * (size_t)(cap > 0 ? cap : 1));
	g->pairSlot = malloc(sizeof *g->pairSlot * (size_t)g->bodyCount * (size_t)g->bodyCount);
	if (g->pairSlot)
		for (int k = 0; k < g->bodyCount * g->bodyCount; ++k)
			g->pairSlot[k] = -1;
	if (fail || !g->pairs || !g->pairSlot) {
		ssGeometry_Destroy(g);
		return NULL;
	}
	return g;
}

ssGeometry *ssCreateGeometry(const ssScenario *s, ssDiag *diag)
{
	ssShapes *sh = ssShapes_Build(s, diag);
	if (!sh)
		return NULL;
	ssGeometry *g = ssGeometry_Create(sh);
	if (!g) {
		ssShapes_Destroy(sh);
		BUILD_OOM("the geometry");
		return NULL;
	}
	g->ownShapes = sh;
	return g;
}

/* index of the body pair {a, b} in pairSlot (a < b), -1 when it is no pair of g */
static int slotIndex(const ssGeometry *g, int a, int b)
{
	if (a < 0 || b < 0 || a >= g->bodyCount || b >= g->bodyCount || a == b)
		return -1;
	return a < b ? a * g->bodyCount + b : b * g->bodyCount + a;
}

int ssGeometry_SetIgnoredPairs(ssGeometry *g, int count, const int (*pairs)[2])
{
	for (int k = 0; k < count; ++k)
		if (slotIndex(g, pairs[k][0], pairs[k][1]) < 0)
			return -1;
	for (int k = 0; k < g->bodyCount * g->bodyCount; ++k)
		if (g->pairSlot[k] == -2)
			g->pairSlot[k] = -1;
	for (int k = 0; k < count; ++k) {
		int i = slotIndex(g, pairs[k][0], pairs[k][1]);
		if (g->pairSlot[i] >= 0)
			g->trackedCount = 0; /* a tracked pair that is now ignored: the tracked list is void */
		g->pairSlot[i] = -2;
	}
	if (g->trackedCount == 0)
		for (int k = 0; k < g->bodyCount * g->bodyCount; ++k)
			if (g->pairSlot[k] >= 0)
				g->pairSlot[k] = -1;
	return 0;
}

int ssGeometry_SetTrackedPairs(ssGeometry *g, int count, const int (*pairs)[2])
{
	for (int k = 0; k < count; ++k) {
		int i = slotIndex(g, pairs[k][0], pairs[k][1]);
		if (i < 0 || g->pairSlot[i] == -2)
			return -1;
	}
	for (int k = 0; k < g->bodyCount * g->bodyCount; ++k)
		if (g->pairSlot[k] >= 0)
			g->pairSlot[k] = -1;
	for (int k = 0; k < count; ++k)
		g->pairSlot[slotIndex(g, pairs[k][0], pairs[k][1])] = k;
	g->trackedCount = count;
	return 0;
}

void ssGeometry_Stats(const ssGeometry *g, ssGeometryStats *out) { *out = g->stats; }
