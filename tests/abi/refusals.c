/*
 * Every refusal of the plugin loader, through the tool: a scenario naming a plugin from a
 * folder holding one broken shared object. Each must end with exit status 2 and a message
 * that names the file and the reason.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "sstmp.h"

static int failures;

/* Writes the scenario into the test's folder (sstmp.h) and runs the tool on it (never a
 * fixed /tmp name: two test runs must not collide). */
static int runTool(const char *scenarioText, char *output, size_t outSize)
{
	char *path = sst_mkstemp("refusal_", ".yaml");
	FILE *fp = fopen(path, "w");
	if (!fp || fputs(scenarioText, fp) < 0 || fclose(fp) != 0) {
		fprintf(stderr, "FAIL cannot write the scenario %s\n", path);
		exit(1);
	}
	char cmd[2048];
	snprintf(cmd, sizeof cmd, "env -u STAGESEP_PLUGIN_PATH '%s' run '%s' -o '%s.out' 2>&1", SS_TOOL, path, path);
	FILE *p = popen(cmd, "r");
	size_t n = fread(output, 1, outSize - 1, p);
	output[n] = 0;
	int st = pclose(p);
	remove(path);
	free(path);
	return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* folders: the plugin_paths list (inside [ ]), relative to SS_BAD_ROOT */
static void expectRefusalIn(const char *what, const char *folders, const char *plugin, const char *fileNeedle,
                            const char *reasonNeedle, const char *absentNeedle)
{
	char text[4096], out[16384], paths[1024] = "";
	char copy[512];
	snprintf(copy, sizeof copy, "%s", folders);
	for (char *save = NULL, *f = strtok_r(copy, ",", &save); f; f = strtok_r(NULL, ",", &save)) {
		size_t n = strlen(paths);
		snprintf(paths + n, sizeof paths - n, "%s%s/%s", n ? ", " : "", SS_BAD_ROOT, f);
	}
	snprintf(text, sizeof text,
	         "name: refusal\n"
	         "plugin_paths: [%s]\n"
	         "time: {end: 0.1 s}\n"
	         "bodies:\n"
	         "  - {name: lower, mass: 100 kg, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2}}\n"
	         "  - {name: upper, mass: 10 kg, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2}}\n"
	         "mechanisms:\n"
	         "  - {plugin: %s}\n",
	         paths, plugin);
	int status = runTool(text, out, sizeof out);
	int ok = status == 2 && strstr(out, fileNeedle) && strstr(out, reasonNeedle) &&
	         !(absentNeedle && strstr(out, absentNeedle));
	printf("%s %s: exit %d\n%s\n", ok ? "ok  " : "FAIL", what, status, out);
	if (!ok) {
		fprintf(stderr, "FAIL %s: want exit 2 with '%s' and '%s'%s%s\n", what, fileNeedle, reasonNeedle,
		        absentNeedle ? " and without " : "", absentNeedle ? absentNeedle : "");
		failures++;
	}
}

static void expectRefusal(const char *what, const char *folder, const char *plugin, const char *fileNeedle,
                          const char *reasonNeedle)
{
	expectRefusalIn(what, folder, plugin, fileNeedle, reasonNeedle, NULL);
}

int main(void)
{
	expectRefusal("not a shared object", "notso", "badnotso", "badnotso.so", "not a loadable shared object");
	expectRefusal("no entry symbol", "noentry", "badnoentry", "badnoentry.so", "no entry symbol 'stagesep_plugin_entry'");
	expectRefusal("ABI version mismatch", "abi", "badabi", "badabi.so", "ABI version mismatch: plugin was built for ABI 999");
	/* refused from the data symbol alone: its entry function would abort (exit 134, no message) */
	expectRefusal("ABI data symbol of another major version", "abisym", "badabisym", "badabisym.so",
	              "ABI version mismatch: plugin was built for ABI 2.0 (its symbol stagesep_plugin_abi)");
	expectRefusal("required callback NULL", "nullcb", "badnullcb", "badnullcb.so", "required callback model->evaluate is NULL");
	expectRefusal("default outside its bounds", "default", "baddefault", "baddefault.so",
	              "parameter 'stiffness' has default -5 outside its own bounds");
	/* a second plugin with a taken name: both files named, no "unknown ...; did you mean" */
	expectRefusalIn("one name in two folders", "dup_a,dup_b", "baddup", "dup_b/baddup.so",
	                "plugin 'baddup' is offered by two files on the plugin path", "did you mean");
	/* a file whose descriptor claims another (taken) name never stands in for it */
	expectRefusalIn("descriptor name differs from the file name", "misnamed", "badmisnamed", "badmisnamed.so",
	                "its descriptor says 'spring'", "did you mean");
	return sst_finish(failures);
}
