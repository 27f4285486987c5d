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
from typing import Callable

__all__ = ["Comparison", "Figure", "FigureRun", "all_figures", "get_figure", "register"]

OPTION_NAMES = ("omega", "zeta", "period")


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
        options: Which of ``omega``, ``zeta``, ``period`` ``run`` accepts.
        default_duration: Simulated time [s] when none is given.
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

    def __post_init__(self):
        if not re.fullmatch(r"[a-z0-9_]+", self.name):
            raise ValueError(f"name must be lower-case letters, digits and '_', got {self.name!r}")
        if isinstance(self.blocks, str) or not all(isinstance(b, str) for b in self.blocks):
            raise TypeError(f"blocks must be a tuple of block names, got {self.blocks!r}")
        unknown = set(self.options) - set(OPTION_NAMES)
        if unknown:
            raise ValueError(f"options must be among {OPTION_NAMES}, got {sorted(unknown)}")

    def given_options(self, options: dict) -> dict:
        """The options that are set (not None), checked against those the figure takes.

        Raises:
            ValueError: An option the figure does not take.
        """
        given = {k: v for k, v in options.items() if v is not None}
        unknown = set(given) - set(self.options)
        if unknown:
            takes = ", ".join(self.options) or "no options"
            raise ValueError(
                f"figure {self.name} does not take {', '.join(sorted(unknown))} (it takes {takes})")
        return given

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
    from pathlib import Path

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
