#!/usr/bin/python3
"""Gait overview over a few strides: hip height and speed, joint angles, ground forces and
the feet's contact, from a `reinit simulate` trajectory.

  reinit simulate configs/steady_walking.json -o summary.json -t traj.csv
  scripts/plot_gait_overview.py summary.json traj.csv -o gait.png

The default window is --strides strides (two BSPs each, from the summary's result.bsps) of
steady walking: the last ones before the first push, or the first ones after the first BSP
when the run has no push. --t0/--t1 override. Forces per foot: F_g1/F_g2 (left, horizontal/
vertical), F_g3/F_g4 (right), in units of the body weight (m1 + ... + m5) g of the summary.
"""

import sys

import numpy as np

import reinit_plotlib as rp

COLUMNS = ("t", "x2", "xd1", "x3", "x5", "knee_l", "knee_r", "F_g1", "F_g2", "F_g3", "F_g4",
           "contact_l", "contact_r", "push")


def parse_args(argv=None):
    p = rp.trajectory_parser(__doc__, "gait_overview.png")
    p.add_argument("--strides", type=int, default=3, help="strides in the default window (default: %(default)s)")
    p.add_argument("--newtons", action="store_true", help="ground forces in N instead of body weights")

    rp.add_size_args(p, 7.5, 7.5)
    a = p.parse_args(argv)
    if a.strides < 1:
        p.error("--strides must be >= 1")
    return a


def stride_window(traj, summary, strides):
    t = traj["t"]
    pushes = rp.push_intervals(traj)
    times = sorted(float(b["t2"]) for b in summary.bsps() if t[0] <= float(b["t2"]) <= t[-1])
    n = 2 * strides
    if pushes:
        before = [x for x in times if x <= pushes[0][0]]
        if len(before) >= n + 1:
            return before[-n - 1], before[-1]
        if before:
            return max(float(t[0]), before[0]), before[-1] if len(before) > 1 else pushes[0][0]
        return float(t[0]), pushes[0][0]
    if len(times) >= n + 1:
        return times[0], times[n]
    return float(t[0]), float(t[-1])


def main(argv=None):
    args = parse_args(argv)
    rp.output_paths(args)
    summary, full, pushes, traj = rp.trajectory_window(args, COLUMNS, lambda f, s: stride_window(f, s, args.strides))
    weight = summary.body_weight()
    t = traj["t"]
    fscale, funit = (1.0, "N") if args.newtons else (weight, "body weight")

    fig, axes = rp.subplots(args, 5, 1, sharex=True,
                            gridspec_kw={"height_ratios": [1, 1, 1.4, 1.4, 0.45]})
    ah, av, aa, ag, ac = axes
    for ax in axes[:-1]:
        rp.shade_pushes(ax, pushes, label=(ax is ah))

    ah.plot(t, traj["x2"], color="black", lw=1.2, label="hip height x2")
    fall_h = summary.doc.get("config", {}).get("model", {}).get("fall", {}).get("hip_height")
    if isinstance(fall_h, (int, float)) and fall_h > 0.8 * np.nanmin(traj["x2"]):
        ah.axhline(fall_h, color=rp.GREY, ls="--", lw=0.9, label="fall height (config)")
    ah.set_ylabel("hip height [m]")
    av.plot(t, traj["xd1"], color="black", lw=1.2, label="hip speed xd1")
    av.axhline(np.nanmean(traj["xd1"]), color=rp.GREY, ls=":", lw=0.9,
               label="mean in window: %.3f m/s" % np.nanmean(traj["xd1"]))
    av.set_ylabel("hip speed [m/s]")

    for leg, th, kn in (("left", "x3", "knee_l"), ("right", "x5", "knee_r")):
        c = rp.LEG_COLORS[leg]
        aa.plot(t, traj[th], color=c, ls="-", lw=1.2, label="%s thigh %s" % (leg, th))
        aa.plot(t, traj[kn], color=c, ls="--", lw=1.2, label="%s knee %s" % (leg, kn))
    aa.set_ylabel("angle [rad]")

    for leg, fx, fy in (("left", "F_g1", "F_g2"), ("right", "F_g3", "F_g4")):
        c = rp.LEG_COLORS[leg]
        ag.plot(t, traj[fy] / fscale, color=c, ls="-", lw=1.2, label="%s vertical %s" % (leg, fy))
        ag.plot(t, traj[fx] / fscale, color=c, ls=":", lw=1.2, label="%s horizontal %s" % (leg, fx))
    ag.axhline(0, color="#555555", lw=0.6)
    ag.set_ylabel("ground force\n[%s]" % funit)

    for k, (leg, col) in enumerate((("left", "contact_l"), ("right", "contact_r"))):
        ac.broken_barh([(a, b - a) for a, b in rp.flag_spans(t, traj[col])], (1 - k - 0.35, 0.7), color=rp.LEG_COLORS[leg])
    ac.set_yticks([1, 0])
    ac.set_yticklabels(["left", "right"])
    ac.set_ylim(-0.6, 1.6)
    ac.grid(False)
    ac.set_ylabel("stance")
    ac.set_xlabel("time [s]")
    ac.set_xlim(t[0], t[-1])
    for bsp in summary.bsps():
        tb = float(bsp["t2"])
        if t[0] <= tb <= t[-1]:
            for ax in axes:
                ax.axvline(tb, color=rp.LEG_COLORS.get(str(bsp["leg"]), "black"), lw=0.5, alpha=0.5)

    for ax in axes[:-1]:
        ax.grid(axis="x", visible=False)  # the vertical lines are the BSPs
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False, borderaxespad=0)
    res = summary.doc.get("result", {})
    info = []
    for key, fmt in (("step_period", "step period %.3f s"), ("step_length", "step length %.3f m"),
                     ("mean_speed", "mean speed %.3f m/s")):
        if isinstance(res.get(key), (int, float)):
            info.append(fmt % res[key])
    fig.suptitle(args.title or "Gait overview, %.2f-%.2f s (thin lines: BSPs)%s"
                 % (t[0], t[-1], "\nwhole run: " + ", ".join(info) if info else ""),
                 x=0.01, ha="left", fontsize=10)
    rp.save_figure(fig, args)
    return 0


if __name__ == "__main__":
    sys.exit(rp.main_guard(main))
