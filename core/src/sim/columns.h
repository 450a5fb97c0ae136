/*
 * The history's columns (history.csv, the recorder's header): one table of every quantity
 * the core writes, with its unit, frame and the pattern its name follows, shared by the
 * writer (sim.c) and the readers (the Monte Carlo envelope, the figures), so a name lives in
 * one place. Plugin channels ("<instance>.<channel>[unit]") are not in it: the plugins name
 * them.
 *
 * Name patterns, by scope:
 *   SS_HIST_RUN        "<leaf>[unit]"                       time[s]
 *   SS_HIST_BODY       "<body>.<leaf>[unit]"                stage1.tipoff[rad/s]
 *   SS_HIST_REL        first pair "rel.<leaf>[unit]", each further pair
 *                      "rel.<a>-<b>.<leaf>[unit]"          rel.distance[m], rel.core-b1.gap[m]
 *   SS_HIST_CLEARANCE  overall "clearance[m]", per body pair "clearance.<a>-<b>[m]"
 * The writer emits them in table order within each scope: time, then per body its columns,
 * then per relative pair its columns, then the clearances, then the channels.
 */
#ifndef SS_COLUMNS_H
#define SS_COLUMNS_H

#include <stddef.h>

typedef enum ssHistScope { SS_HIST_RUN, SS_HIST_BODY, SS_HIST_REL, SS_HIST_CLEARANCE } ssHistScope;

/** The physically possible range of a quantity (envelope bounds, axis limits). */
typedef enum ssHistRange {
	SS_RANGE_SIGNED,     /**< any real */
	SS_RANGE_MAGNITUDE,  /**< >= 0 */
	SS_RANGE_ANGLE_PI,   /**< an angle in [0, pi] */
	SS_RANGE_HALF_PI,    /**< an angle in [0, pi/2] (the coning angle: atan2 of two magnitudes) */
} ssHistRange;

/** The columns, in the order they are written within their scope. */
typedef enum ssHistId {
	SS_HC_TIME,
	/* per body */
	SS_HC_X, SS_HC_Y, SS_HC_Z, SS_HC_PHI, SS_HC_THETA, SS_HC_PSI, SS_HC_U, SS_HC_V, SS_HC_W, SS_HC_P, SS_HC_Q,
	SS_HC_R, SS_HC_MASS, SS_HC_TIPOFF, SS_HC_CONING, SS_HC_PHI_UNWRAPPED, SS_HC_PSI_UNWRAPPED, SS_HC_AX, SS_HC_AY,
	SS_HC_AZ, SS_HC_LATERAL_ACCELERATION, SS_HC_PDOT, SS_HC_QDOT, SS_HC_RDOT, SS_HC_ANGULAR_ACCELERATION,
	/* per relative pair */
	SS_HC_REL_DX, SS_HC_REL_DY, SS_HC_REL_DZ, SS_HC_REL_DISTANCE, SS_HC_REL_AXIAL, SS_HC_REL_DVX, SS_HC_REL_DVY,
	SS_HC_REL_DVZ, SS_HC_REL_SPEED, SS_HC_REL_AXIAL_VELOCITY, SS_HC_REL_GAP, SS_HC_REL_AXIS_ANGLE,
	SS_HC_REL_ROTATION_ANGLE,
	/* clearance: overall, and per body pair with the same entry */
	SS_HC_CLEARANCE,
	SS_HC_COUNT
} ssHistId;

typedef struct ssHistColumn {
	ssHistId id;
	ssHistScope scope;
	const char *leaf;    /**< the quantity's own name ("tipoff", "distance") */
	const char *unit;    /**< SI unit as written in the header ("rad/s") */
	const char *frame;   /**< E, B, "A's x axis", "" for frame-free quantities */
	ssHistRange range;
	const char *name;    /**< the whole name of the run column, the first pair's and the
	                          overall clearance's ("time[s]", "rel.distance[m]", "clearance[m]");
	                          for a body column the part after "<body>." ("x[m]") */
	const char *meaning; /**< one line for docs and figure legends */
} ssHistColumn;

/** The table entry of id (never NULL for id < SS_HC_COUNT). */
const ssHistColumn *ssHist_Column(ssHistId id);

/** Scope-independent name: the run column's, the first relative pair's, the overall
 *  clearance's, or for a body column its part after "<body>." ("tipoff[rad/s]"). */
const char *ssHist_Name(ssHistId id);

/** The whole column name for an owner: the body's name (SS_HIST_BODY), the pair's name
 *  "<a>-<b>" (SS_HIST_REL: a further pair; SS_HIST_CLEARANCE: a body pair), NULL for the
 *  run column, the first relative pair and the overall clearance. Writes buf; returns it, or
 *  NULL when it does not fit. */
const char *ssHist_Format(ssHistId id, const char *owner, char *buf, size_t size);

/** The table entry a history column name follows, NULL when it is none of the core's (a
 *  plugin channel, or not a history name at all). *owner gets the body or pair name it
 *  carries ("" for the run column, the first pair and the overall clearance). The unit must
 *  be the table's. */
const ssHistColumn *ssHist_Find(const char *name, char *owner, size_t ownerSize);

/** The number of table columns in a scope (SS_HIST_BODY: a body's, SS_HIST_REL: a relative
 *  pair's). */
int ssHist_ScopeCount(ssHistScope scope);

/** The number of the table's columns a run writes, its plugin channels aside: time, every
 *  body's, every relative pair's (the first pair when there are two bodies or more, which is
 *  the scenario's relPairs[0] or the implicit first two bodies), the overall clearance when
 *  geometry is tracked and one per tracked body pair. The scenario's history-size limit counts
 *  with it before any plugin exists; sim.c's buildColumns writes that many (tests/results/
 *  test_columns.c counts them in the examples' headers). */
int ssHist_RunColumnCount(int bodyCount, int relPairCount, int hasGeometry, int clearancePairCount);

#endif
