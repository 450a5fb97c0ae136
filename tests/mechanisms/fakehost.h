/*
 * A minimal stand-in for the host, for unit tests of mechanism and force plugins: loads a
 * plugin .so from SS_PLUGIN_DIR with dlopen (plugin sources are never compiled into tests),
 * builds an ssInstanceConfig from the descriptor's defaults plus overrides, and evaluates
 * the instance on hand-made body states.
 */
#ifndef SS_TEST_FAKEHOST_H
#define SS_TEST_FAKEHOST_H

#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stagesep/plugin.h"

#define FH_MAXP 32
#define FH_PI 3.14159265358979323846

/* t = 0 mass properties handed to plugins: Table 1 nominal stages, as the fake bodies use */
static const double sstFakeMass[2] = {2000.0, 500.0};
static const double sstFakeInertia[2][6] = {{2500.0, 25000.0, 25000.0, 0, 0, 0}, {50.0, 200.0, 200.0, 0, 0, 0}};

typedef struct fhConfig {
	void *handle;
	const ssPluginDescriptor *d;
	int copies;
	double *real[FH_MAXP];
	const double *realc[FH_MAXP];
	const char *text[FH_MAXP];
	ssTable tables[FH_MAXP];
	uint8_t given[FH_MAXP];
	const char *bodyNames[4];
	ssInstanceConfig cfg;
	ssInstanceInfo info;
	void *inst;
	char err[512];
} fhConfig;

static int fh_index(const fhConfig *f, const char *name)
{
	for (int i = 0; i < f->d->paramCount; ++i)
		if (strcmp(f->d->params[i].name, name) == 0)
			return i;
	fprintf(stderr, "fakehost: plugin %s has no parameter %s\n", f->d->name, name);
	abort();
}

static int fh_count(const fhConfig *f, int i)
{
	const ssParamDef *p = &f->d->params[i];
	int n = (p->flags & (SS_PARAM_PER_COPY | SS_PARAM_AZIMUTH)) ? f->copies : 1;
	return p->type == SS_PARAM_VECTOR3 ? 3 * n : n;
}

/** Loads SS_PLUGIN_DIR/<so>.so; returns 0 or -1 (message on stderr). */
static int fh_open(fhConfig *f, const char *so, int copies)
{
	memset(f, 0, sizeof *f);
	char path[4096];
	snprintf(path, sizeof path, "%s/%s.so", SS_PLUGIN_DIR, so);
	f->handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
	if (!f->handle) {
		fprintf(stderr, "fakehost: %s\n", dlerror());
		return -1;
	}
	ssPluginEntryFn entry;
	*(void **)&entry = dlsym(f->handle, SS_ENTRY_SYMBOL);
	if (!entry)
		return -1;
	f->d = entry();
	if (f->d->abiVersion != SS_ABI_VERSION || f->d->paramCount > FH_MAXP)
		return -1;
	f->copies = copies;
	for (int i = 0; i < f->d->paramCount; ++i) {
		const ssParamDef *p = &f->d->params[i];
		int n = fh_count(f, i);
		f->real[i] = calloc((size_t)n, sizeof(double));
		for (int k = 0; k < n; ++k)
			f->real[i][k] = p->defaultValue;
		if (p->flags & SS_PARAM_AZIMUTH)
			for (int k = 0; k < n; ++k)
				f->real[i][k] = p->defaultValue + 2.0 * FH_PI * k / copies;
		f->realc[i] = f->real[i];
		if (p->type == SS_PARAM_STRING || p->type == SS_PARAM_BODY)
			f->text[i] = p->defaultText;
	}
	f->bodyNames[0] = "lower";
	f->bodyNames[1] = "upper";
	return 0;
}

static void fh_set(fhConfig *f, const char *name, double v)
{
	int i = fh_index(f, name);
	const ssParamDef *p = &f->d->params[i];
	int n = fh_count(f, i);
	for (int k = 0; k < n; ++k)
		f->real[i][k] = v;
	if (p->flags & SS_PARAM_AZIMUTH) /* scalar azimuth: first copy, others equally spaced */
		for (int k = 0; k < n; ++k)
			f->real[i][k] = v + 2.0 * FH_PI * k / f->copies;
	f->given[i] = 1;
}

static void fh_set_copy(fhConfig *f, const char *name, int copy, double v)
{
	int i = fh_index(f, name);
	f->real[i][copy] = v;
	f->given[i] = 1;
}

static void fh_set_vec(fhConfig *f, const char *name, double x, double y, double z)
{
	int i = fh_index(f, name);
	f->real[i][0] = x;
	f->real[i][1] = y;
	f->real[i][2] = z;
	f->given[i] = 1;
}

static void fh_set_text(fhConfig *f, const char *name, const char *v)
{
	int i = fh_index(f, name);
	f->text[i] = v;
	f->given[i] = 1;
}

static void fh_set_body(fhConfig *f, const char *name, int body)
{
	int i = fh_index(f, name);
	f->real[i][0] = body;
	f->text[i] = f->bodyNames[body];
	f->given[i] = 1;
}

static void fh_set_table(fhConfig *f, const char *name, int rows, int cols, const double *data)
{
	int i = fh_index(f, name);
	f->tables[i].rows = rows;
	f->tables[i].cols = cols;
	f->tables[i].data = data;
	f->given[i] = 1;
}

/** Creates the instance; returns it or NULL (message in f->err). */
static void *fh_create(fhConfig *f)
{
	f->cfg.structSize = sizeof f->cfg;
	f->cfg.instanceName = "test";
	f->cfg.copies = f->copies;
	f->cfg.paramCount = f->d->paramCount;
	f->cfg.real = f->realc;
	f->cfg.text = f->text;
	f->cfg.tables = f->tables;
	f->cfg.given = f->given;
	f->cfg.bodyCount = 2;
	f->cfg.bodyNames = f->bodyNames;
	f->cfg.bodyMass = sstFakeMass;
	f->cfg.bodyInertia = sstFakeInertia;
	memset(&f->info, 0, sizeof f->info);
	f->info.structSize = sizeof f->info;
	f->err[0] = 0;
	f->inst = f->d->model->create(&f->cfg, NULL, &f->info, f->err, sizeof f->err);
	return f->inst;
}

static void fh_close(fhConfig *f)
{
	if (f->inst)
		f->d->model->destroy(f->inst);
	f->inst = NULL;
	for (int i = 0; i < FH_MAXP; ++i)
		free(f->real[i]);
	if (f->handle)
		dlclose(f->handle);
	memset(f, 0, sizeof *f);
}

/** Body at rest at position p (E), attitude identity, mass m, diagonal inertia. */
static ssBodyState fh_body(double m, double ix, double iy, double iz, double px, double py, double pz)
{
	ssBodyState b;
	memset(&b, 0, sizeof b);
	b.position[0] = px;
	b.position[1] = py;
	b.position[2] = pz;
	b.quat[0] = 1.0;
	for (int i = 0; i < 3; ++i)
		b.dcm[i][i] = 1.0;
	b.mass = m;
	b.inertia[0][0] = ix;
	b.inertia[1][1] = iy;
	b.inertia[2][2] = iz;
	return b;
}

/** One evaluation at time t on bodies[2]; wrenches zeroed first. Returns evaluate's result. */
static int fh_eval(fhConfig *f, double t, const ssBodyState *bodies, const double *states, double *rates,
                   ssWrench *w, double *channels)
{
	memset(w, 0, 2 * sizeof *w);
	ssEvalContext ctx;
	memset(&ctx, 0, sizeof ctx);
	ctx.structSize = sizeof ctx;
	ctx.t = t;
	ctx.bodyCount = 2;
	ctx.bodies = bodies;
	ctx.states = states;
	ctx.stateRates = rates;
	ctx.wrenches = w;
	ctx.channels = channels;
	return f->d->model->evaluate(f->inst, &ctx);
}

#endif
