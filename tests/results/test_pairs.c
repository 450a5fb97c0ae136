/*
 * Clearance per body pair and relative outputs for several pairs (issue 15), three spheres
 * in free flight (no forces, so every trajectory is a straight line the integrator follows
 * to round-off) against closed forms written here:
 *   A: radius 0.5 m at rest at the origin;
 *   B: radius 0.3 m at (-2, 1.5, 0) m moving at (1, 0, 0) m/s: |AB| = sqrt((t - 2)^2 + 1.5^2),
 *      clearance |AB| - 0.8, least 0.7 m at t = 2 s (inside the run, between output samples
 *      and integrator steps: located on the dense output);
 *   C: radius 0.2 m at (0, -3, 0) m moving at (0, -0.5, 0) m/s: clearance A-C 3 + 0.5 t - 0.7,
 *      least at t = 0; B-C sqrt((t - 2)^2 + (4.5 + 0.5 t)^2) - 0.5, least at t = 0 (its
 *      derivative 2.5 t + 0.5 > 0).
 * Checked: the history's clearance.<a>-<b> columns at every sample, each pair's minimum and
 * its time, the overall minimum equal to the least pair minimum, requirements naming their
 * pair, a never-touching pair left out, the relative outputs of a second pair (rel.A-C.*), and
 * located refusals of a requirement pair that names an unknown body or a never-touching pair.
 */
#include "sstest.h"

#include "mc/mc.h"

#define THREE \
	"name: three\n" \
	"time: {end: 4 s, output_step: 0.15 s}\n" \
	"integrator: {plugin: dopri5, rtol: 1e-12, atol: 1e-14}\n" \
	"bodies:\n" \
	"  - name: A\n" \
	"    mass: 100 kg\n" \
	"    inertia: {Ix: 10 kg m^2, Iy: 10 kg m^2, Iz: 10 kg m^2}\n" \
	"    initial: {position: [0 m, 0 m, 0 m], velocity: [0 m/s, 0 m/s, 0 m/s]}\n" \
	"    geometry: [{name: ball, shape: sphere, radius: 0.5 m}]\n" \
	"  - name: B\n" \
	"    mass: 100 kg\n" \
	"    inertia: {Ix: 10 kg m^2, Iy: 10 kg m^2, Iz: 10 kg m^2}\n" \
	"    initial: {position: [-2 m, 1.5 m, 0 m], velocity: [1 m/s, 0 m/s, 0 m/s]}\n" \
	"    geometry: [{name: ball, shape: sphere, radius: 0.3 m}]\n" \
	"  - name: C\n" \
	"    mass: 100 kg\n" \
	"    inertia: {Ix: 10 kg m^2, Iy: 10 kg m^2, Iz: 10 kg m^2}\n" \
	"    initial: {position: [0 m, -3 m, 0 m], velocity: [0 m/s, -0.5 m/s, 0 m/s]}\n" \
	"    geometry: [{name: ball, shape: sphere, radius: 0.2 m}]\n" \
	"%s"

static double clearAB(double t) { return hypot(t - 2.0, 1.5) - 0.8; }
static double clearAC(double t) { return 3.0 + 0.5 * t - 0.7; }
static double clearBC(double t) { return hypot(t - 2.0, 4.5 + 0.5 * t) - 0.5; }

static ssScenario *make(ssRegistry *reg, const char *tail, ssDiag *diagOut)
{
	char text[4096];
	snprintf(text, sizeof text, THREE, tail);
	char *path = sst_write_temp(text);
	ssScenario *s;
	if (diagOut) {
		s = ssLoadScenario(path, reg, diagOut);
	} else {
		s = sst_load(path, reg);
		SST_CHECK(s != NULL, "scenario loads:\n%s", text);
	}
	unlink(path);
	free(path);
	return s;
}

static void pairs(ssRegistry *reg)
{
	ssScenario *s = make(reg,
	                     "relative: [[A, B], [A, C]]\n"
	                     "requirements:\n"
	                     "  - {name: ab, min_clearance: 60 cm, pair: [B, A]}\n"
	                     "  - {name: ac, min_clearance: 3 m, pair: [A, C]}\n"
	                     "  - {name: all, min_clearance: 60 cm}\n",
	                     NULL);
	if (!s) return;
	SST_CHECK(s->clearancePairCount == 3, "three pairs with a clearance of their own (%d)", s->clearancePairCount);
	sstRun r;
	SST_CHECK(sst_run(s, &r) == 0, "run succeeds");
	int ct = sst_col(&r, "time[s]"), call = sst_col(&r, "clearance[m]"), cab = sst_col(&r, "clearance.A-B[m]"),
	    cac = sst_col(&r, "clearance.A-C[m]"), cbc = sst_col(&r, "clearance.B-C[m]");
	SST_CHECK(cab >= 0 && cac >= 0 && cbc >= 0 && call >= 0, "history has clearance, clearance.A-B, A-C, B-C");
	int rd = sst_col(&r, "rel.distance[m]"), r2d = sst_col(&r, "rel.A-C.distance[m]"), r2s = sst_col(&r, "rel.A-C.speed[m/s]");
	SST_CHECK(rd >= 0 && r2d >= 0 && r2s >= 0, "history has rel.distance and rel.A-C.distance, rel.A-C.speed");
	if (cab < 0 || cac < 0 || cbc < 0 || call < 0 || rd < 0 || r2d < 0 || r2s < 0) {
		sst_free(&r);
		ssScenario_Destroy(s);
		return;
	}
	double err = 0, errAll = 0, errRel = 0;
	for (int i = 0; i < r.rows; ++i) {
		double t = sst_at(&r, i, ct);
		err = fmax(err, fabs(sst_at(&r, i, cab) - clearAB(t)));
		err = fmax(err, fabs(sst_at(&r, i, cac) - clearAC(t)));
		err = fmax(err, fabs(sst_at(&r, i, cbc) - clearBC(t)));
		errAll = fmax(errAll, fabs(sst_at(&r, i, call) - fmin(clearAB(t), fmin(clearAC(t), clearBC(t)))));
		errRel = fmax(errRel, fabs(sst_at(&r, i, rd) - (clearAB(t) + 0.8)));
		errRel = fmax(errRel, fabs(sst_at(&r, i, r2d) - (clearAC(t) + 0.7)));
		errRel = fmax(errRel, fabs(sst_at(&r, i, r2s) - 0.5));
	}
	/* straight lines integrated to round-off (metre-sized values, 1e-15 relative) and the
	 * sphere distance from GJK's centre points: 1e-9 m is far above both, far below any
	 * clearance of interest */
	SST_NEAR(err, 0, 1e-9, "each pair's clearance against its closed form, every sample (m)");
	SST_NEAR(errAll, 0, 1e-9, "clearance[m] = least of the three, every sample (m)");
	SST_NEAR(errRel, 0, 1e-9, "rel.distance (A-B), rel.A-C.distance and speed against closed forms (m)");
	SST_CHECK(r.out.pairCount == 3, "outcome has three pairs (%d)", r.out.pairCount);
	/* pair order: A-B, A-C, B-C (body order) */
	SST_NEAR(r.out.pairMinClearance[0], 0.7, 1e-9, "A-B minimum (m)");
	/* the time of a minimum: the golden section stops at 1e-10 s, but the distance is flat
	 * there (0.7 + (t-2)^2 / 3), so double precision places it within sqrt(1e-16 * 3 * 0.7)
	 * ~ 1e-8 s: 1e-6 s */
	SST_NEAR(r.out.tPairMinClearance[0], 2.0, 1e-6, "A-B minimum at t = 2 s");
	SST_NEAR(r.out.pairMinClearance[1], 2.3, 1e-12, "A-C minimum at the start (m)");
	SST_NEAR(r.out.tPairMinClearance[1], 0.0, 0.0, "A-C minimum at t = 0");
	SST_NEAR(r.out.pairMinClearance[2], clearBC(0), 1e-12, "B-C minimum at the start (m)");
	SST_CHECK(r.out.minClearance == r.out.pairMinClearance[0], "overall minimum = A-B's (%.17g, %.17g)", r.out.minClearance,
	          r.out.pairMinClearance[0]);
	SST_NEAR(r.out.relFinalDistance[1], clearAC(4.0) + 0.7, 1e-9, "rel pair A-C: final distance (m)");
	SST_NEAR(r.out.relFinalSpeed[1], 0.5, 1e-12, "rel pair A-C: final speed (m/s)");
	/* requirements: ab (pair [B, A], either order) 0.7 >= 0.6 passes; ac 2.3 < 3 fails;
	 * all: the overall 0.7 */
	SST_NEAR(r.out.requirementValue[0], 0.7, 1e-9, "requirement ab measures A-B's minimum (m)");
	SST_CHECK(r.out.requirementPass[0] == 1, "requirement ab passes");
	SST_NEAR(r.out.requirementValue[1], 2.3, 1e-12, "requirement ac measures A-C's minimum (m)");
	SST_CHECK(r.out.requirementPass[1] == 0, "requirement ac fails (2.3 m < 3 m)");
	SST_NEAR(r.out.requirementValue[2], 0.7, 1e-9, "requirement all measures the overall minimum (m)");
	sst_free(&r);
	ssScenario_Destroy(s);
}

static void neverTouch(ssRegistry *reg)
{
	ssScenario *s = make(reg, "contact: {never_touch: [[C, B]]}\n", NULL);
	if (!s) return;
	SST_CHECK(s->clearancePairCount == 2, "B-C left out: two pairs (%d)", s->clearancePairCount);
	sstRun r;
	SST_CHECK(sst_run(s, &r) == 0, "run succeeds");
	SST_CHECK(sst_col(&r, "clearance.B-C[m]") < 0, "no clearance.B-C column");
	SST_CHECK(sst_col(&r, "clearance.A-B[m]") >= 0 && sst_col(&r, "clearance.A-C[m]") >= 0, "A-B and A-C columns");
	SST_NEAR(r.out.minClearance, 0.7, 1e-9, "overall minimum without B-C (m)");
	sst_free(&r);
	ssScenario_Destroy(s);
}

/* The relative pairs' own minima (issue 15): three bodies in free flight, no geometry, each
 * line and rotation followed to round-off, against closed forms written here:
 *   P at rest at the origin; Q from (-3, 1, 0) m at (1.5, 0, 0) m/s; R from (2, -2, 1) m at
 *   (-0.5, 1, 0) m/s (E) turning at 0.1 rad/s about its z axis (isotropic inertia: the rate
 *   stays constant, R's x axis turns in the E x-y plane by 0.1 t).
 *   P-Q: |d| = sqrt((1.5 t - 3)^2 + 1), least 1 m at t = 2 s (inside the run, between steps
 *        and samples: located on the dense output); gap (planes at the t = 0 midpoint) 1.5 t,
 *        least 0 at t = 0; axis angle 0.
 *   P-R: |d|^2 = (2 - 0.5 t)^2 + (t - 2)^2 + 1 = 1.25 t^2 - 6 t + 9, least sqrt(1.8) m at
 *        t = 2.4 s; R starts side by side with P (lateral offset sqrt(5) m > axial 2 m), so
 *        the gap is along n = [0, -2, 1] / sqrt(5) (docs/results.md): gap = d . n - sqrt(5)
 *        = -2 t / sqrt(5), falling, least at the end t = 4 s; axis angle 0.1 t, largest
 *        0.4 rad at t = 4 s.
 * Checked: the outcome's per-pair minima and times, the first pair's gap unchanged in meaning
 * (minGap), and runs.csv's columns named by pair (rel.P-R.min_distance[m], ...). */
#define FREE3 \
	"name: free3\n" \
	"time: {end: 4 s, output_step: 0.15 s}\n" \
	"integrator: {plugin: dopri5, rtol: 1e-12, atol: 1e-14}\n" \
	"bodies:\n" \
	"  - name: P\n" \
	"    mass: 100 kg\n" \
	"    inertia: {Ix: 10 kg m^2, Iy: 10 kg m^2, Iz: 10 kg m^2}\n" \
	"    initial: {position: [0 m, 0 m, 0 m], velocity: [0 m/s, 0 m/s, 0 m/s]}\n" \
	"  - name: Q\n" \
	"    mass: 100 kg\n" \
	"    inertia: {Ix: 10 kg m^2, Iy: 10 kg m^2, Iz: 10 kg m^2}\n" \
	"    initial: {position: [-3 m, 1 m, 0 m], velocity: [1.5 m/s, 0 m/s, 0 m/s]}\n" \
	"  - name: R\n" \
	"    mass: 100 kg\n" \
	"    inertia: {Ix: 10 kg m^2, Iy: 10 kg m^2, Iz: 10 kg m^2}\n" \
	"    initial: {position: [2 m, -2 m, 1 m], velocity: [-0.5 m/s, 1 m/s, 0 m/s], rate: [0 rad/s, 0 rad/s, 0.1 rad/s]}\n" \
	"relative: [[P, Q], [P, R]]\n"

static void relativeMinima(ssRegistry *reg)
{
	char *path = sst_write_temp(FREE3);
	ssScenario *s = sst_load(path, reg);
	unlink(path);
	free(path);
	SST_CHECK(s != NULL, "free3 scenario loads");
	if (!s) return;
	sstRun r;
	SST_CHECK(sst_run(s, &r) == 0, "run succeeds");
	/* distances: straight lines integrated at rtol 1e-12 on metre-sized values, so 1e-9 m is
	 * far above the round-off. Times of interior minima: the distance is flat there (curvature
	 * 2.25 and 1.25 / sqrt(1.8) per s^2), so double precision places the minimum within
	 * sqrt(2e-16 / 0.9) ~ 1.5e-8 s whatever the golden section's 1e-9 of a step: 1e-6 s. */
	SST_NEAR(r.out.relMinDistance[0], 1.0, 1e-9, "P-Q least CG distance (m)");
	SST_NEAR(r.out.relTMinDistance[0], 2.0, 1e-6, "P-Q least distance at t = 2 s");
	SST_NEAR(r.out.minGap, 0.0, 1e-12, "P-Q (first pair) least gap at the start (m)");
	SST_NEAR(r.out.tMinGap, 0.0, 0.0, "P-Q least gap at t = 0");
	SST_NEAR(r.out.relMinDistance[1], sqrt(1.8), 1e-9, "P-R least CG distance (m)");
	SST_NEAR(r.out.relTMinDistance[1], 2.4, 1e-6, "P-R least distance at t = 2.4 s");
	/* the end values: the run's last point, t = 4 s exactly; the rotation integrated at rtol
	 * 1e-12: 1e-9 */
	SST_NEAR(r.out.relMinGap[1], -8.0 / sqrt(5.0), 1e-9, "P-R least gap (side by side), at the end (m)");
	SST_NEAR(r.out.relTMinGap[1], 4.0, 0.0, "P-R least gap at t = 4 s");
	SST_NEAR(r.out.relMaxAxisAngle[1], 0.4, 1e-9, "P-R largest axis angle (rad)");
	SST_NEAR(r.out.relTMaxAxisAngle[1], 4.0, 0.0, "P-R largest axis angle at t = 4 s");
	/* runs.csv: the further pair's columns by name hold the outcome's values */
	int n = ssMc_OutcomeCount(s);
	double *v = calloc((size_t)n, sizeof *v);
	if (v) {
		ssMc_Outcomes(s, &r.out, NULL, v);
		const char *want[] = {"rel.P-R.min_distance[m]", "rel.P-R.t_min_distance[s]", "rel.P-R.min_gap[m]",
		                      "rel.P-R.t_min_gap[s]", "rel.P-R.max_axis_angle[rad]", "rel.P-R.t_max_axis_angle[s]"};
		double value[] = {r.out.relMinDistance[1], r.out.relTMinDistance[1], r.out.relMinGap[1],
		                  r.out.relTMinGap[1], r.out.relMaxAxisAngle[1], r.out.relTMaxAxisAngle[1]};
		for (int w = 0; w < 6; ++w) {
			int found = -1;
			for (int k = 0; k < n; ++k) {
				char buf[256];
				if (!strcmp(ssMc_OutcomeName(s, k, buf, sizeof buf), want[w])) found = k;
			}
			SST_CHECK(found >= 0 && v[found] == value[w], "runs.csv column %s = the outcome's %.17g", want[w], value[w]);
		}
		free(v);
	}
	sst_free(&r);
	ssScenario_Destroy(s);
}

/* a refusal: the message names the file position of the pair and says why */
static void refused(ssRegistry *reg, const char *tail, const char *want, const char *what)
{
	ssDiag d;
	ssDiag_Init(&d);
	ssScenario *s = make(reg, tail, &d);
	char *text = NULL;
	size_t len = 0;
	FILE *mem = open_memstream(&text, &len);
	if (mem) {
		ssDiag_Print(&d, mem);
		fclose(mem);
	}
	SST_CHECK(s == NULL, "%s: refused", what);
	SST_CHECK(text && strstr(text, want) != NULL, "%s: message has '%s':\n%s", what, want, text ? text : "");
	/* the pair is on the scenario's line 21 (the tail's first lines start at 20) */
	SST_CHECK(text && strstr(text, ":21:") != NULL, "%s: located at line 21:\n%s", what, text ? text : "");
	free(text);
	ssDiag_Free(&d);
	if (s) ssScenario_Destroy(s);
}

int main(void)
{
	ssRegistry *reg = ssCreateRegistry(1);
	pairs(reg);
	neverTouch(reg);
	relativeMinima(reg);
	refused(reg, "requirements:\n  - {name: ab, min_clearance: 60 cm, pair: [A, D]}\n", "'D'", "unknown body");
	refused(reg, "requirements:\n  - {name: ab, min_clearance: 60 cm, pair: [A, A]}\n", "two different bodies",
	        "a body paired with itself");
	refused(reg,
	        "contact: {never_touch: [[B, C]]}\n"
	        "requirements: [{name: bc, min_clearance: 60 cm, pair: [B, C]}]\n",
	        "never_touch", "a never-touching pair");
	ssRegistry_Destroy(reg);
	if (sst_failures) fprintf(stderr, "%d failure(s)\n", sst_failures);
	return sst_finish(sst_failures);
}
