"""scripts/mutate.sh: its list applies to this tree (--check: every pattern exactly once), and its
run on a small made-up git repository, with tiny shell commands for configure, build and test,
reports each mutation as caught (with the failing test's name, parsed from a ctest-like
failure list), caught by a compile error, missed, or equivalent, with the exit code to match.

No build here: the real run (hours) is scripts/mutate.sh by hand; docs/testing.md."""

import datetime
import os
import shutil
import subprocess
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
SCRIPT = os.path.join(ROOT, "scripts", "mutate.sh")

# the made-up repository: two functions, a test that checks only one of them
CALC = """def add(a, b):
    return a + b


def sub(a, b):
    return a - b
"""
FAKE_TEST = """#!/bin/sh
# a ctest stand-in: checks add only, and prints ctest's failure list when it fails
if python3 -c 'import calc; assert calc.add(2, 3) == 5'; then
  echo "100% tests passed, 0 tests failed out of 1"
else
  printf 'The following tests FAILED:\\n\\t  1 - calc: add (2 + 3) works (Failed)      unit fast\\n'
  printf '\\t  2 - calc: add again (Timeout)\\nErrors while running CTest\\n'
  exit 8
fi
"""
MUTATIONS = """# the made-up repository's mutations
id: add-sign
file: calc.py
pattern: return a + b
replace: return a - b
reason: add subtracts

id: sub-swap
file: calc.py
pattern: return a - b
replace: return b - a
reason: sub's operands swapped (no test checks sub)

id: add-commute
file: calc.py
pattern: return a + b
replace: return b + a
reason: a + b is b + a
expect: equivalent

id: sub-syntax
file: calc.py
pattern: return a - b
replace: return a -
reason: does not compile
"""
FAKE = {
    # each command runs in the clone; the build "compiles" calc.py
    "MUTATE_CONFIGURE": 'mkdir -p "$MUTATE_BUILD_DIR" && echo configured > "$MUTATE_BUILD_DIR/configured"',
    "MUTATE_BUILD": 'test -f "$MUTATE_BUILD_DIR/configured" && python3 -m py_compile calc.py',
    "MUTATE_TEST": 'echo "mutation ${REINIT_MUTATION:-none}" >> "$MUTATE_BUILD_DIR/seen" && sh fake_test.sh',
}


def rows(report):
    """the table's rows by id: [file, reason, result, caught by]"""
    out = {}
    for line in report.splitlines():
        if line.startswith("| ") and not line.startswith("| id ") and not line.startswith("|---"):
            cells = [c.strip() for c in line.strip().strip("|").split(" | ")]
            out[cells[0]] = cells[1:]
    return out


class CheckTree(unittest.TestCase):
    def test_every_pattern_occurs_once_in_this_tree(self):
        if os.environ.get("REINIT_MUTATION"):
            self.skipTest("scripts/mutate.sh is running mutation %s: this tree is mutated on purpose"
                          % os.environ["REINIT_MUTATION"])
        r = subprocess.run(["bash", SCRIPT, "--check"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("every pattern occurs exactly once", r.stdout)

    def test_the_list_holds_the_required_mutations(self):
        r = subprocess.run(["bash", SCRIPT, "--list"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        ids = list(rows(r.stdout))
        self.assertGreaterEqual(len(ids), 32)
        # the four a past review found surviving the suite, and a lower-order production RK4
        for must in ("journal-self-checksum", "mfpt-event-flag", "walker-bsp-time", "cal-torque-ankle",
                     "rk4-half-step"):
            self.assertIn(must, ids)


class MadeUpRepo(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, self.dir, True)
        self.repo = os.path.join(self.dir, "repo")
        os.makedirs(self.repo)
        for name, text in (("calc.py", CALC), ("fake_test.sh", FAKE_TEST)):
            with open(os.path.join(self.repo, name), "w") as f:
                f.write(text)
        self.git("init", "-q")
        self.git("add", "calc.py", "fake_test.sh")
        self.git("commit", "-q", "-m", "calc")
        self.list = os.path.join(self.dir, "mutations.txt")
        with open(self.list, "w") as f:
            f.write(MUTATIONS)
        self.tmp = os.path.join(self.dir, "tmp")  # the script's scratch directories
        os.makedirs(self.tmp)

    def git(self, *args):
        return subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@example.org", "-C", self.repo] + list(args),
                              check=True, capture_output=True, text=True).stdout.strip()

    def run_mutate(self, *args, env=None):
        e = {k: v for k, v in os.environ.items() if not k.startswith("MUTATE_") and k != "REINIT_MUTATION"}
        e.update(FAKE)
        e["TMPDIR"] = self.tmp
        e.update(env or {})
        return subprocess.run(["bash", SCRIPT, "--root", self.repo, "--mutations", self.list] + list(args),
                              capture_output=True, text=True, env=e, cwd=self.dir)

    def test_the_report_says_caught_missed_compile_and_equivalent(self):
        report = os.path.join(self.dir, "report.md")
        r = self.run_mutate("--report", report)
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)  # sub-swap is missed
        t = rows(r.stdout)
        self.assertEqual(t["add-sign"][2], "caught")
        self.assertEqual(t["add-sign"][3], "calc: add (2 + 3) works, calc: add again")
        self.assertEqual(t["sub-swap"][2], "missed")
        self.assertEqual(t["sub-swap"][3], "")
        self.assertEqual(t["add-commute"][2], "equivalent")
        self.assertEqual(t["sub-syntax"][2], "caught (compile)")
        self.assertIn("build failed", t["sub-syntax"][3])
        self.assertEqual(t["add-sign"][:2], ["calc.py", "add subtracts"])
        self.assertIn("2 of 3 caught", r.stdout)  # the equivalent one not counted
        self.assertIn("1 equivalent mutant not counted", r.stdout)
        head = r.stdout.splitlines()[0]
        self.assertIn(datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d"), head)
        self.assertIn(self.git("rev-parse", "--short", "HEAD"), head)
        with open(report) as f:
            self.assertEqual(f.read(), r.stdout)
        # the repository itself untouched, the scratch clone removed
        self.assertEqual(self.git("status", "--porcelain"), "")
        self.assertEqual(os.listdir(self.tmp), [])

    def test_all_caught_exits_0_and_the_clone_is_reverted_between_mutations(self):
        r = self.run_mutate("--only", "add-commute,add-sign,add-commute", "--keep")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("1 of 1 caught", r.stdout)
        self.assertEqual(list(rows(r.stdout)), ["add-sign", "add-commute"])  # in the list's order
        kept = [line.split("kept: ", 1)[1].split(" ", 1)[0] for line in r.stderr.splitlines() if "kept: " in line]
        self.assertEqual(len(kept), 1, r.stderr)
        clone = os.path.join(kept[0], "src")
        self.assertEqual(subprocess.run(["git", "-C", clone, "status", "--porcelain", "--untracked-files=no"], capture_output=True,
                                        text=True).stdout.strip(), "")
        with open(os.path.join(clone, "build", "seen")) as f:  # the baseline, then each mutation
            self.assertEqual(f.read().split("\n")[:3], ["mutation none", "mutation add-sign", "mutation add-commute"])
        self.assertTrue(os.path.exists(os.path.join(kept[0], "logs", "add-sign.test.log")))
        shutil.rmtree(kept[0])

    def test_uncommitted_changes_are_not_in_the_clone(self):
        with open(os.path.join(self.repo, "calc.py"), "w") as f:  # add-sign no longer applies here
            f.write(CALC.replace("return a + b", "return (a + b)"))
        r = self.run_mutate("--only", "add-sign")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("NOT in the clone", r.stderr)
        self.assertIn("uncommitted changes not included", r.stdout)
        c = subprocess.run(["bash", SCRIPT, "--root", self.repo, "--mutations", self.list, "--check"],
                           capture_output=True, text=True)
        self.assertEqual(c.returncode, 1)
        self.assertIn("FAIL add-sign: the pattern occurs 0 times in calc.py", c.stdout)
        self.assertIn("FAIL add-commute", c.stdout)
        self.assertNotIn("sub-swap", c.stdout)

    def test_a_failing_baseline_stops_the_run(self):
        r = self.run_mutate(env={"MUTATE_TEST": 'printf "The following tests FAILED:\\n\\t  3 - flaky (Failed)\\n"; exit 8'})
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn("baseline: the suite fails without any mutation (flaky)", r.stderr)
        self.assertNotIn("[1/", r.stderr)
        self.assertEqual(r.stdout, "")

    def test_usage_errors_exit_2(self):
        for args in (["--jobs", "0"], ["--only", "nope"], ["--frobnicate"], ["--report"]):
            r = self.run_mutate(*args)
            self.assertEqual(r.returncode, 2, args)
        full = os.path.join(self.dir, "full")
        os.makedirs(os.path.join(full, "x"))
        r = self.run_mutate("--build-dir", full)
        self.assertEqual(r.returncode, 2)
        self.assertIn("not empty", r.stderr)

    def test_a_bad_list_is_refused(self):
        cases = (MUTATIONS.replace("reason: add subtracts\n", ""),            # a field missing
                 MUTATIONS.replace("id: sub-swap", "id: add-sign"),           # an id twice
                 MUTATIONS.replace("expect: equivalent", "expect: maybe"))   # an unknown expect
        for text in cases:
            with open(self.list, "w") as f:
                f.write(text)
            r = self.run_mutate("--check")
            self.assertEqual(r.returncode, 2, r.stdout + r.stderr)

    def test_the_same_text_as_replacement_fails_the_check(self):
        with open(self.list, "a") as f:
            f.write("\nid: nothing\nfile: calc.py\npattern: return a - b\nreplace: return a - b\nreason: none\n")
        r = self.run_mutate("--check")
        self.assertEqual(r.returncode, 1)
        self.assertIn("FAIL nothing: the replacement is the pattern itself", r.stdout)


if __name__ == "__main__":
    unittest.main()
