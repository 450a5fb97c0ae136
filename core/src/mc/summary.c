/*
 * summary.json of a campaign, computed from runs.csv alone (so an interrupted and resumed
 * campaign ends with the same file as an uninterrupted one): moments of every sampled value
 * and outcome, combined in fixed chunks of SS_MC_CHUNK run indices merged in chunk order;
 * exact percentiles: sorted in memory while the values take at most
 * SUMMARY_MEMORY_LIMIT bytes, beyond that by radix selection over a scratch binary file
 * (memory independent of N; the same values bit for bit); requirement failure
 * probabilities with Clopper-Pearson intervals; the paper's Table 3.
 */
#include "mc/mc.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "output/format.h"
#include "output/runfolder.h"
#include "util/grow.h"
#include "util/json.h"

#define MAX_LISTED_FAILURES 1000
/* the numeric columns stay in memory up to this size (about 64 000 runs of 130 columns),
 * beyond it they go to the scratch file: 8 passes over the file cost about 80 ms of the
 * driver per 1000 paper_cold runs where a sort in memory costs a few */
#define SUMMARY_MEMORY_LIMIT ((size_t)64 << 20)

/* Splits a CSV line in place (quoted fields with "" escapes); returns the field count. */
static int splitCsv(char *line, char **fields, int max)
{
	int n = 0;
	char *p = line;
	for (;;) {
		if (n == max) return n + 1;
		if (*p == '"') {
			char *out = ++p;
			fields[n++] = out;
			for (;;) {
				if (*p == 0) break;
				if (*p == '"' && p[1] == '"') {
					*out++ = '"';
					p += 2;
				} else if (*p == '"') {
					++p;
					break;
				} else {
					*out++ = *p++;
				}
			}
			while (*p && *p != ',' && *p != '\n') ++p;
			char sep = *p;
			*out = 0;
			if (sep != ',') return n;
			++p;
		} else {
			fields[n++] = p;
			while (*p && *p != ',' && *p != '\n' && *p != '\r') ++p;
			char sep = *p;
			*p = 0;
			if (sep != ',') return n;
			++p;
		}
	}
}

static double parseNumber(const char *f)
{
	if (!f[0]) return NAN;
	char *end;
	double v = strtod(f, &end);
	return *end ? NAN : v;
}

static ssJsonNode *statsNode(ssJson *j, const ssMoments *m, const double *pct)
{
	ssJsonNode *o = ssJson_Object(j);
	ssJson_SetInt(j, o, "n", m->n);
	if (m->n == 0) return o;
	double sd = ssMoments_Sd(m);
	ssJson_SetNumber(j, o, "mean", m->mean);
	ssJson_SetNumber(j, o, "sd", sd);
	ssJson_SetNumber(j, o, "mean_minus_3sd", m->mean - 3.0 * sd);
	ssJson_SetNumber(j, o, "mean_plus_3sd", m->mean + 3.0 * sd);
	ssJson_SetNumber(j, o, "min", m->min);
	ssJson_SetInt(j, o, "min_run", m->minIndex);
	ssJson_SetNumber(j, o, "max", m->max);
	ssJson_SetInt(j, o, "max_run", m->maxIndex);
	ssJsonNode *p = ssJson_Object(j);
	for (int l = 0; l < SS_MC_PERCENTILE_COUNT; ++l) {
		char key[32];
		snprintf(key, sizeof key, "%g", ssMcPercentiles[l]);
		ssJson_SetNumber(j, p, key, pct[l]);
	}
	ssJson_Set(j, o, "percentiles", p);
	return o;
}

static const char *reqKind(ssReqKind k)
{
	switch (k) {
	case SS_REQ_MIN_CLEARANCE: return "min_clearance";
	case SS_REQ_MAX_TIPOFF: return "max_tipoff_rate";
	case SS_REQ_MAX_CONING: return "max_coning";
	case SS_REQ_MIN_DISTANCE: return "min_distance";
	case SS_REQ_NO_CONTACT: return "no_contact";
	}
	return "?";
}

/* A Table 3 number: 6 significant digits, 0 when zero to round-off (SS_FORMAT_ZERO_REL) */
static const char *tableNumber(char *buf, size_t size, double v, double scale)
{
	if (isnan(v))
		snprintf(buf, size, "n/a");
	else if (fabs(v) <= SS_FORMAT_ZERO_REL * scale)
		snprintf(buf, size, "0");
	else
		snprintf(buf, size, "%.6g", v);
	return buf;
}

/* A run that violated a requirement: its index, the requirement, its value and margin (SI). */
typedef struct FailingRun {
	long index;
	int requirement;
	double value, margin;
} FailingRun;

typedef struct Failure {
	long index;
	char *message;
} Failure;

int ssMc_WriteSummary(const ssScenario *s, const ssMcOptions *opt, const char *runsPath,
                      const char *summaryPath, ssMcResult *res, ssDiag *diag)
{
	const int D = s->dispersionCount, O = ssMc_OutcomeCount(s), R = s->requirementCount;
	const int Q = D + O, F = 2 + D + O + R + R + 1; /* ..., verdicts, margins, message */
	int rc = -1;
	FILE *fp = fopen(runsPath, "rb");
	char *scratch = malloc(strlen(summaryPath) + 32);
	FILE *sc = NULL;
	char **fields = malloc((size_t)(F + 1) * sizeof *fields);
	ssMoments *total = malloc((size_t)(Q + 1) * sizeof *total);
	ssMoments *chunk = malloc((size_t)(Q + 1) * sizeof *chunk);
	double *rec = malloc((size_t)(Q + 1) * sizeof *rec);
	long *counts = malloc((size_t)(Q + 1) * sizeof *counts);
	double *pct = malloc((size_t)(Q + 1) * SS_MC_PERCENTILE_COUNT * sizeof *pct);
	long *reqRuns = calloc((size_t)R + 1, sizeof *reqRuns), *reqFail = calloc((size_t)R + 1, sizeof *reqFail);
	long *reqNa = calloc((size_t)R + 1, sizeof *reqNa);
	/* the worst run of each requirement (smallest margin; the first such run) and the
	 * failing runs in index order */
	double *worstMargin = malloc(((size_t)R + 1) * sizeof *worstMargin);
	double *worstValue = malloc(((size_t)R + 1) * sizeof *worstValue);
	long *worstRun = malloc(((size_t)R + 1) * sizeof *worstRun);
	FailingRun *failing = calloc(MAX_LISTED_FAILURES, sizeof *failing);
	long failingTotal = 0;
	int nFailing = 0;
	for (int r = 0; worstRun && r < R; ++r) worstRun[r] = -1;
	Failure *fails = calloc(MAX_LISTED_FAILURES, sizeof *fails);
	int nFails = 0;
	char *line = NULL;
	size_t cap = 0;
	ssJson *j = NULL;
	long rows = 0, ok = 0, failed = 0;
	/* the numeric columns of the rows so far, while they fit (NULL once spilled to sc) */
	double *values = NULL;
	size_t valuesCap = 0;
	int inMemory = 1;
	if (!fp) {
		ssDiag_Add(diag, SS_DIAG_ERROR, runsPath, 0, 0, NULL, "cannot read: %s", strerror(errno));
		goto out;
	}
	if (!scratch || !fields || !total || !chunk || !rec || !counts || !pct || !reqRuns ||
	    !reqFail || !reqNa || !fails || !worstMargin || !worstValue || !worstRun || !failing)
		goto oom;
	snprintf(scratch, strlen(summaryPath) + 32, "%s.values.tmp", summaryPath);
	for (int q = 0; q < Q; ++q) {
		ssMoments_Init(&total[q]);
		ssMoments_Init(&chunk[q]);
	}
	if (getline(&line, &cap, fp) < 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, runsPath, 1, 1, NULL, "empty file");
		goto out;
	}
	ssize_t got;
	while ((got = getline(&line, &cap, fp)) > 0) {
		if (line[got - 1] != '\n') break; /* a partial row is not a row */
		int nf = splitCsv(line, fields, F);
		if (nf != F) {
			ssDiag_Add(diag, SS_DIAG_ERROR, runsPath, (int)(rows + 2), 1, NULL,
			           "%d fields where %d are expected", nf, F);
			goto out;
		}
		long index = strtol(fields[0], NULL, 10);
		int isOk = strcmp(fields[1], "ok") == 0;
		if (isOk)
			ok++;
		else {
			failed++;
			if (nFails < MAX_LISTED_FAILURES) {
				fails[nFails].index = index;
				fails[nFails].message = strdup(fields[F - 1]);
				nFails++;
			}
		}
		for (int q = 0; q < Q; ++q) {
			rec[q] = parseNumber(fields[2 + q]);
			if (q >= D && !isOk) rec[q] = NAN; /* statistics never see a failed run's outcome */
			ssMoments_Add(&chunk[q], rec[q], index);
		}
		size_t need = ((size_t)rows + 1) * (size_t)Q;
		if (inMemory && need * sizeof *values > SUMMARY_MEMORY_LIMIT) {
			/* too many for memory: the rows so far and every further one to the file */
			sc = fopen(scratch, "wb");
			if (!sc || (rows > 0 && fwrite(values, sizeof *values, (size_t)rows * (size_t)Q, sc) !=
			                            (size_t)rows * (size_t)Q)) {
				ssDiag_Add(diag, SS_DIAG_ERROR, scratch, 0, 0, NULL, "cannot write: %s", strerror(errno));
				goto out;
			}
			free(values);
			values = NULL;
			inMemory = 0;
		}
		if (inMemory) {
			if (SS_GROW_SIZE(values, valuesCap, need, (size_t)Q * 256) != 0) goto oom;
			memcpy(values + (size_t)rows * (size_t)Q, rec, (size_t)Q * sizeof *rec);
		} else if (fwrite(rec, sizeof *rec, (size_t)Q, sc) != (size_t)Q) {
			ssDiag_Add(diag, SS_DIAG_ERROR, scratch, 0, 0, NULL, "cannot write: %s", strerror(errno));
			goto out;
		}
		for (int r = 0; r < R; ++r) {
			const char *v = fields[2 + Q + r];
			double value = isOk ? parseNumber(fields[2 + Q + R + r]) : NAN;
			double margin = ssRequirement_Margin(&s->requirements[r], value);
			if (!isnan(margin) && (worstRun[r] < 0 || margin < worstMargin[r])) {
				worstMargin[r] = margin;
				worstValue[r] = value;
				worstRun[r] = index;
			}
			if (!strcmp(v, "fail")) {
				if (nFailing < MAX_LISTED_FAILURES) failing[nFailing++] = (FailingRun){index, r, value, margin};
				failingTotal++;
			}
			if (!strcmp(v, "pass")) reqRuns[r]++;
			if (!strcmp(v, "n/a")) { /* holds: counted with the runs, and said how often */
				reqRuns[r]++;
				reqNa[r]++;
			}
			if (!strcmp(v, "fail")) {
				reqRuns[r]++;
				reqFail[r]++;
			}
		}
		rows++;
		/* fixed reduction chunks by run index, merged in chunk order */
		if ((index + 1) % SS_MC_CHUNK == 0) {
			for (int q = 0; q < Q; ++q) {
				ssMoments_Merge(&total[q], &chunk[q]);
				ssMoments_Init(&chunk[q]);
			}
		}
	}
	for (int q = 0; q < Q; ++q) ssMoments_Merge(&total[q], &chunk[q]);
	for (int q = 0; q < Q; ++q) counts[q] = total[q].n;
	if (inMemory) {
		if (ssMc_ArrayPercentiles(values, rows, Q, Q, ssMcPercentiles, SS_MC_PERCENTILE_COUNT, pct) != 0) goto oom;
	} else {
		int closed = fclose(sc);
		sc = NULL;
		if (closed != 0) {
			ssDiag_Add(diag, SS_DIAG_ERROR, scratch, 0, 0, NULL, "cannot write: %s", strerror(errno));
			goto out;
		}
		if (ssMc_FilePercentiles(scratch, Q, Q, counts, ssMcPercentiles, SS_MC_PERCENTILE_COUNT, pct) != 0) {
			ssDiag_Add(diag, SS_DIAG_ERROR, scratch, 0, 0, NULL, "cannot read back the values");
			goto out;
		}
		unlink(scratch);
	}
	free(values);
	values = NULL;

	res->runs = rows;
	res->ok = ok;
	res->failed = failed;
	res->requirementsMet = 1;

	j = ssJson_Create();
	if (!j) goto oom;
	ssJsonNode *root = ssJson_Object(j);
	ssJson_SetRoot(j, root);
	ssJson_SetString(j, root, "stagesep_version", SS_VERSION);
	ssJson_SetString(j, root, "kind", "monte_carlo");
	ssJsonNode *sn = ssJson_Object(j);
	ssJson_SetString(j, sn, "path", s->path);
	ssJson_SetString(j, sn, "hash", s->hash);
	ssJson_SetString(j, sn, "name", s->name);
	ssJson_Set(j, root, "scenario", sn);
	ssJson_Set(j, root, "plugins", ssPluginsToJson(j, s));
	ssJsonNode *cn = ssJson_Object(j);
	ssJson_SetInt(j, cn, "runs", opt->runs);
	if (opt->seed <= (uint64_t)INT64_MAX)
		ssJson_SetInt(j, cn, "seed", (int64_t)opt->seed);
	else {
		char sb[32];
		snprintf(sb, sizeof sb, "%llu", (unsigned long long)opt->seed);
		ssJson_SetString(j, cn, "seed", sb);
	}
	ssJson_SetString(j, cn, "sampling", opt->sampling == SS_SAMPLING_LHS ? "lhs" : "mc");
	ssJson_SetNumber(j, cn, "run_timeout", opt->runTimeout);
	ssJson_SetInt(j, cn, "reduction_chunk", SS_MC_CHUNK);
	ssJson_Set(j, root, "campaign", cn);

	ssJsonNode *rn = ssJson_Object(j);
	ssJson_SetInt(j, rn, "total", rows);
	ssJson_SetInt(j, rn, "ok", ok);
	ssJson_SetInt(j, rn, "failed", failed);
	ssJsonNode *fl = ssJson_Array(j);
	for (int i = 0; i < nFails; ++i) {
		ssJsonNode *f = ssJson_Object(j);
		ssJson_SetInt(j, f, "index", fails[i].index);
		ssJson_SetString(j, f, "message", fails[i].message ? fails[i].message : "");
		ssJson_Push(j, fl, f);
	}
	ssJson_Set(j, rn, "failures", fl);
	ssJson_Set(j, root, "runs", rn);

	ssJsonNode *sampled = ssJson_Object(j);
	for (int q = 0; q < D; ++q) {
		const ssDispersion *d = &s->dispersions[q];
		const double *pq = pct + (size_t)q * SS_MC_PERCENTILE_COUNT;
		ssJsonNode *node = statsNode(j, &total[q], pq);
		/* the same in the scenario's unit, and which draw it repeats */
		double k = d->unitScale > 0 ? d->unitScale : 1.0;
		ssJsonNode *shown = ssJson_Object(j);
		ssJson_SetString(j, shown, "unit", d->unit);
		ssJson_SetNumber(j, shown, "nominal", d->nominal / k);
		if (total[q].n > 0) {
			ssJson_SetNumber(j, shown, "mean", total[q].mean / k);
			ssJson_SetNumber(j, shown, "sd", ssMoments_Sd(&total[q]) / k);
			ssJson_SetNumber(j, shown, "min", total[q].min / k);
			ssJson_SetNumber(j, shown, "max", total[q].max / k);
			ssJson_SetNumber(j, shown, "p0.135", pq[0] / k);
			ssJson_SetNumber(j, shown, "p99.865", pq[SS_MC_PERCENTILE_COUNT - 1] / k);
		}
		ssJson_Set(j, node, "in_unit", shown);
		if (d->sameDrawAs >= 0 && d->sameDrawAs < D && s->dispersions[d->sameDrawAs].path)
			ssJson_SetString(j, node, "same_draw_as", s->dispersions[d->sameDrawAs].path);
		ssJson_Set(j, sampled, d->path ? d->path : "?", node);
	}
	ssJson_Set(j, root, "sampled", sampled);
	ssJsonNode *outs = ssJson_Object(j);
	char name[256];
	for (int k = 0; k < O; ++k) {
		ssJsonNode *node = statsNode(j, &total[D + k], pct + (size_t)(D + k) * SS_MC_PERCENTILE_COUNT);
		ssMc_OutcomeName(s, k, name, sizeof name);
		if (strstr(name, ".max_coning[") || strstr(name, ".t_max_coning[")) {
			/* a run where the body never spun has no coning angle: not a zero, not 90 deg */
			ssJson_SetInt(j, node, "applicable_runs", total[D + k].n);
			ssJson_SetInt(j, node, "not_applicable_runs", ok - total[D + k].n);
		}
		ssJson_Set(j, outs, name, node);
	}
	ssJson_Set(j, root, "outcomes", outs);

	/* Table 3 of the paper: the 12 states of each body at the end, mean -+ 3 sd, in m,
	 * deg, m/s, deg/s */
	/* roll and yaw: the unwrapped angles (a spinning stage turns many times; a mean of
	 * angles wrapped to (-180, 180] deg means nothing), named so */
	static const char *const st[12] = {"x", "y", "z", "phi_unwrapped", "theta", "psi_unwrapped",
	                                   "u", "v", "w", "p", "q", "r"};
	static const char *const un[4] = {"m", "deg", "m/s", "deg/s"};
	const double toDeg = 180.0 / 3.14159265358979323846;
	ssJsonNode *t3 = ssJson_Object(j);
	const int tCol = D + s->bodyCount * SS_MC_BODY_COLUMNS;
	double tEndMean = total[tCol].n ? total[tCol].mean : s->tEnd;
	ssJson_SetNumber(j, t3, "time", tEndMean);
	ssJson_SetInt(j, t3, "runs", ok);
	ssJsonNode *t3b = ssJson_Object(j);
	FILE *rep = opt->report;
	if (rep) {
		fprintf(rep, "Table 3: states at t = %g s over %ld successful runs (of %ld)\n", tEndMean, ok,
		        rows);
		fprintf(rep, "%-12s %-14s %-6s %16s %16s %16s\n", "body", "state", "unit", "mean - 3 sd",
		        "mean", "mean + 3 sd");
	}
	for (int b = 0; b < s->bodyCount; ++b) {
		ssJsonNode *bn = ssJson_Object(j);
		for (int i = 0; i < 12; ++i) {
			/* roll and yaw: the unwrapped angles (a spinning stage turns many times) */
			int col = i == 3 ? SS_MC_COL_PHI_UNWRAPPED : (i == 5 ? SS_MC_COL_PSI_UNWRAPPED : i);
			const ssMoments *m = &total[D + b * SS_MC_BODY_COLUMNS + col];
			double f = (i >= 3 && i < 6) || i >= 9 ? toDeg : 1.0;
			double sd = ssMoments_Sd(m);
			double lo = (m->mean - 3.0 * sd) * f, mid = m->mean * f, hi = (m->mean + 3.0 * sd) * f;
			ssJsonNode *e = ssJson_Object(j);
			ssJson_SetString(j, e, "unit", un[i / 3]);
			ssJson_SetNumber(j, e, "mean_minus_3sd", m->n ? lo : NAN);
			ssJson_SetNumber(j, e, "mean", m->n ? mid : NAN);
			ssJson_SetNumber(j, e, "mean_plus_3sd", m->n ? hi : NAN);
			ssJson_Set(j, bn, st[i], e);
			if (rep) {
				/* zero to round-off prints as 0: below 1e-9 of the row's own scale, or of
				 * 1 (m, deg, m/s, deg/s) when the whole row is that small */
				double scale = fmax(1.0, fmax(fabs(lo), fabs(hi)));
				char a[32], c[32], e3[32];
				fprintf(rep, "%-12s %-14s %-6s %16s %16s %16s\n", s->bodies[b].name, st[i], un[i / 3],
				        tableNumber(a, sizeof a, lo, scale), tableNumber(c, sizeof c, mid, scale),
				        tableNumber(e3, sizeof e3, hi, scale));
			}
		}
		ssJson_Set(j, t3b, s->bodies[b].name, bn);
	}
	ssJson_Set(j, t3, "bodies", t3b);
	ssJson_Set(j, root, "table3", t3);

	ssJsonNode *reqs = ssJson_Array(j);
	if (rep && R > 0) fprintf(rep, "\nRequirements (95 %% Clopper-Pearson intervals):\n");
	for (int r = 0; r < R; ++r) {
		const ssRequirement *q = &s->requirements[r];
		double lo, hi;
		ssMc_ClopperPearson(reqFail[r], reqRuns[r], 0.95, &lo, &hi);
		int met = reqFail[r] == 0;
		if (!met) res->requirementsMet = 0;
		ssJsonNode *o = ssJson_Object(j);
		ssJson_SetString(j, o, "name", q->name);
		ssJson_SetString(j, o, "kind", reqKind(q->kind));
		ssJson_SetNumber(j, o, "limit", q->limit);
		if (q->kind == SS_REQ_MIN_DISTANCE) ssJson_SetNumber(j, o, "at", q->at);
		if (q->kind == SS_REQ_MAX_TIPOFF || q->kind == SS_REQ_MAX_CONING)
			ssJson_SetString(j, o, "body", q->body >= 0 && q->body < s->bodyCount ? s->bodies[q->body].name : "all");
		if (q->kind == SS_REQ_MIN_CLEARANCE && q->pair >= 0 && q->pair < s->clearancePairCount) {
			char pair[160];
			ssScenario_PairName(s, s->clearancePairs[q->pair][0], s->clearancePairs[q->pair][1], pair, sizeof pair);
			ssJson_SetString(j, o, "pair", pair);
		}
		ssJson_SetInt(j, o, "runs", reqRuns[r]);
		ssJson_SetInt(j, o, "failures", reqFail[r]);
		if (q->kind == SS_REQ_MAX_CONING) ssJson_SetInt(j, o, "not_applicable_runs", reqNa[r]);
		ssJson_SetNumber(j, o, "p_fail", reqRuns[r] ? (double)reqFail[r] / (double)reqRuns[r] : NAN);
		ssJsonNode *ci = ssJson_Array(j);
		ssJson_PushNumber(j, ci, lo);
		ssJson_PushNumber(j, ci, hi);
		ssJson_Set(j, o, "ci95", ci);
		double bound = NAN;
		if (reqFail[r] == 0 && reqRuns[r] > 0) {
			bound = ssMc_ZeroFailureBound(reqRuns[r], 0.95);
			ssJson_SetNumber(j, o, "p_fail_bound95", bound);
		}
		ssJson_SetBool(j, o, "met", met);
		/* the worst run: smallest margin (negative = failing), replayable with run --sample */
		double k = q->unitScale > 0 ? q->unitScale : 1.0;
		int haveWorst = worstRun[r] >= 0;
		double wm = haveWorst ? worstMargin[r] : NAN, wv = haveWorst ? worstValue[r] : NAN;
		ssJson_SetString(j, o, "si_unit", ssMc_RequirementSiUnit(q));
		ssJson_SetNumber(j, o, "worst_margin", wm);
		ssJson_SetNumber(j, o, "worst_value", wv);
		if (haveWorst)
			ssJson_SetInt(j, o, "worst_run", worstRun[r]);
		else
			ssJson_Set(j, o, "worst_run", ssJson_String(j, NULL));
		ssJsonNode *shown = ssJson_Object(j);
		ssJson_SetString(j, shown, "unit", q->unit);
		ssJson_SetNumber(j, shown, "limit", q->limit / k);
		ssJson_SetNumber(j, shown, "worst_value", wv / k);
		ssJson_SetNumber(j, shown, "worst_margin", wm / k);
		ssJson_Set(j, o, "in_unit", shown);
		ssJson_Push(j, reqs, o);
		if (rep) {
			if (reqFail[r] == 0)
				fprintf(rep, "  %-16s met in %ld runs: P(fail) <= %.3g at 95 %% confidence\n",
				        q->name, reqRuns[r], bound);
			else
				fprintf(rep, "  %-16s NOT MET: %ld of %ld runs fail, P(fail) = %.3g, 95 %% CI [%.3g, %.3g]\n",
				        q->name, reqFail[r], reqRuns[r], (double)reqFail[r] / (double)reqRuns[r], lo, hi);
			if (haveWorst) {
				char text[400]; /* "name: quantity ...": the name is already on the line above */
				ssFormat_Requirement(text, sizeof text, s, q, wv, wm, 1, wm >= 0);
				size_t skip = strlen(q->name) + 2;
				fprintf(rep, "  %-16s worst run %ld: %s\n", "", worstRun[r], strlen(text) > skip ? text + skip : text);
			}
			if (reqNa[r] > 0)
				fprintf(rep, "  %-16s not applicable in %ld runs (no checked body spun)\n", "", reqNa[r]);
		}
	}
	ssJson_Set(j, root, "requirements", reqs);
	ssJsonNode *fr = ssJson_Array(j);
	for (int i = 0; i < nFailing; ++i) {
		const ssRequirement *q = &s->requirements[failing[i].requirement];
		double k = q->unitScale > 0 ? q->unitScale : 1.0, m = failing[i].margin, v = failing[i].value;
		ssJsonNode *f = ssJson_Object(j);
		ssJson_SetInt(j, f, "index", failing[i].index);
		ssJson_SetString(j, f, "requirement", q->name);
		ssJson_SetNumber(j, f, "value", v);
		ssJson_SetNumber(j, f, "margin", m);
		ssJson_SetString(j, f, "unit", q->unit);
		ssJson_SetNumber(j, f, "value_in_unit", v / k);
		ssJson_SetNumber(j, f, "margin_in_unit", m / k);
		ssJson_Push(j, fr, f);
	}
	ssJson_Set(j, root, "failing_runs", fr);
	ssJson_SetInt(j, root, "failing_runs_total", failingTotal);
	if (rep && failingTotal > 0) {
		fprintf(rep, "\nFailing runs (%ld requirement violations%s):\n", failingTotal,
		         failingTotal > 10 ? "; the first 10, all in summary.json" : "");
		for (int i = 0; i < nFailing && i < 10; ++i) {
			const ssRequirement *q = &s->requirements[failing[i].requirement];
			char text[400];
			fprintf(rep, "  run %-6ld %s\n", failing[i].index,
			        ssFormat_Requirement(text, sizeof text, s, q, failing[i].value, failing[i].margin, 1, 0));
		}
		/* --sampling when the campaign's differs from the scenario's (mc --sampling) */
		fprintf(rep, "  replay one: stagesep run %s --sample I --seed %llu --runs %ld%s\n", s->path,
		        (unsigned long long)opt->seed, opt->runs,
		        opt->sampling == s->mcSampling     ? ""
		        : opt->sampling == SS_SAMPLING_LHS ? " --sampling lhs"
		                                           : " --sampling mc");
	}
	if (rep && failed > 0) fprintf(rep, "\n%ld run(s) failed (listed in summary.json)\n", failed);
	ssJson_SetString(j, root, "status", !res->requirementsMet ? "requirements_not_met"
	                                    : failed > 0            ? "runs_failed"
	                                                            : "ok");
	if (ssJson_WriteFile(j, summaryPath) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, summaryPath, 0, 0, NULL, "cannot write: %s", strerror(errno));
		goto out;
	}
	rc = 0;
	goto out;
oom:
	ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory");
out:
	if (fp) fclose(fp);
	if (sc) fclose(sc);
	if (scratch && !inMemory) unlink(scratch);
	free(scratch);
	free(values);
	free(line);
	free(fields);
	free(total);
	free(chunk);
	free(rec);
	free(counts);
	free(pct);
	free(reqRuns);
	free(reqFail);
	free(reqNa);
	free(worstMargin);
	free(worstValue);
	free(worstRun);
	free(failing);
	for (int i = 0; i < nFails; ++i) free(fails[i].message);
	free(fails);
	ssJson_Destroy(j);
	return rc;
}
