# Measuring a logged response: crossings, extrema, damped frequency, damping ratio, overshoot.
"""What the chapter's figures measure on a simulated response.

The functions take sampled signals (times and values, as logged by a
``VectorLogSink``) and locate events between samples with a cubic through the
four samples around each event, so that a response logged every millisecond
gives crossing times and peak values accurate to far below the log period.

- :func:`crossing_times`: where a signal crosses a level;
- :func:`extrema`: the peaks of a signal, from the zero crossings of its
  derivative;
- :func:`damped_frequency`: omega_d = pi / (time between successive crossings
  of the rest position) of x = c exp(-zeta omega_n t) cos(omega_d t + phi) (7.14);
- :func:`damping_ratio_from_extrema`: zeta from the logarithmic decrement of
  successive extrema;
- :func:`overshoot`: the largest excursion past a step's target.
"""

from __future__ import annotations

import math

import numpy as np

from .._checks import check_array, check_number, check_result, overflow_checked

__all__ = [
    "crossing_times",
    "damped_frequency",
    "damping_ratio_from_extrema",
    "extrema",
    "interpolate_cubic",
    "overshoot",
]


def _series(t, y, y_name="y"):
    t = check_array("t", t, unit="s")
    y = check_array(y_name, y)
    if t.ndim != 1 or y.shape != t.shape:
        raise ValueError(f"t and {y_name} must be 1-D arrays of the same length, got shapes "
                         f"{t.shape} and {y.shape}")
    if t.size < 4:
        raise ValueError(f"t must have at least 4 samples, got {t.size}")
    if np.any(np.diff(t) <= 0):
        raise ValueError("t must be strictly increasing")
    return t, y


def _window(n, i):
    """Indices of the four samples around the interval [i, i + 1]."""
    lo = min(max(i - 1, 0), n - 4)
    return np.arange(lo, lo + 4)


def _local_cubic(t, y, i):
    idx = _window(t.size, i)
    t0, scale = t[i], t[i + 1] - t[i]
    coeffs = np.polyfit((t[idx] - t0) / scale, y[idx], 3)
    return coeffs, t0, scale


@overflow_checked
def interpolate_cubic(t, y, tq) -> np.ndarray:
    """Values of ``y`` at times ``tq`` from the cubic through the four nearest samples.

    Args:
        t: Sample times [s], strictly increasing (at least 4).
        y: Samples.
        tq: Query times [s], a scalar or an array.

    Returns:
        The interpolated values, one per query time.

    Raises:
        ValueError: An argument not finite, ``t`` not increasing or shorter than 4 samples,
            or a value that overflows (a query far outside the samples).
    """
    t, y = _series(t, y)
    tq = np.atleast_1d(check_array("tq", tq, unit="s"))
    if tq.ndim != 1:
        raise ValueError(f"tq must be a scalar or a 1-D array of times (s), got shape {tq.shape}")
    out = np.empty_like(tq)
    for j, tj in enumerate(tq):
        i = int(np.clip(np.searchsorted(t, tj) - 1, 0, t.size - 2))
        coeffs, t0, scale = _local_cubic(t, y, i)
        out[j] = np.polyval(coeffs, (tj - t0) / scale)
    return check_result("the interpolated values", out, {"tq": tq})


def crossing_times(t, y, level: float = 0.0, *, direction: int = 0) -> np.ndarray:
    """Times at which ``y`` crosses ``level``.

    Args:
        t: Sample times [s], strictly increasing.
        y: Samples.
        level: The level crossed.
        direction: +1 rising crossings only, -1 falling only, 0 both.

    Returns:
        The crossing times, increasing; each is the root, inside its sample
        interval, of the cubic through the four samples around it.
    """
    t, y = _series(t, y)
    if isinstance(direction, bool) or direction not in (-1, 0, 1):
        raise ValueError(f"direction must be -1, 0 or 1, got {direction!r}")
    d = y - check_number("level", level)
    sign = np.sign(d)
    # A sample exactly on the level counts as belonging to the side it leaves to.
    for i in range(sign.size - 2, -1, -1):
        if sign[i] == 0:
            sign[i] = sign[i + 1]
    idx = np.flatnonzero(sign[:-1] * sign[1:] < 0)
    times = []
    for i in idx:
        rising = d[i + 1] > d[i]
        if direction == 1 and not rising or direction == -1 and rising:
            continue
        coeffs, t0, scale = _local_cubic(t, d, i)
        roots = np.roots(coeffs)
        real = roots[np.abs(roots.imag) < 1e-9].real
        inside = real[(real >= -1e-9) & (real <= 1 + 1e-9)]
        if inside.size:
            s = inside[np.argmin(np.abs(inside - 0.5))]
        else:  # the cubic misses the interval: fall back to the secant
            s = d[i] / (d[i] - d[i + 1])
        times.append(t0 + s * scale)
    return np.asarray(times)


def extrema(t, y, dy) -> tuple[np.ndarray, np.ndarray]:
    """Times and values of the extrema of ``y``: the zero crossings of its derivative ``dy``.

    Args:
        t: Sample times [s].
        y: The signal (e.g. a position).
        dy: Its time derivative, sampled at the same times (e.g. the velocity).

    Returns:
        ``(times, values)`` of the extrema, in time order.
    """
    t, y = _series(t, y)
    _, dy = _series(t, dy, "dy")
    times = crossing_times(t, dy)
    return times, (interpolate_cubic(t, y, times) if times.size else np.empty(0))


@overflow_checked
def damped_frequency(crossings) -> float:
    """omega_d from successive crossings of the rest position, half a period apart (7.14).

    The zeros of c exp(-zeta omega_n t) cos(omega_d t + phi) are exactly
    pi / omega_d apart; omega_d is pi over the least-squares slope of the
    crossing times against their index.

    Args:
        crossings: At least two successive crossing times [s].

    Returns:
        omega_d [rad/s].

    Raises:
        ValueError: Fewer than 2 crossings, a crossing not finite, crossings that do not
            increase, or an omega_d that overflows.
    """
    c = check_array("crossings", crossings, unit="s")
    if c.ndim != 1 or c.size < 2:
        raise ValueError(f"crossings must hold at least 2 times, got {c.size}")
    slope = np.polyfit(np.arange(c.size), c, 1)[0]
    if not slope > 0.0:
        raise ValueError(f"crossings must increase (successive crossing times), got {crossings!r}")
    return check_result("omega_d", math.pi / slope, {"crossings": crossings})


@overflow_checked
def damping_ratio_from_extrema(values, rest: float = 0.0) -> float:
    """zeta from the logarithmic decrement of successive extrema (half a period apart).

    Successive extrema of x - x_rest = c exp(-zeta omega_n t) cos(omega_d t + phi)
    are pi / omega_d apart and alternate in sign, so their ratio is
    exp(-delta) with delta = pi zeta / sqrt(1 - zeta^2), hence
    zeta = delta / sqrt(pi^2 + delta^2).  delta is averaged over the extrema
    given (the log of the first over the last, divided by their count - 1).

    Args:
        values: At least two successive extreme values.
        rest: The rest position x_rest.

    Returns:
        zeta.

    Raises:
        ValueError: Fewer than 2 values, a value not finite or at the rest position, or a
            ratio of extrema that overflows.
    """
    v = np.abs(check_array("values", values) - check_number("rest", rest))
    if v.ndim != 1 or v.size < 2 or np.any(v <= 0):
        raise ValueError("values must hold at least 2 extrema away from the rest position")
    ratio = check_result("the ratio of the first to the last extremum", v[0] / v[-1],
                         {"values": values, "rest": rest})
    delta = math.log(ratio) / (v.size - 1)
    return delta / math.sqrt(math.pi**2 + delta**2) if abs(delta) < 1e150 else math.copysign(1.0, delta)


@overflow_checked
def overshoot(y, start: float, target: float) -> float:
    """Largest excursion past ``target``, as a fraction of the step target - start.

    Args:
        y: The response's samples.
        start: The value the step starts from.
        target: The value it goes to.

    Returns:
        max((y - target) / (target - start)), or 0 if y never passes the target.

    Raises:
        ValueError: ``y`` empty or not finite, ``start`` or ``target`` not finite, equal, or an
            overshoot that overflows.

    Example::

        overshoot([0.0, 0.8, 1.2, 0.95, 1.0], 0.0, 1.0)  # 0.2
    """
    y = check_array("y", y)
    if y.size == 0:
        raise ValueError(f"y must hold at least one sample, got {y.tolist()!r}")
    target = check_number("target", target)
    step = target - check_number("start", start)
    if step == 0.0:
        raise ValueError("target must differ from start")
    return check_result("overshoot", max(0.0, float(np.max((y - target) / step))),
                        {"start": start, "target": target})

