/* Files written so that a crash never leaves a half file: write to "<path>.tmp.<pid>",
 * flush, fsync, rename over the final name. */
#ifndef SS_FSUTIL_H
#define SS_FSUTIL_H

#include <stdio.h>

typedef struct ssAtomicFile {
	FILE *fp;
	char *path;
	char *tmpPath;
} ssAtomicFile;

/** Opens the temporary file; returns its FILE* or NULL (errno set). */
FILE *ssAtomic_Open(ssAtomicFile *af, const char *path);
/** Flushes, syncs, closes and renames. Returns 0 or -1. */
int ssAtomic_Commit(ssAtomicFile *af);
/** As ssAtomic_Commit without the fsync: the file is whole or absent after a crash of the
 *  process, but a crash of the machine may leave it empty. For files a reader rebuilds
 *  when they are unreadable (a campaign's first checkpoint). */
int ssAtomic_CommitUnsynced(ssAtomicFile *af);
/** Closes and removes the temporary file. */
void ssAtomic_Abort(ssAtomicFile *af);

/** mkdir -p; returns 0 or -1 (errno set). */
int ssMkdirP(const char *path);

/** Joins dir and name into a new string (caller frees). */
char *ssPathJoin(const char *dir, const char *name);

/** 0 when path is a regular file of at most maxBytes bytes; else -1 and why (not found, a
 *  folder, a device or pipe, too large) in why. */
int ssFile_CheckRegular(const char *path, size_t maxBytes, char *why, size_t whySize);

/** Reads a whole regular file into a new NUL-terminated buffer; *size gets its length. NULL
 *  on error (errno set; EINVAL for a device, pipe or socket, which are never read). */
char *ssReadFile(const char *path, size_t *size);

#endif
