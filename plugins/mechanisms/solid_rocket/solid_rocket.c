/*
 * solid_rocket: small solid motors on one stage (retro, ullage, rolling rockets), paper
 * eqs 22-27 (PHYSICS.md 4).
 *
 * Thrust law of copy i (T >= 0, N), either
 *  - the trapezoid of eqs 26-27 from the impulse I, the times t0 <= t1 <= t2 <= t3 (s) and
 *    the droop angle alpha (rad) of its top: the top falls by tan(alpha) newtons per second
 *    (the paper's angle on a plot with axes in N and s; `droop_rate` in N/s may be given
 *    instead), h from eq 27 so that the area is exactly I; or
 *  - a table thrust_table (rows: t [s] relative to ignition, thrust [N]), linear between
 *    rows, zero outside; when `impulse` is given the table is scaled so that its area equals
 *    it (per copy).
 * Every copy is shifted by its ignition delay `delay` (s): it burns over
 * [t0 + delay, t3 + delay] (trapezoid) or from t0 + delay on (table), and its thrust is
 * multiplied by `thrust_scale` (Table 2 thrust dispersion).
 *
 * Geometry (eqs 22-23): copy i sits at r = (L, d cos phi, d sin phi) in the body frame
 * (L = station, d = radius, phi = azimuth, from body y towards body z), plus the thrust-line
 * offset e in the direction phi + beta (beta = offset_angle, 0: radially outward). Its unit
 * thrust direction is
 *     radial cant plane:     u = (sx cos delta,  sin delta cos phi, sin delta sin phi)   (eq 22)
 *     tangential cant plane: u = (sx cos delta, -sin delta sin phi, sin delta cos phi)
 * with sx = +1 for direction "forward" and -1 for "aft" (eq 22 negated in x). So delta > 0
 * tilts the thrust radially outward (radial plane) or towards increasing azimuth (tangential
 * plane: a positive roll moment about +x, r x F . x = d T sin delta).
 *
 * Presets (`preset`) only change the defaults of the parameters the scenario leaves out:
 *   retro   - direction aft, cant plane radial  (on the lower stage: pushes it back)
 *   ullage  - direction forward, cant plane radial (on the upper stage: pushes it forward)
 *   rolling - cant plane tangential, cant pi/2 (pure tangential thrust), direction forward
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stagesep/plugin_aux.h"

enum {
	P_BODY,
	P_PRESET,
	P_IMPULSE,
	P_T0,
	P_T1,
	P_T2,
	P_T3,
	P_ALPHA,
	P_DROOP_RATE,
	P_TABLE,
	P_DELAY,
	P_STATION,
	P_RADIUS,
	P_AZIMUTH,
	P_CANT,
	P_CANT_PLANE,
	P_DIRECTION,
	P_SCALE,
	P_OFFSET,
	P_OFFSET_ANGLE,
	P_COUNT
};

static const ssParamDef kParams[P_COUNT] = {
	[P_BODY] = SS_AUX_PARAM_BODY("Body the motors are mounted on."),
	[P_PRESET] = {
		.name = "preset", .type = SS_PARAM_STRING, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "none | retro | ullage | rolling: defaults for direction, cant_plane and cant.",
		.defaultText = "none",
		.defaultDoc = "none",
	},
	[P_IMPULSE] = {
		.name = "impulse", .type = SS_PARAM_REAL, .unit = "N s", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Total impulse I of each motor, N s (area of the thrust curve; required for the trapezoid, "
		       "optional scale target for a table).",
		.defaultDoc = "none: required for the trapezoid; with thrust_table, the table's own area",
	},
	[P_T0] = {
		.name = "t0", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Ignition time (start of the thrust rise), s, before the ignition delay.",
	},
	[P_T1] = {
		.name = "t1", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "End of the thrust rise (trapezoid), s, absolute like t0.",
		.defaultDoc = "none: required for the trapezoid",
	},
	[P_T2] = {
		.name = "t2", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Start of the tail-off (trapezoid), s, absolute like t0.",
		.defaultDoc = "none: required for the trapezoid",
	},
	[P_T3] = {
		.name = "t3", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Burn-out (trapezoid), s, absolute like t0.",
		.defaultDoc = "none: required for the trapezoid",
	},
	[P_ALPHA] = {
		.name = "alpha", .type = SS_PARAM_REAL, .unit = "rad", .defaultValue = 0, .minValue = -1.5707963267948966, .maxValue = 1.5707963267948966,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Droop angle of the trapezoid top, rad: thrust falls by tan(alpha) N per s from t1 to t2 (eq 26).",
	},
	[P_DROOP_RATE] = {
		.name = "droop_rate", .type = SS_PARAM_REAL, .unit = "N/s", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Alternative to alpha: fall of the thrust per second from t1 to t2, N/s.",
	},
	[P_TABLE] = {
		.name = "thrust_table", .type = SS_PARAM_TABLE, .unit = "s;N", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "Thrust curve instead of the trapezoid: rows (t relative to ignition t0 + delay, s; thrust, N).",
	},
	[P_DELAY] = {
		.name = "delay", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Ignition delay of each motor, s, shifting its whole thrust curve (Table 2: 10 ms).",
	},
	[P_STATION] = {
		.name = "station", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Axial location L of the nozzle, body frame (from the CG, + forward), m (eq 23).",
	},
	[P_RADIUS] = SS_AUX_PARAM_RADIUS("Radial location d of the nozzle from the body x axis, m (eq 23)."),
	[P_AZIMUTH] = SS_AUX_PARAM_AZIMUTH("Azimuth phi about body x, from body y towards body z, rad (eq 22)."),
	[P_CANT] = {
		.name = "cant", .type = SS_PARAM_REAL, .unit = "rad", .defaultValue = 0, .minValue = -3.141592653589793, .maxValue = 3.141592653589793,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Cant angle delta of the thrust from the body x axis, rad (eq 22; preset rolling: pi/2).",
		.defaultDoc = "0 (pi/2 with preset rolling)",
	},
	[P_CANT_PLANE] = {
		.name = "cant_plane", .type = SS_PARAM_STRING, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "radial | tangential: the plane the cant tilts the thrust in (default from preset: radial).",
		.defaultDoc = "from the preset (radial)",
	},
	[P_DIRECTION] = {
		.name = "direction", .type = SS_PARAM_STRING, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "forward | aft: sign of the axial thrust component (aft: eq 22 negated in x; default from "
		       "preset: forward).",
		.defaultDoc = "from the preset (forward)",
	},
	[P_SCALE] = {
		.name = "thrust_scale", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 1, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Factor on the thrust (and impulse) of each motor, 1: carries the thrust dispersion.",
	},
	[P_OFFSET] = {
		.name = "offset", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Thrust-line offset e: lateral displacement of the thrust line, m (Table 2: 0.3 mm).",
	},
	[P_OFFSET_ANGLE] = {
		.name = "offset_angle", .type = SS_PARAM_REAL, .unit = "rad", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_PER_COPY,
		.doc = "Direction of the offset, rad from the outward radial direction towards increasing azimuth.",
	},
};

typedef struct ssMotor {
	double tig;           /* s: t0 + delay */
	double t[4];          /* trapezoid times (delay included), s */
	double h, slope;      /* trapezoid plateau start height (N) and droop (N/s) */
	double scale;         /* thrust_scale * table scale */
	double r[3], u[3];    /* location (m, B) and unit thrust direction (B) */
} ssMotor;

typedef struct ssRocket {
	int n, body;
	int useTable;
	int tableRows;
	double *tt, *tf;      /* table (owned copy) */
	ssMotor *c;
	char **names;
	const char **chanNames;
	const char **chanUnits;
} ssRocket;

static void solid_rocket_destroy(void *instance)
{
	ssRocket *p = instance;
	if (!p)
		return;
	if (p->names)
		for (int i = 0; i < p->n; ++i)
			free(p->names[i]);
	free(p->names);
	free(p->chanNames);
	free(p->chanUnits);
	free(p->c);
	free(p->tt);
	free(p->tf);
	free(p);
}

/** Unscaled thrust of motor c at time t, N. */
static double motor_thrust(const ssRocket *p, const ssMotor *c, double t)
{
	double T = 0.0;
	if (p->useTable) {
		double tau = t - c->tig;
		int n = p->tableRows;
		if (!(tau >= p->tt[0]) || !(tau <= p->tt[n - 1]))
			return 0.0;
		int lo = 0, hi = n - 1;
		while (hi - lo > 1) {
			int mid = (lo + hi) / 2;
			if (p->tt[mid] <= tau)
				lo = mid;
			else
				hi = mid;
		}
		double w = (tau - p->tt[lo]) / (p->tt[hi] - p->tt[lo]);
		T = p->tf[lo] + w * (p->tf[hi] - p->tf[lo]);
	} else {
		const double *x = c->t;
		if (!(t > x[0]) || !(t < x[3]))
			return 0.0;
		if (t < x[1])
			T = c->h * (t - x[0]) / (x[1] - x[0]);
		else if (t <= x[2])
			T = c->h - (t - x[1]) * c->slope;
		else
			T = (c->h - (x[2] - x[1]) * c->slope) * (x[3] - t) / (x[3] - x[2]);
	}
	return c->scale * T;
}

static void *fail(ssRocket *p, char *err, size_t errSize, const char *msg)
{
	if (msg)
		snprintf(err, errSize, "%s", msg);
	solid_rocket_destroy(p);
	return NULL;
}

static void *solid_rocket_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info, char *err,
                           size_t errSize)
{
	(void)host;
	char msg[256];
	int n = cfg->copies > 0 ? cfg->copies : 1;
	int body;
	if (ssAux_CheckConfig(cfg, P_COUNT, err, errSize) || ssAux_OneBody(cfg, P_BODY, &body, err, errSize)) return NULL;
	/* preset -> defaults of direction, cant plane and cant */
	const char *preset = cfg->text[P_PRESET] ? cfg->text[P_PRESET] : "none";
	double sx = 1.0, defCant = 0.0;
	int tangential = 0;
	if (strcmp(preset, "none") == 0 || strcmp(preset, "ullage") == 0) {
	} else if (strcmp(preset, "retro") == 0) {
		sx = -1.0;
	} else if (strcmp(preset, "rolling") == 0) {
		tangential = 1;
		defCant = 1.5707963267948966;
	} else {
		snprintf(err, errSize, "preset '%s': expected none, retro, ullage or rolling", preset);
		return NULL;
	}
	if (cfg->given[P_DIRECTION] && cfg->text[P_DIRECTION]) {
		const char *d = cfg->text[P_DIRECTION];
		if (strcmp(d, "forward") == 0)
			sx = 1.0;
		else if (strcmp(d, "aft") == 0)
			sx = -1.0;
		else {
			snprintf(err, errSize, "direction '%s': expected forward or aft", d);
			return NULL;
		}
	}
	if (cfg->given[P_CANT_PLANE] && cfg->text[P_CANT_PLANE]) {
		const char *d = cfg->text[P_CANT_PLANE];
		if (strcmp(d, "radial") == 0)
			tangential = 0;
		else if (strcmp(d, "tangential") == 0)
			tangential = 1;
		else {
			snprintf(err, errSize, "cant_plane '%s': expected radial or tangential", d);
			return NULL;
		}
	}

	ssRocket *p = calloc(1, sizeof *p);
	if (!p)
		return fail(NULL, err, errSize, "out of memory");
	p->n = n;
	p->body = body;
	p->c = calloc((size_t)n, sizeof *p->c);
	p->names = calloc((size_t)n, sizeof *p->names);
	p->chanNames = calloc((size_t)n, sizeof *p->chanNames);
	p->chanUnits = calloc((size_t)n, sizeof *p->chanUnits);
	if (!p->c || !p->names || !p->chanNames || !p->chanUnits)
		return fail(p, err, errSize, "out of memory");

	const ssTable *tab = cfg->tables ? &cfg->tables[P_TABLE] : NULL;
	p->useTable = cfg->given[P_TABLE] && tab && tab->rows > 0;
	double tableArea = 0.0;
	if (p->useTable) {
		if (cfg->given[P_T1] || cfg->given[P_T2] || cfg->given[P_T3] || cfg->given[P_ALPHA] ||
		    cfg->given[P_DROOP_RATE])
			return fail(p, err, errSize,
			            "thrust_table and the trapezoid parameters t1, t2, t3, alpha, droop_rate are exclusive");
		if (tab->cols != 2 || tab->rows < 2)
			return fail(p, err, errSize, "thrust_table: need at least 2 rows of 2 columns (t s, thrust N)");
		p->tableRows = tab->rows;
		p->tt = malloc((size_t)tab->rows * sizeof(double));
		p->tf = malloc((size_t)tab->rows * sizeof(double));
		if (!p->tt || !p->tf)
			return fail(p, err, errSize, "out of memory");
		for (int r = 0; r < tab->rows; ++r) {
			p->tt[r] = tab->data[2 * r];
			p->tf[r] = tab->data[2 * r + 1];
			if (!isfinite(p->tt[r]) || !isfinite(p->tf[r]) || p->tf[r] < 0) {
				snprintf(msg, sizeof msg, "thrust_table row %d: values must be finite, thrust >= 0", r + 1);
				return fail(p, err, errSize, msg);
			}
			if (r > 0 && !(p->tt[r] > p->tt[r - 1])) {
				snprintf(msg, sizeof msg, "thrust_table row %d: times must increase strictly", r + 1);
				return fail(p, err, errSize, msg);
			}
			if (r > 0)
				tableArea += 0.5 * (p->tf[r] + p->tf[r - 1]) * (p->tt[r] - p->tt[r - 1]);
		}
		if (cfg->given[P_IMPULSE] && !(tableArea > 0))
			return fail(p, err, errSize, "thrust_table has zero area: it cannot be scaled to the impulse");
	} else {
		if (!cfg->given[P_IMPULSE] || !cfg->given[P_T1] || !cfg->given[P_T2] || !cfg->given[P_T3])
			return fail(p, err, errSize,
			            "the trapezoid thrust law needs impulse, t1, t2 and t3 (or give a thrust_table)");
		if (cfg->given[P_ALPHA] && cfg->given[P_DROOP_RATE])
			return fail(p, err, errSize, "give alpha or droop_rate, not both");
	}

	for (int i = 0; i < n; ++i) {
		ssMotor *c = &p->c[i];
		double delay = cfg->real[P_DELAY][i];
		c->tig = cfg->real[P_T0][i] + delay;
		c->scale = cfg->real[P_SCALE][i];
		if (!isfinite(c->tig) || !isfinite(c->scale) || c->scale < 0) {
			snprintf(msg, sizeof msg, "motor %d: t0 + delay and thrust_scale must be finite (scale >= 0)", i);
			return fail(p, err, errSize, msg);
		}
		double I = cfg->real[P_IMPULSE][i];
		if (p->useTable) {
			if (cfg->given[P_IMPULSE])
				c->scale *= I / tableArea;
		} else {
			for (int k = 0; k < 4; ++k)
				c->t[k] = cfg->real[P_T0 + k][i] + delay;
			const double *x = c->t;
			if (!(x[0] <= x[1] && x[1] <= x[2] && x[2] <= x[3] && x[3] > x[0])) {
				snprintf(msg, sizeof msg, "motor %d: need t0 <= t1 <= t2 <= t3 and t3 > t0 (got %g, %g, %g, %g s)",
				         i, x[0], x[1], x[2], x[3]);
				return fail(p, err, errSize, msg);
			}
			c->slope = cfg->given[P_DROOP_RATE] ? cfg->real[P_DROOP_RATE][i] : tan(cfg->real[P_ALPHA][i]);
			double a = x[1] - x[0], b = x[2] - x[1], cc = x[3] - x[2];
			/* eq 27 */
			c->h = (I + 0.5 * b * b * c->slope + 0.5 * b * cc * c->slope) / (0.5 * a + b + 0.5 * cc);
			if (!(c->h >= 0) || !(c->h - b * c->slope >= 0) || !isfinite(c->h)) {
				snprintf(msg, sizeof msg,
				         "motor %d: the droop makes the thrust negative (plateau %g N to %g N): reduce alpha", i,
				         c->h, c->h - b * c->slope);
				return fail(p, err, errSize, msg);
			}
		}
		double L = cfg->real[P_STATION][i], d = cfg->real[P_RADIUS][i], phi = cfg->real[P_AZIMUTH][i];
		double e = cfg->real[P_OFFSET][i], be = cfg->real[P_OFFSET_ANGLE][i];
		double delta = cfg->given[P_CANT] ? cfg->real[P_CANT][i] : defCant;
		c->r[0] = L;
		c->r[1] = d * cos(phi) + e * cos(phi + be);
		c->r[2] = d * sin(phi) + e * sin(phi + be);
		c->u[0] = sx * cos(delta);
		if (tangential) {
			c->u[1] = -sin(delta) * sin(phi);
			c->u[2] = sin(delta) * cos(phi);
		} else {
			c->u[1] = sin(delta) * cos(phi);
			c->u[2] = sin(delta) * sin(phi);
		}
		char buf[32];
		snprintf(buf, sizeof buf, "thrust_%d", i);
		p->names[i] = malloc(strlen(buf) + 1);
		if (!p->names[i])
			return fail(p, err, errSize, "out of memory");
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

static int solid_rocket_evaluate(void *instance, const ssEvalContext *ctx)
{
	ssRocket *p = instance;
	for (int i = 0; i < p->n; ++i) {
		const ssMotor *c = &p->c[i];
		double T = motor_thrust(p, c, ctx->t);
		if (ctx->channels)
			ctx->channels[i] = T;
		if (T == 0.0)
			continue;
		double f[3] = {T * c->u[0], T * c->u[1], T * c->u[2]};
		ssWrench_AddForceAtPoint(&ctx->wrenches[p->body], f, c->r);
	}
	return 0;
}

static int solid_rocket_breakpoints(void *instance, double *times, int capacity)
{
	ssRocket *p = instance;
	int k = 0;
	for (int i = 0; i < p->n; ++i) {
		const ssMotor *c = &p->c[i];
		/* every corner; only the first `capacity` are written, the total is returned */
		if (p->useTable) {
			for (int r = 0; r < p->tableRows; ++r, ++k)
				if (k < capacity) times[k] = c->tig + p->tt[r];
		} else {
			for (int j = 0; j < 4; ++j, ++k)
				if (k < capacity) times[k] = c->t[j];
		}
	}
	return k;
}

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = solid_rocket_create,
	.destroy = solid_rocket_destroy,
	.evaluate = solid_rocket_evaluate,
	.breakpoints = solid_rocket_breakpoints,
};

static const ssPluginDescriptor kDescriptor = {
	SS_DESCRIPTOR_INIT,
	.kind = SS_PLUGIN_MECHANISM,
	.name = "solid_rocket",
	.version = "1.0.0",
	.summary = "Solid motors (retro, ullage, rolling): trapezoid thrust of given impulse or a table, canted (eqs 22-27)",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 64,
	.model = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
