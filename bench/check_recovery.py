#!/usr/bin/env python3
"""The CTest checks of bench_recovery: run it, parse the JSON it prints and test one named
expectation on the numbers (not on the printed text).

  bench/check_recovery.py CHECK -- BENCH_RECOVERY ARGS...

CHECK is one of
  near_miss      the one-section rule (k 1, tol 0.3) shows a false recovery within the horizon
                 on every config; the default rule (k 2, tol 0.15) none, within the horizon or later
  check_fails    --check fails (exit status 1) on every config, with a false recovery
  check_passes   --check passes (exit status 0) on every config, without a false recovery

Prints what it found; the exit status is 0 if the expectation holds, 1 if not.
"""

import json
import subprocess
import sys


def rule(cfg, k, tol):
    """The entry of cfg's rules table for "k successive sections within tol"."""
    for r in cfg["rules"]:
        if r["k"] == k and abs(r["tol"] - tol) < 1e-9:
            return r
    raise AssertionError("%s: no rule k=%d tol=%g in the output" % (cfg["config"], k, tol))


def near_miss(cfg):
    one, two = rule(cfg, 1, 0.3), rule(cfg, 2, 0.15)
    return [("k 1 tol 0.3 false_in_horizon > 0", one["false_in_horizon"] > 0),
            ("k 2 tol 0.15 false_in_horizon == 0", two["false_in_horizon"] == 0),
            ("k 2 tol 0.15 false_any_time == 0", two["false_any_time"] == 0)]


def check_fails(cfg):
    c = cfg["check"]
    return [("check.pass is false", c["pass"] is False), ("check.false_any_time > 0", c["false_any_time"] > 0)]


def check_passes(cfg):
    c = cfg["check"]
    return [("check.pass is true", c["pass"] is True), ("check.false_any_time == 0", c["false_any_time"] == 0)]


CHECKS = {"near_miss": (0, near_miss), "check_fails": (1, check_fails), "check_passes": (0, check_passes)}


def main(argv):
    if len(argv) < 3 or argv[0] not in CHECKS or argv[1] != "--":
        print(__doc__, file=sys.stderr)
        return 2
    want_status, expect = CHECKS[argv[0]]
    run = subprocess.run(argv[2:], stdout=subprocess.PIPE, universal_newlines=True)
    ok = run.returncode == want_status
    print("exit status %d (expected %d)" % (run.returncode, want_status))
    try:
        configs = json.loads(run.stdout)
    except ValueError as e:
        print("the output is not JSON: %s\n%s" % (e, run.stdout))
        return 1
    if not configs:
        print("the output holds no config")
        return 1
    for cfg in configs:
        try:
            found = expect(cfg)
        except (KeyError, TypeError, AssertionError) as e:  # a field the check reads is missing
            print("%s: cannot check: %s %s" % (cfg.get("config", "?"), type(e).__name__, e))
            return 1
        for what, holds in found:
            print("%s: %s: %s" % (cfg["config"], what, "yes" if holds else "NO"))
            ok = ok and holds
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
