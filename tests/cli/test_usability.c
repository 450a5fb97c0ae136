/*
 * The tool as a new user meets it (issue 10, "The command line and the schema"), through the
 * real binary:
 *  - a misspelt command or plugin name gets "did you mean"; --describe without a name lists
 *    the plugins; enumerated values accept any case (--sampling LHS, contact mode RECORD);
 *  - a dimensional value written as a bare number is a warning naming file:line:col, the key
 *    path and the SI unit assumed; --strict-units makes it an error in validate, run and mc;
 *    dimensionless values and zeros never warn; the shipped examples do not warn;
 *  - SIGINT to a running campaign (sent to its process group, as Ctrl-C does) stops it with
 *    exit 130, says how many runs are done, names the folder and prints the command that
 *    resumes it; running that command completes runs.csv and envelope.csv byte-identical to
 *    an uninterrupted campaign with the same seed.
 */
#include <glob.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "sstest.h"

static int sameFile(const char *a, const char *b)
{
	size_t na = 0, nb = 0;
	char *x = sst_readFile(a, &na), *y = sst_readFile(b, &nb);
	int same = x && y && na == nb && memcmp(x, y, na) == 0;
	free(x);
	free(y);
	return same;
}

static long lines(const char *path)
{
	FILE *fp = fopen(path, "r");
	if (!fp) return 0;
	long n = 0;
	int c;
	while ((c = fgetc(fp)) != EOF) n += c == '\n';
	fclose(fp);
	return n;
}

static void writeFile(const char *path, const char *text)
{
	FILE *fp = fopen(path, "w");
	if (!fp) {
		perror(path);
		exit(1);
	}
	fputs(text, fp);
	fclose(fp);
}

/* A two-body spring separation with one bare stroke (line 16, column 13) and one bare
 * dimensionless count; zeros everywhere else are bare too and must not warn. */
static const char *kBare =
    "name: bare\n"
    "time: {end: 0.2 s, output_step: 10 ms}\n"
    "bodies:\n"
    "  - name: lower\n"
    "    mass: 2000 kg\n"
    "    inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2}\n"
    "    initial: {position: [0, 0, 0], velocity: [0, 0, 0]}\n"
    "  - name: upper\n"
    "    mass: 500 kg\n"
    "    inertia: {Ix: 50 kg m^2, Iy: 200 kg m^2, Iz: 200 kg m^2}\n"
    "    initial: {position: [2 m, 0, 0]}\n"
    "mechanisms:\n"
    "  - plugin: spring\n"
    "    body_a: lower\n"
    "    body_b: upper\n"
    "    stroke: 0.05\n"
    "    count: 4\n"
    "    stiffness: 2e4 N/m\n"
    "    radius: 0.5 m\n"
    "contact: {mode: NONE}\n"
    "monte_carlo: {runs: 2, seed: 3, sampling: LHS}\n";

int main(void)
{
	char cmd[8192], out[1 << 16];
	const char *dir = sst_mkdtemp("cli_usability_");

	/* did you mean */
	snprintf(cmd, sizeof cmd, "'%s' rn 2>&1", SS_TOOL);
	int st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 2 && strstr(out, "unknown command 'rn'; did you mean 'run'?"), "stagesep rn suggests run", out);
	snprintf(cmd, sizeof cmd, "'%s' plugins --describe sprng 2>&1", SS_TOOL);
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 2 && strstr(out, "no plugin named 'sprng'; did you mean 'spring'?"), "plugins --describe sprng suggests spring",
	      out);
	snprintf(cmd, sizeof cmd, "'%s' plugins --describe 2>&1", SS_TOOL);
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 0 && strstr(out, "needs a plugin name") && strstr(out, "spring ") && strstr(out, "dopri5 "),
	      "plugins --describe without a name lists the plugins", out);
	snprintf(cmd, sizeof cmd, "'%s' plugins --describe SPRING 2>&1", SS_TOOL);
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 0 && strstr(out, "spring ") && strstr(out, "stiffness"), "plugins --describe SPRING (any case)", out);

	/* bare numbers: warning with location, path and unit; dimensionless and zeros silent */
	char scen[600];
	snprintf(scen, sizeof scen, "%s/bare.yaml", dir);
	writeFile(scen, kBare);
	snprintf(cmd, sizeof cmd, "'%s' validate '%s' 2>&1", SS_TOOL, scen);
	st = sst_sh(cmd, out, sizeof out);
	char want[800];
	snprintf(want, sizeof want, "%s:16:13: warning: mechanisms[0](spring).stroke: the number 0.05 has no unit: read as 0.05 m (SI)",
	         scen);
	sst_check(st == 0 && strstr(out, want), "validate warns for the bare stroke at file:line:col with the unit m", out);
	int warnings = 0;
	for (const char *q = out; (q = strstr(q, "warning:")) != NULL; ++q) warnings++;
	sst_check(warnings == 1, "exactly one warning (count, zeros, values with units: none)", out);
	sst_check(strstr(out, "bare.yaml: ok") != NULL, "the file is still ok (upper-case NONE and LHS accepted)", out);

	/* a dispersion with a bare nominal and a bare tol: one warning naming both, not two */
	{
		char disp[600];
		snprintf(disp, sizeof disp, "%s/bare_dispersion.yaml", dir);
		writeFile(disp, "name: bare_dispersion\n"
		                "time: {end: 0.1 s, output_step: 10 ms}\n"
		                "integrator: {plugin: rk4, step: 1 ms}\n"
		                "bodies:\n"
		                "  - {name: lower, mass: 2000 kg, inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2}}\n"
		                "  - name: upper\n"
		                "    mass: {nominal: 500, tol: 2}\n"
		                "    inertia: {Ix: 50 kg m^2, Iy: 200 kg m^2, Iz: 200 kg m^2}\n"
		                "    initial: {position: [3 m, 0 m, 0 m]}\n");
		snprintf(cmd, sizeof cmd, "'%s' validate '%s' 2>&1", SS_TOOL, disp);
		st = sst_sh(cmd, out, sizeof out);
		snprintf(want, sizeof want,
		         "%s:7:21: warning: bodies[1].mass: the numbers 500 (nominal), 2 (tol) have no unit: read as kg (SI)", disp);
		int dw = 0;
		for (const char *q = out; (q = strstr(q, "warning:")) != NULL; ++q) dw++;
		sst_check(st == 0 && strstr(out, want) && dw == 1, "a dispersion's bare nominal and tol: one warning naming both", out);
		snprintf(cmd, sizeof cmd, "'%s' validate --strict-units '%s' 2>&1", SS_TOOL, disp);
		st = sst_sh(cmd, out, sizeof out);
		int de = 0;
		for (const char *q = out; (q = strstr(q, "error:")) != NULL; ++q) de++;
		sst_check(st == 2 && de == 1 && strstr(out, "the numbers 500 (nominal), 2 (tol) have no unit (--strict-units)"),
		      "--strict-units: one error for the dispersion", out);
	}

	const char *strictCmds[3] = {"validate --strict-units", "run --strict-units -o run_out", "mc --strict-units -o mc_out"};
	for (int i = 0; i < 3; ++i) {
		snprintf(cmd, sizeof cmd, "cd '%s' && '%s' %s '%s' 2>&1", dir, SS_TOOL, strictCmds[i], scen);
		st = sst_sh(cmd, out, sizeof out);
		char what[128];
		snprintf(what, sizeof what, "%s: a bare dimensional number is an error (exit 2)", strictCmds[i]);
		sst_check(st == 2 && strstr(out, ":16:13: error: mechanisms[0](spring).stroke: the number 0.05 has no unit"), what, out);
	}

	/* the shipped examples carry their units */
	glob_t g;
	if (glob(SS_SOURCE_DIR "/examples/*.yaml", 0, NULL, &g) == 0) {
		for (size_t i = 0; i < g.gl_pathc; ++i) {
			snprintf(cmd, sizeof cmd, "'%s' validate '%s' 2>&1", SS_TOOL, g.gl_pathv[i]);
			st = sst_sh(cmd, out, sizeof out);
			char what[700];
			snprintf(what, sizeof what, "%s validates without warnings", g.gl_pathv[i]);
			sst_check(st == 0 && !strstr(out, "warning"), what, out);
		}
		globfree(&g);
	} else {
		sst_check(0, "examples found", NULL);
	}

	/* --sampling in any case */
	snprintf(cmd, sizeof cmd, "cd '%s' && '%s' mc '%s' -n 2 -j 1 --sampling LHS -o lhs_out --quiet 2>&1", dir, SS_TOOL, scen);
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 0 || st == 1, "mc --sampling LHS accepted", out);

	/* Ctrl-C during a campaign */
	const char *cold = SS_SOURCE_DIR "/examples/paper_cold.yaml";
	snprintf(cmd, sizeof cmd, "cd '%s' && '%s' mc '%s' -n 160 -j 2 --seed 11 -o whole --quiet 2>&1", dir, SS_TOOL, cold);
	st = sst_sh(cmd, out, sizeof out);
	sst_check(st == 0 || st == 1, "uninterrupted reference campaign", out);

	char errPath[700], runsPath[700];
	snprintf(errPath, sizeof errPath, "%s/interrupt.err", dir);
	snprintf(runsPath, sizeof runsPath, "%s/cut/runs.csv", dir);
	pid_t pid = fork();
	if (pid == 0) {
		setpgid(0, 0); /* its own group, like a foreground job: Ctrl-C signals the whole group */
		if (chdir(dir) != 0) _exit(99);
		FILE *e = freopen(errPath, "w", stderr);
		(void)e;
		execl(SS_TOOL, SS_TOOL, "mc", cold, "-n", "160", "-j", "2", "--seed", "11", "-o", "cut", "--quiet", (char *)NULL);
		_exit(98);
	}
	setpgid(pid, pid);
	/* wait until a few rows are written (at most 60 s), then interrupt */
	struct timespec nap = {0, 20 * 1000 * 1000};
	for (int i = 0; i < 3000 && lines(runsPath) < 25; ++i) nanosleep(&nap, NULL);
	long before = lines(runsPath) - 1;
	kill(-pid, SIGINT);
	int wst = 0;
	waitpid(pid, &wst, 0);
	char *err = sst_readFile(errPath, NULL);
	int code = WIFEXITED(wst) ? WEXITSTATUS(wst) : -1;
	sst_check(code == 130, "an interrupted campaign exits 130", err);
	long done = lines(runsPath) - 1;
	sst_check(done >= before && done < 160, "it stopped before the end, keeping the rows written", err);
	char said[200];
	snprintf(said, sizeof said, "interrupted (SIGINT) after %ld of 160 runs; they are in cut/runs.csv", done);
	sst_check(err && strstr(err, said), "the message says how many runs of how many, and where", err);
	const char *resume = err ? strstr(err, "resume with:\n  ") : NULL;
	sst_check(resume != NULL, "the message gives the resume command", err);
	if (resume) {
		resume += strlen("resume with:\n  ");
		const char *nl = strchr(resume, '\n');
		char line[2048];
		snprintf(line, sizeof line, "%.*s", nl ? (int)(nl - resume) : (int)strlen(resume), resume);
		char wantCmd[1024];
		snprintf(wantCmd, sizeof wantCmd, "stagesep mc %s -o cut --resume -j 2", cold);
		sst_check(strcmp(line, wantCmd) == 0, "the resume command is exactly the campaign's", line);
		/* run it with this build's tool in place of the installed name */
		snprintf(cmd, sizeof cmd, "cd '%s' && '%s' %s --quiet 2>&1", dir, SS_TOOL, line + strlen("stagesep "));
		st = sst_sh(cmd, out, sizeof out);
		sst_check(st == 0 || st == 1, "the resume command completes the campaign", out);
		char a[700], b[700];
		snprintf(a, sizeof a, "%s/whole/runs.csv", dir);
		snprintf(b, sizeof b, "%s/cut/runs.csv", dir);
		sst_check(sameFile(a, b), "resumed runs.csv is byte-identical to the uninterrupted one", NULL);
		snprintf(a, sizeof a, "%s/whole/envelope.csv", dir);
		snprintf(b, sizeof b, "%s/cut/envelope.csv", dir);
		sst_check(sameFile(a, b), "resumed envelope.csv is byte-identical to the uninterrupted one", NULL);
	}
	free(err);

	printf("%d failure(s)\n", sst_failures);
	return sst_finish(sst_failures);
}
