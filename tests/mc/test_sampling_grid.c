/*
 * The outcome does not depend on the output grid (issue 12): a campaign worker samples its
 * envelope grid, `run --sample` the history's output step, and both must give the same
 * runs.csv row. Checked here:
 *  - ssMc_RunOneSampled rows are byte-identical for sample steps of 1 ms, 7 ms and 0.5 s and
 *    for no recorder at all, while the recorder gets the number of rows its grid asks for;
 *  - the maximum tip-off rate of a torque-free asymmetric body (its transverse rate
 *    oscillates) equals the analytic maximum from the two conservation laws, even with a
 *    0.5 s sample step (the maximum is located on the dense output, not on the samples);
 *  - the unwrapped roll angle of a body spinning at 20 rad/s about its symmetry axis (no
 *    torque: phi = p t) equals p t_end, although the integrator's steps turn it by more
 *    than pi (it coasts with large steps).
 * The envelope_step scenario key is parsed (envelope.csv's grid).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mc/mc.h"
#include "plugin/registry.h"
#include "sstmp.h"

#include "sstcheck.h"

/* body a: asymmetric, torque-free, tumbling about its minor axis; body b: symmetric,
 * spinning at 20 rad/s about its axis. */
static const double kI[3] = {100, 200, 300}, kW[3] = {5, 0.3, 0.2}, kSpin = 20, kEnd = 10;

static long rows;
static int countRow(void *ctx, const double *v)
{
	(void)ctx;
	(void)v;
	rows++;
	return 0;
}

/* Analytic maximum of sqrt(q^2 + r^2) for torque-free motion: 2T = sum I w^2 and
 * H^2 = sum I^2 w^2 are conserved; along a polhode around the x axis, w1^2 is extreme where
 * w2 = 0 or w3 = 0, and tip-off^2 = |w|^2 - w1^2 with |w|^2 from the same two laws. */
static double analyticMaxTipoff(void)
{
	double T2 = 0, H2 = 0;
	for (int k = 0; k < 3; ++k) {
		T2 += kI[k] * kW[k] * kW[k];
		H2 += kI[k] * kI[k] * kW[k] * kW[k];
	}
	double best = 0;
	for (int j = 1; j <= 2; ++j) { /* the other transverse component is zero */
		double I1 = kI[0], Ij = kI[j];
		/* I1 x + Ij y = T2, I1^2 x + Ij^2 y = H2 for x = w1^2, y = wj^2 */
		double det = I1 * Ij * Ij - Ij * I1 * I1;
		double x = (T2 * Ij * Ij - Ij * H2) / det, y = (I1 * H2 - I1 * I1 * T2) / det;
		if (x >= 0 && y >= 0) best = fmax(best, sqrt(y));
	}
	return best;
}

int main(void)
{
	char *path = sst_mkstemp("grid_", ".yaml");
	FILE *fp = fopen(path, "w");
	if (!fp) {
		perror(path);
		return 1;
	}
	fprintf(fp,
	        "name: grid\n"
	        "time: {end: %g s, output_step: 1 ms}\n"
	        "integrator: {plugin: dopri5, rtol: 1e-11, atol: 1e-13}\n"
	        "bodies:\n"
	        "  - name: a\n"
	        "    mass: {nominal: 2000 kg, tol: 2 kg}\n"
	        "    inertia: {Ix: %g, Iy: %g, Iz: %g, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	        "    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [%g, %g, %g]}\n"
	        "  - name: b\n"
	        "    mass: 500 kg\n"
	        "    inertia: {Ix: 50, Iy: 200, Iz: 200, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	        "    initial: {position: [3, 0, 0], velocity: [1, 0, 0], euler: [0, 0, 0], rate: [%g, 0, 0]}\n"
	        "monte_carlo: {runs: 3, seed: 5, envelope_step: 0.25 s}\n",
	        kEnd, kI[0], kI[1], kI[2], kW[0], kW[1], kW[2], kSpin);
	if (fclose(fp) != 0) {
		perror(path);
		return 1;
	}
	ssDiag diag;
	ssDiag_Init(&diag);
	ssRegistry *reg = ssCreateRegistry(1);
	ssScenario *s = ssLoadScenario(path, reg, &diag);
	if (!s) {
		ssDiag_Print(&diag, stderr);
		return 1;
	}
	CHECK(s->mcEnvelopeStep == 0.25, "envelope_step parsed as %g s", s->mcEnvelopeStep);
	CHECK(ssMc_EnvelopeStep(s) == 0.25, "envelope grid %g s", ssMc_EnvelopeStep(s));

	const double steps[] = {1e-3, 7e-3, 0.5, -1};
	char *first = NULL;
	for (size_t k = 0; k < sizeof steps / sizeof *steps; ++k) {
		ssRecorder rec = {.context = NULL, .row = countRow, .skipChannels = 1};
		rows = 0;
		ssRunOutcome out;
		char *row = NULL;
		int rc = ssMc_RunOneSampled(s, 5, 1, 3, SS_SAMPLING_MC, steps[k] > 0 ? &rec : NULL, steps[k], &out, &row,
		                            &diag);
		CHECK(rc == 0 && row && out.status == SS_RUN_OK, "run with sample step %g failed: %s", steps[k], out.message);
		if (rc != 0 || !row) continue;
		if (steps[k] > 0) {
			/* rows at 0, dt, ..., and the final time when it is not on the grid */
			long want = (long)floor(kEnd / steps[k] * (1 + 1e-12)) + 1;
			if (fabs(want - 1 - kEnd / steps[k]) > 1e-9) want++;
			CHECK(rows == want, "sample step %g s: %ld rows, want %ld", steps[k], rows, want);
		}
		if (!first) {
			first = row;
			/* tip-off and unwrapped roll from the outcome (body a first, b second) */
			double want = analyticMaxTipoff();
			/* dopri5 at rtol 1e-11 keeps the conserved quantities to ~1e-10 relative over
			 * these 4000 steps; the peak's time is found to 1e-9 of a step, where the value
			 * is flat: 2e-9 relative. Taking the maximum over the step ends only (no search)
			 * misses the peaks by 2e-8 here, and a 1 ms grid by about as much. */
			CHECK(fabs(out.maxTipoff[0] - want) <= 2e-9 * want, "max tip-off %.12g rad/s, analytic %.12g (rel %.2e)",
			      out.maxTipoff[0], want, fabs(out.maxTipoff[0] - want) / want);
			printf("max tip-off %.12g rad/s, analytic %.12g (rel %.2e)\n", out.maxTipoff[0], want,
			       fabs(out.maxTipoff[0] - want) / want);
			/* phi = p t exactly for a pure spin; 1e-8 relative: the integrator's error */
			double phi = kSpin * kEnd;
			CHECK(fabs(out.phiUnwrapped[1] - phi) <= 1e-8 * phi, "unwrapped roll %.12g rad, want %.12g",
			      out.phiUnwrapped[1], phi);
			printf("unwrapped roll %.12g rad, want %.12g; %ld integrator steps\n", out.phiUnwrapped[1], phi,
			       out.stats.steps);
		} else {
			CHECK(strcmp(first, row) == 0, "sample step %g s changes the row:\n%s%s", steps[k], first, row);
			free(row);
		}
	}
	free(first);
	ssScenario_Destroy(s);

	/* a lone spin with a loose tolerance: the integrator coasts with steps that turn the body
	 * by more than pi, so the unwrapping needs its intermediate points */
	fp = fopen(path, "w");
	if (!fp) {
		perror(path);
		return 1;
	}
	fprintf(fp,
	        "name: spin\n"
	        "time: {end: %g s, output_step: 1 s}\n"
	        "integrator: {plugin: dopri5, rtol: 1e-2, atol: 1e-2}\n"
	        "bodies:\n"
	        "  - name: a\n"
	        "    mass: {nominal: 2000 kg, tol: 2 kg}\n"
	        "    inertia: {Ix: 50, Iy: 200, Iz: 200, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	        "    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [%g, 0, 0]}\n",
	        kEnd, kSpin);
	if (fclose(fp) != 0) {
		perror(path);
		return 1;
	}
	s = ssLoadScenario(path, reg, &diag);
	if (!s) {
		ssDiag_Print(&diag, stderr);
		return 1;
	}
	ssRunOutcome out;
	char *row = NULL;
	CHECK(ssMc_RunOneSampled(s, 5, 0, 1, SS_SAMPLING_MC, NULL, 0, &out, &row, &diag) == 0 && out.status == SS_RUN_OK,
	      "spin run failed");
	double phi = kSpin * kEnd, turn = kSpin * kEnd / (double)(out.stats.steps > 0 ? out.stats.steps : 1);
	printf("lone spin: %ld steps (%.2f rad a step), unwrapped roll %.9g rad, want %.9g\n", out.stats.steps, turn,
	       out.phiUnwrapped[0], phi);
	CHECK(turn > 3.1416, "the steps turn the body by %.2f rad only: the test does not test the intermediate points",
	      turn);
	/* the loose tolerance costs the integration about 1 rad of phase over the run, so the
	 * check is the unwrapping itself: the unwrapped roll is the final wrapped roll plus whole
	 * turns (to round-off, 1e-9 rad), and the nearest such value to p t (a lost or extra
	 * turn is off by 2 pi) */
	double k = (out.phiUnwrapped[0] - out.final[0].euler[0]) / (2 * 3.14159265358979323846);
	CHECK(fabs(k - round(k)) < 1e-9, "unwrapped roll %.12g is not the final roll %.12g plus whole turns",
	      out.phiUnwrapped[0], out.final[0].euler[0]);
	CHECK(fabs(out.phiUnwrapped[0] - phi) < 3.14159265358979323846, "unwrapped roll %.9g rad, want %.9g +- pi",
	      out.phiUnwrapped[0], phi);
	free(row);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssDiag_Free(&diag);
	remove(path);
	free(path);
	printf("%s\n", failures ? "FAILED" : "ok");
	return sst_finish(failures);
}
