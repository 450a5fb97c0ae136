/*
 * Benchmark: the core's overhead against a hand-written, single-file program of the same
 * cold separation (two stages, 6 bolts, 2 retro + 2 rolling rockets, uniform gravity, 2 s,
 * Dormand-Prince 5(4) at rtol 1e-8 stepping onto every thrust corner). Both run in this one
 * process, so their ratio is meaningful on a noisy shared machine; the target is that
 * stagesep stays within 1.5 times the hand-written cost per run (plugin dispatch, parsing
 * and recording must not dominate).
 *
 * The stagesep side parses its scenario once (as a campaign does) and runs it with no
 * recorder; output_step equals the run length, as the hand-written program has no output.
 * The hand-written physics follows the nominal examples/paper_cold.yaml (no dispersions,
 * no geometry), with the bolt forces along each body's own axis (the plugin uses body_a's
 * axis for both: identical while aligned). Prints figures; not a test.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "scenario/scenario.h"
#include "sim/sim.h"
#include "sstmp.h"

static double now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ------------------------------ hand-written model ------------------------------ */

#define NS 26
static long evals;

typedef struct Rocket {
	int body;
	double I, t0, t1, t2, t3, droop, r[3], dir[3], h;
} Rocket;

static Rocket rockets[4];
static const double mass[2] = {2000, 500}, inertia[2][3] = {{2500, 25000, 25000}, {50, 200, 200}};

static double trapezoid(const Rocket *k, double t)
{
	if (t <= k->t0 || t >= k->t3) return 0;
	if (t < k->t1) return k->h * (t - k->t0) / (k->t1 - k->t0);
	if (t < k->t2) return k->h - (t - k->t1) * k->droop;
	return (k->h - (k->t2 - k->t1) * k->droop) * (k->t3 - t) / (k->t3 - k->t2);
}

static void setupRockets(void)
{
	const double pi = acos(-1.0);
	for (int i = 0; i < 4; ++i) {
		Rocket *k = &rockets[i];
		int retro = i < 2;
		double az = (retro ? 90.0 : 0.0) * pi / 180 + (i % 2) * pi;
		double cant = (retro ? -10.0 : 90.0) * pi / 180;
		k->body = retro ? 0 : 1;
		k->I = retro ? 3000 : 1150;
		k->t0 = 0.030;
		k->t1 = retro ? 0.045 : 0.075;
		k->t2 = retro ? 0.290 : 1.225;
		k->t3 = retro ? 0.330 : 1.275;
		k->droop = retro ? 2000 : 0;
		double d = retro ? 0.65 : 0.55, L = retro ? 2.0 : -0.2;
		k->r[0] = L;
		k->r[1] = d * cos(az);
		k->r[2] = d * sin(az);
		if (retro) { /* aft, radial cant */
			k->dir[0] = -cos(cant);
			k->dir[1] = sin(cant) * cos(az);
			k->dir[2] = sin(cant) * sin(az);
		} else { /* tangential */
			k->dir[0] = cos(cant);
			k->dir[1] = -sin(cant) * sin(az);
			k->dir[2] = sin(cant) * cos(az);
		}
		double a = k->t1 - k->t0, b = k->t2 - k->t1, c = k->t3 - k->t2;
		k->h = (k->I + 0.5 * b * b * k->droop + 0.5 * b * c * k->droop) / (0.5 * a + b + 0.5 * c);
	}
}

static void dcmOf(const double *q, double m[3][3])
{
	double n = 1.0 / sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
	double w = q[0] * n, x = q[1] * n, y = q[2] * n, z = q[3] * n;
	m[0][0] = 1 - 2 * (y * y + z * z), m[0][1] = 2 * (x * y - w * z), m[0][2] = 2 * (x * z + w * y);
	m[1][0] = 2 * (x * y + w * z), m[1][1] = 1 - 2 * (x * x + z * z), m[1][2] = 2 * (y * z - w * x);
	m[2][0] = 2 * (x * z - w * y), m[2][1] = 2 * (y * z + w * x), m[2][2] = 1 - 2 * (x * x + y * y);
}

static void addForce(double F[3], double M[3], const double f[3], const double r[3])
{
	for (int k = 0; k < 3; ++k) F[k] += f[k];
	M[0] += r[1] * f[2] - r[2] * f[1];
	M[1] += r[2] * f[0] - r[0] * f[2];
	M[2] += r[0] * f[1] - r[1] * f[0];
}

static void rhs(double t, const double *y, double *dy)
{
	evals++;
	const double pi = acos(-1.0);
	double F[2][3] = {{0}}, M[2][3] = {{0}}, C[2][3][3];
	for (int b = 0; b < 2; ++b) dcmOf(y + 13 * b + 3, C[b]);
	for (int b = 0; b < 2; ++b) { /* gravity -9.5 m/s^2 along E x, into B */
		double gE[3] = {-9.5 * mass[b], 0, 0}, gB[3], z[3] = {0, 0, 0};
		for (int i = 0; i < 3; ++i) gB[i] = C[b][0][i] * gE[0] + C[b][1][i] * gE[1] + C[b][2][i] * gE[2];
		addForce(F[b], M[b], gB, z);
	}
	const double tb0 = 0.002, tb1 = 0.00225, tb2 = 0.0025, peak = 2 * 17.0 / (tb2 - tb0);
	double fb = t <= tb0 || t >= tb2 ? 0 : t < tb1 ? peak * (t - tb0) / (tb1 - tb0) : peak * (tb2 - t) / (tb2 - tb1);
	if (fb > 0)
		for (int i = 0; i < 6; ++i) {
			double az = i * pi / 3, ra[3] = {2.5, 0.6 * cos(az), 0.6 * sin(az)}, rb[3] = {-0.5, ra[1], ra[2]};
			double fa[3] = {-fb, 0, 0}, fbb[3] = {fb, 0, 0};
			addForce(F[0], M[0], fa, ra);
			addForce(F[1], M[1], fbb, rb);
		}
	for (int i = 0; i < 4; ++i) {
		const Rocket *k = &rockets[i];
		double T = trapezoid(k, t);
		if (T == 0) continue;
		double f[3] = {T * k->dir[0], T * k->dir[1], T * k->dir[2]};
		addForce(F[k->body], M[k->body], f, k->r);
	}
	for (int b = 0; b < 2; ++b) {
		const double *yb = y + 13 * b, *q = yb + 3, *v = yb + 7, *w = yb + 10;
		double *d = dy + 13 * b;
		for (int i = 0; i < 3; ++i) d[i] = C[b][i][0] * v[0] + C[b][i][1] * v[1] + C[b][i][2] * v[2];
		d[3] = -0.5 * (q[1] * w[0] + q[2] * w[1] + q[3] * w[2]);
		d[4] = 0.5 * (q[0] * w[0] + q[2] * w[2] - q[3] * w[1]);
		d[5] = 0.5 * (q[0] * w[1] + q[3] * w[0] - q[1] * w[2]);
		d[6] = 0.5 * (q[0] * w[2] + q[1] * w[1] - q[2] * w[0]);
		d[7] = F[b][0] / mass[b] - (w[1] * v[2] - w[2] * v[1]);
		d[8] = F[b][1] / mass[b] - (w[2] * v[0] - w[0] * v[2]);
		d[9] = F[b][2] / mass[b] - (w[0] * v[1] - w[1] * v[0]);
		const double *I = inertia[b];
		d[10] = (M[b][0] - (I[2] - I[1]) * w[1] * w[2]) / I[0];
		d[11] = (M[b][1] - (I[0] - I[2]) * w[2] * w[0]) / I[1];
		d[12] = (M[b][2] - (I[1] - I[0]) * w[0] * w[1]) / I[2];
	}
}

/* Dormand-Prince 5(4), FSAL, standard controller; restarts at every breakpoint. */
static void handwrittenRun(double *yOut)
{
	static const double c2 = 1. / 5, c3 = 3. / 10, c4 = 4. / 5, c5 = 8. / 9;
	static const double a21 = 1. / 5, a31 = 3. / 40, a32 = 9. / 40, a41 = 44. / 45, a42 = -56. / 15, a43 = 32. / 9,
	                    a51 = 19372. / 6561, a52 = -25360. / 2187, a53 = 64448. / 6561, a54 = -212. / 729,
	                    a61 = 9017. / 3168, a62 = -355. / 33, a63 = 46732. / 5247, a64 = 49. / 176, a65 = -5103. / 18656,
	                    a71 = 35. / 384, a73 = 500. / 1113, a74 = 125. / 192, a75 = -2187. / 6784, a76 = 11. / 84;
	static const double e1 = 71. / 57600, e3 = -71. / 16695, e4 = 71. / 1920, e5 = -17253. / 339200, e6 = 22. / 525,
	                    e7 = -1. / 40;
	double bps[32];
	int nb = 0;
	bps[nb++] = 0.002, bps[nb++] = 0.00225, bps[nb++] = 0.0025;
	for (int i = 0; i < 4; ++i) bps[nb++] = rockets[i].t0, bps[nb++] = rockets[i].t1, bps[nb++] = rockets[i].t2, bps[nb++] = rockets[i].t3;
	for (int i = 0; i < nb; ++i)
		for (int j = i + 1; j < nb; ++j)
			if (bps[j] < bps[i]) {
				double x = bps[i];
				bps[i] = bps[j];
				bps[j] = x;
			}
	bps[nb++] = 2.0;
	double y[NS] = {0}, k1[NS], k2[NS], k3[NS], k4[NS], k5[NS], k6[NS], k7[NS], yt[NS], yn[NS];
	y[3] = 1, y[13] = 3, y[16] = 1;
	double t = 0, h = 1e-4, rtol = 1e-8, atol = 1e-10;
	int ib = 0;
	rhs(t, y, k1);
	while (t < 2.0) {
		while (ib < nb && bps[ib] <= t) ib++;
		double tl = bps[ib];
		int last = 0;
		if (t + h >= tl) {
			h = tl - t;
			last = 1;
		}
		for (int i = 0; i < NS; ++i) yt[i] = y[i] + h * a21 * k1[i];
		rhs(t + c2 * h, yt, k2);
		for (int i = 0; i < NS; ++i) yt[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
		rhs(t + c3 * h, yt, k3);
		for (int i = 0; i < NS; ++i) yt[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
		rhs(t + c4 * h, yt, k4);
		for (int i = 0; i < NS; ++i) yt[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
		rhs(t + c5 * h, yt, k5);
		for (int i = 0; i < NS; ++i) yt[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
		rhs(t + h, yt, k6);
		for (int i = 0; i < NS; ++i) yn[i] = y[i] + h * (a71 * k1[i] + a73 * k3[i] + a74 * k4[i] + a75 * k5[i] + a76 * k6[i]);
		/* a step landing on a breakpoint evaluates its last stage just before it */
		rhs(last ? nextafter(t + h, 0) : t + h, yn, k7);
		double err = 0;
		for (int i = 0; i < NS; ++i) {
			double sc = atol + rtol * fmax(fabs(y[i]), fabs(yn[i]));
			double e = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]) / sc;
			err += e * e;
		}
		err = sqrt(err / NS);
		double fac = err > 0 ? fmin(10.0, fmax(0.2, 0.9 * pow(err, -0.2))) : 10.0;
		if (err <= 1.0) {
			t = last ? tl : t + h;
			memcpy(y, yn, sizeof y);
			if (last) rhs(t, y, k1); /* restart after the corner */
			else memcpy(k1, k7, sizeof k1);
		}
		h *= fac;
	}
	memcpy(yOut, y, sizeof y);
}

/* --------------------------------- stagesep side --------------------------------- */

static const char *scenarioText =
	"name: overhead\n"
	"time: {end: 2 s, output_step: 2 s}\n"
	"integrator: {plugin: dopri5, rtol: 1e-8, atol: 1e-10}\n"
	"bodies:\n"
	"  - {name: lower, mass: 2000 kg, inertia: {Ix: 2500, Iy: 25000, Iz: 25000}}\n"
	"  - {name: upper, mass: 500 kg, inertia: {Ix: 50, Iy: 200, Iz: 200}, initial: {position: [3, 0, 0]}}\n"
	"mechanisms:\n"
	"  - {plugin: pyro_bolt, name: bolts, count: 6, body_a: lower, body_b: upper, impulse: 17 N s, t0: 2 ms,\n"
	"     rise: 0.25 ms, duration: 0.5 ms, radius: 0.6 m, x_a: 2.5 m, x_b: -0.5 m}\n"
	"  - {plugin: solid_rocket, name: retro, preset: retro, count: 2, body: lower, impulse: 3000 N s, t0: 30 ms,\n"
	"     t1: 45 ms, t2: 290 ms, t3: 330 ms, droop_rate: 2000 N/s, station: 2.0 m, radius: 0.65 m,\n"
	"     azimuth: 90 deg, cant: -10 deg}\n"
	"  - {plugin: solid_rocket, name: rolling, preset: rolling, count: 2, body: upper, impulse: 1150 N s, t0: 30 ms,\n"
	"     t1: 75 ms, t2: 1.225 s, t3: 1.275 s, station: -0.2 m, radius: 0.55 m, cant: 90 deg}\n"
	"forces:\n"
	"  - {plugin: gravity, g: [-9.5, 0, 0]}\n";

int main(int argc, char **argv)
{
	int runs = argc > 1 ? atoi(argv[1]) : 2000;
	setupRockets();
	double yh[NS] = {0};
	double best = 1e30;
	for (int i = 0; i < runs; ++i) {
		evals = 0;
		double a = now();
		handwrittenRun(yh);
		best = fmin(best, now() - a);
	}
	long handEvals = evals;

	char *path = sst_mkstemp("overhead_", ".yaml");
	FILE *fp = fopen(path, "w");
	if (!fp || fputs(scenarioText, fp) < 0 || fclose(fp) != 0) {
		fprintf(stderr, "bench_core_overhead: cannot write %s\n", path);
		return 1;
	}
	ssDiag d;
	ssDiag_Init(&d);
	ssRegistry *reg = ssCreateRegistry(1);
	double t0 = now();
	ssScenario *s = ssLoadScenario(path, reg, &d);
	double parse = now() - t0;
	remove(path);
	free(path);
	sst_finish(0);
	if (!s) {
		ssDiag_Print(&d, stderr);
		return 1;
	}
	ssRunOptions opt = ssDefaultRunOptions();
	opt.quiet = 1;
	opt.recordChannels = 0;
	ssRunOutcome out;
	double bestCore = 1e30;
	for (int i = 0; i < runs; ++i) {
		double a = now();
		if (ssSimulate(s, &opt, NULL, &out, &d) != 0 || out.status != SS_RUN_OK) {
			fprintf(stderr, "run failed: %s\n", out.message);
			return 1;
		}
		bestCore = fmin(bestCore, now() - a);
	}
	printf("cold separation, 2 s, dopri5 rtol 1e-8, best of %d runs each (one process)\n", runs);
	printf("  hand-written  %8.3f ms/run  %5ld evaluations  %.3f us/evaluation  upper x(2 s) %.6f m\n", best * 1e3,
	       handEvals, best / (double)handEvals * 1e6, yh[13]);
	printf("  stagesep      %8.3f ms/run  %5ld evaluations  %.3f us/evaluation  upper x(2 s) %.6f m\n", bestCore * 1e3,
	       out.stats.evaluations, bestCore / (double)out.stats.evaluations * 1e6, out.final[1].position[0]);
	printf("  ratio per run %.2f (target <= 1.5), per evaluation %.2f; scenario parsed once in %.3f ms\n",
	       bestCore / best, (bestCore / (double)out.stats.evaluations) / (best / (double)handEvals), parse * 1e3);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssDiag_Free(&d);
	return 0;
}
