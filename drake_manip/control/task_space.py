# Task-space systems: the kinematics x = f(q), x' = J q' of a task frame, and the unit-mass task servo (7.85).
"""Task-space systems (Fig 7.21's feedback and servo).

:class:`TaskKinematics` reports a task frame's pose and spatial velocity;
:class:`TaskSpaceServo` computes the unit-mass task acceleration

    F' = x''_d - k'_v (x' - x'_d) - k'_p (x - x_d)        (7.85)

on the task's m axes.  The tasks, pose vectors and port conventions are those
of :mod:`drake_manip.control.operational_task` (re-exported here).
"""

from __future__ import annotations

from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .. import _template_scope  # noqa: F401  (before the template systems below)
from .._checks import check_sampling_period
from ..robots.control_model import check_control_model
from .law_system import ControlLawSystem
from .operational_task import (AXIS_NAMES, POSE_SIZE, OperationalTask, TaskFrame, as_task,
                               pose_error, pose_from_vector, pose_vector)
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


class _TaskServoPorts:
    """The desired-motion inputs, gains and law (7.85) of a task-space servo.

    Declares ``X_WE_desired``, ``V_WE_desired`` and ``A_WE_desired``; the
    servo's gains are ``self._kp``, ``self._kv`` (per task axis).
    """

    def _declare_servo(self, task, omega, zeta, kp, kv):
        self._task = task
        self._kp, self._kv, _ = servo_gains(task.num_axes, omega=omega, zeta=zeta, kp=kp, kv=kv)
        self._nkv = -self._kv
        self._pose_d = self.DeclareVectorInputPort("X_WE_desired", POSE_SIZE)
        self._velocity_d = self.DeclareVectorInputPort("V_WE_desired", 6)
        self._acceleration_d = self.DeclareVectorInputPort("A_WE_desired", 6)

    def get_input_port_X_WE_desired(self):
        return self._pose_d

    def get_input_port_V_WE_desired(self):
        return self._velocity_d

    def get_input_port_A_WE_desired(self):
        return self._acceleration_d

    @property
    def task(self):
        """The :class:`OperationalTask`."""
        return self._task

    @property
    def gains(self):
        """The unit-mass task gains (k'_p, k'_v) per task axis."""
        return self._kp.copy(), self._kv.copy()

    def _desired_velocity(self, context):
        return self._velocity_d.Eval(context) if self._velocity_d.HasValue(context) else None

    def _servo(self, context, e, edot, select):
        """F' = S A_d - k'_v e' - k'_p e (7.85); ``select`` applies S to a 6-vector."""
        f = self._nkv * edot
        f -= self._kp * e
        if self._acceleration_d.HasValue(context):
            f += select(self._acceleration_d.Eval(context))
        return f


@TemplateSystem.define("TaskKinematics_", T_list=[float, AutoDiffXd])
def TaskKinematics_(T):
    class Impl(LeafSystem_[T], ControlLawSystem):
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
            task: The :class:`OperationalTask` whose frame (and point) is
                reported (default: the position of ``end_effector``).

        Example::

            kinematics = builder.AddSystem(TaskKinematics(control_model, OperationalTask.pose()))
        """

        def _construct(self, control_model, task=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            check_control_model(control_model)
            self._task = as_task(task)
            self._frame = TaskFrame(control_model, self._task)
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
            """The :class:`OperationalTask`."""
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
    class Impl(LeafSystem_[T], ControlLawSystem, _TaskServoPorts):
        """Unit-mass task-space servo (7.85).

            F' = S A_d - k'_v S (V - V_d) - k'_p S e,   e = [e_o; p - p_d]

        on the task's m axes (S its selection), e_o the rotation vector of
        R_WE R_WD^T.  Gains per task axis: k'_p = omega^2, k'_v = 2 zeta omega
        (7.27, 7.28), or given directly.  ``V_WE_desired`` and ``A_WE_desired``
        are zero when not connected (a goal-position servo).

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
            task: The :class:`OperationalTask` (its selection sets m; default:
                the position of ``end_effector``).
            omega: Closed-loop frequency per task axis [rad/s].
            zeta: Damping ratio (default 1).
            kp: k'_p per axis [1/s^2], instead of omega.
            kv: k'_v per axis [1/s], instead of omega.
            sampling_period: None for a continuous law, else the period [s]
                of a sampled one (first sample at initialization).

        Example::

            servo = builder.AddSystem(TaskSpaceServo(OperationalTask.pose(), omega=20.0))
        """

        def _construct(self, task=None, *, omega=None, zeta=1.0, kp=None, kv=None,
                       sampling_period=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            task = as_task(task)
            self._pose = self.DeclareVectorInputPort("X_WE", POSE_SIZE)
            self._velocity = self.DeclareVectorInputPort("V_WE", 6)
            self._declare_servo(task, omega, zeta, kp, kv)
            self._S = task.selection
            self._period = check_sampling_period(sampling_period)
            self._declare_law_output("commanded_acceleration", task.num_axes, self._period)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._task, kp=other._kp, kv=other._kv,
                            sampling_period=other._period, converter=converter)

        def get_input_port_X_WE(self):
            return self._pose

        def get_input_port_V_WE(self):
            return self._velocity

        def get_output_port_commanded_acceleration(self):
            return self._law_port

        def _law(self, context):
            e = self._S @ pose_error(self._pose.Eval(context), self._pose_d.Eval(context))
            V = self._velocity.Eval(context)
            V_d = self._desired_velocity(context)
            edot = self._S @ (V if V_d is None else V - V_d)
            return self._servo(context, e, edot, self._S.__matmul__)

    return Impl


TaskSpaceServo = TaskSpaceServo_[None]
