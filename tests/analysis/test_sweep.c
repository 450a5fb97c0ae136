/*
 * stagesep sweep on the analytic spring case (test_sensitivity): v_rel = s0 sqrt(3 k / mu)
 * after the stroke, so every point of a sweep over the stiffness (and, for a grid, the
 * upper mass) has a known final speed. Checked: the values written into the scenario with
 * their units (kN/m read as 1000 N/m), sweep.csv's points, speeds (1e-9 relative: the
 * integrator's accuracy, rtol 1e-13, measured a few 1e-12) and verdicts, a two-parameter
 * grid, the figure scripts, and located errors for a wrong path or unit.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "report/csvtable.h"

#include "sstcheck.h"

static const double M1 = 2000.0, M2 = 500.0, S0 = 0.05;

static double speed(double k, double m2)
{
	double mu = M1 * m2 / (M1 + m2);
	return S0 * sqrt(3 * k / mu);
}

static int run(const char *cmd)
{
	int st = system(cmd);
	return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void writeScenario(const char *file)
{
	FILE *f = fopen(file, "w");
	if (!f) return;
	fprintf(f,
	        "name: analytic_sweep\n"
	        "time: {end: 0.4 s, output_step: 10 ms}\n"
	        "integrator: {plugin: dopri5, rtol: 1e-13, atol: 1e-15}\n"
	        "bodies:\n"
	        "  - name: lower\n"
	        "    mass: {nominal: %g kg, tol: 200 kg}\n"
	        "    inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2}\n"
	        "    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
	        "  - name: upper\n"
	        "    mass: %g kg\n"
	        "    inertia: {Ix: 50 kg m^2, Iy: 200 kg m^2, Iz: 200 kg m^2}\n"
	        "    initial: {position: [3 m, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
	        "relative: [lower, upper]\n"
	        "mechanisms:\n"
	        "  - plugin: spring\n"
	        "    name: springs\n"
	        "    count: 3\n"
	        "    body_a: lower\n"
	        "    body_b: upper\n"
	        "    stiffness: {nominal: 22500 N/m, tol: 5 %%}\n"
	        "    stroke: %g m\n"
	        "    radius: 0 m\n"
	        "    x_a: 2.5 m\n"
	        "    x_b: -0.5 m\n"
	        "requirements:\n"
	        "  - {name: distance, min_distance: 3.225 m, at: 0.4 s}\n",
	        M1, M2, S0);
	fclose(f);
}

int main(void)
{
	writeScenario("analytic_sweep.yaml");
	char cmd[2048];
	/* 1-D, the range in kN/m: 20, 21, ..., 25 kN/m */
	snprintf(cmd, sizeof cmd, "rm -rf sw1 && \"%s\" sweep analytic_sweep.yaml --param mechanisms.springs.stiffness "
	         "--from '20 kN/m' --to '25 kN/m' --steps 6 -o sw1 > sw1.txt", SS_TOOL);
	int st = run(cmd);
	if (st == 77) return 77;
	CHECK(st == 0, "sweep exits 0, got %d", st);
	ssCsvTable t;
	char why[256];
	memset(&t, 0, sizeof t);
	if (ssCsv_Read("sw1/sweep.csv", &t, why, sizeof why) == 0) {
		int cx = ssCsv_Find(&t, "mechanisms.springs.stiffness[kN/m]");
		int cv = ssCsv_Find(&t, "rel.final_speed[m/s]");
		int cr = ssCsv_Find(&t, "req.distance");
		CHECK(cx >= 0 && cv >= 0 && cr >= 0, "columns (%d %d %d)", cx, cv, cr);
		CHECK(t.rows == 6, "6 points, got %d", t.rows);
		for (int i = 0; cx >= 0 && cv >= 0 && cr >= 0 && i < t.rows; ++i) {
			double k = ssCsv_At(&t, i, cx), v = ssCsv_At(&t, i, cv), expect = speed(1000 * k, M2);
			CHECK(fabs(k - (20 + i)) < 1e-12, "point %d at %g kN/m", i, k);
			CHECK(fabs(v - expect) < 1e-9 * expect, "point %d: v %.15g, analytic %.15g", i, v, expect);
			/* d(0.4) = 3 + s0 + s0 w 0.4 - s0 pi / 2 >= 3.225 m  <=>  w >= 12.69 1/s, k >= 21.5 kN/m */
			double w = expect / S0, d = 3 + S0 + S0 * w * 0.4 - S0 * M_PI / 2;
			const char *verdict = ssCsv_Text(&t, i, cr);
			CHECK(verdict && !strcmp(verdict, d >= 3.225 ? "pass" : "fail"), "point %d: verdict %s, d %.6f", i,
			      verdict ? verdict : "?", d);
		}
	} else {
		CHECK(0, "sweep.csv: %s", why);
	}
	ssCsv_Free(&t);
	CHECK(run("test -s sw1/figures/sweep_rel.final_speed.gp && test -s sw1/figures/sweep_value.distance.gp") == 0,
	      "figure scripts");
	CHECK(run("grep -q 'requirement distance' sw1/figures/sweep_value.distance.gp") == 0, "limit drawn");
	/* 2-D grid: stiffness x upper mass (a plain value, not dispersed; no unit: the scenario's kg) */
	snprintf(cmd, sizeof cmd, "rm -rf sw2 && \"%s\" sweep analytic_sweep.yaml --param mechanisms.springs.stiffness "
	         "--from '20000 N/m' --to '24000 N/m' --steps 3 --param bodies.upper.mass --from 400 --to 600 --steps 3 "
	         "-o sw2 --outcome rel.final_speed --outcome distance > sw2.txt", SS_TOOL);
	CHECK(run(cmd) == 0, "2-D sweep exits 0");
	memset(&t, 0, sizeof t);
	if (ssCsv_Read("sw2/sweep.csv", &t, why, sizeof why) == 0) {
		int ck = ssCsv_Find(&t, "mechanisms.springs.stiffness[N/m]");
		int cm = ssCsv_Find(&t, "bodies.upper.mass[kg]");
		int cv = ssCsv_Find(&t, "rel.final_speed[m/s]");
		CHECK(t.rows == 9 && ck >= 0 && cm >= 0 && cv >= 0, "9 grid points (%d rows)", t.rows);
		for (int i = 0; ck >= 0 && cm >= 0 && cv >= 0 && i < t.rows; ++i) {
			double k = ssCsv_At(&t, i, ck), m = ssCsv_At(&t, i, cm), v = ssCsv_At(&t, i, cv);
			CHECK(fabs(k - (20000 + 2000 * (i % 3))) < 1e-9 && fabs(m - (400 + 100 * (i / 3))) < 1e-9,
			      "grid point %d: %g N/m, %g kg", i, k, m);
			CHECK(fabs(v - speed(k, m)) < 1e-9 * v, "grid point %d: v %.15g vs %.15g", i, v, speed(k, m));
		}
	} else {
		CHECK(0, "sw2/sweep.csv: %s", why);
	}
	ssCsv_Free(&t);
	CHECK(run("grep -q 'cntrparam levels discrete 3.225' sw2/figures/sweep_value.distance.gp") == 0,
	      "contour of the limit on the grid");
	/* the same grid over 2 worker processes (the points' texts loaded in the workers, out of
	 * order) and with -j 1 (one after the other in the tool): sweep.csv byte for byte */
	snprintf(cmd, sizeof cmd, "rm -rf sw2j1 sw2j2 && for j in 1 2; do \"%s\" sweep analytic_sweep.yaml "
	         "--param mechanisms.springs.stiffness --from '20000 N/m' --to '24000 N/m' --steps 3 --param "
	         "bodies.upper.mass --from 400 --to 600 --steps 3 -j $j --no-plot --quiet -o sw2j$j || exit 1; done && "
	         "cmp sw2j1/sweep.csv sw2j2/sweep.csv", SS_TOOL);
	CHECK(run(cmd) == 0, "sweep -j 1 and -j 2 give different sweep.csv (or failed)");
	/* bad input: a path that does not exist (located, naming what is there), a wrong unit */
	snprintf(cmd, sizeof cmd, "\"%s\" sweep analytic_sweep.yaml --param mechanisms.spring.stiffness --from 1 --to 2 "
	         "--steps 2 -o sw3 2> sw3.txt", SS_TOOL);
	CHECK(run(cmd) == 2, "unknown path: exit 2");
	CHECK(run("grep -q 'analytic_sweep.yaml:[0-9]*:[0-9]*: error: mechanisms.spring.stiffness: .*springs' sw3.txt") == 0,
	      "located error naming the mechanism");
	snprintf(cmd, sizeof cmd, "\"%s\" sweep analytic_sweep.yaml --param bodies.upper.mass --from '1 m' --to '2 m' "
	         "--steps 2 -o sw4 2> sw4.txt", SS_TOOL);
	CHECK(run(cmd) == 2, "a length for a mass: exit 2");
	snprintf(cmd, sizeof cmd, "\"%s\" sweep analytic_sweep.yaml --param bodies.upper.mass --from 400 --steps 2 2>/dev/null",
	         SS_TOOL);
	CHECK(run(cmd) == 2, "--to missing: exit 2");
	if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
	return failures ? 1 : 0;
}
