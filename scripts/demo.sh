#!/usr/bin/env bash
# Set up (install, configure, build) and run the built-in demo: a push-magnitude x phi_c
# sweep of the steady gait (configs/sweep_demo.json), ending in a heatmap and a report page.
#   scripts/demo.sh [output-dir]     (default out/demo)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$here/out/demo}"
build="$("$here/scripts/setup.sh")"
mkdir -p "$out"
# the dry run's estimate is kept for the report, which sets the wall time beside it
"$build/reinit" sweep "$here/configs/sweep_demo.json" --dry-run | tee "$out/dry_run.txt"
"$build/reinit" sweep "$here/configs/sweep_demo.json" -o "$out/map.json" --csv "$out/map.csv"
/usr/bin/python3 "$here/scripts/plot_heatmap.py" "$out/map.json" -o "$out/heatmap.png"
"$build/reinit" report "$out/map.json" --estimate "$out/dry_run.txt" -o "$out/report.html"
echo "demo: heatmap $out/heatmap.png, report page $out/report.html (survival map $out/map.json, CSV $out/map.csv)"
