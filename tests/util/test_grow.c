/*
 * util/grow.h, the one growing array of the core: the capacity doubles from the first size
 * until the need fits; the contents survive every growth; an impossible size (beyond INT_MAX
 * elements or SIZE_MAX bytes) and a failing allocation leave the array and its capacity as
 * they were and return -1. The allocation failure is made by --wrap=realloc (a counter here
 * decides which call fails), so the check does not depend on the machine's memory.
 */
#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "util/grow.h"

static int failures = 0;
#define CHECK(cond, what)                                                                                            \
	do {                                                                                                             \
		if (!(cond)) {                                                                                               \
			fprintf(stderr, "FAIL %s:%d: %s (%s)\n", __FILE__, __LINE__, what, #cond);                              \
			++failures;                                                                                              \
		}                                                                                                            \
	} while (0)

static int failNextRealloc = 0;
void *__real_realloc(void *p, size_t n);
void *__wrap_realloc(void *p, size_t n);
void *__wrap_realloc(void *p, size_t n)
{
	if (failNextRealloc) {
		failNextRealloc = 0;
		return NULL;
	}
	return __real_realloc(p, n);
}

typedef struct Item {
	int value;
	double pad[3];
} Item;

int main(void)
{
	Item *items = NULL;
	int cap = 0;
	/* 1. growth from the first size by doubling; contents kept */
	for (int n = 0; n < 1000; ++n) {
		if (SS_GROW(items, cap, n + 1L, 8) != 0) {
			CHECK(0, "growth failed");
			break;
		}
		items[n].value = 3 * n + 1;
		CHECK(cap >= n + 1, "capacity holds the need");
		/* the capacity is 8 * 2^k, the smallest such that fits */
		int want = 8;
		while (want < n + 1) want *= 2;
		CHECK(cap == want, "capacity = first size doubled until the need fits");
	}
	int kept = 1;
	for (int n = 0; n < 1000; ++n) kept &= items[n].value == 3 * n + 1;
	CHECK(kept, "contents survive every growth");
	/* 2. a need that already fits changes nothing, and costs no allocation */
	Item *before = items;
	int capBefore = cap;
	failNextRealloc = 1;
	CHECK(SS_GROW(items, cap, 10L, 8) == 0 && items == before && cap == capBefore, "a need that fits: no change");
	failNextRealloc = 0;
	/* 3. a failing allocation: -1, array and capacity unchanged, contents intact */
	failNextRealloc = 1;
	CHECK(SS_GROW(items, cap, cap + 1L, 8) == -1, "a failing realloc is reported");
	CHECK(items == before && cap == capBefore, "a failing realloc leaves the array as it was");
	kept = 1;
	for (int n = 0; n < 1000; ++n) kept &= items[n].value == 3 * n + 1;
	CHECK(kept, "contents intact after the failure");
	/* 4. impossible sizes are refused before any allocation */
	CHECK(SS_GROW(items, cap, (long)INT_MAX + 1, 8) == -1 && cap == capBefore, "beyond INT_MAX elements");
	char *bytes = NULL;
	int bcap = 0;
	CHECK(ssGrow(&bytes, &bcap, 16, SIZE_MAX / 4, 1) == -1 && bytes == NULL && bcap == 0, "beyond SIZE_MAX bytes");
	/* 5. the size_t capacity (byte buffers): the same doubling, the same failure rules */
	unsigned char *buf = NULL;
	size_t scap = 0;
	CHECK(SS_GROW_SIZE(buf, scap, 100000, 65536) == 0 && scap == 131072, "size_t capacity: 65536 doubled once");
	if (buf) memset(buf, 7, scap);
	unsigned char *bufBefore = buf;
	failNextRealloc = 1;
	CHECK(SS_GROW_SIZE(buf, scap, scap + 1, 65536) == -1 && buf == bufBefore && scap == 131072,
	      "size_t capacity: a failing realloc leaves the buffer as it was");
	failNextRealloc = 0;
	CHECK(buf && buf[131071] == 7, "size_t capacity: contents intact after the failure");
	double *wide = NULL;
	size_t wcap = 0;
	CHECK(SS_GROW_SIZE(wide, wcap, SIZE_MAX / 4, 1) == -1 && wide == NULL && wcap == 0, "size_t capacity: beyond SIZE_MAX bytes");
	free(buf);
	free(items);
	printf("%s\n", failures ? "FAILED" : "util_grow: all checks passed");
	return failures ? 1 : 0;
}
