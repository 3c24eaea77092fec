"""reinit's estimators against independent computations (tracker issue #29, item 2).

- MFPT (`reinit mfpt`): the Kaplan-Meier table, the restricted mean survival time in steps and
  in seconds, their standard errors and 95 % intervals are computed again here from the
  report's own records, by a few lines written from the textbook formulas (Kaplan & Meier 1958;
  Greenwood's variance; the log-log band of Kalbfleisch & Prentice; the restricted mean and its
  variance as in Klein & Moeschberger, Survival Analysis, 2nd ed. 2003, section 4.5), not by
  calling reinit's code. The case has ties and interior censoring (asserted): the censoring comes
  from `stop.duration` (a walker still walking at 5.3 s is censored at the BSPs it walked, fewer
  than max_steps) and from `max_steps` (censored at various seconds).
- Those few lines are themselves checked against published numbers first: the 6-MP arm of
  Freireich's leukaemia trial (Gehan 1965), the textbook example with ties and interior
  censoring.
- Wilson score intervals: the closed form here and a sampled sweep's basin_stability intervals
  against Newcombe (1998).
- Basin stability: a sampled sweep over the values of a tiny grid agrees, cell by cell and in
  its fractions, with the grid run in full.

Run with
  REINIT_BINARY=build/release/reinit REINIT_SOURCE_DIR=. \
    /usr/bin/python3 -m unittest discover -s tests/python -v -k test_estimators
"""

import collections
import json
import math
import os
import subprocess
import unittest

from reinit_testlib import ScratchCase  # noqa: E402

Z95 = 1.959963984540054  # the two-sided 95 % normal quantile, Phi^-1(0.975)




# ---------------------------------------------------------------- independent estimators

def kaplan_meier(times, events):
    """The product-limit table, one row per distinct time t (ascending): n = #{time >= t} at
    risk (a censoring at t is at risk at t: at a tie, falls come before censorings), d falls and
    c censorings at t, S = prod over t_j <= t of (1 - d_j / n_j), and Greenwood's sum
    V = sum over t_j <= t of d_j / (n_j (n_j - d_j)) (Var S = S^2 V; infinite once S is 0)."""
    rows, s, v = [], 1.0, 0.0
    for t in sorted(set(times)):
        n = sum(1 for x in times if x >= t)
        d = sum(1 for x, e in zip(times, events) if x == t and e)
        c = sum(1 for x, e in zip(times, events) if x == t and not e)
        if d:
            s *= 1.0 - d / n
            v = v + d / (n * (n - d)) if d < n else math.inf
        rows.append({"t": t, "n": n, "d": d, "c": c, "S": s, "V": v})
    return rows


def km_at(rows, t):
    """(S, V) just after t: the last row at or before t; (1, 0) before the first."""
    s, v = 1.0, 0.0
    for r in rows:
        if r["t"] <= t:
            s, v = r["S"], r["V"]
    return s, v


def loglog_band(s, v, z=Z95):
    """The 95 % band on the log(-log S) scale (Kalbfleisch & Prentice 1980; Klein & Moeschberger
    eq. 4.3.2): theta = exp(z sqrt(V) / log S), [S^(1/theta), S^theta]. At S = 1 (no fall yet)
    and S = 0 the band is the point itself."""
    if s >= 1.0 or s <= 0.0 or not math.isfinite(v):
        return s, s
    theta = math.exp(z * math.sqrt(v) / math.log(s))
    return s ** (1.0 / theta), s ** theta


def area_under(rows, a, b):
    """The integral of the right-continuous step function S from a to b."""
    cuts = sorted(set([a, b] + [r["t"] for r in rows if a < r["t"] < b]))
    return sum(km_at(rows, x)[0] * (y - x) for x, y in zip(cuts, cuts[1:]))


def restricted_mean(rows, tau, z=Z95):
    """Klein & Moeschberger section 4.5: mu = integral of S from 0 to tau, Var mu = sum over
    fall times t_j <= tau of A_j^2 d_j / (n_j (n_j - d_j)), A_j the integral of S from t_j to
    tau (a time where everyone at risk falls adds nothing: A_j = 0 there). Returns
    (estimate, se, [lo, hi]) with the normal interval, its lower end cut at 0."""
    est = area_under(rows, 0.0, tau)
    var = sum(area_under(rows, r["t"], tau) ** 2 * r["d"] / (r["n"] * (r["n"] - r["d"]))
              for r in rows if r["d"] and r["t"] <= tau and r["d"] < r["n"])
    se = math.sqrt(var)
    return est, se, [max(0.0, est - z * se), est + z * se]


def wilson(k, n, z=Z95):
    """Wilson's score interval (Wilson 1927), the roots in p of (p - k/n)^2 = z^2 p (1 - p) / n:
    (k/n + z^2/2n -+ z sqrt(k/n (1 - k/n) / n + z^2 / 4n^2)) / (1 + z^2/n)."""
    p = k / n
    centre = p + z * z / (2 * n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return (centre - half) / (1 + z * z / n), (centre + half) / (1 + z * z / n)


# ---------------------------------------------------------------- the references themselves

# Freireich et al. (1963), the 6-MP arm as in Gehan (1965): weeks of remission, 0 = censored.
# Ties (three falls and a censoring at 6, a fall and a censoring at 10) and interior censoring.
GEHAN_6MP = ([6, 6, 6, 6, 7, 9, 10, 10, 11, 13, 16, 17, 19, 20, 22, 23, 25, 32, 32, 34, 35],
             [1, 1, 1, 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 0, 1, 1, 0, 0, 0, 0, 0])
# the control arm: no censoring
GEHAN_CONTROL = [1, 1, 2, 2, 3, 4, 4, 5, 5, 8, 8, 8, 8, 11, 11, 12, 12, 15, 17, 22, 23]
# Klein & Moeschberger (2003) Table 4.1A (the same numbers as R's survfit of this arm):
# (time, at risk, falls, S, standard error of S by Greenwood), at each fall time
GEHAN_6MP_KM = [(6, 21, 3, 0.857, 0.0764), (7, 17, 1, 0.807, 0.0869), (10, 15, 1, 0.753, 0.0963),
                (13, 12, 1, 0.690, 0.1068), (16, 11, 1, 0.627, 0.1141), (22, 7, 1, 0.538, 0.1282),
                (23, 6, 1, 0.448, 0.1346)]
# R survival, summary(survfit(..., conf.type = "log-log")) of the 6-MP arm: the 95 % band there
GEHAN_6MP_LOGLOG = [(6, 0.620, 0.952), (7, 0.563, 0.923), (10, 0.503, 0.889), (13, 0.432, 0.849),
                    (16, 0.368, 0.805), (22, 0.268, 0.747), (23, 0.188, 0.680)]
# the restricted means R's survival package prints for the two arms (print.survfit, *rmean and
# *se(rmean)), each to its arm's last time: 6-MP to 35 weeks 23.3 (se 2.83), control to 23 weeks
# 8.67 (se 1.38)

# Newcombe (1998), Stat. Med. 17:857-872, the worked examples' 95 % intervals by method 3, the
# Wilson score interval without continuity correction: (k, n, lo, hi), to 4 decimals
NEWCOMBE_WILSON = [(81, 263, 0.2553, 0.3662), (15, 148, 0.0624, 0.1605), (0, 20, 0.0000, 0.1611),
                   (1, 29, 0.0061, 0.1718)]


class ReferenceImplementations(unittest.TestCase):
    """The independent estimators above reproduce published values."""

    def test_kaplan_meier_gehan_6mp(self):
        rows = {r["t"]: r for r in kaplan_meier(*GEHAN_6MP)}
        for t, n, d, s, se in GEHAN_6MP_KM:
            r = rows[t]
            self.assertEqual((r["n"], r["d"]), (n, d), t)
            self.assertAlmostEqual(r["S"], s, delta=5e-4, msg=t)
            self.assertAlmostEqual(r["S"] * math.sqrt(r["V"]), se, delta=5e-5, msg=t)
        # by hand: S(6) = 18/21, S(7) = 18/21 * 16/17, S(10) = S(7) * 14/15 (the censoring at 6
        # leaves 17 at risk at 7, the one at 9 leaves 15 at 10)
        self.assertAlmostEqual(rows[10]["S"], 18 / 21 * 16 / 17 * 14 / 15, places=15)
        self.assertEqual(rows[10]["c"], 1)

    def test_loglog_band_gehan_6mp(self):
        rows = {r["t"]: r for r in kaplan_meier(*GEHAN_6MP)}
        for t, lo, hi in GEHAN_6MP_LOGLOG:
            b = loglog_band(rows[t]["S"], rows[t]["V"])
            self.assertAlmostEqual(b[0], lo, delta=5e-4, msg=t)
            self.assertAlmostEqual(b[1], hi, delta=5e-4, msg=t)

    def test_restricted_mean_gehan(self):
        est, se, _ = restricted_mean(kaplan_meier(*GEHAN_6MP), 35)
        self.assertAlmostEqual(est, 23.3, delta=0.05)
        self.assertAlmostEqual(se, 2.83, delta=0.005)
        # by hand, the area as rectangles between the fall times up to 35
        s = [1, 18 / 21]
        for n, d in ((17, 1), (15, 1), (12, 1), (11, 1), (7, 1), (6, 1)):
            s.append(s[-1] * (1 - d / n))
        edges = [0, 6, 7, 10, 13, 16, 22, 23, 35]
        self.assertAlmostEqual(est, sum(s[i] * (edges[i + 1] - edges[i]) for i in range(8)), places=12)
        # no censoring: the restricted mean to the last time is the sample mean, and its se
        # sqrt(sum (x - mean)^2) / n
        x = GEHAN_CONTROL
        est, se, _ = restricted_mean(kaplan_meier(x, [1] * len(x)), max(x))
        mean = sum(x) / len(x)
        self.assertAlmostEqual(est, mean, places=12)
        self.assertAlmostEqual(est, 8.67, delta=0.005)
        self.assertAlmostEqual(se, math.sqrt(sum((v - mean) ** 2 for v in x)) / len(x), places=12)
        self.assertAlmostEqual(se, 1.38, delta=0.005)

    def test_wilson_newcombe(self):
        for k, n, lo, hi in NEWCOMBE_WILSON:
            w = wilson(k, n)
            self.assertAlmostEqual(w[0], lo, delta=5e-5, msg=(k, n))
            self.assertAlmostEqual(w[1], hi, delta=5e-5, msg=(k, n))
        # k = 0: the upper end is z^2 / (n + z^2) in closed form
        self.assertAlmostEqual(wilson(0, 20)[1], Z95 ** 2 / (20 + Z95 ** 2), places=15)


class ReinitCase(ScratchCase):
    """The scratch directory and the reinit binary (a mixin of unittest.TestCase, named last by
    the cases below, so that the shared bases are not collected as tests themselves)."""
    tmp_prefix = "reinit_estimators_"

    @classmethod
    def run_json(cls, command, name, config):
        """reinit COMMAND config -o out (one thread); the output document."""
        cfg, out = os.path.join(cls.tmp, name + ".json"), os.path.join(cls.tmp, name + "_out.json")
        with open(cfg, "w") as f:
            json.dump(config, f)
        r = subprocess.run([cls.binary, command, cfg, "-o", out, "-j", "1"], capture_output=True, text=True,
                           timeout=300)
        if r.returncode != 0:
            raise AssertionError("reinit %s %s failed (%d): %s" % (command, name, r.returncode, r.stderr[-2000:]))
        with open(out) as f:
            return json.load(f)


# ---------------------------------------------------------------- MFPT

def push_process_config(probability, force, max_steps, duration, realisations, seed):
    return {"start": "snapshot",
            "push_process": {"probability": probability, "after": "any_bsp", "phase": {"uniform": [0.05, 0.5]},
                             "force": {"uniform": force}, "direction": "backward", "duration": 0.1,
                             "shape": "square", "max_steps": max_steps},
            "stop": {"duration": duration}, "realisations": realisations, "seed": seed}


# censored both ways: walkers still walking at stop.duration 5.3 s have walked 9 or 10 BSPs
# (max_steps 10), so in steps some are censored at 9 below falls at 10 and 11, and in seconds
# walkers reaching 10 BSPs early are censored below later falls
MFPT_CENSORED = push_process_config(0.3, [20, 80], 10, 5.3, 60, 1)
# every realisation falls (40-140 N after half the BSPs, as configs/mfpt_example.json)
MFPT_ALL_FALL = push_process_config(0.5, [40, 140], 50, 60.0, 40, 2)


class MfptCase(ReinitCase):
    """The report of CONFIG against the estimators above, from its own records."""
    CONFIG = None

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.doc = cls.run_json("mfpt", "mfpt", cls.CONFIG)
        cls.records = cls.doc["records"]
        cls.max_steps = cls.CONFIG["push_process"]["max_steps"]
        cls.steps = [r["steps"] for r in cls.records]
        cls.seconds = [r["seconds"] for r in cls.records]
        cls.fell = [not r["censored"] for r in cls.records]
        cls.km_steps = kaplan_meier(cls.steps, cls.fell)
        cls.km_seconds = kaplan_meier(cls.seconds, cls.fell)

    def assert_close(self, got, want, what):
        self.assertTrue(math.isclose(got, want, rel_tol=1e-12, abs_tol=1e-12), "%s: reinit %r, here %r" % (what, got, want))

    def test_records_are_consistent(self):
        self.assertEqual(self.doc["realisations_done"], len(self.records))
        self.assertEqual(sorted(r["index"] for r in self.records), list(range(self.CONFIG["realisations"])))
        for r in self.records:
            self.assertEqual(r["censored"], r["outcome"] == "walking", r)
            if r["censored"]:
                self.assertLessEqual(r["steps"], self.max_steps, r)
            self.assertLessEqual(r["seconds"], self.CONFIG["stop"]["duration"], r)
        counts = collections.Counter(r["outcome"] for r in self.records)
        self.assertEqual({k: v for k, v in self.doc["fall_classes"].items() if v}, dict(counts))

    def test_survival_table(self):
        sv = self.doc["survival"]
        self.assertEqual(sv["steps"], list(range(self.max_steps + 1)))
        for i, k in enumerate(sv["steps"]):
            s, v = km_at(self.km_steps, k)
            lo, hi = loglog_band(s, v)
            self.assert_close(sv["s"][i], s, "S(%d)" % k)
            self.assert_close(sv["lo"][i], lo, "lo(%d)" % k)
            self.assert_close(sv["hi"][i], hi, "hi(%d)" % k)
            # "the number still at risk" after k steps: observed beyond k
            self.assertEqual(sv["at_risk"][i], sum(1 for t in self.steps if t > k), "at risk after %d" % k)

    def check_interval(self, got, rows, tau, censored, what):
        est, se, ci = restricted_mean(rows, tau)
        self.assert_close(got["restricted_to"], tau, what + " restricted_to")
        self.assertEqual(got["restricted"], censored, what + " restricted")
        self.assert_close(got["estimate"], est, what + " estimate")
        self.assert_close(got["se"], se, what + " se")
        self.assert_close(got["ci95"][0], ci[0], what + " ci95[0]")
        self.assert_close(got["ci95"][1], ci[1], what + " ci95[1]")

    def test_mfpt_steps(self):
        # restricted to max_steps when a run is censored, else to the longest time
        # (docs/random_pushes.md, "The estimator")
        censored = not all(self.fell)
        tau = self.max_steps if censored else max(self.steps)
        self.check_interval(self.doc["mfpt_steps"], self.km_steps, tau, censored, "mfpt_steps")

    def test_mfpt_seconds(self):
        # restricted to the longest time observed
        self.check_interval(self.doc["mfpt_seconds"], self.km_seconds, max(self.seconds), not all(self.fell),
                            "mfpt_seconds")


class MfptWithCensoring(MfptCase, unittest.TestCase):
    CONFIG = MFPT_CENSORED

    def test_case_has_ties_and_interior_censoring(self):
        for name, rows in (("steps", self.km_steps), ("seconds", self.km_seconds)):
            last_fall = max(r["t"] for r in rows if r["d"])
            self.assertTrue(any(r["c"] and r["t"] < last_fall for r in rows), "no interior censoring in " + name)
        self.assertTrue(any(r["d"] >= 2 for r in self.km_steps), "no tied falls")
        self.assertTrue(any(r["d"] and r["c"] for r in self.km_steps), "no fall tied with a censoring")
        cens = {t for t, f in zip(self.steps, self.fell) if not f}
        self.assertTrue(any(t < self.max_steps for t in cens), "no censoring by stop.duration")
        self.assertIn(self.max_steps, cens, "no censoring at max_steps")


class MfptWithoutCensoring(MfptCase, unittest.TestCase):
    CONFIG = MFPT_ALL_FALL

    def test_mean_is_the_sample_mean(self):
        self.assertTrue(all(self.fell), "a realisation walked: the case needs every one to fall")
        for key, x in (("mfpt_steps", self.steps), ("mfpt_seconds", self.seconds)):
            mean = sum(x) / len(x)
            self.assert_close(self.doc[key]["estimate"], mean, key + " estimate")
            self.assert_close(self.doc[key]["se"], math.sqrt(sum((v - mean) ** 2 for v in x)) / len(x), key + " se")
            self.assertFalse(self.doc[key]["restricted"])


# mild pushes, a short run: at stop.duration 5 s no walker has walked more than 9 or 10 BSPs, far
# below max_steps 30, and most are still walking
MFPT_SHORT_FOLLOW_UP = push_process_config(0.15, [20, 80], 30, 5.0, 60, 1)


class MfptFollowUpShorterThanMaxSteps(ReinitCase, unittest.TestCase):
    """The restricted mean is the area under the Kaplan-Meier curve up to tau, and the curve is
    an estimate only up to the longest time observed: past it nobody is at risk (Klein &
    Moeschberger section 4.5 take tau at most the largest observation). reinit restricts to
    max_steps whenever a run is censored (docs/random_pushes.md), so when stop.duration censors
    every walker below max_steps the area past the longest observation is the last S held flat
    for the remaining steps: here about 17 of the 26 steps reported."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.doc = cls.run_json("mfpt", "short", MFPT_SHORT_FOLLOW_UP)
        cls.steps = [r["steps"] for r in cls.doc["records"]]
        cls.fell = [not r["censored"] for r in cls.doc["records"]]

    def test_case_is_censored_below_max_steps(self):
        cens = [t for t, f in zip(self.steps, self.fell) if not f]
        self.assertGreater(len(cens), len(self.steps) // 2)
        self.assertLess(max(self.steps), MFPT_SHORT_FOLLOW_UP["push_process"]["max_steps"] // 2)

    # restricted to the longest time observed (sweep/random/mfpt_report.cpp mfpt_estimates), and
    # the report says why (mfpt_steps.short_follow_up)
    def test_restricted_to_the_observed_times(self):
        longest = max(self.steps)
        est, _, _ = restricted_mean(kaplan_meier(self.steps, self.fell), longest)
        got = self.doc["mfpt_steps"]
        self.assertLessEqual(got["restricted_to"], longest,
                             "MFPT %.2f steps restricted to %r, but nobody was observed past %d steps (the restricted "
                             "mean to %d is %.2f)" % (got["estimate"], got["restricted_to"], longest, longest, est))
        self.assertAlmostEqual(got["estimate"], est, delta=1e-9 * max(1.0, est))
        self.assertIn("short_follow_up", got)


# ---------------------------------------------------------------- Wilson, basin stability

# cells that cost little: a 0.1 s backward push 0.1 s after the first left BSP, 3 BSPs after it
# to walk; 0 N walks and 160 N falls backward
CHEAP_BASE = {"start": "snapshot",
              "pushes": [{"force": 0.0, "duration": 0.1, "onset": {"after": "left_bsp", "index": 0, "delay": 0.1}}],
              "stop": {"duration": 6.0}}


def choice_sweep(n, seed, choice):
    return {"base": CHEAP_BASE, "horizon": 3, "sample": {"n": n, "seed": seed, "method": "random"},
            "axes": [{"name": "push force", "path": "pushes[0].force", "choice": choice}]}


# (n, seed, forces to choose from, falls wanted): seeds picked so that the draws give the
# counts of Newcombe's examples (the draws are a pure function of seed, cell and axis,
# docs/sweep.md; the outcomes follow from the force alone)
NEWCOMBE_SWEEPS = [(263, 26, [0.0] * 9 + [160.0] * 4, 81), (148, 5, [0.0] * 9 + [160.0], 15),
                   (29, 8, [0.0] * 9 + [160.0], 1), (20, 1, [0.0], 0)]


class BasinStabilityWilson(ReinitCase, unittest.TestCase):
    """A sampled sweep's basin_stability: its intervals against Newcombe's published ones
    (81/263, 15/148, 1/29 of fell_backward; 0/20 of every class but walking), and every class's
    fraction and interval against the counts of the map's outcomes."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.maps = [cls.run_json("sweep", "newcombe_%d" % n, choice_sweep(n, seed, choice))
                    for n, seed, choice, _ in NEWCOMBE_SWEEPS]

    def test_published_intervals(self):
        by_k_n = {(k, n): (lo, hi) for k, n, lo, hi in NEWCOMBE_WILSON}
        for (n, seed, _, falls), m in zip(NEWCOMBE_SWEEPS, self.maps):
            forces = m["axes"][0]["values"]
            self.assertEqual(sum(1 for f in forces if f > 0), falls,
                             "seed %d no longer draws %d pushes of %d: the draws changed" % (seed, falls, n))
            self.assertEqual([o == "fell_backward" for o in m["results"]["outcome"]], [f > 0 for f in forces])
            b = m["basin_stability"]
            self.assertEqual(b["n"], n)
            lo, hi = by_k_n[(falls, n)]
            self.assertEqual(b["fell_backward"]["count"], falls)
            self.assertAlmostEqual(b["fell_backward"]["ci95"][0], lo, delta=5e-5, msg=(falls, n))
            self.assertAlmostEqual(b["fell_backward"]["ci95"][1], hi, delta=5e-5, msg=(falls, n))

    def test_every_class(self):
        for m in self.maps:
            outcomes = m["results"]["outcome"]
            n = len(outcomes)
            counts = collections.Counter(outcomes)
            b = m["basin_stability"]
            for cls in m["outcome_classes"]:
                k = counts.get(cls, 0)
                self.assertEqual(b[cls]["count"], k, cls)
                self.assertEqual(b[cls]["fraction"], k / n, cls)
                lo, hi = wilson(k, n)
                self.assertTrue(math.isclose(b[cls]["ci95"][0], lo, rel_tol=1e-12, abs_tol=1e-12), (cls, k, n))
                self.assertTrue(math.isclose(b[cls]["ci95"][1], hi, rel_tol=1e-12, abs_tol=1e-12), (cls, k, n))


# the tiny map: 4 forces x 4 phi_c of the first BSP after the push (walking, falls both ways)
FORCES = [0.0, 40.0, 80.0, 160.0]
PHI_CS = [-0.3, -0.1, 0.0, 0.1]
GRID_BASE = {"start": "snapshot",
             "pushes": [{"force": 0.0, "duration": 0.1, "onset": {"after": "left_bsp", "index": 2, "delay": 0.25}}],
             "phi_c_schedule": {"reference": "push", "push": 0, "values": [-0.1]},
             "stop": {"duration": 12.0}}
GRID = {"base": GRID_BASE, "horizon": 10,
        "axes": [{"name": "push force", "path": "pushes[0].force", "values": FORCES},
                 {"name": "phi_c after the push", "path": "phi_c_schedule.values[0]", "values": PHI_CS}]}


def sampled_grid(n, seed, method):
    return {"base": GRID_BASE, "horizon": 10, "sample": {"n": n, "seed": seed, "method": method},
            "axes": [{"name": "push force", "path": "pushes[0].force", "choice": FORCES},
                     {"name": "phi_c after the push", "path": "phi_c_schedule.values[0]", "choice": PHI_CS}]}


class BasinStabilityAgainstGrid(ReinitCase, unittest.TestCase):
    """A sampled sweep whose axes choose among the values of a 4 x 4 grid: each sampled cell is
    a grid cell, so its results must be that cell's, and the basin stability is the grid's
    outcome fractions weighted by how often each cell was drawn. With Sobol points and n = 32
    each of the 16 cells is drawn exactly twice (every dyadic box of volume 1/32 holds one of
    the first 32 points, docs/sweep.md; a 1/4 x 1/4 box is two of them), so the sampled
    fractions are the full grid's exactly."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.grid = cls.run_json("sweep", "grid", GRID)
        cls.sobol = cls.run_json("sweep", "sobol", sampled_grid(32, 3, "sobol"))
        cls.random = cls.run_json("sweep", "random", sampled_grid(24, 7, "random"))

    def grid_cell(self, force, phi_c):
        return FORCES.index(force) * len(PHI_CS) + PHI_CS.index(phi_c)  # row-major, the last axis fastest

    def test_grid_is_mixed(self):
        outcomes = set(self.grid["results"]["outcome"])
        self.assertEqual(self.grid["axes"][0]["values"], FORCES)
        self.assertEqual(self.grid["axes"][1]["values"], PHI_CS)
        self.assertIn("walking", outcomes)
        self.assertGreaterEqual(len(outcomes), 2, outcomes)

    def test_sampled_cells_are_grid_cells(self):
        for m in (self.sobol, self.random):
            res, g = m["results"], self.grid["results"]
            for i, (f, p) in enumerate(zip(m["axes"][0]["values"], m["axes"][1]["values"])):
                c = self.grid_cell(f, p)
                for col in ("outcome", "bsps_survived", "time_to_fall", "distance", "min_hip_height"):
                    self.assertEqual(res[col][i], g[col][c], "%s of sampled cell %d (%r N, phi_c %r), grid cell %d"
                                     % (col, i, f, p, c))

    def fractions(self, cells):
        counts = collections.Counter(self.grid["results"]["outcome"][c] for c in cells)
        return {cls: counts.get(cls, 0) / len(cells) for cls in self.grid["outcome_classes"]}

    def test_sobol_fractions_are_the_grid_fractions(self):
        cells = [self.grid_cell(f, p) for f, p in zip(self.sobol["axes"][0]["values"], self.sobol["axes"][1]["values"])]
        self.assertEqual(collections.Counter(cells), {c: 2 for c in range(16)}, "32 Sobol points: each cell twice")
        want = self.fractions(range(16))
        b = self.sobol["basin_stability"]
        self.assertEqual(b["n"], 32)
        for cls, f in want.items():
            self.assertEqual(b[cls]["fraction"], f, cls)
            self.assertEqual(b[cls]["count"], round(f * 32), cls)
            lo, hi = wilson(b[cls]["count"], 32)
            self.assertTrue(math.isclose(b[cls]["ci95"][0], lo, rel_tol=1e-12, abs_tol=1e-12), cls)
            self.assertTrue(math.isclose(b[cls]["ci95"][1], hi, rel_tol=1e-12, abs_tol=1e-12), cls)

    def test_random_fractions_weight_the_grid(self):
        cells = [self.grid_cell(f, p) for f, p in zip(self.random["axes"][0]["values"], self.random["axes"][1]["values"])]
        want = self.fractions(cells)
        b = self.random["basin_stability"]
        for cls, f in want.items():
            self.assertTrue(math.isclose(b[cls]["fraction"], f, rel_tol=1e-15), (cls, b[cls]["fraction"], f))


if __name__ == "__main__":
    unittest.main()
