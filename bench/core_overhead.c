/*
 * Benchmark: the core's overhead against a hand-written, single-file program of the same
 * cold separation (two stages, 6 bolts, 2 retro + 2 rolling rockets, uniform gravity, 2 s,
 * Dormand-Prince 5(4) at rtol 1e-8 stepping onto every thrust corner). Both run in this one
 * process, interleaved, so their ratios are meaningful on a noisy shared machine. The project
 * rule: stagesep within 1.25 times the hand-written cost per run, on two figures:
 *  - integration only: the hand-written program integrates; stagesep runs with its outcome
 *    tracking switched off (ssSim_SetOutcomeTracking(0)): plugin dispatch, kinematics and
 *    the loop's bookkeeping against inline physics;
 *  - the full run: stagesep as it always runs, against the hand-written program with the
 *    same outcome tracking written out (trackStep: the same quantities at the same points,
 *    the same parabola tests and golden-section/bisection searches on Hairer's dense output).
 * The hand-written step-size controller is the plain one (stagesep's dopri5 has the PI
 * controller): both take 1212 evaluations, and their results agree to the integration
 * tolerance (upper stage x(2 s) to 1e-6 m, its unwrapped roll to about 1e-8 rad).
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

/* ------------- hand-written outcome tracking (the work stagesep's tracking does) -------------
 * At every step end (exact state and FSAL derivative) and mid-step (dense output): the
 * largest tip-off rate and coning angle per body (coning where |p| >= max(0.1 wT, 30 deg/s),
 * atan2 only on a new maximum), the least interface gap and CG distance and the largest axis
 * angle of the pair, the largest lateral and angular accelerations at the step ends, roll and
 * yaw unwrapped; a peak (minimum) inside a step whose parabola through start, middle and end
 * beats the best so far is located by golden section on the dense output to 1e-9 of the step,
 * a spin-up edge of the coning by bisection, a fast-turning step gets unwrap points. */
typedef struct Track {
	double maxTip[2], maxCon[2], conNum[2], conDen[2];
	int conSeen[2];
	double minGap, maxAxis, minDist, maxLat[2], maxAng[2];
	double unwrapped[2][2], raw[2][2];
	double last[2][2], gapLast, distLast, spinLast; /* at the last step end */
} Track;

static const double kPlaneA = 1.5, kPlaneB = -1.5; /* the CG midpoint at t = 0, on each axis */
static const double kMinSpinRatio = 0.1, kMinSpinRate = 30.0 * 3.14159265358979323846 / 180.0;

typedef struct Dense {
	double r1[NS], r2[NS], r3[NS], r4[NS], r5[NS], t0, h;
} Dense;

static void denseAt(const Dense *D, double t, double *y)
{
	const double th = (t - D->t0) / D->h, th1 = 1.0 - th;
	for (int i = 0; i < NS; ++i) y[i] = D->r1[i] + th * (D->r2[i] + th1 * (D->r3[i] + th * (D->r4[i] + th1 * D->r5[i])));
}

static double tipOf(const double *y, int b) { return sqrt(y[13 * b + 11] * y[13 * b + 11] + y[13 * b + 12] * y[13 * b + 12]); }

static int spinning(const double *y, int b, double tip)
{
	return fabs(y[13 * b + 10]) >= fmax(kMinSpinRatio * tip, kMinSpinRate);
}

static double coningOf(const double *y, int b)
{
	double tip = tipOf(y, b);
	return spinning(y, b, tip) ? atan2(inertia[b][1] * tip, inertia[b][0] * fabs(y[13 * b + 10])) : NAN;
}

static void trackPoint(Track *k, const double *y)
{
	for (int b = 0; b < 2; ++b) {
		double tip = tipOf(y, b);
		if (tip > k->maxTip[b]) k->maxTip[b] = tip;
		if (!spinning(y, b, tip)) continue;
		double num = inertia[b][1] * tip, den = inertia[b][0] * fabs(y[13 * b + 10]);
		if (!k->conSeen[b]++ || num * k->conDen[b] > k->conNum[b] * den) {
			k->conNum[b] = num, k->conDen[b] = den;
			k->maxCon[b] = atan2(num, den);
		}
	}
}

/* the pair's gap (and axis angle) and CG distance */
static double gapOf(const double *y, double *axisAngle)
{
	double A[3][3], B[3][3];
	dcmOf(y + 3, A);
	dcmOf(y + 16, B);
	double axial = 0, dot = 0, c[3];
	for (int i = 0; i < 3; ++i) axial += A[i][0] * (y[13 + i] - y[i]), dot += A[i][0] * B[i][0];
	if (axisAngle) {
		c[0] = A[1][0] * B[2][0] - A[2][0] * B[1][0];
		c[1] = A[2][0] * B[0][0] - A[0][0] * B[2][0];
		c[2] = A[0][0] * B[1][0] - A[1][0] * B[0][0];
		*axisAngle = atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), dot);
	}
	return axial + kPlaneB * dot - kPlaneA;
}

static double distOf(const double *y)
{
	double d0 = y[13] - y[0], d1 = y[14] - y[1], d2 = y[15] - y[2];
	return sqrt(d0 * d0 + d1 * d1 + d2 * d2);
}

static void unwrapAt(Track *k, const double *y, int first)
{
	for (int b = 0; b < 2; ++b) {
		double m[3][3], raw[2];
		dcmOf(y + 13 * b + 3, m);
		raw[0] = atan2(m[2][1], m[2][2]);
		raw[1] = atan2(m[1][0], m[0][0]);
		for (int a = 0; a < 2; ++a) {
			double d = raw[a] - k->raw[b][a];
			if (fabs(d) >= acos(-1.0)) d = remainder(d, 2 * acos(-1.0));
			k->unwrapped[b][a] = first ? raw[a] : k->unwrapped[b][a] + d;
			k->raw[b][a] = raw[a];
		}
	}
}

static double spinOf(const double *y)
{
	double w = 0;
	for (int b = 0; b < 2; ++b) {
		const double *r = y + 13 * b + 10;
		double wb = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
		if (wb > w) w = wb;
	}
	return w;
}

/* quantity q at t: 0 tip-off, 1 coning (body b), 2 gap, 3 distance */
static double quantityAt(const Dense *D, double t, int b, int q)
{
	double y[NS];
	denseAt(D, t, y);
	return q == 0 ? tipOf(y, b) : q == 1 ? coningOf(y, b) : q == 2 ? gapOf(y, NULL) : distOf(y);
}

/* golden section for a maximum (sign 1) or minimum (sign -1) of quantity q in [a, b] */
static double golden(const Dense *D, double lo, double hi, int b, int q, double sign, double *tBest)
{
	const double gr = 0.5 * (sqrt(5.0) - 1.0), h = hi - lo;
	double c = hi - gr * (hi - lo), d = lo + gr * (hi - lo);
	double fc = sign * quantityAt(D, c, b, q), fd = sign * quantityAt(D, d, b, q);
	for (int it = 0; it < 60 && hi - lo > 1e-9 * h; ++it) {
		if (fc > fd) {
			hi = d, d = c, fd = fc, c = hi - gr * (hi - lo);
			fc = sign * quantityAt(D, c, b, q);
		} else {
			lo = c, c = d, fc = fd, d = lo + gr * (hi - lo);
			fd = sign * quantityAt(D, d, b, q);
		}
	}
	*tBest = fc > fd ? c : d;
	return sign * (fc > fd ? fc : fd);
}

/* does the parabola through f0, fm, f1 (sign: 1 maxima, -1 minima) peak inside beyond best? */
static int peakInside(double f0, double fm, double f1, double sign, double best)
{
	f0 *= sign, fm *= sign, f1 *= sign, best *= sign;
	double a2 = 2 * (f0 - 2 * fm + f1), b1 = f1 - f0 - a2;
	if (!(a2 < 0)) return 0;
	double u = -b1 / (2 * a2), peak = f0 - b1 * b1 / (4 * a2);
	return u > 0 && u < 1 && (peak > best || isnan(best));
}

static void trackStep(Track *k, const Dense *D, const double *yEnd, const double *fEnd)
{
	const double t0 = D->t0, h = D->h, tm = t0 + 0.5 * h, t1 = t0 + h;
	double ym[NS], yq[NS], tb;
	denseAt(D, tm, ym);
	trackPoint(k, ym);
	double fm[2][2], f1[2][2], gapM = gapOf(ym, NULL), distM = distOf(ym), gap1, axis1, dist1 = distOf(yEnd);
	for (int b = 0; b < 2; ++b) fm[b][0] = tipOf(ym, b), fm[b][1] = coningOf(ym, b);
	for (int b = 0; b < 2; ++b) f1[b][0] = tipOf(yEnd, b), f1[b][1] = coningOf(yEnd, b);
	gap1 = gapOf(yEnd, &axis1);
	double spin = fmax(k->spinLast, fmax(spinOf(ym), spinOf(yEnd)));
	if (peakInside(k->gapLast, gapM, gap1, -1, k->minGap)) k->minGap = fmin(k->minGap, golden(D, t0, t1, 0, 2, -1, &tb));
	if (peakInside(k->distLast, distM, dist1, -1, k->minDist)) k->minDist = fmin(k->minDist, golden(D, t0, t1, 0, 3, -1, &tb));
	int sub = (int)fmin(ceil(1.25 * spin * h), 10000.0);
	for (int j = 1; j < sub; ++j) {
		denseAt(D, t0 + h * j / sub, yq);
		unwrapAt(k, yq, 0);
		trackPoint(k, yq);
	}
	for (int b = 0; b < 2; ++b) { /* the coning's spin-up (or -down) edge */
		double lo, hi;
		int loOn;
		if (isnan(k->last[b][1]) != isnan(fm[b][1])) lo = t0, hi = tm, loOn = !isnan(k->last[b][1]);
		else if (isnan(fm[b][1]) != isnan(f1[b][1])) lo = tm, hi = t1, loOn = !isnan(fm[b][1]);
		else continue;
		for (int it = 0; it < 60 && hi - lo > 1e-9 * h; ++it) {
			double c = 0.5 * (lo + hi);
			denseAt(D, c, yq);
			int on = spinning(yq, b, tipOf(yq, b));
			if (on == loOn) lo = c; else hi = c;
			if (on) trackPoint(k, yq);
		}
	}
	for (int b = 0; b < 2; ++b)
		for (int q = 0; q < 2; ++q) {
			double best = q == 0 ? k->maxTip[b] : k->maxCon[b];
			if (!peakInside(k->last[b][q], fm[b][q], f1[b][q], 1, best)) continue;
			golden(D, t0, t1, b, q, 1, &tb);
			denseAt(D, tb, yq);
			trackPoint(k, yq);
		}
	/* the step's end */
	trackPoint(k, yEnd);
	if (!(gap1 >= k->minGap)) k->minGap = gap1;
	if (!(axis1 <= k->maxAxis)) k->maxAxis = axis1;
	if (!(dist1 >= k->minDist)) k->minDist = dist1;
	for (int b = 0; b < 2; ++b) {
		const double *v = yEnd + 13 * b + 7, *w = yEnd + 13 * b + 10, *d = fEnd + 13 * b;
		double ay = d[8] + (w[2] * v[0] - w[0] * v[2]), az = d[9] + (w[0] * v[1] - w[1] * v[0]);
		double lat = hypot(ay, az), ang = sqrt(d[10] * d[10] + d[11] * d[11] + d[12] * d[12]);
		if (!(lat <= k->maxLat[b])) k->maxLat[b] = lat;
		if (!(ang <= k->maxAng[b])) k->maxAng[b] = ang;
		k->last[b][0] = f1[b][0], k->last[b][1] = f1[b][1];
	}
	k->gapLast = gap1, k->distLast = dist1, k->spinLast = spinOf(yEnd);
	unwrapAt(k, yEnd, 0);
}

static void trackStart(Track *k, const double *y)
{
	memset(k, 0, sizeof *k);
	k->maxCon[0] = k->maxCon[1] = NAN;
	trackPoint(k, y);
	k->gapLast = k->minGap = gapOf(y, &k->maxAxis);
	k->distLast = k->minDist = distOf(y);
	for (int b = 0; b < 2; ++b) k->last[b][0] = tipOf(y, b), k->last[b][1] = coningOf(y, b);
	k->spinLast = spinOf(y);
	unwrapAt(k, y, 1);
}

/* Dormand-Prince 5(4), FSAL, standard controller; restarts at every breakpoint; with track,
 * the outcome tracking above on every accepted step. */
static void handwrittenRun(double *yOut, Track *track)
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
	static const double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
	                    d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
	                    d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
	Dense D;
	rhs(t, y, k1);
	if (track) trackStart(track, y);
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
			if (track) { /* Hairer's dense output of the step (CONTD5), then the tracking */
				D.t0 = t, D.h = h;
				for (int i = 0; i < NS; ++i) {
					double ydiff = yn[i] - y[i], bspl = h * k1[i] - ydiff;
					D.r1[i] = y[i], D.r2[i] = ydiff, D.r3[i] = bspl, D.r4[i] = ydiff - h * k7[i] - bspl;
					D.r5[i] = h * (d1 * k1[i] + d3 * k3[i] + d4 * k4[i] + d5 * k5[i] + d6 * k6[i] + d7 * k7[i]);
				}
				trackStep(track, &D, yn, k7);
			}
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

static int coreRun(const ssScenario *s, const ssRunOptions *opt, ssRunOutcome *out, ssDiag *d)
{
	if (ssSimulate(s, opt, NULL, out, d) != 0 || out->status != SS_RUN_OK) {
		fprintf(stderr, "run failed: %s\n", out->message);
		return -1;
	}
	return 0;
}

int main(int argc, char **argv)
{
	int runs = argc > 1 ? atoi(argv[1]) : 2000;
	setupRockets();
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
	ssRunOutcome out, outBare;
	Track trk;
	double yh[NS] = {0}, yt[NS] = {0};
	/* the four variants interleaved, best of `runs` each: the machine's load drifts */
	double hand = 1e30, handTrack = 1e30, core = 1e30, coreBare = 1e30;
	long handEvals = 0;
	for (int i = 0; i < runs; ++i) {
		evals = 0;
		double a = now();
		handwrittenRun(yh, NULL);
		hand = fmin(hand, now() - a);
		handEvals = evals;
		a = now();
		handwrittenRun(yt, &trk);
		handTrack = fmin(handTrack, now() - a);
		ssSim_SetOutcomeTracking(0);
		a = now();
		if (coreRun(s, &opt, &outBare, &d) != 0) return 1;
		coreBare = fmin(coreBare, now() - a);
		ssSim_SetOutcomeTracking(1);
		a = now();
		if (coreRun(s, &opt, &out, &d) != 0) return 1;
		core = fmin(core, now() - a);
	}
	long ev = out.stats.evaluations;
	printf("cold separation, 2 s, dopri5 rtol 1e-8, best of %d interleaved runs each (one process); scenario parsed "
	       "once in %.3f ms\n", runs, parse * 1e3);
	printf("  integration only (stagesep's outcome tracking switched off):\n");
	printf("    hand-written  %8.3f ms/run  %5ld evaluations  %.3f us/evaluation  upper x(2 s) %.6f m\n", hand * 1e3,
	       handEvals, hand / (double)handEvals * 1e6, yh[13]);
	printf("    stagesep      %8.3f ms/run  %5ld evaluations  %.3f us/evaluation  upper x(2 s) %.6f m\n", coreBare * 1e3,
	       outBare.stats.evaluations, coreBare / (double)outBare.stats.evaluations * 1e6, outBare.final[1].position[0]);
	printf("    ratio %.2f (target <= 1.25)\n", coreBare / hand);
	printf("  full run with the outcome tracking (both: extremes on step ends, mid-steps and located peaks,\n"
	       "  gap/distance minima, accelerations, unwrapping):\n");
	printf("    hand-written  %8.3f ms/run (tracking %.3f ms)\n", handTrack * 1e3, (handTrack - hand) * 1e3);
	printf("    stagesep      %8.3f ms/run (tracking %.3f ms)  %5ld evaluations\n", core * 1e3, (core - coreBare) * 1e3, ev);
	printf("    ratio %.2f (target <= 1.25); tracking alone %.2f\n", core / handTrack,
	       (core - coreBare) / (handTrack - hand));
	/* the nominal is symmetric: tip-off, coning, axis angle and lateral accelerations are
	 * round-off (1e-16) there, so the check is on what is not: the upper stage's roll */
	printf("  same tracking results: upper stage unwrapped roll at 2 s %.9f / %.9f rad, largest angular\n"
	       "  acceleration %.9f / %.9f rad/s^2 (hand-written / stagesep)\n",
	       trk.unwrapped[1][0], out.phiUnwrapped[1], trk.maxAng[1], out.maxAngularAcc[1]);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssDiag_Free(&d);
	return 0;
}
