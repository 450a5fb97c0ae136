/*
 * `stagesep schema` as an editor uses it (issue 10):
 *  - out-of-tree plugins: `schema SCENARIO` includes the plugins of the scenario's
 *    plugin_paths, and STAGESEP_PLUGIN_PATH's; without either they are absent;
 *  - plugin uses are discriminated by their `plugin` key (if/then), not an opaque oneOf,
 *    and requirements by their limit key (a misspelt requirement key is named);
 *  - no junk text: no bounds or "not dispersible" notes on body/string parameters, no
 *    "doc.; required";
 *  - with python3 + jsonschema + PyYAML: a misspelt key of one plugin is reported as that key
 *    ("'stifness' was unexpected"), an unknown plugin name lists the names, upper-case
 *    enumerated values validate as the parser reads them, per-state atol and the velocity
 *    frame keys validate, two velocity keys do not. Without them those checks are skipped
 *    and the skip is printed.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sstmp.h"

static int failures;

static void check(int ok, const char *what)
{
	printf("%s %s\n", ok ? "ok  " : "FAIL", what);
	if (!ok) failures++;
}

static int sh(const char *cmd)
{
	int st = system(cmd);
	return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

#define TEST_PLUGINS SS_BUILD_DIR "/tests/scenario/plugins"

int main(void)
{
	const char *dir = sst_mkdtemp("schema_");
	char scen[600], cmd[4096];
	snprintf(scen, sizeof scen, "%s/oot.yaml", dir);
	FILE *fp = fopen(scen, "w");
	if (!fp) return 1;
	fprintf(fp, "time: {end: 1 s}\nplugin_paths: [%s]\nbodies: [{name: a, mass: 1 kg, inertia: {Ix: 1 kg m^2, Iy: 1 kg m^2, Iz: 1 kg m^2}}]\n",
	        TEST_PLUGINS);
	if (fclose(fp) != 0) return 1;

	snprintf(cmd, sizeof cmd, "cd '%s' && unset STAGESEP_PLUGIN_PATH; '%s' schema -o plain.json", dir, SS_TOOL);
	check(sh(cmd) == 0, "schema without a scenario");
	snprintf(cmd, sizeof cmd, "cd '%s' && unset STAGESEP_PLUGIN_PATH; '%s' schema oot.yaml -o oot.json", dir, SS_TOOL);
	check(sh(cmd) == 0, "schema SCENARIO");
	snprintf(cmd, sizeof cmd, "cd '%s' && STAGESEP_PLUGIN_PATH='%s' '%s' schema -o env.json", dir, TEST_PLUGINS, SS_TOOL);
	check(sh(cmd) == 0, "schema with STAGESEP_PLUGIN_PATH");
	snprintf(cmd, sizeof cmd, "cd '%s' && '%s' schema missing.yaml -o x.json 2>/dev/null", dir, SS_TOOL);
	check(sh(cmd) == 2, "schema of a missing scenario file: exit 2");

	char path[700];
	snprintf(path, sizeof path, "%s/plain.json", dir);
	char *plain = sst_readFile(path, NULL);
	snprintf(path, sizeof path, "%s/oot.json", dir);
	char *oot = sst_readFile(path, NULL);
	snprintf(path, sizeof path, "%s/env.json", dir);
	char *env = sst_readFile(path, NULL);
	if (!plain || !oot || !env) {
		check(0, "schemas written");
		return 1;
	}
	check(!strstr(plain, "\"sstest_mech\""), "the installed-only schema has no out-of-tree plugin");
	check(strstr(oot, "\"const\": \"sstest_mech\"") && strstr(oot, "\"const\": \"sstest_force\""),
	      "schema SCENARIO has the plugins of its plugin_paths");
	check(strstr(env, "\"const\": \"sstest_mech\"") != NULL, "STAGESEP_PLUGIN_PATH's plugins are in the schema");
	check(strstr(plain, "\"if\"") && strstr(plain, "\"then\"") && !strstr(plain, "not valid under any"),
	      "plugin uses are selected by if/then");
	check(!strstr(plain, "bounds [0, 0]"), "no 'bounds [0, 0]' on body parameters");
	check(!strstr(plain, ".; "), "no 'doc.; note' punctuation");

	if (sh("python3 -c 'import jsonschema, yaml' > /dev/null 2>&1") != 0) {
		printf("SKIP the editor checks: python3 with jsonschema and PyYAML is not installed "
		       "(scripts/install-deps.sh installs them)\n");
	} else {
		snprintf(cmd, sizeof cmd,
		         "cd '%s' && python3 - <<'EOF'\n"
		         "import json, sys, copy, jsonschema, yaml\n"
		         "v = jsonschema.Draft202012Validator(json.load(open('plain.json')))\n"
		         "base = yaml.safe_load(open('%s/examples/paper_spring.yaml'))\n"
		         "def errs(d): return [(list(e.absolute_path), e.message) for e in v.iter_errors(d)]\n"
		         "bad = 0\n"
		         "def expect(what, ok):\n"
		         "    global bad\n"
		         "    print(('ok   ' if ok else 'FAIL ') + what); bad |= not ok\n"
		         "expect('the example is valid', errs(base) == [])\n"
		         "d = copy.deepcopy(base); d['mechanisms'][0]['stifness'] = d['mechanisms'][0].pop('stiffness')\n"
		         "e = errs(d); print('    ', e)\n"
		         "expect('a misspelt spring key is named', any(\"'stifness' was unexpected\" in m for p, m in e))\n"
		         "expect('... and nothing says not valid under any', not any('not valid under any' in m for p, m in e))\n"
		         "d = copy.deepcopy(base); d['mechanisms'][0]['plugin'] = 'sprng'\n"
		         "e = errs(d); print('    ', e)\n"
		         "expect('an unknown plugin name lists the names', any(\"'sprng' is not one of\" in m and 'spring' in m for p, m in e))\n"
		         "d = copy.deepcopy(base); d['contact'] = {'mode': 'RECORD'}; d['monte_carlo']['sampling'] = 'LHS'\n"
		         "d['bodies'][0]['geometry'][0]['shape'] = 'Tube'\n"
		         "expect('upper-case enumerated values validate', errs(d) == [])\n"
		         "d = copy.deepcopy(base); d['contact'] = {'mode': 'recrod'}\n"
		         "expect('a misspelt enumerated value does not', errs(d) != [])\n"
		         "d = copy.deepcopy(base); d['integrator'] = {'atol': {'position': '1e-6 m', 'rate': 1e-9}}\n"
		         "d['time']['output_windows'] = [{'from': '0.1 s', 'to': '0.2 s', 'step': '1 ms'}]\n"
		         "d['bodies'][1]['initial'].pop('velocity'); d['bodies'][1]['initial']['velocity_B'] = ['1 m/s', 0, 0]\n"
		         "expect('per-state atol, output_windows, velocity_B validate', errs(d) == [])\n"
		         "d['bodies'][1]['initial']['velocity'] = ['1 m/s', 0, 0]\n"
		         "expect('velocity and velocity_B together do not', errs(d) != [])\n"
		         "d = copy.deepcopy(base); d['requirements'] = [{'name': 'tip', 'max_tipoff_rate': '1 deg/s', 'bodyy': 'upper'}]\n"
		         "e = errs(d); print('    ', e)\n"
		         "expect('a misspelt requirement key is named', any(\"'bodyy' was unexpected\" in m for p, m in e))\n"
		         "expect('... and nothing says not valid under any', not any('not valid under any' in m for p, m in e))\n"
		         "d['requirements'] = [{'name': 'clear', 'min_clearance': '5 cm', 'body': 'upper'}]\n"
		         "e = errs(d); print('    ', e)\n"
		         "expect('a key of another kind is named', any(\"'body' was unexpected\" in m for p, m in e))\n"
		         "d['requirements'] = [{'name': 'x', 'min_clearance': '5 cm', 'max_coning': '1 deg'}]\n"
		         "expect('two limit keys do not validate', errs(d) != [])\n"
		         "d['requirements'] = [{'name': 'nc', 'kind': 'No_Contact'}, {'name': 'no_contact'},\n"
		         "    {'name': 'd', 'min_distance': '1 m', 'at': '1 s'}, {'name': 'c', 'max_coning': '2 deg', 'body': 'upper'}]\n"
		         "expect('every requirement kind validates', errs(d) == [])\n"
		         "d['requirements'] = [{'name': 'nothing'}]\n"
		         "expect('a requirement without a limit or kind does not', errs(d) != [])\n"
		         "sys.exit(bad)\n"
		         "EOF",
		         dir, SS_SOURCE_DIR);
		check(sh(cmd) == 0, "editor checks with jsonschema");
	}
	free(plain);
	free(oot);
	free(env);
	printf("%d failure(s)\n", failures);
	return sst_finish(failures);
}
