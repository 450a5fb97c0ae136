/* Shared helpers of the analysis commands (analysis/anaout.h). */
#include "analysis/anaout.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "mc/mc.h"
#include "util/grow.h"

static int defaultJobs = 0;

void ssAna_SetJobs(int jobs) { defaultJobs = jobs; }
int ssAna_Jobs(void) { return defaultJobs; }

/* Points per ssMc_RunPoints call: bounds the ssRunOutcome records held at once (a few kB
 * each) while keeping every worker busy. */
enum { CHUNK = 1024 };

long ssAna_RunPoints(const ssScenario *s, long count, const double *values, double *outcomes,
                     double *requirementValues, int *failed, char *message, size_t messageSize, int jobs)
{
	return ssAna_RunPointsRows(s, count, values, outcomes, requirementValues, failed, message, messageSize, jobs, 0,
	                           NULL, NULL);
}

/* point i's runs.csv row, as ssMc_RunAtValuesWith formats it (so `stagesep run --case`
 * gives the same row): the unwrapped final angles are the run's own */
static char *pointRow(const ssScenario *s, long index, const double *values, const ssRunOutcome *run)
{
	ssMcExtras ex;
	memset(&ex, 0, sizeof ex);
	ex.valid = run->status == SS_RUN_OK;
	for (int b = 0; ex.valid && b < s->bodyCount && b < run->bodyCount && b < SS_MAX_BODIES; ++b) {
		ex.phiUnwrapped[b] = run->phiUnwrapped[b];
		ex.psiUnwrapped[b] = run->psiUnwrapped[b];
	}
	return ssMc_FormatRow(s, index, values, run, &ex, NULL);
}

long ssAna_RunPointsRows(const ssScenario *s, long count, const double *values, double *outcomes,
                         double *requirementValues, int *failed, char *message, size_t messageSize, int jobs,
                         long firstIndex, ssAnaRowSink sink, void *context)
{
	int nd = s->dispersionCount, no = ssMc_OutcomeCount(s), nr = s->requirementCount;
	long failedRuns = 0;
	if (message && messageSize) message[0] = 0;
	/* -j 1 is one worker per rank: under mpirun the points still go to the ranks */
	int distributed = jobs != 1 || ssMc_DistributedRanks() > 1;
	long chunk = distributed ? CHUNK : 1;
	ssRunOutcome *runs = calloc((size_t)chunk, sizeof *runs);
	if (!runs) { /* out of memory: no run; every point marked failed, with the reason */
		for (long i = 0; i < count; ++i) {
			if (failed) failed[i] = 1;
			for (int k = 0; k < no; ++k) outcomes[(size_t)i * no + k] = NAN;
			for (int r = 0; requirementValues && r < nr; ++r) requirementValues[(size_t)i * nr + r] = NAN;
		}
		if (message && messageSize) snprintf(message, messageSize, "out of memory for the runs' outcomes");
		return -1;
	}
	ssMcPointsOptions opt;
	ssMc_DefaultPointsOptions(&opt);
	opt.jobs = jobs;
	for (long first = 0; first < count; first += chunk) {
		long n = count - first < chunk ? count - first : chunk;
		const double *v = values + (size_t)first * nd;
		double *o = outcomes + (size_t)first * no;
		long rc = -1;
		if (distributed) {
			/* the campaign's workers (and MPI ranks): each point is ssMc_RunAtValues, bit for bit */
			ssDiag d;
			ssDiag_Init(&d);
			rc = ssMc_RunPoints(s, v, n, &opt, runs, o, &d);
			ssDiag_Free(&d);
		}
		if (rc < 0) /* one point after the other in this process (also when no worker could start) */
			for (long i = 0; i < n; ++i) ssMc_RunAtValues(s, v + (size_t)i * nd, &runs[i], o + (size_t)i * no);
		for (long i = 0; i < n; ++i) {
			int bad = runs[i].status != SS_RUN_OK;
			if (failed) failed[first + i] = bad;
			if (bad) {
				if (message && messageSize && !message[0]) {
					size_t len = strnlen(runs[i].message, sizeof runs[i].message);
					if (len >= messageSize) len = messageSize - 1;
					memcpy(message, runs[i].message, len);
					message[len] = 0;
				}
				++failedRuns;
			}
			for (int r = 0; requirementValues && r < nr; ++r)
				requirementValues[(size_t)(first + i) * nr + r] =
				    bad ? NAN : ssMc_RequirementValue(&s->requirements[r], &runs[i], r);
			if (sink) {
				char *row = pointRow(s, firstIndex + first + i, v + (size_t)i * nd, &runs[i]);
				int refused = row ? sink(context, first + i, row) : 0;
				free(row);
				if (!row || refused) {
					if (message && messageSize)
						snprintf(message, messageSize, "%s",
						         row ? "the row could not be written" : "out of memory for a runs.csv row");
					free(runs);
					return -1;
				}
			}
		}
	}
	free(runs);
	return failedRuns;
}

FILE *ssAna_GpBegin(const char *dir, const char *name, ssAtomicFile *af)
{
	char *figDir = ssPathJoin(dir, "figures");
	if (!figDir || ssMkdirP(figDir) != 0) {
		free(figDir);
		return NULL;
	}
	char file[160];
	snprintf(file, sizeof file, "%s.gp", name);
	char *path = ssPathJoin(figDir, file);
	free(figDir);
	FILE *fp = path ? ssAtomic_Open(af, path) : NULL;
	free(path);
	if (!fp) return NULL;
	fprintf(fp, "# %s: written by stagesep (analysis); edit and re-render with gnuplot %s.gp\n", name, name);
	return fp;
}

void ssAna_GpLoop(FILE *fp, const char *name)
{
	ssPlotOptions o = ssDefaultPlotOptions();
	fprintf(fp,
	        "do for [fmt in \"png svg\"] {\n  reset\n"
	        "  if (fmt eq \"png\") {\n"
	        "    set terminal pngcairo size %d,%d noenhanced font \"sans,11\"\n"
	        "    set output \"%s.png\"\n"
	        "  } else {\n"
	        "    set terminal svg size %d,%d dynamic noenhanced font \"sans,11\"\n"
	        "    set output \"%s.svg\"\n"
	        "  }\n"
	        "  set datafile separator \",\"\n"
	        "  set grid\n",
	        o.width, o.height, name, o.width, o.height, name);
}

int ssAna_GpEnd(FILE *fp, ssAtomicFile *af)
{
	fprintf(fp, "  unset output\n}\n");
	if (ferror(fp)) {
		ssAtomic_Abort(af);
		return -1;
	}
	return ssAtomic_Commit(af);
}

void ssAna_FigureAdd(ssFigureList *figs, const char *name, const char *title)
{
	/* out of memory: the figure is left out of the list (not rendered) */
	if (SS_GROW(figs->items, figs->capacity, figs->count + 1L, 8) != 0) return;
	ssFigure *f = &figs->items[figs->count++];
	memset(f, 0, sizeof *f);
	snprintf(f->name, sizeof f->name, "%s", name);
	snprintf(f->title, sizeof f->title, "%s", title);
}

int ssAna_Render(const char *dir, ssFigureList *figs, char *why, size_t whySize)
{
	if (why && whySize) why[0] = 0;
	if (figs->count == 0) return 0;
	ssPlotOptions o = ssDefaultPlotOptions();
	ssDiag d;
	ssDiag_Init(&d);
	int n = ssPlot_Render(dir, &o, figs, &d);
	if (why && whySize && d.count > 0) snprintf(why, whySize, "%s", d.items[0].message);
	ssDiag_Free(&d);
	return n < 0 ? 0 : n;
}

const char *ssAna_GpQuote(char *buf, size_t size, const char *text)
{
	size_t j = 0;
	if (size < 3) {
		if (size) buf[0] = 0;
		return buf;
	}
	buf[j++] = '"';
	for (const char *p = text ? text : ""; *p && j + 3 < size; ++p) {
		if (*p == '"' || *p == '\\') buf[j++] = '\\';
		buf[j++] = *p == '\n' ? ' ' : *p;
	}
	buf[j++] = '"';
	buf[j] = 0;
	return buf;
}

double ssAna_DisplayUnit(const char *siUnit, char *unit, size_t unitSize)
{
	const char *u = siUnit && siUnit[0] ? siUnit : "1";
	if (!strcmp(u, "rad")) {
		snprintf(unit, unitSize, "deg");
		return M_PI / 180.0;
	}
	if (!strcmp(u, "rad/s")) {
		snprintf(unit, unitSize, "deg/s");
		return M_PI / 180.0;
	}
	snprintf(unit, unitSize, "%s", u);
	return 1.0;
}

void ssAna_Stem(char *out, size_t size, const char *text)
{
	size_t j = 0;
	for (const char *p = text ? text : ""; *p && j + 1 < size; ++p) {
		char c = *p;
		int keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
		           c == '-' || c == '_' || c == '.';
		out[j++] = keep ? c : '_';
	}
	if (size) out[j] = 0;
}

double ssAna_Now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}
