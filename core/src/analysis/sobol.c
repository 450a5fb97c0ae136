/* Sobol' indices by Saltelli's scheme (analysis/sobol.h, docs/analysis.md). */
#include "analysis/sobol.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/anaout.h"
#include "mc/mc.h"
#include "mc/stdnormal.h"
#include "util/fsutil.h"

#ifdef SS_HAVE_GSL
#include <gsl/gsl_errno.h>
#include <gsl/gsl_qrng.h>
#endif

/* calloc that never returns NULL for a zero count (so NULL means out of memory) */
static void *zcalloc(size_t n, size_t size) { return calloc(n ? n : 1, size); }

const char *ssSobol_BaseName(ssSobolBase base)
{
	switch (base) {
	case SS_SOBOL_BASE_AUTO: return "auto";
	case SS_SOBOL_BASE_SEQUENCE: return "sobol";
	case SS_SOBOL_BASE_LHS: return "lhs";
	}
	return "?";
}

void ssSobol_DefaultOptions(ssSobolOptions *o)
{
	o->base = 1024;
	o->seed = 1;
	o->bootstrap = 200;
	o->sampling = SS_SOBOL_BASE_AUTO;
	o->runsPath = NULL;
}

static int writeRow(void *context, long point, const char *row)
{
	(void)point;
	return fputs(row, context) < 0;
}

/* ---- the Sobol' sequence (GSL) --------------------------------------------------------- */

/* GSL 2.7's limit; the shift and point buffers below are this size */
enum { SEQUENCE_MAX_DIM = 40 };

int ssSobol_SequenceMaxDim(void)
{
#ifdef SS_HAVE_GSL
	unsigned gslMax = gsl_qrng_sobol->max_dimension;
	return gslMax < SEQUENCE_MAX_DIM ? (int)gslMax : SEQUENCE_MAX_DIM;
#else
	return 0;
#endif
}

int ssSobol_SequencePoints(int dim, long N, uint64_t seed, double *u)
{
	if (dim < 1 || dim > ssSobol_SequenceMaxDim()) return -1;
#ifdef SS_HAVE_GSL
	/* GSL's coordinates are multiples of 2^-30 (SOBOL_BIT_COUNT), so x 2^30 is exact */
	const double scale = 1073741824.0;
	uint32_t shift[SEQUENCE_MAX_DIM];
	for (int v = 0; v < dim; v += 4) {
		uint64_t w[4];
		ssMc_Philox(seed, 0x7172736869667400ULL /* "qrshift" */, (uint64_t)v, 0, 0, 0, w);
		for (int q = 0; q < 4 && v + q < dim; ++q) shift[v + q] = (uint32_t)(w[q] >> 34); /* 30 bits */
	}
	/* GSL's default error handler aborts; the library never does: errors are return codes */
	gsl_error_handler_t *previous = gsl_set_error_handler_off();
	gsl_qrng *q = gsl_qrng_alloc(gsl_qrng_sobol, (unsigned)dim);
	int rc = q ? 0 : -2;
	double x[SEQUENCE_MAX_DIM];
	for (long j = 0; j < N && rc == 0; ++j) {
		if (j == 0) /* the sequence's point 0, which GSL skips: with it the first 2^m points are a net */
			for (int v = 0; v < dim; ++v) x[v] = 0.0;
		else if (gsl_qrng_get(q, x) != 0)
			rc = -2;
		for (int v = 0; v < dim && rc == 0; ++v) {
			uint32_t bits = (uint32_t)(x[v] * scale) ^ shift[v];
			u[(size_t)j * dim + v] = ((double)bits + 0.5) / scale;
		}
	}
	if (q) gsl_qrng_free(q);
	gsl_set_error_handler(previous);
	return rc;
#else
	(void)N, (void)seed, (void)u;
	return -1;
#endif
}

/* ---- the estimators -------------------------------------------------------------------- */

/* the indices over the rows rows[0..n) (a bootstrap resample repeats rows) */
static double indices(const double *fA, const double *fB, const double *fAB, long N, int k, const long *rows,
                      long n, double *s1, double *st)
{
	double mean = 0.0;
	for (long j = 0; j < n; ++j) mean += fA[rows[j]] + fB[rows[j]];
	mean /= 2.0 * n;
	double var = 0.0;
	for (long j = 0; j < n; ++j) {
		double a = fA[rows[j]] - mean, b = fB[rows[j]] - mean;
		var += a * a + b * b;
	}
	var /= 2.0 * n - 1.0;
	for (int i = 0; i < k; ++i) {
		double first = 0.0, total = 0.0;
		const double *fi = fAB + (size_t)i * N;
		for (long j = 0; j < n; ++j) {
			long r = rows[j];
			/* f_B centred: the same expectation, without the variance that a large mean
			 * against a small spread (a final speed of 0.65 +- 0.01 m/s) adds */
			first += (fB[r] - mean) * (fi[r] - fA[r]);
			total += (fA[r] - fi[r]) * (fA[r] - fi[r]);
		}
		s1[i] = var > 0 ? first / n / var : NAN;
		st[i] = var > 0 ? total / (2.0 * n) / var : NAN;
	}
	return var;
}

static int cmpDouble(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* the p quantile (type 7) of v[n], sorted in place; NaN-free */
static double quantile(double *v, long n, double p)
{
	if (n == 0) return NAN;
	qsort(v, (size_t)n, sizeof *v, cmpDouble);
	double h = (n - 1) * p;
	long lo = (long)floor(h);
	long hi = lo + 1 < n ? lo + 1 : lo;
	return v[lo] + (h - lo) * (v[hi] - v[lo]);
}

int ssSobol_Estimate(const double *fA, const double *fB, const double *fAB, long N, int k, int bootstrap,
                     uint64_t seed, ssSobolIndex *out, long *used, double *variance)
{
	for (int i = 0; i < k; ++i) out[i].s1 = out[i].st = out[i].s1Lo = out[i].s1Hi = out[i].stLo = out[i].stHi = NAN;
	if (used) *used = 0;
	if (variance) *variance = NAN;
	long *rows = zcalloc((size_t)N, sizeof *rows);
	double *s1 = zcalloc((size_t)k, sizeof *s1), *st = zcalloc((size_t)k, sizeof *st);
	double *bs1 = NULL, *bst = NULL;
	long *pick = NULL;
	int rc = -1;
	if (!rows || !s1 || !st) goto done;
	if (bootstrap > 0) {
		bs1 = zcalloc((size_t)bootstrap * k, sizeof *bs1);
		bst = zcalloc((size_t)bootstrap * k, sizeof *bst);
		pick = zcalloc((size_t)N, sizeof *pick);
		if (!bs1 || !bst || !pick) goto done;
	}
	long n = 0;
	for (long j = 0; j < N; ++j) {
		int ok = isfinite(fA[j]) && isfinite(fB[j]);
		for (int i = 0; i < k && ok; ++i) ok = isfinite(fAB[(size_t)i * N + j]);
		if (ok) rows[n++] = j;
	}
	if (used) *used = n;
	double var = n > 1 ? indices(fA, fB, fAB, N, k, rows, n, s1, st) : NAN;
	for (int i = 0; i < k; ++i) {
		out[i].s1 = n > 1 ? s1[i] : NAN;
		out[i].st = n > 1 ? st[i] : NAN;
		out[i].s1Lo = out[i].s1Hi = out[i].stLo = out[i].stHi = NAN;
	}
	if (variance) *variance = var;
	if (bootstrap > 0 && n > 1) {
		for (int b = 0; b < bootstrap; ++b) {
			/* resample b: row j of it is rows[u * n], u from Philox {seed, b} counter j */
			for (long j = 0; j < n; j += 4) {
				uint64_t w[4];
				ssMc_Philox(seed, 0x736f626f6cULL /* "sobol" */, (uint64_t)b, (uint64_t)j, 0, 0, w);
				for (int q = 0; q < 4 && j + q < n; ++q) {
					long r = (long)(ssMc_U01(w[q]) * n);
					pick[j + q] = rows[r < n ? r : n - 1];
				}
			}
			indices(fA, fB, fAB, N, k, pick, n, s1, st);
			for (int i = 0; i < k; ++i) {
				bs1[(size_t)i * bootstrap + b] = s1[i];
				bst[(size_t)i * bootstrap + b] = st[i];
			}
		}
		for (int i = 0; i < k; ++i) {
			double *a = bs1 + (size_t)i * bootstrap, *c = bst + (size_t)i * bootstrap;
			long na = 0, nc = 0;
			for (int b = 0; b < bootstrap; ++b) {
				if (isfinite(a[b])) a[na++] = a[b];
				if (isfinite(c[b])) c[nc++] = c[b];
			}
			out[i].s1Lo = quantile(a, na, 0.025);
			out[i].s1Hi = quantile(a, na, 0.975);
			out[i].stLo = quantile(c, nc, 0.025);
			out[i].stHi = quantile(c, nc, 0.975);
		}
	}
	rc = 0;
done:
	free(rows), free(s1), free(st), free(bs1), free(bst), free(pick);
	return rc;
}

/* A and B (N rows of nd values each) from the Sobol' sequence: row j of A is the standard
 * normal map of rare (mc/stdnormal.h) at the normal quantiles of point j's first dim
 * coordinates, B's at its other dim; the map gives each dispersion its campaign
 * distribution (shared draws one variable, truncation, groups). 0, -1 bad input, -2 out of
 * memory. */
static int sequenceBase(const ssScenario *s, const ssStdNormalMap *map, long N, uint64_t seed, double *A, double *B)
{
	int dim = map->dim, nd = s->dispersionCount;
	double *x = calloc((size_t)N * 2 * dim + 1, sizeof *x);
	double *z = calloc((size_t)dim + 1, sizeof *z);
	int rc = x && z ? ssSobol_SequencePoints(2 * dim, N, seed, x) : -2;
	for (long j = 0; rc == 0 && j < N; ++j)
		for (int half = 0; half < 2; ++half) {
			const double *p = x + (size_t)j * 2 * dim + (size_t)half * dim;
			for (int v = 0; v < dim; ++v) z[v] = ssMc_NormalQuantile(p[v]);
			ssStdNormal_ToValues(map, z, (half ? B : A) + (size_t)j * nd);
		}
	free(x), free(z);
	return rc;
}

int ssSobol_Run(const ssScenario *s, const ssSobolOptions *opt, const char *const *names, int nameCount,
                ssSobolResult *res, ssDiag *diag)
{
	memset(res, 0, sizeof *res);
	ssSobolOptions def;
	ssSobol_DefaultOptions(&def);
	if (!opt) opt = &def;
	long N = opt->base;
	uint64_t seed = opt->seed;
	int bootstrap = opt->bootstrap;
	res->base = N;
	res->bootstrap = bootstrap;
	res->seed = seed;
	res->paramCount = ssSens_Params(s, &res->params);
	if (res->paramCount < 0) {
		res->paramCount = 0;
		ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, NULL, "out of memory (the parameter list)");
		return -2;
	}
	int k = res->paramCount;
	if (k == 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, NULL, "no dispersed parameter: no Sobol' index to estimate");
		return -1;
	}
	res->outcomeCount = ssSens_Outcomes(s, names, nameCount, &res->outcomes, diag);
	if (res->outcomeCount < 0) {
		res->outcomeCount = 0;
		return res->outcomes ? -1 : -2; /* no list: out of memory (diag) */
	}
	int no = res->outcomeCount, nd = s->dispersionCount, nc = ssMc_OutcomeCount(s), nr = s->requirementCount;
	long points = N * (k + 2L);
	int rc = 0;
	const char *what = "the design";
	double *A = zcalloc((size_t)N * nd, sizeof *A), *B = zcalloc((size_t)N * nd, sizeof *B);
	double *values = zcalloc((size_t)points * nd, sizeof *values);
	double *outc = NULL, *reqv = NULL, *f = NULL;
	int *failed = NULL;
	ssStdNormalMap map;
	int haveMap = 0;
	ssAtomicFile runsFile;
	FILE *runsFp = NULL;
	if (!A || !B || !values) goto outOfMemory;
	if (ssStdNormal_Build(s, &map, diag) != 0) goto outOfMemory; /* its only failure */
	haveMap = 1;
	res->dim = map.dim;
	res->sampling = opt->sampling;
	if (res->sampling != SS_SOBOL_BASE_LHS && 2 * map.dim > ssSobol_SequenceMaxDim()) {
		char why[200];
		if (ssSobol_SequenceMaxDim() == 0)
			snprintf(why, sizeof why, "this build has no Sobol' sequence (GSL was not found when it was configured)");
		else
			snprintf(why, sizeof why, "the Sobol' sequence (GSL) has at most %d dimensions and the design needs 2 x %d",
			         ssSobol_SequenceMaxDim(), map.dim);
		if (res->sampling == SS_SOBOL_BASE_SEQUENCE) {
			ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, NULL, "--base sobol: %s; use --base lhs", why);
			rc = -1;
			goto done;
		}
		ssDiag_Add(diag, SS_DIAG_WARNING, s->path, 0, 0, NULL,
		           "%s: the base samples are two Latin hypercubes instead (less even, so the indices "
		           "scatter more at the same N)", why);
		res->sampling = SS_SOBOL_BASE_LHS;
	}
	if (res->sampling != SS_SOBOL_BASE_LHS) {
		res->sampling = SS_SOBOL_BASE_SEQUENCE;
		int got = sequenceBase(s, &map, N, seed, A, B);
		if (got == -2) goto outOfMemory;
		if (got != 0) {
			ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, NULL, "the Sobol' sequence refused %d dimensions", 2 * map.dim);
			rc = -1;
			goto done;
		}
	} else {
		/* two independent Latin hypercubes of the scenario (mc's sampler, so shared draws,
		 * truncation and groups are as in a campaign); B from another seed */
		uint64_t seedB = seed ^ 0x9e3779b97f4a7c15ULL;
		for (long j = 0; j < N; ++j)
			if (ssMc_Draw(s, seed, j, N, SS_SAMPLING_LHS, A + (size_t)j * nd, diag) != 0 ||
			    ssMc_Draw(s, seedB, j, N, SS_SAMPLING_LHS, B + (size_t)j * nd, diag) != 0) {
				rc = -1;
				goto done;
			}
	}
	/* the k + 2 blocks of N points: A, B, AB_1 .. AB_k */
	memcpy(values, A, (size_t)N * nd * sizeof *A);
	memcpy(values + (size_t)N * nd, B, (size_t)N * nd * sizeof *B);
	for (int i = 0; i < k; ++i) {
		double *blk = values + (size_t)(2 + i) * N * nd;
		memcpy(blk, A, (size_t)N * nd * sizeof *A);
		const ssSensParam *par = &res->params[i];
		for (long j = 0; j < N; ++j)
			for (int m = 0; m < par->memberCount; ++m)
				blk[(size_t)j * nd + par->members[m]] = B[(size_t)j * nd + par->members[m]];
	}
	free(A), free(B);
	A = B = NULL;
	what = "the runs' outcomes";
	outc = zcalloc((size_t)points * nc, sizeof *outc);
	reqv = zcalloc((size_t)points * (nr ? nr : 1), sizeof *reqv);
	failed = zcalloc((size_t)points, sizeof *failed);
	if (!outc || !reqv || !failed) goto outOfMemory;
	if (opt->runsPath) {
		runsFp = ssAtomic_Open(&runsFile, opt->runsPath);
		char *header = runsFp ? ssMc_RunsHeader(s) : NULL;
		if (header) fputs(header, runsFp);
		free(header);
		if (!runsFp || !header) {
			ssDiag_Add(diag, SS_DIAG_ERROR, opt->runsPath, 0, 0, NULL, "cannot write runs.csv: %s",
			           runsFp ? "out of memory for its header" : strerror(errno));
			rc = runsFp ? -2 : -3;
			goto done;
		}
	}
	res->failedRuns = ssAna_RunPointsRows(s, points, values, outc, nr ? reqv : NULL, failed, res->message,
	                                      sizeof res->message, ssAna_Jobs(), 0, runsFp ? writeRow : NULL, runsFp);
	if (res->failedRuns < 0) {
		res->failedRuns = 0;
		if (runsFp && ferror(runsFp)) {
			ssDiag_Add(diag, SS_DIAG_ERROR, opt->runsPath, 0, 0, NULL, "cannot write runs.csv: %s", strerror(errno));
			rc = -3;
			goto done;
		}
		goto outOfMemory;
	}
	if (runsFp) {
		int bad = ferror(runsFp);
		if (bad) ssAtomic_Abort(&runsFile);
		if (bad || ssAtomic_Commit(&runsFile) != 0) {
			runsFp = NULL;
			ssDiag_Add(diag, SS_DIAG_ERROR, opt->runsPath, 0, 0, NULL, "cannot write runs.csv: %s", strerror(errno));
			rc = -3;
			goto done;
		}
		runsFp = NULL;
	}
	res->runs = points;
	free(values);
	values = NULL;
	what = "the indices";
	res->index = zcalloc((size_t)no * k, sizeof *res->index);
	res->variance = zcalloc((size_t)no, sizeof(double));
	res->mean = zcalloc((size_t)no, sizeof(double));
	res->rowsUsed = zcalloc((size_t)no, sizeof(long));
	f = zcalloc((size_t)points, sizeof *f);
	if (!res->index || !res->variance || !res->mean || !res->rowsUsed || !f) goto outOfMemory;
	for (int o = 0; o < no; ++o) {
		const ssSensOutcome *oc = &res->outcomes[o];
		double sum = 0;
		for (long q = 0; q < points; ++q) {
			f[q] = failed[q] ? NAN : oc->column >= 0 ? outc[(size_t)q * nc + oc->column] : reqv[(size_t)q * nr + oc->requirement];
			if (q < 2 * N && isfinite(f[q])) sum += f[q];
		}
		if (ssSobol_Estimate(f, f + N, f + 2 * N, N, k, bootstrap, seed + (uint64_t)o, res->index + (size_t)o * k,
		                     &res->rowsUsed[o], &res->variance[o]) != 0)
			goto outOfMemory;
		res->mean[o] = sum / (2.0 * N);
	}
	goto done;
outOfMemory:
	ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, NULL, "out of memory (%s)", what);
	rc = -2;
done:
	if (runsFp) ssAtomic_Abort(&runsFile);
	if (haveMap) ssStdNormal_Free(&map);
	free(A), free(B), free(values), free(f), free(outc), free(reqv), free(failed);
	return rc;
}

static void jsonNumber(FILE *fp, double v)
{
	if (isfinite(v)) fprintf(fp, "%.10g", v);
	else fputs("null", fp);
}

static void jsonString(FILE *fp, const char *s)
{
	fputc('"', fp);
	for (; s && *s; ++s) {
		if (*s == '"' || *s == '\\') fputc('\\', fp);
		if ((unsigned char)*s >= 0x20) fputc(*s, fp);
	}
	fputc('"', fp);
}

int ssSobol_WriteJson(const ssScenario *s, const ssSobolResult *res, const char *path)
{
	ssAtomicFile af;
	FILE *fp = ssAtomic_Open(&af, path);
	if (!fp) return -1;
	int k = res->paramCount;
	fprintf(fp, "{\n  \"kind\": \"sobol\",\n  \"scenario\": {\"path\": ");
	jsonString(fp, s->path);
	fprintf(fp, ", \"hash\": \"%s\"},\n", s->hash);
	fprintf(fp, "  \"method\": {\"design\": \"%s\", \"base_samples\": \"%s\", "
	            "\"first_order\": \"Saltelli 2010, centred: mean((fB - f0) (fABi - fA)) / V\", "
	            "\"total\": \"Jansen 1999: mean((fA - fABi)^2) / (2 V)\", "
	            "\"interval\": \"95 %% bootstrap percentile\", \"bootstrap\": %d, \"base\": %ld, "
	            "\"runs\": %ld, \"failed_runs\": %ld, \"seed\": %llu},\n",
	        res->sampling == SS_SOBOL_BASE_SEQUENCE
	            ? "Saltelli, A and B the two halves of a digitally shifted Sobol' sequence (GSL gsl_qrng_sobol)"
	            : "Saltelli, A and B independent Latin hypercubes",
	        ssSobol_BaseName(res->sampling), res->bootstrap, res->base, res->runs, res->failedRuns,
	        (unsigned long long)res->seed);
	fprintf(fp, "  \"outcomes\": [\n");
	for (int o = 0; o < res->outcomeCount; ++o) {
		const ssSensOutcome *oc = &res->outcomes[o];
		fprintf(fp, "    {\"name\": ");
		jsonString(fp, oc->name);
		fprintf(fp, ", \"unit\": ");
		jsonString(fp, oc->unit);
		fprintf(fp, ", \"mean\": ");
		jsonNumber(fp, res->mean[o]);
		fprintf(fp, ", \"variance\": ");
		jsonNumber(fp, res->variance[o]);
		fprintf(fp, ", \"rows_used\": %ld, \"indices\": [\n", res->rowsUsed[o]);
		for (int p = 0; p < k; ++p) {
			const ssSobolIndex *x = &res->index[(size_t)o * k + p];
			char name[256];
			ssSens_ParamName(s, &res->params[p], name, sizeof name);
			fprintf(fp, "      {\"parameter\": ");
			jsonString(fp, name);
			const double v[6] = {x->s1, x->s1Lo, x->s1Hi, x->st, x->stLo, x->stHi};
			const char *key[6] = {"first_order", "first_order_lo", "first_order_hi", "total", "total_lo", "total_hi"};
			for (int q = 0; q < 6; ++q) {
				fprintf(fp, ", \"%s\": ", key[q]);
				jsonNumber(fp, v[q]);
			}
			fprintf(fp, "}%s\n", p + 1 < k ? "," : "");
		}
		fprintf(fp, "    ]}%s\n", o + 1 < res->outcomeCount ? "," : "");
	}
	fprintf(fp, "  ]\n}\n");
	if (ferror(fp)) {
		ssAtomic_Abort(&af);
		return -1;
	}
	return ssAtomic_Commit(&af);
}

/* parameters of outcome o by decreasing total index */
static void order(const ssSobolResult *res, int o, int *ord)
{
	int k = res->paramCount;
	for (int p = 0; p < k; ++p) ord[p] = p;
	for (int i = 1; i < k; ++i) {
		int p = ord[i], j = i;
		double v = res->index[(size_t)o * k + p].st;
		if (!isfinite(v)) v = -HUGE_VAL;
		while (j > 0) {
			double w = res->index[(size_t)o * k + ord[j - 1]].st;
			if (!isfinite(w)) w = -HUGE_VAL;
			if (w >= v) break;
			ord[j] = ord[j - 1];
			--j;
		}
		ord[j] = p;
	}
}

int ssSobol_WriteFigures(const ssScenario *s, const ssSobolResult *res, const char *dir, ssFigureList *figs)
{
	int k = res->paramCount;
	int *ord = zcalloc((size_t)k, sizeof *ord);
	if (!ord) return -1;
	for (int o = 0; o < res->outcomeCount; ++o) {
		const ssSensOutcome *oc = &res->outcomes[o];
		char stem[180], fig[200], title[400], q[480];
		ssAna_Stem(stem, sizeof stem, oc->name);
		snprintf(fig, sizeof fig, "sobol_%s", stem);
		ssAtomicFile af;
		FILE *fp = ssAna_GpBegin(dir, fig, &af);
		if (!fp) {
			free(ord);
			return -1;
		}
		order(res, o, ord);
		int shown = k < 15 ? k : 15;
		fprintf(fp, "$idx << EOD\n");
		for (int i = 0; i < shown; ++i) {
			const ssSobolIndex *x = &res->index[(size_t)o * k + ord[i]];
			char name[256];
			ssSens_ParamName(s, &res->params[ord[i]], name, sizeof name);
			for (char *c = name; *c; ++c)
				if (*c == ',' || *c == '"') *c = ' ';
			fprintf(fp, "%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%s\n", i, x->s1, x->s1Lo, x->s1Hi, x->st, x->stLo, x->stHi,
			        name);
		}
		fprintf(fp, "EOD\n");
		ssAna_GpLoop(fp, fig);
		snprintf(title, sizeof title, "Sobol' indices of %s (N = %ld, %ld runs; bars: 95 %% bootstrap interval)",
		         oc->name, res->base, res->runs);
		fprintf(fp, "  set title %s\n", ssAna_GpQuote(q, sizeof q, title));
		fprintf(fp, "  set ylabel \"share of the variance\"\n"
		            "  set style fill solid 0.6 border -1\n  set boxwidth 0.35\n"
		            "  set xtics rotate by -35 left font \",9\"\n  set bmargin 12\n"
		            "  set xrange [-0.6:%d.6]\n  set yrange [-0.05:1.05]\n  set key top right box opaque\n"
		            "  plot $idx using ($1-0.18):2:xtic(8) with boxes lc rgb \"#1f77b4\" title \"first order S_i\", \\\n"
		            "       $idx using ($1-0.18):2:3:4 with yerrorbars lc rgb \"black\" pt 0 notitle, \\\n"
		            "       $idx using ($1+0.18):5 with boxes lc rgb \"#ff7f0e\" title \"total ST_i\", \\\n"
		            "       $idx using ($1+0.18):5:6:7 with yerrorbars lc rgb \"black\" pt 0 notitle\n",
		        shown - 1);
		if (ssAna_GpEnd(fp, &af) != 0) {
			free(ord);
			return -1;
		}
		snprintf(title, sizeof title, "Sobol' indices of %s", oc->name);
		ssAna_FigureAdd(figs, fig, title);
	}
	free(ord);
	return 0;
}

int ssSobol_Print(const ssScenario *s, const ssSobolResult *res, FILE *out)
{
	int k = res->paramCount;
	int *ord = zcalloc((size_t)k, sizeof *ord);
	if (!ord) return -1;
	for (int o = 0; o < res->outcomeCount; ++o) {
		const ssSensOutcome *oc = &res->outcomes[o];
		double sum1 = 0;
		for (int p = 0; p < k; ++p) {
			double v = res->index[(size_t)o * k + p].s1;
			if (isfinite(v)) sum1 += v;
		}
		fprintf(out, "\n%s: mean %.6g %s, sd %.4g %s over %ld rows; sum of first-order indices %.3f "
		             "(1 - sum: the share of interactions)\n",
		        oc->name, res->mean[o] / oc->userScale, oc->userUnit, sqrt(res->variance[o]) / oc->userScale,
		        oc->userUnit, res->rowsUsed[o], sum1);
		fprintf(out, "  %-44s %22s %22s\n", "parameter", "first order [95 %]", "total [95 %]");
		order(res, o, ord);
		for (int i = 0; i < k; ++i) {
			const ssSobolIndex *x = &res->index[(size_t)o * k + ord[i]];
			char name[256], a[64], b[64];
			ssSens_ParamName(s, &res->params[ord[i]], name, sizeof name);
			snprintf(a, sizeof a, "%.3f [%.3f, %.3f]", x->s1, x->s1Lo, x->s1Hi);
			snprintf(b, sizeof b, "%.3f [%.3f, %.3f]", x->st, x->stLo, x->stHi);
			fprintf(out, "  %-44s %22s %22s\n", name, a, b);
		}
	}
	free(ord);
	return 0;
}

void ssSobol_Free(ssSobolResult *res)
{
	ssSens_FreeParams(res->params, res->paramCount);
	free(res->outcomes);
	free(res->index);
	free(res->variance);
	free(res->mean);
	free(res->rowsUsed);
	memset(res, 0, sizeof *res);
}
