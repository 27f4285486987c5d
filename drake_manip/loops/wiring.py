# Connecting controllers, friction and disturbances to a MultibodyPlant's input ports.
"""Wiring helpers for the chapter's block diagrams.

A plant's ``applied_generalized_force`` input takes one connection, but the
chapter's diagrams feed it a disturbance (7.38) and, for the nonlinear
systems of 7.3.1, friction; :func:`connect_applied_forces` sums them with an
``Adder``.  :func:`connect_actuation` takes a generalized force tau to the
plant's ``actuation`` input u = B^+ tau, directly when B is the identity.
:func:`connect_task_space_servo` wires the task-space servo of (7.85) between its trajectory,
the arm's kinematics and a decoupling.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.primitives import Adder, MatrixGain

from ..robots.control_model import actuation_pseudoinverse

__all__ = ["connect_actuation", "connect_applied_forces", "connect_task_space_servo"]


def connect_actuation(builder, plant, generalized_force_port, *, name="actuation map"):
    """Connects a generalized-force output to the plant's actuation input.

    Args:
        builder: The DiagramBuilder holding ``plant``.
        plant: A finalized, fully actuated MultibodyPlant.
        generalized_force_port: An output port of size num_velocities().
        name: Name of the MatrixGain inserted when B is not the identity.

    Raises:
        ValueError: The port's size is not the plant's num_velocities(), or
            the plant is not fully actuated.
    """
    nv = plant.num_velocities()
    if generalized_force_port.size() != nv:
        raise ValueError(
            f"generalized_force_port has size {generalized_force_port.size()}, "
            f"the plant has {nv} velocities")
    Binv = actuation_pseudoinverse(plant)
    if Binv.shape == (nv, nv) and np.array_equal(Binv, np.eye(nv)):
        builder.Connect(generalized_force_port, plant.get_actuation_input_port())
        return None
    gain = builder.AddNamedSystem(name, MatrixGain(Binv))
    builder.Connect(generalized_force_port, gain.get_input_port())
    builder.Connect(gain.get_output_port(), plant.get_actuation_input_port())
    return gain


def connect_applied_forces(builder, plant, ports, *, name="applied forces"):
    """Sums generalized forces (disturbance, friction, ...) into the plant.

    Args:
        builder: The DiagramBuilder holding ``plant``.
        plant: The MultibodyPlant.
        ports: Output ports of size num_velocities(); one is connected
            directly, several through an Adder named ``name``.

    Returns:
        The Adder, or None when a single port was connected.
    """
    ports = list(ports)
    nv = plant.num_velocities()
    if not ports:
        raise ValueError("ports must name at least one output port")
    for p in ports:
        if p.size() != nv:
            raise ValueError(f"port '{p.get_name()}' has size {p.size()}, the plant has {nv} velocities")
    target = plant.get_applied_generalized_force_input_port()
    if len(ports) == 1:
        builder.Connect(ports[0], target)
        return None
    adder = builder.AddNamedSystem(name, Adder(len(ports), nv))
    for i, p in enumerate(ports):
        builder.Connect(p, adder.get_input_port(i))
    builder.Connect(adder.get_output_port(), target)
    return adder


def connect_task_space_servo(builder, plant, source, kinematics, servo, decoupling):
    """Wires the task-space servo F' = x''_d - k'_v e' - k'_p e (7.85) to a decoupling.

    The plant's state goes to ``kinematics`` (x = f(q), x' = J q') and to ``decoupling``; the
    trajectory's ``X_WE_desired``, ``V_WE_desired``, ``A_WE_desired`` and the kinematics' ``X_WE``,
    ``V_WE`` go to ``servo``, whose commanded acceleration F' goes to ``decoupling``. The
    decoupling's output is left to the caller.

    Args:
        builder: The DiagramBuilder holding every system.
        plant: The simulated MultibodyPlant.
        source: A :class:`~drake_manip.loops.TaskTrajectorySource` (or any system with its ports).
        kinematics: A :class:`~drake_manip.control.task_space.TaskKinematics`.
        servo: A :class:`~drake_manip.control.task_space.TaskSpaceServo`.
        decoupling: A system with ``estimated_state`` and ``commanded_acceleration`` inputs, e.g.
            :class:`~drake_manip.control.operational_space.OperationalSpaceDecoupling`.
    """
    state = plant.get_state_output_port()
    builder.Connect(state, kinematics.get_input_port_estimated_state())
    builder.Connect(state, decoupling.get_input_port_estimated_state())
    for name in ("X_WE_desired", "V_WE_desired", "A_WE_desired"):
        builder.Connect(source.GetOutputPort(name), servo.GetInputPort(name))
    builder.Connect(kinematics.get_output_port_X_WE(), servo.get_input_port_X_WE())
    builder.Connect(kinematics.get_output_port_V_WE(), servo.get_input_port_V_WE())
    builder.Connect(servo.get_output_port_commanded_acceleration(),
                    decoupling.get_input_port_commanded_acceleration())
