/*
 * `stagesep plugins --check NAME`, the self-test for plugin authors, through the tool: every
 * in-tree mechanism and force plugin that can be created without other instances passes
 * (exit 0), and each deliberately faulty plugin of tests/abi/check fails the one check its
 * fault breaks (exit 1, the check named FAILED), so the check can fail.
 */
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>

static int failures;

static int sh(const char *cmd, char *out, size_t outSize)
{
	FILE *p = popen(cmd, "r");
	if (!p) return -1;
	size_t n = fread(out, 1, outSize - 1, p);
	out[n] = 0;
	int st = pclose(p);
	return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void expect(const char *plugin, int status, const char *needle)
{
	char cmd[1024], out[16384];
	snprintf(cmd, sizeof cmd, "env STAGESEP_PLUGIN_PATH='%s' '%s' plugins --check %s 2>&1", SS_CHECK_DIR, SS_TOOL, plugin);
	int st = sh(cmd, out, sizeof out);
	int ok = st == status && strstr(out, needle) != NULL;
	printf("%s --check %s: exit %d (expected %d, '%s')\n", ok ? "ok  " : "FAIL", plugin, st, status, needle);
	if (!ok) {
		printf("---- output:\n%s----\n", out);
		failures++;
	}
}

int main(void)
{
	const char *good[] = {"spring", "pyro_bolt", "solid_rocket", "guide_pin", "latch", "contact", "residual_thrust",
	                      "gravity", "engine", "checkgood"};
	for (size_t i = 0; i < sizeof good / sizeof *good; ++i) expect(good[i], 0, "result: ok");
	expect("checkimpure", 1, "FAILED evaluate is not pure");
	expect("checkmomentum", 1, "FAILED momentum");
	expect("checkkink", 1, "FAILED kinks in time: the force kinks or jumps at t = 0.5");
	expect("checknan", 1, "FAILED outputs not finite");
	expect("no_such_plugin", 2, "no plugin named");
	if (failures) printf("%d check(s) failed\n", failures);
	return failures ? 1 : 0;
}
