/*
 * dopri5: the Dormand-Prince 5(4) explicit Runge-Kutta pair (E. Hairer, S. P. Norsett,
 * G. Wanner, Solving Ordinary Differential Equations I, 2nd ed., Springer 1993, II.4-5, and
 * Hairer's code DOPRI5).
 *
 * - 7 stages, FSAL (the last stage is f at the new point and the first stage of the next
 *   step): 6 evaluations per attempted step.
 * - Error control on the embedded 4th-order solution with Hairer's norm
 *   err = sqrt(1/n sum_i (e_i / (atol + rtol max(|y0_i|, |y1_i|)))^2), accepted when err <= 1.
 * - Step-size controller of DOPRI5: PI control (beta = 0.04), safety 0.9, new/old step ratio
 *   within [0.2, 10]; no increase right after a rejection.
 * - Initial step from Hairer's HINIT at every start() (start() also refreshes the FSAL stage:
 *   the forcing may jump at a breakpoint).
 * - Dense output: Hairer's 4th-order continuous extension (coefficients d1..d7, CONTD5).
 * - fixed_step > 0 turns the error control off (constant steps, for convergence studies).
 * - A step never goes past tLimit and the one that reaches it lands exactly on it.
 * - Failure (nonzero return): derivative failure, non-finite stage or error, step size
 *   below 1e-14 |t|.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stagesep/plugin_aux.h"

enum { P_RTOL = 0, P_ATOL, P_HMAX, P_FIXED, P_COUNT };

static const ssParamDef kParams[P_COUNT] = {
	{
		.name = "rtol", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 1e-8, .minValue = 1e-14, .maxValue = 1.0,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "Relative error tolerance per state component, dimensionless.",
	},
	{
		.name = "atol", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 1e-10, .minValue = 0.0, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "Absolute error tolerance per state component, in the unit of each state (SI: m, m/s, rad, ...).",
	},
	{
		.name = "h_max", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0.0, .minValue = 0.0, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "Largest step size, s; 0 means no limit other than the interval end.",
	},
	{
		.name = "fixed_step", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0.0, .minValue = 0.0, .maxValue = 10.0,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "Constant step size, s, with the error control off (convergence studies); 0 = adaptive. Otherwise in (1e-9, 10] s.",
	},
};

/* Butcher tableau (Hairer's DOPRI5) */
static const double c2 = 1.0 / 5.0, c3 = 3.0 / 10.0, c4 = 4.0 / 5.0, c5 = 8.0 / 9.0;
static const double a21 = 1.0 / 5.0;
static const double a31 = 3.0 / 40.0, a32 = 9.0 / 40.0;
static const double a41 = 44.0 / 45.0, a42 = -56.0 / 15.0, a43 = 32.0 / 9.0;
static const double a51 = 19372.0 / 6561.0, a52 = -25360.0 / 2187.0, a53 = 64448.0 / 6561.0,
                    a54 = -212.0 / 729.0;
static const double a61 = 9017.0 / 3168.0, a62 = -355.0 / 33.0, a63 = 46732.0 / 5247.0,
                    a64 = 49.0 / 176.0, a65 = -5103.0 / 18656.0;
static const double a71 = 35.0 / 384.0, a73 = 500.0 / 1113.0, a74 = 125.0 / 192.0,
                    a75 = -2187.0 / 6784.0, a76 = 11.0 / 84.0;
/* error coefficients: 5th-order minus embedded 4th-order weights */
static const double e1 = 71.0 / 57600.0, e3 = -71.0 / 16695.0, e4 = 71.0 / 1920.0,
                    e5 = -17253.0 / 339200.0, e6 = 22.0 / 525.0, e7 = -1.0 / 40.0;
/* dense output */
static const double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                    d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                    d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;

/* controller constants (DOPRI5 defaults) */
#define SAFE 0.9
#define FAC_MIN 0.2  /* smallest new/old step ratio */
#define FAC_MAX 10.0 /* largest new/old step ratio */
#define BETA 0.04    /* PI stabilisation */

typedef struct Dopri5 {
	int n;
	double rtol, atol, hMax, hFixed;
	int started;
	int lastRejected;
	double h;        /* proposed next step size (adaptive) */
	double facOld;   /* previous accepted error (PI controller) */
	ssAuxStepGrid grid; /* fixed_step's grid (plugin_aux.h), as in rk4 */
	double t0, t1;   /* last accepted step */
	double *y1, *k1; /* current end state and its derivative (FSAL) */
	double *k2, *k3, *k4, *k5, *k6, *k7, *ytmp, *ynew;
	double *r1, *r2, *r3, *r4, *r5; /* dense output coefficients of the last step */
	double *errRatio; /* errorNorm's per-component ratios */
	int denseValid;  /* r1..r5 are those of the last step (computed on the first interpolate) */
	double *block;   /* the one allocation behind all the vectors (they are swapped) */
	ssIntegratorStats stats;
} Dopri5;

static void dopri5_destroy(void *instance)
{
	Dopri5 *s = instance;
	if (!s)
		return;
	free(s->block);
	free(s);
}

static void *dopri5_create(const ssInstanceConfig *cfg, const ssHost *host, int size, char *err,
                      size_t errSize)
{
	(void)host;
	if (size <= 0) {
		snprintf(err, errSize, "dopri5: state size %d is not positive", size);
		return NULL;
	}
	/* a configuration of another table is refused, never replaced by the defaults */
	if (ssAux_CheckConfig(cfg, P_COUNT, err, errSize)) return NULL;
	double v[P_COUNT];
	for (int i = 0; i < P_COUNT; ++i) {
		v[i] = kParams[i].defaultValue;
		if (cfg->real && cfg->real[i])
			v[i] = cfg->real[i][0];
	}
	if (!(v[P_RTOL] >= 1e-14 && v[P_RTOL] <= 1.0)) {
		snprintf(err, errSize, "dopri5: rtol %g is outside [1e-14, 1]", v[P_RTOL]);
		return NULL;
	}
	if (!(v[P_ATOL] >= 0.0 && isfinite(v[P_ATOL]))) {
		snprintf(err, errSize, "dopri5: atol %g must be finite and >= 0", v[P_ATOL]);
		return NULL;
	}
	if (!(v[P_HMAX] >= 0.0)) {
		snprintf(err, errSize, "dopri5: h_max %g s must be >= 0", v[P_HMAX]);
		return NULL;
	}
	if (!(v[P_FIXED] == 0.0 || (v[P_FIXED] > 1e-9 && v[P_FIXED] <= 10.0))) {
		snprintf(err, errSize, "dopri5: fixed_step %g s must be 0 or in (1e-9, 10] s", v[P_FIXED]);
		return NULL;
	}
	Dopri5 *s = calloc(1, sizeof *s);
	if (!s) {
		snprintf(err, errSize, "dopri5: out of memory");
		return NULL;
	}
	s->n = size;
	s->rtol = v[P_RTOL];
	s->atol = v[P_ATOL];
	s->hMax = v[P_HMAX] > 0.0 ? v[P_HMAX] : HUGE_VAL;
	s->hFixed = v[P_FIXED];
	s->grid.step = v[P_FIXED];
	size_t n = (size_t)size;
	double *block = calloc(n * 16u, sizeof(double));
	if (!block) {
		free(s);
		snprintf(err, errSize, "dopri5: out of memory for %d states", size);
		return NULL;
	}
	double **vec[] = {&s->y1, &s->k1, &s->k2, &s->k3, &s->k4, &s->k5, &s->k6, &s->k7,
	                  &s->ytmp, &s->ynew, &s->r1, &s->r2, &s->r3, &s->r4, &s->r5, &s->errRatio};
	for (size_t i = 0; i < sizeof vec / sizeof vec[0]; ++i)
		*vec[i] = block + i * n;
	s->block = block;
	return s;
}

/* A non-finite derivative needs no scan here: it propagates into the next stages, the new
 * state (checked by trialStep) and the error norm (checked by the step), so the step fails. */
static int eval(Dopri5 *s, const ssOdeSystem *sys, double t, const double *y, double *f)
{
	s->stats.evaluations++;
	return sys->derivative(sys->context, t, y, f) != 0 ? -1 : 0;
}

static double scaleOf(const Dopri5 *s, double a, double b)
{
	/* fmax(|a|, |b|) written out (a NaN loses, as in fmax): a call to fmax, without
	 * -ffast-math, was a third of the error norm's time and kept its loop scalar */
	const double fa = fabs(a), fb = fabs(b);
	const double larger = (fa >= fb || fb != fb) ? fa : fb;
	double sk = s->atol + s->rtol * larger;
	return sk > 0.0 ? sk : DBL_MIN; /* atol = 0 and y = 0: any error is too large */
}

/* Hairer's HINIT (order 5), with the RMS norm. Costs one evaluation. */
static int initialStep(Dopri5 *s, const ssOdeSystem *sys, double t, double *hOut)
{
	const int n = s->n;
	double dnf = 0.0, dny = 0.0;
	for (int i = 0; i < n; ++i) {
		double sk = scaleOf(s, s->y1[i], 0.0);
		dnf += (s->k1[i] / sk) * (s->k1[i] / sk);
		dny += (s->y1[i] / sk) * (s->y1[i] / sk);
	}
	dnf /= n;
	dny /= n;
	double h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : sqrt(dny / dnf) * 0.01;
	h = fmin(h, s->hMax);
	/* explicit Euler step, then the second derivative estimate */
	for (int i = 0; i < n; ++i)
		s->ytmp[i] = s->y1[i] + h * s->k1[i];
	if (eval(s, sys, t + h, s->ytmp, s->k2) != 0)
		return -1;
	double der2 = 0.0;
	for (int i = 0; i < n; ++i) {
		double sk = scaleOf(s, s->y1[i], 0.0);
		double d = (s->k2[i] - s->k1[i]) / sk;
		der2 += d * d;
	}
	der2 = sqrt(der2 / n) / h;
	double der12 = fmax(fabs(der2), sqrt(dnf));
	double h1 = der12 <= 1e-15 ? fmax(1e-6, h * 1e-3) : pow(0.01 / der12, 1.0 / 5.0);
	h = fmin(fmin(100.0 * h, h1), s->hMax);
	if (!(h > 0.0) || !isfinite(h))
		return -1;
	*hOut = h;
	return 0;
}

static int dopri5_start(void *instance, const ssOdeSystem *sys, double t, const double *y)
{
	Dopri5 *s = instance;
	const size_t bytes = sizeof(double) * (size_t)s->n;
	if (!sys || sys->size != s->n || !isfinite(t) || !ssAux_AllFinite(y, s->n))
		return -1;
	memcpy(s->y1, y, bytes);
	if (eval(s, sys, t, s->y1, s->k1) != 0 || !ssAux_AllFinite(s->k1, s->n))
		return -1;
	s->t0 = s->t1 = t;
	/* dense output of an empty step: the constant y */
	memcpy(s->r1, y, bytes);
	memset(s->r2, 0, bytes);
	memset(s->r3, 0, bytes);
	memset(s->r4, 0, bytes);
	memset(s->r5, 0, bytes);
	s->denseValid = 1;
	ssAuxGrid_Restart(&s->grid, t);
	s->lastRejected = 0;
	s->facOld = 1e-4;
	if (s->hFixed > 0.0) {
		s->h = s->hFixed;
	} else if (!(s->started && s->h > 0.0) && initialStep(s, sys, t, &s->h) != 0) {
		return -1;
	}
	s->started = 1;
	return 0;
}

/* One trial step of size h from (s->t1, s->y1, s->k1): fills k2..k7, ynew; returns 0 or -1.
 * The vectors are distinct slices of one block: restrict lets the compiler vectorise the
 * stage sums without runtime overlap checks (the same operations per component). */
static int trialStep(Dopri5 *s, const ssOdeSystem *sys, double h, double tNew)
{
	const int n = s->n;
	const double t = s->t1;
	const double *restrict y = s->y1, *restrict k1 = s->k1;
	double *restrict k2 = s->k2, *restrict k3 = s->k3, *restrict k4 = s->k4, *restrict k5 = s->k5,
	                 *restrict k6 = s->k6, *restrict yt = s->ytmp, *restrict yn = s->ynew;
	for (int i = 0; i < n; ++i)
		yt[i] = y[i] + h * a21 * k1[i];
	if (eval(s, sys, t + c2 * h, yt, k2) != 0)
		return -1;
	for (int i = 0; i < n; ++i)
		yt[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
	if (eval(s, sys, t + c3 * h, yt, k3) != 0)
		return -1;
	for (int i = 0; i < n; ++i)
		yt[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
	if (eval(s, sys, t + c4 * h, yt, k4) != 0)
		return -1;
	for (int i = 0; i < n; ++i)
		yt[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
	if (eval(s, sys, t + c5 * h, yt, k5) != 0)
		return -1;
	for (int i = 0; i < n; ++i)
		yt[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
	/* c6 = c7 = 1: evaluate exactly at the step end tNew (= tLimit when landing) */
	if (eval(s, sys, tNew, yt, k6) != 0)
		return -1;
	for (int i = 0; i < n; ++i)
		yn[i] = y[i] + h * (a71 * k1[i] + a73 * k3[i] + a74 * k4[i] + a75 * k5[i] + a76 * k6[i]);
	if (!ssAux_AllFinite(yn, n))
		return -1;
	if (eval(s, sys, tNew, yn, s->k7) != 0)
		return -1;
	return 0;
}

/* The ratios in a loop of their own (it vectorises), then their squares summed in index
 * order: the same sum, bit for bit, as the single loop (no reassociation). */
static double errorNorm(Dopri5 *s, double h)
{
	const int n = s->n;
	const double *k1 = s->k1, *k3 = s->k3, *k4 = s->k4, *k5 = s->k5, *k6 = s->k6, *k7 = s->k7;
	const double *y0 = s->y1, *y1 = s->ynew;
	double *ratio = s->errRatio;
	for (int i = 0; i < n; ++i) {
		double e = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
		ratio[i] = e / scaleOf(s, y0[i], y1[i]);
	}
	double sum = 0.0;
	for (int i = 0; i < n; ++i) sum += ratio[i] * ratio[i];
	return sqrt(sum / n);
}

/* Accepts the trial step (t1 -> tNew): FSAL and state by swapping buffers. The dense
 * output coefficients are computed only when interpolate asks (many steps are never
 * interpolated): until the next trial step the previous state stays in ynew and the
 * previous k1 in k7. */
static void accept(Dopri5 *s, double h, double tNew)
{
	(void)h;
	double *t;
	t = s->y1, s->y1 = s->ynew, s->ynew = t; /* y1: new state; ynew: the step's start */
	t = s->k1, s->k1 = s->k7, s->k7 = t;     /* k1: f at the new state (FSAL); k7: old k1 */
	s->denseValid = 0;
	s->t0 = s->t1;
	s->t1 = tNew;
	s->stats.steps++;
}

/* Hairer's dense output coefficients of the last accepted step (restrict: as in trialStep). */
static void denseCoefficients(Dopri5 *s)
{
	const int n = s->n;
	const double h = s->t1 - s->t0;
	const double *restrict yOld = s->ynew, *restrict yNew = s->y1, *restrict k1 = s->k7, *restrict k7 = s->k1;
	const double *restrict k3 = s->k3, *restrict k4 = s->k4, *restrict k5 = s->k5, *restrict k6 = s->k6;
	double *restrict r1 = s->r1, *restrict r2 = s->r2, *restrict r3 = s->r3, *restrict r4 = s->r4,
	                 *restrict r5 = s->r5;
	for (int i = 0; i < n; ++i) {
		double ydiff = yNew[i] - yOld[i];
		double bspl = h * k1[i] - ydiff;
		r1[i] = yOld[i];
		r2[i] = ydiff;
		r3[i] = bspl;
		r4[i] = ydiff - h * k7[i] - bspl;
		r5[i] = h * (d1 * k1[i] + d3 * k3[i] + d4 * k4[i] + d5 * k5[i] + d6 * k6[i] + d7 * k7[i]);
	}
	s->denseValid = 1;
}

static int stepFixed(Dopri5 *s, const ssOdeSystem *sys, double tLimit)
{
	int onGrid;
	const double tNew = ssAuxGrid_Next(&s->grid, tLimit, &onGrid);
	const double h = tNew - s->t1;
	if (trialStep(s, sys, h, tNew) != 0)
		return -1;
	if (!isfinite(errorNorm(s, h)))
		return -1;
	accept(s, h, tNew);
	ssAuxGrid_Accept(&s->grid, tNew, onGrid);
	return 0;
}

static int stepAdaptive(Dopri5 *s, const ssOdeSystem *sys, double tLimit)
{
	const double expo1 = 0.2 - BETA * 0.75;
	for (;;) {
		const double t = s->t1;
		double h = fmin(s->h, s->hMax);
		const double hProposed = h;
		if (!(h >= 1e-14 * fabs(t)) || !(h > 0.0))
			return -1; /* step size underflow */
		/* land on tLimit when within 1 % of a step of it (Hairer: no sliver of a last step) */
		int landing = 0;
		double tNew = t + h;
		if (t + 1.01 * h >= tLimit) {
			h = tLimit - t;
			tNew = tLimit;
			landing = 1;
		}
		if (trialStep(s, sys, h, tNew) != 0)
			return -1;
		double err = errorNorm(s, h);
		if (!isfinite(err))
			return -1;
		double fac11 = pow(err, expo1);
		if (err <= 1.0) {
			/* PI controller; hnew = h / fac with fac in [1/FAC_MAX, 1/FAC_MIN] */
			double fac = fac11 / pow(s->facOld, BETA);
			fac = fmax(1.0 / FAC_MAX, fmin(1.0 / FAC_MIN, fac / SAFE));
			double hNew = h / fac;
			if (s->lastRejected)
				hNew = fmin(hNew, h);
			/* a step cut short to land on tLimit keeps the step size the controller had
			 * proposed, instead of restarting small from the short step */
			if (landing && !s->lastRejected)
				hNew = fmax(hNew, hProposed);
			s->facOld = fmax(err, 1e-4);
			accept(s, h, tNew);
			s->h = fmin(hNew, s->hMax);
			s->lastRejected = 0;
			return 0;
		}
		/* reject */
		s->h = h / fmin(1.0 / FAC_MIN, fac11 / SAFE);
		s->lastRejected = 1;
		s->stats.rejected++;
	}
}

static int dopri5_step(void *instance, const ssOdeSystem *sys, double tLimit, double *t, double *y)
{
	Dopri5 *s = instance;
	const size_t bytes = sizeof(double) * (size_t)s->n;
	if (!s->started || !sys || sys->size != s->n || !(tLimit >= *t))
		return -1;
	if (tLimit == *t)
		return 0;
	/* The host should restart after changing the state; if it did not, refresh the FSAL
	 * stage so that it belongs to the state handed in. */
	if (*t != s->t1 || memcmp(y, s->y1, bytes) != 0) {
		if (!ssAux_AllFinite(y, s->n))
			return -1;
		memcpy(s->y1, y, bytes);
		s->t1 = *t;
		if (eval(s, sys, *t, s->y1, s->k1) != 0)
			return -1;
		ssAuxGrid_Restart(&s->grid, *t);
	}
	int rc = s->hFixed > 0.0 ? stepFixed(s, sys, tLimit) : stepAdaptive(s, sys, tLimit);
	if (rc != 0) {
		/* the instance keeps its last accepted state; the caller's (*t, y) are unchanged */
		return rc;
	}
	*t = s->t1;
	memcpy(y, s->y1, bytes);
	return 0;
}

static void dopri5_interpolate(void *instance, double tq, double *yq)
{
	Dopri5 *s = instance;
	const double h = s->t1 - s->t0;
	if (h > 0.0 && !s->denseValid) denseCoefficients(s);
	if (!(h > 0.0)) {
		memcpy(yq, s->y1, sizeof(double) * (size_t)s->n);
		return;
	}
	const double th = (tq - s->t0) / h, th1 = 1.0 - th;
	const double *restrict r1 = s->r1, *restrict r2 = s->r2, *restrict r3 = s->r3, *restrict r4 = s->r4,
	                       *restrict r5 = s->r5;
	double *restrict out = yq;
	for (int i = 0; i < s->n; ++i)
		out[i] = r1[i] + th * (r2[i] + th1 * (r3[i] + th * (r4[i] + th1 * r5[i])));
}

static void dopri5_stats(void *instance, ssIntegratorStats *out)
{
	const Dopri5 *s = instance;
	*out = s->stats;
}

static const ssIntegratorVTable kVTable = {
	.structSize = sizeof(ssIntegratorVTable),
	.create = dopri5_create,
	.destroy = dopri5_destroy,
	.start = dopri5_start,
	.step = dopri5_step,
	.interpolate = dopri5_interpolate,
	.stats = dopri5_stats,
};

static const ssPluginDescriptor kDescriptor = {
	SS_DESCRIPTOR_INIT,
	.kind = SS_PLUGIN_INTEGRATOR,
	.name = "dopri5",
	.version = "1.0.0",
	.summary = "Dormand-Prince 5(4), adaptive (PI control, FSAL) with 4th-order dense output",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 1,
	.model = NULL,
	.integrator = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
