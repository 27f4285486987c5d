# Logged signals and their files: Signal, SimulationResult, .npz and .csv written atomically and read back checked.
"""The named time series of a simulation run, and their files.

A :class:`SimulationResult` holds one :class:`Signal` per log, the run's final time and
the fraction of the run each actuator spent at its effort limit (``saturation``).  It saves
to one ``.npz`` file or to one ``.csv`` per signal; both are written atomically (a temporary
file, then a rename).  Signal names become file names only after :func:`check_signal_name`;
:meth:`SimulationResult.load_npz` refuses a file that is not a whole, consistent result with
one ValueError naming the file and what is wrong.
"""

from __future__ import annotations

import csv
import re
import zipfile
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._files import atomic_path

__all__ = ["Signal", "SimulationResult", "check_signal_name"]

_NAME_PART = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.+\- ]*")
_SATURATION_NAMES, _SATURATION_FRACTIONS = "saturation_names", "saturation_fractions"


def percent(fraction: float) -> str:
    """A fraction as a percentage for a message: two significant digits below 10 %, whole above.

    Args:
        fraction: The fraction, e.g. 0.0042 ("0.42") or 0.62 ("62").
    """
    value = 100 * float(fraction)
    return f"{value:.0f}" if value >= 9.5 else f"{value:.2g}"


def check_signal_name(name) -> str:
    """Returns ``name`` if it can be a file name inside a folder, or raises ValueError.

    A name is one or more parts joined by ``/`` (a part becomes a sub-folder); each part starts
    with a letter, digit or ``_`` and holds only letters, digits, ``_ . + -`` and spaces, so
    ``..``, an absolute path, a backslash or an empty part cannot make a file outside the folder.

    Args:
        name: The signal's name.

    Raises:
        ValueError: ``name`` is not a string, or would not stay inside the folder.
    """
    if not isinstance(name, str) or not name:
        raise ValueError(f"signal name must be a non-empty string, got {name!r}")
    if not all(_NAME_PART.fullmatch(part) for part in name.split("/")):
        raise ValueError(
            f"signal name {name!r} cannot be a file name inside the output folder: each '/'-separated "
            "part must start with a letter, digit or '_' and hold only letters, digits, '_', '.', "
            "'+', '-' and spaces (no '..', absolute path or backslash)")
    return name


@dataclass(frozen=True)
class Signal:
    """One logged signal: sample times and values, one column per label.

    Args:
        time: Sample times [s], shape (num_samples,).
        values: Samples, shape (num_samples, num_columns).
        labels: One name per column.
    """

    time: np.ndarray
    values: np.ndarray  # shape (num_samples, num_columns)
    labels: tuple[str, ...]

    def __getitem__(self, label: str) -> np.ndarray:
        """The column named ``label`` (e.g. ``"x_x"`` or ``"q[0]"``)."""
        try:
            return self.values[:, self.labels.index(label)]
        except ValueError:
            raise KeyError(f"no column {label!r}; the columns are {list(self.labels)}") from None

    def at(self, t) -> np.ndarray:
        """Values linearly interpolated at time(s) ``t``."""
        t = np.asarray(t, dtype=float)
        cols = [np.interp(t, self.time, self.values[:, j]) for j in range(self.values.shape[1])]
        return np.stack(cols, axis=-1)

    @property
    def final(self) -> np.ndarray:
        """The last sample (a copy)."""
        return self.values[-1].copy()

    def plot(self, columns=None, *, ax=None, units=None, ylabel=None, name=None):
        """Draws columns against time on ``ax``, labelled with their units; returns ``ax``.

        Args:
            columns: Column labels to draw (default: all).
            ax: A matplotlib Axes (default: a new pyplot figure's).
            units: One unit for every column (``"m"``) or ``{label: unit}``.
            ylabel: The y axis' label (default: the signal's name and the unit
                when all columns share one).
            name: The signal's name, for the default y label.

        Example::

            result["state"].plot(["x"], units={"x": "m"})
        """
        if ax is None:
            import matplotlib.pyplot as plt

            ax = plt.subplots()[1]
        columns = list(self.labels) if columns is None else [columns] if isinstance(columns, str) \
            else list(columns)
        unit_of = _units(units, columns)
        for label in columns:
            unit = unit_of.get(label)
            ax.plot(self.time, self[label], label=f"{label} [{unit}]" if unit else label)
        shared = {unit_of.get(label) for label in columns}
        unit = shared.pop() if len(shared) == 1 else None
        if ylabel is None:
            ylabel = " ".join(filter(None, [name or ", ".join(columns), f"[{unit}]" if unit else None]))
        ax.set_xlabel("time t [s]")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        if len(columns) > 1 or not ylabel.startswith(columns[0]):
            ax.legend(fontsize=8)
        return ax


@dataclass
class SimulationResult:
    """Named signals of one simulation run.

    Args:
        signals: ``{name: Signal}``, as :meth:`LoopBuilder.log` named them.
        final_time: The time the run ended at [s].
        saturation: ``{actuator name: fraction of the run}`` its command was at or beyond its
            effort limit, where the plant clamps it (empty when not watched).

    Example::

        result = loop.simulate(2.0, positions=[0.0])
        result["state"]["x"]          # one column of one signal
        result.save_npz("out/run")    # and SimulationResult.load_npz("out/run.npz")
    """

    signals: dict[str, Signal] = field(default_factory=dict)
    final_time: float = 0.0
    saturation: dict[str, float] = field(default_factory=dict)

    def __getitem__(self, name: str) -> Signal:
        try:
            return self.signals[name]
        except KeyError:
            raise KeyError(f"no signal {name!r}; logged are {sorted(self.signals)}") from None

    def __contains__(self, name: str) -> bool:
        return name in self.signals

    @property
    def names(self) -> list[str]:
        """The signals' names."""
        return list(self.signals)

    def plot(self, names=None, *, fig=None, units=None):
        """Draws each named signal on its own axes, one under the other; returns the Figure.

        Args:
            names: Signal names to draw (default: all).
            fig: A matplotlib Figure (default: a new pyplot figure).
            units: ``{signal name: units}``, each as :meth:`Signal.plot` takes them.

        Example::

            result.plot(["state", "force"], units={"state": {"x": "m", "xdot": "m/s"},
                                                   "force": "N"})
        """
        names = self.names if names is None else [names] if isinstance(names, str) else list(names)
        for name in names:
            self[name]  # an unknown name is a KeyError naming the logged ones
        if fig is None:
            import matplotlib.pyplot as plt

            fig = plt.figure(figsize=(7, 2.5 * len(names)))
        axes = fig.subplots(len(names), 1, sharex=True, squeeze=False)[:, 0]
        for ax, name in zip(axes, names):
            self[name].plot(ax=ax, units=(units or {}).get(name), name=name)
        return fig

    @property
    def saturated(self) -> dict[str, float]:
        """The actuators that reached their effort limit, with their fractions of the run."""
        return {name: frac for name, frac in self.saturation.items() if frac > 0}

    def save_npz(self, path) -> Path:
        """Saves every signal as ``<name>/time``, ``<name>/values``, ``<name>/labels``, atomically.

        The run's ``final_time`` is saved as ``final_time`` and the saturation as
        ``saturation_names`` and ``saturation_fractions``.  Like numpy, a ``.npz`` suffix is
        appended when ``path`` has none.

        Args:
            path: The file to write (its folder is created).

        Returns:
            The path of the written file.
        """
        path = Path(path)
        if path.suffix != ".npz":
            path = path.with_name(path.name + ".npz")
        path.parent.mkdir(parents=True, exist_ok=True)
        arrays = {"final_time": np.array(float(self.final_time)),
                  _SATURATION_NAMES: np.array(list(self.saturation), dtype=str),
                  _SATURATION_FRACTIONS: np.array(list(self.saturation.values()), dtype=float)}
        for name, s in self.signals.items():
            arrays[f"{check_signal_name(name)}/time"] = s.time
            arrays[f"{name}/values"] = s.values
            arrays[f"{name}/labels"] = np.array(s.labels, dtype=str)
        with atomic_path(path) as tmp, tmp.open("wb") as f:
            np.savez_compressed(f, **arrays)
        return path

    @classmethod
    def load_npz(cls, path) -> "SimulationResult":
        """Reads a file written by :meth:`save_npz`.

        Args:
            path: The ``.npz`` file.

        Raises:
            ValueError: The file is missing, empty, truncated, corrupted, not such a file, or its
                times, values and labels disagree in length (the message names the file).
        """
        try:
            data = np.load(path, allow_pickle=False)
            if not isinstance(data, np.lib.npyio.NpzFile):
                raise _NotAResult("it holds one array, not the named arrays of save_npz")
            with data:
                return _read_result(cls, data)
        except _NotAResult as err:
            raise ValueError(f"{path} is not a SimulationResult file: {err}") from None
        except (OSError, EOFError, zipfile.BadZipFile, zlib.error, ValueError, KeyError,
                TypeError) as err:
            what = " ".join(str(err).split()) or type(err).__name__
            raise ValueError(f"{path} cannot be read as a SimulationResult: "
                             f"{type(err).__name__}: {what}") from None

    def save_csv(self, directory) -> list[Path]:
        """Writes one ``<name>.csv`` per signal (a ``time`` column, then the labels), atomically.

        Args:
            directory: The folder (created); a name ``"a/b"`` writes ``a/b.csv`` inside it.

        Raises:
            ValueError: A signal name that would not stay inside ``directory``
                (see :func:`check_signal_name`).
        """
        directory = Path(directory)
        for name in self.signals:
            check_signal_name(name)
        directory.mkdir(parents=True, exist_ok=True)
        root = directory.resolve()
        paths = []
        for name, s in self.signals.items():
            p = directory / f"{name}.csv"
            if not p.resolve().is_relative_to(root):
                raise ValueError(f"signal name {name!r} would write {p.resolve()}, outside {root}")
            p.parent.mkdir(parents=True, exist_ok=True)
            with atomic_path(p) as tmp, tmp.open("w", newline="") as f:
                w = csv.writer(f)
                w.writerow(("time",) + s.labels)
                for t, row in zip(s.time, s.values):
                    w.writerow([repr(float(t))] + [repr(float(v)) for v in row])
            paths.append(p)
        return paths


class _NotAResult(Exception):
    """What makes a readable archive not a SimulationResult."""


def _read_result(cls, data) -> SimulationResult:
    """The SimulationResult held by the open archive ``data``, checked entry by entry."""
    keys = set(data.files)
    names = sorted({k.rsplit("/", 1)[0] for k in keys if "/" in k})
    run_keys = {"final_time", _SATURATION_NAMES, _SATURATION_FRACTIONS}
    foreign = sorted(k for k in keys if "/" not in k and k not in run_keys)
    if foreign or not (names or "final_time" in keys):
        raise _NotAResult(f"it holds {sorted(keys) or 'no arrays'}, not '<signal>/time', "
                          "'<signal>/values', '<signal>/labels' and 'final_time'")
    signals = {}
    for n in names:
        missing = [f for f in ("time", "values", "labels") if f"{n}/{f}" not in keys]
        extra = sorted(k for k in keys if k.startswith(f"{n}/") and k.rsplit("/", 1)[1]
                       not in ("time", "values", "labels"))
        if missing or extra:
            raise _NotAResult(f"signal {n!r} lacks {missing}" if missing else f"unknown arrays {extra}")
        time, values, labels = data[f"{n}/time"], data[f"{n}/values"], data[f"{n}/labels"]
        if time.ndim != 1 or values.ndim != 2 or labels.ndim != 1 or labels.dtype.kind != "U":
            raise _NotAResult(f"signal {n!r} has time of shape {time.shape}, values of shape "
                              f"{values.shape} and labels of shape {labels.shape} "
                              f"(expected (n,), (n, m) and (m,) strings)")
        if time.shape[0] != values.shape[0] or labels.shape[0] != values.shape[1]:
            raise _NotAResult(f"signal {n!r} has {time.shape[0]} times, values of shape "
                              f"{values.shape} and {labels.shape[0]} labels: they disagree in length")
        signals[n] = Signal(time.astype(float), values.astype(float), tuple(str(x) for x in labels))
    if "final_time" in keys:
        final = data["final_time"]
        if final.shape != () or final.dtype.kind != "f":
            raise _NotAResult(f"final_time is {final!r}, not one number")
        final = float(final)
    else:
        final = max((s.time[-1] for s in signals.values() if s.time.size), default=0.0)
    saturation = {}
    if _SATURATION_NAMES in keys or _SATURATION_FRACTIONS in keys:
        sat_names = data[_SATURATION_NAMES] if _SATURATION_NAMES in keys else np.array([])
        fractions = data[_SATURATION_FRACTIONS] if _SATURATION_FRACTIONS in keys else np.array([])
        if sat_names.ndim != 1 or fractions.ndim != 1 or sat_names.shape != fractions.shape:
            raise _NotAResult(f"{sat_names.size} saturation names against {fractions.size} fractions")
        saturation = {str(k): float(v) for k, v in zip(sat_names, fractions)}
    return cls(signals, final, saturation)


def _units(units, columns) -> dict:
    """``{column: unit}`` from one unit for all columns, a mapping, or None."""
    if units is None:
        return {}
    if isinstance(units, str):
        return {label: units for label in columns}
    if not hasattr(units, "get"):
        raise TypeError(f"units must be a string, a mapping or None, got {type(units).__name__}")
    return dict(units)
