#!/usr/bin/python3
"""Kaplan-Meier survival curves of several `reinit mfpt` reports in one plot.

  reinit mfpt configs/mfpt_mild.json -o normal.json
  scripts/plot_km.py normal.json table.json --labels "phi_c_normal" "table" -o km.png

Each report's survival curve P(still walking after k steps) as a step function with its 95 %
band (log-log Greenwood, as reinit mfpt writes it) shaded, one colour per report; the legend
gives the MFPT in steps with its 95 % interval (a restricted mean when some runs were
censored, marked "RMST"). Reports on the same seeds see the same pushes. The footer gives the
reinit version, commit and config hash the reports share, and each report's own (by its label)
where they differ.
"""

import reinit_plotlib as rp

KIND = "reinit-mfpt"
COLORS = [rp.OKABE_ITO[k] for k in ("black", "orange", "sky_blue", "bluish_green", "blue", "vermillion",
                                     "reddish_purple", "yellow")]


def parse_args(argv=None):
    p = rp.doc_parser(__doc__)
    p.add_argument("reports", nargs="+", help="JSON written by 'reinit mfpt CONFIG -o REPORT.json'")
    rp.add_labels_arg(p, "legend label per report")
    rp.add_output_args(p, "km.png")
    rp.add_size_args(p, 6.0, 5.0)
    return p.parse_args(argv)


def load_report(path, doc=None):
    """(report, its survival table's columns) of the report at path (or doc, read from there)."""
    doc = rp.load_json(path) if doc is None else doc
    if not isinstance(doc, dict) or doc.get("kind") != KIND:
        raise rp.InputError(path, "not a reinit mfpt report (field 'kind' is not '%s')" % KIND)
    surv = rp.need(doc, "survival", path, dict)
    cols = {}
    for k in ("steps", "s", "lo", "hi"):
        v = rp.need(surv, k, path + " survival", list)
        for i, x in enumerate(v):
            if isinstance(x, bool) or not isinstance(x, (int, float)):
                raise rp.InputError(path, "field 'survival.%s[%d]' is not a number (got %r)" % (k, i, x))
        cols[k] = [float(x) for x in v]
    n = len(cols["steps"])
    if n == 0 or any(len(cols[k]) != n for k in cols):
        raise rp.InputError(path, "field 'survival': steps, s, lo and hi must have the same, non-zero length")
    ms = rp.need(doc, "mfpt_steps", path, dict)
    rp.need(ms, "estimate", path + " mfpt_steps", "number")
    ci = rp.need(ms, "ci95", path + " mfpt_steps", list)
    if len(ci) != 2:
        raise rp.InputError(path, "field 'mfpt_steps.ci95' is not [lo, hi]")
    return doc, cols


def draw(ax, docs, labels):
    for i, ((doc, c), label) in enumerate(zip(docs, labels)):
        color = COLORS[i % len(COLORS)]
        ms = doc["mfpt_steps"]
        tag = "RMST" if ms.get("restricted") else "MFPT"
        text = "%s: %s %.2f [%.2f, %.2f] steps, n = %d" % (rp.notation(label), tag, ms["estimate"], ms["ci95"][0], ms["ci95"][1],
                                                          doc.get("realisations_done", len(doc.get("records", []))))
        ax.fill_between(c["steps"], c["lo"], c["hi"], step="post", color=color, alpha=0.15, lw=0)
        ax.step(c["steps"], c["s"], where="post", color=color, lw=1.5, label=text)
    ax.set_xlabel("steps walked k")
    ax.set_ylabel("P(still walking after k steps)")
    ax.set_ylim(-0.02, 1.02)
    ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.14), frameon=False, fontsize=7)


def make_figure(args, docs=None):
    """The figure of the reports (docs: load_report's of args.reports, read there when None)."""
    labels = rp.input_labels(args.labels, args.reports, "reports")
    docs = docs or [load_report(p) for p in args.reports]
    fig, ax = rp.subplots(args)
    draw(ax, docs, labels)
    ax.set_title(args.title or "Kaplan-Meier survival under the push process (95 % bands)")
    rp.provenance_footer(fig, [doc for doc, _ in docs], labels)
    return fig


def main(argv=None):
    args = parse_args(argv)
    rp.output_paths(args)
    rp.save_figure(make_figure(args), args)
    return 0


if __name__ == "__main__":
    rp.main_guard(main)
