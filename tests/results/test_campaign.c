/*
 * Campaign statistics against a hand computation from runs.csv (docs/montecarlo.md,
 * "Percentiles" and "Requirements"), and the replay of every failing run.
 *
 * A fast campaign (no plugins besides the integrator): the upper stage drifts away with a
 * dispersed axial velocity and a dispersed pitch rate (torque free, no spin, so its tip-off
 * rate stays |q|). Requirements: the distance at the end >= 3.5 m (fails for vx < 0.5 m/s),
 * the upper tip-off rate <= 1.2 deg/s (fails for |q| > 1.2 deg/s), a coning limit on the
 * upper stage that never spins (not applicable in every run, never failing).
 *
 * From runs.csv alone, this test computes
 *   - percentiles of type 7 (Hyndman & Fan): sorted values x_0 <= ... <= x_{n-1},
 *     h = (n - 1) p / 100, x_floor(h) + (h - floor(h)) (x_floor(h)+1 - x_floor(h)),
 *     at 0.135, 50 and 99.865 %, and min / max: must equal summary.json's (radix selection
 *     over a scratch file, a different algorithm) to 1e-15 relative;
 *   - each requirement's margin from the outcome columns (distance - 3.5 m, 1.2 deg/s -
 *     tip-off), the worst run (smallest margin) and the set of failing runs: must equal
 *     summary.json's worst_margin (1e-15 relative to the limit), worst_run and failing_runs;
 * and replays every failing run with `stagesep run --sample I`: its summary.json value must
 * equal the listed one bit for bit (the replay is the campaign's own run function).
 */
#include <sys/stat.h>

#include "sstest.h"

#include "report/csvtable.h"
#include "report/jsonread.h"

#define N_RUNS 40
#define MAX_COLS 256

static const char kScenario[] =
	"name: hand_campaign\n"
	"time: {end: 1 s, output_step: 10 ms}\n"
	"integrator: {plugin: dopri5, rtol: 1e-10, atol: 1e-12}\n"
	"bodies:\n"
	"  - name: lower\n"
	"    mass: 2000 kg\n"
	"    inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2}\n"
	"  - name: upper\n"
	"    mass: 500 kg\n"
	"    inertia: {Ix: 50 kg m^2, Iy: 200 kg m^2, Iz: 200 kg m^2}\n"
	"    initial:\n"
	"      position: [3 m, 0 m, 0 m]\n"
	"      velocity: [{nominal: 0.5 m/s, tol: 0.3 m/s}, 0 m/s, 0 m/s]\n"
	"      rate: [0 rad/s, {nominal: 0 deg/s, tol: 2 deg/s, dist: uniform}, 0 rad/s]\n"
	"requirements:\n"
	"  - {name: distance, min_distance: 3.5 m}\n"
	"  - {name: tipoff, max_tipoff_rate: 1.2 deg/s, body: upper}\n"
	"  - {name: coning, max_coning: 1 deg, body: upper}\n"
	"monte_carlo: {runs: 40, seed: 77}\n";

typedef struct Table {
	int cols, rows;
	char *names[MAX_COLS];
	char *cells[N_RUNS][MAX_COLS];
} Table;

/* runs.csv of this scenario has no quoted field in ok rows (empty messages) */
static int readCsv(const char *path, Table *t)
{
	memset(t, 0, sizeof *t);
	FILE *fp = fopen(path, "r");
	if (!fp) return -1;
	char line[65536];
	int row = -1;
	while (fgets(line, sizeof line, fp) && row < N_RUNS) {
		line[strcspn(line, "\r\n")] = 0;
		int c = 0;
		char *p = line;
		for (;;) {
			char *comma = strchr(p, ',');
			if (comma) *comma = 0;
			if (c < MAX_COLS) {
				if (row < 0) t->names[c] = strdup(p);
				else t->cells[row][c] = strdup(p);
			}
			c++;
			if (!comma) break;
			p = comma + 1;
		}
		if (row < 0) t->cols = c;
		row++;
	}
	fclose(fp);
	t->rows = row;
	return 0;
}

static int col(const Table *t, const char *name)
{
	for (int i = 0; i < t->cols; ++i)
		if (!strcmp(t->names[i], name)) return i;
	fprintf(stderr, "runs.csv has no column %s\n", name);
	sst_failures++;
	return -1;
}

static double num(const Table *t, int row, int c) { return c < 0 || !t->cells[row][c][0] ? NAN : strtod(t->cells[row][c], NULL); }

static int cmpd(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

static double type7(const double *sorted, int n, double p)
{
	double h = (n - 1) * p / 100.0;
	int lo = (int)floor(h);
	double xhi = lo + 1 < n ? sorted[lo + 1] : sorted[lo];
	return sorted[lo] + (h - lo) * (xhi - sorted[lo]);
}

/* the outcome's node (its name has a '/' in the unit, so no node path reaches it) */
static struct fy_node *outcome(struct fy_node *root, const char *column)
{
	struct fy_node *outs = ssJsonRead_Node(root, "/outcomes"), *v = NULL;
	void *it = NULL;
	const char *key;
	while ((key = ssJsonRead_NextKey(outs, &it, &v)) != NULL)
		if (!strcmp(key, column)) return v;
	return NULL;
}

static void checkPercentiles(const Table *t, struct fy_node *root, const char *column)
{
	struct fy_node *o = outcome(root, column);
	SST_CHECK(o != NULL, "summary.json has outcome %s", column);
	int c = col(t, column);
	if (c < 0) return;
	double v[N_RUNS];
	int n = 0;
	for (int i = 0; i < t->rows; ++i)
		if (!isnan(num(t, i, c))) v[n++] = num(t, i, c);
	qsort(v, (size_t)n, sizeof *v, cmpd);
	static const char *const keys[3] = {"0.135", "50", "99.865"};
	static const double levels[3] = {0.135, 50, 99.865};
	for (int k = 0; k < 3; ++k) {
		char path[256], what[256];
		snprintf(path, sizeof path, "/percentiles/%s", keys[k]);
		double got = NAN;
		ssJsonRead_Number(o, path, &got);
		double want = type7(v, n, levels[k]);
		snprintf(what, sizeof what, "%s: %s %% percentile", column, keys[k]);
		/* the same order statistics through the same interpolation formula: equal up to
		 * the rounding of one multiply-add */
		SST_NEAR(got, want, 1e-15 * fabs(want), what);
	}
	double mn = NAN, mx = NAN;
	ssJsonRead_Number(o, "/min", &mn);
	ssJsonRead_Number(o, "/max", &mx);
	SST_CHECK(mn == v[0] && mx == v[n - 1], "%s: min/max %.17g %.17g, by hand %.17g %.17g", column, mn, mx, v[0],
	          v[n - 1]);
}

int main(void)
{
	if (access(SS_TOOL, X_OK) != 0) {
		fprintf(stderr, "no stagesep tool at %s: skipped\n", SS_TOOL);
		return 77;
	}
	const char *dir = sst_mkdtemp("campaign_");
	char scen[512], mcdir[512], cmd[2048];
	snprintf(scen, sizeof scen, "%s/hand.yaml", dir);
	snprintf(mcdir, sizeof mcdir, "%s/mc", dir);
	sst_writeText(scen, kScenario);
	snprintf(cmd, sizeof cmd, "%s mc %s -n %d -j 2 -o %s --quiet 2>/dev/null", SS_TOOL, scen, N_RUNS, mcdir);
	int rc = system(cmd);
	SST_CHECK(WIFEXITED(rc) && WEXITSTATUS(rc) == 1, "mc exits 1 (requirements failed), got %d", rc);

	char path[600];
	snprintf(path, sizeof path, "%s/runs.csv", mcdir);
	static Table t;
	SST_CHECK(readCsv(path, &t) == 0 && t.rows == N_RUNS, "runs.csv has %d rows", t.rows);
	snprintf(path, sizeof path, "%s/summary.json", mcdir);
	struct fy_document *doc = ssJsonRead_File(path);
	SST_CHECK(doc != NULL, "summary.json readable");
	if (!doc || t.rows != N_RUNS) return 1;
	struct fy_node *root = ssJsonRead_Root(doc);

	checkPercentiles(&t, root, "rel.final_distance[m]");
	checkPercentiles(&t, root, "upper.max_tipoff[rad/s]");

	/* sampled parameters in the scenario's units: the pitch rate was written in deg/s, the
	 * velocity in m/s */
	{
		struct fy_node *sm = ssJsonRead_Node(root, "/sampled"), *v = NULL;
		void *it = NULL;
		const char *key;
		int seen = 0;
		while ((key = ssJsonRead_NextKey(sm, &it, &v)) != NULL) {
			const char *unit = ssJsonRead_String(v, "/in_unit/unit");
			double si = NAN, shown = NAN;
			ssJsonRead_Number(v, "/mean", &si);
			ssJsonRead_Number(v, "/in_unit/mean", &shown);
			if (strstr(key, "rate")) {
				SST_CHECK(unit && !strcmp(unit, "deg/s"), "%s shown in deg/s, got %s", key, unit ? unit : "?");
				SST_NEAR(shown, si * 180 / M_PI, 1e-12 * fabs(si * 180 / M_PI), "rate mean in deg/s");
				seen++;
			} else if (strstr(key, "velocity")) {
				SST_CHECK(unit && !strcmp(unit, "m/s"), "%s shown in m/s, got %s", key, unit ? unit : "?");
				SST_CHECK(shown == si, "%s: m/s is SI", key);
				seen++;
			}
		}
		SST_CHECK(seen == 2, "two sampled parameters found, %d", seen);
	}

	/* margins by hand from the outcome columns */
	const double limDist = 3.5, limTip = 1.2 * M_PI / 180.0;
	int cIndex = col(&t, "index"), cDist = col(&t, "rel.final_distance[m]"), cTip = col(&t, "upper.max_tipoff[rad/s]");
	int cVal[3] = {col(&t, "value.distance[m]"), col(&t, "value.tipoff[rad/s]"), col(&t, "value.coning[rad]")};
	int cVerdict[3] = {col(&t, "req.distance"), col(&t, "req.tipoff"), col(&t, "req.coning")};
	double worst[2] = {HUGE_VAL, HUGE_VAL};
	long worstRun[2] = {-1, -1};
	int failing[N_RUNS][2], nFail = 0, nNa = 0;
	for (int i = 0; i < t.rows; ++i) {
		long idx = (long)num(&t, i, cIndex);
		double m[2] = {num(&t, i, cDist) - limDist, limTip - num(&t, i, cTip)};
		for (int q = 0; q < 2; ++q) {
			if (m[q] < worst[q]) {
				worst[q] = m[q];
				worstRun[q] = idx;
			}
			failing[i][q] = m[q] < 0;
			nFail += m[q] < 0;
			/* the verdict column says the same */
			SST_CHECK(!strcmp(t.cells[i][cVerdict[q]], m[q] < 0 ? "fail" : "pass"), "run %ld requirement %d verdict %s",
			          idx, q, t.cells[i][cVerdict[q]]);
		}
		SST_CHECK(num(&t, i, cVal[0]) == num(&t, i, cDist), "run %ld: value.distance is the final distance", idx);
		SST_CHECK(num(&t, i, cVal[1]) == num(&t, i, cTip), "run %ld: value.tipoff is the upper max tip-off", idx);
		SST_CHECK(isnan(num(&t, i, cVal[2])), "run %ld: no coning value (the stage does not spin)", idx);
		nNa += !strcmp(t.cells[i][cVerdict[2]], "n/a");
	}
	SST_CHECK(nNa == N_RUNS, "the coning requirement is n/a in every run (%d)", nNa);
	SST_CHECK(nFail > 0 && worst[0] < 0 && worst[1] < 0, "the campaign has failures of both requirements (%d)", nFail);
	struct fy_node *reqs = ssJsonRead_Node(root, "/requirements");
	static const char *const names[2] = {"distance", "tipoff"};
	for (int q = 0; q < 2; ++q) {
		struct fy_node *rq = ssJsonRead_Item(reqs, q);
		double wm = NAN, wr = NAN;
		ssJsonRead_Number(rq, "/worst_margin", &wm);
		ssJsonRead_Number(rq, "/worst_run", &wr);
		char what[128];
		snprintf(what, sizeof what, "%s: worst margin (SI)", names[q]);
		/* value - limit once rounded: exact up to one rounding of the limit's size */
		SST_NEAR(wm, worst[q], 1e-15 * (q ? limTip : limDist), what);
		SST_CHECK((long)wr == worstRun[q], "%s: worst run %g, by hand %ld", names[q], wr, worstRun[q]);
	}
	struct fy_node *rq = ssJsonRead_Item(reqs, 2);
	double naRuns = NAN, failures = NAN;
	ssJsonRead_Number(rq, "/not_applicable_runs", &naRuns);
	ssJsonRead_Number(rq, "/failures", &failures);
	SST_CHECK(naRuns == N_RUNS && failures == 0, "coning: %g n/a runs, %g failures", naRuns, failures);

	/* the failing-runs list: exactly the hand-computed set, in index order */
	struct fy_node *fr = ssJsonRead_Node(root, "/failing_runs");
	int listed = ssJsonRead_Count(fr);
	SST_CHECK(listed == nFail, "failing_runs lists %d violations, by hand %d", listed, nFail);
	int k = 0;
	for (int i = 0; i < t.rows && k < listed; ++i)
		for (int q = 0; q < 2; ++q) {
			if (!failing[i][q]) continue;
			struct fy_node *f = ssJsonRead_Item(fr, k++);
			double idx = NAN, value = NAN;
			ssJsonRead_Number(f, "/index", &idx);
			ssJsonRead_Number(f, "/value", &value);
			const char *rname = ssJsonRead_String(f, "/requirement");
			long want = (long)num(&t, i, cIndex);
			SST_CHECK((long)idx == want && rname && !strcmp(rname, names[q]), "failing run %d: %g %s, by hand %ld %s", k,
			          idx, rname ? rname : "?", want, names[q]);
			SST_CHECK(value == num(&t, i, cVal[q]), "failing run %ld: value %.17g, runs.csv %.17g", want, value,
			          num(&t, i, cVal[q]));
			/* replay: the run alone gives the same value bit for bit */
			char rdir[600], rsum[700];
			snprintf(rdir, sizeof rdir, "%s/replay_%ld", dir, want);
			snprintf(cmd, sizeof cmd, "%s run %s --sample %ld --seed 77 --runs %d -o %s --quiet 2>/dev/null", SS_TOOL,
			         scen, want, N_RUNS, rdir);
			int rrc = system(cmd);
			SST_CHECK(WIFEXITED(rrc) && WEXITSTATUS(rrc) == 1, "replay of run %ld exits 1 (not met), got %d", want, rrc);
			snprintf(rsum, sizeof rsum, "%s/summary.json", rdir);
			struct fy_document *rd = ssJsonRead_File(rsum);
			double rv = NAN;
			const char *pass = NULL;
			if (rd) {
				char p[64];
				snprintf(p, sizeof p, "/requirements/%d/value", q);
				ssJsonRead_Number(ssJsonRead_Root(rd), p, &rv);
				snprintf(p, sizeof p, "/requirements/%d/pass", q);
				pass = ssJsonRead_String(ssJsonRead_Root(rd), p);
			}
			SST_CHECK(rv == value, "replay of run %ld: %s = %.17g, campaign %.17g", want, names[q], rv, value);
			SST_CHECK(pass && !strcmp(pass, "false"), "replay of run %ld: %s not met", want, names[q]);
			ssJsonRead_Free(rd);
		}
	printf("%d failing (run, requirement) pairs replayed\n", k);
	ssJsonRead_Free(doc);

	/* envelope.csv's mean -+ 3 sd columns stay in the possible range: the upper tip-off rate
	 * |q|, uniform in [0, 2] deg/s, has mean - 3 sd < 0, written as 0; the upper bound and
	 * a signed quantity (the axial velocity) are not clamped. Exact: one max/min of the
	 * same doubles. */
	{
		snprintf(path, sizeof path, "%s/envelope.csv", mcdir);
		ssCsvTable env;
		char why[512];
		SST_CHECK(ssCsv_Read(path, &env, why, sizeof why) == 0, "envelope.csv: %s", why);
		int cm = ssCsv_Find(&env, "upper.tipoff.mean[rad/s]"), cs = ssCsv_Find(&env, "upper.tipoff.sd[rad/s]");
		int cl = ssCsv_Find(&env, "upper.tipoff.mean_minus_3sd[rad/s]"), ch = ssCsv_Find(&env, "upper.tipoff.mean_plus_3sd[rad/s]");
		int vm = ssCsv_Find(&env, "rel.axial_velocity.mean[m/s]"), vs = ssCsv_Find(&env, "rel.axial_velocity.sd[m/s]");
		int vl = ssCsv_Find(&env, "rel.axial_velocity.mean_minus_3sd[m/s]");
		SST_CHECK(cm >= 0 && cs >= 0 && cl >= 0 && ch >= 0 && vm >= 0 && vs >= 0 && vl >= 0,
		          "envelope.csv has the mean -+ 3 sd columns");
		int clamped = 0, bad = 0;
		for (int i = 0; cm >= 0 && cs >= 0 && cl >= 0 && ch >= 0 && vl >= 0 && i < env.rows; ++i) {
			double m = ssCsv_At(&env, i, cm), sd = ssCsv_At(&env, i, cs);
			double lo = m - 3 * sd, hi = m + 3 * sd;
			if (lo < 0) ++clamped;
			if (ssCsv_At(&env, i, cl) != (lo < 0 ? 0 : lo) || ssCsv_At(&env, i, ch) != hi) ++bad;
			double vlo = ssCsv_At(&env, i, vm) - 3 * ssCsv_At(&env, i, vs);
			if (ssCsv_At(&env, i, vl) != vlo) ++bad;
		}
		SST_CHECK(clamped > 0, "the case has a tip-off band below 0 (the check cannot fail otherwise)");
		SST_CHECK(bad == 0, "%d envelope rows with mean -+ 3 sd not max(., 0) / as computed", bad);
		ssCsv_Free(&env);
	}

	/* mc --sampling lhs on a scenario that says mc (the default): the replay hint on stdout
	 * and in report.md names the campaign's sampling, and the hint reproduces its worst run */
	{
		char lhsDir[520], out[8192] = "";
		snprintf(lhsDir, sizeof lhsDir, "%s/lhs", dir);
		snprintf(cmd, sizeof cmd, "%s mc %s -n %d --seed 77 --sampling LHS -j 2 -o %s 2>&1", SS_TOOL, scen, N_RUNS,
		         lhsDir);
		FILE *pp = popen(cmd, "r");
		size_t got = pp ? fread(out, 1, sizeof out - 1, pp) : 0;
		out[got] = 0;
		if (pp) pclose(pp);
		const char *hint = strstr(out, "replay one: stagesep run ");
		char line[1024] = "";
		if (hint) {
			hint += strlen("replay one: stagesep run ");
			snprintf(line, sizeof line, "%.*s", (int)strcspn(hint, "\n"), hint);
		}
		char want[700];
		snprintf(want, sizeof want, "%s --sample I --seed 77 --runs %d --sampling lhs", scen, N_RUNS);
		SST_CHECK(!strcmp(line, want), "the replay hint of an lhs campaign is '%s', expected '%s'", line, want);
		snprintf(path, sizeof path, "%s/summary.json", lhsDir);
		struct fy_document *ld = ssJsonRead_File(path);
		double wr = NAN, wv = NAN;
		if (ld) {
			ssJsonRead_Number(ssJsonRead_Root(ld), "/requirements/0/worst_run", &wr);
			ssJsonRead_Number(ssJsonRead_Root(ld), "/requirements/0/worst_value", &wv);
		}
		SST_CHECK(isfinite(wr) && isfinite(wv), "lhs campaign: worst run of the distance requirement");
		/* the hint with I = the worst run, and the same run without --sampling (plain mc
		 * sampling: another draw, so another value) */
		char *at = strstr(line, "--sample I");
		if (at && isfinite(wr)) {
			for (int withSampling = 1; withSampling >= 0; --withSampling) {
				char rdir[700], rsum[760], args[1024];
				snprintf(rdir, sizeof rdir, "%s/lhs_replay%d", dir, withSampling);
				snprintf(args, sizeof args, "%.*s--sample %ld%s", (int)(at - line), line, (long)wr,
				         at + strlen("--sample I"));
				if (!withSampling) *strstr(args, " --sampling lhs") = 0;
				snprintf(cmd, sizeof cmd, "%s run %s -o %s --quiet 2>/dev/null", SS_TOOL, args, rdir);
				int rrc = system(cmd);
				SST_CHECK(WIFEXITED(rrc) && WEXITSTATUS(rrc) <= 1, "replay '%s': %d", args, rrc);
				snprintf(rsum, sizeof rsum, "%s/summary.json", rdir);
				struct fy_document *rd = ssJsonRead_File(rsum);
				double rv = NAN;
				if (rd) ssJsonRead_Number(ssJsonRead_Root(rd), "/requirements/0/value", &rv);
				ssJsonRead_Free(rd);
				if (withSampling)
					SST_CHECK(rv == wv, "replay with --sampling lhs: distance %.17g, campaign %.17g", rv, wv);
				else
					SST_CHECK(rv != wv, "the replay without --sampling lhs also gives %.17g: the check cannot fail", rv);
			}
		}
		ssJsonRead_Free(ld);
		/* report.md (written by plot, here without gnuplot) says the sampling too */
		snprintf(cmd, sizeof cmd, "%s plot %s --scripts-only >/dev/null 2>&1", SS_TOOL, lhsDir);
		SST_CHECK(system(cmd) == 0, "plot --scripts-only of the lhs campaign");
		snprintf(path, sizeof path, "%s/report.md", lhsDir);
		FILE *rf = fopen(path, "r");
		char rep[65536] = "";
		size_t rn = rf ? fread(rep, 1, sizeof rep - 1, rf) : 0;
		rep[rn] = 0;
		if (rf) fclose(rf);
		SST_CHECK(strstr(rep, "--runs 40 --sampling lhs`") != NULL, "report.md's replay hint lacks --sampling lhs");
	}
	return sst_finish(sst_failures);
}
