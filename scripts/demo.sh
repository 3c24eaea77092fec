#!/usr/bin/env bash
# Set up (install, configure, build) and run the built-in demo.
#   scripts/demo.sh [output-dir]     (default out/demo)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$here/out/demo}"
build="$("$here/scripts/setup.sh")"
mkdir -p "$out"
"$build/reinit" simulate "$here/configs/steady_walking.json" -o "$out/steady_walking.json" \
  -t "$out/steady_walking.csv"
echo "demo: summary in $out/steady_walking.json, trajectory in $out/steady_walking.csv"
