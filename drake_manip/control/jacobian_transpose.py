# Jacobian-transpose potential-field control (Fig 7.2, 7.69-7.74): a spring and damper at the end effector.
"""Jacobian-transpose control: an artificial potential at the end effector.

Section 7.7 (Fig 7.2) attaches a spring-damper to the end effector: the goal
potential V_goal(x) = 1/2 (x - x_goal)^T K_p (x - x_goal) (7.69) produces the
task force F = -grad V_goal - K_v x', and the joints apply it through the
Jacobian transpose,

.. math::  \\tau = J^T(q) \\left(-K_p (x - x_{goal}) - K_v \\dot x\\right) \\; [+ \\hat g(q)]
           \\qquad (7.71-7.73)

No model and no inverse kinematics are needed.  Since J^T (-grad_x V_goal) =
-grad_q V_goal (7.72), the controller only adds V_goal to the robot's
potential and dissipates through q'^T J^T K_v J q' >= 0 (7.74): the energy

    E = K + V_goal + V_gravity - V^_gravity

never increases (V^_gravity is the control model's gravity potential,
cancelled by the compensation; without compensation that term is absent).
An optional joint damping -k_q q' damps self-motion of a redundant arm.

Orientation axes use the rotation-vector error e_o of R_WE R_WD^T; the torque
-k e_o derives from the potential k theta^2 / 2 when the rotational
stiffness is the same about every axis.
"""

from __future__ import annotations

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .. import _template_scope  # noqa: F401  (before the template systems below)
from .._checks import as_gain_vector, check_sampling_period
from ..robots.control_model import actuation_pseudoinverse, check_control_model
from .law_system import ControlLawSystem
from .task_space import POSE_SIZE, OperationalTask, TaskFrame

__all__ = ["JacobianTransposeController", "JacobianTransposeController_"]


@TemplateSystem.define("JacobianTransposeController_", T_list=[float, AutoDiffXd])
def JacobianTransposeController_(T):
    class Impl(LeafSystem_[T], ControlLawSystem):
        """Potential-field control through the Jacobian transpose (7.69-7.74).

            F   = -K_p S e - K_v S V_WE,      e = [e_o; p_WP - p_goal]
            tau = J^T F - k_q q' [+ g^(q)]

        with J = S J_V the task Jacobian (S the task's selection).

        .. pydrake_system::

            name: JacobianTransposeController
            input_ports:
            - estimated_state
            - X_WE_desired
            output_ports:
            - generalized_force
            - actuation (with actuators)
            - goal_potential

        ``X_WE_desired`` is the goal pose [qw, qx, qy, qz, x, y, z] (only the
        task's axes matter); ``goal_potential`` is V_goal = 1/2 sum k_p,i e_i^2.

        Args:
            control_model: A finalized MultibodyPlant for J (and g^ when
                compensating gravity).
            task: The :class:`~drake_manip.control.task_space.OperationalTask`
                (default: the position of ``end_effector``).
            kp: Stiffness K_p per task axis [N/m, N m/rad], scalar or vector.
            kv: Damping K_v per task axis [N s/m, N m s/rad], scalar or vector.
            gravity_compensation: Add g^(q) from the control model.
            joint_damping: k_q [N m s/rad] per joint, scalar or vector (default 0).
            sampling_period: None for a continuous law, else the period [s] of a
                sampled law (first sample at initialization, held between samples).

        Example::

            controller = builder.AddSystem(JacobianTransposeController(
                control_model, kp=200.0, kv=30.0, gravity_compensation=True))
            builder.Connect(plant.get_state_output_port(), controller.get_input_port_estimated_state())
            builder.Connect(goal_pose.get_output_port(), controller.get_input_port_X_WE_desired())
            builder.Connect(controller.get_output_port_actuation(), plant.get_actuation_input_port())
        """

        def _construct(self, control_model, task=None, *, kp, kv, gravity_compensation=False,
                       joint_damping=0.0, sampling_period=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            check_control_model(control_model)
            task = OperationalTask() if task is None else task
            if not isinstance(task, OperationalTask):
                raise ValueError(f"task must be an OperationalTask, got {type(task).__name__}")
            self._frame = TaskFrame(control_model, task)
            m = task.num_axes
            nv = control_model.num_velocities()
            self._kp = as_gain_vector("kp", kp, m)
            self._kv = as_gain_vector("kv", kv, m)
            self._kq = as_gain_vector("joint_damping", joint_damping, nv)
            self._joint_damped = bool(np.any(self._kq != 0.0))
            self._gravity = bool(gravity_compensation)
            self._period = check_sampling_period(sampling_period)
            self._args = dict(kp=self._kp, kv=self._kv, gravity_compensation=self._gravity,
                              joint_damping=self._kq, sampling_period=self._period)
            self._task = task
            nx = control_model.num_positions() + nv
            self._state = self.DeclareVectorInputPort("estimated_state", nx)
            self._goal = self.DeclareVectorInputPort("X_WE_desired", POSE_SIZE)
            self._declare_control_model(control_model, self._state)
            self._declare_law_output(
                "generalized_force", nv, self._period,
                actuation_inverse=(actuation_pseudoinverse(control_model)
                                   if control_model.num_actuators() else None))
            tickets = {self.all_input_ports_ticket()}
            self._potential_port = self.DeclareVectorOutputPort(
                "goal_potential", 1, self._calc_potential, prerequisites_of_calc=tickets)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._control_model.ToScalarType[T](), other._task,
                            converter=converter, **other._args)

        def get_input_port_estimated_state(self):
            return self._state

        def get_input_port_X_WE_desired(self):
            return self._goal

        def get_output_port_generalized_force(self):
            return self._law_port

        def get_output_port_actuation(self):
            if self._actuation_port is None:
                raise RuntimeError("the control model has no actuators, hence no actuation output")
            return self._actuation_port

        def get_output_port_goal_potential(self):
            return self._potential_port

        @property
        def task(self):
            return self._task

        @property
        def gains(self):
            """(K_p, K_v) per task axis, physical units."""
            return self._kp.copy(), self._kv.copy()

        def _law(self, context):
            c = self._control_context(context)
            X, J6, _ = self._frame.kinematics(c)
            v = self._control_model.GetVelocities(c)
            e, xdot = self._frame.errors(X, J6, v, self._goal.Eval(context))
            F = -self._kp * e - self._kv * xdot
            tau = self._frame.select(J6).T @ F
            if self._joint_damped:
                tau = tau - self._kq * v
            if self._gravity:
                tau = tau - self._control_model.CalcGravityGeneralizedForces(c)
            return tau

        def _calc_potential(self, context, output):
            c = self._control_context(context)
            X = self._frame.frame.CalcPoseInWorld(c)
            e = self._frame.select(self._frame.spatial_error(X, self._goal.Eval(context)))
            output.SetFromVector([0.5 * (self._kp * e) @ e])

    return Impl


JacobianTransposeController = JacobianTransposeController_[None]
