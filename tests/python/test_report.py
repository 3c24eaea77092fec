"""scripts/report.py's pages, opened in a real browser.

Small outputs of every kind are made here with the reinit binary ($REINIT_BINARY, one thread): a
grid map with its dry-run estimate, a sampled map, one shard of a 3-D grid, an adaptive map, a
critical curve and one of bands, an mfpt report and two side by side, optimize outputs (a
schedule, a tuned policy), a branch and a calibration, and all kinds on one page (with a shard of
the sampled map). Each page is opened from a file:// URL in
headless Chromium (tests/python/cdp.py: the DevTools protocol on a pipe) with the network off (an
unreachable proxy on the loopback, no host name resolving, the page offline), and checked: no
console error or warning, uncaught exception, error log entry (a CSP violation, a failed load) or
request for anything but the page; no http(s) URL and no src/href but fragments and data: URLs in
the HTML; every figure rendered (its SVG's box and its content's bounding box not empty); every
heatmap cell's hover rect sits over a drawn cell of that cell's outcome colour (read from the SVG
under the rect's centre, against the map file); hovering cells with the mouse (real mouse events)
shows each one's number, axis values and outcome as the output file has them, and the commands in
the tooltip replay it (`reinit sweep CONFIG --cell K` and `--cell "PATH=VALUE,..."` print the same
scenario). A screenshot of each page, taken with a cell hovered, goes with the page to
$REINIT_TEST_OUTPUT/report (default: $TMPDIR/reinit-report-test-UID, emptied first; printed in
the log). The checks are shown to fail on broken pages
(no hover handler, an injected console.error, an external image, an empty figure, hover rects
off their cells, a tooltip with wrong values).

Without Chromium (Debian's package `chromium`) the tests are skipped with a loud
"reinit-test: skipped: chromium missing" on stderr, except under CI=true, where they fail. Run with
  REINIT_BINARY=build/release/reinit REINIT_SOURCE_DIR=. MPLBACKEND=Agg \
    /usr/bin/python3 -m unittest discover -s tests/python -p test_report.py -v
"""

import contextlib
import io
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
import unittest
import urllib.parse

SOURCE_DIR = os.environ.get("REINIT_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPTS = os.path.join(SOURCE_DIR, "scripts")
HERE = os.path.dirname(os.path.abspath(__file__))
for p in (SCRIPTS, HERE):
    if p not in sys.path:
        sys.path.insert(0, p)

import numpy as np  # noqa: E402

import cdp  # noqa: E402
import reinit_plotlib as rp  # noqa: E402
from reinit_testlib import find_binary  # noqa: E402

PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
COOKBOOK = os.path.join(SOURCE_DIR, "configs", "cookbook")
CONFIGS = os.path.join(SOURCE_DIR, "configs")
SKIP_MESSAGE = "reinit-test: skipped: chromium missing"


def require_chromium():
    """The Chromium executable; without one a loud skip, or under CI=true a failure."""
    exe = cdp.find_chromium()
    if exe:
        return exe
    why = ("REINIT_CHROMIUM=%s is not an executable" % os.environ["REINIT_CHROMIUM"] if os.environ.get("REINIT_CHROMIUM")
           else "no chromium on PATH (Debian's package 'chromium'; the test command installs it)")
    if os.environ.get("CI") == "true":
        raise AssertionError("reinit-test: FAILED: %s: CI must run the browser tests of scripts/report.py" % why)
    bar = "!" * 78
    print("\n%s\n%s: the browser tests of scripts/report.py did NOT run:\n  %s\n%s"
          % (bar, SKIP_MESSAGE, why, bar), file=sys.stderr, flush=True)
    raise unittest.SkipTest(SKIP_MESSAGE)


_OUTPUT_DIR = []


def output_dir():
    """Where the pages and screenshots go: $REINIT_TEST_OUTPUT/report, else the same directory
    under $TMPDIR every run (emptied when the first test class starts)."""
    if not _OUTPUT_DIR:
        d = os.environ.get("REINIT_TEST_OUTPUT")
        if d:
            d = os.path.join(d, "report")
            os.makedirs(d, exist_ok=True)
        else:
            d = os.path.join(tempfile.gettempdir(), "reinit-report-test-%d" % os.getuid())
            shutil.rmtree(d, ignore_errors=True)
            os.makedirs(d)
        _OUTPUT_DIR.append(d)
    return _OUTPUT_DIR[0]


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def hex_of(css_rgb):
    """'#009e73' from a computed colour 'rgb(0, 158, 115)'; None for anything else."""
    m = re.fullmatch(r"rgba?\((\d+), (\d+), (\d+)(?:, ([\d.]+))?\)", css_rgb or "")
    if not m or (m.group(4) is not None and float(m.group(4)) == 0):
        return None
    return "#%02x%02x%02x" % tuple(int(m.group(i)) for i in (1, 2, 3))


def map_cells(doc):
    """(axis values per cell [axis][cell], outcome per cell) of a map file, shards placed by
    their cell_index, the other cells None: independently of report.py and reinit_plotlib."""
    n = doc["cells"]
    axes = doc["axes"]
    if "sample" in doc or any("group" in a for a in axes):
        if "sample" in doc:
            values = [a["values"] for a in axes]
        else:  # axis groups: one dimension per group, in the order of the axes
            dims, seen = [], {}
            for k, a in enumerate(axes):
                if a.get("group") is None or a["group"] not in seen:
                    if a.get("group") is not None:
                        seen[a["group"]] = len(dims)
                    dims.append([k])
                else:
                    dims[seen[a["group"]]].append(k)
            index = np.indices([len(axes[d[0]]["values"]) for d in dims]).reshape(len(dims), -1)
            values = [None] * len(axes)
            for j, d in enumerate(dims):
                for k in d:
                    values[k] = [axes[k]["values"][i] for i in index[j]]
    else:
        index = np.indices(doc["shape"]).reshape(len(axes), -1)
        values = [[a["values"][i] for i in index[k]] for k, a in enumerate(axes)]
    outcome = [None] * n
    where = doc.get("cell_index") or range(n)
    for i, o in zip(where, doc["results"]["outcome"]):
        outcome[i] = o
    return values, outcome


# every figure: its box on the page and its content's bounding box
FIGURES_JS = """(() => [...document.querySelectorAll("svg.figure")].map((s, i) => {
  const r = s.getBoundingClientRect(), b = s.getBBox();
  return {index: i, width: r.width, height: r.height, bbox: [b.width, b.height],
          drawn: s.querySelectorAll("path, use, text, rect, circle").length,
          owner: (s.closest("section") || {id: ""}).id};
}))()"""

# every hover rect of one cells layer: its cell, its centre in the viewport, the element on top
# there and the fill of the drawn outcome cell (mesh quad or scatter point) under it
CELLS_JS = """((layer, limit) => {
  const g = document.querySelectorAll("g.cells")[layer];
  g.closest("svg").scrollIntoView({block: "start"});
  const out = [];
  for (const el of [...g.querySelectorAll("[data-cell]")].slice(0, limit)) {
    const r = el.getBoundingClientRect(), x = r.x + r.width / 2, y = r.y + r.height / 2;
    const stack = document.elementsFromPoint(x, y);
    const top = stack[0];
    const fills = stack.filter(e => e.closest('[id$="outcome-cells"], [id*="outcome-points"]'))
                       .map(e => getComputedStyle(e).fill);
    out.push({cell: el.getAttribute("data-cell"), x: x, y: y,
              top: top && top.getAttribute ? top.getAttribute("data-cell") : null, fills: fills});
  }
  return {map: g.getAttribute("data-map"), cells: out};
})"""

TOOLTIP_JS = """(() => {
  const t = document.getElementById("tooltip"), r = t.getBoundingClientRect();
  const rows = {};
  t.querySelectorAll("[data-key]").forEach(d => {
    const v = d.querySelector(".v");
    rows[d.getAttribute("data-key")] = v ? v.textContent : d.textContent;
  });
  return {hidden: t.hidden || getComputedStyle(t).display === "none", width: r.width, height: r.height,
          rows: rows, codes: [...t.querySelectorAll("code")].map(c => c.textContent)};
})()"""


class Inspection:
    """What the browser found on one page: failures (empty: the page passes) and the hovers."""

    def __init__(self):
        self.failures = []
        self.hovers = []      # (output index, cell, tooltip)
        self.figures = []
        self.screenshot = None

    def fail(self, text):
        self.failures.append(text)


class ReportTestBase(unittest.TestCase):
    browser = None

    @classmethod
    def setUpClass(cls):
        cls.chromium = require_chromium()
        cls.binary = find_binary()
        if not cls.binary or not os.path.exists(cls.binary):
            raise AssertionError("set REINIT_BINARY to the reinit executable (got %r)" % cls.binary)
        cls.tmp = tempfile.mkdtemp(prefix="reinit_report_")
        cls.out = output_dir()
        print("\nreinit-test: report pages and screenshots in %s" % cls.out, file=sys.stderr, flush=True)
        cls.browser = cdp.Browser(cls.chromium)

    @classmethod
    def tearDownClass(cls):
        if cls.browser:
            cls.browser.close()
        if getattr(cls, "tmp", None) and not os.environ.get("REINIT_KEEP_TEST_OUTPUT"):
            shutil.rmtree(cls.tmp, ignore_errors=True)

    @classmethod
    def path(cls, name):
        return os.path.join(cls.tmp, name)

    @classmethod
    def reinit(cls, *args, stdout=None):
        env = dict(os.environ, OMP_NUM_THREADS="1")
        r = subprocess.run([cls.binary] + [str(a) for a in args], capture_output=True, text=True, timeout=120,
                           env=env)
        if r.returncode != 0:
            raise AssertionError("reinit %s failed (%d): %s" % (" ".join(map(str, args)), r.returncode, r.stderr))
        if stdout:
            with open(stdout, "w") as f:
                f.write(r.stdout)
        return r

    @classmethod
    def report(cls, name, *args, expect=0):
        """scripts/report.py run in this process; the page's path."""
        import report
        page = os.path.join(cls.out, name + ".html")
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = rp.main_guard(lambda: report.main(list(args) + ["-o", page])) or 0
            except SystemExit as e:
                code = e.code
        if code != expect:
            raise AssertionError("report.py %s: exit %s, expected %s: %s" % (" ".join(args), code, expect, err.getvalue()))
        return page

    def inspect(self, page, outputs, hover=5, shot=None):
        """Open page (made from the output files `outputs`) and check it: an Inspection."""
        ins = Inspection()
        with open(page, encoding="utf-8") as f:
            text = f.read()
        for m in re.finditer(r"https?:", text):
            ins.fail("an http(s) URL in the page: %r" % text[max(0, m.start() - 40):m.start() + 40])
        for m in re.finditer(r'\b(src|href)="([^"]*)"', text):
            if not (m.group(2).startswith("#") or m.group(2).startswith("data:")):
                ins.fail("%s=%r: the page may refer only to itself and data: URLs" % (m.group(1), m.group(2)[:80]))
        docs = [load(p) for p in outputs]
        p = self.browser.open("file://" + os.path.abspath(page))
        try:
            self.check_figures(p, ins)
            layers = p.evaluate('document.querySelectorAll("g.cells").length')
            first = None
            for layer in range(layers):
                first = first or self.check_cells(p, ins, layer, docs, hover)
            ins.failures += p.problems()
            if shot:
                if first:  # the first layer's first cell hovered, its tooltip in the picture
                    p.evaluate('document.querySelectorAll("g.cells")[0].closest("svg").scrollIntoView({block: "start"})')
                    p.mouse_move(first["x"], first["y"])
                ins.screenshot = p.screenshot(os.path.join(self.out, shot))
        finally:
            p.close()
        return ins

    def check_figures(self, p, ins):
        ins.figures = p.evaluate(FIGURES_JS)
        if not ins.figures:
            ins.fail("no figure on the page")
        for f in ins.figures:
            if f["width"] < 100 or f["height"] < 100 or min(f["bbox"]) < 50 or f["drawn"] < 10:
                ins.fail("figure %d of %s did not render: box %.0f x %.0f, content %.0f x %.0f, %d elements"
                         % (f["index"], f["owner"], f["width"], f["height"], f["bbox"][0], f["bbox"][1], f["drawn"]))

    def check_cells(self, p, ins, layer, docs, hover):
        got = p.evaluate("(%s)(%d, 5000)" % (CELLS_JS, layer))
        index = int(re.fullmatch(r"o(\d+)-map", got["map"]).group(1))
        values, outcome = map_cells(docs[index])
        cells = got["cells"]
        if not cells:
            ins.fail("layer %s has no cells" % got["map"])
            return None
        for c in cells:
            k = int(c["cell"])
            if c["top"] != c["cell"]:
                ins.fail("%s cell %d: the element on top at its centre is %r, not its hover rect" % (got["map"], k, c["top"]))
            if outcome[k] in (None,):
                continue
            want = rp.OUTCOME_COLORS[outcome[k]].lower()
            fills = {hex_of(f) for f in c["fills"]}
            if want not in fills:
                ins.fail("%s cell %d (%s): drawn in %s under its hover rect, not %s"
                         % (got["map"], k, outcome[k], sorted(x for x in fills if x) or "nothing", want))
        # hover some cells with the mouse: the first, the last, and the first of each outcome
        chosen = [cells[0], cells[-1]]
        for o in sorted({outcome[int(c["cell"])] for c in cells if outcome[int(c["cell"])]}):
            chosen.append(next(c for c in cells if outcome[int(c["cell"])] == o))
        seen = set()
        for c in chosen[:hover] if hover else []:
            if c["cell"] in seen:
                continue
            seen.add(c["cell"])
            k = int(c["cell"])
            p.mouse_move(c["x"], c["y"])
            tip = p.evaluate(TOOLTIP_JS)
            ins.hovers.append((index, k, tip))
            self.check_tooltip(ins, docs[index], values, outcome, k, tip)
        p.mouse_move(2, 2)  # away from every cell: the tooltip goes
        if not p.evaluate(TOOLTIP_JS)["hidden"]:
            ins.fail("%s: the tooltip stays when the mouse leaves the cells" % got["map"])
        return chosen[0]

    def check_tooltip(self, ins, doc, values, outcome, k, tip):
        where = "cell %d" % k
        if tip["hidden"] or tip["width"] < 50 or tip["height"] < 30:
            ins.fail("%s: hovering it shows no tooltip (%r)" % (where, tip))
            return
        rows = tip["rows"]
        if rows.get("cell") != "cell %d of %d" % (k, doc["cells"]):
            ins.fail("%s: the tooltip says %r" % (where, rows.get("cell")))
        for j, a in enumerate(doc["axes"]):
            shown = rows.get(a["path"], "").split(" ")[0]
            try:
                ok = abs(float(shown) - values[j][k]) <= 1e-9 * max(1.0, abs(values[j][k]))
            except ValueError:
                ok = False
            if not ok:
                ins.fail("%s: %s shown as %r, the map has %r" % (where, a["path"], rows.get(a["path"]), values[j][k]))
        want = "not in this shard" if outcome[k] is None else rp.OUTCOME_LABELS[outcome[k]]
        if rows.get("outcome") != want:
            ins.fail("%s: outcome shown as %r, the map has %r" % (where, rows.get("outcome"), outcome[k]))
        if not tip["codes"] or not tip["codes"][0].endswith("--cell %d" % k):
            ins.fail("%s: no replay command 'reinit sweep CONFIG --cell %d' (%r)" % (where, k, tip["codes"]))

    def replay(self, code):
        """stdout of a tooltip's command, run with the binary for `reinit`."""
        argv = shlex.split(code)
        self.assertEqual(argv[0], "reinit", code)
        return self.reinit(*argv[1:]).stdout

    def assert_in_page(self, text, html):
        self.assertTrue(text in html, "%r not in the page" % text)

    def assert_passes(self, ins, name):
        self.assertEqual(ins.failures, [], "%s: the browser found problems" % name)


class Pages(ReportTestBase):
    """A page of each kind, and pages side by side."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        t0 = time.monotonic()
        P = cls.path
        cls.reinit("sweep", os.path.join(COOKBOOK, "survival_map.json"), "--dry-run", stdout=P("map_dry.txt"))
        cls.reinit("sweep", os.path.join(COOKBOOK, "survival_map.json"), "-o", P("map.json"))
        cls.reinit("sweep", os.path.join(COOKBOOK, "basin.json"), "-o", P("sampled.json"), "--set", "sample.n=80")
        cls.reinit("sweep", os.path.join(COOKBOOK, "cluster_sweep.json"), "-o", P("shard.json"), "--shard", "1/2")
        cls.reinit("sweep", os.path.join(COOKBOOK, "basin.json"), "-o", P("sampled_shard.json"), "--set", "sample.n=80",
                   "--shard", "0/3")
        cls.reinit("sweep", os.path.join(CONFIGS, "sweep_demo_4x.json"), "-o", P("adaptive.json"),
                   "--set", "axes[0].linspace.count=33", "--set", "axes[1].linspace.count=21",
                   "--set", "adaptive.initial=[9,6]")
        cls.reinit("critical", os.path.join(COOKBOOK, "critical_phase.json"), "-o", P("critical.json"))
        cls.reinit("critical", os.path.join(COOKBOOK, "phi_c_band.json"), "-o", P("bands.json"))
        for name in ("mfpt", "mfpt_linear"):
            cls.reinit("mfpt", os.path.join(COOKBOOK, name + ".json"), "-o", P(name + "_report.json"),
                       "--set", "realisations=60")
        cls.reinit("optimize", os.path.join(COOKBOOK, "three_pushes.json"), "-o", P("schedule.json"),
                   "--set", "optimize.starts=2", "--set", "optimize.maxeval=20", "--set", "optimize.local_maxeval=10")
        cls.reinit("optimize", os.path.join(COOKBOOK, "tune_table.json"), "-o", P("tune.json"),
                   "--set", "optimize.maxeval=3", "--set", "optimize.local_maxeval=2", "--set", "realisations=10")
        cls.reinit("branch", os.path.join(CONFIGS, "steady_walking.json"), "--param", "model.joints.k_r",
                   "--from", "2000", "--to", "1900", "--steps", "1", "--critical-phase", "0.5", "-o", P("branch.json"))
        cls.reinit("calibrate", os.path.join(CONFIGS, "calibrate_paper.json"), "-o", P("calibration.json"),
                   "--set", "search.starts=1", "--set", "search.local_maxeval=3", "--set", "targets.successive.weight=0",
                   "--set", "evaluation.stability=false", "--set", "scenario.snapshot.continuation=false",
                   "--set", 'parameters=[{"path": "model.joints.k_r", "lower": 1500, "upper": 2000, "start": 2000}]',
                   "--set", "targets.phi_c_gain.count=3", "--set", "targets.critical_push.tolerance=10",
                   "--set", "targets.phi_c_gain.tolerance=20")
        print("reinit-test: outputs made in %.1f s" % (time.monotonic() - t0), file=sys.stderr, flush=True)

    def page(self, name, outputs, *extra, hover=5):
        page = self.report(name, *([self.path(o) for o in outputs] + list(extra)))
        ins = self.inspect(page, [self.path(o) for o in outputs], hover=hover, shot=name + ".png")
        self.assert_passes(ins, name)
        with open(ins.screenshot, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertGreater(os.path.getsize(ins.screenshot), 20000, "a blank screenshot?")
        return page, ins

    def evaluate_on(self, page, expression):
        p = self.browser.open("file://" + page)
        try:
            return p.evaluate(expression)
        finally:
            p.close()

    def table_rows(self, page, table="o0-table-0"):
        return self.evaluate_on(page, 'document.querySelectorAll("#%s tbody tr").length' % table)

    def test_grid_map(self):
        page, ins = self.page("map", ["map.json"], "--estimate", self.path("map_dry.txt"))
        doc = load(self.path("map.json"))
        self.assertEqual(len(ins.figures), 1)
        self.assertGreaterEqual(len(ins.hovers), 4, "the first, the last and one cell of each outcome hovered")
        # every tooltip's commands replay its cell: by number and by axis values the same scenario
        for _, k, tip in ins.hovers:
            self.assertEqual(len(tip["codes"]), 2, tip)
            by_number, by_values = (self.replay(c) for c in tip["codes"])
            self.assertIn('"pushes"', by_number)
            self.assertEqual(by_number, by_values, tip["codes"])
            self.assertEqual(by_number, self.reinit("sweep", doc["run"]["config_file"], "--cell", k).stdout)
        with open(page, encoding="utf-8") as f:
            html = f.read()
        # the answer in numbers, provenance with the dry-run estimate, the config downloadable
        walking = doc["results"]["outcome"].count("walking")
        self.assert_in_page("%d (%.1f %%)" % (walking, 100.0 * walking / doc["cells"]), html)
        self.assert_in_page("walks up to 70 N, fell backward at 80 N", html)
        for v in (doc["reinit_version"], doc["git_commit"], doc["config_hash"], doc["run"]["simd"], doc["run"]["engine"]):
            self.assert_in_page(">%s<" % v, html)
        self.assertRegex(html, r"dry-run estimate</td><td>[^<]+ with 1 thread\(s\) \(wall time / estimate [\d.]+\)")
        links = re.findall(r'<a download="([^"]+)" href="data:application/json;charset=utf-8,([^"]+)"', html)
        self.assertEqual(links[0][0], "map.config.json")
        self.assertEqual(json.loads(urllib.parse.unquote(links[0][1])), doc["config"])
        with open(doc["run"]["config_file"], encoding="utf-8") as f:
            self.assertEqual(urllib.parse.unquote(links[1][1]), f.read())
        self.assertEqual(self.table_rows(page), doc["cells"])
        # page.html#cell=K opens with cell K pinned
        p = self.browser.open("file://%s#cell=94" % page)
        try:
            tip = p.evaluate(TOOLTIP_JS)
        finally:
            p.close()
        self.assertFalse(tip["hidden"])
        self.assertEqual(tip["rows"]["cell"], "cell 94 of %d" % doc["cells"])

    def test_the_figures_are_the_plot_scripts_own(self):
        """The page's heatmap and critical curve hold the texts of plot_heatmap.py's and
        plot_critical.py's SVGs, in order."""
        import plot_critical
        import plot_heatmap
        texts = lambda svg: [re.sub(r"<[^>]+>", "", t) for t in re.findall(r"<text\b.*?</text>", svg, re.S)]
        for script, src in ((plot_heatmap, "map.json"), (plot_critical, "critical.json")):
            svg = self.path(src + ".svg")
            with contextlib.redirect_stdout(io.StringIO()):
                script.main([self.path(src), "-o", svg])
            with open(svg, encoding="utf-8") as f:
                want = texts(f.read())
            page = self.report("same_" + src.split(".")[0], self.path(src))
            with open(page, encoding="utf-8") as f:
                got = texts(re.search(r'<svg class="figure".*?</svg>', f.read(), re.S).group(0))
            self.assertGreater(len(want), 10)
            self.assertEqual(got, want, script.__name__)

    def test_sampled_map(self):
        page, ins = self.page("sampled", ["sampled.json"])
        doc = load(self.path("sampled.json"))
        self.assertGreaterEqual(len(ins.hovers), 3)
        for _, k, tip in ins.hovers:  # a sample's cells replay by number only
            self.assertEqual(len(tip["codes"]), 1, tip)
            self.assertEqual(self.replay(tip["codes"][0]), self.reinit("sweep", doc["run"]["config_file"], "--cell", k).stdout)
        w = doc["basin_stability"]["walking"]
        with open(page, encoding="utf-8") as f:
            self.assert_in_page("%.4f, 95 %% Wilson interval [%.4f, %.4f]" % (w["fraction"], w["ci95"][0], w["ci95"][1]),
                                f.read())

    def test_shard_map(self):
        page, ins = self.page("shard", ["shard.json"])
        doc = load(self.path("shard.json"))
        self.assertEqual(len(ins.figures), len(doc["axes"][0]["values"]), "one heatmap per onset phase")
        hovered = {k for _, k, _ in ins.hovers}
        self.assertTrue(hovered & set(doc["cell_index"]), "a cell of this shard hovered")
        self.assertTrue(hovered - set(doc["cell_index"]), "a cell of the other shard hovered")
        for _, k, tip in ins.hovers:
            if k in doc["cell_index"]:
                self.assertEqual(self.replay(tip["codes"][0]), self.replay(tip["codes"][1]), tip["codes"])
        self.assertEqual(self.table_rows(page), doc["cells"])

    def test_adaptive_map(self):
        page, ins = self.page("adaptive", ["adaptive.json"])
        self.assertTrue(any(tip["rows"].get("simulated") in ("yes", "no") for _, _, tip in ins.hovers))

    def test_critical_curve_and_bands(self):
        for name in ("critical", "bands"):
            page, ins = self.page(name, [name + ".json"])
            doc = load(self.path(name + ".json"))
            self.assertEqual(len(ins.figures), 1)
            self.assertEqual(self.table_rows(page), len(doc["results"]))
            with open(page, encoding="utf-8") as f:
                html = f.read()
            if name == "critical":
                lo = min(r["survived"] for r in doc["results"])
                self.assert_in_page("lowest boundary</td><td>survived %g" % lo, html)
            else:
                self.assert_in_page("walking bands over %d points" % len(doc["results"]), html)

    def test_mfpt_report(self):
        page, ins = self.page("mfpt", ["mfpt_report.json"])
        doc = load(self.path("mfpt_report.json"))
        with open(page, encoding="utf-8") as f:
            self.assert_in_page("RMST [steps]</td><td>%.4g, 95 %% interval" % doc["mfpt_steps"]["estimate"], f.read())
        self.assertEqual(self.table_rows(page), len(doc["records"]))

    def test_two_mfpt_reports_side_by_side(self):
        page, ins = self.page("mfpt_two", ["mfpt_report.json", "mfpt_linear_report.json"],
                              "--labels", "phi_c_normal", "linear")
        self.assertEqual(len(ins.figures), 3, "the two reports' and the comparison's Kaplan-Meier plots")
        a, b = (load(self.path(n)) for n in ("mfpt_linear_report.json", "mfpt_report.json"))
        longer = sum(x["steps"] > y["steps"] for x, y in zip(a["records"], b["records"]))
        shorter = sum(x["steps"] < y["steps"] for x, y in zip(a["records"], b["records"]))
        with open(page, encoding="utf-8") as f:
            html = f.read()
        self.assert_in_page("against phi_c_normal: longer in %d, shorter in %d" % (longer, shorter), html)
        # side by side: the two sections share a row
        tops = self.evaluate_on(page, '[...document.querySelectorAll("section.output")].map(s => '
                                      '[s.getBoundingClientRect().top, s.getBoundingClientRect().left])')
        self.assertEqual(len(tops), 2)
        self.assertEqual(tops[0][0], tops[1][0])
        self.assertLess(tops[0][1], tops[1][1])

    def test_optimize_outputs(self):
        self.page("optimize", ["schedule.json"])
        page, ins = self.page("tune", ["tune.json"])
        self.assertEqual(len(ins.figures), 2, "the search and the Kaplan-Meier plot of start against tuned")

    def test_branch(self):
        page, _ = self.page("branch", ["branch.json"])
        self.assertEqual(self.table_rows(page), len(load(self.path("branch.json"))["values"]))

    def test_calibration(self):
        page, _ = self.page("calibration", ["calibration.json"])
        self.assertEqual(self.table_rows(page), len(load(self.path("calibration.json"))["evaluations"]))

    def test_every_kind_on_one_page(self):
        outputs = ["map.json", "sampled.json", "sampled_shard.json", "critical.json", "mfpt_report.json", "schedule.json",
                   "branch.json", "calibration.json"]
        self.page("all", outputs, hover=2)

    def test_bad_input(self):
        """Exit 2 naming the file and what is wrong, nothing written; exit 1 when the page cannot be written."""
        import report
        bad = self.path("not_an_output.json")
        with open(bad, "w") as f:
            json.dump({"hello": 1}, f)
        page = os.path.join(self.out, "bad.html")
        for argv, what in (([bad], "not an output of reinit"),
                           ([self.path("map.json"), "--labels", "a", "b"], "--labels"),
                           ([self.path("map.json"), "--estimate", bad], "estimated wall time"),
                           ([self.path("nowhere.json")], "cannot read")):
            err = io.StringIO()
            with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
                with self.assertRaises(SystemExit) as cm:
                    rp.main_guard(lambda: report.main(argv + ["-o", page]))
            self.assertEqual(cm.exception.code, 2, argv)
            self.assertIn(what, err.getvalue())
            self.assertFalse(os.path.exists(page))
        # end to end, as `reinit report` runs it
        env = dict(os.environ, MPLBACKEND="Agg")
        r = subprocess.run([PYTHON, os.path.join(SCRIPTS, "report.py"), self.path("map.json"), "-o",
                            os.path.join(self.tmp, "no", "such", "dir", "x.html")], capture_output=True, text=True,
                           env=env, timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)  # its folder is made
        blocked = os.path.join(self.tmp, "blocked")
        with open(blocked, "w") as f:
            f.write("a file, not a folder")
        r = subprocess.run([PYTHON, os.path.join(SCRIPTS, "report.py"), self.path("map.json"), "-o",
                            os.path.join(blocked, "x.html")], capture_output=True, text=True, env=env, timeout=120)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("cannot write", r.stderr)


class BrokenPages(ReportTestBase):
    """The checks go red on a broken page: a test that cannot fail tests nothing."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.reinit("sweep", os.path.join(COOKBOOK, "survival_map.json"), "-o", cls.path("map.json"))
        cls.good = cls.report("good", cls.path("map.json"))
        with open(cls.good, encoding="utf-8") as f:
            cls.html = f.read()

    def broken(self, name, old, new, count=1):
        self.assertTrue(old in self.html, old[:80])
        page = os.path.join(self.out, "broken_%s.html" % name)
        with open(page, "w", encoding="utf-8") as f:
            f.write(self.html.replace(old, new, count))
        return self.inspect(page, [self.path("map.json")], hover=3).failures

    def assert_found(self, failures, pattern):
        self.assertTrue(any(re.search(pattern, f) for f in failures), "expected a failure matching %r, got %r"
                        % (pattern, failures))

    def test_the_good_page_passes(self):
        self.assertEqual(self.inspect(self.good, [self.path("map.json")], hover=3).failures, [])

    def test_no_hover_handler(self):
        self.assert_found(self.broken("no_hover", 'document.addEventListener("mouseover"',
                                      'document.addEventListener("mouseover-disabled"'), r"shows no tooltip")

    def test_console_error(self):
        self.assert_found(self.broken("console_error", "</body>", '<script>console.error("injected")</script></body>'),
                          r"console\.error: injected")

    def test_external_image(self):
        failures = self.broken("external", '<header>', '<header><img src="http://reinit.invalid/x.png" alt="">')
        self.assert_found(failures, r"http\(s\) URL")
        self.assert_found(failures, r"src='http://reinit.invalid")
        self.assert_found(failures, r"log error|Content Security Policy|Refused")
        # without the page's Content Security Policy the request itself is caught
        failures = self.broken("external_no_csp", '<meta http-equiv="Content-Security-Policy"',
                               '<img src="http://reinit.invalid/x.png" alt=""><meta name="x"')
        self.assert_found(failures, r"request: http://reinit.invalid/x.png")

    def test_empty_figure(self):
        svg = re.search(r'<svg class="figure".*?</svg>', self.html, re.S).group(0)
        self.assert_found(self.broken("empty_figure", svg, '<svg class="figure" viewBox="0 0 10 10"></svg>'),
                          r"did not render|no cells")

    def test_hover_rects_off_their_cells(self):
        # every rect's cell number one too high: the tooltip is that cell's, the colour under it is not
        layer = re.search(r'<g class="cells".*?</g>', self.html, re.S).group(0)
        n = load(self.path("map.json"))["cells"]
        shifted = re.sub(r'data-cell="(\d+)"', lambda m: 'data-cell="%d"' % ((int(m.group(1)) + 1) % n), layer)
        self.assert_found(self.broken("shifted", layer, shifted), r"drawn in .* under its hover rect")

    def test_tooltip_with_wrong_values(self):
        data = re.search(r'<script type="application/json" id="reinit-data">(.*?)</script>', self.html, re.S).group(1)
        wrong = data.replace('"walking"', '"fell_forward"').replace('"fell_backward"', '"walking"')
        self.assert_found(self.broken("wrong_values", data, wrong), r"outcome shown as")


if __name__ == "__main__":
    unittest.main()
