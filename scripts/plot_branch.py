#!/usr/bin/python3
"""A gait branch: the steady gait followed along one model parameter, from `reinit branch`.

  reinit branch configs/steady_walking.json --param model.joints.k_r --from 2000 --to 300 \\
      --steps 34 --critical-phase 0.5 -o branch.json
  scripts/plot_branch.py branch.json -o branch.png

Four panels against the parameter: the dominant Floquet multiplier's modulus |mu| on a log axis
(the stability limit |mu| = 1 dashed), the critical push at phi_c_normal (when the branch was run
with --critical-phase; its onset phase in step periods, half each value's snapshot stride
period), the walking speed and stride period, and the peak active torques per body weight in
stance. Where the period-1 gait is lost a solid vertical line, where no gait is reached (the
branch ends) a dashed one, with the reasons (numbers to 4 significant digits). The branch file
names the parameter but not its unit: the axis takes it from the field table in docs/config.md
(what `reinit defaults --describe` prints).
"""

import math

import reinit_plotlib as rp

FORMAT = "reinit-branch"


def parse_args(argv=None):
    p = rp.doc_parser(__doc__)
    p.add_argument("branch", help="JSON written by 'reinit branch ... -o BRANCH.json'")
    rp.add_output_args(p, "branch.png")
    rp.add_size_args(p, 8.0, 6.0)
    return p.parse_args(argv)


def number_or_nan(row, dotted, path):
    if not rp.has(row, dotted):
        return math.nan
    cur = row
    for k in dotted.split("."):
        cur = cur[k]
    if cur is None:
        return math.nan
    if isinstance(cur, bool) or not isinstance(cur, (int, float)):
        raise rp.InputError(path, "field 'values[].%s' is not a number (got %r)" % (dotted, cur))
    return float(cur)


def load_branch(path):
    doc = rp.load_json(path)
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise rp.InputError(path, "not a branch file (format is not '%s'; write one with reinit branch)" % FORMAT)
    rows = rp.need(doc, "values", path, list)
    if not rows:
        raise rp.InputError(path, "field 'values' is empty")
    for i, r in enumerate(rows):
        if not isinstance(r, dict):
            raise rp.InputError(path, "field 'values[%d]' is not an object" % i)
        rp.need(r, "value", path + " values[%d]" % i, "number")
    return doc, rows


def series(rows, dotted, path):
    return [number_or_nan(r, dotted, path) for r in rows]


def step_periods(rows):
    """(lo, hi) [s] of the step period the critical push's onset phase counts in: half the stride
    period of each value's snapshot, over the values with a critical push; None when absent."""
    return rp.step_period_range({"snapshots": [r.get("snapshot") for r in rows if rp.has(r, "critical.phase")]})


def param_label(doc):
    """The parameter's path with its unit from the field table ('model.joints.k_r [N m/rad]')."""
    param = str(doc.get("param", "parameter"))
    unit = rp.field_unit(param)
    if unit is None:
        return rp.notation(param) + " (unit not in the branch file)"
    return rp.notation(param) + (" [%s]" % unit if unit and unit != "1" else "")


def draw_modulus(ax, x, rows, path):
    """|mu| on a log axis (one multiplier far outside the circle does not flatten the rest),
    ticks at 1, 2, 5 per decade written plainly, the stability limit |mu| = 1 dashed."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter
    ax.plot(x, series(rows, "stability.dominant_modulus", path), "o-", color=rp.GREY, ms=3,
            label="dominant multiplier")
    ax.axhline(1.0, color="black", ls="--", lw=0.8, label=rp.MU + " = 1: stability limit")
    ax.set_yscale("log")
    ax.yaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: "%g" % v))
    ax.yaxis.set_minor_formatter(NullFormatter())
    ax.set_ylabel("dominant Floquet multiplier %s [1] (log)" % rp.MU)
    ax.legend(loc="best", frameon=False)


def draw(axes, doc, rows, path):
    x = [float(r["value"]) for r in rows]
    a_mu, a_push, a_gait, a_tq = axes
    draw_modulus(a_mu, x, rows, path)
    surv = series(rows, "critical.survived_N", path)
    if any(not math.isnan(v) for v in surv):
        a_push.plot(x, surv, "o-", color="#1f77b4", ms=3, label="largest push walked")
        a_push.plot(x, series(rows, "critical.fell_N", path), "v", color="#d62728", ms=3, label="smallest push fallen")
        phase = next((r["critical"]["phase"] for r in rows if rp.has(r, "critical.phase")), None)
        a_push.set_ylabel("critical push [N]")
        a_push.set_title("at onset phase %s [%s]" % (rp.fmt_number(phase), rp.step_period_unit(step_periods(rows))),
                         loc="left", fontsize=8)
        a_push.legend(loc="best", frameon=False)
    else:
        a_push.text(0.5, 0.5, "no critical push (run with --critical-phase)", ha="center", va="center",
                    transform=a_push.transAxes, color=rp.GREY)
    a_gait.plot(x, series(rows, "walking.speed", path), "o-", ms=3, color="#2ca02c", label="speed [m/s]")
    a_gait.plot(x, series(rows, "stability.period", path), "s-", ms=3, color="#9467bd", label="stride period [s]")
    a_gait.set_ylabel("speed [m/s], stride period [s]")
    a_gait.legend(loc="best", frameon=False)
    for joint, c in (("hip", "#ff7f0e"), ("knee", "#1f77b4"), ("ankle", "#8c564b")):
        a_tq.plot(x, series(rows, "walking.peak_torque_stance_per_weight." + joint, path), "o-", ms=3, color=c,
                  label=joint)
    a_tq.set_ylabel("peak torque in stance [N m / N]")
    a_tq.legend(loc="best", frameon=False)
    lost, ended = doc.get("lost"), doc.get("ended")
    for ax in axes:
        ax.set_xlabel(param_label(doc))
        for mark, style in ((lost, "-"), (ended, "--")):
            if isinstance(mark, dict) and isinstance(mark.get("value"), (int, float)):
                ax.axvline(mark["value"], color="#d62728", lw=0.8, ls=style)
    notes = []
    if isinstance(lost, dict):
        notes.append("period-1 gait lost at %s: %s" % (rp.fmt_number(lost.get("value")), lost.get("reason")))
    if isinstance(ended, dict) and ended != lost:
        notes.append("ends at %s: %s" % (rp.fmt_number(ended.get("value")), ended.get("reason")))
    if notes:
        a_mu.set_title(rp.notation(rp.short_numbers("\n".join(notes))), loc="left", fontsize=7, color="#d62728")


def make_figure(args):
    """The figure of the branch at args.branch."""
    doc, rows = load_branch(args.branch)
    fig, axs = rp.subplots(args, 2, 2)
    draw([axs[0][0], axs[0][1], axs[1][0], axs[1][1]], doc, rows, args.branch)
    fig.suptitle(args.title or rp.notation("Gait branch along %s" % doc.get("param", "?")))
    return fig


def main(argv=None):
    args = parse_args(argv)
    rp.output_paths(args)
    rp.save_figure(make_figure(args), args)
    return 0


if __name__ == "__main__":
    rp.main_guard(main)
