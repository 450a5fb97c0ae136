/*
 * Time-varying inertia: I w' + I' w + w x (I w) = M (PHYSICS.md 2). With no moment, the
 * angular momentum is conserved even while I changes. A body spinning about its axis with
 * Ix(t) = Ix0 + k t keeps Ix p constant: p(t) = p0 Ix0 / Ix(t). Without the I' w term the
 * spin would stay p0, so the check fails on a missing or wrong-signed term.
 */
#include "sstest.h"

int main(void)
{
	setenv("STAGESEP_PLUGIN_PATH", SS_TESTKIT_DIR, 1);
	ssRegistry *reg = ssCreateRegistry(1);
	const char *text =
		"name: burning\n"
		"time: {end: 10 s, output_step: 1 s}\n"
		"integrator: {plugin: dopri5, rtol: 1e-12, atol: 1e-14}\n"
		"bodies:\n"
		"  - {name: stage, mass: 2000 kg, inertia: {Ix: 2500, Iy: 25000, Iz: 25000}, initial: {rate: [1.5, 0, 0]}}\n"
		"forces:\n"
		"  - {plugin: testkit, body: stage, inertia_rate: [-40, -300, -300], mass_rate: -10}\n";
	char *path = sst_write_temp(text);
	ssScenario *s = sst_load(path, reg);
	SST_CHECK(s != NULL, "loads");
	if (!s) return 1;
	sstRun r;
	SST_CHECK(sst_run(s, &r) == 0, "run succeeds");
	int ct = sst_col(&r, "time[s]"), cp = sst_col(&r, "stage.p[rad/s]"), cm = sst_col(&r, "stage.mass[kg]");
	double maxRel = 0;
	for (int i = 0; i < r.rows; ++i) {
		double t = sst_at(&r, i, ct);
		double pa = 1.5 * 2500 / (2500 - 40 * t);
		maxRel = fmax(maxRel, fabs(sst_at(&r, i, cp) - pa) / pa);
	}
	/* rtol 1e-12 on a smooth scalar decay: global error a few 1e-12 relative; 1e-10 bound. */
	SST_NEAR(maxRel, 0, 1e-10, "max relative error of p(t) = p0 Ix0 / Ix(t)");
	SST_NEAR(sst_at(&r, r.rows - 1, cm), 2000 - 100, 1e-9, "mass after 10 s at -10 kg/s (kg)");
	sst_free(&r);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	unlink(path);
	free(path);
	return sst_finish(sst_failures);
}
