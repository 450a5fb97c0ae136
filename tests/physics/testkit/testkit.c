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
	[P_BODY] = {"body", SS_PARAM_BODY, "", 0, 0, 0, SS_PARAM_REQUIRED, "body the force acts on", NULL},
	[P_FORCE] = {"force", SS_PARAM_VECTOR3, "N", 0, -HUGE_VAL, HUGE_VAL, 0, "force in E at the CG", NULL},
	[P_TON] = {"t_on", SS_PARAM_REAL, "s", 0, 0, HUGE_VAL, 0, "time the force switches on", NULL},
	[P_DECLARE] = {"declare_breakpoint", SS_PARAM_BOOL, "1", 1, 0, 1, 0, "declare t_on as a breakpoint", NULL},
	[P_EVENTX] = {"event_x", SS_PARAM_REAL, "m", HUGE_VAL, -HUGE_VAL, HUGE_VAL, 0,
	              "stop the run when the CG's x in E crosses this (inf: no event)", NULL},
	[P_IRATE] = {"inertia_rate", SS_PARAM_VECTOR3, "kg m^2/s", 0, -HUGE_VAL, HUGE_VAL, 0,
	             "rate of change of Ix, Iy, Iz", NULL},
	[P_MRATE] = {"mass_rate", SS_PARAM_REAL, "kg/s", 0, -HUGE_VAL, HUGE_VAL, 0, "rate of change of the mass", NULL},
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
