# The control model: a MultibodyPlant a controller owns, and its per-context plant Context.
"""Control models.

The chapter's model-based controllers use *estimates* M^, v^, g^ of the
robot's dynamics.  In drake_manip the estimates come from a control model: a
finalized MultibodyPlant, separate from the simulated one, that may carry
wrong masses or leave friction out (``drake_manip.models.make_control_model``).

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

    @property
    def control_model(self):
        """The MultibodyPlant whose estimates this controller uses."""
        return self._control_model
