# Plain PD control in physical units, with optional gravity compensation (7.20, 7.59).
"""Joint PD control.

The passive-behaviour controller of section 7.3 and the independent-joint
controller of section 7.6: a spring k_p and a damper k_v at every joint,

.. math::  \\tau = -k_p (q - q_d) - k_v (\\dot q - \\dot q_d) \\; [+ \\hat g(q)]

(7.20, 7.59).  No model is needed; the optional gravity compensation uses the
g^(q) of a control model.
"""

from __future__ import annotations

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .._checks import as_gain_vector, check_sampling_period, check_size
from ..robots.control_model import actuation_pseudoinverse, check_control_model
from .law_system import ControlLawSystem

__all__ = ["PDController", "PDController_"]


@TemplateSystem.define("PDController_", T_list=[float, AutoDiffXd])
def PDController_(T):
    class Impl(LeafSystem_[T], ControlLawSystem):
        """PD controller with gains in physical units (7.20, 7.59).

            tau = -k_p (q - q_d) - k_v (v - v_d) [+ g^(q)]

        The gravity term -tau_g(q) of the control model is added when
        ``gravity_compensation`` is true.  Sizes come from the control model,
        or from the gains when there is none (then q and v have the same size).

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
            builder.Connect(plant.get_state_output_port(), pd.get_input_port_estimated_state())
            builder.Connect(goal.get_output_port(), pd.get_input_port_desired_state())
            builder.Connect(pd.get_output_port_actuation(), plant.get_actuation_input_port())
        """

        def _construct(self, kp, kv, *, control_model=None, gravity_compensation=False,
                       num_dofs=None, sampling_period=None, converter=None):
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
                raise ValueError(f"num_dofs must be a positive integer, got {num_dofs!r}")
            self._n = n
            self._kp = as_gain_vector("kp", kp, n)
            self._kv = as_gain_vector("kv", kv, n)
            self._gravity = bool(gravity_compensation)
            self._period = check_sampling_period(sampling_period)
            self._args = dict(kp=self._kp, kv=self._kv, gravity_compensation=self._gravity,
                              num_dofs=n, sampling_period=self._period)

            self._estimated_state = self.DeclareVectorInputPort("estimated_state", 2 * n)
            self._desired_state = self.DeclareVectorInputPort("desired_state", 2 * n)
            Binv = None
            if control_model is not None:
                self._declare_control_model(control_model, self._estimated_state)
                if control_model.num_actuators():
                    Binv = actuation_pseudoinverse(control_model)
            self._declare_law_output("generalized_force", n, self._period, actuation_inverse=Binv)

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

        def _law(self, context):
            n = self._n
            x = self._estimated_state.Eval(context)
            xd = self._desired_state.Eval(context)
            tau = -self._kp * (x[:n] - xd[:n]) - self._kv * (x[n:] - xd[n:])
            if self._gravity:
                model_context = self._control_context(context)
                tau = tau - self._control_model.CalcGravityGeneralizedForces(model_context)
            return tau

    return Impl


PDController = PDController_[None]
