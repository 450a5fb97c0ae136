/*
 * The rare-event estimators (analysis/rare.h) on analytic limit states in standard normal
 * space, each with an exact probability computed here from erfc (never from the library):
 *
 *  1. linear g = beta - u1 in 4 dimensions, beta = 3, 4, 5 (P = Phi(-beta) = 1.35e-3,
 *     3.17e-5, 2.87e-7): FORM gives beta to 1e-9 (central differences are exact on a
 *     linear function, up to rounding) and its design point (beta, 0, 0, 0); subset
 *     simulation (N = 1000, p0 = 0.1) and importance sampling (N = 1000) are repeated over
 *     20 seeds: the observed spread sd(P_hat) / P must match the mean reported CoV within a
 *     factor 1.5 (the check; 20 values give the sd to ~16 %, so 1.5 is ~2.5 of its
 *     own standard errors), and the mean of the 20 estimates must lie within 3 standard
 *     errors of the mean (observed sd / sqrt 20) plus 5 % of P of the exact value (subset
 *     simulation has an O(1/N) bias of a few per cent; Au and Beck 2001 sect. 5);
 *  2. parabolic g = beta - u1 - (kappa / 2) u2^2, beta = 3, kappa = 0.2, in 2 dimensions:
 *     the design point stays (3, 0) so FORM gives beta = 3 and Phi(-3) = 1.35e-3, while the
 *     exact P = E[Phi(-(beta - kappa u2^2 / 2))] (Simpson over u2, 1e-9 relative) is 2.1e-3:
 *     FORM is off by the curvature, subset simulation and importance sampling must find the
 *     exact value within 3 of their reported CoVs (one seed each);
 *  3. correlated two variables through the scenario map (mc/stdnormal.h): x1 ~ N(10, 2^2),
 *     x2 ~ N(5, 1) in one correlation group with rho 0.8 and 0.6 (correlation 0.48),
 *     g = c - (x1 + x2) with c set for beta = 4: FORM gives beta = 4 to 1e-9 and the design
 *     point in x (mean + beta Sigma a / sqrt(a' Sigma a), a = (1, 1)) to 1e-8; subset
 *     simulation and importance sampling within 3 reported CoVs.
 * A run that "fails" (NaN) counts as a failure: checked with a limit state that returns NaN
 * on a region of known probability.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/rare.h"
#include "mc/mc.h"
#include "mc/stdnormal.h"

#include "sstcheck.h"

static double upperTail(double z) { return 0.5 * erfc(z / sqrt(2.0)); }

typedef struct Limit {
	int kind;       /* 0 linear, 1 parabolic, 2 correlated (through the map), 3 linear with a NaN region */
	double beta, kappa, c;
	ssStdNormalMap *map;
	long evaluations;
} Limit;

static int limitState(void *ctx, int count, int dim, const double *u, const ssRareTag *tags,
                      double *g)
{
	(void)tags;
	Limit *L = ctx;
	for (int i = 0; i < count; ++i) {
		const double *x = &u[i * dim];
		switch (L->kind) {
		case 0: g[i] = L->beta - x[0]; break;
		case 1: g[i] = L->beta - x[0] - 0.5 * L->kappa * x[1] * x[1]; break;
		case 2: {
			double v[2];
			ssStdNormal_ToValues(L->map, x, v);
			g[i] = L->c - (v[0] + v[1]);
			break;
		}
		case 3: g[i] = x[1] > L->kappa ? NAN : L->beta - x[0]; break;
		}
		++L->evaluations;
	}
	return 0;
}

/* E over u2 of Phi(-(beta - kappa u2^2 / 2)) by composite Simpson on [-12, 12] */
static double parabolicExact(double beta, double kappa)
{
	const int n = 24000;
	const double a = -12.0, b = 12.0, h = (b - a) / n;
	double sum = 0.0;
	for (int i = 0; i <= n; ++i) {
		double x = a + i * h;
		double f = exp(-0.5 * x * x) / sqrt(2.0 * M_PI) * upperTail(beta - 0.5 * kappa * x * x);
		sum += f * (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0));
	}
	return sum * h / 3.0;
}

static void seedSpread(Limit *L, int dim, ssRareMethod method, double exact, const char *what)
{
	const int seeds = 20;
	double est[20], covSum = 0.0;
	long runs = 0;
	for (int s = 0; s < seeds; ++s) {
		ssRareOptions opt;
		ssRare_DefaultOptions(&opt);
		opt.method = method;
		opt.seed = 1000 + (uint64_t)s;
		ssRareResult res;
		int rc = ssRare_Estimate(limitState, L, dim, &opt, &res);
		CHECK(rc == 0 && res.converged, "%s seed %d: rc %d converged %d (%s)", what, s, rc,
		      res.converged, res.message);
		est[s] = res.probability;
		covSum += res.cov;
		runs += res.runs;
		ssRare_FreeResult(&res);
	}
	double mean = 0.0, var = 0.0;
	for (int s = 0; s < seeds; ++s) mean += est[s] / seeds;
	for (int s = 0; s < seeds; ++s) var += (est[s] - mean) * (est[s] - mean) / (seeds - 1);
	double observedCov = sqrt(var) / exact, reportedCov = covSum / seeds;
	double ratio = observedCov / reportedCov;
	printf("%-28s exact %.4g  mean of 20 %.4g  observed CoV %.3f  reported CoV %.3f  ratio %.2f  "
	       "runs per estimate %ld\n",
	       what, exact, mean, observedCov, reportedCov, ratio, runs / seeds);
	CHECK(ratio >= 1.0 / 1.5 && ratio <= 1.5, "%s: observed/reported CoV %.3f", what, ratio);
	double tol = 3.0 * sqrt(var / seeds) + 0.05 * exact;
	CHECK(fabs(mean - exact) <= tol, "%s: mean %.4g exact %.4g tol %.3g", what, mean, exact, tol);
}

static void oneEstimate(Limit *L, int dim, ssRareMethod method, double exact, const char *what)
{
	ssRareOptions opt;
	ssRare_DefaultOptions(&opt);
	opt.method = method;
	opt.seed = 7;
	ssRareResult res;
	int rc = ssRare_Estimate(limitState, L, dim, &opt, &res);
	CHECK(rc == 0 && res.converged, "%s: rc %d converged %d (%s)", what, rc, res.converged, res.message);
	double err = fabs(res.probability - exact) / exact;
	printf("%-28s exact %.4g  estimate %.4g  CoV %.3f  |err| %.2f CoV  runs %ld  (FORM beta %.6g)\n",
	       what, exact, res.probability, res.cov, err / res.cov, res.runs, res.beta);
	CHECK(err <= 3.0 * res.cov, "%s: estimate %.4g exact %.4g CoV %.3f", what, res.probability,
	      exact, res.cov);
	ssRare_FreeResult(&res);
}

static void formCheck(Limit *L, int dim, double beta, const double *designWant, double tolU,
                      const char *what)
{
	ssRareOptions opt;
	ssRare_DefaultOptions(&opt);
	opt.method = SS_RARE_FORM;
	ssRareResult res;
	int rc = ssRare_Estimate(limitState, L, dim, &opt, &res);
	CHECK(rc == 0 && res.converged, "%s: rc %d (%s)", what, rc, res.message);
	double du = 0.0;
	for (int j = 0; j < dim && res.designPoint; ++j)
		du = fmax(du, fabs(res.designPoint[j] - designWant[j]));
	printf("%-28s beta %.12g (want %g)  P_FORM %.4g  design point error %.3g  %d iterations, %ld runs\n",
	       what, res.beta, beta, res.pForm, du, res.iterations, res.formRuns);
	CHECK(fabs(res.beta - beta) <= 1e-9 * beta, "%s: beta %.12g", what, res.beta);
	CHECK(du <= tolU, "%s: design point off by %.3g", what, du);
	CHECK(fabs(res.pForm - upperTail(beta)) <= 1e-9 * upperTail(beta), "%s: P_FORM %.6g", what,
	      res.pForm);
	ssRare_FreeResult(&res);
}

int main(void)
{
	setvbuf(stdout, NULL, _IOLBF, 0);
	/* 1. linear limit states */
	for (int b = 3; b <= 5; ++b) {
		Limit L = {0, (double)b, 0, 0, NULL, 0};
		char what[64];
		double want[4] = {(double)b, 0, 0, 0};
		snprintf(what, sizeof what, "linear beta %d FORM", b);
		formCheck(&L, 4, b, want, 1e-9, what);
		snprintf(what, sizeof what, "linear beta %d subset", b);
		seedSpread(&L, 4, SS_RARE_SUBSET, upperTail(b), what);
		snprintf(what, sizeof what, "linear beta %d IS", b);
		seedSpread(&L, 4, SS_RARE_IS, upperTail(b), what);
	}
	/* 2. parabolic */
	{
		Limit L = {1, 3.0, 0.2, 0, NULL, 0};
		double exact = parabolicExact(3.0, 0.2);
		double want[2] = {3.0, 0.0};
		formCheck(&L, 2, 3.0, want, 1e-6, "parabolic FORM");
		printf("parabolic: exact %.6g, FORM Phi(-3) %.6g (ratio %.3f)\n", exact, upperTail(3.0),
		       exact / upperTail(3.0));
		CHECK(exact > 1.4 * upperTail(3.0), "the parabola should be well away from FORM");
		oneEstimate(&L, 2, SS_RARE_SUBSET, exact, "parabolic subset");
		oneEstimate(&L, 2, SS_RARE_IS, exact, "parabolic IS");
	}
	/* 3. correlated two variables through the map */
	{
		ssDispersion d[2];
		memset(d, 0, sizeof d);
		d[0].kind = d[1].kind = SS_DIST_NORMAL;
		d[0].nominal = 10.0, d[0].sd = 2.0, d[0].rho = 0.8, d[0].path = (char *)"x1";
		d[1].nominal = 5.0, d[1].sd = 1.0, d[1].rho = 0.6, d[1].path = (char *)"x2";
		d[0].group = d[1].group = (char *)"pair";
		d[0].streamId = 1, d[1].streamId = 2;
		d[0].sameDrawAs = d[1].sameDrawAs = -1;
		ssScenario s;
		memset(&s, 0, sizeof s);
		s.dispersions = d;
		s.dispersionCount = 2;
		ssStdNormalMap map;
		ssDiag diag;
		ssDiag_Init(&diag);
		CHECK(ssStdNormal_Build(&s, &map, &diag) == 0, "map");
		double rho = 0.8 * 0.6;
		double var = 4.0 + 1.0 + 2.0 * rho * 2.0 * 1.0, sdSum = sqrt(var);
		Limit L = {2, 4.0, 0, 15.0 + 4.0 * sdSum, &map, 0};
		ssRareOptions opt;
		ssRare_DefaultOptions(&opt);
		opt.method = SS_RARE_FORM;
		ssRareResult res;
		int rc = ssRare_Estimate(limitState, &L, 2, &opt, &res);
		CHECK(rc == 0 && res.converged, "correlated FORM (%s)", res.message);
		double x[2];
		ssStdNormal_ToValues(&map, res.designPoint, x);
		/* Sigma a with a = (1, 1) */
		double sa0 = 4.0 + rho * 2.0, sa1 = 1.0 + rho * 2.0;
		double want0 = 10.0 + 4.0 * sa0 / sdSum, want1 = 5.0 + 4.0 * sa1 / sdSum;
		printf("correlated FORM              beta %.12g  design point x = (%.9g, %.9g) want (%.9g, %.9g)\n",
		       res.beta, x[0], x[1], want0, want1);
		CHECK(fabs(res.beta - 4.0) <= 4e-9, "beta %.12g", res.beta);
		CHECK(fabs(x[0] - want0) <= 1e-8 && fabs(x[1] - want1) <= 1e-8, "design point");
		ssRare_FreeResult(&res);
		oneEstimate(&L, 2, SS_RARE_SUBSET, upperTail(4.0), "correlated subset");
		oneEstimate(&L, 2, SS_RARE_IS, upperTail(4.0), "correlated IS");
		ssStdNormal_Free(&map);
		ssDiag_Free(&diag);
	}
	/* failed runs count as failures: g undefined where u2 > 3 (P = 1.35e-3) plus the linear
	 * failure u1 > 3 (P = 1.35e-3): P(union) = 2 Phi(-3) - Phi(-3)^2 */
	{
		Limit L = {3, 3.0, 3.0, 0, NULL, 0};
		double p = upperTail(3.0);
		ssRareOptions opt;
		ssRare_DefaultOptions(&opt);
		ssRareResult res;
		int rc = ssRare_Estimate(limitState, &L, 2, &opt, &res);
		double exact = 2.0 * p - p * p;
		printf("with undefined runs          exact %.4g  estimate %.4g  CoV %.3f  undefined runs %ld\n",
		       exact, res.probability, res.cov, res.undefinedRuns);
		CHECK(rc == 0 && res.undefinedRuns > 0, "no undefined runs counted");
		CHECK(fabs(res.probability - exact) <= 3.0 * res.cov * exact, "estimate %.4g", res.probability);
		ssRare_FreeResult(&res);
	}
	/* bad options */
	{
		Limit L = {0, 3.0, 0, 0, NULL, 0};
		ssRareOptions opt;
		ssRare_DefaultOptions(&opt);
		opt.perLevel = 1005; /* N p0 = 100.5 */
		ssRareResult res;
		CHECK(ssRare_Estimate(limitState, &L, 2, &opt, &res) == -1 && res.message[0], "bad N accepted");
		ssRare_FreeResult(&res);
	}
	if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
	else printf("all checks passed\n");
	return failures ? 1 : 0;
}
