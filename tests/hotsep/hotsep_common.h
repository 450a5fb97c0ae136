/*
 * Test scaffolding for the hot-separation plugins (engine, plume): loads the built .so
 * files from SS_PLUGIN_DIR with dlopen + SS_ENTRY_SYMBOL (the plugin sources are never
 * compiled into a test), builds ssInstanceConfig values by parameter name with the
 * descriptor's defaults, and a fake ssHost whose lookupReal answers from the instances the
 * test created (the way the real host answers from the scenario).
 */
#ifndef SS_TEST_HOTSEP_COMMON_H
#define SS_TEST_HOTSEP_COMMON_H

#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stagesep/plugin.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int ht_failures = 0;

#define HT_CHECK(cond, ...)                                                              \
	do {                                                                                 \
		if (!(cond)) {                                                                   \
			++ht_failures;                                                               \
			fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__);                         \
			fprintf(stderr, __VA_ARGS__);                                                \
			fputc('\n', stderr);                                                         \
		}                                                                                \
	} while (0)

static inline double ht_rel(double a, double b)
{
	double m = fmax(fabs(a), fabs(b));
	return m > 0.0 ? fabs(a - b) / m : 0.0;
}

static inline const ssPluginDescriptor *ht_load(const char *name)
{
	char path[1024];
	snprintf(path, sizeof path, "%s/%s.so", SS_PLUGIN_DIR, name);
	void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
	if (!h) {
		fprintf(stderr, "cannot load %s: %s\n", path, dlerror());
		exit(1);
	}
	ssPluginEntryFn fn;
	void *sym = dlsym(h, SS_ENTRY_SYMBOL);
	memcpy(&fn, &sym, sizeof fn);
	if (!fn) {
		fprintf(stderr, "%s: no %s\n", path, SS_ENTRY_SYMBOL);
		exit(1);
	}
	const ssPluginDescriptor *d = fn();
	if (!d || d->abiVersion != SS_ABI_VERSION || !d->model) {
		fprintf(stderr, "%s: bad descriptor\n", path);
		exit(1);
	}
	return d;
}

/* ---- configurations built by parameter name ---------------------------------------- */

#define HT_MAXP 48

/* t = 0 mass properties handed to plugins: Table 1 nominal stages, as the fake bodies use */
static const double sstFakeMass[2] = {2000.0, 500.0};
static const double sstFakeInertia[2][6] = {{2500.0, 25000.0, 25000.0, 0, 0, 0}, {50.0, 200.0, 200.0, 0, 0, 0}};

typedef struct htConfig {
	const ssPluginDescriptor *desc;
	ssInstanceConfig cfg;
	double store[HT_MAXP][6];
	const double *realPtr[HT_MAXP];
	const char *textPtr[HT_MAXP];
	ssTable tables[HT_MAXP];
	uint8_t given[HT_MAXP];
	const char *bodyNames[2];
} htConfig;

static inline int ht_param(const ssPluginDescriptor *d, const char *name)
{
	for (int i = 0; i < d->paramCount; ++i)
		if (strcmp(d->params[i].name, name) == 0)
			return i;
	fprintf(stderr, "plugin %s has no parameter %s\n", d->name, name);
	exit(1);
}

static inline void ht_config_init(htConfig *c, const ssPluginDescriptor *d, const char *instance)
{
	memset(c, 0, sizeof *c);
	c->desc = d;
	c->bodyNames[0] = "lower";
	c->bodyNames[1] = "upper";
	for (int i = 0; i < d->paramCount && i < HT_MAXP; ++i) {
		for (int j = 0; j < 6; ++j)
			c->store[i][j] = d->params[i].defaultValue;
		c->realPtr[i] = c->store[i];
		c->textPtr[i] = d->params[i].defaultText;
	}
	c->cfg.structSize = sizeof c->cfg;
	c->cfg.instanceName = instance;
	c->cfg.copies = 1;
	c->cfg.paramCount = d->paramCount;
	c->cfg.real = c->realPtr;
	c->cfg.text = c->textPtr;
	c->cfg.tables = c->tables;
	c->cfg.given = c->given;
	c->cfg.bodyCount = 2;
	c->cfg.bodyNames = c->bodyNames;
	c->cfg.bodyMass = sstFakeMass;
	c->cfg.bodyInertia = sstFakeInertia;
}

static inline void ht_set(htConfig *c, const char *name, double v)
{
	int i = ht_param(c->desc, name);
	c->store[i][0] = v;
	c->given[i] = 1;
}

static inline void ht_set3(htConfig *c, const char *name, double x, double y, double z)
{
	int i = ht_param(c->desc, name);
	c->store[i][0] = x;
	c->store[i][1] = y;
	c->store[i][2] = z;
	c->given[i] = 1;
}

static inline void ht_set_text(htConfig *c, const char *name, const char *s)
{
	int i = ht_param(c->desc, name);
	c->textPtr[i] = s;
	c->given[i] = 1;
}

/** A BODY parameter: 0 = "lower", 1 = "upper". */
static inline void ht_set_body(htConfig *c, const char *name, int body)
{
	int i = ht_param(c->desc, name);
	c->store[i][0] = body;
	c->textPtr[i] = c->bodyNames[body];
	c->given[i] = 1;
}

static inline void ht_set_table(htConfig *c, const char *name, int rows, int cols, const double *data)
{
	int i = ht_param(c->desc, name);
	c->tables[i].rows = rows;
	c->tables[i].cols = cols;
	c->tables[i].data = data;
	c->given[i] = 1;
}

/* ---- fake host ------------------------------------------------------------------------ */

typedef struct htHost {
	ssHost host;
	int count;
	const htConfig *cfgs[8];
	int logs, warnings;
	char lastLog[512];
} htHost;

static inline int ht_lookup(void *context, const char *instance, const char *param, int copy, double *value)
{
	htHost *h = context;
	for (int i = 0; i < h->count; ++i) {
		const htConfig *c = h->cfgs[i];
		if (strcmp(c->cfg.instanceName, instance) != 0)
			continue;
		for (int j = 0; j < c->desc->paramCount; ++j) {
			if (strcmp(c->desc->params[j].name, param) != 0)
				continue;
			ssParamType t = c->desc->params[j].type;
			if (t == SS_PARAM_STRING || t == SS_PARAM_TABLE || copy < 0 || copy > 0)
				return -1;
			*value = c->store[j][0];
			return 0;
		}
		return -1;
	}
	return -1;
}

static inline void ht_log(void *context, ssLogLevel level, const char *instance, const char *msg)
{
	htHost *h = context;
	h->logs++;
	if (level >= SS_LOG_WARN)
		h->warnings++;
	snprintf(h->lastLog, sizeof h->lastLog, "%s: %s", instance, msg);
	if (getenv("HT_VERBOSE"))
		fprintf(stderr, "[log %d] %s: %s\n", (int)level, instance, msg);
}

static inline void ht_host_init(htHost *h)
{
	memset(h, 0, sizeof *h);
	h->host.structSize = sizeof h->host;
	h->host.context = h;
	h->host.log = ht_log;
	h->host.lookupReal = ht_lookup;
}

static inline void ht_host_add(htHost *h, const htConfig *c)
{
	h->cfgs[h->count++] = c;
}

/* ---- body states ---------------------------------------------------------------------- */

/** A body at rest or translating along E x, attitude aligned with E. */
static inline void ht_body(ssBodyState *b, double x, double u, double mass, double ix, double iy)
{
	memset(b, 0, sizeof *b);
	b->position[0] = x;
	b->quat[0] = 1.0;
	b->velocity[0] = u;
	b->velocityE[0] = u;
	for (int i = 0; i < 3; ++i)
		b->dcm[i][i] = 1.0;
	b->mass = mass;
	b->inertia[0][0] = ix;
	b->inertia[1][1] = iy;
	b->inertia[2][2] = iy;
}

/* ---- reference nozzle values --------------------------------------------------------- */

/** The standard engine used by several tests (k = 1.2, Ma = 3.2: b = 0.229 > 0). */
static inline void ht_engine_config(htConfig *e, const ssPluginDescriptor *d)
{
	ht_config_init(e, d, "main_engine");
	ht_set_body(e, "body", 1);
	ht_set(e, "k", 1.2);
	ht_set(e, "exit_mach", 3.2);
	ht_set(e, "chamber_pressure", 1.5e7);
	ht_set(e, "exit_area", 0.14);
	ht_set(e, "chamber_temperature", 3400.0);
	ht_set(e, "gas_constant", 330.0);
	ht_set(e, "ignition_time", -1.0); /* full level at t >= 0 */
}

/* ---- the standard plume and its evaluation at given body states ----------------------- */

/* Geometry of the tests: lower CG at E x = 0, dome station +1 m; upper nozzle station
 * -2 m; so X = (xUpper - 2) - 1 = xUpper - 3 for aligned bodies. */
#define HT_DOME 1.0
#define HT_NOZZLE (-2.0)
#define HT_MATED 0.3

static inline void ht_plume_config(htConfig *p, const ssPluginDescriptor *d)
{
	ht_config_init(p, d, "plume");
	ht_set_text(p, "engine", "main_engine");
	ht_set_body(p, "lower", 0);
	ht_set_body(p, "upper", 1);
	ht_set(p, "nozzle_station", HT_NOZZLE);
	ht_set(p, "dome_station", HT_DOME);
	ht_set(p, "mated_distance", HT_MATED);
	ht_set(p, "dome_radius", 0.5);
	ht_set(p, "initial_volume", 0.5);
	ht_set(p, "cavity_area", 0.785);
	ht_set(p, "upper_aft_area", 0.785);
	ht_set(p, "gap_d1", 0.98);
	ht_set(p, "gap_d2", 1.02);
}

/** Upper body CG x (E) that puts the gap at X for aligned bodies. */
static inline double ht_upper_x(double X)
{
	return X + HT_DOME - HT_NOZZLE;
}

typedef struct htPlumeOut {
	double rates[2];
	double ch[16];
	ssWrench w[2];
	int rc;
} htPlumeOut;

static inline void ht_plume_eval(const ssPluginDescriptor *d, void *inst, double t, const ssBodyState *bodies,
                          const double *states, htPlumeOut *o)
{
	memset(o, 0, sizeof *o);
	ssEvalContext ctx = {.structSize = sizeof ctx, .t = t, .bodyCount = 2, .bodies = bodies, .states = states,
	                     .stateRates = o->rates, .wrenches = o->w, .channels = o->ch};
	o->rc = d->model->evaluate(inst, &ctx);
}

#endif
