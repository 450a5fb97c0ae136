/*
 * Stage geometry, contacts and clearance (issue 4), in two objects:
 *   ssShapes    the bodies' parts built from the scenario: shapes checked, STL meshes read
 *               and classified (hull or shell), hull points, bounding balls. Immutable once
 *               built; built once per scenario (ssShapes_OfScenario keeps it in the scenario)
 *               and shared read-only by every run, in any thread or forked process.
 *   ssGeometry  one run's (one thread's) query state over shapes: the parts' poses, ODE
 *               geoms of the primitives, the pair list, the pair settings and statistics.
 *               Cheap to create (no file read, nothing rebuilt); mutable: one per thread.
 * No dispersion can vary a geometry value (ssValuePlace has no geometry place), so every
 * run of a campaign has the same shapes; one that could would need its own ssShapes_Build.
 */
#ifndef SS_CONTACT_H
#define SS_CONTACT_H

#include "scenario/scenario.h"

typedef struct ssGeometry ssGeometry;

typedef struct ssClearance {
	double distance;       /**< signed minimum distance, m: > 0 gap, < 0 penetration depth */
	int bodyA, bodyB;      /**< the body pair that reached it */
	int partA, partB;      /**< part indices within those bodies */
	double pointA[3];      /**< nearest (or deepest) point on A, m, E */
	double pointB[3];      /**< on B, m, E */
	double normal[3];      /**< unit, E, from A to B */
} ssClearance;

typedef struct ssShapes ssShapes;

/** Builds the shapes of every body's parts (reads the STL files). NULL with a diag message
 *  on failure (a bad dimension, an STL unreadable, out of memory); NULL without a message
 *  when no body has geometry. The result reads s's part names: s must outlive it. */
ssShapes *ssShapes_Build(const ssScenario *s, ssDiag *diag);
void ssShapes_Destroy(ssShapes *sh);

/** The shapes of s, built on the first call and kept in s (ssScenario.builtGeometry) until
 *  ssScenario_Destroy: later calls, in this process or in processes forked after the first,
 *  return them without building (no STL read). Safe from several threads at once (one
 *  build is kept). NULL as ssShapes_Build (a failed build is not kept: the next call tries
 *  again and reports again). The caller must not destroy the result. */
const ssShapes *ssShapes_OfScenario(const ssScenario *s, ssDiag *diag);

/** The ball that holds every point of body b's part i (for a mesh its vertices' centroid and
 *  the largest distance of a vertex from it): centre in the body frame (m, B) and radius (m).
 *  For bounds on how fast a part moves (certified clearance skipping). 0, or -1 for an index
 *  out of range. */
int ssShapes_PartBall(const ssShapes *sh, int body, int part, double centreB[3], double *radius);

/** A geometry over shapes (borrowed: sh must outlive it; nothing in sh is written, so any
 *  number of geometries in any threads may share one ssShapes). Nothing is read from files
 *  or rebuilt: the parts are copied with their mesh and hull arrays shared, the ODE geoms
 *  of the primitives created. NULL when out of memory. Call ssContact_InitThread first. */
ssGeometry *ssGeometry_Create(const ssShapes *sh);

/** ssShapes_Build and ssGeometry_Create in one, the geometry owning its shapes (a test or a
 *  single query). NULL with a diag message on failure, NULL without one when no body has
 *  geometry. Call ssContact_InitThread first. */
ssGeometry *ssCreateGeometry(const ssScenario *s, ssDiag *diag);
/** Frees g (and its shapes when ssCreateGeometry built them). */
void ssGeometry_Destroy(ssGeometry *g);

/** Once per process (dInitODE2) and once per thread that collides (dAllocateODEDataForThread). */
void ssContact_InitProcess(void);
void ssContact_InitThread(void);

/**
 * Clearance between bodies at poses: position[b] (m, E) and dcm[b] (B to E). Over every body
 * pair that both have geometry. Fills *out. When contacts is non-NULL and the bodies overlap,
 * also fills up to maxContacts contacts (ODE's point, normal, depth); returns their count.
 */
int ssGeometry_Query(ssGeometry *g, const double (*position)[3], const double (*dcm)[3][3],
                     ssClearance *out, ssContact *contacts, int maxContacts);

/* ---- per body pair (issue 15) ----------------------------------------------------------- */

/** Body pairs that never touch (the scenario's contact.never_touch): every later query leaves
 *  their part pairs out (no distance, no contact), so they cost nothing. pairs[k] = {a, b},
 *  either order. Replaces an earlier list. Returns 0, or -1 for a body index out of range or
 *  a = b (nothing is changed then). */
int ssGeometry_SetIgnoredPairs(ssGeometry *g, int count, const int (*pairs)[2]);

/** Body pairs whose own minimum distance every ssGeometry_QueryPairs reports, in this order
 *  (pairs[k] = {a, b}, either order; an ignored pair is refused). Returns 0, or -1 with
 *  nothing changed. */
int ssGeometry_SetTrackedPairs(ssGeometry *g, int count, const int (*pairs)[2]);

/**
 * ssGeometry_Query that also fills pairOut[k] (when non-NULL) with the clearance of tracked
 * pair k alone: its exact minimum over the pair's part pairs (bodyA < bodyB as stored; a pair
 * with no geometry on a side keeps distance HUGE_VAL and parts -1). Part pairs whose bounding
 * balls are farther apart than both the overall minimum and their body pair's minimum so far
 * are not computed. *out is exactly what ssGeometry_Query returns.
 */
int ssGeometry_QueryPairs(ssGeometry *g, const double (*position)[3], const double (*dcm)[3][3],
                          ssClearance *out, ssClearance *pairOut, ssContact *contacts, int maxContacts);

/** How far above the true minimum the rim circle terms' certified search (a solid of
 *  revolution against a tube, docs/contact.md) may stop, for values that need less than the
 *  searches' own 1e-12 m: every later query of g returns, for such a term, a distance that is
 *  attained (never below the true one) and at most `metres` above it. Other paths keep their
 *  own bounds. 0 (the default), a negative or a non-finite value: the searches' own. A Monte
 *  Carlo worker's envelope samples in skipped steps (sim.c, sampleClearance) set it around
 *  their query and reset it to 0. */
void ssGeometry_SetSearchTolerance(ssGeometry *g, double metres);

/* ---- appended by issue 4 (contact owner) ---------------------------------------------- */

/** Loads an STL file, ASCII or binary (told apart by the binary size rule 84 + 50 n).
 *  Coordinates are metres in the part frame. Returns the triangle count and a new array
 *  *tris of 9 doubles per triangle (caller frees), or -1 with a message in err. */
int ssContact_LoadStl(const char *path, double **tris, char *err, size_t errSize);

/** Number of meridian samples of the tube search and wedge pieces of a tube-tube pair. */
#define SS_TUBE_SAMPLES 36
#define SS_TUBE_PIECES 64

/** Query statistics since creation (for benchmarks): GJK and libccd calls. */
typedef struct ssGeometryStats {
	long queries;
	long gjkCalls;
	long penetrationCalls;
	/* appended by issue 12 (speed): how the convex-against-tube pairs were answered */
	long tubeSor;     /**< solid of revolution, exact INNER/BEYOND class */
	long tubeBore;    /**< other convex part, bore / beyond-end fast path */
	long tubeGeneral; /**< the GJK meridian search */
	long tubeDepth;   /**< overlapping: escape depth (each costs many apart tests) */
	long rimEvals;    /**< rim circle term values (closed form or point GJK) */
	long searchCapped;/**< 1-D searches stopped at their budget: the value kept is not
	                       certified exact (docs/contact.md, "Search budgets") */
} ssGeometryStats;
void ssGeometry_Stats(const ssGeometry *g, ssGeometryStats *out);

/** Switches the exact fast paths of convex-against-tube clearance on (default) or off, so a
 *  test can compare them with the general meridian search. Process-wide. */
void ssContact_SetTubeFastPaths(int on);

/** Query profile for benchmarks (issue 12: "mean us per query by path"). While profiling is
 *  on (process-wide switch, off by default: a clock read per part pair costs ~50 ns), every
 *  query and every part pair evaluated in it is timed (wall clock) and counted by the path
 *  that answered the pair; the totals are per thread (each worker thread or process keeps
 *  its own) and cover every geometry object the thread queried since the last reset. */
typedef enum ssContactPath {
	SS_PATH_SOR,     /**< solid of revolution against a tube: exact INNER / BEYOND classes */
	SS_PATH_BORE,    /**< other convex part against a tube: bore / beyond-end fast path */
	SS_PATH_GENERAL, /**< convex against tube: the meridian search (also tube against tube) */
	SS_PATH_DEPTH,   /**< convex against tube, overlapping: the escape depth */
	SS_PATH_CONVEX,  /**< convex against convex (GJK, libccd depth), mesh triangles */
	SS_PATH_COUNT
} ssContactPath;
typedef struct ssContactProfile {
	long queries;                      /**< ssGeometry_Query / QueryPairs calls */
	double querySeconds;               /**< their wall time, s */
	long pairs[SS_PATH_COUNT];         /**< part pairs evaluated, by answering path */
	double pairSeconds[SS_PATH_COUNT]; /**< their wall time, s */
} ssContactProfile;
void ssContact_SetProfiling(int on);
/** This thread's totals since its last ssContact_ResetProfile. */
void ssContact_GetProfile(ssContactProfile *out);
void ssContact_ResetProfile(void);
/** "sor", "bore", "general", "depth", "convex". */
const char *ssContact_PathName(ssContactPath path);

/** A test hook: every 1-D clearance search (rim circle terms, rim radii) stops after this
 *  many values (counted in searchCapped); 0: their own budgets. Process-wide. */
void ssContact_SetSearchBudget(int values);

#endif
