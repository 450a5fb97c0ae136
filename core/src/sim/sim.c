/*
 * The simulation loop: state vector, 6-DOF equations (PHYSICS.md 2), plugin dispatch,
 * constraint forces, breakpoints, event location with dense output, history recording.
 *
 * State vector layout: per body 13 numbers
 *   [0..2]  CG position in E, m
 *   [3..6]  attitude quaternion (w, x, y, z), B to E (normalised where used, not in the state:
 *           re-normalising would break the integrators' FSAL and error estimates)
 *   [7..9]  CG velocity in B (u, v, w), m/s
 *   [10..12] body rate in B (p, q, r), rad/s
 * followed by the plugins' continuous states in scenario order.
 */
#include "sim/sim.h"

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "body/rigidbody.h"
#include "contact/contact.h"
#include "sim/atolscale.h"
#include "sim/columns.h"
#include "sim/constraints.h"
#include "sim/outclock.h"
#include "sim/polybound.h"
#include "sim/runvalues.h"
#include "util/grow.h"

#define BODY_STATES 13
#define MAX_CONTACTS 16
/* Event times are located on the integrator's dense output to this width (s). */
#define EVENT_TIME_TOL 1e-13

typedef struct Instance {
	const ssPluginUse *use;
	const ssModelVTable *vt;
	void *handle;
	ssInstanceInfo info;
	ssInstanceConfig cfg;
	int stateOffset;
	int eventOffset;
	int channelOffset;
	int rowStart, rowsNow; /* this evaluation's rows in Sim.rows */
	int isMechanism;
} Instance;

/* What bounds how fast a part's surface can move under its body's rotation (certified
 * clearance skipping, docs/contact.md): its centre c and bounding radius about it in B; for a
 * solid of revolution also its axis (B), since the spin about its own axis moves no surface
 * point off the surface. */
typedef enum { PART_ANY, PART_REVOLUTION, PART_SPHERE } PartSymmetry;
typedef struct PartBound {
	PartSymmetry symmetry;
	double axis[3];     /* unit, B (PART_REVOLUTION) */
	double position[3]; /* c, B, m */
	double radius;      /* bounding radius about c, m */
	/* over the last step (stepRateBound), bounds on the speed of c about the CG, |w x c|, and
	 * on the fastest a surface point moves about c, its symmetry's spin left out (m/s); and
	 * C(q_mid) (w x c) over the step as Bernstein control vectors (degree 7, E, m/s), which
	 * differs from C(q) (w x c) by at most centreTurn (m/s) */
	double centreSpeed, spin;
	double centreControls[8][3], centreTurn;
} PartBound;

/* Process-wide switches (tests and benchmarks) */
static int gClearanceSkipping = 1;
static int gClearanceDeferral = 1;
static int gProfiling = 0;
static int gOutcomeTracking = 1;

void ssSim_SetClearanceSkipping(int on) { gClearanceSkipping = on != 0; }
void ssSim_SetClearanceDeferral(int on) { gClearanceDeferral = on != 0; }
void ssSim_SetProfiling(int on) { gProfiling = on != 0; }
void ssSim_SetOutcomeTracking(int on) { gOutcomeTracking = on != 0; }
static ssSampleClearance gSampleClearance = SS_SAMPLE_CLEARANCE_FAST;
void ssSim_SetSampleClearance(ssSampleClearance mode) { gSampleClearance = mode; }

static double nowSeconds(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* An optional ssModelVTable field is usable when the plugin's table is long enough. */
#define HAS_MODEL_FIELD(vt, f) ((vt)->structSize >= offsetof(ssModelVTable, f) + sizeof((vt)->f))

typedef struct Sim {
	const ssScenario *s;
	const ssRunOptions *opt;
	ssRunValues values; /* the bodies and parameter arrays with this run's values (opt->values) */
	int bodyCount;
	int size; /* state vector length */
	int instanceCount;
	Instance *inst;
	ssBodyState bodies[SS_MAX_BODIES];
	double inertiaRate[SS_MAX_BODIES][3][3];
	ssWrench wrench[SS_MAX_BODIES];
	int eventCount;      /* plugin events + clearance */
	int clearanceEvent;  /* index of the clearance event, -1 when none */
	double *g, *gPrev, *gScratch;
	int channelCount;
	double *channels;
	int maxRows;
	ssConstraintRow *rows;
	double *lambda; /* multipliers of the rows, N or N m */
	int massCount;
	int *massInst;
	ssGeometry *geom;
	ssContact contacts[MAX_CONTACTS];
	ssContactSet contactSet;
	ssClearance clearance; /* of the last query */
	int pairCount;         /* body pairs with their own clearance (ssScenario.clearancePairs) */
	ssClearance *pairClear; /* each pair's, of the last query with pairs (pairCount entries) */
	ssHost host;
	ssDiag *logDiag; /* ssSimulate_Check: plugin log messages become located warnings here */
	double *scratchRates; /* for channel evaluations */
	/* the last successful derivative evaluation: the state it was at and its rates. An FSAL
	 * integrator's last stage of an accepted step is the step's end, so the per-step
	 * acceleration maxima reuse it instead of evaluating again. Invalidated wherever plugin
	 * state changes (events, restarts) */
	double *lastEvalY, *lastEvalRates, lastEvalT, lastEvalSegmentEnd;
	int lastEvalValid;
	/* Which evaluations are kept: an FSAL integrator's step ends with two evaluations at its
	 * end time (dopri5's stages 6 and 7), so only an evaluation at the time of the one before
	 * it is copied; when trackAccelerations finds the last evaluation at its time left
	 * uncopied (another integrator), every evaluation is copied for the rest of the run. */
	double prevEvalT;
	int lastEvalUncopied, copyEveryEval;
	char failure[400];
	/* While stepping towards a breakpoint tb, plugins see times strictly below tb: the last
	 * stage of a step that lands on tb is evaluated at tb itself, where a switched forcing
	 * (t >= tb) would already be on. HUGE_VAL when the segment ends at no breakpoint. */
	double segmentEnd;
	double coningNum[SS_MAX_BODIES], coningDen[SS_MAX_BODIES]; /* the largest coning ratio so far */
	/* the dense output at the last step's end (denseKinematics): the state and the bodies'
	 * kinematics, valid while endCached equals stepSerial (bumped by every step and restart) */
	long stepSerial, endCached;
	double stepEnd, endT, *endY;
	ssBodyState endBodies[SS_MAX_BODIES];
	double massT;  /* the time of the mass properties in bodies[] (with a plugin's massChange) */
	int massValid; /* 0 until computed and after an event (computeMassProperties) */
	double inertiaInv[SS_MAX_BODIES][3][3]; /* of bodies[b].inertia, valid when inertiaInvValid[b] */
	int inertiaInvValid[SS_MAX_BODIES];
	/* bodies[b].inertia has no products of inertia (the common case: principal axes), set with
	 * inertiaInv: bodyDynamics then multiplies by the diagonals alone. The products it leaves
	 * out are zeros, so the rates are the general path's up to the sign of a zero. */
	int inertiaDiagonal[SS_MAX_BODIES];
	double bodyMass[SS_MAX_BODIES];       /* t = 0 mass properties handed to plugins */
	double bodyInertia[SS_MAX_BODIES][6];
	double extremeLast[SS_MAX_BODIES][2]; /* tip-off (rad/s) and coning (rad) at the last tracked point */
	double spinLast;                      /* largest body rate magnitude there, rad/s */
	/* the same at the dense output's step end, as stepExtremes computed them (valid while
	 * endExtremesSerial equals stepSerial): trackExtremes at the step's end takes them when
	 * the bodies there are that dense output's (stepEndBodies) instead of computing them again */
	double endExtremes[SS_MAX_BODIES][2], endSpin;
	long endExtremesSerial;
	/* each relative pair's interface gap and CG distance (PAIR_GAP, PAIR_DISTANCE) there, m;
	 * NaN with one body */
	double pairLast[SS_MAX_REL_PAIRS][2];
	double unwrapped[SS_MAX_BODIES][2];   /* roll and yaw without the +-pi wrap, rad */
	double unwrapRaw[SS_MAX_BODIES][2];   /* their wrapped values at the last tracked point, rad */
	/* separation planes of the relative pairs: stations along each body's x axis (m, B) */
	double planeA[SS_MAX_REL_PAIRS], planeB[SS_MAX_REL_PAIRS];
	/* a pair side by side at t = 0 (strap-on, fairing half): its interface gap is measured
	 * along the initial lateral CG offset, fixed in A (unit, A's body axes), from that offset
	 * (m); an axial gap would read a booster sliding aft as interpenetration */
	int gapLateral[SS_MAX_REL_PAIRS];
	double gapNormalA[SS_MAX_REL_PAIRS][3], gapOffset[SS_MAX_REL_PAIRS];
	/* roll and yaw followed through the history's samples without the +-pi wrap (rad) */
	double histPrev[SS_MAX_BODIES][2], histUnwrapped[SS_MAX_BODIES][2];
	long samplesRecorded;
	/* certified clearance skipping */
	int skipping;                         /* on for this run (switch on, no mesh parts) */
	int suppressClearance;                /* computeEvents leaves the clearance query out */
	PartBound *partBounds;                /* per part, bodies in order */
	int partStart[SS_MAX_BODIES + 1];     /* body b's parts: partBounds[partStart[b] .. partStart[b+1]) */
	ssClearanceWork *work;                /* the outcome's counters */
} Sim;

static long defaultMaxSteps; /* 0: the scenario's, else SS_DEFAULT_MAX_STEPS */
static ssRunProgress *defaultProgress;
static ssRunLogFn defaultLog;
static void *defaultLogContext;

void ssSetDefaultRunLog(ssRunLogFn log, void *context)
{
	defaultLog = log;
	defaultLogContext = context;
}

void ssSetDefaultRunLimits(long maxSteps, ssRunProgress *progress)
{
	defaultMaxSteps = maxSteps;
	defaultProgress = progress;
}

ssRunOptions ssDefaultRunOptions(void)
{
	ssRunOptions o;
	memset(&o, 0, sizeof o);
	o.recordChannels = 1;
	o.maxSteps = defaultMaxSteps;
	o.progress = defaultProgress;
	o.log = defaultLog;
	o.logContext = defaultLogContext;
	return o;
}

/* ---------------- host services ---------------- */

static void hostLog(void *context, ssLogLevel level, const char *instanceName, const char *message)
{
	Sim *sim = context;
	if (sim->logDiag && level >= SS_LOG_WARN) {
		const ssPluginUse *u = instanceName ? ssScenario_FindModel(sim->s, instanceName) : NULL;
		ssDiag_Add(sim->logDiag, SS_DIAG_WARNING, sim->s->path, u ? u->loc.line : 0, u ? u->loc.column : 0,
		           instanceName, "%s", message);
		return;
	}
	if (sim->opt->quiet && level < SS_LOG_ERROR) return;
	if (sim->opt->log) sim->opt->log(sim->opt->logContext, level, instanceName, message);
}

static int hostLookupReal(void *context, const char *instanceName, const char *paramName, int copy,
                          double *value)
{
	Sim *sim = context;
	const ssPluginUse *u = ssScenario_FindModel(sim->s, instanceName);
	if (!u) return -1;
	const ssPluginDescriptor *d = u->plugin->desc;
	const double *const *real = ssRunValues_Real(&sim->values, sim->s, (int)(u - sim->s->models));
	for (int i = 0; i < d->paramCount; ++i) {
		if (strcmp(d->params[i].name, paramName) != 0) continue;
		if (!real || !real[i] || copy < 0 || copy >= u->realCount[i]) return -1;
		*value = real[i][copy];
		return 0;
	}
	return -1;
}

static int hostInstanceBreakpoints(void *context, const char *instanceName, double *times, int capacity)
{
	Sim *sim = context;
	for (int i = 0; i < sim->instanceCount; ++i) {
		Instance *in = &sim->inst[i];
		if (strcmp(in->use->name, instanceName) != 0) continue;
		return in->vt->breakpoints ? in->vt->breakpoints(in->handle, times, capacity) : 0;
	}
	return -1;
}

static const char *hostResolvePath(void *context, const char *path, char *buf, size_t bufSize)
{
	Sim *sim = context;
	if (!path) return NULL;
	int n;
	if (path[0] == '/' || !sim->s->dir)
		n = snprintf(buf, bufSize, "%s", path);
	else
		n = snprintf(buf, bufSize, "%s/%s", sim->s->dir, path);
	return (n < 0 || (size_t)n >= bufSize) ? NULL : buf;
}

/* ---------------- kinematics and dynamics ---------------- */

/* The bodies' kinematics from the state y: position, unit quaternion, DCM, velocities in B
 * and E, rates. The mass properties are left as they are (computeMassProperties). */
/* A body's position, unit quaternion and DCM from pose[0..6] (CG position, quaternion not
 * necessarily of unit length): a state's first 7 values, or a stored pose. */
static void setBodyPoseInv(ssBodyState *bs, const double *pose, double inv)
{
	memcpy(bs->position, pose, 3 * sizeof(double));
	/* the DCM from the unit quaternion held in locals: reading it back from bs->quat waited on
	 * the stores just made (the same numbers either way) */
	const double q[4] = {pose[3] * inv, pose[4] * inv, pose[5] * inv, pose[6] * inv};
	memcpy(bs->quat, q, sizeof q);
	ssQuat_ToDcmUnit(q, bs->dcm);
}

static void setBodyPose(ssBodyState *bs, const double *pose)
{
	setBodyPoseInv(bs, pose, 1.0 / sqrt(pose[3] * pose[3] + pose[4] * pose[4] + pose[5] * pose[5] + pose[6] * pose[6]));
}

static void computeKinematics(Sim *sim, const double *y)
{
	double inv[SS_MAX_BODIES];
	for (int b = 0; b < sim->bodyCount; ++b) {
		const double *q = y + BODY_STATES * b + 3;
		inv[b] = 1.0 / sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
	}
	for (int b = 0; b < sim->bodyCount; ++b) {
		const double *yb = y + BODY_STATES * b;
		ssBodyState *bs = &sim->bodies[b];
		setBodyPoseInv(bs, yb, inv[b]);
		memcpy(bs->velocity, yb + 7, 3 * sizeof(double));
		memcpy(bs->rate, yb + 10, 3 * sizeof(double));
		ssBody_ToInertial(bs, bs->velocity, bs->velocityE);
	}
}

/* The bodies' mass properties at time t from the plugins' mass changes. A plugin's
 * massChange is a function of t and of the instance's mode, which only onEvent changes
 * (evaluate must not change an instance), so the values of the last t are kept until t
 * changes or an event is handled (massValid): the tracking and output at a step's end ask
 * for the same t several times. Constant mass properties are set once in setupSim. */
static void computeMassProperties(Sim *sim, double t)
{
	if (sim->massCount == 0 || (sim->massValid && sim->massT == t)) return;
	for (int b = 0; b < sim->bodyCount; ++b) {
		ssBodyState *bs = &sim->bodies[b];
		double mp[6];
		memcpy(mp, sim->values.bodies[b].inertia, sizeof mp);
		double mass = sim->values.bodies[b].mass, irate[6] = {0};
		for (int k = 0; k < sim->massCount; ++k) {
			Instance *in = &sim->inst[sim->massInst[k]];
			ssMassChange mc;
			memset(&mc, 0, sizeof mc);
			if (in->vt->massChange(in->handle, b, t, &mc)) {
				mass += mc.mass;
				for (int j = 0; j < 6; ++j) {
					mp[j] += mc.inertia[j];
					irate[j] += mc.inertiaRate[j];
				}
			}
		}
		bs->mass = mass;
		ssInertia_Tensor(mp, bs->inertia);
		ssInertia_Tensor(irate, sim->inertiaRate[b]);
		sim->inertiaInvValid[b] = 0;
	}
	sim->massT = t;
	sim->massValid = 1;
}

static void computeBodies(Sim *sim, double t, const double *y)
{
	computeKinematics(sim, y);
	computeMassProperties(sim, t);
}

/* The dense output at tq into yTmp and the bodies' kinematics there. The step's end is asked
 * for by the clearance rate bound, the extremes and the end clearance: it is interpolated
 * and its kinematics computed once a step (the same operations on the same numbers, so the
 * same values), then copied. */
static void denseKinematics(Sim *sim, const ssIntegratorVTable *iv, void *integ, double tq, double *yTmp)
{
	const size_t kinematics = offsetof(ssBodyState, mass); /* position .. velocityE */
	if (sim->endCached == sim->stepSerial && tq == sim->endT) {
		memcpy(yTmp, sim->endY, sizeof(double) * (size_t)sim->size);
		for (int b = 0; b < sim->bodyCount; ++b) memcpy(&sim->bodies[b], &sim->endBodies[b], kinematics);
		return;
	}
	iv->interpolate(integ, tq, yTmp);
	computeKinematics(sim, yTmp);
	if (tq == sim->stepEnd && sim->endY) {
		memcpy(sim->endY, yTmp, sizeof(double) * (size_t)sim->size);
		for (int b = 0; b < sim->bodyCount; ++b) memcpy(&sim->endBodies[b], &sim->bodies[b], kinematics);
		sim->endT = tq;
		sim->endCached = sim->stepSerial;
	}
}

/* The bodies at the step's end state (t, y) (computeBodies): the kinematics of the dense
 * output there (denseKinematics) when it is that very state, bit for bit, which it nearly
 * always is (the interpolant is exact at the step's end up to round-off). */
static int stepEndBodies(Sim *sim, double t, const double *y)
{
	const size_t kinematics = offsetof(ssBodyState, mass); /* position .. velocityE */
	if (sim->endCached == sim->stepSerial && t == sim->endT &&
	    memcmp(sim->endY, y, sizeof(double) * BODY_STATES * (size_t)sim->bodyCount) == 0) {
		for (int b = 0; b < sim->bodyCount; ++b) memcpy(&sim->bodies[b], &sim->endBodies[b], kinematics);
		computeMassProperties(sim, t);
		return 1;
	}
	computeBodies(sim, t, y);
	return 0;
}

/* The dense output at tq into yTmp and the bodies there (computeBodies). */
static void denseBodies(Sim *sim, const ssIntegratorVTable *iv, void *integ, double tq, double *yTmp)
{
	denseKinematics(sim, iv, integ, tq, yTmp);
	computeMassProperties(sim, tq);
}

static void fillContext(Sim *sim, Instance *in, ssEvalContext *ctx, double t, const double *y, double *dydt,
                        double *channels)
{
	ctx->structSize = sizeof *ctx;
	ctx->t = t;
	ctx->bodyCount = sim->bodyCount;
	ctx->bodies = sim->bodies;
	ctx->states = y + in->stateOffset;
	ctx->stateRates = dydt ? dydt + in->stateOffset : NULL;
	ctx->wrenches = sim->wrench;
	ctx->channels = channels ? channels + in->channelOffset : NULL;
	ctx->contacts = sim->geom ? &sim->contactSet : NULL;
	ctx->bodyStride = sizeof *sim->bodies;
	ctx->contactStride = sizeof(ssContact);
	ctx->rowStride = sizeof *sim->rows;
}

/* withPairs: also each tracked pair's clearance into sim->pairClear (the loop's queries on
 * the trajectory); the contact forces' queries inside the equations of motion need only the
 * overall clearance and contacts and leave pairClear as it was. */
static void queryContactsWith(Sim *sim, int withPairs)
{
	double t0 = gProfiling ? nowSeconds() : 0.0;
	double pos[SS_MAX_BODIES][3], dcm[SS_MAX_BODIES][3][3];
	for (int b = 0; b < sim->bodyCount; ++b) {
		memcpy(pos[b], sim->bodies[b].position, sizeof pos[b]);
		memcpy(dcm[b], sim->bodies[b].dcm, sizeof dcm[b]);
	}
	int want = sim->s->contactMode == SS_CONTACT_FORCE;
	int n = ssGeometry_QueryPairs(sim->geom, (const double(*)[3])pos, (const double(*)[3][3])dcm, &sim->clearance,
	                              withPairs && sim->pairCount > 0 ? sim->pairClear : NULL, want ? sim->contacts : NULL,
	                              want ? MAX_CONTACTS : 0);
	sim->contactSet.count = n < 0 ? 0 : n;
	sim->contactSet.contacts = sim->contacts;
	sim->contactSet.clearance = sim->clearance.distance;
	sim->work->queries++;
	if (gProfiling) sim->work->querySeconds += nowSeconds() - t0;
}

static void queryContacts(Sim *sim) { queryContactsWith(sim, 1); }

static void cross3(const double a[3], const double b[3], double c[3])
{
	c[0] = a[1] * b[2] - a[2] * b[1];
	c[1] = a[2] * b[0] - a[0] * b[2];
	c[2] = a[0] * b[1] - a[1] * b[0];
}

static void mat3Vec(const double m[3][3], const double v[3], double o[3])
{
	for (int i = 0; i < 3; ++i) o[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
}

/* Evaluates all plugins at (t, y) into the wrenches; dydt receives plugin state rates. */
static int evaluatePlugins(Sim *sim, double t, const double *y, double *dydt, double *channels)
{
	for (int b = 0; b < sim->bodyCount; ++b) { /* stores in place: a memset call cost more here */
		ssWrench *w = &sim->wrench[b];
		w->force[0] = w->force[1] = w->force[2] = 0.0;
		w->moment[0] = w->moment[1] = w->moment[2] = 0.0;
	}
	if (sim->geom && sim->s->contactMode == SS_CONTACT_FORCE) {
		queryContactsWith(sim, 0);
		sim->work->forceQueries++;
	}
	ssEvalContext ctx; /* the plugins get it const: filled once, each instance's slices set below */
	if (sim->instanceCount > 0) fillContext(sim, &sim->inst[0], &ctx, t, y, dydt, channels);
	for (int i = 0; i < sim->instanceCount; ++i) {
		Instance *in = &sim->inst[i];
		ctx.states = y + in->stateOffset;
		ctx.stateRates = dydt ? dydt + in->stateOffset : NULL;
		ctx.channels = channels ? channels + in->channelOffset : NULL;
		if (in->vt->evaluate(in->handle, &ctx) != 0) {
			snprintf(sim->failure, sizeof sim->failure, "plugin instance '%s' failed to evaluate at t = %.9g s",
			         in->use->name, t);
			return -1;
		}
	}
	return 0;
}

/* What one plugin instance returns non-finite when evaluated alone at (t, y): fills *f and
 * returns 1, or returns 0 when all it returns is finite. */
typedef struct NonFinite {
	const char *what; /* "force", "moment", "state rate" */
	int body, component, state;
	double value;
} NonFinite;

static int instanceNonFinite(Sim *sim, Instance *in, double t, const double *y, double *rates, NonFinite *f)
{
	memset(sim->wrench, 0, sizeof(ssWrench) * (size_t)sim->bodyCount);
	for (int j = 0; j < sim->size; ++j) rates[j] = 0.0;
	ssEvalContext ctx;
	fillContext(sim, in, &ctx, t, y, rates, NULL);
	if (in->vt->evaluate(in->handle, &ctx) != 0) return 0; /* a refusal is named by the normal path */
	memset(f, 0, sizeof *f);
	for (int b = 0; b < sim->bodyCount; ++b)
		for (int c = 0; c < 3; ++c) {
			int badForce = !isfinite(sim->wrench[b].force[c]), badMoment = !isfinite(sim->wrench[b].moment[c]);
			if (!badForce && !badMoment) continue;
			f->what = badForce ? "force" : "moment";
			f->body = b;
			f->component = c;
			f->value = badForce ? sim->wrench[b].force[c] : sim->wrench[b].moment[c];
			return 1;
		}
	for (int j = 0; j < in->info.stateCount; ++j)
		if (!isfinite(rates[in->stateOffset + j])) {
			f->what = "state rate";
			f->body = -1;
			f->state = j;
			f->value = rates[in->stateOffset + j];
			return 1;
		}
	return 0;
}

/* After a failed step: which plugin instance returns a non-finite value? Each instance is
 * evaluated alone at the last accepted state (t, y), then with the same state at later times
 * up to tAhead (the failing stage lay ahead of t); the onset time is then bisected. Runs only
 * on failure: no cost on the normal path. Writes the finding into sim->failure and returns
 * 1, or 0 when every plugin returns finite values. */
static int nameNonFinitePlugin(Sim *sim, double t, double tAhead, const double *y, double *rates)
{
	static const char *const comp[3] = {"x", "y", "z"};
	double times[14];
	int nt = 0;
	times[nt++] = t;
	double span = tAhead - t;
	for (int e = 12; e >= 0 && span > 0; --e) {
		double tk = t + span * pow(10.0, -e);
		if (tk > times[nt - 1]) times[nt++] = tk;
	}
	computeBodies(sim, t, y);
	for (int k = 0; k < nt; ++k)
		for (int i = 0; i < sim->instanceCount; ++i) {
			Instance *in = &sim->inst[i];
			NonFinite f;
			if (!instanceNonFinite(sim, in, times[k], y, rates, &f)) continue;
			double lo = k > 0 ? times[k - 1] : times[k], hi = times[k];
			NonFinite probe;
			for (int it = 0; it < 60 && hi - lo > 1e-12 * (1.0 + fabs(hi)); ++it) {
				double mid = 0.5 * (lo + hi);
				if (instanceNonFinite(sim, in, mid, y, rates, &probe)) {
					hi = mid;
					f = probe;
				} else {
					lo = mid;
				}
			}
			if (f.body >= 0)
				snprintf(sim->failure, sizeof sim->failure,
				         "plugin instance '%s' (plugin %s) returned a non-finite %s on body '%s' (%s component = %g, "
				         "body frame) at t = %.9g s; the run reached t = %.9g s",
				         in->use->name, in->use->plugin->desc->name, f.what, sim->s->bodies[f.body].name,
				         comp[f.component], f.value, hi, t);
			else
				snprintf(sim->failure, sizeof sim->failure,
				         "plugin instance '%s' (plugin %s) returned a non-finite rate of its state %d (= %g) at "
				         "t = %.9g s; the run reached t = %.9g s",
				         in->use->name, in->use->plugin->desc->name, f.state, f.value, hi, t);
			return 1;
		}
	return 0;
}

/* The 6-DOF equations from the accumulated wrenches: writes each body's 13 state rates and,
 * when there are constraints, the unconstrained accelerations in E. */
static int bodyDynamics(Sim *sim, double t, const double *y, double *dydt, double (*accLin)[3], double (*accAng)[3])
{
	for (int b = 0; b < sim->bodyCount; ++b) {
		const ssBodyState *bs = &sim->bodies[b];
		const double *yb = y + BODY_STATES * b;
		double *d = dydt + BODY_STATES * b;
		const double *v = bs->velocity, *w = bs->rate;
		/* position: r' = C v, which computeKinematics computed as velocityE (the same sums) */
		memcpy(d, bs->velocityE, 3 * sizeof(double));
		ssQuat_Rate(yb + 3, w, d + 3);
		/* translation (eq 2): m (v' + w x v) = F */
		double wxv[3];
		cross3(w, v, wxv);
		const double invMass = 1.0 / bs->mass;
		for (int k = 0; k < 3; ++k) d[7 + k] = sim->wrench[b].force[k] * invMass - wxv[k];
		if (!sim->inertiaInvValid[b]) {
			if (ssMat3_InverseSym(bs->inertia, sim->inertiaInv[b]) != 0) {
				snprintf(sim->failure, sizeof sim->failure, "inertia tensor of body '%s' is singular at t = %.9g s",
				         sim->s->bodies[b].name, t);
				return -1;
			}
			const double(*I)[3] = bs->inertia;
			sim->inertiaDiagonal[b] = I[0][1] == 0 && I[0][2] == 0 && I[1][0] == 0 && I[1][2] == 0 &&
			                          I[2][0] == 0 && I[2][1] == 0;
			sim->inertiaInvValid[b] = 1; /* until computeMassProperties changes the inertia */
		}
		const int diagonal = sim->inertiaDiagonal[b];
		const double(*Iinv)[3] = sim->inertiaInv[b];
		/* rotation (eqs 3-5): I w' = M - I' w - w x (I w) */
		double Iw[3], wxIw[3], h[3];
		if (diagonal)
			for (int k = 0; k < 3; ++k) Iw[k] = bs->inertia[k][k] * w[k];
		else
			mat3Vec(bs->inertia, w, Iw);
		cross3(w, Iw, wxIw);
		for (int k = 0; k < 3; ++k) h[k] = sim->wrench[b].moment[k] - wxIw[k];
		if (sim->massCount > 0) { /* I' w: only when a plugin changes the mass properties */
			double Idw[3];
			mat3Vec(sim->inertiaRate[b], w, Idw);
			for (int k = 0; k < 3; ++k) h[k] -= Idw[k];
		}
		/* the inverse's diagonal, not 1 / I[k][k]: the general path's numbers */
		if (diagonal)
			for (int k = 0; k < 3; ++k) d[10 + k] = Iinv[k][k] * h[k];
		else
			mat3Vec(Iinv, h, d + 10);
		if (sim->maxRows > 0) {
			double aB[3];
			for (int k = 0; k < 3; ++k) aB[k] = d[7 + k] + wxv[k];
			mat3Vec(bs->dcm, aB, accLin[b]);
			mat3Vec(bs->dcm, d + 10, accAng[b]);
		}
	}
	return 0;
}

static int evaluateDerivative(Sim *sim, double t, const double *y, double *dydt)
{
	/* No finiteness check here: the integrators refuse non-finite stages and the loop checks
	 * every accepted state, naming the time. */
	computeBodies(sim, t, y);
	double tf = t >= sim->segmentEnd ? nextafter(sim->segmentEnd, -HUGE_VAL) : t;
	if (evaluatePlugins(sim, tf, y, dydt, NULL) != 0) return -1;

	double accLin[SS_MAX_BODIES][3], accAng[SS_MAX_BODIES][3];
	if (bodyDynamics(sim, t, y, dydt, accLin, accAng) != 0) return -1;
	if (sim->maxRows == 0) return 0;
	int nrows = 0;
	for (int i = 0; i < sim->instanceCount; ++i) {
		Instance *in = &sim->inst[i];
		in->rowsNow = 0;
		if (!in->vt->constraints || in->info.constraintRows <= 0) continue;
		ssEvalContext ctx;
		fillContext(sim, in, &ctx, t, y, dydt, NULL);
		int n = in->vt->constraints(in->handle, &ctx, sim->rows + nrows);
		if (n < 0 || n > in->info.constraintRows) {
			snprintf(sim->failure, sizeof sim->failure,
			         "plugin instance '%s' returned %d constraint rows (at most %d) at t = %.9g s", in->use->name, n,
			         in->info.constraintRows, t);
			return -1;
		}
		in->rowStart = nrows;
		in->rowsNow = n;
		nrows += n;
	}
	if (nrows == 0) return 0;
	if (ssConstraints_Solve(sim->bodyCount, sim->bodies, sim->rows, nrows, accLin, accAng, sim->lambda) != 0) {
		snprintf(sim->failure, sizeof sim->failure, "constraint system is singular at t = %.9g s", t);
		return -1;
	}
	/* Forces that depend on the multipliers (friction on a pin's lateral load): the plugins
	 * add them, then the constraints are solved once more with those forces included. The
	 * rows depend on the state only, so they are reused. */
	int added = 0;
	for (int i = 0; i < sim->instanceCount; ++i) {
		Instance *in = &sim->inst[i];
		if (in->rowsNow <= 0 || !HAS_MODEL_FIELD(in->vt, constraintForces) || !in->vt->constraintForces) continue;
		ssEvalContext ctx;
		fillContext(sim, in, &ctx, t, y, dydt, NULL);
		int rc = in->vt->constraintForces(in->handle, &ctx, sim->lambda + in->rowStart, in->rowsNow);
		if (rc < 0) {
			snprintf(sim->failure, sizeof sim->failure, "plugin instance '%s' failed in constraintForces at t = %.9g s",
			         in->use->name, t);
			return -1;
		}
		added |= rc > 0;
	}
	if (added) {
		if (bodyDynamics(sim, t, y, dydt, accLin, accAng) != 0) return -1;
		if (ssConstraints_Solve(sim->bodyCount, sim->bodies, sim->rows, nrows, accLin, accAng, sim->lambda) != 0) {
			snprintf(sim->failure, sizeof sim->failure, "constraint system is singular at t = %.9g s", t);
			return -1;
		}
	}
	for (int b = 0; b < sim->bodyCount; ++b) {
		const ssBodyState *bs = &sim->bodies[b];
		double *d = dydt + BODY_STATES * b;
		double aB[3], wxv[3];
		ssBody_ToBody(bs, accLin[b], aB);
		cross3(bs->rate, bs->velocity, wxv);
		for (int k = 0; k < 3; ++k) d[7 + k] = aB[k] - wxv[k];
		ssBody_ToBody(bs, accAng[b], d + 10);
	}
	return 0;
}

/* The state derivative for the integrator: the evaluation above, remembered when it
 * succeeds (see lastEvalY). */
static int derivative(void *context, double t, const double *y, double *dydt)
{
	Sim *sim = context;
	sim->lastEvalValid = 0;
	sim->lastEvalUncopied = 0;
	int rc = evaluateDerivative(sim, t, y, dydt);
	if (rc == 0 && gOutcomeTracking && sim->lastEvalY && sim->lastEvalRates) { /* for trackAccelerations only */
		if (sim->copyEveryEval || t == sim->prevEvalT) {
			memcpy(sim->lastEvalY, y, sizeof(double) * (size_t)sim->size);
			memcpy(sim->lastEvalRates, dydt, sizeof(double) * (size_t)sim->size);
			sim->lastEvalT = t;
			sim->lastEvalSegmentEnd = sim->segmentEnd;
			sim->lastEvalValid = 1;
		} else {
			sim->lastEvalUncopied = 1;
		}
	}
	sim->prevEvalT = t;
	return rc;
}

/* ---------------- events ---------------- */

static void computeEvents(Sim *sim, double t, const double *y, double *g)
{
	computeBodies(sim, t, y);
	for (int i = 0; i < sim->instanceCount; ++i) {
		Instance *in = &sim->inst[i];
		if (in->info.eventCount <= 0) continue;
		ssEvalContext ctx;
		fillContext(sim, in, &ctx, t, y, NULL, NULL);
		in->vt->events(in->handle, &ctx, g + in->eventOffset);
	}
	if (sim->geom && !sim->suppressClearance) {
		queryContacts(sim);
		if (sim->clearanceEvent >= 0) g[sim->clearanceEvent] = sim->clearance.distance;
	}
}

/* ---------------- certified clearance skipping ---------------- */

static double norm3(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/* The parts' speed bounds from the scenario and its built shapes (body frame); 0, or -1 when
 * a part has no bound (a kind this code does not know, no memory) and skipping is off for the
 * run. */
static int setupPartBounds(Sim *sim, const ssShapes *shapes)
{
	const ssScenario *s = sim->s;
	int total = 0;
	for (int b = 0; b < s->bodyCount; ++b) total += s->bodies[b].partCount;
	sim->partBounds = calloc((size_t)(total > 0 ? total : 1), sizeof *sim->partBounds);
	if (!sim->partBounds) return -1;
	int k = 0;
	for (int b = 0; b < s->bodyCount; ++b) {
		sim->partStart[b] = k;
		for (int i = 0; i < s->bodies[b].partCount; ++i, ++k) {
			const ssGeomPart *gp = &s->bodies[b].parts[i];
			PartBound *pb = &sim->partBounds[k];
			const double *d = gp->dims;
			pb->symmetry = PART_REVOLUTION;
			switch (gp->kind) {
			case SS_SHAPE_SPHERE:
				pb->symmetry = PART_SPHERE;
				pb->radius = d[0];
				break;
			case SS_SHAPE_BOX:
				pb->symmetry = PART_ANY;
				pb->radius = 0.5 * sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
				break;
			case SS_SHAPE_CAPSULE:
				pb->radius = d[0] + 0.5 * d[1];
				break;
			case SS_SHAPE_CYLINDER:
				pb->radius = hypot(d[0], 0.5 * d[1]);
				break;
			case SS_SHAPE_FRUSTUM:
				pb->radius = hypot(fmax(d[0], d[1]), 0.5 * d[2]);
				break;
			case SS_SHAPE_TUBE:
				pb->radius = hypot(d[1], 0.5 * d[2]);
				break;
			case SS_SHAPE_HULL:
				pb->symmetry = PART_ANY;
				pb->radius = 0;
				for (int j = 0; j < gp->pointCount; ++j) pb->radius = fmax(pb->radius, norm3(gp->points + 3 * j));
				break;
			case SS_SHAPE_MESH: /* the ball about its vertices' centroid (set below) */
				pb->symmetry = PART_ANY;
				break;
			default: /* a kind this code does not know */
				return -1;
			}
			/* the part's axis (its x) in B */
			double q[4], m[3][3];
			ssQuat_FromEuler(gp->euler, q);
			ssQuat_ToDcm(q, m);
			for (int j = 0; j < 3; ++j) pb->axis[j] = m[j][0];
			memcpy(pb->position, gp->position, sizeof pb->position);
			if (gp->kind == SS_SHAPE_MESH) {
				/* every vertex within the radius of the centre, so the triangles too; the
				 * margin covers the square root's rounding */
				if (ssShapes_PartBall(shapes, b, i, pb->position, &pb->radius) != 0) return -1;
				pb->radius *= 1 + 1e-12;
			}
		}
	}
	sim->partStart[s->bodyCount] = k;
	return 0;
}

/* A body's pose in the state vector: CG position (3) and attitude quaternion (4). */
#define POSE_SIZE 7
/* The rate bound's points in a step, evenly spaced from its start to its end (stepRateBound):
 * also the nodes of a deferred step's poses (DeferredStep) */
#define RATE_NODES 5
/* Round-off allowed for in the step's rate bound (stepRateBound): a relative part, and an
 * absolute one of this many DBL_EPSILON times the lengths involved (the bodies' largest
 * position coordinate plus the largest |c| + radius) over the step length. The node values
 * enter the Bernstein coefficients through weights whose magnitudes sum to at most 16, and
 * the derivative takes differences of those times 4: about 130 epsilon |x| / h, so 1000 is
 * a margin of 7. */
#define RATE_ROUNDOFF_RELATIVE 1e-9
#define RATE_ROUNDOFF_EPSILONS 1e3
/* The dense output must be the polynomial of degree <= 4 through the nodes: checked at theta =
 * 1/8, as deferStep checks its stored poses (absolute + relative) */
#define RATE_DEGREE_CHECK_TOL 1e-12

static ssRateBoundObserver gRateObserver = NULL;
static void *gRateObserverContext = NULL;
void ssSim_SetRateBoundObserver(ssRateBoundObserver observer, void *context)
{
	gRateObserver = observer;
	gRateObserverContext = context;
}

/* max_k |w_k x a| over the control vectors w[0..count) (a NULL: max_k |w_k|) */
static double controlCrossMax(const double (*w)[3], int count, const double *a)
{
	double best = 0;
	for (int k = 0; k < count; ++k) {
		double c[3];
		if (a) cross3(w[k], a, c);
		else memcpy(c, w[k], sizeof c);
		const double c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
		best = c2 > best ? c2 : best; /* (fmax is a call here; the values are finite) */
	}
	return sqrt(best);
}

/* The Bernstein control vectors (degree 7) of vec(q* (x) q') = w v' - w' v - v x v', q = (w,
 * v), from q's degree-4 coefficients and q''s degree-3 ones: the Bernstein product c_k =
 * sum_{i+j=k} C(4,i) C(3,j) a_i b_j / C(7,k), written out (it runs at every step). The
 * quaternion rate is q' = q (x) (0, w) / 2 (body rate w in B, rigidbody.h), so for a unit q
 * this is w / 2 in B; tests/mc/test_skip_ratebound.c fails with the E-frame rate instead.
 * Component c's term is a_w d_x - a_x d_w - a_y d_z + a_z d_y with (x, y, z) = (c, c + 1,
 * c + 2) mod 3 of v, summed over i + j = k in increasing i: the three components as vector
 * lanes (the y and z operands as rotated copies), each lane the same operations in the same
 * order as one component alone, so the same values bit for bit. */
static void rotationControls(const double q[4][5], const double dq[4][4], double rot[8][3])
{
	static const double c4[5] = {1, 4, 6, 4, 1}, c3[4] = {1, 3, 3, 1};
	static const double inv7[8] = {1, 1.0 / 7, 1.0 / 21, 1.0 / 35, 1.0 / 35, 1.0 / 21, 1.0 / 7, 1};
	/* [i][0]: lanes (x, y) of the component pair (0, 1); [i][1]: component 2 and a zero */
	DoublePair aw[5], ax[5][2], ay[5][2], az[5][2], dw[4], dx[4][2], dy[4][2], dz[4][2];
	for (int i = 0; i < 5; ++i) {
		const double w = c4[i] * q[0][i], v1 = c4[i] * q[1][i], v2 = c4[i] * q[2][i], v3 = c4[i] * q[3][i];
		aw[i] = (DoublePair){w, w};
		ax[i][0] = (DoublePair){v1, v2}, ax[i][1] = (DoublePair){v3, 0};
		ay[i][0] = (DoublePair){v2, v3}, ay[i][1] = (DoublePair){v1, 0};
		az[i][0] = (DoublePair){v3, v1}, az[i][1] = (DoublePair){v2, 0};
	}
	for (int j = 0; j < 4; ++j) {
		const double w = c3[j] * dq[0][j], v1 = c3[j] * dq[1][j], v2 = c3[j] * dq[2][j], v3 = c3[j] * dq[3][j];
		dw[j] = (DoublePair){w, w};
		dx[j][0] = (DoublePair){v1, v2}, dx[j][1] = (DoublePair){v3, 0};
		dy[j][0] = (DoublePair){v2, v3}, dy[j][1] = (DoublePair){v1, 0};
		dz[j][0] = (DoublePair){v3, v1}, dz[j][1] = (DoublePair){v2, 0};
	}
	DoublePair sum[8][2] = {{{0, 0}, {0, 0}}};
	for (int i = 0; i < 5; ++i)
		for (int j = 0; j < 4; ++j)
			for (int l = 0; l < 2; ++l)
				sum[i + j][l] += aw[i] * dx[j][l] - ax[i][l] * dw[j] - ay[i][l] * dz[j][l] + az[i][l] * dy[j][l];
	for (int k = 0; k < 8; ++k) {
		rot[k][0] = sum[k][0][0] * inv7[k];
		rot[k][1] = sum[k][0][1] * inv7[k];
		rot[k][2] = sum[k][1][0] * inv7[k];
	}
}

/* The clearance rate bound over the last step [tOld, t], m/s: at least the rate at which the
 * clearance can fall at every time of the step, along the trajectory the queries see (the
 * dense output's poses). Each body's pose (CG position p, quaternion q) is, per component, a
 * polynomial of degree <= 4 in theta = (tq - tOld) / h, fixed by its values at the RATE_NODES
 * nodes (the first is the step's start state yStart, which the dense output gives there;
 * checked at theta = 1/8: the step gets HUGE_VAL, no skipping, when it is not). Along it a
 * part point c + u (B, |u| <= radius) moves at p' + C(q)(w x (c + u)), w = 2 vec(q* (x) q') /
 * |q|^2 / h the body rate of the normalised quaternion the queries use. In Bernstein form
 * (polybound.h) these are bounded over the whole step: |p_j' - p_i'| by its control vectors
 * (degree 3), |w x c| and |w x a| by those of vec(q* (x) q') (degree 7) over a lower bound of
 * |q|^2. A pair of parts' distance falls no faster than the relative speed of their centres
 * plus both surface speeds about their centres (a solid of revolution about its axis a moves
 * as under w - (w.a) a: |w x a| radius; a sphere not at all; any other part |w| radius), and
 * the clearance is the least of the part pairs' distances. The centres' relative speed is
 * bounded two ways and the less kept: |p_j' - p_i'| + |w_i x c_i| + |w_j x c_j|, or as one
 * degree-7 vector polynomial with both bodies' attitudes frozen at mid-step plus what turning
 * from there can add (PartBound.centreTurn). poses (NULL: not wanted) gets the bodies' node
 * poses, RATE_NODES x bodyCount x POSE_SIZE, and checkPoses the dense output's poses at theta
 * = 1/8, bodyCount x POSE_SIZE (deferStep's check reads them instead of interpolating there
 * again). Leaves yTmp and the bodies' kinematics at the step's end. */
static double stepRateBound(Sim *sim, const ssIntegratorVTable *iv, void *integ, double tOld, double t,
                            const double *yStart, double *yTmp, double *poses, double *checkPoses)
{
	const int n = sim->bodyCount * POSE_SIZE;
	const double h = t - tOld;
	/* one pad past the last body for the two-lane loop below (never used) */
	double node[RATE_NODES][SS_MAX_BODIES * POSE_SIZE + 1], check[SS_MAX_BODIES * POSE_SIZE + 1];
	for (int k = 0; k < RATE_NODES; ++k) node[k][n] = 0;
	check[n] = 0;
	for (int k = 0; k < RATE_NODES; ++k) {
		const double *y = yTmp;
		if (k == 0) {
			y = yStart; /* what the dense output gives there (dopri5's and rk4's bit for bit) */
		} else if (k == RATE_NODES - 1) {
			iv->interpolate(integ, tOld + 0.125 * h, yTmp);
			for (int b = 0; b < sim->bodyCount; ++b)
				for (int i = 0; i < POSE_SIZE; ++i) check[b * POSE_SIZE + i] = yTmp[BODY_STATES * b + i];
			if (checkPoses) memcpy(checkPoses, check, sizeof(double) * (size_t)n);
			denseKinematics(sim, iv, integ, t, yTmp); /* the step's end, cached for its other uses */
		} else {
			iv->interpolate(integ, tOld + 0.25 * (double)k * h, yTmp);
		}
		for (int b = 0; b < sim->bodyCount; ++b)
			for (int i = 0; i < POSE_SIZE; ++i) node[k][b * POSE_SIZE + i] = y[BODY_STATES * b + i];
		if (poses) memcpy(poses + (size_t)k * (size_t)n, node[k], sizeof(double) * (size_t)n);
	}
	if (!(h > 0)) return 0; /* no time passes */
	double position[SS_MAX_BODIES][3][RATE_NODES]; /* Bernstein, degree 4 */
	double reach = 0, extent = 0;
	for (int b = 0; b < sim->bodyCount; ++b) {
		if (sim->partStart[b] == sim->partStart[b + 1]) continue;
		double pose[POSE_SIZE][RATE_NODES];
		/* two components at a time as vector lanes (the last one beside the next body's first
		 * or node's zero pad, left unused): each lane the scalar formulas' operations */
		for (int i = 0; i < POSE_SIZE; i += 2) {
			DoublePair v[RATE_NODES], bern[RATE_NODES], dense;
			for (int k = 0; k < RATE_NODES; ++k) memcpy(&v[k], &node[k][b * POSE_SIZE + i], sizeof v[k]);
			memcpy(&dense, &check[b * POSE_SIZE + i], sizeof dense);
			ssPoly_BernsteinFromNodesPair(v, bern);
			/* the polynomial at theta = 1/8: its Lagrange weights there, exact in binary */
			const DoublePair at8 = (70 * v[0] + 280 * v[1] - 140 * v[2] + 56 * v[3] - 10 * v[4]) / 256;
			for (int l = 0; l < 2 && i + l < POSE_SIZE; ++l) {
				if (!(fabs(at8[l] - dense[l]) <= RATE_DEGREE_CHECK_TOL * (1 + fabs(dense[l]))))
					return HUGE_VAL; /* not of degree <= 4: no bound from the nodes */
				for (int k = 0; k < RATE_NODES; ++k) pose[i + l][k] = bern[k][l];
				if (i + l < 3) {
					memcpy(position[b][i + l], pose[i + l], sizeof position[b][i + l]);
					for (int k = 0; k < RATE_NODES; ++k) reach = fabs(v[k][l]) > reach ? fabs(v[k][l]) : reach;
				}
			}
		}
		double q[4][RATE_NODES], dq[4][RATE_NODES - 1], rot[8][3];
		for (int i = 0; i < 4; ++i) {
			memcpy(q[i], pose[3 + i], sizeof q[i]);
			ssPoly_BernsteinDerivative(q[i], 4, dq[i]);
		}
		/* |q(theta)| >= q(theta).u for a unit u, here along q's middle control point: a
		 * degree-4 polynomial, at least its least coefficient (q turns by about w h / 2 in the
		 * step, so this loses a fraction of order (w h)^2 of |q|) */
		double u[4], un = 0, along[RATE_NODES], leastNorm, largestNorm;
		for (int i = 0; i < 4; ++i) un += q[i][2] * q[i][2];
		un = 1.0 / sqrt(un);
		for (int i = 0; i < 4; ++i) u[i] = q[i][2] * un;
		for (int k = 0; k < RATE_NODES; ++k) along[k] = q[0][k] * u[0] + q[1][k] * u[1] + q[2][k] * u[2] + q[3][k] * u[3];
		ssPoly_BernsteinRange(along, 4, &leastNorm, &largestNorm);
		if (!(leastNorm > 0)) return HUGE_VAL;
		const double leastNorm2 = leastNorm * leastNorm;
		rotationControls((const double(*)[5])q, (const double(*)[4])dq, rot);
		const double scale = 2.0 / (h * leastNorm2); /* |w| <= scale |vec(q* (x) q')| */
		/* For the centres' motion in E, C(q)(w x c) = C_mid (w x c) + (C(q) - C_mid)(w x c),
		 * C_mid the attitude at theta = 1/2: |C(q) - C_mid| <= the angle turned from there,
		 * <= max |w| h / 2; and w x c = 2 (vec(q* (x) q') x c) / (|q|^2 h) is its numerator's
		 * polynomial times scale up to the factor leastNorm2 / |q|^2 in [leastNorm2 / most, 1],
		 * most >= |q|^2 the largest squared norm of q's control points. */
		double most = 0, middle[3][3], midQuat[4];
		for (int k = 0; k < RATE_NODES; ++k) {
			const double q2 = q[0][k] * q[0][k] + q[1][k] * q[1][k] + q[2][k] * q[2][k] + q[3][k] * q[3][k];
			most = q2 > most ? q2 : most;
		}
		const double *qm = node[RATE_NODES / 2] + b * POSE_SIZE + 3;
		const double qmInv = 1.0 / sqrt(qm[0] * qm[0] + qm[1] * qm[1] + qm[2] * qm[2] + qm[3] * qm[3]);
		for (int i = 0; i < 4; ++i) midQuat[i] = qm[i] * qmInv;
		ssQuat_ToDcmUnit(midQuat, middle);
		const double rateMax = scale * controlCrossMax((const double(*)[3])rot, 8, NULL); /* >= |w| */
		const double turn = 0.5 * h * rateMax + (1 - leastNorm2 / most);
		for (int k = sim->partStart[b]; k < sim->partStart[b + 1]; ++k) {
			PartBound *pb = &sim->partBounds[k];
			double largest = 0, largestAxis = 0;
			const int revolution = pb->symmetry == PART_REVOLUTION;
			for (int m = 0; m < 8; ++m) {
				double wxc[3];
				cross3(rot[m], pb->position, wxc);
				for (int i = 0; i < 3; ++i) wxc[i] *= scale;
				const double w2 = wxc[0] * wxc[0] + wxc[1] * wxc[1] + wxc[2] * wxc[2];
				largest = w2 > largest ? w2 : largest;
				mat3Vec(middle, wxc, pb->centreControls[m]);
				if (revolution) {
					double wxa[3];
					cross3(rot[m], pb->axis, wxa);
					const double a2 = wxa[0] * wxa[0] + wxa[1] * wxa[1] + wxa[2] * wxa[2];
					largestAxis = a2 > largestAxis ? a2 : largestAxis;
				}
			}
			pb->centreSpeed = sqrt(largest);
			pb->centreTurn = turn * pb->centreSpeed;
			if (pb->symmetry == PART_SPHERE) pb->spin = 0;
			else if (revolution) pb->spin = scale * sqrt(largestAxis) * pb->radius;
			else pb->spin = rateMax * pb->radius;
			const double size = norm3(pb->position) + pb->radius;
			extent = size > extent ? size : extent;
		}
	}
	double best = 0;
	for (int a = 0; a < sim->bodyCount; ++a) {
		if (sim->partStart[a] == sim->partStart[a + 1]) continue;
		for (int b = a + 1; b < sim->bodyCount; ++b) {
			if (sim->partStart[b] == sim->partStart[b + 1]) continue;
			double relative[3][RATE_NODES], velocity[RATE_NODES - 1][3];
			for (int i = 0; i < 3; ++i) {
				double d[RATE_NODES - 1];
				for (int k = 0; k < RATE_NODES; ++k) relative[i][k] = position[b][i][k] - position[a][i][k];
				ssPoly_BernsteinDerivative(relative[i], 4, d);
				for (int k = 0; k < RATE_NODES - 1; ++k) velocity[k][i] = d[k];
			}
			const double speed = controlCrossMax((const double(*)[3])velocity, RATE_NODES - 1, NULL) / h;
			/* each part pair's centres: their speeds added (own), or their velocities added as
			 * vectors (the CG velocity raised to degree 7, plus the centre controls, plus both
			 * centreTurn); both are bounds, the least is kept */
			static const double kRaise[8][4] = {{1, 0, 0, 0},
			                                    {4.0 / 7, 3.0 / 7, 0, 0},
			                                    {2.0 / 7, 4.0 / 7, 1.0 / 7, 0},
			                                    {4.0 / 35, 18.0 / 35, 12.0 / 35, 1.0 / 35},
			                                    {1.0 / 35, 12.0 / 35, 18.0 / 35, 4.0 / 35},
			                                    {0, 1.0 / 7, 4.0 / 7, 2.0 / 7},
			                                    {0, 0, 3.0 / 7, 4.0 / 7},
			                                    {0, 0, 0, 1}};
			double raised[8][3];
			for (int m = 0; m < 8; ++m)
				for (int i = 0; i < 3; ++i) {
					double v = 0;
					for (int k = 0; k < RATE_NODES - 1; ++k) v += kRaise[m][k] * velocity[k][i];
					raised[m][i] = v / h;
				}
			for (int i = sim->partStart[a]; i < sim->partStart[a + 1]; ++i)
				for (int j = sim->partStart[b]; j < sim->partStart[b + 1]; ++j) {
					const PartBound *pi = &sim->partBounds[i], *pj = &sim->partBounds[j];
					double relativeCentres[8][3];
					for (int m = 0; m < 8; ++m)
						for (int k = 0; k < 3; ++k)
							relativeCentres[m][k] = raised[m][k] + pj->centreControls[m][k] - pi->centreControls[m][k];
					const double together = controlCrossMax((const double(*)[3])relativeCentres, 8, NULL) +
					                        pi->centreTurn + pj->centreTurn;
					const double apart = speed + pi->centreSpeed + pj->centreSpeed;
					const double pair = (together < apart ? together : apart) + pi->spin + pj->spin;
					best = pair > best ? pair : best;
				}
		}
	}
	double bound = best * (1 + RATE_ROUNDOFF_RELATIVE) + RATE_ROUNDOFF_EPSILONS * DBL_EPSILON * (reach + extent) / h;
	if (gRateObserver) gRateObserver(gRateObserverContext, tOld, t, bound, iv, integ);
	return bound;
}

/* Clearance at time tq inside the last step (dense output); leaves sim->clearance set. */
static double clearanceAt(Sim *sim, const ssIntegratorVTable *iv, void *integ, double tq, double *yTmp)
{
	denseBodies(sim, iv, integ, tq, yTmp);
	queryContacts(sim);
	return sim->clearance.distance;
}

static int sgn(double x) { return x > 0 ? 1 : (x < 0 ? -1 : 0); }

/* Locates the zero of event i in [a, b] on the dense output (Illinois method). Returns the
 * time of the crossing; *gAfter gets the event value just past it. */
static double locateEvent(Sim *sim, const ssIntegratorVTable *iv, void *integ, int i, double a, double ga,
                          double b, double gb, double *yTmp, double *gAfter)
{
	int side = 0;
	for (int it = 0; it < 200 && (b - a) > EVENT_TIME_TOL; ++it) {
		double c = (a * gb - b * ga) / (gb - ga);
		if (!(c > a && c < b)) c = 0.5 * (a + b);
		iv->interpolate(integ, c, yTmp);
		computeEvents(sim, c, yTmp, sim->gScratch);
		double gc = sim->gScratch[i];
		if (sgn(gc) == sgn(ga) && gc != 0) {
			a = c;
			ga = gc;
			if (side == -1) gb *= 0.5;
			side = -1;
		} else {
			b = c;
			gb = gc;
			if (side == 1) ga *= 0.5;
			side = 1;
			if (gc == 0) break;
		}
	}
	*gAfter = gb;
	return b;
}

/* ---------------- recording ---------------- */

typedef struct History {
	int columns;
	char **names;
	double *row;
} History;

/* The history's column names, from the column table (sim/columns.h) in its order; the
 * recorder's rows (recordSample) follow it. */
static void buildColumns(Sim *sim, History *h)
{
	const ssScenario *s = sim->s;
	int cap = SS_HC_COUNT * (1 + sim->bodyCount + s->relPairCount + sim->pairCount) + sim->channelCount;
	h->names = calloc((size_t)cap, sizeof *h->names);
	h->row = calloc((size_t)cap, sizeof *h->row);
	if (!h->names || !h->row) return; /* h->columns 0: the run fails at its first sample */
	int c = 0;
	char buf[256], pair[160];
	h->names[c++] = strdup(ssHist_Name(SS_HC_TIME));
	for (int b = 0; b < sim->bodyCount; ++b)
		for (int id = SS_HC_X; id <= SS_HC_ANGULAR_ACCELERATION; ++id)
			h->names[c++] = strdup(ssHist_Format((ssHistId)id, s->bodies[b].name, buf, sizeof buf));
	if (sim->bodyCount >= 2) {
		/* the first relative pair: rel.dx[m], ...; the further ones rel.<a>-<b>.dx[m], ... */
		for (int p = 0; p < (s->relPairCount > 1 ? s->relPairCount : 1); ++p) {
			if (p > 0) ssScenario_PairName(s, s->relPairs[p][0], s->relPairs[p][1], pair, sizeof pair);
			for (int id = SS_HC_REL_DX; id <= SS_HC_REL_ROTATION_ANGLE; ++id)
				h->names[c++] = strdup(ssHist_Format((ssHistId)id, p > 0 ? pair : NULL, buf, sizeof buf));
		}
	}
	if (sim->geom) h->names[c++] = strdup(ssHist_Name(SS_HC_CLEARANCE));
	for (int k = 0; k < sim->pairCount; ++k) {
		ssScenario_PairName(s, s->clearancePairs[k][0], s->clearancePairs[k][1], pair, sizeof pair);
		h->names[c++] = strdup(ssHist_Format(SS_HC_CLEARANCE, pair, buf, sizeof buf));
	}
	for (int i = 0; i < sim->instanceCount; ++i) {
		Instance *in = &sim->inst[i];
		for (int k = 0; k < in->info.channelCount; ++k) {
			const char *unit = in->info.channelUnits ? in->info.channelUnits[k] : "1";
			snprintf(buf, sizeof buf, "%s.%s[%s]", in->use->name, in->info.channelNames[k], unit ? unit : "1");
			h->names[c++] = strdup(buf);
		}
	}
	h->columns = c;
}

static void freeColumns(History *h)
{
	if (h->names)
		for (int i = 0; i < h->columns; ++i) free(h->names[i]);
	free(h->names);
	free(h->row);
}

typedef struct Relative {
	double d[3], distance, axial, dv[3], speed, axialVelocity;
	double gap;           /* m: separation plane of B minus that of A, along A's x axis */
	double axisAngle;     /* rad: between the two x axes, [0, pi] */
	double rotationAngle; /* rad: of the rotation from A's axes to B's, [0, pi] */
} Relative;

/* The interface gap of a side-by-side pair p: the CG offset d (E) along the initial lateral
 * direction carried by A, minus its initial length (so it starts at 0). */
static double lateralGap(const Sim *sim, int p, const ssBodyState *A, const double d[3])
{
	double gap = -sim->gapOffset[p];
	for (int k = 0; k < 3; ++k) {
		double nE = A->dcm[k][0] * sim->gapNormalA[p][0] + A->dcm[k][1] * sim->gapNormalA[p][1] +
		            A->dcm[k][2] * sim->gapNormalA[p][2];
		gap += nE * d[k];
	}
	return gap;
}

/* The motion of relative pair p (ssScenario.relPairs[p]; 0 is relA, relB). */
static void relativeMotionOf(const Sim *sim, int p, Relative *r)
{
	const ssBodyState *A = &sim->bodies[sim->s->relPairs[p][0]], *B = &sim->bodies[sim->s->relPairs[p][1]];
	double axis[3] = {A->dcm[0][0], A->dcm[1][0], A->dcm[2][0]};
	double wE[3], wxa[3];
	ssBody_ToInertial(A, A->rate, wE);
	cross3(wE, axis, wxa);
	r->distance = r->speed = r->axial = r->axialVelocity = 0;
	for (int k = 0; k < 3; ++k) {
		r->d[k] = B->position[k] - A->position[k];
		r->dv[k] = B->velocityE[k] - A->velocityE[k];
		r->distance += r->d[k] * r->d[k];
		r->speed += r->dv[k] * r->dv[k];
		r->axial += axis[k] * r->d[k];
		r->axialVelocity += axis[k] * r->dv[k] + wxa[k] * r->d[k];
	}
	r->distance = sqrt(r->distance);
	r->speed = sqrt(r->speed);
	/* interface gap: the points of the two separation planes on the bodies' axes,
	 * p = r + station * x, their difference along A's axis */
	double axisB[3] = {B->dcm[0][0], B->dcm[1][0], B->dcm[2][0]}, c[3], dot = 0;
	cross3(axis, axisB, c);
	for (int k = 0; k < 3; ++k) dot += axis[k] * axisB[k];
	r->gap = sim->gapLateral[p] ? lateralGap(sim, p, A, r->d) : r->axial + sim->planeB[p] * dot - sim->planeA[p];
	r->axisAngle = atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), dot);
	/* q_rel = conj(q_A) q_B; its angle 2 atan2(|vector part|, |scalar part|) */
	const double *a = A->quat, *b = B->quat;
	double w = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
	double v[3] = {a[0] * b[1] - a[1] * b[0] - (a[2] * b[3] - a[3] * b[2]),
	               a[0] * b[2] - a[2] * b[0] - (a[3] * b[1] - a[1] * b[3]),
	               a[0] * b[3] - a[3] * b[0] - (a[1] * b[2] - a[2] * b[1])};
	r->rotationAngle = 2.0 * atan2(sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), fabs(w));
}

static void relativeMotion(const Sim *sim, Relative *r) { relativeMotionOf(sim, 0, r); }

/* The interface gap of relative pair p and, when axisAngle is not NULL, the angle between
 * the x axes: the same operations as relativeMotionOf, so the same values, without the rest
 * of the relative motion (the per-step tracking needs only these; a step's tracking ran
 * three atan2 and four square roots more with the whole of it). */
static double relativeGapOf(const Sim *sim, int p, double *axisAngle)
{
	const ssBodyState *A = &sim->bodies[sim->s->relPairs[p][0]], *B = &sim->bodies[sim->s->relPairs[p][1]];
	double axis[3] = {A->dcm[0][0], A->dcm[1][0], A->dcm[2][0]};
	double axisB[3] = {B->dcm[0][0], B->dcm[1][0], B->dcm[2][0]};
	double axial = 0, dot = 0;
	for (int k = 0; k < 3; ++k) axial += axis[k] * (B->position[k] - A->position[k]);
	for (int k = 0; k < 3; ++k) dot += axis[k] * axisB[k];
	if (axisAngle) {
		double c[3];
		cross3(axis, axisB, c);
		*axisAngle = atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), dot);
	}
	if (sim->gapLateral[p]) {
		double d[3] = {B->position[0] - A->position[0], B->position[1] - A->position[1], B->position[2] - A->position[2]};
		return lateralGap(sim, p, A, d);
	}
	return axial + sim->planeB[p] * dot - sim->planeA[p];
}

/* The CG distance |r_B - r_A| of relative pair p, as relativeMotionOf computes it. */
static double pairDistanceOf(const Sim *sim, int p)
{
	const ssBodyState *A = &sim->bodies[sim->s->relPairs[p][0]], *B = &sim->bodies[sim->s->relPairs[p][1]];
	double d2 = 0;
	for (int k = 0; k < 3; ++k) {
		double d = B->position[k] - A->position[k];
		d2 += d * d;
	}
	return sqrt(d2);
}

/* The quantities of a relative pair followed to their minima through the run. */
enum { PAIR_GAP, PAIR_DISTANCE };

/* The separation planes' stations (m along each body's x axis). A `separation_plane` given
 * on a body is used; a missing one is placed where the other body's plane is at t = 0, and
 * with none given both are at the midpoint of the two CGs at t = 0 (so the gap starts at 0
 * and, for a coaxial separation, is the change of the axial CG distance). */
static void separationPlanesOf(Sim *sim, int p, const double *y)
{
	const ssScenario *s = sim->s;
	const int ia = s->relPairs[p][0], ib = s->relPairs[p][1];
	const ssBodyDef *A = &s->bodies[ia], *B = &s->bodies[ib];
	const double *ya = y + BODY_STATES * ia, *yb = y + BODY_STATES * ib;
	double ca[3][3], cb[3][3], point[3];
	ssQuat_ToDcm(ya + 3, ca);
	ssQuat_ToDcm(yb + 3, cb);
	for (int k = 0; k < 3; ++k) {
		if (A->hasSeparationPlane)
			point[k] = ya[k] + A->separationPlane * ca[k][0];
		else if (B->hasSeparationPlane)
			point[k] = yb[k] + B->separationPlane * cb[k][0];
		else
			point[k] = 0.5 * (ya[k] + yb[k]);
	}
	sim->planeA[p] = A->separationPlane;
	sim->planeB[p] = B->separationPlane;
	if (!A->hasSeparationPlane) {
		sim->planeA[p] = 0;
		for (int k = 0; k < 3; ++k) sim->planeA[p] += (point[k] - ya[k]) * ca[k][0];
	}
	if (!B->hasSeparationPlane) {
		sim->planeB[p] = 0;
		for (int k = 0; k < 3; ++k) sim->planeB[p] += (point[k] - yb[k]) * cb[k][0];
	}
	/* side by side: the CG offset more lateral than axial and no plane given */
	double d[3], axial = 0, lateral[3], len2 = 0;
	for (int k = 0; k < 3; ++k) d[k] = yb[k] - ya[k];
	for (int k = 0; k < 3; ++k) axial += d[k] * ca[k][0];
	for (int k = 0; k < 3; ++k) {
		lateral[k] = d[k] - axial * ca[k][0];
		len2 += lateral[k] * lateral[k];
	}
	sim->gapLateral[p] = !A->hasSeparationPlane && !B->hasSeparationPlane && len2 > axial * axial;
	if (sim->gapLateral[p]) {
		double len = sqrt(len2);
		sim->gapOffset[p] = len;
		for (int j = 0; j < 3; ++j) /* into A's axes: the transpose of body-to-E */
			sim->gapNormalA[p][j] = (ca[0][j] * lateral[0] + ca[1][j] * lateral[1] + ca[2][j] * lateral[2]) / len;
	}
}

static void separationPlanes(Sim *sim, const double *y)
{
	memset(sim->planeA, 0, sizeof sim->planeA);
	memset(sim->planeB, 0, sizeof sim->planeB);
	memset(sim->gapLateral, 0, sizeof sim->gapLateral);
	if (sim->bodyCount < 2) return;
	for (int p = 0; p < sim->s->relPairCount; ++p) separationPlanesOf(sim, p, y);
}

/* Maximum tip-off rate and coning angle of body b with the rates rate[] (B, rad/s) and the
 * mass properties in sim->bodies[b]. The coning angle atan2(Iy wT, Ix |p|) is monotonic
 * in its ratio, so the maximum is kept as the (numerator, denominator) pair and compared by
 * cross-multiplication; atan2 runs only when a new maximum appears. */
static void trackExtremesRate(Sim *sim, int b, const double rate[3], double t, ssRunOutcome *out)
{
	const ssBodyState *bs = &sim->bodies[b];
	double tip = ssTipoffRate(rate);
	if (tip > out->maxTipoff[b]) {
		out->maxTipoff[b] = tip;
		out->tMaxTipoff[b] = t;
	}
	/* coning only while the body spins (eq 30 is meaningless otherwise: ~90 deg) */
	if (!ssConingApplicable(rate, sim->s->coningMinSpinRatio, sim->s->coningMinSpinRate)) return;
	double num = bs->inertia[1][1] * tip, den = bs->inertia[0][0] * fabs(rate[0]);
	if (out->coningSamples[b]++ == 0 || num * sim->coningDen[b] > sim->coningNum[b] * den) {
		sim->coningNum[b] = num;
		sim->coningDen[b] = den;
		out->maxConing[b] = atan2(num, den);
		out->tMaxConing[b] = t;
	}
}

/* The same with body b's rates in sim->bodies (its mass properties are there in both). */
static void trackExtremesOf(Sim *sim, int b, double t, ssRunOutcome *out)
{
	trackExtremesRate(sim, b, sim->bodies[b].rate, t, out);
}

static double maxBodyRate(const Sim *sim)
{
	double w = 0;
	for (int b = 0; b < sim->bodyCount; ++b) {
		const double *r = sim->bodies[b].rate;
		double wb = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
		if (wb > w) w = wb; /* fmax's result (finite rates), without its library call */
	}
	return w;
}

/* The tip-off rate (q == 0) or coning angle (q == 1) of body b in sim->bodies. */
static double extremeQuantity(const Sim *sim, int b, int q)
{
	const ssBodyState *bs = &sim->bodies[b];
	return q == 0 ? ssTipoffRate(bs->rate)
	              : ssConingAngleIfSpinning(bs->rate, bs->inertia[0][0], bs->inertia[1][1], sim->s->coningMinSpinRatio,
	                                        sim->s->coningMinSpinRate);
}

/* remainder(d, 2 pi), the change of a wrapped angle folded into [-pi, pi]: d itself when
 * |d| < pi (remainder is exact, and its quotient rounds to 0 there), which is nearly every
 * step, so the library call runs only for the rare wrap across +-pi. */
static double foldAngle(double d)
{
	const double twoPi = 2.0 * 3.14159265358979323846;
	return fabs(d) < 0.5 * twoPi ? d : remainder(d, twoPi);
}

/* The roll and yaw angles of a DCM as ssDcm_ToEuler gives them (the same operations), without
 * the pitch angle's asin: what the unwrapping follows. */
static void rollYaw(const double m[3][3], double e[2])
{
	e[0] = atan2(m[2][1], m[2][2]);
	e[1] = atan2(m[1][0], m[0][0]);
	/* atan2 gives -pi for a negative zero; the documented range is (-pi, pi] */
	for (int k = 0; k < 2; ++k)
		if (e[k] <= -3.14159265358979323846) e[k] = 3.14159265358979323846;
}

/* Roll and yaw followed without the +-pi wrap: the wrapped angles' change since the last
 * point, folded into (-pi, pi], is added. Correct while a body turns less than pi between two
 * points (stepExtremes adds points in steps that turn more than 1 rad). */
static void trackUnwrap(Sim *sim, int first)
{
	for (int b = 0; b < sim->bodyCount; ++b) {
		double raw[2];
		rollYaw(sim->bodies[b].dcm, raw);
		for (int a = 0; a < 2; ++a) {
			sim->unwrapped[b][a] =
			    first ? raw[a] : sim->unwrapped[b][a] + foldAngle(raw[a] - sim->unwrapRaw[b][a]);
			sim->unwrapRaw[b][a] = raw[a];
		}
	}
}

/* The outcome quantities at a point of the trajectory (step ends, events, start and end):
 * extremes and unwrapped angles. sim->bodies holds the state at t. They are tracked on the
 * steps, not on the output samples, so the outcome does not depend on the output step.
 * atDenseEnd: sim->bodies are the last step's dense output at its end (stepEndBodies), whose
 * tip-off, coning and largest rate stepExtremes computed already (endExtremes). */
static void trackExtremesAt(Sim *sim, double t, ssRunOutcome *out, int atDenseEnd)
{
	if (!gOutcomeTracking) return;
	if (sim->bodyCount >= 2) {
		double axisAngle, gap = relativeGapOf(sim, 0, &axisAngle);
		if (!(gap >= out->minGap)) { /* also the first time (NaN) */
			out->minGap = gap;
			out->tMinGap = t;
		}
		if (!(axisAngle <= out->maxAxisAngle)) {
			out->maxAxisAngle = axisAngle;
			out->tMaxAxisAngle = t;
		}
		sim->pairLast[0][PAIR_GAP] = gap;
		for (int p = 0; p < sim->s->relPairCount; ++p) { /* the further pairs' own, every pair's distance */
			if (p > 0) {
				double angle, g = relativeGapOf(sim, p, &angle);
				if (!(g >= out->relMinGap[p])) {
					out->relMinGap[p] = g;
					out->relTMinGap[p] = t;
				}
				if (!(angle <= out->relMaxAxisAngle[p])) {
					out->relMaxAxisAngle[p] = angle;
					out->relTMaxAxisAngle[p] = t;
				}
				sim->pairLast[p][PAIR_GAP] = g;
			}
			double d = pairDistanceOf(sim, p);
			if (!(d >= out->relMinDistance[p])) {
				out->relMinDistance[p] = d;
				out->relTMinDistance[p] = t;
			}
			sim->pairLast[p][PAIR_DISTANCE] = d;
		}
	} else {
		sim->pairLast[0][PAIR_GAP] = NAN;
	}
	const int known = atDenseEnd && sim->endExtremesSerial == sim->stepSerial;
	for (int b = 0; b < sim->bodyCount; ++b) {
		trackExtremesOf(sim, b, t, out);
		for (int q = 0; q < 2; ++q) sim->extremeLast[b][q] = known ? sim->endExtremes[b][q] : extremeQuantity(sim, b, q);
	}
	sim->spinLast = known ? sim->endSpin : maxBodyRate(sim);
	trackUnwrap(sim, 0);
}

static void trackExtremes(Sim *sim, double t, ssRunOutcome *out) { trackExtremesAt(sim, t, out, 0); }

/* Pair k's new minimum c at time t. */
static void takePairMinimum(Sim *sim, int k, const ssClearance *c, double t, ssRunOutcome *out)
{
	out->pairMinClearance[k] = c->distance;
	out->tPairMinClearance[k] = t;
	int a = sim->s->clearancePairs[k][0];
	out->pairMinPart[k][0] = c->bodyA == a ? c->partA : c->partB;
	out->pairMinPart[k][1] = c->bodyA == a ? c->partB : c->partA;
}

/* A new overall minimum is also its body pair's when that pair has a clearance of its own,
 * and a pair's new minimum below the overall one is the overall one (trackPairsOf): the
 * overall minimum is then exactly the least of the pairs' minima. */
static void trackClearanceOf(Sim *sim, const ssClearance *c, double t, ssRunOutcome *out)
{
	if (!sim->geom || c->distance >= out->minClearance) return;
	for (int k = 0; k < sim->pairCount; ++k)
		if (sim->s->clearancePairs[k][0] == c->bodyA && sim->s->clearancePairs[k][1] == c->bodyB &&
		    c->distance < out->pairMinClearance[k])
			takePairMinimum(sim, k, c, t, out);
	out->minClearance = c->distance;
	out->tMinClearance = t;
	const ssBodyDef *A = &sim->s->bodies[c->bodyA], *B = &sim->s->bodies[c->bodyB];
	snprintf(out->minPartA, sizeof out->minPartA, "%s.%s", A->name,
	         (c->partA >= 0 && c->partA < A->partCount && A->parts[c->partA].name) ? A->parts[c->partA].name : "?");
	snprintf(out->minPartB, sizeof out->minPartB, "%s.%s", B->name,
	         (c->partB >= 0 && c->partB < B->partCount && B->parts[c->partB].name) ? B->parts[c->partB].name : "?");
	memcpy(out->nearestA, c->pointA, sizeof out->nearestA);
	memcpy(out->nearestB, c->pointB, sizeof out->nearestB);
}

static void trackClearance(Sim *sim, double t, ssRunOutcome *out) { trackClearanceOf(sim, &sim->clearance, t, out); }

/* Copies the last query's pair clearances into to (pairCount entries). */
static void keepPairs(const Sim *sim, ssClearance *to)
{
	if (sim->pairCount > 0) memcpy(to, sim->pairClear, sizeof *to * (size_t)sim->pairCount);
}

/* Each pair's minimum (issue 15) from pair clearances c (pairCount of them) at time t. */
static void trackPairsOf(Sim *sim, const ssClearance *c, double t, ssRunOutcome *out)
{
	for (int k = 0; k < sim->pairCount; ++k) {
		if (!(c[k].distance < out->pairMinClearance[k])) continue;
		takePairMinimum(sim, k, c + k, t, out);
		trackClearanceOf(sim, &c[k], t, out);
	}
}

static void trackPairs(Sim *sim, double t, ssRunOutcome *out) { trackPairsOf(sim, sim->pairClear, t, out); }

/* Pair k's clearance at time tq inside the last step (dense output). */
static double pairClearanceAt(Sim *sim, const ssIntegratorVTable *iv, void *integ, double tq, double *yTmp, int k)
{
	denseBodies(sim, iv, integ, tq, yTmp);
	queryContacts(sim);
	return sim->pairClear[k].distance;
}

/* The pairs' minima inside the step [tOld, tEnd], as the overall one's: for each pair whose
 * parabola through its start, middle and end values dips below its minimum so far, a golden
 * section on the dense output (to 1e-10 s, as the overall search). */
static void stepPairMinima(Sim *sim, const ssIntegratorVTable *iv, void *integ, double tOld, double tEnd,
                           const ssClearance *p0, const ssClearance *pm, const ssClearance *p1, double *yTmp,
                           ssRunOutcome *out)
{
	for (int k = 0; k < sim->pairCount; ++k) {
		double f0 = p0[k].distance, fm = pm[k].distance, f1 = p1[k].distance;
		if (!isfinite(f0) || !isfinite(fm) || !isfinite(f1) || !(fm < fmin(f0, f1))) continue;
		double curv = f0 - 2 * fm + f1, vertex = curv > 0 ? fm - (f1 - f0) * (f1 - f0) / (16 * curv) : fm;
		double best = out->pairMinClearance[k];
		if (!(vertex < best - 1e-12 * (1 + fabs(best)))) continue;
		double a = tOld, b = tEnd, gr = 0.5 * (sqrt(5.0) - 1.0);
		double c = b - gr * (b - a), d = a + gr * (b - a);
		double fc = pairClearanceAt(sim, iv, integ, c, yTmp, k), fd = pairClearanceAt(sim, iv, integ, d, yTmp, k);
		for (int it = 0; it < 80 && (b - a) > 1e-10; ++it) {
			if (fc < fd) {
				b = d;
				d = c;
				fd = fc;
				c = b - gr * (b - a);
				fc = pairClearanceAt(sim, iv, integ, c, yTmp, k);
			} else {
				a = c;
				c = d;
				fc = fd;
				d = a + gr * (b - a);
				fd = pairClearanceAt(sim, iv, integ, d, yTmp, k);
			}
		}
		pairClearanceAt(sim, iv, integ, 0.5 * (a + b), yTmp, k);
		trackPairs(sim, 0.5 * (a + b), out);
	}
}

/* Quantity q of body b (extremeQuantity) at time tq of the last step's dense output. It needs
 * only the body's rates (the state itself: computeKinematics copies them) and mass
 * properties, so the searches on it compute no kinematics; sim->bodies keeps its
 * kinematics. */
static double extremeAt(Sim *sim, const ssIntegratorVTable *iv, void *integ, double tq, double *yTmp, int b, int q)
{
	iv->interpolate(integ, tq, yTmp);
	computeMassProperties(sim, tq);
	const ssBodyState *bs = &sim->bodies[b];
	const double *w = yTmp + BODY_STATES * b + 10;
	return q == 0 ? ssTipoffRate(w)
	              : ssConingAngleIfSpinning(w, bs->inertia[0][0], bs->inertia[1][1], sim->s->coningMinSpinRatio,
	                                        sim->s->coningMinSpinRate);
}

/* Relative pair p's quantity q (PAIR_GAP, PAIR_DISTANCE) at the current bodies. */
static double pairQuantity(const Sim *sim, int p, int q)
{
	return q == PAIR_GAP ? relativeGapOf(sim, p, NULL) : pairDistanceOf(sim, p);
}

/* Relative pair p's quantity q at time tq of the last step's dense output. The CG distance
 * needs only the positions (the state itself, as computeKinematics copies them). */
static double pairQuantityAt(Sim *sim, const ssIntegratorVTable *iv, void *integ, double tq, double *yTmp, int p, int q)
{
	if (q == PAIR_DISTANCE) {
		iv->interpolate(integ, tq, yTmp);
		const double *ra = yTmp + BODY_STATES * sim->s->relPairs[p][0], *rb = yTmp + BODY_STATES * sim->s->relPairs[p][1];
		double d2 = 0;
		for (int k = 0; k < 3; ++k) {
			double d = rb[k] - ra[k];
			d2 += d * d;
		}
		return sqrt(d2);
	}
	denseBodies(sim, iv, integ, tq, yTmp);
	return pairQuantity(sim, p, q);
}

/* The smallest value of relative pair p's quantity q (the interface gap, the CG distance)
 * inside the step [tOld, tEnd] on the dense output, as the clearance's minimum is located:
 * when the parabola through its values f0, fMid, fEnd at the start, middle and end has its
 * vertex inside the step below the minimum so far (*best, NaN: none yet), a golden-section
 * search finds it to 1e-9 of the step (a gap that closes and reopens between two steps, a
 * rebound of the stages, or bodies passing each other, are then not missed by the step
 * points). */
static void stepPairMinimum(Sim *sim, const ssIntegratorVTable *iv, void *integ, double tOld, double tEnd, int p,
                            int q, double f0, double fMid, double fEnd, double *yTmp, double *best, double *tBest)
{
	double h = tEnd - tOld;
	if (!(h > 0) || !isfinite(f0) || !isfinite(fMid) || !isfinite(fEnd)) return;
	double a2 = 2 * (f0 - 2 * fMid + fEnd), b1 = fEnd - f0 - a2;
	if (!(a2 > 0)) return; /* no interior minimum */
	double u = -b1 / (2 * a2), vertex = f0 - b1 * b1 / (4 * a2);
	if (!(u > 0 && u < 1 && (vertex < *best || isnan(*best)))) return;
	const double gr = 0.5 * (sqrt(5.0) - 1.0);
	double lo = tOld, hi = tEnd, c = hi - gr * (hi - lo), d = lo + gr * (hi - lo);
	double fc = pairQuantityAt(sim, iv, integ, c, yTmp, p, q), fd = pairQuantityAt(sim, iv, integ, d, yTmp, p, q);
	for (int it = 0; it < 60 && hi - lo > 1e-9 * h; ++it) {
		if (fc < fd) {
			hi = d;
			d = c;
			fd = fc;
			c = hi - gr * (hi - lo);
			fc = pairQuantityAt(sim, iv, integ, c, yTmp, p, q);
		} else {
			lo = c;
			c = d;
			fc = fd;
			d = lo + gr * (hi - lo);
			fd = pairQuantityAt(sim, iv, integ, d, yTmp, p, q);
		}
	}
	double tb = fc < fd ? c : d, gb = fc < fd ? fc : fd;
	if (gb < *best || isnan(*best)) {
		*best = gb;
		*tBest = tb;
	}
}

/* Extremes and unwrapping inside the step [tOld, tEnd] on the dense output (the ends are
 * tracked by the loop). A peak of the tip-off rate or coning angle inside the step shows as
 * a parabola through the start, middle and end values with its vertex inside; when that
 * vertex exceeds the maximum so far, a golden-section search locates the peak to 1e-9 of
 * the step (the coning angle only where the body spins: NaN values skip the search; the
 * edges of the spinning intervals are located by bisection). The relative pairs' gaps and
 * distances get their minima the same way (stepPairMinimum). A step in which a body turns
 * more than about 1 rad gets intermediate unwrap points. */
static void stepExtremes(Sim *sim, const ssIntegratorVTable *iv, void *integ, double tOld, double tEnd, double *yTmp,
                         ssRunOutcome *out)
{
	double h = tEnd - tOld;
	if (!(h > 0) || !gOutcomeTracking) return;
	double f0[SS_MAX_BODIES][2], fm[SS_MAX_BODIES][2], f1[SS_MAX_BODIES][2];
	memcpy(f0, sim->extremeLast, sizeof f0);
	double spin = sim->spinLast;
	double tMid = tOld + 0.5 * h;
	denseBodies(sim, iv, integ, tMid, yTmp);
	spin = fmax(spin, maxBodyRate(sim));
	for (int b = 0; b < sim->bodyCount; ++b) {
		for (int q = 0; q < 2; ++q) fm[b][q] = extremeQuantity(sim, b, q);
		trackExtremesOf(sim, b, tMid, out);
	}
	const int pairs = sim->bodyCount >= 2 ? sim->s->relPairCount : 0;
	double pairMid[SS_MAX_REL_PAIRS][2], pairEnd[SS_MAX_REL_PAIRS][2];
	for (int p = 0; p < pairs; ++p)
		for (int q = 0; q < 2; ++q) pairMid[p][q] = pairQuantity(sim, p, q);
	denseBodies(sim, iv, integ, tEnd, yTmp);
	const double spinEnd = maxBodyRate(sim);
	spin = fmax(spin, spinEnd);
	for (int b = 0; b < sim->bodyCount; ++b) {
		for (int q = 0; q < 2; ++q) f1[b][q] = extremeQuantity(sim, b, q);
	}
	for (int p = 0; p < pairs; ++p)
		for (int q = 0; q < 2; ++q) pairEnd[p][q] = pairQuantity(sim, p, q);
	if (tEnd == sim->stepEnd) { /* for trackExtremes at the step's end (endExtremes) */
		memcpy(sim->endExtremes, f1, sizeof f1[0] * (size_t)sim->bodyCount);
		sim->endSpin = spinEnd;
		sim->endExtremesSerial = sim->stepSerial;
	}
	for (int p = 0; p < pairs; ++p) {
		/* the first pair's gap minimum is the outcome's minGap */
		stepPairMinimum(sim, iv, integ, tOld, tEnd, p, PAIR_GAP, sim->pairLast[p][PAIR_GAP], pairMid[p][PAIR_GAP],
		                pairEnd[p][PAIR_GAP], yTmp, p == 0 ? &out->minGap : &out->relMinGap[p],
		                p == 0 ? &out->tMinGap : &out->relTMinGap[p]);
		stepPairMinimum(sim, iv, integ, tOld, tEnd, p, PAIR_DISTANCE, sim->pairLast[p][PAIR_DISTANCE],
		                pairMid[p][PAIR_DISTANCE], pairEnd[p][PAIR_DISTANCE], yTmp, &out->relMinDistance[p],
		                &out->relTMinDistance[p]);
	}
	/* unwrap points: the step's turn estimated from the largest rate seen, with margin */
	int sub = (int)fmin(ceil(1.25 * spin * h), 10000.0);
	for (int k = 1; k < sub; ++k) {
		double tk = tOld + h * (double)k / (double)sub;
		denseBodies(sim, iv, integ, tk, yTmp);
		trackUnwrap(sim, 0);
		for (int b = 0; b < sim->bodyCount; ++b) trackExtremesOf(sim, b, tk, out);
	}
	/* the coning angle starts (or stops) where the body starts (stops) spinning fast enough,
	 * often at its largest value: bisection on the applicability locates that edge, so the
	 * maximum does not depend on where a sample happens to fall after it */
	for (int b = 0; b < sim->bodyCount; ++b) {
		double lo, hi;
		int loOn;
		if (isnan(f0[b][1]) != isnan(fm[b][1])) {
			lo = tOld, hi = tMid, loOn = !isnan(f0[b][1]);
		} else if (isnan(fm[b][1]) != isnan(f1[b][1])) {
			lo = tMid, hi = tEnd, loOn = !isnan(fm[b][1]);
		} else {
			continue;
		}
		for (int it = 0; it < 60 && hi - lo > 1e-9 * h; ++it) {
			double c = 0.5 * (lo + hi);
			int on = !isnan(extremeAt(sim, iv, integ, c, yTmp, b, 1));
			if (on == loOn)
				lo = c;
			else
				hi = c;
			if (on) trackExtremesRate(sim, b, yTmp + BODY_STATES * b + 10, c, out); /* the rates at c */
		}
	}
	const double gr = 0.5 * (sqrt(5.0) - 1.0);
	for (int b = 0; b < sim->bodyCount; ++b)
		for (int q = 0; q < 2; ++q) {
			double a2 = 2 * (f0[b][q] - 2 * fm[b][q] + f1[b][q]), b1 = f1[b][q] - f0[b][q] - a2;
			if (!(a2 < 0)) continue; /* no interior maximum */
			double u = -b1 / (2 * a2), peak = f0[b][q] - b1 * b1 / (4 * a2);
			double best = q == 0 ? out->maxTipoff[b] : out->maxConing[b];
			if (!(u > 0 && u < 1 && (peak > best || isnan(best)))) continue; /* NaN: not spinning (yet) */
			double lo = tOld, hi = tEnd, c = hi - gr * (hi - lo), d = lo + gr * (hi - lo);
			double fc = extremeAt(sim, iv, integ, c, yTmp, b, q), fd = extremeAt(sim, iv, integ, d, yTmp, b, q);
			for (int it = 0; it < 60 && hi - lo > 1e-9 * h; ++it) {
				if (fc > fd) {
					hi = d;
					d = c;
					fd = fc;
					c = hi - gr * (hi - lo);
					fc = extremeAt(sim, iv, integ, c, yTmp, b, q);
				} else {
					lo = c;
					c = d;
					fc = fd;
					d = lo + gr * (hi - lo);
					fd = extremeAt(sim, iv, integ, d, yTmp, b, q);
				}
			}
			double tb = fc > fd ? c : d;
			denseBodies(sim, iv, integ, tb, yTmp);
			trackExtremesOf(sim, b, tb, out);
		}
}

/* Each body's CG acceleration (in B, m/s^2: vdot + w x v) from the state rates dydt, with
 * sim->bodies at the same state. */
static void cgAccelerations(const Sim *sim, const double *dydt, double acc[][3])
{
	for (int b = 0; b < sim->bodyCount; ++b) {
		const ssBodyState *bs = &sim->bodies[b];
		double wxv[3];
		cross3(bs->rate, bs->velocity, wxv);
		for (int k = 0; k < 3; ++k) acc[b][k] = dydt[BODY_STATES * b + 7 + k] + wxv[k];
	}
}

/* The state derivative at (t, y) into dydt and each body's CG acceleration (in B, m/s^2:
 * vdot + w x v). A contact-force evaluation re-queries the contacts: the loop's own query is
 * kept. The integrator's last evaluation stays remembered (derivative's lastEval): an output
 * sample's evaluation would otherwise make the step end's trackAccelerations evaluate again,
 * one more evaluation per sample. */
static int accelerationsAt(Sim *sim, double t, const double *y, double *dydt, double acc[][3])
{
	int rc;
	if (sim->geom && sim->s->contactMode == SS_CONTACT_FORCE) {
		ssClearance keepC = sim->clearance;
		ssContactSet keepSet = sim->contactSet;
		ssContact keepContacts[MAX_CONTACTS];
		memcpy(keepContacts, sim->contacts, sizeof keepContacts);
		rc = evaluateDerivative(sim, t, y, dydt);
		sim->clearance = keepC;
		sim->contactSet = keepSet;
		memcpy(sim->contacts, keepContacts, sizeof keepContacts);
	} else { /* no query in the evaluation (evaluatePlugins) */
		rc = evaluateDerivative(sim, t, y, dydt);
	}
	if (rc != 0) return -1;
	cgAccelerations(sim, dydt, acc);
	return 0;
}

/* The per-run maxima of the lateral and angular accelerations (runs.csv), at a step point
 * (t, y), with sim->bodies at (t, y) (computeBodies): tracked on the steps, as the other extremes, so they do not depend on the output
 * step. The steps end at every breakpoint, so every force pulse has step points inside it.
 * A failed evaluation is left to the integrator to report. */
static void trackAccelerations(Sim *sim, double t, const double *y, ssRunOutcome *out)
{
	double acc[SS_MAX_BODIES][3];
	if (!gOutcomeTracking) return;
	const double *rates = sim->scratchRates;
	if (sim->lastEvalValid && sim->lastEvalT == t && sim->lastEvalSegmentEnd == sim->segmentEnd &&
	    memcmp(sim->lastEvalY, y, sizeof(double) * (size_t)sim->size) == 0) {
		/* the integrator's last evaluation was at this very state: the same rates, read where
		 * they were kept (and sim->bodies already holds (t, y): every caller computed them
		 * just before) */
		rates = sim->lastEvalRates;
		cgAccelerations(sim, rates, acc);
	} else {
		/* the last evaluation was at t but not kept: keep every one from now on (the
		 * evaluation below gives the same rates, so this changes the cost, never a value) */
		if (sim->lastEvalUncopied && sim->prevEvalT == t) sim->copyEveryEval = 1;
		if (accelerationsAt(sim, t, y, sim->scratchRates, acc) != 0) return;
	}
	for (int b = 0; b < sim->bodyCount; ++b) {
		const double *d = rates + BODY_STATES * b;
		double lat = hypot(acc[b][1], acc[b][2]), ang = sqrt(d[10] * d[10] + d[11] * d[11] + d[12] * d[12]);
		if (!(lat <= out->maxLateralAcc[b])) {
			out->maxLateralAcc[b] = lat;
			out->tMaxLateralAcc[b] = t;
		}
		if (!(ang <= out->maxAngularAcc[b])) {
			out->maxAngularAcc[b] = ang;
			out->tMaxAngularAcc[b] = t;
		}
	}
}

/* One relative pair's history columns (the rel.* names of buildColumns, in their order)
 * from row[c] on; returns the next column. */
static int relativeColumns(const Relative *r, double *row, int c)
{
	for (int k = 0; k < 3; ++k) row[c++] = r->d[k];
	row[c++] = r->distance;
	row[c++] = r->axial;
	for (int k = 0; k < 3; ++k) row[c++] = r->dv[k];
	row[c++] = r->speed;
	row[c++] = r->axialVelocity;
	row[c++] = r->gap;
	row[c++] = r->axisAngle;
	row[c++] = r->rotationAngle;
	return c;
}

/* Computes kinematics at (t, y), the channels if wanted, and the row. The outcome is not
 * tracked here (trackExtremes, trackClearance on the steps), so it does not depend on the
 * output step. clearance: the value for the history when already known (interpolated inside
 * a step), NAN to query it here. */
static int recordSample(Sim *sim, const ssRecorder *rec, History *h, double t, const double *y, double clearance)
{
	if (!rec || !rec->row) return 0;
	if (!h->row) {
		snprintf(sim->failure, sizeof sim->failure, "out of memory for the history's columns");
		return -1;
	}
	double t0 = gProfiling ? nowSeconds() : 0.0;
	/* accelerations from the state derivative at the sample (Figs 20-27): one more
	 * evaluation per recorded sample */
	double *dydt = sim->scratchRates;
	double acc[SS_MAX_BODIES][3];
	if (accelerationsAt(sim, t, y, dydt, acc) != 0) return -1;
	double euler[SS_MAX_BODIES][3]; /* of the sample's state, for the unwrapping and the row */
	for (int b = 0; b < sim->bodyCount; ++b) {
		double *e = euler[b];
		if (rec->skipAttitude) { /* (three atan2/asin a body and sample the recorder ignores) */
			e[0] = e[1] = e[2] = sim->histUnwrapped[b][0] = sim->histUnwrapped[b][1] = NAN;
			continue;
		}
		ssDcm_ToEuler(sim->bodies[b].dcm, e);
		for (int a = 0; a < 2; ++a) {
			double v = e[2 * a];
			sim->histUnwrapped[b][a] = sim->samplesRecorded == 0
			                               ? v
			                               : sim->histUnwrapped[b][a] + foldAngle(v - sim->histPrev[b][a]);
			sim->histPrev[b][a] = v;
		}
	}
	sim->samplesRecorded++;
	computeBodies(sim, t, y);
	/* with pair clearances every sample is queried (the pairs' values are not interpolated,
	 * and the overall column then is their exact minimum, not the step's quadratic) */
	if (sim->geom && (isnan(clearance) || sim->pairCount > 0)) {
		ssClearance keep = sim->clearance;
		queryContacts(sim);
		sim->work->sampleQueries++;
		clearance = sim->clearance.distance;
		sim->clearance = keep;
	}
	if (sim->channelCount > 0 && sim->opt->recordChannels) {
		memset(sim->channels, 0, sizeof(double) * (size_t)sim->channelCount);
		if (evaluatePlugins(sim, t, y, sim->scratchRates, sim->channels) != 0) return -1;
		/* constraint reactions as channels (hinge, ball_joint): the multipliers of the
		 * derivative evaluated at this sample above are handed to constraintForces once more,
		 * now with the channels; what it might add to the wrenches is not used any more */
		for (int i = 0; i < sim->instanceCount; ++i) {
			Instance *in = &sim->inst[i];
			if (in->rowsNow <= 0 || !HAS_MODEL_FIELD(in->vt, constraintForces) || !in->vt->constraintForces) continue;
			ssEvalContext ctx;
			fillContext(sim, in, &ctx, t, y, sim->scratchRates, sim->channels);
			if (in->vt->constraintForces(in->handle, &ctx, sim->lambda + in->rowStart, in->rowsNow) < 0) {
				snprintf(sim->failure, sizeof sim->failure,
				         "plugin instance '%s' failed in constraintForces at t = %.9g s", in->use->name, t);
				return -1;
			}
		}
	}
	int c = 0;
	double *row = h->row;
	row[c++] = t;
	for (int b = 0; b < sim->bodyCount; ++b) {
		const ssBodyState *bs = &sim->bodies[b];
		const double *e = euler[b];
		for (int k = 0; k < 3; ++k) row[c++] = bs->position[k];
		for (int k = 0; k < 3; ++k) row[c++] = e[k];
		for (int k = 0; k < 3; ++k) row[c++] = bs->velocity[k];
		for (int k = 0; k < 3; ++k) row[c++] = bs->rate[k];
		row[c++] = bs->mass;
		row[c++] = ssTipoffRate(bs->rate);
		row[c++] = ssConingAngleIfSpinning(bs->rate, bs->inertia[0][0], bs->inertia[1][1], sim->s->coningMinSpinRatio,
		                                   sim->s->coningMinSpinRate);
		row[c++] = sim->histUnwrapped[b][0];
		row[c++] = sim->histUnwrapped[b][1];
		for (int k = 0; k < 3; ++k) row[c++] = acc[b][k];
		row[c++] = hypot(acc[b][1], acc[b][2]);
		const double *d = dydt + BODY_STATES * b;
		for (int k = 0; k < 3; ++k) row[c++] = d[10 + k];
		row[c++] = sqrt(d[10] * d[10] + d[11] * d[11] + d[12] * d[12]);
	}
	if (sim->bodyCount >= 2) {
		Relative r;
		relativeMotion(sim, &r);
		c = relativeColumns(&r, row, c);
		for (int p = 1; p < sim->s->relPairCount; ++p) {
			relativeMotionOf(sim, p, &r);
			c = relativeColumns(&r, row, c);
		}
	}
	if (sim->geom) row[c++] = clearance;
	for (int k = 0; k < sim->pairCount; ++k) row[c++] = sim->pairClear[k].distance;
	for (int k = 0; k < sim->channelCount; ++k) row[c++] = sim->opt->recordChannels ? sim->channels[k] : 0.0;
	int rc = rec->row(rec->context, row);
	if (gProfiling) sim->work->sampleSeconds += nowSeconds() - t0;
	return rc;
}

/* ---------------- setup ---------------- */

static void destroySim(Sim *sim)
{
	for (int i = 0; i < sim->instanceCount; ++i) {
		if (sim->inst[i].handle) sim->inst[i].vt->destroy(sim->inst[i].handle);
		free((void *)sim->inst[i].cfg.bodyNames);
	}
	free(sim->inst);
	free(sim->g);
	free(sim->gPrev);
	free(sim->gScratch);
	free(sim->channels);
	free(sim->rows);
	free(sim->lambda);
	free(sim->massInst);
	free(sim->scratchRates);
	free(sim->lastEvalY);
	free(sim->lastEvalRates);
	free(sim->endY);
	free(sim->partBounds);
	free(sim->pairClear);
	if (sim->geom) ssGeometry_Destroy(sim->geom);
	ssRunValues_Free(&sim->values, sim->s); /* after the plugins: they may keep cfg.real */
}

/* logDiag: where plugin warnings go as located diagnostics (validate), NULL in a run; set
 * before the plugins are created so their create-time warnings reach validate too */
static int setupSimLogged(Sim *sim, const ssScenario *s, const ssRunOptions *opt, ssDiag *diag, ssDiag *logDiag)
{
	memset(sim, 0, sizeof *sim);
	sim->logDiag = logDiag;
	sim->s = s;
	sim->opt = opt;
	sim->clearanceEvent = -1;
	if (s->bodyCount < 1 || s->bodyCount > SS_MAX_BODIES) {
		ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, "bodies", "a scenario needs 1 to %d bodies, it has %d",
		           SS_MAX_BODIES, s->bodyCount);
		return -1;
	}
	sim->bodyCount = s->bodyCount;
	if (ssRunValues_Init(&sim->values, s, opt->values) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, NULL, "out of memory while applying the run's values");
		return -1;
	}
	const ssBodyDef *bodies = sim->values.bodies;
	for (int b = 0; b < s->bodyCount; ++b) {
		sim->coningNum[b] = 0.0; /* 0/1: no coning */
		sim->coningDen[b] = 1.0;
		sim->bodyMass[b] = bodies[b].mass;
		memcpy(sim->bodyInertia[b], bodies[b].inertia, sizeof sim->bodyInertia[b]);
	}
	sim->host.structSize = sizeof sim->host;
	sim->host.context = sim;
	sim->host.log = hostLog;
	sim->host.lookupReal = hostLookupReal;
	sim->host.resolvePath = hostResolvePath;
	sim->host.instanceBreakpoints = hostInstanceBreakpoints;

	int hasGeometry = 0;
	for (int b = 0; b < s->bodyCount; ++b) hasGeometry |= s->bodies[b].partCount > 0;
	if (hasGeometry) {
		ssContact_InitProcess();
		ssContact_InitThread();
		/* the shapes are the scenario's, built by its first run (or before a campaign forks
		 * its workers: ssSimulate_Prepare); the run's geometry is only its query state */
		const ssShapes *shapes = ssShapes_OfScenario(s, diag);
		if (!shapes && ssDiag_HasErrors(diag)) return -1;
		sim->geom = shapes ? ssGeometry_Create(shapes) : NULL;
		if (shapes && !sim->geom) {
			ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, "geometry", "out of memory setting up the run's geometry");
			return -1;
		}
		sim->skipping = sim->geom && gClearanceSkipping && setupPartBounds(sim, shapes) == 0;
		if (sim->geom) {
			sim->pairCount = s->clearancePairCount;
			sim->pairClear = calloc((size_t)(sim->pairCount > 0 ? sim->pairCount : 1), sizeof *sim->pairClear);
			if (!sim->pairClear || ssGeometry_SetIgnoredPairs(sim->geom, s->neverTouchCount, (const int(*)[2])s->neverTouch) != 0 ||
			    ssGeometry_SetTrackedPairs(sim->geom, s->clearancePairCount, (const int(*)[2])s->clearancePairs) != 0) {
				ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, "contact", "cannot set up the body pairs' clearances");
				return -1;
			}
		}
	}

	sim->inst = calloc((size_t)(s->modelCount > 0 ? s->modelCount : 1), sizeof *sim->inst);
	sim->massInst = calloc((size_t)(s->modelCount > 0 ? s->modelCount : 1), sizeof *sim->massInst);
	if (!sim->inst || !sim->massInst) return -1;
	int off = BODY_STATES * s->bodyCount;
	for (int i = 0; i < s->modelCount; ++i) {
		const ssPluginUse *u = &s->models[i];
		Instance *in = &sim->inst[sim->instanceCount];
		in->use = u;
		in->vt = u->plugin->desc->model;
		in->isMechanism = u->plugin->desc->kind == SS_PLUGIN_MECHANISM;
		in->cfg.structSize = sizeof in->cfg;
		in->cfg.instanceName = u->name;
		in->cfg.copies = u->copies;
		in->cfg.paramCount = u->plugin->desc->paramCount;
		in->cfg.real = ssRunValues_Real(&sim->values, s, i);
		in->cfg.text = (const char *const *)u->text;
		in->cfg.tables = u->tables;
		in->cfg.given = u->given;
		in->cfg.bodyCount = s->bodyCount;
		const char **bn = calloc((size_t)s->bodyCount, sizeof *bn); /* freed in destroySim */
		if (!bn) return -1;
		for (int b = 0; b < s->bodyCount; ++b) bn[b] = s->bodies[b].name;
		in->cfg.bodyNames = bn;
		in->cfg.bodyMass = sim->bodyMass;
		in->cfg.bodyInertia = (const double(*)[6])sim->bodyInertia;
		in->info.structSize = sizeof in->info;
		char err[512] = "";
		in->handle = in->vt->create(&in->cfg, &sim->host, &in->info, err, sizeof err);
		if (!in->handle) {
			ssDiag_Add(diag, SS_DIAG_ERROR, s->path, u->loc.line, u->loc.column, u->name, "plugin '%s' refused: %s",
			           u->plugin->desc->name, err[0] ? err : "create failed (no reason given)");
			free(bn);
			in->cfg.bodyNames = NULL;
			return -1;
		}
		sim->instanceCount++;
		if (in->info.eventCount > 0 && !in->vt->events) {
			ssDiag_Add(diag, SS_DIAG_ERROR, u->plugin->file, 0, 0, u->name,
			           "plugin declares %d events but has no events callback", in->info.eventCount);
			return -1;
		}
		if (in->info.stateCount < 0 || in->info.channelCount < 0 || in->info.constraintRows < 0 ||
		    (in->info.channelCount > 0 && !in->info.channelNames)) {
			ssDiag_Add(diag, SS_DIAG_ERROR, u->plugin->file, 0, 0, u->name, "plugin filled an invalid ssInstanceInfo");
			return -1;
		}
		in->stateOffset = off;
		off += in->info.stateCount;
		in->eventOffset = sim->eventCount;
		sim->eventCount += in->info.eventCount;
		in->channelOffset = sim->channelCount;
		sim->channelCount += in->info.channelCount;
		if (in->vt->constraints) sim->maxRows += in->info.constraintRows;
		if (in->vt->massChange) sim->massInst[sim->massCount++] = sim->instanceCount - 1;
	}
	sim->size = off;
	for (int b = 0; b < s->bodyCount; ++b) { /* constant unless a plugin changes them */
		sim->bodies[b].mass = bodies[b].mass;
		ssInertia_Tensor(bodies[b].inertia, sim->bodies[b].inertia);
		memset(sim->inertiaRate[b], 0, sizeof sim->inertiaRate[b]);
	}
	if (sim->geom && s->contactMode != SS_CONTACT_NONE) sim->clearanceEvent = sim->eventCount++;
	int ne = sim->eventCount > 0 ? sim->eventCount : 1;
	sim->g = calloc((size_t)ne, sizeof(double));
	sim->gPrev = calloc((size_t)ne, sizeof(double));
	sim->gScratch = calloc((size_t)ne, sizeof(double));
	sim->channels = calloc((size_t)(sim->channelCount + 1), sizeof(double));
	sim->rows = calloc((size_t)(sim->maxRows + 1), sizeof *sim->rows);
	sim->lambda = calloc((size_t)(sim->maxRows + 1), sizeof *sim->lambda);
	sim->scratchRates = calloc((size_t)sim->size, sizeof(double));
	sim->lastEvalY = calloc((size_t)sim->size, sizeof(double));
	sim->lastEvalRates = calloc((size_t)sim->size, sizeof(double));
	sim->endY = calloc((size_t)sim->size, sizeof(double));
	sim->endCached = -1;
	if (!sim->g || !sim->gPrev || !sim->gScratch || !sim->channels || !sim->rows || !sim->lambda || !sim->scratchRates)
		return -1;
	return 0;
}

static void initialState(Sim *sim, double *y)
{
	const ssScenario *s = sim->s;
	for (int b = 0; b < s->bodyCount; ++b) {
		const ssBodyDef *bd = &sim->values.bodies[b];
		double *yb = y + BODY_STATES * b;
		memcpy(yb, bd->position, 3 * sizeof(double));
		ssQuat_FromEuler(bd->euler, yb + 3);
		double dcm[3][3];
		ssQuat_ToDcm(yb + 3, dcm);
		/* the state holds the velocity in B; the scenario gives it in E (velocity, velocity_E)
		 * or already in B (velocity_B) */
		if (bd->velocityInBody)
			memcpy(yb + 7, bd->velocity, 3 * sizeof(double));
		else
			for (int k = 0; k < 3; ++k)
				yb[7 + k] = dcm[0][k] * bd->velocity[0] + dcm[1][k] * bd->velocity[1] + dcm[2][k] * bd->velocity[2];
		memcpy(yb + 10, bd->rate, 3 * sizeof(double));
	}
	for (int i = 0; i < sim->instanceCount; ++i) {
		Instance *in = &sim->inst[i];
		if (in->info.stateCount > 0 && in->vt->initialStates) in->vt->initialStates(in->handle, y + in->stateOffset);
	}
}

static int cmpDouble(const void *a, const void *b)
{
	double x = *(const double *)a, z = *(const double *)b;
	return (x > z) - (x < z);
}

/* Collects the plugins' breakpoints in (0, tEnd), sorted and unique; *lastMechanism gets the
 * latest one of a mechanism (the end of the mechanisms' forcing), -1 when none. */
static int collectBreakpoints(Sim *sim, double tEnd, double **outTimes, double *lastMechanism)
{
	int cap = 64, n = 0;
	double *bp = malloc((size_t)cap * sizeof *bp);
	*lastMechanism = -1;
	for (int i = 0; i < sim->instanceCount && bp; ++i) {
		Instance *in = &sim->inst[i];
		if (!in->vt->breakpoints) continue;
		for (;;) {
			int got = in->vt->breakpoints(in->handle, bp + n, cap - n);
			if (got < cap - n) {
				for (int k = n; in->isMechanism && k < n + (got > 0 ? got : 0); ++k)
					if (bp[k] > 0 && bp[k] < tEnd && bp[k] > *lastMechanism) *lastMechanism = bp[k];
				n += got > 0 ? got : 0;
				break;
			}
			/* it may have more: grow and ask again */
			cap *= 2;
			double *nb = realloc(bp, (size_t)cap * sizeof *nb);
			if (!nb) break;
			bp = nb;
		}
	}
	int m = 0;
	qsort(bp, (size_t)n, sizeof *bp, cmpDouble);
	for (int i = 0; i < n; ++i) {
		if (!(bp[i] > 0 && bp[i] < tEnd) || !isfinite(bp[i])) continue;
		if (m > 0 && bp[i] == bp[m - 1]) continue;
		bp[m++] = bp[i];
	}
	*outTimes = bp;
	return m;
}

/* ---------------- requirements ---------------- */

double ssRequirement_Margin(const ssRequirement *q, double value)
{
	switch (q->kind) {
	case SS_REQ_MIN_CLEARANCE:
	case SS_REQ_MIN_DISTANCE: return value - q->limit;
	case SS_REQ_MAX_TIPOFF:
	case SS_REQ_MAX_CONING: return q->limit - value;
	case SS_REQ_NO_CONTACT: return value; /* the minimum clearance: <= 0 is contact */
	}
	return NAN;
}

static void evaluateRequirements(const ssScenario *s, ssRunOutcome *out, const double *distanceAt)
{
	out->requirementCount = s->requirementCount < SS_MAX_REQUIREMENTS ? s->requirementCount : SS_MAX_REQUIREMENTS;
	for (int r = 0; r < out->requirementCount; ++r) {
		const ssRequirement *q = &s->requirements[r];
		double v = NAN;
		int pass = 0, applicable = 1;
		switch (q->kind) {
		case SS_REQ_MIN_CLEARANCE:
			v = !out->hasGeometry ? NAN : q->pair >= 0 && q->pair < out->pairCount ? out->pairMinClearance[q->pair] : out->minClearance;
			pass = out->hasGeometry && v >= q->limit;
			break;
		case SS_REQ_MAX_TIPOFF:
			v = 0;
			for (int b = 0; b < out->bodyCount; ++b)
				if (q->body < 0 || q->body == b) v = fmax(v, out->maxTipoff[b]);
			pass = v <= q->limit;
			break;
		case SS_REQ_MAX_CONING:
			/* over the bodies whose coning applied at some time (NaN: none spun, the
			 * requirement does not apply to this run and does not fail it) */
			for (int b = 0; b < out->bodyCount; ++b)
				if ((q->body < 0 || q->body == b) && !isnan(out->maxConing[b]))
					v = isnan(v) ? out->maxConing[b] : fmax(v, out->maxConing[b]);
			applicable = !isnan(v);
			pass = !applicable || v <= q->limit;
			break;
		case SS_REQ_MIN_DISTANCE:
			v = distanceAt[r];
			if (isnan(v) && q->at >= out->tFinal) v = out->finalDistance; /* run ended before `at` */
			pass = v >= q->limit;
			break;
		case SS_REQ_NO_CONTACT:
			v = out->contact;
			pass = !out->contact;
			break;
		}
		if (out->status != SS_RUN_OK) pass = 0;
		out->requirementValue[r] = v;
		out->requirementPass[r] = pass;
		out->requirementApplicable[r] = applicable;
		out->requirementMargin[r] =
		    out->status != SS_RUN_OK ? NAN
		                             : ssRequirement_Margin(q, q->kind == SS_REQ_NO_CONTACT
		                                                           ? (out->hasGeometry ? out->minClearance : NAN)
		                                                           : v);
	}
}

/* ---------------- the run ---------------- */

/* integrator.atol per state kind: weights of each state component relative to the atol the
 * plugin was given (stateAtol[OTHER], the plugins' own states keep weight 1). When every
 * weight is 1 the plugin is used as it is, so the result equals the scalar form bit for bit. */
static int wrapStateAtol(const Sim *sim, const ssIntegratorVTable **iv, void **integ)
{
	const ssScenario *s = sim->s;
	double *w = malloc((size_t)(sim->size > 0 ? sim->size : 1) * sizeof *w);
	if (!w) return -1;
	const double ref = s->stateAtol[SS_STATE_OTHER];
	int allOne = 1;
	for (int i = 0; i < sim->size; ++i) {
		int kind = SS_STATE_OTHER;
		if (i < BODY_STATES * s->bodyCount) {
			int c = i % BODY_STATES; /* position 0-2, quaternion 3-6, velocity 7-9, rate 10-12 */
			kind = c < 3 ? SS_STATE_POSITION : c < 7 ? SS_STATE_ATTITUDE : c < 10 ? SS_STATE_VELOCITY : SS_STATE_RATE;
		}
		w[i] = s->stateAtol[kind] / ref;
		if (w[i] != 1.0) allOne = 0;
	}
	int rc = allOne ? 0 : ssAtolScale_Wrap(*iv, *integ, w, sim->size, iv, integ);
	free(w);
	return rc;
}

/* The state of one run between its steps (ssSimulate): the simulation, the integrator, the
 * history, the trajectory's position in time and what the clearance tracking carries from
 * one step to the next. The loop in ssSimulate is a sequence of named steps over it, each a
 * function below, in the order they run. */
/* A step whose clearance queries certified skipping deferred: its clearance is at least
 * lowerBound > 0 throughout (no contact), but that may be below the minimum found before it
 * (minBefore), so it may hold a new minimum. Its bodies' poses at the RATE_NODES evenly spaced
 * points are kept: a polynomial of degree 4 through them is the integrator's dense output (to
 * round-off, checked when the step is deferred), on which the step is evaluated at the run's
 * end when the run's minimum is not below lowerBound (resolveDeferredSteps). */
typedef struct DeferredStep {
	double tOld, t;     /* the step, s */
	double lowerBound;  /* m */
	double minBefore;   /* the minimum clearance found before the step, m */
	/* what the rate bound lets the clearance lose from its anchor (Run.anchorClearance) to
	 * the step's start, m; negative when the anchor lies inside the step (an output sample)
	 * by what it may lose from the step's start to the anchor */
	double slackStart;
} DeferredStep;

typedef struct Run {
	Sim sim;
	ssRunOptions defaults; /* the options when the caller gave none (sim.opt may point here) */
	const ssScenario *s;
	const ssRunOptions *opt;
	const ssRecorder *rec;
	ssRunOutcome *out;
	const ssIntegratorVTable *iv;
	void *integ;
	ssOdeSystem sys;
	History hist;
	ssOutputClock clock;
	int clockReady;
	double *y, *yTmp;
	double *yStart; /* the state at the step's start (certified skipping) */
	double *bps;    /* the plugins' breakpoints (collectBreakpoints) and the next one's index */
	int nbp, ibp;
	double lastMechanismBreakpoint, lastMechanismEvent;
	double t;
	int sampling; /* output samples feed the recorder only (the outcome is tracked on the steps) */
	int stopped, failed, contactSeen;
	double lastRecorded;
	long stepCount, maxSteps;
	/* the clearance at the step's start; certified skipping (docs/contact.md): the clearance at
	 * the start of the step is at least anchorClearance - slack (the last exact value and what
	 * the rate bound lets it lose since); startKnown: prevClearance and gPrev hold the exact
	 * value at the step's start */
	double prevClearance, anchorClearance, slack;
	int startKnown;
	/* the pairs' clearances (issue 15) at the step's start, middle and end, and their anchors
	 * of certified skipping (as prevClearance, Step.midClearance, Step.endC, anchorClearance) */
	ssClearance *prevPairs, *midPairs, *endPairs, *anchorPairs;
	/* deferred steps (certified skipping, docs/contact.md): on for this run (skipping on, no
	 * pair clearances); the steps in time order and their poses (RATE_NODES x bodies x
	 * POSE_SIZE each); the current step's poses at the rate bound's points */
	int deferring;
	DeferredStep *deferred;
	int deferredCount, deferredCapacity;
	int sinceAnchor; /* the first deferred step after the anchor */
	double *deferredPoses;
	int deferredPosesCapacity;
	double nodePoses[RATE_NODES * SS_MAX_BODIES * POSE_SIZE];
	double checkPoses[SS_MAX_BODIES * POSE_SIZE]; /* the dense output's at theta = 1/8 (stepRateBound) */
	double distanceAt[SS_MAX_REQUIREMENTS]; /* rel.distance at each min_distance requirement's time */
} Run;

/* What one step found: its span, whether its clearance queries are skipped, the event that
 * ends it early and the clearance probes inside it. */
typedef struct Step {
	double tOld;    /* the step's start; Run.t is its end */
	double tMid;    /* its midpoint, where the clearance is probed */
	double tSeg;    /* where it ends: the event's time when one fired, else Run.t */
	int skip;       /* the step's clearance queries are left out (certified skipping) */
	int deferred;   /* of them: deferred (Run.deferred[Run.deferredCount] until accepted) */
	double lowerBound; /* the clearance's certified lower bound at the step's end, m */
	double drop;       /* what the rate bound lets the clearance lose over the step, m */
	int fired;      /* the earliest event in (tOld, t], -1 when none */
	double tEvent, gAfter; /* its time and its value just past the crossing */
	int haveMid;
	double midClearance, endClearance; /* HUGE_VAL until queried */
	ssClearance endC; /* the query at the step's end, valid when endClearance is set */
} Step;
/* integrateStep zeroes the fields before endC only: keep endC last */
_Static_assert(offsetof(Step, endC) + sizeof(ssClearance) == sizeof(Step), "Step.endC must be the last field");

/* The outcome's fields before the first point of the trajectory. */
static void initOutcome(ssRunOutcome *out)
{
	memset(out, 0, sizeof *out);
	out->separationTime = -1;
	out->minClearance = HUGE_VAL;
	out->tContact = -1;
	for (int b = 0; b < SS_MAX_BODIES; ++b) {
		out->maxConing[b] = out->tMaxConing[b] = NAN; /* until a body spins */
		out->maxLateralAcc[b] = out->tMaxLateralAcc[b] = out->maxAngularAcc[b] = out->tMaxAngularAcc[b] = NAN;
	}
	out->minGap = out->tMinGap = out->finalGap = out->maxAxisAngle = out->tMaxAxisAngle = NAN;
	for (int p = 0; p < SS_MAX_REL_PAIRS; ++p)
		out->relMinGap[p] = out->relTMinGap[p] = out->relMaxAxisAngle[p] = out->relTMaxAxisAngle[p] =
		    out->relMinDistance[p] = out->relTMinDistance[p] = NAN;
	for (int k = 0; k < SS_MAX_PAIRS; ++k) {
		out->pairMinClearance[k] = HUGE_VAL;
		out->tPairMinClearance[k] = NAN;
		out->pairMinPart[k][0] = out->pairMinPart[k][1] = -1;
	}
}

/* The scenario's integrator instance (ssSimulate and ssSimulate_Check); NULL with the
 * refusal in diag. */
static void *createIntegrator(Sim *sim, const ssIntegratorVTable *iv, ssDiag *diag)
{
	const ssScenario *s = sim->s;
	const ssPluginUse *iu = &s->integrator;
	ssInstanceConfig icfg = {.structSize = sizeof icfg,
	                         .instanceName = iu->name,
	                         .copies = 1,
	                         .paramCount = iu->plugin->desc->paramCount,
	                         .real = (const double *const *)iu->real,
	                         .text = (const char *const *)iu->text,
	                         .tables = iu->tables,
	                         .given = iu->given,
	                         .bodyCount = s->bodyCount};
	char err[512] = "";
	void *integ = iv->create(&icfg, &sim->host, sim->size, err, sizeof err);
	if (!integ)
		ssDiag_Add(diag, SS_DIAG_ERROR, s->path, iu->loc.line, iu->loc.column, "integrator", "integrator '%s' refused: %s",
		           iu->plugin->desc->name, err[0] ? err : "create failed");
	return integ;
}

static void freeRun(Run *r)
{
	if (r->integ) r->iv->destroy(r->integ);
	if (r->clockReady) ssOutClock_Free(&r->clock);
	free(r->y);
	free(r->yTmp);
	free(r->yStart);
	free(r->prevPairs);
	free(r->deferred);
	free(r->deferredPoses);
	free(r->bps);
	freeColumns(&r->hist);
	destroySim(&r->sim);
}

/* Everything before the first step: the simulation and its plugins, the integrator, the
 * history's columns (handed to the recorder), the breakpoints, the output clock. 0, or -1
 * on a setup error (in diag; the run is freed). */
static int setupRun(Run *r, const ssScenario *s, const ssRunOptions *optIn, const ssRecorder *rec, ssRunOutcome *out,
                    ssDiag *diag)
{
	/* r->sim (33 KB, the first member) is cleared by setupSimLogged's first statement:
	 * clear only the rest here instead of clearing the simulation twice per run */
	_Static_assert(offsetof(Run, sim) == 0, "Run's clearing below assumes sim comes first");
	memset((char *)r + sizeof r->sim, 0, sizeof *r - sizeof r->sim);
	r->defaults = ssDefaultRunOptions();
	r->opt = optIn ? optIn : &r->defaults;
	r->s = s;
	r->rec = rec;
	r->out = out;
	initOutcome(out);
	Sim *sim = &r->sim;
	int setupRc = setupSimLogged(sim, s, r->opt, diag, NULL);
	sim->work = &out->work;
	if (setupRc != 0) {
		destroySim(sim);
		return -1;
	}
	const ssPluginUse *iu = &s->integrator;
	if (!iu->plugin || !iu->plugin->desc->integrator) {
		ssDiag_Add(diag, SS_DIAG_ERROR, s->path, iu->loc.line, iu->loc.column, "integrator",
		           "no integrator plugin is available (name one under 'integrator:', or install dopri5)");
		destroySim(sim);
		return -1;
	}
	r->iv = iu->plugin->desc->integrator;
	r->integ = createIntegrator(sim, r->iv, diag);
	if (!r->integ) {
		destroySim(sim);
		return -1;
	}
	if (s->hasStateAtol && wrapStateAtol(sim, &r->iv, &r->integ) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, s->path, iu->loc.line, iu->loc.column, "integrator.atol", "out of memory");
		freeRun(r);
		return -1;
	}
	if (rec && (rec->header || rec->row)) { /* a run without a recorder needs no column names */
		buildColumns(sim, &r->hist);
		if (rec->header) rec->header(rec->context, r->hist.columns, (const char *const *)r->hist.names);
	}

	r->y = calloc((size_t)sim->size, sizeof *r->y);
	r->yTmp = calloc((size_t)sim->size, sizeof *r->yTmp);
	r->yStart = calloc((size_t)sim->size, sizeof *r->yStart);
	r->nbp = collectBreakpoints(sim, s->tEnd, &r->bps, &r->lastMechanismBreakpoint);
	r->sys = (ssOdeSystem){.size = sim->size, .context = sim, .derivative = derivative};
	double dtOut = r->opt->outputStep > 0 ? r->opt->outputStep : s->outputStep;
	if (!(dtOut > 0)) dtOut = s->tEnd > 0 ? s->tEnd / 1000 : 1e-3;
	r->sampling = rec && rec->row;
	/* the scenario's extra output times apply on its own grid; a caller's output step (the
	 * Monte Carlo envelope grid) means that grid alone */
	r->clockReady = ssOutClock_Init(&r->clock, s, dtOut, !(r->opt->outputStep > 0)) == 0;
	/* the pairs' clearances at the step's start, middle and end and their anchors */
	int pairs = sim->pairCount > 0 ? sim->pairCount : 1;
	r->prevPairs = calloc((size_t)(4 * pairs), sizeof *r->prevPairs);
	if (!r->clockReady || !r->y || !r->yTmp || !r->yStart || !r->prevPairs) {
		ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, "time", "out of memory");
		freeRun(r);
		return -1;
	}
	r->midPairs = r->prevPairs + sim->pairCount;
	r->endPairs = r->midPairs + sim->pairCount;
	r->anchorPairs = r->endPairs + sim->pairCount;
	r->deferring = sim->skipping && gClearanceDeferral && sim->geom && sim->pairCount == 0;
	r->lastMechanismEvent = -1;
	r->maxSteps = r->opt->maxSteps != 0 ? r->opt->maxSteps : s->maxSteps > 0 ? s->maxSteps : SS_DEFAULT_MAX_STEPS;
	for (int q = 0; q < SS_MAX_REQUIREMENTS; ++q) r->distanceAt[q] = NAN;
	return 0;
}

/* The first point of the trajectory: the initial state, the integrator started, the events'
 * and clearance's values at t = 0, the outcome's extremes and the first history row. */
static void startTrajectory(Run *r)
{
	Sim *sim = &r->sim;
	ssRunOutcome *out = r->out;
	initialState(sim, r->y);
	separationPlanes(sim, r->y);
	sim->segmentEnd = HUGE_VAL;
	if (r->iv->start(r->integ, &r->sys, r->t, r->y) != 0) {
		r->failed = 1;
		if (!sim->failure[0]) snprintf(sim->failure, sizeof sim->failure, "integrator failed to start at t = 0 s");
	}
	if (!r->failed) {
		computeEvents(sim, r->t, r->y, sim->gPrev);
		if (sim->geom) trackClearance(sim, r->t, out);
		trackPairs(sim, r->t, out);
		trackUnwrap(sim, 1);
		trackExtremes(sim, r->t, out);
		trackAccelerations(sim, r->t, r->y, out);
		if (recordSample(sim, r->rec, &r->hist, r->t, r->y, sim->geom ? sim->clearance.distance : NAN) != 0)
			r->failed = 1;
	}
	r->lastRecorded = 0.0;
	r->prevClearance = sim->geom ? sim->clearance.distance : HUGE_VAL;
	if (sim->pairCount > 0) {
		keepPairs(sim, r->prevPairs);
		keepPairs(sim, r->anchorPairs);
	}
	r->anchorClearance = r->prevClearance;
	r->slack = 0;
	r->startKnown = 1;
}

/* Step: one integrator step towards the next breakpoint (or the end), checked: a failed
 * step, a non-finite state and the step limit fail the run with the reason. 0, or -1 when
 * the run failed. */
static int integrateStep(Run *r, Step *st)
{
	Sim *sim = &r->sim;
	const ssScenario *s = r->s;
	double tLimit = (r->ibp < r->nbp && r->bps[r->ibp] < s->tEnd) ? r->bps[r->ibp] : s->tEnd;
	const double tOld = r->t;
	sim->segmentEnd = tLimit < s->tEnd ? tLimit : HUGE_VAL;
	if (sim->skipping) memcpy(r->yStart, r->y, sizeof(double) * (size_t)sim->size);
	if (r->iv->step(r->integ, &r->sys, tLimit, &r->t, r->y) != 0) {
		r->failed = 1;
		if (!sim->failure[0] && !nameNonFinitePlugin(sim, tOld, tLimit, r->y, r->yTmp))
			snprintf(sim->failure, sizeof sim->failure,
			         "integrator step failed at t = %.9g s; every plugin returns finite values at that state, so "
			         "the step size likely underflowed (a stiff model: a very large stiffness or damping, a "
			         "tiny time constant)",
			         tOld);
		return -1;
	}
	const double t = r->t;
	sim->stepSerial++; /* a new dense output */
	sim->stepEnd = t;
	int bad = 0;
	for (int i = 0; i < sim->size; ++i) bad |= !isfinite(r->y[i]);
	if (bad) {
		r->failed = 1;
		/* the step's start, from the dense output, is the last finite state */
		double *yOld = calloc((size_t)sim->size, sizeof *yOld), *rates = calloc((size_t)sim->size, sizeof *rates);
		int named = 0;
		if (yOld && rates) {
			r->iv->interpolate(r->integ, tOld, yOld);
			int finite = 1;
			for (int i = 0; i < sim->size; ++i) finite &= isfinite(yOld[i]) != 0;
			if (finite) named = nameNonFinitePlugin(sim, tOld, t, yOld, rates);
		}
		free(yOld);
		free(rates);
		if (!named) snprintf(sim->failure, sizeof sim->failure, "state became non-finite at t = %.9g s", t);
		return -1;
	}
	++r->stepCount;
	if (r->opt->progress) {
		r->opt->progress->t = t;
		r->opt->progress->steps = r->stepCount;
	}
	if (r->maxSteps > 0 && r->stepCount >= r->maxSteps && t < s->tEnd) {
		r->failed = 1;
		snprintf(sim->failure, sizeof sim->failure,
		         "stopped after %ld integrator steps at t = %.9g s of %.9g s (mean step %.3g s): the step size "
		         "collapsed, likely a stiff model (a very large stiffness or damping, a tiny time constant) or "
		         "a step-size underflow; check those parameters or raise the limit (time.max_steps, run --max-steps)",
		         r->stepCount, t, s->tEnd, t / (double)r->stepCount);
		return -1;
	}
	if (sim->geom) r->out->work.steps++;
	/* every field before endC zero; endC is set with endClearance (a memset of the whole
	 * struct, its 96-byte query included, was a slow rep stos every step) */
	memset(st, 0, offsetof(Step, endC));
	st->tOld = tOld;
	st->tMid = 0.5 * (tOld + t);
	st->tSeg = t;
	st->lowerBound = -HUGE_VAL;
	st->fired = -1;
	st->tEvent = t;
	st->midClearance = st->endClearance = HUGE_VAL;
	return 0;
}

/* A deferred step is kept while the clearance's lower bound there is at least this fraction
 * of the last exact value (decideSkipping). paper_spring, one dispersed run, queries per run
 * by this fraction: 0.5: 412, 0.7: 362, 0.8: 358, 0.9: 404, 1 (no deferral): 645. */
#define DEFER_FRACTION 0.8

/* The Lagrange basis on the RATE_NODES points theta = 0, 1/4, .., 1 at theta: exactly 1 and 0
 * at a node (products and quotients of small integers). */
static void nodeWeights(double theta, double w[RATE_NODES])
{
	static const double denominator[RATE_NODES] = {24, -6, 4, -6, 24}; /* prod_{j != i} (i - j) */
	const double u = 4.0 * theta;
	for (int i = 0; i < RATE_NODES; ++i) {
		double p = 1;
		for (int j = 0; j < RATE_NODES; ++j)
			if (j != i) p *= u - (double)j;
		w[i] = p / denominator[i];
	}
}

/* The bodies' poses at theta of a step from its RATE_NODES poses (stepRateBound's layout),
 * bodyCount x POSE_SIZE into pose. */
static void posesAt(const double *poses, int bodyCount, double theta, double *pose)
{
	double w[RATE_NODES];
	nodeWeights(theta, w);
	const int n = bodyCount * POSE_SIZE;
	for (int i = 0; i < n; ++i) {
		double v = 0;
		for (int k = 0; k < RATE_NODES; ++k) v += w[k] * poses[k * n + i];
		pose[i] = v;
	}
}

/* Keeps the current step as deferred (Run.deferred[deferredCount], committed when the step is
 * accepted): its bound and its poses, the ends exact (the step's start state, as the previous
 * step's end query had it, and its end state, as the end query has it). The polynomial through
 * them must be the dense output: checked at theta = 1/8 to 1e-12 (absolute + relative), which
 * holds to round-off for a dense output of degree <= 4 (dopri5's, rk4's); anything else, or
 * no memory, and the step is not deferred. 1 when deferred. */
static int deferStep(Run *r, const Step *st)
{
	Sim *sim = &r->sim;
	const int n = sim->bodyCount * POSE_SIZE;
	const long stride = (long)RATE_NODES * n;
	if (SS_GROW(r->deferred, r->deferredCapacity, (long)r->deferredCount + 1, 64) != 0 ||
	    SS_GROW(r->deferredPoses, r->deferredPosesCapacity, ((long)r->deferredCount + 1) * stride, 64 * stride) != 0)
		return 0;
	double *poses = r->deferredPoses + (size_t)r->deferredCount * (size_t)stride;
	memcpy(poses, r->nodePoses, sizeof(double) * (size_t)stride);
	for (int b = 0; b < sim->bodyCount; ++b) {
		memcpy(poses + b * POSE_SIZE, r->yStart + BODY_STATES * b, POSE_SIZE * sizeof(double));
		memcpy(poses + (RATE_NODES - 1) * n + b * POSE_SIZE, r->y + BODY_STATES * b, POSE_SIZE * sizeof(double));
	}
	double pose[SS_MAX_BODIES * POSE_SIZE];
	posesAt(poses, sim->bodyCount, 0.125, pose);
	/* the dense output there, as stepRateBound interpolated it for this step (decideSkipping
	 * defers only a step it bounded) */
	for (int b = 0; b < sim->bodyCount; ++b)
		for (int i = 0; i < POSE_SIZE; ++i) {
			double dense = r->checkPoses[b * POSE_SIZE + i];
			if (!(fabs(pose[b * POSE_SIZE + i] - dense) <= 1e-12 * (1 + fabs(dense)))) return 0;
		}
	r->deferred[r->deferredCount] = (DeferredStep){.tOld = st->tOld,
	                                               .t = r->t,
	                                               .lowerBound = st->lowerBound,
	                                               .minBefore = r->out->minClearance,
	                                               .slackStart = r->slack};
	return 1;
}

/* An exact clearance value after the deferred steps since the anchor, slackAt what the rate
 * bound lets the clearance lose from the anchor to it: going back from it the clearance
 * rises no faster than the bound lets it fall, so each of those steps is at least exact -
 * (slackAt - its slackStart). A tighter bound leaves fewer of them to evaluate at the end. */
static void boundBackward(Run *r, double exact, double slackAt)
{
	for (int k = r->sinceAnchor; k < r->deferredCount; ++k) {
		DeferredStep *d = &r->deferred[k];
		d->lowerBound = fmax(d->lowerBound, exact - (slackAt - d->slackStart));
	}
}

/* Certified skipping: when the clearance's lower bound at the step's end (where it is lowest)
 * is positive and not below the minimum so far, no query of this step can find contact or a
 * new minimum: the step's queries are left out. A step with more than one output sample
 * keeps them (its samples interpolate the step's values). */
static void decideSkipping(Run *r, Step *st)
{
	Sim *sim = &r->sim;
	ssRunOutcome *out = r->out;
	if (!sim->skipping) return;
	const double t = r->t, tOld = st->tOld;
	int samplesIn = r->sampling ? ssOutClock_CountUpTo(&r->clock, fmin(t * (1 + 1e-15), r->s->tEnd)) : 0;
	/* the bound only where it can matter: the lower bound is at most the anchor less the
	 * slack, so without a chance of skipping or deferring the step needs none */
	const double ceiling = r->anchorClearance - r->slack;
	const int mayLeaveOut = ceiling > 0 && samplesIn <= 1 &&
	                        (ceiling >= out->minClearance || (r->deferring && ceiling >= DEFER_FRACTION * r->anchorClearance));
	double drop = mayLeaveOut ? stepRateBound(sim, r->iv, r->integ, tOld, t, r->yStart, r->yTmp,
	                                          r->deferring ? r->nodePoses : NULL, r->deferring ? r->checkPoses : NULL) *
	                                        (t - tOld)
	                          : HUGE_VAL;
	st->lowerBound = r->anchorClearance - r->slack - drop;
	st->drop = drop;
	int apart = st->lowerBound > 0 && samplesIn <= 1; /* no contact, no crossing, no grazing */
	st->skip = apart && st->lowerBound >= out->minClearance;
	/* a step that could hold a new minimum is deferred while the bound has lost at most
	 * 1 - DEFER_FRACTION of the last exact value: past that, an exact query (a new anchor)
	 * costs less than the deferred steps' evaluations at the run's end it saves */
	if (!st->skip && apart && r->deferring && st->lowerBound >= DEFER_FRACTION * r->anchorClearance &&
	    deferStep(r, st))
		st->skip = st->deferred = 1;
	/* and no pair can reach a new minimum of its own: each pair's clearance falls no faster
	 * than the bound on all pairs */
	for (int k = 0; st->skip && k < sim->pairCount; ++k)
		st->skip = r->anchorPairs[k].distance - r->slack - drop >= out->pairMinClearance[k];
	if (st->skip) {
		r->slack += drop;
		out->work.skippedSteps++;
		out->work.deferredSteps += st->deferred;
	} else if (!r->startKnown) { /* the exact start value, as the previous step would have had it */
		computeBodies(sim, tOld, r->yStart);
		queryContacts(sim);
		r->prevClearance = sim->clearance.distance;
		boundBackward(r, r->prevClearance, r->slack);
		keepPairs(sim, r->prevPairs);
		if (sim->clearanceEvent >= 0) sim->gPrev[sim->clearanceEvent] = r->prevClearance;
		r->startKnown = 1;
	}
}

/* One clearance probe at mid-step: finds a local minimum inside the step and a grazing
 * contact whose both step ends are clear. */
static void probeMidStep(Run *r, Step *st)
{
	Sim *sim = &r->sim;
	if (!sim->geom || st->skip) return;
	st->midClearance = clearanceAt(sim, r->iv, r->integ, st->tMid, r->yTmp);
	st->haveMid = 1;
	keepPairs(sim, r->midPairs);
}

/* The clearance at the step's end, queried unless the event values already hold it. */
static void ensureEndClearance(Run *r, Step *st)
{
	if (st->endClearance != HUGE_VAL) return;
	Sim *sim = &r->sim;
	st->endClearance = clearanceAt(sim, r->iv, r->integ, r->t, r->yTmp);
	st->endC = sim->clearance;
	keepPairs(sim, r->endPairs);
}

/* Locate events: the earliest crossing in (tOld, t] of any event (plugin events, the
 * clearance's zero), located on the dense output; sets st->fired, tEvent, gAfter, tSeg. */
static void locateStepEvents(Run *r, Step *st)
{
	Sim *sim = &r->sim;
	const double t = r->t;
	if (sim->eventCount > 0) {
		sim->suppressClearance = st->skip;
		computeEvents(sim, t, r->y, sim->g);
		sim->suppressClearance = 0;
		if (st->skip && sim->clearanceEvent >= 0) sim->g[sim->clearanceEvent] = st->lowerBound; /* > 0: no crossing */
		if (sim->geom && !st->skip) {
			st->endC = sim->clearance;
			keepPairs(sim, r->endPairs);
			st->endClearance = st->endC.distance;
		}
		for (int i = 0; i < sim->eventCount; ++i) {
			int s0 = sgn(sim->gPrev[i]), s1 = sgn(sim->g[i]);
			double tb = t, gb = sim->g[i];
			if (i == sim->clearanceEvent && s0 > 0 && s1 > 0 && st->midClearance <= 0) {
				tb = st->tMid; /* grazing: in and out within the step */
				gb = st->midClearance;
				s1 = sgn(gb);
			}
			if (s0 == 0 || s0 == s1) continue;
			double ga;
			double te = locateEvent(sim, r->iv, r->integ, i, st->tOld, sim->gPrev[i], tb, gb, r->yTmp, &ga);
			/* the side it crossed to, never exactly 0 (a 0 would hide the next crossing) */
			if (ga == 0.0) ga = -s0 * DBL_MIN;
			if (st->fired < 0 || te < st->tEvent) {
				st->fired = i;
				st->tEvent = te;
				st->gAfter = ga;
			}
		}
	}
	st->tSeg = st->fired >= 0 ? st->tEvent : t;
}

/* The clearance along a step: on the integrator's dense output of the last step, or (poses
 * set) on a deferred step's stored poses. */
typedef struct ClearanceCurve {
	Sim *sim;
	const ssIntegratorVTable *iv;
	void *integ;
	double *yTmp;
	const double *poses; /* a deferred step's (DeferredStep), or NULL: the dense output */
	double tOld, t;      /* the deferred step */
} ClearanceCurve;

/* The clearance at tq on the curve; leaves sim->clearance set. On stored poses the bodies'
 * positions and attitudes are set as computeKinematics sets them from a state. */
static double curveAt(const ClearanceCurve *cv, double tq)
{
	Sim *sim = cv->sim;
	if (!cv->poses) return clearanceAt(sim, cv->iv, cv->integ, tq, cv->yTmp);
	double pose[SS_MAX_BODIES * POSE_SIZE];
	posesAt(cv->poses, sim->bodyCount, (tq - cv->tOld) / (cv->t - cv->tOld), pose);
	for (int b = 0; b < sim->bodyCount; ++b) setBodyPose(&sim->bodies[b], pose + b * POSE_SIZE);
	queryContacts(sim);
	return sim->clearance.distance;
}

/* Whether the parabola through a step's start, middle and end clearances dips below the
 * minimum so far: only then is its minimum searched (a flat clearance, a nozzle sliding
 * coaxially, must not trigger 80 queries). */
static int parabolaDipsBelow(double f0, double fm, double f1, double minSoFar)
{
	double curv = f0 - 2 * fm + f1;
	double vertex = curv > 0 ? fm - (f1 - f0) * (f1 - f0) / (16 * curv) : fm;
	return vertex < minSoFar - 1e-12 * (1 + fabs(minSoFar));
}

/* Golden section for the least clearance on the curve in [a, b] to 1e-10 s; returns its time
 * with sim->clearance the query there. */
static double goldenMinimum(const ClearanceCurve *cv, double a, double b)
{
	double gr = 0.5 * (sqrt(5.0) - 1.0);
	double c = b - gr * (b - a), d = a + gr * (b - a);
	double fc = curveAt(cv, c), fd = curveAt(cv, d);
	for (int it = 0; it < 80 && (b - a) > 1e-10; ++it) {
		if (fc < fd) {
			b = d;
			d = c;
			fd = fc;
			c = b - gr * (b - a);
			fc = curveAt(cv, c);
		} else {
			a = c;
			c = d;
			fc = fd;
			d = a + gr * (b - a);
			fd = curveAt(cv, d);
		}
	}
	curveAt(cv, 0.5 * (a + b));
	return 0.5 * (a + b);
}

/* Clearance search: the minimum clearance inside the step, overall and per pair. A golden
 * section on the dense output, only when the midpoint probe shows a local minimum inside
 * (each query costs microseconds). */
static void searchClearanceMinimum(Run *r, Step *st)
{
	Sim *sim = &r->sim;
	ssRunOutcome *out = r->out;
	const ssIntegratorVTable *iv = r->iv;
	void *integ = r->integ;
	int searchMin = 0;
	if (sim->geom && st->haveMid && st->fired < 0 && st->midClearance < fmin(r->prevClearance, st->endClearance)) {
		ensureEndClearance(r, st);
		searchMin = parabolaDipsBelow(r->prevClearance, st->midClearance, st->endClearance, out->minClearance);
	}
	if (searchMin) {
		ClearanceCurve cv = {.sim = sim, .iv = iv, .integ = integ, .yTmp = r->yTmp};
		double tm = goldenMinimum(&cv, st->tOld, st->tSeg);
		trackClearance(sim, tm, out);
		trackPairs(sim, tm, out);
	}
	if (sim->pairCount > 0 && st->haveMid && st->fired < 0) {
		ensureEndClearance(r, st);
		trackPairsOf(sim, r->midPairs, st->tMid, out);
		stepPairMinima(sim, iv, integ, st->tOld, r->t, r->prevPairs, r->midPairs, r->endPairs, r->yTmp, out);
	}
}

/* The relative distance at the times min_distance requirements ask for, inside the step. */
static void requirementDistances(Run *r, const Step *st)
{
	Sim *sim = &r->sim;
	const ssScenario *s = r->s;
	for (int q = 0; q < s->requirementCount && q < SS_MAX_REQUIREMENTS; ++q) {
		const ssRequirement *req = &s->requirements[q];
		if (req->kind != SS_REQ_MIN_DISTANCE || !(req->at > st->tOld && req->at <= st->tSeg) || sim->bodyCount < 2)
			continue;
		r->iv->interpolate(r->integ, req->at, r->yTmp);
		computeBodies(sim, req->at, r->yTmp);
		Relative rm;
		relativeMotion(sim, &rm);
		r->distanceAt[q] = rm.distance;
	}
}

/* The clearance at output sample ts (in a skipped step: the query recordSample would make, on
 * the same state), searched to tol (ssGeometry_SetSearchTolerance; 0: exact): the value is
 * attained and at most tol above the exact one. In a skipped step it also bounds the
 * deferred steps since the last anchor from it backwards (boundBackward), a deferred step
 * itself on both sides, from value - tol. (As a new anchor for the steps after it, it cost
 * more than it saved on paper_spring: every step deferred, 10522 evaluated at the end in 48
 * runs instead of 3375.) */
static double sampleClearance(Run *r, Step *st, double ts, double tol)
{
	Sim *sim = &r->sim;
	computeBodies(sim, ts, r->yTmp);
	ssClearance keep = sim->clearance;
	ssGeometry_SetSearchTolerance(sim->geom, tol);
	queryContacts(sim);
	ssGeometry_SetSearchTolerance(sim->geom, 0);
	sim->work->sampleQueries++;
	const double c = sim->clearance.distance;
	sim->clearance = keep;
	if (!st->skip) return c;
	const double low = c - tol;
	const double h = r->t - st->tOld;
	const double before = h > 0 ? st->drop * (ts - st->tOld) / h : 0, after = h > 0 ? st->drop * (r->t - ts) / h : 0;
	boundBackward(r, low, r->slack - after); /* r->slack holds the whole step's drop */
	if (st->deferred) {
		DeferredStep *d = &r->deferred[r->deferredCount]; /* committed when the step is accepted */
		d->lowerBound = fmax(d->lowerBound, low - fmax(before, after));
	}
	return c;
}

/* Emit samples: the history rows up to the end of this (possibly truncated) step. Their
 * clearance: for a recorder with a clearance tolerance (the Monte Carlo envelope, 101
 * samples a run; history.csv, thousands) a query certified to it; else the quadratic through
 * the step's start, middle and end values, a query in a skipped step. The
 * minimum and the first contact are located on the dense output, not from these samples.
 * 0, or -1 when the recorder or an evaluation failed. */
static int emitSamples(Run *r, Step *st)
{
	Sim *sim = &r->sim;
	const double t = r->t, tOld = st->tOld;
	/* a recorder that states its clearance tolerance gets a query certified to it at every
	 * sample (the quadratic is off by up to 8.3e-5 m where the nearest feature changes inside
	 * a step: test_envelope_clearance.c); a recorder asking 0 the quadratic in queried steps,
	 * an exact query in skipped ones; with pairs recordSample queries every sample exactly */
	const double tol = gSampleClearance == SS_SAMPLE_CLEARANCE_EXACT || !r->rec ? 0 : fmax(0, r->rec->clearanceTolerance);
	const int tolerant = tol > 0 || gSampleClearance == SS_SAMPLE_CLEARANCE_EXACT;
	int interpClearance = !tolerant && sim->geom && st->haveMid && st->fired < 0 && r->sampling;
	int searchClearance = sim->geom && sim->pairCount == 0 && (st->skip || tolerant);
	if (interpClearance) ensureEndClearance(r, st);
	while (r->sampling) {
		double ts = ssOutClock_Peek(&r->clock);
		if (ts > st->tSeg * (1 + 1e-15) || ts > r->s->tEnd) break;
		if (ts > st->tSeg) ts = st->tSeg;
		r->iv->interpolate(r->integ, ts, r->yTmp);
		double cl = NAN;
		if (interpClearance && t > tOld) {
			double u = (ts - tOld) / (t - tOld); /* Lagrange basis on 0, 1/2, 1 */
			cl = r->prevClearance * 2 * (u - 0.5) * (u - 1) - st->midClearance * 4 * u * (u - 1) +
			     st->endClearance * 2 * u * (u - 0.5);
		} else if (searchClearance) {
			cl = sampleClearance(r, st, ts, tol);
		}
		if (recordSample(sim, r->rec, &r->hist, ts, r->yTmp, cl) != 0) {
			r->failed = 1;
			return -1;
		}
		r->lastRecorded = ts;
		ssOutClock_Advance(&r->clock);
	}
	return 0;
}

/* The first contact (the clearance event crossed from clear to touching at r->t): its time,
 * point, closing speed and energy into the outcome; a `stop` contact mode ends the run. */
static void recordFirstContact(Run *r, const Step *st)
{
	Sim *sim = &r->sim;
	ssRunOutcome *out = r->out;
	const double t = r->t;
	r->contactSeen = 1;
	/* The normal and point of first contact from a state just before it: at the touching state
	 * the nearest points coincide and an overlap's normal is the direction of a depth search at
	 * depth ~0, so either is arbitrary there (a tilted cylinder edge on a tube's end face gave a
	 * normal 30 deg off the face's). Back along the dense output from t, a step growing 4-fold,
	 * to a clearance of at least 1e-9 m (the nearest points' round-off is then far below it);
	 * never before the step's start. */
	ssClearance apart = sim->clearance;
	int haveApart = 0;
	for (double dt = 1e-12; dt < 1.0 && t - dt > st->tOld; dt *= 4.0) {
		if (clearanceAt(sim, r->iv, r->integ, t - dt, r->yTmp) >= 1e-9) {
			apart = sim->clearance;
			haveApart = 1;
			break;
		}
	}
	computeBodies(sim, t, r->y);
	computeEvents(sim, t, r->y, sim->gScratch);
	if (haveApart && apart.bodyA == sim->clearance.bodyA && apart.bodyB == sim->clearance.bodyB) {
		memcpy(sim->clearance.normal, apart.normal, sizeof apart.normal);
		memcpy(sim->clearance.pointA, apart.pointA, sizeof apart.pointA);
		memcpy(sim->clearance.pointB, apart.pointB, sizeof apart.pointB);
	}
	const ssClearance *c = &sim->clearance;
	out->contact = 1;
	out->tContact = t;
	double vA[3], vB[3], rA[3], rB[3], vn = 0;
	const ssBodyState *A = &sim->bodies[c->bodyA], *B = &sim->bodies[c->bodyB];
	for (int k = 0; k < 3; ++k) {
		out->contactPoint[k] = 0.5 * (c->pointA[k] + c->pointB[k]);
		rA[k] = out->contactPoint[k] - A->position[k];
		rB[k] = out->contactPoint[k] - B->position[k];
	}
	double rAB[3], rBB[3];
	ssBody_ToBody(A, rA, rAB);
	ssBody_ToBody(B, rB, rBB);
	ssBody_PointVelocity(A, rAB, vA);
	ssBody_PointVelocity(B, rBB, vB);
	for (int k = 0; k < 3; ++k) vn += (vB[k] - vA[k]) * c->normal[k];
	/* closing speed: the clearance just crossed zero downwards, so the bodies approach along
	 * the normal (its sign is taken off: the apart-side normal is missing when the step
	 * started already within 1e-9 m) */
	out->contactNormalVelocity = fabs(vn);
	double mu = A->mass * B->mass / (A->mass + B->mass);
	out->contactEnergy = 0.5 * mu * vn * vn;
	if (r->s->contactMode == SS_CONTACT_STOP) r->stopped = 1;
}

/* Hands plugin event e (a global event index) to the instance that owns it. */
static void firePluginEvent(Run *r, int e)
{
	Sim *sim = &r->sim;
	for (int i = 0; i < sim->instanceCount; ++i) {
		Instance *in = &sim->inst[i];
		if (e < in->eventOffset || e >= in->eventOffset + in->info.eventCount) continue;
		if (in->isMechanism) r->lastMechanismEvent = r->t;
		if (in->vt->onEvent) {
			ssEvalContext ctx;
			fillContext(sim, in, &ctx, r->t, r->y, NULL, NULL);
			if (in->vt->onEvent(in->handle, e - in->eventOffset, &ctx) == SS_EVENT_STOP) r->stopped = 1;
			sim->lastEvalValid = 0; /* the plugin's state may have changed, */
			sim->lastEvalUncopied = 0; /* (so an uncopied evaluation would not have served) */
			sim->massValid = 0;     /* and with it its mass changes */
		}
	}
}

/* The plugin event that fired, then those that crossed together with it (the hinges of a
 * symmetric fairing reaching their limits at once, two joints released at one t_release):
 * the search keeps only the earliest, and at the restart the others' g would already be 0
 * or across, so they would never fire. Each plugin event whose sign at t differs from the
 * step start's (sim->gPrev still holds those) fires here too, in index order; sim->gScratch
 * is left with the step start's values. */
static void firePluginEvents(Run *r, int fired)
{
	Sim *sim = &r->sim;
	firePluginEvent(r, fired);
	computeEvents(sim, r->t, r->y, sim->g);
	memcpy(sim->gScratch, sim->gPrev, sizeof(double) * (size_t)sim->eventCount);
	for (int e = 0; e < sim->eventCount; ++e) {
		int s0 = sgn(sim->gScratch[e]);
		if (e == fired || e == sim->clearanceEvent || s0 == 0 || sgn(sim->g[e]) == s0) continue;
		firePluginEvent(r, e);
	}
}

/* Handle event: the run moves to the event's time, the outcome is tracked there, the event
 * is handled (first contact, or the plugins' onEvent), and the integrator restarts from the
 * new state with the events' values taken afresh. */
static void handleEvent(Run *r, const Step *st)
{
	Sim *sim = &r->sim;
	ssRunOutcome *out = r->out;
	const int fired = st->fired;
	r->t = st->tEvent;
	const double t = r->t;
	r->iv->interpolate(r->integ, t, r->y);
	computeBodies(sim, t, r->y);
	trackExtremes(sim, t, out);
	trackAccelerations(sim, t, r->y, out);
	if (fired == sim->clearanceEvent) {
		if (!r->contactSeen && st->gAfter < 0) recordFirstContact(r, st); /* closing: from clear to touching */
	} else {
		firePluginEvents(r, fired);
	}
	/* Restart */
	computeEvents(sim, t, r->y, sim->gPrev);
	if (fired != sim->clearanceEvent)
		for (int e = 0; e < sim->eventCount; ++e) /* a simultaneous one exactly at 0: on its new side */
			if (e != sim->clearanceEvent && sim->gPrev[e] == 0.0 && sgn(sim->gScratch[e]) != 0)
				sim->gPrev[e] = -sgn(sim->gScratch[e]) * DBL_MIN;
	if (sim->geom) {
		r->prevClearance = sim->clearance.distance;
		trackClearance(sim, t, out);
		trackPairs(sim, t, out);
		keepPairs(sim, r->prevPairs);
		keepPairs(sim, r->anchorPairs);
		if (st->skip) boundBackward(r, r->prevClearance, r->slack); /* the slack of the whole step */
		r->anchorClearance = r->prevClearance;
		r->slack = 0;
		r->sinceAnchor = r->deferredCount;
		r->startKnown = 1;
	}
	sim->gPrev[fired] = st->gAfter; /* the side it crossed to, so it does not fire again at once */
	sim->segmentEnd = HUGE_VAL;
	if (!r->stopped && r->iv->start(r->integ, &r->sys, t, r->y) != 0) {
		r->failed = 1;
		snprintf(sim->failure, sizeof sim->failure, "integrator failed to restart at t = %.9g s", t);
	}
}

/* A step without an event: its end becomes the next step's start (events' values, the
 * clearance and its skipping anchor), the outcome is tracked there, and the integrator
 * restarts when the step reached a breakpoint. */
static void acceptStep(Run *r, Step *st)
{
	Sim *sim = &r->sim;
	ssRunOutcome *out = r->out;
	const double t = r->t;
	if (sim->eventCount > 0) memcpy(sim->gPrev, sim->g, sizeof(double) * (size_t)sim->eventCount);
	if (sim->geom && st->skip) {
		r->startKnown = 0; /* the next step starts from the bound */
		r->deferredCount += st->deferred; /* (a step ended by an event is not: its end is queried) */
	} else if (sim->geom) {
		ensureEndClearance(r, st);
		trackClearanceOf(sim, &st->endC, t, out);
		trackPairsOf(sim, r->endPairs, t, out);
		if (sim->pairCount > 0) {
			memcpy(r->prevPairs, r->endPairs, sizeof *r->prevPairs * (size_t)sim->pairCount);
			memcpy(r->anchorPairs, r->endPairs, sizeof *r->prevPairs * (size_t)sim->pairCount);
		}
		r->prevClearance = st->endClearance;
		r->anchorClearance = st->endClearance;
		r->slack = 0;
		r->sinceAnchor = r->deferredCount;
	}
	if (gOutcomeTracking) { /* the bodies at the step's end are for the tracking only */
		int atDenseEnd = stepEndBodies(sim, t, r->y);
		trackExtremesAt(sim, t, out, atDenseEnd);
		trackAccelerations(sim, t, r->y, out);
	}
	if (r->ibp < r->nbp && t >= r->bps[r->ibp]) { /* Restart at the breakpoint */
		while (r->ibp < r->nbp && r->bps[r->ibp] <= t) r->ibp++;
		sim->segmentEnd = HUGE_VAL;
		if (r->iv->start(r->integ, &r->sys, t, r->y) != 0) {
			r->failed = 1;
			snprintf(sim->failure, sizeof sim->failure, "integrator failed to restart at t = %.9g s", t);
		}
	}
}

/* A minimum candidate of a deferred step, met after the later steps: the run without
 * skipping meets the steps in time order and keeps the first of equal values. */
static void takeEarlierMinimum(Sim *sim, const ssClearance *c, double t, ssRunOutcome *out)
{
	if (c->distance == out->minClearance && t < out->tMinClearance) out->minClearance = HUGE_VAL;
	trackClearanceOf(sim, c, t, out);
}

/* The deferred steps whose lower bound is not above the run's minimum, evaluated in time
 * order on their stored poses as searchClearanceMinimum and acceptStep evaluate a step: the
 * middle and end values, the start value when the middle is below the end, the search when
 * the parabola dips below the minimum before the step (the least of the minimum at the time
 * it was deferred and of what the deferred steps before it found). The others cannot hold a
 * value at or below the minimum. No pair clearances (Run.deferring). */
static void resolveDeferredSteps(Run *r)
{
	Sim *sim = &r->sim;
	ssRunOutcome *out = r->out;
	const size_t stride = (size_t)RATE_NODES * (size_t)sim->bodyCount * POSE_SIZE;
	double found = HUGE_VAL, lastEnd = HUGE_VAL;
	int last = -2;
	for (int j = 0; j < r->deferredCount; ++j) {
		const DeferredStep *d = &r->deferred[j];
		if (d->lowerBound > out->minClearance) continue;
		out->work.resolvedSteps++;
		ClearanceCurve cv = {.sim = sim, .poses = r->deferredPoses + (size_t)j * stride, .tOld = d->tOld, .t = d->t};
		double fm = curveAt(&cv, 0.5 * (d->tOld + d->t));
		double f1 = curveAt(&cv, d->t);
		ssClearance endC = sim->clearance;
		if (fm < f1) {
			double f0 = last == j - 1 && r->deferred[last].t == d->tOld ? lastEnd : curveAt(&cv, d->tOld);
			if (fm < f0 && parabolaDipsBelow(f0, fm, f1, fmin(d->minBefore, found))) {
				double tm = goldenMinimum(&cv, d->tOld, d->t);
				found = fmin(found, sim->clearance.distance);
				takeEarlierMinimum(sim, &sim->clearance, tm, out);
			}
		}
		found = fmin(found, f1);
		takeEarlierMinimum(sim, &endC, d->t, out);
		last = j;
		lastEnd = f1;
	}
}

/* The run's end: the deferred steps' minimum, the final history row, the final state and
 * relative motion, the separation time, the requirements. */
static void finishRun(Run *r)
{
	Sim *sim = &r->sim;
	const ssScenario *s = r->s;
	ssRunOutcome *out = r->out;
	const double t = r->t;
	if (r->deferredCount > 0) resolveDeferredSteps(r);
	/* the final state is always in the history, even when the run stopped early */
	if (!r->failed && t > r->lastRecorded) {
		if (recordSample(sim, r->rec, &r->hist, t, r->y, NAN) != 0) r->failed = 1;
	}
	out->tFinal = t;
	out->bodyCount = sim->bodyCount;
	out->status = r->failed ? SS_RUN_FAILED : SS_RUN_OK;
	if (r->failed) snprintf(out->message, sizeof out->message, "%s", sim->failure[0] ? sim->failure : "run failed");
	computeBodies(sim, t, r->y);
	trackExtremes(sim, t, out); /* the final state (already tracked unless the run failed) */
	for (int b = 0; b < sim->bodyCount; ++b) {
		out->phiUnwrapped[b] = sim->unwrapped[b][0];
		out->psiUnwrapped[b] = sim->unwrapped[b][1];
	}
	for (int b = 0; b < sim->bodyCount; ++b) {
		const ssBodyState *bs = &sim->bodies[b];
		ssBodyFinal *f = &out->final[b];
		memcpy(f->position, bs->position, sizeof f->position);
		ssDcm_ToEuler(bs->dcm, f->euler);
		memcpy(f->velocity, bs->velocity, sizeof f->velocity);
		memcpy(f->rate, bs->rate, sizeof f->rate);
	}
	if (sim->bodyCount >= 2) {
		Relative rel;
		relativeMotion(sim, &rel);
		out->finalDistance = rel.distance;
		out->finalRelSpeed = rel.speed;
		out->finalAxialVelocity = rel.axialVelocity;
		out->finalGap = rel.gap;
		out->relPairCount = s->relPairCount;
		for (int p = 1; p < s->relPairCount; ++p) {
			relativeMotionOf(sim, p, &rel);
			out->relFinalDistance[p] = rel.distance;
			out->relFinalSpeed[p] = rel.speed;
			out->relFinalAxialVelocity[p] = rel.axialVelocity;
			out->relFinalGap[p] = rel.gap;
		}
	}
	out->pairCount = sim->pairCount;
	/* the end of the mechanisms' action: their last event or last breakpoint reached */
	out->separationTime = r->lastMechanismEvent;
	if (r->lastMechanismBreakpoint <= t && r->lastMechanismBreakpoint > out->separationTime)
		out->separationTime = r->lastMechanismBreakpoint;
	out->hasGeometry = sim->geom != NULL;
	if (!sim->geom) out->minClearance = 0;
	if (sim->geom) {
		ssGeometryStats gs;
		ssGeometry_Stats(sim->geom, &gs);
		out->work.cappedSearches = gs.searchCapped;
	}
	r->iv->stats(r->integ, &out->stats);
	evaluateRequirements(s, out, r->distanceAt);
}

int ssSimulate(const ssScenario *s, const ssRunOptions *opt, const ssRecorder *rec, ssRunOutcome *out, ssDiag *diag)
{
	Run *r = malloc(sizeof *r);
	if (!r) {
		memset(out, 0, sizeof *out);
		ssDiag_Add(diag, SS_DIAG_ERROR, s->path, 0, 0, "run", "out of memory");
		return -1;
	}
	if (setupRun(r, s, opt, rec, out, diag) != 0) {
		free(r);
		return -1;
	}
	startTrajectory(r);
	while (!r->failed && !r->stopped && r->t < s->tEnd) {
		Step st;
		if (integrateStep(r, &st) != 0) break; /* step */
		decideSkipping(r, &st);
		probeMidStep(r, &st);
		locateStepEvents(r, &st);              /* locate events */
		searchClearanceMinimum(r, &st);        /* clearance search */
		requirementDistances(r, &st);
		stepExtremes(&r->sim, r->iv, r->integ, st.tOld, st.tSeg, r->yTmp, out); /* outcome tracking */
		if (emitSamples(r, &st) != 0) break;   /* emit samples */
		if (st.fired >= 0)
			handleEvent(r, &st);               /* handle event, restart */
		else
			acceptStep(r, &st);                /* restart at a breakpoint */
	}
	finishRun(r);
	freeRun(r);
	free(r);
	return 0;
}

int ssSimulate_Prepare(const ssScenario *s, ssDiag *diag)
{
	int hasGeometry = 0;
	for (int b = 0; b < s->bodyCount; ++b) hasGeometry |= s->bodies[b].partCount > 0;
	if (!hasGeometry) return 0;
	return ssShapes_OfScenario(s, diag) ? 0 : -1;
}

/* ---------------- validate: everything up to the first step ---------------- */

int ssSimulate_Check(const ssScenario *s, ssSetupCheck *chk, ssDiag *diag)
{
	memset(chk, 0, sizeof *chk);
	ssRunOptions opt = ssDefaultRunOptions();
	opt.quiet = 1;
	Sim sim;
	int rc = setupSimLogged(&sim, s, &opt, diag, diag);
	ssClearanceWork work; /* the query counters a run keeps in its outcome */
	memset(&work, 0, sizeof work);
	sim.work = &work;
	if (rc == 0) {
		const ssPluginUse *iu = &s->integrator;
		if (iu->plugin && iu->plugin->desc->integrator) {
			const ssIntegratorVTable *iv = iu->plugin->desc->integrator;
			void *integ = createIntegrator(&sim, iv, diag);
			if (!integ)
				rc = -1;
			else
				iv->destroy(integ);
		}
		History hist;
		memset(&hist, 0, sizeof hist);
		buildColumns(&sim, &hist);
		chk->columns = hist.columns;
		freeColumns(&hist);
		if (sim.geom) {
			double *y = calloc((size_t)(sim.size > 0 ? sim.size : 1), sizeof *y);
			if (y) {
				initialState(&sim, y);
				computeBodies(&sim, 0.0, y);
				queryContacts(&sim);
				chk->hasGeometry = 1;
				chk->initial = sim.clearance;
				free(y);
			}
		}
	}
	destroySim(&sim);
	return rc;
}
