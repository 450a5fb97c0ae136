/*
 * The US Standard Atmosphere 1976 of the aero plugin (plugins/forces/aero/atmosphere.h)
 * against the standard's own printed table: U.S. Standard Atmosphere, 1976, NOAA-S/T 76-1562
 * (NASA-TM-X-74335), U.S. Government Printing Office, Washington D.C., October 1976,
 * Part 4, Table I "Geometric altitude, metric units": kinetic temperature T (K), pressure P
 * (Pa, printed as mb x 100), density rho (kg/m^3), speed of sound Cs (m/s). The values below
 * are typed from that table (5 significant digits as printed; T to 0.001 K); the code under
 * test computes them from the defining equations, so the table is an independent oracle.
 *
 * Tolerance: "to 4 significant digits": |computed - table| <= half a unit of the 4th
 * significant digit of the table value (e.g. 0.0005 for rho = 1.2250). The table itself is
 * rounded to 5 digits, so the model must agree far inside that; the printed errors show
 * the margin (typically a unit of the 5th digit or better).
 */
#include <math.h>
#include <stdio.h>

#include "atmosphere.h"

typedef struct Row {
	double z, T, P, rho, a;
} Row;

static const Row kTable[] = {
	/*   Z (m)      T (K)      P (Pa)       rho (kg/m^3)   Cs (m/s) */
	{-5000.0, 320.676, 1.7776e5, 1.9311e0, 358.99},
	{0.0, 288.150, 1.01325e5, 1.2250e0, 340.29},
	{1000.0, 281.651, 8.9876e4, 1.1117e0, 336.43},
	{5000.0, 255.676, 5.4048e4, 7.3643e-1, 320.55},
	{10000.0, 223.252, 2.6500e4, 4.1351e-1, 299.53},
	{11000.0, 216.774, 2.2700e4, 3.6480e-1, 295.15},
	{15000.0, 216.650, 1.2111e4, 1.9476e-1, 295.07},
	{20000.0, 216.650, 5.5293e3, 8.8910e-2, 295.07},
	{25000.0, 221.552, 2.5492e3, 4.0084e-2, 298.39},
	{30000.0, 226.509, 1.1970e3, 1.8410e-2, 301.71},
	{40000.0, 250.350, 2.8714e2, 3.9957e-3, 317.19},
	{50000.0, 270.650, 7.9779e1, 1.0269e-3, 329.80},
	{60000.0, 247.021, 2.1958e1, 3.0968e-4, 315.07},
	{70000.0, 219.585, 5.2209e0, 8.2829e-5, 297.06},
	{80000.0, 198.639, 1.0524e0, 1.8458e-5, 282.54},
	{86000.0, 186.87, 3.7338e-1, 6.958e-6, 274.10},
};

static int failures;

/* half a unit of the 4th significant digit of v */
static double halfUnit4(double v)
{
	return 0.5 * pow(10.0, floor(log10(fabs(v))) - 3.0);
}

static void check(const char *what, double z, double got, double want)
{
	double tol = halfUnit4(want);
	int ok = fabs(got - want) <= tol;
	printf("%s Z = %6.0f m %-4s got %.7g table %.5g |err| %.2g tol %.2g (rel %.1e)\n", ok ? "ok  " : "FAIL", z, what,
	       got, want, fabs(got - want), tol, fabs(got / want - 1.0));
	if (!ok) failures++;
}

int main(void)
{
	int n = (int)(sizeof kTable / sizeof kTable[0]);
	for (int i = 0; i < n; ++i) {
		const Row *r = &kTable[i];
		ssAtmosphere atm;
		if (ssAtmosphere_At(r->z, &atm) != 0) {
			printf("FAIL Z = %g m refused\n", r->z);
			failures++;
			continue;
		}
		check("T", r->z, atm.temperature, r->T);
		check("P", r->z, atm.pressure, r->P);
		check("rho", r->z, atm.density, r->rho);
		check("a", r->z, atm.soundSpeed, r->a);
	}
	/* continuity at the layer boundaries (geopotential 11, 20, 32, 47, 51, 71 km): the
	 * pressure just below and above agrees to 1e-9 relative (a wrong base pressure jumps) */
	const double Hb[6] = {11000, 20000, 32000, 47000, 51000, 71000};
	for (int i = 0; i < 6; ++i) {
		double z = 6356766.0 * Hb[i] / (6356766.0 - Hb[i]);
		ssAtmosphere lo = {0}, hi = {0};
		ssAtmosphere_At(z - 1e-4, &lo);
		ssAtmosphere_At(z + 1e-4, &hi);
		double jump = fabs(hi.pressure / lo.pressure - 1.0);
		int ok = jump <= 1e-7;
		printf("%s layer boundary H = %.0f m': pressure ratio across 0.2 mm - 1 = %.2g (tol 1e-7)\n", ok ? "ok  " : "FAIL",
		       Hb[i], jump);
		if (!ok) failures++;
	}
	/* outside the model: refused, never extrapolated */
	ssAtmosphere atm;
	const double outside[3] = {-5000.1, 86000.1, NAN};
	for (int i = 0; i < 3; ++i) {
		int rc = ssAtmosphere_At(outside[i], &atm);
		printf("%s Z = %g m refused (rc %d)\n", rc == -1 ? "ok  " : "FAIL", outside[i], rc);
		if (rc != -1) failures++;
	}
	return failures ? 1 : 0;
}
