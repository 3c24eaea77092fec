#!/usr/bin/python3
"""Animation of the stick figure (legs, hip, the push as an arrow) from a `reinit simulate`
trajectory: an animated GIF (Pillow) or, where ffmpeg is installed, an MP4.

  reinit simulate configs/three_pushes.json -o summary.json -t traj.csv
  scripts/animate_stick_figure.py summary.json traj.csv -o walk.gif

The camera follows the hip. --speed 1 plays in real time (0.5: half speed). The default window
runs from 1 s before the first push to 3 s after the last (or the fall); --t0/--t1 override.
Segment lengths come from the summary's config.model.body (l1..l4).
"""

import os
import sys

import numpy as np

import reinit_plotlib as rp

COLUMNS = ("t", "x1", "x2", "x3", "x4", "x5", "x6", "push")


def parse_args(argv=None):
    p = rp.doc_parser(__doc__)
    rp.add_trajectory_args(p)
    p.add_argument("-o", "--output", default="stick_figure.gif",
                   help="output .gif (Pillow) or .mp4 (needs ffmpeg) (default: %(default)s)")
    p.add_argument("--fps", type=rp.positive_float, default=20.0, help="frames per second (default: %(default)s)")
    p.add_argument("--speed", type=rp.positive_float, default=0.5,
                   help="simulated seconds per second of film (default: %(default)s)")
    p.add_argument("--max-frames", type=int, default=400, help="upper bound on frames (default: %(default)s)")
    p.add_argument("--dpi", type=rp.positive_float, default=80, help="resolution (default: %(default)s)")
    rp.add_size_args(p, 6.0, what="frame")
    p.add_argument("--view", type=rp.positive_float, default=2.4, help="width of ground in view [m] (default: %(default)s)")
    p.add_argument("--title", default=None, help="title over the frames")
    a = p.parse_args(argv)
    if a.max_frames < 2:
        p.error("--max-frames must be >= 2")
    return a


def main(argv=None):
    args = parse_args(argv)
    ext = os.path.splitext(args.output)[1].lower()
    if ext not in (".gif", ".mp4"):
        raise rp.InputError(args.output, "output extension must be .gif or .mp4")
    summary, full, pushes, traj = rp.trajectory_window(args, COLUMNS)
    body = summary.body()
    t = traj["t"]
    step = args.speed / args.fps
    times = np.arange(t[0], t[-1] + 1e-9, step)
    if len(times) > args.max_frames:
        times = np.linspace(t[0], t[-1], args.max_frames)
        print("animate_stick_figure: %d frames (--max-frames); the film plays faster than --speed"
              % len(times), file=sys.stderr)
    frames = np.clip(np.searchsorted(t, times), 0, len(t) - 1)
    pts = rp.leg_points(traj, body)
    push = traj["push"]

    plt = rp.use_headless_backend()
    from matplotlib import animation
    if ext == ".mp4" and not animation.writers.is_available("ffmpeg"):
        raise rp.InputError(args.output, "MP4 needs ffmpeg, which is not installed; write a .gif instead")

    ytop = float(np.nanmax(traj["x2"])) + 0.2
    height = args.width * (ytop + 0.1) / args.view
    fig, ax = plt.subplots(figsize=(args.width, height + 0.4))
    ax.set_aspect("equal")
    ax.grid(False)
    ax.set_ylim(-0.1, ytop)
    ax.set_yticks([0, 0.5])
    ax.set_ylabel("height [m]")
    ax.set_xlabel("x [m]")
    ax.axhline(0, color="#555555", lw=1.0)
    x_all = traj["x1"]
    ticks = np.arange(np.floor(np.nanmin(x_all)) - 2, np.ceil(np.nanmax(x_all)) + 2, 0.25)
    ax.plot(ticks, np.zeros_like(ticks), "|", color="#555555", ms=6)
    legs = {leg: ax.plot([], [], color=rp.LEG_COLORS[leg], lw=2.5, solid_capstyle="round",
                         label="%s leg" % leg)[0] for leg in ("right", "left")}
    hip, = ax.plot([], [], "o", color="black", ms=6, zorder=3)
    trail, = ax.plot([], [], color=rp.GREY, lw=0.8)
    arrow = ax.annotate("", xy=(0, 0), xytext=(0, 0), arrowprops=dict(arrowstyle="-|>", color=rp.PUSH_COLOR, lw=2))
    label = ax.text(0.01, 0.97, "", transform=ax.transAxes, ha="left", va="top", fontsize=9)
    ax.legend(loc="upper right", frameon=False, ncol=2)
    outcome = summary.outcome().replace("_", " ")
    ax.set_title(args.title or "reinit simulate: %d push%s, %s" % (len(pushes), "" if len(pushes) == 1 else "es",
                                                                   outcome), loc="left", fontsize=9)

    def draw(k):
        i = frames[k]
        hx, hy = pts["hip"][0][i], pts["hip"][1][i]
        for leg, line in legs.items():
            line.set_data([hx, pts["knee_" + leg][0][i], pts["ankle_" + leg][0][i]],
                          [hy, pts["knee_" + leg][1][i], pts["ankle_" + leg][1][i]])
        hip.set_data([hx], [hy])
        j0 = max(0, i - 400)
        trail.set_data(pts["hip"][0][j0:i + 1], pts["hip"][1][j0:i + 1])
        ax.set_xlim(hx - 0.45 * args.view, hx + 0.55 * args.view)
        f = push[i]
        if abs(f) > 1e-12:
            d = -0.3 if f > 0 else 0.3
            arrow.xy, arrow.xyann = (hx + d, hy + 0.08), (hx, hy + 0.08)
            arrow.set_visible(True)
            label.set_text("t = %.2f s   push %g N" % (t[i], f))
        else:
            arrow.set_visible(False)
            label.set_text("t = %.2f s" % t[i])
        return list(legs.values()) + [hip, trail, arrow, label]

    anim = animation.FuncAnimation(fig, draw, frames=len(frames), blit=False)
    d = os.path.dirname(args.output)
    if d:
        os.makedirs(d, exist_ok=True)
    if ext == ".gif":
        writer = animation.PillowWriter(fps=args.fps)
    else:
        writer = animation.FFMpegWriter(fps=args.fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p"])
    anim.save(args.output, writer=writer, dpi=args.dpi)
    print(args.output)
    return 0


if __name__ == "__main__":
    sys.exit(rp.main_guard(main))
