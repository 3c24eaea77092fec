#!/usr/bin/python3
"""What a phi_c policy chose against the push it met, from an `reinit mfpt` report: one dot per
push, the push's force (its signed magnitude: backward positive) across, the knee target phi_c
in force at the BSP that followed it up (record entry b for a push after process BSP b: the
approach the push fell in), filled when the walker also walked the step after that BSP, open
where it fell in it (a push in the step the walker fell is not drawn: no BSP followed it). phi_c_normal dashed. Several reports (e.g. two policies on the same realisations)
are drawn side by side in one figure.

  reinit mfpt configs/policies/eval_strong_linear_strong.json -o strong.json
  scripts/plot_policy_response.py strong.json -o response.png
"""

import os
import sys

import reinit_plotlib as rp


def parse_args(argv=None):
    p = rp.doc_parser(__doc__)
    p.add_argument("reports", nargs="+", help="reports written by 'reinit mfpt CONFIG -o report.json'")
    rp.add_output_args(p, "policy_response.png")
    rp.add_size_args(p, 6.0, 4.2, what="panel")
    return p.parse_args(argv)


def responses(doc, path):
    """[(force, phi_c, survived)] of every push of every record."""
    recs = rp.need(doc, "records", path, list)
    out = []
    for i, r in enumerate(recs):
        if not isinstance(r, dict) or not isinstance(r.get("pushes"), list) or not isinstance(r.get("phi_c"), list):
            raise rp.InputError(path, "records[%d]: expected pushes and phi_c (an mfpt report)" % i)
        for p in r["pushes"]:
            b = p.get("bsp")
            if not isinstance(b, int) or b < 0:
                raise rp.InputError(path, "records[%d].pushes: a push without its bsp" % i)
            if b >= len(r["phi_c"]):
                continue  # it fell in the step the push came in: no BSP followed
            sign = -1.0 if p.get("direction") == "forward" else 1.0
            out.append((sign * float(p["force"]), float(r["phi_c"][b]), b + 1 < len(r["phi_c"]) or r.get("censored")))
    return out


def main(argv=None):
    args = parse_args(argv)
    docs = [rp.load_json(p) for p in args.reports]
    for d, p in zip(docs, args.reports):
        if not isinstance(d, dict) or "records" not in d or "mfpt_steps" not in d:
            raise rp.InputError(p, "format: not a reinit mfpt report")
    rp.output_paths(args)
    plt = rp.use_headless_backend()
    fig, axes = plt.subplots(1, len(docs), figsize=(args.width * len(docs), args.height), squeeze=False, sharey=True)
    for ax, doc, path in zip(axes[0], docs, args.reports):
        pts = responses(doc, path)
        normal = rp.get(doc, "config.scenario.model.posture.phi_c_normal")
        kept = [q for q in pts if q[2]]
        lost = [q for q in pts if not q[2]]
        ax.scatter([q[0] for q in kept], [q[1] for q in kept], s=10, color=rp.OUTCOME_COLORS["walking"],
                   label="walked the step after (%d)" % len(kept))
        ax.scatter([q[0] for q in lost], [q[1] for q in lost], s=14, facecolors="none",
                   edgecolors=rp.OUTCOME_COLORS["fell_backward"], label="fell in the step after (%d)" % len(lost))
        if isinstance(normal, (int, float)):
            ax.axhline(normal, ls="--", color="#444444", lw=1, label=rp.notation("phi_c_normal %s" % rp.fmt_number(normal)))
        policy = rp.get(doc, "config.scenario.phi_c_policy.type", "none")
        ax.set_title(rp.notation("%s: %s policy" % (os.path.basename(path), policy)), loc="left")
        ax.set_xlabel("push force [N] (backward positive)")
        ax.legend(loc="best", fontsize=7)
    axes[0][0].set_ylabel(rp.notation("phi_c at the BSP after the push [rad]"))
    rp.provenance_footer(fig, docs, [os.path.basename(p) for p in args.reports])
    rp.save_figure(fig, args)
    return 0


if __name__ == "__main__":
    sys.exit(rp.main_guard(main))
