/*
 * `stagesep plot` on synthetic result folders (a single run, a Monte Carlo campaign and a
 * comparison, written here with the documented columns): every expected figure is
 * produced as a valid PNG of the configured size that shows data, the scripts render again
 * on their own (render.sh, after the folder was moved), report.md carries the statistics
 * and verdicts, and a missing gnuplot gives a clear error.
 *
 * "Shows data": the PNG is decoded and its bluish pixels counted (every figure's first
 * series is drawn in a blue: #1f77b4 lines, #08306b envelope mean, #3182bd histogram
 * boxes; axes, grid and text are grey or black, requirement lines red/orange). A 2-px line
 * across a 1000-px plot has well over 1000 such pixels; the threshold, 300, is checked to
 * reject a frame without data (negative control rendered by the same terminal).
 */
#include <math.h>
#include <stdint.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mc/mc.h"
#include "pngcheck.h"
#include "sstmp.h"
#include "report/report.h"
#include "report/spawn.h"
#include "util/fsutil.h"

#include "sstcheck.h"

enum { MIN_DATA_PIXELS = 300, WIDTH = 1000, HEIGHT = 700 };

static void writeFile(const char *dir, const char *name, const char *text)
{
	char *p = ssPathJoin(dir, name);
	FILE *fp = fopen(p, "w");
	if (!fp) {
		fprintf(stderr, "cannot write %s\n", p);
		exit(1);
	}
	fputs(text, fp);
	fclose(fp);
	free(p);
}

static FILE *openFile(const char *dir, const char *name)
{
	char *p = ssPathJoin(dir, name);
	FILE *fp = fopen(p, "w");
	free(p);
	if (!fp) exit(1);
	return fp;
}

/* history.csv with the columns of docs/dev/BRIEF.md for bodies lower and upper, plus plugin
 * channels in N, N m and Pa. scale changes the motion (for the comparison folder). */
static void writeHistory(const char *dir, double scale)
{
	FILE *fp = openFile(dir, "history.csv");
	const char *bodies[2] = {"lower", "upper"};
	fprintf(fp, "time[s]");
	for (int b = 0; b < 2; ++b)
		fprintf(fp, ",%s.x[m],%s.y[m],%s.z[m],%s.phi[rad],%s.theta[rad],%s.psi[rad],%s.u[m/s],%s.v[m/s],%s.w[m/s],"
		            "%s.p[rad/s],%s.q[rad/s],%s.r[rad/s],%s.mass[kg],%s.tipoff[rad/s],%s.coning[rad]",
		        bodies[b], bodies[b], bodies[b], bodies[b], bodies[b], bodies[b], bodies[b], bodies[b], bodies[b],
		        bodies[b], bodies[b], bodies[b], bodies[b], bodies[b], bodies[b]);
	fprintf(fp, ",rel.dx[m],rel.dy[m],rel.dz[m],rel.distance[m],rel.axial[m],rel.dvx[m/s],rel.dvy[m/s],rel.dvz[m/s],"
	            "rel.speed[m/s],rel.axial_velocity[m/s],clearance[m],springs.force_1[N],springs.force_2[N],"
	            "springs.pm[N m],plume.pressure[Pa],rel.gap[m],rel.axis_angle[rad]\n");
	for (int i = 0; i <= 200; ++i) {
		double t = 0.01 * i;
		double v = scale * 0.75 * (1 - exp(-t / 0.05));
		double d = scale * 0.75 * (t - 0.05 * (1 - exp(-t / 0.05)));
		fprintf(fp, "%.10g", t);
		for (int b = 0; b < 2; ++b) {
			double sgn = b ? 1 : -0.25;
			double q = 0.004 * sin(6 * t + b) * scale, r = 0.003 * cos(5 * t) * scale, p = 6 * 3.14159265358979323846 * (1 - b);
			fprintf(fp, ",%.10g,0,0,%.10g,%.10g,%.10g,%.10g,0,0,%.10g,%.10g,%.10g,%d,%.10g,%.10g", sgn * d, p * t,
			        0.01 * sin(t), 0.02 * t, sgn * v, p, q, r, b ? 500 : 2000, sqrt(q * q + r * r),
			        atan(10 * sqrt(q * q + r * r) / (p + 1)));
		}
		double f = t < 0.1 ? 2e4 * (1 - t / 0.1) : 0;
		fprintf(fp, ",%.10g,0,0,%.10g,%.10g,%.10g,0,0,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", d * 1.25,
		        d * 1.25, d * 1.25, v * 1.25, v * 1.25, v * 1.25, 0.05 + d - 0.02 * sin(20 * t), f, 0.95 * f,
		        30 * f * 0.01, 1e5 * exp(-t / 0.2), 0.8 * d, 0.001 * t);
	}
	fclose(fp);
}

static void writeSummary(const char *dir, const char *name)
{
	char text[4096];
	snprintf(text, sizeof text,
	         "{\"stagesep_version\": \"0.1.0\", \"scenario\": {\"path\": \"%s.yaml\", \"name\": \"%s\", \"hash\": \"ab12\"},\n"
	         " \"plugins\": [{\"instance\": \"springs\", \"plugin\": \"spring\", \"version\": \"1.0.0\", \"file\": \"spring.so\"}],\n"
	         " \"status\": \"ok\", \"message\": \"\", \"t_final\": 2,\n"
	         " \"final\": {\"lower\": {\"x\": -0.3, \"y\": 0, \"z\": 0, \"phi\": 1, \"theta\": 0, \"psi\": 0, \"u\": -0.18,"
	         " \"v\": 0, \"w\": 3e-4, \"p\": 18.85, \"q\": 0.001, \"r\": 0.002},\n"
	         "   \"upper\": {\"x\": 1.2, \"y\": 2.3e-17, \"z\": 0, \"phi\": 0, \"theta\": 0, \"psi\": 0, \"u\": 0.75, \"v\": -4e-18,"
	         " \"w\": 0, \"p\": 0, \"q\": 0.003, \"r\": 0.001}},\n"
	         " \"extremes\": {\"lower\": {\"max_tipoff\": 0.005, \"t_max_tipoff\": 0.26, \"max_coning\": 0.0003,"
	         " \"t_max_coning\": 0.26}, \"upper\": {\"max_tipoff\": 0.0049, \"t_max_tipoff\": 1.3, \"max_coning\": 0.02,"
	         " \"t_max_coning\": 1.3}},\n"
	         " \"relative\": {\"final_distance\": 1.4, \"final_speed\": 0.94, \"final_axial_velocity\": 0.94,"
	         " \"separation_time\": 0.1},\n"
	         " \"clearance\": {\"min\": 0.0412, \"t_min\": 0.07, \"part_a\": \"skirt\", \"part_b\": \"nozzle\","
	         " \"point_a\": [0,0,0], \"point_b\": [0,0,0]},\n"
	         " \"contact\": null,\n"
	         " \"requirements\": [{\"name\": \"clear\", \"kind\": \"min_clearance\", \"limit\": 0.03, \"value\": 0.0412,"
	         " \"pass\": true}, {\"name\": \"tip\", \"kind\": \"max_tipoff_rate\", \"limit\": 0.00436,"
	         " \"body\": \"upper\", \"value\": 0.005, \"pass\": false}],\n"
	         " \"integrator\": {\"name\": \"dopri5\", \"steps\": 120, \"rejected\": 3, \"evaluations\": 800}}\n",
	         name, name);
	writeFile(dir, "summary.json", text);
}

/* runs.csv in mc/row.c's layout (a subset of the outcome columns) and envelope.csv in
 * mc/campaign.c's. 40 runs; run 7 did not finish, run 12 violates requirement "clear". */
static void writeMcFolder(const char *dir, double *meanDistance)
{
	FILE *fp = openFile(dir, "runs.csv");
	fprintf(fp, "index,status,bodies.lower.mass,mechanisms.springs.stiffness[2],lower.x[m],lower.max_tipoff[rad/s],"
	            "upper.max_tipoff[rad/s],upper.max_coning[rad],rel.final_distance[m],min_clearance[m],"
	            "t_min_clearance[s],contact[1],req.clear,message\n");
	double sum = 0;
	int n = 0;
	for (int i = 0; i < 40; ++i) {
		double u = (double)((i * 37) % 40) / 40.0;
		double dist = 1.4 + 0.02 * (u - 0.5);
		if (i == 7) {
			fprintf(fp, "7,failed,%.17g,%.17g,,,,,,,,,,\"integrator failure at t = 0.3 s\"\n", 2000 + u, 2e5);
			continue;
		}
		double clr = i == 12 ? 0.01 : 0.04 + 0.01 * u;
		fprintf(fp, "%d,ok,%.17g,%.17g,-0.3,%.17g,%.17g,%.17g,%.17g,%.17g,0.07,0,%s,\n", i, 2000 + u, 2e5 * (1 + 0.01 * u),
		        i == 12 ? 0.05 : 0.004 + 0.001 * u, 0.003 + 0.002 * u, 0.02 + 0.004 * u, dist, clr, i == 12 ? "fail" : "pass");
		sum += dist;
		++n;
	}
	*meanDistance = sum / n;
	fclose(fp);
	fp = openFile(dir, "envelope.csv");
	const char *q[5] = {"rel.distance", "upper.tipoff", "upper.coning", "clearance", "lower.tipoff"};
	const char *u[5] = {"[m]", "[rad/s]", "[rad]", "[m]", "[rad/s]"};
	fprintf(fp, "time[s],runs");
	for (int k = 0; k < 5; ++k)
		fprintf(fp, ",%s.mean%s,%s.sd%s,%s.min%s,%s.max%s", q[k], u[k], q[k], u[k], q[k], u[k], q[k], u[k]);
	fputc('\n', fp);
	for (int i = 0; i <= 100; ++i) {
		double t = 0.02 * i;
		double m[5] = {0.75 * t, 0.004 * (1 - exp(-t)), 0.02 * t, 0.05 + 0.3 * t, 0.003 * (1 - exp(-t))};
		double s[5] = {0.003 * t, 0.0003, 0.001 * t, 0.002, 0.0002};
		fprintf(fp, "%.10g,39", t);
		for (int k = 0; k < 5; ++k)
			fprintf(fp, ",%.10g,%.10g,%.10g,%.10g", m[k], s[k], m[k] - 2.5 * s[k], m[k] + 2.5 * s[k]);
		fputc('\n', fp);
	}
	fclose(fp);
	writeFile(dir, "summary.json",
	          "{\"stagesep_version\": \"0.1.0\", \"scenario\": {\"path\": \"mc.yaml\", \"name\": \"mcdemo\", \"hash\": \"cd34\"},"
	          " \"seed\": 42, \"runs\": 40, \"requirements\": [{\"name\": \"clear\", \"kind\": \"min_clearance\","
	          " \"limit\": 0.03}, {\"name\": \"tip\", \"kind\": \"max_tipoff_rate\", \"limit\": 0.0055,"
	          " \"body\": \"upper\"}],"
	          " \"outcomes\": {\"min_clearance[m]\": {\"percentiles\": {\"0.135\": 0.0105, \"99.865\": 0.04974}}},"
	          " \"sampled\": {\"mechanisms.springs.stiffness[2]\": {\"mean\": 201000, \"min\": 200000, \"max\": 201950,"
	          " \"in_unit\": {\"unit\": \"N/mm\", \"mean\": 201, \"min\": 200, \"max\": 201.95}}}}\n");
}

static int findFigure(const ssFigureList *f, const char *name)
{
	for (int i = 0; i < f->count; ++i)
		if (!strcmp(f->items[i].name, name)) return i;
	return -1;
}

static void checkPng(const char *dir, const char *name)
{
	char rel[256];
	snprintf(rel, sizeof rel, "figures/%s.png", name);
	char *p = ssPathJoin(dir, rel);
	PngInfo info;
	int rc = pngCheck(p, &info);
	CHECK(rc == 0, "%s: not a valid PNG: %s", p, info.why);
	CHECK(info.width == WIDTH && info.height == HEIGHT, "%s: %d x %d, expected %d x %d", p, info.width, info.height,
	      WIDTH, HEIGHT);
	if (info.decoded)
		CHECK(info.bluish >= MIN_DATA_PIXELS, "%s: %ld data-coloured pixels, expected >= %d (blank plot?)", p,
		      info.bluish, MIN_DATA_PIXELS);
	else
		fprintf(stderr, "note: %s: %s\n", p, info.why);
	/* the SVG copy too */
	snprintf(rel, sizeof rel, "figures/%s.svg", name);
	char *s = ssPathJoin(dir, rel);
	size_t size = 0;
	char *text = ssReadFile(s, &size);
	CHECK(text && strstr(text, "<svg") && strstr(text, "</svg>"), "%s: no SVG document", s);
	free(text);
	free(s);
	free(p);
}

static void expectFigures(const char *dir, const ssFigureList *figs, const char *const *names, int n)
{
	for (int i = 0; i < n; ++i) {
		int k = findFigure(figs, names[i]);
		CHECK(k >= 0, "%s: figure %s not produced", dir, names[i]);
		if (k >= 0) CHECK(figs->items[k].rendered, "%s: figure %s not rendered", dir, names[i]);
	}
	for (int i = 0; i < figs->count; ++i) checkPng(dir, figs->items[i].name);
}

static int contains(const char *dir, const char *file, const char *needle)
{
	char *p = ssPathJoin(dir, file);
	size_t sz = 0;
	char *t = ssReadFile(p, &sz);
	free(p);
	int ok = t && strstr(t, needle) != NULL;
	free(t);
	return ok;
}

int main(void)
{
	char *gp = ssSpawn_Which("gnuplot");
	if (!gp) {
		fprintf(stderr, "gnuplot is not installed (Debian: gnuplot-nox): skipped\n");
		return 77;
	}
	free(gp);
	const char *base = sst_mkdtemp("plot_");
	ssPlotOptions opt = ssDefaultPlotOptions();
	opt.width = WIDTH;
	opt.height = HEIGHT;

	/* --- negative control: the data-pixel count rejects an empty frame -------------- */
	{
		char *blank = ssPathJoin(base, "blank.gp");
		FILE *fp = fopen(blank, "w");
		fprintf(fp, "set terminal pngcairo size %d,%d noenhanced font \"sans,11\"\nset output \"blank.png\"\n"
		            "set grid\nset xlabel \"time (s)\"\nset ylabel \"value\"\nset key outside right top box opaque\n"
		            "set xrange [0:1]\nset yrange [0:1]\nplot 5 lw 2 lc rgb \"#1f77b4\" title \"outside\"\n",
		        WIDTH, HEIGHT);
		fclose(fp);
		const char *argv[] = {"gnuplot", "blank.gp", NULL};
		ssSpawnOptions so = {base, NULL, NULL, 60};
		char why[256];
		CHECK(ssSpawn_Run(argv, &so, why, sizeof why) == 0, "blank control: %s", why);
		char *png = ssPathJoin(base, "blank.png");
		PngInfo info;
		CHECK(pngCheck(png, &info) == 0, "blank control: %s", info.why);
		if (info.decoded)
			CHECK(info.bluish < MIN_DATA_PIXELS, "blank control has %ld data pixels: the check cannot tell", info.bluish);
		free(png);
		free(blank);
	}

	/* --- a single run ---------------------------------------------------------------- */
	char *run = ssPathJoin(base, "run");
	ssMkdirP(run);
	writeHistory(run, 1.0);
	writeSummary(run, "springdemo");
	CHECK(ssResult_Detect(run) == SS_RESULT_SINGLE, "single run folder not detected");
	ssDiag diag;
	ssDiag_Init(&diag);
	ssFigureList figs = {0};
	int st = ssReport_Make(run, &opt, &figs, &diag);
	ssDiag_Print(&diag, stderr);
	CHECK(st == SS_REPORT_OK, "plot of the run folder: status %d", st);
	static const char *const single[] = {"relative_distance", "relative_velocity", "tipoff", "coning",
	                                     "rates_lower", "rates_upper", "attitude_upper", "forces",
	                                     "moments", "channels_Pa", "clearance", "interface_gap", "relative_attitude"};
	expectFigures(run, &figs, single, (int)(sizeof single / sizeof *single));
	/* units on the axes, in the paper's units */
	CHECK(contains(run, "figures/tipoff.gp", "tip-off rate (deg/s)") && contains(run, "figures/tipoff.gp", "*180/pi"),
	      "tip-off not in deg/s");
	CHECK(contains(run, "figures/coning.gp", "coning angle (deg)"), "coning not in deg");
	CHECK(contains(run, "figures/clearance.gp", "clearance (cm)") && contains(run, "figures/clearance.gp", "*100"),
	      "clearance not in cm");
	CHECK(contains(run, "figures/relative_distance.gp", "time (s)"), "no time axis label");
	/* the requirement lines come from summary.json: 3 cm clearance, 0.00436 rad/s = 0.2498 deg/s */
	CHECK(contains(run, "figures/clearance.gp", "3 with lines lw 2 dt 2") &&
	          contains(run, "figures/clearance.gp", "requirement: clearance >= 3 cm"),
	      "no clearance requirement line");
	/* the tip-off requirement is on upper: named so on the figure of both stages */
	CHECK(contains(run, "figures/tipoff.gp", "requirement on upper: tip-off <= 0.2498 deg/s"),
	      "no tip-off requirement line for upper");
	/* the clearance figure has a panel zoomed on the limit: 3 cm, minimum 4.12 cm */
	CHECK(contains(run, "figures/clearance.gp", "zoomed on the requirement"), "no zoomed clearance panel");
	/* the forces of the synthetic springs last 0.1 s of 2 s: a pulse panel of their own */
	CHECK(contains(run, "figures/forces.gp", "the brief pulses on their own time scale"), "no pulse panel");
	/* roll on its own panel */
	CHECK(contains(run, "figures/attitude_lower.gp", "set title \"roll\"") &&
	          contains(run, "figures/attitude_lower.gp", "set title \"pitch and yaw\""),
	      "roll not on its own panel");
	/* report.md: what was run, the results, the verdicts, the figures */
	CHECK(contains(run, "report.md", "springdemo") && contains(run, "report.md", "dopri5"), "report: what was run");
	CHECK(contains(run, "report.md", "| minimum clearance (at t = 0.07 s, skirt / nozzle) | 4.12 | cm |"),
	      "report: clearance row");
	CHECK(contains(run, "report.md", "| tip | max_tipoff_rate |") && contains(run, "report.md", "**NOT MET**"),
	      "report: verdicts");
	CHECK(contains(run, "report.md", "![Coning angle per stage](figures/coning.png)"), "report: figures");
	/* final state: a value zero to round-off (below 1e-9 of the largest of its kind: y =
	 * 2.3e-17 m next to x = 1.2 m, v = -4e-18 m/s next to u = 0.75 m/s) prints as 0; a
	 * small real one (w = 3e-4 m/s) keeps its digits */
	CHECK(contains(run, "report.md", "| y (m) | 0 | 0 |") && contains(run, "report.md", "| v (m/s) | 0 | 0 |") &&
	          contains(run, "report.md", "| w (m/s) | 0.0003 | 0 |"),
	      "report: final state values zero to round-off print as 0, small real ones keep their digits");
	/* figures read a reduced copy of the data, and say how to read the full table */
	CHECK(contains(run, "figures/tipoff.gp", "d0 = \"tipoff.d0.csv\"") &&
	          contains(run, "figures/tipoff.gp", "set d0 = \"../history.csv\" to read every row"),
	      "tip-off figure does not read its reduced data");
	size_t nfig = (size_t)figs.count;

	/* the scripts render again on their own, after the folder moved: delete the PNGs,
	 * run render.sh in the moved folder */
	char *moved = ssPathJoin(base, "run_moved");
	CHECK(rename(run, moved) == 0, "rename");
	for (int i = 0; i < figs.count; ++i) {
		char rel[256];
		snprintf(rel, sizeof rel, "figures/%s.png", figs.items[i].name);
		char *p = ssPathJoin(moved, rel);
		unlink(p);
		free(p);
	}
	{
		char *fd = ssPathJoin(moved, "figures");
		const char *argv[] = {"sh", "render.sh", NULL};
		ssSpawnOptions so = {fd, NULL, NULL, 300};
		char why[256];
		int rc = ssSpawn_Run(argv, &so, why, sizeof why);
		CHECK(rc == 0, "render.sh: %s", why);
		/* and one script alone with gnuplot */
		const char *argv2[] = {"gnuplot", "coning.gp", NULL};
		rc = ssSpawn_Run(argv2, &so, why, sizeof why);
		CHECK(rc == 0, "gnuplot coning.gp: %s", why);
		free(fd);
	}
	for (int i = 0; i < figs.count; ++i) checkPng(moved, figs.items[i].name);
	ssFigureList_Free(&figs);
	ssDiag_Free(&diag);

	/* --- gnuplot missing: a clear error, scripts and report still written --------------- */
	{
		ssDiag d;
		ssDiag_Init(&d);
		ssPlotOptions o2 = opt;
		o2.gnuplot = "/nonexistent/gnuplot";
		ssFigureList f2 = {0};
		st = ssReport_Make(moved, &o2, &f2, &d);
		CHECK(st == SS_REPORT_NO_GNUPLOT, "missing gnuplot: status %d", st);
		int said = 0;
		for (int i = 0; i < d.count; ++i) said |= strstr(d.items[i].message, "gnuplot-nox") != NULL;
		CHECK(said, "missing gnuplot: the message does not say what to install");
		CHECK((size_t)f2.count == nfig, "missing gnuplot: %d scripts, expected %zu", f2.count, nfig);
		CHECK(contains(moved, "report.md", "No figures were rendered"), "report without figures");
		ssFigureList_Free(&f2);
		ssDiag_Free(&d);
	}

	/* --- one gnuplot process per share of the figures; a failing script is found ------ */
	{
		/* a gnuplot that logs each start and refuses coning.gp (as gnuplot refuses a broken
		 * script: a message, exit 1, the scripts after it in the same process not drawn) */
		char *real = ssSpawn_Which("gnuplot");
		char *fake = ssPathJoin(base, "fakegnuplot.sh");
		char *absBase = realpath(base, NULL); /* the script runs in figures/ */
		char *calls = ssPathJoin(absBase, "fakegnuplot.calls");
		free(absBase);
		FILE *fp = fopen(fake, "w");
		fprintf(fp, "#!/bin/sh\necho $# >> '%s'\nfor f in \"$@\"; do\n"
		            "  case \"$f\" in coning.gp) echo \"coning.gp, line 3: deliberate failure\" >&2; exit 1;; esac\n"
		            "  '%s' \"$f\" || exit 1\ndone\n",
		        calls, real);
		fclose(fp);
		chmod(fake, 0755);
		ssDiag d;
		ssDiag_Init(&d);
		ssPlotOptions o2 = opt;
		o2.gnuplot = fake;
		o2.jobs = 2;
		ssFigureList f2 = {0};
		st = ssReport_Make(moved, &o2, &f2, &d);
		CHECK(st != SS_REPORT_OK, "a failing script: status %d (OK)", st);
		int named = 0, others = 1;
		for (int i = 0; i < d.count; ++i)
			named |= strstr(d.items[i].message, "coning.gp") != NULL && strstr(d.items[i].message, "deliberate") != NULL;
		CHECK(named, "the failing script is not named with gnuplot's complaint");
		for (int i = 0; i < f2.count; ++i) {
			int isConing = strcmp(f2.items[i].name, "coning") == 0;
			if (isConing) CHECK(!f2.items[i].rendered, "coning counted rendered");
			else others &= f2.items[i].rendered;
		}
		CHECK(others, "a failing script stopped other figures from rendering");
		/* starts: 2 shares of the 13 figures, then the failed share one by one (6 or 7) */
		size_t sz = 0;
		char *txt = ssReadFile(calls, &sz);
		int starts = 0, firstTwoShared = 1;
		for (char *s = txt; s && *s; s = strchr(s, '\n') ? strchr(s, '\n') + 1 : s + strlen(s)) {
			if (starts < 2) firstTwoShared &= atoi(s) > 1;
			++starts;
		}
		CHECK(firstTwoShared && starts >= 2 + f2.count / 2 && starts <= 2 + (f2.count + 1) / 2,
		      "gnuplot started %d times for %d figures (expected 2 shares then one failed share figure by figure)",
		      starts, f2.count);
		free(txt);
		ssFigureList_Free(&f2);
		ssDiag_Free(&d);
		free(real);
		free(fake);
		free(calls);
	}

	/* --- a Monte Carlo campaign -------------------------------------------------------- */
	char *mc = ssPathJoin(base, "mc");
	ssMkdirP(mc);
	double meanDist = 0;
	writeMcFolder(mc, &meanDist);
	CHECK(ssResult_Detect(mc) == SS_RESULT_MC, "campaign folder not detected");
	ssDiag_Init(&diag);
	st = ssReport_Make(mc, &opt, &figs, &diag);
	ssDiag_Print(&diag, stderr);
	CHECK(st == SS_REPORT_OK, "plot of the campaign folder: status %d", st);
	static const char *const mcFigs[] = {"envelope_rel_distance", "envelope_upper_tipoff", "envelope_upper_coning",
	                                     "envelope_clearance", "hist_min_clearance", "hist_upper_max_tipoff",
	                                     "hist_lower_max_tipoff", "hist_upper_max_coning"};
	expectFigures(mc, &figs, mcFigs, (int)(sizeof mcFigs / sizeof *mcFigs));
	CHECK(contains(mc, "figures/hist_min_clearance.gp", "set arrow from first 3, graph 0"),
	      "histogram without the requirement line");
	/* a requirement line only on the figures of its body: "tip" is on upper (0.0055 rad/s
	 * = 0.3151 deg/s); lower's envelope and histogram have none */
	CHECK(contains(mc, "figures/envelope_upper_tipoff.gp", "requirement on upper: <= 0.3151 deg/s"),
	      "upper's tip-off envelope lacks its requirement");
	CHECK(!contains(mc, "figures/envelope_lower_tipoff.gp", "requirement") &&
	          !contains(mc, "figures/envelope_lower_tipoff.gp", "0.3151"),
	      "lower's tip-off envelope shows upper's requirement");
	CHECK(contains(mc, "figures/hist_upper_max_tipoff.gp", "limit 0.3151 deg/s"), "upper's histogram lacks the limit");
	CHECK(!contains(mc, "figures/hist_lower_max_tipoff.gp", "limit") &&
	          !contains(mc, "figures/hist_lower_max_tipoff.gp", "0.3151"),
	      "lower's histogram shows upper's limit");
	/* histogram bins: an edge at the limit (3 cm), the one run below it (run 12, 1 cm)
	 * counted and drawn apart in red */
	{
		char *hp = ssPathJoin(mc, "figures/hist_min_clearance.gp");
		size_t sz = 0;
		char *txt = ssReadFile(hp, &sz);
		double origin = NAN, w = NAN;
		const char *o = txt ? strstr(txt, "origin = ") : NULL, *wp = txt ? strstr(txt, "\n  w = ") : NULL;
		if (o) origin = strtod(o + 9, NULL);
		if (wp) w = strtod(wp + 7, NULL);
		CHECK(origin == 3.0, "histogram bin origin %g, expected the limit 3 cm", origin);
		CHECK(w > 0 && w < 1.0, "bin width %g cm: the runs span 4..5 cm", w);
		CHECK(txt && strstr(txt, "1 runs fail it") && strstr(txt, "38 runs meet"), "failing runs not told apart");
		CHECK(txt && strstr(txt, "(v < L ? 1 : 0) smooth frequency") && strstr(txt, "#d62728"), "failing runs not drawn red");
		/* the histogram's data are the 39 finished runs and no undefined value (one would
		 * split gnuplot's frequency sums into pieces drawn over each other) */
		char *dp = ssPathJoin(mc, "figures/hist_min_clearance.d0.csv");
		char *dt = ssReadFile(dp, &sz);
		int lines = 0;
		for (const char *c = dt; c && *c; ++c) lines += *c == '\n';
		CHECK(dt && !strstr(dt, "NaN") && lines == 40, "histogram data: %d lines (header + 39 runs expected)%s", lines,
		      dt && strstr(dt, "NaN") ? ", with NaN" : "");
		/* the vertical lines (limit, percentiles) cross every height, so no corner is free
		 * for the key: the y range grows above the bars, and each line ends under the
		 * opaque key instead of running under it (its top hidden). The key's height is
		 * gnuplot's, not known here; its bottom is above the bars, so a line ending at
		 * graph G must end above the tallest bar (G > bars' top / y range) and below 1. */
		{
			double ymax = NAN;
			const char *yr = txt ? strstr(txt, "set yrange [") : NULL;
			if (yr) ymax = strtod(strchr(yr, ':') + 1, NULL);
			long tallest = 0, bins[64] = {0};
			for (const char *c = dt ? strchr(dt, '\n') : NULL; c && c[1]; c = strchr(c + 1, '\n')) {
				double v = strtod(c + 1, NULL) * 100; /* cm */
				long k = (long)floor((v - origin) / w);
				if (k >= -32 && k < 32 && ++bins[k + 32] > tallest) tallest = bins[k + 32];
			}
			int arrows = 0, ok = 1;
			for (const char *a = txt ? strstr(txt, "set arrow from first") : NULL; a; a = strstr(a + 1, "set arrow from first")) {
				const char *g = strstr(a, " to first ");
				g = g ? strstr(g, "graph ") : NULL;
				double top = g ? strtod(g + 6, NULL) : NAN;
				ok &= top < 1 && top * ymax > (double)tallest;
				++arrows;
			}
			CHECK(arrows >= 3 && ok && contains(mc, "figures/hist_min_clearance.gp", "set key inside top"),
			      "histogram: %d vertical lines, each ending under the key above the %ld-run bar (y range to %g): %s",
			      arrows, tallest, ymax, ok ? "yes" : "no");
		}
		free(dt);
		free(dp);
		free(txt);
		free(hp);
	}
	/* scatter plots of the outcomes with a requirement against their sampled inputs */
	CHECK(findFigure(&figs, "scatter_min_clearance") >= 0 && findFigure(&figs, "scatter_upper_max_tipoff") >= 0 &&
	          findFigure(&figs, "scatter_min_clearance_time") >= 0,
	      "scatter figures missing");
	CHECK(findFigure(&figs, "scatter_lower_max_tipoff") < 0, "a scatter figure for an outcome without requirement");
	/* a sampled input on the scenario's unit (summary.json's in_unit: N/mm), not SI */
	CHECK(contains(mc, "figures/scatter_min_clearance.gp", "mechanisms.springs.stiffness[2] (N/mm)") &&
	          contains(mc, "figures/scatter_min_clearance.gp", "column(\"mechanisms.springs.stiffness[2]\")*0.001"),
	      "scatter x axis not in the scenario's unit N/mm");
	CHECK(contains(mc, "figures/scatter_min_clearance.gp", "bodies.lower.mass (SI)"),
	      "an input summary.json gives no unit for is not labelled SI");
	/* Table 3 statistics: the mean of rel.final_distance over the 39 finished runs */
	char needle[256];
	snprintf(needle, sizeof needle, "| relative distance at the end (m) | ");
	CHECK(contains(mc, "report.md", needle), "report: no distance statistics row");
	/* Table 3's mean - 3 sigma of a magnitude: run 12's lower tip-off rate of 0.05 rad/s
	 * among 0.004-0.005 gives a mean of 0.0056 and a sigma of 0.0072 rad/s, so mean - 3
	 * sigma < 0, marked as no bound; upper's coning (0.02-0.024 rad) keeps a plain number */
	CHECK(contains(mc, "report.md", "(< 0: no bound) |"), "report: a negative mean - 3 sigma of a tip-off rate unmarked");
	{
		char *rp = ssPathJoin(mc, "report.md");
		size_t sz = 0;
		char *txt = ssReadFile(rp, &sz);
		const char *up = txt ? strstr(txt, "### upper") : NULL;
		const char *row = up ? strstr(up, "| maximum coning angle (deg) | ") : NULL;
		const char *eol = row ? strchr(row, '\n') : NULL;
		const char *mark = row ? strstr(row, "no bound") : NULL;
		CHECK(row && eol && (!mark || mark > eol),
		      "report: upper's coning row marked though its mean - 3 sigma is positive");
		free(txt);
		free(rp);
	}
	snprintf(needle, sizeof needle, "| %.6g |", meanDist);
	CHECK(contains(mc, "report.md", needle), "report: mean distance %s missing", needle);
	/* failures: run 7 (did not finish) and run 12 (clearance) = 2 of 40, Clopper-Pearson */
	double lo, hi;
	ssMc_ClopperPearson(2, 40, 0.95, &lo, &hi);
	snprintf(needle, sizeof needle, "| any failure | 2 / 40 | 0.05 | [%.6g, %.6g] |", lo, hi);
	CHECK(contains(mc, "report.md", needle), "report: failure probability row '%s' missing", needle);
	snprintf(needle, sizeof needle, "| requirement clear | 2 / 40 |");
	CHECK(contains(mc, "report.md", needle), "report: requirement row missing");
	CHECK(contains(mc, "report.md", "`mechanisms.springs.stiffness[2]`"), "report: sampled parameters");
	ssFigureList_Free(&figs);
	ssDiag_Free(&diag);

	/* --- interrupted campaigns: the figures and report say how many runs they used ---- */
	{
		/* stopped before summary.json: the count asked for is in the resume checkpoint */
		char *intr = ssPathJoin(base, "intr");
		ssMkdirP(intr);
		double md = 0;
		writeMcFolder(intr, &md);
		char *sp = ssPathJoin(intr, "summary.json");
		unlink(sp);
		free(sp);
		FILE *fp = openFile(intr, ".envelope.ckpt");
		unsigned char head[64] = "SSMCENV2";
		int64_t seed = 42, runs = 1000;
		memcpy(head + 8, &seed, 8);
		memcpy(head + 16, &runs, 8);
		fwrite(head, 1, sizeof head, fp);
		fclose(fp);
		ssFigureList f3 = {0};
		ssDiag_Init(&diag);
		st = ssReport_Make(intr, &opt, &f3, &diag);
		ssDiag_Print(&diag, stderr);
		CHECK(st == SS_REPORT_OK, "plot of an interrupted campaign: status %d", st);
		CHECK(contains(intr, "figures/hist_min_clearance.gp", "(40 of 1000 runs, interrupted)"),
		      "histogram title does not say 40 of 1000 runs, interrupted");
		CHECK(contains(intr, "report.md", "40 of 1000 runs, interrupted") && !contains(intr, "report.md", "campaign of ?"),
		      "report.md does not say 40 of 1000 runs, interrupted");
		ssFigureList_Free(&f3);
		ssDiag_Free(&diag);
		/* a summary.json that says so */
		writeFile(intr, "summary.json",
		          "{\"scenario\": {\"name\": \"mcdemo\"}, \"campaign\": {\"runs\": 1000}, \"runs\": {\"total\": 412},"
		          " \"status\": \"interrupted\"}\n");
		ssDiag_Init(&diag);
		st = ssReport_Make(intr, &opt, &f3, &diag);
		CHECK(contains(intr, "figures/hist_min_clearance.gp", "(412 of 1000 runs, interrupted)") &&
		          contains(intr, "report.md", "412 of 1000 runs, interrupted"),
		      "interrupted campaign with summary.json: runs not told");
		ssFigureList_Free(&f3);
		ssDiag_Free(&diag);
		free(intr);
	}

	/* --- a comparison folder --------------------------------------------------------- */
	char *cmp = ssPathJoin(base, "cmp");
	char *ca = ssPathJoin(cmp, "springs"), *cb = ssPathJoin(cmp, "pyro");
	ssMkdirP(ca);
	ssMkdirP(cb);
	writeHistory(ca, 1.0);
	writeHistory(cb, 1.6);
	writeFile(cmp, "compare.csv", "scenario,folder,path,status\nsprings,springs,a.yaml,ok\npyro,pyro,b.yaml,ok\n");
	writeFile(cmp, "compare.md", "# stagesep comparison\n\nsynthetic\n");
	CHECK(ssResult_Detect(cmp) == SS_RESULT_COMPARE, "compare folder not detected");
	ssDiag_Init(&diag);
	st = ssReport_Make(cmp, &opt, &figs, &diag);
	ssDiag_Print(&diag, stderr);
	CHECK(st == SS_REPORT_OK, "plot of the compare folder: status %d", st);
	static const char *const cmpFigs[] = {"compare_distance", "compare_velocity", "compare_tipoff", "compare_coning",
	                                      "compare_clearance"};
	expectFigures(cmp, &figs, cmpFigs, (int)(sizeof cmpFigs / sizeof *cmpFigs));
	CHECK(contains(cmp, "figures/compare_distance.gp", "\"../springs/history.csv\"") &&
	          contains(cmp, "figures/compare_distance.gp", "\"../pyro/history.csv\""),
	      "comparison figures do not overlay both scenarios");
	CHECK(contains(cmp, "report.md", "synthetic"), "compare report lacks compare.md");
	ssFigureList_Free(&figs);
	ssDiag_Free(&diag);

	/* --- not a result folder ----------------------------------------------------------- */
	ssDiag_Init(&diag);
	st = ssReport_Make(base, &opt, NULL, &diag);
	CHECK(st == SS_REPORT_NOT_RESULT, "an empty folder: status %d", st);
	ssDiag_Free(&diag);

	free(run);
	free(moved);
	free(mc);
	free(cmp);
	free(ca);
	free(cb);
	printf("%d failed\n", failures);
	return sst_finish(failures);
}
