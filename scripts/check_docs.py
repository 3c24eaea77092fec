#!/usr/bin/env python3
"""Check the numbers the docs quote against the commands that make them.

    python3 scripts/check_docs.py --binary build/release/reinit          # the default set
    python3 scripts/check_docs.py --binary build/release/reinit --all    # and the slow claims
    python3 scripts/check_docs.py --list                                 # every claim, nothing run

Every numeric claim in docs/*.md and README.md that a command reproduces carries a marker, an
HTML comment (invisible in rendered Markdown) right after the claim:

    walks at 0.824 m/s <!-- check: id=speed cmd=@steady json=result.mean_speed expect=0.824 -->

The checker reruns each command once (claims naming the same command share one run), takes the
value from its output, compares it with `expect`, prints every claim that disagrees (file:line,
expected, got, command) and exits 1 if any does (2 on a bad marker, a failing command counts as a
disagreement of each of its claims).

Markers
-------
A marker is `<!-- check: KEY=VALUE ... -->` or `<!-- check-cmd: KEY=VALUE ... -->`; the body is
split as a shell line (shlex: double-quote values with spaces, single quotes inside them are
literal). It may span lines.

`check-cmd` names a command that claims refer to as `cmd=@ID`:

    <!-- check-cmd: id=steady cmd="reinit simulate configs/steady_walking.json -o {out}" -->

  id=ID        unique over all the docs;
  cmd="..."    a bash command run from the repository root; `reinit` as a word at the start of
               the command or after `;`, `&&`, `||`, `|`, `(` (and `{reinit}` anywhere) is
               replaced by the binary (`--binary`); `{out}` is a file `out.json` in a scratch
               directory of its own, `{dir}` that directory; `{python}` is the running Python;
  set=all      the command is slow: its claims run only with `--all` (default `set=default`);
  rc=N         the exit code the command must give (default 0; `rc=any`: not checked).

`check` is one claim:

  id=ID        unique over all the docs (reported, selectable with `--only`);
  cmd=...      `@ID` of a check-cmd, or a command as for check-cmd (then `set=`, `rc=` here);
  the value, exactly one of:
    json=PATH    a path into the JSON output file: `a.b[3].c`, `[-1]` for the last item; the
                 file is `{out}` or `file=NAME` in `{dir}`;
    stdout=RE, stderr=RE   a Python regex searched in that stream; the value is group 1 (all
                 groups as a list when there are several);
    py=EXPR      a Python expression over `j` (the JSON of `{out}` or of `file=NAME`),
                 `stdout`, `stderr`, `load(NAME)` (another JSON file of `{dir}`),
                 `exists(NAME)`, `text(NAME)`, `get(obj, PATH)` and the helpers of this file:
                 `cells(map)` (a survival map's cells as dicts), `select(map, AXIS=V)`,
                 `walk_limit(map, AXIS_PATH, AXIS=V)` (the largest value up to which every
                 selected cell walks), `first_fall`, `walking_values`, `count`,
                 `point(curve, AXIS=V)` (a critical curve's result), `median`, and for mfpt
                 reports and sampled maps `paired`, `sign_test`, `mfpt_row`, `basin_row` (AXIS:
                 the axis path with `.` and `[]` as `_`, e.g. `phi_c_schedule_values_0`);
  expect=V     a number, `true`/`false`/`null`, a JSON list (of numbers, strings, bools, null
               and lists: `"[[-0.4, 0.05, \\"fell_forward\\"]]"`), or a string;
               `expect=table`: the Markdown table right after the marker, compared row by row
               with the rows `py` returns (header and separator rows skipped; each cell's
               numbers compared as numbers, a cell of no number as a string, a got cell None
               not compared);
  tol=X        absolute tolerance for numbers; rtol=X relative (either may be given, a value
               passes when within either). Without either, a number passes when it equals
               `expect` to the digits `expect` is written with (0.824 takes 0.8235 to 0.8245;
               77 takes 77 exactly, 1.652e4 takes 16515 to 16525); tol=0 asks for equality.
  text=skip    do not require `expect`'s numbers in the text before the marker. By default each
               number of `expect` (not for a table) must appear in the marker's line or the
               four lines before it, so that marker and prose cannot drift apart.

A marker sharing its line with text is inline HTML: CommonMark's inline comment may not hold
`--`, and in a table row `|` would split the cell; the checker refuses both there (put the command
in a `check-cmd` on a line of its own, outside tables and paragraphs, and refer to it). A
marker on a line of its own is an HTML block: give it a blank line before and after (or put it
next to another such marker), so that it does not cut a paragraph, list or table in two.

Cost: the default set is every command without `set=all`; it is meant to stay under about 5
minutes on the project's 2-core machine (CI runs it; 2 min 42 s for 243 claims when first
measured, the machine shared). Commands of tens of minutes (the calibration, the policy study,
the benchmarks) carry `set=all`.

Timings (wall times, rates) are never checked: leave them unmarked, stated as ratios measured in
one run or with the machine and its load ("on this machine, idle"; "not checked").

`python3 scripts/check_docs.py set IN.json OUT.json PATH=JSON ...` writes IN with those fields
set (dotted paths, `[i]` for list items), for claims about a shipped config with a field
changed: cmd="{python} scripts/check_docs.py set configs/x.json {dir}/c.json horizon=10 &&
reinit sweep {dir}/c.json -o {out}".

Options: --binary PATH (default build/release/reinit), --all, --only REGEX (claim or command
ids), --list, --keep DIR (keep every command's outputs in DIR/<command id>), --reuse (with
--keep: take the outputs a previous run left there instead of running the command again; a
development aid, the real check runs every command).
"""

import argparse
import glob
import hashlib
import json
import math
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
from decimal import Decimal, InvalidOperation

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MARKER = re.compile(r"<!--\s*(check|check-cmd):(.*?)-->", re.S)
NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")
VALUE_KEYS = ("json", "stdout", "stderr", "py")


class MarkerError(Exception):
    pass


# ---------------------------------------------------------------- parsing


class Command:
    def __init__(self, cid, cmd, set_, rc, where):
        self.id, self.cmd, self.set, self.rc, self.where = cid, cmd, set_, rc, where


class Claim:
    def __init__(self, attrs, path, line, end, inline):
        self.attrs, self.path, self.line, self.end, self.inline = attrs, path, line, end, inline
        self.id = attrs.get("id")
        self.command = None  # a Command
        self.table = None    # rows of the table after the marker, for expect=table

    @property
    def where(self):
        return "%s:%d" % (self.path, self.line)


def parse_attrs(body, where):
    try:
        tokens = shlex.split(body)
    except ValueError as e:
        raise MarkerError("%s: cannot split the marker: %s" % (where, e))
    attrs = {}
    for tok in tokens:
        if "=" not in tok:
            raise MarkerError("%s: expected KEY=VALUE, got %r" % (where, tok))
        k, v = tok.split("=", 1)
        if k in attrs:
            raise MarkerError("%s: %s given twice" % (where, k))
        attrs[k] = v
    return attrs


def parse_text(text, path):
    """The (kind, attrs, line, end offset, inline) of every marker in one document's text."""
    out = []
    for m in MARKER.finditer(text):
        line = text.count("\n", 0, m.start()) + 1
        where = "%s:%d" % (path, line)
        start_of_line = text.rfind("\n", 0, m.start()) + 1
        end_of_line = text.find("\n", m.end())
        end_of_line = len(text) if end_of_line < 0 else end_of_line
        before = text[start_of_line:m.start()]
        after = text[m.end():end_of_line]
        inline = bool(before.strip() or after.strip())
        body = m.group(2)
        if inline:
            if "--" in body:
                raise MarkerError("%s: an inline marker may not hold '--' (CommonMark); use a "
                                  "check-cmd on a line of its own" % where)
            if before.lstrip().startswith("|") and "|" in body:
                raise MarkerError("%s: a marker in a table row may not hold '|'" % where)
        out.append((m.group(1), parse_attrs(body, where), line, m.end(), inline))
    return out


def table_after(text, offset):
    """The rows (lists of cell strings) of the Markdown table that starts after offset."""
    rest = text[offset:].split("\n")
    rows = []
    started = False
    for ln in rest[1:] if not rest[0].strip() else rest:
        s = ln.strip()
        if not s.startswith("|"):
            if started or s:
                break
            continue
        started = True
        cells = [c.strip() for c in s.strip("|").split("|")]
        if all(re.fullmatch(r":?-{3,}:?", c) for c in cells):
            rows = []  # the separator: what came before it was the header
            continue
        rows.append(cells)
    return rows


def doc_files(root):
    files = sorted(glob.glob(os.path.join(root, "docs", "*.md")))
    readme = os.path.join(root, "README.md")
    return ([readme] if os.path.exists(readme) else []) + files


def load_claims(root, files=None):
    """(claims, commands): every claim of `files` (default: every doc) with its command resolved,
    the commands taken from every doc; MarkerError on a bad marker."""
    commands, claims, texts = {}, [], {}
    chosen = None if files is None else {os.path.abspath(f) for f in files}
    every = doc_files(root)
    every += [f for f in sorted(chosen or ()) if f not in every]
    for f in every:
        rel = os.path.relpath(f, root)
        with open(f, encoding="utf-8") as fh:
            text = fh.read()
        texts[rel] = text
        for kind, attrs, line, end, inline in parse_text(text, rel):
            where = "%s:%d" % (rel, line)
            if "id" not in attrs:
                raise MarkerError("%s: a marker needs id=" % where)
            if kind == "check-cmd":
                unknown = set(attrs) - {"id", "cmd", "set", "rc"}
                if unknown or "cmd" not in attrs:
                    raise MarkerError("%s: check-cmd takes id, cmd, set, rc (got %s)"
                                      % (where, ", ".join(sorted(attrs))))
                if attrs["id"] in commands:
                    raise MarkerError("%s: command id %s already defined at %s"
                                      % (where, attrs["id"], commands[attrs["id"]].where))
                commands[attrs["id"]] = make_command(attrs, where)
            elif chosen is None or os.path.abspath(f) in chosen:
                c = Claim(attrs, rel, line, end, inline)
                c.text = text
                claims.append(c)
    seen = {}
    anonymous = {}
    for c in claims:
        a = c.attrs
        unknown = set(a) - {"id", "cmd", "set", "rc", "file", "expect", "tol", "rtol", "text"} \
            - set(VALUE_KEYS)
        if unknown:
            raise MarkerError("%s: unknown key(s) %s" % (c.where, ", ".join(sorted(unknown))))
        if c.id in seen:
            raise MarkerError("%s: claim id %s already used at %s" % (c.where, c.id, seen[c.id]))
        seen[c.id] = c.where
        keys = [k for k in VALUE_KEYS if k in a]
        if len(keys) != 1:
            raise MarkerError("%s: give exactly one of %s" % (c.where, ", ".join(VALUE_KEYS)))
        if "expect" not in a or "cmd" not in a:
            raise MarkerError("%s: a claim needs cmd= and expect=" % c.where)
        if a["cmd"].startswith("@"):
            if a["cmd"][1:] not in commands:
                raise MarkerError("%s: no check-cmd with id %s" % (c.where, a["cmd"][1:]))
            if "set" in a or "rc" in a:
                raise MarkerError("%s: set= and rc= belong to the check-cmd" % c.where)
            c.command = commands[a["cmd"][1:]]
        else:
            cmd = a["cmd"]
            if cmd not in anonymous:
                h = hashlib.sha1(cmd.encode()).hexdigest()[:10]
                anonymous[cmd] = make_command(dict(a, id="cmd-" + h), c.where)
            elif anonymous[cmd].set != a.get("set", "default") or \
                    str(anonymous[cmd].rc) != a.get("rc", "0"):
                raise MarkerError("%s: the same command with another set= or rc=" % c.where)
            c.command = anonymous[cmd]
        for k in ("tol", "rtol"):
            if k in a:
                try:
                    float(a[k])
                except ValueError:
                    raise MarkerError("%s: %s=%s is not a number" % (c.where, k, a[k]))
        if a.get("text", "check") not in ("check", "skip"):
            raise MarkerError("%s: text= takes skip" % c.where)
        if a["expect"] == "table":
            if "py" not in a:
                raise MarkerError("%s: expect=table needs py=" % c.where)
            c.table = table_after(c.text, c.end)
            if not c.table:
                raise MarkerError("%s: expect=table but no table follows the marker" % c.where)
        else:
            try:
                parse_written(a["expect"])
            except ValueError:
                raise MarkerError("%s: expect=%s is not a JSON list" % (c.where, a["expect"]))
            if a.get("text") != "skip":
                missing = numbers_missing(a["expect"], c.text, c.end)
                if missing:
                    raise MarkerError("%s: %s of expect not in the text before the marker"
                                      % (c.where, ", ".join(missing)))
    return claims, commands


def make_command(attrs, where):
    set_ = attrs.get("set", "default")
    if set_ not in ("default", "all"):
        raise MarkerError("%s: set= takes default or all" % where)
    rc = attrs.get("rc", "0")
    if rc != "any":
        try:
            rc = int(rc)
        except ValueError:
            raise MarkerError("%s: rc= takes an integer or any" % where)
    return Command(attrs["id"], attrs["cmd"], set_, rc, where)


def numbers_missing(expect, text, end):
    """The numbers written in expect that the marker's line and the 4 before it do not show."""
    line_end = text.find("\n", end)
    lines = text[:len(text) if line_end < 0 else line_end].split("\n")
    window = "\n".join(lines[-5:])
    window = MARKER.sub(" ", window)
    window = re.sub(r"(?<=\d) (?=\d{3}\b)", "", window)  # 16 261 -> 16261
    shown = set()
    for s in NUMBER.findall(window):
        shown |= {s, s.lstrip("+-")}
    return [n for n in NUMBER.findall(expect) if n.lstrip("+-") not in shown]


# ---------------------------------------------------------------- comparison


def digits_tolerance(text):
    """Half a unit of the last digit written: 0.824 -> 5e-4, 77 -> 0.5, 1.652e4 -> 5."""
    try:
        exp = Decimal(text.strip()).as_tuple().exponent
    except InvalidOperation:
        return 0.0
    return 0.5 * 10.0 ** exp


def number_ok(exp_text, got, tol, rtol):
    if isinstance(got, bool) or got is None:
        return False
    try:
        g = float(got)
    except (TypeError, ValueError):
        return False
    e = float(exp_text)
    if not math.isfinite(g):
        return False
    if tol is None and rtol is None:
        return abs(g - e) <= digits_tolerance(exp_text) * (1 + 1e-9)
    ok = False
    if tol is not None:
        ok = ok or abs(g - e) <= tol
    if rtol is not None:
        ok = ok or abs(g - e) <= rtol * abs(e)
    return ok


class Num(str):
    """A number of expect= as written (its text sets its tolerance)."""


def parse_written(s):
    """expect= with its numbers kept as Num (lists may nest and hold strings, bools, null)."""
    low = s.strip().lower()
    if low in ("true", "false"):
        return low == "true"
    if low in ("null", "none"):
        return None
    if s.strip().startswith("["):
        return json.loads(s, parse_float=Num, parse_int=Num)
    if NUMBER.fullmatch(s.strip()):
        return Num(s.strip())
    return s


def plain(got):
    """got with tuples and sets as lists (sets sorted)."""
    if isinstance(got, (set, frozenset)):
        return [plain(x) for x in sorted(got)]
    if isinstance(got, (list, tuple)):
        return [plain(x) for x in got]
    return got


def agree(exp, got, tol, rtol):
    if isinstance(exp, Num):
        return number_ok(exp, got, tol, rtol)
    if isinstance(exp, list):
        return isinstance(got, list) and len(got) == len(exp) and \
            all(agree(e, g, tol, rtol) for e, g in zip(exp, got))
    if isinstance(exp, bool) or exp is None:
        return got is exp
    return str(got) == exp


def compare(expect_text, got, tol=None, rtol=None):
    """True when got agrees with the claim's expect= text: numbers to the digits written (or
    within tol/rtol), lists item by item (nested too), strings, true/false/null exactly."""
    return agree(parse_written(expect_text), plain(got), tol, rtol)


def compare_table(doc_rows, got_rows, tol=None, rtol=None):
    """The differences [(row, column, doc cell, got cell)] between a doc table and got rows."""
    diffs = []
    if len(doc_rows) != len(got_rows):
        diffs.append((None, None, "%d rows" % len(doc_rows), "%d rows" % len(got_rows)))
    for i, (drow, grow) in enumerate(zip(doc_rows, got_rows)):
        if len(drow) != len(grow):
            diffs.append((i, None, "%d cells" % len(drow), "%d cells" % len(grow)))
            continue
        for k, (dc, gc) in enumerate(zip(drow, grow)):
            if gc is None:
                continue
            nums = NUMBER.findall(dc)
            gl = [gc] if isinstance(gc, (int, float)) and not isinstance(gc, bool) else gc
            if isinstance(gc, str):
                ok = dc == gc
            elif nums and isinstance(gl, (list, tuple)):
                ok = len(nums) == len(gl) and all(number_ok(t, g, tol, rtol)
                                                  for t, g in zip(nums, gl))
            else:
                ok = False
            if not ok:
                diffs.append((i, k, dc, gc))
    return diffs


# ---------------------------------------------------------------- value extraction


def get(obj, path):
    """obj at a path such as a.b[3].c or [-1] (KeyError/IndexError if absent)."""
    for key, idx in re.findall(r"([^.\[\]]+)|\[(-?\d+)\]", path):
        obj = obj[int(idx)] if idx else obj[key]
    return obj


def cells(m):
    """A survival map's cells as dicts: each axis path -> value, and each results column."""
    res = m["results"]
    n = m["cells"]
    axes = m["axes"]
    shape = m["shape"]
    out = []
    for i in range(n):
        c = {"cell": i}
        if len(shape) == 1 and len(axes) > 1 or "sample" in m:
            for a in axes:
                c[a["path"]] = a["values"][i]
        else:
            # an axis group's paths share one dimension (the map's axes carry "group")
            dims, groups = [], {}
            for a in axes:
                g = a.get("group")
                if g is None or g not in groups:
                    if g is not None:
                        groups[g] = len(set(dims))
                    dims.append(len(set(dims)))
                else:
                    dims.append(groups[g])
            coord, rem = [0] * len(shape), i
            for d in reversed(range(len(shape))):
                coord[d] = rem % shape[d]
                rem //= shape[d]
            for a, d in zip(axes, dims):
                c[a["path"]] = a["values"][coord[d]]
        for k, col in res.items():
            if isinstance(col, list) and len(col) == n:
                c[k] = col[i]
        out.append(c)
    return out


def select(m, **where):
    """The cells whose axis values equal those given (keys: the axis path with . and [] as _)."""
    def key(p):
        return re.sub(r"[.\[\]]+", "_", p).strip("_")
    cs = cells(m)
    names = {key(a["path"]): a["path"] for a in m["axes"]}
    out = []
    for c in cs:
        if all(abs(c[names[k]] - v) < 1e-9 for k, v in where.items()):
            out.append(c)
    return out


def walk_limit(m, along, **where):
    """The largest value of axis `along` up to which every selected cell walks (None if the
    smallest does not)."""
    cs = sorted(select(m, **where), key=lambda c: c[along])
    best = None
    for c in cs:
        if c["outcome"] != "walking":
            break
        best = c[along]
    return best


def first_fall(m, along, **where):
    """The smallest value of axis `along` whose selected cell does not walk."""
    for c in sorted(select(m, **where), key=lambda c: c[along]):
        if c["outcome"] != "walking":
            return c[along]
    return None


def walking_values(m, along, **where):
    """The values of axis `along` whose selected cells walk."""
    return [c[along] for c in sorted(select(m, **where), key=lambda c: c[along])
            if c["outcome"] == "walking"]


def count(m, outcome="walking", **where):
    return sum(1 for c in select(m, **where) if c["outcome"] == outcome)


def point(curve, **where):
    """The result of a critical curve at the other axes' values given (keys as for select)."""
    def key(p):
        return re.sub(r"[.\[\]]+", "_", p).strip("_")
    for r in curve["results"]:
        if all(abs(r[p] - where[key(p)]) < 1e-9 for p in r if key(p) in where):
            return r
    raise KeyError("no point at %s" % where)


def sign_test(a, b):
    """Two-sided exact binomial p-value of a successes in a + b untied pairs at 1/2."""
    n = a + b
    if n == 0:
        return 1.0
    p = sum(math.comb(n, i) for i in range(min(a, b) + 1)) / 2.0 ** n
    return min(1.0, 2 * p)


def paired(doc, ref):
    """[longer, shorter, same]: realisations of mfpt report doc that walk more / fewer / as many
    steps as in ref."""
    ra, rb = doc["records"], ref["records"]
    longer = sum(1 for x, y in zip(ra, rb) if x["steps"] > y["steps"])
    shorter = sum(1 for x, y in zip(ra, rb) if x["steps"] < y["steps"])
    return [longer, shorter, len(ra) - longer - shorter]


def mfpt_row(doc, ref=None):
    """A policy table row of mfpt report doc: name (not compared), [MFPT, ci lo, ci hi],
    [walking, realisations, fraction], paired counts against ref and the sign test's p (None
    when doc is ref or no ref)."""
    ms = doc["mfpt_steps"]
    walk, n = doc["fall_classes"]["walking"], len(doc["records"])
    row = [None, [ms["estimate"]] + list(ms["ci95"]), [walk, n, walk / n]]
    if ref is None or ref is doc:
        return row + [None, None]
    pr = paired(doc, ref)
    return row + [pr, sign_test(pr[0], pr[1])]


def basin_row(m):
    """A basin table row of a sampled map: name (not compared), [fraction, ci lo, ci hi],
    [walking, n]."""
    w = m["basin_stability"]["walking"]
    return [None, [w["fraction"]] + list(w["ci95"]), [w["count"], m["basin_stability"]["n"]]]


def median(xs):
    xs = sorted(xs)
    n = len(xs)
    return None if n == 0 else (xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2]))


HELPERS = {"get": get, "cells": cells, "select": select, "walk_limit": walk_limit,
           "first_fall": first_fall, "point": point, "sign_test": sign_test, "paired": paired,
           "mfpt_row": mfpt_row, "basin_row": basin_row, "walking_values": walking_values,
           "count": count,
           "median": median, "math": math, "abs": abs, "min": min, "max": max, "len": len,
           "sum": sum, "round": round, "sorted": sorted, "set": set, "any": any, "all": all,
           "zip": zip, "range": range, "enumerate": enumerate, "list": list, "dict": dict,
           "float": float, "int": int, "str": str, "re": re, "json": json}


class Run:
    """One command's run: exit code, streams, scratch directory, wall time."""

    def __init__(self, rc, stdout, stderr, directory, wall):
        self.rc, self.stdout, self.stderr, self.dir, self.wall = rc, stdout, stderr, directory, wall
        self._json = {}

    def load(self, name="out.json"):
        if name not in self._json:
            with open(os.path.join(self.dir, name), encoding="utf-8") as fh:
                self._json[name] = json.load(fh)
        return self._json[name]


def extract(claim, run):
    a = claim.attrs
    name = a.get("file", "out.json")
    if "json" in a:
        return get(run.load(name), a["json"])
    for stream in ("stdout", "stderr"):
        if stream in a:
            m = re.search(a[stream], getattr(run, stream), re.M)
            if not m:
                raise ValueError("no match of %r in %s" % (a[stream], stream))
            g = m.groups()
            return g[0] if len(g) == 1 else list(g) if g else m.group(0)
    env = dict(HELPERS)
    env.update(stdout=run.stdout, stderr=run.stderr, load=run.load,
               exists=lambda n: os.path.exists(os.path.join(run.dir, n)),
               text=lambda n: open(os.path.join(run.dir, n), encoding="utf-8").read())
    if os.path.exists(os.path.join(run.dir, name)):
        env["j"] = run.load(name)
    return eval(a["py"], env)  # noqa: S307 - the docs are the project's own


# ---------------------------------------------------------------- running


def expand(cmd, binary, directory):
    b = shlex.quote(binary)
    cmd = cmd.replace("{reinit}", b)
    cmd = re.sub(r"(^|;|&&|\|\||\(|\|)(\s*)reinit\b(?=\s)",
                 lambda m: m.group(1) + m.group(2) + b, cmd)
    return (cmd.replace("{out}", shlex.quote(os.path.join(directory, "out.json")))
               .replace("{dir}", shlex.quote(directory))
               .replace("{python}", shlex.quote(sys.executable)))


def run_command(command, binary, directory, reuse):
    stamp = os.path.join(directory, ".run.json")
    if reuse and os.path.exists(stamp):
        with open(stamp) as fh:
            s = json.load(fh)
        if s.get("cmd") == command.cmd:
            return Run(s["rc"], s["stdout"], s["stderr"], directory, s["wall"])
    if os.path.isdir(directory):
        shutil.rmtree(directory)
    os.makedirs(directory)
    full = expand(command.cmd, binary, directory)
    t0 = time.monotonic()
    p = subprocess.run(["bash", "-c", full], cwd=ROOT, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, stdin=subprocess.DEVNULL)
    wall = time.monotonic() - t0
    out = p.stdout.decode("utf-8", "replace")
    err = p.stderr.decode("utf-8", "replace")
    with open(stamp, "w") as fh:
        json.dump({"cmd": command.cmd, "rc": p.returncode, "stdout": out, "stderr": err,
                   "wall": wall}, fh)
    return Run(p.returncode, out, err, directory, wall)


def short(v, n=300):
    s = json.dumps(plain(v), default=repr) if not isinstance(v, str) else v
    return s if len(s) <= n else s[:n] + "..."


def check_claim(claim, run):
    """None when the claim holds, else a description of what was got."""
    cmd = claim.command
    if cmd.rc != "any" and run.rc != cmd.rc:
        tail = run.stderr.strip().splitlines()[-3:]
        return "the command exited %d (expected %s): %s" % (run.rc, cmd.rc, " / ".join(tail))
    try:
        got = extract(claim, run)
    except Exception as e:  # a missing key or file is a disagreement, reported as such
        return "no value: %s: %s" % (type(e).__name__, e)
    tol = float(claim.attrs["tol"]) if "tol" in claim.attrs else None
    rtol = float(claim.attrs["rtol"]) if "rtol" in claim.attrs else None
    if claim.table is not None:
        if not isinstance(got, (list, tuple)):
            return "py gave %s, not a list of rows" % short(got)
        diffs = compare_table(claim.table, got, tol, rtol)
        if not diffs:
            return None
        return "; ".join("row %s col %s: doc %r, got %s" % (r, k, d, short(g, 80))
                         for r, k, d, g in diffs[:12]) + \
            (" (and %d more)" % (len(diffs) - 12) if len(diffs) > 12 else "")
    return None if compare(claim.attrs["expect"], got, tol, rtol) else short(got)


def set_config(argv):
    """`check_docs.py set IN.json OUT.json PATH=JSON ...`: IN with fields set (for commands that
    run a shipped config with a field changed)."""
    if len(argv) < 2:
        print("usage: check_docs.py set IN.json OUT.json PATH=JSON ...", file=sys.stderr)
        return 2
    with open(argv[0], encoding="utf-8") as fh:
        doc = json.load(fh)
    for item in argv[2:]:
        path, _, text = item.partition("=")
        try:
            value = json.loads(text)
        except ValueError:
            value = text
        keys = [int(i) if i else k for k, i in re.findall(r"([^.\[\]]+)|\[(\d+)\]", path)]
        cur = doc
        for k in keys[:-1]:
            if isinstance(k, str) and not isinstance(cur.get(k), (dict, list)):
                cur[k] = {}
            cur = cur[k]
        cur[keys[-1]] = value
    with open(argv[1], "w", encoding="utf-8") as fh:
        json.dump(doc, fh, indent=1)
    return 0


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] == "set":
        return set_config(argv[1:])
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--binary", help="the reinit to check (default: build/release/reinit)")
    ap.add_argument("--all", action="store_true", help="also the slow claims (set=all)")
    ap.add_argument("--only", help="a regex on claim or command ids")
    ap.add_argument("--list", action="store_true", help="list the claims, run nothing")
    ap.add_argument("--keep", help="keep every command's outputs in this directory")
    ap.add_argument("--reuse", action="store_true", help="with --keep: reuse earlier outputs")
    ap.add_argument("--root", default=ROOT, help=argparse.SUPPRESS)
    ap.add_argument("files", nargs="*", help="docs to check (default: README.md, docs/*.md)")
    args = ap.parse_args(argv)

    try:
        claims, _ = load_claims(args.root, [os.path.abspath(f) for f in args.files] or None)
    except MarkerError as e:
        print("check_docs: bad marker: %s" % e, file=sys.stderr)
        return 2
    selected = [c for c in claims if args.all or c.command.set == "default"]
    if args.only:
        r = re.compile(args.only)
        selected = [c for c in selected if r.search(c.id) or r.search(c.command.id)]
    n_default = sum(1 for c in claims if c.command.set == "default")
    if args.list:
        for c in claims:
            print("%-28s %-8s %-22s %s" % (c.where, c.command.set, c.id, c.command.cmd))
        print("%d claims: %d in the default set, %d more with --all"
              % (len(claims), n_default, len(claims) - n_default))
        return 0
    # --binary relative to the working directory; the default relative to the repository
    binary = os.path.abspath(args.binary) if args.binary else \
        os.path.join(args.root, "build", "release", "reinit")
    if not os.access(binary, os.X_OK):
        print("check_docs: no executable at %s (--binary)" % binary, file=sys.stderr)
        return 2
    if args.reuse and not args.keep:
        print("check_docs: --reuse needs --keep DIR", file=sys.stderr)
        return 2

    order = []
    for c in selected:
        if c.command not in order:
            order.append(c.command)
    base = os.path.abspath(args.keep) if args.keep else tempfile.mkdtemp(prefix="check_docs.")
    os.makedirs(base, exist_ok=True)
    failures = []
    t_all = time.monotonic()
    try:
        for cmd in order:
            directory = os.path.join(base, re.sub(r"[^A-Za-z0-9_.-]", "_", cmd.id))
            run = run_command(cmd, binary, directory, args.reuse)
            mine = [c for c in selected if c.command is cmd]
            bad = 0
            for c in mine:
                why = check_claim(c, run)
                if why is not None:
                    bad += 1
                    failures.append((c, why))
            print("check_docs: %-24s %3d claim(s), %d disagree(s), %.1f s"
                  % (cmd.id, len(mine), bad, run.wall), file=sys.stderr, flush=True)
    finally:
        if not args.keep:
            shutil.rmtree(base, ignore_errors=True)
    for c, why in failures:
        print("%s: %s: expected %s, got %s\n    command: %s"
              % (c.where, c.id, "the table" if c.table is not None else c.attrs["expect"],
                 why, c.command.cmd))
    print("check_docs: %d claim(s) from %d command(s) checked in %.0f s, %d disagree(s)%s"
          % (len(selected), len(order), time.monotonic() - t_all, len(failures),
             "" if args.all else " (default set; %d more with --all)" % (len(claims) - n_default)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
