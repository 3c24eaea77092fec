#!/usr/bin/python3
"""The trade-off a calibration met: every evaluated candidate of `reinit calibrate`.

  reinit calibrate configs/calibrate_paper.json -o calibrated.json
  scripts/plot_calibration.py calibrated.json -o tradeoff.png [--x critical_push --y phi_c_gain]

One point per candidate of the search (its `evaluations`): the value of one target's term against
another's (default: the critical push at phi_c_normal against the gain of per-step phi_c), the
best front (candidates no other one beats in both) joined, the start point and the calibrated
reading marked, and each target's bound dashed. Candidates whose gait was lost have no values and
are counted in the title.
"""

import math

import reinit_plotlib as rp

FORMAT = "reinit-calibration"
LABELS = {"critical_push": "critical push at phi_c_normal [N]", "phi_c_gain": "gain of per-step phi_c [1]",
          "speed": "walking speed [m/s]", "successive": "successive pushes: schedule objective"}
TORQUES = ("hip", "knee", "ankle")


def parse_args(argv=None):
    p = rp.doc_parser(__doc__)
    p.add_argument("calibration", help="JSON written by 'reinit calibrate ... -o CALIBRATED.json'")
    p.add_argument("--x", default="critical_push", help="term on the x axis (a torque as torques.hip)")
    p.add_argument("--y", default="phi_c_gain", help="term on the y axis")
    rp.add_output_args(p, "calibration.png")
    rp.add_size_args(p, 6.0, 4.5)
    return p.parse_args(argv)


def term_value(terms, name, where, path):
    """the number a term reports (torques.JOINT for one joint's peak), or None when not evaluated"""
    key, _, joint = name.partition(".")
    if not isinstance(terms, dict) or key not in terms:
        return None
    v = terms[key].get("value") if isinstance(terms[key], dict) else None
    if joint:
        v = v.get(joint) if isinstance(v, dict) else None
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise rp.InputError(path, "field '%s.terms.%s.value' is not a number (got %r)" % (where, key, v))
    return float(v)


def load_calibration(path, xname, yname):
    doc = rp.load_json(path)
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise rp.InputError(path, "not a calibration file (format is not '%s'; write one with reinit calibrate)" % FORMAT)
    evals = rp.need(doc, "evaluations", path, list)
    pts, lost = [], 0
    for i, e in enumerate(evals):
        if not isinstance(e, dict):
            raise rp.InputError(path, "field 'evaluations[%d]' is not an object" % i)
        if e.get("lost"):
            lost += 1
            continue
        x = term_value(e.get("terms"), xname, "evaluations[%d]" % i, path)
        y = term_value(e.get("terms"), yname, "evaluations[%d]" % i, path)
        if x is not None and y is not None:
            pts.append((x, y))
    if not pts:
        raise rp.InputError(path, "no evaluation has both '%s' and '%s'" % (xname, yname))
    return doc, pts, lost


def front(pts):
    """the points no other point beats in both coordinates (larger is better), sorted by x"""
    best = []
    for p in sorted(set(pts), key=lambda q: (-q[0], -q[1])):
        if not best or p[1] > best[-1][1]:
            best.append(p)
    return sorted(best)


def target_bound(doc, name):
    key, _, joint = name.partition(".")
    res = doc.get("result", {}).get("terms", {})
    t = res.get(key, {}).get("target") if isinstance(res.get(key), dict) else None
    if not isinstance(t, dict):
        return []
    for k in ("at_least", "at_most"):
        v = t.get(k)
        if isinstance(v, dict):
            v = v.get(joint)
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            return [float(v)]
    w = t.get("within")
    return [float(b) for b in w] if isinstance(w, list) else []


def draw(ax, doc, pts, xname, yname, path):
    ax.plot([p[0] for p in pts], [p[1] for p in pts], "o", color=rp.GREY, ms=3, alpha=0.6, label="candidates")
    f = front(pts)
    ax.plot([p[0] for p in f], [p[1] for p in f], "-", color="#1f77b4", lw=1.2, label="best front")
    for key, marker, color, label in (("start_point", "s", "#2ca02c", "start point"),
                                      ("result", "*", "#d62728", "calibrated")):
        ev = doc.get(key, {})
        ev = ev.get("eval", ev) if key == "start_point" else ev
        terms = ev.get("terms") if isinstance(ev, dict) else None
        x, y = term_value(terms, xname, key, path), term_value(terms, yname, key, path)
        if x is not None and y is not None:
            ax.plot([x], [y], marker, color=color, ms=9 if marker == "*" else 6, label=label)
    for b in target_bound(doc, xname):
        ax.axvline(b, color="black", ls="--", lw=0.8)
    for b in target_bound(doc, yname):
        ax.axhline(b, color="black", ls="--", lw=0.8)
    name = lambda n: rp.notation(LABELS.get(n, ("peak %s torque [N m/N]" % n.split(".")[1])
                                            if n.startswith("torques.") else n))
    ax.set_xlabel(name(xname))
    ax.set_ylabel(name(yname))
    ax.legend(loc="best", frameon=False, fontsize=7)


def make_figure(args):
    """The figure of the calibration at args.calibration."""
    doc, pts, lost = load_calibration(args.calibration, args.x, args.y)
    fig, ax = rp.subplots(args)
    draw(ax, doc, pts, args.x, args.y, args.calibration)
    fig.suptitle(args.title or "Calibration: %d candidates with values, %d lost" % (len(pts), lost), fontsize=10)
    return fig


def main(argv=None):
    args = parse_args(argv)
    rp.output_paths(args)
    rp.save_figure(make_figure(args), args)
    return 0


if __name__ == "__main__":
    rp.main_guard(main)
