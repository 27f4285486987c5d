# The control model: the MultibodyPlant of estimates a controller owns; its checks, the actuation inverse B^+ and the discrete plant's implicit damping.
"""Control models.

The chapter's model-based controllers use *estimates* M^, v^, g^ of the
robot's dynamics.  In drake_manip the estimates come from a control model: a
finalized MultibodyPlant, separate from the simulated one, that may carry
wrong masses or leave friction out (``drake_manip.robots.models.make_control_model``).
The controllers evaluate it through
:class:`~drake_manip.control.law_system.ControlLawSystem`.

A discrete MultibodyPlant of step h whose solver is one of the SAP
approximations (Drake's default ``lagged``, ``similar``, ``sap``) applies the
joint damping D implicitly,

.. math::  M (v^+ - v)/h = \\tau - c(q, v) - D v^+
           \\iff (M + h D)\\, a = \\tau - c(q, v) - D v, \\quad a = (v^+ - v)/h,

with c(q, v) = v(q, q') + g(q) the Coriolis, centrifugal and gravity terms of
(7.64), so the inverse dynamics of the step is tau = (M + h D) a + c(q, v) + D v:
a continuous model's M^ a + v^ + g^ + D^ v (7.64) falls short by h D a,
which is large on a light, damped joint (h D comparable with its inertia).
:func:`add_implicit_damping` gives a control model that term: it adds h D_j
to the reflected inertia of joint j's actuator (``JointActuator`` rotor
inertia I_m, reflected as eta^2 I_m on M's diagonal, 7.50), so that
``CalcMassMatrix`` and Drake's ``InverseDynamics`` of the control model, and
with them every model-based law, see M^ + h D^.  TAMSI applies the damping
explicitly (M a = tau - c - D v) and needs nothing; :func:`implicit_damping_step`
says which step a plant calls for, :func:`match_discrete_plant` applies it.

Example::

    plant, _ = make_plant("iiwa14", time_step=1e-3)
    control_model, _ = make_plant("iiwa14")
    match_discrete_plant(control_model, plant)   # M^ = M + 1e-3 D from now on
"""

from __future__ import annotations

import weakref

import numpy as np

from .._checks import check_nonnegative, check_period

__all__ = ["IMPLICIT_DAMPING_APPROXIMATIONS", "actuation_pseudoinverse", "add_implicit_damping",
           "check_control_model", "implicit_damping_step", "match_discrete_plant"]

IMPLICIT_DAMPING_APPROXIMATIONS = ("sap", "lagged", "similar")
"""Discrete contact approximations whose solver applies joint damping implicitly (SAP's)."""

# The step each control model's reflected inertias already carry, and the inertia added.
_CARRIED = weakref.WeakKeyDictionary()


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


def implicit_damping_step(plant) -> float:
    """The step h over which ``plant`` applies its joint damping implicitly [s].

    ``plant.time_step()`` for a discrete plant solved by SAP (the approximations
    :data:`IMPLICIT_DAMPING_APPROXIMATIONS`, Drake's default ``lagged`` among
    them), 0 for a continuous plant or TAMSI (explicit damping).

    Args:
        plant: A MultibodyPlant (the simulated one).
    """
    if not hasattr(plant, "time_step") or not hasattr(plant, "get_discrete_contact_approximation"):
        raise ValueError(f"plant must be a MultibodyPlant, got {type(plant).__name__}")
    h = float(plant.time_step())
    if h == 0.0:
        return 0.0
    approximation = plant.get_discrete_contact_approximation().name[1:].lower()  # kLagged -> lagged
    return h if approximation in IMPLICIT_DAMPING_APPROXIMATIONS else 0.0


def _joint_damping(control_model) -> list:
    """(joint, damping per velocity) of every joint with velocities."""
    joints = (control_model.get_joint(i) for i in control_model.GetJointIndices())
    return [(j, np.asarray(j.default_damping_vector(), dtype=float))
            for j in joints if j.num_velocities() > 0]


def add_implicit_damping(control_model, time_step) -> np.ndarray:
    """Adds h D^ to the control model's M^: each damped joint's actuator gains
    reflected inertia h D_j (its rotor inertia grows by h D_j / eta_j^2).

    Afterwards the model's inverse dynamics is the discrete plant's,
    tau = (M^ + h D^) a + c^(q, v) + D^ v (see the module's equation), for
    every controller built on it.  Contexts created before the call keep the
    old value: call it before the controllers are built.  A time step of 0
    (a continuous or TAMSI plant) changes nothing; a second call with the
    same step adds nothing more.

    Args:
        control_model: The controller's finalized MultibodyPlant; its joints'
            damping D^ is used.
        time_step: h [s]: 0, or the plant's step (at least 1e-6 s), e.g.
            :func:`implicit_damping_step` of the simulated plant.

    Returns:
        The inertia added per velocity, h D^ [kg m^2 or kg].

    Raises:
        ValueError: A negative or too short ``time_step``, a damped joint
            without an actuator (there is no reflected inertia to carry h D), a
            model that is not finalized, or one that already carries another step.

    Example::

        added = add_implicit_damping(control_model, 1e-3)   # 1e-3 * damping per joint
    """
    if not hasattr(control_model, "num_velocities") or not hasattr(control_model, "GetJointIndices"):
        raise ValueError(f"control_model must be a MultibodyPlant, got {type(control_model).__name__}")
    check_control_model(control_model)
    h = check_nonnegative("time_step", time_step, unit="s", owner="add_implicit_damping")
    added = np.zeros(control_model.num_velocities())
    if h == 0.0:
        return added
    check_period("time_step", h, owner="add_implicit_damping")
    if control_model in _CARRIED:
        carried, carried_added = _CARRIED[control_model]
        if carried != h:
            raise ValueError(
                f"add_implicit_damping: control_model already carries h D for time_step = {carried!r} s, "
                f"got time_step = {h!r} s; build a fresh control model for another step")
        return carried_added.copy()
    actuators = {}
    for i in control_model.GetJointActuatorIndices():
        actuator = control_model.get_joint_actuator(i)
        actuators[actuator.joint().index()] = actuator
    changes = []  # all checked before any actuator changes
    for joint, damping in _joint_damping(control_model):
        if not np.any(damping > 0.0):
            continue
        actuator = actuators.get(joint.index())
        if actuator is None or joint.num_velocities() != 1:
            raise ValueError(
                f"joint {joint.name()!r} has damping {damping.tolist()} N m s/rad but no 1-DOF "
                "actuator whose reflected inertia could carry time_step * damping")
        changes.append((joint, actuator, h * float(damping[0])))
    for joint, actuator, extra in changes:
        eta = actuator.default_gear_ratio()
        actuator.set_default_rotor_inertia(actuator.default_rotor_inertia() + extra / eta**2)
        added[joint.velocity_start()] = extra
    _CARRIED[control_model] = (h, added.copy())
    return added


def match_discrete_plant(control_model, plant) -> np.ndarray:
    """Makes ``control_model``'s inverse dynamics that of the simulated ``plant``'s step:
    :func:`add_implicit_damping` with :func:`implicit_damping_step` of ``plant``.

    Args:
        control_model: The controller's MultibodyPlant (call before building controllers).
        plant: The simulated MultibodyPlant.

    Returns:
        The inertia added per velocity (zeros for a continuous or TAMSI plant).

    Example::

        match_discrete_plant(control_model, plant)
        osc = OperationalSpaceController(control_model, OperationalTask.pose(), omega=25.0)
    """
    check_control_model(control_model, plant)
    return add_implicit_damping(control_model, implicit_damping_step(plant))
