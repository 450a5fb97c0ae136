/*
 * Test plugins of tests/scenario (not installed): built twice, as sstest_mech.so
 * (SSTEST_FORCE undefined) and sstest_force.so, so the parser tests do not depend on the
 * real plugins' parameter tables. One parameter of every type and flag.
 */
#include <math.h>
#include <stdlib.h>

#include "stagesep/plugin.h"

static void *create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info, char *err,
                    size_t errSize)
{
	(void)cfg;
	(void)host;
	(void)err;
	(void)errSize;
	info->stateCount = 0;
	info->channelCount = 0;
	return malloc(1);
}

static void destroy(void *instance) { free(instance); }

static int evaluate(void *instance, const ssEvalContext *ctx)
{
	(void)instance;
	(void)ctx;
	return 0;
}

static const ssModelVTable vtable = {
	.structSize = sizeof(ssModelVTable), .create = create, .destroy = destroy, .evaluate = evaluate};

#ifndef SSTEST_FORCE
static const ssParamDef params[] = {
	{"body_a", SS_PARAM_BODY, "1", 0, -HUGE_VAL, HUGE_VAL, SS_PARAM_REQUIRED | SS_PARAM_NO_DISPERSION,
	 "Body the mechanism is fixed to.", NULL},
	{"body_b", SS_PARAM_BODY, "1", 0, -HUGE_VAL, HUGE_VAL, SS_PARAM_NO_DISPERSION, "Body it pushes.", "upper"},
	{"stiffness", SS_PARAM_REAL, "N/m", 0, 0, HUGE_VAL, SS_PARAM_REQUIRED | SS_PARAM_PER_COPY,
	 "Spring rate of each copy, N/m.", NULL},
	{"stroke", SS_PARAM_REAL, "m", 0.05, 0, 1, 0, "Free stroke, m.", NULL},
	{"azimuth", SS_PARAM_REAL, "rad", 0, -HUGE_VAL, HUGE_VAL, SS_PARAM_AZIMUTH, "Azimuth of each copy, rad.", NULL},
	{"point", SS_PARAM_VECTOR3, "m", 0, -HUGE_VAL, HUGE_VAL, 0, "Attachment point in body_a's frame, m.", NULL},
	{"offsets", SS_PARAM_VECTOR3, "m", 0, -HUGE_VAL, HUGE_VAL, SS_PARAM_PER_COPY, "Offset of each copy, m.", NULL},
	{"mode", SS_PARAM_STRING, NULL, 0, -HUGE_VAL, HUGE_VAL, 0, "Force law.", "linear"},
	{"enabled", SS_PARAM_BOOL, "1", 1, 0, 1, 0, "Whether it acts.", NULL},
	{"order", SS_PARAM_INT, "1", 2, 1, 5, 0, "Polynomial order.", NULL},
	{"profile", SS_PARAM_TABLE, "s;N", 0, -HUGE_VAL, HUGE_VAL, 0, "Force against time (s, N).", NULL},
	{"layout", SS_PARAM_REAL, "1", 1, 0, 10, SS_PARAM_NO_DISPERSION, "A structural choice.", NULL},
	{"delay", SS_PARAM_REAL, "s", 0, 0, 1, SS_PARAM_PER_COPY, "Firing delay of each copy, s.", NULL},
};
static const ssPluginDescriptor descriptor = {
	.abiVersion = SS_ABI_VERSION,
	.structSize = sizeof(ssPluginDescriptor),
	.kind = SS_PLUGIN_MECHANISM,
	.name = "sstest_mech",
	.version = "0.0.1",
	.summary = "Test mechanism with one parameter of every type",
	.params = params,
	.paramCount = (int)(sizeof params / sizeof params[0]),
	.maxCopies = 8,
	.model = &vtable,
};
#else
static const ssParamDef params[] = {
	{"g", SS_PARAM_VECTOR3, "m/s^2", 0, -HUGE_VAL, HUGE_VAL, 0, "Gravity in E, m/s^2.", NULL},
};
static const ssPluginDescriptor descriptor = {
	.abiVersion = SS_ABI_VERSION,
	.structSize = sizeof(ssPluginDescriptor),
	.kind = SS_PLUGIN_FORCE,
	.name = "sstest_force",
	.version = "0.0.1",
	.summary = "Test force",
	.params = params,
	.paramCount = 1,
	.maxCopies = 1,
	.model = &vtable,
};
#endif

SS_DEFINE_PLUGIN(descriptor)
