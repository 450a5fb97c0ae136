/*
 * plot, report and compare with three bodies and several pairs (issue 15): a small scenario
 * of three spheres in free flight (the closed forms of tests/results/test_pairs.c: pair A-B
 * comes within 0.7 m at t = 2 s, A-C and B-C only recede), a requirement on pair A-B, two
 * relative pairs. Run, a 4-run campaign and a comparison of two variants go through
 * `stagesep plot --scripts-only` (rendering is report_plot's subject), and the gnuplot
 * scripts and report.md must name each pair:
 *   - single run: the clearance figure has a curve per pair (A-B, A-C, B-C) and the pair
 *     requirement's line, the relative distance figure a curve for the second pair (A-C),
 *     and no per-pair clearance column is mistaken for a plugin channel (no channels_m);
 *   - campaign: an envelope figure per pair (envelope_clearance_A-B ...) titled with its
 *     pair, the second relative pair's envelope, a histogram of each pair's minimum;
 *   - compare: the table has every stage (A, B, C) and the minimum clearance, each pair's
 *     minimum, and a pair requirement's margins (nominal, worst run) from that pair's
 *     clearance against the closed form; a clearance figure per pair;
 *   - two pair requirements of one limit share one line naming both; coinciding curves
 *     (every body's zero tip-off rate) are dashed over the first and say so;
 *   - the requirement lines of stdout and report.md name the pair.
 *   - report.md of the run and of the campaign list each pair's minimum.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sstest.h"

#define SCEN \
	"name: %s\n" \
	"time: {end: 4 s, output_step: 0.1 s}\n" \
	"integrator: {plugin: dopri5, rtol: 1e-10, atol: 1e-12}\n" \
	"bodies:\n" \
	"  - name: A\n" \
	"    mass: {nominal: 100 kg, tol: 1 %%}\n" \
	"    inertia: {Ix: 10 kg m^2, Iy: 10 kg m^2, Iz: 10 kg m^2}\n" \
	"    initial: {position: [0 m, 0 m, 0 m], velocity: [0 m/s, 0 m/s, 0 m/s]}\n" \
	"    geometry: [{name: ball, shape: sphere, radius: 0.5 m}]\n" \
	"  - name: B\n" \
	"    mass: 100 kg\n" \
	"    inertia: {Ix: 10 kg m^2, Iy: 10 kg m^2, Iz: 10 kg m^2}\n" \
	"    initial: {position: [-2 m, %s, 0 m], velocity: [1 m/s, 0 m/s, 0 m/s]}\n" \
	"    geometry: [{name: ball, shape: sphere, radius: 0.3 m}]\n" \
	"  - name: C\n" \
	"    mass: 100 kg\n" \
	"    inertia: {Ix: 10 kg m^2, Iy: 10 kg m^2, Iz: 10 kg m^2}\n" \
	"    initial: {position: [0 m, -3 m, 0 m], velocity: [0 m/s, -0.5 m/s, 0 m/s]}\n" \
	"    geometry: [{name: ball, shape: sphere, radius: 0.2 m}]\n" \
	"relative: [[A, B], [A, C]]\n" \
	"requirements:\n" \
	"  - {name: ab, min_clearance: 60 cm, pair: [A, B]}\n" \
	"  - {name: bc, min_clearance: 60 cm, pair: [B, C]}\n" \
	"  - {name: tip, max_tipoff_rate: 1 deg/s}\n" \
	"monte_carlo: {runs: 4, seed: 3}\n"

/* the whole text of file dir/name (a new string; "" when missing) */
static char *slurp(const char *dir, const char *name)
{
	char path[4096];
	snprintf(path, sizeof path, "%s/%s", dir, name);
	FILE *fp = fopen(path, "rb");
	if (!fp) return strdup("");
	fseek(fp, 0, SEEK_END);
	long n = ftell(fp);
	fseek(fp, 0, SEEK_SET);
	char *s = malloc((size_t)n + 1);
	size_t got = s ? fread(s, 1, (size_t)n, fp) : 0;
	fclose(fp);
	if (!s) exit(1);
	s[got] = 0;
	return s;
}

static int exists(const char *dir, const char *name)
{
	char path[4096];
	snprintf(path, sizeof path, "%s/%s", dir, name);
	FILE *fp = fopen(path, "rb");
	if (fp) fclose(fp);
	return fp != NULL;
}

static void expectIn(const char *dir, const char *file, const char *want, const char *what)
{
	char *text = slurp(dir, file);
	char msg[9000];
	snprintf(msg, sizeof msg, "%s: %s/%s has '%s'", what, dir, file, want);
	sst_check(strstr(text, want) != NULL, msg, NULL);
	free(text);
}

int main(void)
{
	const char *dir = sst_mkdtemp("nbody_");
	char path[4096], args[8192], *out = NULL;
	char scen[4096];
	snprintf(scen, sizeof scen, SCEN, "three", "1.5 m");
	snprintf(path, sizeof path, "%s/three.yaml", dir);
	sst_writeText(path, scen);
	snprintf(scen, sizeof scen, SCEN, "three_wide", "2.5 m");
	snprintf(path, sizeof path, "%s/three_wide.yaml", dir);
	sst_writeText(path, scen);

	/* a single run */
	snprintf(args, sizeof args, "run '%s/three.yaml' -q -o '%s/run'", dir, dir);
	int rc = sst_runTool(120, args, &out);
	sst_check(rc == 0, "run of the three-body scenario", out);
	free(out);
	snprintf(args, sizeof args, "plot '%s/run' --scripts-only", dir);
	rc = sst_runTool(120, args, &out);
	sst_check(rc == 0, "plot --scripts-only of the run", out);
	free(out);
	char figs[4096];
	snprintf(figs, sizeof figs, "%s/run/figures", dir);
	static const char *const pairs[3] = {"A-B", "A-C", "B-C"};
	for (int k = 0; k < 3; ++k) {
		char want[64];
		snprintf(want, sizeof want, "title \"%s\"", pairs[k]);
		expectIn(figs, "clearance.gp", want, "run: the clearance figure has a curve per pair");
	}
	/* two pair requirements of one limit: one line that names both (two lines drawn on one
	 * another would show one colour and hide the other's name) */
	expectIn(figs, "clearance.gp", "requirements ab, bc: clearance A-B, B-C >= 60 cm", "run: the pair requirements' line");
	/* no body rotates: every tip-off curve is zero, the later ones dashed over the first */
	expectIn(figs, "tipoff.gp", "dt 2 title \"B (same curve as A)\"", "run: a coinciding curve is dashed and says so");
	expectIn(figs, "tipoff.gp", "dt 2 title \"C (same curve as A)\"", "run: a coinciding curve is dashed and says so");
	/* the requirement line of stdout and report.md names its pair; B-C's minimum is at t = 0
	 * (d/dt |B - C|^2 = 2.5 t + 0.5 > 0): sqrt(2^2 + 4.5^2) - 0.3 - 0.2 = 4.4244 m */
	snprintf(args, sizeof args, "run '%s/three.yaml' -o '%s/run_stdout'", dir, dir);
	rc = sst_runTool(120, args, &out);
	sst_check(rc == 0 && strstr(out, "bc: clearance B-C 442.4 cm, limit 60 cm, margin 382.4 cm: met") != NULL,
	          "run: the pair requirement's line names its pair, in cm", out);
	free(out);
	expectIn(dir, "run/report.md", "| bc | min_clearance B-C | 60 |", "run: report.md names the requirement's pair");
	expectIn(dir, "run/report.md", "| maximum coning angle, A | not applicable: does not spin | |",
	         "run: report.md says a stage that does not spin has no coning angle");
	expectIn(figs, "relative_distance.gp", "CG distance A-C", "run: the second relative pair's distance");
	expectIn(figs, "relative_distance.gp", "title \"CG distance A-B\"", "run: the first relative pair named too");
	expectIn(figs, "relative_velocity.gp", "Relative velocity in separation, A-B", "run: the first pair's velocity figure");
	sst_check(!exists(figs, "channels_m.gp"), "run: no per-pair clearance taken for a plugin channel", NULL);
	for (int k = 0; k < 3; ++k) {
		char want[96];
		snprintf(want, sizeof want, "minimum clearance of %s", pairs[k]);
		expectIn(dir, "run/report.md", want, "run: report.md lists each pair's minimum");
	}

	/* a campaign of 4 runs */
	snprintf(args, sizeof args, "mc '%s/three.yaml' -n 4 -j 1 -q -o '%s/camp'", dir, dir);
	rc = sst_runTool(300, args, &out);
	sst_check(rc == 0, "mc of the three-body scenario", out);
	free(out);
	snprintf(args, sizeof args, "plot '%s/camp' --scripts-only", dir);
	rc = sst_runTool(120, args, &out);
	sst_check(rc == 0, "plot --scripts-only of the campaign", out);
	free(out);
	snprintf(figs, sizeof figs, "%s/camp/figures", dir);
	for (int k = 0; k < 3; ++k) {
		char file[96], want[96];
		snprintf(file, sizeof file, "envelope_clearance_%s.gp", pairs[k]);
		snprintf(want, sizeof want, "Clearance %s over the runs", pairs[k]);
		expectIn(figs, file, want, "campaign: an envelope per pair, titled with it");
		snprintf(file, sizeof file, "hist_min_clearance_%s.gp", pairs[k]);
		snprintf(want, sizeof want, "Minimum clearance %s of each run", pairs[k]);
		expectIn(figs, file, want, "campaign: a histogram of each pair's minimum");
	}
	expectIn(figs, "envelope_clearance_A-B.gp", "60", "campaign: the A-B envelope shows its requirement");
	expectIn(figs, "envelope_rel_A-C_distance.gp", "Relative distance A-C", "campaign: the second relative pair");
	expectIn(figs, "envelope_rel_distance.gp", "Relative distance (first pair of relative:) over the runs",
	         "campaign: the first relative pair's envelope says it is the first pair's");
	expectIn(dir, "camp/runs.csv", "min_clearance.A-B[m]", "campaign: runs.csv per pair");
	expectIn(dir, "camp/report.md", "minimum clearance of B-C", "campaign: report.md has each pair's percentiles");
	expectIn(dir, "camp/summary.json", "\"pair\": \"A-B\"", "campaign: summary.json names the requirement's pair");
	expectIn(dir, "camp/report.md", "| ab (A-B) | 60 |", "campaign: report.md's margins name the requirement's pair");

	/* a comparison of two variants */
	snprintf(args, sizeof args, "compare '%s/three.yaml' '%s/three_wide.yaml' --no-plot --quiet -o '%s/cmp'", dir, dir,
	         dir);
	rc = sst_runTool(300, args, &out);
	sst_check(rc == 0, "compare of two three-body scenarios", out);
	free(out);
	snprintf(args, sizeof args, "plot '%s/cmp' --scripts-only", dir);
	rc = sst_runTool(120, args, &out);
	sst_check(rc == 0, "plot --scripts-only of the comparison", out);
	free(out);
	static const char *const bodies[3] = {"A", "B", "C"};
	for (int b = 0; b < 3; ++b) {
		char want[64];
		snprintf(want, sizeof want, "%s.max_tipoff", bodies[b]);
		expectIn(dir, "cmp/compare.csv", want, "compare: every stage");
	}
	expectIn(dir, "cmp/compare.csv", "min_clearance", "compare: the minimum clearance");
	sst_check(exists(dir, "cmp/report.md"), "compare: report.md", NULL);
	/* each pair's clearance figure, with its requirement */
	snprintf(figs, sizeof figs, "%s/cmp/figures", dir);
	expectIn(figs, "compare_clearance_A-B.gp", "requirement on A-B: clearance >= 60 cm", "compare: pair A-B's figure");
	expectIn(figs, "compare_clearance_B-C_zoom.gp", "Clearance B-C, scenarios compared", "compare: pair B-C's zoom");
	/* one tip-off limit on every stage: one line naming them all, not three drawn on one
	 * another */
	expectIn(figs, "compare_tipoff.gp", "requirement on A, B, C: tip-off <= 1 deg/s", "compare: equal limits, one line");

	/* compare with campaigns: per pair minimum, and a pair requirement's margins judge that
	 * pair's clearance, not the overall minimum (A-B's, 0.7 m: a margin of 0.1 m). B-C is
	 * the same in every run (only A's mass is dispersed, no forces act): 4.4244 m at t = 0
	 * in `three` (B at y = 1.5 m), sqrt(2^2 + 5.5^2) - 0.5 = 5.3523 m in `three_wide`. */
	snprintf(args, sizeof args, "compare '%s/three.yaml' '%s/three_wide.yaml' -n 4 -j 1 --no-plot --quiet -o '%s/cmpmc'",
	         dir, dir, dir);
	rc = sst_runTool(300, args, &out);
	sst_check(rc == 0, "compare -n 4 of two three-body scenarios", out);
	free(out);
	char *csv = slurp(dir, "cmpmc/compare.csv");
	char *nl = strchr(csv, '\n');
	int checked = 0;
	if (nl) {
		*nl = 0;
		/* the value of column `key` in data row `row` (1, 2) */
		static const char *const keys[] = {"min_clearance.B-C[m]", "req.bc.margin", "mc.req.bc.worst_margin",
		                                   "mc.min_clearance.B-C.min[m]"};
		static const double want[2][4] = {{4.424428900898052, 3.824428900898052, 3.824428900898052, 4.424428900898052},
		                                  {5.352349955359813, 4.752349955359813, 4.752349955359813, 5.352349955359813}};
		for (int k = 0; k < 4; ++k) {
			int col = -1, c = 0;
			for (char *h = csv, *e; h; h = e ? e + 1 : NULL, ++c) {
				e = strchr(h, ',');
				size_t len = e ? (size_t)(e - h) : strlen(h);
				if (len == strlen(keys[k]) && strncmp(h, keys[k], len) == 0) col = c;
			}
			char msg[256];
			snprintf(msg, sizeof msg, "compare.csv has the column %s", keys[k]);
			sst_check(col >= 0, msg, NULL);
			if (col < 0) continue;
			char *row = nl + 1;
			for (int r = 0; r < 2 && row && *row; ++r) {
				char *end = strchr(row, '\n');
				char *cell = row;
				for (int c2 = 0; c2 < col && cell; ++c2) {
					cell = strchr(cell, ',');
					if (cell) ++cell;
				}
				double v = cell ? strtod(cell, NULL) : 0;
				/* the sphere distance is exact (closed form to round-off); 1e-9 m covers the
				 * integration of a force-free motion at rtol 1e-10 */
				snprintf(msg, sizeof msg, "compare.csv %s of scenario %d: %.12g, closed form %.12g", keys[k], r + 1, v,
				         want[r][k]);
				sst_check(fabs(v - want[r][k]) < 1e-9, msg, NULL);
				++checked;
				row = end ? end + 1 : NULL;
			}
		}
	}
	sst_check(checked == 8, "compare.csv: two scenarios, four pair columns each", NULL);
	free(csv);
	expectIn(dir, "cmpmc/compare.md", "requirement bc (B-C): worst margin (run)", "compare.md names the requirement's pair");
	/* no sphere rotates: the coning angle is not defined (eq 30 needs a spin), and the time
	 * of a tip-off maximum of 0 tells nothing */
	expectIn(dir, "cmpmc/compare.md", "| max coning angle, A | deg | n/a (no spin) | n/a (no spin) |",
	         "compare.md: no coning angle for a stage that does not spin");
	expectIn(dir, "cmpmc/compare.md", "| time of max tip-off rate, A | s | - (0 throughout) | - (0 throughout) |",
	         "compare.md: no time for a maximum of 0");
	expectIn(dir, "cmpmc/compare.md", "| max coning angle, A, 0.135 % .. 99.865 % [min, max] | deg | n/a (no spin) |",
	         "compare.md: no coning statistics for a stage that never spins");
	expectIn(dir, "cmpmc/compare.md", "minimum clearance, B-C, 0.135 % .. 99.865 %", "compare.md: each pair's percentiles");
	return sst_finish(sst_failures);
}
