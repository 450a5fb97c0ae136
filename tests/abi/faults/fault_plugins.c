/*
 * Faulty mechanism plugins for the single-run containment tests (tests/abi/faults.c). One
 * source, compiled once per case with -DCASE_<NAME>; each behaves as a plain mechanism with
 * no force until t >= at, then misbehaves:
 *   SEGV  writes through a NULL pointer      ABORT calls abort()
 *   EXIT  calls exit(0)                      LOOP  never returns
 *   NAN   returns a non-finite axial force on `body`
 *   FLAKY calls abort() only when $SS_FAULT_FLAKY is set (a campaign with failed runs that
 *         heal when run again), and sleeps $SS_FAULT_SLOW milliseconds per run (a
 *         campaign slow enough to be caught running)
 *   MARKER never misbehaves, but its start-up code (a constructor, run by dlopen) creates
 *          the file named by $SS_FAULT_MARKER: proof of which files the loader opened.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "stagesep/plugin.h"

enum { P_BODY, P_AT, P_COUNT };

static const ssParamDef kParams[P_COUNT] = {
	[P_BODY] = {
		.name = "body", .type = SS_PARAM_BODY, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_REQUIRED | SS_PARAM_NO_DISPERSION,
		.doc = "Body the fault acts on.",
	},
	[P_AT] = {
		.name = "at", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0.05, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Time the fault starts, s.",
	},
};

typedef struct Fault {
	int body;
	double at;
} Fault;

static void *fault_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info, char *err,
                          size_t errSize)
{
	(void)host;
	Fault *f = calloc(1, sizeof *f);
	if (!f) {
		snprintf(err, errSize, "out of memory");
		return NULL;
	}
	f->body = (int)cfg->real[P_BODY][0];
	f->at = cfg->real[P_AT][0];
	info->stateCount = 0;
#if defined(CASE_FLAKY)
	const char *slow = getenv("SS_FAULT_SLOW"); /* milliseconds per run */
	if (slow) {
		long ms = strtol(slow, NULL, 10);
		struct timespec ts = {ms / 1000, (ms % 1000) * 1000 * 1000};
		nanosleep(&ts, NULL);
	}
#endif
	return f;
}

static void fault_destroy(void *instance) { free(instance); }

#if defined(CASE_LOOP)
static volatile unsigned long spins;
#endif

static int fault_evaluate(void *instance, const ssEvalContext *ctx)
{
	const Fault *f = instance;
	if (ctx->t < f->at) return 0;
#if defined(CASE_SEGV)
	/* an unmapped address that is not NULL: a real segfault, also in a UBSan build (which
	 * would report a NULL store itself) */
	volatile uintptr_t nowhere = 64;
	*(volatile int *)nowhere = 1;
#elif defined(CASE_ABORT)
	abort();
#elif defined(CASE_EXIT)
	exit(0);
#elif defined(CASE_LOOP)
	for (;;) spins++;
#elif defined(CASE_FLAKY)
	if (getenv("SS_FAULT_FLAKY")) abort();
#elif defined(CASE_NAN)
	ctx->wrenches[f->body].force[0] += NAN;
#endif
	return 0;
}

#if defined(CASE_MARKER)
__attribute__((constructor)) static void leaveMarker(void)
{
	const char *path = getenv("SS_FAULT_MARKER");
	if (!path) return;
	FILE *fp = fopen(path, "w");
	if (fp) {
		fputs("the marker plugin's start-up code ran\n", fp);
		fclose(fp);
	}
}
#endif

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = fault_create,
	.destroy = fault_destroy,
	.evaluate = fault_evaluate,
};

static const ssPluginDescriptor kDescriptor = {
	.abiVersion = SS_ABI_VERSION,
	.structSize = sizeof(ssPluginDescriptor),
	.kind = SS_PLUGIN_MECHANISM,
	.name = PLUGIN_NAME,
	.version = "0.0.1",
	.summary = "faulty on purpose (tests/abi)",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 1,
	.model = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
