# Hybrid position/force control (Fig 7.28): a selection splits the task space into motion and force directions.
"""Hybrid position/force control in the operational space (Fig 7.28).

.. math::

    F = \\hat\\Lambda\\, \\Omega F'_{motion} + \\bar\\Omega F_{force} + \\hat\\mu + \\hat p,
    \\qquad \\tau = J^T F

with the motion servo F'_motion = x''_d - k'_v e' - k'_p e (7.85) and the force
servo F_force = F_d - k_f (F_m - F_d) - k_i int(F_m - F_d) dt - k_vf x' on the
force rows.  The parts: :class:`~drake_manip.control.hybrid_task.HybridTask`
(the split and the steady state of a rigid contact),
:class:`~drake_manip.control.force_servo.ForceServo`, the selection blocks S
(Omega) and S-bar (Omega-bar) of :func:`selection_blocks`, and
:class:`~drake_manip.control.operational_space.OperationalSpaceDecoupling` with
``force_axes``; :class:`HybridForceMotionController` wires them (all
re-exported here).
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import MatrixGain

from .force_servo import ForceServo, ForceServo_
from .hybrid_task import HybridTask, contact_task_force, steady_normal_force, steady_tangential_error
from .operational_space import DEFAULT_SINGULARITY_THRESHOLD, OperationalSpaceDecoupling
from .task_space import TaskKinematics, TaskSpaceServo

__all__ = [
    "ForceServo",
    "ForceServo_",
    "HybridForceMotionController",
    "HybridTask",
    "PORTION_NAME",
    "SELECTION_NAMES",
    "SELECTION_SIGNALS",
    "contact_task_force",
    "selection_blocks",
    "steady_normal_force",
    "steady_tangential_error",
]


SELECTION_NAMES = ("S (Omega)", "S-bar (Omega-bar)")
"""Names of the two selection blocks of Fig 7.28."""

SELECTION_SIGNALS = dict(zip(SELECTION_NAMES, ("Omega F'", "Omega_bar F_force")))
"""The signal each selection block makes, by the block's name."""

PORTION_NAME = "F = Lambda^ (Omega F') + Omega_bar F_force + mu^ + p^, tau = J^T F"
"""Name of the operational-space portion fed by the selection blocks."""


def selection_blocks(hybrid_task):
    """The selection blocks of Fig 7.28: S = Omega on F', S-bar = Omega_bar on F_force.

        S:      F' -> Omega F'               (m x m, zero on the force rows)
        S-bar:  F_force -> Omega_bar F_force  (on the force rows, k x k)

    S-bar's output holds the force rows of Omega_bar F_force (k entries), the
    ``desired_force`` input of an
    :class:`~drake_manip.control.operational_space.OperationalSpaceDecoupling`
    with ``force_axes=hybrid_task.force_rows``, which writes them on those rows
    of the task force; S's output goes to its ``commanded_acceleration``.  The
    portion then computes F = Lambda^ (Omega F') + Omega_bar F_force + mu^ + p^.

    Args:
        hybrid_task: The :class:`HybridTask`.

    Returns:
        (S, S_bar): two Drake ``MatrixGain`` systems named :data:`SELECTION_NAMES`.

    Raises:
        ValueError: ``hybrid_task`` is not a :class:`HybridTask`.

    Example::

        S, S_bar = (builder.AddSystem(b) for b in selection_blocks(wall))
        builder.Connect(servo.get_output_port_commanded_acceleration(), S.get_input_port())
        builder.Connect(S.get_output_port(), decoupling.get_input_port_commanded_acceleration())
    """
    if not isinstance(hybrid_task, HybridTask):
        raise ValueError(f"hybrid_task must be a HybridTask, got {type(hybrid_task).__name__}")
    rows = list(hybrid_task.force_rows)
    S = MatrixGain(np.asarray(hybrid_task.Omega))
    S_bar = MatrixGain(np.asarray(hybrid_task.Omega_bar)[np.ix_(rows, rows)])
    for block, name in zip((S, S_bar), SELECTION_NAMES):
        block.set_name(name)
    return S, S_bar


class HybridForceMotionController(Diagram):
    """Hybrid position/force control (Fig 7.28) as one Diagram.

        F' = x''_d - k'_v e' - k'_p e                            (7.85, motion rows)
        F_force = F_d - k_f (F_m - F_d) - k_i int(F_m - F_d) - k_vf x'   (force rows)
        F = Lambda^ Omega F' + Omega_bar F_force + mu^ + p^,  tau = J^T F

    Inside: :class:`~drake_manip.control.task_space.TaskKinematics`,
    :class:`~drake_manip.control.task_space.TaskSpaceServo`, :class:`ForceServo`,
    the selection blocks S (Omega) on F' and S-bar (Omega-bar) on F_force
    (:func:`selection_blocks`) and
    :class:`~drake_manip.control.operational_space.OperationalSpaceDecoupling` with
    the hybrid task's ``force_axes``.

    .. pydrake_system::

        name: HybridForceMotionController
        input_ports:
        - estimated_state
        - X_WE_desired
        - V_WE_desired
        - A_WE_desired (optional)
        - desired_force (optional)
        - measured_force
        output_ports:
        - generalized_force
        - actuation
        - commanded_force

    Args:
        control_model: Finalized MultibodyPlant of the estimates.
        hybrid_task: The :class:`HybridTask`.
        omega, zeta, kp, kv: Motion servo gains per task row (7.27, 7.28).
        kf, ki, kvf, desired_force, integral_limit: Force servo settings
            (:class:`ForceServo`).
        torque_limits, singularity_threshold: As
            :class:`~drake_manip.control.operational_space.OperationalSpaceDecoupling`.
        posture_omega: Frequency of the null-space posture task of a
            redundant arm (None: off).

    Raises:
        ValueError: Bad gains, task or model (the message names the argument).

    Example::

        wall = HybridTask.surface(normal=[1, 0, 0], tangents=[[0, 0, 1]])
        controller = builder.AddSystem(HybridForceMotionController(
            control_model, wall, omega=20.0, kf=0.5, ki=5.0, desired_force=10.0))
    """

    def __init__(self, control_model, hybrid_task, *, omega=None, zeta=1.0, kp=None, kv=None,
                 kf=0.0, ki=0.0, kvf=0.0, desired_force=0.0, integral_limit=None,
                 torque_limits="model", singularity_threshold=DEFAULT_SINGULARITY_THRESHOLD,
                 posture_omega=None):
        super().__init__()
        if not isinstance(hybrid_task, HybridTask):
            raise ValueError(f"hybrid_task must be a HybridTask, got {type(hybrid_task).__name__}")
        task = hybrid_task.task
        builder = DiagramBuilder()
        kinematics = builder.AddNamedSystem("x = f(q), x' = J q'", TaskKinematics(control_model, task))
        servo = builder.AddNamedSystem("motion servo F' (7.85)",
                                       TaskSpaceServo(task, omega=omega, zeta=zeta, kp=kp, kv=kv))
        force = builder.AddNamedSystem(
            "force servo F_force", ForceServo(hybrid_task, kf=kf, ki=ki, kvf=kvf,
                                              desired_force=desired_force,
                                              integral_limit=integral_limit))
        S, S_bar = (builder.AddSystem(block) for block in selection_blocks(hybrid_task))
        decoupling = builder.AddNamedSystem(
            PORTION_NAME.split(", tau")[0],
            OperationalSpaceDecoupling(control_model, task, force_axes=hybrid_task.force_rows,
                                       posture_omega=posture_omega,
                                       singularity_threshold=singularity_threshold,
                                       torque_limits=torque_limits))
        self._servo, self._force, self._decoupling = servo, force, decoupling
        builder.ExportInput(kinematics.get_input_port_estimated_state(), "estimated_state")
        builder.ConnectInput("estimated_state", decoupling.get_input_port_estimated_state())
        builder.ExportInput(servo.get_input_port_X_WE_desired(), "X_WE_desired")
        builder.ExportInput(servo.get_input_port_V_WE_desired(), "V_WE_desired")
        builder.ExportInput(servo.get_input_port_A_WE_desired(), "A_WE_desired")
        builder.ExportInput(force.get_input_port_desired_force(), "desired_force")
        builder.ExportInput(force.get_input_port_measured_force(), "measured_force")
        builder.Connect(kinematics.get_output_port_X_WE(), servo.get_input_port_X_WE())
        builder.Connect(kinematics.get_output_port_V_WE(), servo.get_input_port_V_WE())
        builder.Connect(kinematics.get_output_port_V_WE(), force.get_input_port_V_WE())
        builder.Connect(servo.get_output_port_commanded_acceleration(), S.get_input_port())
        builder.Connect(S.get_output_port(), decoupling.get_input_port_commanded_acceleration())
        builder.Connect(force.get_output_port_commanded_force(), S_bar.get_input_port())
        builder.Connect(S_bar.get_output_port(), decoupling.get_input_port_desired_force())
        builder.ExportOutput(decoupling.get_output_port_generalized_force(), "generalized_force")
        builder.ExportOutput(decoupling.get_output_port_actuation(), "actuation")
        builder.ExportOutput(force.get_output_port_commanded_force(), "commanded_force")
        builder.BuildInto(self)
        self.set_name("hybrid position/force controller")
        self._hybrid_task = hybrid_task

    def get_input_port_estimated_state(self):
        return self.GetInputPort("estimated_state")

    def get_input_port_X_WE_desired(self):
        return self.GetInputPort("X_WE_desired")

    def get_input_port_V_WE_desired(self):
        return self.GetInputPort("V_WE_desired")

    def get_input_port_A_WE_desired(self):
        return self.GetInputPort("A_WE_desired")

    def get_input_port_desired_force(self):
        return self.GetInputPort("desired_force")

    def get_input_port_measured_force(self):
        return self.GetInputPort("measured_force")

    def get_output_port_generalized_force(self):
        return self.GetOutputPort("generalized_force")

    def get_output_port_actuation(self):
        return self.GetOutputPort("actuation")

    def get_output_port_commanded_force(self):
        return self.GetOutputPort("commanded_force")

    @property
    def hybrid_task(self):
        return self._hybrid_task

    @property
    def force_servo(self):
        """The :class:`ForceServo` inside."""
        return self._force

    @property
    def motion_servo(self):
        """The :class:`~drake_manip.control.task_space.TaskSpaceServo` inside."""
        return self._servo
