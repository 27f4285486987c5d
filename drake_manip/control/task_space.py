# Operational-space tasks: which coordinates of a frame's pose are controlled, their kinematics and servo.
"""Task-space (operational-space) coordinates.

A task is a frame E of the robot (a point P fixed in it) and a choice of the
coordinates of its pose that a controller servoes: the chapter's x (7.75).
The six spatial coordinates are ordered as Drake orders a spatial velocity,
rotation first:

    ``rx ry rz x y z``  ->  [w_WE; v_WP]   (angular, then translational; world frame)

A task selects m of them (``axes=("x", "y", "z")`` for a position task,
all six for position and orientation, ``("x", "z")`` for the vertical
two-link arm) or any m orthonormal combinations of them (a selection matrix
S, m x 6, e.g. the normal of a tilted wall).  Task quantities are S times the
spatial ones: x' = S V_WE = S J q' (the task Jacobian J_task = S J), x'' = S
A_WE.

Ports (a convention for all drake_manip task-space systems; vectors, so that
diagrams convert to AutoDiffXd and log with ``VectorLogSink``):

- ``X_WE``, ``X_WE_desired``: a pose as 7 numbers [qw, qx, qy, qz, x, y, z]
  (unit quaternion of R_WE, then p_WP), the order of a Drake free body's
  positions;
- ``V_WE``, ``V_WE_desired``: spatial velocity [w_WE; v_WP] (6);
- ``A_WE_desired``: spatial acceleration [alpha_WE; a_WP] (6).

These are always full poses; the task's selection picks what is controlled.
Position errors are p_WP - p_WP,d; orientation errors are the rotation
vector of R_WE R_WD^T (:mod:`drake_manip.control.orientation`).

The servo (7.85) computes the unit-mass task acceleration

    F' = x''_d - k'_v (x' - x'_d) - k'_p (x - x_d)

on the task's m axes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.common.eigen_geometry import Quaternion_
from pydrake.math import RigidTransform_, RotationMatrix_
from pydrake.multibody.plant import MultibodyPlant_
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .._checks import check_sampling_period
from ..robots.control_model import check_control_model
from .law_system import ControlLawSystem as ControlModel
from .orientation import _offset_rotation_vector_floats, relative_rotation_vector
from .servo import servo_gains

__all__ = [
    "AXIS_NAMES",
    "POSE_SIZE",
    "OperationalTask",
    "TaskFrame",
    "TaskKinematics",
    "TaskKinematics_",
    "TaskSpaceServo",
    "TaskSpaceServo_",
    "pose_error",
    "pose_from_vector",
    "pose_vector",
]

AXIS_NAMES = ("rx", "ry", "rz", "x", "y", "z")
"""The six spatial task coordinates, in Drake's spatial-vector order (rotation first)."""

POSE_SIZE = 7
"""Length of a pose vector [qw, qx, qy, qz, x, y, z]."""

_TASK_PRESETS = {
    "position": ("x", "y", "z"),
    "orientation": ("rx", "ry", "rz"),
    "pose": AXIS_NAMES,
}


def _selection_from_axes(axes):
    """(selection matrix m x 6, labels) from axis names or a matrix."""
    if isinstance(axes, str):
        if axes not in _TASK_PRESETS:
            raise ValueError(
                f"axes must be one of {sorted(_TASK_PRESETS)}, a sequence of names from "
                f"{AXIS_NAMES}, or an m x 6 selection matrix, got {axes!r}")
        axes = _TASK_PRESETS[axes]
    arr = None
    try:
        arr = np.asarray(axes, dtype=float)
    except (TypeError, ValueError):
        pass
    if arr is not None and arr.ndim == 2:
        if arr.shape[1] != 6 or not 1 <= arr.shape[0] <= 6:
            raise ValueError(f"axes as a selection matrix must be m x 6 with 1 <= m <= 6, got shape {arr.shape}")
        if not np.all(np.isfinite(arr)) or not np.allclose(arr @ arr.T, np.eye(arr.shape[0]), atol=1e-9):
            raise ValueError("axes as a selection matrix must have orthonormal rows (S S^T = I)")
        return arr.copy(), tuple(f"s{i}" for i in range(arr.shape[0]))
    names = tuple(axes)
    if not names or any(a not in AXIS_NAMES for a in names) or len(set(names)) != len(names):
        raise ValueError(
            f"axes must be distinct names from {AXIS_NAMES} (or 'position', 'orientation', "
            f"'pose', or an m x 6 selection matrix), got {axes!r}")
    S = np.zeros((len(names), 6))
    for row, name in enumerate(names):
        S[row, AXIS_NAMES.index(name)] = 1.0
    return S, names


@dataclass(frozen=True)
class OperationalTask:
    """A frame of the robot and the coordinates of its pose a controller servoes.

    Args:
        frame: Name of the task frame E in the control model (default
            ``"end_effector"``, which every drake_manip model defines).
        axes: ``"position"`` (x y z, the default), ``"orientation"`` (rx ry
            rz), ``"pose"`` (all six), a sequence of names from
            :data:`AXIS_NAMES`, or an m x 6 selection matrix S with
            orthonormal rows acting on [w; v].
        point: p_EP, the controlled point P in frame E [m] (default its origin).
        model_instance: Name of the model instance holding ``frame``, when
            several do (default: the frame name must be unique).

    Attributes:
        selection: S, m x 6.
        labels: Names of the m task coordinates (axis names, or s0, s1, ...).
    """

    frame: str = "end_effector"
    axes: object = "position"
    point: tuple = (0.0, 0.0, 0.0)
    model_instance: str | None = None
    selection: np.ndarray = field(init=False, repr=False, compare=False)
    labels: tuple = field(init=False, compare=False)

    def __post_init__(self):
        if not isinstance(self.frame, str) or not self.frame:
            raise ValueError(f"frame must be a frame name, got {self.frame!r}")
        S, labels = _selection_from_axes(self.axes)
        point = np.asarray(self.point, dtype=float)
        if point.shape != (3,) or not np.all(np.isfinite(point)):
            raise ValueError(f"point must be 3 finite numbers (p_EP in frame E, m), got {self.point!r}")
        if isinstance(self.axes, str):
            axes = self.axes
        elif labels[0] in AXIS_NAMES:
            axes = labels
        else:
            axes = tuple(tuple(float(v) for v in row) for row in S)
        object.__setattr__(self, "axes", axes)
        object.__setattr__(self, "point", tuple(float(x) for x in point))
        object.__setattr__(self, "selection", S)
        object.__setattr__(self, "labels", labels)

    @classmethod
    def position(cls, frame="end_effector", **kwargs) -> "OperationalTask":
        """A task on the position of ``frame`` (3 axes)."""
        return cls(frame=frame, axes="position", **kwargs)

    @classmethod
    def pose(cls, frame="end_effector", **kwargs) -> "OperationalTask":
        """A task on the position and orientation of ``frame`` (6 axes)."""
        return cls(frame=frame, axes="pose", **kwargs)

    @property
    def num_axes(self) -> int:
        """m, the number of task coordinates."""
        return self.selection.shape[0]

    @property
    def has_orientation(self) -> bool:
        """Whether any task coordinate involves the orientation."""
        return bool(np.any(self.selection[:, :3] != 0.0))

    def find_frame(self, plant, *, name="task"):
        """The task frame in ``plant``.

        Raises:
            ValueError: The plant has no such frame (the message names it).
        """
        try:
            if self.model_instance is not None:
                if not plant.HasModelInstanceNamed(self.model_instance):
                    raise ValueError(f"{name}.model_instance {self.model_instance!r} is not in the plant")
                instance = plant.GetModelInstanceByName(self.model_instance)
                if not plant.HasFrameNamed(self.frame, instance):
                    raise ValueError(
                        f"{name}.frame {self.frame!r} is not a frame of model instance "
                        f"{self.model_instance!r}")
                return plant.GetFrameByName(self.frame, instance)
            if not plant.HasFrameNamed(self.frame):
                raise ValueError(f"{name}.frame {self.frame!r} is not a frame of the plant")
            return plant.GetFrameByName(self.frame)
        except RuntimeError as err:  # e.g. the name is in several model instances
            raise ValueError(f"{name}.frame {self.frame!r}: {err}") from None


def pose_vector(X) -> np.ndarray:
    """[qw, qx, qy, qz, x, y, z] of a ``RigidTransform`` (quaternion with qw >= 0)."""
    q = X.rotation().ToQuaternion().wxyz()
    if (q[0].value() if hasattr(q[0], "value") else q[0]) < 0.0:
        q = -q
    return np.concatenate([q, X.translation()])


def pose_from_vector(x) -> RigidTransform_:
    """The ``RigidTransform`` of a pose vector [qw, qx, qy, qz, x, y, z] (quaternion normalized)."""
    x = np.asarray(x)
    if x.shape != (POSE_SIZE,):
        raise ValueError(f"a pose vector has {POSE_SIZE} entries [qw, qx, qy, qz, x, y, z], got shape {x.shape}")
    T = type(x[0]) if x.dtype == object else float
    q = x[:4] / np.sqrt(x[:4] @ x[:4])
    R = RotationMatrix_[T](Quaternion_[T](q))
    return RigidTransform_[T](R, x[4:])


def pose_error(x, x_desired) -> np.ndarray:
    """The six spatial errors [e_o; p - p_d] of pose vectors (world frame).

    e_o is the rotation vector of R_WE R_WD^T (see :mod:`drake_manip.control.orientation`).

    Args:
        x: Actual pose vector [qw, qx, qy, qz, x, y, z].
        x_desired: Desired pose vector.
    """
    x = np.asarray(x)
    xd = np.asarray(x_desired)
    qa = x[:4] / np.sqrt(x[:4] @ x[:4])
    qd = xd[:4] / np.sqrt(xd[:4] @ xd[:4])
    return np.concatenate([relative_rotation_vector(qa, qd), x[4:] - xd[4:]])


class TaskFrame:
    """An :class:`OperationalTask` resolved in one plant: its kinematics and errors.

    Holds the task frame of ``plant`` (of any scalar type) and evaluates, at a
    Context of that plant, the pose X_WE, the spatial Jacobian J (V_WE = J v)
    and the bias J' v, and the task errors against a desired pose.  The
    controllers of :mod:`drake_manip.control.operational_space` and
    :mod:`drake_manip.control.jacobian_transpose` are built on it.

    Args:
        plant: A finalized MultibodyPlant.
        task: The :class:`OperationalTask`.

    Raises:
        ValueError: The task's frame is not in the plant.
    """

    def __init__(self, plant, task):
        if not isinstance(task, OperationalTask):
            raise ValueError(f"task must be an OperationalTask, got {type(task).__name__}")
        self.plant = plant
        self.task = task
        self.frame = task.find_frame(plant)
        self.world = plant.world_frame()
        self.point = np.asarray(task.point)
        self.has_point = bool(np.any(self.point != 0.0))
        self.point_floats = tuple(self.point.tolist())
        S = task.selection
        self.S = S
        m = task.num_axes
        # Axis-aligned tasks pick rows instead of multiplying by S.
        aligned = bool(np.all(np.count_nonzero(S, axis=1) == 1) and np.all(np.abs(S).sum(axis=1) == 1))
        self.rows = np.array([int(np.flatnonzero(row)[0]) for row in S]) if aligned else None
        self.full = aligned and m == 6 and np.array_equal(self.rows, np.arange(6))
        self.scalar_is_float = type(plant) is MultibodyPlant_[float]

    @property
    def num_axes(self) -> int:
        return self.task.num_axes

    def select(self, spatial):
        """S times a 6-vector or a 6 x n matrix."""
        if self.full:
            return spatial
        if self.rows is not None:
            return spatial[self.rows]
        return self.S @ spatial

    def kinematics(self, context):
        """(X_WE, J6, A6): E's pose in the world (rotation of E, origin of E), the
        6 x nv Jacobian [w_WE; v_WP] = J6 v and the bias J6' v ([alpha; a])."""
        plant = self.plant
        X = self.frame.CalcPoseInWorld(context)
        J6 = plant.CalcJacobianSpatialVelocity(
            context, JacobianWrtVariable.kV, self.frame, self.point, self.world, self.world)
        A6 = plant.CalcBiasSpatialAcceleration(
            context, JacobianWrtVariable.kV, self.frame, self.point, self.world,
            self.world).get_coeffs()
        return X, J6, A6

    def position(self, X):
        """p_WP of the task point from E's pose."""
        if self.has_point:
            return X.translation() + X.rotation().matrix() @ self.point
        return X.translation()

    def pose_vector(self, X):
        """[qw, qx, qy, qz, x, y, z] of E's orientation and the task point."""
        return np.concatenate([X.rotation().ToQuaternion().wxyz(), self.position(X)])

    def spatial_error(self, X, x_desired):
        """[e_o; p_WP - p_d] (6) against a desired pose vector."""
        if x_desired.dtype != object and self.scalar_is_float:
            return np.array(self._spatial_error_floats(X, x_desired))
        q = X.rotation().ToQuaternion().wxyz()
        qd = x_desired[:4]
        qd = qd / np.sqrt(qd[0] * qd[0] + qd[1] * qd[1] + qd[2] * qd[2] + qd[3] * qd[3])
        return np.concatenate([relative_rotation_vector(q, qd), self.position(X) - x_desired[4:]])

    def _spatial_error_floats(self, X, x_desired) -> list:
        """:meth:`spatial_error` as a list of six Python floats (float plant and pose).

        Scalar arithmetic on Python floats is several times faster than numpy's
        on arrays of three or four entries.
        """
        wd, xd, yd, zd, px, py, pz = x_desired.tolist()
        n = math.sqrt(wd * wd + xd * xd + yd * yd + zd * zd)
        if not n > 0.0:  # zero or NaN: no orientation to servo to
            raise RuntimeError(
                "X_WE_desired must start with a nonzero quaternion (qw, qx, qy, qz), "
                f"got {[wd, xd, yd, zd]}")
        R = X.GetAsMatrix34().tolist()  # [R_WE | p_WE], one call
        e = list(_offset_rotation_vector_floats(R, (wd / n, xd / n, yd / n, zd / n)))
        if self.has_point:
            a, b, c = self.point_floats
            e += (R[0][3] + R[0][0] * a + R[0][1] * b + R[0][2] * c - px,
                  R[1][3] + R[1][0] * a + R[1][1] * b + R[1][2] * c - py,
                  R[2][3] + R[2][0] * a + R[2][1] * b + R[2][2] * c - pz)
        else:
            e += (R[0][3] - px, R[1][3] - py, R[2][3] - pz)
        return e

    def errors(self, X, J6, v, x_desired, V_desired=None):
        """(e, e') on the task axes: S [e_o; p - p_d] and S (J6 v - V_d)."""
        V6 = J6 @ v
        if V_desired is not None:
            V6 -= V_desired
        if self.full:
            return self.spatial_error(X, x_desired), V6
        return self.select(self.spatial_error(X, x_desired)), self.select(V6)


@TemplateSystem.define("TaskKinematics_", T_list=[float, AutoDiffXd])
def TaskKinematics_(T):
    class Impl(LeafSystem_[T], ControlModel):
        """Forward kinematics of a task frame: x = f(q), x' = J(q) q' (Fig 7.21's feedback).

        .. pydrake_system::

            name: TaskKinematics
            input_ports:
            - estimated_state
            output_ports:
            - X_WE
            - V_WE

        Args:
            control_model: A finalized MultibodyPlant.
            task: The :class:`OperationalTask` whose frame (and point) is reported.
        """

        def _construct(self, control_model, task=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            check_control_model(control_model)
            task = OperationalTask() if task is None else task
            if not isinstance(task, OperationalTask):
                raise ValueError(f"task must be an OperationalTask, got {type(task).__name__}")
            self._task = task
            self._frame = TaskFrame(control_model, task)
            nx = control_model.num_positions() + control_model.num_velocities()
            self._state = self.DeclareVectorInputPort("estimated_state", nx)
            self._declare_control_model(control_model, self._state)
            tickets = {self._control_context_cache.ticket()}
            self._pose_port = self.DeclareVectorOutputPort(
                "X_WE", POSE_SIZE, self._calc_pose, prerequisites_of_calc=tickets)
            self._velocity_port = self.DeclareVectorOutputPort(
                "V_WE", 6, self._calc_velocity, prerequisites_of_calc=tickets)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._control_model.ToScalarType[T](), other._task,
                            converter=converter)

        def get_input_port_estimated_state(self):
            return self._state

        def get_output_port_X_WE(self):
            return self._pose_port

        def get_output_port_V_WE(self):
            return self._velocity_port

        @property
        def task(self):
            return self._task

        def _calc_pose(self, context, output):
            c = self._control_context(context)
            output.SetFromVector(self._frame.pose_vector(self._frame.frame.CalcPoseInWorld(c)))

        def _calc_velocity(self, context, output):
            c = self._control_context(context)
            _, J6, _ = self._frame.kinematics(c)
            output.SetFromVector(J6 @ self._control_model.GetVelocities(c))

    return Impl


TaskKinematics = TaskKinematics_[None]


@TemplateSystem.define("TaskSpaceServo_", T_list=[float, AutoDiffXd])
def TaskSpaceServo_(T):
    class Impl(LeafSystem_[T]):
        """Unit-mass task-space servo (7.85).

            F' = S A_d - k'_v S (V - V_d) - k'_p S e,   e = [e_o; p - p_d]

        on the task's m axes (S its selection), with e_o the rotation vector of
        R_WE R_WD^T.  ``V_WE_desired`` and ``A_WE_desired`` are optional (zero
        when not connected: a goal-position servo).  Gains per task axis, designed from omega and
        zeta as k'_p = omega^2, k'_v = 2 zeta omega (7.27, 7.28).

        .. pydrake_system::

            name: TaskSpaceServo
            input_ports:
            - X_WE
            - V_WE
            - X_WE_desired
            - V_WE_desired (optional)
            - A_WE_desired (optional)
            output_ports:
            - commanded_acceleration

        Args:
            task: The :class:`OperationalTask` (its selection sets m).
            omega: Closed-loop frequency per task axis [rad/s].
            zeta: Damping ratio (default 1).
            kp: k'_p per axis [1/s^2], instead of omega.
            kv: k'_v per axis [1/s], instead of omega.
            sampling_period: None for a continuous law, else the period [s].
        """

        def _construct(self, task=None, *, omega=None, zeta=1.0, kp=None, kv=None,
                       sampling_period=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            task = OperationalTask() if task is None else task
            if not isinstance(task, OperationalTask):
                raise ValueError(f"task must be an OperationalTask, got {type(task).__name__}")
            self._task = task
            m = task.num_axes
            self._kp, self._kv, _ = servo_gains(m, omega=omega, zeta=zeta, kp=kp, kv=kv)
            self._S = task.selection
            self._period = check_sampling_period(sampling_period)
            self._args = dict(kp=self._kp, kv=self._kv, sampling_period=self._period)
            self._pose = self.DeclareVectorInputPort("X_WE", POSE_SIZE)
            self._velocity = self.DeclareVectorInputPort("V_WE", 6)
            self._pose_d = self.DeclareVectorInputPort("X_WE_desired", POSE_SIZE)
            self._velocity_d = self.DeclareVectorInputPort("V_WE_desired", 6)
            self._acceleration_d = self.DeclareVectorInputPort("A_WE_desired", 6)
            if self._period is None:
                self._output = self.DeclareVectorOutputPort(
                    "commanded_acceleration", m, self._calc_output,
                    prerequisites_of_calc={self.all_input_ports_ticket()})
            else:
                self._held = self.DeclareDiscreteState(m)
                self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._update)
                self._output = self.DeclareStateOutputPort("commanded_acceleration", self._held)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._task, converter=converter, **other._args)

        def get_input_port_X_WE(self):
            return self._pose

        def get_input_port_V_WE(self):
            return self._velocity

        def get_input_port_X_WE_desired(self):
            return self._pose_d

        def get_input_port_V_WE_desired(self):
            return self._velocity_d

        def get_input_port_A_WE_desired(self):
            return self._acceleration_d

        def get_output_port_commanded_acceleration(self):
            return self._output

        @property
        def task(self):
            return self._task

        @property
        def gains(self):
            """The unit-mass gains (k'_p, k'_v) per task axis."""
            return self._kp.copy(), self._kv.copy()

        def _law(self, context):
            e = self._S @ pose_error(self._pose.Eval(context), self._pose_d.Eval(context))
            V = self._velocity.Eval(context)
            if self._velocity_d.HasValue(context):
                V = V - self._velocity_d.Eval(context)
            edot = self._S @ V
            f = -self._kv * edot - self._kp * e
            if self._acceleration_d.HasValue(context):
                f = f + self._S @ self._acceleration_d.Eval(context)
            return f

        def _calc_output(self, context, output):
            output.SetFromVector(self._law(context))

        def _update(self, context, discrete_state):
            discrete_state.get_mutable_vector(self._held).SetFromVector(self._law(context))

    return Impl


TaskSpaceServo = TaskSpaceServo_[None]
