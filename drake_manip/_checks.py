# Argument checks shared by the library: every message names the argument and what was expected.
"""Argument validation helpers.

Each helper raises :class:`ValueError` with a message of the form
``"<name> must be <expectation>, got <value>"`` so that a user sees at
construction time which argument is wrong and what was expected.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "as_gain_vector",
    "check_nonnegative",
    "check_positive",
    "check_sampling_period",
    "check_size",
]


def _finite_float(name: str, value) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    if not np.isfinite(x):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return x


def check_positive(name: str, value) -> float:
    """Returns ``value`` as a float, or raises if it is not finite and > 0."""
    x = _finite_float(name, value)
    if x <= 0.0:
        raise ValueError(f"{name} must be positive, got {value!r}")
    return x


def check_nonnegative(name: str, value) -> float:
    """Returns ``value`` as a float, or raises if it is not finite and >= 0."""
    x = _finite_float(name, value)
    if x < 0.0:
        raise ValueError(f"{name} must be non-negative, got {value!r}")
    return x


def check_size(name: str, value) -> int:
    """Returns ``value`` as an int, or raises if it is not a positive integer."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f"{name} must be a positive integer, got {value!r}")
    return int(value)


def check_sampling_period(value) -> float | None:
    """Returns ``None`` (continuous law) or a positive sampling period."""
    if value is None:
        return None
    return check_positive("sampling_period", value)


def as_gain_vector(name: str, value, size: int, *, positive: bool = False) -> np.ndarray:
    """Broadcasts a scalar or per-axis gain to a float vector of ``size``.

    Args:
        name: The argument's name, used in error messages.
        value: A scalar or a sequence of length ``size``.
        size: The number of axes (joints or task coordinates).
        positive: Require every entry > 0 (otherwise >= 0).

    Raises:
        ValueError: Wrong length, non-finite or out-of-range entries.
    """
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number or a sequence of {size} numbers, got {value!r}") from None
    if arr.ndim == 0:
        arr = np.full(size, float(arr))
    if arr.shape != (size,):
        raise ValueError(f"{name} must be a scalar or have length {size}, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if positive and np.any(arr <= 0.0):
        raise ValueError(f"{name} must be positive, got {value!r}")
    if not positive and np.any(arr < 0.0):
        raise ValueError(f"{name} must be non-negative, got {value!r}")
    return arr
