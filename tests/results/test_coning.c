/*
 * Coning angle (eq 30) only for a spinning body (docs/results.md, "Coning angle").
 *
 * 1. A stage that does not spin (p = 0, a transverse rate): the history's coning column is
 *    NaN at every sample, the run's maximum is NaN, and a coning requirement tighter than
 *    anything is "not applicable" and passes; validate warns about the requirement.
 * 2. A spinning axisymmetric stage (torque-free): eq 30 still holds at every sample. The
 *    oracle is the angle between the angular momentum H = I w and the body x axis,
 *    acos(Hx / |H|), computed here from the history's p, q, r and the scenario's inertia
 *    (it shares no code with ssConingAngle); a limit below the angle fails with margin
 *    limit - value.
 * 3. The threshold: |p| = 0.05 |wT| with min_spin_ratio 0.1 is not applicable, 0.2 |wT| is.
 */
#include "sstest.h"

#define SCEN \
	"name: coning\n" \
	"time: {end: 2 s, output_step: 10 ms}\n" \
	"integrator: {plugin: dopri5, rtol: 1e-11, atol: 1e-13}\n" \
	"bodies:\n" \
	"  - name: stage\n" \
	"    mass: 500 kg\n" \
	"    inertia: {Ix: 50, Iy: 200, Iz: 200}\n" \
	"    initial: {rate: [%.17g, %.17g, %.17g]}\n" \
	"%s" \
	"requirements:\n" \
	"  - {name: cone, max_coning: %s, body: stage}\n"

static ssScenario *load(ssRegistry *reg, double p, double q, double r, const char *extra, const char *limit,
                        ssDiag *diag)
{
	char text[2048];
	snprintf(text, sizeof text, SCEN, p, q, r, extra, limit);
	char *path = sst_write_temp(text);
	ssScenario *s = ssLoadScenario(path, reg, diag);
	unlink(path);
	free(path);
	return s;
}

static int hasWarning(const ssDiag *d, const char *needle)
{
	for (int i = 0; i < d->count; ++i)
		if (d->items[i].level == SS_DIAG_WARNING && strstr(d->items[i].message, needle)) return 1;
	return 0;
}

/* angle between H = I w and the body x axis (axisymmetric inertia, no products) */
static double momentumAngle(double Ix, double It, double p, double q, double r)
{
	double hx = Ix * p, ht = It * sqrt(q * q + r * r);
	return acos(fabs(hx) / sqrt(hx * hx + ht * ht));
}

static void notSpinning(ssRegistry *reg)
{
	ssDiag d;
	ssDiag_Init(&d);
	ssScenario *s = load(reg, 0.0, 0.01, -0.004, "", "0.001 deg", &d);
	SST_CHECK(s != NULL, "scenario loads");
	SST_CHECK(hasWarning(&d, "never spins"), "validate warns about a coning requirement on a stage that never spins");
	ssDiag_Free(&d);
	if (!s) return;
	sstRun r;
	SST_CHECK(sst_run(s, &r) == 0, "run succeeds");
	int cc = sst_col(&r, "stage.coning[rad]");
	int nanRows = 0;
	for (int i = 0; i < r.rows; ++i) nanRows += isnan(sst_at(&r, i, cc));
	SST_CHECK(nanRows == r.rows && r.rows > 100, "coning is NaN at all %d samples (%d are)", r.rows, nanRows);
	SST_CHECK(isnan(r.out.maxConing[0]), "max coning NaN, got %g", r.out.maxConing[0]);
	SST_CHECK(r.out.coningSamples[0] == 0, "no sample where coning applied, got %ld", r.out.coningSamples[0]);
	SST_CHECK(r.out.requirementApplicable[0] == 0, "coning requirement not applicable");
	SST_CHECK(r.out.requirementPass[0] == 1, "a not-applicable coning requirement does not fail the run");
	SST_CHECK(isnan(r.out.requirementMargin[0]), "no margin for a requirement that does not apply");
	sst_free(&r);
	ssScenario_Destroy(s);
}

static void spinning(ssRegistry *reg)
{
	const double p = 6 * M_PI, q = 0.2, rr = -0.1, Ix = 50, It = 200;
	ssDiag d;
	ssDiag_Init(&d);
	ssScenario *s = load(reg, p, q, rr, "", "1 deg", &d);
	SST_CHECK(s != NULL, "scenario loads");
	SST_CHECK(!hasWarning(&d, "never spins"), "no warning for a spinning stage");
	ssDiag_Free(&d);
	if (!s) return;
	sstRun r;
	SST_CHECK(sst_run(s, &r) == 0, "run succeeds");
	int cc = sst_col(&r, "stage.coning[rad]"), cp = sst_col(&r, "stage.p[rad/s]"), cq = sst_col(&r, "stage.q[rad/s]"),
	    cr = sst_col(&r, "stage.r[rad/s]");
	double maxErr = 0, maxOracle = 0;
	for (int i = 0; i < r.rows; ++i) {
		double want = momentumAngle(Ix, It, sst_at(&r, i, cp), sst_at(&r, i, cq), sst_at(&r, i, cr));
		maxErr = fmax(maxErr, fabs(sst_at(&r, i, cc) - want));
		maxOracle = fmax(maxOracle, want);
	}
	/* the two formulas agree to rounding: acos at cos(0.047) has slope 1/sin = 21, so its
	 * 1e-16 input error becomes ~2e-15 rad; 1e-12 leaves room without hiding a wrong
	 * inertia ratio (which would be off by ~1e-2). The torque-free motion keeps the angle
	 * constant; the max matches the initial angle to the integrator's error at rtol 1e-11
	 * over 2 s (bound 1e-9) */
	SST_NEAR(maxErr, 0, 1e-12, "eq 30 vs the angle of H from the body axis, every sample (rad)");
	double want0 = momentumAngle(Ix, It, p, q, rr);
	SST_NEAR(r.out.maxConing[0], want0, 1e-9, "max coning = initial angle of H (torque free, rad)");
	SST_CHECK(r.out.coningSamples[0] > 0, "coning applied");
	SST_CHECK(r.out.requirementApplicable[0] == 1 && r.out.requirementPass[0] == 0,
	          "a 1 deg limit fails for a %.3g deg coning", want0 * 180 / M_PI);
	SST_NEAR(r.out.requirementMargin[0], M_PI / 180 - r.out.maxConing[0], 1e-15, "margin = limit - value (rad)");
	sst_free(&r);
	ssScenario_Destroy(s);
}

static void threshold(ssRegistry *reg)
{
	const double wT = 0.5; /* rad/s, q only */
	for (int k = 0; k < 2; ++k) {
		double ratio = k == 0 ? 0.05 : 0.2;
		ssDiag d;
		ssDiag_Init(&d);
		ssScenario *s = load(reg, ratio * wT, wT, 0, "coning: {min_spin_ratio: 0.1, min_spin_rate: 0 deg/s}\n", "90 deg",
		                     &d);
		ssDiag_Free(&d);
		SST_CHECK(s != NULL, "scenario loads");
		if (!s) continue;
		/* no run needed: the threshold is a property of the initial rates; the run checks
		 * the first sample (t = 0) */
		sstRun r;
		SST_CHECK(sst_run(s, &r) == 0, "run succeeds");
		double c0 = sst_at(&r, 0, sst_col(&r, "stage.coning[rad]"));
		if (k == 0)
			SST_CHECK(isnan(c0), "|p| = 0.05 wT is below min_spin_ratio 0.1: not applicable, got %g", c0);
		else
			SST_NEAR(c0, atan2(200 * wT, 50 * ratio * wT), 1e-12, "|p| = 0.2 wT: eq 30 at t = 0 (rad)");
		sst_free(&r);
		ssScenario_Destroy(s);
	}
}

int main(void)
{
	ssRegistry *reg = ssCreateRegistry(1);
	notSpinning(reg);
	spinning(reg);
	threshold(reg);
	ssRegistry_Destroy(reg);
	if (sst_failures) fprintf(stderr, "%d failure(s)\n", sst_failures);
	return sst_finish(sst_failures);
}
