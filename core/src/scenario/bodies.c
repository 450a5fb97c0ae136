/*
 * Bodies and their geometry: mass and inertia (checked positive definite and physical through
 * the eigenvalues of the tensor), the initial state, and the geometry parts.
 * Part of the scenario parser (see scenario.c for the map of its files).
 */
#include "scenario/parse.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "util/fsutil.h"

/* ------------------------------------------------------------------------------------ */
/* bodies                                                                               */
/* ------------------------------------------------------------------------------------ */

const char *const kXYZ[3] = {"x", "y", "z"};
static const char *const kEuler[3] = {"phi", "theta", "psi"};
static const char *const kPQR[3] = {"p", "q", "r"};
static const char *const kUVW[3] = {"u", "v", "w"};

/* Three numbers [a, b, c]; each may be a dispersion when dispBase != NULL (record path
 * dispBase.<comp>). */
static int parseVec3(P *p, ssYNode *v, const char *path, const char *unit, double out[3],
                     const char *dispBase, const char *const comps[3])
{
	v = ssYaml_Deref(v);
	if (!v || v->kind != SS_Y_SEQ || v->count != 3) {
		if (v && v->kind == SS_Y_SEQ)
			perr(p, v, path, "expected a list of 3 numbers, got %d", v->count);
		else
			perr(p, v, path, "expected a list of 3 numbers [x, y, z]%s%s, got %s", unit ? " in " : "",
			     unit ? unit : "", kindName(v));
		return -1;
	}
	int bad = 0;
	for (int k = 0; k < 3; ++k) {
		char ep[PATH_LEN];
		indexPath(ep, path, k);
		Disp d;
		if (parseReal(p, v->items[k], ep, unit, dispBase ? DISP_YES : DISP_NO, NULL, &out[k], &d) != 0) {
			bad = 1;
			continue;
		}
		if (d.present) {
			char rp[PATH_LEN];
			joinPath(rp, dispBase, comps[k]);
			addDispersion(p, &d, &out[k], out[k], rp, 0, -HUGE_VAL, HUGE_VAL, ep, unit);
		}
	}
	return bad ? -1 : 0;
}

/* A number of a body: may be dispersed (record bodies.<name>.<key>); its unit, bounds and
 * whether it is required from its table. */
static int bodyReal(P *p, Map *m, const char *key, const char *recKey, double *slot, const char *dispBase,
                    const char *what)
{
	const ssKeyDef *kd = mapKey(m, key);
	const char *unit = keyUnit(kd);
	int required = kd && (kd->flags & SS_KEY_REQUIRED);
	int loExclusive = kd && (kd->flags & SS_KEY_MIN_EXCLUSIVE);
	double lo = kd && (kd->flags & (SS_KEY_MIN | SS_KEY_MIN_EXCLUSIVE)) ? kd->minValue : -HUGE_VAL;
	char kp[PATH_LEN], rp[PATH_LEN];
	joinPath(kp, m->path, key);
	ssYNode *v = mapGetValue(m, key);
	if (!v) {
		if (required) {
			perr(p, m->node, kp, "missing %s '%s' (%s)", what, key, unit);
			return -1;
		}
		return 0;
	}
	Disp d;
	if (parseReal(p, v, kp, unit, DISP_YES, NULL, slot, &d) != 0) return -1;
	if (checkKeyBounds(p, v, kp, key, kd, *slot) != 0) return -1;
	if (d.present) {
		joinPath(rp, dispBase, recKey);
		addDispersion(p, &d, slot, *slot, rp, 0, loExclusive ? nextafter(lo, HUGE_VAL) : lo, HUGE_VAL, kp, unit);
	}
	return 0;
}

/* Eigenvalues of a symmetric 3x3 matrix (trigonometric method). */
static void symEigen3(const double a[3][3], double ev[3])
{
	double p1 = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
	double q = (a[0][0] + a[1][1] + a[2][2]) / 3;
	if (p1 == 0) {
		ev[0] = a[0][0];
		ev[1] = a[1][1];
		ev[2] = a[2][2];
		return;
	}
	double p2 = (a[0][0] - q) * (a[0][0] - q) + (a[1][1] - q) * (a[1][1] - q) + (a[2][2] - q) * (a[2][2] - q) + 2 * p1;
	double pp = sqrt(p2 / 6);
	double b[3][3];
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j) b[i][j] = (a[i][j] - (i == j ? q : 0)) / pp;
	double r = (b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1]) - b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0]) +
	            b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0])) / 2;
	double phi = r <= -1 ? SS_PI / 3 : r >= 1 ? 0 : acos(r) / 3;
	ev[0] = q + 2 * pp * cos(phi);
	ev[2] = q + 2 * pp * cos(phi + 2 * SS_PI / 3);
	ev[1] = 3 * q - ev[0] - ev[2];
}

static void checkInertia(P *p, ssYNode *node, const char *path, const double in[6])
{
	/* I = [[Ix,-Ixy,-Ixz],[-Ixy,Iy,-Iyz],[-Ixz,-Iyz,Iz]] */
	double a[3][3] = {{in[0], -in[3], -in[4]}, {-in[3], in[1], -in[5]}, {-in[4], -in[5], in[2]}};
	double ev[3];
	symEigen3(a, ev);
	double scale = fabs(ev[0]) + fabs(ev[1]) + fabs(ev[2]);
	double eps = 1e-12 * scale;
	if (ev[0] <= eps || ev[1] <= eps || ev[2] <= eps) {
		perr(p, node, path, "inertia tensor is not positive definite (principal moments %g, %g, %g kg m^2)",
		     ev[0], ev[1], ev[2]);
		return;
	}
	for (int i = 0; i < 3; ++i) {
		if (ev[i] > ev[(i + 1) % 3] + ev[(i + 2) % 3] + eps) {
			perr(p, node, path,
			     "inertia tensor is not physical: principal moments %g, %g, %g kg m^2 violate the triangle inequality",
			     ev[0], ev[1], ev[2]);
			return;
		}
	}
}


/* A length of a part: required or not and its bounds from the shape's table. */
static int geomLength(P *p, Map *m, const char *key, double *out)
{
	const ssKeyDef *kd = mapKey(m, key);
	int required = kd && (kd->flags & SS_KEY_REQUIRED);
	char kp[PATH_LEN];
	joinPath(kp, m->path, key);
	ssYNode *v = mapGetValue(m, key);
	if (!v) {
		if (required) {
			perr(p, m->node, kp, "missing '%s' (m)", key);
			return -1;
		}
		return 0;
	}
	Disp d;
	if (parseReal(p, v, kp, "m", DISP_NO, "(geometry is not dispersed)", out, &d) != 0) return -1;
	return checkKeyBounds(p, v, kp, key, kd, *out);
}

char *resolveFile(const char *dir, const char *name)
{
	if (name[0] == '/' || !dir) return xstrdup(name);
	char *j = ssPathJoin(dir, name);
	if (!j) outOfMemory();
	return j;
}

static void parsePart(P *p, ssYNode *node, const char *path, int index, ssGeomPart *g)
{
	Map m;
	g->loc = locOf(node);
	if (mapOpen(p, &m, node, path, "a geometry part", &ssKeys_Part) != 0) return;
	ssYNode *v;
	char kp[PATH_LEN];
	const char *shape = NULL;
	/* the shapes in the table's order, which the switch below follows */
	const ssKeyDef *shapeKey = ssKeys_Find(&ssKeys_Part, "shape");
	const char *const *kShapes = shapeKey->values;
	int nShapes = ssKeys_ValueCount(shapeKey), si = -1;
	char shapeList[200];
	joinList(shapeList, sizeof shapeList, kShapes, nShapes);
	joinPath(kp, path, "shape");
	if ((v = mapGetValue(&m, "shape")) == NULL) {
		perr(p, m.node, kp, "missing 'shape' (%s)", shapeList);
	} else if (getString(p, v, kp, &shape) == 0) {
		si = ssKeys_ValueIndex(shapeKey, shape);
		if (si < 0) {
			const char *near = ssSpelling_Nearest(shape, kShapes, nShapes);
			if (near)
				perr(p, v, kp, "unknown shape '%s'; did you mean '%s'?", shape, near);
			else
				perr(p, v, kp, "unknown shape '%s' (%s)", shape, shapeList);
		} else {
			mapUseVariant(&m, ssKeys_Variant(&ssKeys_Part, kShapes[si]));
		}
	}
	const char *name = NULL;
	joinPath(kp, path, "name");
	if ((v = mapGetValue(&m, "name")) != NULL) getString(p, v, kp, &name);
	char defName[64];
	spf(defName, sizeof defName, "%s_%d", si >= 0 ? kShapes[si] : "part", index);
	g->name = xstrdup(name ? name : defName);

	if ((v = mapGetValue(&m, "position")) != NULL) {
		joinPath(kp, path, "position");
		parseVec3(p, v, kp, "m", g->position, NULL, kXYZ);
	}
	if ((v = mapGetValue(&m, "euler")) != NULL) {
		joinPath(kp, path, "euler");
		parseVec3(p, v, kp, "rad", g->euler, NULL, kEuler);
	}
	switch (si) {
	case 0:
		g->kind = SS_SHAPE_SPHERE;
		geomLength(p, &m, "radius", &g->dims[0]);
		break;
	case 1:
		g->kind = SS_SHAPE_BOX;
		joinPath(kp, path, "size");
		if ((v = mapGetValue(&m, "size")) == NULL) {
			perr(p, m.node, kp, "missing 'size' [length x, y, z] (m)");
		} else if (parseVec3(p, v, kp, "m", g->dims, NULL, kXYZ) == 0) {
			for (int k = 0; k < 3; ++k)
				if (!(g->dims[k] > 0)) {
					perr(p, v, kp, "box lengths must be > 0 m, got %g", g->dims[k]);
					break;
				}
		}
		break;
	case 2:
		g->kind = SS_SHAPE_CAPSULE;
		geomLength(p, &m, "radius", &g->dims[0]);
		geomLength(p, &m, "length", &g->dims[1]);
		break;
	case 3:
		g->kind = SS_SHAPE_CYLINDER;
		geomLength(p, &m, "radius", &g->dims[0]);
		geomLength(p, &m, "length", &g->dims[1]);
		break;
	case 4: {
		g->kind = SS_SHAPE_FRUSTUM;
		double r = 0;
		geomLength(p, &m, "radius", &r);
		geomLength(p, &m, "length", &g->dims[2]);
		int front = 1;
		joinPath(kp, path, "apex");
		if ((v = mapGetValue(&m, "apex")) != NULL) {
			const char *a = NULL;
			if (getString(p, v, kp, &a) == 0) {
				int ai = ssKeys_ValueIndex(ssKeys_Find(ssKeys_Variant(&ssKeys_Part, "cone"), "apex"), a);
				if (ai == 1)
					front = 0;
				else if (ai != 0)
					perr(p, v, kp, "apex must be 'front' (+x) or 'back' (-x), got '%s'", a);
			}
		}
		g->dims[0] = front ? r : 0;
		g->dims[1] = front ? 0 : r;
		break;
	}
	case 5:
		g->kind = SS_SHAPE_FRUSTUM;
		geomLength(p, &m, "back_radius", &g->dims[0]);
		geomLength(p, &m, "front_radius", &g->dims[1]);
		geomLength(p, &m, "length", &g->dims[2]);
		if (g->dims[0] == 0 && g->dims[1] == 0) perr(p, m.node, path, "a frustum needs one radius > 0");
		break;
	case 6:
		g->kind = SS_SHAPE_TUBE;
		/* both read, so a bad inner radius does not leave the outer one unread */
		int innerOk = geomLength(p, &m, "inner_radius", &g->dims[0]) == 0;
		int outerOk = geomLength(p, &m, "outer_radius", &g->dims[1]) == 0;
		if (innerOk && outerOk && !(g->dims[1] > g->dims[0])) {
			joinPath(kp, path, "outer_radius");
			perr(p, mapGetValue(&m, "outer_radius"), kp, "outer_radius (%g m) must exceed inner_radius (%g m)",
			     g->dims[1], g->dims[0]);
		}
		geomLength(p, &m, "length", &g->dims[2]);
		break;
	case 7:
		g->kind = SS_SHAPE_HULL;
		joinPath(kp, path, "points");
		if ((v = mapGetValue(&m, "points")) == NULL || v->kind != SS_Y_SEQ || v->count < 4) {
			perr(p, v ? v : m.node, kp, "a hull needs 'points': a list of at least 4 points [x, y, z] (m)");
		} else {
			g->pointCount = v->count;
			g->points = xcalloc((size_t)v->count * 3, sizeof(double));
			for (int i = 0; i < v->count; ++i) {
				char ep[PATH_LEN];
				indexPath(ep, kp, i);
				parseVec3(p, v->items[i], ep, "m", &g->points[3 * i], NULL, kXYZ);
			}
		}
		break;
	case 8: {
		g->kind = SS_SHAPE_MESH;
		joinPath(kp, path, "file");
		const char *f = NULL;
		if ((v = mapGetValue(&m, "file")) == NULL) {
			perr(p, m.node, kp, "a mesh needs 'file' (an STL file, relative to the scenario's folder)");
		} else if (getString(p, v, kp, &f) == 0) {
			g->file = resolveFile(p->s->dir, f);
			if (access(g->file, R_OK) != 0)
				perr(p, v, kp, "cannot read mesh file '%s' (%s): %s", f, g->file, strerror(errno));
		}
		break;
	}
	default:
		/* unknown shape: accept any key silently rather than pile up messages */
		for (int i = 0; i < m.n; ++i) m.e[i].used = 1;
		break;
	}
	char ctx[64];
	spf(ctx, sizeof ctx, "for shape %s", si >= 0 ? kShapes[si] : "?");
	mapClose(p, &m, ctx);
}

void parseBody(P *p, ssYNode *node, const char *path, ssBodyDef *b, int index)
{
	Map m;
	b->loc = locOf(node);
	if (mapOpen(p, &m, node, path, "a body", &ssKeys_Body) != 0) return;
	ssYNode *v;
	char kp[PATH_LEN], base[PATH_LEN];
	joinPath(kp, path, "name");
	const char *name = NULL;
	if ((v = mapGetValue(&m, "name")) == NULL) {
		perr(p, m.node, kp, "missing body 'name'");
	} else if (getString(p, v, kp, &name) == 0) {
		if (!isIdentifier(name)) {
			perr(p, v, kp, "body name '%s' may only use letters, digits, '_' and '-'", name);
		} else {
			for (int i = 0; i < index; ++i)
				if (p->s->bodies[i].name && strcmp(p->s->bodies[i].name, name) == 0)
					perr(p, v, kp, "duplicate body name '%s' (also bodies[%d])", name, i);
		}
	}
	char defName[32];
	spf(defName, sizeof defName, "body%d", index);
	b->name = xstrdup(name ? name : defName);
	spf(base, sizeof base, "bodies.%s", b->name);

	bodyReal(p, &m, "mass", "mass", &b->mass, base, "body");

	joinPath(kp, path, "inertia");
	if ((v = mapGetValue(&m, "inertia")) == NULL) {
		perr(p, m.node, kp, "missing 'inertia' {Ix, Iy, Iz, Ixy, Ixz, Iyz} (kg m^2, about the CG, body axes)");
	} else {
		Map im;
		char what[160];
		if (mapOpen(p, &im, v, kp, tableWhat(what, sizeof what, "the inertia", &ssKeys_Inertia), &ssKeys_Inertia) == 0) {
			char ibase[PATH_LEN];
			joinPath(ibase, base, "inertia");
			int bad = 0;
			/* the table's keys in the order of ssBodyDef.inertia: Ix, Iy, Iz, Ixy, Ixz, Iyz */
			for (int k = 0; k < 6 && k < ssKeys_Inertia.count; ++k) {
				/* the canonical spelling is Ix ...; the table's alias (lower case) is accepted too */
				const ssKeyDef *kd = &ssKeys_Inertia.keys[k];
				const char *key = kd->alias && mapFindEntry(&im, kd->alias) && !mapFindEntry(&im, kd->name) ? kd->alias
				                                                                                         : kd->name;
				if (bodyReal(p, &im, key, kd->name, &b->inertia[k], ibase, "moment of inertia") != 0) bad = 1;
			}
			mapClose(p, &im, "in inertia");
			if (!bad) checkInertia(p, v, kp, b->inertia);
		}
	}

	joinPath(kp, path, "initial");
	if ((v = mapGetValue(&m, "initial")) != NULL) {
		Map im;
		if (mapOpen(p, &im, v, kp, "the initial state {position, velocity | velocity_E | velocity_B, euler, rate}", &ssKeys_Initial) == 0) {
			/* the initial velocity in E (velocity, or velocity_E to say so) or in the body axes
			 * at t = 0 (velocity_B): one of them (docs/frames.md) */
			static const char *const keys[6] = {"position", "velocity", "velocity_E", "velocity_B", "euler", "rate"};
			static const char *const units[6] = {"m", "m/s", "m/s", "m/s", "rad", "rad/s"};
			double *slots[6] = {b->position, b->velocity, b->velocity, b->velocity, b->euler, b->rate};
			const char *const *comps[6] = {kXYZ, kXYZ, kXYZ, kUVW, kEuler, kPQR};
			const char *velocityKey = NULL;
			for (int k = 0; k < 6; ++k) {
				ssYNode *x = mapGetValue(&im, keys[k]);
				if (!x) continue;
				if (k >= 1 && k <= 3) {
					if (velocityKey) {
						char ep[PATH_LEN];
						joinPath(ep, kp, keys[k]);
						perr(p, x, ep, "the initial velocity is given twice ('%s' and '%s'): give one, in E (velocity or "
						     "velocity_E) or in the body axes (velocity_B)", velocityKey, keys[k]);
						continue;
					}
					velocityKey = keys[k];
					b->velocityInBody = k == 3;
				}
				char ep[PATH_LEN], rp[PATH_LEN];
				joinPath(ep, kp, keys[k]);
				spf(rp, sizeof rp, "%s.initial.%s", base, keys[k]);
				parseVec3(p, x, ep, units[k], slots[k], rp, comps[k]);
			}
			mapClose(p, &im, "in initial");
		}
	}

	joinPath(kp, path, "separation_plane");
	if ((v = mapGetValue(&m, "separation_plane")) != NULL &&
	    getNumber(p, v, kp, keyUnit(mapKey(&m, "separation_plane")), &b->separationPlane) == 0)
		b->hasSeparationPlane = 1;

	joinPath(kp, path, "geometry");
	if ((v = mapGetValue(&m, "geometry")) != NULL) {
		if (v->kind != SS_Y_SEQ) {
			perr(p, v, kp, "expected a list of geometry parts, got %s", kindName(v));
		} else {
			b->partCount = v->count;
			b->parts = xcalloc((size_t)v->count, sizeof *b->parts);
			for (int i = 0; i < v->count; ++i) {
				char ep[PATH_LEN];
				indexPath(ep, kp, i);
				parsePart(p, v->items[i], ep, i, &b->parts[i]);
				for (int j = 0; j < i; ++j)
					if (b->parts[i].name && b->parts[j].name && strcmp(b->parts[i].name, b->parts[j].name) == 0)
						perr(p, v->items[i], ep, "duplicate part name '%s' in body '%s'", b->parts[i].name, b->name);
			}
			if (v->count > 0) p->anyGeometry = 1;
		}
	}
	mapClose(p, &m, "in a body");
}
