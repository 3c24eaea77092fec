#!/usr/bin/python3
"""The paper's Fig. 6: the left knee's active torque per body weight against time, with the
push times, from a `reinit simulate` trajectory.

  reinit simulate configs/three_pushes.json -o summary.json -t traj.csv
  scripts/plot_knee_torque.py summary.json traj.csv -o fig6.png

Torque T_r2 [N m] of the trajectory divided by the body weight (m1 + ... + m5) g [N] of the
summary's config.model.body. Pushes are shaded, the left leg's stance (contact_l) is marked
along the bottom, and the summary's peak knee torque in stance is drawn for reference.
Default window: 1 s before the first push to 3 s after the last; --t0/--t1 override.
"""

import sys

import numpy as np

import reinit_plotlib as rp

COLUMNS = ("t", "T_r2", "push")


def parse_args(argv=None):
    p = rp.trajectory_parser(__doc__, "knee_torque.png")
    p.add_argument("--column", default="T_r2",
                   help="torque column to plot (default: %(default)s, the left knee; T_r5 is the right)")

    rp.add_size_args(p, 7.5, 3.2)
    return p.parse_args(argv)


def main(argv=None):
    args = parse_args(argv)
    rp.output_paths(args)
    summary, full, pushes, traj = rp.trajectory_window(args, COLUMNS + (args.column,))
    weight = summary.body_weight()
    t = traj["t"]
    tau = traj[args.column] / weight
    leg = {"T_r1": "left hip", "T_r2": "left knee", "T_r3": "left ankle",
           "T_r4": "right hip", "T_r5": "right knee", "T_r6": "right ankle"}.get(args.column, args.column)

    fig, ax = rp.subplots(args)
    from matplotlib.patches import Patch
    rp.shade_pushes(ax, pushes)
    ax.axhline(0.0, color="#555555", lw=0.6)
    ax.plot(t, tau, color=rp.LEG_COLORS["right" if "right" in leg else "left"], lw=1.2,
            label="%s / body weight (%s)" % (args.column, leg))

    contact = "contact_l" if "left" in leg else ("contact_r" if "right" in leg else None)
    handles_extra = []
    if contact and contact in traj:
        lo = np.nanmin(tau)
        hi = np.nanmax(tau)
        y = lo - 0.08 * (hi - lo if hi > lo else 1.0)
        for a, b in rp.flag_spans(t, traj[contact]):
            ax.plot([a, b], [y, y], color="black", lw=3, solid_capstyle="butt")
        handles_extra.append(Patch(color="black", label="%s stance (%s)" % (leg.split()[0], contact)))
    peak_key = {"knee": "knee", "hip": "hip", "ankle": "ankle"}[leg.split()[-1]] if leg.split()[-1] in (
        "knee", "hip", "ankle") else None
    if peak_key and rp.has(summary.doc, "result.peak_torque_stance_per_weight." + peak_key):
        pk = float(summary.get("result.peak_torque_stance_per_weight." + peak_key, "number"))
        ax.axhline(pk, color=rp.GREY, ls="--", lw=0.9,
                   label="peak in stance, either %s (summary): %.3g" % (peak_key, pk))
    ax.set_xlim(t[0], t[-1])
    ax.set_xlabel("time [s]")
    ax.set_ylabel("%s torque / body weight [N m / N]" % leg.split()[-1])
    h, l = ax.get_legend_handles_labels()
    ax.legend(handles=h + handles_extra, loc="upper left", bbox_to_anchor=(0.0, -0.22), ncol=2, frameon=False)
    for k, (a, b, f) in enumerate(pushes):
        if a <= t[-1] and b >= t[0]:
            ax.text(0.5 * (a + b), 1.0, "%g N" % f, transform=ax.get_xaxis_transform(), ha="center",
                    va="bottom", fontsize=7, color=rp.PUSH_COLOR)
    outcome = summary.outcome().replace("_", " ")
    ax.set_title(args.title or "%s active torque per body weight (%.0f N), pushes shaded (%s)"
                 % (leg.capitalize(), weight, outcome), loc="left", pad=14)
    rp.save_figure(fig, args)
    return 0


if __name__ == "__main__":
    sys.exit(rp.main_guard(main))
