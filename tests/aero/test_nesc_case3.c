/*
 * NASA NESC 6-DOF atmospheric check case 3 (NASA/TM-2015-218675): the tumbling brick of
 * case 2 with aerodynamic rate damping (Clp = Cmq = Cnr = -1 per rad), no drag, dropped
 * from rest at 30,000 ft. Everything is read from ../shared/verification/nesc (case3.json:
 * mass properties, reference geometry, damping derivatives, initial rates, Earth rate;
 * case3_reference.csv: the SIM 05 time history; intertool_spread.json: how far the NESC
 * tools are apart), never copied into the project.
 *
 * The brick runs through the aero plugin with the flight condition from its own motion
 * (follow_motion, E = NED at t = 0, up = -z, still air). The NESC tools fly a rotating
 * WGS-84 Earth; stagesep's E is inertial, so two environment terms are set up here:
 *  - the damping acts on the rate relative to the air mass, which turns with the Earth:
 *    air_rotation = omega_e along the north axis, E x at lat = lon = 0 (the shared README
 *    shows SIM 05 uses the air-relative rate; the inertial rate would be off by 6.6e-5 rad/s);
 *  - gravity: WGS-84 normal gravity at the equator (Somigliana, gamma_e = 9.7803253359 m/s^2,
 *    centrifugal included) with its free-air gradient, written as a central field whose
 *    value and vertical gradient match at the start altitude. Over the 4.4 km fall the
 *    field is then right to about 1e-5 relative, which moves the damping moment (rho V)
 *    by as much: far below the tolerance.
 * The rates p, q, r are compared with the reference's inertial rates and the attitude with
 * its I0 Euler angles (the inertial frame equal to NED at t = 0, which is E here).
 *
 * Tolerance: the smallest spread between SIM 05 and another NESC tool in case 3
 * (SIM 05 - SIM 06 of intertool_spread.json, per quantity: 5.0e-5, 3.6e-5, 1.8e-5 rad/s,
 * 6.7e-5, 8.4e-5, 4.6e-5 rad): stagesep must agree with SIM 05 at least as well as the
 * closest other tool does. The shared README reports an independent integration with the
 * same modelling reaching 1.9e-7 rad/s and 3.5e-7 rad; the measured errors are printed.
 */
#include "sstnesc.h"

/* quadratic (3-point Lagrange) interpolation of column c at time t on the 1 ms output grid */
static double at(const sstRun *r, int ct, int c, double t, int angle)
{
	int i = (int)lround(t / 1e-3);
	if (i < 1) i = 1;
	if (i > r->rows - 2) i = r->rows - 2;
	double t0 = sst_at(r, i - 1, ct), t1 = sst_at(r, i, ct), t2 = sst_at(r, i + 1, ct);
	double y0 = sst_at(r, i - 1, c), y1 = sst_at(r, i, c), y2 = sst_at(r, i + 1, c);
	if (angle) { /* unwrap around the middle value */
		y0 = y1 + sst_wrapPi(y0 - y1);
		y2 = y1 + sst_wrapPi(y2 - y1);
	}
	return y0 * (t - t1) * (t - t2) / ((t0 - t1) * (t0 - t2)) + y1 * (t - t0) * (t - t2) / ((t1 - t0) * (t1 - t2)) +
	       y2 * (t - t0) * (t - t1) / ((t2 - t0) * (t2 - t1));
}

int main(void)
{
	char dir[1024], jsonPath[1200], csvPath[1200], spreadPath[1200];
	snprintf(dir, sizeof dir, "%s/verification/nesc", SS_SHARED_DIR);
	snprintf(jsonPath, sizeof jsonPath, "%s/case3.json", dir);
	snprintf(csvPath, sizeof csvPath, "%s/case3_reference.csv", dir);
	snprintf(spreadPath, sizeof spreadPath, "%s/intertool_spread.json", dir);
	if (access(jsonPath, R_OK) != 0 || access(csvPath, R_OK) != 0 || access(spreadPath, R_OK) != 0) {
		/* the data lives beside the project; without it the check cannot run: skipped, not passed */
		fprintf(stderr, "NESC case 3 data not found in %s (configure with -DSTAGESEP_SHARED_DIR=...)\n", dir);
		return 77;
	}
	struct fy_document *doc = fy_document_build_from_file(NULL, jsonPath);
	struct fy_document *spread = fy_document_build_from_file(NULL, spreadPath);
	if (!doc || !spread) {
		fprintf(stderr, "cannot parse the NESC json files\n");
		return 1;
	}
	sstNescBrick brick;
	sst_nescBrick(doc, jsonPath, &brick);
	const double *I = brick.inertia, *w0 = brick.rate;
	double mass = brick.mass, duration = brick.duration;
	char p[256];
	double h0 = sst_nescNumber(doc, jsonPath, "/initial_conditions/position_geodetic/alt_m");
	double S = sst_nescNumber(doc, jsonPath, "/aerodynamics/geometry/Sref_m2"), b = sst_nescNumber(doc, jsonPath, "/aerodynamics/geometry/span_b_m");
	double c = sst_nescNumber(doc, jsonPath, "/aerodynamics/geometry/chord_cbar_m");
	double clp = sst_nescNumber(doc, jsonPath, "/aerodynamics/Clp_per_rad"), cmq = sst_nescNumber(doc, jsonPath, "/aerodynamics/Cmq_per_rad");
	double cnr = sst_nescNumber(doc, jsonPath, "/aerodynamics/Cnr_per_rad"), omegaE = sst_nescNumber(doc, jsonPath, "/environment/omega_e_rad_s");
	const char *qn[6] = {"p_rad_s", "q_rad_s", "r_rad_s", "phi_rad", "theta_rad", "psi_rad"};
	double tol[6];
	for (int k = 0; k < 6; ++k) {
		snprintf(p, sizeof p, "/case3/SIM05-SIM06/%s", qn[k]);
		tol[k] = sst_nescNumber(spread, spreadPath, p);
	}
	fy_document_destroy(doc);
	fy_document_destroy(spread);
	if (sst_failures) return 1;

	/* WGS-84 normal gravity at the equator and its free-air gradient (NIMA TR8350.2 eq 4-3):
	 * g(h) = gamma_e (1 - 2 (1 + f + m) h / a + 3 h^2 / a^2) */
	const double a = 6378137.0, f = 1.0 / 298.257223563, m = 0.00344978650684, gammaE = 9.7803253359;
	double g0 = gammaE * (1.0 - 2.0 * (1.0 + f + m) * h0 / a + 3.0 * h0 * h0 / (a * a));
	double dg = gammaE * (-2.0 * (1.0 + f + m) / a + 6.0 * h0 / (a * a)); /* dg/dh, 1/s^2 */
	/* a central field mu / R^2 with -2 mu / R^3 = dg: R = -2 g0 / dg below the start point */
	double R = -2.0 * g0 / dg, mu = g0 * R * R;

	char text[4096];
	snprintf(text, sizeof text,
	         "name: nesc_case3\n"
	         "time: {end: %.17g s, output_step: 1 ms}\n"
	         "integrator: {plugin: dopri5, rtol: 1e-11, atol: 1e-13}\n"
	         "bodies:\n"
	         "  - name: brick\n"
	         "    mass: %.17g kg\n"
	         "    inertia: {Ix: %.17g kg m^2, Iy: %.17g kg m^2, Iz: %.17g kg m^2, Ixy: %.17g kg m^2, "
	         "Ixz: %.17g kg m^2, Iyz: %.17g kg m^2}\n"
	         "    initial: {position: [0 m, 0 m, 0 m], velocity: [0 m/s, 0 m/s, 0 m/s], rate: [%.17g rad/s, %.17g rad/s, %.17g rad/s]}\n"
	         "forces:\n"
	         "  - plugin: gravity\n"
	         "    name: gravity\n"
	         "    model: central\n"
	         "    mu: %.17g m^3/s^2\n"
	         "    center: [0 m, 0 m, %.17g m]\n"
	         "  - plugin: aero\n"
	         "    name: aero\n"
	         "    body: brick\n"
	         "    ref_area: %.17g m^2\n"
	         "    ref_length: %.17g m\n"
	         "    ref_span: %.17g m\n"
	         "    ref_chord: %.17g m\n"
	         "    clp: %.17g 1/rad\n"
	         "    cmq: %.17g 1/rad\n"
	         "    cnr: %.17g 1/rad\n"
	         "    altitude: %.17g m\n"
	         "    up: [0, 0, -1]\n"
	         "    air_rotation: [%.17g rad/s, 0 rad/s, 0 rad/s]\n",
	         duration, mass, I[0], I[1], I[2], I[3], I[4], I[5], w0[0], w0[1], w0[2], mu, R, S, c, b, c, clp, cmq,
	         cnr, h0, omegaE);
	char *path = sst_write_temp(text);
	ssRegistry *reg = ssCreateRegistry(1);
	ssScenario *s = sst_load(path, reg);
	SST_CHECK(s != NULL, "scenario loads");
	if (!s) return 1;
	sstRun r;
	SST_CHECK(sst_run(s, &r) == 0, "run succeeds");
	if (sst_failures) return 1;

	int ct = sst_col(&r, "time[s]"), cp = sst_col(&r, "brick.p[rad/s]"), cphi = sst_col(&r, "brick.phi[rad]");
	int calt = sst_col(&r, "aero.altitude[m]"), cV = sst_col(&r, "aero.airspeed[m/s]");
	int crho = sst_col(&r, "aero.density[kg/m^3]");
	SST_CHECK(ct >= 0 && cp >= 0 && cphi >= 0 && calt >= 0 && cV >= 0 && crho >= 0, "history columns present");
	if (sst_failures) return 1;

	FILE *fp = fopen(csvPath, "r");
	char line[8192];
	if (!fp || !fgets(line, sizeof line, fp)) return 1; /* header */
	double ref[17];
	double err[6] = {0}, errAlt = 0, errV = 0, errRho = 0;
	int matched = 0;
	while (sst_nescRow(fp, ref, 17) == 0) {
		double t = ref[0];
		if (t > sst_at(&r, r.rows - 1, ct) + 1e-6) break;
		for (int k = 0; k < 3; ++k) err[k] = fmax(err[k], fabs(at(&r, ct, cp + k, t, 0) - ref[1 + k]));
		for (int k = 0; k < 3; ++k)
			err[3 + k] = fmax(err[3 + k], fabs(sst_wrapPi(at(&r, ct, cphi + k, t, 1) - ref[7 + k])));
		errAlt = fmax(errAlt, fabs(at(&r, ct, calt, t, 0) - ref[11]));
		errV = fmax(errV, fabs(at(&r, ct, cV, t, 0) - ref[12]));
		errRho = fmax(errRho, fabs(at(&r, ct, crho, t, 0) / ref[13] - 1.0));
		matched++;
	}
	fclose(fp);
	SST_CHECK(matched == 1501, "all 1501 SIM 05 rows compared (got %d)", matched);
	/* the flight condition the damping sees: the fall (altitude, airspeed) as SIM 05's within
	 * 0.5 m and 0.05 m/s (the gravity model differs from the tools' J2 field by ~1e-5), the
	 * density as the 1976 standard gives it within 1e-5 relative */
	SST_NEAR(errAlt, 0, 0.5, "max |altitude - SIM 05| (m)");
	SST_NEAR(errV, 0, 0.05, "max |airspeed - SIM 05| (m/s)");
	SST_NEAR(errRho, 0, 1e-5, "max |density / SIM 05 - 1|");
	const char *what[6] = {"max |p - SIM 05| (rad/s)", "max |q - SIM 05| (rad/s)", "max |r - SIM 05| (rad/s)",
	                       "max |phi - SIM 05 (I0)| (rad)", "max |theta - SIM 05 (I0)| (rad)",
	                       "max |psi - SIM 05 (I0)| (rad)"};
	for (int k = 0; k < 6; ++k) SST_NEAR(err[k], 0, tol[k], what[k]);
	sst_free(&r);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	unlink(path);
	free(path);
	return sst_finish(sst_failures);
}
