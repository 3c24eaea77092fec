#!/usr/bin/env bash
# Does each printed reading walk? Runs the default start for 20 s with one reading (or the
# neural time scale) changed at a time and prints a markdown table (docs/model.md quotes it).
#   scripts/readings_table.sh [path/to/reinit] [dt]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
reinit="${1:-$here/build/release/reinit}"
dt="${2:-0.0005}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
row() {  # label, model JSON[, start]
  local start="${3:-\"start\": \"initial\"}"
  printf '{%s, "dt": %s, "stop": {"duration": 20}, "model": %s}\n' "$start" "$dt" "$2" > "$work/c.json"
  if ! "$reinit" simulate "$work/c.json" -o "$work/o.json" --no-bsps 2>/dev/null; then
    echo "| $1 | no steady gait to start from | - | - |"
    return
  fi
  /usr/bin/python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))["result"]
print("| %s | %s | %.2f | %d |" % (sys.argv[2], r["outcome"], r["t_end"], r["steps"]))' "$work/o.json" "$1"
}
echo "| model (dt = $dt) | outcome | time [s] | BSPs |"
echo "|---|---|---|---|"
row "default reading" '{}'
for r in "inertia end" "bvp_slow time_constant" "weight_direction to_from" "passive_knee printed" \
         "limiter_signs printed" "antagonist always" "posture_damping printed" "t_r2_neuron u2" \
         "w_7_12 printed"; do
  set -- $r
  row "readings.$1 = $2" "{\"readings\": {\"$1\": \"$2\"}}"
done
for s in 1.0 1.1 1.2 1.3 1.4; do
  row "neural.time_scale = $s" "{\"neural\": {\"time_scale\": $s}}"
done
# the same time scales reached by continuation from the default gait (10 s ramp), then 20 s
for s in 1.1 1.15 1.2 1.3 1.35 1.4; do
  row "neural.time_scale = $s, continuation start" "{\"neural\": {\"time_scale\": $s}}" \
      '"start": "snapshot", "snapshot": {"continuation": true}'
done
