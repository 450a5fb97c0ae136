/*
 * The parsed scenario is const (issue 14): a Monte Carlo run hands its values to the
 * simulation (ssRunOptions.values), which applies them to the run's own copies of the
 * bodies and parameter arrays (sim/runvalues.c); nothing is written into the scenario.
 * Checks:
 *  - after runs at other values (ssMc_RunAtValues, ssMc_RunOne) every dispersed number of
 *    the parsed scenario still holds its nominal, bit for bit, and the nominal run is what
 *    it was before them;
 *  - the values do reach the run: the outcomes at values v equal, bit for bit, those of a
 *    second scenario whose text states v as the nominals (the oracle is the parser, not the
 *    code that applies values), and differ from the nominal run's;
 *  - a per-copy plugin parameter (one spring's stiffness) changes only that copy.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mc/mc.h"
#include "plugin/registry.h"
#include "sstest.h"

/* mass of the upper body, the stiffness of each of the 4 springs (per copy), the upper
 * body's initial roll rate: a body number, a per-copy plugin parameter and a state */
static void scenarioText(char *buf, size_t size, double mass, const double k[4], double rate, int dispersed)
{
	char kText[4][96], massText[96], rateText[96];
	for (int c = 0; c < 4; ++c)
		snprintf(kText[c], sizeof kText[c], dispersed ? "{nominal: %.17g N/m, tol: 5 %%}" : "%.17g N/m", k[c]);
	snprintf(massText, sizeof massText, dispersed ? "{nominal: %.17g kg, tol: 2 kg}" : "%.17g kg", mass);
	snprintf(rateText, sizeof rateText, dispersed ? "{nominal: %.17g rad/s, tol: 0.01 rad/s}" : "%.17g rad/s", rate);
	snprintf(buf, size,
	         "name: const_scenario\n"
	         "time: {end: 0.1 s, output_step: 10 ms}\n"
	         "integrator: {plugin: dopri5, rtol: 1e-9, atol: 1e-12}\n"
	         "bodies:\n"
	         "  - name: lower\n"
	         "    mass: 2000 kg\n"
	         "    inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2, Ixy: 0 kg m^2, Ixz: 0 kg m^2, Iyz: 0 kg m^2}\n"
	         "    initial: {position: [0 m, 0 m, 0 m], velocity: [0 m/s, 0 m/s, 0 m/s], euler: [0 deg, 0 deg, 0 deg], "
	         "rate: [0 rad/s, 0 rad/s, 0 rad/s]}\n"
	         "  - name: upper\n"
	         "    mass: %s\n"
	         "    inertia: {Ix: 50 kg m^2, Iy: 200 kg m^2, Iz: 200 kg m^2, Ixy: 0 kg m^2, Ixz: 0 kg m^2, Iyz: 0 kg m^2}\n"
	         "    initial: {position: [3 m, 0 m, 0 m], velocity: [0 m/s, 0 m/s, 0 m/s], euler: [0 deg, 0 deg, 0 deg], "
	         "rate: [%s, 0 rad/s, 0 rad/s]}\n"
	         "mechanisms:\n"
	         "  - plugin: spring\n"
	         "    name: springs\n"
	         "    count: 4\n"
	         "    body_a: lower\n"
	         "    body_b: upper\n"
	         "    stiffness: [%s, %s, %s, %s]\n"
	         "    stroke: 5 cm\n"
	         "    radius: 0.5 m\n"
	         "    azimuth: 45 deg\n"
	         "    x_a: 2.5 m\n"
	         "    x_b: -0.5 m\n"
	         "monte_carlo: {runs: 8, seed: 4, sampling: mc}\n",
	         massText, rateText, kText[0], kText[1], kText[2], kText[3]);
}

static ssScenario *loadText(const char *text, ssRegistry *reg)
{
	char *path = sst_write_temp(text);
	return sst_load(path, reg);
}

/* The value of each dispersion of s in the parsed scenario. */
static void nominals(const ssScenario *s, double *out)
{
	for (int k = 0; k < s->dispersionCount; ++k) {
		const double *slot = ssScenario_ValueSlot(s, &s->dispersions[k].target);
		out[k] = slot ? *slot : NAN;
	}
}

int main(void)
{
	ssRegistry *reg = ssCreateRegistry(1);
	const double k0[4] = {22500, 22500, 22500, 22500};
	char text[8192];
	scenarioText(text, sizeof text, 500, k0, 0.5, 1);
	ssScenario *s = loadText(text, reg);
	if (!s) return 1;
	enum { D = 6 }; /* mass, stiffness[0..3], rate */
	SST_CHECK(s->dispersionCount == D, "%d dispersions, want %d", s->dispersionCount, D);
	if (s->dispersionCount != D) return sst_finish(1);
	int no = ssMc_OutcomeCount(s);
	double *before = calloc((size_t)D, sizeof *before), *after = calloc((size_t)D, sizeof *after);
	double *nominalOut = calloc((size_t)no, sizeof *nominalOut), *again = calloc((size_t)no, sizeof *again);
	double *atValues = calloc((size_t)no, sizeof *atValues), *oracle = calloc((size_t)no, sizeof *oracle);
	if (!before || !after || !nominalOut || !again || !atValues || !oracle) return 1;
	nominals(s, before);
	ssRunOutcome out;
	SST_CHECK(ssMc_RunAtValues(s, before, &out, nominalOut) == 0, "nominal run: %s", out.message);

	/* one spring 30 % stiffer, the upper body 10 % heavier, another roll rate */
	double v[D];
	memcpy(v, before, sizeof v);
	int kMass = -1, kRate = -1, kSpring1 = -1;
	for (int k = 0; k < D; ++k) {
		const char *p = s->dispersions[k].path;
		if (!strcmp(p, "bodies.upper.mass")) kMass = k;
		if (!strcmp(p, "bodies.upper.initial.rate.p")) kRate = k;
		if (!strcmp(p, "mechanisms.springs.stiffness[1]")) kSpring1 = k;
	}
	SST_CHECK(kMass >= 0 && kRate >= 0 && kSpring1 >= 0, "dispersion paths (mass %d, rate %d, spring 1 %d)", kMass,
	          kRate, kSpring1);
	if (kMass < 0 || kRate < 0 || kSpring1 < 0) return sst_finish(1);
	v[kMass] = 550;
	v[kRate] = 0.75;
	v[kSpring1] = 29250;
	SST_CHECK(ssMc_RunAtValues(s, v, &out, atValues) == 0, "run at values: %s", out.message);
	char *row = NULL;
	ssDiag d;
	ssDiag_Init(&d);
	SST_CHECK(ssMc_RunOne(s, s->mcSeed, 3, 8, s->mcSampling, NULL, &out, &row, &d) == 0 && out.status == SS_RUN_OK,
	          "Monte Carlo run 3: %s", out.message);
	free(row);
	ssDiag_Free(&d);

	/* 1. the parsed scenario still holds the nominals, and the nominal run is unchanged */
	nominals(s, after);
	SST_CHECK(memcmp(before, after, sizeof(double) * D) == 0, "a run wrote into the parsed scenario");
	SST_CHECK(s->bodies[1].mass == 500 && s->bodies[1].rate[0] == 0.5, "upper body: mass %.17g, rate %.17g",
	          s->bodies[1].mass, s->bodies[1].rate[0]);
	SST_CHECK(ssMc_RunAtValues(s, before, &out, again) == 0 && memcmp(again, nominalOut, sizeof(double) * (size_t)no) == 0,
	          "the nominal run changed after runs at other values");

	/* 2. the values reach the run: equal to the scenario that states them as nominals */
	const double k1[4] = {22500, 29250, 22500, 22500};
	scenarioText(text, sizeof text, 550, k1, 0.75, 0);
	ssScenario *stated = loadText(text, reg);
	SST_CHECK(stated != NULL, "the scenario stating the values loads");
	if (stated) {
		SST_CHECK(ssMc_OutcomeCount(stated) == no, "same outcome columns");
		SST_CHECK(ssMc_RunAtValues(stated, NULL, &out, oracle) == 0, "the stated scenario runs: %s", out.message);
		int same = 1, firstDiff = -1;
		for (int c = 0; c < no; ++c)
			if (memcmp(&oracle[c], &atValues[c], sizeof(double)) != 0 && !(isnan(oracle[c]) && isnan(atValues[c]))) {
				same = 0;
				if (firstDiff < 0) firstDiff = c;
			}
		char name[128] = "";
		if (firstDiff >= 0) ssMc_OutcomeName(s, firstDiff, name, sizeof name);
		SST_CHECK(same, "outcomes at values differ from the stated scenario's (first: %s, %.17g vs %.17g)", name,
		          firstDiff >= 0 ? atValues[firstDiff] : 0.0, firstDiff >= 0 ? oracle[firstDiff] : 0.0);
		ssScenario_Destroy(stated);
	}
	int differs = 0;
	for (int c = 0; c < no; ++c) differs |= atValues[c] != nominalOut[c];
	SST_CHECK(differs, "the run at other values gave the nominal outcomes (values not applied)");
	printf("%s the parsed scenario is not written; runs at values equal the scenario stating them (%d outcomes)\n",
	       sst_failures ? "FAIL" : "ok  ", no);
	free(before);
	free(after);
	free(nominalOut);
	free(again);
	free(atValues);
	free(oracle);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	return sst_finish(sst_failures);
}
