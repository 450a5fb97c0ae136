/*
 * Tube clearance mathematics (issues 4 and 12; docs/contact.md, "Tubes" and "Solids of
 * revolution"): a convex part against a hollow cylinder, exact for every pose.
 *   sorTube      solids of revolution (frustum, cone, cylinder): closed forms in the
 *                meridian planes and 1-D searches on rim circles
 *   cvxTubeBore  any convex part inside the bore or beyond an end
 *   tubeGeneral  any convex part: min over theta of GJK against the meridian rectangles
 *   escapeDepth  penetration depth as the shortest escape translation
 *   ssTube_TubeClear  tube against tube through wedge pieces
 */
#include <float.h>
#include <math.h>
#include <pthread.h>
#include <string.h>

#include "contact/contact_internal.h"

static void tubeCylinder(const Tube *T, ssCvx *cyl)
{
	memset(cyl, 0, sizeof *cyl);
	cyl->kind = SS_CVX_CYLINDER;
	cyl->a = T->ro;
	cyl->h = T->h;
	cyl->curved = 1;
	ssCvx_SetPose(cyl, T->R, T->p);
}

/* ------------------------------------------------------------------------------------ */
/* Solids of revolution (frustum, cone, cylinder) against a tube: exact forms (issue 12)  */
/* ------------------------------------------------------------------------------------ */

static int isRevolution(const ssCvx *S) { return S->kind == SS_CVX_FRUSTUM || S->kind == SS_CVX_CYLINDER; }
static double sorRadius(const ssCvx *S, int front) { return S->kind == SS_CVX_FRUSTUM && front ? S->b : S->a; }

/* Signed distance from world point x to the solid of revolution S: the 2-D distance in S's
 * meridian plane to its trapezoid (u axial, r radial), negative inside. esc (optional): the
 * unit world vector from the nearest boundary point of S to x. */
static double sorPointDist(const ssCvx *S, const double x[3], double esc[3])
{
	double l[3];
	toLocal(S->R, S->p, x, l);
	const double u = l[0], r = hypot(l[1], l[2]), h = S->h, rb = sorRadius(S, 0), rf = sorRadius(S, 1);
	const double E[3][4] = {{-h, 0, -h, rb}, {-h, rb, h, rf}, {h, rf, h, 0}};
	double best = HUGE_VAL, du = 0, dr = 0;
	for (int e = 0; e < 3; ++e) {
		double ex = E[e][2] - E[e][0], ey = E[e][3] - E[e][1], l2 = ex * ex + ey * ey;
		double t = l2 > 0 ? ((u - E[e][0]) * ex + (r - E[e][1]) * ey) / l2 : 0;
		t = t < 0 ? 0 : (t > 1 ? 1 : t);
		double a = u - (E[e][0] + t * ex), b = r - (E[e][1] + t * ey), d2 = a * a + b * b;
		if (d2 < best) {
			best = d2;
			du = a;
			dr = b;
		}
	}
	double d = sqrt(best);
	int inside = fabs(u) <= h && r <= rb + (rf - rb) * (u + h) / (2 * h);
	if (esc) {
		double er1 = r > 0 ? l[1] / r : 1, er2 = r > 0 ? l[2] / r : 0, k = d > 0 ? 1 / d : 0;
		double vl[3] = {du * k, dr * k * er1, dr * k * er2};
		matvec(S->R, vl, esc);
	}
	return inside ? -d : d;
}

/* cos and sin of a small angle |d| <= 0.5 rad by their Taylor series to d^14 and d^13: the
 * first omitted terms are below 3e-17 there (d^16/16!, d^15/15!), as exact as libm's but
 * without its call. The hot searches (rimMaxRho, circMin) reach every new angle by rotating
 * a known point by such a step (angle addition), never by a sin/cos of the angle itself
 * (circMin's first splits of its 60-degree seed intervals, longer steps, call libm). */
static inline void smallCosSin(double d, double *c, double *s)
{
	const double x = d * d;
	*c = 1 + x * (-1.0 / 2 + x * (1.0 / 24 + x * (-1.0 / 720 + x * (1.0 / 40320 + x * (-1.0 / 3628800 +
	         x * (1.0 / 479001600 + x * (-1.0 / 87178291200.0)))))));
	*s = d * (1 + x * (-1.0 / 6 + x * (1.0 / 120 + x * (-1.0 / 5040 + x * (1.0 / 362880 +
	         x * (-1.0 / 39916800 + x * (1.0 / 6227020800.0)))))));
}

/* A rim circle of the tube: end sg (+-1), radius rr; its point at angle theta. For a solid
 * of revolution S the circle is also kept in S's own frame (the closed-form distance needs
 * only its axial coordinate u and radius r there). */
typedef struct Circ {
	const ssCvx *S;
	const Tube *T;
	double sg, rr;
	Ctx *c;
	int sor;                      /* S has a closed-form meridian distance (circMeridian) */
	int capsule;                  /* that form is a capsule's (else S's trapezoid) */
	double cw[3], Aw[3], Bw[3];   /* world: C(th) = cw + Aw cos th + Bw sin th */
	double cl[3], Al[3], Bl[3];   /* the same in S's frame (sor) */
	double Ru, M1, M2, M3;        /* |u''|, |u'''| <= Ru; |(r^2)'|, |(r^2)''|, |(r^2)'''| <= M1, M2, M3 (sor) */
	double h, rb, rf;             /* S's trapezoid (sor), or a capsule's half length h and radius rb */
} Circ;

/* Parts whose distance from a point is a closed form of the point's (u, r) in their own
 * meridian plane: the frustum's and cylinder's trapezoid, and the capsule (the distance to
 * its axis segment less its radius; convex in (u, r) like any distance to a convex set). A
 * capsule coaxial with the tube has a rim circle term constant in azimuth: in this form its
 * lower bounds are exact there (Ru = M1 = M2 = 0), where the 3-D ones (point GJK) droop by
 * G w^2 / 8 and pruned nothing until the budget (docs/contact.md, "Search budgets"). */
static int circMeridian(const ssCvx *S) { return isRevolution(S) || S->kind == SS_CVX_CAPSULE; }

static void circInit(Circ *q, const ssCvx *S, const Tube *T, double sg, double rr, Ctx *c)
{
	memset(q, 0, sizeof *q);
	q->S = S;
	q->T = T;
	q->sg = sg;
	q->rr = rr;
	q->c = c;
	q->sor = circMeridian(S);
	q->capsule = S->kind == SS_CVX_CAPSULE;
	for (int k = 0; k < 3; ++k) {
		q->cw[k] = T->p[k] + sg * T->h * T->R[k][0];
		q->Aw[k] = rr * T->R[k][1];
		q->Bw[k] = rr * T->R[k][2];
	}
	if (!q->sor)
		return;
	const double z0[3] = {0, 0, 0};
	toLocal(S->R, S->p, q->cw, q->cl);
	toLocal(S->R, z0, q->Aw, q->Al);
	toLocal(S->R, z0, q->Bw, q->Bl);
	/* r^2 = |P + E1 cos + E2 sin|^2 = a0 + a1 cos + b1 sin + a2 cos 2th + b2 sin 2th */
	const double *P = q->cl + 1, *E1 = q->Al + 1, *E2 = q->Bl + 1;
	double a1 = 2 * (P[0] * E1[0] + P[1] * E1[1]), b1 = 2 * (P[0] * E2[0] + P[1] * E2[1]);
	double a2 = 0.5 * (E1[0] * E1[0] + E1[1] * E1[1] - E2[0] * E2[0] - E2[1] * E2[1]), b2 = E1[0] * E2[0] + E1[1] * E2[1];
	double h1 = sqrt(a1 * a1 + b1 * b1), h2 = sqrt(a2 * a2 + b2 * b2);
	q->M1 = h1 + 2 * h2;
	q->M2 = h1 + 4 * h2;
	q->M3 = h1 + 8 * h2;
	q->Ru = sqrt(q->Al[0] * q->Al[0] + q->Bl[0] * q->Bl[0]);
	q->h = S->h;
	q->rb = q->capsule ? S->a : sorRadius(S, 0);
	q->rf = q->capsule ? S->a : sorRadius(S, 1);
}

static void circPoint(const Circ *q, double th, double x[3])
{
	double ct = cos(th), st = sin(th);
	for (int k = 0; k < 3; ++k)
		x[k] = q->cw[k] + ct * q->Aw[k] + st * q->Bw[k];
}

/* One value of the rim circle term with what its lower bounds need: the derivative df and
 * the unit gradient of the distance (meridian nu, nr for a solid of revolution, 3-D n
 * otherwise) at the point. */
typedef struct CircPt {
	double th, ct, st, f, df; /* angle, its cos and sin, value, derivative */
	double r2;     /* sor: the point's squared radius about S's axis */
	double nu, nr; /* sor: meridian gradient */
	double c2;     /* sor: second derivative of nu u(theta) + nr r(theta) at the point */
	double en;     /* sor: bound on the error of (nu, nr) as a unit vector (rounding) */
	double G3;     /* |second derivative of n . C(th)| bound (any S) */
} CircPt;

static void circEval(const Circ *q, double th, double ct, double st, CircPt *o)
{
	q->c->st->rimEvals++;
	o->th = th;
	o->ct = ct;
	o->st = st;
	o->df = 0;
	o->G3 = HUGE_VAL;
	o->c2 = -HUGE_VAL;
	o->en = 0;
	if (q->sor) {
		/* the point in S's meridian plane and its 2-D signed distance to S's trapezoid
		 * (the same closed form as sorPointDist) */
		double u = q->cl[0] + q->Al[0] * ct + q->Bl[0] * st, y1 = q->cl[1] + q->Al[1] * ct + q->Bl[1] * st,
		       y2 = q->cl[2] + q->Al[2] * ct + q->Bl[2] * st;
		double r2 = y1 * y1 + y2 * y2, r = sqrt(r2), h = q->h, rb = q->rb, rf = q->rf;
		double du = 0, dr = 0, d;
		/* how well (du, dr) / d gives the distance's gradient at the evaluated point (the
		 * minorants' slopes rest on it, circLowerBound): from a difference with a vertex of
		 * S's section or the capsule's axis segment it is the gradient to a few ulp (the
		 * difference is exact to its own ulp); from an edge's foot it is not (the foot is
		 * rounded to ~ulp(1), far more than d near touch): there the edge's own normal is
		 * taken, which is the gradient when the foot is inside the edge by more than its
		 * rounding; within that rounding of a vertex, the error is bounded by 2 dlt / d */
		double en = 8 * DBL_EPSILON, enu = 0, enr = 0;
		int edgeNormal = 0;
		if (q->capsule) { /* the distance to the axis segment |u| <= h, less the radius */
			du = u - (u < -h ? -h : (u > h ? h : u));
			dr = r;
			double ds = sqrt(du * du + dr * dr);
			o->f = ds - rb;
			d = ds;
		} else {
			const double E[3][4] = {{-h, 0, -h, rb}, {-h, rb, h, rf}, {h, rf, h, 0}};
			double best = HUGE_VAL, bt = 0;
			int be = 0;
			for (int e = 0; e < 3; ++e) {
				double ex = E[e][2] - E[e][0], ey = E[e][3] - E[e][1], l2 = ex * ex + ey * ey;
				double t = l2 > 0 ? ((u - E[e][0]) * ex + (r - E[e][1]) * ey) / l2 : 0;
				t = t < 0 ? 0 : (t > 1 ? 1 : t);
				/* at an end, the difference with the vertex itself (exact to its ulp) */
				double a = t == 1 ? u - E[e][2] : u - (E[e][0] + t * ex), b = t == 1 ? r - E[e][3] : r - (E[e][1] + t * ey),
				       d2 = a * a + b * b;
				if (d2 < best) {
					best = d2;
					du = a;
					dr = b;
					bt = t;
					be = e;
				}
			}
			d = sqrt(best);
			if (bt > 0 && bt < 1) {
				const double dlt = 16 * DBL_EPSILON * (fabs(u) + r + h + rb + rf);
				double ex = E[be][2] - E[be][0], ey = E[be][3] - E[be][1], l = sqrt(ex * ex + ey * ey);
				if (d > dlt && bt * l > dlt && (1 - bt) * l > dlt) {
					/* the foot is inside the edge: the gradient is its outward normal */
					enu = -ey / l, enr = ex / l;
					if (enu * du + enr * dr < 0)
						enu = -enu, enr = -enr;
					edgeNormal = 1;
				} else {
					en = d > dlt ? 2 * dlt / d : 2.0;
					en = en < 2 ? en : 2.0;
				}
			}
			int inside = fabs(u) <= h && r <= rb + (rf - rb) * (u + h) / (2 * h);
			o->f = inside ? -d : d;
		}
		o->r2 = r2;
		if (!(o->f > 0))
			return; /* overlap or touch: the search stops */
		o->nu = edgeNormal ? enu : du / d;
		o->nr = edgeNormal ? enr : dr / d;
		o->en = en;
		double up = -q->Al[0] * st + q->Bl[0] * ct, y1p = -q->Al[1] * st + q->Bl[1] * ct,
		       y2p = -q->Al[2] * st + q->Bl[2] * ct, rp = r > 0 ? (y1 * y1p + y2 * y2p) / r : 0;
		o->df = o->nu * up + o->nr * rp;
		/* u'' = -(u - cl0); r'' = (|y'|^2 + y . y'' - r'^2) / r with y'' = -(y - cl) */
		if (r > 0) {
			double y1pp = -(y1 - q->cl[1]), y2pp = -(y2 - q->cl[2]);
			double rpp = (y1p * y1p + y2p * y2p + y1 * y1pp + y2 * y2pp - rp * rp) / r;
			o->c2 = -o->nu * (u - q->cl[0]) + o->nr * rpp;
		} else {
			o->c2 = -HUGE_VAL; /* on S's axis: r is not smooth there, no second-order bound */
		}
		/* the same gradient in 3-D (S's frame): n = (nu, nr y / r) */
		double n3[3] = {o->nu, r > 0 ? o->nr * y1 / r : o->nr, r > 0 ? o->nr * y2 / r : 0};
		double na = dot3(n3, q->Al), nb = dot3(n3, q->Bl);
		o->G3 = sqrt(na * na + nb * nb);
		return;
	}
	double x[3];
	for (int k = 0; k < 3; ++k)
		x[k] = q->cw[k] + ct * q->Aw[k] + st * q->Bw[k];
	ssCvx pt;
	memset(&pt, 0, sizeof pt);
	pt.kind = SS_CVX_SPHERE; /* radius 0: a point */
	double I[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
	ssCvx_SetPose(&pt, I, x);
	ssGjkResult g;
	q->c->st->gjkCalls++;
	ssGjk_Distance(q->S, &pt, NULL, &g);
	o->f = g.overlap ? 0.0 : g.distance;
	if (!(o->f > 0))
		return;
	double n3[3], cp[3];
	for (int k = 0; k < 3; ++k) {
		n3[k] = (x[k] - g.pa[k]) / o->f;
		cp[k] = -st * q->Aw[k] + ct * q->Bw[k];
	}
	o->df = dot3(n3, cp);
	double na = dot3(n3, q->Aw), nb = dot3(n3, q->Bw);
	o->G3 = sqrt(na * na + nb * nb);
}

/* fmin/fmax are library calls without -ffast-math: these are the hot loops' */
static inline double minD(double x, double y) { return x < y ? x : y; }
static inline double maxD(double x, double y) { return x > y ? x : y; }

/* The order in which a branch and bound pushes its n seed intervals: by descending least end
 * value (lowEnd[k], interval k), so the most promising is pushed last and popped first
 * (insertion sort; n is at most 36). Shared by the circle and meridian searches. */
static void seedOrder(const double *lowEnd, int n, int *ord)
{
	for (int k = 0; k < n; ++k)
		ord[k] = k;
	for (int i = 1; i < n; ++i)
		for (int j = i; j > 0; --j) {
			if (lowEnd[ord[j]] <= lowEnd[ord[j - 1]])
				break;
			int t = ord[j];
			ord[j] = ord[j - 1];
			ord[j - 1] = t;
		}
}

/* Lower bound of the rim circle term over [a.th, b.th]. The distance to a convex set is a
 * convex function of the point, so from each end e, for every theta,
 *   f(theta) >= f_e + n_e . (X(theta) - X_e) =: f_e + g_e(theta) - g_e(theta_e),
 * with n_e the gradient there and X the point (3-D, or (u, r) in S's meridian plane: its
 * signed distance is convex there too); g_e is smooth with g_e' = f' at theta_e and
 * |g_e''| <= G, so f >= q_e(t) = f_e + f'_e t - G t^2 / 2 (t from theta_e). G: in 3-D
 * |n . C''| <= |(n . A, n . B)|; in the meridian plane |nu| |u''| + |nr| |r''| with
 * |u''| <= Ru and |r''| <= (M2 / 2 + (M1 / (2 rmin))^2) / rmin (r^2 is a trigonometric
 * polynomial of degree 2; rmin from its end values and M2). Both are valid: the smaller is
 * used. The bound is min over the interval of max(q_a, q_b) (two concave parabolas: at an
 * end or where they cross), and never below the Lipschitz bound (f_a + f_b)/2 - rr w / 2.
 * In the meridian plane also the second-order bound (circCubicBound), which is what prunes
 * next to a smooth minimum. */
static double circCubicBound(const Circ *q, const CircPt *a, const CircPt *b, double rmin, double sa, double sb,
                             double enough);
/* enough: the caller prunes at a bound >= enough, so the bounds are tried cheapest first and
 * the first that reaches it is returned (the pruning is the same as with all of them) */
static double circLowerBound(const Circ *q, const CircPt *a, const CircPt *b, double enough)
{
	const double w = b->th - a->th;
	double lbL = 0.5 * (a->f + b->f) - 0.5 * q->rr * w, lbC = -HUGE_VAL, rmin = 0;
	if (lbL >= enough)
		return lbL;
	double Ga = a->G3, Gb = b->G3;
	/* sor: the minorants' slopes may be off by en |y'| (the gradient's rounding, CircPt.en;
	 * |y'| <= rr: the meridian point moves no faster than the rim point), taken against
	 * them: for t >= 0 from a, t <= 0 from b. Without it (the gradient from the rounded foot
	 * of an edge), a dense check over test_oracle's poses found bounds up to 1.2e-11 m above
	 * the least value on 10 in 1e5 intervals near touch. */
	double V = q->rr, sa = 0, sb = 0;
	if (q->sor) {
		double r2min = minD(a->r2, b->r2) - q->M2 * w * w / 8;
		if (r2min > 0) {
			rmin = sqrt(r2min);
			double rp = q->M1 / (2 * rmin), R2 = (0.5 * q->M2 + rp * rp) / rmin;
			Ga = minD(Ga, fabs(a->nu) * q->Ru + fabs(a->nr) * R2);
			Gb = minD(Gb, fabs(b->nu) * q->Ru + fabs(b->nr) * R2);
			V = minD(V, sqrt(q->Ru * q->Ru + rp * rp));
			sa = a->en * V, sb = b->en * V;
		} else {
			sa = a->en * V, sb = b->en * V;
		}
	}
	const double G = maxD(Ga, Gb);
	if (!(G < HUGE_VAL))
		return lbL; /* no curvature bound: no meridian form either (rmin 0) */
	const double fa = a->f, da = a->df - sa, fb = b->f, db = b->df + sb;
#define QA(t) (fa + da * (t) - 0.5 * G * (t) * (t))
#define QB(t) (fb + db * ((t) - w) - 0.5 * G * ((t) - w) * ((t) - w))
	double lb = minD(maxD(QA(0.0), QB(0.0)), maxD(QA(w), QB(w)));
	double den = da - db - G * w;
	if (den != 0) {
		double ts = -(fa - fb + db * w + 0.5 * G * w * w) / den;
		if (ts > 0 && ts < w)
			lb = minD(lb, QA(ts));
	}
#undef QA
#undef QB
	lb = maxD(lb, lbL);
	if (lb >= enough || !(rmin > 0))
		return lb;
	lbC = circCubicBound(q, a, b, rmin, sa, sb, enough);
	return maxD(lb, lbC);
}

/* min over t in [lo, hi] of p(t) = f + d t + c t^2 / 2 + k t^3 / 6: at an end or where
 * p' = d + c t + k t^2 / 2 vanishes */
static double cubicMinOn(double f, double d, double c, double k, double lo, double hi)
{
#define P(t) (f + (t) * (d + (t) * (0.5 * c + (t) * k / 6)))
	double m = minD(P(lo), P(hi));
	double r[2];
	int nr = 0;
	if (k == 0) {
		if (c != 0)
			r[nr++] = -d / c;
	} else {
		double disc = c * c - 2 * k * d;
		if (disc >= 0) { /* the roots of k t^2 / 2 + c t + d, without cancellation */
			double qq = -(c + (c >= 0 ? sqrt(disc) : -sqrt(disc)));
			if (qq != 0)
				r[nr++] = 2 * d / qq;
			r[nr++] = qq / k;
		}
	}
	for (int i = 0; i < nr; ++i)
		if (r[i] > lo && r[i] < hi)
			m = minD(m, P(r[i]));
#undef P
	return m;
}

/* The second-order lower bound of the rim circle term over [a.th, b.th] in S's meridian
 * plane (sor). The minorant from end e (above) is f_e + g_e(theta) - g_e(theta_e) with
 * g_e = nu u(theta) + nr r(theta) exactly, so by Taylor's theorem
 *   f(theta_e + t) >= f_e + f'_e t + c_e t^2 / 2 - L_e |t|^3 / 6,
 * c_e = g_e''(theta_e) (CircPt.c2) and L_e >= |g_e'''| on the interval: |u'''| = |u'| <= Ru
 * and, from r^2 = P (so P''' = 6 r' r'' + 2 r r'''), |r'''| <= (M3 / 2 + 3 R1 R2) / rmin with
 * R1 = M1 / (2 rmin) >= |r'| and R2 = (M2 / 2 + R1^2) / rmin >= |r''|. Near a smooth minimum
 * c_e is f'' there (exactly so when S's nearest feature is an edge of its trapezoid, where
 * the distance is affine), so the bound rises with f instead of drooping by G t^2 / 2: an
 * interval beside the minimiser prunes once L w / 3 < c_e, where the parabolas needed it
 * about sqrt(8 tol / G) wide. f is above both ends' cubics on the whole interval, so for any
 * split tau the bound is min(min over [0, tau] of a's cubic, min over [tau, w] of b's); the
 * best of tau = 0, w, w/2 and where the cubics' quadratic parts cross is taken. sa, sb: the
 * slopes' rounding slack (circLowerBound), taken against the bound. */
static double circCubicBound(const Circ *q, const CircPt *a, const CircPt *b, double rmin, double sa, double sb,
                             double enough)
{
	if (!(a->c2 > -HUGE_VAL && b->c2 > -HUGE_VAL))
		return -HUGE_VAL;
	const double w = b->th - a->th;
	const double R1 = q->M1 / (2 * rmin), R2 = (0.5 * q->M2 + R1 * R1) / rmin, R3 = (0.5 * q->M3 + 3 * R1 * R2) / rmin;
	const double La = fabs(a->nu) * q->Ru + fabs(a->nr) * R3, Lb = fabs(b->nu) * q->Ru + fabs(b->nr) * R3;
	/* a's cubic in t = theta - a.th on [0, tau]; b's in s = theta - b.th on [tau - w, 0],
	 * where -L |s|^3 / 6 = +L s^3 / 6 */
	double taus[4] = {-1, w, 0, 0.5 * w}; /* the crossing (below) first: usually the best */
	/* where the quadratic parts are equal: fa + da t + ca t^2 / 2 = fb + db (t - w) + cb (t - w)^2 / 2 */
	const double da = a->df - sa, db = b->df + sb; /* the slopes with their rounding slack */
	double A2 = 0.5 * (a->c2 - b->c2), A1 = da - db + b->c2 * w, A0 = a->f - b->f + db * w - 0.5 * b->c2 * w * w;
	if (A2 != 0) {
		double disc = A1 * A1 - 4 * A2 * A0;
		if (disc >= 0) {
			double sq = sqrt(disc), t1 = (-A1 + sq) / (2 * A2), t2 = (-A1 - sq) / (2 * A2);
			taus[0] = t1 > 0 && t1 < w ? t1 : t2;
		}
	} else if (A1 != 0) {
		taus[0] = -A0 / A1;
	}
	double best = -HUGE_VAL;
	for (int i = 0; i < 4; ++i) {
		double tau = taus[i];
		if (!(tau >= 0 && tau <= w))
			continue;
		double ma = tau > 0 ? cubicMinOn(a->f, da, a->c2, -La, 0, tau) : HUGE_VAL;
		double mb = tau < w ? cubicMinOn(b->f, db, b->c2, Lb, tau - w, 0) : HUGE_VAL;
		best = maxD(best, minD(ma, mb));
		if (best >= enough)
			break;
	}
	return best;
}

/* CIRC_SAMPLES: the table's angles (sorWallWitness's candidates); circMin seeds its search
 * with every STRIDE-th of them */
enum { CIRC_SAMPLES = 24, CIRC_SEEDS = 6, CIRC_MAX_EVALS = 4000 };
/* A test hook: every 1-D search stops after this many values (0: their own budgets) */
static int gSearchBudget = 0;
void ssContact_SetSearchBudget(int values) { gSearchBudget = values; }
static double gCircCos[CIRC_SAMPLES + 1], gCircSin[CIRC_SAMPLES + 1];
static pthread_once_t gCircOnce = PTHREAD_ONCE_INIT;
static void circTables(void)
{
	for (int k = 0; k <= CIRC_SAMPLES; ++k) {
		gCircCos[k] = cos(k * (2 * SS_PI / CIRC_SAMPLES));
		gCircSin[k] = sin(k * (2 * SS_PI / CIRC_SAMPLES));
	}
}

/* Global minimum over theta of the rim circle term (branch and bound): CIRC_SEEDS samples
 * (their sines and cosines from the table), then every interval whose lower bound (above)
 * lies below the best value found (or the caller's bound: it has a smaller value already) by
 * more than 1e-13 m is split, at the secant root of f' when f' changes sign in it
 * (superlinear near a smooth minimum), else in the middle. So the returned value is within
 * 1e-13 m of the global minimum (or above bound), every local minimum is examined, and no
 * interval is left out because it holds two of them. The lower bounds hold on an interval of
 * any width, so the seed count decides only where the search starts, never what it may
 * prune. paper_cold's rim terms: 51 values each with 24 seeds and the first-order bounds at
 * 1e-12 m, 38 with 6 seeds, 10 with the second-order bound (at 1e-13 m; 9.6 at 1e-12). A
 * value <= 0 (overlap or touch) ends the search at once: the callers need only its sign. */
static double circMin(Circ *q, double bound, double *thOut)
{
	pthread_once(&gCircOnce, circTables);
	enum { STACK = 256 };
	enum { STRIDE = CIRC_SAMPLES / CIRC_SEEDS };
	/* a caller that needs less (ssGeometry_SetSearchTolerance) lets intervals go sooner: the
	 * value is then within that tolerance above the minimum, not 1e-13 m */
	const double dt = 2 * SS_PI / CIRC_SEEDS, tolAbs = maxD(1e-13, q->c->searchTolerance);
	CircPt v[CIRC_SEEDS + 1];
	int kb = 0;
	for (int k = 0; k < CIRC_SEEDS; ++k) {
		circEval(q, k * dt, gCircCos[k * STRIDE], gCircSin[k * STRIDE], &v[k]);
		if (!(v[k].f > 0)) {
			*thOut = v[k].th;
			return v[k].f;
		}
		if (v[k].f < v[kb].f)
			kb = k;
	}
	v[CIRC_SEEDS] = v[0];
	v[CIRC_SEEDS].th = 2 * SS_PI;
	double best = v[kb].f, thb = v[kb].th;
	/* intervals on a stack, the most promising (lowest end value) on top */
	CircPt stk[STACK][2];
	int ns = 0, ord[CIRC_SEEDS];
	double lowEnd[CIRC_SEEDS];
	for (int k = 0; k < CIRC_SEEDS; ++k)
		lowEnd[k] = minD(v[k].f, v[k + 1].f);
	seedOrder(lowEnd, CIRC_SEEDS, ord);
	for (int i = 0; i < CIRC_SEEDS; ++i) {
		stk[ns][0] = v[ord[i]];
		stk[ns][1] = v[ord[i] + 1];
		++ns;
	}
	int evals = CIRC_SEEDS;
	const int budget = gSearchBudget > 0 ? gSearchBudget : CIRC_MAX_EVALS;
	int capped = 0;
	while (ns > 0) {
		--ns;
		CircPt a = stk[ns][0], b = stk[ns][1];
		const double w = b.th - a.th, prune = minD(best, bound);
		if (w < 1e-10 || circLowerBound(q, &a, &b, prune - tolAbs) >= prune - tolAbs)
			continue;
		if (evals >= budget || ns + 2 > STACK) {
			/* out of budget: the best value stays (an upper bound of the term, not certified),
			 * and the search is counted. Seen only where f is flat along the whole circle (a
			 * sphere or box centred on the tube's axis beyond its end: the linear lower
			 * bounds droop by G w^2 / 8 although f does not, so no interval is pruned); there
			 * the best value is exact, and the interval's lower bound would be millimetres
			 * low (4.7 mm in test_clearance.c's sphere). */
			capped = 1;
			continue;
		}
		double t = 0.5;
		if (a.df < 0 && b.df > 0) {
			t = -a.df / (b.df - a.df);
			t = t < 0.05 ? 0.05 : (t > 0.95 ? 0.95 : t);
		}
		/* the new angle's cos and sin by angle addition from a: the series where it is exact
		 * (t w <= 0.5 rad), libm in the seeds' first splits */
		double th = a.th + t * w, cd, sd;
		if (t * w <= 0.5)
			smallCosSin(t * w, &cd, &sd);
		else
			cd = cos(t * w), sd = sin(t * w);
		CircPt m;
		circEval(q, th, a.ct * cd - a.st * sd, a.st * cd + a.ct * sd, &m);
		++evals;
		if (!(m.f > 0)) {
			*thOut = th;
			return m.f;
		}
		if (m.f < best)
			best = m.f, thb = th;
		/* the half with the lower end value on top */
		if (a.f < b.f) {
			stk[ns][0] = m, stk[ns][1] = b, ++ns;
			stk[ns][0] = a, stk[ns][1] = m, ++ns;
		} else {
			stk[ns][0] = a, stk[ns][1] = m, ++ns;
			stk[ns][0] = m, stk[ns][1] = b, ++ns;
		}
	}
	*thOut = thb;
	if (capped)
		q->c->st->searchCapped++;
	return best;
}

/* A rim circle of S (front or back) in the tube frame: centre c, in-plane unit vectors e1, e2
 * and radius r; point(t) = c + r (cos t e1 + sin t e2). */
typedef struct SorRim {
	double c[3], e1[3], e2[3], r;
} SorRim;

static void sorRimOf(const ssCvx *S, const Tube *T, int front, SorRim *m)
{
	double cw[3], a1[3] = {S->R[0][1], S->R[1][1], S->R[2][1]}, a2[3] = {S->R[0][2], S->R[1][2], S->R[2][2]};
	for (int k = 0; k < 3; ++k)
		cw[k] = S->p[k] + (front ? S->h : -S->h) * S->R[k][0];
	toLocal(T->R, T->p, cw, m->c);
	double z0[3] = {0, 0, 0};
	toLocal(T->R, z0, a1, m->e1);
	toLocal(T->R, z0, a2, m->e2);
	m->r = sorRadius(S, front);
}

/* rho^2 on a rim circle of S: y(t) = P + E1 cos t + E2 sin t (the tube frame's y, z), with
 * its first two derivatives (exact forms; no trig: the point's cos and sin are given). */
typedef struct RhoPt {
	double t, c, s, f, d1, d2;
} RhoPt;
typedef struct RhoPoly {
	double P[2], E1[2], E2[2];
	double M2, M3; /* |f''| <= M2, |f'''| <= M3 */
} RhoPoly;

static void rhoEval(const RhoPoly *p, double t, double c, double s, RhoPt *o)
{
	double y[2], yp[2];
	for (int k = 0; k < 2; ++k) {
		y[k] = p->P[k] + p->E1[k] * c + p->E2[k] * s;
		yp[k] = p->E2[k] * c - p->E1[k] * s;
	}
	o->t = t, o->c = c, o->s = s;
	o->f = y[0] * y[0] + y[1] * y[1];
	o->d1 = 2 * (y[0] * yp[0] + y[1] * yp[1]);
	/* y'' = -(E1 cos + E2 sin) = P - y */
	o->d2 = 2 * (yp[0] * yp[0] + yp[1] * yp[1] + y[0] * (p->P[0] - y[0]) + y[1] * (p->P[1] - y[1]));
}

/* max over x in [0, w] of f + g x + h x^2 / 2 + m x^3 / 6 (m >= 0): at an end or at the
 * smaller root of the derivative (the cubic's local maximum) */
static double cubicMax(double f, double g, double h, double m, double w)
{
#define CUB(x) (f + (x) * (g + (x) * (0.5 * h + (x) * m / 6)))
	double best = maxD(f, CUB(w)), x = -1;
	if (m > 0) {
		double disc = h * h - 2 * m * g;
		if (disc >= 0)
			x = (-h - sqrt(disc)) / m;
	} else if (h < 0) {
		x = -g / h;
	}
	if (x > 0 && x < w)
		best = maxD(best, CUB(x));
#undef CUB
	return best;
}

/* An upper bound of rho^2 over [a, b]: f'' and f''' are bounded by M2, M3 (from the
 * coefficients of the degree-2 trigonometric polynomial), so f lies below max(f_a, f_b) +
 * M2 w^2 / 8 and below each end's Taylor cubic f_e + f'_e x + f''_e x^2 / 2 + M3 |x|^3 / 6.
 * The cubic is what settles an interval next to a maximum (there f'' < 0). */
static double rhoUpper(const RhoPoly *p, const RhoPt *a, const RhoPt *b)
{
	const double w = b->t - a->t;
	double ub = maxD(a->f, b->f) + p->M2 * w * w / 8;
	ub = minD(ub, cubicMax(a->f, a->d1, a->d2, p->M3, w));
	ub = minD(ub, cubicMax(b->f, -b->d1, b->d2, p->M3, w));
	return ub;
}

/* Largest distance from the tube axis of the points of S's rim circle m with |z| <= zlim.
 * rho^2(t) is a trigonometric polynomial of degree 2 (at most two local maxima): found by
 * branch and bound on each arc inside the slab (the arcs' ends in closed form). Samples at
 * most 2 pi / 16 apart (reached by angle-addition steps), then every interval whose upper
 * bound (rhoUpper) exceeds the best value by more than 2e-13 rho (i.e. 1e-13 m in rho) is
 * split: at the Newton step of f' from the end with the smaller |f'| when f' changes sign
 * from + to - in it (quadratic convergence on the maximum), else in the middle. Every new
 * angle is a rotation of the interval's start by the step (smallCosSin): no sin/cos per
 * value. The result is within 1e-13 m of the largest rho. Should the search stop at its
 * budget (not seen: 3-10 values per arc), the remaining intervals' bound is returned
 * instead (an upper bound: the clearance ri - rho errs low) and counted in c->st.
 * Returns -1 when no point qualifies; *at: the maximising point (tube frame). */
static double rimMaxRho(Ctx *c, const SorRim *m, double zlim, double at[3])
{
	RhoPoly p;
	p.P[0] = m->c[1], p.P[1] = m->c[2];
	p.E1[0] = m->r * m->e1[1], p.E1[1] = m->r * m->e1[2];
	p.E2[0] = m->r * m->e2[1], p.E2[1] = m->r * m->e2[2];
	{
		const double *P = p.P, *E1 = p.E1, *E2 = p.E2;
		double a1 = 2 * (P[0] * E1[0] + P[1] * E1[1]), b1 = 2 * (P[0] * E2[0] + P[1] * E2[1]);
		double a2 = 0.5 * (E1[0] * E1[0] + E1[1] * E1[1] - E2[0] * E2[0] - E2[1] * E2[1]), b2 = E1[0] * E2[0] + E1[1] * E2[1];
		double h1 = sqrt(a1 * a1 + b1 * b1), h2 = sqrt(a2 * a2 + b2 * b2);
		/* f = a0 + a1 cos + b1 sin + a2 cos 2t + b2 sin 2t; a few ulps of slack for round-off */
		p.M2 = (h1 + 4 * h2) * (1 + 1e-12);
		p.M3 = (h1 + 8 * h2) * (1 + 1e-12);
	}
	/* z(t) = c0 + A cos t + B sin t: the angles where |z| = zlim */
	double A = m->r * m->e1[0], B = m->r * m->e2[0], R = hypot(A, B), ph = atan2(B, A);
	double br[6];
	int nb = 0;
	for (int s = -1; s <= 1; s += 2) {
		double K = (s * zlim - m->c[0]);
		if (R > 0 && fabs(K) <= R) {
			double w = acos(K / R);
			br[nb++] = ph + w;
			br[nb++] = ph - w;
		}
	}
	for (int i = 0; i < nb; ++i) {
		br[i] = fmod(br[i], 2 * SS_PI);
		if (br[i] < 0)
			br[i] += 2 * SS_PI;
	}
	for (int i = 0; i < nb; ++i) /* sort */
		for (int j = i + 1; j < nb; ++j)
			if (br[j] < br[i]) {
				double t = br[i];
				br[i] = br[j];
				br[j] = t;
			}
	double arcs[6][2];
	int na = 0;
	if (nb == 0) {
		arcs[na][0] = 0;
		arcs[na++][1] = 2 * SS_PI;
	} else {
		for (int i = 0; i < nb; ++i) {
			double lo = br[i], hi = i + 1 < nb ? br[i + 1] : br[0] + 2 * SS_PI;
			if (hi > lo) {
				arcs[na][0] = lo;
				arcs[na++][1] = hi;
			}
		}
	}
	enum { NMAX = 16, STACK = 64, BUDGET = 400 };
	RhoPt bestPt = {0, 1, 0, -1, 0, 0};
	double ubRest = -1;
	for (int i = 0; i < na; ++i) {
		const double lo = arcs[i][0], hi = arcs[i][1];
		const double tm = 0.5 * (lo + hi);
		if (fabs(m->c[0] + A * cos(tm) + B * sin(tm)) > zlim)
			continue; /* an arc outside the slab (inside and outside arcs alternate) */
		const double cl = cos(lo), sl = sin(lo);
		int n = (int)ceil((hi - lo) / (2 * SS_PI / NMAX));
		if (n < 1)
			n = 1;
		const double w = (hi - lo) / n;
		double cw, sw;
		smallCosSin(w, &cw, &sw);
		RhoPt v[NMAX + 1];
		double ck = cl, sk = sl;
		for (int k = 0; k <= n; ++k) {
			rhoEval(&p, lo + k * w, ck, sk, &v[k]);
			if (v[k].f > bestPt.f)
				bestPt = v[k];
			double cn = ck * cw - sk * sw;
			sk = sk * cw + ck * sw;
			ck = cn;
		}
		RhoPt stk[STACK][2];
		int ns = 0, evals = n + 1;
		for (int k = 0; k < n; ++k) {
			stk[ns][0] = v[k];
			stk[ns][1] = v[k + 1];
			++ns;
		}
		while (ns > 0) {
			--ns;
			RhoPt a = stk[ns][0], b = stk[ns][1];
			const double wi = b.t - a.t, ub = rhoUpper(&p, &a, &b);
			if (ub <= bestPt.f + 2e-13 * sqrt(bestPt.f) || wi < 1e-13)
				continue;
			if (evals >= (gSearchBudget > 0 ? gSearchBudget : BUDGET) || ns + 2 > STACK) {
				ubRest = maxD(ubRest, ub);
				continue;
			}
			double tau = 0.5 * wi;
			if (a.d1 > 0 && b.d1 < 0) {
				double ta = a.d2 < 0 ? -a.d1 / a.d2 : -1, tb = b.d2 < 0 ? wi - b.d1 / b.d2 : -1;
				int okA = ta > 0 && ta < wi, okB = tb > 0 && tb < wi;
				if (okA && (!okB || fabs(a.d1) <= fabs(b.d1)))
					tau = ta;
				else if (okB)
					tau = tb;
				else
					tau = wi * a.d1 / (a.d1 - b.d1); /* secant of f' */
			}
			double cd, sd;
			smallCosSin(tau, &cd, &sd);
			RhoPt mid;
			rhoEval(&p, a.t + tau, a.c * cd - a.s * sd, a.s * cd + a.c * sd, &mid);
			++evals;
			if (mid.f > bestPt.f)
				bestPt = mid;
			stk[ns][0] = a, stk[ns][1] = mid, ++ns;
			stk[ns][0] = mid, stk[ns][1] = b, ++ns;
		}
	}
	if (bestPt.f < 0)
		return -1;
	for (int k = 0; k < 3; ++k)
		at[k] = m->c[k] + m->r * (bestPt.c * m->e1[k] + bestPt.s * m->e2[k]);
	if (ubRest > bestPt.f) {
		c->st->searchCapped++;
		return sqrt(ubRest);
	}
	return sqrt(bestPt.f);
}

static void tubeToWorld(const Tube *T, const double l[3], double w[3])
{
	matvec(T->R, l, w);
	for (int k = 0; k < 3; ++k)
		w[k] += T->p[k];
}

static void rimFill(const Circ *q, double th, double d, PairRes *r);

/* the rim circle term: min over the circle of its distance to S; fills r when smaller. lb: a
 * lower bound of the term (-HUGE_VAL: none); nothing to do when it is not below r->dist. */
static void rimTerm(Ctx *c, const ssCvx *S, const Tube *T, double sg, double rr, double lb, PairRes *r)
{
	if (lb >= r->dist)
		return;
	Circ q;
	circInit(&q, S, T, sg, rr, c);
	double th, d = circMin(&q, r->dist, &th);
	rimFill(&q, th, d, r);
}

/* r from the rim circle term's value d at angle th of circle q, when d is below r->dist */
static void rimFill(const Circ *q, double th, double d, PairRes *r)
{
	const ssCvx *S = q->S;
	if (!(d < r->dist))
		return;
	double y[3], esc[3] = {0, 0, 0};
	circPoint(q, th, y);
	double dd = isRevolution(S) ? sorPointDist(S, y, esc) : d;
	if (!isRevolution(S)) {
		ssCvx pt;
		memset(&pt, 0, sizeof pt);
		pt.kind = SS_CVX_SPHERE;
		double I[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
		ssCvx_SetPose(&pt, I, y);
		ssGjkResult g;
		ssGjk_Distance(S, &pt, NULL, &g);
		dd = g.overlap ? 0 : g.distance;
		for (int k = 0; k < 3; ++k)
			esc[k] = dd > 0 ? (y[k] - g.pa[k]) / dd : 0;
	}
	double pa[3];
	for (int k = 0; k < 3; ++k)
		pa[k] = y[k] - dd * esc[k];
	ssPairRes_FromPoints(pa, y, d, r);
}

/* An upper bound of the largest distance of S from the tube axis: rho is convex, so its
 * maximum over S is on one of S's rim circles, where rho^2 = a0 + a1 cos + b1 sin + a2 cos 2t
 * + b2 sin 2t <= a0 + |(a1, b1)| + |(a2, b2)| (exact for a rim coaxial with the tube). */
static double rimRho2Up(const SorRim *m)
{
	double P[2] = {m->c[1], m->c[2]}, E1[2] = {m->r * m->e1[1], m->r * m->e1[2]}, E2[2] = {m->r * m->e2[1], m->r * m->e2[2]};
	double a0 = P[0] * P[0] + P[1] * P[1] + 0.5 * (E1[0] * E1[0] + E1[1] * E1[1] + E2[0] * E2[0] + E2[1] * E2[1]);
	double a1 = 2 * (P[0] * E1[0] + P[1] * E1[1]), b1 = 2 * (P[0] * E2[0] + P[1] * E2[1]);
	double a2 = 0.5 * (E1[0] * E1[0] + E1[1] * E1[1] - E2[0] * E2[0] - E2[1] * E2[1]), b2 = E1[0] * E2[0] + E1[1] * E2[1];
	return a0 + sqrt(a1 * a1 + b1 * b1) + sqrt(a2 * a2 + b2 * b2);
}
static double sorWideBound(const ssCvx *S, const Tube *T)
{
	SorRim rim[2];
	sorRimOf(S, T, 0, &rim[0]);
	sorRimOf(S, T, 1, &rim[1]);
	double a = rimRho2Up(&rim[0]), b = rimRho2Up(&rim[1]);
	return sqrt(a > b ? a : b);
}

/* Lower bounds of the rim circle terms from wideUp >= every point's distance rho from the
 * tube axis: a rim point x (radius rr) is at least rr - rho(s) from every s in S, so the term
 * is >= rr - wideUp. When wideUp <= ri, the outer rim term is not below the inner one: for s
 * in S and x on the outer rim, |x - s|^2 >= (ro - rho_s)^2 + (z_x - z_s)^2 >= (ri - rho_s)^2 +
 * (z_x - z_s)^2 = |x' - s|^2, x' the inner rim point at s's azimuth: the outer term is then
 * skipped (lbOut = HUGE_VAL). */
static void rimBounds(const Tube *T, double wideUp, double *lbIn, double *lbOut)
{
	*lbIn = T->ri - wideUp;
	*lbOut = wideUp <= T->ri ? HUGE_VAL : T->ro - wideUp;
}

/* Overlap certificate for a solid of revolution S reaching into the tube's slab |z| <= h with
 * a point of radius wide >= ri from the tube axis: S is convex and so is the slab, so the
 * segment from that point to any other point of S in the slab lies in both; the radius rho is
 * continuous along it, so when the other point has rho <= ro the segment meets the wall
 * ri <= rho <= ro: the parts overlap or touch. Candidates for the other point: S's axis
 * segment clipped to the slab (its ends) and 24 points on each rim circle in the slab (the
 * sample angles of circMin's table). Returns 1 when such a point is found, 0 when none is
 * (the general search decides then). Found when an escape test moves S sideways across the
 * tube's end: it saves the GJK search there (recontact.yaml's contact force needs many). */
static int sorWallWitness(const SorRim rim[2], const Tube *T)
{
	pthread_once(&gCircOnce, circTables);
	const double H = T->h, ro2 = T->ro * T->ro;
	/* the axis segment c0 -> c1 clipped to the slab */
	const double *c0 = rim[0].c, *c1 = rim[1].c;
	double t0 = 0, t1 = 1, dz = c1[0] - c0[0];
	if (dz != 0) {
		double ta = (-H - c0[0]) / dz, tb = (H - c0[0]) / dz;
		if (ta > tb) {
			double t = ta;
			ta = tb, tb = t;
		}
		t0 = fmax(t0, ta), t1 = fmin(t1, tb);
	} else if (fabs(c0[0]) > H) {
		t1 = -1; /* the whole axis is outside the slab */
	}
	for (int e = 0; t0 <= t1 && e < 2; ++e) {
		double t = e ? t1 : t0, y = c0[1] + t * (c1[1] - c0[1]), z = c0[2] + t * (c1[2] - c0[2]);
		if (y * y + z * z <= ro2)
			return 1;
	}
	for (int f = 0; f < 2; ++f) {
		const SorRim *m = &rim[f];
		for (int k = 0; k < CIRC_SAMPLES; ++k) {
			double ct = gCircCos[k], st = gCircSin[k], x[3];
			for (int i = 0; i < 3; ++i)
				x[i] = m->c[i] + m->r * (ct * m->e1[i] + st * m->e2[i]);
			if (fabs(x[0]) <= H && x[1] * x[1] + x[2] * x[2] <= ro2)
				return 1;
		}
	}
	return 0;
}

/* Exact clearance of a solid of revolution S against tube T in the two classes that cover a
 * nozzle near its skirt (docs/contact.md, "Solids of revolution"):
 *  INNER  S meets the tube's slab |z| <= h only inside the bore (certified below): the
 *         distance is the smallest of ri - (largest radius of S's rim points in the slab)
 *         and the distances of the tube's rim circles (ends S reaches beyond) to S;
 *  BEYOND S lies wholly beyond one end: the smallest of the inner and outer rim circles'
 *         distances and, when S's nearest point to the end plane lies over the end annulus,
 *         its height above it.
 * Returns 1 with r filled (apart, exact), 2 when the parts certainly overlap or touch, 0 when
 * neither class applies (general search). */
static int sorTube(Ctx *c, const ssCvx *S, const Tube *T, PairRes *r)
{
	double a[3] = {T->R[0][0], T->R[1][0], T->R[2][0]}, ma[3] = {-a[0], -a[1], -a[2]}, xt[3], xb[3];
	ssCvx_Support(S, a, xt);
	ssCvx_Support(S, ma, xb);
	double lt[3], lb[3];
	toLocal(T->R, T->p, xt, lt);
	toLocal(T->R, T->p, xb, lb);
	const double zmax = lt[0], zmin = lb[0], H = T->h;
	r->dist = HUGE_VAL;
	if (zmin > H || zmax < -H) { /* BEYOND */
		double sg = zmin > H ? 1 : -1;
		const double *lo = sg > 0 ? lb : lt; /* nearest point to the end plane */
		double gap = sg > 0 ? zmin - H : -H - zmax, rho = hypot(lo[1], lo[2]);
		if (rho >= T->ri && rho <= T->ro) {
			double pb[3] = {sg * H, lo[1], lo[2]}, pbw[3];
			tubeToWorld(T, pb, pbw);
			ssPairRes_FromPoints(sg > 0 ? xb : xt, pbw, gap, r);
		}
		double wideUp = sorWideBound(S, T), lbIn, lbOut;
		rimBounds(T, wideUp, &lbIn, &lbOut);
		rimTerm(c, S, T, sg, T->ri, lbIn, r);
		rimTerm(c, S, T, sg, T->ro, lbOut, r);
		return r->dist > 0 ? 1 : 2;
	}
	/* INNER: the rim points of S in the slab must all be inside the bore */
	SorRim rim[2];
	double wide = -1, at[3] = {0, 0, 0}, wideAll = -1;
	for (int f = 0; f < 2; ++f) {
		sorRimOf(S, T, f, &rim[f]);
		double q[3] = {0, 0, 0}, w = rimMaxRho(c, &rim[f], H, q);
		if (w > wide)
			wide = w, memcpy(at, q, sizeof at);
		/* the rim's largest rho over all of it: exact when the whole rim is in the slab (z
		 * spans c0 +- |(A, B)|), else the bound */
		const SorRim *m = &rim[f];
		double zr = m->r * sqrt(m->e1[0] * m->e1[0] + m->e2[0] * m->e2[0]);
		double wa = fabs(m->c[0]) + zr <= H ? w : sqrt(rimRho2Up(m));
		if (wa > wideAll)
			wideAll = wa;
	}
	if (wide >= T->ri) {
		/* a rim point in the wall: overlap; beyond it, with S's centre in the bore and the
		 * slab, the segment between them crosses the wall in the slab: overlap too */
		double lc[3];
		toLocal(T->R, T->p, S->p, lc);
		int centreIn = fabs(lc[0]) <= H && hypot(lc[1], lc[2]) < T->ri;
		return wide <= T->ro || centreIn || sorWallWitness(rim, T) ? 2 : 0;
	}
	/* a point of S in each end plane it crosses, and one in the slab, inside the bore (the
	 * certificate that S's part in the slab is inside the bore, with the rim terms > 0) */
	int cross[2] = {zmin < -H, zmax > H};
	for (int e = 0; e < 2; ++e) {
		if (!cross[e])
			continue;
		double zp = e ? H : -H, found = -1;
		/* S's axis segment where it crosses the plane */
		double c0 = rim[0].c[0], c1 = rim[1].c[0];
		if ((c0 - zp) * (c1 - zp) <= 0 && c0 != c1) {
			double t = (zp - c0) / (c1 - c0), y = rim[0].c[1] + t * (rim[1].c[1] - rim[0].c[1]),
			       z = rim[0].c[2] + t * (rim[1].c[2] - rim[0].c[2]);
			found = hypot(y, z);
		} else { /* a rim point of S in the plane */
			for (int f = 0; f < 2 && found < 0; ++f) {
				const SorRim *m = &rim[f];
				double A = m->r * m->e1[0], B = m->r * m->e2[0], R = hypot(A, B), K = zp - m->c[0];
				if (R > 0 && fabs(K) <= R) {
					double t = atan2(B, A) + acos(K / R), ct = cos(t), st = sin(t);
					found = hypot(m->c[1] + m->r * (ct * m->e1[1] + st * m->e2[1]),
					              m->c[2] + m->r * (ct * m->e1[2] + st * m->e2[2]));
				}
			}
		}
		if (found >= T->ri && found <= T->ro)
			return 2; /* a point of S on the tube's end face: they touch or overlap */
		if (!(found >= 0 && found < T->ri))
			return 0;
	}
	if (!cross[0] && !cross[1]) { /* S within the slab: its centre must be in the bore */
		double lc[3];
		toLocal(T->R, T->p, S->p, lc);
		if (!(hypot(lc[1], lc[2]) < T->ri))
			return 0;
	}
	if (wide >= 0) { /* the bore wall term */
		double rho = hypot(at[1], at[2]);
		if (rho > 0) {
			double pb[3] = {at[0], T->ri * at[1] / rho, T->ri * at[2] / rho}, paw[3], pbw[3];
			tubeToWorld(T, at, paw);
			tubeToWorld(T, pb, pbw);
			ssPairRes_FromPoints(paw, pbw, T->ri - wide, r);
		}
	}
	if (cross[0] || cross[1]) {
		double lbIn, lbOut;
		rimBounds(T, wideAll, &lbIn, &lbOut);
		for (int e = 0; e < 2; ++e)
			if (cross[e]) {
				rimTerm(c, S, T, e ? 1 : -1, T->ri, lbIn, r);
				rimTerm(c, S, T, e ? 1 : -1, T->ro, lbOut, r);
			}
	}
	return r->dist > 0 ? 1 : 2;
}

/* Convex S against tube T (normal from S to T). */
/* The fast tube paths can be switched off (tests compare them with the general search). */
static int gTubeFastPaths = 1;
void ssContact_SetTubeFastPaths(int on) { gTubeFastPaths = on; }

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

/* Largest distance of S from the tube axis, gmax = max over theta of g(theta), and its
 * azimuth. */
static double boreGmax(const ssCvx *S, const Tube *T, double *thOut)
{
	double x[3];
	enum { N = 16 };
	const double dth = 2 * SS_PI / N;
	double g[N + 1];
	int best = 0;
	for (int k = 0; k < N; ++k) {
		g[k] = boreSupport(S, T, k * dth, x);
		if (g[k] > g[best]) best = k;
	}
	g[N] = g[0];
	double gmax = g[best], thMax = best * dth;
	/* The projection of S on the cross-section lies in the half-planes x.u_k <= g_k and
	 * x.u_k+1 <= g_k+1, so no g between two samples exceeds |v|, v their corner: every
	 * interval whose corner could beat the best is searched (golden section to 1e-10 rad).
	 * This finds every peak, also the three nearly equal ones of a nozzle tilted by
	 * asin((rb - rf) / L) (issue 12). */
	for (int pass = 0; pass < 2; ++pass)
		for (int k = 0; k < N; ++k) {
			double t0 = k * dth, t1 = (k + 1) * dth, sd = sin(t1 - t0);
			double vx = (g[k] * sin(t1) - g[k + 1] * sin(t0)) / sd, vy = (g[k + 1] * cos(t0) - g[k] * cos(t1)) / sd;
			if (hypot(vx, vy) <= gmax + 1e-13 || (pass == 0 && k != best && k != (best + N - 1) % N)) continue;
			const double gr = 0.5 * (sqrt(5.0) - 1.0);
			double lo = t0, hi = t1;
			double a1 = hi - gr * (hi - lo), a2 = lo + gr * (hi - lo);
			double f1 = boreSupport(S, T, a1, x), f2 = boreSupport(S, T, a2, x);
			while (hi - lo > 1e-10) {
				if (f1 > f2) {
					hi = a2, a2 = a1, f2 = f1, a1 = hi - gr * (hi - lo);
					f1 = boreSupport(S, T, a1, x);
				} else {
					lo = a1, a1 = a2, f1 = f2, a2 = lo + gr * (hi - lo);
					f2 = boreSupport(S, T, a2, x);
				}
			}
			if (f1 > gmax) gmax = f1, thMax = a1;
			if (f2 > gmax) gmax = f2, thMax = a2;
		}
	*thOut = thMax;
	return gmax;
}

__attribute__((noinline)) static int cvxTubeBore(Ctx *c, const ssCvx *S, const Tube *T, PairRes *r)
{
	double a[3] = {T->R[0][0], T->R[1][0], T->R[2][0]};
	double thMax, gmax = boreGmax(S, T, &thMax);
	if (!(gmax < T->ri)) {
		/* Certain overlap when S's centre is in the bore and the slab and its widest point is
		 * in the slab: the segment between them lies in S and in the slab and crosses
		 * rho = ri, i.e. tube material. Otherwise the general path. */
		double pw[3], qw[3], qc[3], ctr[3];
		boreSupport(S, T, thMax, pw);
		ssCvx_Center(S, ctr);
		toLocal(T->R, T->p, pw, qw);
		toLocal(T->R, T->p, ctr, qc);
		return fabs(qw[0]) <= T->h && fabs(qc[0]) <= T->h && hypot(qc[1], qc[2]) < T->ri ? 2 : 0;
	}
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
				 * distance from the rim point C(theta) to S: the rim circle term (circMin,
				 * point-to-convex GJK per value), searched once. */
				Circ q;
				circInit(&q, S, T, sg, T->ri, c);
				double th, f0 = circMin(&q, HUGE_VAL, &th);
				if (!(f0 > 0)) return 0; /* the general path decides */
				r->dist = HUGE_VAL;
				rimFill(&q, th, f0, r);
				if (!(r->dist > 0)) return 0;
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

/* One value of the meridian search at azimuth th: the distance f to the meridian rectangle
 * R(th) (GJK: the distance between two real points, an upper bound of the true one) and a
 * linear minorant that holds for every azimuth. For any unit n and every point y,
 * dist(y, S) >= n . y - h_S(n) (h_S: S's support function), so for every theta
 *   f(theta) >= min over y in R(theta) of n . y - h_S(n)
 *            = K - h |n_z| + (c(theta) >= 0 ? ri : ro) c(theta),  c = n_y cos + n_w sin
 * (n_z, n_y, n_w: n in the tube frame; K = n . p_T - h_S(n)). With n the direction between
 * GJK's nearest points this is tight at th (the nearest point of R minimises n . y over R)
 * and to first order around it; it holds whatever GJK's accuracy, since only S's support
 * along n enters. lo: its value at th, a certified lower bound of f(th). */
typedef struct MerPt {
	double th, ct, st;
	double f, lo, df;     /* value, certified lower bound there, derivative (for the splits) */
	double K, ny, nw;     /* the minorant: K - h |n_z| folded into K */
} MerPt;

static double merMinorantMin(const Tube *T, const MerPt *e, const MerPt *a, const MerPt *b)
{
	/* min of c_e over [a, b] (shorter than pi): an end, or the interior minimum -|(ny, nw)|
	 * when c_e' = -ny sin + nw cos goes from - to + */
	double ca = e->ny * a->ct + e->nw * a->st, cb = e->ny * b->ct + e->nw * b->st;
	double cmin = ca < cb ? ca : cb;
	if (-e->ny * a->st + e->nw * a->ct < 0 && -e->ny * b->st + e->nw * b->ct > 0)
		cmin = -sqrt(e->ny * e->ny + e->nw * e->nw);
	return e->K + (cmin >= 0 ? T->ri : T->ro) * cmin;
}

/* the value at (th, ct, st); 0 when the parts overlap or touch there (the search ends) */
static int merEval(Ctx *c, const ssCvx *S, const Tube *T, double th, double ct, double st, MerPt *o, ssGjkResult *g,
                   ssCvx *rect)
{
	memset(rect, 0, sizeof *rect);
	rect->kind = SS_CVX_RECT;
	rect->a = T->ri;
	rect->b = T->ro;
	rect->c = th;
	rect->own[0] = ct;
	rect->own[1] = st;
	rect->h = T->h;
	ssCvx_SetPose(rect, T->R, T->p);
	c->st->gjkCalls++;
	ssGjk_Distance(S, rect, NULL, g);
	o->th = th, o->ct = ct, o->st = st;
	o->f = g->overlap ? 0.0 : g->distance;
	/* GJK's separating axis (after a stall, the polished one: the nearest points are then
	 * poor, the axis is not), else the nearest points' direction */
	const int haveAxis = dot3(g->axis, g->axis) > 0;
	double n[3], nl;
	for (int k = 0; k < 3; ++k)
		n[k] = haveAxis ? g->axis[k] : g->pb[k] - g->pa[k];
	nl = norm3(n);
	if (!(o->f > 0) || !(nl > 0))
		return 0;
	for (int k = 0; k < 3; ++k)
		n[k] /= nl;
	double sp[3], nt[3];
	ssCvx_Support(S, n, sp);
	for (int k = 0; k < 3; ++k) /* n in the tube frame: axial, y, w */
		nt[k] = T->R[0][k] * n[0] + T->R[1][k] * n[1] + T->R[2][k] * n[2];
	o->K = dot3(n, T->p) - dot3(n, sp) - T->h * fabs(nt[0]);
	o->ny = nt[1];
	o->nw = nt[2];
	double cth = o->ny * ct + o->nw * st;
	o->lo = o->K + (cth >= 0 ? T->ri : T->ro) * cth;
	/* f' = n . (a x (y - p_T)): the nearest point of R moves with the rectangle */
	double a[3] = {T->R[0][0], T->R[1][0], T->R[2][0]}, q[3], v[3];
	for (int k = 0; k < 3; ++k)
		q[k] = g->pb[k] - T->p[k];
	v[0] = a[1] * q[2] - a[2] * q[1];
	v[1] = a[2] * q[0] - a[0] * q[2];
	v[2] = a[0] * q[1] - a[1] * q[0];
	o->df = dot3(n, v);
	return 1;
}

/* Lipschitz constant of f in theta: |f(theta + delta) - f(theta)| <= L |delta|. Turning R by
 * delta about the tube axis moves its points by at most ro |delta|; equivalently S turns by
 * -delta, which moves its points by at most (c_perp + R_S) |delta| (c_perp: the distance of
 * S's centre c from the tube axis, R_S: S's radius about c). A part symmetric about its own
 * axis a through c (frustum, cylinder, capsule; a sphere about every axis) is the same after
 * a turn by delta about a, so S may turn about both: the motion R_T(-delta) R_a(delta), whose
 * points move at most |a - e_T| R_S + c_perp per radian (a the sign of the axis nearer e_T).
 * That is 0 for a part coaxial with the tube, where f is constant: the 36 samples settle it
 * (the minorants alone droop there). */
static double merLipschitz(const ssCvx *S, const Tube *T)
{
	double cl[3], ctr[3];
	ssCvx_Center(S, ctr);
	toLocal(T->R, T->p, ctr, cl);
	const double cperp = hypot(cl[1], cl[2]);
	double RS = 0, axisGap = 1e300;
	switch (S->kind) {
	case SS_CVX_SPHERE: RS = S->a, axisGap = 0; break;
	case SS_CVX_CAPSULE: RS = S->h + S->a; break;
	case SS_CVX_CYLINDER: RS = hypot(S->h, S->a); break;
	case SS_CVX_FRUSTUM: RS = hypot(S->h, maxD(S->a, S->b)); break;
	case SS_CVX_BOX: RS = sqrt(S->a * S->a + S->b * S->b + S->c * S->c); break;
	default: /* points: their largest distance from the centre */
		for (int i = 0; i < S->npts; ++i) {
			double d[3], l[3] = {S->pts[3 * i], S->pts[3 * i + 1], S->pts[3 * i + 2]}, w[3];
			matvec(S->R, l, w);
			for (int k = 0; k < 3; ++k)
				d[k] = w[k] + S->p[k] - ctr[k];
			RS = maxD(RS, norm3(d));
		}
		break;
	}
	if (S->kind == SS_CVX_CAPSULE || S->kind == SS_CVX_CYLINDER || S->kind == SS_CVX_FRUSTUM) {
		double ax = fabs(T->R[0][0] * S->R[0][0] + T->R[1][0] * S->R[1][0] + T->R[2][0] * S->R[2][0]);
		axisGap = sqrt(maxD(0, 2 - 2 * ax)); /* |a - e_T| for the nearer sign of a */
	}
	return minD(T->ro, minD(cperp + RS, axisGap * RS + cperp)) * (1 + 1e-12);
}

/* Lower bound of f over [a, b]: the larger of the two ends' minorants (each minimised over
 * the interval in closed form) and the Lipschitz bound f(theta) >= lo_e - L |theta - theta_e|. */
static double merLowerBound(const Tube *T, double L, const MerPt *a, const MerPt *b)
{
	double lb = 0.5 * (a->lo + b->lo) - 0.5 * L * (b->th - a->th);
	double ma = merMinorantMin(T, a, a, b), mb = merMinorantMin(T, b, a, b);
	lb = lb > ma ? lb : ma;
	return lb > mb ? lb : mb;
}

enum { MER_SAMPLES = SS_TUBE_SAMPLES, MER_MAX_EVALS = 2000 };
static double gMerCos[MER_SAMPLES + 1], gMerSin[MER_SAMPLES + 1];
static pthread_once_t gMerOnce = PTHREAD_ONCE_INIT;
static void merTables(void)
{
	for (int k = 0; k <= MER_SAMPLES; ++k) {
		gMerCos[k] = cos(k * (2 * SS_PI / MER_SAMPLES));
		gMerSin[k] = sin(k * (2 * SS_PI / MER_SAMPLES));
	}
}

/* General search (any convex S): 1 apart with r filled, 0 when the parts overlap or touch.
 * dist(S, T) = min over theta of f(theta) = dist(S, R(theta)), found by branch and bound
 * (certified, like circMin): 36 samples (cos and sin tabulated once), then every interval
 * whose lower bound (merLowerBound) lies below the best value by more than 1e-12 m is split,
 * at the secant root of f' when f' changes sign from - to + in it, else in the middle; new
 * angles by angle addition from the interval's start. The result is within 1e-12 m of the
 * global minimum (issue 12: the earlier 36 samples, Brent and a golden section per sampled
 * local minimum were a local search: a minimum between two samples neither of which was a
 * local minimum could be missed). A search stopped at its budget keeps the best value (an
 * upper bound, not certified) and is counted (ssGeometryStats.searchCapped). */
static int tubeGeneral(Ctx *c, const ssCvx *S, const Tube *T, PairRes *r)
{
	ssCvx cyl;
	tubeCylinder(T, &cyl);
	ssGjkResult g;
	ssCtx_Gjk(c, S, &cyl, NULL, &g);
	if (!g.overlap && g.distance > 0) {
		double ql[3];
		toLocal(T->R, T->p, g.pb, ql);
		if (hypot(ql[1], ql[2]) >= T->ri * (1 - 1e-12)) { /* nearest point is tube material */
			ssPairRes_FromGjk(&g, S, &cyl, r);
			return 1;
		}
	}
	pthread_once(&gMerOnce, merTables);
	const double L = merLipschitz(S, T);
	enum { STACK = 256 };
	const double dth = 2 * SS_PI / MER_SAMPLES;
	MerPt v[MER_SAMPLES + 1];
	ssGjkResult gBest, gk;
	ssCvx rectBest, rectK;
	int kb = 0;
	for (int k = 0; k < MER_SAMPLES; ++k) {
		if (!merEval(c, S, T, k * dth, gMerCos[k], gMerSin[k], &v[k], &gk, &rectK))
			return 0;
		if (k == 0 || v[k].f < v[kb].f) {
			kb = k;
			gBest = gk;
			rectBest = rectK;
		}
	}
	v[MER_SAMPLES] = v[0];
	v[MER_SAMPLES].th = 2 * SS_PI;
	double best = v[kb].f;
	/* intervals on a stack, the one with the lowest end value on top */
	MerPt stk[STACK][2];
	int ns = 0, ord[MER_SAMPLES];
	double lowEnd[MER_SAMPLES];
	for (int k = 0; k < MER_SAMPLES; ++k)
		lowEnd[k] = minD(v[k].f, v[k + 1].f);
	seedOrder(lowEnd, MER_SAMPLES, ord);
	for (int i = 0; i < MER_SAMPLES; ++i) {
		stk[ns][0] = v[ord[i]];
		stk[ns][1] = v[ord[i] + 1];
		++ns;
	}
	int evals = MER_SAMPLES, capped = 0;
	const int budget = gSearchBudget > 0 ? gSearchBudget : MER_MAX_EVALS;
	while (ns > 0) {
		--ns;
		MerPt a = stk[ns][0], b = stk[ns][1];
		const double w = b.th - a.th;
		/* GJK stops when its bounds agree to 1e-12 m + 1e-12 d, so a value's own minorant
		 * can lie that far below it: the certificate is to 2e-12 (1 + d) m */
		if (merLowerBound(T, L, &a, &b) >= best - 2e-12 * (1 + best) || w < 1e-13)
			continue;
		if (evals >= budget || ns + 2 > STACK) {
			capped = 1;
			continue;
		}
		double t = 0.5;
		if (a.df < 0 && b.df > 0) {
			t = -a.df / (b.df - a.df);
			t = t < 0.05 ? 0.05 : (t > 0.95 ? 0.95 : t);
		}
		double cd, sd;
		smallCosSin(t * w, &cd, &sd);
		MerPt m;
		if (!merEval(c, S, T, a.th + t * w, a.ct * cd - a.st * sd, a.st * cd + a.ct * sd, &m, &gk, &rectK))
			return 0;
		++evals;
		if (m.f < best) {
			best = m.f;
			gBest = gk;
			rectBest = rectK;
		}
		if (a.f < b.f) {
			stk[ns][0] = m, stk[ns][1] = b, ++ns;
			stk[ns][0] = a, stk[ns][1] = m, ++ns;
		} else {
			stk[ns][0] = a, stk[ns][1] = m, ++ns;
			stk[ns][0] = m, stk[ns][1] = b, ++ns;
		}
	}
	if (capped)
		c->st->searchCapped++;
	ssPairRes_FromGjk(&gBest, S, &rectBest, r);
	return 1;
}

static int tubeClear(Ctx *c, const ssCvx *S, const Tube *T, PairRes *r, int wantDepth);

/* S moved by s along n: its exact clearance from T when apart (> 0), else 0. */
static double tubeGapAt(Ctx *c, const ssCvx *S, const Tube *T, const double n[3], double s)
{
	ssCvx m = *S;
	for (int k = 0; k < 3; ++k)
		m.p[k] += s * n[k];
	PairRes r;
	return tubeClear(c, &m, T, &r, 0) ? r.dist : 0.0;
}

/* Escape along unit n: the smallest s (to 2e-11 m + 1e-9 s, apart side) with S + s n apart
 * from T, searched up to cap; HUGE_VAL when still overlapping at cap. The apart side's
 * exact clearance guides the search: the clearance g(s) is 1-Lipschitz in s, so the root is
 * at most s - g(s) (reached when the contact normal is along n) and S is apart above it; a
 * secant through two apart values predicts the root more closely. A prediction that lands in
 * overlap becomes the lower end, and the next test is just above it (a good prediction ends
 * the search there); a second overlap in a row bisects. Every s returned was tested apart. */
static double escapeAlong(Ctx *c, const ssCvx *S, const Tube *T, const double n[3], double cap, double start)
{
	double lo = 0, hi = start;
	if (hi > cap) hi = cap;
	double g;
	while (!((g = tubeGapAt(c, S, T, n, hi)) > 0)) {
		if (hi >= cap)
			return HUGE_VAL;
		lo = hi;
		hi = fmin(2 * hi, cap);
	}
	double hiPrev = -1, gPrev = 0;
	int overlaps = 0;
	for (int it = 0; it < 200; ++it) {
		const double tol = 2e-11 + 1e-9 * hi;
		if (hi - lo <= tol)
			break;
		double tryS = hi - g;
		if (overlaps == 1)
			tryS = lo + tol;
		else if (overlaps >= 2)
			tryS = 0.5 * (lo + hi);
		else if (hiPrev > hi && gPrev > g) {
			double sec = hi - g * (hiPrev - hi) / (gPrev - g);
			if (sec < tryS)
				tryS = sec;
		}
		if (hi - tryS < tol)
			tryS = hi - tol;
		if (!(tryS > lo && tryS < hi))
			tryS = 0.5 * (lo + hi);
		double gt = tubeGapAt(c, S, T, n, tryS);
		if (gt > 0) {
			hiPrev = hi, gPrev = g;
			hi = tryS, g = gt;
			overlaps = 0;
		} else {
			lo = tryS;
			++overlaps;
		}
	}
	return hi;
}

/* Penetration depth of S into the tube as the shortest escape: the smallest translation s
 * along a candidate direction n after which the parts are apart (bisection on the exact
 * apart test above, to 1e-12 m + 1e-10 s, keeping the apart side). Every such s is a real
 * separating translation (>= the penetration depth, >= any point's depth), and along a
 * direction with a component along the contact normal it tends to 0 at first touch:
 * continuous through zero. Candidates: radially in and out at the azimuth of S's widest
 * point, axially out either way, and for each tube rim circle reaching into S the escape
 * of its deepest point (S's own surface normal there). Normal: from S to the tube. */
static void escapeDepth(Ctx *c, const ssCvx *S, const Tube *T, PairRes *r)
{
	double dirs[24][3];
	int nd = 0;
	double a[3] = {T->R[0][0], T->R[1][0], T->R[2][0]}, bestTh, u[3];
	boreGmax(S, T, &bestTh);
	for (int k = 0; k < 3; ++k)
		u[k] = cos(bestTh) * T->R[k][1] + sin(bestTh) * T->R[k][2];
	/* in the meridian plane of the widest point: radially in and out, axially either way and
	 * the diagonals between (edge against edge at the tube's end) */
	for (int q = 0; q < 8; ++q) {
		double phi = 2 * SS_PI * q / 8, cr = cos(phi), ca = sin(phi);
		for (int k = 0; k < 3; ++k)
			dirs[nd][k] = -cr * u[k] + ca * a[k];
		++nd;
	}
	double size = 2 * (hypot(T->ro, T->h) + hypot(fmax(S->a, S->b), S->h) + 1);
	/* only the shortest escape of the candidates is kept, so each later candidate is first
	 * tested at the best length so far: one apart test when it cannot beat it */
	double best = HUGE_VAL, bn[3];
	memcpy(bn, dirs[0], sizeof bn);
	for (int i = 0; i < nd; ++i) {
		double sv = best < HUGE_VAL ? escapeAlong(c, S, T, dirs[i], best, best) : escapeAlong(c, S, T, dirs[i], size, 1e-4);
		if (sv < best) {
			best = sv;
			memcpy(bn, dirs[i], sizeof bn);
		}
	}
	/* then a pattern search over the direction from the best candidate (the escape has
	 * several local minima over directions, one per contact feature: the candidates pick the
	 * basin): four neighbours at steps 0.2 rad halved down to 1.6e-3 rad; a neighbour only
	 * counts when it escapes in less than the best so far (capped: cheap when it cannot) */
	if (best > 0 && best < HUGE_VAL) {
		double cur = best, cn[3];
		memcpy(cn, bn, sizeof cn);
		for (double step = 0.2; step > 1e-3; step *= 0.5) {
			for (int rep = 0; rep < 8; ++rep) {
				/* tangent axes from the tube's frame (not the world's): frame-invariant */
				double t1[3], t2[3], ref[3];
				int axis = fabs(dot3(cn, a)) > 0.8 ? 1 : 0;
				for (int k = 0; k < 3; ++k)
					ref[k] = T->R[k][axis];
				t1[0] = cn[1] * ref[2] - cn[2] * ref[1];
				t1[1] = cn[2] * ref[0] - cn[0] * ref[2];
				t1[2] = cn[0] * ref[1] - cn[1] * ref[0];
				unitOr(t1, kUnitX);
				t2[0] = cn[1] * t1[2] - cn[2] * t1[1];
				t2[1] = cn[2] * t1[0] - cn[0] * t1[2];
				t2[2] = cn[0] * t1[1] - cn[1] * t1[0];
				int improved = 0;
				double nb[3] = {0, 0, 0};
				for (int q = 0; q < 4; ++q) {
					double ca = q == 0 ? 1 : (q == 1 ? -1 : 0), sa = q == 2 ? 1 : (q == 3 ? -1 : 0), n[3];
					for (int k = 0; k < 3; ++k)
						n[k] = cn[k] + step * (ca * t1[k] + sa * t2[k]);
					unitOr(n, kUnitX);
					double s1 = escapeAlong(c, S, T, n, cur, 0.5 * cur);
					if (s1 < cur) {
						cur = s1;
						memcpy(nb, n, sizeof nb);
						improved = 1;
					}
				}
				if (!improved)
					break;
				memcpy(cn, nb, sizeof cn);
			}
		}
		if (cur < best) {
			best = cur;
			memcpy(bn, cn, sizeof bn);
		}
	}
	if (best == HUGE_VAL)
		best = 0;
	double nST[3] = {-bn[0], -bn[1], -bn[2]}, sp[3], pos[3];
	ssCvx_Support(S, nST, sp);
	for (int k = 0; k < 3; ++k)
		pos[k] = sp[k] - 0.5 * best * nST[k];
	ssPairRes_FromDepth(best, nST, pos, r);
}

/* A sphere against a tube, closed form for every pose: the distance from any set to a
 * sphere is the distance from the set to its centre less the radius, and the distance from
 * the centre to the tube is the 2-D distance from its (z, rho) to the meridian rectangle
 * |z| <= h, ri <= rho <= ro. Returns 1 apart (r filled, exact), 2 when they overlap or touch
 * (that distance <= the radius: the tube point nearest the centre is in the sphere). On the
 * axis every azimuth is nearest: the tube frame's y axis is taken (frame-invariant). */
static int sphereTube(const ssCvx *S, const Tube *T, PairRes *r)
{
	double l[3];
	toLocal(T->R, T->p, S->p, l);
	const double rho = hypot(l[1], l[2]), ey = rho > 0 ? l[1] / rho : 1, ez = rho > 0 ? l[2] / rho : 0;
	const double zq = l[0] < -T->h ? -T->h : (l[0] > T->h ? T->h : l[0]);
	const double rq = rho < T->ri ? T->ri : (rho > T->ro ? T->ro : rho);
	const double dz = l[0] - zq, dr = rho - rq, dc = sqrt(dz * dz + dr * dr);
	if (!(dc > S->a))
		return 2;
	double ql[3] = {zq, rq * ey, rq * ez}, qw[3], pa[3];
	tubeToWorld(T, ql, qw);
	for (int k = 0; k < 3; ++k)
		pa[k] = S->p[k] + S->a * (qw[k] - S->p[k]) / dc;
	ssPairRes_FromPoints(pa, qw, dc - S->a, r);
	return 1;
}

/* Clearance of convex S against tube T: 1 apart (r: exact distance, points, normal S -> T);
 * 0 overlapping or touching (r: the depth when wantDepth, else only r->dist = 0). */
static int tubeClear(Ctx *c, const ssCvx *S, const Tube *T, PairRes *r, int wantDepth)
{
	int k = 0;
	if (gTubeFastPaths) {
		if (S->kind == SS_CVX_SPHERE)
			k = sphereTube(S, T, r);
		else if (isRevolution(S))
			k = sorTube(c, S, T, r);
		else
			k = cvxTubeBore(c, S, T, r);
		if (k != 0)
			++*(isRevolution(S) || S->kind == SS_CVX_SPHERE ? &c->st->tubeSor : &c->st->tubeBore);
	}
	if (k == 0) {
		c->st->tubeGeneral++;
		k = tubeGeneral(c, S, T, r) ? 1 : 2;
	}
	if (k == 1)
		return 1;
	if (wantDepth) {
		c->st->tubeDepth++;
		escapeDepth(c, S, T, r);
	}
	else
		r->dist = 0;
	return 0;
}

void ssTube_ConvexClear(Ctx *c, const ssCvx *S, const Tube *T, PairRes *r) { tubeClear(c, S, T, r, 1); }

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

void ssTube_TubeClear(Ctx *c, const Tube *A, const Tube *B, double cutoff, PairRes *r)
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
		ssTube_ConvexClear(c, &w, B, &t);
		if (t.dist < r->dist)
			*r = t;
	}
}
