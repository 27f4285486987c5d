# The force servo of hybrid position/force control (Fig 7.28) on the force-controlled rows of a task.
"""The force servo of Fig 7.28.

    F_force = F_d - k_f (F_m - F_d) - k_i \\int (F_m - F_d) dt - k_vf x'

on the force rows of a :class:`~drake_manip.control.hybrid_task.HybridTask`,
F_m the force the robot applies on its environment, measured by a wrist
sensor (:mod:`drake_manip.robots.force_sensing`).
"""

from __future__ import annotations

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .. import _template_scope  # noqa: F401  (before the template systems below)
from .._checks import as_gain_vector, check_sampling_period
from ._elementwise import clamp
from .hybrid_task import HybridTask
from .law_system import ControlLawSystem

__all__ = ["ForceServo", "ForceServo_"]


@TemplateSystem.define("ForceServo_", T_list=[float, AutoDiffXd])
def ForceServo_(T):
    class Impl(LeafSystem_[T], ControlLawSystem):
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

        Example::

            servo = builder.AddSystem(ForceServo(wall, kf=0.5, ki=5.0, desired_force=10.0))
            builder.Connect(servo.get_output_port_commanded_force(),
                            decoupling.get_input_port_desired_force())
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
            self._measured = self.DeclareVectorInputPort("measured_force", 6)
            self._velocity = self.DeclareVectorInputPort("V_WE", 6)
            self._desired = self.DeclareVectorInputPort("desired_force", k)
            if self._period is None:
                tickets = {self.all_input_ports_ticket()}
                if self._has_integral:
                    self.DeclareContinuousState(k)
                    tickets.add(self.xc_ticket())
                self._declare_law_output("commanded_force", k, prerequisites=tickets)
            else:
                # The held force is the law's from the start; the integral starts at the first sample.
                self._declare_law_output("commanded_force", k, self._period,
                                         on_sample=self._update_integral if self._has_integral else None)
                if self._has_integral:
                    self._integral = self.DeclareDiscreteState(k)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._task, kf=other._kf, ki=other._ki, kvf=other._kvf,
                            desired_force=other._goal, integral_limit=other._limit,
                            sampling_period=other._period, converter=converter)

        def get_input_port_measured_force(self):
            return self._measured

        def get_input_port_V_WE(self):
            return self._velocity

        def get_input_port_desired_force(self):
            return self._desired

        def get_output_port_commanded_force(self):
            return self._law_port

        @property
        def hybrid_task(self):
            """The :class:`HybridTask`."""
            return self._task

        @property
        def gains(self):
            """(k_f, k_i, k_vf) per force row."""
            return self._kf.copy(), self._ki.copy(), self._kvf.copy()

        @property
        def sampling_period(self):
            """None (continuous) or the sampling period [s]."""
            return self._period

        def _goal_force(self, context):
            return self._desired.Eval(context) if self._desired.HasValue(context) else self._goal

        def _error(self, context):
            """F_m - F_d on the force rows."""
            return self._Sf @ self._measured.Eval(context) - self._goal_force(context)

        def _integral_state(self, context):
            """z, or None without an integral."""
            if not self._has_integral:
                return None
            if self._period is None:
                return context.get_continuous_state_vector().CopyToVector()
            return context.get_discrete_state(self._integral).CopyToVector()

        def _law(self, context):
            Fd = self._goal_force(context)
            F = Fd - self._kf * (self._Sf @ self._measured.Eval(context) - Fd)
            z = self._integral_state(context)
            if z is not None:
                F = F - self._ki * self._clamped(z)
            if self._has_damping:
                F = F - self._kvf * (self._Sf @ self._velocity.Eval(context))
            return F

        def _clamped(self, z):
            return z if self._limit is None else clamp(z, self._limit)

        def _rate(self, z, err):
            """dz/dt = F_m - F_d, zero where z is at its limit and would grow past it (anti-windup)."""
            rate = np.array(err, copy=True)
            if self._limit is not None:
                for i in range(len(rate)):
                    if (z[i] >= self._limit[i] and err[i] > 0) or (z[i] <= -self._limit[i] and err[i] < 0):
                        rate[i] = err[i] * 0.0
            return rate

        def DoCalcTimeDerivatives(self, context, derivatives):
            if self._period is not None or not self._has_integral:
                return
            z = context.get_continuous_state_vector().CopyToVector()
            derivatives.get_mutable_vector().SetFromVector(self._rate(z, self._error(context)))

        def _update_integral(self, context, discrete_state):
            z = context.get_discrete_state(self._integral).CopyToVector()
            discrete_state.get_mutable_vector(self._integral).SetFromVector(
                self._clamped(z + self._period * self._rate(z, self._error(context))))

    return Impl


ForceServo = ForceServo_[None]
