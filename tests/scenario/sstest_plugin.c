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
	{
		.name = "body_a", .type = SS_PARAM_BODY, .unit = "1", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED | SS_PARAM_NO_DISPERSION,
		.doc = "Body the mechanism is fixed to.",
	},
	{
		.name = "body_b", .type = SS_PARAM_BODY, .unit = "1", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "Body it pushes.",
		.defaultText = "upper",
	},
	{
		.name = "stiffness", .type = SS_PARAM_REAL, .unit = "N/m", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED | SS_PARAM_PER_COPY,
		.doc = "Spring rate of each copy, N/m.",
	},
	{
		.name = "stroke", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0.05, .minValue = 0, .maxValue = 1,
		.flags = 0,
		.doc = "Free stroke, m.",
	},
	{
		.name = "azimuth", .type = SS_PARAM_REAL, .unit = "rad", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_AZIMUTH,
		.doc = "Azimuth of each copy, rad.",
	},
	{
		.name = "point", .type = SS_PARAM_VECTOR3, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Attachment point in body_a's frame, m.",
	},
	{
		.name = "offsets", .type = SS_PARAM_VECTOR3, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Offset of each copy, m.",
	},
	{
		.name = "mode", .type = SS_PARAM_STRING, .unit = "1", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Force law.",
		.defaultText = "linear",
	},
	{
		.name = "enabled", .type = SS_PARAM_BOOL, .unit = "1", .defaultValue = 1, .minValue = 0, .maxValue = 1,
		.flags = 0,
		.doc = "Whether it acts.",
	},
	{
		.name = "order", .type = SS_PARAM_INT, .unit = "1", .defaultValue = 2, .minValue = 1, .maxValue = 5,
		.flags = 0,
		.doc = "Polynomial order.",
	},
	{
		.name = "profile", .type = SS_PARAM_TABLE, .unit = "s;N", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Force against time (s, N).",
	},
	{
		.name = "layout", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 1, .minValue = 0, .maxValue = 10,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "A structural choice.",
	},
	{
		.name = "delay", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0, .minValue = 0, .maxValue = 1,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Firing delay of each copy, s.",
	},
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
	{
		.name = "g", .type = SS_PARAM_VECTOR3, .unit = "m/s^2", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Gravity in E, m/s^2.",
	},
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
