#include "util/fsutil.h"
#include "util/grow.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

FILE *ssAtomic_Open(ssAtomicFile *af, const char *path)
{
	memset(af, 0, sizeof *af);
	size_t n = strlen(path) + 32;
	af->path = strdup(path);
	af->tmpPath = malloc(n);
	if (!af->path || !af->tmpPath) {
		free(af->path);
		free(af->tmpPath);
		errno = ENOMEM;
		return NULL;
	}
	snprintf(af->tmpPath, n, "%s.tmp.%ld", path, (long)getpid());
	af->fp = fopen(af->tmpPath, "w");
	if (!af->fp) {
		int e = errno;
		free(af->path);
		free(af->tmpPath);
		memset(af, 0, sizeof *af);
		errno = e;
	}
	return af->fp;
}

static int commitFile(ssAtomicFile *af, int durable)
{
	int rc = 0;
	if (!af->fp) return -1;
	if (fflush(af->fp) != 0 || (durable && fsync(fileno(af->fp)) != 0)) rc = -1;
	if (fclose(af->fp) != 0) rc = -1;
	af->fp = NULL;
	if (rc == 0 && rename(af->tmpPath, af->path) != 0) rc = -1;
	if (rc != 0) unlink(af->tmpPath);
	free(af->path);
	free(af->tmpPath);
	af->path = af->tmpPath = NULL;
	return rc;
}

int ssAtomic_Commit(ssAtomicFile *af) { return commitFile(af, 1); }
int ssAtomic_CommitUnsynced(ssAtomicFile *af) { return commitFile(af, 0); }

void ssAtomic_Abort(ssAtomicFile *af)
{
	if (af->fp) fclose(af->fp);
	if (af->tmpPath) unlink(af->tmpPath);
	free(af->path);
	free(af->tmpPath);
	memset(af, 0, sizeof *af);
}

int ssMkdirP(const char *path)
{
	char *p = strdup(path);
	if (!p) return -1;
	for (char *c = p + 1; *c; ++c) {
		if (*c == '/') {
			*c = 0;
			if (mkdir(p, 0777) != 0 && errno != EEXIST) {
				free(p);
				return -1;
			}
			*c = '/';
		}
	}
	int rc = (mkdir(p, 0777) != 0 && errno != EEXIST) ? -1 : 0;
	free(p);
	return rc;
}

char *ssPathJoin(const char *dir, const char *name)
{
	size_t n = strlen(dir) + strlen(name) + 2;
	char *s = malloc(n);
	if (s) snprintf(s, n, "%s/%s", dir, name);
	return s;
}

int ssFile_CheckRegular(const char *path, size_t maxBytes, char *why, size_t whySize)
{
	struct stat st;
	if (stat(path, &st) != 0) {
		snprintf(why, whySize, "%s", strerror(errno));
		return -1;
	}
	if (S_ISDIR(st.st_mode)) {
		snprintf(why, whySize, "it is a folder, not a file");
		return -1;
	}
	if (!S_ISREG(st.st_mode)) {
		snprintf(why, whySize, "it is not a regular file (a device, a pipe or a socket), which is never read");
		return -1;
	}
	if ((unsigned long long)st.st_size > (unsigned long long)maxBytes) {
		snprintf(why, whySize, "it is %.1f MiB, more than the limit of %.1f MiB", (double)st.st_size / 1048576.0,
		         (double)maxBytes / 1048576.0);
		return -1;
	}
	return 0;
}

char *ssReadFile(const char *path, size_t *size)
{
	/* O_NONBLOCK: opening a FIFO must not wait for a writer; anything not a regular file is
	 * refused before the first read */
	int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
	if (fd < 0) return NULL;
	struct stat st;
	if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
		int e = errno;
		if (fstat(fd, &st) == 0) e = S_ISDIR(st.st_mode) ? EISDIR : EINVAL;
		close(fd);
		errno = e;
		return NULL;
	}
	FILE *fp = fdopen(fd, "rb");
	if (!fp) {
		close(fd);
		return NULL;
	}
	size_t cap = 4096, len = 0;
	char *buf = malloc(cap);
	while (buf) {
		size_t got = fread(buf + len, 1, cap - len - 1, fp);
		len += got;
		if (got == 0) break;
		if (cap - len - 1 == 0 && SS_GROW_SIZE(buf, cap, cap + 1, 4096) != 0) {
			free(buf);
			buf = NULL;
			break;
		}
	}
	int err = ferror(fp);
	fclose(fp);
	if (!buf || err) {
		free(buf);
		return NULL;
	}
	buf[len] = 0;
	if (size) *size = len;
	return buf;
}
