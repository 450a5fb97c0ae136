/*
 * Stage geometry, clearance and contacts (issue 4). See docs/contact.md for the algorithms.
 *
 * Every part becomes one of three things:
 *   CONVEX  sphere, box, capsule, cylinder, frustum/cone, hull, convex STL mesh: an exact
 *           support function (ssCvx). Distance: GJK. Overlap: libccd MPR/EPA depth.
 *   TUBE    hollow cylinder: handled analytically as the union of its meridian rectangles
 *           (dist(S, T) = min over theta of dist(S, R_theta), each R_theta convex) for the
 *           clearance, and tangent wedges / the outer cylinder for the depth.
 *   SHELL   non-convex STL mesh: the set of its triangles (each convex), a surface.
 * ODE geoms (one simple space per body) exist for sphere, box, capsule and cylinder parts;
 * overlapping pairs of those get ODE's contact manifold (dCollide), all others one contact
 * from libccd.
 */
#include "contact/contact.h"

#include <math.h>
#include <ode/ode.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "body/rigidbody.h"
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
	double *pts;            /* owned: hull points, mesh vertices (part frame) */
	int npts;
	int ntri;               /* SHELL */
	double *tri;            /* 9 per triangle, part frame */
	double *triBall;        /* 4 per triangle: centre (part frame), radius */
	double bc[3], br;       /* bounding sphere, part frame */
	dGeomID geom;           /* ODE native primitive or NULL */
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

struct ssGeometry {
	int bodyCount;
	GBody *bodies;
	int pairCap;
	PairItem *pairs;
	ssGeometryStats stats;
};

/* Result of one part pair: signed distance (negative: depth), points, normal A->B. */
typedef struct PairRes {
	double dist;
	double pa[3], pb[3], n[3], pos[3];
} PairRes;

/* ------------------------------------------------------------------------------------ */
/* small vector helpers                                                                 */
/* ------------------------------------------------------------------------------------ */

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static double norm3(const double a[3]) { return sqrt(dot3(a, a)); }
static void matmul(const double A[3][3], const double B[3][3], double C[3][3])
{
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j)
			C[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
}
static void matvec(const double A[3][3], const double x[3], double y[3])
{
	for (int i = 0; i < 3; ++i)
		y[i] = A[i][0] * x[0] + A[i][1] * x[1] + A[i][2] * x[2];
}
/* y = A^T (x - p) : world to local */
static void toLocal(const double A[3][3], const double p[3], const double x[3], double y[3])
{
	double d[3] = {x[0] - p[0], x[1] - p[1], x[2] - p[2]};
	for (int i = 0; i < 3; ++i)
		y[i] = A[0][i] * d[0] + A[1][i] * d[1] + A[2][i] * d[2];
}
static void unitOr(double v[3], const double fallback[3])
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
/* pair routines                                                                        */
/* ------------------------------------------------------------------------------------ */

typedef struct Ctx {
	ssGeometryStats *st;
} Ctx;

static void gjk(Ctx *c, const ssCvx *A, const ssCvx *B, const double *dir0, ssGjkResult *r)
{
	c->st->gjkCalls++;
	ssGjk_Distance(A, B, dir0, r);
}

static int penetrate(Ctx *c, const ssCvx *A, const ssCvx *B, double *depth, double n[3], double pos[3])
{
	c->st->penetrationCalls++;
	return ssCvx_Penetration(A, B, depth, n, pos);
}

static void resFromGjk(const ssGjkResult *g, const ssCvx *A, const ssCvx *B, PairRes *r)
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

static void resFromDepth(double depth, const double n[3], const double pos[3], PairRes *r)
{
	r->dist = -depth;
	memcpy(r->n, n, sizeof r->n);
	memcpy(r->pos, pos, sizeof r->pos);
	for (int k = 0; k < 3; ++k) {
		r->pa[k] = pos[k] + 0.5 * depth * n[k]; /* deepest point of A, inside B */
		r->pb[k] = pos[k] - 0.5 * depth * n[k];
	}
}

static void flipRes(PairRes *r)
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
	gjk(c, A, B, NULL, &g);
	if (!g.overlap && g.distance > 0) {
		resFromGjk(&g, A, B, r);
		return;
	}
	double depth, n[3], pos[3];
	if (penetrate(c, A, B, &depth, n, pos) == 0) {
		resFromDepth(depth, n, pos, r);
	} else { /* touching: libccd sees no overlap */
		resFromGjk(&g, A, B, r);
		if (g.overlap) {
			ssCvx_Center(A, r->pa);
			ssCvx_Center(B, r->pb);
			memcpy(r->pos, r->pa, sizeof r->pos);
		}
		r->dist = 0;
	}
}

static void tubeCylinder(const Tube *T, ssCvx *cyl)
{
	memset(cyl, 0, sizeof *cyl);
	cyl->kind = SS_CVX_CYLINDER;
	cyl->a = T->ro;
	cyl->h = T->h;
	cyl->curved = 1;
	ssCvx_SetPose(cyl, T->R, T->p);
}

static void tubeRect(const Tube *T, double theta, ssCvx *rect)
{
	memset(rect, 0, sizeof *rect);
	rect->kind = SS_CVX_RECT;
	rect->a = T->ri;
	rect->b = T->ro;
	rect->c = theta;
	rect->own[0] = cos(theta);
	rect->own[1] = sin(theta);
	rect->h = T->h;
	ssCvx_SetPose(rect, T->R, T->p);
}

/* Tangent wedge at angle theta: the slab ri <= e_theta . x <= ro, |x| <= h, tangential
 * half-width r tan(30 deg). Its inner face is the tangent plane of the bore at theta. */
static void tubeWedge(const Tube *T, double theta, ssCvx *w)
{
	memset(w, 0, sizeof *w);
	w->kind = SS_CVX_POINTS;
	const double ta = tan(SS_PI / 6);
	double ey = cos(theta), ez = sin(theta);
	int k = 0;
	for (int ix = 0; ix < 2; ++ix)
		for (int ir = 0; ir < 2; ++ir)
			for (int is = 0; is < 2; ++is) {
				double x = ix ? T->h : -T->h, r = ir ? T->ro : T->ri, s = (is ? 1 : -1) * r * ta;
				w->own[3 * k + 0] = x;
				w->own[3 * k + 1] = r * ey - s * ez;
				w->own[3 * k + 2] = r * ez + s * ey;
				++k;
			}
	w->pts = w->own;
	w->npts = 8;
	ssCvx_SetPose(w, T->R, T->p);
}

typedef struct MerCtx {
	Ctx *c;
	const ssCvx *S;
	const Tube *T;
	double dir[3];
	ssGjkResult last;
	ssCvx lastRect;
	int fast; /* coarse samples: no dual polish */
} MerCtx;

static double merDist(MerCtx *m, double theta)
{
	ssCvx rect;
	tubeRect(m->T, theta, &rect);
	ssGjkResult g;
	m->c->st->gjkCalls++;
	if (m->fast)
		ssGjk_DistanceFast(m->S, &rect, norm3(m->dir) > 0 ? m->dir : NULL, &g);
	else
		ssGjk_Distance(m->S, &rect, norm3(m->dir) > 0 ? m->dir : NULL, &g);
	if (!g.overlap)
		for (int k = 0; k < 3; ++k)
			m->dir[k] = g.pa[k] - g.pb[k];
	m->last = g;
	m->lastRect = rect;
	return g.overlap ? 0.0 : g.distance;
}

/* Brent's minimisation of merDist on [a, b] (golden section with parabolic steps). */
static double brentMin(MerCtx *m, double a, double b, double tol, double *xmin)
{
	const double cg = 0.3819660112501051;
	double x = a + cg * (b - a), w = x, v = x;
	double fx = merDist(m, x), fw = fx, fv = fx;
	double d = 0, e = 0;
	for (int it = 0; it < 60; ++it) {
		double xm = 0.5 * (a + b), tol1 = tol * fabs(x) + 1e-12, tol2 = 2 * tol1;
		if (fabs(x - xm) <= tol2 - 0.5 * (b - a) || fx == 0.0)
			break;
		int golden = 1;
		if (fabs(e) > tol1) {
			double r = (x - w) * (fx - fv), q = (x - v) * (fx - fw), p = (x - v) * q - (x - w) * r;
			q = 2 * (q - r);
			if (q > 0)
				p = -p;
			q = fabs(q);
			double et = e;
			e = d;
			if (fabs(p) < fabs(0.5 * q * et) && p > q * (a - x) && p < q * (b - x)) {
				d = p / q;
				double u = x + d;
				if (u - a < tol2 || b - u < tol2)
					d = xm >= x ? tol1 : -tol1;
				golden = 0;
			}
		}
		if (golden) {
			e = (x >= xm ? a : b) - x;
			d = cg * e;
		}
		double u = fabs(d) >= tol1 ? x + d : x + (d > 0 ? tol1 : -tol1);
		double fu = merDist(m, u);
		if (fu <= fx) {
			if (u >= x)
				a = x;
			else
				b = x;
			v = w;
			fv = fw;
			w = x;
			fw = fx;
			x = u;
			fx = fu;
		} else {
			if (u < x)
				a = u;
			else
				b = u;
			if (fu <= fw || w == x) {
				v = w;
				fv = fw;
				w = u;
				fw = fu;
			} else if (fu <= fv || v == x || v == w) {
				v = u;
				fv = fu;
			}
		}
	}
	*xmin = x;
	return fx;
}

/* Depth of S into the wedge W(theta), scored by separating-axis depths (upper bounds of the
 * true depth, 2 support calls each) along the three directions that resolve a contact with
 * the tube material near theta: radially out through the bore wall (e_theta: the overshoot
 * h_S(e_theta) - ri) and axially through either end face (+-x of the tube). With full != 0
 * libccd's refined penetration is tried too and the smallest kept. Where S misses W the
 * value is <= 0, so the function stays continuous in theta for the search. */
static double wedgeDepth(Ctx *c, const ssCvx *S, const Tube *T, double theta, int full, double n[3], double pos[3])
{
	ssCvx w;
	tubeWedge(T, theta, &w);
	double el[3][3] = {{0, cos(theta), sin(theta)}, {1, 0, 0}, {-1, 0, 0}};
	double d = HUGE_VAL;
	for (int k = 0; k < 3; ++k) {
		double e[3], pa[3], pb[3];
		matvec(T->R, el[k], e);
		double hk = ssCvx_SepDepth(S, &w, e, pa, pb);
		if (hk < d) {
			d = hk;
			memcpy(n, e, sizeof e);
			for (int q = 0; q < 3; ++q)
				pos[q] = 0.5 * (pa[q] + pb[q]);
		}
	}
	double dp, np[3], pp[3];
	if (full && d > 0 && penetrate(c, S, &w, &dp, np, pp) == 0 && dp < d) {
		d = dp;
		memcpy(n, np, sizeof np);
		memcpy(pos, pp, sizeof pp);
	}
	return d;
}

/* Depth of S into the tube material, given that they intersect. thetaHint: an angle where
 * a meridian rectangle meets S. Normal from S towards the tube. */
static void tubeDepth(Ctx *c, const ssCvx *S, const Tube *T, const double *fs, double thetaHint, PairRes *r)
{
	double cs[3], cl[3];
	ssCvx_Center(S, cs);
	toLocal(T->R, T->p, cs, cl);
	double rc = hypot(cl[1], cl[2]);
	double depth = 0, n[3] = {1, 0, 0}, pos[3];
	memcpy(pos, cs, sizeof pos);
	/* S is "in the bore" when its centre is and it does not reach past the inner radius
	 * on every side (a part wider than the bore, e.g. a stage body resting on the skirt's
	 * rim, cannot be inside it: the outer cylinder is exact for it) */
	int inBore = rc < T->ri;
	if (inBore) {
		double minExt = HUGE_VAL;
		for (int k = 0; k < SS_TUBE_SAMPLES; ++k) {
			double th = 2 * SS_PI * k / SS_TUBE_SAMPLES, el[3] = {0, cos(th), sin(th)}, e[3], sp[3], spl[3];
			matvec(T->R, el, e);
			ssCvx_Support(S, e, sp);
			toLocal(T->R, T->p, sp, spl);
			double ext = spl[1] * el[1] + spl[2] * el[2];
			if (ext < minExt)
				minExt = ext;
		}
		inBore = minExt < T->ri;
	}
	if (inBore) {
		/* inside the bore: deepest tangent wedge over theta */
		const int N = SS_TUBE_SAMPLES;
		const double dth = 2 * SS_PI / N;
		double bestTh = thetaHint, best = -HUGE_VAL;
		for (int k = -1; k < N; ++k) {
			if (k >= 0 && fs[k] > 0)
				continue;
			double th = k < 0 ? thetaHint : k * dth;
			double nn[3], pp[3];
			double d = wedgeDepth(c, S, T, th, 0, nn, pp);
			if (d > best) {
				best = d;
				bestTh = th;
				memcpy(n, nn, sizeof n);
				memcpy(pos, pp, sizeof pos);
			}
		}
		/* golden-section refinement of the maximum in [best - dth, best + dth] */
		double a = bestTh - dth, b = bestTh + dth;
		const double g = 0.6180339887498949;
		for (int it = 0; it < 25; ++it) { /* 0.35 rad * 0.618^25 = 2e-6 rad: ~1e-12 m */
			double x1 = b - g * (b - a), x2 = a + g * (b - a);
			double n1[3], n2[3], p1[3], p2[3];
			double f1 = wedgeDepth(c, S, T, x1, 0, n1, p1), f2 = wedgeDepth(c, S, T, x2, 0, n2, p2);
			if (f1 > best)
				bestTh = x1;
			if (f2 > best && f2 > f1)
				bestTh = x2;
			if (f1 > f2)
				b = x2;
			else
				a = x1;
			if (f1 > best) {
				best = f1;
				memcpy(n, n1, sizeof n);
				memcpy(pos, p1, sizeof pos);
			}
			if (f2 > best) {
				best = f2;
				memcpy(n, n2, sizeof n);
				memcpy(pos, p2, sizeof pos);
			}
		}
		/* at the deepest azimuth, libccd's penetration may find a still smaller escape */
		if (best > 0)
			best = wedgeDepth(c, S, T, bestTh, 1, n, pos);
		depth = best > 0 ? best : 0;
	} else {
		/* outside the bore: the tube's outer cylinder is exact there */
		ssCvx cyl;
		tubeCylinder(T, &cyl);
		double d;
		if (penetrate(c, S, &cyl, &d, n, pos) == 0)
			depth = d;
		else
			depth = HUGE_VAL;
		/* and the tube's own escape directions: axially out of either end face, radially
		 * out through the outer wall at S's azimuth (upper bounds, exact for end-face and
		 * outer-wall contacts) */
		double el[3][3] = {{1, 0, 0}, {-1, 0, 0}, {0, rc > 0 ? cl[1] / rc : 1, rc > 0 ? cl[2] / rc : 0}};
		for (int k = 0; k < 3; ++k) {
			double e[3], pa[3], pb[3];
			matvec(T->R, el[k], e);
			if (k == 2)
				for (int q = 0; q < 3; ++q)
					e[q] = -e[q]; /* S outside: the tube lies towards the axis */
			double hk = ssCvx_SepDepth(S, &cyl, e, pa, pb);
			if (hk < depth) {
				depth = hk;
				memcpy(n, e, sizeof e);
			}
		}
		if (depth < 0 || depth == HUGE_VAL)
			depth = 0;
	}
	/* contact point: the deepest point of S (its support along the normal), moved back by
	 * half the depth; the tube pieces' supports are corners of a flat face */
	double sp[3];
	ssCvx_Support(S, n, sp);
	for (int k = 0; k < 3; ++k)
		pos[k] = sp[k] - 0.5 * depth * n[k];
	resFromDepth(depth, n, pos, r);
}

/* Convex S against tube T (normal from S to T). */
/* The fast tube paths can be switched off (tests compare them with the general search). */
static int gTubeFastPaths = 1;
void ssContact_SetTubeFastPaths(int on) { gTubeFastPaths = on; }

/* Distance from the rim point at angle theta (on the end at axial sg*h) to S. */
static double rimDistance(const ssCvx *S, const Tube *T, double sg, double theta, int precise, ssGjkResult *g)
{
	double c[3], I[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
	for (int k = 0; k < 3; ++k)
		c[k] = T->p[k] + sg * T->h * T->R[k][0] + T->ri * (cos(theta) * T->R[k][1] + sin(theta) * T->R[k][2]);
	ssCvx pt;
	memset(&pt, 0, sizeof pt);
	pt.kind = SS_CVX_SPHERE; /* radius 0: a point */
	ssCvx_SetPose(&pt, I, c);
	if (precise)
		ssGjk_Distance(S, &pt, NULL, g);
	else
		ssGjk_DistanceFast(S, &pt, NULL, g);
	return g->overlap ? 0.0 : g->distance;
}

/* Fast exact path for a convex part inside a tube's bore (a nozzle in its skirt), the case a
 * separation run queries thousands of times. When S lies axially within the tube and
 * radially inside its bore, the nearest tube material is the bore wall, and
 *   dist(S, T) = ri - max over theta of g(theta),  g(theta) = max_{x in S} (x - p) . u(theta)
 * with u(theta) = cos(theta) e_y + sin(theta) e_z: g is the support function of S's
 * projection on the tube's cross-section, so its maximum is S's largest distance from the
 * axis (exact for convex S). g is sampled at 16 angles and its two best local maxima refined
 * by golden section to 1e-10 rad (the error in g is then ~ r 1e-20). Returns 0 when S is not
 * inside the bore: the general meridian search applies. */
static double boreSupport(const ssCvx *S, const Tube *T, double theta, double x[3])
{
	double u[3];
	for (int k = 0; k < 3; ++k) u[k] = cos(theta) * T->R[k][1] + sin(theta) * T->R[k][2];
	ssCvx_Support(S, u, x);
	return (x[0] - T->p[0]) * u[0] + (x[1] - T->p[1]) * u[1] + (x[2] - T->p[2]) * u[2];
}

__attribute__((noinline)) static int cvxTubeBore(const ssCvx *S, const Tube *T, PairRes *r)
{
	double a[3] = {T->R[0][0], T->R[1][0], T->R[2][0]}, x[3];
	enum { N = 16 };
	const double dth = 2 * SS_PI / N;
	double g[N];
	int best = 0, second = -1;
	for (int k = 0; k < N; ++k) {
		g[k] = boreSupport(S, T, k * dth, x);
		if (g[k] > g[best]) best = k;
	}
	for (int k = 0; k < N; ++k) /* the next best local maximum */
		if (k != best && g[k] >= g[(k + N - 1) % N] && g[k] >= g[(k + 1) % N] && (second < 0 || g[k] > g[second]))
			second = k;
	double gmax = -HUGE_VAL, thMax = 0;
	for (int c = 0; c < 2; ++c) {
		int k = c == 0 ? best : second;
		if (k < 0) continue;
		const double gr = 0.5 * (sqrt(5.0) - 1.0);
		double lo = (k - 1) * dth, hi = (k + 1) * dth;
		double t1 = hi - gr * (hi - lo), t2 = lo + gr * (hi - lo);
		double f1 = boreSupport(S, T, t1, x), f2 = boreSupport(S, T, t2, x);
		while (hi - lo > 1e-10) {
			if (f1 > f2) {
				hi = t2;
				t2 = t1;
				f2 = f1;
				t1 = hi - gr * (hi - lo);
				f1 = boreSupport(S, T, t1, x);
			} else {
				lo = t1;
				t1 = t2;
				f1 = f2;
				t2 = lo + gr * (hi - lo);
				f2 = boreSupport(S, T, t2, x);
			}
		}
		double th = 0.5 * (lo + hi), gv = boreSupport(S, T, th, x);
		if (g[k] > gv) { /* the sample itself (a kink exactly there) */
			th = k * dth;
			gv = g[k];
		}
		if (gv > gmax) {
			gmax = gv;
			thMax = th;
		}
	}
	if (!(gmax < T->ri)) return 0; /* touching or through the wall: the general path */
	/* Every point of S is within gmax of the axis, so none is nearer the wall than ri - gmax;
	 * a point reaching gmax whose own wall point lies within the tube's length (|ax| <= h)
	 * attains it: then that is the distance (S may stick out of the tube's end). On a tie
	 * along the axis (a cylinder's side) the support is tilted by 1e-12 towards the tube's
	 * middle to pick the tied point inside. */
	double pS[3], qS[3], ax, rad[3], rn;
	boreSupport(S, T, thMax, pS);
	for (int k = 0; k < 3; ++k) qS[k] = pS[k] - T->p[k];
	ax = dot3(qS, a);
	if (fabs(ax) > T->h) {
		double u[3], d[3], sg = ax > 0 ? 1.0 : -1.0;
		for (int k = 0; k < 3; ++k) {
			u[k] = cos(thMax) * T->R[k][1] + sin(thMax) * T->R[k][2];
			d[k] = u[k] - 1e-12 * sg * a[k];
		}
		ssCvx_Support(S, d, pS);
		for (int k = 0; k < 3; ++k) qS[k] = pS[k] - T->p[k];
		ax = dot3(qS, a);
		if (dot3(qS, u) < gmax - 1e-12 * (1.0 + gmax)) return 0;
		if (fabs(ax) > T->h) {
			/* S's widest point is beyond the tube's end. If all of S is beyond that end
			 * plane, every point x of S is at least sqrt((ri - rho(x))^2 + (z(x) - h)^2)
			 * from the tube (its nearest material is the inner rim), which is at least
			 * hypot(ri - gmax, zNear - h) with zNear the nearest axial extent of S; that
			 * bound is attained when the widest point is also the nearest one (a nozzle's
			 * exit rim, a cylinder's aft edge): then it is the distance. */
			double toward[3] = {-sg * a[0], -sg * a[1], -sg * a[2]}, xn[3], qn[3];
			ssCvx_Support(S, toward, xn);
			for (int k = 0; k < 3; ++k) qn[k] = xn[k] - T->p[k];
			double zNear = sg * dot3(qn, a), zWide = sg * ax;
			if (!(zNear > T->h)) return 0;
			if (zWide - zNear > 1e-12 * (1.0 + fabs(zWide))) {
				/* tilted: the nearest material is still the inner rim (S is wholly beyond
				 * the end and inside the bore's radius), so dist = min over theta of the
				 * distance from the rim point C(theta) to S. 24 samples, golden section on
				 * the fast GJK around the best, then a parabola through three precise
				 * values (smooth at the minimum), as in the general search. */
				enum { M = 24 };
				const double dt = 2 * SS_PI / M;
				ssGjkResult gg;
				int kb = 0;
				double fb = HUGE_VAL;
				for (int k = 0; k < M; ++k) {
					double f = rimDistance(S, T, sg, k * dt, 0, &gg);
					if (f < fb) fb = f, kb = k;
				}
				if (!(fb > 0)) return 0;
				const double gr = 0.5 * (sqrt(5.0) - 1.0);
				double lo = (kb - 1) * dt, hi = (kb + 1) * dt;
				double t1 = hi - gr * (hi - lo), t2 = lo + gr * (hi - lo);
				double f1 = rimDistance(S, T, sg, t1, 0, &gg), f2 = rimDistance(S, T, sg, t2, 0, &gg);
				while (hi - lo > 1e-7) {
					if (f1 < f2) {
						hi = t2, t2 = t1, f2 = f1, t1 = hi - gr * (hi - lo);
						f1 = rimDistance(S, T, sg, t1, 0, &gg);
					} else {
						lo = t1, t1 = t2, f1 = f2, t2 = lo + gr * (hi - lo);
						f2 = rimDistance(S, T, sg, t2, 0, &gg);
					}
				}
				double th = 0.5 * (lo + hi), hp = 1e-3;
				double fm = rimDistance(S, T, sg, th - hp, 1, &gg), fp = rimDistance(S, T, sg, th + hp, 1, &gg);
				double f0 = rimDistance(S, T, sg, th, 1, &gg), den = fp - 2 * f0 + fm;
				if (den > 0) {
					double tv = th - 0.5 * hp * (fp - fm) / den;
					if (fabs(tv - th) <= hp) {
						ssGjkResult gv;
						double fv = rimDistance(S, T, sg, tv, 1, &gv);
						if (fv <= f0) th = tv, f0 = fv, gg = gv;
						else rimDistance(S, T, sg, th, 1, &gg);
					} else {
						rimDistance(S, T, sg, th, 1, &gg);
					}
				} else {
					rimDistance(S, T, sg, th, 1, &gg);
				}
				if (!(f0 > 0) || gg.overlap) return 0;
				r->dist = f0;
				for (int k = 0; k < 3; ++k) {
					r->pa[k] = gg.pa[k];
					r->pb[k] = gg.pb[k];
					r->n[k] = (gg.pb[k] - gg.pa[k]) / f0;
					r->pos[k] = 0.5 * (gg.pa[k] + gg.pb[k]);
				}
				return 1;
			}
			for (int k = 0; k < 3; ++k) rad[k] = qS[k] - ax * a[k];
			rn = norm3(rad);
			if (!(rn > 0)) return 0;
			double dr = T->ri - gmax, dz = zWide - T->h;
			r->dist = hypot(dr, dz);
			for (int k = 0; k < 3; ++k) {
				r->pa[k] = pS[k];
				r->pb[k] = T->p[k] + sg * T->h * a[k] + T->ri * rad[k] / rn;
				r->n[k] = (r->pb[k] - r->pa[k]) / r->dist;
				r->pos[k] = 0.5 * (r->pa[k] + r->pb[k]);
			}
			return 1;
		}
	}
	for (int k = 0; k < 3; ++k) rad[k] = qS[k] - ax * a[k];
	rn = norm3(rad);
	if (!(rn > 0)) return 0;
	r->dist = T->ri - gmax;
	for (int k = 0; k < 3; ++k) {
		r->n[k] = rad[k] / rn;
		r->pa[k] = pS[k];
		r->pb[k] = T->p[k] + ax * a[k] + T->ri * r->n[k];
		r->pos[k] = 0.5 * (r->pa[k] + r->pb[k]);
	}
	return 1;
}

static void cvxTube(Ctx *c, const ssCvx *S, const Tube *T, PairRes *r)
{
	if (gTubeFastPaths && cvxTubeBore(S, T, r)) return;
	ssCvx cyl;
	tubeCylinder(T, &cyl);
	ssGjkResult g;
	gjk(c, S, &cyl, NULL, &g);
	if (!g.overlap && g.distance > 0) {
		double ql[3];
		toLocal(T->R, T->p, g.pb, ql);
		if (hypot(ql[1], ql[2]) >= T->ri * (1 - 1e-12)) { /* nearest point is tube material */
			resFromGjk(&g, S, &cyl, r);
			return;
		}
	}
	/* meridian search: dist(S, T) = min over theta of dist(S, R_theta) */
	const int N = SS_TUBE_SAMPLES;
	const double dth = 2 * SS_PI / N;
	double f[SS_TUBE_SAMPLES];
	MerCtx m;
	memset(&m, 0, sizeof m);
	m.c = c;
	m.S = S;
	m.T = T;
	int kmin = 0;
	m.fast = 1;
	for (int k = 0; k < N; ++k) {
		f[k] = merDist(&m, k * dth);
		if (f[k] < f[kmin])
			kmin = k;
	}
	m.fast = 0;
	if (f[kmin] <= 0) {
		tubeDepth(c, S, T, f, kmin * dth, r);
		return;
	}
	/* refine the (up to) three best local minima of the samples */
	int cand[SS_TUBE_SAMPLES], nc = 0;
	for (int k = 0; k < N; ++k)
		if (f[k] <= f[(k + N - 1) % N] && f[k] <= f[(k + 1) % N])
			cand[nc++] = k;
	for (int i = 0; i < nc; ++i) /* sort by value */
		for (int j = i + 1; j < nc; ++j)
			if (f[cand[j]] < f[cand[i]]) {
				int t = cand[i];
				cand[i] = cand[j];
				cand[j] = t;
			}
	if (nc > 3)
		nc = 3;
	double best = HUGE_VAL;
	for (int i = 0; i < nc; ++i) {
		double th;
		memset(m.dir, 0, sizeof m.dir);
		/* Brent on the fast distance (no dual polish: values up to ~1e-8 m high near long
		 * edges), then one parabola through three precise values 1e-3 rad apart: f is
		 * smooth at its local minima (a minimum of one smooth feature-pair branch), so the
		 * vertex is good to ~1e-9 rad, i.e. ~1e-13 m in f. */
		m.fast = 1;
		double fv = brentMin(&m, (cand[i] - 1) * dth, (cand[i] + 1) * dth, 1e-6, &th);
		m.fast = 0;
		const double hp = 1e-3;
		double fm = merDist(&m, th - hp), fp = merDist(&m, th + hp), f0 = merDist(&m, th);
		double den = fp - 2 * f0 + fm;
		double thv = th;
		if (den > 0 && fm > 0 && fp > 0 && f0 > 0) {
			thv = th - 0.5 * hp * (fp - fm) / den;
			if (fabs(thv - th) > hp)
				thv = th;
		}
		if (thv != th) {
			fv = merDist(&m, thv);
			if (!(fv <= f0)) {
				th = thv = th;
				fv = merDist(&m, th);
			}
		} else {
			fv = f0;
		}
		th = thv;
		if (fv <= 0 || m.last.overlap) {
			tubeDepth(c, S, T, f, th, r);
			return;
		}
		if (fv < best) {
			best = fv;
			resFromGjk(&m.last, S, &m.lastRect, r);
		}
	}
}

/* A wedge piece k of M around tube T containing its sector: inner chord at ri, outer face
 * tangent to the circumscribed circle ro / cos(pi/M). */
static void tubePiece(const Tube *T, int k, int M, ssCvx *w)
{
	memset(w, 0, sizeof *w);
	w->kind = SS_CVX_POINTS;
	double a0 = 2 * SS_PI * k / M, a1 = 2 * SS_PI * (k + 1) / M;
	double roc = T->ro / cos(SS_PI / M);
	int i = 0;
	for (int ix = 0; ix < 2; ++ix)
		for (int ia = 0; ia < 2; ++ia)
			for (int ir = 0; ir < 2; ++ir) {
				double x = ix ? T->h : -T->h, a = ia ? a1 : a0, r = ir ? roc : T->ri;
				w->own[3 * i + 0] = x;
				w->own[3 * i + 1] = r * cos(a);
				w->own[3 * i + 2] = r * sin(a);
				++i;
			}
	w->pts = w->own;
	w->npts = 8;
	ssCvx_SetPose(w, T->R, T->p);
}

static void tubeTube(Ctx *c, const Tube *A, const Tube *B, double cutoff, PairRes *r)
{
	r->dist = HUGE_VAL;
	const int M = SS_TUBE_PIECES;
	double bcB[3];
	memcpy(bcB, B->p, sizeof bcB);
	double rB = hypot(B->ro, B->h);
	double roc = A->ro / cos(SS_PI / M);
	double rP = sqrt(A->h * A->h + (roc - A->ri) * (roc - A->ri) + 4 * roc * roc * sin(SS_PI / M) * sin(SS_PI / M));
	for (int k = 0; k < M; ++k) {
		ssCvx w;
		tubePiece(A, k, M, &w);
		double cw[3];
		ssCvx_Center(&w, cw);
		double d[3] = {cw[0] - bcB[0], cw[1] - bcB[1], cw[2] - bcB[2]};
		double lb = norm3(d) - rB - rP;
		if (lb > r->dist || lb > cutoff)
			continue;
		PairRes t;
		cvxTube(c, &w, B, &t);
		if (t.dist < r->dist)
			*r = t;
	}
}

/* ------------------------------------------------------------------------------------ */
/* building                                                                             */
/* ------------------------------------------------------------------------------------ */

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

static int buildPart(ssGeometry *g, GPart *P, const ssGeomPart *gp, int bi, int pi, const ssScenario *s,
                     dSpaceID space, ssDiag *diag)
{
	char path[96];
	snprintf(path, sizeof path, "bodies[%d].geometry[%d]", bi, pi);
#define PART_ERR(...)                                                                            \
	do {                                                                                         \
		ssDiag_Add(diag, SS_DIAG_ERROR, s->path, gp->loc.line, gp->loc.column, path, __VA_ARGS__); \
		return -1;                                                                               \
	} while (0)
	(void)g;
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
		P->geom = dCreateSphere(space, d[0]);
		break;
	case SS_SHAPE_BOX:
		if (!(d[0] > 0 && d[1] > 0 && d[2] > 0))
			PART_ERR("box lengths must be > 0");
		cv->kind = SS_CVX_BOX;
		cv->a = d[0] / 2;
		cv->b = d[1] / 2;
		cv->c = d[2] / 2;
		P->br = 0.5 * sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
		P->geom = dCreateBox(space, d[0], d[1], d[2]);
		break;
	case SS_SHAPE_CAPSULE:
		if (!(d[0] > 0 && d[1] >= 0))
			PART_ERR("capsule needs radius > 0 and length >= 0");
		cv->kind = SS_CVX_CAPSULE;
		cv->a = d[0];
		cv->h = d[1] / 2;
		cv->curved = 1;
		P->br = d[0] + d[1] / 2;
		P->geom = dCreateCapsule(space, d[0], d[1]);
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
		P->geom = dCreateCylinder(space, d[0], d[1]);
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

void ssGeometry_Destroy(ssGeometry *g)
{
	if (!g)
		return;
	for (int b = 0; b < g->bodyCount; ++b) {
		GBody *B = &g->bodies[b];
		for (int i = 0; i < B->partCount; ++i) {
			GPart *P = &B->parts[i];
			if (P->tri)
				free(P->tri);
			else
				free(P->pts);
			free(P->triBall);
		}
		free(B->parts);
		if (B->space)
			dSpaceDestroy(B->space); /* destroys its geoms (cleanup mode on) */
	}
	free(g->bodies);
	free(g->pairs);
	free(g);
}

ssGeometry *ssCreateGeometry(const ssScenario *s, ssDiag *diag)
{
	int any = 0;
	for (int b = 0; b < s->bodyCount; ++b)
		any += s->bodies[b].partCount > 0;
	if (!any)
		return NULL;
	ssContact_InitProcess();
	ssGeometry *g = calloc(1, sizeof *g);
	if (!g)
		return NULL;
	g->bodyCount = s->bodyCount;
	g->bodies = calloc((size_t)s->bodyCount, sizeof *g->bodies);
	if (!g->bodies) {
		free(g);
		return NULL;
	}
	int fail = 0;
	for (int b = 0; b < s->bodyCount; ++b) {
		const ssBodyDef *bd = &s->bodies[b];
		GBody *B = &g->bodies[b];
		if (bd->partCount <= 0)
			continue;
		B->space = dSimpleSpaceCreate(0);
		B->parts = calloc((size_t)bd->partCount, sizeof *B->parts);
		if (!B->parts) {
			fail = 1;
			break;
		}
		B->partCount = bd->partCount;
		for (int i = 0; i < bd->partCount; ++i)
			if (buildPart(g, &B->parts[i], &bd->parts[i], b, i, s, B->space, diag) != 0)
				fail = 1;
	}
	long cap = 0;
	for (int a = 0; a < g->bodyCount; ++a)
		for (int b = a + 1; b < g->bodyCount; ++b)
			cap += (long)g->bodies[a].partCount * g->bodies[b].partCount;
	g->pairCap = (int)cap;
	g->pairs = malloc(sizeof *g->pairs * (size_t)(cap > 0 ? cap : 1));
	if (fail || !g->pairs) {
		ssGeometry_Destroy(g);
		return NULL;
	}
	return g;
}

void ssGeometry_Stats(const ssGeometry *g, ssGeometryStats *out) { *out = g->stats; }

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
				cvxTube(c, &w, TS, &r);
				flipRes(&r);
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
		cvxTube(c, S, &B->tube, &r);
	else if (!S && B->mode == PM_CONVEX) {
		cvxTube(c, &B->cvx, TS, &r);
		flipRes(&r);
	} else
		tubeTube(c, TS, &B->tube, fmin(cutoff, best->dist), &r);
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

int ssGeometry_Query(ssGeometry *g, const double (*position)[3], const double (*dcm)[3][3],
                     ssClearance *out, ssContact *contacts, int maxContacts)
{
	g->stats.queries++;
	Ctx ctx = {&g->stats};
	memset(out, 0, sizeof *out);
	out->distance = HUGE_VAL;
	out->bodyA = out->bodyB = out->partA = out->partB = -1;
	for (int b = 0; b < g->bodyCount; ++b)
		for (int i = 0; i < g->bodies[b].partCount; ++i)
			placePart(&g->bodies[b].parts[i], position[b], dcm[b]);
	int np = 0;
	for (int a = 0; a < g->bodyCount; ++a)
		for (int b = a + 1; b < g->bodyCount; ++b)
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
	qsort(g->pairs, (size_t)np, sizeof *g->pairs, cmpPair);
	int nc = 0;
	for (int k = 0; k < np; ++k) {
		PairItem *it = &g->pairs[k];
		int wantContacts = contacts && maxContacts > nc && it->lb <= 0;
		if (it->lb > out->distance && !wantContacts)
			break; /* sorted: no later pair can be closer */
		GPart *A = &g->bodies[it->ba].parts[it->pa], *B = &g->bodies[it->bb].parts[it->pb];
		ContactSink sink = {contacts, nc, maxContacts, it->ba, it->bb, it->pa, it->pb};
		PairRes r;
		int before = nc;
		partPair(&ctx, A, B, &r, wantContacts ? &sink : NULL);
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
		if (r.dist < out->distance) {
			out->distance = r.dist;
			out->bodyA = it->ba;
			out->bodyB = it->bb;
			out->partA = it->pa;
			out->partB = it->pb;
			memcpy(out->pointA, r.pa, sizeof r.pa);
			memcpy(out->pointB, r.pb, sizeof r.pb);
			memcpy(out->normal, r.n, sizeof r.n);
		}
	}
	return nc;
}
