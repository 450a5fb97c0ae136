/*
 * Kinematics and acceleration-level constraint rows of a joint between two rigid bodies,
 * shared by the guide_pin and latch plugins (and checked by tests/constraints). Header only,
 * static inline: plugins never link each other or the core. Derivation: docs/constraints.md.
 *
 * Notation (all vectors in E unless said otherwise):
 *   rA, rB     CG positions;  CA, CB  B->E rotation matrices (ssBodyState.dcm)
 *   dA, dB     joint points in each body's own frame, m, from its CG
 *   sA = CA dA, sB = CB dB;   pA = rA + sA,  pB = rB + sB;   e = pB - pA
 *   n_k = CA e_k              body A's axes (k = 0: x, the pin axis; 1: y; 2: z)
 *   wA, wB     angular rates in E (= dcm * rate)
 *
 * Translation row k: C = n_k . e (B's joint point offset from A's, along A's axis k)
 *   Cdot  = (wA x n_k) . e + n_k . edot,  edot = vB + wB x sB - vA - wA x sA
 *   Cddot = -n_k . aA + (n_k x (pB - rA)) . alphaA + n_k . aB + (sB x n_k) . alphaB + gamma
 *   gamma = (wA x (wA x n_k)) . e + 2 (wA x n_k) . edot
 *           + n_k . (wB x (wB x sB) - wA x (wA x sA))
 * Rotation row k: relative rotation error phi = 2 sign(q0) vec(q), q = conj(qA) (x) qB (the
 *   rotation B -> A, components on A's axes; zero when the frames are parallel)
 *   Cdot  = n_k . (wB - wA)   (= d phi_k / dt at phi = 0, exact velocity-level row)
 *   Cddot = n_k . (alphaB - alphaA) + gamma,   gamma = (wA x n_k) . (wB - wA)
 * Row emitted (plugin.h): jac . acc = rhs with rhs = -gamma - 2 zeta w Cdot - w^2 C
 * (Baumgarte: the violation obeys C'' + 2 zeta w C' + w^2 C = 0 up to integration error).
 */
#ifndef SS_JOINT_ROWS_H
#define SS_JOINT_ROWS_H

#include <math.h>

#include "stagesep/plugin.h"

typedef struct ssJointKin {
	double n[3][3];    /**< n[k]: body A's axis k in E */
	double wA[3], wB[3]; /**< angular rates in E, rad/s */
	double sA[3], sB[3]; /**< CA dA, CB dB, m (E) */
	double e[3];       /**< pB - pA, m (E) */
	double edot[3];    /**< d e / dt, m/s (E) */
	double pBrA[3];    /**< pB - rA, m (E) */
	double phi[3];     /**< relative rotation error, rad, on A's axes */
} ssJointKin;

static inline double ssJ_Dot(const double a[3], const double b[3])
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void ssJ_Cross(const double a[3], const double b[3], double out[3])
{
	double x = a[1] * b[2] - a[2] * b[1];
	double y = a[2] * b[0] - a[0] * b[2];
	double z = a[0] * b[1] - a[1] * b[0];
	out[0] = x;
	out[1] = y;
	out[2] = z;
}

/** Fills the joint kinematics of the pair (A, B) with joint points dA, dB (m, own frames). */
static inline void ssJoint_Kinematics(const ssBodyState *A, const ssBodyState *B, const double dA[3],
                                      const double dB[3], ssJointKin *k)
{
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j)
			k->n[j][i] = A->dcm[i][j];
	ssBody_ToInertial(A, A->rate, k->wA);
	ssBody_ToInertial(B, B->rate, k->wB);
	ssBody_ToInertial(A, dA, k->sA);
	ssBody_ToInertial(B, dB, k->sB);
	double wsA[3], wsB[3];
	ssJ_Cross(k->wA, k->sA, wsA);
	ssJ_Cross(k->wB, k->sB, wsB);
	for (int i = 0; i < 3; ++i) {
		double pA = A->position[i] + k->sA[i];
		double pB = B->position[i] + k->sB[i];
		k->e[i] = pB - pA;
		k->pBrA[i] = pB - A->position[i];
		k->edot[i] = B->velocityE[i] + wsB[i] - A->velocityE[i] - wsA[i];
	}
	/* q = conj(qA) (x) qB */
	const double *a = A->quat, *b = B->quat;
	double q0 = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
	double av[3] = {-a[1], -a[2], -a[3]}, bv[3] = {b[1], b[2], b[3]}, c[3];
	ssJ_Cross(av, bv, c);
	double sgn = q0 < 0.0 ? -2.0 : 2.0;
	for (int i = 0; i < 3; ++i)
		k->phi[i] = sgn * (a[0] * bv[i] + b[0] * av[i] + c[i]);
}

/** Axial sliding speed of B's joint point along A's x axis: d/dt (n_x . e), m/s. */
static inline double ssJoint_AxialRate(const ssJointKin *k)
{
	double wn[3];
	ssJ_Cross(k->wA, k->n[0], wn);
	return ssJ_Dot(wn, k->e) + ssJ_Dot(k->n[0], k->edot);
}

/** The joint's errors for output channels: lateral offset (m) and rotation error (rad). */
static inline void ssJoint_Errors(const ssJointKin *k, double *lateral, double *angle)
{
	double cy = ssJ_Dot(k->n[1], k->e), cz = ssJ_Dot(k->n[2], k->e);
	*lateral = sqrt(cy * cy + cz * cz);
	*angle = sqrt(ssJ_Dot(k->phi, k->phi));
}

/** Translation row along A's axis `axis`: fills row (jacobians, rhs); returns C, sets *cdot. */
static inline double ssJoint_TranslationRow(const ssJointKin *k, int axis, int bodyA, int bodyB,
                                            double omega, double zeta, ssConstraintRow *row,
                                            double *cdot)
{
	const double *n = k->n[axis];
	double wn[3], wwn[3], wwsA[3], wwsB[3], t[3];
	ssJ_Cross(k->wA, n, wn);
	ssJ_Cross(k->wA, wn, wwn);
	ssJ_Cross(k->wA, k->sA, t);
	ssJ_Cross(k->wA, t, wwsA);
	ssJ_Cross(k->wB, k->sB, t);
	ssJ_Cross(k->wB, t, wwsB);
	double C = ssJ_Dot(n, k->e);
	double Cd = ssJ_Dot(wn, k->e) + ssJ_Dot(n, k->edot);
	double rel[3] = {wwsB[0] - wwsA[0], wwsB[1] - wwsA[1], wwsB[2] - wwsA[2]};
	double gamma = ssJ_Dot(wwn, k->e) + 2.0 * ssJ_Dot(wn, k->edot) + ssJ_Dot(n, rel);
	double angA[3], angB[3];
	ssJ_Cross(n, k->pBrA, angA);
	ssJ_Cross(k->sB, n, angB);
	row->bodyA = bodyA;
	row->bodyB = bodyB;
	for (int i = 0; i < 3; ++i) {
		row->jacA[i] = -n[i];
		row->jacA[3 + i] = angA[i];
		row->jacB[i] = n[i];
		row->jacB[3 + i] = angB[i];
	}
	row->rhs = -gamma - 2.0 * zeta * omega * Cd - omega * omega * C;
	if (cdot)
		*cdot = Cd;
	return C;
}

/** Rotation row about A's axis `axis`: fills row; returns C (= phi[axis]), sets *cdot. */
static inline double ssJoint_RotationRow(const ssJointKin *k, int axis, int bodyA, int bodyB,
                                         double omega, double zeta, ssConstraintRow *row,
                                         double *cdot)
{
	const double *n = k->n[axis];
	double wn[3];
	ssJ_Cross(k->wA, n, wn);
	double dw[3] = {k->wB[0] - k->wA[0], k->wB[1] - k->wA[1], k->wB[2] - k->wA[2]};
	double C = k->phi[axis];
	double Cd = ssJ_Dot(n, dw);
	double gamma = ssJ_Dot(wn, dw);
	row->bodyA = bodyA;
	row->bodyB = bodyB;
	for (int i = 0; i < 3; ++i) {
		row->jacA[i] = 0.0;
		row->jacA[3 + i] = -n[i];
		row->jacB[i] = 0.0;
		row->jacB[3 + i] = n[i];
	}
	row->rhs = -gamma - 2.0 * zeta * omega * Cd - omega * omega * C;
	if (cdot)
		*cdot = Cd;
	return C;
}

#endif
