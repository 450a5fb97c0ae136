#!/bin/sh
# Runs every examples/*.yaml with one stagesep binary and compares history.csv and
# summary.json byte for byte with a reference set of outputs, so a refactoring that must not
# change results can prove it did not. Provenance is left out of the comparison: the
# plugin file paths ("file": ...) and the tool's version string. No wall-time limit (a
# loaded machine must not turn a run into a timeout).
#
#   scripts/compare-examples.sh record  BIN REFDIR    # store the reference outputs
#   scripts/compare-examples.sh compare BIN REFDIR    # run again, compare; exit 1 on a difference
#
# Typical use: record with the build of the commit before a change, compare after it.
set -u
mode=${1:-}; bin=${2:-}; ref=${3:-}
if [ -z "$mode" ] || [ -z "$bin" ] || [ -z "$ref" ]; then
	echo "usage: $0 record|compare BIN REFDIR" >&2
	exit 2
fi
root=$(cd "$(dirname "$0")/.." && pwd)
case $bin in /*) ;; *) bin=$(pwd)/$bin ;; esac
mkdir -p "$ref" || exit 2
case $ref in /*) ;; *) ref=$(pwd)/$ref ;; esac
strip() { grep -v -e '"file": ' -e '"stagesep_version": ' "$1"; }
status=0
work=$ref
[ "$mode" = compare ] && work=$(mktemp -d "${TMPDIR:-/tmp}/stagesep-compare.XXXXXX")
for yaml in "$root"/examples/*.yaml; do
	name=$(basename "$yaml" .yaml)
	out=$work/$name
	rm -rf "$out"
	# run from the project root so the scenario path in summary.json is the same every time
	(cd "$root" && "$bin" run "examples/$name.yaml" -o "$out" --quiet --timeout 100000 >"$work/$name.log" 2>&1)
	rc=$?
	echo "$rc" >"$work/$name.rc"
	if [ "$mode" = compare ]; then
		if [ "$rc" != "$(cat "$ref/$name.rc")" ]; then
			echo "$name: exit status $rc, reference $(cat "$ref/$name.rc")"; status=1; continue
		fi
		for f in history.csv summary.json; do
			[ -f "$ref/$name/$f" ] || [ -f "$out/$f" ] || continue
			if ! strip "$ref/$name/$f" >"$work/a" 2>/dev/null || ! strip "$out/$f" >"$work/b" 2>/dev/null ||
			   ! cmp -s "$work/a" "$work/b"; then
				echo "$name/$f: DIFFERS from $ref/$name/$f"; status=1
			else
				echo "$name/$f: identical"
			fi
		done
	else
		echo "$name: recorded (exit $rc)"
	fi
done
[ "$mode" = compare ] && [ $status = 0 ] && rm -rf "$work"
exit $status
