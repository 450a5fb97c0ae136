/*
 * Whole hot separation through the core (ssLoadScenario + ssSimulate, dopri5), run twice: with
 * the plume's default `model: momentum` and with `model: paper_eq15`. Momentum of the stages
 * plus the gas that left the nozzle: the stages' P = m_lower v_lower + m_upper v_upper (E)
 * and the exhaust's momentum Pg, whose rate is
 *   dPg/dt = -m_u'(t) v_upper - T(t) x_upper + F1x(X) x_lower
 * (the gas leaves the stage with its velocity and the jet's momentum -T x_upper relative to
 * it, and gives up F1x at the dome: the plume's momentum through the dome's disc plus the
 * reversal of its mass there), together change only by gravity and the cavity pressure forces
 * (the paper's cavity model carries no momentum of its own, so its forces are external here):
 *   d(P + Pg)/dt = F2x x_upper + PM S1y y_lower + (m_l + m_u) g
 * All computed here independently of the plugins from the recorded states: the engine thrust
 * T(t) = L(t) (rho_e u_e^2 + p_e) Sa from the isentropic exit state, L(t) the linear ramp,
 * F1x at the gap X computed from the two bodies' positions and attitudes, written from the
 * plume's geometry (cos theta1 = X / sqrt(X^2 + r1^2) the dome's half-angle seen from the
 * nozzle): T [1 - cos^(A+2) theta1] + mdot u*(TM) [1 - cos^(A+1) theta1], u*(TM) =
 * sqrt(2 k R TM/(k+1)) from the recorded cavity temperature (model momentum), or eq 15 (model
 * paper_eq15); F2x = PM (S2 - Sa) with PM the recorded cavity state. The latch constraint
 * forces, internal, must cancel; the upper stage's mass is also checked against the
 * burnt-mass formula.
 *
 * The integral of the forces is taken with Simpson's rule over the output samples (0.1 ms;
 * every kink of the forcing, the ramp end at 0.3 s and the latch release at 0.35 s, lies on
 * an even sample, so each Simpson panel is smooth). Its error is ~ (dt/tau)^4 / 180 with
 * tau >= 2 ms the fastest time scale (cavity venting after release): ~ 1e-9 of the impulse.
 * dopri5 runs at rtol 1e-10 (states and dense output to ~1e-9 relative). Tolerance:
 * |P(t) + Pg(t) - P(0) - integral| <= 1e-6 of the total impulse integral |F| dt, far above
 * both error sources and far below any missing force (gravity alone is 5e-4 of it; the
 * difference between the two impingement models is ~0.1 of it).
 */
#include "hotsep_common.h"

#include "plugin/registry.h"
#include "scenario/scenario.h"
#include "sim/sim.h"
#include "sstest.h"
#include "util/diag.h"

/* the in-memory history recorder of tests/common/sstest.h */
typedef sstRun History;

static int col(const History *h, const char *name)
{
	size_t l = strlen(name);
	for (int i = 0; i < h->cols; ++i)
		if (strncmp(h->names[i], name, l) == 0 && h->names[i][l] == '[')
			return i;
	fprintf(stderr, "history has no column %s\n", name);
	exit(1);
}

static double at(const History *h, int row, int c)
{
	return h->data[(size_t)row * (size_t)h->cols + (size_t)c];
}

static void euler_dcm(double phi, double th, double psi, double R[3][3])
{
	double cf = cos(phi), sf = sin(phi), ct = cos(th), st = sin(th), cp = cos(psi), sp = sin(psi);
	R[0][0] = ct * cp, R[0][1] = sf * st * cp - cf * sp, R[0][2] = cf * st * cp + sf * sp;
	R[1][0] = ct * sp, R[1][1] = sf * st * sp + cf * cp, R[1][2] = cf * st * sp - sf * cp;
	R[2][0] = -st, R[2][1] = sf * ct, R[2][2] = cf * ct;
}

/* scenario values (also written into the file below) */
static const double K = 1.2, MA = 3.2, PK = 1.5e7, SA = 0.14, TK = 3400.0, RG = 330.0;
static const double RAMP = 0.3, XN = -2.5, XD = 0.3, R1 = 0.5, S2 = 0.785, S1Y = 0.002;
static const double G[3] = {-9.80665, 0.4, -0.2};
static const double M_LO = 2000.0, M_UP = 500.0;

static const char *scenarioText =
	"name: hotsep_momentum\n"
	"time: {end: 0.6 s, output_step: 0.1 ms}\n"
	"integrator: {plugin: dopri5, rtol: 1e-10, atol: 1e-10}\n"
	"bodies:\n"
	"  - name: lower\n"
	"    mass: 2000\n"
	"    inertia: {Ix: 2500, Iy: 25000, Iz: 25000, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	"    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
	"  - name: upper\n"
	"    mass: 500\n"
	"    inertia: {Ix: 50, Iy: 200, Iz: 200, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	"    initial: {position: [3, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
	"relative: [lower, upper]\n"
	"mechanisms:\n"
	"  - {plugin: latch, name: latch, body_a: lower, body_b: upper, t_release: 0.35}\n"
	"forces:\n"
	"  - plugin: engine\n"
	"    name: main_engine\n"
	"    body: upper\n"
	"    k: 1.2\n"
	"    exit_mach: 3.2\n"
	"    chamber_pressure: 1.5e7\n"
	"    exit_area: 0.14\n"
	"    chamber_temperature: 3400\n"
	"    gas_constant: 330\n"
	"    ramp_time: 0.3\n"
	"    position: [-2.5, 0.01, 0]\n"
	"  - plugin: plume\n"
	"    name: plume\n"
	"    engine: main_engine\n"
	"    lower: lower\n"
	"    upper: upper\n"
	"    nozzle_station: -2.5\n"
	"    dome_station: 0.3\n"
	"    mated_distance: 0.2\n"
	"    dome_radius: 0.5\n"
	"    initial_volume: 0.3\n"
	"    cavity_area: 0.785\n"
	"    upper_aft_area: 0.785\n"
	"    gap_d1: 0.98\n"
	"    gap_d2: 1.02\n"
	"    discharge_coefficient: 0.9\n"
	"    vent_gap: 0.12\n"
	"    heat_transfer_coefficient: 100\n"
	"    heat_area: 3\n"
	"    lateral_area_y: 0.002\n"
	"  - {plugin: gravity, g: [-9.80665, 0.4, -0.2]}\n";

/* the momentum model for one nozzle at full level, from the dome's half-angle seen from the
 * nozzle exit (written independently of the plugin, which works with f = cos^2 theta1) */
static double f1x_momentum(double X, double thrust, double mdot, double tm)
{
	double A = K * (K - 1.0) * MA * MA;
	double c = X > 0.0 ? X / sqrt(X * X + R1 * R1) : 0.0;
	double ustar = sqrt(2.0 * K * RG * tm / (K + 1.0));
	return thrust * (1.0 - pow(c, A + 2.0)) + mdot * ustar * (1.0 - pow(c, A + 1.0));
}

/* eq 15 for one nozzle at full level, written out here independently of the plugin */
static double f1x_eq15(double X, double pe)
{
	double A = K * (K - 1.0) * MA * MA, a = 0.5 * A + 1.0, b = 0.5 * A - 1.0;
	double f = 1.0 / (1.0 + (R1 / X) * (R1 / X));
	return K * MA * MA * pe * SA *
	       ((1.0 + 1.0 / (K * MA * MA)) * (1.0 - pow(f, a)) +
	        A / (A - 2.0) * sqrt(2.0 / (K + 1.0)) *
	            sqrt((K - 1.0) / 2.0 + 2.0 / (MA * MA) + 2.0 / ((K - 1.0) * pow(MA, 4))) * (1.0 - pow(f, b)));
}

/* runs the scenario with the given plume model; returns 0 (pass), 1 (fail) or 77 (skip) */
static int run_case(int paperModel)
{
	const char *fileName = paperModel ? "hotsep_momentum_eq15.yaml" : "hotsep_momentum.yaml";
	FILE *f = fopen(fileName, "w");
	if (!f)
		return 1;
	/* the plume's model line goes right after its engine line */
	const char *mark = "    engine: main_engine\n";
	const char *cut = strstr(scenarioText, mark) + strlen(mark);
	fwrite(scenarioText, 1, (size_t)(cut - scenarioText), f);
	fputs(paperModel ? "    model: paper_eq15\n" : "", f);
	fputs(cut, f);
	fclose(f);
	int failuresBefore = ht_failures;
	ssRegistry *reg = ssCreateRegistry(0);
	ssRegistry_AddFolder(reg, SS_PLUGIN_DIR);
	ssDiag diag;
	ssDiag_Init(&diag);
	if (!ssRegistry_Find(reg, "dopri5", &diag) || !ssRegistry_Find(reg, "latch", &diag) ||
	    !ssRegistry_Find(reg, "gravity", &diag)) {
		fprintf(stderr, "dopri5, latch or gravity not built: skipping\n");
		return 77;
	}
	ssScenario *s = ssLoadScenario(fileName, reg, &diag);
	if (!s) {
		ssDiag_Print(&diag, stderr);
		return 1;
	}
	History h = {0};
	ssRunOptions opt = ssDefaultRunOptions();
	opt.quiet = 1;
	ssRecorder rec = {&h, sst_header, sst_row, 0, 0, 0};
	ssRunOutcome out;
	int rc = ssSimulate(s, &opt, &rec, &out, &diag);
	if (rc != 0 || out.status != SS_RUN_OK) {
		ssDiag_Print(&diag, stderr);
		fprintf(stderr, "run failed: %s\n", out.message);
		return 1;
	}
	/* independent exit state and engine law */
	double te = TK / (1.0 + 0.5 * (K - 1.0) * MA * MA);
	double pe = PK * pow(te / TK, K / (K - 1.0));
	double rhoe = pe / (RG * te), ue = MA * sqrt(K * RG * te);
	double thrustFull = rhoe * ue * ue * SA + pe * SA, mdotFull = rhoe * ue * SA;

	static const char *q[9] = {"x", "y", "z", "phi", "theta", "psi", "u", "v", "w"};
	int cl[9], cu[9];
	for (int k = 0; k < 9; ++k) {
		char nm[64];
		snprintf(nm, sizeof nm, "lower.%s", q[k]);
		cl[k] = col(&h, nm);
		snprintf(nm, sizeof nm, "upper.%s", q[k]);
		cu[k] = col(&h, nm);
	}
	int cPM = col(&h, "plume.PM"), cTM = col(&h, "plume.TM"), cMu = col(&h, "upper.mass"), cMl = col(&h, "lower.mass"), cT = col(&h, "time");
	int n = h.rows;
	double *F = calloc((size_t)n * 3, sizeof *F), *P = calloc((size_t)n * 3, sizeof *P);
	double *Fabs = calloc((size_t)n, sizeof *Fabs);
	double maxMassErr = 0.0, maxLat = 0.0;
	for (int i = 0; i < n; ++i) {
		double t = at(&h, i, cT);
		double L = t <= 0.0 ? 0.0 : fmin(t / RAMP, 1.0);
		double burnt = mdotFull * (t < RAMP ? 0.5 * t * t / RAMP : 0.5 * RAMP + (t - RAMP));
		double mu = M_UP - burnt, mdu = -mdotFull * L;
		maxMassErr = fmax(maxMassErr, fabs(at(&h, i, cMu) - mu) / M_UP);
		HT_CHECK(at(&h, i, cMl) == M_LO, "lower mass changed");
		double Rl[3][3], Ru[3][3], vl[3], vu[3], pl[3], pu[3];
		euler_dcm(at(&h, i, cl[3]), at(&h, i, cl[4]), at(&h, i, cl[5]), Rl);
		euler_dcm(at(&h, i, cu[3]), at(&h, i, cu[4]), at(&h, i, cu[5]), Ru);
		for (int k = 0; k < 3; ++k) {
			pl[k] = at(&h, i, cl[k]);
			pu[k] = at(&h, i, cu[k]);
			vl[k] = Rl[k][0] * at(&h, i, cl[6]) + Rl[k][1] * at(&h, i, cl[7]) + Rl[k][2] * at(&h, i, cl[8]);
			vu[k] = Ru[k][0] * at(&h, i, cu[6]) + Ru[k][1] * at(&h, i, cu[7]) + Ru[k][2] * at(&h, i, cu[8]);
		}
		double X = 0.0;
		for (int k = 0; k < 3; ++k)
			X += (pu[k] + Ru[k][0] * XN - pl[k] - Rl[k][0] * XD) * Rl[k][0];
		double pm = at(&h, i, cPM);
		double T = L * thrustFull, F2 = pm * (S2 - SA), F1 = L * (paperModel ? f1x_eq15(X, pe) : f1x_momentum(X, thrustFull, mdotFull, at(&h, i, cTM))), Fy = pm * S1Y;
		for (int k = 0; k < 3; ++k) {
			double fk = (T + F2) * Ru[k][0] - F1 * Rl[k][0] + Fy * Rl[k][1] + (M_LO + mu) * G[k] + mdu * vu[k];
			F[3 * i + k] = fk;
			P[3 * i + k] = M_LO * vl[k] + mu * vu[k];
		}
		Fabs[i] = fabs(T) + fabs(F2) + fabs(F1) + fabs(Fy) + (M_LO + mu) * sqrt(G[0] * G[0] + G[1] * G[1] + G[2] * G[2]) +
		          fabs(mdu) * sqrt(vu[0] * vu[0] + vu[1] * vu[1] + vu[2] * vu[2]);
		maxLat = fmax(maxLat, fabs(at(&h, i, cu[4])) + fabs(at(&h, i, cu[5])));
	}
	/* the burnt-mass formula: rounding only (the core adds the plugin's exact integral) */
	HT_CHECK(maxMassErr < 1e-12, "upper mass differs from 500 - mdot int(L) by %.3g (relative)", maxMassErr);
	/* Simpson over pairs of samples, from row 0 to every even row */
	double I[3] = {0, 0, 0}, Iabs = 0.0, worst = 0.0, tWorst = 0.0;
	double dt = at(&h, 1, cT) - at(&h, 0, cT);
	for (int i = 2; i < n; i += 2) {
		double dts = at(&h, i, cT) - at(&h, i - 2, cT);
		HT_CHECK(fabs(dts - 2.0 * dt) < 1e-9 * dt, "uneven output step at row %d", i);
		for (int k = 0; k < 3; ++k)
			I[k] += dts / 6.0 * (F[3 * (i - 2) + k] + 4.0 * F[3 * (i - 1) + k] + F[3 * i + k]);
		Iabs += dts / 6.0 * (Fabs[i - 2] + 4.0 * Fabs[i - 1] + Fabs[i]);
		for (int k = 0; k < 3; ++k) {
			double r = fabs(P[3 * i + k] - P[k] - I[k]);
			if (r > worst) {
				worst = r;
				tWorst = at(&h, i, cT);
			}
		}
	}
	HT_CHECK(worst <= 1e-6 * Iabs, "momentum residual %.6g N s at t = %g s exceeds 1e-6 of the impulse %.6g N s",
	         worst, tWorst, Iabs);
	/* the attitude does move (the check covers rotated force directions) */
	HT_CHECK(maxLat > 1e-6, "no attitude motion (%g rad): the scenario does not exercise rotations", maxLat);
	printf("hotsep_momentum, model %s: %d rows, impulse %.6g N s, worst momentum residual %.3g N s (%.2g relative) at t = "
	       "%g s, max |theta|+|psi| upper %.3g rad, mass error %.2g\n",
	       paperModel ? "paper_eq15" : "momentum", n, Iabs, worst, worst / Iabs, tWorst, maxLat, maxMassErr);
	free(F);
	free(P);
	free(Fabs);
	sst_free(&h);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssDiag_Free(&diag);
	return ht_failures > failuresBefore ? 1 : 0;
}

int main(void)
{
	int a = run_case(0);
	if (a == 77)
		return 77;
	int b = run_case(1);
	if (ht_failures)
		fprintf(stderr, "%d failure(s)\n", ht_failures);
	return (a || b) ? 1 : 0;
}
