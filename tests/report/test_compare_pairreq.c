/*
 * The compare figures of a body pair's clearance draw that pair's requirement, as the
 * single-campaign figures do: scenario A requires 5 cm on core-booster_1, scenario B 7 cm on
 * core-booster_1 and 2 cm overall. The compare envelope figure of clearance core-booster_1
 * (and its zoom) must carry 5 cm and 7 cm, named with the pair, and not B's overall 2 cm
 * (which is below B's pair limit, so it is not what bounds that pair); the overall clearance
 * envelope figure carries B's 2 cm. Before the fix the pair's figure drew only "strapon_b
 * requirement: >= 0.02 m". Scripts only (no gnuplot): the requirement lines are in the .gp
 * text. Synthetic folders with the documented columns; the oracle is the limits written here.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/plot.h"
#include "report/report.h"
#include "sstmp.h"
#include "util/diag.h"
#include "util/fsutil.h"

#include "sstcheck.h"

static void writeFile(const char *dir, const char *name, const char *text)
{
	char *p = ssPathJoin(dir, name);
	FILE *fp = p ? fopen(p, "w") : NULL;
	if (!fp) {
		fprintf(stderr, "cannot write %s/%s\n", dir, name);
		exit(1);
	}
	fputs(text, fp);
	fclose(fp);
	free(p);
}

/* a scenario's run folder: history.csv, summary.json with its requirements, mc/envelope.csv */
static void writeScenario(const char *cmp, const char *name, const char *requirements)
{
	char *dir = ssPathJoin(cmp, name);
	char *mc = ssPathJoin(dir, "mc");
	sst_mkdirs(mc);
	FILE *fp;
	char *p = ssPathJoin(dir, "history.csv");
	fp = fopen(p, "w");
	fprintf(fp, "time[s],rel.distance[m],clearance[m],clearance.core-booster_1[m],clearance.core-booster_2[m]\n");
	for (int i = 0; i <= 20; ++i) {
		double t = 0.05 * i;
		fprintf(fp, "%.3f,%.6f,%.6f,%.6f,%.6f\n", t, 1.0 + t, 0.09 + 0.1 * t * t, 0.09 + 0.1 * t * t, 0.1 + 0.1 * t * t);
	}
	fclose(fp);
	free(p);
	p = ssPathJoin(mc, "envelope.csv");
	fp = fopen(p, "w");
	fprintf(fp, "time[s],runs,clearance.mean[m],clearance.min[m],clearance.max[m],"
	            "clearance.core-booster_1.mean[m],clearance.core-booster_1.min[m],clearance.core-booster_1.max[m]\n");
	for (int i = 0; i <= 20; ++i) {
		double t = 0.05 * i, c = 0.09 + 0.1 * t * t;
		fprintf(fp, "%.3f,20,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", t, c, c - 0.005, c + 0.005, c, c - 0.005, c + 0.005);
	}
	fclose(fp);
	free(p);
	char summary[1200];
	snprintf(summary, sizeof summary, "{\"scenario\": {\"name\": \"%s\"}, \"requirements\": [%s]}\n", name, requirements);
	writeFile(dir, "summary.json", summary);
	free(mc);
	free(dir);
}

static char *script(const char *cmp, const char *fig)
{
	char rel[200];
	snprintf(rel, sizeof rel, "figures/%s.gp", fig);
	char *p = ssPathJoin(cmp, rel);
	char *text = p ? sst_readFile(p, NULL) : NULL;
	free(p);
	return text;
}

static int has(const char *text, const char *needle) { return text && strstr(text, needle) != NULL; }

int main(void)
{
	char *cmp = sst_mkdtemp("compare_pairreq_");
	writeScenario(cmp, "A", "{\"name\": \"clearance_1\", \"kind\": \"min_clearance\", \"pair\": \"core-booster_1\", \"limit\": 0.05}");
	writeScenario(cmp, "B",
	              "{\"name\": \"clearance_1\", \"kind\": \"min_clearance\", \"pair\": \"core-booster_1\", \"limit\": 0.07},"
	              " {\"name\": \"clearance_all\", \"kind\": \"min_clearance\", \"limit\": 0.02}");
	writeFile(cmp, "compare.csv", "scenario,folder,path,status\nA,A,a.yaml,ok\nB,B,b.yaml,ok\n");
	ssFigureList figs = {0};
	ssDiag diag;
	ssDiag_Init(&diag);
	int n = ssPlot_WriteScripts(cmp, SS_RESULT_COMPARE, NULL, &figs, &diag);
	ssDiag_Print(&diag, stderr);
	CHECK(n > 0, "compare scripts: %d", n);

	static const char *const pairFigs[] = {"compare_envelope_clearance_core-booster_1",
	                                       "compare_envelope_clearance_core-booster_1_zoom",
	                                       "compare_clearance_core-booster_1", "compare_clearance_core-booster_1_zoom"};
	for (size_t k = 0; k < sizeof pairFigs / sizeof *pairFigs; ++k) {
		char *gp = script(cmp, pairFigs[k]);
		CHECK(gp != NULL, "%s.gp not written", pairFigs[k]);
		CHECK(has(gp, "A requirement on core-booster_1: >= 5 cm"), "%s: A's pair limit (5 cm, named by pair) missing",
		      pairFigs[k]);
		CHECK(has(gp, "B requirement on core-booster_1: >= 7 cm"), "%s: B's pair limit (7 cm, named by pair) missing",
		      pairFigs[k]);
		CHECK(!has(gp, ">= 2 cm") && !has(gp, ">= 0.02 m") && !has(gp, "\n     2 with lines") &&
		          !has(gp, "\n     0.02 with lines"),
		      "%s: B's overall limit (2 cm) drawn on the pair's figure", pairFigs[k]);
		free(gp);
	}
	/* the overall clearance's figures keep the overall requirement */
	static const char *const overallFigs[] = {"compare_envelope_clearance", "compare_clearance"};
	for (size_t k = 0; k < sizeof overallFigs / sizeof *overallFigs; ++k) {
		char *gp = script(cmp, overallFigs[k]);
		CHECK(has(gp, "requirement: >= 2 cm") && !has(gp, ">= 7 cm") && !has(gp, ">= 5 cm"),
		      "%s: not B's overall 2 cm alone", overallFigs[k]);
		free(gp);
	}
	ssFigureList_Free(&figs);
	ssDiag_Free(&diag);
	printf("%d failed\n", failures);
	return sst_finish(failures);
}
