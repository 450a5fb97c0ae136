/*
 * plume: hot-separation gas dynamics between the stages (PHYSICS.md 5, eqs 15-21, 31).
 *
 * Reads the nozzle data of the `engine` instance it names through ssHost.lookupReal at
 * create time and completes it with the engine's own rules (the nozzle section of stagesep/plugin_aux.h), so the
 * data lives in one scenario entry.
 *
 * Geometry. X = axial distance from the lower stage's dome to the upper stage's nozzle exit
 * plane, along the lower stage's x axis:
 *     X = (P_nozzle - P_dome) . x_lower(E)
 * with P_nozzle the point (nozzle_station, 0, 0) of the upper body and P_dome the point
 * (dome_station, 0, 0) of the lower body. When mated, X = mated_distance (Xc). The gap
 * opening is x = max(0, vent_gap + X - Xc) and the cavity volume VM = V0 + SM (X - Xc)
 * (held at >= 1e-3 V0 if the stages close further than mated).
 *
 * Forces (n nozzles, engine level L(t) in [0, 1] scaling Pk and Pa):
 *   F1x = L n F1x_1(X): on the lower stage along -x_lower at the dome point, with F1x_1 of
 *     `model: momentum` (default): the analytic plume's own momentum flux through the dome's
 *       disc plus its mass flux reversed at the cavity gas's critical speed,
 *         F1x_1 = T1 (1 - f^a) + mdot1 u_out (1 - f^m),  f = 1/(1 + (r1/X)^2),
 *         a = A/2 + 1, m = (A+1)/2, A = k(k-1)Ma^2, u_out = sqrt(2 k R TM/(k+1)),
 *       T1, mdot1 one nozzle's vacuum thrust and mass flow (docs/hot_separation.md derives it
 *       from a density cos^A(theta)/R^2; it never exceeds T1 + mdot1 u_out);
 *     `model: paper_eq15`: eq 15 as PHYSICS.md 5 restates it (exceeds that bound at small
 *       gaps; a warning says where when the instance is created, and at the end of the run
 *       if the run got there);
 *   F1y = PM S1y, F1z = PM S1z: on the lower stage, +y/+z of its B frame, at the dome point;
 *   F2x = PM (S2 - n Sa): on the upper stage along +x_upper at the nozzle station.
 *
 * Cavity gas: two continuous states PM (Pa) and TM (K) with the mass and energy balance of
 * PHYSICS.md 5 (choked inflow L n kO Pk S* / sqrt(R Tk), choked outflow through the annular
 * gap c kO PM pi (d1+d2)/2 x / sqrt(R TM), heat loss CT SCT (TM - TCT), volume growth).
 *
 * Nozzle flow cut-off (eq 31, read as the nozzle flowing full while
 *     da/d* <= 1 + 0.33 k (Pk/PM - 1/f*)^0.6,   f* = (2/(k+1))^(k/(k-1)),
 * with da/d* = sqrt(Sa/S*)), equivalently PM <= PM_crit = L Pk / (1/f* + ((da/d* - 1)/(0.33 k))^(5/3)).
 * Checked while L >= cutoff_check_level. Channels pm_crit and cutoff_margin = 1 - PM/PM_crit,
 * one event function (PM_crit - PM)/Pk whose sign change locates the first violation,
 * logged with host->log; the minimum margin is logged when the instance is destroyed.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stagesep/plugin_aux.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

enum {
	P_ENGINE,
	P_LOWER,
	P_UPPER,
	P_NOZZLE_STATION,
	P_DOME_STATION,
	P_MATED,
	P_R1,
	P_V0,
	P_SM,
	P_S2,
	P_D1,
	P_D2,
	P_CD,
	P_VENT,
	P_CT,
	P_SCT,
	P_TCT,
	P_PM0,
	P_TM0,
	P_S1Y,
	P_S1Z,
	P_CHECK,
	P_MODEL,
	P_COUNT
};

static const ssParamDef kParams[P_COUNT] = {
	[P_ENGINE] = {
		.name = "engine", .type = SS_PARAM_STRING, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_REQUIRED,
		.doc = "instance name of the engine whose nozzle data this plume uses",
	},
	[P_LOWER] = {
		.name = "lower", .type = SS_PARAM_BODY, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_REQUIRED,
		.doc = "the spent (lower) stage, whose dome the plume impinges on",
	},
	[P_UPPER] = {
		.name = "upper", .type = SS_PARAM_BODY, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_REQUIRED,
		.doc = "the continuing (upper) stage carrying the engine",
	},
	[P_NOZZLE_STATION] = {
		.name = "nozzle_station", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED,
		.doc = "x of the nozzle exit plane in the upper B frame, m",
	},
	[P_DOME_STATION] = {
		.name = "dome_station", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED,
		.doc = "x of the lower stage dome apex in the lower B frame, m",
	},
	[P_MATED] = {
		.name = "mated_distance", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED,
		.doc = "dome-to-nozzle-exit distance X when the stages are mated, m",
	},
	[P_R1] = {
		.name = "dome_radius", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = 1e-6, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED,
		.doc = "radius r1 of the lower stage dome (eq 17), m",
	},
	[P_V0] = {
		.name = "initial_volume", .type = SS_PARAM_REAL, .unit = "m^3", .defaultValue = 0, .minValue = 1e-9, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED,
		.doc = "cavity volume V0 when mated, m^3",
	},
	[P_SM] = {
		.name = "cavity_area", .type = SS_PARAM_REAL, .unit = "m^2", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED,
		.doc = "cross-section SM of the cavity: dVM/dX, m^2",
	},
	[P_S2] = {
		.name = "upper_aft_area", .type = SS_PARAM_REAL, .unit = "m^2", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED,
		.doc = "aft area S2 of the upper stage exposed to PM (eq 21, nozzle exits excluded later), m^2",
	},
	[P_D1] = {
		.name = "gap_d1", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED,
		.doc = "inner diameter d1 of the annular vent between the stages, m",
	},
	[P_D2] = {
		.name = "gap_d2", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_REQUIRED,
		.doc = "outer diameter d2 of the annular vent between the stages, m",
	},
	[P_CD] = {
		.name = "discharge_coefficient", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 1.0, .minValue = 0, .maxValue = 2.0,
		.flags = 0,
		.doc = "discharge coefficient c of the vent outflow, 1",
	},
	[P_VENT] = {
		.name = "vent_gap", .type = SS_PARAM_REAL, .unit = "m", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "axial vent opening already present when mated, m",
	},
	[P_CT] = {
		.name = "heat_transfer_coefficient", .type = SS_PARAM_REAL, .unit = "W/m^2/K", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "heat transfer coefficient CT from the gas to the structure, W/(m^2 K)",
	},
	[P_SCT] = {
		.name = "heat_area", .type = SS_PARAM_REAL, .unit = "m^2", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "wetted structure area SCT, m^2",
	},
	[P_TCT] = {
		.name = "wall_temperature", .type = SS_PARAM_REAL, .unit = "K", .defaultValue = 300, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "structure temperature TCT, K",
	},
	[P_PM0] = {
		.name = "initial_pressure", .type = SS_PARAM_REAL, .unit = "Pa", .defaultValue = 1000, .minValue = 1e-6, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "cavity gas pressure at t = 0, Pa",
	},
	[P_TM0] = {
		.name = "initial_temperature", .type = SS_PARAM_REAL, .unit = "K", .defaultValue = 300, .minValue = 1e-3, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "cavity gas temperature at t = 0, K",
	},
	[P_S1Y] = {
		.name = "lateral_area_y", .type = SS_PARAM_REAL, .unit = "m^2", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "projected lateral area S1y of the lower cavity (eq 16), force PM S1y along +y_B, m^2",
	},
	[P_S1Z] = {
		.name = "lateral_area_z", .type = SS_PARAM_REAL, .unit = "m^2", .defaultValue = 0, .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "projected lateral area S1z of the lower cavity (eq 16), force PM S1z along +z_B, m^2",
	},
	[P_CHECK] = {
		.name = "cutoff_check_level", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 0.5, .minValue = 0, .maxValue = 1,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "engine level from which the cut-off criterion (eq 31) is checked, 1",
	},
	[P_MODEL] = {
		.name = "model", .type = SS_PARAM_STRING, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 0,
		.flags = SS_PARAM_NO_DISPERSION,
		.doc = "impingement force F1x: `momentum` (the plume's own momentum and mass fluxes, "
		       "bounded by thrust + mdot u_out) or `paper_eq15` (the paper's eq 15, for its Fig 18)",
		.defaultText = "momentum",
	},
};

static const char *const plumeStates[] = {"PM", "TM"};
enum {
	C_F1X, C_F2X, C_F1Y, C_F1Z, C_PM, C_TM, C_MIN, C_MOUT, C_X, C_VM, C_MASS, C_PMCRIT, C_MARGIN,
	C_BOUND, C_UOUT, C_COUNT
};
static const char *const plumeChannels[C_COUNT] = {"F1x", "F2x", "F1y", "F1z", "PM", "TM", "mdot_in",
                                                    "mdot_out", "X", "volume", "gas_mass", "pm_crit",
                                                    "cutoff_margin", "F1x_bound", "u_out"};
static const char *const plumeUnits[C_COUNT] = {"N", "N", "N", "N", "Pa", "K", "kg/s", "kg/s", "m",
                                                 "m^3", "kg", "Pa", "1", "N", "m/s"};

enum { MODEL_MOMENTUM, MODEL_PAPER_EQ15 };

typedef struct ssPlume {
	ssNozzle z;
	int lower, upper;
	double xn, xd, xc, r1, v0, sm, s2, dmean, cd, vent, ct, sct, tct, pm0, tm0, s1y, s1z, check;
	double A;          /**< k (k-1) Ma^2 */
	double ea, eb;     /**< exponents a, b of eq 17 */
	double c1, c2;     /**< coefficients of (1 - f^a), (1 - f^b) in eq 15, over k Ma^2 Pa Sa */
	double critDen;    /**< 1/f* + ((da/d* - 1)/(0.33 k))^(5/3) */
	int model;         /**< MODEL_MOMENTUM or MODEL_PAPER_EQ15 */
	double em;         /**< exponent (A+1)/2 of the mass flux through the dome's disc, 1 */
	double thrust1;    /**< vacuum thrust of one nozzle at full level, N */
	double mdot1;      /**< mass flow of one nozzle at full level, kg/s */
	double uStarCoef;  /**< 2k R/(k+1): u*(T)^2 / T, m^2/(s^2 K) */
	/* impingement bound bookkeeping (events only): max F1x / (L n (T1 + mdot1 u_out)) */
	double maxBoundRatio, tMaxBoundRatio, xMaxBoundRatio;
	/* cut-off bookkeeping (changed only in events/onEvent, never in evaluate) */
	int seen, violated;
	double firstViolation; /**< s, -1 if none */
	double minMargin, tMinMargin;
	const ssHost *host;
	const char *name;
} ssPlume;

/** F1x of eq 15 for one nozzle at full level, X >= 0 (m). f = X^2/(X^2 + r1^2) = 1/(1 + (r1/X)^2). */
static double plume_F1xPaper(const ssPlume *p, double X)
{
	if (X < 0.0)
		X = 0.0;
	double f = X * X / (X * X + p->r1 * p->r1);
	double fa = f > 0.0 ? pow(f, p->ea) : 0.0;
	double fb = f > 0.0 ? pow(f, p->eb) : 0.0;
	return p->z.k * p->z.mach * p->z.mach * p->z.pa * p->z.sa * (p->c1 * (1.0 - fa) + p->c2 * (1.0 - fb));
}

/** 1 - f^e with f = 1/(1 + (r1/X)^2), without the cancellation of 1 - pow at large X/r1. */
static double plume_OneMinusFPow(double r1, double X, double e)
{
	if (!(X > 0.0))
		return 1.0;
	double q = r1 / X;
	return -expm1(-e * log1p(q * q));
}

/** F1x of the momentum model for one nozzle at full level (N): the plume's momentum flux
 *  through the dome's disc plus its mass flux there reversed at u_out (m/s). */
static double plume_F1xMomentum(const ssPlume *p, double X, double uOut)
{
	return p->thrust1 * plume_OneMinusFPow(p->r1, X, p->ea) + p->mdot1 * uOut * plume_OneMinusFPow(p->r1, X, p->em);
}

/** Reversal speed u_out (m/s): the critical speed of the outflow, at the cavity gas's
 *  temperature TM (momentum model) or at Tk (eq 14, paper_eq15). */
static double plume_UOut(const ssPlume *p, double tm)
{
	return sqrt(p->uStarCoef * (p->model == MODEL_MOMENTUM ? tm : p->z.tk));
}

/** F1x for one nozzle at full level (N) of the instance's model. */
static double plume_F1x(const ssPlume *p, double X, double uOut)
{
	return p->model == MODEL_MOMENTUM ? plume_F1xMomentum(p, X, uOut) : plume_F1xPaper(p, X);
}

/** Smallest gap (m) above which eq 15 stays below `bound` (N, one nozzle at full level);
 *  0 when it never exceeds it. eq 15 decreases with X, so bisection in log X. */
static double plume_Eq15Crossing(const ssPlume *p, double bound)
{
	if (plume_F1xPaper(p, 0.0) <= bound)
		return 0.0;
	double lo = 1e-12 * p->r1, hi = 1e6 * p->r1;
	if (plume_F1xPaper(p, lo) <= bound)
		return lo;
	for (int i = 0; i < 200 && hi > lo * (1.0 + 1e-12); ++i) {
		double mid = sqrt(lo * hi);
		if (plume_F1xPaper(p, mid) > bound)
			lo = mid;
		else
			hi = mid;
	}
	return hi;
}

/** Case-insensitive equality of two ASCII names (scenario values are matched in any case). */
static int plume_NameIs(const char *a, const char *b)
{
	for (; *a && *b; ++a, ++b) {
		char ca = (char)(*a >= 'A' && *a <= 'Z' ? *a - 'A' + 'a' : *a);
		char cb = (char)(*b >= 'A' && *b <= 'Z' ? *b - 'A' + 'a' : *b);
		if (ca != cb)
			return 0;
	}
	return *a == *b;
}

static int plume_Lookup(const ssHost *host, const char *eng, const char *param, double *v, char *err,
                        size_t errSize)
{
	if (host->lookupReal(host->context, eng, param, 0, v) != 0) {
		snprintf(err, errSize, "engine '%s': parameter '%s' not found (is '%s' an engine instance?)",
		         eng, param, eng);
		return -1;
	}
	return 0;
}

static void plume_destroy(void *inst)
{
	ssPlume *p = inst;
	if (!p)
		return;
	if (p->host && p->host->log && p->seen) {
		char msg[256];
		if (p->firstViolation >= 0.0)
			snprintf(msg, sizeof msg,
			         "nozzle cut-off criterion (eq 31) violated, first at t = %.9g s; minimum margin "
			         "1 - PM/PM_crit = %.6g at t = %.9g s",
			         p->firstViolation, p->minMargin, p->tMinMargin);
		else
			snprintf(msg, sizeof msg,
			         "nozzle cut-off criterion (eq 31) held; minimum margin 1 - PM/PM_crit = %.6g at "
			         "t = %.9g s",
			         p->minMargin, p->tMinMargin);
		p->host->log(p->host->context, p->firstViolation >= 0.0 ? SS_LOG_WARN : SS_LOG_INFO, p->name, msg);
		if (p->maxBoundRatio > 1.0) {
			snprintf(msg, sizeof msg,
			         "F1x exceeded the momentum bound (thrust + mdot u_out) during the run: up to %.4g x "
			         "at t = %.9g s (X = %.6g m)",
			         p->maxBoundRatio, p->tMaxBoundRatio, p->xMaxBoundRatio);
			p->host->log(p->host->context, SS_LOG_WARN, p->name, msg);
		}
	}
	free(p);
}

static void *plume_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info,
                          char *err, size_t errSize)
{
	if (ssAux_CheckConfig(cfg, P_COUNT, err, errSize)) return NULL;
	const char *eng = cfg->text[P_ENGINE];
	if (!host || !host->lookupReal || !eng || !eng[0]) {
		snprintf(err, errSize, "the plume needs an `engine` instance name and the host's lookupReal");
		return NULL;
	}
	ssPlume *p = calloc(1, sizeof *p);
	if (!p) {
		snprintf(err, errSize, "out of memory");
		return NULL;
	}
	p->host = host;
	p->name = cfg->instanceName;
	double v[13];
	static const char *const names[13] = {"k", "exit_mach", "chamber_pressure", "exit_pressure",
	                                      "exit_area", "throat_area", "chamber_temperature",
	                                      "gas_constant", "nozzles", "ignition_time", "ramp_time",
	                                      "burn_time", "buildup_mode"};
	for (int i = 0; i < 13; ++i)
		if (plume_Lookup(host, eng, names[i], &v[i], err, errSize) != 0) {
			free(p);
			return NULL;
		}
	if (lround(v[12]) != 0) {
		snprintf(err, errSize,
		         "engine '%s' uses a buildup table (buildup_mode 1); the plume can read only REAL "
		         "parameters, so it needs the engine's linear ramp (buildup_mode 0, ramp_time)", eng);
		free(p);
		return NULL;
	}
	p->z.k = v[0];
	p->z.mach = v[1];
	p->z.pk = v[2];
	p->z.pa = v[3];
	p->z.sa = v[4];
	p->z.st = v[5];
	p->z.tk = v[6];
	p->z.rgas = v[7];
	p->z.n = (int)lround(v[8]);
	p->z.ignition = v[9];
	p->z.ramp = v[10];
	p->z.burn = v[11];
	char why[256];
	if (ssNozzle_Complete(&p->z, why, sizeof why) != 0) {
		snprintf(err, errSize, "engine '%s': %s", eng, why);
		free(p);
		return NULL;
	}
	const double k = p->z.k, ma = p->z.mach;
	p->A = k * (k - 1.0) * ma * ma;
	p->ea = 0.5 * p->A + 1.0;
	p->eb = 0.5 * p->A - 1.0;
	if (!(p->eb > 0.0)) {
		snprintf(err, errSize,
		         "the analytic plume (eqs 15, 17) needs b = k(k-1)Ma^2/2 - 1 > 0, i.e. k(k-1)Ma^2 > 2; "
		         "engine '%s' has k = %g, Ma = %g: k(k-1)Ma^2 = %g (b = %g), outside the model's range",
		         eng, k, ma, p->A, p->eb);
		free(p);
		return NULL;
	}
	const char *model = cfg->text[P_MODEL] ? cfg->text[P_MODEL] : "momentum";
	if (plume_NameIs(model, "momentum")) {
		p->model = MODEL_MOMENTUM;
	} else if (plume_NameIs(model, "paper_eq15")) {
		p->model = MODEL_PAPER_EQ15;
	} else {
		snprintf(err, errSize, "parameter model: '%s' is unknown; use `momentum` (default) or `paper_eq15`", model);
		free(p);
		return NULL;
	}
	p->em = 0.5 * (p->A + 1.0);
	p->thrust1 = p->z.pa * p->z.sa * (k * ma * ma + 1.0);
	p->mdot1 = p->z.kO * p->z.pk * p->z.st / sqrt(p->z.rgas * p->z.tk);
	p->uStarCoef = 2.0 * k * p->z.rgas / (k + 1.0);
	p->maxBoundRatio = 0.0;
	p->c1 = 1.0 + 1.0 / (k * ma * ma);
	p->c2 = p->A / (p->A - 2.0) * sqrt(2.0 / (k + 1.0)) *
	        sqrt(0.5 * (k - 1.0) + 2.0 / (ma * ma) + 2.0 / ((k - 1.0) * ma * ma * ma * ma));
	double dRatio = sqrt(p->z.sa / p->z.st);
	p->critDen = 1.0 / p->z.fstar + pow((dRatio - 1.0) / (0.33 * k), 1.0 / 0.6);

	p->lower = (int)cfg->real[P_LOWER][0];
	p->upper = (int)cfg->real[P_UPPER][0];
	if (p->lower == p->upper) {
		snprintf(err, errSize, "lower and upper must be two different bodies");
		free(p);
		return NULL;
	}
	p->xn = cfg->real[P_NOZZLE_STATION][0];
	p->xd = cfg->real[P_DOME_STATION][0];
	p->xc = cfg->real[P_MATED][0];
	p->r1 = cfg->real[P_R1][0];
	p->v0 = cfg->real[P_V0][0];
	p->sm = cfg->real[P_SM][0];
	p->s2 = cfg->real[P_S2][0];
	p->dmean = 0.5 * (cfg->real[P_D1][0] + cfg->real[P_D2][0]);
	p->cd = cfg->real[P_CD][0];
	p->vent = cfg->real[P_VENT][0];
	p->ct = cfg->real[P_CT][0];
	p->sct = cfg->real[P_SCT][0];
	p->tct = cfg->real[P_TCT][0];
	p->pm0 = cfg->real[P_PM0][0];
	p->tm0 = cfg->real[P_TM0][0];
	p->s1y = cfg->real[P_S1Y][0];
	p->s1z = cfg->real[P_S1Z][0];
	p->check = cfg->real[P_CHECK][0];
	if (p->s2 < p->z.n * p->z.sa) {
		snprintf(err, errSize, "upper_aft_area %g m^2 is smaller than the nozzle exits n Sa = %g m^2",
		         p->s2, p->z.n * p->z.sa);
		free(p);
		return NULL;
	}
	p->firstViolation = -1.0;
	p->minMargin = HUGE_VAL;
	p->tMinMargin = 0.0;

	info->stateCount = 2;
	info->stateNames = plumeStates;
	info->eventCount = 1;
	info->channelCount = C_COUNT;
	info->channelNames = plumeChannels;
	info->channelUnits = plumeUnits;
	info->constraintRows = 0;
	if (host->log) {
		char msg[400];
		const double uStarTk = sqrt(p->uStarCoef * p->z.tk);
		snprintf(msg, sizeof msg,
		         "engine '%s': n %d, Pk %.6g Pa, Pa %.6g Pa, Sa %.6g m^2, S* %.6g m^2, a %.6g, b %.6g; model %s: "
		         "F1x(X=0) %.6g N (outflow at u*(Tk) %.6g m/s), at the mated gap %.6g N; cut-off PM_crit at "
		         "full level %.6g Pa",
		         eng, p->z.n, p->z.pk, p->z.pa, p->z.sa, p->z.st, p->ea, p->eb, model,
		         p->z.n * plume_F1x(p, 0.0, uStarTk), uStarTk, p->z.n * plume_F1x(p, p->xc, uStarTk),
		         p->z.pk / p->critDen);
		host->log(host->context, SS_LOG_INFO, cfg->instanceName, msg);
		if (p->model == MODEL_PAPER_EQ15) {
			/* eq 15 assumes the outflow at u*(Tk) (eq 14); no jet exceeds thrust + mdot u_max */
			const double uMax = sqrt(2.0 * k * p->z.rgas * p->z.tk / (k - 1.0));
			const double sonic = p->thrust1 + p->mdot1 * uStarTk, loose = p->thrust1 + p->mdot1 * uMax;
			const double fMated = plume_F1xPaper(p, p->xc);
			if (fMated > sonic) {
				snprintf(msg, sizeof msg,
				         "model paper_eq15 exceeds the momentum bound thrust + mdot u* (u* %.6g m/s) at gaps "
				         "X < %.6g m; at the mated gap %.6g m F1x = %.4g x that bound%s (%.4g x thrust + mdot "
				         "u_max, exceeded below X = %.6g m): the force is not physical there",
				         uStarTk, plume_Eq15Crossing(p, sonic), p->xc, fMated / sonic,
				         fMated > loose ? " and above the loose bound" : "", fMated / loose,
				         plume_Eq15Crossing(p, loose));
				host->log(host->context, SS_LOG_WARN, cfg->instanceName, msg);
			}
		}
	}
	return p;
}

static void plume_initialStates(void *inst, double *states)
{
	ssPlume *p = inst;
	states[0] = p->pm0;
	states[1] = p->tm0;
}

/** Gap X (m) and its rate (m/s) from the two bodies' states. */
static void plume_Gap(const ssPlume *p, const ssBodyState *lo, const ssBodyState *up, double *X, double *Xdot)
{
	const double rn[3] = {p->xn, 0.0, 0.0}, rd[3] = {p->xd, 0.0, 0.0};
	double pn[3], pd[3], vn[3], vd[3];
	ssBody_PointPosition(up, rn, pn);
	ssBody_PointPosition(lo, rd, pd);
	ssBody_PointVelocity(up, rn, vn);
	ssBody_PointVelocity(lo, rd, vd);
	const double ex[3] = {lo->dcm[0][0], lo->dcm[1][0], lo->dcm[2][0]};
	double wE[3];
	ssBody_ToInertial(lo, lo->rate, wE);
	const double dex[3] = {wE[1] * ex[2] - wE[2] * ex[1], wE[2] * ex[0] - wE[0] * ex[2],
	                       wE[0] * ex[1] - wE[1] * ex[0]};
	double x = 0.0, xd = 0.0;
	for (int i = 0; i < 3; ++i) {
		double d = pn[i] - pd[i];
		x += d * ex[i];
		xd += (vn[i] - vd[i]) * ex[i] + d * dex[i];
	}
	*X = x;
	*Xdot = xd;
}

typedef struct ssPlumeEval {
	double level, X, Xdot, vm, vmdot, opening, min, mout, q, pmCrit;
} ssPlumeEval;

static void plume_Compute(const ssPlume *p, const ssEvalContext *ctx, double pm, double tm, ssPlumeEval *e)
{
	const ssBodyState *lo = ssEval_Body(ctx, p->lower), *up = ssEval_Body(ctx, p->upper);
	e->level = ssNozzle_RampLevel(&p->z, ctx->t);
	plume_Gap(p, lo, up, &e->X, &e->Xdot);
	double dX = e->X - p->xc;
	e->vm = p->v0 + p->sm * dX;
	e->vmdot = p->sm * e->Xdot;
	if (e->vm < 1e-3 * p->v0) {
		e->vm = 1e-3 * p->v0;
		e->vmdot = 0.0;
	}
	e->opening = fmax(0.0, p->vent + dX);
	const double kO = p->z.kO, R = p->z.rgas;
	e->min = e->level * p->z.n * kO * p->z.pk * p->z.st / sqrt(R * p->z.tk);
	e->mout = p->cd * kO * pm * M_PI * p->dmean * e->opening / sqrt(R * tm);
	e->q = p->ct * p->sct * (tm - p->tct);
	e->pmCrit = e->level * p->z.pk / p->critDen;
}

static int plume_evaluate(void *inst, const ssEvalContext *ctx)
{
	ssPlume *p = inst;
	if (p->lower >= ctx->bodyCount || p->upper >= ctx->bodyCount)
		return 1;
	double pm = ctx->states[0], tm = ctx->states[1];
	if (!(pm > 0.0) || !(tm > 0.0) || !isfinite(pm) || !isfinite(tm))
		return 1; /* the gas state left the physical range: the run cannot go on */
	ssPlumeEval e;
	plume_Compute(p, ctx, pm, tm, &e);
	const double k = p->z.k, R = p->z.rgas, Tk = p->z.tk;
	/* PHYSICS.md 5: mass and energy balance of the ideal gas in VM */
	ctx->stateRates[0] = (k * R / e.vm) * (Tk * e.min - tm * e.mout) - (k - 1.0) * e.q / e.vm -
	                     k * pm * e.vmdot / e.vm;
	ctx->stateRates[1] = (R * tm / (pm * e.vm)) *
	                             ((k * Tk - tm) * e.min - (k - 1.0) * tm * e.mout - (k - 1.0) * e.q / R) -
	                     (k - 1.0) * tm * e.vmdot / e.vm;

	const double uOut = plume_UOut(p, tm);
	double f1x = e.level * p->z.n * plume_F1x(p, e.X, uOut);
	double f2x = pm * (p->s2 - p->z.n * p->z.sa);
	const double rd[3] = {p->xd, 0.0, 0.0}, rn[3] = {p->xn, 0.0, 0.0};
	const double fl[3] = {-f1x, pm * p->s1y, pm * p->s1z};
	const double fu[3] = {f2x, 0.0, 0.0};
	ssWrench_AddForceAtPoint(&ctx->wrenches[p->lower], fl, rd);
	ssWrench_AddForceAtPoint(&ctx->wrenches[p->upper], fu, rn);
	if (ctx->channels) {
		double *c = ctx->channels;
		c[C_F1X] = f1x;
		c[C_F2X] = f2x;
		c[C_F1Y] = fl[1];
		c[C_F1Z] = fl[2];
		c[C_PM] = pm;
		c[C_TM] = tm;
		c[C_MIN] = e.min;
		c[C_MOUT] = e.mout;
		c[C_X] = e.X;
		c[C_VM] = e.vm;
		c[C_MASS] = pm * e.vm / (R * tm);
		c[C_PMCRIT] = e.pmCrit;
		c[C_MARGIN] = (e.level >= p->check && e.pmCrit > 0.0) ? 1.0 - pm / e.pmCrit : 1.0;
		c[C_BOUND] = e.level * p->z.n * (p->thrust1 + p->mdot1 * uOut);
		c[C_UOUT] = uOut;
	}
	return 0;
}

static void plume_events(void *inst, const ssEvalContext *ctx, double *g)
{
	ssPlume *p = inst;
	double pm = ctx->states[0], tm = ctx->states[1];
	ssPlumeEval e;
	plume_Compute(p, ctx, pm, tm, &e);
	if (e.level >= p->check && e.pmCrit > 0.0) {
		g[0] = (e.pmCrit - pm) / p->z.pk;
		double margin = 1.0 - pm / e.pmCrit;
		if (margin < p->minMargin) {
			p->minMargin = margin;
			p->tMinMargin = ctx->t;
		}
	} else {
		g[0] = 1.0;
	}
	if (e.level > 0.0) {
		/* bound ratio at this step (for the paper_eq15 warning at the end of the run) */
		const double uOut = plume_UOut(p, tm);
		double ratio = plume_F1x(p, e.X, uOut) / (p->thrust1 + p->mdot1 * uOut);
		if (ratio > p->maxBoundRatio) {
			p->maxBoundRatio = ratio;
			p->tMaxBoundRatio = ctx->t;
			p->xMaxBoundRatio = e.X;
		}
	}
	if (!p->seen) {
		p->seen = 1;
		if (g[0] < 0.0) {
			p->violated = 1;
			p->firstViolation = ctx->t;
			if (p->host && p->host->log) {
				char msg[200];
				snprintf(msg, sizeof msg,
				         "nozzle cut-off criterion (eq 31) violated from the start, t = %.9g s", ctx->t);
				p->host->log(p->host->context, SS_LOG_WARN, p->name, msg);
			}
		}
	}
}

static ssEventAction plume_onEvent(void *inst, int index, const ssEvalContext *ctx)
{
	ssPlume *p = inst;
	if (index != 0)
		return SS_EVENT_CONTINUE;
	p->violated = !p->violated;
	ssPlumeEval e;
	plume_Compute(p, ctx, ctx->states[0], ctx->states[1], &e);
	if (p->violated && p->firstViolation < 0.0) {
		p->firstViolation = ctx->t;
		if (p->host && p->host->log) {
			char msg[256];
			snprintf(msg, sizeof msg,
			         "nozzle cut-off criterion (eq 31) first violated at t = %.9g s: PM = %.6g Pa, "
			         "PM_crit = %.6g Pa, X = %.6g m, cavity volume %.6g m^3",
			         ctx->t, ctx->states[0], e.pmCrit, e.X, e.vm);
			p->host->log(p->host->context, SS_LOG_WARN, p->name, msg);
		}
	}
	return SS_EVENT_CONTINUE;
}

static int plume_breakpoints(void *inst, double *times, int capacity)
{
	ssPlume *p = inst;
	double b[3];
	int n = 0;
	b[n++] = p->z.ignition;
	if (p->z.ramp > 0.0 && p->z.ramp < p->z.burn)
		b[n++] = p->z.ignition + p->z.ramp;
	if (p->z.burn < 1e6)
		b[n++] = p->z.ignition + p->z.burn;
	for (int i = 0; i < n && i < capacity; ++i)
		times[i] = b[i];
	return n; /* the total count (plugin.h): the host asks again when it exceeds capacity */
}

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = plume_create,
	.destroy = plume_destroy,
	.evaluate = plume_evaluate,
	.initialStates = plume_initialStates,
	.breakpoints = plume_breakpoints,
	.events = plume_events,
	.onEvent = plume_onEvent,
};

static const ssPluginDescriptor kDescriptor = {
	SS_DESCRIPTOR_INIT,
	.kind = SS_PLUGIN_FORCE,
	.name = "plume",
	.version = "1.1.0",
	.summary = "hot separation: plume impingement (momentum-conserving, or eq 15), cavity gas PM/TM, nozzle cut-off (eq 31)",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 1,
	.model = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
