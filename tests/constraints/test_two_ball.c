/*
 * Two ball joints on one pair of bodies, end to end (issue 15: "No end-to-end two-ball-joint
 * run test"), through the core (ssLoadScenario + ssSimulate, as `stagesep run` does).
 *
 * Two ball joints at (1.5, +-0.5, 0) m of body a hold body b (CG at x = 3 m): six
 * translation rows of rank five (together they are a hinge about the line through the two
 * points, the y axis at x = 1.5 m), so the solver drops the dependent row. A constant force
 * F = 400 N along +x on body b's CG, until t_off = 0.3 s, has no moment about that line or
 * about the CGs' line, so the joined pair moves as one rigid body:
 *   t < T = 0.2 s (both joints release at T):  x_a = a t^2 / 2, x_b = 3 m + a t^2 / 2,
 *                                              a = F / (m_a + m_b) = 1 m/s^2, and the
 *                                              joints' forces on b sum along x to
 *                                              R_x = m_b a - F = -F m_a / (m_a + m_b);
 *   T < t < t_off:  a coasts at v(T) = a T; b accelerates at F / m_b;
 *   t > t_off:      both free: the total momentum stays F t_off, each body's velocity stays.
 * Oracles: these closed forms (no code shared with the solver).
 *
 * Tolerances: dopri5 at rtol 1e-11 / atol 1e-13 integrates these polynomial motions to
 * ~1e-12 m over 0.5 s; the Baumgarte terms keep the joint drift at that level; positions
 * and relative motion 1e-9 m, velocities 1e-9 m/s, the located release 1e-9 s, momentum
 * 1e-9 relative, the reaction (multipliers of one solve) 1e-6 relative. A dropped
 * independent row, a joint that did not hold, or a release at the wrong time would show at
 * the 1e-3 level or more.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "e2e_common.h"

#include "sstcheck.h"

static const double kMa = 300.0, kMb = 100.0, kF = 400.0, kT = 0.2, kOff = 0.3, kXb0 = 3.0;

static const char kTwoBall[] =
	"name: two_ball_joints\n"
	"plugin_paths: [test_plugins]\n"
	"time: {end: 0.5 s, output_step: 1 ms}\n"
	"integrator: {plugin: dopri5, rtol: 1e-11, atol: 1e-13}\n"
	"bodies:\n"
	"  - name: a\n"
	"    mass: 300 kg\n"
	"    inertia: {Ix: 40 kg m^2, Iy: 90 kg m^2, Iz: 100 kg m^2, Ixy: 0 kg m^2, Ixz: 0 kg m^2, Iyz: 0 kg m^2}\n"
	"    initial: {position: [0 m, 0 m, 0 m], velocity: [0 m/s, 0 m/s, 0 m/s], euler: [0 deg, 0 deg, 0 deg], "
	"rate: [0 rad/s, 0 rad/s, 0 rad/s]}\n"
	"  - name: b\n"
	"    mass: 100 kg\n"
	"    inertia: {Ix: 10 kg m^2, Iy: 25 kg m^2, Iz: 30 kg m^2, Ixy: 0 kg m^2, Ixz: 0 kg m^2, Iyz: 0 kg m^2}\n"
	"    initial: {position: [3 m, 0 m, 0 m], velocity: [0 m/s, 0 m/s, 0 m/s], euler: [0 deg, 0 deg, 0 deg], "
	"rate: [0 rad/s, 0 rad/s, 0 rad/s]}\n"
	"mechanisms:\n"
	"  - plugin: ball_joint\n"
	"    name: pin_left\n"
	"    body_a: a\n"
	"    body_b: b\n"
	"    point_a: [1.5 m, 0.5 m, 0 m]\n"
	"    point_b: [-1.5 m, 0.5 m, 0 m]\n"
	"    t_release: 0.2 s\n"
	"  - plugin: ball_joint\n"
	"    name: pin_right\n"
	"    body_a: a\n"
	"    body_b: b\n"
	"    point_a: [1.5 m, -0.5 m, 0 m]\n"
	"    point_b: [-1.5 m, -0.5 m, 0 m]\n"
	"    t_release: 0.2 s\n"
	"forces:\n"
	"  - plugin: ctest_load\n"
	"    name: push\n"
	"    body: b\n"
	"    force: [400 N, 0 N, 0 N]\n"
	"    t_off: 0.3 s\n";

/* The closed-form x position and x velocity of body a (which = 0) or b (1) at time t. */
static void expected(int which, double t, double *x, double *v)
{
	double acc = kF / (kMa + kMb), vT = acc * kT;
	double x0 = which ? kXb0 : 0.0;
	if (t <= kT) {
		*x = x0 + 0.5 * acc * t * t;
		*v = acc * t;
		return;
	}
	double xT = x0 + 0.5 * acc * kT * kT;
	if (which == 0) {
		*x = xT + vT * (t - kT);
		*v = vT;
		return;
	}
	double accB = kF / kMb;
	double tau = fmin(t, kOff) - kT;
	double xOff = xT + vT * tau + 0.5 * accB * tau * tau, vOff = vT + accB * tau;
	*x = xOff + vOff * (t - fmin(t, kOff));
	*v = vOff;
}

int main(void)
{
	ctRun r;
	if (ct_run_yaml("two_ball_joints.yaml", kTwoBall, &r) != 0) {
		printf("FAIL the two-ball-joint scenario did not run\n");
		return 1;
	}
	int ct = ct_col(&r, "time");
	int crelL = ct_col(&r, "pin_left.release_time"), crelR = ct_col(&r, "pin_right.release_time");
	int cRxL = ct_col(&r, "pin_left.reaction_x"), cRxR = ct_col(&r, "pin_right.reaction_x");
	int cGapL = ct_col(&r, "pin_left.gap"), cGapR = ct_col(&r, "pin_right.gap");
	if (ct < 0 || crelL < 0 || crelR < 0 || cRxL < 0 || cRxR < 0 || cGapL < 0 || cGapR < 0) {
		ct_run_free(&r);
		return 1;
	}
	double ePos = 0, eVel = 0, eRel = 0, eRot = 0, eGap = 0, eReact = 0;
	double eMomentum = 0, eFree = 0;
	const double reactWant = -kF * kMa / (kMa + kMb);
	int before = 0, after = 0;
	for (int i = 0; i < r.rows; ++i) {
		double t = ct_val(&r, i, ct);
		ctBody A, B;
		if (ct_body_at(&r, "a", i, &A) != 0 || ct_body_at(&r, "b", i, &B) != 0) {
			failures++;
			break;
		}
		double xa, va, xb, vb;
		expected(0, t, &xa, &va);
		expected(1, t, &xb, &vb);
		ePos = fmax(ePos, fmax(fabs(A.r[0] - xa), fabs(B.r[0] - xb)));
		eVel = fmax(eVel, fmax(fabs(A.vE[0] - va), fabs(B.vE[0] - vb)));
		for (int k = 1; k < 3; ++k) {
			ePos = fmax(ePos, fmax(fabs(A.r[k]), fabs(B.r[k])));
			eVel = fmax(eVel, fmax(fabs(A.vE[k]), fabs(B.vE[k])));
		}
		for (int k = 0; k < 3; ++k) eRot = fmax(eRot, fmax(fabs(A.wE[k]), fabs(B.wE[k])));
		if (t < kT) {
			/* one rigid body: b's CG stays at (3, 0, 0) m from a's, the joint points together */
			++before;
			eRel = fmax(eRel, fabs(B.r[0] - A.r[0] - kXb0));
			eGap = fmax(eGap, fmax(ct_val(&r, i, cGapL), ct_val(&r, i, cGapR)));
			/* the joints' force on b sums to what a needs: -F m_a / (m_a + m_b) along x */
			double rx = ct_val(&r, i, cRxL) + ct_val(&r, i, cRxR);
			if (i > 0) eReact = fmax(eReact, fabs(rx - reactWant));
		}
		if (t > kOff) {
			++after;
			double p = kMa * A.vE[0] + kMb * B.vE[0];
			eMomentum = fmax(eMomentum, fabs(p - kF * kOff));
			double xa2, va2, xb2, vb2;
			expected(0, t, &xa2, &va2);
			expected(1, t, &xb2, &vb2);
			eFree = fmax(eFree, fmax(fabs(A.vE[0] - va2), fabs(B.vE[0] - vb2)));
		}
	}
	double tL = ct_val(&r, r.rows - 1, crelL), tR = ct_val(&r, r.rows - 1, crelR);
	printf("two ball joints: %d samples joined, %d after the load ended; releases at %.12g s and %.12g s\n", before,
	       after, tL, tR);
	CHECK_LOG(before > 100 && after > 100, "samples in both phases (%d joined, %d free)", before, after);
	CHECK_LOG(ePos <= 1e-9, "positions against the closed form: max error %.3g m (tol 1e-9)", ePos);
	CHECK_LOG(eVel <= 1e-9, "velocities against the closed form: max error %.3g m/s (tol 1e-9)", eVel);
	CHECK_LOG(eRel <= 1e-9, "joined: no relative motion, max %.3g m (tol 1e-9)", eRel);
	CHECK_LOG(eGap <= 1e-9, "joined: joint points together, max gap %.3g m (tol 1e-9)", eGap);
	CHECK_LOG(eRot <= 1e-9, "no rotation of either body: max rate %.3g rad/s (tol 1e-9)", eRot);
	CHECK_LOG(eReact <= 1e-6 * fabs(reactWant), "joined: the joints' force on b sums to %.6g N: max error %.3g N (tol %.3g)",
	      reactWant, eReact, 1e-6 * fabs(reactWant));
	CHECK_LOG(fabs(tL - kT) <= 1e-9 && fabs(tR - kT) <= 1e-9, "both releases located at T: errors %.3g s, %.3g s (tol 1e-9)",
	      fabs(tL - kT), fabs(tR - kT));
	CHECK_LOG(eMomentum <= 1e-9 * kF * kOff, "free after t_off: total momentum F t_off = %.6g kg m/s to %.3g (tol %.3g)",
	      kF * kOff, eMomentum, 1e-9 * kF * kOff);
	CHECK_LOG(eFree <= 1e-9, "free after t_off: each body's velocity constant, max error %.3g m/s (tol 1e-9)", eFree);
	ct_run_free(&r);
	return failures ? 1 : 0;
}
