/*
 * stagesep plugin ABI, version 1.1 (SS_ABI_VERSION.SS_ABI_MINOR).
 *
 * A plugin is a shared object that exports two symbols, both defined by SS_DEFINE_PLUGIN:
 *   SS_ABI_SYMBOL    "stagesep_plugin_abi", a DATA symbol (ssPluginAbi) holding the ABI
 *                    version the plugin was built for. The host reads it before it calls any
 *                    function of the plugin and refuses a plugin of another major version.
 *                    (dlopen itself runs the plugin's start-up code, if it has any; the host
 *                    only opens the file of a plugin a scenario names, see the user manual.)
 *   SS_ENTRY_SYMBOL  "stagesep_plugin_entry", a function returning a pointer to a constant
 *                    ssPluginDescriptor. Plugins built for ABI 1.0 export only this one; the
 *                    host then takes them for ABI 1.0. Calling it is safe for them: every
 *                    ABI 1 entry has this signature and returns a pointer to static data. An
 *                    ABI 2 plugin will always carry the data symbol.
 *
 * Plugins never link libstagesep: everything they need from the host comes in ssHost, and
 * the small helpers at the end of this header are static inline. stagesep/plugin_aux.h adds
 * conveniences for plugin authors on top of this header (standard parameter rows, indexed
 * names, forces between two bodies); it is not part of the ABI.
 *
 * Versions and growth. SS_ABI_VERSION (the major version) changes only with an incompatible
 * change. SS_ABI_MINOR counts compatible additions. Every struct the host and plugins
 * exchange one at a time carries a `structSize` (or is covered by one that does), and new
 * fields are only ever appended, in groups marked "Added in ABI 1.n". A reader uses a field
 * only when the writer's structSize covers it (SS_CONFIG_HAS, SS_HOST_HAS, SS_EVAL_HAS,
 * SS_DESCRIPTOR_HAS); a field not covered reads as zero/NULL. Structs that travel as arrays
 * have a stride beside the array (ssPluginDescriptor.paramStride, ssEvalContext.bodyStride,
 * contactStride, rowStride): index them with ssDescriptor_Param, ssEval_Body, ssEval_Contact
 * and ssEval_Row, never with [] on the pointer. A host gives a plugin of an older minor
 * version (one that knows no strides) its arrays in the layout that version had. Two array
 * elements are frozen instead, because they are complete as they are: ssWrench (force and
 * moment) and ssTable (rows, cols, data); new per-body or per-table data would come in a new
 * parallel array.
 *
 * Ownership and lifetime. Each pointer field says who owns it and how long it stays valid.
 * The rule behind them: what the host passes in a call is owned by the host and valid during
 * that call (ssEvalContext and everything it points to), or for the life of the instance
 * (ssInstanceConfig, ssHost); what a plugin hands back is owned by the plugin and must stay
 * valid as long as the descriptor (static data: until the host unloads the plugin, which it
 * does only at exit) or as long as the instance (ssInstanceInfo's names and units: until
 * destroy). Neither side frees the other's memory.
 *
 * Threads: the host calls one instance from one thread at a time. Different instances may
 * run in different processes (Monte Carlo workers); the host never shares an instance across
 * threads. A plugin must keep its mutable state in its instance, not in globals.
 *
 * Units: everything exchanged here is SI (m, kg, s, N, N m, rad, Pa, K). The host converts
 * scenario values with units before a plugin sees them. A unitless quantity has unit "1".
 *
 * Frames:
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

/** Major ABI version: bumped on any incompatible change of the structs below. */
#define SS_ABI_VERSION 1u
/** Minor ABI version: bumped when fields are appended (groups marked "Added in ABI 1.n").
 *  1.0: the first release. 1.1: the data symbol, array strides, ssParamDef.defaultDoc,
 *  SS_PARAM_MIN_EXCLUSIVE, ssDescriptor_Param and the ssEval_* accessors. */
#define SS_ABI_MINOR 1u

/** Name of the entry function every plugin exports. */
#define SS_ENTRY_SYMBOL "stagesep_plugin_entry"
/** Name of the data symbol (an ssPluginAbi) with the ABI version a plugin was built for.
 *  Added in ABI 1.1. */
#define SS_ABI_SYMBOL "stagesep_plugin_abi"

/** The ABI version a plugin was built for, readable without running plugin code. */
typedef struct ssPluginAbi {
	uint32_t major; /**< SS_ABI_VERSION */
	uint32_t minor; /**< SS_ABI_MINOR */
} ssPluginAbi;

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
	 *  equal spacing 2 pi / count; a list gives each copy's own. Implies PER_COPY. On a
	 *  VECTOR3 (a point per copy, ABI 1.1): one [x, y, z] is the first copy's, copy c is it
	 *  turned about body x by 2 pi c / count; a list of count vectors gives each its own. */
	SS_PARAM_AZIMUTH = 1u << 2,
	SS_PARAM_NO_DISPERSION = 1u << 3, /**< a structural choice that Monte Carlo must not vary */
	/** Added in ABI 1.1: minValue itself is refused (an area > 0). A host of ABI 1.0 ignores
	 *  the flag, so a plugin that must also run there keeps its own check. */
	SS_PARAM_MIN_EXCLUSIVE = 1u << 4,
};

/**
 * One parameter of a plugin, as data: the host parses, converts, bounds-checks and disperses
 * it, so a plugin's create sees only values that satisfy this definition. Part of the
 * descriptor's params array: static data of the plugin, valid while it is loaded. Write the
 * definitions with named fields ({.name = "stiffness", .type = SS_PARAM_REAL, ...}); fields
 * left out are 0/NULL.
 */
typedef struct ssParamDef {
	const char *name;    /**< key in the scenario, [a-z0-9_] */
	ssParamType type;
	const char *unit;    /**< SI unit as a UDUNITS-2 string ("N/m", "rad"; "1" when unitless,
	                          also for BODY, BOOL and STRING); for tables the column units
	                          separated by ';' ("s;N") */
	double defaultValue; /**< used when the scenario omits it (ignored if REQUIRED); for a
	                          VECTOR3 every component */
	double minValue;     /**< bounds in SI, inclusive unless SS_PARAM_MIN_EXCLUSIVE;
	                          -HUGE_VAL/HUGE_VAL for none (the host refuses non-finite values
	                          of REAL, INT and VECTOR3 parameters whatever the bounds) */
	double maxValue;
	uint32_t flags;      /**< SS_PARAM_* flags */
	const char *doc;     /**< one sentence, with the unit and frame where it matters */
	const char *defaultText; /**< default of a STRING/BODY parameter (NULL: none) */
	/* Added in ABI 1.1 */
	/** What happens when the scenario omits the parameter, where defaultValue cannot say it:
	 *  "[1, 0, 0]", "from the preset", "required with profile: trapezoid". NULL: defaultValue
	 *  (or defaultText) is the whole truth. Shown by `stagesep plugins --describe`. */
	const char *defaultDoc;
} ssParamDef;

/** A parsed SS_PARAM_TABLE: rows x cols numbers, row-major, SI units. Frozen: this struct
 *  never grows, so arrays of it need no stride. data is owned by the host, valid for the
 *  life of the instance. */
typedef struct ssTable {
	int rows;
	int cols;
	const double *data;
} ssTable;

/**
 * What the host hands to `create`: parsed, unit-converted, validated parameter values
 * (within the declared bounds, finite). The struct and everything it points to are owned by
 * the host and stay valid and unchanged for the whole life of the instance (until destroy
 * returns), so a plugin may keep pointers into it instead of copying.
 */
typedef struct ssInstanceConfig {
	uint32_t structSize;
	const char *instanceName; /**< the scenario's name of this use ("springs"), unique */
	int copies;               /**< replication count (1 unless the scenario sets count) */
	int paramCount;           /**< equals the descriptor's paramCount; a plugin refuses a
	                               config with another count (ssAux_CheckConfig) */
	/** real[i]: values of parameter i. REAL/INT/BOOL: `copies` entries for PER_COPY
	 *  parameters, else 1. VECTOR3: 3 (or 3*copies). BODY: the body index in real[i][0]. */
	const double *const *real;
	const char *const *text;  /**< text[i] for STRING and BODY parameters, else NULL */
	const ssTable *tables;    /**< tables[i] for TABLE parameters (rows 0 when absent) */
	const uint8_t *given;     /**< given[i] != 0 when the scenario set parameter i */
	int bodyCount;            /**< bodies in the scenario */
	const char *const *bodyNames; /**< bodyCount names */
	/* Read these only when structSize covers them (SS_CONFIG_HAS). */
	const double *bodyMass;          /**< each body's mass at t = 0 (this run's value), kg */
	const double (*bodyInertia)[6];  /**< each body's Ix, Iy, Iz, Ixy, Ixz, Iyz at t = 0, kg m^2, B */
} ssInstanceConfig;

/** True when the host's ssInstanceConfig carries field `f` (older hosts may not). */
#define SS_CONFIG_HAS(cfg, f) ((cfg)->structSize >= offsetof(ssInstanceConfig, f) + sizeof((cfg)->f))

/* ------------------------------------------------------------------------------------ */
/* Host services                                                                        */
/* ------------------------------------------------------------------------------------ */

typedef enum ssLogLevel { SS_LOG_DEBUG = 0, SS_LOG_INFO = 1, SS_LOG_WARN = 2, SS_LOG_ERROR = 3 } ssLogLevel;

/** Services of the host. Owned by the host, valid while any instance lives (from create to
 *  destroy). Thread rule as above. Strings passed to a service are only read during the call. */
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
	 *  the scenario): writes at most capacity, returns their total count (which may exceed
	 *  capacity: ask again with a bigger buffer), or -1 when there is no such instance yet (a
	 *  latch released when the bolts are done). Check SS_HOST_HAS. */
	int (*instanceBreakpoints)(void *context, const char *instanceName, double *times, int capacity);
} ssHost;

/** True when the host's ssHost carries service `f` (older hosts may not). */
#define SS_HOST_HAS(host, f) ((host)->structSize >= offsetof(ssHost, f) + sizeof((host)->f) && (host)->f)

/* ------------------------------------------------------------------------------------ */
/* Mechanism and force plugins                                                          */
/* ------------------------------------------------------------------------------------ */

/** Kinematics of one body as plugins see it (read-only, computed by the host). Travels as an
 *  array: index it with ssEval_Body (ssEvalContext.bodyStride). */
typedef struct ssBodyState {
	double position[3];  /**< CG position in E, m */
	double quat[4];      /**< attitude, unit quaternion (w, x, y, z) rotating B into E */
	double velocity[3];  /**< CG velocity in B (u, v, w), m/s */
	double rate[3];      /**< angular rate of B w.r.t. E, in B (p, q, r), rad/s */
	double dcm[3][3];    /**< B to E rotation matrix: x_E = dcm * x_B */
	double velocityE[3]; /**< CG velocity in E, m/s */
	double mass;         /**< kg, at this time */
	double inertia[3][3];/**< inertia tensor about the CG in B, kg m^2: diagonal Ix, Iy, Iz;
	                          off-diagonal minus the products (J[0][1] = -Ixy, Ixy = sum m x y) */
} ssBodyState;

/** Force and moment accumulated on one body, both in B, moment about the CG. Frozen: this
 *  struct never grows, so ctx->wrenches[i] is always right. */
typedef struct ssWrench {
	double force[3];  /**< N, in B */
	double moment[3]; /**< N m, in B, about the CG */
} ssWrench;

/** One contact between two bodies' geometries (available when the scenario has geometry).
 *  Travels as an array: index it with ssEval_Contact (ssEvalContext.contactStride). */
typedef struct ssContact {
	int bodyA, bodyB;
	double point[3];  /**< contact point in E, m */
	double normal[3]; /**< unit normal in E, pointing from A towards B */
	double depth;     /**< penetration depth, m (> 0 when overlapping) */
	int partA, partB; /**< geometry part indices of each body */
} ssContact;

/** The contacts of one evaluation; owned by the host, valid during the call. */
typedef struct ssContactSet {
	int count;
	const ssContact *contacts; /**< count entries, stride ssEvalContext.contactStride */
	double clearance; /**< signed minimum distance between the stages, m (negative: overlap) */
} ssContactSet;

/**
 * Everything an evaluation sees and writes. The host owns the struct and every pointer in
 * it; all are valid only during the call they are passed to (keep no pointer to them).
 */
typedef struct ssEvalContext {
	uint32_t structSize;
	double t;                      /**< time, s */
	int bodyCount;
	const ssBodyState *bodies;     /**< bodyCount entries: use ssEval_Body(ctx, i) */
	const double *states;          /**< this instance's continuous states (stateCount) */
	double *stateRates;            /**< out: their time derivatives (write every one) in
	                                    evaluate; NULL in events and onEvent (there is no
	                                    derivative to write); ignored elsewhere */
	ssWrench *wrenches;            /**< out: bodyCount entries; ADD to them, never overwrite.
	                                    In evaluate and constraintForces; the host ignores
	                                    what other callbacks write there */
	double *channels;              /**< out: channel values (channelCount); NULL when the
	                                    host is not recording this call */
	const ssContactSet *contacts;  /**< NULL when the scenario has no geometry */
	/* Added in ABI 1.1: element strides of the arrays above (bytes); read them through
	 * ssEval_Body, ssEval_Contact and ssEval_Row, which fall back to sizeof for a 1.0 host. */
	uint32_t bodyStride;           /**< of bodies */
	uint32_t contactStride;        /**< of contacts->contacts */
	uint32_t rowStride;            /**< of the rows buffer passed to constraints */
} ssEvalContext;

/** True when the host's ssEvalContext carries field `f`. */
#define SS_EVAL_HAS(ctx, f) ((ctx)->structSize >= offsetof(ssEvalContext, f) + sizeof((ctx)->f))

/** Body i of an evaluation (0 <= i < ctx->bodyCount). Without bodyStride (an ABI 1.0 host)
 *  the array has the 1.0 layout, which is sizeof(ssBodyState) as long as it has not grown. */
static inline const ssBodyState *ssEval_Body(const ssEvalContext *ctx, int i)
{
	size_t stride = SS_EVAL_HAS(ctx, bodyStride) && ctx->bodyStride ? ctx->bodyStride : sizeof(ssBodyState);
	return (const ssBodyState *)(const void *)((const char *)ctx->bodies + (size_t)i * stride);
}

/** A change of one body's mass properties caused by a plugin (fuel burn). All SI, in B. */
typedef struct ssMassChange {
	double mass;        /**< added mass, kg (negative for burnt propellant) */
	double massRate;    /**< its time derivative, kg/s */
	double inertia[6];  /**< added Ix, Iy, Iz, Ixy, Ixz, Iyz (Ixy = +sum m x y), kg m^2 */
	double inertiaRate[6]; /**< their time derivatives, kg m^2/s */
} ssMassChange;

/**
 * One scalar constraint between two bodies at acceleration level (guide pins, latches). The
 * host owns the rows buffer; a plugin writes its rows through ssEval_Row (rowStride):
 *   jacA . (aA, alphaA) + jacB . (aB, alphaB) = rhs
 * a = CG acceleration in E, alpha = angular acceleration in E. rhs carries the velocity
 * product terms and the drift stabilisation (Baumgarte). The host solves the multipliers.
 */
typedef struct ssConstraintRow {
	int bodyA, bodyB;
	double jacA[6], jacB[6];
	double rhs;
} ssConstraintRow;

/** Contact i of an evaluation (0 <= i < ctx->contacts->count). */
static inline const ssContact *ssEval_Contact(const ssEvalContext *ctx, int i)
{
	size_t stride = SS_EVAL_HAS(ctx, contactStride) && ctx->contactStride ? ctx->contactStride : sizeof(ssContact);
	return (const ssContact *)(const void *)((const char *)ctx->contacts->contacts + (size_t)i * stride);
}

/** Row i of the buffer `rows` that the host passed to constraints. */
static inline ssConstraintRow *ssEval_Row(const ssEvalContext *ctx, ssConstraintRow *rows, int i)
{
	size_t stride = SS_EVAL_HAS(ctx, rowStride) && ctx->rowStride ? ctx->rowStride : sizeof(ssConstraintRow);
	return (ssConstraintRow *)(void *)((char *)rows + (size_t)i * stride);
}

/** Filled by `create`: what this instance adds to the simulation. The struct is the host's
 *  (zeroed, structSize set); the arrays and strings it points to are the instance's and must
 *  stay valid and unchanged until destroy. */
typedef struct ssInstanceInfo {
	uint32_t structSize;
	int stateCount;             /**< continuous states it integrates */
	const char *const *stateNames; /**< stateCount names (NULL when stateCount is 0), owned by
	                                    the instance */
	int eventCount;             /**< event functions it provides */
	int channelCount;           /**< output channels */
	const char *const *channelNames; /**< channelCount names, owned by the instance */
	const char *const *channelUnits; /**< their SI units ("1" unitless), owned by the instance;
	                                      NULL: all unitless */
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
	 *  with a message in err (NUL-terminated, at most errSize bytes). cfg and host stay valid
	 *  until destroy (the instance may keep pointers to them but owns nothing of them). A
	 *  warning (a value that is allowed but makes the run hopeless) goes through host->log at
	 *  SS_LOG_WARN: `stagesep validate` shows it at the plugin's place in the scenario. */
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
	/** Times (s) where the forcing is discontinuous. Writes the first min(count, capacity) of
	 *  them and returns the total count; when that exceeds capacity, the host calls again
	 *  with a buffer of at least count entries. Same result on every call (no state change). */
	int (*breakpoints)(void *instance, double *times, int capacity);
	/** Event functions g[eventCount]; an event fires where one changes sign. ctx->stateRates
	 *  is NULL here; nothing may be written to ctx->wrenches or the instance. */
	void (*events)(void *instance, const ssEvalContext *ctx, double *g);
	/** Called once at the located time of event `index`; may change the instance's mode. */
	ssEventAction (*onEvent)(void *instance, int index, const ssEvalContext *ctx);
	/** Mass-property change of body `body` at time t; returns 0 if it changes nothing. */
	int (*massChange)(void *instance, int body, double t, ssMassChange *out);
	/** Emits the currently active constraint rows into the host's buffer (room for
	 *  info.constraintRows, written through ssEval_Row); returns how many. */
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

/**
 * What a plugin is. Static data of the plugin, as is everything it points to (strings,
 * params, vtables): valid until the host unloads the plugin, never written by the host.
 */
typedef struct ssPluginDescriptor {
	uint32_t abiVersion;  /**< SS_ABI_VERSION; read first */
	uint32_t structSize;  /**< sizeof(ssPluginDescriptor) when the plugin was built */
	ssPluginKind kind;
	const char *name;     /**< unique plugin name, [a-z0-9_]; the file is <name>.so */
	const char *version;  /**< the plugin's own version, "1.0.0" */
	const char *summary;  /**< one line */
	const ssParamDef *params; /**< paramCount entries, stride paramStride: ssDescriptor_Param */
	int paramCount;
	int maxCopies;        /**< > 1 allows `count:` replication around the axis */
	const ssModelVTable *model;           /**< MECHANISM and FORCE */
	const ssIntegratorVTable *integrator; /**< INTEGRATOR */
	/* Added in ABI 1.1 */
	uint32_t paramStride; /**< sizeof(ssParamDef) when the plugin was built; 0: the size of
	                           the ABI version this descriptor's structSize belongs to */
} ssPluginDescriptor;

/** True when descriptor d carries field `f`. */
#define SS_DESCRIPTOR_HAS(d, f) ((d)->structSize >= offsetof(ssPluginDescriptor, f) + sizeof((d)->f))

/** Parameter i of a descriptor, whatever ssParamDef size the plugin was built with (only the
 *  fields that size covers are meaningful: the host reads them through a copy). */
static inline const ssParamDef *ssDescriptor_Param(const ssPluginDescriptor *d, int i)
{
	/* a descriptor without paramStride is ABI 1.0's: its ssParamDef ended before defaultDoc;
	 * one with paramStride 0 was compiled against ABI 1.1, whose ssParamDef ends with it */
	size_t stride = !SS_DESCRIPTOR_HAS(d, paramStride) ? offsetof(ssParamDef, defaultDoc)
	                : d->paramStride                   ? d->paramStride
	                                                   : offsetof(ssParamDef, defaultDoc) + sizeof(const char *);
	return (const ssParamDef *)(const void *)((const char *)d->params + (size_t)i * stride);
}

typedef const ssPluginDescriptor *(*ssPluginEntryFn)(void);

/** Defines the two exported symbols of a plugin from its descriptor variable, whose version
 *  fields SS_DESCRIPTOR_INIT writes. */
#define SS_DEFINE_PLUGIN(descriptorVar)                                                         \
	SS_PLUGIN_EXPORT extern const ssPluginAbi stagesep_plugin_abi;                             \
	SS_PLUGIN_EXPORT const ssPluginAbi stagesep_plugin_abi = {SS_ABI_VERSION, SS_ABI_MINOR};   \
	SS_PLUGIN_EXPORT const ssPluginDescriptor *stagesep_plugin_entry(void);                    \
	SS_PLUGIN_EXPORT const ssPluginDescriptor *stagesep_plugin_entry(void) { return &(descriptorVar); }

/** The version and size fields of a descriptor:
 *  static const ssPluginDescriptor kDescriptor = {SS_DESCRIPTOR_INIT, .kind = ..., ...}; */
#define SS_DESCRIPTOR_INIT                                                                      \
	.abiVersion = SS_ABI_VERSION, .structSize = sizeof(ssPluginDescriptor), .paramStride = sizeof(ssParamDef)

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
