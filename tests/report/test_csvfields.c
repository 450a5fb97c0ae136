/*
 * The core's one CSV field splitter (util/csvfields.c), in both of its uses:
 *  - result tables (SS_CSV_QUOTED, ","): empty fields kept, "a,b" and "a""b" unquoted, text
 *    after a closing quote dropped; counting (fields NULL) agrees with splitting and leaves
 *    the line unchanged;
 *  - scenario parameter tables (SS_CSV_MERGE_SEPARATORS, "," or " \t;"): the fields strtok
 *    finds (the oracle: the C library's own tokenizer, which the parser used before), on
 *    fixed cases and 20 000 random lines over a small alphabet of separators and letters.
 * Plain C; exits 1 on the first mismatch of each kind, naming the line.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "util/csvfields.h"

static int failures;

static void expectQuoted(const char *line, int want, const char *const *wantFields)
{
	char buf[256], copy[256];
	snprintf(buf, sizeof buf, "%s", line);
	snprintf(copy, sizeof copy, "%s", line);
	int counted = ssCsv_SplitFields(copy, ",", SS_CSV_QUOTED, NULL, 0);
	char *fields[16] = {0};
	int n = ssCsv_SplitFields(buf, ",", SS_CSV_QUOTED, fields, 16);
	int ok = n == want && counted == want && strcmp(copy, line) == 0;
	for (int i = 0; ok && i < want; ++i) ok = fields[i] && strcmp(fields[i], wantFields[i]) == 0;
	printf("%s quoted [%s]: %d fields (counted %d, want %d)\n", ok ? "ok  " : "FAIL", line, n, counted, want);
	if (!ok) failures++;
}

/* strtok_r's fields of line: the scenario parser's former splitting */
static int strtokFields(char *line, const char *seps, char **fields, int max)
{
	int n = 0;
	char *save = NULL;
	for (char *c = strtok_r(line, seps, &save); c; c = strtok_r(NULL, seps, &save))
		if (n < max) fields[n++] = c;
		else ++n;
	return n;
}

static int expectMerged(const char *line, const char *seps)
{
	char a[128], b[128];
	snprintf(a, sizeof a, "%s", line);
	snprintf(b, sizeof b, "%s", line);
	char *fa[64], *fb[64];
	int na = ssCsv_SplitFields(a, seps, SS_CSV_MERGE_SEPARATORS, fa, 64);
	int nb = strtokFields(b, seps, fb, 64);
	int ok = na == nb;
	for (int i = 0; ok && i < na; ++i) ok = strcmp(fa[i], fb[i]) == 0;
	if (!ok) {
		printf("FAIL merged [%s] seps [%s]: %d fields, strtok finds %d\n", line, seps, na, nb);
		failures++;
	}
	return ok;
}

int main(void)
{
	expectQuoted("a,b,c", 3, (const char *const[]){"a", "b", "c"});
	expectQuoted("a,,c,", 4, (const char *const[]){"a", "", "c", ""});
	expectQuoted("", 1, (const char *const[]){""});
	expectQuoted("\"x,y\",2", 2, (const char *const[]){"x,y", "2"});
	expectQuoted("\"say \"\"hi\"\"\",3", 2, (const char *const[]){"say \"hi\"", "3"});
	expectQuoted("\"open,1", 1, (const char *const[]){"open,1"});
	expectQuoted("\"q\"tail,5", 2, (const char *const[]){"q", "5"});
	expectQuoted("mid\"quote,6", 2, (const char *const[]){"mid\"quote", "6"});

	const char *fixed[] = {"1,2,3", ",,1,,2,,", ",,,", "", "  1  2\t3 ", "1;2;3", "a", ";;", "1 , 2"};
	int fixedOk = 1;
	for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; ++i) {
		const char *seps = strchr(fixed[i], ',') ? "," : " \t;";
		fixedOk &= expectMerged(fixed[i], seps);
	}
	printf("%s merged: %zu fixed lines as strtok splits them\n", fixedOk ? "ok  " : "FAIL", sizeof fixed / sizeof fixed[0]);

	/* random lines: the characters that matter (each separator, a letter, a quote) */
	static const char alphabet[] = ", \t;a\"";
	unsigned seed = 12345;
	int randomOk = 1;
	for (int k = 0; k < 20000 && randomOk; ++k) {
		char line[40];
		int len = (int)((seed = seed * 1103515245u + 12345u) >> 16) % 39;
		for (int i = 0; i < len; ++i) line[i] = alphabet[((seed = seed * 1103515245u + 12345u) >> 16) % 6];
		line[len] = '\0';
		randomOk &= expectMerged(line, k % 2 ? "," : " \t;");
	}
	printf("%s merged: 20000 random lines as strtok splits them\n", randomOk ? "ok  " : "FAIL");
	return failures ? 1 : 0;
}
