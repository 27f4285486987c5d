# Hybrid position/force control (Fig 7.28): a selection splits the task space into motion and force directions.
"""Hybrid position/force control in the operational space (Fig 7.28).

A task in contact with its environment is split, in the coordinates of a
compliance frame (the rows of an :class:`~drake_manip.control.task_space.OperationalTask`'s
selection S), into directions that are motion controlled and directions
that are force controlled.  With Omega_bar the diagonal selection of the
force-controlled rows and Omega = I - Omega_bar (Khatib 1987), the unified
control law is

.. math::

    F = \\hat\\Lambda\\, \\Omega F'_{motion} + \\bar\\Omega F_{force} + \\hat\\mu + \\hat p,
    \\qquad \\tau = J^T F

with the motion servo F'_motion = x''_d - k'_v e' - k'_p e (7.85) and the
force servo

.. math::

    F_{force} = F_d - k_f (F_m - F_d) - k_i \\int (F_m - F_d)\\,dt - k_{vf}\\, \\dot x

on the force rows, F_m the force the robot applies on its environment,
measured by a wrist sensor (:mod:`drake_manip.robots.force_sensing`).  The
model-based part is :class:`~drake_manip.control.operational_space.OperationalSpaceDecoupling`
with ``force_axes``; this module adds the split (:class:`HybridTask`), the
force servo (:class:`ForceServo`) and the controller of Fig 7.28 assembled
from them (:class:`HybridForceMotionController`).

What a rigid contact does to the loop.  Write the contact's force on the
robot F_c in task coordinates and hold the normal still (x''_n = 0 on a
rigid wall).  The task-space dynamics Lambda x'' + mu + p = F + F_c give,
on the motion rows t and the force rows n,

    x''_t = F'_t + Lambda_tt^-1 F_c,t,
    F_m = F_force - Lambda_nt Lambda_tt^-1 F_c,t        (F_m = -F_c,n).

A tangential contact force (friction) is a disturbance on the motion
servo, with the steady error e_t = Lambda_tt^-1 F_c,t / k'_p (7.40, 7.41,
with the task inertia along the tangent as the mass;
:func:`steady_tangential_error`), and through the off-diagonal task inertia
it shifts the normal force.  With the proportional force loop alone the
steady normal force is

    F_m = F_d - Lambda_nt Lambda_tt^-1 F_c,t / (1 + k_f)

when F_c has no normal part beyond -F_m (:func:`steady_normal_force` for
the general case: Coulomb friction F_c,t = mu F_m, a contact point off the
task point, :func:`contact_task_force`); an integral term (k_i > 0) removes
that offset.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .._checks import as_gain_vector, check_sampling_period
from .operational_space import (DEFAULT_SINGULARITY_THRESHOLD, OperationalSpaceDecoupling,
                                operational_space_terms)
from .task_space import AXIS_NAMES, OperationalTask, TaskKinematics, TaskSpaceServo

__all__ = [
    "ForceServo",
    "ForceServo_",
    "HybridForceMotionController",
    "HybridTask",
    "contact_task_force",
    "steady_normal_force",
    "steady_tangential_error",
]


def _unit(name, v):
    v = np.asarray(v, dtype=float)
    if v.shape != (3,) or not np.all(np.isfinite(v)) or not np.linalg.norm(v) > 0.0:
        raise ValueError(f"{name} must be a non-zero 3-vector, got {v!r}")
    return v / np.linalg.norm(v)


def _resolve_force_axes(task, force_axes):
    if isinstance(force_axes, (str, int, np.integer)):
        force_axes = (force_axes,)
    rows = []
    for a in force_axes:
        if isinstance(a, str) and a in task.labels:
            rows.append(task.labels.index(a))
        elif isinstance(a, (int, np.integer)) and not isinstance(a, bool) and 0 <= a < task.num_axes:
            rows.append(int(a))
        else:
            raise ValueError(
                f"force_axes must name axes of the task {task.labels} or index them "
                f"(0..{task.num_axes - 1}), got {a!r}")
    if not rows:
        raise ValueError("force_axes must hold at least one axis of the task")
    if len(set(rows)) != len(rows):
        raise ValueError(f"force_axes must not repeat an axis, got {force_axes!r}")
    return tuple(rows)


@dataclass(frozen=True)
class HybridTask:
    """A task split into motion-controlled and force-controlled directions.

    The task's selection S (m x 6, orthonormal rows acting on [w; v]) is the
    compliance frame; ``force_axes`` picks the rows under force control.

    Args:
        task: The :class:`~drake_manip.control.task_space.OperationalTask`.
        force_axes: Labels or indices of the force-controlled rows.

    Attributes:
        force_rows: Indices of the force rows (in the order given).
        motion_rows: Indices of the others, ascending.
        Omega_bar: diag of 1 on the force rows (m x m, task coordinates).
        Omega: I - Omega_bar.
    """

    task: OperationalTask
    force_axes: tuple
    force_rows: tuple = field(init=False)
    motion_rows: tuple = field(init=False)

    def __post_init__(self):
        if not isinstance(self.task, OperationalTask):
            raise ValueError(f"task must be an OperationalTask, got {type(self.task).__name__}")
        rows = _resolve_force_axes(self.task, self.force_axes)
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
            frame, point, model_instance: As :class:`~drake_manip.control.task_space.OperationalTask`.

        Raises:
            ValueError: A direction is zero, or they are not orthogonal.
        """
        n = _unit("normal", normal)
        tangents = np.atleast_2d(np.asarray(tangents, dtype=float))
        if tangents.shape[1] != 3 or not 1 <= tangents.shape[0] <= 2:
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
        task: The :class:`~drake_manip.control.task_space.OperationalTask`.
        point_W: p_WC, where the force acts [m].
        force_W: f, the force on the robot, world frame [N].

    Returns:
        F_c, one entry per task row.
    """
    terms = operational_space_terms(plant, context, task, singularity_threshold=singularity_threshold)
    frame = task.find_frame(plant)
    X_WE = frame.CalcPoseInWorld(context)
    p_EC = X_WE.inverse() @ np.asarray(point_W, dtype=float)
    J_C = plant.CalcJacobianTranslationalVelocity(context, JacobianWrtVariable.kV, frame, p_EC,
                                                  plant.world_frame(), plant.world_frame())
    return terms.Jbar.T @ (J_C.T @ np.asarray(force_W, dtype=float))


def _split(Lambda, hybrid_task):
    if hybrid_task.num_force_axes != 1:
        raise ValueError("the steady-state predictions need a hybrid task with one force axis")
    Lambda = np.asarray(Lambda, dtype=float)
    m = hybrid_task.num_axes
    if Lambda.shape != (m, m):
        raise ValueError(f"Lambda must be {m} x {m}, got shape {Lambda.shape}")
    n = hybrid_task.force_rows[0]
    t = list(hybrid_task.motion_rows)
    return Lambda, n, t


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
    """
    Lambda, n, t = _split(Lambda, hybrid_task)
    g = np.asarray(unit_contact_force, dtype=float)
    coupling = Lambda[n, t] @ np.linalg.solve(Lambda[np.ix_(t, t)], g[t])
    return float((1.0 + kf) * desired_force / (kf + coupling - g[n]))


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
    """
    Lambda, n, t = _split(Lambda, hybrid_task)
    g = np.asarray(unit_contact_force, dtype=float)
    kp = as_gain_vector("kp", kp, len(t), positive=True)
    return np.linalg.solve(Lambda[np.ix_(t, t)], g[t]) * normal_force / kp


@TemplateSystem.define("ForceServo_", T_list=[float, AutoDiffXd])
def ForceServo_(T):
    class Impl(LeafSystem_[T]):
        """The force servo of Fig 7.28 on the force-controlled rows of a hybrid task.

            F_force = F_d - k_f (F_m - F_d) - k_i z - k_vf S_f V_WE,
            z = integral of (F_m - F_d) dt,       F_m = S_f W_measured

        with S_f the force rows of the task's selection, W_measured the wrench
        [torque; force] the robot applies on its environment (world frame,
        about the task point; a :mod:`~drake_manip.robots.force_sensing` output) and
        V_WE the task frame's spatial velocity.  F_force goes to the
        ``desired_force`` input of an
        :class:`~drake_manip.control.operational_space.OperationalSpaceDecoupling`
        with the same ``force_axes``, which applies it as Omega_bar F_force.

        The integral z (k_i > 0) is Drake state: continuous, or discrete when
        sampled; ``integral_limit`` clamps it (anti-windup).

        .. pydrake_system::

            name: ForceServo
            input_ports:
            - measured_force
            - V_WE (with k_vf > 0)
            - desired_force (optional, the constant goal when unconnected)
            output_ports:
            - commanded_force

        Args:
            hybrid_task: The :class:`HybridTask`.
            kf: Proportional gain k_f (dimensionless, >= 0), scalar or per force row.
            ki: Integral gain k_i [1/s] (default 0: no integral state).
            kvf: Damping k_vf [N s/m or N m s/rad] on the force rows' velocity
                (default 0); it limits the speed of an approach in free space.
            desired_force: F_d used when the ``desired_force`` input is not
                connected [N or N m] (default 0).
            integral_limit: Bound on |z| [N s] (default none).
            sampling_period: None for a continuous law, else the period [s].

        Raises:
            ValueError: A negative gain, a gain or force of the wrong length.
        """

        def _construct(self, hybrid_task, *, kf=0.0, ki=0.0, kvf=0.0, desired_force=0.0,
                       integral_limit=None, sampling_period=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not isinstance(hybrid_task, HybridTask):
                raise ValueError(f"hybrid_task must be a HybridTask, got {type(hybrid_task).__name__}")
            k = hybrid_task.num_force_axes
            self._task = hybrid_task
            self._kf = as_gain_vector("kf", kf, k)
            self._ki = as_gain_vector("ki", ki, k)
            self._kvf = as_gain_vector("kvf", kvf, k)
            try:
                goal = np.asarray(desired_force, dtype=float) * np.ones(k)
            except (TypeError, ValueError):
                raise ValueError(f"desired_force must be a number or {k} numbers, got {desired_force!r}") from None
            if goal.shape != (k,) or not np.all(np.isfinite(goal)):
                raise ValueError(f"desired_force must be a number or {k} finite numbers, got {desired_force!r}")
            self._goal = goal
            self._limit = (None if integral_limit is None
                           else as_gain_vector("integral_limit", integral_limit, k, positive=True))
            self._period = check_sampling_period(sampling_period)
            self._has_integral = bool(np.any(self._ki > 0.0))
            self._has_damping = bool(np.any(self._kvf > 0.0))
            self._Sf = hybrid_task.force_selection
            self._args = dict(kf=self._kf, ki=self._ki, kvf=self._kvf, desired_force=self._goal,
                              integral_limit=self._limit, sampling_period=self._period)
            self._measured = self.DeclareVectorInputPort("measured_force", 6)
            self._velocity = self.DeclareVectorInputPort("V_WE", 6)
            self._desired = self.DeclareVectorInputPort("desired_force", k)
            if self._period is None:
                tickets = {self.all_input_ports_ticket()}
                if self._has_integral:
                    self.DeclareContinuousState(k)
                    tickets.add(self.xc_ticket())
                self._output = self.DeclareVectorOutputPort(
                    "commanded_force", k, self._calc_output, prerequisites_of_calc=tickets)
            else:
                self._held = self.DeclareDiscreteState(k)
                if self._has_integral:
                    self._integral = self.DeclareDiscreteState(k)
                self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._update)
                # The held force is the law's from the start; the integral starts at the first sample.
                self.DeclareInitializationDiscreteUpdateEvent(self._hold)
                self._output = self.DeclareStateOutputPort("commanded_force", self._held)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._task, converter=converter, **other._args)

        def get_input_port_measured_force(self):
            return self._measured

        def get_input_port_V_WE(self):
            return self._velocity

        def get_input_port_desired_force(self):
            return self._desired

        def get_output_port_commanded_force(self):
            return self._output

        @property
        def hybrid_task(self):
            return self._task

        @property
        def gains(self):
            """(k_f, k_i, k_vf) per force row."""
            return self._kf.copy(), self._ki.copy(), self._kvf.copy()

        @property
        def sampling_period(self):
            return self._period

        def _goal_force(self, context):
            return self._desired.Eval(context) if self._desired.HasValue(context) else self._goal

        def _error(self, context):
            return self._Sf @ self._measured.Eval(context) - self._goal_force(context)

        def _law(self, context, integral):
            Fd = self._goal_force(context)
            err = self._Sf @ self._measured.Eval(context) - Fd
            F = Fd - self._kf * err
            if integral is not None:
                F = F - self._ki * self._clamped(integral)
            if self._has_damping:
                F = F - self._kvf * (self._Sf @ self._velocity.Eval(context))
            return F, err

        def _clamped(self, z):
            if self._limit is None:
                return z
            out = np.array(z, copy=True)
            for i in range(len(out)):
                if out[i] > self._limit[i]:
                    out[i] = out[i] * 0.0 + self._limit[i]
                elif out[i] < -self._limit[i]:
                    out[i] = out[i] * 0.0 - self._limit[i]
            return out

        def _rate(self, z, err):
            rate = np.array(err, copy=True)
            if self._limit is not None:
                for i in range(len(rate)):
                    if (z[i] >= self._limit[i] and err[i] > 0) or (z[i] <= -self._limit[i] and err[i] < 0):
                        rate[i] = err[i] * 0.0
            return rate

        def _calc_output(self, context, output):
            z = context.get_continuous_state_vector().CopyToVector() if self._has_integral else None
            output.SetFromVector(self._law(context, z)[0])

        def DoCalcTimeDerivatives(self, context, derivatives):
            if self._period is not None or not self._has_integral:
                return
            z = context.get_continuous_state_vector().CopyToVector()
            derivatives.get_mutable_vector().SetFromVector(self._rate(z, self._error(context)))

        def _hold(self, context, discrete_state):
            z = context.get_discrete_state(self._integral).CopyToVector() if self._has_integral else None
            discrete_state.get_mutable_vector(self._held).SetFromVector(self._law(context, z)[0])

        def _update(self, context, discrete_state):
            z = context.get_discrete_state(self._integral).CopyToVector() if self._has_integral else None
            F, err = self._law(context, z)
            discrete_state.get_mutable_vector(self._held).SetFromVector(F)
            if self._has_integral:
                discrete_state.get_mutable_vector(self._integral).SetFromVector(
                    self._clamped(z + self._period * self._rate(z, err)))

    return Impl


ForceServo = ForceServo_[None]


class HybridForceMotionController(Diagram):
    """Hybrid position/force control (Fig 7.28) as one Diagram.

        F' = x''_d - k'_v e' - k'_p e                            (7.85, motion rows)
        F_force = F_d - k_f (F_m - F_d) - k_i int(F_m - F_d) - k_vf x'   (force rows)
        F = Lambda^ Omega F' + Omega_bar F_force + mu^ + p^,  tau = J^T F

    Inside: :class:`~drake_manip.control.task_space.TaskKinematics`,
    :class:`~drake_manip.control.task_space.TaskSpaceServo`, :class:`ForceServo` and
    :class:`~drake_manip.control.operational_space.OperationalSpaceDecoupling` with
    the hybrid task's ``force_axes``.

    .. pydrake_system::

        name: HybridForceMotionController
        input_ports:
        - estimated_state
        - X_WE_desired
        - V_WE_desired
        - A_WE_desired (optional)
        - desired_force (optional)
        - measured_force
        output_ports:
        - generalized_force
        - actuation
        - commanded_force

    Args:
        control_model: Finalized MultibodyPlant of the estimates.
        hybrid_task: The :class:`HybridTask`.
        omega, zeta, kp, kv: Motion servo gains per task row (7.27, 7.28).
        kf, ki, kvf, desired_force, integral_limit: Force servo settings
            (:class:`ForceServo`).
        torque_limits, singularity_threshold: As
            :class:`~drake_manip.control.operational_space.OperationalSpaceDecoupling`.
        posture_omega: Frequency of the null-space posture task of a
            redundant arm (None: off).

    Raises:
        ValueError: Bad gains, task or model (the message names the argument).
    """

    def __init__(self, control_model, hybrid_task, *, omega=None, zeta=1.0, kp=None, kv=None,
                 kf=0.0, ki=0.0, kvf=0.0, desired_force=0.0, integral_limit=None,
                 torque_limits="model", singularity_threshold=DEFAULT_SINGULARITY_THRESHOLD,
                 posture_omega=None):
        super().__init__()
        if not isinstance(hybrid_task, HybridTask):
            raise ValueError(f"hybrid_task must be a HybridTask, got {type(hybrid_task).__name__}")
        task = hybrid_task.task
        builder = DiagramBuilder()
        kinematics = builder.AddNamedSystem("x = f(q), x' = J q'", TaskKinematics(control_model, task))
        servo = builder.AddNamedSystem("motion servo F' (7.85)",
                                       TaskSpaceServo(task, omega=omega, zeta=zeta, kp=kp, kv=kv))
        force = builder.AddNamedSystem(
            "force servo F_force", ForceServo(hybrid_task, kf=kf, ki=ki, kvf=kvf,
                                              desired_force=desired_force,
                                              integral_limit=integral_limit))
        decoupling = builder.AddNamedSystem(
            "F = Lambda^ Omega F' + Omega_bar F_force + mu^ + p^",
            OperationalSpaceDecoupling(control_model, task, force_axes=hybrid_task.force_rows,
                                       posture_omega=posture_omega,
                                       singularity_threshold=singularity_threshold,
                                       torque_limits=torque_limits))
        self._servo, self._force, self._decoupling = servo, force, decoupling
        builder.ExportInput(kinematics.get_input_port_estimated_state(), "estimated_state")
        builder.ConnectInput("estimated_state", decoupling.get_input_port_estimated_state())
        builder.ExportInput(servo.get_input_port_X_WE_desired(), "X_WE_desired")
        builder.ExportInput(servo.get_input_port_V_WE_desired(), "V_WE_desired")
        builder.ExportInput(servo.get_input_port_A_WE_desired(), "A_WE_desired")
        builder.ExportInput(force.get_input_port_desired_force(), "desired_force")
        builder.ExportInput(force.get_input_port_measured_force(), "measured_force")
        builder.Connect(kinematics.get_output_port_X_WE(), servo.get_input_port_X_WE())
        builder.Connect(kinematics.get_output_port_V_WE(), servo.get_input_port_V_WE())
        builder.Connect(kinematics.get_output_port_V_WE(), force.get_input_port_V_WE())
        builder.Connect(servo.get_output_port_commanded_acceleration(),
                        decoupling.get_input_port_commanded_acceleration())
        builder.Connect(force.get_output_port_commanded_force(),
                        decoupling.get_input_port_desired_force())
        builder.ExportOutput(decoupling.get_output_port_generalized_force(), "generalized_force")
        builder.ExportOutput(decoupling.get_output_port_actuation(), "actuation")
        builder.ExportOutput(force.get_output_port_commanded_force(), "commanded_force")
        builder.BuildInto(self)
        self.set_name("hybrid position/force controller")
        self._hybrid_task = hybrid_task

    def get_input_port_estimated_state(self):
        return self.GetInputPort("estimated_state")

    def get_input_port_X_WE_desired(self):
        return self.GetInputPort("X_WE_desired")

    def get_input_port_V_WE_desired(self):
        return self.GetInputPort("V_WE_desired")

    def get_input_port_A_WE_desired(self):
        return self.GetInputPort("A_WE_desired")

    def get_input_port_desired_force(self):
        return self.GetInputPort("desired_force")

    def get_input_port_measured_force(self):
        return self.GetInputPort("measured_force")

    def get_output_port_generalized_force(self):
        return self.GetOutputPort("generalized_force")

    def get_output_port_actuation(self):
        return self.GetOutputPort("actuation")

    def get_output_port_commanded_force(self):
        return self.GetOutputPort("commanded_force")

    @property
    def hybrid_task(self):
        return self._hybrid_task

    @property
    def force_servo(self):
        """The :class:`ForceServo` inside."""
        return self._force

    @property
    def motion_servo(self):
        """The :class:`~drake_manip.control.task_space.TaskSpaceServo` inside."""
        return self._servo
