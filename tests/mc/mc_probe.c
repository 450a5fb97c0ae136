/*
 * mc_probe: a test force plugin for the Monte Carlo driver. It adds no force. Its REAL
 * parameter `trigger` is dispersed by the test scenario; at its first evaluation the plugin
 * calls abort() when trigger > crash_above, and hangs (sleeps forever) when
 * trigger < hang_below. The test picks the thresholds from the campaign's draws so that
 * exactly one run crashes and exactly one hangs.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "stagesep/plugin.h"

enum { P_TRIGGER, P_CRASH, P_HANG, P_COUNT };

static const ssParamDef kParams[P_COUNT] = {
	[P_TRIGGER] = {
		.name = "trigger", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 0.0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Dispersed test value, 1.",
	},
	[P_CRASH] = {
		.name = "crash_above", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = HUGE_VAL, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "abort() when trigger exceeds this, 1.",
	},
	[P_HANG] = {
		.name = "hang_below", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = -HUGE_VAL, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "Sleep forever when trigger is below this, 1.",
	},
};

typedef struct Probe {
	double trigger, crash, hang;
} Probe;

static void *probe_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info, char *err,
                          size_t errSize)
{
	(void)host;
	(void)err;
	(void)errSize;
	Probe *p = calloc(1, sizeof *p);
	if (!p) return NULL;
	p->trigger = cfg->real[P_TRIGGER][0];
	p->crash = cfg->real[P_CRASH][0];
	p->hang = cfg->real[P_HANG][0];
	info->stateCount = 0;
	info->eventCount = 0;
	info->channelCount = 0;
	info->constraintRows = 0;
	return p;
}

static void probe_destroy(void *instance) { free(instance); }

static int probe_evaluate(void *instance, const ssEvalContext *ctx)
{
	(void)ctx;
	const Probe *p = instance;
	if (p->trigger > p->crash) abort();
	if (p->trigger < p->hang)
		for (;;) {
			struct timespec ts = {1, 0};
			nanosleep(&ts, NULL);
		}
	return 0;
}

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = probe_create,
	.destroy = probe_destroy,
	.evaluate = probe_evaluate,
};

static const ssPluginDescriptor kDescriptor = {
	.abiVersion = SS_ABI_VERSION,
	.structSize = sizeof(ssPluginDescriptor),
	.kind = SS_PLUGIN_FORCE,
	.name = "mc_probe",
	.version = "1.0.0",
	.summary = "Test plugin: crashes or hangs for chosen values of a dispersed parameter",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 1,
	.model = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
