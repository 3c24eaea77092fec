#!/usr/bin/python3
"""Critical curve of `reinit critical`: the boundary along the critical axis (e.g. the largest
push force that walks) against another axis (e.g. the push's onset phase), each point's
bracket survived..fell as a bar, points without a boundary in the interval as triangles at its
end, walking values above the boundary (islands) as crosses. A curve of "bands": true draws
every walking band per point instead (e.g. the phi_c that rescue each push force).

  reinit critical configs/critical_phase.json -o curve.json
  scripts/plot_critical.py curve.json -o critical.png

To draw a curve over a survival map with matching axes: scripts/plot_heatmap.py MAP --critical
curve.json. A curve with more than one other axis is drawn as one series per value of the axes
not drawn (--x picks the drawn one). An onset-phase axis is labelled in step periods, with the
step period in seconds (half the stride period of the curve's snapshots). A curve of
`reinit critical --dt-check` also shows each boundary found again at dt/2, as a grey cross
joined to the dt one: the curve's numerical error bar.
"""

import sys

import reinit_plotlib as rp


def parse_args(argv=None):
    p = rp.doc_parser(__doc__)
    p.add_argument("curve", help="curve JSON written by 'reinit critical CONFIG -o curve.json'")
    rp.add_output_args(p, "critical.png")
    rp.add_axis_arg(p, "--x", "xaxis",
                    "the axis drawn across: index, path or name (default: the first with more than one value)")
    p.add_argument("--across", action="store_true",
                   help="draw the critical axis across and the other axis up (as a heatmap with force across)")
    rp.add_size_args(p, 6.5, 4.0)
    return p.parse_args(argv)


def summary(curve):
    """'20 points: 18 boundary, 2 all walk; 3 islands; runs 11-17 per point'"""
    counts = {}
    for p in curve.points:
        counts[p["status"]] = counts.get(p["status"], 0) + 1
    runs = [r["runs"] for r in curve.doc["results"] if isinstance(r, dict) and isinstance(r.get("runs"), int)]
    islands = sum(len(p.get("islands", [])) for p in curve.points)
    text = "%d points: %s" % (len(curve.points), ", ".join("%d %s" % (n, s.replace("_", " ")) for s, n in counts.items()))
    if not curve.bands:
        text += "; %d island value%s" % (islands, "" if islands == 1 else "s")
    if runs:
        text += "; %d-%d runs per point" % (min(runs), max(runs))
    return text


def draw_dt_check(ax, curve, xk, critical_on_y=True):
    """A curve of `reinit critical --dt-check`: each point's boundary found again at dt/2 (the
    midpoint of its bracket) as a grey cross, joined to the dt midpoint by a thin line: the
    curve's error bar. Returns the legend handle ([] without a check)."""
    num = curve.doc.get("numerical")
    if curve.bands or not isinstance(num, dict) or not isinstance(num.get("points"), list):
        return []
    from matplotlib.lines import Line2D
    xpath = curve.axes[xk]["path"]
    xy = (lambda u, v: (u, v)) if critical_on_y else (lambda u, v: (v, u))
    drawn = 0
    for p, q in zip(curve.doc["results"], num["points"]):
        if not isinstance(p, dict) or not isinstance(q, dict) or p.get("status") != "boundary":
            continue
        lo, hi = q.get("survived_dt2"), q.get("fell_dt2")
        if not isinstance(lo, (int, float)) or not isinstance(hi, (int, float)):
            continue
        u, mid, mid2 = p[xpath], 0.5 * (p["survived"] + p["fell"]), 0.5 * (lo + hi)
        ax.plot(*xy([u, u], [mid, mid2]), color="#777777", lw=0.8, zorder=5)
        ax.plot(*xy([u], [mid2]), marker="x", color="#555555", ms=5, ls="", zorder=7)
        drawn += 1
    if not drawn:
        return []
    return [Line2D([], [], marker="x", color="#555555", ls="-", lw=0.8,
                   label="at dt/2: %s" % num.get("verdict", "").split(" (")[0])]


def make_figure(args, curve=None):
    """The figure of the curve (curve, or the one at args.curve)."""
    curve = curve or rp.CriticalCurve(args.curve)
    xk = curve.find_axis(args.xaxis)
    fig, ax = rp.subplots(args)
    handles = rp.draw_critical(ax, curve, xk, critical_on_y=not args.across)
    handles += draw_dt_check(ax, curve, xk, critical_on_y=not args.across)
    ca, xa = curve.critical, curve.axes[xk]
    step = rp.step_period_range(curve.doc)
    crit_label = rp.axis_label(ca, step) + " (tolerance %s)" % rp.fmt_number(ca["tolerance"])
    ax.set_xlabel(crit_label if args.across else rp.axis_label(xa, step))
    ax.set_ylabel(rp.axis_label(xa, step) if args.across else crit_label)
    (ax.set_xlim if args.across else ax.set_ylim)(ca["start"], ca["stop"])
    what = "walking bands of %s" % ca["name"] if curve.bands else "critical %s" % ca["name"]
    ax.set_title(args.title or rp.notation("%s against %s\n%s" % (what[0].upper() + what[1:], xa["name"], summary(curve))),
                 loc="left")
    if handles:
        ax.legend(handles=handles, loc="best", frameon=True, framealpha=0.85)
    rp.provenance_footer(fig, curve.doc)
    return fig


def main(argv=None):
    args = parse_args(argv)
    curve = rp.CriticalCurve(args.curve)
    rp.output_paths(args)  # fail on a bad extension before the work
    rp.save_figure(make_figure(args, curve), args)
    return 0


if __name__ == "__main__":
    sys.exit(rp.main_guard(main))
