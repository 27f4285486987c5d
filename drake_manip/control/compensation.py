# The 1-DOF model-based portion f = alpha f' + beta with alpha = m^, beta = b^(x, x') (7.30-7.32).
"""Mass and friction compensation, the model-based portion of section 7.3.1.

.. math::  f = \\alpha f' + \\beta, \\quad \\alpha = \\hat m, \\quad \\beta = \\hat b(x, \\dot x)

(7.30-7.32).  With perfect estimates the system m x'' + b(x, x') = f seen
from f' is the unit mass 1 x'' = f', so the unit-mass servo's design holds.
Per axis (a diagonal alpha) it also serves several independent joints.
"""

from __future__ import annotations

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .._checks import as_gain_vector, check_sampling_period, check_size
from ..robots.friction import FrictionModel
from .law_system import ControlLawSystem

__all__ = ["MassFrictionCompensation", "MassFrictionCompensation_"]


@TemplateSystem.define("MassFrictionCompensation_", T_list=[float, AutoDiffXd])
def MassFrictionCompensation_(T):
    class Impl(LeafSystem_[T], ControlLawSystem):
        """Model-based portion f = m^ f' + b^(x') (7.30-7.32).

        .. pydrake_system::

            name: MassFrictionCompensation
            input_ports:
            - estimated_state
            - commanded_acceleration
            output_ports:
            - generalized_force

        Args:
            mass: The estimate m^ [kg or kg m^2], scalar or per axis.
            friction: The estimate b^ as a :class:`FrictionModel`, or None
                (no friction compensation).
            num_dofs: Number of axes (default: the length of ``mass``).
            sampling_period: None for a continuous law, else the period [s] of a
                sampled law (first sample at initialization, held between samples).

        Example::

            compensation = builder.AddSystem(
                MassFrictionCompensation(m_hat, FrictionModel(viscous=b_hat)))
            builder.Connect(plant.get_state_output_port(), compensation.get_input_port_estimated_state())
            builder.Connect(servo.get_output_port_commanded_acceleration(),
                            compensation.get_input_port_commanded_acceleration())
            builder.Connect(compensation.get_output_port_generalized_force(),
                            plant.get_actuation_input_port())
        """

        def _construct(self, mass, friction=None, *, num_dofs=None, sampling_period=None,
                       converter=None):
            LeafSystem_[T].__init__(self, converter)
            n = check_size("num_dofs", num_dofs if num_dofs is not None else max(1, np.size(mass)))
            self._n = n
            self._mass = as_gain_vector("mass", mass, n, positive=True)
            if friction is not None and not isinstance(friction, FrictionModel):
                raise ValueError(f"friction must be a FrictionModel or None, got {type(friction).__name__}")
            if friction is not None:
                friction.coefficients(n)
            self._friction = friction
            self._period = check_sampling_period(sampling_period)
            self._args = dict(mass=self._mass, friction=friction, num_dofs=n,
                              sampling_period=self._period)
            self._state = self.DeclareVectorInputPort("estimated_state", 2 * n)
            self._accel = self.DeclareVectorInputPort("commanded_acceleration", n)
            self._declare_law_output("generalized_force", n, self._period)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, converter=converter, **other._args)

        def get_input_port_estimated_state(self):
            return self._state

        def get_input_port_commanded_acceleration(self):
            return self._accel

        def get_output_port_generalized_force(self):
            return self._law_port

        def _law(self, context):
            f = self._mass * self._accel.Eval(context)
            if self._friction is not None:
                v = self._state.Eval(context)[self._n:]
                f = f + self._friction.force(v)
            return f

    return Impl


MassFrictionCompensation = MassFrictionCompensation_[None]
