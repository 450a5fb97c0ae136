/* stagesep rare on a scenario: the requirement's margin as the limit state, the journal,
 * the outputs (rare_scenario.h, docs/rare_events.md). */
#include "analysis/rare_scenario.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "mc/mc.h"
#include "mc/stdnormal.h"
#include "report/plot.h"
#include "report/report.h"
#include "sim/sim.h"
#include "util/fsutil.h"
#include "util/grow.h"
#include "util/json.h"

/* ---- interruption ------------------------------------------------------------------- */

/* The campaigns' flag, ssMc_InterruptSignal(), never reset here: a Ctrl-C that came before
 * this call (during an earlier analysis or campaign of the command) stops it too, and under
 * mpirun ssMc_RunPoints then skips the exchange with the signalled serving ranks. */

/* ---- the journal of evaluated points (samples.csv), kept for --resume ----------------- */

typedef struct Entry {
	ssRareTag tag;
	double g;
	double *u;
	int used;
} Entry;

typedef struct Journal {
	Entry *items;
	long count;
	size_t capacity;
	long *slots;   /* open addressing on the tag: index + 1, 0 empty */
	long slotCount;
} Journal;

static uint64_t tagHash(const ssRareTag *t)
{
	uint64_t h = 0xcbf29ce484222325ull;
	uint64_t parts[4] = {(uint64_t)(unsigned char)t->method, (uint64_t)t->level, (uint64_t)t->chain,
	                     (uint64_t)t->step};
	for (int i = 0; i < 4; ++i) {
		h ^= parts[i];
		h *= 0x100000001b3ull;
		h ^= h >> 29;
	}
	return h;
}

static int sameTag(const ssRareTag *a, const ssRareTag *b)
{
	return a->method == b->method && a->level == b->level && a->chain == b->chain && a->step == b->step;
}

static int journalIndex(Journal *j)
{
	free(j->slots);
	j->slotCount = 16;
	while (j->slotCount < 2 * j->count + 16) j->slotCount *= 2;
	j->slots = calloc((size_t)j->slotCount, sizeof *j->slots);
	if (!j->slots) return -1;
	for (long i = 0; i < j->count; ++i) {
		uint64_t h = tagHash(&j->items[i].tag) & (uint64_t)(j->slotCount - 1);
		while (j->slots[h]) h = (h + 1) & (uint64_t)(j->slotCount - 1);
		j->slots[h] = i + 1;
	}
	return 0;
}

static Entry *journalFind(const Journal *j, const ssRareTag *t)
{
	if (!j->slots) return NULL;
	uint64_t h = tagHash(t) & (uint64_t)(j->slotCount - 1);
	while (j->slots[h]) {
		Entry *e = &j->items[j->slots[h] - 1];
		if (sameTag(&e->tag, t)) return e;
		h = (h + 1) & (uint64_t)(j->slotCount - 1);
	}
	return NULL;
}

static void journalFree(Journal *j)
{
	for (long i = 0; i < j->count; ++i) free(j->items[i].u);
	free(j->items);
	free(j->slots);
	memset(j, 0, sizeof *j);
}

/* Reads samples.csv rows back: method,level,chain,step,status,margin,u..., values.... */
static int journalRead(Journal *j, const char *path, int dim, ssDiag *diag)
{
	size_t size = 0;
	char *text = ssReadFile(path, &size);
	if (!text) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path, 0, 0, NULL, "--resume: cannot read the journal: %s",
		           strerror(errno));
		return -1;
	}
	char *line = strchr(text, '\n'); /* after the header */
	int lineNo = 1;
	while (line && *++line) {
		++lineNo;
		char *end = strchr(line, '\n');
		if (!end) break; /* a torn last line (killed mid-write): that run is redone */
		*end = 0;
		Entry e;
		memset(&e, 0, sizeof e);
		char *p = line;
		e.tag.method = *p;
		p = strchr(p, ',');
		int ok = p != NULL;
		if (ok) e.tag.level = (int)strtol(p + 1, &p, 10);
		if (ok && *p == ',') e.tag.chain = strtol(p + 1, &p, 10); else ok = 0;
		if (ok && *p == ',') e.tag.step = strtol(p + 1, &p, 10); else ok = 0;
		if (ok && *p == ',') p = strchr(p + 1, ','); else ok = 0; /* status */
		if (ok && p) e.g = strtod(p + 1, &p); else ok = 0;
		e.u = ok ? malloc((size_t)dim * sizeof *e.u) : NULL;
		for (int k = 0; ok && k < dim; ++k) {
			if (*p != ',' || !e.u) {
				ok = 0;
				break;
			}
			e.u[k] = strtod(p + 1, &p);
		}
		if (!ok) {
			free(e.u);
			ssDiag_Add(diag, SS_DIAG_ERROR, path, lineNo, 1, NULL,
			           "--resume: unreadable journal row (expected method,level,chain,step,status,"
			           "margin and %d coordinates)", dim);
			free(text);
			return -1;
		}
		if (SS_GROW_SIZE(j->items, j->capacity, (size_t)j->count + 1, 1024) != 0) {
			free(e.u);
			free(text);
			return -1;
		}
		j->items[j->count++] = e;
		line = end;
	}
	free(text);
	return journalIndex(j);
}

/* ---- the limit state ------------------------------------------------------------------- */

typedef struct Ctx {
	const ssScenario *s;
	ssStdNormalMap map;
	int requirement;
	FILE *samples;
	Journal journal;
	long reused;
	long done;
	int progress;
	const ssMessageLog *log;
	int jobs;
	double *values, *outcomes;
	char journalError[256];
} Ctx;

static void writeRow(Ctx *c, const ssRareTag *t, const char *status, double g, const double *u,
                     const double *values)
{
	FILE *f = c->samples;
	fprintf(f, "%c,%d,%ld,%ld,%s,%.17g", t->method, t->level, t->chain, t->step, status, g);
	for (int k = 0; k < c->map.dim; ++k) fprintf(f, ",%.17g", u[k]);
	for (int k = 0; k < c->s->dispersionCount; ++k) fprintf(f, ",%.17g", values[k]);
	fputc('\n', f);
}

/* g of a run: the requirement's margin (SI); NaN for a failed run, +inf where the
 * requirement does not apply (a coning limit on bodies that never spun: it holds) */
static double outcomeMargin(const ssRunOutcome *out, int r)
{
	if (out->status != SS_RUN_OK || r >= out->requirementCount) return NAN;
	if (!out->requirementApplicable[r]) return HUGE_VAL;
	return out->requirementMargin[r];
}

/* g of one point, run in this process */
static double margin(Ctx *c, const double *u, const char **status)
{
	ssStdNormal_ToValues(&c->map, u, c->values);
	ssRunOutcome *out = calloc(1, sizeof *out);
	if (!out) {
		*status = "failed";
		return NAN;
	}
	int failed = ssMc_RunAtValues(c->s, c->values, out, c->outcomes);
	double g = failed ? NAN : outcomeMargin(out, c->requirement);
	*status = "";
	free(out);
	return g;
}

static const char *statusOf(double g)
{
	return isnan(g) ? "failed" : (isinf(g) && g > 0.0 ? "n/a" : (g < 0.0 ? "fail" : "pass"));
}

/* The points of a batch not in the journal, run over the campaign's workers and MPI ranks
 * (ssMc_RunPoints: each result is that of ssMc_RunAtValues in this process, bit for bit).
 * Returns 0, or 1 when interrupted or the workers could not run (c->journalError). */
static int evaluatePoints(Ctx *c, int count, int dim, const double *u, const int *todo,
                          double *g, unsigned char *got)
{
	int nd = c->s->dispersionCount;
	double *values = malloc((size_t)count * (size_t)(nd > 0 ? nd : 1) * sizeof *values);
	double *outcomes = malloc((size_t)count * (size_t)(ssMc_OutcomeCount(c->s) + 1) * sizeof *outcomes);
	ssRunOutcome *runs = calloc((size_t)count, sizeof *runs);
	int rc = 0;
	if (!values || !outcomes || !runs) {
		snprintf(c->journalError, sizeof c->journalError, "out of memory");
		rc = 1;
		goto done;
	}
	for (int t = 0; t < count; ++t)
		ssStdNormal_ToValues(&c->map, &u[(size_t)todo[t] * (size_t)dim], &values[(size_t)t * (size_t)nd]);
	ssMcPointsOptions po;
	ssMc_DefaultPointsOptions(&po);
	po.jobs = c->jobs;
	po.runTimeout = c->s->mcRunTimeout;
	ssDiag d;
	ssDiag_Init(&d);
	long failed = ssMc_RunPoints(c->s, values, count, &po, runs, outcomes, &d);
	if (failed < 0 && ssMc_InterruptSignal()) {
		rc = 1; /* under mpirun the signalled ranks stopped the batch: none of it is kept */
	} else if (failed < 0) {
		snprintf(c->journalError, sizeof c->journalError, "the workers could not run: %s",
		         d.count > 0 ? d.items[0].message : "?");
		rc = 1;
	} else {
		/* the workers ignore SIGINT (the driver decides), so a batch finishes whole and its
		 * runs are results even when the signal came meanwhile: they go to the journal,
		 * then the analysis stops */
		for (int t = 0; t < count; ++t) {
			g[todo[t]] = outcomeMargin(&runs[t], c->requirement);
			got[t] = 1;
		}
		if (ssMc_InterruptSignal()) rc = 1;
	}
	ssDiag_Free(&d);
done:
	free(values);
	free(outcomes);
	free(runs);
	return rc;
}

static int limitState(void *ctx, int count, int dim, const double *u, const ssRareTag *tags,
                      double *g)
{
	Ctx *c = ctx;
	if (ssMc_InterruptSignal()) return 1; /* no new batch after a Ctrl-C */
	int *todo = malloc((size_t)count * sizeof *todo);
	unsigned char *got = calloc((size_t)count + 1, 1);
	if (!todo || !got) {
		free(todo);
		free(got);
		return 1;
	}
	int n = 0;
	for (int i = 0; i < count; ++i) {
		const double *x = &u[(size_t)i * (size_t)dim];
		Entry *e = journalFind(&c->journal, &tags[i]);
		if (e) {
			if (memcmp(e->u, x, (size_t)dim * sizeof *x) != 0) {
				snprintf(c->journalError, sizeof c->journalError,
				         "--resume: the journal's point %c/%d/%ld/%ld is not the one this analysis "
				         "asks for (another seed, method, -n or scenario?)",
				         tags[i].method, tags[i].level, tags[i].chain, tags[i].step);
				free(todo);
				free(got);
				return 1;
			}
			g[i] = e->g;
			e->used = 1;
			++c->reused;
			continue;
		}
		todo[n++] = i;
	}
	int rc = 0;
	if ((c->jobs > 1 || ssMc_DistributedRanks() > 1) && n > 1) {
		rc = evaluatePoints(c, n, dim, u, todo, g, got);
	} else {
		for (int t = 0; t < n && !rc; ++t) {
			if (ssMc_InterruptSignal()) rc = 1;
			else {
				const char *status;
				g[todo[t]] = margin(c, &u[(size_t)todo[t] * (size_t)dim], &status);
				got[t] = 1;
			}
		}
	}
	/* every finished run goes to the journal, also when interrupted */
	for (int t = 0; t < n; ++t)
		if (got[t]) {
			int i = todo[t];
			ssStdNormal_ToValues(&c->map, &u[(size_t)i * (size_t)dim], c->values);
			writeRow(c, &tags[i], statusOf(g[i]), g[i], &u[(size_t)i * (size_t)dim], c->values);
			++c->done;
		}
	free(todo);
	free(got);
	fflush(c->samples);
	if (c->progress)
		ssMessage_Send(c->log, SS_MESSAGE_PROGRESS, "%ld runs (%ld from the journal)", c->done, c->reused);
	return rc;
}

/* ---- outputs ---------------------------------------------------------------------------- */

static const char *marginUnit(const ssRequirement *q, double *scale)
{
	if (q->unit[0] && q->unitScale > 0.0) {
		*scale = q->unitScale;
		return q->unit;
	}
	*scale = 1.0;
	return ssMc_RequirementSiUnit(q);
}

/* 95 % interval of a positive estimate with coefficient of variation cov, lognormal */
static void band(double p, double cov, double *lo, double *hi)
{
	if (!(p > 0.0) || !isfinite(cov)) {
		*lo = *hi = NAN;
		return;
	}
	double s = sqrt(log(1.0 + cov * cov));
	*lo = p * exp(-1.96 * s);
	*hi = p * exp(1.96 * s);
}

static const char *methodLong(ssRareMethod m)
{
	switch (m) {
	case SS_RARE_SUBSET: return "subset simulation";
	case SS_RARE_FORM: return "FORM";
	case SS_RARE_IS: return "importance sampling at the FORM design point";
	}
	return "?";
}

static void makeVerdict(ssRareScenarioResult *res)
{
	const ssRareResult *e = &res->estimate;
	if (e->method == SS_RARE_FORM)
		snprintf(res->verdict, sizeof res->verdict,
		         "P(fail) = %.2g (FORM, beta = %.3g, %ld runs; no sampling error: an "
		         "approximation that is exact only for a linear margin in u)%s",
		         e->pForm, e->beta, e->runs, e->converged ? "" : " [FORM did not converge]");
	else if (e->failures == 0 || !(e->probability > 0.0))
		snprintf(res->verdict, sizeof res->verdict,
		         "no failure found in %ld runs (%s): P(fail) not estimated", e->runs,
		         methodLong(e->method));
	else
		snprintf(res->verdict, sizeof res->verdict, "P(fail) = %.2g, CoV %.2f, %ld runs, %s%s",
		         e->probability, e->cov, e->runs, methodLong(e->method),
		         e->converged ? "" : " [not converged: see message]");
}

/* Plain Monte Carlo runs for the same CoV: (1 - P) / (P cov^2). */
static double plainRuns(double p, double cov)
{
	return p > 0.0 && cov > 0.0 && isfinite(cov) ? (1.0 - p) / (p * cov * cov) : NAN;
}

static int writeJson(const ssScenario *s, const Ctx *c, const ssRareScenarioOptions *opt,
                     const ssRareScenarioResult *res, const char *path)
{
	const ssRareResult *e = &res->estimate;
	const ssRequirement *q = &s->requirements[res->requirement];
	double scale;
	const char *unit = marginUnit(q, &scale);
	ssJson *j = ssJson_Create();
	if (!j) return -1;
	ssJsonNode *root = ssJson_Object(j);
	ssJson_SetString(j, root, "scenario", s->path);
	ssJson_SetString(j, root, "scenario_sha256", s->hash);
	ssJson_SetString(j, root, "requirement", q->name);
	ssJson_SetString(j, root, "margin_unit", unit);
	ssJson_SetString(j, root, "method", ssRare_MethodName(e->method));
	ssJson_SetString(j, root, "verdict", res->verdict);
	ssJson_SetInt(j, root, "seed", (int64_t)opt->estimator.seed);
	ssJson_SetInt(j, root, "per_level", opt->estimator.perLevel);
	if (e->method == SS_RARE_SUBSET) ssJson_SetNumber(j, root, "p0", e->p0);
	ssJson_SetNumber(j, root, "probability", e->probability);
	ssJson_SetNumber(j, root, "cov", e->cov);
	double lo, hi;
	band(e->probability, e->cov, &lo, &hi);
	ssJsonNode *ci = ssJson_Array(j);
	ssJson_PushNumber(j, ci, lo);
	ssJson_PushNumber(j, ci, hi);
	ssJson_Set(j, root, "interval95_lognormal", ci);
	ssJson_SetInt(j, root, "runs", e->runs);
	ssJson_SetInt(j, root, "runs_from_journal", res->reusedRuns);
	ssJson_SetInt(j, root, "failed_runs", e->undefinedRuns);
	ssJson_SetInt(j, root, "failing_runs", e->failures);
	ssJson_SetNumber(j, root, "plain_mc_runs_for_same_cov", plainRuns(e->probability, e->cov));
	ssJson_SetBool(j, root, "converged", e->converged);
	ssJson_SetString(j, root, "message", e->message);
	ssJson_SetInt(j, root, "dimension", c->map.dim);
	if (e->method == SS_RARE_SUBSET) {
		ssJsonNode *lv = ssJson_Array(j);
		for (int l = 0; l < e->levelCount; ++l) {
			const ssRareLevel *L = &e->level[l];
			ssJsonNode *o = ssJson_Object(j);
			ssJson_SetInt(j, o, "level", l);
			ssJson_SetNumber(j, o, "threshold", L->threshold / scale);
			ssJson_SetNumber(j, o, "threshold_si", L->threshold);
			ssJson_SetNumber(j, o, "conditional", L->conditional);
			ssJson_SetNumber(j, o, "gamma", L->gamma);
			ssJson_SetNumber(j, o, "cov", L->cov);
			ssJson_SetNumber(j, o, "estimate", L->estimate);
			ssJson_SetNumber(j, o, "estimate_cov", L->estimateCov);
			ssJson_SetNumber(j, o, "acceptance", L->acceptance);
			ssJson_SetInt(j, o, "runs", L->runs);
			ssJson_Push(j, lv, o);
		}
		ssJson_Set(j, root, "levels", lv);
		ssJson_SetInt(j, root, "level_count", e->levelCount);
	}
	if (e->designPoint) {
		ssJsonNode *f = ssJson_Object(j);
		ssJson_SetNumber(j, f, "beta", e->beta);
		ssJson_SetNumber(j, f, "p_form", e->pForm);
		ssJson_SetNumber(j, f, "margin_nominal", e->gNominal / scale);
		ssJson_SetNumber(j, f, "margin_at_design_point", e->gDesign / scale);
		ssJson_SetInt(j, f, "iterations", e->iterations);
		ssJson_SetInt(j, f, "runs", e->formRuns);
		ssJson_SetBool(j, f, "converged", e->method == SS_RARE_FORM ? e->converged : isfinite(e->beta));
		double *values = calloc((size_t)s->dispersionCount + 1, sizeof *values);
		if (values) ssStdNormal_ToValues(&c->map, e->designPoint, values);
		ssJsonNode *dp = ssJson_Array(j);
		for (int v = 0; v < c->map.dim && values; ++v) {
			const ssDispersion *d = &s->dispersions[c->map.dispersionOf[v]];
			double us = d->unitScale > 0.0 ? d->unitScale : 1.0;
			ssJsonNode *o = ssJson_Object(j);
			ssJson_SetString(j, o, "parameter", d->path);
			ssJson_SetString(j, o, "unit", d->unit[0] ? d->unit : (d->siUnit ? d->siUnit : ""));
			ssJson_SetNumber(j, o, "value", values[c->map.dispersionOf[v]] / us);
			ssJson_SetNumber(j, o, "nominal", d->nominal / us);
			ssJson_SetNumber(j, o, "value_si", values[c->map.dispersionOf[v]]);
			ssJson_SetNumber(j, o, "u", e->designPoint[v]);
			ssJson_SetNumber(j, o, "alpha", e->alpha[v]);
			ssJson_SetNumber(j, o, "importance", e->alpha[v] * e->alpha[v]);
			ssJson_Push(j, dp, o);
		}
		free(values);
		ssJson_Set(j, f, "design_point", dp);
		ssJson_Set(j, root, "form", f);
	}
	if (e->method == SS_RARE_IS) {
		ssJsonNode *o = ssJson_Object(j);
		ssJson_SetNumber(j, o, "probability", e->probability);
		ssJson_SetNumber(j, o, "cov", e->cov);
		ssJson_SetInt(j, o, "runs", e->isRuns);
		ssJson_SetInt(j, o, "failing_runs", e->isFailures);
		ssJson_Set(j, root, "importance_sampling", o);
	}
	ssJson_SetRoot(j, root);
	int rc = ssJson_WriteFile(j, path);
	ssJson_Destroy(j);
	return rc;
}

static int writeLevels(const ssRareResult *e, const ssRequirement *q, const char *path)
{
	double scale;
	const char *unit = marginUnit(q, &scale);
	FILE *f = fopen(path, "w");
	if (!f) return -1;
	fprintf(f, "level,threshold[%s],estimate,cov,lower95,upper95,conditional,gamma,acceptance,runs\n", unit);
	for (int l = 0; l < e->levelCount; ++l) {
		const ssRareLevel *L = &e->level[l];
		double lo, hi;
		band(L->estimate, L->estimateCov, &lo, &hi);
		/* an undefined number is an empty field, as in runs.csv */
		double cols[8] = {L->threshold / scale, L->estimate, L->estimateCov, lo, hi, L->conditional,
		                  L->gamma, L->acceptance};
		fprintf(f, "%d", l);
		for (int k = 0; k < 8; ++k) {
			if (isfinite(cols[k])) fprintf(f, ",%.17g", cols[k]);
			else fputc(',', f);
		}
		fprintf(f, ",%ld\n", L->runs);
	}
	return fclose(f);
}

/* failures.csv: the journal's failing rows (margin < 0 or failed run), header kept */
static int writeFailures(const char *samplesPath, const char *path, char *exampleTag, size_t tagSize)
{
	size_t size = 0;
	char *text = ssReadFile(samplesPath, &size);
	if (!text) return -1;
	FILE *f = fopen(path, "w");
	if (!f) {
		free(text);
		return -1;
	}
	char *line = text;
	int first = 1, haveFailing = 0;
	while (line && *line) {
		char *end = strchr(line, '\n');
		if (!end) break;
		*end = 0;
		/* the fifth field is the status */
		const char *p = line;
		for (int k = 0; k < 4 && p; ++k) p = strchr(p + 1, ',');
		int failing = p && (!strncmp(p + 1, "fail,", 5) || !strncmp(p + 1, "failed,", 7));
		if (first || failing) fprintf(f, "%s\n", line);
		/* the tag (four fields) of the first failing run, else of the first run */
		if (!first && p && !haveFailing && (failing || !exampleTag[0])) {
			snprintf(exampleTag, tagSize, "%.*s", (int)(p - line), line);
			haveFailing = failing;
		}
		first = 0;
		line = end + 1;
	}
	free(text);
	return fclose(f);
}

/* figures/rare_levels.gp (subset simulation) and report.md, as `stagesep plot DIR` writes
 * them from the files (report/rareplot.c): rendered when opt->render; a missing gnuplot or a
 * figure that does not render costs the picture, not the analysis (a warning) */
static int writePlotAndReport(const char *dir, const ssRareScenarioOptions *opt, ssRareScenarioResult *res,
                              ssDiag *diag)
{
	ssPlotOptions po = ssDefaultPlotOptions();
	po.render = opt->render;
	char *report = ssPathJoin(dir, "report.md");
	if (report) unlink(report); /* an earlier analysis' report must not pass for this one's */
	ssFigureList figs;
	memset(&figs, 0, sizeof figs);
	ssDiag local;
	ssDiag_Init(&local);
	ssReport_Make(dir, &po, &figs, &local);
	res->figureRendered = 0;
	for (int i = 0; i < figs.count; ++i) res->figureRendered |= figs.items[i].rendered;
	ssFigureList_Free(&figs);
	for (int i = 0; i < local.count; ++i)
		ssDiag_Add(diag, SS_DIAG_WARNING, NULL, 0, 0, NULL, "figure: %s", local.items[i].message);
	ssDiag_Free(&local);
	int ok = report && access(report, F_OK) == 0;
	free(report);
	return ok ? 0 : -1;
}

static int writeReport(const ssScenario *s, const Ctx *c, const ssRareScenarioResult *res,
                       const char *dir, const char *exampleTag, const char *path)
{
	const ssRareResult *e = &res->estimate;
	const ssRequirement *q = &s->requirements[res->requirement];
	double scale;
	const char *unit = marginUnit(q, &scale);
	FILE *f = fopen(path, "w");
	if (!f) return -1;
	fprintf(f, "# Rare failure probability: %s\n\n", s->name ? s->name : s->path);
	fprintf(f, "Scenario `%s` (SHA-256 %.12s...), requirement **%s**; %d independent standard "
	           "normal variables (docs/rare_events.md).\n\n",
	        s->path, s->hash, q->name, c->map.dim);
	fprintf(f, "## Verdict\n\n**%s**\n\n", res->verdict);
	if (e->method != SS_RARE_FORM && e->probability > 0.0) {
		double lo, hi;
		band(e->probability, e->cov, &lo, &hi);
		fprintf(f, "95 %% interval (lognormal with the CoV): [%.2g, %.2g]. A plain Monte Carlo "
		           "campaign would need about %.3g runs for the same CoV.\n\n",
		        lo, hi, plainRuns(e->probability, e->cov));
	}
	if (e->undefinedRuns > 0)
		fprintf(f, "%ld runs failed (no margin); they were counted as failures, so the estimate "
		           "is P(requirement fails or the run fails). See failures.csv (status failed).\n\n",
		        e->undefinedRuns);
	if (e->message[0]) fprintf(f, "Note: %s.\n\n", e->message);
	if (e->method == SS_RARE_SUBSET) {
		fprintf(f, "## Subset simulation levels\n\n"
		           "N = %ld per level, p0 = %g. Each level's threshold b is the p0 quantile of "
		           "the margin among its samples; the last level counts margin < 0.\n\n"
		           "| level | threshold [%s] | P(margin <= b) | CoV | conditional | gamma | acceptance | runs |\n"
		           "|---:|---:|---:|---:|---:|---:|---:|---:|\n",
		        e->perLevel, e->p0, unit);
		for (int l = 0; l < e->levelCount; ++l) {
			const ssRareLevel *L = &e->level[l];
			fprintf(f, "| %d | %.4g | %.3g | %.2f | %.3g | %.2f | %.2f | %ld |\n", l, L->threshold / scale,
			        L->estimate, L->estimateCov, L->conditional, L->gamma, L->acceptance, L->runs);
		}
		fprintf(f, "\nThe figure below draws the estimate per level with its 95 %% band.\n\n");
	}
	if (e->designPoint && isfinite(e->beta)) {
		fprintf(f, "## FORM design point: the most likely way to fail\n\n"
		           "beta = %.4g, P_FORM = Phi(-beta) = %.3g (%d iterations, %ld runs); margin at the "
		           "nominal point %.4g %s, at the design point %.3g %s. Parameters by importance "
		           "(alpha^2: the share of beta^2 each takes; the sign of alpha says which way "
		           "the parameter moves toward failure):\n\n"
		           "| parameter | nominal | design point | unit | u (sd) | alpha^2 |\n"
		           "|---|---:|---:|---|---:|---:|\n",
		        e->beta, e->pForm, e->iterations, e->formRuns, e->gNominal / scale, unit,
		        e->gDesign / scale, unit);
		double *values = calloc((size_t)s->dispersionCount + 1, sizeof *values);
		int *order = calloc((size_t)c->map.dim + 1, sizeof *order);
		if (values && order) {
			ssStdNormal_ToValues(&c->map, e->designPoint, values);
			for (int v = 0; v < c->map.dim; ++v) order[v] = v;
			for (int a = 1; a < c->map.dim; ++a) /* insertion sort by importance */
				for (int b = a; b > 0 && fabs(e->alpha[order[b]]) > fabs(e->alpha[order[b - 1]]); --b) {
					int t = order[b];
					order[b] = order[b - 1];
					order[b - 1] = t;
				}
			for (int i = 0; i < c->map.dim; ++i) {
				int v = order[i];
				const ssDispersion *d = &s->dispersions[c->map.dispersionOf[v]];
				double us = d->unitScale > 0.0 ? d->unitScale : 1.0;
				fprintf(f, "| %s | %.6g | %.6g | %s | %+.3f | %.3f |\n", d->path, d->nominal / us,
				        values[c->map.dispersionOf[v]] / us, d->unit[0] ? d->unit : (d->siUnit ? d->siUnit : ""),
				        e->designPoint[v], e->alpha[v] * e->alpha[v]);
			}
		}
		free(values);
		free(order);
		fprintf(f, "\n");
	}
	if (e->method == SS_RARE_IS)
		fprintf(f, "Importance sampling around the design point: %ld runs, %ld failing, P = %.3g, "
		           "CoV %.2f (against P_FORM = %.3g: their ratio shows how curved the margin is "
		           "near the design point).\n\n",
		        e->isRuns, e->isFailures, e->probability, e->cov, e->pForm);
	fprintf(f, "Files: rare.json (every figure here), samples.csv (every run: its tag, margin, "
	           "standard normal point and parameter values in SI), failures.csv (the failing "
	           "ones), levels.csv; this text is rare.md, the start of report.md (`stagesep plot %s` "
	           "writes report.md and the figure again from the files).\n\n", dir);
	/* the tag of a failing run, for the example: the first one of the journal */
	fprintf(f, "Every run is replayable: `stagesep run %s --replay %s:TAG -o DIR` reruns the run "
	           "tagged TAG (its row's first four fields in samples.csv, e.g. `%s`) into a run folder "
	           "(history.csv, summary.json) with the journal's margin bit for bit.\n",
	        s->path, dir, exampleTag);
	return fclose(f);
}

/* ---- the analysis ------------------------------------------------------------------------ */

static int findRequirement(const ssScenario *s, const char *name, ssDiag *diag)
{
	if (!name) {
		if (s->requirementCount == 1) return 0;
		ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, NULL,
		           "%s: --requirement NAME is needed (the scenario has %d requirements)",
		           s->path, s->requirementCount);
		return -1;
	}
	for (int r = 0; r < s->requirementCount; ++r)
		if (s->requirements[r].name && !strcasecmp(s->requirements[r].name, name)) return r;
	char list[512] = "";
	for (int r = 0; r < s->requirementCount; ++r) {
		size_t n = strlen(list);
		snprintf(list + n, sizeof list - n, "%s%s", r ? ", " : "", s->requirements[r].name);
	}
	ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, NULL,
	           "no requirement named '%s' in %s (it has: %s)", name, s->path,
	           s->requirementCount ? list : "none");
	return -1;
}

static int writeHeader(const ssScenario *s, const Ctx *c, FILE *f)
{
	const ssRequirement *q = &s->requirements[c->requirement];
	fprintf(f, "method,level,chain,step,status,margin[%s]", ssMc_RequirementSiUnit(q));
	for (int v = 0; v < c->map.dim; ++v) fprintf(f, ",u.%s", ssStdNormal_Name(&c->map, v));
	for (int k = 0; k < s->dispersionCount; ++k)
		fprintf(f, ",%s[%s]", s->dispersions[k].path,
		        s->dispersions[k].siUnit ? s->dispersions[k].siUnit : "1");
	fputc('\n', f);
	return ferror(f) ? -1 : 0;
}

void ssRare_FreeScenarioResult(ssRareScenarioResult *res) { ssRare_FreeResult(&res->estimate); }

/* resume.json: what must match for the journal's runs to be reused */
static int writeResumeKey(const ssScenario *s, const ssRareScenarioOptions *opt, const char *req,
                          const char *path)
{
	FILE *f = fopen(path, "w");
	if (!f) return -1;
	fprintf(f, "scenario_sha256 %s\nrequirement %s\nmethod %s\nseed %llu\nper_level %ld\np0 %.17g\n",
	        s->hash, req, ssRare_MethodName(opt->estimator.method),
	        (unsigned long long)opt->estimator.seed, opt->estimator.perLevel, opt->estimator.p0);
	return fclose(f);
}

int ssRare_RunScenario(const ssScenario *s, const ssRareScenarioOptions *opt,
                       ssRareScenarioResult *res, ssDiag *diag)
{
	memset(res, 0, sizeof *res);
	/* interrupted earlier in this process (an analysis or campaign before this one): stop
	 * before touching the result folder, as ssMc_RunCampaign does */
	if (ssMc_InterruptSignal()) return 1;
	Ctx c;
	memset(&c, 0, sizeof c);
	c.s = s;
	c.progress = opt->progress;
	c.log = &opt->log;
	c.jobs = opt->jobs > 0 ? opt->jobs : 1;
	int r = findRequirement(s, opt->requirement, diag);
	if (r < 0) return -1;
	res->requirement = c.requirement = r;
	if (ssStdNormal_Build(s, &c.map, diag) != 0) return -1;
	int rc = -1;
	char *samplesPath = ssPathJoin(opt->outDir, "samples.csv");
	char *keyPath = ssPathJoin(opt->outDir, "resume.key");
	char *keyNew = ssPathJoin(opt->outDir, "resume.key.new");
	c.values = calloc((size_t)s->dispersionCount + 1, sizeof *c.values);
	c.outcomes = calloc((size_t)ssMc_OutcomeCount(s) + 1, sizeof *c.outcomes);
	struct sigaction sa, oldInt, oldTerm;
	int handlers = 0;
	if (!samplesPath || !keyPath || !keyNew || !c.values || !c.outcomes) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory");
		goto done;
	}
	if (c.map.dim == 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, NULL,
		           "%s has no dispersed parameter: a failure probability needs dispersions", s->path);
		goto done;
	}
	if (ssMkdirP(opt->outDir) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "cannot create %s: %s", opt->outDir,
		           strerror(errno));
		goto done;
	}
	if (writeResumeKey(s, opt, s->requirements[r].name, keyNew) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "cannot write %s: %s", keyNew, strerror(errno));
		goto done;
	}
	if (opt->resume && access(samplesPath, F_OK) == 0) {
		size_t a = 0, b = 0;
		char *oldKey = ssReadFile(keyPath, &a), *newKey = ssReadFile(keyNew, &b);
		int same = oldKey && newKey && a == b && !memcmp(oldKey, newKey, a);
		free(oldKey);
		free(newKey);
		if (!same) {
			ssDiag_Add(diag, SS_DIAG_ERROR, keyPath, 0, 0, NULL,
			           "--resume: the analysis in %s was made with another scenario file, "
			           "requirement, method, seed, -n or p0 (resume.key differs); use another -o",
			           opt->outDir);
			unlink(keyNew);
			goto done;
		}
		if (journalRead(&c.journal, samplesPath, c.map.dim, diag) != 0) goto done;
		/* rewrite the journal from the rows read (a torn last line is dropped), then
		 * append: every finished run stays in the file even if this process is killed */
		char *tmp = ssPathJoin(opt->outDir, "samples.csv.tmp");
		FILE *t = tmp ? fopen(tmp, "w") : NULL;
		if (t) {
			c.samples = t;
			writeHeader(s, &c, t);
			for (long i = 0; i < c.journal.count; ++i) {
				Entry *e = &c.journal.items[i];
				ssStdNormal_ToValues(&c.map, e->u, c.values);
				writeRow(&c, &e->tag, statusOf(e->g), e->g, e->u, c.values);
			}
			c.samples = NULL;
			if (fclose(t) == 0 && rename(tmp, samplesPath) == 0) c.samples = fopen(samplesPath, "a");
		}
		free(tmp);
	} else {
		c.samples = fopen(samplesPath, "w");
		if (c.samples && writeHeader(s, &c, c.samples) != 0) {
			fclose(c.samples);
			c.samples = NULL;
		}
	}
	if (!c.samples) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "cannot write %s: %s", samplesPath,
		           strerror(errno));
		goto done;
	}
	rename(keyNew, keyPath);
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = ssMc_OnInterrupt;
	sigemptyset(&sa.sa_mask);
	sigaction(SIGINT, &sa, &oldInt);
	sigaction(SIGTERM, &sa, &oldTerm);
	handlers = 1;
	int erc = ssRare_Estimate(limitState, &c, c.map.dim, &opt->estimator, &res->estimate);
	if (c.progress) ssMessage_EndProgress(c.log);
	int closeRc = fclose(c.samples);
	c.samples = NULL;
	res->reusedRuns = c.reused;
	if (c.journalError[0]) {
		ssDiag_Add(diag, SS_DIAG_ERROR, samplesPath, 0, 0, NULL, "%s", c.journalError);
		goto done;
	}
	if (erc < 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s", res->estimate.message);
		goto done;
	}
	if (closeRc != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "cannot write %s: %s", samplesPath,
		           strerror(errno));
		goto done;
	}
	if (erc == 1) {
		rc = 1;
		goto done;
	}
	makeVerdict(res);
	char exampleTag[64] = "";
	char *jsonPath = ssPathJoin(opt->outDir, "rare.json");
	char *levelsPath = ssPathJoin(opt->outDir, "levels.csv");
	char *failPath = ssPathJoin(opt->outDir, "failures.csv");
	char *reportPath = ssPathJoin(opt->outDir, "rare.md");
	const char *bad = NULL;
	if (!jsonPath || writeJson(s, &c, opt, res, jsonPath) != 0) bad = "rare.json";
	else if (!failPath || writeFailures(samplesPath, failPath, exampleTag, sizeof exampleTag) != 0)
		bad = "failures.csv";
	else if (res->estimate.method == SS_RARE_SUBSET &&
	         (!levelsPath || writeLevels(&res->estimate, &s->requirements[r], levelsPath) != 0))
		bad = "levels.csv";
	else if (!reportPath || writeReport(s, &c, res, opt->outDir, exampleTag, reportPath) != 0)
		bad = "rare.md";
	else if (writePlotAndReport(opt->outDir, opt, res, diag) != 0)
		bad = "report.md";
	if (bad)
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "cannot write %s/%s: %s", opt->outDir, bad,
		           strerror(errno));
	else
		rc = 0;
	free(jsonPath);
	free(levelsPath);
	free(failPath);
	free(reportPath);
done:
	if (handlers) {
		sigaction(SIGINT, &oldInt, NULL);
		sigaction(SIGTERM, &oldTerm, NULL);
	}
	if (c.samples) fclose(c.samples);
	journalFree(&c.journal);
	ssStdNormal_Free(&c.map);
	free(c.values);
	free(c.outcomes);
	free(samplesPath);
	free(keyPath);
	free(keyNew);
	return rc;
}

/* ---- replaying one run of the journal ----------------------------------------------------- */

/* The n-th comma-separated field of line (0-based), its length in *len; NULL past the end. */
static const char *csvField(const char *line, int n, size_t *len)
{
	const char *p = line;
	for (int i = 0; i < n; ++i) {
		p = strchr(p, ',');
		if (!p) return NULL;
		++p;
	}
	*len = strcspn(p, ",\n");
	return p;
}

int ssRare_ReadJournalRun(const char *dir, const char *tag, const ssScenario *s, double *values,
                          double *margin, ssDiag *diag)
{
	char *path = ssPathJoin(dir, "samples.csv");
	size_t size = 0;
	char *text = path ? ssReadFile(path, &size) : NULL;
	int rc = -1;
	if (!text) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path ? path : dir, 0, 0, NULL,
		           "cannot read the rare-event journal: %s (a folder `stagesep rare -o` wrote?)", strerror(errno));
		goto out;
	}
	char *nl = strchr(text, '\n');
	if (!nl || strncmp(text, "method,level,chain,step,status,margin", 37) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path, 1, 1, NULL, "not a rare-event journal (its header is not "
		           "method,level,chain,step,status,margin,...)");
		goto out;
	}
	*nl = 0;
	int columns = 1;
	for (const char *p = text; *p; ++p) columns += *p == ',';
	int D = s->dispersionCount, first = columns - D;
	if (first < 6) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path, 1, 1, NULL, "the journal has %d columns: too few for the %d "
		           "dispersions of %s (another scenario's journal?)", columns, D, s->path);
		goto out;
	}
	for (int k = 0; k < D; ++k) {
		size_t len = 0;
		const char *name = csvField(text, first + k, &len);
		size_t pl = strlen(s->dispersions[k].path);
		if (!name || len <= pl || strncmp(name, s->dispersions[k].path, pl) != 0 || name[pl] != '[') {
			ssDiag_Add(diag, SS_DIAG_ERROR, path, 1, 1, NULL, "the journal's column %d is '%.*s', not the "
			           "dispersion %s of %s: it was written for another scenario", first + k + 1,
			           name ? (int)len : 0, name ? name : "", s->dispersions[k].path, s->path);
			goto out;
		}
	}
	size_t tagLen = strlen(tag);
	const char *row = NULL;
	int lineNo = 1;
	for (char *line = nl + 1; *line; ++lineNo) {
		char *end = strchr(line, '\n');
		if (!end) break; /* a torn last row (killed mid-write) holds no whole run */
		if (!strncmp(line, tag, tagLen) && line[tagLen] == ',') {
			*end = 0;
			row = line;
			++lineNo;
			break;
		}
		line = end + 1;
	}
	if (!row) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path, 0, 0, NULL, "no run tagged '%s' (a tag is a row's first four "
		           "fields: method,level,chain,step, e.g. S,0,17,0 or F,1,-1,0)", tag);
		goto out;
	}
	size_t len = 0;
	const char *m = csvField(row, 5, &len);
	char *end = NULL;
	*margin = m ? strtod(m, &end) : NAN;
	if (!m || end != m + len) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path, lineNo, 1, NULL, "the row of '%s' has no readable margin", tag);
		goto out;
	}
	for (int k = 0; k < D; ++k) {
		const char *v = csvField(row, first + k, &len);
		values[k] = v ? strtod(v, &end) : NAN;
		if (!v || len == 0 || end != v + len) {
			ssDiag_Add(diag, SS_DIAG_ERROR, path, lineNo, 1, s->dispersions[k].path,
			           "the row of '%s' has no readable value of %s", tag, s->dispersions[k].path);
			goto out;
		}
	}
	/* the scenario file the analysis read: another version runs other physics */
	char *keyPath = ssPathJoin(dir, "resume.key");
	size_t keySize = 0;
	char *key = keyPath ? ssReadFile(keyPath, &keySize) : NULL;
	const char *hash = key ? strstr(key, "scenario_sha256 ") : NULL;
	if (hash && strncmp(hash + 16, s->hash, 64) != 0)
		ssDiag_Add(diag, SS_DIAG_WARNING, keyPath, 1, 1, NULL, "the analysis read another version of %s "
		           "(SHA-256 %.12s..., this file %.12s...): the replay runs this one", s->path, hash + 16, s->hash);
	free(key);
	free(keyPath);
	rc = 0;
out:
	free(text);
	free(path);
	return rc;
}
