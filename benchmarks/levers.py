# Computed torque written several ways, each differing from the fast one by one speed lever.
"""Computed-torque variants for measuring the speed levers of issue 6.

:class:`LeverComputedTorque` computes the joint-space computed-torque law (7.63, 7.64,
7.67)

    tau = M(q) (q''_d - k_v (q' - q'_d) - k_p (q - q_d) - k_i int(q - q_d)) + v(q, q') + g(q)

in Python, with switches that each turn one speed lever off:

- ``inverse_dynamics``: one recursive pass ``CalcInverseDynamics`` (after
  ``CalcForceElementsContribution`` for gravity) instead of forming M, the bias term and
  g and multiplying;
- ``cached_context``: the control model's Context in a cache entry, written only when the
  estimated state changes, instead of one Context attribute written on every call;
- ``prerequisites``: the output declares the inputs it reads, instead of Drake's default
  (every source: time, state, parameters, inputs);
- ``preallocate``: the ``MultibodyForces`` live in a cache entry, instead of a new one
  per call;
- ``integral``: ``None`` (no integral state), ``"continuous"`` (the integral of the error as
  continuous state, as Drake's ``InverseDynamicsController`` keeps it, so even a discrete
  plant makes the simulator integrate) or ``"discrete"`` (a periodic discrete update at
  ``period``).

These are benchmark instruments, not library systems (float only, no AutoDiffXd).

.. pydrake_system::

    name: LeverComputedTorque
    input_ports:
    - estimated_state
    - desired_state
    - desired_acceleration
    output_ports:
    - generalized_force
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.tree import MultibodyForces
from pydrake.systems.framework import LeafSystem, ValueProducer

from drake_manip.control.law_system import ControlLawSystem

__all__ = ["LEVERS", "LeverComputedTorque", "lever_factory"]


class LeverComputedTorque(ControlLawSystem, LeafSystem):
    """Computed torque with each speed lever switchable (see the module docstring).

    Args:
        control_plant: Finalized continuous MultibodyPlant (the control model).
        kp, kv: Unit-mass gains per joint, 1/s^2 and 1/s.
        ki: Unit-mass integral gain per joint, 1/s^3 (used when ``integral`` is set).
        inverse_dynamics, cached_context, prerequisites, preallocate: The levers.
        integral: None, ``"continuous"`` or ``"discrete"``.
        period: Period of the discrete integral update, s.
    """

    def __init__(self, control_plant, kp, kv, ki=None, *, inverse_dynamics=True,
                 cached_context=True, prerequisites=True, preallocate=True, integral=None,
                 period=1e-3):
        LeafSystem.__init__(self)
        n = control_plant.num_velocities()
        self._n = n
        self._plant = control_plant
        self._kp = np.asarray(kp, dtype=float)
        self._kv = np.asarray(kv, dtype=float)
        self._ki = np.zeros(n) if ki is None else np.asarray(ki, dtype=float)
        self._inverse_dynamics = bool(inverse_dynamics)
        self._cached_context = bool(cached_context)
        self._preallocate = bool(preallocate)
        if integral not in (None, "continuous", "discrete"):
            raise ValueError(f"integral must be None, 'continuous' or 'discrete', got {integral!r}")
        self._integral = integral
        self._period = float(period)
        self._estimated = self.DeclareVectorInputPort("estimated_state", 2 * n)
        self._desired = self.DeclareVectorInputPort("desired_state", 2 * n)
        self._acceleration = self.DeclareVectorInputPort("desired_acceleration", n)
        if cached_context:
            self._declare_control_model(control_plant, self._estimated)
        else:
            self._control_model = control_plant
            self._attribute_context = control_plant.CreateDefaultContext()
        self._forces_cache = self.DeclareCacheEntry(
            "multibody_forces",
            ValueProducer(allocate=AbstractValue.Make(MultibodyForces(control_plant)).Clone,
                          calc=lambda context, value: None),
            prerequisites_of_calc={self.nothing_ticket()})
        tickets = {self.input_port_ticket(p.get_index())
                   for p in (self._estimated, self._desired, self._acceleration)}
        if integral == "continuous":
            self.DeclareContinuousState(n)
            tickets.add(self.xc_ticket())
        elif integral == "discrete":
            self._z = self.DeclareDiscreteState(n)
            self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._update_integral)
            tickets.add(self.xd_ticket())
        kwargs = {"prerequisites_of_calc": tickets} if prerequisites else {}
        self._output = self.DeclareVectorOutputPort("generalized_force", n, self._calc, **kwargs)

    def _error(self, context):
        x = self._estimated.Eval(context)
        xd = self._desired.Eval(context)
        n = self._n
        return x[:n] - xd[:n], x[n:] - xd[n:]

    def DoCalcTimeDerivatives(self, context, derivatives):
        # Diagrams call this on every subsystem, stateless or not.
        if self._integral != "continuous":
            return
        e, _ = self._error(context)
        derivatives.get_mutable_vector().SetFromVector(e)

    def _update_integral(self, context, discrete_state):
        e, _ = self._error(context)
        z = context.get_discrete_state(self._z).value()
        discrete_state.get_mutable_vector(self._z).SetFromVector(z + self._period * e)

    def _integral_value(self, context):
        if self._integral == "continuous":
            return context.get_continuous_state_vector().CopyToVector()
        if self._integral == "discrete":
            return context.get_discrete_state(self._z).value()
        return None

    def _calc(self, context, output):
        e, de = self._error(context)
        a = self._acceleration.Eval(context) - self._kv * de - self._kp * e
        z = self._integral_value(context)
        if z is not None:
            a = a - self._ki * z
        plant = self._plant
        if self._cached_context:
            plant_context = self._control_context(context)
        else:
            plant_context = self._attribute_context
            plant.SetPositionsAndVelocities(plant_context, self._estimated.Eval(context))
        if self._inverse_dynamics:
            if self._preallocate:
                forces = self._forces_cache.Eval(context)
            else:
                forces = MultibodyForces(plant)
            plant.CalcForceElementsContribution(plant_context, forces)
            tau = plant.CalcInverseDynamics(plant_context, a, forces)
        else:
            M = plant.CalcMassMatrix(plant_context)
            tau = M @ a + plant.CalcBiasTerm(plant_context) - plant.CalcGravityGeneralizedForces(
                plant_context)
        output.SetFromVector(tau)


LEVERS = {
    "all levers": {},
    "forms M, C, g (no recursive inverse dynamics)": {"inverse_dynamics": False},
    "context as attribute (no cache entry)": {"cached_context": False},
    "default prerequisites (all sources)": {"prerequisites": False},
    "MultibodyForces allocated per call": {"preallocate": False},
    "continuous integral state (as Drake's controller)": {"integral": "continuous"},
    "discrete integral state at 1 kHz": {"integral": "discrete"},
}
"""Variant name -> the switches it changes from the fast implementation."""


def lever_factory(**switches):
    """A controller factory (see :mod:`benchmarks.tasks`) building a :class:`LeverComputedTorque`."""

    def factory(control_plant, task):
        return LeverComputedTorque(control_plant, task.kp, task.kv, **switches)

    return factory
