/*
 * Clearance of solids of revolution (frustum, cone, cylinder nozzle) against a tube (skirt),
 * checked against the independent exact oracle of sor_exact.h (issue 12: a certified branch
 * and bound over the tube's meridian edges, about 0.1-0.3 ms a value). The oracle is checked
 * first against closed forms and against the dense brute force of sor_oracle.h (on a subset:
 * it costs about 1 ms a call); then the contact code is compared with it on thousands of
 * poses per shape pair, concentrated on the classes issue 12 found wrong, plus the issue's
 * poses as named regressions.
 *
 * Tolerances (metres):
 *   ORACLE_TOL 1e-10  oracle vs closed forms and vs the brute force. The oracle is certified
 *                     to ORX_EPS = 1e-13 m (never below the distance); the brute force's
 *                     compass search stops at 1e-13 in its parameters (~1e-13 m). 1e-10
 *                     leaves room for the round-off of the pose arithmetic (coordinates up to
 *                     ~10 m).
 *   EXACT 1e-9        code vs oracle when apart, and frame invariance: the accuracy
 *                     issue 12 requires (docs/contact.md states it per shape pair).
 *   Signs are exact: the code must be > 0 whenever the oracle says apart by more than the
 *   oracle's own error (1e-10 m), and <= 0 whenever the oracle finds overlap deeper than that.
 *   Depth: the code's depth d must satisfy lb - EXACT <= d <= ub + EXACT, where lb is the
 *   depth in the nozzle of the tube's deepest boundary point (the oracle's value; every
 *   separating translation is at least that long), and ub the shortest of the oracle's escape translations along its candidate
 *   directions (radially in, axially out either way). That bracket is what makes the depth
 *   continuous from 0 at first touch (ub -> 0). Translating the nozzle by d + EXACT along
 *   the code's own normal must separate the parts (the depth is not an underestimate).
 *   Every pose is also queried with the search tolerance of the Monte Carlo envelope's
 *   samples (ssGeometry_SetSearchTolerance, SS_SAMPLE_CLEARANCE_TOLERANCE = 1e-6 m): apart,
 *   the value must lie in [oracle - EXACT, oracle + 1e-6 m + EXACT] (a value the parts reach,
 *   at most the tolerance above); overlapping, it must not exceed 1e-6 m + EXACT, nor 0 when
 *   the oracle's depth is deeper than that, and its depth may be shallower than the exact
 *   query's by at most 1e-6 m + EXACT (the escape depth steps on apart values, each at most
 *   the tolerance high, and the clearance is 1-Lipschitz in the translation).
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "geomtest.h"
#include "sim/sim.h"
#include "sor_exact.h"
#include "sor_oracle.h"

#define ORACLE_TOL 1e-10
#define EXACT 1e-9

static int gFail = 0, gChecks = 0;

static void check(int ok, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void check(int ok, const char *fmt, ...)
{
	gChecks++;
	if (ok)
		return;
	gFail++;
	if (gFail > 60)
		return;
	va_list ap;
	va_start(ap, fmt);
	printf("FAIL ");
	vprintf(fmt, ap);
	printf("\n");
	va_end(ap);
}

static double urand(unsigned long long *s)
{
	*s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
	return (double)(*s >> 11) / 9007199254740992.0;
}

static void eye(double R[3][3])
{
	memset(R, 0, 9 * sizeof(double));
	R[0][0] = R[1][1] = R[2][2] = 1;
}

static void mul(const double A[3][3], const double B[3][3], double C[3][3])
{
	double T[3][3];
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j)
			T[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
	memcpy(C, T, sizeof T);
}

static void mv(const double A[3][3], const double x[3], double y[3])
{
	double t[3];
	for (int i = 0; i < 3; ++i)
		t[i] = A[i][0] * x[0] + A[i][1] * x[1] + A[i][2] * x[2];
	memcpy(y, t, sizeof t);
}

static void randRot(unsigned long long *s, double R[3][3])
{
	double ax[3];
	do {
		for (int k = 0; k < 3; ++k)
			ax[k] = 2 * urand(s) - 1;
	} while (ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2] < 1e-2);
	gt_axis_angle(ax, 2 * GT_PI * urand(s), R);
}

/* ------------------------------------------------------------------------------------ */
/* a shape pair: the paper geometry's placement (skirt at lower x = 2 m, nozzle at upper     */
/* x = -0.95 m, part axes along the body x axes), with the given radii and lengths          */
/* ------------------------------------------------------------------------------------ */

typedef struct Pair {
	const char *name;
	double ri, ro, Lt;     /* tube */
	double rb, rf, L;      /* nozzle: back (aft, exit) radius, front radius, length */
	double tubeAt, nozAt;  /* part x positions in their bodies */
	gtScene *t;
} Pair;

static void pairBuild(Pair *p)
{
	ssGeomPart tube = gt_part(SS_SHAPE_TUBE, p->ri, p->ro, p->Lt);
	tube.position[0] = p->tubeAt;
	ssGeomPart noz = gt_part(p->rb == p->rf ? SS_SHAPE_CYLINDER : SS_SHAPE_FRUSTUM, p->rb, p->rf, p->L);
	if (p->rb == p->rf)
		noz.dims[1] = p->L; /* cylinder: radius, length */
	noz.position[0] = p->nozAt;
	p->t = gt_scene(1, &tube, 1, &noz);
}

/* oracle objects for the scene's current body poses */
static void pairOracle(const Pair *p, const double pos[2][3], const double dcm[2][3][3], orSolid *S, orTube *T)
{
	T->ri = p->ri;
	T->ro = p->ro;
	T->H = 0.5 * p->Lt;
	memcpy(T->R, dcm[0], sizeof T->R);
	double off[3] = {p->tubeAt, 0, 0};
	mv(dcm[0], off, T->c);
	for (int k = 0; k < 3; ++k)
		T->c[k] += pos[0][k];
	S->rb = p->rb;
	S->rf = p->rf;
	S->h = 0.5 * p->L;
	memcpy(S->R, dcm[1], sizeof S->R);
	double offn[3] = {p->nozAt, 0, 0};
	mv(dcm[1], offn, S->c);
	for (int k = 0; k < 3; ++k)
		S->c[k] += pos[1][k];
}

static double gQueryTime = 0;
static long gQueries = 0;
static double nowSec(void)
{
	struct timespec t;
	clock_gettime(CLOCK_MONOTONIC, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double pairQuery(Pair *p, const double pos[2][3], const double dcm[2][3][3], ssClearance *c)
{
	double t0 = nowSec();
	memcpy(p->t->pos, pos, sizeof p->t->pos);
	memcpy(p->t->dcm, dcm, sizeof p->t->dcm);
	double d = gt_query(p->t, c);
	gQueryTime += nowSec() - t0;
	gQueries++;
	return d;
}

/* Body poses from the nozzle's pose relative to the tube: its centre at tube-frame point
 * rel, its axis rotated by Rrel from the tube axis; the lower body at (pL, RL). */
static void pairPose(const Pair *p, const double pL[3], const double RL[3][3], const double rel[3],
                     const double Rrel[3][3], double pos[2][3], double dcm[2][3][3])
{
	memcpy(pos[0], pL, 3 * sizeof(double));
	memcpy(dcm[0], RL, 9 * sizeof(double));
	mul(RL, Rrel, dcm[1]);
	double tc[3] = {p->tubeAt + rel[0], rel[1], rel[2]}, cw[3], an[3] = {p->nozAt, 0, 0}, aw[3];
	mv(RL, tc, cw);
	mv(dcm[1], an, aw);
	for (int k = 0; k < 3; ++k)
		pos[1][k] = pL[k] + cw[k] - aw[k];
}

/* ------------------------------------------------------------------------------------ */
/* the comparison of one pose                                                           */
/* ------------------------------------------------------------------------------------ */

typedef struct Stats {
	int apart, overlap, bracketed, worst_i;
	int loosened;       /* poses whose tolerant query came out above the exact one */
	double worstLoose;  /* max (tolerant - oracle) when apart */
	double worstLooseDepth; /* max (tolerant - exact) when overlapping (a shallower depth) */
	double worst;       /* max |code - oracle| when apart */
	double worstFrame;  /* max change under a rigid motion of the whole scene */
} Stats;

/* Full check of one pose. withBracket: also the depth's upper bound (costly: bisections). */
static void comparePose(Pair *p, const double pos[2][3], const double dcm[2][3][3], const char *cls, int idx,
                        int withBracket, unsigned long long *seed, Stats *st)
{
	orSolid S;
	orTube T;
	pairOracle(p, pos, dcm, &S, &T);
	double ref = orx_clearance(&S, &T, NULL);
	ssClearance c;
	double got = pairQuery(p, pos, dcm, &c);
	/* the same pose searched only to the envelope samples' tolerance */
	const double tol = SS_SAMPLE_CLEARANCE_TOLERANCE;
	ssGeometry_SetSearchTolerance(p->t->g, tol);
	ssClearance cl;
	double loose = gt_query(p->t, &cl);
	ssGeometry_SetSearchTolerance(p->t->g, 0);
	st->loosened += loose > got + 1e-12;
	if (ref > ORACLE_TOL) {
		st->apart++;
		double e = fabs(got - ref);
		if (e > st->worst)
			st->worst = e;
		check(got > 0 && e <= EXACT, "%s %s #%d apart: code %.12g oracle %.12g err %.2e", p->name, cls, idx, got,
		      ref, e);
		st->worstLoose = fmax(st->worstLoose, loose - ref);
		check(loose >= ref - EXACT && loose <= ref + tol + EXACT,
		      "%s %s #%d apart: searched to %.0e m %.12g, oracle %.12g (%.3g above)", p->name, cls, idx, tol, loose, ref,
		      loose - ref);
	} else {
		st->worstLooseDepth = fmax(st->worstLooseDepth, loose - got);
		check(loose <= tol + EXACT && (-ref <= tol + EXACT || loose <= 0) && loose - got <= tol + EXACT,
		      "%s %s #%d overlap (oracle depth at least %.3g, code %.12g): searched to %.0e m %.12g", p->name, cls, idx,
		      -ref, got, tol, loose);
		double lb = -ref;
		if (ref < -ORACLE_TOL) {
			st->overlap++;
			check(got <= 0, "%s %s #%d overlap (depth of the tube's deepest boundary point %.3g): code says apart %.12g",
			      p->name, cls, idx, -ref, got);
			double depth = -got;
			check(depth >= lb - EXACT, "%s %s #%d depth %.12g below the lower bound %.12g", p->name, cls, idx, depth,
			      lb);
			/* the code's own escape: translate the upper body (B) along the normal A -> B
			 * (checked up to 1 cm deep: deeper, the parts are through the wall) */
			orSolid m = or_moved(&S, c.normal, depth + EXACT);
			double after = depth <= 1e-2 ? orx_clearanceEx(&m, &T, 1, NULL) : 1;
			if (!(after > 0) && getenv("ORACLE_DEBUG"))
				for (double e = -4e-9; e <= 4e-9; e += 1e-9) {
					double p2[2][3];
					memcpy(p2, pos, sizeof p2);
					for (int k = 0; k < 3; ++k)
						p2[1][k] += (depth + e) * c.normal[k];
					ssClearance c3;
					if (fabs(e) < 1e-12) setenv("SS_DBG", "1", 1);
					double g3 = pairQuery(p, (const double(*)[3])p2, dcm, &c3);
					unsetenv("SS_DBG");
					orSolid m3 = or_moved(&S, c.normal, depth + e);
					printf("   moved %+.1e: code %.3e oracle %.3e (brute force %.3e)\n", e, g3,
					       orx_clearance(&m3, &T, NULL), or_bruteClearance(&m3, &T, NULL));
				}
			check(after > 0, "%s %s #%d moving by the depth %.12g along the normal leaves %.3g (not separated)",
			      p->name, cls, idx, depth, after);
			if (withBracket) {
				st->bracketed++;
				/* candidate escapes: radially inward at the deepest boundary point's azimuth,
				 * outward, and axially either way */
				double w[3];
				orx_clearance(&S, &T, w);
				double z, rho, l[3], d[3] = {w[0] - T.c[0], w[1] - T.c[1], w[2] - T.c[2]};
				or_local(T.R, T.c, w, &z, &rho);
				for (int i = 0; i < 3; ++i)
					l[i] = T.R[0][i] * d[0] + T.R[1][i] * d[1] + T.R[2][i] * d[2];
				double dirsL[4][3] = {{0, -l[1] / rho, -l[2] / rho}, {0, l[1] / rho, l[2] / rho}, {1, 0, 0}, {-1, 0, 0}};
				double ub = HUGE_VAL;
				for (int q = 0; q < 4; ++q) {
					double n[3];
					mv(T.R, dirsL[q], n);
					double s = orx_escape(&S, &T, n, fmax(lb, 1e-9), fmin(ub, 0.5));
					if (s < ub)
						ub = s;
				}
				check(depth <= ub + EXACT, "%s %s #%d depth %.12g above the oracle's escape %.12g (lb %.3g)", p->name,
				      cls, idx, depth, ub, lb);
			}
		}
	}
	/* frame invariance: the whole scene moved and rotated */
	double Rm[3][3], tm[3], pos2[2][3], dcm2[2][3][3];
	randRot(seed, Rm);
	for (int k = 0; k < 3; ++k)
		tm[k] = 20 * urand(seed) - 10;
	for (int b = 0; b < 2; ++b) {
		mv(Rm, pos[b], pos2[b]);
		for (int k = 0; k < 3; ++k)
			pos2[b][k] += tm[k];
		mul(Rm, dcm[b], dcm2[b]);
	}
	ssClearance c2;
	double got2 = pairQuery(p, (const double(*)[3])pos2, (const double(*)[3][3])dcm2, &c2);
	/* The clearance (apart) and a shallow depth (<= 1 mm: the continuity regime) must not
	 * change beyond round-off; a deeper depth is the result of a local search over escape
	 * directions (docs/contact.md) and only its sign is required to agree. */
	double fe = fabs(got2 - got);
	int exactly = got > 0 || got > -1e-3;
	if (exactly && fe > st->worstFrame)
		st->worstFrame = fe;
	check((!exactly || fe <= EXACT) && (got2 > 0) == (got > 0), "%s %s #%d frame invariance: %.12g moved %.12g",
	      p->name, cls, idx, got, got2);
}

/* Nozzle pose relative to the tube: centre (x, offset at azimuth az), axis tilted by tilt
 * towards azimuth taz, rolled by roll about its own axis. */
static void relPose(double x, double off, double az, double tilt, double taz, double roll, double rel[3],
                    double R[3][3])
{
	rel[0] = x;
	rel[1] = off * cos(az);
	rel[2] = off * sin(az);
	double ax[3] = {0, -sin(taz), cos(taz)}, Rt[3][3], Rr[3][3], ex[3] = {1, 0, 0};
	gt_axis_angle(ax, tilt, Rt);
	gt_axis_angle(ex, roll, Rr);
	mul(Rt, Rr, R);
}

/* Moves the nozzle along world direction n (upper body translation) so that the oracle's
 * clearance is target: secant iterations from a bracket. Returns 0 on failure. */
/* fromApart: 0 march along +n; 1 the start must be apart (then towards contact); 2 either way */
static int toTarget(Pair *p, double pos[2][3], const double dcm[2][3][3], const double n[3], double target,
                    int fromApart)
{
	orSolid S;
	orTube T;
	double base[3];
	memcpy(base, pos[1], sizeof base);
	double a = 0, fa, b = 0, fb;
	pairOracle(p, pos, dcm, &S, &T);
	fa = orx_clearance(&S, &T, NULL) - target;
	if (fromApart == 1 && fa + target <= 0)
		return 0; /* start apart: the first contact along n is then the one aimed at */
	/* march to a sign change */
	double step = 1e-3;
	b = a;
	fb = fa;
	for (int it = 0; it < 40 && fa * fb > 0 && fabs(b) < 0.15; ++it) {
		a = b;
		fa = fb;
		b += fromApart == 0 || fa > 0 ? step : -step; /* towards contact, or along n out of it */
		step *= 1.5;
		for (int k = 0; k < 3; ++k)
			pos[1][k] = base[k] + b * n[k];
		pairOracle(p, pos, dcm, &S, &T);
		fb = orx_clearance(&S, &T, NULL) - target;
	}
	if (fa * fb > 0)
		return 0;
	/* Illinois false position */
	int side = 0;
	for (int it = 0; it < 60; ++it) {
		double m = (a * fb - b * fa) / (fb - fa);
		for (int k = 0; k < 3; ++k)
			pos[1][k] = base[k] + m * n[k];
		pairOracle(p, pos, dcm, &S, &T);
		double fm = orx_clearance(&S, &T, NULL) - target;
		if (fabs(fm) < 1e-12 * (1 + fabs(target)) + 1e-14 || fabs(b - a) < 1e-14)
			return 1;
		if (fm * fb > 0) {
			b = m;
			fb = fm;
			if (side == -1)
				fa *= 0.5;
			side = -1;
		} else {
			a = m;
			fa = fm;
			if (side == 1)
				fb *= 0.5;
			side = 1;
		}
	}
	return 1;
}

/* ------------------------------------------------------------------------------------ */
/* oracle self-check against closed forms                                               */
/* ------------------------------------------------------------------------------------ */

/* 2-D distance between two disjoint convex polygons (vertex lists), min over vertex-edge */
static double polyDist(const double (*a)[2], int na, const double (*b)[2], int nb)
{
	double d = HUGE_VAL;
	for (int pass = 0; pass < 2; ++pass) {
		const double(*P)[2] = pass ? b : a, (*Q)[2] = pass ? a : b;
		int np = pass ? nb : na, nq = pass ? na : nb;
		for (int i = 0; i < np; ++i)
			for (int j = 0; j < nq; ++j) {
				double s = or_segDist(P[i][0], P[i][1], Q[j][0], Q[j][1], Q[(j + 1) % nq][0], Q[(j + 1) % nq][1]);
				if (s < d)
					d = s;
			}
	}
	return d;
}

/* 6. the oracle against the dense brute force (sor_oracle.h: a 72 x 28 grid over S's surface,
 * a compass search from every grid minimum, the tube's rim circles sampled in S) on random
 * poses of the three nozzle shapes: in the bore, through either end, beyond it, tilted up to
 * 25 deg, outside the skirt, offset into the wall. Apart: the same value to ORACLE_TOL. A
 * sign: the brute force's overlap (its deepest surface or rim point) deeper than 1e-9 m must
 * be one for the oracle, and the oracle's depth is at least the brute force's rim depth (the
 * rim circles are on the tube's boundary). */
static void bruteCheck(unsigned long long *seed)
{
#if defined(__SANITIZE_ADDRESS__)
	const int n = 40;
#else
	const int n = 300;
#endif
	orTube T = {0.6, 0.62, 0.5, {{0}}, {0}};
	double worst = 0;
	int apart = 0, over = 0;
	for (int i = 0; i < n; ++i) {
		double Rm[3][3], tm[3] = {10 * urand(seed) - 5, 10 * urand(seed) - 5, 10 * urand(seed) - 5};
		randRot(seed, Rm);
		memcpy(T.R, Rm, sizeof Rm);
		memcpy(T.c, tm, sizeof tm);
		orSolid S;
		S.rb = 0.45;
		S.rf = i % 3 == 0 ? 0 : (i % 3 == 1 ? 0.45 : 0.25);
		S.h = 0.45;
		double ax[3] = {0, 2 * urand(seed) - 1, 2 * urand(seed) - 1}, Rl[3][3];
		gt_axis_angle(ax, 0.44 * urand(seed), Rl);
		double cl[3] = {2.4 * urand(seed) - 1.2, 0, 0}, off = (i % 5 == 4 ? 0.9 : 0.2) * urand(seed),
		       az = 2 * GT_PI * urand(seed);
		cl[1] = off * cos(az);
		cl[2] = off * sin(az);
		mul(Rm, Rl, S.R);
		mv(Rm, cl, S.c);
		for (int k = 0; k < 3; ++k)
			S.c[k] += tm[k];
		double brute = or_bruteClearance(&S, &T, NULL), exact = orx_clearance(&S, &T, NULL);
		if (brute > ORACLE_TOL && exact > ORACLE_TOL) {
			apart++;
			worst = fmax(worst, fabs(brute - exact));
			check(fabs(brute - exact) <= ORACLE_TOL, "oracle vs brute force #%d: %.15g brute force %.15g", i, exact,
			      brute);
		} else {
			over++;
			check(!(brute < -1e-9) || exact < 0, "oracle vs brute force #%d: brute force overlap %.3g, oracle %.15g", i,
			      brute, exact);
			check(!(exact < -1e-9) || brute <= 1e-9, "oracle vs brute force #%d: oracle overlap %.3g, brute force %.15g",
			      i, exact, brute);
			double rim = or_rimDepthInSolid(&S, &T);
			check(-exact >= rim - ORACLE_TOL, "oracle vs brute force #%d: depth %.15g below the rim depth %.15g", i,
			      -exact, rim);
		}
	}
	printf("oracle against the brute force: %d apart (worst difference %.2e m), %d overlapping\n", apart, worst, over);
}

static void oracleSelfCheck(void)
{
	unsigned long long seed = 99;
	orTube T = {0.6, 0.62, 0.5, {{0}}, {0}};
	eye(T.R);
	double worst = 0;
	/* 1. coaxial: a 2-D problem in the common meridian plane, polygon distance. Frusta,
	 * cones and cylinders, either way round, at axial positions inside and beyond either
	 * end; the whole scene rotated and moved. */
	for (int i = 0; i < 300; ++i) {
		orSolid S;
		S.rb = 0.05 + 0.5 * urand(&seed);
		S.rf = (i % 3 == 0) ? 0 : (i % 3 == 1 ? S.rb : 0.55 * urand(&seed));
		S.h = 0.1 + 0.5 * urand(&seed);
		double zc = 3 * urand(&seed) - 1.5, flip = (i & 1) ? -1 : 1;
		double Rm[3][3], tm[3] = {urand(&seed), urand(&seed) - 5, 3 * urand(&seed)};
		randRot(&seed, Rm);
		orTube Tm = T;
		memcpy(Tm.R, Rm, sizeof Rm);
		memcpy(Tm.c, tm, sizeof tm);
		double Rf[3][3];
		eye(Rf);
		Rf[0][0] = flip;
		Rf[1][1] = flip; /* 180 deg about z when flipped */
		mul(Rm, Rf, S.R);
		double cl[3] = {zc, 0, 0};
		mv(Rm, cl, S.c);
		for (int k = 0; k < 3; ++k)
			S.c[k] += tm[k];
		/* meridian polygons (z, rho) */
		double ra = flip > 0 ? S.rb : S.rf, rz = flip > 0 ? S.rf : S.rb; /* radius at z = zc - h, zc + h */
		double trap[4][2] = {{zc - S.h, 0}, {zc - S.h, ra}, {zc + S.h, rz}, {zc + S.h, 0}};
		double rect[4][2] = {{-T.H, T.ri}, {-T.H, T.ro}, {T.H, T.ro}, {T.H, T.ri}};
		/* apart in 2-D: the trapezoid misses the rectangle */
		double want = polyDist(trap, 4, rect, 4);
		int apart = 1;
		for (double zz = -T.H; zz <= T.H + 1e-12; zz += T.H / 50) {
			double u = zz - zc;
			if (fabs(u) <= S.h && ra + (rz - ra) * (u + S.h) / (2 * S.h) >= T.ri)
				apart = 0;
		}
		if (!apart || want < 1e-6)
			continue;
		double got = orx_clearance(&S, &Tm, NULL);
		worst = fmax(worst, fabs(got - want));
		check(fabs(got - want) <= ORACLE_TOL, "oracle coaxial #%d: %.15g closed form %.15g", i, got, want);
	}
	/* 2. an offset cylinder parallel to the axis inside the bore: ri - (e + r) */
	for (int i = 0; i < 100; ++i) {
		orSolid S = {0, 0, 0.2 + 0.2 * urand(&seed), {{0}}, {0}};
		S.rb = S.rf = 0.1 + 0.3 * urand(&seed);
		double e = (0.6 - S.rb) * urand(&seed), az = 2 * GT_PI * urand(&seed);
		eye(S.R);
		S.c[0] = (T.H - S.h) * (2 * urand(&seed) - 1);
		S.c[1] = e * cos(az);
		S.c[2] = e * sin(az);
		double want = T.ri - e - S.rb, got = orx_clearance(&S, &T, NULL);
		if (want < 1e-6)
			continue;
		worst = fmax(worst, fabs(got - want));
		check(fabs(got - want) <= ORACLE_TOL, "oracle offset cylinder #%d: %.15g closed form %.15g", i, got, want);
	}
	/* 3. a centred cylinder tilted by a in the bore: its widest points are the rim points
	 * in the tilt plane, h sin a + r cos a from the axis (inside the tube's length) */
	for (int i = 0; i < 100; ++i) {
		orSolid S = {0, 0, 0.1 + 0.2 * urand(&seed), {{0}}, {0}};
		S.rb = S.rf = 0.2 + 0.3 * urand(&seed);
		double a = 0.3 * urand(&seed), taz = 2 * GT_PI * urand(&seed), ax[3] = {0, -sin(taz), cos(taz)};
		gt_axis_angle(ax, a, S.R);
		double wide = S.h * sin(a) + S.rb * cos(a), zc = S.h * cos(a) - S.rb * sin(a);
		double want = T.ri - wide;
		if (want < 1e-6 || fabs(zc) > T.H)
			continue;
		double got = orx_clearance(&S, &T, NULL);
		worst = fmax(worst, fabs(got - want));
		check(fabs(got - want) <= ORACLE_TOL, "oracle tilted cylinder #%d: %.15g closed form %.15g", i, got, want);
	}
	/* 4. a cylinder across the axis beyond the end, its lowest generator over the end
	 * annulus: the gap to the end face */
	for (int i = 0; i < 100; ++i) {
		orSolid S = {0, 0, 0.8, {{0}}, {0}};
		S.rb = S.rf = 0.05 + 0.2 * urand(&seed);
		double gap = 1e-4 + 0.3 * urand(&seed), az = 2 * GT_PI * urand(&seed);
		double ez[3] = {1, 0, 0};
		double Rz[3][3], Rx[3][3];
		double zax[3] = {0, 0, 1};
		gt_axis_angle(zax, 0.5 * GT_PI, Rz); /* part x -> tube y */
		gt_axis_angle(ez, az, Rx);
		mul(Rx, Rz, S.R);
		S.c[0] = T.H + gap + S.rb;
		double want = gap, got = orx_clearance(&S, &T, NULL);
		worst = fmax(worst, fabs(got - want));
		check(fabs(got - want) <= ORACLE_TOL, "oracle cylinder across the end #%d: %.15g closed form %.15g", i, got,
		      want);
	}
	/* 5. the point distance itself against a brute-force nearest point on the tube's
	 * surface (grid over its four faces plus golden refinement is not needed: points are
	 * placed where the nearest feature is known) */
	for (int i = 0; i < 200; ++i) {
		double z = 2 * urand(&seed) - 1, rho = 1.2 * urand(&seed), az = 2 * GT_PI * urand(&seed);
		double x[3] = {z, rho * cos(az), rho * sin(az)};
		/* nearest point of the cross-section rectangle: golden section along each of its four
		 * sides (the distance to a point is convex along a line, so unimodal on a side) */
		double best = HUGE_VAL;
		double sides[4][4] = {{-T.H, T.ri, T.H, T.ri}, {-T.H, T.ro, T.H, T.ro}, {-T.H, T.ri, -T.H, T.ro}, {T.H, T.ri, T.H, T.ro}};
		for (int f = 0; f < 4; ++f) {
			double lo = 0, hi = 1;
			for (int it = 0; it < 200; ++it) {
				double m1 = lo + 0.381966011250105 * (hi - lo), m2 = hi - 0.381966011250105 * (hi - lo);
				double d1 = hypot(z - sides[f][0] - m1 * (sides[f][2] - sides[f][0]), rho - sides[f][1] - m1 * (sides[f][3] - sides[f][1]));
				double d2 = hypot(z - sides[f][0] - m2 * (sides[f][2] - sides[f][0]), rho - sides[f][1] - m2 * (sides[f][3] - sides[f][1]));
				if (d1 < d2)
					hi = m2;
				else
					lo = m1;
				best = fmin(best, fmin(d1, d2));
			}
			best = fmin(best, fmin(hypot(z - sides[f][0], rho - sides[f][1]), hypot(z - sides[f][2], rho - sides[f][3])));
		}
		int in = fabs(z) <= T.H && rho >= T.ri && rho <= T.ro;
		double want = in ? -best : best, got = or_pointTube(&T, x);
		check(fabs(got - want) <= ORACLE_TOL, "oracle point-tube #%d: %.15g brute force %.15g", i, got, want);
	}
	printf("oracle self-check against closed forms: worst error %.2e m (tolerance %.0e)\n", worst, ORACLE_TOL);
	bruteCheck(&seed);
}

/* ------------------------------------------------------------------------------------ */
/* the issue's poses                                                                    */
/* ------------------------------------------------------------------------------------ */

static void issuePoses(Pair *paper, Pair *tight, Stats *st, unsigned long long *seed)
{
	struct {
		const char *name;
		double pos[3], euler[3];
		double want, wantLo, wantHi; /* exact value, or a depth bracket */
	} cases[] = {
		{"three-peak tilt (issue 12.1): 0.140381 m",
		 {2.901733129296734, 0.2897573815472985, 0.20137479951128795},
		 {0.48136845305024123, -0.15372487215797728, 0.22466990320126512},
		 0.140381, 0, 0},
		{"invented contact (issue 12.3): 0.13252 m",
		 {2.4689750510247475, 0.059560140115670006, -0.20994039502026957},
		 {-1.7817904354783063, 0.09689715276845344, 0.041651797619503154},
		 0.13252, 0, 0},
		{"rim depth (issue 12.4): 0.00067..0.00090 m",
		 {3.902492353826844, -0.16565118405018994, 0.09391672462781807},
		 {-2.4500596396589462, 0.0847896558029716, -0.12940674303233593},
		 NAN, 0.00067, 0.00090},
	};
	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
		double pos[2][3] = {{0, 0, 0}, {0, 0, 0}}, dcm[2][3][3];
		eye(dcm[0]);
		memcpy(pos[1], cases[i].pos, sizeof pos[1]);
		gt_euler(cases[i].euler, dcm[1]);
		orSolid S;
		orTube T;
		pairOracle(paper, (const double(*)[3])pos, (const double(*)[3][3])dcm, &S, &T);
		double ref = orx_clearance(&S, &T, NULL);
		ssClearance c;
		double got = pairQuery(paper, (const double(*)[3])pos, (const double(*)[3][3])dcm, &c);
		printf("named: %-46s code %.12f oracle %.12f\n", cases[i].name, got, ref);
		if (!isnan(cases[i].want)) {
			/* to the issue's last digit (0.140381, 0.13252): half a unit of it */
			double unit = cases[i].want > 0.135 ? 1e-6 : 1e-5;
			check(fabs(ref - cases[i].want) <= 0.5 * unit, "oracle disagrees with the issue's value for %s: %.9f",
			      cases[i].name, ref);
		} else {
			/* to the bracket's last digit (0.00067, 0.00090): half a unit of it (5e-6 m) */
			double depth = -got;
			check(depth >= cases[i].wantLo - 5e-6 && depth <= cases[i].wantHi + 5e-6, "%s: depth %.9f outside the issue's bracket",
			      cases[i].name, depth);
		}
		comparePose(paper, (const double(*)[3])pos, (const double(*)[3][3])dcm, "named", (int)i, 1, seed, st);
		if (isnan(cases[i].want)) {
			/* moved out (along the upper stage's axis, towards the front) to a true depth of
			 * about 1e-6 m: the depth must follow (the issue saw 0.039 m there) */
			double ax[3] = {dcm[1][0][0], dcm[1][1][0], dcm[1][2][0]};
			double p2[2][3];
			memcpy(p2, pos, sizeof p2);
			if (toTarget(paper, p2, (const double(*)[3][3])dcm, ax, -1e-6, 0)) {
				got = pairQuery(paper, (const double(*)[3])p2, (const double(*)[3][3])dcm, &c);
				printf("named: %-46s code %.12f (oracle depth 1e-6)\n", "rim depth moved out to ~1e-6 m", got);
				check(got <= 0 && got >= -2e-5, "rim depth at 1e-6 m: code %.9g", got);
				comparePose(paper, (const double(*)[3])p2, (const double(*)[3][3])dcm, "named-1e-6", (int)i, 1, seed,
				            st);
			} else {
				check(0, "could not move the rim-depth pose to 1e-6 m");
			}
		}
	}
	/* The tight nozzle (back radius 0.595 m, front 0.25 m, 1.6 m long in a 2 m skirt): the
	 * issue gives no pose for its "+3.4 mm reported, 2.7 mm overlap" case. Here: slightly
	 * tilted (the exit rim's widest point and the opposite side's nearly equal), moved
	 * radially from the axis to a true overlap of 2.7 mm and to a gap of 3.4 mm. */
	for (int sgn = 0; sgn < 2; ++sgn) {
		double rel[3], Rrel[3][3], pL[3] = {0, 0, 0}, RL[3][3], pos[2][3], dcm[2][3][3];
		eye(RL);
		relPose(0.0, 0.0, 0, 0.002, 0.3, 0, rel, Rrel);
		pairPose(tight, pL, RL, rel, Rrel, pos, dcm);
		double az = 0.3 + (sgn ? GT_PI : 0), dir[3] = {0, cos(az), sin(az)};
		for (int w = 0; w < 2; ++w) {
			double p2[2][3], target = w ? 3.4e-3 : -2.7e-3;
			memcpy(p2, pos, sizeof p2);
			if (!toTarget(tight, p2, (const double(*)[3][3])dcm, dir, target, 1)) {
				check(0, "tight nozzle: no pose at %g m", target);
				continue;
			}
			ssClearance c;
			double got = pairQuery(tight, (const double(*)[3])p2, (const double(*)[3][3])dcm, &c);
			printf("named: tight nozzle, %s %.1f mm (side %d): code %.9f\n", w ? "apart" : "overlap", 1e3 * fabs(target),
			       sgn, got);
			comparePose(tight, (const double(*)[3])p2, (const double(*)[3][3])dcm, "named-tight", 2 * sgn + w, 1, seed,
			            st);
		}
	}
}

/* ------------------------------------------------------------------------------------ */
/* random poses per class                                                               */
/* ------------------------------------------------------------------------------------ */

enum { C_BORE, C_PEAK, C_BEYOND, C_ROTATED, C_NEAR, C_RIM, C_COUNT };
static const char *const kClass[C_COUNT] = {"near-wall", "three-peak", "beyond-end", "rotated-lower", "near-touch",
                                            "shallow-rim"};

static void randomRel(Pair *p, int cls, unsigned long long *s, double rel[3], double Rrel[3][3])
{
	double H = 0.5 * p->Lt, h = 0.5 * p->L, rmax = fmax(p->rb, p->rf);
	double room = p->ri - rmax; /* radial room of the coaxial nozzle */
	double x, off, tilt, taz = 2 * GT_PI * urand(s), az = 2 * GT_PI * urand(s), roll = 2 * GT_PI * urand(s);
	switch (cls) {
	case C_PEAK:
		tilt = asin(fabs(p->rb - p->rf) / p->L) + 0.004 * (urand(s) - 0.5);
		if (p->rb == p->rf)
			tilt = 0.1 * urand(s);
		if (room < 0.05) /* a tight nozzle fits only nearly straight: peaks of nearly equal width */
			tilt = 0.006 * urand(s);
		x = (H - h) * (2 * urand(s) - 1) * 1.2;
		off = (room + 0.05) * urand(s);
		break;
	case C_BEYOND: {
		/* the exit (back) beyond the aft end, or the front beyond the forward end, or all
		 * of it beyond; tilts up to 25 deg */
		double side = urand(s) < 0.7 ? -1 : 1;
		x = side * (H - h + (2 * h + 0.3) * urand(s));
		tilt = (urand(s) < 0.5 ? 0.18 : 0.44) * urand(s);
		off = (room + 0.1) * urand(s);
		break;
	}
	case C_BORE:
	default:
		x = (H - h + 0.1) * (2 * urand(s) - 1);
		tilt = (room < 0.05 ? 0.01 : 0.1) * urand(s);
		off = (room + 0.02) * urand(s);
		break;
	}
	relPose(x, off, az, tilt, taz, roll, rel, Rrel);
}

static void randomClass(Pair *p, int n, unsigned long long *seed, Stats *st)
{
	for (int cls = 0; cls < C_COUNT; ++cls) {
		Stats cs;
		memset(&cs, 0, sizeof cs);
		int count = cls == C_NEAR || cls == C_RIM ? n / 4 : n;
		int made = 0;
		for (int i = 0; made < count && i < 6 * count; ++i) {
			double rel[3], Rrel[3][3], pL[3] = {0, 0, 0}, RL[3][3], pos[2][3], dcm[2][3][3];
			eye(RL);
			int sub = cls;
			if (cls == C_ROTATED || cls == C_NEAR) {
				sub = (int)(3 * urand(seed));
				if (cls == C_ROTATED) {
					randRot(seed, RL);
					for (int k = 0; k < 3; ++k)
						pL[k] = 10 * urand(seed) - 5;
				}
			}
			if (cls == C_RIM) {
				/* the exit plane at either end of the skirt (at the forward end from beyond it,
				 * as in issue 12.4; at the aft end from inside), its rim near the inner rim
				 * circle or over the end annulus */
				double H = 0.5 * p->Lt, h = 0.5 * p->L, fwd = urand(seed) < 0.5;
				relPose((fwd ? H + h : -H + h) + 0.02 * (urand(seed) - 0.5),
				        (p->ri - p->rb) + 0.03 * (urand(seed) - 0.3), 2 * GT_PI * urand(seed), 0.15 * urand(seed),
				        2 * GT_PI * urand(seed), 0, rel, Rrel);
			} else {
				randomRel(p, sub, seed, rel, Rrel);
			}
			pairPose(p, pL, RL, rel, Rrel, pos, dcm);
			if (cls == C_NEAR || cls == C_RIM) {
				/* towards contact along a random direction with a component towards the wall */
				double dir[3], target;
				for (int k = 0; k < 3; ++k)
					dir[k] = 2 * urand(seed) - 1;
				double nn = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
				for (int k = 0; k < 3; ++k)
					dir[k] /= nn;
				if (cls == C_NEAR) {
					double mag = pow(10, -7 - 2 * urand(seed)); /* 1e-9 .. 1e-7 m */
					target = (urand(seed) < 0.5 ? 1 : -1) * mag;
				} else {
					target = -pow(10, -7 + 4 * urand(seed));
				}
				if (!toTarget(p, pos, (const double(*)[3][3])dcm, dir, target, cls == C_NEAR ? 1 : 2))
					continue;
			}
			made++;
			comparePose(p, (const double(*)[3])pos, (const double(*)[3][3])dcm, kClass[cls], i,
			            cls == C_NEAR || cls == C_RIM, seed, &cs);
		}
		printf("%-22s %-14s %5d poses: %5d apart (worst |err| %.2e m), %4d overlapping (%d bracketed), frame "
		       "invariance %.2e m; searched to 1e-6 m: %d above exact, worst %.2e m above the oracle, %.2e m above the depth\n",
		       p->name, kClass[cls], made, cs.apart, cs.worst, cs.overlap, cs.bracketed, cs.worstFrame, cs.loosened,
		       cs.worstLoose, cs.worstLooseDepth);
		st->apart += cs.apart;
		st->overlap += cs.overlap;
		st->worst = fmax(st->worst, cs.worst);
		st->worstFrame = fmax(st->worstFrame, cs.worstFrame);
		st->loosened += cs.loosened;
	}
}

int main(int argc, char **argv)
{
	/* poses per class and shape pair (a quarter of that near touch and at the rim); more
	 * with an argument or SS_ORACLE_POSES */
	const char *env = getenv("SS_ORACLE_POSES");
#if defined(__SANITIZE_ADDRESS__)
	/* the sanitizer pass checks memory safety of the same paths; -O0 + ASan runs the exact
	 * queries ~10x slower, so it takes fewer poses (the optimised pass keeps 400) */
	const int defaultPoses = 30;
#else
	/* 400 per class: 1800 poses per shape pair, 7200 in all (about 15 s CPU in the optimised
	 * build; the exact oracle costs about 0.2 ms a value, the code's escape depths most of
	 * the rest) */
	const int defaultPoses = 400;
#endif
	int n = argc > 1 ? atoi(argv[1]) : (env ? atoi(env) : defaultPoses);
	double tStart = nowSec();
	setvbuf(stdout, NULL, _IOLBF, 0);
	oracleSelfCheck();
	Pair pairs[] = {
		{"frustum (paper)", 0.6, 0.62, 1.0, 0.45, 0.25, 0.9, 2.0, -0.95, NULL},
		{"cone", 0.6, 0.62, 1.0, 0.45, 0.0, 0.9, 2.0, -0.95, NULL},
		{"cylinder", 0.6, 0.62, 1.0, 0.45, 0.45, 0.9, 2.0, -0.95, NULL},
		{"tight frustum", 0.6, 0.62, 2.0, 0.595, 0.25, 1.6, 2.0, -0.95, NULL},
	};
	for (size_t i = 0; i < sizeof pairs / sizeof pairs[0]; ++i)
		pairBuild(&pairs[i]);
	unsigned long long seed = 2026;
	Stats st;
	memset(&st, 0, sizeof st);
	issuePoses(&pairs[0], &pairs[3], &st, &seed);
	for (size_t i = 0; i < sizeof pairs / sizeof pairs[0]; ++i)
		randomClass(&pairs[i], n, &seed, &st);
	printf("%d checks, %d failures; apart %d (worst %.2e m), overlapping %d; frame invariance worst %.2e m\n", gChecks,
	       gFail, st.apart, st.worst, st.overlap, st.worstFrame);
	check(orx_budgetHits == 0, "the oracle stopped at its budget %ld times", orx_budgetHits);
	printf("searched to 1e-6 m (the envelope samples' tolerance): %d poses above the exact value\n", st.loosened);
	check(st.loosened > 0, "no tolerant query stopped above the exact value: the search tolerance is not tested");
	printf("%ld code queries, %.1f us each on average (overlaps: the escape depth); oracle %ld segment solves; "
	       "%.1f s in all\n",
	       gQueries, 1e6 * gQueryTime / (gQueries ? gQueries : 1), orx_solves, nowSec() - tStart);
	for (size_t i = 0; i < sizeof pairs / sizeof pairs[0]; ++i)
		gt_free(pairs[i].t);
	return gFail ? 1 : 0;
}
