/*
 * Embedding stagesep through its public header alone (issue 14): this file is compiled
 * without the core's private include folder (core/src), so it can use nothing but
 * include/stagesep/stagesep.h. It loads the paper's spring separation, runs it into a
 * result folder and runs a 4-run campaign, and checks what a program embedding the library
 * relies on: a bad file is refused with a located problem, the run completes with its
 * requirements met, the folders hold their files, the campaign's runs all succeed.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "stagesep/stagesep.h"

/* the core's private headers must not be reachable from here (core/src is PRIVATE) */
#if defined(__has_include)
#if __has_include("scenario/scenario.h")
#error "core/src is on this test's include path: the public interface is not alone"
#endif
#endif

static int failures;

static void check(int ok, const char *what)
{
	printf("%s %s\n", ok ? "ok  " : "FAIL", what);
	failures += !ok;
}

static int exists(const char *dir, const char *file)
{
	char path[1024];
	snprintf(path, sizeof path, "%s/%s", dir, file);
	return access(path, R_OK) == 0;
}

int main(void)
{
	ssRegistry *reg = ssCreateRegistry(0);
	ssRegistry_AddFolder(reg, SS_PLUGIN_DIR);

	ssDiag *diag = ssDiag_New();
	FILE *fp = fopen("embed_bad.yaml", "w");
	if (!fp) return 1;
	fputs("time: {end: 1 s}\nbodies: 3\n", fp);
	fclose(fp);
	ssScenario *bad = ssLoadScenario("embed_bad.yaml", reg, diag);
	check(bad == NULL && ssDiag_HasErrors(diag) && ssDiag_Count(diag) > 0 && ssDiag_Message(diag, 0) &&
	          strstr(ssDiag_Message(diag, 0), "list"),
	      "a scenario whose bodies are not a list is refused with the problem");
	ssDiag_Delete(diag);
	remove("embed_bad.yaml");

	diag = ssDiag_New();
	ssScenario *s = ssLoadScenario(SS_SOURCE_DIR "/examples/paper_spring.yaml", reg, diag);
	check(s != NULL && !ssDiag_HasErrors(diag), "paper_spring.yaml loads");
	if (!s) {
		ssDiag_Print(diag, stderr);
		return 1;
	}
	ssRunSummary run;
	int rc = ssRunToFolder(s, "embed_run", &run, diag);
	check(rc == 0 && run.completed && run.tFinal > 0, "the nominal run completes");
	check(run.requirementsMet, "its requirements are met (as `stagesep run` reports)");
	/* paper_spring has geometry and the parts never touch: a least clearance of 0.15 m
	 * (its exact value is checked against the tool's summary.json in tests/install) */
	check(run.hasGeometry && run.minClearance > 0 && run.minClearance < 1 && run.tMinClearance >= 0,
	      "the summary carries the least clearance (API 2)");
	check(exists("embed_run", "history.csv") && exists("embed_run", "summary.json"),
	      "the run folder has history.csv and summary.json");

	ssCampaignSettings cs = {.runs = 4, .seed = 3, .jobs = 1, .outDir = "embed_mc", .overwrite = 1};
	ssCampaignSummary mc;
	rc = ssRunCampaign(s, &cs, &mc, diag);
	check(rc == 0 && mc.runs == 4 && mc.ok == 4 && mc.failed == 0, "a 4-run campaign completes, every run ok");
	check(exists("embed_mc", "runs.csv") && exists("embed_mc", "summary.json"),
	      "the campaign folder has runs.csv and summary.json");
	ssDiag_Print(diag, stderr);

	ssScenario_Destroy(s);
	ssDiag_Delete(diag);
	ssRegistry_Destroy(reg);
	if (!failures && system("rm -rf embed_run embed_mc") != 0) printf("note: could not remove the result folders\n");
	return failures ? 1 : 0;
}
