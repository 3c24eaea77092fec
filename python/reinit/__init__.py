"""reinit in Python: the Ohgane & Ei walker under pushes, in-process.

Every command of the ``reinit`` executable is one function here, run by the same C++ code
(``reinit._core``), so the numbers are the CLI's, bit for bit. Configs are the CLI's JSON, given
as a dict or a path, with overrides by field path::

    import reinit
    ds = reinit.sweep("configs/sweep_demo.json", set={"pushes[0].duration": 0.2})
    ds.outcome.sel({"push force": 120}, method="nearest")

Results come as NumPy arrays, pandas DataFrames and xarray Datasets (docs/python.md). Bad
input raises :class:`ConfigError` (a ``ValueError``) with the CLI's message, which names the
field and the value. Ctrl-C stops a long run within about a second with ``KeyboardInterrupt``;
with ``journal=`` the finished work is kept and a second call resumes it.
"""
from __future__ import annotations

import json
import os
from typing import Any, Callable, Dict, Mapping, Optional, Union

from . import _core
from ._convert import (CriticalCurve, MfptResult, SimulateResult, branch_frame, curve_frame, shock_frame,
                       map_dataset, mfpt_result, outcome_labels)

__all__ = [
    "ConfigError", "defaults", "describe", "config", "simulate", "snapshot", "sweep", "critical", "shock",
    "mfpt", "optimize", "branch", "policy_fit", "load", "write_map", "outcome_labels", "SimulateResult",
    "MfptResult", "CriticalCurve", "__version__", "__commit__", "simd",
]

#: The error for bad input: a ``ValueError`` whose message names the field and the value, as
#: the CLI's does; ``err.path`` is the field's path (e.g. ``"pushes[0].force"``).
ConfigError = _core.ConfigError

__version__: str = _core.version()
#: the commit the engine was built from (what ``reinit --version`` prints)
__commit__: str = _core.git_commit()

Config = Union[str, "os.PathLike[str]", Mapping[str, Any]]
Progress = Union[bool, Callable[[int, int], Any], None]


def simd() -> str:
    """The instruction set the batch engine's lanes use on this machine (AVX3, AVX2, SSE4, SCALAR)."""
    return _core.simd()


def _cfg(cfg: Config) -> Any:
    if isinstance(cfg, (str, os.PathLike)):
        return os.fspath(cfg)
    if isinstance(cfg, Mapping):
        return dict(cfg)
    raise TypeError(f"a config is a path or a dict, got {type(cfg).__name__}")


def _sets(set: Optional[Mapping[str, Any]]) -> dict:
    if set is None:
        return {}
    if not isinstance(set, Mapping):
        raise TypeError(f"set= takes a dict of field path -> value, got {type(set).__name__}")
    return dict(set)


def _progress(progress: Progress, unit: str):
    """A callable(done, total) from progress=: True = a tqdm bar when tqdm is installed."""
    if progress is None or progress is False:
        return None, None
    if callable(progress):
        return progress, None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None, None
    bar = tqdm(unit=unit, leave=False)

    def update(done: int, total: int) -> None:
        if bar.total != total:
            bar.total = total
        bar.n = done
        bar.refresh()

    return update, bar


def _with_progress(progress: Progress, unit: str, run: Callable[[Any], Any]) -> Any:
    fn, bar = _progress(progress, unit)
    try:
        return run(fn)
    finally:
        if bar is not None:
            bar.close()


def defaults() -> Dict[str, Any]:
    """The default scenario with every field (what ``reinit defaults`` prints), as a dict."""
    return _core.defaults()


def describe(path: Optional[str] = None) -> Union[str, Dict[str, str]]:
    """The documentation of scenario fields.

    Without ``path``: the table of every field (default, unit, allowed range, description),
    as Markdown, which ``reinit defaults --describe`` prints. With a field path
    (``"model.joints.k_r"``, ``"pushes[0].force"``; list indices may be given or left out):
    that field's row as a dict. ``ConfigError`` names a path that is no field.
    """
    if path is None:
        return _core.fields_markdown()
    import re
    want = re.sub(r"\[\d+\]", "[]", path)
    for f in _core.fields():
        if f["path"] == want:
            return f
    raise ConfigError(f"{path}: no such scenario field (reinit.describe() lists them)")


def config(cfg: Config, set: Optional[Mapping[str, Any]] = None) -> Dict[str, Any]:
    """The config document as a command reads it: the file (or dict) with ``set=`` applied.

    Not validated (each command validates what it reads); :func:`scenario` validates a scenario.
    """
    return _core.config(_cfg(cfg), _sets(set))


def scenario(cfg: Config, set: Optional[Mapping[str, Any]] = None) -> Dict[str, Any]:
    """A scenario validated as ``reinit simulate`` reads it, with every default filled in."""
    return _core.scenario(_cfg(cfg), _sets(set))


def simulate(cfg: Config, set: Optional[Mapping[str, Any]] = None, *, trajectory: bool = True,
             bsps: bool = True, reuse_snapshot: bool = True) -> SimulateResult:
    """Run one scenario (``reinit simulate``).

    Returns a :class:`SimulateResult`: ``.summary`` (the CLI's JSON document as a dict),
    ``.result`` (its run summary), and with ``trajectory=True`` the decimated trajectory as
    NumPy arrays (``.trajectory["t"]``, ...; one array underneath, the columns are views) or
    ``.to_dataframe()``.

    The steady-gait snapshot a run starts from is walked to once per gait and kept
    (``reuse_snapshot``), so many runs of one gait with ``set=`` overrides of pushes or phi_c
    pay for it once; the result is the same bits as a fresh ``reinit simulate``.
    """
    doc, traj = _core.simulate(_cfg(cfg), _sets(set), trajectory, bsps, reuse_snapshot)
    return SimulateResult(doc, traj)


def snapshot(cfg: Config, set: Optional[Mapping[str, Any]] = None, *, stability: bool = False,
             dt_check: bool = False) -> Dict[str, Any]:
    """Walk to the steady gait (``reinit snapshot``); with ``stability=True`` also its Floquet
    multipliers and gait sensitivity norm (``reinit snapshot --stability``), with ``dt_check=True``
    the same at dt/2 and dt/4 with Richardson extrapolation (the block ``"numerical"``). A dict."""
    return _core.snapshot(_cfg(cfg), _sets(set), stability, dt_check)


def sweep(cfg: Config, set: Optional[Mapping[str, Any]] = None, *, threads: int = 0, engine: str = "batch",
          simd: str = "", shard: Optional[str] = None, journal: Optional[str] = None, no_prefix: bool = False,
          full: bool = False, progress: Progress = True) -> "xarray.Dataset":
    """Run a sweep (``reinit sweep``) and return its survival map as an ``xarray.Dataset``.

    One dimension per axis, named by the axis's name, with its values as the coordinate (units
    and field path in the coordinate's attributes); an axis group is one dimension with a
    coordinate per field. Each result column is a variable; ``outcome`` is a categorical
    variable (integer codes, ``flag_meanings`` its labels; :func:`outcome_labels` gives the
    names). A sampled sweep has one dimension ``sample`` with the axes as coordinates along it
    and its basin stability in the attributes; an adaptive map has a ``simulated`` mask.

    threads: 0 = all cores (or OMP_NUM_THREADS), as the CLI. engine: "batch" or "scalar".
    shard: "I/N" or "auto" (docs/cluster.md); the cells of other shards are missing (NaN,
    outcome -1) and ``in_shard`` marks this shard's. journal: a path where finished cells are
    kept as they finish: a run stopped by Ctrl-C resumes from it when called again (it stays
    after the run; delete it to start afresh). full: run every cell of an adaptive config.
    progress: True = a tqdm bar when tqdm is installed, a callable(done, total), or False.
    """
    doc = _with_progress(progress, "cell", lambda fn: _core.sweep(
        _cfg(cfg), _sets(set), threads, engine, simd, shard or "", journal or "", no_prefix, full, fn))
    return map_dataset(doc)


def critical(cfg: Config, set: Optional[Mapping[str, Any]] = None, *, threads: int = 0, engine: str = "batch",
             simd: str = "", shard: Optional[str] = None, journal: Optional[str] = None, no_prefix: bool = False,
             dt_check: bool = False, progress: Progress = True) -> CriticalCurve:
    """The boundary of walking along the critical axis at every point of the others
    (``reinit critical``), as a pandas DataFrame: one row per point, or one per walking band
    when the config asks for bands. ``.document`` holds the CLI's JSON; ``dt_check=True`` adds
    the search again at dt/2 (``--dt-check``: ``.document["numerical"]``, a ``shift_dt2`` column);
    the other options are those of :func:`sweep`."""
    doc = _with_progress(progress, "point", lambda fn: _core.critical(
        _cfg(cfg), _sets(set), threads, engine, simd, shard or "", journal or "", no_prefix, dt_check, fn))
    return curve_frame(doc)


def shock(cfg: Config, set: Optional[Mapping[str, Any]] = None, *, threads: int = 0, engine: str = "batch",
          simd: str = "", shard: Optional[str] = None, journal: Optional[str] = None, no_prefix: bool = False,
          progress: Progress = True):
    """The minimal fatal shock (``reinit shock``, docs/perturbations.md), as a pandas DataFrame:
    one row per surveyed direction (its unit vector by coordinate, the radius and its bracket,
    status, outcome). ``.document`` holds the CLI's report (``minimal``, ``refined``, the survey's
    curve). With ``shard`` the document is the survey's curve shard (merge, then the CLI's
    ``--survey``); the other options are those of :func:`sweep`."""
    doc = _with_progress(progress, "direction", lambda fn: _core.shock(
        _cfg(cfg), _sets(set), threads, engine, simd, shard or "", journal or "", no_prefix, fn))
    if doc.get("format") != "reinit-shock":
        return curve_frame(doc)
    return shock_frame(doc)


def mfpt(cfg: Config, set: Optional[Mapping[str, Any]] = None, *, threads: int = 0, engine: str = "batch",
         simd: str = "", shard: Optional[str] = None, journal: Optional[str] = None,
         progress: Progress = True) -> MfptResult:
    """The mean first-passage time under a random push process (``reinit mfpt``).

    Returns an :class:`MfptResult`: ``.steps`` and ``.seconds`` (estimate, ci95, se,
    restricted_to), ``.records`` (a DataFrame, one row per realisation), ``.km`` (the
    Kaplan–Meier table) and ``.report`` (the CLI's JSON)."""
    doc = _with_progress(progress, "realisation", lambda fn: _core.mfpt(
        _cfg(cfg), _sets(set), threads, engine, simd, shard or "", journal or "", fn))
    return mfpt_result(doc)


def optimize(cfg: Config, set: Optional[Mapping[str, Any]] = None, *, threads: int = 0, engine: str = "batch",
             simd: str = "", progress: Progress = True) -> Dict[str, Any]:
    """Search a phi_c schedule, or with ``"tune"`` a phi_c policy (``reinit optimize``).

    Returns the CLI's output document as a dict, with the found scenario (what ``--scenario``
    writes) under ``"found_scenario"``. A search that failed raises ``RuntimeError``."""
    doc, found, error = _with_progress(progress, "evaluation", lambda fn: _core.optimize(
        _cfg(cfg), _sets(set), threads, engine, simd, fn))
    if error:
        raise RuntimeError(f"optimize: {error}")
    doc["found_scenario"] = found
    return doc


def branch(cfg: Config, param: str, start: float, stop: float, steps: int,
           set: Optional[Mapping[str, Any]] = None, *, duration: float = 10.0,
           critical_phase: Optional[float] = None, critical_max: float = 400.0,
           critical_tolerance: float = 1.0, critical_duration: float = 0.1,
           journal: Optional[str] = None, progress: Progress = True) -> "pandas.DataFrame":
    """Follow the steady gait along one model parameter (``reinit branch``) from ``start`` to
    ``stop`` in ``steps`` intervals: a DataFrame, one row per value (speed, period, Floquet
    multipliers, and with ``critical_phase`` the critical push). ``.attrs["document"]`` holds
    the CLI's JSON. A journal is needed to resume (``journal=``; by default a temporary one)."""
    import tempfile
    tmp = None
    if journal is None:
        tmp = tempfile.TemporaryDirectory(prefix="reinit-branch-")
        journal = os.path.join(tmp.name, "branch.journal")
    try:
        doc = _with_progress(progress, "value", lambda fn: _core.branch(
            _cfg(cfg), _sets(set), param, float(start), float(stop), int(steps), journal, float(duration),
            critical_phase, float(critical_max), float(critical_tolerance), float(critical_duration), fn))
    finally:
        if tmp is not None:
            tmp.cleanup()
    return branch_frame(doc)


def policy_fit(map: Any) -> Dict[str, Any]:
    """A table phi_c policy from a force x phi_c (x phase) survival map (``reinit policy
    fit``): the map as a path, its JSON as a dict, or a Dataset from :func:`sweep`/:func:`load`."""
    if hasattr(map, "attrs") and "reinit_document" in getattr(map, "attrs", {}):
        map = json.loads(map.attrs["reinit_document"])
    return _core.policy_fit(os.fspath(map) if isinstance(map, (str, os.PathLike)) else map)


def write_map(map: Any, path: Union[str, "os.PathLike[str]"], format: str = "auto") -> None:
    """Write a survival map (a Dataset from :func:`sweep`/:func:`load`, or its JSON as a dict)
    as the CLI does: NetCDF-4 when ``path`` ends in ``.nc`` (or ``format="netcdf"``), else JSON;
    atomically. ``reinit merge``, ``reinit convert`` and :func:`load` read either."""
    if hasattr(map, "attrs") and "reinit_document" in getattr(map, "attrs", {}):
        map = json.loads(map.attrs["reinit_document"])
    _core.write_map(map, os.fspath(path), format)


def load(path: Union[str, "os.PathLike[str]"]) -> Any:
    """Any file the CLI writes, in the form the call that makes it returns: a survival map or
    shard map (JSON or NetCDF-4) as an xarray Dataset, a critical curve as a DataFrame, an mfpt report as
    an :class:`MfptResult`, a branch as a DataFrame, an optimize output, snapshot or
    simulate summary as a dict; a CSV as a DataFrame."""
    p = os.fspath(path)
    if p.endswith(".csv"):
        import pandas as pd
        return pd.read_csv(p)
    doc = _core.read_json(p)
    if not isinstance(doc, dict):
        return doc
    fmt = doc.get("format") or doc.get("kind")
    if fmt == "reinit-survival-map":
        return map_dataset(doc)
    if fmt == "reinit-critical-curve":
        return curve_frame(doc)
    if fmt == "reinit-mfpt":
        return mfpt_result(doc)
    if fmt == "reinit-branch":
        return branch_frame(doc)
    if "result" in doc and "config" in doc and "reinit_version" in doc:
        return SimulateResult(doc, None)
    return doc
