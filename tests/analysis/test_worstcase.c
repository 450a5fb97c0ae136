/*
 * stagesep worstcase on the analytic spring case of test_sensitivity: two rigid bodies, three
 * springs on the CG line, no gravity. The springs extend by x = s0 (1 - cos w t) until the
 * stroke ends at w t = pi/2 with v = s0 w, w = sqrt(K / mu), so the CG distance at t after
 * the stroke is
 *     d(t) = d0 + s0 + s0 w t - s0 pi / 2,
 * linear in w and monotone in every parameter (w grows with each k, falls with each mass):
 * the worst case of the requirement min_distance is the sign-stacked corner (every k at
 * -tol, both masses at +tol), and the local search must not move it. The limit is set
 * between the nominal and the corner distance, so the requirement holds at the nominal and
 * fails at the worst case; the sigma level where it starts to fail is the t solving
 * d(t) = limit with every parameter at t sd, found here by a bisection on the formula (the
 * oracle shares no code with the command). The worst case replays exactly with run --case.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "analysis/worstcase.h"
#include "plugin/registry.h"
#include "report/csvtable.h"
#include "scenario/scenario.h"

#include "sstcheck.h"

static const double M1 = 2000.0, M2 = 500.0, K = 22500.0, S0 = 0.05, D0 = 3.0, T = 0.4;
/* standard deviations: stiffness 5 % at 3 sigma, masses 10 % at 3 sigma */
static const double SD_K = 0.05 * 22500.0 / 3, SD_M1 = 200.0 / 3, SD_M2 = 50.0 / 3;

/* the distance at T with every parameter moved t sd in its adverse direction */
static double distanceAt(double t)
{
	double k = 3 * (K - t * SD_K), m1 = M1 + t * SD_M1, m2 = M2 + t * SD_M2;
	double w = sqrt(k / (m1 * m2 / (m1 + m2)));
	return D0 + S0 + S0 * w * T - S0 * M_PI / 2;
}

/* kExtra, m2Extra: text after the stiffness's and the upper mass's tolerance */
static void writeScenarioWith(const char *file, double limit, const char *kExtra, const char *m2Extra)
{
	FILE *f = fopen(file, "w");
	if (!f) return;
	fprintf(f,
	        "name: analytic_worstcase\n"
	        "time: {end: 0.4 s, output_step: 10 ms}\n"
	        "integrator: {plugin: dopri5, rtol: 1e-13, atol: 1e-15}\n"
	        "bodies:\n"
	        "  - name: lower\n"
	        "    mass: {nominal: %g kg, tol: 200 kg}\n"
	        "    inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2}\n"
	        "    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
	        "  - name: upper\n"
	        "    mass: {nominal: %g kg, tol: 50 kg%s}\n"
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
	        "  - {name: distance, min_distance: %.17g m, at: 0.4 s}\n",
	        M1, M2, m2Extra, K, kExtra, S0, limit);
	fclose(f);
}

static void writeScenario(const char *file, double limit) { writeScenarioWith(file, limit, "", ""); }

/* the distance at T with the springs' stiffness at tk sd, the masses at t1 and t2 sd (each
 * in its own adverse direction: k down, masses up) */
static double distanceAt3(double tk, double t1, double t2)
{
	double k = 3 * (K - tk * SD_K), m1 = M1 + t1 * SD_M1, m2 = M2 + t2 * SD_M2;
	double w = sqrt(k / (m1 * m2 / (m1 + m2)));
	return D0 + S0 + S0 * w * T - S0 * M_PI / 2;
}

static int run(const char *cmd)
{
	int st = system(cmd);
	return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static double rel(double a, double b) { return fabs(a - b) / fabs(b); }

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
	double dNominal = distanceAt(0), dCorner = distanceAt(3);
	double limit = 0.5 * (dNominal + dCorner);
	/* the oracle's first failing sigma level: d(t) = limit, d decreasing in t */
	double lo = 0, hi = 3;
	for (int i = 0; i < 200; ++i) {
		double mid = 0.5 * (lo + hi);
		if (distanceAt(mid) >= limit) lo = mid;
		else hi = mid;
	}
	double failSigma = 0.5 * (lo + hi);
	writeScenario("analytic_worstcase.yaml", limit);
	ssDiag_Init(&d);
	ssScenario *s = ssLoadScenario("analytic_worstcase.yaml", reg, &d);
	ssDiag_Print(&d, stderr);
	ssDiag_Free(&d);
	CHECK(s != NULL, "scenario loads");
	if (s) {
		ssWcResult r;
		ssDiag_Init(&d);
		int rc = ssWc_Compute(s, NULL, &r, &d);
		ssDiag_Print(&d, stderr);
		ssDiag_Free(&d);
		CHECK(rc == 0, "compute returns %d", rc);
		if (rc == 0) {
			const ssWcRequirement *q = &r.req[0];
			/* integrator rtol 1e-13 (test_sensitivity: velocities to a few 1e-12): the
			 * distances to 1e-9 relative leave a margin of 100 */
			printf("nominal %.15g (analytic %.15g), corner %.15g (analytic %.15g), worst %.15g\n",
			       q->nominalValue, dNominal, q->cornerValue, dCorner, q->worstValue);
			CHECK(rel(q->nominalValue, dNominal) < 1e-9, "nominal distance %.15g vs %.15g", q->nominalValue, dNominal);
			CHECK(rel(q->cornerValue, dCorner) < 1e-9, "corner distance %.15g vs %.15g", q->cornerValue, dCorner);
			/* a monotone response: the worst case is the corner itself, bit for bit */
			CHECK(q->worstValue == q->cornerValue && q->improvements == 0,
			      "the search left the corner (%d moves, %.17g vs %.17g)", q->improvements, q->worstValue,
			      q->cornerValue);
			for (int p = 0; p < r.paramCount; ++p) {
				char name[256];
				ssSens_ParamName(s, &r.params[p], name, sizeof name);
				double expect = strstr(name, "stiffness") ? -3.0 : 3.0;
				CHECK(fabs(q->worstT[p] - expect) < 1e-12, "%s at %g sd, expected %g", name, q->worstT[p], expect);
			}
			CHECK(q->verdict == SS_WC_FAILS_WORST, "verdict %s", ssWc_VerdictName(q->verdict));
			/* bisection to 3 / 2^14 = 2e-4 sd */
			printf("first failure at %.6f sigma (analytic %.6f)\n", q->failSigma, failSigma);
			CHECK(fabs(q->failSigma - failSigma) < 5e-4, "fails from %.6f sigma, analytic %.6f", q->failSigma,
			      failSigma);
			CHECK(r.runs == 1 + 2 * 5 + 1 + q->searchRuns, "runs %ld", r.runs);
		}
		ssWc_Free(&r);
		/* --sigma 9: the paper's "large sigma values"; the corner moves out to 9 sd */
		ssWcOptions o;
		ssWc_DefaultOptions(&o);
		o.sigma = 9;
		ssDiag_Init(&d);
		rc = ssWc_Compute(s, &o, &r, &d);
		ssDiag_Free(&d);
		CHECK(rc == 0 && rel(r.req[0].worstValue, distanceAt(9)) < 1e-9, "9 sigma: %.15g vs %.15g",
		      rc == 0 ? r.req[0].worstValue : NAN, distanceAt(9));
		ssWc_Free(&r);
		ssScenario_Destroy(s);
	}
	/* Correlation groups (issue 11): the stiffness (one shared draw for the three springs)
	 * and the upper mass in one group. With rho +1 and +1 their scores are equal, so the
	 * uncorrelated corner (k at -3 sd, m2 at +3 sd) is out of reach: along the line
	 * z_k = z_m2 = s the distance falls with s (d ln w / ds = (SD_K / K - M1 SD_M2 / ((M1 +
	 * M2) M2)) / 2 < 0 in the k-up, m2-up direction), so the worst case is both at +3 sd, the
	 * lower mass at +3 sd. With rho +1 and -1 the scores are opposite and the uncorrelated
	 * corner is the worst case again. Tolerance: as for the uncorrelated corner (1e-9). */
	struct {
		const char *m2Extra;
		double tk, tm2; /* the worst case: parameter offsets in sd, signed as the values */
	} groups[2] = {{", group: km, rho: 1", 3.0, 3.0}, {", group: km, rho: -1", -3.0, 3.0}};
	for (int g = 0; g < 2; ++g) {
		writeScenarioWith("analytic_wc_group.yaml", limit, ", shared: true, group: km, rho: 1", groups[g].m2Extra);
		ssDiag_Init(&d);
		ssScenario *sg = ssLoadScenario("analytic_wc_group.yaml", reg, &d);
		ssDiag_Print(&d, stderr);
		ssDiag_Free(&d);
		CHECK(sg != NULL, "grouped scenario %d loads", g);
		if (!sg) continue;
		ssWcResult r;
		ssDiag_Init(&d);
		int rc = ssWc_Compute(sg, NULL, &r, &d);
		ssDiag_Print(&d, stderr);
		ssDiag_Free(&d);
		CHECK(rc == 0, "grouped compute returns %d", rc);
		if (rc == 0) {
			const ssWcRequirement *q = &r.req[0];
			/* distanceAt3 takes k's offset in its adverse (downward) sense */
			double want = distanceAt3(-groups[g].tk, 3.0, groups[g].tm2);
			printf("group %d: worst %.15g (analytic %.15g; uncorrelated corner %.15g)\n", g, q->worstValue, want,
			       distanceAt(3));
			CHECK(rel(q->worstValue, want) < 1e-9, "group %d: worst %.15g vs %.15g", g, q->worstValue, want);
			for (int p = 0; p < r.paramCount; ++p) {
				char name[256];
				ssSens_ParamName(sg, &r.params[p], name, sizeof name);
				double expect = strstr(name, "stiffness") ? groups[g].tk : strstr(name, "upper") ? groups[g].tm2 : 3.0;
				CHECK(fabs(q->worstT[p] - expect) < 1e-12, "group %d: %s at %g sd, expected %g", g, name,
				      q->worstT[p], expect);
			}
			if (g == 0)
				CHECK(q->worstValue > distanceAt(3) + 1e-6,
				      "the correlated worst case is milder than the forbidden corner (%.15g vs %.15g)", q->worstValue,
				      distanceAt(3));
		}
		ssWc_Free(&r);
		ssScenario_Destroy(sg);
	}
	/* the command, and the exact replay through run --case */
	char cmd[2048];
	snprintf(cmd, sizeof cmd, "rm -rf wc_out wc_run && \"%s\" worstcase analytic_worstcase.yaml -o wc_out > wc_stdout.txt",
	         SS_TOOL);
	CHECK(run(cmd) == 1, "worstcase exits 1: the requirement fails at the worst case");
	CHECK(run("grep -q 'starts to fail at' wc_stdout.txt") == 0, "the first failing sigma level is reported");
	snprintf(cmd, sizeof cmd, "\"%s\" run analytic_worstcase.yaml --case wc_out/worstcase.yaml -o wc_run -q", SS_TOOL);
	CHECK(run(cmd) == 1, "the replay fails the requirement too (exit 1)");
	ssCsvTable a, b;
	char why[256];
	memset(&a, 0, sizeof a);
	memset(&b, 0, sizeof b);
	if (ssCsv_Read("wc_out/worstcase.csv", &a, why, sizeof why) == 0 &&
	    ssCsv_Read("wc_run/case.csv", &b, why, sizeof why) == 0) {
		double wv = ssCsv_At(&a, 0, ssCsv_Find(&a, "worst_value"));
		double rv = ssCsv_At(&b, 0, ssCsv_Find(&b, "value.distance[m]"));
		printf("worst case %.17g, replayed %.17g\n", wv, rv);
		CHECK(isfinite(wv) && wv == rv, "the replay gives exactly the worst case: %.17g vs %.17g", rv, wv);
	} else {
		CHECK(0, "result tables readable: %s", why);
	}
	ssCsv_Free(&a);
	ssCsv_Free(&b);
	/* bad input */
	snprintf(cmd, sizeof cmd, "\"%s\" worstcase analytic_worstcase.yaml --sigma 0 2>/dev/null", SS_TOOL);
	CHECK(run(cmd) == 2, "--sigma 0: exit 2");
	snprintf(cmd, sizeof cmd, "sed '/^requirements:/,$d' analytic_worstcase.yaml > analytic_noreq.yaml && "
	         "\"%s\" worstcase analytic_noreq.yaml -o wc_noreq 2>/dev/null", SS_TOOL);
	CHECK(run(cmd) == 2, "no requirement: exit 2");
	snprintf(cmd, sizeof cmd, "printf 'case:\\n  values:\\n    bodies.lower.mas: 1\\n' > bad_case.yaml && \"%s\" run "
	         "analytic_worstcase.yaml --case bad_case.yaml -o wc_bad 2> bad_case.txt", SS_TOOL);
	CHECK(run(cmd) == 2, "a case naming an unknown parameter: exit 2");
	CHECK(run("grep -q 'bad_case.yaml:3:5: error: bodies.lower.mas' bad_case.txt") == 0, "located error");
	ssRegistry_Destroy(reg);
	if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
	return failures ? 1 : 0;
}
