/*
 * The dispersion grammar: a number may be written as {nominal, tol, sigma, dist, lo, hi,
 * shared, group, rho} (docs/scenario.md "Dispersions"); each one parsed becomes an
 * ssDispersion record of the scenario.
 * Part of the scenario parser (see scenario.c for the map of its files).
 */
#include "scenario/parse.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "util/grow.h"
#include "util/units.h"

/* ------------------------------------------------------------------------------------ */
/* dispersions                                                                          */
/* ------------------------------------------------------------------------------------ */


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


/* A REAL value: a number with an optional unit, or a dispersion mapping. */
int parseReal(P *p, ssYNode *v, const char *path, const char *unit, DispRule rule,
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
	if (mapOpen(p, &m, v, path, "a dispersion", &ssKeys_Dispersion) != 0) return -1;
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
		/* the table's values in the order of ssDistKind from SS_DIST_NORMAL */
		const ssKeyDef *distKey = ssKeys_Find(&ssKeys_Dispersion, "dist");
		int nNames = ssKeys_ValueCount(distKey);
		joinPath(kp, path, "dist");
		const char *t = NULL;
		if (getString(p, x, kp, &t) != 0) {
			bad = 1;
		} else {
			int i = ssKeys_ValueIndex(distKey, t);
			if (i >= 0) {
				d->kind = (ssDistKind)(SS_DIST_NORMAL + i);
			} else {
				char list[120];
				joinList(list, sizeof list, distKey->values, nNames);
				const char *near = ssSpelling_Nearest(t, distKey->values, nNames);
				if (near)
					perr(p, x, kp, "unknown distribution '%s'; did you mean '%s'? (%s)", t, near, list);
				else
					perr(p, x, kp, "unknown distribution '%s' (%s)", t, list);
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
void addDispersion(P *p, const Disp *d, double *target, double nominal, const char *recPath,
                          int copy, double minV, double maxV, const char *errPath, const char *unit)
{
	ssScenario *s = p->s;
	if (SS_GROW(s->dispersions, p->dispCap, s->dispersionCount + 1L, 16) != 0 ||
	    SS_GROW(p->dispSlots, p->dispSlotCap, s->dispersionCount + 1L, 16) != 0)
		outOfMemory();
	p->dispSlots[s->dispersionCount] = target;
	ssDispersion *r = &s->dispersions[s->dispersionCount++];
	memset(r, 0, sizeof *r);
	r->nominal = nominal;
	r->kind = d->kind;
	r->sd = d->sd;
	r->halfWidth = d->halfWidth;
	r->lo = isnan(d->lo) ? minV : d->lo;
	r->hi = isnan(d->hi) ? maxV : d->hi;
	r->minValue = minV;
	r->maxValue = maxV;
	r->path = xstrdup(recPath);
	r->streamId = ssStreamId_Parameter(recPath);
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

/* The address of slot among the bodies' numbers and the plugin uses' parameter arrays: 0,
 * or -1 when it is none of them. */
static int addressOf(const ssScenario *s, const double *slot, ssValueAddress *a)
{
	for (int b = 0; b < s->bodyCount; ++b) {
		const ssBodyDef *bd = &s->bodies[b];
		const struct {
			ssValuePlace place;
			const double *first;
			int count;
		} fields[] = {{SS_VALUE_BODY_MASS, &bd->mass, 1},         {SS_VALUE_BODY_INERTIA, bd->inertia, 6},
		              {SS_VALUE_BODY_POSITION, bd->position, 3}, {SS_VALUE_BODY_VELOCITY, bd->velocity, 3},
		              {SS_VALUE_BODY_EULER, bd->euler, 3},       {SS_VALUE_BODY_RATE, bd->rate, 3}};
		for (size_t f = 0; f < sizeof fields / sizeof *fields; ++f)
			for (int e = 0; e < fields[f].count; ++e)
				if (slot == fields[f].first + e) {
					*a = (ssValueAddress){fields[f].place, b, 0, e};
					return 0;
				}
	}
	for (int m = 0; m < s->modelCount; ++m) {
		const ssPluginUse *u = &s->models[m];
		for (int i = 0; u->plugin && u->real && i < u->plugin->desc->paramCount; ++i)
			for (int e = 0; u->real[i] && e < u->realCount[i]; ++e)
				if (slot == &u->real[i][e]) {
					*a = (ssValueAddress){SS_VALUE_MODEL_REAL, m, i, e};
					return 0;
				}
	}
	return -1;
}

void resolveDispersionTargets(P *p)
{
	ssScenario *s = p->s;
	for (int k = 0; k < s->dispersionCount; ++k) {
		ssDispersion *d = &s->dispersions[k];
		/* a slot found nowhere is a parser bug; after another error it may be a use whose
		 * parse stopped half way, which that error already refuses */
		if (addressOf(s, p->dispSlots[k], &d->target) != 0 && !ssDiag_HasErrors(p->diag))
			ssDiag_Add(p->diag, SS_DIAG_ERROR, p->file, d->loc.line, d->loc.column, d->path,
			           "internal error: the dispersed number is neither a body's nor a plugin parameter's");
	}
}

const double *ssScenario_ValueSlot(const ssScenario *s, const ssValueAddress *a)
{
	if (a->place == SS_VALUE_MODEL_REAL) {
		if (a->owner < 0 || a->owner >= s->modelCount) return NULL;
		const ssPluginUse *u = &s->models[a->owner];
		if (!u->plugin || a->param < 0 || a->param >= u->plugin->desc->paramCount || !u->real[a->param] ||
		    a->element < 0 || a->element >= u->realCount[a->param])
			return NULL;
		return &u->real[a->param][a->element];
	}
	if (a->owner < 0 || a->owner >= s->bodyCount || a->element < 0) return NULL;
	const ssBodyDef *b = &s->bodies[a->owner];
	switch (a->place) {
	case SS_VALUE_BODY_MASS: return a->element == 0 ? &b->mass : NULL;
	case SS_VALUE_BODY_INERTIA: return a->element < 6 ? &b->inertia[a->element] : NULL;
	case SS_VALUE_BODY_POSITION: return a->element < 3 ? &b->position[a->element] : NULL;
	case SS_VALUE_BODY_VELOCITY: return a->element < 3 ? &b->velocity[a->element] : NULL;
	case SS_VALUE_BODY_EULER: return a->element < 3 ? &b->euler[a->element] : NULL;
	case SS_VALUE_BODY_RATE: return a->element < 3 ? &b->rate[a->element] : NULL;
	default: return NULL;
	}
}
