/*
 * ball_joint: a spherical joint (a strap-on booster's thrust pin or forward attachment,
 * docs/constraints.md): body_b's joint point stays on body_a's, the bodies turn freely
 * relative to each other, until the release (a time t_release, or after another instance's
 * forcing, ssAux_ReleaseTime); then the bodies are free. Three translation rows
 * C_k = n_k . (pB - pA) along body_a's axes on the core's Lagrange-multiplier solver, with
 * Baumgarte stabilisation (stagesep/plugin_aux.h). The release is an event located by
 * the core (never inside an integrator step).
 *
 * Reaction channels: the force on body_b at the joint, sum_k lambda_k n_k, in body_a's axes
 * and its magnitude, written from the multipliers in constraintForces at output samples.
 */
#include <math.h>
#include <stdlib.h>

#include "stagesep/plugin_aux.h"

enum { P_BODY_A, P_BODY_B, P_POINT_A, P_POINT_B, P_T_RELEASE, P_AFTER, P_AFTER_DELAY, P_FREQUENCY, P_DAMPING, P_COUNT };

static const ssParamDef kParams[P_COUNT] = {
	[P_BODY_A] = SS_AUX_PARAM_BODY_A("First body (the core); the rows are written in its axes."),
	[P_BODY_B] = SS_AUX_PARAM_BODY_B("Second body (the booster)."),
	[P_POINT_A] = SS_AUX_PARAM_POINT_A("Joint point on body_a, m, body_a frame from its CG."),
	[P_POINT_B] = SS_AUX_PARAM_POINT_B("Joint point on body_b, m, body_b frame from its CG; at t = 0 at the same place as point_a."),
	[P_T_RELEASE] = SS_AUX_PARAM_T_RELEASE("Release time, s (> 0). Give this or 'after'.", NULL),
	[P_AFTER] = SS_AUX_PARAM_AFTER("Release when this instance's forcing is over (its last breakpoint, e.g. the last bolt fired); "
	                               "listed before the joint. Give this or 't_release'.",
	                               NULL),
	[P_AFTER_DELAY] = SS_AUX_PARAM_AFTER_DELAY,
	[P_FREQUENCY] = SS_AUX_PARAM_BAUMGARTE_FREQUENCY,
	[P_DAMPING] = SS_AUX_PARAM_BAUMGARTE_DAMPING,
};

enum { CH_FX, CH_FY, CH_FZ, CH_F, CH_GAP, CH_ATTACHED, CH_RELEASE, CH_COUNT };
static const char *const kChanNames[CH_COUNT] = {"reaction_x", "reaction_y", "reaction_z", "reaction",
                                                 "gap",        "attached",   "release_time"};
static const char *const kChanUnits[CH_COUNT] = {"N", "N", "N", "N", "m", "1", "s"};

typedef struct BallJoint {
	ssJointBase j;
	double tRel;
} BallJoint;

static void ball_joint_destroy(void *instance)
{
	free(instance);
}

static void *ball_joint_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info, char *err,
                               size_t errSize)
{
	ssJointBase base;
	double tRel;
	if (ssAux_CheckConfig(cfg, P_COUNT, err, errSize) ||
	    ssJoint_FromConfig(cfg, P_BODY_A, P_BODY_B, P_POINT_A, P_POINT_B, P_FREQUENCY, P_DAMPING, &base, err, errSize) ||
	    ssAux_ReleaseTime(host, cfg->given[P_T_RELEASE], cfg->real[P_T_RELEASE][0],
	                      cfg->given[P_AFTER] ? cfg->text[P_AFTER] : NULL, cfg->real[P_AFTER_DELAY][0], 0, &tRel, err,
	                      errSize))
		return NULL;
	BallJoint *b = calloc(1, sizeof *b);
	if (!b) return ssAux_Refuse(err, errSize, "out of memory");
	b->j = base;
	b->tRel = tRel;
	info->eventCount = 1;
	info->channelCount = CH_COUNT;
	info->channelNames = kChanNames;
	info->channelUnits = kChanUnits;
	info->constraintRows = 3;
	return b;
}

static int ball_joint_evaluate(void *instance, const ssEvalContext *ctx)
{
	const BallJoint *b = instance;
	if (ctx->channels) {
		ssJointKin k;
		ssJoint_Of(ctx, &b->j, &k);
		ctx->channels[CH_GAP] = sqrt(ssJ_Dot(k.e, k.e));
		ctx->channels[CH_ATTACHED] = b->j.released ? 0.0 : 1.0;
		ctx->channels[CH_RELEASE] = b->j.tReleased;
	}
	return 0;
}

static void ball_joint_events(void *instance, const ssEvalContext *ctx, double *g)
{
	const BallJoint *b = instance;
	g[0] = b->j.released ? -1.0 : b->tRel - ctx->t;
}

static ssEventAction ball_joint_onEvent(void *instance, int index, const ssEvalContext *ctx)
{
	BallJoint *b = instance;
	if (index == 0) ssJoint_Release(&b->j, ctx->t);
	return SS_EVENT_CONTINUE;
}

static int ball_joint_constraints(void *instance, const ssEvalContext *ctx, ssConstraintRow *rows)
{
	const BallJoint *b = instance;
	if (b->j.released) return 0;
	ssJointKin k;
	ssJoint_Of(ctx, &b->j, &k);
	for (int axis = 0; axis < 3; ++axis)
		ssJoint_TranslationRow(&k, axis, b->j.a, b->j.b, b->j.omega, b->j.zeta, ssEval_Row(ctx, rows, axis), NULL);
	return 3;
}

static int ball_joint_constraintForces(void *instance, const ssEvalContext *ctx, const double *lambda, int rowCount)
{
	const BallJoint *b = instance;
	if (!ctx->channels || rowCount < 3) return 0;
	double fA[3];
	ctx->channels[CH_F] = ssJoint_Reaction(ssEval_Body(ctx, b->j.a), lambda, fA);
	ctx->channels[CH_FX] = fA[0];
	ctx->channels[CH_FY] = fA[1];
	ctx->channels[CH_FZ] = fA[2];
	return 0;
}

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = ball_joint_create,
	.destroy = ball_joint_destroy,
	.evaluate = ball_joint_evaluate,
	.events = ball_joint_events,
	.onEvent = ball_joint_onEvent,
	.constraints = ball_joint_constraints,
	.constraintForces = ball_joint_constraintForces,
};

static const ssPluginDescriptor kDescriptor = {
	SS_DESCRIPTOR_INIT,
	.kind = SS_PLUGIN_MECHANISM,
	.name = "ball_joint",
	.version = "1.0.0",
	.summary = "Ball joint (thrust pin): the joint points held together until a release time or another instance's end",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 1,
	.model = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
