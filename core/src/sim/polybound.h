/*
 * Rigorous ranges of polynomials over [0, 1] through their Bernstein coefficients (certified
 * clearance skipping, docs/contact.md): a polynomial sum_k b_k B_{k,n}(theta), B_{k,n} =
 * C(n, k) theta^k (1 - theta)^(n-k), lies between the least and the largest b_k for every
 * theta in [0, 1] (the B_{k,n} are >= 0 there and sum to 1), and a vector-valued one in the
 * convex hull of its coefficient vectors, so its norm is at most the largest of theirs.
 * Inline: the clearance rate bound uses them at every integrator step.
 */
#ifndef SS_POLYBOUND_H
#define SS_POLYBOUND_H

#include <math.h>

/** The degree-4 Bernstein coefficients of the polynomial through v[k] at theta = k / 4,
 *  k = 0..4: the inverse of the basis at those nodes, [B_{k,4}(j / 4)], worked out in exact
 *  fractions. */
static inline void ssPoly_BernsteinFromNodes(const double v[5], double b[5])
{
	b[0] = v[0];
	b[1] = (-13.0 / 12.0) * v[0] + 4.0 * v[1] - 3.0 * v[2] + (4.0 / 3.0) * v[3] - 0.25 * v[4];
	b[2] = (13.0 / 18.0) * (v[0] + v[4]) - (32.0 / 9.0) * (v[1] + v[3]) + (20.0 / 3.0) * v[2];
	b[3] = -0.25 * v[0] + (4.0 / 3.0) * v[1] - 3.0 * v[2] + 4.0 * v[3] + (-13.0 / 12.0) * v[4];
	b[4] = v[4];
}

/** Two doubles as one SSE2 register (a GCC/Clang vector extension): lane-wise + - * / are the
 *  scalar IEEE operations, so each lane's values are the scalar code's bit for bit. */
typedef double DoublePair __attribute__((vector_size(16)));

/** ssPoly_BernsteinFromNodes of two polynomials at once, one a lane: the same formulas. */
static inline void ssPoly_BernsteinFromNodesPair(const DoublePair v[5], DoublePair b[5])
{
	b[0] = v[0];
	b[1] = (-13.0 / 12.0) * v[0] + 4.0 * v[1] - 3.0 * v[2] + (4.0 / 3.0) * v[3] - 0.25 * v[4];
	b[2] = (13.0 / 18.0) * (v[0] + v[4]) - (32.0 / 9.0) * (v[1] + v[3]) + (20.0 / 3.0) * v[2];
	b[3] = -0.25 * v[0] + (4.0 / 3.0) * v[1] - 3.0 * v[2] + 4.0 * v[3] + (-13.0 / 12.0) * v[4];
	b[4] = v[4];
}

/** The Bernstein coefficients (degree n - 1) of the derivative in theta of a degree-n one. */
static inline void ssPoly_BernsteinDerivative(const double *b, int n, double *d)
{
	for (int k = 0; k < n; ++k) d[k] = (double)n * (b[k + 1] - b[k]);
}

/** Its range over [0, 1]: *lo <= p(theta) <= *hi for every theta in [0, 1] (exact
 *  arithmetic; the coefficients' round-off is the caller's). */
static inline void ssPoly_BernsteinRange(const double *b, int n, double *lo, double *hi)
{
	double l = b[0], h = b[0];
	for (int k = 1; k <= n; ++k) {
		l = b[k] < l ? b[k] : l;
		h = b[k] > h ? b[k] : h;
	}
	*lo = l;
	*hi = h;
}

#endif
