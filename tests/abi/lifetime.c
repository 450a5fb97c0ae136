/*
 * Lifetime of the registry's plugin records (issue 14, "registry-owned descriptors"):
 *  1. a record handed out by ssRegistry_Find stays at its address when many more plugins
 *     load (the records used to live in one array that realloc moved: a scenario's
 *     ssPluginUse.plugin then pointed into freed memory); checked by address, so this fails
 *     in any build, not only under ASan;
 *  2. a scenario keeps its registry alive: the caller's ssRegistry_Destroy before
 *     ssScenario_Destroy leaves every plugin use valid (the heap is scribbled over in between,
 *     so a freed descriptor would no longer say "spring"), a run still works and gives the same
 *     final state as with the registry alive, bit for bit; ASan (the lead's sanitizer build)
 *     catches any read of freed memory on this path;
 *  3. two scenarios on one registry, destroyed in either order around the registry.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plugin/registry.h"
#include "scenario/scenario.h"
#include "sim/sim.h"

static int failures;

static void check(int ok, const char *what)
{
	printf("%s %s\n", ok ? "ok  " : "FAIL", what);
	if (!ok) failures++;
}

static const char *kScenario =
	"name: lifetime\n"
	"time: {end: 0.05 s, output_step: 0.01 s}\n"
	"bodies:\n"
	"  - {name: lower, mass: 100 kg, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2}}\n"
	"  - {name: upper, mass: 10 kg, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2},\n"
	"     initial: {position: [1 m, 0, 0]}}\n"
	"mechanisms:\n"
	"  - {plugin: spring, body_a: lower, body_b: upper, stiffness: 1000 N/m, stroke: 0.01 m}\n";

static ssScenario *load(ssRegistry *reg)
{
	ssDiag d;
	ssDiag_Init(&d);
	ssScenario *s = ssLoadScenarioText(kScenario, strlen(kScenario), SS_BUILD_DIR "/tests/abi/lifetime.yaml", reg,
	                                   NULL, &d);
	if (!s) ssDiag_Print(&d, stdout);
	ssDiag_Free(&d);
	return s;
}

/* Allocations of the sizes the registry frees, filled with a pattern: freed records and
 * descriptors would be handed out again here and overwritten. */
static void scribble(void)
{
	enum { N = 4096 };
	static void *blocks[N];
	for (int i = 0; i < N; ++i) {
		size_t size = 16 + (size_t)(i % 64) * 16;
		blocks[i] = malloc(size);
		if (blocks[i]) memset(blocks[i], 0x5a, size);
	}
	for (int i = 0; i < N; ++i) free(blocks[i]);
}

static int finalState(const ssScenario *s, double out6[6])
{
	ssRunOptions opt = ssDefaultRunOptions();
	ssRunOutcome o;
	memset(&o, 0, sizeof o);
	ssDiag d;
	ssDiag_Init(&d);
	int rc = ssSimulate(s, &opt, NULL, &o, &d);
	if (rc != 0) ssDiag_Print(&d, stdout);
	ssDiag_Free(&d);
	if (rc != 0 || o.status != SS_RUN_OK) return -1;
	for (int k = 0; k < 3; ++k) {
		out6[k] = o.final[1].position[k];
		out6[3 + k] = o.final[1].velocity[k];
	}
	return 0;
}

int main(void)
{
	/* 1. addresses stay put while 20 plugins load (more than any initial capacity) */
	ssRegistry *reg = ssCreateRegistry(0);
	if (!reg) return 1;
	ssRegistry_AddFolder(reg, SS_PLUGIN_DIR);
	ssRegistry_AddFolder(reg, SS_CHECK_DIR);
	ssDiag d;
	ssDiag_Init(&d);
	const ssLoadedPlugin *spring = ssRegistry_Find(reg, "spring", &d);
	check(spring && !strcmp(spring->desc->name, "spring"), "spring found");
	int loaded = ssRegistry_LoadAll(reg, &d);
	ssDiag_Free(&d);
	char what[160];
	snprintf(what, sizeof what, "the registry holds %d plugins (LoadAll: %d; more than 16 are needed to test growth)",
	         ssRegistry_Count(reg), loaded);
	check(ssRegistry_Count(reg) > 16, what);
	check(spring && ssRegistry_Find(reg, "spring", NULL) == spring,
	      "the record of spring is where it was after the others loaded");
	check(spring && !strcmp(spring->desc->name, "spring") && spring->desc->paramCount > 0,
	      "and its descriptor still reads 'spring'");
	check(ssRegistry_At(reg, ssRegistry_Count(reg)) == NULL && ssRegistry_At(reg, -1) == NULL,
	      "ssRegistry_At outside the list is NULL");
	ssRegistry_Destroy(reg);

	/* 2. the scenario outlives the caller's reference */
	double alive[6], orphan[6];
	reg = ssCreateRegistry(0);
	ssRegistry_AddFolder(reg, SS_PLUGIN_DIR);
	ssScenario *s = load(reg);
	check(s != NULL, "scenario loads");
	if (!s) return 1;
	check(finalState(s, alive) == 0, "run with the registry alive");
	ssScenario_Destroy(s);
	s = load(reg);
	if (!s) return 1;
	ssRegistry_Destroy(reg); /* the caller's reference: the scenario still holds one */
	scribble();
	check(!strcmp(s->models[0].plugin->desc->name, "spring") && s->models[0].plugin->desc->model != NULL,
	      "after ssRegistry_Destroy the scenario's plugin use still reads 'spring'");
	check(finalState(s, orphan) == 0 && !memcmp(alive, orphan, sizeof alive),
	      "a run after ssRegistry_Destroy gives the same final state bit for bit");
	ssScenario_Destroy(s); /* frees the registry: ASan reports a leak if it did not */

	/* 3. two scenarios, the registry released between their destroys, in both orders */
	for (int order = 0; order < 2; ++order) {
		reg = ssCreateRegistry(0);
		ssRegistry_AddFolder(reg, SS_PLUGIN_DIR);
		ssScenario *a = load(reg), *b = load(reg);
		check(a && b, "two scenarios on one registry");
		ssRegistry_Destroy(reg);
		ssScenario_Destroy(order ? b : a);
		scribble();
		ssScenario *left = order ? a : b;
		check(left && !strcmp(left->models[0].plugin->desc->name, "spring"),
		      order ? "first scenario valid after the second and the registry went"
		            : "second scenario valid after the first and the registry went");
		ssScenario_Destroy(left);
	}
	printf("%s\n", failures ? "FAILED" : "all ok");
	return failures ? 1 : 0;
}
