/*
 * Contact force plugin (plugins/forces/contact) and the penalty contact end to end.
 *
 * 1. Unit, through the ABI (dlopen of contact.so): one contact of depth d, normal n at point
 *    p between two moving, rotating bodies. Checks Fn = k d^e (1 + lambda d_dot) with the
 *    penetration rate from both bodies' point velocities, friction against the sliding
 *    velocity, and that the two wrenches are equal and opposite forces at the same point
 *    (total force zero, total moment about E's origin zero). Tolerance 1e-9 relative: the
 *    formula is evaluated in double; only rounding separates it from the reference.
 * 2. End to end (ssSimulate): two spheres approach at v0 = 1 m/s with a 0.1 m gap.
 *    - first contact is located at t = gap / v0 = 0.1 s to 1e-9 s (brief; the clearance of
 *      two spheres is exact, so the event root finder's tolerance is what is measured);
 *    - linear momentum is conserved (the contact forces are equal and opposite; Runge-Kutta
 *      preserves linear invariants): 1e-9 relative;
 *    - restitution: for the Hunt-Crossley law m x'' = -k x^e (1 + lambda x') the exact
 *      energy integral gives, with a = lambda v0 and b = lambda v_out,
 *          a - ln(1 + a) = -b - ln(1 - b),   e_r = b / a,
 *      independent of k, e and the masses. The run's e_r must match the root of this
 *      equation to 1e-8 (dopri5 at rtol 1e-11 through a contact of ~20 ms and ~150 steps: the
 *      accumulated relative error of the exit velocity is ~1e-9 (measured 6e-11); 1e-8 still
 *      catches a wrong law by far: the linear approximation 1 - 2a/3 differs by 3e-2 at a = 0.3).
 */
#include <dlfcn.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "body/rigidbody.h"
#include "sstest.h"

static void near(double got, double want, double tol, const char *what)
{
	int ok = fabs(got - want) <= tol;
	printf("%s %-48s got %.15g want %.15g |err| %.2e tol %.1e\n", ok ? "ok  " : "FAIL", what, got, want,
	       fabs(got - want), tol);
	assert_true(ok);
}

/* ---- 1. unit test through the ABI ---------------------------------------------------- */

static const ssPluginDescriptor *loadContact(void **handle)
{
	char path[4096];
	snprintf(path, sizeof path, "%s/contact.so", SS_PLUGIN_DIR);
	*handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
	if (!*handle) {
		fprintf(stderr, "%s\n", dlerror());
		return NULL;
	}
	ssPluginEntryFn entry;
	*(void **)&entry = dlsym(*handle, SS_ENTRY_SYMBOL);
	return entry ? entry() : NULL;
}

static int paramIndex(const ssPluginDescriptor *d, const char *name)
{
	for (int i = 0; i < d->paramCount; ++i)
		if (!strcmp(d->params[i].name, name))
			return i;
	fail_msg("no parameter %s", name);
	return -1;
}

static void setBody(ssBodyState *b, const double pos[3], const double euler[3], const double vB[3], const double w[3])
{
	memset(b, 0, sizeof *b);
	memcpy(b->position, pos, 3 * sizeof(double));
	double q[4];
	ssQuat_FromEuler(euler, q);
	memcpy(b->quat, q, sizeof q);
	ssQuat_ToDcm(q, b->dcm);
	memcpy(b->velocity, vB, 3 * sizeof(double));
	memcpy(b->rate, w, 3 * sizeof(double));
	ssBody_ToInertial(b, vB, b->velocityE);
	b->mass = 100;
}

static void test_plugin_unit(void **st)
{
	(void)st;
	void *h;
	const ssPluginDescriptor *d = loadContact(&h);
	assert_non_null(d);
	assert_int_equal(d->kind, SS_PLUGIN_FORCE);
	double val[5];
	const double *real[5];
	const char *text[5] = {0};
	uint8_t given[5] = {0};
	ssTable tables[5];
	memset(tables, 0, sizeof tables);
	assert_int_equal(d->paramCount, 5);
	for (int i = 0; i < 5; ++i) {
		val[i] = d->params[i].defaultValue;
		real[i] = &val[i];
	}
	const double k = 2e8, e = 1.5, lambda = 0.4, mu = 0.3, veps = 1e-3;
	val[paramIndex(d, "stiffness")] = k;
	val[paramIndex(d, "exponent")] = e;
	val[paramIndex(d, "damping")] = lambda;
	val[paramIndex(d, "friction")] = mu;
	val[paramIndex(d, "friction_velocity")] = veps;
	const char *names[2] = {"lower", "upper"};
	ssInstanceConfig cfg = {sizeof cfg, "contact", 1, 5, real, text, tables, given, 2, names, NULL, NULL};
	ssInstanceInfo info;
	memset(&info, 0, sizeof info);
	info.structSize = sizeof info;
	char err[256] = "";
	void *inst = d->model->create(&cfg, NULL, &info, err, sizeof err);
	assert_non_null(inst);

	ssBodyState bodies[2];
	double pA[3] = {0.1, -0.2, 0.05}, eA[3] = {0.1, 0.2, -0.3}, vA[3] = {1.0, 0.2, -0.1}, wA[3] = {0.3, -0.2, 0.5};
	double pB[3] = {2.0, 0.3, -0.1}, eB[3] = {-0.2, 0.1, 0.4}, vB[3] = {-0.5, 0.4, 0.3}, wB[3] = {-0.1, 0.6, 0.2};
	setBody(&bodies[0], pA, eA, vA, wA);
	setBody(&bodies[1], pB, eB, vB, wB);
	ssContact c;
	memset(&c, 0, sizeof c);
	c.bodyA = 0;
	c.bodyB = 1;
	c.point[0] = 1.1;
	c.point[1] = 0.05;
	c.point[2] = -0.02;
	double n[3] = {0.9, 0.3, -0.2}, nn = sqrt(0.81 + 0.09 + 0.04);
	for (int q = 0; q < 3; ++q)
		c.normal[q] = n[q] / nn;
	c.depth = 1e-3;
	ssContactSet set = {1, &c, -1e-3};
	ssWrench w[2];
	memset(w, 0, sizeof w);
	double ch[3];
	ssEvalContext ctx;
	memset(&ctx, 0, sizeof ctx);
	ctx.structSize = sizeof ctx;
	ctx.bodyCount = 2;
	ctx.bodies = bodies;
	ctx.wrenches = w;
	ctx.channels = ch;
	ctx.contacts = &set;
	assert_int_equal(d->model->evaluate(inst, &ctx), 0);

	/* reference: point velocities, penetration rate, force (all E) */
	double rA[3], rB[3], dA[3], dB[3], uA[3], uB[3];
	for (int q = 0; q < 3; ++q) {
		dA[q] = c.point[q] - pA[q];
		dB[q] = c.point[q] - pB[q];
	}
	ssBody_ToBody(&bodies[0], dA, rA);
	ssBody_ToBody(&bodies[1], dB, rB);
	ssBody_PointVelocity(&bodies[0], rA, uA);
	ssBody_PointVelocity(&bodies[1], rB, uB);
	double vr[3] = {uB[0] - uA[0], uB[1] - uA[1], uB[2] - uA[2]};
	double vn = vr[0] * c.normal[0] + vr[1] * c.normal[1] + vr[2] * c.normal[2];
	double fn = k * pow(c.depth, e) * (1 - lambda * vn);
	double vt[3], FB[3];
	for (int q = 0; q < 3; ++q)
		vt[q] = vr[q] - vn * c.normal[q];
	double vts = sqrt(vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2] + veps * veps);
	for (int q = 0; q < 3; ++q)
		FB[q] = fn * c.normal[q] - mu * fn * vt[q] / vts;
	near(ch[0], fn, 1e-9 * fn, "channel normal_force = k d^e (1 + lambda d_dot)");
	/* forces in E from each wrench (B frame) */
	double fA[3], fB[3], mAE[3], mBE[3];
	ssBody_ToInertial(&bodies[0], w[0].force, fA);
	ssBody_ToInertial(&bodies[1], w[1].force, fB);
	ssBody_ToInertial(&bodies[0], w[0].moment, mAE);
	ssBody_ToInertial(&bodies[1], w[1].moment, mBE);
	double fs = sqrt(FB[0] * FB[0] + FB[1] * FB[1] + FB[2] * FB[2]);
	for (int q = 0; q < 3; ++q) {
		near(fB[q], FB[q], 1e-9 * fs, "force on B (E)");
		near(fA[q] + fB[q], 0, 1e-9 * fs, "equal and opposite forces");
	}
	/* total moment about E's origin: M_cg + position x F for each body; zero when both
	 * forces act at the same point */
	double tot[3];
	for (int q = 0; q < 3; ++q) {
		int q1 = (q + 1) % 3, q2 = (q + 2) % 3;
		tot[q] = mAE[q] + pA[q1] * fA[q2] - pA[q2] * fA[q1] + mBE[q] + pB[q1] * fB[q2] - pB[q2] * fB[q1];
		near(tot[q], 0, 1e-9 * fs * 3, "moments: same line of action");
	}
	/* separating fast: no adhesion */
	c.depth = 1e-3;
	bodies[1].velocity[0] += 10;
	ssBody_ToInertial(&bodies[1], bodies[1].velocity, bodies[1].velocityE);
	memset(w, 0, sizeof w);
	assert_int_equal(d->model->evaluate(inst, &ctx), 0);
	assert_true(ch[0] >= 0);
	d->model->destroy(inst);
	dlclose(h);
}

/* ---- 2. end to end --------------------------------------------------------------------- */

/* root b in (0, 1) of a - ln(1 + a) = -b - ln(1 - b) (bisection; the right side increases in b) */
static double hcExitRatio(double a)
{
	double lhs = a - log1p(a), lo = 0, hi = 1 - 1e-15;
	for (int i = 0; i < 200; ++i) {
		double mid = 0.5 * (lo + hi);
		if (-mid - log1p(-mid) < lhs)
			lo = mid;
		else
			hi = mid;
	}
	return 0.5 * (lo + hi) / a;
}

static void test_bounce(void **st)
{
	(void)st;
	const double v0 = 1.0, gap = 0.1, lambda = 0.3, m1 = 100, m2 = 50;
	char text[4096];
	snprintf(text, sizeof text,
	         "name: bounce\n"
	         "time: {end: 0.3 s, output_step: 10 ms}\n"
	         "integrator: {plugin: dopri5, rtol: 1e-11, atol: 1e-13}\n"
	         "bodies:\n"
	         "  - name: lower\n"
	         "    mass: %g kg\n"
	         "    inertia: {Ix: 10, Iy: 10, Iz: 10}\n"
	         "    geometry: [{name: ball, shape: sphere, radius: 0.5 m}]\n"
	         "  - name: upper\n"
	         "    mass: %g kg\n"
	         "    inertia: {Ix: 5, Iy: 5, Iz: 5}\n"
	         "    initial: {position: [%.17g, 0, 0], velocity: [%.17g, 0, 0]}\n"
	         "    geometry: [{name: ball, shape: sphere, radius: 0.5 m}]\n"
	         "forces:\n"
	         "  - {plugin: contact, stiffness: 1e7, exponent: 1.5, damping: %.17g}\n"
	         "contact: {mode: force}\n",
	         m1, m2, 1.0 + gap, -v0, lambda);
	char *path = sst_write_temp(text);
	assert_non_null(path);
	ssRegistry *reg = ssCreateRegistry(0);
	ssRegistry_AddFolder(reg, SS_PLUGIN_DIR);
	ssScenario *s = sst_load(path, reg);
	if (!s) {
		unlink(path);
		fail_msg("scenario did not load");
	}
	sstRun r;
	int rc = sst_run(s, &r);
	assert_int_equal(rc, 0);
	printf("outcome: contact %d t %.12g minClearance %.6g at %.6g, steps %ld rejected %ld evals %ld, final u %.9f %.9f\n",
	       r.out.contact, r.out.tContact, r.out.minClearance, r.out.tMinClearance, r.out.stats.steps,
	       r.out.stats.rejected, r.out.stats.evaluations, r.out.final[0].velocity[0], r.out.final[1].velocity[0]);
	assert_true(r.out.contact);
	near(r.out.tContact, gap / v0, 1e-9, "first contact time (s)");
	near(r.out.contactNormalVelocity, v0, 1e-9, "closing speed at contact (m/s)");
	double u1 = r.out.final[0].velocity[0], u2 = r.out.final[1].velocity[0];
	double p0 = -m2 * v0, p1 = m1 * u1 + m2 * u2;
	near(p1, p0, 1e-9 * fabs(p0), "linear momentum (N s)");
	double er = (u2 - u1) / v0, want = hcExitRatio(lambda * v0);
	printf("restitution: run %.9f, exact HC %.9f, approximation 1 - 2 a / 3 = %.9f\n", er, want,
	       1 - 2 * lambda * v0 / 3);
	near(er, want, 1e-8, "coefficient of restitution");
	assert_true(r.out.minClearance < 0); /* the penalty contact penetrates */
	sst_free(&r);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	unlink(path);
	free(path);
}


/* The closing speed at first contact of an edge on a face, against kinematics by hand: the
 * upper stage's cylinder (radius 0.61 m, aft face 0.5 m behind its CG) falls back at u0 onto
 * the lower stage's skirt end (tube 0.6-0.62 m, end face at x = 2.5 m) while pitching at q
 * from theta = 0, free of forces (contact recorded only). Its lowest aft-rim point is at
 * x(t) = x0 + u0 t - 0.5 cos(q t) - 0.61 sin(q t) (either sign of pitch: |sin| enters), at a
 * radius 0.61 cos + 0.5 sin, on the end face: first contact where x(t) = 2.5 m (bisection
 * here) at the closing speed -x'(t) = -u0 - 0.5 q sin(q t) + 0.61 q cos(q t) along the
 * face's normal. Before the fix the normal came from an escape search at depth ~0 and was
 * 30 deg off the face's (recontact.yaml: 0.114 m/s for 0.1225 m/s). Tolerances: the event
 * is located to 1e-13 s and the dense output at rtol 1e-11: 1e-9 s and 1e-9 m/s. */
static void test_closing_speed_edge_on_face(void **st)
{
	(void)st;
	const double x0 = 3.01, u0 = -0.1, q = 0.05;
	char text[4096];
	snprintf(text, sizeof text,
	         "name: edge_on_face\n"
	         "time: {end: 0.2 s, output_step: 10 ms}\n"
	         "integrator: {plugin: dopri5, rtol: 1e-11, atol: 1e-13}\n"
	         "bodies:\n"
	         "  - name: lower\n"
	         "    mass: 2000 kg\n"
	         "    inertia: {Ix: 2500, Iy: 25000, Iz: 25000}\n"
	         "    geometry: [{name: skirt, shape: tube, inner_radius: 0.6 m, outer_radius: 0.62 m, length: 1 m,"
	         " position: [2.0 m, 0, 0]}]\n"
	         "  - name: upper\n"
	         "    mass: 500 kg\n"
	         "    inertia: {Ix: 50, Iy: 200, Iz: 200}\n"
	         "    initial: {position: [%.17g, 0, 0], velocity: [%.17g, 0, 0], rate: [0, %.17g, 0]}\n"
	         "    geometry: [{name: body, shape: cylinder, radius: 0.61 m, length: 2 m, position: [0.5 m, 0, 0]}]\n"
	         "contact: {mode: record}\n",
	         x0, u0, q);
	char *path = sst_write_temp(text);
	assert_non_null(path);
	ssRegistry *reg = ssCreateRegistry(0);
	ssRegistry_AddFolder(reg, SS_PLUGIN_DIR);
	ssScenario *s = sst_load(path, reg);
	if (!s) {
		unlink(path);
		fail_msg("scenario did not load");
	}
	sstRun r;
	assert_int_equal(sst_run(s, &r), 0);
	double lo = 0, hi = 0.2;
	for (int i = 0; i < 200; ++i) {
		double t = 0.5 * (lo + hi);
		if (x0 + u0 * t - 0.5 * cos(q * t) - 0.61 * sin(q * t) > 2.5)
			lo = t;
		else
			hi = t;
	}
	double tc = 0.5 * (lo + hi), vc = -u0 - 0.5 * q * sin(q * tc) + 0.61 * q * cos(q * tc);
	printf("first contact: run t %.12g s, closing %.12g m/s; by hand t %.12g s, closing %.12g m/s\n", r.out.tContact,
	       r.out.contactNormalVelocity, tc, vc);
	assert_true(r.out.contact);
	near(r.out.tContact, tc, 1e-9, "first contact time (s)");
	near(r.out.contactNormalVelocity, vc, 1e-9, "closing speed of the edge on the face (m/s)");
	sst_free(&r);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	unlink(path);
	free(path);
}

int main(void)
{
	const struct CMUnitTest tests[] = {cmocka_unit_test(test_plugin_unit), cmocka_unit_test(test_bounce),
	                                   cmocka_unit_test(test_closing_speed_edge_on_face)};
	return sst_finish(cmocka_run_group_tests(tests, NULL, NULL));
}
