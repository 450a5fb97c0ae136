/* Sampling of dispersions: moments of each distribution within their statistical
 * tolerance, Latin hypercube strata, correlation groups, shared copies, stream independence
 * (adding a parameter leaves the others' draws unchanged), DrawSample and bounds. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mc/mc.h"

#include "sstcheck.h"

enum { NPAR = 8 };

static ssDispersion disp(const char *path, ssDistKind kind, double nominal, double spread, int copy)
{
	ssDispersion d;
	memset(&d, 0, sizeof d);
	d.path = (char *)path;
	d.kind = kind;
	d.nominal = nominal;
	if (kind == SS_DIST_UNIFORM) d.halfWidth = spread;
	else d.sd = spread;
	d.lo = -HUGE_VAL;
	d.hi = HUGE_VAL;
	d.minValue = -HUGE_VAL;
	d.maxValue = HUGE_VAL;
	d.streamId = ssMc_Hash(path);
	d.copy = copy;
	return d;
}

typedef struct Sample {
	double mean, var;
	double min, max;
} Sample;

/* 4 standard errors: a correct sampler fails one of these checks with probability ~6e-5
 * each, and the streams are fixed, so a pass is reproducible; a wrong sd (e.g. tol taken at
 * 1 sigma instead of 3) is off by tens of standard errors. */
#define Z_TOL 4.0

static void moments(ssScenario *s, int k, long n, ssSampling sampling, Sample *out)
{
	double *v = malloc((size_t)s->dispersionCount * sizeof *v);
	double sum = 0, sum2 = 0;
	out->min = HUGE_VAL;
	out->max = -HUGE_VAL;
	ssMoments m;
	ssMoments_Init(&m);
	for (long i = 0; i < n; ++i) {
		ssMc_Draw(s, 2024, i, n, sampling, v, NULL);
		ssMoments_Add(&m, v[k], i);
		sum += v[k];
		sum2 += v[k] * v[k];
	}
	(void)sum;
	(void)sum2;
	out->mean = m.mean;
	out->var = m.n > 1 ? m.m2 / (double)(m.n - 1) : 0.0;
	out->min = m.min;
	out->max = m.max;
	free(v);
}

static void testDistributions(void)
{
	const long N = 20000;
	ssDispersion d[5];
	d[0] = disp("bodies.lower.mass", SS_DIST_NORMAL, 2000.0, 2.0 / 3.0, 0); /* 2 kg at 3 sigma */
	d[1] = disp("mechanisms.springs.stiffness", SS_DIST_UNIFORM, 2e5, 1e4, 0);
	d[2] = disp("mechanisms.bolts.delay", SS_DIST_TRUNCNORMAL, 0.0, 1e-3, 0);
	d[2].lo = -1e-3; /* a = -1, b = 2 in sd units */
	d[2].hi = 2e-3;
	d[3] = disp("bodies.upper.mass", SS_DIST_FIXED, 500.0, 0.0, 0);
	d[4] = disp("bodies.upper.inertia.Ixy", SS_DIST_NORMAL, 0.0, 1.0, 0);
	ssScenario s;
	memset(&s, 0, sizeof s);
	s.path = (char *)"test.yaml";
	s.dispersions = d;
	s.dispersionCount = 5;
	Sample r;
	/* normal: mean sd/sqrt(N); variance: var sqrt(2/(N-1)) */
	moments(&s, 0, N, SS_SAMPLING_MC, &r);
	double sd = 2.0 / 3.0;
	CHECK(fabs(r.mean - 2000.0) < Z_TOL * sd / sqrt((double)N), "normal mean %.6f", r.mean);
	CHECK(fabs(r.var - sd * sd) < Z_TOL * sd * sd * sqrt(2.0 / (N - 1)), "normal variance %.6g", r.var);
	/* uniform: variance hw^2/3, standard error of the variance hw^2 sqrt(4/45/N) (kurtosis
	 * 9/5); all inside +- hw */
	moments(&s, 1, N, SS_SAMPLING_MC, &r);
	double hw = 1e4;
	CHECK(fabs(r.mean - 2e5) < Z_TOL * hw / sqrt(3.0 * N), "uniform mean %.3f", r.mean);
	CHECK(fabs(r.var - hw * hw / 3.0) < Z_TOL * hw * hw * sqrt(4.0 / 45.0 / N), "uniform variance %.6g", r.var);
	CHECK(r.min >= 2e5 - hw && r.max <= 2e5 + hw, "uniform range [%g, %g]", r.min, r.max);
	/* truncated normal on [-1, 2] sd: mean 0.229637179, variance 0.519762539 (in sd^2),
	 * from the closed forms (phi(a)-phi(b))/Z and 1 + (a phi(a) - b phi(b))/Z - mean^2 */
	moments(&s, 2, N, SS_SAMPLING_MC, &r);
	double tm = 0.22963717909132897e-3, tv = 0.51976253921153394e-6;
	CHECK(fabs(r.mean - tm) < Z_TOL * sqrt(tv / N), "truncated mean %.6g (want %.6g)", r.mean, tm);
	/* variance standard error bounded by sqrt(2/N) var (the truncated tails are lighter) */
	CHECK(fabs(r.var - tv) < Z_TOL * tv * sqrt(2.0 / N), "truncated variance %.6g (want %.6g)", r.var, tv);
	CHECK(r.min >= -1e-3 && r.max <= 2e-3, "truncated range [%g, %g]", r.min, r.max);
	moments(&s, 3, 100, SS_SAMPLING_MC, &r);
	CHECK(r.min == 500.0 && r.max == 500.0, "fixed must stay at its nominal");

	/* Latin hypercube: every one of N strata holds exactly one run, per parameter; the
	 * stratified mean of the uniform is then exact to within one stratum width / N */
	const long M = 1000;
	double *v = malloc(5 * sizeof *v);
	unsigned char *seen = calloc((size_t)M, 1), *seen2 = calloc((size_t)M, 1);
	int ok = 1;
	double sumU = 0.0;
	for (long i = 0; i < M; ++i) {
		ssMc_Draw(&s, 7, i, M, SS_SAMPLING_LHS, v, NULL);
		double u = (v[1] - (2e5 - hw)) / (2 * hw);
		long k = (long)floor(u * (double)M);
		if (k < 0 || k >= M || seen[k]) ok = 0;
		else seen[k] = 1;
		double p = ssMc_NormalCdf((v[0] - 2000.0) / sd);
		long k2 = (long)floor(p * (double)M);
		if (k2 < 0 || k2 >= M || seen2[k2]) ok = 0;
		else seen2[k2] = 1;
		sumU += u;
	}
	CHECK(ok, "Latin hypercube: a stratum holds two runs or none");
	/* within-stratum positions are uniform: variance of the mean is 1/(12 M^3) */
	CHECK(fabs(sumU / M - 0.5) < Z_TOL * sqrt(1.0 / (12.0 * M * M * M)), "LHS mean %.9f", sumU / M);
	free(seen);
	free(seen2);
	free(v);
}

static void testCorrelationAndSharing(void)
{
	ssDispersion d[5];
	d[0] = disp("mechanisms.rockets.thrust[0]", SS_DIST_NORMAL, 1.0, 0.04 / 3.0, 0);
	d[1] = disp("mechanisms.rockets.thrust[1]", SS_DIST_NORMAL, 1.0, 0.04 / 3.0, 1);
	d[0].streamId = d[1].streamId = ssMc_Hash("mechanisms.rockets.thrust");
	d[0].group = d[1].group = (char *)"rockets";
	d[0].rho = d[1].rho = 0.8;
	/* a shared impulse: two copies, one draw */
	d[2] = disp("mechanisms.bolts.impulse[0]", SS_DIST_NORMAL, 100.0, 4.0 / 3.0, 0);
	d[3] = disp("mechanisms.bolts.impulse[1]", SS_DIST_NORMAL, 100.0, 4.0 / 3.0, 0);
	d[2].streamId = d[3].streamId = ssMc_Hash("mechanisms.bolts.impulse");
	/* a uniform member of the group: correlation through the Gaussian copula */
	d[4] = disp("mechanisms.rockets.cant", SS_DIST_UNIFORM, 0.0, 1.0, 0);
	d[4].group = (char *)"rockets";
	d[4].rho = 0.8;
	ssScenario s;
	memset(&s, 0, sizeof s);
	s.dispersions = d;
	s.dispersionCount = 5;
	const long N = 20000;
	double v[5], sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
	int shared = 1;
	for (long i = 0; i < N; ++i) {
		ssMc_Draw(&s, 11, i, N, SS_SAMPLING_MC, v, NULL);
		double x = (v[0] - 1.0) / d[0].sd, y = (v[1] - 1.0) / d[1].sd;
		sx += x; sy += y; sxx += x * x; syy += y * y; sxy += x * y;
		shared &= v[2] == v[3];
	}
	double cov = sxy / N - (sx / N) * (sy / N);
	double r = cov / sqrt((sxx / N - (sx / N) * (sx / N)) * (syy / N - (sy / N) * (sy / N)));
	/* members load rho on one common factor: pairwise correlation rho^2 = 0.64; the
	 * standard error of a Pearson r is (1 - r^2)/sqrt(N) */
	CHECK(fabs(r - 0.64) < Z_TOL * (1 - 0.64 * 0.64) / sqrt((double)N), "group correlation %.4f (want 0.64)", r);
	/* marginals stay N(nominal, sd) */
	CHECK(fabs(sxx / N - 1.0) < Z_TOL * sqrt(2.0 / N), "grouped member variance %.4f", sxx / N);
	CHECK(shared, "copies that share one draw must be equal");
	/* independent copies (different copy index) differ */
	d[3].copy = 1;
	ssMc_Draw(&s, 11, 0, N, SS_SAMPLING_MC, v, NULL);
	CHECK(v[2] != v[3], "independent copies drew the same value");
}

static void testStreamIndependence(void)
{
	/* the draws of one parameter do not change when others are added before or after it,
	 * for both sampling methods */
	ssDispersion a = disp("bodies.lower.mass", SS_DIST_NORMAL, 2000, 1, 0);
	ssDispersion more[3] = {disp("bodies.lower.inertia.Ix", SS_DIST_NORMAL, 2500, 2, 0), a,
	                        disp("mechanisms.springs.stiffness", SS_DIST_UNIFORM, 1, 1, 0)};
	ssScenario one, three;
	memset(&one, 0, sizeof one);
	memset(&three, 0, sizeof three);
	one.dispersions = &a;
	one.dispersionCount = 1;
	three.dispersions = more;
	three.dispersionCount = 3;
	for (int m = 0; m < 2; ++m) {
		ssSampling sm = m ? SS_SAMPLING_LHS : SS_SAMPLING_MC;
		int same = 1;
		for (long i = 0; i < 500; ++i) {
			double v1[1], v3[3];
			ssMc_Draw(&one, 99, i, 500, sm, v1, NULL);
			ssMc_Draw(&three, 99, i, 500, sm, v3, NULL);
			same &= memcmp(&v1[0], &v3[1], sizeof(double)) == 0;
		}
		CHECK(same, "%s: adding parameters changed another parameter's draws", m ? "lhs" : "mc");
	}
	/* different seeds and different runs differ */
	double x1, x2, x3;
	ssMc_Draw(&one, 1, 5, 10, SS_SAMPLING_MC, &x1, NULL);
	ssMc_Draw(&one, 2, 5, 10, SS_SAMPLING_MC, &x2, NULL);
	ssMc_Draw(&one, 1, 6, 10, SS_SAMPLING_MC, &x3, NULL);
	CHECK(x1 != x2 && x1 != x3, "seed and run index must change the draw");
	/* plain MC does not depend on the campaign size (LHS does, by design) */
	double y1, y2;
	ssMc_Draw(&one, 1, 5, 10, SS_SAMPLING_MC, &y1, NULL);
	ssMc_Draw(&one, 1, 5, 1000, SS_SAMPLING_MC, &y2, NULL);
	CHECK(y1 == y2, "plain MC draw depends on N");
}

static void testDrawSample(void)
{
	ssDispersion d[2];
	d[0] = disp("bodies.lower.mass", SS_DIST_NORMAL, 2000, 1, 0);
	d[1] = disp("mechanisms.springs.stroke", SS_DIST_NORMAL, 0.01, 1.0, 0);
	d[1].minValue = 0.0; /* the plugin's bound: a negative stroke is refused */
	d[1].maxValue = HUGE_VAL;
	ssScenario s;
	memset(&s, 0, sizeof s);
	s.path = (char *)"test.yaml";
	s.dispersions = d;
	s.dispersionCount = 2;
	long outside = 0, n = 200;
	for (long i = 0; i < n; ++i) {
		ssDiag diag;
		ssDiag_Init(&diag);
		double v[2], w[2] = {NAN, NAN};
		ssMc_Draw(&s, 5, i, n, SS_SAMPLING_MC, v, NULL);
		int rc = ssMc_DrawSample(&s, 5, i, n, SS_SAMPLING_MC, w, &diag);
		CHECK(w[0] == v[0] && w[1] == v[1], "DrawSample must give the draws of ssMc_Draw");
		CHECK(rc == (v[1] < 0.0 ? 1 : 0), "DrawSample status %d for stroke %g", rc, v[1]);
		CHECK(rc == 0 || (diag.count == 1 && strstr(diag.items[0].message, "bounds")), "bounds message");
		CHECK(ssMc_CheckBounds(&s, v, -1, NULL) == rc, "CheckBounds agrees with DrawSample");
		outside += rc == 1;
		ssDiag_Free(&diag);
	}
	CHECK(outside > 0 && outside < n, "some strokes should fall below 0 (%ld)", outside);
	ssDiag diag;
	ssDiag_Init(&diag);
	double v[2];
	CHECK(ssMc_DrawSample(&s, 5, 10, 10, SS_SAMPLING_MC, v, &diag) == -1 && diag.errors + diag.count > 0,
	      "index outside [0, runs) is refused");
	ssDiag_Free(&diag);
}

int main(void)
{
	testDistributions();
	testCorrelationAndSharing();
	testStreamIndependence();
	testDrawSample();
	if (failures) fprintf(stderr, "%d failure(s)\n", failures);
	else printf("mc sampling: all checks passed\n");
	return failures ? 1 : 0;
}
