/*
 * spring: a set of compression springs between two stages (paper section 3, PHYSICS.md 4).
 *
 * Copy i sits at radius d_i and azimuth az_i about body a's x axis. Its foot is fixed on
 * body a at rA = (x_a, d cos az, d sin az) (body a frame, m) and it pushes on body b's plate
 * whose attachment point is rB = (x_b, d cos az, d sin az) (body b frame, m).
 *
 * Extension s_i (m): the relative axial displacement of the two attachment points along body
 * a's x axis since t = 0,
 *     s = (P_b - P_a) . e_a  -  its value at t = 0,
 * integrated as a continuous state of this instance (initial 0) with the exact rate
 *     s' = (V_Pb - V_Pa) . e_a + (P_b - P_a) . (omega_a x e_a)      (all in E),
 * so no initial geometry has to be known by the plugin.
 *
 * Force F_i = k_i (s0_i - s_i) while s_i < s0_i (the spring is still compressed), zero after.
 * It acts along e_a (body a's x axis): +F e_a on body b, -F e_a on body a. The force on a is
 * applied at its foot P_a; the force on b is applied at the point of b's plate that lies on
 * the spring's axis line (P_a + ((P_b - P_a) . e_a) e_a), which is b's attachment point
 * exactly as long as the two are aligned, and differs from it only by the small lateral
 * slip of the plate after tip-off. Applying both on one line makes the pair of forces
 * moment-free about any point, so the springs conserve the total linear AND angular momentum
 * of the two bodies, as internal forces must.
 *
 * The end of stroke (s = s0) is a kink of the force: one event per copy, g = s0 - s.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stagesep/plugin.h"

enum {
	P_BODY_A,
	P_BODY_B,
	P_STIFFNESS,
	P_STROKE,
	P_RADIUS,
	P_AZIMUTH,
	P_X_A,
	P_X_B,
	P_COUNT
};

static const ssParamDef kParams[P_COUNT] = {
	[P_BODY_A] = {
		.name = "body_a", .type = SS_PARAM_BODY, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_REQUIRED | SS_PARAM_NO_DISPERSION,
		.doc = "Body the springs are fixed to (normally the lower stage); it is pushed towards its -x.",
	},
	[P_BODY_B] = {
		.name = "body_b", .type = SS_PARAM_BODY, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_REQUIRED | SS_PARAM_NO_DISPERSION,
		.doc = "Body the springs push on (normally the upper stage); it is pushed along body_a's +x.",
	},
	[P_STIFFNESS] = {
		.name = "stiffness", .type = SS_PARAM_REAL, .unit = "N/m", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED | SS_PARAM_PER_COPY,
		.doc = "Spring rate k of each copy, N/m.",
	},
	[P_STROKE] = {
		.name = "stroke", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED | SS_PARAM_PER_COPY,
		.doc = "Free stroke s0 of each copy, m: its compression at lock; the force is k (s0 - s) "
		       "until the extension s reaches s0.",
	},
	[P_RADIUS] = {
		.name = "radius", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Radial distance d of each copy from the body x axis, m.",
	},
	[P_AZIMUTH] = {
		.name = "azimuth", .type = SS_PARAM_REAL, .unit = "rad", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_AZIMUTH,
		.doc = "Azimuth of each copy about body x, measured from body y towards body z, rad.",
	},
	[P_X_A] = {
		.name = "x_a", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Axial station of the spring foot on body_a, body_a frame (from its CG), m.",
	},
	[P_X_B] = {
		.name = "x_b", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Axial station of the attachment point on body_b, body_b frame (from its CG), m.",
	},
};

typedef struct ssSpringCopy {
	double k, s0;
	double rA[3], rB[3]; /* attachment points, m, in the frame of body a / body b */
} ssSpringCopy;

typedef struct ssSpring {
	int n;
	int a, b;
	ssSpringCopy *c;
	char **names;            /* 2n channel names, n state names */
	const char **chanNames;
	const char **chanUnits;
	const char **stateNames;
} ssSpring;

static void spring_destroy(void *instance)
{
	ssSpring *sp = instance;
	if (!sp)
		return;
	if (sp->names)
		for (int i = 0; i < 3 * sp->n; ++i)
			free(sp->names[i]);
	free(sp->names);
	free(sp->chanNames);
	free(sp->chanUnits);
	free(sp->stateNames);
	free(sp->c);
	free(sp);
}

static char *dup_indexed(const char *prefix, int i)
{
	char buf[64];
	snprintf(buf, sizeof buf, "%s_%d", prefix, i);
	size_t len = strlen(buf) + 1;
	char *s = malloc(len);
	if (s)
		memcpy(s, buf, len);
	return s;
}

static void *spring_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info,
                           char *err, size_t errSize)
{
	(void)host;
	int n = cfg->copies > 0 ? cfg->copies : 1;
	int a = (int)cfg->real[P_BODY_A][0], b = (int)cfg->real[P_BODY_B][0];
	if (a < 0 || b < 0 || a >= cfg->bodyCount || b >= cfg->bodyCount) {
		snprintf(err, errSize, "body_a/body_b: body index out of range");
		return NULL;
	}
	if (a == b) {
		snprintf(err, errSize, "body_a and body_b must be two different bodies (both are '%s')",
		         cfg->bodyNames ? cfg->bodyNames[a] : "?");
		return NULL;
	}
	ssSpring *sp = calloc(1, sizeof *sp);
	if (!sp) {
		snprintf(err, errSize, "out of memory");
		return NULL;
	}
	sp->n = n;
	sp->a = a;
	sp->b = b;
	sp->c = calloc((size_t)n, sizeof *sp->c);
	sp->names = calloc((size_t)(3 * n), sizeof *sp->names);
	sp->chanNames = calloc((size_t)(2 * n), sizeof *sp->chanNames);
	sp->chanUnits = calloc((size_t)(2 * n), sizeof *sp->chanUnits);
	sp->stateNames = calloc((size_t)n, sizeof *sp->stateNames);
	if (!sp->c || !sp->names || !sp->chanNames || !sp->chanUnits || !sp->stateNames) {
		spring_destroy(sp);
		snprintf(err, errSize, "out of memory");
		return NULL;
	}
	for (int i = 0; i < n; ++i) {
		ssSpringCopy *c = &sp->c[i];
		c->k = cfg->real[P_STIFFNESS][i];
		c->s0 = cfg->real[P_STROKE][i];
		double d = cfg->real[P_RADIUS][i], az = cfg->real[P_AZIMUTH][i];
		if (!(c->k >= 0) || !isfinite(c->k)) {
			snprintf(err, errSize, "stiffness[%d] = %g N/m: must be finite and >= 0", i, c->k);
			spring_destroy(sp);
			return NULL;
		}
		if (!(c->s0 > 0) || !isfinite(c->s0)) {
			snprintf(err, errSize, "stroke[%d] = %g m: must be finite and > 0", i, c->s0);
			spring_destroy(sp);
			return NULL;
		}
		c->rA[0] = cfg->real[P_X_A][i];
		c->rB[0] = cfg->real[P_X_B][i];
		c->rA[1] = c->rB[1] = d * cos(az);
		c->rA[2] = c->rB[2] = d * sin(az);
		sp->names[2 * i] = dup_indexed("force", i);
		sp->names[2 * i + 1] = dup_indexed("extension", i);
		sp->names[2 * n + i] = dup_indexed("extension", i);
		if (!sp->names[2 * i] || !sp->names[2 * i + 1] || !sp->names[2 * n + i]) {
			spring_destroy(sp);
			snprintf(err, errSize, "out of memory");
			return NULL;
		}
		sp->chanNames[2 * i] = sp->names[2 * i];
		sp->chanNames[2 * i + 1] = sp->names[2 * i + 1];
		sp->chanUnits[2 * i] = "N";
		sp->chanUnits[2 * i + 1] = "m";
		sp->stateNames[i] = sp->names[2 * n + i];
	}
	info->stateCount = n;
	info->stateNames = sp->stateNames;
	info->eventCount = n;
	info->channelCount = 2 * n;
	info->channelNames = sp->chanNames;
	info->channelUnits = sp->chanUnits;
	info->constraintRows = 0;
	return sp;
}

static void spring_initial(void *instance, double *states)
{
	ssSpring *sp = instance;
	for (int i = 0; i < sp->n; ++i)
		states[i] = 0.0;
}

static double dot3(const double a[3], const double b[3])
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static int spring_evaluate(void *instance, const ssEvalContext *ctx)
{
	ssSpring *sp = instance;
	const ssBodyState *ba = &ctx->bodies[sp->a], *bb = &ctx->bodies[sp->b];
	/* body a's x axis in E, and its time derivative omega_a x e (E) */
	double e[3] = {ba->dcm[0][0], ba->dcm[1][0], ba->dcm[2][0]};
	double wE[3];
	ssBody_ToInertial(ba, ba->rate, wE);
	double de[3] = {wE[1] * e[2] - wE[2] * e[1], wE[2] * e[0] - wE[0] * e[2], wE[0] * e[1] - wE[1] * e[0]};
	for (int i = 0; i < sp->n; ++i) {
		const ssSpringCopy *c = &sp->c[i];
		double PA[3], PB[3], VA[3], VB[3], dP[3], dV[3];
		ssBody_PointPosition(ba, c->rA, PA);
		ssBody_PointPosition(bb, c->rB, PB);
		ssBody_PointVelocity(ba, c->rA, VA);
		ssBody_PointVelocity(bb, c->rB, VB);
		for (int k = 0; k < 3; ++k) {
			dP[k] = PB[k] - PA[k];
			dV[k] = VB[k] - VA[k];
		}
		double s = ctx->states[i];
		ctx->stateRates[i] = dot3(dV, e) + dot3(dP, de);
		double F = s < c->s0 ? c->k * (c->s0 - s) : 0.0;
		if (F != 0.0) {
			double fE[3] = {F * e[0], F * e[1], F * e[2]};
			double mfE[3] = {-fE[0], -fE[1], -fE[2]};
			ssWrench_AddInertialForceAtPoint(&ctx->wrenches[sp->a], ba, mfE, c->rA);
			/* point of b's plate on the spring axis line, relative to b's CG, in b's frame */
			double along = dot3(dP, e), qE[3], qB[3];
			for (int k = 0; k < 3; ++k)
				qE[k] = PA[k] + along * e[k] - bb->position[k];
			ssBody_ToBody(bb, qE, qB);
			ssWrench_AddInertialForceAtPoint(&ctx->wrenches[sp->b], bb, fE, qB);
		}
		if (ctx->channels) {
			ctx->channels[2 * i] = F;
			ctx->channels[2 * i + 1] = s;
		}
	}
	return 0;
}

static void spring_events(void *instance, const ssEvalContext *ctx, double *g)
{
	ssSpring *sp = instance;
	for (int i = 0; i < sp->n; ++i)
		g[i] = sp->c[i].s0 - ctx->states[i];
}

static ssEventAction spring_on_event(void *instance, int index, const ssEvalContext *ctx)
{
	(void)instance;
	(void)index;
	(void)ctx;
	/* Nothing to switch: the force law already reads the extension. The event only makes
	 * the integrator restart on the kink of the force. */
	return SS_EVENT_CONTINUE;
}

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = spring_create,
	.destroy = spring_destroy,
	.evaluate = spring_evaluate,
	.initialStates = spring_initial,
	.events = spring_events,
	.onEvent = spring_on_event,
};

static const ssPluginDescriptor kDescriptor = {
	.abiVersion = SS_ABI_VERSION,
	.structSize = sizeof(ssPluginDescriptor),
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
