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

static double absRho(const ssDispersion *d) { return fabs(clampRho(d->rho)); }

int ssStdNormal_Build(const ssScenario *s, ssStdNormalMap *map, ssDiag *diag)
{
	memset(map, 0, sizeof *map);
	map->scenario = s;
	int n = s->dispersionCount;
	size_t cells = (size_t)(n > 0 ? n : 1);
	map->dispersionCount = n;
	map->variableOf = calloc(cells, sizeof *map->variableOf);
	map->dispersionOf = calloc(cells, sizeof *map->dispersionOf);
	map->groupOf = calloc(cells, sizeof *map->groupOf);
	map->memberOf = calloc(cells, sizeof *map->memberOf);
	map->groupSize = calloc(cells, sizeof *map->groupSize);
	map->groupMembers = calloc(cells, sizeof *map->groupMembers);
	map->memberVar = calloc(cells, sizeof *map->memberVar);
	map->cholesky = calloc(cells, sizeof *map->cholesky);
	int *source = calloc(cells, sizeof *source);
	int *placed = calloc(cells, sizeof *placed);
	int rc = 0;
	if (!map->variableOf || !map->dispersionOf || !map->groupOf || !map->memberOf ||
	    !map->groupSize || !map->groupMembers || !map->memberVar || !map->cholesky || !source ||
	    !placed) {
		rc = -1;
		goto done;
	}
	for (int k = 0; k < n; ++k) {
		map->variableOf[k] = -1;
		map->groupOf[k] = -1;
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
	/* then each group, groups in the order of their first member */
	for (int k = 0; k < n && rc == 0; ++k) {
		const ssDispersion *d = &s->dispersions[k];
		if (source[k] != -1 || placed[k]) continue;
		int g = map->groupCount++;
		int m = 0;
		int *members = map->groupMembers[g] = calloc(cells, sizeof *members);
		int *vars = map->memberVar[g] = calloc(cells, sizeof *vars);
		if (!members || !vars) {
			rc = -1;
			break;
		}
		for (int j = k; j < n; ++j) {
			if (source[j] != -1 || placed[j] || !sameGroup(d, &s->dispersions[j])) continue;
			/* insertion by |rho| descending (stable): the pivot order */
			int at = m++;
			while (at > 0 && absRho(&s->dispersions[members[at - 1]]) < absRho(&s->dispersions[j])) {
				members[at] = members[at - 1];
				--at;
			}
			members[at] = j;
			placed[j] = 1;
		}
		map->groupSize[g] = m;
		double *L = map->cholesky[g] = calloc((size_t)(m * m), sizeof *L);
		if (!L) {
			rc = -1;
			break;
		}
		/* C_ij = rho_i rho_j (i != j), 1 on the diagonal; Cholesky-Banachiewicz. A pivot
		 * that vanishes (a second |rho| = 1) leaves that member determined by the earlier
		 * ones: its column stays zero and it takes no variable. */
		for (int i = 0; i < m; ++i) {
			double ri = clampRho(s->dispersions[members[i]].rho);
			for (int j = 0; j <= i; ++j) {
				double rj = clampRho(s->dispersions[members[j]].rho);
				double c = i == j ? 1.0 : ri * rj;
				for (int l = 0; l < j; ++l) c -= L[i * m + l] * L[j * m + l];
				if (i == j)
					L[i * m + i] = c > 1e-12 ? sqrt(c) : 0.0;
				else
					L[i * m + j] = L[j * m + j] > 0.0 ? c / L[j * m + j] : 0.0;
			}
			vars[i] = L[i * m + i] > 0.0 ? map->dim : -1;
			map->groupOf[members[i]] = g;
			map->memberOf[members[i]] = i;
			if (vars[i] >= 0) {
				map->variableOf[members[i]] = map->dim;
				map->dispersionOf[map->dim++] = members[i];
			}
		}
	}
	/* shared copies take their source's variable and group place */
	for (int k = 0; k < n; ++k)
		if (source[k] >= 0) {
			map->variableOf[k] = map->variableOf[source[k]];
			map->groupOf[k] = map->groupOf[source[k]];
			map->memberOf[k] = map->memberOf[source[k]];
		}
done:
	free(source);
	free(placed);
	if (rc != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory");
		ssStdNormal_Free(map);
	}
	return rc;
}

void ssStdNormal_Free(ssStdNormalMap *map)
{
	for (int g = 0; g < map->groupCount; ++g) {
		if (map->cholesky) free(map->cholesky[g]);
		if (map->groupMembers) free(map->groupMembers[g]);
		if (map->memberVar) free(map->memberVar[g]);
	}
	free(map->cholesky);
	free(map->groupMembers);
	free(map->memberVar);
	free(map->variableOf);
	free(map->dispersionOf);
	free(map->groupOf);
	free(map->memberOf);
	free(map->groupSize);
	memset(map, 0, sizeof *map);
}

/* The normal score of dispersion k: u of its variable when ungrouped, row i of L u within
 * a group (over the members that have variables). */
double ssStdNormal_Score(const ssStdNormalMap *map, const double *u, int k)
{
	int g = map->groupOf[k];
	if (g < 0) {
		int v = map->variableOf[k];
		return v < 0 ? 0.0 : u[v];
	}
	int m = map->groupSize[g], i = map->memberOf[k];
	const double *L = map->cholesky[g];
	double z = 0.0;
	for (int j = 0; j <= i; ++j)
		if (map->memberVar[g][j] >= 0) z += L[i * m + j] * u[map->memberVar[g][j]];
	return z;
}

void ssStdNormal_ToValues(const ssStdNormalMap *map, const double *u, double *values)
{
	const ssScenario *s = map->scenario;
	for (int k = 0; k < map->dispersionCount; ++k) {
		const ssDispersion *d = &s->dispersions[k];
		values[k] = d->kind == SS_DIST_FIXED ? d->nominal : marginalValue(d, ssStdNormal_Score(map, u, k));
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
	/* each group's scores are L u: forward substitution over the members with variables
	 * (in pivot order, so the earlier variables are already solved) */
	for (int g = 0; g < map->groupCount; ++g) {
		int m = map->groupSize[g];
		const double *L = map->cholesky[g];
		for (int i = 0; i < m; ++i) {
			int v = map->memberVar[g][i];
			if (v < 0) continue;
			double z = u[v];
			for (int j = 0; j < i; ++j)
				if (map->memberVar[g][j] >= 0) z -= L[i * m + j] * u[map->memberVar[g][j]];
			u[v] = z / L[i * m + i];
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
