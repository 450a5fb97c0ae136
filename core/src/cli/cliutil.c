#include "cli/cliutil.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>

int ssCli_ParseLong(const char *s, long *out)
{
	char *end;
	errno = 0;
	long v = strtol(s, &end, 10);
	if (errno || end == s || *end) return -1;
	*out = v;
	return 0;
}

int ssCli_ParseU64(const char *s, uint64_t *out)
{
	char *end;
	errno = 0;
	if (*s == '-') return -1;
	unsigned long long v = strtoull(s, &end, 10);
	if (errno || end == s || *end) return -1;
	*out = (uint64_t)v;
	return 0;
}

void ssCli_PrintRunSummary(FILE *out, const ssScenario *s, const ssRunOutcome *o, const char *dir)
{
	const double deg = 180.0 / M_PI;
	fprintf(out, "scenario   %s (%s)\n", s->name ? s->name : "?", s->path);
	fprintf(out, "status     %s%s%s, t = %.4g s, %ld steps, %ld evaluations\n", o->status == SS_RUN_OK ? "ok" : "FAILED",
	        o->status == SS_RUN_OK ? "" : ": ", o->status == SS_RUN_OK ? "" : o->message, o->tFinal, o->stats.steps,
	        o->stats.evaluations);
	if (s->bodyCount >= 2)
		fprintf(out, "relative   distance %.4f m, speed %.4f m/s, axial velocity %.4f m/s (%s to %s)\n", o->finalDistance,
		        o->finalRelSpeed, o->finalAxialVelocity, s->bodies[s->relA].name, s->bodies[s->relB].name);
	for (int b = 0; b < o->bodyCount; ++b)
		fprintf(out, "%-10s max tip-off %.4f deg/s at %.3f s, max coning %.4f deg at %.3f s\n", s->bodies[b].name,
		        o->maxTipoff[b] * deg, o->tMaxTipoff[b], o->maxConing[b] * deg, o->tMaxConing[b]);
	if (o->hasGeometry)
		fprintf(out, "clearance  min %.3f cm at %.4f s (%s / %s)\n", o->minClearance * 100, o->tMinClearance, o->minPartA,
		        o->minPartB);
	if (o->contact)
		fprintf(out, "CONTACT    at %.9f s, closing speed %.4f m/s, energy %.4g J\n", o->tContact,
		        o->contactNormalVelocity, o->contactEnergy);
	for (int r = 0; r < o->requirementCount; ++r)
		fprintf(out, "requirement %-16s %s (value %.6g, limit %.6g, SI)\n", s->requirements[r].name,
		        o->requirementPass[r] ? "met" : "NOT MET", o->requirementValue[r], s->requirements[r].limit);
	fprintf(out, "results    %s/history.csv, %s/summary.json\n", dir, dir);
}
