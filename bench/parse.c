/*
 * Benchmark: time to judge (accept or refuse) large adversarial scenario files, per megabyte.
 * Each input is generated here, written to the current folder and loaded with
 * ssLoadScenario as `stagesep validate` does. Before issue 16 the anchor case took 72 s
 * (a linear anchor search) and the key case 115 s (a pairwise duplicate-key check); both
 * must now be linear in the file size, so the seconds per MB of all cases are comparable.
 *
 *   bench_parse [SCALE]   (SCALE 1 = the sizes of the issue; 0.1 for a quick look)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "stagesep/stagesep.h"

static double now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#define HEADER                                                                                                  \
	"time: {end: 1 s}\n"                                                                                         \
	"bodies:\n"                                                                                                  \
	"  - {name: a, mass: 1, inertia: {Ix: 1, Iy: 1, Iz: 1}}\n"                                                   \
	"  - {name: b, mass: 1, inertia: {Ix: 1, Iy: 1, Iz: 1}, initial: {position: [1, 0, 0]}}\n"

static void writeCase(const char *path, const char *kind, long n)
{
	FILE *fp = fopen(path, "w");
	if (!fp) {
		perror(path);
		exit(1);
	}
	if (!strcmp(kind, "anchors")) {
		/* n anchored scalars, then an alias to each of them but the last */
		fputs(HEADER "description: x\nanchors:\n", fp);
		for (long i = 0; i < n; ++i) fprintf(fp, "  - &anchor_%ld %ld\n", i, i);
		fputs("aliases:\n", fp);
		for (long i = 0; i + 1 < n; ++i) fprintf(fp, "  - *anchor_%ld\n", i);
	} else if (!strcmp(kind, "keys")) {
		/* n distinct keys in one mapping (each one an unknown key) */
		fputs(HEADER "extra:\n", fp);
		for (long i = 0; i < n; ++i) fprintf(fp, "  key_number_%ld: %ld\n", i, i);
	} else if (!strcmp(kind, "top_keys")) {
		fputs(HEADER, fp);
		for (long i = 0; i < n; ++i) fprintf(fp, "key_number_%ld: %ld\n", i, i);
	} else if (!strcmp(kind, "models")) {
		/* n uses of one plugin with default instance names (gravity, gravity_2, ...) */
		fputs(HEADER "forces:\n", fp);
		for (long i = 0; i < n; ++i) fputs("  - {plugin: gravity, g: [0, 0, 0]}\n", fp);
	} else if (!strcmp(kind, "numbers")) {
		fputs(HEADER "description: x\nlist:\n", fp);
		for (long i = 0; i < n; ++i) fputs("  - 1\n", fp);
	} else if (!strcmp(kind, "long_string")) {
		fputs(HEADER "description: \"", fp);
		for (long i = 0; i < n; ++i) fputc('x', fp);
		fputs("\"\n", fp);
	} else if (!strcmp(kind, "nesting")) {
		fputs(HEADER "description: ", fp);
		for (long i = 0; i < n; ++i) fputc('[', fp);
		for (long i = 0; i < n; ++i) fputc(']', fp);
		fputc('\n', fp);
	}
	fclose(fp);
}

int main(int argc, char **argv)
{
	double scale = argc > 1 ? atof(argv[1]) : 1.0;
	if (!(scale > 0)) scale = 1.0;
	static const struct {
		const char *kind;
		long n;
	} cases[] = {
		{"anchors", 100000},  {"keys", 200000},   {"top_keys", 200000},    {"models", 20000},
		{"numbers", 2000000}, {"nesting", 100000}, {"long_string", 15000000},
	};
	printf("%-12s %10s %8s %9s %9s  %s\n", "case", "items", "MB", "s", "s/MB", "outcome");
	ssRegistry *reg = ssCreateRegistry(1);
	double worst = 0;
	for (size_t c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
		long n = (long)(cases[c].n * scale);
		char path[128];
		snprintf(path, sizeof path, "bench_parse_%s.yaml", cases[c].kind);
		writeCase(path, cases[c].kind, n);
		FILE *fp = fopen(path, "rb");
		fseek(fp, 0, SEEK_END);
		double mb = (double)ftell(fp) / 1e6;
		fclose(fp);
		ssDiag *diag = ssDiag_New();
		if (!diag) return 1;
		double t0 = now();
		ssScenario *s = ssLoadScenario(path, reg, diag);
		double dt = now() - t0;
		const char *first = ssDiag_Count(diag) ? ssDiag_Message(diag, 0) : "ok";
		printf("%-12s %10ld %8.2f %9.3f %9.3f  %s: %.70s\n", cases[c].kind, n, mb, dt, dt / mb,
		       s ? "accepted" : "refused", first);
		if (dt / mb > worst) worst = dt / mb;
		ssScenario_Destroy(s);
		ssDiag_Delete(diag);
		remove(path);
	}
	ssRegistry_Destroy(reg);
	printf("worst: %.3f s per MB\n", worst);
	return 0;
}
