/*
 * Exact, certified clearance of a solid of revolution S (frustum, cone, cylinder) against a
 * tube T: the test oracle of test_oracle.c (issue 12). Shares no code with core/src/contact
 * (only <math.h> and the types of sor_oracle.h); checked itself against closed forms and
 * against the dense brute force of sor_oracle.h.
 *
 * Reduction. Every point of T's boundary lies on an edge of one of T's meridian rectangles
 * R(theta) = {axial z in [-H, H], radius rho in [ri, ro], azimuth theta}: the inner wall
 * (rho = ri), the outer wall (rho = ro) and the two end annuli (z = -H, z = +H), each a
 * straight segment for a fixed theta. With F the signed distance to S (closed form: the 2-D
 * distance to S's meridian trapezoid; convex in 3-D, since S is convex),
 *
 *     m = min over theta in [0, 2 pi) and the four edges k of  g_k(theta),
 *     g_k(theta) = min over the segment E_k(theta) of F,
 *
 * is the exact distance when S and T are apart (the nearest point of T to S is on T's
 * boundary) and, when the boundaries cross, minus the depth in S of T's deepest boundary
 * point (a lower bound of the penetration depth: S must move at least that far). The
 * remaining overlap, S wholly inside T's material, is told by S's centre (checked).
 *
 * Inner problem (one segment): F is convex along it; its minimum is bracketed by the sign of
 * the directional derivative and found by regula falsi (Illinois) to 1e-14 m in the segment
 * parameter. Outer problem (theta): branch and bound with a certified lower bound. F is
 * convex, so every evaluated point y_e with subgradient n_e gives F(y) >= F_e + n_e.(y - y_e)
 * for every y; at the end of the inner solve the two bracketing subgradients are combined
 * (weights making the derivative along the segment zero), so the minorant K + m.y is exact to
 * round-off on the whole segment at theta_e. For another theta the minimum of K + m.y over
 * E_k(theta) is closed form: a wall gives K - H |m_z| + rho_k c(theta), an annulus at z_k
 * K + m_z z_k + (c >= 0 ? ri c : ro c), with c(theta) = m_y cos(theta) + m_w sin(theta). Both
 * increase with c, so their minimum over an interval of theta is at the interval's smallest
 * c (closed form). That bound droops like the circle away from the minorant's plane and
 * cannot settle a nearly constant g (a nearly coaxial nozzle); a Lipschitz bound can: turning
 * T's boundary by delta about T's axis is turning S by -delta, and S is the same after a turn
 * about its own axis, so S moves by the rigid motion R_T(-delta) R_S(delta), whose points move
 * at most L |delta|, L = |e_T - a| (R_S + |c_perp|) + |c_perp| (a, c: S's axis, either sign, and centre,
 * c_perp its distance from T's axis, R_S S's radius about c; the velocity of that motion is
 * (e_T - a) x (x - p) + a x (c - p) with p T's axis point level with c). A signed distance
 * changes by at most the displacement, so |g_k(theta + delta) - g_k(theta)| <= L |delta| and
 * g >= (g(a) + g(b)) / 2 - L (b - a) / 2 on [a, b]: exact for a coaxial S (L = 0).
 * An interval [a, b] is discarded when the largest of its bounds is
 * not below the best value found less ORX_EPS: the returned value is within ORX_EPS of the
 * minimum and never below it (it is F at a real point of T's boundary).
 *
 * Frames: world = R local + c; local x is the axis (as in sor_oracle.h).
 */
#ifndef SS_TEST_SOR_EXACT_H
#define SS_TEST_SOR_EXACT_H

#include <math.h>

#include "sor_oracle.h"

#define ORX_EPS 1e-13    /**< certified gap of the branch and bound, m */
#define ORX_BUDGET 20000 /**< segment solves per call; reaching it is counted as a failure */

static long orx_budgetHits = 0; /* calls that stopped at ORX_BUDGET (the test fails on any) */
static long orx_solves = 0;     /* segment solves, for the cost figure */

typedef struct orxFrame {
	double a[3], c[3]; /* S's axis (unit) and centre in T's frame */
	double rb, rf, h, ri, ro, H;
	double L; /* Lipschitz constant of every g_k in theta (see the top) */
} orxFrame;

static inline void orx_frame(const orSolid *S, const orTube *T, orxFrame *F)
{
	double dc[3] = {S->c[0] - T->c[0], S->c[1] - T->c[1], S->c[2] - T->c[2]};
	for (int i = 0; i < 3; ++i) {
		F->c[i] = T->R[0][i] * dc[0] + T->R[1][i] * dc[1] + T->R[2][i] * dc[2];
		F->a[i] = T->R[0][i] * S->R[0][0] + T->R[1][i] * S->R[1][0] + T->R[2][i] * S->R[2][0];
	}
	F->rb = S->rb;
	F->rf = S->rf;
	F->h = S->h;
	F->ri = T->ri;
	F->ro = T->ro;
	F->H = T->H;
	double cperp = sqrt(F->c[1] * F->c[1] + F->c[2] * F->c[2]);
	/* S's axis either way round (S is the same after a turn about -a as about a) */
	double ax = fabs(F->a[0]), axisGap = sqrt((1 - ax) * (1 - ax) + F->a[1] * F->a[1] + F->a[2] * F->a[2]);
	double rmax = S->rb > S->rf ? S->rb : S->rf, RS = sqrt(S->h * S->h + rmax * rmax);
	F->L = axisGap * (RS + cperp) + cperp;
}

/* Signed distance from y (T frame) to S and a subgradient g (unit). In S's meridian plane
 * (u along the axis, r from it) S is the trapezoid (-h, 0) (-h, rb) (h, rf) (h, 0), whose
 * edge on the axis is no boundary; the nearest boundary point lies in y's own meridian
 * half-plane (rotating a boundary point about the axis into it brings it closer). */
static inline double orx_sd(const orxFrame *F, const double y[3], double g[3])
{
	double d[3] = {y[0] - F->c[0], y[1] - F->c[1], y[2] - F->c[2]};
	double u = d[0] * F->a[0] + d[1] * F->a[1] + d[2] * F->a[2];
	double w[3] = {d[0] - u * F->a[0], d[1] - u * F->a[1], d[2] - u * F->a[2]};
	double r = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
	const double P[4][2] = {{-F->h, 0}, {-F->h, F->rb}, {F->h, F->rf}, {F->h, 0}};
	double best2 = HUGE_VAL, qu = 0, qr = 0;
	int edge = 0;
	for (int k = 0; k < 3; ++k) {
		double ex = P[k + 1][0] - P[k][0], ey = P[k + 1][1] - P[k][1], l2 = ex * ex + ey * ey;
		double t = l2 > 0 ? ((u - P[k][0]) * ex + (r - P[k][1]) * ey) / l2 : 0;
		t = t < 0 ? 0 : (t > 1 ? 1 : t);
		double pu = P[k][0] + t * ex, pr = P[k][1] + t * ey, du = u - pu, dr = r - pr, e2 = du * du + dr * dr;
		if (e2 < best2) {
			best2 = e2;
			qu = pu;
			qr = pr;
			edge = k;
		}
	}
	double dist = sqrt(best2);
	int inside = fabs(u) <= F->h && r <= F->rb + (F->rf - F->rb) * (u + F->h) / (2 * F->h);
	double gu, gr;
	if (dist > 1e-300) {
		gu = (u - qu) / dist;
		gr = (r - qr) / dist;
		if (inside) {
			gu = -gu;
			gr = -gr;
		}
	} else { /* on the boundary: the edge's outward normal */
		if (edge == 0) {
			gu = -1;
			gr = 0;
		} else if (edge == 2) {
			gu = 1;
			gr = 0;
		} else {
			double nu = -(F->rf - F->rb), nr = 2 * F->h, nl = sqrt(nu * nu + nr * nr);
			gu = nu / nl;
			gr = nr / nl;
		}
	}
	double er[3];
	if (r > 1e-300) {
		er[0] = w[0] / r;
		er[1] = w[1] / r;
		er[2] = w[2] / r;
	} else { /* on the axis: any radial direction (each is a subgradient's) */
		double t[3] = {fabs(F->a[0]) < 0.9 ? 1 : 0, fabs(F->a[0]) < 0.9 ? 0 : 1, 0};
		double p = t[0] * F->a[0] + t[1] * F->a[1];
		for (int i = 0; i < 3; ++i)
			er[i] = t[i] - p * F->a[i];
		double n = sqrt(er[0] * er[0] + er[1] * er[1] + er[2] * er[2]);
		for (int i = 0; i < 3; ++i)
			er[i] /= n;
	}
	for (int i = 0; i < 3; ++i)
		g[i] = gu * F->a[i] + gr * er[i];
	return inside ? -dist : dist;
}

/* One segment's solve: F's minimum over y0 + t dir, t in [0, len] (fval, at point y), and a
 * linear minorant F(x) >= K + m.x (all x) with m.dir = 0 up to round-off. */
typedef struct orxSolve {
	double f, y[3], m[3], K;
} orxSolve;

static inline void orx_segment(const orxFrame *F, const double y0[3], const double dir[3], double len, orxSolve *out)
{
	typedef struct {
		double t, f, d, g[3], y[3];
	} Pt;
	++orx_solves;
#define ORX_EVAL(P, T)                                                    \
	do {                                                                  \
		(P).t = (T);                                                      \
		for (int i_ = 0; i_ < 3; ++i_)                                    \
			(P).y[i_] = y0[i_] + (T)*dir[i_];                             \
		(P).f = orx_sd(F, (P).y, (P).g);                                  \
		(P).d = (P).g[0] * dir[0] + (P).g[1] * dir[1] + (P).g[2] * dir[2]; \
	} while (0)
	Pt lo, hi, e;
	ORX_EVAL(lo, 0.0);
	const Pt *one = NULL;
	if (lo.d >= 0)
		one = &lo; /* convex, non-decreasing from t = 0: the minimum is there */
	else {
		ORX_EVAL(hi, len);
		if (hi.d <= 0)
			one = &hi;
	}
	if (one) {
		out->f = one->f;
		for (int i = 0; i < 3; ++i) {
			out->y[i] = one->y[i];
			out->m[i] = one->g[i];
		}
		out->K = one->f - (one->g[0] * one->y[0] + one->g[1] * one->y[1] + one->g[2] * one->y[2]);
		return;
	}
	/* lo.d < 0 < hi.d: regula falsi on the derivative with the Illinois halving; every
	 * fourth step a bisection (the derivative jumps where F has a kink inside S) */
	double dlo = lo.d, dhi = hi.d;
	int side = 0;
	for (int it = 0; it < 200 && hi.t - lo.t > 1e-14; ++it) {
		double t = (it % 4 == 3) ? 0.5 * (lo.t + hi.t) : lo.t + (hi.t - lo.t) * (-dlo) / (dhi - dlo);
		if (!(t > lo.t && t < hi.t))
			t = 0.5 * (lo.t + hi.t);
		ORX_EVAL(e, t);
		if (e.d == 0) {
			lo = hi = e;
			break;
		}
		if (e.d < 0) {
			lo = e;
			dlo = e.d;
			if (side == -1)
				dhi *= 0.5;
			side = -1;
		} else {
			hi = e;
			dhi = e.d;
			if (side == 1)
				dlo *= 0.5;
			side = 1;
		}
	}
#undef ORX_EVAL
	const Pt *b = lo.f <= hi.f ? &lo : &hi;
	out->f = b->f;
	for (int i = 0; i < 3; ++i)
		out->y[i] = b->y[i];
	/* the convex combination of the two ends' minorants with zero derivative along dir */
	double lam = (hi.d - lo.d) > 0 ? hi.d / (hi.d - lo.d) : 0.5;
	double Klo = lo.f - (lo.g[0] * lo.y[0] + lo.g[1] * lo.y[1] + lo.g[2] * lo.y[2]);
	double Khi = hi.f - (hi.g[0] * hi.y[0] + hi.g[1] * hi.y[1] + hi.g[2] * hi.y[2]);
	for (int i = 0; i < 3; ++i)
		out->m[i] = lam * lo.g[i] + (1 - lam) * hi.g[i];
	out->K = lam * Klo + (1 - lam) * Khi;
}

/* An edge's value at azimuth theta (cos ct, sin st), with its bound's constants. */
typedef struct orxVal {
	double th, f, y[3];
	double K, my, mw; /* lower bound of the edge's minimum at any theta: K + psi(my cos + mw sin) */
	double slope;     /* the minorant's derivative in theta at th (for the split point) */
} orxVal;

static inline void orx_edge(const orxFrame *F, int k, double th, double ct, double st, orxVal *v)
{
	double y0[3], dir[3], len;
	if (k < 2) { /* walls: rho = ri (k = 0) or ro (1), z from -H to H */
		double rho = k == 0 ? F->ri : F->ro;
		y0[0] = -F->H;
		y0[1] = rho * ct;
		y0[2] = rho * st;
		dir[0] = 1;
		dir[1] = dir[2] = 0;
		len = 2 * F->H;
	} else { /* end annuli: z = -H (k = 2) or +H (3), rho from ri to ro */
		y0[0] = k == 2 ? -F->H : F->H;
		y0[1] = F->ri * ct;
		y0[2] = F->ri * st;
		dir[0] = 0;
		dir[1] = ct;
		dir[2] = st;
		len = F->ro - F->ri;
	}
	orxSolve s;
	orx_segment(F, y0, dir, len, &s);
	v->th = th;
	v->f = s.f;
	for (int i = 0; i < 3; ++i)
		v->y[i] = s.y[i];
	v->my = s.m[1];
	v->mw = s.m[2];
	v->K = k < 2 ? s.K - F->H * fabs(s.m[0]) : s.K + s.m[0] * y0[0];
	double rho = sqrt(s.y[1] * s.y[1] + s.y[2] * s.y[2]);
	v->slope = rho * (-s.m[1] * st + s.m[2] * ct);
}

/* lower bound of edge k's minimum over theta in [a, b] from the value v */
static inline double orx_bound(const orxFrame *F, int k, const orxVal *v, double a, double b)
{
	double A = sqrt(v->my * v->my + v->mw * v->mw);
	double cmin;
	if (A == 0)
		cmin = 0;
	else {
		double al = atan2(v->mw, v->my), lowest = al + 3.14159265358979323846; /* cos(theta - al) = -1 */
		double twoPi = 2 * 3.14159265358979323846;
		lowest -= twoPi * floor((lowest - a) / twoPi); /* into [a, a + 2 pi) */
		if (lowest <= b)
			cmin = -A;
		else {
			double ca = A * cos(a - al), cb = A * cos(b - al);
			cmin = ca < cb ? ca : cb;
		}
	}
	double psi = k == 0 ? F->ri * cmin : (k == 1 ? F->ro * cmin : (cmin >= 0 ? F->ri * cmin : F->ro * cmin));
	return v->K + psi;
}

/** The exact signed clearance of S against T (see the top of this file): apart, the distance
 *  (within ORX_EPS, never below it); overlapping, minus the depth in S of T's deepest
 *  boundary point, or of S's centre in T when S lies wholly in T's material. signOnly: stop
 *  as soon as the sign is certain (then an overlap returns some value <= 0 and an apart pose
 *  a value > 0 that need not be the minimum). where: T's boundary point reached (world). */
static inline double orx_clearanceEx(const orSolid *S, const orTube *T, int signOnly, double where[3])
{
	enum { N0 = 12, STACK = 4096 };
	const double twoPi = 2 * 3.14159265358979323846;
	orxFrame F;
	orx_frame(S, T, &F);
	typedef struct {
		int k;
		orxVal a, b;
	} Iv;
	static Iv stack[STACK]; /* the tests are single-threaded */
	int top = 0;
	double best = HUGE_VAL, by[3] = {0, 0, 0};
	long solves0 = orx_solves;
	orxVal first[4], prev[4];
	for (int j = 0; j <= N0; ++j) {
		double th = twoPi * j / N0;
		for (int k = 0; k < 4; ++k) {
			orxVal v;
			if (j == N0) {
				v = first[k];
				v.th = twoPi;
			} else {
				orx_edge(&F, k, th, cos(th), sin(th), &v);
				if (v.f < best) {
					best = v.f;
					for (int i = 0; i < 3; ++i)
						by[i] = v.y[i];
				}
			}
			if (j == 0)
				first[k] = v;
			else {
				stack[top].k = k;
				stack[top].a = prev[k];
				stack[top].b = v;
				++top;
			}
			prev[k] = v;
		}
	}
	int capped = 0;
	while (top > 0 && !(signOnly && best <= 0)) {
		Iv iv = stack[--top];
		double lb = fmax(orx_bound(&F, iv.k, &iv.a, iv.a.th, iv.b.th), orx_bound(&F, iv.k, &iv.b, iv.a.th, iv.b.th));
		lb = fmax(lb, 0.5 * (iv.a.f + iv.b.f) - 0.5 * F.L * (iv.b.th - iv.a.th));
		if (lb >= best - ORX_EPS || (signOnly && lb > 0))
			continue;
		if (orx_solves - solves0 > ORX_BUDGET || top + 2 > STACK) {
			capped = 1;
			break;
		}
		/* split at the root of the minorants' slopes when they bracket one, else halve */
		double a = iv.a.th, b = iv.b.th, w = b - a, m = 0.5 * (a + b);
		if (iv.a.slope < 0 && iv.b.slope > 0) {
			double s = a + w * (-iv.a.slope) / (iv.b.slope - iv.a.slope);
			if (s > a + 0.02 * w && s < b - 0.02 * w)
				m = s;
		}
		orxVal v;
		orx_edge(&F, iv.k, m, cos(m), sin(m), &v);
		if (v.f < best) {
			best = v.f;
			for (int i = 0; i < 3; ++i)
				by[i] = v.y[i];
		}
		stack[top].k = iv.k;
		stack[top].a = iv.a;
		stack[top].b = v;
		++top;
		stack[top].k = iv.k;
		stack[top].a = v;
		stack[top].b = iv.b;
		++top;
	}
	if (capped)
		++orx_budgetHits;
	if (where)
		for (int i = 0; i < 3; ++i)
			where[i] = T->R[i][0] * by[0] + T->R[i][1] * by[1] + T->R[i][2] * by[2] + T->c[i];
	if (best > 0) {
		/* T's boundary misses S: apart unless S lies wholly in T's material */
		double sc = or_pointTube(T, S->c);
		if (sc < 0) {
			if (where)
				for (int i = 0; i < 3; ++i)
					where[i] = S->c[i];
			return sc;
		}
	}
	return best;
}

static inline double orx_clearance(const orSolid *S, const orTube *T, double where[3])
{
	return orx_clearanceEx(S, T, 0, where);
}

/** Smallest translation along unit n (bisection to 1e-11 m + 1e-3 of it, on the apart side)
 *  after which S and T are apart: an upper bound of the penetration depth. smax: search
 *  limit; HUGE_VAL when S still overlaps at smax. */
static inline double orx_escape(const orSolid *S, const orTube *T, const double n[3], double s0, double smax)
{
	double lo = 0, hi = s0 > 1e-9 ? s0 : 1e-9;
	for (;;) {
		orSolid m = or_moved(S, n, hi);
		if (orx_clearanceEx(&m, T, 1, 0) > 0)
			break;
		lo = hi;
		hi *= 2;
		if (hi > smax)
			return HUGE_VAL;
	}
	while (hi - lo > 1e-11 + 1e-3 * hi) {
		double mid = 0.5 * (lo + hi);
		orSolid m = or_moved(S, n, mid);
		if (orx_clearanceEx(&m, T, 1, 0) > 0)
			hi = mid;
		else
			lo = mid;
	}
	return hi;
}

#endif
