/* Campaign statistics: moment merging, incomplete beta, Clopper-Pearson, percentiles. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mc/mc.h"
#include "sstmp.h"

#include "sstcheck.h"

static double testValue(long i)
{
	uint64_t w[4];
	ssMc_Philox(9, 9, (uint64_t)i, 0, 0, 0, w);
	return 1e3 + 5.0 * ssMc_NormalQuantile(ssMc_U01(w[0])); /* large mean: cancellation test */
}

static void testMoments(void)
{
	enum { N = 1000 };
	double x[N], sum = 0.0;
	for (long i = 0; i < N; ++i) sum += (x[i] = testValue(i));
	double mean = sum / N, ss = 0.0, mn = x[0], mx = x[0];
	long imn = 0, imx = 0;
	for (long i = 0; i < N; ++i) {
		ss += (x[i] - mean) * (x[i] - mean);
		if (x[i] < mn) { mn = x[i]; imn = i; }
		if (x[i] > mx) { mx = x[i]; imx = i; }
	}
	double sd = sqrt(ss / (N - 1));
	const int chunks[] = {1, 7, 64, 1000};
	for (size_t c = 0; c < sizeof chunks / sizeof *chunks; ++c) {
		ssMoments tot, part;
		ssMoments_Init(&tot);
		ssMoments_Init(&part);
		for (long i = 0; i < N; ++i) {
			ssMoments_Add(&part, x[i], i);
			if ((i + 1) % chunks[c] == 0 || i == N - 1) {
				ssMoments_Merge(&tot, &part);
				ssMoments_Init(&part);
			}
		}
		/* two-pass reference: both are backward stable, they agree to a few ulps of the
		 * mean (1e3) and relative 1e-12 on sd (its condition number is mean/sd ~ 200) */
		CHECK(tot.n == N, "n %ld", tot.n);
		CHECK(fabs(tot.mean - mean) < 1e-12 * mean, "chunk %d: mean %.17g vs %.17g", chunks[c], tot.mean, mean);
		CHECK(fabs(ssMoments_Sd(&tot) - sd) < 1e-10 * sd, "chunk %d: sd %.17g vs %.17g", chunks[c],
		      ssMoments_Sd(&tot), sd);
		CHECK(tot.min == mn && tot.minIndex == imn && tot.max == mx && tot.maxIndex == imx,
		      "chunk %d: extremes and their runs", chunks[c]);
	}
	/* NaN is ignored */
	ssMoments m;
	ssMoments_Init(&m);
	ssMoments_Add(&m, NAN, 0);
	ssMoments_Add(&m, 2.0, 1);
	CHECK(m.n == 1 && m.mean == 2.0 && m.minIndex == 1, "NaN must not count");
	/* ties keep the first run */
	ssMoments a, b;
	ssMoments_Init(&a);
	ssMoments_Init(&b);
	ssMoments_Add(&a, 1.0, 3);
	ssMoments_Add(&b, 1.0, 70);
	ssMoments_Merge(&a, &b);
	CHECK(a.minIndex == 3 && a.maxIndex == 3, "ties keep the earlier run");
}

/* For integer a, b: I_x(a, b) = P(Binomial(a+b-1, x) >= a), an exact finite sum. */
static double binomialTail(int a, int b, double x)
{
	int n = a + b - 1;
	double s = 0.0;
	for (int k = a; k <= n; ++k) s += exp(lgamma(n + 1.0) - lgamma(k + 1.0) - lgamma(n - k + 1.0)) * pow(x, k) * pow(1 - x, n - k);
	return s;
}

static void testBeta(void)
{
	CHECK(fabs(ssMc_BetaInc(2, 3, 0.5) - 0.6875) < 1e-15, "I_0.5(2,3) = 11/16: %.17g", ssMc_BetaInc(2, 3, 0.5));
	const int ab[][2] = {{1, 1}, {1, 10}, {5, 16}, {6, 15}, {3, 998}, {50, 50}, {200, 3}};
	for (size_t i = 0; i < sizeof ab / sizeof *ab; ++i)
		for (double x = 0.001; x < 1.0; x *= 2.3) {
			double want = binomialTail(ab[i][0], ab[i][1], x), got = ssMc_BetaInc(ab[i][0], ab[i][1], x);
			/* 1e-12 absolute: the sum and the continued fraction each round at ~1e-15 per
			 * term; the sum has up to 1000 terms */
			CHECK(fabs(got - want) < 1e-12, "I_%g(%d,%d) = %.15g, want %.15g", x, ab[i][0], ab[i][1], got, want);
		}
	/* non-integer: reference from mpmath.betainc at 30 digits */
	CHECK(fabs(ssMc_BetaInc(2.5, 7.5, 0.3) - 0.67894348586618163) < 1e-14, "I_0.3(2.5,7.5)");
	for (double p = 0.01; p < 1.0; p += 0.07) {
		double x = ssMc_BetaIncInv(4.0, 9.0, p);
		CHECK(fabs(ssMc_BetaInc(4.0, 9.0, x) - p) < 1e-14, "inverse at p=%g", p);
	}
}

static void testClopperPearson(void)
{
	double lo, hi;
	/* published values (Clopper & Pearson 1934 tables as reproduced in e.g. Newcombe 1998,
	 * Stat. Med. 17: n=20, x=5 -> 0.0866 to 0.4910), 4 decimals: tolerance half a unit in
	 * the last place */
	ssMc_ClopperPearson(0, 10, 0.95, &lo, &hi);
	CHECK(lo == 0.0 && fabs(hi - 0.3085) <= 5e-5, "n=10 x=0: [%g, %g]", lo, hi);
	/* closed form for x = 0: upper = 1 - (alpha/2)^(1/n) */
	CHECK(fabs(hi - (1.0 - pow(0.025, 0.1))) < 1e-14, "n=10 x=0 closed form: %.17g", hi);
	ssMc_ClopperPearson(0, 100, 0.95, &lo, &hi);
	CHECK(lo == 0.0 && fabs(hi - 0.0362) <= 5e-5, "n=100 x=0: [%g, %g]", lo, hi);
	CHECK(fabs(hi - (1.0 - pow(0.025, 0.01))) < 1e-14, "n=100 x=0 closed form");
	ssMc_ClopperPearson(5, 20, 0.95, &lo, &hi);
	CHECK(fabs(lo - 0.0866) <= 5e-5 && fabs(hi - 0.4910) <= 5e-5, "n=20 x=5: [%.6f, %.6f]", lo, hi);
	/* 30-digit references (mpmath bisection on betainc): full double agreement expected
	 * within the bisection's last-bit resolution and the beta's 1e-14 */
	CHECK(fabs(lo - 0.086571469101434541) < 1e-13 && fabs(hi - 0.4910458717079575) < 1e-13,
	      "n=20 x=5 to 13 digits: %.17g %.17g", lo, hi);
	ssMc_ClopperPearson(3, 1000, 0.95, &lo, &hi);
	CHECK(fabs(lo - 0.00061909993164957128) < 1e-15 && fabs(hi - 0.0087420232384783023) < 1e-14,
	      "n=1000 x=3: %.17g %.17g", lo, hi);
	ssMc_ClopperPearson(20, 20, 0.95, &lo, &hi);
	CHECK(hi == 1.0 && fabs(lo - pow(0.025, 1.0 / 20)) < 1e-14, "x=n: lower (alpha/2)^(1/n)");
	/* one-sided zero-failure bound: 1 - 0.05^(1/n), about 3/n (rule of three) */
	CHECK(fabs(ssMc_ZeroFailureBound(100, 0.95) - (1.0 - pow(0.05, 0.01))) < 1e-15, "zero-failure bound");
	double b = ssMc_ZeroFailureBound(1000, 0.95) * 1000; /* -ln(0.05) = 2.9957, minus O(1/n) */
	CHECK(b > 2.99 && b < 3.0, "rule of three: %g", b);
}

static int cmpDouble(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

static void testPercentiles(void)
{
	enum { N = 3001, Q = 4 };
	char *path = sst_mkstemp("pct_", ".bin");
	FILE *fp = fopen(path, "wb");
	CHECK(fp != NULL, "cannot open %s", path);
	if (!fp) return;
	static double cols[Q][N], records[N][Q];
	long counts[Q] = {0};
	for (long i = 0; i < N; ++i) {
		double rec[Q];
		rec[0] = testValue(i) - 1e3;                         /* normal, both signs */
		rec[1] = (double)(i % 17);                          /* many ties */
		rec[2] = i % 5 == 0 ? NAN : -fabs(testValue(i + N)); /* missing values, negative */
		rec[3] = 42.0;                                      /* constant */
		for (int q = 0; q < Q; ++q)
			if (!isnan(rec[q])) cols[q][counts[q]++] = rec[q];
		memcpy(records[i], rec, sizeof rec);
		CHECK(fwrite(rec, sizeof rec, 1, fp) == 1, "cannot write %s", path);
	}
	CHECK(fclose(fp) == 0, "cannot write %s", path);
	double out[Q * SS_MC_PERCENTILE_COUNT], outMem[Q * SS_MC_PERCENTILE_COUNT];
	CHECK(ssMc_FilePercentiles(path, Q, Q, counts, ssMcPercentiles, SS_MC_PERCENTILE_COUNT, out) == 0, "percentiles");
	CHECK(ssMc_ArrayPercentiles(&records[0][0], N, Q, Q, ssMcPercentiles, SS_MC_PERCENTILE_COUNT, outMem) == 0,
	      "percentiles in memory");
	for (int q = 0; q < Q; ++q) {
		qsort(cols[q], (size_t)counts[q], sizeof(double), cmpDouble);
		for (int l = 0; l < SS_MC_PERCENTILE_COUNT; ++l) {
			long n = counts[q];
			double h = (double)(n - 1) * ssMcPercentiles[l] / 100.0;
			long lo = (long)floor(h);
			double xhi = lo + 1 < n ? cols[q][lo + 1] : cols[q][lo];
			double want = cols[q][lo] + (h - (double)lo) * (xhi - cols[q][lo]);
			/* the same order statistics and formula: bit-identical */
			CHECK(out[q * SS_MC_PERCENTILE_COUNT + l] == want, "column %d level %g: %.17g vs %.17g", q,
			      ssMcPercentiles[l], out[q * SS_MC_PERCENTILE_COUNT + l], want);
			CHECK(outMem[q * SS_MC_PERCENTILE_COUNT + l] == want, "in memory: column %d level %g: %.17g vs %.17g", q,
			      ssMcPercentiles[l], outMem[q * SS_MC_PERCENTILE_COUNT + l], want);
		}
	}
	unlink(path);
	free(path);
}

/* -0 sorts before +0 (summary.json prints the sign), then by value */
static int cmpSigned(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	if (x < y) return -1;
	if (x > y) return 1;
	return (int)(signbit(y) != 0) - (int)(signbit(x) != 0);
}

/* Both ways agree on the sign of a zero order statistic and on every bit elsewhere, for
 * columns of mixed -0 and +0 with a few other values, at sizes where either tail and the
 * median are zeros of one sign or the other: the oracle is a comparison sort with -0 < +0. */
static void testSignedZeroPercentiles(void)
{
	enum { N = 257, Q = 3 };
	static double records[N][Q], cols[Q][N];
	for (int i = 0; i < N; ++i) {
		records[i][0] = i % 3 == 0 ? -0.0 : 0.0;                  /* zeros only */
		records[i][1] = i < 100 ? -0.0 : i < 200 ? 0.0 : (double)i; /* -0 tail, +0 median, positive top */
		records[i][2] = i % 2 ? -(double)i : (i % 4 ? -0.0 : 0.0);  /* negatives below both zeros */
		for (int q = 0; q < Q; ++q) cols[q][i] = records[i][q];
	}
	char *path = sst_mkstemp("pct0_", ".bin");
	FILE *fp = fopen(path, "wb");
	CHECK(fp != NULL && fwrite(records, sizeof records, 1, fp) == 1 && fclose(fp) == 0, "cannot write %s", path);
	long counts[Q] = {N, N, N};
	double out[Q * SS_MC_PERCENTILE_COUNT], outMem[Q * SS_MC_PERCENTILE_COUNT];
	CHECK(ssMc_FilePercentiles(path, Q, Q, counts, ssMcPercentiles, SS_MC_PERCENTILE_COUNT, out) == 0, "file");
	CHECK(ssMc_ArrayPercentiles(&records[0][0], N, Q, Q, ssMcPercentiles, SS_MC_PERCENTILE_COUNT, outMem) == 0,
	      "memory");
	for (int q = 0; q < Q; ++q) {
		qsort(cols[q], N, sizeof(double), cmpSigned);
		for (int l = 0; l < SS_MC_PERCENTILE_COUNT; ++l) {
			double h = (double)(N - 1) * ssMcPercentiles[l] / 100.0;
			long lo = (long)floor(h);
			double xhi = lo + 1 < N ? cols[q][lo + 1] : cols[q][lo];
			double want = cols[q][lo] + (h - (double)lo) * (xhi - cols[q][lo]);
			double got[2] = {out[q * SS_MC_PERCENTILE_COUNT + l], outMem[q * SS_MC_PERCENTILE_COUNT + l]};
			for (int w = 0; w < 2; ++w)
				CHECK(memcmp(&got[w], &want, sizeof want) == 0, "%s: column %d level %g: %.17g (sign %d) vs %.17g (sign %d)",
				      w ? "memory" : "file", q, ssMcPercentiles[l], got[w], signbit(got[w]) != 0, want,
				      signbit(want) != 0);
		}
	}
	unlink(path);
	free(path);
}

int main(void)
{
	testMoments();
	testBeta();
	testClopperPearson();
	testPercentiles();
	testSignedZeroPercentiles();
	if (failures) fprintf(stderr, "%d failure(s)\n", failures);
	else printf("mc stats: all checks passed\n");
	return sst_finish(failures);
}
