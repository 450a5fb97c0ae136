/*
 * Release condition of a joint plugin (hinge, ball_joint): a time t_release, or "after"
 * another instance's forcing is over (its last breakpoint, plus after_delay), as the latch
 * does. Header only, static inline: plugins never link each other.
 */
#ifndef SS_JOINT_RELEASE_H
#define SS_JOINT_RELEASE_H

#include <math.h>
#include <stdio.h>

#include "stagesep/plugin.h"

/** Resolves the release time from (t_release, after, after_delay). *tRel is HUGE_VAL when
 *  neither is given and `optional`; returns 0, or -1 with a message in err. */
static inline int ssJointRelease_Time(const ssHost *host, int haveTime, double tRelease, const char *after,
                                      double afterDelay, int optional, double *tRel, char *err, size_t errSize)
{
	int haveAfter = after && *after;
	if (haveAfter && haveTime) {
		snprintf(err, errSize, "give at most one of t_release (a time) and after (an instance name)");
		return -1;
	}
	if (!haveAfter && !haveTime) {
		if (!optional) {
			snprintf(err, errSize, "give t_release (a time) or after (an instance name)");
			return -1;
		}
		*tRel = HUGE_VAL;
		return 0;
	}
	double t = tRelease;
	if (haveAfter) {
		double times[256];
		int n = host && SS_HOST_HAS(host, instanceBreakpoints) ? host->instanceBreakpoints(host->context, after, times, 256)
		                                                        : -1;
		if (n < 0) {
			snprintf(err, errSize, "after: no instance '%s' listed before this joint", after);
			return -1;
		}
		if (n == 0) {
			snprintf(err, errSize, "after: instance '%s' declares no breakpoints, so its end is unknown", after);
			return -1;
		}
		if (n > 256) n = 256;
		t = times[0];
		for (int i = 1; i < n; ++i) t = fmax(t, times[i]);
		t += afterDelay;
	}
	if (!(t > 0.0) || !isfinite(t)) {
		snprintf(err, errSize, "release time %g s: must be finite and > 0", t);
		return -1;
	}
	*tRel = t;
	return 0;
}

#endif
