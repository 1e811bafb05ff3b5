"""Trishear fits (``tridem fit``): of point pairs, of horizon traces, of a run file's frames.

Every keyword is a ``tridem fit`` flag, its long name with ``_`` for ``-`` (``dip``, ``s``,
``free``, ``fix``, ``bounds``, ``ps_min``, ``robust``, ``evaluations``, ``starts``,
``global_points``, ``map_points``, ``profile_points``, ``increments``, ``seed``, ``profile_ps``,
``bootstrap``, ``bootstrap_seed``, ``bootstrap_method``, ``map``, ``output``, ``plot``,
``plot_map``, ``growth_traces``, ``growth_discs``, ``bed_elevations``, ``observe``, ``velocity``,
``store``), with the CLI's defaults. ``free`` takes a list or a comma string, ``fix`` a dict
``{"slip": 10}`` or a list ``["slip=10"]``, ``bounds`` a dict ``{"ps": (0, 5)}`` or a list
``["ps=0:5"]``, ``bed_elevations`` a dict ``{bed: elevation}`` or the CLI's text. Arrays given
in memory are handed to the CLI's own CSV reader through a temporary file (the values written
exactly, ``repr``), so they meet the same checks and messages as ``--pairs``/``--traces`` files.
"""
import json
import math
import os
import tempfile

import numpy as np

from . import _core

__all__ = ["FitResult", "pairs", "traces", "run_file", "read", "PARAMETERS"]

# The record's parameter keys (docs/fit.md "The fit record"), in fit::Param order.
PARAMETERS = ("ps", "apex_deg", "tip_x", "tip_y", "slip", "fault_deg", "s")


def _nan(v):
    return math.nan if v is None else v


def _array(values):
    return np.array([_nan(v) for v in values], dtype=float)


class FitResult:
    """One fit record: every field of ``tridem fit --json`` in :meth:`to_dict` (the same dict the
    CLI's JSON gives), the main ones as attributes: ``values``, ``sigmas``, ``bounds``, ``free``,
    ``at_bound``, ``intervals``, ``converged``, ``termination``, ``iterations``, ``rms``,
    ``n_obs``, ``minima``, ``ambiguous``, ``misfit_map``, ``ps_profile``, ``bootstrap``,
    ``seconds``; each parameter as an attribute too (``result.ps``, ``result.apex_deg``, ...)."""

    def __init__(self, record):
        self._record = record

    def to_dict(self):
        """The record as ``tridem fit --json`` writes it (NaN as None, JSON's null)."""
        return json.loads(json.dumps(self._record))

    def __getitem__(self, key):
        return self._record[key]

    def __contains__(self, key):
        return key in self._record

    def __getattr__(self, name):
        record = self.__dict__.get("_record")
        if record is not None and name in record:
            value = record[name]
            return _nan(value) if name in PARAMETERS or not isinstance(value, (dict, list)) \
                else value
        raise AttributeError(name)

    @property
    def values(self):
        """Best-fit (or fixed) value of every parameter, angles in degrees."""
        return {p: _nan(self._record.get(p, 1.0 if p == "s" else None)) for p in PARAMETERS}

    @property
    def sigmas(self):
        """One-sigma of each free parameter (NaN where unavailable)."""
        return {p: _nan(v) for p, v in self._record.get("sigma", {}).items()}

    @property
    def bounds(self):
        return {p: tuple(_array(v)) for p, v in self._record.get("bounds", {}).items()}

    @property
    def intervals(self):
        """Bootstrap percentile intervals per free parameter (``--bootstrap N``):
        ``{"ps": {"median": m, "ci68": (lo, hi), "ci95": (lo, hi)}, ...}``; empty without a
        bootstrap."""
        boot = self._record.get("bootstrap") or {}
        out = {}
        for p in ("ps", "apex_deg", "slip"):
            if isinstance(boot.get(p), dict):
                i = boot[p]
                out[p] = {"median": _nan(i.get("median")), "ci68": tuple(_array(i.get("ci68", []))),
                          "ci95": tuple(_array(i.get("ci95", [])))}
        return out

    @property
    def misfit_map(self):
        """The (p/s, apex) misfit map as arrays: ``ps`` (P,), ``apex_deg`` (A,), ``rms`` (P, A),
        ``minimum`` (dict); None without a map."""
        m = self._record.get("misfit_map")
        if not m:
            return None
        return {"ps": _array(m["ps"]), "apex_deg": _array(m["apex_deg"]),
                "rms": np.array([_array(r) for r in m["rms"]]).reshape(len(m["ps"]),
                                                                         len(m["apex_deg"])),
                "minimum": m.get("minimum"), "points": m.get("points"),
                "best_fit_rms": _nan(m.get("best_fit_rms"))}

    @property
    def ps_profile(self):
        """The p/s profile (``profile_ps``) as arrays ``ps``, ``rms``, ``cost``; None without."""
        p = self._record.get("ps_profile")
        if not p:
            return None
        return {"ps": _array(p["ps"]), "rms": _array(p["rms"]), "cost": _array(p["cost"]),
                "converged": list(p.get("converged", []))}

    def __repr__(self):
        v = self.values
        return (f"FitResult(ps={v['ps']:.4g}, apex_deg={v['apex_deg']:.4g}, "
                f"slip={v['slip']:.4g}, rms={_nan(self._record.get('rms')):.3g}, "
                f"converged={self._record.get('converged')})")


def _options(keywords):
    out = {}
    for key, value in keywords.items():
        if value is None:
            continue
        if key == "free" and isinstance(value, str):
            value = [v for v in value.split(",") if v]
        elif key == "fix" and isinstance(value, dict):
            value = [f"{k}={float(v)!r}" if v is not None else k for k, v in value.items()]
        elif key == "bounds" and isinstance(value, dict):
            value = [f"{k}={float(lo)!r}:{float(hi)!r}" for k, (lo, hi) in value.items()]
        elif key == "bed_elevations" and isinstance(value, dict):
            value = ",".join(f"{int(b)}={float(e)!r}" for b, e in value.items())
        elif key in ("free", "fix", "bounds"):
            value = list(value)
        elif isinstance(value, os.PathLike):  # output, plot, plot_map, run, pairs, ...
            value = os.fspath(value)
        out[key] = value
    return out


def _cell(v):
    v = float(v)
    return "" if math.isnan(v) else repr(v)


def _write_csv(path, columns):
    names = list(columns)
    data = [np.asarray(columns[n]).ravel() for n in names]
    lengths = {len(d) for d in data}
    if len(lengths) != 1:
        raise ValueError(f"columns = {dict(zip(names, map(len, data)))}: must have one length")
    with open(path, "w") as f:
        f.write(",".join(names) + "\n")
        for row in zip(*data):
            f.write(",".join(_cell(v) for v in row) + "\n")


def _traces_columns(table):
    if isinstance(table, dict):
        return table
    a = np.asarray(table, dtype=float)
    if a.ndim != 2 or a.shape[1] not in (3, 4):
        raise ValueError(f"traces = array of shape {a.shape}: must be (N, 3) bed,x,y or (N, 4) "
                         "bed,x,y,deposition_slip, or a dict of columns")
    names = ["bed", "x", "y", "deposition_slip"][: a.shape[1]]
    return {n: a[:, k] for k, n in enumerate(names)}


def _run(keywords, files):
    with tempfile.TemporaryDirectory(prefix="tridem-fit-") as tmp:
        for key, (name, columns) in files.items():
            path = os.path.join(tmp, name)
            _write_csv(path, columns)
            keywords[key] = path
        return FitResult(json.loads(_core.fit(_options(keywords))))


def _growth(keywords, files):
    g = keywords.get("growth_traces")
    if g is not None and not isinstance(g, (str, os.PathLike)):
        keywords.pop("growth_traces")
        files["growth_traces"] = ("growth-traces.csv", _traces_columns(g))
    elif g is not None:
        keywords["growth_traces"] = os.fspath(g)


def pairs(initial, observed=None, **keywords):
    """Fit point correspondences: ``initial`` and ``observed`` (N, 2) arrays (or ``initial`` a
    CSV path with columns x0,y0,x,y, as ``--pairs``)."""
    files = {}
    if observed is None:
        keywords["pairs"] = os.fspath(initial)
    else:
        a = np.asarray(initial, dtype=float)
        b = np.asarray(observed, dtype=float)
        if a.ndim != 2 or a.shape[1] != 2 or b.shape != a.shape:
            raise ValueError(f"pairs = arrays of shapes {a.shape} and {b.shape}: must both be "
                             "(N, 2)")
        files["pairs"] = ("pairs.csv", {"x0": a[:, 0], "y0": a[:, 1], "x": b[:, 0], "y": b[:, 1]})
    _growth(keywords, files)
    return _run(keywords, files)


def traces(table, **keywords):
    """Fit deformed horizons: a dict of columns ``bed``, ``x``, ``y`` (optional
    ``deposition_slip``: growth beds), an (N, 3) array bed,x,y, or a CSV path (``--traces``)."""
    files = {}
    if isinstance(table, (str, os.PathLike)):
        keywords["traces"] = os.fspath(table)
    else:
        files["traces"] = ("traces.csv", _traces_columns(table))
    _growth(keywords, files)
    return _run(keywords, files)


def run_file(path, frame="last", **keywords):
    """Fit a run file's frame(s) (``tridem fit RUN.h5 --frame F``): ``frame`` "last", a step,
    "all" or a list of steps. Stores the record in the run file as the CLI does unless
    ``store=False``."""
    if isinstance(frame, (list, tuple)):
        frame = ",".join(str(int(f)) for f in frame)
    keywords["run"] = os.fspath(path)
    keywords["frame"] = str(frame)
    files = {}
    _growth(keywords, files)
    return _run(keywords, files)


def read(file, step=None, group=None):
    """A stored record: a fit JSON file, the run file's fit of frame ``step`` or the HDF5 group
    ``group`` (e.g. "fit" of ``-o fit.h5``); None when there is none."""
    text = _core.read_fit(os.fspath(file), step, group)
    return FitResult(json.loads(text)) if text else None
