# The values a study gives its parameters: grids, lists, fixed values and distributions.
"""Parameter values of a study: grids to sweep and distributions to sample.

A study parameter is one of

- :class:`Grid`: a list of values, swept (every combination of the grids is a
  run): ``"2:40:20"`` (20 values from 2 to 40, linear), ``"1e-3..1e-1:15"``
  (15 values, logarithmic), ``"0.8,1.0,1.2"`` (a list), ``"5"`` (one value),
  ``"pd,servo"`` (names);
- :class:`Uniform` or :class:`Normal`: a distribution, sampled once per
  Monte Carlo run: ``"uniform(0.8,1.2)"``, ``"normal(0,0.01)"``.

:func:`parse_values` reads the text form (the command line's
``--param NAME=VALUES``); Python callers may also give numbers, lists or the
objects themselves.

Example::

    >>> parse_values("omega", "2:40:20").values[:2]
    (2.0, 4.0)
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

__all__ = ["Distribution", "Grid", "Normal", "Uniform", "parse_values"]


@dataclass(frozen=True)
class Grid:
    """Values swept one after the other.

    Args:
        values: The values (numbers, names or booleans), at least one.
        text: The specification they were read from (kept in ``study.json``).
    """

    values: tuple
    text: str = ""

    def __post_init__(self):
        if len(self.values) == 0:
            raise ValueError(f"an empty range of values: {self.text or self.values!r}")

    def spec(self) -> str:
        return self.text or ",".join(str(v) for v in self.values)


class Distribution:
    """A distribution a Monte Carlo run samples a value from."""

    def sample(self, rng: np.random.Generator) -> float:
        raise NotImplementedError

    def support(self) -> tuple[float, float]:
        """The interval the samples lie in."""
        raise NotImplementedError


@dataclass(frozen=True)
class Uniform(Distribution):
    """Uniform on [low, high)."""

    low: float
    high: float

    def __post_init__(self):
        if not (math.isfinite(self.low) and math.isfinite(self.high)) or self.high <= self.low:
            raise ValueError(f"uniform(low, high) needs finite low < high, got "
                             f"uniform({self.low:g}, {self.high:g})")

    def sample(self, rng):
        return float(rng.uniform(self.low, self.high))

    def support(self):
        return (self.low, self.high)

    def spec(self) -> str:
        return f"uniform({self.low!r},{self.high!r})"


@dataclass(frozen=True)
class Normal(Distribution):
    """Normal with mean ``mean`` and standard deviation ``std`` (>= 0)."""

    mean: float
    std: float

    def __post_init__(self):
        if not (math.isfinite(self.mean) and math.isfinite(self.std)) or self.std < 0:
            raise ValueError(f"normal(mean, std) needs a finite mean and std >= 0, got "
                             f"normal({self.mean:g}, {self.std:g})")

    def sample(self, rng):
        return float(rng.normal(self.mean, self.std))

    def support(self):
        return (-math.inf, math.inf) if self.std > 0 else (self.mean, self.mean)

    def spec(self) -> str:
        return f"normal({self.mean!r},{self.std!r})"


_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_LINEAR = re.compile(rf"^({_NUMBER}):({_NUMBER}):(\d+)$")
_LOG = re.compile(rf"^({_NUMBER})\.\.({_NUMBER}):(\d+)$")
_DIST = re.compile(r"^([a-z_]+)\((.*)\)$")
_DISTRIBUTIONS = {"uniform": Uniform, "normal": Normal}


def _scalar(text: str):
    low = text.lower()
    if low in ("true", "false"):
        return low == "true"
    try:
        value = float(text)
    except ValueError:
        if re.fullmatch(r"[A-Za-z_][A-Za-z0-9_.-]*", text):
            return text
        raise ValueError(f"not a number or a name: {text!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"not a finite number: {text!r}")
    return value


def _count(name, text, num):
    n = int(num)
    if n < 1:
        raise ValueError(f"parameter {name}: an empty range {text!r} (the count must be >= 1)")
    return n


def parse_values(name: str, spec):
    """The :class:`Grid` or :class:`Distribution` a specification stands for.

    Args:
        name: The parameter's name (for the error messages).
        spec: Text (see the module docstring), a number, a name, a list of
            values, a :class:`Grid` or a :class:`Distribution`.

    Raises:
        ValueError: A specification that cannot be read, an empty range, a
            distribution that cannot be sampled.
    """
    if isinstance(spec, (Grid, Distribution)):
        return spec
    if isinstance(spec, (list, tuple, np.ndarray)):
        values = tuple(v.item() if isinstance(v, np.generic) else v for v in spec)
        if not values:
            raise ValueError(f"parameter {name}: an empty list of values")
        return Grid(values)
    if isinstance(spec, (bool, int, float, np.generic)) and not isinstance(spec, str):
        return Grid((float(spec) if not isinstance(spec, bool) else spec,))
    if not isinstance(spec, str) or not spec.strip():
        raise ValueError(f"parameter {name}: give values as text, a number or a list, got {spec!r}")
    text = spec.replace(" ", "")
    m = _LINEAR.match(text)
    if m:
        a, b, n = float(m[1]), float(m[2]), _count(name, text, m[3])
        return Grid(tuple(float(v) for v in np.linspace(a, b, n)), text)
    m = _LOG.match(text)
    if m:
        a, b, n = float(m[1]), float(m[2]), _count(name, text, m[3])
        if a <= 0 or b <= 0:
            raise ValueError(f"parameter {name}: a logarithmic range needs positive ends, got {text!r}")
        return Grid(tuple(float(v) for v in np.geomspace(a, b, n)), text)
    m = _DIST.match(text)
    if m:
        kind = _DISTRIBUTIONS.get(m[1])
        if kind is None:
            raise ValueError(f"parameter {name}: unknown distribution {m[1]!r} "
                             f"(known: {', '.join(_DISTRIBUTIONS)})")
        try:
            args = [float(a) for a in m[2].split(",")]
        except ValueError:
            raise ValueError(f"parameter {name}: the arguments of {text!r} must be numbers") from None
        if len(args) != 2:
            raise ValueError(f"parameter {name}: {m[1]} takes two numbers, got {text!r}")
        try:
            return kind(*args)
        except ValueError as err:
            raise ValueError(f"parameter {name}: {err}") from None
    try:
        values = tuple(_scalar(v) for v in text.split(","))
    except ValueError as err:
        raise ValueError(f"parameter {name}: cannot read {spec!r}: {err}") from None
    if "" in text.split(","):
        raise ValueError(f"parameter {name}: an empty value in {spec!r}")
    return Grid(values, text)
