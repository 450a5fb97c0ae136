/*
 * The scenario's dispersions as independent standard normal variables (issue 17,
 * docs/rare_events.md): the space in which the rare-event methods (subset simulation, FORM,
 * importance sampling) work.
 *
 * Each independent draw of the campaign (a dispersion that draws its own number: not fixed,
 * not a shared copy) is one variable. A campaign draw (mc/sample.c) gives a dispersion the
 * normal score z = rho z_group + sqrt(1 - rho^2) z_own, so within a correlation group the
 * scores are jointly normal with correlation rho_i rho_j (a Gaussian copula); the value is
 * then nominal + sd z (normal), or the quantile of Phi(z) (uniform, truncated normal). The
 * map here gives the same joint distribution with as many variables as draws, which makes
 * it a bijection: per group, z = L u with L the Cholesky factor of the scores' correlation
 * matrix C (C_ii = 1, C_ij = rho_i rho_j); members with |rho| = 1 beyond the first are
 * determined by it and take no variable. That is the Nataf transform with the scenario's
 * correlation already given in normal-score space, so no correction of the correlation is
 * needed. The sample it produces for a given u is not a campaign draw (a campaign has one
 * more normal per group); only the distribution is the same.
 */
#ifndef SS_STDNORMAL_H
#define SS_STDNORMAL_H

#include "scenario/scenario.h"
#include "util/diag.h"

typedef struct ssStdNormalMap {
	int dim;              /**< independent standard normal variables */
	int dispersionCount;
	int *variableOf;      /**< per dispersion: its variable (shared copies: their source's),
	                           -1 for a fixed one and for a group member its group's other
	                           members determine (|rho| = 1 beside another |rho| = 1) */
	int *dispersionOf;    /**< per variable: the dispersion that draws it */
	int *groupOf;         /**< per dispersion: its correlation group or -1 (shared copies:
	                           their source's) */
	int *memberOf;        /**< per dispersion: its position in the group's member list */
	/* correlation groups: members in pivot order (|rho| descending), L their Cholesky
	 * factor (row-major size^2, zero columns for determined members), memberVar the
	 * variable of each member or -1 */
	int groupCount;
	int *groupSize;
	int **groupMembers;
	int **memberVar;
	double **cholesky;
	const ssScenario *scenario;
} ssStdNormalMap;

/**
 * Builds the map of s's dispersions (s must outlive the map). Variables are numbered
 * ungrouped ones first in dispersion order, then each group's members together, those
 * with the largest |rho| first. Members with |rho| = 1 all equal (up to sign) the group's
 * common factor: the first of them carries it as a variable, the others are determined
 * (the Cholesky factor of a singular C, pivoted). Returns 0, or -1 (out of memory: diag).
 */
int ssStdNormal_Build(const ssScenario *s, ssStdNormalMap *map, ssDiag *diag);
void ssStdNormal_Free(ssStdNormalMap *map);

/** values[k] (SI, every dispersion of the scenario) of the point u[dim]. */
void ssStdNormal_ToValues(const ssStdNormalMap *map, const double *u, double *values);

/**
 * u[dim] of values[] (the inverse; a shared copy's value is not read, its source's is).
 * Returns 0, or -1 when a value lies outside its distribution's support (a uniform or
 * truncated normal beyond its ends: u would be infinite).
 */
int ssStdNormal_FromValues(const ssStdNormalMap *map, const double *values, double *u);

/** The normal score of dispersion k at u (the correlated z before the marginal map). */
double ssStdNormal_Score(const ssStdNormalMap *map, const double *u, int k);

/** The scenario path of variable v (its dispersion's). */
const char *ssStdNormal_Name(const ssStdNormalMap *map, int v);

#endif
