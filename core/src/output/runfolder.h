/*
 * A single run's result folder: history.csv (streamed to a temporary name, renamed when
 * complete) and summary.json. Used by `stagesep run`, and by `compare` for each scenario.
 */
#ifndef SS_RUNFOLDER_H
#define SS_RUNFOLDER_H

#include "sim/sim.h"
#include "util/json.h"

/** ssWriteRunFolder's return when the folder could not be written (cannot create, full,
 *  unwritable): an output problem, told apart from a setup error (-1). */
#define SS_RUNFOLDER_IO_ERROR (-2)

/** Runs the scenario and writes DIR/history.csv and DIR/summary.json. Returns 0 when the
 *  folder was written (out->status tells whether the run succeeded), -1 on a setup error,
 *  SS_RUNFOLDER_IO_ERROR when writing failed (both in diag). sampleIndex/seed are recorded
 *  in summary.json when sampleIndex >= 0. */
int ssWriteRunFolder(const ssScenario *s, const char *dir, const ssRunOptions *opt, long sampleIndex,
                     uint64_t seed, ssRunOutcome *out, ssDiag *diag);

/** The simulation step of a run folder: runs the scenario with the recorder, fills *out.
 *  Returns 0 when a run happened (out->status tells how it ended), -1 on setup errors. */
typedef int (*ssRunFn)(void *context, const ssRecorder *rec, ssRunOutcome *out, ssDiag *diag);

/** Like ssWriteRunFolder, with the run done by fn (Monte Carlo replay uses the campaign's
 *  own per-run function, so the replay is the campaign's run bit for bit). */
int ssWriteRunFolderWith(const ssScenario *s, const char *dir, ssRunFn fn, void *context, long sampleIndex,
                         uint64_t seed, ssRunOutcome *out, ssDiag *diag);

/** Takes the result folder's writer lock: an flock on DIR/.stagesep.lock, held until fd is
 *  closed (and by forked children that keep it), which records the holder's pid. A second
 *  writer (run or mc) on the same folder is refused with that pid. DIR must exist. Returns
 *  the lock's fd, or -1 with the reason in diag. */
int ssLockResultFolder(const char *dir, ssDiag *diag);

/** DIR/summary.json of a run whose process died (crash, abort, exit(), time limit): status
 *  "failed", the message and t_final = the simulated time reached (s), no outcome. */
int ssWriteFailedSummary(const ssScenario *s, const char *dir, const char *message, double tReached, ssDiag *diag);

/** Adds the outcome's members ("status", "final", "extremes", "relative", "clearance",
 *  "contact", "requirements", "integrator") to the JSON object obj. */
void ssOutcomeToJson(ssJson *j, ssJsonNode *obj, const ssScenario *s, const ssRunOutcome *out);

/** The versions block: stagesep and each plugin the scenario uses (name, version, file). */
ssJsonNode *ssPluginsToJson(ssJson *j, const ssScenario *s);

/** A CSV recorder writing to fp with %.*g at `digits` significant digits (history.csv). Its
 *  clearance column is certified: at every sample at most SS_SAMPLE_CLEARANCE_TOLERANCE above
 *  the exact clearance and never below it (ssRecorder.clearanceTolerance). */
typedef struct ssCsvRecorder {
	FILE *fp;
	int digits;
	int columns;
	int failed;
} ssCsvRecorder;
ssRecorder ssCsvRecorder_Make(ssCsvRecorder *r, FILE *fp, int digits);

#endif
