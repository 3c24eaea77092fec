#!/usr/bin/python3
"""One self-contained HTML page for reinit outputs: figures, the answer in numbers, the config,
provenance and a table of every cell or point.

  reinit sweep configs/sweep_demo.json -o map.json
  scripts/report.py map.json -o report.html
  scripts/report.py normal.json linear.json --labels phi_c_normal linear -o mfpt.html

OUTPUT is any JSON output of reinit: a survival map of `reinit sweep` (a grid, a sampled map, an
adaptive map or one shard's map), a curve of `reinit critical`, a report of `reinit mfpt`, the
output of `reinit optimize` (a schedule or a tuned policy), a branch of `reinit branch` or a
calibration of `reinit calibrate`. Several outputs go on one page side by side, with a comparison
of their answers; several mfpt reports are also drawn in one Kaplan-Meier plot (and compared
realisation by realisation when they share the seed), several sampled maps in one basin-stability
bar chart.

The figures are the plotting scripts' own (plot_heatmap.py, plot_critical.py, plot_km.py,
plot_basin_bars.py, plot_branch.py, plot_calibration.py; the optimize figure is drawn here), as
inline SVG. A heatmap's cell shows its values and outcome on hover (click pins it, and
report.html#cell=K opens with cell K pinned; #oN:cell=K for the N-th output's) with the
commands that replay it: `reinit sweep CONFIG --cell K` and, on a grid, `--cell
"PATH=VALUE,..."` by axis values; CONFIG is the config file the output records. The config is
shown as the output records it and offered for download, with the file at the recorded path as
it reads now when it is there. Provenance: reinit version, commit, config hash, instruction set,
engine, threads, wall time and, with --estimate, the dry-run's estimate beside it.

The page loads nothing: no script, style, font or image from anywhere (its Content Security
Policy forbids it), so it opens from a file on a machine without network.

--estimate FILE (repeatable, one per OUTPUT in order, '-' for none) is what the command's
--dry-run printed, e.g. `reinit sweep CONFIG --dry-run > dry_run.txt`. Exit status: 0 written,
2 bad input (the file and the field named), 1 the page could not be written.
"""

import argparse
import html
import io
import json
import math
import os
import re
import shlex
import sys
import urllib.parse

import numpy as np

import reinit_plotlib as rp

MAX_TABLE_ROWS = 20000   # rows of a table written into the page; the rest are counted
MAX_SLICES = 6           # heatmaps of an N-D map: one per slice when there are at most this many

KIND_TITLES = {"map": "survival map", "critical": "critical curve", "mfpt": "MFPT report",
               "optimize": "optimize output", "branch": "gait branch", "calibration": "calibration"}

RESULT_COLUMNS = (  # per-cell fields of a map: (field, column title, unit)
    ("bsps_survived", "BSPs survived after the push", ""),
    ("time_to_fall", "time to fall", "s"),
    ("steps_to_recover", "steps to recover", ""),
    ("distance", "distance", "m"),
    ("min_hip_height", "min hip height", "m"),
    ("simulated", "simulated", ""),
    ("no_gait_reason", "no gait: reason", ""),
)


# ---------------------------------------------------------------------------------------------
# numbers and text


def esc(text):
    return html.escape(str(text), quote=True)


def exact(v):
    """A number as it ran: the shortest decimal of the double ('70', '-0.05', '1e-05')."""
    if v is None or isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)):
        return "" if v is None else str(v)
    v = float(v)
    if not math.isfinite(v):
        return str(v)
    if v == int(v) and abs(v) < 1e15:
        return str(int(v))
    return repr(v)


def num(v, digits=4):
    """A result as the page writes it: `digits` significant digits; '' for null."""
    if v is None:
        return ""
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return "%.*g" % (digits, v) if math.isfinite(v) else str(v)
    return str(v)


def with_unit(text, unit):
    return "%s %s" % (text, unit) if text != "" and unit and unit != "1" else text


get = rp.get  # a value at a dotted key path, or a default


def first_of(doc, *paths):
    for p in paths:
        v = get(doc, p)
        if v is not None:
            return v
    return None


def outcome_label(c):
    if c == rp.NOT_IN_SHARD:
        return "not in this shard"
    return rp.OUTCOME_LABELS.get(c, c)


def seconds_text(s):
    if s is None:
        return ""
    if s < 90:
        return "%.3g s" % s
    if s < 5400:
        return "%dm%02ds" % (s // 60, s % 60)
    return "%dh%02dm" % (s // 3600, (s % 3600) // 60)


# ---------------------------------------------------------------------------------------------
# dry-run estimates: what `reinit ... --dry-run` printed

_DURATION = re.compile(r"(\d+)h(\d+)m|(\d+)m(\d+)s|([\d.]+(?:e[-+]?\d+)?) days|(\d+)s")


def duration_s(text):
    """Seconds of a duration as reinit prints it (fmt_duration: '7s', '16m32s', '8h21m', '1.2e+03 days')."""
    m = _DURATION.fullmatch(text.strip())
    if not m:
        return None
    h, mi, m2, s2, days, s = m.groups()
    if h is not None:
        return int(h) * 3600 + int(mi) * 60
    if m2 is not None:
        return int(m2) * 60 + int(s2)
    if days is not None:
        return float(days) * 86400
    return float(s)


def parse_estimate(path):
    """{"seconds", "threads", "line", "file"} from a dry-run's output: the line 'estimated wall
    time ...' (the sum of a calibration's search and final stage; an adaptive map's 'at most ...
    in all')."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise rp.InputError(path, "cannot read: %s" % e.strerror)
    except UnicodeDecodeError as e:
        raise rp.InputError(path, "not a UTF-8 text file (byte %d)" % e.start)
    line = next((ln for ln in text.splitlines() if ln.startswith("estimated wall time")), None)
    if line is None:
        raise rp.InputError(path, "no line 'estimated wall time ...': not what a --dry-run prints")
    threads = re.search(r"with (\d+) thread", line)
    rest = line.split(":", 1)[1]
    # the central estimate, in seconds: "12s (12.3 s; ...)" (an adaptive map's "in all 2s (1.51 s; ...)")
    central = re.match(r"\s*(?:in all )?\S+(?: days)? \(([\d.]+(?:e[-+]?\d+)?) s[;)]", rest)
    tokens = re.findall(r"\d+h\d+m|\d+m\d+s|[\d.]+(?:e[-+]?\d+)? days|\d+s\b", rest)
    if central:
        secs = float(central.group(1))
    elif "search" in rest and "final stage" in rest and len(tokens) >= 2:
        secs = duration_s(tokens[0]) + duration_s(tokens[1])
    elif "in all" in rest:  # no central estimate: the bound
        m = re.search(r"(\S+(?: days)?) in all", rest)
        secs = duration_s(m.group(1)) if m else None
    else:
        secs = duration_s(tokens[0]) if tokens else None
    if secs is None:
        raise rp.InputError(path, "cannot read the duration in %r" % line)
    return {"seconds": secs, "threads": int(threads.group(1)) if threads else None, "line": line.strip(),
            "file": path}


# ---------------------------------------------------------------------------------------------
# SVG from a matplotlib figure


def figure_svg(fig, prefix, layer=None):
    """The figure as SVG text for inlining: no XML prologue, DOCTYPE, metadata or namespace
    URLs; every id prefixed (figures share matplotlib's ids), `layer(fig, height)` (SVG text of
    elements in the figure's coordinates) appended on top. The figure is closed."""
    import matplotlib.pyplot as plt
    fig.set_dpi(72)  # SVG user units are points: display coordinates are then SVG coordinates
    buf = io.StringIO()
    fig.savefig(buf, format="svg", dpi=72)
    text = buf.getvalue()
    extra = layer(fig, fig.get_figheight() * 72.0) if layer else ""
    plt.close(fig)
    text = re.sub(r"<\?xml[^>]*\?>\s*", "", text)
    text = re.sub(r"<!DOCTYPE[^>]*>\s*", "", text)
    text = re.sub(r"\s*<metadata>.*?</metadata>", "", text, flags=re.S)
    text = re.sub(r'\s+xmlns(:\w+)?="[^"]*"', "", text)
    text = re.sub(r'\bid="([^"]+)"', lambda m: 'id="%s-%s"' % (prefix, m.group(1)), text)
    text = re.sub(r"url\(#([^)]+)\)", lambda m: "url(#%s-%s)" % (prefix, m.group(1)), text)
    text = re.sub(r'href="#([^"]+)"', lambda m: 'href="#%s-%s"' % (prefix, m.group(1)), text)
    # scaled to the column (the viewBox keeps the aspect), up to 1.7 times its size in points
    width = fig.get_figwidth() * 72.0
    text = re.sub(r'<svg\s+width="[^"]*"\s+height="[^"]*"', '<svg class="figure" role="img" style="max-width: %.0fpx"'
                  % (1.7 * width), text, count=1)
    return text.replace("</svg>", extra + "</svg>")


def grid_layer(info, m, map_id):
    """The hover layer of a heatmap: a transparent rect over each drawn cell, data-cell its cell
    number in the whole map, placed by the axes' own transform."""
    def layer(fig, height):
        ax, xe, ye = info["ax"], info["xe"], info["ye"]
        px = ax.transData.transform(np.column_stack([xe, np.full(len(xe), ye[0])]))[:, 0]
        py = height - ax.transData.transform(np.column_stack([np.full(len(ye), xe[0]), ye]))[:, 1]
        out = ['<g class="cells" data-map="%s">' % map_id]
        at = list(info["idx"])
        for iy in range(len(ye) - 1):
            for ix in range(len(xe) - 1):
                at[info["xk"]] = ix
                if info["yk"] is not None:
                    at[info["yk"]] = iy
                k = int(np.ravel_multi_index(at, m.shape))
                x0, x1 = sorted((px[ix], px[ix + 1]))
                y0, y1 = sorted((py[iy], py[iy + 1]))
                out.append('<rect data-cell="%d" x="%.2f" y="%.2f" width="%.2f" height="%.2f"/>'
                           % (k, x0, y0, x1 - x0, y1 - y0))
        return "\n".join(out) + "</g>"
    return layer


def scatter_layer(info, m, map_id):
    """The hover layer of a sampled map: a transparent circle over each drawn point."""
    def layer(fig, height):
        pts = info["ax"].transData.transform(np.column_stack([info["x"], info["y"]]))
        r = max(3.0, math.sqrt(info["size"]) / 2.0)
        out = ['<g class="cells" data-map="%s">' % map_id]
        outcome = m.result("outcome")
        for k, (x, y) in enumerate(pts):
            if outcome[k] != rp.NOT_IN_SHARD:
                out.append('<circle data-cell="%d" cx="%.2f" cy="%.2f" r="%.2f"/>' % (k, x, height - y, r))
        return "\n".join(out) + "</g>"
    return layer


# ---------------------------------------------------------------------------------------------
# an output and its section of the page


class Table:
    def __init__(self, caption, header, rows, row_ids=None, note=""):
        self.caption, self.header, self.rows, self.row_ids, self.note = caption, header, rows, row_ids, note


class Output:
    """One output: what its section shows."""

    def __init__(self, path, label, index, estimate):
        self.path, self.label, self.index, self.estimate = path, label, index, estimate
        self.id = "o%d" % index
        self.doc = rp.load_json(path)
        if not isinstance(self.doc, dict):
            raise rp.InputError(path, "expected a JSON object (an output of reinit)")
        self.kind = detect_kind(self.doc, path)
        self.subkind = KIND_TITLES[self.kind]
        self.figures = []     # (caption, svg)
        self.numbers = []     # (what, value text)
        self.tables = []
        self.hover = None     # the cells' data for the heatmaps' hover, by map id
        self.headline = ""    # the answer in one line, for the comparison

    def figure(self, caption, fig, layer=None):
        prefix = "%s-f%d" % (self.id, len(self.figures))
        self.figures.append((caption, figure_svg(fig, prefix, layer)))

    def add(self, what, value):
        self.numbers.append((what, value))


def detect_kind(doc, path):
    fmt = doc.get("format")
    if fmt == rp.MAP_FORMAT:
        return "map"
    if fmt == rp.CURVE_FORMAT:
        return "critical"
    if doc.get("kind") == "reinit-mfpt":
        return "mfpt"
    if fmt == "reinit-branch":
        return "branch"
    if fmt == "reinit-calibration":
        return "calibration"
    if doc.get("mode") in ("schedule", "policy") and "objective" in doc:
        return "optimize"
    raise rp.InputError(path, "not an output of reinit sweep, critical, mfpt, optimize, branch or calibrate "
                              "(no 'format', 'kind' or 'mode' field that names one)")


def config_file(out):
    return first_of(out.doc, "run.config_file", "config_file")


def replay_config(out):
    """The config path as a command takes it (shell-quoted), or CONFIG when not recorded."""
    path = config_file(out)
    return shlex.quote(path) if isinstance(path, str) and path else "CONFIG"


# ---------------------------------------------------------------------------------------------
# survival maps


def cell_value_rows(m):
    """Each axis's value per cell of the whole map: [axis][cell]."""
    if m.is_list:
        return [np.asarray(v, float) for v in m.cell_values]
    index = np.indices(m.shape).reshape(len(m.shape), -1)
    return [np.asarray(a["values"], float)[index[k]] for k, a in enumerate(m.axes)]


def by_values(m, values, k):
    """The --cell argument that names cell k by its axis values (each axis's path=value; in an axis
    group, one of its paths whose value no other point of the group has), None for a sample."""
    if m.sampled:
        return None
    parts, groups = [], {}
    for j, a in enumerate(m.axes):
        if a.get("group") is None:
            parts.append("%s=%s" % (a["path"], exact(values[j][k])))
        else:
            groups.setdefault(a["group"], []).append(j)
    for members in groups.values():
        unique = [j for j in members if int(np.sum(m.axes[j]["values"] == values[j][k])) == 1]
        if not unique:
            return None
        parts.append("%s=%s" % (m.axes[unique[0]]["path"], exact(values[unique[0]][k])))
    return ",".join(parts)


def map_kind(m):
    if m.shard is not None:
        sh = get(m.shard, "run.shard") or {}
        what = "shard %s of %s" % (sh.get("index", "?"), sh.get("count", "?"))
        return "%s of a %s" % (what, "sampled map" if m.sampled else "grid")
    if m.sampled:
        return "sampled map"
    if isinstance(m.doc["results"].get("simulated"), list):
        return "adaptive map"
    return "survival map (grid)" if not m.is_list else "survival map (axis groups)"


def slices_of(m):
    """The --slice arguments of the heatmaps to draw: [[]] for a 2-D map, one list per slice of
    the other axes when there are at most MAX_SLICES, else the first slice only; and a note."""
    import plot_heatmap
    if m.is_list or len(m.axes) <= 2:
        return [[]], ""
    args = plot_heatmap.parse_args([m.path])
    xk, yk = plot_heatmap.choose_axes(m, args)
    rest = [k for k in range(len(m.axes)) if k not in (xk, yk)]
    combos = [[]]
    for k in rest:
        combos = [c + ["%s=%s" % (m.axes[k]["path"], exact(v))] for c in combos for v in m.axes[k]["values"]]
    if len(combos) <= MAX_SLICES:
        return combos, ""
    return combos[:1], ("%d slices of the axes not drawn; the first is drawn (scripts/plot_heatmap.py --slice draws "
                        "any)" % len(combos))


def map_numbers(out, m):
    outcome = m.result("outcome")
    cells = int(outcome.size)
    have = outcome != rp.NOT_IN_SHARD
    n = int(have.sum())
    out.add("cells", "%d" % cells if m.shard is None else "%d of the map's %d (this shard)" % (n, cells))
    counts = [(c, int((outcome == c).sum())) for c in m.classes]
    for c, k in counts:
        if k:
            out.add(outcome_label(c), "%d (%.1f %%)" % (k, 100.0 * k / max(n, 1)))
    walking = dict(counts).get("walking", 0)
    out.headline = "%d of %d cells walking (%.1f %%)" % (walking, n, 100.0 * walking / max(n, 1))
    bs = m.doc.get("basin_stability")
    if isinstance(bs, dict):
        for c in m.classes:
            e = bs.get(c)
            if isinstance(e, dict) and isinstance(e.get("ci95"), list) and e.get("count"):
                out.add("basin stability: %s" % outcome_label(c), "%.4f, 95 %% Wilson interval [%.4f, %.4f] (%d of %s)"
                        % (e["fraction"], e["ci95"][0], e["ci95"][1], e["count"], bs.get("n", "?")))
        w = bs.get("walking")
        if isinstance(w, dict) and isinstance(w.get("ci95"), list):
            out.headline = "basin stability %.4f [%.4f, %.4f] over %s cells" % (w["fraction"], w["ci95"][0],
                                                                               w["ci95"][1], bs.get("n", "?"))
    ad = m.doc.get("adaptive")
    if isinstance(ad, dict):
        out.add("adaptive", "%s cells run, %s filled from their corners, over %s levels" % (
            ad.get("simulated"), ad.get("filled"), ad.get("levels")))
        ver = ad.get("verify")
        if isinstance(ver, dict):
            out.add("verification of filled cells", "%s of %s wrong" % (ver.get("wrong"), ver.get("cells")))
    for name, v in sorted(m.markers.items()):
        out.add("marker: %s" % name, exact(v) if isinstance(v, (int, float)) else esc(v))


def threshold_text(m, idx):
    """The unmodulated survival threshold at a slice, as plot_heatmap.py marks it, or None."""
    import plot_heatmap
    if m.is_list or m.push_axis() is None or m.phi_c_axis() is None or "phi_c_normal" not in m.markers:
        return None
    th = plot_heatmap.unmodulated_threshold(m, idx)
    if th is None:
        return None
    force, j, phi, _ = th
    pa = m.axes[m.push_axis()]
    at = "at %s = %s %s (grid value nearest phi_c_normal)" % (m.axes[m.phi_c_axis()]["name"], exact(phi),
                                                            m.axes[m.phi_c_axis()]["unit"])
    if force is None:
        return "no push walks " + at
    k, verdict = plot_heatmap.threshold_bracket(m, idx, j)
    if k is None:
        return "walking up to the grid's largest |%s|, %s %s, %s: threshold beyond the grid" % (
            pa["name"], exact(force), pa["unit"], at)
    nxt = abs(float(pa["values"][k]))
    return "walks up to %s %s, %s at %s %s, %s: threshold about %s %s" % (
        exact(force), pa["unit"], outcome_label(verdict), exact(nxt), pa["unit"], at, exact(0.5 * (force + nxt)),
        pa["unit"])


def map_hover(out, m, values, drawn):
    cols = [f for f, _, _ in RESULT_COLUMNS if isinstance(m.doc["results"].get(f), list)]
    res = m.doc["results"]
    rows = {}
    for k in sorted(drawn):
        rows[str(k)] = [float(values[j][k]) for j in range(len(m.axes))] + [res["outcome"][k]] + \
                       [res[f][k] for f in cols] + [by_values(m, values, k)]
    return {"config": config_file(out) or None, "command": "reinit sweep %s --cell " % replay_config(out),
            "cells": int(m.result("outcome").size),
            "axes": [{"name": a["name"], "path": a["path"], "unit": a["unit"]} for a in m.axes],
            "fields": [{"field": f, "title": t, "unit": u} for f, t, u in RESULT_COLUMNS if f in cols],
            "labels": {c: outcome_label(c) for c in list(m.classes) + [rp.NOT_IN_SHARD]},
            "shard": m.shard is not None, "rows": rows}


def map_table(out, m, values):
    res = m.doc["results"]
    cols = [(f, t, u) for f, t, u in RESULT_COLUMNS if isinstance(res.get(f), list)]
    header = ["cell"] + [with_unit(a["name"], "[%s]" % a["unit"] if a["unit"] not in ("", "1") else "")
                         for a in m.axes] + ["outcome"] + [t + (" [%s]" % u if u else "") for _, t, u in cols]
    n = int(m.result("outcome").size)
    rows, ids = [], []
    for k in range(min(n, MAX_TABLE_ROWS)):
        rows.append([str(k)] + [exact(values[j][k]) for j in range(len(m.axes))] + [outcome_label(res["outcome"][k])]
                    + [num(res[f][k]) for f, _, _ in cols])
        ids.append("%s-cell-%d" % (out.id, k))
    note = "" if n <= MAX_TABLE_ROWS else "the first %d of %d cells (the map's CSV, reinit sweep --csv, has all)" % (
        MAX_TABLE_ROWS, n)
    out.tables.append(Table("every cell (hover a heatmap cell for its values and the command that replays it)",
                            header, rows, ids, note))


def build_map(out):
    import plot_heatmap
    m = rp.SurvivalMap(out.path, rp.load_document(out.path, rp.MAP_FORMAT, rp.MAP_VERSIONS,
                                                  "a survival map of 'reinit sweep'"), shard=True)
    out.subkind = map_kind(m)
    map_numbers(out, m)
    values = cell_value_rows(m)
    drawn = set()
    map_id = out.id + "-map"
    slices, note = slices_of(m)
    adaptive = isinstance(m.doc["results"].get("simulated"), list) and m.shard is None
    for sl in slices:
        argv = [out.path] + sum((["--slice", s] for s in sl), []) + (["--simulated"] if adaptive else [])
        args = plot_heatmap.parse_args(argv)
        fig, info = plot_heatmap.draw_map(args, m)
        if info["kind"] == "grid":
            layer = grid_layer(info, m, map_id)
            at = list(info["idx"])
            for iy in range(len(info["ye"]) - 1):
                for ix in range(len(info["xe"]) - 1):
                    at[info["xk"]] = ix
                    if info["yk"] is not None:
                        at[info["yk"]] = iy
                    drawn.add(int(np.ravel_multi_index(at, m.shape)))
            th = threshold_text(m, info["idx"])
            if th:
                out.add("unmodulated survival threshold" + (" (%s)" % ", ".join(sl) if sl else ""), th)
        else:
            layer = scatter_layer(info, m, map_id)
            drawn.update(k for k in range(len(info["x"])) if m.result("outcome")[k] != rp.NOT_IN_SHARD)
        caption = "heatmap" + (" at " + ", ".join(sl) if sl else "") + ": hover a cell for its values, click to pin"
        out.figure(caption, fig, layer)
    if note:
        out.add("heatmaps", note)
    out.hover = {map_id: map_hover(out, m, values, drawn)}
    map_table(out, m, values)


# ---------------------------------------------------------------------------------------------
# critical curves, mfpt reports, optimize outputs, branches, calibrations


def build_critical(out):
    import plot_critical
    curve = rp.CriticalCurve(out.path)
    args = plot_critical.parse_args([out.path])
    out.figure("critical curve", plot_critical.make_figure(args, curve))
    ca = curve.critical
    out.subkind = "critical curve (bands)" if curve.bands else "critical curve"
    out.add("points", plot_critical.summary(curve))
    out.add("critical axis", "%s (%s) on [%s, %s] %s to %s" % (ca["name"], ca["path"], exact(ca["start"]),
                                                              exact(ca["stop"]), ca["unit"], exact(ca["tolerance"])))
    unit = ca["unit"] if ca["unit"] != "1" else ""
    at = lambda p: ", ".join("%s = %s" % (a["name"], exact(p["at"][a["path"]])) for a in curve.axes)
    if not curve.bands:
        b = [p for p in curve.points if p["status"] == "boundary"]
        if b:
            lo, hi = min(b, key=lambda p: p["survived"]), max(b, key=lambda p: p["survived"])
            out.add("lowest boundary", "survived %s, fell %s %s at %s" % (exact(lo["survived"]), exact(lo["fell"]), unit,
                                                                         at(lo)))
            out.add("highest boundary", "survived %s, fell %s %s at %s" % (exact(hi["survived"]), exact(hi["fell"]),
                                                                          unit, at(hi)))
            out.headline = "critical %s %s-%s %s" % (ca["name"], exact(lo["survived"]), exact(hi["survived"]), unit)
        else:
            out.headline = "no boundary found"
    else:
        nb = sum(len(p["bands"]) for p in curve.points)
        out.headline = "%d walking bands over %d points" % (nb, len(curve.points))
    header = ["point"] + [with_unit(a["name"], "[%s]" % a["unit"] if a["unit"] not in ("", "1") else "")
                          for a in curve.axes] + ["status"]
    res = curve.doc["results"]
    if curve.bands:
        header += ["bands: from..to (below, above)", "runs"]
        rows = [[str(i)] + [exact(p["at"][a["path"]]) for a in curve.axes] + [p["status"],
                "; ".join("%s..%s (%s, %s)" % (exact(b["from"]), exact(b["to"]), exact(b["below"]), exact(b["above"]))
                          for b in p["bands"]) or "none", num(res[i].get("runs"))] for i, p in enumerate(curve.points)]
    else:
        header += ["survived", "fell", "outcome at fell", "islands", "runs"]
        rows = [[str(i)] + [exact(p["at"][a["path"]]) for a in curve.axes] + [
                p["status"], exact(p["survived"]), exact(p["fell"]), str(res[i].get("outcome") or ""),
                ", ".join(exact(v) for v in p["islands"]), num(res[i].get("runs"))] for i, p in enumerate(curve.points)]
    out.tables.append(Table("every point", header, rows))


def mfpt_numbers(out, doc, prefix=""):
    ms, sec = doc.get("mfpt_steps", {}), doc.get("mfpt_seconds", {})
    tag = "RMST" if ms.get("restricted") else "MFPT"
    out.add(prefix + "%s [steps]" % tag, "%s, 95 %% interval [%s, %s]%s" % (
        num(ms.get("estimate")), num(ms["ci95"][0]), num(ms["ci95"][1]),
        " (restricted mean to %s steps: some runs censored)" % exact(ms.get("restricted_to")) if ms.get("restricted") else ""))
    if sec:
        out.add(prefix + "%s [s]" % tag, "%s, 95 %% interval [%s, %s]" % (num(sec.get("estimate")), num(sec["ci95"][0]),
                                                                       num(sec["ci95"][1])))
    done, total = doc.get("realisations_done"), doc.get("realisations")
    out.add(prefix + "realisations", "%s of %s" % (done, total) if total is not None else str(done))
    fc = doc.get("fall_classes")
    if isinstance(fc, dict):
        out.add(prefix + "outcomes", ", ".join("%s %s" % (outcome_label(c), v) for c, v in fc.items()))


def build_mfpt(out):
    import plot_km
    plot_km.load_report(out.path, out.doc)
    args = plot_km.parse_args([out.path, "--labels", out.label])
    out.figure("Kaplan-Meier survival", plot_km.make_figure(args))
    mfpt_numbers(out, out.doc)
    ms = out.doc["mfpt_steps"]
    out.headline = "%s %s [%s, %s] steps" % ("RMST" if ms.get("restricted") else "MFPT", num(ms["estimate"]),
                                             num(ms["ci95"][0]), num(ms["ci95"][1]))
    records_table(out, out.doc.get("records") or [], "every realisation")
    survival_table(out, out.doc)


def records_table(out, records, caption):
    rows = [[num(r.get("index")), num(r.get("steps")), num(r.get("seconds")), outcome_label(r.get("outcome")),
             num(r.get("censored")), str(len(r.get("pushes") or []))] for r in records[:MAX_TABLE_ROWS]]
    out.tables.append(Table(caption, ["realisation", "steps", "seconds", "outcome", "censored", "pushes"], rows))


def survival_table(out, doc):
    s = doc["survival"]
    keys = [k for k in ("steps", "s", "lo", "hi", "at_risk") if isinstance(s.get(k), list)]
    rows = [[num(s[k][i]) for k in keys] for i in range(len(s["steps"]))]
    out.tables.append(Table("Kaplan-Meier table (95 % log-log band)", [{"s": "P(walking after k steps)", "steps": "k",
                                                                       "lo": "lower", "hi": "upper",
                                                                       "at_risk": "at risk"}[k] for k in keys], rows))


def pol_type(doc):
    pol = doc.get("policy")
    return pol.get("type") if isinstance(pol, dict) else None


def optimize_figure(doc):
    """The search: the schedule (or policy) found against phi_c_normal, and the objective per
    evaluation with the best so far."""
    args = argparse.Namespace(width=8.0, height=3.4)
    fig, (a1, a2) = rp.subplots(args, 1, 2)
    normal = get(doc, "config.scenario.model.posture.phi_c_normal")
    if doc.get("mode") == "schedule":
        vals = doc.get("schedule") or []
        a1.bar(range(len(vals)), vals, color=rp.OKABE_ITO["bluish_green"], width=0.6, label="schedule found")
        a1.set_xlabel("BSP after the first push [1]")
        a1.set_xticks(range(len(vals)))
        a1.set_ylabel(rp.PHI_C + " [rad]")
    else:
        params = doc.get("parameters") or []
        xs = range(len(params))
        a1.plot(xs, [p.get("start") for p in params], "s", color=rp.GREY, label="start")
        a1.plot(xs, [p.get("tuned") for p in params], "o", color=rp.OKABE_ITO["bluish_green"], label="tuned")
        a1.set_xticks(list(xs))
        a1.set_xticklabels([rp.notation(p.get("name", "?")) for p in params], rotation=30, fontsize=7)
        a1.set_ylabel("policy value [rad]" if pol_type(doc) == "table" else "policy value (gains: per unit of the state)")
    if isinstance(normal, (int, float)):
        a1.axhline(normal, color="black", ls="--", lw=1, label=rp.PHI_C_NORMAL)
    a1.legend(loc="best", frameon=False)
    hist = [h for h in doc.get("history") or [] if isinstance(h, (int, float))]
    if hist:
        best = np.minimum.accumulate(hist)
        a2.plot(range(1, len(hist) + 1), hist, ".", ms=2, color=rp.GREY, label="evaluation")
        a2.plot(range(1, len(hist) + 1), best, "-", color="black", lw=1.2, label="best so far")
        if min(hist) > 0:
            a2.set_yscale("log")
        a2.legend(loc="best", frameon=False)
    a2.set_xlabel("evaluation [1]")
    a2.set_ylabel("objective [1]")
    fig.suptitle("reinit optimize: %s, %s after %s evaluations" % (doc.get("mode"), doc.get("result"),
                                                                  doc.get("evaluations")), fontsize=10)
    rp.provenance_footer(fig, doc)
    return fig


def build_optimize(out):
    doc = out.doc
    out.subkind = "optimize output (%s)" % doc.get("mode")
    out.figure("the search", optimize_figure(doc))
    out.add("search", "%s after %s evaluations, objective %s" % (doc.get("result"), doc.get("evaluations"),
                                                                num(doc.get("objective"), 6)))
    if doc["mode"] == "schedule":
        out.add("schedule [rad]", ", ".join(num(v) for v in doc.get("schedule") or []))
        out.add("survives, recovered", "%s, %s" % (num(doc.get("survives")), num(doc.get("recovered"))))
        for key, what in (("verified", "re-simulated"), ("long_run", "long run"), ("baseline", "phi_c_normal everywhere")):
            r = doc.get(key)
            if isinstance(r, dict):
                res = r.get("result") or {}
                out.add(what, "%s%s" % (outcome_label(r.get("outcome")), ", falls at %s s" % num(res["fall_time"])
                                        if res.get("fall_time") is not None else ""))
        out.headline = "schedule [%s] rad: %s" % (", ".join(num(v) for v in doc.get("schedule") or []),
                                                   "survives" if doc.get("survives") else "falls")
    else:
        import plot_km
        pol = doc.get("policy") or {}
        out.add("tuned policy", "%s: %s" % (pol.get("type", "?"), ", ".join("%s = %s" % (p.get("name"), num(p.get("tuned")))
                                                                          for p in doc.get("parameters") or [])))
        docs, labels = [], []
        for key, label in (("baseline", "start"), ("tuned", "tuned")):
            sub = doc.get(key)
            if isinstance(sub, dict) and isinstance(sub.get("survival"), dict):
                sub = dict(sub, kind=plot_km.KIND, reinit_version=doc.get("reinit_version"),
                           git_commit=doc.get("git_commit"))
                docs.append(plot_km.load_report(out.path, sub))
                labels.append(label)
                mfpt_numbers(out, sub, label + ": ")
        pr = doc.get("paired")
        if isinstance(pr, dict):
            out.add("paired", "tuned longer in %s, start longer in %s, equal in %s" % (
                pr.get("tuned_longer"), pr.get("baseline_longer"), pr.get("equal")))
        if docs:
            args = plot_km.parse_args([out.path] * len(docs) + ["--labels"] + labels)
            out.figure("the training realisations: start against tuned", plot_km.make_figure(args, docs))
        t = get(doc, "tuned.mfpt_steps.estimate")
        out.headline = "tuned %s policy: MFPT %s steps (start %s)" % (pol.get("type", "?"), num(t),
                                                                     num(get(doc, "baseline.mfpt_steps.estimate")))
    starts = doc.get("starts") or []
    out.tables.append(Table("every start", ["start", "x0", "x", "objective", "global", "local", "evaluations"],
                            [[str(i), ", ".join(num(v) for v in s.get("x0") or []), ", ".join(num(v) for v in s.get("x") or []),
                              num(s.get("objective"), 6), str(s.get("global_result")), str(s.get("local_result")),
                              num(s.get("evaluations"))] for i, s in enumerate(starts)]))
    hist = doc.get("history") or []
    best, rows = math.inf, []
    for i, h in enumerate(hist[:MAX_TABLE_ROWS]):
        best = min(best, h) if isinstance(h, (int, float)) else best
        rows.append([str(i + 1), num(h, 6), num(best, 6)])
    out.tables.append(Table("every evaluation", ["evaluation", "objective", "best so far"], rows))


def build_branch(out):
    import plot_branch
    doc, rows = plot_branch.load_branch(out.path)
    out.figure("the gait along %s" % doc.get("param"), plot_branch.make_figure(plot_branch.parse_args([out.path])))
    out.add("parameter", "%s from %s to %s in %s steps" % (doc.get("param"), exact(doc.get("from")), exact(doc.get("to")),
                                                          doc.get("steps")))
    for key, what in (("lost", "period-1 gait lost"), ("ended", "branch ends")):
        v = doc.get(key)
        out.add(what, "at %s: %s" % (exact(v.get("value")), rp.short_numbers(v.get("reason"))) if isinstance(v, dict)
                else "no")
    lost = doc.get("lost")
    out.headline = ("lost at %s = %s" % (doc.get("param"), exact(lost.get("value"))) if isinstance(lost, dict)
                    else "stable along %s = %s..%s" % (doc.get("param"), exact(doc.get("from")), exact(doc.get("to"))))
    header = ["value", "outcome", "speed [m/s]", "stride period [s]", "dominant |mu|", "stable",
              "critical push: survived [N]", "fell [N]", "peak stance torque hip / knee / ankle [N m/N]"]
    table = []
    for r in rows:
        tq = get(r, "walking.peak_torque_stance_per_weight") or {}
        table.append([exact(r.get("value")), str(get(r, "walking.outcome") or get(r, "lost") or ""),
                      num(get(r, "walking.speed")), num(get(r, "stability.period")),
                      num(get(r, "stability.dominant_modulus")), num(get(r, "stability.stable")),
                      num(get(r, "critical.survived_N")), num(get(r, "critical.fell_N")),
                      " / ".join(num(tq.get(j)) for j in ("hip", "knee", "ankle")) if tq else ""])
    out.tables.append(Table("every value", header, table))


def term_text(t):
    v = t.get("value")
    if isinstance(v, dict):
        return ", ".join("%s %s" % (k, num(x)) for k, x in v.items())
    return num(v)


def build_calibration(out):
    import plot_calibration
    doc = out.doc
    plot_calibration.load_calibration(out.path, "critical_push", "phi_c_gain")
    out.figure("every candidate", plot_calibration.make_figure(plot_calibration.parse_args([out.path])))
    res, start = doc.get("result") or {}, get(doc, "start_point.eval") or {}
    out.add("objective", "%s (start point %s)%s" % (num(res.get("objective"), 6), num(start.get("objective"), 6),
                                                   "" if res.get("feasible", True) else ", not feasible"))
    for p in doc.get("parameters") or []:
        out.add("parameter %s" % p.get("name"), "%s (start %s, bounds [%s, %s])" % (
            num(p.get("value"), 6), num(p.get("start"), 6), num(p.get("lower"), 6), num(p.get("upper"), 6)))
    for name, t in (res.get("terms") or {}).items():
        target = t.get("target") or {}
        tg = ", ".join("%s %s" % (k.replace("_", " "), json.dumps(v)) for k, v in target.items() if k != "unit")
        out.add("term %s" % name, "%s %s (target %s; penalty %s)" % (term_text(t), target.get("unit", ""), tg,
                                                                      num(t.get("penalty"))))
    s = doc.get("search") or {}
    out.add("search", "%s after %s evaluations" % (s.get("result"), s.get("evaluations")))
    out.headline = "objective %s (start %s)" % (num(res.get("objective")), num(start.get("objective")))
    names = [p.get("name") for p in doc.get("parameters") or []]
    terms = sorted({k for e in doc.get("evaluations") or [] if isinstance(e.get("terms"), dict) for k in e["terms"]})
    rows = []
    for i, e in enumerate((doc.get("evaluations") or [])[:MAX_TABLE_ROWS]):
        rows.append([str(i)] + [num(v, 6) for v in e.get("x") or []] + [num(e.get("objective"), 6), str(e.get("lost") or "")]
                    + [term_text(e["terms"][k]) if k in (e.get("terms") or {}) else "" for k in terms])
    out.tables.append(Table("every evaluation", ["evaluation"] + names + ["objective", "lost"] + terms, rows))


BUILDERS = {"map": build_map, "critical": build_critical, "mfpt": build_mfpt, "optimize": build_optimize,
            "branch": build_branch, "calibration": build_calibration}


def provenance(out):
    """(what, value) of where the output came from."""
    doc = out.doc
    rows = [("reinit version", first_of(doc, "reinit_version")), ("commit", first_of(doc, "git_commit")),
            ("config hash", first_of(doc, "config_hash")), ("instruction set", first_of(doc, "run.simd", "simd")),
            ("engine", first_of(doc, "run.engine", "engine")), ("threads", first_of(doc, "run.threads", "threads"))]
    shard = get(doc, "run.shard")
    if isinstance(shard, dict):
        rows.append(("shard", "%s of %s" % (shard.get("index"), shard.get("count"))))
    wall = first_of(doc, "run.wall_time_s", "wall_time_s")
    rows.append(("wall time", seconds_text(wall) if isinstance(wall, (int, float)) else None))
    est = out.estimate
    if est is None and isinstance(get(doc, "run.estimated_wall_time_s"), (int, float)):
        est = {"seconds": get(doc, "run.estimated_wall_time_s"), "threads": None, "line": "recorded by the run",
               "file": None}
    if est is not None:
        ratio = " (wall time / estimate %.2f)" % (wall / est["seconds"]) \
            if isinstance(wall, (int, float)) and est["seconds"] > 0 else ""
        rows.append(("dry-run estimate", "%s%s%s: %s" % (seconds_text(est["seconds"]),
                                                         " with %d thread(s)" % est["threads"] if est["threads"] else "",
                                                         ratio, est["line"])))
    else:
        rows.append(("dry-run estimate", "none given (--estimate FILE: what --dry-run printed)"))
    cfg = config_file(out)
    rows.append(("config file", cfg + " (as the command named it: relative to the directory it ran in)"
                 if isinstance(cfg, str) and cfg and not os.path.isabs(cfg) else cfg))
    rows.append(("output file", os.path.abspath(out.path)))
    return [(w, "not recorded" if v is None else str(v)) for w, v in rows]


# ---------------------------------------------------------------------------------------------
# several outputs: the comparison


def sign_test(a, b):
    """Two-sided exact binomial p-value of a successes in a + b untied pairs at 1/2."""
    n = a + b
    if n == 0:
        return 1.0
    return min(1.0, 2 * sum(math.comb(n, i) for i in range(min(a, b) + 1)) / 2.0 ** n)


def comparison(outputs):
    """(figures, table rows) comparing the outputs: one Kaplan-Meier plot of the mfpt reports (and
    their realisations paired with the first's when they share the seed), one bar chart of the
    sampled maps' basin stability."""
    figures, rows = [], []
    mf = [o for o in outputs if o.kind == "mfpt"]
    ref = mf[0] if mf else None
    for o in outputs:
        row = [o.label, o.subkind, o.headline]
        if o.kind == "mfpt" and o is not ref:
            same = get(o.doc, "config.seed") == get(ref.doc, "config.seed") and \
                len(o.doc.get("records") or []) == len(ref.doc.get("records") or [])
            if same:
                a, b = o.doc["records"], ref.doc["records"]
                longer = sum(x["steps"] > y["steps"] for x, y in zip(a, b))
                shorter = sum(x["steps"] < y["steps"] for x, y in zip(a, b))
                row.append("against %s: longer in %d, shorter in %d, tied in %d (sign test p = %.2g)" % (
                    ref.label, longer, shorter, len(a) - longer - shorter, sign_test(longer, shorter)))
            else:
                row.append("not paired with %s: other seed or realisations" % ref.label)
        else:
            row.append("")
        rows.append(row)
    if len(mf) > 1:
        import plot_km
        args = plot_km.parse_args([o.path for o in mf] + ["--labels"] + [o.label for o in mf])
        figures.append(("Kaplan-Meier survival of the mfpt reports", figure_svg(plot_km.make_figure(args), "cmp-km")))
    sampled = [o for o in outputs if o.kind == "map" and "basin_stability" in o.doc and "cell_index" not in o.doc]
    if len(sampled) > 1:
        import plot_basin_bars
        args = plot_basin_bars.parse_args([o.path for o in sampled] + ["--labels"] + [o.label for o in sampled])
        figures.append(("basin stability of the sampled maps", figure_svg(plot_basin_bars.make_figure(args), "cmp-bs")))
    return figures, rows


# ---------------------------------------------------------------------------------------------
# the page

CSS = """
body { font-family: system-ui, -apple-system, "Segoe UI", "DejaVu Sans", sans-serif; margin: 1.2em; color: #222;
       font-size: 14px; }
h1 { font-size: 1.5em; margin: 0 0 .3em; } h2 { font-size: 1.25em; margin: .2em 0 .4em; }
h3 { font-size: 1.05em; margin: 1em 0 .3em; }
.outputs { display: grid; gap: 1.5em; grid-template-columns: repeat(var(--cols), minmax(0, 1fr)); }
@media (max-width: 900px) { .outputs { grid-template-columns: minmax(0, 1fr); } }
section.output, section.comparison { border-top: 3px solid #009E73; padding-top: .4em; min-width: 0; }
.kind { color: #555; font-weight: normal; }
svg.figure { width: 100%; height: auto; display: block; margin: .3em 0; }
figure { margin: 0 0 1em; } figcaption { color: #555; font-size: .9em; }
table { border-collapse: collapse; font-size: .9em; }
td, th { border: 1px solid #ddd; padding: .15em .45em; text-align: left; vertical-align: top; }
th { background: #f3f3f3; }
.scroll th { position: sticky; top: 0; }
table.numbers td:first-child { color: #444; white-space: nowrap; }
.scroll { max-height: 32em; overflow: auto; max-width: 100%; }
pre { background: #f7f7f7; padding: .5em; overflow: auto; max-height: 30em; font-size: .85em; }
code { font-size: .95em; }
tr.highlight td { background: #fff3b0; }
g.cells rect, g.cells circle { fill: #000; fill-opacity: 0; pointer-events: all; cursor: pointer; }
g.cells rect:hover, g.cells circle:hover, g.cells .pinned { stroke: #000; stroke-width: 1.5; }
#tooltip { position: absolute; z-index: 10; background: #fffff4; border: 1px solid #888; padding: .4em .6em;
           box-shadow: 2px 2px 6px rgba(0,0,0,.25); font-size: 13px; max-width: 36em; }
#tooltip[hidden] { display: none; }
#tooltip .k { color: #555; } #tooltip code { display: block; margin-top: .2em; white-space: pre-wrap;
           overflow-wrap: anywhere; background: #f2f2f2; padding: .1em .3em; }
#tooltip .outcome { font-weight: bold; }
.note { color: #555; font-size: .9em; }
.headline { font-weight: bold; margin: 0 0 .4em; }
"""

JS = r"""
(function () {
  "use strict";
  var data = JSON.parse(document.getElementById("reinit-data").textContent);
  var tip = document.getElementById("tooltip");
  var pinned = null;
  function fmt(v, digits) {
    if (v === null || v === undefined) return "\u2013";
    if (typeof v === "boolean") return v ? "yes" : "no";
    if (typeof v === "number") return digits ? String(Number(v.toPrecision(digits))) : String(v);
    return String(v);
  }
  function line(parent, key, label, value, cls) {
    var div = document.createElement("div");
    if (key !== null) div.setAttribute("data-key", key);
    if (cls) div.className = cls;
    var k = document.createElement("span"); k.className = "k"; k.textContent = label + ": ";
    var v = document.createElement("span"); v.className = "v"; v.textContent = value;
    div.appendChild(k); div.appendChild(v); parent.appendChild(div);
  }
  function code(parent, text) {
    var c = document.createElement("code"); c.textContent = text; parent.appendChild(c);
  }
  function show(el) {
    var map = data.maps[el.closest("[data-map]").getAttribute("data-map")];
    var k = el.getAttribute("data-cell");
    var row = map.rows[k];
    if (!row) return;
    tip.textContent = "";
    var head = document.createElement("div"); head.setAttribute("data-key", "cell");
    head.textContent = "cell " + k + " of " + map.cells; tip.appendChild(head);
    var n = map.axes.length;
    map.axes.forEach(function (a, j) {
      line(tip, a.path, a.name, fmt(row[j]) + (a.unit && a.unit !== "1" ? " " + a.unit : ""));
    });
    line(tip, "outcome", "outcome", map.labels[row[n]] || row[n], "outcome");
    map.fields.forEach(function (f, j) {
      line(tip, f.field, f.title, fmt(row[n + 1 + j], 4) + (f.unit && row[n + 1 + j] !== null ? " " + f.unit : ""));
    });
    var by = row[n + 1 + map.fields.length];
    var cmds = document.createElement("div"); cmds.setAttribute("data-key", "replay");
    var t = document.createElement("span"); t.className = "k"; t.textContent = "replay the cell:"; cmds.appendChild(t);
    code(cmds, map.command + k);
    if (by) code(cmds, map.command + '"' + by + '"');
    tip.appendChild(cmds);
    tip.hidden = false;
    var r = el.getBoundingClientRect();
    var x = window.scrollX + r.right + 12, y = window.scrollY + r.top;
    var w = tip.offsetWidth;
    if (r.right + 12 + w > document.documentElement.clientWidth) x = Math.max(0, window.scrollX + r.left - w - 12);
    tip.style.left = x + "px"; tip.style.top = y + "px";
  }
  function cellOf(target) { return target && target.closest ? target.closest("g.cells [data-cell]") : null; }
  document.addEventListener("mouseover", function (e) {
    var el = cellOf(e.target);
    if (el && !pinned) show(el);
  });
  document.addEventListener("mouseout", function (e) {
    if (cellOf(e.target) && !pinned) tip.hidden = true;
  });
  document.addEventListener("click", function (e) {
    var el = cellOf(e.target);
    if (pinned) { pinned.classList.remove("pinned"); pinned = null; }
    if (!el) { if (!tip.contains(e.target)) tip.hidden = true; return; }
    show(el); pinned = el; el.classList.add("pinned");
    var owner = el.closest("section.output");
    var tr = owner && document.getElementById(owner.id + "-cell-" + el.getAttribute("data-cell"));
    document.querySelectorAll("tr.highlight").forEach(function (r) { r.classList.remove("highlight"); });
    if (tr) { tr.classList.add("highlight"); var d = tr.closest("details"); if (d) d.open = true; }
  });
  // report.html#cell=K (or #oN:cell=K for output N's heatmap) opens with cell K pinned
  var m = /^#(?:(o\d+):)?cell=(\d+)$/.exec(window.location.hash);
  if (m) {
    var scope = m[1] ? document.getElementById(m[1]) : document;
    var el = scope && scope.querySelector('g.cells [data-cell="' + m[2] + '"]');
    if (el) { el.scrollIntoView({block: "center"}); show(el); pinned = el; el.classList.add("pinned"); }
  }
  document.addEventListener("keydown", function (e) {
    if (e.key === "Escape") { if (pinned) pinned.classList.remove("pinned"); pinned = null; tip.hidden = true; }
  });
})();
"""

CSP = ("default-src 'none'; style-src 'unsafe-inline'; script-src 'unsafe-inline'; img-src data:; "
       "font-src 'none'; connect-src 'none'; form-action 'none'; base-uri 'none'")


def html_table(t, table_id=None):
    head = "".join("<th>%s</th>" % esc(h) for h in t.header)
    body = []
    for i, r in enumerate(t.rows):
        rid = ' id="%s"' % t.row_ids[i] if t.row_ids else ""
        body.append("<tr%s>%s</tr>" % (rid, "".join("<td>%s</td>" % esc(c) for c in r)))
    return '<table%s><thead><tr>%s</tr></thead><tbody>%s</tbody></table>' % (
        ' id="%s"' % table_id if table_id else "", head, "\n".join(body))


def data_uri(text):
    return "data:application/json;charset=utf-8," + urllib.parse.quote(text, safe="")


def config_block(out):
    parts = []
    cfg = out.doc.get("config")
    stem = re.sub(r"[^\w.-]+", "_", os.path.splitext(os.path.basename(out.path))[0])
    if cfg is not None:
        text = json.dumps(cfg, indent=1) + "\n"
        parts.append('<p><a download="%s.config.json" href="%s">download the config as the output records it</a> '
                     '(every field with the value it ran with; %d lines)</p>' % (esc(stem), data_uri(text),
                                                                                 text.count("\n")))
        parts.append("<details><summary>show it</summary><pre>%s</pre></details>" % esc(text))
    else:
        parts.append("<p>the output records no config</p>")
    path = config_file(out)
    if isinstance(path, str) and os.path.isfile(path):
        try:
            with open(path, encoding="utf-8") as f:
                text = f.read()
        except (OSError, UnicodeDecodeError):
            text = None
        if text is not None:
            parts.append('<p><a download="%s" href="%s">download %s</a>, the recorded config file as it reads now '
                         '(the commands that replay a cell take it)</p>' % (esc(os.path.basename(path)), data_uri(text),
                                                                          esc(path)))
    return "\n".join(parts)


def section_html(out):
    p = ['<section class="output" id="%s">' % out.id,
         '<h2>%s <span class="kind">(%s)</span></h2>' % (esc(out.label), esc(out.subkind)),
         '<p class="headline">%s</p>' % esc(out.headline)]
    for caption, svg in out.figures:
        p.append("<figure>%s<figcaption>%s</figcaption></figure>" % (svg, esc(caption)))
    p.append("<h3>The answer</h3>")
    p.append('<table class="numbers">%s</table>' % "".join("<tr><td>%s</td><td>%s</td></tr>" % (esc(w), esc(v))
                                                        for w, v in out.numbers))
    p.append("<h3>Provenance</h3>")
    p.append('<table class="numbers provenance">%s</table>' % "".join(
        "<tr><td>%s</td><td>%s</td></tr>" % (esc(w), esc(v)) for w, v in provenance(out)))
    p.append("<h3>Config</h3>")
    p.append(config_block(out))
    for i, t in enumerate(out.tables):
        p.append("<h3>%s (%d)</h3>" % (esc(t.caption[0].upper() + t.caption[1:]), len(t.rows)))
        if t.note:
            p.append('<p class="note">%s</p>' % esc(t.note))
        p.append('<details%s><summary>%d rows</summary><div class="scroll">%s</div></details>' % (
            " open" if len(t.rows) <= 40 else "", len(t.rows), html_table(t, "%s-table-%d" % (out.id, i))))
    p.append("</section>")
    return "\n".join(p)


def script_json(obj):
    """JSON safe inside <script>: no '<' at all (so no '</script>' or '<!--')."""
    return json.dumps(obj, separators=(",", ":"), allow_nan=False).replace("<", "\\u003c")


def page(outputs, title):
    maps = {}
    for o in outputs:
        maps.update(o.hover or {})
    body = []
    if len(outputs) > 1:
        figs, rows = comparison(outputs)
        body.append('<section class="comparison" id="comparison"><h2>Comparison</h2>')
        for caption, svg in figs:
            body.append("<figure>%s<figcaption>%s</figcaption></figure>" % (svg, esc(caption)))
        body.append(html_table(Table("comparison", ["output", "kind", "the answer", "paired"], rows), "comparison-table"))
        body.append("</section>")
    cols = min(len(outputs), 3)
    body.append('<div class="outputs" style="--cols: %d">' % cols)
    body += [section_html(o) for o in outputs]
    body.append("</div>")
    versions = sorted({str(o.doc.get("reinit_version")) for o in outputs})
    nav = " · ".join('<a href="#%s">%s</a>' % (o.id, esc(o.label)) for o in outputs)
    return """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="%s">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="reinit scripts/report.py">
<title>%s</title>
<style>%s</style>
</head>
<body>
<header><h1>%s</h1>
<p class="note">%d output%s of reinit %s: %s. Written by scripts/report.py; the page loads nothing from anywhere.</p>
</header>
%s
<div id="tooltip" role="tooltip" hidden></div>
<script type="application/json" id="reinit-data">%s</script>
<script>%s</script>
</body>
</html>
""" % (CSP, esc(title), CSS, esc(title), len(outputs), "" if len(outputs) == 1 else "s", esc(", ".join(versions)), nav,
       "\n".join(body), script_json({"maps": maps}), JS)


def parse_args(argv=None):
    p = rp.doc_parser(__doc__)
    p.add_argument("outputs", nargs="+", metavar="OUTPUT", help="JSON outputs of reinit (sweep, critical, mfpt, "
                                                                "optimize, branch, calibrate)")
    p.add_argument("-o", "--output", default="report.html", help="the page to write (default: %(default)s)")
    p.add_argument("--title", default=None, help="the page's title (default: made from the outputs)")
    rp.add_labels_arg(p, "label per output")
    p.add_argument("--estimate", action="append", default=[], metavar="FILE",
                   help="what the command's --dry-run printed, one per OUTPUT in order ('-' for none; repeatable)")
    return p.parse_args(argv)


def main(argv=None):
    args = parse_args(argv)
    rp.use_headless_backend()
    labels = rp.input_labels(args.labels, args.outputs, "outputs")
    if len(args.estimate) > len(args.outputs):
        raise rp.InputError("--estimate", "%d files for %d outputs" % (len(args.estimate), len(args.outputs)))
    estimates = [None if f == "-" else parse_estimate(f) for f in args.estimate]
    estimates += [None] * (len(args.outputs) - len(estimates))
    outputs = []
    for i, (path, label, est) in enumerate(zip(args.outputs, labels, estimates)):
        out = Output(path, label, i, est)
        BUILDERS[out.kind](out)
        outputs.append(out)
    title = args.title or "reinit report: " + ", ".join("%s (%s)" % (o.label, o.subkind) for o in outputs)
    text = page(outputs, title)
    try:
        d = os.path.dirname(args.output)
        if d:
            os.makedirs(d, exist_ok=True)
        with open(args.output, "w", encoding="utf-8") as f:
            f.write(text)
    except OSError as e:
        print("%s: error: %s: cannot write: %s" % (os.path.basename(sys.argv[0]), args.output, e.strerror or e),
              file=sys.stderr)
        return 1
    print(args.output)
    return 0


if __name__ == "__main__":
    sys.exit(rp.main_guard(main))
