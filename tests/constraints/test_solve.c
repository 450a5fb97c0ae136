/*
 * Unit tests of ssConstraints_Solve (core/src/sim/constraints.c) and of the joint rows of
 * guide_pin / latch (stagesep/plugin_aux.h) on hand-made bodies.
 *
 *  - glued: two bodies held by the six latch rows move as the merged rigid body (analytic:
 *    Newton-Euler of the merged body, including the omega x I omega and centripetal terms);
 *  - internal: the constraint wrenches of two-body rows carry no net force and no net moment
 *    about the origin (momentum conservation), in any state, also a violated one;
 *  - residual: after the solve every row holds, J acc = rhs;
 *  - derivation: Cdot and the acceleration-level rows agree with finite differences along an
 *    exact trajectory (constant linear and angular accelerations);
 *  - ground rows (body index -1), singular systems (redundant rows solved, contradicting
 *    ones refused), two ball joints on one pair, bad input.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ctest_bodies.h"
#include "stagesep/plugin_aux.h"
#include "sim/constraints.h"

/* Table 1 of the paper (PHYSICS.md 8) with products of inertia, so I_E is a full matrix */
static void table1_inertias(double IA[3][3], double IB[3][3])
{
	ct_inertia(IA, 2500, 25000, 25000, 30, -20, 15);
	ct_inertia(IB, 50, 200, 200, 4, 3, -2);
}

static void random_vec(double v[3], double scale)
{
	for (int i = 0; i < 3; ++i)
		v[i] = scale * ct_rand();
}

static void random_quat(double q[4])
{
	for (int i = 0; i < 4; ++i)
		q[i] = ct_rand();
	ct_normalize4(q);
}

/* free accelerations of a body under force F (E) and moment M (E, about its CG):
 * a = F / m, alpha = I_E^-1 (M - w x I_E w) (Euler's equation written in E) */
static void free_acc(const ssBodyState *b, const double F[3], const double M[3], double a[3], double al[3])
{
	double IE[3][3], w[3], Iw[3], wIw[3], rhs[3];
	ct_inertia_e(b, IE);
	ct_mat_vec(b->dcm, b->rate, w);
	ct_mat_vec(IE, w, Iw);
	ct_cross(w, Iw, wIw);
	for (int i = 0; i < 3; ++i) {
		a[i] = F[i] / b->mass;
		rhs[i] = M[i] - wIw[i];
	}
	ct_solve3(IE, rhs, al);
}

/* the six latch rows (3 translations along A's axes, 3 rotations) */
static int latch_rows(const ssBodyState *bodies, const double dA[3], const double dB[3], double omega,
                      double zeta, ssConstraintRow *rows)
{
	ssJointKin k;
	ssJoint_Kinematics(&bodies[0], &bodies[1], dA, dB, &k);
	for (int axis = 0; axis < 3; ++axis) {
		ssJoint_TranslationRow(&k, axis, 0, 1, omega, zeta, &rows[axis], NULL);
		ssJoint_RotationRow(&k, axis, 0, 1, omega, zeta, &rows[3 + axis], NULL);
	}
	return 6;
}

/* Two bodies glued at a common point P with a common attitude and a common rate: after the
 * solve their accelerations are those of the merged rigid body. */
static void test_glued_equals_merged(void **state)
{
	(void)state;
	double IA[3][3], IB[3][3];
	table1_inertias(IA, IB);
	for (int trial = 0; trial < 20; ++trial) {
		double q[4], w[3], rA[3], rB[3], vA[3], vB[3], P[3];
		random_quat(q);
		random_vec(w, trial == 0 ? 0.0 : 6.0 * 3.14159265358979323846); /* up to the paper's 6 pi rad/s spin */
		random_vec(rA, 1.0);
		random_vec(rB, 3.0);
		random_vec(vA, 2.0);
		random_vec(P, 2.0);
		double d[3], wd[3];
		for (int i = 0; i < 3; ++i)
			d[i] = rB[i] - rA[i];
		ct_cross(w, d, wd);
		for (int i = 0; i < 3; ++i)
			vB[i] = vA[i] + wd[i]; /* rigid: consistent velocities */
		ssBodyState bodies[2];
		ct_body(&bodies[0], rA, q, vA, w, 2000.0, IA);
		ct_body(&bodies[1], rB, q, vB, w, 500.0, IB);
		double pa[3], pb[3], dA[3], dB[3];
		for (int i = 0; i < 3; ++i) {
			pa[i] = P[i] - rA[i];
			pb[i] = P[i] - rB[i];
		}
		ct_mat_t_vec(bodies[0].dcm, pa, dA);
		ct_mat_t_vec(bodies[1].dcm, pb, dB);

		double FA[3], FB[3], MA[3], MB[3];
		random_vec(FA, 5000.0);
		random_vec(FB, 5000.0);
		random_vec(MA, 3000.0);
		random_vec(MB, 300.0);
		double acc[2][3], alp[2][3];
		free_acc(&bodies[0], FA, MA, acc[0], alp[0]);
		free_acc(&bodies[1], FB, MB, acc[1], alp[1]);

		ssConstraintRow rows[6];
		/* Baumgarte on (50 rad/s, 1): the state is consistent, C = Cdot = 0, so it must not matter */
		int n = latch_rows(bodies, dA, dB, 50.0, 1.0, rows);
		double lambda[6];
		assert_int_equal(ssConstraints_Solve(2, bodies, rows, n, acc, alp, lambda), 0);

		/* merged body: mass, CG c, inertia about c (parallel axis theorem), all in E */
		double m = bodies[0].mass + bodies[1].mass;
		double c[3], IAE[3][3], IBE[3][3], Ic[3][3];
		for (int i = 0; i < 3; ++i)
			c[i] = (bodies[0].mass * rA[i] + bodies[1].mass * rB[i]) / m;
		ct_inertia_e(&bodies[0], IAE);
		ct_inertia_e(&bodies[1], IBE);
		double dAc[3], dBc[3];
		for (int i = 0; i < 3; ++i) {
			dAc[i] = rA[i] - c[i];
			dBc[i] = rB[i] - c[i];
		}
		for (int i = 0; i < 3; ++i)
			for (int j = 0; j < 3; ++j) {
				double del = i == j ? 1.0 : 0.0;
				Ic[i][j] = IAE[i][j] + IBE[i][j] +
				           bodies[0].mass * (ct_dot(dAc, dAc) * del - dAc[i] * dAc[j]) +
				           bodies[1].mass * (ct_dot(dBc, dBc) * del - dBc[i] * dBc[j]);
			}
		double Ftot[3], Mtot[3], t1[3], t2[3];
		ct_cross(dAc, FA, t1);
		ct_cross(dBc, FB, t2);
		for (int i = 0; i < 3; ++i) {
			Ftot[i] = FA[i] + FB[i];
			Mtot[i] = MA[i] + MB[i] + t1[i] + t2[i];
		}
		double Iw[3], wIw[3], rhs[3], al[3], ac[3];
		ct_mat_vec(Ic, w, Iw);
		ct_cross(w, Iw, wIw);
		for (int i = 0; i < 3; ++i) {
			rhs[i] = Mtot[i] - wIw[i];
			ac[i] = Ftot[i] / m;
		}
		ct_solve3(Ic, rhs, al);
		const double *dd[2] = {dAc, dBc};
		for (int b = 0; b < 2; ++b) {
			double ad[3], wd2[3], wwd[3];
			ct_cross(al, dd[b], ad);
			ct_cross(w, dd[b], wd2);
			ct_cross(w, wd2, wwd);
			/* Tolerance: both sides are exact formulas evaluated in double precision; the scaled
			 * 6x6 system is well conditioned (Table 1 bodies, cond < 1e6), so the expected
			 * difference is ~1e-16 * 1e6 relative. 1e-9 relative to the acceleration scale (the
			 * centripetal term w^2 |d| reaches ~1e3 m/s^2) catches any wrong or missing term,
			 * which would be of the order of that scale. */
			double scaleA = 1.0 + ct_norm(ac) + ct_norm(al) * ct_norm(dd[b]) + ct_norm(wwd);
			double scaleAl = 1.0 + ct_norm(al);
			for (int i = 0; i < 3; ++i) {
				double expect = ac[i] + ad[i] + wwd[i];
				if (fabs(acc[b][i] - expect) > 1e-9 * scaleA || fabs(alp[b][i] - al[i]) > 1e-9 * scaleAl) {
					fprintf(stderr, "trial %d body %d comp %d: a %.17g vs %.17g, alpha %.17g vs %.17g\n",
					        trial, b, i, acc[b][i], expect, alp[b][i], al[i]);
					fail();
				}
			}
		}
	}
}

/* Internal rows: the constraint wrench on the pair has zero resultant force and zero moment
 * about the origin, in arbitrary (even violated) states: momentum is conserved. */
static void test_internal_wrench_conserves_momentum(void **state)
{
	(void)state;
	double IA[3][3], IB[3][3];
	table1_inertias(IA, IB);
	for (int trial = 0; trial < 20; ++trial) {
		double qA[4], qB[4], wA[3], wB[3], rA[3], rB[3], vA[3], vB[3], dA[3], dB[3];
		random_quat(qA);
		random_quat(qB);
		random_vec(wA, 5.0);
		random_vec(wB, 5.0);
		random_vec(rA, 1.0);
		random_vec(rB, 3.0);
		random_vec(vA, 2.0);
		random_vec(vB, 2.0);
		random_vec(dA, 1.0);
		random_vec(dB, 1.0);
		ssBodyState bodies[2];
		ct_body(&bodies[0], rA, qA, vA, wA, 2000.0, IA);
		ct_body(&bodies[1], rB, qB, vB, wB, 500.0, IB);
		double acc[2][3] = {{0}}, alp[2][3] = {{0}}, acc0[2][3], alp0[2][3];
		for (int b = 0; b < 2; ++b) {
			random_vec(acc[b], 10.0);
			random_vec(alp[b], 10.0);
		}
		memcpy(acc0, acc, sizeof acc);
		memcpy(alp0, alp, sizeof alp);
		ssConstraintRow rows[6];
		/* the guide pin's five rows: lateral y, z and the three rotations */
		ssJointKin k;
		ssJoint_Kinematics(&bodies[0], &bodies[1], dA, dB, &k);
		ssJoint_TranslationRow(&k, 1, 0, 1, 50.0, 1.0, &rows[0], NULL);
		ssJoint_TranslationRow(&k, 2, 0, 1, 50.0, 1.0, &rows[1], NULL);
		for (int axis = 0; axis < 3; ++axis)
			ssJoint_RotationRow(&k, axis, 0, 1, 50.0, 1.0, &rows[2 + axis], NULL);
		double lambda[5];
		assert_int_equal(ssConstraints_Solve(2, bodies, rows, 5, acc, alp, lambda), 0);
		double F[3] = {0}, H[3] = {0}, Fscale = 0.0, Hscale = 0.0;
		for (int b = 0; b < 2; ++b) {
			double IE[3][3], f[3], dal[3], mo[3], rxf[3];
			ct_inertia_e(&bodies[b], IE);
			for (int i = 0; i < 3; ++i) {
				f[i] = bodies[b].mass * (acc[b][i] - acc0[b][i]);
				dal[i] = alp[b][i] - alp0[b][i];
			}
			ct_mat_vec(IE, dal, mo); /* constraint moment about the CG = I_E delta alpha */
			ct_cross(bodies[b].position, f, rxf);
			for (int i = 0; i < 3; ++i) {
				F[i] += f[i];
				H[i] += rxf[i] + mo[i];
			}
			Fscale += ct_norm(f);
			Hscale += ct_norm(rxf) + ct_norm(mo);
		}
		/* Tolerance: cancellation of two equal and opposite wrenches in double precision,
		 * 1e-12 relative to their size (rounding of 1e-16 amplified by the solve). */
		assert_true(Fscale > 0.0);
		assert_true(ct_norm(F) <= 1e-12 * Fscale);
		assert_true(ct_norm(H) <= 1e-12 * Hscale);
		/* residual: each row holds after the solve; scale of a row = |jac| |acc| + |rhs| */
		for (int i = 0; i < 5; ++i) {
			double r = -rows[i].rhs, s = fabs(rows[i].rhs);
			for (int j = 0; j < 3; ++j) {
				r += rows[i].jacA[j] * acc[0][j] + rows[i].jacA[3 + j] * alp[0][j] +
				     rows[i].jacB[j] * acc[1][j] + rows[i].jacB[3 + j] * alp[1][j];
				s += fabs(rows[i].jacA[j] * acc[0][j]) + fabs(rows[i].jacA[3 + j] * alp[0][j]) +
				     fabs(rows[i].jacB[j] * acc[1][j]) + fabs(rows[i].jacB[3 + j] * alp[1][j]);
			}
			assert_true(fabs(r) <= 1e-12 * s + 1e-300);
		}
	}
}

/* ---- derivation check by finite differences ------------------------------------------- */

typedef struct ctTraj {
	double r0[3], v0[3], a[3];    /* E */
	double q0[4], w0[3], al[3];   /* attitude at t = 0, E rate, E angular acceleration */
	double mass, I[3][3];
} ctTraj;

/* dq/dt = 1/2 (0, w_E(t)) (x) q */
static void qdot(const double q[4], const double w[3], double out[4])
{
	out[0] = -0.5 * (w[0] * q[1] + w[1] * q[2] + w[2] * q[3]);
	out[1] = 0.5 * (w[0] * q[0] + w[1] * q[3] - w[2] * q[2]);
	out[2] = 0.5 * (w[1] * q[0] + w[2] * q[1] - w[0] * q[3]);
	out[3] = 0.5 * (w[2] * q[0] + w[0] * q[2] - w[1] * q[1]);
}

/* the body state at time t on its trajectory; attitude by RK4 with 64 substeps (error
 * ~ (t/64)^5 |w|^5, below 1e-25 for |t| <= 4e-3 s and |w| < 10 rad/s) */
static void traj_state(const ctTraj *tr, double t, ssBodyState *b)
{
	double q[4];
	memcpy(q, tr->q0, sizeof q);
	int N = 64;
	double h = t / N;
	for (int s = 0; s < N; ++s) {
		double t0 = s * h, k1[4], k2[4], k3[4], k4[4], y[4], w[3];
		for (int i = 0; i < 3; ++i)
			w[i] = tr->w0[i] + tr->al[i] * t0;
		qdot(q, w, k1);
		for (int i = 0; i < 3; ++i)
			w[i] = tr->w0[i] + tr->al[i] * (t0 + 0.5 * h);
		for (int i = 0; i < 4; ++i)
			y[i] = q[i] + 0.5 * h * k1[i];
		qdot(y, w, k2);
		for (int i = 0; i < 4; ++i)
			y[i] = q[i] + 0.5 * h * k2[i];
		qdot(y, w, k3);
		for (int i = 0; i < 3; ++i)
			w[i] = tr->w0[i] + tr->al[i] * (t0 + h);
		for (int i = 0; i < 4; ++i)
			y[i] = q[i] + h * k3[i];
		qdot(y, w, k4);
		for (int i = 0; i < 4; ++i)
			q[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
	}
	double r[3], v[3], w[3];
	for (int i = 0; i < 3; ++i) {
		r[i] = tr->r0[i] + tr->v0[i] * t + 0.5 * tr->a[i] * t * t;
		v[i] = tr->v0[i] + tr->a[i] * t;
		w[i] = tr->w0[i] + tr->al[i] * t;
	}
	ct_body(b, r, q, v, w, tr->mass, tr->I);
}

typedef struct ctRowEval {
	double C, Cd, Jacc, rhs; /* value, rate, J . acc and rhs (Baumgarte off) of one row */
} ctRowEval;

static ctRowEval eval_row(const ctTraj tr[2], double t, const double dA[3], const double dB[3], int kind,
                          int axis)
{
	ssBodyState b[2];
	traj_state(&tr[0], t, &b[0]);
	traj_state(&tr[1], t, &b[1]);
	ssJointKin k;
	ssJoint_Kinematics(&b[0], &b[1], dA, dB, &k);
	ssConstraintRow row;
	ctRowEval e;
	if (kind == 0)
		e.C = ssJoint_TranslationRow(&k, axis, 0, 1, 0.0, 0.0, &row, &e.Cd);
	else
		e.C = ssJoint_RotationRow(&k, axis, 0, 1, 0.0, 0.0, &row, &e.Cd);
	e.Jacc = 0.0;
	for (int i = 0; i < 3; ++i)
		e.Jacc += row.jacA[i] * tr[0].a[i] + row.jacA[3 + i] * tr[0].al[i] + row.jacB[i] * tr[1].a[i] +
		          row.jacB[3 + i] * tr[1].al[i];
	e.rhs = row.rhs;
	return e;
}

/* fourth-order central difference of f at 0 from samples at +-h, +-2h */
static double fd4(double fm2, double fm1, double fp1, double fp2, double h)
{
	return (8.0 * (fp1 - fm1) - (fp2 - fm2)) / (12.0 * h);
}

static void test_rows_match_finite_differences(void **state)
{
	(void)state;
	double IA[3][3], IB[3][3];
	table1_inertias(IA, IB);
	const double h = 1e-3;
	for (int trial = 0; trial < 10; ++trial) {
		ctTraj tr[2];
		for (int b = 0; b < 2; ++b) {
			random_vec(tr[b].r0, 2.0);
			random_vec(tr[b].v0, 2.0);
			random_vec(tr[b].a, 5.0);
			random_quat(tr[b].q0);
			random_vec(tr[b].w0, 3.0);
			random_vec(tr[b].al, 5.0);
		}
		tr[0].mass = 2000.0;
		tr[1].mass = 500.0;
		memcpy(tr[0].I, IA, sizeof IA);
		memcpy(tr[1].I, IB, sizeof IB);
		double dA[3], dB[3];
		random_vec(dA, 1.5);
		random_vec(dB, 1.5);
		for (int kind = 0; kind < 2; ++kind) {
			/* rotation rows: the position-level derivative is checked where the relative
			 * rotation is zero (phi' = omega_rel exactly there); the acceleration level
			 * anywhere. Run the rotation rows twice: aligned and general. */
			for (int aligned = 0; aligned < (kind == 1 ? 2 : 1); ++aligned) {
				ctTraj t2[2];
				memcpy(t2, tr, sizeof t2);
				if (kind == 1 && aligned)
					memcpy(t2[1].q0, t2[0].q0, sizeof t2[1].q0);
				for (int axis = 0; axis < 3; ++axis) {
					ctRowEval m2 = eval_row(t2, -2 * h, dA, dB, kind, axis);
					ctRowEval m1 = eval_row(t2, -h, dA, dB, kind, axis);
					ctRowEval z = eval_row(t2, 0.0, dA, dB, kind, axis);
					ctRowEval p1 = eval_row(t2, h, dA, dB, kind, axis);
					ctRowEval p2 = eval_row(t2, 2 * h, dA, dB, kind, axis);
					/* Cddot = J acc - rhs (rhs = -gamma with the Baumgarte terms off) */
					double cdd = z.Jacc - z.rhs;
					double cddFd = fd4(m2.Cd, m1.Cd, p1.Cd, p2.Cd, h);
					/* Tolerance: the 4th-order stencil's truncation error is h^4/30 |f^(5)|
					 * ~ 3e-14 |f^(5)|, with |f^(5)| < ~1e3 for these rates (3 rad/s, 1.5 m arms);
					 * rounding is ~1e-16 |f| / h ~ 1e-12. 1e-8 is far above both and far below
					 * the size of any missing velocity-product term (~1 to 100). */
					if (fabs(cdd - cddFd) > 1e-8 * (1.0 + fabs(cdd))) {
						fprintf(stderr, "trial %d kind %d axis %d: Cddot %.15g vs FD %.15g\n", trial,
						        kind, axis, cdd, cddFd);
						fail();
					}
					if (kind == 0 || aligned) {
						double cdFd = fd4(m2.C, m1.C, p1.C, p2.C, h);
						if (fabs(z.Cd - cdFd) > 1e-8 * (1.0 + fabs(z.Cd))) {
							fprintf(stderr, "trial %d kind %d axis %d: Cdot %.15g vs FD %.15g\n",
							        trial, kind, axis, z.Cd, cdFd);
							fail();
						}
					}
				}
			}
		}
	}
}

/* ---- solver mechanics -------------------------------------------------------------- */

static void one_body(ssBodyState *b)
{
	double I[3][3], r[3] = {0.1, 0.2, 0.3}, q[4] = {0.9, 0.1, -0.2, 0.3}, v[3] = {0}, w[3] = {0};
	ct_inertia(I, 50, 200, 200, 4, 3, -2);
	ct_body(b, r, q, v, w, 500.0, I);
}

static void test_ground_row(void **state)
{
	(void)state;
	ssBodyState b;
	one_body(&b);
	/* hold the CG's E x acceleration at zero against a 1000 N push: lambda = -1000 N */
	ssConstraintRow row = {.bodyA = 0, .bodyB = -1, .jacA = {1, 0, 0, 0, 0, 0}, .rhs = 0.0};
	double acc[1][3] = {{2.0, 1.0, -1.0}}, alp[1][3] = {{0.5, 0.0, 0.25}}, lambda = 0.0;
	assert_int_equal(ssConstraints_Solve(1, &b, &row, 1, acc, alp, &lambda), 0);
	/* Tolerance: one division and one multiplication, exact to rounding */
	assert_true(fabs(acc[0][0]) < 1e-15);
	assert_true(fabs(acc[0][1] - 1.0) < 1e-15 && fabs(acc[0][2] + 1.0) < 1e-15);
	assert_true(fabs(alp[0][0] - 0.5) < 1e-15 && fabs(alp[0][2] - 0.25) < 1e-15);
	assert_true(fabs(lambda + 1000.0) < 1e-9);
	/* the same row with the ground as body A */
	ssConstraintRow row2 = {.bodyA = -1, .bodyB = 0, .jacB = {0, 0, 0, 0, 1, 0}, .rhs = 3.0};
	assert_int_equal(ssConstraints_Solve(1, &b, &row2, 1, acc, alp, NULL), 0);
	assert_true(fabs(alp[0][1] - 3.0) < 1e-12);
	assert_true(fabs(acc[0][0]) < 1e-15);
}

static void test_singular_and_bad_input(void **state)
{
	(void)state;
	ssBodyState b[2];
	one_body(&b[0]);
	one_body(&b[1]);
	b[1].position[0] += 2.0;
	ssConstraintRow rows[3] = {
		{.bodyA = 0, .bodyB = 1, .jacA = {-1, 0, 0, 0, 0, 0}, .jacB = {1, 0, 0, 0, 0, 0}, .rhs = 0.0},
		{.bodyA = 0, .bodyB = 1, .jacA = {-1, 0, 0, 0, 0, 0}, .jacB = {1, 0, 0, 0, 0, 0}, .rhs = 0.0},
		{.bodyA = 0, .bodyB = 1, .jacA = {0}, .jacB = {0}, .rhs = 1.0},
	};
	double acc[2][3] = {{1, 2, 3}, {4, 5, 6}}, alp[2][3] = {{7, 8, 9}, {10, 11, 12}};
	double acc0[2][3], alp0[2][3];
	memcpy(acc0, acc, sizeof acc);
	memcpy(alp0, alp, sizeof alp);
	/* duplicated row: redundant (rank 1 of 2) but consistent: solved, the second row's
	 * multiplier 0 and the first carries the load, the accelerations those of one row: the
	 * relative x acceleration of the CGs zero (3 m/s^2 free, 250 kg reduced mass: -750 N) */
	double acc1[2][3], alp1[2][3], lam2[2] = {7, 7};
	memcpy(acc1, acc, sizeof acc);
	memcpy(alp1, alp, sizeof alp);
	assert_int_equal(ssConstraints_Solve(2, b, rows, 2, acc1, alp1, lam2), 0);
	assert_true(fabs(acc1[1][0] - acc1[0][0]) < 1e-14);
	assert_true(fabs(lam2[0] + 750.0) < 1e-10 && lam2[1] == 0.0);
	/* the same duplicated row asking for a different relative acceleration contradicts the
	 * first: singular, the accelerations are left untouched */
	ssConstraintRow contra[2] = {rows[0], rows[1]};
	contra[1].rhs = 1.0;
	assert_int_equal(ssConstraints_Solve(2, b, contra, 2, acc, alp, NULL), -1);
	assert_memory_equal(acc, acc0, sizeof acc);
	assert_memory_equal(alp, alp0, sizeof alp);
	/* empty row */
	assert_int_equal(ssConstraints_Solve(2, b, &rows[2], 1, acc, alp, NULL), -1);
	/* a row to a body that does not exist */
	ssConstraintRow bad = rows[0];
	bad.bodyB = 2;
	assert_int_equal(ssConstraints_Solve(2, b, &bad, 1, acc, alp, NULL), -1);
	/* a zero mass */
	ssBodyState z[2] = {b[0], b[1]};
	z[1].mass = 0.0;
	assert_int_equal(ssConstraints_Solve(2, z, rows, 1, acc, alp, NULL), -1);
	assert_memory_equal(acc, acc0, sizeof acc);
	/* no rows: nothing to do */
	assert_int_equal(ssConstraints_Solve(2, b, rows, 0, acc, alp, NULL), 0);
	assert_memory_equal(acc, acc0, sizeof acc);
	/* one good row: relative x acceleration of the CGs becomes zero, lambda = reduced mass
	 * times the free relative acceleration (3 m/s^2 * 250 kg) */
	double lambda;
	assert_int_equal(ssConstraints_Solve(2, b, rows, 1, acc, alp, &lambda), 0);
	assert_true(fabs(acc[1][0] - acc[0][0]) < 1e-14);
	assert_true(fabs(lambda + 3.0 * 250.0) < 1e-10);
}

/* Two ball joints between the same two bodies (issue 15): six rows of rank 5 (the rotations
 * across the line through the joints are held twice). Both bodies at rest, aligned, the
 * joints at x = -1 and +1 m on the line through both CGs (x axis); a moment M = (Mx, My, Mz)
 * on B and none on A. Closed form: the pair moves as one body except for the free rotation
 * about the joint line, so B alone takes Mx (alpha_Bx = Mx / IxB, alpha_Ax = 0) and the
 * rest (My, Mz) turns both together about the common CG: alpha_y = My / (IyA + IyB +
 * mA dA^2 + mB dB^2) with dA, dB the CGs' distances from the common CG (here on the x axis,
 * so y and z rotations move the CGs sideways). Checked: every row met, the multipliers of the
 * dependent row 0, and the free rotation. */
static void test_two_ball_joints(void **state)
{
	(void)state;
	double IA[3][3], IB[3][3];
	ct_inertia(IA, 50, 400, 400, 0, 0, 0);
	ct_inertia(IB, 20, 100, 100, 0, 0, 0);
	ssBodyState b[2];
	double q[4] = {1, 0, 0, 0}, z3[3] = {0}, rA[3] = {0, 0, 0}, rB[3] = {0.5, 0, 0};
	ct_body(&b[0], rA, q, z3, z3, 2000.0, IA);
	ct_body(&b[1], rB, q, z3, z3, 500.0, IB);
	/* joint points: x = -1 and +1 m in E: on A at (-1, 0, 0) and (1, 0, 0), on B at
	 * (-1.5, 0, 0) and (0.5, 0, 0) */
	const double pA[2][3] = {{-1, 0, 0}, {1, 0, 0}}, pB[2][3] = {{-1.5, 0, 0}, {0.5, 0, 0}};
	ssConstraintRow rows[6];
	for (int j = 0; j < 2; ++j) {
		ssJointKin k;
		ssJoint_Kinematics(&b[0], &b[1], pA[j], pB[j], &k);
		for (int a = 0; a < 3; ++a) ssJoint_TranslationRow(&k, a, 0, 1, 50.0, 1.0, &rows[3 * j + a], NULL);
	}
	const double M[3] = {3.0, 40.0, -20.0};
	double acc[2][3] = {{0}}, alp[2][3] = {{0}}, lambda[6];
	for (int k = 0; k < 3; ++k) alp[1][k] = M[k] / IB[k][k]; /* B's free angular acceleration */
	assert_int_equal(ssConstraints_Solve(2, b, rows, 6, acc, alp, lambda), 0);
	/* every row met (tolerance: rounding of a 6x6 solve of unit-scaled rows, 1e-12) */
	for (int i = 0; i < 6; ++i) {
		double r = 0.0;
		for (int j = 0; j < 3; ++j)
			r += rows[i].jacA[j] * acc[0][j] + rows[i].jacA[3 + j] * alp[0][j] + rows[i].jacB[j] * acc[1][j] +
			     rows[i].jacB[3 + j] * alp[1][j];
		assert_true(fabs(r - rows[i].rhs) <= 1e-12);
	}
	/* the free rotation about the joint line: B alone, A not at all */
	assert_true(fabs(alp[1][0] - M[0] / 20.0) < 1e-12);
	assert_true(fabs(alp[0][0]) < 1e-12);
	/* the rest turns the pair together about the common CG (x = 0.1 m) */
	double xc = (2000.0 * 0.0 + 500.0 * 0.5) / 2500.0, dA = xc, dB = 0.5 - xc;
	double Iy = 400.0 + 100.0 + 2000.0 * dA * dA + 500.0 * dB * dB;
	for (int k = 1; k < 3; ++k) {
		assert_true(fabs(alp[0][k] - M[k] / Iy) < 1e-12);
		assert_true(fabs(alp[1][k] - M[k] / Iy) < 1e-12);
	}
	/* one row is dependent and carries nothing (the rotation about z across the line is
	 * held by joint 1's y row and joint 2's y row; the solver drops the later one) */
	int zeros = 0;
	for (int i = 0; i < 6; ++i) zeros += lambda[i] == 0.0;
	assert_true(zeros >= 1);
}

/* Baumgarte: a body at rest with a lateral offset C from a ground axis gets C'' = -w^2 C */
static void test_baumgarte_rhs(void **state)
{
	(void)state;
	double I[3][3];
	ct_inertia(I, 50, 200, 200, 0, 0, 0);
	ssBodyState b[2];
	double q[4] = {1, 0, 0, 0}, z3[3] = {0}, rB[3] = {2.0, 1e-6, -2e-6};
	ct_body(&b[0], z3, q, z3, z3, 2000.0, I);
	ct_body(&b[1], rB, q, z3, z3, 500.0, I);
	ssJointKin k;
	ssJoint_Kinematics(&b[0], &b[1], z3, z3, &k);
	ssConstraintRow rows[2];
	double w = 50.0;
	double Cy = ssJoint_TranslationRow(&k, 1, 0, 1, w, 1.0, &rows[0], NULL);
	double Cz = ssJoint_TranslationRow(&k, 2, 0, 1, w, 1.0, &rows[1], NULL);
	assert_true(fabs(Cy - 1e-6) < 1e-18 && fabs(Cz + 2e-6) < 1e-18);
	/* at rest (no velocity products): rhs = -w^2 C, to rounding */
	assert_true(fabs(rows[0].rhs + w * w * Cy) <= 1e-15 * w * w * fabs(Cy));
	assert_true(fabs(rows[1].rhs + w * w * Cz) <= 1e-15 * w * w * fabs(Cz));
	double acc[2][3] = {{0}}, alp[2][3] = {{0}};
	assert_int_equal(ssConstraints_Solve(2, b, rows, 2, acc, alp, NULL), 0);
	/* the offset of the pin points is then accelerated back at C'' = -w^2 C: J acc = rhs
	 * (tolerance 1e-12 relative: rounding of the 2x2 solve) */
	for (int i = 0; i < 2; ++i) {
		double r = 0.0;
		for (int j = 0; j < 3; ++j)
			r += rows[i].jacA[j] * acc[0][j] + rows[i].jacA[3 + j] * alp[0][j] + rows[i].jacB[j] * acc[1][j] +
			     rows[i].jacB[3 + j] * alp[1][j];
		assert_true(fabs(r - rows[i].rhs) <= 1e-12 * fabs(rows[i].rhs));
	}
	/* and the CGs move towards each other laterally (y offset +1e-6: upper accelerates to -y) */
	assert_true(acc[1][1] - acc[0][1] < 0.0 && acc[1][2] - acc[0][2] > 0.0);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_glued_equals_merged),
		cmocka_unit_test(test_internal_wrench_conserves_momentum),
		cmocka_unit_test(test_rows_match_finite_differences),
		cmocka_unit_test(test_ground_row),
		cmocka_unit_test(test_singular_and_bad_input),
		cmocka_unit_test(test_baumgarte_rhs),
		cmocka_unit_test(test_two_ball_joints),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
