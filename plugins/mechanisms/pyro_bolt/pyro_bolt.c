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

#include "stagesep/plugin_aux.h"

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
	[P_BODY_A] = SS_AUX_PARAM_BODY_A("Body pushed towards its -x (normally the lower stage); the force line is parallel to its x axis."),
	[P_BODY_B] = SS_AUX_PARAM_BODY_B("Body pushed along body_a's +x (normally the upper stage)."),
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
		.flags = SS_PARAM_REQUIRED | SS_PARAM_PER_COPY | SS_PARAM_MIN_EXCLUSIVE,
		.doc = "Total duration of the force pulse from firing (eq 28: t2 - t0), s; > 0.",
	},
	[P_RADIUS] = SS_AUX_PARAM_RADIUS("Radial distance d of each bolt from body_a's x axis, m."),
	[P_AZIMUTH] = SS_AUX_PARAM_AZIMUTH("Azimuth of each bolt about body x, from body y towards body z, rad."),
	[P_X_A] = SS_AUX_PARAM_X_A("Axial station of the bolt on body_a, body_a frame (from its CG), m."),
	[P_X_B] = SS_AUX_PARAM_X_B("Axial station of the bolt on body_b, body_b frame (from its CG), m."),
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

typedef struct Bolt {
	double I, scale, tf, rise, dur;
	double rA[3], rB[3];
} Bolt;

typedef struct PyroBolt {
	int n, a, b;
	int sameTiming; /* every bolt has bolt 0's firing time and duration */
	Bolt *c;
	const char **channelNames, **channelUnits; /* one allocation each */
} PyroBolt;

static void pyro_bolt_destroy(void *instance)
{
	PyroBolt *p = instance;
	if (!p) return;
	free(p->channelNames);
	free(p->channelUnits);
	free(p->c);
	free(p);
}

/** Force of bolt c at time t, N (eq 28, times relative to its firing time). */
static double bolt_force(const Bolt *c, double t)
{
	double tau = t - c->tf;
	if (!(tau > 0.0) || !(tau < c->dur)) return 0.0;
	double peak = c->scale * 2.0 * c->I / c->dur;
	if (tau < c->rise) return peak * tau / c->rise;
	return peak * (c->dur - tau) / (c->dur - c->rise);
}

static void *pyro_bolt_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info, char *err,
                              size_t errSize)
{
	(void)host;
	int a, b;
	if (ssAux_CheckConfig(cfg, P_COUNT, err, errSize) || ssAux_TwoBodies(cfg, P_BODY_A, P_BODY_B, &a, &b, err, errSize))
		return NULL;
	PyroBolt *p = calloc(1, sizeof *p);
	if (!p) return ssAux_Refuse(err, errSize, "out of memory");
	int n = p->n = ssAux_Copies(cfg);
	p->a = a;
	p->b = b;
	p->c = calloc((size_t)n, sizeof *p->c);
	p->channelNames = ssAux_IndexedNames(n, (const char *const[]){"force"}, 1);
	p->channelUnits = ssAux_RepeatedUnits(n, (const char *const[]){"N"}, 1);
	if (!p->c || !p->channelNames || !p->channelUnits) {
		pyro_bolt_destroy(p);
		return ssAux_Refuse(err, errSize, "out of memory");
	}
	for (int i = 0; i < n; ++i) {
		Bolt *c = &p->c[i];
		c->I = cfg->real[P_IMPULSE][i];
		c->scale = cfg->real[P_SCALE][i];
		c->tf = cfg->real[P_T0][i] + cfg->real[P_DELAY][i];
		c->rise = cfg->real[P_RISE][i];
		c->dur = cfg->real[P_DURATION][i];
		/* the host checked each value against its row; what is left are sums and pairs */
		if (!isfinite(c->tf)) {
			pyro_bolt_destroy(p);
			return ssAux_Refuse(err, errSize, "bolt %d: t0 + delay is not finite", i);
		}
		if (c->rise > c->dur) {
			double rise = c->rise, dur = c->dur; /* c dies with p */
			pyro_bolt_destroy(p);
			return ssAux_Refuse(err, errSize, "bolt %d: need 0 <= rise <= duration (rise %g s, duration %g s)", i,
			                    rise, dur);
		}
		double d = cfg->real[P_RADIUS][i], az = cfg->real[P_AZIMUTH][i];
		double e = cfg->real[P_OFFSET][i], be = cfg->real[P_OFFSET_ANGLE][i];
		c->rA[0] = cfg->real[P_X_A][i];
		c->rB[0] = cfg->real[P_X_B][i];
		c->rA[1] = c->rB[1] = d * cos(az) + e * cos(az + be);
		c->rA[2] = c->rB[2] = d * sin(az) + e * sin(az + be);
	}
	p->sameTiming = 1;
	for (int i = 1; i < n; ++i) p->sameTiming &= p->c[i].tf == p->c[0].tf && p->c[i].dur == p->c[0].dur;
	info->channelCount = n;
	info->channelNames = p->channelNames;
	info->channelUnits = p->channelUnits;
	return p;
}

static int pyro_bolt_evaluate(void *instance, const ssEvalContext *ctx)
{
	PyroBolt *p = instance;
	if (p->sameTiming && !ctx->channels) { /* outside the common pulse (bolt_force's own test) all are 0 */
		double tau = ctx->t - p->c[0].tf;
		if (!(tau > 0.0) || !(tau < p->c[0].dur)) return 0;
	}
	const ssBodyState *ba = ssEval_Body(ctx, p->a), *bb = ssEval_Body(ctx, p->b);
	double e[3] = {ba->dcm[0][0], ba->dcm[1][0], ba->dcm[2][0]}; /* body a's x axis in E */
	for (int i = 0; i < p->n; ++i) {
		const Bolt *c = &p->c[i];
		double F = bolt_force(c, ctx->t);
		if (ctx->channels) ctx->channels[i] = F;
		if (F == 0.0) continue;
		ssAuxPair pair;
		ssAux_PairPoints(ba, bb, c->rA, c->rB, &pair);
		ssAux_AddPairForce(ctx, p->a, p->b, c->rA, &pair, e, F);
	}
	return 0;
}

/* the corners of every pulse: firing, peak, end */
static int pyro_bolt_breakpoints(void *instance, double *times, int capacity)
{
	PyroBolt *p = instance;
	int k = 0;
	for (int i = 0; i < p->n; ++i) {
		const Bolt *c = &p->c[i];
		double t[3] = {c->tf, c->tf + c->rise, c->tf + c->dur};
		for (int j = 0; j < 3; ++j, ++k)
			if (k < capacity) times[k] = t[j];
	}
	return k;
}

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = pyro_bolt_create,
	.destroy = pyro_bolt_destroy,
	.evaluate = pyro_bolt_evaluate,
	.breakpoints = pyro_bolt_breakpoints,
};

static const ssPluginDescriptor kDescriptor = {
	SS_DESCRIPTOR_INIT,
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
