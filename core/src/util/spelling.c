#include "util/spelling.h"

#include <ctype.h>
#include <limits.h>
#include <string.h>

int ssSpelling_Distance(const char *a, const char *b)
{
	size_t la = strlen(a), lb = strlen(b);
	if (la > 64 || lb > 64) return INT_MAX;
	int prev[65], cur[65];
	for (size_t j = 0; j <= lb; ++j) prev[j] = (int)j;
	for (size_t i = 1; i <= la; ++i) {
		cur[0] = (int)i;
		for (size_t j = 1; j <= lb; ++j) {
			int cost = tolower((unsigned char)a[i - 1]) == tolower((unsigned char)b[j - 1]) ? 0 : 1;
			int v = prev[j - 1] + cost;
			if (prev[j] + 1 < v) v = prev[j] + 1;
			if (cur[j - 1] + 1 < v) v = cur[j - 1] + 1;
			cur[j] = v;
		}
		memcpy(prev, cur, sizeof(int) * (lb + 1));
	}
	return prev[lb];
}

const char *ssSpelling_Nearest(const char *word, const char *const *candidates, int n)
{
	const char *best = NULL;
	int bestD = INT_MAX;
	for (int i = 0; i < n; ++i) {
		if (!candidates[i]) continue;
		int d = ssSpelling_Distance(word, candidates[i]);
		if (d < bestD) {
			bestD = d;
			best = candidates[i];
		}
	}
	size_t len = strlen(word);
	int limit = (int)(len / 3) < 2 ? 2 : (int)(len / 3);
	if (!best || bestD > limit || (size_t)bestD >= len) return NULL;
	return best;
}
