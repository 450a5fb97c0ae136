/*
 * Shared helpers of the integrator tests: load an integrator plugin with dlopen (the test
 * never compiles the plugin source), make an instance with parameter overrides, and a few
 * ODE problems with known solutions.
 */
#ifndef SS_TEST_INTEG_COMMON_H
#define SS_TEST_INTEG_COMMON_H

#include <stdio.h>

#include "stagesep/plugin.h"

#define IT_MAX_PARAMS 16
#define IT_MAX_N 8

/** One integrator instance and the configuration storage it was created from. */
typedef struct itInteg {
	void *handle;
	const ssPluginDescriptor *desc;
	const ssIntegratorVTable *vt;
	void *inst;
	ssInstanceConfig cfg;
	double values[IT_MAX_PARAMS];
	const double *ptrs[IT_MAX_PARAMS];
	uint8_t given[IT_MAX_PARAMS];
} itInteg;

/** Loads SS_PLUGIN_DIR/<plugin>.so and creates an instance of size n. Parameters not named in
 *  names[] keep their declared defaults. Returns 0, or prints why and returns -1. */
int it_Open(itInteg *it, const char *plugin, int n, int count, const char *const *names,
            const double *values);
void it_Close(itInteg *it);

/** A test ODE: rhs(t, y, f, p) plus a derivative call counter. */
typedef struct itSys {
	ssOdeSystem sys;
	int (*rhs)(const struct itSys *s, double t, const double *y, double *f);
	long calls;
	double param[4]; /* problem parameters */
	double failAfter; /* derivative fails (returns 1) for t > failAfter (HUGE_VAL: never) */
	int nanAfterCall; /* > 0: from this call on, writes NaN but returns 0 */
} itSys;

void it_SysInit(itSys *s, int n, int (*rhs)(const itSys *, double, const double *, double *));

/* Problems */
/** y' = -y + sin t; exact y = C e^{-(t - t0)} + (sin t - cos t)/2. n = 1 */
int it_LinearRhs(const itSys *s, double t, const double *y, double *f);
/** Exact solution of the linear problem through (t0, y0), at t. */
double it_LinearExact(double t0, double y0, double t);

/** Kepler 2-body, mu = 1, a = 1, eccentricity param[0]; y = (x, y, vx, vy). n = 4 */
int it_KeplerRhs(const itSys *s, double t, const double *y, double *f);
/** Initial state at pericentre (t = 0) and the exact state at t (Kepler's equation). */
void it_KeplerInit(double e, double *y);
void it_KeplerExact(double e, double t, double *y);

/** y' = y^2; exact y = y0 / (1 - y0 (t - t0)) (blows up at t0 + 1/y0). n = 1 */
int it_SquareRhs(const itSys *s, double t, const double *y, double *f);
double it_SquareExact(double t0, double y0, double t);

/** Counts a failed check: prints the message and returns 1 (to add to a failure count). */
#define IT_CHECK(cond, ...)                                                                    \
	((cond) ? 0 : (fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__),                       \
	               fprintf(stderr, __VA_ARGS__), fputc('\n', stderr), 1))

/** Integrates from (t0, y0) to T with start + step(T) until t == T. Returns the step's
 *  nonzero code, or -2 if more than maxSteps were needed. y holds the end state. */
int it_Integrate(itInteg *it, itSys *s, double t0, const double *y0, double T, double *y,
                 long maxSteps);

/** Max-norm of a - b over n. */
double it_MaxDiff(const double *a, const double *b, int n);

#endif
