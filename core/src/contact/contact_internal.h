/*
 * Internals shared by the files of core/src/contact (not an API): the built geometry's
 * parts and bodies, a part pair's result, small vector helpers.
 *   contact.c   process/thread setup, convex pairs, the query (broad phase, part pairs)
 *   tube.c      tube clearance mathematics: solids of revolution and convex parts against
 *               a tube, the meridian search, escape depth, tube against tube
 *   geometry.c  building the parts from the scenario (validation, meshes, bounding balls)
 *   convex.c    support functions, GJK, libccd depth
 */
#ifndef SS_CONTACT_INTERNAL_H
#define SS_CONTACT_INTERNAL_H

#include <math.h>
#include <ode/ode.h>
#include <string.h>

#include "contact/contact.h"
#include "contact/convex.h"

typedef enum { PM_CONVEX = 1, PM_TUBE, PM_SHELL } PartMode;

typedef struct Tube {
	double ri, ro, h;
	double R[3][3], p[3]; /* world pose */
} Tube;

typedef struct GPart {
	int index;
	const char *name;
	ssShapeKind kind;
	PartMode mode;
	double Rp[3][3], pp[3]; /* part -> body */
	ssCvx cvx;              /* CONVEX (pose set per query) */
	Tube tube;              /* TUBE */
	double *pts;            /* ssShapes' (shared by the geometries): hull points, mesh
	                           vertices (part frame) */
	int npts;
	int ntri;               /* SHELL */
	double *tri;            /* 9 per triangle, part frame */
	double *triBall;        /* 4 per triangle: centre (part frame), radius */
	double bc[3], br;       /* bounding sphere, part frame */
	dGeomID geom;           /* ODE native primitive or NULL (the geometry's own) */
	int odeAxisZ;           /* capsule/cylinder: ODE's axis z is our part x */
	/* per query */
	double Rw[3][3], pw[3], bcw[3];
} GPart;

typedef struct GBody {
	int partCount;
	GPart *parts;
	dSpaceID space;
} GBody;

typedef struct PairItem {
	int ba, pa, bb, pb;
	double lb;
} PairItem;

/* The built parts (geometry.c): per body its parts with their shapes; the parts' mesh,
 * hull and triangle-ball arrays are owned here. Never written after ssShapes_Build. */
struct ssShapes {
	ssScenarioBuilt built; /* first: ssScenario.builtGeometry points here */
	int bodyCount;
	GBody *bodies;         /* space NULL, parts' geom NULL and per-query fields 0 */
};

struct ssGeometry {
	const ssShapes *shapes; /* borrowed */
	ssShapes *ownShapes;    /* ssCreateGeometry's: freed with the geometry */
	int bodyCount;
	GBody *bodies;          /* copies of shapes' parts (arrays shared), own ODE space/geoms */
	int pairCap;
	PairItem *pairs;
	ssGeometryStats stats;
	/* body pair (a, b), a < b: pairSlot[a * bodyCount + b] = -2 ignored (never touch), -1 not
	 * tracked, else its index in the tracked list (issue 15) */
	int *pairSlot;
	int trackedCount;
	/* ssGeometry_SetSearchTolerance: how far above the minimum a rim circle term's search
	 * may stop, m (0: the searches' own 1e-12 m) */
	double searchTolerance;
};

/* Result of one part pair: signed distance (negative: depth), points, normal A->B. */
typedef struct PairRes {
	double dist;
	double pa[3], pb[3], n[3], pos[3];
} PairRes;



/* ------------------------------------------------------------------------------------ */
/* pair routines: counted GJK and depth calls                                           */
/* ------------------------------------------------------------------------------------ */

/* what a pair routine needs besides the parts: the statistics a query updates */
typedef struct Ctx {
	ssGeometryStats *st;
	double searchTolerance; /* ssGeometry.searchTolerance of the query */
} Ctx;

static inline void ssCtx_Gjk(Ctx *c, const ssCvx *A, const ssCvx *B, const double *dir0, ssGjkResult *r)
{
	c->st->gjkCalls++;
	ssGjk_Distance(A, B, dir0, r);
}

static inline int ssCtx_Penetrate(Ctx *c, const ssCvx *A, const ssCvx *B, double *depth, double n[3], double pos[3])
{
	c->st->penetrationCalls++;
	return ssCvx_Penetration(A, B, depth, n, pos);
}

/* ---- part pair results (contact.c) ---- */
void ssPairRes_FromGjk(const ssGjkResult *g, const ssCvx *A, const ssCvx *B, PairRes *r);
void ssPairRes_FromDepth(double depth, const double n[3], const double pos[3], PairRes *r);
/** result from a nearest pair (pa on the first part, pb on the second), both world */
void ssPairRes_FromPoints(const double pa[3], const double pb[3], double d, PairRes *r);
/** swaps the parts' roles (points and normal) */
void ssPairRes_Flip(PairRes *r);

/* ---- tube clearance (tube.c) ---- */
/** Convex S against tube T: exact distance, or the escape depth when they overlap.
 *  Normal from S to T. */
void ssTube_ConvexClear(Ctx *c, const ssCvx *S, const Tube *T, PairRes *r);
/** Tube A against tube B through wedge pieces of A; pieces whose bounding-ball lower bound
 *  exceeds cutoff are skipped. */
void ssTube_TubeClear(Ctx *c, const Tube *A, const Tube *B, double cutoff, PairRes *r);

/* ---- small vector helpers ---- */
static inline double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline double norm3(const double a[3]) { return sqrt(dot3(a, a)); }
static inline void matmul(const double A[3][3], const double B[3][3], double C[3][3])
{
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j)
			C[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
}
static inline void matvec(const double A[3][3], const double x[3], double y[3])
{
	for (int i = 0; i < 3; ++i)
		y[i] = A[i][0] * x[0] + A[i][1] * x[1] + A[i][2] * x[2];
}
/* y = A^T (x - p) : world to local */
static inline void toLocal(const double A[3][3], const double p[3], const double x[3], double y[3])
{
	double d[3] = {x[0] - p[0], x[1] - p[1], x[2] - p[2]};
	for (int i = 0; i < 3; ++i)
		y[i] = A[0][i] * d[0] + A[1][i] * d[1] + A[2][i] * d[2];
}
static inline void unitOr(double v[3], const double fallback[3])
{
	double n = norm3(v);
	if (n > 0) {
		v[0] /= n;
		v[1] /= n;
		v[2] /= n;
	} else {
		memcpy(v, fallback, 3 * sizeof(double));
	}
}
static const double kUnitX[3] = {1, 0, 0};
#define SS_PI 3.14159265358979323846

#endif
