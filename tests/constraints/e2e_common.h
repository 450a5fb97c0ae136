/*
 * End-to-end helpers of the constraint tests: write a scenario, load it (ssLoadScenario),
 * run it in-process (ssSimulate) and keep the whole history in memory (doubles, no CSV
 * rounding). Plus the 3-2-1 Euler angles -> B to E matrix, written independently of the core.
 */
#ifndef SS_CTEST_E2E_H
#define SS_CTEST_E2E_H

#include "sim/sim.h"

typedef struct ctRun {
	int cols;
	char **names;    /* column names without the unit */
	int rows, cap;
	double *data;    /* rows x cols */
	ssRunOutcome out;
} ctRun;

/** Writes yaml to SS_CTEST_DIR/fileName, loads and runs it. 0 when the run finished with
 *  status ok; -1 otherwise (the reason is printed). */
int ct_run_yaml(const char *fileName, const char *yaml, ctRun *run);
void ct_run_free(ctRun *run);
/** Column index of "name" (the header without its [unit]); -1 when absent (printed). */
int ct_col(const ctRun *run, const char *name);
double ct_val(const ctRun *run, int row, int col);
/** x_E = C x_B for 3-2-1 Euler angles (phi, theta, psi): C = Rz(psi) Ry(theta) Rx(phi). */
void ct_euler_dcm(double phi, double theta, double psi, double C[3][3]);

/** Body state of body `name` at history row `row`: position E, dcm, velocity E, rate E. */
typedef struct ctBody {
	double r[3], C[3][3], vE[3], wE[3];
} ctBody;
int ct_body_at(const ctRun *run, const char *name, int row, ctBody *b);

#endif
