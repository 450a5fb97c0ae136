/*
 * What the per-run benchmarks share (header only: every bench/<name>.c is its own program):
 * the process CPU clock, and the CPU time per run of a series of dispersed runs with their
 * clearance work summed (bench_mc and bench_run_split had a copy each).
 */
#ifndef SS_BENCHUTIL_H
#define SS_BENCHUTIL_H

#include <string.h>
#include <time.h>

#include "sim/sim.h"

static inline double ssBench_CpuNow(void)
{
	struct timespec t;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/** Makes dispersed run `index` of `runs` into out; it ends the benchmark when the run fails. */
typedef void (*ssBenchRun)(void *context, long index, long runs, ssRunOutcome *out);

/** CPU s per run over runs 0 .. runs-1 of run, the least of `reps` repetitions; work (may be
 *  NULL): the clearance work summed over that repetition's runs. */
static inline double ssBench_PerRun(int reps, long runs, ssBenchRun run, void *context, ssClearanceWork *work)
{
	double best = 1e30;
	for (int rep = 0; rep < reps; ++rep) {
		ssClearanceWork w;
		memset(&w, 0, sizeof w);
		double t0 = ssBench_CpuNow();
		for (long i = 0; i < runs; ++i) {
			ssRunOutcome out;
			run(context, i, runs, &out);
			w.queries += out.work.queries;
			w.sampleQueries += out.work.sampleQueries;
			w.steps += out.work.steps;
			w.skippedSteps += out.work.skippedSteps;
			w.querySeconds += out.work.querySeconds;
		}
		double t = (ssBench_CpuNow() - t0) / (double)runs;
		if (t < best) {
			best = t;
			if (work) *work = w;
		}
	}
	return best;
}

#endif
