"""Run files (docs/run-file.md) and DEM simulations (``tridem simulate``).

``open(path)`` reads the header and every frame's attributes at once and a frame's arrays only
when asked for (``run.frames[-1].position``). ``simulate(config, output)`` runs
``tridem simulate`` with a config given as a dict of its TOML keys or a TOML file's path.
"""
import math
import os

from . import _core

__all__ = ["Run", "Frame", "open", "simulate", "config_toml"]


class Frame:
    """One stored frame: ``step``, ``slip``, ``time``, ``broken_bonds`` (read at open) and the
    arrays ``position``, ``velocity`` (N, 2), ``bond_intact`` (M,), ``hanging_wall_outline``,
    ``footwall_outline`` (P, 2), each read from the file on first access and kept."""

    _PARTS = ("position", "velocity", "bond_intact", "hanging_wall_outline", "footwall_outline")

    def __init__(self, run, info):
        self._run = run
        self._arrays = {}
        self.step = info["step"]
        self.slip = info["slip"]
        self.time = info["time"]
        self.broken_bonds = info["broken_bonds"]

    def __getattr__(self, name):
        if name in Frame._PARTS:
            arrays = self.__dict__["_arrays"]
            if name not in arrays:
                arrays[name] = self._run._file.frame_array(self.step, name)
            return arrays[name]
        raise AttributeError(name)

    def __repr__(self):
        return f"Frame(step={self.step}, slip={self.slip:.4g}, broken_bonds={self.broken_bonds})"


class _Frames:
    """The frames by index (``frames[-1]``, in step order) or ``frames.at(step)``."""

    def __init__(self, run):
        self._run = run
        self._steps = run._file.steps
        self._cache = {}

    def __len__(self):
        return len(self._steps)

    def __iter__(self):
        return (self[i] for i in range(len(self)))

    def __getitem__(self, index):
        return self.at(self._steps[index])

    def at(self, step):
        step = int(step)
        if step not in self._cache:
            self._cache[step] = Frame(self._run, self._run._file.frame_info(step))
        return self._cache[step]

    @property
    def steps(self):
        return list(self._steps)


class Run:
    """An open run file. ``attributes`` (dict: fault_dip_deg, breaking_strain, particles, steps,
    complete, config, ...), ``particles`` (radius, mass, kind, bed, initial_position, ...) and
    ``bonds`` (i, j, rest_length, break_step, ...) are read-only NumPy views of the header;
    ``tip`` the fault-tip track; ``frames``; ``window(a, b)`` a displacement window; ``fit(step)``
    the stored fit of a frame. Use as a context manager or call ``close()``."""

    def __init__(self, path):
        self._file = _core.RunFile(os.fspath(path))
        self.path = self._file.path
        self.attributes = self._file.attributes()
        self.particles = self._file.particles()
        self.bonds = self._file.bonds()
        self.tip = self._file.tip()
        self.frames = _Frames(self)
        self.windows = [tuple(w) for w in self._file.windows]

    def window(self, a, b):
        """The displacement window a_b, (N, 2)."""
        return self._file.window(int(a), int(b))

    def frame(self, frame="last"):
        """A frame by step or "last"."""
        return self.frames.at(self._file.resolve_frame(str(frame)))

    def horizons(self, step="last"):
        """The frame's pre-growth bed tops as ``tridem fit --observe horizons`` fits them: a
        traces table (``bed``, ``x``, ``y`` arrays) with ``elevation`` (dict: each bed's restored
        level), the input of :func:`tridem.fit.traces`."""
        return self._file.horizons(self._file.resolve_frame(str(step)))

    def fit(self, step="last"):
        """The fit stored for frame ``step`` (``tridem fit`` wrote it), or None."""
        from .fit import read
        return read(self.path, step=self._file.resolve_frame(str(step)))

    def close(self):
        self._file.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self):
        a = self.attributes
        return (f"Run({self.path!r}, {a['particles']} discs, {len(self.frames)} frames, "
                f"dip {a['fault_dip_deg']:g} deg, complete={a['complete']})")


def open(path):  # noqa: A001 (the module's verb, as h5py.File)
    """Open a run file (see :class:`Run`)."""
    return Run(path)


def _toml_value(v, key):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, (str, os.PathLike)):
        s = os.fspath(v)
        return '"' + s.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x, key) for x in v) + "]"
    if hasattr(v, "item"):  # NumPy scalars
        return _toml_value(v.item(), key)
    raise TypeError(f"config key {key!r}: a {type(v).__name__} is not a TOML value")


def config_toml(config):
    """A config dict as TOML text: top-level keys are ``tridem simulate``'s long flag names
    (``"breaking-strain": 0.05``), ``"layer"`` a list of dicts (``[[layer]]`` tables)."""
    lines, tables = [], []
    for key, value in config.items():
        if key == "layer" and isinstance(value, (list, tuple)) and \
                all(isinstance(t, dict) for t in value):
            tables = value
            continue
        lines.append(f'"{key}" = {_toml_value(value, key)}')
    for t in tables:
        lines.append("\n[[layer]]")
        lines += [f'"{k}" = {_toml_value(v, k)}' for k, v in t.items()]
    return "\n".join(lines) + "\n"


def simulate(config, output, progress=None, **overrides):
    """``tridem simulate``: ``config`` a dict of the config file's keys or a TOML file's path,
    ``overrides`` more keys (Python names, ``_`` for ``-``: ``threads=1``, ``progress_every=500``)
    that win over the file's as flags do. ``progress(step, steps, slip, broken_bonds)`` is
    called every ``progress-every`` steps; an exception it raises stops the run (no run file)
    and propagates. Writes ``output`` (and its XDMF sidecar) and returns it opened as a
    :class:`Run`."""
    if isinstance(config, (str, os.PathLike)):
        text_config = {"config": os.path.abspath(os.fspath(config))}
        source = os.fspath(config) + " (simulate)"
    elif isinstance(config, dict):
        text_config = dict(config)
        source = "config"
    else:
        raise TypeError("config must be a dict of TOML keys or a TOML file's path")
    for key, value in overrides.items():
        text_config[key.replace("_", "-")] = value
    if progress is not None and not callable(progress):
        raise TypeError("progress must be callable: progress(step, steps, slip, broken_bonds)")
    _core.simulate(config_toml(text_config), source, os.fspath(output), progress)
    return Run(output)
