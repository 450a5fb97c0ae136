/*
 * Constraint forces by Lagrange multipliers (guide pins, latches; PHYSICS.md 3). The
 * simulation computes each body's unconstrained accelerations, collects the active rows of
 * every plugin (ssModelVTable.constraints), and calls ssConstraints_Solve, which solves
 *   (J W J^T) lambda = rhs - J a_free,   W = diag(1/m, I_E^-1) per body
 * and adds W J^T lambda to the accelerations.
 */
#ifndef SS_CONSTRAINTS_H
#define SS_CONSTRAINTS_H

#include "stagesep/plugin.h"

/**
 * bodies: kinematics (mass, inertia in B, dcm). accLinear[b]: CG acceleration in E, m/s^2;
 * accAngular[b]: angular acceleration in E, rad/s^2 — both in/out. lambda (may be NULL):
 * rowCount multipliers out (N or N m). Returns 0, or -1 when the system is singular.
 */
int ssConstraints_Solve(int bodyCount, const ssBodyState *bodies, const ssConstraintRow *rows,
                        int rowCount, double (*accLinear)[3], double (*accAngular)[3],
                        double *lambda);

#endif
