# Independent joint control of a multi-link arm: each joint's own inertia (7.56, 7.57) and the coupling it ignores (Fig 7.18).
"""Independent-joint PD on a multi-link arm, and the coupling it leaves out.

The independent design treats joint i as the single inertia m_ii of M(q) at a
nominal configuration q_0, m_ii(q_0) q_i'' = tau_i (7.56, 7.57), and gives it
the unit-mass gains scaled by that inertia, k_p,i = m_ii k'_p,
k_v,i = m_ii k'_v (7.25, 7.26).  The arm really obeys (7.54, 7.55), so each
joint's loop sees the rest of the arm as a disturbance d_i (Fig 7.18):

.. math::

    m_{ii}(q_0)\\, \\ddot q_i = \\tau_i + d_i, \\qquad
    d_i = \\underbrace{-\\sum_{j \\ne i} m_{ij}(q) \\ddot q_j}_{\\text{inertial}}
          \\underbrace{- v_i(q, \\dot q)}_{\\text{Coriolis, centrifugal}}
          \\underbrace{- g_i(q)}_{\\text{gravity}}
          \\underbrace{- (m_{ii}(q) - m_{ii}(q_0)) \\ddot q_i}_{\\text{inertia variation}}
          \\underbrace{+ \\tau_{passive,i}}_{\\text{joint friction, springs}}

:class:`JointCoupling` computes every term from the plant's state and its
generalized acceleration, so a log shows what each joint's PD is fighting.
"""

from __future__ import annotations

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.common.value import AbstractValue
from pydrake.multibody.tree import MultibodyForces_
from pydrake.systems.framework import LeafSystem_, ValueProducer
from pydrake.systems.scalar_conversion import TemplateSystem

from .. import _template_scope  # noqa: F401  (before the template systems below)
from .._checks import as_gain_vector, check_array, check_result, overflow_checked
from ..robots.control_model import check_control_model
from .law_system import ControlLawSystem
from .servo import servo_gains

__all__ = ["COUPLING_TERMS", "JointCoupling", "JointCoupling_", "independent_joint_gains",
           "joint_inertias"]

COUPLING_TERMS = ("inertial_coupling", "coriolis_centrifugal", "gravity", "inertia_variation",
                  "passive")
"""The output ports of :class:`JointCoupling` holding one term of d each."""


def _positions(plant, positions):
    context = plant.CreateDefaultContext()
    if positions is not None:
        q = check_array("positions", positions, unit="rad or m")
        if q.shape != (plant.num_positions(),):
            raise ValueError(
                f"positions must have length {plant.num_positions()}, got shape {q.shape}")
        plant.SetPositions(context, q)
    return context


def joint_inertias(plant, positions=None) -> np.ndarray:
    """Each joint's own inertia m_ii, the diagonal of M(q_0) (7.56, 7.57).

    Includes the reflected rotor inertia eta^2 I_m of the plant's actuators (7.50).

    Args:
        plant: A finalized MultibodyPlant.
        positions: q_0 (default: the plant's default positions), finite, one per position.

    Raises:
        ValueError: ``plant`` is not a finalized MultibodyPlant, or ``positions`` is not finite
            or has the wrong length.
    """
    check_control_model(plant, name="plant")
    return np.diag(plant.CalcMassMatrix(_positions(plant, positions))).copy()


@overflow_checked
def independent_joint_gains(plant, *, omega=None, zeta=1.0, kp=None, kv=None, positions=None):
    """Physical PD gains of independent joint control (7.56, 7.57 with 7.25-7.28).

    k_p,i = m_ii(q_0) k'_p,i and k_v,i = m_ii(q_0) k'_v,i, with k'_p = omega^2,
    k'_v = 2 zeta omega, or the unit-mass gains given directly.

    Args:
        plant: The model whose inertias are used (a control model).
        omega: Desired closed-loop frequency per joint [rad/s].
        zeta: Desired damping ratio per joint.
        kp: Unit-mass stiffness k'_p instead of omega.
        kv: Unit-mass damping k'_v instead of omega.
        positions: The nominal configuration q_0 (default: the plant's default).

    Returns:
        (kp, kv): float arrays [N m/rad, N m s/rad] (N/m, N s/m for prismatic joints).

    Raises:
        ValueError: As :func:`~drake_manip.control.servo.servo_gains`, bad ``positions``, or a
            gain m_ii k' that overflows.
    """
    m = joint_inertias(plant, positions)
    kp_, kv_, _ = servo_gains(len(m), omega=omega, zeta=zeta, kp=kp, kv=kv)
    given = {"m_ii": m, "omega": omega, "zeta": zeta, "kp": kp, "kv": kv}
    return check_result("kp", m * kp_, given), check_result("kv", m * kv_, given)


@TemplateSystem.define("JointCoupling_", T_list=[float, AutoDiffXd])
def JointCoupling_(T):
    class Impl(LeafSystem_[T], ControlLawSystem):
        """The disturbance each joint's independent loop sees (Fig 7.18).

        With M(q), v(q, q'), g(q) and the passive forces of ``plant`` and the
        nominal inertias m_ii(q_0):

            inertial_coupling_i    = -sum_{j != i} m_ij(q) q_j''
            coriolis_centrifugal_i = -v_i(q, q')
            gravity_i              = -g_i(q)
            inertia_variation_i    = -(m_ii(q) - m_ii(q_0)) q_i''
            passive_i              = joint damping and springs
            coupling_torque        = inertial + Coriolis/centrifugal + gravity
            loop_disturbance       = the sum of all five, so that
                                     m_ii(q_0) q_i'' = tau_i + loop_disturbance_i.

        .. pydrake_system::

            name: JointCoupling
            input_ports:
            - estimated_state
            - generalized_acceleration
            output_ports:
            - coupling_torque
            - loop_disturbance
            - inertial_coupling
            - coriolis_centrifugal
            - gravity
            - inertia_variation
            - passive

        Args:
            plant: A finalized MultibodyPlant (the simulated robot); wire its
                state and ``generalized_acceleration`` outputs to the inputs.
            positions: The nominal configuration q_0 of the independent
                design (default: the plant's default positions).
            nominal_inertias: m_ii(q_0) directly, instead of ``positions``.

        Raises:
            ValueError: Bad plant, positions or inertias.
        """

        def _construct(self, plant, *, positions=None, nominal_inertias=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            check_control_model(plant, name="plant")
            nv = plant.num_velocities()
            if nominal_inertias is None:
                nominal_inertias = joint_inertias(plant, positions)
            elif positions is not None:
                raise ValueError("give positions or nominal_inertias, not both")
            self._m0 = as_gain_vector("nominal_inertias", nominal_inertias, nv, positive=True)
            self._nv = nv
            self._state = self.DeclareVectorInputPort(
                "estimated_state", plant.num_positions() + nv)
            self._accel = self.DeclareVectorInputPort("generalized_acceleration", nv)
            self._declare_control_model(plant, self._state)

            def allocate_forces():
                return AbstractValue.Make(MultibodyForces_[T](plant))

            self._forces = self.DeclareCacheEntry(
                "passive_forces", ValueProducer(allocate=allocate_forces, calc=self._calc_forces),
                prerequisites_of_calc={self._control_context_cache.ticket()})
            tickets = {self.all_input_ports_ticket()}
            self._terms = self.DeclareCacheEntry(
                "coupling_terms",
                ValueProducer(allocate=lambda: AbstractValue.Make({}), calc=self._calc_terms),
                prerequisites_of_calc=tickets)
            self._ports = {}
            for name in ("coupling_torque", "loop_disturbance") + COUPLING_TERMS:
                self._ports[name] = self.DeclareVectorOutputPort(
                    name, nv, self._output_calc(name), prerequisites_of_calc=tickets)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._control_model.ToScalarType[T](),
                            nominal_inertias=other._m0, converter=converter)

        def get_input_port_estimated_state(self):
            return self._state

        def get_input_port_generalized_acceleration(self):
            return self._accel

        def get_output_port_coupling_torque(self):
            return self._ports["coupling_torque"]

        def get_output_port_loop_disturbance(self):
            return self._ports["loop_disturbance"]

        def get_output_port_inertial_coupling(self):
            return self._ports["inertial_coupling"]

        def get_output_port_coriolis_centrifugal(self):
            return self._ports["coriolis_centrifugal"]

        def get_output_port_gravity(self):
            return self._ports["gravity"]

        def get_output_port_inertia_variation(self):
            return self._ports["inertia_variation"]

        def get_output_port_passive(self):
            return self._ports["passive"]

        @property
        def nominal_inertias(self):
            """m_ii(q_0) per joint."""
            return self._m0.copy()

        def _calc_forces(self, context, abstract_value):
            forces = abstract_value.get_mutable_value()
            self._control_model.CalcForceElementsContribution(
                self._control_context(context), forces)

        def _calc_terms(self, context, abstract_value):
            plant, plant_context = self._control_model, self._control_context(context)
            a = self._accel.Eval(context)
            M = plant.CalcMassMatrix(plant_context)
            diagonal = np.diag(M)
            tau_g = plant.CalcGravityGeneralizedForces(plant_context)
            passive = plant.CalcGeneralizedForces(plant_context, self._forces.Eval(context)) - tau_g
            terms = {
                "inertial_coupling": -(M @ a - diagonal * a),
                "coriolis_centrifugal": -plant.CalcBiasTerm(plant_context),
                "gravity": tau_g,
                "inertia_variation": -(diagonal - self._m0) * a,
                "passive": passive,
            }
            terms["coupling_torque"] = (terms["inertial_coupling"] + terms["coriolis_centrifugal"]
                                        + terms["gravity"])
            terms["loop_disturbance"] = (terms["coupling_torque"] + terms["inertia_variation"]
                                         + terms["passive"])
            abstract_value.set_value(terms)

        def _output_calc(self, name):
            def calc(context, output):
                output.SetFromVector(self._terms.Eval(context)[name])
            return calc

    return Impl


JointCoupling = JointCoupling_[None]
