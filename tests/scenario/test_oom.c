/*
 * Allocation failure while parsing (issue 16): a 50 MB list of 25 M items ran out of memory
 * inside the parser and came out as a smaller valid document (validate said "ok", run said
 * "it has 0 bodies"). In a child with a small address space (RLIMIT_AS), a scenario that
 * needs far more memory than allowed must be refused, and refused as out of memory, never
 * crash: a list too long for the YAML tree, and (issue 14, one error policy) a CSV table
 * file whose rows do not fit, which fails inside the scenario parser itself (it aborted).
 *
 * The sanitizer build reserves terabytes of address space, so RLIMIT_AS cannot work there:
 * this test exits 77 (skipped, visible as such in ctest) in that build only.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "plugin/registry.h"
#include "scenario/scenario.h"

#define HEAD                                                                                                   \
	"time: {end: 1 s}\n"                                                                                       \
	"bodies:\n"                                                                                                \
	"  - {name: lower, mass: 2000 kg, inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2}}\n"      \
	"  - {name: upper, mass: 500 kg, inertia: {Ix: 300 kg m^2, Iy: 2000 kg m^2, Iz: 2000 kg m^2}}\n"

static int diagHas(const ssDiag *d, const char *needle)
{
	for (int i = 0; i < d->count; ++i)
		if (d->items[i].message && strstr(d->items[i].message, needle)) return 1;
	return 0;
}

static int child(const char *scenario)
{
	/* the unit system loaded first (a warm-up load), then 96 MB more address space at most */
	FILE *fp = fopen("oom_warm.yaml", "w");
	if (!fp) return 10;
	fputs(HEAD, fp);
	fclose(fp);
	ssDiag d;
	ssDiag_Init(&d);
	ssRegistry *reg = ssCreateRegistry(0);
	ssRegistry_AddFolder(reg, SS_PLUGIN_DIR);
	ssScenario_Destroy(ssLoadScenario("oom_warm.yaml", reg, &d));
	ssDiag_Free(&d);
	FILE *st = fopen("/proc/self/statm", "r");
	unsigned long pages = 0;
	if (!st || fscanf(st, "%lu", &pages) != 1) return 11;
	fclose(st);
	struct rlimit rl;
	rl.rlim_cur = rl.rlim_max = pages * (unsigned long)sysconf(_SC_PAGESIZE) + (96ul << 20);
	if (setrlimit(RLIMIT_AS, &rl) != 0) return 12;
	ssDiag_Init(&d);
	ssScenario *s = ssLoadScenario(scenario, reg, &d);
	int refused = s == NULL && ssDiag_HasErrors(&d);
	int named = diagHas(&d, "out of memory");
	for (int i = 0; i < d.count && i < 5; ++i)
		printf("  %d:%d %s\n", d.items[i].line, d.items[i].column, d.items[i].message ? d.items[i].message : "(lost)");
	return !refused ? 1 : !named ? 2 : 0;
}

int main(void)
{
#if defined(__SANITIZE_ADDRESS__)
	(void)child; /* kept compiled in both builds so it cannot rot unseen */
	printf("skipped: RLIMIT_AS cannot limit a sanitizer build (it reserves terabytes of address space)\n");
	return 77;
#else
	FILE *fp = fopen("oom_many.yaml", "w");
	if (!fp) return 1;
	fputs(HEAD "description: x\nvalues: [", fp);
	/* 2.4 M one-character items in 7.2 MB: the tree alone needs more than 250 MB */
	for (long i = 0; i < 2400000; ++i) fputs("1, ", fp);
	fputs("1]\n", fp);
	if (fclose(fp) != 0) return 1;
	/* 14 M rows of 2 cells in 56 MB (under the 64 MiB table file limit): the file fits in
	 * the 96 MB allowed, its 224 MB of values do not */
	fp = fopen("oom_table.csv", "w");
	if (!fp) return 1;
	for (long i = 0; i < 14000000; ++i) fputs("0,1\n", fp);
	if (fclose(fp) != 0) return 1;
	fp = fopen("oom_table.yaml", "w");
	if (!fp) return 1;
	fputs(HEAD "forces:\n  - {plugin: residual_thrust, body: lower, thrust_table: {file: oom_table.csv}}\n", fp);
	if (fclose(fp) != 0) return 1;
	static const char *const cases[2][2] = {{"oom_many.yaml", "a list too long for the YAML tree"},
	                                        {"oom_table.yaml", "a CSV table whose values do not fit"}};
	int failed = 0;
	for (int k = 0; k < 2; ++k) {
		fflush(stdout);
		pid_t pid = fork();
		if (pid < 0) return 1;
		if (pid == 0) {
			int rc = child(cases[k][0]);
			fflush(stdout);
			_exit(rc);
		}
		int st;
		if (waitpid(pid, &st, 0) != pid) return 1;
		const char *what = cases[k][1];
		if (!WIFEXITED(st)) {
			printf("FAIL: %s: the child parsing under RLIMIT_AS died of signal %d\n", what, WTERMSIG(st));
			failed = 1;
			continue;
		}
		switch (WEXITSTATUS(st)) {
		case 0: printf("%s: refused as out of memory: ok\n", what); break;
		case 1: printf("FAIL: %s: out of memory while parsing, and the scenario was accepted\n", what); failed = 1; break;
		case 2: printf("FAIL: %s: out of memory while parsing: refused, but not as out of memory\n", what); failed = 1; break;
		default: printf("FAIL: %s: the child could not set up (%d)\n", what, WEXITSTATUS(st)); failed = 1; break;
		}
	}
	remove("oom_many.yaml");
	remove("oom_table.yaml");
	remove("oom_table.csv");
	remove("oom_warm.yaml");
	return failed;
#endif
}
