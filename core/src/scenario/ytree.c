#include "scenario/ytree.h"

#include <libfyaml.h>
#include <limits.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "util/grow.h"
#include "util/hash.h"
#include "util/textcheck.h"

#define SATURATE (LONG_MAX / 4)

static long satAdd(long a, long b)
{
	long s = a + b;
	return s > SATURATE ? SATURATE : s;
}

typedef struct Anchor {
	char *name; /* owned by the node */
	uint64_t hash;
	ssYNode *node;
} Anchor;

typedef struct Builder {
	ssYDoc *doc;
	const char *file;
	ssDiag *diag;
	ssYNode **stack;
	int depth, stackCap;
	Anchor *anchors;          /* open-addressing hash table, capacity a power of two */
	size_t anchorCount, anchorCap;
	int failed;
	int outOfMemory;
} Builder;

static ssYNode *newNode(Builder *b, ssYKind kind, const struct fy_mark *m)
{
	ssYDoc *d = b->doc;
	if (SS_GROW(d->all, d->nodeCap, d->nodeCount + 1L, 64) != 0) return NULL;
	ssYNode *n = calloc(1, sizeof *n);
	if (!n) return NULL;
	d->all[d->nodeCount++] = n;
	n->kind = kind;
	n->line = m ? m->line + 1 : 0;
	n->column = m ? m->column + 1 : 0;
	n->expanded = 1;
	n->depth = 1;
	return n;
}

static int addChild(ssYNode *parent, ssYNode *child)
{
	int used = parent->kind == SS_Y_MAP ? (int)(parent->len) : parent->count;
	if (SS_GROW(parent->items, parent->cap, used + 1L, 4) != 0) return -1;
	parent->items[used] = child;
	if (parent->kind == SS_Y_MAP) {
		parent->len++; /* MAP: len counts items while building */
		parent->count = (int)(parent->len / 2);
	} else {
		parent->count++;
	}
	return 0;
}

static char *dupText(struct fy_token *t, size_t *lenOut)
{
	size_t len = 0;
	const char *s = t ? fy_token_get_text(t, &len) : NULL;
	char *c = malloc(len + 1);
	if (!c) return NULL;
	if (len) memcpy(c, s, len);
	c[len] = '\0';
	if (lenOut) *lenOut = len;
	return c;
}

__attribute__((format(printf, 4, 5))) static void fail(Builder *b, int line, int column, const char *fmt, ...)
{
	char buf[512];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	ssDiag_Add(b->diag, SS_DIAG_ERROR, b->file, line, column, NULL, "%s", buf);
	b->failed = 1;
}

static void outOfMemory(Builder *b, int line, int column)
{
	if (b->outOfMemory) return;
	b->outOfMemory = 1;
	fail(b, line, column,
	     "out of memory while reading the scenario (%d nodes so far): the file was not fully read and is refused",
	     b->doc->nodeCount);
}

static uint64_t hashName(const char *s) { return ssHash_Fnv1a64(SS_FNV1A64_BASIS, s, strlen(s)); }

/* The slot of name in the table: its entry, or the empty slot where it would go. */
static Anchor *anchorSlot(Anchor *table, size_t cap, const char *name, uint64_t h)
{
	for (size_t i = (size_t)h & (cap - 1);; i = (i + 1) & (cap - 1))
		if (!table[i].name || (table[i].hash == h && strcmp(table[i].name, name) == 0)) return &table[i];
}

/* Anchors live in a hash table (a file of 100 000 anchors took 72 s with a linear search);
 * a redefined anchor replaces the earlier one, as YAML says the latest definition wins. */
static int defineAnchor(Builder *b, struct fy_token *anchor, ssYNode *n)
{
	if (!anchor) return 0;
	n->anchor = dupText(anchor, NULL);
	if (!n->anchor) return -1;
	if (2 * (b->anchorCount + 1) > b->anchorCap) {
		size_t cap = b->anchorCap ? 2 * b->anchorCap : 64;
		Anchor *t = calloc(cap, sizeof *t);
		if (!t) return -1;
		for (size_t i = 0; i < b->anchorCap; ++i)
			if (b->anchors[i].name) *anchorSlot(t, cap, b->anchors[i].name, b->anchors[i].hash) = b->anchors[i];
		free(b->anchors);
		b->anchors = t;
		b->anchorCap = cap;
	}
	uint64_t h = hashName(n->anchor);
	Anchor *slot = anchorSlot(b->anchors, b->anchorCap, n->anchor, h);
	if (!slot->name) b->anchorCount++;
	*slot = (Anchor){n->anchor, h, n};
	return 0;
}

static ssYNode *findAnchor(Builder *b, const char *name)
{
	if (!b->anchorCap) return NULL;
	Anchor *slot = anchorSlot(b->anchors, b->anchorCap, name, hashName(name));
	return slot->name ? slot->node : NULL;
}

/* Attaches a finished node to the current parent (or makes it the root) and accounts the
 * expansion of the parent; refuses alias bombs at the node where the budget is crossed. */
static int attach(Builder *b, ssYNode *n)
{
	if (n->depth > SS_YAML_MAX_DEPTH) {
		fail(b, n->line, n->column,
		     "nesting deeper than %d levels (counting through aliases): refused", SS_YAML_MAX_DEPTH);
		return -1;
	}
	if (n->viaAlias > SS_YAML_ALIAS_BUDGET) {
		fail(b, n->line, n->column,
		     "aliases here expand to more than %ld nodes: refused (an alias bomb, 'billion laughs'?); "
		     "write the values out instead of nesting aliases",
		     SS_YAML_ALIAS_BUDGET);
		return -1;
	}
	if (b->depth == 0) {
		if (b->doc->root) {
			fail(b, n->line, n->column, "only one YAML document per scenario file");
			return -1;
		}
		b->doc->root = n;
		return 0;
	}
	ssYNode *p = b->stack[b->depth - 1];
	if (addChild(p, n) != 0) {
		outOfMemory(b, n->line, n->column);
		return -1;
	}
	p->expanded = satAdd(p->expanded, n->expanded);
	p->viaAlias = satAdd(p->viaAlias, n->viaAlias);
	if (n->depth + 1 > p->depth) p->depth = n->depth + 1;
	/* a running check on the open parents too, so that a long flat list of aliases is
	 * refused as soon as it crosses the budget, not at its end */
	if (p->viaAlias > SS_YAML_ALIAS_BUDGET) {
		fail(b, n->line, n->column,
		     "aliases here expand to more than %ld nodes: refused (an alias bomb, 'billion laughs'?); "
		     "write the values out instead of nesting aliases",
		     SS_YAML_ALIAS_BUDGET);
		return -1;
	}
	return 0;
}

static int push(Builder *b, ssYNode *n)
{
	if (SS_GROW(b->stack, b->stackCap, b->depth + 1L, 16) != 0) {
		outOfMemory(b, n->line, n->column);
		return -1;
	}
	n->open = 1;
	b->stack[b->depth++] = n;
	if (b->depth > SS_YAML_MAX_DEPTH) {
		fail(b, n->line, n->column, "nesting deeper than %d levels: refused", SS_YAML_MAX_DEPTH);
		return -1;
	}
	return 0;
}

static void collectParserErrors(Builder *b, struct fy_diag *fd)
{
	void *it = NULL;
	struct fy_diag_error *e;
	int any = 0;
	while ((e = fy_diag_errors_iterate(fd, &it)) != NULL) {
		if (e->type < FYET_ERROR) continue;
		ssDiag_Add(b->diag, SS_DIAG_ERROR, b->file, e->line, e->column, NULL, "YAML syntax: %s",
		           e->msg ? e->msg : "error");
		any = 1;
	}
	if (!any) ssDiag_Add(b->diag, SS_DIAG_ERROR, b->file, 0, 0, NULL, "YAML syntax error");
	b->failed = 1;
}

static void discardOutput(struct fy_diag *diag, void *user, const char *buf, size_t len)
{
	(void)diag;
	(void)user;
	(void)buf;
	(void)len;
}

/* The events of one parse; returns 1 when the stream ended normally. */
static int buildTree(Builder *b, struct fy_parser *fyp)
{
	struct fy_event *e;
	int documents = 0, ended = 0;
	while (!b->failed && (e = fy_parser_parse(fyp)) != NULL) {
		const struct fy_mark *m = fy_event_start_mark(e);
		int line = m ? m->line + 1 : 0, col = m ? m->column + 1 : 0;
		ssYNode *n = NULL;
		switch (e->type) {
		case FYET_STREAM_END:
			ended = 1;
			break;
		case FYET_DOCUMENT_START:
			if (++documents > 1) fail(b, line, col, "only one YAML document per scenario file");
			break;
		case FYET_SCALAR:
			n = newNode(b, SS_Y_SCALAR, m);
			if (!n || !(n->text = dupText(e->scalar.value, &n->len)) || defineAnchor(b, e->scalar.anchor, n) != 0) {
				outOfMemory(b, line, col);
				break;
			}
			n->plain = fy_token_scalar_style(e->scalar.value) == FYSS_PLAIN;
			attach(b, n);
			break;
		case FYET_ALIAS: {
			n = newNode(b, SS_Y_ALIAS, m);
			char *name = n ? dupText(e->alias.anchor, NULL) : NULL;
			if (!name) {
				outOfMemory(b, line, col);
				break;
			}
			ssYNode *t = findAnchor(b, name);
			if (!t) {
				fail(b, n->line, n->column, "alias '*%s' names no anchor defined before it", name);
			} else if (t->open) {
				fail(b, n->line, n->column, "alias '*%s' refers to a node that contains it (recursive alias)", name);
			} else {
				n->target = t;
				n->expanded = t->expanded;
				n->viaAlias = t->expanded;
				n->depth = t->depth;
				attach(b, n);
			}
			free(name);
			break;
		}
		case FYET_SEQUENCE_START:
		case FYET_MAPPING_START:
			n = newNode(b, e->type == FYET_SEQUENCE_START ? SS_Y_SEQ : SS_Y_MAP, m);
			if (!n || defineAnchor(b,
			                       e->type == FYET_SEQUENCE_START ? e->sequence_start.anchor : e->mapping_start.anchor,
			                       n) != 0) {
				outOfMemory(b, line, col);
				break;
			}
			push(b, n);
			break;
		case FYET_SEQUENCE_END:
		case FYET_MAPPING_END:
			if (b->depth > 0) {
				n = b->stack[--b->depth];
				n->open = 0;
				if (n->kind == SS_Y_MAP) n->len = 0;
				attach(b, n);
			}
			break;
		default:
			break;
		}
		fy_parser_event_free(fyp, e);
	}
	return ended;
}

int ssYaml_Parse(const char *buf, size_t len, int json, const char *file, ssDiag *diag, ssYDoc *doc)
{
	memset(doc, 0, sizeof *doc);
	Builder b = {.doc = doc, .file = file, .diag = diag};

	if (len > SS_YAML_MAX_BYTES) {
		ssDiag_Add(diag, SS_DIAG_ERROR, file, 0, 0, NULL,
		           "the scenario is %.1f MiB, more than the limit of %d MiB: refused (a scenario names its "
		           "data; put long tables in CSV files)",
		           (double)len / (1024.0 * 1024.0), SS_YAML_MAX_BYTES >> 20);
		return -1;
	}
	/* the bytes first: libfyaml must never see what it cannot handle (it hangs on "%\xd7") */
	ssTextProblem tp;
	if (ssText_Check(buf, len, &tp) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, file, tp.line, tp.column, NULL, "%s", tp.message);
		return -1;
	}

	struct fy_diag_cfg dc;
	fy_diag_cfg_default(&dc);
	dc.fp = NULL;
	dc.output_fn = discardOutput;
	dc.colorize = false;
	struct fy_diag *fd = fy_diag_create(&dc);
	if (!fd) {
		ssDiag_Add(diag, SS_DIAG_ERROR, file, 0, 0, NULL, "cannot create the YAML parser (out of memory?)");
		return -1;
	}
	fy_diag_set_collect_errors(fd, true);

	/* Events only: the library never builds or resolves a document (no
	 * FYPCF_RESOLVE_DOCUMENT), so aliases reach us unexpanded. */
	struct fy_parse_cfg cfg = {0};
	cfg.flags = FYPCF_QUIET | FYPCF_COLLECT_DIAG | (json ? FYPCF_JSON_FORCE : FYPCF_JSON_NONE);
	cfg.diag = fd;
	struct fy_parser *fyp = fy_parser_create(&cfg);
	if (!fyp || fy_parser_set_string(fyp, buf, len) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, file, 0, 0, NULL, "cannot create the YAML parser (out of memory?)");
		if (fyp) fy_parser_destroy(fyp);
		fy_diag_destroy(fd);
		return -1;
	}

	int ended = buildTree(&b, fyp);
	if (!b.failed && fy_parser_get_stream_error(fyp)) collectParserErrors(&b, fd);
	/* the library stops handing out events when it cannot allocate, without always flagging
	 * an error: a stream that did not reach its end is never a smaller valid document */
	if (!b.failed && !ended)
		fail(&b, 0, 0,
		     "the YAML parser stopped before the end of the file (out of memory?): the scenario is refused");

	fy_parser_destroy(fyp);
	fy_diag_destroy(fd);
	free(b.stack);
	free(b.anchors);
	if (b.failed) {
		ssYaml_Free(doc);
		return -1;
	}
	return 0;
}

void ssYaml_Free(ssYDoc *doc)
{
	for (int i = 0; i < doc->nodeCount; ++i) {
		free(doc->all[i]->text);
		free(doc->all[i]->items);
		free(doc->all[i]->anchor);
		free(doc->all[i]);
	}
	free(doc->all);
	memset(doc, 0, sizeof *doc);
}

ssYNode *ssYaml_Deref(ssYNode *n)
{
	/* targets are never aliases themselves (an alias has no anchor), one hop suffices */
	while (n && n->kind == SS_Y_ALIAS) n = n->target;
	return n;
}

int ssYaml_IsNull(const ssYNode *n)
{
	if (!n) return 1;
	if (n->kind != SS_Y_SCALAR || !n->plain) return 0;
	return n->len == 0 || strcmp(n->text, "~") == 0 || strcmp(n->text, "null") == 0 ||
	       strcmp(n->text, "Null") == 0 || strcmp(n->text, "NULL") == 0;
}
