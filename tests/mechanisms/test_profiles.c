/*
 * Unit tests of the mechanism and force plugins, through their ABI only: each plugin is
 * dlopen'ed from SS_PLUGIN_DIR and evaluated on hand-made states (fakehost.h).
 *
 * Impulse integrals: every force law here is piecewise linear in t between the breakpoints
 * the plugin itself declares. Two-point Gauss-Legendre on each breakpoint interval is exact
 * for polynomials up to degree 3, so the quadrature has NO truncation error: what is left is
 * rounding, a few ulp per interval times a handful of intervals, ~1e-15 relative. The
 * tolerance 1e-12 leaves three orders of magnitude for that and for the conditioning of
 * eq 27 (h divides sums of like-signed terms: no cancellation). A wrong h, a misplaced kink
 * or a missing breakpoint gives errors of order 1e-2 to 1, which this cannot miss.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "fakehost.h"

#define REL_IMPULSE 1e-12

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? -1 : x > y;
}

/* Integrates the wrenches on both bodies (12 numbers: force, moment of body 0, then body 1)
 * over [ta, tb], with 2-point Gauss-Legendre on every interval between the plugin's
 * breakpoints. */
static void integrate_wrench(fhConfig *f, const ssBodyState *bodies, double ta, double tb, double out[12])
{
	double bp[512];
	int n = 0;
	bp[n++] = ta;
	bp[n++] = tb;
	if (f->d->model->breakpoints) {
		double tmp[500];
		int k = f->d->model->breakpoints(f->inst, tmp, 500);
		for (int i = 0; i < k; ++i)
			if (tmp[i] > ta && tmp[i] < tb)
				bp[n++] = tmp[i];
	}
	qsort(bp, (size_t)n, sizeof bp[0], cmp_double);
	memset(out, 0, 12 * sizeof out[0]);
	const double g = 0.5 / sqrt(3.0);
	ssWrench w[2];
	for (int i = 0; i + 1 < n; ++i) {
		double a = bp[i], b = bp[i + 1];
		if (!(b > a))
			continue;
		double mid = 0.5 * (a + b), h = b - a;
		double ts[2] = {mid - g * h, mid + g * h};
		for (int q = 0; q < 2; ++q) {
			assert_int_equal(fh_eval(f, ts[q], bodies, NULL, NULL, w, NULL), 0);
			for (int k = 0; k < 3; ++k) {
				out[k] += 0.5 * h * w[0].force[k];
				out[3 + k] += 0.5 * h * w[0].moment[k];
				out[6 + k] += 0.5 * h * w[1].force[k];
				out[9 + k] += 0.5 * h * w[1].moment[k];
			}
		}
	}
}

static void two_bodies(ssBodyState b[2])
{
	b[0] = fh_body(2000, 2500, 25000, 25000, 0, 0, 0);
	b[1] = fh_body(500, 50, 200, 200, 3, 0, 0);
}

/* ---------------------------------------------------------------- solid_rocket */

static void trapezoid_case(double t0, double t1, double t2, double t3, double alpha, double I, double delay,
                           double scale)
{
	fhConfig f;
	assert_int_equal(fh_open(&f, "solid_rocket", 1), 0);
	fh_set_body(&f, "body", 0);
	fh_set(&f, "impulse", I);
	fh_set(&f, "t0", t0);
	fh_set(&f, "t1", t1);
	fh_set(&f, "t2", t2);
	fh_set(&f, "t3", t3);
	fh_set(&f, "alpha", alpha);
	fh_set(&f, "delay", delay);
	fh_set(&f, "thrust_scale", scale);
	if (!fh_create(&f))
		fail_msg("create: %s", f.err);
	ssBodyState b[2];
	two_bodies(b);
	double J[12];
	/* integrate well beyond the burn: the force must be zero outside [t0, t3] + delay */
	integrate_wrench(&f, b, t0 + delay - 1.0, t3 + delay + 1.0, J);
	double want = scale * I;
	if (fabs(J[0] - want) > REL_IMPULSE * want)
		fail_msg("trapezoid t=(%g %g %g %g) alpha=%g: impulse %.17g, want %.17g (rel %.3g)", t0, t1, t2, t3,
		         alpha, J[0], want, (J[0] - want) / want);
	/* thrust through the CG along +x: no lateral force, no moment, nothing on body 1 */
	for (int k = 1; k < 12; ++k)
		assert_true(fabs(J[k]) <= 1e-15 * want);
	/* thrust zero just outside the burn, positive inside */
	ssWrench w[2];
	fh_eval(&f, t0 + delay - 1e-9, b, NULL, NULL, w, NULL);
	assert_true(w[0].force[0] == 0.0);
	fh_eval(&f, t3 + delay + 1e-9, b, NULL, NULL, w, NULL);
	assert_true(w[0].force[0] == 0.0);
	fh_eval(&f, 0.5 * (t1 + t2) + delay, b, NULL, NULL, w, NULL);
	assert_true(w[0].force[0] > 0.0);
	fh_close(&f);
}

static void test_trapezoid_impulse(void **state)
{
	(void)state;
	/* t0, t1, t2, t3, alpha (rad: the top falls tan(alpha) N/s), I, delay, scale */
	trapezoid_case(0.0, 0.01, 0.5, 0.52, 0.0, 1000.0, 0.0, 1.0);      /* flat top */
	trapezoid_case(0.1, 0.15, 1.2, 1.3, 1.2, 5000.0, 0.0, 1.0);       /* tan = 2.57 N/s */
	trapezoid_case(0.0, 0.02, 0.9, 0.95, 1.5607, 20000.0, 0.01, 1.0); /* steep: tan = 100 N/s */
	trapezoid_case(1.0, 1.001, 1.3, 1.5, 0.7, 250.0, 0.003, 1.04);    /* delay + dispersion */
	trapezoid_case(0.0, 0.0, 0.3, 0.3, 0.2, 300.0, 0.0, 1.0);         /* degenerate: rectangle */
	trapezoid_case(0.0, 0.5, 0.5, 1.0, 0.0, 300.0, 0.0, 1.0);         /* degenerate: triangle */
}

/* eq 27 gives the plateau h; check one value by hand: I = 1000, t = 0, 0.1, 1.1, 1.2,
 * tan(alpha) = 100 N/s: h = (1000 + 0.5*1*100 + 0.5*1*0.1*100)/(0.05 + 1 + 0.05) = 1055/1.1 */
static void test_trapezoid_shape(void **state)
{
	(void)state;
	fhConfig f;
	assert_int_equal(fh_open(&f, "solid_rocket", 1), 0);
	fh_set_body(&f, "body", 0);
	fh_set(&f, "impulse", 1000);
	fh_set(&f, "t1", 0.1);
	fh_set(&f, "t2", 1.1);
	fh_set(&f, "t3", 1.2);
	fh_set(&f, "droop_rate", 100);
	assert_non_null(fh_create(&f));
	ssBodyState b[2];
	two_bodies(b);
	ssWrench w[2];
	double h = 1055.0 / 1.1;
	fh_eval(&f, 0.05, b, NULL, NULL, w, NULL);
	assert_true(fabs(w[0].force[0] - 0.5 * h) < 1e-12 * h);
	fh_eval(&f, 0.1, b, NULL, NULL, w, NULL);
	assert_true(fabs(w[0].force[0] - h) < 1e-12 * h);
	fh_eval(&f, 0.6, b, NULL, NULL, w, NULL);
	assert_true(fabs(w[0].force[0] - (h - 50.0)) < 1e-12 * h);
	fh_eval(&f, 1.15, b, NULL, NULL, w, NULL);
	assert_true(fabs(w[0].force[0] - 0.5 * (h - 100.0)) < 1e-12 * h);
	fh_close(&f);
}

static void test_trapezoid_refusals(void **state)
{
	(void)state;
	fhConfig f;
	/* droop so steep that the thrust would go negative at t2 */
	assert_int_equal(fh_open(&f, "solid_rocket", 1), 0);
	fh_set_body(&f, "body", 0);
	fh_set(&f, "impulse", 10);
	fh_set(&f, "t1", 0.1);
	fh_set(&f, "t2", 1.1);
	fh_set(&f, "t3", 1.2);
	fh_set(&f, "droop_rate", 1000);
	assert_null(fh_create(&f));
	assert_non_null(strstr(f.err, "negative"));
	fh_close(&f);
	/* times out of order */
	assert_int_equal(fh_open(&f, "solid_rocket", 1), 0);
	fh_set_body(&f, "body", 0);
	fh_set(&f, "impulse", 10);
	fh_set(&f, "t1", 0.5);
	fh_set(&f, "t2", 0.4);
	fh_set(&f, "t3", 1.2);
	assert_null(fh_create(&f));
	assert_non_null(strstr(f.err, "t0 <= t1"));
	fh_close(&f);
	/* bad strings */
	assert_int_equal(fh_open(&f, "solid_rocket", 1), 0);
	fh_set_body(&f, "body", 0);
	fh_set(&f, "impulse", 10);
	fh_set(&f, "t1", 0.1);
	fh_set(&f, "t2", 0.4);
	fh_set(&f, "t3", 1.2);
	fh_set_text(&f, "direction", "backwards");
	assert_null(fh_create(&f));
	assert_non_null(strstr(f.err, "backwards"));
	fh_close(&f);
}

static void test_table_scaled_to_impulse(void **state)
{
	(void)state;
	static const double tab[] = {0.0, 0.0, 0.01, 900.0, 0.2, 1000.0, 0.5, 700.0, 0.55, 0.0};
	fhConfig f;
	assert_int_equal(fh_open(&f, "solid_rocket", 2), 0);
	fh_set_body(&f, "body", 1);
	fh_set_table(&f, "thrust_table", 5, 2, tab);
	fh_set(&f, "impulse", 0); /* per copy below */
	fh_set_copy(&f, "impulse", 0, 333.0);
	fh_set_copy(&f, "impulse", 1, 444.0);
	fh_set(&f, "t0", 0.2);
	fh_set_copy(&f, "delay", 1, 0.0123);
	assert_non_null(fh_create(&f));
	ssBodyState b[2];
	two_bodies(b);
	double J[12];
	integrate_wrench(&f, b, 0.0, 2.0, J);
	double want = 777.0;
	if (fabs(J[6] - want) > REL_IMPULSE * want)
		fail_msg("table impulse %.17g, want %.17g", J[6], want);
	fh_close(&f);
}

/* Direction and moment of eq 22-24: radial cant, aft, and the rolling (tangential) preset. */
static void test_rocket_geometry(void **state)
{
	(void)state;
	const double I = 100.0, t1 = 0.01, t2 = 0.09, t3 = 0.1;
	const double L = -1.5, d = 0.6, phi = 0.3, delta = 0.1;
	ssBodyState b[2];
	two_bodies(b);
	for (int mode = 0; mode < 3; ++mode) {
		fhConfig f;
		assert_int_equal(fh_open(&f, "solid_rocket", 1), 0);
		fh_set_body(&f, "body", 0);
		fh_set(&f, "impulse", I);
		fh_set(&f, "t1", t1);
		fh_set(&f, "t2", t2);
		fh_set(&f, "t3", t3);
		fh_set(&f, "station", L);
		fh_set(&f, "radius", d);
		fh_set(&f, "azimuth", phi);
		double u[3];
		if (mode == 0) { /* radial, forward */
			fh_set(&f, "cant", delta);
			u[0] = cos(delta), u[1] = sin(delta) * cos(phi), u[2] = sin(delta) * sin(phi);
		} else if (mode == 1) { /* retro preset: aft, radial */
			fh_set_text(&f, "preset", "retro");
			fh_set(&f, "cant", delta);
			u[0] = -cos(delta), u[1] = sin(delta) * cos(phi), u[2] = sin(delta) * sin(phi);
		} else { /* rolling preset: tangential plane, cant pi/2 by default */
			fh_set_text(&f, "preset", "rolling");
			u[0] = 0.0, u[1] = -sin(phi), u[2] = cos(phi);
		}
		if (!fh_create(&f))
			fail_msg("create: %s", f.err);
		double J[12];
		integrate_wrench(&f, b, 0, 1, J);
		double r[3] = {L, d * cos(phi), d * sin(phi)};
		double m[3] = {r[1] * u[2] - r[2] * u[1], r[2] * u[0] - r[0] * u[2], r[0] * u[1] - r[1] * u[0]};
		for (int k = 0; k < 3; ++k) {
			assert_true(fabs(J[k] - I * u[k]) <= REL_IMPULSE * I);
			assert_true(fabs(J[3 + k] - I * m[k]) <= REL_IMPULSE * I * 2.0);
		}
		if (mode == 2) /* roll moment d I (positive for a positive cant) */
			assert_true(fabs(J[3] - d * I) <= REL_IMPULSE * d * I);
		fh_close(&f);
	}
}

/* ---------------------------------------------------------------- pyro_bolt */

static void test_bolt_impulse(void **state)
{
	(void)state;
	const int n = 6;
	fhConfig f;
	assert_int_equal(fh_open(&f, "pyro_bolt", n), 0);
	fh_set_body(&f, "body_a", 0);
	fh_set_body(&f, "body_b", 1);
	fh_set(&f, "radius", 0.6);
	fh_set(&f, "azimuth", 0.1);
	fh_set(&f, "x_a", 1.0);
	fh_set(&f, "x_b", -2.0);
	fh_set(&f, "t0", 0.01);
	double Isum = 0;
	for (int i = 0; i < n; ++i) {
		double I = 100.0 + 7.0 * i, rise = 1e-4 * (1 + i), dur = 4e-4 + 1e-4 * i;
		fh_set_copy(&f, "impulse", i, I);
		fh_set_copy(&f, "rise", i, i == 5 ? dur : rise); /* last one: rise = duration */
		fh_set_copy(&f, "duration", i, dur);
		fh_set_copy(&f, "delay", i, 1e-3 * i);
		Isum += I;
	}
	fh_set_copy(&f, "rise", 0, 0.0); /* first one: instant rise */
	if (!fh_create(&f))
		fail_msg("create: %s", f.err);
	assert_int_equal(f.info.channelCount, n);
	assert_string_equal(f.info.channelNames[3], "force_3");
	ssBodyState b[2];
	two_bodies(b);
	double J[12];
	integrate_wrench(&f, b, 0, 1, J);
	/* on b: +sum I along x; on a: the opposite */
	if (fabs(J[6] - Isum) > REL_IMPULSE * Isum || fabs(J[0] + Isum) > REL_IMPULSE * Isum)
		fail_msg("bolt impulses %.17g / %.17g, want %.17g", J[6], -J[0], Isum);
	/* peak 2 I / duration at t0 + delay + rise for bolt 2 alone */
	ssWrench w[2];
	double ch[6];
	fh_eval(&f, 0.01 + 2e-3 + 3e-4, b, NULL, NULL, w, ch);
	double peak = 2.0 * 114.0 / 6e-4;
	assert_true(fabs(ch[2] - peak) <= 1e-12 * peak);
	fh_close(&f);
}

/* Equal and opposite on one line: the pair exerts no net moment about E's origin. */
static void test_bolt_moment_free_pair(void **state)
{
	(void)state;
	fhConfig f;
	assert_int_equal(fh_open(&f, "pyro_bolt", 1), 0);
	fh_set_body(&f, "body_a", 0);
	fh_set_body(&f, "body_b", 1);
	fh_set(&f, "impulse", 50);
	fh_set(&f, "rise", 1e-4);
	fh_set(&f, "duration", 3e-4);
	fh_set(&f, "radius", 0.6);
	fh_set(&f, "azimuth", 1.0);
	fh_set(&f, "x_a", 1.2);
	fh_set(&f, "x_b", -1.8);
	fh_set(&f, "offset", 1e-4);
	fh_set(&f, "offset_angle", 1.5707963267948966);
	assert_non_null(fh_create(&f));
	ssBodyState b[2];
	two_bodies(b);
	ssWrench w[2];
	fh_eval(&f, 1e-4, b, NULL, NULL, w, NULL);
	double F = 2 * 50 / 3e-4;
	assert_true(fabs(w[1].force[0] - F) < 1e-12 * F);
	/* total moment about the origin: M_a + M_b + p_a x F_a + p_b x F_b (identity attitudes) */
	double tot[3];
	for (int k = 0; k < 3; ++k)
		tot[k] = w[0].moment[k] + w[1].moment[k];
	const double *p = b[1].position, *fb = w[1].force;
	tot[0] += p[1] * fb[2] - p[2] * fb[1];
	tot[1] += p[2] * fb[0] - p[0] * fb[2];
	tot[2] += p[0] * fb[1] - p[1] * fb[0];
	for (int k = 0; k < 3; ++k)
		assert_true(fabs(tot[k]) < 1e-12 * F);
	/* the moment on b: r x F with r = (x_b, d cos az + e cos(az + 90 deg), ...) */
	double ry = 0.6 * cos(1.0) - 1e-4 * sin(1.0), rz = 0.6 * sin(1.0) + 1e-4 * cos(1.0);
	assert_true(fabs(w[1].moment[1] - rz * F) < 1e-12 * F);
	assert_true(fabs(w[1].moment[2] + ry * F) < 1e-12 * F);
	fh_close(&f);
}

/* ---------------------------------------------------------------- spring */

static void test_spring_law(void **state)
{
	(void)state;
	fhConfig f;
	assert_int_equal(fh_open(&f, "spring", 4), 0);
	fh_set_body(&f, "body_a", 0);
	fh_set_body(&f, "body_b", 1);
	fh_set(&f, "stiffness", 1e5);
	fh_set_copy(&f, "stiffness", 2, 1.05e5);
	fh_set(&f, "stroke", 0.05);
	fh_set(&f, "radius", 0.5);
	fh_set(&f, "x_a", 1.0);
	fh_set(&f, "x_b", -2.0);
	if (!fh_create(&f))
		fail_msg("create: %s", f.err);
	assert_int_equal(f.info.stateCount, 4);
	assert_int_equal(f.info.eventCount, 4);
	assert_int_equal(f.info.channelCount, 8);
	assert_string_equal(f.info.channelNames[5], "extension_2");
	ssBodyState b[2];
	two_bodies(b);
	/* upper moves forward at 1 m/s and spins at p = 2 rad/s about its axis (coaxial) */
	b[1].velocity[0] = b[1].velocityE[0] = 1.0;
	b[1].rate[0] = 2.0;
	double s[4] = {0.0, 0.01, 0.02, 0.06}, rates[4], ch[8];
	ssWrench w[2];
	assert_int_equal(fh_eval(&f, 0.0, b, s, rates, w, ch), 0);
	double Fw = 1e5 * 0.05 + 1e5 * 0.04 + 1.05e5 * 0.03; /* copy 3 is past its stroke */
	assert_true(fabs(w[1].force[0] - Fw) < 1e-12 * Fw);
	assert_true(fabs(w[0].force[0] + Fw) < 1e-12 * Fw);
	assert_true(ch[6] == 0.0 && ch[7] == 0.06);
	assert_true(fabs(ch[4] - 1.05e5 * 0.03) < 1e-9);
	/* extension rate: the relative axial velocity of the attachment points, 1 m/s (the spin
	 * only moves them tangentially) */
	for (int i = 0; i < 4; ++i)
		assert_true(fabs(rates[i] - 1.0) < 1e-14);
	double g[4];
	ssEvalContext ctx = {.structSize = sizeof ctx, .t = 0, .bodyCount = 2, .bodies = b, .states = s};
	f.d->model->events(f.inst, &ctx, g);
	assert_true(fabs(g[1] - 0.04) < 1e-15 && g[3] < 0);
	/* the pitch/yaw moment on b: sum over copies of r x F; copy i at azimuth i*90 deg:
	 * copy 0 at +y (F0 = 5000): Mz = -0.5 F0; copy 1 at +z (4000): My = +0.5*4000;
	 * copy 2 at -y (3150): Mz = +0.5*3150; copy 3 none. */
	assert_true(fabs(w[1].moment[2] - 0.5 * (3150.0 - 5000.0)) < 1e-9);
	assert_true(fabs(w[1].moment[1] - 0.5 * 4000.0) < 1e-9);
	fh_close(&f);
}

/* ---------------------------------------------------------------- gravity */

static void test_gravity(void **state)
{
	(void)state;
	ssBodyState b[2];
	two_bodies(b);
	/* rotate body 1 by 90 deg about z: x_E = dcm x_B with dcm = [[0,-1,0],[1,0,0],[0,0,1]] */
	memset(b[1].dcm, 0, sizeof b[1].dcm);
	b[1].dcm[0][1] = -1;
	b[1].dcm[1][0] = 1;
	b[1].dcm[2][2] = 1;
	fhConfig f;
	assert_int_equal(fh_open(&f, "gravity", 1), 0);
	fh_set_vec(&f, "g", -9.81, 0, 0);
	assert_non_null(fh_create(&f));
	ssWrench w[2];
	fh_eval(&f, 0, b, NULL, NULL, w, NULL);
	assert_true(fabs(w[0].force[0] + 2000 * 9.81) < 1e-9);
	/* E -x is body +y for body 1 */
	assert_true(fabs(w[1].force[1] - 500 * 9.81) < 1e-9 && fabs(w[1].force[0]) < 1e-12);
	assert_true(w[1].moment[0] == 0 && w[1].moment[1] == 0 && w[1].moment[2] == 0);
	fh_close(&f);

	assert_int_equal(fh_open(&f, "gravity", 1), 0);
	fh_set_text(&f, "model", "central");
	fh_set(&f, "mu", 3.986004418e14);
	fh_set_vec(&f, "center", -6.7e6, 0, 0);
	assert_non_null(fh_create(&f));
	fh_eval(&f, 0, b, NULL, NULL, w, NULL);
	double g0 = 3.986004418e14 / (6.7e6 * 6.7e6), g1 = 3.986004418e14 / (6.700003e6 * 6.700003e6);
	assert_true(fabs(w[0].force[0] + 2000 * g0) < 1e-12 * 2000 * g0);
	assert_true(fabs(w[1].force[1] - 500 * g1) < 1e-12 * 500 * g1);
	fh_close(&f);

	assert_int_equal(fh_open(&f, "gravity", 1), 0);
	fh_set_text(&f, "model", "centre");
	assert_null(fh_create(&f));
	assert_non_null(strstr(f.err, "centre"));
	fh_close(&f);
	assert_int_equal(fh_open(&f, "gravity", 1), 0);
	fh_set_text(&f, "model", "central");
	assert_null(fh_create(&f)); /* no center */
	fh_close(&f);
}

/* ---------------------------------------------------------------- residual_thrust */

static void test_residual_exponential(void **state)
{
	(void)state;
	const double F0 = 2000, t0 = 0.05, tau = 0.3, isp = 250, g0 = 9.80665;
	fhConfig f;
	assert_int_equal(fh_open(&f, "residual_thrust", 1), 0);
	fh_set_body(&f, "body", 0);
	fh_set(&f, "f0", F0);
	fh_set(&f, "t0", t0);
	fh_set(&f, "tau", tau);
	fh_set(&f, "isp", isp);
	if (!fh_create(&f))
		fail_msg("create: %s", f.err);
	ssBodyState b[2];
	two_bodies(b);
	ssWrench w[2];
	double ch[2];
	fh_eval(&f, 0.0, b, NULL, NULL, w, ch); /* learns I/m */
	assert_true(w[0].force[0] == 0 && ch[0] == 0);
	double t = 0.4;
	fh_eval(&f, t, b, NULL, NULL, w, ch);
	double F = F0 * exp(-(t - t0) / tau);
	assert_true(fabs(w[0].force[0] - F) < 1e-12 * F);
	assert_true(fabs(ch[1] - F / (isp * g0)) < 1e-12 * F);
	ssMassChange mc;
	assert_int_equal(f.d->model->massChange(f.inst, 0, t, &mc), 1);
	double M = F0 * tau * (1 - exp(-(t - t0) / tau)) / (isp * g0);
	assert_true(fabs(mc.mass + M) < 1e-12 * M);
	assert_true(fabs(mc.massRate + F / (isp * g0)) < 1e-12 * F);
	/* inertia scales with the mass: dIy = dm * Iy / m */
	assert_true(fabs(mc.inertia[1] - mc.mass * 25000.0 / 2000.0) < 1e-12 * 25000.0);
	assert_true(fabs(mc.inertiaRate[0] - mc.massRate * 2500.0 / 2000.0) < 1e-12 * 2500.0);
	assert_int_equal(f.d->model->massChange(f.inst, 1, t, &mc), 0);
	fh_close(&f);
}

static void test_residual_table(void **state)
{
	(void)state;
	static const double tab[] = {0.0, 1000.0, 0.1, 600.0, 0.4, 100.0, 0.6, 0.0};
	/* area: 0.1*800 + 0.3*350 + 0.2*50 = 80 + 105 + 10 = 195 N s */
	fhConfig f;
	assert_int_equal(fh_open(&f, "residual_thrust", 1), 0);
	fh_set_body(&f, "body", 0);
	fh_set_table(&f, "thrust_table", 4, 2, tab);
	fh_set(&f, "t0", 0.2);
	fh_set(&f, "isp", 100);
	assert_non_null(fh_create(&f));
	ssBodyState b[2];
	two_bodies(b);
	double J[12];
	integrate_wrench(&f, b, 0, 2, J);
	assert_true(fabs(J[0] - 195.0) < REL_IMPULSE * 195.0);
	ssMassChange mc;
	f.d->model->massChange(f.inst, 0, 0.45, &mc); /* 0.25 s into the table */
	/* impulse to tau = 0.25: 80 + 0.15 * (600 + 350) / 2... linear: F(0.25) = 600 - 500/0.3*0.15 = 350 */
	double Jt = 80.0 + 0.15 * (600.0 + 350.0) / 2.0;
	assert_true(fabs(mc.mass + Jt / (100 * 9.80665)) < 1e-12 * Jt);
	fh_close(&f);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_trapezoid_impulse),    cmocka_unit_test(test_trapezoid_shape),
		cmocka_unit_test(test_trapezoid_refusals),   cmocka_unit_test(test_table_scaled_to_impulse),
		cmocka_unit_test(test_rocket_geometry),      cmocka_unit_test(test_bolt_impulse),
		cmocka_unit_test(test_bolt_moment_free_pair), cmocka_unit_test(test_spring_law),
		cmocka_unit_test(test_gravity),              cmocka_unit_test(test_residual_exponential),
		cmocka_unit_test(test_residual_table),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
