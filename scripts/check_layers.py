#!/usr/bin/env python3
"""The layer check: every #include and every library link obeys the layer table.

The table lives in docs/architecture.md, between the markers <!-- layers --> and
<!-- /layers -->, one row per folder, lowest first:

  | folder | holds | may use |
  |---|---|---|
  | `core/io` | ... | — |
  | `core/model` | ... | `core/io` |

A folder may use only folders listed above it (so no arrow can run from a lower layer to a
higher one) and, of those, only the ones its row names. The check fails when
  - a source file includes a header of a folder its folder may not use;
  - a C++ file under core/ or sweep/ lies outside the table's folders;
  - a row names a folder below itself or not in the table (an upward or unknown arrow);
  - the CMake layer libraries (reinit_layer(TARGET FOLDER USES ...) in CMakeLists.txt) link,
    directly or through each other, a set of layers other than the table's "may use".

  scripts/check_layers.py [--root DIR] [--stats]

--stats prints, per folder, its files and the include arrows within it and out of it, and the
longest chain of includes among the files of core/ and sweep/.
"""

import argparse
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
ROW = re.compile(r"^\|\s*`([^`]+)`\s*\|(.*)\|(.*)\|\s*$")
LAYER_CALL = re.compile(r"reinit_layer\(\s*(\w+)\s+(\S+)((?:[^()]|\([^()]*\))*)\)", re.S)
SOURCES = (".h", ".cpp", ".hpp", ".cc")
# generated at build time (CMakeLists.txt): a header's folder is where it is generated
GENERATED = {"core/engine/version.h"}


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def parse_table(doc_path):
    text = read(doc_path)
    m = re.search(r"<!-- layers -->(.*?)<!-- /layers -->", text, re.S)
    if not m:
        raise SystemExit(f"{doc_path}: no <!-- layers --> ... <!-- /layers --> table")
    rows = []
    for line in m.group(1).splitlines():
        r = ROW.match(line.strip())
        if not r:
            continue
        uses = re.findall(r"`([^`]+)`", r.group(3))
        rows.append((r.group(1), uses))
    if not rows:
        raise SystemExit(f"{doc_path}: the layer table has no rows")
    return rows


def check_table(rows):
    errors, seen = [], []
    for folder, uses in rows:
        for u in uses:
            if u not in seen:
                where = "below it" if u in [f for f, _ in rows] else "not in the table"
                errors.append(f"table: {folder} may use {u}, which is {where}")
        seen.append(folder)
    return errors


def source_files(root, folder):
    base = os.path.join(root, folder)
    for name in sorted(os.listdir(base)) if os.path.isdir(base) else []:
        if name.endswith(SOURCES) and os.path.isfile(os.path.join(base, name)):
            yield f"{folder}/{name}"


def folder_of(include, folders):
    if include in GENERATED:
        return os.path.dirname(include)
    d = os.path.dirname(include)
    return d if d in folders else None


def check_includes(root, rows):
    folders = {f for f, _ in rows}
    allowed = {f: set(u) for f, u in rows}
    errors, arrows = [], []
    for folder, _ in rows:
        for path in source_files(root, folder):
            text = read(os.path.join(root, path))
            for inc in INCLUDE.findall(text):
                target = folder_of(inc, folders)
                if target is None:
                    if inc.split("/")[0] in ("core", "sweep", "optimizer", "cli", "python") and inc not in GENERATED:
                        errors.append(f"{path}: includes {inc}, which is in no folder of the table")
                    continue
                arrows.append((path, inc, folder, target))
                if target != folder and target not in allowed[folder]:
                    errors.append(f"{path}: includes {inc} ({target}), which {folder} may not use")
    return errors, arrows


def check_stray(root, folders):
    """C++ files of core/ and sweep/ outside the table's folders."""
    errors = []
    for top in ("core", "sweep"):
        for dirpath, _, files in os.walk(os.path.join(root, top)):
            rel = os.path.relpath(dirpath, root).replace(os.sep, "/")
            for name in files:
                if name.endswith(SOURCES) and rel not in folders:
                    errors.append(f"{rel}/{name}: not in a folder of the layer table")
    return errors


def check_cmake(root, rows):
    text = read(os.path.join(root, "CMakeLists.txt"))
    text = re.sub(r"#[^\n]*", "", text)
    target_of, uses_of = {}, {}
    for m in LAYER_CALL.finditer(text):
        if m.group(1) == "target":  # the function's own definition
            continue
        args = m.group(3).split()
        uses = []
        if "USES" in args:
            i = args.index("USES") + 1
            while i < len(args) and args[i] != "EXTERNAL":
                uses.append(args[i])
                i += 1
        target_of[m.group(2)] = m.group(1)
        uses_of[m.group(1)] = uses
    folder_of_target = {t: f for f, t in target_of.items()}
    errors = []

    def reach(t, stack=()):
        out = set()
        for u in uses_of.get(t, []):
            if u not in folder_of_target:
                errors.append(f"CMakeLists.txt: {t} uses {u}, which is no layer library")
                continue
            if u in stack:
                continue
            out.add(folder_of_target[u])
            out |= reach(u, stack + (t,))
        return out

    for folder, uses in rows:
        if folder in ("cli", "python", "tests", "bench"):  # executables and the extension, not layer libraries
            continue
        t = target_of.get(folder)
        if t is None:
            errors.append(f"CMakeLists.txt: no reinit_layer(... {folder} ...) for the table's {folder}")
            continue
        linked = reach(t)
        if linked != set(uses):
            extra, missing = sorted(linked - set(uses)), sorted(set(uses) - linked)
            errors.append(f"CMakeLists.txt: {t} ({folder}) links {sorted(linked)}; the table says {sorted(uses)}"
                          + (f" (extra {extra})" if extra else "") + (f" (missing {missing})" if missing else ""))
    for folder in target_of:
        if folder not in {f for f, _ in rows}:
            errors.append(f"CMakeLists.txt: layer library for {folder}, which is not in the table")
    return errors


def longest_chain(arrows, files):
    graph = {f: set() for f in files}
    for path, inc, _, _ in arrows:
        if path in graph and inc in graph and inc != path:
            graph[path].add(inc)
    memo = {}

    def depth(f, stack=frozenset()):
        if f in memo:
            return memo[f]
        if f in stack:
            return 0
        d = 1 + max((depth(g, stack | {f}) for g in graph[f]), default=0)
        memo[f] = d
        return d

    return max((depth(f) for f in files), default=0)


def print_stats(root, rows, arrows):
    print(f"{'folder':18} {'files':>5} {'arrows within':>13} {'out':>5} {'upward':>6}")
    index = {f: i for i, (f, _) in enumerate(rows)}
    for folder, _ in rows:
        files = list(source_files(root, folder))
        within = sum(1 for a in arrows if a[2] == folder and a[3] == folder)
        out = sum(1 for a in arrows if a[2] == folder and a[3] != folder)
        up = sum(1 for a in arrows if a[2] == folder and index[a[3]] > index[folder])
        print(f"{folder:18} {len(files):5} {within:13} {out:5} {up:6}")
    for top in ("core", "sweep"):
        files = [p for f, _ in rows if f.startswith(top + "/") for p in source_files(root, f)]
        print(f"{top}/: longest include chain {longest_chain(arrows, files)} files")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    ap.add_argument("--stats", action="store_true")
    a = ap.parse_args(argv)
    rows = parse_table(os.path.join(a.root, "docs", "architecture.md"))
    errors = check_table(rows)
    inc_errors, arrows = check_includes(a.root, rows)
    errors += inc_errors + check_stray(a.root, {f for f, _ in rows}) + check_cmake(a.root, rows)
    if a.stats:
        print_stats(a.root, rows, arrows)
    for e in errors:
        print(e)
    print(f"layers: {len(rows)} folders, {len(arrows)} include arrows, {len(errors)} violations")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
