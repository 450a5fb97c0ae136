#include "integ_common.h"

#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

int it_Open(itInteg *it, const char *plugin, int n, int count, const char *const *names,
            const double *values)
{
	memset(it, 0, sizeof *it);
	char path[4096];
	snprintf(path, sizeof path, "%s/%s.so", SS_PLUGIN_DIR, plugin);
	it->handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
	if (!it->handle) {
		fprintf(stderr, "dlopen %s: %s\n", path, dlerror());
		return -1;
	}
	ssPluginEntryFn entry;
	void *sym = dlsym(it->handle, SS_ENTRY_SYMBOL);
	if (!sym) {
		fprintf(stderr, "%s: no symbol %s\n", path, SS_ENTRY_SYMBOL);
		return -1;
	}
	memcpy(&entry, &sym, sizeof entry); /* object pointer to function pointer, POSIX */
	it->desc = entry();
	if (!it->desc || it->desc->abiVersion != SS_ABI_VERSION ||
	    it->desc->kind != SS_PLUGIN_INTEGRATOR || !it->desc->integrator ||
	    it->desc->paramCount > IT_MAX_PARAMS) {
		fprintf(stderr, "%s: not an integrator plugin of ABI %u\n", path, SS_ABI_VERSION);
		return -1;
	}
	it->vt = it->desc->integrator;
	for (int i = 0; i < it->desc->paramCount; ++i) {
		it->values[i] = it->desc->params[i].defaultValue;
		it->ptrs[i] = &it->values[i];
	}
	for (int k = 0; k < count; ++k) {
		int found = 0;
		for (int i = 0; i < it->desc->paramCount; ++i) {
			if (strcmp(it->desc->params[i].name, names[k]) == 0) {
				it->values[i] = values[k];
				it->given[i] = 1;
				found = 1;
			}
		}
		if (!found) {
			fprintf(stderr, "%s: no parameter %s\n", plugin, names[k]);
			return -1;
		}
	}
	it->cfg.structSize = sizeof(ssInstanceConfig);
	it->cfg.instanceName = plugin;
	it->cfg.copies = 1;
	it->cfg.paramCount = it->desc->paramCount;
	it->cfg.real = it->ptrs;
	it->cfg.given = it->given;
	char err[256] = "";
	it->inst = it->vt->create(&it->cfg, NULL, n, err, sizeof err);
	if (!it->inst) {
		fprintf(stderr, "%s: create failed: %s\n", plugin, err);
		return -1;
	}
	return 0;
}

void it_Close(itInteg *it)
{
	if (it->inst)
		it->vt->destroy(it->inst);
	if (it->handle)
		dlclose(it->handle);
	memset(it, 0, sizeof *it);
}

static int sysDerivative(void *context, double t, const double *y, double *dydt)
{
	itSys *s = context;
	s->calls++;
	if (t > s->failAfter)
		return 1;
	int rc = s->rhs(s, t, y, dydt);
	if (s->nanAfterCall > 0 && s->calls >= s->nanAfterCall)
		for (int i = 0; i < s->sys.size; ++i)
			dydt[i] = NAN;
	return rc;
}

void it_SysInit(itSys *s, int n, int (*rhs)(const itSys *, double, const double *, double *))
{
	memset(s, 0, sizeof *s);
	s->sys.size = n;
	s->sys.context = s;
	s->sys.derivative = sysDerivative;
	s->rhs = rhs;
	s->failAfter = HUGE_VAL;
}

int it_LinearRhs(const itSys *s, double t, const double *y, double *f)
{
	(void)s;
	f[0] = -y[0] + sin(t);
	return 0;
}

double it_LinearExact(double t0, double y0, double t)
{
	double c = y0 - 0.5 * (sin(t0) - cos(t0));
	return c * exp(-(t - t0)) + 0.5 * (sin(t) - cos(t));
}

int it_KeplerRhs(const itSys *s, double t, const double *y, double *f)
{
	(void)s;
	(void)t;
	double r2 = y[0] * y[0] + y[1] * y[1];
	double r3 = r2 * sqrt(r2);
	f[0] = y[2];
	f[1] = y[3];
	f[2] = -y[0] / r3;
	f[3] = -y[1] / r3;
	return 0;
}

void it_KeplerInit(double e, double *y)
{
	y[0] = 1.0 - e;
	y[1] = 0.0;
	y[2] = 0.0;
	y[3] = sqrt((1.0 + e) / (1.0 - e));
}

void it_KeplerExact(double e, double t, double *y)
{
	/* mean motion 1 (mu = a = 1); Newton on E - e sin E = M, converged to round-off */
	double M = t, E = M + e * sin(M);
	for (int k = 0; k < 50; ++k) {
		double dE = (E - e * sin(E) - M) / (1.0 - e * cos(E));
		E -= dE;
		if (fabs(dE) < 1e-16 * (1.0 + fabs(E)))
			break;
	}
	double b = sqrt(1.0 - e * e);
	double Edot = 1.0 / (1.0 - e * cos(E));
	y[0] = cos(E) - e;
	y[1] = b * sin(E);
	y[2] = -sin(E) * Edot;
	y[3] = b * cos(E) * Edot;
}

int it_SquareRhs(const itSys *s, double t, const double *y, double *f)
{
	(void)s;
	(void)t;
	f[0] = y[0] * y[0];
	return 0;
}

double it_SquareExact(double t0, double y0, double t)
{
	return y0 / (1.0 - y0 * (t - t0));
}

int it_Integrate(itInteg *it, itSys *s, double t0, const double *y0, double T, double *y,
                 long maxSteps)
{
	int n = s->sys.size;
	memcpy(y, y0, sizeof(double) * (size_t)n);
	int rc = it->vt->start(it->inst, &s->sys, t0, y);
	if (rc != 0)
		return rc;
	double t = t0;
	for (long k = 0; t != T; ++k) {
		if (k >= maxSteps)
			return -2;
		rc = it->vt->step(it->inst, &s->sys, T, &t, y);
		if (rc != 0)
			return rc;
		if (t > T) {
			fprintf(stderr, "step went past tLimit: t = %.17g > %.17g\n", t, T);
			return -3;
		}
	}
	return 0;
}

double it_MaxDiff(const double *a, const double *b, int n)
{
	double m = 0.0;
	for (int i = 0; i < n; ++i)
		m = fmax(m, fabs(a[i] - b[i]));
	return m;
}
