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
#include <stdio.h>
#include <stdlib.h>

#include "stagesep/plugin.h"
#include "stagesep/plugin_aux.h"

enum { P_BODY_A, P_BODY_B, P_POINT_A, P_POINT_B, P_T_RELEASE, P_AFTER, P_AFTER_DELAY, P_FREQUENCY, P_DAMPING, P_COUNT };

static const ssParamDef kParams[P_COUNT] = {
	[P_BODY_A] = SS_AUX_PARAM_BODY_A("First body (normally the lower stage); the rows are written in its axes."),
	[P_BODY_B] = SS_AUX_PARAM_BODY_B("Second body (normally the upper stage)."),
	[P_POINT_A] = {
		.name = "point_a", .type = SS_PARAM_VECTOR3, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Latch point on body_a, m, body_a frame from its CG (default: the CG).",
	},
	[P_POINT_B] = {
		.name = "point_b", .type = SS_PARAM_VECTOR3, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Latch point on body_b, m, body_b frame from its CG (default: the CG); on body_a's "
		       "x axis line through point_a.",
	},
	[P_T_RELEASE] = {
		.name = "t_release", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Release time, s (> 0): the bodies are free from then on. Give this or 'after'.",
		.defaultDoc = "none: give this or 'after'",
	},
	[P_AFTER] = {
		.name = "after", .type = SS_PARAM_STRING, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "Release when this instance's forcing is over (its last breakpoint, e.g. the last bolt "
		       "fired); it must be listed before the latch. Give this or 't_release'.",
		.defaultDoc = "none: give this or 't_release'",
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

enum { CH_TRAVEL, CH_LATERAL, CH_ANGLE, CH_LATCHED, CH_RELEASE, CH_COUNT };
static const char *const kChanNames[CH_COUNT] = {"travel", "lateral_error", "angle_error", "latched",
                                                 "release_time"};
static const char *const kChanUnits[CH_COUNT] = {"m", "m", "rad", "1", "s"};
static const char *const kStateNames[1] = {"travel"};

typedef struct ssLatch {
	int a, b;
	double dA[3], dB[3];
	double tRel;
	double omega, zeta;
	int released;
	double tReleased; /* s, -1 while latched */
} ssLatch;

static void latch_destroy(void *instance)
{
	free(instance);
}

static void *latch_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info,
                          char *err, size_t errSize)
{
	int a = (int)cfg->real[P_BODY_A][0], b = (int)cfg->real[P_BODY_B][0];
	if (a < 0 || b < 0 || a >= cfg->bodyCount || b >= cfg->bodyCount) {
		snprintf(err, errSize, "body_a/body_b: body index out of range");
		return NULL;
	}
	if (a == b) {
		snprintf(err, errSize, "body_a and body_b must be two different bodies (both are '%s')",
		         cfg->bodyNames ? cfg->bodyNames[a] : "?");
		return NULL;
	}
	double tRel = cfg->real[P_T_RELEASE][0];
	const char *after = cfg->text[P_AFTER];
	int haveAfter = cfg->given[P_AFTER] && after && *after;
	if (haveAfter == (int)cfg->given[P_T_RELEASE]) {
		snprintf(err, errSize, "give exactly one of t_release (a time) and after (an instance name)");
		return NULL;
	}
	if (haveAfter) {
		/* the release follows the named instance's last breakpoint (its forcing is over) */
		double stackTimes[256], *times = stackTimes;
		int n = SS_HOST_HAS(host, instanceBreakpoints) ? host->instanceBreakpoints(host->context, after, times, 256) : -1;
		if (n < 0) {
			snprintf(err, errSize, "after: no instance '%s' listed before this latch", after);
			return NULL;
		}
		if (n == 0) {
			snprintf(err, errSize, "after: instance '%s' declares no breakpoints, so its end is unknown", after);
			return NULL;
		}
		if (n > 256) { /* the total count: ask again with room for all of them */
			times = malloc((size_t)n * sizeof *times);
			if (!times) {
				snprintf(err, errSize, "out of memory");
				return NULL;
			}
			int again = host->instanceBreakpoints(host->context, after, times, n);
			n = again < n ? again : n;
		}
		tRel = times[0];
		for (int i = 1; i < n; ++i) tRel = fmax(tRel, times[i]);
		tRel += cfg->real[P_AFTER_DELAY][0];
		if (times != stackTimes) free(times);
	}
	if (!(tRel > 0.0) || !isfinite(tRel)) {
		snprintf(err, errSize, "t_release = %g s: must be finite and > 0", tRel);
		return NULL;
	}
	ssLatch *l = calloc(1, sizeof *l);
	if (!l) {
		snprintf(err, errSize, "out of memory");
		return NULL;
	}
	l->a = a;
	l->b = b;
	for (int k = 0; k < 3; ++k) {
		l->dA[k] = cfg->real[P_POINT_A][k];
		l->dB[k] = cfg->real[P_POINT_B][k];
	}
	l->tRel = tRel;
	l->omega = cfg->real[P_FREQUENCY][0];
	l->zeta = cfg->real[P_DAMPING][0];
	l->tReleased = -1.0;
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
	const ssLatch *l = instance;
	ssJointKin k;
	ssJoint_Kinematics(ssEval_Body(ctx, l->a), ssEval_Body(ctx, l->b), l->dA, l->dB, &k);
	ctx->stateRates[0] = ssJoint_AxialRate(&k);
	if (ctx->channels) {
		ctx->channels[CH_TRAVEL] = ctx->states[0];
		ssJoint_Errors(&k, &ctx->channels[CH_LATERAL], &ctx->channels[CH_ANGLE]);
		ctx->channels[CH_LATCHED] = l->released ? 0.0 : 1.0;
		ctx->channels[CH_RELEASE] = l->tReleased;
	}
	return 0;
}

static void latch_events(void *instance, const ssEvalContext *ctx, double *g)
{
	const ssLatch *l = instance;
	g[0] = l->released ? -1.0 : l->tRel - ctx->t;
}

static ssEventAction latch_onEvent(void *instance, int index, const ssEvalContext *ctx)
{
	ssLatch *l = instance;
	if (index == 0 && !l->released) {
		l->released = 1;
		l->tReleased = ctx->t;
	}
	return SS_EVENT_CONTINUE;
}

static int latch_constraints(void *instance, const ssEvalContext *ctx, ssConstraintRow *rows)
{
	const ssLatch *l = instance;
	if (l->released)
		return 0;
	ssJointKin k;
	ssJoint_Kinematics(ssEval_Body(ctx, l->a), ssEval_Body(ctx, l->b), l->dA, l->dB, &k);
	/* axial row: kinematic part from the geometry, drift correction on the travel state */
	double cd = 0.0;
	ssJoint_TranslationRow(&k, 0, l->a, l->b, 0.0, 0.0, ssEval_Row(ctx, rows, 0), &cd);
	ssEval_Row(ctx, rows, 0)->rhs -= 2.0 * l->zeta * l->omega * cd + l->omega * l->omega * ctx->states[0];
	ssJoint_TranslationRow(&k, 1, l->a, l->b, l->omega, l->zeta, ssEval_Row(ctx, rows, 1), NULL);
	ssJoint_TranslationRow(&k, 2, l->a, l->b, l->omega, l->zeta, ssEval_Row(ctx, rows, 2), NULL);
	for (int axis = 0; axis < 3; ++axis)
		ssJoint_RotationRow(&k, axis, l->a, l->b, l->omega, l->zeta, ssEval_Row(ctx, rows, 3 + axis), NULL);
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
