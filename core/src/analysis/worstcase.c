/* Worst case of each requirement within K sigma (analysis/worstcase.h, docs/analysis.md). */
#include "analysis/worstcase.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/anaout.h"
#include "analysis/casefile.h"
#include "mc/mc.h"
#include "mc/stdnormal.h"
#include "util/fsutil.h"

/* calloc that never returns NULL for a zero count (so NULL means out of memory) */
static void *zcalloc(size_t n, size_t size) { return calloc(n ? n : 1, size); }

void ssWc_DefaultOptions(ssWcOptions *o)
{
	o->sigma = 0.0;
	o->maxRuns = 0;
	o->minStep = 1.0 / 64.0;
}

const char *ssWc_VerdictName(ssWcVerdict v)
{
	switch (v) {
	case SS_WC_PASSES: return "passes";
	case SS_WC_FAILS_WORST: return "fails_at_worst_case";
	case SS_WC_FAILS_NOMINAL: return "fails_at_nominal";
	case SS_WC_UNDEFINED: return "undefined";
	}
	return "?";
}

/* The range of parameter p in its standard deviations: +-K (K <= 0: its tolerance, tol/sd),
 * a uniform one never beyond its support (+-sqrt 3), within truncation and the parameter's
 * own bounds (a value outside them fails the run). */
static void paramRange(const ssScenario *s, const ssSensParam *par, double K, double *lo, double *hi)
{
	*lo = -HUGE_VAL;
	*hi = HUGE_VAL;
	for (int m = 0; m < par->memberCount; ++m) {
		const ssDispersion *d = &s->dispersions[par->members[m]];
		double sd = ssSens_Sd(d);
		if (!(sd > 0)) continue;
		double lim = K > 0 ? K : d->tol / sd;
		if (d->kind == SS_DIST_UNIFORM && lim > sqrt(3.0)) lim = sqrt(3.0);
		double a = -lim, b = lim;
		double bl = fmax(d->minValue, d->kind == SS_DIST_TRUNCNORMAL ? d->lo : -HUGE_VAL);
		double bh = fmin(d->maxValue, d->kind == SS_DIST_TRUNCNORMAL ? d->hi : HUGE_VAL);
		if (isfinite(bl)) a = fmax(a, (bl - d->nominal) / sd);
		if (isfinite(bh)) b = fmin(b, (bh - d->nominal) / sd);
		*lo = fmax(*lo, a);
		*hi = fmin(*hi, b);
	}
	if (!(*lo <= 0)) *lo = 0;
	if (!(*hi >= 0)) *hi = 0;
}

/* values of a point t (per parameter, in sd), clamped into the bounds against rounding */
static void fillValues(const ssScenario *s, const ssWcResult *res, const double *t, double *values)
{
	for (int k = 0; k < s->dispersionCount; ++k) values[k] = s->dispersions[k].nominal;
	for (int p = 0; p < res->paramCount; ++p) {
		const ssSensParam *par = &res->params[p];
		for (int m = 0; m < par->memberCount; ++m) {
			const ssDispersion *d = &s->dispersions[par->members[m]];
			double v = d->nominal + t[p] * ssSens_Sd(d);
			if (v < d->minValue) v = d->minValue;
			if (v > d->maxValue) v = d->maxValue;
			if (d->kind == SS_DIST_TRUNCNORMAL) {
				if (!isnan(d->lo) && v < d->lo) v = d->lo;
				if (!isnan(d->hi) && v > d->hi) v = d->hi;
			}
			values[par->members[m]] = v;
		}
	}
}

/* Order key of a margin: lower is worse; a requirement not applicable (NaN: it holds) and a
 * failed run never count as a worst case. */
static double key(double margin) { return isnan(margin) ? HUGE_VAL : margin; }

/* A batch of points t[count][P] for requirement r (r < 0: all): values and margins. */
typedef struct Batch {
	const ssScenario *s;
	ssWcResult *res;
	double *values, *outcomes, *reqValues;
	int *failed;
	long cap;
	/* the search space (see toT): per parameter its variable x's range; the map of rare */
	const ssStdNormalMap *map;
	double *xLo, *xHi;
	double *u, *t;       /* scratch: dim and paramCount */
	double *xCorner, *xWorst; /* per requirement, paramCount each */
	char *active;        /* per requirement and parameter: searched (1) or frozen at its corner */
	/* the points run so far (a ring of WC_CACHE): a point the search asks for again (the
	 * poll back to where a move came from, a pattern move's failed trial polled once more)
	 * is not run twice; a run is a pure function of its values, so the result is the same */
	double *cacheX, *cacheReq;
	char *cacheFailed;
	int cacheCount, cacheNext;
	double *missX;       /* scratch: the points of a request not in the cache */
	long *missOf;
} Batch;

enum { WC_CACHE = 512 };

/* The parameters' standard-deviation offsets t of a point x of the search space. An
 * uncorrelated parameter's variable is its own t. A parameter in a correlation group takes
 * the variable of the standard normal map of `rare` (mc/stdnormal.h: the group's Cholesky
 * factor of the scores' correlation rho_i rho_j), and its t is its correlated score, so the
 * box |x| <= K is K sigma in independent variables and a combination the correlation
 * forbids (two members with rho of the same sign at opposite ends) is out of reach; the
 * score is then held in the parameter's own range (uniform support, bounds). */
static void toT(const Batch *b, const double *x, double *t)
{
	const ssWcResult *res = b->res;
	for (int v = 0; v < b->map->dim; ++v) b->u[v] = 0.0;
	for (int p = 0; p < res->paramCount; ++p) {
		int v = b->map->variableOf[res->params[p].first];
		if (v >= 0) b->u[v] = x[p];
	}
	for (int p = 0; p < res->paramCount; ++p) {
		int k = res->params[p].first;
		double tp = b->map->groupOf[k] >= 0 ? ssStdNormal_Score(b->map, b->u, k) : x[p];
		if (tp < res->tLo[p]) tp = res->tLo[p];
		if (tp > res->tHi[p]) tp = res->tHi[p];
		t[p] = tp;
	}
}

/* Runs count points x[count][P] of the search space. -1: out of memory for the batch (no
 * run made). */
static int batchRun(Batch *b, const double *x, long count)
{
	const ssScenario *s = b->s;
	int nd = s->dispersionCount, no = ssMc_OutcomeCount(s), nr = s->requirementCount;
	if (count > b->cap) {
		free(b->values), free(b->outcomes), free(b->reqValues), free(b->failed);
		b->values = zcalloc((size_t)count * nd, sizeof(double));
		b->outcomes = zcalloc((size_t)count * no, sizeof(double));
		b->reqValues = zcalloc((size_t)count * nr, sizeof(double));
		b->failed = zcalloc((size_t)count, sizeof(int));
		if (!b->values || !b->outcomes || !b->reqValues || !b->failed) {
			free(b->values), free(b->outcomes), free(b->reqValues), free(b->failed);
			b->values = b->outcomes = b->reqValues = NULL;
			b->failed = NULL;
			b->cap = 0;
			return -1;
		}
		b->cap = count;
	}
	for (long i = 0; i < count; ++i) {
		toT(b, x + (size_t)i * b->res->paramCount, b->t);
		fillValues(s, b->res, b->t, b->values + (size_t)i * nd);
	}
	char msg[256];
	long failed = ssAna_RunPoints(s, count, b->values, b->outcomes, b->reqValues, b->failed, msg, sizeof msg, ssAna_Jobs());
	if (failed < 0) return -1;
	int np = b->res->paramCount;
	for (long i = 0; i < count; ++i) {
		int c = b->cacheNext;
		b->cacheNext = (b->cacheNext + 1) % WC_CACHE;
		if (b->cacheCount < WC_CACHE) ++b->cacheCount;
		memcpy(b->cacheX + (size_t)c * np, x + (size_t)i * np, (size_t)np * sizeof *x);
		memcpy(b->cacheReq + (size_t)c * nr, b->reqValues + (size_t)i * nr, (size_t)nr * sizeof(double));
		b->cacheFailed[c] = (char)b->failed[i];
	}
	b->res->runs += count;
	b->res->failedRuns += failed;
	if (failed && !b->res->message[0]) snprintf(b->res->message, sizeof b->res->message, "%s", msg);
	return 0;
}

static double marginOf(const Batch *b, long i, int r, double *value)
{
	const ssScenario *s = b->s;
	double v = b->failed[i] ? NAN : b->reqValues[(size_t)i * s->requirementCount + r];
	if (value) *value = v;
	return b->failed[i] ? NAN : ssRequirement_Margin(&s->requirements[r], v);
}

static int cacheFind(const Batch *b, const double *x)
{
	int np = b->res->paramCount;
	for (int c = 0; c < b->cacheCount; ++c)
		if (!memcmp(b->cacheX + (size_t)c * np, x, (size_t)np * sizeof *x)) return c;
	return -1;
}

/* The margin (and value) of requirement r at points pts[n][P]: from the cache, the others
 * run (as one batch). Runs nothing and returns 1 when that would take searchRuns past
 * budget; -1 out of memory; 0 done (*ran: the runs made). */
static int evalPoints(Batch *b, const double *pts, long n, int r, long searchRuns, long budget, double *margin,
                      double *value, long *ran)
{
	const ssScenario *s = b->s;
	int np = b->res->paramCount, nr = s->requirementCount;
	long m = 0;
	for (long i = 0; i < n; ++i) {
		int c = cacheFind(b, pts + (size_t)i * np);
		b->missOf[i] = -1;
		if (c >= 0) {
			double v = b->cacheFailed[c] ? NAN : b->cacheReq[(size_t)c * nr + r];
			value[i] = v;
			margin[i] = b->cacheFailed[c] ? NAN : ssRequirement_Margin(&s->requirements[r], v);
			continue;
		}
		int again = -1; /* asked twice in this request */
		for (long j = 0; j < m && again < 0; ++j)
			if (!memcmp(b->missX + (size_t)j * np, pts + (size_t)i * np, (size_t)np * sizeof *pts)) again = (int)j;
		if (again >= 0) {
			b->missOf[i] = again;
			continue;
		}
		memcpy(b->missX + (size_t)m * np, pts + (size_t)i * np, (size_t)np * sizeof *pts);
		b->missOf[i] = m++;
	}
	*ran = 0;
	if (m == 0) return 0;
	if (searchRuns + m > budget) return 1;
	if (batchRun(b, b->missX, m) != 0) return -1;
	*ran = m;
	for (long i = 0; i < n; ++i)
		if (b->missOf[i] >= 0) margin[i] = marginOf(b, b->missOf[i], r, &value[i]);
	return 0;
}

/* The pattern search from the corner: poll every active parameter one step either way
 * (within its range), move to the best improving poll, or to the combination of every
 * improving parameter's move when that is better still; no improvement halves the step.
 * When the step has shrunk below opt->minStep, the inactive parameters are polled once at
 * the first step (their effect was judged alone at the nominal point; at the worst point
 * found it can be larger): those that improve become active and the search goes on from
 * the first step; it ends when none does. Budget: opt->maxRuns, else
 * SS_WC_RUNS_PER_ACTIVE runs per active parameter (growing with them). -1: out of memory. */
static int localSearch(Batch *b, int r, const ssWcOptions *opt)
{
	ssWcResult *res = b->res;
	ssWcRequirement *q = &res->req[r];
	int np = res->paramCount;
	double *x = b->xWorst + (size_t)r * np;
	char *active = b->active + (size_t)r * np;
	memcpy(x, b->xCorner + (size_t)r * np, (size_t)np * sizeof *x);
	double fx = key(q->cornerMargin);
	q->worstMargin = q->cornerMargin;
	q->worstValue = q->cornerValue;
	double *polls = zcalloc((size_t)(2 * np + 1) * np, sizeof *polls);
	int *pollParam = zcalloc((size_t)(2 * np + 1), sizeof *pollParam);
	int *bestPoll = zcalloc((size_t)np, sizeof *bestPoll);
	double *pollKey = zcalloc((size_t)(2 * np + 1), sizeof *pollKey);
	double *trial = zcalloc((size_t)np, sizeof *trial);
	int *moveDir = zcalloc((size_t)np, sizeof *moveDir);
	double *pollMargin = zcalloc((size_t)(2 * np + 1), sizeof *pollMargin);
	double *pollValue = zcalloc((size_t)(2 * np + 1), sizeof *pollValue);
	int rc = polls && pollParam && bestPoll && pollKey && trial && moveDir && pollMargin && pollValue ? 0 : -1;
	double frac = 0.25;
	int checking = 0; /* polling the inactive parameters */
	while (rc == 0 && isfinite(fx)) {
		if (frac < opt->minStep) {
			int inactive = 0;
			for (int p = 0; p < np; ++p) inactive += !active[p] && b->xHi[p] > b->xLo[p];
			if (!inactive) break;
			checking = 1;
			frac = 0.25;
		}
		long budget = opt->maxRuns > 0 ? opt->maxRuns : SS_WC_RUNS_PER_ACTIVE * (long)q->activeParams;
		long n = 0;
		for (int p = 0; p < np; ++p) {
			double range = b->xHi[p] - b->xLo[p];
			if (!(range > 0) || (checking ? active[p] : !active[p])) continue;
			for (int dir = -1; dir <= 1; dir += 2) {
				double t = x[p] + dir * frac * range;
				if (t < b->xLo[p]) t = b->xLo[p];
				if (t > b->xHi[p]) t = b->xHi[p];
				if (t == x[p]) continue;
				memcpy(polls + (size_t)n * np, x, (size_t)np * sizeof *x);
				polls[(size_t)n * np + p] = t;
				pollParam[n++] = p;
			}
		}
		if (n == 0) break;
		long ran = 0;
		int got = evalPoints(b, polls, n, r, q->searchRuns, budget, pollMargin, pollValue, &ran);
		if (got < 0) rc = -1;
		if (got != 0) break; /* out of memory, or the budget is spent */
		q->searchRuns += ran;
		/* an improvement must beat integration noise: 1e-10 of the margin's scale */
		double eps = 1e-10 * fmax(fabs(fx), fabs(q->nominalMargin));
		long best = -1;
		double fBest = fx - eps;
		for (int p = 0; p < np; ++p) bestPoll[p] = -1;
		for (long i = 0; i < n; ++i) {
			pollKey[i] = key(pollMargin[i]);
			int p = pollParam[i];
			if (pollKey[i] < fx - eps && (bestPoll[p] < 0 || pollKey[i] < pollKey[bestPoll[p]])) bestPoll[p] = (int)i;
			if (pollKey[i] < fBest) {
				fBest = pollKey[i];
				best = i;
			}
		}
		if (best < 0) {
			if (checking) break; /* no inactive parameter matters here either */
			frac *= 0.5;
			continue;
		}
		if (checking) {
			for (int p = 0; p < np; ++p)
				if (bestPoll[p] >= 0 && !active[p]) {
					active[p] = 1;
					++q->activeParams;
				}
			checking = 0;
		}
		double bestValue = pollValue[best], bestMargin = pollMargin[best];
		double *next = polls + (size_t)best * np; /* the batch's point array stays valid */
		double *combined = polls + (size_t)n * np;
		int moved = 0;
		memcpy(combined, x, (size_t)np * sizeof *x);
		for (int p = 0; p < np; ++p)
			if (bestPoll[p] >= 0) {
				combined[p] = polls[(size_t)bestPoll[p] * np + p];
				++moved;
			}
		double cv, cm;
		if (moved > 1 && (got = evalPoints(b, combined, 1, r, q->searchRuns, budget, &cm, &cv, &ran)) <= 0) {
			if (got < 0) {
				rc = -1;
				break;
			}
			q->searchRuns += ran;
			if (key(cm) < fBest) {
				next = combined;
				bestMargin = cm;
				bestValue = cv;
			}
		}
		for (int p = 0; p < np; ++p) moveDir[p] = next[p] > x[p] ? 1 : next[p] < x[p] ? -1 : 0;
		memcpy(x, next, (size_t)np * sizeof *x);
		fx = key(bestMargin);
		q->worstMargin = bestMargin;
		q->worstValue = bestValue;
		++q->improvements;
		/* The pattern move (Hooke & Jeeves 1961): the same move again, one run, as long as
		 * it improves; a poll round costs one run per direction of every active parameter,
		 * and the margin often keeps falling the same way until a bound (paper_cold's
		 * clearance: five rounds of 29 runs moved one parameter one more step each). The
		 * coordinates are those a poll would have (x + dir frac range, clamped). */
		for (;;) {
			int any = 0;
			memcpy(trial, x, (size_t)np * sizeof *x);
			for (int p = 0; p < np; ++p) {
				if (!moveDir[p]) continue;
				double range = b->xHi[p] - b->xLo[p];
				double t = x[p] + moveDir[p] * frac * range;
				if (t < b->xLo[p]) t = b->xLo[p];
				if (t > b->xHi[p]) t = b->xHi[p];
				if (t != x[p]) trial[p] = t, any = 1;
			}
			if (!any) break;
			double tv, tm;
			got = evalPoints(b, trial, 1, r, q->searchRuns, budget, &tm, &tv, &ran);
			if (got < 0) rc = -1;
			if (got != 0) break;
			q->searchRuns += ran;
			double teps = 1e-10 * fmax(fabs(fx), fabs(q->nominalMargin));
			if (!(key(tm) < fx - teps)) break;
			memcpy(x, trial, (size_t)np * sizeof *x);
			fx = key(tm);
			q->worstMargin = tm;
			q->worstValue = tv;
			++q->improvements;
			++q->patternMoves;
		}
	}
	free(polls), free(pollParam), free(bestPoll), free(pollKey), free(trial), free(moveDir), free(pollMargin),
	    free(pollValue);
	toT(b, x, q->worstT);
	return rc;
}

/* The sigma level where the margin crosses zero along the worst direction: margin(0) >= 0
 * (the nominal), margin(1) < 0 (the worst case); 14 halvings: the level to 1e-4 of K.
 * -1: out of memory. */
static int bisectFailure(Batch *b, int r)
{
	ssWcResult *res = b->res;
	ssWcRequirement *q = &res->req[r];
	int np = res->paramCount;
	double *t = zcalloc((size_t)np, sizeof *t);
	if (!t) return -1;
	const double *xWorst = b->xWorst + (size_t)r * np;
	double lo = 0.0, hi = 1.0;
	for (int it = 0; it < 14; ++it) {
		double mid = 0.5 * (lo + hi);
		for (int p = 0; p < np; ++p) t[p] = mid * xWorst[p];
		if (batchRun(b, t, 1) != 0) {
			free(t);
			return -1;
		}
		q->searchRuns += 1;
		double m = marginOf(b, 0, r, NULL);
		if (isnan(m) || m >= 0) lo = mid;
		else hi = mid;
	}
	double reach = 0.0; /* the largest excursion of any parameter, in its sd */
	for (int p = 0; p < np; ++p) reach = fmax(reach, fabs(q->worstT[p]));
	q->failSigma = hi * reach;
	free(t);
	return 0;
}

int ssWc_Compute(const ssScenario *s, const ssWcOptions *opt, ssWcResult *res, ssDiag *diag)
{
	memset(res, 0, sizeof *res);
	ssWcOptions def;
	ssWc_DefaultOptions(&def);
	if (!opt) opt = &def;
	res->sigma = opt->sigma;
	if (s->requirementCount == 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, "requirements",
		           "no requirement: a worst case needs a requirement to be worst for");
		return -1;
	}
	res->paramCount = ssSens_Params(s, &res->params);
	if (res->paramCount < 0) {
		res->paramCount = 0;
		ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, NULL, "out of memory (the parameter list)");
		return -2;
	}
	int np = res->paramCount, nr = s->requirementCount;
	if (np == 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, NULL,
		           "no dispersed parameter: nothing to combine into a worst case");
		return -1;
	}
	ssStdNormalMap map;
	if (ssStdNormal_Build(s, &map, diag) != 0) return -2; /* its only failure: out of memory (diag) */
	int rc = 0;
	const char *what = "the search's tables";
	res->tLo = zcalloc((size_t)np, sizeof(double));
	res->tHi = zcalloc((size_t)np, sizeof(double));
	res->req = zcalloc((size_t)nr, sizeof *res->req);
	Batch b;
	memset(&b, 0, sizeof b);
	b.s = s;
	b.res = res;
	b.map = &map;
	b.xLo = zcalloc((size_t)np, sizeof(double));
	b.xHi = zcalloc((size_t)np, sizeof(double));
	b.u = zcalloc((size_t)map.dim, sizeof(double));
	b.t = zcalloc((size_t)np, sizeof(double));
	b.xCorner = zcalloc((size_t)nr * np, sizeof(double));
	b.xWorst = zcalloc((size_t)nr * np, sizeof(double));
	b.active = zcalloc((size_t)nr * np, 1);
	b.cacheX = zcalloc((size_t)WC_CACHE * np, sizeof(double));
	b.cacheReq = zcalloc((size_t)WC_CACHE * nr, sizeof(double));
	b.cacheFailed = zcalloc(WC_CACHE, 1);
	b.missX = zcalloc((size_t)(2 * np + 1) * np, sizeof(double));
	b.missOf = zcalloc((size_t)(2 * np + 1), sizeof(long));
	double *t = zcalloc((size_t)(2 * np + nr + 1) * np, sizeof *t);
	if (!res->tLo || !res->tHi || !res->req || !b.xLo || !b.xHi || !b.u || !b.t || !b.xCorner || !b.xWorst ||
	    !b.active || !b.cacheX || !b.cacheReq || !b.cacheFailed || !b.missX || !b.missOf || !t)
		goto outOfMemory;
	for (int p = 0; p < np; ++p) paramRange(s, &res->params[p], opt->sigma, &res->tLo[p], &res->tHi[p]);
	res->requirementCount = nr;
	for (int r = 0; r < nr; ++r) {
		res->req[r].cornerT = zcalloc((size_t)np, sizeof(double));
		res->req[r].worstT = zcalloc((size_t)np, sizeof(double));
		res->req[r].worstValues = zcalloc((size_t)s->dispersionCount, sizeof(double));
		res->req[r].failSigma = NAN;
		if (!res->req[r].cornerT || !res->req[r].worstT || !res->req[r].worstValues) goto outOfMemory;
	}
	for (int p = 0; p < np; ++p) {
		int k = res->params[p].first;
		if (map.groupOf[k] < 0) { /* its own t */
			b.xLo[p] = res->tLo[p];
			b.xHi[p] = res->tHi[p];
		} else if (map.variableOf[k] >= 0) { /* its group variable: +-K in that normal */
			const ssDispersion *d = &s->dispersions[k];
			double lim = opt->sigma > 0 ? opt->sigma : d->tol / ssSens_Sd(d);
			b.xLo[p] = -lim;
			b.xHi[p] = lim;
		} /* else determined by the group's other members: no variable, range 0 */
	}
	what = "the runs' values and outcomes";
	/* the nominal point */
	if (batchRun(&b, t, 1) != 0) goto outOfMemory;
	if (b.failed[0]) {
		rc = 1;
		goto done;
	}
	for (int r = 0; r < nr; ++r) res->req[r].nominalMargin = marginOf(&b, 0, r, &res->req[r].nominalValue);
	/* each variable alone at both ends of its range */
	for (int p = 0; p < np; ++p) {
		t[(size_t)(2 * p) * np + p] = b.xLo[p];
		t[(size_t)(2 * p + 1) * np + p] = b.xHi[p];
	}
	if (batchRun(&b, t, 2L * np) != 0) goto outOfMemory;
	for (int r = 0; r < nr; ++r) {
		ssWcRequirement *q = &res->req[r];
		double k0 = key(q->nominalMargin), largest = 0.0;
		double *xc = b.xCorner + (size_t)r * np;
		char *active = b.active + (size_t)r * np;
		for (int p = 0; p < np; ++p) {
			double kLo = key(marginOf(&b, 2 * p, r, NULL)), kHi = key(marginOf(&b, 2 * p + 1, r, NULL));
			/* the adverse end; the nominal when both ends are better (the margin is least
			 * inside the range) or the parameter changes nothing */
			xc[p] = kLo < kHi && kLo < k0 ? b.xLo[p] : kHi <= kLo && kHi < k0 ? b.xHi[p] : 0.0;
			double effect = fmax(fabs(kLo - k0), fabs(kHi - k0)); /* inf or NaN: not applicable */
			largest = isfinite(effect) ? fmax(largest, effect) : largest;
		}
		/* the search moves only the variables that matter to this requirement: an effect
		 * alone of at least SS_WC_ACTIVE_FRACTION of the largest one (or one that makes the
		 * requirement not applicable); the others stay at their corner end */
		for (int p = 0; p < np; ++p) {
			double kLo = key(marginOf(&b, 2 * p, r, NULL)), kHi = key(marginOf(&b, 2 * p + 1, r, NULL));
			double effect = fmax(fabs(kLo - k0), fabs(kHi - k0));
			active[p] = !isfinite(effect) || effect >= SS_WC_ACTIVE_FRACTION * largest;
			if (!(b.xHi[p] > b.xLo[p])) active[p] = 0;
			q->activeParams += active[p];
		}
	}
	/* the corners */
	for (int r = 0; r < nr; ++r) {
		memcpy(t + (size_t)r * np, b.xCorner + (size_t)r * np, (size_t)np * sizeof *t);
		toT(&b, b.xCorner + (size_t)r * np, res->req[r].cornerT);
	}
	if (batchRun(&b, t, nr) != 0) goto outOfMemory;
	for (int r = 0; r < nr; ++r) res->req[r].cornerMargin = marginOf(&b, r, r, &res->req[r].cornerValue);
	for (int r = 0; r < nr; ++r) {
		ssWcRequirement *q = &res->req[r];
		what = "the local search";
		if (localSearch(&b, r, opt) != 0) goto outOfMemory;
		if (!isnan(q->nominalMargin) && q->nominalMargin < 0) {
			q->verdict = SS_WC_FAILS_NOMINAL;
			q->failSigma = 0.0;
		} else if (isnan(q->worstMargin)) {
			q->verdict = SS_WC_UNDEFINED;
		} else if (q->worstMargin < 0) {
			q->verdict = SS_WC_FAILS_WORST;
			what = "the bisection of the failing sigma level";
			if (bisectFailure(&b, r) != 0) goto outOfMemory;
		} else {
			q->verdict = SS_WC_PASSES;
		}
		fillValues(s, res, q->worstT, q->worstValues);
	}
	goto done;
outOfMemory:
	ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, NULL, "out of memory (%s)", what);
	rc = -2;
done:
	free(b.xLo), free(b.xHi), free(b.u), free(b.t), free(b.xCorner), free(b.xWorst), free(b.active);
	free(b.cacheX), free(b.cacheReq), free(b.cacheFailed), free(b.missX), free(b.missOf);
	ssStdNormal_Free(&map);
	free(t), free(b.values), free(b.outcomes), free(b.reqValues), free(b.failed);
	return rc;
}

/* ---- output -------------------------------------------------------------------------- */

static const char *reqUnit(const ssRequirement *q, double *scale)
{
	if (q->unit[0] && q->unitScale > 0) {
		*scale = q->unitScale;
		return q->unit;
	}
	*scale = 1.0;
	return ssMc_RequirementSiUnit(q);
}

static void num(FILE *fp, double v)
{
	if (isfinite(v)) fprintf(fp, "%.17g", v);
}

static int tightest(const ssScenario *s, const ssWcResult *res)
{
	int best = 0;
	double bestRel = HUGE_VAL;
	for (int r = 0; r < res->requirementCount; ++r) {
		double lim = fabs(s->requirements[r].limit);
		double m = key(res->req[r].worstMargin);
		double rel = lim > 0 ? m / lim : m;
		if (rel < bestRel) {
			bestRel = rel;
			best = r;
		}
	}
	return best;
}

int ssWc_Write(const ssScenario *s, const ssWcResult *res, const char *dir)
{
	char *path = ssPathJoin(dir, "worstcase.csv");
	ssAtomicFile af;
	FILE *fp = path ? ssAtomic_Open(&af, path) : NULL;
	free(path);
	if (!fp) return -1;
	fprintf(fp, "requirement,unit,limit,nominal_value,nominal_margin,corner_value,corner_margin,"
	            "worst_value,worst_margin,search_moved,verdict,fail_sigma,search_runs,active_params,case_file\n");
	for (int r = 0; r < res->requirementCount; ++r) {
		const ssRequirement *q = &s->requirements[r];
		const ssWcRequirement *w = &res->req[r];
		char stem[128];
		ssAna_Stem(stem, sizeof stem, q->name);
		fprintf(fp, "%s,%s,", q->name, ssMc_RequirementSiUnit(q));
		num(fp, q->limit);
		fputc(',', fp), num(fp, w->nominalValue);
		fputc(',', fp), num(fp, w->nominalMargin);
		fputc(',', fp), num(fp, w->cornerValue);
		fputc(',', fp), num(fp, w->cornerMargin);
		fputc(',', fp), num(fp, w->worstValue);
		fputc(',', fp), num(fp, w->worstMargin);
		fputc(',', fp), num(fp, w->worstMargin - w->cornerMargin);
		fprintf(fp, ",%s,", ssWc_VerdictName(w->verdict));
		num(fp, w->failSigma);
		fprintf(fp, ",%ld,%d,worstcase_%s.yaml\n", w->searchRuns, w->activeParams, stem);
	}
	if (ferror(fp)) {
		ssAtomic_Abort(&af);
		return -1;
	}
	if (ssAtomic_Commit(&af) != 0) return -1;

	path = ssPathJoin(dir, "worstcase_params.csv");
	fp = path ? ssAtomic_Open(&af, path) : NULL;
	free(path);
	if (!fp) return -1;
	fprintf(fp, "requirement,parameter,unit,nominal,range_lo_sd,range_hi_sd,corner_sd,worst_sd,worst_value\n");
	for (int r = 0; r < res->requirementCount; ++r)
		for (int p = 0; p < res->paramCount; ++p) {
			const ssSensParam *par = &res->params[p];
			const ssDispersion *d = &s->dispersions[par->first];
			char name[256];
			ssSens_ParamName(s, par, name, sizeof name);
			fprintf(fp, "%s,%s,%s,", s->requirements[r].name, name, d->siUnit ? d->siUnit : "1");
			num(fp, d->nominal);
			fputc(',', fp), num(fp, res->tLo[p]);
			fputc(',', fp), num(fp, res->tHi[p]);
			fputc(',', fp), num(fp, res->req[r].cornerT[p]);
			fputc(',', fp), num(fp, res->req[r].worstT[p]);
			fputc(',', fp), num(fp, res->req[r].worstValues[par->first]);
			fputc('\n', fp);
		}
	if (ferror(fp)) {
		ssAtomic_Abort(&af);
		return -1;
	}
	if (ssAtomic_Commit(&af) != 0) return -1;

	int tight = tightest(s, res);
	for (int r = 0; r < res->requirementCount; ++r) {
		const ssRequirement *q = &s->requirements[r];
		const ssWcRequirement *w = &res->req[r];
		char stem[128], file[160], comment[600];
		ssAna_Stem(stem, sizeof stem, q->name);
		double us;
		const char *u = reqUnit(q, &us);
		snprintf(comment, sizeof comment,
		         "worst case of requirement %s within %s: value %.17g %s (%.6g %s), margin %.6g %s, %s",
		         q->name, res->sigma > 0 ? "the --sigma range" : "the scenario's tolerances", w->worstValue,
		         ssMc_RequirementSiUnit(q), w->worstValue / us, u, w->worstMargin / us, u,
		         ssWc_VerdictName(w->verdict));
		for (int twice = 0; twice < (r == tight ? 2 : 1); ++twice) {
			if (twice)
				snprintf(file, sizeof file, "worstcase.yaml");
			else
				snprintf(file, sizeof file, "worstcase_%s.yaml", stem);
			path = ssPathJoin(dir, file);
			int rc = path ? ssCase_Write(path, s, w->worstValues, comment) : -1;
			free(path);
			if (rc != 0) return -1;
		}
	}
	return 0;
}

int ssWc_Print(const ssScenario *s, const ssWcResult *res, const char *dir, FILE *out)
{
	for (int r = 0; r < res->requirementCount; ++r) {
		const ssRequirement *q = &s->requirements[r];
		const ssWcRequirement *w = &res->req[r];
		double us;
		const char *u = reqUnit(q, &us);
		char stem[128];
		ssAna_Stem(stem, sizeof stem, q->name);
		fprintf(out, "\n%s (limit %.6g %s): %s\n", q->name, q->limit / us, u, ssWc_VerdictName(w->verdict));
		fprintf(out, "  %-34s %14s %14s\n", "", "value", "margin");
		fprintf(out, "  %-34s %14.6g %14.6g %s\n", "nominal", w->nominalValue / us, w->nominalMargin / us, u);
		fprintf(out, "  %-34s %14.6g %14.6g %s\n", "sign-stacked corner", w->cornerValue / us, w->cornerMargin / us, u);
		fprintf(out, "  %-34s %14.6g %14.6g %s  (local search over %d of %d parameters: %d moves, %d of them "
		             "pattern moves, %ld runs; %+.4g %s beyond the corner)\n",
		        "worst case found", w->worstValue / us, w->worstMargin / us, u, w->activeParams, res->paramCount,
		        w->improvements, w->patternMoves, w->searchRuns, (w->worstMargin - w->cornerMargin) / us, u);
		if (w->verdict == SS_WC_FAILS_WORST)
			fprintf(out, "  holds at the nominal point, fails at the worst case: starts to fail at %.3g sigma "
			             "(the largest parameter excursion at the first failing point along the worst "
			             "direction; an upper bound)\n", w->failSigma);
		else if (w->verdict == SS_WC_FAILS_NOMINAL)
			fprintf(out, "  fails at the nominal point already\n");
		/* the parameters that are not at their nominal, largest excursion first */
		int np = res->paramCount, shown = 0;
		char *done = zcalloc((size_t)np, 1);
		if (!done) return -1;
		for (;;) {
			int best = -1;
			for (int p = 0; p < np; ++p)
				if (!done[p] && w->worstT[p] != 0 && (best < 0 || fabs(w->worstT[p]) > fabs(w->worstT[best]))) best = p;
			if (best < 0) break;
			done[best] = 1;
			if (shown++ == 12) {
				int left = 1;
				for (int p = 0; p < np; ++p) left += !done[p] && w->worstT[p] != 0;
				fprintf(out, "    ... and %d more (worstcase_params.csv)\n", left);
				break;
			}
			const ssSensParam *par = &res->params[best];
			const ssDispersion *d = &s->dispersions[par->first];
			char name[256];
			ssSens_ParamName(s, par, name, sizeof name);
			double ps = d->unitScale > 0 ? d->unitScale : 1.0;
			const char *pu = d->unit[0] ? d->unit : (d->siUnit ? d->siUnit : "1");
			fprintf(out, "    %-44s %14.6g %-10s (nominal %.6g, %+.3g sd%s)\n", name,
			        w->worstValues[par->first] / ps, pu, d->nominal / ps, w->worstT[best],
			        w->worstT[best] != w->cornerT[best] ? ", moved by the search" : "");
		}
		free(done);
		fprintf(out, "  replay: stagesep run %s --case %s/worstcase_%s.yaml\n", s->path ? s->path : "SCENARIO",
		        dir, stem);
	}
	return 0;
}

void ssWc_Free(ssWcResult *res)
{
	for (int r = 0; res->req && r < res->requirementCount; ++r) {
		free(res->req[r].cornerT);
		free(res->req[r].worstT);
		free(res->req[r].worstValues);
	}
	free(res->req);
	ssSens_FreeParams(res->params, res->paramCount);
	free(res->tLo);
	free(res->tHi);
	memset(res, 0, sizeof *res);
}
