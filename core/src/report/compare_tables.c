/*
 * The tables of `stagesep compare` (report renders, it does not simulate: the runs and
 * campaigns are made by compare/compare.c): compare.csv, compare.md and the terminal table
 * from each scenario's nominal outcome and runs.csv.
 */
#include "report/compare_tables.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mc/mc.h"
#include "output/format.h"
#include "output/runfolder.h"
#include "report/runstats.h"
#include "util/fsutil.h"
#include "util/grow.h"
#include "util/strfmt.h"

static const double kDeg = 57.295779513082320876798; /* 180 / pi */



/* ------------------------------------------------------------------ tables ---- */

/* One CSV column (SI) and, separately, the display rows. */
typedef struct Col {
	char key[160];
	double v[SS_COMPARE_MAX];
	char text[SS_COMPARE_MAX][128];
	int isText;
} Col;

typedef struct DRow {
	char label[160];
	char unit[16];
	char cell[SS_COMPARE_MAX][96];
	int section; /* 0 nominal, 1 Monte Carlo */
} DRow;

typedef struct Tables {
	int n; /* scenarios */
	Col *cols;
	int ncols, capCols;
	DRow *rows;
	int nrows, capRows;
	char (*reqShown)[192]; /* each requirement's name in labels, with its pair when it has one */
} Tables;

static Col *colGet(Tables *t, const char *key, int isText)
{
	for (int i = 0; i < t->ncols; ++i)
		if (!strcmp(t->cols[i].key, key)) return &t->cols[i];
	if (SS_GROW(t->cols, t->capCols, t->ncols + 1L, 32) != 0) return NULL;
	Col *c = &t->cols[t->ncols++];
	memset(c, 0, sizeof *c);
	ssStr_Format(c->key, sizeof c->key, "%s", key);
	c->isText = isText;
	for (int i = 0; i < SS_COMPARE_MAX; ++i) c->v[i] = NAN;
	return c;
}

static DRow *rowGet(Tables *t, const char *label, const char *unit, int section)
{
	for (int i = 0; i < t->nrows; ++i)
		if (!strcmp(t->rows[i].label, label) && t->rows[i].section == section) return &t->rows[i];
	if (SS_GROW(t->rows, t->capRows, t->nrows + 1L, 32) != 0) return NULL;
	DRow *r = &t->rows[t->nrows++];
	memset(r, 0, sizeof *r);
	ssStr_Format(r->label, sizeof r->label, "%s", label);
	ssStr_Format(r->unit, sizeof r->unit, "%s", unit);
	r->section = section;
	for (int i = 0; i < SS_COMPARE_MAX; ++i) ssStr_Format(r->cell[i], sizeof r->cell[i], "-");
	return r;
}

static void dispNum(char *out, size_t n, double v)
{
	if (!isfinite(v)) ssStr_Format(out, n, "-");
	else ssStr_Format(out, n, "%.6g", v == 0 ? 0.0 : v);
}

/* A numeric quantity: CSV column key (SI) and a display row (value * scale, unit). A rate
 * or an angle within SS_FORMAT_ZERO_REL of 1 deg/s or 1 deg (the scale stdout uses) shows as
 * 0: a nominal symmetric run's 2.5e-16 deg/s tip-off rate is round-off, not a motion (the
 * CSV keeps the value). */
static void putNum(Tables *t, int i, const char *key, const char *label, const char *unit, double scale, double v,
                   int section)
{
	Col *c = colGet(t, key, 0);
	DRow *r = rowGet(t, label, unit, section);
	if (!c || !r) return;
	c->v[i] = v;
	double shown = v * scale;
	if ((!strcmp(unit, "deg/s") || !strcmp(unit, "deg")) && fabs(shown) <= SS_FORMAT_ZERO_REL) shown = 0;
	dispNum(r->cell[i], sizeof r->cell[i], shown);
}

/* The time of a maximum that is zero to round-off (shown 0 by putNum) tells nothing: the
 * display cell says so (the CSV keeps the time). */
static void zeroThroughout(Tables *t, int i, const char *timeLabel, double maxShown)
{
	if (!(fabs(maxShown) <= SS_FORMAT_ZERO_REL)) return;
	DRow *r = rowGet(t, timeLabel, "s", 0);
	if (r) ssStr_Format(r->cell[i], sizeof r->cell[i], "- (0 throughout)");
}

static void putText(Tables *t, int i, const char *key, const char *label, const char *text, int section)
{
	Col *c = colGet(t, key, 1);
	DRow *r = label ? rowGet(t, label, "", section) : NULL;
	if (!c) return;
	ssStr_Format(c->text[i], sizeof c->text[i], "%s", text);
	if (r) ssStr_Format(r->cell[i], sizeof r->cell[i], "%s", text);
}

static void freeTables(Tables *t)
{
	free(t->cols);
	free(t->rows);
	memset(t, 0, sizeof *t);
}

static int cmpDouble(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? -1 : x > y;
}

/* Percentile p (percent) of sorted v[0..n), linear between order statistics ("type 7", as
 * summary.json's). */
static double pct7(const double *v, long n, double p)
{
	if (n <= 0) return NAN;
	double h = (double)(n - 1) * p / 100.0;
	long lo = (long)floor(h);
	if (lo >= n - 1) return v[n - 1];
	return v[lo] + (h - (double)lo) * (v[lo + 1] - v[lo]);
}

/* The display unit of a requirement's quantity: cm for clearances, deg/s, deg, m. */
static double reqScale(ssReqKind k, const char **unit)
{
	switch (k) {
	case SS_REQ_MIN_CLEARANCE:
	case SS_REQ_NO_CONTACT: *unit = "cm"; return 100.0;
	case SS_REQ_MAX_TIPOFF: *unit = "deg/s"; return kDeg;
	case SS_REQ_MAX_CONING: *unit = "deg"; return kDeg;
	default: *unit = "m"; return 1.0;
	}
}

/* Monte Carlo statistics of one outcome column into the tables: mean, sd, mean -+ 3 sd
 * (compare.csv), percentiles and extremes. */
static void putMc(Tables *t, int i, const ssCsvTable *runs, const char *column, const char *label, int preferCm)
{
	int ci = ssCsv_Find(runs, column);
	if (ci < 0) return;
	ssMoments m;
	ssRunStats_Column(runs, ci, &m);
	char name[160], unit[32];
	ssCsv_SplitName(column, name, sizeof name, unit, sizeof unit);
	double sd = ssMoments_Sd(&m);
	double mean = m.n > 0 ? m.mean : NAN;
	if (m.n == 0) sd = NAN;
	char key[200];
	ssStr_Format(key, sizeof key, "mc.%s.mean[%s]", name, unit);
	colGet(t, key, 0)->v[i] = mean;
	ssStr_Format(key, sizeof key, "mc.%s.sd[%s]", name, unit);
	colGet(t, key, 0)->v[i] = sd;
	ssStr_Format(key, sizeof key, "mc.%s.mean-3sd[%s]", name, unit);
	colGet(t, key, 0)->v[i] = mean - 3 * sd;
	ssStr_Format(key, sizeof key, "mc.%s.mean+3sd[%s]", name, unit);
	colGet(t, key, 0)->v[i] = mean + 3 * sd;
	const char *lab = unit;
	double s = 1.0;
	if (!strcmp(unit, "rad/s")) {
		lab = "deg/s";
		s = kDeg;
	} else if (!strcmp(unit, "rad")) {
		lab = "deg";
		s = kDeg;
	} else if (!strcmp(unit, "m") && preferCm) {
		lab = "cm";
		s = 100.0;
	}
	/* bounded and skewed outcomes (a tip-off rate, a clearance): the 0.135 % and 99.865 %
	 * percentiles and min / max, not mean +- 3 sigma, which can reach impossible values */
	double *v = malloc((size_t)(runs->rows + 1) * sizeof *v);
	long n = 0;
	for (int row = 0; v && row < runs->rows; ++row) {
		double x = ssCsv_At(runs, row, ci);
		if (isfinite(x) && ssRunStats_RowOk(runs, row)) v[n++] = x;
	}
	if (v && n > 0) qsort(v, (size_t)n, sizeof *v, cmpDouble);
	double p1 = v ? pct7(v, n, 0.135) : NAN, p2 = v ? pct7(v, n, 99.865) : NAN;
	ssStr_Format(key, sizeof key, "mc.%s.p0.135[%s]", name, unit);
	colGet(t, key, 0)->v[i] = p1;
	ssStr_Format(key, sizeof key, "mc.%s.p99.865[%s]", name, unit);
	colGet(t, key, 0)->v[i] = p2;
	ssStr_Format(key, sizeof key, "mc.%s.min[%s]", name, unit);
	colGet(t, key, 0)->v[i] = n > 0 ? v[0] : NAN;
	ssStr_Format(key, sizeof key, "mc.%s.max[%s]", name, unit);
	colGet(t, key, 0)->v[i] = n > 0 ? v[n - 1] : NAN;
	char l2[200];
	ssStr_Format(l2, sizeof l2, "%s, 0.135 %% .. 99.865 %% [min, max]", label);
	DRow *r = rowGet(t, l2, lab, 1);
	if (r) {
		if (n == 0) /* a coning column empty in every run: no stage spun */
			ssStr_Format(r->cell[i], sizeof r->cell[i], "%s", strstr(column, ".max_coning[") ? "n/a (no spin)" : "-");
		else
			ssStr_Format(r->cell[i], sizeof r->cell[i], "%.4g .. %.4g [%.4g, %.4g]", p1 * s, p2 * s, v[0] * s, v[n - 1] * s);
	}
	free(v);
}

static void fillNominal(Tables *t, int i, const ssCompareEntry *e, char bodies[][64], int nb, char reqs[][64], int nr,
                        char pairs[][128], int np)
{
	const ssRunOutcome *o = &e->out;
	putText(t, i, "scenario", NULL, e->name, 0);
	putText(t, i, "folder", NULL, e->folder, 0);
	putText(t, i, "path", NULL, e->path, 0);
	if (!e->ran) {
		putText(t, i, "status", "status", "setup failed", 0);
		return;
	}
	putText(t, i, "status", "status", o->status == SS_RUN_OK ? "ok" : "failed", 0);
	putNum(t, i, "separation_time[s]", "separation time", "s", 1.0, o->separationTime >= 0 ? o->separationTime : NAN, 0);
	putNum(t, i, "rel.final_distance[m]", "relative distance at the end", "m", 1.0, o->finalDistance, 0);
	putNum(t, i, "rel.final_speed[m/s]", "relative speed at the end", "m/s", 1.0, o->finalRelSpeed, 0);
	putNum(t, i, "rel.final_axial_velocity[m/s]", "relative axial velocity at the end", "m/s", 1.0,
	       o->finalAxialVelocity, 0);
	for (int b = 0; b < nb; ++b) {
		int k = ssScenario_FindBody(e->s, bodies[b]);
		double mt = NAN, tt = NAN, mc = NAN, tc = NAN;
		if (k >= 0 && k < o->bodyCount) {
			mt = o->maxTipoff[k];
			tt = o->tMaxTipoff[k];
			mc = o->maxConing[k];
			tc = o->tMaxConing[k];
		}
		char key[160], label[160];
		ssStr_Format(key, sizeof key, "%s.max_tipoff[rad/s]", bodies[b]);
		ssStr_Format(label, sizeof label, "max tip-off rate, %s", bodies[b]);
		putNum(t, i, key, label, "deg/s", kDeg, mt, 0);
		ssStr_Format(key, sizeof key, "%s.t_max_tipoff[s]", bodies[b]);
		ssStr_Format(label, sizeof label, "time of max tip-off rate, %s", bodies[b]);
		putNum(t, i, key, label, "s", 1.0, tt, 0);
		zeroThroughout(t, i, label, mt * kDeg);
		ssStr_Format(key, sizeof key, "%s.max_coning[rad]", bodies[b]);
		ssStr_Format(label, sizeof label, "max coning angle, %s", bodies[b]);
		putNum(t, i, key, label, "deg", kDeg, mc, 0);
		if (k >= 0 && k < o->bodyCount && isnan(mc)) {
			/* eq 30 defines no coning angle for a stage that never spun (docs/results.md) */
			DRow *na = rowGet(t, label, "deg", 0);
			if (na) ssStr_Format(na->cell[i], sizeof na->cell[i], "n/a (no spin)");
		}
		ssStr_Format(key, sizeof key, "%s.t_max_coning[s]", bodies[b]);
		ssStr_Format(label, sizeof label, "time of max coning angle, %s", bodies[b]);
		putNum(t, i, key, label, "s", 1.0, tc, 0);
		zeroThroughout(t, i, label, mc * kDeg);
	}
	putNum(t, i, "min_clearance[m]", "minimum clearance", "cm", 100.0, o->hasGeometry ? o->minClearance : NAN, 0);
	putNum(t, i, "t_min_clearance[s]", "time of minimum clearance", "s", 1.0, o->hasGeometry ? o->tMinClearance : NAN, 0);
	/* three or more bodies: each pair's own minimum (issue 15), by pair name */
	for (int k = 0; k < np; ++k) {
		double v = NAN, at = NAN;
		for (int j = 0; j < o->pairCount && j < e->s->clearancePairCount; ++j) {
			char pn[128];
			ssScenario_PairName(e->s, e->s->clearancePairs[j][0], e->s->clearancePairs[j][1], pn, sizeof pn);
			if (strcmp(pn, pairs[k]) == 0) {
				v = o->pairMinClearance[j];
				at = o->tPairMinClearance[j];
			}
		}
		char key[200], label[200];
		ssStr_Format(key, sizeof key, "min_clearance.%s[m]", pairs[k]);
		ssStr_Format(label, sizeof label, "minimum clearance, %s", pairs[k]);
		putNum(t, i, key, label, "cm", 100.0, v, 0);
		ssStr_Format(key, sizeof key, "t_min_clearance.%s[s]", pairs[k]);
		ssStr_Format(label, sizeof label, "time of minimum clearance, %s", pairs[k]);
		putNum(t, i, key, label, "s", 1.0, at, 0);
	}
	char parts[160];
	ssStr_Format(parts, sizeof parts, "%s / %s", o->minPartA, o->minPartB);
	putText(t, i, "min_clearance_parts", "parts at minimum clearance", o->hasGeometry ? parts : "-", 0);
	putNum(t, i, "contact[1]", "contact (1 yes, 0 no)", "", 1.0, o->contact ? 1.0 : 0.0, 0);
	putNum(t, i, "t_contact[s]", "first contact time", "s", 1.0, o->contact ? o->tContact : NAN, 0);
	putNum(t, i, "contact_normal_velocity[m/s]", "closing speed at first contact", "m/s", 1.0,
	       o->contact ? o->contactNormalVelocity : NAN, 0);
	putNum(t, i, "contact_energy[J]", "contact energy", "J", 1.0, o->contact ? o->contactEnergy : NAN, 0);
	for (int q = 0; q < nr; ++q) {
		char key[160], label[160];
		ssStr_Format(key, sizeof key, "req.%s", reqs[q]);
		ssStr_Format(label, sizeof label, "requirement %s", t->reqShown[q]);
		const char *v = "-";
		for (int r = 0; r < e->s->requirementCount && r < o->requirementCount; ++r)
			if (e->s->requirements[r].name && !strcmp(e->s->requirements[r].name, reqs[q]))
				v = o->status != SS_RUN_OK ? "no verdict" : (o->requirementPass[r] ? "pass" : "FAIL");
		putText(t, i, key, label, v, 0);
	}
	/* how far each requirement is from its limit, positive = met, in its unit */
	for (int q = 0; q < nr; ++q) {
		for (int r = 0; r < e->s->requirementCount && r < o->requirementCount; ++r) {
			const ssRequirement *rq = &e->s->requirements[r];
			if (!rq->name || strcmp(rq->name, reqs[q]) != 0) continue;
			const char *u;
			double sc = reqScale(rq->kind, &u);
			char key[160], label[160];
			ssStr_Format(key, sizeof key, "req.%s.margin", reqs[q]);
			ssStr_Format(label, sizeof label, "margin of %s (positive: met)", t->reqShown[q]);
			double m = o->status == SS_RUN_OK && o->requirementApplicable[r] ? o->requirementMargin[r] : NAN;
			putNum(t, i, key, label, u, sc, m, 0);
		}
	}
}

/* The runs.csv value a requirement judges in row `row` (SI), NaN when it has none there. */
static double reqValue(const ssScenario *s, const ssRequirement *q, const ssCsvTable *r, int row)
{
	char col[160];
	/* the value the campaign judged (runs.csv value.<name>[unit]) when the table has it */
	if (q->name) {
		int n = snprintf(col, sizeof col, "value.%s[", q->name);
		for (int c = 0; n > 0 && (size_t)n < sizeof col && c < r->cols; ++c)
			if (strncmp(r->names[c], col, (size_t)n) == 0) return ssCsv_At(r, row, c);
	}
	switch (q->kind) {
	case SS_REQ_MIN_CLEARANCE:
		if (q->pair >= 0 && q->pair < s->clearancePairCount) {
			/* a pair's requirement judges that pair's minimum, not the overall one */
			char pair[128];
			ssScenario_PairName(s, s->clearancePairs[q->pair][0], s->clearancePairs[q->pair][1], pair, sizeof pair);
			ssStr_Format(col, sizeof col, "min_clearance.%s[m]", pair);
			return ssCsv_At(r, row, ssCsv_Find(r, col));
		}
		return ssCsv_At(r, row, ssCsv_Find(r, "min_clearance[m]"));
	case SS_REQ_NO_CONTACT: return ssCsv_At(r, row, ssCsv_Find(r, "min_clearance[m]"));
	case SS_REQ_MAX_TIPOFF:
	case SS_REQ_MAX_CONING: {
		double worst = NAN;
		for (int b = 0; b < s->bodyCount; ++b) {
			if (q->body >= 0 && b != q->body) continue;
			ssStr_Format(col, sizeof col, q->kind == SS_REQ_MAX_TIPOFF ? "%s.max_tipoff[rad/s]" : "%s.max_coning[rad]",
			     s->bodies[b].name ? s->bodies[b].name : "?");
			double v = ssCsv_At(r, row, ssCsv_Find(r, col));
			if (isfinite(v) && !(v <= worst)) worst = v;
		}
		return worst;
	}
	case SS_REQ_MIN_DISTANCE:
		/* runs.csv holds the distance at the end only */
		if (isfinite(q->at) && fabs(q->at - s->tEnd) > 1e-9 * fmax(1.0, s->tEnd)) return NAN;
		return ssCsv_At(r, row, ssCsv_Find(r, "rel.final_distance[m]"));
	default: return NAN;
	}
}

static void fillMc(Tables *t, int i, const ssCompareEntry *e, char bodies[][64], int nb, char reqs[][64], int nr,
                   char pairs[][128], int np)
{
	const ssCsvTable *r = &e->runs;
	/* each requirement: how often it failed, and the worst run's margin (positive: met) */
	int ic = ssCsv_Find(r, "index");
	for (int k = 0; k < nr; ++k) {
		const ssRequirement *q = NULL;
		for (int j = 0; j < e->s->requirementCount; ++j)
			if (e->s->requirements[j].name && !strcmp(e->s->requirements[j].name, reqs[k])) q = &e->s->requirements[j];
		char col[160], label[200], key[200];
		ssStr_Format(col, sizeof col, "req.%s", reqs[k]);
		int rc = ssCsv_Find(r, col);
		if (!q || rc < 0) continue;
		ssFailureStats fs;
		ssRunStats_Failures(r, rc, &fs);
		ssStr_Format(key, sizeof key, "mc.req.%s.failures[1]", reqs[k]);
		ssStr_Format(label, sizeof label, "requirement %s: failures / runs", t->reqShown[k]);
		colGet(t, key, 0)->v[i] = (double)fs.failures;
		DRow *row = rowGet(t, label, "", 1);
		if (row) ssStr_Format(row->cell[i], sizeof row->cell[i], "%ld / %ld%s", fs.failures, fs.runs, fs.failures ? " FAIL" : "");
		const char *u;
		double sc = reqScale(q->kind, &u);
		double worst = NAN;
		long worstRun = -1;
		for (int rr = 0; rr < r->rows; ++rr) {
			if (!ssRunStats_RowOk(r, rr)) continue;
			double v = reqValue(e->s, q, r, rr);
			if (!isfinite(v)) continue;
			double m = ssRequirement_Margin(q, v);
			if (isnan(worst) || m < worst) {
				worst = m;
				worstRun = ic >= 0 ? (long)ssCsv_At(r, rr, ic) : rr;
			}
		}
		ssStr_Format(key, sizeof key, "mc.req.%s.worst_margin", reqs[k]);
		colGet(t, key, 0)->v[i] = worst;
		ssStr_Format(label, sizeof label, "requirement %s: worst margin (run)", t->reqShown[k]);
		row = rowGet(t, label, u, 1);
		if (row && isfinite(worst)) ssStr_Format(row->cell[i], sizeof row->cell[i], "%.4g (run %ld)", worst * sc, worstRun);
	}
	ssFailureStats f;
	ssRunStats_Failures(r, -1, &f);
	putNum(t, i, "mc.runs[1]", "runs", "", 1.0, (double)f.runs, 1);
	putNum(t, i, "mc.failed_runs[1]", "runs that failed to finish", "", 1.0, (double)f.failedRuns, 1);
	putNum(t, i, "mc.failures[1]", "failures (not finished or a requirement violated)", "", 1.0, (double)f.failures, 1);
	colGet(t, "mc.p_failure[1]", 0)->v[i] = f.p;
	colGet(t, "mc.p_failure.lo95[1]", 0)->v[i] = f.lo;
	colGet(t, "mc.p_failure.hi95[1]", 0)->v[i] = f.hi;
	DRow *row = rowGet(t, "failure probability [95 % interval]", "", 1);
	if (row) ssStr_Format(row->cell[i], sizeof row->cell[i], "%.4g [%.3g, %.3g]", f.p, f.lo, f.hi);
	putMc(t, i, r, "separation_time[s]", "separation time", 0);
	putMc(t, i, r, "rel.final_distance[m]", "relative distance at the end", 0);
	putMc(t, i, r, "rel.final_speed[m/s]", "relative speed at the end", 0);
	putMc(t, i, r, "rel.final_axial_velocity[m/s]", "relative axial velocity at the end", 0);
	for (int b = 0; b < nb; ++b) {
		char col[160], label[160];
		ssStr_Format(col, sizeof col, "%s.max_tipoff[rad/s]", bodies[b]);
		ssStr_Format(label, sizeof label, "max tip-off rate, %s", bodies[b]);
		putMc(t, i, r, col, label, 0);
		ssStr_Format(col, sizeof col, "%s.max_coning[rad]", bodies[b]);
		ssStr_Format(label, sizeof label, "max coning angle, %s", bodies[b]);
		putMc(t, i, r, col, label, 0);
	}
	putMc(t, i, r, "min_clearance[m]", "minimum clearance", 1);
	for (int k = 0; k < np; ++k) {
		char col[200], label[200];
		ssStr_Format(col, sizeof col, "min_clearance.%s[m]", pairs[k]);
		ssStr_Format(label, sizeof label, "minimum clearance, %s", pairs[k]);
		putMc(t, i, r, col, label, 1);
	}
	int cc = ssCsv_Find(r, "contact[1]");
	if (cc >= 0) {
		long k = 0, n = 0;
		for (int row2 = 0; row2 < r->rows; ++row2) {
			if (!ssRunStats_RowOk(r, row2)) continue;
			++n;
			if (ssCsv_At(r, row2, cc) > 0.5) ++k;
		}
		double lo = NAN, hi = NAN;
		if (n > 0) ssMc_ClopperPearson(k, n, 0.95, &lo, &hi);
		double p = n > 0 ? (double)k / (double)n : NAN;
		colGet(t, "mc.p_contact[1]", 0)->v[i] = p;
		colGet(t, "mc.p_contact.lo95[1]", 0)->v[i] = lo;
		colGet(t, "mc.p_contact.hi95[1]", 0)->v[i] = hi;
		DRow *rr = rowGet(t, "collision probability [95 % interval]", "", 1);
		if (rr) ssStr_Format(rr->cell[i], sizeof rr->cell[i], "%.4g [%.3g, %.3g]", p, lo, hi);
	}
}

/* ------------------------------------------------------------------ output ---- */

static void csvCell(FILE *fp, const char *s)
{
	if (strpbrk(s, ",\"\n")) {
		fputc('"', fp);
		for (; *s; ++s) {
			if (*s == '"') fputc('"', fp);
			fputc(*s == '\n' ? ' ' : *s, fp);
		}
		fputc('"', fp);
	} else {
		fputs(s, fp);
	}
}

static int writeCsv(const char *dir, const Tables *t, ssDiag *diag)
{
	char *p = ssPathJoin(dir, "compare.csv");
	ssAtomicFile af;
	FILE *fp = p ? ssAtomic_Open(&af, p) : NULL;
	if (!fp) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s/compare.csv: cannot write: %s", dir, strerror(errno));
		free(p);
		return -1;
	}
	for (int c = 0; c < t->ncols; ++c) {
		if (c) fputc(',', fp);
		csvCell(fp, t->cols[c].key);
	}
	fputc('\n', fp);
	for (int i = 0; i < t->n; ++i) {
		for (int c = 0; c < t->ncols; ++c) {
			const Col *col = &t->cols[c];
			if (c) fputc(',', fp);
			if (col->isText) csvCell(fp, col->text[i]);
			else if (isfinite(col->v[i])) fprintf(fp, "%.17g", col->v[i] == 0 ? 0.0 : col->v[i]);
		}
		fputc('\n', fp);
	}
	int rc = ssAtomic_Commit(&af);
	if (rc != 0) ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s: cannot write: %s", p, strerror(errno));
	free(p);
	return rc;
}

static void mdCell(FILE *fp, const char *s)
{
	for (; *s; ++s) {
		if (*s == '|') fputs("\\|", fp);
		else fputc(*s, fp);
	}
}

static void mdTable(FILE *fp, const Tables *t, const ssCompareEntry *e, int section)
{
	fprintf(fp, "| quantity | unit |");
	for (int i = 0; i < t->n; ++i) {
		fputc(' ', fp);
		mdCell(fp, e[i].name);
		fprintf(fp, " |");
	}
	fprintf(fp, "\n|---|---|");
	for (int i = 0; i < t->n; ++i) fprintf(fp, "---:|");
	fputc('\n', fp);
	for (int r = 0; r < t->nrows; ++r) {
		const DRow *row = &t->rows[r];
		if (row->section != section) continue;
		fprintf(fp, "| ");
		mdCell(fp, row->label);
		fprintf(fp, " | %s |", row->unit);
		for (int i = 0; i < t->n; ++i) {
			fputc(' ', fp);
			mdCell(fp, row->cell[i]);
			fprintf(fp, " |");
		}
		fputc('\n', fp);
	}
}

static int writeMd(const char *dir, const Tables *t, const ssCompareEntry *e, const ssCompareTablesSpec *opt, char warn[][512],
                   int nwarn, ssDiag *diag)
{
	char *p = ssPathJoin(dir, "compare.md");
	ssAtomicFile af;
	FILE *fp = p ? ssAtomic_Open(&af, p) : NULL;
	if (!fp) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s/compare.md: cannot write: %s", dir, strerror(errno));
		free(p);
		return -1;
	}
	fprintf(fp, "# stagesep comparison\n\n| scenario | file | SHA-256 | run folder |\n|---|---|---|---|\n");
	for (int i = 0; i < t->n; ++i) {
		fprintf(fp, "| ");
		mdCell(fp, e[i].name);
		fprintf(fp, " | `%s` | `%.12s` | [%s](%s/) |\n", e[i].path, e[i].s ? e[i].s->hash : "?", e[i].folder,
		        e[i].folder);
	}
	if (nwarn > 0) {
		fprintf(fp, "\n**Warning: the vehicles differ.** The comparison is meant for mechanisms on one vehicle; "
		            "these scenarios differ from the first one (%s) in mass properties or geometry:\n\n",
		        e[0].name);
		for (int w = 0; w < nwarn; ++w) fprintf(fp, "- %s\n", warn[w]);
	}
	fprintf(fp, "\n## Nominal runs\n\n");
	mdTable(fp, t, e, 0);
	if (opt->mcRuns > 0) {
		fprintf(fp, "\n## Monte Carlo, %ld runs per scenario", opt->mcRuns);
		if (opt->haveSeed) fprintf(fp, ", seed %llu", (unsigned long long)opt->seed);
		fprintf(fp, "\n\nStatistics over the successful runs; failure = did not finish or violated a requirement; "
		            "intervals two-sided 95 %% Clopper-Pearson. Each campaign is in `<run folder>/mc/`.\n\n");
		mdTable(fp, t, e, 1);
	}
	fprintf(fp, "\nUnits: angles in deg, rates in deg/s, clearance in cm; compare.csv holds the same values in SI "
	            "with full precision.\n");
	int rc = ssAtomic_Commit(&af);
	if (rc != 0) ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s: cannot write: %s", p, strerror(errno));
	free(p);
	return rc;
}

static void printTable(FILE *fp, const Tables *t, const ssCompareEntry *e, long mcRuns)
{
	int wl = (int)strlen("quantity"), wu = 4;
	int wc[SS_COMPARE_MAX];
	for (int i = 0; i < t->n; ++i) wc[i] = (int)strlen(e[i].name);
	for (int r = 0; r < t->nrows; ++r) {
		const DRow *row = &t->rows[r];
		if ((int)strlen(row->label) > wl) wl = (int)strlen(row->label);
		if ((int)strlen(row->unit) > wu) wu = (int)strlen(row->unit);
		for (int i = 0; i < t->n; ++i)
			if ((int)strlen(row->cell[i]) > wc[i]) wc[i] = (int)strlen(row->cell[i]);
	}
	for (int section = 0; section < 2; ++section) {
		if (section == 1) {
			if (mcRuns <= 0) break;
			fprintf(fp, "\nMonte Carlo, %ld runs per scenario:\n", mcRuns);
		}
		fprintf(fp, "%-*s  %-*s", wl, "quantity", wu, "unit");
		for (int i = 0; i < t->n; ++i) fprintf(fp, "  %*s", wc[i], e[i].name);
		fputc('\n', fp);
		int total = wl + 2 + wu;
		for (int i = 0; i < t->n; ++i) total += 2 + wc[i];
		for (int k = 0; k < total; ++k) fputc('-', fp);
		fputc('\n', fp);
		for (int r = 0; r < t->nrows; ++r) {
			const DRow *row = &t->rows[r];
			if (row->section != section) continue;
			fprintf(fp, "%-*s  %-*s", wl, row->label, wu, row->unit);
			for (int i = 0; i < t->n; ++i) fprintf(fp, "  %*s", wc[i], row->cell[i]);
			fputc('\n', fp);
		}
	}
}


/* ------------------------------------------------------------------- tables ---- */

int ssCompareTables_Write(const ssCompareEntry *e, int n, const ssCompareTablesSpec *opt, char warn[][512], int nwarn,
                          ssDiag *diag)
{
	Tables t;
	memset(&t, 0, sizeof t);
	int rc = -1;
	/* the union of body and requirement names, in order of appearance */
	char bodies[SS_MAX_BODIES * 2][64], reqs[SS_MAX_REQUIREMENTS * 2][64];
	int nb = 0, nr = 0;
	for (int i = 0; i < n; ++i) {
		for (int b = 0; b < e[i].s->bodyCount; ++b) {
			const char *bn = e[i].s->bodies[b].name ? e[i].s->bodies[b].name : "?";
			int k = 0;
			while (k < nb && strcmp(bodies[k], bn)) ++k;
			if (k == nb && nb < SS_MAX_BODIES * 2) ssStr_Format(bodies[nb++], 64, "%s", bn);
		}
		for (int r = 0; r < e[i].s->requirementCount; ++r) {
			const char *qn = e[i].s->requirements[r].name ? e[i].s->requirements[r].name : "?";
			int k = 0;
			while (k < nr && strcmp(reqs[k], qn)) ++k;
			if (k == nr && nr < SS_MAX_REQUIREMENTS * 2) ssStr_Format(reqs[nr++], 64, "%s", qn);
		}
	}
	/* a pair requirement shows its pair in the tables: "clearance_1 (core-booster_1)" */
	char reqShown[SS_MAX_REQUIREMENTS * 2][192];
	for (int q = 0; q < nr; ++q) {
		ssStr_Format(reqShown[q], sizeof reqShown[q], "%s", reqs[q]);
		for (int i = 0, found = 0; i < n && !found; ++i)
			for (int r = 0; r < e[i].s->requirementCount && !found; ++r) {
				const ssRequirement *rq = &e[i].s->requirements[r];
				if (!rq->name || strcmp(rq->name, reqs[q]) != 0) continue;
				found = 1;
				if (rq->pair >= 0 && rq->pair < e[i].s->clearancePairCount) {
					char pn[128];
					ssScenario_PairName(e[i].s, e[i].s->clearancePairs[rq->pair][0], e[i].s->clearancePairs[rq->pair][1], pn,
					                    sizeof pn);
					ssStr_Format(reqShown[q], sizeof reqShown[q], "%s (%s)", reqs[q], pn);
				}
			}
	}
	t.reqShown = reqShown;
	/* the union of the body pairs with their own clearance (three or more bodies) */
	char pairs[SS_MAX_PAIRS * 2][128];
	int np = 0;
	for (int i = 0; i < n; ++i)
		for (int k = 0; k < e[i].out.pairCount && k < e[i].s->clearancePairCount; ++k) {
			char pn[128];
			ssScenario_PairName(e[i].s, e[i].s->clearancePairs[k][0], e[i].s->clearancePairs[k][1], pn, sizeof pn);
			int j = 0;
			while (j < np && strcmp(pairs[j], pn)) ++j;
			if (j == np && np < SS_MAX_PAIRS * 2) ssStr_Format(pairs[np++], 128, "%s", pn);
		}
	t.n = n;
	for (int i = 0; i < n; ++i) fillNominal(&t, i, &e[i], bodies, nb, reqs, nr, pairs, np);
	for (int i = 0; i < n; ++i)
		if (e[i].mcDone) fillMc(&t, i, &e[i], bodies, nb, reqs, nr, pairs, np);
	if (writeCsv(opt->outDir, &t, diag) != 0) goto out;
	if (writeMd(opt->outDir, &t, e, opt, warn, nwarn, diag) != 0) goto out;
	if (opt->table) {
		if (nwarn > 0) {
			fprintf(opt->table, "warning: the vehicles differ (compare is meant for mechanisms on one vehicle):\n");
			for (int w = 0; w < nwarn; ++w) fprintf(opt->table, "  %s\n", warn[w]);
			fputc('\n', opt->table);
		}
		printTable(opt->table, &t, e, opt->mcRuns);
	}
	rc = 0;
out:
	freeTables(&t);
	return rc;
}
