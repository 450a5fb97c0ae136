/*
 * stagesep as a library: load a scenario, run it into a result folder, run a Monte Carlo
 * campaign. This is all a program embedding stagesep (and the project's benchmarks and
 * most of its tests) needs; the types are opaque, so the core's own headers (core/src) stay
 * private and may change without breaking such a program. Plugins need only plugin.h.
 *
 * Every function that can fail takes an ssDiag: a list of problems, each with the file,
 * line, column and key path it is about. Nothing here prints unless asked to (ssDiag_Print)
 * and nothing aborts the process.
 */
#ifndef STAGESEP_STAGESEP_H
#define STAGESEP_STAGESEP_H

#include <stdint.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Bumped when a declaration below changes meaning. The core is installed as a static
 *  library (docs/embedding.md), so a program always builds with the header and library of one
 *  version: the caller-allocated structs below may grow at their end between versions
 *  (2: ssRunSummary's clearance fields; ssRunCampaign's scenario is const). */
#define STAGESEP_API_VERSION 2

typedef struct ssRegistry ssRegistry; /**< the plugins a scenario may name, by search path */
typedef struct ssScenario ssScenario; /**< a parsed scenario (SI units), read-only to a run */
typedef struct ssDiag ssDiag;         /**< problems found, in file order */

/* ---- diagnostics ----------------------------------------------------------------------- */

/** A new, empty list (NULL when out of memory). */
ssDiag *ssDiag_New(void);
void ssDiag_Delete(ssDiag *d);
/** 1 when the list holds an error (warnings alone do not count). */
int ssDiag_HasErrors(const ssDiag *d);
/** Prints "file:line:column: error: path: message" lines to out. */
void ssDiag_Print(const ssDiag *d, FILE *out);
/** The number of problems, and the text of problem i (0-based; NULL outside the list). */
int ssDiag_Count(const ssDiag *d);
const char *ssDiag_Message(const ssDiag *d, int i);

/* ---- plugins --------------------------------------------------------------------------- */

/** A registry; searchDefault 1: the installed plugins and STAGESEP_PLUGIN_PATH are searched,
 *  0: only folders added with ssRegistry_AddFolder. Plugins are opened when a scenario names
 *  them, and stay loaded until the process ends. Reference counted: the caller holds one,
 *  every scenario loaded with it holds one; ssRegistry_Destroy gives the caller's back and
 *  the last one frees it, so scenarios and the registry may be destroyed in either order. */
ssRegistry *ssCreateRegistry(int searchDefault);
/** Adds a folder of plugins to search first; 0, or -1 when out of memory. */
int ssRegistry_AddFolder(ssRegistry *reg, const char *folder);
void ssRegistry_Destroy(ssRegistry *reg);

/* ---- scenarios ------------------------------------------------------------------------- */

/** Parses a scenario file (YAML or JSON, docs/scenario.md). NULL when it has errors (diag
 *  says which; warnings are there too on success). The scenario keeps a reference to the
 *  registry until ssScenario_Destroy. */
ssScenario *ssLoadScenario(const char *path, ssRegistry *reg, ssDiag *diag);
void ssScenario_Destroy(ssScenario *s);

/* ---- one run --------------------------------------------------------------------------- */

typedef struct ssRunSummary {
	int completed;        /**< 1: the run reached its end time; 0: it failed (message says why) */
	int requirementsMet;  /**< 1: every requirement of the scenario held */
	double tFinal;        /**< s, simulated time reached */
	char message[512];    /**< why the run failed, "" otherwise */
	/* added in API 2: the answer most embedders want without reading summary.json */
	int hasGeometry;      /**< 1: the scenario gives the stages geometry, so the two below hold */
	double minClearance;  /**< m, least signed clearance between the parts over the run (< 0:
	                       *   overlap depth); NaN without geometry. summary.json's clearance.min */
	double tMinClearance; /**< s, when it was least; NaN without geometry */
} ssRunSummary;

/** Runs the scenario's nominal case and writes DIR/history.csv and DIR/summary.json
 *  (docs/results.md). Returns 0 when the folder was written (summary says how the run ended),
 *  -1 on a setup error or when the folder could not be written (diag). */
int ssRunToFolder(const ssScenario *s, const char *dir, ssRunSummary *summary, ssDiag *diag);

/* ---- Monte Carlo ----------------------------------------------------------------------- */

typedef struct ssCampaignSettings {
	long runs;          /**< N (> 0); 0: the scenario's monte_carlo.runs */
	uint64_t seed;      /**< 0: the scenario's monte_carlo.seed */
	int jobs;           /**< worker processes; <= 0: one per online core */
	const char *outDir; /**< runs.csv, envelope.csv, summary.json go here (docs/montecarlo.md) */
	int overwrite;      /**< replace a campaign already in outDir */
} ssCampaignSettings;

typedef struct ssCampaignSummary {
	long runs, ok, failed;
	int requirementsMet; /**< 1 when every requirement held in every run */
	double seconds;      /**< wall time */
} ssCampaignSummary;

/** Runs a campaign over the scenario's dispersions into settings->outDir. The scenario is
 *  not changed: each run gets its drawn values on the side. Workers are forked processes
 *  (docs/embedding.md: call it from a single-threaded program or before starting threads).
 *  Returns 0 when it completed, 2 when it was interrupted (SIGINT/SIGTERM), -1 on bad input
 *  or I/O failure. */
int ssRunCampaign(const ssScenario *s, const ssCampaignSettings *settings, ssCampaignSummary *summary,
                  ssDiag *diag);

#ifdef __cplusplus
}
#endif

#endif
