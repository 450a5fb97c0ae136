/*
 * The history's column table (sim/columns.h): the names sim.c writes and the envelope and
 * figures read.
 */
#include "sim/columns.h"

#include <stdio.h>
#include <string.h>

#define BODY(id, leaf, unit, frame, range, meaning) {id, SS_HIST_BODY, leaf, unit, frame, range, leaf "[" unit "]", meaning}
#define REL(id, leaf, unit, frame, range, meaning) {id, SS_HIST_REL, leaf, unit, frame, range, "rel." leaf "[" unit "]", meaning}

static const ssHistColumn kColumns[SS_HC_COUNT] = {
    {SS_HC_TIME, SS_HIST_RUN, "time", "s", "", SS_RANGE_SIGNED, "time[s]", "time since separation"},
    BODY(SS_HC_X, "x", "m", "E", SS_RANGE_SIGNED, "CG position x"),
    BODY(SS_HC_Y, "y", "m", "E", SS_RANGE_SIGNED, "CG position y"),
    BODY(SS_HC_Z, "z", "m", "E", SS_RANGE_SIGNED, "CG position z"),
    BODY(SS_HC_PHI, "phi", "rad", "E to B, 3-2-1", SS_RANGE_SIGNED, "roll angle, wrapped to (-pi, pi]"),
    BODY(SS_HC_THETA, "theta", "rad", "E to B, 3-2-1", SS_RANGE_SIGNED, "pitch angle"),
    BODY(SS_HC_PSI, "psi", "rad", "E to B, 3-2-1", SS_RANGE_SIGNED, "yaw angle, wrapped to (-pi, pi]"),
    BODY(SS_HC_U, "u", "m/s", "B", SS_RANGE_SIGNED, "CG velocity along x"),
    BODY(SS_HC_V, "v", "m/s", "B", SS_RANGE_SIGNED, "CG velocity along y"),
    BODY(SS_HC_W, "w", "m/s", "B", SS_RANGE_SIGNED, "CG velocity along z"),
    BODY(SS_HC_P, "p", "rad/s", "B", SS_RANGE_SIGNED, "roll rate"),
    BODY(SS_HC_Q, "q", "rad/s", "B", SS_RANGE_SIGNED, "pitch rate"),
    BODY(SS_HC_R, "r", "rad/s", "B", SS_RANGE_SIGNED, "yaw rate"),
    BODY(SS_HC_MASS, "mass", "kg", "", SS_RANGE_MAGNITUDE, "mass"),
    BODY(SS_HC_TIPOFF, "tipoff", "rad/s", "B", SS_RANGE_MAGNITUDE, "tip-off rate sqrt(q^2 + r^2) (eq 29)"),
    BODY(SS_HC_CONING, "coning", "rad", "B", SS_RANGE_HALF_PI, "coning angle (eq 30), NaN while not spinning"),
    BODY(SS_HC_PHI_UNWRAPPED, "phi_unwrapped", "rad", "E to B, 3-2-1", SS_RANGE_SIGNED, "roll angle without the wrap"),
    BODY(SS_HC_PSI_UNWRAPPED, "psi_unwrapped", "rad", "E to B, 3-2-1", SS_RANGE_SIGNED, "yaw angle without the wrap"),
    BODY(SS_HC_AX, "ax", "m/s^2", "B", SS_RANGE_SIGNED, "CG acceleration along x"),
    BODY(SS_HC_AY, "ay", "m/s^2", "B", SS_RANGE_SIGNED, "CG acceleration along y"),
    BODY(SS_HC_AZ, "az", "m/s^2", "B", SS_RANGE_SIGNED, "CG acceleration along z"),
    BODY(SS_HC_LATERAL_ACCELERATION, "lateral_acceleration", "m/s^2", "B", SS_RANGE_MAGNITUDE,
         "lateral CG acceleration sqrt(ay^2 + az^2)"),
    BODY(SS_HC_PDOT, "pdot", "rad/s^2", "B", SS_RANGE_SIGNED, "roll acceleration"),
    BODY(SS_HC_QDOT, "qdot", "rad/s^2", "B", SS_RANGE_SIGNED, "pitch acceleration"),
    BODY(SS_HC_RDOT, "rdot", "rad/s^2", "B", SS_RANGE_SIGNED, "yaw acceleration"),
    BODY(SS_HC_ANGULAR_ACCELERATION, "angular_acceleration", "rad/s^2", "B", SS_RANGE_MAGNITUDE,
         "angular acceleration magnitude"),
    REL(SS_HC_REL_DX, "dx", "m", "E", SS_RANGE_SIGNED, "CG of b minus CG of a, x"),
    REL(SS_HC_REL_DY, "dy", "m", "E", SS_RANGE_SIGNED, "CG of b minus CG of a, y"),
    REL(SS_HC_REL_DZ, "dz", "m", "E", SS_RANGE_SIGNED, "CG of b minus CG of a, z"),
    REL(SS_HC_REL_DISTANCE, "distance", "m", "", SS_RANGE_MAGNITUDE, "CG distance |r_b - r_a|"),
    REL(SS_HC_REL_AXIAL, "axial", "m", "a's x axis", SS_RANGE_SIGNED, "CG offset along a's x axis"),
    REL(SS_HC_REL_DVX, "dvx", "m/s", "E", SS_RANGE_SIGNED, "CG velocity of b minus a's, x"),
    REL(SS_HC_REL_DVY, "dvy", "m/s", "E", SS_RANGE_SIGNED, "CG velocity of b minus a's, y"),
    REL(SS_HC_REL_DVZ, "dvz", "m/s", "E", SS_RANGE_SIGNED, "CG velocity of b minus a's, z"),
    REL(SS_HC_REL_SPEED, "speed", "m/s", "", SS_RANGE_MAGNITUDE, "relative speed |v_b - v_a|"),
    REL(SS_HC_REL_AXIAL_VELOCITY, "axial_velocity", "m/s", "a's x axis", SS_RANGE_SIGNED,
        "rate of the axial offset"),
    REL(SS_HC_REL_GAP, "gap", "m", "a's x axis, or a's initial lateral offset (side by side)", SS_RANGE_SIGNED,
        "interface gap between the separation planes (docs/results.md)"),
    REL(SS_HC_REL_AXIS_ANGLE, "axis_angle", "rad", "", SS_RANGE_ANGLE_PI, "angle between the x axes"),
    REL(SS_HC_REL_ROTATION_ANGLE, "rotation_angle", "rad", "", SS_RANGE_ANGLE_PI,
        "angle of the rotation from a's axes to b's"),
    {SS_HC_CLEARANCE, SS_HIST_CLEARANCE, "clearance", "m", "", SS_RANGE_SIGNED, "clearance[m]",
     "signed clearance (negative: overlap), least over the pairs"},
};

const ssHistColumn *ssHist_Column(ssHistId id)
{
	return (unsigned)id < SS_HC_COUNT ? &kColumns[id] : NULL;
}

const char *ssHist_Name(ssHistId id)
{
	const ssHistColumn *c = ssHist_Column(id);
	return c ? c->name : NULL;
}

const char *ssHist_Format(ssHistId id, const char *owner, char *buf, size_t size)
{
	const ssHistColumn *c = ssHist_Column(id);
	if (!c || size == 0) return NULL;
	int n;
	if (c->scope == SS_HIST_BODY)
		n = snprintf(buf, size, "%s.%s", owner ? owner : "", c->name);
	else if (!owner)
		n = snprintf(buf, size, "%s", c->name);
	else if (c->scope == SS_HIST_REL)
		n = snprintf(buf, size, "rel.%s.%s[%s]", owner, c->leaf, c->unit);
	else if (c->scope == SS_HIST_CLEARANCE)
		n = snprintf(buf, size, "clearance.%s[%s]", owner, c->unit);
	else
		n = snprintf(buf, size, "%s", c->name);
	return n >= 0 && (size_t)n < size ? buf : NULL;
}

/* The entry of scope with this leaf and unit (leaf: n characters), NULL when none. */
static const ssHistColumn *byLeaf(ssHistScope scope, const char *leaf, size_t n, const char *unit, size_t un)
{
	for (int i = 0; i < SS_HC_COUNT; ++i) {
		const ssHistColumn *c = &kColumns[i];
		if (c->scope == scope && strlen(c->leaf) == n && !strncmp(c->leaf, leaf, n) && strlen(c->unit) == un &&
		    !strncmp(c->unit, unit, un))
			return c;
	}
	return NULL;
}

static void setOwner(char *owner, size_t size, const char *from, size_t n)
{
	if (!owner || size == 0) return;
	if (n >= size) n = size - 1;
	memcpy(owner, from, n);
	owner[n] = 0;
}

const ssHistColumn *ssHist_Find(const char *name, char *owner, size_t ownerSize)
{
	setOwner(owner, ownerSize, "", 0);
	if (!name) return NULL;
	const char *open = strchr(name, '[');
	size_t len = strlen(name);
	if (!open || len < 2 || name[len - 1] != ']') return NULL;
	const char *unit = open + 1;
	size_t un = (size_t)(name + len - 1 - unit);
	for (int i = 0; i < SS_HC_COUNT; ++i) /* the whole names: run, first pair, overall clearance */
		if (kColumns[i].scope != SS_HIST_BODY && !strcmp(kColumns[i].name, name)) return &kColumns[i];
	/* the last '.' before the unit splits the owner from the leaf */
	const char *dot = NULL;
	for (const char *p = name; p < open; ++p)
		if (*p == '.') dot = p;
	if (!dot) return NULL;
	if (!strncmp(name, "clearance.", 10)) { /* clearance.<a>-<b>[m]: the owner is all after the prefix */
		const ssHistColumn *c = &kColumns[SS_HC_CLEARANCE];
		size_t on = (size_t)(open - (name + 10));
		if (on == 0 || strlen(c->unit) != un || strncmp(c->unit, unit, un)) return NULL;
		setOwner(owner, ownerSize, name + 10, on);
		return c;
	}
	const char *leaf = dot + 1;
	size_t ln = (size_t)(open - leaf);
	if (!strncmp(name, "rel.", 4) && dot > name + 4) { /* rel.<a>-<b>.<leaf>[unit] */
		const ssHistColumn *c = byLeaf(SS_HIST_REL, leaf, ln, unit, un);
		if (c) {
			setOwner(owner, ownerSize, name + 4, (size_t)(dot - (name + 4)));
			return c;
		}
	}
	if (dot == name) return NULL;
	const ssHistColumn *c = byLeaf(SS_HIST_BODY, leaf, ln, unit, un); /* <body>.<leaf>[unit] */
	if (c) setOwner(owner, ownerSize, name, (size_t)(dot - name));
	return c;
}

int ssHist_ScopeCount(ssHistScope scope)
{
	int n = 0;
	for (int i = 0; i < SS_HC_COUNT; ++i) n += kColumns[i].scope == scope;
	return n;
}

int ssHist_RunColumnCount(int bodyCount, int relPairCount, int hasGeometry, int clearancePairCount)
{
	int pairs = bodyCount >= 2 ? (relPairCount > 1 ? relPairCount : 1) : 0;
	return ssHist_ScopeCount(SS_HIST_RUN) + bodyCount * ssHist_ScopeCount(SS_HIST_BODY) +
	       pairs * ssHist_ScopeCount(SS_HIST_REL) + (hasGeometry ? 1 : 0) + clearancePairCount;
}
