/*
 * Integrators with one deliberate fault each, for `stagesep plugins --check` (tests/abi/check.c):
 * fixed-step classical RK4 (step 0.25 ms, the last step of an interval shortened to land on
 * it) with linear dense output between the step's ends, except
 *   CASE_GOOD        nothing wrong (the linear dense output errs by h^2 w^2 / 8 = 3e-7 of the
 *                    amplitude at the check's w = 2 pi rad/s, well inside its 1e-5)
 *   CASE_OVERSTEP    every step is a full one, past tLimit at the end of an interval
 *   CASE_EULER       forward Euler instead of RK4 (first order: some 1e-2 off after one period)
 *   CASE_DENSE       interpolate gives the step's end state wherever it is asked
 *   CASE_IGNOREFAIL  a failing derivative evaluation is ignored (its output used as it is)
 *   CASE_GLOBAL      the step size lives in a global that every instance shrinks on create
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stagesep/plugin_aux.h"

enum { N_MAX = 8 };

typedef struct Integ {
	int n;
	double h;
	double t0, t1, y0[N_MAX], y1[N_MAX];
	ssIntegratorStats stats;
} Integ;

#if defined(CASE_GLOBAL)
static double gStep = 2.5e-4;
#endif

static void *integ_create(const ssInstanceConfig *cfg, const ssHost *host, int size, char *err, size_t errSize)
{
	(void)host;
	if (ssAux_CheckConfig(cfg, 0, err, errSize)) return NULL;
	if (size < 1 || size > N_MAX) return ssAux_Refuse(err, errSize, "size %d outside 1..%d", size, N_MAX);
	Integ *s = calloc(1, sizeof *s);
	if (!s) return ssAux_Refuse(err, errSize, "out of memory");
	s->n = size;
#if defined(CASE_GLOBAL)
	s->h = gStep;
	gStep *= 0.5;
#else
	s->h = 2.5e-4;
#endif
	return s;
}

static void integ_destroy(void *instance) { free(instance); }

static int integ_start(void *instance, const ssOdeSystem *sys, double t, const double *y)
{
	Integ *s = instance;
	(void)sys;
	s->t0 = s->t1 = t;
	memcpy(s->y0, y, (size_t)s->n * sizeof *y);
	memcpy(s->y1, y, (size_t)s->n * sizeof *y);
	return 0;
}

static int deriv(Integ *s, const ssOdeSystem *sys, double t, const double *y, double *f)
{
	s->stats.evaluations++;
	int rc = sys->derivative(sys->context, t, y, f);
#if defined(CASE_IGNOREFAIL)
	if (rc != 0) memset(f, 0, (size_t)s->n * sizeof *f);
	return 0;
#else
	return rc;
#endif
}

static int integ_step(void *instance, const ssOdeSystem *sys, double tLimit, double *t, double *y)
{
	Integ *s = instance;
	int n = s->n;
	double h = s->h;
#if !defined(CASE_OVERSTEP)
	if (*t + h > tLimit) h = tLimit - *t;
#endif
	double k1[N_MAX], k2[N_MAX], k3[N_MAX], k4[N_MAX], tmp[N_MAX];
	if (deriv(s, sys, *t, y, k1)) return -1;
#if defined(CASE_EULER)
	for (int i = 0; i < n; ++i) tmp[i] = y[i] + h * k1[i];
	(void)k2, (void)k3, (void)k4;
#else
	for (int i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * h * k1[i];
	if (deriv(s, sys, *t + 0.5 * h, tmp, k2)) return -1;
	for (int i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * h * k2[i];
	if (deriv(s, sys, *t + 0.5 * h, tmp, k3)) return -1;
	for (int i = 0; i < n; ++i) tmp[i] = y[i] + h * k3[i];
	if (deriv(s, sys, *t + h, tmp, k4)) return -1;
	for (int i = 0; i < n; ++i) tmp[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
#endif
	s->t0 = *t;
	memcpy(s->y0, y, (size_t)n * sizeof *y);
	*t = h != s->h ? tLimit : *t + h; /* a shortened step lands on tLimit exactly */
	memcpy(y, tmp, (size_t)n * sizeof *y);
	s->t1 = *t;
	memcpy(s->y1, y, (size_t)n * sizeof *y);
	s->stats.steps++;
	return 0;
}

static void integ_interpolate(void *instance, double tq, double *yq)
{
	const Integ *s = instance;
	double h = s->t1 - s->t0, u = h > 0 ? (tq - s->t0) / h : 1.0;
#if defined(CASE_DENSE)
	u = 1.0;
#endif
	for (int i = 0; i < s->n; ++i) yq[i] = s->y0[i] + u * (s->y1[i] - s->y0[i]);
}

static void integ_stats(void *instance, ssIntegratorStats *out) { *out = ((const Integ *)instance)->stats; }

static const ssIntegratorVTable kVTable = {
	.structSize = sizeof(ssIntegratorVTable),
	.create = integ_create,
	.destroy = integ_destroy,
	.start = integ_start,
	.step = integ_step,
	.interpolate = integ_interpolate,
	.stats = integ_stats,
};

static const ssPluginDescriptor kDescriptor = {
	SS_DESCRIPTOR_INIT,
	.kind = SS_PLUGIN_INTEGRATOR,
	.name = PLUGIN_NAME,
	.version = "0.0.1",
	.summary = "fixed-step RK4 with one deliberate fault for plugins --check",
	.maxCopies = 1,
	.integrator = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
