#include "output/format.h"

#include <math.h>
#include <stdio.h>

const char *ssFormat_Number(char *buf, size_t size, double v, double scale)
{
	if (isnan(v))
		snprintf(buf, size, "n/a");
	else if (fabs(v) <= SS_FORMAT_ZERO_REL * fabs(scale) || v == 0)
		snprintf(buf, size, "0");
	else
		snprintf(buf, size, "%.4g", v);
	return buf;
}

const char *ssFormat_RequirementQuantity(const ssRequirement *q)
{
	switch (q->kind) {
	case SS_REQ_MIN_CLEARANCE: return "clearance";
	case SS_REQ_MAX_TIPOFF: return "tip-off rate";
	case SS_REQ_MAX_CONING: return "coning angle";
	case SS_REQ_MIN_DISTANCE: return "distance";
	case SS_REQ_NO_CONTACT: return "minimum clearance";
	}
	return "value";
}

const char *ssFormat_Requirement(char *buf, size_t size, const ssScenario *s, const ssRequirement *q, double value,
                                 double margin, int applicable, int pass)
{
	/* the pair of a pair requirement, after the quantity: "clearance core-booster_1" */
	char pair[160] = "";
	if (s && q->pair >= 0 && q->pair < s->clearancePairCount) {
		pair[0] = ' ';
		ssScenario_PairName(s, s->clearancePairs[q->pair][0], s->clearancePairs[q->pair][1], pair + 1, sizeof pair - 1);
	}
	double k = q->unitScale > 0 ? q->unitScale : 1.0;
	const char *u = q->unit[0] ? q->unit : "SI";
	char v[32], l[32], m[32];
	if (!applicable) {
		snprintf(buf, size, "%s: %s not applicable (the body never spun fast enough for eq 30)", q->name,
		         ssFormat_RequirementQuantity(q));
		return buf;
	}
	double scale = fmax(fabs(q->limit), fabs(value)) / k;
	ssFormat_Number(v, sizeof v, value / k, scale);
	ssFormat_Number(m, sizeof m, margin / k, scale);
	if (q->kind == SS_REQ_NO_CONTACT) {
		snprintf(buf, size, "%s: no contact, minimum clearance %s %s (the margin; contact at <= 0): %s", q->name, m, u,
		         pass ? "met" : "NOT MET");
		return buf;
	}
	ssFormat_Number(l, sizeof l, q->limit / k, scale);
	snprintf(buf, size, "%s: %s%s %s %s, limit %s %s, margin %s %s: %s", q->name, ssFormat_RequirementQuantity(q), pair,
	         v, u, l, u, m, u, pass ? "met" : "NOT MET");
	return buf;
}
