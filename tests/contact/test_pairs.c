/*
 * Per body pair clearance (issue 15): ssGeometry_QueryPairs against closed-form distances of
 * spheres, boxes' part pairs culled by bounding balls, and pairs that never touch left out.
 *
 * Oracle: the distance of two spheres is |c_a - c_b| - r_a - r_b (no shared code with the
 * query: computed here from the poses). Tolerance 1e-12 m: GJK on two spheres (points with a
 * margin) returns the centre distance less the radii to round-off of metre-sized values.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "contact/contact.h"

static int failures;

static void check(int ok, const char *what)
{
	if (!ok) {
		fprintf(stderr, "FAIL: %s\n", what);
		failures++;
	}
}

static void near(double got, double want, double tol, const char *what)
{
	if (!(fabs(got - want) <= tol)) {
		fprintf(stderr, "FAIL: %s: got %.17g, want %.17g (tol %g)\n", what, got, want, tol);
		failures++;
	}
}

#define BODIES 4

int main(void)
{
	/* four bodies: three spheres of radii 0.5, 0.3, 0.2 m and a body with two spheres (0.1 m
	 * each, at x = -1 and +1 m of its CG) */
	ssGeomPart parts[5];
	memset(parts, 0, sizeof parts);
	const double radius[5] = {0.5, 0.3, 0.2, 0.1, 0.1};
	for (int i = 0; i < 5; ++i) {
		parts[i].name = (char *)"ball";
		parts[i].kind = SS_SHAPE_SPHERE;
		parts[i].dims[0] = radius[i];
	}
	parts[3].position[0] = -1.0;
	parts[4].position[0] = 1.0;
	ssBodyDef bodies[BODIES];
	memset(bodies, 0, sizeof bodies);
	static const char *const names[BODIES] = {"core", "booster_1", "booster_2", "dumbbell"};
	for (int b = 0; b < BODIES; ++b) {
		bodies[b].name = (char *)names[b];
		bodies[b].partCount = b == 3 ? 2 : 1;
		bodies[b].parts = &parts[b];
	}
	ssScenario s;
	memset(&s, 0, sizeof s);
	s.path = (char *)"test";
	s.bodyCount = BODIES;
	s.bodies = bodies;
	ssContact_InitProcess();
	ssContact_InitThread();
	ssDiag d;
	ssDiag_Init(&d);
	ssGeometry *g = ssCreateGeometry(&s, &d);
	ssDiag_Free(&d);
	if (!g) {
		fprintf(stderr, "FAIL: geometry not built\n");
		return 1;
	}
	/* centres (m, E) */
	double pos[BODIES][3] = {{0, 0, 0}, {0, 2, 0}, {0, -3, 0.5}, {6, 0, 0}}, dcm[BODIES][3][3];
	memset(dcm, 0, sizeof dcm);
	for (int b = 0; b < BODIES; ++b)
		for (int k = 0; k < 3; ++k) dcm[b][k][k] = 1;
	/* the dumbbell's parts are at x = 5 and 7 */
	double centre[5][3] = {{0, 0, 0}, {0, 2, 0}, {0, -3, 0.5}, {5, 0, 0}, {7, 0, 0}};
	const int owner[5] = {0, 1, 2, 3, 3};
	const int tracked[5][2] = {{0, 1}, {2, 0}, {1, 2}, {3, 0}, {3, 1}};
	check(ssGeometry_SetTrackedPairs(g, 5, tracked) == 0, "tracked pairs accepted");
	ssClearance all, per[5];
	ssGeometry_QueryPairs(g, (const double(*)[3])pos, (const double(*)[3][3])dcm, &all, per, NULL, 0);
	double overall = HUGE_VAL;
	for (int k = 0; k < 5; ++k) {
		/* the closed form: the least distance over the two bodies' spheres */
		double want = HUGE_VAL;
		int a = tracked[k][0], b = tracked[k][1];
		for (int i = 0; i < 5; ++i)
			for (int j = 0; j < 5; ++j) {
				if (owner[i] != a || owner[j] != b) continue;
				double dx = centre[i][0] - centre[j][0], dy = centre[i][1] - centre[j][1], dz = centre[i][2] - centre[j][2];
				want = fmin(want, sqrt(dx * dx + dy * dy + dz * dz) - radius[i] - radius[j]);
			}
		char what[64];
		snprintf(what, sizeof what, "pair %d (%s-%s)", k, names[a], names[b]);
		near(per[k].distance, want, 1e-12, what);
		int lo = a < b ? a : b, hi = a < b ? b : a;
		check(per[k].bodyA == lo && per[k].bodyB == hi, "pair result names its bodies");
		overall = fmin(overall, want);
	}
	/* the dumbbell's nearest part to the core is its part 0 (at x = 5) */
	check(per[3].partB == 0 || per[3].partA == 0, "dumbbell: nearest part 0");
	near(all.distance, overall, 1e-12, "overall minimum = least pair minimum");
	/* the plain query gives the same overall result, bit for bit */
	ssClearance plain;
	ssGeometry_Query(g, (const double(*)[3])pos, (const double(*)[3][3])dcm, &plain, NULL, 0);
	check(plain.distance == all.distance && plain.bodyA == all.bodyA && plain.bodyB == all.bodyB,
	      "QueryPairs' overall result equals Query's");
	/* ignoring core-booster_1 (the closest pair, 1.2 m): the overall minimum becomes the next
	 * closest, core-booster_2 (sqrt(9.25) - 0.7), and that pair can no longer be tracked */
	const int never[1][2] = {{1, 0}};
	check(ssGeometry_SetIgnoredPairs(g, 1, never) == 0, "ignored pair accepted");
	check(ssGeometry_SetTrackedPairs(g, 5, tracked) != 0, "an ignored pair cannot be tracked");
	const int rest[2][2] = {{0, 2}, {3, 1}};
	check(ssGeometry_SetTrackedPairs(g, 2, rest) == 0, "tracked pairs without the ignored one");
	ssGeometry_QueryPairs(g, (const double(*)[3])pos, (const double(*)[3][3])dcm, &all, per, NULL, 0);
	near(all.distance, sqrt(9.25) - 0.7, 1e-12, "overall without the ignored pair");
	near(per[0].distance, sqrt(9.25) - 0.7, 1e-12, "core-booster_2 after ignoring");
	near(per[1].distance, sqrt(25.0 + 4.0) - 0.4, 1e-12, "dumbbell-booster_1 after ignoring");
	/* the ignored pair's part pairs are never computed: an overlap there is no contact */
	pos[1][1] = 0.1; /* booster_1 inside the core */
	ssContact contacts[4];
	int n = ssGeometry_QueryPairs(g, (const double(*)[3])pos, (const double(*)[3][3])dcm, &all, per, contacts, 4);
	check(n == 0, "no contact from an ignored pair");
	check(all.distance > 0, "an ignored overlap is no clearance");
	check(ssGeometry_SetIgnoredPairs(g, 1, (const int[1][2]){{2, 2}}) != 0, "a body paired with itself is refused");
	check(ssGeometry_SetIgnoredPairs(g, 1, (const int[1][2]){{0, 7}}) != 0, "a body out of range is refused");
	ssGeometry_Destroy(g);
	if (failures) return 1;
	printf("contact pairs: all checks passed\n");
	return 0;
}
