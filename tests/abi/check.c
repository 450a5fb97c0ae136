/*
 * `stagesep plugins --check NAME`, the self-test for plugin authors, through the tool: every
 * in-tree mechanism, force and integrator plugin passes (exit 0; plume, which reads an engine
 * instance's parameters, with an engine the check builds for it and says so), and each
 * deliberately faulty plugin of
 * tests/abi/check (mechanisms, a force model, integrators) fails the one check its fault
 * breaks (exit 1, the check named FAILED), so the check can fail.
 *
 * Also the VECTOR3 azimuth pattern (SS_PARAM_AZIMUTH on a vector): checkgood reports its
 * per-copy `point` as channels; with count 4 and one point [0.1, 0.5, 0] m the copies must be
 * that point turned about x by 0, 90, 180 and 270 deg: y = 0.5 cos(c pi / 2), z = 0.5 sin(c pi
 * / 2), to 1e-15 m (the rounding of cos and sin of multiples of pi / 2 times 0.5 m).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "sstmp.h"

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
	                      "gravity", "engine", "plume", "aero", "ball_joint", "hinge", "checkgood"};
	for (size_t i = 0; i < sizeof good / sizeof *good; ++i) expect(good[i], 0, "result: ok");
	/* plume: checked with an engine instance built for it (before, it could not be created) */
	expect("plume", 0, "companion: parameter 'engine' names an instance of plugin engine");
	expect("checkimpure", 1, "FAILED evaluate is not pure");
	expect("checkmomentum", 1, "FAILED momentum");
	expect("checkkink", 1, "FAILED kinks in time: the force kinks or jumps at t = 0.5");
	expect("checknan", 1, "FAILED outputs not finite");
	/* a force model is checked as a mechanism is, but for momentum */
	expect("checkforce", 1, "FAILED outputs not finite");
	expect("checkforce", 1, "momentum: not checked (a force model may exert external forces)");
	/* integrators: the in-tree ones pass; each fault is caught by the check it breaks */
	expect("rk4", 0, "result: ok");
	expect("dopri5", 0, "result: ok");
	expect("checkintgood", 0, "result: ok");
	expect("checkintoverstep", 1, "FAILED limits");
	expect("checkinteuler", 1, "FAILED accuracy");
	expect("checkintdense", 1, "FAILED dense output");
	expect("checkintignorefail", 1, "FAILED failure: a derivative failing past t = 0.5 s was not reported");
	expect("checkintglobal", 1, "FAILED state: a second instance");
	expect("no_such_plugin", 2, "no plugin named");

	char *yaml = sst_mkstemp("azimuth_", ".yaml"), cmd[2048], out[16384];
	FILE *f = fopen(yaml, "w");
	if (!f) {
		perror(yaml);
		return 1;
	}
	fprintf(f, "name: azimuth_vector\nplugin_paths: ['%s']\ntime: {end: 1 ms, output_step: 1 ms}\n"
	           "bodies:\n"
	           "  - {name: lower, mass: 100 kg, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2}}\n"
	           "  - {name: upper, mass: 10 kg, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2}}\n"
	           "mechanisms:\n"
	           "  - {plugin: checkgood, count: 4, body_a: lower, body_b: upper, point: [0.1 m, 0.5 m, 0 m]}\n",
	        SS_CHECK_DIR);
	if (fclose(f) != 0) {
		perror(yaml);
		return 1;
	}
	snprintf(cmd, sizeof cmd, "env -u STAGESEP_PLUGIN_PATH '%s' run '%s' -o '%s.out' --quiet 2>&1 && head -2 '%s.out/history.csv'",
	         SS_TOOL, yaml, yaml, yaml);
	int st = sh(cmd, out, sizeof out);
	int ok = st == 0;
	for (int c = 0; c < 4 && ok; ++c) {
		char col[64];
		double want[2] = {0.5 * cos(c * 3.14159265358979323846 / 2), 0.5 * sin(c * 3.14159265358979323846 / 2)};
		for (int k = 0; k < 2 && ok; ++k) {
			snprintf(col, sizeof col, "checkgood.point_%c_%d[m]", k ? 'z' : 'y', c);
			/* column index in the header, then the value in the first row */
			char *hdr = out, *nl = strchr(out, '\n'), *at = strstr(hdr, col);
			ok = nl && at && at < nl;
			if (!ok) break;
			int index = 0;
			for (char *q = hdr; q < at; ++q) index += *q == ',';
			char *row = nl + 1;
			for (int i = 0; i < index && row; ++i) row = strchr(row, ',') ? strchr(row, ',') + 1 : NULL;
			double got = row ? strtod(row, NULL) : NAN;
			ok = fabs(got - want[k]) <= 1e-15;
			if (!ok) printf("copy %d: %s = %.17g, want %.17g\n", c, col, got, want[k]);
		}
	}
	printf("%s a VECTOR3 with SS_PARAM_AZIMUTH spreads one point around the axis (count 4)\n", ok ? "ok  " : "FAIL");
	if (!ok) {
		printf("---- output:\n%s----\n", out);
		failures++;
	}
	if (failures) printf("%d check(s) failed\n", failures);
	free(yaml);
	return sst_finish(failures);
}
