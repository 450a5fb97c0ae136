/*
 * stagesep screen on a made-up campaign whose answer is known: three independent uniform
 * inputs, y = x1 + 0.5 x2 (x3 does not enter), a requirement failing exactly when x1 > 0.8.
 * Then the rank statistics must rank x1 first and x2 second with x3 near zero, the rank
 * regression explains nearly everything (R^2 > 0.95), and the rank-sum test separates the
 * failing runs perfectly on x1 (AUC = 1 exactly: every failing x1 exceeds every passing one)
 * while x2 and x3 do not (AUC within 0.5 +- 0.1, p > 1e-3). Generator: the test's own.
 * The classification tree splits once, on x1 near 0.8 (the gap between neighbouring
 * samples: 2000 uniform points leave gaps of ~1/2000, 0.01 is a wide margin), into two pure
 * leaves. A second campaign fails exactly when x1 > 0.5 and x2 < 0.3 (an interaction the
 * per-input rank-sum cannot state): the tree's one all-failing leaf holds every failure and
 * its rule is x1 > ~0.5 and x2 <= ~0.3 (to 0.02).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "analysis/screen.h"

#include "sstcheck.h"

static uint64_t state = 42;
static double uniform(void)
{
	uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
	z ^= z >> 31;
	return ((z >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

static int run(const char *cmd)
{
	int st = system(cmd);
	return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

int main(void)
{
	if (run("rm -rf scr && mkdir scr") != 0) return 1;
	FILE *f = fopen("scr/runs.csv", "w");
	if (!f) return 1;
	fprintf(f, "index,status,a.x1,a.x2,a.x3,lower.x[m],value.r[m],req.r,message\n");
	for (int i = 0; i < 2000; ++i) {
		double x1 = uniform(), x2 = uniform(), x3 = uniform();
		double y = x1 + 0.5 * x2;
		fprintf(f, "%d,ok,%.17g,%.17g,%.17g,0,%.17g,%s,\n", i, x1, x2, x3, y, x1 > 0.8 ? "fail" : "pass");
	}
	fprintf(f, "2000,failed,0.5,0.5,0.5,,,,\"a failed run is left out\"\n");
	fclose(f);
	char cmd[1024];
	snprintf(cmd, sizeof cmd, "\"%s\" screen scr > scr.txt", SS_TOOL);
	CHECK(run(cmd) == 0, "screen exits 0");
	ssCsvTable t;
	char why[256];
	memset(&t, 0, sizeof t);
	CHECK(ssCsv_Read("scr/runs.csv", &t, why, sizeof why) == 0, "table: %s", why);
	ssScreenResult r;
	CHECK(ssScreen_Compute(&t, NULL, 0, &r, why, sizeof why) == 0, "compute: %s", why);
	CHECK(r.inputCount == 3, "3 inputs, got %d", r.inputCount);
	CHECK(r.outcomeCount == 1 && r.outcomes[0].rows == 2000, "value.r over the 2000 good runs");
	if (r.inputCount == 3 && r.outcomeCount == 1) {
		const ssScreenOutcome *o = &r.outcomes[0];
		printf("R^2 %.4f; PRCC %.3f %.3f %.3f; SRRC %.3f %.3f %.3f\n", o->r2, o->prcc[0], o->prcc[1], o->prcc[2],
		       o->srrc[0], o->srrc[1], o->srrc[2]);
		CHECK(o->r2 > 0.95, "R^2 %.3f", o->r2);
		CHECK(o->prcc[0] > o->prcc[1] && o->prcc[1] > 0.8 && fabs(o->prcc[2]) < 0.1, "PRCC order");
		/* y = x1 + x2/2 with equal spreads: SRRC about 2:1 (on ranks, up to the rank transform) */
		CHECK(fabs(o->srrc[0] / o->srrc[1] - 2.0) < 0.3 && fabs(o->srrc[2]) < 0.05, "SRRC ratio %.3f",
		      o->srrc[0] / o->srrc[1]);
		CHECK(r.requirementCount == 1, "one requirement");
		if (r.requirementCount == 1) {
			const ssScreenRequirement *q = &r.requirements[0];
			printf("fail %ld pass %ld; AUC %.4f %.4f %.4f; p %.3g %.3g %.3g\n", q->fail, q->pass, q->auc[0], q->auc[1],
			       q->auc[2], q->p[0], q->p[1], q->p[2]);
			CHECK(q->auc[0] == 1.0, "x1 separates perfectly: AUC %.6f", q->auc[0]);
			CHECK(fabs(q->auc[1] - 0.5) < 0.1 && q->p[1] > 1e-3 && fabs(q->auc[2] - 0.5) < 0.1 && q->p[2] > 1e-3,
			      "x2 and x3 do not separate");
			CHECK(q->nodeCount == 3, "one split into two pure leaves: %d nodes", q->nodeCount);
			if (q->nodeCount == 3) {
				const ssScreenNode *root = &q->nodes[0], *l = &q->nodes[root->left], *rr = &q->nodes[root->right];
				printf("tree: split on input %d at %.4f; leaves %ld/%ld and %ld/%ld failing\n", root->input,
				       root->threshold, l->failing, l->runs, rr->failing, rr->runs);
				CHECK(root->input == 0 && fabs(root->threshold - 0.8) < 0.01, "split on x1 at 0.8: %d at %g",
				      root->input, root->threshold);
				CHECK(l->failing == 0 && rr->failing == rr->runs && rr->runs == q->fail, "pure leaves");
			}
		}
	}
	ssScreen_Free(&r);
	ssCsv_Free(&t);
	CHECK(run("grep -q '^r,' scr/failures.csv && grep -q '^value.r\\[m\\],2000,' scr/screening.csv") == 0, "files");
	CHECK(run("grep -q '^r,2,0,1,1,.*\"a.x1 > 0.8' scr/failure_tree.csv") == 0, "failure_tree.csv");
	/* the interaction: fail when x1 > 0.5 and x2 < 0.3 */
	if (run("rm -rf scr2 && mkdir scr2") != 0) return 1;
	f = fopen("scr2/runs.csv", "w");
	if (!f) return 1;
	fprintf(f, "index,status,a.x1,a.x2,a.x3,lower.x[m],value.r[m],req.r,message\n");
	long failing = 0;
	for (int i = 0; i < 2000; ++i) {
		double x1 = uniform(), x2 = uniform(), x3 = uniform();
		int fails = x1 > 0.5 && x2 < 0.3;
		failing += fails;
		fprintf(f, "%d,ok,%.17g,%.17g,%.17g,0,%.17g,%s,\n", i, x1, x2, x3, x1 - x2, fails ? "fail" : "pass");
	}
	fclose(f);
	memset(&t, 0, sizeof t);
	CHECK(ssCsv_Read("scr2/runs.csv", &t, why, sizeof why) == 0, "table: %s", why);
	CHECK(ssScreen_Compute(&t, NULL, 0, &r, why, sizeof why) == 0, "compute: %s", why);
	if (r.requirementCount == 1) {
		const ssScreenRequirement *q = &r.requirements[0];
		int found = -1;
		for (int n = 0; n < q->nodeCount; ++n)
			if (q->nodes[n].input < 0 && q->nodes[n].failing == failing && q->nodes[n].runs == failing) found = n;
		CHECK(found >= 0, "one leaf holds exactly the %ld failing runs", failing);
		if (found >= 0) {
			char rule[512];
			printf("the failing leaf: %s\n", ssScreen_NodeRule(&t, &r, q, found, rule, sizeof rule));
			double x1Above = NAN, x2Below = NAN;
			for (int n = found; n > 0; n = q->nodes[n].parent) {
				const ssScreenNode *c = &q->nodes[n], *p = &q->nodes[c->parent];
				if (p->input == 0 && c->side > 0) x1Above = p->threshold;
				if (p->input == 1 && c->side < 0) x2Below = p->threshold;
			}
			CHECK(fabs(x1Above - 0.5) < 0.02 && fabs(x2Below - 0.3) < 0.02, "rule x1 > %g and x2 <= %g", x1Above,
			      x2Below);
		}
	}
	ssScreen_Free(&r);
	ssCsv_Free(&t);
	snprintf(cmd, sizeof cmd, "\"%s\" screen scr --outcome nope 2>/dev/null", SS_TOOL);
	CHECK(run(cmd) == 2, "unknown outcome: exit 2");
	snprintf(cmd, sizeof cmd, "\"%s\" screen no_such_dir 2>/dev/null", SS_TOOL);
	CHECK(run(cmd) == 2, "no campaign: exit 2");
	if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
	return failures ? 1 : 0;
}
