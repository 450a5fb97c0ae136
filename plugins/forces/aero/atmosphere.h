/*
 * U.S. Standard Atmosphere, 1976 (NOAA-S/T 76-1562, NASA-TM-X-74335), from -5 km to 86 km
 * geometric altitude, in closed form (the standard's own defining equations, section 1.2 and
 * 1.3 there), so no table is interpolated:
 *
 *   geopotential altitude  H = r0 Z / (r0 + Z),  r0 = 6 356 766 m          (eq 18)
 *   molecular-scale temperature, linear in H in seven layers:
 *     TM = TM_b + L_b (H - H_b)                                               (eq 23)
 *   pressure (hydrostatic with a perfect gas):
 *     L_b != 0: P = P_b [TM_b / TM]^(g0' M0 / (R* L_b))                       (eq 33a)
 *     L_b  = 0: P = P_b exp(-g0' M0 (H - H_b) / (R* TM_b))                    (eq 33b)
 *   density rho = P M0 / (R* TM),  speed of sound a = sqrt(gamma R* TM / M0)  (eqs 42, 50)
 *   kinetic temperature T = TM M / M0; the ratio M / M0 is 1 below 80 km and falls to
 *     0.999579 at 86 km (the standard's Table 8, linear between its 0.5 km rows).
 * Constants (Table 2 and 3 there): g0' = 9.80665 m^2/(s^2 m'), M0 = 28.9644 kg/kmol,
 * R* = 8314.32 J/(kmol K), gamma = 1.40, base values TM_b = 288.15 K, P_b = 101325 Pa at
 * H = 0. The base pressures of the upper layers are computed from the ones below (as the
 * standard derives them), not typed in.
 *
 * Header only (static inline): the aero plugin includes it and plugins never link the core;
 * tests/aero checks it against the standard's printed table values.
 */
#ifndef SS_ATMOSPHERE_H
#define SS_ATMOSPHERE_H

#include <math.h>

#define SS_ATM_ZMIN (-5000.0)  /**< lowest geometric altitude of the model, m */
#define SS_ATM_ZMAX 86000.0    /**< highest geometric altitude of the model, m */

typedef struct ssAtmosphere {
	double temperature; /**< kinetic temperature T, K */
	double pressure;    /**< Pa */
	double density;     /**< kg/m^3 */
	double soundSpeed;  /**< m/s */
} ssAtmosphere;

/** M/M0 between 80 and 86 km geometric altitude, every 0.5 km (the standard's Table 8). */
static inline double ssAtm_MolecularWeightRatio(double z)
{
	static const double ratio[13] = {1.000000, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909, 0.999870,
	                                 0.999829, 0.999786, 0.999741, 0.999694, 0.999641, 0.999579};
	if (z <= 80000.0) return 1.0;
	double u = (z - 80000.0) / 500.0;
	int i = (int)u;
	if (i >= 12) return ratio[12];
	return ratio[i] + (u - i) * (ratio[i + 1] - ratio[i]);
}

/** Fills *out at geometric altitude z (m). Returns 0, or -1 outside [-5 km, 86 km] or NaN. */
static inline int ssAtmosphere_At(double z, ssAtmosphere *out)
{
	if (!(z >= SS_ATM_ZMIN && z <= SS_ATM_ZMAX)) return -1;
	static const double r0 = 6356766.0, g0 = 9.80665, M0 = 28.9644, Rstar = 8314.32, gam = 1.40;
	/* layer bases, geopotential m', and lapse rates, K/m' (Table 4 there) */
	static const double Hb[8] = {0.0, 11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0, 84852.0};
	static const double Lb[7] = {-0.0065, 0.0, 0.0010, 0.0028, 0.0, -0.0028, -0.0020};
	const double gmr = g0 * M0 / Rstar; /* K/m' */
	double H = r0 * z / (r0 + z);
	double TMb = 288.15, Pb = 101325.0;
	int b = 0;
	/* walk up to H's layer, carrying the base temperature and pressure; below 0 the first
	 * layer's lapse rate continues (the standard tabulates to -5 km that way) */
	while (b < 6 && H > Hb[b + 1]) {
		double dH = Hb[b + 1] - Hb[b];
		double TMt = TMb + Lb[b] * dH;
		Pb = Lb[b] != 0.0 ? Pb * pow(TMb / TMt, gmr / Lb[b]) : Pb * exp(-gmr * dH / TMb);
		TMb = TMt;
		++b;
	}
	double dH = H - Hb[b];
	double TM = TMb + Lb[b] * dH;
	double P = Lb[b] != 0.0 ? Pb * pow(TMb / TM, gmr / Lb[b]) : Pb * exp(-gmr * dH / TMb);
	out->temperature = TM * ssAtm_MolecularWeightRatio(z);
	out->pressure = P;
	out->density = P * M0 / (Rstar * TM);
	out->soundSpeed = sqrt(gam * Rstar * TM / M0);
	return 0;
}

#endif
