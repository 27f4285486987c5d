# The largest closed-loop frequency omega a loop admits: where its margins reach zero.
"""The exact gain limit of a loop family, from its linear model.

Section 7.4.1 bounds the designed closed-loop frequency omega by rules of thumb
(a fifth of the sampling rate, a third of the delay's bandwidth, half the
first resonance).  :func:`stability_limit` finds the exact bound of a loop
built for each omega: the omega at which a closed-loop pole reaches the
stability boundary (Re s = 0, or |z| = 1 for a sampled or delayed loop), which
is where the loop's phase margin reaches zero (and its gain margin one).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import control
import numpy as np
from scipy.optimize import brentq

from .._checks import ArgumentTypeError, check_positive, check_result
from .linearization import closed_loop
from .margins import margins

__all__ = ["rule_against_exact", "spectral_abscissa", "stability_limit"]


def spectral_abscissa(sys) -> float:
    """max Re(s) over the poles of a continuous model, max |z| - 1 of a discrete one (< 0: stable).

    Args:
        sys: A ``control`` LTI system.

    Raises:
        TypeError: ``sys`` is not a ``control.LTI`` (an ArgumentTypeError, also a ValueError).
    """
    if not isinstance(sys, control.LTI):
        raise ArgumentTypeError(f"sys must be a control LTI system, got {type(sys).__name__}")
    poles = np.asarray(control.poles(sys), dtype=complex)
    if sys.isdtime(strict=True):
        return float(np.max(np.abs(poles))) - 1.0 if poles.size else -1.0
    return float(np.max(poles.real)) if poles.size else -math.inf


def _check_build(build) -> None:
    if not callable(build):
        raise ArgumentTypeError(f"build must be a function of omega returning a loop, got {build!r}")


def stability_limit(build: Callable, lo: float, hi: float, *, at=None, pade: int | None = None,
                    rtol: float = 1e-10) -> float:
    """The omega in (lo, hi) at which ``build(omega)``'s closed loop reaches the stability boundary.

    Args:
        build: ``build(omega) -> ControlLoop or Diagram``, the loop designed for omega.
        lo: An omega [rad/s] at which the loop is stable.
        hi: A larger omega at which it is unstable.
        at, pade: As :func:`~drake_manip.analysis.linearization.closed_loop`.
        rtol: Relative tolerance on omega.

    Returns:
        The boundary omega [rad/s] (root of the spectral abscissa, by Brent's method).

    Raises:
        ValueError: lo >= hi, ``lo``, ``hi`` or ``rtol`` not positive and finite, or the loop
            is not stable at lo and unstable at hi (ArgumentTypeError, also a TypeError, for a
            ``build`` that is not callable).

    Example:
        >>> stability_limit(lambda w: build_one_dof_loop(omega=w, zeta=1.0, sampling_period=0.02),
        ...                 1.0, 100.0)  # 1 / T = 50 rad/s for zeta = 1
    """
    _check_build(build)
    lo, hi = check_positive("lo", lo, unit="rad/s"), check_positive("hi", hi, unit="rad/s")
    rtol = check_positive("rtol", rtol, owner="stability_limit")
    if not lo < hi:
        raise ValueError(f"lo must be below hi, got {lo} and {hi}")

    def margin(omega):
        return spectral_abscissa(closed_loop(build(omega), at, pade=pade))

    f_lo, f_hi = margin(lo), margin(hi)
    if not (f_lo < 0 < f_hi):
        raise ValueError(f"the loop must be stable at lo = {lo:g} and unstable at hi = {hi:g} "
                         f"(spectral abscissa {f_lo:.3g} and {f_hi:.3g})")
    return float(brentq(margin, lo, hi, xtol=1e-14, rtol=max(rtol, 4 * np.finfo(float).eps)))


def rule_against_exact(build: Callable, rule_omega: float, *, hi_ratio: float = 20.0,
                       lo_ratio: float = 0.1) -> dict:
    """A rule of thumb's omega beside the exact limit of the loop family ``build``.

    Args:
        build: ``build(omega) -> ControlLoop or Diagram``.
        rule_omega: The rule's largest admissible omega [rad/s].
        hi_ratio: The search ends at ``hi_ratio * rule_omega``: a loop still stable
            there is reported as having no limit below it.
        lo_ratio: The search starts at ``lo_ratio * rule_omega`` (the loop must be stable there).

    Returns:
        ``rule_omega``; ``exact_omega`` (None when the loop is stable up to
        ``hi_ratio * rule_omega``); ``exact_over_rule`` (how many times the
        rule's omega the loop really admits, None likewise); ``margins_at_rule``,
        the :class:`~drake_manip.analysis.margins.Margins` of the loop built
        at the rule's omega, as a dict.

    Raises:
        ValueError: ``rule_omega`` or a ratio not positive and finite, ``lo_ratio`` not below
            ``hi_ratio``, or their products with ``rule_omega`` out of the float range
            (ArgumentTypeError, also a TypeError, for a ``build`` that is not callable).
    """
    _check_build(build)
    rule_omega = check_positive("rule_omega", rule_omega, unit="rad/s")
    given = {"rule_omega": rule_omega, "hi_ratio": hi_ratio, "lo_ratio": lo_ratio}
    with np.errstate(over="ignore", under="ignore"):
        hi = check_result("hi_ratio * rule_omega", check_positive("hi_ratio", hi_ratio) * rule_omega, given)
        lo = check_positive("lo_ratio * rule_omega", check_positive("lo_ratio", lo_ratio) * rule_omega)
    if not lo < hi:
        raise ValueError(f"lo_ratio must be below hi_ratio, got {lo_ratio!r} and {hi_ratio!r}")
    if spectral_abscissa(closed_loop(build(hi))) < 0:
        exact = None
    else:
        exact = stability_limit(build, lo, hi)
    at_rule = margins(build(rule_omega))
    worst = min(at_rule, key=lambda m: m.phase_margin_deg)
    return dict(rule_omega=rule_omega, exact_omega=exact,
                exact_over_rule=None if exact is None else exact / rule_omega,
                margins_at_rule=worst.as_dict())
