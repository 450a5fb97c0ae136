/*
 * The tool end to end: every command answers --help with status 0; --version; exit status 2
 * for bad options and files; `run --sample I --seed S` reproduces row I of a campaign's
 * runs.csv byte for byte (the replay promise of issue 5); a failed requirement gives 1.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sstmp.h"

static int failures;

static int sh(const char *cmd, char *out, size_t outSize)
{
	FILE *p = popen(cmd, "r");
	if (!p) return -1;
	size_t n = out ? fread(out, 1, outSize - 1, p) : 0;
	if (out) out[n] = 0;
	char sink[4096];
	while (fread(sink, 1, sizeof sink, p) > 0) {
	}
	int st = pclose(p);
	return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void expect(const char *what, int got, int want)
{
	printf("%s %s: exit %d (want %d)\n", got == want ? "ok  " : "FAIL", what, got, want);
	if (got != want) failures++;
}

static char *readLine(const char *path, int lineNo)
{
	FILE *fp = fopen(path, "r");
	if (!fp) return NULL;
	static char line[1 << 16];
	char *r = NULL;
	for (int i = 0; i <= lineNo && (r = fgets(line, sizeof line, fp)); ++i) {
	}
	fclose(fp);
	return r ? strdup(r) : NULL;
}

int main(void)
{
	char cmd[4096], out[1 << 14];
	const char *cmds[] = {"run", "mc", "compare", "validate", "plugins", "schema", "plot"};
	for (size_t i = 0; i < sizeof cmds / sizeof *cmds; ++i) {
		snprintf(cmd, sizeof cmd, "'%s' %s --help 2>&1", SS_TOOL, cmds[i]);
		int st = sh(cmd, out, sizeof out);
		char what[64];
		snprintf(what, sizeof what, "%s --help", cmds[i]);
		expect(what, st, 0);
		if (!strstr(out, "usage")) {
			printf("FAIL %s --help prints no usage\n", cmds[i]);
			failures++;
		}
	}
	snprintf(cmd, sizeof cmd, "'%s' --version", SS_TOOL);
	expect("--version", sh(cmd, out, sizeof out), 0);
	if (!strstr(out, "stagesep ")) failures++;
	snprintf(cmd, sizeof cmd, "'%s' run --bogus 2>&1", SS_TOOL);
	expect("run with an unknown option", sh(cmd, out, sizeof out), 2);
	snprintf(cmd, sizeof cmd, "'%s' run /nonexistent/file.yaml 2>&1", SS_TOOL);
	expect("run on a missing file", sh(cmd, out, sizeof out), 2);
	if (!strstr(out, "/nonexistent/file.yaml")) {
		printf("FAIL the message does not name the file: %s\n", out);
		failures++;
	}
	snprintf(cmd, sizeof cmd, "'%s' frobnicate 2>&1", SS_TOOL);
	expect("unknown command", sh(cmd, out, sizeof out), 2);

	/* replay: a small dispersed spring separation */
	const char *dir = sst_mkdtemp("replay_");
	char scen[512];
	snprintf(scen, sizeof scen, "%s/mini.yaml", dir);
	FILE *fp = fopen(scen, "w");
	if (!fp) {
		perror(scen);
		return 1;
	}
	fputs("name: mini\n"
	      "time: {end: 0.3 s, output_step: 10 ms}\n"
	      "bodies:\n"
	      "  - {name: lower, mass: {nominal: 2000 kg, tol: 20 kg}, inertia: {Ix: 2500, Iy: 25000, Iz: 25000}}\n"
	      "  - {name: upper, mass: 500 kg, inertia: {Ix: 50, Iy: 200, Iz: 200}, initial: {position: [3, 0, 0]}}\n"
	      "mechanisms:\n"
	      "  - {plugin: spring, body_a: lower, body_b: upper, count: 4, radius: 0.5 m,\n"
	      "     stiffness: {nominal: 22500, tol: 5 %, dist: uniform}, stroke: 5 cm}\n"
	      "requirements:\n"
	      "  - {name: far, min_distance: 100 m, at: 0.3 s}\n",
	      fp);
	if (fclose(fp) != 0) {
		perror(scen);
		return 1;
	}
	snprintf(cmd, sizeof cmd, "'%s' mc '%s' -n 5 --seed 11 -j 2 -o '%s/mc' 2>&1", SS_TOOL, scen, dir);
	/* the requirement (100 m apart after 0.3 s) cannot be met: exit 1 */
	expect("mc with an unmet requirement", sh(cmd, out, sizeof out), 1);
	for (int i = 0; i < 5; i += 2) {
		snprintf(cmd, sizeof cmd, "'%s' run '%s' --sample %d --seed 11 --runs 5 -q -o '%s/s%d' 2>&1", SS_TOOL, scen, i, dir,
		         i);
		expect("run --sample with an unmet requirement", sh(cmd, out, sizeof out), 1);
		char runs[600], sample[600];
		snprintf(runs, sizeof runs, "%s/mc/runs.csv", dir);
		snprintf(sample, sizeof sample, "%s/s%d/sample.csv", dir, i);
		char *a = readLine(runs, 1 + i), *b = readLine(sample, 1), *ha = readLine(runs, 0), *hb = readLine(sample, 0);
		int same = a && b && !strcmp(a, b) && ha && hb && !strcmp(ha, hb);
		printf("%s run --sample %d equals runs.csv row %d byte for byte\n", same ? "ok  " : "FAIL", i, i);
		if (!same) {
			printf("  campaign: %s  replay:   %s\n", a ? a : "(none)", b ? b : "(none)");
			failures++;
		}
		free(a);
		free(b);
		free(ha);
		free(hb);
	}
	return sst_finish(failures);
}
