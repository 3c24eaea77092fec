#!/usr/bin/env bash
# Set up (install, configure, build) and run the built-in demo: a push-magnitude x phi_c
# sweep of the steady gait (configs/sweep_demo.json), ending in a heatmap.
#   scripts/demo.sh [output-dir]     (default out/demo)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$here/out/demo}"
build="$("$here/scripts/setup.sh")"
mkdir -p "$out"
"$build/reinit" sweep "$here/configs/sweep_demo.json" --dry-run
"$build/reinit" sweep "$here/configs/sweep_demo.json" -o "$out/map.json" --csv "$out/map.csv"
/usr/bin/python3 "$here/scripts/plot_heatmap.py" "$out/map.json" -o "$out/heatmap.png"
echo "demo: heatmap $out/heatmap.png (survival map $out/map.json, CSV $out/map.csv)"
