/*
 * Every refusal of the plugin loader, through the tool: a scenario naming a plugin from a
 * folder holding one broken shared object. Each must end with exit status 2 and a message
 * that names the file and the reason.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

static int failures;

static int runTool(const char *scenarioText, char *output, size_t outSize)
{
	char path[] = "/tmp/abi_refusal_XXXXXX.yaml";
	int fd = mkstemps(path, 5);
	FILE *fp = fdopen(fd, "w");
	fputs(scenarioText, fp);
	fclose(fp);
	char cmd[2048];
	snprintf(cmd, sizeof cmd, "env -u STAGESEP_PLUGIN_PATH '%s' run '%s' -o /tmp/abi_refusal_out 2>&1", SS_TOOL, path);
	FILE *p = popen(cmd, "r");
	size_t n = fread(output, 1, outSize - 1, p);
	output[n] = 0;
	int st = pclose(p);
	remove(path);
	return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void expectRefusal(const char *what, const char *folder, const char *plugin, const char *fileNeedle,
                          const char *reasonNeedle)
{
	char text[2048], out[16384];
	snprintf(text, sizeof text,
	         "name: refusal\n"
	         "plugin_paths: [%s/%s]\n"
	         "time: {end: 0.1 s}\n"
	         "bodies:\n"
	         "  - {name: lower, mass: 100, inertia: {Ix: 1, Iy: 1, Iz: 1}}\n"
	         "  - {name: upper, mass: 10, inertia: {Ix: 1, Iy: 1, Iz: 1}}\n"
	         "mechanisms:\n"
	         "  - {plugin: %s}\n",
	         SS_BAD_ROOT, folder, plugin);
	int status = runTool(text, out, sizeof out);
	int ok = status == 2 && strstr(out, fileNeedle) && strstr(out, reasonNeedle);
	printf("%s %s: exit %d\n%s\n", ok ? "ok  " : "FAIL", what, status, out);
	if (!ok) {
		fprintf(stderr, "FAIL %s: want exit 2 with '%s' and '%s'\n", what, fileNeedle, reasonNeedle);
		failures++;
	}
}

int main(void)
{
	expectRefusal("not a shared object", "notso", "badnotso", "badnotso.so", "not a loadable shared object");
	expectRefusal("no entry symbol", "noentry", "badnoentry", "bad_noentry.so", "no entry symbol 'stagesep_plugin_entry'");
	expectRefusal("ABI version mismatch", "abi", "badabi", "bad_abi.so", "ABI version mismatch: plugin was built for ABI 999");
	expectRefusal("required callback NULL", "nullcb", "badnullcb", "bad_nullcb.so", "required callback model->evaluate is NULL");
	expectRefusal("default outside its bounds", "default", "baddefault", "bad_default.so",
	              "parameter 'stiffness' has default -5 outside its own bounds");
	expectRefusal("duplicate plugin name", "dup", "baddup", "bad_dup_", "duplicate plugin name 'baddup'");
	return failures ? 1 : 0;
}
