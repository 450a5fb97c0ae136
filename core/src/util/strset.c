#include "util/strset.h"

#include "util/hash.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static uint64_t hashText(const char *s) { return ssHash_Fnv1a64(SS_FNV1A64_BASIS, s, strlen(s)); }

static size_t slotOf(const ssStrSetSlot *slots, size_t cap, const char *s)
{
	size_t i = (size_t)hashText(s) & (cap - 1);
	while (slots[i].text && strcmp(slots[i].text, s) != 0) i = (i + 1) & (cap - 1);
	return i;
}

int ssStrSet_Contains(const ssStrSet *set, const char *s)
{
	return set->cap && set->slots[slotOf(set->slots, set->cap, s)].text != NULL;
}

/* The slot of s, inserted when absent (*added = 1); NULL out of memory. */
static ssStrSetSlot *insert(ssStrSet *set, const char *s, int *added)
{
	*added = 0;
	if (2 * (set->count + 1) > set->cap) {
		size_t cap = set->cap ? 2 * set->cap : 32;
		ssStrSetSlot *slots = calloc(cap, sizeof *slots);
		if (!slots) return NULL;
		for (size_t i = 0; i < set->cap; ++i)
			if (set->slots[i].text) slots[slotOf(slots, cap, set->slots[i].text)] = set->slots[i];
		free(set->slots);
		set->slots = slots;
		set->cap = cap;
	}
	ssStrSetSlot *slot = &set->slots[slotOf(set->slots, set->cap, s)];
	if (slot->text) return slot;
	slot->text = strdup(s);
	if (!slot->text) return NULL;
	slot->value = 0;
	set->count++;
	*added = 1;
	return slot;
}

int ssStrSet_Add(ssStrSet *set, const char *s)
{
	int added;
	return insert(set, s, &added) ? added : -1;
}

long *ssStrSet_Value(ssStrSet *set, const char *s)
{
	int added;
	ssStrSetSlot *slot = insert(set, s, &added);
	return slot ? &slot->value : NULL;
}

void ssStrSet_Free(ssStrSet *set)
{
	for (size_t i = 0; i < set->cap; ++i) free(set->slots[i].text);
	free(set->slots);
	memset(set, 0, sizeof *set);
}
