/*
 * The analysis commands read their shared options through one parser (cli/anaopts.c): each
 * refuses a bad -j, an unknown option and a second positional argument with exit 2 and a
 * message that names the command and the option, answers --help with exit 0, and a command
 * without its scenario prints its usage to stderr with exit 2. No run is made (every case is
 * refused before a scenario is read), so the test is fast.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "sstcheck.h"

/* runs `stagesep ARGS`, its stderr into err.txt; the exit status */
static int tool(const char *args)
{
	char cmd[1024];
	snprintf(cmd, sizeof cmd, "\"%s\" %s > out.txt 2> err.txt", SS_TOOL, args);
	int st = system(cmd);
	return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* whether file holds text */
static int holds(const char *file, const char *text)
{
	FILE *f = fopen(file, "r");
	if (!f) return 0;
	char buf[8192];
	size_t n = fread(buf, 1, sizeof buf - 1, f);
	fclose(f);
	buf[n] = '\0';
	return strstr(buf, text) != NULL;
}

int main(void)
{
	/* the command word, how it is invoked, its -j floor */
	static const struct {
		const char *name, *invoke;
		int jobsFloor;
	} cmds[] = {
	        {"stagesep sensitivity", "sensitivity", 0},
	        {"stagesep worstcase", "worstcase", 0},
	        {"stagesep mc", "mc --sampling sobol", 0},
	        {"stagesep rare", "rare", 1},
	        {"stagesep screen", "screen", -1}, /* no -j: it makes no run */
	};
	char args[512], msg[256];
	for (size_t c = 0; c < sizeof cmds / sizeof cmds[0]; ++c) {
		snprintf(args, sizeof args, "%s --help", cmds[c].invoke);
		CHECK(tool(args) == 0 && holds("out.txt", "usage: "), "%s --help: exit 0 and the usage", cmds[c].name);
		snprintf(args, sizeof args, "%s", cmds[c].invoke);
		CHECK(tool(args) == 2 && holds("err.txt", "usage: "), "%s alone: exit 2, the usage on stderr",
		      cmds[c].name);
		snprintf(args, sizeof args, "%s a.yaml --frobnicate", cmds[c].invoke);
		snprintf(msg, sizeof msg, "%s: ", cmds[c].name);
		CHECK(tool(args) == 2 && holds("err.txt", msg) && holds("err.txt", "'--frobnicate'"),
		      "%s --frobnicate: exit 2 naming the command and the option", cmds[c].name);
		snprintf(args, sizeof args, "%s a.yaml b.yaml", cmds[c].invoke);
		CHECK(tool(args) == 2 && holds("err.txt", "('b.yaml' is extra)"), "%s a b: exit 2, b is extra",
		      cmds[c].name);
		if (cmds[c].jobsFloor < 0) continue;
		snprintf(args, sizeof args, "%s a.yaml -j %d", cmds[c].invoke, cmds[c].jobsFloor - 1);
		snprintf(msg, sizeof msg, "%s: -j needs a worker count in [%d, ", cmds[c].name, cmds[c].jobsFloor);
		CHECK(tool(args) == 2 && holds("err.txt", msg), "%s -j %d: exit 2 with '%s'", cmds[c].name,
		      cmds[c].jobsFloor - 1, msg);
		snprintf(args, sizeof args, "%s a.yaml --jobs many", cmds[c].invoke);
		CHECK(tool(args) == 2 && holds("err.txt", "not 'many'"), "%s --jobs many: exit 2", cmds[c].name);
		/* a good option set and a missing scenario: the loader's refusal, exit 2 */
		snprintf(args, sizeof args, "%s no_such_scenario.yaml -j 1 --quiet", cmds[c].invoke);
		CHECK(tool(args) == 2 && holds("err.txt", "no_such_scenario.yaml"), "%s on a missing scenario: exit 2",
		      cmds[c].name);
	}
	/* the command's own options still refuse with their own words */
	CHECK(tool("sensitivity a.yaml --step 9") == 2 && holds("err.txt", "--step needs standard deviations in (0, 3], not '9'"),
	      "--step 9 refused");
	CHECK(tool("worstcase a.yaml --sigma 0") == 2 && holds("err.txt", "--sigma needs a sigma level in (0, 20], not '0'"),
	      "--sigma 0 refused");
	CHECK(tool("rare a.yaml --method mcmc") == 2 && holds("err.txt", "--method is subset, form or is, not 'mcmc'"),
	      "--method mcmc refused");
	if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
	return failures ? 1 : 0;
}
