/*
 * Install and out-of-tree plugin test.
 *
 * 1. `cmake --install <build> --prefix <tmp>/prefix`, then the installed layout: header,
 *    CMake package files, pkg-config file, tool, in-tree plugins.
 * 2. `pkg-config --cflags stagesep` with PKG_CONFIG_PATH=<prefix>/<libdir>/pkgconfig must give
 *    -I of the installed include folder (the .pc file must follow the prefix it was installed
 *    to, not the one configured), and `--variable=plugindir` the installed plugin folder.
 * 3. Configure and build examples/plugins/pusher with -DCMAKE_PREFIX_PATH=<prefix> (warnings as
 *    errors) and check that it found the installed package, not the build tree.
 * 4. Run `<prefix>/bin/stagesep run scenario.yaml -o out` with STAGESEP_PLUGIN_PATH=<pusher
 *    build>: two bodies at rest (2000 kg and 500 kg), nothing but the pusher, F = 1000 N from
 *    t_on = 0.1 s to t_off = 0.3 s. Momentum: the relative velocity at the end is
 *    F (t_off - t_on) (1/m1 + 1/m2) = 0.5 m/s exactly. Required to 1e-9 relative in
 *    summary.json's relative.final_speed and relative.final_axial_velocity, with dopri5 at its
 *    defaults (rtol 1e-8): the acceleration is piecewise constant and the host steps onto both
 *    breakpoints (restarting there, evaluating the forcing of the interval before a breakpoint
 *    as its left limit), so the integration is exact up to round-off (about 1e-15 relative
 *    per step, some 100 steps). 1e-9 is far above that, and far below what a host that gets the
 *    breakpoints wrong produces: 8.4e-8 measured when the stages at t == t_on see the force
 *    already on (the error controller then only holds it to about rtol), of order h / 0.2 s
 *    when the force is on for a part of a step too long or short.
 *    history.csv must carry the plugin's channel pusher.force[N], and summary.json must name
 *    the plugin with the file it was loaded from (the pusher build folder).
 * 5. The gas_spring example plugin (see there).
 * 6. Embedding: examples/embed (stagesep.h and stagesep::core alone) is configured and built
 *    against the install with CMake, and embed.c once more with a plain compiler line from
 *    `pkg-config --cflags --libs stagesep-core`. Both run examples/paper_cold.yaml; what
 *    they print (status, requirements met, t_final, and ssRunSummary's least clearance and
 *    its time) must equal the installed tool's
 *    summary.json for the same scenario, read here with libfyaml, and the summary.json the
 *    program wrote must carry the tool's clearance minimum and final gap. Exact equality:
 *    the same core, the same build and the same input give bit-identical results (the
 *    numbers are printed and written with 17 digits, which round-trip); any difference means
 *    the embedded run is not the tool's run.
 */
#include <libfyaml.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

static int fails;

#define CHECK(cond, ...)                                                                       \
	do {                                                                                       \
		if (!(cond)) {                                                                         \
			fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__);                              \
			fprintf(stderr, __VA_ARGS__);                                                      \
			fputc('\n', stderr);                                                               \
			++fails;                                                                           \
		}                                                                                      \
	} while (0)

static char work[PATH_MAX], prefix[PATH_MAX], pusherBuild[PATH_MAX];

static void fmt(char *buf, size_t size, const char *f, ...) __attribute__((format(printf, 3, 4)));
static void fmt(char *buf, size_t size, const char *f, ...)
{
	va_list ap;
	va_start(ap, f);
	int n = vsnprintf(buf, size, f, ap);
	va_end(ap);
	if (n < 0 || (size_t)n >= size) {
		fprintf(stderr, "path or command too long\n");
		exit(1);
	}
}

/* Runs a shell command, its output appended to work/log.txt; returns its exit status. */
static int run(const char *cmd)
{
	char full[3 * PATH_MAX];
	fmt(full, sizeof full, "%s >>'%s/log.txt' 2>&1", cmd, work);
	printf("+ %s\n", cmd);
	fflush(stdout);
	int st = system(full);
	if (st == -1 || !WIFEXITED(st))
		return -1;
	return WEXITSTATUS(st);
}

/* Runs a command and captures the first line of its standard output. */
static int capture(const char *cmd, char *out, size_t size)
{
	printf("+ %s\n", cmd);
	FILE *p = popen(cmd, "r");
	if (!p)
		return -1;
	out[0] = '\0';
	if (!fgets(out, (int)size, p))
		out[0] = '\0';
	int st = pclose(p);
	out[strcspn(out, "\r\n")] = '\0';
	return (st != -1 && WIFEXITED(st)) ? WEXITSTATUS(st) : -1;
}

static int exists(const char *path)
{
	struct stat sb;
	return stat(path, &sb) == 0;
}

static void trimTrailingSpace(char *s)
{
	size_t n = strlen(s);
	while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t'))
		s[--n] = '\0';
}

/* realpath equality of two existing folders */
static int samePath(const char *a, const char *b)
{
	char ra[PATH_MAX], rb[PATH_MAX];
	if (!realpath(a, ra) || !realpath(b, rb))
		return 0;
	return strcmp(ra, rb) == 0;
}

static void dumpLog(void)
{
	char path[PATH_MAX + 16];
	fmt(path, sizeof path, "%s/log.txt", work);
	FILE *f = fopen(path, "r");
	if (!f)
		return;
	fprintf(stderr, "---- %s ----\n", path);
	char line[1024];
	while (fgets(line, sizeof line, f))
		fputs(line, stderr);
	fclose(f);
}

static const char *scalarAt(struct fy_node *root, const char *path)
{
	struct fy_node *n = fy_node_by_path(root, path, FY_NT, FYNWF_DONT_FOLLOW);
	if (!n || !fy_node_is_scalar(n))
		return NULL;
	return fy_node_get_scalar0(n);
}

static int numberAt(struct fy_node *root, const char *path, double *v)
{
	const char *s = scalarAt(root, path);
	if (!s)
		return 0;
	char *end;
	*v = strtod(s, &end);
	return end != s && *end == '\0';
}

/* The value of "key VALUE" in a file of such lines (the embed program's output); 0 if absent. */
static int printedValue(const char *file, const char *key, char *value, size_t size)
{
	FILE *f = fopen(file, "r");
	if (!f)
		return 0;
	char line[1024];
	size_t n = strlen(key);
	int found = 0;
	while (!found && fgets(line, sizeof line, f)) {
		if (strncmp(line, key, n) == 0 && line[n] == ' ') {
			line[strcspn(line, "\r\n")] = '\0';
			fmt(value, size, "%s", line + n + 1);
			found = 1;
		}
	}
	fclose(f);
	return found;
}

static int printedNumber(const char *file, const char *key, double *v)
{
	char text[256];
	if (!printedValue(file, key, text, sizeof text))
		return 0;
	char *end;
	*v = strtod(text, &end);
	return end != text && *end == '\0';
}

/* 1 when every entry of summary.json's requirements[] has pass: true */
static int allRequirementsPass(struct fy_node *root)
{
	struct fy_node *reqs = fy_node_by_path(root, "/requirements", FY_NT, FYNWF_DONT_FOLLOW);
	if (!reqs || !fy_node_is_sequence(reqs))
		return 1; /* no requirements: trivially met, as ssRunToFolder reports it */
	void *iter = NULL;
	struct fy_node *item;
	while ((item = fy_node_sequence_iterate(reqs, &iter)) != NULL) {
		const char *pass = scalarAt(item, "/pass");
		if (!pass || strcmp(pass, "true") != 0)
			return 0;
	}
	return 1;
}

/* Compares one embed program's output (printed lines in printedFile, its folder outDir) with
 * the tool's summary.json (toolRoot). */
static void compareEmbedRun(const char *label, const char *printedFile, const char *outDir,
                            struct fy_node *toolRoot)
{
	char status[64] = "";
	double reqMet = NAN, tFinal = NAN, toolTFinal = NAN;
	CHECK(printedValue(printedFile, "status", status, sizeof status), "%s printed no status", label);
	CHECK(printedNumber(printedFile, "requirements_met", &reqMet), "%s printed no requirements_met", label);
	CHECK(printedNumber(printedFile, "t_final", &tFinal), "%s printed no t_final", label);
	const char *toolStatus = scalarAt(toolRoot, "/status");
	CHECK(numberAt(toolRoot, "/t_final", &toolTFinal), "the tool's summary.json has no t_final");
	const int toolReqMet = allRequirementsPass(toolRoot);
	printf("%s: status %s, requirements_met %g, t_final %.17g; tool: status %s, requirements met %d, "
	       "t_final %.17g\n",
	       label, status, reqMet, tFinal, toolStatus ? toolStatus : "(none)", toolReqMet, toolTFinal);
	CHECK(toolStatus && strcmp(status, toolStatus) == 0, "%s status '%s' != the tool's '%s'", label, status,
	      toolStatus ? toolStatus : "(none)");
	CHECK(reqMet == toolReqMet, "%s requirements_met %g != the tool's %d", label, reqMet, toolReqMet);
	CHECK(tFinal == toolTFinal, "%s t_final %.17g != the tool's %.17g", label, tFinal, toolTFinal);
	/* ssRunSummary's clearance (API 2) against the tool's summary.json */
	const char *printedKeys[] = {"min_clearance", "t_min_clearance"}, *toolKeys[] = {"/clearance/min", "/clearance/t_min"};
	for (int i = 0; i < 2; ++i) {
		double mine = NAN, tool = NAN;
		CHECK(printedNumber(printedFile, printedKeys[i], &mine), "%s printed no %s", label, printedKeys[i]);
		CHECK(numberAt(toolRoot, toolKeys[i], &tool), "the tool's summary.json has no %s", toolKeys[i]);
		CHECK(mine == tool, "%s printed %s %.17g != the tool's %s %.17g", label, printedKeys[i], mine, toolKeys[i],
		      tool);
	}

	char path[PATH_MAX + 32];
	fmt(path, sizeof path, "%s/summary.json", outDir);
	struct fy_parse_cfg pcfg;
	memset(&pcfg, 0, sizeof pcfg);
	pcfg.flags = FYPCF_QUIET;
	struct fy_document *doc = fy_document_build_from_file(&pcfg, path);
	CHECK(doc != NULL, "%s wrote no readable %s", label, path);
	if (!doc)
		return;
	const char *keys[] = {"/clearance/min", "/clearance/t_min", "/relative/final_gap"};
	for (size_t i = 0; i < sizeof keys / sizeof keys[0]; ++i) {
		double mine = NAN, tool = NAN;
		CHECK(numberAt(fy_document_root(doc), keys[i], &mine), "%s summary.json has no %s", label, keys[i]);
		CHECK(numberAt(toolRoot, keys[i], &tool), "the tool's summary.json has no %s", keys[i]);
		printf("%s: %s %.17g, tool %.17g\n", label, keys[i], mine, tool);
		CHECK(mine == tool, "%s %s %.17g != the tool's %.17g", label, keys[i], mine, tool);
	}
	fy_document_destroy(doc);
}

/* 6. a program embedding the installed core (see the top of the file) */
static void checkEmbedding(void)
{
	char cmd[4 * PATH_MAX], path[2 * PATH_MAX], embedBuild[PATH_MAX], libs[2 * PATH_MAX];
	const char *installed[] = {
		SS_INSTALL_INCLUDEDIR "/stagesep/stagesep.h",
		SS_INSTALL_LIBDIR "/libstagesep_core.a",
		SS_INSTALL_LIBDIR "/pkgconfig/stagesep-core.pc",
	};
	for (size_t i = 0; i < sizeof installed / sizeof installed[0]; ++i) {
		fmt(path, sizeof path, "%s/%s", prefix, installed[i]);
		CHECK(exists(path), "not installed: %s", path);
	}
	fmt(embedBuild, sizeof embedBuild, "%s/embed-build", work);
	fmt(cmd, sizeof cmd,
	    "'%s' -S '%s/examples/embed' -B '%s' -DCMAKE_PREFIX_PATH='%s' "
	    "-DCMAKE_C_COMPILER='%s' -DCMAKE_C_FLAGS=-Werror -DCMAKE_BUILD_TYPE=Release "
	    "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF",
	    SS_CMAKE, SS_SOURCE_DIR, embedBuild, prefix, SS_C_COMPILER);
	CHECK(run(cmd) == 0, "configuring examples/embed failed");
	fmt(cmd, sizeof cmd, "'%s' --build '%s' -j2", SS_CMAKE, embedBuild);
	CHECK(run(cmd) == 0, "building examples/embed failed");

	/* the same program from pkg-config alone (PKG_CONFIG_PATH is the install's, set above) */
	fmt(cmd, sizeof cmd, "'%s' --cflags --libs stagesep-core", SS_PKG_CONFIG);
	CHECK(capture(cmd, libs, sizeof libs) == 0, "pkg-config --cflags --libs stagesep-core failed");
	printf("  -> '%s'\n", libs);
	fmt(cmd, sizeof cmd,
	    "'%s' -std=c11 -Wall -Wextra -Werror -DEMBED_PLUGIN_DIR='\"%s/%s\"' '%s/examples/embed/embed.c' "
	    "-o '%s/embed-pc' %s",
	    SS_C_COMPILER, prefix, SS_INSTALL_PLUGIN_SUBDIR, SS_SOURCE_DIR, work, libs);
	CHECK(run(cmd) == 0, "compiling embed.c with pkg-config stagesep-core failed");
	if (fails)
		return;

	/* the installed tool's run is the reference; the plugin path left by step 5 is cleared so
	 * that all three find the installed plugins only */
	unsetenv("STAGESEP_PLUGIN_PATH");
	fmt(cmd, sizeof cmd, "cd '%s' && '%s/%s/stagesep' run examples/paper_cold.yaml -o '%s/tool-out'",
	    SS_SOURCE_DIR, prefix, SS_INSTALL_BINDIR, work);
	CHECK(run(cmd) == 0, "stagesep run examples/paper_cold.yaml failed");
	fmt(cmd, sizeof cmd, "(cd '%s' && '%s/embed' examples/paper_cold.yaml '%s/embed-out' >'%s/embed.txt')",
	    SS_SOURCE_DIR, embedBuild, work, work);
	CHECK(run(cmd) == 0, "examples/embed's program failed");
	fmt(cmd, sizeof cmd, "(cd '%s' && '%s/embed-pc' examples/paper_cold.yaml '%s/embed-pc-out' >'%s/embed-pc.txt')",
	    SS_SOURCE_DIR, work, work, work);
	CHECK(run(cmd) == 0, "the pkg-config build of embed.c failed");
	if (fails)
		return;

	fmt(path, sizeof path, "%s/tool-out/summary.json", work);
	struct fy_parse_cfg pcfg;
	memset(&pcfg, 0, sizeof pcfg);
	pcfg.flags = FYPCF_QUIET;
	struct fy_document *doc = fy_document_build_from_file(&pcfg, path);
	CHECK(doc != NULL, "cannot read %s", path);
	if (!doc)
		return;
	char printed[PATH_MAX + 32], outDir[PATH_MAX + 32];
	fmt(printed, sizeof printed, "%s/embed.txt", work);
	fmt(outDir, sizeof outDir, "%s/embed-out", work);
	compareEmbedRun("embed (CMake)", printed, outDir, fy_document_root(doc));
	fmt(printed, sizeof printed, "%s/embed-pc.txt", work);
	fmt(outDir, sizeof outDir, "%s/embed-pc-out", work);
	compareEmbedRun("embed (pkg-config)", printed, outDir, fy_document_root(doc));
	fy_document_destroy(doc);
}

int main(void)
{
	char cmd[4 * PATH_MAX], path[2 * PATH_MAX], out[2 * PATH_MAX];
	fmt(work, sizeof work, "%s", SS_TEST_WORK_DIR);
	fmt(prefix, sizeof prefix, "%s/prefix", work);
	fmt(pusherBuild, sizeof pusherBuild, "%s/pusher-build", work);
	fmt(cmd, sizeof cmd, "'%s' -E rm -rf '%s'", SS_CMAKE, work);
	if (system(cmd) != 0 || mkdir(work, 0777) != 0) {
		fprintf(stderr, "cannot make %s\n", work);
		return 1;
	}

	/* 1. install */
	fmt(cmd, sizeof cmd, "'%s' --install '%s' --prefix '%s'", SS_CMAKE, SS_BUILD_DIR, prefix);
	CHECK(run(cmd) == 0, "cmake --install failed");
	const char *expected[] = {
		SS_INSTALL_INCLUDEDIR "/stagesep/plugin.h",
		SS_INSTALL_INCLUDEDIR "/stagesep/plugin_aux.h",
		SS_INSTALL_LIBDIR "/cmake/stagesep/stagesepConfig.cmake",
		SS_INSTALL_LIBDIR "/cmake/stagesep/stagesepConfigVersion.cmake",
		SS_INSTALL_LIBDIR "/cmake/stagesep/StagesepPlugin.cmake",
		SS_INSTALL_LIBDIR "/pkgconfig/stagesep.pc",
		SS_INSTALL_BINDIR "/stagesep",
		SS_INSTALL_PLUGIN_SUBDIR "/dopri5.so",
		SS_INSTALL_PLUGIN_SUBDIR "/rk4.so",
	};
	for (size_t i = 0; i < sizeof expected / sizeof expected[0]; ++i) {
		fmt(path, sizeof path, "%s/%s", prefix, expected[i]);
		CHECK(exists(path), "not installed: %s", path);
	}
	if (fails) {
		dumpLog();
		return 1;
	}

	/* 2. pkg-config */
	fmt(path, sizeof path, "%s/%s/pkgconfig", prefix, SS_INSTALL_LIBDIR);
	setenv("PKG_CONFIG_PATH", path, 1);
	fmt(cmd, sizeof cmd, "'%s' --cflags stagesep", SS_PKG_CONFIG);
	int rc = capture(cmd, out, sizeof out);
	trimTrailingSpace(out);
	printf("  -> '%s'\n", out);
	char inc[PATH_MAX];
	fmt(inc, sizeof inc, "%s/%s", prefix, SS_INSTALL_INCLUDEDIR);
	CHECK(rc == 0 && strncmp(out, "-I", 2) == 0 && strchr(out, ' ') == NULL && samePath(out + 2, inc),
	      "pkg-config --cflags gave '%s', expected -I%s", out, inc);
	fmt(cmd, sizeof cmd, "'%s' --variable=plugindir stagesep", SS_PKG_CONFIG);
	rc = capture(cmd, out, sizeof out);
	printf("  -> '%s'\n", out);
	fmt(path, sizeof path, "%s/%s", prefix, SS_INSTALL_PLUGIN_SUBDIR);
	CHECK(rc == 0 && samePath(out, path), "pkg-config plugindir '%s', expected %s", out, path);

	/* 3. the out-of-tree plugin */
	fmt(cmd, sizeof cmd,
	    "'%s' -S '%s/examples/plugins/pusher' -B '%s' -DCMAKE_PREFIX_PATH='%s' "
	    "-DCMAKE_C_COMPILER='%s' -DCMAKE_C_FLAGS=-Werror -DCMAKE_BUILD_TYPE=Release "
	    "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF",
	    SS_CMAKE, SS_SOURCE_DIR, pusherBuild, prefix, SS_C_COMPILER);
	CHECK(run(cmd) == 0, "configuring the pusher plugin failed");
	fmt(cmd, sizeof cmd, "'%s' --build '%s' -j2", SS_CMAKE, pusherBuild);
	CHECK(run(cmd) == 0, "building the pusher plugin failed");
	fmt(path, sizeof path, "%s/pusher.so", pusherBuild);
	CHECK(exists(path), "no %s", path);
	/* it used the installed package */
	fmt(cmd, sizeof cmd, "'%s' -L -N '%s' | grep '^stagesep_DIR' | sed 's/^[^=]*=//'", SS_CMAKE, pusherBuild);
	capture(cmd, out, sizeof out);
	fmt(path, sizeof path, "%s/%s/cmake/stagesep", prefix, SS_INSTALL_LIBDIR);
	CHECK(samePath(out, path), "stagesep_DIR is '%s', not the installed %s", out, path);
	if (fails) {
		dumpLog();
		return 1;
	}

	/* 4. run the installed tool with the plugin */
	const double F = 1000.0, tOn = 0.1, tOff = 0.3, m1 = 2000.0, m2 = 500.0;
	fmt(path, sizeof path, "%s/scenario.yaml", work);
	FILE *f = fopen(path, "w");
	if (!f) {
		fprintf(stderr, "cannot write %s\n", path);
		return 1;
	}
	fprintf(f,
	        "name: pusher_install\n"
	        "description: \"out-of-tree pusher plugin, install test\"\n"
	        "time: {end: 0.5 s, output_step: 10 ms}\n"
	        "integrator: {plugin: dopri5}\n"
	        "bodies:\n"
	        "  - name: lower\n"
	        "    mass: %g kg\n"
	        "    inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	        "    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
	        "  - name: upper\n"
	        "    mass: %g kg\n"
	        "    inertia: {Ix: 300 kg m^2, Iy: 2000 kg m^2, Iz: 2000 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	        "    initial: {position: [4, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
	        "relative: [lower, upper]\n"
	        "mechanisms:\n"
	        "  - plugin: pusher\n"
	        "    body_a: lower\n"
	        "    body_b: upper\n"
	        "    force: %g N\n"
	        "    t_on: %g s\n"
	        "    t_off: %g s\n",
	        m1, m2, F, tOn, tOff);
	fclose(f);
	setenv("STAGESEP_PLUGIN_PATH", pusherBuild, 1);
	fmt(cmd, sizeof cmd, "cd '%s' && '%s/%s/stagesep' run scenario.yaml -o out", work, prefix,
	    SS_INSTALL_BINDIR);
	rc = run(cmd);
	CHECK(rc == 0, "stagesep run exited with %d", rc);

	fmt(path, sizeof path, "%s/out/summary.json", work);
	struct fy_parse_cfg pcfg;
	memset(&pcfg, 0, sizeof pcfg);
	pcfg.flags = FYPCF_QUIET;
	struct fy_document *doc = fy_document_build_from_file(&pcfg, path);
	CHECK(doc != NULL, "cannot read %s", path);
	if (doc) {
		struct fy_node *root = fy_document_root(doc);
		const double dv = F * (tOff - tOn) * (1.0 / m1 + 1.0 / m2);
		double speed = NAN, axial = NAN;
		CHECK(numberAt(root, "/relative/final_speed", &speed), "no relative.final_speed");
		CHECK(numberAt(root, "/relative/final_axial_velocity", &axial), "no relative.final_axial_velocity");
		printf("relative velocity: final_speed %.17g, final_axial_velocity %.17g, expected %.17g m/s\n",
		       speed, axial, dv);
		CHECK(fabs(speed - dv) <= 1e-9 * dv, "final_speed %.17g != %.17g (rel. error %.3e)", speed,
		      dv, fabs(speed - dv) / dv);
		CHECK(fabs(axial - dv) <= 1e-9 * dv, "final_axial_velocity %.17g != %.17g (rel. error %.3e)",
		      axial, dv, fabs(axial - dv) / dv);
		const char *status = scalarAt(root, "/status");
		CHECK(status && strcmp(status, "ok") == 0, "status '%s'", status ? status : "(none)");
		/* the summary names the out-of-tree plugin and the file it came from */
		struct fy_node *plugins = fy_node_by_path(root, "/plugins", FY_NT, FYNWF_DONT_FOLLOW);
		int found = 0;
		if (plugins && fy_node_is_sequence(plugins)) {
			void *iter = NULL;
			struct fy_node *item;
			while ((item = fy_node_sequence_iterate(plugins, &iter)) != NULL) {
				/* BRIEF.md names the key "name"; the writer may say "plugin" */
				const char *name = scalarAt(item, "/name"), *file = scalarAt(item, "/file");
				if (!name)
					name = scalarAt(item, "/plugin");
				if (name && strcmp(name, "pusher") == 0) {
					char dir[PATH_MAX];
					fmt(dir, sizeof dir, "%s", file ? file : "");
					char *slash = strrchr(dir, '/');
					if (slash)
						*slash = '\0';
					found = file && samePath(dir, pusherBuild);
				}
			}
		}
		CHECK(found, "summary.json plugins[] has no pusher loaded from %s", pusherBuild);
		fy_document_destroy(doc);
	}
	fmt(path, sizeof path, "%s/out/history.csv", work);
	f = fopen(path, "r");
	CHECK(f != NULL, "no %s", path);
	if (f) {
		static char header[1 << 16];
		if (!fgets(header, sizeof header, f))
			header[0] = '\0';
		fclose(f);
		CHECK(strstr(header, "pusher.force[N]") != NULL, "history.csv has no pusher.force[N] column");
	}

	/* 5. the gas-spring example of docs/plugins.md (written on plugin_aux.h): it builds
	 * against the install, passes `plugins --check`, and its scenario separates the stages at
	 * the speed of the energy balance. Four pistons, each W = p0 V0 / (gamma - 1) (1 -
	 * (V0 / (V0 + A L))^(gamma - 1)); two bodies at rest part at sqrt(2 n W / mu). Tolerance
	 * 1e-7 relative: dopri5 at rtol 1e-10 integrates the smooth expansion far better, the
	 * end of stroke is located to 1e-13 s; a wrong exponent or a force left on after the
	 * stroke is off by percent. */
	char gasBuild[PATH_MAX];
	fmt(gasBuild, sizeof gasBuild, "%s/gas-build", work);
	fmt(cmd, sizeof cmd,
	    "'%s' -S '%s/examples/plugins/gas_spring' -B '%s' -DCMAKE_PREFIX_PATH='%s' "
	    "-DCMAKE_C_COMPILER='%s' -DCMAKE_C_FLAGS=-Werror -DCMAKE_BUILD_TYPE=Release "
	    "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF",
	    SS_CMAKE, SS_SOURCE_DIR, gasBuild, prefix, SS_C_COMPILER);
	CHECK(run(cmd) == 0, "configuring the gas_spring plugin failed");
	fmt(cmd, sizeof cmd, "'%s' --build '%s' -j2", SS_CMAKE, gasBuild);
	CHECK(run(cmd) == 0, "building the gas_spring plugin failed");
	setenv("STAGESEP_PLUGIN_PATH", gasBuild, 1);
	fmt(cmd, sizeof cmd, "'%s/%s/stagesep' plugins --check gas_spring", prefix, SS_INSTALL_BINDIR);
	rc = run(cmd);
	CHECK(rc == 0, "plugins --check gas_spring exited with %d", rc);
	fmt(cmd, sizeof cmd, "cd '%s/examples/plugins/gas_spring' && '%s/%s/stagesep' run gas_spring.yaml -o '%s/gas-out'",
	    SS_SOURCE_DIR, prefix, SS_INSTALL_BINDIR, work);
	rc = run(cmd);
	CHECK(rc == 0, "stagesep run gas_spring.yaml exited with %d", rc);
	fmt(path, sizeof path, "%s/gas-out/summary.json", work);
	doc = fy_document_build_from_file(&pcfg, path);
	CHECK(doc != NULL, "cannot read %s", path);
	if (doc) {
		const double p0 = 20e5, A = 20e-4, V0 = 0.2e-3, L = 0.1, gamma = 1.4, n = 4, mu = m1 * m2 / (m1 + m2);
		const double W = p0 * V0 / (gamma - 1) * (1 - pow(V0 / (V0 + A * L), gamma - 1));
		const double v = sqrt(2 * n * W / mu);
		double axial = NAN;
		CHECK(numberAt(fy_document_root(doc), "/relative/final_axial_velocity", &axial), "no relative.final_axial_velocity");
		printf("gas_spring: final_axial_velocity %.17g, energy balance %.17g m/s\n", axial, v);
		CHECK(fabs(axial - v) <= 1e-7 * v, "gas_spring final_axial_velocity %.17g != %.17g (rel. error %.3e)", axial, v,
		      fabs(axial - v) / v);
		fy_document_destroy(doc);
	}
	checkEmbedding();
	if (fails) {
		dumpLog();
		fprintf(stderr, "%d check(s) failed\n", fails);
		return 1;
	}
	printf("install test passed\n");
	return 0;
}
