/*
 * pyro_bolt: pyrotechnic bolts (separation nuts / thrusters) between two stages, paper eq 28
 * (PHYSICS.md 4).
 *
 * Bolt i fires at tf_i = t0_i + delay_i (s). Its force is the triangle of eq 28 with impulse
 * I_i (N s), rising linearly to the peak 2 I / duration at tf + rise and falling linearly to
 * zero at tf + duration:
 *     F = scale * (2 I / dur) (t - tf) / rise                 tf < t < tf + rise
 *     F = scale * (2 I / dur) (tf + dur - t) / (dur - rise)   tf + rise < t < tf + dur
 * so that its area is scale * I. In the paper's notation t0 = tf, t1 = tf + rise,
 * t2 = tf + duration: rise and duration are RELATIVE to the firing time, so a dispersed
 * ignition delay shifts the whole pulse without changing its shape.
 *
 * Location: the bolt sits at radius d, azimuth az about body a's x axis, at the axial
 * stations x_a (body a frame) and x_b (body b frame). Its force line is parallel to body a's
 * x axis and offset from the bolt axis by `offset` (m) in the direction at angle
 * `offset_angle` (rad) from the radial direction towards the tangential one (the direction of
 * increasing azimuth): the line passes through
 *     (x, d cos az + e cos(az + beta), d sin az + e sin(az + beta)).
 * The force pushes the bodies apart: +F e_a on body b, -F e_a on body a, both on that one
 * line (b's point is the point of the line level with b's station), so a pair is moment-free
 * overall and the bodies' total momentum and angular momentum are conserved, while each
 * body gets the moment r x F of its own force line.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stagesep/plugin.h"

enum {
	P_BODY_A,
	P_BODY_B,
	P_IMPULSE,
	P_T0,
	P_DELAY,
	P_RISE,
	P_DURATION,
	P_RADIUS,
	P_AZIMUTH,
	P_X_A,
	P_X_B,
	P_OFFSET,
	P_OFFSET_ANGLE,
	P_SCALE,
	P_COUNT
};

static const ssParamDef kParams[P_COUNT] = {
	[P_BODY_A] = {
		.name = "body_a", .type = SS_PARAM_BODY, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_REQUIRED | SS_PARAM_NO_DISPERSION,
		.doc = "Body pushed towards its -x (normally the lower stage); the force line is parallel to its x axis.",
	},
	[P_BODY_B] = {
		.name = "body_b", .type = SS_PARAM_BODY, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_REQUIRED | SS_PARAM_NO_DISPERSION,
		.doc = "Body pushed along body_a's +x (normally the upper stage).",
	},
	[P_IMPULSE] = {
		.name = "impulse", .type = SS_PARAM_REAL, .unit = "N s", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED | SS_PARAM_PER_COPY,
		.doc = "Impulse I of each bolt (area of its force triangle), N s.",
	},
	[P_T0] = {
		.name = "t0", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Firing command time of each bolt, s (simulation time).",
	},
	[P_DELAY] = {
		.name = "delay", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Ignition delay of each bolt added to t0, s (Table 2 disperses it by 1 ms).",
	},
	[P_RISE] = {
		.name = "rise", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED | SS_PARAM_PER_COPY,
		.doc = "Time from firing to the peak force (eq 28: t1 - t0), s; 0 <= rise <= duration.",
	},
	[P_DURATION] = {
		.name = "duration", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED | SS_PARAM_PER_COPY,
		.doc = "Total duration of the force pulse from firing (eq 28: t2 - t0), s; > 0.",
	},
	[P_RADIUS] = {
		.name = "radius", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Radial distance d of each bolt from body_a's x axis, m.",
	},
	[P_AZIMUTH] = {
		.name = "azimuth", .type = SS_PARAM_REAL, .unit = "rad", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_AZIMUTH,
		.doc = "Azimuth of each bolt about body x, from body y towards body z, rad.",
	},
	[P_X_A] = {
		.name = "x_a", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Axial station of the bolt on body_a, body_a frame (from its CG), m.",
	},
	[P_X_B] = {
		.name = "x_b", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Axial station of the bolt on body_b, body_b frame (from its CG), m.",
	},
	[P_OFFSET] = {
		.name = "offset", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Thrust-line offset e: lateral distance of the force line from the bolt axis, m "
		       "(Table 2: 0.1 mm).",
	},
	[P_OFFSET_ANGLE] = {
		.name = "offset_angle", .type = SS_PARAM_REAL, .unit = "rad", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Direction of the offset, rad from the outward radial direction towards increasing azimuth.",
	},
	[P_SCALE] = {
		.name = "force_scale", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 1, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Factor on the force (and impulse) of each bolt, 1: carries the force dispersion (Table 2: 4 %).",
	},
};

typedef struct ssBolt {
	double I, scale, tf, rise, dur;
	double rA[3], rB[3];
} ssBolt;

typedef struct ssPyro {
	int n, a, b;
	ssBolt *c;
	char **names;
	const char **chanNames;
	const char **chanUnits;
} ssPyro;

static void pyro_destroy(void *instance)
{
	ssPyro *p = instance;
	if (!p)
		return;
	if (p->names)
		for (int i = 0; i < p->n; ++i)
			free(p->names[i]);
	free(p->names);
	free(p->chanNames);
	free(p->chanUnits);
	free(p->c);
	free(p);
}

/** Force of bolt c at time t, N (eq 28, times relative to its firing time). */
static double bolt_force(const ssBolt *c, double t)
{
	double tau = t - c->tf;
	if (!(tau > 0.0) || !(tau < c->dur))
		return 0.0;
	double peak = c->scale * 2.0 * c->I / c->dur;
	if (tau < c->rise)
		return peak * tau / c->rise;
	return peak * (c->dur - tau) / (c->dur - c->rise);
}

static void *pyro_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info, char *err,
                         size_t errSize)
{
	(void)host;
	int n = cfg->copies > 0 ? cfg->copies : 1;
	int a = (int)cfg->real[P_BODY_A][0], b = (int)cfg->real[P_BODY_B][0];
	if (a < 0 || b < 0 || a >= cfg->bodyCount || b >= cfg->bodyCount) {
		snprintf(err, errSize, "body_a/body_b: body index out of range");
		return NULL;
	}
	if (a == b) {
		snprintf(err, errSize, "body_a and body_b must be two different bodies");
		return NULL;
	}
	ssPyro *p = calloc(1, sizeof *p);
	if (!p) {
		snprintf(err, errSize, "out of memory");
		return NULL;
	}
	p->n = n;
	p->a = a;
	p->b = b;
	p->c = calloc((size_t)n, sizeof *p->c);
	p->names = calloc((size_t)n, sizeof *p->names);
	p->chanNames = calloc((size_t)n, sizeof *p->chanNames);
	p->chanUnits = calloc((size_t)n, sizeof *p->chanUnits);
	if (!p->c || !p->names || !p->chanNames || !p->chanUnits) {
		pyro_destroy(p);
		snprintf(err, errSize, "out of memory");
		return NULL;
	}
	for (int i = 0; i < n; ++i) {
		ssBolt *c = &p->c[i];
		c->I = cfg->real[P_IMPULSE][i];
		c->scale = cfg->real[P_SCALE][i];
		c->tf = cfg->real[P_T0][i] + cfg->real[P_DELAY][i];
		c->rise = cfg->real[P_RISE][i];
		c->dur = cfg->real[P_DURATION][i];
		if (!isfinite(c->I) || c->I < 0 || !isfinite(c->scale) || c->scale < 0) {
			snprintf(err, errSize, "bolt %d: impulse %g N s and force_scale %g must be finite and >= 0", i,
			         c->I, c->scale);
			pyro_destroy(p);
			return NULL;
		}
		if (!isfinite(c->tf)) {
			snprintf(err, errSize, "bolt %d: t0 + delay is not finite", i);
			pyro_destroy(p);
			return NULL;
		}
		if (!(c->dur > 0) || !isfinite(c->dur) || !(c->rise >= 0) || c->rise > c->dur) {
			snprintf(err, errSize, "bolt %d: need 0 <= rise <= duration and duration > 0 (rise %g s, duration %g s)",
			         i, c->rise, c->dur);
			pyro_destroy(p);
			return NULL;
		}
		double d = cfg->real[P_RADIUS][i], az = cfg->real[P_AZIMUTH][i];
		double e = cfg->real[P_OFFSET][i], be = cfg->real[P_OFFSET_ANGLE][i];
		c->rA[0] = cfg->real[P_X_A][i];
		c->rB[0] = cfg->real[P_X_B][i];
		c->rA[1] = c->rB[1] = d * cos(az) + e * cos(az + be);
		c->rA[2] = c->rB[2] = d * sin(az) + e * sin(az + be);
		char buf[32];
		snprintf(buf, sizeof buf, "force_%d", i);
		p->names[i] = malloc(strlen(buf) + 1);
		if (!p->names[i]) {
			pyro_destroy(p);
			snprintf(err, errSize, "out of memory");
			return NULL;
		}
		memcpy(p->names[i], buf, strlen(buf) + 1);
		p->chanNames[i] = p->names[i];
		p->chanUnits[i] = "N";
	}
	info->stateCount = 0;
	info->stateNames = NULL;
	info->eventCount = 0;
	info->channelCount = n;
	info->channelNames = p->chanNames;
	info->channelUnits = p->chanUnits;
	info->constraintRows = 0;
	return p;
}

static double dot3(const double a[3], const double b[3])
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static int pyro_evaluate(void *instance, const ssEvalContext *ctx)
{
	ssPyro *p = instance;
	const ssBodyState *ba = &ctx->bodies[p->a], *bb = &ctx->bodies[p->b];
	double e[3] = {ba->dcm[0][0], ba->dcm[1][0], ba->dcm[2][0]};
	for (int i = 0; i < p->n; ++i) {
		const ssBolt *c = &p->c[i];
		double F = bolt_force(c, ctx->t);
		if (ctx->channels)
			ctx->channels[i] = F;
		if (F == 0.0)
			continue;
		double PA[3], PB[3], dP[3];
		ssBody_PointPosition(ba, c->rA, PA);
		ssBody_PointPosition(bb, c->rB, PB);
		for (int k = 0; k < 3; ++k)
			dP[k] = PB[k] - PA[k];
		double fE[3] = {F * e[0], F * e[1], F * e[2]};
		double mfE[3] = {-fE[0], -fE[1], -fE[2]};
		ssWrench_AddInertialForceAtPoint(&ctx->wrenches[p->a], ba, mfE, c->rA);
		double along = dot3(dP, e), qE[3], qB[3];
		for (int k = 0; k < 3; ++k)
			qE[k] = PA[k] + along * e[k] - bb->position[k];
		ssBody_ToBody(bb, qE, qB);
		ssWrench_AddInertialForceAtPoint(&ctx->wrenches[p->b], bb, fE, qB);
	}
	return 0;
}

static int pyro_breakpoints(void *instance, double *times, int capacity)
{
	ssPyro *p = instance;
	int k = 0;
	for (int i = 0; i < p->n; ++i) {
		const ssBolt *c = &p->c[i];
		double t[3] = {c->tf, c->tf + c->rise, c->tf + c->dur};
		for (int j = 0; j < 3 && k < capacity; ++j)
			times[k++] = t[j];
	}
	return k;
}

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = pyro_create,
	.destroy = pyro_destroy,
	.evaluate = pyro_evaluate,
	.breakpoints = pyro_breakpoints,
};

static const ssPluginDescriptor kDescriptor = {
	.abiVersion = SS_ABI_VERSION,
	.structSize = sizeof(ssPluginDescriptor),
	.kind = SS_PLUGIN_MECHANISM,
	.name = "pyro_bolt",
	.version = "1.0.0",
	.summary = "Pyrotechnic bolts: triangular force pulses of given impulse pushing two stages apart (eq 28)",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 64,
	.model = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
