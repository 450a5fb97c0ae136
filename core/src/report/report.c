#include "report/report.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "output/format.h"
#include "report/csvtable.h"
#include "report/jsonread.h"
#include "report/runstats.h"
#include "util/fsutil.h"
#include "util/strfmt.h"

static const double kDeg = 57.295779513082320876798; /* 180 / pi */

double ssReport_DisplayUnit(const char *unit, int preferCm, const char **label)
{
	if (!strcmp(unit, "rad/s")) {
		*label = "deg/s";
		return kDeg;
	}
	if (!strcmp(unit, "rad")) {
		*label = "deg";
		return kDeg;
	}
	if (!strcmp(unit, "m") && preferCm) {
		*label = "cm";
		return 100.0;
	}
	*label = unit;
	return 1.0;
}

/* A number for a table: %.6g, "-" when not finite. */
static const char *num(char *buf, size_t n, double v)
{
	if (!isfinite(v)) snprintf(buf, n, "-");
	else snprintf(buf, n, "%.6g", v == 0 ? 0.0 : v);
	return buf;
}

/* Markdown-safe text (| escaped). */
static void mdText(FILE *fp, const char *s)
{
	for (; s && *s; ++s) {
		if (*s == '|') fputs("\\|", fp);
		else if (*s == '\n') fputc(' ', fp);
		else fputc(*s, fp);
	}
}

static void writeFigures(FILE *fp, const ssFigureList *figs)
{
	fprintf(fp, "\n## Figures\n\n");
	int any = 0;
	for (int i = 0; figs && i < figs->count; ++i) {
		const ssFigure *f = &figs->items[i];
		if (!f->rendered) continue;
		fprintf(fp, "### ");
		mdText(fp, f->title);
		fprintf(fp, "\n\n![");
		mdText(fp, f->title);
		fprintf(fp, "](figures/%s.png)\n\n", f->name);
		any = 1;
	}
	if (!any && figs && figs->count == 0)
		fprintf(fp, "This result has no figures.\n");
	else if (!any)
		fprintf(fp, "No figures were rendered. The gnuplot scripts are in `figures/`; render them with "
		            "`sh figures/render.sh` or `stagesep plot` once gnuplot is installed.\n");
	else
		fprintf(fp, "The gnuplot scripts beside the images (`figures/*.gp`) re-render them: `sh figures/render.sh`.\n");
}

/* "What was run" from a summary.json (single run or campaign). */
static void writeProvenance(FILE *fp, struct fy_node *r)
{
	const char *name = ssJsonRead_String(r, "/scenario/name");
	const char *path = ssJsonRead_String(r, "/scenario/path");
	const char *hash = ssJsonRead_String(r, "/scenario/hash");
	const char *ver = ssJsonRead_String(r, "/stagesep_version");
	fprintf(fp, "## What was run\n\n");
	fprintf(fp, "- scenario: **%s** (`%s`)\n", name ? name : "?", path ? path : "?");
	if (hash) fprintf(fp, "- scenario SHA-256: `%s`\n", hash);
	if (ver) fprintf(fp, "- stagesep %s\n", ver);
	double v;
	if (ssJsonRead_Number(r, "/sample/index", &v)) {
		double seed = NAN;
		ssJsonRead_Number(r, "/sample/seed", &seed);
		fprintf(fp, "- Monte Carlo sample %.0f of seed %.0f\n", v, seed);
	}
	struct fy_node *pl = ssJsonRead_Node(r, "/plugins");
	int n = ssJsonRead_Count(pl);
	if (n > 0) {
		fprintf(fp, "\n| instance | plugin | version | file |\n|---|---|---|---|\n");
		for (int i = 0; i < n; ++i) {
			struct fy_node *p = ssJsonRead_Item(pl, i);
			const char *in = ssJsonRead_String(p, "/instance"), *pn = ssJsonRead_String(p, "/plugin");
			if (!pn) pn = ssJsonRead_String(p, "/name");
			const char *pv = ssJsonRead_String(p, "/version"), *pf = ssJsonRead_String(p, "/file");
			fprintf(fp, "| %s | %s | %s | `%s` |\n", in ? in : "-", pn ? pn : "?", pv ? pv : "?", pf ? pf : "?");
		}
	}
	fputc('\n', fp);
}

/* ------------------------------------------------------------------ single run ---- */

static void writeSingle(FILE *fp, const char *dir)
{
	char *sp = ssPathJoin(dir, "summary.json");
	struct fy_document *doc = sp ? ssJsonRead_File(sp) : NULL;
	free(sp);
	struct fy_node *r = ssJsonRead_Root(doc);
	const char *name = ssJsonRead_String(r, "/scenario/name");
	fprintf(fp, "# stagesep report: %s\n\nA single run (result folder `%s`).\n\n", name ? name : "run", dir);
	if (!doc) {
		fprintf(fp, "summary.json is missing or unreadable: only the figures are shown.\n");
		return;
	}
	writeProvenance(fp, r);
	const char *integ = ssJsonRead_String(r, "/integrator/name");
	double steps = NAN, rej = NAN, ev = NAN, tf = NAN;
	ssJsonRead_Number(r, "/integrator/steps", &steps);
	ssJsonRead_Number(r, "/integrator/rejected", &rej);
	ssJsonRead_Number(r, "/integrator/evaluations", &ev);
	ssJsonRead_Number(r, "/t_final", &tf);
	char b1[64], b2[64], b3[64], b4[64];
	fprintf(fp, "- integrator: %s, %s steps (%s rejected), %s evaluations\n", integ ? integ : "?",
	        num(b1, sizeof b1, steps), num(b2, sizeof b2, rej), num(b3, sizeof b3, ev));
	const char *status = ssJsonRead_String(r, "/status"), *msg = ssJsonRead_String(r, "/message");
	fprintf(fp, "- status: **%s**%s%s, final time %s s\n\n", status ? status : "?", msg && *msg ? ": " : "",
	        msg && *msg ? msg : "", num(b1, sizeof b1, tf));

	fprintf(fp, "## Results\n\n| quantity | value | unit |\n|---|---|---|\n");
	double v = NAN;
	ssJsonRead_Number(r, "/relative/separation_time", &v);
	fprintf(fp, "| separation time (mechanism forces end) | %s | s |\n", num(b1, sizeof b1, v >= 0 ? v : NAN));
	ssJsonRead_Number(r, "/relative/final_distance", &v);
	fprintf(fp, "| relative distance at the end | %s | m |\n", num(b1, sizeof b1, v));
	ssJsonRead_Number(r, "/relative/final_speed", &v);
	fprintf(fp, "| relative speed at the end | %s | m/s |\n", num(b1, sizeof b1, v));
	ssJsonRead_Number(r, "/relative/final_axial_velocity", &v);
	fprintf(fp, "| relative axial velocity at the end | %s | m/s |\n", num(b1, sizeof b1, v));
	struct fy_node *ext = ssJsonRead_Node(r, "/extremes");
	void *it = NULL;
	struct fy_node *bv = NULL;
	const char *body;
	while ((body = ssJsonRead_NextKey(ext, &it, &bv)) != NULL) {
		double a = NAN, t = NAN;
		ssJsonRead_Number(bv, "/max_tipoff", &a);
		ssJsonRead_Number(bv, "/t_max_tipoff", &t);
		fprintf(fp, "| maximum tip-off rate, %s (at t = %s s) | %s | deg/s |\n", body, num(b2, sizeof b2, t),
		        num(b1, sizeof b1, a * kDeg));
		a = NAN;
		t = NAN;
		ssJsonRead_Number(bv, "/max_coning", &a);
		ssJsonRead_Number(bv, "/t_max_coning", &t);
		const char *applicable = ssJsonRead_String(bv, "/coning_applicable");
		if (applicable && !strcmp(applicable, "false"))
			fprintf(fp, "| maximum coning angle, %s | not applicable: does not spin | |\n", body);
		else
			fprintf(fp, "| maximum coning angle, %s (at t = %s s) | %s | deg |\n", body, num(b2, sizeof b2, t),
			        num(b1, sizeof b1, a * kDeg));
	}
	if (ssJsonRead_IsObject(r, "/clearance")) {
		double t = NAN;
		ssJsonRead_Number(r, "/clearance/min", &v);
		ssJsonRead_Number(r, "/clearance/t_min", &t);
		const char *pa = ssJsonRead_String(r, "/clearance/part_a"), *pb = ssJsonRead_String(r, "/clearance/part_b");
		fprintf(fp, "| minimum clearance (at t = %s s, %s / %s) | %s | cm |\n", num(b2, sizeof b2, t),
		        pa ? pa : "?", pb ? pb : "?", num(b1, sizeof b1, v * 100.0));
		/* three or more bodies: each pair's own minimum (issue 15) */
		struct fy_node *pairs = ssJsonRead_Node(r, "/clearance/pairs");
		for (int k = 0; k < ssJsonRead_Count(pairs); ++k) {
			struct fy_node *q = ssJsonRead_Item(pairs, k);
			double pv = NAN, pt = NAN;
			ssJsonRead_Number(q, "/min", &pv);
			ssJsonRead_Number(q, "/t_min", &pt);
			const char *pn = ssJsonRead_String(q, "/pair");
			fprintf(fp, "| minimum clearance of %s (at t = %s s) | %s | cm |\n", pn ? pn : "?", num(b2, sizeof b2, pt),
			        num(b1, sizeof b1, pv * 100.0));
		}
	} else {
		fprintf(fp, "| minimum clearance | no geometry | |\n");
	}
	if (ssJsonRead_IsObject(r, "/contact")) {
		double t = NAN, vn = NAN, en = NAN;
		ssJsonRead_Number(r, "/contact/time", &t);
		ssJsonRead_Number(r, "/contact/normal_velocity", &vn);
		ssJsonRead_Number(r, "/contact/energy", &en);
		fprintf(fp, "| **first contact** at | %s | s |\n| closing speed at contact | %s | m/s |\n"
		            "| contact energy | %s | J |\n",
		        num(b1, sizeof b1, t), num(b2, sizeof b2, vn), num(b3, sizeof b3, en));
	} else {
		fprintf(fp, "| first contact | none | |\n");
	}

	/* final state, 12 degrees of freedom (Table 3 quantities) */
	struct fy_node *fin = ssJsonRead_Node(r, "/final");
	if (fin) {
		static const char *keys[12] = {"x", "y", "z", "phi_unwrapped", "theta", "psi_unwrapped", "u", "v", "w", "p", "q", "r"};
		static const char *units[12] = {"m", "m", "m", "deg", "deg", "deg", "m/s", "m/s", "m/s", "deg/s", "deg/s", "deg/s"};
		fprintf(fp, "\n## Final state (12 degrees of freedom)\n\nPosition in E, 3-2-1 Euler angles, velocity and rate in B.\n\n| quantity |");
		it = NULL;
		int nb = 0;
		while ((body = ssJsonRead_NextKey(fin, &it, &bv)) != NULL) {
			fprintf(fp, " %s |", body);
			++nb;
		}
		fprintf(fp, "\n|---|");
		for (int b = 0; b < nb; ++b) fprintf(fp, "---|");
		fputc('\n', fp);
		/* values zero to round-off print as 0: below SS_FORMAT_ZERO_REL of the scale of their
		 * kind (the largest position, angle, velocity or rate of any body; angles at least
		 * a turn), as stdout does; "y = -1.4e-18 m" next to 5.4 m is no motion */
		double scale[4] = {0, 2 * 3.14159265358979323846, 0, 0};
		for (int k = 0; k < 12; ++k) {
			it = NULL;
			while ((body = ssJsonRead_NextKey(fin, &it, &bv)) != NULL) {
				char p[32];
				snprintf(p, sizeof p, "/%s", keys[k]);
				v = NAN;
				if (ssJsonRead_Number(bv, p, &v) && isfinite(v)) scale[k / 3] = fmax(scale[k / 3], fabs(v));
			}
		}
		for (int k = 0; k < 12; ++k) {
			fprintf(fp, "| %s (%s) |", keys[k], units[k]);
			it = NULL;
			while ((body = ssJsonRead_NextKey(fin, &it, &bv)) != NULL) {
				char p[32];
				snprintf(p, sizeof p, "/%s", keys[k]);
				v = NAN;
				if (!ssJsonRead_Number(bv, p, &v) && (k == 3 || k == 5)) /* an older summary.json */
					ssJsonRead_Number(bv, k == 3 ? "/phi" : "/psi", &v);
				if (isfinite(v) && fabs(v) <= SS_FORMAT_ZERO_REL * scale[k / 3]) v = 0;
				fprintf(fp, " %s |", num(b1, sizeof b1, k >= 3 && k < 6 ? v * kDeg : (k >= 9 ? v * kDeg : v)));
			}
			fputc('\n', fp);
		}
	}

	struct fy_node *reqs = ssJsonRead_Node(r, "/requirements");
	int nr = ssJsonRead_Count(reqs);
	fprintf(fp, "\n## Requirements\n\n");
	if (nr == 0) fprintf(fp, "The scenario states no requirements.\n");
	else fprintf(fp, "| requirement | kind | limit | value | margin (negative: failing) | unit | verdict |\n"
	                 "|---|---|---|---|---|---|---|\n");
	for (int i = 0; i < nr; ++i) {
		struct fy_node *q = ssJsonRead_Item(reqs, i);
		const char *qn = ssJsonRead_String(q, "/name"), *qk = ssJsonRead_String(q, "/kind"),
		           *qp = ssJsonRead_String(q, "/pair");
		const char *pass = ssJsonRead_String(q, "/pass"), *appl = ssJsonRead_String(q, "/applicable");
		/* in the unit the scenario wrote the limit in (SI for an older summary.json) */
		const char *unit = ssJsonRead_String(q, "/in_unit/unit");
		double lim = NAN, val = NAN, mar = NAN;
		ssJsonRead_Number(q, unit ? "/in_unit/limit" : "/limit", &lim);
		ssJsonRead_Number(q, unit ? "/in_unit/value" : "/value", &val);
		ssJsonRead_Number(q, unit ? "/in_unit/margin" : "/margin", &mar);
		int na = appl && !strcmp(appl, "false");
		/* a requirement on one body pair names it: "min_clearance core-booster_1" */
		fprintf(fp, "| %s | %s%s%s | %s | %s | %s | %s | %s |\n", qn ? qn : "?", qk ? qk : "?", qp ? " " : "", qp ? qp : "",
		        num(b1, sizeof b1, lim),
		        na ? "not applicable" : num(b2, sizeof b2, val), num(b3, sizeof b3, mar), unit ? unit : "SI",
		        na ? "met (not applicable: no spin)" : pass && !strcmp(pass, "true") ? "met" : "**NOT MET**");
	}
	(void)b4;
	ssJsonRead_Free(doc);
}

/* ----------------------------------------------------------------- Monte Carlo ---- */

/* A Table 3 row: mean -+ 3 sigma as the paper gives them. magnitude: the quantity is >= 0
 * (a maximum tip-off rate or coning angle), so a mean - 3 sigma below 0 is marked as no bound
 * (the percentiles below the table give what the runs show). */
static void statsRow(FILE *fp, const char *label, const char *unit, const ssCsvTable *t, int col, int preferCm,
                     int magnitude)
{
	ssMoments m;
	ssRunStats_Column(t, col, &m);
	if (m.n == 0) return;
	const char *lab;
	double s = ssReport_DisplayUnit(unit, preferCm, &lab);
	double sd = ssMoments_Sd(&m);
	char a[64], b[32], c[32], d[32], e[32], f[32];
	num(a, sizeof a, (m.mean - 3 * sd) * s);
	if (magnitude && m.mean - 3 * sd < 0) {
		size_t n = strlen(a);
		ssStr_Format(a + n, sizeof a - n, " (< 0: no bound)");
	}
	fprintf(fp, "| %s (%s) | %s | %s | %s | %s | %s (run %ld) | %s (run %ld) |\n", label, lab, a,
	        num(b, sizeof b, m.mean * s), num(c, sizeof c, (m.mean + 3 * sd) * s), num(d, sizeof d, sd * s),
	        num(e, sizeof e, m.min * s), m.minIndex, num(f, sizeof f, m.max * s), m.maxIndex);
}

static const char kStatsHead[] =
	"| quantity | mean - 3 sigma | mean | mean + 3 sigma | sigma | min | max |\n|---|---|---|---|---|---|---|\n";

/* Percentile p (percent) of the sorted values v[0..n), linear between order statistics
 * ("type 7", as summary.json's). */
static double pctSorted(const double *v, long n, double p)
{
	if (n <= 0) return NAN;
	double h = (double)(n - 1) * p / 100.0;
	long lo = (long)floor(h);
	if (lo >= n - 1) return v[n - 1];
	return v[lo] + (h - (double)lo) * (v[lo + 1] - v[lo]);
}

static int cmpDouble(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? -1 : x > y;
}

/* A bounded or skewed outcome (tip-off rate, coning, clearance, ...): the 0.135 % and
 * 99.865 % percentiles (the coverage of mean +- 3 sigma without assuming a normal law),
 * the median, min and max, then mean and sigma. */
static void pctRow(FILE *fp, const char *label, const char *unit, const ssCsvTable *t, int col, int preferCm)
{
	if (col < 0) return;
	double *v = malloc((size_t)(t->rows + 1) * sizeof *v);
	if (!v) return;
	long n = 0;
	for (int r = 0; r < t->rows; ++r) {
		double x = ssCsv_At(t, r, col);
		if (isfinite(x) && ssRunStats_RowOk(t, r)) v[n++] = x;
	}
	if (n == 0) {
		free(v);
		return;
	}
	qsort(v, (size_t)n, sizeof *v, cmpDouble);
	ssMoments m;
	ssRunStats_Column(t, col, &m);
	const char *lab;
	double s = ssReport_DisplayUnit(unit, preferCm, &lab);
	char a[32], b[32], c[32], d[32], e[32], f[32], g[32];
	fprintf(fp, "| %s (%s) | %s (run %ld) | %s | %s | %s | %s (run %ld) | %s | %s |\n", label, lab,
	        num(a, sizeof a, v[0] * s), m.minIndex, num(b, sizeof b, pctSorted(v, n, 0.135) * s),
	        num(c, sizeof c, pctSorted(v, n, 50) * s), num(d, sizeof d, pctSorted(v, n, 99.865) * s),
	        num(e, sizeof e, v[n - 1] * s), m.maxIndex, num(f, sizeof f, m.mean * s), num(g, sizeof g, ssMoments_Sd(&m) * s));
	free(v);
}

static const char kPctHead[] =
	"| quantity | min | 0.135 % | median | 99.865 % | max | mean | sigma |\n|---|---|---|---|---|---|---|---|\n";

/* From summary.json: each requirement's worst run (margin in the limit's unit, negative =
 * failing) and the runs that violated a requirement, each replayable with run --sample. */
static void writeMarginsAndFailingRuns(FILE *fp, struct fy_node *r)
{
	struct fy_node *reqs = ssJsonRead_Node(r, "/requirements");
	int nr = ssJsonRead_Count(reqs);
	char a[32], b[32], c[32];
	if (nr > 0)
		fprintf(fp, "\n### Margins\n\nThe worst run of each requirement: value and margin (value - limit for a minimum, "
		            "limit - value for a maximum; negative = failing) in the unit of the limit.\n\n"
		            "| requirement | limit | worst value | worst margin | unit | worst run |\n|---|---|---|---|---|---|\n");
	for (int i = 0; i < nr; ++i) {
		struct fy_node *q = ssJsonRead_Item(reqs, i);
		const char *name = ssJsonRead_String(q, "/name"), *unit = ssJsonRead_String(q, "/in_unit/unit");
		double lim = NAN, wv = NAN, wm = NAN, run = NAN;
		ssJsonRead_Number(q, "/in_unit/limit", &lim);
		ssJsonRead_Number(q, "/in_unit/worst_value", &wv);
		ssJsonRead_Number(q, "/in_unit/worst_margin", &wm);
		ssJsonRead_Number(q, "/worst_run", &run);
		char rb[32];
		if (isfinite(run)) snprintf(rb, sizeof rb, "%.0f", run);
		else snprintf(rb, sizeof rb, "-");
		/* a pair requirement names its pair: "clearance_1 (core-booster_1)" */
		const char *pair = ssJsonRead_String(q, "/pair");
		fprintf(fp, "| %s%s%s%s | %s | %s | %s%s%s | %s | %s |\n", name ? name : "?", pair ? " (" : "", pair ? pair : "",
		        pair ? ")" : "", num(a, sizeof a, lim),
		        num(b, sizeof b, wv), isfinite(wm) && wm < 0 ? "**" : "", num(c, sizeof c, wm),
		        isfinite(wm) && wm < 0 ? "**" : "", unit ? unit : "SI", rb);
	}
	struct fy_node *fr = ssJsonRead_Node(r, "/failing_runs");
	int nf = ssJsonRead_Count(fr);
	double total = NAN;
	ssJsonRead_Number(r, "/failing_runs_total", &total);
	if (nf == 0) return;
	const char *path = ssJsonRead_String(r, "/scenario/path");
	double seed = NAN, runs = NAN;
	ssJsonRead_Number(r, "/campaign/seed", &seed);
	ssJsonRead_Number(r, "/campaign/runs", &runs);
	/* the campaign's sampling is named: mc --sampling may have overridden the scenario's */
	const char *sampling = ssJsonRead_String(r, "/campaign/sampling");
	fprintf(fp, "\n### Failing runs\n\n%.0f requirement violation(s)%s. Replay one with `stagesep run %s --sample I "
	            "--seed %.0f --runs %.0f%s%s`.\n\n| run | requirement | value | margin | unit |\n|---|---|---|---|---|\n",
	        total, isfinite(total) && total > nf ? " (the first ones listed)" : "", path ? path : "SCENARIO", seed, runs,
	        sampling ? " --sampling " : "", sampling ? sampling : "");
	for (int i = 0; i < nf; ++i) {
		struct fy_node *f = ssJsonRead_Item(fr, i);
		double idx = NAN, v = NAN, m = NAN;
		ssJsonRead_Number(f, "/index", &idx);
		ssJsonRead_Number(f, "/value_in_unit", &v);
		ssJsonRead_Number(f, "/margin_in_unit", &m);
		const char *rq = ssJsonRead_String(f, "/requirement"), *unit = ssJsonRead_String(f, "/unit");
		const char *pair = NULL;
		for (int k = 0; rq && k < nr && !pair; ++k) {
			const char *qn = ssJsonRead_String(ssJsonRead_Item(reqs, k), "/name");
			if (qn && !strcmp(qn, rq)) pair = ssJsonRead_String(ssJsonRead_Item(reqs, k), "/pair");
		}
		fprintf(fp, "| %.0f | %s%s%s%s | %s | %s | %s |\n", idx, rq ? rq : "?", pair ? " (" : "", pair ? pair : "",
		        pair ? ")" : "", num(a, sizeof a, v), num(b, sizeof b, m),
		        unit ? unit : "SI");
	}
}

/* The sampled parameters from summary.json in the units the scenario wrote them in; a draw
 * shared by several copies (`shared: true`) appears once. Returns 0 when summary.json has
 * no units (an older file). */
static int writeSampledInUnits(FILE *fp, struct fy_node *sampled)
{
	void *it = NULL;
	struct fy_node *v = NULL;
	const char *key;
	int any = 0;
	while ((key = ssJsonRead_NextKey(sampled, &it, &v)) != NULL) any |= ssJsonRead_IsObject(v, "/in_unit");
	if (!any) return 0;
	fprintf(fp, "\n## Sampled parameters\n\nIn the units of the scenario; a draw shared by several copies is listed "
	            "once.\n\n| parameter | unit | nominal | mean | sigma | 0.135 %% | 99.865 %% | min | max |\n"
	            "|---|---|---|---|---|---|---|---|---|\n");
	it = NULL;
	while ((key = ssJsonRead_NextKey(sampled, &it, &v)) != NULL) {
		if (ssJsonRead_String(v, "/same_draw_as")) continue;
		int copies = 1; /* the copies repeating this draw */
		void *it2 = NULL;
		struct fy_node *w = NULL;
		const char *k2;
		while ((k2 = ssJsonRead_NextKey(sampled, &it2, &w)) != NULL) {
			const char *same = ssJsonRead_String(w, "/same_draw_as");
			copies += same && !strcmp(same, key);
		}
		static const char *const f[7] = {"/in_unit/nominal", "/in_unit/mean", "/in_unit/sd", "/in_unit/p0.135",
		                                 "/in_unit/p99.865", "/in_unit/min", "/in_unit/max"};
		const char *unit = ssJsonRead_String(v, "/in_unit/unit");
		fprintf(fp, "| `%s`", key);
		if (copies > 1) fprintf(fp, " (one draw for %d copies)", copies);
		fprintf(fp, " | %s |", unit && *unit ? unit : "1");
		for (int i = 0; i < 7; ++i) {
			double x = NAN;
			char b[32];
			ssJsonRead_Number(v, f[i], &x);
			fprintf(fp, " %s |", num(b, sizeof b, x));
		}
		fputc('\n', fp);
	}
	return 1;
}

static void writeMc(FILE *fp, const char *dir)
{
	char *sp = ssPathJoin(dir, "summary.json");
	struct fy_document *doc = sp ? ssJsonRead_File(sp) : NULL;
	free(sp);
	struct fy_node *r = ssJsonRead_Root(doc);
	const char *name = ssJsonRead_String(r, "/scenario/name");
	char note[160];
	ssReport_CampaignNote(dir, note, sizeof note);
	if (name) fprintf(fp, "# stagesep report: Monte Carlo campaign of %s (%s)\n\nResult folder `%s`.\n\n", name, note, dir);
	else fprintf(fp, "# stagesep report: Monte Carlo campaign (%s)\n\nResult folder `%s`.\n\n", note, dir);
	if (!doc)
		fprintf(fp, "The campaign stopped before it wrote summary.json: what follows is computed from the %s in "
		            "runs.csv.\n\n", note);
	if (doc) writeProvenance(fp, r);
	double seed = NAN, nr = NAN;
	if (ssJsonRead_Number(r, "/seed", &seed) || ssJsonRead_Number(r, "/campaign/seed", &seed))
		fprintf(fp, "- seed: %.0f\n", seed);
	const char *sampling = ssJsonRead_String(r, "/sampling");
	if (!sampling) sampling = ssJsonRead_String(r, "/campaign/sampling");
	if (sampling) fprintf(fp, "- sampling: %s\n", sampling);
	if (ssJsonRead_Number(r, "/runs", &nr) || ssJsonRead_Number(r, "/campaign/runs", &nr))
		fprintf(fp, "- runs requested: %.0f\n", nr);

	ssCsvTable t;
	char why[512];
	char *rp = ssPathJoin(dir, "runs.csv");
	int have = rp && ssCsv_Read(rp, &t, why, sizeof why) == 0;
	free(rp);
	if (!have) {
		fprintf(fp, "\nruns.csv is missing or unreadable: no statistics.\n");
		ssJsonRead_Free(doc);
		return;
	}
	ssFailureStats fs;
	ssRunStats_Failures(&t, -1, &fs);
	fprintf(fp, "- runs in runs.csv: %ld, of which %ld failed to run (integrator or plugin failure)\n\n", fs.runs,
	        fs.failedRuns);

	/* Table 3: per body, the 12 degrees of freedom at the end, then the separation measures */
	/* roll and yaw unwrapped, as in the paper's Table 3 and summary.json (a mean of angles
	 * wrapped to (-180, 180] means nothing for a spinning stage) */
	static const char *dof[12] = {"x", "y", "z", "phi_unwrapped", "theta", "psi_unwrapped", "u", "v", "w", "p", "q", "r"};
	static const char *dofUnit[12] = {"m", "m", "m", "rad", "rad", "rad", "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s"};
	fprintf(fp, "## Statistics (Table 3 style)\n\nOver the %ld successful runs; final states at the end of each run "
	            "(position in E, 3-2-1 Euler angles, velocity and rate in B).\n",
	        fs.runs - fs.failedRuns);
	/* bodies: columns "<b>.max_tipoff[rad/s]" */
	for (int c = 0; c < t.cols; ++c) {
		const char *suffix = ".max_tipoff[rad/s]";
		size_t l = strlen(t.names[c]), lf = strlen(suffix);
		if (l <= lf || strcmp(t.names[c] + l - lf, suffix) != 0) continue;
		char body[96];
		snprintf(body, sizeof body, "%.*s", (int)(l - lf), t.names[c]);
		fprintf(fp, "\n### %s\n\n%s", body, kStatsHead);
		for (int k = 0; k < 12; ++k) {
			char col[160];
			snprintf(col, sizeof col, "%s.%s[%s]", body, dof[k], dofUnit[k]);
			int ci = ssCsv_Find(&t, col);
			if (ci >= 0) statsRow(fp, dof[k], dofUnit[k], &t, ci, 0, 0);
		}
		char col[160];
		snprintf(col, sizeof col, "%s.max_tipoff[rad/s]", body);
		statsRow(fp, "maximum tip-off rate", "rad/s", &t, ssCsv_Find(&t, col), 0, 1);
		snprintf(col, sizeof col, "%s.max_coning[rad]", body);
		int ci = ssCsv_Find(&t, col);
		if (ci >= 0) statsRow(fp, "maximum coning angle", "rad", &t, ci, 0, 1);
		/* the same two without assuming a normal law: they are bounded below by 0 and skewed */
		fprintf(fp, "\nPercentiles of %s's separation measures (bounded and skewed: mean +- 3 sigma above is "
		            "the paper's Table 3 convention, these are what the runs show):\n\n%s",
		        body, kPctHead);
		snprintf(col, sizeof col, "%s.max_tipoff[rad/s]", body);
		pctRow(fp, "maximum tip-off rate", "rad/s", &t, ssCsv_Find(&t, col), 0);
		snprintf(col, sizeof col, "%s.max_coning[rad]", body);
		pctRow(fp, "maximum coning angle", "rad", &t, ssCsv_Find(&t, col), 0);
	}
	fprintf(fp, "\n### Relative motion and clearance\n\nBounded or skewed outcomes: percentiles, min and max (no "
	            "mean +- 3 sigma, which would reach impossible values such as a clearance above the geometric "
	            "maximum).\n\n%s", kPctHead);
	static const char *relCols[][3] = {{"rel.final_distance[m]", "relative distance at the end", "m"},
	                                   {"rel.final_speed[m/s]", "relative speed at the end", "m/s"},
	                                   {"rel.final_axial_velocity[m/s]", "relative axial velocity at the end", "m/s"},
	                                   {"separation_time[s]", "separation time", "s"},
	                                   {"min_clearance[m]", "minimum clearance", "m"},
	                                   {"t_min_clearance[s]", "time of the minimum clearance", "s"},
	                                   {"t_contact[s]", "time of first contact (runs with contact)", "s"}};
	for (size_t k = 0; k < sizeof relCols / sizeof relCols[0]; ++k) {
		int ci = ssCsv_Find(&t, relCols[k][0]);
		if (ci >= 0) pctRow(fp, relCols[k][1], relCols[k][2], &t, ci, !strcmp(relCols[k][0], "min_clearance[m]"));
	}
	/* three or more bodies: each pair's minimum (min_clearance.<a>-<b>[m], issue 15) */
	for (int ci = 0; ci < t.cols; ++ci) {
		if (strncmp(t.names[ci], "min_clearance.", 14) != 0) continue;
		char label[200];
		snprintf(label, sizeof label, "minimum clearance of %.*s", (int)strcspn(t.names[ci] + 14, "["), t.names[ci] + 14);
		pctRow(fp, label, "m", &t, ci, 1);
	}

	/* probabilities */
	char a[32], b[32], c[32];
	fprintf(fp, "\n## Requirements and failure probability\n\n"
	            "A run fails when it did not finish or violated a requirement. Intervals are two-sided 95 %% "
	            "Clopper-Pearson.\n\n| criterion | failures / runs | probability | 95 %% interval | verdict |\n"
	            "|---|---|---|---|---|\n");
	int contactCol = ssCsv_Find(&t, "contact[1]");
	if (contactCol >= 0) {
		long k = 0, n = 0;
		for (int row = 0; row < t.rows; ++row) {
			if (!ssRunStats_RowOk(&t, row)) continue;
			++n;
			if (ssCsv_At(&t, row, contactCol) > 0.5) ++k;
		}
		double lo = NAN, hi = NAN;
		if (n > 0) ssMc_ClopperPearson(k, n, 0.95, &lo, &hi);
		fprintf(fp, "| collision (any contact) | %ld / %ld | %s | [%s, %s] | %s |\n", k, n,
		        num(a, sizeof a, n ? (double)k / (double)n : NAN), num(b, sizeof b, lo), num(c, sizeof c, hi),
		        k == 0 ? "none seen" : "**contact seen**");
	}
	for (int col = 0; col < t.cols; ++col) {
		if (strncmp(t.names[col], "req.", 4) != 0) continue;
		ssFailureStats q;
		ssRunStats_Failures(&t, col, &q);
		fprintf(fp, "| requirement %s | %ld / %ld | %s | [%s, %s] | %s |\n", t.names[col] + 4, q.failures, q.runs,
		        num(a, sizeof a, q.p), num(b, sizeof b, q.lo), num(c, sizeof c, q.hi),
		        q.failures == 0 ? "met in every run" : "**NOT MET**");
	}
	fprintf(fp, "| any failure | %ld / %ld | %s | [%s, %s] | %s |\n", fs.failures, fs.runs, num(a, sizeof a, fs.p),
	        num(b, sizeof b, fs.lo), num(c, sizeof c, fs.hi), fs.failures == 0 ? "clean" : "**failures**");
	if (fs.failures == 0 && fs.runs > 0)
		fprintf(fp, "\nNo failure in %ld runs: the failure probability is below %s at 95 %% confidence (one-sided).\n",
		        fs.runs, num(a, sizeof a, ssMc_ZeroFailureBound(fs.runs, 0.95)));
	writeMarginsAndFailingRuns(fp, r);

	/* sampled parameters: the columns between status and the first outcome column */
	int first = ssCsv_Find(&t, "status") + 1, last = t.cols;
	for (int col = first; col < t.cols; ++col) {
		const char *s = t.names[col];
		size_t l = strlen(s);
		if (l > 5 && strcmp(s + l - 5, ".x[m]") == 0) {
			last = col;
			break;
		}
	}
	struct fy_node *sampled = ssJsonRead_Node(r, "/sampled");
	if (first > 0 && last > first && sampled && writeSampledInUnits(fp, sampled)) {
		/* written from summary.json, in the scenario's units */
	} else if (first > 0 && last > first) {
		fprintf(fp, "\n## Sampled parameters\n\n| parameter (SI) | mean | sigma | min | max |\n|---|---|---|---|---|\n");
		for (int col = first; col < last; ++col) {
			ssMoments m;
			ssMoments_Init(&m);
			for (int row = 0; row < t.rows; ++row) ssMoments_Add(&m, ssCsv_At(&t, row, col), row);
			char d[32];
			fprintf(fp, "| `%s` | %s | %s | %s | %s |\n", t.names[col], num(a, sizeof a, m.mean),
			        num(b, sizeof b, ssMoments_Sd(&m)), num(c, sizeof c, m.min), num(d, sizeof d, m.max));
		}
	}
	ssCsv_Free(&t);
	ssJsonRead_Free(doc);
}

/* -------------------------------------------------------------------- compare ---- */

static void writeCompare(FILE *fp, const char *dir)
{
	char *mp = ssPathJoin(dir, "compare.md");
	size_t sz = 0;
	char *md = mp ? ssReadFile(mp, &sz) : NULL;
	free(mp);
	if (md) {
		fputs(md, fp);
		free(md);
	} else {
		fprintf(fp, "# stagesep report: comparison\n\ncompare.md is missing: see compare.csv.\n");
	}
	fprintf(fp, "\nEach scenario's own run folder (history.csv, summary.json) is a subfolder; `stagesep plot` on it "
	            "gives its single-run figures and report.\n");
}

int ssReport_Write(const char *dir, ssResultKind kind, const ssFigureList *figs, ssDiag *diag)
{
	char *p = ssPathJoin(dir, "report.md");
	if (!p) return -1;
	ssAtomicFile af;
	FILE *fp = ssAtomic_Open(&af, p);
	if (!fp) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s: cannot write: %s", p, strerror(errno));
		free(p);
		return -1;
	}
	switch (kind) {
	case SS_RESULT_SINGLE: writeSingle(fp, dir); break;
	case SS_RESULT_MC: writeMc(fp, dir); break;
	case SS_RESULT_COMPARE: writeCompare(fp, dir); break;
	case SS_RESULT_RARE: ssReport_WriteRare(fp, dir); break;
	default: fprintf(fp, "# stagesep report\n\nNot a result folder.\n");
	}
	writeFigures(fp, figs);
	if (kind == SS_RESULT_RARE) /* rare.md states its units (the requirement's) */
		fprintf(fp, "\n---\nUnits: samples.csv and rare.json's *_si fields are SI; the tables show the margin in "
		            "the unit the requirement's limit is written in.\n");
	else
		fprintf(fp, "\n---\nUnits: the CSV and JSON files are SI (rad, rad/s, m); this report shows angles in deg, "
		            "rates in deg/s and clearance in cm.\n");
	int rc = ssAtomic_Commit(&af);
	if (rc != 0) ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s: cannot write: %s", p, strerror(errno));
	free(p);
	return rc;
}

int ssReport_Make(const char *dir, const ssPlotOptions *opt, ssFigureList *figsOut, ssDiag *diag)
{
	ssPlotOptions def = ssDefaultPlotOptions();
	if (!opt) opt = &def;
	ssResultKind kind = ssResult_Detect(dir);
	if (kind == SS_RESULT_UNKNOWN) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL,
		           "%s: not a result folder (no history.csv, runs.csv, envelope.csv, compare.csv or rare.json)", dir);
		return SS_REPORT_NOT_RESULT;
	}
	ssFigureList local = {0};
	ssFigureList *figs = figsOut ? figsOut : &local;
	int status = SS_REPORT_OK;
	if (ssPlot_WriteScripts(dir, kind, opt, figs, diag) < 0) status = SS_REPORT_FAILED;
	if (opt->render && figs->count > 0) {
		int r = ssPlot_Render(dir, opt, figs, diag);
		if (r < 0) status = status ? status : SS_REPORT_NO_GNUPLOT;
		else if (r < figs->count) status = SS_REPORT_FAILED;
	}
	if (ssReport_Write(dir, kind, figs, diag) != 0) status = SS_REPORT_FAILED;
	if (!figsOut) ssFigureList_Free(&local);
	return status;
}
