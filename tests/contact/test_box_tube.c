/*
 * Box against a tube (issue 12: "a bound stated per shape pair"): the clearance of a box in
 * the bore (bore path), beyond the open end inside the bore's radius (bore rim path), over the
 * open end (the general meridian branch and bound) and beside the tube (outer cylinder
 * shortcut) against an oracle that shares no code with core/src/contact: the minimum over the
 * box's surface of the point-to-tube distance (sor_oracle.h's or_pointTube, a closed form),
 * found by a dense grid on each face and a clamped compass search from its best point down to
 * 1e-14 m in the face parameters. For a box apart from the tube that minimum is the distance
 * (an interior point of the box can always move towards the tube inside it); a negative one
 * means the box's surface dips into the tube.
 *
 * Tolerance 1e-9 m (the exactness required of every pair, docs/contact.md): the paths are
 * certified to ~1e-12 m and the oracle's compass search ends at 1e-14 m steps; a wrong
 * feature or a missed minimum is off by far more (the old sampled search missed one by
 * 4.45e-5 m on such a pose). Overlapping poses only check the sign (their depth is the escape
 * search's, tested in test_oracle.c); there are few of them (each costs milliseconds).
 * Measured (2026-12-20): in the bore 1e-16 m, beyond the end 4e-12, over the open end 1.1e-11,
 * beside the tube 6e-11 (GJK against the outer cylinder: a box face on the curved wall), the
 * code always the higher.
 */
#include <stdio.h>

#include "geomtest.h"
#include "sor_oracle.h"

static unsigned long long gSeed = 2026;
static double urand(void)
{
	gSeed = gSeed * 6364136223846793005ULL + 1442695040888963407ULL;
	return (double)(gSeed >> 11) * (1.0 / 9007199254740992.0);
}

/* world point of the box (centre c, rotation R, half extents hx) on face (axis ax, side sg) */
static double faceDist(const orTube *T, const double R[3][3], const double c[3], const double hx[3], int ax, int sg,
                       double u, double v)
{
	double l[3], x[3];
	l[ax] = sg * hx[ax];
	l[(ax + 1) % 3] = u;
	l[(ax + 2) % 3] = v;
	for (int i = 0; i < 3; ++i)
		x[i] = c[i] + R[i][0] * l[0] + R[i][1] * l[1] + R[i][2] * l[2];
	return or_pointTube(T, x);
}

static double clampD(double x, double h) { return x < -h ? -h : (x > h ? h : x); }

/* min over the box surface of the point-to-tube distance */
static double boxOracle(const orTube *T, const double R[3][3], const double c[3], const double hx[3])
{
	enum { N = 60 };
	double best = HUGE_VAL;
	for (int ax = 0; ax < 3; ++ax)
		for (int sg = -1; sg <= 1; sg += 2) {
			const double hu = hx[(ax + 1) % 3], hv = hx[(ax + 2) % 3];
			double bu = 0, bv = 0, bf = HUGE_VAL;
			for (int i = 0; i <= N; ++i)
				for (int j = 0; j <= N; ++j) {
					double u = -hu + 2 * hu * i / N, v = -hv + 2 * hv * j / N, f = faceDist(T, R, c, hx, ax, sg, u, v);
					if (f < bf)
						bf = f, bu = u, bv = v;
				}
			/* compass search over 8 neighbours, steps halved down to 1e-14 */
			for (double su = 2 * hu / N, sv = 2 * hv / N; su > 1e-14 || sv > 1e-14;) {
				int improved = 0;
				for (int q = 0; q < 8; ++q) {
					static const int D[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
					double u = clampD(bu + D[q][0] * su, hu), v = clampD(bv + D[q][1] * sv, hv);
					double f = faceDist(T, R, c, hx, ax, sg, u, v);
					if (f < bf)
						bf = f, bu = u, bv = v, improved = 1;
				}
				if (!improved)
					su *= 0.5, sv *= 0.5;
			}
			if (bf < best)
				best = bf;
		}
	return best;
}

int main(void)
{
#if defined(__SANITIZE_ADDRESS__)
	const int perClass = 10;
#else
	const int perClass = 100;
#endif
	ssContact_InitProcess();
	const double ri = 0.6, ro = 0.62, H = 0.5;
	ssGeomPart skirt = gt_part(SS_SHAPE_TUBE, ri, ro, 2 * H);
	const double sizes[3][3] = {{0.3, 1.6, 1.6}, {0.2, 0.3, 0.25}, {0.1, 1.3, 0.3}};
	orTube T;
	T.ri = ri, T.ro = ro, T.H = H;
	gt_eye(T.R);
	T.c[0] = T.c[1] = T.c[2] = 0;
	const char *const names[4] = {"in the bore", "beyond the end", "over the open end", "beside the tube"};
	int failures = 0;
	double worstAll = 0;
	for (int cls = 0; cls < 4; ++cls) {
		int apart = 0, overlap = 0, tries = 0;
		double worst = 0;
		long gen0 = 0, gen1 = 0;
		while (apart < perClass && tries < 50 * perClass) {
			++tries;
			const int b = cls == 2 ? (int)(3 * urand()) : 1 + (tries % 2) * (cls != 0); /* big boxes only over the end */
			const double hx[3] = {0.5 * sizes[b][0], 0.5 * sizes[b][1], 0.5 * sizes[b][2]};
			double e[3] = {6.28 * urand(), 0.5 * (urand() - 0.5), 0.5 * (urand() - 0.5)}, R[3][3], c[3];
			if (urand() < 0.3)
				e[1] = e[2] = 0; /* face-parallel: flat stretches of the meridian function */
			gt_euler(e, R);
			/* the box's half extent along the tube axis, and its half diagonal */
			double ext = 0, rad = sqrt(hx[0] * hx[0] + hx[1] * hx[1] + hx[2] * hx[2]);
			for (int j = 0; j < 3; ++j)
				ext += fabs(R[0][j]) * hx[j];
			double az = 2 * GT_PI * urand(), x, r;
			switch (cls) {
			case 0: x = (H - ext) * (2 * urand() - 1), r = 0.2 * urand(); break;
			case 1: x = H + ext + 0.1 * urand(), r = 0.2 * urand(); break;
			case 2: x = H + ext + 0.1 * urand() * urand(), r = urand(); break;
			default: x = (H + 0.3) * (2 * urand() - 1), r = ro + rad * (0.5 + urand()); break;
			}
			c[0] = x, c[1] = r * cos(az), c[2] = r * sin(az);
			double ref = boxOracle(&T, R, c, hx);
			if (fabs(ref) < 1e-6)
				continue; /* too near touching for the sign test of the oracle's own accuracy */
			if (ref < 0 && overlap >= 3)
				continue; /* a few overlaps: their escape depths cost milliseconds */
			ssGeomPart box = gt_part(SS_SHAPE_BOX, sizes[b][0], sizes[b][1], sizes[b][2]);
			gtScene *t = gt_scene(1, &skirt, 1, &box);
			memcpy(t->dcm[1], R, sizeof R);
			gt_set(t, 1, c[0], c[1], c[2]);
			ssGeometryStats s0, s1;
			ssGeometry_Stats(t->g, &s0);
			double got = gt_query(t, NULL);
			ssGeometry_Stats(t->g, &s1);
			gen0 += s1.tubeGeneral - s0.tubeGeneral > 0;
			gen1++;
			if (s1.searchCapped != s0.searchCapped) {
				printf("FAIL %s #%d: a search stopped at its budget\n", names[cls], tries);
				failures++;
			}
			if (ref > 0) {
				apart++;
				double err = fabs(got - ref);
				worst = fmax(worst, err);
				if (!(got > 0 && err <= 1e-9)) {
					printf("FAIL %s #%d: code %.15g oracle %.15g err %.3g\n", names[cls], tries, got, ref, err);
					failures++;
				}
			} else {
				overlap++;
				if (!(got <= 0)) {
					printf("FAIL %s #%d: overlap (oracle %.3g) reported apart %.15g\n", names[cls], tries, ref, got);
					failures++;
				}
			}
			gt_free(t);
		}
		printf("box %-18s %4d apart (worst |code - oracle| %.2e m), %d overlapping, %ld of %ld by the general search\n",
		       names[cls], apart, worst, overlap, gen0, gen1);
		if (apart < perClass) {
			printf("FAIL %s: only %d apart poses\n", names[cls], apart);
			failures++;
		}
		worstAll = fmax(worstAll, worst);
	}
	printf("worst %.2e m, %d failures\n", worstAll, failures);
	return failures ? 1 : 0;
}
