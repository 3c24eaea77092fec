#!/usr/bin/env bash
# Set up (install, configure, build) and run the whole test suite: C++ tests through CTest and
# the plotting scripts' tests. Exit status is non-zero if anything fails.
#   scripts/test.sh [ctest args...]      e.g. scripts/test.sh -L slurm
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$("$here/scripts/setup.sh")"
cd "$build"
ctest --output-on-failure -j "$(nproc)" "$@"
