/* Subset simulation, FORM and importance sampling on a standard normal limit state
 * (rare.h, docs/rare_events.md). */
#include "analysis/rare.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mc/mc.h"

void ssRare_DefaultOptions(ssRareOptions *opt)
{
	memset(opt, 0, sizeof *opt);
	opt->method = SS_RARE_SUBSET;
	opt->perLevel = 1000;
	opt->p0 = 0.1;
	opt->seed = 1;
	opt->maxLevels = 20;
	opt->proposalSd = 0.6;
	opt->gradientStep = 0.05;
	opt->maxIterations = 50;
	opt->tolerance = 1e-3;
}

const char *ssRare_MethodName(ssRareMethod m)
{
	switch (m) {
	case SS_RARE_SUBSET: return "subset";
	case SS_RARE_FORM: return "form";
	case SS_RARE_IS: return "is";
	}
	return "?";
}

void ssRare_FreeResult(ssRareResult *res)
{
	free(res->designPoint);
	free(res->alpha);
	res->designPoint = res->alpha = NULL;
}

/* ---- streams --------------------------------------------------------------------------- */

/* Stream identities: one per method, so the methods never share a number. */
static uint64_t methodStream(char method)
{
	char name[16];
	snprintf(name, sizeof name, "rare:%c", method);
	return ssMc_Hash(name);
}

double ssRare_StreamNormal(uint64_t seed, char method, int level, long chain, long step, int j,
                           int word)
{
	uint64_t w[4];
	ssMc_Philox(seed, methodStream(method), (uint64_t)level, (uint64_t)chain, (uint64_t)step,
	            (uint64_t)j, w);
	return ssMc_NormalQuantile(ssMc_U01(w[word & 3]));
}

/* A failed run (NaN) counts as a failure: it sorts below every margin. */
static double failureValue(double g) { return isnan(g) ? -HUGE_VAL : g; }

static int evaluate(ssRareLimitFn fn, void *ctx, int count, int dim, const double *u,
                    const ssRareTag *tags, double *g, ssRareResult *res)
{
	int rc = fn(ctx, count, dim, u, tags, g);
	if (rc != 0) return rc;
	for (int i = 0; i < count; ++i) {
		++res->runs;
		if (isnan(g[i])) ++res->undefinedRuns;
		if (isnan(g[i]) || g[i] < 0.0) ++res->failures;
	}
	return 0;
}

/* ---- subset simulation ------------------------------------------------------------------ */

typedef struct Ranked {
	double g;
	long index;
} Ranked;

static int cmpRanked(const void *pa, const void *pb)
{
	const Ranked *a = pa, *b = pb;
	if (a->g < b->g) return -1;
	if (a->g > b->g) return 1;
	return a->index < b->index ? -1 : (a->index > b->index);
}

/* Au and Beck (2001) eq 27-29: the correlation factor gamma of a level's estimate from its
 * chains (chain j's step l is sample j * ns + l), indicator inside[], probability p. */
static double chainGamma(const unsigned char *inside, long nc, long ns, double p)
{
	long n = nc * ns;
	double r0 = p * (1.0 - p);
	if (!(r0 > 0.0)) return 0.0;
	double gamma = 0.0;
	for (long k = 1; k < ns; ++k) {
		double sum = 0.0;
		for (long j = 0; j < nc; ++j)
			for (long l = 0; l + k < ns; ++l) sum += inside[j * ns + l] && inside[j * ns + l + k];
		double rk = sum / (double)(n - k * nc) - p * p;
		gamma += 2.0 * (1.0 - (double)(k * nc) / (double)n) * (rk / r0);
	}
	return gamma;
}

static int subsetSimulation(ssRareLimitFn fn, void *ctx, int dim, const ssRareOptions *opt,
                            ssRareResult *res)
{
	long n = opt->perLevel;
	long nc = (long)floor(opt->p0 * (double)n + 0.5);
	if (nc < 1 || nc >= n || n % nc != 0) {
		snprintf(res->message, sizeof res->message,
		         "subset simulation needs N p0 and 1 / p0 whole numbers (N = %ld, p0 = %g)", n,
		         opt->p0);
		return -1;
	}
	long ns = n / nc;
	double p0 = (double)nc / (double)n;
	res->perLevel = n;
	res->p0 = p0;
	double *u = malloc((size_t)n * (size_t)dim * sizeof *u);
	double *g = malloc((size_t)n * sizeof *g);
	double *nu = malloc((size_t)n * (size_t)dim * sizeof *nu);
	double *ng = malloc((size_t)n * sizeof *ng);
	double *cand = malloc((size_t)nc * (size_t)dim * sizeof *cand);
	double *cg = malloc((size_t)nc * sizeof *cg);
	double *spread = malloc((size_t)dim * sizeof *spread);
	double *sigma = malloc((size_t)dim * sizeof *sigma);
	double *corr = malloc((size_t)dim * sizeof *corr);
	double lambda = opt->proposalSd;
	ssRareTag *tags = malloc((size_t)n * sizeof *tags);
	Ranked *rank = malloc((size_t)n * sizeof *rank);
	unsigned char *inside = malloc((size_t)n);
	int rc = 0;
	if (!u || !g || !nu || !ng || !cand || !cg || !spread || !sigma || !corr || !tags || !rank || !inside) {
		snprintf(res->message, sizeof res->message, "out of memory");
		rc = -1;
		goto done;
	}
	/* level 0: plain Monte Carlo in standard normal space */
	for (long i = 0; i < n; ++i) {
		for (int j = 0; j < dim; ++j)
			u[i * dim + j] = ssRare_StreamNormal(opt->seed, 'S', 0, i, 0, j, 0);
		tags[i] = (ssRareTag){'S', 0, i, 0};
	}
	long before = res->runs;
	rc = evaluate(fn, ctx, (int)n, dim, u, tags, g, res);
	if (rc) {
		rc = 1;
		goto done;
	}
	double estimate = 1.0, cov2 = 0.0, acceptance = NAN;
	int maxLevels = opt->maxLevels < SS_RARE_MAX_LEVELS ? opt->maxLevels : SS_RARE_MAX_LEVELS;
	for (int lev = 0;; ++lev) {
		ssRareLevel *L = &res->level[lev];
		L->runs = res->runs - before;
		L->acceptance = acceptance;
		res->levelCount = lev + 1;
		for (long i = 0; i < n; ++i) rank[i] = (Ranked){failureValue(g[i]), i};
		qsort(rank, (size_t)n, sizeof *rank, cmpRanked);
		long failing = 0;
		for (long i = 0; i < n; ++i) failing += rank[i].g < 0.0;
		double threshold = rank[nc - 1].g;
		int last = failing >= nc || lev + 1 >= maxLevels ||
		           (lev > 0 && !(threshold < res->level[lev - 1].threshold));
		double p;
		if (last) {
			p = (double)failing / (double)n;
			for (long i = 0; i < n; ++i) inside[i] = failureValue(g[i]) < 0.0;
			L->threshold = 0.0;
			res->converged = failing >= nc;
			if (failing < nc && lev + 1 >= maxLevels)
				snprintf(res->message, sizeof res->message,
				         "stopped at the level limit (%d) with %ld of %ld samples failing: the "
				         "estimate rests on few failures",
				         maxLevels, failing, n);
			else if (failing < nc)
				snprintf(res->message, sizeof res->message,
				         "the level threshold stopped decreasing (%.6g): the margin does not "
				         "fall further in the samples' region",
				         threshold);
		} else {
			p = p0;
			L->threshold = threshold;
			for (long i = 0; i < n; ++i) inside[i] = failureValue(g[i]) <= threshold;
		}
		L->conditional = p;
		L->gamma = lev == 0 ? 0.0 : chainGamma(inside, nc, ns, p);
		L->cov = p > 0.0 ? sqrt((1.0 - p) / ((double)n * p) * (1.0 + L->gamma)) : HUGE_VAL;
		estimate *= p;
		cov2 += L->cov * L->cov;
		L->estimate = estimate;
		L->estimateCov = sqrt(cov2);
		if (last) break;
		/* the next level: nc chains of ns samples each, seeded by the nc smallest margins
		 * (each seed is its chain's step 0, so it is not evaluated again) */
		before = res->runs;
		for (long c = 0; c < nc; ++c) {
			long src = rank[c].index;
			memcpy(&nu[c * ns * dim], &u[src * dim], (size_t)dim * sizeof *u);
			ng[c * ns] = g[src];
		}
		/* adaptive conditional sampling (Papaioannou et al. 2015): component j proposes
		 * xi = rho_j u_j + sigma_j z, sigma_j = min(1, lambda s_j), rho_j^2 = 1 - sigma_j^2,
		 * which leaves the standard normal invariant without a Metropolis test, so only
		 * the level test g <= b rejects; s_j is the seeds' spread and lambda is steered
		 * after every batch of moves toward the acceptance 0.44 (decreasing steps) */
		for (int j = 0; j < dim; ++j) {
			double m = 0.0, v = 0.0;
			for (long c = 0; c < nc; ++c) m += nu[c * ns * dim + j] / (double)nc;
			for (long c = 0; c < nc; ++c) {
				double e = nu[c * ns * dim + j] - m;
				v += e * e / (double)(nc > 1 ? nc - 1 : 1);
			}
			spread[j] = sqrt(v) > 0.0 ? sqrt(v) : 1.0;
		}
		long accepted = 0, moves = 0;
		for (long step = 1; step < ns; ++step) {
			for (int j = 0; j < dim; ++j) {
				sigma[j] = fmin(1.0, lambda * spread[j]);
				corr[j] = sqrt(1.0 - sigma[j] * sigma[j]);
			}
			for (long c = 0; c < nc; ++c) {
				const double *cur = &nu[(c * ns + step - 1) * dim];
				double *x = &cand[c * dim];
				for (int j = 0; j < dim; ++j)
					x[j] = corr[j] * cur[j] +
					       sigma[j] * ssRare_StreamNormal(opt->seed, 'S', lev + 1, c, step, j, 0);
				tags[c] = (ssRareTag){'S', lev + 1, c, step};
			}
			rc = evaluate(fn, ctx, (int)nc, dim, cand, tags, cg, res);
			if (rc) {
				rc = 1;
				goto done;
			}
			long acceptedNow = 0;
			for (long c = 0; c < nc; ++c) {
				long at = c * ns + step;
				++moves;
				if (failureValue(cg[c]) <= threshold) {
					memcpy(&nu[at * dim], &cand[c * dim], (size_t)dim * sizeof *u);
					ng[at] = cg[c];
					++acceptedNow;
				} else {
					memcpy(&nu[at * dim], &nu[(at - 1) * dim], (size_t)dim * sizeof *u);
					ng[at] = ng[at - 1];
				}
			}
			accepted += acceptedNow;
			lambda *= exp(((double)acceptedNow / (double)nc - 0.44) / sqrt((double)step));
		}
		acceptance = moves > 0 ? (double)accepted / (double)moves : NAN;
		double *t = u;
		u = nu;
		nu = t;
		t = g;
		g = ng;
		ng = t;
	}
	res->probability = estimate;
	res->cov = sqrt(cov2);
done:
	free(u);
	free(g);
	free(nu);
	free(ng);
	free(cand);
	free(cg);
	free(spread);
	free(sigma);
	free(corr);
	free(tags);
	free(rank);
	free(inside);
	return rc;
}

/* ---- FORM --------------------------------------------------------------------------------- */

static double dot(const double *a, const double *b, int n)
{
	double s = 0.0;
	for (int i = 0; i < n; ++i) s += a[i] * b[i];
	return s;
}

/* g and its central-difference gradient at u (1 + 2 dim evaluations in one batch; a failed
 * side point falls back to the one-sided difference). Returns 0, 1 (stopped), 2 (g or the
 * gradient undefined). */
static int valueAndGradient(ssRareLimitFn fn, void *ctx, int dim, const double *u, int iter,
                            double h, double *work, ssRareTag *tags, double *gv, double *gu,
                            double *grad, ssRareResult *res)
{
	int count = 1 + 2 * dim;
	for (int i = 0; i < count; ++i) {
		memcpy(&work[i * dim], u, (size_t)dim * sizeof *u);
		if (i > 0) work[i * dim + (i - 1) / 2] += (i % 2 ? -h : h);
		tags[i] = (ssRareTag){'F', iter, i - 1, 0};
	}
	if (evaluate(fn, ctx, count, dim, work, tags, gv, res)) return 1;
	*gu = gv[0];
	if (isnan(gv[0])) return 2;
	for (int j = 0; j < dim; ++j) {
		double gm = gv[1 + 2 * j], gp = gv[2 + 2 * j];
		if (!isnan(gm) && !isnan(gp))
			grad[j] = (gp - gm) / (2.0 * h);
		else if (!isnan(gp))
			grad[j] = (gp - gv[0]) / h;
		else if (!isnan(gm))
			grad[j] = (gv[0] - gm) / h;
		else
			return 2;
	}
	return 0;
}

static int form(ssRareLimitFn fn, void *ctx, int dim, const ssRareOptions *opt, ssRareResult *res)
{
	int count = 1 + 2 * dim;
	double *u = calloc((size_t)dim, sizeof *u);
	double *grad = calloc((size_t)dim, sizeof *grad);
	double *step = calloc((size_t)dim, sizeof *step);
	double *trial = calloc((size_t)dim, sizeof *trial);
	double *work = calloc((size_t)count * (size_t)dim, sizeof *work);
	double *gv = calloc((size_t)count, sizeof *gv);
	ssRareTag *tags = calloc((size_t)count, sizeof *tags);
	res->designPoint = calloc((size_t)dim, sizeof *res->designPoint);
	res->alpha = calloc((size_t)dim, sizeof *res->alpha);
	int rc = 0;
	if (!u || !grad || !step || !trial || !work || !gv || !tags || !res->designPoint || !res->alpha) {
		snprintf(res->message, sizeof res->message, "out of memory");
		rc = -1;
		goto done;
	}
	long before = res->runs;
	double gu = NAN, g0 = NAN, c = 0.0;
	res->beta = NAN;
	res->pForm = NAN;
	for (int iter = 0; iter < opt->maxIterations; ++iter) {
		int vr = valueAndGradient(fn, ctx, dim, u, iter, opt->gradientStep, work, tags, gv, &gu,
		                          grad, res);
		if (vr == 1) {
			rc = 1;
			goto done;
		}
		if (vr == 2) {
			snprintf(res->message, sizeof res->message,
			         "a run failed at FORM iteration %d (the margin or its gradient is undefined "
			         "there)",
			         iter);
			break;
		}
		if (iter == 0) g0 = gu;
		double gn = sqrt(dot(grad, grad, dim));
		if (!(gn > 0.0)) {
			snprintf(res->message, sizeof res->message,
			         "the margin's gradient vanishes at FORM iteration %d: no direction to "
			         "the failure domain",
			         iter);
			break;
		}
		for (int j = 0; j < dim; ++j) res->alpha[j] = -grad[j] / gn;
		memcpy(res->designPoint, u, (size_t)dim * sizeof *u);
		res->gDesign = gu;
		res->iterations = iter;
		/* converged: on the limit state, and u on the line of the gradient through the
		 * origin (the optimality condition of the minimum-norm point) */
		double along = dot(res->alpha, u, dim), off2 = 0.0;
		for (int j = 0; j < dim; ++j) {
			double e = u[j] - along * res->alpha[j];
			off2 += e * e;
		}
		double gScale = fabs(g0) > 0.0 ? fabs(g0) : 1.0;
		if (iter > 0 && fabs(gu) <= opt->tolerance * gScale &&
		    sqrt(off2) <= opt->tolerance * fmax(1.0, sqrt(dot(u, u, dim)))) {
			res->converged = 1;
			break;
		}
		/* the HL-RF step to the linearised limit state's nearest point */
		double scale = (dot(grad, u, dim) - gu) / (gn * gn);
		for (int j = 0; j < dim; ++j) step[j] = scale * grad[j] - u[j];
		/* the merit function m(u) = |u|^2 / 2 + c |g(u)| with c > |u| / |grad| makes the
		 * step a descent direction (Zhang and Der Kiureghian 1995); the step is halved
		 * until m decreases */
		double cNeed = 2.0 * sqrt(dot(u, u, dim)) / gn + 10.0 / gn;
		if (cNeed > c) c = cNeed;
		double merit = 0.5 * dot(u, u, dim) + c * fabs(gu);
		double lambda = 1.0;
		int accepted = 0;
		for (int t = 0; t < 12; ++t, lambda *= 0.5) {
			for (int j = 0; j < dim; ++j) trial[j] = u[j] + lambda * step[j];
			ssRareTag tag = {'F', iter, -2, t};
			double gt;
			if (evaluate(fn, ctx, 1, dim, trial, &tag, &gt, res)) {
				rc = 1;
				goto done;
			}
			if (isnan(gt)) continue;
			if (0.5 * dot(trial, trial, dim) + c * fabs(gt) < merit || t == 11) {
				accepted = 1;
				break;
			}
		}
		if (!accepted) {
			snprintf(res->message, sizeof res->message,
			         "FORM line search found no defined point at iteration %d", iter);
			break;
		}
		memcpy(u, trial, (size_t)dim * sizeof *u);
		if (iter + 1 == opt->maxIterations)
			snprintf(res->message, sizeof res->message,
			         "FORM did not converge in %d iterations", opt->maxIterations);
	}
	res->gNominal = g0;
	res->formRuns = res->runs - before;
	if (isnan(g0)) goto done; /* not even the nominal point: beta stays undefined */
	double norm = sqrt(dot(res->designPoint, res->designPoint, dim));
	res->beta = (g0 < 0.0 ? -1.0 : 1.0) * norm;
	res->pForm = ssMc_NormalCdf(-res->beta);
done:
	free(u);
	free(grad);
	free(step);
	free(trial);
	free(work);
	free(gv);
	free(tags);
	return rc;
}

/* ---- importance sampling ------------------------------------------------------------------ */

/* Samples N(u*, I): weight phi(u) / phi(u - u*) = exp(-u*.z - |u*|^2 / 2) for u = u* + z. */
static int importanceSampling(ssRareLimitFn fn, void *ctx, int dim, const ssRareOptions *opt,
                              ssRareResult *res)
{
	long n = opt->perLevel;
	const int batch = 256;
	double *u = malloc((size_t)batch * (size_t)dim * sizeof *u);
	double *g = malloc((size_t)batch * sizeof *g);
	double *w = malloc((size_t)batch * sizeof *w);
	ssRareTag *tags = malloc((size_t)batch * sizeof *tags);
	int rc = 0;
	if (!u || !g || !w || !tags) {
		snprintf(res->message, sizeof res->message, "out of memory");
		rc = -1;
		goto done;
	}
	const double *center = res->designPoint;
	double c2 = dot(center, center, dim);
	/* running sums of the weighted indicator and its square */
	double sum = 0.0, sum2 = 0.0;
	long before = res->runs;
	for (long first = 0; first < n; first += batch) {
		int m = (int)(n - first < batch ? n - first : batch);
		for (int i = 0; i < m; ++i) {
			double cz = 0.0;
			for (int j = 0; j < dim; ++j) {
				double z = ssRare_StreamNormal(opt->seed, 'I', 0, first + i, 0, j, 0);
				u[i * dim + j] = center[j] + z;
				cz += center[j] * z;
			}
			w[i] = exp(-cz - 0.5 * c2);
			tags[i] = (ssRareTag){'I', 0, first + i, 0};
		}
		if (evaluate(fn, ctx, m, dim, u, tags, g, res)) {
			rc = 1;
			goto done;
		}
		for (int i = 0; i < m; ++i)
			if (failureValue(g[i]) < 0.0) {
				sum += w[i];
				sum2 += w[i] * w[i];
				++res->isFailures;
			}
	}
	res->isRuns = res->runs - before;
	double mean = sum / (double)n;
	double var = (sum2 / (double)n - mean * mean) / (double)(n - 1 > 0 ? n - 1 : 1);
	res->probability = mean;
	res->cov = mean > 0.0 ? sqrt(var > 0.0 ? var : 0.0) / mean : HUGE_VAL;
	if (res->isFailures == 0)
		snprintf(res->message, sizeof res->message,
		         "no importance sample failed: the design point may be wrong, or the failure "
		         "domain tiny around it");
done:
	free(u);
	free(g);
	free(w);
	free(tags);
	return rc;
}

int ssRare_Estimate(ssRareLimitFn fn, void *ctx, int dim, const ssRareOptions *opt,
                    ssRareResult *res)
{
	memset(res, 0, sizeof *res);
	res->method = opt->method;
	res->dim = dim;
	res->beta = res->pForm = res->gNominal = res->gDesign = NAN;
	if (dim < 1) {
		snprintf(res->message, sizeof res->message, "no random variable to work on");
		return -1;
	}
	if (opt->perLevel < 2 && opt->method != SS_RARE_FORM) {
		snprintf(res->message, sizeof res->message, "need at least 2 samples, not %ld",
		         opt->perLevel);
		return -1;
	}
	switch (opt->method) {
	case SS_RARE_SUBSET:
		return subsetSimulation(fn, ctx, dim, opt, res);
	case SS_RARE_FORM: {
		int rc = form(fn, ctx, dim, opt, res);
		res->probability = res->pForm;
		res->cov = NAN;
		return rc;
	}
	case SS_RARE_IS: {
		int rc = form(fn, ctx, dim, opt, res);
		if (rc != 0) return rc;
		int formConverged = res->converged;
		if (!isfinite(res->beta)) {
			res->probability = res->cov = NAN;
			res->converged = 0;
			return 0;
		}
		rc = importanceSampling(fn, ctx, dim, opt, res);
		res->converged = formConverged && res->isFailures > 0;
		return rc;
	}
	}
	snprintf(res->message, sizeof res->message, "unknown method %d", (int)opt->method);
	return -1;
}
