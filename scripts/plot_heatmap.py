#!/usr/bin/python3
"""Survival heatmap of a `reinit sweep` map: outcome class per cell, phi_c_normal and the
unmodulated survival threshold marked, walking cut off by the grid's edge flagged, optionally the
BSPs survived or the steps to recover written in each cell.

  reinit sweep SWEEP.json -o map.json
  scripts/plot_heatmap.py map.json -o heatmap.png

2-D maps are drawn as they are (push force across, phi_c up, when the map has such axes);
other maps are sliced: choose the two drawn axes with --x/--y and fix the rest with
--slice AXIS=VALUE (nearest grid value; the first value by default). AXIS is an axis index,
its path ("pushes[0].force") or its name ("push force"). --list prints the axes.

The unmodulated survival threshold (a star and a dotted line): at the phi_c grid value nearest
phi_c_normal, midway between the largest walking |push force| and the next grid value beyond it
with a verdict (undecided cells are passed over), where the threshold lies; "at least" the
largest walking push when walking goes on to the grid's edge. Where walking cells touch the edge
of the grid across the push-force or the phi_c axis (not at zero force), a dotted bar marks them
and the legend names the edge: the walking band may extend past the grid. --overlay numbers go in
the cells large enough for them once the figure is laid out, and the legend names them only when
some are drawn (with "only in the k of n cells large enough" when not all are). phi_c is written
as the symbol, as in every figure; an onset-phase axis is labelled in step periods of the map's
snapshot.

A sampled map ("sample" in its config) or one with axis groups is a list of cells: it is drawn
as a scatter, one dot per cell in its outcome's colour, over two of its axes (--x/--y, by
default the first two); the legend gives each class's count and, for a sample, its basin
stability with the 95 % Wilson interval.
"""

import argparse
import os
import sys

import numpy as np

import reinit_plotlib as rp

OVERLAYS = {
    "none": None,
    "bsps": ("bsps_survived", "numbers: BSPs survived after the push"),
    "recover": ("steps_to_recover", "numbers: steps to recover (blank: did not recover)"),
}


def parse_args(argv=None):
    p = rp.doc_parser(__doc__)
    p.add_argument("map", help="survival map JSON written by 'reinit sweep SWEEP.json -o map.json'")
    rp.add_output_args(p, "heatmap.png")
    rp.add_axis_arg(p, "--x", "xaxis", "axis drawn across (default: the push-force axis, else the last axis)")
    rp.add_axis_arg(p, "--y", "yaxis", "axis drawn up (default: the phi_c axis, else the first other axis)")
    p.add_argument("--slice", action="append", default=[], metavar="AXIS=VALUE",
                   help="fix an axis that is not drawn at the grid value nearest VALUE "
                        "(repeatable; unfixed axes take their first value)")
    p.add_argument("--overlay", choices=sorted(OVERLAYS), default="none",
                   help="write a number in each cell large enough for it: 'bsps' = BSPs survived, "
                        "'recover' = steps to recover (default: none)")
    p.add_argument("--no-threshold", action="store_true",
                   help="do not mark the unmodulated survival threshold")
    p.add_argument("--list", action="store_true", help="print the map's axes and exit")
    p.add_argument("--critical", action="append", default=[], metavar="CURVE",
                   help="draw a curve of 'reinit critical' over the map (repeatable): its critical axis and "
                        "one of its other axes must be the map's drawn axes (matched by path)")
    p.add_argument("--simulated", action="store_true",
                   help="adaptive maps: draw the cells filled from their corners lighter, the simulated "
                        "ones in full colour")

    p.add_argument("--mark", action="append", default=[], metavar="X,Y",
                   help="mark a point of the drawn axes (repeatable; --mark=-1,0 when X is negative); a slice of state jumps (both drawn "
                        "axes perturb[...].delta) marks the steady gait, jump 0,0, by itself")
    rp.add_size_args(p, 7.0, 4.6)
    return p.parse_args(argv)


def marked_points(m, args, xk, yk):
    """[(x, y, label)]: the --mark points, or the steady gait (0, 0) of a slice of state jumps."""
    out = []
    for text in args.mark:
        try:
            x, y = (float(v) for v in text.split(","))
        except ValueError:
            raise rp.InputError(m.path, "--mark %s: expected X,Y (two numbers)" % text)
        out.append((x, y, "marked %s" % text))
    paths = [m.axes[k]["path"] for k in (xk, yk) if k is not None]
    if not out and len(paths) == 2 and all(p.startswith("perturb[") and ".delta." in p for p in paths):
        out.append((0.0, 0.0, "steady gait (no jump)"))
    return out


def draw_marks(ax, points):
    """The marked points as black stars; their legend handles."""
    from matplotlib.lines import Line2D
    handles = []
    for x, y, label in points:
        ax.plot([x], [y], marker="*", ms=12, color="black", mec="white", mew=0.8, ls="", zorder=6)
        handles.append(Line2D([], [], marker="*", ms=10, color="black", ls="", label=label))
    return handles


def choose_axes(m, args):
    n = len(m.axes)
    if args.xaxis is not None:
        xk = m.find_axis(args.xaxis)
    else:
        pk = m.push_axis()
        xk = pk if pk is not None else n - 1
    if n == 1:
        if args.yaxis is not None:
            raise rp.InputError(m.path, "the map has one axis; --y does not apply")
        return xk, None
    if args.yaxis is not None:
        yk = m.find_axis(args.yaxis)
    else:
        ck = m.phi_c_axis()
        yk = ck if (ck is not None and ck != xk) else next(k for k in range(n) if k != xk)
    if yk == xk:
        raise rp.InputError(m.path, "--x and --y name the same axis (%s)" % m.axes[xk]["name"])
    return xk, yk


def slice_indices(m, args, drawn):
    """Index per axis: None for drawn axes, the nearest grid index for fixed ones."""
    fixed = {}
    for s in args.slice:
        if "=" not in s:
            raise rp.InputError(m.path, "--slice %r: expected AXIS=VALUE" % s)
        key, val = s.rsplit("=", 1)
        k = m.find_axis(key)
        if k in drawn:
            raise rp.InputError(m.path, "--slice %r: axis '%s' is drawn, not sliced" % (s, m.axes[k]["name"]))
        try:
            v = rp.finite_float(val)
        except argparse.ArgumentTypeError as e:
            raise rp.InputError(m.path, "--slice %r: %s" % (s, e))
        fixed[k] = int(np.argmin(np.abs(m.axes[k]["values"] - v)))
    idx = []
    for k in range(len(m.axes)):
        if k in drawn:
            idx.append(None)
        else:
            if k not in fixed:
                print("plot_heatmap: axis '%s' not drawn: fixed at its first value %g "
                      "(choose with --slice)" % (m.axes[k]["name"], m.axes[k]["values"][0]),
                      file=sys.stderr)
            idx.append(fixed.get(k, 0))
    return idx


def take_2d(arr, idx, xk, yk):
    """arr sliced at idx, as [y, x] (a single row when yk is None)."""
    sub = arr[tuple(slice(None) if i is None else i for i in idx)]
    if yk is None:
        return sub.reshape(1, -1)
    return sub if yk < xk else sub.T


def threshold_line(m, idx):
    """(outcomes along the push axis, phi_c used, phi_c index) at the phi_c grid value nearest
    phi_c_normal, other axes as sliced; None when the map has no push axis or a second drawn axis
    that is not phi_c (no single threshold then)."""
    pk, ck = m.push_axis(), m.phi_c_axis()
    if pk is None:
        return None
    sel = list(idx)
    sel[pk] = slice(None)
    phi_used, ci = None, None
    if ck is not None:
        normal = m.marker("phi_c_normal")
        ci = int(np.argmin(np.abs(m.axes[ck]["values"] - normal)))
        sel[ck] = ci
        phi_used = float(m.axes[ck]["values"][ci])
    for k in range(len(sel)):
        if sel[k] is None:
            if len(m.axes) == 1 or k == pk:
                sel[k] = slice(None)
            else:
                return None
    return m.result("outcome")[tuple(sel)], phi_used, ci


def unmodulated_threshold(m, idx):
    """(push magnitude, index along the push axis, phi_c used, phi_c index) or None.

    Along the push axis, the largest |force| still 'walking' at the phi_c grid value nearest
    phi_c_normal; other axes as sliced. None when the map has no push or no phi_c axis."""
    tl = threshold_line(m, idx)
    if tl is None:
        return None
    line, phi_used, ci = tl
    forces = np.abs(m.axes[m.push_axis()]["values"])
    walking = np.array([o == "walking" for o in line])
    if not walking.any():
        return (None, None, phi_used, ci)
    j = int(np.argmax(np.where(walking, forces, -np.inf)))
    return (float(forces[j]), j, phi_used, ci)


def threshold_bracket(m, idx, j):
    """(k, outcome) of the first grid value beyond index j of the push axis (away from zero
    force) with a verdict: the largest walking push j and k bracket the threshold. Undecided cells
    are passed over (they say neither walking nor falling); (None, None) when nothing beyond j has
    a verdict: walking up to the grid's edge, the threshold lies beyond the grid."""
    line = threshold_line(m, idx)[0]
    vals = m.axes[m.push_axis()]["values"]
    if vals[j] != 0:
        step = 1 if vals[j] > 0 else -1
    else:
        step = 1 if abs(vals[-1]) >= abs(vals[0]) else -1
    k = j + step
    while 0 <= k < len(vals) and line[k] in ("undecided", rp.NOT_IN_SHARD):
        k += step
    if not 0 <= k < len(vals):
        return None, None
    return k, str(line[k])


ONSET_REFS = {"left_bsp": "left BSP", "right_bsp": "right BSP", "any_bsp": "BSP"}


def push_settings(m):
    """One line per push of the sweep's base scenario with the settings no axis varies:
    'push 0: 0.1 s square, 0.25 s after left BSP 2' (empty for a map without its config)."""
    cfg = m.doc.get("config")
    base = cfg.get("base") if isinstance(cfg, dict) else None
    pushes = base.get("pushes") if isinstance(base, dict) else None
    if not isinstance(pushes, list):
        return []
    swept = {a["path"] for a in m.axes}
    lines = []
    for k, p in enumerate(pushes):
        if not isinstance(p, dict):
            continue
        pre = "pushes[%d]." % k
        parts = []
        if pre + "duration" not in swept and isinstance(p.get("duration"), (int, float)):
            parts.append("%s s" % fmt_num(p["duration"]) + (" half-sine" if p.get("shape") == "half_sine" else ""))
        on = p.get("onset") if isinstance(p.get("onset"), dict) else {}
        if any(a.startswith(pre + "onset.") for a in swept):
            parts.append("onset swept")
        elif on.get("after") == "time" and isinstance(on.get("time"), (int, float)):
            parts.append("at t = %s s" % fmt_num(on["time"]))
        elif on.get("after") in ONSET_REFS and isinstance(on.get("delay"), (int, float)):
            parts.append("%s s after %s %s" % (fmt_num(on["delay"]), ONSET_REFS[on["after"]], on.get("index", "?")))
        if pre + "force" not in swept and isinstance(p.get("force"), (int, float)):
            parts.insert(0, "%s N" % fmt_num(p["force"]))
        if parts:
            lines.append("push %d: %s" % (k, ", ".join(parts)))
    return lines


def overlay_critical(ax, m, paths, xk, yk):
    """Each curve over the map: legend handles; InputError naming the curve and the field when
    its axes are not the map's drawn ones."""
    drawn = {m.axes[k]["path"]: k for k in (xk, yk) if k is not None}
    handles = []
    for path in paths:
        curve = rp.CriticalCurve(path)
        cpath = curve.critical["path"]
        if cpath not in drawn:
            raise rp.InputError(path, "field 'critical_axis.path' is %r, not an axis the map draws (%s)"
                                % (cpath, ", ".join(drawn)))
        other = [k for k, a in enumerate(curve.axes) if a["path"] in drawn and a["path"] != cpath]
        if not other:
            raise rp.InputError(path, "field 'axes': none of %s is the map's other drawn axis (%s)"
                                % ([a["path"] for a in curve.axes], ", ".join(p for p in drawn if p != cpath)))
        handles += rp.draw_critical(ax, curve, other[0], critical_on_y=drawn[cpath] == yk)
    return handles


def shade_filled(ax, m, idx, xk, yk, xe, ye):
    """Adaptive maps: a white veil over the filled cells; the legend handle."""
    from matplotlib.patches import Patch
    if "simulated" not in m.doc["results"]:
        raise rp.InputError(m.path, "missing field 'results.simulated' (--simulated needs an adaptive map)")
    sim = m.doc["results"]["simulated"]
    if not isinstance(sim, list) or len(sim) != int(np.prod(m.shape)) or not all(isinstance(v, bool) for v in sim):
        raise rp.InputError(m.path, "field 'results.simulated' should be a list of %d true/false values"
                            % int(np.prod(m.shape)))
    filled = take_2d(~np.array(sim, bool).reshape(m.shape), idx, xk, yk)
    veil = np.ma.masked_where(~filled, np.ones(filled.shape))
    from matplotlib.colors import ListedColormap
    ax.pcolormesh(xe, ye, veil, cmap=ListedColormap(["white"]), alpha=0.55, shading="flat", antialiased=False,
                  linewidth=0, zorder=1.5)
    return Patch(facecolor="#dddddd", edgecolor="none",
                 label="lighter: filled from corners (%d);\nfull colour: simulated (%d)"
                       % (int(filled.sum()), int((~filled).sum())))


fmt_num = rp.fmt_number


def scatter_axes(m, args):
    """(x, y) axis indices of a list map: --x/--y, else the first two (y None for one axis)."""
    n = len(m.axes)
    xk = m.find_axis(args.xaxis) if args.xaxis is not None else 0
    if n == 1:
        if args.yaxis is not None:
            raise rp.InputError(m.path, "the map has one axis; --y does not apply")
        return xk, None
    yk = m.find_axis(args.yaxis) if args.yaxis is not None else next(k for k in range(n) if k != xk)
    if yk == xk:
        raise rp.InputError(m.path, "--x and --y name the same axis (%s)" % m.axes[xk]["name"])
    return xk, yk


def class_label(m, c, count):
    """'walking: 245 (61.3 %, 95 % CI 56.4-65.9 %)' from the map's basin_stability."""
    bs = m.doc.get("basin_stability")
    entry = bs.get(c) if isinstance(bs, dict) else None
    label = "%s: %d" % (rp.OUTCOME_LABELS.get(c, c), count)
    if isinstance(entry, dict) and isinstance(entry.get("ci95"), list) and len(entry["ci95"]) == 2:
        lo, hi = entry["ci95"]
        label += " (%.1f %%, 95 %% CI %.1f–%.1f %%)" % (100 * entry["fraction"], 100 * lo, 100 * hi)
    return label


def draw_scatter(m, args):
    """A list map: one dot per cell in its outcome's colour over two axes. (figure, where the
    points are: draw_map)"""
    if args.slice:
        raise rp.InputError(m.path, "--slice applies to grids; a sampled map's cells are drawn together")
    if args.overlay != "none":
        raise rp.InputError(m.path, "--overlay applies to grids; a sampled map has no cells to write in")
    xk, yk = scatter_axes(m, args)
    outcome = m.result("outcome")
    colors = rp.class_colors(m.classes, m.path)
    present = [c for c in m.classes if (outcome == c).any()]
    fig, ax = rp.subplots(args)
    x = m.cell_values[xk]
    y = m.cell_values[yk] if yk is not None else np.zeros(len(x))
    size = float(np.clip(3000.0 / max(len(x), 1), 4.0, 40.0))
    for i, c in enumerate(present):
        sel = outcome == c
        ax.scatter(x[sel], y[sel], s=size, c=colors[c], edgecolors="none", label=class_label(m, c, int(sel.sum())),
                   zorder=3).set_gid("outcome-points-%d" % i)
    if (outcome == rp.NOT_IN_SHARD).any():  # a shard's map: the other shards' cells are not drawn
        ax.scatter([], [], s=size, facecolors="none", edgecolors=rp.GREY,
                   label=not_in_shard_label(int((outcome == rp.NOT_IN_SHARD).sum())))
    draw_marks(ax, marked_points(m, args, xk, yk))
    step = rp.step_period_range(m.doc)
    ax.set_xlabel(rp.axis_label(m.axes[xk], step))
    if yk is not None:
        ax.set_ylabel(rp.axis_label(m.axes[yk], step))
    else:
        ax.set_yticks([])
    sample = m.doc.get("sample") if isinstance(m.doc.get("sample"), dict) else None
    n = int((outcome != rp.NOT_IN_SHARD).sum())  # a shard's map: its own cells
    what = ("%d sampled cells (%s, seed %s)" % (n, sample.get("method", "?"), sample.get("seed", "?"))
            if sample else "%d cells" % n)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0, frameon=False, alignment="left",
              title="outcome: cells" + (" (basin stability)" if sample else ""), markerscale=max(1.0, 6.0 / np.sqrt(size)))
    settings = push_settings(m)
    ax.set_title((args.title or "Survival map: " + what) + "".join("\n" + line for line in settings), loc="left")
    rp.provenance_footer(fig, m.doc)
    return fig, {"kind": "scatter", "ax": ax, "xk": xk, "yk": yk, "x": x, "y": y, "size": size}


def draw_phi_c_normal(ax, m, xk, yk, xe, ye, normal):
    """phi_c_normal as a dashed line across the phi_c axis when it is drawn, with arrowheads
    outside both ends; the legend handles."""
    from matplotlib.lines import Line2D
    handles = []
    ck = m.phi_c_axis()
    for k, draw in ((xk, ax.axvline), (yk, ax.axhline)):
        if k is None or k != ck:
            continue
        lo, hi = sorted((min(xe), max(xe)) if k == xk else (min(ye), max(ye)))
        inside = lo <= normal <= hi
        if inside:
            draw(normal, color="black", lw=1.2, ls="--", zorder=2)
            # arrowheads outside both ends, so the mark reads even under the numbers
            for end in (0.0, 1.0):
                if k == yk:
                    ax.plot([end], [normal], transform=ax.get_yaxis_transform(), clip_on=False,
                            marker=">" if end == 0.0 else "<", color="black", ms=6, zorder=5)
                else:
                    ax.plot([normal], [end], transform=ax.get_xaxis_transform(), clip_on=False,
                            marker="^" if end == 0.0 else "v", color="black", ms=6, zorder=5)
        handles.append(Line2D([], [], color="black", lw=1.3, ls="--",
                              label="%s = %s %s%s" % (rp.PHI_C_NORMAL, fmt_num(normal), m.axes[k]["unit"],
                                                      "" if inside else " (outside the map)")))
    return handles


def draw_threshold(ax, m, idx, xk, yk):
    """The unmodulated survival threshold: a star midway between the largest walking push and the
    next grid value beyond it with a verdict (the threshold lies between the two: on the edge
    between their cells when they are neighbours), or at the largest walking push when walking
    goes on to the grid's edge (the threshold is beyond it then: "≥"); a dotted line across at the
    star. The legend handles."""
    from matplotlib.lines import Line2D
    th = unmodulated_threshold(m, idx)
    if th is None:
        return []
    force, j, phi_used, ci = th
    pk, ck = m.push_axis(), m.phi_c_axis()
    unit = m.axes[pk]["unit"]
    at = "" if phi_used is None else "at %s = %s %s (grid value nearest %s)" % (
        rp.PHI_C, fmt_num(phi_used), m.axes[ck]["unit"], rp.PHI_C_NORMAL)
    if force is None:
        return [Line2D([], [], color="none", label="unmodulated threshold: no push survived" + (" " + at if at else ""))]
    vals = m.axes[pk]["values"]
    k, verdict = threshold_bracket(m, idx, j)
    lo = float(vals[j])
    if k is None:
        star_p = lo
        label = ("unmodulated survival threshold \u2265 %s %s:\n%s %s walks, the grid's largest |%s|"
                 % (fmt_num(force), unit, fmt_num(force), unit, m.axes[pk]["name"]))
    else:
        hi = float(vals[k])
        star_p = 0.5 * (lo + hi)
        label = ("unmodulated survival threshold \u2248 %s %s:\nmidway between the last walking grid value "
                 "(%s %s)\nand the next one (%s %s: %s)"
                 % (fmt_num(abs(star_p)), unit, fmt_num(abs(lo)), unit, fmt_num(abs(hi)), unit,
                    rp.OUTCOME_LABELS.get(verdict, verdict)))
    if at:
        label += "\n" + at
    other = None  # the star's place across the push axis
    if yk is None:
        other = 0.5
    elif (pk == xk and yk == ck) or (pk == yk and xk == ck):
        other = phi_used
    line = ax.axvline if pk == xk else ax.axhline if pk == yk else None
    if line is not None:
        line(star_p, color="black", lw=1.0, ls=":")
        if other is not None:
            star = (star_p, other) if pk == xk else (other, star_p)
            ax.plot(*star, marker="*", ms=13, mfc="white", mec="black", mew=1.0, ls="none", zorder=6)
    return [Line2D([], [], color="black", lw=1.0, ls=":", marker="*", ms=10, mfc="white", mec="black",
                   label=rp.notation(label))]


def clipped_edges(m, outcome, xk, yk):
    """[(axis index, 'low'/'high', edge value, [(first, last) cell index along the edge])]: the
    edges of the drawn grid across the push-force or the phi_c axis with walking cells on them,
    where the walking band goes on past the grid. An edge at zero force is not one (a push cannot
    be smaller; the other sign is a push the other way), nor an axis of one value."""
    walk = outcome == "walking"  # [y, x]
    out = []
    for k, along in ((xk, 1), (yk, 0)):
        if k is None or k not in (m.push_axis(), m.phi_c_axis()):
            continue
        vals = m.axes[k]["values"]
        if len(vals) < 2:
            continue
        for side, i in (("low", 0), ("high", len(vals) - 1)):
            if k == m.push_axis() and vals[i] == 0:
                continue
            cells = walk[:, i] if along == 1 else walk[i, :]
            if cells.any():
                out.append((k, side, float(vals[i]), rp.runs(cells)))
    return out


CLIP_STYLE = dict(color="black", lw=3.5, ls=(0, (1.5, 1.0)), solid_capstyle="butt", dash_capstyle="butt")


def flag_clipped(ax, m, outcome, xk, yk, xe, ye):
    """Mark where walking touches the grid's edge across the force or phi_c axis (a dotted bar
    along the edge over those cells) and say so in the legend: the handles."""
    from matplotlib.lines import Line2D
    edges = clipped_edges(m, outcome, xk, yk)
    if not edges:
        return []
    where = {}  # axis -> the edge values, low first
    for k, side, value, spans in edges:
        on_x = k == xk
        edge = (xe if on_x else ye)[0 if side == "low" else -1]
        cross = ye if on_x else xe
        for a, b in spans:
            seg = [cross[a], cross[b + 1]]
            ax.plot(*(([edge, edge], seg) if on_x else (seg, [edge, edge])), clip_on=False, zorder=7, **CLIP_STYLE)
        where.setdefault(k, []).append(fmt_num(value))
    at = ["%s = %s %s" % (rp.PHI_C if k == m.phi_c_axis() else m.axes[k]["name"], " and ".join(v), m.axes[k]["unit"])
          for k, v in where.items()]
    label = "walking band clipped by the grid edge\nat %s:\nit may extend further" % "\nand at ".join(at)
    return [Line2D([], [], label=rp.notation(label), **CLIP_STYLE)]


def write_numbers(fig, ax, m, idx, xk, yk, xe, ye, outcome, colors, overlay):
    """The overlay's number in each cell large enough for it once the figure is laid out (the
    legend and the title take their room first): (cells written, cells with a value)."""
    from matplotlib import patheffects
    vals = take_2d(m.result(overlay[0]), idx, xk, yk)
    fig.draw_without_rendering()
    to_pt = 72.0 / fig.dpi
    px = ax.transData.transform(np.column_stack([xe, np.full(len(xe), ye[0])]))[:, 0]
    py = ax.transData.transform(np.column_stack([np.full(len(ye), xe[0]), ye]))[:, 1]
    w, h = np.abs(np.diff(px)) * to_pt, np.abs(np.diff(py)) * to_pt
    xc = np.asarray(m.axes[xk]["values"], float)
    yc = np.asarray(m.axes[yk]["values"], float) if yk is not None else np.array([0.5])
    written = 0
    have = np.isfinite(vals)
    for iy, ix in zip(*np.nonzero(have)):
        size = min(9.0, 0.42 * min(w[ix], h[iy]))
        if size < 3.5:
            continue
        cell = colors[outcome[iy, ix]]
        # a halo in the cell's colour keeps the number legible over marker lines
        t = ax.text(xc[ix], yc[iy], "%d" % round(vals[iy, ix]), ha="center", va="center", fontsize=size, zorder=4,
                    color=rp.text_color_on(cell), path_effects=[patheffects.withStroke(linewidth=2.5, foreground=cell)])
        t.set_in_layout(False)
        written += 1
    return written, int(have.sum())


def overlay_handle(overlay, written, cells):
    """The legend's line for the numbers: as they are drawn, or None when none is."""
    from matplotlib.lines import Line2D
    if written == 0:
        if cells:
            print("plot_heatmap: cells too small to write numbers in; --overlay skipped", file=sys.stderr)
        return None
    label = overlay[1]
    if written < cells:
        print("plot_heatmap: numbers in %d of %d cells, the others too small" % (written, cells), file=sys.stderr)
        label += "\n(only in the %d of %d cells large enough)" % (written, cells)
    return Line2D([], [], color="none", label=label)


def draw_grid(ax, m, outcome, present, colors, xk, yk, xe, ye):
    """The cells in their outcome's colour and the axes' labels and ticks."""
    from matplotlib.colors import BoundaryNorm, ListedColormap
    code = {c: i for i, c in enumerate(present)}
    # a shard's map holds only its own cells: the others (rp.NOT_IN_SHARD) are left blank
    codes = np.ma.masked_invalid(np.vectorize(lambda o: code.get(o, np.nan), otypes=[float])(outcome))
    cmap = ListedColormap([colors[c] for c in present])
    norm = BoundaryNorm(np.arange(len(present) + 1) - 0.5, len(present))
    ny, nx = codes.shape
    ax.grid(False)
    small = nx <= 40 and ny <= 40
    ax.pcolormesh(xe, ye, codes, cmap=cmap, norm=norm, shading="flat", antialiased=False,
                  edgecolors="white" if small else "none", linewidth=0.4 if small else 0).set_gid("outcome-cells")
    ax.set_xlim(min(xe), max(xe))
    ax.set_ylim(min(ye), max(ye))
    step = rp.step_period_range(m.doc)
    xa = m.axes[xk]
    ax.set_xlabel(rp.axis_label(xa, step))
    if nx <= 14:
        ax.set_xticks(xa["values"])
        ax.set_xticklabels([fmt_num(v) for v in xa["values"]])
    if yk is not None:
        ya = m.axes[yk]
        ax.set_ylabel(rp.axis_label(ya, step))
        if ny <= 14:
            ax.set_yticks(ya["values"])
            ax.set_yticklabels([fmt_num(v) for v in ya["values"]])
    else:
        ax.set_yticks([])


def set_title(ax, m, idx, args):
    fixed = [("%s = %s %s" % (m.axes[k]["name"], fmt_num(m.axes[k]["values"][i]),
                              m.axes[k]["unit"] if m.axes[k]["unit"] != "1" else "")).rstrip()
             for k, i in enumerate(idx) if i is not None]
    horizon = m.markers.get("horizon")
    cfg = m.doc.get("config") if isinstance(m.doc.get("config"), dict) else {}
    early = cfg.get("early_exit") is True  # walking cells may also stop once back at the gait
    if horizon is None:
        what = ""
    elif early:
        what = "\nwalking = %s BSPs survived after the last push, or back at the steady gait before" % horizon
    else:
        what = " (walking = %s BSPs survived after the last push)" % horizon
    title = args.title or ("Survival map" + what)
    settings = push_settings(m)
    ax.set_title(title + rp.notation("".join("\n" + line for line in ([", ".join(fixed)] if fixed else []) + settings)),
                 loc="left")


def not_in_shard_label(n):
    """The legend's entry for the cells a shard's map does not hold."""
    return "not in this shard (%d cells: run by the other shards)" % n


def draw_map(args, m=None):
    """The figure of a map (m, or the map at args.map) and where its cells are drawn: (figure,
    {"kind": "grid", "ax", "xk", "yk", "idx", "xe", "ye"}) for a grid, whose drawn cell [iy, ix]
    spans xe[ix]..xe[ix + 1] x ye[iy]..ye[iy + 1] in data coordinates of ax at the slice idx;
    (figure, {"kind": "scatter", "ax", "xk", "yk", "x", "y", "size"}) for a list map."""
    m = m or rp.SurvivalMap(args.map)
    if m.is_list:
        return draw_scatter(m, args)
    xk, yk = choose_axes(m, args)
    drawn = [k for k in (xk, yk) if k is not None]
    idx = slice_indices(m, args, drawn)
    overlay = OVERLAYS[args.overlay]
    if overlay:
        m.result(overlay[0])  # a map without the overlay's field fails before the work
    need_normal = m.phi_c_axis() is not None and (m.phi_c_axis() in drawn or not args.no_threshold)
    normal = m.marker("phi_c_normal") if need_normal else None

    from matplotlib.patches import Patch

    outcome = take_2d(m.result("outcome"), idx, xk, yk)
    present = [c for c in m.classes if (outcome == c).any()]
    colors = rp.class_colors(m.classes, m.path)
    xe = rp.cell_edges(m.axes[xk]["values"])
    ye = rp.cell_edges(m.axes[yk]["values"]) if yk is not None else np.array([0.0, 1.0])

    fig, ax = rp.subplots(args)
    draw_grid(ax, m, outcome, present, colors, xk, yk, xe, ye)
    handles = [Patch(facecolor=colors[c], edgecolor="none",
                     label="%s (%d)" % (rp.OUTCOME_LABELS.get(c, c), int((outcome == c).sum())))
               for c in present]
    if (outcome == rp.NOT_IN_SHARD).any():
        handles.append(Patch(facecolor="white", edgecolor=rp.GREY,
                             label=not_in_shard_label(int((outcome == rp.NOT_IN_SHARD).sum()))))
    handles += draw_phi_c_normal(ax, m, xk, yk, xe, ye, normal)
    if not args.no_threshold:
        handles += draw_threshold(ax, m, idx, xk, yk)
    handles += flag_clipped(ax, m, outcome, xk, yk, xe, ye)
    if args.simulated:
        handles.append(shade_filled(ax, m, idx, xk, yk, xe, ye))
    handles += overlay_critical(ax, m, args.critical, xk, yk)
    handles += draw_marks(ax, marked_points(m, args, xk, yk))

    def legend(extra):
        ax.legend(handles=handles + extra, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0,
                  frameon=False, title="outcome (cells)", alignment="left")

    set_title(ax, m, idx, args)
    rp.provenance_footer(fig, [m.doc] + [rp.load_json(c) for c in args.critical],
                         ["map"] + [os.path.basename(c) for c in args.critical])
    if overlay:
        # laid out with the numbers' line in the legend, then the legend says what was drawn
        legend([overlay_handle(overlay, 1, 1)])
        h = overlay_handle(overlay, *write_numbers(fig, ax, m, idx, xk, yk, xe, ye, outcome, colors, overlay))
        legend([h] if h is not None else [])
    else:
        legend([])
    return fig, {"kind": "grid", "ax": ax, "xk": xk, "yk": yk, "idx": idx, "xe": xe, "ye": ye}


def main(argv=None):
    args = parse_args(argv)
    m = rp.SurvivalMap(args.map)
    if args.list:
        for k, a in enumerate(m.axes):
            v = m.cell_values[k] if m.is_list else a["values"]
            print("%d: %s  path=%s  unit=%s  %d values %g..%g" % (
                k, a["name"], a["path"], a["unit"] or "-", len(a["values"]), np.min(v), np.max(v)))
        return 0
    rp.output_paths(args)  # fail on a bad extension before the work
    fig, _ = draw_map(args, m)
    rp.save_figure(fig, args)
    return 0


if __name__ == "__main__":
    sys.exit(rp.main_guard(main))
