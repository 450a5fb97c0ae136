/*
 * Benchmark of the rare-event methods (issue 17, docs/rare_events.md), on the tail-off
 * catch-up case examples/rare_recontact.yaml:
 *  1. P about 1e-5: the example with tighter tolerances (v0 +- 0.035 m/s, f0 +- 10 % at
 *     3 sigma), so the 10 cm clearance fails about once in 1e5 runs. FORM, subset
 *     simulation (N per level, default 1000) and importance sampling (N, default 1000):
 *     runs, CPU seconds, estimate and CoV, and the plain Monte Carlo runs the same CoV would
 *     need, (1 - P) / (P CoV^2), with what they would cost at the measured seconds per run;
 *  2. P about 1.5e-3 (the example as it is): subset simulation and importance sampling
 *     against a plain campaign of PLAIN runs (default 100000; `mc` with 2 workers), each
 *     with its 95 % interval (Clopper-Pearson for the campaign).
 *
 *   bench_rare [N_PER_LEVEL] [PLAIN_RUNS]     (PLAIN_RUNS 0 skips the campaign)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include "analysis/rare_scenario.h"
#include "mc/mc.h"
#include "plugin/registry.h"
#include "scenario/scenario.h"
#include "util/fsutil.h"
#include "sstmp.h"

static double cpuSeconds(void)
{
	struct rusage ru, rc;
	getrusage(RUSAGE_SELF, &ru);
	getrusage(RUSAGE_CHILDREN, &rc);
	return ru.ru_utime.tv_sec + ru.ru_stime.tv_sec + rc.ru_utime.tv_sec + rc.ru_stime.tv_sec +
	       1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec + rc.ru_utime.tv_usec + rc.ru_stime.tv_usec);
}

static double wallSeconds(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static ssScenario *loadText(const char *text, const char *name, ssRegistry *reg)
{
	ssDiag d;
	ssDiag_Init(&d);
	ssScenario *s = ssLoadScenarioText(text, strlen(text), name, reg, NULL, &d);
	ssDiag_Print(&d, stderr);
	ssDiag_Free(&d);
	return s;
}

static char *replace(const char *text, const char *from, const char *to)
{
	const char *at = strstr(text, from);
	if (!at) return NULL;
	size_t n = strlen(text) - strlen(from) + strlen(to) + 1;
	char *out = malloc(n);
	if (!out) return NULL;
	snprintf(out, n, "%.*s%s%s", (int)(at - text), text, to, at + strlen(from));
	return out;
}

typedef struct Row {
	const char *what;
	long runs;
	double p, cov, cpu, wall;
} Row;

static Row analyse(ssScenario *s, ssRareMethod m, long n, const char *dir)
{
	ssRareScenarioOptions opt;
	memset(&opt, 0, sizeof opt);
	ssRare_DefaultOptions(&opt.estimator);
	opt.estimator.method = m;
	opt.estimator.perLevel = n;
	opt.estimator.seed = 17;
	opt.outDir = dir;
	opt.render = 0;
	ssRareScenarioResult res;
	ssDiag d;
	ssDiag_Init(&d);
	double c0 = cpuSeconds(), w0 = wallSeconds();
	int rc = ssRare_RunScenario(s, &opt, &res, &d);
	Row r = {ssRare_MethodName(m), res.estimate.runs, res.estimate.probability, res.estimate.cov,
	         cpuSeconds() - c0, wallSeconds() - w0};
	ssDiag_Print(&d, stderr);
	ssDiag_Free(&d);
	if (rc != 0) fprintf(stderr, "bench_rare: %s failed (%d)\n", r.what, rc);
	if (m != SS_RARE_SUBSET && isfinite(res.estimate.beta))
		printf("  FORM beta %.4f, P_FORM %.3g (%ld runs)\n", res.estimate.beta, res.estimate.pForm,
		       res.estimate.formRuns);
	if (m == SS_RARE_SUBSET) printf("  subset simulation: %d levels\n", res.estimate.levelCount);
	ssRare_FreeScenarioResult(&res);
	return r;
}

static void printRow(const Row *r)
{
	double lo = NAN, hi = NAN;
	if (r->p > 0.0 && isfinite(r->cov)) {
		double sg = sqrt(log(1.0 + r->cov * r->cov));
		lo = r->p * exp(-1.96 * sg);
		hi = r->p * exp(1.96 * sg);
	}
	double plain = r->p > 0.0 && r->cov > 0.0 ? (1.0 - r->p) / (r->p * r->cov * r->cov) : NAN;
	printf("  %-8s %7ld runs  P %.3g  CoV %.3f  95%% [%.3g, %.3g]  CPU %.1f s (%.1f ms/run)  wall %.1f s  "
	       "plain MC for this CoV: %.3g runs\n",
	       r->what, r->runs, r->p, r->cov, lo, hi, r->cpu, 1e3 * r->cpu / (double)(r->runs > 0 ? r->runs : 1),
	       r->wall, plain);
}

int main(int argc, char **argv)
{
	setvbuf(stdout, NULL, _IOLBF, 0);
	long n = argc > 1 ? atol(argv[1]) : 1000;
	long plainRuns = argc > 2 ? atol(argv[2]) : 100000;
	const char *path = SS_SOURCE_DIR "/examples/rare_recontact.yaml";
	size_t size = 0;
	char *text = ssReadFile(path, &size);
	if (!text) {
		fprintf(stderr, "bench_rare: cannot read %s\n", path);
		return 1;
	}
	char *t1 = replace(text, "velocity: [{nominal: 0.25 m/s, tol: 0.05 m/s}, 0, 0]",
	                   "velocity: [{nominal: 0.25 m/s, tol: 0.035 m/s}, 0, 0]");
	char *tight = t1 ? replace(t1, "f0: {nominal: 1500 N, tol: 15 %}", "f0: {nominal: 1500 N, tol: 10 %}") : NULL;
	free(t1);
	if (!tight) {
		fprintf(stderr, "bench_rare: %s no longer has the tolerances this benchmark tightens\n", path);
		return 1;
	}
	const char *tmp = sst_mkdtemp("rare_");
	char dir[512];
	ssRegistry *reg = ssCreateRegistry(1);

	printf("1. P about 1e-5 (rare_recontact with v0 +- 0.035 m/s, f0 +- 10 %%), N = %ld\n", n);
	ssScenario *s = loadText(tight, path, reg);
	if (!s) return 1;
	Row rows[3];
	snprintf(dir, sizeof dir, "%s/tight_form", tmp);
	rows[0] = analyse(s, SS_RARE_FORM, n, dir);
	rows[0].cov = NAN;
	snprintf(dir, sizeof dir, "%s/tight_subset", tmp);
	rows[1] = analyse(s, SS_RARE_SUBSET, n, dir);
	snprintf(dir, sizeof dir, "%s/tight_is", tmp);
	rows[2] = analyse(s, SS_RARE_IS, n, dir);
	for (int i = 0; i < 3; ++i) printRow(&rows[i]);
	double perRun = rows[1].cpu / (double)rows[1].runs;
	if (rows[1].p > 0.0) {
		double need = (1.0 - rows[1].p) / (rows[1].p * 0.09);
		printf("  plain Monte Carlo to CoV 0.3 at P = %.3g: %.3g runs, %.3g CPU hours at %.1f ms/run "
		       "(subset simulation took %ld runs, %.0f CPU s)\n",
		       rows[1].p, need, need * perRun / 3600.0, 1e3 * perRun, rows[1].runs, rows[1].cpu);
	}
	ssScenario_Destroy(s);

	printf("2. P about 1.5e-3 (examples/rare_recontact.yaml), N = %ld, plain campaign %ld runs\n", n, plainRuns);
	s = loadText(text, path, reg);
	if (!s) return 1;
	snprintf(dir, sizeof dir, "%s/ex_subset", tmp);
	Row a = analyse(s, SS_RARE_SUBSET, n, dir);
	snprintf(dir, sizeof dir, "%s/ex_is", tmp);
	Row b = analyse(s, SS_RARE_IS, n, dir);
	printRow(&a);
	printRow(&b);
	if (plainRuns > 0) {
		ssMcOptions opt;
		ssMc_DefaultOptions(&opt, s);
		opt.runs = plainRuns;
		opt.jobs = 2;
		snprintf(dir, sizeof dir, "%s/ex_plain", tmp);
		opt.outDir = dir;
		opt.overwrite = 1;
		opt.progress = 0;
		opt.report = NULL;
		ssMcResult res;
		ssDiag d;
		ssDiag_Init(&d);
		double c0 = cpuSeconds(), w0 = wallSeconds();
		int rc = ssMc_RunCampaign(s, &opt, &res, &d);
		double cpu = cpuSeconds() - c0, wall = wallSeconds() - w0;
		ssDiag_Print(&d, stderr);
		ssDiag_Free(&d);
		/* failures of the clearance requirement: runs.csv's req.clearance column reads "fail"
		 * (it was counted as "0" before, which no row has: the 1e5-run campaign showed 0
		 * failures where subset simulation and IS found 1.6e-3) */
		long fails = 0, csvRows = 0;
		char *runsPath = ssPathJoin(dir, "runs.csv");
		char *csv = runsPath ? ssReadFile(runsPath, &size) : NULL;
		if (rc == 0 && csv) {
			char *line = strchr(csv, '\n');
			const char *hdr = csv;
			int col = -1, k = 0;
			for (const char *p = hdr; p < line; ++k) {
				if (!strncmp(p, "req.clearance,", 14)) col = k;
				p = strchr(p, ',');
				if (!p) break;
				++p;
			}
			while (col >= 0 && line && line[1]) {
				const char *p = line + 1;
				for (int c = 0; c < col && p; ++c) {
					p = strchr(p, ',');
					if (p) ++p;
				}
				fails += p && !strncmp(p, "fail", 4) && (p[4] == ',' || p[4] == '\n' || !p[4]);
				++csvRows;
				line = strchr(line + 1, '\n');
			}
		}
		free(csv);
		free(runsPath);
		double lo, hi;
		ssMc_ClopperPearson(fails, csvRows, 0.95, &lo, &hi);
		printf("  plain    %7ld runs  P %.3g  (%ld failures)  95%% CP [%.3g, %.3g]  CPU %.1f s (%.1f ms/run)  wall %.1f s\n",
		       csvRows, csvRows ? (double)fails / csvRows : NAN, fails, lo, hi, cpu, 1e3 * cpu / (double)(csvRows ? csvRows : 1), wall);
		/* agreement: the difference over its standard error (each estimate's sd: P CoV; the
		 * campaign's: sqrt(P (1 - P) / N)); |z| < 2 is agreement at about 95 % */
		double pp = csvRows ? (double)fails / csvRows : NAN;
		double sp = csvRows ? sqrt(pp * (1.0 - pp) / (double)csvRows) : NAN;
		const Row *est[2] = {&a, &b};
		for (int k = 0; k < 2; ++k) {
			double se = est[k]->p * est[k]->cov;
			double z = (est[k]->p - pp) / sqrt(se * se + sp * sp);
			printf("  %s against the plain campaign: %.3g vs %.3g, z = %+.2f (%s)\n", est[k]->what, est[k]->p, pp, z,
			       fabs(z) < 2.0 ? "agree within 2 standard errors" : "DISAGREE");
		}
	}
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	free(text);
	free(tight);
	return sst_finish(0);
}
