#!/usr/bin/env python3
"""The Python package's costs against the executable's (docs/performance.md, "Python"):

1. one 10 s simulate: reinit.simulate's wall time (the whole call: config, run, conversion)
   against the CLI's own run time (its wall_time_s, no process start);
2. 1000 small simulate calls with set= overrides against 1000 CLI invocations (each a process
   that walks to the snapshot again; the package walks to it once), for runs of 0.01 s (the
   cost of a call alone), 1 s and 2 s;
3. a sweep: cells per second of reinit.sweep against `reinit sweep`.

Run from the repository root after scripts/setup.sh:
  PYTHONPATH=build/release/python /usr/bin/python3 bench/python_bench.py [--binary build/release/reinit] [--calls 1000]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", default="build/release/reinit")
    ap.add_argument("--calls", type=int, default=1000, help="small simulate calls each way (default 1000)")
    ap.add_argument("--durations", type=float, nargs="+", default=[0.01, 1.0, 2.0],
                    help="stop.duration of the small calls [s] (default 0.01 1 2)")
    ap.add_argument("--repeat", type=int, default=5, help="repeats of the 10 s run (the median is reported)")
    ap.add_argument("--sweep", default="configs/sweep_demo_4x.json", help="the sweep config (run as a full grid)")
    a = ap.parse_args(argv)
    import reinit

    tmp = tempfile.mkdtemp(prefix="reinit-pybench-")
    out = os.path.join(tmp, "o.json")

    def cli(*args):
        subprocess.run([a.binary, *args], check=True, capture_output=True)

    # 1. a 10 s run, no fall: the steady gait walked for 10 s after its snapshot
    ten = {"stop.duration": 10.0}
    cli_runs, py_runs = [], []
    for _ in range(a.repeat):
        cli("simulate", "configs/steady_walking.json", "--set", "stop.duration=10", "-o", out)
        with open(out) as f:
            cli_runs.append(json.load(f)["wall_time_s"])
        t0 = time.perf_counter()
        reinit.simulate("configs/steady_walking.json", set=ten, reuse_snapshot=False)
        py_runs.append(time.perf_counter() - t0)
    med = lambda v: sorted(v)[len(v) // 2]  # noqa: E731
    c1, p1 = med(cli_runs), med(py_runs)
    print(f"10 s simulate: CLI run {c1 * 1e3:.1f} ms (its wall_time_s), reinit.simulate {p1 * 1e3:.1f} ms "
          f"(the whole call, fresh snapshot): ratio {p1 / c1:.3f} (median of {a.repeat})")

    # 2. many small runs: one push of varying force (configs/one_push.json: onset 0.25 s after
    # the first left BSP), stop.duration D after the start; D = 0.01 s measures the overhead of
    # a call alone, the others add the same simulated seconds to both sides
    n = a.calls
    forces = [40 + 80 * i / max(1, n - 1) for i in range(n)]
    for d in a.durations:
        t0 = time.perf_counter()
        for f in forces:
            cli("simulate", "configs/one_push.json", "--set", f"pushes[0].force={f!r}", "--set", f"stop.duration={d}",
                "--no-bsps", "-o", out)
        t_cli = time.perf_counter() - t0
        t0 = time.perf_counter()
        for f in forces:
            reinit.simulate("configs/one_push.json", set={"pushes[0].force": f, "stop.duration": d}, trajectory=False,
                            bsps=False)
        t_py = time.perf_counter() - t0
        print(f"{n} simulate calls of {d:g} s: CLI {t_cli:.2f} s ({t_cli / n * 1e3:.2f} ms each), reinit.simulate "
              f"{t_py:.2f} s ({t_py / n * 1e3:.2f} ms each): {t_cli / t_py:.1f}x faster")

    # 3. a sweep's rate
    cli("sweep", a.sweep, "--no-adaptive", "-o", out)
    with open(out) as f:
        run = json.load(f)["run"]
    ds = reinit.sweep(a.sweep, full=True, progress=False)
    py_rate = ds.attrs["run_cells_per_s"]
    print(f"sweep {a.sweep} ({run['cells_run']} cells, {run['threads']} threads): CLI {run['cells_per_s']:.0f} cells/s, "
          f"reinit.sweep {py_rate:.0f} cells/s: ratio {py_rate / run['cells_per_s']:.3f}")
    print(f"machine: {os.cpu_count()} cores, SIMD {reinit.simd()}, reinit {reinit.__version__} ({reinit.__commit__})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
