/* Counter-based random streams (Random123 Philox4x64-10) and the distribution functions
 * that turn their words into draws: every draw is an exact function of its counter. */
#include "mc/mc.h"

#include <math.h>
#include <string.h>

#include <Random123/philox.h>

#include "util/hash.h"

void ssMc_Philox(uint64_t seed, uint64_t id, uint64_t a, uint64_t b, uint64_t c, uint64_t d,
                 uint64_t out[4])
{
	philox4x64_ctr_t ctr = {{a, b, c, d}};
	philox4x64_key_t key = {{seed, id}};
	philox4x64_ctr_t r = philox4x64_R(10, ctr, key);
	for (int i = 0; i < 4; ++i) out[i] = r.v[i];
}

double ssMc_U01(uint64_t word)
{
	/* (k + 0.5) / 2^52 for k in [0, 2^52): strictly inside (0, 1), exact in a double (the
	 * largest, 1 - 2^-53, is the double just below 1) */
	return ((double)(word >> 12) + 0.5) * 0x1p-52;
}

uint64_t ssMc_Hash(const char *text) { return ssHash_Fnv1a64(SS_FNV1A64_BASIS, text, strlen(text)); }

/* Wichura, M. J. (1988). Algorithm AS 241: The percentage points of the normal
 * distribution. Applied Statistics 37, 477-484 (PPND16). */
double ssMc_NormalQuantile(double p)
{
	if (!(p >= 0.0 && p <= 1.0)) return NAN;
	if (p == 0.0) return -HUGE_VAL;
	if (p == 1.0) return HUGE_VAL;
	double q = p - 0.5;
	if (fabs(q) <= 0.425) {
		double r = 0.180625 - q * q;
		return q * (((((((2.5090809287301226727e+3 * r + 3.3430575583588128105e+4) * r +
		                 6.7265770927008700853e+4) * r + 4.5921953931549871457e+4) * r +
		               1.3731693765509461125e+4) * r + 1.9715909503065514427e+3) * r +
		             1.3314166789178437745e+2) * r + 3.3871328727963666080e+0) /
		       (((((((5.2264952788528545610e+3 * r + 2.8729085735721942674e+4) * r +
		             3.9307895800092710610e+4) * r + 2.1213794301586595867e+4) * r +
		           5.3941960214247511077e+3) * r + 6.8718700749205790830e+2) * r +
		         4.2313330701600911252e+1) * r + 1.0);
	}
	double r = q < 0.0 ? p : 1.0 - p;
	r = sqrt(-log(r));
	double v;
	if (r <= 5.0) {
		r -= 1.6;
		v = (((((((7.74545014278341407640e-4 * r + 2.27238449892691845833e-2) * r +
		          2.41780725177450611770e-1) * r + 1.27045825245236838258e+0) * r +
		        3.64784832476320460504e+0) * r + 5.76949722146069140550e+0) * r +
		      4.63033784615654529590e+0) * r + 1.42343711074968357734e+0) /
		    (((((((1.05075007164441684324e-9 * r + 5.47593808499534494600e-4) * r +
		          1.51986665636164571966e-2) * r + 1.48103976427480074590e-1) * r +
		        6.89767334985100004550e-1) * r + 1.67638483018380384940e+0) * r +
		      2.05319162663775882187e+0) * r + 1.0);
	} else {
		r -= 5.0;
		v = (((((((2.01033439929228813265e-7 * r + 2.71155556874348757815e-5) * r +
		          1.24266094738807843860e-3) * r + 2.65321895265761230930e-2) * r +
		        2.96560571828504891230e-1) * r + 1.78482653991729133580e+0) * r +
		      5.46378491116411436990e+0) * r + 6.65790464350110377720e+0) /
		    (((((((2.04426310338993978564e-15 * r + 1.42151175831644588870e-7) * r +
		          1.84631831751005468180e-5) * r + 7.86869131145613259100e-4) * r +
		        1.48753612908506148525e-2) * r + 1.36929880922735805310e-1) * r +
		      5.99832206555887937690e-1) * r + 1.0);
	}
	return q < 0.0 ? -v : v;
}

double ssMc_NormalCdf(double z)
{
	return 0.5 * erfc(-z / sqrt(2.0));
}

double ssMc_TruncNormalQuantile(double a, double b, double u)
{
	double z;
	if (a >= 0.0) {
		/* both bounds in the upper tail: work with upper-tail probabilities, which keep
		 * their precision there (Phi(a) would round to 1) */
		double qa = ssMc_NormalCdf(-a), qb = ssMc_NormalCdf(-b);
		z = -ssMc_NormalQuantile(qa - u * (qa - qb));
	} else {
		double pa = ssMc_NormalCdf(a), pb = ssMc_NormalCdf(b);
		z = ssMc_NormalQuantile(pa + u * (pb - pa));
	}
	if (z < a) z = a; /* rounding at the ends */
	if (z > b) z = b;
	return z;
}

uint64_t ssMc_Permute(uint64_t seed, uint64_t id, uint64_t copy, uint64_t i, uint64_t n)
{
	if (n <= 1) return 0;
	int bits = 1;
	while (bits < 64 && (1ull << bits) < n) ++bits;
	int half = (bits + 1) / 2;
	if (half < 1) half = 1;
	uint64_t mask = (1ull << half) - 1;
	uint64_t x = i;
	/* A balanced Feistel network is a bijection of [0, 4^half); walking the cycle until the
	 * value falls inside [0, n) restricts it to a bijection of [0, n) (4^half < 4 n, so
	 * the expected number of walks is below 4). */
	do {
		uint64_t left = x >> half, right = x & mask;
		for (uint64_t round = 0; round < 8; ++round) {
			uint64_t w[4];
			ssMc_Philox(seed, id, right, copy, SS_MC_PURPOSE_LHS_PERM, round, w);
			uint64_t next = left ^ (w[0] & mask);
			left = right;
			right = next;
		}
		x = (left << half) | right;
	} while (x >= n);
	return x;
}
