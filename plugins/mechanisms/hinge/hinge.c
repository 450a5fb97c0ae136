/*
 * hinge: a revolute joint between two bodies (a fairing half on its hinge line, docs/
 * constraints.md): body_b's hinge point stays on body_a's, and the hinge axis, fixed in both
 * bodies, stays common; body_b turns freely about it until the joint releases, then the
 * bodies fly free. Five acceleration-level constraint rows on the core's Lagrange-multiplier
 * solver, with Baumgarte stabilisation:
 *   - three translation rows, C_k = n_k . (pB - pA) along body_a's axes (stagesep/plugin_aux.h, as the
 *     latch): the hinge points coincide (they must at t = 0);
 *   - two rotation rows, C_i = (C_A u_i) . (C_B a_B), i = 1, 2, u_1, u_2 unit vectors of
 *     body_a normal to its axis a_A: body_b's axis a_B stays along body_a's. With
 *     n_i = C_A u_i, m = C_B a_B (E):
 *       Cdot_i  = (n_i x m) . (wA - wB)
 *       Cddot_i = (n_i x m) . (alphaA - alphaB) + gamma_i,
 *       gamma_i = ((wA x n_i) x m + n_i x (wB x m)) . (wA - wB)
 *     so the row is jacA = (0, n_i x m), jacB = (0, m x n_i), rhs = -gamma - 2 zeta w Cdot - w^2 C.
 * The hinge angle theta (rotation of body_b relative to body_a about the axis since t = 0,
 * right-handed about a_A) is a state of this instance integrated from its exact rate
 * theta' = (C_A a_A) . (wB - wA), so it needs no reference direction and no initial
 * relative attitude.
 *
 * Release (whichever comes first): theta reaching angle_limit (an event g = (limit - theta)
 * sign(limit), located by the core), a time t_release, or after another instance's forcing
 * (ssAux_ReleaseTime). From then on no rows: the bodies are free.
 *
 * Reaction channels: the constraint force on body_b at its hinge point, jacB^T lambda of the
 * translation rows, sum_k lambda_k n_k (E), reported in body_a's axes, and the magnitude of
 * the constraint moment of the rotation rows on body_b. The core hands the multipliers to
 * constraintForces, which writes these channels when it is called at an output sample.
 */
#include <math.h>
#include <stdlib.h>

#include "stagesep/plugin_aux.h"

enum {
	P_BODY_A,
	P_BODY_B,
	P_POINT_A,
	P_POINT_B,
	P_AXIS_A,
	P_AXIS_B,
	P_ANGLE_LIMIT,
	P_T_RELEASE,
	P_AFTER,
	P_AFTER_DELAY,
	P_FREQUENCY,
	P_DAMPING,
	P_COUNT
};

static const ssParamDef kParams[P_COUNT] = {
	[P_BODY_A] = SS_AUX_PARAM_BODY_A("Body carrying the hinge (the payload adapter, the core); the axis is fixed in it."),
	[P_BODY_B] = SS_AUX_PARAM_BODY_B("Body turning about the hinge (the fairing half)."),
	[P_POINT_A] = SS_AUX_PARAM_POINT_A("Hinge point on body_a, m, body_a frame from its CG."),
	[P_POINT_B] = SS_AUX_PARAM_POINT_B("Hinge point on body_b, m, body_b frame from its CG; at t = 0 at the same place as point_a."),
	[P_AXIS_A] = {
		.name = "axis", .type = SS_PARAM_VECTOR3, .unit = "1", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED | SS_PARAM_NO_DISPERSION,
		.doc = "Hinge axis in body_a's frame (normalised); theta is right-handed about it.",
	},
	[P_AXIS_B] = {
		.name = "axis_b", .type = SS_PARAM_VECTOR3, .unit = "1", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "The same axis in body_b's frame (default: axis, right when body_b starts parallel to body_a).",
	},
	[P_ANGLE_LIMIT] = {
		.name = "angle_limit", .type = SS_PARAM_REAL, .unit = "rad", .defaultValue = 0, .minValue = -2 * 3.14159265358979323846, .maxValue = 2 * 3.14159265358979323846,
		.flags = 0,
		.doc = "Release when the hinge angle reaches this value, rad (nonzero; its sign the direction).",
	},
	[P_T_RELEASE] = SS_AUX_PARAM_T_RELEASE("Release at this time, s, if the angle limit has not released it before.", NULL),
	[P_AFTER] = SS_AUX_PARAM_AFTER("Release when this instance's forcing is over (its last breakpoint), listed before the hinge.",
	                               NULL),
	[P_AFTER_DELAY] = SS_AUX_PARAM_AFTER_DELAY,
	[P_FREQUENCY] = SS_AUX_PARAM_BAUMGARTE_FREQUENCY,
	[P_DAMPING] = SS_AUX_PARAM_BAUMGARTE_DAMPING,
};

enum { CH_ANGLE, CH_RATE, CH_FX, CH_FY, CH_FZ, CH_F, CH_MOMENT, CH_GAP, CH_AXIS_ERR, CH_ATTACHED, CH_RELEASE, CH_COUNT };
static const char *const kChanNames[CH_COUNT] = {"angle",        "angle_rate", "reaction_x", "reaction_y",
                                                 "reaction_z",   "reaction",   "reaction_moment", "gap",
                                                 "axis_error",   "attached",   "release_time"};
static const char *const kChanUnits[CH_COUNT] = {"rad", "rad/s", "N", "N", "N", "N", "N m", "m", "rad", "1", "s"};
static const char *const kStateNames[1] = {"angle"};

typedef struct Hinge {
	ssJointBase j;
	double axisA[3], axisB[3], u[2][3];
	double limit;
	int haveLimit;
	double tRel;
} Hinge;

static int unitVector(const double *in, double out[3])
{
	double n = sqrt(in[0] * in[0] + in[1] * in[1] + in[2] * in[2]);
	if (!(n > 0) || !isfinite(n)) return -1;
	for (int k = 0; k < 3; ++k) out[k] = in[k] / n;
	return 0;
}

static void hinge_destroy(void *instance)
{
	free(instance);
}

static void *hinge_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info, char *err,
                          size_t errSize)
{
	ssJointBase base;
	if (ssAux_CheckConfig(cfg, P_COUNT, err, errSize) ||
	    ssJoint_FromConfig(cfg, P_BODY_A, P_BODY_B, P_POINT_A, P_POINT_B, P_FREQUENCY, P_DAMPING, &base, err, errSize))
		return NULL;
	Hinge *h = calloc(1, sizeof *h);
	if (!h) return ssAux_Refuse(err, errSize, "out of memory");
	h->j = base;
	if (unitVector(cfg->real[P_AXIS_A], h->axisA) != 0 ||
	    unitVector(cfg->given[P_AXIS_B] ? cfg->real[P_AXIS_B] : cfg->real[P_AXIS_A], h->axisB) != 0) {
		hinge_destroy(h);
		return ssAux_Refuse(err, errSize, "axis and axis_b must be nonzero finite vectors");
	}
	/* u_1: the body axis least aligned with the hinge axis, made normal to it; u_2 = a x u_1 */
	int least = 0;
	for (int k = 1; k < 3; ++k)
		if (fabs(h->axisA[k]) < fabs(h->axisA[least])) least = k;
	double e[3] = {0, 0, 0}, t[3];
	e[least] = 1.0;
	ssJ_Cross(h->axisA, e, t);
	unitVector(t, h->u[0]);
	ssJ_Cross(h->axisA, h->u[0], h->u[1]);
	h->haveLimit = cfg->given[P_ANGLE_LIMIT];
	h->limit = cfg->real[P_ANGLE_LIMIT][0];
	if (h->haveLimit && !(fabs(h->limit) > 0)) {
		hinge_destroy(h);
		return ssAux_Refuse(err, errSize, "angle_limit must be nonzero (its sign gives the direction of opening)");
	}
	if (ssAux_ReleaseTime(host, cfg->given[P_T_RELEASE], cfg->real[P_T_RELEASE][0],
	                      cfg->given[P_AFTER] ? cfg->text[P_AFTER] : NULL, cfg->real[P_AFTER_DELAY][0], 1, &h->tRel, err,
	                      errSize) != 0) {
		hinge_destroy(h);
		return NULL;
	}
	info->stateCount = 1;
	info->stateNames = kStateNames;
	info->eventCount = 2;
	info->channelCount = CH_COUNT;
	info->channelNames = kChanNames;
	info->channelUnits = kChanUnits;
	info->constraintRows = 5;
	return h;
}

static void hinge_initialStates(void *instance, double *states)
{
	(void)instance;
	states[0] = 0.0;
}

/* n_i = C_A u_i and m = C_B a_B in E */
static void hingeAxes(const Hinge *h, const ssBodyState *A, const ssBodyState *B, double n[2][3], double m[3],
                      double aE[3])
{
	ssBody_ToInertial(A, h->u[0], n[0]);
	ssBody_ToInertial(A, h->u[1], n[1]);
	ssBody_ToInertial(B, h->axisB, m);
	ssBody_ToInertial(A, h->axisA, aE);
}

static int hinge_evaluate(void *instance, const ssEvalContext *ctx)
{
	const Hinge *h = instance;
	const ssBodyState *A = ssEval_Body(ctx, h->j.a), *B = ssEval_Body(ctx, h->j.b);
	ssJointKin k;
	ssJoint_Of(ctx, &h->j, &k);
	double n[2][3], m[3], aE[3];
	hingeAxes(h, A, B, n, m, aE);
	double dw[3] = {k.wB[0] - k.wA[0], k.wB[1] - k.wA[1], k.wB[2] - k.wA[2]};
	double rate = ssJ_Dot(aE, dw);
	ctx->stateRates[0] = rate;
	if (ctx->channels) {
		double *ch = ctx->channels;
		ch[CH_ANGLE] = ctx->states[0];
		ch[CH_RATE] = rate;
		ch[CH_GAP] = sqrt(ssJ_Dot(k.e, k.e));
		double c[3];
		ssJ_Cross(aE, m, c);
		ch[CH_AXIS_ERR] = asin(fmin(1.0, sqrt(ssJ_Dot(c, c))));
		ch[CH_ATTACHED] = h->j.released ? 0.0 : 1.0;
		ch[CH_RELEASE] = h->j.tReleased;
	}
	return 0;
}

static void hinge_events(void *instance, const ssEvalContext *ctx, double *g)
{
	const Hinge *h = instance;
	g[0] = h->j.released || !isfinite(h->tRel) ? -1.0 : h->tRel - ctx->t;
	g[1] = h->j.released || !h->haveLimit ? -1.0 : (h->limit - ctx->states[0]) * (h->limit > 0 ? 1.0 : -1.0);
}

static ssEventAction hinge_onEvent(void *instance, int index, const ssEvalContext *ctx)
{
	Hinge *h = instance;
	(void)index; /* either event releases */
	ssJoint_Release(&h->j, ctx->t);
	return SS_EVENT_CONTINUE;
}

static int hinge_constraints(void *instance, const ssEvalContext *ctx, ssConstraintRow *rows)
{
	const Hinge *h = instance;
	if (h->j.released) return 0;
	const ssBodyState *A = ssEval_Body(ctx, h->j.a), *B = ssEval_Body(ctx, h->j.b);
	ssJointKin k;
	ssJoint_Of(ctx, &h->j, &k);
	for (int axis = 0; axis < 3; ++axis)
		ssJoint_TranslationRow(&k, axis, h->j.a, h->j.b, h->j.omega, h->j.zeta, ssEval_Row(ctx, rows, axis), NULL);
	double n[2][3], m[3], aE[3];
	hingeAxes(h, A, B, n, m, aE);
	double dw[3] = {k.wA[0] - k.wB[0], k.wA[1] - k.wB[1], k.wA[2] - k.wB[2]}; /* wA - wB */
	double wBm[3];
	ssJ_Cross(k.wB, m, wBm);
	for (int i = 0; i < 2; ++i) {
		ssConstraintRow *r = ssEval_Row(ctx, rows, 3 + i);
		double nm[3], wAn[3], t1[3], t2[3];
		ssJ_Cross(n[i], m, nm);
		ssJ_Cross(k.wA, n[i], wAn);
		ssJ_Cross(wAn, m, t1);
		ssJ_Cross(n[i], wBm, t2);
		double C = ssJ_Dot(n[i], m);
		double Cd = ssJ_Dot(nm, dw);
		double gamma = (t1[0] + t2[0]) * dw[0] + (t1[1] + t2[1]) * dw[1] + (t1[2] + t2[2]) * dw[2];
		r->bodyA = h->j.a;
		r->bodyB = h->j.b;
		for (int j = 0; j < 3; ++j) {
			r->jacA[j] = 0.0;
			r->jacB[j] = 0.0;
			r->jacA[3 + j] = nm[j];
			r->jacB[3 + j] = -nm[j];
		}
		r->rhs = -gamma - 2.0 * h->j.zeta * h->j.omega * Cd - h->j.omega * h->j.omega * C;
	}
	return 5;
}

/* Writes the reaction channels from the multipliers (adds no force). */
static int hinge_constraintForces(void *instance, const ssEvalContext *ctx, const double *lambda, int rowCount)
{
	const Hinge *h = instance;
	if (!ctx->channels || rowCount < 5) return 0;
	const ssBodyState *A = ssEval_Body(ctx, h->j.a), *B = ssEval_Body(ctx, h->j.b);
	double fA[3];
	double force = ssJoint_Reaction(A, lambda, fA);
	double n[2][3], m[3], aE[3];
	hingeAxes(h, A, B, n, m, aE);
	double mom[3] = {0, 0, 0};
	for (int i = 0; i < 2; ++i) {
		double nm[3];
		ssJ_Cross(n[i], m, nm);
		for (int j = 0; j < 3; ++j) mom[j] -= lambda[3 + i] * nm[j];
	}
	double *ch = ctx->channels;
	ch[CH_FX] = fA[0];
	ch[CH_FY] = fA[1];
	ch[CH_FZ] = fA[2];
	ch[CH_F] = force;
	ch[CH_MOMENT] = sqrt(ssJ_Dot(mom, mom));
	return 0;
}

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = hinge_create,
	.destroy = hinge_destroy,
	.evaluate = hinge_evaluate,
	.initialStates = hinge_initialStates,
	.events = hinge_events,
	.onEvent = hinge_onEvent,
	.constraints = hinge_constraints,
	.constraintForces = hinge_constraintForces,
};

static const ssPluginDescriptor kDescriptor = {
	SS_DESCRIPTOR_INIT,
	.kind = SS_PLUGIN_MECHANISM,
	.name = "hinge",
	.version = "1.0.0",
	.summary = "Hinge: a revolute joint about an axis at a point, released at an angle limit, a time or after another "
	           "instance",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 1,
	.model = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
