#!/usr/bin/env python3
"""The dependency picture of docs/architecture.md, made from the build.

Configures the project in a scratch directory with `cmake --graphviz` (configure only, no
build), keeps the project's own targets (the layer libraries, the commands' library and the
Python extension) and
the links between them, and writes them as docs/figures/architecture.dot, one node per folder
(its library target beside it), grouped into core/ and sweep/. With Graphviz's `dot`
installed it renders docs/figures/architecture.svg from it.

  scripts/architecture_graph.py            write the .dot (and the .svg)
  scripts/architecture_graph.py --check    exit 1 if the committed .dot is not what the
                                           build gives now (the test architecture_graph)
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, ".."))
DOT_PATH = os.path.join(ROOT, "docs", "figures", "architecture.dot")
NODE = re.compile(r'^\s*"(node\d+)" \[ label = "([^"]+)"')
EDGE = re.compile(r'^\s*"(node\d+)" -> "(node\d+)"')
LAYER = re.compile(r"reinit_layer\(\s*(\w+)\s+(\S+)")


def folders_of_targets():
    text = re.sub(r"#[^\n]*", "", open(os.path.join(ROOT, "CMakeLists.txt"), encoding="utf-8").read())
    out = {t: f for t, f in LAYER.findall(text) if t != "target"}
    out["reinit_cli"] = "cli"         # the commands (the reinit executable is cli/main.cpp on it)
    out["reinit_python"] = "python"   # the Python package's extension, reinit._core
    return out


def graphviz_edges():
    folders = folders_of_targets()
    with tempfile.TemporaryDirectory() as tmp:
        dot = os.path.join(tmp, "g.dot")
        subprocess.run(["cmake", "-S", ROOT, "-B", os.path.join(tmp, "build"), "-G", "Ninja",
                        "-DREINIT_BUILD_TESTS=OFF", "-DREINIT_BUILD_BENCH=OFF", f"--graphviz={dot}"],
                       check=True, stdout=subprocess.DEVNULL)
        names, edges = {}, set()
        for line in open(dot, encoding="utf-8"):
            m = NODE.match(line)
            if m:
                names[m.group(1)] = m.group(2)
                continue
            m = EDGE.match(line)
            if m:
                edges.add((m.group(1), m.group(2)))
    own = {n: names[n] for n in names if names[n] in folders}
    links = sorted({(own[a], own[b]) for a, b in edges if a in own and b in own})
    return folders, links


def render(folders, links):
    used = sorted({t for e in links for t in e} | set(folders))
    lines = ["// made by scripts/architecture_graph.py from `cmake --graphviz`; do not edit",
             'digraph "reinit layers" {', "  rankdir = BT;",
             '  node [shape = box, fontname = "Helvetica", fontsize = 11];']
    for group in ("core", "sweep"):
        lines.append(f'  subgraph "cluster_{group}" {{')
        lines.append(f'    label = "{group}/"; style = rounded; color = gray50;')
        for t in used:
            if folders[t].startswith(group + "/"):
                lines.append(f'    "{t}" [label = "{folders[t]}\\n({t})"];')
        lines.append("  }")
    for t in used:
        if "/" not in folders[t]:
            lines.append(f'  "{t}" [label = "{folders[t]}/\\n({t})"];')
    for a, b in links:
        lines.append(f'  "{a}" -> "{b}";')
    lines.append("}")
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args(argv)
    text = render(*graphviz_edges())
    if a.check:
        old = open(DOT_PATH, encoding="utf-8").read() if os.path.exists(DOT_PATH) else ""
        if old != text:
            print(f"{DOT_PATH} is not what the build gives: rerun scripts/architecture_graph.py")
            return 1
        print("architecture graph: current")
        return 0
    with open(DOT_PATH + ".tmp", "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(DOT_PATH + ".tmp", DOT_PATH)
    print(DOT_PATH)
    if shutil.which("dot"):
        svg = os.path.splitext(DOT_PATH)[0] + ".svg"
        subprocess.run(["dot", "-Tsvg", DOT_PATH, "-o", svg + ".tmp"], check=True)
        os.replace(svg + ".tmp", svg)
        print(svg)
    else:
        print("architecture graph: no `dot` (Debian's graphviz): the .svg was not redrawn", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
