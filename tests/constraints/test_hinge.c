/*
 * hinge and ball_joint end to end (issue 15), through the core (ssLoadScenario + ssSimulate):
 *
 * 1. Rigid rotation about the hinge. body_a is immovable in effect (1e12 kg, 1e12 kg m^2:
 *    the hinge loads below, < 1e3 N, move it by < 1e-9 m over the run); body_b (50 kg,
 *    Iz = 20 kg m^2, principal axes) has its CG L = 1.5 m from the hinge line (body_a's z
 *    axis through its point (1, 0, 0)) and carries a constant body-frame moment
 *    (Mx, 0, Mz) = (40, 0, 150) N m. Exact solution: theta = Mz t^2 / (2 J), J = Iz + m L^2
 *    (the x moment is taken by the rotation rows and turns nothing); the hinge force on
 *    body_b is m a_CG with a_CG = L theta'' (-sin, cos, 0) - L theta'^2 (cos, sin, 0) (body_a
 *    axes) and the constraint moment magnitude |Mx|.
 *    The hinge releases at angle_limit = 60 deg: t* = sqrt(2 J theta_lim / Mz), located to
 *    1e-9 s; after it body_b is free (its CG velocity then changes only by no force: the
 *    body-frame moment does not push the CG).
 * 2. Momentum: two comparable free bodies (200 kg and 50 kg), no load, body_b spinning about
 *    the hinge at 2 rad/s; the joint's internal forces keep the total linear momentum and
 *    the angular momentum about the origin of E; at the release (angle limit 60 deg, reached
 *    at about 0.6 s while the relative rate slows down: the angle peaks at 1.2 rad) and
 *    after it (free bodies) they stay, and each body's own momentum stays constant after.
 * 3. ball_joint: the same two bodies joined at the point; body_b spinning about an axis
 *    through its CG tilted to the joint; the points stay together (gap), momentum is kept,
 *    the release at t_release = 0.2 s is located to 1e-9 s and the bodies fly free after.
 *
 * Tolerances: dopri5 at rtol 1e-11 / atol 1e-13 gives global errors ~1e-10 of the state
 * scale over these short runs; the Baumgarte terms keep the drift of the rows at that level.
 * Angles and their rates 1e-8 (relative to theta up to 1 rad), forces 1e-6 relative
 * (the multipliers come from the same accelerations, one solve), momentum 1e-9 relative.
 * A missing velocity product term or a wrong sign would show at the 1e-3 level.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "e2e_common.h"

#include "sstcheck.h"

static const char kRotation[] =
	"name: hinge_rotation\n"
	"plugin_paths: [test_plugins]\n"
	"time: {end: 1.5 s, output_step: 1 ms}\n"
	"integrator: {plugin: dopri5, rtol: 1e-11, atol: 1e-13}\n"
	"bodies:\n"
	"  - name: base\n"
	"    mass: 1e12 kg\n"
	"    inertia: {Ix: 1e12 kg m^2, Iy: 1e12 kg m^2, Iz: 1e12 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	"    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
	"  - name: door\n"
	"    mass: 50 kg\n"
	"    inertia: {Ix: 8 kg m^2, Iy: 15 kg m^2, Iz: 20 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	"    initial: {position: [2.5 m, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
	"mechanisms:\n"
	"  - plugin: hinge\n"
	"    name: hinge\n"
	"    body_a: base\n"
	"    body_b: door\n"
	"    point_a: [1 m, 0, 0]\n"
	"    point_b: [-1.5 m, 0, 0]\n"
	"    axis: [0, 0, 1]\n"
	"    angle_limit: 60 deg\n"
	"forces:\n"
	"  - plugin: ctest_load\n"
	"    name: load\n"
	"    body: door\n"
	"    moment: [40 N m, 0, 150 N m]\n";

static void testRotation(void)
{
	ctRun r;
	if (ct_run_yaml("hinge_rotation.yaml", kRotation, &r) != 0) {
		failures++;
		return;
	}
	const double m = 50, L = 1.5, Iz = 20, Mz = 150, Mx = 40, J = Iz + m * L * L, thLim = 60 * M_PI / 180;
	const double tStar = sqrt(2 * J * thLim / Mz);
	int ct = ct_col(&r, "time"), cth = ct_col(&r, "hinge.angle"), cfx = ct_col(&r, "hinge.reaction_x");
	int cmom = ct_col(&r, "hinge.reaction_moment"), catt = ct_col(&r, "hinge.attached");
	int crel = ct_col(&r, "hinge.release_time"), cgap = ct_col(&r, "hinge.gap");
	if (ct < 0 || cth < 0 || cfx < 0 || cmom < 0 || catt < 0 || crel < 0 || cgap < 0) {
		failures++;
		ct_run_free(&r);
		return;
	}
	double eTh = 0, eF = 0, eM = 0, eGap = 0, ePsi = 0;
	int n = 0;
	for (int i = 0; i < r.rows; ++i) {
		double t = ct_val(&r, i, ct);
		if (t >= tStar - 1e-6) break;
		double th = Mz * t * t / (2 * J), thd = Mz * t / J, thdd = Mz / J;
		eTh = fmax(eTh, fabs(ct_val(&r, i, cth) - th));
		ctBody D;
		ct_body_at(&r, "door", i, &D);
		ePsi = fmax(ePsi, fabs(atan2(D.C[1][0], D.C[0][0]) - th)); /* the door's yaw is theta */
		double a[3] = {-L * thdd * sin(th) - L * thd * thd * cos(th), L * thdd * cos(th) - L * thd * thd * sin(th), 0};
		for (int k = 0; k < 3; ++k) eF = fmax(eF, fabs(ct_val(&r, i, cfx + k) - m * a[k]));
		eM = fmax(eM, fabs(ct_val(&r, i, cmom) - Mx));
		eGap = fmax(eGap, ct_val(&r, i, cgap));
		if (ct_val(&r, i, catt) < 0.5) {
			printf("FAIL released early at t = %g\n", t);
			failures++;
			break;
		}
		n++;
	}
	printf("hinge rotation: %d samples before the release at t* = %.12g s\n", n, tStar);
	CHECK_LOG(n > 1000, "samples compared %d (> %d)", n, 1000);
	CHECK_LOG(eTh <= 1e-8, "max |theta - Mz t^2 / 2J| %.3g rad (tol %.0e)", eTh, 1e-8);
	CHECK_LOG(ePsi <= 1e-8, "max |door yaw - theta| %.3g rad (tol %.0e)", ePsi, 1e-8);
	/* the reaction reaches m L theta'^2 = 50 * 1.5 * (150 t_star / J)^2 ~ 180 N at the release: 1e-6 relative */
	CHECK_LOG(eF <= 2e-4, "max |reaction - m a_CG| %.3g N (tol %.0e, ~1e-6 of the load)", eF, 2e-4);
	CHECK_LOG(eM <= 4e-5, "max |reaction moment - |Mx|| %.3g N m (tol %.0e)", eM, 4e-5);
	CHECK_LOG(eGap <= 1e-9, "max hinge gap %.3g m (tol %.0e)", eGap, 1e-9);
	double tLoc = ct_val(&r, r.rows - 1, crel);
	CHECK_LOG(fabs(tLoc - tStar) <= 1e-9, "|located release - sqrt(2 J theta_lim / Mz)| %.3g s (tol %.0e)",
	      fabs(tLoc - tStar), 1e-9);
	/* after the release: no force on the door, its CG velocity in E stays */
	int i1 = -1, i2 = r.rows - 1;
	for (int i = 0; i < r.rows; ++i)
		if (ct_val(&r, i, ct) > tStar + 1e-3) {
			i1 = i;
			break;
		}
	if (i1 > 0) {
		ctBody A, B;
		ct_body_at(&r, "door", i1, &A);
		ct_body_at(&r, "door", i2, &B);
		double dv = 0;
		for (int k = 0; k < 3; ++k) dv = fmax(dv, fabs(B.vE[k] - A.vE[k]));
		CHECK_LOG(dv <= 1e-9, "door CG velocity change after the release %.3g m/s (tol %.0e)", dv, 1e-9);
		/* at the release the door's CG speed was L theta'(t*) */
		double sp = sqrt(A.vE[0] * A.vE[0] + A.vE[1] * A.vE[1] + A.vE[2] * A.vE[2]);
		CHECK_LOG(fabs(sp - L * Mz * tStar / J) <= 1e-8, "|CG speed after release - L theta'(t*)| %.3g m/s (tol %.0e)",
		      fabs(sp - L * Mz * tStar / J), 1e-8);
	} else {
		failures++;
	}
	ct_run_free(&r);
}

/* total linear and angular momentum (about E's origin) of the bodies at a row */
static void momentum(const ctRun *r, int row, const char *const *names, const double *mass,
                     const double (*inertia)[3], int count, double P[3], double H[3])
{
	for (int k = 0; k < 3; ++k) P[k] = H[k] = 0;
	for (int b = 0; b < count; ++b) {
		ctBody s;
		ct_body_at(r, names[b], row, &s);
		double wB[3], IwB[3], IwE[3];
		for (int i = 0; i < 3; ++i) wB[i] = s.C[0][i] * s.wE[0] + s.C[1][i] * s.wE[1] + s.C[2][i] * s.wE[2];
		for (int i = 0; i < 3; ++i) IwB[i] = inertia[b][i] * wB[i];
		for (int i = 0; i < 3; ++i) IwE[i] = s.C[i][0] * IwB[0] + s.C[i][1] * IwB[1] + s.C[i][2] * IwB[2];
		double mv[3] = {mass[b] * s.vE[0], mass[b] * s.vE[1], mass[b] * s.vE[2]};
		for (int i = 0; i < 3; ++i) P[i] += mv[i];
		H[0] += s.r[1] * mv[2] - s.r[2] * mv[1] + IwE[0];
		H[1] += s.r[2] * mv[0] - s.r[0] * mv[2] + IwE[1];
		H[2] += s.r[0] * mv[1] - s.r[1] * mv[0] + IwE[2];
	}
}

static void conservation(const char *what, const ctRun *r, const char *relCol, double tRelWant, const double *mass,
                         const double (*inertia)[3])
{
	const char *names[2] = {"a", "b"};
	double P0[3], H0[3];
	momentum(r, 0, names, mass, inertia, 2, P0, H0);
	double scaleP = 0, scaleH = 0;
	for (int k = 0; k < 3; ++k) {
		scaleP = fmax(scaleP, fabs(P0[k]));
		scaleH = fmax(scaleH, fabs(H0[k]));
	}
	double eP = 0, eH = 0;
	for (int i = 1; i < r->rows; ++i) {
		double P[3], H[3];
		momentum(r, i, names, mass, inertia, 2, P, H);
		for (int k = 0; k < 3; ++k) {
			eP = fmax(eP, fabs(P[k] - P0[k]));
			eH = fmax(eH, fabs(H[k] - H0[k]));
		}
	}
	printf("%s: |P0| scale %.4g kg m/s, |H0| scale %.4g kg m^2/s\n", what, scaleP, scaleH);
	CHECK_LOG(eP <= 1e-9 * scaleP, "max |P - P0| %.3g kg m/s (tol %.3g, 1e-9 relative)", eP, 1e-9 * scaleP);
	CHECK_LOG(eH <= 1e-9 * scaleH, "max |H - H0| %.3g kg m^2/s (tol %.3g, 1e-9 relative)", eH, 1e-9 * scaleH);
	int crel = ct_col(r, relCol), ct = ct_col(r, "time");
	double tLoc = ct_val(r, r->rows - 1, crel);
	printf("%s: release located at %.12g s\n", what, tLoc);
	if (tRelWant > 0)
		CHECK_LOG(fabs(tLoc - tRelWant) <= 1e-9, "|located release - t_release| %.3g s (tol %.0e)", fabs(tLoc - tRelWant),
		      1e-9);
	else
		CHECK_LOG(tLoc > 0, "released at %.6g s (> 0)", tLoc);
	/* each body free after the release: its own momentum constant */
	int i1 = -1;
	for (int i = 0; i < r->rows; ++i)
		if (ct_val(r, i, ct) > tLoc + 1e-3) {
			i1 = i;
			break;
		}
	if (i1 < 0) {
		failures++;
		return;
	}
	for (int b = 0; b < 2; ++b) {
		ctBody s1, s2;
		ct_body_at(r, names[b], i1, &s1);
		ct_body_at(r, names[b], r->rows - 1, &s2);
		double dv = 0;
		for (int k = 0; k < 3; ++k) dv = fmax(dv, fabs(s2.vE[k] - s1.vE[k]));
		CHECK_LOG(dv <= 1e-9, "free body velocity change after the release %.3g m/s (tol %.0e)", dv, 1e-9);
	}
}

static const char kHingeFree[] =
	"name: hinge_momentum\n"
	"time: {end: 1.5 s, output_step: 1 ms}\n"
	"integrator: {plugin: dopri5, rtol: 1e-11, atol: 1e-13}\n"
	"bodies:\n"
	"  - name: a\n"
	"    mass: 200 kg\n"
	"    inertia: {Ix: 30 kg m^2, Iy: 60 kg m^2, Iz: 70 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	"    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
	"  - name: b\n"
	"    mass: 50 kg\n"
	"    inertia: {Ix: 8 kg m^2, Iy: 15 kg m^2, Iz: 20 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	"    initial: {position: [2.5 m, 0, 0], velocity: [0, 3 m/s, 0], euler: [0, 0, 0], rate: [0, 0, 2 rad/s]}\n"
	"mechanisms:\n"
	"  - plugin: hinge\n"
	"    name: hinge\n"
	"    body_a: a\n"
	"    body_b: b\n"
	"    point_a: [1 m, 0, 0]\n"
	"    point_b: [-1.5 m, 0, 0]\n"
	"    axis: [0, 0, 1]\n"
	"    angle_limit: 60 deg\n";

/* the ball joint: body_b's CG 1.5 m from the joint, spinning about an axis tilted out of
 * the plane; velocity = w x r so the joint point starts at rest */
static const char kBall[] =
	"name: ball_momentum\n"
	"time: {end: 0.5 s, output_step: 1 ms}\n"
	"integrator: {plugin: dopri5, rtol: 1e-11, atol: 1e-13}\n"
	"bodies:\n"
	"  - name: a\n"
	"    mass: 200 kg\n"
	"    inertia: {Ix: 30 kg m^2, Iy: 60 kg m^2, Iz: 70 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	"    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
	"  - name: b\n"
	"    mass: 50 kg\n"
	"    inertia: {Ix: 8 kg m^2, Iy: 15 kg m^2, Iz: 20 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	"    initial: {position: [2.5 m, 0, 0], velocity: [0, 3 m/s, -1.5 m/s], euler: [0, 0, 0], "
	"rate: [0.5 rad/s, 1 rad/s, 2 rad/s]}\n"
	"mechanisms:\n"
	"  - plugin: ball_joint\n"
	"    name: pin\n"
	"    body_a: a\n"
	"    body_b: b\n"
	"    point_a: [1 m, 0, 0]\n"
	"    point_b: [-1.5 m, 0, 0]\n"
	"    t_release: 0.2 s\n";

static void testMomentum(void)
{
	const double mass[2] = {200, 50};
	const double inertia[2][3] = {{30, 60, 70}, {8, 15, 20}};
	ctRun r;
	if (ct_run_yaml("hinge_momentum.yaml", kHingeFree, &r) == 0) {
		conservation("hinge", &r, "hinge.release_time", -1, mass, inertia);
		/* at the located release the hinge angle is the limit */
		int cth = ct_col(&r, "hinge.angle"), ct = ct_col(&r, "time"), crel = ct_col(&r, "hinge.release_time");
		double tLoc = ct_val(&r, r.rows - 1, crel);
		/* the nearest samples bracket it: theta(t) is smooth, its value at the sample before
		 * plus rate * dt must give 60 deg to the sampling's second-order error */
		for (int i = 1; i < r.rows; ++i)
			if (ct_val(&r, i, ct) >= tLoc) {
				double t0 = ct_val(&r, i - 1, ct), th0 = ct_val(&r, i - 1, cth);
				double rate = ct_val(&r, i - 1, ct_col(&r, "hinge.angle_rate"));
				double th = th0 + rate * (tLoc - t0);
				CHECK_LOG(fabs(th - M_PI / 3) <= 1e-5, "|theta at the release - 60 deg| %.3g rad (tol %.0e, first order "
				      "from the sample before)", fabs(th - M_PI / 3), 1e-5);
				break;
			}
		ct_run_free(&r);
	} else {
		failures++;
	}
	if (ct_run_yaml("ball_momentum.yaml", kBall, &r) == 0) {
		conservation("ball_joint", &r, "pin.release_time", 0.2, mass, inertia);
		int cgap = ct_col(&r, "pin.gap"), ct = ct_col(&r, "time"), cf = ct_col(&r, "pin.reaction");
		double gap = 0, fmaxv = 0;
		for (int i = 0; i < r.rows && ct_val(&r, i, ct) < 0.2; ++i) {
			gap = fmax(gap, ct_val(&r, i, cgap));
			fmaxv = fmax(fmaxv, ct_val(&r, i, cf));
		}
		CHECK_LOG(gap <= 1e-9, "ball joint: max gap before the release %.3g m (tol %.0e)", gap, 1e-9);
		/* the pin carries the spinning body's centripetal load: tens of newtons */
		CHECK_LOG(fmaxv > 10, "ball joint: reaction reported, max %.4g N (> 10)", fmaxv);
		ct_run_free(&r);
	} else {
		failures++;
	}
}

/* two halves on symmetric hinges reach their angle limits at the same instant: both must
 * release (the core's event search keeps the earliest crossing of a step; the other one,
 * crossing at the same time, fires with it) */
static const char kSymmetric[] =
	"name: hinge_symmetric\n"
	"plugin_paths: [test_plugins]\n"
	"time: {end: 1.5 s, output_step: 1 ms}\n"
	"integrator: {plugin: dopri5, rtol: 1e-11, atol: 1e-13}\n"
	"bodies:\n"
	"  - name: stage\n"
	"    mass: 3000 kg\n"
	"    inertia: {Ix: 1500 kg m^2, Iy: 6000 kg m^2, Iz: 6000 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	"    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
	"  - name: half_p\n"
	"    mass: 300 kg\n"
	"    inertia: {Ix: 100 kg m^2, Iy: 676 kg m^2, Iz: 576 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	"    initial: {position: [0, 1.25 m, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
	"  - name: half_m\n"
	"    mass: 300 kg\n"
	"    inertia: {Ix: 100 kg m^2, Iy: 676 kg m^2, Iz: 576 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	"    initial: {position: [0, -1.25 m, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
	"mechanisms:\n"
	"  - {plugin: hinge, name: hinge_p, body_a: stage, body_b: half_p, point_a: [-2.4 m, 1.25 m, 0],\n"
	"     point_b: [-2.4 m, 0, 0], axis: [0, 0, 1], angle_limit: 30 deg}\n"
	"  - {plugin: hinge, name: hinge_m, body_a: stage, body_b: half_m, point_a: [-2.4 m, -1.25 m, 0],\n"
	"     point_b: [-2.4 m, 0, 0], axis: [0, 0, -1], angle_limit: 30 deg}\n"
	"forces:\n"
	"  - {plugin: ctest_load, name: push_p, body: half_p, moment: [0, 0, 1500 N m]}\n"
	"  - {plugin: ctest_load, name: push_m, body: half_m, moment: [0, 0, -1500 N m]}\n";

static void testSymmetric(void)
{
	ctRun r;
	if (ct_run_yaml("hinge_symmetric.yaml", kSymmetric, &r) != 0) {
		failures++;
		return;
	}
	double tp = ct_val(&r, r.rows - 1, ct_col(&r, "hinge_p.release_time"));
	double tm = ct_val(&r, r.rows - 1, ct_col(&r, "hinge_m.release_time"));
	printf("symmetric hinges: released at %.12g s and %.12g s\n", tp, tm);
	CHECK_LOG(tp > 0 && tm > 0, "both symmetric hinges released (%.6g s, %.6g s)", tp, tm);
	CHECK_LOG(fabs(tp - tm) <= 1e-9, "|release time difference| %.3g s (tol %.0e)", fabs(tp - tm), 1e-9);
	ct_run_free(&r);
}

int main(void)
{
	testRotation();
	testMomentum();
	testSymmetric();
	return failures ? 1 : 0;
}
