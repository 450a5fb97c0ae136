/*
 * The polynomial bound under certified clearance skipping (sim/polybound.h, docs/contact.md
 * "Skipping queries"): the Bernstein coefficients of the degree-4 polynomial through its
 * values at theta = 0, 1/4, 1/2, 3/4, 1 bound it over all of [0, 1], and those of its
 * derivative bound the derivative. Checked against brute-force sampling at 10^4 + 1 points of
 * random polynomials, evaluated here in the power basis by Horner (no code shared with the
 * Bernstein conversion). Then the case the old step estimate (the largest of the five node
 * values of the rate x 1.05 plus the largest change between neighbours) misses: a rate |p|
 * whose node values are all equal while |p| is 1.6 times larger between them; the test
 * requires that the old estimate misses it (else the test shows nothing) and that the new
 * bound does not, and counts the misses of both over random vector rates (norms of 3-vector
 * polynomials, as the relative velocity is).
 *
 * Tolerance: the Bernstein coefficients are sums of the node values with weights whose
 * magnitudes sum to at most 16 (the derivative's, differences of them times 4: 128), each
 * node value carries Horner's round-off (a few epsilon of sum |a_i|), and the brute force's
 * own Horner evaluation as much again: 1e-13 (sum |a_i|) is 2 to 3 orders above all of it and
 * 10 orders below the bulges the bound must catch.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "sim/polybound.h"
#include "sstcheck.h"

#define SAMPLES 10000

static unsigned long long gState = 0x9e3779b97f4a7c15ull;
static double uniform(void) /* [0, 1), xorshift64* */
{
	gState ^= gState >> 12;
	gState ^= gState << 25;
	gState ^= gState >> 27;
	return (double)((gState * 2685821657736338717ull) >> 11) * (1.0 / 9007199254740992.0);
}

static double horner(const double a[5], double t) { return (((a[4] * t + a[3]) * t + a[2]) * t + a[1]) * t + a[0]; }
static double hornerDerivative(const double a[5], double t)
{
	return ((4 * a[4] * t + 3 * a[3]) * t + 2 * a[2]) * t + a[1];
}

/* the old estimate of a rate's maximum over a step from its five node values */
static double oldEstimate(const double v[5])
{
	double best = 0, jump = 0;
	for (int k = 0; k < 5; ++k) {
		best = fmax(best, v[k]);
		if (k > 0) jump = fmax(jump, fabs(v[k] - v[k - 1]));
	}
	return 1.05 * best + jump;
}

/* Random degree-4 polynomials: the values and derivatives at every sample lie inside the
 * Bernstein ranges; returns the mean overestimate of the range's top over the true maximum,
 * relative to the range's width (how loose the bound is). */
static double scalarRanges(int count)
{
	double looseness = 0;
	for (int c = 0; c < count; ++c) {
		double a[5], scale = pow(10.0, 6 * uniform() - 3), sumAbs = 0;
		for (int i = 0; i < 5; ++i) {
			a[i] = scale * (2 * uniform() - 1) * (i > 0 && uniform() < 0.5 ? 40 : 1); /* bulging ones too */
			sumAbs += fabs(a[i]) * (1 + i);
		}
		double v[5], b[5], d[4], lo, hi, dlo, dhi;
		for (int k = 0; k < 5; ++k) v[k] = horner(a, 0.25 * k);
		ssPoly_BernsteinFromNodes(v, b);
		ssPoly_BernsteinDerivative(b, 4, d);
		ssPoly_BernsteinRange(b, 4, &lo, &hi);
		ssPoly_BernsteinRange(d, 3, &dlo, &dhi);
		const double tol = 1e-13 * sumAbs;
		double top = -HUGE_VAL, bottom = HUGE_VAL, worst = 0, worstD = 0;
		for (int j = 0; j <= SAMPLES; ++j) {
			const double t = (double)j / SAMPLES, p = horner(a, t), dp = hornerDerivative(a, t);
			top = fmax(top, p);
			bottom = fmin(bottom, p);
			worst = fmax(worst, fmax(p - hi, lo - p));
			worstD = fmax(worstD, fmax(dp - dhi, dlo - dp));
		}
		CHECK(worst <= tol, "polynomial %d: value outside its Bernstein range by %.3g (tolerance %.3g)", c, worst, tol);
		CHECK(worstD <= tol, "polynomial %d: derivative outside its range by %.3g (tolerance %.3g)", c, worstD, tol);
		if (hi > lo) looseness += (hi - top) / (hi - lo);
	}
	return looseness / count;
}

/* Brute-force maximum of |p(theta)| for a 3-vector polynomial (power basis), and its bound:
 * the largest norm of its Bernstein control vectors */
static void vectorRate(const double a[3][5], double *trueMax, double nodes[5], double *bound)
{
	double b[3][5], v[5];
	for (int i = 0; i < 3; ++i) {
		for (int k = 0; k < 5; ++k) v[k] = horner(a[i], 0.25 * k);
		ssPoly_BernsteinFromNodes(v, b[i]);
	}
	*bound = 0;
	for (int k = 0; k < 5; ++k) {
		double n2 = 0, m2 = 0;
		for (int i = 0; i < 3; ++i) {
			n2 += b[i][k] * b[i][k];
			const double x = horner(a[i], 0.25 * k);
			m2 += x * x;
		}
		*bound = fmax(*bound, sqrt(n2));
		nodes[k] = sqrt(m2);
	}
	*trueMax = 0;
	for (int j = 0; j <= SAMPLES; ++j) {
		double n2 = 0;
		for (int i = 0; i < 3; ++i) {
			const double x = horner(a[i], (double)j / SAMPLES);
			n2 += x * x;
		}
		*trueMax = fmax(*trueMax, sqrt(n2));
	}
}

int main(void)
{
#if defined(__SANITIZE_ADDRESS__)
	const int scalars = 200, vectors = 200;
#else
	const int scalars = 2000, vectors = 2000;
#endif
	double loose = scalarRanges(scalars);
	printf("%d random degree-4 polynomials: values and derivatives inside their Bernstein ranges at 10^4 points; "
	       "the range's top lies on average %.1f %% of its width above the true maximum\n",
	       scalars, 100 * loose);

	/* One component, p through +1, -1, +1, -1, +1 at the nodes: the rate |p| is 1 at every node
	 * (no change between them), and up to 5/3 between them (1.625 at theta = 1/8: the Lagrange
	 * weights there are 70, 280, -140, 56, -10 over 256) */
	{
		const double v[5] = {1, -1, 1, -1, 1};
		double b[5], lo, hi, rateNodes[5], trueMax = 0;
		ssPoly_BernsteinFromNodes(v, b);
		ssPoly_BernsteinRange(b, 4, &lo, &hi);
		for (int k = 0; k < 5; ++k) rateNodes[k] = fabs(v[k]);
		for (int j = 0; j <= SAMPLES; ++j) { /* the Lagrange form, evaluated here */
			const double t = (double)j / SAMPLES, u = 4 * t;
			static const double den[5] = {24, -6, 4, -6, 24};
			double p = 0;
			for (int i = 0; i < 5; ++i) {
				double l = 1;
				for (int m = 0; m < 5; ++m)
					if (m != i) l *= u - m;
				p += v[i] * l / den[i];
			}
			trueMax = fmax(trueMax, fabs(p));
		}
		const double old = oldEstimate(rateNodes), bound = fmax(fabs(lo), fabs(hi));
		CHECK_LOG(old < trueMax, "alternating nodes: the old estimate %.4f misses the true maximum %.4f of the rate",
		          old, trueMax);
		CHECK_LOG(bound >= trueMax, "alternating nodes: the Bernstein bound %.4f covers it", bound);
	}

	/* Random vector rates (norms of 3-vector polynomials, as the relative velocity's): half
	 * smooth (a velocity of a few m/s and random changes through the step, which the old
	 * estimate happens to cover), half with components that swing between the nodes (the
	 * polynomial through node values of alternating offsets): a step of an error-controlled
	 * integrator rarely looks like that, but the old estimate is not a bound for them */
	int oldMisses = 0, newMisses = 0;
	double worstOld = 0;
	for (int c = 0; c < vectors; ++c) {
		double a[3][5];
		for (int i = 0; i < 3; ++i) {
			a[i][0] = 4 * uniform() - 2;
			for (int k = 1; k < 5; ++k) a[i][k] = (2 * uniform() - 1) * 30 * uniform();
			if (c % 2) { /* the power basis of the polynomial through base + (-1)^k swing_k */
				double v[5], base = 4 * uniform() - 2;
				for (int k = 0; k < 5; ++k) v[k] = base + (k % 2 ? -1 : 1) * (0.5 + 0.5 * uniform());
				/* Newton's divided differences on 0, 1/4, .., 1, expanded */
				double dd[5];
				for (int k = 0; k < 5; ++k) dd[k] = v[k];
				for (int r = 1; r < 5; ++r)
					for (int k = 4; k >= r; --k) dd[k] = (dd[k] - dd[k - 1]) / (0.25 * r);
				double poly[5] = {dd[4], 0, 0, 0, 0}; /* Horner on the Newton form */
				for (int k = 3; k >= 0; --k) {
					for (int m = 4; m > 0; --m) poly[m] = poly[m - 1] - 0.25 * k * poly[m];
					poly[0] = dd[k] - 0.25 * k * poly[0];
				}
				for (int k = 0; k < 5; ++k) a[i][k] = poly[k];
			}
		}
		double trueMax, nodes[5], bound;
		vectorRate((const double(*)[5])a, &trueMax, nodes, &bound);
		const double old = oldEstimate(nodes);
		if (old < trueMax) {
			oldMisses++;
			worstOld = fmax(worstOld, trueMax / old);
		}
		if (bound < trueMax * (1 - 1e-13)) newMisses++;
	}
	CHECK_LOG(oldMisses > 0, "%d random vector rates: the old estimate misses %d of them (true maximum up to %.3f x it)",
	          vectors, oldMisses, worstOld);
	CHECK_LOG(newMisses == 0, "the Bernstein bound misses %d of them", newMisses);
	return failures ? 1 : 0;
}
