/*
 * Rigid-body kinematics and dynamics helpers (PHYSICS.md 1-2). Quaternions are (w, x, y, z)
 * and rotate body-frame vectors into the inertial frame E: x_E = C(q) x_B.
 */
#ifndef SS_RIGIDBODY_H
#define SS_RIGIDBODY_H

/** B to E rotation matrix of a (not necessarily unit) quaternion; normalises first. */
void ssQuat_ToDcm(const double q[4], double dcm[3][3]);
/** B to E rotation matrix of a unit quaternion (no normalisation: the hot path). */
void ssQuat_ToDcmUnit(const double q[4], double dcm[3][3]);
/** Quaternion of 3-2-1 Euler angles (phi roll, theta pitch, psi yaw; rad), B to E. */
void ssQuat_FromEuler(const double euler[3], double q[4]);
/** 3-2-1 Euler angles (phi, theta, psi; rad) of a B to E matrix. */
void ssDcm_ToEuler(const double dcm[3][3], double euler[3]);
/** Quaternion rate q' = 0.5 q (x) (0, w), w body rate in B (rad/s). */
void ssQuat_Rate(const double q[4], const double w[3], double qdot[4]);
/** Inertia tensor (kg m^2, B) from Ix, Iy, Iz, Ixy, Ixz, Iyz with Ixy = +sum m x y. */
void ssInertia_Tensor(const double c[6], double I[3][3]);
/** Inverse of a symmetric 3x3 matrix; returns 0, or -1 when singular. */
int ssMat3_InverseSym(const double A[3][3], double inv[3][3]);
/** Tip-off rate sqrt(q^2 + r^2) (rad/s), eq 29. */
double ssTipoffRate(const double rate[3]);
/** Coning angle atan((Iy/Ix) sqrt(q^2 + r^2) / |p|) (rad), eq 30; pi/2 when p = 0 and the
 *  body tumbles. Iy is the transverse and Ix the axial moment of inertia. */
double ssConingAngle(const double rate[3], double Ix, double Iy);

#endif
