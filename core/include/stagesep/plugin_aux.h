/*
 * stagesep/plugin_aux.h: helpers for plugin authors, built on stagesep/plugin.h as Lua's
 * lauxlib.h is built on lua.h.
 *
 * Header only (static inline): a plugin that uses it still links nothing of stagesep. It is
 * not part of the ABI: the host never sees these helpers, so they may grow and change
 * between releases without breaking a built plugin.
 *
 * What is here:
 *   - the standard parameter rows of a mechanism between two bodies (body_a, body_b, radius,
 *     azimuth, x_a, x_b), as named-field ssParamDef initialisers;
 *   - create-time helpers: the config check (paramCount), the two bodies, the copy count,
 *     a point on the ring, formatted refusals and warnings;
 *   - indexed names of channels and states ("force_0", "extension_0", ...), one allocation;
 *   - the geometry of two attachment points (positions, velocities, the rate of their
 *     relative extension along body a's x axis) and the two-body force on one line, which
 *     conserves linear and angular momentum;
 *   - joints: the standard rows (joint points, release, Baumgarte drift correction), the
 *     release time (t_release or after another instance), the common state of a joint,
 *     kinematics, acceleration-level constraint rows and the reaction force (ball_joint,
 *     hinge, guide_pin, latch);
 *   - ideal-nozzle relations (engines, plumes);
 *   - for integrators: a finite-vector test and the fixed-step grid that lands on tLimit.
 *
 * Replication (`count: N` in the scenario, up to the descriptor's maxCopies) is the host's:
 * it hands create cfg->copies and one value per copy of every PER_COPY/AZIMUTH parameter.
 *
 * Units SI, frames E and B as in plugin.h.
 */
#ifndef STAGESEP_PLUGIN_AUX_H
#define STAGESEP_PLUGIN_AUX_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stagesep/plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------------------ */
/* Standard parameter rows of a mechanism between two bodies                            */
/* ------------------------------------------------------------------------------------ */
/* Use them inside a parameter table: [P_BODY_A] = SS_AUX_PARAM_BODY_A("Body the springs are
 * fixed to."), ... Each takes the row's one-sentence doc. Copy i of a mechanism sits on a
 * ring at `radius` and `azimuth` about body a's x axis; its points are at the axial stations
 * x_a (body a frame) and x_b (body b frame): ssAux_RingPoint. */

/** body: the one body a force model or motor acts on (required, not dispersible). */
#define SS_AUX_PARAM_BODY(docText)                                                                \
	{.name = "body", .type = SS_PARAM_BODY, .unit = "1",                                          \
	 .flags = SS_PARAM_REQUIRED | SS_PARAM_NO_DISPERSION, .doc = (docText)}
/** body_a: the body the mechanism is fixed to (required, not dispersible). */
#define SS_AUX_PARAM_BODY_A(docText)                                                              \
	{.name = "body_a", .type = SS_PARAM_BODY, .unit = "1",                                        \
	 .flags = SS_PARAM_REQUIRED | SS_PARAM_NO_DISPERSION, .doc = (docText)}
/** body_b: the body it acts on (required, not dispersible). */
#define SS_AUX_PARAM_BODY_B(docText)                                                              \
	{.name = "body_b", .type = SS_PARAM_BODY, .unit = "1",                                        \
	 .flags = SS_PARAM_REQUIRED | SS_PARAM_NO_DISPERSION, .doc = (docText)}
/** radius: distance of each copy from body a's x axis, m, >= 0, default 0. */
#define SS_AUX_PARAM_RADIUS(docText)                                                              \
	{.name = "radius", .type = SS_PARAM_REAL, .unit = "m", .minValue = 0, .maxValue = HUGE_VAL,   \
	 .flags = SS_PARAM_PER_COPY, .doc = (docText)}
/** azimuth: of each copy about body x, from body y towards body z, rad; a scalar is the first
 *  copy's, the others follow at 2 pi / count (SS_PARAM_AZIMUTH). */
#define SS_AUX_PARAM_AZIMUTH(docText)                                                             \
	{.name = "azimuth", .type = SS_PARAM_REAL, .unit = "rad", .minValue = -HUGE_VAL,             \
	 .maxValue = HUGE_VAL, .flags = SS_PARAM_AZIMUTH, .doc = (docText)}
/** x_a: axial station of each copy on body a, body a frame (from its CG), m, default 0. */
#define SS_AUX_PARAM_X_A(docText)                                                                 \
	{.name = "x_a", .type = SS_PARAM_REAL, .unit = "m", .minValue = -HUGE_VAL, .maxValue = HUGE_VAL, \
	 .flags = SS_PARAM_PER_COPY, .doc = (docText)}
/** x_b: axial station of each copy on body b, body b frame (from its CG), m, default 0. */
#define SS_AUX_PARAM_X_B(docText)                                                                 \
	{.name = "x_b", .type = SS_PARAM_REAL, .unit = "m", .minValue = -HUGE_VAL, .maxValue = HUGE_VAL, \
	 .flags = SS_PARAM_PER_COPY, .doc = (docText)}

/* ------------------------------------------------------------------------------------ */
/* create-time helpers                                                                  */
/* ------------------------------------------------------------------------------------ */

/** Writes a refusal into err (printf format) and returns NULL, for `return ssAux_Refuse(...)`
 *  in create. */
__attribute__((format(printf, 3, 4))) static inline void *ssAux_Refuse(char *err, size_t errSize, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	if (err && errSize) vsnprintf(err, errSize, fmt, ap);
	va_end(ap);
	return NULL;
}

/** Logs a warning through the host (printf format): a value that is allowed but makes the run
 *  hopeless or suspect. `stagesep validate` shows it at the plugin's place in the scenario. */
__attribute__((format(printf, 3, 4))) static inline void ssAux_Warn(const ssHost *host, const ssInstanceConfig *cfg,
                                                                 const char *fmt, ...)
{
	if (!host || !host->log) return;
	char msg[512];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	host->log(host->context, SS_LOG_WARN, cfg ? cfg->instanceName : NULL, msg);
}

/** Checks that cfg is a config of this plugin: paramCount parameters. Returns 0, or -1 with
 *  the reason in err (a host or harness that passes another table is refused, never silently
 *  given defaults). */
static inline int ssAux_CheckConfig(const ssInstanceConfig *cfg, int paramCount, char *err, size_t errSize)
{
	if (!cfg) {
		ssAux_Refuse(err, errSize, "no configuration given");
		return -1;
	}
	if (cfg->paramCount != paramCount) {
		ssAux_Refuse(err, errSize, "the configuration has %d parameters, this plugin declares %d", cfg->paramCount,
		             paramCount);
		return -1;
	}
	return 0;
}

/** Number of copies (1 unless the scenario sets count). */
static inline int ssAux_Copies(const ssInstanceConfig *cfg) { return cfg->copies > 0 ? cfg->copies : 1; }

/** The two bodies named by BODY parameters pa and pb: sets *a and *b; -1 with the reason in err
 *  when an index is out of range or both are the same body. */
static inline int ssAux_TwoBodies(const ssInstanceConfig *cfg, int pa, int pb, int *a, int *b, char *err,
                                  size_t errSize)
{
	*a = (int)cfg->real[pa][0];
	*b = (int)cfg->real[pb][0];
	if (*a < 0 || *b < 0 || *a >= cfg->bodyCount || *b >= cfg->bodyCount) {
		ssAux_Refuse(err, errSize, "body_a/body_b: body index out of range");
		return -1;
	}
	if (*a == *b) {
		ssAux_Refuse(err, errSize, "body_a and body_b must be two different bodies (both are '%s')",
		             cfg->bodyNames ? cfg->bodyNames[*a] : "?");
		return -1;
	}
	return 0;
}

/** The body named by BODY parameter p: sets *body; -1 with the reason in err when the index
 *  is out of range. */
static inline int ssAux_OneBody(const ssInstanceConfig *cfg, int p, int *body, char *err, size_t errSize)
{
	*body = (int)cfg->real[p][0];
	if (*body < 0 || *body >= cfg->bodyCount) {
		ssAux_Refuse(err, errSize, "body: index out of range");
		return -1;
	}
	return 0;
}

/** Point at axial station x on a ring of the given radius (m) at azimuth az (rad) about body
 *  x, from body y towards body z: r = (x, radius cos az, radius sin az), body frame, m. */
static inline void ssAux_RingPoint(double x, double radius, double az, double r[3])
{
	r[0] = x;
	r[1] = radius * cos(az);
	r[2] = radius * sin(az);
}

/* ------------------------------------------------------------------------------------ */
/* Indexed names of channels and states                                                 */
/* ------------------------------------------------------------------------------------ */

/**
 * The names prefix_i of `copies` copies, per copy in the order of prefixes: with prefixes
 * {"force", "extension"} and 2 copies, force_0, extension_0, force_1, extension_1. One
 * allocation (the pointers and the strings): release it with free(). NULL when out of memory.
 * For ssInstanceInfo.channelNames and stateNames.
 */
static inline const char **ssAux_IndexedNames(int copies, const char *const *prefixes, int prefixCount)
{
	size_t count = (size_t)(copies > 0 ? copies : 0) * (size_t)(prefixCount > 0 ? prefixCount : 0);
	size_t bytes = (count ? count : 1) * sizeof(char *);
	for (int i = 0; i < copies; ++i)
		for (int k = 0; k < prefixCount; ++k) bytes += strlen(prefixes[k]) + 24;
	const char **names = (const char **)malloc(bytes);
	if (!names) return NULL;
	char *text = (char *)(names + (count ? count : 1)), *end = (char *)names + bytes;
	size_t n = 0;
	for (int i = 0; i < copies; ++i)
		for (int k = 0; k < prefixCount; ++k) {
			int len = snprintf(text, (size_t)(end - text), "%s_%d", prefixes[k], i);
			names[n++] = text;
			text += len + 1;
		}
	return names;
}

/**
 * The units of the names of ssAux_IndexedNames: units[k] repeated for every copy. One
 * allocation of pointers to the given strings (which must outlive it: string literals);
 * release it with free(). NULL when out of memory.
 */
static inline const char **ssAux_RepeatedUnits(int copies, const char *const *units, int unitCount)
{
	size_t count = (size_t)(copies > 0 ? copies : 0) * (size_t)(unitCount > 0 ? unitCount : 0);
	const char **out = (const char **)malloc((count ? count : 1) * sizeof(char *));
	if (!out) return NULL;
	for (int i = 0; i < copies; ++i)
		for (int k = 0; k < unitCount; ++k) out[(size_t)i * (size_t)unitCount + (size_t)k] = units[k];
	return out;
}

/* ------------------------------------------------------------------------------------ */
/* Two attachment points and the force between them                                     */
/* ------------------------------------------------------------------------------------ */

static inline double ssAux_Dot(const double a[3], const double b[3])
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/** Body a's x axis in E and its time derivative omega_a x e (E, 1/s). */
typedef struct ssAuxAxis {
	double e[3];
	double de[3];
} ssAuxAxis;

static inline void ssAux_BodyXAxis(const ssBodyState *ba, ssAuxAxis *ax)
{
	ax->e[0] = ba->dcm[0][0];
	ax->e[1] = ba->dcm[1][0];
	ax->e[2] = ba->dcm[2][0];
	double wE[3];
	ssBody_ToInertial(ba, ba->rate, wE);
	const double *e = ax->e;
	ax->de[0] = wE[1] * e[2] - wE[2] * e[1];
	ax->de[1] = wE[2] * e[0] - wE[0] * e[2];
	ax->de[2] = wE[0] * e[1] - wE[1] * e[0];
}

/** Two attachment points, rA on body a and rB on body b (each in its own body frame, m). */
typedef struct ssAuxPair {
	double PA[3], PB[3]; /**< their positions in E, m */
	double dP[3];        /**< PB - PA, m (E) */
	double VA[3], VB[3]; /**< their velocities in E, m/s (ssAux_PairVelocities) */
	double dV[3];        /**< VB - VA, m/s (E) */
} ssAuxPair;

/** Positions of the pair (PA, PB, dP). */
static inline void ssAux_PairPoints(const ssBodyState *ba, const ssBodyState *bb, const double rA[3],
                                    const double rB[3], ssAuxPair *p)
{
	ssBody_PointPosition(ba, rA, p->PA);
	ssBody_PointPosition(bb, rB, p->PB);
	for (int k = 0; k < 3; ++k) p->dP[k] = p->PB[k] - p->PA[k];
}

/** Velocities of the pair (VA, VB, dV). */
static inline void ssAux_PairVelocities(const ssBodyState *ba, const ssBodyState *bb, const double rA[3],
                                        const double rB[3], ssAuxPair *p)
{
	ssBody_PointVelocity(ba, rA, p->VA);
	ssBody_PointVelocity(bb, rB, p->VB);
	for (int k = 0; k < 3; ++k) p->dV[k] = p->VB[k] - p->VA[k];
}

/**
 * Rate of the relative extension of the pair along body a's x axis: d/dt ((PB - PA) . e_a)
 *   = (VB - VA) . e_a + (PB - PA) . (omega_a x e_a)      (exact; m/s).
 * Integrated as a state from 0, it gives the extension since t = 0 without the plugin having
 * to know the initial geometry. Needs ssAux_PairPoints and ssAux_PairVelocities.
 */
static inline double ssAux_ExtensionRate(const ssAuxPair *p, const ssAuxAxis *ax)
{
	return ssAux_Dot(p->dV, ax->e) + ssAux_Dot(p->dP, ax->de);
}

/**
 * Adds a push of F (N) along the unit direction u (E) between the pair: -F u on body a at its
 * point rA, +F u on body b at the point of u's line through PA level with PB
 * (PA + ((PB - PA) . u) u), which is b's attachment point while the two are aligned. Both
 * forces lie on one line, so the pair is moment-free about any point: the total linear and
 * angular momentum of the two bodies are conserved, as internal forces must. F > 0 pushes
 * the bodies apart along u. Needs ssAux_PairPoints.
 */
static inline void ssAux_AddPairForce(const ssEvalContext *ctx, int a, int b, const double rA[3],
                                      const ssAuxPair *p, const double u[3], double F)
{
	const ssBodyState *ba = ssEval_Body(ctx, a), *bb = ssEval_Body(ctx, b);
	double fE[3] = {F * u[0], F * u[1], F * u[2]};
	double mfE[3] = {-fE[0], -fE[1], -fE[2]};
	ssWrench_AddInertialForceAtPoint(&ctx->wrenches[a], ba, mfE, rA);
	double along = ssAux_Dot(p->dP, u), qE[3], qB[3];
	for (int k = 0; k < 3; ++k) qE[k] = p->PA[k] + along * u[k] - bb->position[k];
	ssBody_ToBody(bb, qE, qB);
	ssWrench_AddInertialForceAtPoint(&ctx->wrenches[b], bb, fE, qB);
}

/* ------------------------------------------------------------------------------------ */
/* Joints: kinematics and acceleration-level constraint rows                            */
/* ------------------------------------------------------------------------------------ */

/*
 * Kinematics and acceleration-level constraint rows of a joint between two rigid bodies
 * (the guide_pin and latch plugins; checked by the project's tests/constraints).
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
 * Row emitted (ssConstraintRow): jac . acc = rhs with rhs = -gamma - 2 zeta w Cdot - w^2 C
 * (Baumgarte: the violation obeys C'' + 2 zeta w C' + w^2 C = 0 up to integration error).
 */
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

/* ------------------------------------------------------------------------------------ */
/* Joints: the standard rows, the release time, the common state                        */
/* ------------------------------------------------------------------------------------ */

/** point_a / point_b: the joint point on body a / b, m, that body's frame from its CG,
 *  default the CG ([0, 0, 0]). */
#define SS_AUX_PARAM_POINT_A(docText)                                                             \
	{.name = "point_a", .type = SS_PARAM_VECTOR3, .unit = "m", .minValue = -HUGE_VAL, .maxValue = HUGE_VAL, \
	 .doc = (docText)}
#define SS_AUX_PARAM_POINT_B(docText)                                                             \
	{.name = "point_b", .type = SS_PARAM_VECTOR3, .unit = "m", .minValue = -HUGE_VAL, .maxValue = HUGE_VAL, \
	 .doc = (docText)}
/** t_release: the release time, s (ssAux_ReleaseTime refuses 0). defaultDocText: what
 *  omitting it means ("none: give this or 'after'"), or NULL. */
#define SS_AUX_PARAM_T_RELEASE(docText, defaultDocText)                                           \
	{.name = "t_release", .type = SS_PARAM_REAL, .unit = "s", .minValue = 0, .maxValue = HUGE_VAL,   \
	 .doc = (docText), .defaultDoc = (defaultDocText)}
/** after: release when the named instance's forcing is over (its last breakpoint); that
 *  instance is listed before this one. */
#define SS_AUX_PARAM_AFTER(docText, defaultDocText)                                               \
	{.name = "after", .type = SS_PARAM_STRING, .unit = "1", .flags = SS_PARAM_NO_DISPERSION,        \
	 .doc = (docText), .defaultDoc = (defaultDocText)}
/** after_delay: with after, the release comes this long after the last breakpoint, s. */
#define SS_AUX_PARAM_AFTER_DELAY                                                                  \
	{.name = "after_delay", .type = SS_PARAM_REAL, .unit = "s", .minValue = 0, .maxValue = HUGE_VAL, \
	 .doc = "With 'after': the release comes this long after that instance's last breakpoint, s."}
/** frequency, damping: Baumgarte drift correction of the rows (ssJoint_TranslationRow). */
#define SS_AUX_PARAM_BAUMGARTE_FREQUENCY                                                          \
	{.name = "frequency", .type = SS_PARAM_REAL, .unit = "rad/s", .defaultValue = 50.0, .minValue = 0, \
	 .maxValue = 1e4, .flags = SS_PARAM_NO_DISPERSION,                                             \
	 .doc = "Baumgarte natural frequency of the drift correction, rad/s (0: none)."}
#define SS_AUX_PARAM_BAUMGARTE_DAMPING                                                            \
	{.name = "damping", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 1.0, .minValue = 0,     \
	 .maxValue = 100, .flags = SS_PARAM_NO_DISPERSION,                                             \
	 .doc = "Baumgarte damping ratio of the drift correction, dimensionless."}

/**
 * The release time of a joint from (t_release, after, after_delay): haveTime when the
 * scenario gave t_release; after the instance name of `after` (NULL or "" when not given).
 * With after, the release is the last of that instance's breakpoints (its forcing is over:
 * the last bolt fired) plus afterDelay. Neither given: *tRel = HUGE_VAL (never) when
 * `optional`, else a refusal; both given: a refusal. Returns 0, or -1 with the reason in err.
 */
static inline int ssAux_ReleaseTime(const ssHost *host, int haveTime, double tRelease, const char *after,
                                    double afterDelay, int optional, double *tRel, char *err, size_t errSize)
{
	int haveAfter = after && *after;
	if (haveAfter && haveTime) {
		ssAux_Refuse(err, errSize, "give %s of t_release (a time) and after (an instance name)",
		             optional ? "at most one" : "exactly one");
		return -1;
	}
	if (!haveAfter && !haveTime) {
		if (!optional) {
			ssAux_Refuse(err, errSize, "give exactly one of t_release (a time) and after (an instance name)");
			return -1;
		}
		*tRel = HUGE_VAL;
		return 0;
	}
	double t = tRelease;
	if (haveAfter) {
		double stackTimes[256], *times = stackTimes;
		int n = host && SS_HOST_HAS(host, instanceBreakpoints) ? host->instanceBreakpoints(host->context, after, times, 256)
		                                                        : -1;
		if (n < 0) {
			ssAux_Refuse(err, errSize, "after: no instance '%s' listed before this one", after);
			return -1;
		}
		if (n == 0) {
			ssAux_Refuse(err, errSize, "after: instance '%s' declares no breakpoints, so its end is unknown", after);
			return -1;
		}
		if (n > 256) { /* the total count: ask again with room for all of them */
			times = (double *)malloc((size_t)n * sizeof *times);
			if (!times) {
				ssAux_Refuse(err, errSize, "out of memory");
				return -1;
			}
			int again = host->instanceBreakpoints(host->context, after, times, n);
			n = again < n ? again : n;
		}
		t = times[0];
		for (int i = 1; i < n; ++i) t = fmax(t, times[i]);
		t += afterDelay;
		if (times != stackTimes) free(times);
	}
	if (!(t > 0.0) || !isfinite(t)) {
		ssAux_Refuse(err, errSize, "release time %g s: must be finite and > 0", t);
		return -1;
	}
	*tRel = t;
	return 0;
}

/** What every joint plugin keeps: its two bodies and joint points, the drift correction and
 *  whether (and when) it released. */
typedef struct ssJointBase {
	int a, b;            /**< body indices */
	double dA[3], dB[3]; /**< joint points in each body's own frame, m, from its CG */
	double omega, zeta;  /**< Baumgarte frequency (rad/s) and damping ratio */
	int released;
	double tReleased;    /**< s, -1 while held */
} ssJointBase;

/** Fills j from the parameters of the standard rows (indices of BODY_A, BODY_B, POINT_A,
 *  POINT_B, BAUMGARTE_FREQUENCY, BAUMGARTE_DAMPING in the plugin's table); held, not
 *  released. Returns 0, or -1 with the reason in err (two bodies that are not two). */
static inline int ssJoint_FromConfig(const ssInstanceConfig *cfg, int pBodyA, int pBodyB, int pPointA, int pPointB,
                                     int pFrequency, int pDamping, ssJointBase *j, char *err, size_t errSize)
{
	if (ssAux_TwoBodies(cfg, pBodyA, pBodyB, &j->a, &j->b, err, errSize)) return -1;
	for (int k = 0; k < 3; ++k) {
		j->dA[k] = cfg->real[pPointA][k];
		j->dB[k] = cfg->real[pPointB][k];
	}
	j->omega = cfg->real[pFrequency][0];
	j->zeta = cfg->real[pDamping][0];
	j->released = 0;
	j->tReleased = -1.0;
	return 0;
}

/** Marks the joint released at t (the first time only): for onEvent. */
static inline void ssJoint_Release(ssJointBase *j, double t)
{
	if (!j->released) {
		j->released = 1;
		j->tReleased = t;
	}
}

/** The joint kinematics of j in the evaluation ctx. */
static inline void ssJoint_Of(const ssEvalContext *ctx, const ssJointBase *j, ssJointKin *k)
{
	ssJoint_Kinematics(ssEval_Body(ctx, j->a), ssEval_Body(ctx, j->b), j->dA, j->dB, k);
}

/**
 * The evaluate of a joint that integrates the axial travel of body b's joint point along
 * body a's x axis since t = 0 (guide_pin, latch): writes the exact rate of state `state`
 * (ssJoint_AxialRate) and, when recording, five channels from `channel` on: the travel (m),
 * the lateral and angular errors (m, rad; ssJoint_Errors), 1 while held / 0 once released,
 * and the release time (s, -1 while held).
 */
static inline void ssJoint_TravelEvaluate(const ssEvalContext *ctx, const ssJointBase *j, int state, int channel)
{
	ssJointKin k;
	ssJoint_Of(ctx, j, &k);
	ctx->stateRates[state] = ssJoint_AxialRate(&k);
	if (ctx->channels) {
		double *ch = ctx->channels + channel;
		ch[0] = ctx->states[state];
		ssJoint_Errors(&k, &ch[1], &ch[2]);
		ch[3] = j->released ? 0.0 : 1.0;
		ch[4] = j->tReleased;
	}
}

/** The reaction force on body b at its joint point from the multipliers of three translation
 *  rows along body a's axes (rows 0..2, ssJoint_TranslationRow): sum_k lambda_k n_k, written
 *  in body a's axes into fA (N); returns its magnitude, N. */
static inline double ssJoint_Reaction(const ssBodyState *A, const double *lambda, double fA[3])
{
	double fE[3] = {0, 0, 0};
	for (int axis = 0; axis < 3; ++axis)
		for (int i = 0; i < 3; ++i) fE[i] += lambda[axis] * A->dcm[i][axis]; /* n_k = C_A e_k */
	ssBody_ToBody(A, fE, fA);
	return sqrt(fE[0] * fE[0] + fE[1] * fE[1] + fE[2] * fE[2]);
}

/* ------------------------------------------------------------------------------------ */
/* Ideal nozzle relations                                                               */
/* ------------------------------------------------------------------------------------ */

/*
 * Nozzle relations of an ideal rocket nozzle (Roshanian & Talebi 2008, eqs 14 and 18: the
 * isentropic area and pressure ratios, choked mass flow), shared by the `engine` and `plume`
 * plugins. The plume gets the engine's raw parameters through ssHost.lookupReal and runs them
 * through the very same ssNozzle_Complete() as the engine, so both see identical derived
 * values (exit pressure, throat area, mass flow) from one scenario entry.
 *
 * All SI: Pa, m^2, K, J/(kg K), kg/s, N, s.
 */
/** One engine's nozzle data (per nozzle unless noted) and the build-up law. */
typedef struct ssNozzle {
	/* given (0 for the "derive me" members, see ssNozzle_Complete) */
	double k;     /**< ratio of specific heats, 1 */
	double mach;  /**< exit Mach number Ma, 1 */
	double pk;    /**< chamber pressure, Pa */
	double pa;    /**< exit pressure, Pa */
	double sa;    /**< exit area of one nozzle, m^2 */
	double st;    /**< throat area S* of one nozzle, m^2 */
	double tk;    /**< chamber temperature, K */
	double rgas;  /**< specific gas constant, J/(kg K) */
	int n;        /**< number of nozzles */
	double ignition; /**< s, ignition time */
	double ramp;     /**< s, linear build-up duration (0: full level at ignition) */
	double burn;     /**< s, burn duration after ignition (level 0 afterwards) */
	/* derived */
	double kO;     /**< sqrt(k) (2/(k+1))^((k+1)/(2(k-1))), 1 */
	double fstar;  /**< critical pressure ratio (2/(k+1))^(k/(k-1)), 1 */
	double te;     /**< exit temperature, K */
	double ue;     /**< exit velocity, m/s */
	double mdot;   /**< mass flow of all nozzles at full level, kg/s */
	double thrust; /**< vacuum thrust of all nozzles at full level, N (exit momentum + pressure) */
} ssNozzle;

/** S* over Sa of eq 18 (isentropic area ratio, throat over exit). */
static inline double ssNozzle_ThroatOverExit(double k, double ma)
{
	double e = (k + 1.0) / (2.0 * (k - 1.0));
	return ma * pow((k + 1.0) / 2.0, e) / pow(1.0 + 0.5 * (k - 1.0) * ma * ma, e);
}

/** Pk/Pa of eq 18 (isentropic stagnation over static pressure). */
static inline double ssNozzle_ChamberOverExit(double k, double ma)
{
	return pow(1.0 + 0.5 * (k - 1.0) * ma * ma, k / (k - 1.0));
}

/** Mass-flow function kO = sqrt(k) (2/(k+1))^((k+1)/(2(k-1))): choked mdot = kO P S / sqrt(R T). */
static inline double ssNozzle_FlowFunction(double k)
{
	return sqrt(k) * pow(2.0 / (k + 1.0), (k + 1.0) / (2.0 * (k - 1.0)));
}

/** Relative mismatch |a - b| / max(|a|, |b|). */
static inline double ssNozzle_RelDiff(double a, double b)
{
	double m = fmax(fabs(a), fabs(b));
	return m > 0.0 ? fabs(a - b) / m : 0.0;
}

/**
 * Completes the nozzle data from what was given. k, mach, tk, rgas, n are required; of
 * (pk, pa) and of (sa, st) at least one of each pair must be > 0, the other may be 0 and is
 * then derived from eq 18. When both are given they must agree with eq 18 to 1e-3
 * (relative), else the data is refused. Returns 0 or -1 with a reason in err.
 */
static inline int ssNozzle_Complete(ssNozzle *z, char *err, size_t errSize)
{
	const double tol = 1e-3;
	if (!(z->k > 1.0)) {
		snprintf(err, errSize, "k = %g: the ratio of specific heats must be > 1", z->k);
		return -1;
	}
	if (!(z->mach > 1.0)) {
		snprintf(err, errSize, "exit_mach = %g: a supersonic exit (> 1) is required", z->mach);
		return -1;
	}
	if (!(z->tk > 0.0) || !(z->rgas > 0.0) || z->n < 1) {
		snprintf(err, errSize, "chamber_temperature, gas_constant must be > 0 and nozzles >= 1");
		return -1;
	}
	double pr = ssNozzle_ChamberOverExit(z->k, z->mach);
	double ar = ssNozzle_ThroatOverExit(z->k, z->mach);
	if (z->pk > 0.0 && z->pa > 0.0) {
		if (ssNozzle_RelDiff(z->pk / z->pa, pr) > tol) {
			snprintf(err, errSize,
			         "chamber_pressure/exit_pressure = %g but eq 18 gives %g for k = %g, Ma = %g: "
			         "give only one of the two",
			         z->pk / z->pa, pr, z->k, z->mach);
			return -1;
		}
	} else if (z->pk > 0.0) {
		z->pa = z->pk / pr;
	} else if (z->pa > 0.0) {
		z->pk = z->pa * pr;
	} else {
		snprintf(err, errSize, "give chamber_pressure or exit_pressure (> 0)");
		return -1;
	}
	if (z->sa > 0.0 && z->st > 0.0) {
		if (ssNozzle_RelDiff(z->st / z->sa, ar) > tol) {
			snprintf(err, errSize,
			         "throat_area/exit_area = %g but eq 18 gives %g for k = %g, Ma = %g: "
			         "give only one of the two",
			         z->st / z->sa, ar, z->k, z->mach);
			return -1;
		}
	} else if (z->sa > 0.0) {
		z->st = z->sa * ar;
	} else if (z->st > 0.0) {
		z->sa = z->st / ar;
	} else {
		snprintf(err, errSize, "give exit_area or throat_area (> 0)");
		return -1;
	}
	z->kO = ssNozzle_FlowFunction(z->k);
	z->fstar = pow(2.0 / (z->k + 1.0), z->k / (z->k - 1.0));
	z->te = z->tk / (1.0 + 0.5 * (z->k - 1.0) * z->mach * z->mach);
	z->ue = z->mach * sqrt(z->k * z->rgas * z->te);
	z->mdot = z->n * z->kO * z->pk * z->st / sqrt(z->rgas * z->tk);
	/* exit momentum + pressure thrust = Pa Sa (k Ma^2 + 1) = mdot ue + Pa Sa */
	z->thrust = z->n * z->pa * z->sa * (z->k * z->mach * z->mach + 1.0);
	return 0;
}

/** Level (0..1) of the linear build-up law at time t, s: 0 before ignition and after the
 *  burn, t/ramp during the ramp, 1 afterwards. */
static inline double ssNozzle_RampLevel(const ssNozzle *z, double t)
{
	double tau = t - z->ignition;
	if (tau < 0.0 || tau >= z->burn)
		return 0.0;
	if (z->ramp > 0.0 && tau < z->ramp)
		return tau / z->ramp;
	return 1.0;
}

/** Integral of ssNozzle_RampLevel from -inf to t, s (exact). */
static inline double ssNozzle_RampLevelIntegral(const ssNozzle *z, double t)
{
	double tau = fmin(t - z->ignition, z->burn);
	if (tau <= 0.0)
		return 0.0;
	if (z->ramp > 0.0) {
		if (tau < z->ramp)
			return 0.5 * tau * tau / z->ramp;
		return 0.5 * z->ramp + (tau - z->ramp);
	}
	return tau;
}

/* ------------------------------------------------------------------------------------ */
/* Integrators                                                                          */
/* ------------------------------------------------------------------------------------ */

/** 1 when all n values are finite. */
static inline int ssAux_AllFinite(const double *v, int n)
{
	for (int i = 0; i < n; ++i)
		if (!isfinite(v[i])) return 0;
	return 1;
}

/**
 * A fixed-step grid (rk4, dopri5's fixed_step): a run of full steps starts at tBase and the
 * k-th full step ends at tBase + k step, so the step times do not accumulate round-off. The
 * step that reaches tLimit, or falls short of it by a sliver (1e-9 of a step: round-off of
 * tBase + k step, not a real remaining interval), lands on tLimit exactly and starts a new
 * run there.
 */
typedef struct ssAuxStepGrid {
	double step;  /**< s */
	double tBase; /**< s, start of the current run of full steps */
	long k;       /**< full steps taken in it */
} ssAuxStepGrid;

/** A new run of full steps from t (start, or a state the host changed). */
static inline void ssAuxGrid_Restart(ssAuxStepGrid *g, double t)
{
	g->tBase = t;
	g->k = 0;
}

/** The end of the next step towards tLimit; *onGrid 0 when it is tLimit itself. */
static inline double ssAuxGrid_Next(const ssAuxStepGrid *g, double tLimit, int *onGrid)
{
	double tb = g->tBase + (double)(g->k + 1) * g->step;
	*onGrid = 1;
	if (tb >= tLimit - 1e-9 * g->step) {
		tb = tLimit;
		*onGrid = 0;
	}
	return tb;
}

/** Records the accepted step that ended at tb (from ssAuxGrid_Next). */
static inline void ssAuxGrid_Accept(ssAuxStepGrid *g, double tb, int onGrid)
{
	if (onGrid) {
		g->k++;
	} else {
		ssAuxGrid_Restart(g, tb);
	}
}

#ifdef __cplusplus
}
#endif
#endif /* STAGESEP_PLUGIN_AUX_H */
