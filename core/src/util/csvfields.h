/*
 * The one field splitter of the core's CSV readers: the result tables (report/csvtable.c:
 * comma-separated, quoted fields, empty fields kept) and the scenario's parameter tables
 * (scenario/tables.c: ',' or white space between columns, runs of separators counted once).
 */
#ifndef SS_CSVFIELDS_H
#define SS_CSVFIELDS_H

enum {
	/** A field that opens with '"' runs to the closing quote; "" inside it is one quote. */
	SS_CSV_QUOTED = 1,
	/** A run of separators separates once, and separators at the ends of the line separate
	 *  nothing (columns aligned with spaces): no field is ever empty. */
	SS_CSV_MERGE_SEPARATORS = 2,
};

/** Splits line at any character of seps. With fields, the line is cut in place (each field
 *  ends with a NUL) and the first maxFields fields are stored; with fields NULL the line is
 *  left as it is. Returns the number of fields the line has (which may exceed maxFields). */
int ssCsv_SplitFields(char *line, const char *seps, int flags, char **fields, int maxFields);

#endif
