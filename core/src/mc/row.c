/* The runs.csv layout: outcome columns, requirement verdicts, the row of one run, and one
 * Monte Carlo run done exactly as the campaign does it (shared with `run --sample`). */
#include "mc/mc.h"
#include "sim/columns.h"
#include "util/grow.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* ---- a growing string ------------------------------------------------------------- */

/* An allocation failure makes the string `failed`: later appends do nothing and the
 * formatter returns NULL (library code never aborts; the caller reports it). */
typedef struct Str {
	char *p;
	size_t len, cap;
	int failed;
} Str;

static void strAppend(Str *s, const char *text, size_t n)
{
	if (s->failed) return;
	if (SS_GROW_SIZE(s->p, s->cap, s->len + n + 1, 256) != 0) {
		s->failed = 1;
		return;
	}
	memcpy(s->p + s->len, text, n);
	s->len += n;
	s->p[s->len] = 0;
}

static void strPuts(Str *s, const char *text) { strAppend(s, text, strlen(text)); }

static void strPrintf(Str *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void strPrintf(Str *s, const char *fmt, ...)
{
	char buf[128];
	va_list ap;
	va_start(ap, fmt);
	int n = vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	if (n < 0) return;
	if ((size_t)n < sizeof buf) {
		strAppend(s, buf, (size_t)n);
		return;
	}
	char *big = malloc((size_t)n + 1);
	if (!big) {
		s->failed = 1;
		return;
	}
	va_start(ap, fmt);
	vsnprintf(big, (size_t)n + 1, fmt, ap);
	va_end(ap);
	strAppend(s, big, (size_t)n);
	free(big);
}

/* The finished text (caller frees), or NULL when an allocation failed on the way. */
static char *strFinish(Str *s)
{
	if (!s->failed && s->p) return s->p;
	free(s->p);
	return NULL;
}

/* A number as %.17g (round-trips every double); NaN as an empty field. */
static void strNumber(Str *s, double v)
{
	if (isnan(v)) return;
	strPrintf(s, "%.17g", v);
}

/* ---- layout ------------------------------------------------------------------------ */

enum { PER_BODY = SS_MC_BODY_COLUMNS };
/* A body's runs.csv columns: its final state and unwrapped angles are history columns, named
 * by the one column table (sim/columns.h); the per-run extremes are runs.csv's own. */
static const struct {
	int historyId;       /* an ssHistId, or -1: an outcome of runs.csv only */
	const char *outcome; /* the name when historyId is -1 */
} bodyCols[PER_BODY] = {
    {SS_HC_X, NULL}, {SS_HC_Y, NULL}, {SS_HC_Z, NULL}, {SS_HC_PHI, NULL}, {SS_HC_THETA, NULL}, {SS_HC_PSI, NULL},
    {SS_HC_U, NULL}, {SS_HC_V, NULL}, {SS_HC_W, NULL}, {SS_HC_P, NULL}, {SS_HC_Q, NULL}, {SS_HC_R, NULL},
    {-1, "max_tipoff[rad/s]"}, {-1, "t_max_tipoff[s]"}, {-1, "max_coning[rad]"}, {-1, "t_max_coning[s]"},
    {SS_HC_PHI_UNWRAPPED, NULL}, {SS_HC_PSI_UNWRAPPED, NULL},
    {-1, "max_lateral_acceleration[m/s^2]"}, {-1, "t_max_lateral_acceleration[s]"},
    {-1, "max_angular_acceleration[rad/s^2]"}, {-1, "t_max_angular_acceleration[s]"}};

static const char *bodyColName(int j)
{
	return bodyCols[j].historyId >= 0 ? ssHist_Name((ssHistId)bodyCols[j].historyId) : bodyCols[j].outcome;
}
enum { REL_COLS = 10 };
static const char *const relCols[REL_COLS] = {"t_final[s]", "rel.final_distance[m]",
                                              "rel.final_speed[m/s]",
                                              "rel.final_axial_velocity[m/s]",
                                              "separation_time[s]", "rel.min_gap[m]",
                                              "rel.t_min_gap[s]", "rel.final_gap[m]",
                                              "rel.max_axis_angle[rad]", "rel.t_max_axis_angle[s]"};
enum { GEOM_COLS = 4 };
static const char *const geomCols[GEOM_COLS] = {"min_clearance[m]", "t_min_clearance[s]",
                                                "contact[1]", "t_contact[s]"};

static int hasGeometry(const ssScenario *s)
{
	int with = 0;
	for (int b = 0; b < s->bodyCount; ++b) with += s->bodies[b].partCount > 0;
	return with >= 2;
}

/* per further relative pair (ssScenario.relPairs[1..]): rel.<a>-<b>.<column> */
enum { REL_PAIR_COLS = 10 };
static const char *const relPairCols[REL_PAIR_COLS] = {"final_distance[m]", "final_speed[m/s]",
                                                       "final_axial_velocity[m/s]", "final_gap[m]",
                                                       "min_gap[m]", "t_min_gap[s]",
                                                       "max_axis_angle[rad]", "t_max_axis_angle[s]",
                                                       "min_distance[m]", "t_min_distance[s]"};
/* per body pair with a clearance of its own (ssScenario.clearancePairs) */
enum { PAIR_COLS = 2 };

static int relPairs(const ssScenario *s) { return s->relPairCount > 1 ? s->relPairCount - 1 : 0; }

int ssMc_OutcomeCount(const ssScenario *s)
{
	return s->bodyCount * PER_BODY + REL_COLS + (hasGeometry(s) ? GEOM_COLS : 0) + REL_PAIR_COLS * relPairs(s) +
	       PAIR_COLS * s->clearancePairCount;
}

const char *ssMc_OutcomeName(const ssScenario *s, int k, char *buf, size_t bufSize)
{
	int nb = s->bodyCount * PER_BODY;
	if (k < nb)
		snprintf(buf, bufSize, "%s.%s", s->bodies[k / PER_BODY].name, bodyColName(k % PER_BODY));
	else if (k < nb + REL_COLS)
		snprintf(buf, bufSize, "%s", relCols[k - nb]);
	else if (k < nb + REL_COLS + (hasGeometry(s) ? GEOM_COLS : 0))
		snprintf(buf, bufSize, "%s", geomCols[k - nb - REL_COLS]);
	else {
		char pair[160];
		int j = k - nb - REL_COLS - (hasGeometry(s) ? GEOM_COLS : 0);
		if (j < REL_PAIR_COLS * relPairs(s)) {
			const int *rp = s->relPairs[1 + j / REL_PAIR_COLS];
			ssScenario_PairName(s, rp[0], rp[1], pair, sizeof pair);
			snprintf(buf, bufSize, "rel.%s.%s", pair, relPairCols[j % REL_PAIR_COLS]);
		} else {
			j -= REL_PAIR_COLS * relPairs(s);
			const int *cp = s->clearancePairs[j / PAIR_COLS];
			ssScenario_PairName(s, cp[0], cp[1], pair, sizeof pair);
			snprintf(buf, bufSize, j % PAIR_COLS == 0 ? "min_clearance.%s[m]" : "t_min_clearance.%s[s]", pair);
		}
	}
	return buf;
}

void ssMc_Outcomes(const ssScenario *s, const ssRunOutcome *out, const ssMcExtras *ex, double *v)
{
	int k = 0;
	for (int b = 0; b < s->bodyCount; ++b) {
		int ok = b < out->bodyCount && b < SS_MAX_BODIES;
		const ssBodyFinal *f = ok ? &out->final[b] : NULL;
		for (int i = 0; i < 3; ++i) v[k++] = f ? f->position[i] : NAN;
		for (int i = 0; i < 3; ++i) v[k++] = f ? f->euler[i] : NAN;
		for (int i = 0; i < 3; ++i) v[k++] = f ? f->velocity[i] : NAN;
		for (int i = 0; i < 3; ++i) v[k++] = f ? f->rate[i] : NAN;
		v[k++] = ok ? out->maxTipoff[b] : NAN;
		v[k++] = ok ? out->tMaxTipoff[b] : NAN;
		v[k++] = ok ? out->maxConing[b] : NAN;
		v[k++] = ok ? out->tMaxConing[b] : NAN;
		int un = ok && ex && ex->valid;
		v[k++] = un ? ex->phiUnwrapped[b] : (f ? f->euler[0] : NAN);
		v[k++] = un ? ex->psiUnwrapped[b] : (f ? f->euler[2] : NAN);
		v[k++] = ok ? out->maxLateralAcc[b] : NAN;
		v[k++] = ok ? out->tMaxLateralAcc[b] : NAN;
		v[k++] = ok ? out->maxAngularAcc[b] : NAN;
		v[k++] = ok ? out->tMaxAngularAcc[b] : NAN;
	}
	v[k++] = out->tFinal;
	v[k++] = out->finalDistance;
	v[k++] = out->finalRelSpeed;
	v[k++] = out->finalAxialVelocity;
	v[k++] = out->separationTime >= 0.0 ? out->separationTime : NAN;
	v[k++] = out->minGap;
	v[k++] = out->tMinGap;
	v[k++] = out->finalGap;
	v[k++] = out->maxAxisAngle;
	v[k++] = out->tMaxAxisAngle;
	if (hasGeometry(s)) {
		v[k++] = out->hasGeometry ? out->minClearance : NAN;
		v[k++] = out->hasGeometry ? out->tMinClearance : NAN;
		v[k++] = out->contact ? 1.0 : 0.0;
		v[k++] = out->contact ? out->tContact : NAN;
	}
	for (int p = 1; p < s->relPairCount; ++p) {
		int ok = p < out->relPairCount;
		v[k++] = ok ? out->relFinalDistance[p] : NAN;
		v[k++] = ok ? out->relFinalSpeed[p] : NAN;
		v[k++] = ok ? out->relFinalAxialVelocity[p] : NAN;
		v[k++] = ok ? out->relFinalGap[p] : NAN;
		v[k++] = ok ? out->relMinGap[p] : NAN;
		v[k++] = ok ? out->relTMinGap[p] : NAN;
		v[k++] = ok ? out->relMaxAxisAngle[p] : NAN;
		v[k++] = ok ? out->relTMaxAxisAngle[p] : NAN;
		v[k++] = ok ? out->relMinDistance[p] : NAN;
		v[k++] = ok ? out->relTMinDistance[p] : NAN;
	}
	for (int p = 0; p < s->clearancePairCount; ++p) {
		int ok = p < out->pairCount && isfinite(out->pairMinClearance[p]);
		v[k++] = ok ? out->pairMinClearance[p] : NAN;
		v[k++] = ok ? out->tPairMinClearance[p] : NAN;
	}
}

const char *ssMc_RequirementSiUnit(const ssRequirement *q)
{
	switch (q->kind) {
	case SS_REQ_MAX_TIPOFF: return "rad/s";
	case SS_REQ_MAX_CONING: return "rad";
	default: return "m"; /* clearance, distance, no_contact (its margin is the minimum clearance) */
	}
}

double ssMc_RequirementValue(const ssRequirement *q, const ssRunOutcome *out, int r)
{
	if (q->kind == SS_REQ_NO_CONTACT) return out->hasGeometry ? out->minClearance : NAN;
	return out->requirementApplicable[r] ? out->requirementValue[r] : NAN;
}

void ssMc_EvaluateRequirements(const ssScenario *s, const ssRunOutcome *out, int *verdicts)
{
	/* the simulation judges each requirement (sim.c); a failed run has no verdict */
	for (int r = 0; r < s->requirementCount; ++r)
		verdicts[r] = (!out || out->status != SS_RUN_OK || r >= out->requirementCount) ? -1
		              : !out->requirementApplicable[r]                                  ? 2
		              : (out->requirementPass[r] ? 1 : 0);
}

char *ssMc_RunsHeader(const ssScenario *s)
{
	Str h = {0};
	strPuts(&h, "index,status");
	for (int k = 0; k < s->dispersionCount; ++k) {
		strPuts(&h, ",");
		strPuts(&h, s->dispersions[k].path ? s->dispersions[k].path : "?");
	}
	char buf[256];
	int no = ssMc_OutcomeCount(s);
	for (int k = 0; k < no; ++k) {
		strPuts(&h, ",");
		strPuts(&h, ssMc_OutcomeName(s, k, buf, sizeof buf));
	}
	for (int r = 0; r < s->requirementCount; ++r) {
		strPuts(&h, ",req.");
		strPuts(&h, s->requirements[r].name ? s->requirements[r].name : "?");
	}
	for (int r = 0; r < s->requirementCount; ++r)
		strPrintf(&h, ",value.%s[%s]", s->requirements[r].name ? s->requirements[r].name : "?",
		          ssMc_RequirementSiUnit(&s->requirements[r]));
	strPuts(&h, ",message\n");
	return strFinish(&h);
}

char *ssMc_FormatRow(const ssScenario *s, long index, const double *sampled,
                     const ssRunOutcome *out, const ssMcExtras *extras, const char *message)
{
	Str r = {0};
	int ok = out && out->status == SS_RUN_OK;
	strPrintf(&r, "%ld,%s", index, ok ? "ok" : "failed");
	for (int k = 0; k < s->dispersionCount; ++k) {
		strPuts(&r, ",");
		const double *nominal = ssScenario_ValueSlot(s, &s->dispersions[k].target);
		strNumber(&r, sampled ? sampled[k] : (nominal ? *nominal : NAN));
	}
	int no = ssMc_OutcomeCount(s);
	double *v = malloc((size_t)(no > 0 ? no : 1) * sizeof *v);
	int *verdict = malloc((size_t)(s->requirementCount > 0 ? s->requirementCount : 1) * sizeof *verdict);
	if (!v || !verdict) {
		free(v);
		free(verdict);
		free(r.p);
		return NULL;
	}
	if (ok) ssMc_Outcomes(s, out, extras, v);
	for (int k = 0; k < no; ++k) {
		strPuts(&r, ",");
		if (ok) strNumber(&r, v[k]);
	}
	ssMc_EvaluateRequirements(s, ok ? out : NULL, verdict);
	for (int q = 0; q < s->requirementCount; ++q)
		strPuts(&r, verdict[q] < 0 ? "," : verdict[q] == 2 ? ",n/a" : (verdict[q] ? ",pass" : ",fail"));
	for (int q = 0; q < s->requirementCount; ++q) {
		strPuts(&r, ",");
		if (ok && q < out->requirementCount) strNumber(&r, ssMc_RequirementValue(&s->requirements[q], out, q));
	}
	strPuts(&r, ",");
	const char *msg = message ? message : (out && !ok ? out->message : "");
	if (msg && msg[0]) {
		strPuts(&r, "\"");
		for (const char *c = msg; *c; ++c) {
			if (*c == '"')
				strPuts(&r, "\"\"");
			else if (*c == '\n' || *c == '\r')
				strPuts(&r, " ");
			else
				strAppend(&r, c, 1);
		}
		strPuts(&r, "\"");
	}
	strPuts(&r, "\n");
	free(v);
	free(verdict);
	return strFinish(&r);
}

/* ---- one run ----------------------------------------------------------------------- */

static void diagText(const ssDiag *d, char *buf, size_t size)
{
	buf[0] = 0;
	size_t len = 0;
	for (int i = 0; i < d->count && len + 1 < size; ++i) {
		const ssDiagItem *it = &d->items[i];
		int n = snprintf(buf + len, size - len, "%s%s%s%s", len ? "; " : "",
		                 it->path ? it->path : "", it->path ? ": " : "",
		                 it->message ? it->message : "");
		if (n < 0) break;
		len += (size_t)n;
		if (len >= size) len = size - 1;
	}
}

/* 1 when every outcome is finite, 0 when one is not (its name in name), -1 when out of memory. */
static int outcomeFinite(const ssScenario *s, const ssRunOutcome *out, char *name, size_t size)
{
	int no = ssMc_OutcomeCount(s);
	double *v = malloc((size_t)(no > 0 ? no : 1) * sizeof *v);
	if (!v) return -1;
	ssMc_Outcomes(s, out, NULL, v);
	int ok = 1;
	for (int k = 0; k < no && ok; ++k) {
		/* NaN is the "not defined" mark of some columns; an infinity never is */
		if (isinf(v[k])) {
			ssMc_OutcomeName(s, k, name, size);
			ok = 0;
		}
	}
	for (int b = 0; b < s->bodyCount && b < out->bodyCount && ok; ++b) {
		const double *f = &out->final[b].position[0];
		for (int i = 0; i < 12 && ok; ++i)
			if (!isfinite(f[i])) {
				ssMc_OutcomeName(s, b * PER_BODY + i, name, size);
				ok = 0;
			}
	}
	if (ok && !(isfinite(out->finalDistance) && isfinite(out->finalRelSpeed))) {
		snprintf(name, size, "relative motion");
		ok = 0;
	}
	free(v);
	return ok;
}

int ssMc_RunOne(const ssScenario *s, uint64_t seed, long index, long runs, ssSampling sampling,
                const ssRecorder *rec, ssRunOutcome *out, char **row, ssDiag *diag)
{
	return ssMc_RunOneSampled(s, seed, index, runs, sampling, rec, 0.0, out, row, diag);
}

/* The simulation of one run at values (one per dispersion; NULL: none to apply). applied:
 * ssMc_CheckBounds' status, 1 = a value outside its bounds, the reason in `local`. */
static void simulateAt(const ssScenario *s, const double *values, int applied, const ssDiag *local,
                       const ssRecorder *rec, double sampleStep, ssRunOutcome *out, ssMcExtras *ex)
{
	if (applied == 1) {
		out->status = SS_RUN_FAILED;
		diagText(local, out->message, sizeof out->message);
		return;
	}
	ssRunOptions opt = ssDefaultRunOptions();
	opt.recordChannels = !(rec && rec->skipChannels);
	opt.outputStep = sampleStep;
	opt.values = values;
	ssDiag simDiag;
	ssDiag_Init(&simDiag);
	int rc = ssSimulate(s, &opt, rec, out, &simDiag);
	if (rc != 0) {
		/* a setup problem caused by this run's values (a plugin refusing them) costs
		 * this run only */
		out->status = SS_RUN_FAILED;
		char text[400];
		diagText(&simDiag, text, sizeof text);
		snprintf(out->message, sizeof out->message, "setup failed: %s", text);
	} else if (out->status == SS_RUN_OK) {
		/* the final angles without the wrap, followed through the run by the simulation */
		ex->valid = 1;
		for (int b = 0; b < s->bodyCount && b < out->bodyCount && b < SS_MAX_BODIES; ++b) {
			ex->phiUnwrapped[b] = out->phiUnwrapped[b];
			ex->psiUnwrapped[b] = out->psiUnwrapped[b];
		}
		char name[128];
		int finite = outcomeFinite(s, out, name, sizeof name);
		if (finite < 0) {
			out->status = SS_RUN_FAILED;
			snprintf(out->message, sizeof out->message, "out of memory while checking the outcomes of the run");
		} else if (!finite) {
			out->status = SS_RUN_FAILED;
			snprintf(out->message, sizeof out->message,
			         "non-finite %s at t = %.9g s", name, out->tFinal);
		}
	}
	ssDiag_Free(&simDiag);
}

int ssMc_RunOneSampled(const ssScenario *s, uint64_t seed, long index, long runs, ssSampling sampling,
                       const ssRecorder *rec, double sampleStep, ssRunOutcome *out, char **row,
                       ssDiag *diag)
{
	*row = NULL;
	memset(out, 0, sizeof *out);
	ssMcExtras ex;
	memset(&ex, 0, sizeof ex);
	double *values = malloc((size_t)(s->dispersionCount > 0 ? s->dispersionCount : 1) * sizeof *values);
	if (!values) {
		ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, NULL, "out of memory for the values of run %ld", index);
		return -1;
	}
	ssDiag local;
	ssDiag_Init(&local);
	int a = ssMc_DrawSample(s, seed, index, runs, sampling, values, &local);
	if (a < 0) {
		for (int i = 0; i < local.count; ++i)
			ssDiag_Add(diag, local.items[i].level, local.items[i].file, local.items[i].line,
			           local.items[i].column, local.items[i].path, "%s", local.items[i].message);
		ssDiag_Free(&local);
		free(values);
		return -1;
	}
	simulateAt(s, s->dispersionCount > 0 ? values : NULL, a, &local, rec, sampleStep, out, &ex);
	ssDiag_Free(&local);
	*row = ssMc_FormatRow(s, index, s->dispersionCount > 0 ? values : NULL, out, &ex, NULL);
	free(values);
	if (!*row) {
		ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, NULL, "out of memory while formatting the row of run %ld",
		           index);
		return -1;
	}
	return 0;
}

int ssMc_RunAtValues(const ssScenario *s, const double *values, ssRunOutcome *out, double *outcomes)
{
	return ssMc_RunAtValuesWith(s, values, NULL, out, outcomes, NULL);
}

int ssMc_RunAtValuesWith(const ssScenario *s, const double *values, const ssRecorder *rec,
                         ssRunOutcome *out, double *outcomes, char **row)
{
	if (row) *row = NULL;
	memset(out, 0, sizeof *out);
	ssMcExtras ex;
	memset(&ex, 0, sizeof ex);
	ssDiag local;
	ssDiag_Init(&local);
	/* the same bounds check as a sampled run (ssMc_DrawSample) */
	int a = ssMc_CheckBounds(s, values, -1, &local);
	simulateAt(s, s->dispersionCount > 0 ? values : NULL, a, &local, rec, 0.0, out, &ex);
	ssDiag_Free(&local);
	int ok = out->status == SS_RUN_OK;
	if (row) *row = ssMc_FormatRow(s, 0, values, out, &ex, NULL);
	int no = ssMc_OutcomeCount(s);
	if (ok)
		ssMc_Outcomes(s, out, &ex, outcomes);
	else
		for (int k = 0; k < no; ++k) outcomes[k] = NAN;
	return ok ? 0 : 1;
}
