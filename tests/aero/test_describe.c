/*
 * `stagesep plugins --describe aero` states the true defaults of ref_span and ref_chord: when
 * they are not given the plugin uses ref_length (aero.c create), so the description must say
 * so and not print the descriptor's unused defaultValue 0 (a reader would take 0 m for the
 * moment arms). A given 0 means ref_length too (aero.c create).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../common/sstest.h"

/* the line of `name` in the description (up to its newline), or "" */
static void lineOf(const char *text, const char *name, char *line, size_t size)
{
	line[0] = 0;
	for (const char *p = strstr(text, name); p; p = strstr(p + 1, name)) {
		if (p != text && p[-1] != ' ' && p[-1] != '\n') continue;
		const char *end = strchr(p, '\n');
		size_t n = end ? (size_t)(end - p) : strlen(p);
		if (n >= size) n = size - 1;
		memcpy(line, p, n);
		line[n] = 0;
		return;
	}
}

int main(void)
{
	char *out = NULL;
	int rc = sst_runTool(60, "plugins --describe aero", &out);
	sst_check(rc == 0, "plugins --describe aero exits 0", out);
	static const char *const names[2] = {"ref_span", "ref_chord"};
	for (int i = 0; i < 2; ++i) {
		char line[512], what[640]; /* room for the whole line: -Wformat-truncation in the Debug build */
		lineOf(out, names[i], line, sizeof line);
		snprintf(what, sizeof what, "%s: listed", names[i]);
		sst_check(line[0] != 0, what, out);
		snprintf(what, sizeof what, "%s: 'default ref_length' (got: %s)", names[i], line);
		sst_check(strstr(line, "default ref_length") != NULL, what, out);
		snprintf(what, sizeof what, "%s: no 'default 0'", names[i]);
		sst_check(strstr(line, "default 0") == NULL, what, out);
	}
	free(out);
	if (!sst_failures) printf("aero describe: all checks passed\n");
	return sst_finish(sst_failures);
}
