#include "sim/runvalues.h"

#include <stdlib.h>
#include <string.h>

/* The run's copy of parameter i of model m, made on first use: NULL when out of memory. */
static double *ownParam(ssRunValues *rv, const ssScenario *s, int m, int i)
{
	const ssPluginUse *u = &s->models[m];
	int n = u->plugin->desc->paramCount;
	if (!rv->modelReal[m]) {
		rv->modelReal[m] = calloc((size_t)(n > 0 ? n : 1), sizeof *rv->modelReal[m]);
		if (!rv->modelReal[m]) return NULL;
		for (int k = 0; k < n; ++k) rv->modelReal[m][k] = u->real[k];
	}
	if (rv->modelReal[m][i] == u->real[i]) {
		size_t count = (size_t)(u->realCount[i] > 0 ? u->realCount[i] : 1);
		double *copy = malloc(count * sizeof *copy);
		if (!copy) return NULL;
		memcpy(copy, u->real[i], count * sizeof *copy);
		rv->modelReal[m][i] = copy;
	}
	return rv->modelReal[m][i];
}

static double *bodySlot(ssBodyDef *b, const ssValueAddress *a)
{
	switch (a->place) {
	case SS_VALUE_BODY_MASS: return &b->mass;
	case SS_VALUE_BODY_INERTIA: return &b->inertia[a->element];
	case SS_VALUE_BODY_POSITION: return &b->position[a->element];
	case SS_VALUE_BODY_VELOCITY: return &b->velocity[a->element];
	case SS_VALUE_BODY_EULER: return &b->euler[a->element];
	case SS_VALUE_BODY_RATE: return &b->rate[a->element];
	default: return NULL;
	}
}

int ssRunValues_Init(ssRunValues *rv, const ssScenario *s, const double *values)
{
	memset(rv, 0, sizeof *rv);
	rv->bodies = s->bodies;
	if (!values || s->dispersionCount == 0) return 0;
	rv->modelCount = s->modelCount;
	rv->ownBodies = malloc((size_t)(s->bodyCount > 0 ? s->bodyCount : 1) * sizeof *rv->ownBodies);
	rv->modelReal = calloc((size_t)(s->modelCount > 0 ? s->modelCount : 1), sizeof *rv->modelReal);
	if (!rv->ownBodies || !rv->modelReal) goto oom;
	memcpy(rv->ownBodies, s->bodies, (size_t)s->bodyCount * sizeof *rv->ownBodies);
	rv->bodies = rv->ownBodies;
	for (int k = 0; k < s->dispersionCount; ++k) {
		const ssValueAddress *a = &s->dispersions[k].target;
		/* the parser resolved every address (scenario/dispersion.c); one out of range is
		 * skipped rather than written out of bounds */
		if (!ssScenario_ValueSlot(s, a)) continue;
		double *slot;
		if (a->place == SS_VALUE_MODEL_REAL) {
			double *param = ownParam(rv, s, a->owner, a->param);
			if (!param) goto oom;
			slot = &param[a->element];
		} else {
			slot = bodySlot(&rv->ownBodies[a->owner], a);
		}
		if (slot) *slot = values[k];
	}
	return 0;
oom:
	ssRunValues_Free(rv, s);
	return -1;
}

const double *const *ssRunValues_Real(const ssRunValues *rv, const ssScenario *s, int m)
{
	if (rv->modelReal && m < rv->modelCount && rv->modelReal[m]) return (const double *const *)rv->modelReal[m];
	return (const double *const *)s->models[m].real;
}

void ssRunValues_Free(ssRunValues *rv, const ssScenario *s)
{
	for (int m = 0; rv->modelReal && m < rv->modelCount; ++m) {
		if (!rv->modelReal[m]) continue;
		const ssPluginUse *u = &s->models[m];
		for (int i = 0; i < u->plugin->desc->paramCount; ++i)
			if (rv->modelReal[m][i] != u->real[i]) free(rv->modelReal[m][i]);
		free(rv->modelReal[m]);
	}
	free(rv->modelReal);
	free(rv->ownBodies);
	memset(rv, 0, sizeof *rv);
	rv->bodies = s->bodies;
}
