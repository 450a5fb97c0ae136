#include "report/runstats.h"

#include <math.h>
#include <string.h>

int ssRunStats_RowOk(const ssCsvTable *runs, int row)
{
	int cs = ssCsv_Find(runs, "status");
	if (cs < 0) return 1;
	const char *s = ssCsv_Text(runs, row, cs);
	return s && strcmp(s, "ok") == 0;
}

void ssRunStats_Column(const ssCsvTable *runs, int col, ssMoments *m)
{
	ssMoments_Init(m);
	int ci = ssCsv_Find(runs, "index");
	for (int r = 0; r < runs->rows; ++r) {
		if (!ssRunStats_RowOk(runs, r)) continue;
		double idx = ci >= 0 ? ssCsv_At(runs, r, ci) : (double)r;
		ssMoments_Add(m, ssCsv_At(runs, r, col), isfinite(idx) ? (long)idx : r);
	}
}

void ssRunStats_Failures(const ssCsvTable *runs, int reqCol, ssFailureStats *f)
{
	memset(f, 0, sizeof *f);
	f->runs = runs->rows;
	for (int r = 0; r < runs->rows; ++r) {
		int ok = ssRunStats_RowOk(runs, r);
		if (!ok) f->failedRuns++;
		int fail = !ok;
		for (int c = 0; c < runs->cols && !fail; ++c) {
			if (reqCol >= 0 && c != reqCol) continue;
			if (strncmp(runs->names[c], "req.", 4) != 0) continue;
			const char *v = ssCsv_Text(runs, r, c);
			if (v && strcmp(v, "fail") == 0) fail = 1;
		}
		if (fail) f->failures++;
	}
	f->p = f->runs > 0 ? (double)f->failures / (double)f->runs : NAN;
	if (f->runs > 0) ssMc_ClopperPearson(f->failures, f->runs, 0.95, &f->lo, &f->hi);
	else f->lo = f->hi = NAN;
}
