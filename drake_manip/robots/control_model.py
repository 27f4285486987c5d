# The control model: the MultibodyPlant of estimates a controller owns; its checks and the actuation inverse B^+.
"""Control models.

The chapter's model-based controllers use *estimates* M^, v^, g^ of the
robot's dynamics.  In drake_manip the estimates come from a control model: a
finalized MultibodyPlant, separate from the simulated one, that may carry
wrong masses or leave friction out (``drake_manip.robots.models.make_control_model``).
The controllers evaluate it through
:class:`~drake_manip.control.law_system.ControlLawSystem`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["check_control_model", "actuation_pseudoinverse"]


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

    Args:
        plant: A finalized MultibodyPlant (float or AutoDiffXd).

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
