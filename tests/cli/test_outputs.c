/*
 * Result folders through the tool (issue 16): one exit status for one kind of failure, one
 * writer per folder, and healing a campaign.
 *  - An output folder that cannot be created, or a disk that fills (RLIMIT_FSIZE, the
 *    SIGXFSZ signal ignored, so a write fails with EFBIG as on a full disk), is exit 2 in
 *    both `run` and `mc` (docs/cli.md).
 *  - Two campaigns on one folder: the second (--resume, --overwrite) is refused with the
 *    holder's pid while the first runs; the first completes with exactly N rows.
 *  - `mc --resume --retry-failed` reruns the runs that crashed (faultflaky aborts while
 *    $SS_FAULT_FLAKY is set): runs.csv, envelope.csv and summary.json then equal, byte for
 *    byte, a campaign in which no run failed.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sstest.h"

#define WORK SS_BUILD_DIR "/tests/cli/outputs_work"

static long countLines(const char *path)
{
	FILE *fp = fopen(path, "r");
	if (!fp) return -1;
	long n = 0;
	for (int c; (c = fgetc(fp)) != EOF;) n += c == '\n';
	fclose(fp);
	return n;
}

static int sameFile(const char *a, const char *b)
{
	char cmd[4096], out[256];
	snprintf(cmd, sizeof cmd, "cmp '%s' '%s' 2>&1", a, b);
	return sst_sh(cmd, out, sizeof out) == 0;
}

int main(void)
{
	char cmd[8192], out[1 << 15];
	if (system("rm -rf '" WORK "' && mkdir -p '" WORK "'") != 0) return 1;
	const char *sc = WORK "/flaky.yaml";
	FILE *fp = fopen(sc, "w");
	if (!fp) return 1;
	fprintf(fp,
	        "name: flaky\n"
	        "plugin_paths: [\"%s\"]\n"
	        "time: {end: 0.2 s, output_step: 0.01 s}\n"
	        "bodies:\n"
	        "  - {name: lower, mass: 100 kg, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2}}\n"
	        "  - {name: upper, mass: {nominal: 10 kg, tol: 1 kg}, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2}}\n"
	        "mechanisms:\n"
	        "  - {plugin: spring, body_a: lower, body_b: upper, stiffness: {nominal: 1000 N/m, tol: 10 %%}, stroke: 0.01 m}\n"
	        "  - {plugin: faultflaky, name: flaky, body: upper, at: {nominal: 0.3 s, tol: 0.15 s, dist: uniform}}\n"
	        "monte_carlo: {runs: 40, seed: 7}\n",
	        SS_FAULT_DIR);
	fclose(fp);

	/* 1. unwritable: the output folder would be inside a regular file */
	if (system("echo x > '" WORK "/afile'") != 0) return 1;
	snprintf(cmd, sizeof cmd, "'%s' run '%s' -o '%s/afile/out' --quiet 2>&1", SS_TOOL, sc, WORK);
	int st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 2 && strstr(out, "cannot create the output folder"), "run: an output folder that cannot be made is exit 2",
	      out);
	snprintf(cmd, sizeof cmd, "'%s' mc '%s' -o '%s/afile/out' --quiet 2>&1", SS_TOOL, sc, WORK);
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 2 && strstr(out, "cannot create"), "mc: an output folder that cannot be made is exit 2", out);
	/* full: at most 2 KB per file (ulimit -f counts 512- or 1024-byte blocks; 2 is enough
	 * for neither history.csv, 21 rows of ~40 columns, nor runs.csv, 40 rows) */
	snprintf(cmd, sizeof cmd, "trap '' XFSZ; ulimit -f 2; '%s' run '%s' -o '%s/full.run' --quiet 2>&1", SS_TOOL, sc, WORK);
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 2 && strstr(out, "cannot write"), "run: a full disk is exit 2", out);
	snprintf(cmd, sizeof cmd, "trap '' XFSZ; ulimit -f 2; '%s' mc '%s' -j 1 -o '%s/full.mc' --quiet 2>&1", SS_TOOL, sc,
	         WORK);
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 2 && strstr(out, "cannot write"), "mc: a full disk is exit 2", out);

	/* 2. healing: reference campaign, then one with crashes healed by --retry-failed */
	snprintf(cmd, sizeof cmd, "'%s' mc '%s' -j 2 -o '%s/ref.mc' --quiet 2>&1", SS_TOOL, sc, WORK);
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 0, "the reference campaign has no failed run", out);
	snprintf(cmd, sizeof cmd, "SS_FAULT_FLAKY=1 '%s' mc '%s' -j 2 -o '%s/heal.mc' --quiet 2>&1", SS_TOOL, sc, WORK);
	st = sst_sh(cmd, out, sizeof out);
	snprintf(cmd, sizeof cmd, "grep -c ',failed,' '%s/heal.mc/runs.csv'", WORK);
	char count[64];
	sst_sh(cmd, count, sizeof count);
	long crashed = strtol(count, NULL, 10);
	printf("     %ld of 40 runs crashed\n", crashed);
	sst_check(st == 3 && crashed > 0 && crashed < 40, "the flaky campaign has crashed runs (exit 3)", out);
	snprintf(cmd, sizeof cmd, "'%s' mc '%s' -j 2 -o '%s/heal.mc' --resume --retry-failed --quiet 2>&1", SS_TOOL, sc, WORK);
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 0 && strstr(out, "retrying"), "--resume --retry-failed heals it (exit 0)", out);
	const char *files[] = {"runs.csv", "envelope.csv", "summary.json"};
	for (int i = 0; i < 3; ++i) {
		char a[1024], b[1024], what[256];
		snprintf(a, sizeof a, "%s/ref.mc/%s", WORK, files[i]);
		snprintf(b, sizeof b, "%s/heal.mc/%s", WORK, files[i]);
		snprintf(what, sizeof what, "healed %s equals the campaign without failures byte for byte", files[i]);
		sst_check(sameFile(a, b), what, NULL);
	}
	snprintf(cmd, sizeof cmd, "'%s' mc '%s' -o '%s/heal.mc' --retry-failed --quiet 2>&1", SS_TOOL, sc, WORK);
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 2 && strstr(out, "needs --resume"), "--retry-failed alone is refused", out);

	/* 3. two writers: a slow campaign (60 ms per run, 100 runs, one worker: 6 s, long enough
	 * for the checks below also in a sanitizer build) and a second one */
	snprintf(cmd, sizeof cmd,
	         "SS_FAULT_SLOW=60 '%s' mc '%s' -n 100 -j 1 -o '%s/busy.mc' --quiet > '%s/busy.log' 2>&1 & echo $!", SS_TOOL,
	         sc, WORK, WORK);
	sst_sh(cmd, out, sizeof out);
	long holder = strtol(out, NULL, 10);
	usleep(700 * 1000);
	char needle[128];
	snprintf(needle, sizeof needle, "in use by another stagesep (pid %ld holds", holder);
	snprintf(cmd, sizeof cmd, "'%s' mc '%s' -n 100 -j 1 -o '%s/busy.mc' --resume --quiet 2>&1", SS_TOOL, sc, WORK);
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 2 && strstr(out, needle), "a second campaign (--resume) on a busy folder is refused with the pid", out);
	snprintf(cmd, sizeof cmd, "'%s' mc '%s' -n 100 -j 1 -o '%s/busy.mc' --overwrite --quiet 2>&1", SS_TOOL, sc, WORK);
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 2 && strstr(out, needle), "... and so is --overwrite", out);
	snprintf(cmd, sizeof cmd, "'%s' run '%s' -o '%s/busy.mc' --quiet 2>&1", SS_TOOL, sc, WORK);
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 2 && strstr(out, needle), "... and so is a single run", out);
	snprintf(cmd, sizeof cmd, "while kill -0 %ld 2>/dev/null; do sleep 0.1; done", holder);
	if (system(cmd) != 0) return 1;
	long rows = countLines(WORK "/busy.mc/runs.csv");
	snprintf(cmd, sizeof cmd, "%ld lines in runs.csv (want 101: header and 100 runs)", rows);
	sst_check(rows == 101, cmd, NULL);
	snprintf(cmd, sizeof cmd, "grep -c '\"ok\"\\|runs' '%s/busy.mc/summary.json' > /dev/null", WORK);
	sst_check(system(cmd) == 0, "the first campaign completed (summary.json written)", NULL);

	if (!sst_failures) system("rm -rf '" WORK "'");
	return sst_finish(sst_failures);
}
