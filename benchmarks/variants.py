# The controllers under comparison: ours from drake_manip, Drake's C++ one, and compositions of Drake primitives.
"""Controller factories for the benchmarks (see :mod:`benchmarks.tasks`).

``ours_*`` wrap drake_manip's controllers; each returns ``(factory, None)`` when the
controller can be built here and ``(None, reason)`` when it cannot (a module not
written yet), so that a run reports what it could not measure instead of failing.
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.tree import ModelInstanceIndex
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (ConstantVectorSource, MatrixGain, Multiplexer,
                                       TrajectorySource)

from .tasks import ArmSpec, drake_inverse_dynamics, make_arm_plant

__all__ = ["OSC_CIRCLE", "cpp_computed_torque", "drake_inverse_dynamics", "nested_parts_computed_torque",
           "ours_computed_torque", "OSC_TWO_LINK_POSTURE", "ours_operational_space",
           "python_servo_cpp_inverse_dynamics"]

OSC_CIRCLE = {"radius": 0.1, "period": 2.0}
"""The operational-space task: the end effector circles (radius m, period s) from its start."""

OSC_TWO_LINK_POSTURE = (0.5, 1.0)
"""Where the two-link arm starts for operational space control, rad (q = 0 is singular)."""


def ours_computed_torque(*, sampling_period=None):
    """drake_manip's ``ComputedTorqueController`` with the task's gains (no integral, no saturation)."""
    try:
        from drake_manip.control.computed_torque import ComputedTorqueController
    except ImportError as err:
        return None, f"drake_manip.control.computed_torque is not importable ({err})"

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
        from drake_manip.control.servo import UnitMassServo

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


def nested_parts_computed_torque(control_plant, task):
    """drake_manip's parts as nested Diagrams: ``LinearUnitMassServo`` -> ``JointSpaceDecoupling``.

    The same Drake blocks as ``ComputedTorqueController`` (which lays them out in its own
    Diagram), one Diagram level deeper: measures what a nested Diagram costs.
    """
    from drake_manip.control.decoupling import JointSpaceDecoupling
    from drake_manip.control.servo import LinearUnitMassServo

    builder = DiagramBuilder()
    servo = builder.AddNamedSystem("servo", LinearUnitMassServo(
        control_plant.num_velocities(), kp=task.kp, kv=task.kv))
    decoupling = builder.AddNamedSystem("decoupling", JointSpaceDecoupling(control_plant))
    builder.ExportInput(servo.get_input_port_estimated_state(), "estimated_state")
    builder.ConnectInput("estimated_state", decoupling.get_input_port_estimated_state())
    builder.ExportInput(servo.get_input_port_desired_state(), "desired_state")
    builder.ExportInput(servo.get_input_port_desired_acceleration(), "desired_acceleration")
    builder.Connect(servo.get_output_port_commanded_acceleration(),
                    decoupling.get_input_port_commanded_acceleration())
    builder.ExportOutput(decoupling.get_output_port_generalized_force(), "generalized_force")
    return builder.Build()


def _index_map(plant, instance):
    """Indices of ``instance``'s positions and velocities in the plant's state [q; v]."""
    context = plant.CreateDefaultContext()
    nq = plant.num_positions()
    plant.SetPositionsAndVelocities(context, np.arange(plant.num_multibody_states(), dtype=float))
    q = plant.GetPositions(context, instance).astype(int)
    v = plant.GetVelocities(context, instance).astype(int)
    return q, v - nq


def _HeldPose(pose):
    """A C++ Diagram exporting a constant X_WE_desired and zero V_WE_desired, A_WE_desired."""
    builder = DiagramBuilder()
    for name, value in (("X_WE_desired", pose), ("V_WE_desired", np.zeros(6)),
                        ("A_WE_desired", np.zeros(6))):
        source = builder.AddNamedSystem(name, ConstantVectorSource(value))
        builder.ExportOutput(source.get_output_port(), name)
    return builder.Build()


def _CppCircle(path, quaternion):
    """X_WE_desired, V_WE_desired, A_WE_desired of a position path with a fixed orientation,
    from Drake's C++ ``TrajectorySource`` (p, p', p'' in one output) and primitives."""
    builder = DiagramBuilder()
    p = builder.AddNamedSystem("p_d(t)", TrajectorySource(path, output_derivative_order=2))
    pick = {k: builder.AddNamedSystem(f"p{k}", MatrixGain(np.hstack(
        [np.zeros((3, 3 * k)), np.eye(3), np.zeros((3, 6 - 3 * k))]))) for k in range(3)}
    for gain in pick.values():
        builder.Connect(p.get_output_port(), gain.get_input_port())
    q = builder.AddNamedSystem("q_d", ConstantVectorSource(quaternion))
    zero = builder.AddNamedSystem("zero rotation rate", ConstantVectorSource(np.zeros(3)))
    for name, first, second in (("X_WE_desired", q, pick[0]), ("V_WE_desired", zero, pick[1]),
                                ("A_WE_desired", zero, pick[2])):
        mux = builder.AddNamedSystem(name, Multiplexer([first.get_output_port().size(), 3]))
        builder.Connect(first.get_output_port(), mux.get_input_port(0))
        builder.Connect(second.get_output_port(), mux.get_input_port(1))
        builder.ExportOutput(mux.get_output_port(), name)
    return builder.Build()


def _arm_instances(plant):
    """The model instances holding an ``end_effector`` frame, in the order they were added."""
    out = []
    for k in range(plant.num_model_instances()):
        instance = ModelInstanceIndex(k)
        if plant.HasFrameNamed("end_effector", instance):
            out.append(instance)
    return out


def ours_operational_space(*, duration: float, sampling_period=None, axes: str = "pose",
                           moving: bool = True, source: str = "python", handling: bool = True):
    """drake_manip's ``OperationalSpaceController`` on each arm copy, with its task source.

    Each copy's end effector circles (:data:`OSC_CIRCLE`) from where it starts, in the arm's
    plane for the two-link arm (task axes x, z) or the world x-y plane with the orientation
    held for a spatial arm (pose task, 6 axes, null-space posture at q_nom). With several
    copies each has its own controller on its own 7-DOF control model, fed its part of the
    state. Returns ``(factory, None)`` or ``(None, reason)``.

    Args:
        duration: How long the circle lasts, s (at least the simulated time).
        sampling_period: The controller's period, s, or None (continuous law).
        axes: ``"pose"`` (6 axes) or ``"position"`` (3 axes) for a spatial arm.
        moving: False holds the start pose instead, from Drake's C++ ``ConstantVectorSource``
            (to measure what the Python trajectory source costs).
        source: ``"python"`` (drake_manip's ``TaskTrajectorySource``) or ``"cpp"``: the same
            circle and held orientation from Drake's C++ ``TrajectorySource`` and primitives.
        handling: The singular-direction and joint-limit handling on (the default) or off.
    """
    try:
        from drake_manip.control.operational_space import OperationalSpaceController
        from drake_manip.control.task_space import OperationalTask
        from drake_manip.loops.task_trajectories import TaskTrajectorySource, circle
    except ImportError as err:
        return None, f"drake_manip.control.operational_space is not importable ({err})"

    if source not in ("python", "cpp"):
        raise ValueError(f"source must be 'python' or 'cpp', got {source!r}")
    source_kind = source

    def factory(control_plant, task):
        arm = task.arm
        single = ArmSpec(arm.model)
        builder = DiagramBuilder()
        nx, nv = control_plant.num_multibody_states(), control_plant.num_velocities()
        rows_x, rows_tau = [], []
        forces = []
        for i, instance in enumerate(_arm_instances(control_plant)):
            iq, iv = _index_map(control_plant, instance)
            rows_x += list(iq) + list(control_plant.num_positions() + iv)
            rows_tau += list(iv)
            model = make_arm_plant(single)
            q0 = task.nominal[iq]
            context = model.CreateDefaultContext()
            model.SetPositions(context, q0)
            planar = model.num_positions() == 2
            op_task = (OperationalTask(axes=("x", "z")) if planar else OperationalTask(axes=axes))
            X0 = model.CalcRelativeTransform(context, model.world_frame(),
                                             op_task.find_frame(model))
            u, w = ((1.0, 0.0, 0.0), (0.0, 0.0, 1.0)) if planar else ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
            r = OSC_CIRCLE["radius"]
            path = circle(X0.translation() - r * np.asarray(u), r, period=OSC_CIRCLE["period"],
                          duration=duration, axes=(u, w))
            source = builder.AddNamedSystem(f"desired motion {i}", TaskTrajectorySource(
                path, None if planar else X0.rotation()))
            if not moving:
                hold = np.asarray(source.pose(0.0), dtype=float)
                source = builder.AddNamedSystem(f"held pose {i}", _HeldPose(hold))
            elif source_kind == "cpp":
                quaternion = np.asarray(source.pose(0.0), dtype=float)[:4]
                source = builder.AddNamedSystem(f"desired motion {i} (C++)",
                                                _CppCircle(path, quaternion))
            osc = builder.AddNamedSystem(f"operational space {i}", OperationalSpaceController(
                model, op_task, omega=task.omega, zeta=task.zeta, posture=q0,
                posture_omega=None if planar else 5.0, torque_limits=None,
                sampling_period=sampling_period,
                **({} if handling else dict(singularity_handling=None, joint_limits=None))))
            for port in ("X_WE_desired", "V_WE_desired", "A_WE_desired"):
                builder.Connect(source.GetOutputPort(port), osc.GetInputPort(port))
            forces.append((osc, iq.size, model))
            builder.ExportOutput(osc.GetOutputPort("task_error"), f"task_error_{i}")
        select = np.zeros((nx, nx))
        select[np.arange(nx), rows_x] = 1.0
        split = builder.AddNamedSystem("state per arm", MatrixGain(select))
        builder.ExportInput(split.get_input_port(), "estimated_state")
        offset = 0
        mux = builder.AddNamedSystem("tau per arm", Multiplexer([n for _, n, _ in forces]))
        for i, (osc, n, _) in enumerate(forces):
            part = builder.AddNamedSystem(f"state of arm {i}", MatrixGain(
                np.hstack([np.zeros((2 * n, offset)), np.eye(2 * n), np.zeros((2 * n, nx - offset - 2 * n))])))
            builder.Connect(split.get_output_port(), part.get_input_port())
            builder.Connect(part.get_output_port(), osc.GetInputPort("estimated_state"))
            builder.Connect(osc.GetOutputPort("generalized_force"), mux.get_input_port(i))
            offset += 2 * n
        back = np.zeros((nv, nv))
        back[rows_tau, np.arange(nv)] = 1.0
        order = builder.AddNamedSystem("tau in plant order", MatrixGain(back))
        builder.Connect(mux.get_output_port(), order.get_input_port())
        builder.ExportOutput(order.get_output_port(), "generalized_force")
        return builder.Build()

    return factory, None
