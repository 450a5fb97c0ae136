/*
 * One run's values of the dispersed parameters (ssRunOptions.values) on the run's own
 * copies of what they vary: the bodies' mass properties and initial state, the plugin uses'
 * parameter arrays. The parsed scenario is never written, so one parse serves every run of
 * a campaign, in every worker, and nothing is parsed or built again per run: only the
 * bodies and the parameter arrays that hold a dispersed number are copied.
 */
#ifndef SS_RUNVALUES_H
#define SS_RUNVALUES_H

#include "scenario/scenario.h"

typedef struct ssRunValues {
	const ssBodyDef *bodies;     /**< the run's bodies: s->bodies, or ownBodies */
	ssBodyDef *ownBodies;        /**< shallow copies (names, parts shared with s) */
	double ***modelReal;         /**< per model: its parameter arrays with the run's values
	                                  (NULL: the scenario's); an array that holds no dispersed
	                                  number is the scenario's own */
	int modelCount;
} ssRunValues;

/** Applies values (one per dispersion of s, SI; NULL: the nominal run, nothing copied).
 *  Returns 0, or -1 when out of memory (rv is then empty and safe to free). */
int ssRunValues_Init(ssRunValues *rv, const ssScenario *s, const double *values);
/** The run's parameter arrays of model m (what ssInstanceConfig.real points at). */
const double *const *ssRunValues_Real(const ssRunValues *rv, const ssScenario *s, int m);
void ssRunValues_Free(ssRunValues *rv, const ssScenario *s);

#endif
