# Energy monitor: kinetic, natural potential, the PD's potential V_d and their sum (7.60-7.62).
"""The energy argument of section 7.6.1, measured.

Under PD control tau = -k_p (q - q_d) - k_v q' (7.59) = -grad V_d - k_v q'
(7.60) with V_d = 1/2 (q - q_d)^T k_p (q - q_d), Lagrange's equations become
(7.61, 7.62)

.. math::

    \\frac{d}{dt}\\frac{\\partial K}{\\partial \\dot q}
    - \\frac{\\partial (K - (V_{gravity} + V_d))}{\\partial q} = -k_v \\dot q,

so the total E = K + V_gravity + V_d obeys dE/dt = -q'^T k_v q' <= 0 (minus
the joint friction's q'^T b q'): it never increases.  :class:`EnergyMonitor`
logs the four terms, for a fixed goal q_d.
"""

from __future__ import annotations

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .. import _template_scope  # noqa: F401  (before the template systems below)
from .._checks import as_gain_vector
from ..robots.control_model import check_control_model
from .law_system import ControlLawSystem

__all__ = ["ENERGY_LABELS", "EnergyMonitor", "EnergyMonitor_"]

ENERGY_LABELS = ("kinetic", "potential", "controller_potential", "total")
"""Column names of the ``energy`` output: K, V_gravity, V_d, K + V_gravity + V_d [J]."""


@TemplateSystem.define("EnergyMonitor_", T_list=[float, AutoDiffXd])
def EnergyMonitor_(T):
    class Impl(LeafSystem_[T], ControlLawSystem):
        """Energies of a PD-controlled arm (7.60-7.62).

        Output ``energy`` = [K, V_gravity, V_d, K + V_gravity + V_d] with

            K = 1/2 q'^T M(q) q'   (``CalcKineticEnergy``)
            V_gravity              (``CalcPotentialEnergy``: gravity and any springs)
            V_d = 1/2 sum_i k_p,i (q_i - q_d,i)^2   (7.60)

        .. pydrake_system::

            name: EnergyMonitor
            input_ports:
            - estimated_state
            - desired_state
            output_ports:
            - energy

        Args:
            plant: A finalized MultibodyPlant of the robot (usually the
                simulated one; it is only read).
            kp: The PD's stiffness k_p per joint [N m/rad or N/m], scalar or vector.

        Raises:
            ValueError: ``plant`` is not a finalized plant with nq == nv, or
                ``kp`` has the wrong length or a negative entry.
        """

        def _construct(self, plant, kp, converter=None):
            LeafSystem_[T].__init__(self, converter)
            check_control_model(plant, name="plant")
            nq, nv = plant.num_positions(), plant.num_velocities()
            if nq != nv:
                raise ValueError(
                    f"plant must have num_positions() == num_velocities(), got {nq} and {nv}")
            self._n = nq
            self._kp = as_gain_vector("kp", kp, nq)
            self._estimated_state = self.DeclareVectorInputPort("estimated_state", 2 * nq)
            self._desired_state = self.DeclareVectorInputPort("desired_state", 2 * nq)
            self._declare_control_model(plant, self._estimated_state)
            self._energy = self.DeclareVectorOutputPort(
                "energy", len(ENERGY_LABELS), self._calc,
                prerequisites_of_calc={self.all_input_ports_ticket()})

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._control_model.ToScalarType[T](), other._kp,
                            converter=converter)

        def get_input_port_estimated_state(self):
            return self._estimated_state

        def get_input_port_desired_state(self):
            return self._desired_state

        def get_output_port_energy(self):
            return self._energy

        @property
        def labels(self):
            """The output's column names, :data:`ENERGY_LABELS`."""
            return ENERGY_LABELS

        @property
        def kp(self):
            return self._kp.copy()

        def _calc(self, context, output):
            plant_context = self._control_context(context)
            kinetic = self._control_model.CalcKineticEnergy(plant_context)
            potential = self._control_model.CalcPotentialEnergy(plant_context)
            e = self._estimated_state.Eval(context)[:self._n] - self._desired_state.Eval(context)[:self._n]
            controller = 0.5 * (self._kp * e * e).sum()
            output.SetFromVector(
                np.array([kinetic, potential, controller, kinetic + potential + controller]))

    return Impl


EnergyMonitor = EnergyMonitor_[None]
