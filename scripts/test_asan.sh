#!/usr/bin/env bash
# The test suite built with AddressSanitizer and UndefinedBehaviorSanitizer (CMake preset
# "asan": Debug with assertions, -O1, into build/asan); run after scripts/test.sh, which installs
# what the build needs. Extra arguments go to ctest, e.g. scripts/test_asan.sh -LE slurm.
# With CI=true in the environment, warnings are errors (REINIT_WERROR).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
werror=OFF
[ "${CI:-}" = true ] && werror=ON
cmake --preset asan -G Ninja -DREINIT_WERROR="$werror" >&2
cmake --build build/asan -j "$(nproc)" >&2
ctest --preset asan -j "$(nproc)" "$@"
