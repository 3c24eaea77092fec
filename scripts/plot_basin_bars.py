#!/usr/bin/python3
"""Basin stability of several sampled survival maps as bars with their 95 % Wilson intervals.

  reinit sweep configs/study/basin_normal.json -o basin_normal.json
  scripts/plot_basin_bars.py basin_normal.json basin_table.json --labels "phi_c_normal" "table" -o bars.png

One bar per map: the fraction of its sampled cells in the outcome class (default walking), from
the map's `basin_stability` (what reinit sweep writes for a sampled sweep), with the Wilson
interval as an error bar and the count over the cells above it. The footer gives the reinit
version, commit and config hash the maps share, and each map's own (by its label) where they
differ.
"""

import reinit_plotlib as rp


def parse_args(argv=None):
    p = rp.doc_parser(__doc__)
    p.add_argument("maps", nargs="+", help="sampled maps written by 'reinit sweep CONFIG -o MAP.json'")
    rp.add_labels_arg(p, "bar label per map")
    p.add_argument("--outcome", default="walking", choices=sorted(rp.OUTCOME_COLORS),
                   help="the outcome class whose fraction is drawn (default: %(default)s)")
    rp.add_output_args(p, "basin.png")
    rp.add_size_args(p, 6.0, 4.0)
    return p.parse_args(argv)


def load_basin(path, outcome):
    doc = rp.load_document(path, rp.MAP_FORMAT, rp.MAP_VERSIONS, "a survival map written by reinit sweep")
    if "basin_stability" not in doc:
        raise rp.InputError(path, "no field 'basin_stability': not a sampled map (give the sweep a \"sample\")")
    bs = rp.need(doc, "basin_stability", path, dict)
    n = rp.need(bs, "n", path + " basin_stability", "number")
    cls = rp.need(bs, outcome, path + " basin_stability", dict)
    f = rp.need(cls, "fraction", path + " basin_stability." + outcome, "number")
    count = rp.need(cls, "count", path + " basin_stability." + outcome, "number")
    ci = rp.need(cls, "ci95", path + " basin_stability." + outcome, list)
    if len(ci) != 2 or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in ci) or \
            not ci[0] <= f <= ci[1]:
        raise rp.InputError(path, "field 'basin_stability.%s.ci95' is not [lo, hi] around the fraction" % outcome)
    return doc, float(f), float(ci[0]), float(ci[1]), int(count), int(n)


def draw(ax, rows, labels, outcome):
    x = list(range(len(rows)))
    f = [r[1] for r in rows]
    err = [[r[1] - r[2] for r in rows], [r[3] - r[1] for r in rows]]
    ax.bar(x, f, color=rp.OUTCOME_COLORS[outcome], width=0.6, yerr=err, capsize=4, ecolor="black")
    for i, r in enumerate(rows):
        ax.text(i, min(1.0, r[3]) + 0.02, "%d / %d" % (r[4], r[5]), ha="center", va="bottom", fontsize=8)
    ax.set_xticks(x)
    ax.set_xticklabels([rp.notation(label) for label in labels])
    ax.set_ylim(0, 1.1)
    ax.set_ylabel("basin stability: fraction %s (95 %% Wilson)" % rp.OUTCOME_LABELS[outcome])


def make_figure(args):
    """The figure of the maps args.maps."""
    labels = rp.input_labels(args.labels, args.maps, "maps")
    rows = [load_basin(p, args.outcome) for p in args.maps]
    fig, ax = rp.subplots(args)
    draw(ax, rows, labels, args.outcome)
    ax.set_title(args.title or "Basin stability over the sampled pushes")
    rp.provenance_footer(fig, [r[0] for r in rows], labels)
    return fig


def main(argv=None):
    args = parse_args(argv)
    rp.output_paths(args)
    rp.save_figure(make_figure(args), args)
    return 0


if __name__ == "__main__":
    rp.main_guard(main)
