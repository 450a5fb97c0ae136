/*
 * The checks of the tests that do not take sstest.h (libc only), one copy instead of one per
 * test file (issue 14, duplicates):
 *   CHECK(cond, fmt, ...)      silent when cond holds; else "file:line: FAILED cond: message"
 *                              on stderr, counted in `failures`
 *   CHECK_LOG(ok, fmt, ...)    every check on stdout, "ok   message" or "FAIL message" (the
 *                              log shows the margins that passed too), counted in `failures`
 * `failures` belongs to this header (each test executable includes it once); a test ends
 * with `return failures ? 1 : 0` or sst_finish(failures).
 */
#ifndef SSTCHECK_H
#define SSTCHECK_H

#include <stdio.h>

static int failures;

#define CHECK(cond, ...)                                                      \
	do {                                                                      \
		if (!(cond)) {                                                        \
			++failures;                                                       \
			fprintf(stderr, "%s:%d: FAILED %s: ", __FILE__, __LINE__, #cond); \
			fprintf(stderr, __VA_ARGS__);                                     \
			fputc('\n', stderr);                                              \
		}                                                                     \
	} while (0)

#define CHECK_LOG(ok, ...)                    \
	do {                                      \
		int ok_ = (ok);                       \
		printf("%s ", ok_ ? "ok  " : "FAIL"); \
		printf(__VA_ARGS__);                  \
		printf("\n");                         \
		if (!ok_) failures++;                 \
	} while (0)

#endif
