/*
 * Tables of plugin parameters: inline lists of rows, or a CSV file (an optional header whose
 * cells may carry "[unit]", cells separated by ',' or white space).
 * Part of the scenario parser (see scenario.c for the map of its files).
 */
#include "scenario/parse.h"

#include <ctype.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "util/csvfields.h"
#include "util/fsutil.h"
#include "util/grow.h"
#include "util/units.h"

static int countUnits(const char *unit)
{
	if (!unit || !*unit) return 0;
	int n = 1;
	for (const char *c = unit; *c; ++c)
		if (*c == ';') ++n;
	return n;
}

/* Column c's unit of a table unit string "s;N" into buf. */
static const char *columnUnit(const char *unit, int c, char *buf, size_t size)
{
	buf[0] = '\0';
	if (!unit) return "1";
	const char *s = unit;
	for (int i = 0; i < c && s; ++i) {
		s = strchr(s, ';');
		if (s) ++s;
	}
	if (!s) return "1";
	size_t n = strcspn(s, ";");
	if (n >= size) n = size - 1;
	memcpy(buf, s, n);
	buf[n] = '\0';
	while (n > 0 && isspace((unsigned char)buf[n - 1])) buf[--n] = '\0';
	char *t = buf;
	while (isspace((unsigned char)*t)) ++t;
	return *t ? t : "1";
}

/* CSV table: optional header line (cells may carry "[unit]"), ',' or whitespace separated. */
static int loadCsvTable(P *p, ssYNode *v, const char *path, const char *file, const char *unit, ssTable *t,
                        double **store)
{
	size_t size;
	char why[256];
	if (ssFile_CheckRegular(file, SS_TABLE_MAX_BYTES, why, sizeof why) != 0) {
		perr(p, v, path, "cannot read table file '%s': %s", file, why);
		return -1;
	}
	char *text = ssReadFile(file, &size);
	if (!text) {
		perr(p, v, path, "cannot read table file '%s': %s", file, strerror(errno));
		return -1;
	}
	int want = countUnits(unit);
	int cols = 0, rows = 0, cap = 0, bad = 0, lineNo = 0;
	double *data = NULL;
	double factor[32], offset[32];
	char hdrUnit[32][64];
	int haveHeaderUnits = 0;
	char *save = NULL;
	for (char *line = strtok_r(text, "\n", &save); line && !bad; line = strtok_r(NULL, "\n", &save)) {
		++lineNo;
		size_t ll = strlen(line);
		if (ll && line[ll - 1] == '\r') line[--ll] = '\0';
		char *q = line;
		while (isspace((unsigned char)*q)) ++q;
		if (!*q || *q == '#') continue;
		const char *seps = strchr(q, ',') ? "," : " \t;";
		/* split (a table has at most 32 columns: the rest of a longer line is not read) */
		char *cells[32];
		int nc = ssCsv_SplitFields(q, seps, SS_CSV_MERGE_SEPARATORS, cells, 32);
		if (nc > 32) nc = 32;
		for (int i = 0; i < nc; ++i) {
			char *c = cells[i];
			while (isspace((unsigned char)*c)) ++c;
			size_t cl = strlen(c);
			while (cl && isspace((unsigned char)c[cl - 1])) c[--cl] = '\0';
			cells[i] = c;
		}
		double first;
		const char *rest;
		int numeric = nc > 0 && ssUnits_Split(cells[0], &first, &rest) == 0;
		if (!numeric) {
			if (rows > 0 || cols > 0) {
				/* a line of separators only (",,,") has no cells: show the line itself */
				perr(p, v, path, "%s:%d: expected numbers, got '%s'", file, lineNo, nc ? cells[0] : q);
				bad = 1;
				break;
			}
			/* header: remember units written as name[unit] */
			cols = nc;
			for (int c = 0; c < nc; ++c) {
				hdrUnit[c][0] = '\0';
				char *lb = strchr(cells[c], '['), *rb = lb ? strchr(lb, ']') : NULL;
				if (lb && rb && rb > lb + 1) {
					size_t ul = (size_t)(rb - lb - 1);
					if (ul >= sizeof hdrUnit[c]) ul = sizeof hdrUnit[c] - 1;
					memcpy(hdrUnit[c], lb + 1, ul);
					hdrUnit[c][ul] = '\0';
					haveHeaderUnits = 1;
				}
			}
			continue;
		}
		if (cols == 0) cols = nc;
		if (nc != cols || (want && nc != want)) {
			perr(p, v, path, "%s:%d: expected %d columns, got %d", file, lineNo, want ? want : cols, nc);
			bad = 1;
			break;
		}
		if (rows == 0) {
			for (int c = 0; c < cols; ++c) {
				factor[c] = 1;
				offset[c] = 0;
				char cu[64];
				const char *si = columnUnit(unit, c, cu, sizeof cu);
				if (haveHeaderUnits && hdrUnit[c][0]) {
					char one[96], err[300];
					double a, b;
					spf(one, sizeof one, "1 %s", hdrUnit[c]);
					char zero[96];
					spf(zero, sizeof zero, "0 %s", hdrUnit[c]);
					if (ssUnits_Convert(one, si, &a, err, sizeof err) != 0 ||
					    ssUnits_Convert(zero, si, &b, err, sizeof err) != 0) {
						perr(p, v, path, "%s: column %d header: %s", file, c + 1, err);
						bad = 1;
						break;
					}
					offset[c] = b;
					factor[c] = a - b;
				}
			}
			if (bad) break;
		}
		if (SS_GROW(data, cap, (rows + 1L) * cols, 64 * cols) != 0) outOfMemory();
		for (int c = 0; c < cols; ++c) {
			char cu[64], err[300];
			const char *si = columnUnit(unit, c, cu, sizeof cu);
			double x;
			const char *u;
			if (ssUnits_Split(cells[c], &x, &u) == 0 && !*u) {
				x = x * factor[c] + offset[c];
			} else if (ssUnits_Convert(cells[c], si, &x, err, sizeof err) != 0) {
				perr(p, v, path, "%s:%d: column %d: %s", file, lineNo, c + 1, err);
				bad = 1;
				break;
			}
			data[rows * cols + c] = x;
		}
		++rows;
	}
	free(text);
	if (!bad && rows == 0) {
		perr(p, v, path, "table file '%s' has no rows", file);
		bad = 1;
	}
	if (bad) {
		free(data);
		return -1;
	}
	t->rows = rows;
	t->cols = cols;
	t->data = data;
	*store = data;
	return 0;
}

int parseTable(P *p, ssYNode *v, const char *path, const char *unit, ssTable *t, double **store)
{
	int want = countUnits(unit);
	if (v->kind == SS_Y_MAP) {
		Map m;
		if (mapOpen(p, &m, v, path, "a table", &ssKeys_TableFile) != 0) return -1;
		char kp[PATH_LEN];
		joinPath(kp, path, "file");
		ssYNode *f = mapGetValue(&m, "file");
		int rc = -1;
		const char *name = NULL;
		if (!f)
			perr(p, v, path, "a table is a list of rows or {file: table.csv}");
		else if (getString(p, f, kp, &name) == 0) {
			char *full = resolveFile(p->s->dir, name);
			rc = loadCsvTable(p, f, kp, full, unit, t, store);
			free(full);
		}
		mapClose(p, &m, "in a table");
		return rc;
	}
	if (v->kind != SS_Y_SEQ || v->count == 0) {
		perr(p, v, path, "expected a table: a list of rows [[%s], ...] or {file: table.csv}, got %s", unit ? unit : "",
		     kindName(v));
		return -1;
	}
	int rows = v->count, cols = -1, bad = 0;
	double *data = NULL;
	for (int r = 0; r < rows; ++r) {
		ssYNode *row = ssYaml_Deref(v->items[r]);
		char rp[PATH_LEN];
		indexPath(rp, path, r);
		if (!row || row->kind != SS_Y_SEQ) {
			perr(p, row, rp, "a table row is a list of numbers, got %s", kindName(row));
			bad = 1;
			continue;
		}
		if (cols < 0) {
			cols = row->count;
			if ((want && cols != want) || cols == 0) {
				perr(p, row, rp, "expected %d columns (%s), got %d", want, unit, cols);
				bad = 1;
				break;
			}
			data = xcalloc((size_t)rows * (size_t)cols, sizeof *data);
		}
		if (row->count != cols) {
			perr(p, row, rp, "expected %d columns like the first row, got %d", cols, row->count);
			bad = 1;
			continue;
		}
		for (int c = 0; c < cols; ++c) {
			char cp[PATH_LEN], cu[64];
			indexPath(cp, rp, c);
			if (getNumberAs(p, row->items[c], cp, columnUnit(unit, c, cu, sizeof cu), &data[r * cols + c], 0) != 0)
				bad = 1;
		}
	}
	if (bad) {
		free(data);
		return -1;
	}
	t->rows = rows;
	t->cols = cols;
	t->data = data;
	*store = data;
	return 0;
}
