/*
 * Support functions, GJK distance and libccd penetration (see convex.h, docs/contact.md).
 */
#include "contact/convex.h"

#include <ccd/ccd.h>
#include <math.h>
#include <string.h>

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void sub3(const double a[3], const double b[3], double o[3])
{
	o[0] = a[0] - b[0];
	o[1] = a[1] - b[1];
	o[2] = a[2] - b[2];
}
static void cross3(const double a[3], const double b[3], double o[3])
{
	double t0 = a[1] * b[2] - a[2] * b[1], t1 = a[2] * b[0] - a[0] * b[2], t2 = a[0] * b[1] - a[1] * b[0];
	o[0] = t0;
	o[1] = t1;
	o[2] = t2;
}

void ssCvx_SetPose(ssCvx *s, const double R[3][3], const double p[3])
{
	memcpy(s->R, R, sizeof s->R);
	memcpy(s->p, p, sizeof s->p);
}

/* Support in the local frame for local direction d. */
static void supportLocal(const ssCvx *s, const double d[3], double o[3])
{
	switch (s->kind) {
	case SS_CVX_SPHERE: {
		double n = sqrt(dot3(d, d));
		if (n > 0) {
			o[0] = s->a * d[0] / n;
			o[1] = s->a * d[1] / n;
			o[2] = s->a * d[2] / n;
		} else {
			o[0] = s->a;
			o[1] = o[2] = 0;
		}
		return;
	}
	case SS_CVX_BOX:
		o[0] = d[0] >= 0 ? s->a : -s->a;
		o[1] = d[1] >= 0 ? s->b : -s->b;
		o[2] = d[2] >= 0 ? s->c : -s->c;
		return;
	case SS_CVX_CAPSULE: {
		double n = sqrt(dot3(d, d));
		double k = n > 0 ? s->a / n : 0;
		o[0] = (d[0] >= 0 ? s->h : -s->h) + k * d[0];
		o[1] = k * d[1];
		o[2] = k * d[2];
		if (n == 0)
			o[0] = s->h + s->a;
		return;
	}
	case SS_CVX_CYLINDER:
	case SS_CVX_FRUSTUM: {
		double rho = sqrt(d[1] * d[1] + d[2] * d[2]);
		double r0 = s->a, r1 = s->kind == SS_CVX_CYLINDER ? s->a : s->b;
		/* the hull of the two end discs: pick the disc with the larger support value */
		double v0 = -s->h * d[0] + r0 * rho, v1 = s->h * d[0] + r1 * rho;
		double x = v1 >= v0 ? s->h : -s->h, r = v1 >= v0 ? r1 : r0;
		o[0] = x;
		if (rho > 0) {
			o[1] = r * d[1] / rho;
			o[2] = r * d[2] / rho;
		} else {
			o[1] = r;
			o[2] = 0;
		}
		return;
	}
	case SS_CVX_POINTS: {
		int best = 0;
		double bv = -HUGE_VAL;
		for (int i = 0; i < s->npts; ++i) {
			double v = dot3(d, s->pts + 3 * i);
			if (v > bv) {
				bv = v;
				best = i;
			}
		}
		memcpy(o, s->pts + 3 * best, 3 * sizeof(double));
		return;
	}
	case SS_CVX_RECT: {
		double ey = s->own[0], ez = s->own[1]; /* cos c, sin c (ssCvx_MakeRect) */
		double r = d[1] * ey + d[2] * ez >= 0 ? s->b : s->a;
		o[0] = d[0] >= 0 ? s->h : -s->h;
		o[1] = r * ey;
		o[2] = r * ez;
		return;
	}
	}
	o[0] = o[1] = o[2] = 0;
}

void ssCvx_Support(const ssCvx *s, const double d[3], double out[3])
{
	double dl[3], ol[3];
	for (int i = 0; i < 3; ++i)
		dl[i] = s->R[0][i] * d[0] + s->R[1][i] * d[1] + s->R[2][i] * d[2];
	supportLocal(s, dl, ol);
	for (int i = 0; i < 3; ++i)
		out[i] = s->R[i][0] * ol[0] + s->R[i][1] * ol[1] + s->R[i][2] * ol[2] + s->p[i];
}

void ssCvx_Center(const ssCvx *s, double out[3])
{
	double cl[3] = {0, 0, 0};
	if (s->kind == SS_CVX_POINTS && s->npts > 0) {
		for (int i = 0; i < s->npts; ++i)
			for (int k = 0; k < 3; ++k)
				cl[k] += s->pts[3 * i + k];
		for (int k = 0; k < 3; ++k)
			cl[k] /= s->npts;
	} else if (s->kind == SS_CVX_RECT) {
		double r = 0.5 * (s->a + s->b);
		cl[1] = r * s->own[0];
		cl[2] = r * s->own[1];
	}
	for (int i = 0; i < 3; ++i)
		out[i] = s->R[i][0] * cl[0] + s->R[i][1] * cl[1] + s->R[i][2] * cl[2] + s->p[i];
}

/* Separating-axis depth along unit n: translating B by h n with h = h_A(n) + h_B(-n) makes
 * n a separating direction, so h is an upper bound of the penetration depth and equals it at
 * the minimising n. pa, pb: the supporting points (deepest points of A and B along n). */
double ssCvx_SepDepth(const ssCvx *A, const ssCvx *B, const double n[3], double pa[3], double pb[3])
{
	double mn[3] = {-n[0], -n[1], -n[2]};
	ssCvx_Support(A, n, pa);
	ssCvx_Support(B, mn, pb);
	return dot3(n, pa) - dot3(n, pb);
}

static void normalise(double v[3])
{
	double n = sqrt(dot3(v, v));
	if (n > 0)
		for (int k = 0; k < 3; ++k)
			v[k] /= n;
}

/* Local minimisation of sepDepth over unit directions around n (curved shapes): pattern
 * search in the tangent plane with shrinking steps. Only ever accepts improvements. */
static double refineDepth(const ssCvx *A, const ssCvx *B, double n[3], double h, double step0)
{
	double pa[3], pb[3];
	for (double step = step0; step > 1e-10; step *= 0.1) {
		for (int rep = 0; rep < 12; ++rep) {
			double t1[3], t2[3], ref[3] = {1, 0, 0};
			if (fabs(n[0]) > 0.8) {
				ref[0] = 0;
				ref[1] = 1;
			}
			cross3(n, ref, t1);
			normalise(t1);
			cross3(n, t1, t2);
			int improved = 0;
			double bestN[3];
			/* h is only piecewise smooth (kinks where the supporting feature changes): a
			 * pattern of two axes alone stalls on ridges, so 12 directions are tried */
			static const double cs[12][2] = {{1, 0}, {0.8660254037844387, 0.5}, {0.5, 0.8660254037844387},
			                                 {0, 1}, {-0.5, 0.8660254037844387}, {-0.8660254037844387, 0.5},
			                                 {-1, 0}, {-0.8660254037844387, -0.5}, {-0.5, -0.8660254037844387},
			                                 {0, -1}, {0.5, -0.8660254037844387}, {0.8660254037844387, -0.5}};
			for (int k = 0; k < 12; ++k) { /* 12 directions, 30 deg apart */
				double m[3], ca = cs[k][0], sa = cs[k][1];
				for (int q = 0; q < 3; ++q)
					m[q] = n[q] + step * (ca * t1[q] + sa * t2[q]);
				normalise(m);
				double hm = ssCvx_SepDepth(A, B, m, pa, pb);
				if (hm < h) {
					h = hm;
					memcpy(bestN, m, sizeof bestN);
					improved = 1;
				}
			}
			if (!improved)
				break;
			memcpy(n, bestN, 3 * sizeof(double));
		}
	}
	return h;
}

/* ------------------------------------------------------------------------------------ */
/* GJK                                                                                  */
/* ------------------------------------------------------------------------------------ */

typedef struct Vert {
	double w[3], a[3], b[3]; /* w = a - b */
} Vert;

typedef struct Simplex {
	int n;
	Vert v[4];
	double lambda[4];
} Simplex;

/* Closest point of segment (v0, v1) to the origin; reduces s. */
static void closestSegment(Simplex *s, double v[3])
{
	const double *A = s->v[0].w, *B = s->v[1].w;
	double ab[3];
	sub3(B, A, ab);
	double den = dot3(ab, ab);
	double t = den > 0 ? -dot3(A, ab) / den : 0;
	if (t <= 0) {
		s->n = 1;
		s->lambda[0] = 1;
	} else if (t >= 1) {
		s->v[0] = s->v[1];
		s->n = 1;
		s->lambda[0] = 1;
	} else {
		s->lambda[0] = 1 - t;
		s->lambda[1] = t;
	}
	for (int k = 0; k < 3; ++k)
		v[k] = 0;
	for (int i = 0; i < s->n; ++i)
		for (int k = 0; k < 3; ++k)
			v[k] += s->lambda[i] * s->v[i].w[k];
}

/* Closest point of triangle (i0, i1, i2 of vs) to the origin (Ericson, Real-Time Collision
 * Detection 5.1.5). Writes the kept vertices and barycentrics into out. */
static void closestTriangle(const Vert *va, const Vert *vb, const Vert *vc, Simplex *out, double v[3])
{
	const double *a = va->w, *b = vb->w, *c = vc->w;
	double ab[3], ac[3], bc[3];
	sub3(b, a, ab);
	sub3(c, a, ac);
	sub3(c, b, bc);
	double d1 = -dot3(ab, a), d2 = -dot3(ac, a);
	if (d1 <= 0 && d2 <= 0) {
		out->n = 1;
		out->v[0] = *va;
		out->lambda[0] = 1;
		goto done;
	}
	double d3 = -dot3(ab, b), d4 = -dot3(ac, b);
	if (d3 >= 0 && d4 <= d3) {
		out->n = 1;
		out->v[0] = *vb;
		out->lambda[0] = 1;
		goto done;
	}
	double vc_ = d1 * d4 - d3 * d2;
	if (vc_ <= 0 && d1 >= 0 && d3 <= 0) {
		double t = d1 / (d1 - d3);
		out->n = 2;
		out->v[0] = *va;
		out->v[1] = *vb;
		out->lambda[0] = 1 - t;
		out->lambda[1] = t;
		goto done;
	}
	double d5 = -dot3(ab, c), d6 = -dot3(ac, c);
	if (d6 >= 0 && d5 <= d6) {
		out->n = 1;
		out->v[0] = *vc;
		out->lambda[0] = 1;
		goto done;
	}
	double vb_ = d5 * d2 - d1 * d6;
	if (vb_ <= 0 && d2 >= 0 && d6 <= 0) {
		double t = d2 / (d2 - d6);
		out->n = 2;
		out->v[0] = *va;
		out->v[1] = *vc;
		out->lambda[0] = 1 - t;
		out->lambda[1] = t;
		goto done;
	}
	double va_ = d3 * d6 - d5 * d4;
	if (va_ <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
		double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
		out->n = 2;
		out->v[0] = *vb;
		out->v[1] = *vc;
		out->lambda[0] = 1 - t;
		out->lambda[1] = t;
		goto done;
	}
	{
		double den = va_ + vb_ + vc_;
		if (!(fabs(den) > 0)) { /* degenerate triangle: best edge */
			Simplex e1 = {2, {*va, *vb}, {0}}, e2 = {2, {*va, *vc}, {0}}, e3 = {2, {*vb, *vc}, {0}};
			double p1[3], p2[3], p3[3];
			closestSegment(&e1, p1);
			closestSegment(&e2, p2);
			closestSegment(&e3, p3);
			double q1 = dot3(p1, p1), q2 = dot3(p2, p2), q3 = dot3(p3, p3);
			*out = q1 <= q2 && q1 <= q3 ? e1 : (q2 <= q3 ? e2 : e3);
			goto done;
		}
		out->n = 3;
		out->v[0] = *va;
		out->v[1] = *vb;
		out->v[2] = *vc;
		out->lambda[1] = vb_ / den;
		out->lambda[2] = vc_ / den;
		out->lambda[0] = 1 - out->lambda[1] - out->lambda[2];
		/* Interior: the barycentrics of a sliver triangle carry an error ~ eps / area^2,
		 * far too much near contact; the projection onto the plane through the normal
		 * (a cross product, accurate) gives the closest point itself to full precision. */
		double n[3];
		cross3(ab, ac, n);
		double nn = dot3(n, n);
		if (nn > 0) {
			double k = dot3(n, a) / nn;
			for (int q = 0; q < 3; ++q)
				v[q] = k * n[q];
			(void)bc;
			return;
		}
	}
done:
	for (int k = 0; k < 3; ++k)
		v[k] = 0;
	for (int i = 0; i < out->n; ++i)
		for (int k = 0; k < 3; ++k)
			v[k] += out->lambda[i] * out->v[i].w[k];
	(void)bc;
}

/* Closest point of the tetrahedron to the origin. Returns 1 when the origin is inside.
 * The closest point is searched on all four faces (not only the ones the origin "sees"):
 * on the sliver tetrahedra that GJK builds near a long edge or face the visibility signs
 * are unreliable, the minimum over all faces is not. The origin counts as inside only when
 * it is clearly (relative margin 1e-12) on the inner side of every face. */
static int closestTetra(Simplex *s, double v[3])
{
	static const int face[4][4] = {{0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 3, 1}, {1, 2, 3, 0}};
	int inside = 1;
	for (int f = 0; f < 4 && inside; ++f) {
		const double *a = s->v[face[f][0]].w, *b = s->v[face[f][1]].w, *c = s->v[face[f][2]].w,
		             *d = s->v[face[f][3]].w;
		double ab[3], ac[3], n[3], ad[3];
		sub3(b, a, ab);
		sub3(c, a, ac);
		cross3(ab, ac, n);
		sub3(d, a, ad);
		double sideO = -dot3(n, a), sideD = dot3(n, ad);
		double scale = sqrt(dot3(n, n)) * (sqrt(dot3(ad, ad)) + sqrt(dot3(a, a)));
		if (!(sideO * sideD > 0) || fabs(sideO) <= 1e-12 * scale || fabs(sideD) <= 1e-12 * scale)
			inside = 0;
	}
	if (inside)
		return 1;
	double best = HUGE_VAL;
	Simplex bestS = *s;
	for (int f = 0; f < 4; ++f) {
		Simplex t;
		double p[3];
		closestTriangle(&s->v[face[f][0]], &s->v[face[f][1]], &s->v[face[f][2]], &t, p);
		double q = dot3(p, p);
		if (q < best) {
			best = q;
			bestS = t;
			memcpy(v, p, sizeof p);
		}
	}
	*s = bestS;
	return 0;
}

static void supportDiff(const ssCvx *A, const ssCvx *B, const double d[3], Vert *out)
{
	double nd[3] = {-d[0], -d[1], -d[2]};
	ssCvx_Support(A, nd, out->a); /* minimise v.x over A - B: A in -v, B in +v */
	ssCvx_Support(B, d, out->b);
	sub3(out->a, out->b, out->w);
}

int ssCvx_Intersect(const ssCvx *A, const ssCvx *B);

static void gjkImpl(const ssCvx *A, const ssCvx *B, const double dir0[3], ssGjkResult *r, int polish)
{
	double v[3];
	if (dir0 && dot3(dir0, dir0) > 0) {
		memcpy(v, dir0, sizeof v);
	} else {
		double ca[3], cb[3];
		ssCvx_Center(A, ca);
		ssCvx_Center(B, cb);
		sub3(ca, cb, v);
		if (!(dot3(v, v) > 0)) {
			v[0] = 1;
			v[1] = v[2] = 0;
		}
	}
	Simplex s;
	memset(&s, 0, sizeof s);
	Vert w;
	supportDiff(A, B, v, &w);
	s.n = 1;
	s.v[0] = w;
	s.lambda[0] = 1;
	memcpy(v, w.w, sizeof v);
	double lower = 0;
	r->overlap = 0;
	memset(r->axis, 0, sizeof r->axis);
	int it;
	for (it = 0; it < 200; ++it) {
		double vv = dot3(v, v);
		double vn = sqrt(vv);
		if (vn <= 1e-15) {
			r->overlap = 1;
			break;
		}
		supportDiff(A, B, v, &w);
		double lb = dot3(v, w.w) / vn;
		if (lb > lower) {
			lower = lb;
			for (int k = 0; k < 3; ++k)
				r->axis[k] = -v[k] / vn;
		}
		if (vn - lower <= 1e-12 + 1e-12 * vn)
			break;
		int dup = 0;
		for (int i = 0; i < s.n; ++i) {
			double d[3];
			sub3(w.w, s.v[i].w, d);
			if (dot3(d, d) <= 1e-26 * (vv + 1e-300) + 1e-40)
				dup = 1;
		}
		if (dup)
			break;
		Simplex prev = s;
		s.v[s.n++] = w;
		double nv[3];
		if (s.n == 2) {
			closestSegment(&s, nv);
		} else if (s.n == 3) {
			Simplex t;
			closestTriangle(&s.v[0], &s.v[1], &s.v[2], &t, nv);
			s = t;
		} else {
			if (closestTetra(&s, nv)) {
				/* Certified: an "inside" verdict on a sliver tetrahedron (GJK near a flat face,
				 * e.g. a tube's meridian rectangle) is round-off, not an overlap, when a
				 * separating axis has already been seen (lower > 0: the plane normal to v at
				 * distance lower separates A and B). Then the previous simplex is the
				 * numerical floor. */
				if (lower > 0) {
					s = prev;
					break;
				}
				r->overlap = 1;
				break;
			}
		}
		if (dot3(nv, nv) >= vv) { /* no progress: numerical floor of the simplex reached */
			s = prev;
			break;
		}
		memcpy(v, nv, sizeof v);
	}
	r->iterations = it;
	/* Never an overlap verdict with a separating axis in hand (lower > 0 is the gap along
	 * the axis v, measured with real support points): report the gap instead. */
	if (r->overlap && lower > 0 && dot3(v, v) > 0) {
		r->overlap = 0;
	}
	/* |v| at the tolerance floor: the origin is on (or, with lower clamped at 0, possibly
	 * well inside) the Minkowski difference: report an overlap so that the caller measures
	 * the depth (0 when merely touching) */
	if (!r->overlap && dot3(v, v) <= 1e-22)
		r->overlap = 1;
	if (r->overlap) {
		r->distance = 0;
		/* no witness points inside an overlap: defined zeros, so a caller that reads them
		 * (contact.c's touching case) falls back to the centre-to-centre normal instead of
		 * stack garbage */
		memset(r->pa, 0, sizeof r->pa);
		memset(r->pb, 0, sizeof r->pb);
		return;
	}
	double pa[3] = {0, 0, 0}, pb[3] = {0, 0, 0};
	for (int i = 0; i < s.n; ++i)
		for (int k = 0; k < 3; ++k) {
			pa[k] += s.lambda[i] * s.v[i].a[k];
			pb[k] += s.lambda[i] * s.v[i].b[k];
		}
	memcpy(r->pa, pa, sizeof pa);
	memcpy(r->pb, pb, sizeof pb);
	double dd[3];
	sub3(pa, pb, dd);
	r->distance = sqrt(dot3(dd, dd));
	/* An apart verdict with no separating axis seen (lower <= 0: GJK stopped on a stall or
	 * duplicate support before certifying) is checked by the dual search below even on the
	 * fast path, and, when that finds no separating axis either, by libccd's MPR
	 * intersection test (an independent algorithm): a missed contact is worse than a slow
	 * query. */
	if (!(lower > 0) && !polish) {
		double n[3] = {-dd[0], -dd[1], -dd[2]}, qa[3], qb[3];
		normalise(n);
		double h = ssCvx_SepDepth(A, B, n, qa, qb);
		h = refineDepth(A, B, n, h, 3e-2);
		if (-h > lower) {
			lower = -h;
			memcpy(r->axis, n, sizeof r->axis);
		}
		if (lower < r->distance)
			r->distance = lower > 0 ? lower : r->distance;
	}
	if (!(lower > 0) && ssCvx_Intersect(A, B)) {
		r->overlap = 1;
		r->distance = 0;
		return;
	}
	if (polish && r->distance - lower > 1e-10 * (1 + r->distance)) {
		/* Stalled before the bounds met: near contact along a long edge or face the simplex
		 * becomes a sliver and the direction v is poor. Polish through the dual: the gap
		 * g(n) = -(h_A(n) + h_B(-n)) is a lower bound of the distance for every unit n
		 * (from A to B) and equals it at the best n; maximise it from n = -v / |v|. The
		 * result is the larger lower bound (conservative); the points stay GJK's. */
		double n[3] = {-dd[0], -dd[1], -dd[2]}, qa[3], qb[3];
		normalise(n);
		double h = ssCvx_SepDepth(A, B, n, qa, qb);
		/* the direction error is of the order of the bound gap over the shape size (~1 m
		 * here; the start step only sets the cost, a larger error is still found) */
		double gap = r->distance - lower;
		h = refineDepth(A, B, n, h, fmin(3e-2, fmax(1e-7, 10 * gap)));
		if (-h > lower) {
			lower = -h;
			memcpy(r->axis, n, sizeof r->axis);
		}
		if (lower < r->distance)
			r->distance = lower > 0 ? lower : 0;
	}
}

void ssGjk_Distance(const ssCvx *A, const ssCvx *B, const double dir0[3], ssGjkResult *r)
{
	gjkImpl(A, B, dir0, r, 1);
}

void ssGjk_DistanceFast(const ssCvx *A, const ssCvx *B, const double dir0[3], ssGjkResult *r)
{
	gjkImpl(A, B, dir0, r, 0);
}

/* ------------------------------------------------------------------------------------ */
/* libccd penetration                                                                   */
/* ------------------------------------------------------------------------------------ */

static void ccdSupport(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *vec)
{
	double d[3] = {dir->v[0], dir->v[1], dir->v[2]}, o[3];
	ssCvx_Support((const ssCvx *)obj, d, o);
	vec->v[0] = o[0];
	vec->v[1] = o[1];
	vec->v[2] = o[2];
}

static void ccdCenter(const void *obj, ccd_vec3_t *c)
{
	double o[3];
	ssCvx_Center((const ssCvx *)obj, o);
	c->v[0] = o[0];
	c->v[1] = o[1];
	c->v[2] = o[2];
}

/* libccd's MPR intersection test (1 when the shapes intersect or touch). */
int ssCvx_Intersect(const ssCvx *A, const ssCvx *B)
{
	ccd_t ccd;
	CCD_INIT(&ccd);
	ccd.support1 = ccdSupport;
	ccd.support2 = ccdSupport;
	ccd.center1 = ccdCenter;
	ccd.center2 = ccdCenter;
	ccd.max_iterations = 500;
	ccd.mpr_tolerance = 1e-12;
	return ccdMPRIntersect(A, B, &ccd) ? 1 : 0;
}

int ssCvx_Penetration(const ssCvx *A, const ssCvx *B, double *depth, double dir[3], double pos[3])
{
	ccd_t ccd;
	CCD_INIT(&ccd);
	ccd.support1 = ccdSupport;
	ccd.support2 = ccdSupport;
	ccd.center1 = ccdCenter;
	ccd.center2 = ccdCenter;
	ccd.max_iterations = 500;
	ccd.mpr_tolerance = 1e-12;
	ccd.epa_tolerance = 1e-12;
	ccd.dist_tolerance = 1e-12;
	ccd_real_t d1 = 0, d2 = 0;
	ccd_vec3_t dir1, pos1, dir2, pos2;
	int ok1 = ccdMPRPenetration(A, B, &ccd, &d1, &dir1, &pos1) == 0;
	/* EPA gives the minimal translation for polytopes. On curved shapes it converges only
	 * by adding many faces (milliseconds per call at tight tolerance), so there it is run
	 * with a few iterations for a second starting direction only; the separating-axis
	 * refinement below does the precision. */
	if (A->curved || B->curved) {
		ccd.max_iterations = 12;
		ccd.epa_tolerance = 1e-4;
	}
	int ok2 = ccdGJKPenetration(A, B, &ccd, &d2, &dir2, &pos2) == 0;
	if (!ok1 && !ok2)
		return -1;
	/* Both libccd depths come from polytopes inscribed in the Minkowski difference (lower
	 * bounds on curved shapes). Score each direction by its exact separating-axis depth
	 * (an upper bound) and keep the smaller; refine it on curved shapes. */
	double best = HUGE_VAL, bn[3] = {1, 0, 0}, bp[3] = {0, 0, 0};
	for (int c = 0; c < 2; ++c) {
		if (!(c ? ok2 : ok1))
			continue;
		const ccd_vec3_t *dv = c ? &dir2 : &dir1;
		double n[3] = {dv->v[0], dv->v[1], dv->v[2]}, pa[3], pb[3];
		normalise(n);
		if (!(dot3(n, n) > 0))
			continue;
		double h = ssCvx_SepDepth(A, B, n, pa, pb);
		if (h < best) {
			best = h;
			memcpy(bn, n, sizeof bn);
			const ccd_vec3_t *pv = c ? &pos2 : &pos1;
			for (int k = 0; k < 3; ++k)
				bp[k] = pv->v[k];
		}
	}
	/* a third candidate, robust when libccd's portal or polytope is degenerate (parallel
	 * faces barely touching): the centre-to-centre direction. Only as an extra: alone it is
	 * a loose bound (at a mere touch libccd reports no overlap and the depth is 0). */
	if (best < HUGE_VAL) {
		double ca[3], cb[3], n[3], pa[3], pb[3];
		ssCvx_Center(A, ca);
		ssCvx_Center(B, cb);
		sub3(cb, ca, n);
		normalise(n);
		if (dot3(n, n) > 0) {
			double h = ssCvx_SepDepth(A, B, n, pa, pb);
			if (h < best) {
				best = h;
				memcpy(bn, n, sizeof bn);
				for (int k = 0; k < 3; ++k)
					bp[k] = 0.5 * (pa[k] + pb[k]);
			}
		}
	}
	if (best == HUGE_VAL)
		return -1;
	if (A->curved || B->curved)
		best = refineDepth(A, B, bn, best, 1e-2);
	*depth = best > 0 ? best : 0;
	/* the contact point is libccd's (from its portal or polytope face): the supporting
	 * points themselves are arbitrary on a face (a box returns a corner) */
	for (int k = 0; k < 3; ++k) {
		dir[k] = bn[k];
		pos[k] = bp[k];
	}
	return 0;
}
