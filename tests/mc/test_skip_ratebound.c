/*
 * Certified skipping's step rate bound (docs/contact.md "Skipping queries", sim.c
 * stepRateBound) holds on real runs: at every integrator step of nominal and dispersed
 * paper_cold (the upper stage rolls at up to 25 rad/s), paper_spring, fairing (two box halves
 * turning away on hinges) and a free tumbling pair written here (a body spinning at 25 rad/s
 * with an off-axis cylinder and a box, the other tumbling at 7 rad/s with a tilted cone and a
 * sphere; once with dopri5, once with rk4, whose dense output is cubic), the dense output is
 * sampled at 65 points of the step (both ends included) and the rate the bound must cover is
 * computed there independently: for each part pair of the two bodies, the speed of one
 * part's centre relative to the other's plus each part's surface speed about its centre
 * (|w x a| r for a solid of revolution, |w| r for a box or hull, 0 for a sphere), every
 * velocity by a 5-point central difference of the poses the dense output gives (centre
 * positions p + C(q / |q|) c, and w from C^T C'), with this file's own quaternion and Euler
 * formulas. That rate must never exceed the step's bound. The test also requires that no
 * step went without a bound (HUGE_VAL: its dense output failed the degree check) and prints
 * how tight the bound is (the largest sampled rate over the bound, per step).
 *
 * Tolerance: 1e-9 m/s + 1e-9 of the bound. The 5-point difference is exact for the positions
 * (polynomials of degree <= 4) and errs by ~delta^4 |x^(5)| / 30 for the rotation (delta = h /
 * 64: below 1e-12 m/s at 25 rad/s); its round-off is ~3 epsilon |x| / delta, below 1e-10 m/s
 * for these lengths (metres) and steps (>= 1e-5 s).
 *
 *   mc_skip_ratebound [RUNS]   (default 16 dispersed runs of each example besides the nominal)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mc/mc.h"
#include "plugin/registry.h"
#include "sim/sim.h"

#include "sstmp.h" /* before sstcheck.h: its sst_finish(failures) would shadow the global */
#include "sstcheck.h"

#define THETAS 65
#define MAX_PARTS 8

typedef struct OraclePart {
	int revolution, sphere;
	double centre[3], axis[3], radius;
} OraclePart;

typedef struct Check {
	const ssScenario *s;
	int bodyCount;
	int partCount[SS_MAX_BODIES];
	OraclePart parts[SS_MAX_BODIES][MAX_PARTS];
	double *y;
	long steps, unbounded, violations;
	double worstExcess, tightest, meanRatio;
	long ratioCount;
} Check;

/* B to E matrix of the normalised quaternion (w, x, y, z) */
static void quatMatrix(const double *q0, double m[3][3])
{
	double n = sqrt(q0[0] * q0[0] + q0[1] * q0[1] + q0[2] * q0[2] + q0[3] * q0[3]);
	double w = q0[0] / n, x = q0[1] / n, y = q0[2] / n, z = q0[3] / n;
	m[0][0] = w * w + x * x - y * y - z * z;
	m[1][1] = w * w - x * x + y * y - z * z;
	m[2][2] = w * w - x * x - y * y + z * z;
	m[0][1] = 2 * (x * y - w * z);
	m[1][0] = 2 * (x * y + w * z);
	m[0][2] = 2 * (x * z + w * y);
	m[2][0] = 2 * (x * z - w * y);
	m[1][2] = 2 * (y * z - w * x);
	m[2][1] = 2 * (y * z + w * x);
}

static double norm(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/* the part's x axis in B, from its 3-2-1 Euler angles: the first column of Rz(psi) Ry(theta) Rx(phi) */
static void partAxis(const double e[3], double a[3])
{
	a[0] = cos(e[2]) * cos(e[1]);
	a[1] = sin(e[2]) * cos(e[1]);
	a[2] = -sin(e[1]);
}

static int setupParts(Check *c, const ssScenario *s)
{
	c->s = s;
	c->bodyCount = s->bodyCount;
	for (int b = 0; b < s->bodyCount; ++b) {
		c->partCount[b] = s->bodies[b].partCount;
		if (c->partCount[b] > MAX_PARTS) return -1;
		for (int i = 0; i < s->bodies[b].partCount; ++i) {
			const ssGeomPart *gp = &s->bodies[b].parts[i];
			OraclePart *op = &c->parts[b][i];
			const double *d = gp->dims;
			memset(op, 0, sizeof *op);
			memcpy(op->centre, gp->position, sizeof op->centre);
			partAxis(gp->euler, op->axis);
			op->revolution = 1;
			switch (gp->kind) { /* the ball about the part origin that holds the part */
			case SS_SHAPE_SPHERE: op->sphere = 1, op->radius = d[0]; break;
			case SS_SHAPE_BOX: op->revolution = 0, op->radius = 0.5 * sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]); break;
			case SS_SHAPE_CAPSULE: op->radius = d[0] + 0.5 * d[1]; break;
			case SS_SHAPE_CYLINDER: op->radius = sqrt(d[0] * d[0] + 0.25 * d[1] * d[1]); break;
			case SS_SHAPE_FRUSTUM: op->radius = sqrt(fmax(d[0] * d[0], d[1] * d[1]) + 0.25 * d[2] * d[2]); break;
			case SS_SHAPE_TUBE: op->radius = sqrt(d[1] * d[1] + 0.25 * d[2] * d[2]); break;
			default: return -1;
			}
		}
	}
	return 0;
}

/* At tq: each part's centre velocity (E) and its surface speed about the centre */
static void partMotion(Check *c, const ssIntegratorVTable *iv, void *integ, double tq, double delta,
                       double vc[SS_MAX_BODIES][MAX_PARTS][3], double spin[SS_MAX_BODIES][MAX_PARTS])
{
	static const double weight[5] = {1.0 / 12, -8.0 / 12, 0, 8.0 / 12, -1.0 / 12}; /* f' at the middle, x delta */
	double pos[5][SS_MAX_BODIES][3], m[5][SS_MAX_BODIES][3][3];
	for (int k = 0; k < 5; ++k) {
		iv->interpolate(integ, tq + (k - 2) * delta, c->y);
		for (int b = 0; b < c->bodyCount; ++b) {
			memcpy(pos[k][b], c->y + 13 * b, sizeof pos[k][b]);
			quatMatrix(c->y + 13 * b + 3, m[k][b]);
		}
	}
	for (int b = 0; b < c->bodyCount; ++b) {
		double dm[3][3] = {{0}};
		for (int k = 0; k < 5; ++k)
			for (int i = 0; i < 3; ++i)
				for (int j = 0; j < 3; ++j) dm[i][j] += weight[k] * m[k][b][i][j] / delta;
		double om[3][3]; /* C^T C' = [w x], w in B */
		for (int i = 0; i < 3; ++i)
			for (int j = 0; j < 3; ++j) {
				om[i][j] = 0;
				for (int l = 0; l < 3; ++l) om[i][j] += m[2][b][l][i] * dm[l][j];
			}
		const double w[3] = {0.5 * (om[2][1] - om[1][2]), 0.5 * (om[0][2] - om[2][0]), 0.5 * (om[1][0] - om[0][1])};
		for (int p = 0; p < c->partCount[b]; ++p) {
			const OraclePart *op = &c->parts[b][p];
			for (int i = 0; i < 3; ++i) {
				double v = 0;
				for (int k = 0; k < 5; ++k) {
					double x = pos[k][b][i];
					for (int j = 0; j < 3; ++j) x += m[k][b][i][j] * op->centre[j];
					v += weight[k] * x;
				}
				vc[b][p][i] = v / delta;
			}
			if (op->sphere) {
				spin[b][p] = 0;
			} else if (op->revolution) {
				const double *a = op->axis;
				const double wxa[3] = {w[1] * a[2] - w[2] * a[1], w[2] * a[0] - w[0] * a[2], w[0] * a[1] - w[1] * a[0]};
				spin[b][p] = norm(wxa) * op->radius;
			} else {
				spin[b][p] = norm(w) * op->radius;
			}
		}
	}
}

static void observe(void *context, double tOld, double t, double bound, const ssIntegratorVTable *iv, void *integ)
{
	Check *c = context;
	c->steps++;
	if (bound == HUGE_VAL) {
		c->unbounded++;
		return;
	}
	const double h = t - tOld;
	if (!(h > 0)) return;
	double worst = 0;
	for (int j = 0; j < THETAS; ++j) {
		double vc[SS_MAX_BODIES][MAX_PARTS][3], spin[SS_MAX_BODIES][MAX_PARTS];
		partMotion(c, iv, integ, tOld + h * j / (THETAS - 1), h / 64, vc, spin);
		for (int a = 0; a < c->bodyCount; ++a)
			for (int b = a + 1; b < c->bodyCount; ++b)
				for (int i = 0; i < c->partCount[a]; ++i)
					for (int k = 0; k < c->partCount[b]; ++k) {
						const double dv[3] = {vc[b][k][0] - vc[a][i][0], vc[b][k][1] - vc[a][i][1],
						                      vc[b][k][2] - vc[a][i][2]};
						worst = fmax(worst, norm(dv) + spin[a][i] + spin[b][k]);
					}
	}
	const double excess = worst - bound;
	if (excess > 1e-9 + 1e-9 * bound) {
		if (c->violations++ < 5)
			fprintf(stderr, "step [%.9g, %.9g] s: sampled rate %.12g m/s above the bound %.12g m/s\n", tOld, t, worst,
			        bound);
	}
	c->worstExcess = fmax(c->worstExcess, excess);
	if (bound > 0) {
		c->tightest = fmax(c->tightest, worst / bound);
		c->meanRatio += worst / bound;
		c->ratioCount++;
	}
}

static void checkScenario(const char *file, long runs)
{
	ssDiag diag;
	ssDiag_Init(&diag);
	ssRegistry *reg = ssCreateRegistry(1);
	ssScenario *s = ssLoadScenario(file, reg, &diag);
	if (!s) {
		ssDiag_Print(&diag, stderr);
		ssRegistry_Destroy(reg);
		ssDiag_Free(&diag);
		failures++;
		return;
	}
	Check c;
	memset(&c, 0, sizeof c);
	CHECK(setupParts(&c, s) == 0, "%s: a part kind this oracle does not know", file);
	c.y = calloc(4096, sizeof(double)); /* the dense output: these scenarios have < 100 states */
	c.worstExcess = -HUGE_VAL;
	if (!c.y) exit(1);
	ssSim_SetRateBoundObserver(observe, &c);
	for (long i = 0; i < runs + 1; ++i) {
		ssRunOutcome out;
		char *row = NULL;
		int rc;
		if (i == 0) { /* the nominal run */
			ssRunOptions opt = ssDefaultRunOptions();
			rc = ssSimulate(s, &opt, NULL, &out, &diag);
		} else {
			rc = ssMc_RunOneSampled(s, s->mcSeed, i - 1, runs, s->mcSampling, NULL, 0.0, &out, &row, &diag);
		}
		free(row);
		CHECK(rc == 0 && out.status == SS_RUN_OK, "%s run %ld failed: %s", file, i, out.message);
	}
	ssSim_SetRateBoundObserver(NULL, NULL);
	CHECK_LOG(c.steps > 0 && c.violations == 0 && c.unbounded == 0,
	          "%s: %ld steps, %ld with the sampled rate above the bound (largest sampled rate - bound: %.3g m/s), %ld without a bound; "
	          "sampled maximum / bound: mean %.3f, largest %.6f",
	          file, c.steps, c.violations, c.worstExcess, c.unbounded, c.ratioCount ? c.meanRatio / c.ratioCount : 0.0,
	          c.tightest);
	ssDiag_Print(&diag, stderr);
	free(c.y);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssDiag_Free(&diag);
}

/* the free tumbling pair, with the integrator line given */
static char *tumblingScenario(const char *dir, const char *name, const char *integrator)
{
	char *path = malloc(1024);
	if (!path) exit(1);
	snprintf(path, 1024, "%s/%s.yaml", dir, name);
	FILE *fp = fopen(path, "w");
	if (!fp) exit(1);
	fprintf(fp,
	        "name: %s\n"
	        "time: {end: 0.4 s, output_step: 10 ms}\n"
	        "integrator: %s\n"
	        "bodies:\n"
	        "  - name: spinner\n"
	        "    mass: 1000 kg\n"
	        "    inertia: {Ix: 500 kg m^2, Iy: 2000 kg m^2, Iz: 2500 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	        "    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [25 rad/s, 0.4 rad/s, -0.3 rad/s]}\n"
	        "    geometry:\n"
	        "      - {name: can, shape: cylinder, radius: 0.5 m, length: 2 m, position: [0.3 m, 0.2 m, 0]}\n"
	        "      - {name: lug, shape: box, size: [0.3 m, 0.2 m, 0.1 m], position: [0, 0.8 m, 0]}\n"
	        "  - name: tumbler\n"
	        "    mass: 300 kg\n"
	        "    inertia: {Ix: 80 kg m^2, Iy: 120 kg m^2, Iz: 150 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	        "    initial: {position: [4 m, 0.5 m, 0], velocity: [1.5 m/s, -0.3 m/s, 0.2 m/s], euler: [0.1 rad, 0.2 rad, 0.3 rad],\n"
	        "             rate: [3 rad/s, -4 rad/s, 5 rad/s]}\n"
	        "    geometry:\n"
	        "      - {name: cone, shape: frustum, back_radius: 0.4 m, front_radius: 0.1 m, length: 0.8 m,\n"
	        "         position: [-0.5 m, 0, 0], euler: [0, 0.3 rad, 0.2 rad]}\n"
	        "      - {name: ball, shape: sphere, radius: 0.2 m, position: [0.5 m, 0.3 m, 0]}\n",
	        name, integrator);
	fclose(fp);
	return path;
}

int main(int argc, char **argv)
{
#if defined(__SANITIZE_ADDRESS__)
	long runs = argc > 1 ? atol(argv[1]) : 1;
#else
	long runs = argc > 1 ? atol(argv[1]) : 16;
#endif
	checkScenario(SS_SOURCE_DIR "/examples/paper_cold.yaml", runs);
	checkScenario(SS_SOURCE_DIR "/examples/paper_spring.yaml", runs);
	checkScenario(SS_SOURCE_DIR "/examples/fairing.yaml", runs);
	const char *dir = sst_mkdtemp("ratebound_");
	char *dopri = tumblingScenario(dir, "tumble_dopri5", "{plugin: dopri5, rtol: 1e-9, atol: 1e-12}");
	char *rk4 = tumblingScenario(dir, "tumble_rk4", "{plugin: rk4, step: 2 ms}");
	checkScenario(dopri, 0);
	checkScenario(rk4, 0);
	free(dopri);
	free(rk4);
	return sst_finish(failures);
}
