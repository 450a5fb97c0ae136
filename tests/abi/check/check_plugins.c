/*
 * Mechanisms with one deliberate fault each, for `stagesep plugins --check` (tests/abi/check.c):
 * a push of F = 100 N along body a's x between two bodies' CGs, on one line, except
 *   CASE_GOOD      nothing wrong (must pass every check)
 *   CASE_IMPURE    evaluate counts its calls and the force depends on the count
 *   CASE_MOMENTUM  the force on body a is missing (not internal)
 *   CASE_KINK      the force drops to half at t = 0.5 s without a declared breakpoint
 *   CASE_NAN       the force is NaN for t > 1 s
 */
#include <math.h>
#include <stdlib.h>

#include "stagesep/plugin_aux.h"

enum { P_BODY_A, P_BODY_B, P_COUNT };

static const ssParamDef kParams[P_COUNT] = {
	[P_BODY_A] = SS_AUX_PARAM_BODY_A("Body pushed towards its -x."),
	[P_BODY_B] = SS_AUX_PARAM_BODY_B("Body pushed along body_a's +x."),
};

typedef struct Check {
	int a, b;
	long calls;
} Check;

static void *check_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info, char *err,
                          size_t errSize)
{
	(void)host;
	(void)info;
	int a, b;
	if (ssAux_CheckConfig(cfg, P_COUNT, err, errSize) || ssAux_TwoBodies(cfg, P_BODY_A, P_BODY_B, &a, &b, err, errSize))
		return NULL;
	Check *c = calloc(1, sizeof *c);
	if (!c) return ssAux_Refuse(err, errSize, "out of memory");
	c->a = a;
	c->b = b;
	return c;
}

static void check_destroy(void *instance) { free(instance); }

static int check_evaluate(void *instance, const ssEvalContext *ctx)
{
	Check *c = instance;
	const ssBodyState *ba = ssEval_Body(ctx, c->a), *bb = ssEval_Body(ctx, c->b);
	double F = 100.0;
#if defined(CASE_IMPURE)
	F += (double)(c->calls++ % 3);
#endif
#if defined(CASE_KINK)
	if (ctx->t > 0.5) F *= 0.5;
#endif
#if defined(CASE_NAN)
	if (ctx->t > 1.0) F = NAN;
#endif
	double zero[3] = {0, 0, 0}, e[3] = {ba->dcm[0][0], ba->dcm[1][0], ba->dcm[2][0]};
	ssAuxPair pair;
	ssAux_PairPoints(ba, bb, zero, zero, &pair);
#if defined(CASE_MOMENTUM)
	double fE[3] = {F * e[0], F * e[1], F * e[2]};
	ssWrench_AddInertialForceAtPoint(&ctx->wrenches[c->b], bb, fE, zero);
#else
	ssAux_AddPairForce(ctx, c->a, c->b, zero, &pair, e, F);
#endif
	return 0;
}

static const ssModelVTable kVTable = {
	.structSize = sizeof(ssModelVTable),
	.create = check_create,
	.destroy = check_destroy,
	.evaluate = check_evaluate,
};

static const ssPluginDescriptor kDescriptor = {
	SS_DESCRIPTOR_INIT,
	.kind = SS_PLUGIN_MECHANISM,
	.name = PLUGIN_NAME,
	.version = "0.0.1",
	.summary = "a push between two bodies, with one deliberate fault for plugins --check",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 1,
	.model = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
