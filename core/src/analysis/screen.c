/* Screening a campaign by ranks (analysis/screen.h, docs/analysis.md). */
#include "analysis/screen.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "report/runstats.h"
#include "util/fsutil.h"

/* calloc that never returns NULL for a zero count (so NULL means out of memory) */
static void *zcalloc(size_t n, size_t size) { return calloc(n ? n : 1, size); }

/* the sampled inputs: columns after status up to the first outcome (<body>.x[m]) that vary;
 * a column equal to an earlier one (a shared draw's copies) counts once */
static int findInputs(const ssCsvTable *t, int *cols)
{
	int first = ssCsv_Find(t, "status") + 1, last = t->cols, n = 0;
	if (first <= 0) return 0;
	for (int c = first; c < t->cols; ++c) {
		size_t l = strlen(t->names[c]);
		if (l > 5 && !strcmp(t->names[c] + l - 5, ".x[m]")) {
			last = c;
			break;
		}
	}
	for (int c = first; c < last; ++c) {
		double lo = 0, hi = 0;
		if (ssCsv_Range(t, c, &lo, &hi) == 0 || !(hi > lo)) continue;
		int dup = 0;
		for (int k = 0; k < n && !dup; ++k) {
			dup = 1;
			for (int r = 0; r < t->rows && dup; ++r) {
				double u = ssCsv_At(t, r, c), v = ssCsv_At(t, r, cols[k]);
				if (!(u == v || (isnan(u) && isnan(v)))) dup = 0;
			}
		}
		if (!dup) cols[n++] = c;
	}
	return n;
}

typedef struct Pair {
	double v;
	long i;
} Pair;

static int cmpPair(const void *a, const void *b)
{
	double x = ((const Pair *)a)->v, y = ((const Pair *)b)->v;
	return (x > y) - (x < y);
}

/* average ranks (1-based) of v[n] into rank; returns the tie correction sum (t^3 - t) */
static double ranks(const double *v, long n, double *rank, Pair *tmp)
{
	for (long i = 0; i < n; ++i) tmp[i].v = v[i], tmp[i].i = i;
	qsort(tmp, (size_t)n, sizeof *tmp, cmpPair);
	double ties = 0.0;
	for (long i = 0; i < n;) {
		long j = i;
		while (j + 1 < n && tmp[j + 1].v == tmp[i].v) ++j;
		double r = 0.5 * (i + j) + 1.0, t = (double)(j - i + 1);
		ties += t * t * t - t;
		for (long q = i; q <= j; ++q) rank[tmp[q].i] = r;
		i = j + 1;
	}
	return ties;
}

static double pearson(const double *a, const double *b, long n)
{
	double ma = 0, mb = 0;
	for (long i = 0; i < n; ++i) ma += a[i], mb += b[i];
	ma /= n, mb /= n;
	double sab = 0, saa = 0, sbb = 0;
	for (long i = 0; i < n; ++i) {
		sab += (a[i] - ma) * (b[i] - mb);
		saa += (a[i] - ma) * (a[i] - ma);
		sbb += (b[i] - mb) * (b[i] - mb);
	}
	return saa > 0 && sbb > 0 ? sab / sqrt(saa * sbb) : NAN;
}

/* inverts the m x m matrix a in place (Gauss-Jordan, partial pivoting); -1 when singular,
 * -2 out of memory */
static int invert(double *a, int m)
{
	double *inv = zcalloc((size_t)m * m, sizeof *inv);
	if (!inv) return -2;
	for (int i = 0; i < m; ++i) inv[i * m + i] = 1.0;
	int rc = 0;
	for (int c = 0; c < m && rc == 0; ++c) {
		int piv = c;
		for (int r = c + 1; r < m; ++r)
			if (fabs(a[r * m + c]) > fabs(a[piv * m + c])) piv = r;
		if (fabs(a[piv * m + c]) < 1e-12) {
			rc = -1;
			break;
		}
		for (int k = 0; k < m; ++k) {
			double x = a[c * m + k];
			a[c * m + k] = a[piv * m + k], a[piv * m + k] = x;
			x = inv[c * m + k];
			inv[c * m + k] = inv[piv * m + k], inv[piv * m + k] = x;
		}
		double d = a[c * m + c];
		for (int k = 0; k < m; ++k) a[c * m + k] /= d, inv[c * m + k] /= d;
		for (int r = 0; r < m; ++r) {
			if (r == c) continue;
			double f = a[r * m + c];
			if (f == 0) continue;
			for (int k = 0; k < m; ++k) a[r * m + k] -= f * a[c * m + k], inv[r * m + k] -= f * inv[c * m + k];
		}
	}
	if (rc == 0) memcpy(a, inv, (size_t)m * m * sizeof *a);
	free(inv);
	return rc;
}

static int isDefaultOutcome(const char *name)
{
	size_t l = strlen(name);
	return !strncmp(name, "value.", 6) || !strcmp(name, "min_clearance[m]") ||
	       (l > 18 && !strcmp(name + l - 18, ".max_tipoff[rad/s]")) || !strcmp(name, "rel.final_distance[m]") ||
	       !strcmp(name, "rel.final_speed[m/s]");
}

static int findColumn(const ssCsvTable *t, const char *name)
{
	for (int c = 0; c < t->cols; ++c) {
		size_t n = strcspn(t->names[c], "[");
		if (!strcasecmp(t->names[c], name) || (strlen(name) == n && !strncasecmp(t->names[c], name, n))) return c;
	}
	char v[300];
	snprintf(v, sizeof v, "value.%s", name);
	return strncmp(name, "value.", 6) ? findColumn(t, v) : -1;
}

static double median(double *v, long n, Pair *tmp)
{
	if (n == 0) return NAN;
	for (long i = 0; i < n; ++i) tmp[i].v = v[i], tmp[i].i = i;
	qsort(tmp, (size_t)n, sizeof *tmp, cmpPair);
	return n % 2 ? tmp[n / 2].v : 0.5 * (tmp[n / 2 - 1].v + tmp[n / 2].v);
}


/* ---- the classification tree of failing against passing runs ------------------------- */

/* x[i * m + j]: input i of row j; fail[j] 0/1 */
typedef struct TreeData {
	int k;
	long m, minLeaf;
	const double *x;
	const int *fail;
	Pair *tmp;
	long *scratch;
} TreeData;

/* twice the Gini impurity of a node of n runs with f failing, times n */
static double impurity(long n, long f) { return n > 0 ? (double)f * (double)(n - f) / (double)n : 0.0; }

/* Grows node `at` over rows idx[0..n) (their indices into the data). */
static void grow(const TreeData *d, ssScreenRequirement *q, int at, long *idx, long n)
{
	ssScreenNode *node = &q->nodes[at];
	node->runs = n;
	node->failing = 0;
	node->input = node->left = node->right = -1;
	for (long j = 0; j < n; ++j) node->failing += d->fail[idx[j]];
	double parent = impurity(n, node->failing);
	if (node->depth >= SS_SCREEN_TREE_DEPTH || n < 2 * d->minLeaf || parent == 0.0) return;
	int bestInput = -1;
	double bestImp = parent * (1.0 - 1e-9), bestThr = NAN; /* a split must lower the impurity */
	for (int i = 0; i < d->k; ++i) {
		for (long j = 0; j < n; ++j) d->tmp[j].v = d->x[(size_t)i * d->m + idx[j]], d->tmp[j].i = idx[j];
		qsort(d->tmp, (size_t)n, sizeof *d->tmp, cmpPair);
		long fl = 0;
		for (long j = 0; j + 1 < n; ++j) {
			fl += d->fail[d->tmp[j].i];
			long nl = j + 1;
			if (nl < d->minLeaf || n - nl < d->minLeaf || !(d->tmp[j].v < d->tmp[j + 1].v)) continue;
			double imp = impurity(nl, fl) + impurity(n - nl, node->failing - fl);
			if (imp < bestImp) {
				bestImp = imp;
				bestInput = i;
				bestThr = 0.5 * (d->tmp[j].v + d->tmp[j + 1].v);
			}
		}
	}
	if (bestInput < 0 || q->nodeCount + 2 > (1 << (SS_SCREEN_TREE_DEPTH + 1)) - 1) return;
	node->input = bestInput;
	node->threshold = bestThr;
	/* rows <= threshold first */
	long nl = 0;
	for (long j = 0; j < n; ++j)
		if (d->x[(size_t)bestInput * d->m + idx[j]] <= bestThr) d->scratch[nl++] = idx[j];
	long nr = nl;
	for (long j = 0; j < n; ++j)
		if (!(d->x[(size_t)bestInput * d->m + idx[j]] <= bestThr)) d->scratch[nr++] = idx[j];
	memcpy(idx, d->scratch, (size_t)n * sizeof *idx);
	int l = q->nodeCount++, r = q->nodeCount++;
	node->left = l;
	node->right = r;
	q->nodes[l] = (ssScreenNode){at, -1, node->depth + 1, -1, NAN, -1, -1, 0, 0};
	q->nodes[r] = (ssScreenNode){at, +1, node->depth + 1, -1, NAN, -1, -1, 0, 0};
	grow(d, q, l, idx, nl);
	grow(d, q, r, idx + nl, n - nl);
}

/* The tree of requirement q over the rows with isFail >= 0. 0, or -1 out of memory. */
static int growTree(const ssCsvTable *t, const ssScreenResult *res, ssScreenRequirement *q, const int *isFail)
{
	int k = res->inputCount;
	long m = 0;
	for (long r = 0; r < t->rows; ++r) m += isFail[r] >= 0;
	if (q->fail == 0 || q->pass == 0 || m == 0) return 0;
	double *x = zcalloc((size_t)k * m, sizeof *x);
	int *fail = zcalloc((size_t)m, sizeof *fail);
	long *idx = zcalloc((size_t)m, sizeof *idx), *scratch = zcalloc((size_t)m, sizeof *scratch);
	Pair *tmp = zcalloc((size_t)m, sizeof *tmp);
	q->nodes = zcalloc((size_t)(1 << (SS_SCREEN_TREE_DEPTH + 1)) - 1, sizeof *q->nodes);
	if (!x || !fail || !idx || !scratch || !tmp || !q->nodes) {
		free(x), free(fail), free(idx), free(scratch), free(tmp);
		return -1;
	}
	for (long r = 0, j = 0; r < t->rows; ++r) {
		if (isFail[r] < 0) continue;
		for (int i = 0; i < k; ++i) x[(size_t)i * m + j] = ssCsv_At(t, (int)r, res->inputs[i]);
		fail[j] = isFail[r];
		idx[j] = j;
		++j;
	}
	long minLeaf = (long)ceil(SS_SCREEN_TREE_LEAF_FRACTION * (double)m);
	if (minLeaf < SS_SCREEN_TREE_MIN_LEAF) minLeaf = SS_SCREEN_TREE_MIN_LEAF;
	TreeData d = {k, m, minLeaf, x, fail, tmp, scratch};
	q->nodes[0] = (ssScreenNode){-1, 0, 0, -1, NAN, -1, -1, 0, 0};
	q->nodeCount = 1;
	grow(&d, q, 0, idx, m);
	free(x), free(fail), free(idx), free(scratch), free(tmp);
	return 0;
}

const char *ssScreen_NodeRule(const ssCsvTable *t, const ssScreenResult *res, const ssScreenRequirement *r, int n,
                              char *buf, size_t size)
{
	int path[SS_SCREEN_TREE_DEPTH + 1], depth = 0;
	for (int at = n; at > 0 && depth <= SS_SCREEN_TREE_DEPTH; at = r->nodes[at].parent) path[depth++] = at;
	size_t used = 0;
	buf[0] = '\0';
	if (depth == 0) snprintf(buf, size, "all runs");
	for (int i = depth - 1; i >= 0; --i) {
		const ssScreenNode *c = &r->nodes[path[i]], *p = &r->nodes[c->parent];
		int w = snprintf(buf + used, used < size ? size - used : 0, "%s%s %s %.6g", i == depth - 1 ? "" : " and ",
		                 t->names[res->inputs[p->input]], c->side < 0 ? "<=" : ">", p->threshold);
		if (w > 0) used += (size_t)w;
		if (used >= size) break;
	}
	return buf;
}

int ssScreen_Compute(const ssCsvTable *t, const char *const *names, int nameCount, ssScreenResult *res,
                     char *why, size_t whySize)
{
	memset(res, 0, sizeof *res);
	int rc = 0;
	const char *what = "the input list";
	int *ocols = NULL, *ok = NULL, *isFail = NULL;
	double *x = NULL, *rk = NULL, *R = NULL, *Rxx = NULL, *fv = NULL, *pv = NULL;
	Pair *tmp = NULL;
	res->inputs = zcalloc((size_t)t->cols, sizeof *res->inputs);
	ocols = zcalloc((size_t)t->cols + (size_t)nameCount, sizeof *ocols);
	if (!res->inputs || !ocols) goto outOfMemory;
	res->inputCount = findInputs(t, res->inputs);
	int k = res->inputCount;
	if (k == 0) {
		snprintf(why, whySize, "no sampled input varies in runs.csv (a campaign of a scenario with dispersions?)");
		rc = -1;
		goto done;
	}
	int no = 0;
	for (int i = 0; i < nameCount; ++i) {
		int c = findColumn(t, names[i]);
		if (c < 0) {
			snprintf(why, whySize, "--outcome '%s' is not a column of runs.csv", names[i]);
			rc = -1;
			goto done;
		}
		ocols[no++] = c;
	}
	if (nameCount == 0)
		for (int c = 0; c < t->cols; ++c)
			if (isDefaultOutcome(t->names[c])) ocols[no++] = c;
	long n = t->rows;
	res->rows = n;
	what = "the rank tables";
	ok = zcalloc((size_t)n, sizeof *ok);
	x = zcalloc((size_t)(k + 1) * n, sizeof *x);
	rk = zcalloc((size_t)(k + 1) * n, sizeof *rk);
	tmp = zcalloc((size_t)n, sizeof *tmp);
	R = zcalloc((size_t)(k + 1) * (k + 1), sizeof *R);
	Rxx = zcalloc((size_t)k * k, sizeof *Rxx);
	fv = zcalloc((size_t)n, sizeof *fv);
	pv = zcalloc((size_t)n, sizeof *pv);
	isFail = zcalloc((size_t)n, sizeof *isFail);
	res->outcomes = zcalloc((size_t)no, sizeof *res->outcomes);
	if (!ok || !x || !rk || !tmp || !R || !Rxx || !fv || !pv || !isFail || !res->outcomes) goto outOfMemory;
	for (long r = 0; r < n; ++r) {
		ok[r] = ssRunStats_RowOk(t, (int)r);
		for (int i = 0; i < k && ok[r]; ++i) ok[r] = isfinite(ssCsv_At(t, (int)r, res->inputs[i]));
		res->okRows += ok[r];
	}
	res->outcomeCount = no;
	for (int o = 0; o < no; ++o) {
		ssScreenOutcome *so = &res->outcomes[o];
		so->column = ocols[o];
		so->spearman = zcalloc((size_t)k, sizeof(double));
		so->srrc = zcalloc((size_t)k, sizeof(double));
		so->prcc = zcalloc((size_t)k, sizeof(double));
		if (!so->spearman || !so->srrc || !so->prcc) goto outOfMemory;
		long m = 0;
		for (long r = 0; r < n; ++r) {
			double y = ssCsv_At(t, (int)r, so->column);
			if (!ok[r] || !isfinite(y)) continue;
			for (int i = 0; i < k; ++i) x[(size_t)i * n + m] = ssCsv_At(t, (int)r, res->inputs[i]);
			x[(size_t)k * n + m] = y;
			++m;
		}
		so->rows = m;
		so->r2 = NAN;
		for (int i = 0; i < k; ++i) so->spearman[i] = so->srrc[i] = so->prcc[i] = NAN;
		if (m < k + 3) continue;
		for (int i = 0; i <= k; ++i) ranks(x + (size_t)i * n, m, rk + (size_t)i * n, tmp);
		for (int i = 0; i <= k; ++i)
			for (int j = i; j <= k; ++j)
				R[i * (k + 1) + j] = R[j * (k + 1) + i] = i == j ? 1.0 : pearson(rk + (size_t)i * n, rk + (size_t)j * n, m);
		int finite = 1;
		for (int i = 0; i < (k + 1) * (k + 1); ++i) finite &= isfinite(R[i]);
		for (int i = 0; i < k; ++i) so->spearman[i] = R[i * (k + 1) + k];
		if (!finite) continue; /* a constant outcome: no regression */
		/* SRRC: beta = Rxx^-1 r_xy; R^2 = r_xy . beta */
		for (int i = 0; i < k; ++i)
			for (int j = 0; j < k; ++j) Rxx[i * k + j] = R[i * (k + 1) + j];
		int inv = invert(Rxx, k);
		if (inv == -2) goto outOfMemory;
		if (inv == 0) {
			double r2 = 0;
			for (int i = 0; i < k; ++i) {
				double b = 0;
				for (int j = 0; j < k; ++j) b += Rxx[i * k + j] * R[j * (k + 1) + k];
				so->srrc[i] = b;
				r2 += b * R[i * (k + 1) + k];
			}
			so->r2 = r2;
		}
		/* PRCC from the inverse of the whole rank correlation matrix */
		inv = invert(R, k + 1);
		if (inv == -2) goto outOfMemory;
		if (inv == 0)
			for (int i = 0; i < k; ++i)
				so->prcc[i] = -R[i * (k + 1) + k] / sqrt(R[i * (k + 1) + i] * R[k * (k + 1) + k]);
	}
	/* failing against passing runs, per requirement */
	what = "the failure statistics";
	int nreq = 0;
	for (int c = 0; c < t->cols; ++c) nreq += !strncmp(t->names[c], "req.", 4);
	res->requirements = zcalloc((size_t)nreq, sizeof *res->requirements);
	if (!res->requirements) goto outOfMemory;
	for (int c = 0; c < t->cols; ++c) {
		if (strncmp(t->names[c], "req.", 4)) continue;
		ssScreenRequirement *q = &res->requirements[res->requirementCount++];
		q->column = c;
		q->auc = zcalloc((size_t)k, sizeof(double));
		q->z = zcalloc((size_t)k, sizeof(double));
		q->p = zcalloc((size_t)k, sizeof(double));
		q->failMedian = zcalloc((size_t)k, sizeof(double));
		q->passMedian = zcalloc((size_t)k, sizeof(double));
		if (!q->auc || !q->z || !q->p || !q->failMedian || !q->passMedian) goto outOfMemory;
		for (long r = 0; r < n; ++r) {
			const char *v = ssCsv_Text(t, (int)r, c);
			isFail[r] = !ok[r] ? -1 : v && !strcmp(v, "fail") ? 1 : 0; /* pass and n/a hold */
			q->fail += isFail[r] == 1;
			q->pass += isFail[r] == 0;
		}
		for (int i = 0; i < k; ++i) {
			q->auc[i] = q->z[i] = q->p[i] = q->failMedian[i] = q->passMedian[i] = NAN;
			if (q->fail == 0 || q->pass == 0) continue;
			long m = 0, nf = 0, np = 0;
			for (long r = 0; r < n; ++r) {
				if (isFail[r] < 0) continue;
				double v = ssCsv_At(t, (int)r, res->inputs[i]);
				x[m] = v;
				rk[(size_t)k * n + m] = isFail[r];
				++m;
				if (isFail[r]) fv[nf++] = v;
				else pv[np++] = v;
			}
			double ties = ranks(x, m, rk, tmp);
			double sumFail = 0;
			for (long j = 0; j < m; ++j)
				if (rk[(size_t)k * n + j] > 0.5) sumFail += rk[j];
			double n1 = (double)q->fail, n2 = (double)q->pass;
			double U = sumFail - n1 * (n1 + 1) / 2;
			q->auc[i] = U / (n1 * n2);
			double var = n1 * n2 / 12.0 * ((n1 + n2 + 1) - ties / ((n1 + n2) * (n1 + n2 - 1)));
			q->z[i] = var > 0 ? (U - n1 * n2 / 2) / sqrt(var) : 0.0;
			q->p[i] = erfc(fabs(q->z[i]) / sqrt(2.0));
			q->failMedian[i] = median(fv, nf, tmp);
			q->passMedian[i] = median(pv, np, tmp);
		}
		what = "the classification tree";
		if (growTree(t, res, q, isFail) != 0) goto outOfMemory;
	}
	goto done;
outOfMemory:
	snprintf(why, whySize, "out of memory (%s)", what);
	rc = -2;
done:
	free(fv), free(pv), free(x), free(rk), free(tmp), free(ok), free(ocols), free(R), free(Rxx), free(isFail);
	return rc;
}


static void num(FILE *fp, double v)
{
	if (isfinite(v)) fprintf(fp, "%.6g", v);
}

int ssScreen_Write(const ssCsvTable *t, const ssScreenResult *res, const char *dir)
{
	char *path = ssPathJoin(dir, "screening.csv");
	ssAtomicFile af;
	FILE *fp = path ? ssAtomic_Open(&af, path) : NULL;
	free(path);
	if (!fp) return -1;
	fprintf(fp, "outcome,rows,rank_r2,parameter,spearman,srrc,prcc\n");
	for (int o = 0; o < res->outcomeCount; ++o)
		for (int i = 0; i < res->inputCount; ++i) {
			const ssScreenOutcome *so = &res->outcomes[o];
			fprintf(fp, "%s,%ld,", t->names[so->column], so->rows);
			num(fp, so->r2);
			fprintf(fp, ",%s,", t->names[res->inputs[i]]);
			num(fp, so->spearman[i]);
			fputc(',', fp), num(fp, so->srrc[i]);
			fputc(',', fp), num(fp, so->prcc[i]);
			fputc('\n', fp);
		}
	if (ferror(fp)) {
		ssAtomic_Abort(&af);
		return -1;
	}
	if (ssAtomic_Commit(&af) != 0) return -1;
	path = ssPathJoin(dir, "failures.csv");
	fp = path ? ssAtomic_Open(&af, path) : NULL;
	free(path);
	if (!fp) return -1;
	fprintf(fp, "requirement,failing_runs,passing_runs,parameter,auc,z,p,median_failing,median_passing\n");
	for (int q = 0; q < res->requirementCount; ++q)
		for (int i = 0; i < res->inputCount; ++i) {
			const ssScreenRequirement *r = &res->requirements[q];
			fprintf(fp, "%s,%ld,%ld,%s,", t->names[r->column] + 4, r->fail, r->pass, t->names[res->inputs[i]]);
			num(fp, r->auc[i]);
			fputc(',', fp), num(fp, r->z[i]);
			fputc(',', fp), num(fp, r->p[i]);
			fputc(',', fp), num(fp, r->failMedian[i]);
			fputc(',', fp), num(fp, r->passMedian[i]);
			fputc('\n', fp);
		}
	if (ferror(fp)) {
		ssAtomic_Abort(&af);
		return -1;
	}
	if (ssAtomic_Commit(&af) != 0) return -1;
	path = ssPathJoin(dir, "failure_tree.csv");
	fp = path ? ssAtomic_Open(&af, path) : NULL;
	free(path);
	if (!fp) return -1;
	fprintf(fp, "requirement,node,parent,depth,leaf,runs,failing,failure_fraction,split_parameter,split_threshold,"
	            "rule\n");
	for (int q = 0; q < res->requirementCount; ++q) {
		const ssScreenRequirement *r = &res->requirements[q];
		for (int n = 0; n < r->nodeCount; ++n) {
			const ssScreenNode *c = &r->nodes[n];
			char rule[1024];
			ssScreen_NodeRule(t, res, r, n, rule, sizeof rule);
			fprintf(fp, "%s,%d,%d,%d,%d,%ld,%ld,", t->names[r->column] + 4, n, c->parent, c->depth, c->input < 0,
			        c->runs, c->failing);
			num(fp, c->runs ? (double)c->failing / (double)c->runs : NAN);
			fprintf(fp, ",%s,", c->input >= 0 ? t->names[res->inputs[c->input]] : "");
			if (c->input >= 0) fprintf(fp, "%.17g", c->threshold);
			fprintf(fp, ",\"%s\"\n", rule);
		}
	}
	if (ferror(fp)) {
		ssAtomic_Abort(&af);
		return -1;
	}
	return ssAtomic_Commit(&af);
}

/* inputs by decreasing |v| */
static void byMagnitude(const double *v, int k, int *ord)
{
	for (int i = 0; i < k; ++i) ord[i] = i;
	for (int i = 1; i < k; ++i) {
		int p = ord[i], j = i;
		double a = isfinite(v[p]) ? fabs(v[p]) : -1;
		while (j > 0 && (isfinite(v[ord[j - 1]]) ? fabs(v[ord[j - 1]]) : -1) < a) {
			ord[j] = ord[j - 1];
			--j;
		}
		ord[j] = p;
	}
}

int ssScreen_Print(const ssCsvTable *t, const ssScreenResult *res, FILE *out)
{
	int k = res->inputCount;
	int *ord = zcalloc((size_t)k, sizeof *ord);
	double *d = zcalloc((size_t)k, sizeof *d);
	if (!ord || !d) {
		free(ord), free(d);
		return -1;
	}
	int shown = k < 10 ? k : 10;
	for (int o = 0; o < res->outcomeCount; ++o) {
		const ssScreenOutcome *so = &res->outcomes[o];
		fprintf(out, "\n%s: %ld runs; rank regression R^2 %.3f%s\n", t->names[so->column], so->rows, so->r2,
		        isfinite(so->r2) && so->r2 < 0.5 ? " (low: the ranks of the inputs explain little of it linearly: "
		                                            "interactions or a non-monotone response; see Sobol' indices)"
		                                          : "");
		fprintf(out, "  %-44s %9s %9s %9s\n", "parameter", "spearman", "SRRC", "PRCC");
		byMagnitude(so->prcc, k, ord);
		for (int i = 0; i < shown; ++i)
			fprintf(out, "  %-44s %9.3f %9.3f %9.3f\n", t->names[res->inputs[ord[i]]], so->spearman[ord[i]],
			        so->srrc[ord[i]], so->prcc[ord[i]]);
	}
	for (int q = 0; q < res->requirementCount; ++q) {
		const ssScreenRequirement *r = &res->requirements[q];
		fprintf(out, "\nrequirement %s: %ld failing, %ld passing runs", t->names[r->column] + 4, r->fail, r->pass);
		if (r->fail == 0 || r->pass == 0) {
			fprintf(out, ": nothing to separate\n");
			continue;
		}
		fprintf(out, "; what separates the failing runs (Mann-Whitney: AUC = P(failing > passing), 0.5 = no "
		             "difference):\n  %-44s %7s %8s %10s %14s %14s\n",
		        "parameter", "AUC", "z", "p", "median fail", "median pass");
		for (int i = 0; i < k; ++i) d[i] = r->auc[i] - 0.5;
		byMagnitude(d, k, ord);
		for (int i = 0; i < shown; ++i)
			fprintf(out, "  %-44s %7.3f %8.2f %10.2g %14.6g %14.6g\n", t->names[res->inputs[ord[i]]], r->auc[ord[i]],
			        r->z[ord[i]], r->p[ord[i]], r->failMedian[ord[i]], r->passMedian[ord[i]]);
		if (r->nodeCount > 1) {
			/* the leaves, most failing first: the input ranges that lead to failures */
			fprintf(out, "  where the failures are (classification tree, depth <= %d; failure_tree.csv):\n",
			        SS_SCREEN_TREE_DEPTH);
			int leaves[1 << SS_SCREEN_TREE_DEPTH], nl = 0;
			for (int n = 0; n < r->nodeCount && nl < (1 << SS_SCREEN_TREE_DEPTH); ++n)
				if (r->nodes[n].input < 0) leaves[nl++] = n;
			for (int i = 1; i < nl; ++i) { /* by failure fraction, descending */
				int v = leaves[i], j = i;
				double fv = (double)r->nodes[v].failing / (double)r->nodes[v].runs;
				while (j > 0 && (double)r->nodes[leaves[j - 1]].failing / (double)r->nodes[leaves[j - 1]].runs < fv) {
					leaves[j] = leaves[j - 1];
					--j;
				}
				leaves[j] = v;
			}
			for (int i = 0; i < nl; ++i) {
				const ssScreenNode *c = &r->nodes[leaves[i]];
				char rule[1024];
				fprintf(out, "    %6.1f%% fail (%ld of %ld runs): %s\n", 100.0 * (double)c->failing / (double)c->runs,
				        c->failing, c->runs, ssScreen_NodeRule(t, res, r, leaves[i], rule, sizeof rule));
			}
		} else if (r->nodeCount == 1) {
			fprintf(out, "  classification tree: no split separates failing from passing runs\n");
		}
	}
	free(ord), free(d);
	return 0;
}

void ssScreen_Free(ssScreenResult *res)
{
	for (int o = 0; o < res->outcomeCount; ++o) {
		free(res->outcomes[o].spearman);
		free(res->outcomes[o].srrc);
		free(res->outcomes[o].prcc);
	}
	for (int q = 0; q < res->requirementCount; ++q) {
		ssScreenRequirement *r = &res->requirements[q];
		free(r->auc), free(r->z), free(r->p), free(r->failMedian), free(r->passMedian), free(r->nodes);
	}
	free(res->outcomes);
	free(res->requirements);
	free(res->inputs);
	memset(res, 0, sizeof *res);
}
