"""The Python package (python/reinit) against the reinit executable: the same numbers bit for
bit, the same validation, and the behaviour of a Python library (GIL, Ctrl-C, progress,
errors that never crash the interpreter). Run by CTest's python_package test:
  PYTHONPATH=build/release/python REINIT_BINARY=build/release/reinit REINIT_SOURCE_DIR=. \
    /usr/bin/python3 -m unittest discover -s tests/python_package -v
"""

import json
import math
import os
import random
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import numpy as np

import reinit

SOURCE_DIR = os.environ.get("REINIT_SOURCE_DIR") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY = os.environ.get("REINIT_BINARY") or os.path.join(SOURCE_DIR, "build", "release", "reinit")
CONFIGS = os.path.join(SOURCE_DIR, "configs")
PYTHON = sys.executable


def cfg(name):
    return os.path.join(CONFIGS, name)


def cli(*args, check=True):
    p = subprocess.run([BINARY, *args], capture_output=True, text=True, timeout=600)
    if check and p.returncode != 0:
        raise AssertionError(f"reinit {' '.join(args)}: exit {p.returncode}\n{p.stderr}")
    return p


# what differs between two runs of one config by construction: wall times, rates, memory, the
# config file's name (a dict has none)
def volatile(key):
    return key in VOLATILE or key.endswith("wall_time_s")


VOLATILE = {"wall_time_s", "cells_per_s", "realisations_per_s", "peak_rss_mb", "config_file", "points_per_s",
            "runs_per_s", "calibration_s"}


def strip(doc):
    if isinstance(doc, dict):
        return {k: strip(v) for k, v in doc.items() if not volatile(k)}
    if isinstance(doc, list):
        return [strip(v) for v in doc]
    return doc


def same_numbers(test, a, b, where="doc"):
    """Every value equal, floats bit for bit (NaN never occurs in JSON)."""
    if isinstance(a, dict):
        test.assertEqual(sorted(a), sorted(b), where)
        for k in a:
            same_numbers(test, a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list):
        test.assertEqual(len(a), len(b), where)
        for i, (x, y) in enumerate(zip(a, b)):
            same_numbers(test, x, y, f"{where}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        test.assertEqual(float(a).hex(), float(b).hex(), where)
    else:
        test.assertEqual(a, b, where)


def read_json(path):
    with open(path) as f:
        return json.load(f)


class Tmp(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="reinit-pkg-")
        self.tmp = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def path(self, name):
        return os.path.join(self.tmp, name)


SMALL_CRITICAL = {"axes[0].linspace.count": 3, "axes[1].tolerance": 2.0}
SMALL_MFPT = {"realisations": 24}


class Build(unittest.TestCase):
    def test_version_and_commit_are_the_clis(self):
        out = cli("--version").stdout.strip()  # "0.1.0 (commit), SIMD AVX3"
        self.assertTrue(out.startswith(f"{reinit.__version__} ({reinit.__commit__})"), out)
        self.assertIn(reinit.simd(), out)

    def test_help_is_useful(self):
        for fn in (reinit.sweep, reinit.simulate, reinit.critical, reinit.mfpt, reinit.optimize, reinit.branch,
                   reinit.policy_fit, reinit.load, reinit.snapshot, reinit.defaults, reinit.describe):
            self.assertGreater(len(fn.__doc__ or ""), 60, fn.__name__)
            self.assertIn("return", fn.__annotations__, fn.__name__)


class SameBits(Tmp):
    """The package and the CLI on the same configs: every number equal."""

    def test_demo_sweep(self):
        cli("sweep", cfg("sweep_demo.json"), "-o", self.path("m.json"), "-j", "2")
        want = read_json(self.path("m.json"))
        ds = reinit.sweep(cfg("sweep_demo.json"), threads=2, progress=False)
        got = json.loads(ds.attrs["reinit_document"])
        same_numbers(self, strip(want), strip(got))
        # the Dataset holds the same numbers where the map's flat index says
        shape = want["shape"]
        dist = np.array([np.nan if v is None else v for v in want["results"]["distance"]]).reshape(shape)
        np.testing.assert_array_equal(ds.distance.values, dist)
        names = [a["name"] for a in want["axes"]]
        self.assertEqual(list(ds.outcome.dims), names)
        for a in want["axes"]:
            np.testing.assert_array_equal(ds[a["name"]].values, np.array(a["values"]))
            self.assertEqual(ds[a["name"]].attrs["units"], a["unit"])
        labels = reinit.outcome_labels(ds.outcome).reshape(-1)
        self.assertEqual(list(labels), want["results"]["outcome"])

    def test_critical_curve(self):
        sets = [f"--set={k}={v}" for k, v in SMALL_CRITICAL.items()]
        cli("critical", cfg("critical_phase.json"), "-o", self.path("c.json"), *sets)
        want = read_json(self.path("c.json"))
        df = reinit.critical(cfg("critical_phase.json"), set=SMALL_CRITICAL, progress=False)
        same_numbers(self, strip(want), strip(df.document))
        self.assertEqual(len(df), 3)
        self.assertEqual(list(df["survived"]), [r["survived"] for r in want["results"]])

    def test_shock(self):
        small = {"directions": 6, "refine.best": 1, "refine.maxeval": 3, "radius.probes": 5}
        sets = [f"--set={k}={v}" for k, v in small.items()]
        cli("shock", cfg("shock_hip_velocity.json"), "-o", self.path("s.json"), *sets)
        want = read_json(self.path("s.json"))
        df = reinit.shock(cfg("shock_hip_velocity.json"), set=small, progress=False)
        same_numbers(self, strip(want), strip(df.document))
        self.assertEqual(len(df), 6)
        self.assertEqual(list(df["radius"]), [d["radius"] for d in want["directions"]])
        self.assertEqual(list(df["xd1"]), [d["direction"][0] for d in want["directions"]])
        self.assertEqual(df["radius"].min(), want["minimal"]["radius"])

    def test_critical_dt_check(self):
        sets = [f"--set={k}={v}" for k, v in SMALL_CRITICAL.items()]
        cli("critical", cfg("critical_phase.json"), "--dt-check", "-o", self.path("cd.json"), *sets)
        want = read_json(self.path("cd.json"))
        df = reinit.critical(cfg("critical_phase.json"), set=SMALL_CRITICAL, dt_check=True, progress=False)
        same_numbers(self, strip(want), strip(df.document))
        self.assertEqual(list(df["shift_dt2"]), [q["shift"] for q in want["numerical"]["points"]])
        with self.assertRaises(reinit.ConfigError):
            reinit.snapshot(cfg("steady_walking.json"), dt_check=True)

    def test_mfpt(self):
        cli("mfpt", cfg("mfpt_mild.json"), "-o", self.path("r.json"), "--set", "realisations=24")
        want = read_json(self.path("r.json"))
        r = reinit.mfpt(cfg("mfpt_mild.json"), set=SMALL_MFPT, progress=False)
        same_numbers(self, strip(want), strip(r.report))
        self.assertEqual(r.estimate, want["mfpt_steps"]["estimate"])
        self.assertEqual(list(r.records["steps"]), [x["steps"] for x in want["records"]])
        self.assertEqual(list(r.km["s"]), want["survival"]["s"])

    def test_simulate_and_its_trajectory(self):
        cli("simulate", cfg("one_push.json"), "-o", self.path("s.json"), "-t", self.path("t.json"))
        want = read_json(self.path("s.json"))
        traj = read_json(self.path("t.json"))
        r = reinit.simulate(cfg("one_push.json"))
        same_numbers(self, strip(want), strip(r.summary))
        cols = traj["columns"] if isinstance(traj, dict) else None
        self.assertEqual(cols, r.columns)
        rows = np.array(traj["rows"], dtype=float)
        self.assertEqual(rows.shape, r.data.shape)
        self.assertTrue((rows == r.data).all(), "trajectory differs from the CLI's")
        # the columns are views of the one array, not copies
        self.assertTrue(np.shares_memory(r.trajectory["t"], r.data))

    def test_snapshot_reuse_gives_the_same_bits(self):
        fresh = reinit.simulate(cfg("one_push.json"), set={"pushes[0].force": 70}, reuse_snapshot=False)
        reinit.simulate(cfg("one_push.json"))  # the gait's snapshot kept
        reused = reinit.simulate(cfg("one_push.json"), set={"pushes[0].force": 70})
        same_numbers(self, strip(fresh.summary), strip(reused.summary))
        self.assertTrue((fresh.data == reused.data).all())

    def test_two_threads_equal_one(self):
        one = reinit.sweep(cfg("sweep_demo.json"), threads=1, progress=False)
        two = reinit.sweep(cfg("sweep_demo.json"), threads=2, progress=False, engine="scalar")
        for v in ("outcome", "distance", "bsps_survived", "time_to_fall"):
            np.testing.assert_array_equal(one[v].values, two[v].values, v)


class Overrides(Tmp):
    def test_set_is_validated_like_the_cli(self):
        cases = [({"pushes[0].force": "x"}, "pushes[0].force=\"x\""),
                 ({"pushes[0].forse": 1}, "pushes[0].forse=1"),
                 ({"pushes[3].force": 1}, "pushes[3].force=1"),
                 ({"stop.duration": -1}, "stop.duration=-1"),
                 ({"dt": 1.0}, "dt=1.0")]
        for sets, arg in cases:
            p = cli("simulate", cfg("one_push.json"), "--set", arg, "-o", self.path("x.json"), check=False)
            self.assertEqual(p.returncode, 2, arg)
            with self.assertRaises(reinit.ConfigError) as e:
                reinit.simulate(cfg("one_push.json"), set=sets)
            self.assertIsInstance(e.exception, ValueError)
            cli_msg = p.stderr.strip().splitlines()[-1].replace("reinit: error: ", "").replace("--set ", "set ")
            self.assertEqual(str(e.exception), cli_msg, arg)

    def test_set_reaches_the_run(self):
        base = reinit.simulate(cfg("one_push.json"), trajectory=False)
        harder = reinit.simulate(cfg("one_push.json"), set={"pushes[0].force": 300}, trajectory=False)
        self.assertEqual(harder.summary["config"]["pushes"][0]["force"], 300)
        self.assertNotEqual(base.result["distance"], harder.result["distance"])
        # a sweep config: a scenario field without "base." goes into base
        c = reinit.config(cfg("sweep_demo.json"), set={"pushes[0].duration": 0.2, "horizon": 5})
        self.assertEqual(c["base"]["pushes"][0]["duration"], 0.2)
        self.assertEqual(c["horizon"], 5)

    def test_a_dict_config_equals_its_file(self):
        d = read_json(cfg("one_push.json"))
        a = reinit.simulate(d, trajectory=False)
        b = reinit.simulate(cfg("one_push.json"), trajectory=False)
        same_numbers(self, strip(a.summary), strip(b.summary))


class Robustness(unittest.TestCase):
    """Random and hostile dicts through the dict -> config path: a ConfigError or TypeError
    (or a run), never a crash of the interpreter."""

    def random_value(self, rng, depth):
        kind = rng.randrange(12 if depth < 6 else 7)
        if kind == 0:
            return None
        if kind == 1:
            return rng.choice([True, False])
        if kind == 2:
            return rng.choice([0, -1, 1, 2 ** 63, -2 ** 70, 10 ** 30, 7])
        if kind == 3:
            return rng.choice([0.5, -1e308, 1e308, float("nan"), float("inf"), -0.0, 1e-320])
        if kind == 4:
            return rng.choice(["", "walking", "\x00", "x" * 10000, "é", "linear", "snapshot"])
        if kind == 5:
            return np.float64(rng.random())
        if kind == 6:
            return rng.choice([object(), b"bytes", 1j, np.int64(3), np.bool_(True)])
        if kind in (7, 8):
            return [self.random_value(rng, depth + 1) for _ in range(rng.randrange(4))]
        keys = ["model", "pushes", "force", "dt", "stop", "duration", "start", "phi_c_policy", "kind", "axes",
                "onset", "phase", "snapshot", "file", "values", 3, None, "", "base"]
        return {rng.choice(keys): self.random_value(rng, depth + 1) for _ in range(rng.randrange(5))}

    def test_random_dicts_never_crash(self):
        rng = random.Random(20261222)
        outcomes = {"ok": 0, "ConfigError": 0, "TypeError": 0}
        for i in range(600):
            d = self.random_value(rng, 0)
            if not isinstance(d, dict):
                d = {"pushes": d}
            try:
                reinit.scenario(d)
                outcomes["ok"] += 1
            except reinit.ConfigError as e:
                self.assertTrue(str(e), d)
                outcomes["ConfigError"] += 1
            except TypeError:
                outcomes["TypeError"] += 1
        self.assertGreater(outcomes["ConfigError"], 100, outcomes)

    def test_hostile_dicts(self):
        deep = {}
        at = deep
        for _ in range(100000):
            at["model"] = {}
            at = at["model"]
        cyclic = []
        cyclic.append(cyclic)
        cases = [deep, {"pushes": cyclic}, {"dt": float("nan")}, {"dt": 10 ** 400}, {1: 2},
                 {"pushes": [{"force": 1e308, "duration": 1e-300}]}, {"stop": {"horizon": "1"}},
                 {"snapshot": {"file": "/nonexistent/x.json"}}]
        for c in cases:
            with self.assertRaises((reinit.ConfigError, OSError, RuntimeError)):
                reinit.simulate(c, set={"stop.duration": 0.5}, trajectory=False)
        for bad_set in ({"": 1}, {"a..b": 1}, {"pushes[x]": 1}, {"[0]": 1}, {3: 1}, {"dt": object()}):
            with self.assertRaises((reinit.ConfigError, TypeError)):
                reinit.simulate(cfg("one_push.json"), set=bad_set)
        with self.assertRaises(TypeError):
            reinit.simulate(42)


class PythonLibrary(Tmp):
    def test_the_gil_is_released(self):
        ticks = 0
        done = threading.Event()

        def run():
            reinit.sweep(cfg("sweep_demo.json"), threads=1, progress=False, set={"axes[0].linspace.count": 20})
            done.set()

        t = threading.Thread(target=run)
        t0 = time.perf_counter()
        t.start()
        while not done.is_set():
            ticks += 1
        t.join()
        wall = time.perf_counter() - t0
        # a held GIL would let this loop run only between Python bytecodes of the other thread
        self.assertGreater(wall, 0.05)
        self.assertGreater(ticks / wall, 1e5, f"{ticks} ticks in {wall:.2f} s")

    def test_progress_callback(self):
        seen = []
        reinit.sweep(cfg("sweep_demo.json"), progress=lambda d, t: seen.append((d, t)))
        self.assertTrue(seen)
        self.assertEqual(seen[-1], (1066, 1066))
        self.assertEqual([d for d, _ in seen], sorted(d for d, _ in seen))

    def test_a_raising_callback_stops_the_run(self):
        class Stop(Exception):
            pass

        def cb(d, t):
            raise Stop()

        t0 = time.perf_counter()
        with self.assertRaises(Stop):
            reinit.sweep(cfg("sweep_demo_4x.json"), full=True, progress=cb, threads=1)
        self.assertLess(time.perf_counter() - t0, 10)

    def test_ctrl_c_raises_keyboard_interrupt_and_keeps_the_journal(self):
        journal = self.path("map.journal")
        script = (
            "import sys, reinit\n"
            "try:\n"
            f"    reinit.sweep({cfg('sweep_demo_4x.json')!r}, full=True, journal={journal!r}, threads=1,\n"
            "                 progress=lambda d, t: d >= 200 and print('started', flush=True))\n"
            "except KeyboardInterrupt as e:\n"
            "    print('KeyboardInterrupt', e, flush=True)\n"
            "    sys.exit(7)\n")
        p = subprocess.Popen([PYTHON, "-c", script], stdout=subprocess.PIPE, text=True, env=os.environ.copy())
        line = p.stdout.readline()
        self.assertEqual(line.strip(), "started")
        t0 = time.perf_counter()
        p.send_signal(signal.SIGINT)
        out, _ = p.communicate(timeout=30)
        waited = time.perf_counter() - t0
        self.assertEqual(p.returncode, 7, out)
        self.assertIn("journal", out)
        self.assertLess(waited, 3.0)
        with open(journal) as f:
            kept = [ln for ln in f.read().split("\n")[1:] if ln.strip()]
        self.assertGreater(len(kept), 100)
        # a second call resumes from it and gives the uninterrupted map
        ds = reinit.sweep(cfg("sweep_demo_4x.json"), full=True, journal=journal, progress=False)
        self.assertGreater(ds.attrs["run_cells_resumed"], 100)
        whole = reinit.sweep(cfg("sweep_demo_4x.json"), full=True, progress=False)
        np.testing.assert_array_equal(ds.outcome.values, whole.outcome.values)
        np.testing.assert_array_equal(ds.distance.values, whole.distance.values)


class Load(Tmp):
    def test_load_returns_what_the_call_returns(self):
        cli("sweep", cfg("sweep_demo.json"), "-o", self.path("m.json"), "--csv", self.path("m.csv"))
        ds = reinit.load(self.path("m.json"))
        call = reinit.sweep(cfg("sweep_demo.json"), progress=False)
        np.testing.assert_array_equal(ds.outcome.values, call.outcome.values)
        self.assertEqual(list(ds.dims), list(call.dims))
        csv = reinit.load(self.path("m.csv"))
        self.assertEqual(len(csv), 1066)
        # shards: each one's cells where the whole map has them, the rest missing
        for i in range(2):
            cli("sweep", cfg("sweep_demo.json"), "--shard", f"{i}/2", "-o", self.path(f"s{i}.json"))
        s0, s1 = reinit.load(self.path("s0.json")), reinit.load(self.path("s1.json"))
        self.assertEqual(int(s0.in_shard.sum() + s1.in_shard.sum()), 1066)
        both = np.where(s0.in_shard.values, s0.outcome.values, s1.outcome.values)
        np.testing.assert_array_equal(both, call.outcome.values)
        self.assertTrue((s0.outcome.values[~s0.in_shard.values] == -1).all())

        sets = [f"--set={k}={v}" for k, v in SMALL_CRITICAL.items()]
        cli("critical", cfg("critical_phase.json"), "-o", self.path("c.json"), *sets)
        c = reinit.load(self.path("c.json"))
        self.assertEqual(list(c["survived"]),
                         list(reinit.critical(cfg("critical_phase.json"), set=SMALL_CRITICAL, progress=False)["survived"]))
        cli("mfpt", cfg("mfpt_mild.json"), "-o", self.path("r.json"), "--set", "realisations=24")
        self.assertEqual(reinit.load(self.path("r.json")).estimate, reinit.mfpt(cfg("mfpt_mild.json"), set=SMALL_MFPT,
                                                                               progress=False).estimate)

    def test_a_netcdf_map_loads_as_its_json_twin(self):
        # reinit sweep -o *.nc and the JSON map: one Dataset; xarray opens the file by itself too
        cli("sweep", cfg("sweep_demo.json"), "-o", self.path("m.json"))
        cli("sweep", cfg("sweep_demo.json"), "-o", self.path("m.nc"))
        a, b = reinit.load(self.path("m.json")), reinit.load(self.path("m.nc"))
        self.assertEqual(list(a.dims), list(b.dims))
        for name in a.data_vars:
            np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=name)
        import xarray as xr
        with xr.open_dataset(self.path("m.nc")) as raw:
            np.testing.assert_array_equal(raw.outcome.values, a.outcome.values)
            np.testing.assert_array_equal(raw["push force"].values, a["push force"].values)
            np.testing.assert_array_equal(raw.distance.values, a.distance.values)
            self.assertEqual(json.loads(raw.attrs["reinit_header"])["config_hash"], a.attrs["config_hash"])
        # a shard of each format, and policy fit from the binary map
        cli("sweep", cfg("sweep_demo.json"), "--shard", "1/2", "-o", self.path("s1.nc"))
        cli("sweep", cfg("sweep_demo.json"), "--shard", "1/2", "-o", self.path("s1.json"))
        np.testing.assert_array_equal(reinit.load(self.path("s1.nc")).outcome.values,
                                      reinit.load(self.path("s1.json")).outcome.values)
        fit_nc, fit_json = reinit.policy_fit(self.path("m.nc")), reinit.policy_fit(self.path("m.json"))
        self.assertEqual((fit_nc["impulse"], fit_nc["phi_c"]), (fit_json["impulse"], fit_json["phi_c"]))

    def test_cell_index_matches_the_cli(self):
        ds = reinit.sweep(cfg("sweep_demo.json"), progress=False)
        sel = {"push force": 120.0, "phi_c of the first BSP after the push": -0.22}
        k = int(ds.cell.sel(sel).item())
        p = cli("sweep", cfg("sweep_demo.json"), "--cell", "push force=120,phi_c of the first BSP after the push=-0.22")
        self.assertIn(f"is cell {k}", p.stderr)
        by_index = cli("sweep", cfg("sweep_demo.json"), "--cell", str(k)).stdout
        self.assertEqual(by_index, p.stdout)
        self.assertEqual(json.loads(by_index)["pushes"][0]["force"], 120.0)


class SampledAndAdaptive(Tmp):
    def test_sampled_sweep_form(self):
        ds = reinit.sweep(cfg("sweep_sampled_push.json"), set={"sample.n": 32}, progress=False)
        self.assertEqual(list(ds.outcome.dims), ["sample"])
        self.assertEqual(ds.sizes["sample"], 32)
        self.assertIn("push force", ds.coords)
        walking = float((reinit.outcome_labels(ds.outcome) == "walking").mean())
        self.assertEqual(walking, ds.attrs["basin_stability_walking"])
        lo, hi = ds.attrs["basin_stability_walking_ci95"]
        self.assertLessEqual(lo, walking)
        self.assertLessEqual(walking, hi)

    def test_adaptive_map_has_a_simulated_mask(self):
        ds = reinit.sweep(cfg("sweep_demo_4x.json"), progress=False,
                          set={"axes[0].linspace.count": 41, "axes[1].linspace.count": 26, "adaptive.initial": [11, 6]})
        # the same map from the CLI
        p = cli("sweep", cfg("sweep_demo_4x.json"), "--set", "axes[0].linspace.count=41", "--set",
                "axes[1].linspace.count=26", "--set", "adaptive.initial=[11,6]", "-o", os.path.join(self.tmp, "a.json"))
        want = read_json(os.path.join(self.tmp, "a.json"))
        same_numbers(self, strip(want), strip(json.loads(ds.attrs["reinit_document"])))
        self.assertIn("simulated", ds)
        self.assertEqual(ds.simulated.dtype, bool)
        n = int(ds.simulated.sum())
        self.assertGreater(n, 0)
        self.assertLess(n, 41 * 26)
        self.assertTrue((ds.outcome.values >= 0).all())


class OtherCommands(Tmp):
    def test_snapshot_and_defaults(self):
        s = reinit.snapshot(cfg("steady_walking.json"))
        cli("snapshot", cfg("steady_walking.json"), "-o", self.path("s.json"))
        same_numbers(self, strip(read_json(self.path("s.json"))), strip(s))
        self.assertEqual(reinit.defaults(), json.loads(cli("defaults").stdout))
        row = reinit.describe("pushes[0].force")
        self.assertEqual(row["path"], "pushes[].force")
        self.assertIn("|", reinit.describe())
        with self.assertRaises(reinit.ConfigError):
            reinit.describe("pushes[0].forse")

    def test_branch_and_policy_fit(self):
        df = reinit.branch({"start": "snapshot"}, "model.joints.k_r", 2000, 1900, 1, duration=1.0, progress=False)
        with open(self.path("b_cfg.json"), "w") as f:
            json.dump({"start": "snapshot"}, f)
        cli("branch", self.path("b_cfg.json"), "--param", "model.joints.k_r", "--from", "2000", "--to", "1900",
            "--steps", "1", "--duration", "1", "-o", self.path("b.json"))
        want = read_json(self.path("b.json"))
        same_numbers(self, strip(want["values"]), strip(df.attrs["document"]["values"]))
        self.assertEqual(len(df), 2)
        self.assertEqual(list(df["value"]), [2000.0, 1900.0])

    def test_optimize(self):
        sets = {"optimize.maxeval": 12, "optimize.local_maxeval": 6, "optimize.starts": 1}
        cli("optimize", cfg("optimize_three_pushes.json"), "-q", "-o", self.path("o.json"),
            *[f"--set={k}={v}" for k, v in sets.items()])
        want = read_json(self.path("o.json"))
        got = reinit.optimize(cfg("optimize_three_pushes.json"), set=sets, progress=False)
        found = got.pop("found_scenario")
        same_numbers(self, strip(want), strip(got))
        self.assertEqual(found["phi_c_schedule"]["values"][:len(want["schedule"])], want["schedule"])

    def test_policy_fit(self):
        cli("sweep", cfg("sweep_demo.json"), "-o", self.path("m.json"))
        cli("policy", "fit", self.path("m.json"), "-o", self.path("p.json"))
        want = read_json(self.path("p.json"))
        got = reinit.policy_fit(self.path("m.json"))
        drop = ("_fitted_from", "_reinit")
        same_numbers(self, {k: v for k, v in want.items() if k not in drop}, {k: v for k, v in got.items() if k not in drop})
        from_ds = reinit.policy_fit(reinit.sweep(cfg("sweep_demo.json"), progress=False))
        self.assertEqual(from_ds["phi_c"], want["phi_c"])


if __name__ == "__main__":
    unittest.main()
