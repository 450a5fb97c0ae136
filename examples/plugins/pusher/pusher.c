/*
 * pusher: an example mechanism plugin built out of tree (examples/plugins/pusher).
 *
 * A constant force of magnitude `force` (N) pushes two bodies apart along the inertial x axis
 * (frame E) while t_on <= t < t_off (s): +force on body_b, -force on body_a, both applied at
 * the body's CG (so no moment, and the pair conserves the total momentum). It is switched on
 * and off exactly at t_on and t_off, which it declares as breakpoints so that the host steps
 * onto them.
 *
 * Channel: "force" [N], the force on body_b along E x at the sample time.
 * With both bodies at rest initially and nothing else acting, their relative velocity after
 * t_off is force (t_off - t_on) (1/m_a + 1/m_b).
 */
#include <math.h>
#include <stdlib.h>

#include "stagesep/plugin_aux.h"

enum { P_BODY_A, P_BODY_B, P_FORCE, P_T_ON, P_T_OFF, P_COUNT };

static const ssParamDef kParams[P_COUNT] = {
	[P_BODY_A] = SS_AUX_PARAM_BODY_A("Body pushed towards -x of E (normally the lower stage)."),
	[P_BODY_B] = SS_AUX_PARAM_BODY_B("Body pushed towards +x of E (normally the upper stage)."),
	[P_FORCE] = {
		.name = "force", .type = SS_PARAM_REAL, .unit = "N", .defaultValue = 1000.0, .minValue = 0.0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Magnitude of the push, N, along the x axis of E.",
	},
	[P_T_ON] = {
		.name = "t_on", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0.0, .minValue = 0.0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Time the push starts, s.",
	},
	[P_T_OFF] = {
		.name = "t_off", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0.1, .minValue = 0.0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Time the push ends, s (after t_on).",
	},
};

static const char *const pusherChannelNames[1] = {"force"};
static const char *const pusherChannelUnits[1] = {"N"};

typedef struct Pusher {
	int a, b;
	double force; /* N */
	double tOn, tOff; /* s */
} Pusher;

static void *pusher_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info,
                          char *err, size_t errSize)
{
	(void)host;
	int a, b;
	if (ssAux_CheckConfig(cfg, P_COUNT, err, errSize) || ssAux_TwoBodies(cfg, P_BODY_A, P_BODY_B, &a, &b, err, errSize))
		return NULL;
	/* the host has checked the bounds and that every value is finite: only the order is left */
	double force = cfg->real[P_FORCE][0], tOn = cfg->real[P_T_ON][0], tOff = cfg->real[P_T_OFF][0];
	if (!(tOff > tOn)) return ssAux_Refuse(err, errSize, "t_off (%g s) must be after t_on (%g s)", tOff, tOn);
	Pusher *p = malloc(sizeof *p);
	if (!p) return ssAux_Refuse(err, errSize, "out of memory");
	p->a = a;
	p->b = b;
	p->force = force;
	p->tOn = tOn;
	p->tOff = tOff;
	info->stateCount = 0;
	info->stateNames = NULL;
	info->eventCount = 0;
	info->channelCount = 1;
	info->channelNames = pusherChannelNames;
	info->channelUnits = pusherChannelUnits;
	info->constraintRows = 0;
	return p;
}

static void pusher_destroy(void *instance)
{
	free(instance);
}

static int pusher_evaluate(void *instance, const ssEvalContext *ctx)
{
	const Pusher *p = instance;
	const double f = (ctx->t >= p->tOn && ctx->t < p->tOff) ? p->force : 0.0;
	if (f != 0.0) {
		const double cg[3] = {0.0, 0.0, 0.0};
		const double fb[3] = {f, 0.0, 0.0}, fa[3] = {-f, 0.0, 0.0};
		ssWrench_AddInertialForceAtPoint(&ctx->wrenches[p->b], ssEval_Body(ctx, p->b), fb, cg);
		ssWrench_AddInertialForceAtPoint(&ctx->wrenches[p->a], ssEval_Body(ctx, p->a), fa, cg);
	}
	if (ctx->channels)
		ctx->channels[0] = f;
	return 0;
}

static int pusher_breakpoints(void *instance, double *times, int capacity)
{
	const Pusher *p = instance;
	int n = 0;
	if (n < capacity)
		times[n++] = p->tOn;
	if (n < capacity)
		times[n++] = p->tOff;
	return n;
}

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = pusher_create,
	.destroy = pusher_destroy,
	.evaluate = pusher_evaluate,
	.breakpoints = pusher_breakpoints,
};

static const ssPluginDescriptor kDescriptor = {
	SS_DESCRIPTOR_INIT,
	.kind = SS_PLUGIN_MECHANISM,
	.name = "pusher",
	.version = "1.0.0",
	.summary = "Constant push between two bodies along E x from t_on to t_off (out-of-tree example)",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 1,
	.model = &kVTable,
	.integrator = NULL,
};

SS_DEFINE_PLUGIN(kDescriptor)
