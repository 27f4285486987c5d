# The gain limits of section 7.4.1: resonance, delay and sampling bound the closed-loop frequency.
"""Gain limits (section 7.4.1), plain numpy.

The rules of thumb limiting the closed-loop frequency omega by the first unmodelled
resonance, the largest delay and the sampling period, with omega_delay = 1 / delay and
omega_sampling = 1 / T (see :func:`max_admissible_omega`).

Example::

    omega_max, by = max_admissible_omega(resonant_frequency=20.0, sampling_period=0.01)
    check_gain_limits(8.0, resonant_frequency=20.0, sampling_period=0.01)   # passes
"""

import warnings
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .._checks import check_array, check_positive, check_result, overflow_checked

__all__ = [
    "GainLimit",
    "GainLimitError",
    "GainLimitWarning",
    "max_admissible_omega",
    "check_gain_limits",
]


class GainLimitError(ValueError):
    """A closed-loop frequency omega exceeds one of the limits of section 7.4.1."""


class GainLimitWarning(UserWarning):
    """Warning form of ``GainLimitError``, issued by ``check_gain_limits(..., mode="warn")``."""


@dataclass(frozen=True)
class GainLimit:
    """One rule of thumb of section 7.4.1 evaluated for a closed-loop frequency omega.

    Attributes:
        name: The argument the limit comes from: ``"resonant_frequency"``, ``"delay"`` or
            ``"sampling_period"``.
        label: The limit as written in messages: ``"omega_resonant/2"``, ``"omega_delay/3"`` or
            ``"omega_sampling/5"``.
        value: The argument's value (rad/s for the resonant frequency, s for the others).
        frequency: The limiting frequency, compared with omega in rad/s: omega_resonant (rad/s),
            omega_delay = 1 / delay (1/s), or omega_sampling = 1 / sampling_period, the sampling
            rate in samples per second (not 2 pi / sampling_period; see ``max_admissible_omega``).
        divisor: 2, 3 or 5.
        omega_max: ``frequency / divisor``, the largest omega this rule admits.
        satisfied: ``omega <= omega_max``.
    """

    name: str
    label: str
    value: float
    frequency: float
    divisor: int
    omega_max: float
    satisfied: bool


@overflow_checked
def _limits(resonant_frequency, delay, sampling_period) -> list[tuple[str, str, float, str, float, int]]:
    rows = []
    if resonant_frequency is not None:
        w = check_positive("resonant_frequency", resonant_frequency, unit="rad/s")
        rows.append(("resonant_frequency", "omega_resonant/2", w, "rad/s", w, 2))
    if delay is not None:
        d = check_positive("delay", delay, unit="s")
        rows.append(("delay", "omega_delay/3", d, "s", check_result("omega_delay", 1.0 / d, {"delay": d}), 3))
    if sampling_period is not None:
        ts = check_positive("sampling_period", sampling_period, unit="s")
        omega_sampling = check_result("omega_sampling", 1.0 / ts, {"sampling_period": ts})
        rows.append(("sampling_period", "omega_sampling/5", ts, "s", omega_sampling, 5))
    if not rows:
        raise ValueError("give at least one of resonant_frequency, delay or sampling_period")
    return rows


def max_admissible_omega(
    *,
    resonant_frequency: float | None = None,
    delay: float | None = None,
    sampling_period: float | None = None,
) -> tuple[float, str]:
    """Largest closed-loop frequency allowed by the rules of thumb of section 7.4.1.

    The chapter's rules (typical choices, not hard bounds)::

        omega < omega_resonant / 2    first unmodeled structural resonance
        omega < omega_delay / 3       largest time delay in actuation or sensing
        omega < omega_sampling / 5    controller sampling rate

    The chapter does not define omega_delay and omega_sampling precisely; this module uses, each
    compared with omega in rad/s:

    - omega_resonant = ``resonant_frequency``, given in rad/s (multiply a frequency in Hz by 2 pi);
    - omega_delay = 1 / ``delay``, the corner frequency of a delay of ``delay`` seconds (the
      frequency whose time constant is the delay);
    - omega_sampling = 1 / ``sampling_period``, the sampling rate itself in samples per second,
      "the frequency associated with the sampling rate" of the text, read like omega_delay: the
      rule admits omega T <= 1/5.

    Why 1 / T and not 2 pi / T: the unit-mass PD loop sampled every T seconds through a
    zero-order hold is stable if and only if omega T < min(1 / zeta, 4 zeta) (Jury), so with
    zeta = 1 it goes unstable at omega T = 1. 2 pi / T would admit omega T up to 1.26, past that
    boundary; 1 / T admits omega T <= 0.2, a factor 5 below it. The rules are rules of thumb for
    a damping ratio near 1.

    Args:
        resonant_frequency: Lowest unmodeled resonant frequency in rad/s, > 0.
        delay: Largest time delay in actuation or sensing in s, > 0.
        sampling_period: Controller sampling period in s, > 0.

    Returns:
        ``(omega_max, limiting_name)``: the smallest of the given limits in rad/s, and the name of
        the argument that sets it (``"resonant_frequency"``, ``"delay"`` or ``"sampling_period"``;
        on a tie the first in that order).

    Raises:
        ValueError: If no limit is given, or a given one is not positive, finite and scalar.
    """
    rows = _limits(resonant_frequency, delay, sampling_period)
    name, _, _, _, freq, div = min(rows, key=lambda r: r[4] / r[5])
    return freq / div, name


def check_gain_limits(
    omega: ArrayLike,
    *,
    resonant_frequency: float | None = None,
    delay: float | None = None,
    sampling_period: float | None = None,
    mode: str = "raise",
) -> list[GainLimit]:
    """Check a closed-loop frequency against the limits of section 7.4.1.

    See ``max_admissible_omega`` for the rules and for how omega_resonant, omega_delay and
    omega_sampling are defined. A limit is violated when omega > omega_max; omega equal to the
    bound is accepted, so ``max_admissible_omega(...)[0]`` passes. For a per-joint array of
    frequencies the largest one is checked.

    Args:
        omega: Closed-loop natural frequency in rad/s, > 0 (scalar or per joint).
        resonant_frequency: Lowest unmodeled resonant frequency in rad/s, > 0.
        delay: Largest time delay in s, > 0.
        sampling_period: Controller sampling period in s, > 0.
        mode: ``"raise"`` (default) raises ``GainLimitError`` on a violation; ``"warn"`` issues a
            ``GainLimitWarning`` and returns.

    Returns:
        One ``GainLimit`` per given limit, in the order resonant_frequency, delay,
        sampling_period, each with its ``omega_max`` and whether it is ``satisfied``.

    Raises:
        GainLimitError: In mode ``"raise"``, if omega exceeds a limit. The message names every
            violated limit, e.g. ``omega = 8 rad/s exceeds omega_sampling/5 = 5 rad/s
            (sampling_period = 0.04 s)``, and the largest admissible omega.
        ValueError: If ``omega`` is empty, ``omega`` or a limit is outside its domain, no limit is
            given, or ``mode``
            is not ``"raise"`` or ``"warn"``.
    """
    if mode not in ("raise", "warn"):
        raise ValueError(f"mode must be 'raise' or 'warn', got {mode!r}")
    w_arr = check_array("omega", omega, "positive", unit="rad/s")
    if w_arr.size == 0:
        raise ValueError(f"omega must be a frequency or one per joint (rad/s), got {omega!r}: "
                         "an empty list has no frequency to check")
    rows = _limits(resonant_frequency, delay, sampling_period)
    w = float(np.max(w_arr))
    what = "omega" if w_arr.ndim == 0 else "max(omega)"
    limits = [
        GainLimit(name=n, label=lab, value=v, frequency=f, divisor=d, omega_max=f / d, satisfied=w <= f / d)
        for n, lab, v, _, f, d in rows
    ]
    violated = []
    for lim, (_, _, _, unit, _, _) in zip(limits, rows):
        if not lim.satisfied:
            digits = 3  # enough significant digits that omega and the bound print differently
            while digits < 17 and f"{w:.{digits}g}" == f"{lim.omega_max:.{digits}g}":
                digits += 1
            violated.append(
                f"{what} = {w:.{digits}g} rad/s exceeds {lim.label} = {lim.omega_max:.{digits}g} rad/s "
                f"({lim.name} = {lim.value:.3g} {unit})"
            )
    if violated:
        best = min(limits, key=lambda lim: lim.omega_max)
        message = "; ".join(violated) + (
            f"; the largest admissible omega is {best.omega_max:.3g} rad/s (set by {best.name})"
        )
        if mode == "raise":
            raise GainLimitError(message)
        warnings.warn(message, GainLimitWarning, stacklevel=2)
    return limits
