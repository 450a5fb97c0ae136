/* Campaign statistics: mergeable moments, the incomplete beta function and Clopper-Pearson
 * intervals, and exact percentiles in memory independent of the number of runs. */
#include "mc/mc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const double ssMcPercentiles[SS_MC_PERCENTILE_COUNT] = {0.135, 1.0,  2.5,  5.0,  10.0,
                                                        25.0,  50.0, 75.0, 90.0, 95.0,
                                                        97.5,  99.0, 99.865};

void ssMoments_Init(ssMoments *m)
{
	memset(m, 0, sizeof *m);
	m->min = HUGE_VAL;
	m->max = -HUGE_VAL;
	m->minIndex = m->maxIndex = -1;
}

void ssMoments_Add(ssMoments *m, double x, long index)
{
	if (isnan(x)) return;
	m->n += 1;
	double delta = x - m->mean;
	m->mean += delta / (double)m->n;
	m->m2 += delta * (x - m->mean);
	if (x < m->min) {
		m->min = x;
		m->minIndex = index;
	}
	if (x > m->max) {
		m->max = x;
		m->maxIndex = index;
	}
}

void ssMoments_Merge(ssMoments *a, const ssMoments *b)
{
	if (b->n == 0) return;
	if (a->n == 0) {
		*a = *b;
		return;
	}
	double na = (double)a->n, nb = (double)b->n, n = na + nb;
	double delta = b->mean - a->mean;
	/* Chan, Golub & LeVeque (1979): mean and M2 of the union */
	a->mean += delta * (nb / n);
	a->m2 += b->m2 + delta * delta * (na * nb / n);
	a->n += b->n;
	/* b's runs come after a's: ties keep a's (earlier) run */
	if (b->min < a->min) {
		a->min = b->min;
		a->minIndex = b->minIndex;
	}
	if (b->max > a->max) {
		a->max = b->max;
		a->maxIndex = b->maxIndex;
	}
}

double ssMoments_Sd(const ssMoments *m)
{
	if (m->n < 2) return 0.0;
	double v = m->m2 / (double)(m->n - 1);
	return v > 0.0 ? sqrt(v) : 0.0;
}

/* ------------------------------------------------------------------------------------ */

/* Continued fraction of the incomplete beta (modified Lentz), Numerical Recipes 6.4. */
static double betaContinuedFraction(double a, double b, double x)
{
	const double tiny = 1e-300, eps = 1e-16;
	double qab = a + b, qap = a + 1.0, qam = a - 1.0;
	double c = 1.0, d = 1.0 - qab * x / qap;
	if (fabs(d) < tiny) d = tiny;
	d = 1.0 / d;
	double h = d;
	for (int m = 1; m <= 10000; ++m) {
		double m2 = 2.0 * m;
		double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
		d = 1.0 + aa * d;
		if (fabs(d) < tiny) d = tiny;
		c = 1.0 + aa / c;
		if (fabs(c) < tiny) c = tiny;
		d = 1.0 / d;
		h *= d * c;
		aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
		d = 1.0 + aa * d;
		if (fabs(d) < tiny) d = tiny;
		c = 1.0 + aa / c;
		if (fabs(c) < tiny) c = tiny;
		d = 1.0 / d;
		double del = d * c;
		h *= del;
		if (fabs(del - 1.0) < eps) break;
	}
	return h;
}

double ssMc_BetaInc(double a, double b, double x)
{
	if (!(a > 0.0 && b > 0.0) || isnan(x)) return NAN;
	if (x <= 0.0) return 0.0;
	if (x >= 1.0) return 1.0;
	double lbt = lgamma(a + b) - lgamma(a) - lgamma(b) + a * log(x) + b * log1p(-x);
	double bt = exp(lbt);
	if (x < (a + 1.0) / (a + b + 2.0)) return bt * betaContinuedFraction(a, b, x) / a;
	return 1.0 - bt * betaContinuedFraction(b, a, 1.0 - x) / b;
}

double ssMc_BetaIncInv(double a, double b, double p)
{
	if (!(p >= 0.0 && p <= 1.0)) return NAN;
	if (p == 0.0) return 0.0;
	if (p == 1.0) return 1.0;
	double lo = 0.0, hi = 1.0;
	for (int it = 0; it < 2000; ++it) {
		double mid = 0.5 * (lo + hi);
		if (mid <= lo || mid >= hi) break; /* adjacent doubles: done */
		if (ssMc_BetaInc(a, b, mid) < p)
			lo = mid;
		else
			hi = mid;
	}
	return 0.5 * (lo + hi);
}

void ssMc_ClopperPearson(long k, long n, double conf, double *lower, double *upper)
{
	double alpha = 1.0 - conf;
	if (n <= 0) {
		*lower = 0.0;
		*upper = 1.0;
		return;
	}
	*lower = k <= 0 ? 0.0 : ssMc_BetaIncInv((double)k, (double)(n - k + 1), alpha / 2.0);
	*upper = k >= n ? 1.0 : ssMc_BetaIncInv((double)(k + 1), (double)(n - k), 1.0 - alpha / 2.0);
}

double ssMc_ZeroFailureBound(long n, double conf)
{
	if (n <= 0) return 1.0;
	/* P(0 failures | p) = (1-p)^n = 1 - conf at the bound */
	return -expm1(log1p(-conf) / (double)n);
}

/* ------------------------------------------------------------------------------------ */
/* Exact percentiles by radix selection over a binary file                              */

static uint64_t orderedKey(double x)
{
	uint64_t b;
	memcpy(&b, &x, sizeof b);
	return (b & 0x8000000000000000ull) ? ~b : (b | 0x8000000000000000ull);
}

static double keyValue(uint64_t k)
{
	uint64_t b = (k & 0x8000000000000000ull) ? (k & ~0x8000000000000000ull) : ~k;
	double x;
	memcpy(&x, &b, sizeof x);
	return x;
}

typedef struct Target {
	int q;          /* column */
	long rank;      /* 0-based order statistic wanted */
	long remaining; /* rank among the values that share the prefix */
	uint64_t prefix;
	int leader;     /* the column's first target with the same prefix: it holds the counts */
	uint64_t counts[256];
} Target;

int ssMc_FilePercentiles(const char *path, int stride, int quantities, const long *counts,
                         const double *levels, int levelCount, double *out)
{
	int maxTargets = quantities * levelCount * 2;
	Target *t = calloc((size_t)(maxTargets > 0 ? maxTargets : 1), sizeof *t);
	int *first = malloc((size_t)(quantities + 1) * sizeof *first); /* targets of column q */
	/* per pass, the targets that lead a prefix group, column by column: the targets of a
	 * column share few prefixes (all of them in the first pass), so a value is counted
	 * once per group it can belong to, not once per target */
	int *lead = malloc((size_t)(maxTargets > 0 ? maxTargets : 1) * sizeof *lead);
	int *leadFirst = malloc((size_t)(quantities + 1) * sizeof *leadFirst);
	double *buf = malloc((size_t)stride * 1024 * sizeof *buf);
	if (!t || !first || !lead || !leadFirst || !buf) {
		free(t);
		free(first);
		free(lead);
		free(leadFirst);
		free(buf);
		return -1;
	}
	int nt = 0;
	for (int q = 0; q < quantities; ++q) {
		first[q] = nt;
		long n = counts[q];
		if (n <= 0) continue;
		for (int l = 0; l < levelCount; ++l) {
			double h = (double)(n - 1) * levels[l] / 100.0;
			long lo = (long)floor(h);
			for (long r = lo; r <= lo + 1 && r < n; ++r) {
				int dup = 0;
				for (int j = first[q]; j < nt; ++j) dup |= (t[j].rank == r);
				if (dup) continue;
				t[nt].q = q;
				t[nt].rank = t[nt].remaining = r;
				++nt;
			}
		}
	}
	first[quantities] = nt;
	int rc = 0;
	for (int pass = 0; pass < 8 && nt > 0 && rc == 0; ++pass) {
		int shift = 56 - 8 * pass;
		int nl = 0;
		for (int q = 0; q < quantities; ++q) {
			leadFirst[q] = nl;
			for (int j = first[q]; j < first[q + 1]; ++j) {
				t[j].leader = j;
				for (int g = leadFirst[q]; g < nl; ++g)
					if (t[lead[g]].prefix == t[j].prefix) {
						t[j].leader = lead[g];
						break;
					}
				if (t[j].leader == j) {
					/* the column's leaders in increasing prefix order, for a binary search */
					int at = nl++;
					while (at > leadFirst[q] && t[lead[at - 1]].prefix > t[j].prefix) {
						lead[at] = lead[at - 1];
						--at;
					}
					lead[at] = j;
					memset(t[j].counts, 0, sizeof t[j].counts);
				}
			}
		}
		leadFirst[quantities] = nl;
		FILE *fp = fopen(path, "rb");
		if (!fp) {
			rc = -1;
			break;
		}
		size_t got;
		while ((got = fread(buf, sizeof(double) * (size_t)stride, 1024, fp)) > 0) {
			for (size_t r = 0; r < got; ++r) {
				const double *rec = buf + r * (size_t)stride;
				for (int q = 0; q < quantities; ++q) {
					if (isnan(rec[q]) || leadFirst[q] == leadFirst[q + 1]) continue;
					uint64_t k = orderedKey(rec[q]);
					unsigned digit = (unsigned)((k >> shift) & 255u);
					uint64_t high = pass == 0 ? 0 : k >> (shift + 8);
					/* the group of this prefix, if any (prefixes are distinct and sorted) */
					int lo = leadFirst[q], hi = leadFirst[q + 1];
					while (lo < hi) {
						int mid = (lo + hi) / 2;
						if (t[lead[mid]].prefix < high)
							lo = mid + 1;
						else
							hi = mid;
					}
					if (lo < leadFirst[q + 1] && t[lead[lo]].prefix == high) t[lead[lo]].counts[digit]++;
				}
			}
		}
		if (ferror(fp)) rc = -1;
		fclose(fp);
		/* a group's counts stay with its leader while the leader's prefix moves on */
		for (int j = 0; j < nt && rc == 0; ++j) {
			const uint64_t *cnt = t[t[j].leader].counts;
			unsigned d = 0;
			uint64_t below = 0;
			while (d < 255 && below + cnt[d] <= (uint64_t)t[j].remaining) {
				below += cnt[d];
				++d;
			}
			t[j].remaining -= (long)below;
			t[j].prefix = (t[j].prefix << 8) | d;
		}
	}
	for (int q = 0; q < quantities && rc == 0; ++q) {
		long n = counts[q];
		for (int l = 0; l < levelCount; ++l) {
			if (n <= 0) {
				out[q * levelCount + l] = NAN;
				continue;
			}
			double h = (double)(n - 1) * levels[l] / 100.0;
			long lo = (long)floor(h);
			double xlo = NAN, xhi = NAN;
			for (int j = first[q]; j < first[q + 1]; ++j) {
				if (t[j].rank == lo) xlo = keyValue(t[j].prefix);
				if (t[j].rank == lo + 1) xhi = keyValue(t[j].prefix);
			}
			if (lo + 1 >= n) xhi = xlo;
			out[q * levelCount + l] = xlo + (h - (double)lo) * (xhi - xlo);
		}
	}
	free(t);
	free(first);
	free(lead);
	free(leadFirst);
	free(buf);
	return rc;
}

/* ------------------------------------------------------------------------------------ */
/* The same percentiles of records in memory: each column's keys sorted (LSD radix sort
 * on the same bit-pattern order as the file's selection, so -0 sorts before +0 and the
 * order statistics are the same values bit for bit) */

/* Sorts n keys ascending (LSD radix, 8 bits a pass; a pass where every key has the same
 * digit is skipped: exponents and signs of a column are often all alike). tmp: n keys. */
static void radixSortKeys(uint64_t *keys, uint64_t *tmp, long n)
{
	for (int shift = 0; shift < 64; shift += 8) {
		long count[257];
		memset(count, 0, sizeof count);
		for (long i = 0; i < n; ++i) count[((keys[i] >> shift) & 255u) + 1]++;
		if (count[((keys[0] >> shift) & 255u) + 1] == n) continue;
		for (int d = 0; d < 256; ++d) count[d + 1] += count[d];
		for (long i = 0; i < n; ++i) tmp[count[(keys[i] >> shift) & 255u]++] = keys[i];
		memcpy(keys, tmp, (size_t)n * sizeof *keys);
	}
}

int ssMc_ArrayPercentiles(const double *records, long rows, int stride, int quantities, const double *levels,
                          int levelCount, double *out)
{
	uint64_t *keys = malloc((size_t)(rows > 0 ? rows : 1) * sizeof *keys);
	uint64_t *tmp = malloc((size_t)(rows > 0 ? rows : 1) * sizeof *tmp);
	if (!keys || !tmp) {
		free(keys);
		free(tmp);
		return -1;
	}
	for (int q = 0; q < quantities; ++q) {
		long n = 0;
		for (long r = 0; r < rows; ++r) {
			double x = records[(size_t)r * (size_t)stride + (size_t)q];
			if (!isnan(x)) keys[n++] = orderedKey(x);
		}
		if (n > 0) radixSortKeys(keys, tmp, n);
		for (int l = 0; l < levelCount; ++l) {
			if (n <= 0) {
				out[q * levelCount + l] = NAN;
				continue;
			}
			/* as ssMc_FilePercentiles: x[floor h] + frac(h) (x[floor h + 1] - x[floor h]) */
			double h = (double)(n - 1) * levels[l] / 100.0;
			long lo = (long)floor(h);
			double xlo = keyValue(keys[lo]);
			double xhi = lo + 1 < n ? keyValue(keys[lo + 1]) : xlo;
			out[q * levelCount + l] = xlo + (h - (double)lo) * (xhi - xlo);
		}
	}
	free(keys);
	free(tmp);
	return 0;
}
