#include "util/csvfields.h"

#include <string.h>

static int isSeparator(const char *seps, char c) { return c && strchr(seps, c) != NULL; }

int ssCsv_SplitFields(char *line, const char *seps, int flags, char **fields, int maxFields)
{
	const int merge = (flags & SS_CSV_MERGE_SEPARATORS) != 0;
	int n = 0;
	char *p = line;
	if (merge) {
		while (isSeparator(seps, *p)) ++p;
		if (!*p) return 0;
	}
	for (;;) {
		char *start = p, *end;
		if ((flags & SS_CSV_QUOTED) && *p == '"') {
			/* unquoted in place: out trails p, so the field's text moves left over its quotes */
			char *out = p++;
			while (*p) {
				if (*p == '"' && p[1] == '"') {
					if (fields) *out = '"';
					++out;
					p += 2;
				} else if (*p == '"') {
					++p;
					break;
				} else {
					if (fields) *out = *p;
					++out;
					++p;
				}
			}
			/* whatever follows the closing quote up to the separator is dropped */
			while (*p && !isSeparator(seps, *p)) ++p;
			end = out;
		} else {
			while (*p && !isSeparator(seps, *p)) ++p;
			end = p;
		}
		char sep = *p;
		if (fields) {
			*end = '\0';
			if (n < maxFields) fields[n] = start;
		}
		++n;
		if (!sep) break;
		++p;
		if (merge) {
			while (isSeparator(seps, *p)) ++p;
			if (!*p) break;
		}
	}
	return n;
}
