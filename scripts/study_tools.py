#!/usr/bin/python3
"""Helpers of scripts/study_policies.sh (docs/results.md, "phi_c policies under random pushes").

  study_tools.py set IN.json OUT.json PATH=JSON ...   a config with fields set (PATH dotted)
  study_tools.py take IN.json PATH OUT.json           write one field of a document (e.g. a policy)
  study_tools.py best MFPT.json ...                   the report with the largest mfpt_steps
  study_tools.py summary --mfpt NAME=MFPT.json ... --basin NAME=MAP.json ... [--reference NAME]

`summary` prints a Markdown table: per policy the MFPT in steps with its 95 % interval, the
fraction walking at max_steps, and the realisations it outlives the reference on (the same
seeds, so the same pushes) against those the reference outlives it on, with the two-sided sign
test's p-value over the untied pairs; then the basin stability per map with its Wilson interval.
Reads only what reinit writes; a missing field exits 2 naming the file and the field.
"""

import json
import math
import sys

import reinit_plotlib as rp


def parse_value(text):
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


def set_path(doc, dotted, value):
    cur = doc
    keys = dotted.split(".")
    for k in keys[:-1]:
        if not isinstance(cur.get(k), dict):
            cur[k] = {}
        cur = cur[k]
    cur[keys[-1]] = value


def cmd_set(args):
    if len(args) < 2:
        raise rp.InputError("set", "usage: set IN.json OUT.json PATH=JSON ...")
    doc = rp.load_json(args[0])
    for a in args[2:]:
        if "=" not in a:
            raise rp.InputError(a, "expected PATH=JSON")
        path, text = a.split("=", 1)
        value = parse_value(text)
        if isinstance(value, str) and value.startswith("@"):
            value = rp.load_json(value[1:])
        set_path(doc, path, value)
    write_if_changed(args[1], doc)


def write_if_changed(path, doc):
    """Write doc as JSON unless the file already holds exactly that (its time then says how old
    the content is, for the study script's skip of a step whose output is newer)."""
    text = json.dumps(doc, indent=2) + "\n"
    try:
        with open(path) as f:
            if f.read() == text:
                return
    except OSError:
        pass
    with open(path, "w") as f:
        f.write(text)


def cmd_take(args):
    if len(args) != 3:
        raise rp.InputError("take", "usage: take IN.json PATH OUT.json")
    write_if_changed(args[2], rp.need(rp.load_json(args[0]), args[1], args[0]))


def load_mfpt(path):
    doc = rp.load_json(path)
    if not isinstance(doc, dict) or doc.get("kind") != "reinit-mfpt":
        raise rp.InputError(path, "not a reinit mfpt report (field 'kind')")
    rp.need(doc, "mfpt_steps.estimate", path, "number")
    rp.need(doc, "records", path, list)
    return doc


def cmd_best(args):
    docs = [(p, load_mfpt(p)) for p in args]
    if not docs:
        raise rp.InputError("best", "no reports")
    best = max(docs, key=lambda d: d[1]["mfpt_steps"]["estimate"])  # first of equals
    print(best[0])


def sign_test(a, b):
    """Two-sided exact binomial p-value of a successes in a + b untied pairs at 1/2."""
    n = a + b
    if n == 0:
        return 1.0
    k = min(a, b)
    p = sum(math.comb(n, i) for i in range(k + 1)) / 2.0 ** n
    return min(1.0, 2 * p)


def paired(doc, ref, path):
    ra, rb = doc["records"], ref["records"]
    if [r.get("index") for r in ra] != [r.get("index") for r in rb]:
        raise rp.InputError(path, "records: not the same realisations as the reference")
    longer = sum(1 for x, y in zip(ra, rb) if x["steps"] > y["steps"])
    shorter = sum(1 for x, y in zip(ra, rb) if x["steps"] < y["steps"])
    return longer, shorter, len(ra) - longer - shorter


def named(items, what):
    out = []
    for it in items:
        if "=" not in it:
            raise rp.InputError(it, "expected NAME=%s" % what)
        out.append(tuple(it.split("=", 1)))
    return out


def cmd_summary(args):
    mfpt, basin, ref_name, mode = [], [], None, None
    i = 0
    while i < len(args):
        a = args[i]
        if a in ("--mfpt", "--basin"):
            mode = a
        elif a == "--reference":
            ref_name = args[i + 1]
            i += 1
        elif mode == "--mfpt":
            mfpt.append(a)
        elif mode == "--basin":
            basin.append(a)
        else:
            raise rp.InputError(a, "expected --mfpt NAME=FILE ... or --basin NAME=FILE ...")
        i += 1
    reports = [(n, p, load_mfpt(p)) for n, p in named(mfpt, "MFPT.json")]
    if reports:
        ref = next((r for r in reports if r[0] == ref_name), reports[0])
        print("| policy | MFPT [steps] (95 %%) | walking at max_steps | outlives %s / outlived / tied | sign test p |" % ref[0])
        print("|---|---|---|---|---|")
        for n, p, d in reports:
            ms = d["mfpt_steps"]
            walk = d["fall_classes"]["walking"]
            cell = "-" if d is ref[2] else "%d / %d / %d" % paired(d, ref[2], p)
            pv = "-" if d is ref[2] else "%.2g" % sign_test(*paired(d, ref[2], p)[:2])
            print("| %s | %.2f [%.2f, %.2f] | %d / %d (%.2f) | %s | %s |" % (
                n, ms["estimate"], ms["ci95"][0], ms["ci95"][1], walk, len(d["records"]), walk / len(d["records"]),
                cell, pv))
    if basin:
        print()
        print("| policy | basin stability (walking, 95 % Wilson) | cells |")
        print("|---|---|---|")
        for n, p in named(basin, "MAP.json"):
            doc = rp.load_document(p, rp.MAP_FORMAT, rp.MAP_VERSIONS, "a sampled survival map")
            w = rp.need(doc, "basin_stability.walking", p, dict)
            print("| %s | %.3f [%.3f, %.3f] | %d / %d |" % (n, w["fraction"], w["ci95"][0], w["ci95"][1], w["count"],
                                                      doc["basin_stability"]["n"]))


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    cmds = {"set": cmd_set, "take": cmd_take, "best": cmd_best, "summary": cmd_summary}
    if not argv or argv[0] not in cmds:
        print(__doc__, file=sys.stderr)
        return 2
    cmds[argv[0]](argv[1:])
    return 0


if __name__ == "__main__":
    sys.exit(rp.main_guard(main))
