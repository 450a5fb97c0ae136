/*
 * Constraint forces by Lagrange multipliers (PHYSICS.md 3; docs/constraints.md).
 *
 * Given the free accelerations (a, alpha in E) of every body and m constraint rows
 *   J_i . (a, alpha) = rhs_i,
 * the constrained accelerations are acc = acc_free + W J^T lambda with
 *   (J W J^T) lambda = rhs - J acc_free,
 * W = diag(1/m I3, I_E^-1) per body, I_E = dcm I_B dcm^T (so I_E^-1 = dcm I_B^-1 dcm^T).
 * J^T lambda is the constraint wrench: force (N, E) and moment about the CG (N m, E).
 *
 * J W J^T is symmetric positive semi-definite; it is singular when rows are redundant
 * (two joints holding the same degree of freedom: two ball joints between the same two
 * bodies hold the rotations across the line through them twice) or empty. It is solved by a Cholesky factorisation of the
 * Jacobi-scaled matrix D A D, D = diag(A_ii^-1/2): the rows mix units (m/s^2 and rad/s^2),
 * the scaling makes the pivot test dimensionless. A pivot of the scaled matrix below
 * SS_CONSTRAINT_PIVOT_MIN (its unit diagonal, so the pivot is the fraction of a row not
 * already spanned by the rows before it) marks the row as dependent on the rows before it
 * (rank deficiency, issue 15): its multiplier is 0 and the others are the Cholesky solution of
 * the independent rows. The accelerations are then the unique ones that meet every row (for
 * a consistent system, W J^T lambda is the same for every solution lambda: the null space of
 * J W J^T is that of J^T); which joint carries the shared load is statically indeterminate,
 * and the independent rows report all of it. A dependent row whose own equation the solution
 * does not meet (relative residual above SS_CONSTRAINT_CONSISTENCY) is contradicting the
 * others, and the system is reported as singular.
 *
 * A body index < 0 in a row stands for the inertial frame (no acceleration, infinite mass):
 * a joint to the ground. Indices >= bodyCount are refused (-1).
 */
#include "sim/constraints.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/** Smallest admissible pivot of the unit-diagonal scaled matrix: below it a row is within
 *  about 1e-5 rad of the span of the others and its multiplier would lose ~10 digits. */
#define SS_CONSTRAINT_PIVOT_MIN 1e-10
/** Largest relative residual of a dependent row: the rows two ball joints on one pair share
 *  agree to the constraints' drift (velocity and position errors, ~1e-9 relative), a
 *  contradicting row misses by order 1. */
#define SS_CONSTRAINT_CONSISTENCY 1e-6

/* rows and bodies handled with stack storage; larger systems allocate */
#define SS_CONSTRAINT_STACK_ROWS 24
#define SS_CONSTRAINT_STACK_BODIES 16

typedef struct ssBodyInv {
	double invMass;      /* 1/kg */
	double invI[3][3];   /* I_E^-1, 1/(kg m^2), E */
	int ready;           /* 0 not computed, 1 ok */
} ssBodyInv;

/* Inverse of a symmetric positive definite 3x3 matrix by the adjugate; -1 when not SPD. */
static int ssInvertSpd3(const double m[3][3], double out[3][3])
{
	/* Sylvester's criterion on the leading minors */
	double m1 = m[0][0];
	double m2 = m[0][0] * m[1][1] - m[0][1] * m[1][0];
	double c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1];
	double c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2];
	double c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
	double det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
	if (!(m1 > 0.0) || !(m2 > 0.0) || !(det > 0.0) || !isfinite(det))
		return -1;
	double inv = 1.0 / det;
	out[0][0] = c00 * inv;
	out[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * inv;
	out[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * inv;
	out[1][0] = c01 * inv;
	out[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * inv;
	out[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * inv;
	out[2][0] = c02 * inv;
	out[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * inv;
	out[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * inv;
	/* symmetrise against rounding */
	for (int i = 0; i < 3; ++i)
		for (int j = i + 1; j < 3; ++j) {
			double s = 0.5 * (out[i][j] + out[j][i]);
			out[i][j] = out[j][i] = s;
		}
	return 0;
}

static int ssBodyInv_Compute(const ssBodyState *b, ssBodyInv *w)
{
	if (!(b->mass > 0.0) || !isfinite(b->mass))
		return -1;
	double invB[3][3];
	if (ssInvertSpd3(b->inertia, invB) != 0)
		return -1;
	w->invMass = 1.0 / b->mass;
	/* I_E^-1 = dcm I_B^-1 dcm^T */
	double t[3][3];
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j)
			t[i][j] = b->dcm[i][0] * invB[0][j] + b->dcm[i][1] * invB[1][j] + b->dcm[i][2] * invB[2][j];
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j)
			w->invI[i][j] = t[i][0] * b->dcm[j][0] + t[i][1] * b->dcm[j][1] + t[i][2] * b->dcm[j][2];
	w->ready = 1;
	return 0;
}

/* wj = W jac for one body side */
static void ssApplyW(const ssBodyInv *w, const double jac[6], double wj[6])
{
	for (int i = 0; i < 3; ++i) {
		wj[i] = w->invMass * jac[i];
		wj[3 + i] = w->invI[i][0] * jac[3] + w->invI[i][1] * jac[4] + w->invI[i][2] * jac[5];
	}
}

static double ssDot6(const double a[6], const double b[6])
{
	double s = 0.0;
	for (int i = 0; i < 6; ++i)
		s += a[i] * b[i];
	return s;
}

int ssConstraints_Solve(int bodyCount, const ssBodyState *bodies, const ssConstraintRow *rows,
                        int rowCount, double (*accLinear)[3], double (*accAngular)[3],
                        double *lambda)
{
	if (rowCount <= 0)
		return 0;
	if (!bodies || !rows || !accLinear || !accAngular || bodyCount <= 0)
		return -1;
	for (int i = 0; i < rowCount; ++i) {
		if (rows[i].bodyA >= bodyCount || rows[i].bodyB >= bodyCount)
			return -1;
		if (rows[i].bodyA < 0 && rows[i].bodyB < 0)
			return -1; /* a row between the ground and itself holds nothing */
	}

	/* workspace: per body inverse; per row 2 x 6 W J^T columns; A (n x n); b, scale (n) */
	size_t n = (size_t)rowCount;
	ssBodyInv invStack[SS_CONSTRAINT_STACK_BODIES];
	double wStack[SS_CONSTRAINT_STACK_ROWS * (12 + SS_CONSTRAINT_STACK_ROWS + 4)];
	ssBodyInv *inv = invStack;
	double *work = wStack;
	void *heapInv = NULL, *heapWork = NULL;
	if (bodyCount > SS_CONSTRAINT_STACK_BODIES) {
		heapInv = calloc((size_t)bodyCount, sizeof *inv);
		if (!heapInv)
			return -1;
		inv = heapInv;
	} else {
		memset(invStack, 0, sizeof invStack);
	}
	if (rowCount > SS_CONSTRAINT_STACK_ROWS) {
		heapWork = malloc(n * (12 + n + 4) * sizeof(double));
		if (!heapWork) {
			free(heapInv);
			return -1;
		}
		work = heapWork;
	}
	double *wj = work;             /* n x 12: [W_A jacA | W_B jacB] */
	double *A = wj + 12 * n;       /* n x n, row-major, then its Cholesky factor (lower) */
	double *rhs = A + n * n;       /* n: scaled right-hand side, then the solution */
	double *scale = rhs + n;       /* n: D */
	double *rhs0 = scale + n;      /* n: the scaled right-hand side (the consistency check) */
	double *dependent = rhs0 + n;  /* n: 1 for a row dependent on the rows before it */
	int status = -1;

	for (size_t i = 0; i < n; ++i) {
		const ssConstraintRow *r = &rows[i];
		int side[2] = {r->bodyA, r->bodyB};
		const double *jac[2] = {r->jacA, r->jacB};
		double bi = r->rhs;
		for (int s = 0; s < 2; ++s) {
			double *out = wj + 12 * i + 6 * s;
			int b = side[s];
			if (b < 0) {
				memset(out, 0, 6 * sizeof *out);
				continue;
			}
			if (!inv[b].ready && ssBodyInv_Compute(&bodies[b], &inv[b]) != 0)
				goto done;
			ssApplyW(&inv[b], jac[s], out);
			bi -= jac[s][0] * accLinear[b][0] + jac[s][1] * accLinear[b][1] + jac[s][2] * accLinear[b][2]
			      + jac[s][3] * accAngular[b][0] + jac[s][4] * accAngular[b][1]
			      + jac[s][5] * accAngular[b][2];
		}
		rhs[i] = bi;
	}
	/* A_ij = sum over the sides of row j that act on the same body as a side of row i */
	for (size_t i = 0; i < n; ++i) {
		int si[2] = {rows[i].bodyA, rows[i].bodyB};
		for (size_t j = 0; j <= i; ++j) {
			int sj[2] = {rows[j].bodyA, rows[j].bodyB};
			const double *jacj[2] = {rows[j].jacA, rows[j].jacB};
			double a = 0.0;
			for (int s = 0; s < 2; ++s) {
				if (si[s] < 0)
					continue;
				for (int t = 0; t < 2; ++t)
					if (sj[t] == si[s])
						a += ssDot6(jacj[t], wj + 12 * i + 6 * s);
			}
			A[i * n + j] = a;
			A[j * n + i] = a;
		}
	}
	for (size_t i = 0; i < n; ++i) {
		double d = A[i * n + i];
		if (!(d > 0.0) || !isfinite(d))
			goto done;
		scale[i] = 1.0 / sqrt(d);
	}
	for (size_t i = 0; i < n; ++i) {
		rhs[i] *= scale[i];
		for (size_t j = 0; j < n; ++j)
			A[i * n + j] *= scale[i] * scale[j];
	}
	/* Cholesky, lower triangle in place (the upper keeps the scaled matrix, whose diagonal is
	 * 1); a dependent row gets a unit pivot and a zero column, so the factor of the others is
	 * the Cholesky factor of their own submatrix */
	int anyDependent = 0;
	for (size_t j = 0; j < n; ++j) {
		rhs0[j] = rhs[j];
		dependent[j] = 0;
		double d = A[j * n + j];
		for (size_t k = 0; k < j; ++k)
			d -= A[j * n + k] * A[j * n + k];
		if (!isfinite(d))
			goto done;
		if (!(d > SS_CONSTRAINT_PIVOT_MIN)) {
			dependent[j] = 1;
			anyDependent = 1;
			A[j * n + j] = 1.0;
			for (size_t i = j + 1; i < n; ++i)
				A[i * n + j] = 0.0;
			continue;
		}
		d = sqrt(d);
		A[j * n + j] = d;
		for (size_t i = j + 1; i < n; ++i) {
			double s = A[i * n + j];
			for (size_t k = 0; k < j; ++k)
				s -= A[i * n + k] * A[j * n + k];
			A[i * n + j] = s / d;
		}
	}
	/* L y = rhs, L^T x = y; a dependent row's unknowns are 0 */
	for (size_t i = 0; i < n; ++i) {
		double s = rhs[i];
		for (size_t k = 0; k < i; ++k)
			s -= A[i * n + k] * rhs[k];
		rhs[i] = dependent[i] ? 0.0 : s / A[i * n + i];
	}
	for (size_t ii = n; ii-- > 0;) {
		double s = rhs[ii];
		for (size_t k = ii + 1; k < n; ++k)
			s -= A[k * n + ii] * rhs[k];
		rhs[ii] = dependent[ii] ? 0.0 : s / A[ii * n + ii];
	}
	/* each dependent row's own equation, with the scaled matrix from the upper triangle */
	for (size_t j = 0; anyDependent && j < n; ++j) {
		if (!dependent[j])
			continue;
		double got = 0.0, size = fabs(rhs0[j]);
		for (size_t k = 0; k < n; ++k) {
			double a = k == j ? 1.0 : (k > j ? A[j * n + k] : A[k * n + j]);
			got += a * rhs[k];
			size += fabs(a * rhs[k]);
		}
		if (!(fabs(rhs0[j] - got) <= SS_CONSTRAINT_CONSISTENCY * size + 1e-300))
			goto done;
	}
	for (size_t i = 0; i < n; ++i) {
		double l = rhs[i] * scale[i];
		if (!isfinite(l))
			goto done;
		rhs[i] = l;
	}
	/* acc += W J^T lambda */
	for (size_t i = 0; i < n; ++i) {
		int side[2] = {rows[i].bodyA, rows[i].bodyB};
		for (int s = 0; s < 2; ++s) {
			int b = side[s];
			if (b < 0)
				continue;
			const double *w = wj + 12 * i + 6 * s;
			for (int k = 0; k < 3; ++k) {
				accLinear[b][k] += w[k] * rhs[i];
				accAngular[b][k] += w[3 + k] * rhs[i];
			}
		}
		if (lambda)
			lambda[i] = rhs[i];
	}
	status = 0;
done:
	free(heapWork);
	free(heapInv);
	return status;
}
