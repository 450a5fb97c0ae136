/* Partial-derivative error budget by central differences (docs/analysis.md). */
#include "analysis/sensitivity.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "analysis/anaout.h"
#include "mc/mc.h"
#include "util/fsutil.h"

/* calloc that never returns NULL for a zero count (so NULL means out of memory) */
static void *zcalloc(size_t n, size_t size) { return calloc(n ? n : 1, size); }

static void outOfMemory(ssDiag *diag, const char *what)
{
	ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory (%s)", what);
}

/* ---- parameters ---------------------------------------------------------------------- */

static double standardDeviation(const ssDispersion *d)
{
	switch (d->kind) {
	case SS_DIST_NORMAL:
	case SS_DIST_TRUNCNORMAL: return d->sd;
	case SS_DIST_UNIFORM: return d->halfWidth / sqrt(3.0);
	default: return 0.0;
	}
}

/* Groups the dispersions into parameters: records with the same stream identity and copy
 * share one draw (shared: true), so they are one parameter, moved together. */
static int collectParams(const ssScenario *s, ssSensResult *res)
{
	res->params = zcalloc((size_t)s->dispersionCount, sizeof *res->params);
	int *owner = zcalloc((size_t)s->dispersionCount, sizeof *owner);
	if (!res->params || !owner) {
		free(owner);
		return -1;
	}
	for (int k = 0; k < s->dispersionCount; ++k) {
		const ssDispersion *d = &s->dispersions[k];
		owner[k] = -1;
		if (!(standardDeviation(d) > 0.0)) continue; /* fixed: nothing to differentiate */
		for (int j = 0; j < k; ++j) {
			const ssDispersion *e = &s->dispersions[j];
			if (owner[j] >= 0 && e->streamId == d->streamId && e->copy == d->copy) {
				owner[k] = owner[j];
				break;
			}
		}
		if (owner[k] < 0) {
			owner[k] = res->paramCount++;
			ssSensParam *p = &res->params[owner[k]];
			p->first = k;
			p->sd = standardDeviation(d);
			p->tol = d->tol;
			p->members = zcalloc((size_t)s->dispersionCount, sizeof *p->members);
			if (!p->members) {
				free(owner);
				return -1;
			}
		}
		ssSensParam *p = &res->params[owner[k]];
		p->members[p->memberCount++] = k;
	}
	free(owner);
	return 0;
}

int ssSens_Params(const ssScenario *s, ssSensParam **params)
{
	ssSensResult tmp;
	memset(&tmp, 0, sizeof tmp);
	if (collectParams(s, &tmp) != 0) {
		ssSens_FreeParams(tmp.params, tmp.paramCount);
		*params = NULL;
		return -1;
	}
	*params = tmp.params;
	return tmp.paramCount;
}

void ssSens_FreeParams(ssSensParam *params, int count)
{
	for (int p = 0; params && p < count; ++p) free(params[p].members);
	free(params);
}

double ssSens_Sd(const ssDispersion *d) { return standardDeviation(d); }

const char *ssSens_ParamName(const ssScenario *s, const ssSensParam *p, char *buf, size_t size)
{
	const char *path = s->dispersions[p->first].path ? s->dispersions[p->first].path : "?";
	if (p->memberCount == 1) {
		snprintf(buf, size, "%s", path);
		return buf;
	}
	/* shared copies: the path without its copy index */
	const char *br = strrchr(path, '[');
	int stem = br ? (int)(br - path) : (int)strlen(path);
	snprintf(buf, size, "%.*s[*]", stem, path);
	return buf;
}

/* ---- outcomes ------------------------------------------------------------------------ */

/* Splits "name[unit]" into its parts. */
static void splitColumn(const char *col, char *name, size_t nameSize, char *unit, size_t unitSize)
{
	const char *br = strrchr(col, '[');
	if (br && col[strlen(col) - 1] == ']') {
		snprintf(name, nameSize, "%.*s", (int)(br - col), col);
		snprintf(unit, unitSize, "%.*s", (int)(strlen(br) - 2), br + 1);
	} else {
		snprintf(name, nameSize, "%s", col);
		snprintf(unit, unitSize, "1");
	}
}

static void tableUnit(ssSensOutcome *o)
{
	/* the paper's units for angles and rates; lengths and speeds stay SI */
	if (!strcmp(o->unit, "rad")) {
		snprintf(o->userUnit, sizeof o->userUnit, "deg");
		o->userScale = M_PI / 180.0;
	} else if (!strcmp(o->unit, "rad/s")) {
		snprintf(o->userUnit, sizeof o->userUnit, "deg/s");
		o->userScale = M_PI / 180.0;
	} else {
		snprintf(o->userUnit, sizeof o->userUnit, "%s", o->unit);
		o->userScale = 1.0;
	}
}

static void addColumnOutcome(const ssScenario *s, ssSensResult *res, int column)
{
	for (int i = 0; i < res->outcomeCount; ++i)
		if (res->outcomes[i].column == column) return;
	ssSensOutcome *o = &res->outcomes[res->outcomeCount++];
	char col[256];
	ssMc_OutcomeName(s, column, col, sizeof col);
	o->column = column;
	o->requirement = -1;
	splitColumn(col, o->name, sizeof o->name, o->unit, sizeof o->unit);
	tableUnit(o);
}

static void addRequirementOutcome(const ssScenario *s, ssSensResult *res, int r)
{
	for (int i = 0; i < res->outcomeCount; ++i)
		if (res->outcomes[i].column < 0 && res->outcomes[i].requirement == r) return;
	const ssRequirement *q = &s->requirements[r];
	ssSensOutcome *o = &res->outcomes[res->outcomeCount++];
	o->column = -1;
	o->requirement = r;
	snprintf(o->name, sizeof o->name, "value.%s", q->name ? q->name : "?");
	snprintf(o->unit, sizeof o->unit, "%s", ssMc_RequirementSiUnit(q));
	if (q->unit[0] && q->unitScale > 0.0) {
		/* the unit the scenario wrote the limit in */
		snprintf(o->userUnit, sizeof o->userUnit, "%s", q->unit);
		o->userScale = q->unitScale;
	} else {
		tableUnit(o);
	}
}

static int findColumn(const ssScenario *s, const char *name)
{
	int no = ssMc_OutcomeCount(s);
	for (int k = 0; k < no; ++k) {
		char col[256], base[256], unit[32];
		ssMc_OutcomeName(s, k, col, sizeof col);
		splitColumn(col, base, sizeof base, unit, sizeof unit);
		if (!strcasecmp(name, col) || !strcasecmp(name, base)) return k;
	}
	return -1;
}

static int findRequirement(const ssScenario *s, const char *name)
{
	const char *bare = !strncasecmp(name, "value.", 6) ? name + 6 : name;
	char base[256];
	snprintf(base, sizeof base, "%s", bare);
	char *br = strchr(base, '[');
	if (br) *br = 0;
	for (int r = 0; r < s->requirementCount; ++r)
		if (s->requirements[r].name && !strcasecmp(base, s->requirements[r].name)) return r;
	return -1;
}

static int collectOutcomes(const ssScenario *s, const char *const *names, int nameCount, int finalStates,
                           ssSensResult *res, ssDiag *diag)
{
	int no = ssMc_OutcomeCount(s);
	res->outcomes = zcalloc((size_t)(no + s->requirementCount + nameCount), sizeof *res->outcomes);
	if (!res->outcomes) {
		outOfMemory(diag, "the outcome list");
		return -1;
	}
	if (nameCount > 0) {
		for (int i = 0; i < nameCount; ++i) {
			int k = findColumn(s, names[i]);
			int r = k < 0 ? findRequirement(s, names[i]) : -1;
			if (k >= 0)
				addColumnOutcome(s, res, k);
			else if (r >= 0)
				addRequirementOutcome(s, res, r);
			else {
				ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL,
				           "--outcome '%s' is neither a runs.csv outcome column (e.g. "
				           "rel.final_speed, min_clearance, <body>.max_tipoff) nor a "
				           "requirement of %s",
				           names[i], s->path ? s->path : "the scenario");
				return -1;
			}
		}
		return 0;
	}
	for (int r = 0; r < s->requirementCount; ++r) addRequirementOutcome(s, res, r);
	int k = findColumn(s, "min_clearance");
	if (k >= 0) addColumnOutcome(s, res, k);
	/* the per-body columns of mc/row.c: 12 max_tipoff, 14 max_coning */
	for (int b = 0; b < s->bodyCount; ++b) {
		addColumnOutcome(s, res, b * SS_MC_BODY_COLUMNS + 12);
		addColumnOutcome(s, res, b * SS_MC_BODY_COLUMNS + 14);
	}
	addColumnOutcome(s, res, findColumn(s, "rel.final_distance"));
	addColumnOutcome(s, res, findColumn(s, "rel.final_speed"));
	if (finalStates) {
		/* the paper's Table 3: the 12 states of every body at the end, the roll and yaw
		 * angles unwrapped (16, 17) so a derivative never straddles the +-180 deg cut */
		static const int stateColumn[12] = {0, 1, 2, 16, 4, 17, 6, 7, 8, 9, 10, 11};
		for (int b = 0; b < s->bodyCount; ++b)
			for (int i = 0; i < 12; ++i) addColumnOutcome(s, res, b * SS_MC_BODY_COLUMNS + stateColumn[i]);
	}
	return 0;
}

int ssSens_Outcomes(const ssScenario *s, const char *const *names, int nameCount, ssSensOutcome **outcomes,
                    ssDiag *diag)
{
	ssSensResult tmp;
	memset(&tmp, 0, sizeof tmp);
	int rc = collectOutcomes(s, names, nameCount, 0, &tmp, diag);
	*outcomes = tmp.outcomes;
	return rc < 0 ? -1 : tmp.outcomeCount;
}

/* ---- the runs ------------------------------------------------------------------------ */

/* One run at the nominal point with parameter p moved by t standard deviations (p < 0:
 * the nominal run); fills the selected outcomes (NaN: not defined). Returns 0 or 1 (failed). */
static int runPoint(const ssScenario *s, const ssSensResult *res, int p, double t, double *values,
                    double *columns, ssRunOutcome *out, double *selected, char *message, size_t messageSize)
{
	for (int k = 0; k < s->dispersionCount; ++k) values[k] = s->dispersions[k].nominal;
	if (p >= 0) {
		const ssSensParam *par = &res->params[p];
		for (int m = 0; m < par->memberCount; ++m) {
			const ssDispersion *d = &s->dispersions[par->members[m]];
			values[par->members[m]] = d->nominal + t * standardDeviation(d);
		}
	}
	memset(out, 0, sizeof *out);
	int failed = ssMc_RunAtValues(s, values, out, columns);
	for (int o = 0; o < res->outcomeCount; ++o) {
		const ssSensOutcome *oc = &res->outcomes[o];
		if (failed)
			selected[o] = NAN;
		else if (oc->column >= 0)
			selected[o] = columns[oc->column];
		else
			selected[o] = ssMc_RequirementValue(&s->requirements[oc->requirement], out,
			                                    oc->requirement);
	}
	if (failed && message) {
		/* the run's message, cut to the caller's buffer */
		size_t n = strnlen(out->message, sizeof out->message);
		if (n >= messageSize) n = messageSize - 1;
		memcpy(message, out->message, n);
		message[n] = 0;
	}
	return failed;
}

/* Flags and Richardson value of one derivative from f(-h), f(-h/2), f0, f(h/2), f(h)
 * (t in standard deviations). scale converts a slope per standard deviation into budget
 * units (tol / sd); floor is the smallest budget difference worth a flag. */
static ssSensFlag judge(const double f[5], double h, double scale, double floor,
                        double *dH, double *dH2, double *dRich)
{
	double fm = f[0], fm2 = f[1], f0 = f[2], fp2 = f[3], fp = f[4];
	*dH = (fp - fm) / (2.0 * h);
	*dH2 = (fp2 - fm2) / h;
	/* the O(h^2) error terms of the two cancel: O(h^4) */
	*dRich = (4.0 * *dH2 - *dH) / 3.0;
	/* kink: the jump between forward and backward slopes of a smooth outcome is f'' h,
	 * halving with the step; at a kink it stays the jump of the slope */
	double jumpH = ((fp - f0) - (f0 - fm)) / h;
	double jumpH2 = ((fp2 - f0) - (f0 - fm2)) / (h / 2.0);
	double oneSided = fmax(fabs(fp2 - f0), fabs(f0 - fm2)) / (h / 2.0);
	if (fabs(jumpH2) > 0.75 * fabs(jumpH) && fabs(jumpH2) > SS_SENS_REL_TOL * oneSided &&
	    fabs(jumpH2) * scale > floor)
		return SS_SENS_KINK;
	double diff = fabs(*dH - *dH2);
	if (diff > SS_SENS_REL_TOL * fmax(fabs(*dH), fabs(*dH2)) && diff * scale > floor)
		return SS_SENS_NONLINEAR;
	return SS_SENS_OK;
}

/* The combination of the paper: within a correlation group the contributions add directly
 * with the sign of each member's correlation to the group factor (the linear response to
 * that factor), groups and ungrouped parameters root-sum-square. Shared draws are one
 * parameter already. */
static void combine(const ssScenario *s, ssSensResult *res, int o, char *done)
{
	int np = res->paramCount, no = res->outcomeCount;
	double sumSquares = 0.0;
	int excluded = 0;
	memset(done, 0, (size_t)np);
	for (int p = 0; p < np; ++p) {
		if (done[p]) continue;
		done[p] = 1;
		double c = res->contribution[p * no + o];
		if (!isfinite(c)) {
			++excluded;
			continue;
		}
		const ssDispersion *d = &s->dispersions[res->params[p].first];
		if (!d->group || !d->group[0] || d->rho == 0.0) {
			sumSquares += c * c;
			continue;
		}
		/* signed: derivative sign times the sign of its correlation */
		double direct = copysign(c, res->derivative[p * no + o]) * (d->rho < 0 ? -1.0 : 1.0);
		for (int q = p + 1; q < np; ++q) {
			const ssDispersion *e = &s->dispersions[res->params[q].first];
			if (done[q] || !e->group || strcmp(e->group, d->group) || e->rho == 0.0) continue;
			done[q] = 1;
			double cq = res->contribution[q * no + o];
			if (!isfinite(cq)) {
				++excluded;
				continue;
			}
			direct += copysign(cq, res->derivative[q * no + o]) * (e->rho < 0 ? -1.0 : 1.0);
		}
		sumSquares += direct * direct;
	}
	res->total[o] = sqrt(sumSquares);
	res->excluded[o] = excluded;
}

/* The one-sigma spread of the linearised outcome under the sampling model of mc
 * (mc/sample.c: a grouped parameter's score is rho z_group + sqrt(1 - rho^2) z_own): each
 * group's common part adds linearly, sum_i d_i sd_i rho_i, every own part in quadrature.
 * Exact for normal parameters; for uniform ones in a group the correlation is close to rho. */
static void linearSpread(const ssScenario *s, ssSensResult *res, int o, char *done)
{
	int np = res->paramCount, no = res->outcomeCount;
	double own = 0.0;
	memset(done, 0, (size_t)np);
	for (int p = 0; p < np; ++p) {
		double slope = res->derivative[p * no + o] * res->params[p].sd; /* per sd */
		if (!isfinite(slope)) continue;
		const ssDispersion *d = &s->dispersions[res->params[p].first];
		if (!d->group || !d->group[0]) {
			own += slope * slope;
			continue;
		}
		own += slope * slope * (1.0 - d->rho * d->rho);
		if (done[p]) continue;
		double common = 0.0;
		for (int q = p; q < np; ++q) {
			const ssDispersion *e = &s->dispersions[res->params[q].first];
			double sq = res->derivative[q * no + o] * res->params[q].sd;
			if (done[q] || !e->group || strcmp(e->group, d->group) || !isfinite(sq)) continue;
			done[q] = 1;
			common += sq * e->rho;
		}
		own += common * common;
	}
	res->linearSd[o] = sqrt(own);
}

int ssSens_Compute(const ssScenario *s, const char *const *outcomeNames, int nameCount,
                   double relStep, ssSensResult *res, ssDiag *diag)
{
	memset(res, 0, sizeof *res);
	res->relStep = relStep;
	if (!(relStep > 0.0) || !isfinite(relStep)) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL,
		           "the step must be a positive number of standard deviations, not %g", relStep);
		return -1;
	}
	if (collectParams(s, res) != 0) {
		outOfMemory(diag, "the parameter list");
		return -2;
	}
	if (collectOutcomes(s, outcomeNames, nameCount, 1, res, diag) != 0)
		return res->outcomes ? -1 : -2;
	int np = res->paramCount, no = res->outcomeCount;
	int nd = s->dispersionCount, nc = ssMc_OutcomeCount(s), nr = s->requirementCount;
	size_t cells = (size_t)np * (size_t)no;
	long points = 4L * np;
	res->derivative = zcalloc(cells, sizeof(double));
	res->derivativeH = zcalloc(cells, sizeof(double));
	res->derivativeH2 = zcalloc(cells, sizeof(double));
	res->contribution = zcalloc(cells, sizeof(double));
	res->flag = zcalloc(cells, sizeof(ssSensFlag));
	res->total = zcalloc((size_t)no, sizeof(double));
	res->excluded = zcalloc((size_t)no, sizeof(int));
	res->linearSd = zcalloc((size_t)no, sizeof(double));
	double *values = zcalloc((size_t)nd, sizeof *values);
	double *columns = zcalloc((size_t)nc, sizeof *columns);
	double *nominal = zcalloc((size_t)no, sizeof *nominal);
	/* f[p][point][o], points -h, -h/2, (nominal), +h/2, +h */
	double *f = zcalloc(cells * 5, sizeof *f);
	int *runFailed = zcalloc((size_t)np, sizeof *runFailed);
	char *done = zcalloc((size_t)np, 1);
	ssRunOutcome *out = zcalloc(1, sizeof *out);
	/* the 4 P perturbed points as one batch */
	double *batch = zcalloc((size_t)points * nd, sizeof *batch);
	double *batchOut = zcalloc((size_t)points * nc, sizeof *batchOut);
	double *batchReq = zcalloc((size_t)points * (nr ? nr : 1), sizeof *batchReq);
	int *batchFailed = zcalloc((size_t)points, sizeof *batchFailed);
	int rc = 0;
	if (!res->derivative || !res->derivativeH || !res->derivativeH2 || !res->contribution || !res->flag ||
	    !res->total || !res->excluded || !res->linearSd || !values || !columns || !nominal || !f || !runFailed ||
	    !done || !out || !batch || !batchOut || !batchReq || !batchFailed) {
		outOfMemory(diag, "the budget's tables");
		rc = -2;
		goto done;
	}
	res->runs = 1;
	if (runPoint(s, res, -1, 0.0, values, columns, out, nominal, res->nominalMessage,
	             sizeof res->nominalMessage)) {
		res->failedRuns = 1;
		rc = 1;
		goto done;
	}
	for (int o = 0; o < no; ++o) res->outcomes[o].nominal = nominal[o];
	static const double at[5] = {-1.0, -0.5, 0.0, 0.5, 1.0};
	/* the 4 P perturbed points as one batch (ssAna_RunPoints: the per-run function of mc,
	 * one point after the other, or over workers), then their outcomes sorted out */
	for (int p = 0; p < np; ++p)
		for (int i = 0, j = 0; i < 5; ++i) {
			if (i == 2) continue;
			double *v = batch + (size_t)(4 * p + j++) * nd;
			for (int k = 0; k < nd; ++k) v[k] = s->dispersions[k].nominal;
			const ssSensParam *par = &res->params[p];
			for (int m = 0; m < par->memberCount; ++m) {
				const ssDispersion *d = &s->dispersions[par->members[m]];
				v[par->members[m]] = d->nominal + at[i] * relStep * standardDeviation(d);
			}
		}
	long failedPoints = ssAna_RunPoints(s, points, batch, batchOut, nr ? batchReq : NULL, batchFailed, NULL, 0, ssAna_Jobs());
	if (failedPoints < 0) {
		outOfMemory(diag, "the runs' outcomes");
		rc = -2;
		goto done;
	}
	res->runs += points;
	res->failedRuns += failedPoints;
	for (int p = 0; p < np; ++p)
		for (int i = 0, j = 0; i < 5; ++i) {
			if (i == 2) {
				for (int o = 0; o < no; ++o) f[((size_t)p * no + o) * 5 + 2] = nominal[o];
				continue;
			}
			long pt = 4L * p + j++;
			if (batchFailed[pt]) runFailed[p] = 1;
			for (int o = 0; o < no; ++o) {
				const ssSensOutcome *oc = &res->outcomes[o];
				f[((size_t)p * no + o) * 5 + i] =
				    batchFailed[pt] ? NAN
				    : oc->column >= 0 ? batchOut[(size_t)pt * nc + oc->column]
				                      : batchReq[(size_t)pt * nr + oc->requirement];
			}
		}

	/* derivatives first (per standard deviation), then the flags, whose floor is a
	 * fraction of the total built from the Richardson values */
	for (int p = 0; p < np; ++p) {
		const ssSensParam *par = &res->params[p];
		double toSi = 1.0 / par->sd, scale = par->tol / par->sd;
		for (int o = 0; o < no; ++o) {
			size_t c = (size_t)p * no + o;
			double dH, dH2, dR;
			judge(&f[c * 5], relStep, scale, HUGE_VAL, &dH, &dH2, &dR);
			res->derivativeH[c] = dH * toSi;
			res->derivativeH2[c] = dH2 * toSi;
			res->derivative[c] = dR * toSi;
			res->contribution[c] = isfinite(dR) ? fabs(dR) * scale : NAN;
		}
	}
	for (int o = 0; o < no; ++o) {
		combine(s, res, o, done);
		linearSpread(s, res, o, done);
	}
	for (int p = 0; p < np; ++p) {
		const ssSensParam *par = &res->params[p];
		double scale = par->tol / par->sd;
		for (int o = 0; o < no; ++o) {
			size_t c = (size_t)p * no + o;
			double dH, dH2, dR;
			int defined = 1;
			for (int i = 0; i < 5; ++i) defined &= isfinite(f[c * 5 + i]);
			if (runFailed[p])
				res->flag[c] = SS_SENS_FAILED;
			else if (!defined)
				res->flag[c] = SS_SENS_UNDEFINED;
			else
				res->flag[c] = judge(&f[c * 5], relStep, scale,
				                     SS_SENS_BUDGET_FLOOR * res->total[o], &dH, &dH2, &dR);
		}
	}
done:
	free(values), free(columns), free(nominal), free(f), free(runFailed), free(done), free(out);
	free(batch), free(batchOut), free(batchReq), free(batchFailed);
	return rc;
}

/* ---- output -------------------------------------------------------------------------- */

const char *ssSens_FlagName(ssSensFlag f)
{
	switch (f) {
	case SS_SENS_OK: return "ok";
	case SS_SENS_NONLINEAR: return "nonlinear";
	case SS_SENS_KINK: return "kink";
	case SS_SENS_UNDEFINED: return "undefined";
	case SS_SENS_FAILED: return "failed";
	}
	return "?";
}

static const char *paramUnit(const ssScenario *s, const ssSensParam *p)
{
	const char *u = s->dispersions[p->first].siUnit;
	return u && u[0] ? u : "1";
}

static void correlationText(const ssScenario *s, const ssSensParam *p, char *buf, size_t size)
{
	const ssDispersion *d = &s->dispersions[p->first];
	if (d->group && d->group[0] && d->rho != 0.0)
		snprintf(buf, size, "group %s rho %g", d->group, d->rho);
	else if (p->memberCount > 1)
		snprintf(buf, size, "shared by %d copies", p->memberCount);
	else
		snprintf(buf, size, "none");
}

/* Parameters of outcome o in decreasing contribution (non-finite last). */
static void rank(const ssSensResult *res, int o, int *order)
{
	int np = res->paramCount, no = res->outcomeCount;
	for (int p = 0; p < np; ++p) order[p] = p;
	for (int i = 1; i < np; ++i) { /* insertion sort: a few dozen parameters */
		int p = order[i], j = i;
		double c = res->contribution[p * no + o];
		if (!isfinite(c)) c = -1.0;
		while (j > 0) {
			double cj = res->contribution[order[j - 1] * no + o];
			if (!isfinite(cj)) cj = -1.0;
			if (cj >= c) break;
			order[j] = order[j - 1];
			--j;
		}
		order[j] = p;
	}
}

void ssSens_Rank(const ssSensResult *res, int o, int *order) { rank(res, o, order); }

static void csvNumber(FILE *fp, double v)
{
	if (isfinite(v)) fprintf(fp, "%.17g", v);
}

int ssSens_WriteCsv(const ssScenario *s, const ssSensResult *res, const char *path)
{
	/* written whole or not at all: an earlier budget.csv stays intact on failure */
	ssAtomicFile af;
	FILE *fp = ssAtomic_Open(&af, path);
	if (!fp) return -1;
	fprintf(fp, "outcome,outcome_unit,nominal,rank,parameter,parameter_unit,derivative,"
	            "derivative_unit,derivative_h,derivative_h2,tolerance,sigma_level,contribution,"
	            "correlation,flag\n");
	int np = res->paramCount, no = res->outcomeCount;
	int *order = zcalloc((size_t)np, sizeof *order);
	if (!order) {
		ssAtomic_Abort(&af);
		errno = ENOMEM;
		return -1;
	}
	for (int o = 0; o < no; ++o) {
		const ssSensOutcome *oc = &res->outcomes[o];
		rank(res, o, order);
		for (int i = 0; i < np; ++i) {
			int p = order[i];
			size_t c = (size_t)p * no + o;
			const ssSensParam *par = &res->params[p];
			char name[256], corr[128];
			ssSens_ParamName(s, par, name, sizeof name);
			correlationText(s, par, corr, sizeof corr);
			fprintf(fp, "%s,%s,", oc->name, oc->unit);
			csvNumber(fp, oc->nominal);
			fprintf(fp, ",%d,%s,%s,", i + 1, name, paramUnit(s, par));
			csvNumber(fp, res->derivative[c]);
			fprintf(fp, ",%s/(%s),", oc->unit, paramUnit(s, par));
			csvNumber(fp, res->derivativeH[c]);
			fputc(',', fp);
			csvNumber(fp, res->derivativeH2[c]);
			fputc(',', fp);
			csvNumber(fp, par->tol);
			fprintf(fp, ",%g,", s->dispersions[par->first].sigmaLevel);
			csvNumber(fp, res->contribution[c]);
			fprintf(fp, ",%s,%s\n", corr, ssSens_FlagName(res->flag[c]));
		}
		/* the combined budget of the outcome */
		fprintf(fp, "%s,%s,", oc->name, oc->unit);
		csvNumber(fp, oc->nominal);
		fprintf(fp, ",,TOTAL,,,,,,,,");
		csvNumber(fp, res->total[o]);
		int flagged = 0;
		for (int p = 0; p < np; ++p) flagged += res->flag[p * no + o] != SS_SENS_OK;
		fprintf(fp, ",direct within groups; root-sum-square otherwise,%s\n",
		        res->excluded[o] ? "incomplete" : flagged ? "flagged" : "ok");
	}
	free(order);
	if (ferror(fp)) {
		ssAtomic_Abort(&af);
		return -1;
	}
	return ssAtomic_Commit(&af);
}

void ssSens_PrintTable(const ssScenario *s, const ssSensResult *res, FILE *out)
{
	int np = res->paramCount, no = res->outcomeCount;
	int *order = zcalloc((size_t)np, sizeof *order);
	if (!order) {
		fprintf(out, "(no table: out of memory)\n");
		return;
	}
	for (int o = 0; o < no; ++o) {
		const ssSensOutcome *oc = &res->outcomes[o];
		double us = oc->userScale;
		int flagged = 0;
		for (int p = 0; p < np; ++p) flagged += res->flag[p * no + o] != SS_SENS_OK;
		fprintf(out, "\n%s: nominal %.6g %s, budget %.4g %s%s\n", oc->name, oc->nominal / us,
		        oc->userUnit, res->total[o] / us, oc->userUnit,
		        res->excluded[o] ? " (incomplete: failed or undefined parameters left out)" : "");
		if (flagged)
			fprintf(out, "  %d of %d derivatives flagged (kink, nonlinear, ...): the linear budget "
			        "does not describe this outcome there; use Monte Carlo\n", flagged, np);
		fprintf(out, "  %4s  %-40s %14s %-18s %12s %12s %7s  %s\n", "rank", "parameter",
		        "d/dparam", "[unit]", "tolerance", "contrib.", "c^2/T^2", "flag");
		rank(res, o, order);
		for (int i = 0; i < np; ++i) {
			int p = order[i];
			size_t c = (size_t)p * no + o;
			const ssSensParam *par = &res->params[p];
			char name[256], unit[64];
			ssSens_ParamName(s, par, name, sizeof name);
			const char *pu = paramUnit(s, par);
			/* "cm/(kg m^2)": brackets where the parameter's unit is compound */
			if (strpbrk(pu, " /*"))
				snprintf(unit, sizeof unit, "%s/(%s)", oc->userUnit, pu);
			else
				snprintf(unit, sizeof unit, "%s/%s", oc->userUnit, pu);
			/* share of the variance (exact for uncorrelated parameters) */
			double share = res->total[o] > 0 && isfinite(res->contribution[c])
			                   ? 100.0 * pow(res->contribution[c] / res->total[o], 2)
			                   : NAN;
			fprintf(out, "  %4d  %-40s %14.6g %-18s %12.4g %12.4g %6.1f%%  %s\n", i + 1, name,
			        res->derivative[c] / us, unit, par->tol, res->contribution[c] / us, share,
			        ssSens_FlagName(res->flag[c]));
		}
	}
	free(order);
}

void ssSens_Free(ssSensResult *res)
{
	for (int p = 0; res->params && p < res->paramCount; ++p) free(res->params[p].members);
	free(res->params);
	free(res->outcomes);
	free(res->derivative);
	free(res->derivativeH);
	free(res->derivativeH2);
	free(res->contribution);
	free(res->flag);
	free(res->total);
	free(res->excluded);
	free(res->linearSd);
	memset(res, 0, sizeof *res);
}
