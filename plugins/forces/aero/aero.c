/*
 * aero: aerodynamic force and moment on one body (issue 15; docs/aerodynamics.md).
 *
 * Flight condition. The body's velocity relative to the air, in E, and its altitude are
 *   follow_motion true (default):  V_a = velocity + v_E - wind,  h = altitude + up . (r_E + velocity t)
 *   follow_motion false:           V_a = velocity - wind,        h = altitude
 * where r_E, v_E are the body's CG position and velocity in E, `velocity` is the velocity
 * of the frame E relative to the Earth (the vehicle's flight velocity when E moves with the
 * vehicle, as in the separation examples; 0 when E is Earth-fixed), `wind` the velocity of
 * the air relative to the Earth and `up` the local vertical in E. The US Standard
 * Atmosphere 1976 (atmosphere.h) gives rho, p, T and the speed of sound a at h.
 *
 * Air data (body axes): (u, v, w) = C^T V_a, V = |V_a|, alpha = atan2(w, u),
 * beta = asin(v / V), Mach = V / a, q = rho V^2 / 2.
 *
 * Static coefficients in body axes (CA axial, positive aft; CY side, +y; CN normal,
 * positive towards -z; Cl, Cm, Cn about x, y, z at the moment reference point):
 *   C = coefficient_scale * (constants + table(Mach, alpha, beta) + increments(dx, dr, az))
 *   F_B = q S (-CA, CY, -CN),  M_ref = q S (b Cl, c Cm, b Cn),  M_CG = M_ref + r_ref x F_B
 * with S = ref_area, b = ref_span, c = ref_chord (both default ref_length).
 * Damping derivatives on the body rate relative to the air mass, w_rel = w_B - C^T air_rotation:
 *   L = q S b Clp (p_rel b / 2V) = rho V S b^2 Clp p_rel / 4, M likewise with c^2 Cmq q_rel,
 *   N with b^2 Cnr r_rel (the second form has no 1/V: finite at V = 0, where it vanishes).
 *
 * Proximity increments: the position of the point proximity_other_point of body
 * proximity_body relative to this body's point proximity_point, in this body's axes,
 * d_B = C^T (p_other - p_this): axial offset dx = d_B.x, radial offset dr = |(d_B.y, d_B.z)|,
 * azimuth az = atan2(d_B.z, d_B.y) (from body y towards z, docs/mechanisms.md), taken modulo
 * 2 pi into the table's azimuth range (so tables over [0, 360) or (-180, 180] deg both work).
 *
 * Tables are full grids interpolated multilinearly (grid.h); outside a table the run stops
 * with a message unless clamp is true (then the edge value is held).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stagesep/plugin_aux.h"
#include "atmosphere.h"
#include "grid.h"

enum {
	P_BODY,
	P_REF_AREA,
	P_REF_LENGTH,
	P_REF_SPAN,
	P_REF_CHORD,
	P_MOMENT_REF,
	P_C_AXIAL,
	P_C_SIDE,
	P_C_NORMAL,
	P_C_ROLL,
	P_C_PITCH,
	P_C_YAW,
	P_TABLE,
	P_SCALE,
	P_CLP,
	P_CMQ,
	P_CNR,
	P_CLAMP,
	P_ALTITUDE,
	P_UP,
	P_VELOCITY,
	P_WIND,
	P_FOLLOW,
	P_AIR_ROTATION,
	P_PROX_BODY,
	P_PROX_TABLE,
	P_PROX_POINT,
	P_PROX_OTHER_POINT,
	P_COUNT
};

#define COEF_UNITS "1;1;1;1;1;1"
static const ssParamDef kParams[P_COUNT] = {
	[P_BODY] = SS_AUX_PARAM_BODY("The body the air acts on."),
	[P_REF_AREA] = {
		.name = "ref_area", .type = SS_PARAM_REAL, .unit = "m^2", .defaultValue = 0, .minValue = 1e-12, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED,
		.doc = "Reference area S of the coefficients, m^2.",
	},
	[P_REF_LENGTH] = {
		.name = "ref_length", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = 1e-12, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED,
		.doc = "Reference length of the moment coefficients, m (span and chord unless given).",
	},
	[P_REF_SPAN] = {
		.name = "ref_span", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		/* omitted or 0: ref_length (create), which --describe must say instead of "0" */
		.defaultDoc = "ref_length (0 also means ref_length)",
		.doc = "Reference length b of the roll and yaw moments (Cl, Cn, Clp, Cnr), m; omitted or 0: ref_length.",
	},
	[P_REF_CHORD] = {
		.name = "ref_chord", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		/* omitted or 0: ref_length (create), which --describe must say instead of "0" */
		.defaultDoc = "ref_length (0 also means ref_length)",
		.doc = "Reference length c of the pitch moment (Cm, Cmq), m; omitted or 0: ref_length.",
	},
	[P_MOMENT_REF] = {
		.name = "moment_ref", .type = SS_PARAM_VECTOR3, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Moment reference point of the coefficients, m, body frame from the CG (default the CG).",
	},
	[P_C_AXIAL] = {
		.name = "c_axial", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Constant axial force coefficient CA (positive aft, along -x), added to the table.",
	},
	[P_C_SIDE] = {
		.name = "c_side", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Constant side force coefficient CY (along +y), added to the table.",
	},
	[P_C_NORMAL] = {
		.name = "c_normal", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Constant normal force coefficient CN (along -z), added to the table.",
	},
	[P_C_ROLL] = {
		.name = "c_roll", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Constant rolling moment coefficient Cl (about +x, length ref_span), added to the table.",
	},
	[P_C_PITCH] = {
		.name = "c_pitch", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Constant pitching moment coefficient Cm (about +y, length ref_chord), added to the table.",
	},
	[P_C_YAW] = {
		.name = "c_yaw", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Constant yawing moment coefficient Cn (about +z, length ref_span), added to the table.",
	},
	[P_TABLE] = {
		.name = "coefficients", .type = SS_PARAM_TABLE, .unit = "1;rad;rad;" COEF_UNITS, .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "Static coefficients on a full grid: rows (Mach, alpha rad, beta rad, CA, CY, CN, Cl, Cm, Cn); "
		       "a variable with one value is one they do not depend on.",
	},
	[P_SCALE] = {
		.name = "coefficient_scale", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 1, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Factor on every static coefficient and increment (for dispersion), 1.",
	},
	[P_CLP] = {
		.name = "clp", .type = SS_PARAM_REAL, .unit = "1/rad", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Roll damping derivative Clp, per rad of p b / (2V).",
	},
	[P_CMQ] = {
		.name = "cmq", .type = SS_PARAM_REAL, .unit = "1/rad", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Pitch damping derivative Cmq, per rad of q c / (2V).",
	},
	[P_CNR] = {
		.name = "cnr", .type = SS_PARAM_REAL, .unit = "1/rad", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Yaw damping derivative Cnr, per rad of r b / (2V).",
	},
	[P_CLAMP] = {
		.name = "clamp", .type = SS_PARAM_BOOL, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 1,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "Hold the edge values outside a table instead of stopping the run.",
	},
	[P_ALTITUDE] = {
		.name = "altitude", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = SS_ATM_ZMIN, .maxValue = SS_ATM_ZMAX,
		.flags = SS_PARAM_REQUIRED,
		.doc = "Geometric altitude of the origin of E at t = 0, m (US 1976 atmosphere, -5 to 86 km).",
	},
	[P_UP] = {
		.name = "up", .type = SS_PARAM_VECTOR3, .unit = "1", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "Local vertical (up) in E, normalised; default [0, 0, -1] (E z down, as NED).",
	},
	[P_VELOCITY] = {
		.name = "velocity", .type = SS_PARAM_VECTOR3, .unit = "m/s", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Velocity of the frame E relative to the Earth, in E, m/s: the flight velocity when E moves "
		       "with the vehicle (default 0: E Earth-fixed).",
	},
	[P_WIND] = {
		.name = "wind", .type = SS_PARAM_VECTOR3, .unit = "m/s", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Velocity of the air relative to the Earth, in E, m/s.",
	},
	[P_FOLLOW] = {
		.name = "follow_motion", .type = SS_PARAM_BOOL, .unit = "1", .defaultValue = 1, .minValue = 0, .maxValue = 1,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "true: the body's own position and velocity in E change its altitude and airspeed; false: the "
		       "flight condition (altitude, velocity - wind) is held.",
	},
	[P_AIR_ROTATION] = {
		.name = "air_rotation", .type = SS_PARAM_VECTOR3, .unit = "rad/s", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Angular velocity of the air mass in E, rad/s (the Earth's rotation when E is an Earth-fixed "
		       "frame taken as inertial): the damping acts on the rate relative to it.",
	},
	[P_PROX_BODY] = {
		.name = "proximity_body", .type = SS_PARAM_BODY, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "The other body whose relative position the proximity increments depend on.",
	},
	[P_PROX_TABLE] = {
		.name = "proximity_increments", .type = SS_PARAM_TABLE, .unit = "m;m;rad;" COEF_UNITS, .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "Coefficient increments on a full grid: rows (axial offset dx m, radial offset dr m, azimuth "
		       "rad, dCA, dCY, dCN, dCl, dCm, dCn) of proximity_body relative to this body, in its axes.",
	},
	[P_PROX_POINT] = {
		.name = "proximity_point", .type = SS_PARAM_VECTOR3, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Point of this body the offsets are measured from, m, body frame from the CG (default CG).",
	},
	[P_PROX_OTHER_POINT] = {
		.name = "proximity_other_point", .type = SS_PARAM_VECTOR3, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Point of proximity_body whose offset is taken, m, its body frame from its CG (default "
		       "CG).",
	},
};

enum { CH_MACH, CH_Q, CH_ALPHA, CH_BETA, CH_ALT, CH_SPEED, CH_RHO, CH_DX, CH_DR, CH_AZ, CH_COUNT };
static const char *const kChanNames[CH_COUNT] = {"mach",     "dynamic_pressure", "alpha",           "beta",
                                                 "altitude", "airspeed",         "density",         "proximity_dx",
                                                 "proximity_dr", "proximity_azimuth"};
static const char *const kChanUnits[CH_COUNT] = {"1", "Pa", "rad", "rad", "m", "m/s", "kg/m^3", "m", "m", "rad"};

static const char *const kCoefNames[3] = {"Mach", "alpha", "beta"};
static const char *const kProxNames[3] = {"axial offset", "radial offset", "azimuth"};

typedef struct ssAero {
	const ssHost *host;
	const char *name;
	int body;
	double S, b, c, mref[3];
	double c0[6];
	int haveTable;
	ssGrid table;
	double scale;
	double clp, cmq, cnr;
	int clamp;
	double alt0, up[3], vFrame[3], wind[3], airRot[3];
	int follow;
	int proxBody;
	ssGrid prox;
	double proxPoint[3], proxOther[3];
} ssAero;

static void aero_destroy(void *instance)
{
	ssAero *a = instance;
	if (!a) return;
	ssGrid_Free(&a->table);
	ssGrid_Free(&a->prox);
	free(a);
}

static void *aero_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info, char *err,
                         size_t errSize)
{
	int body;
	if (ssAux_CheckConfig(cfg, P_COUNT, err, errSize) || ssAux_OneBody(cfg, P_BODY, &body, err, errSize)) return NULL;
	ssAero *a = calloc(1, sizeof *a);
	if (!a) {
		snprintf(err, errSize, "out of memory");
		return NULL;
	}
	a->host = host;
	a->name = cfg->instanceName;
	a->body = body;
	a->S = cfg->real[P_REF_AREA][0];
	double len = cfg->real[P_REF_LENGTH][0];
	/* 0 (the descriptor's default) or omitted: ref_length */
	a->b = cfg->given[P_REF_SPAN] && cfg->real[P_REF_SPAN][0] > 0 ? cfg->real[P_REF_SPAN][0] : len;
	a->c = cfg->given[P_REF_CHORD] && cfg->real[P_REF_CHORD][0] > 0 ? cfg->real[P_REF_CHORD][0] : len;
	for (int k = 0; k < 3; ++k) {
		a->mref[k] = cfg->real[P_MOMENT_REF][k];
		a->vFrame[k] = cfg->real[P_VELOCITY][k];
		a->wind[k] = cfg->real[P_WIND][k];
		a->airRot[k] = cfg->real[P_AIR_ROTATION][k];
		a->proxPoint[k] = cfg->real[P_PROX_POINT][k];
		a->proxOther[k] = cfg->real[P_PROX_OTHER_POINT][k];
	}
	static const int constIdx[6] = {P_C_AXIAL, P_C_SIDE, P_C_NORMAL, P_C_ROLL, P_C_PITCH, P_C_YAW};
	for (int k = 0; k < 6; ++k) a->c0[k] = cfg->real[constIdx[k]][0];
	a->scale = cfg->real[P_SCALE][0];
	a->clp = cfg->real[P_CLP][0];
	a->cmq = cfg->real[P_CMQ][0];
	a->cnr = cfg->real[P_CNR][0];
	a->clamp = cfg->real[P_CLAMP][0] != 0.0;
	a->follow = cfg->real[P_FOLLOW][0] != 0.0;
	a->alt0 = cfg->real[P_ALTITUDE][0];
	if (cfg->given[P_UP]) {
		double n = 0;
		for (int k = 0; k < 3; ++k) n += cfg->real[P_UP][k] * cfg->real[P_UP][k];
		n = sqrt(n);
		if (!(n > 0) || !isfinite(n)) {
			aero_destroy(a);
			snprintf(err, errSize, "up must be a nonzero finite vector");
			return NULL;
		}
		for (int k = 0; k < 3; ++k) a->up[k] = cfg->real[P_UP][k] / n;
	} else {
		a->up[2] = -1.0;
	}
	const ssTable *tab = cfg->tables ? &cfg->tables[P_TABLE] : NULL;
	if (cfg->given[P_TABLE] && tab && tab->rows > 0) {
		if (tab->cols != 9) {
			aero_destroy(a);
			snprintf(err, errSize, "coefficients: %d columns, expected 9 (Mach, alpha, beta, CA, CY, CN, Cl, Cm, Cn)",
			         tab->cols);
			return NULL;
		}
		if (ssGrid_Build(&a->table, tab->data, tab->rows, tab->cols, "coefficients", kCoefNames, err, errSize) != 0) {
			aero_destroy(a);
			return NULL;
		}
		a->haveTable = 1;
	}
	a->proxBody = -1;
	const ssTable *pt = cfg->tables ? &cfg->tables[P_PROX_TABLE] : NULL;
	int havePt = cfg->given[P_PROX_TABLE] && pt && pt->rows > 0;
	if (havePt != (int)cfg->given[P_PROX_BODY]) {
		aero_destroy(a);
		snprintf(err, errSize, "proximity_body and proximity_increments go together: give both or neither");
		return NULL;
	}
	if (havePt) {
		int pb = (int)cfg->real[P_PROX_BODY][0];
		if (pb < 0 || pb >= cfg->bodyCount || pb == body) {
			aero_destroy(a);
			snprintf(err, errSize, "proximity_body must be another body than body");
			return NULL;
		}
		if (pt->cols != 9) {
			aero_destroy(a);
			snprintf(err, errSize,
			         "proximity_increments: %d columns, expected 9 (dx, dr, azimuth, dCA, dCY, dCN, dCl, dCm, dCn)",
			         pt->cols);
			return NULL;
		}
		if (ssGrid_Build(&a->prox, pt->data, pt->rows, pt->cols, "proximity_increments", kProxNames, err, errSize) !=
		    0) {
			aero_destroy(a);
			return NULL;
		}
		a->proxBody = pb;
	}
	info->stateCount = 0;
	info->eventCount = 0;
	info->channelCount = a->proxBody >= 0 ? CH_COUNT : CH_DX;
	info->channelNames = kChanNames;
	info->channelUnits = kChanUnits;
	info->constraintRows = 0;
	return a;
}

static void aero_log(const ssAero *a, const char *msg)
{
	if (a->host && SS_HOST_HAS(a->host, log)) a->host->log(a->host->context, SS_LOG_ERROR, a->name, msg);
}

static int aero_table_failure(const ssAero *a, const char *table, const char *const *names, const ssGrid *g, int d,
                              const double *x, double t)
{
	char msg[512];
	snprintf(msg, sizeof msg,
	         "t = %.9g s: %s %.6g is outside the %s table [%.6g, %.6g] (angles in rad); extend the table or give "
	         "clamp: true to hold its edge values",
	         t, names[d], x[d], table, g->axis[d][0], g->axis[d][g->n[d] - 1]);
	aero_log(a, msg);
	return 1;
}

/* The azimuth is periodic: of az and az +- 2 pi, the one inside the table's azimuth range
 * (so a table over [0, 360) deg and one over (-180, 180] both work, and -1e-17 rad is 0,
 * not 360 deg); when none is inside, the one nearest to the range, snapped onto it when it is
 * within 1e-9 rad (rounding). */
static double aero_azimuth_in_table(const ssGrid *g, double az)
{
	const double twoPi = 2.0 * 3.14159265358979323846;
	if (g->n[2] < 2) return az;
	double lo = g->axis[2][0], hi = g->axis[2][g->n[2] - 1], best = az, bestOut = HUGE_VAL;
	for (int k = -1; k <= 1; ++k) {
		double c = az + k * twoPi;
		double out = c < lo ? lo - c : (c > hi ? c - hi : 0.0);
		if (out < bestOut) {
			bestOut = out;
			best = c;
		}
	}
	/* rounding: a neighbour exactly at a table edge (the core at 0 deg) computes to +-1e-17 */
	if (bestOut > 0.0 && bestOut <= 1e-9) best = best < lo ? lo : hi;
	return best;
}

static int aero_evaluate(void *instance, const ssEvalContext *ctx)
{
	const ssAero *a = instance;
	const ssBodyState *s = ssEval_Body(ctx, a->body);
	double vaE[3], h = a->alt0;
	for (int k = 0; k < 3; ++k) {
		vaE[k] = a->vFrame[k] - a->wind[k];
		if (a->follow) {
			vaE[k] += s->velocityE[k];
			h += a->up[k] * (s->position[k] + a->vFrame[k] * ctx->t);
		}
	}
	ssAtmosphere atm;
	if (ssAtmosphere_At(h, &atm) != 0) {
		char msg[256];
		snprintf(msg, sizeof msg, "t = %.9g s: altitude %.6g m is outside the US 1976 atmosphere (%.0f to %.0f m)",
		         ctx->t, h, SS_ATM_ZMIN, SS_ATM_ZMAX);
		aero_log(a, msg);
		return 1;
	}
	double vaB[3];
	ssBody_ToBody(s, vaE, vaB);
	double V = sqrt(vaB[0] * vaB[0] + vaB[1] * vaB[1] + vaB[2] * vaB[2]);
	double alpha = (vaB[0] != 0.0 || vaB[2] != 0.0) ? atan2(vaB[2], vaB[0]) : 0.0;
	double beta = V > 0.0 ? asin(fmax(-1.0, fmin(1.0, vaB[1] / V))) : 0.0;
	double mach = V / atm.soundSpeed;
	double q = 0.5 * atm.density * V * V;

	double C[6];
	for (int k = 0; k < 6; ++k) C[k] = a->c0[k];
	if (a->haveTable) {
		double x[3] = {mach, alpha, beta}, v[6];
		int r = ssGrid_Eval(&a->table, x, a->clamp, v);
		if (r) return aero_table_failure(a, "coefficients", kCoefNames, &a->table, r - 1, x, ctx->t);
		for (int k = 0; k < 6; ++k) C[k] += v[k];
	}
	double px[3] = {0, 0, 0};
	if (a->proxBody >= 0) {
		const ssBodyState *o = ssEval_Body(ctx, a->proxBody);
		double pThis[3], pOther[3], dE[3], dB[3];
		ssBody_PointPosition(s, a->proxPoint, pThis);
		ssBody_PointPosition(o, a->proxOther, pOther);
		for (int k = 0; k < 3; ++k) dE[k] = pOther[k] - pThis[k];
		ssBody_ToBody(s, dE, dB);
		px[0] = dB[0];
		px[1] = sqrt(dB[1] * dB[1] + dB[2] * dB[2]);
		px[2] = px[1] > 0.0 ? atan2(dB[2], dB[1]) : 0.0;
		px[2] = aero_azimuth_in_table(&a->prox, px[2]);
		double v[6];
		int r = ssGrid_Eval(&a->prox, px, a->clamp, v);
		if (r) return aero_table_failure(a, "proximity_increments", kProxNames, &a->prox, r - 1, px, ctx->t);
		for (int k = 0; k < 6; ++k) C[k] += v[k];
	}
	double qS = q * a->S;
	double f[3] = {-qS * a->scale * C[0], qS * a->scale * C[1], -qS * a->scale * C[2]};
	ssWrench *w = &ctx->wrenches[a->body];
	ssWrench_AddForceAtPoint(w, f, a->mref);
	w->moment[0] += qS * a->b * a->scale * C[3];
	w->moment[1] += qS * a->c * a->scale * C[4];
	w->moment[2] += qS * a->b * a->scale * C[5];
	/* damping on the rate relative to the air mass */
	double rotB[3];
	ssBody_ToBody(s, a->airRot, rotB);
	double k4 = 0.25 * atm.density * V * a->S;
	w->moment[0] += k4 * a->b * a->b * a->clp * (s->rate[0] - rotB[0]);
	w->moment[1] += k4 * a->c * a->c * a->cmq * (s->rate[1] - rotB[1]);
	w->moment[2] += k4 * a->b * a->b * a->cnr * (s->rate[2] - rotB[2]);
	if (ctx->channels) {
		double *ch = ctx->channels;
		ch[CH_MACH] = mach;
		ch[CH_Q] = q;
		ch[CH_ALPHA] = alpha;
		ch[CH_BETA] = beta;
		ch[CH_ALT] = h;
		ch[CH_SPEED] = V;
		ch[CH_RHO] = atm.density;
		if (a->proxBody >= 0) {
			ch[CH_DX] = px[0];
			ch[CH_DR] = px[1];
			ch[CH_AZ] = px[2];
		}
	}
	return 0;
}

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = aero_create,
	.destroy = aero_destroy,
	.evaluate = aero_evaluate,
};

static const ssPluginDescriptor kDescriptor = {
	SS_DESCRIPTOR_INIT,
	.kind = SS_PLUGIN_FORCE,
	.name = "aero",
	.version = "1.0.0",
	.summary = "Aerodynamics of one body: US 1976 atmosphere, coefficient tables in Mach/alpha/beta, damping "
	           "derivatives, proximity increments",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 1,
	.model = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
