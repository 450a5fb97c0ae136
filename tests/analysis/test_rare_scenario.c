/*
 * stagesep rare on a separation case (examples/rare_recontact.yaml): the lower stage's
 * exponential tail-off catches up with the upper stage and the clearance requirement
 * (10 cm) fails in about one run in a thousand.
 *
 * The oracle is the closed form of that motion, written here (not the simulation's code):
 *   axial gap(t) = 0.3 + v0 t - (f0 / m1) (tau t - tau^2 (1 - exp(-t / tau)))
 * (the upper stage coasts, the lower one is pushed by f0 exp(-t / tau)), minus what the
 * upper stage's pitch rate q tilts its aft face edge (radius 0.61 m, 0.5 m aft of its CG)
 * toward the skirt rim: 0.5 (1 - cos qt) + 0.61 |sin qt|. The gap is concave in t and the
 * tilt grows, so the minimum clearance is min(0.3, clearance(2 s)). The parameters are
 * drawn from their distributions with a generator of this file, 4e6 samples: P_exact to
 * ~1.4 % (its own standard error enters the tolerance).
 *
 * Checked:
 *  - FORM: beta against an independent HL-RF iteration on the closed form, to 2e-3 (the
 *    integrator's rtol 1e-7 on a 0.13 m margin, the central-difference step, and the FORM
 *    tolerance 1e-3); the pitch rate enters |q|, a kink at q = 0 where FORM sees no slope, so
 *    FORM and the oracle both leave it out of beta, and the exact P is larger than P_FORM;
 *  - subset simulation (N = 200 per level, p0 = 0.1) and importance sampling (N = 200)
 *    within 3 of their reported CoVs (plus 3 oracle standard errors) of P_exact. A 1e5-run
 *    plain campaign on the same scenario is the benchmark's comparison (bench/rare.c): at
 *    ~12 ms per run it does not belong in the suite;
 *  - the command: rare.json, samples.csv, failures.csv, report.md and the figure's script;
 *    -j 2 (forked workers per batch) and -j 1 write the same journal byte for byte;
 *    --resume after a journal cut mid-row reuses the finished runs and reproduces the
 *    result bit for bit; --replay reruns one journal run into a run folder with the
 *    journal's margin bit for bit, and so does `stagesep run SCENARIO --replay DIR:TAG`
 *    (summary.json's margin); bad input exits 2 with a message;
 *  - `stagesep plot DIR` on a rare folder writes the estimate-per-level figure with its band
 *    (rendered when gnuplot is installed) and report.md with the rare section;
 *  - SIGINT stops ssRare_RunScenario, and a later call in the same process returns at once
 *    without making its folder (the interrupt flag is the campaigns', never reset).
 * The sanitizer build runs N = 100 (same checks, wider CoVs).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "analysis/rare_scenario.h"
#include "plugin/registry.h"
#include "scenario/scenario.h"

#include "sstcheck.h"

#if defined(__SANITIZE_ADDRESS__)
static const long PER_LEVEL = 100;
#else
static const long PER_LEVEL = 200;
#endif

#define SCENARIO SS_SOURCE_DIR "/examples/rare_recontact.yaml"

/* nominal and standard deviation of the dispersed parameters (the example's tol / 3) */
enum { P_M1, P_V0, P_Q, P_F0, P_TAU, NP };
static const double NOM[NP] = {2000.0, 0.25, 0.0, 1500.0, 0.5};
static const double SD[NP] = {10.0, 0.05 / 3.0, 0.006 / 3.0, 0.05 * 1500.0, 0.01};
static const double LIMIT = 0.10, T_END = 2.0;

static double clearanceMargin(const double *x)
{
	double m1 = x[P_M1], v0 = x[P_V0], q = x[P_Q], f0 = x[P_F0], tau = x[P_TAU];
	double t = T_END;
	double gap = 0.3 + v0 * t - (f0 / m1) * (tau * t - tau * tau * (1.0 - exp(-t / tau)));
	double th = q * t;
	double clearance = gap - (0.5 * (1.0 - cos(th)) + 0.61 * fabs(sin(th)));
	return fmin(0.3, clearance) - LIMIT;
}

/* xoshiro256** and Box-Muller: the oracle's own generator */
static uint64_t rs[4] = {0x9E3779B97F4A7C15ull, 0xBF58476D1CE4E5B9ull, 0x94D049BB133111EBull, 0x2545F4914F6CDD1Dull};
static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
static double uniform01(void)
{
	uint64_t r = rotl(rs[1] * 5, 7) * 9, t = rs[1] << 17;
	rs[2] ^= rs[0];
	rs[3] ^= rs[1];
	rs[1] ^= rs[2];
	rs[0] ^= rs[3];
	rs[2] ^= t;
	rs[3] = rotl(rs[3], 45);
	return ((double)(r >> 11) + 0.5) * 0x1p-53;
}
static double gauss(void)
{
	static int have = 0;
	static double spare;
	if (have) {
		have = 0;
		return spare;
	}
	double a = uniform01(), b = uniform01();
	double r = sqrt(-2.0 * log(a));
	spare = r * sin(2.0 * M_PI * b);
	have = 1;
	return r * cos(2.0 * M_PI * b);
}

static void oracleProbability(double *p, double *se)
{
	const long n = 4000000;
	long fail = 0;
	for (long i = 0; i < n; ++i) {
		double x[NP];
		for (int k = 0; k < NP; ++k) x[k] = NOM[k] + SD[k] * gauss();
		fail += clearanceMargin(x) < 0.0;
	}
	*p = (double)fail / (double)n;
	*se = sqrt(*p * (1.0 - *p) / (double)n);
}

/* HL-RF on the closed form in standardized variables, q left at 0 (its slope there is 0) */
static double oracleBeta(void)
{
	double u[NP] = {0}, grad[NP];
	for (int it = 0; it < 50; ++it) {
		double x[NP];
		for (int k = 0; k < NP; ++k) x[k] = NOM[k] + SD[k] * u[k];
		double g = clearanceMargin(x);
		for (int k = 0; k < NP; ++k) {
			double xp[NP], xm[NP];
			memcpy(xp, x, sizeof x);
			memcpy(xm, x, sizeof x);
			xp[k] += 1e-4 * SD[k];
			xm[k] -= 1e-4 * SD[k];
			grad[k] = k == P_Q ? 0.0 : (clearanceMargin(xp) - clearanceMargin(xm)) / 2e-4;
		}
		double gg = 0.0, gu = 0.0;
		for (int k = 0; k < NP; ++k) gg += grad[k] * grad[k], gu += grad[k] * u[k];
		for (int k = 0; k < NP; ++k) u[k] = (gu - g) / gg * grad[k];
	}
	double b = 0.0;
	for (int k = 0; k < NP; ++k) b += u[k] * u[k];
	return sqrt(b);
}

static int fileExists(const char *dir, const char *name)
{
	char p[512];
	struct stat st;
	snprintf(p, sizeof p, "%s/%s", dir, name);
	return stat(p, &st) == 0 && st.st_size > 0;
}

static int run(const char *cmd)
{
	int st = system(cmd);
	return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static double jsonNumber(const char *dir, const char *key)
{
	char p[512];
	snprintf(p, sizeof p, "%s/rare.json", dir);
	FILE *f = fopen(p, "r");
	if (!f) return NAN;
	static char buf[1 << 16];
	size_t n = fread(buf, 1, sizeof buf - 1, f);
	fclose(f);
	buf[n] = 0;
	char pat[128];
	snprintf(pat, sizeof pat, "\"%s\": ", key);
	const char *at = strstr(buf, pat);
	return at ? strtod(at + strlen(pat), NULL) : NAN;
}

/* the margin (6th field) of the journal row tagged tag */
static double journalRowMargin(const char *dir, const char *tag)
{
	char p[512];
	snprintf(p, sizeof p, "%s/samples.csv", dir);
	FILE *f = fopen(p, "r");
	if (!f) return NAN;
	char line[8192];
	double m = NAN;
	size_t tl = strlen(tag);
	while (fgets(line, sizeof line, f))
		if (!strncmp(line, tag, tl) && line[tl] == ',') {
			const char *q = line;
			for (int k = 0; k < 5 && q; ++k) q = strchr(q, ',') ? strchr(q, ',') + 1 : NULL;
			if (q) m = strtod(q, NULL);
			break;
		}
	fclose(f);
	return m;
}

/* the first requirement's margin in a run folder's summary.json */
static double summaryMargin(const char *dir)
{
	char p[512];
	snprintf(p, sizeof p, "%s/summary.json", dir);
	FILE *f = fopen(p, "r");
	if (!f) return NAN;
	static char buf[1 << 18];
	size_t n = fread(buf, 1, sizeof buf - 1, f);
	fclose(f);
	buf[n] = 0;
	const char *at = strstr(buf, "\"requirements\"");
	at = at ? strstr(at, "\"margin\": ") : NULL;
	return at ? strtod(at + 10, NULL) : NAN;
}

/* A Ctrl-C stops the analysis, and one that came before a call stops that call too (the
 * flag was reset on every call): in a child, SIGINT 0.3 s into a subset simulation that
 * would take minutes, then a second call. Returns the child's verdict (0: as required). */
static void raiseInterrupt(int sig)
{
	(void)sig;
	raise(SIGINT);
}

static int interruptChild(ssScenario *s)
{
	ssRareScenarioOptions opt;
	memset(&opt, 0, sizeof opt);
	ssRare_DefaultOptions(&opt.estimator);
	opt.estimator.perLevel = 100000;
	opt.estimator.seed = 3;
	opt.outDir = "rare_interrupted";
	opt.jobs = 1;
	signal(SIGALRM, raiseInterrupt);
	struct itimerval it = {{0, 0}, {0, 300000}};
	setitimer(ITIMER_REAL, &it, NULL);
	ssRareScenarioResult res;
	ssDiag d;
	ssDiag_Init(&d);
	double t0 = (double)clock() / CLOCKS_PER_SEC;
	int rc1 = ssRare_RunScenario(s, &opt, &res, &d);
	double cpu = (double)clock() / CLOCKS_PER_SEC - t0;
	ssRare_FreeScenarioResult(&res);
	opt.outDir = "rare_interrupted_again";
	int rc2 = ssRare_RunScenario(s, &opt, &res, &d);
	ssRare_FreeScenarioResult(&res);
	ssDiag_Print(&d, stderr);
	ssDiag_Free(&d);
	struct stat st;
	int untouched = stat("rare_interrupted_again", &st) != 0;
	printf("interrupt: first call %d after %.2f s CPU, second call %d, its folder %s\n", rc1, cpu, rc2,
	       untouched ? "not made" : "made");
	/* 60 s: the whole level 0 of 1e5 runs would take ~20 min; one run is ~10 ms */
	return rc1 == 1 && rc2 == 1 && untouched && cpu < 60.0 ? 0 : 1;
}

static void estimate(ssScenario *s, ssRareMethod method, double exact, double exactSe,
                     double betaOracle)
{
	ssRareScenarioOptions opt;
	memset(&opt, 0, sizeof opt);
	ssRare_DefaultOptions(&opt.estimator);
	opt.estimator.method = method;
	opt.estimator.perLevel = method == SS_RARE_FORM ? 1000 : PER_LEVEL;
	opt.estimator.seed = 17;
	opt.outDir = method == SS_RARE_SUBSET ? "rare_subset" : method == SS_RARE_IS ? "rare_is" : "rare_form";
	opt.render = 0;
	ssRareScenarioResult res;
	ssDiag diag;
	ssDiag_Init(&diag);
	int rc = ssRare_RunScenario(s, &opt, &res, &diag);
	ssDiag_Print(&diag, stderr);
	ssDiag_Free(&diag);
	const ssRareResult *e = &res.estimate;
	CHECK(rc == 0 && e->converged, "%s: rc %d converged %d %s", ssRare_MethodName(method), rc,
	      e->converged, e->message);
	printf("%-7s %s\n", ssRare_MethodName(method), res.verdict);
	if (method == SS_RARE_FORM || method == SS_RARE_IS) {
		printf("        beta %.6g (oracle %.6g), P_FORM %.4g vs exact %.4g\n", e->beta, betaOracle,
		       e->pForm, exact);
		CHECK(fabs(e->beta - betaOracle) <= 2e-3 * betaOracle, "beta %.6g oracle %.6g", e->beta,
		      betaOracle);
	}
	if (method != SS_RARE_FORM) {
		double tol = 3.0 * e->cov * exact + 3.0 * exactSe;
		printf("        P %.4g exact %.4g (+- %.2g)  |err| %.3g  tol %.3g  CoV %.3f  runs %ld\n",
		       e->probability, exact, exactSe, fabs(e->probability - exact), tol, e->cov, e->runs);
		CHECK(fabs(e->probability - exact) <= tol, "%s: P %.4g exact %.4g", ssRare_MethodName(method),
		      e->probability, exact);
		CHECK(e->undefinedRuns == 0, "%ld runs failed", e->undefinedRuns);
	}
	ssRare_FreeScenarioResult(&res);
}

int main(void)
{
	setvbuf(stdout, NULL, _IOLBF, 0);
	double exact, exactSe;
	oracleProbability(&exact, &exactSe);
	double betaOracle = oracleBeta();
	printf("oracle: P = %.5g +- %.2g (4e6 closed-form samples), beta (q left out) = %.6g, "
	       "Phi(-beta) = %.4g\n",
	       exact, exactSe, betaOracle, 0.5 * erfc(betaOracle / sqrt(2.0)));
	CHECK(exact > 3e-4 && exact < 3e-3, "the case is not tuned near 1e-3: %.3g", exact);

	ssRegistry *reg = ssCreateRegistry(1);
	ssDiag diag;
	ssDiag_Init(&diag);
	ssScenario *s = ssLoadScenario(SCENARIO, reg, &diag);
	ssDiag_Print(&diag, stderr);
	ssDiag_Free(&diag);
	CHECK(s != NULL, "cannot load %s", SCENARIO);
	if (!s) return 1;
	estimate(s, SS_RARE_FORM, exact, exactSe, betaOracle);
	estimate(s, SS_RARE_SUBSET, exact, exactSe, betaOracle);
	estimate(s, SS_RARE_IS, exact, exactSe, betaOracle);
	CHECK(run("rm -rf rare_interrupted rare_interrupted_again") == 0, "cannot clean up");
	fflush(stdout);
	pid_t child = fork();
	if (child == 0) _exit(interruptChild(s));
	int cst = 0;
	waitpid(child, &cst, 0);
	CHECK(WIFEXITED(cst) && WEXITSTATUS(cst) == 0,
	      "a SIGINT did not stop the analysis, or a later call ran anyway (status %d)", cst);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);

	/* the command: FORM (41 runs) for the files, the resume and the exit statuses */
	char cmd[2048];
	snprintf(cmd, sizeof cmd, "rm -rf cli_form && \"%s\" rare \"%s\" --method form -j 2 -o cli_form --no-render > cli_form.txt",
	         SS_TOOL, SCENARIO);
	int st = run(cmd);
	CHECK(st == 0, "rare --method form exit %d", st);
	/* the same analysis in one process: the same journal, byte for byte */
	snprintf(cmd, sizeof cmd, "rm -rf cli_form1 && \"%s\" rare \"%s\" --method form -j 1 -o cli_form1 --no-render > /dev/null && "
	                          "cmp -s cli_form/samples.csv cli_form1/samples.csv", SS_TOOL, SCENARIO);
	CHECK(run(cmd) == 0, "-j 1 and -j 2 give different samples.csv");
	const char *files[] = {"rare.json", "samples.csv", "failures.csv", "report.md"};
	for (size_t i = 0; i < sizeof files / sizeof *files; ++i)
		CHECK(fileExists("cli_form", files[i]), "cli_form/%s missing", files[i]);
	double beta1 = jsonNumber("cli_form", "beta");
	double runs1 = jsonNumber("cli_form", "runs");
	CHECK(isfinite(beta1) && runs1 > 10, "rare.json beta %g runs %g", beta1, runs1);
	/* cut the journal in the middle of its 21st row, as a kill would, then resume */
	snprintf(cmd, sizeof cmd, "n=$(head -n 21 cli_form/samples.csv | wc -c) && head -c $((n + 40)) cli_form/samples.csv > t.csv && mv t.csv cli_form/samples.csv");
	CHECK(run(cmd) == 0, "cannot cut the journal");
	snprintf(cmd, sizeof cmd, "\"%s\" rare \"%s\" --method form -o cli_form --no-render --resume > cli_resume.txt",
	         SS_TOOL, SCENARIO);
	st = run(cmd);
	CHECK(st == 0, "resume exit %d", st);
	double beta2 = jsonNumber("cli_form", "beta");
	double reused = jsonNumber("cli_form", "runs_from_journal");
	printf("resume: beta %.17g then %.17g, %g runs reused of %g\n", beta1, beta2, reused, runs1);
	CHECK(beta1 == beta2, "resumed beta %.17g differs from %.17g", beta2, beta1);
	CHECK(reused == 20, "reused %g runs (want the 20 whole rows)", reused);
	/* a run of the journal replayed into a run folder gives the journal's margin bit for bit */
	snprintf(cmd, sizeof cmd, "\"%s\" rare \"%s\" -o cli_form --replay F,1,-1,0 > cli_replay.txt; "
	                          "test -s cli_form/replay/history.csv && "
	                          "grep -q '^replay margin' cli_replay.txt && "
	                          "awk '/^replay margin/ { exit !($3 == $5) }' cli_replay.txt",
	         SS_TOOL, SCENARIO);
	CHECK(run(cmd) == 0, "replay: no history, or its margin differs from the journal's (cli_replay.txt)");
	/* ... and so does `run --replay DIR:TAG`, the run command's own path (its summary.json) */
	snprintf(cmd, sizeof cmd, "rm -rf cli_run_replay && \"%s\" run \"%s\" --replay cli_form:F,1,-1,0 "
	                          "-o cli_run_replay --quiet", SS_TOOL, SCENARIO);
	st = run(cmd);
	CHECK(st == 0 || st == 1, "run --replay exit %d", st);
	double journalMargin = journalRowMargin("cli_form", "F,1,-1,0");
	double runMargin = summaryMargin("cli_run_replay");
	printf("run --replay F,1,-1,0: margin %.17g, the journal's %.17g\n", runMargin, journalMargin);
	CHECK(isfinite(journalMargin) && runMargin == journalMargin,
	      "run --replay margin %.17g differs from the journal's %.17g", runMargin, journalMargin);
	CHECK(fileExists("cli_run_replay", "history.csv"), "run --replay wrote no history.csv");
	/* a failing run of a subset journal too (the tag report.md shows) */
	snprintf(cmd, sizeof cmd, "\"%s\" run \"%s\" --replay cli_form:X,9,9,9 -o cli_run_bad --quiet 2> cli_run_bad.txt",
	         SS_TOOL, SCENARIO);
	CHECK(run(cmd) == 2, "run --replay of a missing tag: not exit 2");
	CHECK(run("grep -q \"no run tagged 'X,9,9,9'\" cli_run_bad.txt") == 0, "the message does not name the tag");
	snprintf(cmd, sizeof cmd, "\"%s\" run \"%s\" --replay nofolder -o cli_run_bad --quiet 2>/dev/null", SS_TOOL, SCENARIO);
	CHECK(run(cmd) == 2, "run --replay without a tag: not exit 2");
	/* a resume with other settings is refused */
	snprintf(cmd, sizeof cmd, "\"%s\" rare \"%s\" --method form --seed 5 -o cli_form --resume 2>/dev/null >/dev/null",
	         SS_TOOL, SCENARIO);
	CHECK(run(cmd) == 2, "resume with another seed accepted");
	/* subset simulation through the command: levels and the figure's script */
	snprintf(cmd, sizeof cmd, "rm -rf cli_subset && \"%s\" rare \"%s\" -n 50 -o cli_subset --no-render > /dev/null",
	         SS_TOOL, SCENARIO);
	st = run(cmd);
	CHECK(st == 0, "rare subset exit %d", st);
	CHECK(fileExists("cli_subset", "levels.csv") && fileExists("cli_subset", "figures/rare_levels.gp"),
	      "levels.csv or the figure script missing");
	CHECK(run("grep -q '^## Subset simulation levels' cli_subset/report.md && grep -q '^## Verdict' cli_subset/report.md") == 0,
	      "report.md has no rare section");
	/* `plot DIR` on the rare folder, from its files: the figure script (the estimate per
	 * level from levels.csv with its band) and report.md with the rare section; rendered
	 * when gnuplot is installed (exit 3 and the scripts without it) */
	snprintf(cmd, sizeof cmd, "rm -rf cli_subset/figures cli_subset/report.md && \"%s\" plot cli_subset > cli_plot.txt 2>&1",
	         SS_TOOL);
	st = run(cmd);
	int haveGnuplot = run("command -v gnuplot > /dev/null") == 0;
	CHECK(st == 0 || (!haveGnuplot && st == 3), "plot on a rare folder: exit %d (cli_plot.txt)", st);
	CHECK(run("grep -q 'levels.csv\" using 2:5:6 with filledcurves' cli_subset/figures/rare_levels.gp && "
	          "grep -q 'using 2:3 with linespoints' cli_subset/figures/rare_levels.gp") == 0,
	      "plot: no estimate-per-level figure with its band");
	CHECK(run("grep -q '^## Subset simulation levels' cli_subset/report.md && grep -q '^## Verdict' cli_subset/report.md && "
	          "grep -q 'subset simulation' cli_subset/report.md") == 0,
	      "plot: report.md lacks the rare section");
	if (haveGnuplot)
		CHECK(fileExists("cli_subset", "figures/rare_levels.png") &&
		          run("grep -q '(figures/rare_levels.png)' cli_subset/report.md") == 0,
		      "plot: the figure was not rendered or report.md does not show it");
	/* FORM has no levels: no figure, and report.md says so instead of "not rendered" */
	snprintf(cmd, sizeof cmd, "\"%s\" plot cli_form > /dev/null 2>&1 && grep -q 'This result has no figures' cli_form/report.md && "
	         "grep -q '^## FORM design point' cli_form/report.md", SS_TOOL);
	CHECK(run(cmd) == 0, "plot on a FORM folder: report.md without the design point or with a figure note");
	/* bad input */
	snprintf(cmd, sizeof cmd, "\"%s\" rare \"%s\" --requirement nope -o cli_bad 2>cli_bad.txt", SS_TOOL, SCENARIO);
	CHECK(run(cmd) == 2, "unknown requirement accepted");
	snprintf(cmd, sizeof cmd, "grep -q \"no requirement named 'nope'\" cli_bad.txt");
	CHECK(run(cmd) == 0, "the message does not name the requirement");
	snprintf(cmd, sizeof cmd, "\"%s\" rare \"%s\" --method nope 2>/dev/null", SS_TOOL, SCENARIO);
	CHECK(run(cmd) == 2, "unknown method accepted");
	snprintf(cmd, sizeof cmd, "\"%s\" rare \"%s\" -n 1005 2>/dev/null", SS_TOOL, SCENARIO);
	CHECK(run(cmd) == 2, "-n 1005 with p0 0.1 accepted");
	snprintf(cmd, sizeof cmd, "\"%s\" rare missing.yaml 2>/dev/null", SS_TOOL);
	CHECK(run(cmd) == 2, "missing scenario");
	snprintf(cmd, sizeof cmd, "\"%s\" rare --help > /dev/null", SS_TOOL);
	CHECK(run(cmd) == 0, "--help");
	if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
	else printf("all checks passed\n");
	return failures ? 1 : 0;
}
