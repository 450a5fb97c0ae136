/*
 * Convex shapes by support function, GJK distance and libccd penetration depth (issue 4).
 * Internal to core/src/contact. All lengths m; "local" is the shape's own frame, "world"
 * the frame the pose maps into (E in queries). Axis of revolution: local x.
 */
#ifndef SS_CONTACT_CONVEX_H
#define SS_CONTACT_CONVEX_H

typedef enum ssCvxKind {
	SS_CVX_SPHERE = 1, /**< a = radius */
	SS_CVX_BOX,        /**< a, b, c = half extents along x, y, z */
	SS_CVX_CAPSULE,    /**< a = radius, h = half length of the axis segment */
	SS_CVX_CYLINDER,   /**< a = radius, h = half length */
	SS_CVX_FRUSTUM,    /**< a = radius at x = -h, b = radius at x = +h, h = half length */
	SS_CVX_POINTS,     /**< convex hull of pts[npts] (hull, convex mesh, triangle, wedge) */
	SS_CVX_RECT,       /**< meridian rectangle of a tube: x in [-h, h], radius [a, b] at angle c;
	                        own[0], own[1] must hold cos c, sin c */
} ssCvxKind;

typedef struct ssCvx {
	ssCvxKind kind;
	double a, b, c, h;
	const double *pts; /**< POINTS: npts x 3, local frame */
	int npts;
	double own[8 * 3]; /**< storage for small point sets (wedge pieces, triangles) */
	/* pose: world = R * local + p */
	double R[3][3];
	double p[3];
	int curved;        /**< 1 for shapes with curved faces (depth: MPR and EPA both tried) */
} ssCvx;

/** Support point in world coordinates for world direction d (any length). */
void ssCvx_Support(const ssCvx *s, const double d[3], double out[3]);
/** A world point inside the shape (its local origin or points centroid). */
void ssCvx_Center(const ssCvx *s, double out[3]);

typedef struct ssGjkResult {
	double distance; /**< >= 0; 0 with overlap = 1 when the shapes intersect */
	int overlap;
	double pa[3], pb[3]; /**< nearest points, world (undefined on overlap) */
	int iterations;
	/** unit direction (A to B) of the best separating axis seen: the gap along it,
	 *  -(h_A(axis) + h_B(-axis)), is the certified lower bound GJK stopped on (equal to the
	 *  reported distance after a polish); zero when no separating axis was seen */
	double axis[3];
} ssGjkResult;

/** GJK distance (Johnson-type closest-point subalgorithm, Voronoi-region form). dir0 is an
 *  optional first search direction (A minus B); NULL: centre difference. Converges when the
 *  gap between the upper bound |v| and the lower bound v.w/|v| is below 1e-12 m + 1e-12 |v|. */
void ssGjk_Distance(const ssCvx *A, const ssCvx *B, const double dir0[3], ssGjkResult *r);
/** The same without the dual polish when GJK stalls near a long edge or face: faster, error
 *  up to ~1e-8 m there (used for the coarse samples of the tube search). */
void ssGjk_DistanceFast(const ssCvx *A, const ssCvx *B, const double dir0[3], ssGjkResult *r);

/** Penetration of two intersecting shapes through libccd (MPR and EPA, the smaller depth).
 *  Returns 0 and fills depth (m, > 0), dir (unit, world: translating B by depth along dir
 *  separates them, i.e. the normal from A towards B) and pos (world contact point); -1 when
 *  libccd finds no intersection. */
int ssCvx_Penetration(const ssCvx *A, const ssCvx *B, double *depth, double dir[3], double pos[3]);

/** libccd's MPR intersection test: 1 when the shapes intersect or touch (an independent
 *  check of a GJK verdict). */
int ssCvx_Intersect(const ssCvx *A, const ssCvx *B);

/** Separating-axis depth along unit n (world): h_A(n) + h_B(-n), the translation of B along n
 *  that makes n a separating direction; an upper bound of the penetration depth, equal to it
 *  at the best n. pa, pb: supporting points of A along n and of B along -n. */
double ssCvx_SepDepth(const ssCvx *A, const ssCvx *B, const double n[3], double pa[3], double pb[3]);

/** Sets the pose from a rotation and a translation. */
void ssCvx_SetPose(ssCvx *s, const double R[3][3], const double p[3]);

#endif
