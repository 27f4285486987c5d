# Argument checks shared by the whole library: every message names the argument, what was expected and its unit.
"""Argument checks.

Every check raises at construction (or call) time with a message of the form::

    <name> must be <expectation> [(<unit>)], got <value>

where ``<name>`` is the argument, prefixed by its ``owner`` when one is given
(``TwoLinkParams.m1``, ``make_plant.time_step``), and ``<unit>`` is shown when given.
For an array the first offending entry is named: ``omega must be positive (rad/s), got -2.0
at index 1``.

Errors:

- A value of the wrong type where a real number is expected (a string, ``None``, a complex
  number, a bool) raises :class:`ArgumentTypeError`, which is both a ``TypeError`` and a
  ``ValueError``: ``except TypeError`` catches wrong types, ``except ValueError`` catches every
  bad argument.
- A real value outside its domain (NaN or inf, a non-positive value where a positive one is
  expected, a wrong length) raises ``ValueError``.

Domains: ``"finite"`` (any finite real), ``"positive"`` (finite and > 0) and ``"nonnegative"``
(finite and >= 0).

Example::

    >>> check_positive("omega", -1.0, unit="rad/s")
    Traceback (most recent call last):
    ...
    ValueError: omega must be positive (rad/s), got -1.0
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping

import numpy as np

__all__ = [
    "ArgumentTypeError",
    "as_gain_vector",
    "check_array",
    "check_broadcast",
    "check_choice",
    "check_fields",
    "check_nonnegative",
    "check_number",
    "check_per_joint",
    "check_period",
    "check_positive",
    "check_result",
    "check_sampling_period",
    "check_size",
    "overflow_checked",
    "MIN_PERIOD",
]

#: The shortest period [s] a sampler, delay, logger or noise source may have: below it a
#: simulated second would take over a million discrete updates.
MIN_PERIOD = 1e-6

DOMAINS = ("finite", "positive", "nonnegative")
"""The domains a real argument can be checked against."""

_DOMAIN_WORD = {"positive": "positive", "nonnegative": "non-negative"}


class ArgumentTypeError(TypeError, ValueError):
    """An argument of the wrong type (e.g. a string where a number is expected)."""


def _label(name: str, owner: str | None) -> str:
    return f"{owner}.{name}" if owner else name


def _unit(unit: str | None) -> str:
    return f" ({unit})" if unit else ""


def _as_real_array(label: str, value, what: str) -> np.ndarray:
    """``value`` as a float array, or ArgumentTypeError if it is not real numbers."""
    try:
        raw = np.asarray(value)
    except ValueError:  # ragged sequences
        raise ArgumentTypeError(f"{label} must be {what}, got {value!r}") from None
    if raw.dtype.kind == "O":
        if any(x is None or isinstance(x, (bool, str, bytes)) for x in raw.flat):
            raise ArgumentTypeError(f"{label} must be {what}, got {value!r}")
        try:
            raw = raw.astype(float)
        except OverflowError:  # a Python int beyond the float range
            raise ValueError(f"{label} must be finite, got {value!r}") from None
        except (TypeError, ValueError):
            raise ArgumentTypeError(f"{label} must be {what}, got {value!r}") from None
    if raw.dtype.kind not in "iuf":
        raise ArgumentTypeError(f"{label} must be {what}, got {value!r}")
    return raw.astype(float)


def _float_in_domain(value, domain: str) -> bool:
    """Whether ``value`` is a Python float in ``domain`` (what the checks return as it is)."""
    if type(value) is not float or not math.isfinite(value):
        return False
    if domain == "finite":
        return True
    if domain == "positive":
        return value > 0.0
    return domain == "nonnegative" and value >= 0.0


def _check_domain(label: str, arr: np.ndarray, domain: str, unit: str | None) -> None:
    """Raise a ValueError naming the first entry of ``arr`` outside ``domain``."""
    if domain == "finite":
        ok = np.isfinite(arr)
    elif domain == "positive":
        ok = np.isfinite(arr) & (arr > 0.0)
    elif domain == "nonnegative":
        ok = np.isfinite(arr) & (arr >= 0.0)
    else:
        raise ValueError(f"domain must be one of {DOMAINS}, got {domain!r}")
    if ok.all():
        return
    index = tuple(int(i) for i in np.argwhere(~ok)[0])
    bad = float(arr[index])
    expected = "finite" if not np.isfinite(bad) else _DOMAIN_WORD[domain]
    where = ""
    if arr.ndim:
        where = f" at index {index[0] if len(index) == 1 else index}"
    raise ValueError(f"{label} must be {expected}{_unit(unit)}, got {bad!r}{where}")


def check_number(name: str, value, domain: str = "finite", *, unit: str | None = None,
                 owner: str | None = None) -> float:
    """Returns the real scalar ``value`` as a float after checking it lies in ``domain``.

    Args:
        name: The argument's name, used in the message.
        value: The value to check.
        domain: ``"finite"``, ``"positive"`` or ``"nonnegative"``.
        unit: The argument's unit, shown in the message (e.g. ``"rad/s"``).
        owner: What the argument belongs to (a class or function name), prefixed to ``name``.

    Raises:
        ArgumentTypeError: ``value`` is not a real number (a bool is not).
        ValueError: ``value`` is an array, or outside ``domain``.
    """
    if _float_in_domain(value, domain):
        return value
    label = _label(name, owner)
    if isinstance(value, (bool, np.bool_)):
        raise ArgumentTypeError(f"{label} must be a real number, got {value!r}")
    arr = _as_real_array(label, value, "a real number")
    if arr.ndim != 0:
        raise ValueError(f"{label} must be a scalar{_unit(unit)}, got an array of shape {arr.shape}")
    _check_domain(label, arr, domain, unit)
    return float(arr)


def check_positive(name: str, value, *, unit: str | None = None, owner: str | None = None) -> float:
    """Returns ``value`` as a float, or raises if it is not a finite real > 0 (see :func:`check_number`).

    Args:
        name: The argument's name, used in the message.
        value: The value to check.
        unit: The argument's unit, shown in the message.
        owner: What the argument belongs to, prefixed to ``name``.
    """
    return check_number(name, value, "positive", unit=unit, owner=owner)


def check_nonnegative(name: str, value, *, unit: str | None = None, owner: str | None = None) -> float:
    """As :func:`check_positive` (same ``name``, ``value``, ``unit``, ``owner``), for a finite real >= 0."""
    return check_number(name, value, "nonnegative", unit=unit, owner=owner)


def check_array(name: str, value, domain: str = "finite", *, unit: str | None = None,
                owner: str | None = None) -> np.ndarray:
    """Returns a real scalar or array as a float array (0-d for a scalar), every entry in ``domain``.

    Args:
        name: The argument's name, used in the message.
        value: A real scalar or array-like of any shape.
        domain: ``"finite"``, ``"positive"`` or ``"nonnegative"``.
        unit: The argument's unit, shown in the message.
        owner: What the argument belongs to, prefixed to ``name``.

    Raises:
        ArgumentTypeError: ``value`` is not a real number or an array of real numbers.
        ValueError: An entry is outside ``domain`` (the message gives its index).
    """
    label = _label(name, owner)
    if isinstance(value, (bool, np.bool_)):
        raise ArgumentTypeError(f"{label} must be a real number or an array of real numbers, got {value!r}")
    arr = _as_real_array(label, value, "a real number or an array of real numbers")
    _check_domain(label, arr, domain, unit)
    return arr


def check_per_joint(name: str, value, size: int, domain: str = "nonnegative", *,
                    unit: str | None = None, owner: str | None = None) -> np.ndarray:
    """Broadcasts a scalar or checks a length-``size`` sequence: a float vector of ``size`` in ``domain``.

    Args:
        name: The argument's name, used in the message.
        value: A real scalar (applied to every joint or axis) or a sequence of ``size`` reals.
        size: The number of joints or axes.
        domain: ``"finite"``, ``"positive"`` or ``"nonnegative"``.
        unit: The argument's unit, shown in the message.
        owner: What the argument belongs to, prefixed to ``name``.

    Raises:
        ArgumentTypeError: ``value`` is not real numbers.
        ValueError: Wrong length, or an entry outside ``domain``.
    """
    if _float_in_domain(value, domain):
        return np.full(size, value)
    label = _label(name, owner)
    if isinstance(value, (bool, np.bool_)):
        raise ArgumentTypeError(f"{label} must be a real number or {size} real numbers, got {value!r}")
    arr = _as_real_array(label, value, f"a real number or {size} real numbers")
    if arr.ndim == 0:
        _check_domain(label, arr, domain, unit)
        return np.full(size, float(arr))
    if arr.shape != (size,):
        raise ValueError(f"{label} must be a scalar or have length {size}, got shape {arr.shape}")
    _check_domain(label, arr, domain, unit)
    return arr


def as_gain_vector(name: str, value, size: int, *, positive: bool = False, unit: str | None = None,
                   owner: str | None = None) -> np.ndarray:
    """Broadcasts a scalar or per-axis gain to a float vector of ``size`` (see :func:`check_per_joint`).

    Args:
        name: The argument's name, used in error messages.
        value: A scalar or a sequence of length ``size``.
        size: The number of axes (joints or task coordinates).
        positive: Require every entry > 0 (otherwise >= 0).
        unit: The gain's unit, shown in the message.
        owner: What the gain belongs to, prefixed to ``name``.

    Raises:
        ValueError: Wrong length, non-finite or out-of-range entries (ArgumentTypeError, also a
            ValueError, for values that are not real numbers).
    """
    return check_per_joint(name, value, size, "positive" if positive else "nonnegative",
                           unit=unit, owner=owner)


def check_size(name: str, value, *, owner: str | None = None) -> int:
    """Returns ``value`` as an int, or raises ValueError if it is not a positive integer.

    Args:
        name: The argument's name, used in the message.
        value: An ``int`` (not a bool) >= 1.
        owner: What the argument belongs to, prefixed to ``name``.
    """
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f"{_label(name, owner)} must be a positive integer, got {value!r}")
    return int(value)


def check_period(name: str, value, *, owner: str | None = None, minimum: float = MIN_PERIOD) -> float:
    """Returns a period (sampling period, delay, log or noise period) in s, at least ``minimum``.

    A period far below the simulation's resolution is refused with the reason: it would make
    the simulation take over 1/``minimum`` discrete updates per simulated second.

    Args:
        name: The argument's name, used in the message.
        value: The period in s.
        owner: What the period belongs to, prefixed to ``name``.
        minimum: The shortest accepted period in s (default :data:`MIN_PERIOD`).
    """
    period = check_positive(name, value, unit="s", owner=owner)
    if period < minimum:
        raise ValueError(
            f"{_label(name, owner)} must be at least {minimum:g} s, got {period!r}: a shorter period "
            f"would take over {1 / minimum:.0e} updates per simulated second")
    return period


def check_sampling_period(value, *, owner: str | None = None) -> float | None:
    """Returns ``None`` (a continuous law) or a sampling period in s (see :func:`check_period`).

    Args:
        value: ``None`` or the period in s, at least :data:`MIN_PERIOD`.
        owner: What the period belongs to, prefixed to ``sampling_period``.
    """
    if value is None:
        return None
    return check_period("sampling_period", value, owner=owner)


def check_choice(name: str, value, choices: tuple, *, owner: str | None = None):
    """Returns ``value`` if it is one of ``choices``, or raises a ValueError listing them.

    Args:
        name: The argument's name, used in the message.
        value: The value to check.
        choices: The admissible values.
        owner: What the argument belongs to, prefixed to ``name``.
    """
    if not any(isinstance(value, type(c)) and value == c for c in choices):
        raise ValueError(f"{_label(name, owner)} must be one of {choices}, got {value!r}")
    return value


def check_broadcast(**arrays: np.ndarray) -> list[np.ndarray]:
    """Broadcasts the named arrays together, or raises a ValueError giving their shapes.

    Args:
        **arrays: The arrays by argument name.
    """
    try:
        return np.broadcast_arrays(*arrays.values())
    except ValueError:
        shapes = ", ".join(f"{n} {np.shape(a)}" for n, a in arrays.items())
        raise ValueError(f"arguments must broadcast to a common shape, got shapes {shapes}") from None


def overflow_checked(function):
    """Runs ``function`` with numpy's overflow warnings off: its :func:`check_result` raises instead.

    Args:
        function: A function whose results pass through :func:`check_result`.
    """
    @functools.wraps(function)
    def checked(*args, **kwargs):
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            return function(*args, **kwargs)
    return checked


def check_result(name: str, value, inputs: Mapping[str, object]):
    """Returns a computed result, a float if every input is a scalar, after checking it is finite.

    A result that overflows (e.g. omega^2 for omega = 1e200) raises instead of returning inf.

    Args:
        name: The result's name (e.g. ``"kp_prime"``).
        value: The computed scalar or array.
        inputs: The arguments it was computed from, by name (shown in the message; their
            dimensions decide whether a float or an array is returned).

    Raises:
        ValueError: The result is not finite.
    """
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)):
        given = ", ".join(f"{k} = {v!r}" for k, v in inputs.items())
        bad = float(arr.flat[int(np.argmin(np.isfinite(arr).ravel()))])
        raise ValueError(f"{name} must be finite, got {bad!r} from {given} (the arguments overflow)")
    if all(np.ndim(v) == 0 for v in inputs.values()):
        return float(arr)
    return arr


def check_fields(obj, fields: Mapping[str, tuple[str, str]], *, per_joint: tuple[str, ...] = (),
                 size: int | None = None) -> None:
    """Checks the numeric fields of a frozen dataclass and stores them back as floats or tuples.

    Args:
        obj: The dataclass instance (its class name is the messages' owner).
        fields: ``{field: (domain, unit)}`` for every numeric field.
        per_joint: The fields given as a scalar or one value per joint, stored as a tuple of
            ``size`` floats; the others are scalars, stored as floats.
        size: The number of joints, for the per-joint fields.

    Raises:
        ValueError: A field is outside its domain or has the wrong length (ArgumentTypeError,
            also a ValueError, for a value that is not a real number).
    """
    owner = type(obj).__name__
    for field, (domain, unit) in fields.items():
        value = getattr(obj, field)
        if field in per_joint:
            vector = check_per_joint(field, value, size, domain, unit=unit, owner=owner)
            checked = tuple(float(x) for x in vector)
        else:
            checked = check_number(field, value, domain, unit=unit, owner=owner)
        object.__setattr__(obj, field, checked)
