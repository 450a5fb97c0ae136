/*
 * Scalar values: text, booleans and numbers with units (a bare number for a dimensional value
 * is flagged), and the bounds check of a value.
 * Part of the scenario parser (see scenario.c for the map of its files).
 */
#include "scenario/parse.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "util/units.h"

/* ------------------------------------------------------------------------------------ */
/* scalars                                                                              */
/* ------------------------------------------------------------------------------------ */

int isScalar(const ssYNode *v) { return v && v->kind == SS_Y_SCALAR && !ssYaml_IsNull(v); }

int getString(P *p, ssYNode *v, const char *path, const char **out)
{
	v = ssYaml_Deref(v);
	if (!isScalar(v)) {
		perr(p, v, path, "expected a text value, got %s", kindName(v));
		return -1;
	}
	*out = v->text;
	return 0;
}

int isIdentifier(const char *s)
{
	if (!*s) return 0;
	for (; *s; ++s)
		if (!isalnum((unsigned char)*s) && *s != '_' && *s != '-') return 0;
	return 1;
}

int getBool(P *p, ssYNode *v, const char *path, int *out)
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
int isDispersionMap(ssYNode *v)
{
	v = ssYaml_Deref(v);
	return v && v->kind == SS_Y_MAP;
}

/* A dimensional value is one whose SI unit is anything but "1" (angles in rad count: a bare
 * 45 would be 45 rad). A bare non-zero number there is taken as SI and said so, once per
 * value (docs/scenario.md "Units"); zero is zero in every unit and never flagged. */
int isBareNumber(ssYNode *v, const char *unit, double x)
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

/* A number with an optional unit, converted to unit. No dispersion. checkBare: flag a bare
 * number for a dimensional value (inline table cells are not flagged: their columns'
 * units are the parameter's documented SI units). */

int getNumber(P *p, ssYNode *v, const char *path, const char *unit, double *out)
{
	return getNumberAs(p, v, path, unit, out, 1);
}

int getNumberAs(P *p, ssYNode *v, const char *path, const char *unit, double *out, int checkBare)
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

void formatBounds(char *buf, size_t size, double lo, double hi, int loExclusive, const char *unit)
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

const char *keyUnit(const ssKeyDef *k) { return k && k->unit ? k->unit : "1"; }

int checkKeyBounds(P *p, ssYNode *v, const char *path, const char *name, const ssKeyDef *k, double x)
{
	if (!k) return 0;
	double lo = (k->flags & (SS_KEY_MIN | SS_KEY_MIN_EXCLUSIVE)) ? k->minValue : -HUGE_VAL;
	double hi = (k->flags & SS_KEY_MAX) ? k->maxValue : HUGE_VAL;
	return checkBounds(p, v, path, name, x, lo, hi, (k->flags & SS_KEY_MIN_EXCLUSIVE) != 0, keyUnit(k));
}

int getKeyNumber(P *p, Map *m, const char *key, const char *path, double *out)
{
	const ssKeyDef *k = mapKey(m, key);
	ssYNode *v = mapGetValue(m, key);
	if (!v) return 1;
	if (getNumber(p, v, path, keyUnit(k), out) != 0) return -1;
	return checkKeyBounds(p, v, path, key, k, *out);
}

int checkBounds(P *p, ssYNode *v, const char *path, const char *name, double x, double lo,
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
