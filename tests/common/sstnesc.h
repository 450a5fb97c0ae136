/*
 * Reading the NESC 6-DOF check cases (NASA/TM-2015-218675) from
 * ../shared/verification/nesc, which stays beside the project, never copied into it: a
 * number of a case's json by its path, the tumbling brick's mass properties and initial
 * body rates (cases 2 and 3 share them), the rows of a reference time history, and the
 * angle wrap for comparing Euler angles. Header-only, for tests/aero and tests/physics.
 */
#ifndef SS_TEST_NESC_H
#define SS_TEST_NESC_H

#include <libfyaml.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "sstest.h"

/** The number at path (e.g. "/mass_properties/mass/value") of doc, read from file; NaN and
 *  a counted failure when it is missing. */
static inline double sst_nescNumber(struct fy_document *doc, const char *file, const char *path)
{
	struct fy_node *n = fy_node_by_path(fy_document_root(doc), path, (size_t)-1, FYNWF_DONT_FOLLOW);
	const char *txt = n ? fy_node_get_scalar0(n) : NULL;
	if (!txt) {
		fprintf(stderr, "%s has no %s\n", file, path);
		sst_failures++;
		return NAN;
	}
	return strtod(txt, NULL);
}

/** The brick of a case: SI, inertia in stagesep's order Ix, Iy, Iz, Ixy, Ixz, Iyz (the json
 *  names the products Ixy, Izx, Iyz), initial rates wrt inertial space in body axes. */
typedef struct sstNescBrick {
	double mass, inertia[6], rate[3], duration;
} sstNescBrick;

static inline void sst_nescBrick(struct fy_document *doc, const char *file, sstNescBrick *b)
{
	static const char *const keys[6] = {"Ixx", "Iyy", "Izz", "Ixy", "Izx", "Iyz"};
	static const char *const rates[3] = {"p", "q", "r"};
	char path[256];
	for (int i = 0; i < 6; ++i) {
		snprintf(path, sizeof path, "/mass_properties/moments_and_products_of_inertia/%s/value", keys[i]);
		b->inertia[i] = sst_nescNumber(doc, file, path);
	}
	b->mass = sst_nescNumber(doc, file, "/mass_properties/mass/value");
	for (int k = 0; k < 3; ++k) {
		snprintf(path, sizeof path, "/initial_conditions/body_rates_wrt_inertial_body_axes/%s/value", rates[k]);
		b->rate[k] = sst_nescNumber(doc, file, path);
	}
	b->duration = sst_nescNumber(doc, file, "/duration_s");
}

/** The next row of a reference CSV (the header already read) as n numbers; 0, or -1 at
 *  the end of the file. */
static inline int sst_nescRow(FILE *fp, double *values, int n)
{
	char line[8192];
	if (!fgets(line, sizeof line, fp)) return -1;
	char *c = line;
	for (int k = 0; k < n; ++k) {
		values[k] = strtod(c, &c);
		if (*c == ',') c++;
	}
	return 0;
}

/** a in (-pi, pi]. */
static inline double sst_wrapPi(double a)
{
	while (a > M_PI) a -= 2 * M_PI;
	while (a < -M_PI) a += 2 * M_PI;
	return a;
}

#endif
