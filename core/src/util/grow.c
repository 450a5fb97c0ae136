#include "util/grow.h"

#include <limits.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* The doubling and the reallocation for both capacity types: the new capacity (>= need,
 * <= limit) in *newCap, or -1 (nothing changed) when it cannot be had. */
static int growTo(void *itemsPtr, size_t cap, size_t need, size_t elemSize, size_t first, size_t limit,
                  size_t *newCap)
{
	if (need > limit || elemSize == 0) return -1;
	size_t c = cap > 0 ? cap : (first > 0 ? first : 1);
	while (c < need) c = c > limit / 2 ? limit : 2 * c;
	if (c > SIZE_MAX / elemSize) return -1;
	void *old;
	memcpy(&old, itemsPtr, sizeof old); /* the caller's T *, read without a type pun */
	void *grown = realloc(old, c * elemSize);
	if (!grown) return -1;
	memcpy(itemsPtr, &grown, sizeof grown);
	*newCap = c;
	return 0;
}

int ssGrow(void *itemsPtr, int *cap, long need, size_t elemSize, int first)
{
	if (need <= *cap) return 0;
	size_t c;
	if (growTo(itemsPtr, *cap > 0 ? (size_t)*cap : 0, (size_t)need, elemSize, first > 0 ? (size_t)first : 1,
	           INT_MAX, &c) != 0)
		return -1;
	*cap = (int)c;
	return 0;
}

int ssGrowSize(void *itemsPtr, size_t *cap, size_t need, size_t elemSize, size_t first)
{
	if (need <= *cap) return 0;
	return growTo(itemsPtr, *cap, need, elemSize, first, SIZE_MAX, cap);
}
