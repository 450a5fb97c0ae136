/*
 * STL loading (ASCII and binary, written here) and mesh parts in the clearance query.
 *
 * A closed convex mesh is used as its hull (exact support over its vertices), so a cube
 * mesh must reproduce the box primitive to 1e-9 m (binary STL stores float32: the cube's
 * coordinates 0.5 etc. are exact in float32). A non-convex mesh is a triangle shell: two
 * disjoint cubes in one file, with a sphere in the gap between them, must give the distance
 * to the nearer cube face (a hull would wrongly report an overlap).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <unistd.h>

#include <cmocka.h>

#include "sstmp.h"

#include "geomtest.h"

static void near(double got, double want, double tol, const char *what)
{
	int ok = fabs(got - want) <= tol;
	printf("%s %-44s got %.15g want %.15g |err| %.2e tol %.1e\n", ok ? "ok  " : "FAIL", what, got, want,
	       fabs(got - want), tol);
	assert_true(ok);
}

/* 12 triangles of an axis-aligned box centred at c with half extents h. */
static int cubeTris(const double c[3], const double h[3], double *t)
{
	static const int f[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
	double v[8][3];
	for (int i = 0; i < 8; ++i)
		for (int k = 0; k < 3; ++k)
			v[i][k] = c[k] + ((i >> (2 - k)) & 1 ? h[k] : -h[k]);
	int n = 0;
	for (int q = 0; q < 6; ++q) {
		int a = f[q][0], b = f[q][1], cc = f[q][2], d = f[q][3];
		int tri[2][3] = {{a, b, cc}, {a, cc, d}};
		for (int s = 0; s < 2; ++s) {
			for (int j = 0; j < 3; ++j)
				memcpy(t + 9 * n + 3 * j, v[tri[s][j]], 3 * sizeof(double));
			++n;
		}
	}
	return n;
}

static char *writeAscii(const double *t, int n)
{
	char *path = sst_mkstemp("stl_", ".stl");
	FILE *fp = fopen(path, "w");
	assert_non_null(fp);
	fprintf(fp, "solid test\n");
	for (int i = 0; i < n; ++i) {
		fprintf(fp, "  facet normal 0 0 0\n    outer loop\n");
		for (int j = 0; j < 3; ++j)
			fprintf(fp, "      vertex %.17g %.17g %.17g\n", t[9 * i + 3 * j], t[9 * i + 3 * j + 1], t[9 * i + 3 * j + 2]);
		fprintf(fp, "    endloop\n  endfacet\n");
	}
	fprintf(fp, "endsolid test\n");
	assert_int_equal(fclose(fp), 0); /* a file not written fails the test */
	return path;
}

static char *writeBinary(const double *t, int n)
{
	char *path = sst_mkstemp("stl_", ".stl");
	FILE *fp = fopen(path, "wb");
	assert_non_null(fp);
	char header[80];
	memset(header, ' ', sizeof header);
	memcpy(header, "solid but binary", 16); /* a binary file may start with "solid" */
	fwrite(header, 1, 80, fp);
	uint32_t cnt = (uint32_t)n;
	unsigned char c4[4] = {cnt & 255, (cnt >> 8) & 255, (cnt >> 16) & 255, (cnt >> 24) & 255};
	fwrite(c4, 1, 4, fp);
	for (int i = 0; i < n; ++i) {
		float rec[12] = {0};
		for (int k = 0; k < 9; ++k)
			rec[3 + k] = (float)t[9 * i + k];
		fwrite(rec, sizeof(float), 12, fp); /* little-endian host assumed (x86, arm64) */
		uint16_t attr = 0;
		fwrite(&attr, 2, 1, fp);
	}
	assert_false(ferror(fp));
	assert_int_equal(fclose(fp), 0); /* a file not written fails the test */
	return path;
}

static void test_load(void **st)
{
	(void)st;
	double t[12 * 9], c[3] = {0.1, -0.2, 0.3}, h[3] = {0.5, 0.25, 0.75};
	int n = cubeTris(c, h, t);
	char err[256];
	for (int bin = 0; bin < 2; ++bin) {
		char *path = bin ? writeBinary(t, n) : writeAscii(t, n);
		double *tris = NULL;
		int m = ssContact_LoadStl(path, &tris, err, sizeof err);
		assert_int_equal(m, 12);
		double maxErr = 0;
		for (int i = 0; i < 9 * m; ++i)
			maxErr = fmax(maxErr, fabs(tris[i] - t[i]));
		/* ASCII round-trips %.17g exactly; binary stores float32 (relative 6e-8) */
		near(maxErr, 0, bin ? 1e-7 : 0, bin ? "binary STL coordinates" : "ASCII STL coordinates");
		free(tris);
		unlink(path);
		free(path);
	}
	/* refusals */
	assert_int_equal(ssContact_LoadStl("/nonexistent/x.stl", &(double *){NULL}, err, sizeof err), -1);
	char *bad = writeAscii(t, 0);
	double *tr = NULL;
	assert_int_equal(ssContact_LoadStl(bad, &tr, err, sizeof err), -1);
	printf("refusal message: %s\n", err);
	unlink(bad);
	free(bad);
}

static void test_mesh_clearance(void **st)
{
	(void)st;
	/* convex cube mesh (binary) vs sphere, equals the box primitive */
	double t[24 * 9], c0[3] = {0, 0, 0}, h[3] = {0.5, 0.5, 0.5};
	int n = cubeTris(c0, h, t);
	char *path = writeBinary(t, n);
	ssGeomPart m = gt_part(SS_SHAPE_MESH, 0, 0, 0), s = gt_part(SS_SHAPE_SPHERE, 0.2, 0, 0);
	m.file = path;
	gtScene *sc = gt_scene(1, &m, 1, &s);
	assert_non_null(sc);
	gt_set(sc, 1, 0.5 + 0.2 + 0.0321, 0.1, -0.2);
	near(gt_query(sc, NULL), 0.0321, 1e-9, "convex cube mesh vs sphere (face)");
	gt_set(sc, 1, 0.8, 0.9, 0.6);
	near(gt_query(sc, NULL), sqrt(0.09 + 0.16 + 0.01) - 0.2, 1e-9, "convex cube mesh vs sphere (vertex)");
	gt_set(sc, 1, 0.5 + 0.2 - 0.01, 0, 0);
	near(gt_query(sc, NULL), -0.01, 1e-9, "convex cube mesh vs sphere (penetration)");
	gt_free(sc);
	unlink(path);
	free(path);

	/* non-convex: two cubes 1 m apart (gap x in [0.5, 1.5]) in one ASCII file */
	double c1[3] = {2.0, 0, 0};
	n = cubeTris(c0, h, t);
	n += cubeTris(c1, h, t + 9 * n);
	path = writeAscii(t, n);
	m.file = path;
	sc = gt_scene(1, &m, 1, &s);
	assert_non_null(sc);
	gt_set(sc, 1, 0.9, 0.1, 0.05);
	near(gt_query(sc, NULL), 0.9 - 0.5 - 0.2, 1e-9, "shell mesh: sphere in the gap of two cubes");
	gt_set(sc, 1, 1.25, -0.3, 0.2);
	near(gt_query(sc, NULL), 1.5 - 1.25 - 0.2, 1e-9, "shell mesh: nearer to the second cube");
	gt_free(sc);
	unlink(path);
	free(path);

	/* an unreadable mesh is reported */
	m.file = (char *)"/nonexistent/mesh.stl";
	ssDiag d;
	ssDiag_Init(&d);
	gtScene tmp;
	memset(&tmp, 0, sizeof tmp);
	tmp.s.path = (char *)"test.yaml";
	tmp.s.bodyCount = 2;
	tmp.s.bodies = tmp.bodies;
	tmp.parts[0][0] = m;
	tmp.parts[1][0] = s;
	tmp.bodies[0].partCount = tmp.bodies[1].partCount = 1;
	tmp.bodies[0].parts = tmp.parts[0];
	tmp.bodies[1].parts = tmp.parts[1];
	assert_null(ssCreateGeometry(&tmp.s, &d));
	assert_true(ssDiag_HasErrors(&d));
	ssDiag_Print(&d, stdout);
	ssDiag_Free(&d);
}

int main(void)
{
	const struct CMUnitTest tests[] = {cmocka_unit_test(test_load), cmocka_unit_test(test_mesh_clearance)};
	ssContact_InitProcess();
	return sst_finish(cmocka_run_group_tests(tests, NULL, NULL));
}
