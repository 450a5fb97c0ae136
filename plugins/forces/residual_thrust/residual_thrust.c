/*
 * residual_thrust: engine tail-off of the spent stage (paper section 2.3, PHYSICS.md 6).
 *
 * Thrust F(t) >= 0 (N), zero before t0:
 *   model exponential: F = scale F0 exp(-(t - t0) / tau)        t >= t0
 *   model table:       F = scale * table(t - t0), linear between rows, zero outside
 * along the unit vector `direction` of the body frame (default +x: the tail-off pushes the
 * spent stage forward, towards the upper stage), applied at `position` (body frame, m from
 * the CG; default the CG, so no moment).
 *
 * Mass flow (optional): with isp > 0 (s), mdot = F / (isp g0), g0 = 9.80665 m/s^2, and the
 * body loses the burnt mass M(t) = integral_t0^t mdot dt (computed exactly: F0 tau (1 -
 * exp(-(t - t0)/tau)) / (isp g0), or the exact area of the piecewise-linear table).
 * Assumption: the propellant burnt is distributed like the stage itself, so the inertia
 * tensor scales with the mass, I(t) = I0 m(t) / m0, i.e. each kilogram burnt removes I0/m0
 * (the squared radii of gyration); the CG does not move. I0/m0 comes from the body's mass
 * properties at t = 0 in ssInstanceConfig; it is exact when this plugin is the only one
 * changing that body's mass.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stagesep/plugin_aux.h"

#define SS_G0 9.80665

enum { P_BODY, P_MODEL, P_F0, P_T0, P_TAU, P_TABLE, P_DIRECTION, P_POSITION, P_ISP, P_SCALE, P_COUNT };

static const ssParamDef kParams[P_COUNT] = {
	[P_BODY] = SS_AUX_PARAM_BODY("The spent stage whose engine tails off."),
	[P_MODEL] = {
		.name = "model", .type = SS_PARAM_STRING, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "exponential | table (default: table when thrust_table is given, else exponential).",
		.defaultDoc = "table when thrust_table is given, else exponential",
	},
	[P_F0] = {
		.name = "f0", .type = SS_PARAM_REAL, .unit = "N", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Thrust at t0 of the exponential decay, N.",
		.defaultDoc = "none: required with model exponential",
	},
	[P_T0] = {
		.name = "t0", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Start of the tail-off (simulation time), s; no thrust before.",
	},
	[P_TAU] = {
		.name = "tau", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 1, .minValue = 1e-12, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Time constant of the exponential decay, s.",
	},
	[P_TABLE] = {
		.name = "thrust_table", .type = SS_PARAM_TABLE, .unit = "s;N", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "Tail-off curve: rows (t relative to t0, s; thrust, N).",
	},
	[P_DIRECTION] = {
		.name = "direction", .type = SS_PARAM_VECTOR3, .unit = "1", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Thrust direction in the body frame (normalised; default [1, 0, 0], forward).",
		.defaultDoc = "[1, 0, 0] (forward)",
	},
	[P_POSITION] = {
		.name = "position", .type = SS_PARAM_VECTOR3, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Point of application in the body frame, m from the CG (default the CG).",
	},
	[P_ISP] = {
		.name = "isp", .type = SS_PARAM_REAL, .unit = "s", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Specific impulse for the mass flow F / (isp g0), s; 0: the mass does not change.",
	},
	[P_SCALE] = {
		.name = "thrust_scale", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 1, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Factor on the thrust (for dispersion), 1.",
	},
};

static const char *const kChanNames[2] = {"thrust", "mass_flow"};
static const char *const kChanUnits[2] = {"N", "kg/s"};

typedef struct ssResidual {
	int body;
	int table;
	double f0, t0, tau, scale, isp;
	double dir[3], pos[3];
	int rows;
	double *tt, *tf, *cum; /* table times (relative), thrust, cumulative impulse at rows */
	int haveGyration;
	double gyration[6];    /* I0/m0: Ix, Iy, Iz, Ixy, Ixz, Iyz per kg, m^2 */
} ssResidual;

static void residual_thrust_destroy(void *instance)
{
	ssResidual *r = instance;
	if (!r)
		return;
	free(r->tt);
	free(r->tf);
	free(r->cum);
	free(r);
}

static int find_row(const ssResidual *r, double tau)
{
	int lo = 0, hi = r->rows - 1;
	while (hi - lo > 1) {
		int mid = (lo + hi) / 2;
		if (r->tt[mid] <= tau)
			lo = mid;
		else
			hi = mid;
	}
	return lo;
}

/** Thrust at t, N. */
static double residual_thrust(const ssResidual *r, double t)
{
	double tau = t - r->t0;
	if (!(tau >= 0))
		return 0.0;
	if (!r->table)
		return r->scale * r->f0 * exp(-tau / r->tau);
	if (tau < r->tt[0] || tau > r->tt[r->rows - 1])
		return 0.0;
	int i = find_row(r, tau);
	double w = (tau - r->tt[i]) / (r->tt[i + 1] - r->tt[i]);
	return r->scale * (r->tf[i] + w * (r->tf[i + 1] - r->tf[i]));
}

/** Impulse delivered from t0 to t, N s (exact for both models). */
static double residual_impulse(const ssResidual *r, double t)
{
	double tau = t - r->t0;
	if (!(tau > 0))
		return 0.0;
	if (!r->table)
		return r->scale * r->f0 * r->tau * -expm1(-tau / r->tau);
	if (tau <= r->tt[0])
		return 0.0;
	if (tau >= r->tt[r->rows - 1])
		return r->scale * r->cum[r->rows - 1];
	int i = find_row(r, tau);
	double dt = tau - r->tt[i];
	double slope = (r->tf[i + 1] - r->tf[i]) / (r->tt[i + 1] - r->tt[i]);
	return r->scale * (r->cum[i] + r->tf[i] * dt + 0.5 * slope * dt * dt);
}

static void *residual_thrust_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info, char *err,
                             size_t errSize)
{
	(void)host;
	int body;
	if (ssAux_CheckConfig(cfg, P_COUNT, err, errSize) || ssAux_OneBody(cfg, P_BODY, &body, err, errSize)) return NULL;
	const ssTable *tab = cfg->tables ? &cfg->tables[P_TABLE] : NULL;
	int haveTable = cfg->given[P_TABLE] && tab && tab->rows > 0;
	int table;
	if (cfg->given[P_MODEL] && cfg->text[P_MODEL]) {
		if (strcmp(cfg->text[P_MODEL], "exponential") == 0)
			table = 0;
		else if (strcmp(cfg->text[P_MODEL], "table") == 0)
			table = 1;
		else {
			snprintf(err, errSize, "model '%s': expected exponential or table", cfg->text[P_MODEL]);
			return NULL;
		}
	} else
		table = haveTable;
	if (table && !haveTable) {
		snprintf(err, errSize, "model table needs thrust_table (rows: t s, thrust N)");
		return NULL;
	}
	if (!table && haveTable) {
		snprintf(err, errSize, "thrust_table is given but model is exponential");
		return NULL;
	}
	ssResidual *r = calloc(1, sizeof *r);
	if (!r) {
		snprintf(err, errSize, "out of memory");
		return NULL;
	}
	r->body = body;
	r->table = table;
	r->f0 = cfg->real[P_F0][0];
	r->t0 = cfg->real[P_T0][0];
	r->tau = cfg->real[P_TAU][0];
	r->isp = cfg->real[P_ISP][0];
	r->scale = cfg->real[P_SCALE][0];
	if (!table && !cfg->given[P_F0]) {
		residual_thrust_destroy(r);
		snprintf(err, errSize, "model exponential needs f0 (N)");
		return NULL;
	}
	if (cfg->given[P_DIRECTION]) {
		double *d = r->dir;
		for (int k = 0; k < 3; ++k)
			d[k] = cfg->real[P_DIRECTION][k];
		double nrm = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
		if (!(nrm > 0) || !isfinite(nrm)) {
			residual_thrust_destroy(r);
			snprintf(err, errSize, "direction must be a nonzero finite vector");
			return NULL;
		}
		for (int k = 0; k < 3; ++k)
			d[k] /= nrm;
	} else {
		r->dir[0] = 1.0;
	}
	for (int k = 0; k < 3; ++k)
		r->pos[k] = cfg->real[P_POSITION][k];
	if (table) {
		if (tab->cols != 2 || tab->rows < 2) {
			residual_thrust_destroy(r);
			snprintf(err, errSize, "thrust_table: need at least 2 rows of 2 columns (t s, thrust N)");
			return NULL;
		}
		r->rows = tab->rows;
		r->tt = malloc((size_t)r->rows * sizeof(double));
		r->tf = malloc((size_t)r->rows * sizeof(double));
		r->cum = malloc((size_t)r->rows * sizeof(double));
		if (!r->tt || !r->tf || !r->cum) {
			residual_thrust_destroy(r);
			snprintf(err, errSize, "out of memory");
			return NULL;
		}
		for (int i = 0; i < r->rows; ++i) {
			r->tt[i] = tab->data[2 * i];
			r->tf[i] = tab->data[2 * i + 1];
			if (!isfinite(r->tt[i]) || !isfinite(r->tf[i]) || r->tf[i] < 0 || (i > 0 && !(r->tt[i] > r->tt[i - 1]))) {
				snprintf(err, errSize, "thrust_table row %d: need finite values, thrust >= 0, strictly increasing t",
				         i + 1);
				residual_thrust_destroy(r);
				return NULL;
			}
			r->cum[i] = i == 0 ? 0.0 : r->cum[i - 1] + 0.5 * (r->tf[i] + r->tf[i - 1]) * (r->tt[i] - r->tt[i - 1]);
		}
	}
	/* Values the table allows but that make the run hopeless, judged where the physics is
	 * known (shown by validate at this plugin's place in the scenario). A tail-off is over in
	 * seconds; a time constant of 10^6 s (11.6 days) is a unit slip (ms written as ks) or a
	 * placeholder, and the thrust then never decays within the run. */
	if (!table && r->tau > 1e6)
		ssAux_Warn(host, cfg,
		           "tau = %g s: a tail-off with a time constant beyond 1e6 s (11.6 days) does not decay during "
		           "any separation: the thrust stays at f0 for the whole run (a unit slip?)",
		           r->tau);
	if (r->isp > 0 && SS_CONFIG_HAS(cfg, bodyMass) && cfg->bodyMass && cfg->bodyMass[body] > 0) {
		/* the propellant of the whole tail-off, exactly: f0 tau (exponential) or the table's area */
		double burnt = r->scale * (table ? r->cum[r->rows - 1] : r->f0 * r->tau) / (r->isp * SS_G0);
		if (burnt >= cfg->bodyMass[body])
			ssAux_Warn(host, cfg,
			           "the tail-off burns %g kg of propellant in all (isp %g s), at least the stage's whole "
			           "mass %g kg: the run fails once the mass reaches zero",
			           burnt, r->isp, cfg->bodyMass[body]);
	}
	info->stateCount = 0;
	info->eventCount = 0;
	info->channelCount = 2;
	info->channelNames = kChanNames;
	info->channelUnits = kChanUnits;
	info->constraintRows = 0;
	if (r->isp > 0 && SS_CONFIG_HAS(cfg, bodyInertia) && cfg->bodyMass && cfg->bodyInertia &&
	    cfg->bodyMass[r->body] > 0) {
		for (int k = 0; k < 6; ++k) r->gyration[k] = cfg->bodyInertia[r->body][k] / cfg->bodyMass[r->body];
		r->haveGyration = 1;
	}
	return r;
}

static int residual_thrust_evaluate(void *instance, const ssEvalContext *ctx)
{
	ssResidual *r = instance;
	double F = residual_thrust(r, ctx->t);
	if (F != 0.0) {
		double f[3] = {F * r->dir[0], F * r->dir[1], F * r->dir[2]};
		ssWrench_AddForceAtPoint(&ctx->wrenches[r->body], f, r->pos);
	}
	if (ctx->channels) {
		ctx->channels[0] = F;
		ctx->channels[1] = r->isp > 0 ? F / (r->isp * SS_G0) : 0.0;
	}
	return 0;
}

static int residual_thrust_breakpoints(void *instance, double *times, int capacity)
{
	ssResidual *r = instance;
	int k = 0;
	if (!r->table) {
		if (capacity > 0)
			times[0] = r->t0;
		return 1;
	}
	/* every row; only the first `capacity` are written, the total is returned */
	for (int i = 0; i < r->rows; ++i, ++k)
		if (k < capacity) times[k] = r->t0 + r->tt[i];
	return k;
}

static int residual_thrust_massChange(void *instance, int body, double t, ssMassChange *out)
{
	ssResidual *r = instance;
	if (body != r->body || !(r->isp > 0))
		return 0;
	double c = 1.0 / (r->isp * SS_G0);
	double dm = -c * residual_impulse(r, t);
	double rate = -c * residual_thrust(r, t);
	memset(out, 0, sizeof *out);
	out->mass = dm;
	out->massRate = rate;
	if (r->haveGyration)
		for (int k = 0; k < 6; ++k) {
			out->inertia[k] = dm * r->gyration[k];
			out->inertiaRate[k] = rate * r->gyration[k];
		}
	return dm != 0.0 || rate != 0.0;
}

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = residual_thrust_create,
	.destroy = residual_thrust_destroy,
	.evaluate = residual_thrust_evaluate,
	.breakpoints = residual_thrust_breakpoints,
	.massChange = residual_thrust_massChange,
};

static const ssPluginDescriptor kDescriptor = {
	SS_DESCRIPTOR_INIT,
	.kind = SS_PLUGIN_FORCE,
	.name = "residual_thrust",
	.version = "1.0.0",
	.summary = "Engine tail-off of the spent stage: exponential decay or table, with optional mass flow",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 1,
	.model = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
