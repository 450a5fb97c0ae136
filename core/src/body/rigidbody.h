/*
 * Rigid-body kinematics and dynamics helpers (PHYSICS.md 1-2). Quaternions are (w, x, y, z)
 * and rotate body-frame vectors into the inertial frame E: x_E = C(q) x_B.
 */
#ifndef SS_RIGIDBODY_H
#define SS_RIGIDBODY_H

#include <math.h>

/** B to E rotation matrix of a (not necessarily unit) quaternion; normalises first. */
void ssQuat_ToDcm(const double q[4], double dcm[3][3]);
/** B to E rotation matrix of a unit quaternion (no normalisation: the hot path). */
static inline void ssQuat_ToDcmUnit(const double q[4], double m[3][3])
{
	double w = q[0], x = q[1], y = q[2], z = q[3];
	m[0][0] = 1 - 2 * (y * y + z * z);
	m[0][1] = 2 * (x * y - w * z);
	m[0][2] = 2 * (x * z + w * y);
	m[1][0] = 2 * (x * y + w * z);
	m[1][1] = 1 - 2 * (x * x + z * z);
	m[1][2] = 2 * (y * z - w * x);
	m[2][0] = 2 * (x * z - w * y);
	m[2][1] = 2 * (y * z + w * x);
	m[2][2] = 1 - 2 * (x * x + y * y);
}
/** Quaternion of 3-2-1 Euler angles (phi roll, theta pitch, psi yaw; rad), B to E. */
void ssQuat_FromEuler(const double euler[3], double q[4]);
/** 3-2-1 Euler angles of a B to E matrix (rad): phi and psi in (-pi, pi], theta in [-pi/2, pi/2]. */
void ssDcm_ToEuler(const double dcm[3][3], double euler[3]);
/** Quaternion rate q' = 0.5 q (x) (0, w), w body rate in B (rad/s). */
static inline void ssQuat_Rate(const double q[4], const double w[3], double d[4])
{
	d[0] = -0.5 * (q[1] * w[0] + q[2] * w[1] + q[3] * w[2]);
	d[1] = 0.5 * (q[0] * w[0] + q[2] * w[2] - q[3] * w[1]);
	d[2] = 0.5 * (q[0] * w[1] + q[3] * w[0] - q[1] * w[2]);
	d[3] = 0.5 * (q[0] * w[2] + q[1] * w[1] - q[2] * w[0]);
}
/** Inertia tensor (kg m^2, B) from Ix, Iy, Iz, Ixy, Ixz, Iyz with Ixy = +sum m x y. */
static inline void ssInertia_Tensor(const double c[6], double I[3][3])
{
	I[0][0] = c[0];
	I[1][1] = c[1];
	I[2][2] = c[2];
	I[0][1] = I[1][0] = -c[3];
	I[0][2] = I[2][0] = -c[4];
	I[1][2] = I[2][1] = -c[5];
}
/** Inverse of a symmetric 3x3 matrix; returns 0, or -1 when singular. */
int ssMat3_InverseSym(const double A[3][3], double inv[3][3]);
/* The tip-off and coning functions are inline: the outcome tracking calls them at every step
 * end, mid-step and search point (a call each cost more than the arithmetic). */
/** Tip-off rate sqrt(q^2 + r^2) (rad/s), eq 29. */
static inline double ssTipoffRate(const double w[3]) { return sqrt(w[1] * w[1] + w[2] * w[2]); }
/** Coning angle atan((Iy/Ix) sqrt(q^2 + r^2) / |p|) (rad), eq 30; pi/2 when p = 0 and the
 *  body tumbles. Iy is the transverse and Ix the axial moment of inertia. Meaningful only
 *  for a spinning body: see ssConingApplicable. */
static inline double ssConingAngle(const double w[3], double Ix, double Iy)
{
	return atan2(Iy * ssTipoffRate(w), Ix * fabs(w[0]));
}
/** 1 when eq 30 applies: the body spins, |p| >= max(minSpinRatio * sqrt(q^2 + r^2),
 *  minSpinRate) (rate in B, rad/s; minSpinRatio 1; minSpinRate rad/s). A body that does not
 *  spin has no coning: eq 30 would give about 90 deg for any tumble. */
static inline int ssConingApplicable(const double w[3], double minSpinRatio, double minSpinRate)
{
	double a = minSpinRatio * ssTipoffRate(w);
	return fabs(w[0]) >= (a >= minSpinRate ? a : minSpinRate); /* fmax's value (minSpinRate is never NaN) */
}
/** The coning angle (rad) when applicable, else NaN. */
static inline double ssConingAngleIfSpinning(const double w[3], double Ix, double Iy, double minSpinRatio,
                                             double minSpinRate)
{
	return ssConingApplicable(w, minSpinRatio, minSpinRate) ? ssConingAngle(w, Ix, Iy) : NAN;
}

#endif
