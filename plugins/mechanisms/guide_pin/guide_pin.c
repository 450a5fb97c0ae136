/*
 * guide_pin: a prismatic joint between two stages (PHYSICS.md 3, paper eqs 8-10) while the
 * guide pins (or rails) engage. One instance models the whole pin set between two bodies.
 *
 * Held (5 rows, Lagrange multipliers solved by the core, docs/constraints.md):
 *   - the two lateral offsets of body_b's pin point from body_a's pin axis, the line through
 *     body_a's pin point along body_a's x axis (components along body_a's y and z axes);
 *   - the three relative rotations (body_b's frame stays parallel to body_a's, as at t = 0).
 * Free: the axial sliding along body_a's x axis.
 *
 * The travel is the axial displacement of body_b's pin point relative to body_a's, along
 * body_a's x axis, since t = 0; it is integrated as this instance's continuous state from its
 * exact rate (as the spring plugin does), so the plugin needs no initial geometry. When it
 * reaches `length` (event g = length - travel) the pin disengages: onEvent switches the
 * instance to released, constraints() emits no rows from then on.
 *
 * Drift: Baumgarte stabilisation, the violation C of each row obeys
 * C'' + 2 zeta w C' + w^2 C = (integration error); parameters `frequency` (w) and `damping`
 * (zeta). Friction along the pin is not modelled (the lateral force is the multiplier of the
 * lateral rows, which the ABI does not hand back to plugins; see docs/constraints.md).
 */
#include <math.h>
#include <stdlib.h>

#include "stagesep/plugin_aux.h"

enum { P_BODY_A, P_BODY_B, P_POINT_A, P_POINT_B, P_LENGTH, P_FREQUENCY, P_DAMPING, P_FRICTION, P_FRICTION_V, P_COUNT };

static const ssParamDef kParams[P_COUNT] = {
	[P_BODY_A] = SS_AUX_PARAM_BODY_A("Body carrying the pin axis (normally the lower stage); the pin runs along its x axis."),
	[P_BODY_B] = SS_AUX_PARAM_BODY_B("Body sliding along the pin (normally the upper stage)."),
	[P_POINT_A] = SS_AUX_PARAM_POINT_A("A point of the pin axis on body_a, m, body_a frame from its CG (default: the CG)."),
	[P_POINT_B] = SS_AUX_PARAM_POINT_B("Body_b's pin point, m, body_b frame from its CG, kept on the pin axis (default: the CG)."),
	[P_LENGTH] = {
		.name = "length", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED,
		.doc = "Engaged length of the pin, m: it releases when the axial travel since t = 0 reaches it.",
	},
	[P_FREQUENCY] = SS_AUX_PARAM_BAUMGARTE_FREQUENCY,
	[P_DAMPING] = SS_AUX_PARAM_BAUMGARTE_DAMPING,
	[P_FRICTION] = {
		.name = "friction", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 0.0, .minValue = 0, .maxValue = 10,
		.flags = 0,
		.doc = "Coulomb friction coefficient mu on the pin's lateral load: axial force mu |F_lateral| against the sliding, 1",
	},
	[P_FRICTION_V] = {
		.name = "friction_velocity", .type = SS_PARAM_REAL, .unit = "m/s", .defaultValue = 1e-3, .minValue = 1e-9, .maxValue = 10,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "Sliding speed over which the friction force builds up (tanh regularisation), m/s",
	},
};

/* in the order ssJoint_TravelEvaluate writes them */
enum { CH_TRAVEL, CH_LATERAL, CH_ANGLE, CH_ENGAGED, CH_RELEASE, CH_COUNT };
static const char *const kChanNames[CH_COUNT] = {"travel", "lateral_error", "angle_error", "engaged",
                                                 "release_time"};
static const char *const kChanUnits[CH_COUNT] = {"m", "m", "rad", "1", "s"};
static const char *const kStateNames[1] = {"travel"};

typedef struct GuidePin {
	ssJointBase j;
	double length;
	double mu, vFriction;
} GuidePin;

static void guide_pin_destroy(void *instance)
{
	free(instance);
}

static void *guide_pin_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info,
                        char *err, size_t errSize)
{
	(void)host;
	ssJointBase base;
	if (ssAux_CheckConfig(cfg, P_COUNT, err, errSize) ||
	    ssJoint_FromConfig(cfg, P_BODY_A, P_BODY_B, P_POINT_A, P_POINT_B, P_FREQUENCY, P_DAMPING, &base, err, errSize))
		return NULL;
	double length = cfg->real[P_LENGTH][0];
	if (!(length > 0.0) || !isfinite(length)) return ssAux_Refuse(err, errSize, "length = %g m: must be finite and > 0", length);
	GuidePin *p = calloc(1, sizeof *p);
	if (!p) return ssAux_Refuse(err, errSize, "out of memory");
	p->j = base;
	p->length = length;
	p->mu = cfg->real[P_FRICTION][0];
	p->vFriction = cfg->real[P_FRICTION_V][0];
	info->stateCount = 1;
	info->stateNames = kStateNames;
	info->eventCount = 1;
	info->channelCount = CH_COUNT;
	info->channelNames = kChanNames;
	info->channelUnits = kChanUnits;
	info->constraintRows = 5;
	return p;
}

static void guide_pin_initialStates(void *instance, double *states)
{
	(void)instance;
	states[0] = 0.0;
}

static int guide_pin_evaluate(void *instance, const ssEvalContext *ctx)
{
	const GuidePin *p = instance;
	/* travel rate d/dt (n_x . e) = (wA x n_x) . e + n_x . edot, and the channels */
	ssJoint_TravelEvaluate(ctx, &p->j, 0, CH_TRAVEL);
	return 0;
}

static void guide_pin_events(void *instance, const ssEvalContext *ctx, double *g)
{
	const GuidePin *p = instance;
	/* after the release the function stays negative: no further crossing */
	g[0] = p->j.released ? -1.0 : p->length - ctx->states[0];
}

static ssEventAction guide_pin_onEvent(void *instance, int index, const ssEvalContext *ctx)
{
	GuidePin *p = instance;
	if (index == 0) ssJoint_Release(&p->j, ctx->t);
	return SS_EVENT_CONTINUE;
}

static int guide_pin_constraints(void *instance, const ssEvalContext *ctx, ssConstraintRow *rows)
{
	const GuidePin *p = instance;
	const ssJointBase *j = &p->j;
	if (j->released)
		return 0;
	ssJointKin k;
	ssJoint_Of(ctx, j, &k);
	ssJoint_TranslationRow(&k, 1, j->a, j->b, j->omega, j->zeta, ssEval_Row(ctx, rows, 0), NULL);
	ssJoint_TranslationRow(&k, 2, j->a, j->b, j->omega, j->zeta, ssEval_Row(ctx, rows, 1), NULL);
	for (int axis = 0; axis < 3; ++axis)
		ssJoint_RotationRow(&k, axis, j->a, j->b, j->omega, j->zeta, ssEval_Row(ctx, rows, 2 + axis), NULL);
	return 5;
}

/* Friction: the lateral rows' multipliers are the lateral force F on body B at its pin
 * point (force on B = lambda_y n_y + lambda_z n_z). The pin resists the axial sliding with
 * mu |F| tanh(v / v_f), equal and opposite on the two bodies at that point. The moment
 * reaction (rotation rows) is a couple and is not turned into friction. */
static int guide_pin_constraintForces(void *instance, const ssEvalContext *ctx, const double *lambda, int rows)
{
	const GuidePin *p = instance;
	const ssJointBase *j = &p->j;
	if (j->released || p->mu <= 0.0 || rows < 2) return 0;
	const ssBodyState *A = ssEval_Body(ctx, j->a), *B = ssEval_Body(ctx, j->b);
	ssJointKin k;
	ssJoint_Of(ctx, j, &k);
	double v = ssJoint_AxialRate(&k); /* axial sliding speed of B on A */
	double lateral = sqrt(lambda[0] * lambda[0] + lambda[1] * lambda[1]);
	double f = -p->mu * lateral * tanh(v / p->vFriction);
	double fE[3] = {f * k.n[0][0], f * k.n[0][1], f * k.n[0][2]}, mfE[3] = {-fE[0], -fE[1], -fE[2]};
	double onA[3]; /* the pin point of B in A's frame */
	ssBody_ToBody(A, k.pBrA, onA);
	ssWrench_AddInertialForceAtPoint(&ctx->wrenches[j->b], B, fE, j->dB);
	ssWrench_AddInertialForceAtPoint(&ctx->wrenches[j->a], A, mfE, onA);
	return 1;
}

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = guide_pin_create,
	.destroy = guide_pin_destroy,
	.evaluate = guide_pin_evaluate,
	.initialStates = guide_pin_initialStates,
	.events = guide_pin_events,
	.onEvent = guide_pin_onEvent,
	.constraints = guide_pin_constraints,
	.constraintForces = guide_pin_constraintForces,
};

static const ssPluginDescriptor kDescriptor = {
	SS_DESCRIPTOR_INIT,
	.kind = SS_PLUGIN_MECHANISM,
	.name = "guide_pin",
	.version = "1.0.0",
	.summary = "Guide pin / rail: prismatic joint along body_a's x axis until the travel reaches the pin length",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 1,
	.model = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
