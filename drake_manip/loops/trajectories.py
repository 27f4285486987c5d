# Desired trajectories x_d(t), x'_d(t), x''_d(t) from Drake's PiecewisePolynomial (7.35, 7.67).
"""Desired-trajectory sources.

The tracking laws (7.35, 7.67, 7.85) take the desired position, velocity and
acceleration.  :class:`DesiredTrajectorySource` evaluates a Drake
``PiecewisePolynomial`` and its first two derivatives and emits
``desired_state`` [x_d; x'_d] and ``desired_acceleration`` x''_d.  The helpers
build the usual trajectories: a set point, cubic and quintic segments, and
cubic splines through via points.
"""

from __future__ import annotations

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.polynomial import Polynomial
from pydrake.trajectories import PiecewisePolynomial
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .. import _template_scope  # noqa: F401  (before the template systems below)
from .._checks import MIN_PERIOD, ArgumentTypeError, check_array, check_number

__all__ = [
    "MIN_SEGMENT_DURATION",
    "DesiredTrajectorySource",
    "DesiredTrajectorySource_",
    "check_breaks",
    "check_trajectory",
    "cubic_segment",
    "quintic_segment",
    "set_point",
    "via_points",
]

MIN_SEGMENT_DURATION = MIN_PERIOD
"""The shortest segment [s] a trajectory may have (1e-6 s): Drake refuses breaks closer than
its time epsilon with an assertion that stops the process, and a shorter segment is below the
simulation's resolution anyway."""


def _column(name, value):
    try:
        arr = np.atleast_1d(check_array(name, value))
    except ArgumentTypeError:
        raise
    except ValueError:
        raise ValueError(f"{name} must be a finite scalar or vector, got {value!r}") from None
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} must be a finite scalar or vector (not empty), got {value!r}")
    return arr.reshape(-1, 1)


def check_breaks(name: str, times) -> np.ndarray:
    """Returns break times as a float vector after checking them before Drake sees them.

    Args:
        name: The argument's name, used in the message.
        times: Finite, increasing break times, at least 2, each segment at least
            :data:`MIN_SEGMENT_DURATION` long.

    Raises:
        ValueError: Fewer than 2 times, a time not finite, or two breaks closer than
            ``MIN_SEGMENT_DURATION`` (ArgumentTypeError, also a TypeError, for values that are
            not real numbers).
    """
    t = check_array(name, times, unit="s")
    if t.ndim != 1 or t.size < 2:
        raise ValueError(f"{name} must be increasing with at least 2 entries (s), got {times!r}")
    gaps = np.diff(t)
    if np.any(gaps < MIN_SEGMENT_DURATION):
        i = int(np.argmin(gaps))
        raise ValueError(
            f"{name} must be increasing by at least {MIN_SEGMENT_DURATION:g} s from one break to the "
            f"next, got {t[i]!r} then {t[i + 1]!r} at index {i + 1}: a shorter segment is below "
            "the simulation's resolution")
    return t


def _check_times(t0, t1):
    t0 = check_number("t0", t0, unit="s")
    try:
        t1 = check_number("t1", t1, unit="s")
    except ArgumentTypeError:
        raise
    except ValueError:
        if np.ndim(t1):
            raise
        t1 = float(t1)  # inf or nan: refused below
    if not (np.isfinite(t1) and t1 - t0 >= MIN_SEGMENT_DURATION):
        raise ValueError(
            f"t1 must be greater than t0 by at least {MIN_SEGMENT_DURATION:g} s and finite, got "
            f"t0 = {t0!r}, t1 = {t1!r}: a shorter segment is below the simulation's resolution")
    return t0, t1


@np.errstate(over="ignore", invalid="ignore")
def check_trajectory(name: str, trajectory, *, rows: int | None = None,
                     given: dict | None = None) -> PiecewisePolynomial:
    """Returns a column-vector ``PiecewisePolynomial`` after checking it and its first two
    derivatives are finite over its whole time span.

    On each segment of duration h, with the polynomial sum c_k s^k in local time s in [0, h],
    ``|x| <= sum |c_k| h^k``, ``|x'| <= sum k |c_k| h^(k-1)`` and
    ``|x''| <= sum k (k-1) |c_k| h^(k-2)``: all three bounds must be finite, so no value the
    trajectory source emits is NaN or inf.

    Args:
        name: The argument's name, used in the message.
        trajectory: The trajectory.
        rows: The number of rows required, or ``None`` for any.
        given: For a trajectory built here, the arguments it was built from, by name (shown in
            the message instead of ``name``).

    Raises:
        ValueError: Not a column vector of ``rows`` rows, or a coefficient or bound that is not
            finite (ArgumentTypeError, also a TypeError, for something not a PiecewisePolynomial).
    """
    if not isinstance(trajectory, PiecewisePolynomial):
        raise ArgumentTypeError(f"{name} must be a PiecewisePolynomial, got {type(trajectory).__name__}")
    if trajectory.cols() != 1:
        raise ValueError(f"{name} must be a column vector, got {trajectory.cols()} columns")
    if rows is not None and trajectory.rows() != rows:
        raise ValueError(f"{name} must have {rows} rows, got {trajectory.rows()}")
    if trajectory.rows() == 0:
        raise ValueError(f"{name} must have at least one row, got 0")
    for segment in range(trajectory.get_number_of_segments()):
        h = trajectory.duration(segment)
        for row in range(trajectory.rows()):
            c = np.abs(np.asarray(trajectory.getPolynomial(segment, row, 0).GetCoefficients(), float))
            k = np.arange(c.size, dtype=float)
            bounds = (np.sum(c * h**k), np.sum(k * c * h ** np.maximum(k - 1, 0)),
                      np.sum(k * (k - 1) * c * h ** np.maximum(k - 2, 0)))
            if not (np.all(np.isfinite(c)) and np.all(np.isfinite(bounds))):
                what = ("a coefficient" if not np.all(np.isfinite(c)) else
                        ("the position", "the velocity", "the acceleration")[
                            int(np.argmin(np.isfinite(bounds)))])
                start = trajectory.start_time(segment)
                where = f"on segment {segment} (from t = {start!r} s), row {row}"
                if given is None:
                    raise ValueError(
                        f"{name} must be finite with finite first and second derivatives, but "
                        f"{what} is not finite {where}")
                args = ", ".join(f"{k} = {v!r}" for k, v in given.items())
                raise ValueError(
                    f"{what} of the trajectory overflows {where}, from {args}: the knots and "
                    "their derivatives must be small enough for the segments' durations that the "
                    "trajectory and its first two derivatives stay finite")
    return trajectory


def set_point(x_d) -> PiecewisePolynomial:
    """A constant goal x_d (zero desired velocity and acceleration).

    Args:
        x_d: The goal, a finite scalar or vector.
    """
    return PiecewisePolynomial(_column("x_d", x_d))


def cubic_segment(t0, t1, x0, x1, v0=0.0, v1=0.0) -> PiecewisePolynomial:
    """A cubic from (x0, v0) at t0 to (x1, v1) at t1 (a cubic Hermite segment).

    Args:
        t0: Start time [s], finite.
        t1: End time [s], at least ``MIN_SEGMENT_DURATION`` after ``t0``.
        x0: Start position, a finite scalar or vector.
        x1: End position, of the size of ``x0``.
        v0: Start velocity, a scalar or of the size of ``x0``.
        v1: End velocity, a scalar or of the size of ``x0``.

    Raises:
        ValueError: An argument not finite or of the wrong size, a segment shorter than
            ``MIN_SEGMENT_DURATION``, or a cubic whose values or derivatives overflow.
    """
    given = {"t0": t0, "t1": t1, "x0": x0, "x1": x1, "v0": v0, "v1": v1}
    t0, t1, x0, x1, (v0, v1) = _segment_ends(given)
    with np.errstate(over="ignore", invalid="ignore"):
        return check_trajectory("cubic_segment", PiecewisePolynomial.CubicHermite(
            [t0, t1], np.hstack([x0, x1]), np.hstack([v0, v1])), given=given)


def _segment_ends(given):
    """The checked t0, t1, x0, x1 (columns) and the other ends (v0, v1, ...) broadcast to x0's size."""
    t0, t1 = _check_times(given["t0"], given["t1"])
    x0, x1 = _column("x0", given["x0"]), _column("x1", given["x1"])
    n = x0.shape[0]
    if x1.shape[0] != n:
        raise ValueError(f"x1 must have the size of x0 ({n}), got {x1.shape[0]}")
    others = [_broadcast(k, v, n) for k, v in given.items() if k not in ("t0", "t1", "x0", "x1")]
    return t0, t1, x0, x1, others


def _broadcast(name, value, n):
    column = _column(name, value)
    if column.shape[0] not in (1, n):
        raise ValueError(f"{name} must be a scalar or have the size of x0 ({n}), got {column.shape[0]}")
    return np.broadcast_to(column, (n, 1))


def quintic_segment(t0, t1, x0, x1, v0=0.0, v1=0.0, a0=0.0, a1=0.0) -> PiecewisePolynomial:
    """A quintic from (x0, v0, a0) at t0 to (x1, v1, a1) at t1.

    The six boundary conditions fix the quintic.  Its coefficients are solved
    on the normalised interval tau = (t - t0) / (t1 - t0) in [0, 1] and handed
    to Drake as the polynomial in local time t - t0 (how PiecewisePolynomial
    stores its segments), so the boundary values hold to rounding whatever t0.
    From rest to rest it is x0 + (x1 - x0)(10 tau^3 - 15 tau^4 + 6 tau^5).

    Args:
        t0: Start time [s], finite.
        t1: End time [s], at least ``MIN_SEGMENT_DURATION`` after ``t0``.
        x0: Start position, a finite scalar or vector.
        x1: End position, of the size of ``x0``.
        v0: Start velocity, a scalar or of the size of ``x0``.
        v1: End velocity, a scalar or of the size of ``x0``.
        a0: Start acceleration, a scalar or of the size of ``x0``.
        a1: End acceleration, a scalar or of the size of ``x0``.

    Raises:
        ValueError: An argument not finite or of the wrong size, a segment shorter than
            ``MIN_SEGMENT_DURATION``, or a quintic whose values or derivatives overflow.
    """
    given = {"t0": t0, "t1": t1, "x0": x0, "x1": x1, "v0": v0, "v1": v1, "a0": a0, "a1": a1}
    t0, t1, x0, x1, ends = _segment_ends(given)
    n = x0.shape[0]
    v0, v1, a0, a1 = (e.ravel() for e in ends)
    T = float(t1) - float(t0)
    # Coefficients d of d0 + d1 tau + ... + d5 tau^5; derivatives in tau are T times those in t.
    A = np.array([
        [1, 0, 0, 0, 0, 0],
        [0, 1, 0, 0, 0, 0],
        [0, 0, 2, 0, 0, 0],
        [1, 1, 1, 1, 1, 1],
        [0, 1, 2, 3, 4, 5],
        [0, 0, 2, 6, 12, 20],
    ], dtype=float)
    with np.errstate(over="ignore", invalid="ignore"):
        rhs = np.vstack([x0.ravel(), T * v0, T**2 * a0, x1.ravel(), T * v1, T**2 * a1])
        d = np.linalg.solve(A, rhs)  # 6 x n
        coeffs = d / (T ** np.arange(6))[:, None]  # in s = t - t0
    polynomials = np.array([[Polynomial(coeffs[:, i])] for i in range(n)])
    return check_trajectory("quintic_segment", PiecewisePolynomial([polynomials], [t0, t1]),
                            given=given)


def via_points(times, positions, *, zero_end_velocities=True) -> PiecewisePolynomial:
    """A cubic spline with continuous acceleration through via points.

    Args:
        times: Increasing break times, length k >= 2.
        positions: Array of shape (n, k) (or (k,) for one axis).
        zero_end_velocities: Start and end at rest (clamped spline); False
            gives Drake's not-a-knot spline, which needs 3 or more points.

    Raises:
        ValueError: Times not finite or not increasing by at least ``MIN_SEGMENT_DURATION``,
            positions not finite or of the wrong shape, or a spline that overflows.
    """
    times = check_breaks("times", times)
    pos = np.atleast_2d(check_array("positions", positions))
    if pos.ndim != 2 or pos.shape[1] != times.size:
        raise ValueError(f"positions must have {times.size} columns (one per time), got shape {pos.shape}")
    if not zero_end_velocities and times.size < 3:
        raise ValueError(
            "times must have at least 3 entries when zero_end_velocities=False "
            f"(a not-a-knot spline), got {times.size}")
    if zero_end_velocities:
        zero = np.zeros((pos.shape[0], 1))
        spline = PiecewisePolynomial.CubicWithContinuousSecondDerivatives(times, pos, zero, zero)
    else:
        spline = PiecewisePolynomial.CubicWithContinuousSecondDerivatives(times, pos)
    return check_trajectory("via_points", spline, given={"times": times.tolist(), "positions": positions})


@TemplateSystem.define("DesiredTrajectorySource_", T_list=[float, AutoDiffXd])
def DesiredTrajectorySource_(T):
    class Impl(LeafSystem_[T]):
        """Emits x_d(t), x'_d(t) and x''_d(t) of a PiecewisePolynomial.

        Before the first break the trajectory holds its start, after the last
        its end, with zero velocity and acceleration there
        (``PiecewisePolynomial`` evaluates at the clamped time).

        .. pydrake_system::

            name: DesiredTrajectorySource
            output_ports:
            - desired_state
            - desired_acceleration

        Args:
            trajectory: A column-vector ``PiecewisePolynomial`` of n rows, finite with finite
                first and second derivatives (:func:`check_trajectory`).

        Raises:
            ValueError: ``trajectory`` fails :func:`check_trajectory` (an ArgumentTypeError,
                also a TypeError, if it is not a PiecewisePolynomial).
        """

        def _construct(self, trajectory, converter=None):
            LeafSystem_[T].__init__(self, converter)
            check_trajectory("trajectory", trajectory)
            n = trajectory.rows()
            self._n = n
            self._trajectory = trajectory
            self._velocity = trajectory.derivative(1)
            self._acceleration = trajectory.derivative(2)
            ticket = {self.time_ticket()}
            self._state_port = self.DeclareVectorOutputPort(
                "desired_state", 2 * n, self._calc_state, prerequisites_of_calc=ticket)
            self._accel_port = self.DeclareVectorOutputPort(
                "desired_acceleration", n, self._calc_accel, prerequisites_of_calc=ticket)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._trajectory, converter=converter)

        def get_output_port_desired_state(self):
            return self._state_port

        def get_output_port_desired_acceleration(self):
            return self._accel_port

        @property
        def trajectory(self):
            return self._trajectory

        def _time(self, context):
            t = context.get_time()
            return t.value() if hasattr(t, "value") else float(t)

        def _inside(self, t):
            return self._trajectory.start_time() <= t <= self._trajectory.end_time()

        def desired(self, t: float):
            """(x_d, x'_d, x''_d) at time t as float arrays."""
            x = self._trajectory.value(t).ravel()
            if not self._inside(t):
                zero = np.zeros(self._n)
                return x, zero, zero
            return x, self._velocity.value(t).ravel(), self._acceleration.value(t).ravel()

        def _calc_state(self, context, output):
            x, v, _ = self.desired(self._time(context))
            output.SetFromVector(np.concatenate([x, v]))

        def _calc_accel(self, context, output):
            output.SetFromVector(self.desired(self._time(context))[2])

    return Impl


DesiredTrajectorySource = DesiredTrajectorySource_[None]
