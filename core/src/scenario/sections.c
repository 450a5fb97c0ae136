/*
 * The top-level sections of a scenario: time, requirements, monte_carlo, coning, contact,
 * relative, and parseTop, which reads the top level in order and hands bodies and plugin uses
 * to their own files.
 * Part of the scenario parser (see scenario.c for the map of its files).
 */
#include "scenario/parse.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim.h"
#include "util/units.h"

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
		char what[160];
		tableWhat(what, sizeof what, "an output window", &ssKeys_OutputWindow);
		if (mapOpen(p, &m, v->items[i], ep, what, &ssKeys_OutputWindow) != 0) continue;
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
	char what[200];
	if (mapOpen(p, &m, v, "time", tableWhat(what, sizeof what, "the time settings", &ssKeys_Time), &ssKeys_Time) != 0)
		return;
	ssYNode *x;
	if ((x = mapGetValue(&m, "end")) == NULL)
		perr(p, m.node, "time.end", "missing 'end' (the end of the simulation, s)");
	else
		getKeyNumber(p, &m, "end", "time.end", &s->tEnd);
	if ((x = mapGetValue(&m, "output_step")) != NULL && getKeyNumber(p, &m, "output_step", "time.output_step", &s->outputStep) == 0 &&
	    s->tEnd > 0 && s->outputStep > s->tEnd)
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

static int parseBodyPair(P *p, ssYNode *v, const char *path, const char *what, int idx[2]);

/* min_clearance's `pair: [a, b]`: one of the pairs with a clearance of their own, or the
 * scenario's only pair that can touch (its clearance is the overall one). */
static void requirementPair(P *p, ssYNode *v, const char *path, const char *name, ssRequirement *r)
{
	const ssScenario *s = p->s;
	int idx[2];
	if (parseBodyPair(p, v, path, "the requirement's pair", idx) != 0) return;
	int a = idx[0] < idx[1] ? idx[0] : idx[1], b = idx[0] < idx[1] ? idx[1] : idx[0];
	const char *na = s->bodies[idx[0]].name, *nb = s->bodies[idx[1]].name;
	for (int k = 0; k < 2; ++k)
		if (s->bodies[idx[k]].partCount == 0) {
			perr(p, v, path, "requirement '%s': body '%s' has no geometry, so the pair [%s, %s] has no clearance",
			     name ? name : "?", s->bodies[idx[k]].name, na, nb);
			return;
		}
	if (ssScenario_NeverTouch(s, a, b)) {
		perr(p, v, path, "requirement '%s': the pair [%s, %s] is listed in contact.never_touch, so it has no clearance",
		     name ? name : "?", na, nb);
		return;
	}
	for (int k = 0; k < s->clearancePairCount; ++k)
		if (s->clearancePairs[k][0] == a && s->clearancePairs[k][1] == b) {
			r->pair = k;
			return;
		}
	r->pair = -1; /* the only pair that can touch: the overall clearance is its own */
}

/* A key given with a value, found without asking for it (so without making it a valid key
 * of this requirement: the limit keys of the other kinds are not). */
static int given(Map *m, const char *key)
{
	MapEntry *e = mapFindEntry(m, key);
	return e && !ssYaml_IsNull(ssYaml_Deref(e->v));
}

static void parseRequirement(P *p, ssYNode *node, int index, ssRequirement *r)
{
	/* the kinds in the table's order, which limitKey, limitUnit and kindOf below follow */
	const ssKeyDef *kindKey = ssKeys_Find(&ssKeys_Requirement, "kind");
	const char *const *kinds = kindKey->values;
	const int nKinds = ssKeys_ValueCount(kindKey);
	char path[PATH_LEN], kp[PATH_LEN];
	spf(path, sizeof path, "requirements[%d]", index);
	r->loc = locOf(node);
	r->body = -1;
	r->pair = -1;
	Map m;
	if (mapOpen(p, &m, node, path, "a requirement {name: clearance|tipoff|coning|distance|no_contact, ...}",
	            &ssKeys_Requirement) != 0) return;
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
		k = ssKeys_ValueIndex(kindKey, probe);
		static const char *const keys[] = {"min_clearance", "max_tipoff_rate", "max_coning", "min_distance"};
		if (k < 0 && !kindText)
			for (int i = 0; i < 4; ++i)
				if (given(&m, keys[i])) {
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
			const char *near = ssSpelling_Nearest(kindText, kinds, nKinds);
			perr(p, kv, kkp, "unknown requirement kind '%s'%s%s%s (clearance, tipoff, coning, distance, no_contact)",
			     kindText, near ? "; did you mean '" : "", near ? near : "", near ? "'?" : "");
		} else if (k < 0) {
			const char *near = ssSpelling_Nearest(name, kinds, nKinds);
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
	static const ssReqKind kindOf[] = {SS_REQ_MIN_CLEARANCE, SS_REQ_MAX_TIPOFF, SS_REQ_MAX_CONING, SS_REQ_MIN_DISTANCE,
	                                   SS_REQ_NO_CONTACT};
	if (k >= 0) {
		mapUseVariant(&m, ssKeys_Variant(&ssKeys_Requirement, kinds[k]));
		r->kind = kindOf[k];
		spf(r->unit, sizeof r->unit, "m"); /* no_contact: its margin is the minimum clearance */
		r->unitScale = 1.0;
		if ((r->kind == SS_REQ_MIN_CLEARANCE || r->kind == SS_REQ_NO_CONTACT) && !p->anyGeometry)
			pwarn(p, m.node, path, "requirement '%s' needs body geometry, and no body has any: it fails in every run",
			      name ? name : "?");
		if (limitKey[k]) {
			/* the limit's unit and bounds: its kind's table */
			const char *unit = keyUnit(mapKey(&m, limitKey[k]));
			joinPath(kp, path, limitKey[k]);
			if ((v = mapGetValue(&m, limitKey[k])) == NULL)
				perr(p, m.node, kp, "requirement '%s' needs '%s' (%s)", name, limitKey[k], unit);
			else if (getNumber(p, v, kp, unit, &r->limit) == 0) {
				checkKeyBounds(p, v, kp, limitKey[k], mapKey(&m, limitKey[k]), r->limit);
				requirementUnit(v, unit, r);
			}
		}
		if (k == 1 || k == 2) {
			joinPath(kp, path, "body");
			const char *b;
			if ((v = mapGetValue(&m, "body")) != NULL && getString(p, v, kp, &b) == 0) r->body = bodyIndex(p, v, kp, b);
		}
		if (r->kind == SS_REQ_MAX_CONING) warnConingWithoutSpin(p, m.node, path, r);
		if (k == 0 && (v = mapGetValue(&m, "pair")) != NULL) {
			joinPath(kp, path, "pair");
			requirementPair(p, v, kp, name, r);
		}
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
	char what[200];
	if (mapOpen(p, &m, v, "monte_carlo", tableWhat(what, sizeof what, "the Monte Carlo settings", &ssKeys_MonteCarlo),
	            &ssKeys_MonteCarlo) != 0)
		return;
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
			int i = ssKeys_ValueIndex(ssKeys_Find(&ssKeys_MonteCarlo, "sampling"), t); /* mc, lhs */
			if (i == 0)
				s->mcSampling = SS_SAMPLING_MC;
			else if (i == 1)
				s->mcSampling = SS_SAMPLING_LHS;
			else
				perr(p, x, "monte_carlo.sampling", "sampling must be 'mc' (plain random) or 'lhs' (Latin hypercube), got '%s'", t);
		}
	}
	if (getKeyNumber(p, &m, "run_timeout", "monte_carlo.run_timeout", &d) == 0) s->mcRunTimeout = d;
	if (getKeyNumber(p, &m, "envelope_step", "monte_carlo.envelope_step", &d) == 0) s->mcEnvelopeStep = d;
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
	char what[160];
	if (mapOpen(p, &m, v, "coning", tableWhat(what, sizeof what, "the coning settings", &ssKeys_Coning), &ssKeys_Coning) != 0)
		return;
	double d;
	if (getKeyNumber(p, &m, "min_spin_ratio", "coning.min_spin_ratio", &d) == 0) s->coningMinSpinRatio = d;
	if (getKeyNumber(p, &m, "min_spin_rate", "coning.min_spin_rate", &d) == 0) s->coningMinSpinRate = d;
	mapClose(p, &m, "in coning");
}

/* One body pair [a, b] at path (two different body names): 0 with idx set, -1 after a message. */
static int parseBodyPair(P *p, ssYNode *v, const char *path, const char *what, int idx[2])
{
	idx[0] = idx[1] = -1;
	if (v->kind != SS_Y_SEQ || v->count != 2) {
		perr(p, v, path, "expected %s: two body names [first, second], got %s", what,
		     v->kind == SS_Y_SEQ ? "a list of another length" : kindName(v));
		return -1;
	}
	for (int k = 0; k < 2; ++k) {
		char ep[PATH_LEN];
		const char *t;
		indexPath(ep, path, k);
		if (getString(p, v->items[k], ep, &t) == 0) idx[k] = bodyIndex(p, v->items[k], ep, t);
	}
	if (idx[0] < 0 || idx[1] < 0) return -1;
	if (idx[0] == idx[1]) {
		perr(p, v, path, "%s needs two different bodies", what);
		return -1;
	}
	return 0;
}

/* relative: [a, b] (one pair) or [[a, b], [c, d], ...] (several: issue 15) */
static void parseRelative(P *p, ssYNode *v)
{
	ssScenario *s = p->s;
	s->relA = 0;
	s->relB = s->bodyCount > 1 ? 1 : 0;
	s->relPairs = xcalloc(1, sizeof *s->relPairs);
	s->relPairs[0][0] = s->relA;
	s->relPairs[0][1] = s->relB;
	s->relPairCount = s->bodyCount > 1 ? 1 : 0;
	if (!v) return;
	int nested = v->kind == SS_Y_SEQ && v->count > 0 && ssYaml_Deref(v->items[0]) &&
	             ssYaml_Deref(v->items[0])->kind == SS_Y_SEQ;
	if (!nested) {
		int idx[2];
		if (parseBodyPair(p, v, "relative", "the relative pair", idx) == 0) {
			s->relA = s->relPairs[0][0] = idx[0];
			s->relB = s->relPairs[0][1] = idx[1];
		}
		return;
	}
	if (v->count > SS_MAX_REL_PAIRS) {
		perr(p, v->items[SS_MAX_REL_PAIRS], "relative", "%d relative pairs: at most %d are supported", v->count,
		     SS_MAX_REL_PAIRS);
		return;
	}
	free(s->relPairs);
	s->relPairs = xcalloc((size_t)v->count, sizeof *s->relPairs);
	int n = 0;
	for (int i = 0; i < v->count; ++i) {
		char ep[PATH_LEN];
		indexPath(ep, "relative", i);
		int idx[2];
		if (parseBodyPair(p, ssYaml_Deref(v->items[i]), ep, "a relative pair", idx) != 0) continue;
		int dup = 0;
		for (int k = 0; k < n; ++k) dup |= s->relPairs[k][0] == idx[0] && s->relPairs[k][1] == idx[1];
		if (dup) {
			perr(p, v->items[i], ep, "the relative pair [%s, %s] is listed twice", s->bodies[idx[0]].name,
			     s->bodies[idx[1]].name);
			continue;
		}
		s->relPairs[n][0] = idx[0];
		s->relPairs[n][1] = idx[1];
		n++;
	}
	if (n > 0) {
		s->relPairCount = n;
		s->relA = s->relPairs[0][0];
		s->relB = s->relPairs[0][1];
	}
}

/* The body pairs with a clearance of their own (ssScenario.clearancePairs): every pair both
 * with geometry and not listed as never touching, when there are two or more. */
static void clearancePairs(P *p, ssYNode *at)
{
	ssScenario *s = p->s;
	int n = 0;
	for (int a = 0; a < s->bodyCount; ++a)
		for (int b = a + 1; b < s->bodyCount; ++b)
			n += s->bodies[a].partCount > 0 && s->bodies[b].partCount > 0 && !ssScenario_NeverTouch(s, a, b);
	if (n < 2) return;
	if (n > SS_MAX_PAIRS) {
		perr(p, at, "contact.never_touch",
		     "%d body pairs could touch and each gets a clearance of its own: at most %d are supported; list the "
		     "pairs that cannot touch in contact.never_touch",
		     n, SS_MAX_PAIRS);
		return;
	}
	s->clearancePairs = xcalloc((size_t)n, sizeof *s->clearancePairs);
	for (int a = 0; a < s->bodyCount; ++a)
		for (int b = a + 1; b < s->bodyCount; ++b)
			if (s->bodies[a].partCount > 0 && s->bodies[b].partCount > 0 && !ssScenario_NeverTouch(s, a, b)) {
				s->clearancePairs[s->clearancePairCount][0] = a;
				s->clearancePairs[s->clearancePairCount][1] = b;
				s->clearancePairCount++;
			}
}

static void parseNeverTouch(P *p, ssYNode *x)
{
	ssScenario *s = p->s;
	if (x->kind != SS_Y_SEQ) {
		perr(p, x, "contact.never_touch", "expected a list of body pairs [[a, b], ...], got %s", kindName(x));
		return;
	}
	s->neverTouch = xcalloc((size_t)(x->count > 0 ? x->count : 1), sizeof *s->neverTouch);
	for (int i = 0; i < x->count; ++i) {
		char ep[PATH_LEN];
		indexPath(ep, "contact.never_touch", i);
		int idx[2];
		ssYNode *it = ssYaml_Deref(x->items[i]);
		if (parseBodyPair(p, it, ep, "a pair that never touches", idx) != 0) continue;
		if (s->bodies[idx[0]].partCount == 0 || s->bodies[idx[1]].partCount == 0)
			pwarn(p, it, ep, "body '%s' has no geometry: the pair [%s, %s] never touches anyway",
			      s->bodies[idx[s->bodies[idx[0]].partCount == 0 ? 0 : 1]].name, s->bodies[idx[0]].name,
			      s->bodies[idx[1]].name);
		s->neverTouch[s->neverTouchCount][0] = idx[0];
		s->neverTouch[s->neverTouchCount][1] = idx[1];
		s->neverTouchCount++;
	}
}

static void parseContact(P *p, ssYNode *v)
{
	ssScenario *s = p->s;
	s->contactMode = p->anyGeometry ? SS_CONTACT_RECORD : SS_CONTACT_NONE;
	if (!v) {
		clearancePairs(p, p->top ? (ssYNode *)p->top : NULL);
		return;
	}
	Map m;
	char what[160];
	if (mapOpen(p, &m, v, "contact", tableWhat(what, sizeof what, "the contact settings", &ssKeys_Contact), &ssKeys_Contact) !=
	    0)
		return;
	ssYNode *x;
	/* the modes in the table's order, that of ssContactMode */
	const ssKeyDef *modeKey = ssKeys_Find(&ssKeys_Contact, "mode");
	if ((x = mapGetValue(&m, "mode")) != NULL) {
		const char *t;
		if (getString(p, x, "contact.mode", &t) == 0) {
			int k = ssKeys_ValueIndex(modeKey, t);
			if (k < 0) {
				int n = ssKeys_ValueCount(modeKey);
				char list[120];
				joinList(list, sizeof list, modeKey->values, n);
				const char *near = ssSpelling_Nearest(t, modeKey->values, n);
				perr(p, x, "contact.mode", "unknown contact mode '%s'%s%s%s (%s)", t,
				     near ? "; did you mean '" : "", near ? near : "", near ? "'?" : "", list);
			} else {
				s->contactMode = (ssContactMode)k;
				if (k != 0 && !p->anyGeometry)
					pwarn(p, x, "contact.mode", "contact mode '%s' has no effect: no body has geometry", t);
			}
		}
	}
	if ((x = mapGetValue(&m, "never_touch")) != NULL) parseNeverTouch(p, x);
	mapClose(p, &m, "in contact");
	clearancePairs(p, x ? x : m.node);
}

void parseTop(P *p, ssYNode *root)
{
	ssScenario *s = p->s;
	Map m;
	if (mapOpen(p, &m, root, "", "a scenario", &ssKeys_Scenario) != 0) return;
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
			if (p->reg && ssRegistry_AddFolder(p->reg, real) != 0)
				perr(p, x, ep, "out of memory while adding the plugin folder '%s'", t);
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
