/* Random streams and distribution functions of the Monte Carlo sampler. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mc/mc.h"

#include "sstcheck.h"

/* Known-answer vectors of Philox4x64-10 published with Random123 (kat_vectors). */
static void testPhiloxKat(void)
{
	static const struct {
		uint64_t ctr[4], key[2], out[4];
	} kat[] = {
		{{0, 0, 0, 0}, {0, 0},
		 {0x16554d9eca36314cull, 0xdb20fe9d672d0fdcull, 0xd7e772cee186176bull, 0x7e68b68aec7ba23bull}},
		{{~0ull, ~0ull, ~0ull, ~0ull}, {~0ull, ~0ull},
		 {0x87b092c3013fe90bull, 0x438c3c67be8d0224ull, 0x9cc7d7c69cd777b6ull, 0xa09caebf594f0ba0ull}},
		{{0x243f6a8885a308d3ull, 0x13198a2e03707344ull, 0xa4093822299f31d0ull, 0x082efa98ec4e6c89ull},
		 {0x452821e638d01377ull, 0xbe5466cf34e90c6cull},
		 {0xa528f45403e61d95ull, 0x38c72dbd566e9788ull, 0xa5a1610e72fd18b5ull, 0x57bd43b5e52b7fe6ull}},
	};
	for (size_t t = 0; t < sizeof kat / sizeof *kat; ++t) {
		uint64_t w[4];
		ssMc_Philox(kat[t].key[0], kat[t].key[1], kat[t].ctr[0], kat[t].ctr[1], kat[t].ctr[2],
		            kat[t].ctr[3], w);
		for (int i = 0; i < 4; ++i)
			CHECK(w[i] == kat[t].out[i], "philox KAT %zu word %d: %016llx", t, i, (unsigned long long)w[i]);
	}
}

static void testU01(void)
{
	CHECK(ssMc_U01(0) > 0.0 && ssMc_U01(0) == 0x1p-53, "U01(0) = %a", ssMc_U01(0));
	CHECK(ssMc_U01(~0ull) < 1.0 && ssMc_U01(~0ull) == 1.0 - 0x1p-53, "U01(max) = %a must stay below 1",
	      ssMc_U01(~0ull));
}

/* AS241 is accurate to about 1e-16 relative; the reference values below are quoted to 16
 * digits, so 1e-14 relative leaves room for the last digits of the references only. */
static void testNormalQuantile(void)
{
	static const struct {
		double p, z;
	} ref[] = {
		{0.5, 0.0},
		{0.975, 1.959963984540054},
		{0.025, -1.959963984540054},
		{0.99865010196837, 3.0},              /* Phi(3) = 0.998650101968370 */
		{0.8413447460685429, 1.0},            /* Phi(1) */
		{1e-10, -6.361340902404056},
		{1e-300, -37.047096299361199},        /* tail branch (r > 5) */
	};
	for (size_t i = 0; i < sizeof ref / sizeof *ref; ++i) {
		double z = ssMc_NormalQuantile(ref[i].p);
		double tol = ref[i].z == 0.0 ? 1e-15 : 1e-13 * fabs(ref[i].z);
		if (ref[i].p == 0.99865010196837) tol = 1e-12; /* the reference p has 14 digits */
		CHECK(fabs(z - ref[i].z) <= tol, "quantile(%g) = %.17g, want %.17g", ref[i].p, z, ref[i].z);
	}
	/* round trip through the CDF on the lower half (where Phi keeps its relative
	 * precision): |dz| = |dp| / phi(z), with |dp| ~ 1e-16 p this is below 1e-13 up to 8 */
	for (double z = -8.0; z <= 0.0; z += 0.03125) {
		double back = ssMc_NormalQuantile(ssMc_NormalCdf(z));
		CHECK(fabs(back - z) < 1e-13 * (1.0 + fabs(z)), "round trip at %g: %.17g", z, back);
	}
	/* symmetry */
	for (double p = 0.001; p < 0.5; p += 0.0137)
		CHECK(fabs(ssMc_NormalQuantile(p) + ssMc_NormalQuantile(1.0 - p)) < 1e-14,
		      "symmetry at %g", p);
	CHECK(isinf(ssMc_NormalQuantile(0.0)) && ssMc_NormalQuantile(0.0) < 0, "quantile(0)");
	CHECK(isnan(ssMc_NormalQuantile(1.5)), "quantile(1.5) must be NaN");
}

static void testTruncNormal(void)
{
	/* quantile stays inside [a, b] and reproduces the CDF ratio, also far in a tail */
	const double ab[][2] = {{-1.0, 2.0}, {0.0, HUGE_VAL}, {5.0, 6.0}, {-HUGE_VAL, -7.0}, {-0.1, 0.1}};
	for (size_t i = 0; i < sizeof ab / sizeof *ab; ++i) {
		double a = ab[i][0], b = ab[i][1];
		for (double u = 0.01; u < 1.0; u += 0.049) {
			double z = ssMc_TruncNormalQuantile(a, b, u);
			CHECK(z >= a && z <= b, "truncated quantile %g outside [%g, %g]", z, a, b);
			/* (Phi(z) - Phi(a)) / (Phi(b) - Phi(a)) = u, in upper-tail form when a >= 0 */
			double frac = a >= 0.0 ? (ssMc_NormalCdf(-a) - ssMc_NormalCdf(-z)) /
			                             (ssMc_NormalCdf(-a) - ssMc_NormalCdf(-b))
			                       : (ssMc_NormalCdf(z) - ssMc_NormalCdf(a)) /
			                             (ssMc_NormalCdf(b) - ssMc_NormalCdf(a));
			/* 1e-9: the CDF differences lose digits only for the narrow [-0.1, 0.1] and the
			 * far tails (Phi(-7) ~ 1e-12, relative precision kept by the tail forms) */
			CHECK(fabs(frac - u) < 1e-9, "truncated [%g,%g] at u=%g: fraction %.12g", a, b, u, frac);
		}
	}
}

static void testPermutation(void)
{
	const uint64_t sizes[] = {1, 2, 3, 7, 64, 1000, 1025, 4096};
	for (size_t s = 0; s < sizeof sizes / sizeof *sizes; ++s) {
		uint64_t n = sizes[s];
		unsigned char *seen = calloc(n, 1);
		int ok = 1;
		long fixedPoints = 0;
		for (uint64_t i = 0; i < n; ++i) {
			uint64_t p = ssMc_Permute(42, 7, 0, i, n);
			if (p >= n || seen[p]) ok = 0;
			else seen[p] = 1;
			fixedPoints += p == i;
		}
		CHECK(ok, "Permute is not a bijection of [0, %llu)", (unsigned long long)n);
		/* a random permutation has 1 fixed point on average (Poisson(1)); 8 or more has
		 * probability 1e-5: more means the network barely mixes */
		CHECK(n < 16 || fixedPoints < 8, "n=%llu: %ld fixed points", (unsigned long long)n, fixedPoints);
		free(seen);
	}
	/* different keys give different permutations */
	int differ = 0;
	for (uint64_t i = 0; i < 100; ++i) differ += ssMc_Permute(1, 7, 0, i, 100) != ssMc_Permute(2, 7, 0, i, 100);
	CHECK(differ > 50, "permutations of seeds 1 and 2 agree at %d of 100 places", 100 - differ);
}

static void testHash(void)
{
	/* FNV-1a 64 reference values */
	CHECK(ssMc_Hash("") == 0xcbf29ce484222325ull, "FNV-1a of empty string");
	CHECK(ssMc_Hash("a") == 0xaf63dc4c8601ec8cull, "FNV-1a of 'a'");
}

int main(void)
{
	testPhiloxKat();
	testU01();
	testNormalQuantile();
	testTruncNormal();
	testPermutation();
	testHash();
	if (failures) fprintf(stderr, "%d failure(s)\n", failures);
	else printf("mc random: all checks passed\n");
	return failures ? 1 : 0;
}
