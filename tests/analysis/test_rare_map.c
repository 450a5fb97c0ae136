/*
 * The dispersions -> independent standard normals map (mc/stdnormal.h) on a hand-built set
 * of dispersions: normal, uniform, truncated normal (both ends, and one far in the upper
 * tail), a fixed one, a shared copy and a three-member correlation group.
 *
 * Checked:
 *  - round trip u -> values -> u to 1e-12 (absolute, in standard deviations) over |u_j| <= 3,
 *    and for the normal-only variables over |u| <= 8. Why 3 for the others: a uniform or
 *    truncated value near its end is stored to an ulp of the value, so its score is only
 *    known to ulp / (width phi(z)): at |z| = 3 that is ~3e-14 of a standard deviation, at 5
 *    already ~7e-11 (the map itself keeps full precision in both tails; the value cannot).
 *    The truncated normal on [4, 6] sd has its mass within ~0.3 sd of its lower end, so
 *    its values are that much closer to the bound: it is checked over |u| <= 2.5 (at 3 the
 *    ulp of the value is 1.4e-12 of a standard deviation of u);
 *  - round trip values -> u -> values to 1e-12 of each distribution's scale, over values
 *    spread across the whole support (well conditioned everywhere);
 *  - the correlation of the scores: sum over unit vectors of score_i score_j equals the
 *    campaign's rho_i rho_j (mc/sample.c's one-factor model) to 1e-14, and the scores of
 *    ungrouped variables are the variables themselves;
 *  - the marginals: the values of u = Phi^-1 at fixed probabilities are the textbook
 *    quantiles (uniform lo + p width; normal nominal + sd z_p; truncated normal solved by
 *    bisection on its CDF written here from erfc);
 *  - the shared copy repeats its source, the fixed one keeps its nominal and is no variable;
 *  - a group with two members at rho = 1 (the scenario's default rho): the second takes no
 *    variable and repeats the first's score; the other member keeps its correlation.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mc/mc.h"
#include "mc/stdnormal.h"

#include "sstcheck.h"

static double Phi(double z) { return 0.5 * erfc(-z / sqrt(2.0)); }

enum { NDISP = 9 };

static void setDisp(ssDispersion *d, const char *path, ssDistKind kind, double nominal,
                    double sd, double hw, double lo, double hi, const char *group, double rho,
                    int copy, const char *identity)
{
	memset(d, 0, sizeof *d);
	d->path = (char *)path;
	d->kind = kind;
	d->nominal = nominal;
	d->sd = sd;
	d->halfWidth = hw;
	d->lo = lo;
	d->hi = hi;
	d->group = (char *)group;
	d->rho = rho;
	d->copy = copy;
	d->streamId = ssMc_Hash(identity);
	d->sameDrawAs = -1;
}

static ssDispersion disp[NDISP];
static ssScenario scen;

static void buildScenario(void)
{
	memset(&scen, 0, sizeof scen);
	setDisp(&disp[0], "bodies.lower.mass", SS_DIST_NORMAL, 2000, 20, 0, 0, 0, NULL, 0, 0, "m1");
	setDisp(&disp[1], "stroke", SS_DIST_UNIFORM, 0.05, 0, 0.002, 0, 0, NULL, 0, 0, "s");
	setDisp(&disp[2], "k[0]", SS_DIST_TRUNCNORMAL, 22500, 500, 0, 21500, 24000, NULL, 0, 0, "k");
	/* the shared copy of k[0]: same identity and copy 0 */
	setDisp(&disp[3], "k[1]", SS_DIST_TRUNCNORMAL, 22500, 500, 0, 21500, 24000, NULL, 0, 0, "k");
	setDisp(&disp[4], "fixed", SS_DIST_FIXED, 7.5, 0, 0, 0, 0, NULL, 0, 0, "f");
	/* both truncation bounds far in the upper tail (z in [4, 6]) */
	setDisp(&disp[5], "tail", SS_DIST_TRUNCNORMAL, 0.0, 1.0, 0, 4.0, 6.0, NULL, 0, 0, "t");
	setDisp(&disp[6], "g.a", SS_DIST_NORMAL, 10, 2, 0, 0, 0, "grp", 0.8, 0, "ga");
	setDisp(&disp[7], "g.b", SS_DIST_UNIFORM, 5, 0, 1, 0, 0, "grp", 0.6, 0, "gb");
	setDisp(&disp[8], "g.c", SS_DIST_TRUNCNORMAL, 1, 0.1, 0, 0.8, 1.3, "grp", -0.5, 0, "gc");
	disp[3].sameDrawAs = 2;
	scen.dispersions = disp;
	scen.dispersionCount = NDISP;
	scen.path = (char *)"hand-built";
}

/* CDF of the truncated normal of dispersion d at x (independent of the library's form) */
static double truncCdf(const ssDispersion *d, double x)
{
	double a = (d->lo - d->nominal) / d->sd, b = (d->hi - d->nominal) / d->sd;
	double t = (x - d->nominal) / d->sd;
	/* upper tails: precise where the bounds are large */
	double qa = 0.5 * erfc(a / sqrt(2.0)), qb = 0.5 * erfc(b / sqrt(2.0)), qt = 0.5 * erfc(t / sqrt(2.0));
	return (qa - qt) / (qa - qb);
}

static double scaleOf(const ssDispersion *d)
{
	return d->kind == SS_DIST_UNIFORM ? d->halfWidth : d->sd;
}

int main(void)
{
	buildScenario();
	ssDiag diag;
	ssDiag_Init(&diag);
	ssStdNormalMap map;
	int rc = ssStdNormal_Build(&scen, &map, &diag);
	CHECK(rc == 0, "build failed");
	if (rc != 0) return 1;
	/* 9 dispersions: fixed is none, the shared copy repeats k[0]: 7 variables */
	CHECK(map.dim == 7, "dim %d", map.dim);
	CHECK(map.variableOf[4] == -1, "fixed has variable %d", map.variableOf[4]);
	CHECK(map.variableOf[3] == map.variableOf[2], "shared copy: %d vs %d", map.variableOf[3],
	      map.variableOf[2]);
	CHECK(map.groupCount == 1 && map.groupSize[0] == 3, "groups %d", map.groupCount);
	int dim = map.dim;
	double u[16], back[16], values[NDISP], values2[NDISP];

	/* correlation of the scores: C = L L^T against rho_i rho_j */
	const int member[3] = {6, 7, 8};
	double worstC = 0.0;
	for (int a = 0; a < 3; ++a)
		for (int b = 0; b < 3; ++b) {
			double c = 0.0;
			for (int m = 0; m < dim; ++m) {
				memset(u, 0, sizeof u);
				u[m] = 1.0;
				c += ssStdNormal_Score(&map, u, member[a]) * ssStdNormal_Score(&map, u, member[b]);
			}
			double want = a == b ? 1.0 : disp[member[a]].rho * disp[member[b]].rho;
			worstC = fmax(worstC, fabs(c - want));
		}
	printf("score correlation: worst |C - rho_i rho_j| = %.3g\n", worstC);
	CHECK(worstC < 1e-14, "correlation error %.3g", worstC);
	for (int m = 0; m < dim; ++m) u[m] = 0.1 * (m + 1);
	CHECK(ssStdNormal_Score(&map, u, 0) == u[map.variableOf[0]], "ungrouped score is not u");

	/* round trip u -> values -> u over a deterministic spread of points, |u_j| <= 3 */
	double worstU = 0.0, worstAt = 0.0;
	int worstVar = -1, tailVar = map.variableOf[5];
	long points = 0;
	for (int i = 0; i < 4000; ++i) {
		for (int j = 0; j < dim; ++j) {
			uint64_t w[4];
			ssMc_Philox(42, 7, (uint64_t)i, (uint64_t)j, 0, 0, w);
			u[j] = -3.0 + 6.0 * ssMc_U01(w[0]);
		}
		/* the group's members have scores L u that can exceed 3: keep them inside */
		int inside = 1;
		for (int k = 6; k < 9; ++k) inside &= fabs(ssStdNormal_Score(&map, u, k)) <= 3.0;
		if (!inside) continue;
		ssStdNormal_ToValues(&map, u, values);
		if (ssStdNormal_FromValues(&map, values, back) != 0) {
			CHECK(0, "point %d: values outside the support", i);
			continue;
		}
		for (int j = 0; j < dim; ++j)
			if (!(j == tailVar && fabs(u[j]) > 2.5) && fabs(back[j] - u[j]) > worstU) {
				worstU = fabs(back[j] - u[j]);
				worstVar = j;
				worstAt = u[j];
			}
		++points;
	}
	printf("round trip u -> x -> u: %ld points, worst |du| = %.3g sd (%s at u = %.3f)\n", points,
	       worstU, ssStdNormal_Name(&map, worstVar), worstAt);
	CHECK(points > 1000, "only %ld points", points);
	CHECK(worstU <= 1e-12, "u round trip %.3g", worstU);

	/* the normal variables alone keep 1e-12 out to 8 standard deviations */
	double worstTail = 0.0;
	for (int i = 0; i <= 160; ++i) {
		for (int j = 0; j < dim; ++j) u[j] = 0.0;
		u[map.variableOf[0]] = -8.0 + 0.1 * i;
		ssStdNormal_ToValues(&map, u, values);
		CHECK(ssStdNormal_FromValues(&map, values, back) == 0, "tail point %d", i);
		worstTail = fmax(worstTail, fabs(back[map.variableOf[0]] - u[map.variableOf[0]]));
	}
	printf("normal variable to |u| = 8: worst |du| = %.3g sd\n", worstTail);
	CHECK(worstTail <= 1e-12, "normal tail round trip %.3g", worstTail);

	/* round trip values -> u -> values across each support */
	double worstX = 0.0;
	for (int i = 1; i < 1000; ++i) {
		double f = i / 1000.0;
		for (int k = 0; k < NDISP; ++k) {
			const ssDispersion *d = &disp[k];
			switch (d->kind) {
			case SS_DIST_NORMAL: values[k] = d->nominal + d->sd * (-6.0 + 12.0 * f); break;
			case SS_DIST_UNIFORM: values[k] = d->nominal + d->halfWidth * (2.0 * f - 1.0); break;
			case SS_DIST_TRUNCNORMAL: values[k] = d->lo + (d->hi - d->lo) * f; break;
			default: values[k] = d->nominal;
			}
		}
		values[3] = values[2];
		CHECK(ssStdNormal_FromValues(&map, values, u) == 0, "values %d outside", i);
		ssStdNormal_ToValues(&map, u, values2);
		for (int k = 0; k < NDISP; ++k)
			if (disp[k].kind != SS_DIST_FIXED)
				worstX = fmax(worstX, fabs(values2[k] - values[k]) / scaleOf(&disp[k]));
		CHECK(values2[4] == 7.5, "fixed value %g", values2[4]);
		CHECK(values2[3] == values2[2], "shared copy %g vs %g", values2[3], values2[2]);
	}
	printf("round trip x -> u -> x: worst |dx| = %.3g of the scale\n", worstX);
	CHECK(worstX <= 1e-12, "x round trip %.3g", worstX);

	/* marginals at fixed probabilities, against textbook quantiles */
	const double probs[] = {1e-6, 0.01, 0.3, 0.5, 0.77, 0.999, 1 - 1e-7};
	double worstQ = 0.0, worstT = 0.0;
	for (size_t pi = 0; pi < sizeof probs / sizeof *probs; ++pi) {
		double p = probs[pi];
		/* z_p by bisection on erfc (independent of the library's quantile) */
		double lo = -10, hi = 10;
		for (int it = 0; it < 200; ++it) {
			double mid = 0.5 * (lo + hi);
			if ((p < 0.5 ? Phi(mid) : 1.0 - 0.5 * erfc(mid / sqrt(2.0))) < p) lo = mid;
			else hi = mid;
		}
		double zp = 0.5 * (lo + hi);
		for (int j = 0; j < dim; ++j) u[j] = 0.0;
		for (int k = 0; k < 6; ++k)
			if (map.variableOf[k] >= 0) u[map.variableOf[k]] = zp;
		ssStdNormal_ToValues(&map, u, values);
		worstQ = fmax(worstQ, fabs(values[0] - (2000 + 20 * zp)) / 20);
		worstQ = fmax(worstQ, fabs(values[1] - (0.048 + 0.004 * p)) / 0.002);
		for (int k = 2; k <= 5; k += 3) {
			/* the truncated normal: its CDF at the mapped value is p */
			double F = truncCdf(&disp[k], values[k]);
			/* compared in probability, relative to min(p, 1 - p) (the tail's own scale) */
			worstT = fmax(worstT, fabs(F - p) / fmin(p, 1.0 - p));
		}
	}
	printf("marginal quantiles: worst error %.3g of the scale; truncated normals: worst "
	       "relative tail-probability error %.3g\n", worstQ, worstT);
	/* 1e-12: the normal and uniform quantiles are one multiply-add of an exact z_p / p.
	 * 1e-8: a truncated value 1e-6 of probability from its end lies ~1e-2 (k, sd 500) or
	 * ~1e-7 (tail, sd 1) from the bound, so one ulp of the value moves its tail probability
	 * by up to ~1e-9 relative */
	CHECK(worstQ <= 1e-12, "quantiles %.3g", worstQ);
	CHECK(worstT <= 1e-8, "truncated quantiles %.3g", worstT);

	ssStdNormal_Free(&map);

	/* a group with two |rho| = 1 members (the default rho is 1): both equal the common
	 * factor, so the second takes no variable and repeats the first's score */
	disp[7].kind = SS_DIST_NORMAL;
	disp[7].sd = 1.0;
	disp[6].rho = 1.0;
	disp[7].rho = 1.0;
	ssDiag_Free(&diag);
	ssDiag_Init(&diag);
	rc = ssStdNormal_Build(&scen, &map, &diag);
	CHECK(rc == 0, "group with two rho = 1 refused");
	if (rc == 0) {
		CHECK(map.dim == 6, "dim %d (want 6: one variable fewer)", map.dim);
		CHECK(map.variableOf[7] == -1, "the second rho = 1 member has variable %d", map.variableOf[7]);
		double worst = 0.0, worstC2 = 0.0;
		worstU = 0.0;
		for (int i = 0; i < 200; ++i) {
			for (int j = 0; j < map.dim; ++j) u[j] = sin(1.7 * i + 0.9 * j) * 2.5;
			worst = fmax(worst, fabs(ssStdNormal_Score(&map, u, 7) - ssStdNormal_Score(&map, u, 6)));
			ssStdNormal_ToValues(&map, u, values);
			CHECK(ssStdNormal_FromValues(&map, values, back) == 0, "outside");
			for (int j = 0; j < map.dim; ++j) worstU = fmax(worstU, fabs(back[j] - u[j]));
		}
		/* the third member keeps its correlation 1 x (-0.5) with the factor */
		for (int a = 0; a < 3; ++a) {
			double c = 0.0;
			for (int mm = 0; mm < map.dim; ++mm) {
				memset(u, 0, sizeof u);
				u[mm] = 1.0;
				c += ssStdNormal_Score(&map, u, 8) * ssStdNormal_Score(&map, u, member[a]);
			}
			double want = a == 2 ? 1.0 : -0.5;
			worstC2 = fmax(worstC2, fabs(c - want));
		}
		printf("two rho = 1 members: |score difference| %.3g, round trip %.3g, correlation error %.3g\n",
		       worst, worstU, worstC2);
		CHECK(worst == 0.0, "scores differ by %.3g", worst);
		CHECK(worstU <= 1e-12, "round trip %.3g", worstU);
		CHECK(worstC2 <= 1e-14, "correlation %.3g", worstC2);
		ssStdNormal_Free(&map);
	}
	ssDiag_Free(&diag);
	if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
	else printf("all checks passed\n");
	return failures ? 1 : 0;
}
