/*
 * `stagesep compare` against separate runs: two scenarios (4 springs, 4 pyrotechnic bolts)
 * on one vehicle are compared, and every quantity in compare.csv must equal the one in the
 * summary.json of a separate `stagesep run` of the same scenario, and the scenario's run
 * folder must hold the same history.csv byte for byte.
 *
 * Tolerance: none (exact equality). Both come from the same deterministic computation
 * (ssWriteRunFolder with the default run options, same scenario file, same plugins), and
 * both files print doubles with %.17g, which round-trips, so any difference is a bug (state
 * leaking between the scenarios of one comparison, or a value taken from the wrong place).
 *
 * Also: a third scenario with another upper-stage mass gets the vehicle warning (and the
 * library check names the mass); with -n, the campaign statistics in compare.csv equal those
 * computed here from the campaign's own runs.csv (tolerance 1e-12 relative: a mean of a few
 * values summed in another order differs by a few ulps), and the campaign's runs.csv equals
 * a separate `stagesep mc` of the same size and seed byte for byte.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "compare/compare.h"
#include "report/csvtable.h"
#include "report/jsonread.h"
#include "report/spawn.h"
#include "util/fsutil.h"
#include "sstmp.h"

static int failures = 0, checks = 0;
#define CHECK(cond, ...)                                                                                             \
	do {                                                                                                             \
		++checks;                                                                                                    \
		if (!(cond)) {                                                                                               \
			fprintf(stderr, "FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond);                                          \
			fprintf(stderr, __VA_ARGS__);                                                                            \
			fputc('\n', stderr);                                                                                     \
			++failures;                                                                                              \
		}                                                                                                            \
	} while (0)

static const char *kVehicleA =
	"time: {end: 0.4 s, output_step: 5 ms}\n"
	"integrator: {plugin: dopri5, rtol: 1e-9, atol: 1e-12}\n"
	"bodies:\n"
	"  - name: lower\n"
	"    mass: 2000 kg\n"
	"    inertia: {Ix: 2500 kg m^2, Iy: 25000, Iz: 25000, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	"    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
	"    geometry:\n"
	"      - {name: skirt, shape: tube, inner_radius: 0.6 m, outer_radius: 0.62 m, length: 1 m,\n"
	"         position: [1.0, 0, 0], euler: [0, 0, 0]}\n"
	"  - name: upper\n"
	"    mass: ";
static const char *kVehicleB =
	"\n"
	"    inertia: {Ix: 50 kg m^2, Iy: 200, Iz: 200, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	"    initial: {position: [2.0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}\n"
	"    geometry:\n"
	"      - {name: nozzle, shape: frustum, back_radius: 0.2 m, front_radius: 0.4 m, length: 0.6 m,\n"
	"         position: [-0.7, 0, 0], euler: [0, 0, 0]}\n"
	"relative: [lower, upper]\n"
	"contact: {mode: record}\n"
	"requirements:\n"
	"  - {name: clearance, min_clearance: 5 cm}\n"
	"  - {name: tipoff, max_tipoff_rate: 2 deg/s, body: upper}\n"
	"monte_carlo: {runs: 10, seed: 7}\n";

static const char *kSprings =
	"mechanisms:\n"
	"  - plugin: spring\n"
	"    name: springs\n"
	"    count: 4\n"
	"    body_a: lower\n"
	"    body_b: upper\n"
	"    stiffness: [2.0e5, 2.0e5, {nominal: 2.1e5, tol: 5 %}, 2.0e5]\n"
	"    stroke: 0.05 m\n"
	"    radius: 0.5 m\n"
	"    azimuth: 45 deg\n"
	"    x_a: 1.5 m\n"
	"    x_b: -0.5 m\n"
	"forces:\n"
	"  - plugin: gravity\n"
	"    g: [0, 0, 0]\n";

static const char *kBolts =
	"mechanisms:\n"
	"  - plugin: pyro_bolt\n"
	"    name: bolts\n"
	"    count: 4\n"
	"    body_a: lower\n"
	"    body_b: upper\n"
	"    impulse: [100 N s, 100 N s, {nominal: 100 N s, tol: 4 %}, 100 N s]\n"
	"    rise: 1 ms\n"
	"    duration: 10 ms\n"
	"    radius: 0.5 m\n"
	"    azimuth: 45 deg\n"
	"    x_a: 1.5 m\n"
	"    x_b: -0.5 m\n";

static void writeScenario(const char *dir, const char *file, const char *name, const char *upperMass,
                          const char *mech)
{
	char *p = ssPathJoin(dir, file);
	FILE *fp = fopen(p, "w");
	if (!fp) exit(1);
	fprintf(fp, "name: %s\n", name);
	fputs(kVehicleA, fp);
	fputs(upperMass, fp);
	fputs(kVehicleB, fp);
	fputs(mech, fp);
	fclose(fp);
	free(p);
}

static int tool(const char *cwd, const char *errFile, const char *const *args)
{
	const char *argv[16];
	int n = 0;
	argv[n++] = SS_TOOL;
	for (; *args && n < 15; ++args) argv[n++] = *args;
	argv[n] = NULL;
	char *errPath = ssPathJoin(cwd, errFile); /* opened before the child enters cwd */
	ssSpawnOptions so = {cwd, NULL, errPath, 600};
	char why[512];
	int rc = ssSpawn_Run(argv, &so, why, sizeof why);
	free(errPath);
	if (rc < 0) fprintf(stderr, "%s: %s\n", SS_TOOL, why);
	return rc;
}

static char *readText(const char *dir, const char *name)
{
	char *p = ssPathJoin(dir, name);
	size_t n = 0;
	char *t = ssReadFile(p, &n);
	free(p);
	return t;
}

/* compare.csv value of scenario row `scenario`, column key. */
static double csvValue(const ssCsvTable *t, const char *scenario, const char *key)
{
	int cs = ssCsv_Find(t, "scenario"), ck = ssCsv_Find(t, key);
	if (cs < 0 || ck < 0) return NAN;
	for (int r = 0; r < t->rows; ++r) {
		const char *s = ssCsv_Text(t, r, cs);
		if (s && !strcmp(s, scenario)) return ssCsv_At(t, r, ck);
	}
	return NAN;
}

static int same(double a, double b) { return (isnan(a) && isnan(b)) || a == b; }

static void compareWithRun(const ssCsvTable *t, const char *scenario, const char *runDir)
{
	char *sp = ssPathJoin(runDir, "summary.json");
	struct fy_document *doc = ssJsonRead_File(sp);
	CHECK(doc != NULL, "%s: unreadable", sp);
	free(sp);
	if (!doc) return;
	struct fy_node *r = ssJsonRead_Root(doc);
	static const char *const pairs[][2] = {
		{"rel.final_distance[m]", "/relative/final_distance"},
		{"rel.final_speed[m/s]", "/relative/final_speed"},
		{"rel.final_axial_velocity[m/s]", "/relative/final_axial_velocity"},
		{"lower.max_tipoff[rad/s]", "/extremes/lower/max_tipoff"},
		{"lower.t_max_tipoff[s]", "/extremes/lower/t_max_tipoff"},
		{"upper.max_tipoff[rad/s]", "/extremes/upper/max_tipoff"},
		{"upper.t_max_tipoff[s]", "/extremes/upper/t_max_tipoff"},
		{"lower.max_coning[rad]", "/extremes/lower/max_coning"},
		{"upper.max_coning[rad]", "/extremes/upper/max_coning"},
		{"upper.t_max_coning[s]", "/extremes/upper/t_max_coning"},
		{"min_clearance[m]", "/clearance/min"},
		{"t_min_clearance[s]", "/clearance/t_min"},
	};
	for (size_t k = 0; k < sizeof pairs / sizeof pairs[0]; ++k) {
		double v = NAN;
		ssJsonRead_Number(r, pairs[k][1], &v);
		double c = csvValue(t, scenario, pairs[k][0]);
		/* the coning of a stage that does not spin is not applicable: null in both */
		CHECK(isfinite(v) || strstr(pairs[k][0], "coning"), "%s: %s missing in the separate run", scenario, pairs[k][1]);
		CHECK(same(c, v), "%s: %s = %.17g in compare.csv, %.17g in the separate run", scenario, pairs[k][0], c, v);
	}
	double sep = NAN;
	ssJsonRead_Number(r, "/relative/separation_time", &sep);
	double c = csvValue(t, scenario, "separation_time[s]");
	CHECK(same(c, sep >= 0 ? sep : NAN), "%s: separation time %.17g against %.17g", scenario, c, sep);
	/* the requirement margins side by side: compare.csv's equal the separate run's (the
	 * scenario's first requirement is the clearance) */
	double margin = NAN;
	ssJsonRead_Number(r, "/requirements/0/margin", &margin);
	CHECK(isfinite(margin) && same(csvValue(t, scenario, "req.clearance.margin"), margin),
	      "%s: clearance margin %.17g in compare.csv, %.17g in the separate run", scenario,
	      csvValue(t, scenario, "req.clearance.margin"), margin);
	/* contact: both none, or the same time */
	double tc = NAN;
	ssJsonRead_Number(r, "/contact/time", &tc);
	CHECK(same(csvValue(t, scenario, "t_contact[s]"), tc), "%s: contact time differs", scenario);
	ssJsonRead_Free(doc);
}

int main(void)
{
	if (access(SS_TOOL, X_OK) != 0) {
		fprintf(stderr, "no stagesep tool at %s: skipped\n", SS_TOOL);
		return 77;
	}
	const char *base = sst_mkdtemp("cmp_");
	writeScenario(base, "springs.yaml", "springs4", "500 kg", kSprings);
	writeScenario(base, "bolts.yaml", "bolts4", "{nominal: 500 kg, tol: 2 kg}", kBolts);
	writeScenario(base, "heavy.yaml", "springs_heavy", "510 kg", kSprings);

	/* separate runs */
	const char *ra[] = {"run", "springs.yaml", "-o", "run_springs", "--quiet", NULL};
	const char *rb[] = {"run", "bolts.yaml", "-o", "run_bolts", "--quiet", NULL};
	int rc = tool(base, "run_springs.err", ra);
	CHECK(rc == 0 || rc == 1, "stagesep run springs.yaml: exit %d", rc);
	rc = tool(base, "run_bolts.err", rb);
	CHECK(rc == 0 || rc == 1, "stagesep run bolts.yaml: exit %d", rc);

	/* the comparison */
	const char *cargs[] = {"compare", "springs.yaml", "bolts.yaml", "-o", "cmp", "--no-plot", NULL};
	rc = tool(base, "cmp.err", cargs);
	CHECK(rc == 0 || rc == 1, "stagesep compare: exit %d", rc);
	char *cmpDir = ssPathJoin(base, "cmp");
	char *err = readText(base, "cmp.err");
	CHECK(err && !strstr(err, "vehicle differs"), "a vehicle warning for one vehicle: %s", err ? err : "");
	free(err);
	ssCsvTable t;
	char why[512];
	char *cp = ssPathJoin(cmpDir, "compare.csv");
	if (ssCsv_Read(cp, &t, why, sizeof why) != 0) {
		CHECK(0, "%s", why);
	} else {
		CHECK(t.rows == 2, "compare.csv has %d rows", t.rows);
		char *rs = ssPathJoin(base, "run_springs"), *rbo = ssPathJoin(base, "run_bolts");
		compareWithRun(&t, "springs4", rs);
		compareWithRun(&t, "bolts4", rbo);
		/* the mechanisms differ: the comparison is not of one run twice */
		CHECK(!same(csvValue(&t, "springs4", "rel.final_speed[m/s]"), csvValue(&t, "bolts4", "rel.final_speed[m/s]")),
		      "both scenarios give the same final speed");
		/* the run folders are the separate runs' files */
		char *h1 = readText(rs, "history.csv"), *h2 = readText(cmpDir, "springs4/history.csv");
		CHECK(h1 && h2 && !strcmp(h1, h2), "cmp/springs4/history.csv differs from the separate run's");
		free(h1);
		free(h2);
		h1 = readText(rbo, "history.csv");
		h2 = readText(cmpDir, "bolts4/history.csv");
		CHECK(h1 && h2 && !strcmp(h1, h2), "cmp/bolts4/history.csv differs from the separate run's");
		free(h1);
		free(h2);
		free(rs);
		free(rbo);
		ssCsv_Free(&t);
	}
	free(cp);
	char *md = readText(cmpDir, "compare.md");
	CHECK(md && strstr(md, "| max tip-off rate, upper | deg/s |") && strstr(md, "| minimum clearance | cm |"),
	      "compare.md lacks the side-by-side rows");
	CHECK(md && strstr(md, "| margin of clearance (positive: met) | cm |") &&
	          strstr(md, "| margin of tipoff (positive: met) | deg/s |"),
	      "compare.md lacks the margins");
	free(md);

	/* another vehicle: the warning */
	const char *hargs[] = {"compare", "springs.yaml", "heavy.yaml", "-o", "cmp_heavy", "--no-plot", "--quiet", NULL};
	rc = tool(base, "cmp_heavy.err", hargs);
	CHECK(rc == 0 || rc == 1, "compare with another vehicle: exit %d", rc);
	err = readText(base, "cmp_heavy.err");
	CHECK(err && strstr(err, "vehicle differs") && strstr(err, "upper mass"), "no vehicle warning: %s", err ? err : "");
	free(err);
	md = readText(base, "cmp_heavy/compare.md");
	CHECK(md && strstr(md, "Warning: the vehicles differ"), "compare.md lacks the vehicle warning");
	free(md);
	{
		ssDiag d;
		ssDiag_Init(&d);
		ssRegistry *reg = ssCreateRegistry(0);
		ssRegistry_AddFolder(reg, SS_PLUGIN_DIR);
		char *pa = ssPathJoin(base, "springs.yaml"), *pb = ssPathJoin(base, "bolts.yaml"),
		     *pc = ssPathJoin(base, "heavy.yaml");
		ssScenario *a = ssLoadScenario(pa, reg, &d), *b = ssLoadScenario(pb, reg, &d), *c = ssLoadScenario(pc, reg, &d);
		ssDiag_Print(&d, stderr);
		CHECK(a && b && c, "scenarios do not load in-process");
		if (a && b && c) {
			char msg[400];
			CHECK(ssCompare_VehicleDiff(a, b, msg, sizeof msg) == 0, "one vehicle reported different: %s", msg);
			CHECK(ssCompare_VehicleDiff(a, c, msg, sizeof msg) == 1 && strstr(msg, "upper mass 500"),
			      "mass difference not found: '%s'", msg);
		}
		if (a) ssScenario_Destroy(a);
		if (b) ssScenario_Destroy(b);
		if (c) ssScenario_Destroy(c);
		free(pa);
		free(pb);
		free(pc);
		ssRegistry_Destroy(reg);
		ssDiag_Free(&d);
	}

	/* Monte Carlo statistics, when the campaign command is built */
	const char *mh[] = {"mc", "--help", NULL};
	if (tool(base, "mc_help.err", mh) == 0) {
		const char *margs[] = {"compare", "springs.yaml", "bolts.yaml", "-n", "6", "--seed", "3", "-j", "2",
		                       "-o",      "cmp_mc",       "--no-plot", "--quiet", NULL};
		rc = tool(base, "cmp_mc.err", margs);
		CHECK(rc == 0 || rc == 1, "compare -n 6: exit %d", rc);
		const char *sargs[] = {"mc", "springs.yaml", "-n", "6", "--seed", "3", "-j", "2", "-o", "mc_springs", NULL};
		rc = tool(base, "mc_springs.err", sargs);
		CHECK(rc == 0 || rc == 1, "stagesep mc: exit %d", rc);
		char *r1 = readText(base, "mc_springs/runs.csv"), *r2 = readText(base, "cmp_mc/springs4/mc/runs.csv");
		CHECK(r1 && r2 && !strcmp(r1, r2), "the comparison's campaign differs from a separate stagesep mc");
		free(r1);
		free(r2);
		ssCsvTable runs, cmp;
		char *p1 = ssPathJoin(base, "cmp_mc/springs4/mc/runs.csv"), *p2 = ssPathJoin(base, "cmp_mc/compare.csv");
		if (ssCsv_Read(p1, &runs, why, sizeof why) == 0 && ssCsv_Read(p2, &cmp, why, sizeof why) == 0) {
			int cd = ssCsv_Find(&runs, "rel.final_distance[m]"), cs = ssCsv_Find(&runs, "status");
			double sum = 0, sum2 = 0;
			int n = 0;
			for (int r = 0; r < runs.rows; ++r) {
				const char *st = ssCsv_Text(&runs, r, cs);
				if (!st || strcmp(st, "ok")) continue;
				double v = ssCsv_At(&runs, r, cd);
				sum += v;
				sum2 += v * v;
				++n;
			}
			double mean = sum / n, sd = sqrt((sum2 - n * mean * mean) / (n - 1));
			double m = csvValue(&cmp, "springs4", "mc.rel.final_distance.mean[m]");
			double s = csvValue(&cmp, "springs4", "mc.rel.final_distance.sd[m]");
			CHECK(n == 6, "%d finished runs of 6", n);
			CHECK(fabs(m - mean) <= 1e-12 * fabs(mean), "campaign mean %.17g, runs.csv gives %.17g", m, mean);
			/* the sd from raw sums loses digits to cancellation (the spread is ~1e-3 of the
			 * mean): 1e-6 relative is what that formula can give here */
			CHECK(fabs(s - sd) <= 1e-6 * sd + 1e-15, "campaign sd %.17g, runs.csv gives %.17g", s, sd);
			/* the clearance requirement (5 cm) over the campaign: how often it failed and the
			 * worst run's margin, recomputed here from runs.csv */
			int cc = ssCsv_Find(&runs, "min_clearance[m]");
			double worst = NAN;
			long fails = 0;
			for (int r = 0; r < runs.rows; ++r) {
				const char *st = ssCsv_Text(&runs, r, cs);
				double v = ssCsv_At(&runs, r, cc);
				if (!st || strcmp(st, "ok")) {
					++fails;
					continue;
				}
				if (v < 0.05) ++fails;
				if (isnan(worst) || v - 0.05 < worst) worst = v - 0.05;
			}
			CHECK(csvValue(&cmp, "springs4", "mc.req.clearance.failures[1]") == (double)fails,
			      "clearance failures %g in compare.csv, %ld in runs.csv",
			      csvValue(&cmp, "springs4", "mc.req.clearance.failures[1]"), fails);
			/* 1e-15 m: the limit "5 cm" passes a unit conversion that may be one ulp off 0.05 */
			CHECK(fabs(csvValue(&cmp, "springs4", "mc.req.clearance.worst_margin") - worst) <= 1e-15,
			      "worst clearance margin %.17g in compare.csv, %.17g from runs.csv",
			      csvValue(&cmp, "springs4", "mc.req.clearance.worst_margin"), worst);
			double pf = csvValue(&cmp, "springs4", "mc.p_failure[1]");
			CHECK(pf >= 0 && pf <= 1, "failure probability %g", pf);
			ssCsv_Free(&runs);
			ssCsv_Free(&cmp);
		} else {
			CHECK(0, "%s", why);
		}
		free(p1);
		free(p2);
	} else {
		fprintf(stderr, "note: `stagesep mc` is not built: the Monte Carlo part is not tested\n");
	}

	/* one writer per folder: a compare into a folder another stagesep holds is refused with
	 * the holder's pid, for the comparison's folder and for a scenario's run folder */
	{
		static const char *const held[] = {"cmp", "cmp/springs4"};
		for (int h = 0; h < 2; ++h) {
			char rel[64];
			snprintf(rel, sizeof rel, "%s/.stagesep.lock", held[h]);
			char *lp = ssPathJoin(base, rel);
			int fd = open(lp, O_RDWR | O_CREAT, 0644);
			char pid[32];
			int len = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
			CHECK(fd >= 0 && flock(fd, LOCK_EX | LOCK_NB) == 0 && pwrite(fd, pid, (size_t)len, 0) == len,
			      "cannot hold %s", lp);
			rc = tool(base, "cmp_locked.err", cargs);
			char *e = readText(base, "cmp_locked.err");
			char want[64];
			snprintf(want, sizeof want, "in use by another stagesep (pid %ld", (long)getpid());
			CHECK(rc == 2 && e && strstr(e, want), "compare into a held %s: exit %d, %s", held[h], rc, e ? e : "");
			free(e);
			if (fd >= 0) close(fd);
			free(lp);
		}
		rc = tool(base, "cmp_unlocked.err", cargs);
		CHECK(rc == 0 || rc == 1, "compare once the lock is released: exit %d", rc);
	}

	/* Ctrl-C during a comparison's campaign: exit 130 with where it stopped, not a silent 3 */
	{
		char runsRel[] = "cmp_int/springs4/mc/runs.csv";
		char *runsPath = ssPathJoin(base, runsRel);
		char *errPath = ssPathJoin(base, "cmp_int.err");
		pid_t pid = fork();
		if (pid == 0) {
			setpgid(0, 0); /* its own group, like a foreground job: Ctrl-C signals the whole group */
			if (chdir(base) != 0) _exit(99);
			if (!freopen("cmp_int.err", "w", stderr)) _exit(97);
			/* far more runs than can finish before the signal */
			execl(SS_TOOL, SS_TOOL, "compare", "springs.yaml", "bolts.yaml", "-n", "50000", "-j", "1", "-o", "cmp_int",
			      "--no-plot", "--quiet", (char *)NULL);
			_exit(98);
		}
		setpgid(pid, pid);
		struct timespec nap = {0, 20 * 1000 * 1000};
		int rows = 0;
		for (int i = 0; i < 6000 && rows < 4; ++i) { /* at most 120 s */
			char *txt = readText(base, runsRel);
			rows = 0;
			for (char *c = txt; c && *c; ++c) rows += *c == '\n';
			free(txt);
			if (rows < 4) nanosleep(&nap, NULL);
		}
		kill(-pid, SIGINT);
		int wst = 0;
		waitpid(pid, &wst, 0);
		int code = WIFEXITED(wst) ? WEXITSTATUS(wst) : -1;
		char *e = readText(base, "cmp_int.err");
		CHECK(rows >= 4, "the comparison's campaign wrote no rows in 120 s");
		CHECK(code == 130, "an interrupted compare exits %d, not 130: %s", code, e ? e : "");
		CHECK(e && strstr(e, "stagesep compare: interrupted (SIGINT) during the Monte Carlo campaign of springs4") &&
		          strstr(e, "of 50000 runs (in cmp_int/springs4/mc)") && strstr(e, "compare.csv was not written"),
		      "the interrupted compare does not say where it stopped: %s", e ? e : "");
		char *cc = ssPathJoin(base, "cmp_int/compare.csv");
		CHECK(access(cc, F_OK) != 0, "an interrupted compare wrote compare.csv");
		free(cc);
		free(e);
		free(runsPath);
		free(errPath);
	}

	free(cmpDir);
	printf("report_compare: %d passed, %d failed\n", checks - failures, failures);
	return sst_finish(failures);
}
