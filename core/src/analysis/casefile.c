/* Case files (analysis/casefile.h). */
#include "analysis/casefile.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#include "scenario/ytree.h"
#include "util/fsutil.h"

int ssCase_Write(const char *path, const ssScenario *s, const double *values, const char *comment)
{
	ssAtomicFile af;
	FILE *fp = ssAtomic_Open(&af, path);
	if (!fp) return -1;
	fprintf(fp, "# stagesep case file: replay with  stagesep run %s --case <this file>\n",
	        s->path ? s->path : "SCENARIO");
	for (const char *c = comment; c && *c;) {
		size_t n = strcspn(c, "\n");
		fprintf(fp, "# %.*s\n", (int)n, c);
		c += n;
		if (*c) ++c;
	}
	fprintf(fp, "case:\n  scenario: \"%s\"\n  scenario_hash: \"%s\"\n  values:  # SI\n",
	        s->path ? s->path : "", s->hash);
	for (int k = 0; k < s->dispersionCount; ++k) {
		const ssDispersion *d = &s->dispersions[k];
		if (d->kind == SS_DIST_FIXED) continue;
		fprintf(fp, "    \"%s\": %.17g  # %s\n", d->path, values[k], d->siUnit ? d->siUnit : "1");
	}
	if (ferror(fp)) {
		ssAtomic_Abort(&af);
		return -1;
	}
	return ssAtomic_Commit(&af);
}

static ssYNode *mapGet(ssYNode *map, const char *key)
{
	map = ssYaml_Deref(map);
	if (!map || map->kind != SS_Y_MAP) return NULL;
	for (int i = 0; i < map->count; ++i) {
		ssYNode *k = ssYaml_Deref(map->items[2 * i]);
		if (k && k->kind == SS_Y_SCALAR && !strcmp(k->text, key)) return map->items[2 * i + 1];
	}
	return NULL;
}

int ssCase_Read(const char *path, const ssScenario *s, double *values, ssDiag *diag)
{
	for (int k = 0; k < s->dispersionCount; ++k) values[k] = s->dispersions[k].nominal;
	char why[256];
	if (ssFile_CheckRegular(path, SS_YAML_MAX_BYTES, why, sizeof why) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path, 0, 0, NULL, "cannot read the case file: %s", why);
		return -1;
	}
	size_t size = 0;
	char *text = ssReadFile(path, &size);
	if (!text) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path, 0, 0, NULL, "cannot read the case file: %s", strerror(errno));
		return -1;
	}
	ssYDoc doc;
	memset(&doc, 0, sizeof doc);
	int rc = ssYaml_Parse(text, size, 0, path, diag, &doc);
	free(text);
	if (rc != 0) return -1;
	int bad = 0;
	ssYNode *cs = mapGet(doc.root, "case");
	ssYNode *vals = cs ? ssYaml_Deref(mapGet(cs, "values")) : NULL;
	if (!vals || vals->kind != SS_Y_MAP) {
		ssYNode *at = cs ? ssYaml_Deref(cs) : ssYaml_Deref(doc.root);
		ssDiag_Add(diag, SS_DIAG_ERROR, path, at ? at->line : 1, at ? at->column : 1, "case.values",
		           "not a case file: expected a mapping 'case:' with 'values:' (parameter path: SI value), "
		           "as stagesep worstcase writes it");
		ssYaml_Free(&doc);
		return -1;
	}
	ssYNode *hash = ssYaml_Deref(mapGet(cs, "scenario_hash"));
	if (hash && hash->kind == SS_Y_SCALAR && strcmp(hash->text, s->hash))
		ssDiag_Add(diag, SS_DIAG_WARNING, path, hash->line, hash->column, "case.scenario_hash",
		           "the case was written for another version of the scenario file (hash %.12s..., "
		           "this one %.12s...): its values may no longer be its worst case",
		           hash->text, s->hash);
	char *seen = calloc((size_t)s->dispersionCount + 1, 1);
	if (!seen) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path, 0, 0, NULL, "out of memory reading the case file");
		ssYaml_Free(&doc);
		return -1;
	}
	for (int i = 0; i < vals->count; ++i) {
		ssYNode *key = ssYaml_Deref(vals->items[2 * i]);
		ssYNode *val = ssYaml_Deref(vals->items[2 * i + 1]);
		if (!key || key->kind != SS_Y_SCALAR) continue;
		int k = -1;
		for (int j = 0; j < s->dispersionCount; ++j)
			if (s->dispersions[j].path && !strcmp(s->dispersions[j].path, key->text)) k = j;
		if (k < 0) {
			ssDiag_Add(diag, SS_DIAG_ERROR, path, key->line, key->column, key->text,
			           "not a dispersed parameter of %s (the names are the runs.csv columns, e.g. "
			           "bodies.lower.mass, mechanisms.springs.stiffness[2])",
			           s->path ? s->path : "the scenario");
			bad = 1;
			continue;
		}
		if (seen[k]) {
			ssDiag_Add(diag, SS_DIAG_ERROR, path, key->line, key->column, key->text, "given twice");
			bad = 1;
			continue;
		}
		seen[k] = 1;
		char *end = NULL;
		double v = val && val->kind == SS_Y_SCALAR ? strtod(val->text, &end) : NAN;
		if (!val || val->kind != SS_Y_SCALAR || end == val->text || *end || !isfinite(v)) {
			ssDiag_Add(diag, SS_DIAG_ERROR, path, val ? val->line : key->line, val ? val->column : key->column,
			           key->text, "needs a finite number in SI (%s), not '%s'",
			           s->dispersions[k].siUnit ? s->dispersions[k].siUnit : "1",
			           val && val->kind == SS_Y_SCALAR ? val->text : "(not a scalar)");
			bad = 1;
			continue;
		}
		values[k] = v;
	}
	free(seen);
	ssYaml_Free(&doc);
	return bad ? -1 : 0;
}

int ssCase_RunsRowSpec(const char *spec, size_t *pathLength, long *index)
{
	const char *colon = strrchr(spec, ':');
	if (!colon || colon - spec < 5 || strncmp(colon - 4, ".csv", 4) || !colon[1]) return 0;
	char *end = NULL;
	errno = 0;
	long i = strtol(colon + 1, &end, 10);
	if (*end || errno || i < 0 || colon[1] == '-' || colon[1] == '+') return 0;
	*pathLength = (size_t)(colon - spec);
	*index = i;
	return 1;
}

/* The next comma-separated field of *line (numbers and names: never quoted in the columns
 * read here); *column (1-based) advances. NULL at the end of the line. */
static char *nextField(char **line, int *column, int *fieldColumn)
{
	if (!*line) return NULL;
	char *start = *line, *comma = strchr(start, ',');
	*fieldColumn = *column;
	if (comma) {
		*comma = 0;
		*line = comma + 1;
		*column += (int)(comma - start) + 1;
	} else {
		start[strcspn(start, "\r\n")] = 0;
		*line = NULL;
	}
	return start;
}

int ssCase_ReadRunsRow(const char *path, long index, const ssScenario *s, double *values, ssDiag *diag)
{
	int nd = s->dispersionCount;
	for (int k = 0; k < nd; ++k) values[k] = s->dispersions[k].nominal;
	FILE *fp = fopen(path, "r");
	if (!fp) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path, 0, 0, NULL, "cannot read the runs.csv: %s", strerror(errno));
		return -1;
	}
	int *columnOf = calloc((size_t)nd + 1, sizeof *columnOf); /* dispersion -> field number */
	char *line = NULL;
	size_t cap = 0;
	int rc = -1, fields = 0;
	if (!columnOf) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path, 0, 0, NULL, "out of memory reading the runs.csv");
		goto done;
	}
	if (getline(&line, &cap, fp) < 0 || strncmp(line, "index,status,", 13)) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path, 1, 1, NULL,
		           "not a runs.csv: its first line must be the header 'index,status,...' of stagesep mc");
		goto done;
	}
	for (int k = 0; k < nd; ++k) columnOf[k] = -1;
	{
		char *rest = line, *field;
		int column = 1, at;
		while ((field = nextField(&rest, &column, &at)) != NULL) {
			for (int k = 0; k < nd; ++k)
				if (columnOf[k] < 0 && s->dispersions[k].path && !strcmp(field, s->dispersions[k].path)) {
					columnOf[k] = fields;
					break;
				}
			++fields;
		}
	}
	for (int k = 0; k < nd; ++k)
		if (columnOf[k] < 0) {
			ssDiag_Add(diag, SS_DIAG_ERROR, path, 1, 1, NULL,
			           "no column %s: a campaign of another scenario than %s?", s->dispersions[k].path,
			           s->path ? s->path : "this one");
			goto done;
		}
	long lineNo = 1;
	while (getline(&line, &cap, fp) >= 0) {
		++lineNo;
		char *end = NULL;
		long i = strtol(line, &end, 10);
		if (end == line || *end != ',' || i != index) continue;
		/* the row: its fields up to the last sampled column */
		char *rest = line, *field;
		int column = 1, at, f = 0, bad = 0;
		double *got = values;
		while (f < fields && (field = nextField(&rest, &column, &at)) != NULL) {
			for (int k = 0; k < nd; ++k) {
				if (columnOf[k] != f) continue;
				char *e = NULL;
				double v = strtod(field, &e);
				if (e == field || *e || !isfinite(v)) {
					ssDiag_Add(diag, SS_DIAG_ERROR, path, (int)lineNo, at, s->dispersions[k].path,
					           "run %ld: '%s' is not a number", index, field);
					bad = 1;
				} else {
					got[k] = v;
				}
			}
			++f;
		}
		rc = bad ? -1 : 0;
		goto done;
	}
	ssDiag_Add(diag, SS_DIAG_ERROR, path, (int)lineNo, 1, NULL, "no run with index %ld in this runs.csv", index);
done:
	free(line);
	free(columnOf);
	fclose(fp);
	return rc;
}
