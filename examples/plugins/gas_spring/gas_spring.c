/*
 * gas_spring: pneumatic pistons between two stages, an out-of-tree stagesep plugin written
 * on stagesep/plugin_aux.h (the example of docs/plugins.md).
 *
 * Each copy is a cylinder fixed to body a with a piston of area A pushing on body b. The gas
 * (charge pressure p0, volume V0 at lock) expands adiabatically as the piston travels out by
 * the extension s (m, the relative axial displacement of the two attachment points since
 * t = 0):
 *     F(s) = p0 A (V0 / (V0 + A s))^gamma        0 <= s < stroke   (N)
 *     F(s) = 0                                    s >= stroke      (the piston is out)
 * in vacuum (no ambient pressure), with no friction and no gas mass. F acts along body a's x
 * axis: +F on body b, -F on body a, on one line (momentum conserved). The work of one piston
 * over its stroke L is
 *     W = p0 V0 / (gamma - 1) (1 - (V0 / (V0 + A L))^(gamma - 1)),
 * so n pistons separate two bodies at rest to the relative speed sqrt(2 n W / mu), with
 * mu = m1 m2 / (m1 + m2). The end of the stroke is a jump of the force: one event per copy.
 */
#include <math.h>
#include <stdlib.h>

#include "stagesep/plugin_aux.h"

enum { P_BODY_A, P_BODY_B, P_PRESSURE, P_AREA, P_VOLUME, P_GAMMA, P_STROKE, P_RADIUS, P_AZIMUTH, P_X_A, P_X_B, P_COUNT };

static const ssParamDef kParams[P_COUNT] = {
	[P_BODY_A] = SS_AUX_PARAM_BODY_A("Body the cylinders are fixed to (normally the lower stage)."),
	[P_BODY_B] = SS_AUX_PARAM_BODY_B("Body the pistons push on (normally the upper stage)."),
	[P_PRESSURE] = {.name = "pressure", .type = SS_PARAM_REAL, .unit = "Pa", .minValue = 0, .maxValue = HUGE_VAL,
	                .flags = SS_PARAM_REQUIRED | SS_PARAM_PER_COPY | SS_PARAM_MIN_EXCLUSIVE,
	                .doc = "Charge pressure p0 of each cylinder at lock (absolute), Pa."},
	[P_AREA] = {.name = "area", .type = SS_PARAM_REAL, .unit = "m^2", .minValue = 0, .maxValue = HUGE_VAL,
	            .flags = SS_PARAM_REQUIRED | SS_PARAM_PER_COPY | SS_PARAM_MIN_EXCLUSIVE,
	            .doc = "Piston area A, m^2."},
	[P_VOLUME] = {.name = "volume", .type = SS_PARAM_REAL, .unit = "m^3", .minValue = 0, .maxValue = HUGE_VAL,
	              .flags = SS_PARAM_REQUIRED | SS_PARAM_PER_COPY | SS_PARAM_MIN_EXCLUSIVE,
	              .doc = "Gas volume V0 of each cylinder at lock, m^3."},
	[P_GAMMA] = {.name = "gamma", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 1.4, .minValue = 1.0,
	             .maxValue = 1.67, .flags = SS_PARAM_PER_COPY | SS_PARAM_MIN_EXCLUSIVE,
	             .doc = "Ratio of specific heats of the gas (1.4: nitrogen, air), 1."},
	[P_STROKE] = {.name = "stroke", .type = SS_PARAM_REAL, .unit = "m", .minValue = 0, .maxValue = HUGE_VAL,
	              .flags = SS_PARAM_REQUIRED | SS_PARAM_PER_COPY | SS_PARAM_MIN_EXCLUSIVE,
	              .doc = "Piston stroke L, m: the force ends when the extension reaches it."},
	[P_RADIUS] = SS_AUX_PARAM_RADIUS("Radial distance of each cylinder from body_a's x axis, m."),
	[P_AZIMUTH] = SS_AUX_PARAM_AZIMUTH("Azimuth of each cylinder about body x, from body y towards body z, rad."),
	[P_X_A] = SS_AUX_PARAM_X_A("Axial station of the cylinder on body_a, body_a frame (from its CG), m."),
	[P_X_B] = SS_AUX_PARAM_X_B("Axial station of the piston's contact on body_b, body_b frame (from its CG), m."),
};

typedef struct Piston {
	double p0A, v0, area, gamma, stroke;
	double rA[3], rB[3]; /* attachment points, m, body a / body b frame */
} Piston;

typedef struct GasSpring {
	int n, a, b;
	Piston *c;
	const char **channelNames, **channelUnits, **stateNames;
} GasSpring;

static void gas_spring_destroy(void *instance)
{
	GasSpring *g = instance;
	if (!g) return;
	free(g->channelNames);
	free(g->channelUnits);
	free(g->stateNames);
	free(g->c);
	free(g);
}

static void *gas_spring_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info, char *err,
                               size_t errSize)
{
	(void)host;
	int a, b;
	if (ssAux_CheckConfig(cfg, P_COUNT, err, errSize) || ssAux_TwoBodies(cfg, P_BODY_A, P_BODY_B, &a, &b, err, errSize))
		return NULL;
	GasSpring *g = calloc(1, sizeof *g);
	if (!g) return ssAux_Refuse(err, errSize, "out of memory");
	int n = g->n = ssAux_Copies(cfg);
	g->a = a;
	g->b = b;
	g->c = calloc((size_t)n, sizeof *g->c);
	g->channelNames = ssAux_IndexedNames(n, (const char *const[]){"force", "extension"}, 2);
	g->channelUnits = ssAux_RepeatedUnits(n, (const char *const[]){"N", "m"}, 2);
	g->stateNames = ssAux_IndexedNames(n, (const char *const[]){"extension"}, 1);
	if (!g->c || !g->channelNames || !g->channelUnits || !g->stateNames) {
		gas_spring_destroy(g);
		return ssAux_Refuse(err, errSize, "out of memory");
	}
	for (int i = 0; i < n; ++i) {
		Piston *c = &g->c[i];
		c->area = cfg->real[P_AREA][i];
		c->p0A = cfg->real[P_PRESSURE][i] * c->area;
		c->v0 = cfg->real[P_VOLUME][i];
		c->gamma = cfg->real[P_GAMMA][i];
		c->stroke = cfg->real[P_STROKE][i];
		ssAux_RingPoint(cfg->real[P_X_A][i], cfg->real[P_RADIUS][i], cfg->real[P_AZIMUTH][i], c->rA);
		ssAux_RingPoint(cfg->real[P_X_B][i], cfg->real[P_RADIUS][i], cfg->real[P_AZIMUTH][i], c->rB);
	}
	info->stateCount = n;
	info->stateNames = g->stateNames;
	info->eventCount = n;
	info->channelCount = 2 * n;
	info->channelNames = g->channelNames;
	info->channelUnits = g->channelUnits;
	return g;
}

static void gas_spring_initialStates(void *instance, double *states)
{
	GasSpring *g = instance;
	for (int i = 0; i < g->n; ++i) states[i] = 0.0;
}

/* F(s) of one piston, N; zero once the piston is out (and if the gas volume would vanish) */
static double piston_force(const Piston *c, double s)
{
	double volume = c->v0 + c->area * s;
	if (s >= c->stroke || !(volume > 0)) return 0.0;
	return c->p0A * pow(c->v0 / volume, c->gamma);
}

static int gas_spring_evaluate(void *instance, const ssEvalContext *ctx)
{
	GasSpring *g = instance;
	const ssBodyState *ba = ssEval_Body(ctx, g->a), *bb = ssEval_Body(ctx, g->b);
	ssAuxAxis axis;
	ssAux_BodyXAxis(ba, &axis);
	for (int i = 0; i < g->n; ++i) {
		const Piston *c = &g->c[i];
		ssAuxPair pair;
		ssAux_PairPoints(ba, bb, c->rA, c->rB, &pair);
		ssAux_PairVelocities(ba, bb, c->rA, c->rB, &pair);
		double s = ctx->states[i];
		ctx->stateRates[i] = ssAux_ExtensionRate(&pair, &axis);
		double F = piston_force(c, s);
		if (F != 0.0) ssAux_AddPairForce(ctx, g->a, g->b, c->rA, &pair, axis.e, F);
		if (ctx->channels) {
			ctx->channels[2 * i] = F;
			ctx->channels[2 * i + 1] = s;
		}
	}
	return 0;
}

/* the end of the stroke, where the force drops to zero */
static void gas_spring_events(void *instance, const ssEvalContext *ctx, double *g)
{
	GasSpring *gs = instance;
	for (int i = 0; i < gs->n; ++i) g[i] = gs->c[i].stroke - ctx->states[i];
}

static ssEventAction gas_spring_onEvent(void *instance, int index, const ssEvalContext *ctx)
{
	(void)instance;
	(void)index;
	(void)ctx;
	return SS_EVENT_CONTINUE; /* the force law reads the extension; the event restarts the integrator */
}

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = gas_spring_create,
	.destroy = gas_spring_destroy,
	.evaluate = gas_spring_evaluate,
	.initialStates = gas_spring_initialStates,
	.events = gas_spring_events,
	.onEvent = gas_spring_onEvent,
};

static const ssPluginDescriptor kDescriptor = {
	SS_DESCRIPTOR_INIT,
	.kind = SS_PLUGIN_MECHANISM,
	.name = "gas_spring",
	.version = "1.0.0",
	.summary = "Pneumatic pistons between two stages: adiabatic expansion p0 A (V0 / (V0 + A s))^gamma over the stroke",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 16,
	.model = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
