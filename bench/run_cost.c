/*
 * Benchmark: cost of one run of a scenario (default examples/paper_spring.yaml) with each
 * integrator: wall time per run, derivative evaluations, time per evaluation; with and
 * without recording history.csv (to /dev/null). The scenario is parsed once, as in a
 * campaign. Prints figures; not a test (shared machines are noisy: compare ratios).
 *
 *   bench_run_cost [SCENARIO] [RUNS]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "output/runfolder.h"
#include "scenario/scenario.h"
#include "sim/sim.h"
#include "util/fsutil.h"

static double now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Writes a copy of the scenario beside it with its one-line `integrator:` entry replaced. */
static char *withIntegrator(const char *path, const char *integratorLine)
{
	size_t n;
	char *text = ssReadFile(path, &n);
	if (!text) return NULL;
	char *out = malloc(n + strlen(integratorLine) + 64);
	char *o = out;
	int replaced = 0;
	for (char *line = text; *line;) {
		char *nl = strchr(line, '\n');
		size_t len = nl ? (size_t)(nl - line + 1) : strlen(line);
		if (!strncmp(line, "integrator:", 11)) {
			o += sprintf(o, "%s\n", integratorLine);
			replaced = 1;
		} else {
			memcpy(o, line, len);
			o += len;
		}
		line += len;
	}
	if (!replaced) o += sprintf(o, "\n%s\n", integratorLine);
	*o = 0;
	char *copy = malloc(strlen(path) + 32);
	sprintf(copy, "%s.bench.yaml", path);
	FILE *fp = fopen(copy, "w");
	fputs(out, fp);
	fclose(fp);
	free(text);
	free(out);
	return copy;
}

static void bench(const char *path, const char *integratorLine, int runs, int record)
{
	char *copy = withIntegrator(path, integratorLine);
	ssDiag d;
	ssDiag_Init(&d);
	ssRegistry *reg = ssCreateRegistry(1);
	double t0 = now();
	ssScenario *s = ssLoadScenario(copy, reg, &d);
	double tParse = now() - t0;
	unlink(copy);
	free(copy);
	if (!s) {
		ssDiag_Print(&d, stderr);
		exit(1);
	}
	FILE *devnull = fopen("/dev/null", "w");
	ssCsvRecorder csv;
	ssRecorder rec = ssCsvRecorder_Make(&csv, devnull, 12);
	ssRunOptions opt = ssDefaultRunOptions();
	opt.quiet = 1;
	opt.recordChannels = record;
	ssRunOutcome out;
	double best = 1e30, total = 0;
	for (int i = 0; i < runs; ++i) {
		double a = now();
		if (ssSimulate(s, &opt, record ? &rec : NULL, &out, &d) != 0 || out.status != SS_RUN_OK) {
			ssDiag_Print(&d, stderr);
			fprintf(stderr, "run failed: %s\n", out.message);
			exit(1);
		}
		double e = now() - a;
		total += e;
		if (e < best) best = e;
	}
	printf("%-42s record=%d  parse %7.3f ms  run best %7.3f ms mean %7.3f ms  steps %5ld rejected %3ld evaluations %6ld"
	       "  %.3f us/evaluation\n",
	       integratorLine, record, tParse * 1e3, best * 1e3, total / runs * 1e3, out.stats.steps, out.stats.rejected,
	       out.stats.evaluations, best / (double)out.stats.evaluations * 1e6);
	fclose(devnull);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssDiag_Free(&d);
}

int main(int argc, char **argv)
{
	const char *path = argc > 1 ? argv[1] : SS_SOURCE_DIR "/examples/paper_spring.yaml";
	int runs = argc > 2 ? atoi(argv[2]) : 200;
	printf("scenario %s, %d runs each\n", path, runs);
	const char *integrators[] = {"integrator: {plugin: dopri5, rtol: 1e-8, atol: 1e-10}",
	                             "integrator: {plugin: dopri5, rtol: 1e-6, atol: 1e-8}",
	                             "integrator: {plugin: rk4, step: 1 ms}"};
	for (int i = 0; i < 3; ++i) {
		bench(path, integrators[i], runs, 0);
		bench(path, integrators[i], runs, 1);
	}
	return 0;
}
