/*
 * STL nozzles for tests and benchmarks of mesh geometry: the paper's upper-stage nozzle
 * (examples/paper_cold.yaml: back radius 0.45 m, front radius 0.25 m, 0.9 m long, part axis
 * x) written as an ASCII STL, and a copy of a scenario whose frustum nozzle is replaced by
 * that mesh. Header-only: libc and util/fsutil.h (tests and benchmarks of internals); the
 * tests' own folder rules apply (sstmp.h).
 *
 *   convex: the frustum's side and both end caps, `segments` around: 4 * segments triangles,
 *           a closed convex mesh (the geometry uses it as the hull of its vertices)
 *   shell:  a convergent-divergent bell without caps (radius 0.45 m at x = -0.45 m, throat
 *           0.25 m at x = 0.25 m, 0.35 m at x = 0.45 m): 4 * segments triangles, not
 *           convex (the geometry uses it as a triangle shell)
 */
#ifndef SS_TEST_STL_H
#define SS_TEST_STL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "util/fsutil.h"

static inline void sst_stlVertex(FILE *fp, double x, double r, int k, int segments)
{
	double a = 2 * 3.14159265358979323846 * (double)(k % segments) / (double)segments;
	fprintf(fp, "      vertex %.17g %.17g %.17g\n", x, r * cos(a), r * sin(a));
}

static inline void sst_stlFacet(FILE *fp, const double x[3], const double r[3], const int k[3], int segments)
{
	fprintf(fp, "  facet normal 0 0 0\n    outer loop\n");
	for (int j = 0; j < 3; ++j) sst_stlVertex(fp, x[j], r[j], k[j], segments);
	fprintf(fp, "    endloop\n  endfacet\n");
}

/* the band between rings (xa, ra) and (xb, rb): 2 * segments triangles */
static inline void sst_stlBand(FILE *fp, double xa, double ra, double xb, double rb, int segments)
{
	for (int k = 0; k < segments; ++k) {
		sst_stlFacet(fp, (double[3]){xa, xb, xb}, (double[3]){ra, rb, rb}, (int[3]){k, k, k + 1}, segments);
		sst_stlFacet(fp, (double[3]){xa, xb, xa}, (double[3]){ra, rb, ra}, (int[3]){k, k + 1, k + 1}, segments);
	}
}

/** Writes the nozzle mesh to path; returns its triangle count, or -1 when it cannot write. */
static inline int sst_writeNozzleStl(const char *path, int segments, int shell)
{
	FILE *fp = fopen(path, "w");
	if (!fp) return -1;
	fprintf(fp, "solid nozzle\n");
	if (shell) {
		sst_stlBand(fp, -0.45, 0.45, 0.25, 0.25, segments);
		sst_stlBand(fp, 0.25, 0.25, 0.45, 0.35, segments);
	} else {
		sst_stlBand(fp, -0.45, 0.45, 0.45, 0.25, segments);
		for (int k = 0; k < segments; ++k) { /* the caps: fans around the axis */
			sst_stlFacet(fp, (double[3]){-0.45, -0.45, -0.45}, (double[3]){0, 0.45, 0.45}, (int[3]){0, k + 1, k},
			             segments);
			sst_stlFacet(fp, (double[3]){0.45, 0.45, 0.45}, (double[3]){0, 0.25, 0.25}, (int[3]){0, k, k + 1}, segments);
		}
	}
	fprintf(fp, "endsolid nozzle\n");
	return fclose(fp) == 0 ? 4 * segments : -1;
}

/** Writes dir/name: the scenario at source (paper_cold.yaml) with its frustum nozzle
 *  replaced by `shape: mesh, file: stlName` (relative to dir) and, when end is not NULL
 *  ("0.3 s"), its end time (`time: {end: 2 s,`) by end. Returns the new file's path
 *  (malloc'd), NULL when the source has no such nozzle or time, or on failure. */
static inline char *sst_writeMeshScenario(const char *source, const char *dir, const char *name, const char *stlName,
                                          const char *end)
{
	static const char frustum[] = "shape: frustum, back_radius: 0.45 m, front_radius: 0.25 m, length: 0.9 m,";
	static const char timeKey[] = "time: {end: 2 s,";
	size_t n;
	char *text = ssReadFile(source, &n);
	char *at = text ? strstr(text, frustum) : NULL;
	char *timeAt = text ? strstr(text, timeKey) : NULL;
	char *path = malloc(strlen(dir) + strlen(name) + 2);
	FILE *fp = NULL;
	if (at && path && (!end || (timeAt && timeAt < at))) {
		sprintf(path, "%s/%s", dir, name);
		fp = fopen(path, "w");
	}
	int ok = fp != NULL;
	if (fp) {
		const char *from = text;
		if (end) {
			fwrite(from, 1, (size_t)(timeAt - from), fp);
			fprintf(fp, "time: {end: %s,", end);
			from = timeAt + strlen(timeKey);
		}
		fwrite(from, 1, (size_t)(at - from), fp);
		fprintf(fp, "shape: mesh, file: %s,", stlName);
		fputs(at + strlen(frustum), fp);
		ok = fclose(fp) == 0;
	}
	free(text);
	if (!ok) {
		free(path);
		return NULL;
	}
	return path;
}

#endif
