"""Headless tests of scripts/plot_*.py and scripts/animate_stick_figure.py.

The data come from the reinit binary ($REINIT_BINARY) run on small scenarios written here into
a temporary directory: `reinit simulate` for the trajectory figures, `reinit sweep` on 3x3 grids
for the heatmap. Each script's main(argv) runs in this process (the interpreter and matplotlib
start once); two tests run a script end to end in its own interpreter. Run with
  REINIT_BINARY=build/release/reinit REINIT_SOURCE_DIR=. MPLBACKEND=Agg \
    /usr/bin/python3 -m unittest discover -s tests/python -v
"""

import contextlib
import copy
import importlib
import io
import json
import os
import struct
import subprocess
import sys
import unittest

from reinit_testlib import SOURCE_DIR, ScratchCase  # tests/python is on the path

SCRIPTS = os.path.join(SOURCE_DIR, "scripts")
sys.path.insert(0, SCRIPTS)

import numpy as np  # noqa: E402

import reinit_plotlib as rp  # noqa: E402

PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"




def hex_rgb(h):
    return np.array([int(h[i:i + 2], 16) for i in (1, 3, 5)], int)


def png_info(path):
    """(width, height) from the IHDR chunk; asserts the signature."""
    with open(path, "rb") as f:
        head = f.read(33)
    if head[:8] != PNG_SIGNATURE:
        raise AssertionError("%s is not a PNG (signature %r)" % (path, head[:8]))
    if head[12:16] != b"IHDR":
        raise AssertionError("%s: first chunk is not IHDR" % path)
    return struct.unpack(">II", head[16:24])


def color_fraction(path, hex_color, tol=3):
    """Fraction of the PNG's pixels within tol (per channel) of hex_color."""
    from PIL import Image
    with Image.open(path) as im:
        rgb = np.asarray(im.convert("RGB"), int)
    close = np.all(np.abs(rgb - hex_rgb(hex_color)) <= tol, axis=-1)
    return close.mean()


SCENARIO = {
    "_comment": "test: two backward pushes after BSPs 2 and 3, short run",
    "start": "snapshot",
    "pushes": [
        {"force": 40.0, "duration": 0.1, "onset": {"after": "any_bsp", "index": 2, "delay": 0.15}},
        {"force": 40.0, "duration": 0.1, "onset": {"after": "any_bsp", "index": 3, "delay": 0.15}},
    ],
    "phi_c_schedule": {"reference": "push", "push": 0, "values": [-0.05, 0.0]},
    "stop": {"duration": 4.0},
    "output": {"every": 10},
}

SWEEP_BASE = {
    "start": "snapshot",
    "pushes": [{"force": 0.0, "duration": 0.1, "onset": {"after": "left_bsp", "index": 2, "delay": 0.25}}],
    "phi_c_schedule": {"reference": "push", "push": 0, "values": []},
    "stop": {"duration": 12.0},
}

# 3x3 (one push, 0.25 s after left BSP 2): without a push the gait walks at phi_c_normal;
# 160 N falls at every phi_c of this grid within the horizon
SWEEP_MIXED = {
    "base": SWEEP_BASE,
    "axes": [{"name": "phi_c after the push", "path": "phi_c_schedule.values[0]", "values": [-0.3, -0.1, 0.0]},
             {"name": "push force", "path": "pushes[0].force", "values": [0.0, 60.0, 160.0]}],
    "horizon": 10,
}

# small pushes near phi_c_normal only: every cell walks
SWEEP_WALKING = {
    "base": SWEEP_BASE,
    "axes": [{"name": "phi_c after the push", "path": "phi_c_schedule.values[0]",
              "linspace": {"start": -0.15, "stop": -0.1, "count": 2}},
             {"name": "push force", "path": "pushes[0].force", "values": [0.0, 20.0]}],
    "horizon": 10,
}

# the same region sampled: force and phi_c drawn per cell (a list of cells, drawn as a scatter)
SWEEP_SAMPLED = {
    "base": SWEEP_BASE,
    "sample": {"n": 16, "seed": 4, "method": "sobol"},
    "axes": [{"name": "phi_c after the push", "path": "phi_c_schedule.values[0]", "uniform": [-0.3, 0.0]},
             {"name": "push force", "path": "pushes[0].force", "choice": [0.0, 60.0, 160.0]}],
    "horizon": 10,
}

# a grid with an axis group: force and duration paired
SWEEP_GROUPED = {
    "base": SWEEP_BASE,
    "axes": [{"paths": ["pushes[0].force", "pushes[0].duration"], "points": [[0.0, 0.1], [160.0, 0.1], [40.0, 0.05]]},
             {"name": "phi_c after the push", "path": "phi_c_schedule.values[0]", "values": [-0.1, 0.0]}],
    "horizon": 10,
}

FELL = ("fell_forward", "fell_backward")


def synthetic_map(outcomes, axes, extra=None):
    """A map following the reinit-survival-map contract, for slicing and error tests."""
    shape = [len(a["values"]) for a in axes]
    flat = list(np.array(outcomes, dtype=object).reshape(-1))
    n = len(flat)
    m = {"format": "reinit-survival-map", "format_version": 1, "reinit_version": "test",
         "git_commit": "test", "config_hash": "test", "axes": axes, "shape": shape, "cells": n,
         "outcome_classes": ["walking", "fell_forward", "fell_backward", "diverged", "no_gait"],
         "results": {"outcome": flat, "bsps_survived": [3 if o == "walking" else 1 for o in flat],
                     "time_to_fall": [None if o == "walking" else 5.0 for o in flat],
                     "distance": [1.0] * n, "min_hip_height": [0.8] * n,
                     "steps_to_recover": [2 if o == "walking" else None for o in flat]},
         "markers": {"phi_c_normal": -0.1, "horizon": 3}, "run": {}, "config": {}}
    if extra:
        m.update(extra)
    return m


def figure_texts(fig):
    """Every string a (drawn) figure shows: titles, axis and tick labels, legend entries, texts."""
    from matplotlib.text import Text
    fig.canvas.draw()
    return [t.get_text() for t in fig.findobj(Text) if t.get_visible() and t.get_text()]


def legend_texts(ax):
    leg = ax.get_legend()
    return [t.get_text() for t in leg.get_texts()] if leg else []


def footer_of(fig):
    """The provenance footer: the figure-level text naming reinit's version."""
    found = [t for t in fig.texts if t.get_text().startswith("reinit ")]
    assert len(found) == 1, [t.get_text() for t in fig.texts]
    return found[0]


def star_marks(ax):
    """(x, y) of the star markers drawn on ax."""
    return [(float(l.get_xdata()[0]), float(l.get_ydata()[0])) for l in ax.lines if l.get_marker() == "*"]


def mfpt_report(path, config_hash, commit="abc1234567"):
    """A report following the reinit-mfpt contract, enough for plot_km.py."""
    doc = {"kind": "reinit-mfpt", "config_hash": config_hash, "reinit_version": "0.1.0", "git_commit": commit,
           "mfpt_steps": {"estimate": 3.0, "ci95": [2.0, 4.0], "restricted": False}, "realisations_done": 4,
           "survival": {"steps": [0, 1, 2, 3], "s": [1.0, 0.75, 0.5, 0.25], "lo": [1.0, 0.5, 0.2, 0.05],
                        "hi": [1.0, 0.9, 0.8, 0.6]}}
    with open(path, "w") as f:
        json.dump(doc, f)
    return path


# the legend label of the plain phi_c symbol and of phi_c_normal, as every figure writes them
PHI_C, PHI_C_NORMAL = r"$\varphi_c$", r"$\varphi_{c,\mathrm{normal}}$"


class PlotTestBase(ScratchCase, unittest.TestCase):
    tmp_prefix = "reinit_plots_"

    @classmethod
    def reinit(cls, *args):
        r = subprocess.run([cls.binary] + list(args), capture_output=True, text=True, timeout=120)
        if r.returncode != 0:
            raise AssertionError("reinit %s failed (%d): %s" % (" ".join(args), r.returncode, r.stderr))
        return r

    def script(self, name, *args, expect=0):
        """The script's main(argv) in this process, as its entry point runs it (main_guard, the
        script's name as the program): the exit code and what it printed."""
        module = importlib.import_module(os.path.splitext(name)[0])
        out, err = io.StringIO(), io.StringIO()
        argv0 = sys.argv[0]
        sys.argv[0] = os.path.join(SCRIPTS, name)
        try:
            with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
                try:
                    code = rp.main_guard(lambda: module.main(list(args))) or 0
                except SystemExit as e:  # argparse (--help, a bad option) and main_guard exit so
                    code = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
        finally:
            sys.argv[0] = argv0
            import matplotlib.pyplot as plt
            plt.close("all")
        r = subprocess.CompletedProcess([name] + list(args), code, out.getvalue(), err.getvalue())
        self.assertEqual(r.returncode, expect, "%s %s: exit %d\nstdout: %s\nstderr: %s"
                         % (name, " ".join(args), r.returncode, r.stdout, r.stderr))
        return r

    def drawn_figure(self, module, argv):
        """module.main(argv) in this process, exit 0, with rp.save_figure watched: the figure it
        saved, to read back what was drawn (closed when the test ends)."""
        figs = []
        save = rp.save_figure

        def keep(fig, args):
            figs.append(fig)
            return save(fig, args)

        rp.save_figure = keep
        try:
            with contextlib.redirect_stdout(io.StringIO()):
                self.assertEqual(module.main(list(argv)), 0)
        finally:
            rp.save_figure = save
        import matplotlib.pyplot as plt
        self.assertEqual(len(figs), 1)
        self.addCleanup(plt.close, figs[0])
        return figs[0]

    def script_process(self, name, *args, expect=0):
        """The script run end to end by the interpreter, as a user runs it."""
        env = dict(os.environ, MPLBACKEND="Agg")
        r = subprocess.run([PYTHON, os.path.join(SCRIPTS, name)] + list(args), capture_output=True,
                           text=True, timeout=120, env=env)
        self.assertEqual(r.returncode, expect, "%s %s: exit %d\nstdout: %s\nstderr: %s"
                         % (name, " ".join(args), r.returncode, r.stdout, r.stderr))
        return r

    def assert_notation(self, fig):
        """phi_c in one notation: no 'phi_c' or 'φc' text, only the mathtext of PHI_C."""
        import re
        for t in figure_texts(fig):
            self.assertIsNone(re.search(r"(?<!\\var)phi_c|\u03c6c|\u03c6_c", t), t)

    def assert_units(self, fig, unitless=()):
        """Every axis label names its unit in brackets, but the dimensionless ones listed."""
        for ax in fig.axes:
            for label in (ax.get_xlabel(), ax.get_ylabel()):
                if label and label not in unitless:
                    self.assertRegex(label, r"\[[^\]]+\]", "no unit in the axis label %r" % label)

    def assert_png(self, path, min_w=400, min_h=200, max_bytes=2_000_000):
        self.assertTrue(os.path.isfile(path), "%s not written" % path)
        size = os.path.getsize(path)
        self.assertGreater(size, 5_000, "%s is suspiciously small (%d bytes)" % (path, size))
        self.assertLess(size, max_bytes, "%s is too large (%d bytes)" % (path, size))
        w, h = png_info(path)
        self.assertGreaterEqual(w, min_w)
        self.assertGreaterEqual(h, min_h)
        self.assertLess(w, 5000)
        self.assertLess(h, 5000)
        return w, h


class TrajectoryFigures(PlotTestBase):
    """Fig. 4, 5, 6, the gait overview and the animation, on one short pushed run."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.write_json("pushes.json", SCENARIO)
        cls.reinit("simulate", cls.path("pushes.json"), "-o", cls.path("summary.json"), "-t", cls.path("traj.csv"))
        cls.reinit("simulate", cls.path("pushes.json"), "-o", cls.path("summary2.json"), "-t", cls.path("traj.json"))

    def test_inputs_have_pushes(self):
        traj = rp.load_trajectory(self.path("traj.csv"))
        pushes = rp.push_intervals(traj)
        self.assertEqual(len(pushes), 2)
        for a, b, f in pushes:
            self.assertAlmostEqual(f, 40.0)
            self.assertAlmostEqual(b - a, 0.1, delta=0.02)
        # CSV and JSON trajectories read alike
        tj = rp.load_trajectory(self.path("traj.json"))
        self.assertEqual(tj.columns, traj.columns)
        np.testing.assert_allclose(tj["T_r2"], traj["T_r2"], rtol=1e-6, atol=1e-9)

    def test_body_weight_from_summary(self):
        s = rp.Summary(self.path("summary.json"))
        b = s.doc["config"]["model"]["body"]
        self.assertAlmostEqual(s.body_weight(), sum(b["m%d" % i] for i in range(1, 6)) * b["g"])

    def test_leg_geometry_matches_reinit_ankles(self):
        # the figures' ankles (from x1..x6 and l1..l4) are where reinit puts them
        traj = rp.load_trajectory(self.path("traj.csv"))
        pts = rp.leg_points(traj, rp.Summary(self.path("summary.json")).body())
        for leg, c in (("left", "l"), ("right", "r")):
            np.testing.assert_allclose(pts["ankle_" + leg][0], traj["ankle_%sx" % c], atol=1e-5)

    def test_stick_figure_fig4(self):
        out = self.path("fig4.png")
        # end to end, in its own interpreter
        self.script_process("plot_stick_figure.py", self.path("summary.json"), self.path("traj.csv"), "-o", out)
        w, h = self.assert_png(out, min_w=800)
        self.assertGreater(w, h, "Fig. 4 is a wide strip")
        self.assertGreater(color_fraction(out, rp.LEG_COLORS["left"]), 1e-3)
        self.assertGreater(color_fraction(out, rp.LEG_COLORS["right"]), 1e-3)
        self.assertGreater(color_fraction(out, rp.PUSH_COLOR), 1e-5, "push arrows in the push colour")

    def test_stick_figure_json_trajectory_and_window(self):
        out = self.path("fig4_json.svg")
        self.script("plot_stick_figure.py", self.path("summary2.json"), self.path("traj.json"), "-o", out,
                    "--t0", "1.0", "--t1", "2.5", "--interval", "0.05")
        with open(out, "rb") as f:
            self.assertIn(b"<svg", f.read(2000))

    def test_knee_posture_fig5(self):
        out = self.path("fig5.png")
        self.script("plot_knee_posture.py", self.path("summary.json"), self.path("traj.csv"), "-o", out,
                    "--also", "pdf")
        self.assert_png(out)
        with open(self.path("fig5.pdf"), "rb") as f:
            self.assertEqual(f.read(5), b"%PDF-")

    def test_knee_posture_notation_and_units(self):
        import plot_knee_posture
        fig = self.drawn_figure(plot_knee_posture, [self.path("summary.json"), self.path("traj.csv"),
                                                    "-o", self.path("fig5_notation.png")])
        self.assert_notation(fig)
        self.assert_units(fig)
        self.assertEqual(fig.axes[2].get_ylabel(), PHI_C + " [rad]")
        self.assertTrue(any(t.startswith(PHI_C_NORMAL + " = ") for t in legend_texts(fig.axes[2])))

    def test_knee_torque_fig6(self):
        out = self.path("fig6.png")
        self.script("plot_knee_torque.py", self.path("summary.json"), self.path("traj.csv"), "-o", out)
        self.assert_png(out)
        self.assertGreater(color_fraction(out, rp.LEG_COLORS["left"]), 1e-4)

    def test_gait_overview(self):
        out = self.path("gait.png")
        self.script("plot_gait_overview.py", self.path("summary.json"), self.path("traj.csv"), "-o", out,
                    "--strides", "1")
        self.assert_png(out)

    def test_animation_gif(self):
        from PIL import Image
        out = self.path("walk.gif")
        self.script("animate_stick_figure.py", self.path("summary.json"), self.path("traj.csv"), "-o", out,
                    "--t0", "1.5", "--t1", "2.0", "--max-frames", "6", "--dpi", "50")
        with open(out, "rb") as f:
            self.assertIn(f.read(6), (b"GIF89a", b"GIF87a"))
        with Image.open(out) as im:
            self.assertGreaterEqual(im.n_frames, 2)
            self.assertGreater(im.size[0], 100)

    def test_missing_column_is_exit_2(self):
        traj = rp.load_trajectory(self.path("traj.csv"))
        keep = [c for c in traj.columns if c != "T_r2"]
        bad = self.path("no_torque.csv")
        with open(bad, "w") as f:
            f.write(",".join(keep) + "\n")
            for i in range(len(traj)):
                f.write(",".join("%.9g" % traj[c][i] for c in keep) + "\n")
        r = self.script("plot_knee_torque.py", self.path("summary.json"), bad, "-o", self.path("x.png"), expect=2)
        self.assertIn("no_torque.csv", r.stderr)
        self.assertIn("T_r2", r.stderr)
        self.assertFalse(os.path.exists(self.path("x.png")))

    def test_missing_summary_field_is_exit_2(self):
        with open(self.path("summary.json")) as f:
            s = json.load(f)
        del s["config"]["model"]["body"]["m3"]
        bad = self.write_json("summary_no_m3.json", s)
        for script in ("plot_knee_torque.py", "plot_stick_figure.py"):
            r = self.script(script, bad, self.path("traj.csv"), "-o", self.path("y.png"), expect=2)
            self.assertIn("summary_no_m3.json", r.stderr)
            self.assertIn("config.model.body.m3", r.stderr)

    def test_bad_bsp_times_are_exit_2(self):
        with open(self.path("summary.json")) as f:
            s = json.load(f)
        for name, value in (("null", None), ("text", "soon")):
            t = copy.deepcopy(s)
            t["result"]["bsps"][1]["t2"] = value
            bad = self.write_json("summary_t2_%s.json" % name, t)
            r = self.script("plot_knee_posture.py", bad, self.path("traj.csv"), "-o", self.path("z.png"), expect=2)
            self.assertIn("result.bsps[1].t2", r.stderr, name)
            self.assertNotIn("Traceback", r.stderr, name)

    def test_help(self):
        for script in ("plot_heatmap.py", "plot_stick_figure.py", "plot_knee_posture.py", "plot_knee_torque.py",
                       "plot_gait_overview.py", "animate_stick_figure.py"):
            r = self.script(script, "--help")
            self.assertIn("usage:", r.stdout)
            self.assertIn("reinit", r.stdout)


class Heatmap(PlotTestBase):
    """plot_heatmap.py on maps made by `reinit sweep`, and on contract-shaped maps for slicing."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        for name, cfg in (("mixed", SWEEP_MIXED), ("walking", SWEEP_WALKING), ("sampled", SWEEP_SAMPLED),
                          ("grouped", SWEEP_GROUPED)):
            cls.write_json("sweep_%s.json" % name, cfg)
            cls.reinit("sweep", cls.path("sweep_%s.json" % name), "-o", cls.path("map_%s.json" % name), "-j", "1")

    def test_sweep_map_follows_the_contract(self):
        m = rp.SurvivalMap(self.path("map_mixed.json"))
        self.assertEqual(m.shape, (3, 3))
        self.assertEqual(m.push_axis(), 1)
        self.assertEqual(m.phi_c_axis(), 0)
        self.assertEqual(m.axes[1]["unit"], "N")
        self.assertEqual(m.axes[0]["unit"], "rad")
        out = m.result("outcome")
        self.assertEqual(out[1, 0], "walking", "no push at phi_c_normal walks\n%s" % out)
        self.assertTrue(np.isin(out[:, 2], FELL).all(), "160 N: falls at every phi_c\n%s" % out)

    def test_a_netcdf_map_reads_as_its_json_twin_and_plots(self):
        # the scripts read NetCDF maps (reinit sweep -o map.nc) as the JSON documents they were written from
        nc = self.path("map_mixed.nc")
        self.reinit("sweep", self.path("sweep_mixed.json"), "-o", nc, "-j", "1")
        self.reinit("convert", nc, "-o", self.path("map_mixed_back.json"))
        with open(self.path("map_mixed_back.json")) as f:
            self.assertEqual(rp.load_json(nc), json.load(f))
        with open(self.path("map_mixed.json")) as f:
            self.assertEqual(rp.load_json(nc)["results"], json.load(f)["results"])
        png = self.path("heatmap_nc.png")
        self.script("plot_heatmap.py", nc, "-o", png)
        self.assert_png(png)
        sampled = self.path("map_sampled.nc")
        self.reinit("sweep", self.path("sweep_sampled.json"), "-o", sampled, "-j", "1")
        with open(self.path("map_sampled.json")) as f:
            want = json.load(f)
        got = rp.load_json(sampled)
        self.assertEqual(got["axes"], want["axes"])  # the cells' draws, from the coordinates
        self.assertEqual(got["basin_stability"], want["basin_stability"])

    def test_a_shard_map_is_refused_naming_the_merge(self):
        shard = self.path("map_mixed_shard.json")
        self.reinit("sweep", self.path("sweep_mixed.json"), "-o", shard, "-j", "1", "--shard", "1/2")
        with open(shard) as f:
            self.assertIn("cell_index", json.load(f))  # its own cells only
        r = self.script("plot_heatmap.py", shard, "-o", self.path("shard.png"), expect=2)
        self.assertIn("a shard map", r.stderr)
        self.assertIn("reinit merge", r.stderr)

    def test_sampled_map_is_a_scatter_in_the_outcome_colours_with_basin_stability(self):
        m = rp.SurvivalMap(self.path("map_sampled.json"))
        self.assertTrue(m.is_list)
        self.assertEqual(m.shape, (16,))
        self.assertEqual(list(m.cell_values[1]), list(m.axes[1]["values"]))
        self.assertTrue(set(m.cell_values[1]) <= {0.0, 60.0, 160.0})
        out = m.result("outcome")
        present = set(out)
        self.assertIn("walking", present)
        self.assertTrue(present & set(FELL), "160 N falls\n%s" % out)
        png = self.path("scatter_sampled.png")
        self.script("plot_heatmap.py", self.path("map_sampled.json"), "-o", png, "--x", "push force",
                    "--y", "phi_c after the push")
        self.assert_png(png)
        for c in ("walking",) + FELL:
            frac = color_fraction(png, rp.OUTCOME_COLORS[c])
            if c in present:
                self.assertGreater(frac, 0.0, c)
            else:
                self.assertEqual(frac, 0.0, c)
        import plot_heatmap
        bs = m.doc["basin_stability"]["walking"]
        label = plot_heatmap.class_label(m, "walking", int((out == "walking").sum()))
        self.assertIn("%.1f %%" % (100 * bs["fraction"]), label)
        self.assertIn("%.1f\u2013%.1f %%" % (100 * bs["ci95"][0], 100 * bs["ci95"][1]), label)
        r = self.script("plot_heatmap.py", self.path("map_sampled.json"), "-o", png, "--slice", "0=1", expect=2)
        self.assertIn("--slice", r.stderr)
        r = self.script("plot_heatmap.py", self.path("map_sampled.json"), "--list")
        self.assertIn("16 values", r.stdout)

    def test_grouped_grid_map_is_a_list_of_cells(self):
        m = rp.SurvivalMap(self.path("map_grouped.json"))
        self.assertTrue(m.is_list)
        self.assertEqual(m.shape, (6,))
        self.assertEqual(list(m.cell_values[0]), [0.0, 0.0, 160.0, 160.0, 40.0, 40.0])
        self.assertEqual(list(m.cell_values[1]), [0.1, 0.1, 0.1, 0.1, 0.05, 0.05])
        self.assertEqual(list(m.cell_values[2]), [-0.1, 0.0] * 3)
        png = self.path("scatter_grouped.png")
        self.script("plot_heatmap.py", self.path("map_grouped.json"), "-o", png, "--y", "2")
        self.assert_png(png)
        self.assertGreater(color_fraction(png, rp.OUTCOME_COLORS["walking"]), 0.0005)

    def test_every_outcome_class_of_a_map_has_a_colour_and_a_label(self):
        # the class list is core/model/outcome.h's table, written into every map by reinit
        classes = rp.load_json(self.path("map_mixed.json"))["outcome_classes"]
        self.assertEqual(list(rp.OUTCOME_COLORS), classes)
        self.assertEqual(list(rp.OUTCOME_LABELS), classes)

    def test_mixed_map_shows_walking_and_falling(self):
        out = self.path("heat_mixed.png")
        # end to end, in its own interpreter
        self.script_process("plot_heatmap.py", self.path("map_mixed.json"), "-o", out, "--overlay", "bsps",
                            "--also", "svg", "pdf")
        self.assert_png(out, min_w=600, min_h=400)
        self.assertGreater(color_fraction(out, rp.OUTCOME_COLORS["walking"]), 0.01)
        m = rp.SurvivalMap(self.path("map_mixed.json"))
        for c in FELL:
            frac = color_fraction(out, rp.OUTCOME_COLORS[c])
            if (m.result("outcome") == c).any():
                self.assertGreater(frac, 0.01, c)
            else:
                self.assertEqual(frac, 0.0, c)
        with open(self.path("heat_mixed.svg"), "rb") as f:
            self.assertIn(b"<svg", f.read(2000))
        with open(self.path("heat_mixed.pdf"), "rb") as f:
            self.assertEqual(f.read(5), b"%PDF-")

    def test_all_walking_map_has_no_fall_colour(self):
        out = self.path("heat_walking.png")
        self.script("plot_heatmap.py", self.path("map_walking.json"), "-o", out, "--overlay", "recover")
        self.assert_png(out)
        m = rp.SurvivalMap(self.path("map_walking.json"))
        self.assertTrue((m.result("outcome") == "walking").all(), m.result("outcome"))
        self.assertGreater(color_fraction(out, rp.OUTCOME_COLORS["walking"]), 0.05)
        for c in FELL + ("diverged", "no_gait"):
            self.assertEqual(color_fraction(out, rp.OUTCOME_COLORS[c]), 0.0, c)

    def test_threshold_is_largest_walking_push_at_phi_c_normal(self):
        import plot_heatmap
        m = rp.SurvivalMap(self.path("map_mixed.json"))
        force, j, phi, ci = plot_heatmap.unmodulated_threshold(m, [None, None])
        self.assertAlmostEqual(phi, -0.1)
        row = m.result("outcome")[ci]
        walking_forces = [abs(v) for v, o in zip(m.axes[1]["values"], row) if o == "walking"]
        self.assertEqual(force, max(walking_forces))

    def test_nd_map_sliced_by_flags(self):
        # 3-D: delay x phi_c x force; at delay 0.1 every cell walks, at 0.3 the big push falls
        axes = [{"name": "push delay", "path": "pushes[0].onset.delay", "unit": "s", "values": [0.1, 0.3]},
                {"name": "phi_c", "path": "phi_c_schedule.values[0]", "unit": "rad", "values": [-0.2, -0.1, 0.0]},
                {"name": "push force", "path": "pushes[0].force", "unit": "N", "values": [0.0, 50.0, 100.0, 150.0]}]
        out = np.full((2, 3, 4), "walking", dtype=object)
        out[1, :, 2:] = "fell_backward"
        path = self.write_json("map3d.json", synthetic_map(out, axes))
        import plot_heatmap
        m = rp.SurvivalMap(path)
        self.assertEqual(plot_heatmap.unmodulated_threshold(m, [1, None, None])[0], 50.0)
        self.assertEqual(plot_heatmap.unmodulated_threshold(m, [0, None, None])[0], 150.0)
        a, b = self.path("slice_a.png"), self.path("slice_b.png")
        self.script("plot_heatmap.py", path, "-o", a, "--slice", "push delay=0.12")
        self.script("plot_heatmap.py", path, "-o", b, "--slice", "0=0.29")
        self.assertEqual(color_fraction(a, rp.OUTCOME_COLORS["fell_backward"]), 0.0)
        self.assertGreater(color_fraction(b, rp.OUTCOME_COLORS["fell_backward"]), 0.01)
        # other axes drawn: force against delay at phi_c = 0
        c = self.path("slice_c.png")
        self.script("plot_heatmap.py", path, "-o", c, "--y", "pushes[0].onset.delay", "--slice", "phi_c=0")
        self.assertGreater(color_fraction(c, rp.OUTCOME_COLORS["fell_backward"]), 0.01)
        r = self.script("plot_heatmap.py", path, "--list")
        self.assertIn("pushes[0].onset.delay", r.stdout)
        r = self.script("plot_heatmap.py", path, "-o", c, "--slice", "nonsense=1", expect=2)
        self.assertIn("nonsense", r.stderr)

    def test_undecided_cells_are_grey_and_not_walking(self):
        # hand-made 3x4 map with the sixth class: at phi_c_normal (-0.1) the 100 N cell is
        # undecided (run ended before the horizon), so the threshold is the 50 N walking cell
        axes = [{"name": "phi_c", "path": "phi_c_schedule.values[0]", "unit": "rad", "values": [-0.2, -0.1, 0.0]},
                {"name": "push force", "path": "pushes[0].force", "unit": "N", "values": [0.0, 50.0, 100.0, 150.0]}]
        out = np.array([["walking", "undecided", "fell_backward", "fell_backward"],
                        ["walking", "walking", "undecided", "fell_backward"],
                        ["walking", "walking", "walking", "fell_forward"]], dtype=object)
        classes = ["walking", "fell_forward", "fell_backward", "diverged", "no_gait", "undecided"]
        path = self.write_json("map_undecided.json", synthetic_map(out, axes, {"outcome_classes": classes}))
        self.assertNotIn(rp.OUTCOME_COLORS["undecided"],
                         [rp.OUTCOME_COLORS[c] for c in classes if c != "undecided"])
        self.assertEqual(rp.OUTCOME_COLORS["undecided"], rp.GREY)
        import plot_heatmap
        m = rp.SurvivalMap(path)
        self.assertEqual(m.classes, classes)
        force, j, phi, ci = plot_heatmap.unmodulated_threshold(m, [None, None])
        self.assertEqual((force, phi), (50.0, -0.1))

        # in process, to read the legend back from the figure as drawn
        png = self.path("heat_undecided.png")
        fig = self.drawn_figure(plot_heatmap, [path, "-o", png, "--overlay", "bsps"])
        self.assert_png(png)
        labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
        self.assertIn("undecided (run ended first) (2)", labels)
        self.assertIn("walking (survived) (6)", labels)  # the undecided cells are not counted
        th = [t for t in labels if t.startswith("unmodulated survival threshold")]
        self.assertEqual(len(th), 1, labels)
        # between the 50 N walking cell and the 150 N fall: the undecided 100 N cell says neither
        self.assertTrue(th[0].startswith("unmodulated survival threshold \u2248 100 N"), th[0])
        self.assertIn("last walking grid value (50 N)", th[0])
        self.assertIn("(150 N: fell backward)", th[0])
        # the grey fills the two cells (and its legend patch); a map without it has almost none
        # (anti-aliased black text and lines pass through grey levels)
        self.assertGreater(color_fraction(png, rp.GREY, tol=0), 0.01)
        walking_png = self.path("heat_walking_grey.png")
        self.script("plot_heatmap.py", self.path("map_walking.json"), "-o", walking_png)
        self.assertLess(color_fraction(walking_png, rp.GREY, tol=0), 0.002)
        # the same cells through the script: exit 0
        self.script("plot_heatmap.py", path, "-o", self.path("heat_undecided2.png"))

    def test_unknown_outcome_class_is_exit_2(self):
        axes = [{"name": "phi_c", "path": "phi_c_schedule.values[0]", "unit": "rad", "values": [-0.1, 0.0]},
                {"name": "push force", "path": "pushes[0].force", "unit": "N", "values": [0.0, 50.0]}]
        classes = ["walking", "fell_forward", "fell_backward", "diverged", "no_gait", "undecided"]
        for name, cells in (("used", [["walking", "slipped"], ["walking", "walking"]]),
                            ("listed", [["walking", "walking"], ["walking", "walking"]])):
            path = self.write_json("map_class_%s.json" % name,
                                   synthetic_map(np.array(cells, dtype=object), axes,
                                                 {"outcome_classes": classes + ["slipped"]}))
            r = self.script("plot_heatmap.py", path, "-o", self.path("bad_class.png"), expect=2)
            self.assertIn("map_class_%s.json" % name, r.stderr, name)
            self.assertIn("'slipped'", r.stderr, name)
            self.assertIn("outcome_classes", r.stderr, name)
            self.assertNotIn("Traceback", r.stderr, name)
            self.assertFalse(os.path.exists(self.path("bad_class.png")))
            with self.assertRaises(rp.InputError):
                rp.SurvivalMap(path)
        with self.assertRaises(rp.InputError):
            rp.class_colors(["walking", "slipped"])

    def test_bad_maps_are_exit_2(self):
        with open(self.path("map_mixed.json")) as f:
            good = json.load(f)
        cases = {
            "no_outcome": ("results.outcome", lambda m: m["results"].pop("outcome")),
            "no_axes": ("axes", lambda m: m.pop("axes")),
            "bad_shape": ("shape", lambda m: m.__setitem__("shape", [9, 1])),
            "no_marker": ("markers.phi_c_normal", lambda m: m["markers"].pop("phi_c_normal")),
            "wrong_format": ("format", lambda m: m.__setitem__("format", "something-else")),
            "bsps_not_a_list": ("results.bsps_survived", lambda m: m["results"].__setitem__("bsps_survived", 5)),
            "bsps_not_numbers": ("results.bsps_survived",
                                 lambda m: m["results"].__setitem__("bsps_survived",
                                                                    ["x"] * len(m["results"]["outcome"]))),
        }
        for name, (field, spoil) in cases.items():
            m = copy.deepcopy(good)
            spoil(m)
            bad = self.write_json("bad_%s.json" % name, m)
            r = self.script("plot_heatmap.py", bad, "-o", self.path("bad.png"), expect=2)
            self.assertIn("bad_%s.json" % name, r.stderr, name)
            self.assertIn(field, r.stderr, name)
        r = self.script("plot_heatmap.py", self.path("does_not_exist.json"), expect=2)
        self.assertIn("does_not_exist.json", r.stderr)
        self.assertFalse(os.path.exists(self.path("bad.png")))
        binary = self.path("binary.json")
        with open(binary, "wb") as f:
            f.write(b"\xff\xfe\x00garbage")
        r = self.script("plot_heatmap.py", binary, "-o", self.path("bad.png"), expect=2)
        self.assertIn("binary.json", r.stderr)
        self.assertIn("UTF-8", r.stderr)
        # an output that cannot be written names the output, no traceback
        r = self.script("plot_heatmap.py", self.path("map_mixed.json"), "-o", "/proc/reinit_heatmap.png", expect=2)
        self.assertIn("/proc/reinit_heatmap.png", r.stderr)
        self.assertNotIn("Traceback", r.stderr)

    def test_axes_out_of_order_or_not_finite_are_exit_2(self):
        # a map whose axis values are not increasing was drawn with cells in the wrong places
        outcomes = np.array([["walking", "fell_backward"], ["walking", "walking"]], dtype=object)
        cases = {
            "descending": ([0.0, -0.1], "axes[0].values", "not increasing"),
            "repeated": ([-0.1, -0.1], "axes[0].values", "not increasing"),
            "nan": ([float("nan"), 0.0], "axes[0].values[0]", "not a finite number"),
        }
        for name, (values, field, what) in cases.items():
            axes = [{"name": "phi_c", "path": "phi_c_schedule.values[0]", "unit": "rad", "values": values},
                    {"name": "push force", "path": "pushes[0].force", "unit": "N", "values": [0.0, 50.0]}]
            # Python writes NaN as a bare NaN
            path = self.write_json("map_axis_%s.json" % name, synthetic_map(outcomes, axes))
            r = self.script("plot_heatmap.py", path, "-o", self.path("axis_%s.png" % name), expect=2)
            self.assertIn(field, r.stderr, name)
            self.assertIn(what, r.stderr, name)
            self.assertNotIn("Traceback", r.stderr, name)
            self.assertFalse(os.path.exists(self.path("axis_%s.png" % name)), name)

    def test_bad_numbers_on_the_command_line_are_exit_2(self):
        good = self.path("map_mixed.json")
        for args in (["--dpi", "-5"], ["--dpi", "nan"], ["--width", "0"], ["--height", "inf"]):
            r = self.script("plot_heatmap.py", good, "-o", self.path("bad_args.png"), *args, expect=2)
            self.assertIn(args[0], r.stderr, args)
            self.assertNotIn("Traceback", r.stderr, args)
        # a 3-D map sliced at NaN was drawn at the first value
        axes = [{"name": "push delay", "path": "pushes[0].onset.delay", "unit": "s", "values": [0.1, 0.3]},
                {"name": "phi_c", "path": "phi_c_schedule.values[0]", "unit": "rad", "values": [-0.1, 0.0]},
                {"name": "push force", "path": "pushes[0].force", "unit": "N", "values": [0.0, 50.0]}]
        path = self.write_json("map3d_nan.json", synthetic_map(np.full((2, 2, 2), "walking", dtype=object), axes))
        r = self.script("plot_heatmap.py", path, "-o", self.path("bad_args.png"), "--slice", "push delay=nan", expect=2)
        self.assertIn("--slice", r.stderr)
        self.assertIn("not a finite number", r.stderr)
        self.assertNotIn("Traceback", r.stderr)
        self.assertFalse(os.path.exists(self.path("bad_args.png")))
        # the trajectory scripts share the checks (argparse refuses before any file is read)
        r = self.script("plot_stick_figure.py", "s.json", "t.csv", "--dpi", "-5", expect=2)
        self.assertIn("--dpi", r.stderr)
        r = self.script("plot_knee_torque.py", "s.json", "t.csv", "--t0", "nan", expect=2)
        self.assertIn("--t0", r.stderr)

    def test_title_names_the_fixed_push_settings(self):
        import plot_heatmap
        m = rp.SurvivalMap(self.path("map_mixed.json"))
        # force is an axis; the base's duration and onset are fixed
        self.assertEqual(plot_heatmap.push_settings(m), ["push 0: 0.1 s, 0.25 s after left BSP 2"])
        swept = copy.deepcopy(m.doc)
        swept["axes"][0] = {"name": "delay", "path": "pushes[0].onset.delay", "unit": "s", "values": [0.1, 0.2, 0.3]}
        path = self.write_json("map_delay_axis.json", swept)
        self.assertEqual(plot_heatmap.push_settings(rp.SurvivalMap(path)), ["push 0: 0.1 s, onset swept"])
        fig = self.drawn_figure(plot_heatmap, [self.path("map_mixed.json"), "-o", self.path("heat_title.png")])
        title = fig.axes[0].get_title(loc="left")
        self.assertIn("push 0: 0.1 s, 0.25 s after left BSP 2", title)


    PHI_AXIS = {"name": "phi_c after the push", "path": "phi_c_schedule.values[0]", "unit": "rad"}

    def test_overlay_legend_names_only_the_numbers_drawn(self):
        import plot_heatmap
        # 3x3: every cell large enough: a number in each, and the legend says what they are
        fig = self.drawn_figure(plot_heatmap, [self.path("map_mixed.json"), "--overlay", "bsps",
                                               "-o", self.path("overlay_small.png")])
        ax = fig.axes[0]
        m = rp.SurvivalMap(self.path("map_mixed.json"))
        self.assertEqual(sorted(t.get_text() for t in ax.texts),
                         sorted("%d" % v for v in m.result("bsps_survived").ravel()))
        self.assertIn("numbers: BSPs survived after the push", legend_texts(ax))
        # 60x60: no cell takes a number, so the legend names none
        axes = [dict(self.PHI_AXIS, values=list(np.linspace(-0.4, 0.1, 60))),
                {"name": "push force", "path": "pushes[0].force", "unit": "N", "values": list(np.linspace(0, 160, 60))}]
        out = np.where(np.linspace(0, 160, 60)[None, :] < 80, "walking", "fell_backward").repeat(60, 0).astype(object)
        big = self.write_json("map_overlay_big.json", synthetic_map(out, axes))
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            fig = self.drawn_figure(plot_heatmap, [big, "--overlay", "bsps", "-o", self.path("overlay_big.png")])
        self.assertIn("cells too small to write numbers in", err.getvalue())
        self.assertEqual(len(fig.axes[0].texts), 0)
        self.assertFalse([t for t in legend_texts(fig.axes[0]) if t.startswith("numbers")], legend_texts(fig.axes[0]))
        # uneven cells: numbers in the wide ones only, and the legend says so
        forces = list(np.arange(0.0, 20.5, 0.5)) + [60.0, 100.0, 140.0]
        axes = [dict(self.PHI_AXIS, values=[-0.1, 0.0]),
                {"name": "push force", "path": "pushes[0].force", "unit": "N", "values": forces}]
        out = np.array([["walking" if f < 80 else "fell_backward" for f in forces]] * 2, dtype=object)
        uneven = self.write_json("map_overlay_uneven.json", synthetic_map(out, axes))
        with contextlib.redirect_stderr(io.StringIO()):
            fig = self.drawn_figure(plot_heatmap, [uneven, "--overlay", "bsps", "-o", self.path("overlay_uneven.png")])
        n = len(fig.axes[0].texts)
        self.assertTrue(0 < n < 2 * len(forces), n)
        self.assertIn("numbers: BSPs survived after the push\n(only in the %d of %d cells large enough)"
                      % (n, 2 * len(forces)), legend_texts(fig.axes[0]))

    def threshold_map(self, name, row):
        """A 3x4 map: at phi_c_normal (-0.1) the outcomes `row` over 0, 40, 80, 120 N; falls elsewhere
        but at 0 N."""
        axes = [dict(self.PHI_AXIS, values=[-0.2, -0.1, 0.0]),
                {"name": "push force", "path": "pushes[0].force", "unit": "N", "values": [0.0, 40.0, 80.0, 120.0]}]
        other = ["walking", "fell_backward", "fell_backward", "fell_backward"]
        classes = ["walking", "fell_forward", "fell_backward", "diverged", "no_gait", "undecided"]
        return self.write_json(name, synthetic_map(np.array([other, row, other], dtype=object), axes,
                                                   {"outcome_classes": classes}))

    def test_threshold_star_midway_between_last_walking_and_next_grid_value(self):
        import plot_heatmap
        path = self.threshold_map("map_threshold.json", ["walking", "walking", "fell_backward", "fell_backward"])
        fig = self.drawn_figure(plot_heatmap, [path, "-o", self.path("threshold.png")])
        ax = fig.axes[0]
        self.assertEqual(star_marks(ax), [(60.0, -0.1)])  # not on the 40 N cell: between it and 80 N
        th = [t for t in legend_texts(ax) if t.startswith("unmodulated survival threshold")]
        self.assertEqual(len(th), 1, legend_texts(ax))
        self.assertTrue(th[0].startswith("unmodulated survival threshold \u2248 60 N"), th[0])
        self.assertIn("midway between the last walking grid value (40 N)", th[0])
        self.assertIn("(80 N: fell backward)", th[0])
        self.assertIn("at %s = \u22120.1 rad" % PHI_C, th[0])
        # walking up to the grid's largest push: the threshold lies beyond it, and the star says "at least"
        path = self.threshold_map("map_threshold_open.json", ["walking", "walking", "walking", "walking"])
        fig = self.drawn_figure(plot_heatmap, [path, "-o", self.path("threshold_open.png")])
        self.assertEqual(star_marks(fig.axes[0]), [(120.0, -0.1)])
        th = [t for t in legend_texts(fig.axes[0]) if t.startswith("unmodulated survival threshold")]
        self.assertTrue(th[0].startswith("unmodulated survival threshold \u2265 120 N"), th)

    def test_walking_clipped_by_the_grid_edge_is_flagged(self):
        import plot_heatmap
        forces = [0.0, 50.0, 100.0, 150.0]
        axes = [dict(self.PHI_AXIS, values=[-0.3, -0.2, -0.1, 0.0, 0.1]),
                {"name": "push force", "path": "pushes[0].force", "unit": "N", "values": forces}]
        # walking inside the grid only (at 0 N the edge is no push, not a clipped band)
        inner = np.full((5, 4), "fell_backward", dtype=object)
        inner[1:4, :2] = "walking"
        path = self.write_json("map_inner.json", synthetic_map(inner, axes))
        fig = self.drawn_figure(plot_heatmap, [path, "-o", self.path("inner.png")])
        self.assertFalse([t for t in figure_texts(fig) if "clipped" in t], legend_texts(fig.axes[0]))
        # walking on the top phi_c edge and at the largest push: flagged, with the edges' values
        edge = inner.copy()
        edge[4, 1:] = "walking"
        edge[2, 3] = "walking"
        path = self.write_json("map_edge.json", synthetic_map(edge, axes))
        fig = self.drawn_figure(plot_heatmap, [path, "-o", self.path("edge.png")])
        flag = [t for t in legend_texts(fig.axes[0]) if t.startswith("walking band clipped by the grid edge")]
        self.assertEqual(len(flag), 1, legend_texts(fig.axes[0]))
        self.assertIn("%s = 0.1 rad" % PHI_C, flag[0])
        self.assertIn("push force = 150 N", flag[0])
        self.assertIn("it may extend further", flag[0])
        # and the edges are marked where walking touches them: along the top over 25-175 N, and
        # along the right over the phi_c cell of -0.1 and the top one
        bars = sorted((tuple(np.round(l.get_xdata(), 6)), tuple(np.round(l.get_ydata(), 6)))
                      for l in fig.axes[0].lines if l.get_linewidth() == plot_heatmap.CLIP_STYLE["lw"])
        self.assertEqual(bars, [((25.0, 175.0), (0.15, 0.15)), ((175.0, 175.0), (-0.15, -0.05)),
                                ((175.0, 175.0), (0.05, 0.15))])

    def test_heatmap_notation_and_units(self):
        import plot_heatmap
        fig = self.drawn_figure(plot_heatmap, [self.path("map_mixed.json"), "-o", self.path("heat_notation.png")])
        self.assert_notation(fig)
        self.assert_units(fig)
        self.assertEqual(fig.axes[0].get_ylabel(), "%s after the push [rad]" % PHI_C)
        self.assertTrue(any(t.startswith(PHI_C_NORMAL + " = ") for t in legend_texts(fig.axes[0])))
        # an onset-phase axis is in step periods, of the map's snapshot (half its stride period)
        axes = [dict(self.PHI_AXIS, values=[-0.1, 0.0]),
                {"name": "onset phase", "path": "pushes[0].onset.phase", "unit": "1", "values": [0.2, 0.5]}]
        path = self.write_json("map_phase.json", synthetic_map(np.full((2, 2), "walking", dtype=object), axes,
                                                               {"snapshots": [{"period": 1.0306}]}))
        fig = self.drawn_figure(plot_heatmap, [path, "-o", self.path("heat_phase.png")])
        self.assertEqual(fig.axes[0].get_xlabel(), "onset phase [step periods of 0.515 s]")


# `reinit critical` on short runs: push force 20-180 N to 5 N at two onset delays (as in
# tests/critical_test.cpp), the same lattice's survival map, phi_c bands at two forces, and a
# small adaptive map
CRITICAL_BASE = {"pushes": [{"force": 60, "onset": {"after": "left_bsp", "index": 1, "delay": 0.25}}],
                 "phi_c_schedule": {"values": [-0.1]}, "stop": {"duration": 8}}
CRITICAL = {"base": CRITICAL_BASE, "horizon": 4,
            "axes": [{"name": "push delay", "path": "pushes[0].onset.delay", "values": [0.1, 0.3]},
                     {"name": "push force", "path": "pushes[0].force", "critical": True,
                      "linspace": {"start": 20, "stop": 180}, "tolerance": 5, "probes": 3}]}
CRITICAL_MAP = {"base": CRITICAL_BASE, "horizon": 4,
                "axes": [{"name": "push force", "path": "pushes[0].force", "linspace": {"start": 20, "stop": 180, "count": 9}},
                         {"name": "push delay", "path": "pushes[0].onset.delay", "values": [0.1, 0.3]}]}
BANDS = {"base": CRITICAL_BASE, "horizon": 4,
         "axes": [{"path": "pushes[0].force", "values": [0, 60]},
                  {"path": "phi_c_schedule.values[0]", "critical": True, "linspace": {"start": -0.7, "stop": 0.3},
                   "tolerance": 0.05, "probes": 4, "bands": True}]}
# the critical force at two onset phases (step periods after the BSP instead of seconds)
CRITICAL_PHASE = {"base": CRITICAL_BASE, "horizon": 4,
                  "axes": [{"name": "onset phase", "path": "pushes[0].onset.phase", "values": [0.2, 0.5]},
                           {"name": "push force", "path": "pushes[0].force", "critical": True,
                            "linspace": {"start": 20, "stop": 180}, "tolerance": 10, "probes": 1}]}
ADAPTIVE = {"base": CRITICAL_BASE, "horizon": 4, "adaptive": {"initial": [3, 3]},
            "axes": [{"name": "push force", "path": "pushes[0].force", "linspace": {"start": 20, "stop": 180, "count": 9}},
                     {"path": "phi_c_schedule.values[0]", "linspace": {"start": -0.4, "stop": 0.1, "count": 9}}]}


class Critical(PlotTestBase):
    """plot_critical.py and plot_heatmap.py --critical / --simulated on outputs of reinit."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        for name, cfg, cmd in (("curve", CRITICAL, "critical"), ("bands", BANDS, "critical"),
                               ("phase", CRITICAL_PHASE, "critical"),
                               ("lattice", CRITICAL_MAP, "sweep"), ("adaptive", ADAPTIVE, "sweep")):
            cls.write_json("cfg_%s.json" % name, cfg)
            cls.reinit(cmd, cls.path("cfg_%s.json" % name), "-o", cls.path("%s.json" % name), "-j", "2")

    def test_curve_reads_what_reinit_writes(self):
        c = rp.CriticalCurve(self.path("curve.json"))
        self.assertEqual(c.critical["path"], "pushes[0].force")
        self.assertEqual(len(c.points), 2)
        m = rp.SurvivalMap(self.path("lattice.json"))
        for j, p in enumerate(c.points):  # the bracket is where the lattice map changes
            self.assertEqual(p["status"], "boundary")
            col = list(m.result("outcome")[:, j])
            first_fall = col.index(next(o for o in col if o != "walking"))
            self.assertLessEqual(p["fell"] - p["survived"], c.critical["tolerance"] + 1e-12)
            self.assertLessEqual(m.axes[0]["values"][first_fall - 1], p["survived"])
        b = rp.CriticalCurve(self.path("bands.json"))
        self.assertTrue(b.bands)
        self.assertTrue(any(p["bands"] for p in b.points))

    def test_plot_curve_and_bands(self):
        for name in ("curve", "bands"):
            out = self.path("plot_%s.png" % name)
            self.script("plot_critical.py", self.path("%s.json" % name), "-o", out)
            self.assert_png(out)
        self.script("plot_critical.py", self.path("curve.json"), "-o", self.path("plot_across.png"), "--across")
        self.assert_png(self.path("plot_across.png"))

    def test_onset_phase_axis_in_step_periods_of_the_snapshot(self):
        import plot_critical
        doc = rp.load_json(self.path("phase.json"))
        self.assertEqual(doc["axes"][0]["unit"], "1")  # what reinit writes: no unit
        step = 0.5 * doc["snapshots"][0]["period"]  # the step period: half the stride period
        for across in ([], ["--across"]):
            fig = self.drawn_figure(plot_critical, [self.path("phase.json"), "-o", self.path("phase.png")] + across)
            ax = fig.axes[0]
            label = ax.get_ylabel() if across else ax.get_xlabel()
            self.assertEqual(label, "onset phase [step periods of %.3g s]" % step)
            self.assert_units(fig)
        # the bands figure: phi_c written as everywhere else, its axes with their units
        fig = self.drawn_figure(plot_critical, [self.path("bands.json"), "-o", self.path("bands_notation.png")])
        self.assert_notation(fig)
        self.assert_units(fig)
        self.assertTrue(fig.axes[0].get_ylabel().startswith(PHI_C + "_schedule.values[0] [rad]"),
                        fig.axes[0].get_ylabel())

    def test_curve_over_a_map_with_matching_axes(self):
        out = self.path("heat_curve.png")
        self.script("plot_heatmap.py", self.path("lattice.json"), "--critical", self.path("curve.json"), "-o", out)
        self.assert_png(out)
        r = self.script("plot_heatmap.py", self.path("adaptive.json"), "--critical", self.path("curve.json"),
                        "-o", self.path("heat_mismatch.png"), expect=2)
        self.assertIn("curve.json", r.stderr)
        self.assertIn("axes", r.stderr)
        self.assertFalse(os.path.exists(self.path("heat_mismatch.png")))

    def test_simulated_and_filled_cells(self):
        out = self.path("heat_simulated.png")
        self.script("plot_heatmap.py", self.path("adaptive.json"), "--simulated", "-o", out)
        self.assert_png(out)
        doc = rp.load_json(self.path("adaptive.json"))
        self.assertIn(False, doc["results"]["simulated"])
        # the full colour stays on the simulated cells only: less of it than without --simulated
        plain = self.path("heat_plain.png")
        self.script("plot_heatmap.py", self.path("adaptive.json"), "-o", plain)
        walk = rp.OUTCOME_COLORS["walking"]
        self.assertLess(color_fraction(out, walk), color_fraction(plain, walk))
        r = self.script("plot_heatmap.py", self.path("lattice.json"), "--simulated", "-o", self.path("x.png"),
                        expect=2)
        self.assertIn("lattice.json", r.stderr)
        self.assertIn("results.simulated", r.stderr)

    def test_bad_curves_are_exit_2(self):
        good = rp.load_json(self.path("curve.json"))
        cases = {
            "format": ("format", lambda c: c.__setitem__("format", "reinit-survival-map")),
            "no_axis": ("critical_axis.path", lambda c: c["critical_axis"].pop("path")),
            "fell": ("results[0].fell", lambda c: c["results"][0].__setitem__("fell", "high")),
            "status": ("results[1].status", lambda c: c["results"][1].__setitem__("status", "maybe")),
            "unfinished": ("results[0]", lambda c: c["results"].__setitem__(0, None)),
            "count": ("results", lambda c: c["results"].pop()),
            "islands": ("results[0].islands", lambda c: c["results"][0].__setitem__("islands", 3)),
            "at": ("results[0].pushes[0].onset.delay", lambda c: c["results"][0].pop("pushes[0].onset.delay")),
        }
        for name, (field, spoil) in cases.items():
            c = copy.deepcopy(good)
            spoil(c)
            bad = self.write_json("bad_curve_%s.json" % name, c)
            for script, args in (("plot_critical.py", [bad]),
                                 ("plot_heatmap.py", [self.path("lattice.json"), "--critical", bad])):
                r = self.script(script, *args, "-o", self.path("bad_curve.png"), expect=2)
                self.assertIn("bad_curve_%s.json" % name, r.stderr, name)
                self.assertIn(field, r.stderr, name)
        bands = rp.load_json(self.path("bands.json"))
        point = next(p for p in bands["results"] if p["bands"])
        point["bands"][0]["to"] = point["bands"][0]["from"] - 1
        self.write_json("bad_band.json", bands)
        r = self.script("plot_critical.py", self.path("bad_band.json"), "-o", self.path("bad_curve.png"), expect=2)
        self.assertIn("bands[0].to", r.stderr)
        self.assertFalse(os.path.exists(self.path("bad_curve.png")))


def synthetic_branch(lost=True):
    """A branch following the reinit-branch contract (what reinit branch writes)."""
    rows = []
    for i, v in enumerate([2000.0, 1500.0, 1000.0, 500.0]):
        r = {"index": i, "value": v,
             "walking": {"speed": 0.82 + 0.01 * i, "peak_torque_stance_per_weight": {"hip": 0.05, "knee": 0.07,
                                                                                   "ankle": 0.05}},
             "stability": {"dominant_modulus": 0.64 - 0.1 * i, "period": 1.03},
             "critical": {"phase": 0.5, "survived_N": 79.0 + 50 * i, "fell_N": 80.0 + 50 * i}}
        rows.append(r)
    rows.append({"index": 4, "value": 350.0, "lost": "no gait: the walker fell on the way from the previous value's gait"})
    doc = {"format": "reinit-branch", "param": "model.joints.k_r", "from": 2000, "to": 350, "steps": 4,
           "values": rows if lost else rows[:-1],
           "lost": {"value": 350.0, "reason": rows[-1]["lost"]} if lost else None,
           "ended": {"value": 350.0, "reason": rows[-1]["lost"]} if lost else None}
    return doc


class Branch(PlotTestBase):
    def test_branch_figure(self):
        src = self.write_json("branch.json", synthetic_branch())
        out = self.path("branch.png")
        self.script("plot_branch.py", src, "-o", out)
        self.assert_png(out)

    def test_branch_without_critical_push_and_not_lost(self):
        doc = synthetic_branch(lost=False)
        for r in doc["values"]:
            del r["critical"]
        src = self.write_json("branch_plain.json", doc)
        out = self.path("branch_plain.svg")
        self.script("plot_branch.py", src, "-o", out)
        self.assertTrue(os.path.isfile(out))

    def test_branch_modulus_on_a_log_axis_with_short_numbers_and_units(self):
        import re
        import plot_branch
        doc = synthetic_branch()
        reason = "a Floquet multiplier leaves the unit circle (|mu| = 8.77616653898698)"
        doc["values"].insert(4, {"index": 4, "value": 400.0, "lost": reason,
                                 "snapshot": {"period": 1.0522}, "walking": doc["values"][3]["walking"],
                                 "stability": {"dominant_modulus": 8.77616653898698, "period": 1.0522},
                                 "critical": {"phase": 0.5, "survived_N": 301.0, "fell_N": 302.0}})
        for i, r in enumerate(doc["values"][:4]):
            r["snapshot"] = {"period": 1.0306}
        doc["lost"] = {"value": 400.0, "reason": reason}
        src = self.write_json("branch_lost.json", doc)
        fig = self.drawn_figure(plot_branch, [src, "-o", self.path("branch_lost.png")])
        a_mu, a_push = fig.axes[0], fig.axes[1]
        self.assertEqual(a_mu.get_yscale(), "log")
        self.assertTrue([l for l in a_mu.lines if list(l.get_ydata()) == [1.0, 1.0]], "no |mu| = 1 line")
        self.assertIn("\u03bc| = 1: stability limit", " ".join(legend_texts(a_mu)))
        texts = figure_texts(fig)
        self.assertIn("(|\u03bc| = 8.776)", a_mu.get_title(loc="left"))
        for t in texts:
            self.assertIsNone(re.search(r"\d\.\d{5,}", t), t)
        # units: the parameter's from the field table, the onset phase's in step periods of the snapshots
        self.assertEqual(a_mu.get_xlabel(), "model.joints.k_r [N m/rad]")
        self.assertEqual(a_push.get_title(loc="left"), "at onset phase 0.5 [step periods of 0.515\u20130.526 s]")
        self.assert_units(fig)
        self.assert_notation(fig)
        # a parameter of phi_c in the notation of every figure
        doc["param"] = "model.posture.phi_c_normal"
        fig = self.drawn_figure(plot_branch, [self.write_json("branch_phi.json", doc), "-o", self.path("bp.png")])
        self.assertEqual(fig.axes[0].get_xlabel(), PHI_C_NORMAL.join(["model.posture.", " [rad]"]))
        self.assert_notation(fig)

    def test_not_a_branch_is_exit_2(self):
        src = self.write_json("not_branch.json",
                              synthetic_map(["walking"], [{"name": "f", "path": "pushes[0].force", "values": [0.0]}]))
        r = self.script("plot_branch.py", src, "-o", self.path("nb.png"), expect=2)
        self.assertIn("not a branch file", r.stderr)

    def test_bad_value_field_is_exit_2(self):
        doc = synthetic_branch()
        doc["values"][1]["walking"]["speed"] = "fast"
        src = self.write_json("bad_branch.json", doc)
        r = self.script("plot_branch.py", src, "-o", self.path("bb.png"), expect=2)
        self.assertIn("walking.speed", r.stderr)


def synthetic_calibration():
    """A calibration following the reinit-calibration contract (what reinit calibrate writes)."""
    def ev(crit, gain, hip=0.06, lost=None):
        if lost:
            return {"x": [400.0], "objective": 100.0, "lost": lost, "terms": {}}
        return {"x": [crit * 5.0], "objective": 0.1, "lost": None,
                "terms": {"critical_push": {"value": crit, "penalty": 0.0},
                          "phi_c_gain": {"value": gain, "penalty": 0.0},
                          "torques": {"value": {"hip": hip, "knee": 0.07, "ankle": 0.05}, "penalty": 0.0}}}
    evals = [ev(78.0, 1.6), ev(156.0, 1.33), ev(262.0, 1.05), ev(262.0, 1.39), ev(200.0, 1.2),
             ev(0, 0, lost="no gait: the walker fell before the sections repeated")]
    full = {"objective": 0.1, "feasible": True, "lost": None,
            "terms": {"critical_push": {"value": 262.0, "target": {"at_least": 280.0, "unit": "N"}},
                      "phi_c_gain": {"value": 1.39, "target": {"at_least": 1.8, "unit": "1"}},
                      "torques": {"value": {"hip": 0.06, "knee": 0.07, "ankle": 0.05},
                                  "target": {"at_most": {"hip": 0.15, "knee": 0.1, "ankle": 0.2}}}}}
    start = json.loads(json.dumps(full))
    start["terms"]["critical_push"]["value"] = 78.0
    start["terms"]["phi_c_gain"]["value"] = 1.6
    return {"format": "reinit-calibration", "evaluations": evals, "result": full, "start_point": {"eval": start}}


class Calibration(PlotTestBase):
    def test_tradeoff_figure(self):
        src = self.write_json("calibration.json", synthetic_calibration())
        out = self.path("calibration.png")
        self.script("plot_calibration.py", src, "-o", out)
        self.assert_png(out)
        self.script("plot_calibration.py", src, "--y", "torques.hip", "-o", self.path("calibration_hip.svg"))
        self.assertTrue(os.path.isfile(self.path("calibration_hip.svg")))

    def test_tradeoff_notation_and_units(self):
        import plot_calibration
        src = self.write_json("calibration_n.json", synthetic_calibration())
        fig = self.drawn_figure(plot_calibration, [src, "-o", self.path("calibration_n.png")])
        self.assertEqual(fig.axes[0].get_xlabel(), "critical push at %s [N]" % PHI_C_NORMAL)
        self.assert_notation(fig)
        self.assert_units(fig)

    def test_front(self):
        mod = importlib.import_module("plot_calibration")
        pts = [(78.0, 1.6), (156.0, 1.33), (262.0, 1.05), (262.0, 1.39), (200.0, 1.2)]
        self.assertEqual(mod.front(pts), [(78.0, 1.6), (262.0, 1.39)])

    def test_not_a_calibration_is_exit_2(self):
        src = self.write_json("not_calibration.json", synthetic_branch())
        r = self.script("plot_calibration.py", src, "-o", self.path("nc.png"), expect=2)
        self.assertIn("not a calibration file", r.stderr)

    def test_bad_term_value_is_exit_2(self):
        doc = synthetic_calibration()
        doc["evaluations"][1]["terms"]["phi_c_gain"]["value"] = "high"
        src = self.write_json("bad_calibration.json", doc)
        r = self.script("plot_calibration.py", src, "-o", self.path("bc.png"), expect=2)
        self.assertIn("evaluations[1].terms.phi_c_gain.value", r.stderr)


# two small mfpt runs on the same seeds: phi_c_normal and a table policy
MFPT_SMALL = {
    "start": "snapshot",
    "push_process": {"probability": 0.7, "force": {"uniform": [40, 140]}, "delay": {"uniform": [0.05, 0.25]},
                     "duration": 0.1, "max_steps": 5},
    "stop": {"duration": 8},
    "realisations": 6, "seed": 3,
}


class PolicyStudy(PlotTestBase):
    """plot_km.py and plot_basin_bars.py on reports of `reinit mfpt` and sampled maps of `reinit sweep`,
    and study_tools.py's summary of them."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        table = dict(MFPT_SMALL, phi_c_policy={"type": "table", "impulse": [0, 14], "phi_c": [-0.1, 0.1]})
        for name, cfg in (("normal", MFPT_SMALL), ("table", table)):
            cls.write_json("mfpt_%s_cfg.json" % name, cfg)
            cls.reinit("mfpt", cls.path("mfpt_%s_cfg.json" % name), "-o", cls.path("mfpt_%s.json" % name), "-j", "1")
        bars = dict(SWEEP_SAMPLED, sample={"n": 8, "seed": 4, "method": "sobol"})
        cls.write_json("basin_cfg.json", bars)
        cls.reinit("sweep", cls.path("basin_cfg.json"), "-o", cls.path("basin.json"), "-j", "1")

    def test_km_curves_of_two_reports(self):
        png = self.path("km.png")
        self.script("plot_km.py", self.path("mfpt_normal.json"), self.path("mfpt_table.json"), "--labels", "normal",
                    "table", "-o", png)
        self.assert_png(png)
        # the first report's curve is drawn in its colour
        import plot_km
        self.assertGreater(color_fraction(png, plot_km.COLORS[1]), 0.0)

    def test_km_footer_gives_each_report_its_own_provenance_clear_of_the_legend(self):
        import plot_km
        a, b = rp.load_json(self.path("mfpt_normal.json")), rp.load_json(self.path("mfpt_table.json"))
        self.assertNotEqual(a["config_hash"], b["config_hash"])
        fig = self.drawn_figure(plot_km, [self.path("mfpt_normal.json"), self.path("mfpt_table.json"),
                                          "--labels", "phi_c_normal", "table", "-o", self.path("km_footer.png")])
        footer = footer_of(fig)
        text = footer.get_text().replace("\u00a0", " ")
        self.assertIn("%s %s" % (PHI_C_NORMAL, a["config_hash"][:12]), text)
        self.assertIn("table %s" % b["config_hash"][:12], text)
        self.assertEqual(text.count("commit"), 1, text)  # the commit they share, once
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        ax = fig.axes[0]
        box = footer.get_window_extent(renderer)
        self.assertFalse(box.overlaps(ax.get_legend().get_window_extent(renderer)), "the footer overlaps the legend")
        self.assertFalse(box.overlaps(ax.xaxis.label.get_window_extent(renderer)))
        self.assert_notation(fig)
        self.assert_units(fig, unitless=("steps walked k", "P(still walking after k steps)"))
        # five reports on five configs, a long label reaching under the footer: each hash there, the
        # footer wrapped inside the figure and below the legend
        paths = [mfpt_report(self.path("km_%d.json" % i), "%d" % i * 16) for i in range(5)]
        fig = self.drawn_figure(plot_km, paths + ["--labels", "phi_c_normal", "constant_-0.0875", "table_fit", "linear",
                                                  "table_tuned on the 200 training realisations, 80 evaluations",
                                                  "-o", self.path("km_five.png")])
        footer = footer_of(fig)
        for i in range(5):
            self.assertIn("%d" % i * 12, footer.get_text())
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        box = footer.get_window_extent(renderer)
        self.assertGreaterEqual(box.x0, 0)
        self.assertFalse(box.overlaps(fig.axes[0].get_legend().get_window_extent(renderer)))

    def test_provenance_text_names_what_differs(self):
        one = {"reinit_version": "0.1.0", "git_commit": "830c9cd58474", "config_hash": "60fdf2072ef331c5"}
        self.assertEqual(rp.provenance_text(one), "reinit 0.1.0, commit 830c9cd584, config 60fdf2072ef3")
        self.assertEqual(rp.provenance_text([one, dict(one)], ["a", "b"]), rp.provenance_text(one))
        other = dict(one, config_hash="ae077d3a65595455")
        self.assertEqual(rp.provenance_text([one, other], ["a", "b"]).replace("\u00a0", " "),
                         "reinit 0.1.0, commit 830c9cd584; config: a 60fdf2072ef3, b ae077d3a6559")
        newer = dict(other, git_commit="1afdcffc8e11")
        self.assertEqual(rp.provenance_text([one, newer], ["a", "b"]).replace("\u00a0", " "),
                         "reinit 0.1.0; a: commit 830c9cd584, config 60fdf2072ef3; b: commit 1afdcffc8e, "
                         "config ae077d3a6559")

    def test_km_bad_input_is_exit_2(self):
        r = self.script("plot_km.py", self.path("basin.json"), "-o", self.path("km_bad.png"), expect=2)
        self.assertIn("not a reinit mfpt report", r.stderr)
        doc = rp.load_json(self.path("mfpt_normal.json"))
        doc["survival"]["s"][1] = "high"
        self.write_json("mfpt_badfield.json", doc)
        r = self.script("plot_km.py", self.path("mfpt_badfield.json"), "-o", self.path("km_bad.png"), expect=2)
        self.assertIn("survival.s[1]", r.stderr)
        r = self.script("plot_km.py", self.path("mfpt_normal.json"), "--labels", "a", "b", "-o",
                        self.path("km_bad.png"), expect=2)
        self.assertIn("--labels", r.stderr)
        self.assertFalse(os.path.exists(self.path("km_bad.png")))

    def test_basin_bars_with_wilson_intervals(self):
        png = self.path("bars.png")
        r = self.script("plot_basin_bars.py", self.path("basin.json"), self.path("basin.json"), "--labels", "a", "b",
                        "-o", png)
        self.assertIn("bars.png", r.stdout)
        self.assert_png(png)
        self.assertGreater(color_fraction(png, rp.OUTCOME_COLORS["walking"]), 0.001)

    def test_basin_bars_footer_per_map(self):
        import plot_basin_bars
        doc = rp.load_json(self.path("basin.json"))
        doc["config_hash"] = "0123456789abcdef"
        other = self.write_json("basin_other.json", doc)
        fig = self.drawn_figure(plot_basin_bars, [self.path("basin.json"), other, "--labels", "phi_c_normal", "b",
                                                  "-o", self.path("bars_footer.png")])
        text = footer_of(fig).get_text().replace("\u00a0", " ")
        self.assertIn("%s %s" % (PHI_C_NORMAL, rp.load_json(self.path("basin.json"))["config_hash"][:12]), text)
        self.assertIn("b 0123456789ab", text)
        self.assert_notation(fig)

    def test_basin_bars_need_a_sampled_map(self):
        grid = self.write_json("grid_cfg.json", SWEEP_WALKING)
        self.reinit("sweep", grid, "-o", self.path("grid_map.json"), "-j", "1")
        r = self.script("plot_basin_bars.py", self.path("grid_map.json"), "-o", self.path("bars_bad.png"), expect=2)
        self.assertIn("basin_stability", r.stderr)

    def test_study_summary_pairs_the_same_realisations(self):
        import study_tools
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            study_tools.main(["summary", "--reference", "normal", "--mfpt", "normal=" + self.path("mfpt_normal.json"),
                              "table=" + self.path("mfpt_table.json"), "--basin", "a=" + self.path("basin.json")])
        text = out.getvalue()
        a, b = rp.load_json(self.path("mfpt_table.json")), rp.load_json(self.path("mfpt_normal.json"))
        longer = sum(x["steps"] > y["steps"] for x, y in zip(a["records"], b["records"]))
        shorter = sum(x["steps"] < y["steps"] for x, y in zip(a["records"], b["records"]))
        self.assertIn("| %d / %d / %d |" % (longer, shorter, 6 - longer - shorter), text)
        self.assertIn("%.2f" % b["mfpt_steps"]["estimate"], text)
        self.assertEqual(study_tools.sign_test(0, 0), 1.0)
        self.assertAlmostEqual(study_tools.sign_test(0, 5), 2 / 32)
        self.assertAlmostEqual(study_tools.sign_test(3, 3), 1.0)



SHOCK = {"base": {"perturb": [{"onset": {"after": "time", "time": 0.3}}], "stop": {"duration": 8}},
         "radius": {"stop": 1.0, "tolerance": 0.02, "probes": 3}, "horizon": 4, "refine": {"best": 1, "maxeval": 3}}


class Shock(PlotTestBase):
    """plot_shock.py on reports of reinit shock: polar in 2-D, sorted radii in more."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        for name, coords, n in (("plane", ["xd1", "xd2"], 8), ("rates", ["xd3", "xd4", "xd5"], 6)):
            cls.write_json("cfg_shock_%s.json" % name, dict(SHOCK, coordinates=coords, directions=n))
            cls.reinit("shock", cls.path("cfg_shock_%s.json" % name), "-o", cls.path("shock_%s.json" % name), "-j", "2")

    def test_polar_in_a_plane_and_sorted_in_more(self):
        import plot_shock
        fig = self.drawn_figure(plot_shock, [self.path("shock_plane.json"), "-o", self.path("shock_plane.png")])
        ax = fig.axes[0]
        self.assertEqual(ax.name, "polar")
        doc = rp.load_json(self.path("shock_plane.json"))
        # the closed curve through every direction, in angle order, at its radius
        line = ax.lines[0]
        self.assertEqual(len(line.get_ydata()), len(doc["directions"]) + 1)
        self.assertEqual(sorted(line.get_ydata()[:-1]), sorted(d["radius"] for d in doc["directions"]))
        fig = self.drawn_figure(plot_shock, [self.path("shock_rates.json"), "-o", self.path("shock_rates.png")])
        self.assertNotEqual(fig.axes[0].name, "polar")
        self.assert_png(self.path("shock_rates.png"))

    def test_refuses_what_is_not_a_shock_report(self):
        self.write_json("not_shock.json", {"format": "reinit-critical-curve"})
        r = self.script("plot_shock.py", self.path("not_shock.json"), "-o", self.path("x.png"), expect=2)
        self.assertIn("not a reinit shock report", r.stderr)
        self.assertFalse(os.path.exists(self.path("x.png")))


SLICE = {"base": {"perturb": [{"onset": {"after": "time", "time": 0.3}}], "stop": {"duration": 8}},
         "axes": [{"path": "perturb[0].delta.xd1", "linspace": {"start": -0.3, "stop": 0.2, "count": 6}},
                  {"path": "perturb[0].delta.xd3", "linspace": {"start": -1, "stop": 1, "count": 5}}],
         "horizon": 4}


class BasinSlice(PlotTestBase):
    """plot_heatmap.py on a slice of state jumps: the steady gait (jump 0, 0) marked by itself,
    --mark for other points, a bad --mark refused."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.write_json("cfg_slice.json", SLICE)
        cls.reinit("sweep", cls.path("cfg_slice.json"), "-o", cls.path("slice.json"), "-j", "2")

    def stars(self, fig):
        return [l for l in fig.axes[0].lines if l.get_marker() == "*"]

    def test_steady_gait_marked_in_a_slice_of_jumps(self):
        import plot_heatmap
        fig = self.drawn_figure(plot_heatmap, [self.path("slice.json"), "-o", self.path("slice.png")])
        stars = self.stars(fig)
        self.assertEqual(len(stars), 1)
        self.assertEqual((list(stars[0].get_xdata()), list(stars[0].get_ydata())), ([0.0], [0.0]))
        fig = self.drawn_figure(plot_heatmap, [self.path("slice.json"), "-o", self.path("slice2.png"),
                                               "--mark", "0.5,-0.1", "--mark=-1,0.1"])
        self.assertEqual(sorted(float(l.get_xdata()[0]) for l in self.stars(fig)), [-1.0, 0.5])
        r = self.script("plot_heatmap.py", self.path("slice.json"), "-o", self.path("x.png"), "--mark", "1;2", expect=2)
        self.assertIn("--mark 1;2", r.stderr)


RESPONSE = {"start": "snapshot", "realisations": 12, "seed": 5, "stop": {"duration": 10},
            "push_process": {"probability": 1.0, "after": "any_bsp", "phase": {"uniform": [0.1, 0.4]},
                              "force": {"uniform": [20, 80]}, "duration": 0.1, "max_steps": 6},
            "phi_c_policy": {"type": "linear", "gains": {"xd1": -1.138, "x3": 1.0075, "phi1": -0.4426, "x2": -14.625}}}


class PolicyResponse(PlotTestBase):
    """plot_policy_response.py: one dot per push that a BSP followed, at the phi_c of that BSP."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.write_json("cfg_response.json", RESPONSE)
        cls.reinit("mfpt", cls.path("cfg_response.json"), "-o", cls.path("response.json"), "-j", "2")

    def test_one_dot_per_followed_push_at_its_phi_c(self):
        import plot_policy_response
        doc = rp.load_json(self.path("response.json"))
        want = sorted((p["force"], r["phi_c"][p["bsp"]]) for r in doc["records"] for p in r["pushes"]
                      if p["bsp"] < len(r["phi_c"]))
        fig = self.drawn_figure(plot_policy_response, [self.path("response.json"), "-o", self.path("response.png")])
        got = sorted(tuple(xy) for c in fig.axes[0].collections for xy in c.get_offsets().tolist())
        self.assertEqual(got, [tuple(w) for w in want])
        self.assertGreater(len(want), 12)
        r = self.script("plot_policy_response.py", self.path("cfg_response.json"), "-o", self.path("x.png"), expect=2)
        self.assertIn("not a reinit mfpt report", r.stderr)


class CriticalDtCheck(PlotTestBase):
    """plot_critical.py on a curve of reinit critical --dt-check: a grey cross per point at its
    boundary found again at dt/2."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.write_json("cfg_dtc.json", CRITICAL_PHASE)
        cls.reinit("critical", cls.path("cfg_dtc.json"), "--dt-check", "-o", cls.path("dtc.json"), "-j", "2")

    def test_a_cross_per_point_at_its_dt2_midpoint(self):
        import plot_critical
        doc = rp.load_json(self.path("dtc.json"))
        want = sorted(0.5 * (q["survived_dt2"] + q["fell_dt2"]) for q, r in zip(doc["numerical"]["points"], doc["results"])
                      if r["status"] == "boundary")
        fig = self.drawn_figure(plot_critical, [self.path("dtc.json"), "-o", self.path("dtc.png")])
        crosses = sorted(float(l.get_ydata()[0]) for l in fig.axes[0].lines if l.get_marker() == "x" and len(l.get_ydata()) == 1)
        self.assertEqual(crosses, want)
        self.assertTrue(any("at dt/2" in t.get_text() for t in fig.axes[0].get_legend().get_texts()))

if __name__ == "__main__":
    unittest.main()
