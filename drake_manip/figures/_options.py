# Settings shared by the 1-DOF figures of sections 7.2-7.4.
"""Integrator settings and option handling common to the 1-DOF figures.

The figures compare simulations with closed forms to 1e-6 and measure
frequencies to 1e-4, so they integrate with Drake's fifth-order Runge-Kutta
at a target accuracy of 1e-10 and log every millisecond.
"""

from __future__ import annotations

import numpy as np

from .._checks import check_nonnegative, check_positive

__all__ = ["PRECISE", "design_options", "duration_or_default", "held_command_motion", "integrate_rk4",
           "omega_option", "zeta_option"]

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


def design_options(omega_default: float, zeta_default: float):
    """A function ``(omega, zeta) -> (omega, zeta)``: each option checked, or its default when None.

    Args:
        omega_default: The figure's closed-loop frequency [rad/s].
        zeta_default: The figure's damping ratio.
    """
    def options(omega=None, zeta=None):
        return omega_option(omega, omega_default), zeta_option(zeta, zeta_default)

    return options


def integrate_rk4(rate, x0, t_end: float, step: float, *, breaks=()):
    """Integrates x' = rate(t, x) with the classical fourth-order Runge-Kutta scheme.

    An independent numerical solution of the chapter's equations, for the
    predictions no closed form gives.  The step is shortened to land on every
    time in ``breaks`` (where the right-hand side is not smooth, e.g. the end
    of a trajectory segment).

    Returns:
        ``(t, x)``: times and states, one row per step.
    """
    marks = sorted({0.0, float(t_end), *(float(b) for b in breaks if 0.0 < b < t_end)})
    times, states = [0.0], [np.asarray(x0, dtype=float)]
    for a, b in zip(marks[:-1], marks[1:]):
        n = max(1, int(np.ceil((b - a) / step - 1e-9)))
        h = (b - a) / n
        x = states[-1]
        # Stages on a break see the side of the segment being integrated.
        start, end = np.nextafter(a, b), np.nextafter(b, a)
        for i in range(n):
            t = a + i * h
            k1 = rate(start if i == 0 else t, x)
            k2 = rate(t + h / 2, x + h / 2 * k1)
            k3 = rate(t + h / 2, x + h / 2 * k2)
            k4 = rate(end if i == n - 1 else t + h, x + h * k3)
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            times.append(a + (i + 1) * h)
            states.append(x)
    return np.asarray(times), np.asarray(states)


def held_command_motion(t, *, command, period: float, x0: float = 0.0, v0: float = 0.0,
                        gain: float = 1.0, steps=()):
    """Exact motion of x'' = gain u_k + a(t) under a command held between samples.

    The command u_k = ``command(x_k, v_k, t_k)`` is computed from the state at the sample
    t_k = k T and held over [t_k, t_{k+1}) (a sampled servo with a zero-order hold);
    a(t) is the sum of the steps ``(t_s, a_s)`` that have begun (a constant disturbance
    f_dist / m from t_s).  The acceleration is constant between consecutive sample and
    step times, so the motion is a parabola there: the solution is exact.

    Args:
        t: Times [s] at which to evaluate x (from 0).
        command: ``(x_k, v_k, t_k) -> u_k``, the sampled law.
        period: T [s].
        x0, v0: The state at t = 0.
        gain: The factor of the command (m^ / m for a model-based portion with a mass error).
        steps: ``(t_s, a_s)`` pairs of the acceleration steps.

    Returns:
        x at ``t``.
    """
    t = np.asarray(t, dtype=float)
    t_end = float(t.max())
    n = int(np.floor(t_end / period + 1e-9)) + 1
    samples = np.arange(n + 1) * period
    marks = np.unique(np.concatenate([samples, [s for s, _ in steps if 0.0 < s < t_end]]))
    marks = marks[np.concatenate([[True], np.diff(marks) > 1e-12])]
    starts, xs, vs, accs = [], [], [], []
    x, v, u = float(x0), float(v0), 0.0
    for a, b in zip(marks[:-1], marks[1:]):
        k = int(np.floor(a / period + 1e-9))
        if abs(a - k * period) <= 1e-12:
            u = float(command(x, v, a))
        acc = gain * u + sum(a_s for t_s, a_s in steps if t_s <= a + 1e-12)
        starts.append(a), xs.append(x), vs.append(v), accs.append(acc)
        h = b - a
        x, v = x + v * h + 0.5 * acc * h * h, v + acc * h
    starts, xs, vs, accs = map(np.asarray, (starts, xs, vs, accs))
    i = np.clip(np.searchsorted(starts, t + 1e-12, side="right") - 1, 0, len(starts) - 1)
    s = t - starts[i]
    return xs[i] + vs[i] * s + 0.5 * accs[i] * s * s
