/*
 * The diagonal-inertia path of the equations of motion against the general one.
 *
 * A body without products of inertia takes a fast path (sim.c bodyDynamics: I w and the
 * inverse applied by their diagonals alone); a body with any product takes the general 3x3
 * products. Each case here runs one random tumbling body (random principal moments, rates,
 * attitude, velocity, and a canted rocket's moment) twice: with products exactly 0 (the fast
 * path), and with products of 1e-300 kg m^2 (the general path). Those products change
 * I w and the inverse by about 1e-300 / 20 relative to terms of order 1e-2 and more (rates
 * of at least 0.05 rad/s, moments of inertia of at most 300 kg m^2), some 290 orders of
 * magnitude below the last bit of every sum, so the general path's numbers are the fast
 * path's bit for bit (up to the sign of a zero): every history value must be equal (==),
 * no tolerance. A fast path that divided by I[k][k] instead of multiplying by the
 * inverse's diagonal, dropped the gyroscopic term or mixed an index would differ by at least
 * an ulp somewhere in 100 samples of 10+ columns.
 */
#include "sstest.h"

static unsigned long long rngState = 0x9e3779b97f4a7c15ull;

static double uniform(double lo, double hi)
{
	rngState = rngState * 6364136223846793005ull + 1442695040888963407ull;
	return lo + (hi - lo) * (double)(rngState >> 11) * 0x1.0p-53;
}

/* a rate component of magnitude in [0.05, hi] and random sign */
static double rate(double hi) { return (uniform(0, 1) < 0.5 ? -1 : 1) * uniform(0.05, hi); }

static int runCase(ssRegistry *reg, const double I[3], const double w[3], const double euler[3], const double v[3],
                   const char *products, sstRun *r)
{
	char text[2048];
	snprintf(text, sizeof text,
	         "name: diagonal\n"
	         "time: {end: 1 s, output_step: 10 ms}\n"
	         "integrator: {plugin: dopri5, rtol: 1e-10, atol: 1e-12}\n"
	         "bodies:\n"
	         "  - name: tumbler\n"
	         "    mass: 400 kg\n"
	         "    inertia: {Ix: %.17g kg m^2, Iy: %.17g kg m^2, Iz: %.17g kg m^2, Ixy: %s kg m^2, Ixz: %s kg m^2,\n"
	         "              Iyz: %s kg m^2}\n"
	         "    initial: {rate: [%.17g rad/s, %.17g rad/s, %.17g rad/s], euler: [%.17g rad, %.17g rad, %.17g rad],\n"
	         "              velocity: [%.17g m/s, %.17g m/s, %.17g m/s]}\n"
	         "mechanisms:\n"
	         "  - {plugin: solid_rocket, name: spin, count: 2, body: tumbler, impulse: 300 N s, t0: 100 ms, t1: 150 ms,\n"
	         "     t2: 700 ms, t3: 800 ms, station: -0.4 m, radius: 0.5 m, azimuth: 30 deg, cant: 25 deg}\n"
	         "forces:\n"
	         "  - {plugin: gravity, g: [-9.5 m/s^2, 0.3 m/s^2, 0 m/s^2]}\n",
	         I[0], I[1], I[2], products, products, products, w[0], w[1], w[2], euler[0], euler[1], euler[2], v[0], v[1],
	         v[2]);
	char *path = sst_write_temp(text);
	ssScenario *s = sst_load(path, reg);
	unlink(path);
	free(path);
	SST_CHECK(s != NULL, "scenario with products %s loads", products);
	if (!s) return -1;
	int rc = sst_run(s, r);
	SST_CHECK(rc == 0, "run with products %s succeeds", products);
	ssScenario_Destroy(s);
	return rc;
}

int main(void)
{
	ssRegistry *reg = ssCreateRegistry(1);
	const int cases = 12;
	int compared = 0, differing = 0;
	double largest = 0;
	for (int c = 0; c < cases; ++c) {
		/* principal moments that a real body can have (each at most the sum of the others) */
		double I[3];
		do {
			for (int k = 0; k < 3; ++k) I[k] = uniform(20, 300);
		} while (I[0] > I[1] + I[2] || I[1] > I[0] + I[2] || I[2] > I[0] + I[1]);
		double w[3] = {rate(3.0), rate(1.0), rate(1.0)};
		double euler[3] = {uniform(-3, 3), uniform(-1.4, 1.4), uniform(-3, 3)};
		double v[3] = {uniform(-5, 5), uniform(-5, 5), uniform(-5, 5)};
		sstRun fast, general;
		if (runCase(reg, I, w, euler, v, "0", &fast) != 0) continue;
		if (runCase(reg, I, w, euler, v, "1e-300", &general) != 0) {
			sst_free(&fast);
			continue;
		}
		SST_CHECK(fast.rows == general.rows && fast.cols == general.cols && fast.rows == 101,
		          "case %d: both runs give 101 samples of the same columns (%d x %d, %d x %d)", c, fast.rows, fast.cols,
		          general.rows, general.cols);
		if (fast.rows == general.rows && fast.cols == general.cols)
			for (int i = 0; i < fast.rows; ++i)
				for (int j = 0; j < fast.cols; ++j) {
					double a = sst_at(&fast, i, j), b = sst_at(&general, i, j);
					compared++;
					if (a == b || (isnan(a) && isnan(b))) continue;
					if (differing++ < 5)
						fprintf(stderr, "case %d, t row %d, %s: fast %.17g, general %.17g\n", c, i, fast.names[j], a, b);
					largest = fmax(largest, fabs(a - b));
				}
		/* the case must have tumbled: a test of a body at rest could not fail */
		int cq = sst_col(&fast, "tumbler.q[rad/s]");
		SST_CHECK(cq >= 0 && fabs(sst_at(&fast, fast.rows - 1, cq) - sst_at(&fast, 0, cq)) > 1e-6,
		          "case %d: the transverse rate changes", c);
		sst_free(&fast);
		sst_free(&general);
	}
	printf("info %d history values compared over %d cases, %d differ (largest difference %.3g)\n", compared, cases,
	       differing, largest);
	SST_CHECK(compared >= cases * 101 * 10, "every case compared (%d values)", compared);
	SST_CHECK(differing == 0, "the diagonal path equals the general path bit for bit (%d values differ, by up to %.3g)",
	          differing, largest);
	ssRegistry_Destroy(reg);
	if (sst_failures) fprintf(stderr, "%d failure(s)\n", sst_failures);
	return sst_finish(sst_failures);
}
