/*
 * sstmp.h, where every test writes (issue 16): the folder is inside the build tree (never
 * /tmp), is the one ctest names in SS_TEST_TMPDIR, is created on first use, holds the files
 * and folders the helpers make; a passing test removes it, a failing one keeps it; and a test
 * that cannot create it, or cannot write its input there, stops with a nonzero status and
 * says why (run as a child process of this test with SS_TEST_TMPDIR below a regular file,
 * which no user, root included, can create a folder in).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sstest.h"

static int isDir(const char *p)
{
	struct stat st;
	return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

static int isFile(const char *p)
{
	struct stat st;
	return stat(p, &st) == 0 && S_ISREG(st.st_mode);
}

/* the child modes: what a test does first */
static int child(const char *mode)
{
	if (!strcmp(mode, "tmpdir")) sst_tmpDir();
	else if (!strcmp(mode, "mkdtemp")) sst_mkdtemp("x_");
	else if (!strcmp(mode, "write")) sst_write_temp("name: x\n");
	else return 99;
	return 0; /* reached only when the folder could be made: the parent counts it as a failure */
}

/* Runs this program in child mode with SS_TEST_TMPDIR=dir; returns its status, its
 * stderr in err. */
static int runChild(const char *self, const char *mode, const char *dir, char *err, size_t errSize)
{
	char cmd[8192];
	snprintf(cmd, sizeof cmd, "SS_TEST_TMPDIR='%s' '%s' --child %s 2>&1", dir, self, mode);
	return sst_sh(cmd, err, errSize);
}

int main(int argc, char **argv)
{
	if (argc == 3 && !strcmp(argv[1], "--child")) return child(argv[2]);
	char self[4096];
	ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
	if (n <= 0) return 1;
	self[n] = 0;

	const char *env = getenv("SS_TEST_TMPDIR");
	sst_check(env && !strcmp(env, SS_TEST_TMPDIR_DEFAULT), "ctest sets SS_TEST_TMPDIR to this test's folder", env);
	const char *dir = sst_tmpDir();
	sst_check(!strncmp(dir, SS_BUILD_DIR "/", strlen(SS_BUILD_DIR) + 1), "the folder is inside the build tree", dir);
	/* not the shared /tmp: that follows from the line above unless the build tree itself is
	 * under /tmp (a clone there), where the check would refuse the right folder */
	int buildInTmp = !strncmp(SS_BUILD_DIR, "/tmp/", 5);
	sst_check(buildInTmp || strncmp(dir, "/tmp/", 5) != 0, "the folder is not in /tmp", dir);
	sst_check(isDir(dir) && access(dir, W_OK) == 0, "the folder is created on first use and writable", dir);

	char *sub = sst_mkdtemp("sub_"), *file = sst_mkstemp("f_", ".yaml"), *yaml = sst_write_temp("name: x\n");
	size_t dl = strlen(dir);
	sst_check(isDir(sub) && !strncmp(sub, dir, dl) && sub[dl] == '/', "sst_mkdtemp makes a folder inside it", sub);
	sst_check(isFile(file) && !strncmp(file, dir, dl) && !strcmp(file + strlen(file) - 5, ".yaml"),
	          "sst_mkstemp makes an empty file inside it with the suffix", file);
	sst_check(isFile(yaml) && !strncmp(yaml, dir, dl), "sst_write_temp writes inside it", yaml);
	char *again = sst_mkdtemp("sub_");
	sst_check(strcmp(again, sub) != 0 && isDir(again), "two folders of one prefix differ", again);

	/* a folder that cannot be created: every helper stops the test with status 1 and a reason */
	char blocker[5000], below[5100], out[4096];
	snprintf(blocker, sizeof blocker, "%s/a_file", dir);
	sst_writeText(blocker, "not a folder\n");
	snprintf(below, sizeof below, "%s/tmp", blocker);
	static const char *modes[] = {"tmpdir", "mkdtemp", "write"};
	for (int i = 0; i < 3; ++i) {
		int st = runChild(self, modes[i], below, out, sizeof out);
		char what[200];
		snprintf(what, sizeof what, "%s: a test folder that cannot be created fails the test (status 1, reason)",
		         modes[i]);
		sst_check(st == 1 && strstr(out, "FAIL: cannot create the test folder") && strstr(out, below), what, out);
	}
	int st = runChild(self, "tmpdir", "relative/tmp", out, sizeof out);
	sst_check(st == 1 && strstr(out, "not an absolute path"), "a relative SS_TEST_TMPDIR is refused", out);

	/* sst_removeTree: a tree with a symbolic link out of it removes the link, not its target */
	char target[5000], link[5100], nested[5100];
	snprintf(target, sizeof target, "%s/keep.txt", SS_BUILD_DIR "/tests/common");
	sst_writeText(target, "outside the removed tree\n");
	snprintf(nested, sizeof nested, "%s/a/b", sub);
	sst_check(sst_mkdirs(nested) == 0, "sst_mkdirs makes nested folders", nested);
	snprintf(link, sizeof link, "%s/a/link", sub);
	sst_check(symlink(target, link) == 0, "a symbolic link in the tree", link);
	sst_check(sst_removeTree(sub) == 0 && !isDir(sub) && isFile(target),
	          "sst_removeTree removes the tree, not what a link in it points to", sub);
	unlink(target);
	sst_check(sst_removeTree(sub) == 0, "removing a missing tree is not an error", sub);

	/* sst_finish: a failing test keeps its folder ... */
	sst_check(sst_finish(3) == 1 && isDir(dir), "sst_finish(failures) keeps the folder and returns 1", dir);
	free(sub);
	free(file);
	free(yaml);
	free(again);
	if (sst_failures) return sst_finish(sst_failures);
	/* ... a passing one removes it (checked last: it is this test's own folder) */
	int rc = sst_finish(0);
	if (rc != 0 || isDir(dir)) {
		printf("FAIL sst_finish(0) removes the folder (status %d, %s)\n", rc, isDir(dir) ? "still there" : "gone");
		return 1;
	}
	printf("ok   sst_finish(0) removes the folder\n");
	return 0;
}
