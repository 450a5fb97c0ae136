/*
 * Scenario parser: YAML/JSON -> ssScenario (SI), with every problem collected into ssDiag
 * (file:line:column, key path, message). The format is documented in docs/scenario.md.
 *
 * The YAML tree comes from scenario/ytree.c, which keeps source positions and refuses alias
 * bombs before anything here walks the tree. Key lookups go through Map (keymap.c), which
 * records the keys asked for: whatever the file has that nobody asked for is an unknown key,
 * reported with the nearest valid key at that level. Each mapping is opened with its key
 * table (keys.c), whose keys are the valid ones; a key read that the table lacks, or listed
 * there but not read, is an internal error (tests/scenario/test_keys.c), so the tables, the
 * parser and the generated JSON Schema cannot drift apart.
 *
 * One concept per file, sharing scenario/parse.h: keys.c (the key tables of the sections,
 * scenario/keys.h: every mapping is opened with its table), keymap.c (key map and messages), values.c
 * (scalars and bounds), dispersion.c (the dispersion grammar), bodies.c (bodies, inertia and
 * geometry), tables.c (tables and CSV files), pluginuse.c (plugin uses and their parameters,
 * the integrator), sections.c (the top-level sections). This file: loading a scenario from
 * text or a file, the diagnostics' order, the history size limit, and freeing.
 */
#include "scenario/parse.h"

#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "sim/columns.h"
#include "util/fsutil.h"
#include "util/sha256.h"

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
	/* after the parse (no out-of-memory target): without the memory to sort, file order */
	DiagRef *order = calloc((size_t)(n ? n : 1), sizeof *order);
	for (int i = 0; i < n; ++i) {
		if (order) order[i] = (DiagRef){&src->items[i], i};
	}
	if (order) qsort(order, (size_t)n, sizeof *order, cmpDiagRef);
	int shown = n < MAX_REPORTED_PROBLEMS ? n : MAX_REPORTED_PROBLEMS, errorsShown = 0;
	for (int i = 0; i < shown; ++i) {
		const ssDiagItem *it = order ? order[i].item : &src->items[i];
		ssDiag_Add(dst, it->level, it->file, it->line, it->column, it->path, "%s",
		           it->message ? it->message : "(message lost: out of memory)");
		errorsShown += it->level == SS_DIAG_ERROR;
	}
	if (n > shown)
		ssDiag_Add(dst, src->errors > errorsShown ? SS_DIAG_ERROR : SS_DIAG_WARNING,
		           order ? order[shown].item->file : src->items[shown].file, 0, 0, NULL,
		           "%d more problems not shown (the first %d are above)", n - shown, shown);
	/* errors whose message could not be stored still count */
	int errorsGiven = errorsShown + (n > shown && src->errors > errorsShown);
	if (src->errors > errorsGiven) dst->errors += src->errors - errorsGiven;
	free(order);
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
 * sim.c writes (the column table's count, sim/columns.h) except the plugin channels, which are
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
	double columns = ssHist_RunColumnCount(s->bodyCount, s->relPairCount, geometry, s->clearancePairCount);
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

/* The parse proper, with the out-of-memory target set: 0, or -1 when an allocation failed
 * (what was parsed until then hangs from p->s, for ssScenario_Destroy). setjmp lives here,
 * and everything the parse changes is reached through pointers, so nothing the caller
 * reads afterwards is a local variable changed between setjmp and longjmp. */
static int parseGuarded(P *p, const char *text, size_t size, const char *path, const ssLoadOptions *opt,
                        ssYDoc *doc, int *docOpen)
{
	jmp_buf oom;
	if (setjmp(oom)) {
		setOutOfMemoryTarget(NULL);
		mapReleaseOpen(p); /* their frames are gone; what they allocated is not */
		return -1;
	}
	setOutOfMemoryTarget(&oom);
	ssScenario *s = p->s;
	s->path = xstrdup(path);
	s->dir = absDir(path);
	if (ssYaml_Parse(text, size, isJsonPath(path), path, p->diag, doc) == 0) {
		*docOpen = 1;
		if (!doc->root)
			perr(p, NULL, NULL, "the scenario file is empty");
		else
			parseTop(p, doc->root);
		if (doc->root) resolveDispersionTargets(p);
		if (doc->root && !ssDiag_HasErrors(p->diag)) checkHistorySize(p, doc->root, opt);
	}
	setOutOfMemoryTarget(NULL);
	return 0;
}

ssScenario *ssLoadScenarioText(const char *text, size_t size, const char *path, ssRegistry *reg,
                               const ssLoadOptions *opt, ssDiag *diag)
{
	ssScenario *s = calloc(1, sizeof *s);
	if (!s) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path, 0, 0, NULL, "out of memory while reading the scenario");
		return NULL;
	}
	ssDiag local;
	ssDiag_Init(&local);
	/* the plugin uses point into the registry: the scenario keeps it alive until destroy */
	s->registry = ssRegistry_Retain(reg);
	s->relB = 1;
	P p = {.file = path,
	       .diag = &local,
	       .s = s,
	       .reg = (opt && opt->noPluginPaths) ? NULL : reg,
	       .strictUnits = opt && opt->strictUnits};
	ssSha256_Hex(text, size, s->hash);

	ssYDoc doc;
	memset(&doc, 0, sizeof doc);
	int docOpen = 0;
	if (parseGuarded(&p, text, size, path, opt, &doc, &docOpen) != 0)
		ssDiag_Add(&local, SS_DIAG_ERROR, path, 0, 0, NULL,
		           "out of memory while reading the scenario (it needs more memory than this process may use)");
	if (docOpen) ssYaml_Free(&doc);
	ssStrSet_Free(&p.instanceNames);
	ssStrSet_Free(&p.nextSuffix);
	free(p.dispSlots);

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
	ssScenarioBuilt *built = atomic_load(&s->builtGeometry);
	if (built) built->destroy(built); /* before the parts it was built from */
	/* a parse cut short by an allocation failure may have set a count before its array */
	for (int b = 0; s->bodies && b < s->bodyCount; ++b) {
		ssBodyDef *bd = &s->bodies[b];
		for (int i = 0; bd->parts && i < bd->partCount; ++i) {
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
	free(s->relPairs);
	free(s->neverTouch);
	free(s->clearancePairs);
	free(s->path);
	free(s->dir);
	free(s->name);
	free(s->description);
	/* last: the plugin uses above read their descriptors while being freed */
	ssRegistry_Destroy(s->registry);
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

int ssScenario_NeverTouch(const ssScenario *s, int a, int b)
{
	for (int k = 0; k < s->neverTouchCount; ++k)
		if ((s->neverTouch[k][0] == a && s->neverTouch[k][1] == b) || (s->neverTouch[k][0] == b && s->neverTouch[k][1] == a))
			return 1;
	return 0;
}

void ssScenario_PairName(const ssScenario *s, int a, int b, char *buf, size_t size)
{
	snprintf(buf, size, "%s-%s", s->bodies[a].name, s->bodies[b].name);
}
