/*
 * Torque-free rigid body (PHYSICS.md 2), against the analytic solution and the
 * conservation laws.
 *
 * 1. Axisymmetric body (Ix axial, It = Iy = Iz), spin p and a transverse rate: in the body
 *    frame the transverse rate vector rotates at lambda = (Ix - It)/It * p, p stays constant:
 *      q(t) = q0 cos(lambda t) - r0 sin(lambda t),  r(t) = r0 cos(lambda t) + q0 sin(lambda t).
 * 2. Asymmetric body with products of inertia: rotational kinetic energy and the inertial
 *    angular momentum vector H_E = C I w are conserved.
 */
#include "sstest.h"

#include "body/rigidbody.h"

#define AXISYMSCENARIO \
	"name: axisym\n" \
	"time: {end: 10 s, output_step: 10 ms}\n" \
	"integrator: {plugin: %s}\n" \
	"bodies:\n" \
	"  - name: lower\n" \
	"    mass: 2000 kg\n" \
	"    inertia: {Ix: 2500, Iy: 25000, Iz: 25000, Ixy: 0, Ixz: 0, Iyz: 0}\n" \
	"    initial: {rate: [18.84955592153876, 0.1, -0.05]}\n"

static void axisymmetric(ssRegistry *reg, const char *integrator, double rtolOrStep, double tol)
{
	char text[2048];
	snprintf(text, sizeof text, AXISYMSCENARIO, integrator);
	char *path = sst_write_temp(text);
	ssScenario *s = sst_load(path, reg);
	SST_CHECK(s != NULL, "scenario loads");
	if (!s) return;
	if (!strcmp(integrator, "dopri5")) {
		sst_set(&s->integrator, "rtol", 0, rtolOrStep);
		sst_set(&s->integrator, "atol", 0, rtolOrStep * 1e-2);
	} else {
		sst_set(&s->integrator, "step", 0, rtolOrStep);
	}
	sstRun r;
	SST_CHECK(sst_run(s, &r) == 0, "run succeeds");
	const double Ix = 2500, It = 25000, p0 = 18.84955592153876, q0 = 0.1, r0 = -0.05;
	const double lambda = (Ix - It) / It * p0;
	int ct = sst_col(&r, "time[s]"), cp = sst_col(&r, "lower.p[rad/s]"), cq = sst_col(&r, "lower.q[rad/s]"),
	    cr = sst_col(&r, "lower.r[rad/s]");
	double maxErr = 0, maxErrP = 0;
	for (int i = 0; i < r.rows; ++i) {
		double t = sst_at(&r, i, ct);
		double qa = q0 * cos(lambda * t) - r0 * sin(lambda * t), ra = r0 * cos(lambda * t) + q0 * sin(lambda * t);
		maxErr = fmax(maxErr, fmax(fabs(sst_at(&r, i, cq) - qa), fabs(sst_at(&r, i, cr) - ra)));
		maxErrP = fmax(maxErrP, fabs(sst_at(&r, i, cp) - p0));
	}
	char what[128];
	SST_CHECK(r.rows == 1001, "1001 samples over 10 s at 10 ms, got %d", r.rows);
	SST_CHECK(fabs(sst_at(&r, r.rows - 1, ct) - 10.0) < 1e-12, "last sample at 10 s");
	snprintf(what, sizeof what, "%s: max transverse-rate error over 10 s (rad/s)", integrator);
	SST_NEAR(maxErr, 0, tol, what);
	snprintf(what, sizeof what, "%s: max spin-rate drift (rad/s)", integrator);
	SST_NEAR(maxErrP, 0, tol, what);
	sst_free(&r);
	ssScenario_Destroy(s);
	unlink(path);
	free(path);
}

static const char *productsScenario =
	"name: products\n"
	"time: {end: 20 s, output_step: 50 ms}\n"
	"integrator: {plugin: dopri5, rtol: 1e-13, atol: 1e-15}\n"
	"bodies:\n"
	"  - name: tumbler\n"
	"    mass: 500 kg\n"
	"    inertia: {Ix: 50, Iy: 200, Iz: 230, Ixy: 8, Ixz: -5, Iyz: 12}\n"
	"    initial: {rate: [2.0, 0.7, -0.4], euler: [0.1, -0.2, 0.3]}\n";

static void asymmetricProducts(ssRegistry *reg)
{
	char *path = sst_write_temp(productsScenario);
	ssScenario *s = sst_load(path, reg);
	SST_CHECK(s != NULL, "scenario loads");
	if (!s) return;
	sstRun r;
	SST_CHECK(sst_run(s, &r) == 0, "run succeeds");
	double I[3][3];
	const double c[6] = {50, 200, 230, 8, -5, 12};
	ssInertia_Tensor(c, I);
	int cp = sst_col(&r, "tumbler.p[rad/s]"), cphi = sst_col(&r, "tumbler.phi[rad]");
	double T0 = 0, H0[3] = {0}, maxT = 0, maxH = 0, H0n = 0;
	for (int i = 0; i < r.rows; ++i) {
		double w[3] = {sst_at(&r, i, cp), sst_at(&r, i, cp + 1), sst_at(&r, i, cp + 2)};
		double e[3] = {sst_at(&r, i, cphi), sst_at(&r, i, cphi + 1), sst_at(&r, i, cphi + 2)};
		double q[4], C[3][3], Iw[3], H[3];
		ssQuat_FromEuler(e, q);
		ssQuat_ToDcm(q, C);
		for (int k = 0; k < 3; ++k) Iw[k] = I[k][0] * w[0] + I[k][1] * w[1] + I[k][2] * w[2];
		for (int k = 0; k < 3; ++k) H[k] = C[k][0] * Iw[0] + C[k][1] * Iw[1] + C[k][2] * Iw[2];
		double T = 0.5 * (w[0] * Iw[0] + w[1] * Iw[1] + w[2] * Iw[2]);
		if (i == 0) {
			T0 = T;
			memcpy(H0, H, sizeof H0);
			H0n = sqrt(H[0] * H[0] + H[1] * H[1] + H[2] * H[2]);
		}
		maxT = fmax(maxT, fabs(T - T0) / T0);
		double dH = sqrt((H[0] - H0[0]) * (H[0] - H0[0]) + (H[1] - H0[1]) * (H[1] - H0[1]) + (H[2] - H0[2]) * (H[2] - H0[2]));
		maxH = fmax(maxH, dH / H0n);
	}
	/* The issue asks for drift at most 1e-10 at tight tolerance: at rtol 1e-13 the local
	 * errors are ~1e-13 per step; over a few thousand steps they stay below 1e-11. The Euler
	 * angles in history.csv are written with 12 significant digits, which alone limits the
	 * reconstructed H to ~1e-11 relative, still well inside the bound. */
	SST_NEAR(maxT, 0, 1e-10, "relative kinetic-energy drift over 20 s");
	SST_NEAR(maxH, 0, 1e-10, "relative drift of the inertial angular momentum vector over 20 s");
	sst_free(&r);
	ssScenario_Destroy(s);
	unlink(path);
	free(path);
}

int main(void)
{
	ssRegistry *reg = ssCreateRegistry(1);
	/* dopri5 at rtol 1e-11 keeps the local error per step near 1e-11 of the rates (0.1 rad/s);
	 * over ~27 precession cycles the global phase error stays under 1e-8 rad/s (measured
	 * 5e-11).
	 * rk4 at h = 1 ms: for the linear rotation of the transverse rate at lambda, RK4's
	 * amplification factor has the exact modulus to O(h^6) and a phase error of
	 * (lambda h)^5 / 120 per step; over t / h steps the transverse rate |w_t| is off by
	 * |w_t| (lambda h)^5 / 120 * t / h = 0.112 * 1.17e-11 * 1e4 = 1.3e-8 rad/s. The bound is
	 * 1.5 times that prediction: a lower-order error (or a wrong sign in the gyroscopic
	 * term) is orders of magnitude larger. */
	const double lambda = (2500.0 - 25000.0) / 25000.0 * 18.84955592153876, h = 1e-3;
	const double predicted = hypot(0.1, 0.05) * pow(fabs(lambda) * h, 5) / 120.0 * 10.0 / h;
	printf("info rk4 predicted transverse-rate error %.3g rad/s\n", predicted);
	axisymmetric(reg, "dopri5", 1e-11, 1e-8);
	axisymmetric(reg, "rk4", h, 1.5 * predicted);
	asymmetricProducts(reg);
	ssRegistry_Destroy(reg);
	if (sst_failures) fprintf(stderr, "%d failure(s)\n", sst_failures);
	return sst_finish(sst_failures);
}
