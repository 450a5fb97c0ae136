/*
 * Independent clearance oracle for a solid of revolution (frustum, cone, cylinder) against a
 * tube (issue 12). Shares no code with core/src/contact: only <math.h>.
 *
 * Exactness argument. The tube T is axisymmetric, so the nearest tube point to a point x lies
 * in x's meridian half-plane, and dist(x, T) is the 2-D distance from (z, rho) (axial position
 * and radius of x in the tube frame) to the tube's cross-section rectangle
 * [-H, H] x [ri, ro] (signed: negative inside, minus the distance to the rectangle's
 * boundary). For a solid S disjoint from T, dist(S, T) = min over S's surface of dist(x, T)
 * (an interior point of S can always move towards T inside S). The oracle minimises that
 * 2-D point distance over S's surface (lateral face and both end discs, parameters
 * (u, azimuth)): a dense grid, then a clamped compass search from every grid local minimum
 * down to 1e-13 in the parameters. When S's surface dips into T the minimum is negative:
 * minus the deepest surface point's depth (a lower bound of the penetration depth).
 *
 * Likewise the distance from a point to S is the 2-D distance to S's meridian trapezoid
 * (used for the tube's rim circles inside S: a second lower bound of the depth).
 *
 * Frames: world = R * local + c for both solids; local x is the axis. S: radius rb at
 * x = -h (back), rf at x = +h (front). T: inner radius ri, outer ro, |x| <= H.
 */
#ifndef SS_TEST_SOR_ORACLE_H
#define SS_TEST_SOR_ORACLE_H

#include <math.h>

typedef struct orSolid {
	double rb, rf, h;     /**< back radius (x = -h), front radius (x = +h), half length, m */
	double R[3][3], c[3]; /**< pose: world = R local + c */
} orSolid;

typedef struct orTube {
	double ri, ro, H;     /**< inner, outer radius, half length, m */
	double R[3][3], c[3];
} orTube;

/* world point -> local axial coordinate and radius */
static inline void or_local(const double R[3][3], const double c[3], const double x[3], double *ax, double *rad)
{
	double d[3] = {x[0] - c[0], x[1] - c[1], x[2] - c[2]}, l[3];
	for (int i = 0; i < 3; ++i)
		l[i] = R[0][i] * d[0] + R[1][i] * d[1] + R[2][i] * d[2];
	*ax = l[0];
	*rad = sqrt(l[1] * l[1] + l[2] * l[2]);
}

/** Signed distance from world point x to the tube: > 0 outside, < 0 inside. */
static inline double or_pointTube(const orTube *T, const double x[3])
{
	double z, rho;
	or_local(T->R, T->c, x, &z, &rho);
	double dz = fabs(z) - T->H, din = T->ri - rho, dout = rho - T->ro;
	if (dz <= 0 && din <= 0 && dout <= 0) {
		double m = dz > din ? dz : din;
		return m > dout ? m : dout;
	}
	double ex = dz > 0 ? dz : 0, er = din > dout ? din : dout;
	if (er < 0)
		er = 0;
	return sqrt(ex * ex + er * er); /* metres: no overflow; hypot costs several times more */
}

/* distance from (px, py) to the segment (ax, ay)-(bx, by) */
static inline double or_segDist(double px, double py, double ax, double ay, double bx, double by)
{
	double ex = bx - ax, ey = by - ay, l2 = ex * ex + ey * ey;
	double t = l2 > 0 ? ((px - ax) * ex + (py - ay) * ey) / l2 : 0;
	t = t < 0 ? 0 : (t > 1 ? 1 : t);
	double qx = px - ax - t * ex, qy = py - ay - t * ey;
	return sqrt(qx * qx + qy * qy);
}

/** Signed distance from world point x to the solid of revolution S (2-D, its trapezoid). */
static inline double or_pointSolid(const orSolid *S, const double x[3])
{
	double u, r;
	or_local(S->R, S->c, x, &u, &r);
	double h = S->h, rb = S->rb, rf = S->rf;
	double dBack = or_segDist(u, r, -h, 0, -h, rb), dSide = or_segDist(u, r, -h, rb, h, rf),
	       dFront = or_segDist(u, r, h, rf, h, 0);
	double d = dBack < dSide ? dBack : dSide;
	d = d < dFront ? d : dFront;
	int inside = fabs(u) <= h && r <= rb + (rf - rb) * (u + h) / (2 * h);
	return inside ? -d : d;
}

/* Surface point of S: face 0 lateral (u in [-1, 1] along the axis), 1 back disc, 2 front disc
 * (u in [0, 1] radial fraction); v azimuth. */
static inline void or_surfCS(const orSolid *S, int face, double u, double cv, double sv, double x[3])
{
	double ax, r;
	if (face == 0) {
		ax = u * S->h;
		r = S->rb + (S->rf - S->rb) * 0.5 * (u + 1);
	} else {
		ax = face == 1 ? -S->h : S->h;
		r = u * (face == 1 ? S->rb : S->rf);
	}
	double l[3] = {ax, r * cv, r * sv};
	for (int i = 0; i < 3; ++i)
		x[i] = S->R[i][0] * l[0] + S->R[i][1] * l[1] + S->R[i][2] * l[2] + S->c[i];
}
static inline void or_surf(const orSolid *S, int face, double u, double v, double x[3])
{
	or_surfCS(S, face, u, cos(v), sin(v), x);
}

static inline double or_surfDist(const orSolid *S, const orTube *T, int face, double u, double v)
{
	double x[3];
	or_surf(S, face, u, v, x);
	return or_pointTube(T, x);
}

/* clamped compass search of f(face, u, v) from (u, v) with initial steps (du, dv) */
static inline double or_refine(const orSolid *S, const orTube *T, int face, double *u, double *v, double du,
                               double dv, double f)
{
	const double ulo = face == 0 ? -1 : 0, uhi = 1;
	static const int dirs[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
	while (du > 1e-13 || dv > 1e-13) {
		int moved = 0;
		for (int k = 0; k < 8; ++k) {
			double un = *u + dirs[k][0] * du, vn = *v + dirs[k][1] * dv;
			un = un < ulo ? ulo : (un > uhi ? uhi : un);
			double fn = or_surfDist(S, T, face, un, vn);
			if (fn < f) {
				f = fn;
				*u = un;
				*v = vn;
				moved = 1;
				break;
			}
		}
		if (!moved) {
			du *= 0.5;
			dv *= 0.5;
		}
	}
	return f;
}

/* Min over S's surface of the signed point distance to T. *where (optional) receives the
 * minimising surface point. Every grid local minimum is refined, lowest first, unless its
 * cell cannot hold a value below the best found: the point distance is 1-Lipschitz and a
 * surface point moves at most `reach` (half the cell's diagonal on S, in metres) from its
 * nearest grid node, so no value in the cell is below g - reach; a minimum whose grid value
 * exceeds the best by more than 2 reach (the cells of a refined minimum's basin cover its
 * neighbours) is skipped. */
static inline double or_surfaceMin(const orSolid *S, const orTube *T, double where[3])
{
	enum { NV = 72, NU_SIDE = 16, NU_DISC = 6, MAXC = 24 };
	static double cv[NV], sv[NV];
	static int tab = 0;
	if (!tab) { /* the tests are single-threaded */
		for (int j = 0; j < NV; ++j) {
			cv[j] = cos(j * (2 * 3.14159265358979323846 / NV));
			sv[j] = sin(j * (2 * 3.14159265358979323846 / NV));
		}
		tab = 1;
	}
	double best = HUGE_VAL;
	int bf = 0;
	double bu = 0, bv = 0;
	const double rmax = S->rb > S->rf ? S->rb : S->rf;
	for (int face = 0; face < 3; ++face) {
		int nu = face == 0 ? NU_SIDE : NU_DISC;
		double ulo = face == 0 ? -1 : 0, dU = (1 - ulo) / (nu - 1), dV = 2 * 3.14159265358979323846 / NV;
		double len = face == 0 ? sqrt(4 * S->h * S->h + (S->rf - S->rb) * (S->rf - S->rb)) : rmax;
		double reach = 0.5 * sqrt((len * dU / (1 - ulo)) * (len * dU / (1 - ulo)) + (rmax * dV) * (rmax * dV));
		static double g[NU_SIDE][NV];
		for (int i = 0; i < nu; ++i)
			for (int j = 0; j < NV; ++j) {
				double x[3];
				or_surfCS(S, face, ulo + i * dU, cv[j], sv[j], x);
				g[i][j] = or_pointTube(T, x);
			}
		/* every grid local minimum (8 neighbours, wrap in v, clamp in u) */
		int ci[NU_SIDE * NV], nc = 0;
		for (int i = 0; i < nu; ++i)
			for (int j = 0; j < NV; ++j) {
				double f = g[i][j];
				int isMin = 1;
				for (int di = -1; di <= 1 && isMin; ++di)
					for (int dj = -1; dj <= 1; ++dj) {
						int ii = i + di, jj = (j + dj + NV) % NV;
						if ((di || dj) && ii >= 0 && ii < nu && g[ii][jj] < f) {
							isMin = 0;
							break;
						}
					}
				if (isMin)
					ci[nc++] = i * NV + j;
			}
		for (int a = 1; a < nc; ++a) /* by grid value */
			for (int b = a; b > 0 && g[ci[b] / NV][ci[b] % NV] < g[ci[b - 1] / NV][ci[b - 1] % NV]; --b) {
				int t = ci[b];
				ci[b] = ci[b - 1];
				ci[b - 1] = t;
			}
		for (int k = 0, done = 0; k < nc && done < MAXC; ++k) {
			int i = ci[k] / NV, j = ci[k] % NV;
			double f = g[i][j];
			if (f - 2 * reach > best)
				break; /* sorted: no later minimum can beat best */
			++done;
			double u = ulo + i * dU, v = j * dV;
			f = or_refine(S, T, face, &u, &v, dU, dV, f);
			if (f < best) {
				best = f;
				bf = face;
				bu = u;
				bv = v;
			}
		}
	}
	if (where)
		or_surf(S, bf, bu, bv, where);
	return best;
}

/** Deepest point of the tube's four rim circles inside S: max over them of -signed distance
 *  to S (a lower bound of the penetration depth; <= 0 when no rim point is inside S). */
static inline double or_rimDepthInSolid(const orSolid *S, const orTube *T)
{
	double best = -HUGE_VAL;
	for (int e = 0; e < 4; ++e) {
		double ax = (e & 1) ? T->H : -T->H, r = (e & 2) ? T->ro : T->ri;
		enum { N = 240 };
		double bt = 0, bd = -HUGE_VAL;
		for (int k = 0; k < N; ++k) {
			double t = 2 * 3.14159265358979323846 * k / N, l[3] = {ax, r * cos(t), r * sin(t)}, x[3];
			for (int i = 0; i < 3; ++i)
				x[i] = T->R[i][0] * l[0] + T->R[i][1] * l[1] + T->R[i][2] * l[2] + T->c[i];
			double d = -or_pointSolid(S, x);
			if (d > bd)
				bd = d, bt = t;
		}
		/* golden section around the best sample */
		double lo = bt - 2 * 3.14159265358979323846 / N, hi = bt + 2 * 3.14159265358979323846 / N;
		for (int it = 0; it < 60; ++it) {
			double m1 = lo + 0.381966 * (hi - lo), m2 = hi - 0.381966 * (hi - lo), f[2];
			for (int q = 0; q < 2; ++q) {
				double t = q ? m2 : m1, l[3] = {ax, r * cos(t), r * sin(t)}, x[3];
				for (int i = 0; i < 3; ++i)
					x[i] = T->R[i][0] * l[0] + T->R[i][1] * l[1] + T->R[i][2] * l[2] + T->c[i];
				f[q] = -or_pointSolid(S, x);
			}
			if (f[0] > f[1])
				hi = m2;
			else
				lo = m1;
			if (f[0] > bd)
				bd = f[0];
			if (f[1] > bd)
				bd = f[1];
		}
		if (bd > best)
			best = bd;
	}
	return best;
}

/** Signed clearance of S against T. Apart: the exact distance, min over S's surface of the
 *  point distance to T (and over the tube's rim circles of their distance to S, both upper
 *  bounds of the distance, the first exact). Overlapping (S's surface in T, or a rim circle
 *  of T in S: the tube's thin edge can poke into S in a patch too small for the surface
 *  grid, the rim check cannot miss it): minus the larger of the two depths, a lower bound
 *  of the penetration depth. where: as or_surfaceMin. */
static inline double or_clearance(const orSolid *S, const orTube *T, double where[3])
{
	double surf = or_surfaceMin(S, T, where), rim = or_rimDepthInSolid(S, T);
	if (surf > 0 && rim < 0)
		return surf < -rim ? surf : -rim;
	double depth = -surf > rim ? -surf : rim;
	return depth > 0 ? -depth : 0;
}

/** Moves S by s along unit world direction n. */
static inline orSolid or_moved(const orSolid *S, const double n[3], double s)
{
	orSolid m = *S;
	for (int i = 0; i < 3; ++i)
		m.c[i] += s * n[i];
	return m;
}

/** Smallest translation along unit n (found by bisection to 1e-11 m + 1e-3 of it, on the separated side)
 *  after which S and T are apart: an upper bound of the penetration depth. smax: search
 *  limit; returns HUGE_VAL when S is still overlapping at smax. */
static inline double or_escape(const orSolid *S, const orTube *T, const double n[3], double s0, double smax)
{
	double lo = 0, hi = s0 > 1e-9 ? s0 : 1e-9;
	for (;;) {
		orSolid m = or_moved(S, n, hi);
		if (or_clearance(&m, T, 0) > 0)
			break;
		lo = hi;
		hi *= 2;
		if (hi > smax)
			return HUGE_VAL;
	}
	/* relative 1e-3: an upper bound needs no more (hi stays on the separated side) */
	while (hi - lo > 1e-11 + 1e-3 * hi) {
		double mid = 0.5 * (lo + hi);
		orSolid m = or_moved(S, n, mid);
		if (or_clearance(&m, T, 0) > 0)
			hi = mid;
		else
			lo = mid;
	}
	return hi;
}

#endif
