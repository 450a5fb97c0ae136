/*
 * Mechanisms with one deliberate fault each, for `stagesep plugins --check` (tests/abi/check.c):
 * a push of F = 100 N along body a's x between two bodies' CGs, on one line, except
 *   CASE_GOOD      nothing wrong (must pass every check)
 *   CASE_IMPURE    evaluate counts its calls and the force depends on the count
 *   CASE_MOMENTUM  the force on body a is missing (not internal)
 *   CASE_KINK      the force drops to half at t = 0.5 s without a declared breakpoint
 *   CASE_NAN       the force is NaN for t > 1 s
 * and CASE_FORCE (with CASE_NAN) makes it a force model instead of a mechanism.
 */
#include <math.h>
#include <stdlib.h>

#include "stagesep/plugin_aux.h"

enum { P_BODY_A, P_BODY_B, P_POINT, P_COUNT };

static const ssParamDef kParams[P_COUNT] = {
	[P_BODY_A] = SS_AUX_PARAM_BODY_A("Body pushed towards its -x."),
	[P_BODY_B] = SS_AUX_PARAM_BODY_B("Body pushed along body_a's +x."),
	/* only reported (channels point_y_i, point_z_i): the VECTOR3 azimuth pattern's test */
	[P_POINT] = {.name = "point", .type = SS_PARAM_VECTOR3, .unit = "m", .minValue = -HUGE_VAL, .maxValue = HUGE_VAL,
	             .flags = SS_PARAM_AZIMUTH, .doc = "A point per copy, body_a frame, m (reported, not used)."},
};

typedef struct Check {
	int a, b, n;
	long calls;
	double point[4][3];
	const char **names, **units;
} Check;

static void *check_create(const ssInstanceConfig *cfg, const ssHost *host, ssInstanceInfo *info, char *err,
                          size_t errSize)
{
	(void)host;
	int a, b;
	if (ssAux_CheckConfig(cfg, P_COUNT, err, errSize) || ssAux_TwoBodies(cfg, P_BODY_A, P_BODY_B, &a, &b, err, errSize))
		return NULL;
	Check *c = calloc(1, sizeof *c);
	if (!c) return ssAux_Refuse(err, errSize, "out of memory");
	c->a = a;
	c->b = b;
	c->n = ssAux_Copies(cfg);
	for (int i = 0; i < c->n; ++i)
		for (int k = 0; k < 3; ++k) c->point[i][k] = cfg->real[P_POINT][3 * i + k];
	c->names = ssAux_IndexedNames(c->n, (const char *const[]){"point_y", "point_z"}, 2);
	c->units = ssAux_RepeatedUnits(c->n, (const char *const[]){"m", "m"}, 2);
	if (!c->names || !c->units) {
		free(c->names);
		free(c->units);
		free(c);
		return ssAux_Refuse(err, errSize, "out of memory");
	}
	info->channelCount = 2 * c->n;
	info->channelNames = c->names;
	info->channelUnits = c->units;
	return c;
}

static void check_destroy(void *instance)
{
	Check *c = instance;
	free(c->names);
	free(c->units);
	free(c);
}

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
	for (int i = 0; ctx->channels && i < c->n; ++i) {
		ctx->channels[2 * i] = c->point[i][1];
		ctx->channels[2 * i + 1] = c->point[i][2];
	}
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
#if defined(CASE_FORCE)
	.kind = SS_PLUGIN_FORCE,
#else
	.kind = SS_PLUGIN_MECHANISM,
#endif
	.name = PLUGIN_NAME,
	.version = "0.0.1",
	.summary = "a push between two bodies, with one deliberate fault for plugins --check",
	.params = kParams,
	.paramCount = P_COUNT,
	.maxCopies = 4,
	.model = &kVTable,
};

SS_DEFINE_PLUGIN(kDescriptor)
