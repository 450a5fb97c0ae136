/*
 * "Did you mean": the nearest of a list of valid names to a misspelt one, for the scenario
 * parser's unknown keys and values and the tool's unknown commands and options.
 */
#ifndef SS_SPELLING_H
#define SS_SPELLING_H

/** Case-insensitive Levenshtein distance; a very large number for names over 64 bytes. */
int ssSpelling_Distance(const char *a, const char *b);

/** The candidate closest to word within a typo's distance (at most a third of its length,
 *  at least 2, and less than its length), or NULL. NULL candidates are skipped. */
const char *ssSpelling_Nearest(const char *word, const char *const *candidates, int n);

#endif
