# The bad values and the machinery of the API probe: kinds of bad value, table rows, the alarm, finite results.
"""What :mod:`test_probe_api` builds its cases from.

- :data:`BAD`: the bad values by kind, and the groups of kinds an argument refuses (``REAL``:
  any finite real; ``POSITIVE``; ``PERIOD``: a period, refused below 1 us; ``VECTOR``; ``OBJECT``);
- :class:`Row`: one argument of one callable and the kinds invalid for it;
- :func:`call_spoiled`: the callable with that argument spoiled, under a :data:`ALARM_S` alarm;
- :func:`numbers`: the numbers a call returned, to check they are finite.
"""

from __future__ import annotations

import dataclasses
import inspect
import math
import signal

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

from drake_manip.analysis.margins import Margins

#: The bad values, by kind.
BAD = {
    "None": None,
    "str": "x",
    "complex": 1 + 2j,
    "nan": math.nan,
    "inf": math.inf,
    "negative": -1.0,
    "zero": 0.0,
    "empty": [],
    "overflow": 1e300,
    "tiny": 1e-300,
}
#: The kinds that replace a list whole rather than its first entry.
WHOLE = ("None", "str", "empty")

TYPES = ("None", "str", "complex")
REAL = TYPES + ("nan", "inf")            # any finite real
NONNEGATIVE = REAL + ("negative",)
POSITIVE = NONNEGATIVE + ("zero",)
PERIOD = POSITIVE + ("tiny",)            # a period or duration: refused below 1 us
VECTOR = REAL + ("empty",)               # a vector of finite reals
OBJECT = ("None", "str")                 # a plant, builder, trajectory, ...


@dataclasses.dataclass(frozen=True)
class Row:
    """One argument of one callable: ``call(**good)`` works, spoiling ``arg`` by a kind of ``kinds`` must not."""

    call: object
    good: object            # a dict, or a function returning one (for fresh plants and builders)
    arg: str
    kinds: tuple
    runs: bool = True       # whether call(**good) completes (False: it only gets past the checks)

    def kwargs(self) -> dict:
        return dict(self.good() if callable(self.good) else self.good)

    @property
    def id(self) -> str:
        return f"{getattr(self.call, '__name__', type(self.call).__name__)}.{self.arg}"


def rows(call, good, runs=True, **kinds) -> list[Row]:
    return [Row(call, good, arg, k, runs) for arg, k in kinds.items()]


def _spoil(good, kind):
    """The bad value of ``kind`` in place of ``good``: a list's first entry, or the whole value."""
    bad = BAD[kind]
    if kind in WHOLE or not isinstance(good, (list, tuple, np.ndarray)) or np.size(good) == 0:
        return bad
    spoiled = np.array(good, dtype=object)
    spoiled.flat[0] = bad
    return spoiled.tolist()


def _default(row: Row):
    """The argument's good value: in ``good``, else the callable's default."""
    kwargs = row.kwargs()
    if row.arg in kwargs:
        return kwargs[row.arg]
    target = getattr(row.call, "_construct", row.call)
    try:
        parameter = inspect.signature(target).parameters.get(row.arg)
    except (TypeError, ValueError):
        parameter = None
    if parameter is None or parameter.default is inspect.Parameter.empty:
        if dataclasses.is_dataclass(row.call):
            return getattr(row.call(), row.arg)
        return 1.0
    return parameter.default


class _Alarm(BaseException):
    """Raised by the alarm: a case ran too long (a BaseException, so no ``except Exception`` hides it)."""


#: The longest a single case may run [s].
ALARM_S = 5.0


def _ring(signum, frame):
    raise _Alarm(f"the case ran past its {ALARM_S:g} s alarm")


def under_alarm(function, **kwargs):
    """``function(**kwargs)`` under a :data:`ALARM_S` alarm (SIGALRM)."""
    previous = signal.signal(signal.SIGALRM, _ring)
    signal.setitimer(signal.ITIMER_REAL, ALARM_S)
    try:
        return function(**kwargs)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)


def call_spoiled(row: Row, kind: str):
    """``row.call`` with ``row.arg`` spoiled by ``kind``, under the alarm."""
    kwargs = row.kwargs()
    kwargs[row.arg] = _spoil(_default(row), kind)
    return under_alarm(row.call, **kwargs)


def numbers(value, depth=0):
    """The numbers in a returned value (floats, arrays, tuples, dataclasses, trajectories).

    A :class:`~drake_manip.analysis.margins.Margins` is left out: its inf (no crossover) and nan
    (no crossover frequency) are documented values, not overflows.
    """
    if depth > 4 or value is None or isinstance(value, (str, bytes, bool, Margins)):
        return
    if isinstance(value, (int, float, complex, np.number)):
        yield complex(value)
    elif isinstance(value, np.ndarray):
        if value.dtype.kind in "iufc":
            yield from value.astype(complex).ravel()
    elif isinstance(value, PiecewisePolynomial):
        span = [t for t in (value.start_time(), value.end_time()) if np.isfinite(t)] or [0.0]
        for t in sorted({span[0], 0.5 * (span[0] + span[-1]), span[-1]}):
            for order in (0, 1, 2):
                yield from value.derivative(order).value(t).astype(complex).ravel()
    elif isinstance(value, (tuple, list)):
        for item in value:
            yield from numbers(item, depth + 1)
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        for field in dataclasses.fields(value):
            yield from numbers(getattr(value, field.name), depth + 1)
