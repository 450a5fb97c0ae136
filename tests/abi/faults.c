/*
 * A single run keeps the campaign's promise (issue 16, "Plugin faults in a single run"),
 * through the tool: a mechanism that segfaults, aborts, calls exit(0) or never returns (from
 * t >= 0.05 s on) ends `stagesep run` with exit status 3 and a message naming the plugin,
 * the instance, the signal or cause and the simulated time reached, leaves no temporary
 * file, and summary.json says the run failed. A non-finite force names the instance, the
 * quantity and its onset time; a run whose step size collapses stops at the step limit with
 * the likely cause. The time reached must lie in (0, 0.05] s: the fault starts at 0.05 s and
 * the last completed step is before it.
 */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sstest.h"

#define WORK SS_BUILD_DIR "/tests/abi/faults_work"

static void writeScenario(const char *path, const char *plugin, const char *extra)
{
	FILE *fp = fopen(path, "w");
	if (!fp) {
		perror(path);
		exit(1);
	}
	fprintf(fp,
	        "name: fault\n"
	        "plugin_paths: [\"%s\"]\n"
	        "time: {end: 0.2 s, output_step: 0.01 s}\n"
	        "bodies:\n"
	        "  - {name: lower, mass: 100 kg, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2}}\n"
	        "  - {name: upper, mass: 10 kg, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2}}\n"
	        "mechanisms:\n"
	        "  - {plugin: spring, body_a: lower, body_b: upper, stiffness: %s, stroke: 0.01 m}\n",
	        SS_FAULT_DIR, extra ? extra : "1000 N/m");
	if (plugin) fprintf(fp, "  - {plugin: %s, name: culprit, body: upper, at: 0.05 s}\n", plugin);
	fclose(fp);
}

/* no *.tmp.* file left in the folder */
static int noTemporaries(const char *dir)
{
	DIR *d = opendir(dir);
	if (!d) return 1;
	int clean = 1;
	for (struct dirent *e; (e = readdir(d));)
		if (strstr(e->d_name, ".tmp.")) {
			printf("     left behind: %s/%s\n", dir, e->d_name);
			clean = 0;
		}
	closedir(d);
	return clean;
}

static int fileContains(const char *path, const char *needle)
{
	FILE *fp = fopen(path, "r");
	if (!fp) return 0;
	static char buf[1 << 16];
	size_t n = fread(buf, 1, sizeof buf - 1, fp);
	buf[n] = 0;
	fclose(fp);
	return strstr(buf, needle) != NULL;
}

/* the number after "after t = " (or "reached t = ") in the output; -1 when absent */
static double timeReached(const char *out)
{
	const char *p = strstr(out, "after t = ");
	if (!p) p = strstr(out, "of wall time at t = ");
	if (!p) p = strstr(out, "reached t = ");
	if (!p) return -1;
	p = strstr(p, "t = ") + 4;
	return strtod(p, NULL);
}

static void fault(const char *plugin, const char *cause, const char *options)
{
	char sc[512], dir[512], cmd[4096], out[1 << 15], what[256];
	snprintf(sc, sizeof sc, WORK "/%s.yaml", plugin);
	snprintf(dir, sizeof dir, WORK "/%s.run", plugin);
	writeScenario(sc, plugin, NULL);
	/* an earlier run's results in the folder must not pass for this run's */
	snprintf(cmd, sizeof cmd, "mkdir -p '%s' && echo stale > '%s/history.csv'", dir, dir);
	if (system(cmd) != 0) exit(1);
	snprintf(cmd, sizeof cmd, "timeout 60 '%s' run '%s' -o '%s' --quiet %s 2>&1", SS_TOOL, sc, dir, options);
	int st = sst_sh(cmd, out, sizeof out);
	printf("%s: exit %d: %s", plugin, st, out);
	snprintf(what, sizeof what, "%s: exit status 3", plugin);
	sst_check(st == 3, what, out);
	snprintf(what, sizeof what, "%s: the message names the plugin, the instance and '%s'", plugin, cause);
	char needle[256];
	snprintf(needle, sizeof needle, "plugin '%s' (instance 'culprit'", plugin);
	sst_check(strstr(out, needle) && strstr(out, cause), what, out);
	double t = timeReached(out);
	snprintf(what, sizeof what, "%s: the simulated time reached (%g s) is in (0, 0.05] s", plugin, t);
	sst_check(t > 0 && t <= 0.05, what, out);
	snprintf(what, sizeof what, "%s: no temporary file left, no stale history.csv", plugin);
	char hist[600];
	snprintf(hist, sizeof hist, "%s/history.csv", dir);
	sst_check(noTemporaries(dir) && access(hist, F_OK) != 0, what, out);
	char sum[600];
	snprintf(sum, sizeof sum, "%s/summary.json", dir);
	snprintf(what, sizeof what, "%s: summary.json says the run failed", plugin);
	sst_check(fileContains(sum, "\"status\": \"failed\"") || fileContains(sum, "\"status\":\"failed\""), what, out);
}

int main(void)
{
	if (system("rm -rf '" WORK "' && mkdir -p '" WORK "'") != 0) return 1;
	fault("faultsegv", "signal 11 (Segmentation fault)", "");
	fault("faultabort", "signal 6 (Aborted)", "");
	fault("faultexit", "called exit(0)", "");
	fault("faultloop", "stopped after 2 s of wall time", "--timeout 2");

	char cmd[4096], out[1 << 15];
	/* a non-finite force: the instance, the quantity and the onset (at = 0.05 s, bisected) */
	writeScenario(WORK "/nan.yaml", "faultnan", NULL);
	snprintf(cmd, sizeof cmd, "'%s' run '%s' -o '%s' --quiet 2>&1", SS_TOOL, WORK "/nan.yaml", WORK "/nan.run");
	int st = sst_sh(cmd, out, sizeof out);
	printf("faultnan: exit %d: %s", st, out);
	sst_check(st == 3 && strstr(out, "plugin instance 'culprit' (plugin faultnan) returned a non-finite force on body "
	                             "'upper' (x component = nan, body frame) at t = 0.05 s"),
	      "a non-finite force names the instance, the quantity and its onset time", out);
	sst_check(strstr(out, "integrator step failed") == NULL, "... instead of 'integrator step failed'", out);

	/* the step limit: the spring-only scenario takes more than 5 steps to its end (0.2 s) */
	writeScenario(WORK "/steps.yaml", NULL, NULL);
	snprintf(cmd, sizeof cmd, "'%s' run '%s' -o '%s' --quiet --max-steps 5 2>&1", SS_TOOL, WORK "/steps.yaml",
	         WORK "/steps.run");
	st = sst_sh(cmd, out, sizeof out);
	printf("steps: exit %d: %s", st, out);
	sst_check(st == 3 && strstr(out, "stopped after 5 integrator steps") && strstr(out, "stiff model") &&
	          strstr(out, "step-size underflow"),
	      "the step limit stops a run and names the likely causes", out);
	snprintf(cmd, sizeof cmd, "'%s' run '%s' -o '%s' --quiet 2>&1", SS_TOOL, WORK "/steps.yaml", WORK "/steps.run");
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 0, "the same run with the default limit succeeds", out);
	/* the scenario's own limit, time.max_steps; the command line's overrides it */
	if (system("sed -i 's/output_step: 0.01 s}/output_step: 0.01 s, max_steps: 7}/' '" WORK "/steps.yaml'") != 0) return 1;
	snprintf(cmd, sizeof cmd, "'%s' run '%s' -o '%s' --quiet 2>&1", SS_TOOL, WORK "/steps.yaml", WORK "/steps.run");
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 3 && strstr(out, "stopped after 7 integrator steps"), "time.max_steps limits the run", out);
	snprintf(cmd, sizeof cmd, "'%s' run '%s' -o '%s' --quiet --max-steps 0 2>&1", SS_TOOL, WORK "/steps.yaml",
	         WORK "/steps.run");
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 0, "--max-steps 0 lifts it", out);

	/* the lock: a second run on a folder a running one holds is refused with its pid */
	writeScenario(WORK "/hold.yaml", "faultloop", NULL);
	snprintf(cmd, sizeof cmd, "'%s' run '%s' -o '%s' --quiet --timeout 60 > '%s' 2>&1 & echo $!", SS_TOOL,
	         WORK "/hold.yaml", WORK "/hold.run", WORK "/hold.log");
	sst_sh(cmd, out, sizeof out);
	long holder = strtol(out, NULL, 10);
	sleep(1);
	snprintf(cmd, sizeof cmd, "'%s' run '%s' -o '%s' --quiet 2>&1", SS_TOOL, WORK "/nan.yaml", WORK "/hold.run");
	st = sst_sh(cmd, out, sizeof out);
	char needle[128];
	snprintf(needle, sizeof needle, "in use by another stagesep (pid %ld holds", holder);
	printf("second writer: exit %d: %s", st, out);
	sst_check(st == 2 && strstr(out, needle), "a second run on a held folder is refused with the holder's pid", out);
	snprintf(cmd, sizeof cmd, "'%s' mc '%s' -n 2 --overwrite --quiet -o '%s' 2>&1", SS_TOOL, WORK "/nan.yaml",
	         WORK "/hold.run");
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 2 && strstr(out, needle), "... and so is a campaign with --overwrite", out);
	/* SIGTERM to the holder: forwarded to its run's process, which dies; the holder cleans up */
	snprintf(cmd, sizeof cmd, "kill -TERM %ld; while kill -0 %ld 2>/dev/null; do sleep 0.1; done", holder, holder);
	if (system(cmd) != 0) return 1;
	FILE *log = fopen(WORK "/hold.log", "r");
	size_t got = log ? fread(out, 1, sizeof out - 1, log) : 0;
	out[got] = 0;
	if (log) fclose(log);
	sst_check(strstr(out, "the run was interrupted (signal 15") != NULL && noTemporaries(WORK "/hold.run"),
	      "a terminated run says so and leaves no temporary file", out);
	snprintf(cmd, sizeof cmd, "'%s' run '%s' -o '%s' --quiet 2>&1", SS_TOOL, WORK "/nan.yaml", WORK "/hold.run");
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 3 && strstr(out, "in use") == NULL, "once the holder has ended the folder is free", out);

	if (!sst_failures) system("rm -rf '" WORK "'");
	return sst_finish(sst_failures);
}
