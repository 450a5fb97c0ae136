/*
 * Values the parameter tables allow but that make a run hopeless get a warning at
 * `stagesep validate`, from the plugin that can judge them (issue 16), located at the
 * plugin's use in the scenario; sensible values get none. Through the tool, on variants of
 * examples/recontact.yaml (a residual_thrust tail-off and a contact force):
 *  - contact damping 4.3e9 s/m (a stiff damper: the run never ends) warns; 0.5 s/m does not;
 *  - residual_thrust tau 1e300 s (a tail-off that never decays) warns; 0.5 s does not;
 *  - a tail-off whose propellant (isp) exceeds the stage's mass warns.
 * validate still says ok (a warning, not a refusal) and exits 0.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "sstmp.h"

#define WORK SS_BUILD_DIR "/tests/abi/hopeless_work"

static int failures;

/* examples/recontact.yaml with `from` replaced by `to`, validated; output into out */
static int validateVariantOf(const char *example, const char *from, const char *to, char *out, size_t outSize)
{
	static int counter;
	char file[512];
	snprintf(file, sizeof file, SS_SOURCE_DIR "/examples/%s", example);
	char *yaml = sst_readFile(file, NULL);
	char *at = yaml ? strstr(yaml, from) : NULL;
	if (!at) {
		printf("FAIL examples/%s no longer contains '%s'\n", example, from);
		failures++;
		free(yaml);
		return -1;
	}
	char path[512], cmd[1024];
	snprintf(path, sizeof path, WORK "/variant_%d.yaml", counter++);
	FILE *f = fopen(path, "w");
	if (!f) return -1;
	fprintf(f, "%.*s%s%s", (int)(at - yaml), yaml, to, at + strlen(from));
	fclose(f);
	free(yaml);
	snprintf(cmd, sizeof cmd, "env -u STAGESEP_PLUGIN_PATH '%s' validate '%s' 2>&1", SS_TOOL, path);
	FILE *p = popen(cmd, "r");
	if (!p) return -1;
	size_t n = fread(out, 1, outSize - 1, p);
	out[n] = 0;
	int st = pclose(p);
	return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int validateVariant(const char *from, const char *to, char *out, size_t outSize)
{
	return validateVariantOf("recontact.yaml", from, to, out, outSize);
}

/* the host refuses a value on an exclusive bound (SS_PARAM_MIN_EXCLUSIVE) and a non-finite
 * one, with the place and the parameter, before the plugin sees it */
static void expectRefusal(const char *what, const char *from, const char *to, const char *needle)
{
	char out[16384];
	int st = validateVariantOf("paper_spring.yaml", from, to, out, sizeof out);
	int ok = st == 2 && strstr(out, needle);
	printf("%s %s: exit %d\n", ok ? "ok  " : "FAIL", what, st);
	if (!ok) {
		printf("---- output:\n%s----\n", out);
		failures++;
	}
}

static void expect(const char *what, const char *from, const char *to, const char *needle, int present)
{
	char out[16384];
	int st = validateVariant(from, to, out, sizeof out);
	int found = needle && strstr(out, needle) != NULL;
	int ok = st == 0 && found == present && strstr(out, ": ok");
	printf("%s %s: exit %d\n", ok ? "ok  " : "FAIL", what, st);
	if (!ok) {
		printf("---- output:\n%s----\n", out);
		failures++;
	}
}

int main(void)
{
	if (system("rm -rf '" WORK "' && mkdir -p '" WORK "'") != 0) return 1;
	/* the warning names the instance and sits at its use (line 54, the `- plugin: contact` item) */
	expect("contact damping 4.3e9 s/m warns", "damping: 0.5 s/m", "damping: 4.3e9 s/m",
	       ":54:5: warning: impact: damping = 4.3e+09 s/m", 1);
	expect("contact damping 0.5 s/m does not", "damping: 0.5 s/m", "damping: 0.5 s/m", "damping =", 0);
	expect("residual_thrust tau 1e300 s warns", "tau: 0.5 s", "tau: 1e300 s", "warning: tailoff: tau = 1e+300 s", 1);
	expect("residual_thrust tau 0.5 s does not", "tau: 0.5 s", "tau: 0.5 s", "tau =", 0);
	/* 1500 N x 0.5 s / (0.01 s x 9.80665 m/s^2) = 7648 kg of propellant, more than the 2000 kg
	 * lower stage; with 250 s it is 0.31 kg */
	expect("a tail-off burning more than the stage's mass warns", "tau: 0.5 s", "tau: 0.5 s\n    isp: 0.01 s",
	       "at least the stage's whole mass", 1);
	expect("a tail-off with a realistic isp does not", "tau: 0.5 s", "tau: 0.5 s\n    isp: 250 s", "whole mass", 0);
	expectRefusal("spring stroke 0 (exclusive minimum) is refused", "stroke: 5 cm", "stroke: 0 cm",
	              "stroke: stroke = 0 m is out of bounds: it must be > 0 m");
	expectRefusal("spring stiffness .inf is refused as not finite", "stiffness: {nominal: 22500 N/m, tol: 5 %, dist: uniform}", "stiffness: .inf",
	              "stiffness: '.inf' is not a finite number");
	if (failures) printf("%d check(s) failed\n", failures);
	return failures ? 1 : 0;
}
