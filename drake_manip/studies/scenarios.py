# Scenarios: named loop builders whose arguments are plain values, and their registry.
"""Scenarios: the loops a study runs, each a named builder of plain values.

A :class:`Scenario` is a function that builds a
:class:`~drake_manip.loops.ControlLoop` from plain values (numbers, names,
booleans), with its :class:`Parameter` list (units, ranges, defaults).  A
parameter is *structural* when changing it means building another Diagram
(gains, masses, a sampling period), or a *context* parameter that the
scenario's ``prepare`` function sets in the Context of an already built
Diagram (an initial state).  Workers rebuild a Diagram from the recipe
(scenario name and values); a worker reuses a built Diagram for every run
whose structural values agree.

Register a builder with :func:`scenario`::

    @scenario("my_servo", parameters=[Parameter("omega", "rad/s", 10.0, low=0.0)],
              duration=2.0)
    def my_servo(omega):
        return build_one_dof_loop(controller="servo", omega=omega, desired=1.0,
                                  primitives=True)

The builder's loop logs ``state`` (positions, then velocities) and
``desired`` (the same layout); a ``force`` or ``tau`` log gives the torque
metrics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable

__all__ = ["Parameter", "Scenario", "get_scenario", "scenario", "scenario_names"]

_KINDS = (float, int, str, bool)


@dataclass(frozen=True)
class Parameter:
    """One argument of a scenario.

    Args:
        name: The builder's keyword.
        unit: Its unit ("rad/s", "s", "1" for a pure number, "" for a name).
        default: The value used when a study does not give one.
        low, high: The admissible interval of a number (inclusive; None: open).
        choices: The admissible names of a name parameter.
        structural: True when a new value needs a new Diagram; False when
            ``prepare`` sets it in the Context.
        doc: What it is, in a few words.
    """

    name: str
    unit: str
    default: Any
    low: float | None = None
    high: float | None = None
    choices: tuple = ()
    structural: bool = True
    doc: str = ""

    def check(self, value):
        """The value, checked against the kind, interval and choices.

        Raises:
            ValueError: A value of the wrong kind or outside the admissible values.
        """
        if self.choices:
            if value not in self.choices:
                raise ValueError(f"parameter {self.name} must be one of {list(self.choices)}, "
                                 f"got {value!r}")
            return value
        if isinstance(self.default, bool):
            if not isinstance(value, bool):
                raise ValueError(f"parameter {self.name} must be true or false, got {value!r}")
            return value
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f"parameter {self.name} [{self.unit}] must be a number, got {value!r}")
        value = float(value)
        if not math.isfinite(value):
            raise ValueError(f"parameter {self.name} must be finite, got {value!r}")
        if (self.low is not None and value < self.low) or (self.high is not None and value > self.high):
            raise ValueError(f"parameter {self.name} [{self.unit}] must lie in {self.range_text()}, "
                             f"got {value:g}")
        return value

    def range_text(self) -> str:
        if self.choices:
            return "{" + ", ".join(str(c) for c in self.choices) + "}"
        if isinstance(self.default, bool):
            return "{true, false}"
        lo = "-inf" if self.low is None else f"{self.low:g}"
        hi = "inf" if self.high is None else f"{self.high:g}"
        return f"[{lo}, {hi}]"


@dataclass(frozen=True)
class Scenario:
    """A named loop builder of plain values.

    Args:
        name: The registry name.
        builder: ``builder(**structural_values) -> ControlLoop``.
        parameters: The :class:`Parameter` list.
        duration: The default simulated time [s].
        prepare: ``prepare(loop, context, values, rng)`` sets the context
            parameters (and any noise, from ``rng``) in a fresh root Context.
        simulate: Keyword arguments of :meth:`~drake_manip.loops.ControlLoop.simulate`.
        design: ``design(values) -> (omega, zeta)`` of the designed loop, or None.
        metrics: ``metrics(loop, result, values) -> dict`` of the scenario's own metrics.
        boundary: ``boundary(x, y, values) -> list of (label, xs, ys)``: the analytic
            stability boundaries in the plane of parameters ``x``, ``y`` (an empty
            list where the scenario knows none).
        doc: One line on what the scenario is.
    """

    name: str
    builder: Callable
    parameters: tuple[Parameter, ...]
    duration: float = 3.0
    prepare: Callable | None = None
    simulate: dict = field(default_factory=dict)
    design: Callable | None = None
    metrics: Callable | None = None
    boundary: Callable | None = None
    doc: str = ""

    def parameter(self, name: str) -> Parameter:
        for p in self.parameters:
            if p.name == name:
                return p
        raise ValueError(f"scenario {self.name!r} has no parameter {name!r} "
                         f"(its parameters: {', '.join(p.name for p in self.parameters)})")

    @property
    def defaults(self) -> dict:
        return {p.name: p.default for p in self.parameters}

    def structural(self, values: dict) -> dict:
        """The structural values (the builder's arguments)."""
        return {p.name: values[p.name] for p in self.parameters if p.structural}

    def boundaries(self, x: str, y: str, values: dict) -> list:
        return list(self.boundary(x, y, values)) if self.boundary is not None else []


_REGISTRY: dict[str, Scenario] = {}


def scenario(name: str, *, parameters, duration: float = 3.0, prepare=None, simulate=None,
             design=None, metrics=None, boundary=None, doc: str | None = None):
    """Registers the decorated builder as the scenario ``name``.

    Args:
        name: The registry name (a new name, or the same builder registered again).
        parameters: The :class:`Parameter` list; the builder takes the
            structural ones as keywords.
        duration, prepare, simulate, design, metrics, boundary: As :class:`Scenario`.
        doc: One line (default: the first line of the builder's docstring).

    Raises:
        ValueError: A name taken by another builder, a parameter named twice.
    """
    params = tuple(parameters)
    names = [p.name for p in params]
    if len(set(names)) != len(names):
        raise ValueError(f"scenario {name!r}: a parameter is named twice in {names}")
    for p in params:
        p.check(p.default)

    def register(builder):
        if name in _REGISTRY and _REGISTRY[name].builder.__qualname__ != builder.__qualname__:
            raise ValueError(f"a scenario named {name!r} is registered already")
        line = doc if doc is not None else (builder.__doc__ or "").strip().split("\n")[0]
        _REGISTRY[name] = Scenario(name, builder, params, float(duration), prepare,
                                   dict(simulate or {}), design, metrics, boundary, line)
        return builder

    return register


def get_scenario(name) -> Scenario:
    """The registered scenario ``name`` (a :class:`Scenario` is returned as is).

    Raises:
        ValueError: An unknown name.
    """
    if isinstance(name, Scenario):
        return name
    from . import builtin  # noqa: F401  (registers the package's scenarios)

    try:
        return _REGISTRY[name]
    except KeyError:
        raise ValueError(f"unknown scenario {name!r} (the scenarios: {', '.join(scenario_names())})") from None


def scenario_names() -> list[str]:
    """The registered scenarios' names, sorted."""
    from . import builtin  # noqa: F401

    return sorted(_REGISTRY)
