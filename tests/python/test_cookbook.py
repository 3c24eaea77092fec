"""docs/cookbook.md's recipes, run as the cookbook writes them.

Each recipe's ```sh blocks are taken from docs/cookbook.md and run by bash, one recipe per test,
in a temporary directory laid out like the repository root: `configs`, `scripts` and `tests` are
symbolic links to the checkout's, `reinit` on PATH is $REINIT_BINARY, and every output goes to
its `out/cookbook/` (the cookbook's commands write nowhere else: test_the_commands_write_only_to_
out_cookbook). A block right after the line `<!-- cookbook: not run ... -->` is shown, not run
(the Slurm submission). The runs use one thread (OMP_NUM_THREADS=1). Each test then checks what
the recipe answers: the outputs' shape and fields, the figure a PNG, and the printed answer
against the files it summarises. Run with
  REINIT_BINARY=build/release/reinit REINIT_SOURCE_DIR=. MPLBACKEND=Agg \
    /usr/bin/python3 -m unittest discover -s tests/python -p test_cookbook.py -v
"""

import json
import math
import os
import re
import shlex
import shutil
import struct
import subprocess
import tempfile
import unittest

SOURCE_DIR = os.environ.get("REINIT_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
COOKBOOK = os.path.join(SOURCE_DIR, "docs", "cookbook.md")
CONFIGS = os.path.join(SOURCE_DIR, "configs", "cookbook")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
SKIP = re.compile(r"^<!--\s*cookbook:\s*not run\b.*-->$")
PROGRESS = re.compile(r"^(sweep|critical|mfpt|optimize|branch): \d+/\d+ ")


class Block:
    def __init__(self, text, run):
        self.text, self.run = text, run


def recipes(text):
    """[(number, title, [Block])]: the sections `## N. title` of the cookbook and their sh blocks."""
    out = []
    heads = list(re.finditer(r"^## (\d+)\. (.+)$", text, re.M))
    for h, nxt in zip(heads, heads[1:] + [None]):
        body = text[h.end():nxt.start() if nxt else len(text)]
        blocks = []
        for m in re.finditer(r"^```sh\n(.*?)^```$", body, re.M | re.S):
            before = [ln.strip() for ln in body[:m.start()].split("\n") if ln.strip()]
            blocks.append(Block(m.group(1), not (before and SKIP.match(before[-1]))))
        out.append((int(h.group(1)), h.group(2), blocks))
    return out


def make_root(directory, binary):
    """directory laid out as the repository root for the recipes: links to the checkout's
    configs, scripts and tests, bin/reinit the binary, an empty out/cookbook."""
    os.makedirs(os.path.join(directory, "bin"), exist_ok=True)
    link = os.path.join(directory, "bin", "reinit")
    if not os.path.lexists(link):
        os.symlink(os.path.abspath(binary), link)
    for name in ("configs", "scripts", "tests"):
        p = os.path.join(directory, name)
        if not os.path.lexists(p):
            os.symlink(os.path.join(SOURCE_DIR, name), p)
    os.makedirs(os.path.join(directory, "out", "cookbook"), exist_ok=True)
    return directory


def recipe_env(root, threads=1):
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONDONTWRITEBYTECODE="1",
               PATH=os.path.join(root, "bin") + os.pathsep + os.environ.get("PATH", ""))
    env.pop("REINIT", None)  # slurm_submit.sh takes `reinit` on PATH
    if threads:
        env["OMP_NUM_THREADS"] = str(threads)
    return env


def answer_lines(stderr):
    """stderr without the progress lines."""
    return [ln for ln in stderr.splitlines() if not PROGRESS.match(ln)]


def png_ok(test, path):
    test.assertTrue(os.path.isfile(path), "%s not written" % path)
    test.assertGreater(os.path.getsize(path), 5000, path)
    with open(path, "rb") as f:
        head = f.read(24)
    test.assertEqual(head[:8], PNG_SIGNATURE, path)
    w, h = struct.unpack(">II", head[16:24])
    test.assertGreaterEqual(w, 400)
    test.assertGreaterEqual(h, 200)


def csv_rows(path):
    with open(path) as f:
        lines = f.read().splitlines()
    return [ln.split(",") for ln in lines[1:]], lines[0].split(",")


def load_config(name):
    with open(os.path.join(CONFIGS, name)) as f:
        return json.load(f)


class Cookbook(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.binary = os.environ.get("REINIT_BINARY") or os.path.join(SOURCE_DIR, "build", "release", "reinit")
        if not os.path.exists(cls.binary):
            raise AssertionError("set REINIT_BINARY to the reinit executable (got %r)" % cls.binary)
        with open(COOKBOOK) as f:
            cls.text = f.read()
        cls.recipes = {n: (title, blocks) for n, title, blocks in recipes(cls.text)}
        cls.tmp = tempfile.mkdtemp(prefix="reinit_cookbook_")
        cls.root = make_root(cls.tmp, cls.binary)
        cls.env = recipe_env(cls.root)

    @classmethod
    def tearDownClass(cls):
        if not os.environ.get("REINIT_KEEP_TEST_OUTPUT"):
            shutil.rmtree(cls.tmp, ignore_errors=True)

    def run_recipe(self, n):
        """Every runnable block of recipe n, in order; (stdout, answer lines of stderr)."""
        title, blocks = self.recipes[n]
        stdout, stderr = [], []
        for b in blocks:
            if not b.run:
                continue
            r = subprocess.run(["bash", "-euo", "pipefail", "-c", b.text], cwd=self.root, env=self.env,
                               capture_output=True, text=True, timeout=300)
            self.assertEqual(r.returncode, 0, "recipe %d (%s) failed (%d):\n%s\nstdout: %s\nstderr: %s"
                             % (n, title, r.returncode, b.text, r.stdout, r.stderr))
            stdout.append(r.stdout)
            stderr += answer_lines(r.stderr)
        return "".join(stdout), stderr

    def out(self, name):
        return os.path.join(self.root, "out", "cookbook", name)

    def load(self, name):
        with open(self.out(name)) as f:
            return json.load(f)

    def line(self, lines, pattern):
        """The groups of the one printed line matching pattern."""
        found = [m for m in (re.search(pattern, ln) for ln in lines) if m]
        self.assertEqual(len(found), 1, "%r in %s" % (pattern, lines))
        return found[0].groups()

    # ------------------------------------------------------------------ the document

    def test_nine_recipes_each_with_commands(self):
        self.assertEqual(sorted(self.recipes), list(range(1, 10)))
        for n, (title, blocks) in self.recipes.items():
            self.assertTrue(any(b.run for b in blocks), "recipe %d has no command the test runs" % n)
        skipped = [b.text for _, blocks in self.recipes.values() for b in blocks if not b.run]
        self.assertEqual(len(skipped), 1)
        self.assertIn("slurm_submit.sh", skipped[0])

    def test_every_cookbook_config_is_used_and_exists(self):
        commands = "\n".join(b.text for _, blocks in self.recipes.values() for b in blocks)
        named = set(re.findall(r"configs/cookbook/([\w.-]+\.json)", commands))
        shipped = {f for f in os.listdir(CONFIGS) if f.endswith(".json")}
        self.assertEqual(named, shipped)

    def test_the_commands_write_only_to_out_cookbook(self):
        writes = {"reinit": ("-o", "--output", "--csv", "-t", "--scenario"), "slurm_submit.sh": ("-o", "--out")}
        for n, (_, blocks) in self.recipes.items():
            for b in blocks:
                for cmd in b.text.replace("\\\n", " ").splitlines():
                    words = shlex.split(cmd)
                    if not words:
                        continue
                    prog = os.path.basename(words[0] if words[0] != "/usr/bin/python3" else words[1])
                    outputs = [v for o, v in zip(words, words[1:]) if o in writes.get(prog, ("-o", "--output"))]
                    if prog == "study_tools.py" and words[2] in ("set", "take"):  # set IN OUT, take IN PATH OUT
                        outputs.append(words[4] if words[2] == "set" else words[5])
                    for v in outputs:
                        ok = v.startswith("out/cookbook/") or (not b.run and v.startswith("$SCRATCH"))
                        self.assertTrue(ok, "recipe %d writes %s: %s" % (n, v, cmd))

    # ------------------------------------------------------------------ the recipes

    def test_1_critical_force_against_onset_phase(self):
        _, err = self.run_recipe(1)
        curve = self.load("critical_phase.json")
        cfg = load_config("critical_phase.json")
        phases = cfg["axes"][0]["values"]
        tol = cfg["axes"][1]["tolerance"]
        self.assertEqual(curve["format"], "reinit-critical-curve")
        self.assertEqual([r["pushes[0].onset.phase"] for r in curve["results"]], phases)
        for r in curve["results"]:
            self.assertEqual(r["status"], "boundary", r)
            self.assertTrue(0 < r["survived"] < r["fell"] <= r["survived"] + tol + 1e-9, r)
            self.assertIn(r["outcome"], ("fell_forward", "fell_backward", "diverged"))
        rows, head = csv_rows(self.out("critical_phase.csv"))
        self.assertEqual(len(rows), len(phases))
        self.assertEqual([float(x[head.index("survived")]) for x in rows],
                         [r["survived"] for r in curve["results"]])
        points, boundaries = self.line(err, r"^reinit: (\d+) points in .*: (\d+) with a boundary.*; "
                                            r"curve out/cookbook/critical_phase.json$")
        self.assertEqual((int(points), int(boundaries)), (len(phases), len(phases)))
        png_ok(self, self.out("critical_phase.png"))
        # the same on the calibrated reading: its model in the base, reached by continuation
        cal = self.load("critical_phase_calibrated_curve.json")
        with open(os.path.join(SOURCE_DIR, "configs", "paper_calibrated.json")) as f:
            model = json.load(f)["model"]
        self.assertEqual(cal["config"]["base"]["model"]["joints"]["k_r"], model["joints"]["k_r"])
        self.assertEqual(cal["markers"]["phi_c_normal"], model["posture"]["phi_c_normal"])
        stop = cfg["axes"][1]["linspace"]["stop"]
        for r in cal["results"]:
            self.assertIn(r["status"], ("boundary", "all_walk"))
            if r["status"] == "all_walk":  # every value walks: the interval's end, never a bracket
                self.assertEqual((r["survived"], r.get("fell")), (stop, None), r)
        n, boundary, all_walk = self.line(err, r"^reinit: (\d+) points in .*: (\d+) with a boundary, (\d+) walk "
                                               r"throughout.*calibrated_curve.json$")
        self.assertEqual(int(boundary), sum(r["status"] == "boundary" for r in cal["results"]))
        self.assertEqual(int(all_walk), sum(r["status"] == "all_walk" for r in cal["results"]))

    def test_2_phi_c_band_rescuing_a_push(self):
        _, err = self.run_recipe(2)
        curve = self.load("phi_c_band.json")
        ax = load_config("phi_c_band.json")["axes"][1]
        lo, hi = ax["linspace"]["start"], ax["linspace"]["stop"]
        normal = curve["markers"]["phi_c_normal"]
        self.assertEqual(len(curve["results"]), len(load_config("phi_c_band.json")["axes"][0]["values"]))
        for r in curve["results"]:
            self.assertEqual(r["status"], "bands", r)
            for b in r["bands"]:
                self.assertTrue(lo - 1e-9 <= b["from"] <= b["to"] <= hi + 1e-9, b)
                self.assertTrue(b["below"] is None or b["below"] < b["from"], b)
                self.assertTrue(b["above"] is None or b["above"] > b["to"], b)
            # every force of this config is beyond what phi_c_normal survives: no band holds it
            self.assertFalse(any(b["from"] - 1e-9 <= normal <= b["to"] + 1e-9 for b in r["bands"]), r)
        rows, _ = csv_rows(self.out("phi_c_band.csv"))
        self.assertEqual(len(rows), sum(len(r["bands"]) for r in curve["results"]))
        self.line(err, r"^reinit: (\d+) points in .*: (\d+) walking bands")
        png_ok(self, self.out("phi_c_band.png"))

    def test_3_survival_map_and_heatmap(self):
        _, err = self.run_recipe(3)
        m = self.load("survival_map.json")
        self.assertEqual(m["shape"], [17, 11])
        self.assertEqual(m["cells"], 187)
        outcomes = m["results"]["outcome"]
        self.assertEqual(len(outcomes), 187)
        self.assertTrue(set(outcomes) <= set(m["outcome_classes"]))
        walking = outcomes.count("walking")
        self.assertTrue(0 < walking < 187)
        cells, walk, nots = self.line(err, r"^reinit: (\d+) cells .*: (\d+) walking, (\d+) not")
        self.assertEqual((int(cells), int(walk), int(nots)), (187, walking, 187 - walking))
        rows, _ = csv_rows(self.out("survival_map.csv"))
        self.assertEqual(len(rows), 187)
        png_ok(self, self.out("survival_map.png"))

    def test_4_basin_stability_with_its_interval(self):
        _, err = self.run_recipe(4)
        m = self.load("basin.json")
        bs = m["basin_stability"]
        self.assertEqual(bs["n"], 200)
        w = bs["walking"]
        self.assertEqual(w["count"], m["results"]["outcome"].count("walking"))
        self.assertAlmostEqual(w["fraction"], w["count"] / 200)
        self.assertTrue(0 <= w["ci95"][0] < w["fraction"] < w["ci95"][1] <= 1, w)
        frac, lo, hi, n = self.line(err, r"^reinit: basin stability \(walking\) ([\d.]+), 95 % Wilson "
                                         r"interval \[([\d.]+), ([\d.]+)\] over (\d+) cells")
        self.assertEqual(int(n), 200)
        for printed, value in zip((frac, lo, hi), [w["fraction"]] + w["ci95"]):
            self.assertAlmostEqual(float(printed), value, places=4)
        png_ok(self, self.out("basin.png"))

    def check_paired_summary(self, stdout, names):
        """The study_tools summary table: one row per report, in order, the first the reference."""
        rows = [ln for ln in stdout.splitlines() if ln.startswith("| ") and not ln.startswith("| policy")]
        self.assertEqual([r.split("|")[1].strip() for r in rows], names)
        return rows

    def test_5_mfpt_phi_c_normal_against_a_policy(self):
        out, err = self.run_recipe(5)
        a, b = self.load("mfpt_normal.json"), self.load("mfpt_linear.json")
        ca, cb = load_config("mfpt.json"), load_config("mfpt_linear.json")
        # the same pushes: the configs differ only in the policy (and the comment)
        strip = lambda c: {k: v for k, v in c.items() if k not in ("phi_c_policy", "_comment")}
        self.assertEqual(strip(ca), strip(cb))
        for doc in (a, b):
            self.assertEqual(len(doc["records"]), 200)
            ms = doc["mfpt_steps"]
            self.assertTrue(ms["ci95"][0] <= ms["estimate"] <= ms["ci95"][1] <= 30, ms)
        # common random numbers: a realisation's first push is drawn the same under both (its
        # onset in seconds follows the BSP it comes after, which the policy may have moved)
        both = [(x, y) for x, y in zip(a["records"], b["records"]) if x["pushes"] and y["pushes"]]
        self.assertGreater(len(both), 100)
        drawn = lambda p: {k: v for k, v in p.items() if k != "onset"}
        for x, y in both:
            self.assertEqual(drawn(x["pushes"][0]), drawn(y["pushes"][0]))
        rows = self.check_paired_summary(out, ["phi_c_normal", "linear"])
        self.assertIn("%.2f" % a["mfpt_steps"]["estimate"], rows[0])
        self.assertIn("%.2f" % b["mfpt_steps"]["estimate"], rows[1])
        self.assertEqual(len([ln for ln in err if re.match(r"^reinit: 200 realisations", ln)]), 2)
        png_ok(self, self.out("mfpt.png"))

    def test_6_tune_a_policy_and_judge_it_held_out(self):
        out, err = self.run_recipe(6)
        t = self.load("tune.json")
        lo, hi = load_config("tune_table.json")["tune"]["phi_c"]
        self.assertEqual(t["policy"]["type"], "table")
        self.assertEqual(len(t["policy"]["phi_c"]), 3)
        self.assertTrue(all(lo <= v <= hi for v in t["policy"]["phi_c"]), t["policy"])
        self.assertTrue(t["tuned"]["matches_search"])
        self.assertLessEqual(t["tuned"]["objective"], t["baseline"]["objective"])
        self.assertEqual(self.load("policy_tuned.json"), t["policy"])
        held = self.load("heldout_tuned.json")
        self.assertEqual(held["config"]["seed"], load_config("mfpt.json")["seed"])
        self.assertNotEqual(held["config"]["seed"], t["config"]["seed"])  # not the training seed
        self.assertEqual(len(held["records"]), 200)
        self.check_paired_summary(out, ["phi_c_normal", "tuned"])
        mfpt, = self.line(err, r"^reinit: tuned policy: MFPT ([\d.]+) steps")
        self.assertAlmostEqual(float(mfpt), t["tuned"]["mfpt_steps"]["estimate"], places=1)
        png_ok(self, self.out("heldout.png"))

    def test_7_schedule_for_three_pushes_checked_as_a_scenario(self):
        _, err = self.run_recipe(7)
        s = self.load("schedule.json")
        opt = load_config("three_pushes.json")["optimize"]
        self.assertEqual(len(s["schedule"]), opt["window"]["length"])
        self.assertTrue(all(opt["lower"] <= v <= opt["upper"] for v in s["schedule"]), s["schedule"])
        self.assertTrue(s["verified"]["matches_search"])
        run = self.load("schedule_run.json")
        self.assertEqual(run["config"]["phi_c_schedule"]["values"], s["schedule"])
        for k in ("outcome", "t_end", "steps", "distance", "steps_to_recover", "min_hip_height"):
            self.assertEqual(run["result"][k], s["verified"]["result"][k], k)
        long = self.load("schedule_long_run.json")
        self.assertEqual(long["result"]["outcome"], s["long_run"]["outcome"])
        self.assertEqual(long["result"]["t_end"], s["long_run"]["result"]["t_end"])
        self.line(err, r"^reinit: best schedule \[([-\d., ]+)\] rad")
        png_ok(self, self.out("schedule.png"))

    def test_8_stability_along_a_parameter(self):
        _, err = self.run_recipe(8)
        b = self.load("branch.json")
        values = [v["value"] for v in b["values"]]
        self.assertEqual(values, [500, 450, 400, 350])
        first = b["values"][0]
        self.assertLess(first["stability"]["dominant_modulus"], 1)
        self.assertLess(first["critical"]["survived_N"], first["critical"]["fell_N"])
        per_value = [ln for ln in err if ln.startswith("reinit: model.joints.k_r = ")]
        self.assertEqual(len(per_value), len(values))
        for v, ln in zip(b["values"], per_value):
            if "stability" in v:
                self.assertIn("|mu| %.4f" % v["stability"]["dominant_modulus"], ln)
        # where the branch is lost, the row says why: a multiplier outside the unit circle, or
        # no gait; where it ends (no gait reached), that is the last value tried
        self.assertIsNotNone(b["lost"], "the recipe's range reaches the loss of the gait")
        row = next(v for v in b["values"] if v["value"] == b["lost"]["value"])
        self.assertTrue("stability" not in row or row["stability"]["dominant_modulus"] >= 1, row.get("stability"))
        if b["ended"]:
            self.assertEqual(b["ended"]["value"], values[-1])
            self.assertNotIn("stability", b["values"][-1])
        png_ok(self, self.out("branch.png"))

    def test_9_cluster_sweep_sized_split_and_merged(self):
        out, err = self.run_recipe(9)
        big = load_config("cluster_sweep_overnight.json")
        counts = [a["linspace"]["count"] if "linspace" in a else len(a["values"]) for a in big["axes"]]
        cells = re.findall(r"^cells: (\d+) \(this shard: (\d+)\)", out, re.M)
        self.assertEqual(cells[0], (str(math.prod(counts)), str(math.prod(counts))))  # the dry run
        self.assertEqual(cells[1], (str(math.prod(counts)), str(math.ceil(math.prod(counts) / 16))))  # --estimate
        self.assertIn("would run: sbatch", "\n".join(err))  # slurm_submit.sh --dry-run
        self.assertFalse(os.path.exists(self.out("overnight")), "a dry run wrote its output directory")
        self.assertEqual(cells[2], ("216", "108"))  # the small sweep, one shard of two
        merged, whole = self.load("cluster_map.json"), self.load("cluster_whole.json")
        for k in ("results", "axes", "shape", "cells", "config_hash", "cell_checksums"):
            self.assertEqual(merged[k], whole[k], k)
        for i in (0, 1):
            part = self.load("shard-%d-of-2.json" % i)
            self.assertEqual(part["cell_index"], list(range(i, 216, 2)))
        self.assertIn("compare_maps: equal", out)
        png_ok(self, self.out("cluster_map.png"))


if __name__ == "__main__":
    unittest.main()
