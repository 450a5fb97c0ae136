/*
 * engine: the continuing stage's main engine in hot separation (PHYSICS.md 5, issue 6).
 *
 * Thrust in vacuum of n nozzles = exit momentum + pressure thrust = n Pa Sa (k Ma^2 + 1),
 * times a build-up level L(t) in [0, 1] after ignition: a linear ramp (buildup_mode 0) or a
 * table of (time since ignition, level) (buildup_mode 1). `thrust` > 0 replaces the
 * nozzle's vacuum thrust at full level (the mass flow still comes from the nozzle data).
 * The thrust acts along +x of the body through `position` (B frame).
 *
 * Mass flow: mdot = L(t) n kO Pk S* / sqrt(R Tk) (PHYSICS.md 5), reported to the host through
 * massChange (the burnt mass, negative). Inertia: the stage's inertia is scaled with its mass
 * (dI = (I/m) dm, all six components) unless `inertia_per_mass` gives the burnt propellant's
 * (Ix/m, Iy/m, Iz/m) about the CG, m^2. The scaling takes I/m from the body's mass
 * properties at t = 0, which the host passes in ssInstanceConfig.
 *
 * The nozzle data (k, exit_mach, chamber/exit pressure, exit/throat area, chamber
 * temperature, gas constant, nozzles, ignition_time, ramp_time, burn_time, buildup_mode) is
 * the single source the `plume` plugin reads through ssHost.lookupReal. Derivation rules in
 * stagesep/plugin_aux.h (eq 18).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stagesep/plugin_aux.h"

enum {
	P_BODY,
	P_NOZZLES,
	P_K,
	P_MACH,
	P_PK,
	P_PA,
	P_SA,
	P_ST,
	P_TK,
	P_RGAS,
	P_IGNITION,
	P_RAMP,
	P_BURN,
	P_MODE,
	P_TABLE,
	P_THRUST,
	P_POSITION,
	P_IPM,
	P_COUNT
};

static const ssParamDef kParams[P_COUNT] = {
	[P_BODY] = SS_AUX_PARAM_BODY("the continuing (firing) stage"),
	[P_NOZZLES] = {
		.name = "nozzles", .type = SS_PARAM_INT, .unit = "1", .defaultValue = 1, .minValue = 1, .maxValue = 64,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "number of identical nozzles n",
	},
	[P_K] = {
		.name = "k", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 0, .minValue = 1.0001, .maxValue = 2.0,
		.flags = SS_PARAM_REQUIRED,
		.doc = "ratio of specific heats of the exhaust gas, 1",
	},
	[P_MACH] = {
		.name = "exit_mach", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 0, .minValue = 1.0001, .maxValue = 20.0,
		.flags = SS_PARAM_REQUIRED,
		.doc = "nozzle exit Mach number Ma, 1",
	},
	[P_PK] = {
		.name = "chamber_pressure", .type = SS_PARAM_REAL, .unit = "Pa", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "chamber pressure Pk at full level, Pa (0: from exit_pressure by eq 18)",
		.defaultDoc = "from exit_pressure by eq 18",
	},
	[P_PA] = {
		.name = "exit_pressure", .type = SS_PARAM_REAL, .unit = "Pa", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "nozzle exit pressure Pa at full level, Pa (0: from chamber_pressure by eq 18)",
		.defaultDoc = "from chamber_pressure by eq 18",
	},
	[P_SA] = {
		.name = "exit_area", .type = SS_PARAM_REAL, .unit = "m^2", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "exit area Sa of one nozzle, m^2 (0: from throat_area by eq 18)",
		.defaultDoc = "from throat_area by eq 18",
	},
	[P_ST] = {
		.name = "throat_area", .type = SS_PARAM_REAL, .unit = "m^2", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "throat area S* of one nozzle, m^2 (0: from exit_area by eq 18)",
		.defaultDoc = "from exit_area by eq 18",
	},
	[P_TK] = {
		.name = "chamber_temperature", .type = SS_PARAM_REAL, .unit = "K", .defaultValue = 0, .minValue = 1e-3, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED,
		.doc = "chamber (stagnation) temperature Tk, K",
	},
	[P_RGAS] = {
		.name = "gas_constant", .type = SS_PARAM_REAL, .unit = "J/kg/K", .defaultValue = 0, .minValue = 1e-3, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED,
		.doc = "specific gas constant R of the exhaust, J/(kg K)",
	},
	[P_IGNITION] = {
		.name = "ignition_time", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "ignition time, s",
	},
	[P_RAMP] = {
		.name = "ramp_time", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "duration of the linear thrust build-up after ignition, s (buildup_mode 0)",
	},
	[P_BURN] = {
		.name = "burn_time", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 1e6, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "burn duration after ignition, s; thrust and mass flow stop afterwards",
	},
	[P_MODE] = {
		.name = "buildup_mode", .type = SS_PARAM_INT, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 1,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "0: linear ramp over ramp_time; 1: the buildup table (not readable by a plume)",
	},
	[P_TABLE] = {
		.name = "buildup", .type = SS_PARAM_TABLE, .unit = "s;1", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = 0,
		.doc = "rows (time since ignition s, level 0..1), linear between rows, last level held",
	},
	[P_THRUST] = {
		.name = "thrust", .type = SS_PARAM_REAL, .unit = "N", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "vacuum thrust at full level, N (0: n Pa Sa (k Ma^2 + 1) from the nozzle)",
		.defaultDoc = "n Pa Sa (k Ma^2 + 1), from the nozzle data",
	},
	[P_POSITION] = {
		.name = "position", .type = SS_PARAM_VECTOR3, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "thrust application point (nozzle exit centre) in B from the CG, m",
	},
	[P_IPM] = {
		.name = "inertia_per_mass", .type = SS_PARAM_VECTOR3, .unit = "m^2", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "(Ix, Iy, Iz)/m of the burnt propellant about the CG in B, m^2; "
		       "omitted: the stage inertia scales with its mass",
		.defaultDoc = "none: the stage inertia scales with its mass",
	},
};

static const char *const engineChannels[] = {"thrust", "mdot", "level", "pk", "pa", "burnt"};
static const char *const engineUnits[] = {"N", "kg/s", "1", "Pa", "Pa", "kg"};

typedef struct ssEngine {
	ssNozzle z;
	int body;
	int mode;
	int tableRows;
	double *tt;   /**< table times since ignition, s */
	double *tl;   /**< table levels */
	double *tint; /**< cumulative integral of the level at each row, s */
	double thrustFull; /**< N */
	double position[3];
	int scaleInertia;     /**< 1: dI = (I/m) dm */
	int ratioKnown;
	double ratio[6];      /**< Ix/m, Iy/m, Iz/m, Ixy/m, Ixz/m, Iyz/m, m^2 */
	const ssHost *host;
	const char *name;
} ssEngine;

/* Level from the table at tau (time since ignition), before the burn cut-off. */
static double engine_TableLevel(const ssEngine *e, double tau)
{
	int n = e->tableRows;
	if (tau <= e->tt[0])
		return e->tl[0];
	if (tau >= e->tt[n - 1])
		return e->tl[n - 1];
	int i = 0;
	while (i + 1 < n && e->tt[i + 1] <= tau)
		++i;
	double w = (tau - e->tt[i]) / (e->tt[i + 1] - e->tt[i]);
	return e->tl[i] + w * (e->tl[i + 1] - e->tl[i]);
}

/* Integral of the table level from tau = 0 to tau (exact for the piecewise-linear law;
 * the level before the first row is held at the first row's value). */
static double engine_TableIntegral(const ssEngine *e, double tau)
{
	int n = e->tableRows;
	if (tau <= 0.0)
		return 0.0;
	/* part before the first row (the table starts at tt[0] >= 0) */
	double s = e->tl[0] * fmin(tau, e->tt[0]);
	if (tau <= e->tt[0])
		return s;
	if (tau >= e->tt[n - 1])
		return s + e->tint[n - 1] + e->tl[n - 1] * (tau - e->tt[n - 1]);
	int i = 0;
	while (i + 1 < n && e->tt[i + 1] <= tau)
		++i;
	double li = e->tl[i], lt = engine_TableLevel(e, tau);
	return s + e->tint[i] + 0.5 * (li + lt) * (tau - e->tt[i]);
}

static double engine_Level(const ssEngine *e, double t)
{
	if (e->mode == 0)
		return ssNozzle_RampLevel(&e->z, t);
	double tau = t - e->z.ignition;
	if (tau < 0.0 || tau >= e->z.burn)
		return 0.0;
	return engine_TableLevel(e, tau);
}

static double engine_LevelIntegral(const ssEngine *e, double t)
{
	if (e->mode == 0)
		return ssNozzle_RampLevelIntegral(&e->z, t);
	double tau = fmin(t - e->z.ignition, e->z.burn);
	return engine_TableIntegral(e, tau);
}

static void engine_destroy(void *inst)
{
	ssEngine *e = inst;
	if (!e)
		return;
	free(e->tt);
	free(e->tl);
	free(e->tint);
	free(e);
}

static void *engine_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info,
                           char *err, size_t errSize)
{
	int body;
	if (ssAux_CheckConfig(cfg, P_COUNT, err, errSize) || ssAux_OneBody(cfg, P_BODY, &body, err, errSize)) return NULL;
	ssEngine *e = calloc(1, sizeof *e);
	if (!e) return ssAux_Refuse(err, errSize, "out of memory");
	e->host = host;
	e->name = cfg->instanceName;
	e->body = body;
	e->z.n = (int)lround(cfg->real[P_NOZZLES][0]);
	e->z.k = cfg->real[P_K][0];
	e->z.mach = cfg->real[P_MACH][0];
	e->z.pk = cfg->real[P_PK][0];
	e->z.pa = cfg->real[P_PA][0];
	e->z.sa = cfg->real[P_SA][0];
	e->z.st = cfg->real[P_ST][0];
	e->z.tk = cfg->real[P_TK][0];
	e->z.rgas = cfg->real[P_RGAS][0];
	e->z.ignition = cfg->real[P_IGNITION][0];
	e->z.ramp = cfg->real[P_RAMP][0];
	e->z.burn = cfg->real[P_BURN][0];
	if (ssNozzle_Complete(&e->z, err, errSize) != 0) {
		engine_destroy(e);
		return NULL;
	}
	e->mode = (int)lround(cfg->real[P_MODE][0]);
	const ssTable *tab = &cfg->tables[P_TABLE];
	if (e->mode == 1) {
		if (!tab || tab->rows < 1 || tab->cols != 2) {
			snprintf(err, errSize, "buildup_mode 1 needs the buildup table (rows of time s, level)");
			engine_destroy(e);
			return NULL;
		}
		int n = tab->rows;
		e->tableRows = n;
		e->tt = malloc(sizeof(double) * (size_t)n);
		e->tl = malloc(sizeof(double) * (size_t)n);
		e->tint = malloc(sizeof(double) * (size_t)n);
		if (!e->tt || !e->tl || !e->tint) {
			snprintf(err, errSize, "out of memory");
			engine_destroy(e);
			return NULL;
		}
		for (int i = 0; i < n; ++i) {
			e->tt[i] = tab->data[2 * i];
			e->tl[i] = tab->data[2 * i + 1];
			if (e->tl[i] < 0.0 || e->tl[i] > 1.0 || (i == 0 && e->tt[i] < 0.0) ||
			    (i > 0 && !(e->tt[i] > e->tt[i - 1]))) {
				snprintf(err, errSize,
				         "buildup row %d: times must start >= 0 and increase, levels lie in [0, 1]",
				         i + 1);
				engine_destroy(e);
				return NULL;
			}
			e->tint[i] = i == 0 ? 0.0
			                    : e->tint[i - 1] + 0.5 * (e->tl[i] + e->tl[i - 1]) * (e->tt[i] - e->tt[i - 1]);
		}
	} else if (tab && tab->rows > 0) {
		snprintf(err, errSize, "a buildup table was given with buildup_mode 0 (ramp): set buildup_mode: 1");
		engine_destroy(e);
		return NULL;
	}
	e->thrustFull = cfg->real[P_THRUST][0] > 0.0 ? cfg->real[P_THRUST][0] : e->z.thrust;
	for (int i = 0; i < 3; ++i)
		e->position[i] = cfg->real[P_POSITION][i];
	if (cfg->given[P_IPM]) {
		e->scaleInertia = 0;
		for (int i = 0; i < 3; ++i)
			e->ratio[i] = cfg->real[P_IPM][i];
		e->ratioKnown = 1;
	} else {
		e->scaleInertia = 1;
		if (SS_CONFIG_HAS(cfg, bodyInertia) && cfg->bodyMass && cfg->bodyInertia && cfg->bodyMass[e->body] > 0.0) {
			for (int i = 0; i < 6; ++i)
				e->ratio[i] = cfg->bodyInertia[e->body][i] / cfg->bodyMass[e->body];
			e->ratioKnown = 1;
		}
	}
	if (host && host->log) {
		char msg[320];
		snprintf(msg, sizeof msg,
		         "nozzle: Pk %.6g Pa, Pa %.6g Pa, Sa %.6g m^2, S* %.6g m^2, mdot %.6g kg/s, "
		         "vacuum thrust %.6g N (used %.6g N), exit velocity %.6g m/s",
		         e->z.pk, e->z.pa, e->z.sa, e->z.st, e->z.mdot, e->z.thrust, e->thrustFull, e->z.ue);
		host->log(host->context, SS_LOG_INFO, cfg->instanceName, msg);
	}
	info->stateCount = 0;
	info->stateNames = NULL;
	info->eventCount = 0;
	info->channelCount = (int)(sizeof engineChannels / sizeof engineChannels[0]);
	info->channelNames = engineChannels;
	info->channelUnits = engineUnits;
	info->constraintRows = 0;
	return e;
}

static int engine_evaluate(void *inst, const ssEvalContext *ctx)
{
	ssEngine *e = inst;
	if (e->body < 0 || e->body >= ctx->bodyCount)
		return 1;
	double level = engine_Level(e, ctx->t);
	double f[3] = {level * e->thrustFull, 0.0, 0.0};
	if (f[0] != 0.0)
		ssWrench_AddForceAtPoint(&ctx->wrenches[e->body], f, e->position);
	if (ctx->channels) {
		ctx->channels[0] = f[0];
		ctx->channels[1] = level * e->z.mdot;
		ctx->channels[2] = level;
		ctx->channels[3] = level * e->z.pk;
		ctx->channels[4] = level * e->z.pa;
		ctx->channels[5] = e->z.mdot * engine_LevelIntegral(e, ctx->t);
	}
	return 0;
}

static int engine_breakpoints(void *inst, double *times, int capacity)
{
	ssEngine *e = inst;
	int n = 0;
#define ENGINE_ADD(tv)                    \
	do {                                  \
		if (n < capacity)                 \
			times[n] = (tv);              \
		++n;                              \
	} while (0)
	ENGINE_ADD(e->z.ignition);
	if (e->mode == 0) {
		if (e->z.ramp > 0.0 && e->z.ramp < e->z.burn)
			ENGINE_ADD(e->z.ignition + e->z.ramp);
	} else {
		for (int i = 0; i < e->tableRows; ++i)
			if (e->tt[i] > 0.0 && e->tt[i] < e->z.burn)
				ENGINE_ADD(e->z.ignition + e->tt[i]);
	}
	if (e->z.burn < 1e6)
		ENGINE_ADD(e->z.ignition + e->z.burn);
#undef ENGINE_ADD
	return n; /* the total count (plugin.h): the host asks again when it exceeds capacity */
}

static int engine_massChange(void *inst, int body, double t, ssMassChange *out)
{
	ssEngine *e = inst;
	if (body != e->body)
		return 0;
	double burnt = e->z.mdot * engine_LevelIntegral(e, t);
	double rate = e->z.mdot * engine_Level(e, t);
	memset(out, 0, sizeof *out);
	out->mass = -burnt;
	out->massRate = -rate;
	if (e->ratioKnown) {
		int nc = e->scaleInertia ? 6 : 3;
		for (int i = 0; i < nc; ++i) {
			out->inertia[i] = -burnt * e->ratio[i];
			out->inertiaRate[i] = -rate * e->ratio[i];
		}
	} else if (burnt > 0.0 && e->host && e->host->log) {
		/* a host too old to pass the body's mass properties: the inertia change is left out
		 * (documented in docs/hot_separation.md). */
		e->host->log(e->host->context, SS_LOG_WARN, e->name,
		             "the host gives no body mass properties: inertia not reduced");
	}
	return 1;
}

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = engine_create,
	.destroy = engine_destroy,
	.evaluate = engine_evaluate,
	.breakpoints = engine_breakpoints,
	.massChange = engine_massChange,
};

static const ssPluginDescriptor kDescriptor = {
	SS_DESCRIPTOR_INIT,
	.kind = SS_PLUGIN_FORCE,
	.name = "engine",
	.version = "1.0.0",
	.summary = "continuing-stage engine: nozzle data (eq 18), thrust build-up, mass flow",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 1,
	.model = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
