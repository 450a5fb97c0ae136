/*
 * testkit: a force plugin for the core's physics tests.
 *   - a constant inertial force on one body, switched on at t_on (optionally declared as a
 *     breakpoint, so a test can show the error of stepping across it);
 *   - an event when the body's CG crosses x_E = event_x (stops the run);
 *   - linear-in-time changes of the body's mass and inertia (massChange), for the I' w term.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stagesep/plugin.h"

enum { P_BODY, P_FORCE, P_TON, P_DECLARE, P_EVENTX, P_IRATE, P_MRATE, P_COUNT };

static const ssParamDef params[P_COUNT] = {
	[P_BODY] = {
		.name = "body", .type = SS_PARAM_BODY, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_REQUIRED,
		.doc = "body the force acts on",
	},
	[P_FORCE] = {
		.name = "force", .type = SS_PARAM_VECTOR3, .unit = "N", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "force in E at the CG",
	},
	[P_TON] = {
		.name = "t_on", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "time the force switches on",
	},
	[P_DECLARE] = {
		.name = "declare_breakpoint", .type = SS_PARAM_BOOL, .unit = "1", .defaultValue = 1, .minValue = 0, .maxValue = 1,
		.flags = 0,
		.doc = "declare t_on as a breakpoint",
	},
	[P_EVENTX] = {
		.name = "event_x", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = HUGE_VAL, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "stop the run when the CG's x in E crosses this (inf: no event)",
	},
	[P_IRATE] = {
		.name = "inertia_rate", .type = SS_PARAM_VECTOR3, .unit = "kg m^2/s", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "rate of change of Ix, Iy, Iz",
	},
	[P_MRATE] = {
		.name = "mass_rate", .type = SS_PARAM_REAL, .unit = "kg/s", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "rate of change of the mass",
	},
};

typedef struct Kit {
	int body;
	double force[3], tOn, eventX, irate[3], mrate;
	int declare;
} Kit;

static const char *const channelNames[] = {"force_x"};
static const char *const channelUnits[] = {"N"};

static void *create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info, char *err, size_t n)
{
	(void)host;
	(void)err;
	(void)n;
	Kit *k = calloc(1, sizeof *k);
	if (!k) return NULL;
	k->body = (int)cfg->real[P_BODY][0];
	memcpy(k->force, cfg->real[P_FORCE], sizeof k->force);
	k->tOn = cfg->real[P_TON][0];
	k->declare = cfg->real[P_DECLARE][0] != 0;
	k->eventX = cfg->real[P_EVENTX][0];
	memcpy(k->irate, cfg->real[P_IRATE], sizeof k->irate);
	k->mrate = cfg->real[P_MRATE][0];
	info->eventCount = isfinite(k->eventX) ? 1 : 0;
	info->channelCount = 1;
	info->channelNames = channelNames;
	info->channelUnits = channelUnits;
	return k;
}

static void destroy(void *p) { free(p); }

static int evaluate(void *p, const ssEvalContext *ctx)
{
	Kit *k = p;
	double on = ctx->t >= k->tOn ? 1.0 : 0.0;
	double f[3] = {on * k->force[0], on * k->force[1], on * k->force[2]}, zero[3] = {0, 0, 0};
	ssWrench_AddInertialForceAtPoint(&ctx->wrenches[k->body], &ctx->bodies[k->body], f, zero);
	if (ctx->channels) ctx->channels[0] = f[0];
	return 0;
}

static int breakpoints(void *p, double *t, int cap)
{
	Kit *k = p;
	if (!k->declare || k->tOn <= 0 || cap < 1) return 0;
	t[0] = k->tOn;
	return 1;
}

static void events(void *p, const ssEvalContext *ctx, double *g)
{
	Kit *k = p;
	g[0] = ctx->bodies[k->body].position[0] - k->eventX;
}

static ssEventAction onEvent(void *p, int i, const ssEvalContext *ctx)
{
	(void)p;
	(void)i;
	(void)ctx;
	return SS_EVENT_STOP;
}

static int massChange(void *p, int body, double t, ssMassChange *out)
{
	Kit *k = p;
	if (body != k->body) return 0;
	out->mass = k->mrate * t;
	out->massRate = k->mrate;
	for (int i = 0; i < 3; ++i) {
		out->inertia[i] = k->irate[i] * t;
		out->inertiaRate[i] = k->irate[i];
	}
	return 1;
}

static const ssModelVTable vtable = {
	.structSize = sizeof(ssModelVTable),
	.create = create,
	.destroy = destroy,
	.evaluate = evaluate,
	.breakpoints = breakpoints,
	.events = events,
	.onEvent = onEvent,
	.massChange = massChange,
};

static const ssPluginDescriptor descriptor = {
	.abiVersion = SS_ABI_VERSION,
	.structSize = sizeof(ssPluginDescriptor),
	.kind = SS_PLUGIN_FORCE,
	.name = "testkit",
	.version = "1.0.0",
	.summary = "test force: switched constant force, position event, linear mass change",
	.params = params,
	.paramCount = P_COUNT,
	.maxCopies = 1,
	.model = &vtable,
};

SS_DEFINE_PLUGIN(descriptor)
