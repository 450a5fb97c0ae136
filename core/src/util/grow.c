#include "util/grow.h"

#include <limits.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int ssGrow(void *itemsPtr, int *cap, long need, size_t elemSize, int first)
{
	if (need <= *cap) return 0;
	if (need > INT_MAX || elemSize == 0) return -1;
	long c = *cap > 0 ? *cap : (first > 0 ? first : 1);
	while (c < need) c = c > INT_MAX / 2 ? INT_MAX : 2 * c;
	if ((size_t)c > SIZE_MAX / elemSize) return -1;
	void *old;
	memcpy(&old, itemsPtr, sizeof old); /* the caller's T *, read without a type pun */
	void *grown = realloc(old, (size_t)c * elemSize);
	if (!grown) return -1;
	memcpy(itemsPtr, &grown, sizeof grown);
	*cap = (int)c;
	return 0;
}
