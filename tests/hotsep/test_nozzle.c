/*
 * engine plugin: isentropic nozzle relations of eq 18 against standard table values,
 * derivation rules, thrust and mass flow, build-up law and mass change; plume refusals
 * (b <= 0, an engine with a build-up table).
 */
#include "hotsep_common.h"

/* Standard isentropic flow table, k = 1.4 (NACA Report 1135, Table I), values as printed.
 * The check is that our value rounds to the printed one: |ours - table| <= half a unit of
 * the last printed digit (tol below). */
typedef struct tableRow {
	double mach, pp0, pp0tol, tt0, tt0tol, aas, aastol;
} tableRow;
static const tableRow table14[] = {
	{2.0, 0.1278, 0.5e-4, 0.5556, 0.5e-4, 1.688, 0.5e-3},
	{3.0, 0.02722, 0.5e-5, 0.3571, 0.5e-4, 4.235, 0.5e-3},
	{4.0, 0.006586, 0.5e-6, 0.2381, 0.5e-4, 10.72, 0.5e-2},
};
/* Mass-flow function sqrt(k) (2/(k+1))^((k+1)/(2(k-1))) for k = 1.4: 0.6847 (4 digits). */
static const double gamma14 = 0.6847, gamma14tol = 0.5e-4;

static void eval_engine(const ssPluginDescriptor *d, void *inst, double t, double *ch, ssWrench *w)
{
	ssBodyState b[2];
	ht_body(&b[0], 0.0, 0.0, 2000.0, 2500.0, 25000.0);
	ht_body(&b[1], 5.0, 0.0, 500.0, 50.0, 200.0);
	memset(w, 0, 2 * sizeof *w);
	ssEvalContext ctx = {.structSize = sizeof ctx, .t = t, .bodyCount = 2, .bodies = b, .wrenches = w, .channels = ch};
	int rc = d->model->evaluate(inst, &ctx);
	HT_CHECK(rc == 0, "engine evaluate failed");
}

static void test_table(const ssPluginDescriptor *eng)
{
	for (size_t r = 0; r < sizeof table14 / sizeof table14[0]; ++r) {
		const tableRow *row = &table14[r];
		htHost host;
		ht_host_init(&host);
		htConfig c;
		ht_config_init(&c, eng, "e");
		ht_set_body(&c, "body", 1);
		ht_set(&c, "k", 1.4);
		ht_set(&c, "exit_mach", row->mach);
		ht_set(&c, "chamber_pressure", 1.0e6);
		ht_set(&c, "exit_area", 1.0);
		ht_set(&c, "chamber_temperature", 300.0);
		ht_set(&c, "gas_constant", 287.0);
		ht_set(&c, "ignition_time", -1.0);
		ssInstanceInfo info = {sizeof info, 0, NULL, 0, 0, NULL, NULL, 0};
		char err[256] = "";
		void *e = eng->model->create(&c.cfg, &host.host, &info, err, sizeof err);
		HT_CHECK(e != NULL, "create: %s", err);
		if (!e)
			continue;
		HT_CHECK(info.channelCount == 6, "engine channels %d", info.channelCount);
		double ch[8];
		ssWrench w[2];
		eval_engine(eng, e, 0.0, ch, w);
		double pa = ch[4], mdot = ch[1], thrust = ch[0];
		/* Pa/Pk (eq 18) against the table */
		HT_CHECK(fabs(pa / 1.0e6 - row->pp0) <= row->pp0tol, "M %g: p/p0 %.7g vs table %.7g", row->mach,
		         pa / 1.0e6, row->pp0);
		/* S*: mdot = kO Pk S* / sqrt(R Tk); recover Sa/S* with the exact kO and compare with
		 * the table's A/A* (eq 18) */
		double kO = sqrt(1.4) * pow(2.0 / 2.4, 2.4 / 0.8);
		HT_CHECK(fabs(kO - gamma14) <= gamma14tol, "kO %.7g vs table %.7g", kO, gamma14);
		double st = mdot * sqrt(287.0 * 300.0) / (kO * 1.0e6);
		HT_CHECK(fabs(1.0 / st - row->aas) <= row->aastol * (1.0 + 1e-9), "M %g: A/A* %.7g vs table %.7g", row->mach,
		         1.0 / st, row->aas);
		/* Thrust = mdot ue + Pa Sa with ue = M sqrt(k R T), T from the table's T/T0. The
		 * table-based value carries the rounding of the printed entries: relative error at
		 * most rel(A/A*) + rel(kO) + rel(T/T0)/2 on mdot ue and rel(p/p0) on Pa Sa, so the
		 * sum of those half-unit relative roundings bounds the difference. */
		double bound = row->pp0tol / row->pp0 + 0.5 * row->tt0tol / row->tt0 + row->aastol / row->aas +
		               gamma14tol / gamma14;
		double ue = row->mach * sqrt(1.4 * 287.0 * 300.0 * row->tt0);
		double mdotTab = gamma14 * 1.0e6 * (1.0 / row->aas) / sqrt(287.0 * 300.0);
		double thrustTab = mdotTab * ue + row->pp0 * 1.0e6 * 1.0;
		HT_CHECK(ht_rel(thrust, thrustTab) <= bound, "M %g: thrust %.9g vs table-based %.9g (rel %.2g > %.2g)",
		         row->mach, thrust, thrustTab, ht_rel(thrust, thrustTab), bound);
		/* exact identity mdot ue + Pa Sa = Pa Sa (k Ma^2 + 1) with our own isentropic ue */
		double te = 300.0 / (1.0 + 0.2 * row->mach * row->mach);
		double ueExact = row->mach * sqrt(1.4 * 287.0 * te);
		HT_CHECK(ht_rel(thrust, mdot * ueExact + pa * 1.0) < 1e-12, "momentum identity rel %.3g",
		         ht_rel(thrust, mdot * ueExact + pa));
		/* force along +x_B at the default position (0): no moment */
		HT_CHECK(w[1].force[0] == thrust && w[1].force[1] == 0.0 && w[1].moment[1] == 0.0 &&
		             w[0].force[0] == 0.0,
		         "engine wrench");
		eng->model->destroy(e);
	}
}

static void *make_engine(const ssPluginDescriptor *eng, htConfig *c, htHost *host, char *err, size_t n)
{
	ssInstanceInfo info = {sizeof info, 0, NULL, 0, 0, NULL, NULL, 0};
	return eng->model->create(&c->cfg, &host->host, &info, err, n);
}

static void test_derivation(const ssPluginDescriptor *eng)
{
	htHost host;
	ht_host_init(&host);
	htConfig a, b, c;
	char err[256];
	double ch[8], ch2[8];
	ssWrench w[2];
	/* exit area -> throat area and throat area -> exit area give the same engine */
	ht_engine_config(&a, eng);
	void *ea = make_engine(eng, &a, &host, err, sizeof err);
	HT_CHECK(ea, "create a: %s", err);
	double ar = 3.2 * pow(1.1, 5.5) / pow(1.0 + 0.1 * 3.2 * 3.2, 5.5); /* throat over exit area, k = 1.2 */
	ht_engine_config(&b, eng);
	b.given[ht_param(eng, "exit_area")] = 0;
	b.store[ht_param(eng, "exit_area")][0] = 0.0;
	ht_set(&b, "throat_area", 0.14 * ar);
	double pr = pow(1.0 + 0.1 * 3.2 * 3.2, 6.0); /* Pk/Pa, k = 1.2 */
	b.store[ht_param(eng, "chamber_pressure")][0] = 0.0;
	ht_set(&b, "exit_pressure", 1.5e7 / pr);
	void *eb = make_engine(eng, &b, &host, err, sizeof err);
	HT_CHECK(eb, "create b: %s", err);
	if (ea && eb) {
		eval_engine(eng, ea, 0.0, ch, w);
		eval_engine(eng, eb, 0.0, ch2, w);
		for (int i = 0; i < 6; ++i)
			HT_CHECK(ht_rel(ch[i], ch2[i]) < 1e-12, "derivation channel %d: %.15g vs %.15g", i, ch[i], ch2[i]);
	}
	if (ea)
		eng->model->destroy(ea);
	if (eb)
		eng->model->destroy(eb);
	/* inconsistent pair refused, with the reason */
	ht_engine_config(&c, eng);
	ht_set(&c, "exit_pressure", 1.5e7 / pr * 1.01);
	err[0] = 0;
	void *ec = make_engine(eng, &c, &host, err, sizeof err);
	HT_CHECK(ec == NULL && strstr(err, "eq 18"), "inconsistent Pk/Pa accepted (err '%s')", err);
	if (ec)
		eng->model->destroy(ec);
	/* a consistent pair is accepted */
	ht_engine_config(&c, eng);
	ht_set(&c, "throat_area", 0.14 * ar * (1.0 + 1e-5));
	ec = make_engine(eng, &c, &host, err, sizeof err);
	HT_CHECK(ec != NULL, "consistent pair refused: %s", err);
	if (ec)
		eng->model->destroy(ec);
}

static void test_buildup_mass(const ssPluginDescriptor *eng)
{
	htHost host;
	ht_host_init(&host);
	htConfig c;
	char err[256];
	double ch[8];
	ssWrench w[2];
	ht_engine_config(&c, eng);
	ht_set(&c, "ignition_time", 0.1);
	ht_set(&c, "ramp_time", 0.2);
	ht_set(&c, "burn_time", 1.0);
	ht_set3(&c, "position", -2.0, 0.1, 0.0);
	void *e = make_engine(eng, &c, &host, err, sizeof err);
	HT_CHECK(e, "create: %s", err);
	if (!e)
		return;
	eval_engine(eng, e, 0.0, ch, w); /* level 0, reads I/m = (0.1, 0.4, 0.4) */
	double full, mdot;
	eval_engine(eng, e, 0.5, ch, w);
	full = ch[0];
	mdot = ch[1];
	HT_CHECK(ch[2] == 1.0, "level at 0.5 s = %g", ch[2]);
	/* moment of the thrust at r = (-2, 0.1, 0): M = r x F = (0, 0, -0.1 F) */
	HT_CHECK(ht_rel(w[1].moment[2], -0.1 * full) < 1e-14 && w[1].moment[1] == 0.0, "thrust moment");
	eval_engine(eng, e, 0.2, ch, w);
	HT_CHECK(fabs(ch[2] - 0.5) < 1e-14 && ht_rel(ch[0], 0.5 * full) < 1e-14, "ramp mid level %g", ch[2]);
	eval_engine(eng, e, 1.2, ch, w);
	HT_CHECK(ch[0] == 0.0, "thrust after burn %g", ch[0]);
	/* burnt mass: exact integral of the ramp, 0.5*0.2 + (tau - 0.2) */
	ssMassChange mc;
	const double ts[] = {0.05, 0.15, 0.25, 0.7, 1.05, 2.0}; /* off the kinks 0.1, 0.3, 1.1 */
	for (size_t i = 0; i < sizeof ts / sizeof ts[0]; ++i) {
		double tau = fmin(fmax(ts[i] - 0.1, 0.0), 1.0);
		double integ = tau < 0.2 ? 0.5 * tau * tau / 0.2 : 0.1 + (tau - 0.2);
		int rc = eng->model->massChange(e, 1, ts[i], &mc);
		HT_CHECK(rc == 1, "massChange rc");
		HT_CHECK(fabs(mc.mass + mdot * integ) <= 1e-12 * mdot, "t %g: burnt %.15g vs %.15g", ts[i], -mc.mass,
		         mdot * integ);
		/* inertia scaled with mass: dI = (I/m) dm with I/m of the body state (0.1, 0.4, 0.4) */
		HT_CHECK(fabs(mc.inertia[0] - 0.1 * mc.mass) < 1e-12 * mdot &&
		             fabs(mc.inertia[1] - 0.4 * mc.mass) < 1e-12 * mdot &&
		             fabs(mc.inertiaRate[2] - 0.4 * mc.massRate) < 1e-12 * mdot,
		         "inertia scaling");
		/* massRate is the derivative of mass: central difference, h = 1e-6 s, away from the
		 * kinks at 0.1, 0.3, 1.1 s; the ramp is quadratic so the difference is exact up to
		 * round-off ~ eps mdot / h = 2e-10 mdot */
		ssMassChange m1, m2;
		eng->model->massChange(e, 1, ts[i] - 1e-6, &m1);
		eng->model->massChange(e, 1, ts[i] + 1e-6, &m2);
		HT_CHECK(fabs((m2.mass - m1.mass) / 2e-6 - mc.massRate) < 1e-8 * mdot, "t %g: massRate %.12g vs %.12g",
		         ts[i], mc.massRate, (m2.mass - m1.mass) / 2e-6);
	}
	HT_CHECK(eng->model->massChange(e, 0, 0.5, &mc) == 0, "massChange for the other body");
	double bp[8];
	int nb = eng->model->breakpoints(e, bp, 8);
	HT_CHECK(nb == 3 && bp[0] == 0.1 && fabs(bp[1] - 0.3) < 1e-15 && fabs(bp[2] - 1.1) < 1e-15, "breakpoints");
	eng->model->destroy(e);

	/* a build-up table: level and burnt mass (exact piecewise-linear integral) */
	const double tab[] = {0.0, 0.0, 0.05, 0.8, 0.1, 1.0};
	ht_engine_config(&c, eng);
	ht_set(&c, "ignition_time", 0.0);
	ht_set(&c, "buildup_mode", 1);
	ht_set_table(&c, "buildup", 3, 2, tab);
	ht_set3(&c, "inertia_per_mass", 0.2, 0.3, 0.3);
	e = make_engine(eng, &c, &host, err, sizeof err);
	HT_CHECK(e, "create table: %s", err);
	if (!e)
		return;
	eval_engine(eng, e, 0.075, ch, w);
	HT_CHECK(fabs(ch[2] - 0.9) < 1e-14, "table level %g", ch[2]);
	eng->model->massChange(e, 1, 0.2, &mc);
	double integ = 0.5 * 0.8 * 0.05 + 0.5 * (0.8 + 1.0) * 0.05 + 0.1;
	HT_CHECK(fabs(-mc.mass - mdot * integ) < 1e-12 * mdot, "table burnt %.15g vs %.15g", -mc.mass, mdot * integ);
	HT_CHECK(fabs(mc.inertia[0] - 0.2 * mc.mass) < 1e-12 * mdot && mc.inertia[3] == 0.0, "given inertia_per_mass");
	eng->model->destroy(e);
}

static void test_plume_refusals(const ssPluginDescriptor *eng, const ssPluginDescriptor *plu)
{
	const double machs[] = {1.8, 2.0};
	for (int i = 0; i < 2; ++i) {
		htHost host;
		ht_host_init(&host);
		htConfig e, p;
		ht_engine_config(&e, eng);
		ht_set(&e, "k", 1.4);
		ht_set(&e, "exit_mach", machs[i]); /* k(k-1)Ma^2 = 1.81 (refused), 2.24 (accepted) */
		ht_host_add(&host, &e);
		ht_config_init(&p, plu, "plume");
		ht_set_text(&p, "engine", "main_engine");
		ht_set_body(&p, "lower", 0);
		ht_set_body(&p, "upper", 1);
		ht_set(&p, "nozzle_station", -2.0);
		ht_set(&p, "dome_station", 1.0);
		ht_set(&p, "mated_distance", 0.3);
		ht_set(&p, "dome_radius", 0.5);
		ht_set(&p, "initial_volume", 0.5);
		ht_set(&p, "cavity_area", 0.785);
		ht_set(&p, "upper_aft_area", 0.785);
		ht_set(&p, "gap_d1", 1.0);
		ht_set(&p, "gap_d2", 1.0);
		ssInstanceInfo info = {sizeof info, 0, NULL, 0, 0, NULL, NULL, 0};
		char err[512] = "";
		void *inst = plu->model->create(&p.cfg, &host.host, &info, err, sizeof err);
		if (i == 0) {
			HT_CHECK(inst == NULL && strstr(err, "k(k-1)Ma^2 > 2"), "b <= 0 not refused with its reason: '%s'",
			         err);
		} else {
			HT_CHECK(inst != NULL, "b > 0 refused: %s", err);
			HT_CHECK(info.stateCount == 2 && info.eventCount == 1, "plume info");
		}
		if (inst)
			plu->model->destroy(inst);
		/* an engine with a build-up table: refused, the plume cannot read tables */
		if (i == 1) {
			const double tab[] = {0.0, 1.0};
			ht_set(&e, "buildup_mode", 1);
			ht_set_table(&e, "buildup", 1, 2, tab);
			inst = plu->model->create(&p.cfg, &host.host, &info, err, sizeof err);
			HT_CHECK(inst == NULL && strstr(err, "buildup"), "table engine accepted: '%s'", err);
			if (inst)
				plu->model->destroy(inst);
			/* unknown engine name */
			ht_set_text(&p, "engine", "nope");
			inst = plu->model->create(&p.cfg, &host.host, &info, err, sizeof err);
			HT_CHECK(inst == NULL && strstr(err, "nope"), "unknown engine accepted: '%s'", err);
			if (inst)
				plu->model->destroy(inst);
		}
	}
}

int main(void)
{
	const ssPluginDescriptor *eng = ht_load("engine");
	const ssPluginDescriptor *plu = ht_load("plume");
	test_table(eng);
	test_derivation(eng);
	test_buildup_mass(eng);
	test_plume_refusals(eng, plu);
	if (ht_failures)
		fprintf(stderr, "%d failure(s)\n", ht_failures);
	else
		printf("hotsep_nozzle: all checks passed\n");
	return ht_failures ? 1 : 0;
}
