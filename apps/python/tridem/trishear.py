"""Trishear forward and backward models (``tridem trishear``), NumPy arrays in and out.

Keywords are the CLI's flags: ``dip`` [deg] in (0, 90], ``ps`` (p/s >= 0), ``apex`` [deg] in
(0, 180), ``slip`` [length] (> 0 reverse, < 0 normal; with ``sense`` its magnitude), ``s``
(concentration factor, default 1), ``tip`` (x, y, default (0, 0)), ``sense`` ("reverse" or
"normal"), ``increments`` (default 100), growth strata ``growth_beds`` ("S1:Y1,S2:Y2" or a list of
(slip, level) pairs) or ``growth_rate`` with ``growth_every``; flat beds ``beds`` sampled over
``x_range`` (default (-50, 50)) every ``dx`` (default 1).
"""
import numpy as np

from . import _core

__all__ = ["Model", "forward", "backward", "model"]


class Model:
    """The points moved: ``initial`` and ``final`` (N, 2) arrays, ``bed`` (N,), and with growth
    strata ``growth_deposited``, ``growth_deformed`` (G, 2), ``growth_bed`` and
    ``deposition_slip`` (G,); ``slip`` (signed) and ``final_tip`` (x, y)."""

    def __init__(self, arrays, backward):
        self.backward = backward
        self.initial = arrays["initial"]
        self.final = arrays["final"]
        self.bed = arrays["bed"]
        self.slip = arrays["slip"]
        self.final_tip = arrays["final_tip"]
        self.growth_deposited = arrays.get("growth_deposited")
        self.growth_deformed = arrays.get("growth_deformed")
        self.growth_bed = arrays.get("growth_bed")
        self.deposition_slip = arrays.get("deposition_slip")

    def __len__(self):
        return len(self.bed)

    def traces(self):
        """The deformed points as a traces table (dict of columns bed, x, y; growth beds with
        their deposition_slip, pre-growth NaN), the input of :func:`tridem.fit.traces`."""
        if self.backward:
            raise ValueError("traces = backward model: the traces of a forward model only")
        bed, xy = self.bed, self.final
        slip = np.full(len(bed), np.nan)
        if self.growth_bed is not None:
            bed = np.concatenate([bed, self.growth_bed])
            xy = np.vstack([xy, self.growth_deformed])
            slip = np.concatenate([slip, self.deposition_slip])
        table = {"bed": np.asarray(bed), "x": xy[:, 0], "y": xy[:, 1]}
        if self.growth_bed is not None:
            table["deposition_slip"] = slip
        return table

    def pairs(self):
        """(initial, final) point pairs, the input of :func:`tridem.fit.pairs`."""
        return (self.final, self.initial) if self.backward else (self.initial, self.final)


def _growth_text(growth_beds):
    if growth_beds is None:
        return ""
    if isinstance(growth_beds, str):
        return growth_beds
    return ",".join(f"{float(s)!r}:{float(y)!r}" for s, y in growth_beds)


def model(points=None, *, bed=None, beds=None, dip, ps, apex, slip, s=1.0, tip=(0.0, 0.0),
          sense=None, increments=100, backward=False, x_range=(-50.0, 50.0), dx=1.0,
          growth_beds=None, growth_rate=None, growth_every=None):
    """``tridem trishear`` in memory: ``points`` (N, 2) with optional ``bed`` (N,) ints, or flat
    ``beds`` (elevations); moved forward, or restored with ``backward=True``."""
    if points is not None:
        points = np.ascontiguousarray(points, dtype=np.float64)
    if bed is not None:
        bed = [int(b) for b in np.asarray(bed).ravel()]
    arrays = _core.trishear_model(
        points, bed, [] if beds is None else [float(b) for b in beds], dip=dip, ps=ps, apex=apex,
        slip=slip, s=s, tip=list(tip), sense=sense, increments=increments, backward=backward,
        x_range=list(x_range), dx=dx, growth_beds=_growth_text(growth_beds),
        growth_rate=growth_rate, growth_every=growth_every)
    return Model(arrays, backward)


def forward(points=None, **keywords):
    """Forward model (see :func:`model`): ``forward(beds=[2, 4], dip=30, ps=1.5, apex=60,
    slip=10).final``."""
    return model(points, backward=False, **keywords)


def backward(points, **keywords):
    """Restore deformed ``points`` (N, 2) through the same fold (see :func:`model`):
    ``backward(m.final, bed=m.bed, ...).final`` gives back ``m.initial``."""
    return model(points, backward=True, **keywords)
