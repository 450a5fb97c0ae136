#include "report/decimate.h"

#include <math.h>
#include <stdlib.h>

static void mark(unsigned char *keep, long i, long *count)
{
	if (!keep[i]) {
		keep[i] = 1;
		++*count;
	}
}

long ssDecimate_MinMax(const double *x, const double *const *ys, int nseries, long n, double x0, double x1,
                       int columns, unsigned char *keep)
{
	long count = 0;
	if (n <= 0 || columns < 1 || !(x1 > x0)) {
		for (long i = 0; i < n; ++i) mark(keep, i, &count);
		return count;
	}
	const double perUnit = (double)columns / (x1 - x0);
	long start = 0;
	while (start < n) {
		/* rows outside the range are not drawn, except the neighbours of the range (the
		 * line from them to the first or last row inside is, clipped at the border) */
		if (!(x[start] >= x0 && x[start] <= x1)) {
			int nextIn = start + 1 < n && x[start + 1] >= x0 && x[start + 1] <= x1;
			int prevIn = start > 0 && x[start - 1] >= x0 && x[start - 1] <= x1;
			if (nextIn || prevIn) mark(keep, start, &count);
			++start;
			continue;
		}
		long col = (long)floor((x[start] - x0) * perUnit);
		if (col >= columns) col = columns - 1;
		long end = start + 1;
		while (end < n && x[end] >= x0 && x[end] <= x1) {
			long c = (long)floor((x[end] - x0) * perUnit);
			if (c >= columns) c = columns - 1;
			if (c != col) break;
			++end;
		}
		/* rows [start, end) share one pixel column */
		mark(keep, start, &count);
		mark(keep, end - 1, &count);
		for (int s = 0; s < nseries; ++s) {
			const double *y = ys[s];
			long imin = -1, imax = -1;
			for (long i = start; i < end; ++i) {
				double v = y[i];
				if (isnan(v)) continue;
				if (imin < 0 || v < y[imin]) imin = i;
				if (imax < 0 || v > y[imax]) imax = i;
			}
			if (imin >= 0) mark(keep, imin, &count);
			if (imax >= 0) mark(keep, imax, &count);
			/* gaps: a change between finite and NaN keeps both sides */
			for (long i = start > 0 ? start : 1; i < end; ++i)
				if (isnan(y[i]) != isnan(y[i - 1])) {
					mark(keep, i, &count);
					mark(keep, i - 1, &count);
				}
		}
		start = end;
	}
	return count;
}

/* Douglas-Peucker over idx[a..b] (candidate rows of one finite stretch), vertical distance
 * in pixels. Iterative (an explicit stack): a long stretch would recurse deeply. */
static void simplifyStretch(const double *px, const double *py, const long *idx, long a, long b, double tol,
                            unsigned char *keep, long *count, long *stack)
{
	mark(keep, idx[a], count);
	mark(keep, idx[b], count);
	long top = 0;
	stack[top++] = a;
	stack[top++] = b;
	while (top > 0) {
		long j = stack[--top], i = stack[--top];
		if (j - i < 2) continue;
		double xi = px[idx[i]], yi = py[idx[i]], xj = px[idx[j]], yj = py[idx[j]];
		double worst = -1;
		long at = -1;
		for (long k = i + 1; k < j; ++k) {
			double xk = px[idx[k]], yk = py[idx[k]];
			/* vertical distance to the chord; a chord of zero width (several rows in one
			 * x) compares with the nearer end's value range */
			double d;
			if (xj > xi) d = fabs(yk - (yi + (yj - yi) * (xk - xi) / (xj - xi)));
			else d = fmax(fabs(yk - yi), fabs(yk - yj));
			if (d > worst) {
				worst = d;
				at = k;
			}
		}
		if (worst > tol) {
			mark(keep, idx[at], count);
			stack[top++] = i;
			stack[top++] = at;
			stack[top++] = at;
			stack[top++] = j;
		}
	}
}

long ssDecimate_Simplify(const double *x, const double *const *ys, const double *ylo, const double *yhi, int nseries,
                         long n, double x0, double x1, int columns, int rows, double tolPx, const unsigned char *cand,
                         unsigned char *keep)
{
	long count = 0;
	if (n <= 0) return 0;
	long *idx = malloc((size_t)n * sizeof *idx);
	long *stack = malloc((size_t)(4 * n + 8) * sizeof *stack);
	double *px = malloc((size_t)n * sizeof *px), *py = malloc((size_t)n * sizeof *py);
	if (!idx || !stack || !px || !py || !(x1 > x0)) {
		/* no memory (or no range): keep every candidate, which is the exact first stage */
		for (long i = 0; i < n; ++i)
			if (cand[i]) mark(keep, i, &count);
		int noMemory = !idx || !stack || !px || !py;
		free(idx);
		free(stack);
		free(px);
		free(py);
		return noMemory ? -1 : count;
	}
	long m = 0;
	for (long i = 0; i < n; ++i) {
		if (!cand[i]) continue;
		if (!(x[i] >= x0 && x[i] <= x1)) mark(keep, i, &count); /* the clipped line's far ends */
		else idx[m++] = i;
		px[i] = (x[i] - x0) / (x1 - x0) * columns;
	}
	for (int s = 0; s < nseries; ++s) {
		const double *y = ys[s];
		double span = yhi[s] - ylo[s];
		if (!(span > 0)) span = 1;
		for (long k = 0; k < m; ++k) py[idx[k]] = (y[idx[k]] - ylo[s]) / span * rows;
		long k = 0;
		while (k < m) {
			if (isnan(y[idx[k]])) {
				/* a gap: its first and last rows stay, so the line breaks where it did */
				long e = k;
				while (e + 1 < m && isnan(y[idx[e + 1]])) ++e;
				mark(keep, idx[k], &count);
				mark(keep, idx[e], &count);
				k = e + 1;
				continue;
			}
			long e = k;
			while (e + 1 < m && !isnan(y[idx[e + 1]])) ++e;
			simplifyStretch(px, py, idx, k, e, tolPx, keep, &count, stack);
			k = e + 1;
		}
	}
	free(idx);
	free(stack);
	free(px);
	free(py);
	return count;
}
