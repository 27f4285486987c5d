# Gear-reduction actuator (Fig 7.15): motor torque in, link torque tau_L = eta tau_m out, with motor damping (7.46-7.52).
"""The actuation system of section 7.5: a motor driving a joint through a gear.

With gear ratio eta = R / r, theta_L = theta_m / eta (7.46) and
tau_L = eta tau_m (7.47); the motor's equation (7.48) seen at the link is

.. math::

    \\tau_L = (I_L + \\eta^2 I_m)\\, \\ddot\\theta_L + (b_L + \\eta^2 b_m)\\, \\dot\\theta_L  \\qquad (7.50)

so the link feels the effective inertia I_L + eta^2 I_m and the effective
damping b_L + eta^2 b_m, and the PD gains are designed with the effective
inertia, k_p = (I_L + eta^2 I_m) k'_p, k_v = (I_L + eta^2 I_m) k'_v
(7.51, 7.52).

The two halves of (7.50) live where Drake puts them: the rotor inertia and
gear ratio are the plant's ``JointActuator`` parameters
(``make_plant(..., rotor_inertia=..., gear_ratio=...)`` or the URDF's
``<drake:rotor_inertia>``/``<drake:gear_ratio>``), which add eta^2 I_m to the
diagonal of M(q); :class:`GearReduction` turns motor torques into the link
torques the plant's ``actuation`` input takes, minus the reflected motor
damping eta^2 b_m theta'_L.

Example::

    plant, _ = make_plant("two_link_arm", rotor_inertia=1e-4, gear_ratio=50.0)
    gears = GearReduction(plant, motor_damping=1e-3)
"""

from __future__ import annotations

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .. import _template_scope  # noqa: F401  (before the template systems below)
from .._checks import ArgumentTypeError, as_gain_vector, check_result
from .control_model import check_control_model

__all__ = ["GearReduction", "GearReduction_", "actuator_gear_ratios", "actuator_rotor_inertias",
           "reflected_inertias"]


def _actuators(plant):
    if not hasattr(plant, "GetJointActuatorIndices"):
        raise ArgumentTypeError(f"plant must be a MultibodyPlant, got {type(plant).__name__}")
    return [plant.get_joint_actuator(i) for i in plant.GetJointActuatorIndices()]


def actuator_gear_ratios(plant) -> np.ndarray:
    """The gear ratio eta of each of ``plant``'s actuators (in actuator order).

    Args:
        plant: A MultibodyPlant.
    """
    return np.array([a.default_gear_ratio() for a in _actuators(plant)], dtype=float)


def actuator_rotor_inertias(plant) -> np.ndarray:
    """The rotor inertia I_m of each of ``plant``'s actuators [kg m^2].

    Args:
        plant: A MultibodyPlant.
    """
    return np.array([a.default_rotor_inertia() for a in _actuators(plant)], dtype=float)


def reflected_inertias(plant) -> np.ndarray:
    """eta^2 I_m per actuator of ``plant``: the motor inertia as the joint feels it (7.50) [kg m^2].

    Args:
        plant: A MultibodyPlant.
    """
    return actuator_gear_ratios(plant) ** 2 * actuator_rotor_inertias(plant)


@TemplateSystem.define("GearReduction_", T_list=[float, AutoDiffXd])
def GearReduction_(T):
    class Impl(LeafSystem_[T]):
        """Gear reduction from motor torque to link torque (Fig 7.15, 7.47, 7.50).

            u_i = eta_i tau_m,i - eta_i^2 b_m,i theta'_L,i

        where theta'_L = B^T v are the actuated joints' rates.  The rotor's
        inertia is not in this system: the plant's actuators carry it (their
        rotor inertia and gear ratio put eta^2 I_m into M(q)).

        .. pydrake_system::

            name: GearReduction
            input_ports:
            - motor_torque
            - estimated_state (needed when motor_damping is not zero)
            output_ports:
            - actuation

        Args:
            plant: The finalized MultibodyPlant the gears drive (sizes, B,
                and by default the gear ratios of its actuators).
            motor_damping: Motor viscous damping b_m per actuator
                [N m s/rad at the motor], scalar or vector (default 0).
            gear_ratio: eta per actuator (default: the plant's actuators'
                gear ratios, the one source of truth).  When given it must
                equal the plant's: the plant's ratios put eta^2 I_m into M(q),
                and a second ratio here would disagree with them.

        Raises:
            ValueError: A bad plant, a plant without actuators, a damping or
                ratio of the wrong length or sign, a ``gear_ratio`` that
                differs from the plant's actuators' ratios, or a reflected damping
                eta^2 b_m that overflows.

        Example::

            plant, _ = make_plant("two_link_arm", rotor_inertia=1e-4, gear_ratio=50.0)
            gears = builder.AddSystem(GearReduction(plant, motor_damping=1e-3))  # eta = 50
            builder.Connect(gears.get_output_port_actuation(), plant.get_actuation_input_port())
        """

        def _construct(self, plant, *, motor_damping=0.0, gear_ratio=None, converter=None):
            check_control_model(plant, name="plant")
            nu = plant.num_actuators()
            if nu == 0:
                raise ValueError("plant must have actuators for a gear reduction, it has none")
            eta = actuator_gear_ratios(plant)
            if gear_ratio is not None:
                given = as_gain_vector("gear_ratio", gear_ratio, nu, positive=True)
                if not np.allclose(given, eta, rtol=1e-12, atol=0.0):
                    raise ValueError(
                        f"gear_ratio {given.tolist()} differs from the plant's actuators' gear "
                        f"ratio {eta.tolist()}; set the ratio once, in make_plant(gear_ratio=...) "
                        "(or the URDF's drake:gear_ratio), and leave gear_ratio out here")
            bm = as_gain_vector("motor_damping", motor_damping, nu, unit="N m s/rad at the motor")
            with np.errstate(over="ignore"):
                check_result("the reflected damping eta^2 b_m", eta**2 * bm,
                             {"motor_damping": bm, "gear_ratio": eta})
            Impl._declare(self, eta, bm, plant.MakeActuationMatrix().T, plant.num_positions(),
                          converter)

        def _construct_copy(self, other, converter=None):
            Impl._declare(self, other._eta, other._bm, other._Bt, other._nq, converter)

        def _declare(self, eta, bm, Bt, nq, converter):
            LeafSystem_[T].__init__(self, converter)
            self._eta, self._bm, self._Bt, self._nq = eta, bm, Bt, nq  # Bt = B^T, nu x nv
            nu, nv = Bt.shape
            self._damped = bool(np.any(bm > 0))
            self._motor_torque = self.DeclareVectorInputPort("motor_torque", nu)
            self._state = self.DeclareVectorInputPort("estimated_state", nq + nv)
            self._output = self.DeclareVectorOutputPort(
                "actuation", nu, self._calc,
                prerequisites_of_calc={self.all_input_ports_ticket()})

        def get_input_port_motor_torque(self):
            return self._motor_torque

        def get_input_port_estimated_state(self):
            return self._state

        def get_output_port_actuation(self):
            return self._output

        @property
        def gear_ratio(self):
            """eta per actuator."""
            return self._eta.copy()

        @property
        def motor_damping(self):
            """b_m per actuator [N m s/rad at the motor]."""
            return self._bm.copy()

        @property
        def reflected_damping(self):
            """eta^2 b_m per actuator, the motor damping felt at the joint (7.50)."""
            return self._eta**2 * self._bm

        def _calc(self, context, output):
            u = self._eta * self._motor_torque.Eval(context)
            if self._damped:
                v = self._state.Eval(context)[self._nq:]
                u = u - self.reflected_damping * (self._Bt @ v)
            output.SetFromVector(u)

    return Impl


GearReduction = GearReduction_[None]
