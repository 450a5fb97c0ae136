#include "report/plot.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "report/csvtable.h"
#include "report/decimate.h"
#include "report/jsonread.h"
#include "report/runstats.h"
#include "report/spawn.h"
#include "sim/columns.h"
#include "util/fsutil.h"
#include "util/grow.h"
#include "util/strfmt.h"

static const double kPi = 3.14159265358979323846;
/* A reduced curve stays within this many pixels (vertically) of every row the min/max
 * reduction keeps: a quarter of a pixel, below what antialiasing of a 1.5-2 px line shows. */
static const double kReduceTolPx = 0.25;
/* Values below this in the axis unit (deg, deg/s, cm, N, ...) are round-off of a zero: no
 * separation quantity is physically this small. */
static const double kRoundOff = 1e-9;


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
	if (fileExists(dir, "rare.json")) return SS_RESULT_RARE;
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
	case SS_RESULT_RARE: return "rare-event analysis";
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
	o.jobs = 2;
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
	if (SS_GROW(l->items, l->capacity, l->count + 1L, 16) != 0) return NULL;
	ssFigure *f = &l->items[l->count++];
	memset(f, 0, sizeof *f);
	ssStr_Format(f->name, sizeof f->name, "%s", name);
	ssStr_Format(f->title, sizeof f->title, "%s", title);
	return f;
}

/* ------------------------------------------------------------ requirement limits -- */

static int containsWord(const char *s, const char *w) { return s && strstr(s, w) != NULL; }

/* Reads one requirement entry in whatever shape summary.json gives it: a "kind" (or "type",
 * or a "name" naming clearance / tip-off / coning / distance), the limit as "limit" or as the
 * scenario's own key, and the body it applies to. */
static void readOneLimit(struct fy_node *item, const char *key, ssReqLimits *lim)
{
	if (lim->count >= SS_MAX_REQ_LIMITS) return;
	const char *kind = ssJsonRead_String(item, "/kind");
	if (!kind) kind = ssJsonRead_String(item, "/type");
	const char *name = ssJsonRead_String(item, "/name");
	if (!name) name = key;
	const char *probe = kind ? kind : name;
	ssReqLimit r;
	memset(&r, 0, sizeof r);
	r.limit = NAN;
	r.at = NAN;
	static const char *const keyed[][2] = {{"/min_clearance", "min_clearance"},
	                                      {"/max_tipoff_rate", "max_tipoff_rate"},
	                                      {"/max_coning", "max_coning"},
	                                      {"/min_distance", "min_distance"}};
	for (size_t k = 0; k < sizeof keyed / sizeof keyed[0]; ++k)
		if (ssJsonRead_Number(item, keyed[k][0], &r.limit)) {
			ssStr_Format(r.kind, sizeof r.kind, "%s", keyed[k][1]);
			break;
		}
	if (!r.kind[0] && ssJsonRead_Number(item, "/limit", &r.limit)) {
		if (containsWord(probe, "clearance")) ssStr_Format(r.kind, sizeof r.kind, "min_clearance");
		else if (containsWord(probe, "tipoff") || containsWord(probe, "tip_off"))
			ssStr_Format(r.kind, sizeof r.kind, "max_tipoff_rate");
		else if (containsWord(probe, "coning")) ssStr_Format(r.kind, sizeof r.kind, "max_coning");
		else if (containsWord(probe, "distance")) ssStr_Format(r.kind, sizeof r.kind, "min_distance");
	}
	if (!r.kind[0] || !isfinite(r.limit)) return;
	ssStr_Format(r.name, sizeof r.name, "%s", name ? name : r.kind);
	const char *body = ssJsonRead_String(item, "/body");
	if (body && strcmp(body, "all") != 0) ssStr_Format(r.body, sizeof r.body, "%s", body);
	/* a clearance requirement of one body pair applies to that pair's quantity only, as a
	 * body's to the body's: the pair name ("core-booster_1") takes the body's place */
	const char *pair = ssJsonRead_String(item, "/pair");
	if (pair) ssStr_Format(r.body, sizeof r.body, "%s", pair);
	ssJsonRead_Number(item, "/at", &r.at);
	lim->items[lim->count++] = r;
}

int ssReport_ReadLimits(const char *dir, ssReqLimits *lim)
{
	memset(lim, 0, sizeof *lim);
	char *p = ssPathJoin(dir, "summary.json");
	if (!p) return -1;
	struct fy_document *doc = ssJsonRead_File(p);
	free(p);
	if (!doc) return 0;
	struct fy_node *reqs = ssJsonRead_Node(ssJsonRead_Root(doc), "/requirements");
	int n = ssJsonRead_Count(reqs);
	for (int i = 0; i < n; ++i) readOneLimit(ssJsonRead_Item(reqs, i), NULL, lim);
	if (n == 0 && ssJsonRead_IsObject(ssJsonRead_Root(doc), "/requirements")) {
		/* a mapping name -> {..} */
		void *it = NULL;
		struct fy_node *v = NULL;
		while (ssJsonRead_NextKey(reqs, &it, &v)) readOneLimit(v, NULL, lim);
	}
	ssJsonRead_Free(doc);
	return 0;
}


double ssReqLimits_For(const ssReqLimits *lim, const char *kind, const char *body, const ssReqLimit **which)
{
	double best = NAN;
	if (which) *which = NULL;
	int isMin = strncmp(kind, "min_", 4) == 0;
	for (int i = 0; i < lim->count; ++i) {
		const ssReqLimit *r = &lim->items[i];
		if (strcmp(r->kind, kind) != 0) continue;
		/* a requirement on one body applies to that body's quantity only */
		if (r->body[0] && (!body || strcmp(body, r->body) != 0)) continue;
		/* the strictest: the largest minimum, the smallest maximum */
		if (isnan(best) || (isMin ? r->limit > best : r->limit < best)) {
			best = r->limit;
			if (which) *which = r;
		}
	}
	return best;
}

/* -------------------------------------------------------------- gnuplot helpers --- */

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

/* A growing text buffer. failed: a piece could not be added (out of memory), so the text
 * lacks it: the figure it belongs to is not written (figFinish), never drawn without it. */
typedef struct Buf {
	char *s;
	size_t len, cap;
	int failed;
} Buf;

static void bufAdd(Buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void bufAdd(Buf *b, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	va_list aq;
	va_copy(aq, ap);
	int n = vsnprintf(NULL, 0, fmt, aq);
	va_end(aq);
	if (n < 0) {
		va_end(ap);
		b->failed = 1;
		return;
	}
	if (SS_GROW_SIZE(b->s, b->cap, b->len + (size_t)n + 1, 1024) != 0) {
		va_end(ap);
		b->failed = 1;
		return;
	}
	vsnprintf(b->s + b->len, (size_t)n + 1, fmt, ap);
	b->len += (size_t)n;
	va_end(ap);
}

static void bufFree(Buf *b)
{
	free(b->s);
	memset(b, 0, sizeof *b);
}

/* ------------------------------------------------------------- unit conversions --- */

typedef struct Conv {
	char factor[64]; /* appended to the column expression: "*180/pi", "" */
	char label[32];
	double scale;
} Conv;

static Conv convFor(const char *unit, int preferCm)
{
	Conv c;
	c.factor[0] = 0;
	c.scale = 1.0;
	ssStr_Format(c.label, sizeof c.label, "%s", unit);
	if (strcmp(unit, "rad/s") == 0) {
		ssStr_Format(c.factor, sizeof c.factor, "*180/pi");
		c.scale = 180.0 / kPi;
		ssStr_Format(c.label, sizeof c.label, "deg/s");
	} else if (strcmp(unit, "rad/s^2") == 0 || strcmp(unit, "rad/s2") == 0) {
		ssStr_Format(c.factor, sizeof c.factor, "*180/pi");
		c.scale = 180.0 / kPi;
		ssStr_Format(c.label, sizeof c.label, "deg/s^2");
	} else if (strcmp(unit, "rad") == 0) {
		ssStr_Format(c.factor, sizeof c.factor, "*180/pi");
		c.scale = 180.0 / kPi;
		ssStr_Format(c.label, sizeof c.label, "deg");
	} else if (strcmp(unit, "m") == 0 && preferCm) {
		ssStr_Format(c.factor, sizeof c.factor, "*100");
		c.scale = 100.0;
		ssStr_Format(c.label, sizeof c.label, "cm");
	}
	return c;
}

/* The unit a sampled input was written in (summary.json sampled.<col>.in_unit) as a
 * conversion of runs.csv's SI column: the factor is the ratio of the spreads in both units
 * (the unit's scale: every unit the scenario accepts for a dispersion is a multiple of its SI
 * unit). 0 when summary.json does not say (an older folder; the axis then says SI). */
/* 1 when summary.json (doc, parsed; NULL: none) gives the sampled column's unit (c set), 0
 * when not. */
static int sampledUnitConv(struct fy_document *doc, const char *col, Conv *c)
{
	if (!doc) return 0;
	int ok = 0;
	struct fy_node *o = ssJsonRead_Node(ssJsonRead_Root(doc), "/sampled");
	void *it = NULL;
	struct fy_node *val = NULL;
	const char *key;
	while ((key = ssJsonRead_NextKey(o, &it, &val)) != NULL) {
		if (strcmp(key, col) != 0) continue;
		const char *unit = ssJsonRead_String(val, "/in_unit/unit");
		double lo = NAN, hi = NAN, ulo = NAN, uhi = NAN, m = NAN, um = NAN;
		ssJsonRead_Number(val, "/min", &lo);
		ssJsonRead_Number(val, "/max", &hi);
		ssJsonRead_Number(val, "/in_unit/min", &ulo);
		ssJsonRead_Number(val, "/in_unit/max", &uhi);
		ssJsonRead_Number(val, "/mean", &m);
		ssJsonRead_Number(val, "/in_unit/mean", &um);
		double k = hi > lo ? (uhi - ulo) / (hi - lo) : m != 0 ? um / m : NAN;
		if (unit && isfinite(k) && k > 0) {
			/* a round factor (1000 for ms, 180/pi for deg) to 1e-9 relative is written so */
			double deg = 180.0 / kPi;
			if (fabs(k / deg - 1) < 1e-9) ssStr_Format(c->factor, sizeof c->factor, "*180/pi"), k = deg;
			else if (fabs(k - 1) < 1e-12) c->factor[0] = 0, k = 1;
			else ssStr_Format(c->factor, sizeof c->factor, "*%.10g", k);
			c->scale = k;
			ssStr_Format(c->label, sizeof c->label, "%s", *unit ? unit : "1");
			ok = 1;
		}
		break;
	}
	return ok;
}

/* column("name") with the conversion factor, as a gnuplot expression. */
static const char *colx(char *buf, size_t n, const char *col, const char *factor)
{
	char q[300];
	ssStr_Format(buf, n, "(column(%s)%s)", gq(q, sizeof q, col), factor);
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

/* Series colours; red is kept for requirements and failing runs, so it is not among them. */
static const char *const kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b",
                                       "#17becf", "#e377c2", "#7f7f7f", "#bcbd22", "#393b79"};
#define PALETTE_N ((int)(sizeof kPalette / sizeof kPalette[0]))
static const char kReqColor[] = "#e41a1c";
static const char kFailColor[] = "#d62728";

/* ------------------------------------------------------- history column names ---- */
/* The figures read the history's columns by the names of the one column table
 * (sim/columns.h) that sim.c writes them with; no name or unit is spelt here. */

/* The whole name of column id ("time[s]", "rel.distance[m]", "clearance[m]"). */
static const char *histName(ssHistId id)
{
	return ssHist_Name(id);
}

/* The name of column id of owner (a body: "<body>.q[rad/s]"; a further relative pair or a
 * body pair: "rel.<a>-<b>.gap[m]", "clearance.<a>-<b>[m]"), in buf ("" when it does not fit). */
static const char *histNameOf(char *buf, size_t size, ssHistId id, const char *owner)
{
	if (!ssHist_Format(id, owner, buf, size) && size > 0) buf[0] = 0;
	return buf;
}

/* Whether name is column id of a body or of a further pair (an owner in its name), with
 * that owner in owner[size]. */
static int isColumnOf(const char *name, ssHistId id, char *owner, size_t size)
{
	const ssHistColumn *c = ssHist_Find(name, owner, size);
	return c && c->id == id && owner[0];
}

/* Bodies named by "<body>.tipoff[rad/s]" columns. */
static int findBodies(const ssCsvTable *t, char bodies[][64], int max)
{
	int n = 0;
	for (int i = 0; i < t->cols && n < max; ++i) {
		char body[128];
		if (isColumnOf(t->names[i], SS_HC_TIPOFF, body, sizeof body) && strlen(body) < 64)
			ssStr_Format(bodies[n++], 64, "%s", body);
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

/* A plugin channel ("<instance>.<channel>[unit]"): none of the table's run, relative-pair
 * and clearance columns, and not a body's. */
static int isChannel(const char *col, char bodies[][64], int nb)
{
	const ssHistColumn *c = ssHist_Find(col, NULL, 0);
	return !(c && c->scope != SS_HIST_BODY) && !isBodyColumn(col, bodies, nb);
}
/* ---------------------------------------------------------------- figure model ---- */
/*
 * A figure is built in memory before its script is written: the sources (tables) it reads,
 * and per panel the plotted values (so the axis ranges, the reduced data and the place of
 * the key are computed here, not left to gnuplot's autoscale). Each time-series source is
 * written to figures/<name>.d<k>.csv reduced to the rows the raster can show (decimate.h)
 * with the original column names, and the script reads that copy by column name; the
 * script says how to point it at the full table instead.
 */

typedef struct Ctx {
	const char *dir;
	char *figDir;
	const ssPlotOptions *opt;
	ssFigureList *figs;
	ssDiag *diag;
	int failed;
	char campaignNote[160]; /* "500 runs" / "412 of 1000 runs, interrupted" (campaigns) */
	/* dir's summary.json, parsed once for the figures that read it (a campaign's is 125 kB
	 * at 500 runs; parsing it per histogram and scatter panel was 40 % of plot's own time) */
	struct fy_document *summary;
	int summaryRead; /* 1: summary is what there is (NULL: no file) */
} Ctx;

/* dir's summary.json (NULL when it has none), read on first use; *oom set when the path
 * cannot be made. */
static struct fy_document *ctxSummary(Ctx *x, int *oom)
{
	if (!x->summaryRead) {
		char *sp = ssPathJoin(x->dir, "summary.json");
		if (!sp) {
			*oom = 1;
			return NULL;
		}
		x->summary = ssJsonRead_File(sp);
		free(sp);
		x->summaryRead = 1;
	}
	return x->summary;
}

#define MAX_SRC 20
#define MAX_Q 64
#define MAX_PANELS 4
#define MAX_USED 96
#define MAX_BODIES_PLOT 8
#define MAX_CMP 16

typedef struct Src {
	const ssCsvTable *t;
	char orig[320];  /* the full table, relative to figures/ */
	int tcol;        /* time column; -1: read in full (runs.csv: one row per run) */
	int used[MAX_USED];
	int nused;
	unsigned char *keep;
} Src;

/* One plotted value per row: clip((column a + kb * column b) * scale, lo, hi), against
 * column xcol (time when -1) times xscale. */
typedef struct Q {
	int src, a, b, xcol, y2;
	double kb, scale, lo, hi, xscale;
	int hiCol; /* column whose value (times scale) also bounds the value from above; -1 */
	int occupies; /* counts for the key placement */
} Q;

/* A point of a panel, in its display units or in fractions of its frame. */
typedef struct XY {
	double x, y;
} XY;

typedef struct Panel {
	Buf clauses;
	int nclauses, ndata;
	Buf set;          /* settings before the plot command */
	Q q[MAX_Q];
	int nq;
	int bandOf[MAX_Q]; /* q index of the other bound of a filled band, -1 */
	double extraY[16]; /* values to keep in view (display units) */
	int nExtraY;
	double hl[16];     /* horizontal lines drawn across the panel (display units) */
	int nhl;
	double vl[16];     /* vertical lines (display units) */
	int nvl;
	struct {
		char color[16];
		int dt;
		double lw;
	} vlStyle[16];
	double vlTop;      /* the vertical lines end here (graph fraction): under the key when the
	                    * key could not go in a free corner; 0 until laid out: the top */
	XY *occ;          /* extra occupied points, display units */
	int nocc, capOcc;
	int occFailed;    /* an occupied point could not be stored (out of memory) */
	int keyN, keyW;   /* entries, widest title (chars) */
	int xFixed, yFixed, y2Fixed;
	int floorZero; /* values >= 0: 1 the axis starts just below 0 (a curve at 0 stays visible
	                * above the frame), 2 exactly at 0 (histogram bars) */
	double x0, x1, y0, y1, y20, y21;
	int hasY2;
	double L, R, B, T; /* screen fractions of the plot area */
	char title[240], xlabel[200], ylabel[200], y2label[200];
	char keyAt[48];   /* chosen: "top right" ... */
} Panel;

typedef struct Fig {
	Ctx *x;
	char name[96], title[240];
	Src src[MAX_SRC];
	int nsrc;
	Panel p[MAX_PANELS];
	int np;
	Buf pre;  /* datablocks and functions, before the render loop */
	int nblocks;
} Fig;

static void panelLayout(Fig *f, int rows, int cols, int y2)
{
	const ssPlotOptions *o = f->x->opt;
	double W = o->width, H = o->height;
	int many = rows * cols > 1;
	double left = 100 / W, right = 1 - (y2 ? 80 : 25) / W, bottom = 55 / H, top = 1 - (many ? 70 : 45) / H;
	double gapY = 75 / H, gapX = 80 / W;
	double ph = (top - bottom - gapY * (rows - 1)) / rows, pw = (right - left - gapX * (cols - 1)) / cols;
	f->np = rows * cols;
	for (int r = 0; r < rows; ++r)
		for (int c = 0; c < cols; ++c) {
			Panel *p = &f->p[r * cols + c];
			p->T = top - r * (ph + gapY);
			p->B = p->T - ph;
			p->L = left + c * (pw + gapX);
			p->R = p->L + pw;
		}
}

static Fig *figNew(Ctx *x, const char *name, const char *title)
{
	Fig *f = calloc(1, sizeof *f);
	if (!f) {
		ssDiag_Add(x->diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory while making the figure '%s': not written",
		           title);
		x->failed = 1;
		return NULL;
	}
	f->x = x;
	sanitize(f->name, sizeof f->name, name);
	ssStr_Format(f->title, sizeof f->title, "%s", title);
	for (int i = 0; i < MAX_PANELS; ++i)
		for (int k = 0; k < MAX_Q; ++k) f->p[i].bandOf[k] = -1;
	panelLayout(f, 1, 1, 0);
	return f;
}

static void figFree(Fig *f)
{
	if (!f) return;
	for (int i = 0; i < MAX_PANELS; ++i) {
		bufFree(&f->p[i].clauses);
		bufFree(&f->p[i].set);
		free(f->p[i].occ);
	}
	for (int k = 0; k < f->nsrc; ++k) free(f->src[k].keep);
	bufFree(&f->pre);
	free(f);
}

static void panelLabels(Panel *p, const char *title, const char *xl, const char *yl)
{
	ssStr_Format(p->title, sizeof p->title, "%s", title ? title : "");
	ssStr_Format(p->xlabel, sizeof p->xlabel, "%s", xl ? xl : "");
	ssStr_Format(p->ylabel, sizeof p->ylabel, "%s", yl ? yl : "");
}

/* The source index of table t (added on first use). decimate: a time series (reduced copy). */
static int figSrc(Fig *f, const ssCsvTable *t, const char *orig, int decimate)
{
	for (int k = 0; k < f->nsrc; ++k)
		if (f->src[k].t == t) return k;
	if (f->nsrc >= MAX_SRC) return -1;
	Src *s = &f->src[f->nsrc];
	memset(s, 0, sizeof *s);
	s->t = t;
	ssStr_Format(s->orig, sizeof s->orig, "%s", orig);
	s->tcol = decimate ? ssCsv_Find(t, histName(SS_HC_TIME)) : -1;
	if (decimate && s->tcol < 0) return -1;
	if (s->tcol >= 0) s->used[s->nused++] = s->tcol;
	return f->nsrc++;
}

static void srcUse(Src *s, int col)
{
	for (int i = 0; i < s->nused; ++i)
		if (s->used[i] == col) return;
	if (s->nused < MAX_USED) s->used[s->nused++] = col;
}

static double qValue(const Fig *f, const Q *q, int row)
{
	const ssCsvTable *t = f->src[q->src].t;
	double v = ssCsv_At(t, row, q->a);
	if (q->b >= 0) v += q->kb * ssCsv_At(t, row, q->b);
	v *= q->scale;
	if (v < q->lo) v = q->lo;
	if (v > q->hi) v = q->hi;
	if (q->hiCol >= 0) {
		double h = ssCsv_At(t, row, q->hiCol) * q->scale;
		if (v > h) v = h;
	}
	return v;
}

static double qX(const Fig *f, const Q *q, int row)
{
	const Src *s = &f->src[q->src];
	int c = q->xcol >= 0 ? q->xcol : s->tcol;
	return c >= 0 ? ssCsv_At(s->t, row, c) * q->xscale : (double)row;
}

static void clauseAdd(Panel *p, int data, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void clauseAdd(Panel *p, int data, const char *fmt, ...)
{
	char buf[3000];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	bufAdd(&p->clauses, "%s%s", p->nclauses ? ", \\\n     " : "", buf);
	p->nclauses++;
	p->ndata += data;
}

static void keyEntry(Panel *p, const char *title)
{
	int l = (int)strlen(title);
	if (l > p->keyW) p->keyW = l;
	p->keyN++;
}

static void panelSet(Panel *p, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void panelSet(Panel *p, const char *fmt, ...)
{
	char buf[2000];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	bufAdd(&p->set, "  %s\n", buf);
}

static void occAdd(Panel *p, double x, double y)
{
	if (!isfinite(x) || !isfinite(y)) return;
	if (SS_GROW(p->occ, p->capOcc, p->nocc + 1L, 256) != 0) {
		p->occFailed = 1;
		return;
	}
	p->occ[p->nocc++] = (XY){x, y};
}

/* Registers a plotted value; returns its index or -1. */
static int qAdd(Fig *f, Panel *p, int src, int a, int b, double kb, double scale, double lo, double hi, int y2)
{
	if (src < 0 || a < 0 || p->nq >= MAX_Q) return -1;
	Q *q = &p->q[p->nq];
	q->src = src;
	q->a = a;
	q->b = b;
	q->kb = kb;
	q->scale = scale;
	q->lo = lo;
	q->hi = hi;
	q->y2 = y2;
	q->xcol = -1;
	q->xscale = 1;
	q->hiCol = -1;
	q->occupies = 1;
	srcUse(&f->src[src], a);
	if (b >= 0) srcUse(&f->src[src], b);
	if (y2) p->hasY2 = 1;
	return p->nq++;
}

typedef struct Style {
	const char *color;
	double lw;
	int dt;           /* dash type, 0 solid */
	const char *with; /* "lines" (default), "points pt 7 ps 0.6" ... */
} Style;

/* A time series "source: column" with a conversion. Returns 1 when it has data. */
static int series(Fig *f, Panel *p, const ssCsvTable *t, const char *orig, const char *col, const Conv *cv,
                  const char *title, Style st, int y2)
{
	if (!hasData(t, col)) return 0;
	int src = figSrc(f, t, orig, 1);
	int c = ssCsv_Find(t, col);
	if (qAdd(f, p, src, c, -1, 0, cv->scale, -HUGE_VAL, HUGE_VAL, y2) < 0) return 0;
	char y[400], tt[300], dt[16] = "";
	if (st.dt) ssStr_Format(dt, sizeof dt, " dt %d", st.dt);
	clauseAdd(p, 1, "d%d using (column(\"%s\")):%s%s with %s lw %.3g lc rgb \"%s\"%s title %s", src, histName(SS_HC_TIME),
	          colx(y, sizeof y, col, cv->factor), y2 ? " axes x1y2" : "", st.with ? st.with : "lines",
	          st.lw > 0 ? st.lw : 2, st.color, dt, gq(tt, sizeof tt, title));
	keyEntry(p, title);
	return 1;
}

/* A band between two columns (or expressions a + kb b) of one source: a light fill with an
 * outline of the same colour, so overlapping bands stay readable. */
static int band(Fig *f, Panel *p, const ssCsvTable *t, const char *orig, const char *loA, const char *loB, double kbLo,
                const char *hiA, const char *hiB, double kbHi, const Conv *cv, double clipLo, double clipHi,
                const char *clipHiCol, const char *title, const char *color, int dt, int fill)
{
	if (!hasData(t, loA) || !hasData(t, hiA)) return 0;
	int src = figSrc(f, t, orig, 1);
	int la = ssCsv_Find(t, loA), lb = loB ? ssCsv_Find(t, loB) : -1, ha = ssCsv_Find(t, hiA),
	    hb = hiB ? ssCsv_Find(t, hiB) : -1;
	int q1 = qAdd(f, p, src, la, lb, kbLo, cv->scale, clipLo, clipHi, 0);
	int q2 = qAdd(f, p, src, ha, hb, kbHi, cv->scale, clipLo, clipHi, 0);
	if (q1 < 0 || q2 < 0) return 0;
	int hc = clipHiCol ? ssCsv_Find(t, clipHiCol) : -1;
	if (hc >= 0) {
		p->q[q1].hiCol = p->q[q2].hiCol = hc;
		srcUse(&f->src[src], hc);
	}
	if (fill) {
		p->bandOf[q1] = q2;
		p->bandOf[q2] = q1;
	}
	char e1[1200], e2[1200], qa[300], qb[300], tt[300], lo[40], hi[400];
	ssStr_Format(lo, sizeof lo, "%.10g", isfinite(clipLo) ? clipLo : -1e300);
	ssStr_Format(hi, sizeof hi, "%.10g", isfinite(clipHi) ? clipHi : 1e300);
	if (hc >= 0) {
		char qh[300];
		ssStr_Format(hi, sizeof hi, "column(%s)%s", gq(qh, sizeof qh, clipHiCol), cv->factor);
	}
	if (lb >= 0)
		ssStr_Format(e1, sizeof e1, "(clip((column(%s) + %.10g*column(%s))%s, %s, %s))", gq(qa, sizeof qa, loA), kbLo,
		     gq(qb, sizeof qb, loB), cv->factor, lo, hi);
	else
		ssStr_Format(e1, sizeof e1, "(clip(column(%s)%s, %s, %s))", gq(qa, sizeof qa, loA), cv->factor, lo, hi);
	if (hb >= 0)
		ssStr_Format(e2, sizeof e2, "(clip((column(%s) + %.10g*column(%s))%s, %s, %s))", gq(qa, sizeof qa, hiA), kbHi,
		     gq(qb, sizeof qb, hiB), cv->factor, lo, hi);
	else
		ssStr_Format(e2, sizeof e2, "(clip(column(%s)%s, %s, %s))", gq(qa, sizeof qa, hiA), cv->factor, lo, hi);
	char dts[16] = "";
	if (dt) ssStr_Format(dts, sizeof dts, " dt %d", dt);
	if (fill) {
		clauseAdd(p, 1, "d%d using (column(\"%s\")):%s:%s with filledcurves fc rgb \"%s\" fs transparent solid 0.15 noborder notitle",
		          src, histName(SS_HC_TIME), e1, e2, color);
	}
	clauseAdd(p, 1, "d%d using (column(\"%s\")):%s with lines lw 1.5 lc rgb \"%s\"%s title %s", src, histName(SS_HC_TIME), e1,
	          color, dts, gq(tt, sizeof tt, title));
	clauseAdd(p, 1, "d%d using (column(\"%s\")):%s with lines lw 1.5 lc rgb \"%s\"%s notitle", src, histName(SS_HC_TIME), e2,
	          color, dts);
	keyEntry(p, title);
	return 1;
}

/* A requirement as a horizontal line, its value and unit in the key. */
static void hline(Panel *p, double valueDisplay, const char *color, int dt, const char *title)
{
	if (!isfinite(valueDisplay)) return;
	char tt[300];
	clauseAdd(p, 0, "%.10g with lines lw 2 dt %d lc rgb \"%s\" title %s", valueDisplay, dt, color,
	          gq(tt, sizeof tt, title));
	if (p->nExtraY < 16) p->extraY[p->nExtraY++] = valueDisplay;
	keyEntry(p, title);
	if (p->nhl < 16) p->hl[p->nhl++] = valueDisplay;
}

/* A vertical line across the panel: kept for the layout (it may have to end under the key,
 * figFinish draws it), or drawn at once to the top when the panel holds 16 already. */
static void vlineAdd(Panel *p, double xDisplay, const char *color, int dt, double lw)
{
	if (p->nvl < 16) {
		ssStr_Format(p->vlStyle[p->nvl].color, sizeof p->vlStyle[p->nvl].color, "%s", color);
		p->vlStyle[p->nvl].dt = dt;
		p->vlStyle[p->nvl].lw = lw;
		p->vl[p->nvl++] = xDisplay;
		return;
	}
	panelSet(p, "set arrow from first %.10g, graph 0 to first %.10g, graph 1 nohead lw %g dt %d lc rgb \"%s\" front",
	         xDisplay, xDisplay, lw, dt, color);
}

/* A vertical line at x (display units), named in the key. */
static void vline(Panel *p, double xDisplay, const char *color, int dt, const char *title)
{
	if (!isfinite(xDisplay)) return;
	char tt[300];
	vlineAdd(p, xDisplay, color, dt, 2);
	clauseAdd(p, 0, "NaN with lines lw 2 dt %d lc rgb \"%s\" title %s", dt, color, gq(tt, sizeof tt, title));
	keyEntry(p, title);
}

/* A vertical line at x without a key entry (the pair of a named one). */
static void vlineUntitled(Panel *p, double xDisplay, const char *color, int dt)
{
	if (!isfinite(xDisplay)) return;
	vlineAdd(p, xDisplay, color, dt, 1.5);
}

/* A marked point (display units) named in the key, through an inline data block. */
static void point(Fig *f, Panel *p, double x, double y, const char *pt, const char *color, const char *title)
{
	if (!isfinite(x) || !isfinite(y)) return;
	int k = f->nblocks++;
	bufAdd(&f->pre, "$point%d << EOD\nx,y\n%.10g,%.10g\nEOD\n", k, x, y);
	char tt[300];
	clauseAdd(p, 0, "$point%d using 1:2 with points %s lc rgb \"%s\" title %s", k, pt, color, gq(tt, sizeof tt, title));
	if (p->nExtraY < 16) p->extraY[p->nExtraY++] = y;
	keyEntry(p, title);
	occAdd(p, x, y);
}

/* Pixels of a panel's plot area. */
static int panelColumns(const Fig *f, const Panel *p)
{
	int c = (int)lround((p->R - p->L) * f->x->opt->width);
	return c < 1 ? 1 : c;
}

static void qRange(const Fig *f, const Panel *p, int y2, double x0, double x1, double *lo, double *hi)
{
	for (int k = 0; k < p->nq; ++k) {
		const Q *q = &p->q[k];
		if (q->y2 != y2) continue;
		const ssCsvTable *t = f->src[q->src].t;
		for (int r = 0; r < t->rows; ++r) {
			double xv = qX(f, q, r), v = qValue(f, q, r);
			if (!isfinite(v) || !isfinite(xv)) continue;
			if (p->xFixed && (xv < x0 || xv > x1)) continue;
			if (v < *lo) *lo = v;
			if (v > *hi) *hi = v;
		}
	}
}

static void padRange(double *lo, double *hi, int floorZero)
{
	if (!(*lo <= *hi)) {
		*lo = 0;
		*hi = 1;
		return;
	}
	double span = *hi - *lo;
	if (!(span > 1e-12 * fmax(fabs(*lo), fabs(*hi)))) {
		span = fabs(*hi) > 0 ? 0.2 * fabs(*hi) : 1.0;
		*lo -= span / 2;
		*hi += span / 2;
		if (floorZero && *lo < 0 && *hi - span / 2 >= 0) *lo = 0;
		return;
	}
	int zero = floorZero && *lo >= 0;
	if (!zero) *lo -= 0.05 * span;
	else *lo = floorZero == 2 ? 0 : -0.02 * (*hi - 0);
	*hi += 0.05 * span;
}

/* Counts occupied points inside the normalised box [bx0, bx1] x [by0, by1] of a panel. */
typedef struct Occ {
	XY *pts;
	int n, cap;
	int failed; /* a point could not be stored: the key could be placed over data */
} Occ;

static void occPush(Occ *o, double x, double y)
{
	if (!isfinite(x) || !isfinite(y)) return;
	if (SS_GROW(o->pts, o->cap, o->n + 1L, 1024) != 0) {
		o->failed = 1;
		return;
	}
	o->pts[o->n++] = (XY){x, y};
}

static long occCount(const Occ *o, double bx0, double bx1, double by0, double by1)
{
	long c = 0;
	for (int i = 0; i < o->n; ++i) {
		double x = o->pts[i].x, y = o->pts[i].y;
		if (x >= bx0 && x <= bx1 && y >= by0 && y <= by1) ++c;
	}
	return c;
}

/* Axis ranges, reduced rows, and the key corner of one panel. Returns 0, or -1 when memory
 * ran out for the reduction of the curves or the key placement: the figure is then not
 * written (a curve reduced to nothing, or a key over the data, would mislead). */
static int panelLayoutData(Fig *f, Panel *p)
{
	const ssPlotOptions *o = f->x->opt;
	/* x range: the sources' extent (time series end to end) */
	if (!p->xFixed) {
		double lo = HUGE_VAL, hi = -HUGE_VAL;
		for (int k = 0; k < p->nq; ++k) {
			const Q *q = &p->q[k];
			const ssCsvTable *t = f->src[q->src].t;
			for (int r = 0; r < t->rows; ++r) {
				double xv = qX(f, q, r);
				/* a time series spans its whole time column (a curve that starts later, such
				 * as the coning angle once a stage spins, keeps the run's time axis) */
				if (!isfinite(xv) || (f->src[q->src].tcol < 0 && !isfinite(qValue(f, q, r)))) continue;
				if (xv < lo) lo = xv;
				if (xv > hi) hi = xv;
			}
		}
		for (int i = 0; i < p->nocc; ++i) {
			lo = fmin(lo, p->occ[i].x);
			hi = fmax(hi, p->occ[i].x);
		}
		if (!(lo < hi)) {
			double c = isfinite(lo) ? lo : 0;
			lo = c - 0.5;
			hi = c + 0.5;
		}
		p->x0 = lo;
		p->x1 = hi;
	}
	/* y ranges */
	if (!p->yFixed) {
		double lo = HUGE_VAL, hi = -HUGE_VAL;
		qRange(f, p, 0, p->x0, p->x1, &lo, &hi);
		for (int i = 0; i < p->nExtraY; ++i) {
			lo = fmin(lo, p->extraY[i]);
			hi = fmax(hi, p->extraY[i]);
		}
		for (int i = 0; i < p->nocc; ++i) {
			lo = fmin(lo, p->occ[i].y);
			hi = fmax(hi, p->occ[i].y);
		}
		double dataLo = HUGE_VAL, dataHi = -HUGE_VAL;
		qRange(f, p, 0, p->x0, p->x1, &dataLo, &dataHi);
		if (dataLo <= dataHi && fmax(fabs(dataLo), fabs(dataHi)) < kRoundOff && p->nExtraY == 0 && p->nocc == 0) {
			/* round-off around zero (a roll angle of 1e-31 deg): a frame of +-1 shows it as
			 * the zero it is, instead of an axis of 1e-31 that reads as a real motion */
			lo = -1;
			hi = 1;
			clauseAdd(p, 0, "NaN with lines lc rgb \"#ffffff\" title \"zero to round-off (every |value| < 1e-9)\"");
			keyEntry(p, "zero to round-off (every |value| < 1e-9)");
		} else {
			padRange(&lo, &hi, p->floorZero);
		}
		p->y0 = lo;
		p->y1 = hi;
	}
	if (p->hasY2 && !p->y2Fixed) {
		double lo = HUGE_VAL, hi = -HUGE_VAL;
		qRange(f, p, 1, p->x0, p->x1, &lo, &hi);
		padRange(&lo, &hi, 0);
		p->y20 = lo;
		p->y21 = hi;
	}
	/* reduced rows of every time-series source, for this panel's raster: the min and max
	 * of every pixel column, then what a quarter pixel can tell apart */
	int cols = panelColumns(f, p), prow = (int)lround((p->T - p->B) * o->height);
	for (int s = 0; s < f->nsrc; ++s) {
		Src *src = &f->src[s];
		if (src->tcol < 0) continue;
		long n = src->t->rows;
		size_t nn = (size_t)(n > 0 ? n : 1);
		if (!src->keep) src->keep = calloc(nn, 1);
		unsigned char *cand = calloc(nn, 1);
		double *xs = malloc(nn * sizeof *xs);
		double **ys = calloc(MAX_Q, sizeof *ys);
		double ylo[MAX_Q], yhi[MAX_Q];
		int ny = 0;
		int oom = !src->keep || !xs || !ys || !cand;
		if (!oom)
			for (long r = 0; r < n; ++r) xs[r] = ssCsv_At(src->t, (int)r, src->tcol);
		for (int k = 0; k < p->nq && !oom; ++k) {
			if (p->q[k].src != s) continue;
			double *y = malloc(nn * sizeof *y);
			if (!y) {
				oom = 1;
				break;
			}
			for (long r = 0; r < n; ++r) y[r] = qValue(f, &p->q[k], (int)r);
			ylo[ny] = p->q[k].y2 ? p->y20 : p->y0;
			yhi[ny] = p->q[k].y2 ? p->y21 : p->y1;
			ys[ny++] = y;
		}
		if (ny > 0 && !oom) {
			ssDecimate_MinMax(xs, (const double *const *)ys, ny, n, p->x0, p->x1, cols, cand);
			oom = ssDecimate_Simplify(xs, (const double *const *)ys, ylo, yhi, ny, n, p->x0, p->x1, cols, prow,
			                          kReduceTolPx, cand, src->keep) < 0;
		}
		for (int k = 0; k < ny; ++k) free(ys[k]);
		free(ys);
		free(xs);
		free(cand);
		if (oom) return -1;
	}
	/* the key: the first corner free of data, else room made above the data */
	if (p->keyN == 0) {
		ssStr_Format(p->keyAt, sizeof p->keyAt, "none");
		return 0;
	}
	Occ occ = {0};
	double xs = p->x1 - p->x0, ys = p->y1 - p->y0, y2s = p->y21 - p->y20;
	for (int k = 0; k < p->nq; ++k) {
		const Q *q = &p->q[k];
		const Src *src = &f->src[q->src];
		double y0 = q->y2 ? p->y20 : p->y0, span = q->y2 ? y2s : ys;
		const Q *other = p->bandOf[k] >= 0 ? &p->q[p->bandOf[k]] : NULL;
		for (int r = 0; r < src->t->rows; ++r) {
			if (src->keep && !src->keep[r]) continue;
			double nx = (qX(f, q, r) - p->x0) / xs, v = qValue(f, q, r);
			occPush(&occ, nx, (v - y0) / span);
			if (other && k < p->bandOf[k]) {
				double w = qValue(f, other, r);
				for (int j = 1; j < 8; ++j) occPush(&occ, nx, (v + (w - v) * j / 8.0 - y0) / span);
			}
		}
	}
	for (int i = 0; i < p->nocc; ++i)
		occPush(&occ, (p->occ[i].x - p->x0) / xs, (p->occ[i].y - p->y0) / ys);
	for (int i = 0; i < p->nhl; ++i)
		for (int j = 0; j <= 100; ++j) occPush(&occ, j / 100.0, (p->hl[i] - p->y0) / ys);
	for (int i = 0; i < p->nvl; ++i)
		for (int j = 0; j <= 100; ++j) occPush(&occ, (p->vl[i] - p->x0) / xs, j / 100.0);
	double pw = (p->R - p->L) * o->width, ph = (p->T - p->B) * o->height;
	/* gnuplot sizes the key from its own estimate of a character, not the text drawn: for
	 * pngcairo sans 11 about 9.8 px a character (measured: 55 characters, a 537 px box),
	 * 17 px a line */
	double kw = (9.8 * p->keyW + 20.0) / pw + 0.02, kh = (17.0 * p->keyN + 4.0) / ph + 0.02;
	static const char *const corner[4] = {"top right", "top left", "bottom right", "bottom left"};
	int chosen = -1;
	if (kw < 0.9 && kh < 0.9)
		for (int c = 0; c < 4 && chosen < 0; ++c) {
			double bx0 = (c % 2 == 0) ? 1 - kw : 0, by0 = c < 2 ? 1 - kh : 0;
			if (occCount(&occ, bx0, bx0 + kw, by0, by0 + kh) == 0) chosen = c;
		}
	if (chosen < 0) {
		/* make room on top: the data stay below 1 - kh */
		double grow = kh + 0.03 < 0.6 ? kh + 0.03 : 0.6;
		if (!p->yFixed) p->y1 = p->y0 + (p->y1 - p->y0) / (1 - grow);
		if (p->hasY2 && !p->y2Fixed) p->y21 = p->y20 + (p->y21 - p->y20) / (1 - grow);
		/* a vertical line (a limit, a percentile) spans every height: it ends under the
		 * key, which would otherwise hide its top (the key is opaque) */
		p->vlTop = 1 - kh - 0.01;
		chosen = 0;
	}
	ssStr_Format(p->keyAt, sizeof p->keyAt, "%s", corner[chosen]);
	free(occ.pts);
	return occ.failed ? -1 : 0;
}

static int writeData(Fig *f, int s)
{
	Src *src = &f->src[s];
	char file[160];
	ssStr_Format(file, sizeof file, "%s.d%d.csv", f->name, s);
	char *path = ssPathJoin(f->x->figDir, file);
	if (!path) return -1;
	ssAtomicFile af;
	FILE *fp = ssAtomic_Open(&af, path);
	free(path);
	if (!fp) return -1;
	for (int i = 0; i < src->nused; ++i) {
		const char *nm = src->t->names[src->used[i]];
		int quote = strchr(nm, ',') != NULL;
		fprintf(fp, "%s%s%s%s", i ? "," : "", quote ? "\"" : "", nm, quote ? "\"" : "");
	}
	fputc('\n', fp);
	for (int r = 0; r < src->t->rows; ++r) {
		if (src->keep && !src->keep[r]) continue;
		if (src->tcol < 0) {
			/* one row per run: only the successful runs with every value the figure uses
			 * (an undefined point splits gnuplot's `smooth frequency` sums into pieces) */
			int skip = !ssRunStats_RowOk(src->t, r);
			for (int i = 0; i < src->nused && !skip; ++i) skip = !isfinite(ssCsv_At(src->t, r, src->used[i]));
			if (skip) continue;
		}
		for (int i = 0; i < src->nused; ++i) {
			double v = ssCsv_At(src->t, r, src->used[i]);
			if (i) fputc(',', fp);
			if (isnan(v)) fputs("NaN", fp);
			else fprintf(fp, "%.10g", v);
		}
		fputc('\n', fp);
	}
	if (ferror(fp)) {
		ssAtomic_Abort(&af);
		return -1;
	}
	return ssAtomic_Commit(&af);
}

/* Writes the data files and the script; adds the figure to the list. A figure without
 * data is dropped. Frees f. */
static void figFinish(Fig *f)
{
	if (!f) return;
	Ctx *x = f->x;
	int data = 0;
	for (int i = 0; i < f->np; ++i) data += f->p[i].ndata;
	if (data == 0) {
		figFree(f);
		return;
	}
	/* out of memory anywhere in the figure (its script text, the reduction of its curves,
	 * the key placement): an error for this figure, never a figure drawn without a part */
	int oom = f->pre.failed;
	for (int i = 0; i < f->np; ++i)
		oom |= f->p[i].clauses.failed || f->p[i].set.failed || f->p[i].occFailed || panelLayoutData(f, &f->p[i]) != 0;
	if (oom) {
		ssDiag_Add(x->diag, SS_DIAG_ERROR, NULL, 0, 0, NULL,
		           "%s/%s.gp: out of memory while making the figure '%s': not written", x->figDir, f->name, f->title);
		x->failed = 1;
		figFree(f);
		return;
	}
	int err = 0;
	for (int s = 0; s < f->nsrc && !err; ++s) err = writeData(f, s) != 0;
	char file[128];
	ssStr_Format(file, sizeof file, "%s.gp", f->name);
	char *path = ssPathJoin(x->figDir, file);
	ssAtomicFile af;
	FILE *fp = !err && path ? ssAtomic_Open(&af, path) : NULL;
	free(path);
	if (!fp) {
		ssDiag_Add(x->diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s/%s: cannot write: %s", x->figDir, file, strerror(errno));
		x->failed = 1;
		figFree(f);
		return;
	}
	const ssPlotOptions *o = x->opt;
	char b1[400], b2[300], b3[300];
	fprintf(fp,
	        "# stagesep figure: %s\n"
	        "# Written by `stagesep plot`; edit freely. Re-render in this folder with\n"
	        "#   gnuplot %s.gp      (or sh render.sh for every figure)\n"
	        "# Data are read by column name (\"name[unit]\", SI); units are converted in the\n"
	        "# `using` expressions (rad -> deg: *180/pi; m -> cm: *100).\n",
	        f->title, f->name);
	for (int s = 0; s < f->nsrc; ++s) {
		if (f->src[s].tcol >= 0)
			fprintf(fp,
			        "# d%d: the rows of %s this %d-pixel-wide figure can show (first, last, min and max of\n"
			        "# every pixel column of every curve); set d%d = \"%s\" to read every row.\n"
			        "d%d = \"%s.d%d.csv\"\n",
			        s, f->src[s].orig, panelColumns(f, &f->p[0]), s, f->src[s].orig, s, f->name, s);
		else
			fprintf(fp,
			        "# d%d: the columns of %s this figure uses, every row; set d%d = \"%s\" to read the\n"
			        "# whole table.\n"
			        "d%d = \"%s.d%d.csv\"\n",
			        s, f->src[s].orig, s, f->src[s].orig, s, f->name, s);
	}
	fprintf(fp, "clip(v, lo, hi) = v < lo ? lo : (v > hi ? hi : v)\n");
	if (f->pre.s) fputs(f->pre.s, fp);
	fprintf(fp, "do for [fmt in \"%s\"] {\n  reset\n", o->svg ? "png svg" : "png");
	fprintf(fp,
	        "  if (fmt eq \"png\") {\n"
	        "    set terminal pngcairo size %d,%d noenhanced font \"sans,11\"\n"
	        "    set output \"%s.png\"\n"
	        "  } else {\n"
	        "    set terminal svg size %d,%d dynamic noenhanced font \"sans,11\"\n"
	        "    set output \"%s.svg\"\n"
	        "  }\n"
	        "  set datafile separator \",\"\n"
	        "  set datafile columnheaders\n"
	        "  set style fill transparent solid 0.35 noborder\n",
	        o->width, o->height, f->name, o->width, o->height, f->name);
	if (f->np > 1) fprintf(fp, "  set multiplot title %s\n", gq(b1, sizeof b1, f->title));
	for (int i = 0; i < f->np; ++i) {
		Panel *p = &f->p[i];
		if (p->nclauses == 0) continue;
		fprintf(fp, "  # ---- panel %d\n", i + 1);
		if (f->np == 1) fprintf(fp, "  set title %s\n", gq(b1, sizeof b1, f->title));
		else fprintf(fp, "  set title %s\n", gq(b1, sizeof b1, p->title));
		fprintf(fp, "  set xlabel %s\n  set ylabel %s\n", gq(b2, sizeof b2, p->xlabel), gq(b3, sizeof b3, p->ylabel));
		fprintf(fp,
		        "  set lmargin at screen %.4f\n  set rmargin at screen %.4f\n"
		        "  set bmargin at screen %.4f\n  set tmargin at screen %.4f\n",
		        p->L, p->R, p->B, p->T);
		fprintf(fp, "  set xrange [%.10g:%.10g]\n  set yrange [%.10g:%.10g]\n", p->x0, p->x1, p->y0, p->y1);
		if (p->hasY2)
			fprintf(fp, "  set y2range [%.10g:%.10g]\n  set y2tics\n  set ytics nomirror\n  set y2label %s\n", p->y20,
			        p->y21, gq(b2, sizeof b2, p->y2label));
		fprintf(fp, "  set grid\n");
		if (strcmp(p->keyAt, "none") == 0) fprintf(fp, "  unset key\n");
		else fprintf(fp, "  set key inside %s Left reverse box opaque samplen 3\n", p->keyAt);
		for (int k = 0; k < p->nvl; ++k)
			fprintf(fp,
			        "  set arrow from first %.10g, graph 0 to first %.10g, graph %.4g nohead lw %g dt %d lc rgb \"%s\" front\n",
			        p->vl[k], p->vl[k], p->vlTop > 0 ? p->vlTop : 1.0, p->vlStyle[k].lw, p->vlStyle[k].dt,
			        p->vlStyle[k].color);
		if (p->set.s) fputs(p->set.s, fp);
		fprintf(fp, "  plot %s\n", p->clauses.s);
		fprintf(fp, "  unset arrow\n  unset label\n  unset y2tics\n  unset y2label\n  set ytics mirror\n"
		            "  set xtics autofreq\n  set format x\n");
	}
	if (f->np > 1) fprintf(fp, "  unset multiplot\n");
	fprintf(fp, "  unset output\n}\n");
	if (ssAtomic_Commit(&af) != 0 || !figAdd(x->figs, f->name, f->title)) {
		ssDiag_Add(x->diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s/%s: cannot write: %s", x->figDir, file, strerror(errno));
		x->failed = 1;
	}
	figFree(f);
}

/* The y range of a clearance figure zoomed on the limit: from below the lowest of the
 * minimum and the limit to a few times that distance above, so the margin fills the frame. */
static void zoomOnLimit(Panel *p, double minDisplay, double limitDisplay)
{
	double lo = fmin(minDisplay, limitDisplay), hi = fmax(minDisplay, limitDisplay);
	double d = fmax(hi - lo, fmax(0.25 * fabs(limitDisplay), 0.5));
	p->yFixed = 1;
	p->y0 = lo - d;
	p->y1 = hi + 2 * d;
}

/* The zoomed panel's time axis: the interval in which column col (times scale) is inside
 * the zoomed y range (zoomOnLimit's top), with a margin, so the approach to the limit fills
 * the panel instead of a corner of the whole run (paper_cold: the clearance is near its
 * limit in the first 0.5 s of 2 s). Returns 1 and the interval when it is under 80 % of
 * the run, 0 otherwise (the whole run is kept). */
static int zoomTimeWindow(const ssCsvTable *t, int col, double scale, double minDisplay, double limitDisplay,
                          double *t0, double *t1)
{
	int tc = ssCsv_Find(t, histName(SS_HC_TIME));
	if (tc < 0 || col < 0 || t->rows < 2) return 0;
	double lo = fmin(minDisplay, limitDisplay), hi = fmax(minDisplay, limitDisplay);
	double top = hi + 2 * fmax(hi - lo, fmax(0.25 * fabs(limitDisplay), 0.5));
	double a = HUGE_VAL, b = -HUGE_VAL;
	for (int r = 0; r < t->rows; ++r) {
		double v = ssCsv_At(t, r, col) * scale, tt = ssCsv_At(t, r, tc);
		if (isfinite(v) && isfinite(tt) && v <= top) a = fmin(a, tt), b = fmax(b, tt);
	}
	double ts = ssCsv_At(t, 0, tc), te = ssCsv_At(t, t->rows - 1, tc), run = te - ts;
	if (!(b >= a) || !(run > 0)) return 0;
	double pad = fmax(0.1 * (b - a), 0.02 * run);
	*t0 = fmax(ts, a - pad);
	*t1 = fmin(te, b + pad);
	return *t1 - *t0 < 0.8 * run && *t1 > *t0;
}

/* ------------------------------------------------------------------ single run ---- */

static Style sty(int colorIndex, int dt)
{
	Style s = {kPalette[colorIndex % PALETTE_N], 2, dt, NULL};
	return s;
}

/* Requirement lines of one quantity grouped by limit: requirements with equal limits on
 * several bodies (or pairs) are one line whose key entry names them all (two lines drawn on
 * one another would show one colour and hide the other's label). */
typedef struct LimitLine {
	double v;          /* display units */
	int every;         /* a requirement without a body (or pair): it applies to all shown */
	int nwho, colour;  /* bodies named, the colour index of the (first) one */
	char who[200];     /* "booster_1, booster_2" */
	char names[200];   /* the requirements' names, "clearance_1, clearance_2" */
} LimitLine;

static void limitLineAdd(LimitLine *g, int *ng, int max, double v, const char *who, int colour, const char *name)
{
	int k = 0;
	while (k < *ng && g[k].v != v) ++k;
	if (k == *ng) {
		if (*ng >= max) return;
		memset(&g[k], 0, sizeof g[k]);
		g[k].v = v;
		g[k].colour = colour;
		++*ng;
	}
	if (!who || !who[0]) g[k].every = 1;
	else if (!strstr(g[k].who, who)) {
		size_t n = strlen(g[k].who);
		ssStr_Format(g[k].who + n, sizeof g[k].who - n, "%s%s", n ? ", " : "", who);
		g[k].nwho++;
	}
	if (name && name[0]) {
		size_t n = strlen(g[k].names);
		ssStr_Format(g[k].names + n, sizeof g[k].names - n, "%s%s", n ? ", " : "", name);
	}
}

/* The requirement line(s) of a per-body quantity on a figure that shows the given bodies:
 * only the requirements that apply to one of them, named with the body when it is one. */
static void bodyLimitLines(Panel *p, const ssReqLimits *lim, const char *kind, char bodies[][64], int nb,
                           const Conv *cv, const char *what)
{
	/* every stage shown under the same limit: one line */
	if (nb > 1) {
		double v0 = ssReqLimits_For(lim, kind, bodies[0], NULL);
		int same = isfinite(v0);
		for (int b = 1; b < nb && same; ++b) same = ssReqLimits_For(lim, kind, bodies[b], NULL) == v0;
		if (same) {
			char tt[240];
			ssStr_Format(tt, sizeof tt, "requirement on every stage: %s <= %.4g %s", what, v0 * cv->scale, cv->label);
			hline(p, v0 * cv->scale, kReqColor, 2, tt);
			return;
		}
	}
	LimitLine g[SS_MAX_REQ_LIMITS];
	int ng = 0;
	for (int i = 0; i < lim->count; ++i) {
		const ssReqLimit *r = &lim->items[i];
		if (strcmp(r->kind, kind) != 0) continue;
		int applies = !r->body[0];
		int colour = 0;
		for (int b = 0; b < nb; ++b)
			if (r->body[0] && strcmp(r->body, bodies[b]) == 0) {
				applies = 1;
				colour = b;
			}
		if (applies) limitLineAdd(g, &ng, SS_MAX_REQ_LIMITS, r->limit * cv->scale, r->body, colour, r->name);
	}
	for (int k = 0; k < ng; ++k) {
		char tt[320];
		if (g[k].every || g[k].nwho == 0 || nb == 1)
			ssStr_Format(tt, sizeof tt, "requirement: %s <= %.4g %s", what, g[k].v, cv->label);
		else
			ssStr_Format(tt, sizeof tt, "requirement on %s: %s <= %.4g %s", g[k].who, what, g[k].v, cv->label);
		/* a requirement on one body of several is drawn in that body's colour */
		int own = !g[k].every && g[k].nwho == 1 && nb > 1;
		hline(p, g[k].v, own ? kPalette[g[k].colour % PALETTE_N] : kReqColor, 2, tt);
	}
}

/* Whether two columns draw the same curve: equal to a thousandth of the larger magnitude
 * at every row (under one pixel of a frame that holds them both: a 600-pixel frame is at
 * least that magnitude high), or both zero to round-off (kRoundOff in the display unit,
 * scale: SI to display), empty at the same rows. */
static int sameCurve(const ssCsvTable *t, int a, int b, double scale)
{
	if (a < 0 || b < 0) return 0;
	double lo, hi, m = 0;
	if (ssCsv_Range(t, a, &lo, &hi) > 0) m = fmax(m, fmax(fabs(lo), fabs(hi)));
	if (ssCsv_Range(t, b, &lo, &hi) > 0) m = fmax(m, fmax(fabs(lo), fabs(hi)));
	double tol = fmax(1e-3 * m, kRoundOff / fabs(scale));
	for (int r = 0; r < t->rows; ++r) {
		double va = ssCsv_At(t, r, a), vb = ssCsv_At(t, r, b);
		if (isnan(va) != isnan(vb)) return 0;
		if (!isnan(va) && !(fabs(va - vb) <= tol)) return 0;
	}
	return 1;
}

/* One curve per body of the body column id (SS_HC_TIPOFF: <body>.tipoff[rad/s]), in the body's colour. A
 * curve that coincides with an earlier body's is drawn dashed over it and says so in the
 * key ("booster_2 (same curve as booster_1)"): a solid line on top would hide the other
 * body's. notSpinning: the quantity is the coning angle, empty where a body does not spin:
 * a body with no value at all gets a key entry saying it is not applicable, one with gaps
 * a note naming it. */
static void bodySeries(Fig *f, Panel *p, const ssCsvTable *t, const char *file, ssHistId id, char bodies[][64],
                       int nb, const Conv *cv, int notSpinning)
{
	char gaps[256] = "";
	for (int b = 0; b < nb; ++b) {
		char col[96];
		histNameOf(col, sizeof col, id, bodies[b]);
		int c = ssCsv_Find(t, col);
		if (c < 0) continue;
		if (!hasData(t, col)) {
			if (notSpinning) {
				char note[160];
				ssStr_Format(note, sizeof note, "%s: not applicable, does not spin", bodies[b]);
				char tq[200];
				clauseAdd(p, 0, "NaN with lines lc rgb \"#ffffff\" title %s", gq(tq, sizeof tq, note));
				keyEntry(p, note);
			}
			continue;
		}
		int same = -1;
		for (int a = 0; a < b && same < 0; ++a) {
			char ca[96];
			histNameOf(ca, sizeof ca, id, bodies[a]);
			if (hasData(t, ca) && sameCurve(t, ssCsv_Find(t, ca), c, cv->scale)) same = a;
		}
		char title[160];
		if (same >= 0) ssStr_Format(title, sizeof title, "%s (same curve as %s)", bodies[b], bodies[same]);
		else ssStr_Format(title, sizeof title, "%s", bodies[b]);
		series(f, p, t, file, col, cv, title, sty(b, same >= 0 ? 2 : 0), 0);
		if (notSpinning)
			for (int r = 0; r < t->rows; ++r)
				if (isnan(ssCsv_At(t, r, c))) {
					size_t n = strlen(gaps);
					ssStr_Format(gaps + n, sizeof gaps - n, "%s%s", n ? ", " : "", bodies[b]);
					break;
				}
	}
	if (gaps[0]) {
		/* empty cells: the stage does not spin then, coning is not defined (docs/results.md) */
		char note[320], tq[360];
		ssStr_Format(note, sizeof note, "no line where %s does not spin: coning not applicable", gaps);
		clauseAdd(p, 0, "NaN with lines lc rgb \"#ffffff\" title %s", gq(tq, sizeof tq, note));
		keyEntry(p, note);
	}
}

/* Channels that act only briefly (pyrotechnic pulses, a spring stroke): nonzero over less
 * than 10 % of the run.
 * Returns 1 with the window [w0, w1] (s) that holds all of them. */
static int pulseWindow(const ssCsvTable *t, const int *cols, int nc, double *w0, double *w1, int *isPulse)
{
	int tc = ssCsv_Find(t, histName(SS_HC_TIME));
	if (tc < 0 || t->rows < 10) return 0;
	double t0 = ssCsv_At(t, 0, tc), t1 = ssCsv_At(t, t->rows - 1, tc);
	double lo = HUGE_VAL, hi = -HUGE_VAL;
	int found = 0;
	for (int k = 0; k < nc; ++k) {
		isPulse[k] = 0;
		double peak = 0;
		for (int r = 0; r < t->rows; ++r) peak = fmax(peak, fabs(ssCsv_At(t, r, cols[k])));
		if (!(peak > 0)) continue;
		double a = HUGE_VAL, b = -HUGE_VAL;
		for (int r = 0; r < t->rows; ++r)
			if (fabs(ssCsv_At(t, r, cols[k])) > 0.01 * peak) {
				double tv = ssCsv_At(t, r, tc);
				/* the support reaches the neighbouring output rows (the pulse rises from and
				 * falls to 0 between them) */
				double tp = r > 0 ? ssCsv_At(t, r - 1, tc) : tv, tn = r + 1 < t->rows ? ssCsv_At(t, r + 1, tc) : tv;
				a = fmin(a, tp);
				b = fmax(b, tn);
			}
		if (b - a < 0.10 * (t1 - t0)) {
			isPulse[k] = 1;
			lo = fmin(lo, a);
			hi = fmax(hi, b);
			found = 1;
		}
	}
	if (!found) return 0;
	double pad = 0.25 * (hi - lo);
	*w0 = fmax(t0, lo - pad);
	*w1 = fmin(t1, hi + pad);
	return *w1 > *w0;
}

/* Whether the angle column is wrapped to (-pi, pi] (a jump of more than pi between rows). */
static const char *rollConvention(const ssCsvTable *t, const char *col)
{
	int c = ssCsv_Find(t, col);
	if (c < 0) return "";
	double lo = 0, hi = 0;
	ssCsv_Range(t, c, &lo, &hi);
	if (lo >= -kPi - 1e-9 && hi <= kPi + 1e-9) return ", wrapped to (-180, 180]";
	return ", unwrapped";
}

/* The limits of dir for a figure; an error (and no figures) when memory ran out. */
static int readLimits(Ctx *x, const char *dir, ssReqLimits *lim)
{
	if (ssReport_ReadLimits(dir, lim) == 0) return 0;
	ssDiag_Add(x->diag, SS_DIAG_ERROR, NULL, 0, 0, NULL,
	           "%s/summary.json: out of memory while reading the requirements: no figures made", dir);
	x->failed = 1;
	return -1;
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
	if (readLimits(x, x->dir, &lim) != 0) {
		ssCsv_Free(&t);
		return;
	}
	char bodies[MAX_BODIES_PLOT][64];
	int nb = findBodies(&t, bodies, MAX_BODIES_PLOT);
	Fig *f;

	Conv cc0 = convFor("rad", 0);
	/* several relative pairs (relative: [[a, b], [c, d]]): the first pair's curves (rel.*)
	 * are named with their pair ("CG distance core-booster_1"), as the others are; one pair:
	 * no name (it is "the stages") */
	char firstPair[160] = "";
	for (int i = 0; i < t.cols && !firstPair[0]; ++i) {
		char pair[160];
		if (!isColumnOf(t.names[i], SS_HC_REL_DISTANCE, pair, sizeof pair)) continue;
		char *sp = ssPathJoin(x->dir, "summary.json");
		struct fy_document *doc = sp ? ssJsonRead_File(sp) : NULL;
		free(sp);
		const char *a = doc ? ssJsonRead_String(ssJsonRead_Root(doc), "/relative/body_a") : NULL;
		const char *b = doc ? ssJsonRead_String(ssJsonRead_Root(doc), "/relative/body_b") : NULL;
		ssStr_Format(firstPair, sizeof firstPair, " %s-%s", a ? a : "?", b ? b : "?");
		if (!a || !b) ssStr_Format(firstPair, sizeof firstPair, " (first pair of relative:)");
		ssJsonRead_Free(doc);
	}
	char lab0[240];
	/* relative distance (Fig 6) and the interface gap when the history has it */
	double dmax = fmax(absMax(&t, histName(SS_HC_REL_DISTANCE)), absMax(&t, histName(SS_HC_REL_AXIAL)));
	Conv cd = convFor("m", dmax < 1.0);
	char yl[96];
	ssStr_Format(yl, sizeof yl, "relative distance (%s)", cd.label);
	if ((f = figNew(x, "relative_distance", "Relative distance in separation"))) {
		Panel *p = &f->p[0];
		panelLabels(p, NULL, "time (s)", yl);
		ssStr_Format(lab0, sizeof lab0, "CG distance%s", firstPair[0] ? firstPair : " |r2 - r1|");
		series(f, p, &t, file, histName(SS_HC_REL_DISTANCE), &cd, lab0, sty(0, 0), 0);
		ssStr_Format(lab0, sizeof lab0, "axial%s (along %s x)", firstPair, firstPair[0] ? "its first body's" : "stage 1");
		series(f, p, &t, file, histName(SS_HC_REL_AXIAL), &cd, lab0, sty(1, 2), 0);
		ssStr_Format(lab0, sizeof lab0, "interface gap%s (separation planes)", firstPair);
		series(f, p, &t, file, histName(SS_HC_REL_GAP), &cd, lab0, sty(2, 0), 0);
		/* further relative pairs (relative: [[a, b], [c, d]]): their CG distance, dashed
		 * over an earlier pair's when it is the same curve (symmetric boosters) */
		int c0 = ssCsv_Find(&t, histName(SS_HC_REL_DISTANCE));
		for (int i = 0, k = 0; i < t.cols; ++i) {
			const char *s = t.names[i];
			char pair[160];
			if (!isColumnOf(s, SS_HC_REL_DISTANCE, pair, sizeof pair)) continue;
			char lab[240];
			int same = sameCurve(&t, c0, i, cd.scale);
			ssStr_Format(lab, sizeof lab, "CG distance %s%s%s%s", pair, same ? " (same curve as" : "", same ? firstPair : "",
			             same ? ")" : "");
			series(f, p, &t, file, s, &cd, lab, sty(3 + k++, same ? 2 : 0), 0);
		}
		const ssReqLimit *r = NULL;
		double v = ssReqLimits_For(&lim, "min_distance", NULL, &r);
		if (isfinite(v)) {
			int tc = ssCsv_Find(&t, histName(SS_HC_TIME));
			double at = r && isfinite(r->at) ? r->at : ssCsv_At(&t, t.rows - 1, tc);
			char tt[200];
			ssStr_Format(tt, sizeof tt, "requirement: CG distance >= %.4g %s at %.4g s", v * cd.scale, cd.label, at);
			point(f, p, at, v * cd.scale, "pt 9 ps 2", kReqColor, tt);
		}
		figFinish(f);
	}
	/* the interface gap alone (Fig 6: the distance between the separation planes, from 0) */
	{
		double gmax = absMax(&t, histName(SS_HC_REL_GAP));
		Conv cg = convFor("m", gmax < 1.0);
		char gl[96];
		ssStr_Format(gl, sizeof gl, "interface gap (%s)", cg.label);
		char gt[240];
		ssStr_Format(gt, sizeof gt, "Interface gap%s: distance between the separation planes", firstPair);
		if (hasData(&t, histName(SS_HC_REL_GAP)) && (f = figNew(x, "interface_gap", gt))) {
			panelLabels(&f->p[0], NULL, "time (s)", gl);
			ssStr_Format(lab0, sizeof lab0, "interface gap%s", firstPair);
			series(f, &f->p[0], &t, file, histName(SS_HC_REL_GAP), &cg, lab0, sty(0, 0), 0);
			figFinish(f);
		}
	}
	/* relative attitude of the stages */
	ssStr_Format(lab0, sizeof lab0, "Relative attitude of %s", firstPair[0] ? firstPair + 1 : "the stages");
	if (hasData(&t, histName(SS_HC_REL_AXIS_ANGLE)) && (f = figNew(x, "relative_attitude", lab0))) {
		panelLabels(&f->p[0], NULL, "time (s)", "angle (deg)");
		f->p[0].floorZero = 1;
		series(f, &f->p[0], &t, file, histName(SS_HC_REL_AXIS_ANGLE), &cc0, "angle between the stage axes", sty(0, 0), 0);
		series(f, &f->p[0], &t, file, histName(SS_HC_REL_ROTATION_ANGLE), &cc0, "relative rotation angle", sty(1, 2), 0);
		figFinish(f);
	}
	/* relative velocity (Fig 7) */
	Conv cv = convFor("m/s", 0);
	ssStr_Format(lab0, sizeof lab0, "Relative velocity in separation%s%s", firstPair[0] ? ", " : "",
	             firstPair[0] ? firstPair + 1 : "");
	if ((f = figNew(x, "relative_velocity", lab0))) {
		Panel *p = &f->p[0];
		panelLabels(p, NULL, "time (s)", "relative velocity (m/s)");
		series(f, p, &t, file, histName(SS_HC_REL_SPEED), &cv, "speed |v2 - v1|", sty(0, 0), 0);
		series(f, p, &t, file, histName(SS_HC_REL_AXIAL_VELOCITY), &cv, "axial velocity", sty(1, 2), 0);
		figFinish(f);
	}
	/* tip-off rates (Figs 9, 22) and coning (Fig 8) */
	Conv ct = convFor("rad/s", 0), cc = convFor("rad", 0);
	if ((f = figNew(x, "tipoff", "Lateral tip-off rate sqrt(q^2 + r^2) per stage"))) {
		Panel *p = &f->p[0];
		panelLabels(p, NULL, "time (s)", "tip-off rate (deg/s)");
		p->floorZero = 1;
		bodySeries(f, p, &t, file, SS_HC_TIPOFF, bodies, nb, &ct, 0);
		bodyLimitLines(p, &lim, "max_tipoff_rate", bodies, nb, &ct, "tip-off");
		figFinish(f);
	}
	if ((f = figNew(x, "coning", "Coning angle per stage"))) {
		Panel *p = &f->p[0];
		panelLabels(p, NULL, "time (s)", "coning angle (deg)");
		p->floorZero = 1;
		bodySeries(f, p, &t, file, SS_HC_CONING, bodies, nb, &cc, 1);
		bodyLimitLines(p, &lim, "max_coning", bodies, nb, &cc, "coning");
		figFinish(f);
	}
	/* body rates and attitude per stage (Figs 13, 23; 14, 24-26) */
	for (int b = 0; b < nb; ++b) {
		char name[96], title[160], col[96];
		ssStr_Format(name, sizeof name, "rates_%s", bodies[b]);
		ssStr_Format(title, sizeof title, "Body rates of %s (p on the right axis)", bodies[b]);
		if ((f = figNew(x, name, title))) {
			panelLayout(f, 1, 1, 1);
			Panel *p = &f->p[0];
			panelLabels(p, NULL, "time (s)", "q, r (deg/s)");
			ssStr_Format(p->y2label, sizeof p->y2label, "p (deg/s)");
			histNameOf(col, sizeof col, SS_HC_Q, bodies[b]);
			series(f, p, &t, file, col, &ct, "q", sty(0, 0), 0);
			histNameOf(col, sizeof col, SS_HC_R, bodies[b]);
			series(f, p, &t, file, col, &ct, "r", sty(1, 0), 0);
			histNameOf(col, sizeof col, SS_HC_P, bodies[b]);
			series(f, p, &t, file, col, &ct, "p (right axis)", sty(2, 2), 1);
			figFinish(f);
		}
		/* roll on its own panel: a spinning stage's wrapped roll is a sawtooth that would
		 * flatten pitch and yaw */
		ssStr_Format(name, sizeof name, "attitude_%s", bodies[b]);
		ssStr_Format(title, sizeof title, "Euler angles (3-2-1) of %s", bodies[b]);
		if ((f = figNew(x, name, title))) {
			panelLayout(f, 2, 1, 0);
			Panel *p = &f->p[0];
			char rl[120];
			/* the unwrapped roll when the history has it: a continuous line, no sawtooth */
			histNameOf(col, sizeof col, SS_HC_PHI_UNWRAPPED, bodies[b]);
			int unwrapped = hasData(&t, col);
			if (!unwrapped) histNameOf(col, sizeof col, SS_HC_PHI, bodies[b]);
			ssStr_Format(rl, sizeof rl, "roll phi (deg%s)", unwrapped ? ", unwrapped" : rollConvention(&t, col));
			panelLabels(p, "roll", "", rl);
			series(f, p, &t, file, col, &cc, unwrapped ? "phi (roll, unwrapped)" : "phi (roll)", sty(0, 0), 0);
			p = &f->p[1];
			panelLabels(p, "pitch and yaw", "time (s)", "angle (deg)");
			histNameOf(col, sizeof col, SS_HC_THETA, bodies[b]);
			series(f, p, &t, file, col, &cc, "theta (pitch)", sty(1, 0), 0);
			histNameOf(col, sizeof col, SS_HC_PSI_UNWRAPPED, bodies[b]);
			unwrapped = hasData(&t, col);
			if (!unwrapped) histNameOf(col, sizeof col, SS_HC_PSI, bodies[b]);
			series(f, p, &t, file, col, &cc, unwrapped ? "psi (yaw, unwrapped)" : "psi (yaw)", sty(2, 2), 0);
			figFinish(f);
		}
		/* accelerations (Figs 20-27 quantities): lateral CG acceleration and the angular
		 * acceleration magnitude, each on its own panel (different units) */
		ssStr_Format(name, sizeof name, "accelerations_%s", bodies[b]);
		ssStr_Format(title, sizeof title, "Accelerations of %s", bodies[b]);
		if ((f = figNew(x, name, title))) {
			panelLayout(f, 2, 1, 0);
			Conv ca = convFor("m/s^2", 0), cw = convFor("rad/s^2", 0);
			Panel *p = &f->p[0];
			panelLabels(p, "lateral acceleration of the CG, sqrt(ay^2 + az^2), body axes", "",
			            "lateral acceleration (m/s^2)");
			p->floorZero = 1;
			histNameOf(col, sizeof col, SS_HC_LATERAL_ACCELERATION, bodies[b]);
			series(f, p, &t, file, col, &ca, "lateral acceleration", sty(0, 0), 0);
			p = &f->p[1];
			panelLabels(p, "angular acceleration |(p', q', r')|", "time (s)", "angular acceleration (deg/s^2)");
			p->floorZero = 1;
			histNameOf(col, sizeof col, SS_HC_ANGULAR_ACCELERATION, bodies[b]);
			series(f, p, &t, file, col, &cw, "angular acceleration", sty(1, 0), 0);
			if (f->p[0].ndata == 0 || f->p[1].ndata == 0) {
				figFree(f); /* a history without them (older files) */
				f = NULL;
			} else {
				figFinish(f);
			}
		}
	}
	/* plugin channels grouped by unit: forces (Figs 10, 18), moments (PM, Fig 19), others */
	char units[16][32];
	int nu = 0;
	for (int i = 0; i < t.cols; ++i) {
		const char *s = t.names[i];
		if (!isChannel(s, bodies, nb))
			continue;
		char unit[32];
		ssCsv_SplitName(s, NULL, 0, unit, sizeof unit);
		int k = 0;
		while (k < nu && strcmp(units[k], unit) != 0) ++k;
		if (k == nu && nu < 16) ssStr_Format(units[nu++], 32, "%s", unit);
	}
	for (int k = 0; k < nu; ++k) {
		const char *u = units[k];
		char name[96], title[160], ylab[96];
		int isForce = strcmp(u, "N") == 0;
		int isMoment = strcmp(u, "N m") == 0 || strcmp(u, "N*m") == 0 || strcmp(u, "N.m") == 0 || strcmp(u, "Nm") == 0;
		Conv cu = convFor(u, 0);
		if (isForce) {
			ssStr_Format(name, sizeof name, "forces");
			ssStr_Format(title, sizeof title, "Mechanism and force-model forces");
			ssStr_Format(ylab, sizeof ylab, "force (N)");
		} else if (isMoment) {
			ssStr_Format(name, sizeof name, "moments");
			ssStr_Format(title, sizeof title, "Mechanism and force-model moments (PM)");
			ssStr_Format(ylab, sizeof ylab, "moment (%s)", u);
		} else {
			char su[40];
			sanitize(su, sizeof su, *u ? u : "none");
			ssStr_Format(name, sizeof name, "channels_%s", su);
			ssStr_Format(title, sizeof title, "Plugin channels in %s", *u ? u : "(no unit)");
			ssStr_Format(ylab, sizeof ylab, "value (%s)", *cu.label ? cu.label : "-");
		}
		int cols[64], nc = 0;
		for (int i = 0; i < t.cols && nc < 64; ++i) {
			const char *s = t.names[i];
			if (!isChannel(s, bodies, nb))
				continue;
			char unit[32];
			ssCsv_SplitName(s, NULL, 0, unit, sizeof unit);
			if (strcmp(unit, u) == 0 && hasData(&t, s)) cols[nc++] = i;
		}
		if (!(f = figNew(x, name, title))) continue;
		/* brief pulses (0.5 ms bolts in a 2 s run) get a second panel on their own time scale */
		double w0 = 0, w1 = 0;
		int isPulse[64];
		int pulses = pulseWindow(&t, cols, nc, &w0, &w1, isPulse);
		int tcol = ssCsv_Find(&t, histName(SS_HC_TIME));
		double step = t.rows > 1 ? (ssCsv_At(&t, t.rows - 1, tcol) - ssCsv_At(&t, 0, tcol)) / (t.rows - 1) : 0;
		if (pulses) panelLayout(f, 2, 1, 0);
		for (int pi = 0; pi < (pulses ? 2 : 1); ++pi) {
			Panel *p = &f->p[pi];
			char pt[160];
			if (pi == 1)
				ssStr_Format(pt, sizeof pt, "the brief pulses on their own time scale (output rows every %.3g ms: dots)",
				     step * 1e3);
			else ssStr_Format(pt, sizeof pt, "whole run");
			panelLabels(p, pt, pi == 1 || !pulses ? "time (s)" : "", ylab);
			if (pi == 1) {
				p->xFixed = 1;
				p->x0 = w0;
				p->x1 = w1;
			}
			for (int i = 0; i < nc; ++i) {
				if (pi == 1 && !isPulse[i]) continue;
				char nm[128], unit[32];
				ssCsv_SplitName(t.names[cols[i]], nm, sizeof nm, unit, sizeof unit);
				Style s = sty(i, 0);
				if (pi == 1) s.with = "linespoints pt 7 ps 0.5";
				series(f, p, &t, file, t.names[cols[i]], &cu, nm, s, 0);
			}
		}
		figFinish(f);
	}
	/* clearance */
	Conv ccl = convFor("m", 1);
	int pairCol[64], npairs = 0;
	char pairName[64][160]; /* the body pair of pairCol[k] */
	for (int i = 0; i < t.cols && npairs < 64; ++i)
		if (isColumnOf(t.names[i], SS_HC_CLEARANCE, pairName[npairs], sizeof pairName[0]) && hasData(&t, t.names[i]))
			pairCol[npairs++] = i;
	if ((f = figNew(x, "clearance", npairs ? "Minimum clearance between the bodies, each pair and overall"
	                                       : "Minimum clearance between the stages"))) {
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
		const ssReqLimit *vr = NULL;
		double v = ssReqLimits_For(&lim, "min_clearance", NULL, &vr);
		/* requirements of single pairs only (`pair:`): the strictest of them */
		for (int k = 0; k < npairs && !isfinite(v); ++k) {
			const ssReqLimit *r = NULL;
			double w = ssReqLimits_For(&lim, "min_clearance", pairName[k], &r);
			if (isfinite(w) && r && r->body[0]) {
				for (int j = 0; j < npairs; ++j) {
					const ssReqLimit *rj = NULL;
					double wj = ssReqLimits_For(&lim, "min_clearance", pairName[j], &rj);
					if (isfinite(wj) && wj > w) {
						w = wj;
						r = rj;
					}
				}
				v = w;
				vr = r;
			}
		}
		/* a second panel zoomed on the limit, where the margin is read */
		int zoom = isfinite(v) && hasData(&t, histName(SS_HC_CLEARANCE));
		if (zoom) panelLayout(f, 2, 1, 0);
		double zlo = 0, zhi = 0, zt0 = 0, zt1 = 0;
		int ztime = 0;
		char ztitle[160] = "zoomed on the requirement";
		if (zoom) {
			ssCsv_Range(&t, ssCsv_Find(&t, histName(SS_HC_CLEARANCE)), &zlo, &zhi);
			ztime = zoomTimeWindow(&t, ssCsv_Find(&t, histName(SS_HC_CLEARANCE)), 100, zlo * 100, v * 100, &zt0, &zt1);
			if (ztime) ssStr_Format(ztitle, sizeof ztitle, "zoomed on the requirement (t = %.3g to %.3g s)", zt0, zt1);
		}
		for (int pi = 0; pi <= zoom; ++pi) {
			Panel *p = &f->p[pi];
			panelLabels(p, pi ? ztitle : "whole run", pi || !zoom ? "time (s)" : "", "clearance (cm)");
			if (pi == 1 && ztime) {
				p->xFixed = 1;
				p->x0 = zt0;
				p->x1 = zt1;
			}
			if (!series(f, p, &t, file, histName(SS_HC_CLEARANCE), &ccl, npairs ? "clearance (least over the pairs)" : "clearance",
			            sty(0, 0), 0))
				break;
			/* three or more bodies: each pair's own clearance (clearance.<a>-<b>[m]), dashed */
			for (int k = 0; k < npairs; ++k) {
				int same = -1;
				for (int j = 0; j < k && same < 0; ++j)
					if (sameCurve(&t, pairCol[j], pairCol[k], ccl.scale)) same = j;
				char lab[400];
				if (same >= 0) ssStr_Format(lab, sizeof lab, "%s (same curve as %s)", pairName[k], pairName[same]);
				else ssStr_Format(lab, sizeof lab, "%s", pairName[k]);
				series(f, p, &t, file, t.names[pairCol[k]], &ccl, lab, sty(1 + k, same >= 0 ? 3 : 1), 0);
			}
			char tt[400];
			if (isfinite(v) && !(vr && vr->body[0])) {
				ssStr_Format(tt, sizeof tt, "requirement: clearance >= %.4g cm", v * 100);
				hline(p, v * 100, kReqColor, 2, tt);
			} else if (isfinite(v)) {
				/* no overall requirement: every pair's own, equal limits on one line that
				 * names them all */
				LimitLine g[SS_MAX_REQ_LIMITS];
				int ng = 0;
				for (int k = 0; k < npairs; ++k) {
					for (int i = 0; i < lim.count; ++i) {
						const ssReqLimit *r = &lim.items[i];
						if (strcmp(r->kind, "min_clearance") == 0 && strcmp(r->body, pairName[k]) == 0)
							limitLineAdd(g, &ng, SS_MAX_REQ_LIMITS, r->limit * 100, r->body, 1 + k, r->name);
					}
				}
				for (int k = 0; k < ng; ++k) {
					ssStr_Format(tt, sizeof tt, "requirement%s %s: clearance %s >= %.4g cm", strchr(g[k].names, ',') ? "s" : "",
					             g[k].names, g[k].who, g[k].v);
					hline(p, g[k].v, g[k].nwho > 1 || ng == 1 ? kReqColor : kPalette[g[k].colour % PALETTE_N], 2, tt);
				}
			}
			if (isfinite(tmin) && isfinite(vmin)) {
				ssStr_Format(tt, sizeof tt, "minimum %.4g cm at %.4g s", vmin * 100.0, tmin);
				point(f, p, tmin, vmin * 100.0, "pt 7 ps 1.5", "#000000", tt);
			}
			if (isfinite(tc)) {
				ssStr_Format(tt, sizeof tt, "first contact at %.6g s", tc);
				vline(p, tc, "#ff7f00", 1, tt);
			}
			if (pi == 1) {
				double lo = 0, hi = 0;
				ssCsv_Range(&t, ssCsv_Find(&t, histName(SS_HC_CLEARANCE)), &lo, &hi);
				zoomOnLimit(p, lo * 100, v * 100);
			}
		}
		figFinish(f);
	}
	ssCsv_Free(&t);
}

/* ----------------------------------------------------------------- Monte Carlo ---- */


void ssReport_CampaignRuns(const char *dir, long *done, long *requested, int *interrupted)
{
	*done = -1;
	*requested = -1;
	*interrupted = 0;
	char *sp = ssPathJoin(dir, "summary.json");
	struct fy_document *doc = sp ? ssJsonRead_File(sp) : NULL;
	free(sp);
	double v = NAN;
	if (doc) {
		struct fy_node *r = ssJsonRead_Root(doc);
		if (ssJsonRead_Number(r, "/campaign/runs", &v) || ssJsonRead_Number(r, "/runs", &v)) *requested = (long)v;
		if (ssJsonRead_Number(r, "/runs/total", &v)) *done = (long)v;
		const char *st = ssJsonRead_String(r, "/status");
		if (st && strstr(st, "interrupt")) *interrupted = 1;
		ssJsonRead_Free(doc);
	} else {
		/* no summary.json: the campaign did not finish (it is written at the end). The
		 * requested count is in the resume checkpoint's head (mc/campaign.c: 8-byte magic
		 * "SSMCENV2", uint64 seed, int64 runs). */
		char *cp = ssPathJoin(dir, ".envelope.ckpt");
		FILE *fp = cp ? fopen(cp, "rb") : NULL;
		free(cp);
		unsigned char head[24];
		if (fp && fread(head, 1, sizeof head, fp) == sizeof head && memcmp(head, "SSMCENV2", 8) == 0) {
			int64_t n;
			memcpy(&n, head + 16, sizeof n);
			if (n > 0 && n < (int64_t)1 << 40) *requested = (long)n;
		}
		if (fp) fclose(fp);
		*interrupted = 1;
	}
	if (*done < 0) {
		char *rp = ssPathJoin(dir, "runs.csv");
		char why[256];
		ssCsvTable t;
		if (rp && ssCsv_Read(rp, &t, why, sizeof why) == 0) {
			*done = t.rows;
			ssCsv_Free(&t);
		}
		free(rp);
	}
	if (*requested >= 0 && *done >= 0 && *done < *requested) *interrupted = 1;
}

void ssReport_CampaignNote(const char *dir, char *out, size_t n)
{
	long done, req;
	int intr;
	ssReport_CampaignRuns(dir, &done, &req, &intr);
	if (done < 0) ssStr_Format(out, n, "no runs.csv");
	else if (intr && req > 0) ssStr_Format(out, n, "%ld of %ld runs, interrupted", done, req);
	else if (intr) ssStr_Format(out, n, "%ld runs, interrupted (the requested number is not recorded)", done);
	else ssStr_Format(out, n, "%ld runs", done);
}

/* An envelope quantity ("rel.distance", "stage1.tipoff", "clearance.core-b1" with its unit:
 * envelope.csv's "<base>.mean[unit]"): the history column it follows (sim/columns.h), NULL
 * when none, and that column's body or further pair ("" for the first pair and the overall
 * clearance). */
typedef struct Quantity {
	const ssHistColumn *col;
	char owner[160];
} Quantity;

static Quantity quantityOf(const char *base, const char *unit)
{
	Quantity q;
	char name[256];
	ssStr_Format(name, sizeof name, "%s[%s]", base, unit);
	q.col = ssHist_Find(name, q.owner, sizeof q.owner);
	return q;
}

static int isQuantity(const Quantity *q, ssHistId id)
{
	return q->col && q->col->id == id;
}

/* A quantity's name in titles and axis labels ("Relative distance core-booster_1", "Tip-off
 * rate of stage1"); base itself for a quantity without one. */
static void prettyQuantity(char *out, size_t n, const Quantity *q, const char *base)
{
	const char *label = NULL;
	switch (q->col ? q->col->id : SS_HC_COUNT) {
	case SS_HC_REL_DISTANCE: label = "Relative distance"; break;
	case SS_HC_REL_SPEED: label = "Relative speed"; break;
	case SS_HC_REL_AXIAL_VELOCITY: label = "Relative axial velocity"; break;
	case SS_HC_REL_AXIAL: label = "Relative axial distance"; break;
	case SS_HC_REL_GAP: label = "Interface gap"; break;
	case SS_HC_REL_AXIS_ANGLE: label = "Angle between the stage axes"; break;
	case SS_HC_REL_ROTATION_ANGLE: label = "Relative rotation angle"; break;
	case SS_HC_CLEARANCE: label = "Clearance"; break;
	case SS_HC_ANGULAR_ACCELERATION: label = "Angular acceleration of"; break;
	case SS_HC_LATERAL_ACCELERATION: label = "Lateral acceleration of"; break;
	case SS_HC_TIPOFF: label = "Tip-off rate of"; break;
	case SS_HC_CONING: label = "Coning angle of"; break;
	default: break;
	}
	if (!label) ssStr_Format(out, n, "%s", base);
	else if (q->owner[0]) ssStr_Format(out, n, "%s %s", label, q->owner); /* a body, a further pair, a body pair */
	else ssStr_Format(out, n, "%s", label);
}

/* The physically possible range of a quantity (the column table's), display units (after
 * conv); unbounded for a quantity not in the table. */
static void physicalRange(const Quantity *q, const Conv *cv, double *lo, double *hi)
{
	*lo = -HUGE_VAL;
	*hi = HUGE_VAL;
	if (!q->col) return;
	switch (q->col->range) {
	case SS_RANGE_SIGNED: break;
	case SS_RANGE_MAGNITUDE: *lo = 0; break;
	case SS_RANGE_ANGLE_PI: *lo = 0; *hi = 180.0 * (cv->scale * kPi / 180.0); break;
	case SS_RANGE_HALF_PI: *lo = 0; *hi = 90.0 * (cv->scale * kPi / 180.0); break;
	}
}

/* The requirement of an envelope quantity: the clearance's (overall, or one body pair's with
 * the overall ones), a body's tip-off rate and coning angle, the first pair's CG distance. */
/* Which requirements apply to an envelope quantity: their kind (NULL: none) and the owner
 * they are looked up with (a body, a body pair; NULL: the quantity has none). The one rule of
 * the single-campaign and the compare figures, so that a pair's figure shows that pair's limit
 * (with the overall ones, which bound every pair) in both. */
static const char *limitKindOf(const Quantity *q, const char **owner)
{
	*owner = q->owner[0] ? q->owner : NULL;
	if (isQuantity(q, SS_HC_CLEARANCE)) return "min_clearance";
	if (isQuantity(q, SS_HC_TIPOFF)) return "max_tipoff_rate";
	if (isQuantity(q, SS_HC_CONING)) return "max_coning";
	if (isQuantity(q, SS_HC_REL_DISTANCE) && !*owner) return "min_distance";
	return NULL;
}

static double limitOf(const ssReqLimits *lim, const Quantity *q, const char **kind, const ssReqLimit **which)
{
	const char *owner;
	*kind = limitKindOf(q, &owner);
	if (which) *which = NULL;
	if (!*kind) return NAN;
	return ssReqLimits_For(lim, *kind, owner, which);
}

static void plotEnvelope(Ctx *x, const ssCsvTable *t, const char *file, const ssReqLimits *lim)
{
	int tc = ssCsv_Find(t, histName(SS_HC_TIME));
	for (int i = 0; i < t->cols; ++i) {
		char nm[160], unit[32];
		ssCsv_SplitName(t->names[i], nm, sizeof nm, unit, sizeof unit);
		size_t l = strlen(nm);
		if (l < 6 || strcmp(nm + l - 5, ".mean") != 0) continue;
		char base[160];
		ssStr_Format(base, sizeof base, "%.*s", (int)(l - 5), nm);
		char cm[200], csd[200], cmin[200], cmax[200], cplo[200], cphi[200];
		ssStr_Format(cm, sizeof cm, "%s", t->names[i]);
		ssStr_Format(csd, sizeof csd, "%s.sd[%s]", base, unit);
		ssStr_Format(cplo, sizeof cplo, "%s.p0.135[%s]", base, unit);
		ssStr_Format(cphi, sizeof cphi, "%s.p99.865[%s]", base, unit);
		ssStr_Format(cmin, sizeof cmin, "%s.min[%s]", base, unit);
		ssStr_Format(cmax, sizeof cmax, "%s.max[%s]", base, unit);
		if (!hasData(t, cm)) continue;
		Quantity q = quantityOf(base, unit);
		int isClear = isQuantity(&q, SS_HC_CLEARANCE);
		Conv cv = convFor(unit, isClear || (strcmp(unit, "m") == 0 && absMax(t, cmax) < 1.0));
		char name[200], title[300], pretty[160], ylab[200], sb[160];
		sanitize(sb, sizeof sb, base);
		ssStr_Format(name, sizeof name, "envelope_%s", sb);
		prettyQuantity(pretty, sizeof pretty, &q, base);
		/* several relative pairs: the first pair's quantities (rel.<q>) are said to be the
		 * first pair's (envelope.csv does not name it; the others are rel.<a>-<b>.<q>) */
		int firstOfSeveral = 0;
		if (q.col && q.col->scope == SS_HIST_REL && !q.owner[0])
			for (int k = 0; k < t->cols && !firstOfSeveral; ++k) {
				char nk[160], uk[32];
				ssCsv_SplitName(t->names[k], nk, sizeof nk, uk, sizeof uk);
				size_t lk = strlen(nk);
				if (lk < 6 || strcmp(nk + lk - 5, ".mean") != 0) continue;
				nk[lk - 5] = 0;
				Quantity qk = quantityOf(nk, uk);
				firstOfSeveral = isQuantity(&qk, SS_HC_REL_DISTANCE) && qk.owner[0];
			}
		if (firstOfSeveral) {
			size_t pl = strlen(pretty);
			ssStr_Format(pretty + pl, sizeof pretty - pl, " (first pair of relative:)");
		}
		ssStr_Format(title, sizeof title, "%s over the runs (%s)", pretty, x->campaignNote);
		ssStr_Format(ylab, sizeof ylab, "%s (%s)", pretty, cv.label);
		Fig *f = figNew(x, name, title);
		if (!f) continue;
		const char *kind;
		const ssReqLimit *r = NULL;
		double v = limitOf(lim, &q, &kind, &r);
		/* clearance: a second panel zoomed on the limit, where the margin is read */
		int zoom = isClear && isfinite(v);
		if (zoom) panelLayout(f, 2, 1, 0);
		double zt0 = 0, zt1 = 0;
		int ztime = 0;
		char ztitle[160] = "zoomed on the requirement";
		if (zoom) {
			double lo = 0, hi = 0;
			ssCsv_Range(t, ssCsv_Find(t, cmin), &lo, &hi);
			ztime = zoomTimeWindow(t, ssCsv_Find(t, cmin), cv.scale, lo * cv.scale, v * cv.scale, &zt0, &zt1);
			if (ztime) ssStr_Format(ztitle, sizeof ztitle, "zoomed on the requirement (t = %.3g to %.3g s)", zt0, zt1);
		}
		for (int pi = 0; pi <= zoom; ++pi) {
			Panel *p = &f->p[pi];
			panelLabels(p, pi ? ztitle : "whole run", pi || !zoom ? "time (s)" : "", ylab);
			if (pi == 1 && ztime) {
				p->xFixed = 1;
				p->x0 = zt0;
				p->x1 = zt1;
			}
			double plo, phi;
			physicalRange(&q, &cv, &plo, &phi);
			p->floorZero = plo == 0;
			band(f, p, t, file, cmin, NULL, 0, cmax, NULL, 0, &cv, -HUGE_VAL, HUGE_VAL, NULL, "min / max of the runs",
			     "#525252", 0, 1);
			/* a quantity with a physical bound (a magnitude, an angle, the clearance) is skewed
			 * near it: its band is the runs' 0.135 % and 99.865 % percentiles (the levels
			 * mean -+ 3 sd would have for a normal quantity), which stay inside the possible
			 * range by construction; a signed quantity keeps the paper's mean -+ 3 sd */
			int bounded = isClear || plo == 0 || isfinite(phi);
			if (bounded && hasData(t, cplo) && hasData(t, cphi)) {
				band(f, p, t, file, cplo, NULL, 0, cphi, NULL, 0, &cv, -HUGE_VAL, HUGE_VAL, NULL,
				     "0.135 % to 99.865 % of the runs (percentiles)", "#2171b5", 2, 0);
			} else if (hasData(t, csd)) {
				char tt[200];
				ssStr_Format(tt, sizeof tt, "mean +- 3 sd (the paper's bound%s)",
				     isClear ? ", at most the runs' max" : plo == 0 ? ", clipped at 0" : "");
				band(f, p, t, file, cm, csd, -3, cm, csd, 3, &cv, plo, phi, isClear ? cmax : NULL, tt, "#2171b5", 2, 0);
			}
			series(f, p, t, file, cm, &cv, "mean", sty(0, 0), 0);
			/* the envelope holds the values at its own times (envelope_step, 20 ms for a 2 s
			 * run): a 0.5 ms bolt pulse falls between them or is caught at one, so a peak
			 * read off this figure is not the run's maximum; said, with where that is */
			if ((isQuantity(&q, SS_HC_ANGULAR_ACCELERATION) || isQuantity(&q, SS_HC_LATERAL_ACCELERATION)) && pi == 0 &&
			    t->rows > 1 && tc >= 0) {
				double step = (ssCsv_At(t, t->rows - 1, tc) - ssCsv_At(t, 0, tc)) / (t->rows - 1);
				char tt[240];
				ssStr_Format(tt, sizeof tt, "values every %.3g ms (envelope_step): shorter pulses not resolved;", step * 1e3);
				clauseAdd(p, 0, "NaN with lines lc rgb \"#ffffff\" title \"%s\"", tt);
				keyEntry(p, tt);
				ssStr_Format(tt, sizeof tt, "each run's maximum: runs.csv max_%s", strchr(base, '.') ? strchr(base, '.') + 1 : base);
				clauseAdd(p, 0, "NaN with lines lc rgb \"#ffffff\" title \"%s\"", tt);
				keyEntry(p, tt);
			}
			/* the coning statistics count only the runs in which the stage spins */
			char cn[200];
			ssStr_Format(cn, sizeof cn, "%s.n[1]", base);
			int nc = ssCsv_Find(t, cn), rc = ssCsv_Find(t, "runs");
			double nlo = 0, nhi = 0;
			if (nc >= 0 && ssCsv_Range(t, nc, &nlo, &nhi) > 0) {
				double rlo = 0, rhi = 0;
				if (rc < 0 || ssCsv_Range(t, rc, &rlo, &rhi) == 0 || nlo < rhi) {
					char tt[200];
					ssStr_Format(tt, sizeof tt, "statistics over the runs where it applies: %.0f to %.0f", nlo, nhi);
					clauseAdd(p, 0, "NaN with lines lc rgb \"#ffffff\" title \"%s\"", tt);
					keyEntry(p, tt);
				}
			}
			if (isfinite(v)) {
				char tt[200];
				if (!strcmp(kind, "min_distance")) {
					double at = r && isfinite(r->at) ? r->at : ssCsv_At(t, t->rows - 1, tc);
					ssStr_Format(tt, sizeof tt, "requirement: >= %.4g %s at %.4g s", v * cv.scale, cv.label, at);
					point(f, p, at, v * cv.scale, "pt 9 ps 2", kReqColor, tt);
				} else {
					ssStr_Format(tt, sizeof tt, "requirement%s%s: %s %.4g %s", r && r->body[0] ? " on " : "",
					     r && r->body[0] ? r->body : "", kind[1] == 'i' ? ">=" : "<=", v * cv.scale, cv.label);
					hline(p, v * cv.scale, kReqColor, 2, tt);
				}
			}
			if (pi == 1) {
				double lo = 0, hi = 0;
				ssCsv_Range(t, ssCsv_Find(t, cmin), &lo, &hi);
				zoomOnLimit(p, lo * cv.scale, v * cv.scale);
			}
		}
		figFinish(f);
	}
}

/* Percentile p ("0.135") of an outcome from summary.json's outcomes, NaN when absent. */
/* The outcome's percentile from summary.json (NaN when it has none); *oom set when memory
 * ran out (the histogram would silently lack its percentile lines). */
static double outcomePercentile(Ctx *x, const char *col, const char *pct, int *oom)
{
	struct fy_document *doc = ctxSummary(x, oom);
	double v = NAN;
	if (!doc) return v;
	struct fy_node *o = ssJsonRead_Node(ssJsonRead_Root(doc), "/outcomes");
	void *it = NULL;
	struct fy_node *val = NULL;
	const char *key;
	while ((key = ssJsonRead_NextKey(o, &it, &val)) != NULL) {
		if (strcmp(key, col) != 0) continue;
		struct fy_node *ps = ssJsonRead_Node(val, "/percentiles");
		void *it2 = NULL;
		struct fy_node *pv = NULL;
		const char *pk;
		while ((pk = ssJsonRead_NextKey(ps, &it2, &pv)) != NULL)
			if (strcmp(pk, pct) == 0) ssJsonRead_Number(pv, "", &v);
		break;
	}
	return v;
}

/* Histogram of an outcome column of runs.csv. The bins are aligned with the requirement's
 * limit (an edge at the limit), so a bin holds only runs that meet it or only runs that do
 * not; those that do not are drawn red. */
static void histogram(Ctx *x, const ssCsvTable *t, const char *file, int col, const char *name, const char *title,
                      const char *what, int preferCm, double limitSI, int limitIsMin, const char *reqLabel)
{
	char nm[160], unit[32];
	ssCsv_SplitName(t->names[col], nm, sizeof nm, unit, sizeof unit);
	Conv cv = convFor(unit, preferCm);
	double lo = 0, hi = 0;
	int n = 0;
	for (int r = 0; r < t->rows; ++r) {
		double v = ssCsv_At(t, r, col);
		if (!isfinite(v) || !ssRunStats_RowOk(t, r)) continue;
		if (n == 0 || v < lo) lo = v;
		if (n == 0 || v > hi) hi = v;
		++n;
	}
	if (n == 0) return;
	int bins = (int)ceil(sqrt((double)n));
	if (bins < 5) bins = 5;
	if (bins > 40) bins = 40;
	double L = isfinite(limitSI) ? limitSI * cv.scale : NAN;
	double dlo = lo * cv.scale, dhi = hi * cv.scale;
	double w = (dhi - dlo) / bins;
	if (!(w > 0)) w = fabs(dlo) > 0 ? fabs(dlo) * 0.01 : 1e-6;
	/* the bin grid: edges at origin + k w; origin the limit when there is one */
	double origin = isfinite(L) ? L : dlo;
	/* counts, for the axis range and the key placement; the same binning as the script:
	 * a minimum limit passes at v >= L (floor bins), a maximum one at v <= L (ceil bins) */
	int useCeil = isfinite(L) && !limitIsMin;
	long kmin = 0, kmax = 0;
	int first = 1;
	for (int r = 0; r < t->rows; ++r) {
		double v = ssCsv_At(t, r, col) * cv.scale;
		if (!isfinite(v) || !ssRunStats_RowOk(t, r)) continue;
		long k = (long)(useCeil ? ceil((v - origin) / w) - 1 : floor((v - origin) / w));
		if (first || k < kmin) kmin = k;
		if (first || k > kmax) kmax = k;
		first = 0;
	}
	if (kmax - kmin > 4000) return; /* a limit far from the data: thousands of empty bins */
	long nbins = kmax - kmin + 1;
	long *cnt = calloc((size_t)nbins, sizeof *cnt);
	if (!cnt) return;
	long fails = 0;
	for (int r = 0; r < t->rows; ++r) {
		double v = ssCsv_At(t, r, col) * cv.scale;
		if (!isfinite(v) || !ssRunStats_RowOk(t, r)) continue;
		long k = (long)(useCeil ? ceil((v - origin) / w) - 1 : floor((v - origin) / w));
		cnt[k - kmin]++;
		if (isfinite(L) && (limitIsMin ? v < L : v > L)) ++fails;
	}
	char xlab[200], fullTitle[400];
	ssStr_Format(xlab, sizeof xlab, "%s (%s)", what, cv.label);
	ssStr_Format(fullTitle, sizeof fullTitle, "%s (%s)", title, x->campaignNote);
	Fig *f = figNew(x, name, fullTitle);
	if (!f) {
		free(cnt);
		return;
	}
	Panel *p = &f->p[0];
	panelLabels(p, NULL, xlab, "runs");
	p->floorZero = 2;
	p->xFixed = 1;
	double x0 = origin + w * (double)kmin, x1 = origin + w * (double)(kmax + 1);
	if (isfinite(L)) {
		x0 = fmin(x0, L);
		x1 = fmax(x1, L);
	}
	p->x0 = x0 - 1.5 * w;
	p->x1 = x1 + 1.5 * w;
	for (long k = 0; k < nbins; ++k)
		for (long c = 0; c <= cnt[k]; c += cnt[k] / 8 + 1)
			for (int j = 0; j <= 4; ++j) occAdd(p, origin + w * ((double)(k + kmin) + j / 4.0), (double)c);
	for (long k = 0; k < nbins; ++k) occAdd(p, origin + w * ((double)(k + kmin) + 0.5), (double)cnt[k]);
	free(cnt);
	int src = figSrc(f, t, file, 0);
	if (src < 0) {
		figFree(f);
		return;
	}
	srcUse(&f->src[src], col);
	char q[300];
	gq(q, sizeof q, t->names[col]);
	panelSet(p, "w = %.10g  # bin width, %s", w, cv.label);
	panelSet(p, "origin = %.10g  # a bin edge%s, %s", origin, isfinite(L) ? " at the requirement's limit" : "", cv.label);
	if (useCeil) panelSet(p, "bin(v) = origin + w*(ceil((v - origin)/w) - 0.5)  # (edge - w, edge]: v = limit meets it");
	else panelSet(p, "bin(v) = origin + w*(floor((v - origin)/w) + 0.5)  # [edge, edge + w)");
	panelSet(p, "set boxwidth w*0.95");
	panelSet(p, "set style fill solid 0.6 border -1");
	char tt[300], tq[320];
	if (isfinite(L)) {
		panelSet(p, "L = origin");
		ssStr_Format(tt, sizeof tt, "%ld runs meet %s", (long)n - fails, reqLabel);
		/* every run in every clause (a skipped point would split the frequency sums): a run
		 * counts 1 in its side's clause, 0 in the other */
		clauseAdd(p, 1, "d%d using (v = column(%s)%s, bin(v)):(v %s L ? 1 : 0) smooth frequency with boxes lc rgb \"#3182bd\" title %s",
		          src, q, cv.factor, limitIsMin ? ">=" : "<=", gq(tq, sizeof tq, tt));
		keyEntry(p, tt);
		if (fails > 0) {
			ssStr_Format(tt, sizeof tt, "%ld runs fail it", fails);
			clauseAdd(p, 1, "d%d using (v = column(%s)%s, bin(v)):(v %s L ? 1 : 0) smooth frequency with boxes lc rgb \"%s\" title %s",
			          src, q, cv.factor, limitIsMin ? "<" : ">", kFailColor, gq(tq, sizeof tq, tt));
			keyEntry(p, tt);
		}
		ssStr_Format(tt, sizeof tt, "limit %.4g %s", L, cv.label);
		vline(p, L, kReqColor, 2, tt);
	} else {
		ssStr_Format(tt, sizeof tt, "%d runs", n);
		clauseAdd(p, 1, "d%d using (bin(column(%s)%s)):(1.0) smooth frequency with boxes lc rgb \"#3182bd\" title %s", src,
		          q, cv.factor, gq(tq, sizeof tq, tt));
		keyEntry(p, tt);
	}
	/* the 0.135 % and 99.865 % percentiles (the +-3 sigma coverage without assuming a normal law) */
	int oom = 0;
	double p1 = outcomePercentile(x, t->names[col], "0.135", &oom),
	       p2 = outcomePercentile(x, t->names[col], "99.865", &oom);
	if (oom) p->set.failed = 1; /* the figure is then reported, not written (figFinish) */
	if (isfinite(p1) && isfinite(p2)) {
		ssStr_Format(tt, sizeof tt, "0.135 %% .. 99.865 %%: %.4g .. %.4g %s", p1 * cv.scale, p2 * cv.scale, cv.label);
		vlineUntitled(p, p1 * cv.scale, "#000000", 3);
		vline(p, p2 * cv.scale, "#000000", 3, tt);
	}
	ssStr_Format(tt, sizeof tt, "min %.4g, max %.4g %s", lo * cv.scale, hi * cv.scale, cv.label);
	clauseAdd(p, 0, "NaN with points pt -1 lc rgb \"#ffffff\" title %s", gq(q, sizeof q, tt));
	keyEntry(p, tt);
	figFinish(f);
}

/* Average ranks (ties share their mean rank) of v[idx[0..n)], into rank[0..n). */
static int ranks(const double *v, long n, double *rank, long *order)
{
	for (long i = 0; i < n; ++i) order[i] = i;
	/* insertion sort is quadratic; campaigns are thousands of runs: a simple merge sort */
	long *tmp = malloc((size_t)(n > 0 ? n : 1) * sizeof *tmp);
	if (!tmp) return -1; /* out of memory: no ranks */
	for (long width = 1; width < n; width *= 2)
		for (long lo = 0; lo < n; lo += 2 * width) {
			long mid = lo + width < n ? lo + width : n, hi = lo + 2 * width < n ? lo + 2 * width : n;
			long a = lo, b = mid, k = lo;
			while (a < mid && b < hi) tmp[k++] = v[order[a]] <= v[order[b]] ? order[a++] : order[b++];
			while (a < mid) tmp[k++] = order[a++];
			while (b < hi) tmp[k++] = order[b++];
			memcpy(order + lo, tmp + lo, (size_t)(hi - lo) * sizeof *order);
		}
	free(tmp);
	for (long i = 0; i < n;) {
		long j = i;
		while (j + 1 < n && v[order[j + 1]] == v[order[i]]) ++j;
		double r = 0.5 * (double)(i + j) + 1.0;
		for (long k = i; k <= j; ++k) rank[order[k]] = r;
		i = j + 1;
	}
	return 0;
}

/* Spearman's rank correlation of columns a and b over the ok rows where both are finite. */
/* Spearman's rank correlation of columns a and b over the successful runs (NaN when fewer
 * than 3 or a constant column); -1 when memory ran out, else 0. */
static int spearman(const ssCsvTable *t, int a, int b, double *out)
{
	long n = 0;
	double *x = malloc((size_t)(t->rows + 1) * sizeof *x), *y = malloc((size_t)(t->rows + 1) * sizeof *y);
	double *rx = malloc((size_t)(t->rows + 1) * sizeof *rx), *ry = malloc((size_t)(t->rows + 1) * sizeof *ry);
	long *ord = malloc((size_t)(t->rows + 1) * sizeof *ord);
	double rho = NAN;
	int oom = !(x && y && rx && ry && ord);
	if (!oom) {
		for (int r = 0; r < t->rows; ++r) {
			double u = ssCsv_At(t, r, a), v = ssCsv_At(t, r, b);
			if (!isfinite(u) || !isfinite(v) || !ssRunStats_RowOk(t, r)) continue;
			x[n] = u;
			y[n] = v;
			++n;
		}
		if (n >= 3 && (ranks(x, n, rx, ord) != 0 || ranks(y, n, ry, ord) != 0)) oom = 1;
		else if (n >= 3) {
			double mx = 0, my = 0;
			for (long i = 0; i < n; ++i) {
				mx += rx[i];
				my += ry[i];
			}
			mx /= (double)n;
			my /= (double)n;
			double sxy = 0, sxx = 0, syy = 0;
			for (long i = 0; i < n; ++i) {
				sxy += (rx[i] - mx) * (ry[i] - my);
				sxx += (rx[i] - mx) * (rx[i] - mx);
				syy += (ry[i] - my) * (ry[i] - my);
			}
			if (sxx > 0 && syy > 0) rho = sxy / sqrt(sxx * syy);
		}
	}
	free(x);
	free(y);
	free(rx);
	free(ry);
	free(ord);
	*out = rho;
	return oom ? -1 : 0;
}

double ssReport_Spearman(const ssCsvTable *t, int a, int b)
{
	double rho = NAN;
	spearman(t, a, b, &rho);
	return rho;
}

/* The sampled-parameter columns of runs.csv: between status and the first outcome column
 * (the first "<body>.x[m]"). Constant columns and exact copies of an earlier column (one
 * shared draw) are left out. */
static int sampledColumns(const ssCsvTable *t, int *cols, int max)
{
	int first = ssCsv_Find(t, "status") + 1, last = t->cols, n = 0;
	if (first <= 0) return 0;
	for (int c = first; c < t->cols; ++c) {
		char body[128];
		if (isColumnOf(t->names[c], SS_HC_X, body, sizeof body)) {
			last = c;
			break;
		}
	}
	for (int c = first; c < last && n < max; ++c) {
		double lo = 0, hi = 0;
		if (ssCsv_Range(t, c, &lo, &hi) == 0 || !(hi > lo)) continue;
		int dup = 0;
		for (int k = 0; k < n && !dup; ++k) {
			dup = 1;
			for (int r = 0; r < t->rows && dup; ++r) {
				double u = ssCsv_At(t, r, c), v = ssCsv_At(t, r, cols[k]);
				if (!(u == v || (isnan(u) && isnan(v)))) dup = 0;
			}
		}
		if (!dup) cols[n++] = c;
	}
	return n;
}

/* One scatter panel: y column against x column of runs.csv, runs failing the limit red. */
static void scatterPanel(Fig *f, Panel *p, const ssCsvTable *t, const char *file, int xc, int yc, const Conv *cx,
                         const Conv *cy, double limitSI, int limitIsMin)
{
	int src = figSrc(f, t, file, 0);
	int q = qAdd(f, p, src, yc, -1, 0, cy->scale, -HUGE_VAL, HUGE_VAL, 0);
	if (q < 0) return;
	p->q[q].xcol = xc;
	p->q[q].xscale = cx->scale;
	srcUse(&f->src[src], xc);
	char qx[300], qy[300], tt[200], tq[220];
	gq(qx, sizeof qx, t->names[xc]);
	gq(qy, sizeof qy, t->names[yc]);
	double L = limitSI * cy->scale;
	if (isfinite(L)) {
		long fails = 0, meets = 0;
		for (int r = 0; r < t->rows; ++r) {
			double v = ssCsv_At(t, r, yc) * cy->scale;
			if (!isfinite(v) || !isfinite(ssCsv_At(t, r, xc)) || !ssRunStats_RowOk(t, r)) continue;
			if (limitIsMin ? v < L : v > L) ++fails;
			else ++meets;
		}
		panelSet(p, "L = %.10g", L);
		ssStr_Format(tt, sizeof tt, "%ld meet it", meets);
		clauseAdd(p, 1, "d%d using (column(%s)%s):(v = column(%s)%s, v %s L ? v : NaN) with points pt 7 ps 0.6 lc rgb \"#1f77b4\" title %s",
		          src, qx, cx->factor, qy, cy->factor, limitIsMin ? ">=" : "<=", gq(tq, sizeof tq, tt));
		keyEntry(p, tt);
		if (fails > 0) {
			ssStr_Format(tt, sizeof tt, "%ld fail", fails);
			clauseAdd(p, 1, "d%d using (column(%s)%s):(v = column(%s)%s, v %s L ? v : NaN) with points pt 7 ps 0.8 lc rgb \"%s\" title %s",
			          src, qx, cx->factor, qy, cy->factor, limitIsMin ? "<" : ">", kFailColor, gq(tq, sizeof tq, tt));
			keyEntry(p, tt);
		}
		ssStr_Format(tt, sizeof tt, "limit %.4g %s", L, cy->label);
		hline(p, L, kReqColor, 2, tt);
	} else {
		clauseAdd(p, 1, "d%d using (column(%s)%s):(column(%s)%s) with points pt 7 ps 0.6 lc rgb \"#1f77b4\" title \"runs\"",
		          src, qx, cx->factor, qy, cy->factor);
		keyEntry(p, "runs");
	}
	/* x range with a margin, so points are not on the frame */
	double lo = 0, hi = 0;
	if (ssCsv_Range(t, xc, &lo, &hi) > 0) {
		double span = (hi - lo) * cx->scale;
		if (!(span > 0)) span = fabs(lo * cx->scale) * 0.1 + 1e-12;
		p->xFixed = 1;
		p->x0 = lo * cx->scale - 0.04 * span;
		p->x1 = hi * cx->scale + 0.04 * span;
		/* a narrow panel: about four tics, so their labels do not run into each other */
		double raw = (p->x1 - p->x0) / 4, mag = pow(10, floor(log10(raw))), step = mag;
		if (raw / mag > 5) step = 10 * mag;
		else if (raw / mag > 2) step = 5 * mag;
		else if (raw / mag > 1) step = 2 * mag;
		panelSet(p, "set xtics %.6g", step);
		panelSet(p, "set format x \"%%.4g\"");
	}
}

/* For an outcome with a requirement: it against its three most influential sampled inputs
 * (largest |Spearman rank correlation|). */
static void scatterOutcome(Ctx *x, const ssCsvTable *t, const char *file, int yc, const char *what, int preferCm,
                           double limitSI, int limitIsMin)
{
	int in[256];
	int nin = sampledColumns(t, in, 256);
	if (nin == 0) return;
	double rho[256];
	int best[3] = {-1, -1, -1};
	for (int i = 0; i < nin; ++i) {
		if (spearman(t, in[i], yc, &rho[i]) != 0) {
			ssDiag_Add(x->diag, SS_DIAG_ERROR, NULL, 0, 0, NULL,
			           "out of memory while ranking the inputs of the '%s' scatter figures: not written", what);
			x->failed = 1;
			return;
		}
		for (int k = 0; k < 3; ++k) {
			if (!isfinite(rho[i])) break;
			if (best[k] < 0 || fabs(rho[i]) > fabs(rho[best[k]])) {
				for (int j = 2; j > k; --j) best[j] = best[j - 1];
				best[k] = i;
				break;
			}
		}
	}
	int np = 0;
	while (np < 3 && best[np] >= 0) ++np;
	if (np == 0) return;
	char nm[160], unit[32], sn[160], name[200], title[400], ylab[200];
	ssCsv_SplitName(t->names[yc], nm, sizeof nm, unit, sizeof unit);
	Conv cy = convFor(unit, preferCm);
	sanitize(sn, sizeof sn, nm);
	ssStr_Format(name, sizeof name, "scatter_%s", sn);
	ssStr_Format(title, sizeof title, "%s against its most influential sampled inputs (%s)", what, x->campaignNote);
	Fig *f = figNew(x, name, title);
	if (!f) return;
	panelLayout(f, 1, np, 0);
	ssStr_Format(ylab, sizeof ylab, "%s (%s)", what, cy.label);
	for (int k = 0; k < np; ++k) {
		Panel *p = &f->p[k];
		int xc = in[best[k]];
		char xn[160], xu[32], xl[200], pt[200];
		ssCsv_SplitName(t->names[xc], xn, sizeof xn, xu, sizeof xu);
		if (xu[0] >= '0' && xu[0] <= '9') { /* "impulse[0]": an index (sampled values are SI, no unit) */
			ssStr_Format(xn, sizeof xn, "%s", t->names[xc]);
			xu[0] = 0;
		}
		Conv cx = convFor(xu, 0);
		int sumOom = 0;
		struct fy_document *sum = ctxSummary(x, &sumOom);
		int inUnit = sumOom ? -1 : sampledUnitConv(sum, t->names[xc], &cx);
		if (inUnit < 0) f->p[k].set.failed = 1; /* out of memory: the figure is reported, not written */
		ssStr_Format(xl, sizeof xl, "%s (%s)", xn, inUnit || *xu ? cx.label : "SI");
		/* with n runs, |rho| of independent inputs is below 1.96 / sqrt(n - 1) in 95 % of
		 * campaigns: said, so that the "most influential" of many inputs is not read as an
		 * influence when it is within that noise */
		long nOk = 0;
		for (int r = 0; r < t->rows; ++r)
			nOk += ssRunStats_RowOk(t, r) && isfinite(ssCsv_At(t, r, xc)) && isfinite(ssCsv_At(t, r, yc));
		double noise = nOk > 1 ? 1.96 / sqrt((double)(nOk - 1)) : NAN;
		/* short: three panels share the width (the x label names the input) */
		ssStr_Format(pt, sizeof pt, "rank corr. %.2f, %snoise +-%.2f", rho[best[k]], fabs(rho[best[k]]) < noise ? "in " : "", noise);
		panelLabels(p, pt, xl, k == 0 ? ylab : "");
		scatterPanel(f, p, t, file, xc, yc, &cx, &cy, limitSI, limitIsMin);
	}
	figFinish(f);
}

static void plotMc(Ctx *x)
{
	char why[512];
	ssReqLimits lim;
	if (readLimits(x, x->dir, &lim) != 0) return;
	ssReport_CampaignNote(x->dir, x->campaignNote, sizeof x->campaignNote);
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
				char nm[160], unit[32], sn[160], name[200], title[240], body[64] = "";
				ssCsv_SplitName(t.names[i], nm, sizeof nm, unit, sizeof unit);
				sanitize(sn, sizeof sn, nm);
				ssStr_Format(name, sizeof name, "hist_%s", sn);
				const char *dot = strchr(nm, '.');
				if (dot) ssStr_Format(body, sizeof body, "%.*s", (int)(dot - nm), nm);
				const ssReqLimit *r = NULL;
				char rl[160];
				if (strncmp(nm, "min_clearance.", 14) == 0 && strcmp(unit, "m") == 0) {
					/* one body pair's minimum (three or more bodies): its own requirement */
					double L = ssReqLimits_For(&lim, "min_clearance", nm + 14, &r);
					ssStr_Format(rl, sizeof rl, "%s (clearance >= %.4g cm)", r ? r->name : "", L * 100);
					ssStr_Format(title, sizeof title, "Minimum clearance %s of each run", nm + 14);
					histogram(x, &t, "../runs.csv", i, name, title, "minimum clearance", 1, L, 1, rl);
				} else if (strcmp(nm, "min_clearance") == 0 && strcmp(unit, "m") == 0) {
					double L = ssReqLimits_For(&lim, "min_clearance", NULL, &r);
					ssStr_Format(rl, sizeof rl, "%s (clearance >= %.4g cm)", r ? r->name : "", L * 100);
					ssStr_Format(title, sizeof title, "Minimum clearance of each run");
					histogram(x, &t, "../runs.csv", i, name, title, "minimum clearance", 1, L, 1, rl);
					if (isfinite(L)) scatterOutcome(x, &t, "../runs.csv", i, "minimum clearance", 1, L, 1);
					int tc = ssCsv_Find(&t, "t_min_clearance[s]");
					if (tc >= 0) {
						Fig *f = figNew(x, "scatter_min_clearance_time", "");
						if (f) {
							ssStr_Format(f->title, sizeof f->title, "Minimum clearance of each run against its time (%s)",
							     x->campaignNote);
							Conv cs = convFor("s", 0), cm = convFor("m", 1);
							panelLabels(&f->p[0], NULL, "time of the minimum clearance (s)", "minimum clearance (cm)");
							scatterPanel(f, &f->p[0], &t, "../runs.csv", tc, i, &cs, &cm, L, 1);
							figFinish(f);
						}
					}
				} else if (strstr(nm, ".max_tipoff") && strcmp(unit, "rad/s") == 0) {
					double L = ssReqLimits_For(&lim, "max_tipoff_rate", body, &r);
					ssStr_Format(rl, sizeof rl, "%s (tip-off <= %.4g deg/s)", r ? r->name : "", L * 180 / kPi);
					ssStr_Format(title, sizeof title, "Maximum tip-off rate of %s in each run", body);
					histogram(x, &t, "../runs.csv", i, name, title, "maximum tip-off rate", 0, L, 0, rl);
					if (isfinite(L)) scatterOutcome(x, &t, "../runs.csv", i, "maximum tip-off rate", 0, L, 0);
				} else if (strstr(nm, ".max_coning") && strcmp(unit, "rad") == 0) {
					double L = ssReqLimits_For(&lim, "max_coning", body, &r);
					ssStr_Format(rl, sizeof rl, "%s (coning <= %.4g deg)", r ? r->name : "", L * 180 / kPi);
					ssStr_Format(title, sizeof title, "Maximum coning angle of %s in each run", body);
					histogram(x, &t, "../runs.csv", i, name, title, "maximum coning angle", 0, L, 0, rl);
					if (isfinite(L)) scatterOutcome(x, &t, "../runs.csv", i, "maximum coning angle", 0, L, 0);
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

typedef struct Cmp {
	int n;
	char label[MAX_CMP][128], file[MAX_CMP][320], envFile[MAX_CMP][320];
	ssCsvTable h[MAX_CMP], env[MAX_CMP];
	int hasEnv[MAX_CMP];
	ssReqLimits lim[MAX_CMP];
} Cmp;

/* Requirement lines of the compared scenarios: once when every scenario states the same
 * limit, else one per scenario in its colour. body NULL: quantities of no body. */
static void compareLimitLinesShown(Panel *p, const Cmp *c, const char *kind, const char *body, const char *shown,
                                   const Conv *cv, const char *what)
{
	double v[MAX_CMP];
	int ownOf[MAX_CMP]; /* the limit drawn is the owner's own requirement, not an overall one */
	int same = 1, any = 0, allOwn = 1;
	for (int i = 0; i < c->n; ++i) {
		const ssReqLimit *r = NULL;
		v[i] = ssReqLimits_For(&c->lim[i], kind, body, &r);
		/* a stage's figure names its stages for a requirement on every stage too (it is
		 * theirs); a pair's names the pair only for its own (`pair:`) requirement */
		ownOf[i] = (r && r->body[0]) || strcmp(kind, "min_clearance") != 0;
		if (isfinite(v[i])) any = 1;
		if (isfinite(v[i]) && !ownOf[i]) allOwn = 0;
		if (i > 0 && !(v[i] == v[0] || (isnan(v[i]) && isnan(v[0])))) same = 0;
	}
	if (!any) return;
	const char *rel = kind[1] == 'i' ? ">=" : "<=";
	char tt[300];
	/* a pair's clearance: named "on <pair>" only when it is the pair's own requirement; a
	 * stricter overall one (it bounds every pair) is drawn as the overall requirement it is,
	 * as the single-campaign figure does */
	if (same) {
		const char *on = allOwn ? shown : NULL;
		ssStr_Format(tt, sizeof tt, "requirement%s%s: %s %s %.4g %s", on ? " on " : "", on ? on : "", what, rel,
		     v[0] * cv->scale, cv->label);
		hline(p, v[0] * cv->scale, kReqColor, 2, tt);
		return;
	}
	for (int i = 0; i < c->n; ++i) {
		if (!isfinite(v[i])) continue;
		const char *on = ownOf[i] ? shown : NULL;
		ssStr_Format(tt, sizeof tt, "%s requirement%s%s: %s %.4g %s", c->label[i], on ? " on " : "", on ? on : "", rel,
		     v[i] * cv->scale, cv->label);
		hline(p, v[i] * cv->scale, kPalette[i % PALETTE_N], 4, tt);
	}
}

static void compareLimitLines(Panel *p, const Cmp *c, const char *kind, const char *body, const Conv *cv,
                              const char *what)
{
	compareLimitLinesShown(p, c, kind, body, body, cv, what);
}

/* The requirement lines of a per-body quantity for several bodies: bodies under the same
 * limits in every scenario share one line that names them all ("requirement on booster_1,
 * booster_2"); two lines drawn on one another would hide one's name. */
static void compareBodyLimitLines(Panel *p, const Cmp *c, const char *kind, char bodies[][64], int nb, const Conv *cv,
                                  const char *what)
{
	int done[MAX_BODIES_PLOT] = {0};
	for (int b = 0; b < nb && b < MAX_BODIES_PLOT; ++b) {
		if (done[b]) continue;
		char shown[400];
		ssStr_Format(shown, sizeof shown, "%s", bodies[b]);
		for (int o = b + 1; o < nb && o < MAX_BODIES_PLOT; ++o) {
			int same = 1;
			for (int i = 0; i < c->n && same; ++i) {
				double x1 = ssReqLimits_For(&c->lim[i], kind, bodies[b], NULL),
				       x2 = ssReqLimits_For(&c->lim[i], kind, bodies[o], NULL);
				same = x1 == x2 || (isnan(x1) && isnan(x2));
			}
			if (!same) continue;
			done[o] = 1;
			size_t n = strlen(shown);
			ssStr_Format(shown + n, sizeof shown - n, ", %s", bodies[o]);
		}
		compareLimitLinesShown(p, c, kind, bodies[b], shown, cv, what);
	}
}

/* The scenarios' clearance: the overall minimum (pair NULL), or one body pair's
 * (clearance.<pair>[m], three or more bodies) with that pair's requirement. */
static void compareClearance(Ctx *x, Cmp *c, int zoom, const char *pair)
{
	Conv ccl = convFor("m", 1);
	char col[200], name[200], title[240], yl[200];
	if (pair) {
		histNameOf(col, sizeof col, SS_HC_CLEARANCE, pair);
		ssStr_Format(name, sizeof name, "compare_clearance_%s%s", pair, zoom ? "_zoom" : "");
		ssStr_Format(title, sizeof title, "Clearance %s, scenarios compared%s", pair,
		             zoom ? ": zoomed on the requirement" : "");
		ssStr_Format(yl, sizeof yl, "clearance %s (cm)", pair);
	} else {
		ssStr_Format(col, sizeof col, "%s", histName(SS_HC_CLEARANCE));
		ssStr_Format(name, sizeof name, "%s", zoom ? "compare_clearance_zoom" : "compare_clearance");
		ssStr_Format(title, sizeof title, "%s",
		             zoom ? "Clearance, scenarios compared: zoomed on the requirement" : "Clearance, scenarios compared");
		ssStr_Format(yl, sizeof yl, "clearance (cm)");
	}
	Fig *f = figNew(x, name, title);
	if (!f) return;
	Panel *p = &f->p[0];
	panelLabels(p, NULL, "time (s)", yl);
	double mn = HUGE_VAL;
	for (int i = 0; i < c->n; ++i) {
		series(f, p, &c->h[i], c->file[i], col, &ccl, c->label[i], sty(i, 0), 0);
		int k = ssCsv_Find(&c->h[i], col);
		double lo = 0, hi = 0;
		if (k >= 0 && ssCsv_Range(&c->h[i], k, &lo, &hi) > 0) mn = fmin(mn, lo * 100);
	}
	compareLimitLines(p, c, "min_clearance", pair, &ccl, "clearance");
	double L = HUGE_VAL;
	for (int i = 0; i < c->n; ++i) {
		double v = ssReqLimits_For(&c->lim[i], "min_clearance", pair, NULL);
		if (isfinite(v)) L = fmin(L, v * 100);
	}
	if (zoom) {
		if (!isfinite(L) || !isfinite(mn)) {
			figFree(f);
			return;
		}
		zoomOnLimit(p, mn, L);
	}
	figFinish(f);
}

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
	Cmp *c = calloc(1, sizeof *c);
	if (!c) {
		ssCsv_Free(&cmp);
		x->failed = 1;
		return;
	}
	for (int r = 0; r < cmp.rows && c->n < MAX_CMP; ++r) {
		const char *sc = ssCsv_Text(&cmp, r, cs), *fo = ssCsv_Text(&cmp, r, cf);
		if (!sc || !fo) continue;
		int n = c->n;
		char rel[300];
		ssStr_Format(rel, sizeof rel, "%s/history.csv", fo);
		char *hp = ssPathJoin(x->dir, rel);
		if (!hp || ssCsv_Read(hp, &c->h[n], why, sizeof why) != 0) {
			ssDiag_Add(x->diag, SS_DIAG_WARNING, NULL, 0, 0, NULL, "%s (skipped in the figures)",
			           hp ? why : "out of memory");
			free(hp);
			continue;
		}
		free(hp);
		ssStr_Format(c->label[n], sizeof c->label[n], "%s", sc);
		ssStr_Format(c->file[n], sizeof c->file[n], "../%s", rel);
		/* each scenario's own requirements, from its run folder */
		char *fd = ssPathJoin(x->dir, fo);
		if (!fd || readLimits(x, fd, &c->lim[n]) != 0) {
			if (!fd) {
				ssDiag_Add(x->diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory while reading the comparison");
				x->failed = 1;
			}
			free(fd);
			ssCsv_Free(&c->h[n]);
			break;
		}
		free(fd);
		ssStr_Format(rel, sizeof rel, "%s/mc/envelope.csv", fo);
		char *ep = ssPathJoin(x->dir, rel);
		c->hasEnv[n] = ep && access(ep, R_OK) == 0 && ssCsv_Read(ep, &c->env[n], why, sizeof why) == 0;
		free(ep);
		ssStr_Format(c->envFile[n], sizeof c->envFile[n], "../%s", rel);
		c->n++;
	}
	ssCsv_Free(&cmp);
	int n = c->n;
	Fig *f;
	double dmax = 0;
	for (int i = 0; i < n; ++i) dmax = fmax(dmax, absMax(&c->h[i], histName(SS_HC_REL_DISTANCE)));
	Conv cd = convFor("m", dmax < 1.0), cv = convFor("m/s", 0), ct = convFor("rad/s", 0), cc = convFor("rad", 0);
	char yl[96];
	ssStr_Format(yl, sizeof yl, "relative distance (%s)", cd.label);
	if ((f = figNew(x, "compare_distance", "Relative distance, scenarios compared"))) {
		panelLabels(&f->p[0], NULL, "time (s)", yl);
		f->p[0].floorZero = 1;
		for (int i = 0; i < n; ++i) series(f, &f->p[0], &c->h[i], c->file[i], histName(SS_HC_REL_DISTANCE), &cd, c->label[i], sty(i, 0), 0);
		figFinish(f);
	}
	if ((f = figNew(x, "compare_velocity", "Relative axial velocity, scenarios compared"))) {
		panelLabels(&f->p[0], NULL, "time (s)", "relative axial velocity (m/s)");
		for (int i = 0; i < n; ++i)
			series(f, &f->p[0], &c->h[i], c->file[i], histName(SS_HC_REL_AXIAL_VELOCITY), &cv, c->label[i], sty(i, 0), 0);
		figFinish(f);
	}
	static const char *const what[2] = {"tipoff", "coning"};
	for (int w = 0; w < 2; ++w) {
		char name[64], title[160], ylab[64];
		ssStr_Format(name, sizeof name, "compare_%s", what[w]);
		ssStr_Format(title, sizeof title, "%s per stage, scenarios compared (line style: stage)",
		     w ? "Coning angle" : "Tip-off rate");
		ssStr_Format(ylab, sizeof ylab, "%s", w ? "coning angle (deg)" : "tip-off rate (deg/s)");
		if (!(f = figNew(x, name, title))) continue;
		Panel *pp = &f->p[0];
		panelLabels(pp, NULL, "time (s)", ylab);
		pp->floorZero = 1;
		char allBodies[MAX_BODIES_PLOT][64];
		int nall = 0;
		for (int i = 0; i < n; ++i) {
			char bodies[MAX_BODIES_PLOT][64];
			int nb = findBodies(&c->h[i], bodies, MAX_BODIES_PLOT);
			for (int b = 0; b < nb; ++b) {
				char col[96], tt[200];
				histNameOf(col, sizeof col, w ? SS_HC_CONING : SS_HC_TIPOFF, bodies[b]);
				ssStr_Format(tt, sizeof tt, "%s: %s", c->label[i], bodies[b]);
				series(f, pp, &c->h[i], c->file[i], col, w ? &cc : &ct, tt, sty(i, b ? 2 + b : 0), 0);
				int seen = 0;
				for (int k = 0; k < nall; ++k) seen |= !strcmp(allBodies[k], bodies[b]);
				if (!seen && nall < MAX_BODIES_PLOT) ssStr_Format(allBodies[nall++], 64, "%s", bodies[b]);
			}
		}
		/* each body's requirements, bodies under equal limits on one line */
		compareBodyLimitLines(pp, c, w ? "max_coning" : "max_tipoff_rate", allBodies, nall, w ? &cc : &ct,
		                      w ? "coning" : "tip-off");
		figFinish(f);
	}
	compareClearance(x, c, 0, NULL);
	compareClearance(x, c, 1, NULL);
	/* three or more bodies: each body pair's clearance (clearance.<a>-<b>[m]) with its own
	 * requirement, the union over the scenarios */
	{
		char pairs[32][128];
		int npairs = 0;
		for (int i = 0; i < c->n; ++i)
			for (int k = 0; k < c->h[i].cols; ++k) {
				const char *nm = c->h[i].names[k];
				char pn[128];
				if (!isColumnOf(nm, SS_HC_CLEARANCE, pn, sizeof pn) || !hasData(&c->h[i], nm)) continue;
				int j = 0;
				while (j < npairs && strcmp(pairs[j], pn)) ++j;
				if (j == npairs && npairs < 32) ssStr_Format(pairs[npairs++], sizeof pairs[0], "%s", pn);
			}
		for (int k = 0; k < npairs; ++k) {
			compareClearance(x, c, 0, pairs[k]);
			compareClearance(x, c, 1, pairs[k]);
		}
	}
	/* Monte Carlo envelopes overlaid: each scenario's min/max band (outline and a light fill
	 * in its colour) and mean */
	if (n > 0 && c->hasEnv[0]) {
		for (int k = 0; k < c->env[0].cols; ++k) {
			char nm[160], unit[32];
			ssCsv_SplitName(c->env[0].names[k], nm, sizeof nm, unit, sizeof unit);
			size_t l = strlen(nm);
			if (l < 6 || strcmp(nm + l - 5, ".mean") != 0) continue;
			char base[160], sb[160], name[200], title[240], pretty[160], ylab[200];
			ssStr_Format(base, sizeof base, "%.*s", (int)(l - 5), nm);
			sanitize(sb, sizeof sb, base);
			Quantity q = quantityOf(base, unit);
			int isClear = isQuantity(&q, SS_HC_CLEARANCE); /* overall or one body pair's: cm, and zoomed */
			Conv cu = convFor(unit, isClear);
			prettyQuantity(pretty, sizeof pretty, &q, base);
			ssStr_Format(ylab, sizeof ylab, "%s (%s)", pretty, cu.label);
			for (int zoom = 0; zoom <= isClear; ++zoom) {
				ssStr_Format(name, sizeof name, "compare_envelope_%s%s", sb, zoom ? "_zoom" : "");
				ssStr_Format(title, sizeof title, "%s: mean and min/max of the runs per scenario%s", pretty,
				     zoom ? ", zoomed on the requirement" : "");
				if (!(f = figNew(x, name, title))) continue;
				Panel *pp = &f->p[0];
				panelLabels(pp, NULL, "time (s)", ylab);
				double plo, phi;
				physicalRange(&q, &cu, &plo, &phi);
				pp->floorZero = plo == 0;
				double mn = HUGE_VAL;
				for (int i = 0; i < n; ++i) {
					if (!c->hasEnv[i]) continue;
					char cm[200], cmin[200], cmax[200], tt[240];
					ssStr_Format(cm, sizeof cm, "%s", c->env[0].names[k]);
					ssStr_Format(cmin, sizeof cmin, "%s.min[%s]", base, unit);
					ssStr_Format(cmax, sizeof cmax, "%s.max[%s]", base, unit);
					if (!hasData(&c->env[i], cm)) continue;
					ssStr_Format(tt, sizeof tt, "%s min / max", c->label[i]);
					band(f, pp, &c->env[i], c->envFile[i], cmin, NULL, 0, cmax, NULL, 0, &cu, -HUGE_VAL, HUGE_VAL, NULL, tt,
					     kPalette[i % PALETTE_N], 0, 1);
					ssStr_Format(tt, sizeof tt, "%s mean", c->label[i]);
					series(f, pp, &c->env[i], c->envFile[i], cm, &cu, tt, sty(i, 2), 0);
					int kc = ssCsv_Find(&c->env[i], cmin);
					double lo = 0, hi = 0;
					if (kc >= 0 && ssCsv_Range(&c->env[i], kc, &lo, &hi) > 0) mn = fmin(mn, lo * cu.scale);
				}
				/* the requirements of this quantity's owner (a body, a body pair), as in the
				 * single-campaign envelope figure: a pair's clearance gets that pair's limit */
				const char *owner;
				const char *kind = limitKindOf(&q, &owner);
				if (kind && strcmp(kind, "min_distance") != 0) compareLimitLines(pp, c, kind, owner, &cu, pretty);
				if (zoom) {
					double L = HUGE_VAL;
					for (int i = 0; i < n; ++i) {
						double v = ssReqLimits_For(&c->lim[i], "min_clearance", owner, NULL);
						if (isfinite(v)) L = fmin(L, v * cu.scale);
					}
					if (!isfinite(L) || !isfinite(mn)) {
						figFree(f);
						continue;
					}
					zoomOnLimit(pp, mn, L);
				}
				figFinish(f);
			}
		}
	}
	for (int i = 0; i < n; ++i) {
		ssCsv_Free(&c->h[i]);
		if (c->hasEnv[i]) ssCsv_Free(&c->env[i]);
	}
	free(c);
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
	case SS_RESULT_RARE:
		if (ssPlot_RareScripts(dir, opt, figs, diag) < 0) x.failed = 1;
		break;
	default:
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL,
		           "%s: not a result folder (no history.csv, runs.csv, envelope.csv, compare.csv or rare.json)", dir);
		x.failed = 1;
	}
	if (!x.failed && writeRenderSh(x.figDir, figs) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s/render.sh: cannot write: %s", x.figDir,
		           strerror(errno));
		x.failed = 1;
	}
	free(x.figDir);
	ssJsonRead_Free(x.summary);
	return x.failed ? -1 : figs->count - before;
}

/* One gnuplot process: the scripts of figures first..first+count-1, in that order. */
typedef struct RenderBatch {
	int first, count;
} RenderBatch;

static int pngExists(const char *figDir, const ssFigure *f)
{
	char png[128];
	ssStr_Format(png, sizeof png, "%s.png", f->name);
	char *pngPath = ssPathJoin(figDir, png);
	struct stat st;
	int ok = pngPath && stat(pngPath, &st) == 0 && st.st_size > 0;
	free(pngPath);
	return ok;
}

/* Runs every batch (up to jobs at once), each as one gnuplot process given its scripts in
 * order, with a time limit of opt->timeout per script. A batch that succeeds marks its
 * figures rendered; of a failed batch, only a single-figure batch is reported (with the first
 * line of gnuplot's complaint): a failed batch of several figures is left to the caller to
 * render figure by figure, so that the message names the script that failed. Returns the
 * number of figures rendered. */
static int runBatches(const char *exe, const char *figDir, const ssPlotOptions *opt, ssFigureList *figs,
                      const RenderBatch *batch, int nBatch, int *batchFailed, ssDiag *diag)
{
	enum { MAX_JOBS = 8, MAX_BATCH_ARGS = 512 };
	int jobs = opt->jobs < 1 ? 1 : opt->jobs > MAX_JOBS ? MAX_JOBS : opt->jobs;
	ssSpawnJob job[MAX_JOBS];
	int jobBatch[MAX_JOBS];
	memset(job, 0, sizeof job);
	for (int k = 0; k < MAX_JOBS; ++k) jobBatch[k] = -1;
	int ok = 0, next = 0, running = 0;
	while (next < nBatch || running > 0) {
		for (int k = 0; k < jobs && next < nBatch; ++k) {
			if (jobBatch[k] >= 0) continue;
			const RenderBatch *b = &batch[next];
			int n = b->count < MAX_BATCH_ARGS ? b->count : MAX_BATCH_ARGS;
			char(*script)[128] = calloc((size_t)n, sizeof *script);
			const char **argv = calloc((size_t)n + 2, sizeof *argv);
			char log[140];
			if (n == 1)
				ssStr_Format(log, sizeof log, "%s.log", figs->items[b->first].name);
			else
				ssStr_Format(log, sizeof log, ".render%d.log", k);
			char *logPath = ssPathJoin(figDir, log);
			char why[512] = "out of memory";
			int started = -1;
			if (script && argv && logPath) {
				argv[0] = exe;
				for (int i = 0; i < n; ++i) {
					ssFigure *f = &figs->items[b->first + i];
					ssStr_Format(script[i], sizeof script[i], "%s.gp", f->name);
					argv[1 + i] = script[i];
					char png[128];
					ssStr_Format(png, sizeof png, "%s.png", f->name);
					char *pngPath = ssPathJoin(figDir, png);
					if (pngPath) unlink(pngPath);
					free(pngPath);
					f->rendered = 0;
				}
				ssSpawnOptions so = {figDir, logPath, NULL, opt->timeout > 0 ? opt->timeout * n : 0};
				started = ssSpawn_Start(argv, &so, &job[k], why, sizeof why);
			}
			if (started == 0) {
				jobBatch[k] = next;
				++running;
			} else {
				batchFailed[next] = 1;
				if (n == 1)
					ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s/%s.gp: %s", figDir,
					           figs->items[b->first].name, why);
			}
			free(script);
			free(argv);
			free(logPath);
			++next;
		}
		int finished = 0;
		for (int k = 0; k < jobs; ++k) {
			if (jobBatch[k] < 0) continue;
			char why[512];
			int rc = ssSpawn_Check(&job[k], why, sizeof why);
			if (rc == -2) continue;
			int bi = jobBatch[k];
			const RenderBatch *b = &batch[bi];
			jobBatch[k] = -1;
			--running;
			++finished;
			char log[140];
			if (b->count == 1)
				ssStr_Format(log, sizeof log, "%s.log", figs->items[b->first].name);
			else
				ssStr_Format(log, sizeof log, ".render%d.log", k);
			char *logPath = ssPathJoin(figDir, log);
			int all = rc == 0;
			for (int i = 0; i < b->count && all; ++i) all = pngExists(figDir, &figs->items[b->first + i]);
			if (all) {
				for (int i = 0; i < b->count; ++i) figs->items[b->first + i].rendered = 1;
				ok += b->count;
				if (logPath) unlink(logPath);
			} else if (b->count > 1) {
				batchFailed[bi] = 1;
				if (logPath) unlink(logPath);
			} else {
				batchFailed[bi] = 1;
				/* first line of gnuplot's complaint, for the message */
				char first[300] = "";
				size_t sz = 0;
				char *txt = logPath ? ssReadFile(logPath, &sz) : NULL;
				if (txt) {
					char *s = txt;
					while (*s == '\n' || *s == ' ') ++s;
					ssStr_Format(first, sizeof first, "%.*s", (int)strcspn(s, "\n"), s);
					free(txt);
				}
				ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s/%s.gp: %s%s%s (log in %s)", figDir,
				           figs->items[b->first].name, rc < 0 ? why : "gnuplot failed", *first ? ": " : "",
				           first, log);
			}
			free(logPath);
		}
		if (!finished && running > 0) {
			struct timespec ts = {0, 2 * 1000 * 1000};
			nanosleep(&ts, NULL);
		}
	}
	return ok;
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
	if (!figDir || figs->count == 0) {
		free(exe);
		free(figDir);
		return 0;
	}
	/* Starting gnuplot (pngcairo, fonts) costs about as much CPU as drawing one figure, so the
	 * figures are shared among opt->jobs processes, each drawing its share of the scripts in
	 * one run (a 500-run campaign's 20 figures: 1.0 s of gnuplot CPU instead of 1.7 s). A
	 * script that fails stops its process; that share is then drawn again one figure per
	 * process, so the message names the failing script and the others still render. */
	int jobs = opt->jobs < 1 ? 1 : opt->jobs;
	if (jobs > figs->count) jobs = figs->count;
	RenderBatch *batch = calloc((size_t)figs->count + (size_t)jobs, sizeof *batch);
	int *failed = calloc((size_t)figs->count, sizeof *failed);
	int ok = 0;
	if (!batch || !failed) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s: out of memory while rendering the figures", figDir);
	} else {
		for (int j = 0, first = 0; j < jobs; ++j) {
			int n = (figs->count - first) / (jobs - j);
			batch[j].first = first;
			batch[j].count = n;
			first += n;
		}
		ok = runBatches(exe, figDir, opt, figs, batch, jobs, failed, diag);
		int nSingle = 0;
		for (int j = 0; j < jobs; ++j) {
			if (!failed[j] || batch[j].count == 1) continue;
			for (int i = 0; i < batch[j].count; ++i) {
				RenderBatch one = {batch[j].first + i, 1};
				batch[jobs + nSingle++] = one;
			}
		}
		if (nSingle > 0) {
			memset(failed, 0, (size_t)figs->count * sizeof *failed);
			ok += runBatches(exe, figDir, opt, figs, batch + jobs, nSingle, failed, diag);
		}
	}
	free(batch);
	free(failed);
	free(exe);
	free(figDir);
	return ok;
}
