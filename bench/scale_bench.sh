#!/usr/bin/env bash
# Scale benchmark (docs/performance.md, "Maps at scale"): a synthetic sweep of SIDE x SIDE cheap
# cells (a push from t = 0 over force x duration, stop.duration 0.03 s: about 60 RK4 steps a
# cell, every value of every cell different) run in SHARDS shards, then merged, once as JSON
# and once as NetCDF-4. Prints per format: the shards' total write time (sum of run.wall_time_s
# is not it: the time of each shard process from start to exit), their total size, the merged
# map's size, the merge's wall time and peak RSS (GNU time), and the sum of the shards over the
# merged map; then the binary map's size over the JSON's, and all of it as one JSON line.
#   bench/scale_bench.sh [build-dir] [SIDE] [SHARDS]      (default build/release 1000 100)
# 10^6 cells in 100 shards takes about 15 minutes on 2 cores (both formats).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build/release}"
side="${2:-1000}"
shards="${3:-100}"
reinit="$build/reinit"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
command -v /usr/bin/time >/dev/null || { echo "scale_bench: needs GNU time (apt-get install time)" >&2; exit 2; }

/usr/bin/python3 - "$work/scale.json" "$side" <<'PY'
import json, sys
side = int(sys.argv[2])
cfg = {"_comment": "synthetic scale benchmark: cheap cells, every value different",
       "base": {"pushes": [{"force": 0, "duration": 0.02, "onset": {"after": "time", "time": 0.0}}],
                "stop": {"duration": 0.03}},
       "axes": [{"path": "pushes[0].force", "linspace": {"start": 0, "stop": 400, "count": side}},
                {"path": "pushes[0].duration", "linspace": {"start": 0.005, "stop": 0.03, "count": side}}]}
json.dump(cfg, open(sys.argv[1], "w"), indent=1)
PY
cells=$((side * side))
echo "scale benchmark: $cells cells in $shards shards ($(nproc) cores, $("$reinit" --version))"
printf "%-7s %10s %12s %12s %10s %10s %12s\n" format shards_s shards_MB map_MB merge_s merge_MB shards/map
declare -A mapsize
summary="{"
for fmt in json nc; do
  dir="$work/$fmt"
  mkdir -p "$dir"
  t0=$(date +%s.%N)
  # two shard processes at a time, one thread each (the cores of this machine)
  seq 0 $((shards - 1)) | xargs -P "$(nproc)" -I{} "$reinit" sweep "$work/scale.json" --shard "{}/$shards" -j 1 \
      -o "$dir/shard{}.$fmt" 2>/dev/null
  t1=$(date +%s.%N)
  shard_bytes=$(du -cb "$dir"/shard*."$fmt" | tail -1 | cut -f1)
  /usr/bin/time -f "%e %M" -o "$work/time.txt" "$reinit" merge "$dir"/shard*."$fmt" -o "$work/map.$fmt" 2>/dev/null
  read -r merge_s merge_kb < "$work/time.txt"
  map_bytes=$(stat -c %s "$work/map.$fmt")
  mapsize[$fmt]=$map_bytes
  summary+="\"$fmt\": {\"shard_bytes\": $shard_bytes, \"map_bytes\": $map_bytes, \"merge_s\": $merge_s, \"merge_peak_kb\": $merge_kb}, "
  awk -v f="$fmt" -v a="$t0" -v b="$t1" -v sb="$shard_bytes" -v mb="$map_bytes" -v ms="$merge_s" -v mk="$merge_kb" \
      'BEGIN { printf "%-7s %10.1f %12.2f %12.2f %10.2f %10.1f %12.3f\n", f, b - a, sb / 1e6, mb / 1e6, ms, mk / 1024, sb / mb }'
  rm -f "$dir"/shard*
done
# the two maps hold the same cells
"$reinit" convert "$work/map.nc" -o "$work/back.json" 2>/dev/null
/usr/bin/python3 - "$work/map.json" "$work/back.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
same = a["results"] == b["results"] and a["cell_checksums"] == b["cell_checksums"]
print("the NetCDF map's cells equal the JSON map's:", "yes" if same else "NO")
sys.exit(0 if same else 1)
PY
awk -v j="${mapsize[json]}" -v n="${mapsize[nc]}" 'BEGIN { printf "binary map / JSON map: %.3f\n", n / j }'
# one JSON line for scripts/check_docs.py
echo "${summary}\"cells\": $cells, \"shards\": $shards}"
