/*
 * ctest_load: test-only force plugin of tests/constraints. A constant force, fixed in the
 * inertial frame E, applied at a point fixed on one body, plus a constant moment in that
 * body's frame. Optional end time t_off (the load acts for t < t_off; a
 * breakpoint).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "stagesep/plugin.h"

enum { P_BODY, P_FORCE, P_POINT, P_MOMENT, P_T_OFF, P_COUNT };

static const ssParamDef kParams[P_COUNT] = {
	[P_BODY] = {
		.name = "body", .type = SS_PARAM_BODY, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_REQUIRED | SS_PARAM_NO_DISPERSION,
		.doc = "Body loaded.",
	},
	[P_FORCE] = {
		.name = "force", .type = SS_PARAM_VECTOR3, .unit = "N", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Constant force, N, in the inertial frame E.",
	},
	[P_POINT] = {
		.name = "point", .type = SS_PARAM_VECTOR3, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Application point, m, body frame from the CG.",
	},
	[P_MOMENT] = {
		.name = "moment", .type = SS_PARAM_VECTOR3, .unit = "N m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Constant moment, N m, in the body frame.",
	},
	[P_T_OFF] = {
		.name = "t_off", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 1e6, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Time the load stops, s (a breakpoint).",
	},
};

typedef struct ctLoad {
	int body;
	double f[3], r[3], m[3];
	double tOff;
} ctLoad;

static void *load_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info,
                         char *err, size_t errSize)
{
	(void)host;
	ctLoad *l = calloc(1, sizeof *l);
	if (!l) {
		snprintf(err, errSize, "out of memory");
		return NULL;
	}
	l->body = (int)cfg->real[P_BODY][0];
	for (int k = 0; k < 3; ++k) {
		l->f[k] = cfg->real[P_FORCE][k];
		l->r[k] = cfg->real[P_POINT][k];
		l->m[k] = cfg->real[P_MOMENT][k];
	}
	l->tOff = cfg->real[P_T_OFF][0];
	info->stateCount = 0;
	info->eventCount = 0;
	info->channelCount = 0;
	info->constraintRows = 0;
	return l;
}

static void load_destroy(void *instance)
{
	free(instance);
}

static int load_evaluate(void *instance, const ssEvalContext *ctx)
{
	const ctLoad *l = instance;
	if (ctx->t >= l->tOff)
		return 0;
	ssWrench *w = &ctx->wrenches[l->body];
	ssWrench_AddInertialForceAtPoint(w, &ctx->bodies[l->body], l->f, l->r);
	for (int k = 0; k < 3; ++k)
		w->moment[k] += l->m[k];
	return 0;
}

static int load_breakpoints(void *instance, double *times, int capacity)
{
	const ctLoad *l = instance;
	if (capacity < 1)
		return 0;
	times[0] = l->tOff;
	return 1;
}

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = load_create,
	.destroy = load_destroy,
	.evaluate = load_evaluate,
	.breakpoints = load_breakpoints,
};

static const ssPluginDescriptor kDescriptor = {
	.abiVersion = SS_ABI_VERSION,
	.structSize = sizeof(ssPluginDescriptor),
	.kind = SS_PLUGIN_FORCE,
	.name = "ctest_load",
	.version = "1.0.0",
	.summary = "Test-only constant load: E-frame force at a body point plus a body-frame moment",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 1,
	.model = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
