/*
 * stagesep sensitivity on an analytic case: two rigid bodies pushed apart by three springs
 * on the CG line (radius 0, so no moment), no gravity, no geometry. Every spring ends its
 * stroke s0 at the same time, after which
 *     v_rel = s0 sqrt(K / mu),  K = k1 + k2 + k3,  mu = m1 m2 / (m1 + m2)
 * (energy: 0.5 mu v^2 = sum 0.5 k_i s0^2; docs/mechanisms.md "spring"), so
 *     d v / d k_i = v / (2 K),   d v / d m1 = -(v / (2 mu)) m2^2 / (m1 + m2)^2  (m2 alike).
 * Checked: the derivatives to 1e-6 relative, the RSS budget against the analytic
 * linearised spread sqrt(sum (dv/dx_i tol_i)^2), shared draws (one parameter, derivative
 * sum of the copies') and a correlation group with a negative rho (direct sum with the
 * sign), the kink flag on |.|-like outcomes, and the command's files and exit statuses.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/sensitivity.h"
#include "plugin/registry.h"
#include "scenario/scenario.h"

#include "sstcheck.h"

static const double M1 = 2000.0, M2 = 500.0, K = 22500.0, S0 = 0.05;
static const double TOL_K = 0.05 * 22500.0;  /* 5 % at 3 sigma */
static const double TOL_M1 = 200.0, TOL_M2 = 50.0; /* 10 % at 3 sigma */

/* stiffnessExtra: text after the stiffness tolerance (", shared: true"); massExtra1/2 after
 * the mass tolerances (a correlation group) */
static const char *writeScenario(const char *file, const char *stiffnessExtra,
                                 const char *massExtra1, const char *massExtra2)
{
	FILE *f = fopen(file, "w");
	if (!f) return NULL;
	fprintf(f,
	        "name: analytic_springs\n"
	        "time: {end: 0.4 s, output_step: 10 ms}\n"
	        /* rtol 1e-13: the velocity after the stroke to ~1e-13 relative (the force is
	         * zero at the end of the stroke, so the event time's error does not enter) */
	        "integrator: {plugin: dopri5, rtol: 1e-13, atol: 1e-15}\n"
	        "bodies:\n"
	        "  - name: lower\n"
	        "    mass: {nominal: %g kg, tol: %g kg%s}\n"
	        "    inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2}\n"
	        "    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
	        "  - name: upper\n"
	        "    mass: {nominal: %g kg, tol: %g kg%s}\n"
	        "    inertia: {Ix: 50 kg m^2, Iy: 200 kg m^2, Iz: 200 kg m^2}\n"
	        "    initial: {position: [3 m, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
	        "relative: [lower, upper]\n"
	        "mechanisms:\n"
	        "  - plugin: spring\n"
	        "    name: springs\n"
	        "    count: 3\n"
	        "    body_a: lower\n"
	        "    body_b: upper\n"
	        "    stiffness: {nominal: %g N/m, tol: 5 %%%s}\n"
	        "    stroke: %g m\n"
	        "    radius: 0 m\n"
	        "    x_a: 2.5 m\n"
	        "    x_b: -0.5 m\n"
	        "requirements:\n"
	        "  - {name: distance, min_distance: 3.2 m, at: 0.4 s}\n",
	        M1, TOL_M1, massExtra1, M2, TOL_M2, massExtra2, K, stiffnessExtra, S0);
	fclose(f);
	return file;
}

static ssScenario *load(const char *path, ssRegistry *reg)
{
	ssDiag d;
	ssDiag_Init(&d);
	ssScenario *s = ssLoadScenario(path, reg, &d);
	ssDiag_Print(&d, stderr);
	ssDiag_Free(&d);
	return s;
}

static int findParam(const ssScenario *s, const ssSensResult *r, const char *name)
{
	char buf[256];
	for (int p = 0; p < r->paramCount; ++p)
		if (!strcmp(ssSens_ParamName(s, &r->params[p], buf, sizeof buf), name)) return p;
	return -1;
}

static int findOutcome(const ssSensResult *r, const char *name)
{
	for (int o = 0; o < r->outcomeCount; ++o)
		if (!strcmp(r->outcomes[o].name, name)) return o;
	return -1;
}

static double rel(double a, double b) { return fabs(a - b) / fabs(b); }

/*
 * Tolerance 1e-6 relative on the derivatives. The step is h = 0.1 sd (sd = tol / 3), so
 * h/k = 1.7e-3 for a stiffness, h/m = 3.3e-3 for a mass. Truncation: the Richardson value
 * (4 D(h/2) - D(h)) / 3 errs by O((h/x)^4) ~ 1e-10. Integration noise: rtol 1e-13 on v
 * gives an error of the central difference of about 1e-13 v / (h |dv/dx|): 1e-13 x 2K/h =
 * 3.6e-10 for a stiffness and 1e-13 x 2 mu (m1+m2)^2 / (m2^2 h) ~ 1.5e-9 for the smaller
 * mass sensitivity (m1), times ~3 for the Richardson weights: ~1e-8 (measured: 3e-8 at
 * most; the velocity error is a few 1e-12, not 1e-13). 1e-6 leaves a margin of 30 while
 * still failing on any wrong formula, step or unit (those are O(1), and a plain central
 * difference without the extrapolation errs by O((h/x)^2) ~ 1e-6 already).
 */
static const double DERIV_TOL = 1e-6;

static void analyticCase(ssRegistry *reg)
{
	const char *path = writeScenario("analytic_springs.yaml", "", "", "");
	ssScenario *s = path ? load(path, reg) : NULL;
	CHECK(s != NULL, "scenario loads");
	if (!s) return;
	ssSensResult r;
	ssDiag d;
	ssDiag_Init(&d);
	int rc = ssSens_Compute(s, NULL, 0, 0.1, &r, &d);
	ssDiag_Print(&d, stderr);
	ssDiag_Free(&d);
	CHECK(rc == 0, "compute returns %d", rc);
	CHECK(r.paramCount == 5, "5 parameters (2 masses, 3 stiffnesses), got %d", r.paramCount);
	CHECK(r.runs == 1 + 4 * 5, "1 + 4 runs per parameter, got %ld", r.runs);
	CHECK(r.failedRuns == 0, "no failed run, got %ld", r.failedRuns);
	int ov = findOutcome(&r, "rel.final_speed");
	CHECK(ov >= 0, "rel.final_speed analysed by default");
	CHECK(findOutcome(&r, "value.distance") >= 0, "requirement value analysed by default");
	CHECK(findOutcome(&r, "upper.max_tipoff") >= 0, "tip-off analysed by default");
	if (rc != 0 || ov < 0) {
		ssSens_Free(&r);
		ssScenario_Destroy(s);
		return;
	}
	double sumM = M1 + M2, mu = M1 * M2 / sumM, kTot = 3 * K;
	double v = S0 * sqrt(kTot / mu);
	/* the nominal run itself (integrator accuracy): 1e-10 */
	CHECK(rel(r.outcomes[ov].nominal, v) < 1e-10, "v_rel %.15g vs analytic %.15g",
	      r.outcomes[ov].nominal, v);
	int no = r.outcomeCount;
	double dk = v / (2 * kTot);
	double dm1 = -(v / (2 * mu)) * M2 * M2 / (sumM * sumM);
	double dm2 = -(v / (2 * mu)) * M1 * M1 / (sumM * sumM);
	const char *kNames[3] = {"mechanisms.springs.stiffness[0]", "mechanisms.springs.stiffness[1]",
	                         "mechanisms.springs.stiffness[2]"};
	double variance = 0;
	for (int i = 0; i < 3; ++i) {
		int p = findParam(s, &r, kNames[i]);
		CHECK(p >= 0, "parameter %s", kNames[i]);
		if (p < 0) continue;
		double got = r.derivative[p * no + ov];
		printf("d v / d k%d: relative error %.2g\n", i, rel(got, dk));
		CHECK(rel(got, dk) < DERIV_TOL, "d v / d k%d = %.12g, analytic %.12g (rel %.2g)", i, got,
		      dk, rel(got, dk));
		CHECK(r.flag[p * no + ov] == SS_SENS_OK, "flag %s", ssSens_FlagName(r.flag[p * no + ov]));
		variance += pow(dk * TOL_K, 2);
	}
	struct { const char *name; double analytic, tol; } masses[2] = {
		{"bodies.lower.mass", dm1, TOL_M1}, {"bodies.upper.mass", dm2, TOL_M2}};
	for (int i = 0; i < 2; ++i) {
		int p = findParam(s, &r, masses[i].name);
		CHECK(p >= 0, "parameter %s", masses[i].name);
		if (p < 0) continue;
		double got = r.derivative[p * no + ov];
		printf("d v / d %s: relative error %.2g\n", masses[i].name, rel(got, masses[i].analytic));
		CHECK(rel(got, masses[i].analytic) < DERIV_TOL, "d v / d %s = %.12g, analytic %.12g (rel %.2g)",
		      masses[i].name, got, masses[i].analytic, rel(got, masses[i].analytic));
		CHECK(r.flag[p * no + ov] == SS_SENS_OK, "flag %s", ssSens_FlagName(r.flag[p * no + ov]));
		CHECK(rel(r.contribution[p * no + ov], fabs(masses[i].analytic) * masses[i].tol) < DERIV_TOL,
		      "contribution = |d| tol");
		variance += pow(masses[i].analytic * masses[i].tol, 2);
	}
	/* the RSS budget is the analytic linearised spread at the tolerance level (3 sigma):
	 * same tolerance as the derivatives it is built from */
	printf("RSS budget: relative error %.2g\n", rel(r.total[ov], sqrt(variance)));
	CHECK(rel(r.total[ov], sqrt(variance)) < DERIV_TOL, "RSS budget %.12g vs analytic %.12g",
	      r.total[ov], sqrt(variance));
	/* no body turns: tip-off is |omega| (a kink at zero, exactly zero here): defined, zero,
	 * and not reported as a slope */
	int ot = findOutcome(&r, "upper.max_tipoff");
	for (int p = 0; ot >= 0 && p < r.paramCount; ++p)
		CHECK(fabs(r.contribution[p * no + ot]) < 1e-12, "tip-off contribution %g",
		      r.contribution[p * no + ot]);
	/* the default set also holds each body's coning and its 12 final states (issue 11) */
	static const char *const states[12] = {"x", "y", "z", "phi_unwrapped", "theta", "psi_unwrapped",
	                                       "u", "v", "w", "p", "q", "r"};
	static const char *const bodies[2] = {"lower", "upper"};
	for (int b = 0; b < 2; ++b) {
		char name[64];
		snprintf(name, sizeof name, "%s.max_coning", bodies[b]);
		CHECK(findOutcome(&r, name) >= 0, "%s analysed by default", name);
		for (int i = 0; i < 12; ++i) {
			snprintf(name, sizeof name, "%s.%s", bodies[b], states[i]);
			CHECK(findOutcome(&r, name) >= 0, "final state %s analysed by default", name);
		}
	}
	/* momentum from rest, no external force: the final axial velocities are the relative
	 * one shared in the inverse mass ratio, u_upper = v M1 / (M1 + M2), u_lower = -v M2 /
	 * (M1 + M2), so their stiffness derivatives are dk times those ratios (same tolerance
	 * as d v / d k: the same runs and differences) */
	int ouU = findOutcome(&r, "upper.u"), ouL = findOutcome(&r, "lower.u");
	int pk = findParam(s, &r, kNames[0]);
	if (ouU >= 0 && ouL >= 0 && pk >= 0) {
		double gotU = r.derivative[pk * no + ouU], gotL = r.derivative[pk * no + ouL];
		double wantU = dk * M1 / sumM, wantL = -dk * M2 / sumM;
		printf("d u_upper / d k0: relative error %.2g; d u_lower / d k0: %.2g\n", rel(gotU, wantU),
		       rel(gotL, wantL));
		CHECK(rel(gotU, wantU) < DERIV_TOL, "d upper.u / d k0 = %.12g, analytic %.12g", gotU, wantU);
		CHECK(rel(gotL, wantL) < DERIV_TOL, "d lower.u / d k0 = %.12g, analytic %.12g", gotL, wantL);
	}
	CHECK(ssSens_WriteCsv(s, &r, "budget_direct.csv") == 0, "budget.csv written");
	ssSens_Free(&r);
	ssScenario_Destroy(s);
}

/* Shared stiffness (one parameter moving all three copies) and the masses in a group with
 * opposite correlations: total^2 = c_k^2 + (signed sum of the masses' contributions)^2. */
static void correlatedCase(ssRegistry *reg)
{
	const char *path = writeScenario("analytic_springs_corr.yaml", ", shared: true",
	                                 ", group: masses, rho: 0.5", ", group: masses, rho: -0.5");
	ssScenario *s = path ? load(path, reg) : NULL;
	CHECK(s != NULL, "correlated scenario loads");
	if (!s) return;
	const char *names[1] = {"rel.final_speed"};
	ssSensResult r;
	ssDiag d;
	ssDiag_Init(&d);
	int rc = ssSens_Compute(s, names, 1, 0.1, &r, &d);
	ssDiag_Print(&d, stderr);
	ssDiag_Free(&d);
	CHECK(rc == 0 && r.outcomeCount == 1, "one outcome (rc %d)", rc);
	CHECK(r.paramCount == 3, "shared stiffness is one parameter: 3, got %d", r.paramCount);
	if (rc == 0 && r.outcomeCount == 1) {
		double sumM = M1 + M2, mu = M1 * M2 / sumM, kTot = 3 * K;
		double v = S0 * sqrt(kTot / mu);
		double dkShared = v / (2 * K); /* d v / d k when all three move together */
		double dm1 = -(v / (2 * mu)) * M2 * M2 / (sumM * sumM);
		double dm2 = -(v / (2 * mu)) * M1 * M1 / (sumM * sumM);
		int pk = findParam(s, &r, "mechanisms.springs.stiffness[*]");
		CHECK(pk >= 0, "shared parameter named with [*]");
		if (pk >= 0)
			CHECK(rel(r.derivative[pk], dkShared) < DERIV_TOL, "shared d v / d k = %.12g vs %.12g",
			      r.derivative[pk], dkShared);
		/* rho +0.5 and -0.5: the masses move oppositely with the group factor */
		double direct = dm1 * TOL_M1 * 1.0 + dm2 * TOL_M2 * -1.0;
		double expect = sqrt(pow(dkShared * TOL_K, 2) + direct * direct);
		CHECK(rel(r.total[0], expect) < DERIV_TOL, "budget %.12g vs %.12g (direct within group)",
		      r.total[0], expect);
		double rss = sqrt(pow(dkShared * TOL_K, 2) + pow(dm1 * TOL_M1, 2) + pow(dm2 * TOL_M2, 2));
		CHECK(rel(r.total[0], rss) > 1e-3, "the group changes the total (%.12g vs RSS %.12g)",
		      r.total[0], rss);
	}
	ssSens_Free(&r);
	/* an unknown outcome is bad input */
	const char *bad[1] = {"rel.final_sped"};
	ssDiag_Init(&d);
	rc = ssSens_Compute(s, bad, 1, 0.1, &r, &d);
	CHECK(rc == -1 && ssDiag_HasErrors(&d), "unknown outcome refused (rc %d)", rc);
	ssDiag_Free(&d);
	ssSens_Free(&r);
	ssScenario_Destroy(s);
}

static int run(const char *cmd)
{
	int st = system(cmd);
	return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* --campaign: a campaign of the analytic case (tolerances of 5-10 %, v = s0 sqrt(K/mu)
 * nearly linear over them) is explained by the budget; a made-up campaign whose speed spreads
 * three times the linear spread is not; a campaign of another scenario is refused. */
static void campaignCase(void)
{
	char cmd[2048];
	/* N = 200: the campaign's sd is known to 1.96/sqrt(2 x 199) = 10 % (95 %); the linear
	 * spread differs from the true one by the curvature of sqrt over 3 sigma of 5-10 %
	 * tolerances, about 1 %, so the verdict "explained" cannot flip by chance */
	snprintf(cmd, sizeof cmd, "rm -rf sens_mc && \"%s\" mc analytic_springs.yaml -n 200 -j 2 -o sens_mc "
	         "> /dev/null 2>&1 && \"%s\" sensitivity analytic_springs.yaml -o sens_cmp --no-plot "
	         "--outcome rel.final_speed --campaign sens_mc > sens_cmp.txt", SS_TOOL, SS_TOOL);
	CHECK(run(cmd) == 0, "sensitivity --campaign exits 0");
	CHECK(run("grep -q 'rel.final_speed .* explained: the linear spread' sens_cmp.txt") == 0,
	      "the linear budget explains the analytic campaign");
	CHECK(run("grep -q 'Campaign .sens_mc.: 200 runs' sens_cmp/report.md") == 0, "verdict in report.md");
	/* a campaign three times wider than the budget's spread: rel.final_speed alternating
	 * v +- 3 x linear sd (sd of the column: 3 x linear sd x sqrt(N/(N-1))) */
	FILE *f = fopen("sens_cmp/budget.csv", "r");
	double total = NAN;
	if (f) {
		char line[2048];
		while (fgets(line, sizeof line, f))
			if (strstr(line, ",TOTAL,")) {
				/* the 13th field: contribution (the total) */
				char *p = line;
				for (int k = 0; k < 12 && p; ++k) p = strchr(p + 1, ',');
				if (p) total = strtod(p + 1, NULL);
			}
		fclose(f);
	}
	CHECK(isfinite(total) && total > 0, "total read from budget.csv (%g)", total);
	double linearSd = total / 3.0; /* every tolerance at 3 sigma, no group: total = 3 linear sd */
	CHECK(run("rm -rf sens_fake && mkdir sens_fake") == 0, "fake campaign folder");
	f = fopen("sens_fake/runs.csv", "w");
	if (f) {
		fprintf(f, "index,status,rel.final_speed[m/s]\n");
		for (int i = 0; i < 400; ++i)
			fprintf(f, "%d,ok,%.17g\n", i, 0.65 + (i % 2 ? 3.0 : -3.0) * linearSd);
		fclose(f);
	}
	snprintf(cmd, sizeof cmd, "\"%s\" sensitivity analytic_springs.yaml -o sens_cmp2 --no-plot "
	         "--outcome rel.final_speed --campaign sens_fake > sens_cmp2.txt", SS_TOOL);
	CHECK(run(cmd) == 0, "sensitivity --campaign (fake) exits 0");
	CHECK(run("grep -q 'not explained: the campaign spreads 3' sens_cmp2.txt") == 0,
	      "a spread three times the budget's is not explained");
	/* another scenario's campaign: refused */
	snprintf(cmd, sizeof cmd, "\"%s\" sensitivity analytic_springs_corr.yaml -o sens_cmp3 --no-plot "
	         "--outcome rel.final_speed --campaign sens_mc > /dev/null 2> sens_cmp3.txt", SS_TOOL);
	CHECK(run(cmd) == 2, "a campaign of another scenario: exit 2");
	CHECK(run("grep -q 'another scenario' sens_cmp3.txt") == 0, "says why");
}

static void commandCase(void)
{
	char cmd[2048];
	snprintf(cmd, sizeof cmd, "rm -rf sens_out && \"%s\" sensitivity analytic_springs.yaml -o sens_out "
	         "--outcome rel.final_speed --outcome distance > sens_stdout.txt", SS_TOOL);
	int st = run(cmd);
	CHECK(st == 0, "sensitivity exits 0, got %d", st);
	FILE *f = fopen("sens_out/budget.csv", "r");
	CHECK(f != NULL, "budget.csv written");
	if (f) {
		char line[2048];
		int rows = 0, totals = 0;
		CHECK(fgets(line, sizeof line, f) && !strncmp(line, "outcome,outcome_unit,nominal,rank,parameter", 43),
		      "header");
		while (fgets(line, sizeof line, f)) {
			++rows;
			totals += strstr(line, ",TOTAL,") != NULL;
		}
		fclose(f);
		CHECK(rows == 2 * (5 + 1), "5 parameter rows and a total per outcome, got %d", rows);
		CHECK(totals == 2, "two totals, got %d", totals);
	}
	f = fopen("sens_stdout.txt", "r");
	if (f) {
		char buf[8192];
		size_t n = fread(buf, 1, sizeof buf - 1, f);
		buf[n] = 0;
		fclose(f);
		CHECK(strstr(buf, "rel.final_speed: nominal") && strstr(buf, "value.distance: nominal"),
		      "ranked table on stdout");
	}
	/* report.md and the bar chart scripts (rendering needs gnuplot: not checked here) */
	CHECK(run("grep -q '^## rel.final_speed' sens_out/report.md") == 0, "report.md has the budget section");
	CHECK(run("grep -q 'plot .bars' sens_out/figures/budget_rel.final_speed.gp") == 0, "bar chart script");
	campaignCase();
	snprintf(cmd, sizeof cmd, "\"%s\" sensitivity --help > /dev/null", SS_TOOL);
	CHECK(run(cmd) == 0, "--help: exit 0");
	/* a stroke whose -h step leaves its bounds (> 0): that run fails, exit 3, flagged */
	snprintf(cmd, sizeof cmd, "sed 's/stroke: 0.05 m/stroke: {nominal: 0.001 m, tol: 0.05 m}/' "
	         "analytic_springs.yaml > analytic_fail.yaml && rm -rf sens_fail && \"%s\" sensitivity "
	         "analytic_fail.yaml -o sens_fail --quiet --outcome rel.final_speed 2>/dev/null", SS_TOOL);
	CHECK(run(cmd) == 3, "a failed run: exit 3");
	CHECK(run("grep -q 'mechanisms.springs.stroke.*,failed$' sens_fail/budget.csv") == 0,
	      "the stroke's derivative is flagged failed");
	/* no dispersions: nothing to differentiate, bad input */
	snprintf(cmd, sizeof cmd, "sed -e 's/mass: {nominal: \\([0-9]*\\) kg.*}/mass: \\1 kg/' "
	         "-e 's/stiffness: {nominal: \\([0-9]*\\) N\\/m.*}/stiffness: \\1 N\\/m/' "
	         "analytic_springs.yaml > analytic_nodisp.yaml && \"%s\" sensitivity analytic_nodisp.yaml "
	         "-o sens_nodisp --quiet 2>/dev/null", SS_TOOL);
	CHECK(run(cmd) == 2, "no dispersions: exit 2");
	snprintf(cmd, sizeof cmd, "\"%s\" sensitivity analytic_springs.yaml -o sens_out --outcome nope 2>/dev/null", SS_TOOL);
	CHECK(run(cmd) == 2, "unknown outcome: exit 2");
	snprintf(cmd, sizeof cmd, "\"%s\" sensitivity missing.yaml 2>/dev/null", SS_TOOL);
	CHECK(run(cmd) == 2, "missing scenario: exit 2");
	snprintf(cmd, sizeof cmd, "\"%s\" sensitivity analytic_springs.yaml --step 0 2>/dev/null", SS_TOOL);
	CHECK(run(cmd) == 2, "bad step: exit 2");
	snprintf(cmd, sizeof cmd, "\"%s\" sensitivity analytic_springs.yaml -o /proc/nope/x --quiet 2>/dev/null", SS_TOOL);
	CHECK(run(cmd) == 2, "unwritable folder: exit 2");
}

int main(void)
{
	ssRegistry *reg = ssCreateRegistry(0);
	ssRegistry_AddFolder(reg, SS_PLUGIN_DIR);
	ssDiag d;
	ssDiag_Init(&d);
	if (!ssRegistry_Find(reg, "dopri5", &d) || !ssRegistry_Find(reg, "spring", &d)) {
		fprintf(stderr, "dopri5 or spring not built: skipping\n");
		ssDiag_Free(&d);
		ssRegistry_Destroy(reg);
		return 77;
	}
	ssDiag_Free(&d);
	analyticCase(reg);
	correlatedCase(reg);
	commandCase();
	ssRegistry_Destroy(reg);
	if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
	return failures ? 1 : 0;
}
