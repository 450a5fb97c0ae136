/*
 * Helpers of the constraint tests: hand-made body states (no core code involved) and small
 * vector algebra. Header only (static), included by the unit tests.
 */
#ifndef SS_CTEST_BODIES_H
#define SS_CTEST_BODIES_H

#include <math.h>
#include <string.h>

#include "stagesep/plugin.h"

/* deterministic pseudo-random numbers in [-1, 1) (64-bit LCG, Knuth's MMIX constants) */
static inline double ct_rand(void)
{
	static unsigned long long ctRandState = 0x2545F4914F6CDD1DULL;
	ctRandState = ctRandState * 6364136223846793005ULL + 1442695040888963407ULL;
	return (double)(ctRandState >> 11) / 4503599627370496.0 - 1.0; /* 2^52 */
}

static inline void ct_quat_to_dcm(const double q[4], double R[3][3])
{
	double w = q[0], x = q[1], y = q[2], z = q[3];
	R[0][0] = 1 - 2 * (y * y + z * z);
	R[0][1] = 2 * (x * y - w * z);
	R[0][2] = 2 * (x * z + w * y);
	R[1][0] = 2 * (x * y + w * z);
	R[1][1] = 1 - 2 * (x * x + z * z);
	R[1][2] = 2 * (y * z - w * x);
	R[2][0] = 2 * (x * z - w * y);
	R[2][1] = 2 * (y * z + w * x);
	R[2][2] = 1 - 2 * (x * x + y * y);
}

static inline void ct_normalize4(double q[4])
{
	double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
	for (int i = 0; i < 4; ++i)
		q[i] /= n;
}

static inline void ct_mat_vec(const double M[3][3], const double v[3], double out[3])
{
	double r[3];
	for (int i = 0; i < 3; ++i)
		r[i] = M[i][0] * v[0] + M[i][1] * v[1] + M[i][2] * v[2];
	memcpy(out, r, sizeof r);
}

static inline void ct_mat_t_vec(const double M[3][3], const double v[3], double out[3])
{
	double r[3];
	for (int i = 0; i < 3; ++i)
		r[i] = M[0][i] * v[0] + M[1][i] * v[1] + M[2][i] * v[2];
	memcpy(out, r, sizeof r);
}

static inline void ct_cross(const double a[3], const double b[3], double out[3])
{
	double r[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
	memcpy(out, r, sizeof r);
}

static inline double ct_dot(const double a[3], const double b[3])
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline double ct_norm(const double a[3])
{
	return sqrt(ct_dot(a, a));
}

/** Inertia tensor in B from Ix, Iy, Iz, Ixy, Ixz, Iyz (Ixy = +sum m x y; PHYSICS.md 2). */
static inline void ct_inertia(double I[3][3], double ix, double iy, double iz, double ixy, double ixz, double iyz)
{
	I[0][0] = ix;
	I[1][1] = iy;
	I[2][2] = iz;
	I[0][1] = I[1][0] = -ixy;
	I[0][2] = I[2][0] = -ixz;
	I[1][2] = I[2][1] = -iyz;
}

/** A body state from E-frame position, quaternion, E-frame velocity and E-frame rate. */
static inline void ct_body(ssBodyState *b, const double r[3], const double q[4], const double vE[3],
                    const double wE[3], double mass, const double I[3][3])
{
	memset(b, 0, sizeof *b);
	memcpy(b->position, r, 3 * sizeof(double));
	memcpy(b->quat, q, 4 * sizeof(double));
	ct_normalize4(b->quat);
	ct_quat_to_dcm(b->quat, b->dcm);
	memcpy(b->velocityE, vE, 3 * sizeof(double));
	ct_mat_t_vec(b->dcm, vE, b->velocity);
	ct_mat_t_vec(b->dcm, wE, b->rate);
	b->mass = mass;
	memcpy(b->inertia, I, 9 * sizeof(double));
}

/** I_E = dcm I_B dcm^T */
static inline void ct_inertia_e(const ssBodyState *b, double IE[3][3])
{
	double t[3][3];
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j)
			t[i][j] = b->dcm[i][0] * b->inertia[0][j] + b->dcm[i][1] * b->inertia[1][j] +
			          b->dcm[i][2] * b->inertia[2][j];
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j)
			IE[i][j] = t[i][0] * b->dcm[j][0] + t[i][1] * b->dcm[j][1] + t[i][2] * b->dcm[j][2];
}

/** Solves the 3x3 system M x = y by Cramer's rule (test reference, independent of the core). */
static inline void ct_solve3(const double M[3][3], const double y[3], double x[3])
{
	double det = M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
	             M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
	             M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
	double r[3];
	for (int c = 0; c < 3; ++c) {
		double A[3][3];
		memcpy(A, M, sizeof A);
		for (int i = 0; i < 3; ++i)
			A[i][c] = y[i];
		r[c] = (A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
		        A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
		        A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0])) /
		       det;
	}
	memcpy(x, r, sizeof r);
}

#endif
