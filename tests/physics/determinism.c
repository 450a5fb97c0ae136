/*
 * Determinism: the same scenario run twice in one process gives bit-identical histories and
 * outcomes (no hidden state in the core or the integrators between runs), which Monte
 * Carlo replay (--sample) relies on.
 */
#include "sstest.h"

int main(void)
{
	setenv("STAGESEP_PLUGIN_PATH", SS_TESTKIT_DIR, 1);
	ssRegistry *reg = ssCreateRegistry(1);
	const char *text =
		"name: determinism\n"
		"time: {end: 3 s, output_step: 10 ms}\n"
		"bodies:\n"
		"  - {name: a, mass: 50 kg, inertia: {Ix: 5, Iy: 20, Iz: 22, Ixy: 1, Ixz: -0.5, Iyz: 0.3}, initial: {rate: [3, 0.2, -0.1]}}\n"
		"  - {name: b, mass: 10 kg, inertia: {Ix: 1, Iy: 3, Iz: 3}, initial: {position: [2, 0, 0], rate: [-1, 0.5, 0.4]}}\n"
		"forces:\n"
		"  - {plugin: testkit, body: b, force: [10, 3, -2], t_on: 0.5 s}\n";
	char *path = sst_write_temp(text);
	ssScenario *s = sst_load(path, reg);
	SST_CHECK(s != NULL, "loads");
	if (!s) return 1;
	sstRun r1, r2;
	SST_CHECK(sst_run(s, &r1) == 0, "first run");
	SST_CHECK(sst_run(s, &r2) == 0, "second run");
	SST_CHECK(r1.rows == r2.rows && r1.cols == r2.cols && r1.rows > 0, "same shape");
	if (r1.rows == r2.rows && r1.cols == r2.cols)
		SST_CHECK(memcmp(r1.data, r2.data, sizeof(double) * (size_t)r1.rows * (size_t)r1.cols) == 0,
		          "histories bit-identical");
	SST_CHECK(memcmp(r1.out.final, r2.out.final, sizeof r1.out.final) == 0, "final states bit-identical");
	SST_CHECK(r1.out.stats.evaluations == r2.out.stats.evaluations, "same number of evaluations");
	sst_free(&r1);
	sst_free(&r2);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	unlink(path);
	free(path);
	return sst_finish(sst_failures);
}
