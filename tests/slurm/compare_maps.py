#!/usr/bin/python3
"""Compare two reinit outputs (survival maps, critical curves, MFPT reports) on everything but
"run", floats bit for bit.

usage: compare_maps.py A.json B.json      exit 0 equal, 1 different, 2 unreadable
"""
import json
import math
import struct
import sys


def bits(x):
    return struct.pack("<d", x)


def diff(a, b, path):
    """First difference between a and b as a string, or None."""
    if isinstance(a, bool) or isinstance(b, bool):
        return None if (type(a) is type(b) and a == b) else f"{path}: {a!r} != {b!r}"
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        if isinstance(a, int) and isinstance(b, int):
            return None if a == b else f"{path}: {a} != {b}"
        fa, fb = float(a), float(b)
        if bits(fa) == bits(fb) or (math.isnan(fa) and math.isnan(fb)):
            # ints and floats of equal value are written alike only when both are floats
            if type(a) is type(b):
                return None
        return f"{path}: {a!r} != {b!r}"
    if type(a) is not type(b):
        return f"{path}: {type(a).__name__} {a!r:.60} != {type(b).__name__} {b!r:.60}"
    if isinstance(a, dict):
        if a.keys() != b.keys():
            return f"{path}: keys {sorted(a.keys() ^ b.keys())} in only one of them"
        for k in a:
            d = diff(a[k], b[k], f"{path}.{k}")
            if d:
                return d
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{path}: length {len(a)} != {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            d = diff(x, y, f"{path}[{i}]")
            if d:
                return d
        return None
    return None if a == b else f"{path}: {a!r} != {b!r}"


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    try:
        maps = [json.load(open(p)) for p in sys.argv[1:]]
    except (OSError, ValueError) as e:
        print(f"compare_maps: cannot read: {e}", file=sys.stderr)
        return 2
    kinds = ("reinit-survival-map", "reinit-critical-curve", "reinit-mfpt")
    for p, m in zip(sys.argv[1:], maps):
        kind = m.get("format", m.get("kind")) if isinstance(m, dict) else None
        if kind not in kinds:
            print(f"compare_maps: {p} is not one of {', '.join(kinds)}", file=sys.stderr)
            return 2
        body = "records" if kind == "reinit-mfpt" else "results"
        if body not in m:
            print(f"compare_maps: {p} has no {body}", file=sys.stderr)
            return 2
    a, b = ({k: v for k, v in m.items() if k != "run"} for m in maps)
    d = diff(a, b, "$")
    if d:
        print(f"compare_maps: DIFFERENT at {d}")
        return 1
    body = a.get("results", a.get("records"))
    n = len(next(iter(body.values()), [])) if isinstance(body, dict) else len(body)
    print(f"compare_maps: equal on everything but \"run\" ({n} cells, points or records)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
