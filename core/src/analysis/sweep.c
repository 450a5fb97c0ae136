/* Parameter sweeps (analysis/sweep.h, docs/analysis.md). */
#include "analysis/sweep.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/anaout.h"
#include "mc/mc.h"
#include "scenario/ytree.h"
#include "util/fsutil.h"
#include "util/units.h"

/* calloc that never returns NULL for a zero count (so NULL means out of memory) */
static void *zcalloc(size_t n, size_t size) { return calloc(n ? n : 1, size); }

/* ---- finding the value in the text ---------------------------------------------------- */

static ssYNode *mapGet(ssYNode *map, const char *key, size_t keyLen)
{
	map = ssYaml_Deref(map);
	if (!map || map->kind != SS_Y_MAP) return NULL;
	for (int i = 0; i < map->count; ++i) {
		ssYNode *k = ssYaml_Deref(map->items[2 * i]);
		if (k && k->kind == SS_Y_SCALAR && strlen(k->text) == keyLen && !strncmp(k->text, key, keyLen))
			return map->items[2 * i + 1];
	}
	return NULL;
}

/* what the path could have named here, for the message */
static void available(ssYNode *n, char *buf, size_t size)
{
	buf[0] = 0;
	size_t len = 0;
	n = ssYaml_Deref(n);
	if (!n) return;
	for (int i = 0; i < n->count && len + 40 < size; ++i) {
		ssYNode *k = NULL;
		if (n->kind == SS_Y_MAP) k = ssYaml_Deref(n->items[2 * i]);
		if (n->kind == SS_Y_SEQ) k = ssYaml_Deref(mapGet(n->items[i], "name", 4));
		if (!k || k->kind != SS_Y_SCALAR) continue;
		len += (size_t)snprintf(buf + len, size - len, "%s%s", len ? ", " : "", k->text);
	}
}

int ssSweep_Resolve(const char *text, size_t len, const char *file, ssSweepAxis *axis, ssDiag *diag)
{
	ssYDoc doc;
	memset(&doc, 0, sizeof doc);
	size_t fl = strlen(file);
	int json = fl > 5 && !strcmp(file + fl - 5, ".json");
	if (ssYaml_Parse(text, len, json, file, diag, &doc) != 0) return -1;
	ssYNode *n = ssYaml_Deref(doc.root);
	const char *p = axis->path;
	char done[512] = "";
	int rc = -1;
	while (*p) {
		size_t segLen = strcspn(p, ".[");
		if (segLen > 0) {
			ssYNode *next = NULL;
			if (n && n->kind == SS_Y_MAP) next = mapGet(n, p, segLen);
			else if (n && n->kind == SS_Y_SEQ)
				for (int i = 0; i < n->count && !next; ++i) {
					ssYNode *nm = ssYaml_Deref(mapGet(n->items[i], "name", 4));
					if (nm && nm->kind == SS_Y_SCALAR && strlen(nm->text) == segLen && !strncmp(nm->text, p, segLen))
						next = n->items[i];
				}
			if (!next) {
				char keys[400];
				available(n, keys, sizeof keys);
				ssDiag_Add(diag, SS_DIAG_ERROR, file, n ? n->line : 1, n ? n->column : 1, axis->path,
				           "--param: no '%.*s' %s%s%s (there: %s)", (int)segLen, p, done[0] ? "under " : "at the top",
				           done, "", keys[0] ? keys : "nothing to name");
				goto out;
			}
			n = ssYaml_Deref(next);
			snprintf(done + strlen(done), sizeof done - strlen(done), "%s%.*s", done[0] ? "." : "", (int)segLen, p);
			p += segLen;
		}
		if (*p == '[') {
			char *end;
			long idx = strtol(p + 1, &end, 10);
			if (*end != ']' || idx < 0 || !n || n->kind != SS_Y_SEQ || idx >= n->count) {
				ssDiag_Add(diag, SS_DIAG_ERROR, file, n ? n->line : 1, n ? n->column : 1, axis->path,
				           "--param: '%s' has no item %.*s (a list of %d)", done, (int)strcspn(p, "]") + 1, p,
				           n && n->kind == SS_Y_SEQ ? n->count : 0);
				goto out;
			}
			n = ssYaml_Deref(n->items[idx]);
			snprintf(done + strlen(done), sizeof done - strlen(done), "[%ld]", idx);
			p = end + 1;
		}
		if (*p == '.') ++p;
	}
	/* a dispersion: its nominal */
	if (n && n->kind == SS_Y_MAP && mapGet(n, "nominal", 7)) n = ssYaml_Deref(mapGet(n, "nominal", 7));
	if (!n || n->kind != SS_Y_SCALAR) {
		ssDiag_Add(diag, SS_DIAG_ERROR, file, n ? n->line : 1, n ? n->column : 1, axis->path,
		           "--param: '%s' is %s, not a value to sweep%s", axis->path,
		           n && n->kind == SS_Y_SEQ ? "a list" : "a mapping",
		           n && n->kind == SS_Y_SEQ ? " (a per-copy list: give PATH[i])" : "");
		goto out;
	}
	/* the bytes of the value: line and column (1-based) to an offset */
	size_t off = 0;
	for (int line = 1; line < n->line && off < len; ++off)
		if (text[off] == '\n') ++line;
	off += (size_t)(n->column - 1);
	size_t length = 0;
	if (off < len && (text[off] == '"' || text[off] == '\'')) {
		char q = text[off];
		size_t e = off + 1;
		while (e < len && text[e] != q) e += text[e] == '\\' && q == '"' ? 2 : 1;
		length = e + 1 - off;
	} else if (off + n->len <= len && !memcmp(text + off, n->text, n->len)) {
		length = n->len;
	}
	if (length == 0 || off + length > len) {
		ssDiag_Add(diag, SS_DIAG_ERROR, file, n->line, n->column, axis->path,
		           "--param: cannot find the value's text here (a multi-line value?)");
		goto out;
	}
	axis->offset = off;
	axis->length = length;
	axis->line = n->line;
	axis->column = n->column;
	snprintf(axis->original, sizeof axis->original, "%s", n->text);
	if (!axis->unit[0]) {
		double v;
		const char *u;
		if (ssUnits_Split(n->text, &v, &u) == 0) snprintf(axis->unit, sizeof axis->unit, "%s", u);
	}
	rc = 0;
out:
	ssYaml_Free(&doc);
	return rc;
}

double ssSweep_Value(const ssSweepAxis *a, int i)
{
	if (a->steps < 2) return a->from;
	/* the ends exactly, the points between evenly */
	if (i == a->steps - 1) return a->to;
	return a->from + (a->to - a->from) * i / (a->steps - 1);
}

/* ---- the runs ------------------------------------------------------------------------ */

static char *pointText(const char *text, size_t len, const ssSweepAxis *axes, int axisCount,
                       const int *step, int json, size_t *outLen)
{
	/* replace from the last value in the text to the first, so offsets stay valid */
	int order[SS_SWEEP_MAX_AXES] = {0, 1};
	if (axisCount == 2 && axes[1].offset < axes[0].offset) order[0] = 1, order[1] = 0;
	char *buf = zcalloc(len + 1 + 160 * SS_SWEEP_MAX_AXES, 1);
	if (!buf) return NULL; /* out of memory */
	memcpy(buf, text, len);
	size_t cur = len;
	for (int j = axisCount - 1; j >= 0; --j) {
		const ssSweepAxis *a = &axes[order[j]];
		char val[160];
		double v = ssSweep_Value(a, step[order[j]]);
		if (json)
			snprintf(val, sizeof val, a->unit[0] ? "\"%.17g %s\"" : "%.17g", v, a->unit);
		else
			snprintf(val, sizeof val, a->unit[0] ? "%.17g %s" : "%.17g", v, a->unit);
		size_t vl = strlen(val);
		memmove(buf + a->offset + vl, buf + a->offset + a->length, cur - a->offset - a->length);
		memcpy(buf + a->offset, val, vl);
		cur = cur - a->length + vl;
	}
	buf[cur] = 0;
	*outLen = cur;
	return buf;
}

typedef struct SweepTexts {
	const char *text;
	size_t len;
	const ssSweepAxis *axes;
	int axisCount, json;
} SweepTexts;

static void stepsOf(const ssSweepAxis *axes, int axisCount, long i, int *step)
{
	step[0] = (int)(i % axes[0].steps);
	step[1] = axisCount > 1 ? (int)(i / axes[0].steps) : 0;
}

/* point i's scenario text (ssMcTextMaker); NULL: out of memory */
static char *sweepText(void *context, long i, size_t *len)
{
	const SweepTexts *st = context;
	int step[SS_SWEEP_MAX_AXES];
	stepsOf(st->axes, st->axisCount, i, step);
	return pointText(st->text, st->len, st->axes, st->axisCount, step, st->json, len);
}

int ssSweep_Run(const char *path, const char *text, size_t len, ssRegistry *reg,
                const ssLoadOptions *lopt, ssSweepAxis *axes, int axisCount, ssSweepResult *res,
                ssDiag *diag)
{
	memset(res, 0, sizeof *res);
	res->axisCount = axisCount;
	res->points = 1;
	for (int a = 0; a < axisCount; ++a) res->points *= axes[a].steps;
	size_t pl = strlen(path);
	SweepTexts st = {text, len, axes, axisCount, pl > 5 && !strcmp(path + pl - 5, ".json")};
	res->failed = zcalloc((size_t)res->points, sizeof *res->failed);
	res->messages = zcalloc((size_t)res->points, sizeof *res->messages);
	if (!res->failed || !res->messages) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path, 0, 0, NULL, "out of memory (the sweep's %ld points)", res->points);
		return -2;
	}
	/* the first point is the user's input: loaded here, its problems are bad input, its
	 * warnings are shown once, and it gives the names, units and limits (res->first) */
	size_t tl;
	char *t = sweepText(&st, 0, &tl);
	if (!t) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path, 0, 0, NULL, "out of memory (the first point's text)");
		return -2;
	}
	ssDiag local;
	ssDiag_Init(&local);
	ssScenario *s = ssLoadScenarioText(t, tl, path, reg, lopt, &local);
	free(t);
	for (int k = 0; k < local.count; ++k)
		ssDiag_Add(diag, local.items[k].level, local.items[k].file, local.items[k].line, local.items[k].column,
		           local.items[k].path, s ? "%s" : "%s (the sweep's first point)", local.items[k].message);
	ssDiag_Free(&local);
	if (!s) return -1;
	res->first = s;
	res->outcomeCount = ssMc_OutcomeCount(s);
	res->requirementCount = s->requirementCount;
	res->outcomes = zcalloc((size_t)res->points * res->outcomeCount, sizeof(double));
	res->reqValues = zcalloc((size_t)res->points * (res->requirementCount ? res->requirementCount : 1), sizeof(double));
	/* every point (the first too) is its text loaded and run at its nominal values by
	 * ssMc_RunText: over the workers and, under mpirun, the ranks (they load the texts
	 * themselves), or one after the other here with -j 1 alone; the same numbers either way */
	ssMcTextOutcome *results = zcalloc((size_t)res->points, sizeof *results);
	const char *what = "the points' outcomes";
	if (!res->outcomes || !res->reqValues || !results) goto outOfMemory;
	long rc = -1;
	int jobs = ssAna_Jobs();
	if (jobs != 1 || ssMc_DistributedRanks() > 1) {
		ssMcPointsOptions po;
		ssMc_DefaultPointsOptions(&po);
		po.jobs = jobs; /* no run timeout: as with -j 1, and as the other analyses */
		ssDiag d;
		ssDiag_Init(&d);
		rc = ssMc_RunTexts(s, lopt, reg, res->points, sweepText, &st, res->outcomeCount, res->requirementCount, &po,
		                   results, res->outcomes, res->reqValues, &d);
		ssDiag_Free(&d);
	}
	what = "a point's scenario text";
	for (long i = 0; rc < 0 && i < res->points; ++i) { /* here (also when no worker could start) */
		t = sweepText(&st, i, &tl);
		if (!t) goto outOfMemory;
		ssMc_RunText(reg, path, lopt, t, tl, res->outcomeCount, res->requirementCount, &results[i],
		             res->outcomes + (size_t)i * res->outcomeCount,
		             res->reqValues + (size_t)i * res->requirementCount);
		free(t);
	}
	what = "the failed points' messages";
	for (long i = 0; i < res->points; ++i) {
		if (results[i].state == 0) continue;
		res->failed[i] = results[i].state == 1 ? 1 : 2;
		res->messages[i] = strdup(results[i].message);
		if (!res->messages[i]) goto outOfMemory;
		++res->failedPoints;
	}
	free(results);
	return 0;
outOfMemory:
	ssDiag_Add(diag, SS_DIAG_ERROR, path, 0, 0, NULL, "out of memory (%s)", what);
	free(results);
	return -2;
}

/* ---- output -------------------------------------------------------------------------- */

static void csvCell(FILE *fp, const char *text)
{
	if (!strpbrk(text, ",\"\n")) {
		fputs(text, fp);
		return;
	}
	fputc('"', fp);
	for (const char *c = text; *c; ++c) {
		if (*c == '"') fputc('"', fp);
		fputc(*c == '\n' ? ' ' : *c, fp);
	}
	fputc('"', fp);
}

int ssSweep_WriteCsv(const ssSweepAxis *axes, const ssSweepResult *res, const char *dir)
{
	char *path = ssPathJoin(dir, "sweep.csv");
	ssAtomicFile af;
	FILE *fp = path ? ssAtomic_Open(&af, path) : NULL;
	free(path);
	if (!fp) return -1;
	const ssScenario *s = res->first;
	for (int a = 0; a < res->axisCount; ++a) fprintf(fp, "%s[%s],", axes[a].path, axes[a].unit[0] ? axes[a].unit : "1");
	fprintf(fp, "status");
	char col[256];
	for (int k = 0; k < res->outcomeCount; ++k) fprintf(fp, ",%s", ssMc_OutcomeName(s, k, col, sizeof col));
	for (int r = 0; r < res->requirementCount; ++r)
		fprintf(fp, ",value.%s[%s]", s->requirements[r].name, ssMc_RequirementSiUnit(&s->requirements[r]));
	for (int r = 0; r < res->requirementCount; ++r) fprintf(fp, ",req.%s", s->requirements[r].name);
	fprintf(fp, ",message\n");
	for (long i = 0; i < res->points; ++i) {
		int step[2] = {(int)(i % axes[0].steps), res->axisCount > 1 ? (int)(i / axes[0].steps) : 0};
		for (int a = 0; a < res->axisCount; ++a) fprintf(fp, "%.17g,", ssSweep_Value(&axes[a], step[a]));
		fprintf(fp, "%s", res->failed[i] ? "failed" : "ok");
		for (int k = 0; k < res->outcomeCount; ++k) {
			double v = res->outcomes[(size_t)i * res->outcomeCount + k];
			fputc(',', fp);
			if (isfinite(v)) fprintf(fp, "%.17g", v);
		}
		for (int r = 0; r < res->requirementCount; ++r) {
			double v = res->reqValues[(size_t)i * res->requirementCount + r];
			fputc(',', fp);
			if (!res->failed[i] && isfinite(v)) fprintf(fp, "%.17g", v);
		}
		for (int r = 0; r < res->requirementCount; ++r) {
			double v = res->reqValues[(size_t)i * res->requirementCount + r];
			double m = ssRequirement_Margin(&s->requirements[r], v);
			fprintf(fp, ",%s", res->failed[i] ? "" : isnan(m) ? "n/a" : m >= 0 ? "pass" : "fail");
		}
		fputc(',', fp);
		if (res->messages[i]) csvCell(fp, res->messages[i]);
		fputc('\n', fp);
	}
	if (ferror(fp)) {
		ssAtomic_Abort(&af);
		return -1;
	}
	return ssAtomic_Commit(&af);
}

/* The name, SI unit, display scale and limit (NaN: none) of outcome w. */
static void outcomeInfo(const ssSweepResult *res, int w, char *name, size_t nameSize, char *unit, size_t unitSize,
                        double *scale, double *limit, char *limitName, size_t limitSize)
{
	const ssScenario *s = res->first;
	*limit = NAN;
	limitName[0] = 0;
	char si[64];
	if (w >= 0) {
		char col[256];
		ssMc_OutcomeName(s, w, col, sizeof col);
		const char *br = strrchr(col, '[');
		snprintf(name, nameSize, "%.*s", br ? (int)(br - col) : (int)strlen(col), col);
		snprintf(si, sizeof si, "%.*s", br ? (int)strlen(br) - 2 : 1, br ? br + 1 : "1");
		*scale = ssAna_DisplayUnit(si, unit, unitSize);
		return;
	}
	const ssRequirement *q = &s->requirements[-1 - w];
	snprintf(name, nameSize, "value.%s", q->name);
	if (q->unit[0] && q->unitScale > 0) {
		snprintf(unit, unitSize, "%s", q->unit);
		*scale = q->unitScale;
	} else {
		*scale = ssAna_DisplayUnit(ssMc_RequirementSiUnit(q), unit, unitSize);
	}
	if (q->kind != SS_REQ_NO_CONTACT || isfinite(q->limit)) *limit = q->kind == SS_REQ_NO_CONTACT ? 0.0 : q->limit;
	snprintf(limitName, limitSize, "requirement %s", q->name);
}

static double valueOf(const ssSweepResult *res, long i, int w)
{
	if (res->failed[i]) return NAN;
	return w >= 0 ? res->outcomes[(size_t)i * res->outcomeCount + w]
	              : res->reqValues[(size_t)i * res->requirementCount + (-1 - w)];
}

int ssSweep_WriteFigures(const ssSweepAxis *axes, const ssSweepResult *res, const int *which, int whichCount,
                         const char *dir, ssFigureList *figs)
{
	for (int f = 0; f < whichCount; ++f) {
		int w = which[f];
		char name[160], unit[64], limitName[160], stem[200], fig[240], title[600], q1[700], q2[400], q3[400];
		double scale, limit;
		outcomeInfo(res, w, name, sizeof name, unit, sizeof unit, &scale, &limit, limitName, sizeof limitName);
		ssAna_Stem(stem, sizeof stem, name);
		snprintf(fig, sizeof fig, "sweep_%s", stem);
		ssAtomicFile af;
		FILE *fp = ssAna_GpBegin(dir, fig, &af);
		if (!fp) return -1;
		fprintf(fp, "$points << EOD\n");
		long failed = 0;
		for (long i = 0; i < res->points; ++i) {
			int step[2] = {(int)(i % axes[0].steps), res->axisCount > 1 ? (int)(i / axes[0].steps) : 0};
			if (res->axisCount == 2 && step[0] == 0 && i > 0) fprintf(fp, "\n"); /* a grid row per value of the 2nd */
			double v = valueOf(res, i, w);
			failed += !isfinite(v);
			if (res->axisCount == 1)
				fprintf(fp, "%.10g,%.10g\n", ssSweep_Value(&axes[0], step[0]), isfinite(v) ? v / scale : NAN);
			else
				fprintf(fp, "%.10g,%.10g,%.10g\n", ssSweep_Value(&axes[0], step[0]), ssSweep_Value(&axes[1], step[1]),
				        isfinite(v) ? v / scale : NAN);
		}
		fprintf(fp, "EOD\n");
		ssAna_GpLoop(fp, fig);
		char xl[320], yl[320];
		snprintf(xl, sizeof xl, "%s [%s]", axes[0].path, axes[0].unit[0] ? axes[0].unit : "1");
		if (res->axisCount == 1) {
			snprintf(title, sizeof title, "%s against %s (%ld points%s)", name, axes[0].path, res->points,
			         failed ? ", gaps: failed or undefined" : "");
			snprintf(yl, sizeof yl, "%s [%s]", name, unit);
			fprintf(fp, "  set title %s\n  set xlabel %s\n  set ylabel %s\n  set key top left box opaque\n",
			        ssAna_GpQuote(q1, sizeof q1, title), ssAna_GpQuote(q2, sizeof q2, xl), ssAna_GpQuote(q3, sizeof q3, yl));
			if (isfinite(limit)) {
				/* the limit inside the y range, so it is always drawn */
				fprintf(fp, "  set offsets 0, 0, graph 0.05, graph 0.05\n");
				fprintf(fp, "  plot $points using 1:2 with linespoints pt 7 ps 0.6 lw 2 lc rgb \"#1f77b4\" title %s, \\\n"
				            "       %.10g with lines dt 2 lw 2 lc rgb \"#d62728\" title %s\n",
				        ssAna_GpQuote(q2, sizeof q2, name), limit / scale,
				        ssAna_GpQuote(q3, sizeof q3, limitName));
			} else {
				fprintf(fp, "  plot $points using 1:2 with linespoints pt 7 ps 0.6 lw 2 lc rgb \"#1f77b4\" title %s\n",
				        ssAna_GpQuote(q2, sizeof q2, name));
			}
		} else {
			snprintf(title, sizeof title, "%s [%s] over %s and %s (%ld points)%s", name, unit, axes[0].path, axes[1].path,
			         res->points, isfinite(limit) ? "; dashed: the requirement limit" : "");
			snprintf(yl, sizeof yl, "%s [%s]", axes[1].path, axes[1].unit[0] ? axes[1].unit : "1");
			fprintf(fp, "  set title %s\n  set xlabel %s\n  set ylabel %s\n",
			        ssAna_GpQuote(q1, sizeof q1, title), ssAna_GpQuote(q2, sizeof q2, xl), ssAna_GpQuote(q3, sizeof q3, yl));
			fprintf(fp, "  set view map\n  set pm3d map interpolate 0,0\n  set palette rgbformulae 33,13,10\n"
			            "  set cblabel %s\n  unset key\n",
			        ssAna_GpQuote(q2, sizeof q2, name));
			if (isfinite(limit))
				fprintf(fp, "  set contour base\n  set cntrparam levels discrete %.10g\n  unset clabel\n"
				            "  splot $points using 1:2:3 with pm3d, $points using 1:2:3 nosurface with lines dt 2 lw 3 lc rgb \"black\"\n",
				        limit / scale);
			else
				fprintf(fp, "  splot $points using 1:2:3 with pm3d\n");
		}
		if (ssAna_GpEnd(fp, &af) != 0) return -1;
		snprintf(title, sizeof title, "%s against %s%s%s", name, axes[0].path, res->axisCount > 1 ? " and " : "",
		         res->axisCount > 1 ? axes[1].path : "");
		ssAna_FigureAdd(figs, fig, title);
	}
	return 0;
}

void ssSweep_Free(ssSweepResult *res)
{
	for (long i = 0; res->messages && i < res->points; ++i) free(res->messages[i]);
	free(res->messages);
	free(res->outcomes);
	free(res->reqValues);
	free(res->failed);
	if (res->first) ssScenario_Destroy(res->first);
	memset(res, 0, sizeof *res);
}
