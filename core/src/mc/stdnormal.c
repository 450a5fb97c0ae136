/* The dispersions as independent standard normals and back (see stdnormal.h). */
#include "mc/stdnormal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mc/mc.h"

/* Phi(z) and Phi(-z) are both formed where they are small, so the map keeps its precision
 * in either tail (Phi(5) rounds to within 1e-16 of 1, Phi(-5) = 2.9e-7 keeps 16 digits). */
static double upperTail(double z) { return ssMc_NormalCdf(-z); }

/* The value of dispersion d at normal score z (its marginal's quantile of Phi(z)). */
static double marginalValue(const ssDispersion *d, double z)
{
	double w = upperTail(fabs(z)); /* the tail beyond |z|: the smaller of Phi(z), 1 - Phi(z) */
	switch (d->kind) {
	case SS_DIST_NORMAL:
		return d->nominal + d->sd * z;
	case SS_DIST_UNIFORM:
		/* from the end the score is nearer to, so a small tail probability is not lost in
		 * 1 - w */
		return z <= 0.0 ? (d->nominal - d->halfWidth) + 2.0 * d->halfWidth * w
		                : (d->nominal + d->halfWidth) - 2.0 * d->halfWidth * w;
	case SS_DIST_TRUNCNORMAL: {
		if (!(d->sd > 0.0)) {
			double x = d->nominal;
			return x < d->lo ? d->lo : (x > d->hi ? d->hi : x);
		}
		double a = (d->lo - d->nominal) / d->sd, b = (d->hi - d->nominal) / d->sd;
		double pa = ssMc_NormalCdf(a), pb = ssMc_NormalCdf(b);
		double qa = upperTail(a), qb = upperTail(b);
		/* the truncated quantile t: Phi(t) = Phi(a) + F (Phi(b) - Phi(a)), F = Phi(z), in the
		 * lower-tail form where Phi(t) < 1/2 and the upper-tail form otherwise */
		double lower = z <= 0.0 ? pa + w * (pb - pa) : pb - w * (pb - pa);
		double upper = z <= 0.0 ? qa - w * (qa - qb) : qb + w * (qa - qb);
		double t = lower < 0.5 ? ssMc_NormalQuantile(lower) : -ssMc_NormalQuantile(upper);
		if (t < a) t = a;
		if (t > b) t = b;
		double x = d->nominal + d->sd * t;
		if (x < d->lo) x = d->lo;
		if (x > d->hi) x = d->hi;
		return x;
	}
	case SS_DIST_FIXED:
		break;
	}
	return d->nominal;
}

/* The normal score of value x of dispersion d (marginalValue's inverse); NaN outside the
 * open support. */
static double marginalScore(const ssDispersion *d, double x)
{
	switch (d->kind) {
	case SS_DIST_NORMAL:
		return d->sd > 0.0 ? (x - d->nominal) / d->sd : NAN;
	case SS_DIST_UNIFORM: {
		if (!(d->halfWidth > 0.0)) return NAN;
		if (x <= d->nominal) {
			double p = (x - (d->nominal - d->halfWidth)) / (2.0 * d->halfWidth);
			return p > 0.0 ? ssMc_NormalQuantile(p) : NAN;
		}
		double q = ((d->nominal + d->halfWidth) - x) / (2.0 * d->halfWidth);
		return q > 0.0 ? -ssMc_NormalQuantile(q) : NAN;
	}
	case SS_DIST_TRUNCNORMAL: {
		if (!(d->sd > 0.0) || !(x > d->lo && x < d->hi)) return NAN;
		double a = (d->lo - d->nominal) / d->sd, b = (d->hi - d->nominal) / d->sd;
		double t = (x - d->nominal) / d->sd;
		double f, g; /* F = Phi(z) and G = 1 - F, each formed where it is accurate */
		if (t <= 0.0) {
			double pa = ssMc_NormalCdf(a), pb = ssMc_NormalCdf(b), pt = ssMc_NormalCdf(t);
			f = (pt - pa) / (pb - pa);
			g = (pb - pt) / (pb - pa);
		} else {
			double qa = upperTail(a), qb = upperTail(b), qt = upperTail(t);
			f = (qa - qt) / (qa - qb);
			g = (qt - qb) / (qa - qb);
		}
		if (!(f > 0.0) || !(g > 0.0)) return NAN;
		return f <= g ? ssMc_NormalQuantile(f) : -ssMc_NormalQuantile(g);
	}
	case SS_DIST_FIXED:
		break;
	}
	return NAN;
}

static double clampRho(double rho) { return rho > 1.0 ? 1.0 : (rho < -1.0 ? -1.0 : rho); }

/* Same draw as an earlier dispersion (a shared copy): the same stream identity and copy,
 * the rule of mc/sample.c's streams. Returns that dispersion or -1. */
static int drawSource(const ssScenario *s, int k)
{
	const ssDispersion *d = &s->dispersions[k];
	for (int j = 0; j < k; ++j) {
		const ssDispersion *e = &s->dispersions[j];
		if (e->kind != SS_DIST_FIXED && e->streamId == d->streamId && e->copy == d->copy) return j;
	}
	return -1;
}

static int sameGroup(const ssDispersion *a, const ssDispersion *b)
{
	return a->group && b->group && a->group[0] && !strcmp(a->group, b->group);
}

int ssStdNormal_Build(const ssScenario *s, ssStdNormalMap *map, ssDiag *diag)
{
	memset(map, 0, sizeof *map);
	map->scenario = s;
	int n = s->dispersionCount;
	map->dispersionCount = n;
	map->variableOf = calloc((size_t)(n > 0 ? n : 1), sizeof *map->variableOf);
	map->dispersionOf = calloc((size_t)(n > 0 ? n : 1), sizeof *map->dispersionOf);
	map->groupStart = calloc((size_t)(n > 0 ? n : 1), sizeof *map->groupStart);
	map->groupSize = calloc((size_t)(n > 0 ? n : 1), sizeof *map->groupSize);
	map->cholesky = calloc((size_t)(n > 0 ? n : 1), sizeof *map->cholesky);
	int *source = calloc((size_t)(n > 0 ? n : 1), sizeof *source);
	int *placed = calloc((size_t)(n > 0 ? n : 1), sizeof *placed);
	if (!map->variableOf || !map->dispersionOf || !map->groupStart || !map->groupSize ||
	    !map->cholesky || !source || !placed) {
		free(source);
		free(placed);
		ssStdNormal_Free(map);
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory");
		return -1;
	}
	for (int k = 0; k < n; ++k) {
		map->variableOf[k] = -1;
		source[k] = s->dispersions[k].kind == SS_DIST_FIXED ? -2 : drawSource(s, k);
	}
	/* ungrouped draws first, in dispersion order */
	for (int k = 0; k < n; ++k) {
		const ssDispersion *d = &s->dispersions[k];
		if (source[k] != -1 || (d->group && d->group[0])) continue;
		map->variableOf[k] = map->dim;
		map->dispersionOf[map->dim++] = k;
		placed[k] = 1;
	}
	/* then each group's draws together, groups in the order of their first member */
	int rc = 0;
	for (int k = 0; k < n && rc == 0; ++k) {
		const ssDispersion *d = &s->dispersions[k];
		if (source[k] != -1 || placed[k]) continue;
		int g = map->groupCount++;
		map->groupStart[g] = map->dim;
		for (int j = k; j < n; ++j) {
			if (source[j] != -1 || placed[j] || !sameGroup(d, &s->dispersions[j])) continue;
			map->variableOf[j] = map->dim;
			map->dispersionOf[map->dim++] = j;
			placed[j] = 1;
		}
		int m = map->groupSize[g] = map->dim - map->groupStart[g];
		double *L = map->cholesky[g] = calloc((size_t)(m * m), sizeof *L);
		if (!L) {
			ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory");
			rc = -1;
			break;
		}
		/* C_ij = rho_i rho_j (i != j), 1 on the diagonal; Cholesky-Banachiewicz */
		for (int i = 0; i < m && rc == 0; ++i) {
			double ri = clampRho(s->dispersions[map->dispersionOf[map->groupStart[g] + i]].rho);
			for (int j = 0; j <= i; ++j) {
				double rj = clampRho(s->dispersions[map->dispersionOf[map->groupStart[g] + j]].rho);
				double c = i == j ? 1.0 : ri * rj;
				for (int l = 0; l < j; ++l) c -= L[i * m + l] * L[j * m + l];
				if (i == j) {
					/* a pivot this small leaves the member determined by the others (two
					 * |rho| = 1): no bijection with independent normals exists */
					if (!(c > 1e-12)) {
						const ssDispersion *e = &s->dispersions[map->dispersionOf[map->groupStart[g] + i]];
						ssDiag_Add(diag, SS_DIAG_ERROR, s->path, e->loc.line, e->loc.column, e->path,
						           "correlation group '%s' is singular (two members with |rho| = 1 "
						           "or nearly): the rare-event methods need each member to keep an "
						           "independent part; use |rho| < 1",
						           d->group);
						rc = -1;
						break;
					}
					L[i * m + i] = sqrt(c);
				} else {
					L[i * m + j] = c / L[j * m + j];
				}
			}
		}
	}
	/* shared copies take their source's variable */
	for (int k = 0; k < n; ++k)
		if (source[k] >= 0) map->variableOf[k] = map->variableOf[source[k]];
	free(source);
	free(placed);
	if (rc != 0) ssStdNormal_Free(map);
	return rc;
}

void ssStdNormal_Free(ssStdNormalMap *map)
{
	if (map->cholesky)
		for (int g = 0; g < map->groupCount; ++g) free(map->cholesky[g]);
	free(map->cholesky);
	free(map->variableOf);
	free(map->dispersionOf);
	free(map->groupStart);
	free(map->groupSize);
	memset(map, 0, sizeof *map);
}

/* The variable's normal score: u itself when ungrouped, row v of L u within a group. */
static double variableScore(const ssStdNormalMap *map, const double *u, int v)
{
	for (int g = 0; g < map->groupCount; ++g) {
		int start = map->groupStart[g], m = map->groupSize[g];
		if (v < start || v >= start + m) continue;
		int i = v - start;
		const double *L = map->cholesky[g];
		double z = 0.0;
		for (int j = 0; j <= i; ++j) z += L[i * m + j] * u[start + j];
		return z;
	}
	return u[v];
}

double ssStdNormal_Score(const ssStdNormalMap *map, const double *u, int k)
{
	int v = map->variableOf[k];
	return v < 0 ? 0.0 : variableScore(map, u, v);
}

void ssStdNormal_ToValues(const ssStdNormalMap *map, const double *u, double *values)
{
	const ssScenario *s = map->scenario;
	for (int k = 0; k < map->dispersionCount; ++k) {
		const ssDispersion *d = &s->dispersions[k];
		int v = map->variableOf[k];
		values[k] = v < 0 ? d->nominal : marginalValue(d, variableScore(map, u, v));
	}
}

int ssStdNormal_FromValues(const ssStdNormalMap *map, const double *values, double *u)
{
	const ssScenario *s = map->scenario;
	for (int v = 0; v < map->dim; ++v) {
		int k = map->dispersionOf[v];
		u[v] = marginalScore(&s->dispersions[k], values[k]);
		if (!isfinite(u[v])) return -1;
	}
	/* the scores of each group are L u: forward substitution, in place */
	for (int g = 0; g < map->groupCount; ++g) {
		int start = map->groupStart[g], m = map->groupSize[g];
		const double *L = map->cholesky[g];
		for (int i = 0; i < m; ++i) {
			double z = u[start + i];
			for (int j = 0; j < i; ++j) z -= L[i * m + j] * u[start + j];
			u[start + i] = z / L[i * m + i];
		}
	}
	return 0;
}

const char *ssStdNormal_Name(const ssStdNormalMap *map, int v)
{
	if (v < 0 || v >= map->dim) return "?";
	const char *p = map->scenario->dispersions[map->dispersionOf[v]].path;
	return p ? p : "?";
}
