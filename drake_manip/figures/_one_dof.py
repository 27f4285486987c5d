# Settings shared by the 1-DOF figures of sections 7.2-7.4.
"""Integrator settings and option handling common to the 1-DOF figures.

The figures compare simulations with closed forms to 1e-6 and measure
frequencies to 1e-4, so they integrate with Drake's fifth-order Runge-Kutta
at a target accuracy of 1e-10 and log every millisecond.
"""

from __future__ import annotations

from .._checks import check_nonnegative, check_positive

__all__ = ["PRECISE", "duration_or_default", "omega_option", "zeta_option"]

PRECISE = dict(integrator="runge_kutta5", accuracy=1e-10)
"""Keyword arguments of :meth:`ControlLoop.simulate` for the figures' runs."""


def duration_or_default(duration, figure_default: float) -> float:
    """The simulated time [s]: ``duration``, or the figure's default when None."""
    return figure_default if duration is None else check_positive("duration", duration)


def omega_option(omega, default: float) -> float:
    """The closed-loop frequency option [rad/s]."""
    return default if omega is None else check_positive("omega", omega)


def zeta_option(zeta, default: float) -> float:
    """The damping-ratio option."""
    return default if zeta is None else check_nonnegative("zeta", zeta)
