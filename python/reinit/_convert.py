"""The CLI's JSON documents as NumPy, pandas and xarray objects (reinit.load and the calls)."""
from __future__ import annotations

import json
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

# the map's result columns that hold text (the others are numbers: float, NaN where a cell is missing)
_TEXT_COLUMNS = ("no_gait_reason", "verified_fill")


def outcome_labels(var) -> Any:
    """The outcome names of an ``outcome`` variable (its integer codes mapped through
    ``flag_meanings``; "" where a cell was not run), as an array of the same shape."""
    names = np.array(var.attrs["flag_meanings"].split() + [""], dtype=object)
    codes = np.asarray(var.values).astype(int)
    return names[np.where(codes < 0, len(names) - 1, codes)]


def _numbers(values: Sequence[Any]) -> np.ndarray:
    return np.array([np.nan if v is None else v for v in values], dtype=float)


def _axis_dims(doc: Dict[str, Any]):
    """(dimension names, {coordinate name: (dim, values, attrs)}) of a grid map's axes."""
    dims: List[str] = []
    coords: Dict[str, Any] = {}
    for entry in doc["axes"]:
        if "paths" in entry:  # an axis group: one dimension, a coordinate per field
            names = entry.get("names") or entry["paths"]
            dim = " + ".join(names)
            dims.append(dim)
            points = np.array(entry["points"], dtype=float)
            for k, (nm, path) in enumerate(zip(names, entry["paths"])):
                coords[nm] = (dim, points[:, k], {"path": path, "axis_group": dim})
        else:
            dim = entry.get("name") or entry["path"]
            dims.append(dim)
            coords[dim] = (dim, np.array(entry["values"], dtype=float),
                           {"path": entry["path"], "units": entry.get("unit", "")})
    return dims, coords


def _provenance(doc: Dict[str, Any]) -> Dict[str, Any]:
    attrs: Dict[str, Any] = {}
    for key in ("format", "reinit_version", "git_commit", "config_hash", "cells", "points"):
        if key in doc:
            attrs[key] = doc[key]
    run = doc.get("run") or {}
    for k, v in run.items():
        if v is None:
            continue
        attrs["run_" + k] = json.dumps(v) if isinstance(v, (dict, list)) else v
    if "config" in doc:
        attrs["config"] = json.dumps(doc["config"])
    return attrs


def map_dataset(doc: Dict[str, Any]):
    """A survival map (or shard map) document as an ``xarray.Dataset`` (see reinit.sweep)."""
    import xarray as xr

    res = doc["results"]
    cells = int(doc["cells"])
    classes = list(doc["outcome_classes"])
    sampled = "sample" in doc
    # a shard map stores its own cells only, listed in cell_index: spread them over the grid
    index = np.array(doc["cell_index"], dtype=np.int64) if "cell_index" in doc else np.arange(cells)

    def spread(values, fill, dtype):
        out = np.full(cells, fill, dtype=dtype)
        out[index] = values
        return out

    code = {c: i for i, c in enumerate(classes)}
    outcome = spread(np.array([-1 if o is None else code[o] for o in res["outcome"]], dtype=np.int8), -1, np.int8)
    cols: Dict[str, np.ndarray] = {"outcome": outcome}
    for name, values in res.items():
        if name == "outcome":
            continue
        if name in _TEXT_COLUMNS:
            cols[name] = spread(np.array(["" if v is None else v for v in values], dtype=object), "", object)
        elif name == "simulated":
            cols[name] = spread(np.array([bool(v) for v in values]), False, bool)
        else:
            cols[name] = spread(_numbers(values), np.nan, float)
    if "cell_index" in doc:
        cols["in_shard"] = spread(np.ones(len(index), dtype=bool), False, bool)

    if sampled:
        dims = ["sample"]
        shape = [cells]
        coords = {"sample": ("sample", np.arange(cells), {})}
        for entry in doc["axes"]:
            nm = entry.get("name") or entry["path"]
            coords[nm] = ("sample", np.array(entry["values"], dtype=float),
                          {"path": entry["path"], "units": entry.get("unit", "")})
    else:
        dims, coords = _axis_dims(doc)
        shape = [int(n) for n in doc["shape"]]
    data_vars = {}
    for name, flat in cols.items():
        data_vars[name] = (dims, flat.reshape(shape))  # row-major: the last axis varies fastest
    ds = xr.Dataset(data_vars, coords={k: (d, v, a) for k, (d, v, a) in coords.items()})
    ds["cell"] = (dims, np.arange(cells).reshape(shape))
    ds["cell"].attrs["description"] = "flat cell index (reinit sweep --cell K replays it)"
    ds["outcome"].attrs.update({"flag_values": list(range(len(classes))), "flag_meanings": " ".join(classes),
                                "missing_value": -1, "description": "outcome class of the cell (-1: not run)"})
    ds.attrs.update(_provenance(doc))
    if sampled and "basin_stability" in doc:
        ds.attrs["basin_stability"] = json.dumps(doc["basin_stability"])
        w = doc["basin_stability"].get("walking", {})
        if "fraction" in w:
            ds.attrs["basin_stability_walking"] = w["fraction"]
            ds.attrs["basin_stability_walking_ci95"] = list(w["ci95"])
    for key in ("adaptive", "markers", "snapshots"):
        if key in doc:
            ds.attrs[key] = json.dumps(doc[key])
    ds.attrs["reinit_document"] = json.dumps(doc)
    return ds


def _frame_with(rows: List[Dict[str, Any]], doc: Dict[str, Any], cls=None):
    import pandas as pd
    df = pd.DataFrame(rows) if cls is None else cls(rows)
    df.attrs.update(_provenance(doc))
    df.attrs["document"] = doc
    return df


def _curve_base():
    import pandas as pd

    class CriticalCurve(pd.DataFrame):
        """A critical curve: one row per point (or per band); ``.document`` is the CLI's JSON."""
        _metadata = ["document"]

        @property
        def _constructor(self):
            return CriticalCurve

    return CriticalCurve


try:
    CriticalCurve = _curve_base()
except ImportError:  # pandas missing: the calls that need it say so when they run
    CriticalCurve = None  # type: ignore


def curve_frame(doc: Dict[str, Any]):
    """A critical-curve document as a DataFrame: one row per point, one per band with bands."""
    axes = [a["path"] for a in doc["axes"]]
    bands = bool(doc["critical_axis"].get("bands"))
    rows: List[Dict[str, Any]] = []
    for p, r in enumerate(doc["results"]):
        if r is None:
            continue
        head = {"point": p, **{a: r[a] for a in axes}, "status": r["status"]}
        tail = {"runs": r["runs"], "probe_runs": r["probe_runs"]}
        if not bands:
            row = {**head, "survived": r.get("survived"), "fell": r.get("fell"), "outcome": r.get("outcome"),
                   "islands": list(r.get("islands") or []), **tail}
            checked = (doc.get("numerical") or {}).get("points")
            if isinstance(checked, list):  # critical --dt-check: the boundary's shift at dt/2
                q = checked[p] if p < len(checked) else None
                row["shift_dt2"] = q.get("shift") if isinstance(q, dict) else None
            rows.append(row)
            continue
        if not r["bands"]:
            rows.append({**head, "band": None, **tail})
        for b, band in enumerate(r["bands"]):
            rows.append({**head, "band": b, **band, **tail})
    df = _frame_with(rows, doc, CriticalCurve)
    df.document = doc
    ca = doc["critical_axis"]
    df.attrs["critical_axis"] = ca.get("path")
    df.attrs["critical_axis_units"] = ca.get("unit")
    return df


class MfptResult:
    """An MFPT report: ``steps``/``seconds`` (estimate, ci95, se, restricted_to, restricted),
    ``records`` (DataFrame, one row per realisation), ``km`` (the Kaplan–Meier table over
    steps), ``fall_classes`` and ``report`` (the CLI's JSON document)."""

    def __init__(self, doc: Dict[str, Any]):
        import pandas as pd
        self.report = doc
        self.steps: Dict[str, Any] = doc["mfpt_steps"]
        self.seconds: Dict[str, Any] = doc["mfpt_seconds"]
        self.estimate: float = doc["mfpt_steps"]["estimate"]
        self.ci95 = tuple(doc["mfpt_steps"]["ci95"])
        self.fall_classes: Dict[str, int] = doc.get("fall_classes", {})
        recs = []
        for r in doc["records"]:
            row = {k: v for k, v in r.items() if k not in ("pushes", "phi_c")}
            row["pushes"] = len(r.get("pushes") or [])
            recs.append(row)
        self.records = pd.DataFrame(recs)
        self.pushes = pd.DataFrame([{"realisation": r["index"], **p} for r in doc["records"] for p in (r.get("pushes") or [])])
        self.km = pd.DataFrame(doc["survival"])
        self.attrs = _provenance(doc)

    def __repr__(self) -> str:
        lo, hi = self.ci95
        return (f"MfptResult(mfpt_steps={self.estimate:.4g} [{lo:.4g}, {hi:.4g}], realisations={len(self.records)}"
                f"{', restricted to ' + format(self.steps['restricted_to'], 'g') if self.steps.get('restricted') else ''})")


def mfpt_result(doc: Dict[str, Any]) -> MfptResult:
    return MfptResult(doc)


def branch_frame(doc: Dict[str, Any]):
    """A branch document as a DataFrame: one row per value, nested blocks flattened (walking_speed, ...)."""
    import pandas as pd
    rows = []
    for r in doc["values"]:
        flat: Dict[str, Any] = {}

        def put(prefix: str, v: Any) -> None:
            if isinstance(v, dict):
                for k, x in v.items():
                    put(f"{prefix}_{k}" if prefix else k, x)
            else:
                flat[prefix] = v

        put("", {k: v for k, v in r.items() if k != "snapshot"})
        rows.append(flat)
    df = pd.DataFrame(rows)
    df.attrs.update(_provenance(doc))
    df.attrs["document"] = doc
    return df


class SimulateResult:
    """One run: ``summary`` (the CLI's JSON document), ``result`` (its run summary: outcome,
    BSPs, speed, ...), and the trajectory: ``columns``, ``data`` (one rows x columns array),
    ``trajectory`` (column name -> view into ``data``), ``to_dataframe()``."""

    def __init__(self, doc: Dict[str, Any], traj: Optional[tuple]):
        self.summary = doc
        self.result: Dict[str, Any] = doc["result"]
        self.columns: List[str] = list(traj[0]) if traj else []
        self.data: Optional[np.ndarray] = traj[1] if traj else None
        self.trajectory: Dict[str, np.ndarray] = (
            {c: self.data[:, k] for k, c in enumerate(self.columns)} if self.data is not None else {})

    @property
    def outcome(self) -> str:
        return self.result["outcome"]

    def to_dataframe(self):
        """The trajectory as a pandas DataFrame (one column per variable; no copy of the array)."""
        import pandas as pd
        if self.data is None:
            raise ValueError("no trajectory: call simulate(..., trajectory=True)")
        return pd.DataFrame(self.data, columns=self.columns, copy=False)

    def __repr__(self) -> str:
        r = self.result
        return (f"SimulateResult({r['outcome']} after {r['t_end']:.3g} s, {len(r.get('bsps') or [])} BSPs listed, "
                f"{len(self.data) if self.data is not None else 0} trajectory rows)")


def shock_frame(doc: Dict[str, Any]):
    """A shock report as a DataFrame: one row per surveyed direction, its components by
    coordinate, radius, survived, fell, status and outcome; ``.document`` is the report."""
    coords = list(doc["coordinates"])
    rows = []
    for k, d in enumerate(doc["directions"]):
        rows.append({"direction": k, **dict(zip(coords, d["direction"])), "radius": d["radius"],
                     "survived": d["survived"], "fell": d["fell"], "status": d["status"], "outcome": d["outcome"]})
    df = _frame_with(rows, doc, CriticalCurve)
    df.document = doc
    return df
