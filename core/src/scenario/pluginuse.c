/*
 * Plugin uses: finding a plugin by name (with a suggestion when it is unknown), parsing the
 * parameters its descriptor declares (scalars, per-copy values, vectors, bodies, tables, text),
 * instance names, and the integrator with its per-state absolute tolerances.
 * Part of the scenario parser (see scenario.c for the map of its files).
 */
#include "scenario/parse.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
	const char *near = ssSpelling_Nearest(name, names, n);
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

int bodyIndex(P *p, ssYNode *v, const char *path, const char *name)
{
	int i = ssScenario_FindBody(p->s, name);
	if (i >= 0) return i;
	const char *names[256] = {0};
	int n = p->s->bodyCount < 256 ? p->s->bodyCount : 256;
	for (int k = 0; k < n; ++k) names[k] = p->s->bodies[k].name;
	char list[600];
	joinList(list, sizeof list, names, n);
	const char *near = ssSpelling_Nearest(name, names, n);
	if (near)
		perr(p, v, path, "unknown body '%s'; did you mean '%s'? (bodies: %s)", name, near, list);
	else
		perr(p, v, path, "unknown body '%s' (bodies: %s)", name, n ? list : "none");
	return -1;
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

int nameTaken(P *p, const char *name) { return ssStrSet_Contains(&p->instanceNames, name); }

void takeName(P *p, const char *name)
{
	if (ssStrSet_Add(&p->instanceNames, name) < 0) outOfMemory();
}

void parseModel(P *p, ssYNode *node, const char *listName, int index, ssPluginKind kind, ssPluginUse *u)
{
	char path[PATH_LEN], kp[PATH_LEN];
	spf(path, sizeof path, "%s[%d]", listName, index);
	u->loc = locOf(node);
	Map m;
	if (mapOpen(p, &m, node, path, "a plugin use {plugin: NAME, ...parameters}", &ssKeys_PluginUse) != 0) return;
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
		if (!next) outOfMemory();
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
	char what[160];
	if (mapOpen(p, &m, v, "integrator.atol", tableWhat(what, sizeof what, "the absolute tolerances", &ssKeys_Atol),
	            &ssKeys_Atol) != 0)
		return -1;
	static const char *const keys[SS_STATE_KINDS] = {"position", "attitude", "velocity", "rate", "other"};
	double val[SS_STATE_KINDS];
	int given[SS_STATE_KINDS] = {0}, bad = 0, any = 0;
	for (int k = 0; k < SS_STATE_KINDS; ++k) {
		char kp[PATH_LEN];
		joinPath(kp, "integrator.atol", keys[k]);
		int got = getKeyNumber(p, &m, keys[k], kp, &val[k]); /* unit and bounds: ssKeys_Atol */
		if (got == 1) continue;
		any = 1;
		if (got != 0)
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

void parseIntegrator(P *p, ssYNode *v)
{
	ssPluginUse *u = &p->s->integrator;
	const char *pname = "dopri5";
	Map m;
	int haveMap = 0;
	ssYNode *pnode = NULL;
	if (v) {
		u->loc = locOf(v);
		if (mapOpen(p, &m, v, "integrator", "the integrator {plugin: NAME, ...parameters}", &ssKeys_Integrator) != 0) return;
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
