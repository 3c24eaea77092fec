#!/usr/bin/env python3
"""--dry-run's estimates against the measured wall time (docs/cluster.md, "How good the
estimates are"): for each case, `reinit ... --dry-run` (its central estimate and its bound),
then the run itself, timed as a process (what a cluster books). Prints measured / central and
bound / measured; the target is a central estimate within 1.5x of the measured time, and a
bound at or above it.

Run from the repository root after scripts/setup.sh:
  /usr/bin/python3 bench/dry_run_bench.py [--binary build/release/reinit] [--threads 2] [--repeat 3]
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time

CASES = [
    ("demo map (1066 cells)", ["sweep", "configs/sweep_demo.json"]),
    ("16261-cell map", ["sweep", "configs/sweep_demo_4x.json", "--no-adaptive"]),
    ("adaptive map (16261-cell grid)", ["sweep", "configs/sweep_demo_4x.json"]),
    ("critical curve (20 points)", ["critical", "configs/critical_phase.json"]),
    ("critical bands (17 points)", ["critical", "configs/critical_phi_c_bands.json"]),
    ("mfpt (200 realisations)", ["mfpt", "configs/mfpt_mild.json"]),
]
CENTRAL = re.compile(r"estimated wall time[^:]*: (?:in all )?[^(;]*\(([0-9.eE+-]+) s")
BOUND = re.compile(r"at most[^(]*?\(?([0-9.eE+-]+) s[:)]|in all \(every|at most: level 0 [^,]*, ([0-9hms]+) in all")


def seconds_of(text):
    """'3m05s' / '42s' / '2h10m' as seconds."""
    total = 0.0
    for n, u in re.findall(r"([0-9.]+)([hms])", text):
        total += float(n) * {"h": 3600, "m": 60, "s": 1}[u]
    return total


def estimates(out):
    line = next(ln for ln in out.splitlines() if ln.startswith("estimated wall time"))
    m = CENTRAL.search(line)
    central = float(m.group(1)) if m else float("nan")
    b = re.search(r"at most[^;]*?\(([0-9.eE+-]+) s", line)
    if b:
        bound = float(b.group(1))
    else:  # the adaptive line: "at most: level 0 X, Y in all"
        a = re.search(r"at most: level 0 [^,]*, ([0-9hms.]+) in all", line)
        bound = seconds_of(a.group(1)) if a else float("nan")
    return central, bound


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", default="build/release/reinit")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=3, help="runs per case (the median is reported)")
    a = ap.parse_args(argv)
    tmp = tempfile.mkdtemp(prefix="reinit-drybench-")
    print(f"{'case':34s} {'central':>9s} {'measured':>9s} {'bound':>9s}  measured/central  bound/measured")
    worst = 1.0
    for name, args in CASES:
        dry = subprocess.run([a.binary, *args, "--dry-run", "-j", str(a.threads)], capture_output=True, text=True,
                             check=True)
        central, bound = estimates(dry.stdout)
        walls = []
        for i in range(a.repeat):
            out = os.path.join(tmp, f"out{i}.json")
            t0 = time.perf_counter()
            subprocess.run([a.binary, *args, "-o", out, "-j", str(a.threads)], capture_output=True, check=True)
            walls.append(time.perf_counter() - t0)
            os.remove(out)
        wall = sorted(walls)[len(walls) // 2]
        ratio = wall / central
        worst = max(worst, ratio, 1 / ratio)
        print(f"{name:34s} {central:8.3f}s {wall:8.3f}s {bound:8.2f}s  {ratio:16.2f}  {bound / wall:14.1f}")
    print(f"worst factor between central estimate and measured: {worst:.2f} (target 1.5)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
