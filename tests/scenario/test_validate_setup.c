/*
 * `stagesep validate` finds what `run` finds before its first step (issue 16): a plugin's
 * create-time refusal (a pyro bolt whose rise is longer than its duration, an unknown string
 * choice), a mesh file that is not STL, stages that overlap at t = 0 (a warning with the parts
 * and the depth), and a history that would fill the disk (time.end 1e12 s, output_step
 * 1e-15 s: refused with the estimate unless --max-history-mb raises the limit). Each case is
 * run through the real tool; validate and run must agree on the exit status.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include <cmocka.h>

#include "sstest.h"

#define BODIES                                                                                                 \
	"bodies:\n"                                                                                                \
	"  - {name: lower, mass: 2000 kg, inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2}}\n"      \
	"  - {name: upper, mass: 500 kg, inertia: {Ix: 300 kg m^2, Iy: 2000 kg m^2, Iz: 2000 kg m^2},\n"          \
	"     initial: {position: [3 m, 0 m, 0 m]}}\n"

/* validate and run both exit 2 with needle in their output */
static void expectBoth(const char *file, const char *needle)
{
	char args[512], *out;
	snprintf(args, sizeof args, "validate %s", file);
	int rc = sst_runTool(120, args, &out);
	if (rc != 2 || !strstr(out, needle)) fail_msg("validate %s: exit %d, expected 2 with '%s':\n%s", file, rc, needle, out);
	free(out);
	snprintf(args, sizeof args, "run %s -q -o %s.run", file, file);
	rc = sst_runTool(120, args, &out);
	if (rc != 2 || !strstr(out, needle)) fail_msg("run %s: exit %d, expected 2 with '%s':\n%s", file, rc, needle, out);
	free(out);
}

static void test_plugin_create_checks(void **state)
{
	(void)state;
	sst_writeText("bolt.yaml", "time: {end: 0.1 s}\n" BODIES
	                       "mechanisms:\n"
	                       "  - {plugin: pyro_bolt, body_a: lower, body_b: upper, impulse: 10 N s,\n"
	                       "     rise: 5 ms, duration: 2 ms}\n");
	/* the plugin's own message, located at the plugin use (line 7, column 5) */
	expectBoth("bolt.yaml", "bolt.yaml:7:5: error: pyro_bolt: plugin 'pyro_bolt' refused: bolt 0: need 0 <= rise <= duration");
	sst_writeText("choice.yaml", "time: {end: 0.1 s}\n" BODIES "forces:\n  - {plugin: gravity, model: sideways}\n");
	expectBoth("choice.yaml", "model 'sideways': expected uniform or central");
}

static void test_mesh_not_stl(void **state)
{
	(void)state;
	sst_writeText("not_a_mesh.stl", "this is a text file, not an STL mesh\n");
	sst_writeText("mesh.yaml", "time: {end: 0.1 s}\n"
	                       "bodies:\n"
	                       "  - {name: lower, mass: 2000 kg, inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2},\n"
	                       "     geometry: [{name: skirt, shape: mesh, file: not_a_mesh.stl}]}\n"
	                       "  - {name: upper, mass: 500 kg, inertia: {Ix: 300 kg m^2, Iy: 2000 kg m^2, Iz: 2000 kg m^2},\n"
	                       "     initial: {position: [3 m, 0 m, 0 m]}, geometry: [{name: ball, shape: sphere, radius: 0.1 m}]}\n");
	expectBoth("mesh.yaml", "not_a_mesh.stl");
}

/* Two spheres of radius 0.5 m whose centres are 0.99 m apart overlap by 10 mm (exactly:
 * 0.5 + 0.5 - 0.99 = 0.01 m; the sphere-sphere depth is exact to round-off, 1e-12 m in
 * tests/contact). A warning, not an error: validate still says ok. */
static void test_initial_overlap(void **state)
{
	(void)state;
	sst_writeText("overlap.yaml",
	          "time: {end: 0.1 s}\n"
	          "bodies:\n"
	          "  - {name: lower, mass: 2000 kg, inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2},\n"
	          "     geometry: [{name: dome, shape: sphere, radius: 0.5 m}]}\n"
	          "  - {name: upper, mass: 500 kg, inertia: {Ix: 300 kg m^2, Iy: 2000 kg m^2, Iz: 2000 kg m^2},\n"
	          "     initial: {position: [0.99 m, 0 m, 0 m]},\n"
	          "     geometry: [{name: nozzle, shape: sphere, radius: 0.5 m}]}\n");
	char *out;
	int rc = sst_runTool(120, "validate overlap.yaml", &out);
	if (rc != 0 || !strstr(out, "warning") ||
	    !strstr(out, "part 'dome' of body 'lower' and part 'nozzle' of body 'upper' overlap by 10 mm") ||
	    !strstr(out, "overlap.yaml: ok"))
		fail_msg("overlap: exit %d\n%s", rc, out);
	free(out);
	/* 1 mm apart: no warning */
	sst_writeText("apart.yaml",
	          "time: {end: 0.1 s}\n"
	          "bodies:\n"
	          "  - {name: lower, mass: 2000 kg, inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2},\n"
	          "     geometry: [{name: dome, shape: sphere, radius: 0.5 m}]}\n"
	          "  - {name: upper, mass: 500 kg, inertia: {Ix: 300 kg m^2, Iy: 2000 kg m^2, Iz: 2000 kg m^2},\n"
	          "     initial: {position: [1.001 m, 0 m, 0 m]},\n"
	          "     geometry: [{name: nozzle, shape: sphere, radius: 0.5 m}]}\n");
	rc = sst_runTool(120, "validate apart.yaml", &out);
	if (rc != 0 || strstr(out, "overlap")) fail_msg("apart: exit %d\n%s", rc, out);
	free(out);
}

static void test_history_size(void **state)
{
	(void)state;
	/* 1e12 s at the default 1 ms: 1e15 rows */
	sst_writeText("long.yaml", "time: {end: 1e12 s}\n" BODIES);
	expectBoth("long.yaml", "long.yaml:1:13: error: time.end: the history would have 1e+15 rows");
	sst_writeText("fine.yaml", "time: {end: 1 s, output_step: 1e-15 s}\n" BODIES);
	expectBoth("fine.yaml", "time.output_step: the history would have 1e+15 rows");
	/* the estimate is said, and the limit can be raised */
	char *out;
	sst_writeText("big.yaml", "time: {end: 100 s, output_step: 10 us}\n" BODIES);
	int rc = sst_runTool(120, "validate big.yaml", &out);
	/* 1e7 + 1 rows x 64 columns (time, 25 per body, 13 relative) x 16 bytes = 10.2 GB */
	if (rc != 2 || !strstr(out, "1e+07 rows") || !strstr(out, "about 10.2 GB (64 columns at 16 bytes, plus the plugin channels)"))
		fail_msg("big: exit %d\n%s", rc, out);
	free(out);
	/* an output window's rows count: 1001 regular rows + 2e6 + 1 in the window = 2.05 GB */
	sst_writeText("window.yaml", "time: {end: 1 s, output_step: 1 ms, output_windows: [{from: 0 s, to: 1 s, step: 0.5 us}]}\n" BODIES);
	rc = sst_runTool(120, "validate window.yaml", &out);
	if (rc != 2 || !strstr(out, "2e+06 rows") || !strstr(out, "about 2.05 GB")) fail_msg("window: exit %d\n%s", rc, out);
	free(out);
	rc = sst_runTool(120, "validate --max-history-mb 20000 big.yaml", &out);
	if (rc != 0 || !strstr(out, "big.yaml: ok")) fail_msg("big with a raised limit: exit %d\n%s", rc, out);
	free(out);
}

/* A plugin's create-time warning reaches validate, located at its use (issue 18: the paper's
 * eq 15 beyond the momentum bound at paper_hot's mated gap; the default model gives none). */
static void test_create_time_warning(void **state)
{
	(void)state;
	FILE *in = fopen(SS_SOURCE_DIR "/examples/paper_hot.yaml", "r");
	FILE *outf = fopen("eq15.yaml", "w");
	if (!in || !outf) fail_msg("cannot copy paper_hot.yaml");
	char line[1024];
	int line_no = 0, plumeLine = 0;
	while (fgets(line, sizeof line, in)) {
		fputs(line, outf);
		++line_no;
		if (strstr(line, "- plugin: plume")) {
			fputs("    model: paper_eq15\n", outf);
			plumeLine = line_no;
		}
	}
	fclose(in);
	if (fclose(outf) != 0 || !plumeLine) fail_msg("paper_hot.yaml has no plume use");
	char *out, where[64];
	int rc = sst_runTool(120, "validate eq15.yaml", &out);
	snprintf(where, sizeof where, "eq15.yaml:%d:", plumeLine);
	if (rc != 0 || !strstr(out, where) || !strstr(out, "exceeds the momentum bound"))
		fail_msg("eq15: exit %d, expected a warning at %s\n%s", rc, where, out);
	free(out);
	rc = sst_runTool(120, "validate " SS_SOURCE_DIR "/examples/paper_hot.yaml", &out);
	if (rc != 0 || strstr(out, "momentum bound")) fail_msg("paper_hot default model: exit %d\n%s", rc, out);
	free(out);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_plugin_create_checks),
		cmocka_unit_test(test_mesh_not_stl),
		cmocka_unit_test(test_initial_overlap),
		cmocka_unit_test(test_history_size),
		cmocka_unit_test(test_create_time_warning),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
