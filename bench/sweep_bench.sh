#!/usr/bin/env bash
# Sweep benchmarks (docs/sweep.md quotes their output):
#  1. cells/s of the demo sweep with 1 and 2 threads (scaling efficiency);
#  2. the same sweep the naive way (each cell from the start state over a fixed horizon, no
#     early exit, no shared prefix) against snapshot start + early exit + shared run prefixes,
#     and each lever alone;
#  3. the fast sweep with the default recovery tolerance 0.15 and with 0.3 instead of the demo's
#     0.5 (checked on the demo's grid: CTest demo_early_exit_check);
#  4. peak memory of a 200 x 200 sweep against a 20 x 20 one (short cells).
#   bench/sweep_bench.sh [build-dir]      (default build/release; REPEAT=3 runs per timing)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build/release}"
reinit="$build/reinit"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
py=/usr/bin/python3

# variants of the demo config
$py - "$here/configs/sweep_demo.json" "$work" <<'PY'
import json, sys, copy
demo = json.load(open(sys.argv[1])); out = sys.argv[2]
def save(name, cfg): json.dump(cfg, open(f"{out}/{name}.json", "w"), indent=1)
save("fast", demo)
# the snapshot is the state after the 20th left BSP (index 19) from the start state, so the
# demo's push after left BSP k of the steady gait is the push after left BSP 20 + k from it
k = demo["base"]["pushes"][0]["onset"]["index"]
full = demo["base"]["stop"]["duration"]  # the fixed horizon: the base scenario's duration
def naive_like(start_initial, early):
    c = copy.deepcopy(demo)
    if start_initial:
        c["base"]["start"] = "initial"
        c["base"]["pushes"][0]["onset"]["index"] = 20 + k
        c["base"]["stop"]["duration"] = full + 20.6  # 20 strides of 1.0315 s, then the same
    if not early:  # no early exit: no stop at a fall, at recovery or at the horizon
        c["base"]["stop"]["stop_on_fall"] = False
        c["horizon"] = -1  # walking = surviving the whole duration
        c["early_exit"] = False
    return c
save("naive", naive_like(True, False))
save("snapshot_only", naive_like(False, False))
save("early_exit_only", naive_like(True, True))
# other recovery tolerances than the demo's 0.5: the default 0.15 (safe in every sweep studied,
# slower) and 0.3 (docs/performance.md, bench/bench_recovery.cpp)
for tol in (0.15, 0.3):
    c = copy.deepcopy(demo)
    c["base"]["stop"]["recovery_tolerance"] = tol
    save(f"fast_tol{tol}", c)
for n, name in ((20, "mem20"), (200, "mem200")):
    m = copy.deepcopy(demo)
    m["base"]["pushes"][0]["onset"] = {"after": "left_bsp", "index": 0, "delay": 0.0}
    m["base"]["stop"]["duration"] = 1.0
    m["axes"][0]["linspace"]["count"] = n
    m["axes"][1]["linspace"]["count"] = n
    m["horizon"] = 0
    save(name, m)
PY

repeat="${REPEAT:-3}"  # timings on a shared 2-core machine vary by 10-25 %: keep the fastest of REPEAT

run() {  # name threads [extra sweep flags] -> the fastest of $repeat runs: wall time and cells/s
  local name=$1 threads=$2 label=$1 reps=$repeat
  shift 2
  [ $# -gt 0 ] && label="$name $*"
  local out="$work/${label// /_}.$threads"  # e.g. naive_--no-prefix.2
  [ "$name" = mem200 ] && reps=1  # the memory figure, not a timing
  for ((i = 0; i < reps; i++)); do
    /usr/bin/time -f "%M" -o "$out.rss.$i" \
      "$reinit" sweep "$work/$name.json" -o "$out.map.json.$i" -j "$threads" "$@" 2>/dev/null
  done
  $py - "$out" "$reps" "$label" "$threads" <<'PY'
import json, sys
base, reps = sys.argv[1], int(sys.argv[2])
maps = [json.load(open(f"{base}.map.json.{i}")) for i in range(reps)]
rss = max(int(open(f"{base}.rss.{i}").read().split()[-1]) for i in range(reps)) / 1024
walls = [m["run"]["wall_time_s"] for m in maps]
best = maps[walls.index(min(walls))]
r = best["run"]
print(json.dumps({"sweep": sys.argv[3], "threads": int(sys.argv[4]), "cells": best["cells"],
                  "wall_time_s": round(r["wall_time_s"], 3), "cells_per_s": round(r["cells_per_s"], 1),
                  "wall_time_s_all": [round(w, 2) for w in walls], "rk4_steps": r["rk4_steps"],
                  "peak_rss_mb": round(rss, 1)}))
PY
}

echo "# machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'), reinit $("$reinit" --version)"
# naive: no lever at all; then each lever alone (snapshot start, early exit, shared run
# prefixes), then all three (fast)
run naive 2 --no-prefix
run snapshot_only 2 --no-prefix
run early_exit_only 2 --no-prefix
run naive 2
run fast 1
run fast 2
run fast_tol0.15 2
run fast_tol0.3 2
# the engines: the fast sweep with the scalar engine (one walker at a time; every run above
# uses the default batch engine, walkers in SIMD lanes) and the batch engine on AVX2 (4 lanes)
run fast 1 --engine scalar
run fast 2 --engine scalar
run fast 2 --simd AVX2
run mem20 2
run mem200 2
# the naive and the fast sweep must agree on the outcome of every cell they share a meaning for
$py - "$work" <<'PY'
import json, sys
load = lambda tag: json.load(open(f"{sys.argv[1]}/{tag}.2.map.json.0"))["results"]["outcome"]
b = load("naive_--no-prefix")
for tag in ("fast", "fast_tol0.15"):
    a = load(tag)
    differ = [i for i, (x, y) in enumerate(zip(a, b)) if x != y]
    print(json.dumps({"outcome_agreement_vs_naive": tag, "cells": len(a), "same": len(a) - len(differ), "differ": differ}))
PY
# the batch engine against the scalar one: the same map bit for bit, and the speed-up
$py - "$work" "$repeat" <<'PY'
import json, sys
w, reps = sys.argv[1], int(sys.argv[2])
def maps(tag, t):
    return [json.load(open(f"{w}/{tag}.{t}.map.json.{i}")) for i in range(reps)]
for t in (1, 2):
    b, s = maps("fast", t), maps("fast_--engine_scalar", t)
    bw, sw = min(m["run"]["wall_time_s"] for m in b), min(m["run"]["wall_time_s"] for m in s)
    print(json.dumps({"batch_vs_scalar_engine": "fast", "threads": t, "same_results": b[0]["results"] == s[0]["results"],
                      "speedup_wall": round(sw / bw, 2), "simd": b[0]["run"].get("simd")}))
PY
# the speed-up two ways: wall time (fastest runs, 2 threads) and work (RK4 steps integrated,
# deterministic: the same on any machine and thread count)
$py - "$work" "$repeat" <<'PY'
import json, sys
w, reps = sys.argv[1], int(sys.argv[2])
def best(tag):
    runs = [json.load(open(f"{w}/{tag}.2.map.json.{i}"))["run"] for i in range(reps)]
    return min(r["wall_time_s"] for r in runs), runs[0]["rk4_steps"]
nw, ns = best("naive_--no-prefix")
out = {}
for tag in ("snapshot_only_--no-prefix", "early_exit_only_--no-prefix", "naive", "fast", "fast_tol0.15", "fast_tol0.3"):
    fw, fs = best(tag)
    out[tag] = {"speedup_wall": round(nw / fw, 2), "speedup_work": round(ns / fs, 2)}
print(json.dumps({"speedup_vs_naive_--no-prefix": out}))
PY
