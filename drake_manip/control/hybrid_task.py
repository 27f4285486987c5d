# Hybrid tasks (Fig 7.28): a task split into motion and force directions, and the steady state of a rigid contact.
"""Hybrid position/force tasks and their steady state on a rigid contact (Fig 7.28).

A task in contact with its environment is split, in the coordinates of a
compliance frame (the rows of an
:class:`~drake_manip.control.operational_task.OperationalTask`'s selection S),
into motion-controlled and force-controlled directions: Omega_bar is the
diagonal selection of the force rows, Omega = I - Omega_bar (Khatib 1987).

On a rigid surface (x''_n = 0) with the contact's force on the robot F_c (task
coordinates), the task dynamics Lambda x'' + mu + p = F + F_c give, on the
motion rows t and the force rows n,

    x''_t = F'_t + Lambda_tt^-1 F_c,t,
    F_m = F_force - Lambda_nt Lambda_tt^-1 F_c,t        (F_m = -F_c,n).

A tangential contact force (friction) is a disturbance on the motion servo,
with the steady error e_t = Lambda_tt^-1 F_c,t / k'_p (7.40, 7.41, the task
inertia along the tangent as the mass: :func:`steady_tangential_error`), and
through the off-diagonal task inertia it shifts the normal force of the
proportional force loop (:func:`steady_normal_force`); an integral term
removes that offset.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable

from .._checks import (ArgumentTypeError, as_gain_vector, check_array, check_nonnegative, check_number,
                       check_result, overflow_checked)
from .operational_task import AXIS_NAMES, OperationalTask, task_rows
from .task_dynamics import DEFAULT_SINGULARITY_THRESHOLD, operational_space_terms

__all__ = [
    "HybridTask",
    "contact_task_force",
    "steady_normal_force",
    "steady_tangential_error",
]


def _unit(name, v):
    v = check_array(name, v)
    if v.shape != (3,) or not np.any(v != 0.0):
        raise ValueError(f"{name} must be a non-zero 3-vector, got {v!r}")
    v = v / np.max(np.abs(v))  # scaled first, so that the norm of a huge vector cannot overflow
    return v / np.linalg.norm(v)


@dataclass(frozen=True)
class HybridTask:
    """A task split into motion-controlled and force-controlled directions.

    The task's selection S (m x 6, orthonormal rows acting on [w; v]) is the
    compliance frame; ``force_axes`` picks the rows under force control.

    Args:
        task: The :class:`~drake_manip.control.operational_task.OperationalTask`.
        force_axes: Labels or indices of the force-controlled rows.

    Attributes:
        force_rows: Indices of the force rows (in the order given).
        motion_rows: Indices of the others, ascending.
        Omega_bar: diag of 1 on the force rows (m x m, task coordinates).
        Omega: I - Omega_bar.

    Example::

        wall = HybridTask.surface(normal=[1, 0, 0], tangents=[[0, 0, 1]])   # push along x, slide along z
        wall.force_rows, wall.motion_rows                                 # ((1,), (0,))
    """

    task: OperationalTask
    force_axes: tuple
    force_rows: tuple = field(init=False)
    motion_rows: tuple = field(init=False)

    def __post_init__(self):
        if not isinstance(self.task, OperationalTask):
            raise ValueError(f"task must be an OperationalTask, got {type(self.task).__name__}")
        rows = task_rows(self.task, self.force_axes)
        if not rows:
            raise ValueError("force_axes must hold at least one axis of the task")
        if len(rows) == self.task.num_axes:
            raise ValueError("force_axes must leave at least one axis under motion control; "
                             "for pure force control use OperationalSpaceDecoupling directly")
        object.__setattr__(self, "force_axes", rows)
        object.__setattr__(self, "force_rows", rows)
        object.__setattr__(self, "motion_rows",
                           tuple(i for i in range(self.task.num_axes) if i not in rows))

    @classmethod
    def surface(cls, normal, tangents, *, frame="end_effector", point=(0.0, 0.0, 0.0),
                model_instance=None) -> "HybridTask":
        """Force along a surface normal, motion along its tangents (translations only).

        The rows are the tangents, then the normal; an axis-aligned set is
        named (e.g. ``("z", "x")``), any other is a selection matrix.

        Args:
            normal: Direction in which the robot pushes (into the surface), world frame.
            tangents: One or two directions orthogonal to it, motion controlled.
            frame, point, model_instance: As :class:`~drake_manip.control.operational_task.OperationalTask`.

        Raises:
            ValueError: A direction is zero, or they are not orthogonal.
        """
        n = _unit("normal", normal)
        tangents = np.atleast_2d(check_array("tangents", tangents))
        if tangents.ndim != 2 or tangents.shape[1] != 3 or not 1 <= tangents.shape[0] <= 2:
            raise ValueError(f"tangents must be one or two 3-vectors, got {tangents.tolist()!r}")
        ts = [_unit(f"tangents[{i}]", t) for i, t in enumerate(tangents)]
        directions = np.array(ts + [n])
        if not np.allclose(directions @ directions.T, np.eye(len(directions)), atol=1e-9):
            raise ValueError("normal and tangents must be mutually orthogonal")
        S = np.hstack([np.zeros((len(directions), 3)), directions])
        names = []
        for d in directions:
            k = int(np.argmax(np.abs(d)))
            names.append(AXIS_NAMES[3 + k] if np.isclose(d[k], 1.0, atol=1e-12) else None)
        axes = tuple(names) if None not in names else S
        task = OperationalTask(frame=frame, axes=axes, point=point, model_instance=model_instance)
        return cls(task, (len(directions) - 1,))

    @property
    def num_axes(self) -> int:
        """m, the task's number of rows."""
        return self.task.num_axes

    @property
    def num_force_axes(self) -> int:
        """k, the number of force-controlled rows."""
        return len(self.force_rows)

    @property
    def Omega_bar(self) -> np.ndarray:
        out = np.zeros((self.num_axes, self.num_axes))
        out[self.force_rows, self.force_rows] = 1.0
        return out

    @property
    def Omega(self) -> np.ndarray:
        return np.eye(self.num_axes) - self.Omega_bar

    @property
    def force_selection(self) -> np.ndarray:
        """The force rows of S (k x 6): F_m = S_f W for a wrench W = [torque; force]."""
        return self.task.selection[list(self.force_rows)]

    @property
    def force_labels(self) -> tuple:
        return tuple(self.task.labels[i] for i in self.force_rows)


def contact_task_force(plant, context, task, point_W, force_W, *,
                       singularity_threshold=DEFAULT_SINGULARITY_THRESHOLD) -> np.ndarray:
    """The task-space force equivalent to a force on the task frame's body at a point.

        F_c = Jbar^T J_C^T f,   Jbar = M^-1 J^T Lambda

    J_C the translational Jacobian of the point C where f acts (on the body
    of the task frame), Jbar the dynamically consistent inverse of the task
    Jacobian (J^-1 for a square one): F_c enters the task dynamics as
    Lambda x'' + mu + p = F + F_c.  For a contact away from the task point
    (a tool's surface) it holds the moment of f about that point.

    Args:
        plant: The control model (finalized, float).
        context: Its Context at the state of interest.
        task: The :class:`~drake_manip.control.operational_task.OperationalTask`.
        point_W: p_WC, where the force acts [m].
        force_W: f, the force on the robot, world frame [N].
        singularity_threshold: r_0 of the Lambda regularization
            (:func:`~drake_manip.control.task_dynamics.operational_space_terms`).

    Returns:
        F_c, one entry per task row.
    """
    point_W = check_array("point_W", point_W, unit="m")
    force_W = check_array("force_W", force_W, unit="N")
    if point_W.shape != (3,) or force_W.shape != (3,):
        raise ValueError(f"point_W and force_W must be 3 numbers each, got shapes {point_W.shape} "
                         f"and {force_W.shape}")
    terms = operational_space_terms(plant, context, task, singularity_threshold=singularity_threshold)
    frame = task.find_frame(plant)
    X_WE = frame.CalcPoseInWorld(context)
    p_EC = X_WE.inverse() @ point_W
    J_C = plant.CalcJacobianTranslationalVelocity(context, JacobianWrtVariable.kV, frame, p_EC,
                                                  plant.world_frame(), plant.world_frame())
    return terms.Jbar.T @ (J_C.T @ force_W)


def _split(Lambda, hybrid_task, unit_contact_force):
    """Lambda, g and the force row n and motion rows t, after checking them."""
    if not isinstance(hybrid_task, HybridTask):
        raise ArgumentTypeError(f"hybrid_task must be a HybridTask, got {type(hybrid_task).__name__}")
    if hybrid_task.num_force_axes != 1:
        raise ValueError("the steady-state predictions need a hybrid task with one force axis")
    Lambda = check_array("Lambda", Lambda, unit="kg or kg m^2")
    m = hybrid_task.num_axes
    if Lambda.shape != (m, m):
        raise ValueError(f"Lambda must be {m} x {m}, got shape {Lambda.shape}")
    g = check_array("unit_contact_force", unit_contact_force)
    if g.shape != (m,):
        raise ValueError(f"unit_contact_force must have {m} entries (one per task row), got shape {g.shape}")
    n = hybrid_task.force_rows[0]
    t = list(hybrid_task.motion_rows)
    return Lambda, g, n, t


@overflow_checked
def steady_normal_force(desired_force, kf, Lambda, hybrid_task, unit_contact_force) -> float:
    """The steady force of the proportional force loop (k_i = 0) against a rigid surface.

    With the contact's force on the robot F_c = F_m g in task coordinates
    (g = ``unit_contact_force``, e.g. :func:`contact_task_force` of
    -n - mu v_hat: the normal reaction and the friction opposing the
    sliding, per newton of normal force), x''_n = 0 and a steady servo,
    the module docstring's equations give

        F_m = (1 + k_f) F_d / (k_f + Lambda_nt Lambda_tt^-1 g_t - g_n)

    for the force row n and the motion rows t; F_m = F_d when g has no
    tangential part and g_n = -1.

    Args:
        desired_force: F_d [N].
        kf: The force loop's k_f.
        Lambda: The task inertia (m x m) where the arm is.
        hybrid_task: The :class:`HybridTask` (one force row).
        unit_contact_force: g (m entries).

    Returns:
        F_m [N].

    Raises:
        ValueError: A hybrid task without exactly one force row, a ``Lambda`` or ``g`` of the
            wrong size or not finite, a negative ``kf``, or an F_m that overflows.
    """
    Lambda, g, n, t = _split(Lambda, hybrid_task, unit_contact_force)
    desired_force = check_number("desired_force", desired_force, unit="N")
    kf = check_nonnegative("kf", kf)
    coupling = Lambda[n, t] @ np.linalg.solve(Lambda[np.ix_(t, t)], g[t])
    given = {"desired_force": desired_force, "kf": kf}
    return check_result("F_m", (1.0 + kf) * desired_force / (kf + coupling - g[n]), given)


@overflow_checked
def steady_tangential_error(normal_force, Lambda, hybrid_task, unit_contact_force, kp) -> np.ndarray:
    """The motion rows' steady error under the contact's tangential force (7.40, 7.41).

        e_t = diag(k'_p)^-1 Lambda_tt^-1 g_t F_m

    the disturbance f_dist / (m k'_p) of a unit-mass servo, with the
    tangential contact force as f_dist and the task inertia along the
    motion rows as m (the normal row held by the surface).

    Args:
        normal_force: F_m [N].
        Lambda: The task inertia (m x m).
        hybrid_task: The :class:`HybridTask` (one force row).
        unit_contact_force: g (m entries), as :func:`steady_normal_force`.
        kp: k'_p of the motion rows (scalar or one per motion row) [1/s^2].

    Returns:
        e_t, one entry per motion row [m or rad].

    Raises:
        ValueError: As :func:`steady_normal_force`, or a ``kp`` that is not positive.
    """
    Lambda, g, n, t = _split(Lambda, hybrid_task, unit_contact_force)
    normal_force = check_number("normal_force", normal_force, unit="N")
    kp = as_gain_vector("kp", kp, len(t), positive=True)
    return check_result("e_t", np.linalg.solve(Lambda[np.ix_(t, t)], g[t]) * normal_force / kp,
                        {"normal_force": normal_force, "kp": kp})
