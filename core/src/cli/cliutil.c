#include "cli/cliutil.h"

#include "output/format.h"
#include "util/spelling.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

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

const char *ssCli_Nearest(const char *word, const char *const *candidates, int n)
{
	return ssSpelling_Nearest(word, candidates, n);
}

void ssCli_PrintShellWord(FILE *out, const char *s)
{
	int plain = *s != '\0';
	for (const char *c = s; *c; ++c)
		if (!isalnum((unsigned char)*c) && !strchr("/._-+=:,@%", *c)) plain = 0;
	if (plain) {
		fputs(s, out);
		return;
	}
	fputc('\'', out);
	for (const char *c = s; *c; ++c) {
		if (*c == '\'') fputs("'\\''", out);
		else fputc(*c, out);
	}
	fputc('\'', out);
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
	if (s->bodyCount >= 2)
		fprintf(out, "gap        interface gap %.4f m at the end (min %.4g m at %.3f s), max axis angle %.4g deg\n",
		        o->finalGap, o->minGap, o->tMinGap, o->maxAxisAngle * deg);
	for (int b = 0; b < o->bodyCount; ++b) {
		char tip[32], at[48]; /* zero to round-off: below 1e-9 deg/s or deg; then no time (any would do) */
		ssFormat_Number(tip, sizeof tip, o->maxTipoff[b] * deg, 1.0);
		if (strcmp(tip, "0")) snprintf(at, sizeof at, " at %.3f s", o->tMaxTipoff[b]);
		else snprintf(at, sizeof at, " throughout");
		fprintf(out, "%-10s max tip-off %s deg/s%s, ", s->bodies[b].name, tip, at);
		if (o->coningSamples[b] > 0) {
			ssFormat_Number(tip, sizeof tip, o->maxConing[b] * deg, 1.0);
			if (strcmp(tip, "0")) snprintf(at, sizeof at, " at %.3f s", o->tMaxConing[b]);
			else snprintf(at, sizeof at, " throughout");
			fprintf(out, "max coning %s deg%s\n", tip, at);
		} else {
			fprintf(out, "coning not applicable (does not spin)\n");
		}
		if (isfinite(o->maxLateralAcc[b])) {
			/* zero to round-off as the rates above: 0 "throughout", not 6.7e-36 m/s^2 at an arbitrary time */
			char lat[32], ang[32], atLat[48], atAng[48];
			ssFormat_Number(lat, sizeof lat, o->maxLateralAcc[b], 1.0);
			ssFormat_Number(ang, sizeof ang, o->maxAngularAcc[b] * deg, 1.0);
			if (strcmp(lat, "0")) snprintf(atLat, sizeof atLat, " at %.4g s", o->tMaxLateralAcc[b]);
			else snprintf(atLat, sizeof atLat, " throughout");
			if (strcmp(ang, "0")) snprintf(atAng, sizeof atAng, " at %.4g s", o->tMaxAngularAcc[b]);
			else snprintf(atAng, sizeof atAng, " throughout");
			fprintf(out, "%-10s max lateral acceleration %s m/s^2%s, angular %s deg/s^2%s\n", "", lat, atLat, ang, atAng);
		}
	}
	if (o->hasGeometry)
		fprintf(out, "clearance  min %.3f cm at %.4f s (%s / %s)\n", o->minClearance * 100, o->tMinClearance, o->minPartA,
		        o->minPartB);
	for (int k = 0; k < o->pairCount && k < s->clearancePairCount; ++k) {
		char pair[160];
		ssScenario_PairName(s, s->clearancePairs[k][0], s->clearancePairs[k][1], pair, sizeof pair);
		fprintf(out, "%-10s %s: min %.3f cm at %.4f s\n", "", pair, o->pairMinClearance[k] * 100, o->tPairMinClearance[k]);
	}
	if (o->hasGeometry && o->work.cappedSearches > 0)
		fprintf(out, "WARNING    %ld clearance searches stopped at their budget: the clearance there is not "
		             "certified exact (docs/contact.md)\n", o->work.cappedSearches);
	if (o->contact)
		fprintf(out, "CONTACT    at %.9f s, closing speed %.4f m/s, energy %.4g J\n", o->tContact,
		        o->contactNormalVelocity, o->contactEnergy);
	for (int r = 0; r < o->requirementCount; ++r) {
		char line[400];
		fprintf(out, "requirement %s\n",
		        ssFormat_Requirement(line, sizeof line, s, &s->requirements[r], o->requirementValue[r],
		                             o->requirementMargin[r], o->requirementApplicable[r], o->requirementPass[r]));
	}
	fprintf(out, "results    %s/history.csv, %s/summary.json\n", dir, dir);
}

const ssCliMessageStyle ssCliMcMessages = {"stagesep mc: ", ""};
const ssCliMessageStyle ssCliRareMessages = {"stagesep rare: ", "stagesep rare: "};

void ssCli_PrintMessage(void *context, ssMessageKind kind, const char *text)
{
	const ssCliMessageStyle *style = context ? context : &ssCliMcMessages;
	switch (kind) {
	case SS_MESSAGE_NOTE: fprintf(stderr, "%s%s\n", style->linePrefix, text); break;
	case SS_MESSAGE_WARNING: fprintf(stderr, "%swarning: %s\n", style->linePrefix, text); break;
	case SS_MESSAGE_PROGRESS:
	case SS_MESSAGE_PROGRESS_END:
		/* the three spaces erase the end of a longer earlier state */
		if (text) fprintf(stderr, "\r%s%s   ", style->progressPrefix, text);
		if (kind == SS_MESSAGE_PROGRESS_END) fputc('\n', stderr);
		break;
	}
	fflush(stderr);
}
