# Operational tasks: which coordinates of a frame's pose a controller servoes, and their kinematics in a plant.
"""Task-space (operational-space) coordinates (7.75).

A task is a frame E of the robot (a point P fixed in it) and a choice of the
coordinates of its pose that a controller servoes: the chapter's x.  The six
spatial coordinates are ordered as Drake orders a spatial velocity, rotation
first:

    ``rx ry rz x y z``  ->  [w_WE; v_WP]   (angular, then translational; world frame)

A task selects m of them (``axes=("x", "y", "z")`` for a position task, all
six for position and orientation, ``("x", "z")`` for the vertical two-link
arm) or any m orthonormal combinations of them (a selection matrix S, m x 6,
e.g. the normal of a tilted wall).  Task quantities are S times the spatial
ones: x' = S V_WE = S J q', x'' = S A_WE.

Ports of every task-space system (vectors, so that diagrams convert to
AutoDiffXd and log with ``VectorLogSink``):

- ``X_WE``, ``X_WE_desired``: a pose as 7 numbers [qw, qx, qy, qz, x, y, z]
  (unit quaternion of R_WE, then p_WP);
- ``V_WE``, ``V_WE_desired``: spatial velocity [w_WE; v_WP] (6);
- ``A_WE_desired``: spatial acceleration [alpha_WE; a_WP] (6).

Position errors are p_WP - p_WP,d; orientation errors are the rotation vector
of R_WE R_WD^T (:mod:`drake_manip.control.orientation`).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np
from pydrake.common.eigen_geometry import Quaternion_
from pydrake.math import RigidTransform_, RotationMatrix_
from pydrake.multibody.plant import MultibodyPlant_
from pydrake.multibody.tree import JacobianWrtVariable

from ..robots.frame_names import frame_not_found_message
from .orientation import _offset_rotation_vector_floats, relative_rotation_vector

__all__ = [
    "AXIS_NAMES",
    "POSE_SIZE",
    "OperationalTask",
    "TaskFrame",
    "as_task",
    "task_rows",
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

    Example::

        OperationalTask(axes=("x", "z"))          # the vertical two-link arm's hand
        OperationalTask.pose(point=(0, 0, 0.1))   # a tool tip 10 cm along E's z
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
            ValueError: The plant has no such frame (the message names it and lists the
                plant's frames, the closest matches first).
        """
        try:
            if self.model_instance is not None:
                if not plant.HasModelInstanceNamed(self.model_instance):
                    raise ValueError(f"{name}.model_instance {self.model_instance!r} is not in the plant")
                instance = plant.GetModelInstanceByName(self.model_instance)
                if not plant.HasFrameNamed(self.frame, instance):
                    raise ValueError(frame_not_found_message(plant, f"{name}.frame", self.frame, instance))
                return plant.GetFrameByName(self.frame, instance)
            if not plant.HasFrameNamed(self.frame):
                raise ValueError(frame_not_found_message(plant, f"{name}.frame", self.frame))
            return plant.GetFrameByName(self.frame)
        except RuntimeError as err:  # e.g. the name is in several model instances
            raise ValueError(f"{name}.frame {self.frame!r}: {err}") from None


def as_task(task, *, name="task") -> "OperationalTask":
    """``task``, or the default position task for None; anything else is a ValueError.

    Args:
        task: An :class:`OperationalTask` or None.
        name: The argument's name for the error message.
    """
    task = OperationalTask() if task is None else task
    if not isinstance(task, OperationalTask):
        raise ValueError(f"{name} must be an OperationalTask, got {type(task).__name__}")
    return task


def pose_vector(X) -> np.ndarray:
    """[qw, qx, qy, qz, x, y, z] of a pose (quaternion with qw >= 0).

    Args:
        X: A ``RigidTransform`` (float or AutoDiffXd).
    """
    q = X.rotation().ToQuaternion().wxyz()
    if (q[0].value() if hasattr(q[0], "value") else q[0]) < 0.0:
        q = -q
    return np.concatenate([q, X.translation()])


def pose_from_vector(x) -> RigidTransform_:
    """The ``RigidTransform`` of a pose vector (its quaternion normalized).

    Args:
        x: [qw, qx, qy, qz, x, y, z] (floats or AutoDiffXd).
    """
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
        task = as_task(task)
        self.plant = plant
        self.task = task
        self.frame = task.find_frame(plant)
        self.world = plant.world_frame()
        self.point = np.asarray(task.point)
        self.has_point = any(x != 0.0 for x in task.point)
        self.point_floats = tuple(self.point.tolist())
        S = task.selection
        self.S = S
        self.rows, self.full = _row_map(S.shape, S.tobytes())
        # Position-only axis-aligned tasks: their rows of [e_o; e_p] index e_p alone.
        self.position_rows = (self.rows - 3 if self.rows is not None and self.rows.min() >= 3
                              else None)
        self.scalar_is_float = type(plant) is _FLOAT_PLANT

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

    def _spatial_error_floats(self, X, x_desired, orientation=True) -> list:
        """:meth:`spatial_error` as a list of six Python floats (float plant and pose), or of the
        three of p_WP - p_d without ``orientation``.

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
        e = []
        if orientation:
            e += _offset_rotation_vector_floats(R, (wd / n, xd / n, yd / n, zd / n))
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
        if self.position_rows is not None and x_desired.dtype != object and self.scalar_is_float:
            e = np.array(self._spatial_error_floats(X, x_desired, orientation=False))
            return e[self.position_rows], self.select(V6)
        return self.select(self.spatial_error(X, x_desired)), self.select(V6)


_FLOAT_PLANT = MultibodyPlant_[float]


@functools.lru_cache(maxsize=64)
def _row_map(shape, data):
    """(rows, full) of a selection matrix S given by its shape and bytes: an axis-aligned S picks
    the rows ``rows`` of a spatial vector (None otherwise), and ``full`` means S = I (6 axes)."""
    S = np.frombuffer(data, dtype=float).reshape(shape)
    aligned = bool(np.all(np.count_nonzero(S, axis=1) == 1) and np.all(np.abs(S).sum(axis=1) == 1))
    rows = np.array([int(np.flatnonzero(row)[0]) for row in S]) if aligned else None
    if rows is not None:
        rows.setflags(write=False)
    full = aligned and shape[0] == 6 and np.array_equal(rows, np.arange(6))
    return rows, full


def task_rows(task, axes, *, name="force_axes") -> tuple:
    """The row indices of ``axes`` (labels or indices) in ``task``, in the order given.

    Args:
        task: The :class:`OperationalTask`.
        axes: A label, an index, or a sequence of them (``True`` and ``False``
            are not indices); None or empty for none.
        name: The argument's name for error messages.

    Raises:
        ValueError: An entry is not an axis of the task, or an axis repeats.
    """
    if axes is None:
        return ()
    if isinstance(axes, (str, int, np.integer)):
        axes = (axes,)
    rows = []
    for a in axes:
        if isinstance(a, str) and a in task.labels:
            rows.append(task.labels.index(a))
        elif isinstance(a, (int, np.integer)) and not isinstance(a, bool) and 0 <= a < task.num_axes:
            rows.append(int(a))
        else:
            raise ValueError(
                f"{name} entry {a!r} is not an axis of the task {task.labels}: {name} must name "
                f"axes of the task or index them (0..{task.num_axes - 1})")
    if len(set(rows)) != len(rows):
        raise ValueError(f"{name} must not repeat an axis, got {axes!r}")
    return tuple(rows)
