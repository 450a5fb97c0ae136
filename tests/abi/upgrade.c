/*
 * ABI compatibility across a minor version: a plugin built against the frozen ABI 1.0
 * header (tests/abi/abi1_0: no ABI data symbol, a 1.0 descriptor without paramStride, 1.0
 * parameter rows, ctx->bodies indexed with []) loads into today's host and gives the same
 * results as today's build of the same plugin.
 *
 * The 1.0 plugin is the spring plugin as it was at ABI 1.0, renamed spring_abi10. The test
 * runs examples/paper_spring.yaml twice through the tool, once as it is (today's spring) and
 * once with the mechanism's plugin replaced by spring_abi10, and requires history.csv to be
 * identical byte for byte and summary.json to be identical apart from the plugin's name,
 * version and file. Identical is the right tolerance: the same arithmetic on the same inputs
 * in the same order must give the same doubles; any difference means the host read the old
 * plugin's parameters or fed it its bodies wrongly.
 *
 * It also checks `plugins --describe spring_abi10`: the old parameter rows are read with the
 * old stride (a wrong stride garbles every name after the first).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "sstmp.h"

#define WORK SS_BUILD_DIR "/tests/abi/upgrade_work"

static int failures;

static void check(int ok, const char *what)
{
	printf("%s %s\n", ok ? "ok  " : "FAIL", what);
	if (!ok) failures++;
}

static int sh(const char *cmd, char *out, size_t outSize)
{
	FILE *p = popen(cmd, "r");
	if (!p) return -1;
	size_t n = fread(out, 1, outSize - 1, p);
	out[n] = 0;
	int st = pclose(p);
	return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* summary.json without the lines that name the plugin: the only lines allowed to differ */
static char *withoutPluginLines(const char *text)
{
	char *out = malloc(strlen(text) + 1), *o = out;
	for (const char *line = text; out && *line;) {
		const char *end = strchr(line, '\n');
		size_t len = end ? (size_t)(end - line + 1) : strlen(line);
		int skip = (strstr(line, "\"plugin\": ") && (size_t)(strstr(line, "\"plugin\": ") - line) < len) ||
		           (strstr(line, "\"file\": ") && (size_t)(strstr(line, "\"file\": ") - line) < len) ||
		           (strstr(line, "\"version\": ") && (size_t)(strstr(line, "\"version\": ") - line) < len);
		if (!skip) {
			memcpy(o, line, len);
			o += len;
		}
		line += len;
	}
	if (out) *o = 0;
	return out;
}

int main(void)
{
	char cmd[4096], out[65536];
	snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", WORK, WORK);
	if (system(cmd) != 0) {
		printf("FAIL cannot make %s\n", WORK);
		return 1;
	}
	char *yaml = sst_readFile(SS_SOURCE_DIR "/examples/paper_spring.yaml", NULL);
	const char *needle = "  - plugin: spring\n";
	char *at = yaml ? strstr(yaml, needle) : NULL;
	check(at != NULL, "examples/paper_spring.yaml has its spring mechanism");
	if (!at) return 1;
	FILE *f = fopen(WORK "/spring_abi10.yaml", "w");
	if (!f) return 1;
	fprintf(f, "plugin_paths: ['%s']\n%.*s  - plugin: spring_abi10\n%s", SS_ABI10_DIR, (int)(at - yaml), yaml,
	        at + strlen(needle));
	fclose(f);

	snprintf(cmd, sizeof cmd, "cd '%s' && env -u STAGESEP_PLUGIN_PATH '%s' run examples/paper_spring.yaml -o '%s/today' --quiet 2>&1",
	         SS_SOURCE_DIR, SS_TOOL, WORK);
	int st = sh(cmd, out, sizeof out);
	check(st == 0, "paper_spring with today's spring runs");
	if (st) printf("%s\n", out);
	snprintf(cmd, sizeof cmd, "env -u STAGESEP_PLUGIN_PATH '%s' run '%s/spring_abi10.yaml' -o '%s/abi10' --quiet 2>&1",
	         SS_TOOL, WORK, WORK);
	st = sh(cmd, out, sizeof out);
	check(st == 0, "paper_spring with the ABI 1.0 spring runs");
	if (st) printf("%s\n", out);

	size_t na = 0, nb = 0;
	char *ha = sst_readFile(WORK "/today/history.csv", &na), *hb = sst_readFile(WORK "/abi10/history.csv", &nb);
	check(ha && hb && na > 1000 && na == nb && memcmp(ha, hb, na) == 0, "history.csv identical byte for byte");
	char *sa = sst_readFile(WORK "/today/summary.json", NULL), *sb = sst_readFile(WORK "/abi10/summary.json", NULL);
	char *ca = sa ? withoutPluginLines(sa) : NULL, *cb = sb ? withoutPluginLines(sb) : NULL;
	/* the scenario's own hash and path differ (the copy is another file): drop the scenario block too */
	char *pa = ca ? strstr(ca, "\"status\"") : NULL, *pb = cb ? strstr(cb, "\"status\"") : NULL;
	check(pa && pb && strcmp(pa, pb) == 0, "summary.json identical from \"status\" on (plugin name/version/file aside)");
	check(sb && strstr(sb, "\"plugin\": \"spring_abi10\""), "summary.json names the ABI 1.0 plugin");

	snprintf(cmd, sizeof cmd, "env STAGESEP_PLUGIN_PATH='%s' '%s' plugins --describe spring_abi10 2>&1", SS_ABI10_DIR, SS_TOOL);
	st = sh(cmd, out, sizeof out);
	const char *names[] = {"body_a", "body_b", "stiffness", "stroke", "radius", "azimuth", "x_a", "x_b"};
	int all = st == 0;
	for (int i = 0; i < 8; ++i) all = all && strstr(out, names[i]) != NULL;
	check(all && strstr(out, "N/m"), "plugins --describe reads all 8 parameter rows of the 1.0 plugin");
	if (!all) printf("%s\n", out);
	free(yaml);
	free(ha);
	free(hb);
	free(sa);
	free(sb);
	free(ca);
	free(cb);
	if (failures) printf("%d check(s) failed\n", failures);
	return failures ? 1 : 0;
}
