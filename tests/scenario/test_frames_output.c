/*
 * Initial velocity frames, extra output times and per-state absolute tolerances, through the
 * tool (`stagesep run`, history.csv and summary.json):
 *  - a body given `velocity_B` (body axes at t = 0) and the same body given `velocity_E`
 *    = C(euler) velocity_B (C computed here from the 3-2-1 angles with its own formula, no
 *    project code) move the same: every history column agrees to 1e-9 (history.csv prints
 *    12 significant digits; the runs differ only in rounding of one rotation). `velocity`
 *    equals `velocity_E` byte for byte. u, v, w at t = 0 equal velocity_B: the history's
 *    velocity is in B. No force acts, so the CG moves on the line velocity_E t (momentum
 *    conservation): checked at the end to 1e-9 m.
 *  - time.output_windows and time.output_times add rows: every window point is a row, the
 *    grid rows stay, coincident times give one row, times strictly increase; exact count.
 *  - integrator.atol as a mapping: all kinds equal to a scalar gives the scalar's history
 *    and step count bit for bit; tightening the position tolerance alone takes more steps
 *    and brings the position closer to the exact line; the same effective tolerances written
 *    as body kinds 1e-6 with other 1e-12 (a scaled state inside) take the same steps.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sstmp.h"

static int failures;
static const char *dir; /* this test's folder in the build tree (sstmp.h) */

static void check(int ok, const char *what)
{
	printf("%s %s\n", ok ? "ok  " : "FAIL", what);
	if (!ok) failures++;
}

typedef struct Table {
	int rows, cols;
	char **names;
	double *v; /* rows x cols */
} Table;

static int readCsv(const char *path, Table *t)
{
	memset(t, 0, sizeof *t);
	FILE *fp = fopen(path, "r");
	if (!fp) return -1;
	static char line[1 << 16];
	if (!fgets(line, sizeof line, fp)) {
		fclose(fp);
		return -1;
	}
	t->names = calloc(512, sizeof *t->names);
	for (char *tok = strtok(line, ",\n"); tok && t->cols < 512; tok = strtok(NULL, ",\n")) t->names[t->cols++] = strdup(tok);
	int cap = 0;
	while (fgets(line, sizeof line, fp)) {
		if (t->rows == cap) {
			cap = cap ? 2 * cap : 256;
			t->v = realloc(t->v, (size_t)cap * (size_t)t->cols * sizeof *t->v);
		}
		char *p = line;
		for (int c = 0; c < t->cols; ++c) {
			t->v[(size_t)t->rows * (size_t)t->cols + (size_t)c] = strtod(p, &p);
			if (*p == ',') ++p;
		}
		t->rows++;
	}
	fclose(fp);
	return 0;
}

static void freeTable(Table *t)
{
	for (int c = 0; c < t->cols; ++c) free(t->names[c]);
	free(t->names);
	free(t->v);
}

static int column(const Table *t, const char *name)
{
	for (int c = 0; c < t->cols; ++c)
		if (!strcmp(t->names[c], name)) return c;
	return -1;
}

static double at(const Table *t, int r, int c) { return t->v[(size_t)r * (size_t)t->cols + (size_t)c]; }

/* Writes NAME.yaml in dir and runs it into NAME.run; returns the exit status. */
static int runScenario(const char *name, const char *text)
{
	char path[512], cmd[2048];
	snprintf(path, sizeof path, "%s/%s.yaml", dir, name);
	FILE *fp = fopen(path, "w");
	if (!fp) return -1;
	fputs(text, fp);
	if (fclose(fp) != 0) return -1;
	snprintf(cmd, sizeof cmd, "cd '%s' && '%s' run %s.yaml -o %s.run --quiet --strict-units", dir, SS_TOOL, name, name);
	int st = system(cmd);
	return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int loadHistory(const char *name, Table *t)
{
	char path[512];
	snprintf(path, sizeof path, "%s/%s.run/history.csv", dir, name);
	return readCsv(path, t);
}

static long steps(const char *name)
{
	char path[512];
	snprintf(path, sizeof path, "%s/%s.run/summary.json", dir, name);
	char *j = sst_readFile(path, NULL);
	const char *p = j ? strstr(j, "\"steps\":") : NULL;
	long n = p ? strtol(p + 8, NULL, 10) : -1;
	free(j);
	return n;
}

static int sameFiles(const char *a, const char *b, const char *file)
{
	char pa[512], pb[512];
	snprintf(pa, sizeof pa, "%s/%s.run/%s", dir, a, file);
	snprintf(pb, sizeof pb, "%s/%s.run/%s", dir, b, file);
	char *x = sst_readFile(pa, NULL), *y = sst_readFile(pb, NULL);
	int same = x && y && !strcmp(x, y);
	free(x);
	free(y);
	return same;
}

/* B -> E rotation of 3-2-1 Euler angles (roll phi, pitch theta, yaw psi): x_E = C x_B,
 * C = R3(psi)^T R2(theta)^T R1(phi)^T, written out (Stevens & Lewis, eq 1.3-20 transposed). */
static void bodyToInertial(const double e[3], const double vb[3], double ve[3])
{
	double cf = cos(e[0]), sf = sin(e[0]), ct = cos(e[1]), st = sin(e[1]), cp = cos(e[2]), sp = sin(e[2]);
	double C[3][3] = {{ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp},
	                  {ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp},
	                  {-st, sf * ct, cf * ct}};
	for (int i = 0; i < 3; ++i) ve[i] = C[i][0] * vb[0] + C[i][1] * vb[1] + C[i][2] * vb[2];
}

static const char *kBody = "bodies:\n"
                           "  - name: a\n"
                           "    mass: 10 kg\n"
                           "    inertia: {Ix: 1 kg m^2, Iy: 2 kg m^2, Iz: 3 kg m^2}\n";

static void testVelocityFrames(void)
{
	const double deg = M_PI / 180.0, euler[3] = {10 * deg, 20 * deg, 30 * deg}, vb[3] = {1, 2, 3};
	double ve[3];
	bodyToInertial(euler, vb, ve);
	char text[4096];
	const char *head = "time: {end: 0.5 s, output_step: 10 ms}\nintegrator: {rtol: 1e-12, atol: 1e-12}\n";
	const char *initial = "    initial: {euler: [10 deg, 20 deg, 30 deg], rate: [0.5 rad/s, 1 rad/s, -0.7 rad/s], ";
	snprintf(text, sizeof text, "%s%s%svelocity_B: [1 m/s, 2 m/s, 3 m/s]}\n", head, kBody, initial);
	check(runScenario("vb", text) == 0, "velocity_B scenario runs");
	snprintf(text, sizeof text, "%s%s%svelocity_E: [%.17g m/s, %.17g m/s, %.17g m/s]}\n", head, kBody, initial, ve[0],
	         ve[1], ve[2]);
	check(runScenario("ve", text) == 0, "velocity_E scenario runs");
	snprintf(text, sizeof text, "%s%s%svelocity: [%.17g m/s, %.17g m/s, %.17g m/s]}\n", head, kBody, initial, ve[0],
	         ve[1], ve[2]);
	check(runScenario("vplain", text) == 0, "velocity scenario runs");
	check(sameFiles("ve", "vplain", "history.csv"), "velocity is velocity_E (history byte-identical)");

	Table b, e;
	if (loadHistory("vb", &b) != 0 || loadHistory("ve", &e) != 0 || b.rows != e.rows || b.cols != e.cols || b.rows < 50) {
		check(0, "both histories read, same shape");
		return;
	}
	double worst = 0;
	for (int r = 0; r < b.rows; ++r)
		for (int c = 0; c < b.cols; ++c) worst = fmax(worst, fabs(at(&b, r, c) - at(&e, r, c)));
	printf("     largest difference velocity_B vs velocity_E over every column: %.3g\n", worst);
	check(worst < 1e-9, "velocity_B and velocity_E give the same motion (every column to 1e-9)");
	int cu = column(&b, "a.u[m/s]"), cv = column(&b, "a.v[m/s]"), cw = column(&b, "a.w[m/s]");
	check(cu >= 0 && fabs(at(&b, 0, cu) - 1) < 1e-12 && fabs(at(&b, 0, cv) - 2) < 1e-12 && fabs(at(&b, 0, cw) - 3) < 1e-12,
	      "history u, v, w at t = 0 are velocity_B: the history's velocity is in body axes");
	int cx = column(&b, "a.x[m]"), cy = column(&b, "a.y[m]"), cz = column(&b, "a.z[m]");
	int last = b.rows - 1;
	double t = at(&b, last, 0);
	double dev = fmax(fabs(at(&b, last, cx) - ve[0] * t), fmax(fabs(at(&b, last, cy) - ve[1] * t), fabs(at(&b, last, cz) - ve[2] * t)));
	printf("     CG off the line velocity_E t at t = %g s: %.3g m\n", t, dev);
	check(dev < 1e-9, "the CG moves on velocity_E t (no force: momentum conserved)");
	freeTable(&b);
	freeTable(&e);
}

static void testOutputWindows(void)
{
	char text[4096];
	snprintf(text, sizeof text,
	         "time: {end: 0.5 s, output_step: 10 ms, output_times: [0.1234 s, 0.3 s],\n"
	         "       output_windows: [{from: 0.24 s, to: 0.26 s, step: 100 us}]}\n"
	         "%s    initial: {velocity: [1 m/s, 0, 0], rate: [0.2 rad/s, 0, 0]}\n",
	         kBody);
	check(runScenario("win", text) == 0, "output window scenario runs");
	Table h;
	if (loadHistory("win", &h) != 0) {
		check(0, "window history read");
		return;
	}
	/* 51 grid rows (0 .. 0.5 s) + 201 window points of which 3 are grid times (0.24, 0.25,
	 * 0.26) + 0.1234 (0.3 is a grid time) */
	printf("     rows: %d (want 51 + 198 + 1 = 250)\n", h.rows);
	check(h.rows == 250, "row count: grid, window and extra times, coincident ones once");
	int increasing = 1;
	for (int r = 1; r < h.rows; ++r) increasing &= at(&h, r, 0) > at(&h, r - 1, 0);
	check(increasing, "times strictly increase (no duplicate rows)");
	int missing = 0;
	for (int k = 0; k <= 200; ++k) {
		double want = 0.24 + k * 1e-4;
		int found = 0;
		for (int r = 0; r < h.rows && !found; ++r) found = fabs(at(&h, r, 0) - want) < 1e-12;
		missing += !found;
	}
	check(missing == 0, "every window point 0.24 s + k 100 us is a row");
	int found = 0;
	for (int r = 0; r < h.rows; ++r) found |= fabs(at(&h, r, 0) - 0.1234) < 1e-15;
	check(found, "the extra output time 0.1234 s is a row");
	for (int k = 0; k <= 50; ++k) {
		int g = 0;
		for (int r = 0; r < h.rows && !g; ++r) g = fabs(at(&h, r, 0) - k * 0.01) < 1e-12;
		if (!g) {
			check(0, "grid rows all present");
			break;
		}
	}
	/* the window rows are the motion itself: x = t for a body moving at 1 m/s */
	int cx = column(&h, "a.x[m]");
	double worst = 0;
	for (int r = 0; r < h.rows; ++r) worst = fmax(worst, fabs(at(&h, r, cx) - at(&h, r, 0)));
	check(worst < 1e-9, "window rows carry the state at their time (x = 1 m/s t to 1e-9 m)");
	freeTable(&h);

	/* Monte Carlo: the envelope is on the output_step grid; window rows must not leak into it
	 * (output times do not change the integration, so the grid values are the same) */
	const char *mcBody = "bodies:\n"
	                     "  - name: a\n"
	                     "    mass: {nominal: 10 kg, tol: 1 kg}\n"
	                     "    inertia: {Ix: 1 kg m^2, Iy: 2 kg m^2, Iz: 3 kg m^2}\n"
	                     "    initial: {velocity: [1 m/s, 0, 0], rate: [{nominal: 0.2 rad/s, tol: 0.1 rad/s}, 0.3 rad/s, 0]}\n";
	char path[600], cmd[2048];
	for (int k = 0; k < 2; ++k) {
		snprintf(path, sizeof path, "%s/mc%d.yaml", dir, k);
		FILE *fp = fopen(path, "w");
		if (!fp) {
			check(0, "write the campaign scenario in the test folder");
			return;
		}
		fprintf(fp, "time: {end: 0.5 s, output_step: 10 ms%s}\n%s", k ? ", output_windows: [{from: 0.2405 s, to: 0.26 s, step: 100 us}]" : "",
		        mcBody);
		fclose(fp);
		snprintf(cmd, sizeof cmd, "cd '%s' && '%s' mc mc%d.yaml -n 6 -j 1 --seed 5 -o mc%d.mc --quiet", dir, SS_TOOL, k, k);
		int st = system(cmd);
		check(WIFEXITED(st) && WEXITSTATUS(st) == 0, "Monte Carlo campaign with and without a window runs");
	}
	char a[700], b[700];
	snprintf(a, sizeof a, "%s/mc0.mc/envelope.csv", dir);
	snprintf(b, sizeof b, "%s/mc1.mc/envelope.csv", dir);
	char *x = sst_readFile(a, NULL), *y = sst_readFile(b, NULL);
	check(x && y && !strcmp(x, y), "the envelope on the output_step grid is the same with an output window");
	free(x);
	free(y);
}

static double lineError(const char *name, const double ve[3])
{
	Table h;
	if (loadHistory(name, &h) != 0) return HUGE_VAL;
	int cx = column(&h, "a.x[m]"), cy = column(&h, "a.y[m]"), cz = column(&h, "a.z[m]");
	double worst = 0;
	for (int r = 0; r < h.rows; ++r) {
		double t = at(&h, r, 0);
		worst = fmax(worst, fabs(at(&h, r, cx) - ve[0] * t));
		worst = fmax(worst, fabs(at(&h, r, cy) - ve[1] * t));
		worst = fmax(worst, fabs(at(&h, r, cz) - ve[2] * t));
	}
	freeTable(&h);
	return worst;
}

static void testStateAtol(void)
{
	/* a tumbling body moving at 100 m/s: the B-frame velocity turns with the body, so the
	 * position integrates a rotating vector; rtol at its floor so atol decides the steps */
	const char *head = "time: {end: 2 s, output_step: 50 ms}\n";
	const char *tail = "    initial: {velocity_B: [100 m/s, 0, 0], rate: [3 rad/s, 2 rad/s, -1 rad/s]}\n";
	const double vb[3] = {100, 0, 0}, zero[3] = {0, 0, 0};
	double ve[3];
	bodyToInertial(zero, vb, ve);
	char text[4096];
	snprintf(text, sizeof text, "%sintegrator: {rtol: 1e-14, atol: 1e-6}\n%s%s", head, kBody, tail);
	check(runScenario("scalar", text) == 0, "scalar atol runs");
	snprintf(text, sizeof text,
	         "%sintegrator: {rtol: 1e-14, atol: {position: 1e-6 m, attitude: 1e-6, velocity: 1e-6 m/s, rate: 1e-6 rad/s, "
	         "other: 1e-6}}\n%s%s",
	         head, kBody, tail);
	check(runScenario("allsame", text) == 0, "per-state atol, all equal, runs");
	check(sameFiles("scalar", "allsame", "history.csv"), "all kinds equal to the scalar: history bit-identical");
	check(steps("scalar") == steps("allsame") && steps("scalar") > 0, "... and the same steps");

	snprintf(text, sizeof text, "%sintegrator: {rtol: 1e-14, atol: {position: 1e-10 m, other: 1e-6}}\n%s%s", head, kBody,
	         tail);
	check(runScenario("tightpos", text) == 0, "tight position atol runs");
	long s0 = steps("scalar"), s1 = steps("tightpos");
	double e0 = lineError("scalar", ve), e1 = lineError("tightpos", ve);
	printf("     steps: atol 1e-6 everywhere %ld, position 1e-10 m %ld; CG off its line %.3g m -> %.3g m\n", s0, s1, e0,
	       e1);
	check(s1 > s0, "tightening the position atol alone takes more steps");
	check(e1 < e0, "... and the position error shrinks");

	snprintf(text, sizeof text,
	         "%sintegrator: {rtol: 1e-14, atol: {position: 1e-6 m, attitude: 1e-6, velocity: 1e-6 m/s, rate: 1e-6 rad/s, "
	         "other: 1e-12}}\n%s%s",
	         head, kBody, tail);
	check(runScenario("scaled", text) == 0, "body kinds 1e-6, other 1e-12 runs");
	long s2 = steps("scaled");
	double e2 = lineError("scaled", ve);
	printf("     scaled state with the scalar's effective tolerances: %ld steps (scalar %ld), CG error %.3g m (scalar %.3g m)\n",
	       s2, s0, e2, e0);
	/* same tolerances per component: the controller sees the same error ratios up to the
	 * rounding of the scaling (relative 1e-16), which cannot move a step count */
	check(s2 == s0, "the scaled state with the same effective tolerances takes the same steps");
	check(fabs(e2 - e0) <= 1e-3 * e0 + 1e-12, "... and makes the same position error (to 0.1 %)");
}

int main(void)
{
	dir = sst_mkdtemp("frames_");
	testVelocityFrames();
	testOutputWindows();
	testStateAtol();
	printf("%d failure(s)\n", failures);
	return sst_finish(failures);
}
