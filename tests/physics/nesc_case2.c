/*
 * NASA NESC 6-DOF check case 2 (NASA/TM-2015-218675): the torque-free tumbling brick.
 * Mass properties and initial rates are read from ../shared/verification/nesc/case2.json,
 * the reference time history (SIM 04, 0..30 s every 0.1 s) from case2_reference.csv. The
 * case is torque-free (README there), so the rotation does not depend on the translation;
 * the I0 Euler angles (phi_i, theta_i, psi_i) are those of an inertial frame that coincides
 * with NED at t = 0, which is stagesep's frame E here.
 *
 * Tolerances: the shared README shows an independent DOP853 integration (rtol 1e-12)
 * agreeing with SIM 04 to 5.8e-12 rad/s and 9.7e-11 rad, and says a variable-step
 * high-order integrator should reach <= 1e-9 rad/s. We require 1e-9 rad/s on p, q, r and
 * 1e-9 rad on the angles: ten times the verified agreement, three orders below the spread
 * between the NESC tools (SIM 04 - SIM 05: 1e-6).
 */
#include "sstnesc.h"

int main(void)
{
	char jsonPath[1024], csvPath[1024];
	snprintf(jsonPath, sizeof jsonPath, "%s/verification/nesc/case2.json", SS_SHARED_DIR);
	snprintf(csvPath, sizeof csvPath, "%s/verification/nesc/case2_reference.csv", SS_SHARED_DIR);
	if (access(jsonPath, R_OK) != 0 || access(csvPath, R_OK) != 0) {
		/* The data lives beside the project, never inside it; without it this check cannot
		 * run. Exit 77 makes ctest report SKIPPED (never a silent pass). */
		fprintf(stderr, "NESC data not found at %s (configure with -DSTAGESEP_SHARED_DIR=...)\n", jsonPath);
		return 77;
	}
	struct fy_document *doc = fy_document_build_from_file(NULL, jsonPath);
	if (!doc) {
		fprintf(stderr, "cannot parse %s\n", jsonPath);
		return 1;
	}
	sstNescBrick brick;
	sst_nescBrick(doc, jsonPath, &brick);
	fy_document_destroy(doc);
	if (sst_failures) return 1;
	const double *I = brick.inertia, *w0 = brick.rate;

	char text[2048];
	snprintf(text, sizeof text,
	         "name: nesc_case2\n"
	         "time: {end: %.17g, output_step: 0.1 s}\n"
	         "integrator: {plugin: dopri5, rtol: 1e-12, atol: 1e-14}\n"
	         "bodies:\n"
	         "  - name: brick\n"
	         "    mass: %.17g\n"
	         "    inertia: {Ix: %.17g, Iy: %.17g, Iz: %.17g, Ixy: %.17g, Ixz: %.17g, Iyz: %.17g}\n"
	         "    initial: {rate: [%.17g, %.17g, %.17g]}\n",
	         brick.duration, brick.mass, I[0], I[1], I[2], I[3], I[4], I[5], w0[0], w0[1], w0[2]);
	char *path = sst_write_temp(text);
	ssRegistry *reg = ssCreateRegistry(1);
	ssScenario *s = sst_load(path, reg);
	SST_CHECK(s != NULL, "scenario loads");
	if (!s) return 1;
	sstRun r;
	SST_CHECK(sst_run(s, &r) == 0, "run succeeds");

	FILE *fp = fopen(csvPath, "r");
	char line[4096];
	if (!fp || !fgets(line, sizeof line, fp)) return 1; /* header */
	int ct = sst_col(&r, "time[s]"), cp = sst_col(&r, "brick.p[rad/s]"), cphi = sst_col(&r, "brick.phi[rad]");
	double maxRate = 0, maxAngle = 0;
	int matched = 0;
	double ref[11];
	while (sst_nescRow(fp, ref, 11) == 0) {
		/* output every 0.1 s: row i is at t = 0.1 i */
		int row = (int)lround(ref[0] / 0.1);
		if (row >= r.rows || fabs(sst_at(&r, row, ct) - ref[0]) > 1e-9) {
			fprintf(stderr, "no sample at t = %g\n", ref[0]);
			sst_failures++;
			continue;
		}
		for (int k = 0; k < 3; ++k) maxRate = fmax(maxRate, fabs(sst_at(&r, row, cp + k) - ref[1 + k]));
		for (int k = 0; k < 3; ++k) maxAngle = fmax(maxAngle, fabs(sst_wrapPi(sst_at(&r, row, cphi + k) - ref[7 + k])));
		matched++;
	}
	fclose(fp);
	SST_CHECK(matched == 301, "all 301 reference rows compared (got %d)", matched);
	SST_NEAR(maxRate, 0, 1e-9, "max |p,q,r - SIM 04| over 30 s (rad/s)");
	SST_NEAR(maxAngle, 0, 1e-9, "max |phi,theta,psi - SIM 04 (I0)| over 30 s (rad)");
	sst_free(&r);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	unlink(path);
	free(path);
	return sst_finish(sst_failures);
}
