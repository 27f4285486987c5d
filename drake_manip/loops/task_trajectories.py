# Task-space desired motion: pose, spatial velocity and acceleration of an end effector over time.
"""Task-space trajectory sources for operational space control (7.85).

In operational space control "the trajectory is given directly as
end-effector motion x_d, x'_d, x''_d" (section 7.7.2).
:class:`TaskTrajectorySource` evaluates a position ``PiecewisePolynomial``
(3 rows, p_WP of the task point) and an orientation (a constant rotation, or a
Drake ``PiecewiseQuaternionSlerp``) and emits the ports of
:mod:`drake_manip.control.task_space`:

- ``X_WE_desired`` [qw, qx, qy, qz, x, y, z],
- ``V_WE_desired`` [w; v],
- ``A_WE_desired`` [alpha; a].

Before its start and after its end a trajectory holds its end value with
zero velocity and acceleration.  With a constant orientation the source is
made of Drake's C++ blocks (``TrajectorySource``, ``AffineSystem``), so it
adds no Python call to a simulation step.  Builders: :func:`straight_line` (a quintic
between two points, at rest at both ends) and :func:`circle` (a circle
entered from rest with a smooth speed ramp).
"""

from __future__ import annotations

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.common.cpp_template import TemplateClass
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RotationMatrix
from pydrake.systems.framework import DiagramBuilder_, Diagram_, LeafSystem_
from pydrake.systems.primitives import AffineSystem, TrajectorySource
from pydrake.systems.scalar_conversion import TemplateSystem
from pydrake.trajectories import PiecewisePolynomial, PiecewiseQuaternionSlerp

from .. import _template_scope  # noqa: F401  (before the template systems below)
from .._checks import ArgumentTypeError, check_array, check_period, check_positive, check_size
from ..control.task_space import POSE_SIZE
from .trajectories import check_breaks, check_trajectory, quintic_segment

#: The most spline knots :func:`circle` builds (250 revolutions at 80 knots each; about 10 s to build).
MAX_CIRCLE_KNOTS = 20_000

__all__ = ["TaskTrajectorySource", "TaskTrajectorySource_", "circle", "straight_line"]


def straight_line(t0, t1, p0, p1) -> PiecewisePolynomial:
    """A straight segment from p0 at t0 to p1 at t1, at rest at both ends (quintic in time).

    Every point of it lies on the line through p0 and p1: p(t) = p0 + s(t) (p1 - p0)
    with s a quintic from 0 to 1 with zero end velocity and acceleration.

    Args:
        t0: Start time [s].
        t1: End time [s], at least ``MIN_SEGMENT_DURATION`` after ``t0``.
        p0: Start point, 3 finite numbers [m].
        p1: End point, 3 finite numbers [m].

    Raises:
        ValueError: As :func:`~drake_manip.loops.trajectories.quintic_segment`, or a point
            that is not 3 numbers.
    """
    p0 = check_array("p0", p0, unit="m")
    p1 = check_array("p1", p1, unit="m")
    if p0.shape != (3,) or p1.shape != (3,):
        raise ValueError(f"p0 and p1 must be 3 numbers each, got shapes {p0.shape} and {p1.shape}")
    return quintic_segment(t0, t1, p0, p1)


def circle(center, radius, *, period, duration, axes=((1.0, 0.0, 0.0), (0.0, 1.0, 0.0)),
           t0=0.0, ramp_time=None, knots_per_period=80) -> PiecewisePolynomial:
    """A circle p(t) = c + r (cos th(t) u + sin th(t) w), entered from rest.

    The angle th starts at 0 (the point c + r u) with zero speed, its speed
    rises smoothly (a cubic smoothstep) to 2 pi / period over ``ramp_time``
    and stays there until ``t0 + duration``.  The curve is a C2 cubic spline
    through ``knots_per_period`` exact samples per revolution (position error
    of order r (2 pi / knots)^4 / 384 between knots).

    Args:
        center: c, 3 numbers [m].
        radius: r > 0 [m].
        period: Time of one revolution at full speed [s].
        duration: Total time [s].
        axes: Two orthonormal vectors (u, w) spanning the circle's plane.
        t0: Start time [s].
        ramp_time: Time to reach full speed (default: one period / 2).
        knots_per_period: Spline knots per revolution, a positive integer; the whole circle
            has at most ``MAX_CIRCLE_KNOTS`` knots.

    Raises:
        ValueError: An argument not finite or out of range, axes that are not orthonormal,
            more than ``MAX_CIRCLE_KNOTS`` knots or knots closer than ``MIN_SEGMENT_DURATION``
            in time.
    """
    c = check_array("center", center, unit="m")
    r = check_positive("radius", radius, unit="m")
    T = check_period("period", period)
    D = check_positive("duration", duration, unit="s")
    t0 = check_array("t0", t0, unit="s")
    if t0.ndim:
        raise ValueError(f"t0 must be a scalar (s), got shape {t0.shape}")
    t0 = float(t0)
    knots_per_period = check_size("knots_per_period", knots_per_period)
    if isinstance(axes, (str, bytes)) or len(np.shape(axes)) == 0 or len(axes) != 2:
        raise ValueError(f"axes must be two orthonormal 3-vectors (u, w), got {axes!r}")
    u, w = (check_array("axes", a) for a in axes)
    if c.shape != (3,) or u.shape != (3,) or w.shape != (3,):
        raise ValueError("center and the two axes must be 3 numbers each")
    if not np.allclose([u @ u, w @ w, u @ w], [1.0, 1.0, 0.0], atol=1e-9):
        raise ValueError(f"axes must be two orthonormal vectors, got {axes!r}")
    Tr = 0.5 * T if ramp_time is None else check_positive("ramp_time", ramp_time, unit="s")
    Omega = 2.0 * np.pi / T
    knots = knots_per_period * D / T
    if not knots <= MAX_CIRCLE_KNOTS:
        raise ValueError(
            f"duration must be at most {MAX_CIRCLE_KNOTS / knots_per_period * T:.6g} s for period = "
            f"{T!r} s and knots_per_period = {knots_per_period}, got {D!r}: the circle would "
            f"need {knots:.3g} spline knots, more than MAX_CIRCLE_KNOTS = {MAX_CIRCLE_KNOTS}")

    def angle(t):
        s = np.clip((t - t0) / Tr, 0.0, 1.0)
        ramp = Omega * Tr * (s**3 - 0.5 * s**4)
        return np.where(t - t0 < Tr, ramp, Omega * Tr * 0.5 + Omega * (t - t0 - Tr))

    def speed(t):
        s = np.clip((t - t0) / Tr, 0.0, 1.0)
        return Omega * (3 * s**2 - 2 * s**3)

    n = max(int(np.ceil(knots)), 4)
    times = check_breaks("duration", np.linspace(t0, t0 + D, n + 1))
    th = angle(times)
    samples = c[:, None] + r * (np.cos(th)[None, :] * u[:, None] + np.sin(th)[None, :] * w[:, None])
    end_speed = speed(times[-1])
    v0 = np.zeros((3, 1))
    v1 = (r * end_speed * (-np.sin(th[-1]) * u + np.cos(th[-1]) * w)).reshape(3, 1)
    spline = PiecewisePolynomial.CubicWithContinuousSecondDerivatives(times, samples, v0, v1)
    return check_trajectory("circle", spline, given={"center": center, "radius": radius,
                                                     "period": period, "duration": duration})


def _rotation(orientation):
    if isinstance(orientation, RotationMatrix):
        return orientation
    if isinstance(orientation, Quaternion):
        return RotationMatrix(orientation)
    R = check_array("orientation", orientation)
    if R.shape == (4,):
        norm = float(np.linalg.norm(R))
        if not np.isfinite(norm) or norm < 1e-6:
            raise ValueError(f"orientation as a quaternion (w, x, y, z) must have a norm between "
                             f"1e-6 and the float range, got {orientation!r} (norm {norm!r})")
        return RotationMatrix(Quaternion(R / norm))
    if R.shape == (3, 3):
        if not (np.allclose(R.T @ R, np.eye(3), atol=1e-9) and np.linalg.det(R) > 0.0):
            raise ValueError(f"orientation as a 3x3 matrix must be a rotation (R^T R = I, det R = +1 "
                             f"to 1e-9), got {orientation!r}")
        return RotationMatrix(R)
    raise ValueError(
        "orientation must be a PiecewiseQuaternionSlerp, a RotationMatrix, a Quaternion, "
        f"(w, x, y, z) or a 3x3 rotation matrix, got {orientation!r}")


def _position_trajectory(position) -> PiecewisePolynomial:
    if not isinstance(position, PiecewisePolynomial):
        try:
            p = check_array("position", position, unit="m")
        except ArgumentTypeError:
            raise ArgumentTypeError(
                f"position must be a 3-row PiecewisePolynomial or 3 numbers, got {position!r}") from None
        except ValueError:
            p = None
        if p is None or p.shape != (3,):
            raise ValueError(
                f"position must be a 3-row PiecewisePolynomial or 3 numbers, got {position!r}")
        position = PiecewisePolynomial(p.reshape(3, 1))
    if position.rows() != 3 or position.cols() != 1:
        raise ValueError(
            f"position must have 3 rows and 1 column, got {position.rows()} x {position.cols()}")
    return check_trajectory("position", position)


class _DesiredMotion:
    """p_d(t) and R_WD(t) evaluated in Python (float time): pose, velocity, acceleration."""

    def __init__(self, position, orientation):
        self.position = _position_trajectory(position)
        self.velocity_trajectory = self.position.derivative(1)
        self.acceleration_trajectory = self.position.derivative(2)
        if orientation is None:
            orientation = RotationMatrix()
        self.orientation = orientation
        if isinstance(orientation, PiecewiseQuaternionSlerp):
            self.slerp = orientation
            self.q_const = None
        else:
            self.slerp = None
            q = _rotation(orientation).ToQuaternion().wxyz()
            self.q_const = q if q[0] >= 0.0 else -q

    @staticmethod
    def _moving(trajectory, t):
        return trajectory.start_time() <= t <= trajectory.end_time()

    def pose(self, t):
        q = self.q_const if self.slerp is None else self.slerp.orientation(t).wxyz()
        return np.concatenate([q, self.position.value(t).ravel()])

    def velocity(self, t):
        out = np.zeros(6)
        if self.slerp is not None and self._moving(self.slerp, t):
            out[:3] = self.slerp.angular_velocity(t).ravel()
        if self._moving(self.position, t):
            out[3:] = self.velocity_trajectory.value(t).ravel()
        return out

    def acceleration(self, t):
        out = np.zeros(6)
        if self.slerp is not None and self._moving(self.slerp, t):
            out[:3] = self.slerp.angular_acceleration(t).ravel()
        if self._moving(self.position, t):
            out[3:] = self.acceleration_trajectory.value(t).ravel()
        return out


@TemplateSystem.define("_SlerpTaskTrajectory_", T_list=[float, AutoDiffXd])
def _SlerpTaskTrajectory_(T):
    class Impl(LeafSystem_[T]):
        """The three ports of :class:`TaskTrajectorySource` evaluated in Python (slerp orientations).

        .. pydrake_system::

            name: _SlerpTaskTrajectory
            output_ports:
            - X_WE_desired
            - V_WE_desired
            - A_WE_desired
        """

        def _construct(self, position, orientation=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._motion = _DesiredMotion(position, orientation)
            ticket = {self.time_ticket()}
            self.DeclareVectorOutputPort("X_WE_desired", POSE_SIZE, self._calc_pose,
                                         prerequisites_of_calc=ticket)
            self.DeclareVectorOutputPort("V_WE_desired", 6, self._calc_velocity,
                                         prerequisites_of_calc=ticket)
            self.DeclareVectorOutputPort("A_WE_desired", 6, self._calc_acceleration,
                                         prerequisites_of_calc=ticket)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._motion.position, other._motion.orientation,
                            converter=converter)

        def _time(self, context):
            t = context.get_time()
            return t if T is float else t.value()

        def _calc_pose(self, context, output):
            output.SetFromVector(self._motion.pose(self._time(context)))

        def _calc_velocity(self, context, output):
            output.SetFromVector(self._motion.velocity(self._time(context)))

        def _calc_acceleration(self, context, output):
            output.SetFromVector(self._motion.acceleration(self._time(context)))

    return Impl


def _scalar(T, system):
    """``system`` (float) for scalar type T (Drake's own conversion for AutoDiffXd)."""
    return system if T is float else system.ToAutoDiffXd()


@TemplateClass.define("TaskTrajectorySource_", param_list=[(float,), (AutoDiffXd,)])
def TaskTrajectorySource_(param):
    T, = param

    class Impl(Diagram_[T]):
        """Emits a desired end-effector pose, spatial velocity and acceleration over time.

            X_WE_desired = [q_WD(t); p_d(t)],  V_WE_desired = [w_d; p'_d],
            A_WE_desired = [w'_d; p''_d]

        With a constant orientation the system is a small Diagram of Drake's
        C++ blocks: a ``TrajectorySource`` emitting [p_d; p'_d; p''_d] (its
        derivatives zero outside the trajectory's time span) and one
        ``AffineSystem`` per port that places them and the constant
        quaternion, so a simulation step costs no Python call.  With a
        ``PiecewiseQuaternionSlerp`` it holds one Python system that
        evaluates both trajectories (w_d and w'_d from the slerp).

        .. pydrake_system::

            name: TaskTrajectorySource
            output_ports:
            - X_WE_desired
            - V_WE_desired
            - A_WE_desired

        Args:
            position: A 3-row column ``PiecewisePolynomial`` p_d(t) [m], or a
                constant position (3 numbers).
            orientation: A ``PiecewiseQuaternionSlerp`` R_WD(t), or a constant
                (``RotationMatrix``, ``Quaternion``, (w, x, y, z) or 3x3);
                default the identity.

        Raises:
            ValueError: ``position`` is not a 3 x 1 trajectory or 3 finite
                numbers, or ``orientation`` is not one of these forms.
        """

        def __init__(self, position, orientation=None):
            Diagram_[T].__init__(self)
            self._motion = motion = _DesiredMotion(position, orientation)
            builder = DiagramBuilder_[T]()
            if motion.slerp is not None:
                leaf = builder.AddNamedSystem("x_d(t), R_WD(t) slerp",
                                              _SlerpTaskTrajectory_[T](motion.position, motion.slerp))
                ports = {name: leaf.GetOutputPort(name) for name in _PORTS}
            else:
                p = builder.AddNamedSystem("p_d(t), p'_d(t), p''_d(t)", _scalar(T, TrajectorySource(
                    motion.position, output_derivative_order=2, zero_derivatives_beyond_limits=True)))
                ports = {}
                for k, (name, label) in enumerate(zip(_PORTS, _LABELS)):
                    rows = POSE_SIZE if k == 0 else 6
                    D = np.zeros((rows, 9))
                    D[rows - 3:, 3 * k:3 * k + 3] = np.eye(3)
                    y0 = np.zeros(rows)
                    if k == 0:
                        y0[:4] = motion.q_const
                    block = builder.AddNamedSystem(label, _scalar(T, AffineSystem(
                        np.zeros((0, 0)), np.zeros((0, 9)), np.zeros(0), np.zeros((rows, 0)), D, y0)))
                    builder.Connect(p.get_output_port(), block.get_input_port())
                    ports[name] = block.get_output_port()
            for name in _PORTS:
                builder.ExportOutput(ports[name], name)
            builder.BuildInto(self)
            self.set_name("task trajectory source")

        def ToAutoDiffXd(self):
            """This source for AutoDiffXd (the same trajectories).

            (Inside a larger Diagram, Drake's own conversion gives a plain
            Diagram with the same ports and blocks.)
            """
            return TaskTrajectorySource_[AutoDiffXd](self._motion.position, self._motion.orientation)

        def get_output_port_X_WE_desired(self):
            return self.GetOutputPort("X_WE_desired")

        def get_output_port_V_WE_desired(self):
            return self.GetOutputPort("V_WE_desired")

        def get_output_port_A_WE_desired(self):
            return self.GetOutputPort("A_WE_desired")

        @property
        def position(self):
            """p_d(t), the position ``PiecewisePolynomial``."""
            return self._motion.position

        def pose(self, t):
            """X_WE_desired at time t (float array)."""
            return self._motion.pose(t)

        def velocity(self, t):
            """V_WE_desired at time t."""
            return self._motion.velocity(t)

        def acceleration(self, t):
            """A_WE_desired at time t."""
            return self._motion.acceleration(t)

    return Impl


_PORTS = ("X_WE_desired", "V_WE_desired", "A_WE_desired")
_LABELS = ("X_WE_desired = [q_WD; p_d]", "V_WE_desired = [0; p'_d]", "A_WE_desired = [0; p''_d]")

TaskTrajectorySource = TaskTrajectorySource_[None]
