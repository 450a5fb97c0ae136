/*
 * The scenario the campaign tests share (test_campaign.c, test_mpi.c, test_points.c): two
 * bodies pushed apart by four springs, with the mc_probe plugin (mc_probe.c) whose dispersed
 * `trigger` makes a run abort() above crashAbove and hang below hangBelow. Exits the test
 * when the file cannot be written.
 */
#ifndef SS_TEST_MC_PROBE_SCENARIO_H
#define SS_TEST_MC_PROBE_SCENARIO_H

#include <stdio.h>
#include <stdlib.h>

static void writeProbeScenario(const char *path, const char *name, double crashAbove, double hangBelow, int runs)
{
	FILE *fp = fopen(path, "w");
	if (!fp) {
		perror(path);
		exit(1);
	}
	fprintf(fp,
	        "name: %s\n"
	        "plugin_paths: [\"%s\"]\n"
	        "time: {end: 0.2 s, output_step: 10 ms}\n"
	        "integrator: {plugin: dopri5, rtol: 1e-8, atol: 1e-10}\n"
	        "bodies:\n"
	        "  - name: lower\n"
	        "    mass: {nominal: 2000 kg, tol: 2 kg}\n"
	        "    inertia: {Ix: 2500, Iy: 25000, Iz: 25000, Ixy: 0, Ixz: {nominal: 0, tol: 50}, Iyz: 0}\n"
	        "    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [1, 0, 0]}\n"
	        "  - name: upper\n"
	        "    mass: {nominal: 500 kg, tol: 2 kg}\n"
	        "    inertia: {Ix: 50, Iy: 200, Iz: 200, Ixy: 0, Ixz: 0, Iyz: 0}\n"
	        "    initial: {position: [3, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [1, 0, 0]}\n"
	        "mechanisms:\n"
	        "  - plugin: spring\n"
	        "    name: springs\n"
	        "    count: 4\n"
	        "    body_a: lower\n"
	        "    body_b: upper\n"
	        "    stiffness: {nominal: 22500 N/m, tol: 5 %%, dist: uniform}\n"
	        "    stroke: 5 cm\n"
	        "    radius: 0.5 m\n"
	        "    azimuth: 45 deg\n"
	        "    x_a: 2.5 m\n"
	        "    x_b: -0.5 m\n"
	        "forces:\n"
	        "  - plugin: mc_probe\n"
	        "    name: probe\n"
	        "    trigger: {nominal: 0, tol: 1, dist: uniform}\n"
	        "    crash_above: %.17g\n"
	        "    hang_below: %.17g\n"
	        "requirements:\n"
	        "  - {name: distance, min_distance: 3 m, at: 0.2 s}\n"
	        "monte_carlo: {runs: %d, seed: 1, sampling: mc}\n",
	        name, MC_PROBE_DIR, crashAbove, hangBelow, runs);
	fclose(fp);
}

#endif
