/* The budget beside a Monte Carlo campaign, its bar charts and report.md section
 * (analysis/sensitivity.h, docs/analysis.md). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/anaout.h"
#include "analysis/sensitivity.h"
#include "mc/mc.h"
#include "report/csvtable.h"
#include "report/jsonread.h"
#include "report/runstats.h"

/* The runs.csv column of an outcome: "name[unit]" */
static int campaignColumn(const ssCsvTable *t, const ssSensOutcome *oc)
{
	char col[256];
	snprintf(col, sizeof col, "%s[%s]", oc->name, oc->unit);
	int c = ssCsv_Find(t, col);
	return c >= 0 ? c : ssCsv_Find(t, oc->name);
}

int ssSens_CompareCampaign(const ssScenario *s, const ssSensResult *res, const char *dir,
                           ssSensCampaign *cmp, char *why, size_t whySize)
{
	memset(cmp, 0, (size_t)res->outcomeCount * sizeof *cmp);
	char *runsPath = ssPathJoin(dir, "runs.csv");
	char *summaryPath = ssPathJoin(dir, "summary.json");
	ssCsvTable t;
	memset(&t, 0, sizeof t);
	char reason[256];
	int rc = -1;
	if (!runsPath || !summaryPath) {
		snprintf(why, whySize, "out of memory");
		goto done;
	}
	/* the same scenario file (its hash), so the spreads belong to the same dispersions */
	struct fy_document *doc = ssJsonRead_File(summaryPath);
	if (doc) {
		const char *hash = ssJsonRead_String(ssJsonRead_Root(doc), "/scenario/hash");
		if (hash && strcmp(hash, s->hash)) {
			snprintf(why, whySize,
			         "%s is a campaign of another scenario file (hash %.12s..., this one %.12s...): "
			         "its spread says nothing about this budget",
			         summaryPath, hash, s->hash);
			ssJsonRead_Free(doc);
			goto done;
		}
		ssJsonRead_Free(doc);
	}
	if (ssCsv_Read(runsPath, &t, reason, sizeof reason) != 0) {
		snprintf(why, whySize, "%s: %s (give --campaign the folder of `stagesep mc`)", runsPath, reason);
		goto done;
	}
	for (int o = 0; o < res->outcomeCount; ++o) {
		ssSensCampaign *c = &cmp[o];
		c->explained = -1;
		int col = campaignColumn(&t, &res->outcomes[o]);
		if (col < 0) {
			snprintf(c->verdict, sizeof c->verdict, "no verdict: runs.csv has no column %s",
			         res->outcomes[o].name);
			continue;
		}
		c->found = 1;
		/* two passes: mean, then the central moments (sd and kurtosis) */
		double sum = 0.0;
		long n = 0;
		for (int r = 0; r < t.rows; ++r) {
			double v = ssCsv_At(&t, r, col);
			if (!ssRunStats_RowOk(&t, r) || !isfinite(v)) continue;
			sum += v;
			++n;
		}
		c->n = n;
		if (n < 10) {
			snprintf(c->verdict, sizeof c->verdict,
			         "no verdict: %ld successful runs with a value (10 at least)", n);
			continue;
		}
		c->mean = sum / n;
		double m2 = 0.0, m4 = 0.0;
		for (int r = 0; r < t.rows; ++r) {
			double v = ssCsv_At(&t, r, col);
			if (!ssRunStats_RowOk(&t, r) || !isfinite(v)) continue;
			double e = (v - c->mean) * (v - c->mean);
			m2 += e;
			m4 += e * e;
		}
		c->sd = sqrt(m2 / (n - 1));
		/* Var(s^2) / sigma^4 ~ (kurtosis - (n-3)/(n-1)) / n, so the relative standard error of
		 * s is half its square root (normal outcome: 1 / sqrt(2 (n-1))) */
		double kurt = m2 > 0 ? n * m4 / (m2 * m2) : 3.0;
		double varRel = (kurt - (double)(n - 3) / (n - 1)) / n;
		double se = 0.5 * sqrt(varRel > 0 ? varRel : 0.0);
		c->sdLo = c->sd * fmax(0.0, 1.0 - 1.96 * se);
		c->sdHi = c->sd * (1.0 + 1.96 * se);
		double lin = res->linearSd[o];
		c->ratio = c->sd > 0 ? lin / c->sd : (lin > 0 ? HUGE_VAL : 1.0);
		int flagged = 0;
		for (int p = 0; p < res->paramCount; ++p)
			flagged += res->flag[p * res->outcomeCount + o] != SS_SENS_OK;
		double lo = c->sdLo * (1.0 - SS_SENS_EXPLAIN_TOL), hi = c->sdHi * (1.0 + SS_SENS_EXPLAIN_TOL);
		const char *flagNote = flagged ? " (and the budget has flagged derivatives)" : "";
		if (res->excluded[o]) {
			snprintf(c->verdict, sizeof c->verdict,
			         "no verdict: the budget is incomplete (failed or undefined derivatives)");
		} else if (lin >= lo && lin <= hi) {
			c->explained = 1;
			snprintf(c->verdict, sizeof c->verdict,
			         "explained: the linear spread is %.3g x the campaign's, within its 95 %% interval "
			         "widened by %.0f %%%s",
			         c->ratio, 100 * SS_SENS_EXPLAIN_TOL, flagNote);
		} else if (lin < lo) {
			c->explained = 0;
			snprintf(c->verdict, sizeof c->verdict,
			         "not explained: the campaign spreads %.3g x more than the linear budget "
			         "(curvature over the tolerance range, interactions, a kink%s); use the campaign",
			         lin > 0 ? c->sd / lin : HUGE_VAL, flagged ? ": see the flags" : "");
		} else {
			c->explained = 0;
			snprintf(c->verdict, sizeof c->verdict,
			         "not explained: the linear budget overstates the campaign's spread %.3g x (the "
			         "response flattens or saturates over the tolerance range%s); use the campaign",
			         c->ratio, flagged ? ", see the flags" : "");
		}
	}
	rc = 0;
done:
	ssCsv_Free(&t);
	free(runsPath);
	free(summaryPath);
	return rc;
}

void ssSens_PrintCampaign(const ssSensResult *res, const ssSensCampaign *cmp, const char *dir,
                          FILE *out)
{
	fprintf(out, "\nbudget beside the campaign %s (one sigma; linear: the budget's spread under "
	             "mc's sampling model):\n", dir);
	fprintf(out, "  %-34s %-8s %8s %13s %13s %23s %8s  %s\n", "outcome", "unit", "runs", "linear sd",
	        "campaign sd", "95 % interval", "ratio", "verdict");
	for (int o = 0; o < res->outcomeCount; ++o) {
		const ssSensOutcome *oc = &res->outcomes[o];
		const ssSensCampaign *c = &cmp[o];
		double us = oc->userScale;
		if (!c->found || c->n < 10) {
			fprintf(out, "  %-34s %-8s %8ld %13.5g %13s %23s %8s  %s\n", oc->name, oc->userUnit, c->n,
			        res->linearSd[o] / us, "-", "-", "-", c->verdict);
			continue;
		}
		char interval[64];
		snprintf(interval, sizeof interval, "[%.4g, %.4g]", c->sdLo / us, c->sdHi / us);
		fprintf(out, "  %-34s %-8s %8ld %13.5g %13.5g %23s %8.3f  %s\n", oc->name, oc->userUnit, c->n,
		        res->linearSd[o] / us, c->sd / us, interval, c->ratio, c->verdict);
	}
}

/* ---- figures ------------------------------------------------------------------------- */

/* Bars drawn per chart: the ranked head of the budget (the rest is summed in one bar). */
enum { BARS = 15 };

int ssSens_WriteFigures(const ssScenario *s, const ssSensResult *res, const char *dir,
                        ssFigureList *figs)
{
	int np = res->paramCount, no = res->outcomeCount;
	int *order = calloc((size_t)(np ? np : 1), sizeof *order);
	if (!order) return -1;
	int rc = 0;
	for (int o = 0; o < no && rc == 0; ++o) {
		const ssSensOutcome *oc = &res->outcomes[o];
		char stem[180], name[200], title[400], q1[480], q2[480];
		ssAna_Stem(stem, sizeof stem, oc->name);
		snprintf(name, sizeof name, "budget_%s", stem);
		ssAtomicFile af;
		FILE *fp = ssAna_GpBegin(dir, name, &af);
		if (!fp) {
			rc = -1;
			break;
		}
		double us = oc->userScale;
		snprintf(title, sizeof title, "Error budget of %s (nominal %.4g %s): |d/dx| x tolerance, total %.4g %s",
		         oc->name, oc->nominal / us, oc->userUnit, res->total[o] / us, oc->userUnit);
		ssSens_Rank(res, o, order);
		/* data: rank, contribution (display unit), flagged 0/1, label */
		fprintf(fp, "$bars << EOD\n");
		int shown = np < BARS ? np : BARS;
		double restSq = 0.0;
		int rest = 0;
		for (int i = 0; i < np; ++i) {
			int p = order[i];
			double c = res->contribution[p * no + o];
			if (i >= shown) {
				if (isfinite(c)) restSq += c * c;
				++rest;
				continue;
			}
			char pname[256];
			ssSens_ParamName(s, &res->params[p], pname, sizeof pname);
			for (char *k = pname; *k; ++k)
				if (*k == ',' || *k == '"') *k = ' ';
			fprintf(fp, "%d,%.10g,%d,%s\n", i, isfinite(c) ? c / us : 0.0,
			        res->flag[p * no + o] != SS_SENS_OK, pname);
		}
		if (rest > 0) fprintf(fp, "%d,%.10g,0,%d others (RSS)\n", shown, sqrt(restSq) / us, rest);
		/* room for the total's line and its label above the tallest bar */
		double ymax = isfinite(res->total[o]) ? res->total[o] / us : 0.0;
		for (int i = 0; i < np; ++i) {
			double c = res->contribution[order[i] * no + o] / us;
			if (isfinite(c) && c > ymax) ymax = c;
		}
		ymax = ymax > 0 ? 1.15 * ymax : 1.0;
		fprintf(fp, "EOD\n");
		ssAna_GpLoop(fp, name);
		fprintf(fp, "  set title %s\n", ssAna_GpQuote(q1, sizeof q1, title));
		snprintf(title, sizeof title, "contribution [%s] at the scenario's tolerance level", oc->userUnit);
		fprintf(fp, "  set ylabel %s\n", ssAna_GpQuote(q2, sizeof q2, title));
		fprintf(fp,
		        "  set style fill solid 0.6 border -1\n"
		        "  set boxwidth 0.7\n"
		        "  set xtics rotate by -35 left font \",9\"\n"
		        "  set bmargin 12\n"
		        "  set yrange [0:%.10g]\n"
		        "  set xrange [-0.6:%d.6]\n"
		        "  set key top right box opaque\n"
		        "  set arrow from graph 0, first %.10g to graph 1, first %.10g nohead dt 2 lw 2 lc rgb \"#d62728\"\n"
		        "  set label \"total (direct within groups, RSS otherwise)\" at graph 0.98, first %.10g right offset 0,0.7 tc rgb \"#d62728\"\n"
		        "  plot $bars using 1:($3 == 0 ? $2 : NaN):xtic(4) with boxes lc rgb \"#1f77b4\" title \"derivative ok\", \\\n"
		        "       $bars using 1:($3 != 0 ? $2 : NaN) with boxes lc rgb \"#ff7f0e\" title \"flagged (kink, nonlinear, failed): not a linear budget\"\n",
		        ymax, rest > 0 ? shown : shown - 1, res->total[o] / us, res->total[o] / us, res->total[o] / us);
		if (ssAna_GpEnd(fp, &af) != 0) {
			rc = -1;
			break;
		}
		snprintf(title, sizeof title, "Error budget of %s", oc->name);
		ssAna_FigureAdd(figs, name, title);
	}
	free(order);
	return rc;
}

/* ---- report.md ----------------------------------------------------------------------- */

int ssSens_WriteReport(const ssScenario *s, const ssSensResult *res, const ssSensCampaign *cmp,
                       const char *campaignDir, const char *dir, const ssFigureList *figs)
{
	char *path = ssPathJoin(dir, "report.md");
	if (!path) return -1;
	ssAtomicFile af;
	FILE *fp = ssAtomic_Open(&af, path);
	free(path);
	if (!fp) return -1;
	int np = res->paramCount, no = res->outcomeCount;
	int *order = calloc((size_t)(np ? np : 1), sizeof *order);
	if (!order) {
		ssAtomic_Abort(&af);
		return -1;
	}
	fprintf(fp, "# Error budget: %s\n\n", s->name ? s->name : "scenario");
	fprintf(fp,
	        "Scenario `%s`. The partial derivative of each outcome with respect to each dispersed "
	        "parameter at the nominal point (central differences at %g and %g standard deviations, "
	        "Richardson-combined), times the parameter's tolerance; correlated parameters added "
	        "directly, uncorrelated ones root-sum-square (the paper's Introduction). %d parameters, "
	        "%ld runs (%ld failed). Tables in the scenario's units; budget.csv has the same in SI. "
	        "A flagged derivative (kink, nonlinear, undefined, failed) means the linear budget does "
	        "not describe that outcome: use Monte Carlo there.\n\n",
	        s->path ? s->path : "?", res->relStep, res->relStep / 2, np, res->runs, res->failedRuns);
	for (int o = 0; o < no; ++o) {
		const ssSensOutcome *oc = &res->outcomes[o];
		double us = oc->userScale;
		int flagged = 0;
		for (int p = 0; p < np; ++p) flagged += res->flag[p * no + o] != SS_SENS_OK;
		fprintf(fp, "## %s\n\nNominal %.6g %s; budget %.4g %s at the tolerance level; linear "
		            "one-sigma spread %.4g %s%s%s.\n\n",
		        oc->name, oc->nominal / us, oc->userUnit, res->total[o] / us, oc->userUnit,
		        res->linearSd[o] / us, oc->userUnit,
		        res->excluded[o] ? "; **incomplete** (failed or undefined parameters left out)" : "",
		        flagged ? "; **flagged derivatives: not a linear budget**" : "");
		if (cmp && cmp[o].found && cmp[o].n >= 10)
			fprintf(fp, "Campaign `%s`: %ld runs, sd %.4g %s (95 %% interval %.4g to %.4g): %s.\n\n",
			        campaignDir, cmp[o].n, cmp[o].sd / us, oc->userUnit, cmp[o].sdLo / us,
			        cmp[o].sdHi / us, cmp[o].verdict);
		else if (cmp)
			fprintf(fp, "Campaign `%s`: %s.\n\n", campaignDir, cmp[o].verdict);
		fprintf(fp, "| rank | parameter | derivative | tolerance | contribution [%s] | share | flag |\n"
		            "|---:|---|---:|---:|---:|---:|---|\n", oc->userUnit);
		ssSens_Rank(res, o, order);
		for (int i = 0; i < np; ++i) {
			int p = order[i];
			size_t c = (size_t)p * no + o;
			const ssSensParam *par = &res->params[p];
			const ssDispersion *d = &s->dispersions[par->first];
			char pname[256];
			ssSens_ParamName(s, par, pname, sizeof pname);
			double ps = d->unitScale > 0 ? d->unitScale : 1.0;
			const char *pu = d->unit[0] ? d->unit : (d->siUnit ? d->siUnit : "1");
			double share = res->total[o] > 0 && isfinite(res->contribution[c])
			                   ? 100.0 * pow(res->contribution[c] / res->total[o], 2)
			                   : NAN;
			/* "cm/(kg m^2)": brackets where the parameter's unit is compound */
			char du[96];
			snprintf(du, sizeof du, strpbrk(pu, " /*") ? "%s/(%s)" : "%s/%s", oc->userUnit, pu);
			fprintf(fp, "| %d | `%s` | %.5g %s | %.4g %s | %.4g | %.1f %% | %s |\n", i + 1, pname,
			        res->derivative[c] / us * ps, du, par->tol / ps, pu,
			        res->contribution[c] / us, share, ssSens_FlagName(res->flag[c]));
		}
		fputc('\n', fp);
		char stem[180], name[200];
		ssAna_Stem(stem, sizeof stem, oc->name);
		snprintf(name, sizeof name, "budget_%s", stem);
		for (int f = 0; figs && f < figs->count; ++f)
			if (figs->items[f].rendered && !strcmp(figs->items[f].name, name))
				fprintf(fp, "![%s](figures/%s.png)\n\n", figs->items[f].title, name);
	}
	free(order);
	if (ferror(fp)) {
		ssAtomic_Abort(&af);
		return -1;
	}
	return ssAtomic_Commit(&af);
}
