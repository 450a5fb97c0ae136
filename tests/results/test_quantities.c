/*
 * The derived history quantities (docs/results.md), each against an analytic solution or an
 * oracle written here that shares no code with the simulator's:
 *
 * 1. Interface gap: two bodies drifting apart along x at 0.4 m/s, no forces. The gap starts
 *    at 0 and equals the CG distance minus the initial one at every sample (coaxial), and
 *    is 0.4 t. With `separation_plane` given on both bodies 0.1 m apart at t = 0 it starts
 *    at 0.1 and stays distance - (d0 - 0.1). paper_spring's nominal (coaxial) spring
 *    separation: gap = distance - d0 at every sample.
 * 2. Relative attitude: the upper body pitches at q0 = 0.2 rad/s (torque free, p = r = 0:
 *    a pure rotation about y that stays one), the lower does not turn: the angle between
 *    the x axes and the relative rotation angle are both q0 t (while below pi).
 * 3. Lateral acceleration: uniform gravity g = (0, 3, -4) m/s^2 on non-rotating bodies:
 *    the CG acceleration in B is g, lateral sqrt(3^2 + 4^2) = 5 m/s^2, ax = 0.
 * 4. Angular acceleration: a torque-free asymmetric body; the history's pdot, qdot, rdot
 *    must equal Euler's equations I w' = -w x (I w) evaluated from the history's p, q, r
 *    (diagonal inertia, written out here).
 * 5. Roll unwrapped: constant spin p0: phi_unwrapped = p0 t, phi the same wrapped to
 *    (-pi, pi].
 * 6. The per-run outcomes of runs.csv (ssRunOutcome): the minimum gap of an upper stage
 *    coming back at 0.4 m/s against a constant 100 N push on its 500 kg (gap -0.4 t +
 *    0.1 t^2, minimum -0.4 m at t = 2 s, between the integrator's long steps on this
 *    polynomial path: located on the dense output); the largest lateral acceleration in
 *    uniform gravity (5 m/s^2) and the largest angular acceleration of a torque-free
 *    axisymmetric body, |w'| = (1 - Ix/It) |p| sqrt(q^2 + r^2), constant.
 */
#include "sstest.h"

#define TWO_BODIES \
	"name: q\n" \
	"time: {end: 3 s, output_step: 10 ms}\n" \
	"integrator: {plugin: dopri5, rtol: 1e-12, atol: 1e-14}\n" \
	"bodies:\n" \
	"  - name: lower\n" \
	"    mass: 2000 kg\n" \
	"    inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2}\n" \
	"%s" \
	"  - name: upper\n" \
	"    mass: 500 kg\n" \
	"    inertia: {Ix: %s kg m^2, Iy: %s kg m^2, Iz: %s kg m^2}\n" \
	"    initial: {position: [3 m, 0 m, 0 m], velocity: [%s, 0 m/s, 0 m/s], rate: [%s, %s, %s]}\n" \
	"%s" \
	"%s"

static ssScenario *make(ssRegistry *reg, const char *lowerExtra, const char *inertia[3], const char *vx,
                        const char *rate[3], const char *upperExtra, const char *tail)
{
	char text[4096];
	snprintf(text, sizeof text, TWO_BODIES, lowerExtra, inertia[0], inertia[1], inertia[2], vx, rate[0], rate[1],
	         rate[2], upperExtra, tail);
	char *path = sst_write_temp(text);
	ssScenario *s = sst_load(path, reg);
	unlink(path);
	free(path);
	SST_CHECK(s != NULL, "scenario loads:\n%s", text);
	return s;
}

static const char *kAxisym[3] = {"50", "200", "200"};
static const char *kNoRate[3] = {"0 rad/s", "0 rad/s", "0 rad/s"};

static void gap(ssRegistry *reg)
{
	for (int planes = 0; planes < 2; ++planes) {
		ssScenario *s = make(reg, planes ? "    separation_plane: 1.5 m\n" : "", kAxisym, "0.4 m/s", kNoRate,
		                     planes ? "    separation_plane: -1.4 m\n" : "", "");
		if (!s) return;
		sstRun r;
		SST_CHECK(sst_run(s, &r) == 0, "run succeeds");
		int ct = sst_col(&r, "time[s]"), cd = sst_col(&r, "rel.distance[m]"), cg = sst_col(&r, "rel.gap[m]");
		double gap0 = planes ? 0.1 : 0.0, d0 = sst_at(&r, 0, cd);
		double errDist = 0, errAnalytic = 0;
		for (int i = 0; i < r.rows; ++i) {
			double g = sst_at(&r, i, cg);
			errDist = fmax(errDist, fabs(g - (sst_at(&r, i, cd) - d0 + gap0)));
			errAnalytic = fmax(errAnalytic, fabs(g - (gap0 + 0.4 * sst_at(&r, i, ct))));
		}
		/* the same positions through two formulas: round-off of numbers of order 4 m
		 * (1e-15 relative), 1e-12 m is far below any gap of interest and far above that;
		 * the analytic drift 0.4 t: the integrator's error at rtol 1e-12 on a straight line
		 * (exact for dopri5 up to round-off) */
		SST_NEAR(sst_at(&r, 0, cg), gap0, 1e-15, planes ? "gap at t = 0, planes 0.1 m apart (m)" : "gap at t = 0 (m)");
		SST_NEAR(errDist, 0, 1e-12, "gap - (distance - d0 + gap0), every sample, coaxial (m)");
		SST_NEAR(errAnalytic, 0, 1e-12, "gap - (gap0 + 0.4 t), every sample (m)");
		SST_NEAR(r.out.minGap, gap0, 1e-15, "minimum gap is the initial one (m)");
		SST_NEAR(r.out.finalGap, gap0 + 0.4 * 3.0, 1e-12, "final gap (m)");
		sst_free(&r);
		ssScenario_Destroy(s);
	}
}

/* Side by side (a strap-on booster beside its core): the CG offset at t = 0 is more lateral
 * than axial, so the gap is measured along that lateral direction carried by the first
 * body. The core spins at p about its axis (axisymmetric, so the spin is steady: the
 * direction turns as [0, cos pt, sin pt]); the booster drifts at [0.2, 0.5, 0] m/s from
 * [1, 3, 0] m: gap = (3 + 0.5 t) cos(pt) - 3. An axial gap would read 0.2 t. */
static void gapSideBySide(ssRegistry *reg)
{
	const char *text = "name: side\n"
	                   "time: {end: 3 s, output_step: 10 ms}\n"
	                   "integrator: {plugin: dopri5, rtol: 1e-12, atol: 1e-14}\n"
	                   "bodies:\n"
	                   "  - name: core\n"
	                   "    mass: 2000 kg\n"
	                   "    inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2}\n"
	                   "    initial: {rate: [0.1 rad/s, 0 rad/s, 0 rad/s]}\n"
	                   "  - name: booster\n"
	                   "    mass: 500 kg\n"
	                   "    inertia: {Ix: 50 kg m^2, Iy: 200 kg m^2, Iz: 200 kg m^2}\n"
	                   "    initial: {position: [1 m, 3 m, 0 m], velocity: [0.2 m/s, 0.5 m/s, 0 m/s]}\n";
	char *path = sst_write_temp(text);
	ssScenario *s = sst_load(path, reg);
	unlink(path);
	free(path);
	SST_CHECK(s != NULL, "side-by-side scenario loads");
	if (!s) return;
	sstRun r;
	SST_CHECK(sst_run(s, &r) == 0, "run succeeds");
	int ct = sst_col(&r, "time[s]"), cg = sst_col(&r, "rel.gap[m]");
	double err = 0;
	for (int i = 0; i < r.rows; ++i) {
		double t = sst_at(&r, i, ct);
		err = fmax(err, fabs(sst_at(&r, i, cg) - ((3.0 + 0.5 * t) * cos(0.1 * t) - 3.0)));
	}
	/* the core's attitude integrated at rtol 1e-12 over 0.3 rad, times a 4.5 m lever: ~1e-11 m;
	 * 1e-9 m is far below the 1.2 m the axial formula would be off by at the end */
	SST_NEAR(sst_at(&r, 0, cg), 0, 1e-15, "side by side: gap at t = 0 (m)");
	SST_NEAR(err, 0, 1e-9, "side by side: gap - ((3 + 0.5 t) cos(0.1 t) - 3), every sample (m)");
	SST_NEAR(r.out.finalGap, 4.5 * cos(0.3) - 3.0, 1e-9, "side by side: final gap (m)");
	sst_free(&r);
	ssScenario_Destroy(s);
}

/* paper_spring's nominal run: four equal springs push the spinning stages apart along the
 * common axis (coaxial, no tip-off): gap = distance - d0 throughout the spring stroke */
static void gapPaperSpring(ssRegistry *reg)
{
	ssScenario *s = sst_load(SS_SOURCE_DIR "/examples/paper_spring.yaml", reg);
	SST_CHECK(s != NULL, "paper_spring loads");
	if (!s) return;
	sstRun r;
	SST_CHECK(sst_run(s, &r) == 0, "run succeeds");
	int cd = sst_col(&r, "rel.distance[m]"), cg = sst_col(&r, "rel.gap[m]");
	double d0 = sst_at(&r, 0, cd), err = 0;
	for (int i = 0; i < r.rows; ++i) err = fmax(err, fabs(sst_at(&r, i, cg) - (sst_at(&r, i, cd) - d0)));
	/* the nominal stages stay coaxial to round-off (lateral offsets ~1e-16 m, axis angle
	 * ~1e-17 rad over a 4 m distance): 1e-12 m */
	SST_NEAR(sst_at(&r, 0, cg), 0, 1e-15, "paper_spring: gap at t = 0 (m)");
	SST_NEAR(err, 0, 1e-12, "paper_spring: gap - (distance - d0), every sample (m)");
	SST_CHECK(sst_at(&r, r.rows - 1, cg) > 1.0, "the stages separated (final gap %g m)", sst_at(&r, r.rows - 1, cg));
	sst_free(&r);
	ssScenario_Destroy(s);
}

static void relativeAttitude(ssRegistry *reg)
{
	const char *rate[3] = {"0 rad/s", "0.2 rad/s", "0 rad/s"};
	ssScenario *s = make(reg, "", kAxisym, "0.4 m/s", rate, "", "");
	if (!s) return;
	sstRun r;
	SST_CHECK(sst_run(s, &r) == 0, "run succeeds");
	int ct = sst_col(&r, "time[s]"), ca = sst_col(&r, "rel.axis_angle[rad]"), cr = sst_col(&r, "rel.rotation_angle[rad]");
	double errA = 0, errR = 0;
	for (int i = 0; i < r.rows; ++i) {
		double want = 0.2 * sst_at(&r, i, ct);
		errA = fmax(errA, fabs(sst_at(&r, i, ca) - want));
		errR = fmax(errR, fabs(sst_at(&r, i, cr) - want));
	}
	/* a pure rotation at constant rate: the quaternion integrates it to ~rtol (1e-12) */
	SST_NEAR(errA, 0, 1e-10, "axis angle - q0 t, every sample (rad)");
	SST_NEAR(errR, 0, 1e-10, "rotation angle - q0 t, every sample (rad)");
	SST_NEAR(r.out.maxAxisAngle, 0.6, 1e-10, "max axis angle at the end, q0 t = 0.6 rad");
	sst_free(&r);
	ssScenario_Destroy(s);
}

static void lateral(ssRegistry *reg)
{
	ssScenario *s = make(reg, "", kAxisym, "0 m/s", kNoRate, "",
	                     "forces:\n  - {plugin: gravity, g: [0 m/s^2, 3 m/s^2, -4 m/s^2]}\n");
	if (!s) return;
	sstRun r;
	SST_CHECK(sst_run(s, &r) == 0, "run succeeds");
	static const char *const bodies[2] = {"lower", "upper"};
	for (int b = 0; b < 2; ++b) {
		char n[4][96];
		snprintf(n[0], sizeof n[0], "%s.lateral_acceleration[m/s^2]", bodies[b]);
		snprintf(n[1], sizeof n[1], "%s.ax[m/s^2]", bodies[b]);
		snprintf(n[2], sizeof n[2], "%s.ay[m/s^2]", bodies[b]);
		snprintf(n[3], sizeof n[3], "%s.az[m/s^2]", bodies[b]);
		int c[4];
		for (int k = 0; k < 4; ++k) c[k] = sst_col(&r, n[k]);
		double err = 0;
		for (int i = 0; i < r.rows; ++i) {
			err = fmax(err, fabs(sst_at(&r, i, c[0]) - 5.0));
			err = fmax(err, fabs(sst_at(&r, i, c[1])));
			err = fmax(err, fabs(sst_at(&r, i, c[2]) - 3.0));
			err = fmax(err, fabs(sst_at(&r, i, c[3]) + 4.0));
		}
		/* F / m of a constant field: round-off only */
		SST_NEAR(err, 0, 1e-12, "CG acceleration in B = g, lateral 5 m/s^2, every sample (m/s^2)");
	}
	sst_free(&r);
	ssScenario_Destroy(s);
}

static void angularAcceleration(ssRegistry *reg)
{
	const char *inertia[3] = {"150", "200", "260"};
	const char *rate[3] = {"3 rad/s", "0.4 rad/s", "-0.7 rad/s"};
	const double I[3] = {150, 200, 260};
	ssScenario *s = make(reg, "", inertia, "0.4 m/s", rate, "", "");
	if (!s) return;
	sstRun r;
	SST_CHECK(sst_run(s, &r) == 0, "run succeeds");
	int cw[3] = {sst_col(&r, "upper.p[rad/s]"), sst_col(&r, "upper.q[rad/s]"), sst_col(&r, "upper.r[rad/s]")};
	int cd[3] = {sst_col(&r, "upper.pdot[rad/s^2]"), sst_col(&r, "upper.qdot[rad/s^2]"),
	             sst_col(&r, "upper.rdot[rad/s^2]")};
	int cm = sst_col(&r, "upper.angular_acceleration[rad/s^2]");
	double err = 0, errMag = 0, maxMag = 0;
	for (int i = 0; i < r.rows; ++i) {
		double p = sst_at(&r, i, cw[0]), q = sst_at(&r, i, cw[1]), rr = sst_at(&r, i, cw[2]);
		/* Euler's equations for principal axes */
		double want[3] = {(I[1] - I[2]) * q * rr / I[0], (I[2] - I[0]) * rr * p / I[1], (I[0] - I[1]) * p * q / I[2]};
		for (int k = 0; k < 3; ++k) err = fmax(err, fabs(sst_at(&r, i, cd[k]) - want[k]));
		double mag = sqrt(want[0] * want[0] + want[1] * want[1] + want[2] * want[2]);
		errMag = fmax(errMag, fabs(sst_at(&r, i, cm) - mag));
		maxMag = fmax(maxMag, mag);
	}
	/* the same rates through two formulas: round-off relative to rates of a few rad/s and
	 * accelerations of a few rad/s^2: 1e-12 rad/s^2 */
	SST_NEAR(err, 0, 1e-12, "pdot, qdot, rdot vs Euler's equations, every sample (rad/s^2)");
	SST_NEAR(errMag, 0, 1e-12, "|w'| vs Euler's equations (rad/s^2)");
	SST_CHECK(maxMag > 0.1, "the case has angular acceleration (%g rad/s^2)", maxMag);
	sst_free(&r);
	ssScenario_Destroy(s);
}

static void roll(ssRegistry *reg)
{
	const char *rate[3] = {"18.84955592153876 rad/s", "0 rad/s", "0 rad/s"};
	ssScenario *s = make(reg, "", kAxisym, "0.4 m/s", rate, "", "");
	if (!s) return;
	sstRun r;
	SST_CHECK(sst_run(s, &r) == 0, "run succeeds");
	int ct = sst_col(&r, "time[s]"), cu = sst_col(&r, "upper.phi_unwrapped[rad]"), cw = sst_col(&r, "upper.phi[rad]");
	double errU = 0, errW = 0;
	int inRange = 1;
	for (int i = 0; i < r.rows; ++i) {
		double want = 18.84955592153876 * sst_at(&r, i, ct), w = sst_at(&r, i, cw);
		errU = fmax(errU, fabs(sst_at(&r, i, cu) - want));
		errW = fmax(errW, fabs(remainder(w - want, 2 * M_PI)));
		inRange &= w > -M_PI && w <= M_PI;
	}
	/* a spin about a principal axis at rtol 1e-12 over 56 rad */
	SST_NEAR(errU, 0, 1e-9, "phi_unwrapped - p0 t, every sample (rad)");
	SST_NEAR(errW, 0, 1e-9, "phi = p0 t modulo 2 pi (rad)");
	SST_CHECK(inRange, "phi in (-pi, pi] at every sample");
	SST_NEAR(r.out.phiUnwrapped[1], 18.84955592153876 * 3.0, 1e-9, "final phi unwrapped (rad)");
	sst_free(&r);
	ssScenario_Destroy(s);
}

static void runMaxima(ssRegistry *reg)
{
	/* tau 1e9 s: the thrust stays 100 N to 2e-9 relative over the run, which moves the
	 * minimum by ~3e-10 m */
	ssScenario *s = make(reg, "", kAxisym, "-0.4 m/s", kNoRate, "",
	                     "forces:\n  - {plugin: residual_thrust, body: upper, f0: 100 N, tau: 1e9 s}\n");
	if (s) {
		sstRun r;
		SST_CHECK(sst_run(s, &r) == 0, "run succeeds");
		/* the dense output of dopri5 at rtol 1e-12 on a quadratic: round-off and the thrust's
		 * decay above: 1e-9 m; the time of a flat minimum: the search stops at 1e-9 of the step,
		 * but the value is flat there (0.1 dt^2), so 1e-3 s */
		SST_NEAR(r.out.minGap, -0.4, 1e-9, "minimum gap between the steps (m)");
		SST_NEAR(r.out.tMinGap, 2.0, 1e-3, "time of the minimum gap (s)");
		sst_free(&r);
		ssScenario_Destroy(s);
	}
	s = make(reg, "", kAxisym, "0 m/s", kNoRate, "", "forces:\n  - {plugin: gravity, g: [0 m/s^2, 3 m/s^2, -4 m/s^2]}\n");
	if (s) {
		sstRun r;
		SST_CHECK(sst_run(s, &r) == 0, "run succeeds");
		/* F / m of a constant field: round-off only */
		for (int b = 0; b < 2; ++b)
			SST_NEAR(r.out.maxLateralAcc[b], 5.0, 1e-12, "largest lateral acceleration in uniform gravity (m/s^2)");
		sst_free(&r);
		ssScenario_Destroy(s);
	}
	const char *rate[3] = {"3 rad/s", "0.4 rad/s", "-0.7 rad/s"};
	s = make(reg, "", kAxisym, "0.4 m/s", rate, "", "");
	if (s) {
		sstRun r;
		SST_CHECK(sst_run(s, &r) == 0, "run succeeds");
		double want = (1 - 50.0 / 200.0) * 3.0 * sqrt(0.4 * 0.4 + 0.7 * 0.7);
		/* |w'| is constant; the integrated rates keep |(q, r)| to ~rtol: 1e-9 rad/s^2 */
		SST_NEAR(r.out.maxAngularAcc[1], want, 1e-9, "largest angular acceleration, axisymmetric torque-free (rad/s^2)");
		SST_CHECK(r.out.maxAngularAcc[0] == 0, "the lower stage has no angular acceleration (%g)", r.out.maxAngularAcc[0]);
		sst_free(&r);
		ssScenario_Destroy(s);
	}
}

int main(void)
{
	ssRegistry *reg = ssCreateRegistry(1);
	gap(reg);
	gapSideBySide(reg);
	gapPaperSpring(reg);
	relativeAttitude(reg);
	lateral(reg);
	angularAcceleration(reg);
	roll(reg);
	runMaxima(reg);
	ssRegistry_Destroy(reg);
	if (sst_failures) fprintf(stderr, "%d failure(s)\n", sst_failures);
	return sst_finish(sst_failures);
}
