/*
 * The history's column table (sim/columns.h, issue 14): one table names what history.csv
 * writes and what the readers look for. Checked here:
 *   - the table itself: each entry at its id's place, every name made by ssHist_Format
 *     (for no owner, a body, a pair) found again by ssHist_Find with the same owner, and
 *     names that are not the core's (plugin channels, a wrong unit, a bare leaf) not found;
 *   - the writer: every column of a run's header of each example with 2 and 3 bodies
 *     (paper_cold, strapon, fairing: pairs, further relative pairs, clearances, channels)
 *     is either a table column whose owner is one of the run's bodies or pairs, or a
 *     channel of one of its plugin instances; every table column appears (for every body
 *     and relative pair) in the 3-body runs;
 *   - the count of core columns the scenario's history-size limit uses before the plugins
 *     exist (ssHist_RunColumnCount) is the number the run wrote, its channels aside;
 *   - the readers: every quantity the Monte Carlo envelope follows (ssMcEnvelope_Init) is a
 *     column of the history (before, a misspelt name would have left an envelope column
 *     empty without a word).
 * The expectations are written from the scenarios (their body and instance names), not
 * from the table.
 */
#include "sstest.h"

#include "mc/campaign.h"
#include "sim/columns.h"

static void tableItself(void)
{
	char buf[256], owner[128];
	for (int id = 0; id < SS_HC_COUNT; ++id) {
		const ssHistColumn *c = ssHist_Column((ssHistId)id);
		SST_CHECK(c && (int)c->id == id, "table entry %d is at its id's place", id);
		if (!c) continue;
		const char *owners[] = {NULL, "stage1", "core-booster_1"};
		for (int o = 0; o < 3; ++o) {
			if (c->scope == SS_HIST_RUN && owners[o]) continue;
			if (c->scope == SS_HIST_BODY && !owners[o]) continue;
			const char *name = ssHist_Format((ssHistId)id, owners[o], buf, sizeof buf);
			SST_CHECK(name != NULL, "column %d formats for owner %s", id, owners[o] ? owners[o] : "(none)");
			if (!name) continue;
			const ssHistColumn *f = ssHist_Find(name, owner, sizeof owner);
			SST_CHECK(f == c && !strcmp(owner, owners[o] ? owners[o] : ""), "'%s' found as column %d, owner '%s'",
			          name, id, owner);
		}
	}
	/* names written by hand, as history.csv has them */
	struct {
		const char *name;
		ssHistId id;
		const char *owner;
	} known[] = {{"time[s]", SS_HC_TIME, ""},
	             {"upper.x[m]", SS_HC_X, "upper"},
	             {"lower.angular_acceleration[rad/s^2]", SS_HC_ANGULAR_ACCELERATION, "lower"},
	             {"rel.distance[m]", SS_HC_REL_DISTANCE, ""},
	             {"rel.rotation_angle[rad]", SS_HC_REL_ROTATION_ANGLE, ""},
	             {"rel.core-booster_2.gap[m]", SS_HC_REL_GAP, "core-booster_2"},
	             {"clearance[m]", SS_HC_CLEARANCE, ""},
	             {"clearance.core-booster_1[m]", SS_HC_CLEARANCE, "core-booster_1"}};
	for (size_t k = 0; k < sizeof known / sizeof *known; ++k) {
		const ssHistColumn *f = ssHist_Find(known[k].name, owner, sizeof owner);
		SST_CHECK(f && f->id == known[k].id && !strcmp(owner, known[k].owner), "'%s' is column %d of '%s'",
		          known[k].name, (int)known[k].id, known[k].owner);
	}
	const char *notCore[] = {"aft_1.reaction_x[N]", "aft_1.gap[m]", "sep_1.thrust_0[N]", "upper.x[km]", "x[m]",
	                         "rel.distance", "clearance.[m]", "", "upper.tipoff[rad]"};
	for (size_t k = 0; k < sizeof notCore / sizeof *notCore; ++k)
		SST_CHECK(ssHist_Find(notCore[k], owner, sizeof owner) == NULL, "'%s' is not a core column", notCore[k]);
}

typedef struct Header {
	int n;
	char **names;
} Header;

static int keepHeader(void *c, int n, const char *const *names)
{
	Header *h = c;
	h->n = n;
	h->names = calloc((size_t)n, sizeof *h->names);
	for (int i = 0; h->names && i < n; ++i) h->names[i] = strdup(names[i]);
	return 0;
}

/* stops the run at its first row: only the header is wanted */
static int stopAtFirstRow(void *c, const double *v)
{
	(void)c;
	(void)v;
	return 1;
}

static int isBody(const ssScenario *s, const char *name)
{
	for (int b = 0; b < s->bodyCount; ++b)
		if (!strcmp(s->bodies[b].name, name)) return 1;
	return 0;
}

/* "<a>-<b>" of one of the pairs (n of them) */
static int isPair(const ssScenario *s, const int (*pairs)[2], int from, int n, const char *name)
{
	for (int p = from; p < n; ++p) {
		char buf[160];
		snprintf(buf, sizeof buf, "%s-%s", s->bodies[pairs[p][0]].name, s->bodies[pairs[p][1]].name);
		if (!strcmp(buf, name)) return 1;
	}
	return 0;
}

static int isChannel(const ssScenario *s, const char *name)
{
	for (int i = 0; i < s->modelCount; ++i) {
		size_t n = strlen(s->models[i].name);
		if (!strncmp(name, s->models[i].name, n) && name[n] == '.') return 1;
	}
	return 0;
}

static void example(ssRegistry *reg, const char *file, int bodies)
{
	char path[512];
	snprintf(path, sizeof path, "%s/examples/%s", SS_SOURCE_DIR, file);
	ssScenario *s = sst_load(path, reg);
	SST_CHECK(s != NULL, "%s loads", file);
	if (!s) return;
	SST_CHECK(s->bodyCount == bodies, "%s has %d bodies (%d)", file, bodies, s->bodyCount);
	Header h = {0, NULL};
	ssRecorder rec = {.context = &h, .header = keepHeader, .row = stopAtFirstRow};
	ssRunOutcome *out = malloc(sizeof *out);
	ssDiag d;
	ssDiag_Init(&d);
	ssRunOptions opt = ssDefaultRunOptions();
	opt.quiet = 1;
	SST_CHECK(out && ssSimulate(s, &opt, &rec, out, &d) == 0 && h.n > 0, "%s: the run writes a header", file);
	ssDiag_Free(&d);
	/* seen[id][owner]: owners are the bodies (body columns) or the relative pairs */
	int seen[SS_HC_COUNT][SS_MAX_BODIES + SS_MAX_REL_PAIRS];
	memset(seen, 0, sizeof seen);
	for (int i = 0; i < h.n; ++i) {
		char owner[160];
		const ssHistColumn *c = ssHist_Find(h.names[i], owner, sizeof owner);
		int ok;
		if (!c) {
			ok = isChannel(s, h.names[i]);
		} else if (c->scope == SS_HIST_BODY) {
			ok = isBody(s, owner);
			for (int b = 0; b < s->bodyCount; ++b)
				if (!strcmp(s->bodies[b].name, owner)) seen[c->id][b] = 1;
		} else if (c->scope == SS_HIST_REL) {
			ok = !owner[0] || isPair(s, (const int(*)[2])s->relPairs, 1, s->relPairCount, owner);
			for (int p = 0; p < s->relPairCount; ++p)
				if (p == 0 ? !owner[0] : isPair(s, (const int(*)[2])s->relPairs, p, p + 1, owner))
					seen[c->id][SS_MAX_BODIES + p] = 1;
		} else if (c->scope == SS_HIST_CLEARANCE) {
			ok = !owner[0] || isPair(s, (const int(*)[2])s->clearancePairs, 0, s->clearancePairCount, owner);
		} else {
			ok = !owner[0];
		}
		SST_CHECK(ok, "%s: column '%s' is a table column of this run's bodies or pairs, or a channel", file,
		          h.names[i]);
	}
	/* the scenario's history-size limit counts the core's columns before any plugin exists
	 * (ssHist_RunColumnCount): it must be what the run wrote, channels aside */
	int channels = 0, geometry = 0;
	for (int i = 0; i < h.n; ++i) channels += ssHist_Find(h.names[i], NULL, 0) == NULL;
	for (int b = 0; b < s->bodyCount; ++b) geometry |= s->bodies[b].partCount > 0;
	int counted = ssHist_RunColumnCount(s->bodyCount, s->relPairCount, geometry, s->clearancePairCount);
	SST_CHECK(counted == h.n - channels, "%s: the history-size estimate counts %d core columns, the run wrote %d", file,
	          counted, h.n - channels);
	if (bodies >= 3) {
		int missing = 0;
		for (int id = 0; id < SS_HC_COUNT; ++id) {
			const ssHistColumn *c = ssHist_Column((ssHistId)id);
			if (c->scope == SS_HIST_BODY)
				for (int b = 0; b < s->bodyCount; ++b) missing += !seen[id][b];
			if (c->scope == SS_HIST_REL)
				for (int p = 0; p < s->relPairCount; ++p) missing += !seen[id][SS_MAX_BODIES + p];
		}
		SST_CHECK(missing == 0, "%s: every body and relative-pair column of the table is written (%d missing)", file,
		          missing);
	}
	printf("%s: %d history columns checked\n", file, h.n);
	/* the envelope's quantities are history columns */
	Envelope e;
	SST_CHECK(ssMcEnvelope_Init(&e, s) == 0, "%s: envelope set up", file);
	for (int k = 0; k < e.K; ++k) {
		int found = 0;
		for (int i = 0; i < h.n; ++i) found |= !strcmp(e.names[k], h.names[i]);
		SST_CHECK(found, "%s: envelope quantity '%s' is a history column", file, e.names[k]);
	}
	printf("%s: %d envelope quantities checked\n", file, e.K);
	ssMcEnvelope_Free(&e);
	for (int i = 0; i < h.n; ++i) free(h.names[i]);
	free(h.names);
	free(out);
	ssScenario_Destroy(s);
}

int main(void)
{
	tableItself();
	ssRegistry *reg = ssCreateRegistry(1);
	example(reg, "paper_cold.yaml", 2);
	example(reg, "strapon.yaml", 3);
	example(reg, "fairing.yaml", 3);
	ssRegistry_Destroy(reg);
	if (sst_failures) fprintf(stderr, "%d failure(s)\n", sst_failures);
	return sst_finish(sst_failures);
}
