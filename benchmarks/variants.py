# The controllers under comparison: ours from drake_manip, Drake's C++ one, and compositions of Drake primitives.
"""Controller factories for the benchmarks (see :mod:`benchmarks.tasks`).

``ours_*`` wrap drake_manip's controllers; each returns ``(factory, None)`` when the
controller can be built here and ``(None, reason)`` when it cannot (a module not
written yet), so that a run reports what it could not measure instead of failing.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import MatrixGain, Multiplexer

from .tasks import drake_inverse_dynamics

__all__ = ["cpp_computed_torque", "drake_inverse_dynamics", "ours_computed_torque",
           "python_servo_cpp_inverse_dynamics"]


def ours_computed_torque(*, sampling_period=None):
    """drake_manip's ``ComputedTorqueController`` with the task's gains (no integral, no saturation)."""
    try:
        from drake_manip.computed_torque import ComputedTorqueController
    except ImportError as err:
        return None, f"drake_manip.computed_torque is not importable ({err})"

    def factory(control_plant, task):
        return ComputedTorqueController(control_plant, kp=task.kp, kv=task.kv,
                                        sampling_period=sampling_period)

    return factory, None


def _linear_servo(builder, task, n):
    """tau' = q''_d - k_v (q' - q'_d) - k_p (q - q_d) from Drake primitives: Multiplexer + MatrixGain."""
    mux = builder.AddNamedSystem("[x; x_d; q''_d]", Multiplexer([2 * n, 2 * n, n]))
    K = np.hstack([-np.diag(task.kp), -np.diag(task.kv), np.diag(task.kp), np.diag(task.kv),
                   np.eye(n)])
    gain = builder.AddNamedSystem("servo", MatrixGain(K))
    builder.Connect(mux.get_output_port(), gain.get_input_port())
    return mux, gain


def _decoupled_diagram(control_plant, task, servo_kind):
    n = control_plant.num_velocities()
    builder = DiagramBuilder()
    decoupling = builder.AddNamedSystem(
        "inverse dynamics", InverseDynamics(control_plant, InverseDynamics.kInverseDynamics))
    if servo_kind == "cpp":
        mux, gain = _linear_servo(builder, task, n)
        builder.ExportInput(mux.get_input_port(0), "estimated_state")
        builder.ExportInput(mux.get_input_port(1), "desired_state")
        builder.ExportInput(mux.get_input_port(2), "desired_acceleration")
        command = gain.get_output_port()
    else:
        from drake_manip.servo import UnitMassServo

        servo = builder.AddNamedSystem("servo", UnitMassServo(n, kp=task.kp, kv=task.kv))
        builder.ExportInput(servo.get_input_port_estimated_state(), "estimated_state")
        builder.ExportInput(servo.get_input_port_desired_state(), "desired_state")
        builder.ExportInput(servo.get_input_port_desired_acceleration(), "desired_acceleration")
        command = servo.get_output_port_commanded_acceleration()
    builder.ConnectInput("estimated_state", decoupling.get_input_port_estimated_state())
    builder.Connect(command, decoupling.get_input_port_desired_acceleration())
    builder.ExportOutput(decoupling.get_output_port_generalized_force(), "generalized_force")
    return builder.Build()


def cpp_computed_torque(control_plant, task):
    """Computed torque from Drake primitives only: linear servo (MatrixGain) + C++ ``InverseDynamics``."""
    return _decoupled_diagram(control_plant, task, "cpp")


def python_servo_cpp_inverse_dynamics(control_plant, task):
    """drake_manip's ``UnitMassServo`` (Python) feeding Drake's C++ ``InverseDynamics``."""
    return _decoupled_diagram(control_plant, task, "python")
