/*
 * Deliberately broken plugins for the loader's refusal tests. One source, compiled once per
 * case with -DCASE_<NAME>; each build lands in its own folder.
 */
#include <math.h>
#include <stddef.h>

#include "stagesep/plugin.h"

static void *create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info, char *err, size_t n)
{
	(void)cfg; (void)host; (void)info; (void)err; (void)n;
	static int token;
	return &token;
}
static void destroy(void *p) { (void)p; }
__attribute__((unused)) static int evaluate(void *p, const ssEvalContext *ctx) { (void)p; (void)ctx; return 0; }

#if defined(CASE_DEFAULT)
static const ssParamDef params[] = {
	{
		.name = "stiffness", .type = SS_PARAM_REAL, .unit = "N/m", .defaultValue = -5.0, .minValue = 0.0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "default below its own minimum",
	},
};
#define PARAMS params, 1
#else
#define PARAMS NULL, 0
#endif

static const ssModelVTable vtable = {
	.structSize = sizeof(ssModelVTable),
	.create = create,
	.destroy = destroy,
#if !defined(CASE_NULLCB)
	.evaluate = evaluate,
#endif
};

static const ssPluginDescriptor descriptor = {
#if defined(CASE_ABI)
	.abiVersion = 999u,
#else
	.abiVersion = SS_ABI_VERSION,
#endif
	.structSize = sizeof(ssPluginDescriptor),
	.kind = SS_PLUGIN_MECHANISM,
	.name = PLUGIN_NAME,
	.version = "0.0.1",
	.summary = "broken on purpose",
	.params = PARAMS,
	.maxCopies = 1,
	.model = &vtable,
};

#if defined(CASE_ABISYM)
/* The data symbol of a future major version: the host must refuse the plugin from the symbol
 * alone, before it calls the entry function (which would end the process here). */
#include <stdlib.h>
SS_PLUGIN_EXPORT extern const ssPluginAbi stagesep_plugin_abi;
SS_PLUGIN_EXPORT const ssPluginAbi stagesep_plugin_abi = {SS_ABI_VERSION + 1u, 0u};
SS_PLUGIN_EXPORT const ssPluginDescriptor *stagesep_plugin_entry(void);
SS_PLUGIN_EXPORT const ssPluginDescriptor *stagesep_plugin_entry(void)
{
	abort();
	return &descriptor;
}
#elif !defined(CASE_NOENTRY)
SS_DEFINE_PLUGIN(descriptor)
#else
/* exports something, but not the entry symbol */
SS_PLUGIN_EXPORT const ssPluginDescriptor *some_other_symbol(void);
SS_PLUGIN_EXPORT const ssPluginDescriptor *some_other_symbol(void) { return &descriptor; }
#endif
