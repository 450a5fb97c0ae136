/*
 * One error policy (issue 14) in the plugin registry: every allocation it makes fails in
 * turn (malloc, calloc and realloc are wrapped at link time, -Wl,--wrap: the wrappers fail
 * the chosen call and pass every other one to the real allocator), while a registry is
 * created, given a folder, asked for spring, made to load every plugin of the folder and
 * asked for rk4. Each time: no crash (the registry dereferenced unchecked strdup and malloc
 * results), and an operation that could not be done says so (AddFolder -1, an error in the
 * diagnostics, or no registry at all) instead of looking like a plugin that is not there.
 * With no failure injected everything is found. ASan (the lead's sanitizer run) also sees
 * that the failure paths free what they took.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plugin/registry.h"

void *__real_malloc(size_t size);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t size);
void *__wrap_malloc(size_t size);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t size);

static long failAt = -1, calls;

static int failNow(void)
{
	if (failAt < 0) return 0;
	return calls++ == failAt;
}

void *__wrap_malloc(size_t size) { return failNow() ? NULL : __real_malloc(size); }
void *__wrap_calloc(size_t n, size_t size) { return failNow() ? NULL : __real_calloc(n, size); }
void *__wrap_realloc(void *p, size_t size) { return failNow() ? NULL : __real_realloc(p, size); }

static int failures;
static int expected = -1; /* the plugins of the folder, from the pass with memory to spare */

static void check(int ok, long n, const char *what)
{
	if (ok) return;
	printf("FAIL allocation %ld failing: %s\n", n, what);
	failures++;
}

/* One pass; returns 1 when everything was found (spring, rk4, every plugin of the folder). */
static int pass(long n)
{
	calls = 0;
	failAt = n;
	ssDiag d;
	ssDiag_Init(&d);
	int all = 0;
	ssRegistry *reg = ssCreateRegistry(0);
	if (reg) {
		int added = ssRegistry_AddFolder(reg, SS_PLUGIN_DIR) == 0;
		const ssLoadedPlugin *spring = ssRegistry_Find(reg, "spring", &d);
		int errorsBefore = ssDiag_HasErrors(&d);
		check(spring || !added || errorsBefore, n, "spring not found and nothing said why");
		if (spring) check(!strcmp(spring->desc->name, "spring"), n, "the record found is not spring's");
		int loaded = ssRegistry_LoadAll(reg, &d);
		(void)loaded;
		const ssLoadedPlugin *rk4 = ssRegistry_Find(reg, "rk4", &d);
		check(rk4 || !added || ssDiag_HasErrors(&d), n, "rk4 not found and nothing said why");
		if (rk4) check(!strcmp(rk4->desc->name, "rk4") && rk4->desc->integrator, n, "the record found is not rk4's");
		if (expected < 0 && n < 0) expected = ssRegistry_Count(reg);
		check(ssRegistry_Count(reg) == expected || !added || ssDiag_HasErrors(&d), n,
		      "fewer plugins than the folder holds and nothing said why");
		all = added && spring && rk4 && ssRegistry_Count(reg) == expected && expected >= 15 && !ssDiag_HasErrors(&d);
		ssRegistry_Destroy(reg);
	}
	failAt = -1;
	ssDiag_Free(&d);
	return all;
}

int main(void)
{
	if (!pass(-1)) {
		printf("FAIL with memory to spare: not every plugin was found\n");
		return 1;
	}
	long n, made = 0;
	for (n = 0; n < 100000; ++n) {
		pass(n);
		made = calls;
		if (n >= made) break; /* allocation n was never reached: each one has failed once */
	}
	printf("%s each of the %ld allocations of the sequence failed in turn: %d problems\n", failures ? "FAIL" : "ok  ",
	       n, failures);
	return failures ? 1 : 0;
}
