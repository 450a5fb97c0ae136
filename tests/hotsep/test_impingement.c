/*
 * plume plugin, `model: paper_eq15`: the axial impingement force F1x(X) of eq 15 (with f, a, b
 * of eq 17) as PHYSICS.md 5 restates it (the default model is tested in test_plume_momentum.c).
 *   - X -> infinity: F1x -> 0, with the asymptote of eq 15 (1 - f^c ~ c (r1/X)^2);
 *   - X -> 0: F1x -> exit momentum + pressure force (first term) + the sonic outflow term;
 *     the first term's limit is computed here independently from the isentropic exit state;
 *   - continuous and strictly decreasing in X;
 * and the wrenches: F1x on the lower stage along -x, F2x = PM (S2 - n Sa) on the upper,
 * lateral PM S1y, S1z with their moments; the gap X and the cavity volume channels.
 */
#include "hotsep_common.h"

static const ssPluginDescriptor *eng, *plu;
static ssInstanceInfo info;

static int channel(const char *name)
{
	for (int i = 0; i < info.channelCount; ++i)
		if (strcmp(info.channelNames[i], name) == 0)
			return i;
	fprintf(stderr, "no channel %s\n", name);
	exit(1);
}

static double f1x_at(void *inst, double X, ssWrench *w)
{
	ssBodyState b[2];
	ht_body(&b[0], 0.0, 0.0, 2000.0, 2500.0, 25000.0);
	ht_body(&b[1], ht_upper_x(X), 0.0, 500.0, 50.0, 200.0);
	const double st[2] = {1.0e4, 2000.0};
	htPlumeOut o;
	ht_plume_eval(plu, inst, 0.0, b, st, &o);
	HT_CHECK(o.rc == 0, "evaluate rc %d", o.rc);
	if (w)
		memcpy(w, o.w, sizeof o.w);
	return o.ch[channel("F1x")];
}

int main(void)
{
	eng = ht_load("engine");
	plu = ht_load("plume");
	htHost host;
	ht_host_init(&host);
	htConfig e, p;
	ht_engine_config(&e, eng);
	ht_host_add(&host, &e);
	ht_plume_config(&p, plu);
	ht_set_text(&p, "model", "paper_eq15");
	ht_set(&p, "lateral_area_y", 0.01);
	ht_set(&p, "lateral_area_z", -0.02);
	memset(&info, 0, sizeof info);
	info.structSize = sizeof info;
	char err[512] = "";
	void *inst = plu->model->create(&p.cfg, &host.host, &info, err, sizeof err);
	if (!inst) {
		fprintf(stderr, "create: %s\n", err);
		return 1;
	}
	/* the engine, for its thrust channel */
	ssInstanceInfo einfo = {sizeof einfo, 0, NULL, 0, 0, NULL, NULL, 0};
	void *ei = eng->model->create(&e.cfg, &host.host, &einfo, err, sizeof err);
	HT_CHECK(ei, "engine create: %s", err);
	double ech[8];
	{
		ssBodyState b[2];
		ht_body(&b[0], 0.0, 0.0, 2000.0, 2500.0, 25000.0);
		ht_body(&b[1], 5.0, 0.0, 500.0, 50.0, 200.0);
		ssWrench w[2] = {{{0}, {0}}, {{0}, {0}}};
		ssEvalContext ctx = {.structSize = sizeof ctx, .t = 0.0, .bodyCount = 2, .bodies = b, .wrenches = w, .channels = ech};
		eng->model->evaluate(ei, &ctx);
	}
	const double k = 1.2, ma = 3.2, pk = 1.5e7, tk = 3400.0, R = 330.0, sa = 0.14, r1 = 0.5;
	const double thrust = ech[0];

	/* --- X -> 0 ------------------------------------------------------------------------ */
	/* Independent exit state (isentropic, not eq 18's closed form): Te, pe, rho_e, ue. */
	double te = tk / (1.0 + 0.5 * (k - 1.0) * ma * ma);
	double pe = pk * pow(te / tk, k / (k - 1.0));
	double rhoe = pe / (R * te), ue = ma * sqrt(k * R * te);
	double firstLimit = rhoe * ue * ue * sa + pe * sa; /* exit momentum + pressure force */
	HT_CHECK(ht_rel(firstLimit, thrust) < 1e-12, "engine vacuum thrust %.12g vs exit momentum + pressure %.12g",
	         thrust, firstLimit);
	/* the second term of eq 15 at X = 0 (f = 0): k Ma^2 Pa Sa [A/(A-2)] sqrt(2/(k+1)) sqrt(...) */
	double A = k * (k - 1.0) * ma * ma;
	double second0 = k * ma * ma * pe * sa * A / (A - 2.0) * sqrt(2.0 / (k + 1.0)) *
	                 sqrt(0.5 * (k - 1.0) + 2.0 / (ma * ma) + 2.0 / ((k - 1.0) * ma * ma * ma * ma));
	double F0 = f1x_at(inst, 0.0, NULL);
	/* at X = 0 exactly: both brackets are 1; round-off only (1e-12) */
	HT_CHECK(ht_rel(F0 - second0, firstLimit) < 1e-12, "X=0: first term %.12g vs %.12g", F0 - second0, firstLimit);
	/* X -> 0: F1x(X) -> F1x(0) from below; the deficit is ~ c1 f^a + c2 f^b with f ~ (X/r1)^2, so
	 * it shrinks like (X/r1)^(2b) (b = 0.229): at X = 1e-30 r1 it is ~1e-14 of F0 */
	double prevDef = HUGE_VAL;
	for (int j = 1; j <= 30; ++j) {
		double X = r1 * pow(10.0, -j);
		double def = F0 - f1x_at(inst, X, NULL);
		HT_CHECK(def > -1e-9 * F0 && def <= prevDef, "X = %g: deficit %g not shrinking (prev %g)", X, def, prevDef);
		prevDef = def;
	}
	double b = 0.5 * A - 1.0;
	HT_CHECK(prevDef / F0 < 1e-12 && prevDef / F0 < 10.0 * pow(1e-60, b), "deficit at 1e-30 r1: %g", prevDef / F0);

	/* --- X -> infinity -------------------------------------------------------------------- */
	/* 1 - f^c = 1 - (1 + (r1/X)^2)^-c ~ c (r1/X)^2 - c(c+1)/2 (r1/X)^4: at X = 1e3 r1 the
	 * asymptote k Ma^2 Pa Sa (c1 a + c2 b)(r1/X)^2 holds to (a+1)/2 (r1/X)^2 ~ 2e-6 relative;
	 * 1e-4 allows for the cancellation in 1 - f^c (eps / 1e-6 ~ 2e-10). */
	double c1 = 1.0 + 1.0 / (k * ma * ma);
	double c2 = second0 / (k * ma * ma * pe * sa);
	double a = 0.5 * A + 1.0;
	for (double ratio = 1e3; ratio <= 1e5; ratio *= 10.0) {
		double X = ratio * r1;
		double asym = k * ma * ma * pe * sa * (c1 * a + c2 * b) / (ratio * ratio);
		double F = f1x_at(inst, X, NULL);
		HT_CHECK(ht_rel(F, asym) < 1e-4, "X = %g r1: F1x %.9g vs asymptote %.9g", ratio, F, asym);
	}
	HT_CHECK(f1x_at(inst, 1e8 * r1, NULL) < 1e-15 * F0, "F1x does not vanish at X = 1e8 r1");

	/* --- continuous and strictly decreasing ------------------------------------------- */
	int n = 20000;
	double prev = F0, Xprev = 0.0;
	for (int i = 0; i <= n; ++i) {
		double X = r1 * pow(10.0, -6.0 + 9.0 * i / n);
		double F = f1x_at(inst, X, NULL);
		HT_CHECK(F < prev, "not decreasing at X = %g (%.17g after %.17g at %g)", X, F, prev, Xprev);
		/* continuity: the change over a relative step h shrinks with h (Hoelder exponent
		 * >= 2b at worst, Lipschitz away from 0): |dF(1e-10)| <= 1e-3 |dF(1e-4)| + round-off */
		if (i % 1000 == 0) {
			double d1 = fabs(f1x_at(inst, X * (1.0 + 1e-4), NULL) - F);
			double d2 = fabs(f1x_at(inst, X * (1.0 + 1e-10), NULL) - F);
			HT_CHECK(d2 <= 1e-3 * d1 + 1e-13 * F0, "jump at X = %g: %g vs %g", X, d2, d1);
		}
		prev = F;
		Xprev = X;
	}

	/* --- wrenches and channels ------------------------------------------------------- */
	{
		double X = 0.8;
		ssBodyState bs[2];
		ht_body(&bs[0], 0.0, 0.0, 2000.0, 2500.0, 25000.0);
		ht_body(&bs[1], ht_upper_x(X), 0.0, 500.0, 50.0, 200.0);
		const double st[2] = {3.0e5, 2500.0};
		htPlumeOut o;
		ht_plume_eval(plu, inst, 0.0, bs, st, &o);
		double F = o.ch[channel("F1x")];
		HT_CHECK(o.w[0].force[0] == -F, "F1x on the lower stage along -x");
		HT_CHECK(ht_rel(o.ch[channel("X")], X) < 1e-12, "X channel %.15g", o.ch[channel("X")]);
		HT_CHECK(ht_rel(o.ch[channel("volume")], 0.5 + 0.785 * (X - HT_MATED)) < 1e-12, "volume channel");
		double f2 = 3.0e5 * (0.785 - sa);
		HT_CHECK(ht_rel(o.w[1].force[0], f2) < 1e-14 && ht_rel(o.ch[channel("F2x")], f2) < 1e-14,
		         "F2x = PM (S2 - n Sa): %.15g vs %.15g", o.w[1].force[0], f2);
		/* lateral PM S1y, PM S1z at the dome point (1, 0, 0): moments r x F = (0, -Fz, Fy) */
		double fy = 3.0e5 * 0.01, fz = 3.0e5 * -0.02;
		HT_CHECK(o.w[0].force[1] == fy && o.w[0].force[2] == fz, "lateral forces");
		HT_CHECK(ht_rel(o.w[0].moment[1], -HT_DOME * fz) < 1e-14 && ht_rel(o.w[0].moment[2], HT_DOME * fy) < 1e-14,
		         "lateral moments");
		HT_CHECK(o.w[1].force[1] == 0.0 && o.w[1].moment[1] == 0.0 && o.w[1].moment[2] == 0.0, "upper lateral");
		/* a pitched lower stage: X is measured along its axis. Rotate it by 10 deg about z:
		 * then X = (P_n - P_d) . x_lower. */
		double th = 10.0 * M_PI / 180.0, c = cos(th), s = sin(th);
		bs[0].dcm[0][0] = c;
		bs[0].dcm[0][1] = -s;
		bs[0].dcm[1][0] = s;
		bs[0].dcm[1][1] = c;
		ht_plume_eval(plu, inst, 0.0, bs, st, &o);
		double dx = ht_upper_x(X) + HT_NOZZLE - HT_DOME * c, dy = -HT_DOME * s;
		HT_CHECK(ht_rel(o.ch[channel("X")], dx * c + dy * s) < 1e-12, "X with a pitched lower stage");
	}
	plu->model->destroy(inst);
	eng->model->destroy(ei);
	if (ht_failures)
		fprintf(stderr, "%d failure(s)\n", ht_failures);
	else
		printf("hotsep_impingement: all checks passed (F1x(0) = %.6g N, thrust %.6g N)\n", F0, thrust);
	return ht_failures ? 1 : 0;
}
