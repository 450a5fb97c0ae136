/*
 * envelope.csv's percentile columns (issue 10: a bounded or skewed quantity is read by its
 * 0.135 % and 99.865 % percentiles, not by mean -+ 3 sd alone) against a campaign computed
 * by hand.
 *
 * Two free bodies, no force: the upper one leaves at a dispersed speed v_i along x from 3 m,
 * so at every time t run i has rel.distance = 3 + v_i t and rel.speed = v_i exactly (a
 * coast: the integrator's error is round-off). The v_i are read back from runs.csv (the
 * sampled value of each run); the percentiles of those hand-made values, by linear
 * interpolation between order statistics (h = (n - 1) p), written here from the definition,
 * must equal envelope.csv's p0.135 and p99.865 at every envelope time to 1e-9 m (m/s): the
 * round-off of 3 + v t in the integrator is about 1e-15 m, the envelope prints 17 digits.
 *
 * 1500 runs: the tails keep floor(1499 * 0.00135) + 2 = 4 values each, and the 0.135 %
 * percentile interpolates between the 3rd and 4th smallest, so the bounded-memory tails
 * are exercised (values enter and leave them). The same campaign with 1 and 2 workers
 * gives a byte-identical envelope.csv (the percentiles depend on the set of runs only).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/csvtable.h"
#include "sstest.h"

enum { N_RUNS = 1500 };

static const char *kScenario =
    "name: coast\n"
    "time: {end: 1 s, output_step: 50 ms}\n"
    "integrator: {plugin: dopri5, rtol: 1e-12, atol: 1e-14}\n"
    "bodies:\n"
    "  - name: lower\n"
    "    mass: 1000 kg\n"
    "    inertia: {Ix: 100 kg m^2, Iy: 200 kg m^2, Iz: 200 kg m^2}\n"
    "  - name: upper\n"
    "    mass: 100 kg\n"
    "    inertia: {Ix: 10 kg m^2, Iy: 20 kg m^2, Iz: 20 kg m^2}\n"
    "    initial: {position: [3 m, 0 m, 0 m], velocity: [{nominal: 1 m/s, tol: 0.3 m/s}, 0 m/s, 0 m/s]}\n"
    "monte_carlo: {seed: 7, envelope_step: 0.1 s}\n";

static int cmpDouble(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* the percentile p (percent) of the sorted x[0..n), from the definition */
static double percentile(const double *x, long n, double p)
{
	double h = (double)(n - 1) * p / 100.0;
	long lo = (long)floor(h);
	double hi = lo + 1 < n ? x[lo + 1] : x[lo];
	return x[lo] + (h - (double)lo) * (hi - x[lo]);
}

static int column(const ssCsvTable *t, const char *name)
{
	int c = ssCsv_Find(t, name);
	if (c < 0) {
		fprintf(stderr, "no column %s\n", name);
		sst_failures++;
	}
	return c;
}

int main(void)
{
	const char *dir = sst_mkdtemp("pct_");
	char scen[4200], cmd[9000], out[8192], path[4300], why[256];
	snprintf(scen, sizeof scen, "%s/coast.yaml", dir);
	sst_writeText(scen, kScenario);
	for (int j = 1; j <= 2; ++j) {
		snprintf(cmd, sizeof cmd, "'%s' mc '%s' -n %d -j %d -o '%s/j%d' --quiet 2>&1", SS_TOOL, scen, N_RUNS, j, dir, j);
		int st = sst_sh(cmd, out, sizeof out);
		snprintf(path, sizeof path, "the %d-run campaign with -j %d", N_RUNS, j);
		sst_check(st == 0, path, out);
	}
	if (sst_failures) return sst_finish(sst_failures);
	snprintf(cmd, sizeof cmd, "cmp -s '%s/j1/envelope.csv' '%s/j2/envelope.csv'", dir, dir);
	sst_check(sst_sh(cmd, NULL, 0) == 0, "envelope.csv is byte-identical with 1 and 2 workers", NULL);

	/* the sampled speeds */
	ssCsvTable runs, env;
	snprintf(path, sizeof path, "%s/j2/runs.csv", dir);
	if (ssCsv_Read(path, &runs, why, sizeof why) != 0) {
		sst_check(0, "read runs.csv", why);
		return sst_finish(sst_failures);
	}
	int vc = -1;
	for (int c = 0; c < runs.cols && vc < 0; ++c)
		if (strstr(runs.names[c], "upper") && strstr(runs.names[c], "velocity")) vc = c;
	sst_check(vc >= 0 && runs.rows == N_RUNS, "runs.csv has every run's sampled upper velocity", NULL);
	if (vc < 0) return sst_finish(sst_failures);
	double *v = malloc(N_RUNS * sizeof *v), *d = malloc(N_RUNS * sizeof *d);
	for (int r = 0; r < N_RUNS; ++r) v[r] = ssCsv_At(&runs, r, vc);

	snprintf(path, sizeof path, "%s/j2/envelope.csv", dir);
	if (ssCsv_Read(path, &env, why, sizeof why) != 0) {
		sst_check(0, "read envelope.csv", why);
		return sst_finish(sst_failures);
	}
	int tc = column(&env, "time[s]"), nc = column(&env, "runs");
	int dlo = column(&env, "rel.distance.p0.135[m]"), dhi = column(&env, "rel.distance.p99.865[m]");
	int slo = column(&env, "rel.speed.p0.135[m/s]"), shi = column(&env, "rel.speed.p99.865[m/s]");
	int dmin = column(&env, "rel.distance.min[m]"), dmax = column(&env, "rel.distance.max[m]");
	if (sst_failures) return sst_finish(sst_failures);
	sst_check(env.rows == 11, "envelope.csv has the 11 times of a 1 s run at 0.1 s", NULL);
	double worst = 0;
	int bad = 0;
	for (int r = 0; r < env.rows; ++r) {
		double t = ssCsv_At(&env, r, tc);
		bad += ssCsv_At(&env, r, nc) != N_RUNS;
		for (int i = 0; i < N_RUNS; ++i) d[i] = 3.0 + v[i] * t;
		qsort(d, N_RUNS, sizeof *d, cmpDouble);
		double want[2] = {percentile(d, N_RUNS, 0.135), percentile(d, N_RUNS, 99.865)};
		double got[2] = {ssCsv_At(&env, r, dlo), ssCsv_At(&env, r, dhi)};
		for (int k = 0; k < 2; ++k) worst = fmax(worst, fabs(got[k] - want[k]));
		/* between min and max, strictly once the runs spread (1500 runs put 2 values below
		 * p0.135); at t = 0 every run is at 3 m */
		double lo = ssCsv_At(&env, r, dmin), hi = ssCsv_At(&env, r, dmax);
		if (t > 0) bad += !(lo < got[0] && got[0] < got[1] && got[1] < hi);
		else bad += !(lo == 3.0 && got[0] == 3.0 && got[1] == 3.0 && hi == 3.0);
		if (r == 5)
			printf("t = %.2f s: rel.distance p0.135 %.12f (hand %.12f), p99.865 %.12f (hand %.12f) m\n", t, got[0],
			       want[0], got[1], want[1]);
	}
	SST_NEAR(worst, 0, 1e-9, "largest |envelope - hand| of rel.distance's percentiles over the times (m)");
	sst_check(bad == 0, "every time: all runs counted, min < p0.135 < p99.865 < max (all 3 m at t = 0)", NULL);
	memcpy(d, v, N_RUNS * sizeof *d);
	qsort(d, N_RUNS, sizeof *d, cmpDouble);
	double sw = 0;
	for (int r = 0; r < env.rows; ++r) {
		sw = fmax(sw, fabs(ssCsv_At(&env, r, slo) - percentile(d, N_RUNS, 0.135)));
		sw = fmax(sw, fabs(ssCsv_At(&env, r, shi) - percentile(d, N_RUNS, 99.865)));
	}
	SST_NEAR(sw, 0, 1e-9, "largest |envelope - hand| of rel.speed's percentiles (m/s)");
	/* the check can fail: the hand percentiles are not the extremes themselves */
	sst_check(percentile(d, N_RUNS, 0.135) > d[0] && percentile(d, N_RUNS, 99.865) < d[N_RUNS - 1],
	          "the percentiles differ from min and max (the check tells them apart)", NULL);
	free(v);
	free(d);
	ssCsv_Free(&runs);
	ssCsv_Free(&env);
	return sst_finish(sst_failures);
}
