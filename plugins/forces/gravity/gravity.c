/*
 * gravity: weight of every body (PHYSICS.md 6).
 *
 *   model uniform: F = m g at each body's CG, g a constant vector in the inertial frame E
 *                  (m/s^2). For the short events of stage separation.
 *   model central: F = -mu m r / |r|^3 at each body's CG, r = CG position - center (E, m),
 *                  mu the gravitational parameter (m^3/s^2). For long coasts where
 *                  re-contact is studied. The gravity-gradient torque is neglected: it is
 *                  of order 3 mu / |r|^3 (Iy - Ix) ~ 4e-6 s^-2 x 2e4 kg m^2 ~ 0.1 N m in low
 *                  orbit, far below the separation moments.
 * Both act at the CG, so they produce no moment about it.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stagesep/plugin_aux.h"

enum { P_MODEL, P_G, P_MU, P_CENTER, P_COUNT };

static const ssParamDef kParams[P_COUNT] = {
	[P_MODEL] = {
		.name = "model", .type = SS_PARAM_STRING, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "uniform | central: constant field g, or point mass mu at center.",
		.defaultText = "uniform",
	},
	[P_G] = {
		.name = "g", .type = SS_PARAM_VECTOR3, .unit = "m/s^2", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Uniform gravitational acceleration in the inertial frame E, m/s^2 (model uniform).",
	},
	[P_MU] = {
		.name = "mu", .type = SS_PARAM_REAL, .unit = "m^3/s^2", .defaultValue = 3.986004418e14, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Gravitational parameter of the attracting body, m^3/s^2 (model central; default Earth).",
	},
	[P_CENTER] = {
		.name = "center", .type = SS_PARAM_VECTOR3, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Position of the attracting centre in E, m (model central; required there).",
		.defaultDoc = "none: required with model central",
	},
};

typedef struct ssGravity {
	int central;
	double g[3], mu, c[3];
} ssGravity;

static void *gravity_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info, char *err,
                            size_t errSize)
{
	(void)host;
	if (ssAux_CheckConfig(cfg, P_COUNT, err, errSize)) return NULL;
	const char *model = cfg->text[P_MODEL] ? cfg->text[P_MODEL] : "uniform";
	int central;
	if (strcmp(model, "uniform") == 0)
		central = 0;
	else if (strcmp(model, "central") == 0)
		central = 1;
	else {
		snprintf(err, errSize, "model '%s': expected uniform or central", model);
		return NULL;
	}
	if (central && !cfg->given[P_CENTER]) {
		snprintf(err, errSize, "model central needs center: the position of the attracting centre in E, m "
		                       "(for Earth about 6.4e6 m below the vehicle)");
		return NULL;
	}
	if (central && cfg->given[P_G]) {
		snprintf(err, errSize, "g is for model uniform; model central uses mu and center");
		return NULL;
	}
	if (!central && (cfg->given[P_MU] || cfg->given[P_CENTER])) {
		snprintf(err, errSize, "mu and center are for model central; model uniform uses g");
		return NULL;
	}
	ssGravity *g = calloc(1, sizeof *g);
	if (!g) {
		snprintf(err, errSize, "out of memory");
		return NULL;
	}
	g->central = central;
	g->mu = cfg->real[P_MU][0];
	for (int k = 0; k < 3; ++k) {
		g->g[k] = cfg->real[P_G][k];
		g->c[k] = cfg->real[P_CENTER][k];
	}
	info->stateCount = 0;
	info->eventCount = 0;
	info->channelCount = 0;
	info->constraintRows = 0;
	return g;
}

static void gravity_destroy(void *instance) { free(instance); }

static int gravity_evaluate(void *instance, const ssEvalContext *ctx)
{
	const ssGravity *g = instance;
	for (int b = 0; b < ctx->bodyCount; ++b) {
		const ssBodyState *s = ssEval_Body(ctx, b);
		double fE[3];
		if (g->central) {
			double r[3] = {s->position[0] - g->c[0], s->position[1] - g->c[1], s->position[2] - g->c[2]};
			double r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
			if (!(r2 > 0))
				return 1; /* a body at the attracting centre: nothing sensible to do */
			double k = -g->mu * s->mass / (r2 * sqrt(r2));
			for (int i = 0; i < 3; ++i)
				fE[i] = k * r[i];
		} else {
			for (int i = 0; i < 3; ++i)
				fE[i] = s->mass * g->g[i];
		}
		double fB[3];
		ssBody_ToBody(s, fE, fB);
		ctx->wrenches[b].force[0] += fB[0];
		ctx->wrenches[b].force[1] += fB[1];
		ctx->wrenches[b].force[2] += fB[2];
	}
	return 0;
}

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = gravity_create,
	.destroy = gravity_destroy,
	.evaluate = gravity_evaluate,
};

static const ssPluginDescriptor kDescriptor = {
	SS_DESCRIPTOR_INIT,
	.kind = SS_PLUGIN_FORCE,
	.name = "gravity",
	.version = "1.0.0",
	.summary = "Gravity on every body: uniform field g or central point mass mu",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 1,
	.model = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
