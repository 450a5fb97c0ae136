#include "util/diag.h"

#include "util/grow.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

static char *dupOrNull(const char *s) { return s ? strdup(s) : NULL; }

void ssDiag_Init(ssDiag *d) { memset(d, 0, sizeof *d); }

void ssDiag_Free(ssDiag *d)
{
	for (int i = 0; i < d->count; ++i) {
		free(d->items[i].file);
		free(d->items[i].path);
		free(d->items[i].message);
	}
	free(d->items);
	memset(d, 0, sizeof *d);
}

void ssDiag_Add(ssDiag *d, ssDiagLevel level, const char *file, int line, int column,
                const char *path, const char *fmt, ...)
{
	if (!d) return;
	/* counted before anything can fail: an error whose text is lost is still an error */
	if (level == SS_DIAG_ERROR) d->errors++;
	if (SS_GROW(d->items, d->capacity, d->count + 1L, 8) != 0) return; /* out of memory: drop the message rather than crash */
	char buf[1024];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	ssDiagItem *it = &d->items[d->count++];
	it->level = level;
	it->file = dupOrNull(file);
	it->line = line;
	it->column = column;
	it->path = dupOrNull(path);
	it->message = strdup(buf);
	if (!it->message || (file && !it->file) || (path && !it->path)) { /* out of memory: as above */
		free(it->file);
		free(it->path);
		free(it->message);
		d->count--;
	}
}

void ssDiag_Print(const ssDiag *d, FILE *out)
{
	for (int i = 0; i < d->count; ++i) {
		const ssDiagItem *it = &d->items[i];
		if (it->file && it->line > 0)
			fprintf(out, "%s:%d:%d: ", it->file, it->line, it->column);
		else if (it->file)
			fprintf(out, "%s: ", it->file);
		fprintf(out, "%s: ", it->level == SS_DIAG_ERROR ? "error" : "warning");
		if (it->path) fprintf(out, "%s: ", it->path);
		fprintf(out, "%s\n", it->message ? it->message : "(message lost: out of memory)");
	}
}

int ssDiag_HasErrors(const ssDiag *d) { return d->errors > 0; }
