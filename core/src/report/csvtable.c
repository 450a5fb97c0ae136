#include "report/csvtable.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "util/csvfields.h"
#include "util/fsutil.h"

/* Fields of a result table: comma-separated, a field may be double-quoted ("a,b" or "a""b").
 * Counting (fields NULL) and splitting are the same scan, so they always agree (the fuzzer
 * once found a line where a separate count and the split differed, leaving a field NULL). */
static int splitLine(char *line, char **fields, int maxFields)
{
	return ssCsv_SplitFields(line, ",", SS_CSV_QUOTED, fields, maxFields);
}

static char *trim(char *s)
{
	while (*s == ' ' || *s == '\t') ++s;
	size_t n = strlen(s);
	while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r' || s[n - 1] == '\n'))
		s[--n] = 0;
	return s;
}

void ssCsv_Free(ssCsvTable *t)
{
	if (!t) return;
	if (t->names)
		for (int i = 0; i < t->cols; ++i) free(t->names[i]);
	if (t->text)
		for (size_t i = 0; i < (size_t)t->rows * (size_t)t->cols; ++i) free(t->text[i]);
	free(t->names);
	free(t->data);
	free(t->text);
	memset(t, 0, sizeof *t);
}

int ssCsv_Read(const char *path, ssCsvTable *t, char *why, size_t whySize)
{
	memset(t, 0, sizeof *t);
	size_t size = 0;
	char *buf = ssReadFile(path, &size);
	if (!buf) {
		snprintf(why, whySize, "%s: cannot read: %s", path, strerror(errno));
		return -1;
	}
	/* count lines for the row capacity */
	size_t lines = 0;
	for (size_t i = 0; i < size; ++i)
		if (buf[i] == '\n') ++lines;
	char *save = NULL;
	char *line = strtok_r(buf, "\n", &save);
	if (!line) {
		snprintf(why, whySize, "%s: empty file", path);
		free(buf);
		return -1;
	}
	int nf = splitLine(line, NULL, 0);
	char **fields = calloc((size_t)nf + 1, sizeof *fields);
	t->names = calloc((size_t)nf, sizeof *t->names);
	if (!fields || !t->names) goto nomem;
	splitLine(line, fields, nf);
	t->cols = nf;
	for (int i = 0; i < nf; ++i) {
		t->names[i] = strdup(trim(fields[i]));
		if (!t->names[i]) goto nomem;
	}
	size_t cap = lines + 1;
	t->data = malloc(cap * (size_t)nf * sizeof *t->data);
	t->text = calloc(cap * (size_t)nf, sizeof *t->text);
	if (!t->data || !t->text) goto nomem;
	int lineNo = 1;
	while ((line = strtok_r(NULL, "\n", &save)) != NULL) {
		++lineNo;
		char *l = trim(line);
		if (!*l) continue;
		int n = splitLine(l, NULL, 0);
		if (n == nf) splitLine(l, fields, nf);
		if (n != nf) {
			snprintf(why, whySize, "%s:%d: %d cells, the header has %d", path, lineNo, n, nf);
			free(fields);
			free(buf);
			ssCsv_Free(t);
			return -1;
		}
		size_t base = (size_t)t->rows * (size_t)nf;
		for (int c = 0; c < nf; ++c) {
			char *cell = trim(fields[c]);
			char *end = NULL;
			double v = NAN;
			if (*cell) {
				errno = 0;
				v = strtod(cell, &end);
				if (end == cell || *end) {
					v = NAN;
					t->text[base + (size_t)c] = strdup(cell);
					if (!t->text[base + (size_t)c]) goto nomem;
				}
			}
			t->data[base + (size_t)c] = v;
		}
		t->rows++;
	}
	free(fields);
	free(buf);
	return 0;
nomem:
	snprintf(why, whySize, "%s: out of memory", path);
	free(fields);
	free(buf);
	ssCsv_Free(t);
	return -1;
}

int ssCsv_Find(const ssCsvTable *t, const char *name)
{
	for (int i = 0; i < t->cols; ++i)
		if (strcmp(t->names[i], name) == 0) return i;
	return -1;
}

double ssCsv_At(const ssCsvTable *t, int row, int col)
{
	if (row < 0 || row >= t->rows || col < 0 || col >= t->cols) return NAN;
	return t->data[(size_t)row * (size_t)t->cols + (size_t)col];
}

const char *ssCsv_Text(const ssCsvTable *t, int row, int col)
{
	if (row < 0 || row >= t->rows || col < 0 || col >= t->cols) return NULL;
	return t->text[(size_t)row * (size_t)t->cols + (size_t)col];
}

void ssCsv_SplitName(const char *column, char *name, size_t nameSize, char *unit, size_t unitSize)
{
	const char *b = strrchr(column, '[');
	size_t n = b ? (size_t)(b - column) : strlen(column);
	if (name && nameSize) snprintf(name, nameSize, "%.*s", (int)n, column);
	if (unit && unitSize) {
		unit[0] = 0;
		if (b) {
			const char *e = strchr(b, ']');
			size_t k = e ? (size_t)(e - b - 1) : strlen(b + 1);
			snprintf(unit, unitSize, "%.*s", (int)k, b + 1);
		}
	}
}

int ssCsv_Range(const ssCsvTable *t, int col, double *lo, double *hi)
{
	int n = 0;
	double a = INFINITY, b = -INFINITY;
	for (int r = 0; r < t->rows; ++r) {
		double v = ssCsv_At(t, r, col);
		if (!isfinite(v)) continue;
		if (v < a) a = v;
		if (v > b) b = v;
		++n;
	}
	if (lo) *lo = a;
	if (hi) *hi = b;
	return n;
}
