# The control model: a MultibodyPlant a controller owns, and its per-context plant Context.
"""Control models.

The chapter's model-based controllers use *estimates* M^, v^, g^ of the
robot's dynamics.  In drake_manip the estimates come from a control model: a
finalized MultibodyPlant, separate from the simulated one, that may carry
wrong masses or leave friction out (``drake_manip.robots.models.make_control_model``).

A controller keeps the control model's Context in a cache entry of its own
Context, so that every simulation context (and thread) has its own, and the
positions and velocities are written into it only when the estimated state
changes.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import ValueProducer

__all__ = ["ControlModel", "check_control_model", "actuation_pseudoinverse"]


def check_control_model(control_model, plant=None, *, name="control_model"):
    """Checks that ``control_model`` is a finalized plant matching ``plant``.

    Args:
        control_model: The controller's MultibodyPlant.
        plant: The simulated plant, or None to skip the size check.
        name: The argument's name for error messages.

    Raises:
        ValueError: The model is not finalized, or its sizes differ from
            ``plant``'s.
    """
    if not hasattr(control_model, "num_positions") or not hasattr(control_model, "is_finalized"):
        raise ValueError(f"{name} must be a MultibodyPlant, got {type(control_model).__name__}")
    if not control_model.is_finalized():
        raise ValueError(f"{name} must be finalized (call Finalize() first)")
    if plant is not None:
        for what in ("num_positions", "num_velocities"):
            a, b = getattr(control_model, what)(), getattr(plant, what)()
            if a != b:
                raise ValueError(f"{name} has {what}() = {a}, but the plant has {b}")


def _float_matrix(matrix) -> np.ndarray:
    """The float values of a float or AutoDiffXd matrix."""
    matrix = np.asarray(matrix)
    if matrix.dtype != object:
        return matrix.astype(float)
    return np.array([[e.value() if hasattr(e, "value") else float(e) for e in row]
                     for row in matrix], dtype=float).reshape(matrix.shape)


def actuation_pseudoinverse(plant) -> np.ndarray:
    """Returns B^+ with u = B^+ tau for the plant's actuation matrix B.

    B (a constant selection matrix) is returned as floats for a plant of any
    scalar type, so float and AutoDiffXd controllers share it.

    Raises:
        ValueError: The plant is not fully actuated (B has rank < nv).
    """
    B = _float_matrix(plant.MakeActuationMatrix())
    nv = plant.num_velocities()
    if B.shape[1] == 0 or np.linalg.matrix_rank(B) < nv:
        raise ValueError(
            f"the plant has {plant.num_actuators()} actuators for {nv} velocities; "
            "an 'actuation' output needs a fully actuated plant")
    return np.linalg.pinv(B)


class ControlModel:
    """Mixin for LeafSystems that evaluate a control model.

    Call :meth:`_declare_control_model` in the constructor with the
    ``estimated_state`` input port; then :meth:`_control_context` returns the
    control model's Context with positions and velocities set from that port.
    A system whose law ``self._law(context)`` is a generalized force declares
    its outputs, continuous or sampled, with :meth:`_declare_force_outputs`.
    """

    def _declare_control_model(self, control_model, estimated_state_port):
        self._control_model = control_model
        self._estimated_state_port_for_model = estimated_state_port
        model_context = control_model.CreateDefaultContext()
        self._control_context_cache = self.DeclareCacheEntry(
            "control_model_context",
            ValueProducer(
                allocate=AbstractValue.Make(model_context).Clone,
                calc=self._calc_control_context),
            prerequisites_of_calc={
                self.input_port_ticket(estimated_state_port.get_index())})

    def _calc_control_context(self, context, abstract_value):
        model_context = abstract_value.get_mutable_value()
        x = self._estimated_state_port_for_model.Eval(context)
        self._control_model.SetPositionsAndVelocities(model_context, x)

    def _control_context(self, context):
        return self._control_context_cache.Eval(context)

    def _declare_force_outputs(self, num_velocities, sampling_period, actuation_inverse):
        """Declares ``generalized_force`` tau = ``self._law(context)`` and ``actuation``.

        ``actuation`` (u = B^+ tau) is declared only when ``actuation_inverse``
        B^+ is given.  With ``sampling_period`` None both are direct-feedthrough
        outputs of every input; with a period the law is evaluated at the
        initialization and then every period, and the outputs hold it (state
        output ports), as a sampled-data controller does.
        """
        self._Binv = actuation_inverse
        if sampling_period is None:
            tickets = {self.all_input_ports_ticket()}
            self._tau_port = self.DeclareVectorOutputPort(
                "generalized_force", num_velocities, self._calc_law_tau,
                prerequisites_of_calc=tickets)
            if actuation_inverse is not None:
                self._u_port = self.DeclareVectorOutputPort(
                    "actuation", actuation_inverse.shape[0], self._calc_law_u,
                    prerequisites_of_calc=tickets)
            return
        self._held_tau = self.DeclareDiscreteState(num_velocities)
        self.DeclarePeriodicDiscreteUpdateEvent(sampling_period, 0.0, self._sample_law)
        self.DeclareInitializationDiscreteUpdateEvent(self._sample_law)
        self._tau_port = self.DeclareStateOutputPort("generalized_force", self._held_tau)
        if actuation_inverse is not None:
            self._held_u = self.DeclareDiscreteState(actuation_inverse.shape[0])
            self._u_port = self.DeclareStateOutputPort("actuation", self._held_u)

    def _calc_law_tau(self, context, output):
        output.SetFromVector(self._law(context))

    def _calc_law_u(self, context, output):
        output.SetFromVector(self._Binv @ self._law(context))

    def _sample_law(self, context, discrete_state):
        tau = self._law(context)
        discrete_state.get_mutable_vector(self._held_tau).SetFromVector(tau)
        if self._Binv is not None:
            discrete_state.get_mutable_vector(self._held_u).SetFromVector(self._Binv @ tau)

    @property
    def control_model(self):
        """The MultibodyPlant whose estimates this controller uses."""
        return self._control_model
