/*
 * Dense brute-force clearance of a solid of revolution (frustum, cone, cylinder) against a
 * tube (issue 12): the reference that sor_exact.h (the test oracle) is checked against on a
 * subset of poses. Shares no code with core/src/contact: only <math.h>. About 1 ms a call.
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
#include <string.h>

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

/* clamped compass search of f(face, u, v) from (u, v) with initial steps (du, dv). The
 * azimuth's cosine and sine are carried along by the angle-addition formulas (renormalised
 * after each move; the half-step's by the half-angle formulas) instead of a sincos per
 * trial point: the point stays on S's surface to ~1e-15 m. A move must gain 1e-14 m (the
 * result is then within ~1e-14 m of the local minimum, far below ORACLE_TOL). */
static inline double or_refine(const orSolid *S, const orTube *T, int face, double *u, double *v, double du,
                               double dv, double f)
{
	const double ulo = face == 0 ? -1 : 0, uhi = 1;
	static const int dirs[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
	double cv = cos(*v), sv = sin(*v), cd = cos(dv), sd = sin(dv);
	while (du > 1e-13 || dv > 1e-13) {
		int moved = 0;
		for (int k = 0; k < 8; ++k) {
			double un = *u + dirs[k][0] * du, vn = *v + dirs[k][1] * dv;
			un = un < ulo ? ulo : (un > uhi ? uhi : un);
			double c = cv, sn = sv;
			if (dirs[k][1]) {
				double sgn = dirs[k][1];
				c = cv * cd - sgn * sv * sd;
				sn = sv * cd + sgn * cv * sd;
			}
			double x[3];
			or_surfCS(S, face, un, c, sn, x);
			double fn = or_pointTube(T, x);
			/* a move must gain more than the evaluation's round-off (coordinates up to ~10 m:
			 * ~1e-15 m): otherwise the search can wander on round-off noise at the smallest
			 * steps for millions of moves (one near-touch pose took minutes) */
			if (fn < f - 1e-14) {
				f = fn;
				*u = un;
				*v = vn;
				double nrm = 1 / sqrt(c * c + sn * sn);
				cv = c * nrm;
				sv = sn * nrm;
				moved = 1;
				break;
			}
		}
		if (!moved) {
			du *= 0.5;
			dv *= 0.5;
			double ch = sqrt(0.5 * (1 + cd)); /* cos(dv/2) for dv in (0, pi) */
			sd = sd / (2 * ch);
			cd = ch;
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
		/* the grid in the tube's frame directly: a surface point is l = (ax, r cos v, r sin v)
		 * in S's frame, M l + t in T's (M = T.R^T S.R, t = T.R^T (S.c - T.c)); per azimuth
		 * the columns' parts are shared by every ring */
		double M[3][3], tv[3], dc[3] = {S->c[0] - T->c[0], S->c[1] - T->c[1], S->c[2] - T->c[2]};
		for (int a = 0; a < 3; ++a) {
			tv[a] = T->R[0][a] * dc[0] + T->R[1][a] * dc[1] + T->R[2][a] * dc[2];
			for (int b2 = 0; b2 < 3; ++b2)
				M[a][b2] = T->R[0][a] * S->R[0][b2] + T->R[1][a] * S->R[1][b2] + T->R[2][a] * S->R[2][b2];
		}
		double pc[3][NV];
		for (int j = 0; j < NV; ++j)
			for (int a = 0; a < 3; ++a)
				pc[a][j] = M[a][1] * cv[j] + M[a][2] * sv[j];
		for (int i = 0; i < nu; ++i) {
			double uu = ulo + i * dU, ax, r;
			if (face == 0) {
				ax = uu * S->h;
				r = S->rb + (S->rf - S->rb) * 0.5 * (uu + 1);
			} else {
				ax = face == 1 ? -S->h : S->h;
				r = uu * (face == 1 ? S->rb : S->rf);
			}
			double az = M[0][0] * ax + tv[0], ay = M[1][0] * ax + tv[1], aw = M[2][0] * ax + tv[2];
			for (int j = 0; j < NV; ++j) {
				double z = az + r * pc[0][j], y = ay + r * pc[1][j], w = aw + r * pc[2][j];
				double rho = sqrt(y * y + w * w);
				double dz = fabs(z) - T->H, din = T->ri - rho, dout = rho - T->ro;
				if (dz <= 0 && din <= 0 && dout <= 0) {
					double m = dz > din ? dz : din;
					g[i][j] = m > dout ? m : dout;
				} else {
					double ex = dz > 0 ? dz : 0, er = din > dout ? din : dout;
					if (er < 0)
						er = 0;
					g[i][j] = sqrt(ex * ex + er * er);
				}
			}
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
		static unsigned char refined[NU_SIDE][NV];
		memset(refined, 0, sizeof refined);
		for (int k = 0, done = 0; k < nc && done < MAXC; ++k) {
			int i = ci[k] / NV, j = ci[k] % NV;
			double f = g[i][j];
			if (f - 2 * reach > best)
				break; /* sorted: no later minimum can beat best */
			/* a minimum next to a refined one lies on the same plateau or basin (a ring of
			 * equal values around a nearly coaxial part): its refinement ends at the same
			 * value */
			int near = 0;
			for (int di = -1; di <= 1 && !near; ++di)
				for (int dj = -1; dj <= 1; ++dj) {
					int ii = i + di, jj = (j + dj + NV) % NV;
					if (ii >= 0 && ii < nu && refined[ii][jj]) {
						near = 1;
						break;
					}
				}
			refined[i][j] = 1;
			if (near)
				continue;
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

/* signed distance to S of the point at angle t on the tube's rim circle (axial ax, radius r) */
static inline double or_rimPoint(const orSolid *S, const orTube *T, double ax, double r, double ct, double st)
{
	double l[3] = {ax, r * ct, r * st}, x[3];
	for (int i = 0; i < 3; ++i)
		x[i] = T->R[i][0] * l[0] + T->R[i][1] * l[1] + T->R[i][2] * l[2] + T->c[i];
	return or_pointSolid(S, x);
}

/** Deepest point of the tube's four rim circles inside S: max over them of -signed distance
 *  to S (a lower bound of the penetration depth; <= 0 when no rim point is inside S). 240
 *  samples (tabulated), then golden section around the best to ~1e-12 rad. */
static inline double or_rimDepthInSolid(const orSolid *S, const orTube *T)
{
	enum { N = 240 };
	static double tc[N], ts[N];
	static int tab = 0;
	if (!tab) {
		for (int k = 0; k < N; ++k) {
			tc[k] = cos(2 * 3.14159265358979323846 * k / N);
			ts[k] = sin(2 * 3.14159265358979323846 * k / N);
		}
		tab = 1;
	}
	double best = -HUGE_VAL;
	for (int e = 0; e < 4; ++e) {
		double ax = (e & 1) ? T->H : -T->H, r = (e & 2) ? T->ro : T->ri;
		int kb = 0;
		double bd = -HUGE_VAL;
		for (int k = 0; k < N; ++k) {
			double d = -or_rimPoint(S, T, ax, r, tc[k], ts[k]);
			if (d > bd)
				bd = d, kb = k;
		}
		const double gr = 0.381966011250105;
		double lo = 2 * 3.14159265358979323846 * (kb - 1) / N, hi = 2 * 3.14159265358979323846 * (kb + 1) / N;
		double m1 = lo + gr * (hi - lo), m2 = hi - gr * (hi - lo);
		double f1 = -or_rimPoint(S, T, ax, r, cos(m1), sin(m1)), f2 = -or_rimPoint(S, T, ax, r, cos(m2), sin(m2));
		for (int it = 0; it < 55; ++it) {
			if (f1 > f2) {
				hi = m2, m2 = m1, f2 = f1;
				m1 = lo + gr * (hi - lo);
				f1 = -or_rimPoint(S, T, ax, r, cos(m1), sin(m1));
			} else {
				lo = m1, m1 = m2, f1 = f2;
				m2 = hi - gr * (hi - lo);
				f2 = -or_rimPoint(S, T, ax, r, cos(m2), sin(m2));
			}
			if (f1 > bd)
				bd = f1;
			if (f2 > bd)
				bd = f2;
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
static inline double or_bruteClearance(const orSolid *S, const orTube *T, double where[3])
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

#endif
