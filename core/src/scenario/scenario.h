/*
 * The parsed scenario: everything a run needs, in SI, with the source location of each
 * value kept for error messages. Parsed once and never written after: a Monte Carlo run
 * hands its drawn values to the simulation (ssRunOptions.values), which applies them to the
 * run's own copies of what they vary (ssDispersion.target says where that is).
 */
#ifndef SS_SCENARIO_H
#define SS_SCENARIO_H

#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>

#include "stagesep/plugin.h"
#include "plugin/registry.h"
#include "util/diag.h"

typedef struct ssSourceLoc {
	int line;   /**< 1-based, 0 when unknown */
	int column; /**< 1-based */
} ssSourceLoc;

/** Geometry primitive kinds (issue 4). */
typedef enum ssShapeKind {
	SS_SHAPE_SPHERE = 1,  /**< dims[0] radius */
	SS_SHAPE_BOX,         /**< dims[0..2] full lengths along part x, y, z */
	SS_SHAPE_CAPSULE,     /**< dims[0] radius, dims[1] length of the axis segment (part x) */
	SS_SHAPE_CYLINDER,    /**< dims[0] radius, dims[1] length along part x */
	SS_SHAPE_FRUSTUM,     /**< dims[0] radius at x = -len/2, dims[1] radius at +len/2, dims[2] length; cone: one radius 0 */
	SS_SHAPE_TUBE,        /**< dims[0] inner radius, dims[1] outer radius, dims[2] length along part x */
	SS_SHAPE_HULL,        /**< points: pointCount x 3, part frame */
	SS_SHAPE_MESH,        /**< triangle mesh from an STL file */
} ssShapeKind;

typedef struct ssGeomPart {
	char *name;
	ssShapeKind kind;
	double dims[4];      /**< see ssShapeKind, m */
	double position[3];  /**< part origin in the body frame, m */
	double euler[3];     /**< part orientation in the body frame, 3-2-1 (roll, pitch, yaw), rad */
	int pointCount;      /**< HULL: points; MESH: after loading, vertices */
	double *points;      /**< HULL points (part frame, m) */
	char *file;          /**< MESH: STL path, resolved against the scenario folder */
	ssSourceLoc loc;
} ssGeomPart;

typedef struct ssBodyDef {
	char *name;
	double mass;          /**< kg */
	double inertia[6];    /**< Ix, Iy, Iz, Ixy, Ixz, Iyz about the CG in B, kg m^2; Ixy = +sum m x y */
	double position[3];   /**< initial CG position in E, m */
	double velocity[3];   /**< initial CG velocity, m/s: in E, or in B at t = 0 when velocityInBody */
	int velocityInBody;   /**< 1 when given as initial.velocity_B (u, v, w), 0 for velocity / velocity_E */
	double euler[3];      /**< initial attitude, 3-2-1 Euler angles (roll phi, pitch theta, yaw psi), rad */
	double rate[3];       /**< initial body rate (p, q, r) in B, rad/s */
	int partCount;
	ssGeomPart *parts;
	ssSourceLoc loc;
	/** Station of the body's separation plane along its x axis (m, B frame, from the CG);
	 *  valid when hasSeparationPlane (the `separation_plane` key), else derived (docs/results.md). */
	double separationPlane;
	int hasSeparationPlane;
} ssBodyDef;

/** One use of a mechanism, force or integrator plugin, with its parsed parameters. */
typedef struct ssPluginUse {
	const ssLoadedPlugin *plugin;
	char *name;             /**< instance name (defaults to the plugin name, made unique) */
	int copies;
	/* per parameter i of plugin->desc->params: */
	double **real;          /**< values, count realCount[i] */
	int *realCount;
	char **text;
	ssTable *tables;
	double **tableData;     /**< owned storage behind tables[i].data */
	uint8_t *given;
	ssSourceLoc *paramLoc;  /**< where each given parameter was written */
	ssSourceLoc loc;
} ssPluginUse;

typedef enum ssDistKind {
	SS_DIST_NORMAL = 1,     /**< nominal + sd * N(0,1), sd = tolerance / sigma level */
	SS_DIST_UNIFORM,        /**< nominal + U(-halfWidth, +halfWidth) */
	SS_DIST_TRUNCNORMAL,    /**< normal, truncated to [lo, hi] */
	SS_DIST_FIXED,          /**< no variation (kept for the record) */
} ssDistKind;

typedef enum ssSampling { SS_SAMPLING_MC = 0, SS_SAMPLING_LHS = 1 } ssSampling;

/** Where a dispersed number lives in the scenario. */
typedef enum ssValuePlace {
	SS_VALUE_BODY_MASS = 1, /**< bodies[owner].mass */
	SS_VALUE_BODY_INERTIA,  /**< bodies[owner].inertia[element] */
	SS_VALUE_BODY_POSITION, /**< bodies[owner].position[element] */
	SS_VALUE_BODY_VELOCITY, /**< bodies[owner].velocity[element] */
	SS_VALUE_BODY_EULER,    /**< bodies[owner].euler[element] */
	SS_VALUE_BODY_RATE,     /**< bodies[owner].rate[element] */
	SS_VALUE_MODEL_REAL,    /**< models[owner].real[param][element] */
} ssValuePlace;

/** The address of a dispersed number: an index path, not a pointer, so it names the number
 *  in the parsed scenario and in a run's copies alike (sim/runvalues.c). */
typedef struct ssValueAddress {
	ssValuePlace place;
	int owner;   /**< body or model index */
	int param;   /**< SS_VALUE_MODEL_REAL: the parameter's index in the plugin's table */
	int element; /**< index in the array (copy, or 3 * copy + component for a vector) */
} ssValueAddress;

/** One dispersed number. */
typedef struct ssDispersion {
	ssValueAddress target; /**< the scenario number it varies (ssScenario_ValueSlot) */
	double nominal;     /**< SI */
	ssDistKind kind;
	double sd;          /**< SI standard deviation (NORMAL, TRUNCNORMAL) */
	double halfWidth;   /**< SI (UNIFORM) */
	double lo, hi;      /**< SI truncation bounds (TRUNCNORMAL) */
	double minValue, maxValue; /**< the parameter's own bounds: a draw outside is clamped? no: refused as a failed run */
	char *path;         /**< "bodies.lower.mass", "mechanisms.springs.stiffness[2]": column name in runs.csv */
	uint64_t streamId;  /**< hash of the path without the copy index: the parameter's identity */
	int copy;           /**< copy index used in the stream key (0 when copies share one draw) */
	char *group;        /**< correlation group name or NULL */
	double rho;         /**< correlation with the group's common factor */
	double tol;         /**< SI tolerance as written (normal/truncnormal: at sigmaLevel sigma;
	                         uniform: the half width; fixed: 0) */
	double sigmaLevel;  /**< the sigma level of tol (normal/truncnormal; 1 otherwise) */
	char *siUnit;       /**< SI unit of the value ("kg", "N/m", "1"; NULL when unknown) */
	ssSourceLoc loc;
	/** The unit the scenario wrote the nominal in ("kg", "mm", "deg"; for a bare SI number
	 *  the SI unit, angles in deg) and its size in SI: shown = SI / unitScale. */
	char unit[32];
	double unitScale;
	/** Index of the dispersion whose draw this one repeats (a `shared: true` per-copy
	 *  parameter: copies 1.. take copy 0's draw), -1 when it draws its own. */
	int sameDrawAs;
} ssDispersion;

/** Body pairs with their own clearance outputs (ssScenario.clearancePairs), at most (16
 *  bodies with geometry, all pairs: 120). */
#define SS_MAX_PAIRS 128
/** Relative pairs (`relative:`), at most. */
#define SS_MAX_REL_PAIRS 16

typedef enum ssReqKind {
	SS_REQ_MIN_CLEARANCE = 1,  /**< minimum clearance >= limit (m) */
	SS_REQ_MAX_TIPOFF,         /**< max tip-off rate of body <= limit (rad/s) */
	SS_REQ_MAX_CONING,         /**< max coning angle of body <= limit (rad) */
	SS_REQ_MIN_DISTANCE,       /**< relative distance at time `at` >= limit (m) */
	SS_REQ_NO_CONTACT,         /**< no contact at all */
} ssReqKind;

typedef struct ssRequirement {
	char *name;
	ssReqKind kind;
	int body;      /**< for tip-off and coning; -1: every body */
	double limit;  /**< SI */
	double at;     /**< s, for MIN_DISTANCE */
	/** min_clearance of one body pair (`pair: [a, b]`): its index in ssScenario.clearancePairs,
	 *  -1: the overall minimum (no pair given, or the pair is the scenario's only one) */
	int pair;
	ssSourceLoc loc;
	/** Unit the limit is shown in (as written in the scenario, e.g. "cm"; for a bare number
	 *  m, deg or deg/s) and its size in SI (0.01 for cm): value_shown = value_SI / unitScale. */
	char unit[32];
	double unitScale;
} ssRequirement;

typedef enum ssContactMode {
	SS_CONTACT_NONE = 0,   /**< no geometry or contact handling */
	SS_CONTACT_STOP,       /**< end the run at first contact */
	SS_CONTACT_RECORD,     /**< record the first contact and pass through */
	SS_CONTACT_FORCE,      /**< a contact force plugin responds */
} ssContactMode;

/** Extra history output from `from` to `to` every `step` (time.output_windows), s. */
typedef struct ssOutputWindow {
	double from, to, step;
} ssOutputWindow;

/** Per-state absolute tolerances of the integrator (integrator.atol as a mapping). */
typedef enum ssStateKind {
	SS_STATE_POSITION = 0, /**< CG position in E, m */
	SS_STATE_ATTITUDE,     /**< quaternion components, 1 */
	SS_STATE_VELOCITY,     /**< CG velocity in B, m/s */
	SS_STATE_RATE,         /**< body rate in B, rad/s */
	SS_STATE_OTHER,        /**< the plugins' own states (their units) */
	SS_STATE_KINDS
} ssStateKind;

/** Something a layer above the parser builds from a scenario once and the scenario keeps
 *  until ssScenario_Destroy: contact/'s shapes of the bodies' geometry (STL meshes read and
 *  classified once, not per run). The builder's object starts with this header; destroy
 *  frees the whole object. */
typedef struct ssScenarioBuilt {
	void (*destroy)(struct ssScenarioBuilt *self);
} ssScenarioBuilt;

typedef struct ssScenario {
	char *path;             /**< as given */
	char *dir;              /**< its folder, for relative paths */
	char hash[65];          /**< SHA-256 of the file bytes, hex */
	char *name;
	char *description;
	double tEnd;            /**< s */
	double outputStep;      /**< s, history sampling */
	long maxSteps;          /**< time.max_steps: accepted integrator steps before a run fails as
	                             hopeless; 0: not given (the default limit applies) */
	int bodyCount;
	ssBodyDef *bodies;
	int relA, relB;         /**< the pair for relative outputs (default 0 and 1) */
	/** every relative pair (`relative: [[a, b], [c, d]]`), the first being relA, relB (its
	 *  outputs are the plain rel.* columns; the others' are prefixed rel.<a>-<b>.) */
	int relPairCount;
	int (*relPairs)[2];
	/** body pairs that never touch (contact.never_touch): no clearance, no contact, no cost */
	int neverTouchCount;
	int (*neverTouch)[2];
	/** body pairs with a clearance of their own (history clearance.<a>-<b>, their minimum in
	 *  the outcome): every pair of bodies both with geometry that is not in neverTouch, a < b,
	 *  when there are at least two such pairs (with one, the overall clearance is that pair's) */
	int clearancePairCount;
	int (*clearancePairs)[2];
	ssPluginUse integrator;
	int modelCount;         /**< mechanisms then forces, in file order */
	ssPluginUse *models;
	int pluginPathCount;
	char **pluginPaths;     /**< absolute folders named by the scenario */
	ssContactMode contactMode;
	int dispersionCount;
	ssDispersion *dispersions;
	int requirementCount;
	ssRequirement *requirements;
	/* monte_carlo: block defaults (the command line overrides) */
	int mcRuns;
	uint64_t mcSeed;
	ssSampling mcSampling;
	double mcRunTimeout;    /**< s of wall time per run before a worker is killed */
	double mcEnvelopeStep;  /**< s, time step of a campaign's envelope.csv; 0: not given (the
	                         *   campaign uses max(output step, end / 100)) */
	ssRegistry *registry;   /**< one reference held (ssRegistry_Retain), given back by destroy */
	/* coning: {min_spin_ratio, min_spin_rate}: eq 30 applies to a body at a time when
	 * |p| >= max(coningMinSpinRatio * sqrt(q^2 + r^2), coningMinSpinRate); else the coning
	 * angle is not applicable (NaN) there (docs/results.md) */
	double coningMinSpinRatio; /**< 1 (default 0.1) */
	double coningMinSpinRate;  /**< rad/s (default 30 deg/s = 5 rpm) */
	/* output times besides the output_step grid (time.output_times, time.output_windows) */
	int outputTimeCount;
	double *outputTimes;    /**< s, sorted ascending, in (0, tEnd] */
	int outputWindowCount;
	ssOutputWindow *outputWindows;
	/* integrator.atol given per state kind: the integrator is handed atol =
	 * stateAtol[SS_STATE_OTHER] and a state scaled so that each body state component's
	 * absolute tolerance is its kind's (sim/atolscale.h) */
	int hasStateAtol;
	double stateAtol[SS_STATE_KINDS]; /**< position m, attitude 1, velocity m/s, rate rad/s, other */
	/** Not a parsed value: the bodies' geometry built from `bodies` (contact.h,
	 *  ssShapes_OfScenario), NULL until the first run or validate needs it. Set once, by an
	 *  atomic compare-and-swap (of two threads building it at once, one result is kept), and
	 *  never changed after, so the scenario stays const to its runs; a process forked after
	 *  it was set (a campaign's workers) inherits it. Owned and freed by the scenario. */
	_Atomic(ssScenarioBuilt *) builtGeometry;
} ssScenario;

/**
 * Parses and validates a scenario file. Loads the plugins it names through reg (adding the
 * scenario's plugin_paths first). Every problem goes to diag with file:line:column and the
 * key path; returns NULL when there was any error.
 */
ssScenario *ssLoadScenario(const char *path, ssRegistry *reg, ssDiag *diag);

/** How a scenario is read (ssDefaultLoadOptions: all 0). */
typedef struct ssLoadOptions {
	int strictUnits; /**< a dimensional value written as a bare non-zero number is an error
	                      (default: a warning naming the SI unit it was read in) */
	int noPluginPaths; /**< plugin_paths are checked but not added to the registry (the fuzzer:
	                        an input must not make the process load arbitrary shared objects) */
	double maxHistoryBytes; /**< refuse a scenario whose history.csv is estimated above this,
	                             bytes; 0: SS_DEFAULT_MAX_HISTORY_BYTES; < 0: no limit (mc, which
	                             writes no history) */
} ssLoadOptions;

/** The default limit of the estimated history.csv size: 1 GiB (2000 s at 1 ms with 3 bodies). */
#define SS_DEFAULT_MAX_HISTORY_BYTES (1024.0 * 1024.0 * 1024.0)
/** Bytes per history value used in the estimate (a 12-digit value and its comma). */
#define SS_HISTORY_BYTES_PER_VALUE 16.0

/** History rows of a run: one per output step from 0 to tEnd (without event rows). */
double ssScenario_HistoryRows(const ssScenario *s);

ssLoadOptions ssDefaultLoadOptions(void);
/** ssLoadScenario with options (opt may be NULL: the defaults). */
ssScenario *ssLoadScenarioWith(const char *path, ssRegistry *reg, const ssLoadOptions *opt, ssDiag *diag);
/** As ssLoadScenarioWith, from text already in memory; path names the file in messages and
 *  anchors relative paths. */
ssScenario *ssLoadScenarioText(const char *text, size_t size, const char *path, ssRegistry *reg,
                               const ssLoadOptions *opt, ssDiag *diag);
void ssScenario_Destroy(ssScenario *s);
/** 1 when bodies a and b are listed in contact.never_touch (either order). */
int ssScenario_NeverTouch(const ssScenario *s, int a, int b);
/** "core-booster_1": the name of the body pair (a, b) in output column names. */
void ssScenario_PairName(const ssScenario *s, int a, int b, char *buf, size_t size);

/** Finds a model use by instance name, or NULL. */
const ssPluginUse *ssScenario_FindModel(const ssScenario *s, const char *name);
/** The parsed (nominal) number at address a, NULL when a names none. */
const double *ssScenario_ValueSlot(const ssScenario *s, const ssValueAddress *a);

/** Finds a body by name: its index or -1. */
int ssScenario_FindBody(const ssScenario *s, const char *name);

#endif
