#!/usr/bin/env bash
# Boundary benchmarks (docs/performance.md, "Boundaries"), one JSON object on stdout:
#  1. adaptive: the demo map at 4x resolution per axis (configs/sweep_demo_4x.json, 161 x 101 =
#     16 261 cells) run adaptively and as the full grid (--no-adaptive): cells simulated (the
#     refinement's, and with the verification sample), the fraction of cells whose outcome equals
#     the full grid's, whether every simulated cell equals the full grid's in every column, and
#     both wall times. Targets: >= 10x fewer simulated cells, >= 99.5 % equal.
#  2. critical: the critical push force per onset phase at phi_c_normal over 0-200 N to 0.25 N
#     (configs/critical_phase.json) with its 8 island probes and with none: runs per point
#     (bisection runs = runs - probe_runs). Target: <= 12 runs per point, probes aside.
#   bench/adaptive_bench.sh [build-dir]      (default build/release; THREADS=2)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build/release}"
reinit="$build/reinit"
threads="${THREADS:-2}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
py=/usr/bin/python3

"$reinit" sweep "$here/configs/sweep_demo_4x.json" -o "$work/adaptive.json" -j "$threads" 2>"$work/adaptive.log"
"$reinit" sweep "$here/configs/sweep_demo_4x.json" --no-adaptive -o "$work/full.json" -j "$threads" 2>"$work/full.log"
"$reinit" critical "$here/configs/critical_phase.json" -o "$work/probes.json" -j "$threads" 2>"$work/probes.log"
$py - "$here/configs/critical_phase.json" "$work/no_probes_config.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
for a in c["axes"]:
    if a.get("critical"):
        a["probes"] = 0
json.dump(c, open(sys.argv[2], "w"), indent=1)
PY
"$reinit" critical "$work/no_probes_config.json" -o "$work/no_probes.json" -j "$threads" 2>"$work/no_probes.log"

$py - "$work" <<'PY'
import json, sys
w = sys.argv[1]
ad, full = json.load(open(f"{w}/adaptive.json")), json.load(open(f"{w}/full.json"))
ra, rf = ad["results"], full["results"]
n = ad["cells"]
equal = sum(ra["outcome"][i] == rf["outcome"][i] for i in range(n))
sim = [i for i in range(n) if ra["simulated"][i]]
columns = [k for k in rf if k in ra]
exact = all(ra[k][i] == rf[k][i] for i in sim for k in columns)
a = ad["adaptive"]
refined = a["simulated"]
out = {"adaptive": {
    "config": "configs/sweep_demo_4x.json", "cells": n, "initial": a["initial"],
    "simulated": refined, "simulated_per_level": a["simulated_per_level"],
    "verified": a["verify"]["cells"], "verify_wrong": a["verify"]["wrong"], "verify_ci95": a["verify"]["ci95"],
    "run_in_all": len(sim), "fewer_than_full": round(n / refined, 2), "fewer_with_verify": round(n / len(sim), 2),
    "equal_cells": equal, "equal_fraction": round(equal / n, 6), "wrong_cells": n - equal,
    "simulated_cells_bit_equal": exact,
    "wall_s_adaptive": ad["run"]["wall_time_s"], "wall_s_full": full["run"]["wall_time_s"],
    "targets_met": n / refined >= 10 and equal / n >= 0.995 and exact}}

def runs(path):
    c = json.load(open(path))
    pts = c["results"]
    r = [p["runs"] for p in pts]
    b = [p["runs"] - p["probe_runs"] for p in pts]
    status = {}
    for p in pts:
        status[p["status"]] = status.get(p["status"], 0) + 1
    return {"points": len(pts), "runs_max": max(r), "runs_mean": round(sum(r) / len(r), 2),
            "bisection_runs_max": max(b), "bisection_runs_mean": round(sum(b) / len(b), 2),
            "islands": sum(len(p.get("islands", [])) for p in pts), "status": status,
            "wall_s": c["run"]["wall_time_s"]}, pts

with_p, pp = runs(f"{w}/probes.json")
without, pn = runs(f"{w}/no_probes.json")
same = all(a.get("fell") == b.get("fell") and a.get("survived") == b.get("survived") for a, b in zip(pp, pn))
out["critical"] = {"config": "configs/critical_phase.json", "tolerance": 0.25, "interval": [0, 200],
                   "with_8_probes": with_p, "without_probes": without,
                   "same_brackets": same, "target_met": with_p["bisection_runs_max"] <= 12 and without["runs_max"] <= 12}
print(json.dumps(out, indent=1))
PY
