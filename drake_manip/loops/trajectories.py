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

__all__ = [
    "DesiredTrajectorySource",
    "DesiredTrajectorySource_",
    "cubic_segment",
    "quintic_segment",
    "set_point",
    "via_points",
]


def _column(name, value):
    arr = np.atleast_1d(np.asarray(value, dtype=float))
    if arr.ndim != 1 or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be a finite scalar or vector, got {value!r}")
    return arr.reshape(-1, 1)


def _check_times(t0, t1):
    if not (np.isfinite(t0) and np.isfinite(t1)) or t1 <= t0:
        raise ValueError(f"t1 must be greater than t0, got t0 = {t0!r}, t1 = {t1!r}")


def set_point(x_d) -> PiecewisePolynomial:
    """A constant goal x_d (zero desired velocity and acceleration)."""
    return PiecewisePolynomial(_column("x_d", x_d))


def cubic_segment(t0, t1, x0, x1, v0=0.0, v1=0.0) -> PiecewisePolynomial:
    """A cubic from (x0, v0) at t0 to (x1, v1) at t1 (a cubic Hermite segment)."""
    _check_times(t0, t1)
    x0, x1 = _column("x0", x0), _column("x1", x1)
    n = x0.shape[0]
    if x1.shape[0] != n:
        raise ValueError(f"x1 must have the size of x0 ({n}), got {x1.shape[0]}")
    v0 = np.broadcast_to(_column("v0", v0), (n, 1))
    v1 = np.broadcast_to(_column("v1", v1), (n, 1))
    return PiecewisePolynomial.CubicHermite(
        [t0, t1], np.hstack([x0, x1]), np.hstack([v0, v1]))


def quintic_segment(t0, t1, x0, x1, v0=0.0, v1=0.0, a0=0.0, a1=0.0) -> PiecewisePolynomial:
    """A quintic from (x0, v0, a0) at t0 to (x1, v1, a1) at t1.

    The six boundary conditions fix the quintic.  Its coefficients are solved
    on the normalised interval tau = (t - t0) / (t1 - t0) in [0, 1] and handed
    to Drake as the polynomial in local time t - t0 (how PiecewisePolynomial
    stores its segments), so the boundary values hold to rounding whatever t0.
    From rest to rest it is x0 + (x1 - x0)(10 tau^3 - 15 tau^4 + 6 tau^5).
    """
    _check_times(t0, t1)
    x0, x1 = _column("x0", x0), _column("x1", x1)
    n = x0.shape[0]
    if x1.shape[0] != n:
        raise ValueError(f"x1 must have the size of x0 ({n}), got {x1.shape[0]}")
    v0, v1, a0, a1 = (np.broadcast_to(_column(k, v), (n, 1)).ravel()
                      for k, v in (("v0", v0), ("v1", v1), ("a0", a0), ("a1", a1)))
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
    rhs = np.vstack([x0.ravel(), T * v0, T**2 * a0, x1.ravel(), T * v1, T**2 * a1])
    d = np.linalg.solve(A, rhs)  # 6 x n
    coeffs = d / (T ** np.arange(6))[:, None]  # in s = t - t0
    polynomials = np.array([[Polynomial(coeffs[:, i])] for i in range(n)])
    return PiecewisePolynomial([polynomials], [float(t0), float(t1)])


def via_points(times, positions, *, zero_end_velocities=True) -> PiecewisePolynomial:
    """A cubic spline with continuous acceleration through via points.

    Args:
        times: Increasing break times, length k >= 2.
        positions: Array of shape (n, k) (or (k,) for one axis).
        zero_end_velocities: Start and end at rest (clamped spline); False
            gives Drake's not-a-knot spline, which needs 3 or more points.

    Raises:
        ValueError: Times not increasing, positions of the wrong shape.
    """
    times = np.asarray(times, dtype=float)
    pos = np.atleast_2d(np.asarray(positions, dtype=float))
    if times.ndim != 1 or times.size < 2 or np.any(np.diff(times) <= 0):
        raise ValueError(f"times must be increasing with at least 2 entries, got {times.tolist()}")
    if pos.ndim != 2 or pos.shape[1] != times.size:
        raise ValueError(f"positions must have {times.size} columns (one per time), got shape {pos.shape}")
    if not np.all(np.isfinite(pos)):
        raise ValueError(f"positions must be finite, got {positions!r}")
    if not zero_end_velocities and times.size < 3:
        raise ValueError(
            "times must have at least 3 entries when zero_end_velocities=False "
            f"(a not-a-knot spline), got {times.size}")
    if zero_end_velocities:
        zero = np.zeros((pos.shape[0], 1))
        return PiecewisePolynomial.CubicWithContinuousSecondDerivatives(times, pos, zero, zero)
    return PiecewisePolynomial.CubicWithContinuousSecondDerivatives(times, pos)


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
            trajectory: A column-vector ``PiecewisePolynomial`` of n rows.
        """

        def _construct(self, trajectory, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not isinstance(trajectory, PiecewisePolynomial):
                raise ValueError(
                    f"trajectory must be a PiecewisePolynomial, got {type(trajectory).__name__}")
            if trajectory.cols() != 1:
                raise ValueError(f"trajectory must be a column vector, got {trajectory.cols()} columns")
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
