/*
 * Where a test may write: its own folder inside the build tree, never /tmp (issue 16: two
 * runs of the suite must not collide, a test must not leave files behind outside the build,
 * and a test that cannot write must fail instead of counting that as fine).
 *
 * The folder is $SS_TEST_TMPDIR, which ss_add_test sets per test to
 * <build>/tests/<area>/tmp/<test name>; run by hand, the test uses the same path compiled in
 * (SS_TEST_TMPDIR_DEFAULT). It is created on first use. When it cannot be created, or a file
 * or folder cannot be made in it, the test stops with exit status 1 and says why. A test that
 * passes removes it (sst_finish); a failing one keeps it and says where it is.
 *
 * Header-only, libc only: usable by the tests of the public interface too.
 */
#ifndef SS_TMP_H
#define SS_TMP_H

/* mkstemps and nftw's FTW_PHYS/FTW_DEPTH: _DEFAULT_SOURCE and _XOPEN_SOURCE=700, which
 * stagesep_core's compile definitions give every test */
#include <errno.h>
#include <ftw.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef SS_TEST_TMPDIR_DEFAULT
#error "SS_TEST_TMPDIR_DEFAULT is set by ss_add_test (tests/CMakeLists.txt)"
#endif

/* mkdir -p; 0, or -1 with errno */
static inline int sst_mkdirs(const char *path)
{
	char buf[4096];
	size_t n = strlen(path);
	if (n == 0 || n >= sizeof buf) {
		errno = ENAMETOOLONG;
		return -1;
	}
	memcpy(buf, path, n + 1);
	for (char *p = buf + 1; *p; ++p) {
		if (*p != '/') continue;
		*p = 0;
		if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
		*p = '/';
	}
	if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
	struct stat st;
	if (stat(buf, &st) != 0) return -1;
	if (!S_ISDIR(st.st_mode)) {
		errno = ENOTDIR;
		return -1;
	}
	return 0;
}

/** The test's own folder (created on first use); the test stops (exit 1) when it cannot be. */
static inline const char *sst_tmpDir(void)
{
	static char dir[4096];
	if (dir[0]) return dir;
	const char *env = getenv("SS_TEST_TMPDIR");
	const char *want = env && env[0] ? env : SS_TEST_TMPDIR_DEFAULT;
	if (want[0] != '/' || strlen(want) >= sizeof dir) {
		fprintf(stderr, "FAIL: the test folder '%s' is not an absolute path of fewer than %zu bytes\n", want,
		        sizeof dir);
		exit(1);
	}
	if (sst_mkdirs(want) != 0 || access(want, W_OK) != 0) {
		fprintf(stderr, "FAIL: cannot create the test folder %s: %s\n", want, strerror(errno));
		exit(1);
	}
	snprintf(dir, sizeof dir, "%s", want);
	return dir;
}

/* The paths made below stay reachable from here until the test exits, so a test need not
 * free them: LeakSanitizer reports only unreachable blocks (the sanitizer pass of the suite
 * failed six tests on these 60-byte paths). A test may still free one. */
static char *sst_keptPaths[256];
static int sst_keptCount;
static inline char *sst_keepPath(char *path)
{
	if (sst_keptCount < 256) sst_keptPaths[sst_keptCount++] = path;
	return path;
}

/** A new, unique folder <test folder>/<prefix>XXXXXX (malloc'd path, kept reachable until exit:
 *  freeing it is optional); exit 1 when it cannot be made. */
static inline char *sst_mkdtemp(const char *prefix)
{
	const char *base = sst_tmpDir();
	size_t n = strlen(base) + strlen(prefix) + 8;
	char *path = malloc(n + 1);
	if (!path) exit(1);
	snprintf(path, n + 1, "%s/%sXXXXXX", base, prefix);
	if (!mkdtemp(path)) {
		fprintf(stderr, "FAIL: cannot create a folder %s: %s\n", path, strerror(errno));
		exit(1);
	}
	return sst_keepPath(path);
}

/** A new, unique empty file <test folder>/<prefix>XXXXXX<suffix> (malloc'd path, kept
 *  reachable until exit); exit 1 when it cannot be made. */
static inline char *sst_mkstemp(const char *prefix, const char *suffix)
{
	const char *base = sst_tmpDir();
	size_t n = strlen(base) + strlen(prefix) + strlen(suffix) + 8;
	char *path = malloc(n + 1);
	if (!path) exit(1);
	snprintf(path, n + 1, "%s/%sXXXXXX%s", base, prefix, suffix);
	int fd = mkstemps(path, (int)strlen(suffix));
	if (fd < 0 || close(fd) != 0) {
		fprintf(stderr, "FAIL: cannot create a file %s: %s\n", path, strerror(errno));
		exit(1);
	}
	return sst_keepPath(path);
}

static inline int sst_removeOne(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
	(void)st;
	(void)ftw;
	return (flag == FTW_DP ? rmdir(path) : unlink(path)) != 0 ? -1 : 0;
}

/** Removes path and everything below it (symbolic links are removed, not followed);
 *  0, or -1 when something could not be removed. A missing path is not an error. */
static inline int sst_removeTree(const char *path)
{
	struct stat st;
	if (!path) {
		errno = EINVAL;
		return -1;
	}
	if (lstat(path, &st) != 0) return errno == ENOENT ? 0 : -1;
	return nftw(path, sst_removeOne, 16, FTW_DEPTH | FTW_PHYS);
}

/** The end of a test: failures == 0 removes the test's folder (a leftover that cannot be
 *  removed is a failure: the next run would see it); otherwise keeps it and says where.
 *  Returns the exit status (0, or 1). */
/* The whole file at path, NUL-terminated (malloc'd; *size, when size is not NULL, gets its
 * length without the NUL); NULL when it cannot be opened or read in full, or memory runs out.
 * The tests had a copy each. */
static inline char *sst_readFile(const char *path, size_t *size)
{
	FILE *fp = fopen(path, "rb");
	if (!fp) return NULL;
	char *b = NULL;
	long n = fseek(fp, 0, SEEK_END) == 0 ? ftell(fp) : -1;
	if (n >= 0 && fseek(fp, 0, SEEK_SET) == 0 && (b = malloc((size_t)n + 1)) != NULL &&
	    fread(b, 1, (size_t)n, fp) != (size_t)n) {
		free(b);
		b = NULL;
	}
	fclose(fp);
	if (!b) return NULL;
	b[n] = 0;
	if (size) *size = (size_t)n;
	return b;
}

static inline int sst_finish(int failures)
{
	const char *env = getenv("SS_TEST_TMPDIR");
	const char *dir = env && env[0] ? env : SS_TEST_TMPDIR_DEFAULT;
	if (failures) {
		struct stat st;
		if (stat(dir, &st) == 0) fprintf(stderr, "%d failure(s): the test's files are kept in %s\n", failures, dir);
		return 1;
	}
	if (sst_removeTree(dir) != 0) {
		fprintf(stderr, "FAIL: cannot remove the test folder %s: %s\n", dir, strerror(errno));
		return 1;
	}
	/* The area's tmp/ stays, empty: removing it raced with another test of the area making
	 * its folder in it between sst_mkdirs' two mkdir calls (physics_breakpoints_events
	 * failed once with "cannot create the test folder ...: No such file or directory"). */
	return 0;
}

#endif
