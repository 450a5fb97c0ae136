/*
 * `stagesep compare`: loads the scenarios, makes each one's nominal run (and campaign) in
 * its own locked folder, then has report/compare_tables.c tabulate them.
 */
#include "compare/compare.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mc/mc.h"
#include "output/runfolder.h"
#include "report/compare_tables.h"
#include "sim/sim.h"
#include "util/fsutil.h"
#include "util/strfmt.h"



/* ------------------------------------------------------------ vehicle check ---- */

static int differs(double x, double y)
{
	double scale = fmax(fabs(x), fabs(y));
	return fabs(x - y) > 1e-9 * (scale > 1e-12 ? scale : 1e-12);
}

typedef struct Diffs {
	int count;
	char *msg;
	size_t size, len;
} Diffs;

static void note(Diffs *d, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void note(Diffs *d, const char *fmt, ...)
{
	d->count++;
	if (d->count > 6 || !d->msg || d->len + 8 >= d->size) {
		if (d->count == 7 && d->msg && d->len + 8 < d->size) {
			int n = snprintf(d->msg + d->len, d->size - d->len, "; ...");
			if (n > 0) d->len += (size_t)n;
		}
		return;
	}
	if (d->len > 0) {
		int n = snprintf(d->msg + d->len, d->size - d->len, "; ");
		if (n > 0) d->len += (size_t)n;
	}
	va_list ap;
	va_start(ap, fmt);
	int n = vsnprintf(d->msg + d->len, d->size - d->len, fmt, ap);
	va_end(ap);
	if (n > 0) d->len += (size_t)n;
	if (d->len >= d->size) d->len = d->size - 1;
}

int ssCompare_VehicleDiff(const ssScenario *a, const ssScenario *b, char *msg, size_t size)
{
	Diffs d = {0, msg, size, 0};
	if (msg && size) msg[0] = 0;
	if (a->bodyCount != b->bodyCount) {
		note(&d, "%d bodies against %d", a->bodyCount, b->bodyCount);
		return d.count;
	}
	static const char *const inertiaNames[6] = {"Ix", "Iy", "Iz", "Ixy", "Ixz", "Iyz"};
	for (int i = 0; i < a->bodyCount; ++i) {
		const ssBodyDef *x = &a->bodies[i], *y = &b->bodies[i];
		const char *bn = x->name ? x->name : "?";
		if (strcmp(x->name ? x->name : "", y->name ? y->name : "") != 0)
			note(&d, "body %d is '%s' against '%s'", i + 1, bn, y->name ? y->name : "?");
		if (differs(x->mass, y->mass)) note(&d, "%s mass %.6g kg against %.6g kg", bn, x->mass, y->mass);
		for (int k = 0; k < 6; ++k)
			if (differs(x->inertia[k], y->inertia[k]))
				note(&d, "%s %s %.6g kg m^2 against %.6g kg m^2", bn, inertiaNames[k], x->inertia[k], y->inertia[k]);
		if (x->partCount != y->partCount) {
			note(&d, "%s has %d geometry parts against %d", bn, x->partCount, y->partCount);
			continue;
		}
		for (int p = 0; p < x->partCount; ++p) {
			const ssGeomPart *u = &x->parts[p], *v = &y->parts[p];
			const char *pn = u->name ? u->name : "?";
			if (u->kind != v->kind) {
				note(&d, "%s part %s has another shape", bn, pn);
				continue;
			}
			int dd = 0;
			for (int k = 0; k < 4; ++k) dd |= differs(u->dims[k], v->dims[k]);
			for (int k = 0; k < 3; ++k) dd |= differs(u->position[k], v->position[k]) | differs(u->euler[k], v->euler[k]);
			if (u->kind == SS_SHAPE_HULL) {
				if (u->pointCount != v->pointCount) dd = 1;
				else
					for (int k = 0; k < 3 * u->pointCount && !dd; ++k) dd |= differs(u->points[k], v->points[k]);
			}
			if (u->kind == SS_SHAPE_MESH && strcmp(u->file ? u->file : "", v->file ? v->file : "") != 0) dd = 1;
			if (dd) note(&d, "%s part %s differs in size or placement", bn, pn);
		}
	}
	return d.count;
}

static void nameOf(const ssScenario *s, const char *path, char *out, size_t n)
{
	if (s->name && *s->name) {
		ssStr_Format(out, n, "%s", s->name);
		return;
	}
	const char *b = strrchr(path, '/');
	b = b ? b + 1 : path;
	size_t l = strcspn(b, ".");
	ssStr_Format(out, n, "%.*s", (int)l, b);
}

static void folderOf(const char *name, char *out, size_t n)
{
	size_t o = 0;
	for (const char *c = name; *c && o + 1 < n; ++c)
		out[o++] = ((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') || *c == '-' ||
		            *c == '_' || *c == '.')
		               ? *c
		               : '_';
	out[o] = 0;
	if (o == 0 || !strcmp(out, ".") || !strcmp(out, "..") || !strcmp(out, "figures")) ssStr_Format(out, n, "scenario_%s", name);
}

/* ------------------------------------------------------------------- driver ---- */

int ssCompare_Run(const ssCompareOptions *opt, ssCompareResult *res, ssDiag *diag)
{
	memset(res, 0, sizeof *res);
	int n = opt->count;
	if (n < 1 || n > SS_COMPARE_MAX) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "compare takes 1 to %d scenarios, not %d", SS_COMPARE_MAX, n);
		return -1;
	}
	ssCompareEntry *e = calloc((size_t)n, sizeof *e);
	ssRegistry *reg = ssCreateRegistry(1);
	int rc = -1, outLock = -1;
	char (*warn)[512] = calloc((size_t)n, sizeof *warn);
	int nwarn = 0;
	if (!e || !reg || !warn) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory");
		goto out;
	}
	/* parse every scenario first, so that every input problem is reported at once */
	int bad = 0;
	for (int i = 0; i < n; ++i) {
		e[i].path = opt->paths[i];
		e[i].s = ssLoadScenario(opt->paths[i], reg, diag);
		if (!e[i].s) bad = 1;
	}
	if (bad) goto out;
	if (ssMkdirP(opt->outDir) != 0) {
		ssDiag_Add(diag, SS_DIAG_ERROR, opt->outDir, 0, 0, NULL, "cannot create the output folder: %s", strerror(errno));
		res->folderRefused = 1;
		goto out;
	}
	/* one writer per folder, as run and mc: a second compare (or a run) into the same
	 * folder is refused with the holder's pid instead of mixing its files with ours */
	outLock = ssLockResultFolder(opt->outDir, diag);
	if (outLock < 0) {
		res->folderRefused = 1;
		goto out;
	}
	for (int i = 0; i < n; ++i) {
		nameOf(e[i].s, e[i].path, e[i].name, sizeof e[i].name);
		folderOf(e[i].name, e[i].folder, sizeof e[i].folder);
		/* unique names and folders */
		for (int k = 2;; ++k) {
			int clash = 0;
			for (int j = 0; j < i; ++j) clash |= !strcmp(e[j].folder, e[i].folder) || !strcmp(e[j].name, e[i].name);
			if (!clash) break;
			char base[128];
			nameOf(e[i].s, e[i].path, base, sizeof base);
			ssStr_Format(e[i].name, sizeof e[i].name, "%s_%d", base, k);
			folderOf(e[i].name, e[i].folder, sizeof e[i].folder);
		}
		e[i].dir = ssPathJoin(opt->outDir, e[i].folder);
		if (i > 0) {
			char msg[400];
			if (ssCompare_VehicleDiff(e[0].s, e[i].s, msg, sizeof msg) > 0) {
				ssStr_Format(warn[nwarn++], sizeof warn[0], "%s: %s", e[i].name, msg);
				res->vehicleDifferences++;
				ssDiag_Add(diag, SS_DIAG_WARNING, e[i].path, 0, 0, NULL,
				           "the vehicle differs from %s's (%s); compare is meant for mechanisms on one vehicle",
				           e[0].name, msg);
			}
		}
	}
	res->scenarios = n;
	for (int i = 0; i < n; ++i) {
		if (opt->log) fprintf(opt->log, "compare: %s: nominal run -> %s\n", e[i].name, e[i].dir);
		ssRunOptions ro = ssDefaultRunOptions();
		ro.quiet = 1;
		int runLock = ssMkdirP(e[i].dir) == 0 ? ssLockResultFolder(e[i].dir, diag) : -1;
		if (runLock < 0) {
			res->folderRefused = 1;
			if (!ssDiag_HasErrors(diag))
				ssDiag_Add(diag, SS_DIAG_ERROR, e[i].dir, 0, 0, NULL, "cannot create the run folder: %s",
				           strerror(errno));
			goto out;
		}
		int wrote = ssWriteRunFolder(e[i].s, e[i].dir, &ro, -1, 0, &e[i].out, diag);
		close(runLock);
		if (wrote == 0) {
			e[i].ran = 1;
			if (e[i].out.status != SS_RUN_OK) res->failedRuns++;
			int notMet = 0;
			for (int r = 0; r < e[i].out.requirementCount; ++r) notMet |= !e[i].out.requirementPass[r];
			if (notMet) res->requirementsNotMet++;
		} else {
			res->failedRuns++;
		}
		if (opt->mcRuns > 0) {
			ssMcOptions mo;
			ssMc_DefaultOptions(&mo, e[i].s);
			mo.runs = opt->mcRuns;
			if (opt->haveSeed) mo.seed = opt->seed;
			mo.jobs = opt->jobs;
			char *mcDir = ssPathJoin(e[i].dir, "mc");
			mo.outDir = mcDir;
			mo.overwrite = 1;
			mo.progress = opt->log ? -1 : 0;
			mo.report = NULL;
			if (opt->log) fprintf(opt->log, "compare: %s: Monte Carlo, %ld runs -> %s\n", e[i].name, mo.runs, mcDir);
			ssMcResult mr;
			int mrc = ssMc_RunCampaign(e[i].s, &mo, &mr, diag);
			if (mrc == 2) {
				/* Ctrl-C (or SIGTERM): stop here, saying where, rather than go on to the
				 * next scenario or write tables of a campaign that did not finish */
				res->interruptSignal = mr.interruptSignal;
				ssStr_Format(res->interruptedName, sizeof res->interruptedName, "%s", e[i].name);
				res->interruptedRuns = mr.runs;
				ssStr_Format(res->interruptedDir, sizeof res->interruptedDir, "%s", mcDir);
				free(mcDir);
				rc = 2;
				goto out;
			}
			if (mrc == 0) {
				char *rp = ssPathJoin(mcDir, "runs.csv");
				char why[512];
				if (rp && ssCsv_Read(rp, &e[i].runs, why, sizeof why) == 0) {
					e[i].mcDone = 1;
					if (!mr.requirementsMet) res->requirementsNotMet++;
				} else {
					ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "%s", rp ? why : "out of memory");
					res->campaignsFailed++;
				}
				free(rp);
			} else {
				res->campaignsFailed++;
			}
				free(mcDir);
		}
	}
	{
		ssCompareTablesSpec spec = {.outDir = opt->outDir, .mcRuns = opt->mcRuns, .haveSeed = opt->haveSeed,
		                            .seed = opt->seed, .table = opt->table};
		if (ssCompareTables_Write(e, n, &spec, warn, nwarn, diag) != 0) goto out;
	}
	rc = 0;
out:
	for (int i = 0; e && i < n; ++i) {
		if (e[i].s) ssScenario_Destroy(e[i].s);
		free(e[i].dir);
		if (e[i].mcDone) ssCsv_Free(&e[i].runs);
	}
	free(e);
	free(warn);
	if (reg) ssRegistry_Destroy(reg);
	if (outLock >= 0) close(outLock);
	return rc;
}
