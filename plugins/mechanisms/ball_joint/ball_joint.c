/*
 * ball_joint: a spherical joint (a strap-on booster's thrust pin or forward attachment,
 * docs/constraints.md): body_b's joint point stays on body_a's, the bodies turn freely
 * relative to each other, until the release (a time t_release, or after another instance's
 * forcing, ../hinge/release.h); then the bodies are free. Three translation rows
 * C_k = n_k . (pB - pA) along body_a's axes on the core's Lagrange-multiplier solver, with
 * Baumgarte stabilisation (stagesep/plugin_aux.h). The release is an event located by
 * the core (never inside an integrator step).
 *
 * Reaction channels: the force on body_b at the joint, sum_k lambda_k n_k, in body_a's axes
 * and its magnitude, written from the multipliers in constraintForces at output samples.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "stagesep/plugin.h"
#include "stagesep/plugin_aux.h"
#include "../hinge/release.h"

enum { P_BODY_A, P_BODY_B, P_POINT_A, P_POINT_B, P_T_RELEASE, P_AFTER, P_AFTER_DELAY, P_FREQUENCY, P_DAMPING, P_COUNT };

static const ssParamDef kParams[P_COUNT] = {
	[P_BODY_A] = SS_AUX_PARAM_BODY_A("First body (the core); the rows are written in its axes."),
	[P_BODY_B] = SS_AUX_PARAM_BODY_B("Second body (the booster)."),
	[P_POINT_A] = {
		.name = "point_a", .type = SS_PARAM_VECTOR3, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Joint point on body_a, m, body_a frame from its CG.",
	},
	[P_POINT_B] = {
		.name = "point_b", .type = SS_PARAM_VECTOR3, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Joint point on body_b, m, body_b frame from its CG; at t = 0 at the same place as point_a.",
	},
	[P_T_RELEASE] = {
		.name = "t_release", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Release time, s (> 0). Give this or 'after'.",
	},
	[P_AFTER] = {
		.name = "after", .type = SS_PARAM_STRING, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "Release when this instance's forcing is over (its last breakpoint, e.g. the last bolt fired); "
		       "listed before the joint. Give this or 't_release'.",
	},
	[P_AFTER_DELAY] = {
		.name = "after_delay", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "With 'after': the release comes this long after that instance's last breakpoint, s.",
	},
	[P_FREQUENCY] = {
		.name = "frequency", .type = SS_PARAM_REAL, .unit = "rad/s", .defaultValue = 50.0, .minValue = 0, .maxValue = 1e4,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "Baumgarte natural frequency of the drift correction, rad/s (0: none).",
	},
	[P_DAMPING] = {
		.name = "damping", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 1.0, .minValue = 0, .maxValue = 100,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "Baumgarte damping ratio of the drift correction, dimensionless.",
	},
};

enum { CH_FX, CH_FY, CH_FZ, CH_F, CH_GAP, CH_ATTACHED, CH_RELEASE, CH_COUNT };
static const char *const kChanNames[CH_COUNT] = {"reaction_x", "reaction_y", "reaction_z", "reaction",
                                                 "gap",        "attached",   "release_time"};
static const char *const kChanUnits[CH_COUNT] = {"N", "N", "N", "N", "m", "1", "s"};

typedef struct ssBall {
	int a, b;
	double dA[3], dB[3];
	double tRel, omega, zeta;
	int released;
	double tReleased;
} ssBall;

static void ball_joint_destroy(void *instance)
{
	free(instance);
}

static void *ball_joint_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info, char *err,
                         size_t errSize)
{
	int a = (int)cfg->real[P_BODY_A][0], b = (int)cfg->real[P_BODY_B][0];
	if (a < 0 || b < 0 || a >= cfg->bodyCount || b >= cfg->bodyCount || a == b) {
		snprintf(err, errSize, "body_a and body_b must be two different bodies of the scenario");
		return NULL;
	}
	double tRel;
	if (ssJointRelease_Time(host, cfg->given[P_T_RELEASE], cfg->real[P_T_RELEASE][0],
	                        cfg->given[P_AFTER] ? cfg->text[P_AFTER] : NULL, cfg->real[P_AFTER_DELAY][0], 0, &tRel, err,
	                        errSize) != 0)
		return NULL;
	ssBall *j = calloc(1, sizeof *j);
	if (!j) {
		snprintf(err, errSize, "out of memory");
		return NULL;
	}
	j->a = a;
	j->b = b;
	for (int k = 0; k < 3; ++k) {
		j->dA[k] = cfg->real[P_POINT_A][k];
		j->dB[k] = cfg->real[P_POINT_B][k];
	}
	j->tRel = tRel;
	j->omega = cfg->real[P_FREQUENCY][0];
	j->zeta = cfg->real[P_DAMPING][0];
	j->tReleased = -1.0;
	info->stateCount = 0;
	info->eventCount = 1;
	info->channelCount = CH_COUNT;
	info->channelNames = kChanNames;
	info->channelUnits = kChanUnits;
	info->constraintRows = 3;
	return j;
}

static int ball_joint_evaluate(void *instance, const ssEvalContext *ctx)
{
	const ssBall *j = instance;
	if (ctx->channels) {
		ssJointKin k;
		ssJoint_Kinematics(&ctx->bodies[j->a], &ctx->bodies[j->b], j->dA, j->dB, &k);
		ctx->channels[CH_GAP] = sqrt(ssJ_Dot(k.e, k.e));
		ctx->channels[CH_ATTACHED] = j->released ? 0.0 : 1.0;
		ctx->channels[CH_RELEASE] = j->tReleased;
	}
	return 0;
}

static void ball_joint_events(void *instance, const ssEvalContext *ctx, double *g)
{
	const ssBall *j = instance;
	g[0] = j->released ? -1.0 : j->tRel - ctx->t;
}

static ssEventAction ball_joint_onEvent(void *instance, int index, const ssEvalContext *ctx)
{
	ssBall *j = instance;
	if (index == 0 && !j->released) {
		j->released = 1;
		j->tReleased = ctx->t;
	}
	return SS_EVENT_CONTINUE;
}

static int ball_joint_constraints(void *instance, const ssEvalContext *ctx, ssConstraintRow *rows)
{
	const ssBall *j = instance;
	if (j->released) return 0;
	ssJointKin k;
	ssJoint_Kinematics(&ctx->bodies[j->a], &ctx->bodies[j->b], j->dA, j->dB, &k);
	for (int axis = 0; axis < 3; ++axis)
		ssJoint_TranslationRow(&k, axis, j->a, j->b, j->omega, j->zeta, &rows[axis], NULL);
	return 3;
}

static int ball_joint_constraintForces(void *instance, const ssEvalContext *ctx, const double *lambda, int rowCount)
{
	const ssBall *j = instance;
	if (!ctx->channels || rowCount < 3) return 0;
	const ssBodyState *A = &ctx->bodies[j->a];
	double fE[3] = {0, 0, 0};
	for (int axis = 0; axis < 3; ++axis)
		for (int i = 0; i < 3; ++i) fE[i] += lambda[axis] * A->dcm[i][axis]; /* n_k = C_A e_k */
	double fA[3];
	ssBody_ToBody(A, fE, fA);
	ctx->channels[CH_FX] = fA[0];
	ctx->channels[CH_FY] = fA[1];
	ctx->channels[CH_FZ] = fA[2];
	ctx->channels[CH_F] = sqrt(ssJ_Dot(fE, fE));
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
