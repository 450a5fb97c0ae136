/*
 * One simulation run: builds the state vector from a scenario, instantiates its plugins,
 * integrates the bodies' 6-DOF motion with the scenario's integrator, steps onto every
 * breakpoint, locates events (plugin events, first contact) with dense output, records the
 * history and returns the run's outcome.
 */
#ifndef SS_SIM_H
#define SS_SIM_H

#include "scenario/scenario.h"

#define SS_MAX_BODIES 32 /* the run state is sized by it; issue 15 asks for at least 16 */
#define SS_MAX_REQUIREMENTS 32

/** Final state of one body: the 12 reported states. */
typedef struct ssBodyFinal {
	double position[3]; /**< m, E */
	double euler[3];    /**< phi, theta, psi (3-2-1), rad; phi and psi wrapped to (-pi, pi] */
	double velocity[3]; /**< u, v, w in B, m/s */
	double rate[3];     /**< p, q, r in B, rad/s */
} ssBodyFinal;

typedef enum ssRunStatus {
	SS_RUN_OK = 0,
	SS_RUN_FAILED = 1,   /**< non-finite state, integrator failure, plugin failure */
} ssRunStatus;

/** Clearance work of one run (benchmarks, tests): queries by purpose, certified skips. */
typedef struct ssClearanceWork {
	long queries;        /**< all clearance queries of the run */
	long forceQueries;   /**< of them: in the equations of motion (contact mode force) */
	long sampleQueries;  /**< of them: for output samples only (history, envelope) */
	long steps;          /**< integrator steps of a run with geometry */
	long skippedSteps;   /**< steps whose queries the clearance rate bound made unnecessary */
	long deferredSteps;  /**< of them: deferred (could hold a new minimum, not a contact) */
	long resolvedSteps;  /**< of those: evaluated at the run's end (the minimum could be in them) */
	double querySeconds; /**< s of wall time in queries (only with ssSim_SetProfiling(1)) */
	double sampleSeconds;/**< s in output sampling, recorder included (only when profiling) */
	long cappedSearches; /**< clearance 1-D searches stopped at their budget (docs/contact.md):
	                          their values are not certified exact */
} ssClearanceWork;

typedef struct ssRunOutcome {
	ssRunStatus status;
	char message[512];          /**< why it failed (names the time) */
	double tFinal;              /**< s */
	int bodyCount;
	ssBodyFinal final[SS_MAX_BODIES];
	double maxTipoff[SS_MAX_BODIES];     /**< rad/s, eq 29, over the steps and their dense output */
	double tMaxTipoff[SS_MAX_BODIES];
	double maxConing[SS_MAX_BODIES];     /**< rad, eq 30, over the times the body spins; NaN when it never did */
	double tMaxConing[SS_MAX_BODIES];    /**< s; NaN with maxConing */
	/** m/s^2, s: largest lateral CG acceleration sqrt(ay^2 + az^2) (body axes) and rad/s^2, s:
	 *  largest angular acceleration magnitude, at the integrator's step points (every step end,
	 *  event and breakpoint, so inside every force pulse; one derivative evaluation a step);
	 *  NaN when not evaluated (the run failed at its start) */
	double maxLateralAcc[SS_MAX_BODIES], tMaxLateralAcc[SS_MAX_BODIES];
	double maxAngularAcc[SS_MAX_BODIES], tMaxAngularAcc[SS_MAX_BODIES];
	/** rad: the final roll and yaw angles (3-2-1) followed through the run without the +-pi
	 *  wrap (a spinning stage turns many times). Extremes and these are tracked on the
	 *  integrator's steps and their dense output, never on the output samples, so the outcome
	 *  does not depend on the output step. */
	double phiUnwrapped[SS_MAX_BODIES];
	double psiUnwrapped[SS_MAX_BODIES];
	double finalDistance;       /**< m, |r_B - r_A| at the end */
	double finalRelSpeed;       /**< m/s, |v_B - v_A| (E) at the end */
	double finalAxialVelocity;  /**< m/s, relative velocity along A's x axis at the end */
	double separationTime;      /**< s: first time the relative axial velocity levels (no more mechanism force), -1 if none */
	/* clearance and contact (hasGeometry == 0: none of these are meaningful) */
	int hasGeometry;
	double minClearance;        /**< m, signed */
	double tMinClearance;       /**< s */
	char minPartA[64], minPartB[64];
	double nearestA[3], nearestB[3]; /**< m, E, at the minimum */
	int contact;                /**< 1 when the stages touched */
	double tContact;            /**< s, located to 1e-9 s */
	double contactPoint[3];     /**< m, E */
	double contactNormalVelocity; /**< m/s, closing speed along the normal */
	double contactEnergy;       /**< J, 0.5 mu vn^2 */
	/** per body pair (ssScenario.clearancePairs, issue 15): each pair's own minimum clearance
	 *  (m, signed), its time (s) and the parts (indices in each body) that reached it, tracked
	 *  as the overall minimum is (step points, mid-step probes, golden section on the dense
	 *  output); pairCount 0 when the scenario has fewer than two such pairs */
	int pairCount;
	double pairMinClearance[SS_MAX_PAIRS];
	double tPairMinClearance[SS_MAX_PAIRS];
	int pairMinPart[SS_MAX_PAIRS][2];
	/** the relative pairs after the first (ssScenario.relPairs[1..]): final |r_B - r_A| (m),
	 *  |v_B - v_A| (m/s), axial velocity (m/s) and interface gap (m) */
	int relPairCount;
	double relFinalDistance[SS_MAX_REL_PAIRS], relFinalSpeed[SS_MAX_REL_PAIRS];
	double relFinalAxialVelocity[SS_MAX_REL_PAIRS], relFinalGap[SS_MAX_REL_PAIRS];
	/** the further relative pairs' own least interface gap (m) and largest axis angle (rad)
	 *  with their times (s), tracked as the first pair's minGap and maxAxisAngle (p >= 1; index
	 *  0 unused: those are minGap, maxAxisAngle); and every relative pair's least CG distance
	 *  |r_B - r_A| (m) and its time (s), index 0 the first pair, located on the dense output as
	 *  the gap's minimum (issue 15). NaN with one body. */
	double relMinGap[SS_MAX_REL_PAIRS], relTMinGap[SS_MAX_REL_PAIRS];
	double relMaxAxisAngle[SS_MAX_REL_PAIRS], relTMaxAxisAngle[SS_MAX_REL_PAIRS];
	double relMinDistance[SS_MAX_REL_PAIRS], relTMinDistance[SS_MAX_REL_PAIRS];
	ssIntegratorStats stats;
	/* requirements of the scenario, in its order (ssScenario.requirements) */
	int requirementCount;
	double requirementValue[SS_MAX_REQUIREMENTS]; /**< the measured quantity, SI */
	int requirementPass[SS_MAX_REQUIREMENTS];     /**< 1 met, 0 not met (a failed run meets none) */
	/** 0 when the requirement does not apply to this run (a coning limit on bodies that never
	 *  spun: value NaN, pass 1), else 1 */
	int requirementApplicable[SS_MAX_REQUIREMENTS];
	/** points of the trajectory (steps and their dense output) at which each body spun fast
	 *  enough for eq 30
	 *  (ssScenario.coningMinSpinRatio / coningMinSpinRate) */
	long coningSamples[SS_MAX_BODIES];
	/** how far each requirement is from its limit, SI, negative = failing: value - limit for
	 *  a minimum (clearance, distance), limit - value for a maximum (tip-off, coning), the
	 *  minimum clearance for no_contact; NaN when not applicable or the run failed */
	double requirementMargin[SS_MAX_REQUIREMENTS];
	/* interface gap and relative attitude of the `relative` pair (NaN with one body) */
	double minGap, tMinGap;     /**< m, s: smallest separation-plane gap (rel.gap) over the steps */
	double finalGap;            /**< m, at the end */
	double maxAxisAngle, tMaxAxisAngle; /**< rad, s: largest angle between the x axes (rel.axis_angle) */
	ssClearanceWork work;       /**< clearance queries and skips, sampling time */
} ssRunOutcome;

/** Receives the history rows at the output times. Either callback may be NULL. */
typedef struct ssRecorder {
	void *context;
	/** Column names "name[unit]", called once before the first row. */
	int (*header)(void *context, int columnCount, const char *const *columns);
	int (*row)(void *context, const double *values);
	/** 1 when the recorder ignores plugin channels: the run then skips evaluating the plugins
	 *  at output times (channel columns hold 0). The outcome does not depend on it. */
	int skipChannels;
	/** m, >= 0: > 0, every sample's clearance column is a query certified to be at most this
	 *  far above the exact clearance and never below it (ssGeometry_SetSearchTolerance); the
	 *  Monte Carlo envelope's recorder and history.csv's (ssCsvRecorder_Make) ask
	 *  SS_SAMPLE_CLEARANCE_TOLERANCE. 0: in a step whose clearance was queried the quadratic
	 *  through its start, middle and end values (not bounded: off by 3.3e-4 m on paper_cold,
	 *  docs/results.md), in a skipped step an exact query. */
	double clearanceTolerance;
	/** 1 when the recorder ignores the Euler angles and the unwrapped roll and yaw: the run then
	 *  skips them (those columns hold NaN). The outcome's unwrapped angles do not depend on it. */
	int skipAttitude;
} ssRecorder;

/** Progress of a run, written after every accepted step, for a supervising process that
 *  shares the memory (stagesep run reports where a crashed or stopped run got to). */
typedef struct ssRunProgress {
	volatile double t;     /**< s, simulated time reached */
	volatile long steps;   /**< accepted integrator steps */
} ssRunProgress;

/** Default step limit of a run: far above any sane run (a cold separation takes ~1e3
 *  steps), low enough that a run whose step size collapsed stops in minutes, not never. */
#define SS_DEFAULT_MAX_STEPS 10000000L

/** Where the messages plugins log during a run go (host->log) when they are not turned into
 *  located diagnostics (validate): the library itself never prints. instanceName may be NULL. */
typedef void (*ssRunLogFn)(void *context, ssLogLevel level, const char *instanceName, const char *message);

typedef struct ssRunOptions {
	int recordChannels;  /**< evaluate plugin channels at output times (default 1) */
	double outputStep;   /**< s; <= 0: the scenario's */
	int quiet;           /**< only errors reach log */
	ssRunLogFn log;      /**< NULL: plugin messages are dropped */
	void *logContext;
	long maxSteps;       /**< accepted steps before the run fails as hopeless; 0: the
	                          scenario's time.max_steps, else SS_DEFAULT_MAX_STEPS; < 0: none */
	ssRunProgress *progress; /**< NULL, or written after every step */
	/** NULL: the scenario's numbers as parsed (the nominal run); else one value per
	 *  dispersion of the scenario (SI, ssScenario.dispersions order): this run's, applied to
	 *  the run's own copies of what they vary (sim/runvalues.h), the scenario is not written */
	const double *values;
} ssRunOptions;

/** Defaults: channels recorded, the step limit (0, see maxSteps) and progress target set
 *  by ssSetDefaultRunLimits, the log set by ssSetDefaultRunLog. */
ssRunOptions ssDefaultRunOptions(void);
/** Sets, for this process, the log that ssDefaultRunOptions hands out (NULL: none, the
 *  default): the tool sets a printer to stderr once, and every run it starts, in-process or
 *  in a worker, logs there. */
void ssSetDefaultRunLog(ssRunLogFn log, void *context);
/** Sets, for this process, the step limit (as ssRunOptions.maxSteps) and the
 *  progress target that ssDefaultRunOptions hands out: the supervised `run` sets them in its
 *  child, so every path to ssSimulate (plain run, Monte Carlo replay) reports progress. */
void ssSetDefaultRunLimits(long maxSteps, ssRunProgress *progress);

/** Certified skipping of clearance queries (docs/contact.md), on by default. Process-wide;
 *  for tests and benchmarks that compare with every query made. */
void ssSim_SetClearanceSkipping(int on);
/** Deferred steps of certified skipping (docs/contact.md): steps that could hold a new minimum
 *  but not a contact are skipped and, when the run's minimum may lie in them, evaluated at
 *  the run's end from their stored poses. On by default (only with skipping on); for tests
 *  and benchmarks that compare with the skipping that decides at each step. Process-wide. */
void ssSim_SetClearanceDeferral(int on);
/** Called with each step's clearance rate bound of certified skipping (m/s, over [tOld, t];
 *  HUGE_VAL when the step has none) while the step's dense output (iv, integ) is current:
 *  for tests that check the bound against the trajectory. NULL (the default) for none.
 *  Process-wide. */
typedef void (*ssRateBoundObserver)(void *context, double tOld, double t, double bound,
                                    const ssIntegratorVTable *iv, void *integ);
void ssSim_SetRateBoundObserver(ssRateBoundObserver observer, void *context);
/** Wall-time accounting of queries and sampling into ssRunOutcome.work (off by default:
 *  two clock reads per query). Process-wide. */
void ssSim_SetProfiling(int on);
/** The per-step outcome tracking (maxima of tip-off, coning, accelerations, axis angle;
 *  minima of gap and CG distance; unwrapped angles), on by default. Process-wide; off only
 *  for bench_core_overhead's integration-only figure: those outcome fields are then not set. */
void ssSim_SetOutcomeTracking(int on);

/** The clearance column of output samples (docs/montecarlo.md): FAST, the default, as the
 *  recorder's clearanceTolerance asks; EXACT, an exact query at every sample whatever the
 *  recorder asks (the reference tests compare with). The outcome (minimum clearance, first
 *  contact) never comes from samples. Process-wide. */
typedef enum ssSampleClearance { SS_SAMPLE_CLEARANCE_FAST, SS_SAMPLE_CLEARANCE_EXACT } ssSampleClearance;
/** m: the Monte Carlo envelope recorder's clearanceTolerance, far below any clearance an
 *  engineer reads off an envelope (and below the history's quadratic, off by up to 8.3e-5 m
 *  where the nearest feature changes inside a step). */
#define SS_SAMPLE_CLEARANCE_TOLERANCE 1e-6
void ssSim_SetSampleClearance(ssSampleClearance mode);

/** The margin of a requirement for a measured value (SI; see ssRunOutcome.requirementMargin;
 *  for no_contact `value` is the minimum clearance). */
double ssRequirement_Margin(const ssRequirement *q, double value);

/** Runs the scenario with its current (possibly dispersed) values. Returns 0 when the run
 *  finished (out->status says whether it succeeded); -1 on a setup error (written to diag).
 *  What every run of s shares is built by the first run and kept in s (the geometry's
 *  shapes: STL files are read once per scenario, contact.h), so later runs only set up
 *  their own state. */
int ssSimulate(const ssScenario *s, const ssRunOptions *opt, const ssRecorder *rec,
               ssRunOutcome *out, ssDiag *diag);

/** Builds now what every run of s shares (the geometry's shapes, kept in s), so that
 *  processes forked afterwards (a campaign's workers) inherit it instead of each building
 *  its own. Optional: a run builds it when it is missing. Returns 0, or -1 with the reason
 *  in diag (what the runs would report: an STL that cannot be read); diag may be NULL (the
 *  reason dropped: the runs report it). */
int ssSimulate_Prepare(const ssScenario *s, ssDiag *diag);

#include "contact/contact.h"

/** What ssSimulate_Check found: the run's setup, short of the first step. */
typedef struct ssSetupCheck {
	int columns;           /**< history.csv columns a run writes */
	int hasGeometry;       /**< 1 when the bodies have geometry (initial is meaningful) */
	ssClearance initial;   /**< clearance at t = 0: distance < 0 is an initial overlap, m */
} ssSetupCheck;

/** Sets the run up as ssSimulate does, without integrating: every plugin instance and the
 *  integrator created (their create-time refusals go to diag as errors, their log warnings
 *  as warnings located at the plugin use) and destroyed, the geometry built (meshes loaded)
 *  and the clearance at t = 0 measured. For `stagesep validate`. Returns 0 or -1. */
int ssSimulate_Check(const ssScenario *s, ssSetupCheck *chk, ssDiag *diag);

#endif
