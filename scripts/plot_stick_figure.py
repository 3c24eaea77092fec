#!/usr/bin/python3
"""The paper's Fig. 4: stick figures of the walking motion through successive pushes, drawn
at their true positions every --interval seconds (legs, hip), with each push marked by an arrow
at the hip and its time, from a `reinit simulate` trajectory.

  reinit simulate configs/three_pushes.json -o summary.json -t traj.csv
  scripts/plot_stick_figure.py summary.json traj.csv -o fig4.png

Segment lengths come from the summary's config.model.body (l1..l4). The default time window
runs from 1 s before the first push to 3 s after the last (or to the fall); long windows are
split into rows of at most --row-length metres.
"""

import math
import sys

import numpy as np

import reinit_plotlib as rp

COLUMNS = ("t", "x1", "x2", "x3", "x4", "x5", "x6", "push")


def parse_args(argv=None):
    p = rp.trajectory_parser(__doc__, "stick_figure.png")
    p.add_argument("--interval", type=rp.positive_float, default=0.1,
                   help="time between drawn figures [s] (default: %(default)s)")
    p.add_argument("--row-length", type=rp.positive_float, default=4.0,
                   help="longest stretch of ground per row [m] (default: %(default)s)")
    rp.add_size_args(p, 10.0)
    return p.parse_args(argv)


def sample_rows(t, interval):
    """Indices of the samples nearest t[0], t[0] + interval, ..."""
    times = np.arange(t[0], t[-1] + 1e-9, interval)
    idx = np.unique(np.clip(np.searchsorted(t, times), 0, len(t) - 1))
    return idx


def main(argv=None):
    args = parse_args(argv)
    rp.output_paths(args)
    summary, full, pushes, traj = rp.trajectory_window(args, COLUMNS)
    body = summary.body()
    t = traj["t"]
    outcome = summary.outcome()
    fell = outcome.startswith("fell")
    t_end = float(full["t"][-1])

    idx = sample_rows(t, args.interval)
    pts = rp.leg_points(traj, body)
    hx = pts["hip"][0]
    allx = np.vstack([pts[k][0] for k in pts])  # [point, sample]
    # rows are successive stretches of time, each at most --row-length of ground wide
    nrows = 1
    while True:
        bounds = np.linspace(t[0], t[-1], nrows + 1)
        row_of_sample = np.clip(np.searchsorted(bounds, t, side="right") - 1, 0, nrows - 1)
        spans = []
        for r in range(nrows):
            xs = allx[:, row_of_sample == r]
            spans.append((float(xs.min()) - 0.12, float(xs.max()) + 0.12) if xs.size else (0.0, 0.0))
        row_w = max(b - a for a, b in spans)
        if row_w <= args.row_length or nrows >= 12:
            break
        nrows += 1
    leg_len = max(body["l1"] + body["l2"], body["l3"] + body["l4"])
    ytop = float(np.nanmax(traj["x2"])) + 0.3  # room for the push arrows and labels
    ybot = -0.14 * leg_len

    plt = rp.use_headless_backend()
    from matplotlib.lines import Line2D
    panel_h = args.width * (ytop - ybot) / row_w
    fig, axes = plt.subplots(nrows, 1, figsize=(args.width, nrows * panel_h + 0.9), squeeze=False)
    axes = axes[:, 0]

    in_push = np.zeros(len(t), bool)
    for a, b, _ in pushes:
        in_push |= (t >= a) & (t <= b)

    for r, ax in enumerate(axes):
        lo = spans[r][0]
        ax.set_xlim(lo, lo + row_w)
        ax.set_ylim(ybot, ytop)
        ax.set_aspect("equal")
        ax.grid(False)
        ax.axhline(0.0, color="#555555", lw=1.0, zorder=0)
        ax.set_ylabel("height [m]")
        ax.spines["left"].set_bounds(0, ytop)
    axes[-1].set_xlabel("x [m] (hip x1, ankles from x3..x6 with l1..l4 of config.model.body)")

    def row_of_index(i):
        return int(row_of_sample[i])

    for i in idx:
        ax = axes[row_of_index(i)]
        p = in_push[i]
        lw = 1.6 if p else 0.9
        alpha = 1.0 if p else 0.75
        for leg in ("right", "left"):  # left in front
            kx, ky = pts["knee_" + leg]
            ax_, ay = pts["ankle_" + leg]
            ax.plot([hx[i], kx[i], ax_[i]], [pts["hip"][1][i], ky[i], ay[i]], color=rp.LEG_COLORS[leg],
                    lw=lw, alpha=alpha, solid_capstyle="round", ls="-")
        ax.plot(hx[i], pts["hip"][1][i], "o", ms=3.2 if p else 2.4,
                color=rp.PUSH_COLOR if p else "black", zorder=3)

    # time labels under the ground every whole second
    for s in np.arange(math.ceil(t[0]), math.floor(t[-1]) + 1):
        i = int(np.argmin(np.abs(t - s)))
        ax = axes[row_of_index(i)]
        ax.plot([hx[i]], [0.0], marker="|", color="#555555", ms=6)
        ax.text(hx[i], ybot * 0.55, "%g s" % s, ha="center", va="center", fontsize=7, color="#555555")

    # the pushes: an arrow at the hip at onset, pointing where the force acts
    for k, (a, b, f) in enumerate(pushes):
        if b < t[0] or a > t[-1]:
            continue
        i = int(np.argmin(np.abs(t - max(a, t[0]))))
        ax = axes[row_of_index(i)]
        y = pts["hip"][1][i] + 0.05
        d = -0.22 if f > 0 else 0.22  # positive push acts backward (-x)
        ax.annotate("", xy=(hx[i] + d, y), xytext=(hx[i], y),
                    arrowprops=dict(arrowstyle="-|>", color=rp.PUSH_COLOR, lw=1.6))
        ax.text(hx[i] + d / 2, y + 0.035, "push %d: %g N\nt = %.2f s" % (k + 1, abs(f), a),
                ha="center", va="bottom", fontsize=7, color=rp.PUSH_COLOR)

    if fell and t[-1] >= t_end - 1e-9:
        i = len(t) - 1
        ax = axes[row_of_index(i)]
        for leg in ("right", "left"):
            ax.plot([hx[i], pts["knee_" + leg][0][i], pts["ankle_" + leg][0][i]],
                    [pts["hip"][1][i], pts["knee_" + leg][1][i], pts["ankle_" + leg][1][i]],
                    color="black", lw=2.2, zorder=4, solid_capstyle="round")
            ax.plot([hx[i], pts["knee_" + leg][0][i], pts["ankle_" + leg][0][i]],
                    [pts["hip"][1][i], pts["knee_" + leg][1][i], pts["ankle_" + leg][1][i]],
                    color=rp.LEG_COLORS[leg], lw=1.2, zorder=5, solid_capstyle="round")
        ax.plot(hx[i], pts["hip"][1][i], "X", color="black", ms=6, zorder=6)
        ax.text(hx[i], ytop - 0.02, "%s\nt = %.2f s" % (outcome.replace("_", " "), t[-1]),
                ha="center", va="top", fontsize=7)

    handles = [Line2D([], [], color=rp.LEG_COLORS["left"], lw=1.2, label="left leg"),
               Line2D([], [], color=rp.LEG_COLORS["right"], lw=1.2, label="right leg"),
               Line2D([], [], color="black", marker="o", ls="none", ms=3, label="hip"),
               Line2D([], [], color=rp.PUSH_COLOR, marker="o", ls="none", ms=3, label="hip during a push"),
               Line2D([], [], color=rp.PUSH_COLOR, marker=r"$\leftarrow$", ls="none", ms=9,
                      label="push (arrow: direction of the force)")]
    if fell and t[-1] >= t_end - 1e-9:
        handles.insert(4, Line2D([], [], color="black", marker="X", ls="none", ms=5,
                                 label="last posture (%s)" % outcome.replace("_", " ")))
    axes[0].legend(handles=handles, loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=6,
                   frameon=False, borderaxespad=0.2)
    title = args.title or ("Walking through %d push%s: a figure every %g s, %.2f-%.2f s (%s)"
                           % (len(pushes), "" if len(pushes) == 1 else "es", args.interval, t[0], t[-1],
                              outcome.replace("_", " ")))
    fig.suptitle(title, x=0.01, ha="left", fontsize=10)
    rp.save_figure(fig, args)
    return 0


if __name__ == "__main__":
    sys.exit(rp.main_guard(main))
