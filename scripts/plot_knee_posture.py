#!/usr/bin/python3
"""The paper's Fig. 5: knee angles of both legs, the posture-neuron outputs, the phi_c
schedule and the push, against time, from a `reinit simulate` trajectory.

  reinit simulate configs/three_pushes.json -o summary.json -t traj.csv
  scripts/plot_knee_posture.py summary.json traj.csv -o fig5.png

BSPs (from the summary's result.bsps) are marked on the knee angles and the phi_c panel; the
push intervals are shaded in every panel. Default window: 1 s before the first push to 3 s
after the last (the whole run without pushes); --t0/--t1 override.
"""

import sys

import numpy as np

import reinit_plotlib as rp

COLUMNS = ("t", "knee_l", "knee_r", "f_up1", "f_up2", "phi_c", "push")


def parse_args(argv=None):
    p = rp.trajectory_parser(__doc__, "knee_posture.png")
    p.add_argument("--raw", action="store_true",
                   help="plot the posture-neuron states u_p1, u_p2 instead of their outputs f(u) = max(0, u)")

    rp.add_size_args(p, 7.5, 7.0)
    return p.parse_args(argv)


def bsp_marks(summary, t0, t1):
    """[(t2, leg, phi_c)] of the summary's BSPs inside [t0, t1]."""
    out = []
    for b in summary.bsps():
        t2 = float(b["t2"])
        if t0 <= t2 <= t1:
            out.append((t2, str(b["leg"]), b.get("phi_c")))
    return out


def main(argv=None):
    args = parse_args(argv)
    rp.output_paths(args)
    cols = COLUMNS + (("u_p1", "u_p2") if args.raw else ())
    summary, full, pushes, traj = rp.trajectory_window(args, cols)
    t = traj["t"]
    normal = summary.phi_c_normal()
    bsps = bsp_marks(summary, t[0], t[-1])

    fig, axes = rp.subplots(args, 4, 1, sharex=True,
                            gridspec_kw={"height_ratios": [1.5, 1.0, 1.0, 0.8]})
    ak, ap, ac, af = axes
    for ax in axes:
        rp.shade_pushes(ax, pushes, label=(ax is af))

    # (a) knee angles
    for leg, col in (("left", "knee_l"), ("right", "knee_r")):
        ak.plot(t, traj[col], color=rp.LEG_COLORS[leg], ls=rp.LEG_STYLES[leg], lw=1.2,
                label="%s knee (%s)" % (leg, col))
        tb = [b[0] for b in bsps if b[1] == leg]
        if tb:
            ak.plot(tb, np.interp(tb, t, traj[col]), ls="none", marker="v", ms=5,
                    color=rp.LEG_COLORS[leg], mec="black", mew=0.5, label="%s BSP" % leg)
    ak.plot(t, traj["phi_c"], color="black", lw=0.9, ls=":", drawstyle="steps-post", label=rp.PHI_C + " (knee target)")
    ak.set_ylabel("knee angle [rad]")
    ak.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False, borderaxespad=0)

    # (b) posture-neuron outputs
    for leg, col in (("left", "u_p1" if args.raw else "f_up1"), ("right", "u_p2" if args.raw else "f_up2")):
        name = col if args.raw else "f(%s)" % col[2:].replace("up", "u_p")
        ap.plot(t, traj[col], color=rp.LEG_COLORS[leg], ls=rp.LEG_STYLES[leg], lw=1.2,
                label="%s (%s leg)" % (name, leg))
    ap.set_ylabel("posture neuron\n%s [1]" % ("state" if args.raw else "output"))
    ap.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False, borderaxespad=0)

    # (c) the phi_c schedule
    ac.plot(t, traj["phi_c"], color="black", lw=1.4, drawstyle="steps-post", label=rp.PHI_C + " in force")
    ac.axhline(normal, color=rp.GREY, lw=1.0, ls="--", label="%s = %s rad" % (rp.PHI_C_NORMAL, rp.fmt_number(normal)))
    for leg in ("left", "right"):
        pts = [(b[0], b[2]) for b in bsps if b[1] == leg and b[2] is not None]
        if pts:
            ac.plot(*zip(*pts), ls="none", marker="v", ms=5, color=rp.LEG_COLORS[leg], mec="black", mew=0.5,
                    label="%s at %s BSP" % (rp.PHI_C, leg))
    lo, hi = min(np.nanmin(traj["phi_c"]), normal), max(np.nanmax(traj["phi_c"]), normal)
    pad = max(0.05, 0.15 * (hi - lo))
    ac.set_ylim(lo - pad, hi + pad)
    ac.set_ylabel(rp.PHI_C + " [rad]")
    ac.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False, borderaxespad=0)

    # (d) the push
    af.plot(t, traj["push"], color=rp.PUSH_COLOR, lw=1.2, label="push (+ backward)")
    af.set_ylabel("push [N]")
    af.set_xlabel("time [s]")
    af.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False, borderaxespad=0)
    af.set_xlim(t[0], t[-1])

    for ax, letter in zip(axes, "abcd"):
        ax.text(-0.13, 1.0, "(%s)" % letter, transform=ax.transAxes, ha="right", va="top", fontweight="bold")
    outcome = summary.outcome().replace("_", " ")
    fig.suptitle(args.title or "Knee angles, posture neurons, %s and push (%s)" % (rp.PHI_C, outcome),
                 x=0.01, ha="left", fontsize=10)
    rp.save_figure(fig, args)
    return 0


if __name__ == "__main__":
    sys.exit(rp.main_guard(main))
