/*
 * stagesep plugin ABI.
 *
 * A plugin is a shared object that exports ONE symbol, SS_ENTRY_SYMBOL, a function that
 * returns a pointer to a constant ssPluginDescriptor. The host reads `abiVersion` first and
 * refuses the plugin if it differs from SS_ABI_VERSION, before it looks at anything else.
 *
 * Plugins never link libstagesep: everything they need from the host comes in ssHost, and
 * the small helpers at the end of this header are static inline.
 *
 * Growth rule: every struct the host and plugins exchange starts with (or carries) a
 * `structSize` field; new fields are only ever appended, and the host reads a field only
 * when structSize covers it. Old plugins therefore keep loading.
 *
 * Threads: the host calls one instance from one thread at a time. Different instances may
 * run in different processes (Monte Carlo workers); the host never shares an instance across
 * threads. A plugin must keep its mutable state in its instance, not in globals.
 *
 * Units: everything exchanged here is SI (m, kg, s, N, N m, rad, Pa, K). The host converts
 * scenario values with units before a plugin sees them.
 *
 * Frames (see docs/frames.md, the one place that lists the frame of every input and output):
 *   E  inertial frame in which the scenario gives initial positions and attitudes; by the
 *      examples' convention its origin is the lower stage CG at t = 0 and its axes are that
 *      stage's axes then (a body with a non-zero initial euler is not parallel to E)
 *   B  body frame of a stage, origin at its CG, x forward along the vehicle axis
 */
#ifndef STAGESEP_PLUGIN_H
#define STAGESEP_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Bumped on any incompatible change of the structs below. */
#define SS_ABI_VERSION 1u

/** Name of the one symbol every plugin exports. */
#define SS_ENTRY_SYMBOL "stagesep_plugin_entry"

#if defined(__GNUC__)
#define SS_PLUGIN_EXPORT __attribute__((visibility("default")))
#else
#define SS_PLUGIN_EXPORT
#endif

typedef enum ssPluginKind {
	SS_PLUGIN_MECHANISM = 1,  /**< separation mechanism: spring, bolt, rocket, pin ... */
	SS_PLUGIN_FORCE = 2,      /**< force model: gravity, plume, residual thrust, contact ... */
	SS_PLUGIN_INTEGRATOR = 3, /**< ODE integrator: rk4, dopri5 ... */
} ssPluginKind;

/* ------------------------------------------------------------------------------------ */
/* Parameters declared as data                                                          */
/* ------------------------------------------------------------------------------------ */

typedef enum ssParamType {
	SS_PARAM_REAL = 1,   /**< a number, with a unit; may be dispersed in Monte Carlo */
	SS_PARAM_INT = 2,    /**< an integer (stored as double in ssInstanceConfig.real) */
	SS_PARAM_BOOL = 3,   /**< true/false (stored as 0.0 or 1.0) */
	SS_PARAM_STRING = 4, /**< text (ssInstanceConfig.text) */
	SS_PARAM_BODY = 5,   /**< name of a body; the host stores its index in real[i][0] */
	SS_PARAM_TABLE = 6,  /**< rows of numbers: inline list of lists or {file: x.csv} */
	SS_PARAM_VECTOR3 = 7 /**< three numbers [x, y, z] with one unit; real[i][3*copy+k] */
} ssParamType;

/** Flags of a parameter. */
enum {
	SS_PARAM_REQUIRED = 1u << 0, /**< no default: the scenario must give it */
	SS_PARAM_PER_COPY = 1u << 1, /**< scalar (all copies) or a list with one value per copy */
	/** An azimuth about body x: a scalar is the first copy's azimuth, the others follow at
	 *  equal spacing 2 pi / count; a list gives each copy's own. Implies PER_COPY. */
	SS_PARAM_AZIMUTH = 1u << 2,
	SS_PARAM_NO_DISPERSION = 1u << 3, /**< a structural choice that Monte Carlo must not vary */
};

typedef struct ssParamDef {
	const char *name;    /**< key in the scenario, [a-z0-9_] */
	ssParamType type;
	const char *unit;    /**< SI unit as a UDUNITS-2 string ("N/m", "rad", "1"); for tables
	                          the column units separated by ';' ("s;N") */
	double defaultValue; /**< used when the scenario omits it (ignored if REQUIRED) */
	double minValue;     /**< inclusive bounds in SI; -HUGE_VAL/HUGE_VAL for none */
	double maxValue;
	uint32_t flags;      /**< SS_PARAM_* flags */
	const char *doc;     /**< one sentence, with the unit and frame where it matters */
	const char *defaultText; /**< default of a STRING/BODY parameter (NULL: none) */
} ssParamDef;

/** A parsed SS_PARAM_TABLE: rows x cols numbers, row-major, SI units. */
typedef struct ssTable {
	int rows;
	int cols;
	const double *data;
} ssTable;

/**
 * What the host hands to `create`: parsed, unit-converted, validated parameter values.
 * Owned by the host and valid for the whole life of the instance.
 */
typedef struct ssInstanceConfig {
	uint32_t structSize;
	const char *instanceName; /**< the scenario's name of this use ("springs"), unique */
	int copies;               /**< replication count (1 unless the scenario sets count) */
	int paramCount;           /**< equals the descriptor's paramCount */
	/** real[i]: values of parameter i. REAL/INT/BOOL: `copies` entries for PER_COPY
	 *  parameters, else 1. VECTOR3: 3 (or 3*copies). BODY: the body index in real[i][0]. */
	const double *const *real;
	const char *const *text;  /**< text[i] for STRING and BODY parameters, else NULL */
	const ssTable *tables;    /**< tables[i] for TABLE parameters (rows 0 when absent) */
	const uint8_t *given;     /**< given[i] != 0 when the scenario set parameter i */
	int bodyCount;            /**< bodies in the scenario */
	const char *const *bodyNames;
	/* Read these only when structSize covers them (ABI 1 growth rule). */
	const double *bodyMass;          /**< each body's mass at t = 0 (this run's value), kg */
	const double (*bodyInertia)[6];  /**< each body's Ix, Iy, Iz, Ixy, Ixz, Iyz at t = 0, kg m^2, B */
} ssInstanceConfig;

/** True when the host's ssInstanceConfig carries field `f` (older hosts may not). */
#define SS_CONFIG_HAS(cfg, f) ((cfg)->structSize >= offsetof(ssInstanceConfig, f) + sizeof((cfg)->f))

/* ------------------------------------------------------------------------------------ */
/* Host services                                                                        */
/* ------------------------------------------------------------------------------------ */

typedef enum ssLogLevel { SS_LOG_DEBUG = 0, SS_LOG_INFO = 1, SS_LOG_WARN = 2, SS_LOG_ERROR = 3 } ssLogLevel;

/** Services of the host. Owned by the host, valid while any instance lives. Thread rule as above. */
typedef struct ssHost {
	uint32_t structSize;
	void *context; /**< pass back as the first argument of every service */
	/** Writes a message prefixed with the instance name. */
	void (*log)(void *context, ssLogLevel level, const char *instanceName, const char *message);
	/** Reads a REAL parameter of another instance of the same scenario (for example the plume
	 *  reading the engine's nozzle data). Returns 0 and sets *value, or -1 when unknown. */
	int (*lookupReal)(void *context, const char *instanceName, const char *paramName, int copy,
	                  double *value);
	/** Resolves a path relative to the scenario file's folder into buf. Returns buf or NULL. */
	const char *(*resolvePath)(void *context, const char *path, char *buf, size_t bufSize);
	/** The breakpoints (s) of another instance created before the caller (listed earlier in
	 *  the scenario): writes at most capacity, returns their count, or -1 when there is no
	 *  such instance yet (a latch released when the bolts are done). Check structSize. */
	int (*instanceBreakpoints)(void *context, const char *instanceName, double *times, int capacity);
} ssHost;

/** True when the host's ssHost carries service `f` (older hosts may not). */
#define SS_HOST_HAS(host, f) ((host)->structSize >= offsetof(ssHost, f) + sizeof((host)->f) && (host)->f)

/* ------------------------------------------------------------------------------------ */
/* Mechanism and force plugins                                                          */
/* ------------------------------------------------------------------------------------ */

/** Kinematics of one body as plugins see it (read-only, computed by the host). */
typedef struct ssBodyState {
	double position[3];  /**< CG position in E, m */
	double quat[4];      /**< attitude, unit quaternion (w, x, y, z) rotating B into E */
	double velocity[3];  /**< CG velocity in B (u, v, w), m/s */
	double rate[3];      /**< angular rate of B w.r.t. E, in B (p, q, r), rad/s */
	double dcm[3][3];    /**< B to E rotation matrix: x_E = dcm * x_B */
	double velocityE[3]; /**< CG velocity in E, m/s */
	double mass;         /**< kg, at this time */
	double inertia[3][3];/**< inertia tensor about the CG in B, kg m^2 (products negated, PHYSICS.md 2) */
} ssBodyState;

/** Force and moment accumulated on one body, both in B, moment about the CG. */
typedef struct ssWrench {
	double force[3];  /**< N, in B */
	double moment[3]; /**< N m, in B, about the CG */
} ssWrench;

/** One contact between two bodies' geometries (available when the scenario has geometry). */
typedef struct ssContact {
	int bodyA, bodyB;
	double point[3];  /**< contact point in E, m */
	double normal[3]; /**< unit normal in E, pointing from A towards B */
	double depth;     /**< penetration depth, m (> 0 when overlapping) */
	int partA, partB; /**< geometry part indices of each body */
} ssContact;

typedef struct ssContactSet {
	int count;
	const ssContact *contacts;
	double clearance; /**< signed minimum distance between the stages, m (negative: overlap) */
} ssContactSet;

/** Everything an evaluation sees and writes. The host owns all pointers. */
typedef struct ssEvalContext {
	uint32_t structSize;
	double t;                      /**< time, s */
	int bodyCount;
	const ssBodyState *bodies;     /**< bodyCount entries */
	const double *states;          /**< this instance's continuous states (stateCount) */
	double *stateRates;            /**< out: their time derivatives (write every one) */
	ssWrench *wrenches;            /**< out: per body; ADD to it, never overwrite */
	double *channels;              /**< out: channel values; NULL when not recording */
	const ssContactSet *contacts;  /**< NULL when the scenario has no geometry */
} ssEvalContext;

/** A change of one body's mass properties caused by a plugin (fuel burn). All SI, in B. */
typedef struct ssMassChange {
	double mass;        /**< added mass, kg (negative for burnt propellant) */
	double massRate;    /**< its time derivative, kg/s */
	double inertia[6];  /**< added Ix, Iy, Iz, Ixy, Ixz, Iyz (Ixy = +sum m x y), kg m^2 */
	double inertiaRate[6]; /**< their time derivatives, kg m^2/s */
} ssMassChange;

/**
 * One scalar constraint between two bodies at acceleration level (guide pins, latches):
 *   jacA . (aA, alphaA) + jacB . (aB, alphaB) = rhs
 * a = CG acceleration in E, alpha = angular acceleration in E. rhs carries the velocity
 * product terms and the drift stabilisation (Baumgarte). The host solves the multipliers.
 */
typedef struct ssConstraintRow {
	int bodyA, bodyB;
	double jacA[6], jacB[6];
	double rhs;
} ssConstraintRow;

/** Filled by `create`: what this instance adds to the simulation. */
typedef struct ssInstanceInfo {
	uint32_t structSize;
	int stateCount;             /**< continuous states it integrates */
	const char *const *stateNames;
	int eventCount;             /**< event functions it provides */
	int channelCount;           /**< output channels */
	const char *const *channelNames; /**< channelCount names, owned by the instance */
	const char *const *channelUnits; /**< their SI units, owned by the instance */
	int constraintRows;         /**< maximum constraint rows it may emit */
} ssInstanceInfo;

/** What the host does after an event function of this instance crossed zero. */
typedef enum ssEventAction {
	SS_EVENT_CONTINUE = 0, /**< just a discontinuity: restart the integrator */
	SS_EVENT_STOP = 1,     /**< end the run here (successfully) */
} ssEventAction;

/**
 * Callbacks of a mechanism or force plugin. Required: create, destroy, evaluate.
 * Every callback receives the instance pointer returned by create.
 */
typedef struct ssModelVTable {
	uint32_t structSize;
	/** Creates an instance from validated parameters; fills *info. Returns NULL on failure
	 *  with a message in err (NUL-terminated, at most errSize bytes). Owns nothing of cfg. */
	void *(*create)(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info,
	                char *err, size_t errSize);
	void (*destroy)(void *instance);
	/** Adds forces to ctx->wrenches and writes ctx->stateRates. Called many times per step,
	 *  also at rejected trial states: must not change the instance's state. Returns 0, or
	 *  nonzero on a failure the run cannot go on from. */
	int (*evaluate)(void *instance, const ssEvalContext *ctx);
	/* --- optional (NULL when unused) --- */
	/** Initial values of the instance's continuous states. */
	void (*initialStates)(void *instance, double *states);
	/** Times (s) where the forcing is discontinuous; writes at most capacity, returns the count. */
	int (*breakpoints)(void *instance, double *times, int capacity);
	/** Event functions g[eventCount]; an event fires where one changes sign. */
	void (*events)(void *instance, const ssEvalContext *ctx, double *g);
	/** Called once at the located time of event `index`; may change the instance's mode. */
	ssEventAction (*onEvent)(void *instance, int index, const ssEvalContext *ctx);
	/** Mass-property change of body `body` at time t; returns 0 if it changes nothing. */
	int (*massChange)(void *instance, int body, double t, ssMassChange *out);
	/** Emits the currently active constraint rows; returns how many (<= info.constraintRows). */
	int (*constraints)(void *instance, const ssEvalContext *ctx, ssConstraintRow *rows);
	/** After the multipliers of this instance's rows are solved: lambda[i] for row i (the
	 *  constraint force on body A is jacA^T lambda, on B jacB^T lambda; N or N m). May ADD
	 *  forces that depend on them (friction on a pin's lateral load) to ctx->wrenches and
	 *  return 1; the host then solves the constraints once more with them. Return 0 when it
	 *  added nothing, -1 on failure. Same purity rule as evaluate. Optional. */
	int (*constraintForces)(void *instance, const ssEvalContext *ctx, const double *lambda, int rowCount);
} ssModelVTable;

/* ------------------------------------------------------------------------------------ */
/* Integrator plugins                                                                   */
/* ------------------------------------------------------------------------------------ */

/** The ODE y' = f(t, y) the host integrates. */
typedef struct ssOdeSystem {
	int size;
	void *context;
	/** Writes dydt. Returns 0, or nonzero when the state is unusable (non-finite). */
	int (*derivative)(void *context, double t, const double *y, double *dydt);
} ssOdeSystem;

typedef struct ssIntegratorStats {
	long steps;       /**< accepted steps */
	long rejected;    /**< rejected steps */
	long evaluations; /**< derivative evaluations */
} ssIntegratorStats;

/**
 * Callbacks of an integrator. All required. The host restarts the integrator (start) at t0,
 * at every breakpoint and after every event, because the forcing may jump there.
 */
typedef struct ssIntegratorVTable {
	uint32_t structSize;
	void *(*create)(const ssInstanceConfig *cfg, const ssHost *host, int size, char *err,
	                size_t errSize);
	void (*destroy)(void *instance);
	/** (Re)starts at (t, y). Returns 0 or nonzero on failure. */
	int (*start)(void *instance, const ssOdeSystem *sys, double t, const double *y);
	/** Takes one accepted step, never past tLimit, landing exactly on tLimit when it gets
	 *  there. Updates *t and y. Returns 0, or nonzero (step size underflow, derivative failure). */
	int (*step)(void *instance, const ssOdeSystem *sys, double tLimit, double *t, double *y);
	/** Dense output: the solution at tq inside the last accepted step. */
	void (*interpolate)(void *instance, double tq, double *yq);
	void (*stats)(void *instance, ssIntegratorStats *out);
} ssIntegratorVTable;

/* ------------------------------------------------------------------------------------ */
/* The descriptor                                                                       */
/* ------------------------------------------------------------------------------------ */

typedef struct ssPluginDescriptor {
	uint32_t abiVersion;  /**< SS_ABI_VERSION; read first */
	uint32_t structSize;  /**< sizeof(ssPluginDescriptor) when the plugin was built */
	ssPluginKind kind;
	const char *name;     /**< unique plugin name, [a-z0-9_] */
	const char *version;  /**< the plugin's own version, "1.0.0" */
	const char *summary;  /**< one line */
	const ssParamDef *params;
	int paramCount;
	int maxCopies;        /**< > 1 allows `count:` replication around the axis */
	const ssModelVTable *model;           /**< MECHANISM and FORCE */
	const ssIntegratorVTable *integrator; /**< INTEGRATOR */
} ssPluginDescriptor;

typedef const ssPluginDescriptor *(*ssPluginEntryFn)(void);

/** Defines the entry symbol of a plugin from a descriptor variable. */
#define SS_DEFINE_PLUGIN(descriptorVar)                                                         \
	SS_PLUGIN_EXPORT const ssPluginDescriptor *stagesep_plugin_entry(void);                    \
	SS_PLUGIN_EXPORT const ssPluginDescriptor *stagesep_plugin_entry(void) { return &(descriptorVar); }

/* ------------------------------------------------------------------------------------ */
/* Inline helpers for plugin authors (no link to the core)                              */
/* ------------------------------------------------------------------------------------ */

/** Adds a force f (N, in B) applied at point r (m, in B, from the CG) to a wrench. */
static inline void ssWrench_AddForceAtPoint(ssWrench *w, const double f[3], const double r[3])
{
	w->force[0] += f[0];
	w->force[1] += f[1];
	w->force[2] += f[2];
	w->moment[0] += r[1] * f[2] - r[2] * f[1];
	w->moment[1] += r[2] * f[0] - r[0] * f[2];
	w->moment[2] += r[0] * f[1] - r[1] * f[0];
}

/** x_E = dcm * x_B */
static inline void ssBody_ToInertial(const ssBodyState *b, const double xB[3], double xE[3])
{
	for (int i = 0; i < 3; ++i)
		xE[i] = b->dcm[i][0] * xB[0] + b->dcm[i][1] * xB[1] + b->dcm[i][2] * xB[2];
}

/** x_B = dcm^T * x_E */
static inline void ssBody_ToBody(const ssBodyState *b, const double xE[3], double xB[3])
{
	for (int i = 0; i < 3; ++i)
		xB[i] = b->dcm[0][i] * xE[0] + b->dcm[1][i] * xE[1] + b->dcm[2][i] * xE[2];
}

/** Inertial position (m, E) of a point fixed at rB (m, B, from the CG) on body b. */
static inline void ssBody_PointPosition(const ssBodyState *b, const double rB[3], double pE[3])
{
	ssBody_ToInertial(b, rB, pE);
	pE[0] += b->position[0];
	pE[1] += b->position[1];
	pE[2] += b->position[2];
}

/** Inertial velocity (m/s, E) of a point fixed at rB (m, B) on body b. */
static inline void ssBody_PointVelocity(const ssBodyState *b, const double rB[3], double vE[3])
{
	const double *w = b->rate;
	double vB[3] = {b->velocity[0] + w[1] * rB[2] - w[2] * rB[1],
	                b->velocity[1] + w[2] * rB[0] - w[0] * rB[2],
	                b->velocity[2] + w[0] * rB[1] - w[1] * rB[0]};
	ssBody_ToInertial(b, vB, vE);
}

/** Adds an inertial force fE (N, E) at a body point rB (m, B) to body b's wrench. */
static inline void ssWrench_AddInertialForceAtPoint(ssWrench *w, const ssBodyState *b,
                                                    const double fE[3], const double rB[3])
{
	double fB[3];
	ssBody_ToBody(b, fE, fB);
	ssWrench_AddForceAtPoint(w, fB, rB);
}

#ifdef __cplusplus
}
#endif
#endif /* STAGESEP_PLUGIN_H */
