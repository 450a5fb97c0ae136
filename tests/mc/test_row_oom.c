/*
 * One error policy (issue 14): formatting a runs.csv row or header runs out of memory ->
 * NULL, never abort() (core/src/mc/row.c aborted). Every allocation the formatter makes is
 * made to fail in turn (the test links with -Wl,--wrap=malloc,--wrap=realloc: the wrappers
 * fail the chosen call and pass every other one to the real allocator), and each time the
 * result must be NULL or the very row that memory to spare gives; with no failure injected
 * the rows are as before. Under ASan the lead's sanitizer run also sees that nothing leaks
 * on these paths.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mc/mc.h"
#include "plugin/registry.h"
#include "sstest.h"

void *__real_malloc(size_t size);
void *__real_realloc(void *p, size_t size);
void *__wrap_malloc(size_t size);
void *__wrap_realloc(void *p, size_t size);

/* -1: no failure; n >= 0: the n-th allocation from now fails (and only that one) */
static long failAt = -1, calls;

static int failNow(void)
{
	if (failAt < 0) return 0;
	return calls++ == failAt;
}

void *__wrap_malloc(size_t size) { return failNow() ? NULL : __real_malloc(size); }
void *__wrap_realloc(void *p, size_t size) { return failNow() ? NULL : __real_realloc(p, size); }

static void arm(long n)
{
	calls = 0;
	failAt = n;
}

int main(void)
{
	ssRegistry *reg = ssCreateRegistry(0);
	ssRegistry_AddFolder(reg, SS_PLUGIN_DIR);
	ssScenario *s = sst_load(SS_SOURCE_DIR "/examples/paper_spring.yaml", reg);
	if (!s) return 1;
	/* the nominal run: a successful outcome to format */
	ssRunOutcome ok;
	memset(&ok, 0, sizeof ok);
	ssRunOptions opt = ssDefaultRunOptions();
	opt.quiet = 1;
	ssDiag d;
	ssDiag_Init(&d);
	int rc = ssSimulate(s, &opt, NULL, &ok, &d);
	ssDiag_Free(&d);
	SST_CHECK(rc == 0 && ok.status == SS_RUN_OK, "nominal run: %s", ok.message);
	double *values = calloc((size_t)s->dispersionCount + 1, sizeof *values);
	if (!values) return 1;
	for (int k = 0; k < s->dispersionCount; ++k) {
		const double *nominal = ssScenario_ValueSlot(s, &s->dispersions[k].target);
		values[k] = nominal ? *nominal : 0;
	}
	/* a message longer than the first buffer (256 bytes), so the row grows more than once */
	char message[1200];
	memset(message, 'm', sizeof message - 1);
	message[sizeof message - 1] = 0;

	char *refHeader = ssMc_RunsHeader(s);
	char *refOk = ssMc_FormatRow(s, 7, values, &ok, NULL, NULL);
	char *refFailed = ssMc_FormatRow(s, 8, values, NULL, NULL, message);
	SST_CHECK(refHeader && refOk && refFailed, "rows with memory to spare");
	if (!refHeader || !refOk || !refFailed) return 1;

	const char *what[3] = {"header", "ok row", "failed row"};
	for (int which = 0; which < 3; ++which) {
		long refused = 0, n;
		for (n = 0; n < 10000; ++n) {
			arm(n);
			char *got = which == 0 ? ssMc_RunsHeader(s)
			            : which == 1 ? ssMc_FormatRow(s, 7, values, &ok, NULL, NULL)
			                         : ssMc_FormatRow(s, 8, values, NULL, NULL, message);
			long made = calls;
			arm(-1);
			const char *ref = which == 0 ? refHeader : which == 1 ? refOk : refFailed;
			if (got) SST_CHECK(!strcmp(got, ref), "%s with allocation %ld failing: other text", what[which], n);
			else refused++;
			free(got);
			if (n >= made) break; /* allocation n was never reached: every one has failed once */
		}
		printf("ok   %s: each of its %ld allocations failed in turn, %ld times NULL, never a wrong text\n",
		       what[which], n, refused);
		SST_CHECK(refused == n, "%s: %ld of %ld failing allocations gave NULL (all must)", what[which], refused, n);
		SST_CHECK(n > 0, "%s allocates", what[which]);
	}
	free(refHeader);
	free(refOk);
	free(refFailed);
	free(values);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	printf("%s\n", sst_failures ? "FAILED" : "all ok");
	return sst_failures ? 1 : 0;
}
