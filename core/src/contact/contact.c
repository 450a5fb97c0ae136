/*
 * Stage geometry, clearance and contacts (issue 4). See docs/contact.md for the algorithms.
 *
 * Every part becomes one of three things (built in geometry.c):
 *   CONVEX  sphere, box, capsule, cylinder, frustum/cone, hull, convex STL mesh: an exact
 *           support function (ssCvx). Distance: GJK. Overlap: libccd MPR/EPA depth.
 *   TUBE    hollow cylinder: handled analytically (tube.c) as the union of its meridian
 *           rectangles (dist(S, T) = min over theta of dist(S, R_theta), each R_theta
 *           convex) for the clearance, and the escape depth or wedge pieces for overlaps.
 *   SHELL   non-convex STL mesh: the set of its triangles (each convex), a surface.
 * ODE geoms (one simple space per body) exist for sphere, box, capsule and cylinder parts;
 * overlapping pairs of those get ODE's contact manifold (dCollide), all others one contact
 * from libccd. This file: process/thread setup, convex pairs and the query.
 */
#include <math.h>
#include <ode/ode.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "contact/contact_internal.h"

/* ------------------------------------------------------------------------------------ */
/* query profile (benchmarks)                                                           */
/* ------------------------------------------------------------------------------------ */

static int gProfiling = 0;
static _Thread_local ssContactProfile gProfile;
void ssContact_SetProfiling(int on) { gProfiling = on != 0; }
void ssContact_GetProfile(ssContactProfile *out) { *out = gProfile; }
void ssContact_ResetProfile(void) { memset(&gProfile, 0, sizeof gProfile); }
const char *ssContact_PathName(ssContactPath path)
{
	static const char *const names[SS_PATH_COUNT] = {"sor", "bore", "general", "depth", "convex"};
	return path >= 0 && path < SS_PATH_COUNT ? names[path] : "?";
}
static double profileNow(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
/* the path that answered a part pair, from the statistics' change over its evaluation (the
 * escape depth's apart tests count sor/bore/general calls too: the depth decides) */
static ssContactPath profilePath(const ssGeometryStats *before, const ssGeometryStats *after)
{
	if (after->tubeDepth > before->tubeDepth)
		return SS_PATH_DEPTH;
	if (after->tubeGeneral > before->tubeGeneral)
		return SS_PATH_GENERAL;
	if (after->tubeSor > before->tubeSor)
		return SS_PATH_SOR;
	if (after->tubeBore > before->tubeBore)
		return SS_PATH_BORE;
	return SS_PATH_CONVEX;
}

/* ------------------------------------------------------------------------------------ */
/* process and thread setup                                                             */
/* ------------------------------------------------------------------------------------ */
/* process and thread setup                                                             */
/* ------------------------------------------------------------------------------------ */

static pthread_once_t gOdeOnce = PTHREAD_ONCE_INIT;
static void odeInitOnce(void) { dInitODE2(0); }
void ssContact_InitProcess(void) { pthread_once(&gOdeOnce, odeInitOnce); }
void ssContact_InitThread(void)
{
	ssContact_InitProcess();
	dAllocateODEDataForThread(dAllocateMaskAll);
}

/* ------------------------------------------------------------------------------------ */
/* part pair results and convex pairs                                                   */
/* ------------------------------------------------------------------------------------ */

void ssPairRes_FromGjk(const ssGjkResult *g, const ssCvx *A, const ssCvx *B, PairRes *r)
{
	r->dist = g->distance;
	memcpy(r->pa, g->pa, sizeof r->pa);
	memcpy(r->pb, g->pb, sizeof r->pb);
	for (int k = 0; k < 3; ++k) {
		r->n[k] = g->pb[k] - g->pa[k];
		r->pos[k] = 0.5 * (g->pa[k] + g->pb[k]);
	}
	if (!(norm3(r->n) > 0)) {
		double ca[3], cb[3];
		ssCvx_Center(A, ca);
		ssCvx_Center(B, cb);
		for (int k = 0; k < 3; ++k)
			r->n[k] = cb[k] - ca[k];
	}
	unitOr(r->n, kUnitX);
}

void ssPairRes_FromDepth(double depth, const double n[3], const double pos[3], PairRes *r)
{
	r->dist = -depth;
	memcpy(r->n, n, sizeof r->n);
	memcpy(r->pos, pos, sizeof r->pos);
	for (int k = 0; k < 3; ++k) {
		r->pa[k] = pos[k] + 0.5 * depth * n[k]; /* deepest point of A, inside B */
		r->pb[k] = pos[k] - 0.5 * depth * n[k];
	}
}

void ssPairRes_FromPoints(const double pa[3], const double pb[3], double d, PairRes *r)
{
	r->dist = d;
	memcpy(r->pa, pa, sizeof r->pa);
	memcpy(r->pb, pb, sizeof r->pb);
	for (int k = 0; k < 3; ++k) {
		r->n[k] = pb[k] - pa[k];
		r->pos[k] = 0.5 * (pa[k] + pb[k]);
	}
	unitOr(r->n, kUnitX);
}

void ssPairRes_Flip(PairRes *r)
{
	double t[3];
	memcpy(t, r->pa, sizeof t);
	memcpy(r->pa, r->pb, sizeof t);
	memcpy(r->pb, t, sizeof t);
	for (int k = 0; k < 3; ++k)
		r->n[k] = -r->n[k];
}

static void cvxCvx(Ctx *c, const ssCvx *A, const ssCvx *B, PairRes *r)
{
	ssGjkResult g;
	ssCtx_Gjk(c, A, B, NULL, &g);
	if (!g.overlap && g.distance > 0) {
		ssPairRes_FromGjk(&g, A, B, r);
		return;
	}
	double depth, n[3], pos[3];
	if (ssCtx_Penetrate(c, A, B, &depth, n, pos) == 0) {
		ssPairRes_FromDepth(depth, n, pos, r);
	} else { /* touching: libccd sees no overlap */
		ssPairRes_FromGjk(&g, A, B, r);
		if (g.overlap) {
			ssCvx_Center(A, r->pa);
			ssCvx_Center(B, r->pb);
			memcpy(r->pos, r->pa, sizeof r->pos);
		}
		r->dist = 0;
	}
}

/* ------------------------------------------------------------------------------------ */
/* query                                                                                */
/* ------------------------------------------------------------------------------------ */

static int cmpPair(const void *a, const void *b)
{
	double x = ((const PairItem *)a)->lb, y = ((const PairItem *)b)->lb;
	return x < y ? -1 : x > y;
}

static void placePart(GPart *P, const double pos[3], const double dcm[3][3])
{
	matmul(dcm, P->Rp, P->Rw);
	matvec(dcm, P->pp, P->pw);
	for (int k = 0; k < 3; ++k)
		P->pw[k] += pos[k];
	matvec(P->Rw, P->bc, P->bcw);
	for (int k = 0; k < 3; ++k)
		P->bcw[k] += P->pw[k];
	if (P->mode == PM_CONVEX)
		ssCvx_SetPose(&P->cvx, P->Rw, P->pw);
	if (P->mode == PM_TUBE) {
		memcpy(P->tube.R, P->Rw, sizeof P->Rw);
		memcpy(P->tube.p, P->pw, sizeof P->pw);
	}
	if (P->geom) {
		dMatrix3 R;
		double Rg[3][3];
		if (P->odeAxisZ) { /* ODE axis z -> part x: columns (geom x, y, z) = part (y, z, x) */
			static const double Q[3][3] = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}};
			matmul(P->Rw, Q, Rg);
		} else {
			memcpy(Rg, P->Rw, sizeof Rg);
		}
		for (int i = 0; i < 3; ++i) {
			for (int j = 0; j < 3; ++j)
				R[4 * i + j] = Rg[i][j];
			R[4 * i + 3] = 0;
		}
		dGeomSetPosition(P->geom, P->pw[0], P->pw[1], P->pw[2]);
		dGeomSetRotation(P->geom, R);
	}
}

/* One triangle of a shell part as a world-posed convex. */
static void shellTri(const GPart *P, int t, ssCvx *w)
{
	memset(w, 0, sizeof *w);
	w->kind = SS_CVX_POINTS;
	memcpy(w->own, P->tri + 9 * t, 9 * sizeof(double));
	w->pts = w->own;
	w->npts = 3;
	ssCvx_SetPose(w, P->Rw, P->pw);
}

typedef struct ContactSink {
	ssContact *out;
	int count, cap;
	int ba, bb, pa, pb;
} ContactSink;

static void sinkAdd(ContactSink *k, const PairRes *r)
{
	if (!k || k->count >= k->cap)
		return;
	ssContact *c = &k->out[k->count++];
	c->bodyA = k->ba;
	c->bodyB = k->bb;
	c->partA = k->pa;
	c->partB = k->pb;
	memcpy(c->point, r->pos, sizeof c->point);
	memcpy(c->normal, r->n, sizeof c->normal);
	c->depth = -r->dist;
}

/* Convex or tube item vs part B (any mode). Normal from the item to B. */
static void itemVsPart(Ctx *c, const ssCvx *S, const Tube *TS, double sc[3], double sr, GPart *B,
                       double cutoff, PairRes *best, ContactSink *sink)
{
	PairRes r;
	if (B->mode == PM_SHELL) {
		for (int t = 0; t < B->ntri; ++t) {
			double tc[3], *tb = B->triBall + 4 * t;
			matvec(B->Rw, tb, tc);
			double d[3] = {tc[0] + B->pw[0] - sc[0], tc[1] + B->pw[1] - sc[1], tc[2] + B->pw[2] - sc[2]};
			double lb = norm3(d) - sr - tb[3];
			if (lb > best->dist && lb > cutoff && !(sink && lb <= 0))
				continue;
			ssCvx w;
			shellTri(B, t, &w);
			if (S)
				cvxCvx(c, S, &w, &r);
			else {
				ssTube_ConvexClear(c, &w, TS, &r);
				ssPairRes_Flip(&r);
			}
			if (r.dist <= 0)
				sinkAdd(sink, &r);
			if (r.dist < best->dist)
				*best = r;
		}
		return;
	}
	if (S && B->mode == PM_CONVEX)
		cvxCvx(c, S, &B->cvx, &r);
	else if (S && B->mode == PM_TUBE)
		ssTube_ConvexClear(c, S, &B->tube, &r);
	else if (!S && B->mode == PM_CONVEX) {
		ssTube_ConvexClear(c, &B->cvx, TS, &r);
		ssPairRes_Flip(&r);
	} else
		ssTube_TubeClear(c, TS, &B->tube, fmin(cutoff, best->dist), &r);
	if (r.dist <= 0 && r.dist < HUGE_VAL)
		sinkAdd(sink, &r);
	if (r.dist < best->dist)
		*best = r;
}

static void partPair(Ctx *c, GPart *A, GPart *B, PairRes *best, ContactSink *sink)
{
	best->dist = HUGE_VAL;
	double cutoff = HUGE_VAL;
	if (A->mode == PM_SHELL) {
		for (int t = 0; t < A->ntri; ++t) {
			double tc[3], *tb = A->triBall + 4 * t;
			matvec(A->Rw, tb, tc);
			for (int k = 0; k < 3; ++k)
				tc[k] += A->pw[k];
			double d[3] = {tc[0] - B->bcw[0], tc[1] - B->bcw[1], tc[2] - B->bcw[2]};
			double lb = norm3(d) - tb[3] - B->br;
			if (lb > best->dist && !(sink && lb <= 0))
				continue;
			ssCvx w;
			shellTri(A, t, &w);
			itemVsPart(c, &w, NULL, tc, tb[3], B, cutoff, best, sink);
		}
		return;
	}
	if (A->mode == PM_CONVEX)
		itemVsPart(c, &A->cvx, NULL, A->bcw, A->br, B, cutoff, best, sink);
	else
		itemVsPart(c, NULL, &A->tube, A->bcw, A->br, B, cutoff, best, sink);
}

static void clearanceInit(ssClearance *c)
{
	memset(c, 0, sizeof *c);
	c->distance = HUGE_VAL;
	c->bodyA = c->bodyB = c->partA = c->partB = -1;
}

static void clearanceTake(ssClearance *c, const PairItem *it, const PairRes *r)
{
	c->distance = r->dist;
	c->bodyA = it->ba;
	c->bodyB = it->bb;
	c->partA = it->pa;
	c->partB = it->pb;
	memcpy(c->pointA, r->pa, sizeof r->pa);
	memcpy(c->pointB, r->pb, sizeof r->pb);
	memcpy(c->normal, r->n, sizeof r->n);
}

int ssGeometry_QueryPairs(ssGeometry *g, const double (*position)[3], const double (*dcm)[3][3],
                          ssClearance *out, ssClearance *pairOut, ssContact *contacts, int maxContacts)
{
	g->stats.queries++;
	const int profiling = gProfiling;
	const double queryStart = profiling ? profileNow() : 0;
	Ctx ctx = {.st = &g->stats, .searchTolerance = g->searchTolerance};
	clearanceInit(out);
	int tracked = pairOut ? g->trackedCount : 0;
	for (int k = 0; k < tracked; ++k)
		clearanceInit(&pairOut[k]);
	for (int b = 0; b < g->bodyCount; ++b)
		for (int i = 0; i < g->bodies[b].partCount; ++i)
			placePart(&g->bodies[b].parts[i], position[b], dcm[b]);
	int np = 0;
	for (int a = 0; a < g->bodyCount; ++a)
		for (int b = a + 1; b < g->bodyCount; ++b) {
			if (g->pairSlot[a * g->bodyCount + b] == -2)
				continue; /* never touch: costs nothing */
			for (int i = 0; i < g->bodies[a].partCount; ++i)
				for (int j = 0; j < g->bodies[b].partCount; ++j) {
					GPart *A = &g->bodies[a].parts[i], *B = &g->bodies[b].parts[j];
					double d[3] = {A->bcw[0] - B->bcw[0], A->bcw[1] - B->bcw[1], A->bcw[2] - B->bcw[2]};
					PairItem *it = &g->pairs[np++];
					it->ba = a;
					it->bb = b;
					it->pa = i;
					it->pb = j;
					it->lb = norm3(d) - A->br - B->br;
				}
		}
	qsort(g->pairs, (size_t)np, sizeof *g->pairs, cmpPair);
	int nc = 0;
	for (int k = 0; k < np; ++k) {
		PairItem *it = &g->pairs[k];
		int wantContacts = contacts && maxContacts > nc && it->lb <= 0;
		int slot = tracked > 0 ? g->pairSlot[it->ba * g->bodyCount + it->bb] : -1;
		if (it->lb > out->distance && !wantContacts) {
			if (tracked == 0)
				break; /* sorted: no later pair can be closer */
			if (slot < 0 || it->lb > pairOut[slot].distance)
				continue; /* cannot lower the overall minimum nor its own body pair's */
		}
		GPart *A = &g->bodies[it->ba].parts[it->pa], *B = &g->bodies[it->bb].parts[it->pb];
		ContactSink sink = {contacts, nc, maxContacts, it->ba, it->bb, it->pa, it->pb};
		PairRes r;
		int before = nc;
		if (profiling) {
			ssGeometryStats s0 = g->stats;
			double t0 = profileNow();
			partPair(&ctx, A, B, &r, wantContacts ? &sink : NULL);
			ssContactPath path = profilePath(&s0, &g->stats);
			gProfile.pairs[path]++;
			gProfile.pairSeconds[path] += profileNow() - t0;
		} else {
			partPair(&ctx, A, B, &r, wantContacts ? &sink : NULL);
		}
		if (wantContacts) {
			nc = sink.count;
			/* native ODE pairs: ODE's contact manifold replaces the single libccd point */
			if (nc > before && A->geom && B->geom) {
				dContactGeom cg[16];
				int room = maxContacts - before;
				int n = dCollide(A->geom, B->geom, room < 16 ? room : 16, cg, sizeof cg[0]);
				if (n > 0) {
					nc = before;
					for (int q = 0; q < n; ++q) {
						ssContact *ct = &contacts[nc++];
						ct->bodyA = it->ba;
						ct->bodyB = it->bb;
						ct->partA = it->pa;
						ct->partB = it->pb;
						for (int m = 0; m < 3; ++m) {
							ct->point[m] = cg[q].pos[m];
							ct->normal[m] = -cg[q].normal[m]; /* ODE: from g2 to g1 */
						}
						ct->depth = cg[q].depth;
					}
				}
			}
		}
		if (r.dist < out->distance)
			clearanceTake(out, it, &r);
		if (slot >= 0 && r.dist < pairOut[slot].distance)
			clearanceTake(&pairOut[slot], it, &r);
	}
	if (profiling) {
		gProfile.queries++;
		gProfile.querySeconds += profileNow() - queryStart;
	}
	return nc;
}

int ssGeometry_Query(ssGeometry *g, const double (*position)[3], const double (*dcm)[3][3],
                     ssClearance *out, ssContact *contacts, int maxContacts)
{
	return ssGeometry_QueryPairs(g, position, dcm, out, NULL, contacts, maxContacts);
}

void ssGeometry_SetSearchTolerance(ssGeometry *g, double metres)
{
	g->searchTolerance = metres > 0 && isfinite(metres) ? metres : 0;
}
