# Joint friction b(x') = viscous + Coulomb, and the system that applies it to a plant (7.29).
"""Friction models.

The chapter's nonlinear 1-DOF system is m x'' + b(x, x') = f (7.29) with a
friction b that is viscous, Coulomb, or both.  MultibodyPlant has viscous
joint damping but no Coulomb friction, so :class:`JointFriction` applies
b(x') to a plant through its ``applied_generalized_force`` input, and the
model-based portion (:class:`~drake_manip.control.MassFrictionCompensation`)
uses the same :class:`FrictionModel` as its estimate b^.

Example::

    friction = FrictionModel(viscous=0.5, coulomb=2.0)
    applied = builder.AddSystem(JointFriction(friction, plant.num_positions(), plant.num_velocities()))
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .. import _template_scope  # noqa: F401  (before the template systems below)
from .._checks import as_gain_vector, check_array, check_positive, check_size

__all__ = ["FrictionModel", "JointFriction", "JointFriction_"]

_UNITS = {"viscous": "N s/m or N m s/rad", "coulomb": "N or N m"}


@dataclass(frozen=True)
class FrictionModel:
    """Viscous plus Coulomb friction, b(v) = b_v v + f_c s(v).

    The sign function of Coulomb friction is smoothed as
    s(v) = tanh(v / smoothing_velocity), so that the closed loop stays an
    ODE an error-controlled integrator can follow; with a small
    ``smoothing_velocity`` it is Coulomb friction everywhere but in a thin
    band around v = 0.

    Args:
        viscous: Viscous coefficient b_v [N s/m or N m s/rad], scalar or per joint.
        coulomb: Coulomb level f_c [N or N m], scalar or per joint.
        smoothing_velocity: Width of the tanh band [m/s or rad/s].
    """

    viscous: float | tuple = 0.0
    coulomb: float | tuple = 0.0
    smoothing_velocity: float = 1e-2

    def __post_init__(self):
        check_array("viscous", self.viscous, "nonnegative", unit=_UNITS["viscous"], owner="FrictionModel")
        check_array("coulomb", self.coulomb, "nonnegative", unit=_UNITS["coulomb"], owner="FrictionModel")
        check_positive("smoothing_velocity", self.smoothing_velocity, unit="m/s or rad/s",
                       owner="FrictionModel")

    def coefficients(self, size: int):
        """Returns (b_v, f_c) broadcast to ``size`` joints (read-only arrays, made once per size).

        Args:
            size: The number of joints.
        """
        cache = self.__dict__.setdefault("_coefficients", {})
        pair = cache.get(size)
        if pair is None:
            pair = (as_gain_vector("viscous", self.viscous, size, unit=_UNITS["viscous"]),
                    as_gain_vector("coulomb", self.coulomb, size, unit=_UNITS["coulomb"]))
            for array in pair:
                array.flags.writeable = False
            cache[size] = pair
        return pair

    def force(self, v):
        """Evaluates b(v) for a float or AutoDiffXd vector ``v`` of joint rates."""
        v = np.asarray(v)
        bv, fc = self.coefficients(v.shape[0] if v.ndim else 1)
        return bv * v + fc * np.tanh(v / self.smoothing_velocity)

    def __call__(self, x, xdot):
        """b(x, x') = b(x'): a term of the model-based portion's beta (7.32).

        Args:
            x: Joint positions (unused: this friction depends on the rate only).
            xdot: Joint rates, float or AutoDiffXd.
        """
        return self.force(xdot)


@TemplateSystem.define("JointFriction_", T_list=[float, AutoDiffXd])
def JointFriction_(T):
    class Impl(LeafSystem_[T]):
        """Applies joint friction to a plant: tau_friction = -b(v).

        Wire ``generalized_force`` to the plant's
        ``applied_generalized_force`` (summed with any disturbance).

        .. pydrake_system::

            name: JointFriction
            input_ports:
            - estimated_state
            output_ports:
            - generalized_force

        Args:
            friction: The :class:`FrictionModel`.
            num_positions: Size of q in [q; v].
            num_velocities: Size of v (default: num_positions).
        """

        def _construct(self, friction, num_positions, num_velocities=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not isinstance(friction, FrictionModel):
                raise ValueError(f"friction must be a FrictionModel, got {type(friction).__name__}")
            nq = check_size("num_positions", num_positions)
            nv = nq if num_velocities is None else check_size("num_velocities", num_velocities)
            self._friction, self._nq, self._nv = friction, nq, nv
            friction.coefficients(nv)  # size check at construction
            self._state = self.DeclareVectorInputPort("estimated_state", nq + nv)
            self._output = self.DeclareVectorOutputPort(
                "generalized_force", nv, self._calc,
                prerequisites_of_calc={self.all_input_ports_ticket()})

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._friction, other._nq, other._nv, converter=converter)

        def get_input_port_estimated_state(self):
            return self._state

        def get_output_port_generalized_force(self):
            return self._output

        @property
        def friction(self):
            return self._friction

        def _calc(self, context, output):
            v = self._state.Eval(context)[self._nq:]
            output.SetFromVector(-self._friction.force(v))

    return Impl


JointFriction = JointFriction_[None]
