"""Shared helpers for reinit's plotting scripts (scripts/plot_*.py, scripts/animate_*.py).

Reads only what `reinit` writes: the JSON summary and the CSV/JSON trajectory of
`reinit simulate`, and the survival map of `reinit sweep` (format "reinit-survival-map"); and,
for outputs that name a scenario field without its unit (reinit branch), the field table of
docs/config.md (field_unit). Bad input raises InputError, which `main_guard` turns into a
one-line message naming the file and the field, and exit code 2.

What the figures write is shared here too: phi_c in one notation (notation, PHI_C), an onset
phase in step periods (axis_label), numbers to 4 significant digits (fmt_number,
short_numbers), and the provenance footer of every input (provenance_footer).
"""

import argparse
import csv
import json
import math
import os
import re
import sys

import numpy as np

# Okabe & Ito (2008), "Color Universal Design": distinguishable under the common colour-vision
# deficiencies. Outcome classes get fixed colours so every figure reads the same way.
OKABE_ITO = {
    "black": "#000000",
    "orange": "#E69F00",
    "sky_blue": "#56B4E9",
    "bluish_green": "#009E73",
    "yellow": "#F0E442",
    "blue": "#0072B2",
    "vermillion": "#D55E00",
    "reddish_purple": "#CC79A7",
}
GREY = "#999999"

# Every class a map may list in "outcome_classes". A class not listed here is an InputError
# (exit 2 naming the class): the scripts do not guess the colour or the meaning of a new one.
OUTCOME_COLORS = {
    "walking": OKABE_ITO["bluish_green"],
    "fell_forward": OKABE_ITO["vermillion"],
    "fell_backward": OKABE_ITO["blue"],
    "diverged": OKABE_ITO["reddish_purple"],
    "no_gait": OKABE_ITO["yellow"],
    # reached stop.duration before the horizon after the last push, not back at the steady
    # gait: no verdict, a neutral grey (Okabe-Ito has none); never counted as walking
    "undecided": GREY,
}

OUTCOME_LABELS = {
    "walking": "walking (survived)",
    "fell_forward": "fell forward",
    "fell_backward": "fell backward",
    "diverged": "diverged (numerics)",
    "no_gait": "no steady gait",
    "undecided": "undecided (run ended first)",
}

# legs: left solid blue, right dashed orange, in every trajectory figure
LEG_COLORS = {"left": OKABE_ITO["blue"], "right": OKABE_ITO["orange"]}
LEG_STYLES = {"left": "-", "right": "--"}
PUSH_COLOR = OKABE_ITO["vermillion"]
PUSH_SHADE = dict(color=OKABE_ITO["vermillion"], alpha=0.15, lw=0)

# the knee target in every figure: mathtext phi with subscript c (notation() rewrites the
# config's identifiers phi_c and phi_c_normal into these wherever a figure shows them)
PHI_C = r"$\varphi_c$"
PHI_C_NORMAL = r"$\varphi_{c,\mathrm{normal}}$"
_PHI_C_WORD = re.compile(r"phi_c(_normal)?")
MU = "|\u03bc|"  # a Floquet multiplier's modulus (reinit's reasons write |mu|)

MAP_FORMAT = "reinit-survival-map"
MAP_VERSIONS = (1,)

FIGURE_FORMATS = ("png", "svg", "pdf")


class InputError(Exception):
    """Bad or incomplete input: the message names the file and the field."""

    def __init__(self, path, message):
        super().__init__("%s: %s" % (path, message))
        self.path = path


def main_guard(main):
    """Run main(); on InputError print 'PROG: error: FILE: what' to stderr and exit 2."""
    prog = os.path.basename(sys.argv[0])
    try:
        return main()
    except InputError as e:
        print("%s: error: %s" % (prog, e), file=sys.stderr)
        sys.exit(2)


# ---------------------------------------------------------------------------------------------
# input


HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"  # a NetCDF-4 file begins with it

# the texts of results.no_gait_reason by code (sweep/store/survival_map.cpp, kReasonTexts)
NO_GAIT_REASONS = (None, "the walk to the steady gait fell or diverged", "no steady gait within snapshot.max_strides")


def _decode_column(name, raw, classes):
    """A NetCDF map's column (numbers, sweep/store/map_netcdf.cpp) as the JSON map's values."""
    import numpy as np
    if name in ("outcome", "verified_fill"):
        names = list(classes) + [None]
        return [names[c] for c in np.where(raw < 0, len(classes), raw).astype(int).tolist()]
    if name == "no_gait_reason":
        return [NO_GAIT_REASONS[c] for c in raw.astype(int).tolist()]
    if name in ("bsps_survived", "steps_to_recover"):
        return [None if c == -2147483648 else c for c in raw.astype(np.int64).tolist()]
    if name == "simulated":
        return [None if c < 0 else bool(c) for c in raw.astype(int).tolist()]
    return [None if v != v else v for v in raw.astype(float).tolist()]  # NaN: null


def read_netcdf_map(path):
    """A survival map (or shard map) written as NetCDF-4 by reinit (sweep -o map.nc, merge,
    convert), as the JSON document it was written from."""
    try:
        import netCDF4
    except ImportError:
        raise InputError(path, "a NetCDF map: reading it needs the netCDF4 module (python3-netcdf4; scripts/setup.sh installs it)")
    try:
        ds = netCDF4.Dataset(path)
    except OSError as e:
        raise InputError(path, "cannot read as NetCDF: %s" % e)
    with ds:
        ds.set_auto_mask(False)
        if getattr(ds, "format", None) != "reinit-survival-map":
            raise InputError(path, "attribute 'format': not a reinit survival map")
        header = json.loads(ds.reinit_header)
        classes = header["outcome_classes"]
        results = {}
        for name in header["results"]:
            results[name] = _decode_column(name, ds.variables[name][...].ravel(), classes)
        sums = ds.variables["cell_checksum"][...].ravel().tolist()
        checksums = [None if o is None else "%016x" % c for o, c in zip(results["outcome"], sums)]
        doc = {}
        for key, value in header.items():
            if key == "results":
                doc[key] = results
            elif key == "cell_checksums":
                doc[key] = checksums
            elif key == "cell_index":
                doc[key] = ds.variables["cell_index"][...].tolist()
            else:
                doc[key] = value
        if doc.get("axes") is None:  # the config's axes (reinit stores them once)
            doc["axes"] = [dict(a) for a in header["config"]["axes"]]
        if "sample" in header:  # the per-cell axis values: the coordinates along "sample"
            for entry in doc["axes"]:
                name = entry.get("name") or entry["path"]
                if "cell_index" in header or name.replace("/", "_") not in ds.variables:
                    raise InputError(path, "a sampled shard map: its cells' axis values are drawn from its config; "
                                           "plot the merged map (reinit merge)")
                entry["values"] = ds.variables[name.replace("/", "_")][...].tolist()
    return doc


def load_json(path):
    """A reinit document: JSON, or a survival map in NetCDF-4 (read_netcdf_map)."""
    try:
        with open(path, "rb") as f:
            if f.read(8) == HDF5_SIGNATURE:
                return read_netcdf_map(path)
    except OSError as e:
        raise InputError(path, "cannot read: %s" % e.strerror)
    try:
        with open(path, "r", encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        raise InputError(path, "cannot read: %s" % e.strerror)
    except json.JSONDecodeError as e:
        raise InputError(path, "not valid JSON (line %d, column %d: %s)" % (e.lineno, e.colno, e.msg))
    except UnicodeDecodeError as e:
        raise InputError(path, "not a UTF-8 text file (byte %d)" % e.start)


def need(obj, dotted, path, kind=None):
    """obj[dotted] for a dotted key path ('config.model.body.m1'); InputError naming the field."""
    cur = obj
    done = []
    for key in dotted.split("."):
        if not isinstance(cur, dict) or key not in cur:
            raise InputError(path, "missing field '%s'" % dotted)
        cur = cur[key]
        done.append(key)
    if kind == "number":
        if isinstance(cur, bool) or not isinstance(cur, (int, float)) or not math.isfinite(cur):
            raise InputError(path, "field '%s' is not a finite number (got %r)" % (dotted, cur))
    elif kind is not None and not isinstance(cur, kind):
        names = kind.__name__ if isinstance(kind, type) else "/".join(k.__name__ for k in kind)
        raise InputError(path, "field '%s' should be a %s (got %s)" % (dotted, names, type(cur).__name__))
    return cur


_MISSING = object()


def get(obj, dotted, default=None):
    """obj's value at a dotted key path ("run.shard.index"), or default where a key is missing."""
    cur = obj
    for key in dotted.split("."):
        if not isinstance(cur, dict) or key not in cur:
            return default
        cur = cur[key]
    return cur


def has(obj, dotted):
    return get(obj, dotted, _MISSING) is not _MISSING


class Trajectory:
    """Columns of a `reinit simulate -t` trajectory as float arrays: traj['knee_l']."""

    def __init__(self, path, columns, data):
        self.path = path
        self.columns = list(columns)
        self._data = data  # 2-D float array, one column per name

    def __contains__(self, name):
        return name in self.columns

    def __getitem__(self, name):
        if name not in self.columns:
            raise InputError(self.path, "missing column '%s'" % name)
        return self._data[:, self.columns.index(name)]

    def __len__(self):
        return self._data.shape[0]

    def require(self, *names):
        missing = [n for n in names if n not in self.columns]
        if missing:
            raise InputError(self.path, "missing column%s %s" % ("s" if len(missing) > 1 else "",
                                                                 ", ".join("'%s'" % m for m in missing)))

    def window(self, t0=None, t1=None):
        """A copy holding only the rows with t0 <= t <= t1."""
        t = self["t"]
        keep = np.ones(len(t), bool)
        if t0 is not None:
            keep &= t >= t0
        if t1 is not None:
            keep &= t <= t1
        if not keep.any():
            raise InputError(self.path, "no rows with t in [%s, %s] (t runs %.3f..%.3f s)"
                             % (t0, t1, t[0], t[-1]))
        return Trajectory(self.path, self.columns, self._data[keep])


def load_trajectory(path, required=("t",)):
    """Read a trajectory written by `reinit simulate -t FILE.csv|FILE.json`."""
    if path.lower().endswith(".json"):
        doc = load_json(path)
        columns = need(doc, "columns", path, list)
        rows = need(doc, "rows", path, list)
        try:
            data = np.array([[np.nan if v is None else float(v) for v in r] for r in rows], float)
        except (TypeError, ValueError):
            raise InputError(path, "field 'rows' holds a non-numeric value")
        if data.ndim != 2 or (len(rows) and data.shape[1] != len(columns)):
            raise InputError(path, "field 'rows': each row must have %d values" % len(columns))
    else:
        try:
            with open(path, "r", encoding="utf-8", newline="") as f:
                reader = csv.reader(f)
                columns = next(reader, None)
                if not columns:
                    raise InputError(path, "empty file (expected a CSV header)")
                columns = [c.strip() for c in columns]
                rows = []
                for lineno, r in enumerate(reader, start=2):
                    if not r:
                        continue
                    if len(r) != len(columns):
                        raise InputError(path, "line %d has %d values, the header %d"
                                         % (lineno, len(r), len(columns)))
                    try:
                        rows.append([float(v) for v in r])
                    except ValueError:
                        raise InputError(path, "line %d: a value is not a number" % lineno)
        except OSError as e:
            raise InputError(path, "cannot read: %s" % e.strerror)
        except UnicodeDecodeError as e:
            raise InputError(path, "not a UTF-8 text file (byte %d)" % e.start)
        data = np.array(rows, float).reshape(len(rows), len(columns))
    if data.shape[0] < 2:
        raise InputError(path, "fewer than two rows")
    traj = Trajectory(path, columns, data)
    traj.require(*required)
    return traj


class Summary:
    """The JSON summary of `reinit simulate -o`."""

    def __init__(self, path):
        self.path = path
        self.doc = load_json(path)
        if not isinstance(self.doc, dict):
            raise InputError(path, "expected a JSON object (the summary of 'reinit simulate')")

    def get(self, dotted, kind=None):
        return need(self.doc, dotted, self.path, kind)

    def body(self):
        """Masses [kg], segment lengths [m] and g [m/s^2] of config.model.body."""
        keys = ["m1", "m2", "m3", "m4", "m5", "l1", "l2", "l3", "l4", "g"]
        return {k: float(self.get("config.model.body." + k, "number")) for k in keys}

    def body_weight(self):
        """Total weight [N]: (m1 + ... + m5) g."""
        b = self.body()
        return (b["m1"] + b["m2"] + b["m3"] + b["m4"] + b["m5"]) * b["g"]

    def phi_c_normal(self):
        return float(self.get("config.model.posture.phi_c_normal", "number"))

    def bsps(self):
        """The result's BSPs as a list of dicts (index, leg, t2, ...); may be empty."""
        bsps = self.get("result.bsps", list)
        for i, b in enumerate(bsps):
            if not isinstance(b, dict):
                raise InputError(self.path, "field 'result.bsps[%d]' is not an object" % i)
            need(b, "leg", self.path)  # a BSP without its time or leg is no BSP
            try:
                need(b, "t2", self.path, "number")
            except InputError:
                raise InputError(self.path, "field 'result.bsps[%d].t2' is not a finite number (got %r)"
                                 % (i, b.get("t2")))
        return bsps

    def outcome(self):
        return self.get("result.outcome", str)


def runs(on):
    """[(i, j)] of the maximal runs of True in a boolean array, j the run's last index."""
    out, i, n = [], 0, len(on)
    while i < n:
        if on[i]:
            j = i
            while j + 1 < n and on[j + 1]:
                j += 1
            out.append((i, j))
            i = j + 1
        else:
            i += 1
    return out


def push_intervals(traj, tol=1e-12):
    """[(t_start, t_end, peak force)] of the intervals where the trajectory's push != 0."""
    traj.require("t", "push")
    t, f = traj["t"], traj["push"]
    out = []
    n = len(t)
    for i, j in runs(np.abs(f) > tol):
        # the samples are decimated: extend each interval by half a sample either side
        dt_lo = 0.5 * (t[i] - t[i - 1]) if i > 0 else 0.0
        dt_hi = 0.5 * (t[j + 1] - t[j]) if j + 1 < n else 0.0
        seg = f[i:j + 1]
        peak = seg[np.argmax(np.abs(seg))]
        out.append((t[i] - dt_lo, t[j] + dt_hi, float(peak)))
    return out


def shade_pushes(ax, pushes, label=True):
    """Shade push intervals on a time axis; returns the legend handle (or None)."""
    handle = None
    for k, (a, b, _) in enumerate(pushes):
        h = ax.axvspan(a, b, **PUSH_SHADE, label="push" if (label and k == 0) else None)
        handle = handle or h
    return handle


def default_window(traj, summary, before=1.0, after=3.0):
    """(t0, t1) around the pushes: `before` s before the first to `after` s after the last,
    clipped to the run; the whole run when it has no push."""
    t = traj["t"]
    pushes = push_intervals(traj)
    if not pushes:
        return float(t[0]), float(t[-1])
    return max(float(t[0]), pushes[0][0] - before), min(float(t[-1]), pushes[-1][1] + after)


def trajectory_window(args, columns, default=None):
    """What every trajectory figure starts from: (summary, full trajectory, its pushes, the
    rows of the window). The window is --t0/--t1 where given, else default(full, summary)
    (default_window: around the pushes)."""
    summary = Summary(args.summary)
    full = load_trajectory(args.trajectory, columns)
    pushes = push_intervals(full)
    t0, t1 = (default or default_window)(full, summary)
    traj = full.window(args.t0 if args.t0 is not None else t0, args.t1 if args.t1 is not None else t1)
    return summary, full, pushes, traj


def leg_points(traj, body, i=None):
    """Hip, knees and ankles [m] from x1..x6: knee = hip + l1 (sin x3, -cos x3) etc.
    With i, one sample; otherwise arrays. Returns dict of (x, y) pairs."""
    sl = slice(None) if i is None else i
    hx, hy = traj["x1"][sl], traj["x2"][sl]
    out = {"hip": (hx, hy)}
    for leg, th, sh, lt, ls in (("left", "x3", "x4", "l1", "l2"), ("right", "x5", "x6", "l3", "l4")):
        a, b = traj[th][sl], traj[sh][sl]
        kx, ky = hx + body[lt] * np.sin(a), hy - body[lt] * np.cos(a)
        ax_, ay = kx + body[ls] * np.sin(b), ky - body[ls] * np.cos(b)
        out["knee_" + leg] = (kx, ky)
        out["ankle_" + leg] = (ax_, ay)
    return out


# ---------------------------------------------------------------------------------------------
# survival maps


# the outcome of a cell that a shard's map does not hold (SurvivalMap with shard=True): no class
NOT_IN_SHARD = "not_in_shard"


def expand_shard(doc, path):
    """A shard's map (its cells' results and their `cell_index`) as the whole map's: every
    results list over all cells, the other shards' cells NOT_IN_SHARD (outcome) and null."""
    index = need(doc, "cell_index", path, list)
    cells = need(doc, "cells", path, "number")
    if not all(isinstance(i, int) and not isinstance(i, bool) and 0 <= i < cells for i in index) \
            or len(set(index)) != len(index):
        raise InputError(path, "field 'cell_index' should list distinct cell numbers below 'cells' (%d)" % cells)
    out = dict(doc)
    out["results"] = {}
    for f, vals in need(doc, "results", path, dict).items():
        if not isinstance(vals, list) or len(vals) != len(index):
            raise InputError(path, "field 'results.%s' should hold one entry per 'cell_index' (%d)" % (f, len(index)))
        full = [NOT_IN_SHARD if f == "outcome" else None] * int(cells)
        for i, v in zip(index, vals):
            full[i] = v
        out["results"][f] = full
    del out["cell_index"]
    return out


class SurvivalMap:
    """A `reinit sweep` survival map; results reshaped to the grid (C order). A shard's map is
    refused unless shard=True, which reads it as the whole map with the other shards' cells
    NOT_IN_SHARD (expand_shard); `missing` marks those (None for a whole map). doc: the map
    already read from path."""

    RESULT_FIELDS = ("outcome", "bsps_survived", "time_to_fall", "distance", "min_hip_height",
                     "steps_to_recover")

    def __init__(self, path, doc=None, shard=False):
        self.path = path
        if doc is None:
            doc = load_document(path, MAP_FORMAT, MAP_VERSIONS, "a survival map of 'reinit sweep'")
        self.shard = None
        if "cell_index" in doc:  # a shard holds its own cells only (docs/sweep.md)
            if not shard:
                raise InputError(path, "a shard map (field 'cell_index': one shard's cells); merge the shards "
                                       "first: reinit merge -o map.json SHARD...")
            self.shard = doc
            doc = expand_shard(doc, path)
        self.doc = doc
        axes = need(doc, "axes", path, list)
        if not axes:
            raise InputError(path, "field 'axes' is empty")
        # a sampled map (or one with axis groups) is a list of cells: its axes give each cell's
        # value, results stay flat and cell_values holds every axis's value per cell
        self.sampled = "sample" in doc
        self.is_list = self.sampled or any(isinstance(a, dict) and "group" in a for a in axes)
        self.axes = []
        for k, a in enumerate(axes):
            where = "axes[%d]" % k
            if not isinstance(a, dict):
                raise InputError(path, "field '%s' should be an object" % where)
            for f in ("path", "values"):
                if f not in a:
                    raise InputError(path, "missing field '%s.%s'" % (where, f))
            vals = a["values"]
            if not isinstance(vals, list) or not vals or not all(
                    isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals):
                raise InputError(path, "field '%s.values' should be a non-empty list of numbers" % where)
            if not self.is_list:
                check_axis_values(vals, where, path)
            self.axes.append({"name": str(a.get("name") or a["path"]), "path": str(a["path"]),
                              "unit": str(a.get("unit", "")), "values": np.array(vals, float),
                              "group": a.get("group")})
        shape = need(doc, "shape", path, list)
        dims = self._dims()
        if [len(self.axes[d[0]]["values"]) for d in dims] != shape:
            raise InputError(path, "field 'shape' %s does not match the axes' value counts %s"
                             % (shape, [len(self.axes[d[0]]["values"]) for d in dims]))
        self.shape = tuple(int(s) for s in shape)
        cells = int(np.prod(self.shape))
        if self.is_list:
            self.cell_values = self._cell_values(dims, cells)
            self.shape = (cells,)
        if "cells" in doc and doc["cells"] != cells:
            raise InputError(path, "field 'cells' is %r, the shape has %d" % (doc["cells"], cells))
        self.classes = list(need(doc, "outcome_classes", path, list))
        bad = [c for c in self.classes if not isinstance(c, str)]
        if bad:
            raise InputError(path, "field 'outcome_classes' holds %s, not a class name" % repr(bad[0]))
        new = [c for c in self.classes if c not in OUTCOME_COLORS]
        if new:
            raise InputError(path, unknown_classes_message("outcome_classes", new))
        need(doc, "results", path, dict)
        self.results = {}
        for f in self.RESULT_FIELDS:
            vals = need(doc, "results." + f, path, list) if f == "outcome" else doc["results"].get(f)
            if vals is None:
                continue  # optional per-cell fields; asked for by name when needed
            if not isinstance(vals, list):
                raise InputError(path, "field 'results.%s' is not a list" % f)
            if len(vals) != cells:
                raise InputError(path, "field 'results.%s' has %d entries, the grid %d cells"
                                 % (f, len(vals), cells))
            if not isinstance(vals, list):
                raise InputError(path, "field 'results.%s' is not a list" % f)
            if f == "outcome":
                arr = np.array([str(v) for v in vals], dtype=object)
            else:
                try:
                    arr = np.array([np.nan if v is None else float(v) for v in vals], float)
                except (TypeError, ValueError):
                    raise InputError(path, "field 'results.%s' holds a non-numeric value" % f)
            self.results[f] = arr.reshape(self.shape)
        unknown = sorted(set(self.results["outcome"].ravel()) - set(self.classes) -
                         ({NOT_IN_SHARD} if self.shard is not None else set()))
        self.missing = self.results["outcome"] == NOT_IN_SHARD if self.shard is not None else None
        if unknown:
            raise InputError(path, "field 'results.outcome' holds %s, not in 'outcome_classes'"
                             % ", ".join(repr(u) for u in unknown))
        self.markers = doc.get("markers", {}) if isinstance(doc.get("markers", {}), dict) else {}

    def _dims(self):
        """The axes of each dimension: a sample's one, a grid's one per axis or group."""
        if self.sampled:
            return [list(range(len(self.axes)))]
        dims, of_group = [], {}
        for k, a in enumerate(self.axes):
            g = a["group"]
            if g is not None and g in of_group:
                dims[of_group[g]].append(k)
                continue
            if g is not None:
                of_group[g] = len(dims)
            dims.append([k])
        for d in dims:
            if len({len(self.axes[k]["values"]) for k in d}) != 1:
                raise InputError(self.path, "field 'axes': the axes of one %s have different value counts"
                                 % ("sample" if self.sampled else "group"))
        return dims

    def _cell_values(self, dims, cells):
        """Each axis's value in each cell (cells in row-major order of the dimensions)."""
        sizes = [len(self.axes[d[0]]["values"]) for d in dims]
        index = np.indices(sizes).reshape(len(sizes), -1) if cells else np.zeros((len(sizes), 0), int)
        out = [None] * len(self.axes)
        for j, d in enumerate(dims):
            for k in d:
                out[k] = self.axes[k]["values"][index[j]]
        return out

    def result(self, field):
        if field not in self.results:
            raise InputError(self.path, "missing field 'results.%s'" % field)
        return self.results[field]

    def marker(self, name):
        return float(need(self.doc, "markers." + name, self.path, "number"))

    def find_axis(self, key):
        """Axis index by index ('0'), path or name (case-insensitive)."""
        key = str(key).strip()
        if key.lstrip("-").isdigit():
            k = int(key)
            if -len(self.axes) <= k < len(self.axes):
                return k % len(self.axes)
        for k, a in enumerate(self.axes):
            if key == a["path"] or key.lower() == a["name"].lower():
                return k
        raise InputError(self.path, "no axis %r (axes: %s)" % (
            key, "; ".join("%d: %s (%s)" % (k, a["name"], a["path"]) for k, a in enumerate(self.axes))))

    def push_axis(self):
        for k, a in enumerate(self.axes):
            if is_push_force_path(a["path"]):
                return k
        return None

    def phi_c_axis(self):
        """The axis that sets the knee target: the first phi_c_schedule value, else phi_c_normal."""
        cand = [k for k, a in enumerate(self.axes) if is_phi_c_path(a["path"])]
        return cand[0] if cand else None


def check_axis_values(vals, where, path):
    """Finite and strictly increasing, as reinit writes every axis: cells are drawn at their
    values' places, so any other order would put them in the wrong places."""
    for i, v in enumerate(vals):
        if not math.isfinite(v):
            raise InputError(path, "field '%s.values[%d]' is %r, not a finite number" % (where, i, v))
        if i and not v > vals[i - 1]:
            raise InputError(path, "field '%s.values' is not increasing (%r at index %d, then %r): "
                             "reinit writes axes in increasing order, so this map was edited"
                             % (where, vals[i - 1], i - 1, v))


def is_push_force_path(p):
    return p.startswith("pushes[") and p.endswith("].force")


def is_phi_c_path(p):
    return p.startswith("phi_c_schedule.values[") or p == "model.posture.phi_c_normal"


def notation(text):
    """Text as a figure shows it: the config's phi_c written PHI_C and phi_c_normal PHI_C_NORMAL
    (also inside paths: phi_c_schedule.values[0] reads as the phi symbol then _schedule...), |mu|
    as MU, outside any $...$ mathtext the text already holds. Every script passes the names it
    takes from its inputs through this."""
    parts = re.split(r"(?<!\\)\$", str(text))
    for i in range(0, len(parts), 2):
        parts[i] = _PHI_C_WORD.sub(lambda m: PHI_C_NORMAL if m.group(1) else PHI_C, parts[i]).replace("|mu|", MU)
    return "$".join(parts)


def is_phase_path(p):
    """A push onset phase: a delay counted in steady-gait step periods (unit "1" in the output)."""
    return p.endswith("onset.phase") or p.startswith("push_process.phase")


def step_period_range(doc):
    """(lo, hi) of the steady-gait step period [s], half the stride period of the document's
    snapshot(s) ("snapshots" of maps and curves, "snapshot" of mfpt reports); None when absent."""
    snaps = doc.get("snapshots") if isinstance(doc, dict) else None
    if snaps is None and isinstance(doc, dict) and isinstance(doc.get("snapshot"), dict):
        snaps = [doc["snapshot"]]
    periods = [s["period"] for s in snaps or [] if isinstance(s, dict) and isinstance(s.get("period"), (int, float))
               and not isinstance(s.get("period"), bool) and math.isfinite(s["period"]) and s["period"] > 0]
    if not periods:
        return None
    return 0.5 * min(periods), 0.5 * max(periods)


def step_period_unit(step):
    """'step periods of 0.515 s' (or of a range) for step = (lo, hi) [s]; 'step periods' for None."""
    if step is None:
        return "step periods"
    lo, hi = ("%.3g" % step[0], "%.3g" % step[1])
    return "step periods of %s s" % (lo if lo == hi else "%s\u2013%s" % (lo, hi))


def axis_label(axis, step=None):
    """'name [unit]' in the figures' notation; an onset phase's unit is the step period (of
    step = (lo, hi) s, step_period_range, when known); no unit for dimensionless axes."""
    unit = axis.get("unit") or ""
    if is_phase_path(axis.get("path", "")):
        unit = step_period_unit(step)
    name = notation(axis["name"])
    return "%s [%s]" % (name, unit) if unit and unit != "1" else name


_FIELD_TABLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "config.md")
_field_units = None


def field_unit(path):
    """The unit of a scenario field ('model.joints.k_r' -> 'N m/rad') from the field table of
    docs/config.md (the table `reinit defaults --describe` prints; tests/field_docs_test.cpp keeps
    the two the same), for outputs that name a field without its unit (reinit branch). None when
    the table or the field is not there, '' for a field without a unit."""
    global _field_units
    if _field_units is None:
        _field_units = {}
        try:
            with open(_FIELD_TABLE, "r", encoding="utf-8") as f:
                for line in f:
                    m = re.match(r"\|\s*`([^`]+)`\s*\|[^|]*\|([^|]*)\|", line)
                    if m:
                        _field_units[m.group(1)] = m.group(2).strip()
        except OSError:
            pass
    return _field_units.get(re.sub(r"\[\d+\]", "[]", path))


def fmt_number(v, digits=4):
    """A number as the figures write it: `digits` significant digits, a true minus sign; '?' for
    what is not a number."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return "?"
    return ("%.*g" % (digits, v)).replace("-", "\u2212")


_LONG_NUMBER = re.compile(r"-?\d+\.\d{5,}(?:[eE][-+]?\d+)?")


def short_numbers(text, digits=4):
    """Text with every number written with more than 4 decimals (as reinit's reasons carry them,
    '|mu| = 8.77616653898698') cut to `digits` significant digits ('8.776')."""
    return _LONG_NUMBER.sub(lambda m: "%.*g" % (digits, float(m.group(0))), str(text))


def cell_edges(values):
    """Edges of cells centred on (possibly unevenly spaced, ascending or descending) values."""
    v = np.asarray(values, float)
    if len(v) == 1:
        half = 0.5 * (abs(v[0]) * 0.1 if v[0] != 0 else 1.0)
        return np.array([v[0] - half, v[0] + half])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def unknown_classes_message(field, classes):
    return ("field '%s' holds the outcome class%s %s, unknown to this script (it knows %s); "
            "add %s to OUTCOME_COLORS and OUTCOME_LABELS in scripts/reinit_plotlib.py"
            % (field, "es" if len(classes) > 1 else "", ", ".join(repr(c) for c in classes),
               ", ".join(OUTCOME_COLORS), "them" if len(classes) > 1 else "it"))


def class_colors(classes, path="<map>"):
    """Fixed colour per outcome class; InputError naming any class without one."""
    new = [c for c in classes if c not in OUTCOME_COLORS]
    if new:
        raise InputError(path, unknown_classes_message("outcome_classes", new))
    return {c: OUTCOME_COLORS[c] for c in classes}


def text_color_on(hex_color):
    """Black or white, whichever reads better on hex_color (WCAG relative luminance)."""
    r, g, b = (int(hex_color[i:i + 2], 16) / 255.0 for i in (1, 3, 5))
    lin = [c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4 for c in (r, g, b)]
    lum = 0.2126 * lin[0] + 0.7152 * lin[1] + 0.0722 * lin[2]
    return "black" if lum > 0.22 else "white"


# ---------------------------------------------------------------------------------------------
# command line and output


def make_parser(description, epilog=None):
    return argparse.ArgumentParser(description=description, epilog=epilog,
                                   formatter_class=argparse.RawDescriptionHelpFormatter)


def doc_parser(doc):
    """The parser of a script whose docstring is its help: the first paragraph the description,
    the rest (its commands and notes) the epilog."""
    head, _, rest = doc.partition("\n\n")
    return make_parser(head, epilog=rest)


def trajectory_parser(doc, default_name):
    """doc_parser with the inputs of a figure of one `reinit simulate` run (summary, trajectory,
    --t0/--t1) and the output options (-o default_name, --also, --dpi, --title)."""
    p = doc_parser(doc)
    add_trajectory_args(p)
    add_output_args(p, default_name)
    return p


def add_axis_arg(p, flag, dest, help):
    """An option naming an axis of the input (an index, its path or its name; the inputs'
    find_axis reads it); None when not given."""
    p.add_argument(flag, dest=dest, default=None, metavar="AXIS", help=help)


def add_labels_arg(p, what):
    """--labels: one label per input file (`what`: "bar label per map"); see input_labels."""
    p.add_argument("--labels", nargs="+", default=None, help="one %s (default: file names)" % what)


def input_labels(labels, paths, what):
    """The --labels given (one per path, else InputError naming --labels), or the paths' file
    names without extension; `what` names the inputs ("maps")."""
    if labels is None:
        return [os.path.splitext(os.path.basename(p))[0] for p in paths]
    if len(labels) != len(paths):
        raise InputError("--labels", "%d labels for %d %s" % (len(labels), len(paths), what))
    return labels


def finite_float(text):
    """argparse type: a finite number ('nan' and 'inf' are refused with exit 2)."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError("%r is not a number" % text)
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError("%r is not a finite number" % text)
    return v


def positive_float(text):
    """argparse type: a finite number > 0."""
    v = finite_float(text)
    if not v > 0:
        raise argparse.ArgumentTypeError("%r is not a positive number" % text)
    return v


def add_output_args(p, default_name):
    p.add_argument("-o", "--output", default=default_name,
                   help="output file; the extension picks the format: .png, .svg or .pdf "
                        "(default: %(default)s)")
    p.add_argument("--also", nargs="+", default=[], choices=FIGURE_FORMATS, metavar="FMT",
                   help="also write these formats next to the output, same stem (png, svg, pdf)")
    p.add_argument("--dpi", type=positive_float, default=150, help="raster resolution (default: %(default)s)")
    p.add_argument("--title", default=None, help="figure title (default: made from the input)")


def add_trajectory_args(p):
    p.add_argument("summary", help="JSON summary written by 'reinit simulate CONFIG -o SUMMARY.json'")
    p.add_argument("trajectory", help="trajectory written by 'reinit simulate CONFIG -t TRAJ.csv' "
                                       "(or .json)")
    p.add_argument("--t0", type=finite_float, default=None, help="start of the time window [s]")
    p.add_argument("--t1", type=finite_float, default=None, help="end of the time window [s]")


def add_size_args(p, width, height=None, what="figure"):
    """--width (and --height, when it has a default) of the figure [in]."""
    p.add_argument("--width", type=positive_float, default=width, help="%s width [in] (default: %%(default)s)" % what)
    if height is not None:
        p.add_argument("--height", type=positive_float, default=height,
                       help="%s height [in] (default: %%(default)s)" % what)


def output_paths(args):
    out = args.output
    stem, ext = os.path.splitext(out)
    ext = ext.lower().lstrip(".")
    if ext not in FIGURE_FORMATS:
        raise InputError(out, "output extension must be one of .%s" % ", .".join(FIGURE_FORMATS))
    paths = [out] + [stem + "." + f for f in args.also if f != ext]
    return paths


def load_document(path, fmt, versions, what):
    """A reinit JSON document of format `fmt` at one of `versions`; InputError naming the field
    that is off (`what` says what the file should be)."""
    doc = load_json(path)
    if not isinstance(doc, dict):
        raise InputError(path, "expected a JSON object (%s)" % what)
    got = need(doc, "format", path)
    if got != fmt:
        raise InputError(path, "field 'format' is %r, expected %r" % (got, fmt))
    ver = need(doc, "format_version", path)
    if ver not in versions:
        raise InputError(path, "field 'format_version' is %r; this script reads version %s"
                         % (ver, ", ".join(map(str, versions))))
    return doc


FOOTER_FONTSIZE = 6


def _provenance_fields(doc):
    doc = doc if isinstance(doc, dict) else {}
    out = []
    for name, key, n in (("reinit", "reinit_version", None), ("commit", "git_commit", 10), ("config", "config_hash", 12)):
        if doc.get(key) is not None:
            out.append((name, str(doc[key])[:n] if n else str(doc[key])))
    return out


def provenance_text(docs, labels=None):
    """'reinit 0.1.0, commit 830c9cd584, config 60fdf2072ef3' for one document, or for several
    that agree; where they differ, what they share once and then each one's own, named by its
    label ('...; config: normal 60fdf2072ef3, table 9ab1c2d3e4f5')."""
    docs = docs if isinstance(docs, (list, tuple)) else [docs]
    labels = list(labels) if labels is not None else ["input %d" % (i + 1) for i in range(len(docs))]
    fields = [dict(_provenance_fields(d)) for d in docs]
    names = [n for n in ("reinit", "commit", "config") if any(n in f for f in fields)]
    same = [n for n in names if all(f.get(n) == fields[0].get(n) for f in fields)]
    text = ", ".join("%s %s" % (n, fields[0][n]) for n in same if n in fields[0])
    differ = [n for n in names if n not in same]
    # one document's entry is kept on one line when the footer wraps (no-break spaces)
    keep = lambda t: t.replace(" ", "\u00a0")
    if len(differ) == 1:
        n = differ[0]
        text += ("; " if text else "") + "%s: %s" % (n, ", ".join(
            keep("%s %s" % (notation(lab), f.get(n, "?"))) for lab, f in zip(labels, fields)))
    elif differ:
        text += ("; " if text else "") + "; ".join(
            keep("%s: %s" % (notation(lab), ", ".join("%s %s" % (n, f.get(n, "?")) for n in differ)))
            for lab, f in zip(labels, fields))
    return text


def provenance_footer(fig, docs, labels=None):
    """The documents' reinit version, commit and config hash in small print at the figure's foot
    (provenance_text: each document's own where they differ, named by `labels`), wrapped to the
    figure's width; the constrained layout keeps the rest of the figure (legends below the axes
    too) above it. Returns the Text."""
    import textwrap
    text = provenance_text(docs, labels)
    width_pt = fig.get_figwidth() * 72.0
    lines = textwrap.wrap(text, max(40, int(0.95 * width_pt / (0.6 * FOOTER_FONTSIZE))),
                          break_on_hyphens=False) or [""]
    t = fig.text(0.995, 0.005, "\n".join(lines), ha="right", va="bottom", fontsize=FOOTER_FONTSIZE,
                 color="#555555", linespacing=1.2)
    from matplotlib.layout_engine import ConstrainedLayoutEngine
    engine = fig.get_layout_engine()
    if isinstance(engine, ConstrainedLayoutEngine):
        frac = (len(lines) * 1.2 * FOOTER_FONTSIZE + 4.0) / (fig.get_figheight() * 72.0)
        engine.set(rect=(0.0, frac, 1.0, 1.0 - frac))
    return t


def save_figure(fig, args):
    """Write the figure to -o and every --also format; prints the paths; returns them."""
    paths = output_paths(args)
    for p in paths:
        d = os.path.dirname(p)
        if d:
            try:
                os.makedirs(d, exist_ok=True)
            except OSError as e:
                raise InputError(p, "cannot create its directory: %s" % (e.strerror or e))
        meta = {"Software": "reinit scripts (matplotlib)"} if p.lower().endswith(".png") else None
        try:
            fig.savefig(p, dpi=args.dpi, metadata=meta)
        except OSError as e:
            raise InputError(p, "cannot write: %s" % (e.strerror or e))
        print(p)
    return paths


def use_headless_backend():
    """Agg unless MPLBACKEND says otherwise, so the scripts run without a display."""
    import matplotlib
    if not os.environ.get("MPLBACKEND"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.rcParams.update({
        "figure.constrained_layout.use": True,
        "axes.grid": True,
        "grid.alpha": 0.3,
        "axes.spines.top": False,
        "axes.spines.right": False,
        "font.size": 9,
        "legend.fontsize": 8,
        "svg.fonttype": "none",
        "svg.hashsalt": "reinit",
        "pdf.fonttype": 42,
    })
    return plt


def subplots(args, *grid, **kw):
    """(fig, axes) of plt.subplots(*grid, **kw) at the size --width x --height, headless and
    in the scripts' style (use_headless_backend)."""
    return use_headless_backend().subplots(*grid, figsize=(args.width, args.height), **kw)


def flag_spans(t, flag):
    """[(start, end)] of the runs where a 0/1 trajectory column (e.g. contact_l) is on."""
    n = len(t)
    return [(t[i], t[min(j + 1, n - 1)]) for i, j in runs(np.asarray(flag) > 0.5)]


# ---------------------------------------------------------------------------------------------
# critical curves (`reinit critical`, format "reinit-critical-curve")

CURVE_FORMAT = "reinit-critical-curve"
CURVE_VERSIONS = (1,)
POINT_STATUSES = ("boundary", "all_walk", "fails_at_start", "bands")


def _number_or_none(v, where, path):
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise InputError(path, "field '%s' is not a finite number or null (got %r)" % (where, v))
    return float(v)


def _check_band(b, where, path):
    if not isinstance(b, dict):
        raise InputError(path, "field '%s' should be an object {from, to, below, above}" % where)
    out = {}
    for f in ("from", "to", "below", "above"):
        if f not in b:
            raise InputError(path, "missing field '%s.%s'" % (where, f))
        out[f] = _number_or_none(b[f], "%s.%s" % (where, f), path)
    for f in ("from", "to"):
        if out[f] is None:
            raise InputError(path, "field '%s.%s' is null: a band has both ends" % (where, f))
    if out["to"] < out["from"]:
        raise InputError(path, "field '%s.to' (%g) is below '%s.from' (%g)" % (where, out["to"], where, out["from"]))
    return out


def _check_point(r, k, axes, path):
    where = "results[%d]" % k
    if not isinstance(r, dict):
        raise InputError(path, "field '%s' should be an object (null: the shard did not finish; merge the shards)"
                         % where)
    p = {"at": {}}
    for a in axes:  # keyed by the axis's path, which holds dots: not a dotted field path
        if a["path"] not in r:
            raise InputError(path, "missing field '%s.%s'" % (where, a["path"]))
        p["at"][a["path"]] = _number_or_none(r[a["path"]], "%s.%s" % (where, a["path"]), path)
        if p["at"][a["path"]] is None:
            raise InputError(path, "field '%s.%s' is null" % (where, a["path"]))
    status = r.get("status")
    if status not in POINT_STATUSES:
        raise InputError(path, "field '%s.status' is %r, not one of %s" % (where, status, ", ".join(POINT_STATUSES)))
    p["status"] = status
    if status == "bands":
        bands = r.get("bands")
        if not isinstance(bands, list):
            raise InputError(path, "field '%s.bands' should be a list" % where)
        p["bands"] = [_check_band(b, "%s.bands[%d]" % (where, i), path) for i, b in enumerate(bands)]
        return p
    for f in ("survived", "fell", "islands"):
        if f not in r:
            raise InputError(path, "missing field '%s.%s'" % (where, f))
    p["survived"] = _number_or_none(r["survived"], where + ".survived", path)
    p["fell"] = _number_or_none(r["fell"], where + ".fell", path)
    want = {"boundary": (True, True), "all_walk": (True, False), "fails_at_start": (False, True)}[status]
    if (p["survived"] is not None, p["fell"] is not None) != want:
        raise InputError(path, "fields '%s.survived' and '%s.fell' (%r, %r) do not fit status %r"
                         % (where, where, r["survived"], r["fell"], status))
    if not isinstance(r["islands"], list):
        raise InputError(path, "field '%s.islands' should be a list" % where)
    p["islands"] = [_number_or_none(v, "%s.islands[%d]" % (where, i), path) for i, v in enumerate(r["islands"])]
    if any(v is None for v in p["islands"]):
        raise InputError(path, "field '%s.islands' holds null" % where)
    return p


class CriticalCurve:
    """A `reinit critical` curve: the critical axis, the other axes, one checked point each."""

    def __init__(self, path):
        self.path = path
        doc = load_document(path, CURVE_FORMAT, CURVE_VERSIONS, "a curve of 'reinit critical'")
        self.doc = doc
        ca = need(doc, "critical_axis", path, dict)
        self.critical = {"name": str(ca.get("name") or need(doc, "critical_axis.path", path, str)),
                         "path": need(doc, "critical_axis.path", path, str), "unit": str(ca.get("unit", ""))}
        for f in ("start", "stop", "tolerance"):
            self.critical[f] = float(need(doc, "critical_axis." + f, path, "number"))
        self.bands = need(doc, "critical_axis.bands", path, bool)
        self.axes = []
        for k, a in enumerate(need(doc, "axes", path, list)):
            where = "axes[%d]" % k
            if not isinstance(a, dict) or not isinstance(a.get("path"), str) or not isinstance(a.get("values"), list) \
                    or not a["values"] or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                                  for v in a["values"]):
                raise InputError(path, "field '%s' should be an axis {path, values: [numbers]}" % where)
            check_axis_values(a["values"], where, path)
            self.axes.append({"name": str(a.get("name") or a["path"]), "path": a["path"],
                              "unit": str(a.get("unit", "")), "values": np.array(a["values"], float)})
        if not self.axes:
            raise InputError(path, "field 'axes' is empty: a curve needs an axis besides the critical one")
        res = need(doc, "results", path, list)
        n = int(np.prod([len(a["values"]) for a in self.axes]))
        if len(res) != n:
            raise InputError(path, "field 'results' has %d points, the axes %d" % (len(res), n))
        self.points = [_check_point(r, k, self.axes, path) for k, r in enumerate(res)]
        if any((p["status"] == "bands") != self.bands for p in self.points):
            raise InputError(path, "field 'critical_axis.bands' is %r but a point's status says otherwise" % self.bands)

    def find_axis(self, key):
        """An other axis by index, path or name; the first one with more than one value by default."""
        if key is None:
            return next((k for k, a in enumerate(self.axes) if len(a["values"]) > 1), 0)
        key = str(key).strip()
        if key.isdigit() and int(key) < len(self.axes):
            return int(key)
        for k, a in enumerate(self.axes):
            if key == a["path"] or key.lower() == a["name"].lower():
                return k
        raise InputError(self.path, "no axis %r among the curve's axes (%s)"
                         % (key, "; ".join(a["path"] for a in self.axes)))

    def series(self, xk):
        """[(label, [points])]: the points grouped by the values of the axes other than xk."""
        groups = {}
        for p in self.points:
            key = tuple((a["path"], p["at"][a["path"]]) for k, a in enumerate(self.axes) if k != xk)
            groups.setdefault(key, []).append(p)
        out = []
        for key, pts in groups.items():
            label = ", ".join("%s = %.4g" % (path, v) for path, v in key)
            out.append((label, sorted(pts, key=lambda p: p["at"][self.axes[xk]["path"]])))
        return out


CRITICAL_COLOR = OKABE_ITO["black"]
ISLAND_COLOR = OKABE_ITO["orange"]


def draw_critical(ax, curve, xk, critical_on_y=True, color=CRITICAL_COLOR, label=True):
    """Draw a curve on ax: per point of axis xk the bracket survived..fell as a bar with the
    midpoint joined by a line, points without a boundary as triangles at the interval's end,
    islands as crosses; bands as bars from..to with thin lines out to their brackets. The
    critical axis runs up (critical_on_y) or across. Returns legend handles."""
    from matplotlib.lines import Line2D
    xy = (lambda u, v: (u, v)) if critical_on_y else (lambda u, v: (v, u))
    xpath = curve.axes[xk]["path"]
    handles, seen = [], set()

    def once(key, handle):
        if label and key not in seen:
            seen.add(key)
            handles.append(handle)

    for s, (name, pts) in enumerate(curve.series(xk)):
        lw = 1.2
        if curve.bands:
            for p in pts:
                u = p["at"][xpath]
                if not p["bands"]:
                    ax.plot(*xy([u], [curve.critical["start"]]), marker="o", mfc="white", mec=color, ms=6,
                            clip_on=False, zorder=6)
                    once("none", Line2D([], [], color=color, marker="o", mfc="white", ls="none",
                                        label="no walking value found"))
                for b in p["bands"]:
                    lo = b["below"] if b["below"] is not None else b["from"]
                    hi = b["above"] if b["above"] is not None else b["to"]
                    ax.plot(*xy([u, u], [lo, hi]), color=color, lw=0.8, zorder=6)
                    ax.plot(*xy([u, u], [b["from"], b["to"]]), color=color, lw=4, solid_capstyle="butt", zorder=6)
            once("band", Line2D([], [], color=color, lw=4, label="walking band (to the tolerance)"))
            once("bracket", Line2D([], [], color=color, lw=0.8, label="out to the first falling value"))
            continue
        us, mids = [], []
        for p in pts:
            u = p["at"][xpath]
            if p["status"] == "boundary":
                ax.plot(*xy([u, u], [p["survived"], p["fell"]]), color=color, lw=2.5, solid_capstyle="butt", zorder=6)
                ax.plot(*xy([u], [0.5 * (p["survived"] + p["fell"])]), marker="o", color=color, ms=3, zorder=6)
                us.append(u)
                mids.append(0.5 * (p["survived"] + p["fell"]))
            elif p["status"] == "all_walk":
                ax.plot(*xy([u], [p["survived"]]), marker="^" if critical_on_y else ">", color=color, ms=7, zorder=6)
                once("all_walk", Line2D([], [], color=color, marker="^", ls="none", label="walks up to the interval's end"))
            else:
                ax.plot(*xy([u], [p["fell"]]), marker="v" if critical_on_y else "<", mfc="white", mec=color, ms=7,
                        zorder=6)
                once("fails", Line2D([], [], color=color, marker="v", mfc="white", ls="none",
                                     label="falls at the interval's start"))
            for v in p["islands"]:
                ax.plot(*xy([u], [v]), marker="x", color=ISLAND_COLOR, ms=7, mew=2, zorder=7)
                once("island", Line2D([], [], color=ISLAND_COLOR, marker="x", mew=2, ls="none",
                                      label="island: walks above the boundary"))
        if us:
            ax.plot(*xy(us, mids), color=color, lw=lw, ls="-" if s == 0 else "--", zorder=5, alpha=0.8)
            once("curve%d" % s, Line2D([], [], color=color, lw=2.5, ls="-" if s == 0 else "--",
                                        label=notation("critical %s: survived..fell%s" % (curve.critical["name"],
                                                                                          "\n" + name if name else ""))))
    return handles
