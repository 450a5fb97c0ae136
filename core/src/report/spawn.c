#include "report/spawn.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "util/fsutil.h"

static double nowSeconds(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

char *ssSpawn_Which(const char *program)
{
	if (!program || !*program) return NULL;
	/* a relative path is made absolute: the child may run in another folder (gnuplot runs in
	 * figures/), where "./mygnuplot" would name nothing */
	if (strchr(program, '/'))
		return access(program, X_OK) != 0 ? NULL : program[0] == '/' ? strdup(program) : realpath(program, NULL);
	const char *path = getenv("PATH");
	if (!path) path = "/usr/local/bin:/usr/bin:/bin";
	char *copy = strdup(path);
	if (!copy) return NULL;
	char *save = NULL;
	for (char *d = strtok_r(copy, ":", &save); d; d = strtok_r(NULL, ":", &save)) {
		char *f = ssPathJoin(*d ? d : ".", program);
		struct stat st;
		if (f && stat(f, &st) == 0 && S_ISREG(st.st_mode) && access(f, X_OK) == 0) {
			free(copy);
			if (f[0] != '/') {
				char *abs = realpath(f, NULL);
				free(f);
				f = abs;
			}
			return f;
		}
		free(f);
	}
	free(copy);
	return NULL;
}

int ssSpawn_Start(const char *const *argv, const ssSpawnOptions *opt, ssSpawnJob *job, char *why, size_t whySize)
{
	ssSpawnOptions none = {0};
	if (!opt) opt = &none;
	memset(job, 0, sizeof *job);
	snprintf(job->prog, sizeof job->prog, "%s", argv[0]);
	char *exe = ssSpawn_Which(argv[0]);
	if (!exe) {
		snprintf(why, whySize, "%s: program not found", argv[0]);
		return -1;
	}
	fflush(NULL);
	pid_t pid = fork();
	if (pid < 0) {
		snprintf(why, whySize, "fork: %s", strerror(errno));
		free(exe);
		return -1;
	}
	if (pid == 0) {
		/* child: only async-signal-safe calls from here */
		int in = open("/dev/null", O_RDONLY);
		if (in >= 0) {
			dup2(in, 0);
			close(in);
		}
		int out = open(opt->outPath ? opt->outPath : "/dev/null", O_WRONLY | O_CREAT | O_TRUNC, 0666);
		if (out >= 0) {
			dup2(out, 1);
			if (!opt->errPath) dup2(out, 2);
			close(out);
		}
		if (opt->errPath) {
			int err = open(opt->errPath, O_WRONLY | O_CREAT | O_TRUNC, 0666);
			if (err >= 0) {
				dup2(err, 2);
				close(err);
			}
		}
		if (opt->cwd && chdir(opt->cwd) != 0) _exit(126);
		setpgid(0, 0); /* its own group, so a timeout ends its children too */
		execv(exe, (char *const *)argv);
		_exit(127);
	}
	setpgid(pid, pid); /* also here, so the group exists before any kill */
	free(exe);
	job->pid = (int)pid;
	job->t0 = nowSeconds();
	job->timeout = opt->timeout;
	job->cwdGiven = opt->cwd != NULL;
	return 0;
}

static int exitMeaning(const ssSpawnJob *job, int status, char *why, size_t whySize)
{
	if (WIFEXITED(status)) {
		int code = WEXITSTATUS(status);
		if (code == 127) snprintf(why, whySize, "%s: could not be executed", job->prog);
		else if (code == 126 && job->cwdGiven) snprintf(why, whySize, "%s: cannot enter its working folder", job->prog);
		else snprintf(why, whySize, "%s: exit status %d", job->prog, code);
		return code;
	}
	if (WIFSIGNALED(status)) {
		snprintf(why, whySize, "%s: killed by signal %d", job->prog, WTERMSIG(status));
		return -1;
	}
	snprintf(why, whySize, "%s: ended abnormally", job->prog);
	return -1;
}

int ssSpawn_Check(ssSpawnJob *job, char *why, size_t whySize)
{
	if (job->pid <= 0) {
		snprintf(why, whySize, "%s: not running", job->prog);
		return -1;
	}
	int status = 0;
	pid_t pid = (pid_t)job->pid;
	pid_t r = waitpid(pid, &status, WNOHANG);
	if (r == pid) {
		job->pid = 0;
		return exitMeaning(job, status, why, whySize);
	}
	if (r < 0 && errno != EINTR) {
		snprintf(why, whySize, "%s: waitpid: %s", job->prog, strerror(errno));
		job->pid = 0;
		return -1;
	}
	if (job->timeout > 0 && nowSeconds() - job->t0 > job->timeout) {
		kill(-pid, SIGKILL);
		kill(pid, SIGKILL);
		waitpid(pid, &status, 0);
		job->pid = 0;
		snprintf(why, whySize, "%s: killed after the %.0f s timeout", job->prog, job->timeout);
		return -1;
	}
	return -2;
}

int ssSpawn_Run(const char *const *argv, const ssSpawnOptions *opt, char *why, size_t whySize)
{
	ssSpawnJob job;
	if (ssSpawn_Start(argv, opt, &job, why, whySize) != 0) return -1;
	for (;;) {
		int rc = ssSpawn_Check(&job, why, whySize);
		if (rc != -2) return rc;
		struct timespec ts = {0, 2 * 1000 * 1000};
		nanosleep(&ts, NULL);
	}
}
