/*
 * stagesep plugins --check NAME for an integrator plugin: the promises of ssIntegratorVTable
 * (plugin.h), at the plugin's default parameters, on problems whose solution is known.
 *
 *   limits     step never passes tLimit, lands on it exactly, and time only moves forwards;
 *              an interval of 1e-12 s is landed on too
 *   accuracy   the harmonic oscillator y'' = -(2 pi)^2 y (period 1 s) over [0, 1] s in the
 *              pieces a run restarts it in (breakpoints at 0.3 and 0.7 s): the end state
 *              within 1e-5 of the amplitude of the exact one, y(1) = y(0)
 *   dense      interpolate reproduces each accepted step's ends (to 1e-12 of the amplitude)
 *              and lies within 1e-5 of the exact solution at the step's midpoint
 *   state      a second instance given the same calls gives the same states bit for bit (the
 *              plugin keeps its mutable state in the instance, not in globals)
 *   failure    a derivative that fails (returns nonzero) past t = 0.5 s makes a step fail
 *              rather than the integration go on to t = 1 s
 *   stats      accepted steps counted as taken, evaluations at least one per step
 *
 * 1e-5 of the amplitude over one period is loose for any integrator a separation run should
 * use (rk4 at its 1 ms default errs by about 1e-9, dopri5 at rtol 1e-8 by about 1e-8) and
 * tight for a first-order method at the same step (Euler at 1 ms: 0.2).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/commands.h"
#include "plugin/registry.h"

int ssCmd_PluginsCheckIntegrator(const ssLoadedPlugin *p);

#define TWO_PI 6.28318530717958647692
enum { MAX_STEPS = 2000000 };

/* y = (x, v): x' = v, v' = -w^2 x, w = 2 pi; failAfter: the derivative fails past that time */
typedef struct Oscillator {
	double failAfter;
	long calls;
} Oscillator;

static int oscillator(void *context, double t, const double *y, double *dydt)
{
	Oscillator *o = context;
	o->calls++;
	if (t > o->failAfter) return 1;
	dydt[0] = y[1];
	dydt[1] = -TWO_PI * TWO_PI * y[0];
	return 0;
}

static void exact(double t, double y[2])
{
	y[0] = cos(TWO_PI * t);
	y[1] = -TWO_PI * sin(TWO_PI * t);
}

/* the error of a state relative to the amplitude (x and v / w) */
static double stateError(const double y[2], const double want[2])
{
	return fmax(fabs(y[0] - want[0]), fabs(y[1] - want[1]) / TWO_PI);
}

static int report(int ok, const char *what)
{
	printf("  %-6s %s\n", ok ? "ok" : "FAILED", what);
	return ok ? 0 : 1;
}

/* What one integration over the pieces of [0, 1] s saw. */
typedef struct Trace {
	int failedStep;      /* step returned nonzero (at tFail) */
	double tFail;
	int overstep;        /* t passed tLimit or went backwards */
	double tBad, tLimitBad;
	int missed;          /* the limit was not reached in MAX_STEPS */
	long steps;          /* accepted steps (calls that moved t) */
	double y[2];         /* final state */
	double worstEnds;    /* interpolate at a step's ends vs the step's states */
	double worstMid;     /* interpolate at a step's midpoint vs the exact solution */
	double *history;     /* the states after every step, when kept (restart check) */
	long historyCap;
} Trace;

static int integrate(const ssIntegratorVTable *v, void *inst, Oscillator *osc, const double *limits, int nLimits,
                     int dense, Trace *tr)
{
	ssOdeSystem sys = {.size = 2, .context = osc, .derivative = oscillator};
	double t = 0, y[2];
	exact(0, y);
	for (int piece = 0; piece < nLimits; ++piece) {
		if (v->start(inst, &sys, t, y) != 0) {
			tr->failedStep = 1;
			tr->tFail = t;
			return -1;
		}
		double tLimit = limits[piece];
		long n = 0;
		while (t < tLimit) {
			double tPrev = t, yPrev[2] = {y[0], y[1]};
			if (v->step(inst, &sys, tLimit, &t, y) != 0) {
				tr->failedStep = 1;
				tr->tFail = tPrev;
				return -1;
			}
			if (t > tLimit || t < tPrev || !isfinite(t)) {
				tr->overstep = 1;
				tr->tBad = t;
				tr->tLimitBad = tLimit;
				return -1;
			}
			if (t == tPrev) {
				/* no progress: counted against the step budget like any other call */
				if (++n > MAX_STEPS) break;
				continue;
			}
			if (tr->history && tr->steps < tr->historyCap) {
				tr->history[2 * tr->steps] = y[0];
				tr->history[2 * tr->steps + 1] = y[1];
			}
			tr->steps++;
			if (dense) {
				double q[2], want[2];
				v->interpolate(inst, tPrev, q);
				tr->worstEnds = fmax(tr->worstEnds, stateError(q, yPrev));
				v->interpolate(inst, t, q);
				tr->worstEnds = fmax(tr->worstEnds, stateError(q, y));
				double tm = 0.5 * (tPrev + t);
				v->interpolate(inst, tm, q);
				exact(tm, want);
				tr->worstMid = fmax(tr->worstMid, stateError(q, want));
			}
			if (++n > MAX_STEPS) break;
		}
		if (t != tLimit) {
			tr->missed = 1;
			tr->tBad = t;
			tr->tLimitBad = tLimit;
			return -1;
		}
	}
	tr->y[0] = y[0];
	tr->y[1] = y[1];
	return 0;
}

int ssCmd_PluginsCheckIntegrator(const ssLoadedPlugin *p)
{
	const ssPluginDescriptor *d = p->desc;
	const ssIntegratorVTable *v = d->integrator;
	printf("stagesep plugins --check %s (%s)\n", d->name, p->file);
	/* the configuration a scenario gives when it names the integrator and nothing else */
	int n = d->paramCount > 0 ? d->paramCount : 1;
	double *values = calloc((size_t)n, sizeof *values);
	const double **real = calloc((size_t)n, sizeof *real);
	const char **text = calloc((size_t)n, sizeof *text);
	ssTable *tables = calloc((size_t)n, sizeof *tables);
	uint8_t *given = calloc((size_t)n, 1);
	if (!values || !real || !text || !tables || !given) {
		free(values), free(real), free(text), free(tables), free(given);
		fprintf(stderr, "stagesep plugins --check: out of memory\n");
		return SS_EXIT_INTERNAL;
	}
	for (int i = 0; i < d->paramCount; ++i) {
		values[i] = d->params[i].defaultValue;
		real[i] = &values[i];
		text[i] = d->params[i].defaultText;
	}
	const char *bodyNames[1] = {"body"};
	ssInstanceConfig cfg = {.structSize = sizeof cfg,
	                        .instanceName = d->name,
	                        .copies = 1,
	                        .paramCount = d->paramCount,
	                        .real = real,
	                        .text = text,
	                        .tables = tables,
	                        .given = given,
	                        .bodyCount = 1,
	                        .bodyNames = bodyNames};
	ssHost host = {.structSize = sizeof host};
	char err[512] = "", line[1024];
	int failed = 0, checks = 0;
	void *inst = v->create(&cfg, &host, 2, err, sizeof err);
	if (!inst) {
		printf("  FAILED could not create an instance at the default parameters: %s\n", err[0] ? err : "(no reason given)");
		free(values), free(real), free(text), free(tables), free(given);
		return SS_EXIT_REQUIREMENT;
	}
	printf("  instance: 2 states (an oscillator of period 1 s), default parameters\n");

	const double limits[3] = {0.3, 0.7, 1.0};
	Oscillator osc = {.failAfter = HUGE_VAL};
	Trace a;
	memset(&a, 0, sizeof a);
	a.historyCap = 100000;
	a.history = calloc((size_t)a.historyCap * 2, sizeof *a.history);
	int rc = integrate(v, inst, &osc, limits, 3, 1, &a);
	long evaluationsSeen = osc.calls;

	/* limits */
	if (a.overstep)
		snprintf(line, sizeof line, "limits: step went to t = %.17g s with tLimit = %.17g s: it must never pass tLimit nor go back",
		         a.tBad, a.tLimitBad);
	else if (a.missed)
		snprintf(line, sizeof line, "limits: step did not land on tLimit = %.17g s (stopped at %.17g s after %d steps)",
		         a.tLimitBad, a.tBad, MAX_STEPS);
	else if (a.failedStep)
		snprintf(line, sizeof line, "limits: step failed at t = %.9g s on a smooth problem", a.tFail);
	else
		snprintf(line, sizeof line, "limits: %ld steps over [0, 1] s in three pieces, each landed exactly on its end", a.steps);
	failed += report(rc == 0, line), ++checks;
	if (rc == 0) {
		/* a sliver of an interval, as between two breakpoints 1e-12 s apart */
		ssOdeSystem sys = {.size = 2, .context = &osc, .derivative = oscillator};
		double t = 0.25, y[2], tLimit = 0.25 + 1e-12;
		exact(t, y);
		int ok = v->start(inst, &sys, t, y) == 0;
		for (int k = 0; ok && k < 1000 && t < tLimit; ++k) ok = v->step(inst, &sys, tLimit, &t, y) == 0 && t <= tLimit;
		ok = ok && t == tLimit && isfinite(y[0]) && isfinite(y[1]);
		snprintf(line, sizeof line,
		         ok ? "limits: an interval of 1e-12 s landed on exactly"
		            : "limits: an interval of 1e-12 s was not landed on exactly (ended at t = %.17g s)",
		         t);
		failed += report(ok, line), ++checks;

		/* accuracy */
		double want[2];
		exact(1.0, want);
		double e = stateError(a.y, want);
		snprintf(line, sizeof line,
		         "accuracy: after one period the state is off by %.2g of the amplitude (limit 1e-5)%s", e,
		         e <= 1e-5 ? "" : ": too inaccurate at the default parameters (a low order or a wrong formula)");
		failed += report(e <= 1e-5, line), ++checks;

		/* dense output */
		int denseOk = a.worstEnds <= 1e-12 && a.worstMid <= 1e-5;
		snprintf(line, sizeof line,
		         "dense output: at the ends of each step off by %.2g (limit 1e-12), at the midpoints by %.2g of the "
		         "amplitude from the exact solution (limit 1e-5)",
		         a.worstEnds, a.worstMid);
		failed += report(denseOk, line), ++checks;

		/* state: a second instance, the same calls, the same states bit for bit */
		Trace b;
		memset(&b, 0, sizeof b);
		b.historyCap = a.historyCap;
		b.history = calloc((size_t)b.historyCap * 2, sizeof *b.history);
		Oscillator osc2 = {.failAfter = HUGE_VAL};
		void *second = v->create(&cfg, &host, 2, err, sizeof err);
		int same = second && b.history && a.history && integrate(v, second, &osc2, limits, 3, 1, &b) == 0 &&
		           b.steps == a.steps &&
		           !memcmp(a.history, b.history,
		                   (size_t)(a.steps < a.historyCap ? a.steps : a.historyCap) * 2 * sizeof *a.history);
		if (second) v->destroy(second);
		snprintf(line, sizeof line,
		         same ? "state: a second instance given the same calls gave the same %ld states bit for bit"
		              : "state: a second instance given the same calls gave other states (of %ld steps): the plugin "
		                "keeps state outside its instance",
		         a.steps);
		failed += report(same, line), ++checks;
		free(b.history);

		/* stats */
		ssIntegratorStats st;
		memset(&st, 0, sizeof st);
		v->stats(inst, &st);
		/* the counts since create: the first run and the sliver */
		int statsOk = st.steps >= a.steps && st.evaluations >= st.steps && st.rejected >= 0 &&
		              st.evaluations <= osc.calls;
		snprintf(line, sizeof line,
		         "stats: %ld accepted, %ld rejected, %ld evaluations (the oscillator counted %ld calls, %ld in the first "
		         "run of %ld steps)%s",
		         st.steps, st.rejected, st.evaluations, osc.calls, evaluationsSeen, a.steps,
		         statsOk ? "" : ": the counts do not match the steps taken and calls made");
		failed += report(statsOk, line), ++checks;
	}
	free(a.history);
	v->destroy(inst);

	/* failure: a fresh instance, a derivative that fails past 0.5 s */
	err[0] = 0;
	inst = v->create(&cfg, &host, 2, err, sizeof err);
	if (inst) {
		Oscillator bad = {.failAfter = 0.5};
		Trace f;
		memset(&f, 0, sizeof f);
		const double whole[1] = {1.0};
		int frc = integrate(v, inst, &bad, whole, 1, 0, &f);
		/* the step that fails may start a little past 0.5 s (one whose evaluations all lay
		 * before it succeeded); what must not happen is going on as if nothing failed */
		int ok = frc != 0 && f.failedStep;
		if (ok)
			snprintf(line, sizeof line,
			         "failure: a derivative failing past t = 0.5 s made step fail (the step from t = %.6g s)", f.tFail);
		else if (frc == 0)
			snprintf(line, sizeof line,
			         "failure: a derivative failing past t = 0.5 s was not reported by step: it went on to t = 1 s");
		else
			snprintf(line, sizeof line,
			         "failure: a derivative failing past t = 0.5 s was reported late or wrongly (%s at t = %.6g s)",
			         f.overstep ? "a step past tLimit" : f.missed ? "tLimit missed" : "a failed step", f.overstep || f.missed ? f.tBad : f.tFail);
		failed += report(ok, line), ++checks;
		v->destroy(inst);
	}
	printf("result: %s (%d of %d checks failed)\n", failed ? "FAILED" : "ok", failed, checks);
	free(values), free(real), free(text), free(tables), free(given);
	return failed ? SS_EXIT_REQUIREMENT : SS_EXIT_OK;
}
