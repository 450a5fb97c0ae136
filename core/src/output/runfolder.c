#include "output/runfolder.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <unistd.h>

#include "util/fsutil.h"

static int csvHeader(void *context, int n, const char *const *cols)
{
	ssCsvRecorder *r = context;
	r->columns = n;
	for (int i = 0; i < n; ++i) fprintf(r->fp, "%s%s", i ? "," : "", cols[i]);
	fputc('\n', r->fp);
	return 0;
}

static int csvRow(void *context, const double *v)
{
	ssCsvRecorder *r = context;
	/* NaN (a value not defined at that time, e.g. the coning of a body that does not spin)
	 * is an empty field, as in runs.csv */
	for (int i = 0; i < r->columns; ++i) {
		if (i) fputc(',', r->fp);
		if (!isnan(v[i])) fprintf(r->fp, "%.*g", r->digits, v[i] == 0 ? 0.0 : v[i]);
	}
	if (fputc('\n', r->fp) == EOF) r->failed = 1;
	return 0;
}

ssRecorder ssCsvRecorder_Make(ssCsvRecorder *r, FILE *fp, int digits)
{
	memset(r, 0, sizeof *r);
	r->fp = fp;
	r->digits = digits;
	/* history.csv's clearance column: a query certified to SS_SAMPLE_CLEARANCE_TOLERANCE at
	 * every sample, as the envelope's (the quadratic through a step's values was off by up to
	 * 3.3e-4 m on paper_cold, where the nearest feature changes inside a step; docs/results.md,
	 * results_history_clearance) */
	ssRecorder rec = {.context = r, .header = csvHeader, .row = csvRow, .clearanceTolerance = SS_SAMPLE_CLEARANCE_TOLERANCE};
	return rec;
}

static ssJsonNode *vec3(ssJson *j, const double v[3])
{
	ssJsonNode *a = ssJson_Array(j);
	for (int k = 0; k < 3; ++k) ssJson_PushNumber(j, a, v[k]);
	return a;
}

static const char *reqKindName(ssReqKind k)
{
	switch (k) {
	case SS_REQ_MIN_CLEARANCE: return "min_clearance";
	case SS_REQ_MAX_TIPOFF: return "max_tipoff_rate";
	case SS_REQ_MAX_CONING: return "max_coning";
	case SS_REQ_MIN_DISTANCE: return "min_distance";
	case SS_REQ_NO_CONTACT: return "no_contact";
	}
	return "?";
}

/* summary.json's first keys, a run's and a failed run's: the version and the scenario. */
static ssJsonNode *summaryHead(ssJson *j, const ssScenario *s)
{
	ssJsonNode *root = ssJson_Object(j);
	ssJson_SetString(j, root, "stagesep_version", SS_VERSION);
	ssJsonNode *sc = ssJson_Object(j);
	ssJson_SetString(j, sc, "path", s->path);
	ssJson_SetString(j, sc, "name", s->name);
	ssJson_SetString(j, sc, "hash", s->hash);
	ssJson_Set(j, root, "scenario", sc);
	return root;
}

ssJsonNode *ssPluginsToJson(ssJson *j, const ssScenario *s)
{
	ssJsonNode *arr = ssJson_Array(j);
	for (int i = -1; i < s->modelCount; ++i) {
		const ssPluginUse *u = i < 0 ? &s->integrator : &s->models[i];
		if (!u->plugin) continue;
		ssJsonNode *o = ssJson_Object(j);
		ssJson_SetString(j, o, "instance", u->name);
		ssJson_SetString(j, o, "plugin", u->plugin->desc->name);
		ssJson_SetString(j, o, "version", u->plugin->desc->version);
		ssJson_SetString(j, o, "file", u->plugin->file);
		ssJson_Push(j, arr, o);
	}
	return arr;
}

/* One relative pair's outcome as summary.json has it: the first pair in "relative", each
 * further one in "relative_pairs". The first pair's keys keep the order they had before there
 * were further pairs (separation_time, then the gap minimum before the final gap), so a
 * summary.json stays byte-identical; its least CG distance is written only when there are
 * two bodies. */
typedef struct PairOutcome {
	const char *bodyA, *bodyB;
	int first, hasMinDistance;
	double finalDistance, finalSpeed, finalAxialVelocity, separationTime, finalGap, minGap, tMinGap, maxAxisAngle,
	    tMaxAxisAngle, minDistance, tMinDistance;
} PairOutcome;

static ssJsonNode *pairToJson(ssJson *j, const PairOutcome *q)
{
	ssJsonNode *o = ssJson_Object(j);
	ssJson_SetString(j, o, "body_a", q->bodyA);
	ssJson_SetString(j, o, "body_b", q->bodyB);
	ssJson_SetNumber(j, o, "final_distance", q->finalDistance);
	ssJson_SetNumber(j, o, "final_speed", q->finalSpeed);
	ssJson_SetNumber(j, o, "final_axial_velocity", q->finalAxialVelocity);
	if (q->first) ssJson_SetNumber(j, o, "separation_time", q->separationTime);
	else ssJson_SetNumber(j, o, "final_gap", q->finalGap);
	ssJson_SetNumber(j, o, "min_gap", q->minGap);
	ssJson_SetNumber(j, o, "t_min_gap", q->tMinGap);
	if (q->first) ssJson_SetNumber(j, o, "final_gap", q->finalGap);
	ssJson_SetNumber(j, o, "max_axis_angle", q->maxAxisAngle);
	ssJson_SetNumber(j, o, "t_max_axis_angle", q->tMaxAxisAngle);
	if (q->hasMinDistance) {
		ssJson_SetNumber(j, o, "min_distance", q->minDistance);
		ssJson_SetNumber(j, o, "t_min_distance", q->tMinDistance);
	}
	return o;
}

void ssOutcomeToJson(ssJson *j, ssJsonNode *root, const ssScenario *s, const ssRunOutcome *out)
{
	ssJson_SetString(j, root, "status", out->status == SS_RUN_OK ? "ok" : "failed");
	ssJson_SetString(j, root, "message", out->message);
	ssJson_SetNumber(j, root, "t_final", out->tFinal);
	ssJsonNode *fin = ssJson_Object(j), *ext = ssJson_Object(j);
	static const char *names[12] = {"x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"};
	for (int b = 0; b < out->bodyCount; ++b) {
		const ssBodyFinal *f = &out->final[b];
		const double *vals[4] = {f->position, f->euler, f->velocity, f->rate};
		ssJsonNode *o = ssJson_Object(j);
		for (int k = 0; k < 12; ++k) ssJson_SetNumber(j, o, names[k], vals[k / 3][k % 3]);
		ssJson_SetNumber(j, o, "phi_unwrapped", out->phiUnwrapped[b]);
		ssJson_SetNumber(j, o, "psi_unwrapped", out->psiUnwrapped[b]);
		ssJson_Set(j, fin, s->bodies[b].name, o);
		ssJsonNode *e = ssJson_Object(j);
		ssJson_SetNumber(j, e, "max_tipoff", out->maxTipoff[b]);
		ssJson_SetNumber(j, e, "t_max_tipoff", out->tMaxTipoff[b]);
		ssJson_SetNumber(j, e, "max_coning", out->maxConing[b]);
		ssJson_SetNumber(j, e, "t_max_coning", out->tMaxConing[b]);
		ssJson_SetNumber(j, e, "max_lateral_acceleration", out->maxLateralAcc[b]);
		ssJson_SetNumber(j, e, "t_max_lateral_acceleration", out->tMaxLateralAcc[b]);
		ssJson_SetNumber(j, e, "max_angular_acceleration", out->maxAngularAcc[b]);
		ssJson_SetNumber(j, e, "t_max_angular_acceleration", out->tMaxAngularAcc[b]);
		ssJson_SetBool(j, e, "coning_applicable", out->coningSamples[b] > 0);
		if (out->coningSamples[b] == 0)
			ssJson_SetString(j, e, "coning_note",
			                 "not applicable: the body never spun (|p| < max(min_spin_ratio sqrt(q^2 + r^2), "
			                 "min_spin_rate)), so eq 30 does not define a coning angle");
		ssJson_Set(j, ext, s->bodies[b].name, e);
	}
	ssJson_Set(j, root, "final", fin);
	ssJson_Set(j, root, "extremes", ext);
	/* the first relative pair: the outcome's own fields (index 0 of the per-pair arrays is
	 * not used for them, sim.h) */
	PairOutcome first = {.bodyA = s->bodies[s->relA].name,
	                     .bodyB = s->bodyCount > 1 ? s->bodies[s->relB].name : s->bodies[s->relA].name,
	                     .first = 1,
	                     .hasMinDistance = s->bodyCount > 1, /* issue 15: the least CG distance */
	                     .finalDistance = out->finalDistance,
	                     .finalSpeed = out->finalRelSpeed,
	                     .finalAxialVelocity = out->finalAxialVelocity,
	                     .separationTime = out->separationTime,
	                     .finalGap = out->finalGap,
	                     .minGap = out->minGap,
	                     .tMinGap = out->tMinGap,
	                     .maxAxisAngle = out->maxAxisAngle,
	                     .tMaxAxisAngle = out->tMaxAxisAngle,
	                     .minDistance = out->relMinDistance[0],
	                     .tMinDistance = out->relTMinDistance[0]};
	ssJson_Set(j, root, "relative", pairToJson(j, &first));
	if (s->relPairCount > 1) { /* the further relative pairs (issue 15) */
		ssJsonNode *arr = ssJson_Array(j);
		for (int p = 1; p < s->relPairCount && p < out->relPairCount; ++p) {
			PairOutcome q = {.bodyA = s->bodies[s->relPairs[p][0]].name,
			                 .bodyB = s->bodies[s->relPairs[p][1]].name,
			                 .hasMinDistance = 1,
			                 .finalDistance = out->relFinalDistance[p],
			                 .finalSpeed = out->relFinalSpeed[p],
			                 .finalAxialVelocity = out->relFinalAxialVelocity[p],
			                 .finalGap = out->relFinalGap[p],
			                 .minGap = out->relMinGap[p],
			                 .tMinGap = out->relTMinGap[p],
			                 .maxAxisAngle = out->relMaxAxisAngle[p],
			                 .tMaxAxisAngle = out->relTMaxAxisAngle[p],
			                 .minDistance = out->relMinDistance[p],
			                 .tMinDistance = out->relTMinDistance[p]};
			ssJson_Push(j, arr, pairToJson(j, &q));
		}
		ssJson_Set(j, root, "relative_pairs", arr);
	}
	if (out->hasGeometry) {
		ssJsonNode *c = ssJson_Object(j);
		ssJson_SetNumber(j, c, "min", out->minClearance);
		ssJson_SetNumber(j, c, "t_min", out->tMinClearance);
		ssJson_SetString(j, c, "part_a", out->minPartA);
		ssJson_SetString(j, c, "part_b", out->minPartB);
		ssJson_Set(j, c, "point_a", vec3(j, out->nearestA));
		ssJson_Set(j, c, "point_b", vec3(j, out->nearestB));
		if (out->pairCount > 0) { /* each body pair's own minimum (issue 15) */
			ssJsonNode *arr = ssJson_Array(j);
			for (int k = 0; k < out->pairCount && k < s->clearancePairCount; ++k) {
				const ssBodyDef *A = &s->bodies[s->clearancePairs[k][0]], *B = &s->bodies[s->clearancePairs[k][1]];
				int pa = out->pairMinPart[k][0], pb = out->pairMinPart[k][1];
				char pair[160];
				ssScenario_PairName(s, s->clearancePairs[k][0], s->clearancePairs[k][1], pair, sizeof pair);
				ssJsonNode *o = ssJson_Object(j);
				ssJson_SetString(j, o, "pair", pair);
				ssJson_SetString(j, o, "body_a", A->name);
				ssJson_SetString(j, o, "body_b", B->name);
				ssJson_SetNumber(j, o, "min", out->pairMinClearance[k]);
				ssJson_SetNumber(j, o, "t_min", out->tPairMinClearance[k]);
				ssJson_SetString(j, o, "part_a", pa >= 0 && pa < A->partCount && A->parts[pa].name ? A->parts[pa].name : "?");
				ssJson_SetString(j, o, "part_b", pb >= 0 && pb < B->partCount && B->parts[pb].name ? B->parts[pb].name : "?");
				ssJson_Push(j, arr, o);
			}
			ssJson_Set(j, c, "pairs", arr);
		}
		ssJson_Set(j, root, "clearance", c);
	} else {
		ssJson_Set(j, root, "clearance", ssJson_String(j, NULL));
	}
	if (out->contact) {
		ssJsonNode *c = ssJson_Object(j);
		ssJson_SetNumber(j, c, "time", out->tContact);
		ssJson_Set(j, c, "point", vec3(j, out->contactPoint));
		ssJson_SetNumber(j, c, "normal_velocity", out->contactNormalVelocity);
		ssJson_SetNumber(j, c, "energy", out->contactEnergy);
		ssJson_Set(j, root, "contact", c);
	} else {
		ssJson_Set(j, root, "contact", ssJson_String(j, NULL));
	}
	ssJsonNode *reqs = ssJson_Array(j);
	for (int r = 0; r < out->requirementCount; ++r) {
		const ssRequirement *q = &s->requirements[r];
		ssJsonNode *o = ssJson_Object(j);
		ssJson_SetString(j, o, "name", q->name);
		ssJson_SetString(j, o, "kind", reqKindName(q->kind));
		/* which body (the figures draw a limit on that body's figures only) and when */
		if (q->body >= 0 && q->body < s->bodyCount) ssJson_SetString(j, o, "body", s->bodies[q->body].name);
		if (q->kind == SS_REQ_MIN_CLEARANCE && q->pair >= 0 && q->pair < s->clearancePairCount) {
			char pair[160];
			ssScenario_PairName(s, s->clearancePairs[q->pair][0], s->clearancePairs[q->pair][1], pair, sizeof pair);
			ssJson_SetString(j, o, "pair", pair);
		}
		if (q->kind == SS_REQ_MIN_DISTANCE && isfinite(q->at)) ssJson_SetNumber(j, o, "at", q->at);
		ssJson_SetNumber(j, o, "limit", q->limit);
		ssJson_SetNumber(j, o, "value", out->requirementValue[r]);
		ssJson_SetBool(j, o, "pass", out->requirementPass[r]);
		ssJson_SetBool(j, o, "applicable", out->requirementApplicable[r]);
		ssJson_SetNumber(j, o, "margin", out->requirementMargin[r]);
		/* the same in the unit the scenario wrote the limit in */
		double k = q->unitScale > 0 ? q->unitScale : 1.0;
		ssJsonNode *shown = ssJson_Object(j);
		ssJson_SetString(j, shown, "unit", q->unit);
		ssJson_SetNumber(j, shown, "limit", q->limit / k);
		ssJson_SetNumber(j, shown, "value",
		                 (q->kind == SS_REQ_NO_CONTACT ? out->requirementMargin[r] : out->requirementValue[r]) / k);
		ssJson_SetNumber(j, shown, "margin", out->requirementMargin[r] / k);
		ssJson_Set(j, o, "in_unit", shown);
		ssJson_Push(j, reqs, o);
	}
	ssJson_Set(j, root, "requirements", reqs);
	ssJsonNode *st = ssJson_Object(j);
	ssJson_SetString(j, st, "name", s->integrator.plugin ? s->integrator.plugin->desc->name : "?");
	ssJson_SetInt(j, st, "steps", out->stats.steps);
	ssJson_SetInt(j, st, "rejected", out->stats.rejected);
	ssJson_SetInt(j, st, "evaluations", out->stats.evaluations);
	ssJson_Set(j, root, "integrator", st);
}

typedef struct PlainRun {
	const ssScenario *s;
	const ssRunOptions *opt;
} PlainRun;

static int plainRun(void *context, const ssRecorder *rec, ssRunOutcome *out, ssDiag *diag)
{
	PlainRun *p = context;
	return ssSimulate(p->s, p->opt, rec, out, diag);
}

int ssWriteRunFolder(const ssScenario *s, const char *dir, const ssRunOptions *opt, long sampleIndex, uint64_t seed,
                     ssRunOutcome *out, ssDiag *diag)
{
	PlainRun p = {s, opt};
	return ssWriteRunFolderWith(s, dir, plainRun, &p, sampleIndex, seed, out, diag);
}

int ssWriteRunFolderWith(const ssScenario *s, const char *dir, ssRunFn fn, void *context, long sampleIndex,
                         uint64_t seed, ssRunOutcome *out, ssDiag *diag)
{
	if (ssMkdirP(dir) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, dir, 0, 0, NULL, "cannot create the output folder: %s", strerror(errno));
		return SS_RUNFOLDER_IO_ERROR;
	}
	char *histPath = ssPathJoin(dir, "history.csv"), *sumPath = ssPathJoin(dir, "summary.json");
	ssAtomicFile af;
	FILE *fp = ssAtomic_Open(&af, histPath);
	if (!fp) {
		ssDiag_Add(diag, SS_DIAG_ERROR, histPath, 0, 0, NULL, "cannot write: %s", strerror(errno));
		free(histPath);
		free(sumPath);
		return SS_RUNFOLDER_IO_ERROR;
	}
	ssCsvRecorder csv;
	ssRecorder rec = ssCsvRecorder_Make(&csv, fp, 12);
	int rc = fn(context, &rec, out, diag);
	if (rc != 0) {
		ssAtomic_Abort(&af);
		free(histPath);
		free(sumPath);
		return -1;
	}
	/* A failed run's history is kept too: it shows how far the run got. */
	if (csv.failed || ssAtomic_Commit(&af) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, histPath, 0, 0, NULL, "cannot write: %s", strerror(errno));
		if (csv.failed) ssAtomic_Abort(&af);
		free(histPath);
		free(sumPath);
		return SS_RUNFOLDER_IO_ERROR;
	}
	ssJson *j = ssJson_Create();
	ssJsonNode *root = summaryHead(j, s);
	if (sampleIndex >= 0) {
		ssJsonNode *smp = ssJson_Object(j);
		ssJson_SetInt(j, smp, "index", sampleIndex);
		ssJson_SetInt(j, smp, "seed", (int64_t)seed);
		ssJson_Set(j, root, "sample", smp);
	}
	ssJson_Set(j, root, "plugins", ssPluginsToJson(j, s));
	ssOutcomeToJson(j, root, s, out);
	ssJson_SetRoot(j, root);
	rc = ssJson_WriteFile(j, sumPath);
	if (rc != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, sumPath, 0, 0, NULL, "cannot write: %s", strerror(errno));
		rc = SS_RUNFOLDER_IO_ERROR;
	}
	ssJson_Destroy(j);
	free(histPath);
	free(sumPath);
	return rc;
}

int ssLockResultFolder(const char *dir, ssDiag *diag)
{
	char *path = ssPathJoin(dir, ".stagesep.lock");
	if (!path) {
		ssDiag_Add(diag, SS_DIAG_ERROR, dir, 0, 0, NULL, "out of memory");
		return -1;
	}
	int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
	if (fd < 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, path, 0, 0, NULL, "cannot create the folder's lock file: %s", strerror(errno));
		free(path);
		return -1;
	}
	while (flock(fd, LOCK_EX | LOCK_NB) != 0) {
		if (errno == EINTR) continue;
		int why = errno;
		char pid[32] = "";
		ssize_t n = why == EWOULDBLOCK ? pread(fd, pid, sizeof pid - 1, 0) : -1;
		if (n > 0) pid[strcspn(pid, "\n")] = 0;
		if (why == EWOULDBLOCK)
			ssDiag_Add(diag, SS_DIAG_ERROR, dir, 0, 0, NULL,
			           "the result folder is in use by another stagesep (pid %s holds %s): refused, two "
			           "writers would mix their results; wait for it to end or choose another folder",
			           n > 0 && pid[0] ? pid : "unknown", path);
		else
			ssDiag_Add(diag, SS_DIAG_ERROR, path, 0, 0, NULL, "cannot lock the result folder: %s", strerror(why));
		close(fd);
		free(path);
		return -1;
	}
	char pid[32];
	int len = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
	if (ftruncate(fd, 0) != 0 || pwrite(fd, pid, (size_t)len, 0) != len) {
		/* the lock holds without the pid; a refused writer then says "pid unknown" */
	}
	free(path);
	return fd;
}

int ssWriteFailedSummary(const ssScenario *s, const char *dir, const char *message, double tReached, ssDiag *diag)
{
	char *sumPath = ssPathJoin(dir, "summary.json");
	ssJson *j = ssJson_Create();
	if (!sumPath || !j) {
		free(sumPath);
		ssJson_Destroy(j);
		return -1;
	}
	ssJsonNode *root = summaryHead(j, s);
	ssJson_Set(j, root, "plugins", ssPluginsToJson(j, s));
	ssJson_SetString(j, root, "status", "failed");
	ssJson_SetString(j, root, "message", message);
	ssJson_SetNumber(j, root, "t_final", tReached);
	ssJson_SetRoot(j, root);
	int rc = ssJson_WriteFile(j, sumPath);
	if (rc != 0) ssDiag_Add(diag, SS_DIAG_ERROR, sumPath, 0, 0, NULL, "cannot write: %s", strerror(errno));
	ssJson_Destroy(j);
	free(sumPath);
	return rc;
}
