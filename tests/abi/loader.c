/*
 * What the plugin loader opens and trusts, through the tool (issue 16, "Plugins and paths"):
 *  - only the plugins a scenario names are opened: the marker plugin's start-up code leaves
 *    a file, and validate/run of a scenario whose plugin folder holds it but does not name
 *    it must not leave that file (the `plugins` listing, which scans, does: so the marker
 *    itself is shown to work);
 *  - a relative STAGESEP_PLUGIN_PATH entry is ignored with a warning;
 *  - a plugin folder or file writable by every user is refused, with the fix;
 *  - validate reports the folders a scenario's plugin_paths load code from.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sstest.h"

#define WORK SS_BUILD_DIR "/tests/abi/loader_work"

static int exists(const char *path)
{
	struct stat st;
	return stat(path, &st) == 0;
}

int main(void)
{
	char cmd[16384], out[1 << 15];
	const char *marker = WORK "/marker.txt";
	if (system("rm -rf '" WORK "' && mkdir -p '" WORK "'") != 0) return 1;

	/* 1. the marker's folder is on the path; the scenario names spring only */
	const char *sc = WORK "/spring_only.yaml";
	FILE *fp = fopen(sc, "w");
	if (!fp) return 1;
	fprintf(fp,
	        "name: spring_only\n"
	        "plugin_paths: [\"%s\"]\n"
	        "time: {end: 0.02 s, output_step: 0.01 s}\n"
	        "bodies:\n"
	        "  - {name: lower, mass: 100 kg, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2}}\n"
	        "  - {name: upper, mass: 10 kg, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2}}\n"
	        "mechanisms:\n"
	        "  - {plugin: spring, body_a: lower, body_b: upper, stiffness: 1000 N/m, stroke: 0.01 m}\n"
	        "  - {plugin: sprng, body_a: lower, body_b: upper}\n",
	        SS_FAULT_DIR);
	fclose(fp);
	/* a misspelt plugin makes the loader suggest names: from file names, opening nothing */
	snprintf(cmd, sizeof cmd, "SS_FAULT_MARKER='%s' '%s' validate '%s' 2>&1", marker, SS_TOOL, sc);
	int st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 2 && strstr(out, "did you mean 'spring'?"), "validate suggests 'spring' for 'sprng'", out);
	sst_check(!exists(marker), "validate (with a suggestion) opened no plugin the scenario does not name", out);
	/* the same scenario without the misspelt one: validate and run */
	fp = fopen(sc, "w");
	if (!fp) return 1;
	fprintf(fp,
	        "name: spring_only\n"
	        "plugin_paths: [\"%s\"]\n"
	        "time: {end: 0.02 s, output_step: 0.01 s}\n"
	        "bodies:\n"
	        "  - {name: lower, mass: 100 kg, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2}}\n"
	        "  - {name: upper, mass: 10 kg, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2}}\n"
	        "mechanisms:\n"
	        "  - {plugin: spring, body_a: lower, body_b: upper, stiffness: 1000 N/m, stroke: 0.01 m}\n",
	        SS_FAULT_DIR);
	fclose(fp);
	snprintf(cmd, sizeof cmd, "SS_FAULT_MARKER='%s' '%s' validate '%s' 2>&1", marker, SS_TOOL, sc);
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 0, "validate of the spring-only scenario passes", out);
	sst_check(!exists(marker), "validate opened no plugin the scenario does not name", out);
	sst_check(strstr(out, "note: this scenario loads code from " SS_FAULT_DIR " (plugin_paths)") != NULL,
	      "validate reports the scenario's plugin folder", out);
	snprintf(cmd, sizeof cmd, "SS_FAULT_MARKER='%s' '%s' run '%s' -o '%s/spring_only.run' --quiet 2>&1", marker,
	         SS_TOOL, sc, WORK);
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 0, "run of the spring-only scenario passes", out);
	sst_check(!exists(marker), "run opened no plugin the scenario does not name", out);
	/* the listing scans every file (documented): the marker's code runs, so the check above can fail */
	snprintf(cmd, sizeof cmd, "SS_FAULT_MARKER='%s' STAGESEP_PLUGIN_PATH='%s' '%s' plugins 2>&1", marker,
	         SS_FAULT_DIR, SS_TOOL);
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 0 && exists(marker), "the plugins listing opens every file (the marker works)", out);

	/* 2. a relative STAGESEP_PLUGIN_PATH entry: ignored with a warning, its plugins not found */
	remove(marker);
	char dir[8192];
	snprintf(dir, sizeof dir, "%s/..", SS_FAULT_DIR);
	fp = fopen(WORK "/relative.yaml", "w");
	if (!fp) return 1;
	fprintf(fp, "name: relative\n"
	            "time: {end: 0.02 s}\n"
	            "bodies:\n"
	            "  - {name: lower, mass: 100 kg, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2}}\n"
	            "  - {name: upper, mass: 10 kg, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2}}\n"
	            "mechanisms:\n"
	            "  - {plugin: faultmarker, body: upper}\n");
	fclose(fp);
	snprintf(cmd, sizeof cmd, "cd '%s' && SS_FAULT_MARKER='%s' STAGESEP_PLUGIN_PATH=faults '%s' validate '%s' 2>&1",
	         dir, marker, SS_TOOL, WORK "/relative.yaml");
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 2 && strstr(out, "STAGESEP_PLUGIN_PATH entry 'faults' is not an absolute folder: ignored"),
	      "a relative STAGESEP_PLUGIN_PATH entry is ignored with a warning", out);
	sst_check(!exists(marker), "nothing was loaded from the relative entry", out);
	snprintf(cmd, sizeof cmd, "SS_FAULT_MARKER='%s' STAGESEP_PLUGIN_PATH='%s' '%s' validate '%s' 2>&1", marker,
	         SS_FAULT_DIR, SS_TOOL, WORK "/relative.yaml");
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 0 && exists(marker), "the same folder given absolute is used", out);

	/* 3. world-writable folder, then world-writable file, then both fixed */
	const char *open_dir = WORK "/open";
	snprintf(cmd, sizeof cmd, "mkdir -p '%s' && cp '%s/faultnan.so' '%s/' && chmod 0777 '%s' && chmod 0644 '%s/faultnan.so'",
	         open_dir, SS_FAULT_DIR, open_dir, open_dir, open_dir);
	if (system(cmd) != 0) return 1;
	fp = fopen(WORK "/open.yaml", "w");
	if (!fp) return 1;
	fprintf(fp, "name: open\n"
	            "plugin_paths: [\"%s\"]\n"
	            "time: {end: 0.02 s}\n"
	            "bodies:\n"
	            "  - {name: lower, mass: 100 kg, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2}}\n"
	            "  - {name: upper, mass: 10 kg, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2}}\n"
	            "mechanisms:\n"
	            "  - {plugin: faultnan, body: upper, at: 1 s}\n",
	        open_dir);
	fclose(fp);
	snprintf(cmd, sizeof cmd, "'%s' validate '%s' 2>&1", SS_TOOL, WORK "/open.yaml");
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 2 && strstr(out, "plugin folder is writable by every user (mode 0777): refused") &&
	          strstr(out, "chmod o-w"),
	      "a world-writable plugin folder is refused with the fix", out);
	snprintf(cmd, sizeof cmd, "chmod 0755 '%s' && chmod 0666 '%s/faultnan.so'", open_dir, open_dir);
	if (system(cmd) != 0) return 1;
	snprintf(cmd, sizeof cmd, "'%s' validate '%s' 2>&1", SS_TOOL, WORK "/open.yaml");
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 2 && strstr(out, "plugin file is writable by every user (mode 0666): refused"),
	      "a world-writable plugin file is refused", out);
	snprintf(cmd, sizeof cmd, "chmod 0644 '%s/faultnan.so'", open_dir);
	if (system(cmd) != 0) return 1;
	snprintf(cmd, sizeof cmd, "'%s' validate '%s' 2>&1", SS_TOOL, WORK "/open.yaml");
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 0, "the same folder and file, not writable by others, are used", out);

	/* 4. a folder above the plugin folder writable by every user (no sticky bit) */
	snprintf(cmd, sizeof cmd, "mkdir -p '%s/wide/plugins' && cp '%s/faultnan.so' '%s/wide/plugins/' && chmod 0777 '%s/wide'",
	         WORK, SS_FAULT_DIR, WORK, WORK);
	if (system(cmd) != 0) return 1;
	fp = fopen(WORK "/wide.yaml", "w");
	if (!fp) return 1;
	fprintf(fp, "name: wide\n"
	            "plugin_paths: [\"%s/wide/plugins\"]\n"
	            "time: {end: 0.02 s}\n"
	            "bodies:\n"
	            "  - {name: lower, mass: 100 kg, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2}}\n"
	            "  - {name: upper, mass: 10 kg, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2}}\n"
	            "mechanisms:\n"
	            "  - {plugin: faultnan, body: upper, at: 1 s}\n",
	        WORK);
	fclose(fp);
	snprintf(cmd, sizeof cmd, "'%s' validate '%s' 2>&1", SS_TOOL, WORK "/wide.yaml");
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 2 && strstr(out, "which every user can write (mode 0777, no sticky bit): refused"),
	      "a plugin folder inside a world-writable folder is refused", out);
	snprintf(cmd, sizeof cmd, "chmod 1777 '%s/wide'", WORK);
	if (system(cmd) != 0) return 1;
	snprintf(cmd, sizeof cmd, "'%s' validate '%s' 2>&1", SS_TOOL, WORK "/wide.yaml");
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 0, "... but not inside a sticky one (as /tmp)", out);

	if (!sst_failures) system("rm -rf '" WORK "'");
	return sst_finish(sst_failures);
}
