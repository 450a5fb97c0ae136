/*
 * plume plugin: the cavity gas states PM, TM (PHYSICS.md 5), integrated here with a
 * classical RK4 at fixed body states (the plume's own rates; no core involved).
 *
 * 1. Gap closed (vent shut, X = mated distance), no heat loss, engine ramping up: the gas
 *    mass PM VM / (R TM) and internal energy PM VM / (k-1) equal their initial values plus
 *    the integrated inflow (mdot_in) and its enthalpy (cp Tk mdot_in), to 1e-9 relative.
 * 2. Constant inflow through a fixed gap: PM, TM converge to the analytic steady state where
 *    inflow equals outflow: TM = Tk, PM = Pk n S* / (c pi (d1+d2)/2 x) without heat loss, and
 *    TM = (k R mdot Tk + (k-1) CT S TCT) / (k R mdot + (k-1) CT S),
 *    PM = mdot sqrt(R TM) / (c kO pi (d1+d2)/2 x) with it.
 * 3. The volume growing with the gap (VM' = SM X') with the vent shut: adiabatic
 *    compression/expansion law P V^k / m^k = const along the inflow-free part.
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

/* Body states at time t: upper moving with X(t) = X0 + vx t along x. */
static void bodies_at(ssBodyState *b, double X0, double vx, double t)
{
	ht_body(&b[0], 0.0, 0.0, 2000.0, 2500.0, 25000.0);
	ht_body(&b[1], ht_upper_x(X0 + vx * t), vx, 500.0, 50.0, 200.0);
}

static void rates(void *inst, double t, double X0, double vx, const double *y, double *dy)
{
	ssBodyState b[2];
	bodies_at(b, X0, vx, t);
	htPlumeOut o;
	ht_plume_eval(plu, inst, t, b, y, &o);
	HT_CHECK(o.rc == 0, "evaluate failed at t %g", t);
	dy[0] = o.rates[0];
	dy[1] = o.rates[1];
}

/* RK4 from t0 to t1 in n steps. */
static void rk4(void *inst, double t0, double t1, int n, double X0, double vx, double *y)
{
	double h = (t1 - t0) / n;
	for (int i = 0; i < n; ++i) {
		double t = t0 + i * h, k1[2], k2[2], k3[2], k4[2], yt[2];
		rates(inst, t, X0, vx, y, k1);
		for (int j = 0; j < 2; ++j)
			yt[j] = y[j] + 0.5 * h * k1[j];
		rates(inst, t + 0.5 * h, X0, vx, yt, k2);
		for (int j = 0; j < 2; ++j)
			yt[j] = y[j] + 0.5 * h * k2[j];
		rates(inst, t + 0.5 * h, X0, vx, yt, k3);
		for (int j = 0; j < 2; ++j)
			yt[j] = y[j] + h * k3[j];
		rates(inst, t + h, X0, vx, yt, k4);
		for (int j = 0; j < 2; ++j)
			y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
	}
}

static void *make(htHost *host, htConfig *e, htConfig *p)
{
	memset(&info, 0, sizeof info);
	info.structSize = sizeof info;
	ht_host_init(host);
	ht_host_add(host, e);
	char err[512] = "";
	void *inst = plu->model->create(&p->cfg, &host->host, &info, err, sizeof err);
	if (!inst) {
		fprintf(stderr, "plume create: %s\n", err);
		exit(1);
	}
	return inst;
}

static const double k = 1.2, R = 330.0, Tk = 3400.0;

static double mdot_full(void)
{
	/* independent: kO from its definition, S* from eq 18's area ratio */
	double kO = sqrt(k) * pow(2.0 / (k + 1.0), (k + 1.0) / (2.0 * (k - 1.0)));
	double e = (k + 1.0) / (2.0 * (k - 1.0));
	double st = 0.14 * 3.2 * pow((k + 1.0) / 2.0, e) / pow(1.0 + 0.5 * (k - 1.0) * 3.2 * 3.2, e);
	return kO * 1.5e7 * st / sqrt(R * Tk);
}

static void test_closed(void)
{
	htHost host;
	htConfig e, p;
	ht_engine_config(&e, eng);
	ht_set(&e, "ignition_time", 0.0);
	ht_set(&e, "ramp_time", 0.01);
	ht_plume_config(&p, plu);
	ht_set(&p, "initial_pressure", 1.0e4);
	ht_set(&p, "initial_temperature", 300.0);
	void *inst = make(&host, &e, &p);
	double y[2];
	plu->model->initialStates(inst, y);
	HT_CHECK(y[0] == 1.0e4 && y[1] == 300.0, "initial states");
	const double V = 0.5, md = mdot_full();
	double m0 = y[0] * V / (R * y[1]), U0 = y[0] * V / (k - 1.0);
	/* steps: h = 1e-6 s, landing on the ramp end (0.01 s) where the inflow has a kink. RK4's
	 * error on PM is zero (PM is a polynomial of degree <= 2 in t here) and on TM is O(h^4):
	 * the gas-mass time scale is >= ~1e-4 s at the start (m0 / mdot_in while it ramps), so the
	 * local error (h/tau)^5 ~ 1e-10 per step near the start, far below where it matters later;
	 * halving h below changes the result by < 1e-12. The 1e-9 requirement is from the issue. */
	const double tCheck[] = {0.002, 0.01, 0.03};
	double t = 0.0;
	for (int c = 0; c < 3; ++c) {
		double t1 = tCheck[c];
		rk4(inst, t, t1, (int)lround((t1 - t) / 1e-6), HT_MATED, 0.0, y);
		t = t1;
		double tau = t1;
		double Min = md * (tau < 0.01 ? 0.5 * tau * tau / 0.01 : 0.005 + (tau - 0.01)); /* exact inflow */
		double m = y[0] * V / (R * y[1]);
		double U = y[0] * V / (k - 1.0);
		double cp = k * R / (k - 1.0);
		HT_CHECK(ht_rel(m, m0 + Min) < 1e-9, "t %g: gas mass %.15g vs m0 + inflow %.15g (rel %.2g)", t1, m,
		         m0 + Min, ht_rel(m, m0 + Min));
		HT_CHECK(ht_rel(U, U0 + cp * Tk * Min) < 1e-9, "t %g: energy %.15g vs %.15g (rel %.2g)", t1, U,
		         U0 + cp * Tk * Min, ht_rel(U, U0 + cp * Tk * Min));
		/* channels */
		ssBodyState b[2];
		bodies_at(b, HT_MATED, 0.0, t1);
		htPlumeOut o;
		ht_plume_eval(plu, inst, t1, b, y, &o);
		HT_CHECK(o.ch[channel("mdot_out")] == 0.0, "outflow with the gap closed");
		HT_CHECK(ht_rel(o.ch[channel("gas_mass")], m) < 1e-14, "gas_mass channel");
		HT_CHECK(ht_rel(o.ch[channel("mdot_in")], md * fmin(t1 / 0.01, 1.0)) < 1e-12, "mdot_in channel %.12g vs %.12g",
		         o.ch[channel("mdot_in")], md * fmin(t1 / 0.01, 1.0));
		if (c == 2)
			printf("closed cavity: t %g s, PM %.6g Pa, TM %.6g K, mass rel err %.2g, energy rel err %.2g\n", t1,
			       y[0], y[1], ht_rel(m, m0 + Min), ht_rel(U, U0 + cp * Tk * Min));
	}
	plu->model->destroy(inst);
}

static void test_steady(double ct, double sct)
{
	htHost host;
	htConfig e, p;
	ht_engine_config(&e, eng); /* full level from t = -1 s: constant inflow */
	ht_plume_config(&p, plu);
	const double x = 0.05, cd = 0.9, tct = 300.0;
	ht_set(&p, "discharge_coefficient", cd);
	ht_set(&p, "heat_transfer_coefficient", ct);
	ht_set(&p, "heat_area", sct);
	ht_set(&p, "wall_temperature", tct);
	void *inst = make(&host, &e, &p);
	double y[2];
	plu->model->initialStates(inst, y);
	const double md = mdot_full();
	const double kO = sqrt(k) * pow(2.0 / (k + 1.0), (k + 1.0) / (2.0 * (k - 1.0)));
	const double area = cd * M_PI * 1.0 * x; /* c pi (d1+d2)/2 x, d1+d2 = 2 m */
	double tmSS = (k * R * md * Tk + (k - 1.0) * ct * sct * tct) / (k * R * md + (k - 1.0) * ct * sct);
	double pmSS = md * sqrt(R * tmSS) / (kO * area);
	/* Relaxation time ~ gas mass / mdot = pmSS V / (R Tk md) ~ 5 ms; 0.4 s is > 60 of them, so
	 * the transient is below e^-60; what remains is RK4 round-off, ~1e-13. Tolerance 1e-9. */
	rk4(inst, 0.0, 0.4, 40000, HT_MATED + x, 0.0, y);
	HT_CHECK(ht_rel(y[0], pmSS) < 1e-9, "CT %g: PM %.12g vs steady %.12g (rel %.2g)", ct, y[0], pmSS,
	         ht_rel(y[0], pmSS));
	HT_CHECK(ht_rel(y[1], tmSS) < 1e-9, "CT %g: TM %.12g vs steady %.12g (rel %.2g)", ct, y[1], tmSS,
	         ht_rel(y[1], tmSS));
	ssBodyState b[2];
	bodies_at(b, HT_MATED + x, 0.0, 0.4);
	htPlumeOut o;
	ht_plume_eval(plu, inst, 0.4, b, y, &o);
	HT_CHECK(ht_rel(o.ch[channel("mdot_out")], o.ch[channel("mdot_in")]) < 1e-9, "outflow %.12g vs inflow %.12g",
	         o.ch[channel("mdot_out")], o.ch[channel("mdot_in")]);
	printf("steady state (CT %g): PM %.9g Pa (analytic %.9g), TM %.9g K (analytic %.9g)\n", ct, y[0], pmSS, y[1],
	       tmSS);
	plu->model->destroy(inst);
}

static void test_moving_closed(void)
{
	/* engine off (ignition after the interval), vent shut, no heat loss, the upper stage
	 * moving: the gas expands with VM = V0 + SM (X - Xc), X' = +-2 m/s. Then
	 * PM VM^k = const and TM VM^(k-1) = const (isentropic, closed system). The vent opens
	 * when X > Xc, so move towards the lower stage (X < Xc): a compression. */
	htHost host;
	htConfig e, p;
	ht_engine_config(&e, eng);
	ht_set(&e, "ignition_time", 10.0);
	ht_plume_config(&p, plu);
	ht_set(&p, "initial_pressure", 2.0e4);
	void *inst = make(&host, &e, &p);
	double y[2];
	plu->model->initialStates(inst, y);
	const double V0 = 0.5, SM = 0.785, vx = -2.0, T = 0.1; /* X goes from 0.3 to 0.1 m */
	rk4(inst, 0.0, T, 10000, HT_MATED, vx, y);
	double V1 = V0 + SM * vx * T;
	double pExp = 2.0e4 * pow(V0 / V1, k), tExp = 300.0 * pow(V0 / V1, k - 1.0);
	/* smooth ODE, h = 1e-5 s over a 0.1 s compression by 1.46x: RK4 error ~1e-14 */
	HT_CHECK(ht_rel(y[0], pExp) < 1e-9 && ht_rel(y[1], tExp) < 1e-9, "isentropic: PM %.12g vs %.12g, TM %.12g vs %.12g",
	         y[0], pExp, y[1], tExp);
	plu->model->destroy(inst);
}

int main(void)
{
	eng = ht_load("engine");
	plu = ht_load("plume");
	test_closed();
	test_steady(0.0, 0.0);
	test_steady(2000.0, 5.0);
	test_moving_closed();
	if (ht_failures)
		fprintf(stderr, "%d failure(s)\n", ht_failures);
	else
		printf("hotsep_cavity: all checks passed\n");
	return ht_failures ? 1 : 0;
}
