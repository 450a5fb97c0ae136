#!/bin/sh
# Installs the Debian 12 packages stagesep needs, only those that are missing.
# As root it runs apt-get; otherwise it prints the exact command to run.
# Usage: scripts/install-deps.sh
#
# Every tool the scripts and tests use: cmake (and ctest), gcc, make, pkg-config (the
# install test), the libraries, gnuplot (plot), python3 with jsonschema and yaml (the schema
# tests check the examples against schemas/scenario.schema.json; without them those checks
# are reported skipped), OpenMPI (libopenmpi-dev, openmpi-bin: campaigns over MPI ranks, and
# their tests; without it the build leaves the MPI driver out and those tests are skipped),
# clang with its libFuzzer runtime (the fuzz tests, tests/fuzz: libclang-rt-14-dev holds
# libclang_rt.fuzzer and the sanitizer runtimes; clang only recommends it, and
# recommendations are not installed here, so it is named; without it the fuzz tests are
# reported skipped), GSL (libgsl-dev: the Sobol' sequence of mc --sampling sobol; without it
# that design uses Latin hypercube base samples). The scripts use only POSIX sh, coreutils (nproc, dirname, id), grep and
# dpkg-query, all in every Debian base system; none uses git.
set -eu
pkgs="cmake gcc make pkg-config libode-dev libccd-dev libfyaml-dev libudunits2-dev \
librandom123-dev libcmocka-dev gnuplot-nox zlib1g-dev python3 python3-jsonschema python3-yaml \
libopenmpi-dev openmpi-bin clang libclang-rt-14-dev libgsl-dev"
missing=""
for p in $pkgs; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done
if [ -z "$missing" ]; then
  echo "install-deps: all packages present"
  exit 0
fi
echo "install-deps: missing:$missing"
if [ "$(id -u)" -eq 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends $missing
else
  echo "install-deps: not root; run:" >&2
  echo "  sudo apt-get install -y --no-install-recommends$missing" >&2
  exit 1
fi
