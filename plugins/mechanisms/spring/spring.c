/*
 * spring: a set of compression springs between two stages (paper section 3, PHYSICS.md 4).
 *
 * Copy i sits at radius d_i and azimuth az_i about body a's x axis. Its foot is fixed on
 * body a at rA = (x_a, d cos az, d sin az) (body a frame, m) and it pushes on body b's plate
 * whose attachment point is rB = (x_b, d cos az, d sin az) (body b frame, m).
 *
 * Extension s_i (m): the relative axial displacement of the two attachment points along body
 * a's x axis since t = 0, integrated as a continuous state from 0 with the exact rate
 *     s' = (V_Pb - V_Pa) . e_a + (P_b - P_a) . (omega_a x e_a)      (all in E),
 * so no initial geometry has to be known by the plugin (ssAux_ExtensionRate).
 *
 * Force F_i = k_i (s0_i - s_i) while s_i < s0_i (the spring is still compressed), zero after.
 * It acts along e_a: +F e_a on body b, -F e_a on body a, both on one line through the foot
 * (ssAux_AddPairForce), so the springs conserve the total linear AND angular momentum of
 * the two bodies, as internal forces must.
 *
 * The end of stroke (s = s0) is a kink of the force: one event per copy, g = s0 - s.
 */
#include <math.h>
#include <stdlib.h>

#include "stagesep/plugin_aux.h"

enum { P_BODY_A, P_BODY_B, P_STIFFNESS, P_STROKE, P_RADIUS, P_AZIMUTH, P_X_A, P_X_B, P_COUNT };

static const ssParamDef kParams[P_COUNT] = {
	[P_BODY_A] = SS_AUX_PARAM_BODY_A("Body the springs are fixed to (normally the lower stage); it is pushed "
	                                 "towards its -x."),
	[P_BODY_B] = SS_AUX_PARAM_BODY_B("Body the springs push on (normally the upper stage); it is pushed along "
	                                 "body_a's +x."),
	[P_STIFFNESS] = {.name = "stiffness", .type = SS_PARAM_REAL, .unit = "N/m", .minValue = 0, .maxValue = HUGE_VAL,
	                 .flags = SS_PARAM_REQUIRED | SS_PARAM_PER_COPY, .doc = "Spring rate k of each copy, N/m."},
	[P_STROKE] = {.name = "stroke", .type = SS_PARAM_REAL, .unit = "m", .minValue = 0, .maxValue = HUGE_VAL,
	              .flags = SS_PARAM_REQUIRED | SS_PARAM_PER_COPY | SS_PARAM_MIN_EXCLUSIVE,
	              .doc = "Free stroke s0 of each copy, m: its compression at lock; the force is k (s0 - s) "
	                     "until the extension s reaches s0."},
	[P_RADIUS] = SS_AUX_PARAM_RADIUS("Radial distance d of each copy from the body x axis, m."),
	[P_AZIMUTH] = SS_AUX_PARAM_AZIMUTH("Azimuth of each copy about body x, measured from body y towards body z, rad."),
	[P_X_A] = SS_AUX_PARAM_X_A("Axial station of the spring foot on body_a, body_a frame (from its CG), m."),
	[P_X_B] = SS_AUX_PARAM_X_B("Axial station of the attachment point on body_b, body_b frame (from its CG), m."),
};

typedef struct SpringCopy {
	double k, s0;
	double rA[3], rB[3]; /* attachment points, m, in the frame of body a / body b */
} SpringCopy;

typedef struct Spring {
	int n, a, b;
	SpringCopy *c;
	const char **channelNames, **channelUnits, **stateNames; /* one allocation each */
} Spring;

static void spring_destroy(void *instance)
{
	Spring *sp = instance;
	if (!sp) return;
	free(sp->channelNames);
	free(sp->channelUnits);
	free(sp->stateNames);
	free(sp->c);
	free(sp);
}

static void *spring_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info, char *err,
                           size_t errSize)
{
	(void)host;
	int a, b;
	if (ssAux_CheckConfig(cfg, P_COUNT, err, errSize) || ssAux_TwoBodies(cfg, P_BODY_A, P_BODY_B, &a, &b, err, errSize))
		return NULL;
	Spring *sp = calloc(1, sizeof *sp);
	if (!sp) return ssAux_Refuse(err, errSize, "out of memory");
	int n = sp->n = ssAux_Copies(cfg);
	sp->a = a;
	sp->b = b;
	sp->c = calloc((size_t)n, sizeof *sp->c);
	sp->channelNames = ssAux_IndexedNames(n, (const char *const[]){"force", "extension"}, 2);
	sp->channelUnits = ssAux_RepeatedUnits(n, (const char *const[]){"N", "m"}, 2);
	sp->stateNames = ssAux_IndexedNames(n, (const char *const[]){"extension"}, 1);
	if (!sp->c || !sp->channelNames || !sp->channelUnits || !sp->stateNames) {
		spring_destroy(sp);
		return ssAux_Refuse(err, errSize, "out of memory");
	}
	for (int i = 0; i < n; ++i) {
		SpringCopy *c = &sp->c[i];
		c->k = cfg->real[P_STIFFNESS][i];
		c->s0 = cfg->real[P_STROKE][i];
		ssAux_RingPoint(cfg->real[P_X_A][i], cfg->real[P_RADIUS][i], cfg->real[P_AZIMUTH][i], c->rA);
		ssAux_RingPoint(cfg->real[P_X_B][i], cfg->real[P_RADIUS][i], cfg->real[P_AZIMUTH][i], c->rB);
	}
	info->stateCount = n;
	info->stateNames = sp->stateNames;
	info->eventCount = n;
	info->channelCount = 2 * n;
	info->channelNames = sp->channelNames;
	info->channelUnits = sp->channelUnits;
	return sp;
}

static void spring_initialStates(void *instance, double *states)
{
	Spring *sp = instance;
	for (int i = 0; i < sp->n; ++i) states[i] = 0.0;
}

static int spring_evaluate(void *instance, const ssEvalContext *ctx)
{
	Spring *sp = instance;
	const ssBodyState *ba = ssEval_Body(ctx, sp->a), *bb = ssEval_Body(ctx, sp->b);
	ssAuxAxis axis;
	ssAux_BodyXAxis(ba, &axis);
	for (int i = 0; i < sp->n; ++i) {
		const SpringCopy *c = &sp->c[i];
		ssAuxPair pair;
		ssAux_PairPoints(ba, bb, c->rA, c->rB, &pair);
		ssAux_PairVelocities(ba, bb, c->rA, c->rB, &pair);
		double s = ctx->states[i];
		ctx->stateRates[i] = ssAux_ExtensionRate(&pair, &axis);
		double F = s < c->s0 ? c->k * (c->s0 - s) : 0.0;
		if (F != 0.0) ssAux_AddPairForce(ctx, sp->a, sp->b, c->rA, &pair, axis.e, F);
		if (ctx->channels) {
			ctx->channels[2 * i] = F;
			ctx->channels[2 * i + 1] = s;
		}
	}
	return 0;
}

static void spring_events(void *instance, const ssEvalContext *ctx, double *g)
{
	Spring *sp = instance;
	for (int i = 0; i < sp->n; ++i) g[i] = sp->c[i].s0 - ctx->states[i];
}

/* Nothing to switch: the force law already reads the extension. The event only makes the
 * integrator restart on the kink of the force. */
static ssEventAction spring_onEvent(void *instance, int index, const ssEvalContext *ctx)
{
	(void)instance;
	(void)index;
	(void)ctx;
	return SS_EVENT_CONTINUE;
}

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = spring_create,
	.destroy = spring_destroy,
	.evaluate = spring_evaluate,
	.initialStates = spring_initialStates,
	.events = spring_events,
	.onEvent = spring_onEvent,
};

static const ssPluginDescriptor kDescriptor = {
	SS_DESCRIPTOR_INIT,
	.kind = SS_PLUGIN_MECHANISM,
	.name = "spring",
	.version = "1.0.0",
	.summary = "Compression springs between two stages, force k (s0 - s) until the end of stroke",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 64,
	.model = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
