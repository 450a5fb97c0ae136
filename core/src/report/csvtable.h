/*
 * A small reader for the result tables stagesep writes (history.csv, runs.csv,
 * envelope.csv, compare.csv): one header line of column names "name[unit]", then rows of
 * comma-separated cells. Cells are kept as numbers; a cell that is not a number (a status,
 * a part name) is NaN in `data` and its text is kept in `text`.
 */
#ifndef SS_CSVTABLE_H
#define SS_CSVTABLE_H

#include <stddef.h>

typedef struct ssCsvTable {
	int cols;
	int rows;
	char **names;   /**< cols column names, as written ("rel.distance[m]") */
	double *data;   /**< rows x cols, row-major; NaN where the cell is empty or text */
	char **text;    /**< rows x cols; non-NULL only for cells that are not numbers */
} ssCsvTable;

/** Reads a whole table. Returns 0, or -1 with the reason in why. */
int ssCsv_Read(const char *path, ssCsvTable *t, char *why, size_t whySize);
void ssCsv_Free(ssCsvTable *t);

/** Index of the column named exactly name, or -1. */
int ssCsv_Find(const ssCsvTable *t, const char *name);
/** Cell value (NaN outside the table). */
double ssCsv_At(const ssCsvTable *t, int row, int col);
/** Cell text: the kept text, or NULL for a number cell. */
const char *ssCsv_Text(const ssCsvTable *t, int row, int col);

/** Splits "name[unit]" into its name and unit (either buffer may be NULL; unit "" when none). */
void ssCsv_SplitName(const char *column, char *name, size_t nameSize, char *unit, size_t unitSize);

/** Minimum and maximum of a column over finite cells; returns the count of finite cells. */
int ssCsv_Range(const ssCsvTable *t, int col, double *lo, double *hi);

#endif
