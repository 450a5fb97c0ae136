/* Sampling the scenario's dispersions for run i of a campaign (plain Monte Carlo or Latin
 * hypercube, with correlation groups). Every value is an exact function of
 * (seed, run index, parameter identity, copy) and, for Latin hypercube, the run count. */
#include "mc/mc.h"

#include <math.h>
#include <string.h>

#include "util/hash.h"

/* A uniform in (0, 1) for run `index` of stream (id, copy); Latin hypercube puts run i in
 * stratum perm(i) of `runs` equal strata and draws its position inside the stratum. */
static double streamUniform(uint64_t seed, uint64_t id, uint64_t copy, uint64_t purpose,
                            long index, long runs, ssSampling sampling)
{
	uint64_t w[4];
	ssMc_Philox(seed, id, (uint64_t)index, copy, purpose, 0, w);
	double u = ssMc_U01(w[0]);
	if (sampling == SS_SAMPLING_LHS && runs > 1) {
		uint64_t stratum = ssMc_Permute(seed, id ^ purpose, copy, (uint64_t)index, (uint64_t)runs);
		u = ((double)stratum + u) / (double)runs;
		/* keep it strictly inside (0, 1) where the rounding of the sum reaches an end */
		if (u >= 1.0) u = 1.0 - 0x1p-53;
		if (u <= 0.0) u = 0x1p-54;
	}
	return u;
}


static double drawOne(const ssDispersion *d, uint64_t seed, long index, long runs,
                      ssSampling sampling)
{
	if (d->kind == SS_DIST_FIXED) return d->nominal;
	double u = streamUniform(seed, d->streamId, (uint64_t)d->copy, SS_MC_PURPOSE_OWN, index,
	                         runs, sampling);
	double z = NAN;
	if (d->group && d->group[0]) {
		/* one common factor per group and run: x = rho z_group + sqrt(1 - rho^2) z_own,
		 * a standard normal score whose correlation with the factor is rho; the uniform
		 * and truncated kinds map it through Phi (a Gaussian copula) */
		double ug = streamUniform(seed, ssStreamId_Group(d->group), 0, SS_MC_PURPOSE_GROUP, index, runs,
		                          sampling);
		double rho = d->rho;
		if (rho > 1.0) rho = 1.0;
		if (rho < -1.0) rho = -1.0;
		z = rho * ssMc_NormalQuantile(ug) + sqrt(1.0 - rho * rho) * ssMc_NormalQuantile(u);
		u = ssMc_NormalCdf(z);
		if (u <= 0.0) u = 0x1p-1074;
		if (u >= 1.0) u = 1.0 - 0x1p-53;
	}
	switch (d->kind) {
	case SS_DIST_NORMAL:
		if (isnan(z)) z = ssMc_NormalQuantile(u);
		return d->nominal + d->sd * z;
	case SS_DIST_UNIFORM:
		return d->nominal + d->halfWidth * (2.0 * u - 1.0);
	case SS_DIST_TRUNCNORMAL: {
		if (!(d->sd > 0.0)) {
			double x = d->nominal;
			return x < d->lo ? d->lo : (x > d->hi ? d->hi : x);
		}
		double a = (d->lo - d->nominal) / d->sd, b = (d->hi - d->nominal) / d->sd;
		double x = d->nominal + d->sd * ssMc_TruncNormalQuantile(a, b, u);
		if (x < d->lo) x = d->lo; /* rounding of nominal + sd z */
		if (x > d->hi) x = d->hi;
		return x;
	}
	case SS_DIST_FIXED:
		break;
	}
	return d->nominal;
}

int ssMc_Draw(const ssScenario *s, uint64_t seed, long index, long runs, ssSampling sampling,
              double *values, ssDiag *diag)
{
	if (runs < 1 || index < 0 || index >= runs) {
		if (diag) ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL,
		           "Monte Carlo run index %ld outside [0, %ld)", index, runs);
		return -1;
	}
	if (sampling != SS_SAMPLING_MC && sampling != SS_SAMPLING_LHS) {
		if (diag) ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "unknown sampling method %d",
		           (int)sampling);
		return -1;
	}
	for (int k = 0; k < s->dispersionCount; ++k)
		values[k] = drawOne(&s->dispersions[k], seed, index, runs, sampling);
	return 0;
}

int ssMc_CheckBounds(const ssScenario *s, const double *values, long index, ssDiag *diag)
{
	int rc = 0;
	for (int k = 0; k < s->dispersionCount; ++k) {
		const ssDispersion *d = &s->dispersions[k];
		/* the parameter's own bounds (checked when they are a real interval) */
		if (d->minValue < d->maxValue && (values[k] < d->minValue || values[k] > d->maxValue)) {
			if (index >= 0)
				ssDiag_Add(diag, SS_DIAG_ERROR, s->path, d->loc.line, d->loc.column, d->path,
				           "run %ld draws %.17g, outside the parameter's bounds [%g, %g]", index, values[k],
				           d->minValue, d->maxValue);
			else
				ssDiag_Add(diag, SS_DIAG_ERROR, s->path, d->loc.line, d->loc.column, d->path,
				           "value %.17g outside the parameter's bounds [%g, %g]", values[k], d->minValue,
				           d->maxValue);
			rc = 1;
		}
	}
	return rc;
}

int ssMc_DrawSample(const ssScenario *s, uint64_t seed, long index, long runs, ssSampling sampling,
                    double *values, ssDiag *diag)
{
	if (s->dispersionCount == 0) return 0; /* nothing drawn: every run is the nominal one */
	if (index < 0 || index >= runs) {
		ssDiag_Add(diag, SS_DIAG_ERROR, NULL, 0, 0, NULL, "Monte Carlo run index %ld outside [0, %ld)", index, runs);
		return -1;
	}
	for (int k = 0; k < s->dispersionCount; ++k) values[k] = drawOne(&s->dispersions[k], seed, index, runs, sampling);
	return ssMc_CheckBounds(s, values, index, diag);
}
