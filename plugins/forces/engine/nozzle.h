/*
 * Nozzle relations shared by the `engine` and `plume` plugins (PHYSICS.md 5, eqs 14 and 18).
 *
 * Header-only (static inline): it is compiled into each plugin, the two never link each
 * other. The plume gets the engine's raw parameters through ssHost.lookupReal and runs them
 * through the very same ssNozzle_Complete() as the engine, so both see identical derived
 * values (exit pressure, throat area, mass flow) from one scenario entry.
 *
 * All SI: Pa, m^2, K, J/(kg K), kg/s, N, s.
 */
#ifndef SS_PLUGIN_NOZZLE_H
#define SS_PLUGIN_NOZZLE_H

#include <math.h>
#include <stdio.h>

/** One engine's nozzle data (per nozzle unless noted) and the build-up law. */
typedef struct ssNozzle {
	/* given (0 for the "derive me" members, see ssNozzle_Complete) */
	double k;     /**< ratio of specific heats, 1 */
	double mach;  /**< exit Mach number Ma, 1 */
	double pk;    /**< chamber pressure, Pa */
	double pa;    /**< exit pressure, Pa */
	double sa;    /**< exit area of one nozzle, m^2 */
	double st;    /**< throat area S* of one nozzle, m^2 */
	double tk;    /**< chamber temperature, K */
	double rgas;  /**< specific gas constant, J/(kg K) */
	int n;        /**< number of nozzles */
	double ignition; /**< s, ignition time */
	double ramp;     /**< s, linear build-up duration (0: full level at ignition) */
	double burn;     /**< s, burn duration after ignition (level 0 afterwards) */
	/* derived */
	double kO;     /**< sqrt(k) (2/(k+1))^((k+1)/(2(k-1))), 1 */
	double fstar;  /**< critical pressure ratio (2/(k+1))^(k/(k-1)), 1 */
	double te;     /**< exit temperature, K */
	double ue;     /**< exit velocity, m/s */
	double mdot;   /**< mass flow of all nozzles at full level, kg/s */
	double thrust; /**< vacuum thrust of all nozzles at full level, N (exit momentum + pressure) */
} ssNozzle;

/** S* over Sa of eq 18 (isentropic area ratio, throat over exit). */
static inline double ssNozzle_ThroatOverExit(double k, double ma)
{
	double e = (k + 1.0) / (2.0 * (k - 1.0));
	return ma * pow((k + 1.0) / 2.0, e) / pow(1.0 + 0.5 * (k - 1.0) * ma * ma, e);
}

/** Pk/Pa of eq 18 (isentropic stagnation over static pressure). */
static inline double ssNozzle_ChamberOverExit(double k, double ma)
{
	return pow(1.0 + 0.5 * (k - 1.0) * ma * ma, k / (k - 1.0));
}

/** Mass-flow function kO = sqrt(k) (2/(k+1))^((k+1)/(2(k-1))): choked mdot = kO P S / sqrt(R T). */
static inline double ssNozzle_FlowFunction(double k)
{
	return sqrt(k) * pow(2.0 / (k + 1.0), (k + 1.0) / (2.0 * (k - 1.0)));
}

/** Relative mismatch |a - b| / max(|a|, |b|). */
static inline double ssNozzle_RelDiff(double a, double b)
{
	double m = fmax(fabs(a), fabs(b));
	return m > 0.0 ? fabs(a - b) / m : 0.0;
}

/**
 * Completes the nozzle data from what was given. k, mach, tk, rgas, n are required; of
 * (pk, pa) and of (sa, st) at least one of each pair must be > 0, the other may be 0 and is
 * then derived from eq 18. When both are given they must agree with eq 18 to 1e-3
 * (relative), else the data is refused. Returns 0 or -1 with a reason in err.
 */
static inline int ssNozzle_Complete(ssNozzle *z, char *err, size_t errSize)
{
	const double tol = 1e-3;
	if (!(z->k > 1.0)) {
		snprintf(err, errSize, "k = %g: the ratio of specific heats must be > 1", z->k);
		return -1;
	}
	if (!(z->mach > 1.0)) {
		snprintf(err, errSize, "exit_mach = %g: a supersonic exit (> 1) is required", z->mach);
		return -1;
	}
	if (!(z->tk > 0.0) || !(z->rgas > 0.0) || z->n < 1) {
		snprintf(err, errSize, "chamber_temperature, gas_constant must be > 0 and nozzles >= 1");
		return -1;
	}
	double pr = ssNozzle_ChamberOverExit(z->k, z->mach);
	double ar = ssNozzle_ThroatOverExit(z->k, z->mach);
	if (z->pk > 0.0 && z->pa > 0.0) {
		if (ssNozzle_RelDiff(z->pk / z->pa, pr) > tol) {
			snprintf(err, errSize,
			         "chamber_pressure/exit_pressure = %g but eq 18 gives %g for k = %g, Ma = %g: "
			         "give only one of the two",
			         z->pk / z->pa, pr, z->k, z->mach);
			return -1;
		}
	} else if (z->pk > 0.0) {
		z->pa = z->pk / pr;
	} else if (z->pa > 0.0) {
		z->pk = z->pa * pr;
	} else {
		snprintf(err, errSize, "give chamber_pressure or exit_pressure (> 0)");
		return -1;
	}
	if (z->sa > 0.0 && z->st > 0.0) {
		if (ssNozzle_RelDiff(z->st / z->sa, ar) > tol) {
			snprintf(err, errSize,
			         "throat_area/exit_area = %g but eq 18 gives %g for k = %g, Ma = %g: "
			         "give only one of the two",
			         z->st / z->sa, ar, z->k, z->mach);
			return -1;
		}
	} else if (z->sa > 0.0) {
		z->st = z->sa * ar;
	} else if (z->st > 0.0) {
		z->sa = z->st / ar;
	} else {
		snprintf(err, errSize, "give exit_area or throat_area (> 0)");
		return -1;
	}
	z->kO = ssNozzle_FlowFunction(z->k);
	z->fstar = pow(2.0 / (z->k + 1.0), z->k / (z->k - 1.0));
	z->te = z->tk / (1.0 + 0.5 * (z->k - 1.0) * z->mach * z->mach);
	z->ue = z->mach * sqrt(z->k * z->rgas * z->te);
	z->mdot = z->n * z->kO * z->pk * z->st / sqrt(z->rgas * z->tk);
	/* exit momentum + pressure thrust = Pa Sa (k Ma^2 + 1) = mdot ue + Pa Sa */
	z->thrust = z->n * z->pa * z->sa * (z->k * z->mach * z->mach + 1.0);
	return 0;
}

/** Level (0..1) of the linear build-up law at time t, s: 0 before ignition and after the
 *  burn, t/ramp during the ramp, 1 afterwards. */
static inline double ssNozzle_RampLevel(const ssNozzle *z, double t)
{
	double tau = t - z->ignition;
	if (tau < 0.0 || tau >= z->burn)
		return 0.0;
	if (z->ramp > 0.0 && tau < z->ramp)
		return tau / z->ramp;
	return 1.0;
}

/** Integral of ssNozzle_RampLevel from -inf to t, s (exact). */
static inline double ssNozzle_RampLevelIntegral(const ssNozzle *z, double t)
{
	double tau = fmin(t - z->ignition, z->burn);
	if (tau <= 0.0)
		return 0.0;
	if (z->ramp > 0.0) {
		if (tau < z->ramp)
			return 0.5 * tau * tau / z->ramp;
		return 0.5 * z->ramp + (tau - z->ramp);
	}
	return tau;
}

#endif
