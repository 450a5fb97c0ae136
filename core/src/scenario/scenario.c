/*
 * Scenario parser: YAML/JSON -> ssScenario (SI), with every problem collected into ssDiag
 * (file:line:column, key path, message). The format is documented in docs/scenario.md.
 *
 * The YAML tree comes from scenario/ytree.c, which keeps source positions and refuses alias
 * bombs before anything here walks the tree. Key lookups go through Map, which records the
 * keys asked for: whatever the file has that nobody asked for is an unknown key, reported
 * with the nearest valid key at that level (so the list of valid keys can never drift from
 * the code that reads them).
 */
#include "scenario/scenario.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "scenario/ytree.h"
#include "sim/sim.h"
#include "util/fsutil.h"
#include "util/sha256.h"
#include "util/strset.h"
#include "util/units.h"

#define PATH_LEN 320
#define SS_PI 3.14159265358979323846
#define MAX_ASKED 128
#define SS_TABLE_MAX_BYTES (64u << 20) /* a CSV table file: 64 MiB (millions of rows) */

/* snprintf that may truncate (paths are for messages; a cut path is still useful) */
__attribute__((format(printf, 3, 4))) static void spf(char *buf, size_t size, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(buf, size, fmt, ap);
	va_end(ap);
}

/* ------------------------------------------------------------------------------------ */
/* small helpers                                                                        */
/* ------------------------------------------------------------------------------------ */

static void *xcalloc(size_t n, size_t size)
{
	void *p = calloc(n ? n : 1, size ? size : 1);
	if (!p) {
		fprintf(stderr, "stagesep: out of memory\n");
		abort();
	}
	return p;
}

static char *xstrdup(const char *s)
{
	if (!s) return NULL;
	char *c = strdup(s);
	if (!c) {
		fprintf(stderr, "stagesep: out of memory\n");
		abort();
	}
	return c;
}

static uint64_t fnv1a64(const char *s, size_t n)
{
	uint64_t h = 0xcbf29ce484222325ull;
	for (size_t i = 0; i < n; ++i) {
		h ^= (unsigned char)s[i];
		h *= 0x100000001b3ull;
	}
	return h;
}

/* Length of path without a trailing "[digits]" copy suffix. */
static size_t pathStem(const char *path)
{
	size_t n = strlen(path);
	if (n > 2 && path[n - 1] == ']') {
		size_t i = n - 1;
		while (i > 0 && isdigit((unsigned char)path[i - 1])) --i;
		if (i > 0 && i < n - 1 && path[i - 1] == '[') return i - 1;
	}
	return n;
}

static int levenshtein(const char *a, const char *b)
{
	size_t la = strlen(a), lb = strlen(b);
	if (la > 64 || lb > 64) return 1000;
	int prev[65], cur[65];
	for (size_t j = 0; j <= lb; ++j) prev[j] = (int)j;
	for (size_t i = 1; i <= la; ++i) {
		cur[0] = (int)i;
		for (size_t j = 1; j <= lb; ++j) {
			int cost = tolower((unsigned char)a[i - 1]) == tolower((unsigned char)b[j - 1]) ? 0 : 1;
			int v = prev[j - 1] + cost;
			if (prev[j] + 1 < v) v = prev[j] + 1;
			if (cur[j - 1] + 1 < v) v = cur[j - 1] + 1;
			cur[j] = v;
		}
		memcpy(prev, cur, sizeof(int) * (lb + 1));
	}
	return prev[lb];
}

/* The closest candidate within a typo's distance, or NULL. */
static const char *nearest(const char *word, const char *const *cands, int n)
{
	const char *best = NULL;
	int bestD = INT_MAX;
	size_t lw = strlen(word);
	for (int i = 0; i < n; ++i) {
		if (!cands[i]) continue;
		int d = levenshtein(word, cands[i]);
		if (d < bestD) {
			bestD = d;
			best = cands[i];
		}
	}
	int limit = (int)(lw / 3);
	if (limit < 2) limit = 2;
	if (!best || bestD > limit || (size_t)bestD >= lw) return NULL;
	return best;
}

static void joinList(char *buf, size_t size, const char *const *items, int n)
{
	size_t used = 0;
	buf[0] = '\0';
	for (int i = 0; i < n && used + 4 < size; ++i) {
		int w = snprintf(buf + used, size - used, "%s%s", i ? ", " : "", items[i]);
		if (w < 0) break;
		used += (size_t)w;
	}
	if (used >= size) buf[size - 1] = '\0';
}

/* ------------------------------------------------------------------------------------ */
/* parse context and messages                                                           */
/* ------------------------------------------------------------------------------------ */

typedef struct P {
	const char *file;
	ssDiag *diag;
	ssScenario *s;
	ssRegistry *reg;
	int dispCap;
	int anyGeometry;
	ssStrSet instanceNames; /* explicit + assigned, for uniqueness */
	ssStrSet nextSuffix;    /* plugin name -> the next default-name suffix to try */
	const ssYNode *top;     /* the top-level mapping: where a missing top-level key is reported */
	int strictUnits;        /* a bare number for a dimensional value is an error, not a warning */
	ssYNode atolNode;       /* integrator.atol as the plugin sees it when given per state */
	char atolText[40];
} P;

static void report(P *p, ssDiagLevel level, const ssYNode *n, const char *path, const char *fmt,
                   va_list ap)
{
	char buf[1024];
	vsnprintf(buf, sizeof buf, fmt, ap);
	ssDiag_Add(p->diag, level, p->file, n ? n->line : 0, n ? n->column : 0,
	           (path && *path) ? path : NULL, "%s", buf);
}

__attribute__((format(printf, 4, 5))) static void perr(P *p, const ssYNode *n, const char *path,
                                                        const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	report(p, SS_DIAG_ERROR, n, path, fmt, ap);
	va_end(ap);
}

__attribute__((format(printf, 4, 5))) static void pwarn(P *p, const ssYNode *n, const char *path,
                                                         const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	report(p, SS_DIAG_WARNING, n, path, fmt, ap);
	va_end(ap);
}

static ssSourceLoc locOf(const ssYNode *n)
{
	ssSourceLoc l = {n ? n->line : 0, n ? n->column : 0};
	return l;
}

static const char *kindName(const ssYNode *n)
{
	n = ssYaml_Deref((ssYNode *)n);
	if (!n || ssYaml_IsNull(n)) return "nothing";
	switch (n->kind) {
	case SS_Y_SEQ: return "a list";
	case SS_Y_MAP: return "a mapping";
	default: return "a scalar";
	}
}

static void joinPath(char *out, const char *base, const char *key)
{
	if (base && *base)
		spf(out, PATH_LEN, "%s.%s", base, key);
	else
		spf(out, PATH_LEN, "%s", key);
}

static void indexPath(char *out, const char *base, int i)
{
	spf(out, PATH_LEN, "%s[%d]", base, i);
}

/* ------------------------------------------------------------------------------------ */
/* Map: a mapping with merge keys resolved, recording the keys asked for                */
/* ------------------------------------------------------------------------------------ */

typedef struct MapEntry {
	const char *key;
	ssYNode *k, *v;
	int used;
	int merged;
	uint64_t hash;
} MapEntry;

/* Keys are found through a hash index once a mapping has more than a few of them: the
 * duplicate-key check of a 200 000-key mapping took 115 s pairwise. */
#define MAP_LINEAR_KEYS 16

typedef struct Map {
	ssYNode *node;
	int n, cap;
	MapEntry *e;
	int *slots;      /* open addressing: entry index + 1, 0 empty; NULL while n <= MAP_LINEAR_KEYS */
	size_t slotCap;  /* a power of two, at least 2 n */
	const char *asked[MAX_ASKED];
	int nasked;
	char path[PATH_LEN];
	int ok;
} Map;

static size_t mapSlot(const Map *m, const char *key, uint64_t h)
{
	size_t i = (size_t)h & (m->slotCap - 1);
	while (m->slots[i]) {
		const MapEntry *e = &m->e[m->slots[i] - 1];
		if (e->hash == h && strcmp(e->key, key) == 0) break;
		i = (i + 1) & (m->slotCap - 1);
	}
	return i;
}

static void mapReindex(Map *m)
{
	size_t cap = m->slotCap ? m->slotCap : 64;
	while (cap < 2 * (size_t)m->n + 2) cap *= 2;
	free(m->slots);
	m->slots = calloc(cap, sizeof *m->slots);
	if (!m->slots) {
		fprintf(stderr, "stagesep: out of memory\n");
		abort();
	}
	m->slotCap = cap;
	for (int i = 0; i < m->n; ++i) m->slots[mapSlot(m, m->e[i].key, m->e[i].hash)] = i + 1;
}

static MapEntry *mapFindEntry(Map *m, const char *key)
{
	if (m->slots) {
		int i = m->slots[mapSlot(m, key, fnv1a64(key, strlen(key)))];
		return i ? &m->e[i - 1] : NULL;
	}
	for (int i = 0; i < m->n; ++i)
		if (strcmp(m->e[i].key, key) == 0) return &m->e[i];
	return NULL;
}

static void mapAdd(Map *m, const char *key, ssYNode *k, ssYNode *v, int merged)
{
	if (m->n == m->cap) {
		int cap = m->cap ? 2 * m->cap : 8;
		MapEntry *e = realloc(m->e, (size_t)cap * sizeof *e);
		if (!e) {
			fprintf(stderr, "stagesep: out of memory\n");
			abort();
		}
		m->e = e;
		m->cap = cap;
	}
	uint64_t h = fnv1a64(key, strlen(key));
	m->e[m->n++] = (MapEntry){key, k, v, 0, merged, h};
	if (m->slots && 2 * (size_t)m->n + 2 <= m->slotCap)
		m->slots[mapSlot(m, key, h)] = m->n;
	else if (m->n > MAP_LINEAR_KEYS)
		mapReindex(m);
}

static void mapCollect(P *p, Map *m, ssYNode *node, int merged, int depth)
{
	if (depth > 8) return;
	/* explicit keys first, so they override merged ones */
	for (int i = 0; i < node->count; ++i) {
		ssYNode *k = ssYaml_Deref(node->items[2 * i]);
		ssYNode *v = node->items[2 * i + 1];
		if (!k || k->kind != SS_Y_SCALAR) {
			if (!merged) perr(p, node->items[2 * i], m->path, "a key must be a plain name, not %s", kindName(k));
			continue;
		}
		if (k->plain && strcmp(k->text, "<<") == 0) continue;
		MapEntry *old = mapFindEntry(m, k->text);
		if (old) {
			if (!merged && !old->merged) {
				char kp[PATH_LEN];
				joinPath(kp, m->path, k->text);
				perr(p, k, kp, "duplicate key '%s' (first at line %d)", k->text, old->k->line);
			}
			continue;
		}
		mapAdd(m, k->text, k, v, merged);
	}
	for (int i = 0; i < node->count; ++i) {
		ssYNode *k = ssYaml_Deref(node->items[2 * i]);
		if (!k || k->kind != SS_Y_SCALAR || !k->plain || strcmp(k->text, "<<") != 0) continue;
		ssYNode *v = ssYaml_Deref(node->items[2 * i + 1]);
		if (v && v->kind == SS_Y_MAP) {
			mapCollect(p, m, v, 1, depth + 1);
		} else if (v && v->kind == SS_Y_SEQ) {
			for (int j = 0; j < v->count; ++j) {
				ssYNode *x = ssYaml_Deref(v->items[j]);
				if (x && x->kind == SS_Y_MAP)
					mapCollect(p, m, x, 1, depth + 1);
				else
					perr(p, v->items[j], m->path, "a merge key '<<' takes mappings, not %s", kindName(x));
			}
		} else {
			perr(p, node->items[2 * i + 1], m->path, "a merge key '<<' takes a mapping, not %s", kindName(v));
		}
	}
}

/* Opens node (alias-resolved) as a mapping; reports when it is not one. what: "a body". */
static int mapOpen(P *p, Map *m, ssYNode *node, const char *path, const char *what)
{
	memset(m, 0, sizeof *m);
	spf(m->path, sizeof m->path, "%s", path ? path : "");
	m->node = ssYaml_Deref(node);
	if (!m->node || m->node->kind != SS_Y_MAP) {
		perr(p, node, path, "expected %s (a mapping of keys), got %s", what, kindName(node));
		m->node = NULL;
		return -1;
	}
	mapCollect(p, m, m->node, 0, 0);
	m->ok = 1;
	return 0;
}

static void mapAsk(Map *m, const char *key)
{
	for (int i = 0; i < m->nasked; ++i)
		if (strcmp(m->asked[i], key) == 0) return;
	if (m->nasked < MAX_ASKED) m->asked[m->nasked++] = key;
}

/* The value of key (aliases resolved) or NULL; marks the key valid and used. */
static ssYNode *mapGet(Map *m, const char *key)
{
	mapAsk(m, key);
	MapEntry *e = mapFindEntry(m, key);
	if (!e) return NULL;
	e->used = 1;
	return ssYaml_Deref(e->v);
}

/* Like mapGet, but a null value counts as absent. */
static ssYNode *mapGetValue(Map *m, const char *key)
{
	ssYNode *v = mapGet(m, key);
	return ssYaml_IsNull(v) ? NULL : v;
}

/* Reports every key nobody asked for, with the nearest valid one; frees the map. */
static void mapClose(P *p, Map *m, const char *context)
{
	for (int i = 0; i < m->n; ++i) {
		if (m->e[i].used || m->e[i].merged) continue;
		char kp[PATH_LEN];
		joinPath(kp, m->path, m->e[i].key);
		const char *near = nearest(m->e[i].key, m->asked, m->nasked);
		char list[600];
		joinList(list, sizeof list, m->asked, m->nasked);
		if (near)
			perr(p, m->e[i].k, kp, "unknown key '%s'%s%s; did you mean '%s'?", m->e[i].key,
			     context ? " " : "", context ? context : "", near);
		else
			perr(p, m->e[i].k, kp, "unknown key '%s'%s%s; valid keys: %s", m->e[i].key,
			     context ? " " : "", context ? context : "", list);
	}
	free(m->e);
	free(m->slots);
	memset(m, 0, sizeof *m);
}

/* ------------------------------------------------------------------------------------ */
/* scalars                                                                              */
/* ------------------------------------------------------------------------------------ */

static int isScalar(const ssYNode *v) { return v && v->kind == SS_Y_SCALAR && !ssYaml_IsNull(v); }

static int getString(P *p, ssYNode *v, const char *path, const char **out)
{
	v = ssYaml_Deref(v);
	if (!isScalar(v)) {
		perr(p, v, path, "expected a text value, got %s", kindName(v));
		return -1;
	}
	*out = v->text;
	return 0;
}

static int isIdentifier(const char *s)
{
	if (!*s) return 0;
	for (; *s; ++s)
		if (!isalnum((unsigned char)*s) && *s != '_' && *s != '-') return 0;
	return 1;
}

static int getBool(P *p, ssYNode *v, const char *path, int *out)
{
	v = ssYaml_Deref(v);
	if (isScalar(v)) {
		static const char *const yes[] = {"true", "True", "TRUE", "yes", "Yes", "on"};
		static const char *const no[] = {"false", "False", "FALSE", "no", "No", "off"};
		for (size_t i = 0; i < sizeof yes / sizeof yes[0]; ++i) {
			if (strcmp(v->text, yes[i]) == 0) {
				*out = 1;
				return 0;
			}
			if (strcmp(v->text, no[i]) == 0) {
				*out = 0;
				return 0;
			}
		}
	}
	perr(p, v, path, "expected true or false, got %s%s%s%s", isScalar(v) ? "'" : "",
	     isScalar(v) ? v->text : kindName(v), isScalar(v) ? "'" : "", "");
	return -1;
}

/* Any mapping where a number is expected is read as a dispersion. */
static int isDispersionMap(ssYNode *v)
{
	v = ssYaml_Deref(v);
	return v && v->kind == SS_Y_MAP;
}

/* A dimensional value is one whose SI unit is anything but "1" (angles in rad count: a bare
 * 45 would be 45 rad). A bare non-zero number there is taken as SI and said so, once per
 * value (docs/scenario.md "Units"); zero is zero in every unit and never flagged. */
static int isBareNumber(ssYNode *v, const char *unit, double x)
{
	if (!unit || !*unit || !strcmp(unit, "1") || x == 0) return 0;
	double value;
	const char *rest;
	return ssUnits_Split(v->text, &value, &rest) == 0 && !*rest;
}

static int bareNumberCheck(P *p, ssYNode *v, const char *path, const char *unit, double x)
{
	if (!isBareNumber(v, unit, x)) return 0;
	if (p->strictUnits) {
		perr(p, v, path, "the number %s has no unit (--strict-units): write it with one, e.g. '%s %s'", v->text,
		     v->text, unit);
		return -1;
	}
	pwarn(p, v, path, "the number %s has no unit: read as %s %s (SI); write the unit to say so", v->text, v->text,
	      unit);
	return 0;
}

/* The bare numbers of one dispersion (nominal, tol, lo, hi): said in one message at the
 * first of them, not one warning per key ("500 (nominal) and 2 (tol)"). */
typedef struct BareNumbers {
	int count;
	ssYNode *first;
	char list[200];
} BareNumbers;

static void noteBare(BareNumbers *b, ssYNode *v, const char *key, const char *unit, double x)
{
	v = ssYaml_Deref(v);
	if (!isBareNumber(v, unit, x)) return;
	if (!b->first) b->first = v;
	size_t n = strlen(b->list);
	snprintf(b->list + n, sizeof b->list - n, "%s%s (%s)", b->count ? ", " : "", v->text, key);
	b->count++;
}

static int reportBare(P *p, const BareNumbers *b, const char *path, const char *unit)
{
	const char *many = b->count > 1 ? "s" : "", *verb = b->count > 1 ? "have" : "has";
	if (p->strictUnits) {
		perr(p, b->first, path, "the number%s %s %s no unit (--strict-units): write %s with one, e.g. '%s %s'", many,
		     b->list, verb, b->count > 1 ? "them" : "it", b->first->text, unit);
		return -1;
	}
	pwarn(p, b->first, path, "the number%s %s %s no unit: read as %s (SI); write the unit to say so", many, b->list,
	      verb, unit);
	return 0;
}

/* A number with an optional unit, converted to unit. No dispersion. checkBare: flag a bare
 * number for a dimensional value (inline table cells are not flagged: their columns'
 * units are the parameter's documented SI units). */
static int getNumberAs(P *p, ssYNode *v, const char *path, const char *unit, double *out, int checkBare);

static int getNumber(P *p, ssYNode *v, const char *path, const char *unit, double *out)
{
	return getNumberAs(p, v, path, unit, out, 1);
}

static int getNumberAs(P *p, ssYNode *v, const char *path, const char *unit, double *out, int checkBare)
{
	v = ssYaml_Deref(v);
	if (!isScalar(v)) {
		if (v && v->kind == SS_Y_MAP)
			perr(p, v, path, "a dispersion is not allowed here; give a number%s%s", unit && strcmp(unit, "1") ? " in " : "",
			     unit && strcmp(unit, "1") ? unit : "");
		else
			perr(p, v, path, "expected a number%s%s, got %s", unit && strcmp(unit, "1") ? " in " : "",
			     unit && strcmp(unit, "1") ? unit : "", kindName(v));
		return -1;
	}
	char err[512];
	if (ssUnits_Convert(v->text, unit, out, err, sizeof err) != 0) {
		perr(p, v, path, "%s", err);
		return -1;
	}
	return checkBare ? bareNumberCheck(p, v, path, unit, *out) : 0;
}

static void formatBounds(char *buf, size_t size, double lo, double hi, int loExclusive, const char *unit)
{
	const char *u = (unit && *unit && strcmp(unit, "1") != 0) ? unit : "";
	const char *sp = *u ? " " : "";
	if (isfinite(lo) && isfinite(hi))
		spf(buf, size, "must be in %s%g, %g]%s%s", loExclusive ? "(" : "[", lo, hi, sp, u);
	else if (isfinite(lo))
		spf(buf, size, "must be %s %g%s%s", loExclusive ? ">" : ">=", lo, sp, u);
	else if (isfinite(hi))
		spf(buf, size, "must be <= %g%s%s", hi, sp, u);
	else
		spf(buf, size, "has no bounds");
}

static int checkBounds(P *p, ssYNode *v, const char *path, const char *name, double x, double lo,
                       double hi, int loExclusive, const char *unit)
{
	int bad = (isfinite(lo) && (loExclusive ? x <= lo : x < lo)) || (isfinite(hi) && x > hi);
	if (!bad) return 0;
	char b[160];
	formatBounds(b, sizeof b, lo, hi, loExclusive, unit);
	const char *u = (unit && *unit && strcmp(unit, "1") != 0) ? unit : "";
	perr(p, v, path, "%s = %g%s%s is out of bounds: it %s", name, x, *u ? " " : "", u, b);
	return -1;
}

/* ------------------------------------------------------------------------------------ */
/* dispersions                                                                          */
/* ------------------------------------------------------------------------------------ */

typedef struct Disp {
	int present;
	ssDistKind kind;
	double sd, halfWidth, lo, hi; /* lo/hi NAN when not given */
	double sigma;                 /* sigma level of tol (1 for uniform and fixed) */
	int shared;
	const char *group;
	double rho;
	ssSourceLoc loc;
	ssYNode *node;
	char unit[32];    /* as written with the nominal (displayUnit) */
	double unitScale;
} Disp;

typedef enum DispRule {
	DISP_NO = 0,          /* not a dispersible value here */
	DISP_YES = 1,
	DISP_NO_FLAG = 2,     /* the plugin flags the parameter NO_DISPERSION */
	DISP_NOT_REAL = 3,    /* INT/BOOL/...: only real numbers disperse */
} DispRule;

/* The unit a value is shown in: as written ("2 mm" gives mm), or for a bare SI number its SI
 * unit with angles in deg (what an engineer reads). *scale = the unit's size in SI. */
static void displayUnit(ssYNode *v, const char *siUnit, char *out, size_t size, double *scale)
{
	const char *si = siUnit && *siUnit ? siUnit : "1";
	spf(out, size, "%s", strcmp(si, "1") ? si : "");
	*scale = 1.0;
	if (!strcmp(si, "rad") || !strcmp(si, "rad/s")) {
		spf(out, size, "%s", !strcmp(si, "rad") ? "deg" : "deg/s");
		*scale = 3.14159265358979323846 / 180.0;
	}
	v = ssYaml_Deref(v);
	double value, k;
	const char *u = NULL;
	char one[96], err[256];
	if (!isScalar(v) || ssUnits_Split(v->text, &value, &u) != 0 || !u || !*u || strlen(u) >= size) return;
	spf(one, sizeof one, "1 %s", u);
	if (ssUnits_Convert(one, si, &k, err, sizeof err) != 0 || !(k > 0)) return;
	spf(out, size, "%s", u);
	*scale = k;
}

/* A REAL value: a number with an optional unit, or a dispersion mapping. */
static int parseReal(P *p, ssYNode *v, const char *path, const char *unit, DispRule rule,
                     const char *noDispWhy, double *nominal, Disp *d)
{
	memset(d, 0, sizeof *d);
	v = ssYaml_Deref(v);
	if (!v || v->kind != SS_Y_MAP || !isDispersionMap(v)) return getNumber(p, v, path, unit, nominal);
	if (rule != DISP_YES) {
		if (rule == DISP_NO_FLAG)
			perr(p, v, path, "this parameter is a structural choice and cannot be dispersed (NO_DISPERSION); give a number");
		else
			perr(p, v, path, "a dispersion is not allowed here%s%s; give a number", noDispWhy ? " " : "",
			     noDispWhy ? noDispWhy : "");
		return -1;
	}
	Map m;
	if (mapOpen(p, &m, v, path, "a dispersion") != 0) return -1;
	int bad = 0;
	d->node = v;
	d->loc = locOf(v);
	d->kind = SS_DIST_NORMAL;
	d->lo = d->hi = NAN;
	char kp[PATH_LEN];
	BareNumbers bare = {0};

	ssYNode *x = mapGetValue(&m, "nominal");
	joinPath(kp, path, "nominal");
	if (!x) {
		perr(p, v, path, "a dispersion needs 'nominal' (keys: nominal, tol, sigma, dist, lo, hi, shared, group, rho)");
		bad = 1;
	} else if (getNumberAs(p, x, kp, unit, nominal, 0) != 0) {
		bad = 1;
	} else {
		displayUnit(x, unit, d->unit, sizeof d->unit, &d->unitScale);
		noteBare(&bare, x, "nominal", unit, *nominal);
	}

	if ((x = mapGetValue(&m, "dist")) != NULL) {
		static const char *const names[] = {"normal", "uniform", "truncnormal", "fixed"};
		joinPath(kp, path, "dist");
		const char *t = NULL;
		if (getString(p, x, kp, &t) != 0) {
			bad = 1;
		} else {
			int found = 0;
			for (int i = 0; i < 4; ++i)
				if (strcasecmp(t, names[i]) == 0) {
					d->kind = (ssDistKind)(SS_DIST_NORMAL + i);
					found = 1;
				}
			if (!found) {
				const char *near = nearest(t, names, 4);
				if (near)
					perr(p, x, kp, "unknown distribution '%s'; did you mean '%s'? (normal, uniform, truncnormal, fixed)", t, near);
				else
					perr(p, x, kp, "unknown distribution '%s' (normal, uniform, truncnormal, fixed)", t);
				bad = 1;
			}
		}
	}

	double sigma = 3.0;
	if ((x = mapGetValue(&m, "sigma")) != NULL) {
		joinPath(kp, path, "sigma");
		if (getNumber(p, x, kp, "1", &sigma) != 0)
			bad = 1;
		else if (!(sigma > 0)) {
			perr(p, x, kp, "sigma (the sigma level of the tolerance) must be > 0, got %g", sigma);
			bad = 1;
		}
	}

	double tol = 0;
	int haveTol = 0;
	if ((x = mapGetValue(&m, "tol")) != NULL) {
		joinPath(kp, path, "tol");
		double pv;
		const char *pu;
		if (isScalar(x) && ssUnits_Split(x->text, &pv, &pu) == 0 &&
		    (strcmp(pu, "%") == 0 || strcmp(pu, "percent") == 0)) {
			if (!bad && *nominal == 0) {
				perr(p, x, kp, "a tolerance in percent of a zero nominal is zero; give an absolute tolerance%s%s (e.g. 'tol: 0.1%s%s')",
				     unit && strcmp(unit, "1") ? " in " : "", unit && strcmp(unit, "1") ? unit : "",
				     unit && strcmp(unit, "1") ? " " : "", unit && strcmp(unit, "1") ? unit : "");
				bad = 1;
			} else {
				tol = fabs(*nominal) * pv / 100.0;
				haveTol = 1;
			}
		} else if (getNumberAs(p, x, kp, unit, &tol, 0) != 0) {
			bad = 1;
		} else {
			haveTol = 1;
			noteBare(&bare, x, "tol", unit, tol);
		}
		if (haveTol && tol < 0) {
			perr(p, x, kp, "a tolerance must be >= 0, got %g", tol);
			bad = 1;
		}
	}
	if (!haveTol && !bad && d->kind != SS_DIST_FIXED && !mapFindEntry(&m, "tol")) {
		perr(p, v, path, "a dispersion needs 'tol' (absolute, or '5 %%' of the nominal) unless dist is fixed");
		bad = 1;
	}

	if ((x = mapGetValue(&m, "lo")) != NULL) {
		joinPath(kp, path, "lo");
		if (getNumberAs(p, x, kp, unit, &d->lo, 0) != 0) bad = 1;
		else noteBare(&bare, x, "lo", unit, d->lo);
	}
	if ((x = mapGetValue(&m, "hi")) != NULL) {
		joinPath(kp, path, "hi");
		if (getNumberAs(p, x, kp, unit, &d->hi, 0) != 0) bad = 1;
		else noteBare(&bare, x, "hi", unit, d->hi);
	}
	if (bare.count > 0 && reportBare(p, &bare, path, unit) != 0) bad = 1;
	if ((!isnan(d->lo) || !isnan(d->hi)) && d->kind != SS_DIST_TRUNCNORMAL && !bad) {
		perr(p, v, path, "lo and hi only apply to dist: truncnormal");
		bad = 1;
	}
	if (!bad && d->kind == SS_DIST_TRUNCNORMAL) {
		if (!isnan(d->lo) && !isnan(d->hi) && !(d->lo < d->hi)) {
			perr(p, v, path, "truncation bounds need lo < hi (got lo = %g, hi = %g)", d->lo, d->hi);
			bad = 1;
		} else if ((!isnan(d->lo) && *nominal < d->lo) || (!isnan(d->hi) && *nominal > d->hi)) {
			perr(p, v, path, "the nominal %g lies outside the truncation bounds [%g, %g]", *nominal,
			     isnan(d->lo) ? -HUGE_VAL : d->lo, isnan(d->hi) ? HUGE_VAL : d->hi);
			bad = 1;
		}
	}

	if ((x = mapGetValue(&m, "shared")) != NULL) {
		joinPath(kp, path, "shared");
		if (getBool(p, x, kp, &d->shared) != 0) bad = 1;
	}
	if ((x = mapGetValue(&m, "group")) != NULL) {
		joinPath(kp, path, "group");
		if (getString(p, x, kp, &d->group) != 0) bad = 1;
	}
	d->rho = d->group ? 1.0 : 0.0;
	if ((x = mapGetValue(&m, "rho")) != NULL) {
		joinPath(kp, path, "rho");
		if (getNumber(p, x, kp, "1", &d->rho) != 0) {
			bad = 1;
		} else if (!(d->rho >= -1 && d->rho <= 1)) {
			perr(p, x, kp, "a correlation rho must be in [-1, 1], got %g", d->rho);
			bad = 1;
		} else if (!d->group) {
			perr(p, x, kp, "rho is the correlation with a group: give 'group' too");
			bad = 1;
		}
	}
	mapClose(p, &m, "in a dispersion");
	if (bad) return -1;

	d->sigma = (d->kind == SS_DIST_NORMAL || d->kind == SS_DIST_TRUNCNORMAL) ? sigma : 1.0;
	switch (d->kind) {
	case SS_DIST_NORMAL:
	case SS_DIST_TRUNCNORMAL: d->sd = tol / sigma; break;
	case SS_DIST_UNIFORM: d->halfWidth = tol; break;
	default: break;
	}
	d->present = 1;
	return 0;
}

/* Appends one dispersion record. offset shifts nominal and truncation bounds (azimuths). */
static void addDispersion(P *p, const Disp *d, double *target, double nominal, const char *recPath,
                          int copy, double minV, double maxV, const char *errPath, const char *unit)
{
	ssScenario *s = p->s;
	if (s->dispersionCount == p->dispCap) {
		int cap = p->dispCap ? 2 * p->dispCap : 16;
		ssDispersion *a = realloc(s->dispersions, (size_t)cap * sizeof *a);
		if (!a) abort();
		s->dispersions = a;
		p->dispCap = cap;
	}
	ssDispersion *r = &s->dispersions[s->dispersionCount++];
	memset(r, 0, sizeof *r);
	r->target = target;
	r->nominal = nominal;
	r->kind = d->kind;
	r->sd = d->sd;
	r->halfWidth = d->halfWidth;
	r->lo = isnan(d->lo) ? minV : d->lo;
	r->hi = isnan(d->hi) ? maxV : d->hi;
	r->minValue = minV;
	r->maxValue = maxV;
	r->path = xstrdup(recPath);
	r->streamId = fnv1a64(recPath, pathStem(recPath));
	r->copy = d->shared ? 0 : copy;
	r->group = xstrdup(d->group);
	r->rho = d->rho;
	/* from the spread actually drawn, so a per-copy scaling of sd stays consistent */
	r->sigmaLevel = d->sigma;
	r->tol = d->kind == SS_DIST_UNIFORM ? d->halfWidth
	         : d->kind == SS_DIST_FIXED ? 0.0 : d->sd * d->sigma;
	r->siUnit = xstrdup(unit);
	r->loc = d->loc;
	spf(r->unit, sizeof r->unit, "%s", d->unit);
	r->unitScale = d->unitScale > 0 ? d->unitScale : 1.0;
	r->sameDrawAs = -1;
	if (d->shared && copy > 0)
		for (int i = 0; i < s->dispersionCount - 1; ++i)
			if (s->dispersions[i].streamId == r->streamId && s->dispersions[i].sameDrawAs < 0) {
				r->sameDrawAs = i;
				break;
			}
	/* a draw outside the parameter's bounds fails its run: say so now when the spread
	 * reaches that far (uniform: always possible; normal: beyond 3 sd counted as likely) */
	double reach = d->kind == SS_DIST_UNIFORM ? d->halfWidth
	               : d->kind == SS_DIST_NORMAL ? 3 * d->sd
	                                           : 0;
	if (reach > 0 && ((isfinite(minV) && nominal - reach < minV) || (isfinite(maxV) && nominal + reach > maxV)) &&
	    copy == 0) {
		char b[160];
		formatBounds(b, sizeof b, minV, maxV, 0, unit);
		pwarn(p, d->node, errPath, "the dispersion reaches outside the bounds (value %s); runs drawing there fail", b);
	}
}

/* ------------------------------------------------------------------------------------ */
/* bodies                                                                               */
/* ------------------------------------------------------------------------------------ */

static const char *const kXYZ[3] = {"x", "y", "z"};
static const char *const kEuler[3] = {"phi", "theta", "psi"};
static const char *const kPQR[3] = {"p", "q", "r"};
static const char *const kUVW[3] = {"u", "v", "w"};

/* Three numbers [a, b, c]; each may be a dispersion when dispBase != NULL (record path
 * dispBase.<comp>). */
static int parseVec3(P *p, ssYNode *v, const char *path, const char *unit, double out[3],
                     const char *dispBase, const char *const comps[3])
{
	v = ssYaml_Deref(v);
	if (!v || v->kind != SS_Y_SEQ || v->count != 3) {
		if (v && v->kind == SS_Y_SEQ)
			perr(p, v, path, "expected a list of 3 numbers, got %d", v->count);
		else
			perr(p, v, path, "expected a list of 3 numbers [x, y, z]%s%s, got %s", unit ? " in " : "",
			     unit ? unit : "", kindName(v));
		return -1;
	}
	int bad = 0;
	for (int k = 0; k < 3; ++k) {
		char ep[PATH_LEN];
		indexPath(ep, path, k);
		Disp d;
		if (parseReal(p, v->items[k], ep, unit, dispBase ? DISP_YES : DISP_NO, NULL, &out[k], &d) != 0) {
			bad = 1;
			continue;
		}
		if (d.present) {
			char rp[PATH_LEN];
			joinPath(rp, dispBase, comps[k]);
			addDispersion(p, &d, &out[k], out[k], rp, 0, -HUGE_VAL, HUGE_VAL, ep, unit);
		}
	}
	return bad ? -1 : 0;
}

/* A number of a body: may be dispersed (record bodies.<name>.<key>). */
static int bodyReal(P *p, Map *m, const char *key, const char *recKey, const char *unit, double *slot,
                    const char *dispBase, int required, double lo, int loExclusive, const char *what)
{
	char kp[PATH_LEN], rp[PATH_LEN];
	joinPath(kp, m->path, key);
	ssYNode *v = mapGetValue(m, key);
	if (!v) {
		if (required) {
			perr(p, m->node, kp, "missing %s '%s' (%s)", what, key, unit);
			return -1;
		}
		return 0;
	}
	Disp d;
	if (parseReal(p, v, kp, unit, DISP_YES, NULL, slot, &d) != 0) return -1;
	if (checkBounds(p, v, kp, key, *slot, lo, HUGE_VAL, loExclusive, unit) != 0) return -1;
	if (d.present) {
		joinPath(rp, dispBase, recKey);
		addDispersion(p, &d, slot, *slot, rp, 0, loExclusive ? nextafter(lo, HUGE_VAL) : lo, HUGE_VAL, kp, unit);
	}
	return 0;
}

/* Eigenvalues of a symmetric 3x3 matrix (trigonometric method). */
static void symEigen3(const double a[3][3], double ev[3])
{
	double p1 = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
	double q = (a[0][0] + a[1][1] + a[2][2]) / 3;
	if (p1 == 0) {
		ev[0] = a[0][0];
		ev[1] = a[1][1];
		ev[2] = a[2][2];
		return;
	}
	double p2 = (a[0][0] - q) * (a[0][0] - q) + (a[1][1] - q) * (a[1][1] - q) + (a[2][2] - q) * (a[2][2] - q) + 2 * p1;
	double pp = sqrt(p2 / 6);
	double b[3][3];
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j) b[i][j] = (a[i][j] - (i == j ? q : 0)) / pp;
	double r = (b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1]) - b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0]) +
	            b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0])) / 2;
	double phi = r <= -1 ? SS_PI / 3 : r >= 1 ? 0 : acos(r) / 3;
	ev[0] = q + 2 * pp * cos(phi);
	ev[2] = q + 2 * pp * cos(phi + 2 * SS_PI / 3);
	ev[1] = 3 * q - ev[0] - ev[2];
}

static void checkInertia(P *p, ssYNode *node, const char *path, const double in[6])
{
	/* I = [[Ix,-Ixy,-Ixz],[-Ixy,Iy,-Iyz],[-Ixz,-Iyz,Iz]] */
	double a[3][3] = {{in[0], -in[3], -in[4]}, {-in[3], in[1], -in[5]}, {-in[4], -in[5], in[2]}};
	double ev[3];
	symEigen3(a, ev);
	double scale = fabs(ev[0]) + fabs(ev[1]) + fabs(ev[2]);
	double eps = 1e-12 * scale;
	if (ev[0] <= eps || ev[1] <= eps || ev[2] <= eps) {
		perr(p, node, path, "inertia tensor is not positive definite (principal moments %g, %g, %g kg m^2)",
		     ev[0], ev[1], ev[2]);
		return;
	}
	for (int i = 0; i < 3; ++i) {
		if (ev[i] > ev[(i + 1) % 3] + ev[(i + 2) % 3] + eps) {
			perr(p, node, path,
			     "inertia tensor is not physical: principal moments %g, %g, %g kg m^2 violate the triangle inequality",
			     ev[0], ev[1], ev[2]);
			return;
		}
	}
}

static const char *const kShapes[] = {"sphere", "box", "capsule", "cylinder", "cone",
                                      "frustum", "tube", "hull", "mesh"};

static int geomLength(P *p, Map *m, const char *key, double *out, int required, double lo, int loExclusive)
{
	char kp[PATH_LEN];
	joinPath(kp, m->path, key);
	ssYNode *v = mapGetValue(m, key);
	if (!v) {
		if (required) {
			perr(p, m->node, kp, "missing '%s' (m)", key);
			return -1;
		}
		return 0;
	}
	Disp d;
	if (parseReal(p, v, kp, "m", DISP_NO, "(geometry is not dispersed)", out, &d) != 0) return -1;
	return checkBounds(p, v, kp, key, *out, lo, HUGE_VAL, loExclusive, "m");
}

static char *resolveFile(const char *dir, const char *name)
{
	if (name[0] == '/' || !dir) return xstrdup(name);
	char *j = ssPathJoin(dir, name);
	if (!j) abort();
	return j;
}

static void parsePart(P *p, ssYNode *node, const char *path, int index, ssGeomPart *g)
{
	Map m;
	g->loc = locOf(node);
	if (mapOpen(p, &m, node, path, "a geometry part") != 0) return;
	ssYNode *v;
	char kp[PATH_LEN];
	const char *shape = NULL;
	int si = -1;
	joinPath(kp, path, "shape");
	if ((v = mapGetValue(&m, "shape")) == NULL) {
		perr(p, m.node, kp, "missing 'shape' (sphere, box, capsule, cylinder, cone, frustum, tube, hull, mesh)");
	} else if (getString(p, v, kp, &shape) == 0) {
		for (int i = 0; i < 9; ++i)
			if (strcasecmp(shape, kShapes[i]) == 0) si = i;
		if (si < 0) {
			const char *near = nearest(shape, kShapes, 9);
			if (near)
				perr(p, v, kp, "unknown shape '%s'; did you mean '%s'?", shape, near);
			else
				perr(p, v, kp, "unknown shape '%s' (sphere, box, capsule, cylinder, cone, frustum, tube, hull, mesh)", shape);
		}
	}
	const char *name = NULL;
	joinPath(kp, path, "name");
	if ((v = mapGetValue(&m, "name")) != NULL) getString(p, v, kp, &name);
	char defName[64];
	spf(defName, sizeof defName, "%s_%d", si >= 0 ? kShapes[si] : "part", index);
	g->name = xstrdup(name ? name : defName);

	if ((v = mapGetValue(&m, "position")) != NULL) {
		joinPath(kp, path, "position");
		parseVec3(p, v, kp, "m", g->position, NULL, kXYZ);
	}
	if ((v = mapGetValue(&m, "euler")) != NULL) {
		joinPath(kp, path, "euler");
		parseVec3(p, v, kp, "rad", g->euler, NULL, kEuler);
	}
	switch (si) {
	case 0:
		g->kind = SS_SHAPE_SPHERE;
		geomLength(p, &m, "radius", &g->dims[0], 1, 0, 1);
		break;
	case 1:
		g->kind = SS_SHAPE_BOX;
		joinPath(kp, path, "size");
		if ((v = mapGetValue(&m, "size")) == NULL) {
			perr(p, m.node, kp, "missing 'size' [length x, y, z] (m)");
		} else if (parseVec3(p, v, kp, "m", g->dims, NULL, kXYZ) == 0) {
			for (int k = 0; k < 3; ++k)
				if (!(g->dims[k] > 0)) {
					perr(p, v, kp, "box lengths must be > 0 m, got %g", g->dims[k]);
					break;
				}
		}
		break;
	case 2:
		g->kind = SS_SHAPE_CAPSULE;
		geomLength(p, &m, "radius", &g->dims[0], 1, 0, 1);
		geomLength(p, &m, "length", &g->dims[1], 1, 0, 0);
		break;
	case 3:
		g->kind = SS_SHAPE_CYLINDER;
		geomLength(p, &m, "radius", &g->dims[0], 1, 0, 1);
		geomLength(p, &m, "length", &g->dims[1], 1, 0, 1);
		break;
	case 4: {
		g->kind = SS_SHAPE_FRUSTUM;
		double r = 0;
		geomLength(p, &m, "radius", &r, 1, 0, 1);
		geomLength(p, &m, "length", &g->dims[2], 1, 0, 1);
		int front = 1;
		joinPath(kp, path, "apex");
		if ((v = mapGetValue(&m, "apex")) != NULL) {
			const char *a = NULL;
			if (getString(p, v, kp, &a) == 0) {
				if (strcasecmp(a, "back") == 0)
					front = 0;
				else if (strcasecmp(a, "front") != 0)
					perr(p, v, kp, "apex must be 'front' (+x) or 'back' (-x), got '%s'", a);
			}
		}
		g->dims[0] = front ? r : 0;
		g->dims[1] = front ? 0 : r;
		break;
	}
	case 5:
		g->kind = SS_SHAPE_FRUSTUM;
		geomLength(p, &m, "back_radius", &g->dims[0], 1, 0, 0);
		geomLength(p, &m, "front_radius", &g->dims[1], 1, 0, 0);
		geomLength(p, &m, "length", &g->dims[2], 1, 0, 1);
		if (g->dims[0] == 0 && g->dims[1] == 0) perr(p, m.node, path, "a frustum needs one radius > 0");
		break;
	case 6:
		g->kind = SS_SHAPE_TUBE;
		if (geomLength(p, &m, "inner_radius", &g->dims[0], 1, 0, 0) == 0 &&
		    geomLength(p, &m, "outer_radius", &g->dims[1], 1, 0, 1) == 0 && !(g->dims[1] > g->dims[0])) {
			joinPath(kp, path, "outer_radius");
			perr(p, mapGetValue(&m, "outer_radius"), kp, "outer_radius (%g m) must exceed inner_radius (%g m)",
			     g->dims[1], g->dims[0]);
		}
		geomLength(p, &m, "length", &g->dims[2], 1, 0, 1);
		break;
	case 7:
		g->kind = SS_SHAPE_HULL;
		joinPath(kp, path, "points");
		if ((v = mapGetValue(&m, "points")) == NULL || v->kind != SS_Y_SEQ || v->count < 4) {
			perr(p, v ? v : m.node, kp, "a hull needs 'points': a list of at least 4 points [x, y, z] (m)");
		} else {
			g->pointCount = v->count;
			g->points = xcalloc((size_t)v->count * 3, sizeof(double));
			for (int i = 0; i < v->count; ++i) {
				char ep[PATH_LEN];
				indexPath(ep, kp, i);
				parseVec3(p, v->items[i], ep, "m", &g->points[3 * i], NULL, kXYZ);
			}
		}
		break;
	case 8: {
		g->kind = SS_SHAPE_MESH;
		joinPath(kp, path, "file");
		const char *f = NULL;
		if ((v = mapGetValue(&m, "file")) == NULL) {
			perr(p, m.node, kp, "a mesh needs 'file' (an STL file, relative to the scenario's folder)");
		} else if (getString(p, v, kp, &f) == 0) {
			g->file = resolveFile(p->s->dir, f);
			if (access(g->file, R_OK) != 0)
				perr(p, v, kp, "cannot read mesh file '%s' (%s): %s", f, g->file, strerror(errno));
		}
		break;
	}
	default:
		/* unknown shape: accept any key silently rather than pile up messages */
		for (int i = 0; i < m.n; ++i) m.e[i].used = 1;
		break;
	}
	char ctx[64];
	spf(ctx, sizeof ctx, "for shape %s", si >= 0 ? kShapes[si] : "?");
	mapClose(p, &m, ctx);
}

static void parseBody(P *p, ssYNode *node, const char *path, ssBodyDef *b, int index)
{
	Map m;
	b->loc = locOf(node);
	if (mapOpen(p, &m, node, path, "a body") != 0) return;
	ssYNode *v;
	char kp[PATH_LEN], base[PATH_LEN];
	joinPath(kp, path, "name");
	const char *name = NULL;
	if ((v = mapGetValue(&m, "name")) == NULL) {
		perr(p, m.node, kp, "missing body 'name'");
	} else if (getString(p, v, kp, &name) == 0) {
		if (!isIdentifier(name)) {
			perr(p, v, kp, "body name '%s' may only use letters, digits, '_' and '-'", name);
		} else {
			for (int i = 0; i < index; ++i)
				if (p->s->bodies[i].name && strcmp(p->s->bodies[i].name, name) == 0)
					perr(p, v, kp, "duplicate body name '%s' (also bodies[%d])", name, i);
		}
	}
	char defName[32];
	spf(defName, sizeof defName, "body%d", index);
	b->name = xstrdup(name ? name : defName);
	spf(base, sizeof base, "bodies.%s", b->name);

	bodyReal(p, &m, "mass", "mass", "kg", &b->mass, base, 1, 0, 1, "body");

	joinPath(kp, path, "inertia");
	if ((v = mapGetValue(&m, "inertia")) == NULL) {
		perr(p, m.node, kp, "missing 'inertia' {Ix, Iy, Iz, Ixy, Ixz, Iyz} (kg m^2, about the CG, body axes)");
	} else {
		Map im;
		if (mapOpen(p, &im, v, kp, "the inertia {Ix, Iy, Iz, Ixy, Ixz, Iyz}") == 0) {
			static const char *const keys[6] = {"Ix", "Iy", "Iz", "Ixy", "Ixz", "Iyz"};
			static const char *const lower[6] = {"ix", "iy", "iz", "ixy", "ixz", "iyz"};
			char ibase[PATH_LEN];
			joinPath(ibase, base, "inertia");
			int bad = 0;
			for (int k = 0; k < 6; ++k) {
				/* the canonical spelling is Ix ...; lower case is accepted too */
				const char *key = mapFindEntry(&im, lower[k]) && !mapFindEntry(&im, keys[k]) ? lower[k] : keys[k];
				if (key == lower[k]) mapAsk(&im, keys[k]);
				if (bodyReal(p, &im, key, keys[k], "kg m^2", &b->inertia[k], ibase, k < 3, k < 3 ? 0 : -HUGE_VAL, k < 3,
				             "moment of inertia") != 0)
					bad = 1;
			}
			mapClose(p, &im, "in inertia");
			if (!bad) checkInertia(p, v, kp, b->inertia);
		}
	}

	joinPath(kp, path, "initial");
	if ((v = mapGetValue(&m, "initial")) != NULL) {
		Map im;
		if (mapOpen(p, &im, v, kp, "the initial state {position, velocity | velocity_E | velocity_B, euler, rate}") == 0) {
			/* the initial velocity in E (velocity, or velocity_E to say so) or in the body axes
			 * at t = 0 (velocity_B): one of them (docs/frames.md) */
			static const char *const keys[6] = {"position", "velocity", "velocity_E", "velocity_B", "euler", "rate"};
			static const char *const units[6] = {"m", "m/s", "m/s", "m/s", "rad", "rad/s"};
			double *slots[6] = {b->position, b->velocity, b->velocity, b->velocity, b->euler, b->rate};
			const char *const *comps[6] = {kXYZ, kXYZ, kXYZ, kUVW, kEuler, kPQR};
			const char *velocityKey = NULL;
			for (int k = 0; k < 6; ++k) {
				ssYNode *x = mapGetValue(&im, keys[k]);
				if (!x) continue;
				if (k >= 1 && k <= 3) {
					if (velocityKey) {
						char ep[PATH_LEN];
						joinPath(ep, kp, keys[k]);
						perr(p, x, ep, "the initial velocity is given twice ('%s' and '%s'): give one, in E (velocity or "
						     "velocity_E) or in the body axes (velocity_B)", velocityKey, keys[k]);
						continue;
					}
					velocityKey = keys[k];
					b->velocityInBody = k == 3;
				}
				char ep[PATH_LEN], rp[PATH_LEN];
				joinPath(ep, kp, keys[k]);
				spf(rp, sizeof rp, "%s.initial.%s", base, keys[k]);
				parseVec3(p, x, ep, units[k], slots[k], rp, comps[k]);
			}
			mapClose(p, &im, "in initial");
		}
	}

	joinPath(kp, path, "separation_plane");
	if ((v = mapGetValue(&m, "separation_plane")) != NULL && getNumber(p, v, kp, "m", &b->separationPlane) == 0)
		b->hasSeparationPlane = 1;

	joinPath(kp, path, "geometry");
	if ((v = mapGetValue(&m, "geometry")) != NULL) {
		if (v->kind != SS_Y_SEQ) {
			perr(p, v, kp, "expected a list of geometry parts, got %s", kindName(v));
		} else {
			b->partCount = v->count;
			b->parts = xcalloc((size_t)v->count, sizeof *b->parts);
			for (int i = 0; i < v->count; ++i) {
				char ep[PATH_LEN];
				indexPath(ep, kp, i);
				parsePart(p, v->items[i], ep, i, &b->parts[i]);
				for (int j = 0; j < i; ++j)
					if (b->parts[i].name && b->parts[j].name && strcmp(b->parts[i].name, b->parts[j].name) == 0)
						perr(p, v->items[i], ep, "duplicate part name '%s' in body '%s'", b->parts[i].name, b->name);
			}
			if (v->count > 0) p->anyGeometry = 1;
		}
	}
	mapClose(p, &m, "in a body");
}

/* ------------------------------------------------------------------------------------ */
/* plugin uses                                                                          */
/* ------------------------------------------------------------------------------------ */

static const char *kindLabel(ssPluginKind k)
{
	switch (k) {
	case SS_PLUGIN_MECHANISM: return "mechanism";
	case SS_PLUGIN_FORCE: return "force";
	case SS_PLUGIN_INTEGRATOR: return "integrator";
	}
	return "plugin";
}

static const char *kindList(ssPluginKind k)
{
	switch (k) {
	case SS_PLUGIN_MECHANISM: return "mechanisms";
	case SS_PLUGIN_FORCE: return "forces";
	case SS_PLUGIN_INTEGRATOR: return "integrator";
	}
	return "?";
}

static int cmpStr(const void *a, const void *b) { return strcmp(*(const char *const *)a, *(const char *const *)b); }

static void unknownPlugin(P *p, ssYNode *v, const char *path, const char *name, ssPluginKind kind)
{
	/* suggestions from file names only: opening the other plugins would run their code */
	const char *names[256] = {0};
	char **files = NULL;
	int nFiles = p->reg ? ssRegistry_FileNames(p->reg, &files) : 0, n = 0;
	for (int i = 0; i < nFiles && n < 256; ++i) names[n++] = files[i];
	qsort(names, (size_t)n, sizeof names[0], cmpStr);
	char list[800];
	joinList(list, sizeof list, names, n);
	const char *near = nearest(name, names, n);
	if (near)
		perr(p, v, path, "unknown %s plugin '%s'; did you mean '%s'? available: %s", kindLabel(kind), name, near, list);
	else if (n)
		perr(p, v, path, "unknown %s plugin '%s'; available: %s", kindLabel(kind), name, list);
	else
		perr(p, v, path, "unknown %s plugin '%s'; no %s plugins are installed (check plugin_paths and STAGESEP_PLUGIN_PATH)",
		     kindLabel(kind), name, kindLabel(kind));
	for (int i = 0; i < nFiles; ++i) free(files[i]);
	free(files);
}

static const ssLoadedPlugin *findPlugin(P *p, ssYNode *v, const char *path, const char *name, ssPluginKind kind,
                                        int quietMissing)
{
	if (!p->reg) {
		if (!quietMissing) perr(p, v, path, "plugin '%s' cannot be loaded: no plugin registry", name);
		return NULL;
	}
	ssDiag scratch;
	ssDiag_Init(&scratch);
	const ssLoadedPlugin *lp = ssRegistry_Find(p->reg, name, &scratch);
	if (lp) /* warnings about the search path itself (a relative entry ignored) */
		for (int i = 0; i < scratch.count; ++i)
			if (scratch.items[i].level == SS_DIAG_WARNING)
				ssDiag_Add(p->diag, SS_DIAG_WARNING, scratch.items[i].file, 0, 0, NULL, "%s", scratch.items[i].message);
	if (!lp) {
		/* refusals of a file named like the plugin (wrong ABI ...) say more than "unknown" */
		for (int i = 0; i < scratch.count; ++i)
			ssDiag_Add(p->diag, scratch.items[i].level, scratch.items[i].file, scratch.items[i].line,
			           scratch.items[i].column, scratch.items[i].path, "%s", scratch.items[i].message);
		if (ssDiag_HasErrors(&scratch)) /* a file was there but refused: not "unknown" */
			perr(p, v, path, "plugin '%s' cannot be used (the reason is above)", name);
		else if (!quietMissing)
			unknownPlugin(p, v, path, name, kind);
	} else if (lp->desc->kind != kind) {
		if (kind == SS_PLUGIN_INTEGRATOR || lp->desc->kind == SS_PLUGIN_INTEGRATOR)
			perr(p, v, path, "plugin '%s' is a%s %s, not a%s %s", name, lp->desc->kind == SS_PLUGIN_INTEGRATOR ? "n" : "",
			     kindLabel(lp->desc->kind), kind == SS_PLUGIN_INTEGRATOR ? "n" : "", kindLabel(kind));
		else
			perr(p, v, path, "plugin '%s' is a %s: list it under '%s:'", name, kindLabel(lp->desc->kind),
			     kindList(lp->desc->kind));
		lp = NULL;
	}
	ssDiag_Free(&scratch);
	return lp;
}

static int bodyIndex(P *p, ssYNode *v, const char *path, const char *name)
{
	int i = ssScenario_FindBody(p->s, name);
	if (i >= 0) return i;
	const char *names[256] = {0};
	int n = p->s->bodyCount < 256 ? p->s->bodyCount : 256;
	for (int k = 0; k < n; ++k) names[k] = p->s->bodies[k].name;
	char list[600];
	joinList(list, sizeof list, names, n);
	const char *near = nearest(name, names, n);
	if (near)
		perr(p, v, path, "unknown body '%s'; did you mean '%s'? (bodies: %s)", name, near, list);
	else
		perr(p, v, path, "unknown body '%s' (bodies: %s)", name, n ? list : "none");
	return -1;
}

static int countUnits(const char *unit)
{
	if (!unit || !*unit) return 0;
	int n = 1;
	for (const char *c = unit; *c; ++c)
		if (*c == ';') ++n;
	return n;
}

/* Column c's unit of a table unit string "s;N" into buf. */
static const char *columnUnit(const char *unit, int c, char *buf, size_t size)
{
	buf[0] = '\0';
	if (!unit) return "1";
	const char *s = unit;
	for (int i = 0; i < c && s; ++i) {
		s = strchr(s, ';');
		if (s) ++s;
	}
	if (!s) return "1";
	size_t n = strcspn(s, ";");
	if (n >= size) n = size - 1;
	memcpy(buf, s, n);
	buf[n] = '\0';
	while (n > 0 && isspace((unsigned char)buf[n - 1])) buf[--n] = '\0';
	char *t = buf;
	while (isspace((unsigned char)*t)) ++t;
	return *t ? t : "1";
}

/* CSV table: optional header line (cells may carry "[unit]"), ',' or whitespace separated. */
static int loadCsvTable(P *p, ssYNode *v, const char *path, const char *file, const char *unit, ssTable *t,
                        double **store)
{
	size_t size;
	char why[256];
	if (ssFile_CheckRegular(file, SS_TABLE_MAX_BYTES, why, sizeof why) != 0) {
		perr(p, v, path, "cannot read table file '%s': %s", file, why);
		return -1;
	}
	char *text = ssReadFile(file, &size);
	if (!text) {
		perr(p, v, path, "cannot read table file '%s': %s", file, strerror(errno));
		return -1;
	}
	int want = countUnits(unit);
	int cols = 0, rows = 0, cap = 0, bad = 0, lineNo = 0;
	double *data = NULL;
	double factor[32], offset[32];
	char hdrUnit[32][64];
	int haveHeaderUnits = 0;
	char *save = NULL;
	for (char *line = strtok_r(text, "\n", &save); line && !bad; line = strtok_r(NULL, "\n", &save)) {
		++lineNo;
		size_t ll = strlen(line);
		if (ll && line[ll - 1] == '\r') line[--ll] = '\0';
		char *q = line;
		while (isspace((unsigned char)*q)) ++q;
		if (!*q || *q == '#') continue;
		const char *seps = strchr(q, ',') ? "," : " \t;";
		/* split */
		char *cells[32];
		int nc = 0;
		char *s2 = NULL;
		for (char *c = strtok_r(q, seps, &s2); c && nc < 32; c = strtok_r(NULL, seps, &s2)) {
			while (isspace((unsigned char)*c)) ++c;
			size_t cl = strlen(c);
			while (cl && isspace((unsigned char)c[cl - 1])) c[--cl] = '\0';
			cells[nc++] = c;
		}
		double first;
		const char *rest;
		int numeric = nc > 0 && ssUnits_Split(cells[0], &first, &rest) == 0;
		if (!numeric) {
			if (rows > 0 || cols > 0) {
				perr(p, v, path, "%s:%d: expected numbers, got '%s'", file, lineNo, cells[0]);
				bad = 1;
				break;
			}
			/* header: remember units written as name[unit] */
			cols = nc;
			for (int c = 0; c < nc; ++c) {
				hdrUnit[c][0] = '\0';
				char *lb = strchr(cells[c], '['), *rb = lb ? strchr(lb, ']') : NULL;
				if (lb && rb && rb > lb + 1) {
					size_t ul = (size_t)(rb - lb - 1);
					if (ul >= sizeof hdrUnit[c]) ul = sizeof hdrUnit[c] - 1;
					memcpy(hdrUnit[c], lb + 1, ul);
					hdrUnit[c][ul] = '\0';
					haveHeaderUnits = 1;
				}
			}
			continue;
		}
		if (cols == 0) cols = nc;
		if (nc != cols || (want && nc != want)) {
			perr(p, v, path, "%s:%d: expected %d columns, got %d", file, lineNo, want ? want : cols, nc);
			bad = 1;
			break;
		}
		if (rows == 0) {
			for (int c = 0; c < cols; ++c) {
				factor[c] = 1;
				offset[c] = 0;
				char cu[64];
				const char *si = columnUnit(unit, c, cu, sizeof cu);
				if (haveHeaderUnits && hdrUnit[c][0]) {
					char one[96], err[300];
					double a, b;
					spf(one, sizeof one, "1 %s", hdrUnit[c]);
					char zero[96];
					spf(zero, sizeof zero, "0 %s", hdrUnit[c]);
					if (ssUnits_Convert(one, si, &a, err, sizeof err) != 0 ||
					    ssUnits_Convert(zero, si, &b, err, sizeof err) != 0) {
						perr(p, v, path, "%s: column %d header: %s", file, c + 1, err);
						bad = 1;
						break;
					}
					offset[c] = b;
					factor[c] = a - b;
				}
			}
			if (bad) break;
		}
		if ((rows + 1) * cols > cap) {
			cap = cap ? 2 * cap : 64 * cols;
			while (cap < (rows + 1) * cols) cap *= 2;
			double *nd = realloc(data, (size_t)cap * sizeof *nd);
			if (!nd) abort();
			data = nd;
		}
		for (int c = 0; c < cols; ++c) {
			char cu[64], err[300];
			const char *si = columnUnit(unit, c, cu, sizeof cu);
			double x;
			const char *u;
			if (ssUnits_Split(cells[c], &x, &u) == 0 && !*u) {
				x = x * factor[c] + offset[c];
			} else if (ssUnits_Convert(cells[c], si, &x, err, sizeof err) != 0) {
				perr(p, v, path, "%s:%d: column %d: %s", file, lineNo, c + 1, err);
				bad = 1;
				break;
			}
			data[rows * cols + c] = x;
		}
		++rows;
	}
	free(text);
	if (!bad && rows == 0) {
		perr(p, v, path, "table file '%s' has no rows", file);
		bad = 1;
	}
	if (bad) {
		free(data);
		return -1;
	}
	t->rows = rows;
	t->cols = cols;
	t->data = data;
	*store = data;
	return 0;
}

static int parseTable(P *p, ssYNode *v, const char *path, const char *unit, ssTable *t, double **store)
{
	int want = countUnits(unit);
	if (v->kind == SS_Y_MAP) {
		Map m;
		if (mapOpen(p, &m, v, path, "a table") != 0) return -1;
		char kp[PATH_LEN];
		joinPath(kp, path, "file");
		ssYNode *f = mapGetValue(&m, "file");
		int rc = -1;
		const char *name = NULL;
		if (!f)
			perr(p, v, path, "a table is a list of rows or {file: table.csv}");
		else if (getString(p, f, kp, &name) == 0) {
			char *full = resolveFile(p->s->dir, name);
			rc = loadCsvTable(p, f, kp, full, unit, t, store);
			free(full);
		}
		mapClose(p, &m, "in a table");
		return rc;
	}
	if (v->kind != SS_Y_SEQ || v->count == 0) {
		perr(p, v, path, "expected a table: a list of rows [[%s], ...] or {file: table.csv}, got %s", unit ? unit : "",
		     kindName(v));
		return -1;
	}
	int rows = v->count, cols = -1, bad = 0;
	double *data = NULL;
	for (int r = 0; r < rows; ++r) {
		ssYNode *row = ssYaml_Deref(v->items[r]);
		char rp[PATH_LEN];
		indexPath(rp, path, r);
		if (!row || row->kind != SS_Y_SEQ) {
			perr(p, row, rp, "a table row is a list of numbers, got %s", kindName(row));
			bad = 1;
			continue;
		}
		if (cols < 0) {
			cols = row->count;
			if ((want && cols != want) || cols == 0) {
				perr(p, row, rp, "expected %d columns (%s), got %d", want, unit, cols);
				bad = 1;
				break;
			}
			data = xcalloc((size_t)rows * (size_t)cols, sizeof *data);
		}
		if (row->count != cols) {
			perr(p, row, rp, "expected %d columns like the first row, got %d", cols, row->count);
			bad = 1;
			continue;
		}
		for (int c = 0; c < cols; ++c) {
			char cp[PATH_LEN], cu[64];
			indexPath(cp, rp, c);
			if (getNumberAs(p, row->items[c], cp, columnUnit(unit, c, cu, sizeof cu), &data[r * cols + c], 0) != 0)
				bad = 1;
		}
	}
	if (bad) {
		free(data);
		return -1;
	}
	t->rows = rows;
	t->cols = cols;
	t->data = data;
	*store = data;
	return 0;
}

static int minExclusive(const ssParamDef *d) { return (d->flags & SS_PARAM_MIN_EXCLUSIVE) != 0; }

/* One value of a REAL/INT/BOOL parameter (no per-copy logic). */
static int paramScalar(P *p, const ssParamDef *d, ssYNode *v, const char *ep, DispRule rule, const char *why,
                       double *out, Disp *disp)
{
	memset(disp, 0, sizeof *disp);
	const char *unit = d->unit && *d->unit ? d->unit : "1";
	if (d->type == SS_PARAM_BOOL) {
		int b;
		if (ssYaml_Deref(v) && ssYaml_Deref(v)->kind == SS_Y_MAP) {
			perr(p, v, ep, "a true/false parameter cannot be dispersed");
			return -1;
		}
		if (getBool(p, v, ep, &b) != 0) return -1;
		*out = b;
		return 0;
	}
	if (d->type == SS_PARAM_INT) {
		if (ssYaml_Deref(v) && ssYaml_Deref(v)->kind == SS_Y_MAP) {
			perr(p, v, ep, "an integer parameter cannot be dispersed (only real numbers are)");
			return -1;
		}
		if (getNumber(p, v, ep, unit, out) != 0) return -1;
		if (*out != floor(*out) || fabs(*out) > 9.0e15) {
			perr(p, v, ep, "expected an integer, got %g", *out);
			return -1;
		}
		return checkBounds(p, v, ep, d->name, *out, d->minValue, d->maxValue, minExclusive(d), unit);
	}
	if (parseReal(p, v, ep, unit, rule, why, out, disp) != 0) return -1;
	return checkBounds(p, v, ep, d->name, *out, d->minValue, d->maxValue, minExclusive(d), unit);
}

/* The least value a draw of the parameter may take: with SS_PARAM_MIN_EXCLUSIVE the next
 * double above the bound, so that a truncated or clamped draw never lands on it. */
static double drawMin(const ssParamDef *d)
{
	return minExclusive(d) ? nextafter(d->minValue, HUGE_VAL) : d->minValue;
}

typedef struct UseCtx {
	const char *errBase;  /* "mechanisms[0](springs)" */
	const char *dispBase; /* "mechanisms.springs" or NULL when values cannot be dispersed */
	const char *noDispWhy;
} UseCtx;

static void parseParam(P *p, Map *m, ssPluginUse *u, int i, const UseCtx *uc)
{
	const ssParamDef *d = &u->plugin->desc->params[i];
	int perCopy = (d->flags & (SS_PARAM_PER_COPY | SS_PARAM_AZIMUTH)) != 0;
	int azimuth = (d->flags & SS_PARAM_AZIMUTH) != 0;
	int n = u->copies;
	int k = perCopy ? n : 1;
	int cnt = 0;
	switch (d->type) {
	case SS_PARAM_REAL:
	case SS_PARAM_INT:
	case SS_PARAM_BOOL:
	case SS_PARAM_BODY: cnt = k; break;
	case SS_PARAM_VECTOR3: cnt = 3 * k; break;
	default: cnt = 0; break;
	}
	u->realCount[i] = cnt;
	u->real[i] = xcalloc((size_t)(cnt ? cnt : 1), sizeof(double));
	double *val = u->real[i];
	const char *unit = d->unit && *d->unit ? d->unit : "1";
	char ep[PATH_LEN], rp[PATH_LEN];
	joinPath(ep, uc->errBase, d->name);
	rp[0] = '\0';
	if (uc->dispBase) joinPath(rp, uc->dispBase, d->name);
	DispRule rule = !uc->dispBase ? DISP_NO : (d->flags & SS_PARAM_NO_DISPERSION) ? DISP_NO_FLAG : DISP_YES;

	ssYNode *v = mapGetValue(m, d->name);
	if (!v) {
		if (d->flags & SS_PARAM_REQUIRED) {
			const char *u2 = (d->type == SS_PARAM_REAL || d->type == SS_PARAM_VECTOR3) && strcmp(unit, "1") ? unit : NULL;
			perr(p, m->node, ep, "missing required parameter '%s'%s%s%s%s%s", d->name, u2 ? " (" : "", u2 ? u2 : "",
			     u2 ? ")" : "", d->doc ? ": " : "", d->doc ? d->doc : "");
			return;
		}
		switch (d->type) {
		case SS_PARAM_REAL:
		case SS_PARAM_INT:
		case SS_PARAM_BOOL:
			for (int c = 0; c < cnt; ++c) val[c] = d->defaultValue + (azimuth ? 2 * SS_PI * c / n : 0);
			break;
		case SS_PARAM_VECTOR3:
			for (int c = 0; c < cnt; ++c) val[c] = d->defaultValue;
			break;
		case SS_PARAM_STRING: u->text[i] = xstrdup(d->defaultText); break;
		case SS_PARAM_BODY:
			for (int c = 0; c < cnt; ++c) val[c] = -1;
			if (d->defaultText) {
				u->text[i] = xstrdup(d->defaultText);
				int bi = ssScenario_FindBody(p->s, d->defaultText);
				if (bi < 0)
					perr(p, m->node, ep, "the default body '%s' of parameter '%s' does not exist; set '%s'",
					     d->defaultText, d->name, d->name);
				for (int c = 0; c < cnt; ++c) val[c] = bi;
			}
			break;
		default: break;
		}
		return;
	}
	u->given[i] = 1;
	u->paramLoc[i] = locOf(v);

	switch (d->type) {
	case SS_PARAM_REAL:
	case SS_PARAM_INT:
	case SS_PARAM_BOOL: {
		if (v->kind == SS_Y_SEQ) {
			if (!perCopy) {
				perr(p, v, ep, "expected one value, got a list ('%s' is not a per-copy parameter)", d->name);
				return;
			}
			if (v->count != n) {
				perr(p, v, ep, "expected 1 value or one per copy (count = %d), got a list of %d", n, v->count);
				return;
			}
			for (int c = 0; c < n; ++c) {
				char cp[PATH_LEN], crp[PATH_LEN];
				indexPath(cp, ep, c);
				Disp disp;
				if (paramScalar(p, d, v->items[c], cp, rule, uc->noDispWhy, &val[c], &disp) != 0) continue;
				if (disp.present) {
					indexPath(crp, rp, c);
					addDispersion(p, &disp, &val[c], val[c], crp, c, drawMin(d), d->maxValue, cp, unit);
				}
			}
			return;
		}
		Disp disp;
		double x;
		if (paramScalar(p, d, v, ep, rule, uc->noDispWhy, &x, &disp) != 0) return;
		for (int c = 0; c < k; ++c) {
			double off = azimuth ? 2 * SS_PI * c / n : 0;
			val[c] = x + off;
			if (disp.present) {
				char crp[PATH_LEN];
				if (perCopy)
					indexPath(crp, rp, c);
				else
					spf(crp, sizeof crp, "%s", rp);
				Disp dc = disp;
				if (!isnan(dc.lo)) dc.lo += off;
				if (!isnan(dc.hi)) dc.hi += off;
				addDispersion(p, &dc, &val[c], val[c], crp, c, azimuth ? -HUGE_VAL : drawMin(d),
				              azimuth ? HUGE_VAL : d->maxValue, ep, unit);
			}
		}
		return;
	}
	case SS_PARAM_VECTOR3: {
		/* [x, y, z] for every copy, or (per copy) a list of count such lists */
		ssYNode *first = v->kind == SS_Y_SEQ && v->count > 0 ? ssYaml_Deref(v->items[0]) : NULL;
		int listOfLists = first && first->kind == SS_Y_SEQ;
		if (listOfLists && !perCopy) {
			perr(p, v, ep, "expected [x, y, z], got a list of lists ('%s' is not a per-copy parameter)", d->name);
			return;
		}
		if (listOfLists && v->count != n) {
			perr(p, v, ep, "expected one [x, y, z] or one per copy (count = %d), got %d", n, v->count);
			return;
		}
		int dispersed = 0;
		for (int c = 0; c < (listOfLists ? n : 1); ++c) {
			char cp[PATH_LEN];
			ssYNode *vec = listOfLists ? v->items[c] : v;
			if (listOfLists)
				indexPath(cp, ep, c);
			else
				spf(cp, sizeof cp, "%s", ep);
			vec = ssYaml_Deref(vec);
			if (!vec || vec->kind != SS_Y_SEQ || vec->count != 3) {
				if (vec && vec->kind == SS_Y_SEQ)
					perr(p, vec, cp, "expected a list of 3 numbers [x, y, z]%s%s, got %d", strcmp(unit, "1") ? " in " : "",
					     strcmp(unit, "1") ? unit : "", vec->count);
				else
					perr(p, vec, cp, "expected a list of 3 numbers [x, y, z]%s%s, got %s", strcmp(unit, "1") ? " in " : "",
					     strcmp(unit, "1") ? unit : "", kindName(vec));
				continue;
			}
			for (int e = 0; e < 3; ++e) {
				char elp[PATH_LEN];
				indexPath(elp, cp, e);
				Disp disp;
				double x;
				if (parseReal(p, vec->items[e], elp, unit, rule, uc->noDispWhy, &x, &disp) != 0) continue;
				if (checkBounds(p, vec->items[e], elp, d->name, x, d->minValue, d->maxValue, minExclusive(d), unit) != 0) continue;
				int c0 = listOfLists ? c : 0, c1 = listOfLists ? c + 1 : k;
				for (int cc = c0; cc < c1; ++cc) {
					val[3 * cc + e] = x;
					if (disp.present) {
						char crp[PATH_LEN], comp[PATH_LEN];
						joinPath(comp, rp, kXYZ[e]);
						if (perCopy)
							indexPath(crp, comp, cc);
						else
							spf(crp, sizeof crp, "%s", comp);
						addDispersion(p, &disp, &val[3 * cc + e], x, crp, cc, drawMin(d), d->maxValue, elp, unit);
						dispersed = 1;
					}
				}
			}
		}
		/* SS_PARAM_AZIMUTH on a vector (a point per copy around the ring): one [x, y, z] is
		 * the first copy's, copy c is it turned about body x by 2 pi c / count, as a scalar
		 * azimuth is spread. A dispersion would be drawn in the unturned frame for all copies:
		 * refused, give one vector per copy to disperse them. */
		if (azimuth && !listOfLists && n > 1) {
			if (dispersed) {
				perr(p, v, ep, "'%s' spreads one [x, y, z] around the axis (count = %d): to disperse it, give one "
				     "[x, y, z] per copy", d->name, n);
				return;
			}
			for (int c = 1; c < n; ++c) {
				double th = 2 * SS_PI * c / n, y = val[1], z = val[2];
				val[3 * c + 1] = y * cos(th) - z * sin(th);
				val[3 * c + 2] = y * sin(th) + z * cos(th);
			}
		}
		return;
	}
	case SS_PARAM_STRING: {
		const char *t;
		if (getString(p, v, ep, &t) == 0) u->text[i] = xstrdup(t);
		return;
	}
	case SS_PARAM_BODY: {
		if (v->kind == SS_Y_SEQ) {
			if (!perCopy) {
				perr(p, v, ep, "expected one body name, got a list");
				return;
			}
			if (v->count != n) {
				perr(p, v, ep, "expected 1 body or one per copy (count = %d), got a list of %d", n, v->count);
				return;
			}
			for (int c = 0; c < n; ++c) {
				char cp[PATH_LEN];
				const char *t;
				indexPath(cp, ep, c);
				val[c] = -1;
				if (getString(p, v->items[c], cp, &t) != 0) continue;
				if (c == 0) u->text[i] = xstrdup(t);
				val[c] = bodyIndex(p, v->items[c], cp, t);
			}
			return;
		}
		const char *t;
		if (getString(p, v, ep, &t) != 0) return;
		u->text[i] = xstrdup(t);
		int bi = bodyIndex(p, v, ep, t);
		for (int c = 0; c < cnt; ++c) val[c] = bi;
		return;
	}
	case SS_PARAM_TABLE:
		parseTable(p, v, ep, d->unit, &u->tables[i], &u->tableData[i]);
		return;
	default:
		perr(p, v, ep, "parameter '%s' has a type this version does not know (%d)", d->name, (int)d->type);
		return;
	}
}

static void allocUse(ssPluginUse *u, int nparam)
{
	size_t n = (size_t)(nparam > 0 ? nparam : 1);
	u->real = xcalloc(n, sizeof *u->real);
	u->realCount = xcalloc(n, sizeof *u->realCount);
	u->text = xcalloc(n, sizeof *u->text);
	u->tables = xcalloc(n, sizeof *u->tables);
	u->tableData = xcalloc(n, sizeof *u->tableData);
	u->given = xcalloc(n, sizeof *u->given);
	u->paramLoc = xcalloc(n, sizeof *u->paramLoc);
}

/* Parses the keys of a plugin use: count + every parameter. m is open on the use's mapping. */
static void parseUseParams(P *p, Map *m, ssPluginUse *u, const UseCtx *uc)
{
	const ssPluginDescriptor *desc = u->plugin->desc;
	u->copies = 1;
	if (desc->kind != SS_PLUGIN_INTEGRATOR) {
		ssYNode *v = mapGetValue(m, "count");
		if (v) {
			char kp[PATH_LEN];
			joinPath(kp, uc->errBase, "count");
			double c;
			if (getNumber(p, v, kp, "1", &c) == 0) {
				int maxc = desc->maxCopies > 1 ? desc->maxCopies : 1;
				if (c != floor(c) || c < 1)
					perr(p, v, kp, "count must be a whole number >= 1, got %g", c);
				else if (c > maxc)
					perr(p, v, kp, "plugin '%s' allows at most %d cop%s, got count = %g", desc->name, maxc,
					     maxc == 1 ? "y (it cannot be replicated)" : "ies", c);
				else
					u->copies = (int)c;
			}
		}
	}
	allocUse(u, desc->paramCount);
	for (int i = 0; i < desc->paramCount; ++i) parseParam(p, m, u, i, uc);
}

static int nameTaken(P *p, const char *name) { return ssStrSet_Contains(&p->instanceNames, name); }

static void takeName(P *p, const char *name)
{
	if (ssStrSet_Add(&p->instanceNames, name) < 0) {
		fprintf(stderr, "stagesep: out of memory\n");
		abort();
	}
}

static void parseModel(P *p, ssYNode *node, const char *listName, int index, ssPluginKind kind, ssPluginUse *u)
{
	char path[PATH_LEN], kp[PATH_LEN];
	spf(path, sizeof path, "%s[%d]", listName, index);
	u->loc = locOf(node);
	Map m;
	if (mapOpen(p, &m, node, path, "a plugin use {plugin: NAME, ...parameters}") != 0) return;
	ssYNode *v;
	const char *pname = NULL, *iname = NULL;
	joinPath(kp, path, "plugin");
	if ((v = mapGetValue(&m, "plugin")) == NULL)
		perr(p, m.node, kp, "missing 'plugin' (the plugin's name)");
	else
		getString(p, v, kp, &pname);
	ssYNode *pluginNode = v;
	joinPath(kp, path, "name");
	if ((v = mapGetValue(&m, "name")) != NULL && getString(p, v, kp, &iname) == 0 && !isIdentifier(iname)) {
		perr(p, v, kp, "instance name '%s' may only use letters, digits, '_' and '-'", iname);
		iname = NULL;
	}
	/* explicit names were taken in the pre-pass; defaults get the plugin name, then _2 ... */
	if (iname) {
		u->name = xstrdup(iname);
	} else if (pname) {
		char cand[PATH_LEN];
		spf(cand, sizeof cand, "%s", pname);
		/* the suffix search resumes where the last use of this plugin stopped, so that n
		 * unnamed uses of one plugin cost n lookups, not n^2 */
		long *next = ssStrSet_Value(&p->nextSuffix, pname);
		if (!next) abort();
		if (*next < 2) *next = 2;
		while (nameTaken(p, cand)) spf(cand, sizeof cand, "%s_%ld", pname, (*next)++);
		takeName(p, cand);
		u->name = xstrdup(cand);
	} else {
		char cand[64];
		spf(cand, sizeof cand, "%s%d", listName, index);
		u->name = xstrdup(cand);
	}
	if (pname) {
		joinPath(kp, path, "plugin");
		u->plugin = findPlugin(p, pluginNode, kp, pname, kind, 0);
	}
	if (!u->plugin) {
		for (int i = 0; i < m.n; ++i) m.e[i].used = 1; /* parameters unknown: no key checks */
		mapClose(p, &m, NULL);
		return;
	}
	char errBase[PATH_LEN], dispBase[PATH_LEN];
	spf(errBase, sizeof errBase, "%s(%s)", path, u->name);
	spf(dispBase, sizeof dispBase, "%s.%s", listName, u->name);
	UseCtx uc = {errBase, dispBase, NULL};
	spf(m.path, sizeof m.path, "%s", errBase); /* unknown keys are reported under the instance */
	parseUseParams(p, &m, u, &uc);
	char ctx[160];
	spf(ctx, sizeof ctx, "for plugin '%s'", u->plugin->desc->name);
	mapClose(p, &m, ctx);
}

/* integrator.atol as a mapping: one absolute tolerance per kind of state (docs/integrators.md).
 * Kinds not given take `other`, which defaults to the plugin's own atol default. */
static int parseStateAtol(P *p, ssYNode *v, const ssPluginDescriptor *d)
{
	ssScenario *s = p->s;
	const ssParamDef *atolDef = NULL;
	for (int i = 0; i < d->paramCount; ++i)
		if (!strcmp(d->params[i].name, "atol")) atolDef = &d->params[i];
	if (!atolDef || atolDef->type != SS_PARAM_REAL) {
		perr(p, v, "integrator.atol", "integrator '%s' has no absolute tolerance 'atol'", d->name);
		return -1;
	}
	Map m;
	if (mapOpen(p, &m, v, "integrator.atol", "the absolute tolerances {position, attitude, velocity, rate, other}") != 0)
		return -1;
	static const char *const keys[SS_STATE_KINDS] = {"position", "attitude", "velocity", "rate", "other"};
	static const char *const units[SS_STATE_KINDS] = {"m", "1", "m/s", "rad/s", "1"};
	double val[SS_STATE_KINDS];
	int given[SS_STATE_KINDS] = {0}, bad = 0, any = 0;
	for (int k = 0; k < SS_STATE_KINDS; ++k) {
		char kp[PATH_LEN];
		joinPath(kp, "integrator.atol", keys[k]);
		ssYNode *x = mapGetValue(&m, keys[k]);
		if (!x) continue;
		any = 1;
		if (getNumber(p, x, kp, units[k], &val[k]) != 0 ||
		    checkBounds(p, x, kp, keys[k], val[k], 0, HUGE_VAL, 1, units[k]) != 0)
			bad = 1;
		else
			given[k] = 1;
	}
	if (!any && m.n > 0 && !bad)
		perr(p, v, "integrator.atol", "atol is a number, or a mapping {position, attitude, velocity, rate, other}; "
		                              "a dispersion is not allowed (integrator settings are not dispersed)");
	mapClose(p, &m, "in integrator.atol");
	if (bad || !any) return -1;
	if (!given[SS_STATE_OTHER]) {
		val[SS_STATE_OTHER] = atolDef->defaultValue;
		if (!(val[SS_STATE_OTHER] > 0)) {
			perr(p, v, "integrator.atol", "give 'other' (the tolerance of the plugins' own states): integrator '%s' "
			     "has no positive default atol", d->name);
			return -1;
		}
	}
	for (int k = 0; k < SS_STATE_KINDS; ++k) s->stateAtol[k] = given[k] ? val[k] : val[SS_STATE_OTHER];
	s->hasStateAtol = 1;
	return 0;
}

static void parseIntegrator(P *p, ssYNode *v)
{
	ssPluginUse *u = &p->s->integrator;
	const char *pname = "dopri5";
	Map m;
	int haveMap = 0;
	ssYNode *pnode = NULL;
	if (v) {
		u->loc = locOf(v);
		if (mapOpen(p, &m, v, "integrator", "the integrator {plugin: NAME, ...parameters}") != 0) return;
		haveMap = 1;
		if ((pnode = mapGetValue(&m, "plugin")) != NULL && getString(p, pnode, "integrator.plugin", &pname) != 0) {
			mapClose(p, &m, NULL);
			return;
		}
	}
	u->plugin = findPlugin(p, pnode ? pnode : v, pnode ? "integrator.plugin" : "integrator", pname,
	                       SS_PLUGIN_INTEGRATOR, !pnode);
	if (!u->plugin && !pnode) {
		/* the default integrator is missing: a run needs one, validation of the rest goes on */
		pwarn(p, v, "integrator", "the default integrator plugin 'dopri5' is not installed; name one with "
		                          "'integrator: {plugin: NAME}' to run this scenario");
	}
	u->name = xstrdup(pname);
	u->copies = 1;
	if (!u->plugin) {
		if (haveMap) {
			for (int i = 0; i < m.n; ++i) m.e[i].used = 1;
			mapClose(p, &m, NULL);
		}
		return;
	}
	Map empty;
	Map *mm = &m;
	if (!haveMap) {
		memset(&empty, 0, sizeof empty);
		spf(empty.path, sizeof empty.path, "integrator");
		mm = &empty;
	}
	/* atol: {position: .., attitude: .., velocity: .., rate: .., other: ..} is parsed here; the
	 * plugin then reads atol = other from a stand-in scalar */
	MapEntry *atolEntry = haveMap ? mapFindEntry(&m, "atol") : NULL;
	ssYNode *atolMap = atolEntry ? ssYaml_Deref(atolEntry->v) : NULL;
	if (atolMap && atolMap->kind == SS_Y_MAP && parseStateAtol(p, atolMap, u->plugin->desc) == 0) {
		spf(p->atolText, sizeof p->atolText, "%.17g", p->s->stateAtol[SS_STATE_OTHER]);
		memset(&p->atolNode, 0, sizeof p->atolNode);
		p->atolNode.kind = SS_Y_SCALAR;
		p->atolNode.line = atolMap->line;
		p->atolNode.column = atolMap->column;
		p->atolNode.text = p->atolText;
		p->atolNode.len = strlen(p->atolText);
		p->atolNode.plain = 1;
		atolEntry->v = &p->atolNode;
	} else if (atolMap && atolMap->kind == SS_Y_MAP) {
		atolEntry->used = 1; /* reported by parseStateAtol */
		atolEntry->v = NULL;
	}
	UseCtx uc = {"integrator", NULL, "(integrator settings are not dispersed)"};
	parseUseParams(p, mm, u, &uc);
	char ctx[160];
	spf(ctx, sizeof ctx, "for integrator '%s'", u->plugin->desc->name);
	mapClose(p, mm, ctx);
}

/* ------------------------------------------------------------------------------------ */
/* the rest of the top level                                                            */
/* ------------------------------------------------------------------------------------ */

static int cmpTime(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* time.output_times: [t, ...], each in (0, end]; sorted, duplicates dropped. */
static void parseOutputTimes(P *p, ssYNode *v)
{
	ssScenario *s = p->s;
	if (v->kind != SS_Y_SEQ) {
		perr(p, v, "time.output_times", "expected a list of times [0.25 s, ...], got %s", kindName(v));
		return;
	}
	s->outputTimes = xcalloc((size_t)v->count, sizeof *s->outputTimes);
	int n = 0;
	for (int i = 0; i < v->count; ++i) {
		char ep[PATH_LEN];
		indexPath(ep, "time.output_times", i);
		double t;
		if (getNumber(p, v->items[i], ep, "s", &t) != 0) continue;
		if (checkBounds(p, v->items[i], ep, "an output time", t, 0, s->tEnd > 0 ? s->tEnd : HUGE_VAL, 0, "s") != 0)
			continue;
		if (t > 0) s->outputTimes[n++] = t; /* t = 0 is always recorded */
	}
	qsort(s->outputTimes, (size_t)n, sizeof *s->outputTimes, cmpTime);
	int m = 0;
	for (int i = 0; i < n; ++i)
		if (m == 0 || s->outputTimes[i] != s->outputTimes[m - 1]) s->outputTimes[m++] = s->outputTimes[i];
	s->outputTimeCount = m;
}

/* time.output_windows: [{from, to, step}, ...]: dense output around short events. */
static void parseOutputWindows(P *p, ssYNode *v)
{
	ssScenario *s = p->s;
	if (v->kind != SS_Y_SEQ) {
		perr(p, v, "time.output_windows", "expected a list of windows [{from: 0.24 s, to: 0.26 s, step: 10 us}], got %s",
		     kindName(v));
		return;
	}
	s->outputWindows = xcalloc((size_t)v->count, sizeof *s->outputWindows);
	for (int i = 0; i < v->count; ++i) {
		char ep[PATH_LEN], kp[PATH_LEN];
		indexPath(ep, "time.output_windows", i);
		Map m;
		if (mapOpen(p, &m, v->items[i], ep, "an output window {from, to, step}") != 0) continue;
		static const char *const keys[3] = {"from", "to", "step"};
		double val[3] = {0, 0, 0};
		int bad = 0;
		for (int k = 0; k < 3; ++k) {
			joinPath(kp, ep, keys[k]);
			ssYNode *x = mapGetValue(&m, keys[k]);
			if (!x) {
				perr(p, m.node, kp, "an output window needs '%s' (s)", keys[k]);
				bad = 1;
			} else if (getNumber(p, x, kp, "s", &val[k]) != 0 ||
			           checkBounds(p, x, kp, keys[k], val[k], 0, k < 2 && s->tEnd > 0 ? s->tEnd : HUGE_VAL, k == 2, "s") !=
			               0) {
				bad = 1;
			}
		}
		if (!bad && !(val[0] < val[1])) {
			perr(p, m.node, ep, "an output window needs from < to (got from = %g s, to = %g s)", val[0], val[1]);
			bad = 1;
		}
		if (!bad && (val[1] - val[0]) / val[2] > 1e7) {
			perr(p, m.node, ep, "the window [%g s, %g s] every %g s is %.3g rows: more than 10^7; widen the step", val[0],
			     val[1], val[2], (val[1] - val[0]) / val[2]);
			bad = 1;
		}
		mapClose(p, &m, "in an output window");
		if (!bad) s->outputWindows[s->outputWindowCount++] = (ssOutputWindow){val[0], val[1], val[2]};
	}
}

static void parseTime(P *p, ssYNode *v)
{
	ssScenario *s = p->s;
	s->outputStep = 1e-3;
	if (!v) {
		perr(p, p->top, "time", "missing 'time' {end: DURATION} (the end of the simulation, s)");
		return;
	}
	Map m;
	if (mapOpen(p, &m, v, "time", "the time settings {end, output_step, output_times, output_windows, max_steps}") != 0) return;
	ssYNode *x;
	if ((x = mapGetValue(&m, "end")) == NULL)
		perr(p, m.node, "time.end", "missing 'end' (the end of the simulation, s)");
	else if (getNumber(p, x, "time.end", "s", &s->tEnd) == 0)
		checkBounds(p, x, "time.end", "end", s->tEnd, 0, HUGE_VAL, 1, "s");
	if ((x = mapGetValue(&m, "output_step")) != NULL && getNumber(p, x, "time.output_step", "s", &s->outputStep) == 0 &&
	    checkBounds(p, x, "time.output_step", "output_step", s->outputStep, 0, HUGE_VAL, 1, "s") == 0 && s->tEnd > 0 &&
	    s->outputStep > s->tEnd)
		pwarn(p, x, "time.output_step", "output_step (%g s) is longer than the run (%g s): only the ends are recorded",
		      s->outputStep, s->tEnd);
	if ((x = mapGetValue(&m, "output_times")) != NULL) parseOutputTimes(p, x);
	if ((x = mapGetValue(&m, "output_windows")) != NULL) parseOutputWindows(p, x);
	double steps;
	if ((x = mapGetValue(&m, "max_steps")) != NULL && getNumber(p, x, "time.max_steps", "1", &steps) == 0) {
		if (steps != floor(steps) || steps < 1 || steps > 1e15)
			perr(p, x, "time.max_steps", "max_steps must be a whole number of steps >= 1, got %g", steps);
		else
			s->maxSteps = (long)steps;
	}
	mapClose(p, &m, "in time");
}

/* The unit a requirement's value is shown in: the limit's own unit as written ("5 cm"), or
 * for a bare SI number m, deg or deg/s (what a separation engineer reads). */
static void requirementUnit(ssYNode *v, const char *siUnit, ssRequirement *r)
{
	static const struct { const char *si, *shown; double scale; } bare[] = {
		{"m", "m", 1.0}, {"rad", "deg", (3.14159265358979323846 / 180.0)}, {"rad/s", "deg/s", (3.14159265358979323846 / 180.0)}};
	spf(r->unit, sizeof r->unit, "%s", siUnit);
	r->unitScale = 1.0;
	for (size_t i = 0; i < sizeof bare / sizeof bare[0]; ++i)
		if (!strcmp(siUnit, bare[i].si)) {
			spf(r->unit, sizeof r->unit, "%s", bare[i].shown);
			r->unitScale = bare[i].scale;
		}
	v = ssYaml_Deref(v);
	double value, scale;
	const char *unit = NULL;
	char one[96], err[256];
	if (!isScalar(v) || ssUnits_Split(v->text, &value, &unit) != 0 || !unit || !*unit) return;
	spf(one, sizeof one, "1 %s", unit);
	if (strlen(unit) >= sizeof r->unit || ssUnits_Convert(one, siUnit, &scale, err, sizeof err) != 0 || !(scale > 0))
		return;
	spf(r->unit, sizeof r->unit, "%s", unit);
	r->unitScale = scale;
}

/* A coning requirement on a body that never spins: its nominal initial spin is below the
 * coning threshold and no plugin acting on that body alone (a rocket or engine: a `body`
 * parameter, not a body_a/body_b pair) could spin it up. Eq 30 is then never applicable, so
 * the requirement can never fail (docs/results.md). */
static void warnConingWithoutSpin(P *p, ssYNode *node, const char *path, const ssRequirement *r)
{
	const ssScenario *s = p->s;
	for (int b = 0; b < s->bodyCount; ++b) {
		if (r->body >= 0 && r->body != b) continue;
		const double *w = s->bodies[b].rate;
		double wT = sqrt(w[1] * w[1] + w[2] * w[2]);
		if (fabs(w[0]) >= fmax(s->coningMinSpinRatio * wT, s->coningMinSpinRate)) return;
		for (int i = 0; i < s->modelCount; ++i) {
			const ssPluginUse *u = &s->models[i];
			if (!u->plugin || !u->real) continue;
			const ssPluginDescriptor *d = u->plugin->desc;
			for (int k = 0; k < d->paramCount; ++k)
				if (d->params[k].type == SS_PARAM_BODY && !strcmp(d->params[k].name, "body") && u->real[k] &&
				    u->realCount[k] > 0 && (int)u->real[k][0] == b)
					return;
		}
	}
	pwarn(p, node, path,
	      "requirement '%s' checks the coning angle of %s%s, which never spins (initial |p| below the coning "
	      "threshold, no rocket or engine on it): coning is not applicable there and the requirement cannot fail",
	      r->name ? r->name : "?", r->body >= 0 ? "body " : "every body", r->body >= 0 ? s->bodies[r->body].name : "");
}

static void parseRequirement(P *p, ssYNode *node, int index, ssRequirement *r)
{
	static const char *const kinds[] = {"clearance", "tipoff", "coning", "distance", "no_contact"};
	char path[PATH_LEN], kp[PATH_LEN];
	spf(path, sizeof path, "requirements[%d]", index);
	r->loc = locOf(node);
	r->body = -1;
	Map m;
	if (mapOpen(p, &m, node, path, "a requirement {name: clearance|tipoff|coning|distance|no_contact, ...}") != 0) return;
	ssYNode *v;
	const char *name = NULL;
	int k = -1;
	joinPath(kp, path, "name");
	if ((v = mapGetValue(&m, "name")) == NULL) {
		perr(p, m.node, kp, "missing 'name' (clearance, tipoff, coning, distance, no_contact)");
	} else if (getString(p, v, kp, &name) == 0) {
		/* The kind: `kind:` if given, else the name when it is a kind, else the one limit key
		 * present; so names are free ("upper_tipoff") and two requirements may share a kind. */
		ssYNode *kv = mapGetValue(&m, "kind");
		const char *kindText = NULL;
		char kkp[PATH_LEN];
		joinPath(kkp, path, "kind");
		if (kv && getString(p, kv, kkp, &kindText) != 0) kindText = NULL;
		const char *probe = kindText ? kindText : name;
		for (int i = 0; i < 5; ++i)
			if (strcasecmp(probe, kinds[i]) == 0) k = i;
		static const char *const keys[] = {"min_clearance", "max_tipoff_rate", "max_coning", "min_distance"};
		if (k < 0 && !kindText)
			for (int i = 0; i < 4; ++i)
				if (mapGetValue(&m, keys[i])) {
					if (k >= 0) {
						perr(p, v, kp, "requirement '%s' has both '%s' and '%s': one limit per requirement", name,
						     keys[k], keys[i]);
						k = -2;
						break;
					}
					k = i;
				}
		if (k == -2) {
			k = -1;
		} else if (k < 0 && kindText) {
			const char *near = nearest(kindText, kinds, 5);
			perr(p, kv, kkp, "unknown requirement kind '%s'%s%s%s (clearance, tipoff, coning, distance, no_contact)",
			     kindText, near ? "; did you mean '" : "", near ? near : "", near ? "'?" : "");
		} else if (k < 0) {
			const char *near = nearest(name, kinds, 5);
			if (near)
				perr(p, v, kp, "requirement '%s' has no limit key and is not a kind; did you mean '%s'?", name, near);
			else
				perr(p, v, kp,
				     "requirement '%s' has no limit: give one of min_clearance, max_tipoff_rate, max_coning, "
				     "min_distance, or kind: no_contact",
				     name);
		}
	}
	r->name = xstrdup(name ? name : "?");
	static const char *const limitKey[] = {"min_clearance", "max_tipoff_rate", "max_coning", "min_distance", NULL};
	static const char *const limitUnit[] = {"m", "rad/s", "rad", "m", NULL};
	static const ssReqKind kindOf[] = {SS_REQ_MIN_CLEARANCE, SS_REQ_MAX_TIPOFF, SS_REQ_MAX_CONING, SS_REQ_MIN_DISTANCE,
	                                   SS_REQ_NO_CONTACT};
	if (k >= 0) {
		r->kind = kindOf[k];
		spf(r->unit, sizeof r->unit, "m"); /* no_contact: its margin is the minimum clearance */
		r->unitScale = 1.0;
		if ((r->kind == SS_REQ_MIN_CLEARANCE || r->kind == SS_REQ_NO_CONTACT) && !p->anyGeometry)
			pwarn(p, m.node, path, "requirement '%s' needs body geometry, and no body has any: it fails in every run",
			      name ? name : "?");
		if (limitKey[k]) {
			joinPath(kp, path, limitKey[k]);
			if ((v = mapGetValue(&m, limitKey[k])) == NULL)
				perr(p, m.node, kp, "requirement '%s' needs '%s' (%s)", name, limitKey[k], limitUnit[k]);
			else if (getNumber(p, v, kp, limitUnit[k], &r->limit) == 0) {
				if (k != 0) checkBounds(p, v, kp, limitKey[k], r->limit, 0, HUGE_VAL, 0, limitUnit[k]);
				requirementUnit(v, limitUnit[k], r);
			}
		}
		if (k == 1 || k == 2) {
			joinPath(kp, path, "body");
			const char *b;
			if ((v = mapGetValue(&m, "body")) != NULL && getString(p, v, kp, &b) == 0) r->body = bodyIndex(p, v, kp, b);
		}
		if (r->kind == SS_REQ_MAX_CONING) warnConingWithoutSpin(p, m.node, path, r);
		if (k == 3) {
			r->at = p->s->tEnd;
			joinPath(kp, path, "at");
			if ((v = mapGetValue(&m, "at")) != NULL && getNumber(p, v, kp, "s", &r->at) == 0)
				checkBounds(p, v, kp, "at", r->at, 0, p->s->tEnd > 0 ? p->s->tEnd : HUGE_VAL, 0, "s");
		}
	} else {
		for (int i = 0; i < m.n; ++i) m.e[i].used = 1;
	}
	char ctx[80];
	spf(ctx, sizeof ctx, "for requirement '%s'", name ? name : "?");
	mapClose(p, &m, ctx);
}

static void parseMonteCarlo(P *p, ssYNode *v)
{
	ssScenario *s = p->s;
	Map m;
	if (mapOpen(p, &m, v, "monte_carlo", "the Monte Carlo settings {runs, seed, sampling, run_timeout, envelope_step}") != 0) return;
	ssYNode *x;
	double d;
	if ((x = mapGetValue(&m, "runs")) != NULL && getNumber(p, x, "monte_carlo.runs", "1", &d) == 0) {
		if (d != floor(d) || d < 1 || d > INT_MAX)
			perr(p, x, "monte_carlo.runs", "runs must be a whole number >= 1, got %g", d);
		else
			s->mcRuns = (int)d;
	}
	if ((x = mapGetValue(&m, "seed")) != NULL) {
		char *end = NULL;
		errno = 0;
		unsigned long long seed = isScalar(x) ? strtoull(x->text, &end, 0) : 0;
		if (!isScalar(x) || !end || *end || errno || x->text[0] == '-')
			perr(p, x, "monte_carlo.seed", "seed must be a whole number in [0, 2^64-1], got %s%s%s",
			     isScalar(x) ? "'" : "", isScalar(x) ? x->text : kindName(x), isScalar(x) ? "'" : "");
		else
			s->mcSeed = seed;
	}
	if ((x = mapGetValue(&m, "sampling")) != NULL) {
		const char *t;
		if (getString(p, x, "monte_carlo.sampling", &t) == 0) {
			if (strcasecmp(t, "mc") == 0)
				s->mcSampling = SS_SAMPLING_MC;
			else if (strcasecmp(t, "lhs") == 0)
				s->mcSampling = SS_SAMPLING_LHS;
			else
				perr(p, x, "monte_carlo.sampling", "sampling must be 'mc' (plain random) or 'lhs' (Latin hypercube), got '%s'", t);
		}
	}
	if ((x = mapGetValue(&m, "run_timeout")) != NULL && getNumber(p, x, "monte_carlo.run_timeout", "s", &d) == 0 &&
	    checkBounds(p, x, "monte_carlo.run_timeout", "run_timeout", d, 0, HUGE_VAL, 1, "s") == 0)
		s->mcRunTimeout = d;
	if ((x = mapGetValue(&m, "envelope_step")) != NULL && getNumber(p, x, "monte_carlo.envelope_step", "s", &d) == 0 &&
	    checkBounds(p, x, "monte_carlo.envelope_step", "envelope_step", d, 0, HUGE_VAL, 1, "s") == 0)
		s->mcEnvelopeStep = d;
	mapClose(p, &m, "in monte_carlo");
}

/* coning: {min_spin_ratio, min_spin_rate}: when eq 30 applies (docs/results.md) */
static void parseConing(P *p, ssYNode *v)
{
	ssScenario *s = p->s;
	s->coningMinSpinRatio = 0.1;
	s->coningMinSpinRate = 30.0 * (3.14159265358979323846 / 180.0); /* 5 rpm: docs/results.md */
	if (!v) return;
	Map m;
	if (mapOpen(p, &m, v, "coning", "the coning settings {min_spin_ratio, min_spin_rate}") != 0) return;
	ssYNode *x;
	double d;
	if ((x = mapGetValue(&m, "min_spin_ratio")) != NULL && getNumber(p, x, "coning.min_spin_ratio", "1", &d) == 0 &&
	    checkBounds(p, x, "coning.min_spin_ratio", "min_spin_ratio", d, 0, HUGE_VAL, 0, "1") == 0)
		s->coningMinSpinRatio = d;
	if ((x = mapGetValue(&m, "min_spin_rate")) != NULL && getNumber(p, x, "coning.min_spin_rate", "rad/s", &d) == 0 &&
	    checkBounds(p, x, "coning.min_spin_rate", "min_spin_rate", d, 0, HUGE_VAL, 0, "rad/s") == 0)
		s->coningMinSpinRate = d;
	mapClose(p, &m, "in coning");
}

static void parseContact(P *p, ssYNode *v)
{
	ssScenario *s = p->s;
	s->contactMode = p->anyGeometry ? SS_CONTACT_RECORD : SS_CONTACT_NONE;
	if (!v) return;
	Map m;
	if (mapOpen(p, &m, v, "contact", "the contact settings {mode}") != 0) return;
	ssYNode *x;
	static const char *const modes[] = {"none", "stop", "record", "force"};
	if ((x = mapGetValue(&m, "mode")) != NULL) {
		const char *t;
		if (getString(p, x, "contact.mode", &t) == 0) {
			int k = -1;
			for (int i = 0; i < 4; ++i)
				if (strcasecmp(t, modes[i]) == 0) k = i;
			if (k < 0) {
				const char *near = nearest(t, modes, 4);
				perr(p, x, "contact.mode", "unknown contact mode '%s'%s%s%s (none, stop, record, force)", t,
				     near ? "; did you mean '" : "", near ? near : "", near ? "'?" : "");
			} else {
				s->contactMode = (ssContactMode)k;
				if (k != 0 && !p->anyGeometry)
					pwarn(p, x, "contact.mode", "contact mode '%s' has no effect: no body has geometry", t);
			}
		}
	}
	mapClose(p, &m, "in contact");
}

static void parseRelative(P *p, ssYNode *v)
{
	ssScenario *s = p->s;
	s->relA = 0;
	s->relB = s->bodyCount > 1 ? 1 : 0;
	if (!v) return;
	if (v->kind != SS_Y_SEQ || v->count != 2) {
		perr(p, v, "relative", "expected two body names [first, second], got %s", kindName(v));
		return;
	}
	int idx[2] = {-1, -1};
	for (int k = 0; k < 2; ++k) {
		char ep[PATH_LEN];
		const char *t;
		indexPath(ep, "relative", k);
		if (getString(p, v->items[k], ep, &t) == 0) idx[k] = bodyIndex(p, v->items[k], ep, t);
	}
	if (idx[0] >= 0 && idx[1] >= 0) {
		if (idx[0] == idx[1])
			perr(p, v, "relative", "the relative pair needs two different bodies");
		else {
			s->relA = idx[0];
			s->relB = idx[1];
		}
	}
}

static char *absDir(const char *path)
{
	char *copy = xstrdup(path);
	char *slash = strrchr(copy, '/');
	const char *dir = ".";
	if (slash) {
		if (slash == copy)
			slash[1] = '\0';
		else
			*slash = '\0';
		dir = copy;
	}
	char *real = realpath(dir, NULL);
	char *out = real ? real : xstrdup(dir);
	free(copy);
	return out;
}

static int isJsonPath(const char *path)
{
	size_t n = strlen(path);
	return n > 5 && strcasecmp(path + n - 5, ".json") == 0;
}

static int cmpDiag(const void *a, const void *b)
{
	const ssDiagItem *x = a, *y = b;
	if (x->line != y->line) return x->line < y->line ? -1 : 1;
	if (x->column != y->column) return x->column < y->column ? -1 : 1;
	return 0;
}

/* Appends src to dst sorted by position (stable: same positions keep their order). */
typedef struct DiagRef {
	const ssDiagItem *item;
	int index; /* file order breaks ties: the sort is stable */
} DiagRef;

static int cmpDiagRef(const void *a, const void *b)
{
	const DiagRef *x = a, *y = b;
	int c = cmpDiag(x->item, y->item);
	return c ? c : (x->index > y->index) - (x->index < y->index);
}

/* A file can produce any number of problems (200 000 unknown keys); a reader needs the first
 * ones, and the exit status already says the file is refused. */
#define MAX_REPORTED_PROBLEMS 200

static void mergeSorted(ssDiag *dst, ssDiag *src)
{
	int n = src->count;
	DiagRef *order = xcalloc((size_t)n, sizeof *order);
	for (int i = 0; i < n; ++i) order[i] = (DiagRef){&src->items[i], i};
	qsort(order, (size_t)n, sizeof *order, cmpDiagRef);
	int shown = n < MAX_REPORTED_PROBLEMS ? n : MAX_REPORTED_PROBLEMS, errorsShown = 0;
	for (int i = 0; i < shown; ++i) {
		const ssDiagItem *it = order[i].item;
		ssDiag_Add(dst, it->level, it->file, it->line, it->column, it->path, "%s",
		           it->message ? it->message : "(message lost: out of memory)");
		errorsShown += it->level == SS_DIAG_ERROR;
	}
	if (n > shown)
		ssDiag_Add(dst, src->errors > errorsShown ? SS_DIAG_ERROR : SS_DIAG_WARNING, order[shown].item->file, 0, 0, NULL,
		           "%d more problems not shown (the first %d are above)", n - shown, shown);
	/* errors whose message could not be stored still count */
	int errorsGiven = errorsShown + (n > shown && src->errors > errorsShown);
	if (src->errors > errorsGiven) dst->errors += src->errors - errorsGiven;
	free(order);
}

static void parseTop(P *p, ssYNode *root)
{
	ssScenario *s = p->s;
	Map m;
	if (mapOpen(p, &m, root, "", "a scenario") != 0) return;
	p->top = m.node;
	ssYNode *v;
	const char *t;

	if ((v = mapGetValue(&m, "name")) != NULL && getString(p, v, "name", &t) == 0) s->name = xstrdup(t);
	if (!s->name) {
		const char *base = strrchr(s->path, '/');
		base = base ? base + 1 : s->path;
		s->name = xstrdup(base);
		char *dot = strrchr(s->name, '.');
		if (dot && dot != s->name) *dot = '\0';
	}
	if ((v = mapGetValue(&m, "description")) != NULL && getString(p, v, "description", &t) == 0)
		s->description = xstrdup(t);

	if ((v = mapGetValue(&m, "plugin_paths")) != NULL) {
		int n = v->kind == SS_Y_SEQ ? v->count : 1;
		s->pluginPaths = xcalloc((size_t)n, sizeof *s->pluginPaths);
		for (int i = 0; i < n; ++i) {
			ssYNode *x = v->kind == SS_Y_SEQ ? v->items[i] : v;
			char ep[PATH_LEN];
			if (v->kind == SS_Y_SEQ)
				indexPath(ep, "plugin_paths", i);
			else
				spf(ep, sizeof ep, "plugin_paths");
			if (getString(p, x, ep, &t) != 0) continue;
			char *joined = resolveFile(s->dir, t);
			char *real = realpath(joined, NULL);
			if (!real) {
				perr(p, x, ep, "plugin folder '%s' not found (looked at %s)", t, joined);
				free(joined);
				continue;
			}
			free(joined);
			s->pluginPaths[s->pluginPathCount++] = real;
			if (p->reg) ssRegistry_AddFolder(p->reg, real);
		}
	}

	parseTime(p, mapGetValue(&m, "time"));

	v = mapGetValue(&m, "bodies");
	if (!v) {
		perr(p, m.node, "bodies", "missing 'bodies' (a list of at least one body)");
	} else if (v->kind != SS_Y_SEQ || v->count == 0) {
		perr(p, v, "bodies", "expected a list of at least one body, got %s", v->kind == SS_Y_SEQ ? "an empty list" : kindName(v));
	} else {
		/* the run's state holds at most SS_MAX_BODIES bodies: refused here, with the place,
		 * and the bodies beyond the limit are not read at all */
		s->bodyCount = v->count < SS_MAX_BODIES ? v->count : SS_MAX_BODIES;
		if (v->count > SS_MAX_BODIES)
			perr(p, v->items[SS_MAX_BODIES], "bodies", "%d bodies: a scenario has at most %d (this is body %d)",
			     v->count, SS_MAX_BODIES, SS_MAX_BODIES + 1);
		s->bodies = xcalloc((size_t)s->bodyCount, sizeof *s->bodies);
		for (int i = 0; i < s->bodyCount; ++i) {
			char ep[PATH_LEN];
			indexPath(ep, "bodies", i);
			parseBody(p, v->items[i], ep, &s->bodies[i], i);
		}
	}
	parseRelative(p, mapGetValue(&m, "relative"));
	parseIntegrator(p, mapGetValue(&m, "integrator"));

	/* mechanisms then forces; explicit instance names first so defaults avoid them */
	ssYNode *lists[2] = {mapGetValue(&m, "mechanisms"), mapGetValue(&m, "forces")};
	static const char *const listNames[2] = {"mechanisms", "forces"};
	static const ssPluginKind listKinds[2] = {SS_PLUGIN_MECHANISM, SS_PLUGIN_FORCE};
	int total = 0;
	for (int l = 0; l < 2; ++l) {
		if (!lists[l]) continue;
		if (lists[l]->kind != SS_Y_SEQ) {
			perr(p, lists[l], listNames[l], "expected a list of plugin uses, got %s", kindName(lists[l]));
			lists[l] = NULL;
			continue;
		}
		total += lists[l]->count;
		for (int i = 0; i < lists[l]->count; ++i) {
			ssYNode *it = ssYaml_Deref(lists[l]->items[i]);
			if (!it || it->kind != SS_Y_MAP) continue;
			for (int k = 0; k < it->count; ++k) {
				ssYNode *key = ssYaml_Deref(it->items[2 * k]), *val = ssYaml_Deref(it->items[2 * k + 1]);
				if (!key || key->kind != SS_Y_SCALAR || strcmp(key->text, "name") != 0 || !isScalar(val)) continue;
				if (!isIdentifier(val->text)) continue;
				if (nameTaken(p, val->text)) {
					char ep[PATH_LEN];
					spf(ep, sizeof ep, "%s[%d].name", listNames[l], i);
					perr(p, val, ep, "duplicate instance name '%s'", val->text);
				} else {
					takeName(p, val->text);
				}
			}
		}
	}
	s->models = xcalloc((size_t)total, sizeof *s->models);
	for (int l = 0; l < 2; ++l) {
		if (!lists[l]) continue;
		for (int i = 0; i < lists[l]->count; ++i)
			parseModel(p, lists[l]->items[i], listNames[l], i, listKinds[l], &s->models[s->modelCount++]);
	}

	parseContact(p, mapGetValue(&m, "contact"));
	parseConing(p, mapGetValue(&m, "coning"));

	if ((v = mapGetValue(&m, "requirements")) != NULL) {
		if (v->kind != SS_Y_SEQ) {
			perr(p, v, "requirements", "expected a list of requirements, got %s", kindName(v));
		} else {
			s->requirements = xcalloc((size_t)v->count, sizeof *s->requirements);
			s->requirementCount = v->count;
			for (int i = 0; i < v->count; ++i) parseRequirement(p, v->items[i], i, &s->requirements[i]);
		}
	}
	s->mcRuns = 100;
	s->mcSeed = 1;
	s->mcSampling = SS_SAMPLING_MC;
	s->mcRunTimeout = 60;
	if ((v = mapGetValue(&m, "monte_carlo")) != NULL) parseMonteCarlo(p, v);
	mapClose(p, &m, NULL);
}

double ssScenario_HistoryRows(const ssScenario *s)
{
	double rows = s->outputStep > 0 ? floor(s->tEnd / s->outputStep) + 1.0 : 1001.0;
	/* the dense output windows and the extra output times add their rows (counted even where
	 * they fall on a row of the regular grid: at most that many too many) */
	for (int w = 0; w < s->outputWindowCount; ++w) {
		const ssOutputWindow *ow = &s->outputWindows[w];
		double to = fmin(ow->to, s->tEnd);
		if (ow->step > 0 && to > ow->from) rows += floor((to - ow->from) / ow->step) + 1.0;
	}
	return rows + s->outputTimeCount;
}

/* The value node of key in a YAML mapping (no merge keys), or NULL. */
static ssYNode *rawKey(ssYNode *map, const char *key)
{
	map = ssYaml_Deref(map);
	if (!map || map->kind != SS_Y_MAP) return NULL;
	for (int i = 0; i < map->count; ++i) {
		ssYNode *k = ssYaml_Deref(map->items[2 * i]);
		if (k && k->kind == SS_Y_SCALAR && strcmp(k->text, key) == 0) return ssYaml_Deref(map->items[2 * i + 1]);
	}
	return NULL;
}

/* time.end 1e12 s or an output step of 1e-15 s wrote history at 40 MB/s until the disk was
 * full: the rows (regular grid, output windows, output times) and the bytes are estimated
 * here, and a scenario above the limit is refused with the estimate. The columns are those
 * sim.c writes (25 per body, 13 relative, clearance) except the plugin channels, which are
 * known only once the plugins are created (paper_spring: 31 of its 73 columns), so the
 * estimate says "plus the plugin channels". 16 bytes a value is on the high side of what
 * %.17g rows average (paper_spring: 13.7). */
static void checkHistorySize(P *p, ssYNode *root, const ssLoadOptions *opt)
{
	ssScenario *s = p->s;
	double limit = opt && opt->maxHistoryBytes != 0 ? opt->maxHistoryBytes : SS_DEFAULT_MAX_HISTORY_BYTES;
	if (limit < 0) return;
	double rows = ssScenario_HistoryRows(s);
	int geometry = 0;
	for (int b = 0; b < s->bodyCount; ++b) geometry |= s->bodies[b].partCount > 0;
	/* time, 25 per body, 13 relative (two bodies or more), clearance (sim.c buildColumns) */
	double columns = 1 + 25.0 * s->bodyCount + (s->bodyCount >= 2 ? 13 : 0) + geometry;
	double bytes = rows * columns * SS_HISTORY_BYTES_PER_VALUE;
	if (bytes <= limit) return;
	ssYNode *t = rawKey(root, "time");
	ssYNode *at = rawKey(t, "output_step");
	const char *path = "time.output_step";
	if (!at) {
		at = rawKey(t, "end");
		path = "time.end";
	}
	perr(p, at ? at : t, path,
	     "the history would have %.3g rows (end %g s / output_step %g s, with the output windows and times), "
	     "about %.3g GB (%.0f columns at %.0f bytes, plus the plugin channels): more than the limit of %.3g GB; "
	     "write a longer output_step or a shorter end, or raise the limit (--max-history-mb)",
	     rows, s->tEnd, s->outputStep, bytes / 1e9, columns, SS_HISTORY_BYTES_PER_VALUE, limit / 1e9);
}

ssLoadOptions ssDefaultLoadOptions(void)
{
	ssLoadOptions o;
	memset(&o, 0, sizeof o);
	return o;
}

ssScenario *ssLoadScenarioText(const char *text, size_t size, const char *path, ssRegistry *reg,
                               const ssLoadOptions *opt, ssDiag *diag)
{
	ssDiag local;
	ssDiag_Init(&local);
	ssScenario *s = xcalloc(1, sizeof *s);
	s->path = xstrdup(path);
	s->dir = absDir(path);
	s->registry = reg;
	s->relB = 1;
	P p = {.file = path,
	       .diag = &local,
	       .s = s,
	       .reg = (opt && opt->noPluginPaths) ? NULL : reg,
	       .strictUnits = opt && opt->strictUnits};
	ssSha256_Hex(text, size, s->hash);

	ssYDoc doc;
	if (ssYaml_Parse(text, size, isJsonPath(path), path, &local, &doc) == 0) {
		if (!doc.root)
			perr(&p, NULL, NULL, "the scenario file is empty");
		else
			parseTop(&p, doc.root);
		if (doc.root && !ssDiag_HasErrors(&local)) checkHistorySize(&p, doc.root, opt);
		ssYaml_Free(&doc);
	}
	ssStrSet_Free(&p.instanceNames);
	ssStrSet_Free(&p.nextSuffix);

	int bad = ssDiag_HasErrors(&local);
	mergeSorted(diag, &local);
	ssDiag_Free(&local);
	if (bad) {
		ssScenario_Destroy(s);
		return NULL;
	}
	return s;
}

ssScenario *ssLoadScenarioWith(const char *path, ssRegistry *reg, const ssLoadOptions *opt, ssDiag *diag)
{
	char why[256];
	/* a device, a pipe or a huge file is refused before reading (/dev/zero never ends) */
	if (ssFile_CheckRegular(path, SS_YAML_MAX_BYTES, why, sizeof why) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path, 0, 0, NULL, "cannot read the scenario: %s", why);
		return NULL;
	}
	size_t size = 0;
	char *buf = ssReadFile(path, &size);
	if (!buf) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path, 0, 0, NULL, "cannot read the scenario: %s", strerror(errno));
		return NULL;
	}
	ssScenario *s = ssLoadScenarioText(buf, size, path, reg, opt, diag);
	free(buf);
	return s;
}

ssScenario *ssLoadScenario(const char *path, ssRegistry *reg, ssDiag *diag)
{
	ssLoadOptions o = ssDefaultLoadOptions();
	return ssLoadScenarioWith(path, reg, &o, diag);
}

static void freeUse(ssPluginUse *u)
{
	int n = u->plugin ? u->plugin->desc->paramCount : 0;
	if (u->real)
		for (int i = 0; i < n; ++i) free(u->real[i]);
	if (u->text)
		for (int i = 0; i < n; ++i) free(u->text[i]);
	if (u->tableData)
		for (int i = 0; i < n; ++i) free(u->tableData[i]);
	free(u->real);
	free(u->realCount);
	free(u->text);
	free(u->tables);
	free(u->tableData);
	free(u->given);
	free(u->paramLoc);
	free(u->name);
}

void ssScenario_Destroy(ssScenario *s)
{
	if (!s) return;
	for (int b = 0; b < s->bodyCount; ++b) {
		ssBodyDef *bd = &s->bodies[b];
		for (int i = 0; i < bd->partCount; ++i) {
			free(bd->parts[i].name);
			free(bd->parts[i].points);
			free(bd->parts[i].file);
		}
		free(bd->parts);
		free(bd->name);
	}
	free(s->bodies);
	freeUse(&s->integrator);
	for (int i = 0; i < s->modelCount; ++i) freeUse(&s->models[i]);
	free(s->models);
	for (int i = 0; i < s->pluginPathCount; ++i) free(s->pluginPaths[i]);
	free(s->pluginPaths);
	free(s->outputTimes);
	free(s->outputWindows);
	for (int i = 0; i < s->dispersionCount; ++i) {
		free(s->dispersions[i].path);
		free(s->dispersions[i].group);
		free(s->dispersions[i].siUnit);
	}
	free(s->dispersions);
	for (int i = 0; i < s->requirementCount; ++i) free(s->requirements[i].name);
	free(s->requirements);
	free(s->path);
	free(s->dir);
	free(s->name);
	free(s->description);
	free(s);
}

const ssPluginUse *ssScenario_FindModel(const ssScenario *s, const char *name)
{
	for (int i = 0; i < s->modelCount; ++i)
		if (s->models[i].name && strcmp(s->models[i].name, name) == 0) return &s->models[i];
	return NULL;
}

int ssScenario_FindBody(const ssScenario *s, const char *name)
{
	for (int i = 0; i < s->bodyCount; ++i)
		if (s->bodies[i].name && strcmp(s->bodies[i].name, name) == 0) return i;
	return -1;
}
