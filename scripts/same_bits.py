#!/usr/bin/env python3
"""Same bits: four outputs of reinit, byte for byte, against a recorded set.

Runs, from the repository root with 2 threads,
  reinit sweep configs/sweep_demo.json                 (the demo map)
  reinit critical configs/critical_phase.json          (a critical curve)
  reinit mfpt configs/mfpt_mild.json                   (an MFPT report)
  reinit snapshot configs/steady_walking.json --stability
and compares each output file's bytes with the recorded one, after masking what is not a
result: the version and commit, the machine's instruction set, and the run's wall time,
rates, memory and thread count. Everything else (every number of every cell, point, record,
multiplier, the config hashes and checksums, the step counts) must be identical.

  scripts/same_bits.py BINARY --write DIR      record the four (masked) outputs in DIR
  scripts/same_bits.py BINARY --compare DIR    exit 1 naming the first differing line

The test same_bits compares the build with tests/data/same_bits/. A change meant to move
numbers (physics, trig, engine) rerecords it with --write and says why in its commit; a
change meant to keep them (a refactor, a move of files) must leave it as it is.
"""

import argparse
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
RUNS = [
    ("demo_map.json", ["sweep", "configs/sweep_demo.json", "-j", "2", "-o"]),
    ("critical_phase.json", ["critical", "configs/critical_phase.json", "-j", "2", "-o"]),
    ("mfpt_mild.json", ["mfpt", "configs/mfpt_mild.json", "-j", "2", "-o"]),
    ("steady_stability.json", ["snapshot", "configs/steady_walking.json", "--stability", "-o"]),
]
MASKED_TEXT = ("reinit_version", "git_commit", "simd")
MASKED_NUMBER = ("wall_time_s", "cells_per_s", "realisations_per_s", "points_per_s", "peak_rss_mb", "threads")


def mask(text):
    for key in MASKED_TEXT:
        text = re.sub(r'("%s":\s*)"[^"]*"' % key, r'\1"*"', text)
    for key in MASKED_NUMBER:
        text = re.sub(r'("%s":\s*)[-+0-9.eE]+' % key, r"\1*", text)
    return text


def run_all(binary, out_dir):
    outputs = {}
    for name, args in RUNS:
        path = os.path.join(out_dir, name)
        subprocess.run([binary] + args + [path], cwd=ROOT, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(path, encoding="utf-8") as f:
            outputs[name] = mask(f.read())
    return outputs


def first_difference(a, b):
    i = next((k for k, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
    line = a.count("\n", 0, i) + 1
    return f"at byte {i} (line {line}): recorded ...{a[max(0, i - 40):i + 40]!r}..., now ...{b[max(0, i - 40):i + 40]!r}..."


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("binary")
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--write", metavar="DIR")
    g.add_argument("--compare", metavar="DIR")
    a = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        outputs = run_all(os.path.abspath(a.binary), tmp)
    if a.write:
        os.makedirs(a.write, exist_ok=True)
        for name, text in outputs.items():
            with open(os.path.join(a.write, name), "w", encoding="utf-8") as f:
                f.write(text)
        print(f"same bits: recorded {len(outputs)} outputs in {a.write}")
        return 0
    bad = 0
    for name, text in outputs.items():
        with open(os.path.join(a.compare, name), encoding="utf-8") as f:
            recorded = f.read()
        if recorded == text:
            print(f"same bits: {name}: identical ({len(text)} bytes)")
        else:
            bad += 1
            print(f"same bits: {name}: differs, {first_difference(recorded, text)}")
    print(f"same bits: {len(outputs) - bad} of {len(outputs)} identical")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
