#!/usr/bin/env bash
# Set up (install, configure, build) and run the whole test suite: C++ tests through CTest and
# the plotting scripts' tests. Exit status is non-zero if anything fails. With CI=true in the
# environment, warnings are errors (REINIT_WERROR).
#   scripts/test.sh [ctest args...]      e.g. scripts/test.sh -L slurm
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# CI builds with -Werror
werror=OFF
[ "${CI:-}" = true ] && werror=ON
build="$(REINIT_WERROR=$werror "$here/scripts/setup.sh")"
cd "$build"
ctest --output-on-failure -j "$(nproc)" "$@"
