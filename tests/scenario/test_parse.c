/*
 * Scenario parser tests: values, units, defaults, geometry, plugin parameters of every type,
 * dispersion records, JSON input, and every refusal with its message (file:line:column, key
 * path, text, suggestion) both through the API and through `stagesep validate` (exit 2).
 *
 * The scenarios are written into the test's working folder (its build folder), next to
 * plugins/ where this folder's test plugins (sstest_mech, sstest_force) are built.
 * Numbers that go through a unit conversion are compared with a relative tolerance of 1e-12:
 * the conversions are one or two floating-point multiplications (error < 1e-15 relative), so
 * 1e-12 leaves margin without letting any wrong factor (>= 1e-3 off) through.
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
#include <time.h>

#include <cmocka.h>

#include "plugin/registry.h"
#include "scenario/scenario.h"
#include "util/sha256.h"

#define PI 3.14159265358979323846
#define RTOL 1e-12

/* Two bodies; lines 1-9 of every scenario built on it. */
#define HEAD                                                                                                   \
	"plugin_paths: [plugins]\n"                                                                                \
	"time: {end: 1 s}\n"                                                                                       \
	"bodies:\n"                                                                                                \
	"  - name: lower\n"                                                                                        \
	"    mass: 2000 kg\n"                                                                                      \
	"    inertia: {Ix: 2500, Iy: 25000, Iz: 25000}\n"                                                         \
	"  - name: upper\n"                                                                                        \
	"    mass: 500\n"                                                                                          \
	"    inertia: {Ix: 300, Iy: 2000, Iz: 2000}\n"

typedef struct Fx {
	ssRegistry *reg;
	ssScenario *s;
	ssDiag diag;
	char *text; /* ssDiag_Print output */
} Fx;

static int setup(void **state)
{
	Fx *f = calloc(1, sizeof *f);
	ssDiag_Init(&f->diag);
	/* the real plugins (dopri5 ...) of the build, plus plugin_paths of the scenarios */
	f->reg = ssCreateRegistry(0);
	ssRegistry_AddFolder(f->reg, SS_PLUGIN_DIR);
	*state = f;
	return 0;
}

static int teardown(void **state)
{
	Fx *f = *state;
	ssScenario_Destroy(f->s);
	ssRegistry_Destroy(f->reg);
	ssDiag_Free(&f->diag);
	free(f->text);
	free(f);
	return 0;
}

static void writeFile(const char *name, const char *text)
{
	FILE *fp = fopen(name, "w");
	if (!fp) fail_msg("cannot write %s", name);
	fputs(text, fp);
	fclose(fp);
}

static ssScenario *load(Fx *f, const char *name, const char *text)
{
	writeFile(name, text);
	ssScenario_Destroy(f->s);
	ssDiag_Free(&f->diag);
	ssDiag_Init(&f->diag);
	f->s = ssLoadScenario(name, f->reg, &f->diag);
	char *buf = NULL;
	size_t n = 0;
	FILE *ms = open_memstream(&buf, &n);
	ssDiag_Print(&f->diag, ms);
	fclose(ms);
	free(f->text);
	f->text = buf;
	return f->s;
}

static ssScenario *loadOk(Fx *f, const char *name, const char *text)
{
	ssScenario *s = load(f, name, text);
	if (!s) fail_msg("%s refused:\n%s", name, f->text);
	return s;
}

/* 1-based line:column of the first occurrence of needle in text (after `after` if given). */
static void posOf(const char *text, const char *needle, int *line, int *col)
{
	const char *p = strstr(text, needle);
	if (!p) fail_msg("test bug: '%s' not in the scenario text", needle);
	*line = 1;
	*col = 1;
	for (const char *c = text; c < p; ++c) {
		if (*c == '\n') {
			++*line;
			*col = 1;
		} else {
			++*col;
		}
	}
}

static int runTool(const char *args, char **output)
{
	char cmd[1024];
	snprintf(cmd, sizeof cmd, "unset STAGESEP_PLUGIN_PATH; '%s' %s 2>&1", SS_TOOL, args);
	FILE *pp = popen(cmd, "r");
	if (!pp) fail_msg("cannot run %s", cmd);
	size_t cap = 4096, n = 0;
	char *buf = malloc(cap);
	size_t r;
	while ((r = fread(buf + n, 1, cap - n - 1, pp)) > 0) {
		n += r;
		if (cap - n < 2) buf = realloc(buf, cap *= 2);
	}
	buf[n] = '\0';
	int st = pclose(pp);
	*output = buf;
	return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/*
 * The scenario `text` written as `name` must be refused, with a diagnostic line
 *   name:LINE:COL: error: PATH: ...MESSAGE...
 * where LINE:COL is the position of `at` in the text; and `stagesep validate name` must print
 * the same line and exit with status 2.
 */
static void expectRefusal(Fx *f, const char *name, const char *text, const char *at, const char *path,
                          const char *message)
{
	ssScenario *s = load(f, name, text);
	if (s) fail_msg("%s was accepted; expected '%s'", name, message);
	int line, col;
	posOf(text, at, &line, &col);
	char prefix[512];
	snprintf(prefix, sizeof prefix, "%s:%d:%d: error: %s: ", name, line, col, path);
	int found = 0;
	for (const char *l = f->text; l && *l;) {
		const char *e = strchr(l, '\n');
		size_t len = e ? (size_t)(e - l) : strlen(l);
		char one[2048];
		snprintf(one, sizeof one, "%.*s", (int)len, l);
		if (strncmp(one, prefix, strlen(prefix)) == 0 && strstr(one, message)) found = 1;
		l = e ? e + 1 : NULL;
	}
	if (!found) fail_msg("expected a line starting '%s' containing '%s'; got:\n%s", prefix, message, f->text);

	char args[600], *out = NULL;
	snprintf(args, sizeof args, "validate '%s'", name);
	int rc = runTool(args, &out);
	if (rc != 2) fail_msg("stagesep validate %s: exit %d, expected 2; output:\n%s", name, rc, out);
	if (!strstr(out, prefix) || !strstr(out, message))
		fail_msg("stagesep validate %s did not print '%s...%s'; output:\n%s", name, prefix, message, out);
	free(out);
}

static void near(double got, double want, const char *what)
{
	double tol = RTOL * fabs(want) + 1e-300;
	if (!(fabs(got - want) <= tol)) fail_msg("%s = %.17g, want %.17g", what, got, want);
}

static int paramIndex(const ssPluginUse *u, const char *name)
{
	for (int i = 0; i < u->plugin->desc->paramCount; ++i)
		if (!strcmp(u->plugin->desc->params[i].name, name)) return i;
	fail_msg("no parameter %s", name);
	return -1;
}

static uint64_t fnv(const char *s)
{
	uint64_t h = 0xcbf29ce484222325ull;
	for (; *s; ++s) {
		h ^= (unsigned char)*s;
		h *= 0x100000001b3ull;
	}
	return h;
}

static const ssDispersion *findDisp(const ssScenario *s, const char *path)
{
	for (int i = 0; i < s->dispersionCount; ++i)
		if (!strcmp(s->dispersions[i].path, path)) return &s->dispersions[i];
	fail_msg("no dispersion record '%s' (%d records)", path, s->dispersionCount);
	return NULL;
}

/* ------------------------------------------------------------------------------------ */

static void test_minimal_without_plugins(void **state)
{
	Fx *f = *state;
	const char *text = "time: {end: 2 s}\nbodies:\n  - {name: a, mass: 10, inertia: {Ix: 1, Iy: 1, Iz: 1}}\n";
	ssScenario *s = loadOk(f, "minimal.yaml", text);
	assert_string_equal(s->name, "minimal");
	near(s->tEnd, 2, "tEnd");
	near(s->outputStep, 1e-3, "default output_step");
	assert_int_equal(s->bodyCount, 1);
	assert_int_equal(s->modelCount, 0);
	assert_int_equal(s->relA, 0);
	assert_int_equal(s->contactMode, SS_CONTACT_NONE);
	assert_int_equal(s->mcRuns, 100);
	assert_int_equal(s->dispersionCount, 0);
	char hex[65];
	ssSha256_Hex(text, strlen(text), hex);
	assert_string_equal(s->hash, hex);
	/* the default integrator, dopri5, with its defaults (from the build's plugins) */
	if (s->integrator.plugin) assert_string_equal(s->integrator.plugin->desc->name, "dopri5");

	char *out = NULL;
	int rc = runTool("validate minimal.yaml", &out);
	if (rc != 0 || !strstr(out, "minimal.yaml: ok")) fail_msg("validate minimal.yaml: exit %d\n%s", rc, out);
	free(out);
}

static void test_bodies_and_geometry(void **state)
{
	Fx *f = *state;
	const char *text =
		"time: {end: 3 s, output_step: 10 ms}\n"
		"bodies:\n"
		"  - name: lower\n"
		"    mass: 2 t\n"
		"    inertia: {Ix: 2500 kg m^2, Iy: 25000, Iz: 25000, Ixy: 10, Ixz: -20, Iyz: 5}\n"
		"    geometry:\n"
		"      - {shape: sphere, radius: 10 cm}\n"
		"      - {shape: box, size: [1, 2, 3]}\n"
		"      - {shape: capsule, radius: 0.1, length: 0.5}\n"
		"      - {shape: cylinder, radius: 0.2, length: 1 m}\n"
		"      - {shape: cone, radius: 0.3, length: 0.4}\n"
		"      - {shape: frustum, back_radius: 0.3, front_radius: 0.2, length: 0.4, position: [1, 0, 0], euler: [0, 90 deg, 0]}\n"
		"      - {name: skirt, shape: tube, inner_radius: 0.6 m, outer_radius: 0.62 m, length: 1 m}\n"
		"      - {shape: hull, points: [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]}\n"
		"      - {shape: cone, radius: 0.3, length: 0.4, apex: back}\n"
		"  - name: upper\n"
		"    mass: 500\n"
		"    inertia: {Ix: 300, Iy: 2000, Iz: 2000}\n"
		"    initial: {position: [2, 0, 0], velocity: [1 m/s, 0, 0], euler: [10 deg, 0, -5 deg], rate: [0, 0.5 deg/s, 6 pi rad/s]}\n"
		"relative: [upper, lower]\n"
		"contact: {mode: stop}\n"
		"requirements:\n"
		"  - {name: clearance, min_clearance: 5 cm}\n"
		"  - {name: tipoff, max_tipoff_rate: 2 deg/s, body: upper}\n"
		"  - {name: coning, max_coning: 3 deg}\n"
		"  - {name: distance, min_distance: 1 m, at: 2 s}\n"
		"  - {name: no_contact}\n"
		"monte_carlo: {runs: 1000, seed: 42, sampling: lhs, run_timeout: 2 min}\n";
	ssScenario *s = loadOk(f, "bodies.yaml", text);
	near(s->outputStep, 0.01, "output_step");
	const ssBodyDef *lo = &s->bodies[0], *up = &s->bodies[1];
	near(lo->mass, 2000, "lower.mass (2 t)");
	double wantI[6] = {2500, 25000, 25000, 10, -20, 5};
	for (int k = 0; k < 6; ++k) near(lo->inertia[k], wantI[k], "lower.inertia");
	assert_int_equal(lo->partCount, 9);
	const ssGeomPart *g = lo->parts;
	assert_int_equal(g[0].kind, SS_SHAPE_SPHERE);
	near(g[0].dims[0], 0.1, "sphere radius");
	assert_string_equal(g[0].name, "sphere_0");
	assert_int_equal(g[1].kind, SS_SHAPE_BOX);
	near(g[1].dims[2], 3, "box z length");
	assert_int_equal(g[2].kind, SS_SHAPE_CAPSULE);
	near(g[2].dims[1], 0.5, "capsule length");
	assert_int_equal(g[3].kind, SS_SHAPE_CYLINDER);
	near(g[3].dims[1], 1, "cylinder length");
	/* cone = frustum with one radius 0: apex forward (+x) by default */
	assert_int_equal(g[4].kind, SS_SHAPE_FRUSTUM);
	near(g[4].dims[0], 0.3, "cone back radius");
	assert_true(g[4].dims[1] == 0);
	near(g[4].dims[2], 0.4, "cone length");
	assert_true(g[8].dims[0] == 0);
	near(g[8].dims[1], 0.3, "cone (apex back) front radius");
	assert_int_equal(g[5].kind, SS_SHAPE_FRUSTUM);
	near(g[5].dims[1], 0.2, "frustum front radius");
	near(g[5].position[0], 1, "frustum position x");
	near(g[5].euler[1], PI / 2, "frustum pitch");
	assert_int_equal(g[6].kind, SS_SHAPE_TUBE);
	assert_string_equal(g[6].name, "skirt");
	near(g[6].dims[0], 0.6, "tube inner");
	near(g[6].dims[1], 0.62, "tube outer");
	assert_int_equal(g[7].kind, SS_SHAPE_HULL);
	assert_int_equal(g[7].pointCount, 4);
	near(g[7].points[3 * 3 + 2], 1, "hull point 3 z");

	near(up->position[0], 2, "upper x");
	near(up->velocity[0], 1, "upper u");
	near(up->euler[0], 10 * PI / 180, "upper phi");
	near(up->euler[2], -5 * PI / 180, "upper psi");
	near(up->rate[1], 0.5 * PI / 180, "upper q");
	near(up->rate[2], 6 * PI, "upper r (6 pi rad/s)");
	assert_int_equal(s->relA, 1);
	assert_int_equal(s->relB, 0);
	assert_int_equal(s->contactMode, SS_CONTACT_STOP);
	assert_int_equal(s->requirementCount, 5);
	assert_int_equal(s->requirements[0].kind, SS_REQ_MIN_CLEARANCE);
	near(s->requirements[0].limit, 0.05, "min_clearance");
	assert_int_equal(s->requirements[1].kind, SS_REQ_MAX_TIPOFF);
	assert_int_equal(s->requirements[1].body, 1);
	near(s->requirements[1].limit, 2 * PI / 180, "max tipoff");
	assert_int_equal(s->requirements[2].body, -1);
	near(s->requirements[3].at, 2, "distance at");
	assert_int_equal(s->requirements[4].kind, SS_REQ_NO_CONTACT);
	assert_int_equal(s->mcRuns, 1000);
	assert_true(s->mcSeed == 42);
	assert_int_equal(s->mcSampling, SS_SAMPLING_LHS);
	near(s->mcRunTimeout, 120, "run_timeout");
	/* source positions are kept */
	assert_int_equal(s->bodies[1].loc.line, 16);
	assert_int_equal(g[6].loc.line, 13);
}

static void test_plugin_parameters(void **state)
{
	Fx *f = *state;
	writeFile("profile.csv", "time[ms],force[kN]\n0,0\n10,2\n# comment\n20,0\n");
	const char *text = HEAD
		"mechanisms:\n"
		"  - plugin: sstest_mech\n"
		"    name: springs\n"
		"    count: 4\n"
		"    body_a: lower\n"
		"    stiffness: [2.0e5, 2.0e5, 2.1e5 N/m, 0.2 kN/mm]\n"
		"    azimuth: 45 deg\n"
		"    point: [0.1, 0.2, 3 cm]\n"
		"    offsets: [[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]]\n"
		"    mode: cubic\n"
		"    enabled: false\n"
		"    order: 3\n"
		"    profile: [[0, 0], [10 ms, 2 kN], [20 ms, 0]]\n"
		"  - plugin: sstest_mech\n"
		"    body_a: lower\n"
		"    body_b: lower\n"
		"    stiffness: 1e5\n"
		"    offsets: [1, 2, 3]\n"
		"    profile: {file: profile.csv}\n"
		"  - {plugin: sstest_mech, body_a: upper, stiffness: 1}\n"
		"forces:\n"
		"  - plugin: sstest_force\n"
		"    g: [0, 0, -9.81]\n";
	ssScenario *s = loadOk(f, "params.yaml", text);
	assert_int_equal(s->modelCount, 4);
	assert_string_equal(s->models[0].name, "springs");
	assert_string_equal(s->models[1].name, "sstest_mech");
	assert_string_equal(s->models[2].name, "sstest_mech_2");
	assert_string_equal(s->models[3].name, "sstest_force");
	assert_ptr_equal(ssScenario_FindModel(s, "sstest_mech_2"), &s->models[2]);

	const ssPluginUse *u = &s->models[0];
	assert_int_equal(u->copies, 4);
	int k = paramIndex(u, "stiffness");
	assert_int_equal(u->realCount[k], 4);
	near(u->real[k][2], 2.1e5, "stiffness[2]");
	near(u->real[k][3], 2e5, "stiffness[3] (0.2 kN/mm)");
	k = paramIndex(u, "azimuth");
	for (int c = 0; c < 4; ++c) near(u->real[k][c], (45 + 90 * c) * PI / 180, "azimuth expansion");
	k = paramIndex(u, "body_a");
	assert_true(u->real[k][0] == 0);
	assert_string_equal(u->text[k], "lower");
	k = paramIndex(u, "body_b"); /* default "upper" */
	assert_true(u->real[k][0] == 1);
	assert_int_equal(u->given[k], 0);
	k = paramIndex(u, "point");
	assert_int_equal(u->realCount[k], 3);
	near(u->real[k][2], 0.03, "point z");
	k = paramIndex(u, "offsets");
	assert_int_equal(u->realCount[k], 12);
	near(u->real[k][3 * 3 + 0], 3, "offsets[3].x");
	k = paramIndex(u, "mode");
	assert_string_equal(u->text[k], "cubic");
	k = paramIndex(u, "enabled");
	assert_true(u->real[k][0] == 0);
	k = paramIndex(u, "order");
	assert_true(u->real[k][0] == 3);
	k = paramIndex(u, "stroke"); /* default */
	near(u->real[k][0], 0.05, "default stroke");
	assert_int_equal(u->given[k], 0);
	k = paramIndex(u, "profile");
	assert_int_equal(u->tables[k].rows, 3);
	assert_int_equal(u->tables[k].cols, 2);
	near(u->tables[k].data[2], 0.01, "profile t1");
	near(u->tables[k].data[3], 2000, "profile F1");
	assert_int_equal(u->paramLoc[k].line, 22);

	u = &s->models[1];
	assert_int_equal(u->copies, 1);
	k = paramIndex(u, "body_b");
	assert_true(u->real[k][0] == 0);
	k = paramIndex(u, "mode");
	assert_string_equal(u->text[k], "linear"); /* default text */
	k = paramIndex(u, "azimuth");
	assert_true(u->real[k][0] == 0);
	k = paramIndex(u, "offsets");
	near(u->real[k][2], 3, "offsets z");
	k = paramIndex(u, "profile"); /* CSV with header units ms, kN */
	assert_int_equal(u->tables[k].rows, 3);
	near(u->tables[k].data[2], 0.01, "csv t1 (10 ms)");
	near(u->tables[k].data[3], 2000, "csv F1 (2 kN)");
	k = paramIndex(&s->models[2], "profile");
	assert_int_equal(s->models[2].tables[k].rows, 0);
	k = paramIndex(&s->models[3], "g");
	near(s->models[3].real[k][2], -9.81, "g z");
}

static void test_dispersions(void **state)
{
	Fx *f = *state;
	const char *text =
		"plugin_paths: [plugins]\n"
		"time: {end: 1 s}\n"
		"bodies:\n"
		"  - name: lower\n"
		"    mass: {nominal: 2000 kg, tol: 2 kg, sigma: 2}\n"
		"    inertia: {Ix: 2500, Iy: 25000, Iz: 25000, Ixy: {nominal: 0, tol: 10 kg m^2}}\n"
		"  - name: upper\n"
		"    mass: 500\n"
		"    inertia: {Ix: 300, Iy: 2000, Iz: 2000}\n"
		"    initial: {velocity: [{nominal: 1, tol: 0.1, dist: uniform}, 0, 0]}\n"
		"mechanisms:\n"
		"  - plugin: sstest_mech\n"
		"    name: springs\n"
		"    count: 4\n"
		"    body_a: lower\n"
		"    stiffness: {nominal: 2e5, tol: 5 %, dist: uniform}\n"
		"    stroke: {nominal: 0.05, tol: 1 mm, dist: truncnormal, lo: 0.048, hi: 52 mm}\n"
		"    delay: [0, 0, {nominal: 1 ms, tol: 0.5 ms}, 0]\n"
		"    azimuth: {nominal: 0, tol: 1 deg, shared: true}\n"
		"    point: [0, 0, {nominal: 1, tol: 4 %, group: rockets, rho: 0.8}]\n"
		"  - plugin: sstest_mech\n"
		"    body_a: lower\n"
		"    stiffness: 1\n"
		"    stroke: {nominal: 0.02, dist: fixed}\n";
	ssScenario *s = loadOk(f, "disp.yaml", text);
	const ssPluginUse *u = &s->models[0];

	const ssDispersion *d = findDisp(s, "bodies.lower.mass");
	assert_ptr_equal(ssScenario_ValueSlot(s, &d->target), &s->bodies[0].mass);
	/* the address is an index path (body 0's mass), not a pointer into the parse */
	assert_int_equal(d->target.place, SS_VALUE_BODY_MASS);
	assert_int_equal(d->target.owner, 0);
	assert_int_equal(d->kind, SS_DIST_NORMAL);
	near(d->nominal, 2000, "mass nominal");
	near(s->bodies[0].mass, 2000, "the value slot holds the nominal");
	near(d->sd, 1.0, "sd = tol / sigma = 2 / 2");
	assert_true(d->streamId == fnv("bodies.lower.mass"));
	assert_int_equal(d->copy, 0);
	assert_int_equal(d->loc.line, 5);

	d = findDisp(s, "bodies.lower.inertia.Ixy");
	near(d->sd, 10.0 / 3, "Ixy sd (default sigma 3)");
	assert_ptr_equal(ssScenario_ValueSlot(s, &d->target), &s->bodies[0].inertia[3]);

	d = findDisp(s, "bodies.upper.initial.velocity.x");
	assert_int_equal(d->kind, SS_DIST_UNIFORM);
	near(d->halfWidth, 0.1, "uniform half width");
	assert_ptr_equal(ssScenario_ValueSlot(s, &d->target), &s->bodies[1].velocity[0]);

	/* per-copy scalar dispersion: one record per copy, same stream, own copy index */
	int ks = paramIndex(u, "stiffness");
	for (int c = 0; c < 4; ++c) {
		char path[64];
		snprintf(path, sizeof path, "mechanisms.springs.stiffness[%d]", c);
		d = findDisp(s, path);
		assert_ptr_equal(ssScenario_ValueSlot(s, &d->target), &u->real[ks][c]);
		assert_true(d->target.place == SS_VALUE_MODEL_REAL && d->target.owner == 0 && d->target.param == ks &&
		            d->target.element == c);
		near(d->halfWidth, 0.05 * 2e5, "5 % of nominal");
		assert_true(d->streamId == fnv("mechanisms.springs.stiffness"));
		assert_int_equal(d->copy, c);
		near(d->minValue, 0, "stiffness min bound");
	}
	/* non-per-copy parameter: no [copy] suffix */
	d = findDisp(s, "mechanisms.springs.stroke");
	assert_int_equal(d->kind, SS_DIST_TRUNCNORMAL);
	near(d->lo, 0.048, "lo");
	near(d->hi, 0.052, "hi (52 mm)");
	near(d->sd, 0.001 / 3, "truncnormal sd");
	/* a list element: only that copy */
	int kd = paramIndex(u, "delay");
	d = findDisp(s, "mechanisms.springs.delay[2]");
	assert_ptr_equal(ssScenario_ValueSlot(s, &d->target), &u->real[kd][2]);
	assert_int_equal(d->copy, 2);
	near(d->nominal, 1e-3, "delay nominal");
	assert_true(d->streamId == fnv("mechanisms.springs.delay"));
	/* shared: every copy its record, all with copy 0 and the same stream; azimuth nominals
	 * are the expanded ones */
	int ka = paramIndex(u, "azimuth");
	for (int c = 0; c < 4; ++c) {
		char path[64];
		snprintf(path, sizeof path, "mechanisms.springs.azimuth[%d]", c);
		d = findDisp(s, path);
		assert_int_equal(d->copy, 0);
		assert_true(d->streamId == fnv("mechanisms.springs.azimuth"));
		assert_ptr_equal(ssScenario_ValueSlot(s, &d->target), &u->real[ka][c]);
		near(d->nominal, c * PI / 2, "shared azimuth nominal");
	}
	/* vector element with a correlation group */
	d = findDisp(s, "mechanisms.springs.point.z");
	assert_string_equal(d->group, "rockets");
	near(d->rho, 0.8, "rho");
	near(d->sd, 0.04 / 3, "4 % of 1 at 3 sigma");
	d = findDisp(s, "mechanisms.sstest_mech.stroke");
	assert_int_equal(d->kind, SS_DIST_FIXED);
	/* 1 + 1 + 1 + 4 + 1 + 1 + 4 + 1 + 1 */
	assert_int_equal(s->dispersionCount, 15);
}

static void test_json_scenario(void **state)
{
	Fx *f = *state;
	const char *text =
		"{\n"
		"  \"plugin_paths\": [\"plugins\"],\n"
		"  \"time\": {\"end\": \"500 ms\"},\n"
		"  \"bodies\": [\n"
		"    {\"name\": \"lower\", \"mass\": 2000, \"inertia\": {\"Ix\": 2500, \"Iy\": 25000, \"Iz\": 25000}},\n"
		"    {\"name\": \"upper\", \"mass\": {\"nominal\": \"500 kg\", \"tol\": \"1 %\"},\n"
		"\t\"inertia\": {\"Ix\": 300, \"Iy\": 2000, \"Iz\": 2000}}\n"
		"  ],\n"
		"  \"mechanisms\": [{\"plugin\": \"sstest_mech\", \"count\": 2, \"body_a\": \"lower\", \"stiffness\": [1, 2],\n"
		"                  \"enabled\": true}]\n"
		"}\n";
	ssScenario *s = loadOk(f, "json_scenario.json", text);
	near(s->tEnd, 0.5, "tEnd");
	assert_int_equal(s->bodyCount, 2);
	assert_int_equal(s->modelCount, 1);
	const ssPluginUse *u = &s->models[0];
	near(u->real[paramIndex(u, "stiffness")][1], 2, "stiffness[1]");
	assert_true(u->real[paramIndex(u, "enabled")][0] == 1);
	near(findDisp(s, "bodies.upper.mass")->sd, 5.0 / 3, "1 % of 500 at 3 sigma");
	assert_int_equal(s->bodies[1].loc.line, 6);
}

static void test_aliases_and_merge(void **state)
{
	Fx *f = *state;
	const char *text =
		"time: {end: 1 s}\n"
		"bodies:\n"
		"  - &stage\n"
		"    name: lower\n"
		"    mass: 2000\n"
		"    inertia: &I {Ix: 2500, Iy: 25000, Iz: 25000}\n"
		"  - <<: *stage\n"
		"    name: upper\n"
		"    inertia: *I\n";
	ssScenario *s = loadOk(f, "alias.yaml", text);
	assert_int_equal(s->bodyCount, 2);
	assert_string_equal(s->bodies[1].name, "upper");
	near(s->bodies[1].mass, 2000, "merged mass");
	near(s->bodies[1].inertia[1], 25000, "aliased inertia");
}

/* ------------------------------------------------------------------------------------ */
/* refusals                                                                             */

static void test_unknown_key(void **state)
{
	Fx *f = *state;
	const char *text = HEAD "mechanisms:\n"
	                        "  - plugin: sstest_mech\n"
	                        "    body_a: lower\n"
	                        "    stiffness: 1\n"
	                        "    strok: 1 cm\n";
	expectRefusal(f, "unknown_key.yaml", text, "strok", "mechanisms[0](sstest_mech).strok",
	              "unknown key 'strok' for plugin 'sstest_mech'; did you mean 'stroke'?");
	const char *t2 = "time: {end: 1 s, outputstep: 1 ms}\nbodies:\n  - {name: a, mass: 1, inertia: {Ix: 1, Iy: 1, Iz: 1}}\n";
	expectRefusal(f, "unknown_core_key.yaml", t2, "outputstep", "time.outputstep",
	              "unknown key 'outputstep' in time; did you mean 'output_step'?");
	const char *t3 = "time: {end: 1 s}\nbodies:\n  - {name: a, mass: 1, inertia: {Ix: 1, Iy: 1, Iz: 1, Ixx: 0}}\n";
	expectRefusal(f, "unknown_inertia_key.yaml", t3, "Ixx", "bodies[0].inertia.Ixx", "did you mean '");
}

static void test_unknown_plugin(void **state)
{
	Fx *f = *state;
	const char *text = HEAD "mechanisms:\n  - plugin: sstest_mec\n";
	expectRefusal(f, "unknown_plugin.yaml", text, "sstest_mec\n", "mechanisms[0].plugin",
	              "unknown mechanism plugin 'sstest_mec'; did you mean 'sstest_mech'? available: ");
	assert_non_null(strstr(f->text, "sstest_mech"));
	const char *wrongList = HEAD "forces:\n  - plugin: sstest_mech\n    body_a: lower\n    stiffness: 1\n";
	expectRefusal(f, "wrong_list.yaml", wrongList, "sstest_mech", "forces[0].plugin",
	              "plugin 'sstest_mech' is a mechanism: list it under 'mechanisms:'");
}

static void test_wrong_type(void **state)
{
	Fx *f = *state;
	const char *text = HEAD "mechanisms:\n"
	                        "  - plugin: sstest_mech\n"
	                        "    body_a: lower\n"
	                        "    stiffness: 1\n"
	                        "    stroke: [1, 2]\n"
	                        "    order: 2.5\n"
	                        "    enabled: maybe\n"
	                        "    point: {x: 1}\n";
	expectRefusal(f, "wrong_type.yaml", text, "[1, 2]", "mechanisms[0](sstest_mech).stroke",
	              "expected one value, got a list");
	expectRefusal(f, "wrong_type.yaml", text, "2.5", "mechanisms[0](sstest_mech).order", "expected an integer, got 2.5");
	expectRefusal(f, "wrong_type.yaml", text, "maybe", "mechanisms[0](sstest_mech).enabled",
	              "expected true or false, got 'maybe'");
	expectRefusal(f, "wrong_type.yaml", text, "{x: 1}", "mechanisms[0](sstest_mech).point",
	              "expected a list of 3 numbers [x, y, z] in m, got a mapping");
	const char *t2 = "time: {end: one second}\nbodies:\n  - {name: a, mass: 1, inertia: {Ix: 1, Iy: 1, Iz: 1}}\n";
	expectRefusal(f, "wrong_type2.yaml", t2, "one second", "time.end", "expected a number with an optional unit");
}

static void test_out_of_bounds(void **state)
{
	Fx *f = *state;
	const char *text = HEAD "mechanisms:\n"
	                        "  - plugin: sstest_mech\n"
	                        "    body_a: lower\n"
	                        "    stiffness: -5 N/m\n"
	                        "    stroke: 2 m\n";
	expectRefusal(f, "bounds.yaml", text, "2 m\n", "mechanisms[0](sstest_mech).stroke",
	              "stroke = 2 m is out of bounds: it must be in [0, 1] m");
	expectRefusal(f, "bounds.yaml", text, "-5 N/m", "mechanisms[0](sstest_mech).stiffness",
	              "stiffness = -5 N/m is out of bounds: it must be >= 0 N/m");
	const char *t2 = "time: {end: 1 s}\nbodies:\n  - {name: a, mass: -3 kg, inertia: {Ix: 1, Iy: 1, Iz: 1}}\n";
	expectRefusal(f, "bounds_mass.yaml", t2, "-3 kg", "bodies[0].mass", "mass = -3 kg is out of bounds: it must be > 0 kg");
	const char *t3 = "time: {end: 1 s}\nbodies:\n  - {name: a, mass: 3, inertia: {Ix: 1, Iy: 1, Iz: 5}}\n";
	expectRefusal(f, "bounds_inertia.yaml", t3, "{Ix: 1", "bodies[0].inertia", "triangle inequality");
}

static void test_missing_required(void **state)
{
	Fx *f = *state;
	const char *text = HEAD "mechanisms:\n"
	                        "  - plugin: sstest_mech\n"
	                        "    body_a: lower\n";
	expectRefusal(f, "missing.yaml", text, "plugin: sstest_mech", "mechanisms[0](sstest_mech).stiffness",
	              "missing required parameter 'stiffness' (N/m): Spring rate of each copy, N/m.");
	const char *t2 = "time: {end: 1 s}\nbodies:\n  - {name: a, inertia: {Ix: 1, Iy: 1, Iz: 1}}\n";
	expectRefusal(f, "missing_mass.yaml", t2, "{name: a", "bodies[0].mass", "missing body 'mass' (kg)");
	const char *t3 = "bodies:\n  - {name: a, mass: 1, inertia: {Ix: 1, Iy: 1, Iz: 1}}\n";
	ssScenario *s = load(f, "missing_time.yaml", t3);
	assert_null(s);
	assert_non_null(strstr(f->text, "missing 'time'"));
}

static void test_wrong_unit_kind(void **state)
{
	Fx *f = *state;
	const char *t = "time: {end: 1 s}\nbodies:\n  - {name: a, mass: 2000 s, inertia: {Ix: 1, Iy: 1, Iz: 1}}\n";
	expectRefusal(f, "unit_kind.yaml", t, "2000 s", "bodies[0].mass",
	              "unit 's' cannot be converted to the expected unit 'kg'");
	const char *t2 = HEAD "mechanisms:\n  - {plugin: sstest_mech, body_a: lower, stiffness: 1, stroke: 5 deg}\n";
	expectRefusal(f, "unit_angle.yaml", t2, "5 deg", "mechanisms[0](sstest_mech).stroke",
	              "unit 'deg' cannot be converted to the expected unit 'm'");
	const char *t3 = HEAD "mechanisms:\n  - {plugin: sstest_mech, body_a: lower, stiffness: 1, layout: 5 deg}\n";
	expectRefusal(f, "unit_angle2.yaml", t3, "5 deg", "mechanisms[0](sstest_mech).layout",
	              "unit 'deg' is an angle, but the expected unit is '1'");
}

static void test_per_copy_length(void **state)
{
	Fx *f = *state;
	const char *text = HEAD "mechanisms:\n"
	                        "  - plugin: sstest_mech\n"
	                        "    count: 4\n"
	                        "    body_a: lower\n"
	                        "    stiffness: [1, 2, 3]\n"
	                        "    offsets: [[0, 0, 0], [1, 0, 0]]\n";
	expectRefusal(f, "per_copy.yaml", text, "[1, 2, 3]", "mechanisms[0](sstest_mech).stiffness",
	              "expected 1 value or one per copy (count = 4), got a list of 3");
	expectRefusal(f, "per_copy.yaml", text, "[[0, 0, 0]", "mechanisms[0](sstest_mech).offsets",
	              "expected one [x, y, z] or one per copy (count = 4), got 2");
	const char *t2 = HEAD "mechanisms:\n  - {plugin: sstest_mech, count: 9, body_a: lower, stiffness: 1}\n";
	expectRefusal(f, "count.yaml", t2, "9", "mechanisms[0](sstest_mech).count",
	              "plugin 'sstest_mech' allows at most 8 copies, got count = 9");
}

static void test_unknown_body(void **state)
{
	Fx *f = *state;
	const char *text = HEAD "mechanisms:\n  - {plugin: sstest_mech, body_a: lowr, stiffness: 1}\n";
	expectRefusal(f, "body.yaml", text, "lowr", "mechanisms[0](sstest_mech).body_a",
	              "unknown body 'lowr'; did you mean 'lower'? (bodies: lower, upper)");
	const char *t2 = HEAD "relative: [lower, lower2x]\n";
	expectRefusal(f, "body_rel.yaml", t2, "lower2x", "relative[1]", "unknown body 'lower2x'");
}

static void test_dispersion_refusals(void **state)
{
	Fx *f = *state;
	const char *t = HEAD "mechanisms:\n"
	                     "  - plugin: sstest_mech\n"
	                     "    body_a: lower\n"
	                     "    stiffness: 1\n"
	                     "    delay: {nominal: 0, tol: 5 %}\n"
	                     "    layout: {nominal: 2, tol: 1}\n"
	                     "    stroke: {nominal: 0.1, tol: 1 cm, dist: gaussian}\n"
	                     "    order: {nominal: 3, tol: 1}\n";
	expectRefusal(f, "disp_bad.yaml", t, "5 %", "mechanisms[0](sstest_mech).delay.tol",
	              "a tolerance in percent of a zero nominal is zero; give an absolute tolerance in s");
	expectRefusal(f, "disp_bad.yaml", t, "{nominal: 2, tol: 1}", "mechanisms[0](sstest_mech).layout",
	              "cannot be dispersed (NO_DISPERSION)");
	expectRefusal(f, "disp_bad.yaml", t, "gaussian", "mechanisms[0](sstest_mech).stroke.dist",
	              "unknown distribution 'gaussian'");
	expectRefusal(f, "disp_bad.yaml", t, "{nominal: 3, tol: 1}", "mechanisms[0](sstest_mech).order",
	              "an integer parameter cannot be dispersed");
	const char *t2 = "time: {end: 1 s}\nbodies:\n  - {name: a, mass: {nominal: 1, tl: 1}, inertia: {Ix: 1, Iy: 1, Iz: 1}}\n";
	expectRefusal(f, "disp_key.yaml", t2, "tl", "bodies[0].mass.tl", "unknown key 'tl' in a dispersion; did you mean 'tol'?");
	const char *t3 = "time: {end: {nominal: 1, tol: 0.1}}\nbodies:\n  - {name: a, mass: 1, inertia: {Ix: 1, Iy: 1, Iz: 1}}\n";
	expectRefusal(f, "disp_time.yaml", t3, "{nominal", "time.end", "a dispersion is not allowed here");
}

static void test_names(void **state)
{
	Fx *f = *state;
	const char *t = HEAD "mechanisms:\n"
	                     "  - {plugin: sstest_mech, name: s1, body_a: lower, stiffness: 1}\n"
	                     "  - {plugin: sstest_mech, name: s1 , body_a: lower, stiffness: 1}\n";
	expectRefusal(f, "dup_name.yaml", t, "s1 ,", "mechanisms[1].name", "duplicate instance name 's1'");
	const char *t2 = HEAD "mechanisms:\n  - {plugin: sstest_mech, name: 'a b', body_a: lower, stiffness: 1}\n";
	expectRefusal(f, "bad_name.yaml", t2, "a b", "mechanisms[0].name", "may only use letters, digits");
}

static void test_collects_every_error(void **state)
{
	Fx *f = *state;
	const char *t = "time: {end: -1 s, output_stepp: 1}\n"
	                "bodies:\n"
	                "  - {name: a, mass: 2000 s, inertia: {Ix: 1, Iy: 1, Iz: 1}}\n"
	                "  - {name: a, mass: 1, inertia: {Ix: x, Iy: 1, Iz: 1}}\n"
	                "contact: {mode: sometimes}\n"
	                "monte_carlo: {runs: 0}\n";
	assert_null(load(f, "many.yaml", t));
	/* end, output_stepp, mass unit, duplicate body, Ix, contact mode, runs */
	if (f->diag.errors < 7) fail_msg("expected at least 7 errors, got %d:\n%s", f->diag.errors, f->text);
	/* printed in file order */
	int last = 0;
	for (int i = 0; i < f->diag.count; ++i) {
		assert_true(f->diag.items[i].line >= last);
		last = f->diag.items[i].line;
	}
}

static void test_yaml_syntax(void **state)
{
	Fx *f = *state;
	const char *t = "time: {end: 1 s}\nbodies: [\n  {name: a\n";
	assert_null(load(f, "syntax.yaml", t));
	assert_non_null(strstr(f->text, "syntax.yaml:"));
	assert_non_null(strstr(f->text, "YAML syntax"));
	char *out = NULL;
	assert_int_equal(runTool("validate syntax.yaml", &out), 2);
	free(out);
	assert_null(load(f, "empty.yaml", ""));
	assert_non_null(strstr(f->text, "empty"));
	assert_int_equal(runTool("validate does_not_exist.yaml", &out), 2);
	free(out);
}

static void test_alias_bomb(void **state)
{
	Fx *f = *state;
	/* "billion laughs": 10^9 nodes when expanded, under 1 kB of text */
	const char *t = "a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n"
	                "b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
	                "c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b]\n"
	                "d: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c]\n"
	                "e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d]\n"
	                "f: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e]\n"
	                "g: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f]\n"
	                "h: &h [*g, *g, *g, *g, *g, *g, *g, *g, *g]\n"
	                "i: &i [*h, *h, *h, *h, *h, *h, *h, *h, *h]\n"
	                "time: {end: *i}\n";
	assert_true(strlen(t) < 1024);
	struct timespec t0, t1;
	clock_gettime(CLOCK_MONOTONIC, &t0);
	assert_null(load(f, "bomb.yaml", t));
	clock_gettime(CLOCK_MONOTONIC, &t1);
	double secs = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
	/* the refusal comes from counting, not expanding: far below 0.2 s (expanding 10^9
	 * nodes would take minutes and gigabytes) */
	if (secs > 0.2) fail_msg("alias bomb took %.3f s to refuse", secs);
	assert_non_null(strstr(f->text, "aliases here expand to more than 100000 nodes"));
	/* refused at the anchor that crossed the budget (line 6: 9^6 > 1e5), not later */
	assert_non_null(strstr(f->text, "bomb.yaml:6:"));
	assert_int_equal(f->diag.count, 1);
	char *out = NULL;
	assert_int_equal(runTool("validate bomb.yaml", &out), 2);
	free(out);

	const char *undef = "time: {end: *nothing}\n";
	assert_null(load(f, "undef_alias.yaml", undef));
	assert_non_null(strstr(f->text, "alias"));
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test_setup_teardown(test_minimal_without_plugins, setup, teardown),
		cmocka_unit_test_setup_teardown(test_bodies_and_geometry, setup, teardown),
		cmocka_unit_test_setup_teardown(test_plugin_parameters, setup, teardown),
		cmocka_unit_test_setup_teardown(test_dispersions, setup, teardown),
		cmocka_unit_test_setup_teardown(test_json_scenario, setup, teardown),
		cmocka_unit_test_setup_teardown(test_aliases_and_merge, setup, teardown),
		cmocka_unit_test_setup_teardown(test_unknown_key, setup, teardown),
		cmocka_unit_test_setup_teardown(test_unknown_plugin, setup, teardown),
		cmocka_unit_test_setup_teardown(test_wrong_type, setup, teardown),
		cmocka_unit_test_setup_teardown(test_out_of_bounds, setup, teardown),
		cmocka_unit_test_setup_teardown(test_missing_required, setup, teardown),
		cmocka_unit_test_setup_teardown(test_wrong_unit_kind, setup, teardown),
		cmocka_unit_test_setup_teardown(test_per_copy_length, setup, teardown),
		cmocka_unit_test_setup_teardown(test_unknown_body, setup, teardown),
		cmocka_unit_test_setup_teardown(test_dispersion_refusals, setup, teardown),
		cmocka_unit_test_setup_teardown(test_names, setup, teardown),
		cmocka_unit_test_setup_teardown(test_collects_every_error, setup, teardown),
		cmocka_unit_test_setup_teardown(test_yaml_syntax, setup, teardown),
		cmocka_unit_test_setup_teardown(test_alias_bomb, setup, teardown),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
