/*
 * Monte Carlo campaigns (issue 5): random streams, sampling of the scenario's dispersions,
 * the runs.csv row of one run, campaign statistics and the campaign driver.
 *
 * Streams: every sampled number of run i is an exact function of
 *     Philox4x64-10(key = {seed, parameter identity}, counter = {i, copy, purpose, 0}),
 * so run i can be replayed alone, the result does not depend on how a campaign is split
 * over workers, and adding a parameter leaves the other parameters' draws unchanged.
 * See docs/montecarlo.md for the whole design.
 */
#ifndef SS_MC_H
#define SS_MC_H

#include <stdint.h>
#include <stdio.h>

#include "scenario/scenario.h"
#include "sim/sim.h"
#include "util/diag.h"
#include "util/message.h"

/* ------------------------------------------------------------------------------------ */
/* Random streams and distributions (mc/random.c)                                       */
/* ------------------------------------------------------------------------------------ */

/** Stream purposes (third counter word), so that different uses never share a number. */
enum {
	SS_MC_PURPOSE_OWN = 0,       /**< the parameter's own draw */
	SS_MC_PURPOSE_GROUP = 1,     /**< a correlation group's common factor */
	SS_MC_PURPOSE_LHS_PERM = 2,  /**< rounds of the Latin-hypercube stratum permutation */
};

/** The four 64-bit words of Philox4x64-10 for key {seed, id} and counter {a, b, c, d}. */
void ssMc_Philox(uint64_t seed, uint64_t id, uint64_t a, uint64_t b, uint64_t c, uint64_t d,
                 uint64_t out[4]);
/** A uniform number in the open interval (0, 1) from the top 52 bits of a word. */
double ssMc_U01(uint64_t word);
/** 64-bit FNV-1a hash of a string (parameter and group identities). */
uint64_t ssMc_Hash(const char *text);
/** Inverse of the standard normal CDF (Wichura 1988, AS241 PPND16, relative error ~1e-16).
 *  p in (0, 1); returns -inf / +inf at 0 / 1 and NaN outside. */
double ssMc_NormalQuantile(double p);
/** Standard normal CDF. */
double ssMc_NormalCdf(double z);
/** The standard-normal quantile of the truncated normal on [a, b] (standardized) at u. */
double ssMc_TruncNormalQuantile(double a, double b, double u);
/** Element i of a pseudo-random permutation of {0 .. n-1} (an 8-round Feistel network on
 *  Philox with cycle walking): a bijection computed for one index in O(1). */
uint64_t ssMc_Permute(uint64_t seed, uint64_t id, uint64_t copy, uint64_t i, uint64_t n);

/* ------------------------------------------------------------------------------------ */
/* Sampling the scenario (mc/sample.c)                                                  */
/* ------------------------------------------------------------------------------------ */

/**
 * The sampled values of run `index` of a campaign of `runs` runs (runs matters for Latin
 * hypercube only): values[k] for dispersion k of s, in SI. Does not change s.
 * Returns 0, or -1 with a message in diag (bad input, e.g. index outside [0, runs)).
 */
int ssMc_Draw(const ssScenario *s, uint64_t seed, long index, long runs, ssSampling sampling,
              double *values, ssDiag *diag);

/**
 * The values of run `index` (values[k] for dispersion k, SI; FIXED ones their nominal), as
 * ssMc_Draw, checked against each parameter's own bounds. Returns 0; 1 when a drawn value
 * lies outside them (values still filled; the run counts as failed; diag has the reason as
 * an error); -1 on bad input (diag). Without dispersions: 0, nothing drawn.
 */
int ssMc_DrawSample(const ssScenario *s, uint64_t seed, long index, long runs, ssSampling sampling,
                    double *values, ssDiag *diag);

/** 0, or 1 with an error in diag for each of values (one per dispersion) outside its
 *  parameter's own bounds; index >= 0 names the run that drew it, < 0: given values. */
int ssMc_CheckBounds(const ssScenario *s, const double *values, long index, ssDiag *diag);

/* ------------------------------------------------------------------------------------ */
/* The runs.csv row (mc/row.c)                                                          */
/* ------------------------------------------------------------------------------------ */

/** Verdicts of the scenario's requirements for one run (as the simulation judged them,
 *  out->requirementPass): 1 pass, 0 fail, 2 not applicable (runs.csv "n/a": a coning limit
 *  on bodies that never spun; it holds), -1 no verdict (out NULL or the run failed). */
void ssMc_EvaluateRequirements(const ssScenario *s, const ssRunOutcome *out, int *verdicts);

/** Outcome columns per body: x y z phi theta psi u v w p q r (final, SI), max_tipoff,
 *  t_max_tipoff, max_coning, t_max_coning, phi_unwrapped, psi_unwrapped. Then t_final, rel.final_distance,
 *  rel.final_speed, rel.final_axial_velocity, separation_time, rel.min_gap, rel.t_min_gap,
 *  rel.final_gap, rel.max_axis_angle, rel.t_max_axis_angle, and with geometry on two bodies:
 *  min_clearance, t_min_clearance, contact, t_contact. */
#define SS_MC_BODY_COLUMNS 22
enum { SS_MC_COL_PHI_UNWRAPPED = 16, SS_MC_COL_PSI_UNWRAPPED = 17 };

/** What a run reports beyond ssRunOutcome: the final roll and yaw angles followed through
 *  the output samples without the +-pi wrap (rad). */
typedef struct ssMcExtras {
	int valid;
	double phiUnwrapped[SS_MAX_BODIES];
	double psiUnwrapped[SS_MAX_BODIES];
} ssMcExtras;

/** SI unit of a requirement's value and margin ("m", "rad/s", "rad"). */
const char *ssMc_RequirementSiUnit(const ssRequirement *q);
/** The value runs.csv records for requirement r of a run (SI, column value.<name>): the
 *  measured quantity, for no_contact the minimum clearance; NaN when not applicable. Its
 *  margin is ssRequirement_Margin(q, value). */
double ssMc_RequirementValue(const ssRequirement *q, const ssRunOutcome *out, int r);

/** Number of outcome columns of runs.csv for s (the layout depends on the scenario only). */
int ssMc_OutcomeCount(const ssScenario *s);
/** Name "quantity[unit]" of outcome column k (static storage until the next call). */
const char *ssMc_OutcomeName(const ssScenario *s, int k, char *buf, size_t bufSize);
/** Outcome values of one run in column order (NaN where a value is not defined); extras
 *  NULL: the unwrapped angles repeat the wrapped ones. */
void ssMc_Outcomes(const ssScenario *s, const ssRunOutcome *out, const ssMcExtras *extras,
                   double *values);

/** The header line of runs.csv (ends with '\n'; caller frees); NULL when out of memory. */
char *ssMc_RunsHeader(const ssScenario *s);

/**
 * Formats the runs.csv row of one run (ends with '\n'; caller frees): index, status, the
 * sampled values (`sampled`, dispersionCount of them, or NULL: the nominals), the
 * outcome values (extras: see ssMc_Outcomes; ssMc_RunOne fills them, which is why a replay
 * should go through ssMc_RunOne), the requirement verdicts and the message. out == NULL or
 * out->status != SS_RUN_OK gives a failed row with `message` (or out->message). All numbers
 * %.17g, so the text identifies the doubles bit for bit. NULL when out of memory.
 */
char *ssMc_FormatRow(const ssScenario *s, long index, const double *sampled,
                     const ssRunOutcome *out, const ssMcExtras *extras, const char *message);

/**
 * One Monte Carlo run as the campaign does it: draws sample `index`, simulates with
 * ssDefaultRunOptions() and the drawn values (ssRunOptions.values) (rec may be NULL or record the history), and returns its runs.csv
 * row (caller frees) in *row. `run --sample I --seed S` can call this, so its row equals
 * the campaign's bit for bit. A draw outside a parameter's bounds, a setup refusal of the
 * run's values and a non-finite outcome all make a failed run (out->status, out->message).
 * Returns 0 when a row was produced, -1 on bad input (index outside [0, runs)) or when
 * memory ran out for the row (diag says which; *row is NULL then).
 */
int ssMc_RunOne(const ssScenario *s, uint64_t seed, long index, long runs, ssSampling sampling,
                const ssRecorder *rec, ssRunOutcome *out, char **row, ssDiag *diag);
/** ssMc_RunOne with rec's rows every sampleStep seconds instead of the output step
 *  (sampleStep <= 0: the output step). The row does not depend on sampleStep: the outcome is
 *  tracked on the integrator's steps (a campaign worker samples its envelope grid). */
int ssMc_RunOneSampled(const ssScenario *s, uint64_t seed, long index, long runs, ssSampling sampling,
                       const ssRecorder *rec, double sampleStep, ssRunOutcome *out, char **row,
                       ssDiag *diag);

/**
 * One run at given values (values[k] for dispersion k, SI) instead of drawn ones, through
 * the same simulation and outcome checks as ssMc_RunOne (bounds, setup refusal, non-finite
 * outcomes fail the run). Fills outcomes[ssMc_OutcomeCount(s)] in runs.csv column order
 * (all NaN for a failed run); s is not written (the values go to the run through
 * ssRunOptions.values). Returns 0 for a run that
 * succeeded, 1 for a failed one (out->status, out->message).
 */
int ssMc_RunAtValues(const ssScenario *s, const double *values, ssRunOutcome *out, double *outcomes);
/** ssMc_RunAtValues with rec recording the history (may be NULL) and, when row is not NULL,
 *  the run's runs.csv row (index 0; caller frees; NULL when out of memory): `run --case
 *  FILE` replays an analysis point (worstcase) through this, bit for bit. */
int ssMc_RunAtValuesWith(const ssScenario *s, const double *values, const ssRecorder *rec,
                         ssRunOutcome *out, double *outcomes, char **row);

/* ------------------------------------------------------------------------------------ */
/* Statistics (mc/stats.c)                                                              */
/* ------------------------------------------------------------------------------------ */

/** Running moments of one quantity (Welford), mergeable (Chan et al.). */
typedef struct ssMoments {
	long n;
	double mean;
	double m2;        /**< sum of squared deviations from the mean */
	double min, max;
	long minIndex, maxIndex; /**< run index of the first run that reached min / max */
} ssMoments;

void ssMoments_Init(ssMoments *m);
/** Adds value x of run `index` (NaN values are ignored). */
void ssMoments_Add(ssMoments *m, double x, long index);
/** a = a merged with b, b's runs all coming after a's (Chan's parallel formula). */
void ssMoments_Merge(ssMoments *a, const ssMoments *b);
/** Sample standard deviation (n - 1 in the denominator); 0 for n < 2. */
double ssMoments_Sd(const ssMoments *m);

/** Run indices per reduction chunk: statistics are combined in these fixed chunks, in
 *  chunk order, so they never depend on the workers. */
#define SS_MC_CHUNK 64

/** Regularized incomplete beta function I_x(a, b) (continued fraction, Lentz). */
double ssMc_BetaInc(double a, double b, double x);
/** x with I_x(a, b) = p (bisection to full double precision). */
double ssMc_BetaIncInv(double a, double b, double p);
/** Two-sided Clopper-Pearson interval for k failures in n trials at confidence conf
 *  (0.95): lower = B^-1(alpha/2; k, n-k+1) (0 if k = 0), upper = B^-1(1-alpha/2; k+1, n-k)
 *  (1 if k = n). */
void ssMc_ClopperPearson(long k, long n, double conf, double *lower, double *upper);
/** One-sided upper bound at confidence conf for zero failures in n: 1 - (1-conf)^(1/n). */
double ssMc_ZeroFailureBound(long n, double conf);

/** Percentile levels (percent) reported in summary.json. */
#define SS_MC_PERCENTILE_COUNT 13
extern const double ssMcPercentiles[SS_MC_PERCENTILE_COUNT];

/**
 * Exact percentiles (linear interpolation between order statistics, "type 7":
 * h = (n-1) p/100) of `quantities` columns stored as records of `stride` doubles in a
 * binary file (NaN = missing), by radix selection on the bit patterns: 8 passes over the
 * file, memory independent of the number of records. out[q * levels + l].
 * counts[q] = number of non-NaN values of column q. Returns 0 or -1 (I/O).
 */
int ssMc_FilePercentiles(const char *path, int stride, int quantities, const long *counts,
                         const double *levels, int levelCount, double *out);
/**
 * The same percentiles, bit for bit, of `rows` records of `stride` doubles held in memory
 * (NaN = missing): each column's values sorted once (radix sort on the same bit-pattern
 * order), far cheaper than 8 passes over a file when the values fit in memory. Memory:
 * 16 bytes per row besides the records. out[q * levels + l]. Returns 0 or -1 (memory).
 */
int ssMc_ArrayPercentiles(const double *records, long rows, int stride, int quantities, const double *levels,
                          int levelCount, double *out);

/* ------------------------------------------------------------------------------------ */
/* The campaign (mc/campaign.c)                                                         */
/* ------------------------------------------------------------------------------------ */

typedef struct ssMcOptions {
	long runs;            /**< N (> 0) */
	uint64_t seed;
	ssSampling sampling;
	int jobs;             /**< worker processes; <= 0: one per online core */
	double runTimeout;    /**< s of wall time per run; <= 0: none */
	const char *outDir;
	int resume;           /**< continue the campaign in outDir */
	int overwrite;        /**< replace an existing campaign in outDir */
	int progress;         /**< 1 always, 0 never, -1 when stderr is a terminal: whether the
	                           progress line is sent to log */
	ssMessageLog log;     /**< the campaign's warnings, notes and progress line (the library
	                           prints nothing); ssMc_DefaultOptions: ssMessage_DefaultLog() */
	FILE *report;         /**< where the Table 3 and requirement summary go (NULL: none) */
	long stopAfter;       /**< testing: stop (as if killed) after this many rows; 0: never */
	/** Called once, as soon as the driver sees SIGINT/SIGTERM and before it stops its
	 *  workers and writes the checkpoint, with the rows in runs.csv and the signal: where the
	 *  tool prints how to resume. Under mpirun the job may be torn down moments later (the
	 *  serving ranks got the signal too), so what is said here is what reaches the user. */
	void (*interrupted)(void *context, long runs, int signal);
	void *interruptedContext;
	int retryFailed;      /**< with resume: rerun from the first failed row on (crashed, timed
	                           out, failed runs), so the campaign heals to what it would have
	                           been had they succeeded */
	int rootJobs;         /**< under mpirun with other ranks: rank 0's own worker processes;
	                           0: as jobs, < 0: none (rank 0 only hands out and writes) */
} ssMcOptions;

void ssMc_DefaultOptions(ssMcOptions *opt, const ssScenario *s);

/** Time step of envelope.csv (s): monte_carlo.envelope_step, else the larger of the output
 *  step and time.end / 100. The workers sample their runs on this grid only. */
double ssMc_EnvelopeStep(const ssScenario *s);

typedef struct ssMcResult {
	long runs;
	long ok;
	long failed;
	int requirementsMet;  /**< 1 when every requirement held in every run */
	double seconds;       /**< wall time of this invocation */
	int interruptSignal;  /**< SIGINT or SIGTERM when the campaign was interrupted, else 0 */
} ssMcResult;

/**
 * Runs (or resumes) a campaign: parallel worker processes (kept for many runs) and, under
 * mpirun, the other ranks' worker processes (see "Distribution" below); runs.csv,
 * envelope.csv, summary.json in opt->outDir. Returns 0 when the campaign completed (runs
 * may have failed: res), 1 when it stopped after opt->stopAfter rows (testing), 2 when
 * SIGINT or SIGTERM interrupted it (res->runs rows are in runs.csv and checkpointed:
 * opt->resume continues it; once a campaign of the process was interrupted, later calls
 * return 2 at once without touching anything, so `compare` stops too), -1 on bad input or
 * I/O failure (diag).
 */
int ssMc_RunCampaign(const ssScenario *s, const ssMcOptions *opt, ssMcResult *res, ssDiag *diag);

/**
 * The interruption every campaign and analysis of the process shares: ssMc_OnInterrupt is
 * the SIGINT/SIGTERM handler they install (async-signal-safe: it only notes the signal);
 * ssMc_InterruptSignal says which signal came (0: none). It is never reset: once a Ctrl-C
 * came, later campaigns and analyses of the process stop at once (a command that runs
 * several stops as a whole), and under mpirun the exchange with the serving ranks (which
 * got the signal too) is skipped.
 */
void ssMc_OnInterrupt(int sig);
int ssMc_InterruptSignal(void);

/**
 * Computes summary.json from a complete runs.csv (the summary depends on runs.csv and the
 * scenario only, which is why a resumed campaign ends with the same file). Also prints the
 * Table 3 report to `report` when not NULL. Returns 0 or -1 (diag).
 */
int ssMc_WriteSummary(const ssScenario *s, const ssMcOptions *opt, const char *runsPath,
                      const char *summaryPath, ssMcResult *res, ssDiag *diag);

/* ------------------------------------------------------------------------------------ */
/* Distribution: worker processes and MPI ranks (mc/campaign_points.c, campaign_ranks.c)   */
/* ------------------------------------------------------------------------------------ */

/*
 * Every campaign of the tool runs its runs over the same workers: forked worker processes
 * of this process (jobs of them, each kept for many runs; one that crashes or times out
 * costs its run only) and, when the tool was started by mpirun/srun on R ranks, the worker
 * processes of ranks 1..R-1 too. Rank 0 runs the command, hands the runs out one at a time
 * to whichever worker or rank has room, and is the only process that writes files or
 * prints; ranks 1..R-1 only compute (ssMc_DistributedServe). A run's result is a function
 * of the scenario file and the run's inputs alone, so results never depend on jobs or R.
 * The serving ranks load the scenario from its file (s->path, made absolute) and check its
 * SHA-256 against rank 0's: every rank must see the same files (a shared file system), and
 * a scenario changed in memory after loading is not what they run.
 *
 * Monte Carlo campaigns: ssMc_RunCampaign. Analysis campaigns (sensitivity, worst case,
 * sweeps, Sobol' designs, rare-event levels): ssMc_RunPoints with their points.
 */

typedef struct ssMcPointsOptions {
	int jobs;          /**< worker processes (per rank under MPI); <= 0: one per online core */
	double runTimeout; /**< s of wall time per run before its worker is killed; <= 0: none */
	int rootJobs;      /**< under mpirun: rank 0's own workers; 0: as jobs, < 0: none */
} ssMcPointsOptions;

/** All 0: one worker per core, no timeout. */
void ssMc_DefaultPointsOptions(ssMcPointsOptions *opt);

/**
 * Runs the scenario at `count` points over the available workers and ranks: point i has
 * values[i * s->dispersionCount + k] for dispersion k (SI), as ssMc_RunAtValues takes them.
 * Fills outcomes[i * ssMc_OutcomeCount(s) + j] (runs.csv column order; all NaN for a failed
 * run) and, when runs is not NULL, runs[i] (status, message, requirement values: what
 * ssMc_RequirementValue reads). Each point's results are those of ssMc_RunAtValues in this
 * process, bit for bit, whatever the jobs and ranks. A run whose worker crashes or exceeds
 * opt->runTimeout fails alone (status SS_RUN_FAILED, the message says why). opt NULL: the
 * defaults. Returns the number of failed runs (>= 0), or -1 when the workers could not run
 * (diag: out of memory, no process could be started, a rank could not load the scenario).
 * Under mpirun, every call is answered by the serving ranks; call it from rank 0 only (the
 * command), as every ssMc_ function.
 */
long ssMc_RunPoints(const ssScenario *s, const double *values, long count, const ssMcPointsOptions *opt,
                    ssRunOutcome *runs, double *outcomes, ssDiag *diag);

/** What became of one scenario text of ssMc_RunTexts. */
typedef struct ssMcTextOutcome {
	int state;          /**< 0 the run succeeded; 1 the run failed; 2 the text did not load;
	                         3 it changes the outcome columns (bodies, geometry, requirements) */
	char message[600];  /**< why, when state != 0 */
} ssMcTextOutcome;

/** Makes text i of ssMc_RunTexts (malloc'd; ssMc_RunTexts frees it); NULL: out of memory. */
typedef char *(*ssMcTextMaker)(void *context, long i, size_t *len);

/**
 * Runs `count` variants of the scenario file base->path (a parameter sweep: the file's text
 * with a value replaced), each at its nominal values, over the same workers and ranks as
 * ssMc_RunPoints. Text i (made by text(context, i, ...)) is loaded with lopt as if it were
 * base->path (relative files next to it) by whichever process runs it, with reg's plugins
 * (the serving ranks: their own registry; they check base->path's SHA-256 against base's,
 * so the texts must be variants of the file every rank reads). Fills results[i],
 * outcomes[i * outcomeCount + j] (runs.csv order, NaN unless state 0 or 1) and, when not
 * NULL, reqValues[i * requirementCount + r] (ssMc_RequirementValue; NaN unless state 0).
 * outcomeCount and requirementCount are those of the base (a text with others: state 3).
 * Each text's results are those of ssMc_RunText in this process, bit for bit. Returns the
 * number of texts with state != 0, or -1 when the workers could not run (diag).
 */
long ssMc_RunTexts(const ssScenario *base, const ssLoadOptions *lopt, ssRegistry *reg, long count,
                   ssMcTextMaker text, void *context, int outcomeCount, int requirementCount,
                   const ssMcPointsOptions *opt, ssMcTextOutcome *results, double *outcomes,
                   double *reqValues, ssDiag *diag);
/** One text of ssMc_RunTexts in this process (what a worker computes). */
void ssMc_RunText(ssRegistry *reg, const char *path, const ssLoadOptions *lopt, const char *text, size_t len,
                  int outcomeCount, int requirementCount, ssMcTextOutcome *result, double *outcomes,
                  double *reqValues);

/**
 * Call first in main(): when started by mpirun/srun (and built with MPI: STAGESEP_MPI),
 * initialises MPI and returns this process's rank; otherwise (or single-process) returns 0
 * without touching MPI. -1: MPI_Init failed.
 */
int ssMc_DistributedInit(int *argc, char ***argv);
/** Ranks 1..R-1: serve rank 0's campaigns until it finishes, then finalise MPI. Returns the
 *  exit status (0, or 3 when this rank could not serve). */
int ssMc_DistributedServe(void);
/** Rank 0, at the end of the command: releases the serving ranks and finalises MPI (after an
 *  interrupted campaign: MPI_Abort, the ranks may be gone). No-op without MPI. */
void ssMc_DistributedFinish(int exitStatus);
/** R (1 without MPI or when not started by mpirun) and this process's rank. */
int ssMc_DistributedRanks(void);
int ssMc_DistributedRank(void);
/** Rank 0: what it exchanged with the serving ranks since the process started (point to
 *  point messages and their payload bytes; MPI's own headers not counted). */
typedef struct ssMcTraffic {
	double bytesSent, bytesReceived;
	long messagesSent, messagesReceived;
	long tasks; /**< runs or points handed to serving ranks */
} ssMcTraffic;
void ssMc_DistributedTraffic(ssMcTraffic *t);
/** 1 when the tool was built with MPI support. */
int ssMc_DistributedBuilt(void);

#endif
