/*
 * Numbers for people: a value in the unit the user wrote ("3.07 cm"), zero to round-off
 * printed as 0, requirement lines with value, limit and margin in one unit.
 */
#ifndef SS_FORMAT_H
#define SS_FORMAT_H

#include <stddef.h>

#include "scenario/scenario.h"

/** Relative size below which a value prints as 0: |v| <= SS_FORMAT_ZERO_REL * scale, where
 *  scale is the magnitude the value is compared with (the limit, the largest value of the
 *  same kind in a table). 1e-9 is far above double round-off (~1e-16 relative, grown by
 *  the integration) and far below any digit shown (4 significant digits). */
#define SS_FORMAT_ZERO_REL 1e-9

/** v with 4 significant digits ("n/a" when NaN; "0" when |v| <= SS_FORMAT_ZERO_REL * scale).
 *  Returns buf. */
const char *ssFormat_Number(char *buf, size_t size, double v, double scale);

/** "name: clearance 3.07 cm, limit 5 cm, margin -1.93 cm: NOT MET" for requirement q of
 *  scenario s with the SI value and margin of one run (NaN value: not applicable); a
 *  requirement on one body pair names it ("clearance core-booster_1 3.07 cm"). Returns buf. */
const char *ssFormat_Requirement(char *buf, size_t size, const ssScenario *s, const ssRequirement *q, double value,
                                 double margin, int applicable, int pass);

/** What the requirement measures ("clearance", "tip-off rate", ...). */
const char *ssFormat_RequirementQuantity(const ssRequirement *q);

#endif
