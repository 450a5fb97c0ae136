#include "util/hash.h"

#include <ctype.h>
#include <string.h>

uint64_t ssHash_Fnv1a64(uint64_t h, const void *bytes, size_t n)
{
	const unsigned char *b = bytes;
	for (size_t i = 0; i < n; ++i) {
		h ^= b[i];
		h *= 0x100000001b3ull;
	}
	return h;
}

/* Length of path without a trailing "[digits]" copy suffix. */
static size_t pathStem(const char *path)
{
	size_t n = strlen(path);
	if (n > 2 && path[n - 1] == ']') {
		size_t i = n - 1;
		while (i > 0 && isdigit((unsigned char)path[i - 1])) --i;
		if (i > 0 && i < n - 1 && path[i - 1] == '[') return i - 1;
	}
	return n;
}

uint64_t ssStreamId_Parameter(const char *recordPath)
{
	return ssHash_Fnv1a64(SS_FNV1A64_BASIS, recordPath, pathStem(recordPath));
}

uint64_t ssStreamId_Group(const char *group)
{
	uint64_t h = ssHash_Fnv1a64(SS_FNV1A64_BASIS, "group:", 6);
	return ssHash_Fnv1a64(h, group, strlen(group));
}
