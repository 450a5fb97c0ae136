#!/bin/sh
# Builds stagesep and runs the paper's spring separation (examples/paper_spring.yaml),
# printing a short summary. Results go to out/paper_spring/.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/build.sh"
build=${BUILD_DIR:-$here/build}
"$build/bin/stagesep" run "$here/examples/paper_spring.yaml" -o "$here/out/paper_spring"
