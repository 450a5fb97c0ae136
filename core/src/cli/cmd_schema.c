/*
 * stagesep schema [-o FILE] [SCENARIO] : the JSON Schema (draft 2020-12) of the scenario
 * format, built from the core keys (mirroring scenario/scenario.c, documented in
 * docs/scenario.md) and the parameter table of every plugin found: the installed ones,
 * STAGESEP_PLUGIN_PATH and, given a SCENARIO, its plugin_paths. A plugin use is checked by
 * the branch its `plugin` key selects (if {plugin: NAME} then {NAME's keys}), so an editor
 * reports "'stifness' is not allowed" for that plugin rather than "not valid under any of the
 * given schemas"; geometry parts likewise by `shape`. Enumerated values match in any case, as
 * the parser reads them (a pattern per value). Output is deterministic: plugins sorted by
 * name, no paths or versions. The committed copy is schemas/scenario.schema.json
 * (tests/scenario checks it).
 */
#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/commands.h"
#include "plugin/registry.h"
#include "scenario/scenario.h"
#include "util/diag.h"
#include "util/fsutil.h"
#include "util/json.h"

typedef struct S {
	ssJson *j;
} S;

__attribute__((format(printf, 3, 4))) static void fmt(char *buf, size_t size, const char *f, ...)
{
	va_list ap;
	va_start(ap, f);
	vsnprintf(buf, size, f, ap);
	va_end(ap);
}

static ssJsonNode *obj(S *s) { return ssJson_Object(s->j); }

static ssJsonNode *ref(S *s, const char *name, const char *description)
{
	ssJsonNode *o = obj(s);
	char r[128];
	fmt(r, sizeof r, "#/$defs/%s", name);
	ssJson_SetString(s->j, o, "$ref", r);
	if (description) ssJson_SetString(s->j, o, "description", description);
	return o;
}

static ssJsonNode *typed(S *s, const char *type, const char *description)
{
	ssJsonNode *o = obj(s);
	ssJson_SetString(s->j, o, "type", type);
	if (description) ssJson_SetString(s->j, o, "description", description);
	return o;
}

/* "^(?:[nN][oO][nN][eE]|...)$": the values in any case (JSON Schema regexes have no (?i)) */
static void anyCasePattern(char *buf, size_t size, const char *const *values, int n)
{
	size_t u = 0;
	u += (size_t)snprintf(buf + u, size - u, "^(?:");
	for (int i = 0; i < n && u < size; ++i) {
		if (i && u < size) u += (size_t)snprintf(buf + u, size - u, "|");
		for (const char *c = values[i]; *c && u < size; ++c) {
			if (isalpha((unsigned char)*c))
				u += (size_t)snprintf(buf + u, size - u, "[%c%c]", tolower((unsigned char)*c), toupper((unsigned char)*c));
			else
				u += (size_t)snprintf(buf + u, size - u, "%c", *c);
		}
	}
	if (u < size) snprintf(buf + u, size - u, ")$");
}

/* One of the values, in any case; `examples` lists the canonical spellings for completion. */
static ssJsonNode *strEnum(S *s, const char *const *values, int n, const char *description)
{
	ssJsonNode *o = typed(s, "string", description);
	char pat[600];
	anyCasePattern(pat, sizeof pat, values, n);
	ssJson_SetString(s->j, o, "pattern", pat);
	ssJsonNode *e = ssJson_Array(s->j);
	for (int i = 0; i < n; ++i) ssJson_PushString(s->j, e, values[i]);
	ssJson_Set(s->j, o, "examples", e);
	return o;
}

/* {"if": {"properties": {key: cond}, "required": [key]?}, "then": then} */
static ssJsonNode *ifThen(S *s, const char *key, ssJsonNode *cond, int keyRequired, ssJsonNode *then)
{
	ssJsonNode *o = obj(s), *iff = obj(s), *props = obj(s);
	ssJson_Set(s->j, props, key, cond);
	ssJson_Set(s->j, iff, "properties", props);
	if (keyRequired) {
		ssJsonNode *r = ssJson_Array(s->j);
		ssJson_PushString(s->j, r, key);
		ssJson_Set(s->j, iff, "required", r);
	}
	ssJson_Set(s->j, o, "if", iff);
	ssJson_Set(s->j, o, "then", then);
	return o;
}

static ssJsonNode *arrayOf(S *s, ssJsonNode *items, int minItems, int maxItems, const char *description)
{
	ssJsonNode *o = typed(s, "array", description);
	ssJson_Set(s->j, o, "items", items);
	if (minItems >= 0) ssJson_SetInt(s->j, o, "minItems", minItems);
	if (maxItems >= 0) ssJson_SetInt(s->j, o, "maxItems", maxItems);
	return o;
}

static ssJsonNode *anyOf2(S *s, ssJsonNode *a, ssJsonNode *b, const char *description)
{
	ssJsonNode *o = obj(s);
	if (description) ssJson_SetString(s->j, o, "description", description);
	ssJsonNode *arr = ssJson_Array(s->j);
	ssJson_Push(s->j, arr, a);
	ssJson_Push(s->j, arr, b);
	ssJson_Set(s->j, o, "anyOf", arr);
	return o;
}

/* An object with properties (filled by the caller), required list and no other keys. */
static ssJsonNode *object(S *s, const char *description, ssJsonNode **props, const char *const *required, int nreq)
{
	ssJsonNode *o = typed(s, "object", description);
	*props = obj(s);
	ssJson_Set(s->j, o, "properties", *props);
	if (nreq > 0) {
		ssJsonNode *r = ssJson_Array(s->j);
		for (int i = 0; i < nreq; ++i) ssJson_PushString(s->j, r, required[i]);
		ssJson_Set(s->j, o, "required", r);
	}
	ssJson_SetBool(s->j, o, "additionalProperties", 0);
	return o;
}

static const char *unitText(const char *u) { return (u && *u) ? u : "1"; }

/* Bounds only mean something for numbers (a BODY, STRING, BOOL or TABLE parameter's
 * min/max fields are unused, often 0 and 0). */
static void boundsText(char *buf, size_t size, const ssParamDef *d)
{
	const char *u = unitText(d->unit);
	buf[0] = '\0';
	if (d->type != SS_PARAM_REAL && d->type != SS_PARAM_INT && d->type != SS_PARAM_VECTOR3) return;
	if (!strcmp(u, "1")) u = "";
	if (isfinite(d->minValue) && isfinite(d->maxValue))
		fmt(buf, size, "; bounds [%g, %g]%s%s", d->minValue, d->maxValue, *u ? " " : "", u);
	else if (isfinite(d->minValue))
		fmt(buf, size, "; >= %g%s%s", d->minValue, *u ? " " : "", u);
	else if (isfinite(d->maxValue))
		fmt(buf, size, "; <= %g%s%s", d->maxValue, *u ? " " : "", u);
	else
		buf[0] = '\0';
}

static ssJsonNode *paramSchema(S *s, const ssParamDef *d)
{
	char desc[1200], b[160], def[160];
	int perCopy = (d->flags & (SS_PARAM_PER_COPY | SS_PARAM_AZIMUTH)) != 0;
	boundsText(b, sizeof b, d);
	def[0] = '\0';
	if (d->flags & SS_PARAM_REQUIRED)
		fmt(def, sizeof def, "; required");
	else if (d->defaultDoc) /* the true default where defaultValue cannot say it (plugins --describe) */
		fmt(def, sizeof def, "; default %s", d->defaultDoc);
	else if ((d->type == SS_PARAM_STRING || d->type == SS_PARAM_BODY) && d->defaultText)
		fmt(def, sizeof def, "; default %s", d->defaultText);
	else if (d->type == SS_PARAM_REAL || d->type == SS_PARAM_INT || d->type == SS_PARAM_VECTOR3)
		fmt(def, sizeof def, "; default %g", d->defaultValue);
	else if (d->type == SS_PARAM_BOOL)
		fmt(def, sizeof def, "; default %s", d->defaultValue != 0 ? "true" : "false");
	const char *extra = (d->flags & SS_PARAM_AZIMUTH)
	                        ? "; azimuth: a value is the first copy's, the others follow at 360/count deg, or a list gives one per copy"
	                    : perCopy ? "; per copy: one value for all copies or a list with one per copy"
	                              : "";
	const char *nodisp = (d->flags & SS_PARAM_NO_DISPERSION) && (d->type == SS_PARAM_REAL || d->type == SS_PARAM_VECTOR3)
	                         ? "; not dispersible"
	                         : "";
	int unitful = d->type == SS_PARAM_REAL || d->type == SS_PARAM_VECTOR3 || d->type == SS_PARAM_TABLE;
	/* the doc is a sentence: drop its final period before the "; ..." notes */
	char doc[800];
	fmt(doc, sizeof doc, "%s", d->doc ? d->doc : d->name);
	size_t dl = strlen(doc);
	while (dl > 0 && (doc[dl - 1] == '.' || doc[dl - 1] == ' ')) doc[--dl] = '\0';
	fmt(desc, sizeof desc, "%s%s%s%s%s%s%s%s", doc, unitful ? " [" : "", unitful ? unitText(d->unit) : "",
	    unitful ? "]" : "", def, b, extra, nodisp);

	ssJsonNode *one = NULL;
	switch (d->type) {
	case SS_PARAM_REAL:
		one = ref(s, (d->flags & SS_PARAM_NO_DISPERSION) ? "quantity" : "real", NULL);
		break;
	case SS_PARAM_INT:
		one = typed(s, "integer", NULL);
		if (isfinite(d->minValue)) ssJson_SetNumber(s->j, one, "minimum", d->minValue);
		if (isfinite(d->maxValue)) ssJson_SetNumber(s->j, one, "maximum", d->maxValue);
		break;
	case SS_PARAM_BOOL: one = typed(s, "boolean", NULL); break;
	case SS_PARAM_STRING: one = typed(s, "string", NULL); break;
	case SS_PARAM_BODY: one = ref(s, "body_name", NULL); break;
	case SS_PARAM_TABLE: one = ref(s, "table", NULL); break;
	case SS_PARAM_VECTOR3:
		one = ref(s, (d->flags & SS_PARAM_NO_DISPERSION) ? "vector3" : "vector3_dispersible", NULL);
		break;
	default: one = obj(s); break;
	}
	ssJsonNode *out;
	if (perCopy && d->type != SS_PARAM_STRING && d->type != SS_PARAM_TABLE) {
		/* the per-copy list: same element schema (a second copy of it) */
		ssJsonNode *elem;
		switch (d->type) {
		case SS_PARAM_REAL: elem = ref(s, (d->flags & SS_PARAM_NO_DISPERSION) ? "quantity" : "real", NULL); break;
		case SS_PARAM_INT: elem = typed(s, "integer", NULL); break;
		case SS_PARAM_BOOL: elem = typed(s, "boolean", NULL); break;
		case SS_PARAM_BODY: elem = ref(s, "body_name", NULL); break;
		default: elem = ref(s, (d->flags & SS_PARAM_NO_DISPERSION) ? "vector3" : "vector3_dispersible", NULL); break;
		}
		out = anyOf2(s, one, arrayOf(s, elem, 1, -1, NULL), desc);
	} else {
		out = one;
		ssJson_SetString(s->j, out, "description", desc);
	}
	return out;
}

/* integrator.atol: one number, or one per kind of state (docs/scenario.md). */
static ssJsonNode *atolSchema(S *s, const char *description)
{
	ssJsonNode *props;
	ssJsonNode *m = object(s, "absolute tolerance per kind of state, each > 0", &props, NULL, 0);
	ssJson_SetInt(s->j, m, "minProperties", 1);
	ssJson_Set(s->j, props, "position", ref(s, "quantity", "CG position of every body [m]"));
	ssJson_Set(s->j, props, "attitude", ref(s, "quantity", "quaternion components [1]"));
	ssJson_Set(s->j, props, "velocity", ref(s, "quantity", "CG velocity (body axes) [m/s]"));
	ssJson_Set(s->j, props, "rate", ref(s, "quantity", "body rate [rad/s]"));
	ssJson_Set(s->j, props, "other", ref(s, "quantity", "the plugins' own states, and the default of every kind left out (default: the integrator's atol default)"));
	return anyOf2(s, ref(s, "quantity", NULL), m, description);
}

static ssJsonNode *pluginBranch(S *s, const ssPluginDescriptor *d, int pluginOptional)
{
	const char *req[130];
	int nreq = 0;
	if (!pluginOptional) req[nreq++] = "plugin";
	for (int i = 0; i < d->paramCount && nreq < 128; ++i)
		if (d->params[i].flags & SS_PARAM_REQUIRED) req[nreq++] = d->params[i].name;
	ssJsonNode *props;
	char title[200];
	fmt(title, sizeof title, "%s", d->summary ? d->summary : d->name);
	ssJsonNode *o = object(s, title, &props, req, nreq);
	ssJson_SetString(s->j, o, "title", d->name);
	ssJsonNode *pc = obj(s);
	ssJson_SetString(s->j, pc, "const", d->name);
	ssJson_SetString(s->j, pc, "description", pluginOptional ? "plugin name (the default integrator)" : "plugin name");
	ssJson_Set(s->j, props, "plugin", pc);
	if (d->kind != SS_PLUGIN_INTEGRATOR) {
		ssJson_Set(s->j, props, "name",
		           typed(s, "string", "instance name, unique in the scenario (default: the plugin name, then _2, _3 ...)"));
		if (d->maxCopies > 1) {
			ssJsonNode *c = typed(s, "integer", "copies replicated around the body x axis");
			ssJson_SetInt(s->j, c, "minimum", 1);
			ssJson_SetInt(s->j, c, "maximum", d->maxCopies);
			ssJson_SetInt(s->j, c, "default", 1);
			ssJson_Set(s->j, props, "count", c);
		}
	}
	for (int i = 0; i < d->paramCount; ++i) {
		const ssParamDef *q = &d->params[i];
		ssJsonNode *ps;
		if (d->kind == SS_PLUGIN_INTEGRATOR && !strcmp(q->name, "atol") && q->type == SS_PARAM_REAL) {
			char desc[400];
			fmt(desc, sizeof desc, "absolute tolerance: one number for every state component (default %g), or one per "
			    "kind of state {position, attitude, velocity, rate, other}", q->defaultValue);
			ps = atolSchema(s, desc);
		} else {
			ps = paramSchema(s, q);
		}
		ssJson_Set(s->j, props, q->name, ps);
	}
	return o;
}

static int cmpPlugin(const void *a, const void *b)
{
	const ssLoadedPlugin *x = *(const ssLoadedPlugin *const *)a, *y = *(const ssLoadedPlugin *const *)b;
	return strcmp(x->desc->name, y->desc->name);
}

/* The `plugin` key: one of the names of this kind (exact: plugin names are names). */
static ssJsonNode *pluginNameSchema(S *s, const ssLoadedPlugin **plugins, int n, ssPluginKind kind, const char *description)
{
	ssJsonNode *o = typed(s, "string", description);
	ssJsonNode *e = ssJson_Array(s->j);
	for (int i = 0; i < n; ++i)
		if (plugins[i]->desc->kind == kind) ssJson_PushString(s->j, e, plugins[i]->desc->name);
	ssJson_Set(s->j, o, "enum", e);
	return o;
}

/* A plugin use: an object whose `plugin` names one of the kind's plugins, and, selected by
 * that name, the plugin's own keys (allOf of if/then: only the matching branch applies, so
 * its errors are the ones reported). */
static ssJsonNode *pluginUse(S *s, const ssLoadedPlugin **plugins, int n, ssPluginKind kind, const char *defaultName,
                             const char *description)
{
	ssJsonNode *item = typed(s, "object", description);
	ssJsonNode *props = obj(s);
	ssJson_Set(s->j, props, "plugin",
	           pluginNameSchema(s, plugins, n, kind, defaultName ? "plugin name (default: dopri5)" : "plugin name"));
	ssJson_Set(s->j, item, "properties", props);
	if (!defaultName) {
		ssJsonNode *r = ssJson_Array(s->j);
		ssJson_PushString(s->j, r, "plugin");
		ssJson_Set(s->j, item, "required", r);
	}
	ssJsonNode *all = ssJson_Array(s->j);
	int any = 0;
	for (int i = 0; i < n; ++i) {
		const ssPluginDescriptor *d = plugins[i]->desc;
		if (d->kind != kind) continue;
		int isDefault = defaultName && !strcmp(d->name, defaultName);
		ssJsonNode *c = obj(s);
		ssJson_SetString(s->j, c, "const", d->name);
		/* the default plugin's branch also applies when `plugin` is left out */
		ssJson_Push(s->j, all, ifThen(s, "plugin", c, !isDefault, pluginBranch(s, d, isDefault)));
		any = 1;
	}
	if (any)
		ssJson_Set(s->j, item, "allOf", all);
	else
		ssJson_SetString(s->j, item, "$comment", "no plugin of this kind is installed");
	return item;
}

static ssJsonNode *pluginList(S *s, const ssLoadedPlugin **plugins, int n, ssPluginKind kind, const char *description)
{
	return arrayOf(s, pluginUse(s, plugins, n, kind, NULL, "a plugin use {plugin: NAME, name, count, ...parameters}"), -1,
	               -1, description);
}

static ssJsonNode *integratorSchema(S *s, const ssLoadedPlugin **plugins, int n)
{
	return pluginUse(s, plugins, n, SS_PLUGIN_INTEGRATOR, "dopri5",
	                 "the ODE integrator plugin and its settings (default: dopri5 with its defaults)");
}


static void defs(S *s, ssJsonNode *d)
{
	ssJson *j = s->j;
	/* a number: plain (SI) or "value unit" */
	ssJsonNode *num = typed(s, "string", "a number followed by a UDUNITS-2 unit, e.g. \"10 ms\", \"0.5 degree\", \"2 kg m^2\"");
	ssJson_SetString(j, num, "pattern", "^\\s*[-+]?(\\d+\\.?\\d*|\\.\\d+)([eE][-+]?\\d+)?(\\s*\\S.*)?$");
	ssJson_Set(j, d, "quantity", anyOf2(s, typed(s, "number", "a plain number, in SI units"), num,
	                                    "a number in SI units, or a string \"value unit\" converted to SI"));

	ssJsonNode *props;
	static const char *const dreq[] = {"nominal"};
	ssJsonNode *disp = object(s, "a dispersed value for Monte Carlo", &props, dreq, 1);
	ssJson_Set(j, props, "nominal", ref(s, "quantity", "nominal value (the value of a single run)"));
	ssJson_Set(j, props, "tol", anyOf2(s, ref(s, "quantity", NULL),
	                                   typed(s, "string", "percent of the nominal, \"5 %\""),
	                                   "tolerance: absolute (unit of the value) or \"5 %\" of the nominal; at `sigma` sigma for normal, half width for uniform"));
	ssJsonNode *sig = typed(s, "number", "sigma level of the tolerance (default 3)");
	ssJson_SetNumber(j, sig, "exclusiveMinimum", 0);
	ssJson_SetNumber(j, sig, "default", 3);
	ssJson_Set(j, props, "sigma", sig);
	static const char *const dists[] = {"normal", "uniform", "truncnormal", "fixed"};
	ssJson_Set(j, props, "dist", strEnum(s, dists, 4, "distribution (default normal)"));
	ssJson_Set(j, props, "lo", ref(s, "quantity", "lower truncation bound (truncnormal; default the parameter's bound)"));
	ssJson_Set(j, props, "hi", ref(s, "quantity", "upper truncation bound (truncnormal; default the parameter's bound)"));
	ssJson_Set(j, props, "shared", typed(s, "boolean", "all copies of a replicated mechanism share one draw (default false)"));
	ssJson_Set(j, props, "group", typed(s, "string", "correlation group name"));
	ssJsonNode *rho = typed(s, "number", "correlation with the group's common factor (default 1 with a group)");
	ssJson_SetNumber(j, rho, "minimum", -1);
	ssJson_SetNumber(j, rho, "maximum", 1);
	ssJson_Set(j, props, "rho", rho);
	ssJson_Set(j, d, "dispersion", disp);

	ssJson_Set(j, d, "real", anyOf2(s, ref(s, "quantity", NULL), ref(s, "dispersion", NULL),
	                                "a number (SI or \"value unit\") or a dispersion {nominal, tol, ...}"));
	ssJson_Set(j, d, "vector3", arrayOf(s, ref(s, "quantity", NULL), 3, 3, "three numbers [x, y, z]"));
	ssJson_Set(j, d, "vector3_dispersible",
	           arrayOf(s, ref(s, "real", NULL), 3, 3, "three numbers [x, y, z], each may be a dispersion"));
	ssJsonNode *bn = typed(s, "string", "the name of a body of this scenario");
	ssJson_SetString(j, bn, "pattern", "^[A-Za-z0-9_-]+$");
	ssJson_Set(j, d, "body_name", bn);

	static const char *const freq[] = {"file"};
	ssJsonNode *fprops;
	ssJsonNode *tfile = object(s, "a CSV file relative to the scenario's folder; an optional header row may give units as name[unit]",
	                           &fprops, freq, 1);
	ssJson_Set(j, fprops, "file", typed(s, "string", NULL));
	ssJson_Set(j, d, "table",
	           anyOf2(s, arrayOf(s, arrayOf(s, ref(s, "quantity", NULL), 1, -1, NULL), 1, -1, "rows of numbers"), tfile,
	                  "a table: inline rows or {file: x.csv}"));

	/* geometry parts */
	ssJsonNode *shapes = ssJson_Array(j);
	struct Shape {
		const char *name, *doc;
		const char *keys[4];
		const char *kdoc[4];
	} sh[] = {
		{"sphere", "sphere", {"radius"}, {"radius [m]"}},
		{"box", "box centred on the part origin", {"size"}, {"full lengths along part x, y, z [m]"}},
		{"capsule", "capsule along part x", {"radius", "length"}, {"radius [m]", "length of the axis segment [m]"}},
		{"cylinder", "solid cylinder along part x", {"radius", "length"}, {"radius [m]", "length along x [m]"}},
		{"cone", "cone along part x, base at x = -length/2", {"radius", "length", "apex"},
		 {"base radius [m]", "length [m]", "apex at front (+x, default) or back (-x)"}},
		{"frustum", "truncated cone along part x", {"back_radius", "front_radius", "length"},
		 {"radius at x = -length/2 [m]", "radius at x = +length/2 [m]", "length [m]"}},
		{"tube", "hollow cylinder along part x", {"inner_radius", "outer_radius", "length"},
		 {"inner radius [m]", "outer radius [m]", "length [m]"}},
		{"hull", "convex hull of points", {"points"}, {"at least 4 points [x, y, z] in the part frame [m]"}},
		{"mesh", "triangle mesh", {"file"}, {"STL file, relative to the scenario's folder"}},
	};
	for (size_t k = 0; k < sizeof sh / sizeof sh[0]; ++k) {
		const char *req[6] = {"shape"};
		int nreq = 1;
		for (int q = 0; q < 4 && sh[k].keys[q]; ++q)
			if (strcmp(sh[k].keys[q], "apex") != 0) req[nreq++] = sh[k].keys[q];
		ssJsonNode *pp;
		ssJsonNode *part = object(s, sh[k].doc, &pp, req, nreq);
		ssJson_Set(j, pp, "shape", obj(s)); /* checked by the selector below */
		ssJson_Set(j, pp, "name", typed(s, "string", "part name (default <shape>_<index>)"));
		ssJson_Set(j, pp, "position", ref(s, "vector3", "part origin in the body frame [m]"));
		ssJson_Set(j, pp, "euler", ref(s, "vector3", "part orientation in the body frame, 3-2-1 Euler angles (roll, pitch, yaw) [rad]"));
		for (int q = 0; q < 4 && sh[k].keys[q]; ++q) {
			const char *key = sh[k].keys[q];
			ssJsonNode *v;
			if (!strcmp(key, "size"))
				v = ref(s, "vector3", sh[k].kdoc[q]);
			else if (!strcmp(key, "points"))
				v = arrayOf(s, ref(s, "vector3", NULL), 4, -1, sh[k].kdoc[q]);
			else if (!strcmp(key, "file"))
				v = typed(s, "string", sh[k].kdoc[q]);
			else if (!strcmp(key, "apex")) {
				static const char *const ap[] = {"front", "back"};
				v = strEnum(s, ap, 2, sh[k].kdoc[q]);
			} else
				v = ref(s, "quantity", sh[k].kdoc[q]);
			ssJson_Set(j, pp, key, v);
		}
		char pat[200];
		const char *one[1] = {sh[k].name};
		anyCasePattern(pat, sizeof pat, one, 1);
		ssJsonNode *cond = obj(s);
		ssJson_SetString(j, cond, "pattern", pat);
		ssJson_Push(j, shapes, ifThen(s, "shape", cond, 1, part));
	}
	/* the shape selects its part's keys (if/then), so an editor reports the wrong key of that
	 * shape instead of "not valid under any of the given schemas" */
	ssJsonNode *partSel = typed(s, "object", "a geometry primitive in the body frame");
	ssJsonNode *selProps = obj(s);
	static const char *const shapeNames[] = {"sphere", "box", "capsule", "cylinder", "cone", "frustum", "tube", "hull", "mesh"};
	ssJson_Set(j, selProps, "shape", strEnum(s, shapeNames, 9, "the primitive (any case)"));
	ssJson_Set(j, partSel, "properties", selProps);
	ssJsonNode *shapeReq = ssJson_Array(j);
	ssJson_PushString(j, shapeReq, "shape");
	ssJson_Set(j, partSel, "required", shapeReq);
	ssJson_Set(j, partSel, "allOf", shapes);
	ssJson_Set(j, d, "part", partSel);

	/* body */
	static const char *const breq[] = {"name", "mass", "inertia"};
	ssJsonNode *bp;
	ssJsonNode *body = object(s, "a rigid body (stage)", &bp, breq, 3);
	ssJson_Set(j, bp, "name", ref(s, "body_name", "body name, unique"));
	ssJson_Set(j, bp, "mass", ref(s, "real", "mass [kg]; > 0"));
	static const char *const ireq[] = {"Ix", "Iy", "Iz"};
	ssJsonNode *ip;
	ssJsonNode *inertia = object(s, "inertia about the CG in body axes [kg m^2]; products Ixy = +sum(m x y) (NESC convention)",
	                             &ip, ireq, 3);
	static const char *const ik[] = {"Ix", "Iy", "Iz", "Ixy", "Ixz", "Iyz"};
	for (int k = 0; k < 6; ++k) {
		char t[96];
		fmt(t, sizeof t, "%s [kg m^2]%s", ik[k], k < 3 ? "; > 0" : "; default 0");
		ssJson_Set(j, ip, ik[k], ref(s, "real", t));
	}
	ssJson_Set(j, bp, "inertia", inertia);
	ssJsonNode *inp;
	ssJsonNode *initial = object(s, "initial state (default all zero); one of velocity, velocity_E, velocity_B", &inp, NULL, 0);
	ssJson_Set(j, inp, "position", ref(s, "vector3_dispersible", "CG position in the inertial frame E [m]"));
	ssJson_Set(j, inp, "velocity", ref(s, "vector3_dispersible", "CG velocity in the inertial frame E [m/s] (docs/frames.md)"));
	ssJson_Set(j, inp, "velocity_E", ref(s, "vector3_dispersible", "CG velocity in the inertial frame E [m/s], the same as velocity"));
	ssJson_Set(j, inp, "velocity_B", ref(s, "vector3_dispersible", "CG velocity (u, v, w) in the body axes at t = 0 [m/s]"));
	{ /* one of velocity, velocity_E, velocity_B */
		static const char *const vk[3][2] = {{"velocity", "velocity_E"}, {"velocity", "velocity_B"}, {"velocity_E", "velocity_B"}};
		ssJsonNode *pairs = ssJson_Array(j), *no = obj(s);
		for (int k = 0; k < 3; ++k) {
			ssJsonNode *r = obj(s), *ra = ssJson_Array(j);
			ssJson_PushString(j, ra, vk[k][0]);
			ssJson_PushString(j, ra, vk[k][1]);
			ssJson_Set(j, r, "required", ra);
			ssJson_Push(j, pairs, r);
		}
		ssJson_Set(j, no, "anyOf", pairs);
		ssJson_Set(j, initial, "not", no);
	}
	ssJson_Set(j, inp, "euler", ref(s, "vector3_dispersible", "attitude, 3-2-1 Euler angles (roll phi, pitch theta, yaw psi) [rad]"));
	ssJson_Set(j, inp, "rate", ref(s, "vector3_dispersible", "body rate (p, q, r) in the body frame [rad/s]"));
	ssJson_Set(j, bp, "initial", initial);
	ssJson_Set(j, bp, "geometry", arrayOf(s, ref(s, "part", NULL), -1, -1, "geometry parts for clearance and contact"));
	ssJson_Set(j, bp, "separation_plane",
	           ref(s, "quantity", "station of the separation plane along the body x axis from the CG [m] (rel.gap)"));
	ssJson_Set(j, d, "body", body);
}

static ssJsonNode *requirementsSchema(S *s)
{
	ssJson *j = s->j;
	struct R {
		const char *name, *doc, *limit, *ldoc;
		int body, at;
	} rs[] = {
		{"clearance", "minimum clearance between the stages", "min_clearance", "[m]", 0, 0},
		{"tipoff", "maximum tip-off rate", "max_tipoff_rate", "[rad/s]", 1, 0},
		{"coning", "maximum coning angle", "max_coning", "[rad]", 1, 0},
		{"distance", "minimum separation distance at a time", "min_distance", "[m]", 0, 1},
		{"no_contact", "no contact at all", NULL, NULL, 0, 0},
	};
	enum { NR = sizeof rs / sizeof rs[0] };
	/* The limit key selects the kind's keys (if/then, as the plugins' `plugin` key does), so
	 * an editor names the wrong key of that kind ("'body' was unexpected", a second limit key)
	 * instead of "not valid under any of the given schemas". An item with no limit key is
	 * the no_contact kind, stated by `kind:` or by its name. */
	ssJsonNode *item = typed(s, "object", "a pass criterion: a free name and one limit key (min_clearance, "
	                                      "max_tipoff_rate, max_coning, min_distance), or kind: no_contact");
	ssJsonNode *nreq = ssJson_Array(j);
	ssJson_PushString(j, nreq, "name");
	ssJson_Set(j, item, "required", nreq);
	ssJsonNode *sel = ssJson_Array(j), *anyLimit = ssJson_Array(j);
	for (int k = 0; k < NR; ++k) {
		/* the name is free; the kind comes from the limit key (or `kind:`, or a name that is
		 * a kind: docs/scenario.md) */
		const char *req[2] = {"name", rs[k].limit};
		ssJsonNode *pp;
		ssJsonNode *o = object(s, rs[k].doc, &pp, req, rs[k].limit ? 2 : 1);
		ssJsonNode *nm = obj(s);
		ssJson_SetString(j, nm, "type", "string");
		ssJson_SetString(j, nm, "description", "the requirement's name (labels its verdict)");
		ssJson_Set(j, pp, "name", nm);
		char kindPat[200];
		const char *one[1] = {rs[k].name};
		anyCasePattern(kindPat, sizeof kindPat, one, 1);
		ssJsonNode *c = typed(s, "string", "the requirement's kind (any case)");
		ssJson_SetString(j, c, "pattern", kindPat);
		ssJson_Set(j, pp, "kind", c);
		if (rs[k].limit) ssJson_Set(j, pp, rs[k].limit, ref(s, "quantity", rs[k].ldoc));
		if (rs[k].body) ssJson_Set(j, pp, "body", ref(s, "body_name", "body checked (default: every body)"));
		if (k == 0) /* min_clearance of one body pair (issue 15) */
			ssJson_Set(j, pp, "pair",
			           arrayOf(s, ref(s, "body_name", NULL), 2, 2,
			                   "the body pair whose own clearance is checked (default: the least over every pair)"));
		if (rs[k].at) ssJson_Set(j, pp, "at", ref(s, "quantity", "time of the check [s] (default time.end)"));
		if (rs[k].limit) {
			ssJson_Push(j, sel, ifThen(s, rs[k].limit, obj(s), 1, o));
			ssJsonNode *r = obj(s), *ra = ssJson_Array(j);
			ssJson_PushString(j, ra, rs[k].limit);
			ssJson_Set(j, r, "required", ra);
			ssJson_Push(j, anyLimit, r);
		} else {
			/* no limit key: the kind must be stated, by `kind:` or the name */
			ssJsonNode *any = ssJson_Array(j), *byKind = obj(s), *byName = obj(s), *props = obj(s), *nc = obj(s);
			ssJsonNode *rk = ssJson_Array(j);
			ssJson_PushString(j, rk, "kind");
			ssJson_Set(j, byKind, "required", rk);
			ssJson_SetString(j, nc, "pattern", kindPat);
			ssJson_Set(j, props, "name", nc);
			ssJson_Set(j, byName, "properties", props);
			ssJson_Push(j, any, byKind);
			ssJson_Push(j, any, byName);
			ssJson_Set(j, o, "anyOf", any);
			ssJsonNode *branch = obj(s), *iff = obj(s), *none = obj(s);
			ssJson_Set(j, none, "anyOf", anyLimit);
			ssJson_Set(j, iff, "not", none);
			ssJson_Set(j, branch, "if", iff);
			ssJson_Set(j, branch, "then", o);
			ssJson_Push(j, sel, branch);
		}
	}
	ssJson_Set(j, item, "allOf", sel);
	return arrayOf(s, item, -1, -1, "pass criteria of a run");
}

/* Builds the schema; returns the document (caller destroys). */
static ssJson *buildSchema(ssRegistry *reg)
{
	S st = {ssJson_Create()};
	S *s = &st;
	if (!s->j) return NULL;
	ssJson *j = s->j;
	int n = ssRegistry_Count(reg);
	const ssLoadedPlugin **plugins = calloc((size_t)(n ? n : 1), sizeof *plugins);
	int m = 0;
	for (int i = 0; i < n; ++i) {
		const ssLoadedPlugin *p = ssRegistry_At(reg, i);
		if (p && p->desc && p->desc->name) plugins[m++] = p;
	}
	qsort(plugins, (size_t)m, sizeof *plugins, cmpPlugin);

	static const char *const rootReq[] = {"time", "bodies"};
	ssJsonNode *props;
	ssJsonNode *root = object(s, "a stagesep scenario (docs/scenario.md); numbers are SI or \"value unit\" strings", &props,
	                          rootReq, 2);
	ssJson_SetString(j, root, "$schema", "https://json-schema.org/draft/2020-12/schema");
	ssJson_SetString(j, root, "title", "stagesep scenario");

	ssJson_Set(j, props, "name", typed(s, "string", "scenario name (default: the file name without extension)"));
	ssJson_Set(j, props, "description", typed(s, "string", "free text"));
	ssJson_Set(j, props, "plugin_paths",
	           anyOf2(s, arrayOf(s, typed(s, "string", NULL), -1, -1, NULL), typed(s, "string", NULL),
	                  "extra plugin folders, relative to the scenario's folder, searched first"));
	static const char *const treq[] = {"end"};
	ssJsonNode *tp;
	ssJsonNode *time = object(s, "simulated time", &tp, treq, 1);
	ssJson_Set(j, tp, "end", ref(s, "quantity", "end of the run [s]; > 0"));
	ssJson_Set(j, tp, "output_step", ref(s, "quantity", "history sampling step [s]; default 1 ms"));
	ssJson_Set(j, tp, "output_times", arrayOf(s, ref(s, "quantity", NULL), -1, -1, "extra history rows at these times [s], in [0, end]"));
	static const char *const wreq[] = {"from", "to", "step"};
	ssJsonNode *wp;
	ssJsonNode *win = object(s, "dense history rows from + k step up to to", &wp, wreq, 3);
	ssJson_Set(j, wp, "from", ref(s, "quantity", "start [s], in [0, end]"));
	ssJson_Set(j, wp, "to", ref(s, "quantity", "end [s], in (from, end]"));
	ssJson_Set(j, wp, "step", ref(s, "quantity", "spacing [s], > 0"));
	ssJson_Set(j, tp, "output_windows", arrayOf(s, win, -1, -1, "windows of dense history output (a short pulse)"));
	ssJson_Set(j, tp, "max_steps",
	           typed(s, "integer", "integrator steps before a run fails as hopeless (a stiff model); default 1e7"));
	ssJson_Set(j, props, "time", time);
	ssJson_Set(j, props, "integrator", integratorSchema(s, plugins, m));
	ssJson_Set(j, props, "bodies", arrayOf(s, ref(s, "body", NULL), 1, -1, "the rigid bodies (stages)"));
	ssJson_Set(j, props, "relative",
	           anyOf2(s, arrayOf(s, ref(s, "body_name", NULL), 2, 2, "one body pair"),
	                  arrayOf(s, arrayOf(s, ref(s, "body_name", NULL), 2, 2, NULL), 1, SS_MAX_REL_PAIRS,
	                          "several body pairs: the first's outputs are rel.*, the others' rel.<a>-<b>.*"),
	                  "body pair(s) for relative outputs (default: the first two bodies)"));
	ssJson_Set(j, props, "mechanisms", pluginList(s, plugins, m, SS_PLUGIN_MECHANISM, "separation mechanisms (plugin uses)"));
	ssJson_Set(j, props, "forces", pluginList(s, plugins, m, SS_PLUGIN_FORCE, "force models (plugin uses)"));
	ssJsonNode *cp;
	ssJsonNode *contact = object(s, "contact handling", &cp, NULL, 0);
	static const char *const modes[] = {"none", "stop", "record", "force"};
	ssJson_Set(j, cp, "mode",
	           strEnum(s, modes, 4, "none | stop (end the run at first contact) | record (default with geometry) | force"));
	ssJson_Set(j, cp, "never_touch",
	           arrayOf(s, arrayOf(s, ref(s, "body_name", NULL), 2, 2, NULL), -1, -1,
	                   "body pairs that cannot touch: no clearance, no contact, no cost"));
	ssJson_Set(j, props, "contact", contact);
	ssJson_Set(j, props, "requirements", requirementsSchema(s));
	ssJsonNode *conp;
	ssJsonNode *coning = object(s, "when the coning angle (eq 30) applies: |p| >= max(min_spin_ratio |wT|, min_spin_rate)",
	                            &conp, NULL, 0);
	ssJson_Set(j, conp, "min_spin_ratio", ref(s, "quantity", "spin rate over transverse rate [1] (default 0.1)"));
	ssJson_Set(j, conp, "min_spin_rate", ref(s, "quantity", "spin rate floor [rad/s] (default 30 deg/s)"));
	ssJson_Set(j, props, "coning", coning);
	ssJsonNode *mp;
	ssJsonNode *mc = object(s, "Monte Carlo defaults (the command line overrides)", &mp, NULL, 0);
	ssJsonNode *runs = typed(s, "integer", "number of runs (default 100)");
	ssJson_SetInt(j, runs, "minimum", 1);
	ssJson_Set(j, mp, "runs", runs);
	ssJsonNode *seed = typed(s, "integer", "random seed, 0 .. 2^64-1 (default 1)");
	ssJson_SetInt(j, seed, "minimum", 0);
	ssJson_Set(j, mp, "seed", seed);
	static const char *const samp[] = {"mc", "lhs"};
	ssJson_Set(j, mp, "sampling", strEnum(s, samp, 2, "mc (plain random, default) or lhs (Latin hypercube)"));
	ssJson_Set(j, mp, "run_timeout", ref(s, "quantity", "wall time per run before its worker is stopped [s] (default 60 s)"));
	ssJson_Set(j, mp, "envelope_step",
	           ref(s, "quantity", "time step of envelope.csv [s]; > 0 (default the larger of time.output_step and time.end / 100)"));
	ssJson_Set(j, props, "monte_carlo", mc);

	ssJsonNode *d = obj(s);
	defs(s, d);
	ssJson_Set(j, root, "$defs", d);
	ssJson_SetRoot(j, root);
	free(plugins);
	return j;
}

static void usage(FILE *out)
{
	fprintf(out, "usage: stagesep schema [-o FILE] [SCENARIO]\n"
	             "  Prints the JSON Schema (draft 2020-12) of the scenario format, generated from the\n"
	             "  core keys and the parameter tables of every plugin found: STAGESEP_PLUGIN_PATH,\n"
	             "  the build/install plugin folder and, given a SCENARIO, the folders its\n"
	             "  plugin_paths name (so out-of-tree plugins are in it too). -o writes it to FILE\n"
	             "  instead of stdout. The repository's copy (installed plugins only):\n"
	             "    stagesep schema -o schemas/scenario.schema.json\n");
}

int ssCmd_Schema(int argc, char **argv)
{
	const char *out = NULL, *scenario = NULL;
	for (int i = 1; i < argc; ++i) {
		if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
			usage(stdout);
			return SS_EXIT_OK;
		} else if ((!strcmp(argv[i], "-o") || !strcmp(argv[i], "--output")) && i + 1 < argc) {
			out = argv[++i];
		} else if (argv[i][0] != '-' && !scenario) {
			scenario = argv[i];
		} else {
			fprintf(stderr, "stagesep schema: unknown argument '%s'\n", argv[i]);
			usage(stderr);
			return SS_EXIT_INPUT;
		}
	}
	ssDiag diag;
	ssDiag_Init(&diag);
	ssRegistry *reg = ssCreateRegistry(1);
	if (scenario) {
		/* reading the scenario adds its plugin_paths to the registry; its other problems do
		 * not matter here (the schema is what helps fix them) */
		ssDiag scratch;
		ssDiag_Init(&scratch);
		ssScenario *sc = ssLoadScenario(scenario, reg, &scratch);
		int unreadable = 0;
		for (int i = 0; i < scratch.count; ++i)
			if (scratch.items[i].line == 0 && scratch.items[i].level == SS_DIAG_ERROR &&
			    strstr(scratch.items[i].message, "cannot read")) unreadable = 1;
		if (unreadable) ssDiag_Print(&scratch, stderr);
		ssScenario_Destroy(sc);
		ssDiag_Free(&scratch);
		if (unreadable) {
			ssRegistry_Destroy(reg);
			ssDiag_Free(&diag);
			return SS_EXIT_INPUT;
		}
	}
	ssRegistry_LoadAll(reg, &diag);
	ssDiag_Print(&diag, stderr); /* refused plugin files: reported, left out of the schema */
	ssDiag_Free(&diag);
	ssJson *j = buildSchema(reg);
	int status = SS_EXIT_OK;
	if (!j) {
		fprintf(stderr, "stagesep schema: out of memory\n");
		status = SS_EXIT_INTERNAL;
	} else if (out) {
		if (ssJson_WriteFile(j, out) != 0) {
			perror(out);
			status = SS_EXIT_INTERNAL;
		}
	} else {
		/* util/json writes files only: go through a temporary file to reach stdout, in
		 * $TMPDIR when it is set (the user's choice of where temporary files go) */
		const char *tmpDir = getenv("TMPDIR");
		if (!tmpDir || !tmpDir[0]) tmpDir = "/tmp";
		char tmpl[4096];
		snprintf(tmpl, sizeof tmpl, "%s/stagesep-schema-XXXXXX", tmpDir);
		int fd = mkstemp(tmpl);
		if (fd < 0) {
			perror("stagesep schema: temporary file");
			status = SS_EXIT_INTERNAL;
		} else {
			close(fd);
			size_t size = 0;
			char *text = NULL;
			if (ssJson_WriteFile(j, tmpl) == 0 && (text = ssReadFile(tmpl, &size)) != NULL) {
				fwrite(text, 1, size, stdout);
				fflush(stdout);
			} else {
				perror("stagesep schema");
				status = SS_EXIT_INTERNAL;
			}
			free(text);
			unlink(tmpl);
		}
	}
	ssJson_Destroy(j);
	ssRegistry_Destroy(reg);
	return status;
}
