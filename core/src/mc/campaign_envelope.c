/*
 * The campaign's envelope: statistics of the history quantities on a fixed time grid
 * (ssMc_EnvelopeStep), accumulated in run-index order; the recorder the workers sample
 * their runs with, and envelope.csv.
 */
#include "mc/campaign.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "output/runfolder.h"
#include "sim/columns.h"
#include "util/fsutil.h"

/* ---- envelope ---------------------------------------------------------------------- */

double ssMc_EnvelopeStep(const ssScenario *s)
{
	/* its own grid, coarser than the history's by default: the workers' per-sample work
	 * (interpolation, kinematics, the message, the driver's accumulation) stays well below
	 * the physics (docs/montecarlo.md) */
	double dt = s->mcEnvelopeStep;
	if (!(dt > 0.0)) dt = fmax(s->outputStep, s->tEnd / 100.0);
	if (!(dt > 0.0) || !isfinite(dt)) dt = 1.0;
	return dt;
}

int ssMcEnvelope_Init(Envelope *e, const ssScenario *s)
{
	memset(e, 0, sizeof *e);
	e->dt = ssMc_EnvelopeStep(s);
	double steps = floor(s->tEnd / e->dt + 0.5);
	if (steps > 1e7) steps = 1e7; /* a bound on memory for absurd output steps */
	e->T = (int)steps + 1;
	int cap = 6 + 4 * s->bodyCount + 5 * s->relPairCount + s->clearancePairCount;
	e->names = calloc((size_t)cap, sizeof *e->names);
	if (!e->names) return -1;
	/* the history quantities (sim/columns.h) the envelope follows: per relative pair its
	 * distance, speed, axial velocity, gap and axis angle; per body the tip-off rate, coning
	 * angle and accelerations; the clearances */
	static const ssHistId perPair[] = {SS_HC_REL_DISTANCE, SS_HC_REL_SPEED, SS_HC_REL_AXIAL_VELOCITY, SS_HC_REL_GAP,
	                                   SS_HC_REL_AXIS_ANGLE};
	static const ssHistId perBody[] = {SS_HC_TIPOFF, SS_HC_CONING, SS_HC_ANGULAR_ACCELERATION,
	                                   SS_HC_LATERAL_ACCELERATION};
	char buf[256], pair[160];
	for (int p = 0; p < (s->relPairCount > 1 ? s->relPairCount : 1); ++p) { /* further pairs: issue 15 */
		if (p > 0) ssScenario_PairName(s, s->relPairs[p][0], s->relPairs[p][1], pair, sizeof pair);
		for (size_t q = 0; q < sizeof perPair / sizeof *perPair; ++q)
			e->names[e->K++] = strdup(ssHist_Format(perPair[q], p > 0 ? pair : NULL, buf, sizeof buf));
	}
	for (int b = 0; b < s->bodyCount; ++b)
		for (size_t q = 0; q < sizeof perBody / sizeof *perBody; ++q)
			e->names[e->K++] = strdup(ssHist_Format(perBody[q], s->bodies[b].name, buf, sizeof buf));
	int geom = 0;
	for (int b = 0; b < s->bodyCount; ++b) geom += s->bodies[b].partCount > 0;
	if (geom >= 2) e->names[e->K++] = strdup(ssHist_Name(SS_HC_CLEARANCE));
	for (int k = 0; k < s->clearancePairCount; ++k) {
		ssScenario_PairName(s, s->clearancePairs[k][0], s->clearancePairs[k][1], pair, sizeof pair);
		e->names[e->K++] = strdup(ssHist_Format(SS_HC_CLEARANCE, pair, buf, sizeof buf));
	}
	for (int k = 0; k < e->K; ++k)
		if (!e->names[k]) return -1;
	e->acc = malloc((size_t)e->T * (size_t)e->K * sizeof *e->acc);
	if (!e->acc) return -1;
	for (long i = 0; i < (long)e->T * e->K; ++i) ssMoments_Init(&e->acc[i]);
	return 0;
}

/* Quantities not defined in every run at every time (the coning angle of a body that does
 * not spin, NaN then) get a count column: how many runs the statistics are over. */
static int envCounted(const char *name)
{
	const ssHistColumn *c = ssHist_Find(name, NULL, 0);
	return c && c->id == SS_HC_CONING;
}

/* The physically possible range of an envelope quantity, for its mean -+ 3 sd columns (the
 * paper's statistical bound; a skewed quantity near a bound, such as a tip-off rate near 0,
 * would otherwise get a negative magnitude): the column table's range (magnitudes >= 0, the
 * angle between the axes in [0, pi], the coning angle in [0, pi/2]), the clearance at most
 * the largest any run had at that time (runMax). Signed quantities are not bounded. */
static void envBounds(const char *name, double runMax, double *lo, double *hi)
{
	const double pi = 3.14159265358979323846;
	*lo = -HUGE_VAL;
	*hi = HUGE_VAL;
	const ssHistColumn *c = ssHist_Find(name, NULL, 0);
	if (!c) return;
	switch (c->range) {
	case SS_RANGE_SIGNED: break;
	case SS_RANGE_MAGNITUDE: *lo = 0; break;
	case SS_RANGE_ANGLE_PI: *lo = 0; *hi = pi; break;
	case SS_RANGE_HALF_PI: *lo = 0; *hi = 0.5 * pi; break;
	}
	if (c->id == SS_HC_CLEARANCE) *hi = runMax;
}

void ssMcEnvelope_Free(Envelope *e)
{
	for (int k = 0; k < e->K; ++k) free(e->names[k]);
	free(e->names);
	free(e->acc);
	free(e->tailN);
	free(e->tailLo);
	free(e->tailHi);
	memset(e, 0, sizeof *e);
}

/* ---- the tails: exact extreme percentiles in bounded memory --------------------------- */

/* The envelope's percentile levels (percent): the 3-sigma-equivalent ones summary.json has,
 * the bounds a skewed or bounded quantity is read by (issue 10). */
static const double kTailLevels[2] = {0.135, 99.865};

/* The percentile of n values by linear interpolation between order statistics (as
 * ssMc_FilePercentiles: h = (n - 1) p, x[floor h] + frac(h) (x[floor h + 1] - x[floor h])).
 * At p = 0.135 % the order statistics used are the floor((n - 1) 0.00135) + 2 smallest at
 * most, and symmetrically at 99.865 % the largest: that many values per tail suffice. */
static long tailNeed(long runs)
{
	if (runs < 1) runs = 1;
	return (long)floor((double)(runs - 1) * kTailLevels[0] / 100.0) + 2;
}

int ssMcEnvelope_InitTails(Envelope *e, long runs, size_t limitBytes, double *needBytes)
{
	long m = tailNeed(runs);
	if (m > runs) m = runs;
	double cells = (double)e->T * (double)e->K;
	double bytes = cells * ((double)m * 2.0 * sizeof(double) + sizeof(int32_t));
	if (needBytes) *needBytes = bytes;
	e->tailCap = 0;
	if (bytes > (double)limitBytes || m > INT32_MAX) return 1;
	size_t nc = (size_t)e->T * (size_t)e->K;
	e->tailN = calloc(nc, sizeof *e->tailN);
	e->tailLo = malloc(nc * (size_t)m * sizeof *e->tailLo);
	e->tailHi = malloc(nc * (size_t)m * sizeof *e->tailHi);
	if (!e->tailN || !e->tailLo || !e->tailHi) {
		free(e->tailN);
		free(e->tailLo);
		free(e->tailHi);
		e->tailN = NULL;
		e->tailLo = e->tailHi = NULL;
		return -1;
	}
	e->tailCap = (int)m;
	return 0;
}

/* heap of n values in h: sign +1 a max-heap (the root the largest), -1 a min-heap */
static void heapPush(double *h, int32_t *n, int cap, double x, int sign)
{
	if (*n < cap) {
		int i = (*n)++;
		while (i > 0) {
			int parent = (i - 1) / 2;
			if (!(sign * (x - h[parent]) > 0)) break;
			h[i] = h[parent];
			i = parent;
		}
		h[i] = x;
		return;
	}
	/* full: x replaces the root when it belongs to the tail (smaller than the largest kept
	 * for the low tail), then sifts down */
	if (!(sign * (h[0] - x) > 0)) return;
	int i = 0, count = *n;
	for (;;) {
		int c = 2 * i + 1;
		if (c >= count) break;
		if (c + 1 < count && sign * (h[c + 1] - h[c]) > 0) c++;
		if (!(sign * (h[c] - x) > 0)) break;
		h[i] = h[c];
		i = c;
	}
	h[i] = x;
}

void ssMcEnvelope_Add(Envelope *e, const double *samples, long index)
{
	long n = (long)e->T * e->K;
	for (long i = 0; i < n; ++i) {
		double x = samples[i];
		ssMoments_Add(&e->acc[i], x, index);
		if (e->tailCap == 0 || isnan(x)) continue; /* NaN: not sampled, as the moments skip it */
		int32_t count = e->tailN[i];
		size_t at = (size_t)i * (size_t)e->tailCap;
		int32_t lo = count, hi = count;
		heapPush(e->tailLo + at, &lo, e->tailCap, x, +1);
		heapPush(e->tailHi + at, &hi, e->tailCap, x, -1);
		e->tailN[i] = lo;
	}
}

void ssMcEnvelope_Reset(Envelope *e)
{
	for (long i = 0; i < (long)e->T * e->K; ++i) ssMoments_Init(&e->acc[i]);
	if (e->tailN) memset(e->tailN, 0, (size_t)e->T * (size_t)e->K * sizeof *e->tailN);
}

static int cmpDouble(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* The two percentiles of cell i over its n values; NaN when its tails are not kept. */
static void cellPercentiles(const Envelope *e, long i, long n, double *sorted, double out[2])
{
	out[0] = out[1] = NAN;
	if (e->tailCap == 0 || n <= 0) return;
	long c = e->tailN[i];
	size_t at = (size_t)i * (size_t)e->tailCap;
	double *lo = sorted, *hi = sorted + e->tailCap;
	memcpy(lo, e->tailLo + at, (size_t)c * sizeof *lo);
	memcpy(hi, e->tailHi + at, (size_t)c * sizeof *hi);
	qsort(lo, (size_t)c, sizeof *lo, cmpDouble);
	qsort(hi, (size_t)c, sizeof *hi, cmpDouble);
	for (int l = 0; l < 2; ++l) {
		double h = (double)(n - 1) * kTailLevels[l] / 100.0;
		long r = (long)floor(h);
		double v[2];
		for (int j = 0; j < 2; ++j) {
			long rank = r + j < n ? r + j : r; /* the order statistic, 0-based over all n */
			if (rank < c) v[j] = lo[rank];
			else if (rank >= n - c) v[j] = hi[rank - (n - c)];
			else return; /* not in a tail: cannot happen with tailNeed's count */
		}
		out[l] = v[0] + (h - (double)r) * (v[1] - v[0]);
	}
}

/* "rel.distance[m]" matches a header "rel.distance[...]" whatever the unit spelling */
static int sameQuantity(const char *want, const char *have)
{
	size_t n = strcspn(want, "[");
	return strncmp(want, have, n) == 0 && (have[n] == '[' || have[n] == 0);
}

int ssMcEnvelope_Header(void *ctx, int n, const char *const *cols)
{
	EnvRec *r = ctx;
	r->timeCol = -1;
	for (int i = 0; i < n; ++i)
		if (sameQuantity(ssHist_Name(SS_HC_TIME), cols[i])) {
			r->timeCol = i;
			break;
		}
	for (int k = 0; k < r->e->K; ++k) {
		r->map[k] = -1;
		for (int i = 0; i < n; ++i)
			if (sameQuantity(r->e->names[k], cols[i])) {
				r->map[k] = i;
				break;
			}
	}
	return 0;
}

int ssMcEnvelope_Row(void *ctx, const double *v)
{
	EnvRec *r = ctx;
	if (r->timeCol < 0) return 0;
	double t = v[r->timeCol];
	double kk = floor(t / r->e->dt + 0.5);
	if (!(kk >= 0.0 && kk < (double)r->e->T)) return 0;
	long k = (long)kk;
	/* several rows may round to one grid time (output windows, the final row): keep the
	 * nearest; they are consecutive because rows come in time order */
	double off = fabs(t - kk * r->e->dt);
	if (r->seen[k] && !(k == r->lastK && off < r->lastOff)) return 0;
	r->seen[k] = 1;
	r->lastK = k;
	r->lastOff = off;
	for (int c = 0; c < r->e->K; ++c)
		r->data[k * r->e->K + c] = r->map[c] >= 0 ? v[r->map[c]] : NAN;
	return 0;
}

int ssMcEnvelope_WriteCsv(const Envelope *e, const ssScenario *s, const char *path, ssDiag *diag)
{
	double *sorted = NULL;
	if (e->tailCap > 0 && !(sorted = malloc(2 * (size_t)e->tailCap * sizeof *sorted))) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path, 0, 0, NULL, "out of memory for the envelope's percentiles");
		return -1;
	}
	ssAtomicFile af;
	FILE *fp = ssAtomic_Open(&af, path);
	if (!fp) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path, 0, 0, NULL, "cannot write: %s", strerror(errno));
		free(sorted);
		return -1;
	}
	fprintf(fp, "%s,runs", ssHist_Name(SS_HC_TIME));
	for (int k = 0; k < e->K; ++k) {
		const char *nm = e->names[k];
		int base = (int)strcspn(nm, "[");
		const char *unit = nm + base;
		fprintf(fp, ",%.*s.mean%s,%.*s.sd%s,%.*s.min%s,%.*s.max%s", base, nm, unit, base, nm,
		        unit, base, nm, unit, base, nm, unit);
		fprintf(fp, ",%.*s.mean_minus_3sd%s,%.*s.mean_plus_3sd%s", base, nm, unit, base, nm, unit);
		if (e->tailCap > 0) fprintf(fp, ",%.*s.p0.135%s,%.*s.p99.865%s", base, nm, unit, base, nm, unit);
		if (envCounted(nm)) fprintf(fp, ",%.*s.n[1]", base, nm);
	}
	fputc('\n', fp);
	for (int t = 0; t < e->T; ++t) {
		const ssMoments *m = &e->acc[(size_t)t * (size_t)e->K];
		long n = 0;
		for (int k = 0; k < e->K; ++k)
			if (m[k].n > n) n = m[k].n;
		if (n == 0) continue;
		double time = (double)t * e->dt;
		if (time > s->tEnd) time = s->tEnd;
		fprintf(fp, "%.17g,%ld", time, n);
		for (int k = 0; k < e->K; ++k) {
			if (m[k].n == 0) {
				fprintf(fp, ",,,,,,");
				if (e->tailCap > 0) fprintf(fp, ",,");
			} else {
				double sd = ssMoments_Sd(&m[k]), lo, hi;
				envBounds(e->names[k], m[k].max, &lo, &hi);
				fprintf(fp, ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", m[k].mean, sd, m[k].min, m[k].max,
				        fmin(fmax(m[k].mean - 3 * sd, lo), hi), fmin(fmax(m[k].mean + 3 * sd, lo), hi));
				if (e->tailCap > 0) {
					double pc[2];
					cellPercentiles(e, (long)t * e->K + k, m[k].n, sorted, pc);
					fprintf(fp, ",%.17g,%.17g", pc[0], pc[1]);
				}
			}
			if (envCounted(e->names[k])) fprintf(fp, ",%ld", m[k].n);
		}
		fputc('\n', fp);
	}
	free(sorted);
	if (ssAtomic_Commit(&af) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path, 0, 0, NULL, "cannot write: %s", strerror(errno));
		return -1;
	}
	return 0;
}
