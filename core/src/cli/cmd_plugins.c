/* stagesep plugins [--describe NAME | --check NAME [--seed S]] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli/cliutil.h"
#include "cli/commands.h"
#include "plugin/registry.h"

int ssCmd_PluginsCheck(const ssLoadedPlugin *p, const ssRegistry *reg, uint64_t seed); /* cmd_plugins_check.c */

static const char *kindName(ssPluginKind k)
{
	return k == SS_PLUGIN_MECHANISM ? "mechanism" : k == SS_PLUGIN_FORCE ? "force" : k == SS_PLUGIN_INTEGRATOR ? "integrator" : "?";
}

static const char *typeName(ssParamType t)
{
	static const char *n[] = {"?", "real", "int", "bool", "string", "body", "table", "vector3"};
	return (t >= 1 && t <= 7) ? n[t] : "?";
}

static void bound(char *buf, size_t n, double v)
{
	if (isinf(v)) snprintf(buf, n, "%s", v < 0 ? "-inf" : "inf");
	else snprintf(buf, n, "%g", v);
}

static void describe(const ssLoadedPlugin *p)
{
	const ssPluginDescriptor *d = p->desc;
	printf("%s %s (%s)\n  %s\n  file: %s\n", d->name, d->version, kindName(d->kind), d->summary ? d->summary : "", p->file);
	if (d->maxCopies > 1) printf("  replicable: count 1..%d around the body x axis\n", d->maxCopies);
	printf("  parameters:\n");
	for (int i = 0; i < d->paramCount; ++i) {
		const ssParamDef *q = &d->params[i];
		char lo[32], hi[32], def[160];
		bound(lo, sizeof lo, q->minValue);
		bound(hi, sizeof hi, q->maxValue);
		/* the true default: what the plugin does when the scenario omits the parameter */
		if (q->flags & SS_PARAM_REQUIRED) snprintf(def, sizeof def, "required");
		else if (q->defaultDoc) snprintf(def, sizeof def, "default %s", q->defaultDoc);
		else if ((q->type == SS_PARAM_STRING || q->type == SS_PARAM_BODY) && q->defaultText)
			snprintf(def, sizeof def, "default %s", q->defaultText);
		else if (q->type == SS_PARAM_STRING || q->type == SS_PARAM_BODY) snprintf(def, sizeof def, "optional, no default");
		else if (q->type == SS_PARAM_TABLE) snprintf(def, sizeof def, "optional");
		else if (q->type == SS_PARAM_BOOL) snprintf(def, sizeof def, "default %s", q->defaultValue != 0 ? "true" : "false");
		else if (q->type == SS_PARAM_VECTOR3) snprintf(def, sizeof def, "default [%g, %g, %g]", q->defaultValue, q->defaultValue, q->defaultValue);
		else snprintf(def, sizeof def, "default %g", q->defaultValue);
		const char *unit = q->unit && *q->unit ? q->unit : "1"; /* the host reads "" as unitless */
		printf("    %-16s %-8s [%s] %s", q->name, typeName(q->type), unit, def);
		if (q->type == SS_PARAM_REAL || q->type == SS_PARAM_INT || q->type == SS_PARAM_VECTOR3)
			printf(", bounds %s%s, %s]", (q->flags & SS_PARAM_MIN_EXCLUSIVE) ? "(" : "[", lo, hi);
		if (q->flags & SS_PARAM_AZIMUTH) printf(", azimuth per copy");
		else if (q->flags & SS_PARAM_PER_COPY) printf(", per copy");
		if (q->flags & SS_PARAM_NO_DISPERSION) printf(", not dispersible");
		printf("\n      %s\n", q->doc ? q->doc : "");
	}
}

int ssCmd_Plugins(int argc, char **argv)
{
	const char *name = NULL;
	int describeWhich = 0; /* --describe without a name */
	int check = 0;
	unsigned long long seed = 1;
	for (int i = 1; i < argc; ++i) {
		if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
			printf("usage: stagesep plugins [--describe [NAME] | --check NAME [--seed S]]\n"
			       "  Lists the plugins found in STAGESEP_PLUGIN_PATH and the build/install plugin folder,\n"
			       "  or describes one plugin's parameters (unit, default, bounds, doc). The name is\n"
			       "  matched in any case; a misspelt name gets the nearest installed one suggested;\n"
			       "  --describe without a name lists the plugins to choose from.\n"
			       "  --check NAME: a self-test for plugin authors: random parameters within the\n"
			       "  declared bounds and random states of two bodies; checks that evaluate is pure and\n"
			       "  finite, that a two-body mechanism conserves momentum, and that the force kinks only\n"
			       "  at declared breakpoints or events. Exit 1 when a check fails. --seed S: other draws.\n");
			return SS_EXIT_OK;
		} else if (!strcmp(argv[i], "--check")) {
			if (i + 1 >= argc || argv[i + 1][0] == '-') {
				fprintf(stderr, "stagesep plugins: --check needs a plugin name\n");
				return SS_EXIT_INPUT;
			}
			name = argv[++i];
			check = 1;
		} else if (!strcmp(argv[i], "--seed")) {
			char *end = NULL;
			if (i + 1 < argc) seed = strtoull(argv[i + 1], &end, 10);
			if (i + 1 >= argc || !end || *end || argv[i + 1][0] == '-') {
				fprintf(stderr, "stagesep plugins: --seed needs a non-negative integer\n");
				return SS_EXIT_INPUT;
			}
			++i;
		} else if (!strcmp(argv[i], "--describe")) {
			if (i + 1 < argc && argv[i + 1][0] != '-') {
				name = argv[++i];
			} else {
				describeWhich = 1;
			}
		} else {
			fprintf(stderr, "stagesep plugins: unknown argument '%s'\n", argv[i]);
			return SS_EXIT_INPUT;
		}
	}
	ssDiag diag;
	ssDiag_Init(&diag);
	ssRegistry *reg = ssCreateRegistry(1);
	ssRegistry_LoadAll(reg, &diag);
	int status = SS_EXIT_OK;
	if (name) {
		const ssLoadedPlugin *p = ssRegistry_Find(reg, name, &diag);
		for (int i = 0; !p && i < ssRegistry_Count(reg); ++i) /* plugin names are lower case: any case matches */
			if (!strcasecmp(ssRegistry_At(reg, i)->desc->name, name)) p = ssRegistry_At(reg, i);
		if (p && check) {
			status = ssCmd_PluginsCheck(p, reg, (uint64_t)seed);
		} else if (p) {
			describe(p);
		} else {
			int n = ssRegistry_Count(reg);
			const char **names = calloc((size_t)(n ? n : 1), sizeof *names);
			for (int i = 0; names && i < n; ++i) names[i] = ssRegistry_At(reg, i)->desc->name;
			const char *near = names ? ssCli_Nearest(name, names, n) : NULL;
			if (near)
				fprintf(stderr, "stagesep plugins: no plugin named '%s'; did you mean '%s'?\n", name, near);
			else
				fprintf(stderr, "stagesep plugins: no plugin named '%s' (stagesep plugins lists them)\n", name);
			free(names);
			status = SS_EXIT_INPUT;
		}
	} else {
		if (describeWhich)
			printf("--describe needs a plugin name; the installed plugins are:\n\n");
		for (int i = 0; i < ssRegistry_Count(reg); ++i) {
			const ssLoadedPlugin *p = ssRegistry_At(reg, i);
			printf("%-16s %-10s %-8s %s\n", p->desc->name, kindName(p->desc->kind), p->desc->version,
			       p->desc->summary ? p->desc->summary : "");
		}
	}
	ssDiag_Print(&diag, stderr); /* refused files, each with its reason */
	ssDiag_Free(&diag);
	ssRegistry_Destroy(reg);
	return status;
}
