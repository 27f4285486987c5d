# Operational space dynamic control (section 7.7): F = Lambda^ F' + mu^ + p^, tau = J^T F, with a null-space posture task.
"""Operational space dynamic control (7.83-7.85, Fig 7.21).

The model-based portion

.. math::  F = \\hat\\Lambda F' + \\hat\\mu + \\hat p, \\qquad
           \\tau = J^T F + N^T \\tau_0, \\quad N = I - \\bar J J  \\qquad (7.83)

makes every task axis a unit mass, 1 x'' = F' (7.84), which the servo drives
with F' = x''_d - k'_v e' - k'_p e (7.85).  On a redundant arm the null-space
torque tau_0 = M^ a_0 + v^ + g^ runs a joint posture task
a_0 = -k'_p0 (q - q_0) - k'_v0 q' without disturbing the task (J M^-1 N^T = 0).
Task axes listed in ``force_axes`` take a commanded task force F_d instead of
F' (hybrid position/force control, Fig 7.28).

:class:`OperationalSpaceDecoupling` is the model-based portion alone;
:class:`OperationalSpaceController` adds the task servo (7.85) in the same
system.  The dynamics terms and their regularization near singularities are in
:mod:`drake_manip.control.task_dynamics` (re-exported here), the law in
:mod:`drake_manip.control.operational_space_law`, the handling of singular
task directions and of joint limits in :mod:`drake_manip.control.singularity`
and :mod:`drake_manip.control.joint_limits`.
"""

from __future__ import annotations

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .. import _template_scope  # noqa: F401  (before the template systems below)
from ..robots.control_model import actuation_pseudoinverse
from .law_system import ControlLawSystem
from .operational_space_law import OperationalSpaceLaw, OperationalSpaceOptions
from .task_dynamics import (DEFAULT_SINGULARITY_THRESHOLD, OperationalSpaceTerms, effort_limits,
                            operational_space_terms, singularity_damping, task_scaling)
from .task_space import _TaskServoPorts

__all__ = [
    "DEFAULT_SINGULARITY_THRESHOLD",
    "OperationalSpaceController",
    "OperationalSpaceController_",
    "OperationalSpaceDecoupling",
    "OperationalSpaceDecoupling_",
    "OperationalSpaceOptions",
    "OperationalSpaceTerms",
    "effort_limits",
    "operational_space_terms",
    "singularity_damping",
    "task_scaling",
]


def _declared(port, reason):
    """``port``, or a RuntimeError saying why the system has none."""
    if port is None:
        raise RuntimeError(reason)
    return port


class _OperationalSpaceSystem(ControlLawSystem):
    """What both systems share: the law, the posture and force inputs, the torque outputs."""

    def _declare_operational_space(self, control_model, options):
        self._options = options
        self._osc = OperationalSpaceLaw(control_model, options)
        self._posture_port = self.DeclareVectorInputPort("desired_posture",
                                                         control_model.num_positions())
        k = len(options.force_axes)
        self._force_port = self.DeclareVectorInputPort("desired_force", k) if k else None
        Binv = actuation_pseudoinverse(control_model) if control_model.num_actuators() else None
        self._declare_law_output("generalized_force", control_model.num_velocities(),
                                 options.sampling_period, actuation_inverse=Binv)

    def get_input_port_estimated_state(self):
        return self._state

    def get_input_port_desired_posture(self):
        return self._posture_port

    def get_input_port_desired_force(self):
        return _declared(self._force_port, "this controller has no force_axes, hence no desired_force input")

    def get_output_port_generalized_force(self):
        return self._law_port

    def get_output_port_actuation(self):
        return _declared(self._actuation_port,
                         "the control model has no actuators, hence no actuation output")

    @property
    def task(self):
        """The :class:`~drake_manip.control.operational_task.OperationalTask`."""
        return self._options.task

    @property
    def options(self):
        """The checked :class:`~drake_manip.control.operational_space_law.OperationalSpaceOptions`."""
        return self._options

    @property
    def sampling_period(self):
        """None (continuous) or the sampling period [s]."""
        return self._options.sampling_period

    @property
    def torque_limits(self):
        """Per-velocity torque limits, or None."""
        limits = self._options.torque_limits
        return None if limits is None else limits.copy()

    def _declare_state(self, control_model):
        nx = control_model.num_positions() + control_model.num_velocities()
        self._state = self.DeclareVectorInputPort("estimated_state", nx)
        self._declare_control_model(control_model, self._state)

    def _posture_and_force(self, context):
        """(q_0, Omega_bar F_d): the posture input (or the default) and the task force, or None."""
        osc = self._osc
        q0 = None
        if osc.has_posture:
            q0 = (self._posture_port.Eval(context) if self._posture_port.HasValue(context)
                  else osc.posture)
        F = None
        if self._force_port is not None:
            Fd = self._force_port.Eval(context)
            F = np.zeros(osc.task.num_axes, dtype=Fd.dtype)
            F[osc.force_rows] = Fd
        return q0, F


_OPTION_ARGS = """
            posture: Default posture q_0 of the null-space task (default: the
                middle of each joint's range where both limits are finite,
                else the default position); ``desired_posture`` overrides it
                when connected.
            posture_omega: Closed-loop frequency of the posture task [rad/s]
                (default 5); None together with ``posture_kp=None`` turns the
                posture task off.
            posture_zeta: Its damping ratio (default 1).
            posture_kp: Unit-mass posture stiffness k'_p0 [1/s^2], with
                ``posture_omega=None``.
            posture_kv: Unit-mass posture damping k'_v0 [1/s], with ``posture_kp``.
            force_axes: Task axes (labels or indices) under force control: F'
                is ignored there and the ``desired_force`` input (one entry per
                force axis, in task coordinates, N or N m) is applied instead.
            singularity_threshold: r_0 in (0, 1) of the Lambda regularization.
            torque_limits: ``"model"`` (default: the control model's actuator
                effort limits), None (no saturation), or per-velocity limits.
            sampling_period: None for a continuous law, else the period [s] of
                a sampled controller whose torque is held between samples (first
                sample at initialization).
            singularity_handling: ``"default"``, None (off) or a
                :class:`~drake_manip.control.singularity.SingularityHandling`:
                singular task directions blended out, their joint motion damped,
                a joint-speed guard near singularities.
            joint_limits: ``"model"`` (default: the control model's position
                limits), None (off) or a
                :class:`~drake_manip.control.joint_limits.JointLimitHandling`:
                a null-space avoidance and a guard outside the null space.

        Away from singularities and joint limits both leave the law exactly (7.83).

        Assumes a fully actuated control model for the ``actuation`` output
        (u = B^+ tau); the model's estimates M^, h^ stand for the robot's.
"""


@TemplateSystem.define("OperationalSpaceDecoupling_", T_list=[float, AutoDiffXd])
def OperationalSpaceDecoupling_(T):
    class Impl(LeafSystem_[T], _OperationalSpaceSystem):
        __doc__ = """Operational-space decoupling, the model-based portion of Fig 7.21 (7.83).

            F = Lambda^ F' + mu^ + p^,   tau = J^T F + N^T (M^ a_0 + h^)

        with Lambda = (J M^-1 J^T)^-1, regularized near singularities, and the
        null-space posture acceleration a_0 = -k'_p0 (q - q_0) - k'_v0 q'.
        With a perfect control model and no saturation every task axis is a
        unit mass: x'' = F' (7.84).

        .. pydrake_system::

            name: OperationalSpaceDecoupling
            input_ports:
            - estimated_state
            - commanded_acceleration
            - desired_posture (optional)
            - desired_force (with force_axes)
            output_ports:
            - generalized_force
            - actuation (with actuators)

        Example::

            decoupling = builder.AddSystem(OperationalSpaceDecoupling(control_model, task))
            builder.Connect(servo.get_output_port_commanded_acceleration(),
                            decoupling.get_input_port_commanded_acceleration())

        Args:
            control_model: A finalized MultibodyPlant giving M^, J, h^.
            task: The :class:`~drake_manip.control.operational_task.OperationalTask`
                (default: the position of ``end_effector``);
                ``commanded_acceleration`` has its m entries.""" + _OPTION_ARGS

        def _construct(self, control_model, task=None, *, converter=None, **options):
            options = OperationalSpaceOptions.check(control_model, task, **options)
            self._build(control_model, options, converter)

        def _construct_copy(self, other, converter=None):
            self._build(other._control_model.ToScalarType[T](), other._options, converter)

        def _build(self, control_model, options, converter):
            LeafSystem_[T].__init__(self, converter)
            self._declare_state(control_model)
            self._accel = self.DeclareVectorInputPort("commanded_acceleration",
                                                      options.task.num_axes)
            self._declare_operational_space(control_model, options)

        def get_input_port_commanded_acceleration(self):
            return self._accel

        def _law(self, context):
            c = self._control_context(context)
            _, J6, A6 = self._osc.frame.kinematics(c)
            q0, F = self._posture_and_force(context)
            return self._osc.torque(c, J6, A6, self._accel.Eval(context), q0, F)

    return Impl


OperationalSpaceDecoupling = OperationalSpaceDecoupling_[None]


@TemplateSystem.define("OperationalSpaceController_", T_list=[float, AutoDiffXd])
def OperationalSpaceController_(T):
    class Impl(LeafSystem_[T], _OperationalSpaceSystem, _TaskServoPorts):
        __doc__ = """Operational space dynamic control (Fig 7.21): task servo and decoupling in one system.

            F' = S A_d - k'_v S (V_WE - V_d) - k'_p S e              (7.85)
            F  = Lambda^ F' + mu^ + p^,  tau = J^T F + N^T tau_0     (7.83)

        e = [e_o; p_WP - p_d], e_o the rotation vector of R_WE R_WD^T: the
        law of :class:`~drake_manip.control.task_space.TaskKinematics`,
        :class:`~drake_manip.control.task_space.TaskSpaceServo` and
        :class:`OperationalSpaceDecoupling` wired together, in one system.
        ``task_error`` is [e; e'] on the task's m axes.

        .. pydrake_system::

            name: OperationalSpaceController
            input_ports:
            - estimated_state
            - X_WE_desired
            - V_WE_desired (optional, zero)
            - A_WE_desired (optional, zero)
            - desired_posture (optional)
            - desired_force (with force_axes)
            output_ports:
            - generalized_force
            - actuation (with actuators)
            - task_error

        Example::

            controller = builder.AddSystem(OperationalSpaceController(
                control_model, OperationalTask.pose(), omega=20.0))

        Args:
            control_model: A finalized MultibodyPlant giving M^, J, h^.
            task: The :class:`~drake_manip.control.operational_task.OperationalTask`
                (default: the position of ``end_effector``).
            omega: Task-space closed-loop frequency per axis [rad/s] (7.27).
            zeta: Task-space damping ratio (default 1, 7.28).
            kp: Unit-mass task stiffness k'_p per axis [1/s^2] instead of omega.
            kv: Unit-mass task damping k'_v per axis [1/s] instead of omega.""" + _OPTION_ARGS

        def _construct(self, control_model, task=None, *, omega=None, zeta=1.0, kp=None,
                       kv=None, converter=None, **options):
            options = OperationalSpaceOptions.check(control_model, task, **options)
            self._build(control_model, options, converter, omega=omega, zeta=zeta, kp=kp, kv=kv)

        def _construct_copy(self, other, converter=None):
            self._build(other._control_model.ToScalarType[T](), other._options, converter,
                        kp=other._kp, kv=other._kv)

        def _build(self, control_model, options, converter, *, omega=None, zeta=1.0, kp=None,
                   kv=None):
            LeafSystem_[T].__init__(self, converter)
            self._declare_state(control_model)
            self._declare_servo(options.task, omega, zeta, kp, kv)
            self._declare_operational_space(control_model, options)
            self._error_port = self.DeclareVectorOutputPort(
                "task_error", 2 * options.task.num_axes, self._calc_error,
                prerequisites_of_calc={self.all_input_ports_ticket()})

        def get_output_port_task_error(self):
            return self._error_port

        def _calc_error(self, context, output):
            osc = self._osc
            c = self._control_context(context)
            X, J6, _ = osc.frame.kinematics(c)
            e, edot = osc.frame.errors(X, J6, self._control_model.GetVelocities(c),
                                       self._pose_d.Eval(context), self._desired_velocity(context))
            output.SetFromVector(np.concatenate([e, edot]))

        def _law(self, context):
            osc = self._osc
            c = self._control_context(context)
            X, J6, A6 = osc.frame.kinematics(c)
            x = self._control_model.GetPositionsAndVelocities(c)
            e, edot = osc.frame.errors(X, J6, x[osc.nq:], self._pose_d.Eval(context),
                                       self._desired_velocity(context))
            f = self._servo(context, e, edot, osc.frame.select)
            q0, F = self._posture_and_force(context)
            return osc.torque(c, J6, A6, f, q0, F, x)

    return Impl


OperationalSpaceController = OperationalSpaceController_[None]
