/*
 * Key map and messages: Map (a mapping with merge keys resolved, recording the keys asked for,
 * so whatever nobody asked for is reported as unknown with the nearest valid key), the
 * diagnostics of the parse (perr/pwarn with file:line:column and key path), key paths, and
 * the small string helpers they need (allocation, list joining; the nearest name is
 * util/spelling.c).
 * Part of the scenario parser (see scenario.c for the map of its files).
 */
#include "scenario/parse.h"
#include "util/grow.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* snprintf that may truncate (paths are for messages; a cut path is still useful) */
__attribute__((format(printf, 3, 4))) void spf(char *buf, size_t size, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(buf, size, fmt, ap);
	va_end(ap);
}

/* ------------------------------------------------------------------------------------ */
/* small helpers                                                                        */
/* ------------------------------------------------------------------------------------ */

/* Where an allocation failure of the parse running on this thread jumps to (set by
 * ssLoadScenarioText around the parse): the parser's code can then use what it allocates
 * without a check at every call, and a failure still comes out as an error, never a crash. */
static _Thread_local jmp_buf *gOutOfMemory;

void setOutOfMemoryTarget(jmp_buf *target) { gOutOfMemory = target; }

void outOfMemory(void)
{
	if (gOutOfMemory) longjmp(*gOutOfMemory, 1);
}

void *xcalloc(size_t n, size_t size)
{
	void *p = calloc(n ? n : 1, size ? size : 1);
	if (!p) outOfMemory();
	return p;
}

char *xstrdup(const char *s)
{
	if (!s) return NULL;
	char *c = strdup(s);
	if (!c) outOfMemory();
	return c;
}

void joinList(char *buf, size_t size, const char *const *items, int n)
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


static void report(P *p, ssDiagLevel level, const ssYNode *n, const char *path, const char *fmt,
                   va_list ap)
{
	char buf[1024];
	vsnprintf(buf, sizeof buf, fmt, ap);
	ssDiag_Add(p->diag, level, p->file, n ? n->line : 0, n ? n->column : 0,
	           (path && *path) ? path : NULL, "%s", buf);
}

__attribute__((format(printf, 4, 5))) void perr(P *p, const ssYNode *n, const char *path,
                                                        const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	report(p, SS_DIAG_ERROR, n, path, fmt, ap);
	va_end(ap);
}

__attribute__((format(printf, 4, 5))) void pwarn(P *p, const ssYNode *n, const char *path,
                                                         const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	report(p, SS_DIAG_WARNING, n, path, fmt, ap);
	va_end(ap);
}

ssSourceLoc locOf(const ssYNode *n)
{
	ssSourceLoc l = {n ? n->line : 0, n ? n->column : 0};
	return l;
}

const char *kindName(const ssYNode *n)
{
	n = ssYaml_Deref((ssYNode *)n);
	if (!n || ssYaml_IsNull(n)) return "nothing";
	switch (n->kind) {
	case SS_Y_SEQ: return "a list";
	case SS_Y_MAP: return "a mapping";
	default: return "a scalar";
	}
}

void joinPath(char *out, const char *base, const char *key)
{
	if (base && *base)
		spf(out, PATH_LEN, "%s.%s", base, key);
	else
		spf(out, PATH_LEN, "%s", key);
}

void indexPath(char *out, const char *base, int i)
{
	spf(out, PATH_LEN, "%s[%d]", base, i);
}

/* ------------------------------------------------------------------------------------ */
/* Map: a mapping with merge keys resolved, recording the keys asked for                */
/* ------------------------------------------------------------------------------------ */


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
	m->slots = xcalloc(cap, sizeof *m->slots);
	m->slotCap = cap;
	for (int i = 0; i < m->n; ++i) m->slots[mapSlot(m, m->e[i].key, m->e[i].hash)] = i + 1;
}

MapEntry *mapFindEntry(Map *m, const char *key)
{
	if (m->slots) {
		int i = m->slots[mapSlot(m, key, ssHash_Fnv1a64(SS_FNV1A64_BASIS, key, strlen(key)))];
		return i ? &m->e[i - 1] : NULL;
	}
	for (int i = 0; i < m->n; ++i)
		if (strcmp(m->e[i].key, key) == 0) return &m->e[i];
	return NULL;
}

static void mapAdd(Map *m, const char *key, ssYNode *k, ssYNode *v, int merged)
{
	if (SS_GROW(m->e, m->cap, m->n + 1L, 8) != 0) outOfMemory();
	uint64_t h = ssHash_Fnv1a64(SS_FNV1A64_BASIS, key, strlen(key));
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

static const ssKeyTable *tableOf(const Map *m, const char *key, int aliasToo)
{
	for (int t = 0; t < m->tableCount; ++t) {
		const ssKeyDef *k = ssKeys_Find(m->tables[t], key);
		if (k && (aliasToo || !strcmp(k->name, key))) return m->tables[t];
	}
	return NULL;
}

static void askTable(Map *m, const ssKeyTable *keys)
{
	if (!keys || m->tableCount >= 2) return;
	m->tables[m->tableCount++] = keys;
	for (int i = 0; i < keys->count; ++i) mapAsk(m, keys->keys[i].name);
}

void mapUseVariant(Map *m, const ssKeyTable *variant) { askTable(m, variant); }

const char *tableWhat(char *buf, size_t size, const char *what, const ssKeyTable *t)
{
	const char *names[64];
	int n = 0;
	for (int i = 0; i < t->count && n < 64; ++i) names[n++] = t->keys[i].name;
	char list[600];
	joinList(list, sizeof list, names, n);
	spf(buf, size, "%s {%s}", what, list);
	return buf;
}

const ssKeyDef *mapKey(const Map *m, const char *key)
{
	const ssKeyTable *t = tableOf(m, key, 1);
	return t ? ssKeys_Find(t, key) : NULL;
}

/* Opens node (alias-resolved) as a mapping; reports when it is not one. what: "a body". */
int mapOpen(P *p, Map *m, ssYNode *node, const char *path, const char *what, const ssKeyTable *keys)
{
	memset(m, 0, sizeof *m);
	spf(m->path, sizeof m->path, "%s", path ? path : "");
	m->node = ssYaml_Deref(node);
	if (!m->node || m->node->kind != SS_Y_MAP) {
		perr(p, node, path, "expected %s (a mapping of keys), got %s", what, kindName(node));
		m->node = NULL;
		return -1;
	}
	if (p->openMapCount < MAP_OPEN_DEPTH) p->openMaps[p->openMapCount++] = m;
	mapCollect(p, m, m->node, 0, 0);
	m->ok = 1;
	askTable(m, keys);
	return 0;
}

static void forgetOpen(P *p, const Map *m)
{
	for (int i = p->openMapCount - 1; i >= 0; --i)
		if (p->openMaps[i] == m) {
			memmove(&p->openMaps[i], &p->openMaps[i + 1], (size_t)(p->openMapCount - 1 - i) * sizeof p->openMaps[0]);
			--p->openMapCount;
			return;
		}
}

void mapReleaseOpen(P *p)
{
	for (int i = 0; i < p->openMapCount; ++i) {
		free(p->openMaps[i]->e);
		free(p->openMaps[i]->slots);
		p->openMaps[i]->e = NULL;
		p->openMaps[i]->slots = NULL;
	}
	p->openMapCount = 0;
}

void mapAsk(Map *m, const char *key)
{
	for (int i = 0; i < m->nasked; ++i)
		if (strcmp(m->asked[i], key) == 0) return;
	if (m->nasked < MAX_ASKED) m->asked[m->nasked++] = key;
	/* a key the parser reads must be in the tables (but a plugin use's parameters come from
	 * the plugin's own table) */
	int open = m->tableCount == 0;
	for (int t = 0; t < m->tableCount; ++t) open |= m->tables[t]->open;
	if (!open && !tableOf(m, key, 1) && m->undescribedCount < 4) m->undescribed[m->undescribedCount++] = key;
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
ssYNode *mapGetValue(Map *m, const char *key)
{
	ssYNode *v = mapGet(m, key);
	return ssYaml_IsNull(v) ? NULL : v;
}

/* Reports every key nobody asked for, with the nearest valid one; frees the map. */
void mapClose(P *p, Map *m, const char *context)
{
	/* the tables and the parser disagree: a defect of stagesep, not of the scenario, said
	 * as such so the tests' scenarios catch it (tests/scenario/test_keys.c) */
	for (int i = 0; i < m->undescribedCount; ++i)
		perr(p, m->node, m->path, "internal error: the parser reads the key '%s', which the key table '%s' "
		     "(scenario/keys.c) does not describe", m->undescribed[i], m->tables[m->tableCount - 1]->name);
	for (int i = 0; i < m->n; ++i) {
		if (m->e[i].used || m->e[i].merged) continue;
		char kp[PATH_LEN];
		joinPath(kp, m->path, m->e[i].key);
		/* a valid key left unread: after an error the parser may skip the rest of a mapping,
		 * so it is a defect only in a file with no error so far */
		const ssKeyTable *described = tableOf(m, m->e[i].key, 0);
		if (described) {
			if (!ssDiag_HasErrors(p->diag))
				perr(p, m->e[i].k, kp, "internal error: the key '%s' is in the key table '%s' (scenario/keys.c) but "
				     "the parser did not read it", m->e[i].key, described->name);
			continue;
		}
		const char *near = ssSpelling_Nearest(m->e[i].key, m->asked, m->nasked);
		char list[600];
		joinList(list, sizeof list, m->asked, m->nasked);
		if (near)
			perr(p, m->e[i].k, kp, "unknown key '%s'%s%s; did you mean '%s'?", m->e[i].key,
			     context ? " " : "", context ? context : "", near);
		else
			perr(p, m->e[i].k, kp, "unknown key '%s'%s%s; valid keys: %s", m->e[i].key,
			     context ? " " : "", context ? context : "", list);
	}
	forgetOpen(p, m);
	free(m->e);
	free(m->slots);
	memset(m, 0, sizeof *m);
}
