/*
 * stagesep plugins --check NAME: a self-test for plugin authors.
 *
 * Creates instances of a mechanism or force plugin from random parameters within the
 * declared bounds, between two bodies in random states, and checks what the ABI promises:
 *   pure       evaluate at the same inputs gives the same outputs, bit for bit, also after an
 *              evaluation elsewhere (no hidden state is changed);
 *   finite     every force, moment, state rate and channel is finite;
 *   momentum   a mechanism between two bodies (two BODY parameters) exerts internal forces:
 *              the sum of its forces and the sum of its moments about a common point vanish;
 *   kinks      where the forcing kinks or jumps, in time at a fixed state and along a path
 *              between two states, a breakpoint is declared or an event function changes
 *              sign there (else the integrator steps over the kink at reduced order).
 * The random draws are reproducible (--seed). The bodies: a 2000 kg and a 500 kg stage
 * (dispersed), the upper 1 m ahead, slightly rotated, moving and spinning; the instance's own
 * states from their initial values (one that starts at 0, an extension since lock, forwards
 * only). Integrators have checks of their own (cmd_plugins_check_integrator.c).
 *
 * A plugin that reads another instance's parameters through ssHost.lookupReal (plume reads
 * its engine's nozzle data) names that instance in a text parameter without a default. When
 * such a parameter is named after a loaded plugin (plume's `engine`), the check first builds
 * an instance of that plugin from its own random draws, as a scenario would list it, names it
 * in the parameter and answers lookupReal from its parameters; the companion is only read,
 * never checked (its own --check does that).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/commands.h"
#include "plugin/registry.h"

int ssCmd_PluginsCheck(const ssLoadedPlugin *p, const ssRegistry *reg, uint64_t seed);
int ssCmd_PluginsCheckIntegrator(const ssLoadedPlugin *p); /* cmd_plugins_check_integrator.c */

enum { NB = 2, SAMPLES = 200, SCAN = 4001, ATTEMPTS = 200 };
#define CHECK_PI 3.14159265358979323846

/* splitmix64: small, good enough, reproducible on every platform */
static double uniform(uint64_t *s)
{
	uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
	z ^= z >> 31;
	return (double)(z >> 11) * 0x1.0p-53;
}

static double normal(uint64_t *s)
{
	double u = uniform(s), v = uniform(s);
	return sqrt(-2.0 * log(u > 0 ? u : 1e-300)) * cos(2.0 * CHECK_PI * v);
}

typedef struct Harness Harness;
struct Harness {
	const ssPluginDescriptor *d;
	const ssModelVTable *vt;
	int copies;
	double **real;
	int *realCount;
	const char **text;
	ssTable *tables;
	uint8_t *given;
	const char *bodyNames[NB];
	double bodyMass[NB], bodyInertia[NB][6];
	ssInstanceConfig cfg;
	ssHost host;
	ssInstanceInfo info;
	void *inst;
	int warnings;
	char firstWarning[512];
	Harness *companion;      /**< the instance a text parameter names (plume's engine), or NULL */
	int companionParam;      /**< that parameter's index */
};

typedef struct Sample {
	double t;
	ssBodyState b[NB];
	double *states;
} Sample;

typedef struct Output {
	int rc;
	ssWrench w[NB];
	double *rates, *channels;
} Output;

static void hostLog(void *context, ssLogLevel level, const char *instanceName, const char *message)
{
	(void)instanceName;
	Harness *h = context;
	if (level < SS_LOG_WARN) return;
	if (!h->warnings++) snprintf(h->firstWarning, sizeof h->firstWarning, "%s", message);
}

/* The parameters of the companion instance, as the host gives another instance's (sim.c
 * hostLookupReal: by instance and parameter name, one copy's value); -1 for any other. */
static int hostLookupReal(void *c, const char *i, const char *p, int copy, double *v)
{
	const Harness *h = c;
	const Harness *o = h->companion;
	if (!o || !o->inst || !i || strcmp(i, o->cfg.instanceName) != 0) return -1;
	for (int k = 0; k < o->d->paramCount; ++k) {
		if (strcmp(o->d->params[k].name, p) != 0) continue;
		if (copy < 0 || copy >= o->realCount[k] || o->d->params[k].type == SS_PARAM_STRING) return -1;
		*v = o->real[k][copy];
		return 0;
	}
	return -1;
}

static const char *hostResolvePath(void *c, const char *path, char *buf, size_t n)
{
	(void)c;
	return snprintf(buf, n, "%s", path) < (int)n ? buf : NULL;
}

static int hostBreakpoints(void *c, const char *i, double *t, int cap)
{
	(void)c, (void)i, (void)t, (void)cap;
	return -1;
}

/* A value within the row's bounds; times (unit "s") are sorted afterwards, see drawConfig. */
static double drawValue(uint64_t *s, const ssParamDef *d)
{
	if (d->flags & SS_PARAM_AZIMUTH) return 2.0 * CHECK_PI * uniform(s);
	double lo = d->minValue, hi = d->maxValue, u = uniform(s);
	double scale = d->defaultValue != 0 && isfinite(d->defaultValue) ? fabs(d->defaultValue) : 1.0;
	double x;
	if (isfinite(lo) && isfinite(hi)) x = lo + (hi - lo) * u;
	else if (isfinite(lo)) x = lo + scale * (0.05 + 1.95 * u);
	else if (isfinite(hi)) x = hi - scale * (0.05 + 1.95 * u);
	else x = (isfinite(d->defaultValue) ? d->defaultValue : 0.0) + scale * (2.0 * u - 1.0);
	if (d->type == SS_PARAM_INT) {
		x = round(x);
		if (x < lo) x = ceil(lo);
		if (x > hi) x = floor(hi);
	}
	if ((d->flags & SS_PARAM_MIN_EXCLUSIVE) && !(x > lo)) x = nextafter(lo, HUGE_VAL);
	return x;
}

static int isTime(const ssParamDef *d)
{
	return d->type == SS_PARAM_REAL && d->unit && !strcmp(d->unit, "s") && !(d->flags & SS_PARAM_AZIMUTH);
}

static int cmpDouble(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* Fills the parameter arrays: bodies in declaration order (lower, upper), every required
 * numeric parameter and three in four optional ones drawn, optional bodies half of the
 * time, strings and tables left to their
 * defaults. The drawn times of one copy are sorted in declaration order (t0 <= t1 <= t2,
 * rise <= duration) so that ordered time parameters are likely to be consistent. */
static void drawConfig(Harness *h, uint64_t *s)
{
	const ssPluginDescriptor *d = h->d;
	int bodyParams = 0;
	for (int i = 0; i < d->paramCount; ++i) {
		const ssParamDef *q = &d->params[i];
		int perCopy = (q->flags & (SS_PARAM_PER_COPY | SS_PARAM_AZIMUTH)) != 0;
		int k = perCopy ? h->copies : 1;
		h->given[i] = 0;
		h->text[i] = q->defaultText;
		switch (q->type) {
		case SS_PARAM_BODY: {
			/* a required body always, an optional one (aero's proximity_body, which wants a
			 * table beside it) half of the time: omitted, it is what the host gives, index -1 */
			if (!(q->flags & SS_PARAM_REQUIRED) && !q->defaultText && uniform(s) < 0.5) {
				h->real[i][0] = -1;
				h->text[i] = NULL;
				break;
			}
			int b = bodyParams++ % NB;
			h->real[i][0] = b;
			h->text[i] = h->bodyNames[b];
			h->given[i] = 1;
			break;
		}
		case SS_PARAM_REAL:
		case SS_PARAM_INT:
		case SS_PARAM_VECTOR3: {
			int n = q->type == SS_PARAM_VECTOR3 ? 3 * k : k;
			int give = (q->flags & SS_PARAM_REQUIRED) || uniform(s) < 0.75;
			for (int c = 0; c < n; ++c)
				h->real[i][c] = give ? drawValue(s, q) : q->defaultValue + ((q->flags & SS_PARAM_AZIMUTH) ? 2.0 * CHECK_PI * c / k : 0.0);
			h->given[i] = (uint8_t)give;
			break;
		}
		case SS_PARAM_BOOL:
			for (int c = 0; c < k; ++c) h->real[i][c] = q->defaultValue;
			break;
		default: break;
		}
	}
	for (int c = 0; c < h->copies; ++c) {
		double t[64];
		int n = 0;
		for (int i = 0; i < d->paramCount && n < 64; ++i)
			if (isTime(&d->params[i]) && h->given[i]) t[n++] = h->real[i][h->realCount[i] > c ? c : 0];
		qsort(t, (size_t)n, sizeof *t, cmpDouble);
		n = 0;
		for (int i = 0; i < d->paramCount && n < 64; ++i)
			if (isTime(&d->params[i]) && h->given[i]) {
				double v = t[n++];
				if (v >= d->params[i].minValue && v <= d->params[i].maxValue) h->real[i][h->realCount[i] > c ? c : 0] = v;
			}
	}
}

static void quatToDcm(const double q[4], double m[3][3])
{
	double w = q[0], x = q[1], y = q[2], z = q[3];
	m[0][0] = 1 - 2 * (y * y + z * z), m[0][1] = 2 * (x * y - w * z), m[0][2] = 2 * (x * z + w * y);
	m[1][0] = 2 * (x * y + w * z), m[1][1] = 1 - 2 * (x * x + z * z), m[1][2] = 2 * (y * z - w * x);
	m[2][0] = 2 * (x * z - w * y), m[2][1] = 2 * (y * z + w * x), m[2][2] = 1 - 2 * (x * x + y * y);
}

static void finishBody(ssBodyState *b)
{
	double n = sqrt(b->quat[0] * b->quat[0] + b->quat[1] * b->quat[1] + b->quat[2] * b->quat[2] + b->quat[3] * b->quat[3]);
	for (int k = 0; k < 4; ++k) b->quat[k] /= n;
	quatToDcm(b->quat, b->dcm);
	ssBody_ToInertial(b, b->velocity, b->velocityE);
}

/* Two stages near their mated position (upper 1 m ahead of lower), slightly rotated, moving
 * and spinning; the instance's states near their initial values. */
static void drawSample(const Harness *h, uint64_t *s, const double *initial, Sample *x)
{
	x->t = 2.0 * uniform(s);
	for (int i = 0; i < NB; ++i) {
		ssBodyState *b = &x->b[i];
		memset(b, 0, sizeof *b);
		for (int k = 0; k < 3; ++k) {
			b->position[k] = (i == 1 && k == 0 ? 1.0 : 0.0) + 0.05 * normal(s);
			b->velocity[k] = 0.5 * normal(s);
			b->rate[k] = normal(s);
		}
		b->quat[0] = 1.0;
		for (int k = 1; k < 4; ++k) b->quat[k] = 0.05 * normal(s);
		finishBody(b);
		b->mass = h->bodyMass[i];
		for (int k = 0; k < 3; ++k) b->inertia[k][k] = h->bodyInertia[i][k];
	}
	for (int k = 0; k < h->info.stateCount; ++k) {
		double y = initial[k];
		/* Wide enough to cross a mechanism's end of stroke (extensions of order 1 m). A state
		 * that starts at 0 (an extension since lock) is drawn forwards only: behind its start
		 * the stages would overlap, and a piston's gas volume may vanish there. */
		x->states[k] = y > 0 ? y * exp(0.5 * normal(s)) : y == 0 ? fabs(normal(s)) : y + normal(s);
	}
}

static void evaluate(const Harness *h, const Sample *x, Output *o)
{
	memset(o->w, 0, sizeof o->w);
	if (h->info.stateCount) memset(o->rates, 0, (size_t)h->info.stateCount * sizeof *o->rates);
	if (h->info.channelCount) memset(o->channels, 0, (size_t)h->info.channelCount * sizeof *o->channels);
	ssEvalContext ctx = {.structSize = sizeof ctx,
	                     .t = x->t,
	                     .bodyCount = NB,
	                     .bodies = x->b,
	                     .states = x->states,
	                     .stateRates = o->rates,
	                     .wrenches = o->w,
	                     .channels = o->channels,
	                     .bodyStride = sizeof(ssBodyState),
	                     .contactStride = sizeof(ssContact),
	                     .rowStride = sizeof(ssConstraintRow)};
	o->rc = h->vt->evaluate(h->inst, &ctx);
}

static void events(const Harness *h, const Sample *x, double *g)
{
	ssEvalContext ctx = {.structSize = sizeof ctx, .t = x->t, .bodyCount = NB, .bodies = x->b, .states = x->states,
	                     .bodyStride = sizeof(ssBodyState), .contactStride = sizeof(ssContact),
	                     .rowStride = sizeof(ssConstraintRow)};
	if (h->info.eventCount > 0 && h->vt->events) h->vt->events(h->inst, &ctx, g);
}

static int sameOutput(const Harness *h, const Output *a, const Output *b)
{
	return a->rc == b->rc && !memcmp(a->w, b->w, sizeof a->w) &&
	       (!h->info.stateCount || !memcmp(a->rates, b->rates, (size_t)h->info.stateCount * sizeof *a->rates)) &&
	       (!h->info.channelCount || !memcmp(a->channels, b->channels, (size_t)h->info.channelCount * sizeof *a->channels));
}

static int finiteOutput(const Harness *h, const Output *o, char *what, size_t n)
{
	for (int i = 0; i < NB; ++i)
		for (int k = 0; k < 3; ++k)
			if (!isfinite(o->w[i].force[k]) || !isfinite(o->w[i].moment[k])) {
				snprintf(what, n, "the %s on body %d", isfinite(o->w[i].force[k]) ? "moment" : "force", i);
				return 0;
			}
	for (int k = 0; k < h->info.stateCount; ++k)
		if (!isfinite(o->rates[k])) {
			snprintf(what, n, "the rate of state '%s'", h->info.stateNames ? h->info.stateNames[k] : "?");
			return 0;
		}
	for (int k = 0; k < h->info.channelCount; ++k)
		if (!isfinite(o->channels[k])) {
			snprintf(what, n, "channel '%s'", h->info.channelNames[k]);
			return 0;
		}
	return 1;
}

static double norm3(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/* |sum of forces| / sum |force| and the same for moments about the origin of E */
static void momentumDefect(const Sample *x, const Output *o, double *fRel, double *mRel)
{
	double F[3] = {0}, M[3] = {0}, fScale = 0, mScale = 0;
	for (int i = 0; i < NB; ++i) {
		double fE[3], mE[3], rxf[3];
		ssBody_ToInertial(&x->b[i], o->w[i].force, fE);
		ssBody_ToInertial(&x->b[i], o->w[i].moment, mE);
		const double *r = x->b[i].position;
		rxf[0] = r[1] * fE[2] - r[2] * fE[1];
		rxf[1] = r[2] * fE[0] - r[0] * fE[2];
		rxf[2] = r[0] * fE[1] - r[1] * fE[0];
		for (int k = 0; k < 3; ++k) {
			F[k] += fE[k];
			M[k] += mE[k] + rxf[k];
		}
		fScale += norm3(fE);
		mScale += norm3(mE) + norm3(r) * norm3(fE);
	}
	*fRel = fScale > 0 ? norm3(F) / fScale : 0;
	*mRel = mScale > 0 ? norm3(M) / mScale : 0;
}

/* Along a scan of SCAN points (parameter tau[i]), the forcing's second differences; a point
 * whose second difference stands far out of the typical one is a kink or a jump. Each one
 * must lie within two samples of a breakpoint (time scans) or of an event sign change.
 * Returns the number of unexplained kinks; the first goes to where. */
static int scanKinks(const Harness *h, Sample *from, Sample *to, int inTime, const double *bp, int nbp,
                     double *where, int *found)
{
	int nf = 12, ns = h->info.stateCount, ne = h->info.eventCount;
	double *f = calloc((size_t)SCAN * (size_t)nf, sizeof *f), *g = calloc((size_t)SCAN * (size_t)(ne ? ne : 1), sizeof *g);
	double *tau = calloc(SCAN, sizeof *tau), *d2 = calloc(SCAN, sizeof *d2);
	Sample x = *from;
	x.states = calloc((size_t)(ns ? ns : 1), sizeof *x.states);
	Output o = {.rates = calloc((size_t)(ns ? ns : 1), sizeof(double)),
	            .channels = calloc((size_t)(h->info.channelCount ? h->info.channelCount : 1), sizeof(double))};
	int unexplained = 0;
	*found = 0;
	if (!f || !g || !tau || !d2 || !x.states || !o.rates || !o.channels) goto done;
	for (int i = 0; i < SCAN; ++i) {
		double u = (double)i / (SCAN - 1);
		if (inTime) {
			tau[i] = from->t + u * (to->t - from->t);
			x.t = tau[i];
			memcpy(x.states, from->states, (size_t)ns * sizeof *x.states);
		} else {
			tau[i] = u;
			for (int b = 0; b < NB; ++b) {
				ssBodyState *xb = &x.b[b];
				const ssBodyState *p = &from->b[b], *q = &to->b[b];
				for (int k = 0; k < 3; ++k) {
					xb->position[k] = p->position[k] + u * (q->position[k] - p->position[k]);
					xb->velocity[k] = p->velocity[k] + u * (q->velocity[k] - p->velocity[k]);
					xb->rate[k] = p->rate[k] + u * (q->rate[k] - p->rate[k]);
				}
				for (int k = 0; k < 4; ++k) xb->quat[k] = p->quat[k] + u * (q->quat[k] - p->quat[k]);
				finishBody(xb);
			}
			for (int k = 0; k < ns; ++k) x.states[k] = from->states[k] + u * (to->states[k] - from->states[k]);
		}
		evaluate(h, &x, &o);
		for (int b = 0; b < NB; ++b)
			for (int k = 0; k < 3; ++k) {
				f[(size_t)i * nf + 6 * b + k] = o.w[b].force[k];
				f[(size_t)i * nf + 6 * b + 3 + k] = o.w[b].moment[k];
			}
		if (ne) events(h, &x, g + (size_t)i * ne);
	}
	for (int c = 0; c < nf; ++c) {
		double fmax = 0;
		for (int i = 0; i < SCAN; ++i) fmax = fmax > fabs(f[(size_t)i * nf + c]) ? fmax : fabs(f[(size_t)i * nf + c]);
		if (!(fmax > 0) || !isfinite(fmax)) continue;
		for (int i = 1; i + 1 < SCAN; ++i)
			d2[i] = fabs(f[(size_t)(i + 1) * nf + c] - 2 * f[(size_t)i * nf + c] + f[(size_t)(i - 1) * nf + c]);
		/* typical second difference: the median over the scan */
		double *sorted = malloc(SCAN * sizeof *sorted);
		if (!sorted) break;
		memcpy(sorted, d2 + 1, (SCAN - 2) * sizeof *sorted);
		qsort(sorted, SCAN - 2, sizeof *sorted, cmpDouble);
		double typical = sorted[(SCAN - 2) / 2];
		free(sorted);
		/* A smooth function sampled at SCAN points has second differences of order f'' h^2;
		 * a kink gives |slope jump| h, a jump the jump itself. 1000 x the median separates
		 * them by far; the 1e-9 floor keeps rounding noise (1e-16 relative) out. */
		double limit = 1000.0 * typical + 1e-9 * fmax;
		for (int i = 1; i + 1 < SCAN; ++i) {
			if (!(d2[i] > limit)) continue;
			double lo = tau[i >= 2 ? i - 2 : 0], hi = tau[i + 2 < SCAN ? i + 2 : SCAN - 1];
			int explained = 0;
			for (int k = 0; inTime && k < nbp && !explained; ++k) explained = bp[k] >= lo && bp[k] <= hi;
			for (int e = 0; e < ne && !explained; ++e)
				for (int j = i >= 2 ? i - 2 : 0; j < i + 2 && j + 1 < SCAN && !explained; ++j) {
					double a = g[(size_t)j * ne + e], b = g[(size_t)(j + 1) * ne + e];
					explained = (a <= 0 && b >= 0) || (a >= 0 && b <= 0);
				}
			++*found;
			if (!explained && !unexplained++) *where = tau[i];
			i += 2; /* one kink spans neighbouring second differences */
		}
	}
done:
	free(f);
	free(g);
	free(tau);
	free(d2);
	free(x.states);
	free(o.rates);
	free(o.channels);
	return unexplained;
}

static void freeHarness(Harness *h)
{
	if (h->companion) {
		freeHarness(h->companion);
		free(h->companion);
	}
	if (h->inst) h->vt->destroy(h->inst);
	for (int i = 0; h->real && i < h->d->paramCount; ++i) free(h->real[i]);
	free(h->real);
	free(h->realCount);
	free(h->text);
	free(h->tables);
	free(h->given);
}

static int report(int ok, const char *what)
{
	printf("  %-6s %s\n", ok ? "ok" : "FAILED", what);
	return ok ? 0 : 1;
}

/* The harness of plugin d (no instance yet): parameter arrays for up to four copies, the
 * host's services. 0, or -1 when memory ran out. */
static int initHarness(Harness *h, const ssPluginDescriptor *d)
{
	memset(h, 0, sizeof *h);
	h->d = d;
	h->vt = d->model;
	h->bodyNames[0] = "lower";
	h->bodyNames[1] = "upper";
	int n = d->paramCount > 0 ? d->paramCount : 1;
	int maxCopies = d->maxCopies > 1 ? (d->maxCopies < 4 ? d->maxCopies : 4) : 1;
	h->real = calloc((size_t)n, sizeof *h->real);
	h->realCount = calloc((size_t)n, sizeof *h->realCount);
	h->text = calloc((size_t)n, sizeof *h->text);
	h->tables = calloc((size_t)n, sizeof *h->tables);
	h->given = calloc((size_t)n, sizeof *h->given);
	if (!h->real || !h->realCount || !h->text || !h->tables || !h->given) return -1;
	for (int i = 0; i < d->paramCount; ++i) {
		h->realCount[i] = 3 * maxCopies;
		h->real[i] = calloc((size_t)(3 * maxCopies), sizeof **h->real);
		if (!h->real[i]) return -1;
	}
	h->host = (ssHost){.structSize = sizeof h->host,
	                   .context = h,
	                   .log = hostLog,
	                   .lookupReal = hostLookupReal,
	                   .resolvePath = hostResolvePath,
	                   .instanceBreakpoints = hostBreakpoints};
	return 0;
}

/* The copies and the two bodies' mass properties of one try. */
static void drawCopiesAndBodies(Harness *h, uint64_t *rng)
{
	const ssPluginDescriptor *d = h->d;
	int maxCopies = d->maxCopies > 1 ? (d->maxCopies < 4 ? d->maxCopies : 4) : 1;
	h->copies = 1 + (int)(uniform(rng) * maxCopies);
	if (h->copies > maxCopies) h->copies = maxCopies;
	for (int i = 0; i < d->paramCount; ++i) {
		int perCopy = (d->params[i].flags & (SS_PARAM_PER_COPY | SS_PARAM_AZIMUTH)) != 0;
		h->realCount[i] = (d->params[i].type == SS_PARAM_VECTOR3 ? 3 : 1) * (perCopy ? h->copies : 1);
	}
	for (int i = 0; i < NB; ++i) {
		h->bodyMass[i] = (i ? 500.0 : 2000.0) * exp(0.3 * normal(rng));
		for (int k = 0; k < 3; ++k) h->bodyInertia[i][k] = h->bodyMass[i] * (k ? 2.0 : 0.5) * exp(0.2 * normal(rng));
		for (int k = 3; k < 6; ++k) h->bodyInertia[i][k] = 0;
	}
}

/* Parameters drawn (copies and bodies already drawn) and one create. 1 when created. */
static int tryCreate(Harness *h, uint64_t *rng, const char *instanceName, char *err, size_t errSize)
{
	const ssPluginDescriptor *d = h->d;
	drawConfig(h, rng);
	if (h->companion) { /* the text parameter names the companion */
		h->text[h->companionParam] = h->companion->cfg.instanceName;
		h->given[h->companionParam] = 1;
	}
	h->cfg = (ssInstanceConfig){.structSize = sizeof h->cfg,
	                            .instanceName = instanceName,
	                            .copies = h->copies,
	                            .paramCount = d->paramCount,
	                            .real = (const double *const *)h->real,
	                            .text = h->text,
	                            .tables = h->tables,
	                            .given = h->given,
	                            .bodyCount = NB,
	                            .bodyNames = h->bodyNames,
	                            .bodyMass = h->bodyMass,
	                            .bodyInertia = (const double(*)[6])h->bodyInertia};
	memset(&h->info, 0, sizeof h->info);
	h->info.structSize = sizeof h->info;
	h->warnings = 0;
	err[0] = 0;
	h->inst = h->vt->create(&h->cfg, &h->host, &h->info, err, errSize);
	return h->inst != NULL;
}

/* The text parameter without a default that is named after a loaded mechanism or force
 * plugin other than d (plume's `engine`): its index, and that plugin in *other; -1 when none. */
static int companionParamOf(const ssPluginDescriptor *d, const ssRegistry *reg, const ssPluginDescriptor **other)
{
	for (int i = 0; reg && i < d->paramCount; ++i) {
		const ssParamDef *q = &d->params[i];
		if (q->type != SS_PARAM_STRING || q->defaultText) continue;
		for (int k = 0; k < ssRegistry_Count(reg); ++k) {
			const ssPluginDescriptor *o = ssRegistry_At(reg, k)->desc;
			if (o != d && o->kind != SS_PLUGIN_INTEGRATOR && o->model && !strcmp(o->name, q->name)) {
				*other = o;
				return i;
			}
		}
	}
	return -1;
}

int ssCmd_PluginsCheck(const ssLoadedPlugin *p, const ssRegistry *reg, uint64_t seed)
{
	const ssPluginDescriptor *d = p->desc;
	if (d->kind == SS_PLUGIN_INTEGRATOR) return ssCmd_PluginsCheckIntegrator(p);
	printf("stagesep plugins --check %s (%s, seed %llu)\n", d->name, p->file, (unsigned long long)seed);
	Harness h;
	uint64_t rng = seed;
	const ssPluginDescriptor *other = NULL;
	int companionParam = companionParamOf(d, reg, &other);
	if (initHarness(&h, d) != 0 ||
	    (companionParam >= 0 && (!(h.companion = malloc(sizeof *h.companion)) || initHarness(h.companion, other) != 0))) {
		freeHarness(&h);
		fprintf(stderr, "stagesep plugins --check: out of memory\n");
		return SS_EXIT_INTERNAL;
	}
	h.companionParam = companionParam;
	char err[512] = "";
	int attempt = 0, companionTries = 0;
	for (; attempt < ATTEMPTS && !h.inst; ++attempt) {
		drawCopiesAndBodies(&h, &rng);
		if (h.companion) {
			/* a new companion for every try: the plugin may refuse its values (plume: an
			 * engine with a buildup table, or k(k-1)Ma^2 <= 2); it sees the same two bodies */
			Harness *o = h.companion;
			if (o->inst) o->vt->destroy(o->inst);
			o->inst = NULL;
			for (int k = 0; k < ATTEMPTS && !o->inst; ++k, ++companionTries) {
				drawCopiesAndBodies(o, &rng);
				memcpy(o->bodyMass, h.bodyMass, sizeof o->bodyMass);
				memcpy(o->bodyInertia, h.bodyInertia, sizeof o->bodyInertia);
				tryCreate(o, &rng, other->name, err, sizeof err);
			}
			if (!o->inst) {
				char why[sizeof err];
				memcpy(why, err, sizeof why);
				snprintf(err, sizeof err, "its %.64s instance could not be created: %.400s", other->name, why);
				continue;
			}
		}
		tryCreate(&h, &rng, d->name, err, sizeof err);
	}
	if (!h.inst) {
		printf("  FAILED could not create an instance from %d random parameter sets within the declared bounds;\n"
		       "         the last refusal: %s\n"
		       "  (a plugin may refuse combinations its table cannot express; --seed draws other sets)\n",
		       ATTEMPTS, err[0] ? err : "(no reason given)");
		freeHarness(&h);
		return SS_EXIT_REQUIREMENT;
	}
	if (h.companion)
		printf("  companion: parameter '%s' names an instance of plugin %s, drawn at random within its bounds (%d tries);\n"
		       "         the checks below are the %s instance's, which reads the companion through lookupReal\n",
		       d->params[companionParam].name, other->name, companionTries, d->name);
	int bodyParams = 0;
	for (int i = 0; i < d->paramCount; ++i) bodyParams += d->params[i].type == SS_PARAM_BODY;
	int twoBody = d->kind == SS_PLUGIN_MECHANISM && bodyParams >= 2;
	printf("  instance: %d cop%s, %d states, %d events, %d channels (parameter set %d of the draws%s%s)\n", h.copies,
	       h.copies == 1 ? "y" : "ies", h.info.stateCount, h.info.eventCount, h.info.channelCount, attempt,
	       h.warnings ? "; create warned: " : "", h.warnings ? h.firstWarning : "");

	int ns = h.info.stateCount, nc = h.info.channelCount;
	double *initial = calloc((size_t)(ns ? ns : 1), sizeof *initial);
	Sample xs[2];
	Output out[3];
	for (int k = 0; k < 2; ++k) xs[k].states = calloc((size_t)(ns ? ns : 1), sizeof(double));
	for (int k = 0; k < 3; ++k) {
		out[k].rates = calloc((size_t)(ns ? ns : 1), sizeof(double));
		out[k].channels = calloc((size_t)(nc ? nc : 1), sizeof(double));
	}
	int failed = 0, checks = 0;
	char line[1024], what[256] = "";
	if (ns && h.vt->initialStates) h.vt->initialStates(h.inst, initial);

	/* pure and finite */
	int impure = -1, nonfinite = -1, refused = -1;
	double worstF = 0, worstM = 0;
	for (int i = 0; i < SAMPLES; ++i) {
		drawSample(&h, &rng, initial, &xs[0]);
		drawSample(&h, &rng, initial, &xs[1]);
		evaluate(&h, &xs[0], &out[0]);
		evaluate(&h, &xs[1], &out[1]);
		evaluate(&h, &xs[0], &out[2]);
		if (impure < 0 && !sameOutput(&h, &out[0], &out[2])) impure = i;
		if (out[0].rc != 0) {
			if (refused < 0) refused = i;
			continue;
		}
		if (nonfinite < 0 && !finiteOutput(&h, &out[0], what, sizeof what)) nonfinite = i;
		if (twoBody) {
			double fr, mr;
			momentumDefect(&xs[0], &out[0], &fr, &mr);
			worstF = fr > worstF ? fr : worstF;
			worstM = mr > worstM ? mr : worstM;
		}
	}
	snprintf(line, sizeof line,
	         impure < 0 ? "evaluate is pure: %d random states, each evaluated again after another, same outputs bit for bit"
	                    : "evaluate is not pure: at state %d a second call gave other outputs (it changes the instance "
	                      "or reads something that changes)",
	         impure < 0 ? SAMPLES : impure);
	failed += report(impure < 0, line), ++checks;
	if (refused >= 0)
		snprintf(line, sizeof line, "evaluate returned failure at random state %d (t = %.6g s)", refused, xs[0].t);
	else if (nonfinite >= 0)
		snprintf(line, sizeof line, "outputs not finite at random state %d: %s", nonfinite, what);
	else
		snprintf(line, sizeof line, "outputs finite: forces, moments, %d state rates and %d channels at %d states", ns, nc,
		         SAMPLES);
	failed += report(refused < 0 && nonfinite < 0, line), ++checks;
	if (twoBody) {
		/* internal forces: what one body gets the other gets with the opposite sign, on one
		 * line; left over is rounding, some 1e-16 relative; 1e-9 leaves room for sums of
		 * many copies and still catches a force applied at the wrong point */
		int ok = worstF <= 1e-9 && worstM <= 1e-9;
		snprintf(line, sizeof line,
		         "momentum (two-body mechanism, forces internal): worst |sum F| / sum |F| = %.2g, worst |sum M| / "
		         "scale = %.2g (limit 1e-9)%s",
		         worstF, worstM, ok ? "" : ": the forces are not equal and opposite on one line");
		failed += report(ok, line), ++checks;
	} else {
		printf("  %-6s momentum: not checked (%s)\n", "-",
		       d->kind == SS_PLUGIN_FORCE ? "a force model may exert external forces" : "a mechanism on one body");
	}

	/* breakpoints: total count, asked again with room when there are more */
	int nbp = 0, cap = 16;
	double *bp = malloc((size_t)cap * sizeof *bp);
	if (bp && h.vt->breakpoints) {
		nbp = h.vt->breakpoints(h.inst, bp, cap);
		if (nbp > cap) {
			double *more = realloc(bp, (size_t)nbp * sizeof *bp);
			if (more) {
				bp = more;
				cap = nbp;
				nbp = h.vt->breakpoints(h.inst, bp, cap);
			}
		}
		if (nbp < 0 || nbp > cap) nbp = 0;
	}
	double tLo = 0, tHi = 1;
	for (int k = 0; k < nbp; ++k)
		if (isfinite(bp[k])) {
			tLo = bp[k] - 0.1 < tLo ? bp[k] - 0.1 : tLo;
			tHi = bp[k] * 1.1 + 0.1 > tHi ? bp[k] * 1.1 + 0.1 : tHi;
		}
	drawSample(&h, &rng, initial, &xs[0]);
	double *keep = xs[1].states; /* the time scan's end is the same state at a later time */
	xs[1] = xs[0];
	xs[0].t = tLo;
	xs[1].t = tHi;
	double where = 0;
	int found = 0;
	int bad = scanKinks(&h, &xs[0], &xs[1], 1, bp, nbp, &where, &found);
	xs[1].states = keep;
	if (bad)
		snprintf(line, sizeof line,
		         "kinks in time: the force kinks or jumps at t = %.6g s where no breakpoint or event is declared "
		         "(%d unexplained of %d, %d samples over [%g, %g] s, %d breakpoints)",
		         where, bad, found, SCAN, tLo, tHi, nbp);
	else
		snprintf(line, sizeof line, "kinks in time: %d found over [%g, %g] s at a fixed state, each at one of the %d "
		         "declared breakpoints or an event", found, tLo, tHi, nbp);
	failed += report(!bad, line), ++checks;

	int badPath = 0, foundPath = 0;
	double wherePath = 0;
	for (int k = 0; k < 4 && !badPath; ++k) {
		drawSample(&h, &rng, initial, &xs[0]);
		drawSample(&h, &rng, initial, &xs[1]);
		xs[1].t = xs[0].t;
		int f;
		badPath = scanKinks(&h, &xs[0], &xs[1], 0, NULL, 0, &wherePath, &f);
		foundPath += f;
	}
	if (badPath)
		snprintf(line, sizeof line,
		         "kinks along state paths: the force kinks or jumps at %.3g of the way between two states where no "
		         "event function changes sign (declare an event there)",
		         wherePath);
	else
		snprintf(line, sizeof line, "kinks along 4 paths between random states: %d found, each where an event changes sign",
		         foundPath);
	failed += report(!badPath, line), ++checks;

	printf("result: %s (%d of %d checks failed)\n", failed ? "FAILED" : "ok", failed, checks);
	free(bp);
	free(initial);
	for (int k = 0; k < 2; ++k) free(xs[k].states);
	for (int k = 0; k < 3; ++k) {
		free(out[k].rates);
		free(out[k].channels);
	}
	freeHarness(&h);
	return failed ? SS_EXIT_REQUIREMENT : SS_EXIT_OK;
}
