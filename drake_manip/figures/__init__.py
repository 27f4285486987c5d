# The registry of the chapter's figures: each figure module registers a Figure.
"""The chapter's figures as runnable experiments.

Every module in this package defines one or more figures with
:func:`register`.  A figure's ``run(duration=None, **options)`` builds its
Diagram(s), simulates, and returns a :class:`FigureRun`: the Diagram to draw,
the named simulation results, the chapter's predictions against the
measurements, and a plot function.  :func:`drake_manip.figures.runner.run_figure`
writes a run's files (DOT, SVG, plot, logs, summary) under ``out/<name>/``.
"""

from __future__ import annotations

import importlib
import pkgutil
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

__all__ = ["Comparison", "Figure", "FigureEntry", "FigureRun",
           "Option", "all_figures", "catalogue", "entry_of", "get_figure", "register"]


@dataclass(frozen=True)
class Option:
    """A figure option of the command line (``--omega``, ``--mass-scale``, ...).

    Args:
        name: The keyword of ``Figure.run``, e.g. ``"mass_scale"``.
        unit: Its unit, "" for a pure number.
        low: The smallest value a figure accepts unless it states its own range.
        high: The largest value a figure accepts unless it states its own range.
        help: What it sets, with the chapter's equation.
    """

    name: str
    unit: str
    low: float
    high: float
    help: str

    @property
    def flag(self) -> str:
        """The command-line flag, e.g. ``--mass-scale``."""
        return "--" + self.name.replace("_", "-")


OPTIONS = {o.name: o for o in (
    Option("omega", "rad/s", 0.1, 100.0, "closed-loop natural frequency omega (7.27, 7.28)"),
    Option("zeta", "", 0.0, 10.0, "closed-loop damping ratio zeta (7.28)"),
    Option("period", "s", 1e-4, 0.5, "sampling period T of the controller, which holds its "
           "command between samples (section 7.4.1; default: a continuous law)"),
    Option("mass_scale", "", 0.1, 10.0, "model error: the controller's mass or mass matrix "
           "estimate is mass_scale times the true one, M^ = s M (7.65)"),
    Option("ki", "1/s^3", 0.0, 1e4, "integral gain k'_i of the unit-mass PID servo (7.43)"),
)}
"""Every figure option: a figure takes some of them (``Figure.options``)."""

OPTION_NAMES = tuple(OPTIONS)

MAX_DURATION = 100.0
"""The longest simulated time [s] a figure runs unless it states its own ``max_duration``."""


@dataclass(frozen=True)
class Comparison:
    """One line of the prediction-against-measurement table.

    Args:
        quantity: What is compared, e.g. "damped frequency omega_d [rad/s]".
        predicted: The chapter's value.
        measured: The simulation's value.
        tolerance: Allowed |measured - predicted| for relation "=".
        relation: "=" (within tolerance), "<" or ">" (measured against predicted).
        equation: The chapter equation the prediction comes from.
    """

    quantity: str
    predicted: float
    measured: float
    tolerance: float = 1e-6
    relation: str = "="
    equation: str = ""

    def __post_init__(self):
        if self.relation not in ("=", "<", ">"):
            raise ValueError(f"relation must be '=', '<' or '>', got {self.relation!r}")
        if not self.tolerance >= 0:
            raise ValueError(f"tolerance must be non-negative, got {self.tolerance!r}")

    @property
    def agrees(self) -> bool:
        # bool(): numpy scalars compare to numpy.bool_, which JSON cannot write.
        if self.relation == "<":
            return bool(self.measured < self.predicted)
        if self.relation == ">":
            return bool(self.measured > self.predicted)
        return bool(abs(self.measured - self.predicted) <= self.tolerance)

    def as_dict(self) -> dict:
        return dict(quantity=self.quantity, predicted=self.predicted, measured=self.measured,
                    tolerance=self.tolerance, relation=self.relation, equation=self.equation,
                    agrees=self.agrees)


@dataclass
class FigureRun:
    """What a figure's run returns.

    Args:
        diagram: The Diagram whose picture is the chapter's block diagram.
        results: Named :class:`~drake_manip.loops.simulation.SimulationResult` runs.
        comparisons: Predictions against measurements.
        plot: Draws the response into a matplotlib Figure.
        notes: Free text for the summary (settings used); :func:`~drake_manip.figures.runner.run_figure`
            adds ``"saturation"`` (a prediction that fails while actuators saturated) and
            ``"gain_limits"`` (user gains past a limit of section 7.4.1).
        attachments: Further files for the figure's folder, name -> text or bytes
            (e.g. ``"replay.html"``, a Meshcat replay).
    """

    diagram: object
    results: dict
    comparisons: list
    plot: Callable
    notes: dict = field(default_factory=dict)
    attachments: dict = field(default_factory=dict)

    @property
    def agrees(self) -> bool:
        """Every comparison agrees with the chapter's prediction."""
        return all(c.agrees for c in self.comparisons)

    @property
    def saturation(self) -> dict:
        """``{actuator name: largest fraction of a run}`` its command spent at its effort limit.

        Taken over every result (see
        :attr:`~drake_manip.loops.results.SimulationResult.saturation`); actuators that never
        reached their limit are left out.
        """
        worst: dict = {}
        for result in self.results.values():
            for name, fraction in getattr(result, "saturation", {}).items():
                if fraction > 0:
                    worst[name] = max(worst.get(name, 0.0), float(fraction))
        return worst


@dataclass(frozen=True)
class Figure:
    """A chapter figure: its identity and the function that reproduces it.

    Args:
        name: Short name used on the command line and as the output folder,
            e.g. "fig7_09".
        number: The chapter's figure number(s), e.g. "7.9" or "7.5-7.8".
        title: One line saying what the figure shows.
        section: The chapter section, e.g. "7.3".
        equations: Equation numbers the figure reproduces.
        run: ``run(duration=None, **options) -> FigureRun``.
        options: Which of :data:`OPTIONS` (``omega``, ``zeta``, ``period``,
            ``mass_scale``, ``ki``) ``run`` accepts.
        default_duration: Simulated time [s] when none is given.
        min_duration: The shortest simulated time [s] for which its predictions
            are meaningful; a shorter one is refused by :meth:`check_duration`.
        max_duration: The longest simulated time [s] it accepts.
        ranges: ``(option, low, high)`` triples narrowing :data:`OPTIONS`' ranges
            to where the figure's predictions hold.
        diagram: ``diagram(**options) -> Diagram``, the figure's Diagram built
            without simulating it (optional: without it the picture comes from
            a short run).
        blocks: The names of the blocks its control-structure picture draws,
            read off the chapter's figure (references, controllers, actuator,
            plant; logs and wiring are not blocks of the chapter's figure).
    """

    name: str
    number: str
    title: str
    section: str
    equations: tuple
    run: Callable
    options: tuple = ()
    default_duration: float = 5.0
    diagram: Callable | None = None
    blocks: tuple = ()
    min_duration: float = 0.01
    max_duration: float = MAX_DURATION
    ranges: tuple = ()

    def __post_init__(self):
        if not re.fullmatch(r"[a-z0-9_]+", self.name):
            raise ValueError(f"name must be lower-case letters, digits and '_', got {self.name!r}")
        if isinstance(self.blocks, str) or not all(isinstance(b, str) for b in self.blocks):
            raise TypeError(f"blocks must be a tuple of block names, got {self.blocks!r}")
        _check_identity(self)

    def option_range(self, name: str) -> tuple:
        """``(low, high)``: the values of option ``name`` the figure accepts.

        Args:
            name: One of :data:`OPTION_NAMES`.
        """
        return _option_range(self, name)

    def check_duration(self, duration) -> float:
        """``duration`` [s] (the default when None), refused outside [min_duration, max_duration].

        Args:
            duration: Simulated time [s], or None for ``default_duration``.

        Raises:
            ValueError: A duration the figure's predictions cannot use, or beyond its maximum.
        """
        return _check_duration(self, duration)

    def given_options(self, options: dict) -> dict:
        """The options that are set (not None), checked against those the figure takes and their ranges.

        Args:
            options: Option name -> value or None.

        Raises:
            ValueError: An option the figure does not take, or a value outside its range.
        """
        return _given_options(self, options)

    @property
    def sort_key(self):
        """Chapter order: the section, then the figure number, then the name.

        The section comes first because some entries are numbered by their
        section ("7.4.1") and others by their figure ("7.5-7.8", drawn in
        section 7.2).  Each part is a tuple of its own, so "7.9" and
        "7.9-7.10" compare as (7, 9) < (7, 9, 7, 10).
        """
        def numbers(text):
            return tuple(int(x) for x in re.findall(r"\d+", text))

        return (numbers(self.section), numbers(self.number), self.name)


@dataclass(frozen=True)
class FigureEntry:
    """A figure's identity and options as its module states them, read without importing it.

    Args:
        name, number, title, section, equations, options, default_duration, min_duration,
            max_duration, ranges: As in :class:`Figure`.
        module: The figure module that registers it (``"pd_goal"``).
    """

    name: str
    number: str
    title: str
    section: str
    equations: tuple
    options: tuple = ()
    default_duration: float = 5.0
    min_duration: float = 0.01
    max_duration: float = MAX_DURATION
    ranges: tuple = ()
    module: str = ""

    sort_key = Figure.sort_key
    option_range = Figure.option_range
    check_duration = Figure.check_duration
    given_options = Figure.given_options


def _check_identity(figure):
    unknown = set(figure.options) - set(OPTION_NAMES)
    if unknown:
        raise ValueError(f"options must be among {OPTION_NAMES}, got {sorted(unknown)}")
    if not 0 < figure.min_duration <= figure.default_duration <= figure.max_duration:
        raise ValueError(f"figure {figure.name}: 0 < min_duration <= default_duration <= "
                         f"max_duration must hold, got {figure.min_duration!r}, "
                         f"{figure.default_duration!r}, {figure.max_duration!r}")
    for item in figure.ranges:
        if len(item) != 3 or item[0] not in figure.options or not item[1] <= item[2]:
            raise ValueError(f"figure {figure.name}: ranges must be (option, low, high) with low "
                             f"<= high for options it takes, got {item!r}")


def _option_range(figure, name: str) -> tuple:
    if name not in OPTIONS:
        raise ValueError(f"option must be one of {OPTION_NAMES}, got {name!r}")
    for option, low, high in figure.ranges:
        if option == name:
            return float(low), float(high)
    return OPTIONS[name].low, OPTIONS[name].high


def _check_duration(figure, duration) -> float:
    if duration is None:
        return float(figure.default_duration)
    if isinstance(duration, bool) or not isinstance(duration, (int, float)) or duration != duration:
        raise ValueError(f"figure {figure.name}: duration must be a number of seconds, got "
                         f"{duration!r}")
    if duration < figure.min_duration:
        raise ValueError(f"figure {figure.name}: duration {duration:g} s is too short for its "
                         f"predictions (at least {figure.min_duration:g} s, up to "
                         f"{figure.max_duration:g} s)")
    if duration > figure.max_duration:
        raise ValueError(f"figure {figure.name}: duration {duration:g} s is beyond its maximum "
                         f"{figure.max_duration:g} s (at least {figure.min_duration:g} s)")
    return float(duration)


def _given_options(figure, options: dict) -> dict:
    given = {k: v for k, v in options.items() if v is not None}
    unknown = set(given) - set(figure.options)
    if unknown:
        takes = ", ".join(figure.options) or "no options"
        raise ValueError(
            f"figure {figure.name} does not take {', '.join(sorted(unknown))} (it takes {takes})")
    for name, value in given.items():
        low, high = _option_range(figure, name)
        if not (isinstance(value, (int, float)) and low <= value <= high):
            unit = f" {OPTIONS[name].unit}" if OPTIONS[name].unit else ""
            raise ValueError(f"figure {figure.name} takes {name} in [{low:g}, {high:g}]{unit}, "
                             f"got {value!r}")
    return given


_REGISTRY: dict[str, Figure] = {}


def register(figure: Figure) -> Figure:
    """Adds a figure to the registry (each name once)."""
    if figure.name in _REGISTRY and _REGISTRY[figure.name] is not figure:
        raise ValueError(f"a figure named {figure.name!r} is registered already")
    _REGISTRY[figure.name] = figure
    return figure


def _figure_modules() -> list[str]:
    return [info.name for info in pkgutil.iter_modules(__path__)
            if info.name not in ("runner",) and not info.name.startswith("_")]


def _load_all():
    for name in _figure_modules():
        importlib.import_module(f"{__name__}.{name}")


def _module_registering(name: str) -> str | None:
    """The figure module whose source registers a ``Figure(name=<name>, ...)``, read without importing it."""
    import ast

    for module in _figure_modules():
        source = Path(__path__[0], f"{module}.py")
        if not source.is_file() or f'"{name}"' not in (text := source.read_text()):
            continue
        for node in ast.walk(ast.parse(text)):
            if (isinstance(node, ast.Call) and getattr(node.func, "id", None) == "Figure"
                    and any(k.arg == "name" and isinstance(k.value, ast.Constant)
                            and k.value.value == name for k in node.keywords)):
                return module
    return None


def all_figures() -> list[Figure]:
    """Every registered figure, in chapter order."""
    _load_all()
    return sorted(_REGISTRY.values(), key=lambda f: f.sort_key)


def catalogue() -> list[FigureEntry]:
    """Every figure's :class:`FigureEntry`, in chapter order, read from the figure modules' source.

    No figure module is imported (so no Drake): the ``Figure(...)`` calls of each module are
    read with :mod:`ast`; a module whose call is not literal is imported and its registered
    figures read.  Figures registered from elsewhere (``register``) are included.
    """
    from ._catalogue import read_entries

    entries = {}
    for module in _figure_modules():
        found = read_entries(Path(__path__[0], f"{module}.py"), module)
        if found is None:  # not literal: the module itself says
            importlib.import_module(f"{__name__}.{module}")
            found = [entry_of(f) for f in _REGISTRY.values()
                     if f.run.__module__ == f"{__name__}.{module}"]
        entries.update((e.name, e) for e in found)
    for figure in _REGISTRY.values():
        entries.setdefault(figure.name, entry_of(figure))
    return sorted(entries.values(), key=lambda e: e.sort_key)


def entry_of(figure: Figure) -> FigureEntry:
    """The :class:`FigureEntry` of a registered figure.

    Args:
        figure: The :class:`Figure`.
    """
    return FigureEntry(figure.name, figure.number, figure.title, figure.section,
                       tuple(figure.equations), tuple(figure.options), figure.default_duration,
                       figure.min_duration, figure.max_duration, tuple(figure.ranges),
                       getattr(figure.run, "__module__", "").rsplit(".", 1)[-1])


def get_figure(name: str) -> Figure:
    """The figure called ``name`` (e.g. "fig7_09").

    Raises:
        ValueError: No such figure; the message lists the figures there are.
    """
    if name not in _REGISTRY and (module := _module_registering(name)) is not None:
        importlib.import_module(f"{__name__}.{module}")  # only the module that holds it
    if name not in _REGISTRY:
        _load_all()
    try:
        return _REGISTRY[name]
    except KeyError:
        names = ", ".join(f.name for f in all_figures())
        raise ValueError(f"unknown figure {name!r}; the figures are: {names}") from None
