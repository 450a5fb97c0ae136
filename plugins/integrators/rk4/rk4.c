/*
 * rk4: the classical fixed-step fourth-order Runge-Kutta method.
 *
 * One step of size h = min(step, tLimit - t) (the last one of an interval lands exactly on
 * tLimit). Dense output is the cubic Hermite interpolant through (y, f) at both ends of the
 * last step; f at the end of a step is evaluated once and reused as the first stage of the
 * next one, so a step costs 4 evaluations (3 stages + the end derivative) and start() one.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <stdio.h>

#include "stagesep/plugin_aux.h"

enum { P_STEP = 0, P_COUNT };

/* (1e-9, 10] s: the lower bound is exclusive, so the smallest accepted value is the next
 * double above 1e-9 (create() checks it as well). */
static const ssParamDef kParams[P_COUNT] = {
	{
		.name = "step", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 1e-3, .minValue = 1e-9, .maxValue = 10.0,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "Step size, s (the last step of an interval is shortened to land on its end).",
	},
};

typedef struct Rk4 {
	int n;
	ssAuxStepGrid grid; /* the step size and the run of full steps (plugin_aux.h) */
	int started;
	/* last accepted step [t0, t1] for the dense output, and the current end (t1, y1, f1) */
	double t0, t1;
	double *y0, *f0, *y1, *f1;
	double *k2, *k3, *k4, *tmp, *ynew, *fnew;
	ssIntegratorStats stats;
} Rk4;

static void rk4_destroy(void *instance)
{
	Rk4 *s = instance;
	if (!s)
		return;
	free(s->y0);
	free(s);
}

static void *rk4_create(const ssInstanceConfig *cfg, const ssHost *host, int size, char *err,
                       size_t errSize)
{
	(void)host;
	if (size <= 0) {
		snprintf(err, errSize, "rk4: state size %d is not positive", size);
		return NULL;
	}
	/* a configuration of another table is refused, never replaced by the defaults */
	if (ssAux_CheckConfig(cfg, P_COUNT, err, errSize)) return NULL;
	double step = kParams[P_STEP].defaultValue;
	if (cfg->real && cfg->real[P_STEP])
		step = cfg->real[P_STEP][0];
	if (!(step > 1e-9 && step <= 10.0)) {
		snprintf(err, errSize, "rk4: step %g s is outside (1e-9, 10] s", step);
		return NULL;
	}
	Rk4 *s = calloc(1, sizeof *s);
	if (!s) {
		snprintf(err, errSize, "rk4: out of memory");
		return NULL;
	}
	s->n = size;
	s->grid.step = step;
	/* one block for the ten vectors */
	double *block = calloc((size_t)size * 10u, sizeof(double));
	if (!block) {
		free(s);
		snprintf(err, errSize, "rk4: out of memory for %d states", size);
		return NULL;
	}
	size_t n = (size_t)size;
	s->y0 = block;
	s->f0 = block + n;
	s->y1 = block + 2 * n;
	s->f1 = block + 3 * n;
	s->k2 = block + 4 * n;
	s->k3 = block + 5 * n;
	s->k4 = block + 6 * n;
	s->tmp = block + 7 * n;
	s->ynew = block + 8 * n;
	s->fnew = block + 9 * n;
	return s;
}

static int rk4_start(void *instance, const ssOdeSystem *sys, double t, const double *y)
{
	Rk4 *s = instance;
	if (!sys || sys->size != s->n || !isfinite(t) || !ssAux_AllFinite(y, s->n))
		return -1;
	s->stats.evaluations++;
	if (sys->derivative(sys->context, t, y, s->f1) != 0 || !ssAux_AllFinite(s->f1, s->n))
		return -1;
	memcpy(s->y1, y, sizeof(double) * (size_t)s->n);
	memcpy(s->y0, y, sizeof(double) * (size_t)s->n);
	memcpy(s->f0, s->f1, sizeof(double) * (size_t)s->n);
	s->t0 = s->t1 = t;
	ssAuxGrid_Restart(&s->grid, t);
	s->started = 1;
	return 0;
}

static int rk4_step(void *instance, const ssOdeSystem *sys, double tLimit, double *t, double *y)
{
	Rk4 *s = instance;
	const int n = s->n;
	const size_t bytes = sizeof(double) * (size_t)n;
	if (!s->started || !sys || sys->size != n || !(tLimit >= *t))
		return -1;
	if (tLimit == *t)
		return 0; /* nothing to do */
	/* The host may hand a state other than the end of our last step (it should restart
	 * instead); then the stored end derivative does not belong to it. */
	if (*t != s->t1 || memcmp(y, s->y1, bytes) != 0) {
		if (!ssAux_AllFinite(y, n))
			return -1;
		s->stats.evaluations++;
		if (sys->derivative(sys->context, *t, y, s->f1) != 0 || !ssAux_AllFinite(s->f1, n))
			return -1;
		memcpy(s->y1, y, bytes);
		s->t1 = *t;
		ssAuxGrid_Restart(&s->grid, *t);
	}
	const double ta = s->t1;
	int onGrid;
	const double tb = ssAuxGrid_Next(&s->grid, tLimit, &onGrid);
	const double h = tb - ta;
	const double *y1 = s->y1, *k1 = s->f1;
	double *tmp = s->tmp;
	for (int i = 0; i < n; ++i)
		tmp[i] = y1[i] + 0.5 * h * k1[i];
	s->stats.evaluations++;
	if (sys->derivative(sys->context, ta + 0.5 * h, tmp, s->k2) != 0)
		return -1;
	for (int i = 0; i < n; ++i)
		tmp[i] = y1[i] + 0.5 * h * s->k2[i];
	s->stats.evaluations++;
	if (sys->derivative(sys->context, ta + 0.5 * h, tmp, s->k3) != 0)
		return -1;
	for (int i = 0; i < n; ++i)
		tmp[i] = y1[i] + h * s->k3[i];
	s->stats.evaluations++;
	if (sys->derivative(sys->context, tb, tmp, s->k4) != 0)
		return -1;
	for (int i = 0; i < n; ++i)
		s->ynew[i] = y1[i] + h / 6.0 * (k1[i] + 2.0 * (s->k2[i] + s->k3[i]) + s->k4[i]);
	if (!ssAux_AllFinite(s->ynew, n))
		return -1;
	s->stats.evaluations++;
	if (sys->derivative(sys->context, tb, s->ynew, s->fnew) != 0 || !ssAux_AllFinite(s->fnew, n))
		return -1;
	/* accept: the old end becomes the start of the dense-output interval */
	memcpy(s->y0, s->y1, bytes);
	memcpy(s->f0, s->f1, bytes);
	memcpy(s->y1, s->ynew, bytes);
	memcpy(s->f1, s->fnew, bytes);
	s->t0 = ta;
	s->t1 = tb;
	ssAuxGrid_Accept(&s->grid, tb, onGrid);
	s->stats.steps++;
	*t = tb;
	memcpy(y, s->y1, bytes);
	return 0;
}

static void rk4_interpolate(void *instance, double tq, double *yq)
{
	const Rk4 *s = instance;
	const double h = s->t1 - s->t0;
	if (!(h > 0.0)) {
		memcpy(yq, s->y1, sizeof(double) * (size_t)s->n);
		return;
	}
	/* cubic Hermite basis in theta = (tq - t0) / h */
	const double th = (tq - s->t0) / h;
	const double th2 = th * th, th3 = th2 * th;
	const double h00 = 2.0 * th3 - 3.0 * th2 + 1.0;
	const double h10 = th3 - 2.0 * th2 + th;
	const double h01 = -2.0 * th3 + 3.0 * th2;
	const double h11 = th3 - th2;
	for (int i = 0; i < s->n; ++i)
		yq[i] = h00 * s->y0[i] + h * h10 * s->f0[i] + h01 * s->y1[i] + h * h11 * s->f1[i];
}

static void rk4_stats(void *instance, ssIntegratorStats *out)
{
	const Rk4 *s = instance;
	*out = s->stats;
}

static const ssIntegratorVTable kVTable = {
	.structSize = sizeof(ssIntegratorVTable),
	.create = rk4_create,
	.destroy = rk4_destroy,
	.start = rk4_start,
	.step = rk4_step,
	.interpolate = rk4_interpolate,
	.stats = rk4_stats,
};

static const ssPluginDescriptor kDescriptor = {
	SS_DESCRIPTOR_INIT,
	.kind = SS_PLUGIN_INTEGRATOR,
	.name = "rk4",
	.version = "1.0.0",
	.summary = "Classical fixed-step 4th-order Runge-Kutta with cubic Hermite dense output",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 1,
	.model = NULL,
	.integrator = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
