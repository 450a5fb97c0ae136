#include "report/plot.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "report/csvtable.h"
#include "report/jsonread.h"
#include "report/spawn.h"
#include "util/fsutil.h"

static const double kPi = 3.14159265358979323846;

/* snprintf that truncates silently (every buffer here is ample; a truncated label is harmless). */
static void sfmt(char *buf, size_t n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void sfmt(char *buf, size_t n, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(buf, n, fmt, ap);
	va_end(ap);
}

/* ---------------------------------------------------------------- folder kinds ---- */

static int fileExists(const char *dir, const char *name)
{
	char *p = ssPathJoin(dir, name);
	struct stat st;
	int ok = p && stat(p, &st) == 0 && S_ISREG(st.st_mode);
	free(p);
	return ok;
}

ssResultKind ssResult_Detect(const char *dir)
{
	if (fileExists(dir, "compare.csv")) return SS_RESULT_COMPARE;
	if (fileExists(dir, "runs.csv") || fileExists(dir, "envelope.csv")) return SS_RESULT_MC;
	if (fileExists(dir, "history.csv")) return SS_RESULT_SINGLE;
	return SS_RESULT_UNKNOWN;
}

const char *ssResult_KindName(ssResultKind k)
{
	switch (k) {
	case SS_RESULT_SINGLE: return "single run";
	case SS_RESULT_MC: return "Monte Carlo campaign";
	case SS_RESULT_COMPARE: return "comparison";
	default: return "unknown";
	}
}

ssPlotOptions ssDefaultPlotOptions(void)
{
	ssPlotOptions o;
	memset(&o, 0, sizeof o);
	o.timeout = 60.0;
	o.svg = 1;
	o.render = 1;
	o.width = 1000;
	o.height = 700;
	return o;
}

void ssFigureList_Free(ssFigureList *l)
{
	if (!l) return;
	free(l->items);
	memset(l, 0, sizeof *l);
}

static ssFigure *figAdd(ssFigureList *l, const char *name, const char *title)
{
	if (l->count == l->capacity) {
		int cap = l->capacity ? 2 * l->capacity : 16;
		ssFigure *n = realloc(l->items, (size_t)cap * sizeof *n);
		if (!n) return NULL;
		l->items = n;
		l->capacity = cap;
	}
	ssFigure *f = &l->items[l->count++];
	memset(f, 0, sizeof *f);
	sfmt(f->name, sizeof f->name, "%s", name);
	sfmt(f->title, sizeof f->title, "%s", title);
	return f;
}

/* ------------------------------------------------------------ requirement limits -- */

static int containsWord(const char *s, const char *w) { return s && strstr(s, w) != NULL; }

/* Reads one requirement entry in whatever shape summary.json gives it: a "kind" or "type"
 * or "name" naming clearance / tip-off / coning, and the limit as "limit" or as the
 * scenario's own key. */
static void readOneLimit(struct fy_node *item, ssReqLimits *lim)
{
	const char *kind = ssJsonRead_String(item, "/kind");
	if (!kind) kind = ssJsonRead_String(item, "/type");
	const char *name = ssJsonRead_String(item, "/name");
	double v = NAN;
	if (ssJsonRead_Number(item, "/min_clearance", &v) ||
	    ((containsWord(kind, "clearance") || (!kind && containsWord(name, "clearance"))) &&
	     ssJsonRead_Number(item, "/limit", &v))) {
		/* the strictest limit: the largest minimum clearance, the smallest maximum */
		if (isnan(lim->minClearance) || v > lim->minClearance) lim->minClearance = v;
		return;
	}
	if (ssJsonRead_Number(item, "/max_tipoff_rate", &v) ||
	    ((containsWord(kind, "tipoff") || containsWord(kind, "tip_off") ||
	      (!kind && containsWord(name, "tipoff"))) &&
	     ssJsonRead_Number(item, "/limit", &v))) {
		if (isnan(lim->maxTipoff) || v < lim->maxTipoff) lim->maxTipoff = v;
		return;
	}
	if (ssJsonRead_Number(item, "/max_coning", &v) ||
	    ((containsWord(kind, "coning") || (!kind && containsWord(name, "coning"))) &&
	     ssJsonRead_Number(item, "/limit", &v))) {
		if (isnan(lim->maxConing) || v < lim->maxConing) lim->maxConing = v;
	}
}

void ssReport_ReadLimits(const char *dir, ssReqLimits *lim)
{
	lim->minClearance = lim->maxTipoff = lim->maxConing = NAN;
	char *p = ssPathJoin(dir, "summary.json");
	struct fy_document *doc = p ? ssJsonRead_File(p) : NULL;
	free(p);
	if (!doc) return;
	struct fy_node *reqs = ssJsonRead_Node(ssJsonRead_Root(doc), "/requirements");
	int n = ssJsonRead_Count(reqs);
	for (int i = 0; i < n; ++i) readOneLimit(ssJsonRead_Item(reqs, i), lim);
	if (n == 0 && ssJsonRead_IsObject(ssJsonRead_Root(doc), "/requirements")) {
		/* a mapping name -> {..} */
		void *it = NULL;
		struct fy_node *v = NULL;
		while (ssJsonRead_NextKey(reqs, &it, &v)) readOneLimit(v, lim);
	}
	ssJsonRead_Free(doc);
}

/* -------------------------------------------------------------- script writing ---- */

typedef struct Gp {
	ssAtomicFile af;
	FILE *fp;
	char name[96];
	char title[200];
	int series;
	const ssPlotOptions *opt;
} Gp;

/* A gnuplot double-quoted string literal (backslash and quote escaped). */
static const char *gq(char *buf, size_t n, const char *s)
{
	size_t o = 0;
	if (n < 3) return "\"\"";
	buf[o++] = '"';
	for (; *s && o + 3 < n; ++s) {
		if (*s == '"' || *s == '\\') buf[o++] = '\\';
		buf[o++] = *s;
	}
	buf[o++] = '"';
	buf[o] = 0;
	return buf;
}

static void sanitize(char *out, size_t n, const char *s)
{
	size_t o = 0;
	for (; *s && o + 1 < n; ++s) {
		char c = *s;
		out[o++] = ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
		            c == '-' || c == '_') ? c : '_';
	}
	out[o] = 0;
}

static int gpBegin(Gp *g, const char *figDir, const char *name, const char *title,
                   const char *xlabel, const char *ylabel, const ssPlotOptions *opt)
{
	memset(g, 0, sizeof *g);
	g->opt = opt;
	sanitize(g->name, sizeof g->name, name);
	sfmt(g->title, sizeof g->title, "%s", title);
	char file[128];
	sfmt(file, sizeof file, "%s.gp", g->name);
	char *path = ssPathJoin(figDir, file);
	if (!path) return -1;
	g->fp = ssAtomic_Open(&g->af, path);
	free(path);
	if (!g->fp) return -1;
	char b1[256], b2[256], b3[256];
	fprintf(g->fp,
	        "# stagesep figure: %s\n"
	        "# Written by `stagesep plot`; edit freely. Re-render in this folder with\n"
	        "#   gnuplot %s.gp      (or sh render.sh for every figure)\n"
	        "# Data are read by column name (\"name[unit]\", SI); units are converted in the\n"
	        "# `using` expressions (rad -> deg: *180/pi; m -> cm: *100).\n"
	        "set terminal pngcairo size %d,%d noenhanced font \"sans,11\"\n"
	        "set output \"%s.png\"\n"
	        "set datafile separator \",\"\n"
	        "set datafile columnheaders\n"
	        "set title %s\n"
	        "set xlabel %s\n"
	        "set ylabel %s\n"
	        "set grid\n"
	        "set key outside right top box opaque\n"
	        "set style fill transparent solid 0.35 noborder\n",
	        title, g->name, opt->width, opt->height, g->name, gq(b1, sizeof b1, title),
	        gq(b2, sizeof b2, xlabel), gq(b3, sizeof b3, ylabel));
	return 0;
}

/* A setting line before the plot command. */
static void gpSet(Gp *g, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void gpSet(Gp *g, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vfprintf(g->fp, fmt, ap);
	va_end(ap);
	fputc('\n', g->fp);
}

/* Collected plot clauses (written at gpEnd, so settings can come after clauses are known). */
typedef struct GpClauses {
	char *text;
	size_t len, cap;
	int count;
	int nonData; /* clauses that are not data (requirement lines) */
} GpClauses;

static void clauseAdd(GpClauses *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void clauseAdd(GpClauses *c, const char *fmt, ...)
{
	char buf[2048];
	va_list ap;
	va_start(ap, fmt);
	int n = vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	if (n < 0) return;
	if ((size_t)n >= sizeof buf) n = (int)sizeof buf - 1;
	size_t need = c->len + (size_t)n + 16;
	if (need > c->cap) {
		size_t cap = c->cap ? c->cap : 1024;
		while (cap < need) cap *= 2;
		char *t = realloc(c->text, cap);
		if (!t) return;
		c->text = t;
		c->cap = cap;
	}
	if (c->count > 0) {
		memcpy(c->text + c->len, ", \\\n     ", 9);
		c->len += 9;
	}
	memcpy(c->text + c->len, buf, (size_t)n);
	c->len += (size_t)n;
	c->text[c->len] = 0;
	c->count++;
}

static void clauseFree(GpClauses *c)
{
	free(c->text);
	memset(c, 0, sizeof *c);
}

/* Ends the script: the plot command, the SVG copy, commit. Adds it to figs. A figure with no
 * data series is dropped (so every figure written has data). */
static int gpEnd(Gp *g, GpClauses *c, ssFigureList *figs)
{
	if (c->count - c->nonData <= 0) {
		ssAtomic_Abort(&g->af);
		clauseFree(c);
		return 0;
	}
	fprintf(g->fp, "plot %s\n", c->text);
	if (g->opt->svg)
		fprintf(g->fp,
		        "set terminal svg size %d,%d dynamic noenhanced font \"sans,11\"\n"
		        "set output \"%s.svg\"\n"
		        "replot\n",
		        g->opt->width, g->opt->height, g->name);
	fprintf(g->fp, "unset output\n");
	clauseFree(c);
	if (ssAtomic_Commit(&g->af) != 0) return -1;
	if (!figAdd(figs, g->name, g->title)) return -1;
	return 1;
}

/* ------------------------------------------------------------- unit conversions --- */

typedef struct Conv {
	const char *factor; /* appended to the column expression: "*180/pi", "" */
	char label[32];
	double scale;
} Conv;

static Conv convFor(const char *unit, int preferCm)
{
	Conv c;
	c.factor = "";
	c.scale = 1.0;
	sfmt(c.label, sizeof c.label, "%s", unit);
	if (strcmp(unit, "rad/s") == 0) {
		c.factor = "*180/pi";
		c.scale = 180.0 / kPi;
		sfmt(c.label, sizeof c.label, "deg/s");
	} else if (strcmp(unit, "rad/s^2") == 0 || strcmp(unit, "rad/s2") == 0) {
		c.factor = "*180/pi";
		c.scale = 180.0 / kPi;
		sfmt(c.label, sizeof c.label, "deg/s^2");
	} else if (strcmp(unit, "rad") == 0) {
		c.factor = "*180/pi";
		c.scale = 180.0 / kPi;
		sfmt(c.label, sizeof c.label, "deg");
	} else if (strcmp(unit, "m") == 0 && preferCm) {
		c.factor = "*100";
		c.scale = 100.0;
		sfmt(c.label, sizeof c.label, "cm");
	}
	return c;
}

/* column("name") with the conversion factor, as a gnuplot expression. */
static const char *colx(char *buf, size_t n, const char *col, const char *factor)
{
	char q[300];
	sfmt(buf, n, "(column(%s)%s)", gq(q, sizeof q, col), factor);
	return buf;
}

static int hasData(const ssCsvTable *t, const char *col)
{
	int c = ssCsv_Find(t, col);
	return c >= 0 && ssCsv_Range(t, c, NULL, NULL) > 0;
}

static double absMax(const ssCsvTable *t, const char *col)
{
	int c = ssCsv_Find(t, col);
	double lo = 0, hi = 0;
	if (c < 0 || ssCsv_Range(t, c, &lo, &hi) == 0) return 0;
	return fmax(fabs(lo), fabs(hi));
}

static const char *const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                       "#17becf", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22"};
#define PALETTE_N ((int)(sizeof kPalette / sizeof kPalette[0]))

/* A time series "file: column" with a conversion, if the column has data. */
static int series(GpClauses *c, const char *file, const ssCsvTable *t, const char *col,
                  const Conv *cv, const char *title, int colorIndex, const char *extra)
{
	if (!hasData(t, col)) return 0;
	char f[600], x[400], y[400], tt[300];
	/* "axes x1y2" belongs before "with" (gnuplot reads it as a plot option, not a style) */
	const char *axes = "";
	if (extra && strncmp(extra, " axes x1y2", 10) == 0) {
		axes = " axes x1y2";
		extra += 10;
	}
	clauseAdd(c, "%s using %s:%s%s with lines lw 2 lc rgb \"%s\"%s title %s", gq(f, sizeof f, file),
	          colx(x, sizeof x, "time[s]", ""), colx(y, sizeof y, col, cv->factor), axes,
	          kPalette[colorIndex % PALETTE_N], extra ? extra : "", gq(tt, sizeof tt, title));
	return 1;
}

/* A requirement as a horizontal line; plotted as a constant function, so that autoscaling
 * keeps it in view. Not a data series. */
static void limitLine(GpClauses *c, double limitSI, const Conv *cv, const char *label)
{
	if (!isfinite(limitSI)) return;
	double v = limitSI * cv->scale;
	clauseAdd(c, "%.10g with lines lw 2 dt 2 lc rgb \"#e41a1c\" title \"%s %.4g %s\"", v, label, v, cv->label);
	c->nonData++;
}

static void vlimitLine(Gp *g, double limitSI, const Conv *cv, const char *label)
{
	if (!isfinite(limitSI)) return;
	double v = limitSI * cv->scale;
	gpSet(g, "set arrow from first %.10g, graph 0 to first %.10g, graph 1 nohead lw 2 lc rgb \"#e41a1c\" dt 2 front", v, v);
	gpSet(g, "set label \"%s %.4g %s\" at first %.10g, graph 0.95 offset 0.5,0 tc rgb \"#e41a1c\" front", label, v,
	      cv->label, v);
}

/* Bodies named by "<body>.tipoff[rad/s]" columns. */
static int findBodies(const ssCsvTable *t, char bodies[][64], int max)
{
	int n = 0;
	for (int i = 0; i < t->cols && n < max; ++i) {
		const char *s = t->names[i];
		const char *suffix = ".tipoff[rad/s]";
		size_t ls = strlen(s), lf = strlen(suffix);
		if (ls > lf && strcmp(s + ls - lf, suffix) == 0 && ls - lf < 64) {
			sfmt(bodies[n], 64, "%.*s", (int)(ls - lf), s);
			++n;
		}
	}
	return n;
}

static int isBodyColumn(const char *col, char bodies[][64], int nb)
{
	for (int b = 0; b < nb; ++b) {
		size_t l = strlen(bodies[b]);
		if (strncmp(col, bodies[b], l) == 0 && col[l] == '.') return 1;
	}
	return 0;
}

/* ------------------------------------------------------------------ single run ---- */

typedef struct Ctx {
	const char *dir;
	char *figDir;
	const ssPlotOptions *opt;
	ssFigureList *figs;
	ssDiag *diag;
	int failed;
} Ctx;

#define MAX_BODIES_PLOT 8

static void finish(Ctx *x, Gp *g, GpClauses *c)
{
	if (gpEnd(g, c, x->figs) < 0) {
		ssDiag_Add(x->diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s/%s.gp: cannot write: %s", x->figDir,
		           g->name, strerror(errno));
		x->failed = 1;
	}
}

static int begin(Ctx *x, Gp *g, const char *name, const char *title, const char *xl, const char *yl)
{
	if (gpBegin(g, x->figDir, name, title, xl, yl, x->opt) != 0) {
		ssDiag_Add(x->diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s/%s.gp: cannot write: %s", x->figDir, name,
		           strerror(errno));
		x->failed = 1;
		return -1;
	}
	return 0;
}

static void plotSingle(Ctx *x)
{
	char why[512];
	ssCsvTable t;
	char *hpath = ssPathJoin(x->dir, "history.csv");
	if (!hpath || ssCsv_Read(hpath, &t, why, sizeof why) != 0) {
		ssDiag_Add(x->diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s", hpath ? why : "out of memory");
		free(hpath);
		x->failed = 1;
		return;
	}
	free(hpath);
	const char *file = "../history.csv";
	ssReqLimits lim;
	ssReport_ReadLimits(x->dir, &lim);
	char bodies[MAX_BODIES_PLOT][64];
	int nb = findBodies(&t, bodies, MAX_BODIES_PLOT);
	Gp g;
	GpClauses c = {0};

	/* relative distance (Fig 6) */
	double dmax = fmax(absMax(&t, "rel.distance[m]"), absMax(&t, "rel.axial[m]"));
	Conv cd = convFor("m", dmax < 1.0);
	char yl[96];
	sfmt(yl, sizeof yl, "relative distance (%s)", cd.label);
	if (begin(x, &g, "relative_distance", "Relative distance in separation", "time (s)", yl) == 0) {
		series(&c, file, &t, "rel.distance[m]", &cd, "distance |r2 - r1|", 0, NULL);
		series(&c, file, &t, "rel.axial[m]", &cd, "axial (along stage 1 x)", 1, " dt 2");
		finish(x, &g, &c);
	}
	/* relative velocity (Fig 7) */
	Conv cv = convFor("m/s", 0);
	if (begin(x, &g, "relative_velocity", "Relative velocity in separation", "time (s)",
	          "relative velocity (m/s)") == 0) {
		series(&c, file, &t, "rel.speed[m/s]", &cv, "speed |v2 - v1|", 0, NULL);
		series(&c, file, &t, "rel.axial_velocity[m/s]", &cv, "axial velocity", 1, " dt 2");
		finish(x, &g, &c);
	}
	/* tip-off rates (Figs 9, 22) and coning (Fig 8) */
	Conv ct = convFor("rad/s", 0), cc = convFor("rad", 0);
	if (begin(x, &g, "tipoff", "Lateral tip-off rate sqrt(q^2 + r^2) per stage", "time (s)",
	          "tip-off rate (deg/s)") == 0) {
		for (int b = 0; b < nb; ++b) {
			char col[96];
			sfmt(col, sizeof col, "%s.tipoff[rad/s]", bodies[b]);
			series(&c, file, &t, col, &ct, bodies[b], b, NULL);
		}
		limitLine(&c, lim.maxTipoff, &ct, "requirement");
		finish(x, &g, &c);
	}
	if (begin(x, &g, "coning", "Coning angle per stage", "time (s)", "coning angle (deg)") == 0) {
		for (int b = 0; b < nb; ++b) {
			char col[96];
			sfmt(col, sizeof col, "%s.coning[rad]", bodies[b]);
			series(&c, file, &t, col, &cc, bodies[b], b, NULL);
		}
		limitLine(&c, lim.maxConing, &cc, "requirement");
		finish(x, &g, &c);
	}
	/* body rates and attitude per stage (Figs 13, 23; 14, 24-26) */
	for (int b = 0; b < nb; ++b) {
		char name[96], title[160], col[96];
		sfmt(name, sizeof name, "rates_%s", bodies[b]);
		sfmt(title, sizeof title, "Body rates of %s (p on the right axis)", bodies[b]);
		if (begin(x, &g, name, title, "time (s)", "q, r (deg/s)") == 0) {
			gpSet(&g, "set y2label \"p (deg/s)\"");
			gpSet(&g, "set y2tics");
			gpSet(&g, "set ytics nomirror");
			sfmt(col, sizeof col, "%s.q[rad/s]", bodies[b]);
			series(&c, file, &t, col, &ct, "q", 0, NULL);
			sfmt(col, sizeof col, "%s.r[rad/s]", bodies[b]);
			series(&c, file, &t, col, &ct, "r", 1, NULL);
			sfmt(col, sizeof col, "%s.p[rad/s]", bodies[b]);
			series(&c, file, &t, col, &ct, "p (right axis)", 2, " axes x1y2 dt 2");
			finish(x, &g, &c);
		}
		sfmt(name, sizeof name, "attitude_%s", bodies[b]);
		sfmt(title, sizeof title, "Euler angles (3-2-1) of %s", bodies[b]);
		if (begin(x, &g, name, title, "time (s)", "angle (deg)") == 0) {
			const char *ang[3] = {"phi", "theta", "psi"};
			for (int k = 0; k < 3; ++k) {
				sfmt(col, sizeof col, "%s.%s[rad]", bodies[b], ang[k]);
				series(&c, file, &t, col, &cc, ang[k], k, NULL);
			}
			finish(x, &g, &c);
		}
	}
	/* plugin channels grouped by unit: forces (Figs 10, 18), moments (PM, Fig 19), others */
	char units[16][32];
	int nu = 0;
	for (int i = 0; i < t.cols; ++i) {
		const char *s = t.names[i];
		if (strncmp(s, "time[", 5) == 0 || strncmp(s, "rel.", 4) == 0 || strncmp(s, "clearance[", 10) == 0 ||
		    isBodyColumn(s, bodies, nb))
			continue;
		char unit[32];
		ssCsv_SplitName(s, NULL, 0, unit, sizeof unit);
		int k = 0;
		while (k < nu && strcmp(units[k], unit) != 0) ++k;
		if (k == nu && nu < 16) sfmt(units[nu++], 32, "%s", unit);
	}
	for (int k = 0; k < nu; ++k) {
		const char *u = units[k];
		char name[96], title[160], ylab[96];
		int isForce = strcmp(u, "N") == 0;
		int isMoment = strcmp(u, "N m") == 0 || strcmp(u, "N*m") == 0 || strcmp(u, "N.m") == 0 || strcmp(u, "Nm") == 0;
		Conv cu = convFor(u, 0);
		if (isForce) {
			sfmt(name, sizeof name, "forces");
			sfmt(title, sizeof title, "Mechanism and force-model forces");
			sfmt(ylab, sizeof ylab, "force (N)");
		} else if (isMoment) {
			sfmt(name, sizeof name, "moments");
			sfmt(title, sizeof title, "Mechanism and force-model moments (PM)");
			sfmt(ylab, sizeof ylab, "moment (%s)", u);
		} else {
			char su[40];
			sanitize(su, sizeof su, *u ? u : "none");
			sfmt(name, sizeof name, "channels_%s", su);
			sfmt(title, sizeof title, "Plugin channels in %s", *u ? u : "(no unit)");
			sfmt(ylab, sizeof ylab, "value (%s)", *cu.label ? cu.label : "-");
		}
		if (begin(x, &g, name, title, "time (s)", ylab) != 0) continue;
		int ci = 0;
		for (int i = 0; i < t.cols; ++i) {
			const char *s = t.names[i];
			if (strncmp(s, "time[", 5) == 0 || strncmp(s, "rel.", 4) == 0 || strncmp(s, "clearance[", 10) == 0 ||
			    isBodyColumn(s, bodies, nb))
				continue;
			char nm[128], unit[32];
			ssCsv_SplitName(s, nm, sizeof nm, unit, sizeof unit);
			if (strcmp(unit, u) != 0) continue;
			ci += series(&c, file, &t, s, &cu, nm, ci, NULL);
		}
		finish(x, &g, &c);
	}
	/* clearance */
	Conv ccl = convFor("m", 1);
	if (begin(x, &g, "clearance", "Minimum clearance between the stages", "time (s)", "clearance (cm)") == 0) {
		char *sp = ssPathJoin(x->dir, "summary.json");
		struct fy_document *doc = sp ? ssJsonRead_File(sp) : NULL;
		free(sp);
		double tc = NAN, tmin = NAN, vmin = NAN;
		if (doc) {
			struct fy_node *r = ssJsonRead_Root(doc);
			ssJsonRead_Number(r, "/contact/time", &tc);
			ssJsonRead_Number(r, "/clearance/t_min", &tmin);
			ssJsonRead_Number(r, "/clearance/min", &vmin);
			ssJsonRead_Free(doc);
		}
		limitLine(&c, lim.minClearance, &ccl, "requirement");
		if (isfinite(tmin) && isfinite(vmin))
			gpSet(&g, "set label \"min %.4g cm at %.4g s\" at first %.10g, first %.10g point pt 7 ps 1.5 lc rgb \"#000000\" offset 1,-1 front",
			      vmin * 100.0, tmin, tmin, vmin * 100.0);
		if (isfinite(tc))
			gpSet(&g, "set arrow from first %.10g, graph 0 to first %.10g, graph 1 nohead lw 2 lc rgb \"#ff7f00\" front\n"
			          "set label \"first contact %.6g s\" at first %.10g, graph 0.9 offset 0.5,0 tc rgb \"#ff7f00\" front",
			      tc, tc, tc, tc);
		series(&c, file, &t, "clearance[m]", &ccl, "clearance", 0, NULL);
		finish(x, &g, &c);
	}
	ssCsv_Free(&t);
}

/* ----------------------------------------------------------------- Monte Carlo ---- */

static void prettyQuantity(char *out, size_t n, const char *base)
{
	const char *dot = strrchr(base, '.');
	const char *leaf = dot ? dot + 1 : base;
	int pre = dot ? (int)(dot - base) : 0;
	if (strcmp(base, "rel.distance") == 0) sfmt(out, n, "Relative distance");
	else if (strcmp(base, "rel.speed") == 0) sfmt(out, n, "Relative speed");
	else if (strcmp(base, "rel.axial_velocity") == 0) sfmt(out, n, "Relative axial velocity");
	else if (strcmp(base, "rel.axial") == 0) sfmt(out, n, "Relative axial distance");
	else if (strcmp(base, "clearance") == 0) sfmt(out, n, "Clearance");
	else if (strcmp(leaf, "tipoff") == 0) sfmt(out, n, "Tip-off rate of %.*s", pre, base);
	else if (strcmp(leaf, "coning") == 0) sfmt(out, n, "Coning angle of %.*s", pre, base);
	else sfmt(out, n, "%s", base);
}

static void plotEnvelope(Ctx *x, const ssCsvTable *t, const char *file, const ssReqLimits *lim)
{
	Gp g;
	GpClauses c = {0};
	for (int i = 0; i < t->cols; ++i) {
		char nm[160], unit[32];
		ssCsv_SplitName(t->names[i], nm, sizeof nm, unit, sizeof unit);
		size_t l = strlen(nm);
		if (l < 6 || strcmp(nm + l - 5, ".mean") != 0) continue;
		char base[160];
		sfmt(base, sizeof base, "%.*s", (int)(l - 5), nm);
		char cm[200], csd[200], cmin[200], cmax[200];
		sfmt(cm, sizeof cm, "%s", t->names[i]);
		sfmt(csd, sizeof csd, "%s.sd[%s]", base, unit);
		sfmt(cmin, sizeof cmin, "%s.min[%s]", base, unit);
		sfmt(cmax, sizeof cmax, "%s.max[%s]", base, unit);
		if (!hasData(t, cm)) continue;
		int isClear = strcmp(base, "clearance") == 0;
		Conv cv = convFor(unit, isClear);
		char name[200], title[240], pretty[160], ylab[200];
		char sb[160];
		sanitize(sb, sizeof sb, base);
		sfmt(name, sizeof name, "envelope_%s", sb);
		prettyQuantity(pretty, sizeof pretty, base);
		sfmt(title, sizeof title, "%s over the runs: mean, mean +- 3 sigma, min/max", pretty);
		sfmt(ylab, sizeof ylab, "%s (%s)", pretty, cv.label);
		if (begin(x, &g, name, title, "time (s)", ylab) != 0) continue;
		char f[600], tx[100], a[800], b[800], m[400];
		gq(f, sizeof f, file);
		colx(tx, sizeof tx, "time[s]", "");
		if (hasData(t, cmin) && hasData(t, cmax)) {
			clauseAdd(&c, "%s using %s:%s:%s with filledcurves fc rgb \"#969696\" fs transparent solid 0.25 title \"min / max\"",
			          f, tx, colx(a, sizeof a, cmin, cv.factor), colx(b, sizeof b, cmax, cv.factor));
			clauseAdd(&c, "%s using %s:%s with lines lw 1 lc rgb \"#525252\" notitle", f, tx, a);
			clauseAdd(&c, "%s using %s:%s with lines lw 1 lc rgb \"#525252\" notitle", f, tx, b);
		}
		if (hasData(t, csd)) {
			char q1[300], q2[300];
			sfmt(a, sizeof a, "((column(%s) - 3*column(%s))%s)", gq(q1, sizeof q1, cm), gq(q2, sizeof q2, csd),
			         cv.factor);
			sfmt(b, sizeof b, "((column(%s) + 3*column(%s))%s)", q1, q2, cv.factor);
			clauseAdd(&c, "%s using %s:%s:%s with filledcurves fc rgb \"#6baed6\" title \"mean +- 3 sigma\"", f, tx, a,
			          b);
		}
		clauseAdd(&c, "%s using %s:%s with lines lw 2 lc rgb \"#08306b\" title \"mean\"", f, tx,
		          colx(m, sizeof m, cm, cv.factor));
		if (isClear) limitLine(&c, lim->minClearance, &cv, "requirement");
		else if (strstr(base, "tipoff")) limitLine(&c, lim->maxTipoff, &cv, "requirement");
		else if (strstr(base, "coning")) limitLine(&c, lim->maxConing, &cv, "requirement");
		finish(x, &g, &c);
	}
}

static void histogram(Ctx *x, const ssCsvTable *t, const char *file, int col, const char *name,
                      const char *title, const char *what, int preferCm, double limitSI)
{
	char nm[160], unit[32];
	ssCsv_SplitName(t->names[col], nm, sizeof nm, unit, sizeof unit);
	Conv cv = convFor(unit, preferCm);
	double lo = 0, hi = 0;
	int n = ssCsv_Range(t, col, &lo, &hi);
	if (n == 0) return;
	int bins = (int)ceil(sqrt((double)n));
	if (bins < 5) bins = 5;
	if (bins > 40) bins = 40;
	double w = (hi - lo) / bins;
	if (!(w > 0)) w = fabs(lo) > 0 ? fabs(lo) * 0.01 : 1e-6;
	w *= cv.scale;
	char xlab[200];
	sfmt(xlab, sizeof xlab, "%s (%s)", what, cv.label);
	Gp g;
	GpClauses c = {0};
	if (begin(x, &g, name, title, xlab, "runs") != 0) return;
	gpSet(&g, "w = %.10g  # bin width, %s", w, cv.label);
	gpSet(&g, "bin(v) = w*floor(v/w) + w/2");
	gpSet(&g, "set boxwidth w*0.95");
	gpSet(&g, "set style fill solid 0.6 border -1");
	gpSet(&g, "set yrange [0:*]");
	gpSet(&g, "set offsets 0, 0, graph 0.1, 0");
	vlimitLine(&g, limitSI, &cv, "requirement");
	/* keep the requirement in view */
	double xlo = lo, xhi = hi;
	if (isfinite(limitSI)) {
		xlo = fmin(xlo, limitSI);
		xhi = fmax(xhi, limitSI);
	}
	double wSI = w / cv.scale;
	gpSet(&g, "set xrange [%.10g:%.10g]", (xlo - 2 * wSI) * cv.scale, (xhi + 2 * wSI) * cv.scale);
	char f[600], v[400];
	clauseAdd(&c, "%s using (bin%s):(1.0) smooth frequency with boxes lc rgb \"#3182bd\" title %s", gq(f, sizeof f, file),
	          colx(v, sizeof v, t->names[col], cv.factor), "\"runs\"");
	finish(x, &g, &c);
}

static void plotMc(Ctx *x)
{
	char why[512];
	ssReqLimits lim;
	ssReport_ReadLimits(x->dir, &lim);
	ssCsvTable t;
	char *p = ssPathJoin(x->dir, "envelope.csv");
	if (p && fileExists(x->dir, "envelope.csv")) {
		if (ssCsv_Read(p, &t, why, sizeof why) == 0) {
			plotEnvelope(x, &t, "../envelope.csv", &lim);
			ssCsv_Free(&t);
		} else {
			ssDiag_Add(x->diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s", why);
			x->failed = 1;
		}
	}
	free(p);
	p = ssPathJoin(x->dir, "runs.csv");
	if (p && fileExists(x->dir, "runs.csv")) {
		if (ssCsv_Read(p, &t, why, sizeof why) == 0) {
			for (int i = 0; i < t.cols; ++i) {
				char nm[160], unit[32], sn[160], name[200], title[240];
				ssCsv_SplitName(t.names[i], nm, sizeof nm, unit, sizeof unit);
				sanitize(sn, sizeof sn, nm);
				sfmt(name, sizeof name, "hist_%s", sn);
				if (strstr(nm, "clearance") && strcmp(unit, "m") == 0) {
					sfmt(title, sizeof title, "Minimum clearance over the runs (%s)", nm);
					histogram(x, &t, "../runs.csv", i, name, title, "minimum clearance", 1, lim.minClearance);
				} else if (strstr(nm, "tipoff") && strcmp(unit, "rad/s") == 0) {
					sfmt(title, sizeof title, "Maximum tip-off rate over the runs (%s)", nm);
					histogram(x, &t, "../runs.csv", i, name, title, "maximum tip-off rate", 0, lim.maxTipoff);
				} else if (strstr(nm, "coning") && strcmp(unit, "rad") == 0) {
					sfmt(title, sizeof title, "Maximum coning angle over the runs (%s)", nm);
					histogram(x, &t, "../runs.csv", i, name, title, "maximum coning angle", 0, lim.maxConing);
				}
			}
			ssCsv_Free(&t);
		} else {
			ssDiag_Add(x->diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s", why);
			x->failed = 1;
		}
	}
	free(p);
}

/* -------------------------------------------------------------------- compare ---- */

#define MAX_CMP 16

static void plotCompare(Ctx *x)
{
	char why[512];
	ssCsvTable cmp;
	char *p = ssPathJoin(x->dir, "compare.csv");
	if (!p || ssCsv_Read(p, &cmp, why, sizeof why) != 0) {
		ssDiag_Add(x->diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s", p ? why : "out of memory");
		free(p);
		x->failed = 1;
		return;
	}
	free(p);
	int cs = ssCsv_Find(&cmp, "scenario"), cf = ssCsv_Find(&cmp, "folder");
	if (cs < 0 || cf < 0) {
		ssDiag_Add(x->diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s/compare.csv: no scenario and folder columns",
		           x->dir);
		ssCsv_Free(&cmp);
		x->failed = 1;
		return;
	}
	int n = 0;
	char label[MAX_CMP][128], file[MAX_CMP][320], envFile[MAX_CMP][320];
	ssCsvTable h[MAX_CMP], env[MAX_CMP];
	int hasEnv[MAX_CMP];
	char firstFolder[256] = "";
	for (int r = 0; r < cmp.rows && n < MAX_CMP; ++r) {
		const char *sc = ssCsv_Text(&cmp, r, cs), *fo = ssCsv_Text(&cmp, r, cf);
		if (!sc || !fo) continue;
		char rel[300];
		sfmt(rel, sizeof rel, "%s/history.csv", fo);
		char *hp = ssPathJoin(x->dir, rel);
		if (!hp || ssCsv_Read(hp, &h[n], why, sizeof why) != 0) {
			ssDiag_Add(x->diag, SS_DIAG_WARNING, NULL, 0, 0, NULL, "%s (skipped in the figures)",
			           hp ? why : "out of memory");
			free(hp);
			continue;
		}
		free(hp);
		sfmt(label[n], sizeof label[n], "%s", sc);
		sfmt(file[n], sizeof file[n], "../%s", rel);
		sfmt(rel, sizeof rel, "%s/mc/envelope.csv", fo);
		char *ep = ssPathJoin(x->dir, rel);
		hasEnv[n] = ep && access(ep, R_OK) == 0 && ssCsv_Read(ep, &env[n], why, sizeof why) == 0;
		free(ep);
		sfmt(envFile[n], sizeof envFile[n], "../%s", rel);
		++n;
	}
	ssCsv_Free(&cmp);
	/* requirement lines from the first scenario's run (the comparison has no summary.json) */
	ssReqLimits lim;
	{
		char *fd = firstFolder[0] ? ssPathJoin(x->dir, firstFolder) : NULL;
		ssReport_ReadLimits(fd ? fd : x->dir, &lim);
		free(fd);
	}
	Gp g;
	GpClauses c = {0};
	double dmax = 0;
	for (int i = 0; i < n; ++i) dmax = fmax(dmax, absMax(&h[i], "rel.distance[m]"));
	Conv cd = convFor("m", dmax < 1.0), cv = convFor("m/s", 0), ct = convFor("rad/s", 0), cc = convFor("rad", 0),
	     ccl = convFor("m", 1);
	char yl[96];
	sfmt(yl, sizeof yl, "relative distance (%s)", cd.label);
	if (begin(x, &g, "compare_distance", "Relative distance, scenarios compared", "time (s)", yl) == 0) {
		for (int i = 0; i < n; ++i) series(&c, file[i], &h[i], "rel.distance[m]", &cd, label[i], i, NULL);
		finish(x, &g, &c);
	}
	if (begin(x, &g, "compare_velocity", "Relative axial velocity, scenarios compared", "time (s)",
	          "relative axial velocity (m/s)") == 0) {
		for (int i = 0; i < n; ++i) series(&c, file[i], &h[i], "rel.axial_velocity[m/s]", &cv, label[i], i, NULL);
		finish(x, &g, &c);
	}
	const char *dash[4] = {"", " dt 2", " dt 3", " dt 4"};
	if (begin(x, &g, "compare_tipoff", "Tip-off rate per stage, scenarios compared", "time (s)",
	          "tip-off rate (deg/s)") == 0) {
		for (int i = 0; i < n; ++i) {
			char bodies[MAX_BODIES_PLOT][64];
			int nb = findBodies(&h[i], bodies, MAX_BODIES_PLOT);
			for (int b = 0; b < nb; ++b) {
				char col[96], tt[200];
				sfmt(col, sizeof col, "%s.tipoff[rad/s]", bodies[b]);
				sfmt(tt, sizeof tt, "%s: %s", label[i], bodies[b]);
				series(&c, file[i], &h[i], col, &ct, tt, i, dash[b % 4]);
			}
		}
		limitLine(&c, lim.maxTipoff, &ct, "requirement");
		finish(x, &g, &c);
	}
	if (begin(x, &g, "compare_coning", "Coning angle per stage, scenarios compared", "time (s)",
	          "coning angle (deg)") == 0) {
		for (int i = 0; i < n; ++i) {
			char bodies[MAX_BODIES_PLOT][64];
			int nb = findBodies(&h[i], bodies, MAX_BODIES_PLOT);
			for (int b = 0; b < nb; ++b) {
				char col[96], tt[200];
				sfmt(col, sizeof col, "%s.coning[rad]", bodies[b]);
				sfmt(tt, sizeof tt, "%s: %s", label[i], bodies[b]);
				series(&c, file[i], &h[i], col, &cc, tt, i, dash[b % 4]);
			}
		}
		limitLine(&c, lim.maxConing, &cc, "requirement");
		finish(x, &g, &c);
	}
	if (begin(x, &g, "compare_clearance", "Clearance, scenarios compared", "time (s)", "clearance (cm)") == 0) {
		for (int i = 0; i < n; ++i) series(&c, file[i], &h[i], "clearance[m]", &ccl, label[i], i, NULL);
		limitLine(&c, lim.minClearance, &ccl, "requirement");
		finish(x, &g, &c);
	}
	/* Monte Carlo envelopes overlaid: mean line and +-3 sigma band of each scenario */
	if (n > 0 && hasEnv[0]) {
		for (int k = 0; k < env[0].cols; ++k) {
			char nm[160], unit[32];
			ssCsv_SplitName(env[0].names[k], nm, sizeof nm, unit, sizeof unit);
			size_t l = strlen(nm);
			if (l < 6 || strcmp(nm + l - 5, ".mean") != 0) continue;
			char base[160], sb[160], name[200], title[240], pretty[160], ylab[200];
			sfmt(base, sizeof base, "%.*s", (int)(l - 5), nm);
			sanitize(sb, sizeof sb, base);
			sfmt(name, sizeof name, "compare_envelope_%s", sb);
			prettyQuantity(pretty, sizeof pretty, base);
			Conv cu = convFor(unit, strcmp(base, "clearance") == 0);
			sfmt(title, sizeof title, "%s: mean and mean +- 3 sigma per scenario", pretty);
			sfmt(ylab, sizeof ylab, "%s (%s)", pretty, cu.label);
			if (begin(x, &g, name, title, "time (s)", ylab) != 0) continue;
			for (int i = 0; i < n; ++i) {
				if (!hasEnv[i]) continue;
				char cm[200], csd[200];
				sfmt(cm, sizeof cm, "%s", env[0].names[k]);
				sfmt(csd, sizeof csd, "%s.sd[%s]", base, unit);
				if (!hasData(&env[i], cm)) continue;
				char f[600], tx[100], a[800], b[800], q1[300], q2[300], m[400], tt[200];
				gq(f, sizeof f, envFile[i]);
				colx(tx, sizeof tx, "time[s]", "");
				if (hasData(&env[i], csd)) {
					sfmt(a, sizeof a, "((column(%s) - 3*column(%s))%s)", gq(q1, sizeof q1, cm),
					         gq(q2, sizeof q2, csd), cu.factor);
					sfmt(b, sizeof b, "((column(%s) + 3*column(%s))%s)", q1, q2, cu.factor);
					sfmt(tt, sizeof tt, "%s +- 3 sigma", label[i]);
					clauseAdd(&c, "%s using %s:%s:%s with filledcurves fc rgb \"%s\" title %s", f, tx, a, b,
					          kPalette[i % PALETTE_N], gq(q1, sizeof q1, tt));
				}
				sfmt(tt, sizeof tt, "%s mean", label[i]);
				clauseAdd(&c, "%s using %s:%s with lines lw 2 lc rgb \"%s\" title %s", f, tx,
				          colx(m, sizeof m, cm, cu.factor), kPalette[i % PALETTE_N], gq(q1, sizeof q1, tt));
			}
			finish(x, &g, &c);
		}
	}
	for (int i = 0; i < n; ++i) {
		ssCsv_Free(&h[i]);
		if (hasEnv[i]) ssCsv_Free(&env[i]);
	}
}

/* --------------------------------------------------------------------- driver ---- */

static int writeRenderSh(const char *figDir, const ssFigureList *figs)
{
	char *p = ssPathJoin(figDir, "render.sh");
	if (!p) return -1;
	ssAtomicFile af;
	FILE *fp = ssAtomic_Open(&af, p);
	if (!fp) {
		free(p);
		return -1;
	}
	fprintf(fp, "#!/bin/sh\n"
	            "# Re-renders the figures of this folder from their gnuplot scripts.\n"
	            "# Usage: sh render.sh [gnuplot]   (GNUPLOT may also be set in the environment)\n"
	            "cd \"$(dirname \"$0\")\" || exit 1\n"
	            "GNUPLOT=\"${1:-${GNUPLOT:-gnuplot}}\"\n"
	            "status=0\n"
	            "for f in");
	for (int i = 0; i < figs->count; ++i) fprintf(fp, " %s.gp", figs->items[i].name);
	fprintf(fp, "; do\n"
	            "  \"$GNUPLOT\" \"$f\" || { echo \"render.sh: $f failed\" >&2; status=1; }\n"
	            "done\n"
	            "exit $status\n");
	int rc = ssAtomic_Commit(&af);
	if (rc == 0) chmod(p, 0755);
	free(p);
	return rc;
}

int ssPlot_WriteScripts(const char *dir, ssResultKind kind, const ssPlotOptions *opt, ssFigureList *figs,
                        ssDiag *diag)
{
	ssPlotOptions def = ssDefaultPlotOptions();
	if (!opt) opt = &def;
	Ctx x;
	memset(&x, 0, sizeof x);
	x.dir = dir;
	x.opt = opt;
	x.figs = figs;
	x.diag = diag;
	x.figDir = ssPathJoin(dir, "figures");
	if (!x.figDir || ssMkdirP(x.figDir) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s/figures: cannot create: %s", dir, strerror(errno));
		free(x.figDir);
		return -1;
	}
	int before = figs->count;
	switch (kind) {
	case SS_RESULT_SINGLE: plotSingle(&x); break;
	case SS_RESULT_MC: plotMc(&x); break;
	case SS_RESULT_COMPARE: plotCompare(&x); break;
	default:
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL,
		           "%s: not a result folder (no history.csv, runs.csv, envelope.csv or compare.csv)", dir);
		x.failed = 1;
	}
	if (!x.failed && writeRenderSh(x.figDir, figs) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s/render.sh: cannot write: %s", x.figDir,
		           strerror(errno));
		x.failed = 1;
	}
	free(x.figDir);
	return x.failed ? -1 : figs->count - before;
}

int ssPlot_Render(const char *dir, const ssPlotOptions *opt, ssFigureList *figs, ssDiag *diag)
{
	ssPlotOptions def = ssDefaultPlotOptions();
	if (!opt) opt = &def;
	const char *prog = opt->gnuplot;
	if (!prog || !*prog) prog = getenv("STAGESEP_GNUPLOT");
	if (!prog || !*prog) prog = "gnuplot";
	char *exe = ssSpawn_Which(prog);
	char *figDir = ssPathJoin(dir, "figures");
	if (!exe) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL,
		           "gnuplot not found (looked for '%s'%s): install Debian's gnuplot-nox, or name the program "
		           "with --gnuplot or STAGESEP_GNUPLOT; the scripts are in %s, render them later with sh render.sh",
		           prog, strchr(prog, '/') ? "" : " on PATH", figDir ? figDir : dir);
		free(figDir);
		return -1;
	}
	int ok = 0;
	for (int i = 0; i < figs->count; ++i) {
		ssFigure *f = &figs->items[i];
		char script[128], log[128], png[128];
		sfmt(script, sizeof script, "%s.gp", f->name);
		sfmt(log, sizeof log, "%s.log", f->name);
		sfmt(png, sizeof png, "%s.png", f->name);
		char *logPath = ssPathJoin(figDir, log);
		char *pngPath = ssPathJoin(figDir, png);
		if (pngPath) unlink(pngPath);
		const char *argv[] = {exe, script, NULL};
		ssSpawnOptions so = {figDir, logPath, NULL, opt->timeout};
		char why[512];
		int rc = ssSpawn_Run(argv, &so, why, sizeof why);
		struct stat st;
		f->rendered = rc == 0 && pngPath && stat(pngPath, &st) == 0 && st.st_size > 0;
		if (f->rendered) {
			++ok;
			if (logPath) unlink(logPath);
		} else {
			/* first line of gnuplot's complaint, for the message */
			char first[300] = "";
			size_t sz = 0;
			char *txt = logPath ? ssReadFile(logPath, &sz) : NULL;
			if (txt) {
				char *s = txt;
				while (*s == '\n' || *s == ' ') ++s;
				sfmt(first, sizeof first, "%.*s", (int)strcspn(s, "\n"), s);
				free(txt);
			}
			ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s/%s: %s%s%s (log in %s)", figDir, script,
			           rc < 0 ? why : "gnuplot failed", *first ? ": " : "", first, log);
		}
		free(logPath);
		free(pngPath);
	}
	free(exe);
	free(figDir);
	return ok;
}
