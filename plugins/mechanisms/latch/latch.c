/*
 * latch: holds two stages rigidly together (six constraint rows, Lagrange multipliers
 * solved by the core; docs/constraints.md) until the release time t_release.
 *
 * Rows (joint kinematics of stagesep/plugin_aux.h, shared with guide_pin):
 *   - lateral: body_b's latch point stays on the line through body_a's latch point along
 *     body_a's x axis (offsets along body_a's y and z axes held at zero);
 *   - axial: the axial displacement of body_b's latch point relative to body_a's, along
 *     body_a's x axis, since t = 0 (integrated as this instance's state "travel" from its
 *     exact rate, as in guide_pin and spring) held at zero;
 *   - rotation: body_b's frame held parallel to body_a's (as at t = 0).
 * The default latch points are the two CGs: right for coaxial stages. With a lateral offset
 * between the CGs give points that lie on one line along body_a's x axis.
 *
 * Release: an event g = t_release - t; at its located time onEvent switches the instance to
 * released, and constraints() emits no rows from then on. An event (not a breakpoint) so that
 * every stage of an integrator step sees one mode: the switch happens in onEvent, between
 * steps, never inside one.
 *
 * Not modelled (documented in docs/constraints.md): release by a condition (another
 * instance, a separation force threshold): the multipliers are not handed back to plugins.
 */
#include <math.h>
#include <stdlib.h>

#include "stagesep/plugin_aux.h"

enum { P_BODY_A, P_BODY_B, P_POINT_A, P_POINT_B, P_T_RELEASE, P_AFTER, P_AFTER_DELAY, P_FREQUENCY, P_DAMPING, P_COUNT };

static const ssParamDef kParams[P_COUNT] = {
	[P_BODY_A] = SS_AUX_PARAM_BODY_A("First body (normally the lower stage); the rows are written in its axes."),
	[P_BODY_B] = SS_AUX_PARAM_BODY_B("Second body (normally the upper stage)."),
	[P_POINT_A] = SS_AUX_PARAM_POINT_A("Latch point on body_a, m, body_a frame from its CG (default: the CG)."),
	[P_POINT_B] = SS_AUX_PARAM_POINT_B("Latch point on body_b, m, body_b frame from its CG (default: the CG); on body_a's "
	                                   "x axis line through point_a."),
	[P_T_RELEASE] = SS_AUX_PARAM_T_RELEASE("Release time, s (> 0): the bodies are free from then on. Give this or 'after'.",
	                                       "none: give this or 'after'"),
	[P_AFTER] = SS_AUX_PARAM_AFTER("Release when this instance's forcing is over (its last breakpoint, e.g. the last bolt "
	                               "fired); it must be listed before the latch. Give this or 't_release'.",
	                               "none: give this or 't_release'"),
	[P_AFTER_DELAY] = SS_AUX_PARAM_AFTER_DELAY,
	[P_FREQUENCY] = SS_AUX_PARAM_BAUMGARTE_FREQUENCY,
	[P_DAMPING] = SS_AUX_PARAM_BAUMGARTE_DAMPING,
};

/* in the order ssJoint_TravelEvaluate writes them */
enum { CH_TRAVEL, CH_LATERAL, CH_ANGLE, CH_LATCHED, CH_RELEASE, CH_COUNT };
static const char *const kChanNames[CH_COUNT] = {"travel", "lateral_error", "angle_error", "latched",
                                                 "release_time"};
static const char *const kChanUnits[CH_COUNT] = {"m", "m", "rad", "1", "s"};
static const char *const kStateNames[1] = {"travel"};

typedef struct Latch {
	ssJointBase j;
	double tRel;
} Latch;

static void latch_destroy(void *instance)
{
	free(instance);
}

static void *latch_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info,
                          char *err, size_t errSize)
{
	ssJointBase base;
	double tRel;
	if (ssAux_CheckConfig(cfg, P_COUNT, err, errSize) ||
	    ssJoint_FromConfig(cfg, P_BODY_A, P_BODY_B, P_POINT_A, P_POINT_B, P_FREQUENCY, P_DAMPING, &base, err, errSize) ||
	    ssAux_ReleaseTime(host, cfg->given[P_T_RELEASE], cfg->real[P_T_RELEASE][0],
	                      cfg->given[P_AFTER] ? cfg->text[P_AFTER] : NULL, cfg->real[P_AFTER_DELAY][0], 0, &tRel, err,
	                      errSize))
		return NULL;
	Latch *l = calloc(1, sizeof *l);
	if (!l) return ssAux_Refuse(err, errSize, "out of memory");
	l->j = base;
	l->tRel = tRel;
	info->stateCount = 1;
	info->stateNames = kStateNames;
	info->eventCount = 1;
	info->channelCount = CH_COUNT;
	info->channelNames = kChanNames;
	info->channelUnits = kChanUnits;
	info->constraintRows = 6;
	return l;
}

static void latch_initialStates(void *instance, double *states)
{
	(void)instance;
	states[0] = 0.0;
}

static int latch_evaluate(void *instance, const ssEvalContext *ctx)
{
	const Latch *l = instance;
	ssJoint_TravelEvaluate(ctx, &l->j, 0, CH_TRAVEL);
	return 0;
}

static void latch_events(void *instance, const ssEvalContext *ctx, double *g)
{
	const Latch *l = instance;
	g[0] = l->j.released ? -1.0 : l->tRel - ctx->t;
}

static ssEventAction latch_onEvent(void *instance, int index, const ssEvalContext *ctx)
{
	Latch *l = instance;
	if (index == 0) ssJoint_Release(&l->j, ctx->t);
	return SS_EVENT_CONTINUE;
}

static int latch_constraints(void *instance, const ssEvalContext *ctx, ssConstraintRow *rows)
{
	const Latch *l = instance;
	const ssJointBase *j = &l->j;
	if (j->released)
		return 0;
	ssJointKin k;
	ssJoint_Of(ctx, j, &k);
	/* axial row: kinematic part from the geometry, drift correction on the travel state */
	double cd = 0.0;
	ssJoint_TranslationRow(&k, 0, j->a, j->b, 0.0, 0.0, ssEval_Row(ctx, rows, 0), &cd);
	ssEval_Row(ctx, rows, 0)->rhs -= 2.0 * j->zeta * j->omega * cd + j->omega * j->omega * ctx->states[0];
	ssJoint_TranslationRow(&k, 1, j->a, j->b, j->omega, j->zeta, ssEval_Row(ctx, rows, 1), NULL);
	ssJoint_TranslationRow(&k, 2, j->a, j->b, j->omega, j->zeta, ssEval_Row(ctx, rows, 2), NULL);
	for (int axis = 0; axis < 3; ++axis)
		ssJoint_RotationRow(&k, axis, j->a, j->b, j->omega, j->zeta, ssEval_Row(ctx, rows, 3 + axis), NULL);
	return 6;
}

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = latch_create,
	.destroy = latch_destroy,
	.evaluate = latch_evaluate,
	.initialStates = latch_initialStates,
	.events = latch_events,
	.onEvent = latch_onEvent,
	.constraints = latch_constraints,
};

static const ssPluginDescriptor kDescriptor = {
	SS_DESCRIPTOR_INIT,
	.kind = SS_PLUGIN_MECHANISM,
	.name = "latch",
	.version = "1.0.0",
	.summary = "Latch: holds two stages rigidly together until a release time",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 1,
	.model = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
