/*
 * Reduction of a plotted curve to what a raster of a given width can show. The x range
 * [x0, x1] is cut into `columns` equal pixel columns; in each column the rows kept are the
 * first, the last, and for every series the row of its minimum and of its maximum (the
 * "M4" reduction): a polyline through the kept rows covers, in every pixel column, the same
 * vertical span as the full polyline, and enters and leaves the column at the same points,
 * so the rendered line is the same at that resolution. Rows where a series changes between
 * a finite value and NaN (a gap in the curve) are kept with their neighbour so the gaps
 * stay where they are.
 */
#ifndef SS_DECIMATE_H
#define SS_DECIMATE_H

/** Marks in keep[0..n) (sets to 1, never clears, so several calls accumulate) the rows to
 *  keep. x: n abscissae, non-decreasing (rows outside [x0, x1] are left out, except the one
 *  just before and the one just after the range, which the clipped line reaches); ys: nseries
 *  arrays of n values (NaN allowed). columns >= 1. Returns the number of rows marked by
 *  this call. */
long ssDecimate_MinMax(const double *x, const double *const *ys, int nseries, long n, double x0, double x1,
                       int columns, unsigned char *keep);

/** Second stage, on the rows cand[] marks (normally ssDecimate_MinMax's): for every series,
 *  the rows its curve needs so that each candidate row lies within tolPx pixels
 *  (vertically) of the polyline through the rows kept (Douglas-Peucker on the pixel grid:
 *  x over [x0, x1] in `columns` pixels, series s over [ylo[s], yhi[s]] in `rows` pixels).
 *  Marks them in keep (accumulating). The rows outside [x0, x1] that cand keeps, and the
 *  rows on either side of a gap (NaN), stay. Together with the first stage: in every pixel
 *  column the reduced curve reaches the full curve's minimum and maximum to within tolPx,
 *  and (the union of several series' rows only refines each polyline) within 2 tolPx when
 *  several series share the rows. Returns the rows marked by this call, or -1 when its work
 *  arrays cannot be allocated (keep then marks every candidate: the exact first stage). */
long ssDecimate_Simplify(const double *x, const double *const *ys, const double *ylo, const double *yhi, int nseries,
                         long n, double x0, double x1, int columns, int rows, double tolPx, const unsigned char *cand,
                         unsigned char *keep);

#endif
