/*
 * Bad input never crashes the tool: the shipped examples, mutated at random (a fixed seed,
 * so a failure is reproducible) by inserting YAML tokens, deleting spans and replacing
 * characters by numbers, are given to `stagesep validate` and `stagesep run`. Every outcome
 * must be a normal exit with status 0-3, never a signal or a sanitizer report (under the
 * ASan/UBSan pass their exit codes are set to 86 and 87 and their reports searched for).
 *
 * Everything is written inside the test's folder in the build tree (sstmp.h): the mutated
 * scenarios and the run's output folder; a passing run removes it. A write the test itself cannot make, or an output
 * folder the run cannot write ("cannot write", "cannot create"), fails the test: a run that
 * could not record its results proves nothing about the input.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "sstmp.h"

static uint64_t rng = 0x9e3779b97f4a7c15ull;
static uint64_t next(void)
{
	rng ^= rng << 13;
	rng ^= rng >> 7;
	rng ^= rng << 17;
	return rng;
}

int main(void)
{
	static const char *examples[] = {"paper_spring", "paper_cold", "paper_hot", "guided_spring", "recontact"};
	static const char *tokens[] = {"-1e308", "nan", "inf", "'", "\"", "[", "]", "{", "}", ":", "&a", "*a", "- ",
	                               "\n  ", "1e999 kg", "0", "\t", "!!binary", "%", "5 parsec", "-0", "1e-320", "~"};
	const int cases = 40;
	int failures = 0;
	setenv("ASAN_OPTIONS", "detect_leaks=0:exitcode=86", 1);
	setenv("UBSAN_OPTIONS", "halt_on_error=1:exitcode=87", 1);
	for (int i = 0; i < cases; ++i) {
		char path[1024];
		snprintf(path, sizeof path, "%s/examples/%s.yaml", SS_SOURCE_DIR, examples[next() % 5]);
		size_t n;
		char *src = sst_readFile(path, &n);
		if (!src) return 1;
		char *buf = malloc(n + 4096);
		memcpy(buf, src, n + 1);
		int edits = 1 + (int)(next() % 4);
		for (int e = 0; e < edits; ++e) {
			size_t len = strlen(buf), p = len ? next() % len : 0;
			int op = (int)(next() % 10);
			if (op < 4) {
				const char *t = tokens[next() % (sizeof tokens / sizeof *tokens)];
				memmove(buf + p + strlen(t), buf + p, len - p + 1);
				memcpy(buf + p, t, strlen(t));
			} else if (op < 7) {
				size_t k = 1 + next() % 20;
				if (p + k > len) k = len - p;
				memmove(buf + p, buf + p + k, len - p - k + 1);
			} else {
				buf[p] = "0913-"[next() % 5];
			}
		}
		char *scen = sst_mkstemp("mutation_", ".yaml");
		FILE *fp = fopen(scen, "w");
		if (!fp || fputs(buf, fp) < 0 || fclose(fp) != 0) {
			printf("FAIL: cannot write the mutated scenario %s in the build folder\n", scen);
			return 1;
		}
		for (int c = 0; c < 2; ++c) {
			char cmd[2400];
			if (c == 0)
				snprintf(cmd, sizeof cmd, "'%s' validate '%s' 2>&1", SS_TOOL, scen);
			else
				/* at most 400 integrator steps: every input is consumed before the first
				 * step (plugins created, geometry built), and the steps after these would
				 * only repeat what the physics tests cover; a full paper_cold run costs
				 * seconds under the sanitizers, and this test ran 6 minutes there. The cut
				 * run still writes history.csv and summary.json, so the output path is
				 * exercised with the mutated input too. */
				snprintf(cmd, sizeof cmd, "'%s' run '%s' -q --max-steps 400 -o '%s/mutation_out' 2>&1", SS_TOOL, scen,
				         sst_tmpDir());
			FILE *p = popen(cmd, "r");
			static char out[1 << 16];
			size_t got = fread(out, 1, sizeof out - 1, p);
			out[got] = 0;
			char sink[4096];
			while (fread(sink, 1, sizeof sink, p) > 0) {
			}
			int st = pclose(p);
			int code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
			int ok = WIFEXITED(st) && code <= 3 && !strstr(out, "runtime error") && !strstr(out, "AddressSanitizer");
			if (strstr(out, "cannot write") || strstr(out, "cannot create the output folder")) {
				printf("FAIL case %d: the run could not write its output folder (build folder):\n%s\n", i, out);
				ok = 0;
			}
			if (!ok) {
				failures++;
				char keep[4200];
				snprintf(keep, sizeof keep, "%s/mutation_failure_%d.yaml", sst_tmpDir(), i);
				FILE *k = fopen(keep, "w");
				if (k) {
					fputs(buf, k);
					fclose(k);
				}
				printf("FAIL case %d (%s): status %d (signal %d), input kept in %s\n%s\n", i, c ? "run" : "validate",
				       code, WIFSIGNALED(st) ? WTERMSIG(st) : 0, keep, out);
			}
		}
		remove(scen);
		free(scen);
		free(buf);
		free(src);
	}
	printf("%d mutated scenarios, %d failures\n", cases, failures);
	return sst_finish(failures);
}
