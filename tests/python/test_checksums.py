"""Journals and shard outputs refuse an edited value (tracker issue #29, item 5).

For every kind of journal (sweep, adaptive sweep, critical, mfpt, branch, calibrate) a run of
reinit is stopped part way (SIGTERM, or SIGKILL where a graceful stop could race the end of the
run), one value of one finished entry of its journal is changed to another value that is in
range and of the same type (a distance 1.99 -> 2.24 m, a step count 8 -> 7, ...), and the same
command is run again: it must refuse to resume (non-zero exit, a message naming the journal and
the edited line). For every kind of shard output (sweep shard map, adaptive shard map, critical
shard curve, mfpt shard report) one value of one shard is changed the same way and `reinit merge`
must refuse it (non-zero exit, a message naming the shard file and the edited cell, point or
realisation).

Each kind has a control test next to its refusal test: the same file with the same entry
re-serialised by the same code but not edited is resumed (or merged) with exit 0. So a refusal
test cannot pass because of the harness (a journal this build does not accept, a shard set that
does not merge): only the one edited value differs between the two.

Every kind of journal and shard refuses such an edit (none is a known defect any more).

Run with
  REINIT_BINARY=build/release/reinit REINIT_SOURCE_DIR=. \
    /usr/bin/python3 -m unittest discover -s tests/python -v -k test_checksums
"""

import json
import os
import signal
import subprocess
import time
import unittest

from reinit_testlib import ScratchCase  # noqa: E402




def compact(obj):
    """One JSON line as reinit writes them (no spaces; key order kept)."""
    return json.dumps(obj, separators=(",", ":"), ensure_ascii=False)


# a sweep base whose cells are cheap (a few seconds of walking): a 0.1 s push 0.1 s after the
# first left BSP, phi_c of the next BSP set by the schedule; 160 N falls, 0 N walks
CHEAP_BASE = {
    "start": "snapshot",
    "pushes": [{"force": 0.0, "duration": 0.1, "onset": {"after": "left_bsp", "index": 0, "delay": 0.1}}],
    "phi_c_schedule": {"reference": "push", "push": 0, "values": [-0.1]},
    "stop": {"duration": 6.0},
}


def grid_sweep(forces, phis):
    return {"base": CHEAP_BASE, "horizon": 3,
            "axes": [{"name": "push force", "path": "pushes[0].force", "linspace": forces},
                     {"name": "phi_c after the push", "path": "phi_c_schedule.values[0]", "linspace": phis}]}


# big enough that the run is still going when its journal holds a few entries (0.3-1 s)
SWEEP_LONG = grid_sweep({"start": 0, "stop": 200, "count": 400}, {"start": -0.2, "stop": 0.0, "count": 3})
ADAPTIVE_LONG = dict(grid_sweep({"start": 0, "stop": 200, "count": 201}, {"start": -0.3, "stop": 0.1, "count": 41}),
                     adaptive={"initial": [11, 5]})
CRITICAL_LONG = {
    "base": CHEAP_BASE, "horizon": 3,
    "axes": [{"name": "phi_c after the push", "path": "phi_c_schedule.values[0]",
              "linspace": {"start": -0.3, "stop": 0.1, "count": 120}},
             {"name": "push force", "path": "pushes[0].force", "critical": True,
              "linspace": {"start": 0, "stop": 200}, "tolerance": 2, "probes": 3}],
}
# a harsh push process: most realisations fall within a few steps
MFPT_LONG = {
    "start": "snapshot",
    "push_process": {"probability": 0.5, "after": "any_bsp", "phase": {"uniform": [0.05, 0.5]},
                     "force": {"uniform": [20, 80]}, "direction": "backward", "duration": 0.1,
                     "shape": "square", "max_steps": 12},
    "stop": {"duration": 8.0},
    "realisations": 600, "seed": 3,
}
# the small versions, for shards
SWEEP_SMALL = grid_sweep({"start": 0, "stop": 160, "count": 3}, {"start": -0.2, "stop": 0.0, "count": 2})
ADAPTIVE_SMALL = dict(grid_sweep({"start": 0, "stop": 160, "count": 9}, {"start": -0.3, "stop": 0.1, "count": 5}),
                      adaptive={"initial": [3, 3]})
CRITICAL_SMALL = dict(CRITICAL_LONG, axes=[dict(CRITICAL_LONG["axes"][0], linspace={"start": -0.3, "stop": 0.0, "count": 4}),
                                           CRITICAL_LONG["axes"][1]])
MFPT_SMALL = dict(MFPT_LONG, realisations=12)
# one CPG gain scale searched for a speed target (as tests/calibrate_test.cpp's tiny calibration):
# every evaluation is a snapshot and 2 s of walking, about 0.07 s
CALIBRATE = {
    "scenario": {"start": "snapshot"},
    "parameters": [{"name": "cpg_gain_scale", "scale": True, "lower": 0.9, "upper": 1.2,
                    "path": "model.joints.p1, model.joints.p2, model.joints.p3, model.joints.p4, model.joints.p5, model.joints.p6"}],
    "targets": {"critical_push": {"weight": 0}, "torques": {"weight": 0}, "phi_c_gain": {"weight": 0},
                "successive": {"weight": 0}, "speed": {"weight": 1, "min": 1.0, "max": 1.5}},
    "search": {"local_algorithm": "LN_SBPLX", "maxeval": 1, "local_maxeval": 10, "starts": 1, "seed": 1},
    "evaluation": {"summary_duration": 2, "stability": False},
}


class ReinitCase(ScratchCase):
    """The scratch directory and the reinit binary (a mixin of unittest.TestCase: the cases
    below name TestCase last, so that these bases are not collected as tests themselves)."""
    tmp_prefix = "reinit_checksums_"

    @classmethod
    def run_reinit(cls, args, check=True):
        r = subprocess.run([cls.binary] + list(args), capture_output=True, text=True, timeout=300, cwd=cls.tmp)
        if check and r.returncode != 0:
            raise AssertionError("reinit %s failed (%d): %s" % (" ".join(args), r.returncode, r.stderr[-2000:]))
        return r


class JournalCase(ReinitCase):
    """One kind of journal: a stopped run's journal, one entry edited, resumed.

    Subclasses give the command (ARGS: everything but -o), the config (CONFIG, written to
    config.json), how the run is stopped (SIGNAL), how many entries the journal must hold
    before it is (ENTRIES), which entry to edit (pick) and how (edit), and how the resumed
    output reports the entries it took from the journal (resumed)."""
    CONFIG = None
    ARGS = ()
    SIGNAL = signal.SIGTERM
    ENTRIES = 2

    @classmethod
    def prepare(cls):
        """The inputs of the command, in the test's directory."""
        cls.write_json("config.json", cls.CONFIG)

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.prepare()
        cls.out = cls.path("out.json")
        cls.journal = cls.out + ".journal"
        text = cls.stopped_run()
        lines = text.split("\n")
        cls.header, entries = lines[0], [l for l in lines[1:] if l]
        cls.entries = len(entries)
        if cls.entries < cls.ENTRIES:
            raise AssertionError("the stopped run's journal holds %d entries, want %d" % (cls.entries, cls.ENTRIES))
        k = cls.pick([json.loads(l) for l in entries])
        cls.line_no = k + 2  # the header is line 1
        entry = json.loads(entries[k])
        before = compact(entry)
        cls.edited_entry = cls.edit(json.loads(before))
        after = compact(cls.edited_entry)
        if after == before:
            raise AssertionError("the edit changed nothing")
        cls.control_text = "\n".join([cls.header] + entries[:k] + [before] + entries[k + 1:]) + "\n"
        cls.edited_text = "\n".join([cls.header] + entries[:k] + [after] + entries[k + 1:]) + "\n"
        # the edited text differs from the control in that one line only
        diff = [(a, b) for a, b in zip(cls.control_text.split("\n"), cls.edited_text.split("\n")) if a != b]
        assert len(diff) == 1, diff

    @classmethod
    def command(cls):
        return list(cls.ARGS) + ["-o", cls.out]

    @classmethod
    def stopped_run(cls):
        """The command run until its journal holds ENTRIES entries, then sent SIGNAL; the journal's text."""
        for p in (cls.out, cls.journal):
            if os.path.exists(p):
                os.remove(p)
        proc = subprocess.Popen([cls.binary] + cls.command(), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True, cwd=cls.tmp)
        deadline = time.monotonic() + 120
        try:
            while proc.poll() is None and time.monotonic() < deadline:
                try:
                    with open(cls.journal) as f:
                        if f.read().count("\n") >= cls.ENTRIES + 1:
                            proc.send_signal(cls.SIGNAL)
                            break
                except FileNotFoundError:
                    pass
                time.sleep(0.002)
            _, err = proc.communicate(timeout=300)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
        if not os.path.exists(cls.journal):
            raise AssertionError("reinit %s ended (exit %d) before it could be stopped with %d journal entries: "
                                 "make its config bigger\n%s" % (" ".join(cls.command()), proc.returncode,
                                                                cls.ENTRIES, err[-1000:]))
        with open(cls.journal) as f:
            text = f.read()
        # a SIGKILL may leave a torn last line (reinit drops it on resume): keep whole lines
        return text[:text.rfind("\n") + 1]

    def resume_with(self, text):
        with open(self.journal, "w") as f:
            f.write(text)
        if os.path.exists(self.out):
            os.remove(self.out)
        return self.run_reinit(self.command(), check=False)

    def test_unedited_journal_resumes(self):
        r = self.resume_with(self.control_text)
        self.assertEqual(r.returncode, 0, r.stderr[-2000:])
        with open(self.out) as f:
            doc = json.load(f)
        self.assertGreaterEqual(self.resumed(doc), self.entries, "the resumed run did not take the journal's entries")

    def check_edit_refused(self):
        r = self.resume_with(self.edited_text)
        shown = ""
        if r.returncode == 0 and os.path.exists(self.out):
            with open(self.out) as f:
                shown = self.shown(json.load(f))
        self.assertNotEqual(r.returncode, 0, "resume accepted line %d edited%s: %s"
                            % (self.line_no, shown, compact(self.edited_entry)[:300]))
        self.assertIn(os.path.basename(self.journal), r.stderr)
        self.assertIn("line %d" % self.line_no, r.stderr)
        with open(self.journal) as f:
            self.assertEqual(f.read(), self.edited_text, "a refused journal is left as it is")

    def shown(self, doc):
        return ""


class SweepLineEdit:
    """Sweep-format journal lines ({"i": cell, "o", "b", "t", "d": distance, "h", "r", "n", "c"}):
    the distance of the first cell that has one, 0.25 m longer."""

    @staticmethod
    def pick(entries):
        return next(k for k, e in enumerate(entries) if isinstance(e.get("d"), float))

    @staticmethod
    def edit(e):
        e["d"] = e["d"] + 0.25
        return e

    @staticmethod
    def resumed(doc):
        return doc["run"]["cells_resumed"]


class SweepJournal(SweepLineEdit, JournalCase, unittest.TestCase):
    CONFIG = SWEEP_LONG
    ARGS = ("sweep", "config.json", "-j", "1")

    def test_edited_journal_is_refused(self):
        self.check_edit_refused()


class AdaptiveSweepJournal(SweepLineEdit, JournalCase, unittest.TestCase):
    CONFIG = ADAPTIVE_LONG
    ARGS = ("sweep", "config.json", "-j", "1")

    def test_edited_journal_is_refused(self):
        self.check_edit_refused()


class CriticalJournal(SweepLineEdit, JournalCase, unittest.TestCase):
    CONFIG = CRITICAL_LONG
    ARGS = ("critical", "config.json", "-j", "1")

    def test_edited_journal_is_refused(self):
        self.check_edit_refused()


class MfptRecordEdit:
    """An mfpt record: the first fallen realisation with steps >= 2 fell one step earlier
    (steps 8 -> 7: the estimator's input)."""

    @staticmethod
    def pick(records):
        return next(k for k, r in enumerate(records) if not r["censored"] and r["steps"] >= 2)

    @staticmethod
    def edit(r):
        r["steps"] = r["steps"] - 1
        return r


class MfptJournal(MfptRecordEdit, JournalCase, unittest.TestCase):
    CONFIG = MFPT_LONG
    ARGS = ("mfpt", "config.json", "-j", "1")

    @staticmethod
    def resumed(doc):
        return doc["run"]["cells_resumed"]

    def test_edited_journal_is_refused(self):
        self.check_edit_refused()


class BranchJournal(JournalCase, unittest.TestCase):
    """Two values of k_r: 2000 (the default gait, about 1.5 s with its stability block) and 100
    (no gait: lost at once). SIGKILL once the first is journalled: SIGTERM is honoured only
    between values, and the second ends the run too soon to be caught."""
    ARGS = ("branch", "scenario.json", "--param", "model.joints.k_r", "--from", "2000", "--to", "100",
            "--steps", "1", "--duration", "1")
    SIGNAL = signal.SIGKILL
    ENTRIES = 1

    @classmethod
    def prepare(cls):
        cls.write_json("scenario.json", {"start": "snapshot"})

    @staticmethod
    def pick(entries):
        return 0

    @staticmethod
    def edit(e):  # the summary run's speed, 0.816 -> 0.826 m/s
        e["row"]["walking"]["speed"] = e["row"]["walking"]["speed"] + 0.01
        return e

    @staticmethod
    def resumed(doc):
        return doc["run"]["values_resumed"]

    def shown(self, doc):
        return " (the branch written has values[0].walking.speed %r)" % doc["values"][0]["walking"]["speed"]

    # each branch journal line carries its checksum, which a resume checks
    def test_edited_journal_is_refused(self):
        self.check_edit_refused()


class CalibrateJournal(JournalCase, unittest.TestCase):
    CONFIG = CALIBRATE
    ARGS = ("calibrate", "config.json", "--threads", "1", "-q")

    @staticmethod
    def pick(entries):
        return 0

    @staticmethod
    def edit(e):  # the start point's objective, 0.0213 -> 0.0313
        e["eval"]["objective"] = e["eval"]["objective"] + 0.01
        return e

    @staticmethod
    def resumed(doc):
        return doc["run"]["evaluations_cached"]

    def shown(self, doc):
        return " (the calibration written has start_point.eval.objective %r)" % doc["start_point"]["eval"]["objective"]

    # each calibrate journal line carries its checksum, which a resume checks
    def test_edited_journal_is_refused(self):
        self.check_edit_refused()


class ShardCase(ReinitCase):
    """One kind of shard output: two shards, one value of shard 0 edited, merged.

    Subclasses give the command (ARGS, with config.json), the config, which entry of shard 0's
    document to edit and how (edit(doc) -> a label naming the entry as merge should, e.g.
    "cell 3")."""
    CONFIG = None
    ARGS = ()

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.write_json("config.json", cls.CONFIG)
        cls.shards = []
        for i in range(2):
            p = cls.path("shard%d.json" % i)
            cls.run_reinit(list(cls.ARGS) + ["--shard", "%d/2" % i, "-o", p])
            cls.shards.append(p)
        with open(cls.shards[0]) as f:
            doc = json.load(f)
        cls.control = cls.write_json("shard0_control.json", doc)  # re-serialised, not edited
        cls.label = cls.edit(doc)
        cls.edited = cls.write_json("shard0_edited.json", doc)
        with open(cls.control) as a, open(cls.edited) as b:
            assert a.read() != b.read()

    def shown(self, merged):
        return ""

    def merge(self, first):
        out = self.path("merged.json")
        if os.path.exists(out):
            os.remove(out)
        return self.run_reinit(["merge", "-o", out, first, self.shards[1]], check=False), out

    def test_unedited_shards_merge(self):
        r, out = self.merge(self.control)
        self.assertEqual(r.returncode, 0, r.stderr[-2000:])
        self.assertTrue(os.path.exists(out))

    def check_edit_refused(self):
        r, out = self.merge(self.edited)
        shown = ""
        if r.returncode == 0:
            with open(out) as f:
                shown = self.shown(json.load(f))
        self.assertNotEqual(r.returncode, 0, "merge accepted shard 0 with %s edited%s" % (self.label, shown))
        self.assertIn("shard0_edited.json", r.stderr)
        self.assertIn(self.label, r.stderr)
        self.assertFalse(os.path.exists(out))


class MapDistanceEdit:
    """A shard map's results: the distance of its first own cell that has one, 0.25 m longer."""

    @staticmethod
    def edit(doc):
        res = doc["results"]
        k = next(k for k, d in enumerate(res["distance"]) if isinstance(d, float))
        res["distance"][k] += 0.25
        cell = doc["cell_index"][k] if "cell_index" in doc else k
        return "cell %d" % cell


class SweepShardMap(MapDistanceEdit, ShardCase, unittest.TestCase):
    CONFIG = SWEEP_SMALL
    ARGS = ("sweep", "config.json", "-j", "1")

    def test_edited_shard_is_refused(self):
        self.check_edit_refused()


class AdaptiveShardMap(MapDistanceEdit, ShardCase, unittest.TestCase):
    CONFIG = ADAPTIVE_SMALL
    ARGS = ("sweep", "config.json", "-j", "1")

    def test_edited_shard_is_refused(self):
        self.check_edit_refused()


class CriticalShardCurve(ShardCase, unittest.TestCase):
    CONFIG = CRITICAL_SMALL
    ARGS = ("critical", "config.json", "-j", "1")

    @classmethod
    def edit(cls, doc):
        # the first boundary point's largest walking force one lattice step lower: a value of
        # the lattice, inside [start, stop]
        step = doc["critical_axis"]["step"]
        p = next(p for p, r in enumerate(doc["results"]) if isinstance(r, dict) and r["status"] == "boundary")
        r = doc["results"][p]
        r["survived"] = r["survived"] - step
        assert doc["critical_axis"]["start"] <= r["survived"] <= doc["critical_axis"]["stop"]
        cls.edited_point = p
        return "point %d" % p

    def shown(self, merged):
        r = merged["results"][self.edited_point]
        return " (the merged curve has survived %r, fell %r at point %d)" % (r["survived"], r["fell"], self.edited_point)

    # a critical curve keeps a checksum per point (point_checksums), which merge checks
    def test_edited_shard_is_refused(self):
        self.check_edit_refused()


class MfptShardReport(ShardCase, unittest.TestCase):
    CONFIG = MFPT_SMALL
    ARGS = ("mfpt", "config.json", "-j", "1")

    @staticmethod
    def edit(doc):
        k = MfptRecordEdit.pick(doc["records"])
        MfptRecordEdit.edit(doc["records"][k])
        return "realisation %d" % doc["records"][k]["index"]

    def shown(self, merged):
        r, out = self.merge(self.control)
        with open(out) as f:
            true = json.load(f)["mfpt_steps"]["estimate"]
        return " (the merged MFPT is %r steps; from the unedited shards %r)" % (merged["mfpt_steps"]["estimate"], true)

    # an mfpt report keeps a checksum per record (record_checksums), which merge checks, with the
    # record's values against its config and every realisation present once
    def test_edited_shard_is_refused(self):
        self.check_edit_refused()


if __name__ == "__main__":
    unittest.main()
