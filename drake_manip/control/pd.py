# Joint PD and PID control in physical units, with optional gravity compensation (7.20, 7.43, 7.59).
"""Joint PD and PID control.

The passive-behaviour controller of section 7.3 and the independent-joint
controller of section 7.6: a spring k_p and a damper k_v at every joint, and
optionally the integral action k_i of the PID law (7.43) in physical units,

.. math::  \\tau = -k_p (q - q_d) - k_v (\\dot q - \\dot q_d)
           - k_i \\int (q - q_d)\\,dt \\; [+ \\hat g(q)]

(7.20, 7.43, 7.59).  No model is needed; the optional gravity compensation
uses the g^(q) of a control model.
"""

from __future__ import annotations

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .. import _template_scope  # noqa: F401  (before the template systems below)
from .._checks import as_gain_vector, check_sampling_period, check_size
from ..robots.control_model import actuation_pseudoinverse, check_control_model
from .law_system import ControlLawSystem
from .servo import UnitMassServo_

_ServoIntegral = UnitMassServo_[float]  # the integral's rate, sample update and anti-windup

__all__ = ["PDController", "PDController_"]


@TemplateSystem.define("PDController_", T_list=[float, AutoDiffXd])
def PDController_(T):
    class Impl(LeafSystem_[T], ControlLawSystem):
        """PD or PID controller with gains in physical units (7.20, 7.43, 7.59).

            tau = -k_p (q - q_d) - k_v (v - v_d) - k_i z [+ g^(q)],
            z = integral of (q - q_d) dt

        The gravity term -tau_g(q) of the control model is added when
        ``gravity_compensation`` is true.  Sizes come from the control model,
        or from the gains when there is none (then q and v have the same size).

        With a nonzero ``ki`` the integral z is Drake state, integrated and
        bounded exactly as :class:`~drake_manip.control.servo.UnitMassServo`
        does: continuous (dz/dt = q - q_d) for a continuous law, discrete
        (z[k+1] = z[k] + h e[k]) when sampled, and with ``integral_limit``
        clamped to [-limit, limit] and stopped while the error pushes it
        outward (anti-windup).  With k_i = 0 no integral state is declared.

        .. pydrake_system::

            name: PDController
            input_ports:
            - estimated_state
            - desired_state
            output_ports:
            - generalized_force
            - actuation (with a control model)

        Args:
            kp: Stiffness k_p per joint [N/m or N m/rad], scalar or vector.
            kv: Damping k_v per joint [N s/m or N m s/rad], scalar or vector.
            ki: Integral gain k_i per joint [N/(m s) or N m/(rad s)], scalar
                or vector (default zero: PD).
            integral_limit: Anti-windup bound on |z| per joint [m s or rad s].
            control_model: A finalized MultibodyPlant; required for gravity
                compensation and for the ``actuation`` output.
            gravity_compensation: Add g^(q) from the control model.
            num_dofs: Number of joints when there is no control model and the
                gains are scalars.
            sampling_period: None for a continuous law, else the period [s] of a
                sampled law (first sample at initialization, held between samples).

        Example::

            pd = builder.AddSystem(PDController(
                [400.0, 100.0], [40.0, 10.0], control_model=control_model, gravity_compensation=True))
            # PID: PDController([400.0, 100.0], [40.0, 10.0], ki=[800.0, 200.0], num_dofs=2)
            builder.Connect(plant.get_state_output_port(), pd.get_input_port_estimated_state())
            builder.Connect(goal.get_output_port(), pd.get_input_port_desired_state())
            builder.Connect(pd.get_output_port_actuation(), plant.get_actuation_input_port())
        """

        def _construct(self, kp, kv, *, ki=None, integral_limit=None, control_model=None,
                       gravity_compensation=False, num_dofs=None, sampling_period=None,
                       converter=None):
            LeafSystem_[T].__init__(self, converter)
            if num_dofs is not None:
                num_dofs = check_size("num_dofs", num_dofs)
            if control_model is not None:
                check_control_model(control_model)
                n = control_model.num_velocities()
                if control_model.num_positions() != n:
                    raise ValueError(
                        "control_model must have num_positions() == num_velocities() "
                        f"for joint PD, got {control_model.num_positions()} and {n}")
                if num_dofs is not None and num_dofs != n:
                    raise ValueError(
                        f"num_dofs must be the control model's num_velocities() = {n}, "
                        f"got {num_dofs}")
            elif gravity_compensation:
                raise ValueError("gravity_compensation=True needs a control_model")
            elif num_dofs is not None:
                n = num_dofs
            else:
                n = np.size(kp) if np.ndim(kp) else np.size(kv)
                if n < 1:
                    empty, value = ("kp", kp) if np.ndim(kp) else ("kv", kv)
                    raise ValueError(
                        f"{empty} must be a gain or one gain per joint, got {value!r}: with no "
                        "num_dofs or control_model the gains' length is the number of joints")
            if n < 1:
                raise ValueError(f"num_dofs must be a positive integer, got {num_dofs!r}")
            self._n = n
            self._kp = as_gain_vector("kp", kp, n)
            self._kv = as_gain_vector("kv", kv, n)
            self._ki = (np.zeros(n) if ki is None
                        else as_gain_vector("ki", ki, n, unit="N m/(rad s) or N/(m s)"))
            self._integral_limit = (
                None if integral_limit is None
                else as_gain_vector("integral_limit", integral_limit, n, positive=True))
            self._has_integral = bool(np.any(self._ki != 0.0))
            # Read by the servo's integral: the PD bounds it by clamping only.
            self._conditional, self._commanded_force, self._effort_limit = False, None, None
            if self._integral_limit is not None and not self._has_integral:
                raise ValueError("integral_limit needs a nonzero ki")
            self._gravity = bool(gravity_compensation)
            self._period = check_sampling_period(sampling_period)
            self._args = dict(kp=self._kp, kv=self._kv, ki=self._ki,
                              integral_limit=self._integral_limit,
                              gravity_compensation=self._gravity, num_dofs=n,
                              sampling_period=self._period)

            self._estimated_state = self.DeclareVectorInputPort("estimated_state", 2 * n)
            self._desired_state = self.DeclareVectorInputPort("desired_state", 2 * n)
            Binv = None
            if control_model is not None:
                self._declare_control_model(control_model, self._estimated_state)
                if control_model.num_actuators():
                    Binv = actuation_pseudoinverse(control_model)
            if self._period is None:
                inputs = {self.all_input_ports_ticket()}
                if self._has_integral:
                    self.DeclareContinuousState(n)
                    inputs.add(self.xc_ticket())
                self._declare_law_output("generalized_force", n, actuation_inverse=Binv,
                                         prerequisites=inputs)
            else:
                self._declare_law_output("generalized_force", n, self._period,
                                         actuation_inverse=Binv,
                                         on_sample=self._integrate if self._has_integral else None)
                if self._has_integral:
                    self._integral = self.DeclareDiscreteState(n)

        def _construct_copy(self, other, converter=None):
            model = other._control_model
            if model is not None:
                model = model.ToScalarType[T]()
            Impl._construct(self, control_model=model, converter=converter, **other._args)

        def get_input_port_estimated_state(self):
            return self._estimated_state

        def get_input_port_desired_state(self):
            return self._desired_state

        def get_output_port_generalized_force(self):
            return self._law_port

        def get_output_port_actuation(self):
            if self._actuation_port is None:
                raise RuntimeError("this PDController has no control model, hence no actuation output")
            return self._actuation_port

        @property
        def gains(self):
            """The physical gains (k_p, k_v) as float arrays."""
            return self._kp.copy(), self._kv.copy()

        @property
        def ki(self):
            """The physical integral gain k_i per joint as a float array."""
            return self._ki.copy()

        @property
        def sampling_period(self):
            """The sampling period [s], or None for a continuous law."""
            return self._period

        def _errors(self, context):
            n = self._n
            x = self._estimated_state.Eval(context)
            xd = self._desired_state.Eval(context)
            return x[:n] - xd[:n], x[n:] - xd[n:]

        # The integral's dynamics are the servo's, shared rather than rewritten.
        _integral_rate = _ServoIntegral._integral_rate
        _integrate = _ServoIntegral._integrate
        DoCalcTimeDerivatives = _ServoIntegral.DoCalcTimeDerivatives
        _held_integral = _ServoIntegral._held_integral

        def _law(self, context):
            e, edot = self._errors(context)
            tau = -self._kp * e - self._kv * edot
            if self._has_integral:
                tau = tau - self._ki * self._held_integral(context)
            if self._gravity:
                model_context = self._control_context(context)
                tau = tau - self._control_model.CalcGravityGeneralizedForces(model_context)
            return tau

    return Impl


PDController = PDController_[None]
