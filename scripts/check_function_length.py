#!/usr/bin/env python3
"""Functions (and lambdas) longer than a limit in the C++ sources of some folders.

A function's length runs from the line of its parameter list to its closing brace. Comments,
string literals and preprocessor lines are ignored when finding functions; control blocks (if,
for, while, switch, catch) are not functions.

  scripts/check_function_length.py [--max 80] [--report-only DIR ...] DIR ...

Prints every function over the limit as PATH:LINE: NAME: N lines. The exit status is 1 if one
lies in a DIR not named by --report-only (those are reported only), else 0.
"""

import argparse
import os
import re
import sys

CONTROL = {"if", "for", "while", "switch", "catch", "constexpr"}
TAIL = re.compile(r"\)\s*(?:(?:const|noexcept|override|final|mutable)\b\s*)*(?:->\s*[\w:<>,\s*&]+?)?\s*$")
IDENT = re.compile(r"([A-Za-z_~][\w:~]*|operator\s*\(\s*\)|operator\s*[^\s(]+)\s*$")


def strip(text):
    """The text with comments, string and character literals and preprocessor lines blanked
    (newlines kept, so that offsets keep their line numbers)."""
    out = []
    i, n = 0, len(text)
    line_start = True
    while i < n:
        c = text[i]
        if line_start and c == "#":
            j = i
            while j < n and text[j] != "\n":  # a directive, with its continuation lines
                if text[j] == "\\" and j + 1 < n and text[j + 1] == "\n":
                    j += 1
                    out.append(" ")
                    out.append("\n")
                    j += 1
                    continue
                out.append(" ")
                j += 1
            i = j
            continue
        if c == "/" and text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
            continue
        if c == "/" and text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
            continue
        if c == "R" and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if m:
                end = text.find(")" + m.group(1) + '"', i)
                end = n if end < 0 else end + len(m.group(1)) + 2
                out.append('""' + re.sub(r"[^\n]", " ", text[i + 2:end]))
                i = end
                continue
        if c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(c + re.sub(r"[^\n]", " ", text[i + 1:j]) + c)
            i = j + 1
            continue
        out.append(c)
        line_start = c == "\n" or (line_start and c in " \t")
        i += 1
    return "".join(out)


def matching_open(text, close):
    """Index of the '(' or '{' matching the ')' or '}' at `close`."""
    pair = {")": "(", "}": "{"}[text[close]]
    depth = 0
    for i in range(close, -1, -1):
        if text[i] == text[close]:
            depth += 1
        elif text[i] == pair:
            depth -= 1
            if depth == 0:
                return i
    return -1


def classify(text, brace):
    """(name, start) of the function or lambda whose body opens at `brace`, else None."""
    before = text[:brace].rstrip()
    if before.endswith("]"):  # [&] { ... }
        return ("lambda", before.rfind("["))
    m = TAIL.search(before)
    if m:
        close = m.start()
    elif before.endswith("}"):  # perhaps a constructor's last initialiser: ": a_(x), b_{y} {"
        close = len(before) - 1
    else:
        return None
    while True:
        open_ = matching_open(text, close)
        if open_ < 0:
            return None
        head = text[:open_].rstrip()
        if text[close] == ")" and head.endswith("]"):  # [&](size_t a) { ... }
            return ("lambda", head.rfind("["))
        ident = IDENT.search(head)
        if not ident or ident.group(1) in CONTROL:
            return None
        prefix = text[:ident.start()].rstrip()
        # a constructor's initialiser list: go on to the element before, then the parameters
        if prefix.endswith(",") or (prefix.endswith(":") and not prefix.endswith("::")):
            rest = prefix[:-1].rstrip()
            if rest.endswith((")", "}")):
                close = len(rest) - 1
                continue
        if text[close] == "}":  # a braced initialiser, not a parameter list
            return None
        return (ident.group(1), ident.start())


def functions(path):
    """(line, name, length) of every function and lambda in the file."""
    with open(path, encoding="utf-8") as f:
        text = strip(f.read())
    line_at = []
    ln = 1
    for ch in text:
        line_at.append(ln)
        if ch == "\n":
            ln += 1
    stack, found = [], []
    for i, ch in enumerate(text):
        if ch == "{":
            stack.append((classify(text, i), i))
        elif ch == "}" and stack:
            kind, _ = stack.pop()
            if kind:
                first = line_at[kind[1]]
                found.append((first, kind[0], line_at[i] - first + 1))
    return found


def sources(folder):
    for root, _, files in os.walk(folder):
        for name in sorted(files):
            if name.endswith((".cpp", ".h", ".hpp", ".cc")):
                yield os.path.join(root, name)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dirs", nargs="+", help="folders whose functions must stay within the limit")
    ap.add_argument("--max", type=int, default=80, help="longest allowed function in lines (default 80)")
    ap.add_argument("--report-only", nargs="*", default=[], metavar="DIR",
                    help="folders whose long functions are reported but do not fail the check")
    args = ap.parse_args(argv)
    failed = False
    for folder in args.dirs + args.report_only:
        strict = folder in args.dirs
        for path in sorted(sources(folder)):
            for line, name, length in sorted(functions(path)):
                if length > args.max:
                    print("%s:%d: %s: %d lines%s" % (path, line, name, length, "" if strict else " (reported only)"))
                    failed = failed or strict
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
