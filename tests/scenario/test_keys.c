/*
 * The key tables of the core's sections (scenario/keys.c) against the parser, so that the
 * two cannot drift apart (issue 14):
 *  - coverage: one scenario uses every key of every table, every shape and every
 *    requirement kind; a walk of its YAML tree beside the tables checks that it does, and
 *    it parses without an error, so the parser reads every key the tables list (a listed
 *    key the parser skips is an "internal error" of the parse, keymap.c);
 *  - the other way: that scenario once more for each of its mappings, with an unknown key
 *    put in that mapping; the parser's message must list as valid keys exactly the table's
 *    keys (a key the parser reads that the table lacks would be listed too, and is an
 *    "internal error" as well);
 *  - each example parses with no internal error, nor does a scenario broken in most
 *    sections (after an error the parser may leave keys unread: not a defect there);
 *  - the tables themselves: every enumerated selector names its variants in order, numbers
 *    carry a unit, no key twice in a table.
 * The oracle is the parser's own behaviour (its messages and what it accepts); the walk uses
 * only the YAML tree (scenario/ytree.h), not the parser's key map.
 */
#include <glob.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plugin/registry.h"
#include "scenario/keys.h"
#include "scenario/scenario.h"
#include "scenario/ytree.h"
#include "sstmp.h"

static int failures;

static void check(int ok, const char *what, const char *detail)
{
	if (!ok) {
		printf("FAIL %s%s%s\n", what, detail ? ": " : "", detail ? detail : "");
		failures++;
	}
}

/* ---- the scenario that uses every key (flow style: each mapping starts with '{') ---------- */

static const char *kFixture =
	"{name: keys, description: every key of the core tables,\n"
	" plugin_paths: [" SS_BUILD_DIR "/tests/scenario/plugins],\n"
	" time: {end: 1 s, output_step: 1 ms, output_times: [0.5 s],\n"
	"        output_windows: [{from: 0.1 s, to: 0.2 s, step: 0.5 ms}], max_steps: 100000},\n"
	" bodies: [\n"
	"  {name: lower,\n"
	"   mass: {nominal: 2000 kg, tol: 1 %, sigma: 3, dist: truncnormal, lo: 1900 kg, hi: 2100 kg, shared: false,\n"
	"          group: g, rho: 0.5},\n"
	"   inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2, Ixy: 0 kg m^2, Ixz: 0 kg m^2, Iyz: 0 kg m^2},\n"
	"   initial: {position: [0 m, 0 m, 0 m], velocity: [1 m/s, 0 m/s, 0 m/s], euler: [0 deg, 0 deg, 0 deg],\n"
	"             rate: [0 deg/s, 0 deg/s, 0 deg/s]},\n"
	"   separation_plane: 1 m,\n"
	"   geometry: [\n"
	"    {shape: sphere, name: s, position: [0 m, 0 m, 0 m], euler: [0 deg, 0 deg, 0 deg], radius: 0.1 m},\n"
	"    {shape: box, size: [1 m, 1 m, 1 m]},\n"
	"    {shape: capsule, radius: 0.1 m, length: 1 m},\n"
	"    {shape: cylinder, radius: 0.1 m, length: 1 m},\n"
	"    {shape: cone, radius: 0.1 m, length: 1 m, apex: back},\n"
	"    {shape: frustum, back_radius: 0.2 m, front_radius: 0.1 m, length: 1 m},\n"
	"    {shape: tube, inner_radius: 0.1 m, outer_radius: 0.2 m, length: 1 m},\n"
	"    {shape: hull, points: [[0 m, 0 m, 0 m], [1 m, 0 m, 0 m], [0 m, 1 m, 0 m], [0 m, 0 m, 1 m]]},\n"
	"    {shape: mesh, file: part.stl}]},\n"
	"  {name: upper, mass: 500 kg, inertia: {Ix: 300 kg m^2, Iy: 2000 kg m^2, Iz: 2000 kg m^2},\n"
	"   initial: {velocity_E: [1 m/s, 0 m/s, 0 m/s]},\n"
	"   geometry: [{shape: sphere, radius: 0.1 m, position: [5 m, 0 m, 0 m]}]},\n"
	"  {name: third, mass: 50 kg, inertia: {Ix: 3 kg m^2, Iy: 20 kg m^2, Iz: 20 kg m^2},\n"
	"   initial: {velocity_B: [1 m/s, 0 m/s, 0 m/s]}}],\n"
	" relative: [lower, upper],\n"
	" integrator: {plugin: dopri5, atol: {position: 1e-9 m, attitude: 1e-10, velocity: 1e-9 m/s, rate: 1e-10 rad/s,\n"
	"              other: 1e-9}},\n"
	" mechanisms: [{plugin: sstest_mech, name: springs, count: 2, body_a: lower, body_b: upper, stiffness: 1000 N/m,\n"
	"               profile: {file: profile.csv}}],\n"
	" forces: [{plugin: sstest_force}],\n"
	" contact: {mode: record, never_touch: [[lower, third]]},\n"
	" coning: {min_spin_ratio: 0.1, min_spin_rate: 30 deg/s},\n"
	" requirements: [\n"
	"  {name: gap, min_clearance: 1 cm, pair: [lower, upper]},\n"
	"  {name: tip, max_tipoff_rate: 5 deg/s, body: upper},\n"
	"  {name: cone, max_coning: 5 deg, body: upper},\n"
	"  {name: far, min_distance: 1 m, at: 1 s},\n"
	"  {name: touch, kind: no_contact}],\n"
	" monte_carlo: {runs: 10, seed: 7, sampling: lhs, run_timeout: 60 s, envelope_step: 10 ms}}\n";

/* ---- the walk of the YAML tree beside the tables ---------------------------------------- */

#define MAX_TABLES 64
#define MAX_MAPS 256

typedef struct Seen {
	const ssKeyTable *table;
	unsigned char used[64];
} Seen;

typedef struct MapCase {
	int line, column;
	char expected[600]; /* the table's keys, as the parser's message lists them */
	int open;           /* a plugin use: the plugin's parameters follow */
} MapCase;

static Seen gSeen[MAX_TABLES];
static int gSeenCount;
static MapCase gMaps[MAX_MAPS];
static int gMapCount;

static Seen *seen(const ssKeyTable *t)
{
	for (int i = 0; i < gSeenCount; ++i)
		if (gSeen[i].table == t) return &gSeen[i];
	if (gSeenCount == MAX_TABLES) return NULL;
	gSeen[gSeenCount].table = t;
	return &gSeen[gSeenCount++];
}

static ssYNode *value(ssYNode *map, const char *key)
{
	map = ssYaml_Deref(map);
	for (int i = 0; map && map->kind == SS_Y_MAP && i < map->count; ++i)
		if (!strcmp(ssYaml_Deref(map->items[2 * i])->text, key)) return ssYaml_Deref(map->items[2 * i + 1]);
	return NULL;
}

static void appendKeys(char *buf, size_t size, const ssKeyTable *t)
{
	for (int i = 0; t && i < t->count; ++i) {
		size_t n = strlen(buf);
		snprintf(buf + n, size - n, "%s%s", n ? ", " : "", t->keys[i].name);
	}
}

/* The variant of t this mapping is (NULL when t has none), as docs/scenario.md states the
 * choice: a shape by its value; a requirement by its limit key, else by kind or name. */
static const ssKeyTable *variantOf(const ssKeyTable *t, ssYNode *map)
{
	if (t->select == SS_SELECT_BY_VALUE) {
		ssYNode *v = value(map, t->selectKey);
		return v && v->kind == SS_Y_SCALAR ? ssKeys_Variant(t, v->text) : NULL;
	}
	if (t->select == SS_SELECT_BY_LIMIT) {
		for (int i = 0; i < t->variantCount; ++i)
			for (int k = 0; k < t->variants[i]->count; ++k)
				if ((t->variants[i]->keys[k].flags & SS_KEY_REQUIRED) && value(map, t->variants[i]->keys[k].name))
					return t->variants[i];
		ssYNode *v = value(map, t->selectKey);
		if (!v) v = value(map, "name");
		return v && v->kind == SS_Y_SCALAR ? ssKeys_Variant(t, v->text) : NULL;
	}
	return NULL;
}

static void walkMap(ssYNode *map, const ssKeyTable *t, const char *where);

static void walkValue(ssYNode *v, const ssKeyDef *k, const char *where)
{
	v = ssYaml_Deref(v);
	if (!v) return;
	char here[200];
	snprintf(here, sizeof here, "%s.%s", where, k->name);
	switch (k->kind) {
	case SS_KEY_SECTION: walkMap(v, k->child, here); break;
	case SS_KEY_LIST:
		for (int i = 0; v->kind == SS_Y_SEQ && i < v->count; ++i) {
			ssYNode *it = ssYaml_Deref(v->items[i]);
			if (k->item == SS_KEY_SECTION) walkMap(it, k->child, here);
		}
		break;
	case SS_KEY_REAL:
		if (v->kind == SS_Y_MAP) walkMap(v, &ssKeys_Dispersion, here);
		break;
	case SS_KEY_PLUGINS:
		for (int i = 0; v->kind == SS_Y_SEQ && i < v->count; ++i) walkMap(v->items[i], &ssKeys_PluginUse, here);
		break;
	case SS_KEY_PLUGIN: walkMap(v, &ssKeys_Integrator, here); break;
	default: break;
	}
}

static void walkMap(ssYNode *map, const ssKeyTable *t, const char *where)
{
	map = ssYaml_Deref(map);
	if (!map || map->kind != SS_Y_MAP) {
		check(0, "the fixture has a mapping for this table", where);
		return;
	}
	const ssKeyTable *variant = variantOf(t, map);
	if (t->variantCount > 0) check(variant != NULL, "a variant is chosen", where);
	if (gMapCount < MAX_MAPS) {
		MapCase *c = &gMaps[gMapCount++];
		c->line = map->line;
		c->column = map->column;
		c->expected[0] = '\0';
		appendKeys(c->expected, sizeof c->expected, t);
		appendKeys(c->expected, sizeof c->expected, variant);
		c->open = t->open;
	}
	for (int i = 0; i < map->count; ++i) {
		const char *key = ssYaml_Deref(map->items[2 * i])->text;
		ssYNode *v = ssYaml_Deref(map->items[2 * i + 1]);
		const ssKeyTable *owner = NULL;
		const ssKeyDef *k = NULL;
		if ((k = ssKeys_Find(t, key)) != NULL)
			owner = t;
		else if (variant && (k = ssKeys_Find(variant, key)) != NULL)
			owner = variant;
		if (!k) {
			/* a plugin's parameter: its mappings are the value grammar's */
			if (!t->open) check(0, "the fixture's key is in the table", key);
			else if (!strcmp(key, "atol")) walkMap(v, &ssKeys_Atol, where);
			else if (v && v->kind == SS_Y_MAP && value(v, "file")) walkMap(v, &ssKeys_TableFile, where);
			else if (v && v->kind == SS_Y_MAP) walkMap(v, &ssKeys_Dispersion, where);
			continue;
		}
		Seen *s = seen(owner);
		if (s) s->used[k - owner->keys] = 1;
		walkValue(v, k, where);
	}
}

/* Every table reachable from the top, the value grammar's and the variants. */
static const ssKeyTable *gAll[MAX_TABLES];
static int gAllCount;

static void collect(const ssKeyTable *t)
{
	if (!t) return;
	for (int i = 0; i < gAllCount; ++i)
		if (gAll[i] == t) return;
	if (gAllCount == MAX_TABLES) return;
	gAll[gAllCount++] = t;
	for (int i = 0; i < t->count; ++i) collect(t->keys[i].child);
	for (int i = 0; i < t->variantCount; ++i) collect(t->variants[i]);
}

/* ---- the generated schema --------------------------------------------------------------- */

static ssYNode *gSchemaRoot;

static ssYNode *member(ssYNode *n, const char *key) { return value(n, key); }

/* Follows "$ref": "#/$defs/NAME". */
static ssYNode *resolve(ssYNode *n)
{
	ssYNode *r = member(n, "$ref");
	if (!r || r->kind != SS_Y_SCALAR || strncmp(r->text, "#/$defs/", 8) != 0) return n;
	return member(member(gSchemaRoot, "$defs"), r->text + 8);
}

static int gSchemaKeys;

static void walkSchema(ssYNode *o, const ssKeyTable *t, const char *where);

/* Every key of t is a property of the schema object o, with "[unit]" in its description
 * when it has a unit and its frame when it has one; sections and lists of mappings are
 * followed to their own tables. */
static void checkKeys(ssYNode *o, const ssKeyTable *t, const char *where)
{
	ssYNode *props = member(o, "properties");
	check(props != NULL, "the schema has the table's object", where);
	for (int i = 0; props && i < t->count; ++i) {
		const ssKeyDef *k = &t->keys[i];
		char here[200];
		snprintf(here, sizeof here, "%s.%s", where, k->name);
		ssYNode *p = member(props, k->name);
		check(p != NULL, "every key of the tables is in the schema", here);
		if (!p) continue;
		gSchemaKeys++;
		/* the selector of a variant is checked once, at the top of the variants */
		int selector = t->selectKey && !strcmp(k->name, t->selectKey) && !member(p, "description");
		ssYNode *desc = member(p, "description");
		check(selector || (desc && desc->kind == SS_Y_SCALAR), "every key has a description in the schema", here);
		char unit[80] = "";
		if (k->unit) snprintf(unit, sizeof unit, "[%s]", k->unit);
		else if (k->flags & SS_KEY_VALUE_UNIT) snprintf(unit, sizeof unit, "[the unit of the value]");
		if (unit[0] && desc) check(strstr(desc->text, unit) != NULL, "the description gives the key's unit", here);
		if (k->frame && desc) check(strstr(desc->text, k->frame) != NULL, "the description gives the key's frame", here);
		if (k->kind == SS_KEY_SECTION) walkSchema(p, k->child, here);
		if (k->kind == SS_KEY_LIST && k->item == SS_KEY_SECTION) walkSchema(member(p, "items"), k->child, here);
	}
}

/* A table with variants: branch v of allOf has the table's keys and those of variant v. */
static void walkSchema(ssYNode *o, const ssKeyTable *t, const char *where)
{
	o = resolve(o);
	if (t->variantCount == 0) {
		checkKeys(o, t, where);
		return;
	}
	ssYNode *all = member(o, "allOf");
	for (int v = 0; v < t->variantCount; ++v) {
		ssYNode *branch = all && all->kind == SS_Y_SEQ && v < all->count ? member(all->items[v], "then") : NULL;
		check(branch != NULL, "each variant has its branch", t->variants[v]->name);
		if (!branch) continue;
		checkKeys(branch, t, t->variants[v]->name);
		checkKeys(branch, t->variants[v], t->variants[v]->name);
	}
}

/* ---- parsing ------------------------------------------------------------------------------ */

static ssRegistry *gReg;

/* Parses text; returns the diagnostics printed (caller frees), *ok = no error. */
static char *parse(const char *text, const char *path, int *ok)
{
	ssDiag diag;
	ssDiag_Init(&diag);
	ssLoadOptions opt = ssDefaultLoadOptions();
	ssScenario *s = ssLoadScenarioText(text, strlen(text), path, gReg, &opt, &diag);
	*ok = s != NULL;
	ssScenario_Destroy(s);
	char *out = NULL;
	size_t size = 0;
	FILE *fp = open_memstream(&out, &size);
	if (fp) {
		ssDiag_Print(&diag, fp);
		fclose(fp);
	}
	ssDiag_Free(&diag);
	return out;
}

static size_t offsetOf(const char *text, int line, int column)
{
	size_t off = 0;
	for (int l = 1; l < line && text[off]; ++off)
		if (text[off] == '\n') ++l;
	return off + (size_t)(column - 1);
}

static void writeFile(const char *path, const char *text)
{
	FILE *fp = fopen(path, "w");
	if (fp) {
		fputs(text, fp);
		fclose(fp);
	}
}

int main(void)
{
	const char *dir = sst_mkdtemp("keys_");
	char path[600], file[700];
	snprintf(path, sizeof path, "%s/keys.yaml", dir);
	snprintf(file, sizeof file, "%s/profile.csv", dir);
	writeFile(file, "0,10\n1,20\n");
	snprintf(file, sizeof file, "%s/part.stl", dir);
	writeFile(file, "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
	                "endfacet\nendsolid t\n");
	gReg = ssCreateRegistry(0);
	ssRegistry_AddFolder(gReg, SS_PLUGIN_DIR);

	/* the tables themselves */
	collect(&ssKeys_Scenario);
	const ssKeyTable *grammar[] = {&ssKeys_Dispersion, &ssKeys_TableFile, &ssKeys_Atol, &ssKeys_PluginUse,
	                               &ssKeys_Integrator};
	for (size_t i = 0; i < sizeof grammar / sizeof grammar[0]; ++i) collect(grammar[i]);
	for (int i = 0; i < gAllCount; ++i) {
		const ssKeyTable *t = gAll[i];
		check(t->count < 64, "a table has fewer than 64 keys", t->name);
		for (int a = 0; a < t->count; ++a) {
			const ssKeyDef *k = &t->keys[a];
			check(k->doc && *k->doc, "every key has a description", k->name);
			/* a quantity (not a count: an INT is a number of things) */
			int number = k->kind == SS_KEY_REAL || k->kind == SS_KEY_VECTOR ||
			             (k->kind == SS_KEY_LIST && (k->item == SS_KEY_REAL || k->item == SS_KEY_VECTOR));
			check(!number || k->unit || (k->flags & SS_KEY_VALUE_UNIT), "every number has a unit", k->name);
			check(number || !k->unit, "only numbers have a unit", k->name);
			check(k->kind != SS_KEY_ENUM || ssKeys_ValueCount(k) > 0, "an enumeration has values", k->name);
			check((k->kind != SS_KEY_SECTION && !(k->kind == SS_KEY_LIST && k->item == SS_KEY_SECTION)) || k->child,
			      "a section has its table", k->name);
			for (int b = 0; b < a; ++b) check(strcmp(t->keys[b].name, k->name) != 0, "no key twice in a table", k->name);
		}
		if (t->variantCount > 0) {
			const ssKeyDef *sel = ssKeys_Find(t, t->selectKey);
			check(sel && ssKeys_ValueCount(sel) == t->variantCount, "the selector has one value per variant", t->name);
			for (int v = 0; sel && v < t->variantCount && v < ssKeys_ValueCount(sel); ++v)
				check(!strcmp(sel->values[v], t->variants[v]->selectValue), "the variants follow the selector's values",
				      t->variants[v]->name);
		}
	}

	/* coverage: the fixture uses every key, and parses cleanly */
	ssYDoc doc;
	ssDiag yd;
	ssDiag_Init(&yd);
	if (ssYaml_Parse(kFixture, strlen(kFixture), 0, path, &yd, &doc) != 0 || !doc.root) {
		ssDiag_Print(&yd, stdout);
		return 1;
	}
	walkMap(doc.root, &ssKeys_Scenario, "scenario");
	for (int i = 0; i < gAllCount; ++i) {
		const Seen *s = seen(gAll[i]);
		for (int k = 0; s && k < gAll[i]->count; ++k) {
			char what[200];
			snprintf(what, sizeof what, "%s.%s", gAll[i]->name, gAll[i]->keys[k].name);
			check(s->used[k], "the fixture uses every key of the tables", what);
		}
	}
	int ok;
	char *out = parse(kFixture, path, &ok);
	check(ok, "the fixture parses without an error", out);
	check(out && !strstr(out, "internal error"), "no internal error", out);
	free(out);
	printf("ok   %d tables, the fixture uses each of their keys and parses\n", gAllCount);

	/* an unknown key in each mapping: the valid keys listed are the table's */
	int cases = 0;
	for (int i = 0; i < gMapCount; ++i) {
		const MapCase *c = &gMaps[i];
		size_t at = offsetOf(kFixture, c->line, c->column);
		if (kFixture[at] != '{') {
			check(0, "a mapping of the fixture starts with '{'", NULL);
			continue;
		}
		size_t n = strlen(kFixture);
		char *text = malloc(n + 32);
		memcpy(text, kFixture, at + 1);
		strcpy(text + at + 1, "zzqx: 1, ");
		strcat(text, kFixture + at + 1);
		char *msg = parse(text, path, &ok);
		const char *unknown = msg ? strstr(msg, "unknown key 'zzqx'") : NULL;
		const char *list = unknown ? strstr(unknown, "valid keys: ") : NULL;
		char where[700]; /* the expected key list is up to 599 bytes */
		snprintf(where, sizeof where, "line %d column %d: %s", c->line, c->column, c->expected);
		check(!ok && list, "an unknown key is refused with the valid keys", where);
		if (list) {
			list += strlen("valid keys: ");
			size_t len = strcspn(list, "\n");
			size_t want = strlen(c->expected);
			int same = c->open ? len >= want && !strncmp(list, c->expected, want) && (len == want || list[want] == ',')
			                   : len == want && !strncmp(list, c->expected, want);
			check(same, "the valid keys listed are the table's", msg);
		}
		check(msg && !strstr(msg, "internal error"), "no internal error", msg);
		free(msg);
		free(text);
		cases++;
	}
	printf("ok   %d mappings: an unknown key lists exactly the table's keys\n", cases);
	ssYaml_Free(&doc);
	ssDiag_Free(&yd);

	/* the generated schema: every key, with its unit */
	char schemaPath[700], cmd[1600];
	snprintf(schemaPath, sizeof schemaPath, "%s/schema.json", dir);
	snprintf(cmd, sizeof cmd, "unset STAGESEP_PLUGIN_PATH; '%s' schema -o '%s'", SS_TOOL, schemaPath);
	check(system(cmd) == 0, "stagesep schema runs", cmd);
	FILE *sf = fopen(schemaPath, "rb");
	char *schemaText = NULL;
	size_t schemaSize = 0;
	if (sf) {
		fseek(sf, 0, SEEK_END);
		schemaSize = (size_t)ftell(sf);
		fseek(sf, 0, SEEK_SET);
		schemaText = calloc(schemaSize + 1, 1);
		if (schemaText && fread(schemaText, 1, schemaSize, sf) != schemaSize) schemaSize = 0;
		fclose(sf);
	}
	ssYDoc sdoc;
	memset(&sdoc, 0, sizeof sdoc);
	if (schemaText && ssYaml_Parse(schemaText, schemaSize, 1, schemaPath, &yd, &sdoc) == 0 && sdoc.root) {
		gSchemaRoot = sdoc.root;
		walkSchema(sdoc.root, &ssKeys_Scenario, "scenario");
		ssYNode *defs = member(sdoc.root, "$defs");
		walkSchema(member(defs, "dispersion"), &ssKeys_Dispersion, "dispersion");
		walkSchema(member(defs, "atol"), &ssKeys_Atol, "atol");
		ssYNode *table = member(member(defs, "table"), "anyOf");
		walkSchema(table && table->kind == SS_Y_SEQ && table->count == 2 ? table->items[1] : NULL, &ssKeys_TableFile,
		           "table");
		printf("ok   %d keys of the tables are in the generated schema with their units and frames\n", gSchemaKeys);
		ssYaml_Free(&sdoc);
	} else {
		check(0, "the generated schema reads as JSON", schemaPath);
	}
	free(schemaText);

	/* a scenario with a bad value in most sections: refused, each value named, and no key
	 * the parser skips after an error shows as an internal error (a tube's outer radius
	 * was left unread after a bad inner one) */
	static const char *const kBroken =
		"time: {end: -1 s, output_step: 0 s}\n"
		"integrator: {plugin: dopri5, atol: {position: -1 m, attitude: 0, rate: 1 m}}\n"
		"bodies:\n"
		"  - name: a\n"
		"    mass: -2 kg\n"
		"    inertia: {ix: 0, Iy: 1 kg m^2, Iz: 1 kg m^2, Ixy: 5 kg}\n"
		"    geometry:\n"
		"      - {shape: tube, inner_radius: -1 m, outer_radius: 0 m, length: 0 m}\n"
		"      - {shape: frustum, back_radius: -1 m, front_radius: 0 m}\n"
		"  - {name: b, mass: {nominal: 0 kg, tol: 1 kg}, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2}}\n"
		"coning: {min_spin_ratio: -1, min_spin_rate: -1 deg/s}\n"
		"requirements: [{name: t, max_tipoff_rate: -1 deg/s}, {name: c, max_coning: 5 m}]\n"
		"monte_carlo: {run_timeout: 0 s, envelope_step: -1 s}\n";
	out = parse(kBroken, path, &ok);
	check(!ok, "the broken scenario is refused", out);
	check(out && !strstr(out, "internal error"), "no internal error in a broken scenario", out);
	static const char *const kNamed[] = {"time.end: end = -1 s", "integrator.atol.position:", "bodies[0].mass: mass = -2 kg",
	                                     "bodies[0].inertia.ix: ix = 0", "geometry[0].outer_radius: outer_radius = 0 m",
	                                     "geometry[1].length: missing 'length'", "bodies[1].inertia.Iz: missing",
	                                     "coning.min_spin_ratio:", "requirements[0].max_tipoff_rate:",
	                                     "requirements[1].max_coning: unit 'm'", "monte_carlo.envelope_step:"};
	for (size_t i = 0; i < sizeof kNamed / sizeof kNamed[0]; ++i)
		check(out && strstr(out, kNamed[i]), "the broken scenario's message names the value", kNamed[i]);
	free(out);
	printf("ok   a broken scenario is refused value by value, with no internal error\n");

	/* the examples: no internal error */
	glob_t g;
	if (glob(SS_SOURCE_DIR "/examples/*.yaml", 0, NULL, &g) == 0) {
		for (size_t i = 0; i < g.gl_pathc; ++i) {
			ssDiag diag;
			ssDiag_Init(&diag);
			ssScenario *s = ssLoadScenario(g.gl_pathv[i], gReg, &diag);
			check(s != NULL, "an example parses", g.gl_pathv[i]);
			for (int k = 0; k < diag.count; ++k)
				check(!strstr(diag.items[k].message, "internal error"), "no internal error", diag.items[k].message);
			ssScenario_Destroy(s);
			ssDiag_Free(&diag);
		}
		printf("ok   %zu examples parse with no internal error\n", g.gl_pathc);
		check(g.gl_pathc > 0, "examples found", NULL);
		globfree(&g);
	} else {
		check(0, "examples found", NULL);
	}
	ssRegistry_Destroy(gReg);
	return sst_finish(failures);
}
