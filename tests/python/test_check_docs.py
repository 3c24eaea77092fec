"""scripts/check_docs.py on tiny docs written here, with a fake `reinit` (a shell script): a
claim that matches passes, a drifted one is reported with file:line, expected, got and the
command, claims sharing a command run it once, set=all claims run only with --all, and bad
markers exit 2. Also the comparison rules (digits written, tol, rtol, lists, strings, tables)."""

import contextlib
import io
import json
import os
import stat
import sys
import tempfile
import textwrap
import unittest

SOURCE_DIR = os.environ.get("REINIT_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SOURCE_DIR, "scripts"))

import check_docs as cd  # noqa: E402

# A fake reinit: `reinit simulate X -o FILE` writes a summary to FILE and a line to stderr, and
# counts its runs in FILE's directory's parent (runs.txt).
FAKE = """#!/bin/sh
out=""
while [ $# -gt 0 ]; do
  case "$1" in -o) out=$2; shift;; esac
  shift
done
echo run >> "$(dirname "$(dirname "$out")")/runs.txt"
echo '{"result": {"mean_speed": 0.82376, "steps": 77, "schedule": [-0.17087, 0.14993],
       "outcome": "walking"}, "rows": [[2000, 0.824, "lost"], [1000, 0.81, null]]}' > "$out"
echo "reinit: walking after 40.00 s: 77 BSPs, mean speed 0.824 m/s" >&2
"""


class Docs(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = self.tmp.name
        os.makedirs(os.path.join(self.root, "docs"))
        self.binary = os.path.join(self.root, "fake_reinit")
        with open(self.binary, "w") as fh:
            fh.write(FAKE)
        os.chmod(self.binary, os.stat(self.binary).st_mode | stat.S_IEXEC)
        self.keep = os.path.join(self.root, "keep")

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, name, text):
        with open(os.path.join(self.root, name), "w") as fh:
            fh.write(textwrap.dedent(text))

    def run_checker(self, *args):
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = cd.main(["--root", self.root, "--binary", self.binary, "--keep", self.keep]
                         + list(args))
        return rc, out.getvalue(), err.getvalue()

    def runs(self):
        path = os.path.join(self.keep, "runs.txt")
        if not os.path.exists(path):
            return 0
        with open(path) as fh:
            return fh.read().count("run")

    HEAD = """\
        # Walking

        <!-- check-cmd: id=walk cmd="reinit simulate configs/x.json -o {out} --flag" -->

        """

    def test_matching_claims_pass_and_share_one_run(self):
        self.write("docs/a.md", self.HEAD + """\
            It walks at 0.824 m/s <!-- check: id=speed cmd=@walk json=result.mean_speed expect=0.824 -->
            for 77 BSPs <!-- check: id=steps cmd=@walk json=result.steps expect=77 -->, the
            schedule [-0.1709, 0.1499] <!-- check: id=sched cmd=@walk json=result.schedule expect="[-0.1709, 0.1499]" -->,
            walking <!-- check: id=outcome cmd=@walk py="j['result']['outcome']" expect=walking -->,
            stderr 0.824 <!-- check: id=err cmd=@walk stderr="mean speed ([0-9.]+) m/s" expect=0.824 -->.
            """)
        rc, out, err = self.run_checker()
        self.assertEqual(rc, 0, out + err)
        self.assertIn("5 claim(s) from 1 command(s)", out)
        self.assertEqual(self.runs(), 1)

    def test_a_drifted_claim_is_reported(self):
        self.write("README.md", "# x\n\n" + textwrap.dedent(self.HEAD) + textwrap.dedent("""\
            It walks at 0.824 m/s <!-- check: id=speed cmd=@walk json=result.mean_speed expect=0.824 -->
            and recovers after 14 BSPs <!-- check: id=steps cmd=@walk json=result.steps expect=14 -->.
            """))
        rc, out, err = self.run_checker()
        self.assertEqual(rc, 1)
        self.assertIn("README.md:8: steps: expected 14, got 77", out)
        self.assertIn("command: reinit simulate configs/x.json", out)
        self.assertNotIn("speed", out.split("check_docs:")[0])

    def test_slow_claims_only_with_all(self):
        self.write("docs/a.md", """\
            <!-- check-cmd: id=slow cmd="reinit simulate slow.json -o {out}" set=all -->

            Slowly 77 BSPs <!-- check: id=slow_steps cmd=@slow json=result.steps expect=77 -->.
            """)
        rc, out, _ = self.run_checker()
        self.assertEqual((rc, self.runs()), (0, 0))
        self.assertIn("0 claim(s)", out)
        rc, out, _ = self.run_checker("--all")
        self.assertEqual((rc, self.runs()), (0, 1))
        self.assertIn("1 claim(s)", out)

    def test_table_claim(self):
        self.write("docs/a.md", self.HEAD + """\
            <!-- check: id=rows cmd=@walk py="j['rows']" expect=table -->

            | k_r | speed | note |
            |---|---|---|
            | 2000 | 0.824 | lost |
            | 1000 | 0.81 | anything |
            """)
        rc, out, err = self.run_checker()
        self.assertEqual(rc, 0, out + err)
        self.write("docs/a.md", self.HEAD + """\
            <!-- check: id=rows cmd=@walk py="j['rows']" expect=table -->

            | k_r | speed | note |
            |---|---|---|
            | 2000 | 0.823 | lost |
            | 1000 | 0.81 | x |
            """)
        rc, out, _ = self.run_checker()
        self.assertEqual(rc, 1)
        self.assertIn("row 0 col 1: doc '0.823', got 0.824", out)

    def test_failing_command_and_missing_value_are_reported(self):
        self.write("docs/a.md", """\
            <!-- check-cmd: id=bad cmd="false" -->

            Seven 7 <!-- check: id=seven cmd=@bad json=x expect=7 -->, eight 8 <!-- check: id=eight cmd=@walk2 json=nope expect=8 -->

            <!-- check-cmd: id=walk2 cmd="reinit simulate a.json -o {out}" -->
            """)
        rc, out, _ = self.run_checker()
        self.assertEqual(rc, 1)
        self.assertIn("seven: expected 7, got the command exited 1", out)
        self.assertIn("eight: expected 8, got no value: KeyError", out)

    def bad_marker(self, text):
        self.write("docs/a.md", text)
        rc, _, err = self.run_checker("--list")
        self.assertEqual(rc, 2)
        return err

    def test_bad_markers(self):
        self.assertIn("may not hold '--'", self.bad_marker(
            "x 7 <!-- check: id=a cmd=\"reinit simulate --stability\" json=x expect=7 -->\n"))
        self.assertIn("7 of expect not in the text", self.bad_marker(
            "x six <!-- check: id=a cmd=\"reinit simulate\" json=x expect=7 -->\n"))
        self.assertIn("no check-cmd with id nope", self.bad_marker(
            "x 7 <!-- check: id=a cmd=@nope json=x expect=7 -->\n"))
        self.assertIn("exactly one of", self.bad_marker(
            "x 7 <!-- check: id=a cmd=\"r\" json=x py=1 expect=7 -->\n"))
        self.assertIn("already used", self.bad_marker(
            "x 7 <!-- check: id=a cmd=\"r\" json=x expect=7 --> 7 <!-- check: id=a cmd=\"r\" json=x expect=7 -->\n"))
        self.assertIn("may not hold '|'", self.bad_marker(
            "| a | 7 <!-- check: id=a cmd=\"r | s\" json=x expect=7 --> |\n"))


class Compare(unittest.TestCase):
    def test_digits_written(self):
        self.assertTrue(cd.compare("0.824", 0.82376))
        self.assertTrue(cd.compare("0.824", 0.8245))
        self.assertFalse(cd.compare("0.824", 0.8246))
        self.assertTrue(cd.compare("77", 77))
        self.assertFalse(cd.compare("77", 78))
        self.assertTrue(cd.compare("1.652e4", 16523))
        self.assertFalse(cd.compare("1.652e4", 16530))
        self.assertTrue(cd.compare("210", "210"))  # a regex group is a string

    def test_tolerances(self):
        self.assertTrue(cd.compare("0.5", 0.5))
        self.assertFalse(cd.compare("0.5", 0.5000001, tol=0))
        self.assertTrue(cd.compare("100", 104, tol=5))
        self.assertTrue(cd.compare("100", 104, rtol=0.05))
        self.assertFalse(cd.compare("100", 106, tol=5, rtol=0.05))

    def test_lists_strings_bools(self):
        self.assertTrue(cd.compare("[-0.1709, 0.1499]", [-0.17087, 0.14993]))
        self.assertFalse(cd.compare("[-0.133, 0.133]", [-0.17087, 0.14993]))
        self.assertFalse(cd.compare("[1, 2]", [1, 2, 3]))
        self.assertTrue(cd.compare("fell_forward", "fell_forward"))
        self.assertFalse(cd.compare("fell_forward", "walking"))
        self.assertTrue(cd.compare("true", True))
        self.assertFalse(cd.compare("true", 1.5))
        self.assertTrue(cd.compare("null", None))
        self.assertFalse(cd.compare("3", None))

    def test_paths_and_maps(self):
        doc = {"a": {"b": [1, {"c": 5}]}, "l": [3, 4]}
        self.assertEqual(cd.get(doc, "a.b[1].c"), 5)
        self.assertEqual(cd.get(doc, "l[-1]"), 4)
        m = {"cells": 4, "shape": [2, 2],
             "axes": [{"path": "pushes[0].force", "values": [0, 10]},
                      {"path": "phi_c_schedule.values[0]", "values": [-0.1, 0.1]}],
             "results": {"outcome": ["walking", "fell_forward", "walking", "walking"]}}
        self.assertEqual(cd.walk_limit(m, "pushes[0].force", phi_c_schedule_values_0=-0.1), 10)
        self.assertIsNone(cd.walk_limit(m, "pushes[0].force", phi_c_schedule_values_0=0.1))
        self.assertEqual(cd.first_fall(m, "pushes[0].force", phi_c_schedule_values_0=0.1), 0)
        self.assertEqual(cd.count(m), 3)

    def test_set_config(self):
        with tempfile.TemporaryDirectory() as d:
            src, dst = os.path.join(d, "a.json"), os.path.join(d, "b.json")
            with open(src, "w") as fh:
                fh.write('{"horizon": 20, "axes": [{"probes": 8}], "base": {}}')
            self.assertEqual(cd.main(["set", src, dst, "horizon=10", "axes[0].probes=0",
                                      "base.stop.recovery_tolerance=0.15"]), 0)
            with open(dst) as fh:
                got = json.load(fh)
        self.assertEqual(got, {"horizon": 10, "axes": [{"probes": 0}],
                               "base": {"stop": {"recovery_tolerance": 0.15}}})

    def test_expand(self):
        cmd = cd.expand("reinit sweep a -o {out} && reinit merge {dir}/x; echo reinit", "/b/r", "/t")
        self.assertEqual(cmd, "/b/r sweep a -o /t/out.json && /b/r merge /t/x; echo reinit")


if __name__ == "__main__":
    unittest.main()
