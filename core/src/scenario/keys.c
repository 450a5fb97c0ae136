/*
 * The key tables of the core's scenario sections (scenario/keys.h): what the parser accepts,
 * in the order it reads the keys (so the "valid keys" list of an unknown-key message reads
 * as before), with units, frames, bounds and defaults as docs/scenario.md states them.
 * Part of the scenario parser (see scenario.c for the map of its files).
 */
#include "scenario/keys.h"

#include <math.h>
#include <stddef.h>
#include <string.h>
#include <strings.h>

#include "scenario/scenario.h"
#include "sim/sim.h"
#include "stagesep/plugin.h"

#define KEYS(a) (a), (int)(sizeof(a) / sizeof((a)[0]))
#define POSITIVE (SS_KEY_MIN_EXCLUSIVE)

/* ---- time ------------------------------------------------------------------------ */

static const ssKeyDef kOutputWindowKeys[] = {
	{.name = "from", .kind = SS_KEY_REAL, .unit = "s", .flags = SS_KEY_REQUIRED | SS_KEY_MIN, .doc = "start (in [0, end])"},
	{.name = "to", .kind = SS_KEY_REAL, .unit = "s", .flags = SS_KEY_REQUIRED | SS_KEY_MIN, .doc = "end (in (from, end])"},
	{.name = "step", .kind = SS_KEY_REAL, .unit = "s", .flags = SS_KEY_REQUIRED | POSITIVE, .doc = "spacing"},
};
const ssKeyTable ssKeys_OutputWindow = {.name = "output window", .doc = "dense history rows from + k step up to to",
                                        .keys = KEYS(kOutputWindowKeys)};

static const ssKeyDef kTimeKeys[] = {
	{.name = "end", .kind = SS_KEY_REAL, .unit = "s", .flags = SS_KEY_REQUIRED | POSITIVE, .doc = "end of the run"},
	{.name = "output_step", .kind = SS_KEY_REAL, .unit = "s", .flags = POSITIVE, .defaultText = "1 ms",
	 .doc = "history sampling step"},
	{.name = "output_times", .kind = SS_KEY_LIST, .item = SS_KEY_REAL, .unit = "s", .flags = SS_KEY_MIN,
	 .doc = "extra history rows at these times (in [0, end])"},
	{.name = "output_windows", .kind = SS_KEY_LIST, .item = SS_KEY_SECTION, .child = &ssKeys_OutputWindow,
	 .doc = "windows of dense history output (a short pulse)"},
	{.name = "max_steps", .kind = SS_KEY_INT, .flags = SS_KEY_MIN | SS_KEY_MAX, .minValue = 1, .maxValue = 1e15,
	 .defaultText = "1e7", .doc = "integrator steps before a run fails as hopeless (a stiff model)"},
};
const ssKeyTable ssKeys_Time = {.name = "time", .doc = "simulated time", .keys = KEYS(kTimeKeys)};

/* ---- bodies ---------------------------------------------------------------------- */

static const ssKeyDef kInertiaKeys[] = {
	{.name = "Ix", .kind = SS_KEY_REAL, .unit = "kg m^2", .frame = "B", .alias = "ix",
	 .flags = SS_KEY_REQUIRED | SS_KEY_DISPERSIBLE | POSITIVE, .doc = "moment of inertia about body x"},
	{.name = "Iy", .kind = SS_KEY_REAL, .unit = "kg m^2", .frame = "B", .alias = "iy",
	 .flags = SS_KEY_REQUIRED | SS_KEY_DISPERSIBLE | POSITIVE, .doc = "moment of inertia about body y"},
	{.name = "Iz", .kind = SS_KEY_REAL, .unit = "kg m^2", .frame = "B", .alias = "iz",
	 .flags = SS_KEY_REQUIRED | SS_KEY_DISPERSIBLE | POSITIVE, .doc = "moment of inertia about body z"},
	{.name = "Ixy", .kind = SS_KEY_REAL, .unit = "kg m^2", .frame = "B", .alias = "ixy", .flags = SS_KEY_DISPERSIBLE,
	 .defaultText = "0", .doc = "product of inertia +sum(m x y) (NESC convention)"},
	{.name = "Ixz", .kind = SS_KEY_REAL, .unit = "kg m^2", .frame = "B", .alias = "ixz", .flags = SS_KEY_DISPERSIBLE,
	 .defaultText = "0", .doc = "product of inertia +sum(m x z) (NESC convention)"},
	{.name = "Iyz", .kind = SS_KEY_REAL, .unit = "kg m^2", .frame = "B", .alias = "iyz", .flags = SS_KEY_DISPERSIBLE,
	 .defaultText = "0", .doc = "product of inertia +sum(m y z) (NESC convention)"},
};
const ssKeyTable ssKeys_Inertia = {.name = "inertia",
                                   .doc = "inertia tensor about the CG in body axes; positive definite and physical",
                                   .keys = KEYS(kInertiaKeys)};

static const char *const kVelocityKeys[] = {"velocity", "velocity_E", "velocity_B", NULL};
static const ssKeyDef kInitialKeys[] = {
	{.name = "position", .kind = SS_KEY_VECTOR, .unit = "m", .frame = "E", .flags = SS_KEY_DISPERSIBLE, .defaultText = "[0, 0, 0]",
	 .doc = "CG position"},
	{.name = "velocity", .kind = SS_KEY_VECTOR, .unit = "m/s", .frame = "E", .flags = SS_KEY_DISPERSIBLE,
	 .defaultText = "[0, 0, 0]", .doc = "CG velocity (docs/frames.md)"},
	{.name = "velocity_E", .kind = SS_KEY_VECTOR, .unit = "m/s", .frame = "E", .flags = SS_KEY_DISPERSIBLE,
	 .doc = "CG velocity, the same as velocity"},
	{.name = "velocity_B", .kind = SS_KEY_VECTOR, .unit = "m/s", .frame = "B at t = 0", .flags = SS_KEY_DISPERSIBLE,
	 .doc = "CG velocity (u, v, w)"},
	{.name = "euler", .kind = SS_KEY_VECTOR, .unit = "rad", .frame = "B relative to E", .flags = SS_KEY_DISPERSIBLE,
	 .defaultText = "[0, 0, 0]", .doc = "attitude, 3-2-1 Euler angles (roll phi, pitch theta, yaw psi)"},
	{.name = "rate", .kind = SS_KEY_VECTOR, .unit = "rad/s", .frame = "B", .flags = SS_KEY_DISPERSIBLE,
	 .defaultText = "[0, 0, 0]", .doc = "body rate (p, q, r)"},
};
const ssKeyTable ssKeys_Initial = {.name = "initial",
                                   .doc = "initial state (default all zero); one of velocity, velocity_E, velocity_B",
                                   .keys = KEYS(kInitialKeys), .atMostOneOf = kVelocityKeys};

/* geometry parts: the keys every part has, then each shape's own */
static const ssKeyDef kSphereKeys[] = {
	{.name = "radius", .kind = SS_KEY_REAL, .unit = "m", .flags = SS_KEY_REQUIRED | POSITIVE, .doc = "radius"},
};
static const ssKeyDef kBoxKeys[] = {
	{.name = "size", .kind = SS_KEY_VECTOR, .unit = "m", .flags = SS_KEY_REQUIRED | POSITIVE,
	 .doc = "full lengths along part x, y, z"},
};
static const ssKeyDef kCapsuleKeys[] = {
	{.name = "radius", .kind = SS_KEY_REAL, .unit = "m", .flags = SS_KEY_REQUIRED | POSITIVE, .doc = "radius"},
	{.name = "length", .kind = SS_KEY_REAL, .unit = "m", .flags = SS_KEY_REQUIRED | SS_KEY_MIN,
	 .doc = "length of the axis segment"},
};
static const ssKeyDef kCylinderKeys[] = {
	{.name = "radius", .kind = SS_KEY_REAL, .unit = "m", .flags = SS_KEY_REQUIRED | POSITIVE, .doc = "radius"},
	{.name = "length", .kind = SS_KEY_REAL, .unit = "m", .flags = SS_KEY_REQUIRED | POSITIVE, .doc = "length along x"},
};
static const char *const kApex[] = {"front", "back", NULL};
static const ssKeyDef kConeKeys[] = {
	{.name = "radius", .kind = SS_KEY_REAL, .unit = "m", .flags = SS_KEY_REQUIRED | POSITIVE, .doc = "base radius"},
	{.name = "length", .kind = SS_KEY_REAL, .unit = "m", .flags = SS_KEY_REQUIRED | POSITIVE, .doc = "length"},
	{.name = "apex", .kind = SS_KEY_ENUM, .values = kApex, .defaultText = "front", .doc = "apex at front (+x) or back (-x)"},
};
static const ssKeyDef kFrustumKeys[] = {
	{.name = "back_radius", .kind = SS_KEY_REAL, .unit = "m", .flags = SS_KEY_REQUIRED | SS_KEY_MIN,
	 .doc = "radius at x = -length/2"},
	{.name = "front_radius", .kind = SS_KEY_REAL, .unit = "m", .flags = SS_KEY_REQUIRED | SS_KEY_MIN,
	 .doc = "radius at x = +length/2"},
	{.name = "length", .kind = SS_KEY_REAL, .unit = "m", .flags = SS_KEY_REQUIRED | POSITIVE, .doc = "length"},
};
static const ssKeyDef kTubeKeys[] = {
	{.name = "inner_radius", .kind = SS_KEY_REAL, .unit = "m", .flags = SS_KEY_REQUIRED | SS_KEY_MIN, .doc = "inner radius"},
	{.name = "outer_radius", .kind = SS_KEY_REAL, .unit = "m", .flags = SS_KEY_REQUIRED | POSITIVE,
	 .doc = "outer radius, more than inner_radius"},
	{.name = "length", .kind = SS_KEY_REAL, .unit = "m", .flags = SS_KEY_REQUIRED | POSITIVE, .doc = "length"},
};
static const ssKeyDef kHullKeys[] = {
	{.name = "points", .kind = SS_KEY_LIST, .item = SS_KEY_VECTOR, .unit = "m", .frame = "part", .flags = SS_KEY_REQUIRED,
	 .minItems = 4, .doc = "at least 4 points [x, y, z]"},
};
static const ssKeyDef kMeshKeys[] = {
	{.name = "file", .kind = SS_KEY_TEXT, .flags = SS_KEY_REQUIRED, .doc = "STL file, relative to the scenario's folder"},
};
static const ssKeyTable kSphere = {.name = "part.sphere", .doc = "sphere", .keys = KEYS(kSphereKeys), .selectValue = "sphere"};
static const ssKeyTable kBox = {.name = "part.box", .doc = "box centred on the part origin", .keys = KEYS(kBoxKeys),
                                .selectValue = "box"};
static const ssKeyTable kCapsule = {.name = "part.capsule", .doc = "capsule along part x", .keys = KEYS(kCapsuleKeys),
                                    .selectValue = "capsule"};
static const ssKeyTable kCylinder = {.name = "part.cylinder", .doc = "solid cylinder along part x",
                                     .keys = KEYS(kCylinderKeys), .selectValue = "cylinder"};
static const ssKeyTable kCone = {.name = "part.cone", .doc = "cone along part x, base at x = -length/2 (apex front)",
                                 .keys = KEYS(kConeKeys), .selectValue = "cone"};
static const ssKeyTable kFrustum = {.name = "part.frustum", .doc = "truncated cone along part x", .keys = KEYS(kFrustumKeys),
                                    .selectValue = "frustum"};
static const ssKeyTable kTube = {.name = "part.tube", .doc = "hollow cylinder along part x", .keys = KEYS(kTubeKeys),
                                 .selectValue = "tube"};
static const ssKeyTable kHull = {.name = "part.hull", .doc = "convex hull of points", .keys = KEYS(kHullKeys),
                                 .selectValue = "hull"};
static const ssKeyTable kMesh = {.name = "part.mesh", .doc = "triangle mesh", .keys = KEYS(kMeshKeys), .selectValue = "mesh"};
/* the shapes in the order of kShapeVariants (bodies.c maps an index to a shape kind) */
static const char *const kShapes[] = {"sphere", "box", "capsule", "cylinder", "cone", "frustum", "tube", "hull", "mesh", NULL};
static const ssKeyTable *const kShapeVariants[] = {&kSphere, &kBox, &kCapsule, &kCylinder, &kCone,
                                                   &kFrustum, &kTube, &kHull, &kMesh};
static const ssKeyDef kPartKeys[] = {
	{.name = "shape", .kind = SS_KEY_ENUM, .values = kShapes, .flags = SS_KEY_REQUIRED, .doc = "the primitive"},
	{.name = "name", .kind = SS_KEY_TEXT, .defaultText = "<shape>_<index>", .doc = "part name, unique in the body"},
	{.name = "position", .kind = SS_KEY_VECTOR, .unit = "m", .frame = "B", .defaultText = "[0, 0, 0]",
	 .doc = "part origin from the CG"},
	{.name = "euler", .kind = SS_KEY_VECTOR, .unit = "rad", .frame = "part relative to B", .defaultText = "[0, 0, 0]",
	 .doc = "part orientation, 3-2-1 Euler angles (roll, pitch, yaw)"},
};
const ssKeyTable ssKeys_Part = {.name = "part",
                                .doc = "a geometry primitive in the body frame (not dispersed)",
                                .keys = KEYS(kPartKeys),
                                .select = SS_SELECT_BY_VALUE,
                                .selectKey = "shape",
                                .variants = kShapeVariants,
                                .variantCount = (int)(sizeof kShapeVariants / sizeof kShapeVariants[0])};

static const ssKeyDef kBodyKeys[] = {
	{.name = "name", .kind = SS_KEY_BODY, .flags = SS_KEY_REQUIRED, .doc = "body name, unique (letters, digits, '_' and '-')"},
	{.name = "mass", .kind = SS_KEY_REAL, .unit = "kg", .flags = SS_KEY_REQUIRED | SS_KEY_DISPERSIBLE | POSITIVE, .doc = "mass"},
	{.name = "inertia", .kind = SS_KEY_SECTION, .child = &ssKeys_Inertia, .flags = SS_KEY_REQUIRED,
	 .doc = "inertia about the CG in body axes; products Ixy = +sum(m x y) (NESC convention)"},
	{.name = "initial", .kind = SS_KEY_SECTION, .child = &ssKeys_Initial,
	 .doc = "initial state (default all zero); one of velocity, velocity_E, velocity_B"},
	{.name = "separation_plane", .kind = SS_KEY_REAL, .unit = "m", .frame = "B",
	 .doc = "station of the separation plane along the body x axis from the CG (rel.gap)"},
	{.name = "geometry", .kind = SS_KEY_LIST, .item = SS_KEY_SECTION, .child = &ssKeys_Part,
	 .doc = "geometry parts for clearance and contact"},
};
const ssKeyTable ssKeys_Body = {.name = "body", .doc = "a rigid body (stage)", .keys = KEYS(kBodyKeys)};

/* ---- contact, coning, requirements, Monte Carlo ------------------------------------ */

static const char *const kContactModes[] = {"none", "stop", "record", "force", NULL};
static const ssKeyDef kContactKeys[] = {
	{.name = "mode", .kind = SS_KEY_ENUM, .values = kContactModes, .defaultText = "record with geometry, else none",
	 .doc = "none | stop (end the run at first contact) | record | force"},
	{.name = "never_touch", .kind = SS_KEY_LIST, .item = SS_KEY_PAIR,
	 .doc = "body pairs that cannot touch: no clearance, no contact, no cost"},
};
const ssKeyTable ssKeys_Contact = {.name = "contact", .doc = "contact handling", .keys = KEYS(kContactKeys)};

static const ssKeyDef kConingKeys[] = {
	{.name = "min_spin_ratio", .kind = SS_KEY_REAL, .unit = "1", .flags = SS_KEY_MIN, .defaultText = "0.1",
	 .doc = "spin rate over transverse rate"},
	{.name = "min_spin_rate", .kind = SS_KEY_REAL, .unit = "rad/s", .flags = SS_KEY_MIN, .defaultText = "30 deg/s",
	 .doc = "spin rate floor"},
};
const ssKeyTable ssKeys_Coning = {.name = "coning",
                                  .doc = "when the coning angle (eq 30) applies: |p| >= max(min_spin_ratio |wT|, min_spin_rate)",
                                  .keys = KEYS(kConingKeys)};

static const ssKeyDef kClearanceReqKeys[] = {
	{.name = "min_clearance", .kind = SS_KEY_REAL, .unit = "m", .flags = SS_KEY_REQUIRED, .doc = "least clearance allowed"},
	{.name = "pair", .kind = SS_KEY_PAIR, .defaultText = "the least over every pair",
	 .doc = "the body pair whose own clearance is checked"},
};
static const ssKeyDef kTipoffReqKeys[] = {
	{.name = "max_tipoff_rate", .kind = SS_KEY_REAL, .unit = "rad/s", .flags = SS_KEY_REQUIRED | SS_KEY_MIN,
	 .doc = "largest tip-off rate allowed"},
	{.name = "body", .kind = SS_KEY_BODY, .defaultText = "every body", .doc = "body checked"},
};
static const ssKeyDef kConingReqKeys[] = {
	{.name = "max_coning", .kind = SS_KEY_REAL, .unit = "rad", .flags = SS_KEY_REQUIRED | SS_KEY_MIN,
	 .doc = "largest coning angle allowed"},
	{.name = "body", .kind = SS_KEY_BODY, .defaultText = "every body", .doc = "body checked"},
};
static const ssKeyDef kDistanceReqKeys[] = {
	{.name = "min_distance", .kind = SS_KEY_REAL, .unit = "m", .flags = SS_KEY_REQUIRED | SS_KEY_MIN,
	 .doc = "least CG distance allowed"},
	{.name = "at", .kind = SS_KEY_REAL, .unit = "s", .flags = SS_KEY_MIN, .defaultText = "time.end",
	 .doc = "time of the check (in [0, end])"},
};
static const ssKeyTable kClearanceReq = {.name = "requirement.clearance", .doc = "minimum clearance between the stages",
                                         .keys = KEYS(kClearanceReqKeys), .selectValue = "clearance"};
static const ssKeyTable kTipoffReq = {.name = "requirement.tipoff", .doc = "maximum tip-off rate",
                                      .keys = KEYS(kTipoffReqKeys), .selectValue = "tipoff"};
static const ssKeyTable kConingReq = {.name = "requirement.coning", .doc = "maximum coning angle",
                                      .keys = KEYS(kConingReqKeys), .selectValue = "coning"};
static const ssKeyTable kDistanceReq = {.name = "requirement.distance", .doc = "minimum separation distance at a time",
                                        .keys = KEYS(kDistanceReqKeys), .selectValue = "distance"};
static const ssKeyTable kNoContactReq = {.name = "requirement.no_contact", .doc = "no contact at all",
                                         .selectValue = "no_contact"};
/* the kinds in the order of kRequirementVariants (sections.c maps an index to an ssReqKind) */
static const char *const kRequirementKinds[] = {"clearance", "tipoff", "coning", "distance", "no_contact", NULL};
static const ssKeyTable *const kRequirementVariants[] = {&kClearanceReq, &kTipoffReq, &kConingReq, &kDistanceReq,
                                                         &kNoContactReq};
static const ssKeyDef kRequirementKeys[] = {
	{.name = "name", .kind = SS_KEY_TEXT, .flags = SS_KEY_REQUIRED,
	 .doc = "the requirement's name (labels its verdict); a kind's name gives that kind"},
	{.name = "kind", .kind = SS_KEY_ENUM, .values = kRequirementKinds,
	 .defaultText = "the name when it is a kind, else the one limit key given", .doc = "the requirement's kind"},
};
const ssKeyTable ssKeys_Requirement = {.name = "requirement",
                                       .doc = "a pass criterion: a free name and one limit key (min_clearance, "
                                              "max_tipoff_rate, max_coning, min_distance), or kind: no_contact",
                                       .keys = KEYS(kRequirementKeys),
                                       .select = SS_SELECT_BY_LIMIT,
                                       .selectKey = "kind",
                                       .variants = kRequirementVariants,
                                       .variantCount = (int)(sizeof kRequirementVariants / sizeof kRequirementVariants[0])};

static const char *const kSampling[] = {"mc", "lhs", NULL};
static const ssKeyDef kMonteCarloKeys[] = {
	{.name = "runs", .kind = SS_KEY_INT, .flags = SS_KEY_MIN | SS_KEY_MAX, .minValue = 1, .maxValue = 2147483647.0,
	 .defaultText = "100", .doc = "number of runs"},
	{.name = "seed", .kind = SS_KEY_INT, .flags = SS_KEY_MIN | SS_KEY_MAX, .minValue = 0,
	 .maxValue = 18446744073709551615.0, .defaultText = "1", .doc = "random seed, 0 .. 2^64-1"},
	{.name = "sampling", .kind = SS_KEY_ENUM, .values = kSampling, .defaultText = "mc",
	 .doc = "mc (plain random) or lhs (Latin hypercube)"},
	{.name = "run_timeout", .kind = SS_KEY_REAL, .unit = "s", .flags = POSITIVE, .defaultText = "60 s",
	 .doc = "wall time per run before its worker is stopped"},
	{.name = "envelope_step", .kind = SS_KEY_REAL, .unit = "s", .flags = POSITIVE,
	 .defaultText = "the larger of time.output_step and time.end / 100", .doc = "time step of envelope.csv"},
};
const ssKeyTable ssKeys_MonteCarlo = {.name = "monte_carlo", .doc = "Monte Carlo defaults (the command line overrides)",
                                      .keys = KEYS(kMonteCarloKeys)};

/* ---- the value grammar: dispersions and tables ------------------------------------- */

static const char *const kDists[] = {"normal", "uniform", "truncnormal", "fixed", NULL};
static const ssKeyDef kDispersionKeys[] = {
	{.name = "nominal", .kind = SS_KEY_REAL, .flags = SS_KEY_REQUIRED | SS_KEY_VALUE_UNIT,
	 .doc = "nominal value (the value of a single run)"},
	{.name = "tol", .kind = SS_KEY_REAL, .flags = SS_KEY_VALUE_UNIT | SS_KEY_PERCENT | SS_KEY_MIN,
	 .doc = "tolerance, absolute or \"5 %\" of the nominal (at `sigma` sigma for normal, half width for uniform; "
	        "required unless dist is fixed)"},
	{.name = "sigma", .kind = SS_KEY_REAL, .unit = "1", .flags = POSITIVE, .defaultText = "3",
	 .doc = "sigma level of the tolerance"},
	{.name = "dist", .kind = SS_KEY_ENUM, .values = kDists, .defaultText = "normal", .doc = "distribution"},
	{.name = "lo", .kind = SS_KEY_REAL, .flags = SS_KEY_VALUE_UNIT, .defaultText = "the parameter's bound",
	 .doc = "lower truncation bound (truncnormal)"},
	{.name = "hi", .kind = SS_KEY_REAL, .flags = SS_KEY_VALUE_UNIT, .defaultText = "the parameter's bound",
	 .doc = "upper truncation bound (truncnormal)"},
	{.name = "shared", .kind = SS_KEY_BOOL, .defaultText = "false",
	 .doc = "all copies of a replicated mechanism share one draw"},
	{.name = "group", .kind = SS_KEY_TEXT, .doc = "correlation group name"},
	{.name = "rho", .kind = SS_KEY_REAL, .unit = "1", .flags = SS_KEY_MIN | SS_KEY_MAX, .minValue = -1, .maxValue = 1,
	 .defaultText = "1 with a group", .doc = "correlation with the group's common factor"},
};
const ssKeyTable ssKeys_Dispersion = {.name = "dispersion", .doc = "a dispersed value for Monte Carlo",
                                      .keys = KEYS(kDispersionKeys)};

static const ssKeyDef kTableFileKeys[] = {
	{.name = "file", .kind = SS_KEY_TEXT, .flags = SS_KEY_REQUIRED, .doc = "CSV file, relative to the scenario's folder"},
};
const ssKeyTable ssKeys_TableFile = {
	.name = "table file",
	.doc = "a CSV file relative to the scenario's folder; an optional header row may give units as name[unit]",
	.keys = KEYS(kTableFileKeys)};

/* ---- plugin uses and the integrator ------------------------------------------------- */

static const ssKeyDef kAtolKeys[] = {
	{.name = "position", .kind = SS_KEY_REAL, .unit = "m", .flags = POSITIVE, .doc = "CG position of every body"},
	{.name = "attitude", .kind = SS_KEY_REAL, .unit = "1", .flags = POSITIVE, .doc = "quaternion components"},
	{.name = "velocity", .kind = SS_KEY_REAL, .unit = "m/s", .frame = "B", .flags = POSITIVE, .doc = "CG velocity"},
	{.name = "rate", .kind = SS_KEY_REAL, .unit = "rad/s", .frame = "B", .flags = POSITIVE, .doc = "body rate"},
	{.name = "other", .kind = SS_KEY_REAL, .unit = "1", .flags = POSITIVE, .defaultText = "the integrator's atol default",
	 .doc = "the plugins' own states, and the default of every kind left out"},
};
const ssKeyTable ssKeys_Atol = {.name = "integrator.atol", .doc = "absolute tolerance per kind of state, each > 0",
                                .keys = KEYS(kAtolKeys)};

static const ssKeyDef kPluginUseKeys[] = {
	{.name = "plugin", .kind = SS_KEY_TEXT, .flags = SS_KEY_REQUIRED, .doc = "plugin name"},
	{.name = "name", .kind = SS_KEY_TEXT, .defaultText = "the plugin name, then _2, _3 ...",
	 .doc = "instance name, unique in the scenario"},
	{.name = "count", .kind = SS_KEY_INT, .flags = SS_KEY_MIN, .minValue = 1, .defaultText = "1",
	 .doc = "copies replicated around the body x axis (at most the plugin's maxCopies)"},
};
const ssKeyTable ssKeys_PluginUse = {.name = "plugin use",
                                     .doc = "a plugin use {plugin: NAME, name, count, ...parameters}",
                                     .keys = KEYS(kPluginUseKeys), .open = 1};

static const ssKeyDef kIntegratorKeys[] = {
	{.name = "plugin", .kind = SS_KEY_TEXT, .defaultText = "dopri5", .doc = "plugin name"},
};
const ssKeyTable ssKeys_Integrator = {.name = "integrator",
                                      .doc = "the ODE integrator plugin and its settings (default: dopri5 with its defaults)",
                                      .keys = KEYS(kIntegratorKeys), .open = 1};

/* ---- the top level ---------------------------------------------------------------- */

static const ssKeyDef kScenarioKeys[] = {
	{.name = "name", .kind = SS_KEY_TEXT, .defaultText = "the file name without extension", .doc = "scenario name"},
	{.name = "description", .kind = SS_KEY_TEXT, .doc = "free text"},
	{.name = "plugin_paths", .kind = SS_KEY_TEXT, .flags = SS_KEY_ONE_OR_LIST,
	 .doc = "extra plugin folders, relative to the scenario's folder, searched first"},
	{.name = "time", .kind = SS_KEY_SECTION, .child = &ssKeys_Time, .flags = SS_KEY_REQUIRED, .doc = "simulated time"},
	{.name = "bodies", .kind = SS_KEY_LIST, .item = SS_KEY_SECTION, .child = &ssKeys_Body, .flags = SS_KEY_REQUIRED,
	 .minItems = 1, .maxItems = SS_MAX_BODIES, .doc = "the rigid bodies (stages)"},
	{.name = "relative", .kind = SS_KEY_PAIR, .flags = SS_KEY_ONE_OR_LIST, .maxItems = SS_MAX_REL_PAIRS,
	 .defaultText = "the first two bodies",
	 .doc = "body pair(s) for relative outputs (of several, the first's outputs are rel.*, the others' rel.<a>-<b>.*)"},
	{.name = "integrator", .kind = SS_KEY_PLUGIN, .pluginKind = SS_PLUGIN_INTEGRATOR, .defaultText = "dopri5",
	 .doc = "the ODE integrator plugin and its settings"},
	{.name = "mechanisms", .kind = SS_KEY_PLUGINS, .pluginKind = SS_PLUGIN_MECHANISM,
	 .doc = "separation mechanisms (plugin uses)"},
	{.name = "forces", .kind = SS_KEY_PLUGINS, .pluginKind = SS_PLUGIN_FORCE, .doc = "force models (plugin uses)"},
	{.name = "contact", .kind = SS_KEY_SECTION, .child = &ssKeys_Contact, .doc = "contact handling"},
	{.name = "coning", .kind = SS_KEY_SECTION, .child = &ssKeys_Coning,
	 .doc = "when the coning angle (eq 30) applies: |p| >= max(min_spin_ratio |wT|, min_spin_rate)"},
	{.name = "requirements", .kind = SS_KEY_LIST, .item = SS_KEY_SECTION, .child = &ssKeys_Requirement,
	 .doc = "pass criteria of a run"},
	{.name = "monte_carlo", .kind = SS_KEY_SECTION, .child = &ssKeys_MonteCarlo,
	 .doc = "Monte Carlo defaults (the command line overrides)"},
};
const ssKeyTable ssKeys_Scenario = {.name = "scenario",
                                    .doc = "a stagesep scenario (docs/scenario.md); numbers are SI or \"value unit\" strings",
                                    .keys = KEYS(kScenarioKeys)};

/* ---- look-ups ----------------------------------------------------------------------- */

const ssKeyDef *ssKeys_Find(const ssKeyTable *t, const char *name)
{
	for (int i = 0; t && i < t->count; ++i)
		if (!strcmp(t->keys[i].name, name) || (t->keys[i].alias && !strcmp(t->keys[i].alias, name))) return &t->keys[i];
	return NULL;
}

int ssKeys_ValueCount(const ssKeyDef *k)
{
	int n = 0;
	while (k && k->values && k->values[n]) ++n;
	return n;
}

int ssKeys_ValueIndex(const ssKeyDef *k, const char *text)
{
	for (int i = 0; k && k->values && k->values[i]; ++i)
		if (strcasecmp(text, k->values[i]) == 0) return i;
	return -1;
}

const ssKeyTable *ssKeys_Variant(const ssKeyTable *t, const char *value)
{
	for (int i = 0; t && i < t->variantCount; ++i)
		if (strcasecmp(t->variants[i]->selectValue, value) == 0) return t->variants[i];
	return NULL;
}
