/*
 * Hostile scenario input (issue 16): the byte checks before the YAML parser (invalid UTF-8
 * with its line:column, NUL, UTF-16/32, binary), the libfyaml hang input through the real
 * tool (validate, run, mc, each under a time limit), the size limit, inputs that used to be judged in quadratic time (guarded by this test's ctest
 * TIMEOUT: they took 72 s and 115 s before and take well under a second now), the body-count
 * limit and the messages for non-finite numbers and a missing top-level key.
 *
 * Files are written into the test's working folder (its build folder).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "plugin/registry.h"
#include "scenario/scenario.h"
#include "scenario/ytree.h"
#include "util/textcheck.h"

#include "sstest.h"

#define HEAD                                                                                                   \
	"time: {end: 1 s}\n"                                                                                       \
	"bodies:\n"                                                                                                \
	"  - {name: lower, mass: 2000 kg, inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2}}\n"      \
	"  - {name: upper, mass: 500 kg, inertia: {Ix: 300 kg m^2, Iy: 2000 kg m^2, Iz: 2000 kg m^2}}\n"


static void expectProblem(const char *bytes, size_t n, int line, int column, const char *needle)
{
	ssTextProblem tp;
	if (ssText_Check(bytes, n, &tp) == 0) fail_msg("'%s' case accepted", needle);
	if (!strstr(tp.message, needle)) fail_msg("message '%s' lacks '%s'", tp.message, needle);
	if (tp.line != line || tp.column != column)
		fail_msg("'%s' at %d:%d, expected %d:%d", needle, tp.line, tp.column, line, column);
}

static void test_byte_checks(void **state)
{
	(void)state;
	ssTextProblem tp;
	/* accepted: ASCII, multi-byte UTF-8 (degree sign, mu, a 4-byte emoji), a UTF-8 BOM, CRLF */
	static const char good[] = "\xef\xbb\xbfname: x \xc2\xb0 \xce\xbc \xf0\x9f\x9a\x80\r\ndescription: \"tab\there\"\n";
	assert_int_equal(ssText_Check(good, sizeof good - 1, &tp), 0);
	assert_int_equal(ssText_Check("", 0, &tp), 0);

	/* the libfyaml hang input: line 1, column 2 */
	expectProblem("%\xd7", 2, 1, 2, "invalid UTF-8");
	/* the column counts characters: two 2-byte characters before the bad byte on line 3 */
	expectProblem("a: 1\nb: 2\n\xc2\xb0\xc2\xb0\xff", 15, 3, 3, "byte 0xFF");
	/* overlong encoding of '/', a UTF-16 surrogate, a value above U+10FFFF, a cut sequence */
	expectProblem("x: \xc0\xaf", 5, 1, 4, "invalid UTF-8");
	expectProblem("x: \xed\xa0\x80", 6, 1, 4, "invalid UTF-8");
	expectProblem("x: \xf4\x90\x80\x80", 7, 1, 4, "invalid UTF-8");
	expectProblem("x: \xe2\x82", 5, 1, 4, "invalid UTF-8");
	/* a NUL after a valid start: located, not a silently shorter document */
	expectProblem("name: a\ntime: {end: 1 s}\n\0bodies: []\n", 37, 3, 1, "NUL byte");
	/* a control character */
	expectProblem("name: a\x07\n", 9, 1, 8, "U+0007");
	/* CR line ends count as line breaks */
	expectProblem("a: 1\rb: \xff\r", 10, 2, 4, "invalid UTF-8");

	/* byte-order marks of the wrong encodings, named as such */
	expectProblem("\xff\xfen\0a\0", 6, 1, 1, "UTF-16LE");
	expectProblem("\xfe\xff\0n\0a", 6, 1, 1, "UTF-16BE");
	expectProblem("\xff\xfe\0\0n\0\0\0", 8, 1, 1, "UTF-32LE");
	expectProblem("\0\0\xfe\xff\0\0\0n", 8, 1, 1, "UTF-32BE");

	/* binary files */
	assert_int_equal(ssText_Check("\x7f" "ELF\2\1\1\0\0\0", 10, &tp), -1);
	assert_non_null(strstr(tp.message, "ELF"));
	assert_int_equal(ssText_Check("\x1f\x8b\x08\0", 4, &tp), -1);
	assert_non_null(strstr(tp.message, "gzip"));
	char noise[4096];
	uint32_t x = 12345;
	for (size_t i = 0; i < sizeof noise; ++i) {
		x = x * 1103515245u + 12345u;
		noise[i] = (char)(x >> 24);
	}
	assert_int_equal(ssText_Check(noise, sizeof noise, &tp), -1);
	assert_non_null(strstr(tp.message, "binary"));
}

/* The bytes "%\xd7" made libfyaml 0.7.12 spin forever in validate, run and mc. Each must now
 * refuse the file at once; 20 s is far above the few milliseconds it takes (the sanitizer
 * build included) and far below "forever". */
static void test_hang_input_through_the_tool(void **state)
{
	(void)state;
	sst_writeBytes("hang.yaml", "%\xd7", 2);
	static const char *const cmds[] = {"validate hang.yaml", "run hang.yaml -q -o hang_run", "mc hang.yaml -n 2 -o hang_mc"};
	for (int i = 0; i < 3; ++i) {
		char *out;
		int rc = sst_runTool(20, cmds[i], &out);
		if (rc == 124) fail_msg("'%s' did not finish in 20 s (the libfyaml hang)", cmds[i]);
		if (rc != 2) fail_msg("'%s' exit %d, expected 2:\n%s", cmds[i], rc, out);
		if (!strstr(out, "hang.yaml:1:2:") || !strstr(out, "invalid UTF-8"))
			fail_msg("'%s' gave no located UTF-8 message:\n%s", cmds[i], out);
		free(out);
	}
	/* a NUL, a UTF-16 file and a binary through validate */
	sst_writeBytes("nul.yaml", HEAD "\0name: hidden\n", sizeof HEAD - 1 + 14);
	static const char utf16[] = "\xff\xfen\0a\0m\0e\0:\0 \0x\0\n\0";
	sst_writeBytes("utf16.yaml", utf16, sizeof utf16 - 1);
	char *out;
	assert_int_equal(sst_runTool(20, "validate nul.yaml", &out), 2);
	if (!strstr(out, "nul.yaml:5:1:") || !strstr(out, "NUL")) fail_msg("NUL: %s", out);
	free(out);
	assert_int_equal(sst_runTool(20, "validate utf16.yaml", &out), 2);
	if (!strstr(out, "UTF-16LE") || strstr(out, "empty")) fail_msg("UTF-16: %s", out);
	free(out);
	char bin[512];
	snprintf(bin, sizeof bin, "validate '%s'", SS_TOOL);
	assert_int_equal(sst_runTool(20, bin, &out), 2);
	if (!strstr(out, "binary")) fail_msg("binary: %s", out);
	free(out);
}

static ssScenario *loadFile(const char *name, ssDiag *diag)
{
	ssRegistry *reg = ssCreateRegistry(0);
	ssRegistry_AddFolder(reg, SS_PLUGIN_DIR);
	ssScenario *s = ssLoadScenario(name, reg, diag);
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	return s;
}

static int diagHas(const ssDiag *d, const char *needle, int line)
{
	for (int i = 0; i < d->count; ++i)
		if (strstr(d->items[i].message, needle) && (line < 0 || d->items[i].line == line)) return 1;
	return 0;
}

static void printDiag(const ssDiag *d)
{
	for (int i = 0; i < d->count && i < 10; ++i)
		printf("  %d:%d %s: %s\n", d->items[i].line, d->items[i].column, d->items[i].path ? d->items[i].path : "",
		       d->items[i].message);
}

/* A file above the size limit is refused by its size, with the limit in the message. */
static void test_size_limit(void **state)
{
	(void)state;
	FILE *fp = fopen("huge.yaml", "w");
	assert_non_null(fp);
	fputs(HEAD "description: >\n", fp);
	for (long i = 0; i < (SS_YAML_MAX_BYTES / 64) + 10; ++i)
		fputs("  0123456789012345678901234567890123456789012345678901234567890\n", fp);
	assert_int_equal(fclose(fp), 0);
	ssDiag d;
	ssDiag_Init(&d);
	loadFile("huge.yaml", &d);
	if (!ssDiag_HasErrors(&d) || !diagHas(&d, "MiB", -1)) {
		printDiag(&d);
		fail_msg("a file above %d bytes was not refused by its size", SS_YAML_MAX_BYTES);
	}
	ssDiag_Free(&d);
	remove("huge.yaml");
}

/* Inputs that took 72 s (100 000 anchors, linear anchor search) and 115 s (200 000 keys,
 * pairwise duplicate check) and 47 s (20 000 unnamed uses of one plugin): judged in well
 * under a second each now (bench_parse prints the time per MB). The guard is this test's
 * ctest TIMEOUT of 60 s for all of them together, the sanitizer build included. */
static void test_formerly_quadratic(void **state)
{
	(void)state;
	FILE *fp = fopen("anchors.yaml", "w");
	fputs(HEAD "description: x\nanchors:\n", fp);
	for (long i = 0; i < 100000; ++i) fprintf(fp, "  - &anchor_%ld %ld\n", i, i);
	fputs("aliases:\n", fp);
	for (long i = 0; i < 99999; ++i) fprintf(fp, "  - *anchor_%ld\n", i);
	assert_int_equal(fclose(fp), 0);
	ssDiag d;
	ssDiag_Init(&d);
	loadFile("anchors.yaml", &d);
	/* judged completely: the only problems are the two unknown keys */
	if (!diagHas(&d, "unknown key 'anchors'", -1) || !diagHas(&d, "unknown key 'aliases'", -1)) {
		printDiag(&d);
		fail_msg("anchors: not judged");
	}
	ssDiag_Free(&d);

	fp = fopen("keys.yaml", "w");
	fputs(HEAD, fp);
	for (long i = 0; i < 200000; ++i) fprintf(fp, "key_%ld: %ld\n", i, i);
	fputs("key_7: again\n", fp);
	assert_int_equal(fclose(fp), 0);
	ssDiag_Init(&d);
	loadFile("keys.yaml", &d);
	/* 200 000 unknown keys and one duplicate: the first 200 by line are kept, then one
	 * closing line counts the rest */
	if (d.count != 201 || !diagHas(&d, "199801 more problems not shown", -1)) {
		printDiag(&d);
		fail_msg("keys: the problem list is not capped");
	}
	ssDiag_Free(&d);

	fp = fopen("uses.yaml", "w");
	fputs(HEAD "forces:\n", fp);
	for (long i = 0; i < 20000; ++i) fputs("  - {plugin: gravity, g: [0, 0, 0]}\n", fp);
	assert_int_equal(fclose(fp), 0);
	ssDiag_Init(&d);
	ssRegistry *reg = ssCreateRegistry(0);
	ssRegistry_AddFolder(reg, SS_PLUGIN_DIR);
	ssScenario *s = ssLoadScenario("uses.yaml", reg, &d);
	if (!s) printDiag(&d);
	assert_non_null(s);
	assert_int_equal(s->modelCount, 20000);
	assert_string_equal(s->models[0].name, "gravity");
	assert_string_equal(s->models[1].name, "gravity_2");
	assert_string_equal(s->models[19999].name, "gravity_20000");
	ssScenario_Destroy(s);
	ssRegistry_Destroy(reg);
	ssDiag_Free(&d);
	remove("anchors.yaml");
	remove("keys.yaml");
	remove("uses.yaml");
}

/* Duplicate keys are still found with the hash index (more than 16 keys in the mapping). */
static void test_duplicate_key_hashed(void **state)
{
	(void)state;
	char text[8192];
	int n = snprintf(text, sizeof text, "%s", HEAD "monte_carlo:\n  runs: 3\n  seed: 1\n");
	for (int i = 0; i < 40; ++i) n += snprintf(text + n, sizeof text - (size_t)n, "x%d: 1\n", i);
	n += snprintf(text + n, sizeof text - (size_t)n, "x3: 2\n");
	sst_writeText("dup.yaml", text);
	ssDiag d;
	ssDiag_Init(&d);
	loadFile("dup.yaml", &d);
	/* HEAD is 4 lines, monte_carlo 3, x0..x39 on lines 8-47, the duplicate on line 48 */
	if (!diagHas(&d, "duplicate key 'x3' (first at line 11)", 48)) {
		printDiag(&d);
		fail_msg("duplicate key not found through the hash index");
	}
	ssDiag_Free(&d);
}

static void test_body_count_limit(void **state)
{
	(void)state;
	char text[8192];
	int n = snprintf(text, sizeof text, "time: {end: 1 s}\nbodies:\n");
	for (int i = 0; i < 33; ++i)
		n += snprintf(text + n, sizeof text - (size_t)n,
		              "  - {name: b%d, mass: 1, inertia: {Ix: 1, Iy: 1, Iz: 1}, initial: {position: [%d, 0, 0]}}\n", i,
		              10 * i);
	sst_writeText("nine.yaml", text);
	char *out;
	/* validate and run agree: exit 2 (bad input), the 33rd body located (line 35) */
	int rc = sst_runTool(60, "validate nine.yaml", &out);
	if (rc != 2 || !strstr(out, "nine.yaml:35:5: error: bodies: 33 bodies: a scenario has at most 32"))
		fail_msg("validate: exit %d\n%s", rc, out);
	free(out);
	rc = sst_runTool(60, "run nine.yaml -q -o nine_run", &out);
	if (rc != 2 || !strstr(out, "nine.yaml:35:5:")) fail_msg("run: exit %d\n%s", rc, out);
	free(out);
}

static void test_messages(void **state)
{
	(void)state;
	sst_writeText("notime.yaml", "name: x\nbodies:\n  - {name: a, mass: 1, inertia: {Ix: 1, Iy: 1, Iz: 1}}\n");
	char *out;
	assert_int_equal(sst_runTool(60, "validate notime.yaml", &out), 2);
	if (!strstr(out, "notime.yaml:1:1: error: time: missing 'time'")) fail_msg("missing time:\n%s", out);
	free(out);
	sst_writeText("nonfinite.yaml", "time: {end: 1e400 s, output_step: .inf}\n"
	                            "bodies:\n  - {name: a, mass: 1, inertia: {Ix: 1, Iy: 1, Iz: 1}}\n");
	assert_int_equal(sst_runTool(60, "validate nonfinite.yaml", &out), 2);
	if (!strstr(out, "nonfinite.yaml:1:13: error: time.end: '1e400 s' is not a finite number") ||
	    !strstr(out, "nonfinite.yaml:1:35: error: time.output_step: '.inf' is not a finite number") ||
	    strstr(out, "expected a number"))
		fail_msg("non-finite:\n%s", out);
	free(out);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_byte_checks),        cmocka_unit_test(test_hang_input_through_the_tool),
		cmocka_unit_test(test_size_limit),
		cmocka_unit_test(test_formerly_quadratic), cmocka_unit_test(test_duplicate_key_hashed),
		cmocka_unit_test(test_body_count_limit),   cmocka_unit_test(test_messages),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
