/*
 * The curve reduction of the figures (report/decimate.h), checked against the full data by
 * an independent computation (no code shared with decimate.c):
 *  1. ssDecimate_MinMax keeps, in every pixel column, the rows of each series' minimum and
 *     maximum and the column's first and last rows: the kept rows' per-column min and max
 *     equal the full data's exactly, for several series at once, with NaN gaps and spikes;
 *  2. the gaps survive: every NaN stretch of the full data still separates the same finite
 *     values in the reduced data (a kept NaN row between them);
 *  3. ssDecimate_Simplify: every row of the first stage lies within the stated tolerance
 *     (vertical, in pixels) of the polyline through the rows kept for that series alone
 *     (tolerance tolPx), and within 2 tolPx of the polyline through the union of several
 *     series' rows, the bound the header states. Exact arithmetic is not needed: 1e-9 px
 *     of slack covers the rounding of the pixel mapping;
 *  4. the reduction reduces: a smooth 8001-row curve on 900 columns keeps fewer than a
 *     tenth of its rows (the figure size target of issue 10 depends on it).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/decimate.h"

#include "sstcheck.h"

enum { N = 8001, COLS = 900, ROWS = 600, NS = 3 };

/* a deterministic pseudo-random sequence (no rand(): its sequence is platform-defined) */
static double noise(unsigned *s)
{
	*s = *s * 1664525u + 1013904223u;
	return (double)(*s >> 8) / 16777216.0 - 0.5;
}

/* pixel column of x, computed here from the definition (equal-width columns over [x0, x1],
 * the last one closed) */
static long columnOf(double x, double x0, double x1)
{
	long c = (long)floor((x - x0) / (x1 - x0) * COLS);
	return c >= COLS ? COLS - 1 : c;
}

/* the value at xq of the polyline through the kept, finite rows of y (NaN outside) */
static double polyAt(const double *x, const double *y, const unsigned char *keep, long n, double xq)
{
	long prev = -1;
	for (long i = 0; i < n; ++i) {
		if (!keep[i] || isnan(y[i])) continue;
		if (x[i] == xq) return y[i];
		if (x[i] > xq) {
			if (prev < 0) return NAN;
			return y[prev] + (y[i] - y[prev]) * (xq - x[prev]) / (x[i] - x[prev]);
		}
		prev = i;
	}
	return NAN;
}

int main(void)
{
	static double x[N], y[NS][N];
	unsigned seed = 12345u;
	for (long i = 0; i < N; ++i) {
		x[i] = 2.0 * (double)i / (N - 1);
		double t = x[i];
		y[0][i] = sin(7 * t) + 0.01 * noise(&seed);                 /* smooth with noise */
		y[1][i] = (i % 997 == 5) ? 50.0 : 0.2 * t;                  /* isolated spikes */
		y[2][i] = (t > 0.7 && t < 0.9) ? NAN : exp(-t) * cos(40 * t); /* a gap */
	}
	const double x0 = 0, x1 = 2;
	const double *ys[NS] = {y[0], y[1], y[2]};
	unsigned char *keep = calloc(N, 1);
	long kept = ssDecimate_MinMax(x, ys, NS, N, x0, x1, COLS, keep);
	CHECK(kept > 0 && kept < N, "first stage kept %ld of %d rows", kept, N);

	/* 1. per column min / max of every series, full data against kept rows */
	for (int s = 0; s < NS; ++s) {
		static double fmin_[COLS], fmax_[COLS], kmin[COLS], kmax[COLS];
		for (int c = 0; c < COLS; ++c) fmin_[c] = kmin[c] = HUGE_VAL, fmax_[c] = kmax[c] = -HUGE_VAL;
		for (long i = 0; i < N; ++i) {
			if (isnan(y[s][i])) continue;
			long c = columnOf(x[i], x0, x1);
			if (y[s][i] < fmin_[c]) fmin_[c] = y[s][i];
			if (y[s][i] > fmax_[c]) fmax_[c] = y[s][i];
			if (keep[i]) {
				if (y[s][i] < kmin[c]) kmin[c] = y[s][i];
				if (y[s][i] > kmax[c]) kmax[c] = y[s][i];
			}
		}
		int bad = 0;
		for (int c = 0; c < COLS; ++c)
			if (fmin_[c] != kmin[c] || fmax_[c] != kmax[c]) ++bad;
		CHECK(bad == 0, "series %d: %d pixel columns lost their min or max", s, bad);
	}
	/* first and last row of each column kept */
	{
		int bad = 0;
		for (long i = 0; i < N; ++i) {
			long c = columnOf(x[i], x0, x1);
			int first = i == 0 || columnOf(x[i - 1], x0, x1) != c, last = i == N - 1 || columnOf(x[i + 1], x0, x1) != c;
			if ((first || last) && !keep[i]) ++bad;
		}
		CHECK(bad == 0, "%d first/last rows of a column dropped", bad);
	}
	/* 2. the gap of series 2 is still a gap: some kept row inside it is NaN, and the finite
	 * rows around it are the same as in the full data */
	{
		long inGap = 0, lastBefore = -1, firstAfter = -1, fullBefore = -1, fullAfter = -1;
		for (long i = 0; i < N; ++i) {
			if (isnan(y[2][i])) {
				if (keep[i]) ++inGap;
				continue;
			}
			if (x[i] <= 0.7) {
				fullBefore = i;
				if (keep[i]) lastBefore = i;
			}
			if (x[i] >= 0.9 && fullAfter < 0) fullAfter = i;
			if (x[i] >= 0.9 && keep[i] && firstAfter < 0) firstAfter = i;
		}
		CHECK(inGap > 0, "no NaN row kept in the gap: gnuplot would join across it");
		CHECK(lastBefore == fullBefore && firstAfter == fullAfter, "the gap moved: %ld..%ld, full %ld..%ld", lastBefore,
		      firstAfter, fullBefore, fullAfter);
	}

	/* 3. second stage: within tol (one series) and 2 tol (union) of the first stage's rows */
	const double tol = 0.25;
	double ylo[NS], yhi[NS];
	for (int s = 0; s < NS; ++s) {
		ylo[s] = HUGE_VAL;
		yhi[s] = -HUGE_VAL;
		for (long i = 0; i < N; ++i)
			if (!isnan(y[s][i])) {
				ylo[s] = fmin(ylo[s], y[s][i]);
				yhi[s] = fmax(yhi[s], y[s][i]);
			}
	}
	unsigned char *all = calloc(N, 1);
	for (int s = 0; s < NS; ++s) {
		unsigned char *one = calloc(N, 1);
		const double *y1[1] = {y[s]};
		ssDecimate_Simplify(x, y1, &ylo[s], &yhi[s], 1, N, x0, x1, COLS, ROWS, tol, keep, one);
		double worst = 0;
		long nkept = 0;
		for (long i = 0; i < N; ++i) {
			nkept += one[i];
			if (!keep[i] || isnan(y[s][i])) continue;
			double v = polyAt(x, y[s], one, N, x[i]);
			if (isnan(v)) continue;
			double d = fabs(v - y[s][i]) / (yhi[s] - ylo[s]) * ROWS;
			if (d > worst) worst = d;
		}
		CHECK(worst <= tol + 1e-9, "series %d alone: %.4g px from the first stage (tolerance %.2g)", s, worst, tol);
		printf("series %d: first stage %ld rows, second %ld, worst %.3f px\n", s, kept, nkept, worst);
		free(one);
	}
	ssDecimate_Simplify(x, ys, ylo, yhi, NS, N, x0, x1, COLS, ROWS, tol, keep, all);
	long nall = 0;
	for (long i = 0; i < N; ++i) nall += all[i];
	for (int s = 0; s < NS; ++s) {
		double worst = 0;
		for (long i = 0; i < N; ++i) {
			if (!keep[i] || isnan(y[s][i])) continue;
			double v = polyAt(x, y[s], all, N, x[i]);
			if (isnan(v)) continue;
			worst = fmax(worst, fabs(v - y[s][i]) / (yhi[s] - ylo[s]) * ROWS);
		}
		CHECK(worst <= 2 * tol + 1e-9, "series %d in the union: %.4g px (bound %.2g)", s, worst, 2 * tol);
	}
	/* the spikes survive both stages */
	for (long i = 0; i < N; ++i)
		if (y[1][i] == 50.0) CHECK(all[i], "spike at row %ld dropped", i);

	/* 4. a smooth curve is reduced to a small part of its rows */
	{
		static double ys1[N];
		for (long i = 0; i < N; ++i) ys1[i] = sin(3 * x[i]);
		const double *yy[1] = {ys1};
		unsigned char *k1 = calloc(N, 1), *k2 = calloc(N, 1);
		ssDecimate_MinMax(x, yy, 1, N, x0, x1, COLS, k1);
		double lo = -1, hi = 1;
		ssDecimate_Simplify(x, yy, &lo, &hi, 1, N, x0, x1, COLS, ROWS, tol, k1, k2);
		long n2 = 0;
		for (long i = 0; i < N; ++i) n2 += k2[i];
		printf("smooth curve: %ld of %d rows\n", n2, N);
		CHECK(n2 < N / 10, "a smooth curve keeps %ld of %d rows", n2, N);
		free(k1);
		free(k2);
	}
	free(keep);
	free(all);
	printf("%d failed\n", failures);
	return failures ? 1 : 0;
}
