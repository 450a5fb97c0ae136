/*
 * Diagnostics: a list of problems, each with the file, line, column and the key path, so
 * that `stagesep validate` can report every one of them, not just the first.
 */
#ifndef SS_DIAG_H
#define SS_DIAG_H

#include <stdio.h>

typedef enum ssDiagLevel { SS_DIAG_WARNING = 1, SS_DIAG_ERROR = 2 } ssDiagLevel;

typedef struct ssDiagItem {
	ssDiagLevel level;
	char *file;    /**< NULL when not about a file position */
	int line, column;
	char *path;    /**< key path ("bodies[1].mass"), NULL when none */
	char *message;
} ssDiagItem;

typedef struct ssDiag {
	int count;
	int capacity;
	int errors;
	ssDiagItem *items;
} ssDiag;

void ssDiag_Init(ssDiag *d);
void ssDiag_Free(ssDiag *d);
/** Adds a problem; file may be NULL, line/column 0 when unknown, path may be NULL. */
void ssDiag_Add(ssDiag *d, ssDiagLevel level, const char *file, int line, int column,
                const char *path, const char *fmt, ...) __attribute__((format(printf, 7, 8)));
/** Prints "file:line:column: error: path: message" lines. */
void ssDiag_Print(const ssDiag *d, FILE *out);
int ssDiag_HasErrors(const ssDiag *d);

#endif
