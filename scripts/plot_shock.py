#!/usr/bin/python3
"""Basin radius of `reinit shock`: the radius of the smallest fatal jump along every surveyed
direction, each in its outcome's colour (the heatmap's table), the minimal fatal shock marked,
the refined minimum (when the report has one) as a star. Two coordinates: a polar plot (the
angle of the direction in the plane of the two, the radius outward), so the curve is the edge of
the basin's slice through the steady gait's state at the onset (the origin). More: the radii
against the direction's index, sorted.

  reinit shock configs/shock_hip_velocity.json -o shock.json
  scripts/plot_shock.py shock.json -o shock.png
"""

import math
import sys

import reinit_plotlib as rp


def parse_args(argv=None):
    p = rp.doc_parser(__doc__)
    p.add_argument("report", help="report JSON written by 'reinit shock CONFIG -o shock.json'")
    rp.add_output_args(p, "shock.png")
    rp.add_size_args(p, 7.0, 5.0)
    return p.parse_args(argv)


def load_report(path):
    doc = rp.load_json(path)
    if not isinstance(doc, dict) or doc.get("format") != "reinit-shock":
        raise rp.InputError(path, "format: not a reinit shock report (reinit shock -o)")
    for field in ("coordinates", "directions", "minimal", "scale"):
        rp.need(doc, field, path)
    for k, d in enumerate(doc["directions"]):
        if not isinstance(d, dict) or not isinstance(d.get("radius"), (int, float)) or \
                not isinstance(d.get("direction"), list) or len(d["direction"]) != len(doc["coordinates"]):
            raise rp.InputError(path, "directions[%d]: expected a direction of %d numbers and a radius" %
                                (k, len(doc["coordinates"])))
    return doc


def make_figure(args, doc):
    coords = doc["coordinates"]
    dirs = doc["directions"]
    polar = len(coords) == 2
    plt = rp.use_headless_backend()
    fig = plt.figure(figsize=(args.width, args.height))
    ax = fig.add_subplot(111, projection="polar" if polar else None)
    colors = [rp.OUTCOME_COLORS.get(d["outcome"], "#777777") for d in dirs]
    if polar:
        ang = [math.atan2(d["direction"][1], d["direction"][0]) for d in dirs]
        order = sorted(range(len(dirs)), key=lambda k: ang[k])
        closed = order + order[:1]
        ax.plot([ang[k] for k in closed], [dirs[k]["radius"] for k in closed], color="#444444", lw=1)
        ax.scatter(ang, [d["radius"] for d in dirs], c=colors, s=22, zorder=3)
        m = doc["minimal"]
        mk = m["index"]
        ax.scatter([ang[mk]], [dirs[mk]["radius"]], s=120, facecolors="none", edgecolors="black", zorder=4,
                   label="minimal fatal shock %s" % rp.fmt_number(m["radius"]))
        ref = doc.get("refined")
        if isinstance(ref, dict) and isinstance(ref.get("best"), dict):
            b = ref["best"]
            ax.scatter([math.atan2(b["direction"][1], b["direction"][0])], [b["radius"]], marker="*", s=120,
                       color="black", zorder=5, label="refined %s" % rp.fmt_number(b["radius"]))
        plane = "\nangle in the (%s, %s) plane, radius in the scale's norm" % tuple(coords)
    else:
        plane = ""
        order = sorted(range(len(dirs)), key=lambda k: dirs[k]["radius"])
        ax.scatter(range(len(order)), [dirs[k]["radius"] for k in order], c=[colors[k] for k in order], s=18)
        ax.set_xlabel("direction, sorted by radius (%d in %s)" % (len(dirs), ", ".join(coords)))
        ax.set_ylabel("radius of the smallest fatal jump (scale's norm)")
    seen = []
    for d in dirs:
        if d["outcome"] not in seen:
            seen.append(d["outcome"])
    from matplotlib.lines import Line2D
    handles = [Line2D([], [], ls="", marker="o", color=rp.OUTCOME_COLORS.get(o, "#777777"),
                      label=rp.OUTCOME_LABELS.get(o, o)) for o in seen]
    extra, _ = ax.get_legend_handles_labels()
    ax.legend(handles=handles + extra, loc="upper left", bbox_to_anchor=(1.0, 1.0) if polar else (0, 1), fontsize=7)
    ax.set_title(args.title or "Basin radius: the smallest fatal jump per direction" + plane, loc="left")
    rp.provenance_footer(fig, doc)
    return fig


def main(argv=None):
    args = parse_args(argv)
    doc = load_report(args.report)
    rp.output_paths(args)
    rp.save_figure(make_figure(args, doc), args)
    return 0


if __name__ == "__main__":
    sys.exit(rp.main_guard(main))
