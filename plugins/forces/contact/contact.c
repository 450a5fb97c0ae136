/*
 * contact: penalty contact force of Hunt-Crossley type between stage geometries (issue 4).
 *
 * For every contact the host passes in ctx->contacts (scenario `contact: {mode: force}`),
 * with depth d > 0 (m), unit normal n (E, from body A towards body B) and point p (E):
 *
 *   penetration rate   d_dot = -(v_B(p) - v_A(p)) . n                      (m/s)
 *   normal force       Fn = max(0, k d^e (1 + lambda d_dot))                (N)
 *   friction           Ft = -mu Fn vt / sqrt(|vt|^2 + v_eps^2)              (N, regularised Coulomb)
 *                      vt = tangential part of v_B(p) - v_A(p)
 *   on B: F = Fn n + Ft at p; on A: -F at p (equal and opposite, at the same point).
 *
 * k is the stiffness in N/m^e (e the exponent; 1.5 is Hertz), lambda the Hunt-Crossley
 * damping factor in s/m. For a collision at closing speed v0 the coefficient of restitution
 * follows from lambda v0 alone (independent of k, e and the mass): with a = lambda v0 and
 * b = lambda v_out, energy balance of m x'' = -k x^e (1 + lambda x') gives exactly
 *     a - ln(1 + a) = -b - ln(1 - b),        e_r = b / a
 * and for e_r near 1 the classic approximation lambda = 3 (1 - e_r) / (2 v0) (Hunt and
 * Crossley 1975). docs/contact.md has the table.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stagesep/plugin_aux.h"

enum { P_STIFFNESS, P_EXPONENT, P_DAMPING, P_MU, P_VEPS, P_COUNT };

static const ssParamDef kParams[P_COUNT] = {
	[P_STIFFNESS] = {
		.name = "stiffness", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = SS_PARAM_MIN_EXCLUSIVE | SS_PARAM_REQUIRED,
		.doc = "Contact stiffness k in N/m^exponent (SI, give a plain number): Fn = k d^exponent (1 + damping d_dot).",
	},
	[P_EXPONENT] = {
		.name = "exponent", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 1.5, .minValue = 1.0, .maxValue = 3.0,
		.flags = 0,
		.doc = "Force exponent e on the depth (1: linear spring, 1.5: Hertz sphere contact).",
	},
	[P_DAMPING] = {
		.name = "damping", .type = SS_PARAM_REAL, .unit = "s/m", .defaultValue = 0, .minValue = 0, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Hunt-Crossley damping factor lambda, s/m; restitution e_r ~ 1 - 2 lambda v0 / 3 at closing speed v0.",
	},
	[P_MU] = {
		.name = "friction", .type = SS_PARAM_REAL, .unit = "1", .defaultValue = 0, .minValue = 0, .maxValue = 10,
		.flags = 0,
		.doc = "Coulomb friction coefficient mu (regularised below friction_velocity).",
	},
	[P_VEPS] = {
		.name = "friction_velocity", .type = SS_PARAM_REAL, .unit = "m/s", .defaultValue = 1e-3, .minValue = 1e-9, .maxValue = HUGE_VAL,
		.flags = 0,
		.doc = "Sliding speed below which friction is regularised (Ft ~ mu Fn vt / v_eps), m/s.",
	},
};

static const char *const kChannels[] = {"normal_force", "depth", "count"};
static const char *const kUnits[] = {"N", "m", "1"};

typedef struct ssContactForce {
	double k, e, lambda, mu, veps;
} ssContactForce;

static void *contact_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info, char *err,
                            size_t errSize)
{
	if (ssAux_CheckConfig(cfg, P_COUNT, err, errSize)) return NULL;
	ssContactForce *c = calloc(1, sizeof *c);
	if (!c) return ssAux_Refuse(err, errSize, "out of memory");
	c->k = cfg->real[P_STIFFNESS][0];
	c->e = cfg->real[P_EXPONENT][0];
	c->lambda = cfg->real[P_DAMPING][0];
	c->mu = cfg->real[P_MU][0];
	c->veps = cfg->real[P_VEPS][0];
	/* A damping the table allows but that makes the run hopeless. lambda v0 = 3 (1 - e_r) / 2
	 * near e_r = 1, and lambda v0 of a few already means a plastic impact (e_r -> 0); beyond
	 * 1e6 s/m that holds for every closing speed above 1 um/s. The damping term then turns
	 * the contact into a stiff damper, k d^e lambda (N s/m), whose time constant
	 * m / (k d^e lambda) the integrator must resolve: with k = 1e7, d = 0.1 mm, m = 500 kg
	 * and lambda = 4.3e9 s/m it is 1e-8 s, and the run crawls or never ends. */
	if (c->lambda > 1e6)
		ssAux_Warn(host, cfg,
		           "damping = %g s/m: lambda v0 exceeds 1 for every closing speed v0 above %.3g m/s, so any impact "
		           "is fully plastic and the contact is a stiff damper the integrator must follow in tiny steps "
		           "(the run may never end); usual values are 0.1 to 10 s/m (e_r ~ 1 - 1.5 lambda v0)",
		           c->lambda, 1.0 / c->lambda);
	info->stateCount = 0;
	info->eventCount = 0;
	info->channelCount = 3;
	info->channelNames = kChannels;
	info->channelUnits = kUnits;
	info->constraintRows = 0;
	return c;
}

static void contact_destroy(void *instance) { free(instance); }

static int contact_evaluate(void *instance, const ssEvalContext *ctx)
{
	const ssContactForce *c = instance;
	double fnSum = 0, dMax = 0;
	int count = 0;
	if (ctx->contacts) {
		for (int i = 0; i < ctx->contacts->count; ++i) {
			const ssContact *k = ssEval_Contact(ctx, i);
			if (!(k->depth > 0) || k->bodyA < 0 || k->bodyB < 0 || k->bodyA >= ctx->bodyCount ||
			    k->bodyB >= ctx->bodyCount)
				continue;
			const ssBodyState *A = ssEval_Body(ctx, k->bodyA), *B = ssEval_Body(ctx, k->bodyB);
			double rA[3], rB[3], dA[3], dB[3], vA[3], vB[3];
			for (int q = 0; q < 3; ++q) {
				dA[q] = k->point[q] - A->position[q];
				dB[q] = k->point[q] - B->position[q];
			}
			ssBody_ToBody(A, dA, rA); /* rB = dcm^T (p - position) */
			ssBody_ToBody(B, dB, rB);
			ssBody_PointVelocity(A, rA, vA);
			ssBody_PointVelocity(B, rB, vB);
			double vr[3] = {vB[0] - vA[0], vB[1] - vA[1], vB[2] - vA[2]};
			const double *n = k->normal;
			double vn = vr[0] * n[0] + vr[1] * n[1] + vr[2] * n[2];
			double ddot = -vn;
			double fn = c->k * pow(k->depth, c->e) * (1 + c->lambda * ddot);
			if (fn < 0)
				fn = 0; /* no adhesion while the bodies part faster than the damping allows */
			double vt[3] = {vr[0] - vn * n[0], vr[1] - vn * n[1], vr[2] - vn * n[2]};
			double vts = sqrt(vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2] + c->veps * c->veps);
			double F[3], mF[3];
			for (int q = 0; q < 3; ++q) {
				F[q] = fn * n[q] - c->mu * fn * vt[q] / vts;
				mF[q] = -F[q];
			}
			ssWrench_AddInertialForceAtPoint(&ctx->wrenches[k->bodyB], B, F, rB);
			ssWrench_AddInertialForceAtPoint(&ctx->wrenches[k->bodyA], A, mF, rA);
			fnSum += fn;
			if (k->depth > dMax)
				dMax = k->depth;
			++count;
		}
	}
	if (ctx->channels) {
		ctx->channels[0] = fnSum;
		ctx->channels[1] = dMax;
		ctx->channels[2] = count;
	}
	return 0;
}

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = contact_create,
	.destroy = contact_destroy,
	.evaluate = contact_evaluate,
};

static const ssPluginDescriptor kDescriptor = {
	SS_DESCRIPTOR_INIT,
	.kind = SS_PLUGIN_FORCE,
	.name = "contact",
	.version = "1.0.0",
	.summary = "Penalty contact force (Hunt-Crossley spring-damper, regularised Coulomb friction)",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 1,
	.model = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
