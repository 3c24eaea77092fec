#!/usr/bin/env bash
# Install what reinit needs from Debian's archive (skipped when present), configure and build.
#   scripts/setup.sh [build-dir]      (default build/release; REINIT_WERROR=ON: warnings are errors)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build/release}"

packages=(build-essential cmake ninja-build git libeigen3-dev libnlopt-cxx-dev catch2
          nlohmann-json3-dev libcli11-dev libhwy-dev libsleef-dev python3 python3-matplotlib python3-numpy python3-pil time
          pybind11-dev python3-dev python3-pandas python3-xarray python3-tqdm chromium
          libnetcdf-dev python3-netcdf4 pkg-config)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

# REINIT_WERROR=ON (scripts/test.sh sets it when CI=true) makes every warning an error
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DREINIT_WERROR="${REINIT_WERROR:-OFF}" >&2
# two cores: one compile job per core
cmake --build "$build" -j "$(nproc)" >&2
echo "$build"
