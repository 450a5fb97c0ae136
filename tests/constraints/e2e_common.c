#include "e2e_common.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plugin/registry.h"
#include "scenario/scenario.h"
#include "util/diag.h"

static int rec_header(void *context, int columnCount, const char *const *columns)
{
	ctRun *run = context;
	run->cols = columnCount;
	run->names = calloc((size_t)columnCount, sizeof *run->names);
	if (!run->names)
		return -1;
	for (int i = 0; i < columnCount; ++i) {
		size_t len = strcspn(columns[i], "[");
		run->names[i] = malloc(len + 1);
		if (!run->names[i])
			return -1;
		memcpy(run->names[i], columns[i], len);
		run->names[i][len] = '\0';
	}
	return 0;
}

static int rec_row(void *context, const double *values)
{
	ctRun *run = context;
	if (run->rows == run->cap) {
		int cap = run->cap ? 2 * run->cap : 1024;
		double *d = realloc(run->data, (size_t)cap * (size_t)run->cols * sizeof *d);
		if (!d)
			return -1;
		run->data = d;
		run->cap = cap;
	}
	memcpy(run->data + (size_t)run->rows * (size_t)run->cols, values, (size_t)run->cols * sizeof *values);
	run->rows++;
	return 0;
}

int ct_run_yaml(const char *fileName, const char *yaml, ctRun *run)
{
	memset(run, 0, sizeof *run);
	char path[4096];
	snprintf(path, sizeof path, "%s/%s", SS_CTEST_DIR, fileName);
	FILE *f = fopen(path, "w");
	if (!f) {
		fprintf(stderr, "cannot write %s\n", path);
		return -1;
	}
	fputs(yaml, f);
	fclose(f);

	ssDiag diag;
	ssDiag_Init(&diag);
	ssRegistry *reg = ssCreateRegistry(1);
	ssRegistry_AddFolder(reg, SS_PLUGIN_DIR);
	int rc = -1;
	ssScenario *s = ssLoadScenario(path, reg, &diag);
	if (!s) {
		ssDiag_Print(&diag, stderr);
		goto done;
	}
	ssRunOptions opt = ssDefaultRunOptions();
	opt.quiet = 1;
	ssRecorder rec = {.context = run, .header = rec_header, .row = rec_row};
	if (ssSimulate(s, &opt, &rec, &run->out, &diag) != 0) {
		ssDiag_Print(&diag, stderr);
		goto done;
	}
	if (run->out.status != SS_RUN_OK) {
		fprintf(stderr, "%s: run failed: %s\n", fileName, run->out.message);
		goto done;
	}
	fprintf(stderr, "%s: %d samples, %ld steps (%ld rejected), %ld evaluations\n", fileName, run->rows,
	        run->out.stats.steps, run->out.stats.rejected, run->out.stats.evaluations);
	rc = 0;
done:
	if (s)
		ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssDiag_Free(&diag);
	return rc;
}

void ct_run_free(ctRun *run)
{
	for (int i = 0; i < run->cols && run->names; ++i)
		free(run->names[i]);
	free(run->names);
	free(run->data);
	memset(run, 0, sizeof *run);
}

int ct_col(const ctRun *run, const char *name)
{
	for (int i = 0; i < run->cols; ++i)
		if (strcmp(run->names[i], name) == 0)
			return i;
	fprintf(stderr, "no history column '%s'\n", name);
	return -1;
}

double ct_val(const ctRun *run, int row, int col)
{
	return run->data[(size_t)row * (size_t)run->cols + (size_t)col];
}

void ct_euler_dcm(double phi, double theta, double psi, double C[3][3])
{
	double cf = cos(phi), sf = sin(phi), ct = cos(theta), st = sin(theta), cp = cos(psi), sp = sin(psi);
	C[0][0] = ct * cp;
	C[0][1] = sf * st * cp - cf * sp;
	C[0][2] = cf * st * cp + sf * sp;
	C[1][0] = ct * sp;
	C[1][1] = sf * st * sp + cf * cp;
	C[1][2] = cf * st * sp - sf * cp;
	C[2][0] = -st;
	C[2][1] = sf * ct;
	C[2][2] = cf * ct;
}

int ct_body_at(const ctRun *run, const char *name, int row, ctBody *b)
{
	static const char *const comp[12] = {"x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"};
	double v[12];
	for (int i = 0; i < 12; ++i) {
		char col[128];
		snprintf(col, sizeof col, "%s.%s", name, comp[i]);
		int c = ct_col(run, col);
		if (c < 0)
			return -1;
		v[i] = ct_val(run, row, c);
	}
	ct_euler_dcm(v[3], v[4], v[5], b->C);
	for (int i = 0; i < 3; ++i) {
		b->r[i] = v[i];
		b->vE[i] = b->C[i][0] * v[6] + b->C[i][1] * v[7] + b->C[i][2] * v[8];
		b->wE[i] = b->C[i][0] * v[9] + b->C[i][1] * v[10] + b->C[i][2] * v[11];
	}
	return 0;
}
