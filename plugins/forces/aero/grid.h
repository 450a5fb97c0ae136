/*
 * A table of values on a rectilinear grid of three independent variables, given as rows
 * (x0, x1, x2, v_0 .. v_{n-1}) in any order, with multilinear interpolation. It is how the
 * aero plugin holds its coefficient tables (Mach, alpha, beta) and its proximity increments
 * (axial offset, radial offset, azimuth).
 *
 * Every combination of the distinct values of each variable must appear exactly once (a
 * full grid). A variable with one distinct value is one the table does not depend on: it
 * is not interpolated and never out of range. Header only: the plugin includes it.
 */
#ifndef SS_AERO_GRID_H
#define SS_AERO_GRID_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SS_GRID_DIMS 3
#define SS_GRID_MAXVALUES 8

typedef struct ssGrid {
	int n[SS_GRID_DIMS];        /* distinct values per variable */
	double *axis[SS_GRID_DIMS]; /* their sorted values */
	int values;                 /* dependent values per grid point */
	double *data;               /* n0 x n1 x n2 x values, variable 0 slowest */
} ssGrid;

static inline void ssGrid_Free(ssGrid *g)
{
	for (int d = 0; d < SS_GRID_DIMS; ++d) free(g->axis[d]);
	free(g->data);
	memset(g, 0, sizeof *g);
}

static inline int ssGrid_CmpDouble(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? -1 : x > y;
}

static inline int ssGrid_Find(const double *axis, int n, double x)
{
	int lo = 0, hi = n - 1;
	while (lo <= hi) {
		int mid = (lo + hi) / 2;
		if (axis[mid] == x) return mid;
		if (axis[mid] < x) lo = mid + 1;
		else hi = mid - 1;
	}
	return -1;
}

/** Builds g from rows x cols numbers (cols = 3 + values). Returns 0, or -1 with a message
 *  naming the table `what`, its 1-based row and the variable `names[d]`. */
static inline int ssGrid_Build(ssGrid *g, const double *rows, int rowCount, int cols, const char *what,
                               const char *const names[SS_GRID_DIMS], char *err, size_t errSize)
{
	memset(g, 0, sizeof *g);
	int values = cols - SS_GRID_DIMS;
	if (values < 1 || values > SS_GRID_MAXVALUES || rowCount < 1) {
		snprintf(err, errSize, "%s: need at least one row of %d columns", what, SS_GRID_DIMS + 1);
		return -1;
	}
	g->values = values;
	for (int r = 0; r < rowCount; ++r)
		for (int c = 0; c < cols; ++c)
			if (!isfinite(rows[(size_t)r * (size_t)cols + (size_t)c])) {
				snprintf(err, errSize, "%s row %d column %d: not a finite number", what, r + 1, c + 1);
				return -1;
			}
	size_t total = 1;
	for (int d = 0; d < SS_GRID_DIMS; ++d) {
		double *v = malloc((size_t)rowCount * sizeof *v);
		if (!v) {
			ssGrid_Free(g);
			snprintf(err, errSize, "out of memory");
			return -1;
		}
		for (int r = 0; r < rowCount; ++r) v[r] = rows[(size_t)r * (size_t)cols + (size_t)d];
		qsort(v, (size_t)rowCount, sizeof *v, ssGrid_CmpDouble);
		int n = 0;
		for (int r = 0; r < rowCount; ++r)
			if (n == 0 || v[r] != v[n - 1]) v[n++] = v[r];
		g->axis[d] = v;
		g->n[d] = n;
		total *= (size_t)n;
	}
	if (total != (size_t)rowCount) {
		snprintf(err, errSize,
		         "%s: %d rows but the distinct values of %s, %s, %s (%d x %d x %d = %zu) do not form a full grid: "
		         "give every combination exactly once",
		         what, rowCount, names[0], names[1], names[2], g->n[0], g->n[1], g->n[2], total);
		ssGrid_Free(g);
		return -1;
	}
	g->data = malloc(total * (size_t)values * sizeof *g->data);
	unsigned char *seen = calloc(total, 1);
	if (!g->data || !seen) {
		free(seen);
		ssGrid_Free(g);
		snprintf(err, errSize, "out of memory");
		return -1;
	}
	for (int r = 0; r < rowCount; ++r) {
		const double *row = rows + (size_t)r * (size_t)cols;
		size_t k = 0;
		for (int d = 0; d < SS_GRID_DIMS; ++d) k = k * (size_t)g->n[d] + (size_t)ssGrid_Find(g->axis[d], g->n[d], row[d]);
		if (seen[k]) {
			snprintf(err, errSize, "%s row %d: the point (%s %g, %s %g, %s %g) is given twice", what, r + 1, names[0],
			         row[0], names[1], row[1], names[2], row[2]);
			free(seen);
			ssGrid_Free(g);
			return -1;
		}
		seen[k] = 1;
		memcpy(g->data + k * (size_t)values, row + SS_GRID_DIMS, (size_t)values * sizeof *g->data);
	}
	free(seen);
	return 0;
}

/** Interpolates at x (multilinear) into out[values]. Outside the grid: clamps to its edge
 *  when clamp is set, else returns 1 + the index of the first variable out of range. */
static inline int ssGrid_Eval(const ssGrid *g, const double x[SS_GRID_DIMS], int clamp, double *out)
{
	int lo[SS_GRID_DIMS];
	double w[SS_GRID_DIMS];
	for (int d = 0; d < SS_GRID_DIMS; ++d) {
		const double *a = g->axis[d];
		int n = g->n[d];
		lo[d] = 0;
		w[d] = 0.0;
		if (n == 1) continue;
		double xd = x[d];
		if (!(xd >= a[0] && xd <= a[n - 1])) {
			if (!clamp || isnan(xd)) return 1 + d;
			xd = xd < a[0] ? a[0] : a[n - 1];
		}
		int i = 0, j = n - 1;
		while (j - i > 1) {
			int m = (i + j) / 2;
			if (a[m] <= xd) i = m;
			else j = m;
		}
		lo[d] = i;
		w[d] = (xd - a[i]) / (a[i + 1] - a[i]);
	}
	for (int v = 0; v < g->values; ++v) out[v] = 0.0;
	for (int corner = 0; corner < (1 << SS_GRID_DIMS); ++corner) {
		double weight = 1.0;
		size_t k = 0;
		int skip = 0;
		for (int d = 0; d < SS_GRID_DIMS; ++d) {
			int up = (corner >> d) & 1;
			if (up && g->n[d] == 1) {
				skip = 1;
				break;
			}
			weight *= up ? w[d] : 1.0 - w[d];
			k = k * (size_t)g->n[d] + (size_t)(lo[d] + up);
		}
		if (skip || weight == 0.0) continue;
		for (int v = 0; v < g->values; ++v) out[v] += weight * g->data[k * (size_t)g->values + (size_t)v];
	}
	return 0;
}

#endif
