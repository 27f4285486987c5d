# Tests of task definitions, task kinematics, the task-space servo (7.85) and task trajectories.
"""Tests of :mod:`drake_manip.control.task_space` and :mod:`drake_manip.loops.task_trajectories`.

Expected values: the two-link arm's forward kinematics and Jacobian in closed
form, the servo law written out by hand, and the derivatives of the
trajectories (a circle's speed and radius, a straight line's direction).
"""

import math

import numpy as np
import pytest
from pydrake.math import RotationMatrix
from pydrake.trajectories import PiecewiseQuaternionSlerp

from drake_manip.robots.models import make_plant
from drake_manip.control.task_space import (
    AXIS_NAMES,
    OperationalTask,
    TaskKinematics,
    TaskSpaceServo,
    pose_from_vector,
    pose_vector,
)
from drake_manip.loops.task_trajectories import TaskTrajectorySource, circle, straight_line


def test_task_axes_and_selection():
    assert OperationalTask().labels == ("x", "y", "z")
    np.testing.assert_array_equal(OperationalTask.position().selection, np.eye(6)[3:])
    np.testing.assert_array_equal(OperationalTask.pose().selection, np.eye(6))
    assert OperationalTask.pose().labels == AXIS_NAMES
    task = OperationalTask(axes=("z", "rx"))
    np.testing.assert_array_equal(task.selection, np.eye(6)[[5, 0]])
    assert task.num_axes == 2 and task.has_orientation
    assert not OperationalTask.position().has_orientation
    n = np.array([0.0, 0.0, 0.0, 0.6, 0.0, 0.8])
    tilted = OperationalTask(axes=[n])
    np.testing.assert_array_equal(tilted.selection, [n])
    assert tilted.labels == ("s0",)
    assert OperationalTask(axes=("x", "z")) == OperationalTask(axes=["x", "z"])


def test_bad_tasks():
    with pytest.raises(ValueError, match="axes must be distinct names"):
        OperationalTask(axes=("x", "x"))
    with pytest.raises(ValueError, match="axes must be distinct names"):
        OperationalTask(axes=("q",))
    with pytest.raises(ValueError, match="axes must be one of"):
        OperationalTask(axes="xyz")
    with pytest.raises(ValueError, match="orthonormal rows"):
        OperationalTask(axes=[[1.0, 1.0, 0.0, 0.0, 0.0, 0.0]])
    with pytest.raises(ValueError, match="point must be 3 finite numbers"):
        OperationalTask(point=(0.0, 1.0))
    plant, _ = make_plant("two_link_arm")
    with pytest.raises(ValueError, match="task.frame 'tool0' is not a frame of the plant"):
        TaskKinematics(plant, OperationalTask(frame="tool0"))
    with pytest.raises(ValueError, match="model_instance 'arm' is not in the plant"):
        TaskKinematics(plant, OperationalTask(model_instance="arm"))


def test_pose_vectors_round_trip():
    X = pose_from_vector([0.5, 0.5, -0.5, 0.5, 0.1, 0.2, 0.3])
    x = pose_vector(X)
    assert x[0] >= 0.0
    np.testing.assert_allclose(pose_from_vector(x).GetAsMatrix4(), X.GetAsMatrix4(), atol=1e-15)
    with pytest.raises(ValueError, match="a pose vector has 7 entries"):
        pose_from_vector([1.0, 0.0, 0.0])


def test_task_kinematics_of_the_two_link_arm():
    plant, _ = make_plant("two_link_arm")
    task = OperationalTask(axes=("x", "z"), point=(0.1, 0.0, 0.0))
    kin = TaskKinematics(plant, task)
    context = kin.CreateDefaultContext()
    q, w = np.array([0.4, 0.9]), np.array([-0.7, 1.3])
    kin.get_input_port_estimated_state().FixValue(context, np.concatenate([q, w]))
    q12 = q.sum()
    # The point is 0.1 m beyond the end effector along link 2: the arm is 2.1 m long.
    p = [math.cos(q[0]) + 1.1 * math.cos(q12), 0.0, math.sin(q[0]) + 1.1 * math.sin(q12)]
    x = kin.get_output_port_X_WE().Eval(context)
    np.testing.assert_allclose(x[4:], p, atol=1e-12)
    J = np.array([[-math.sin(q[0]) - 1.1 * math.sin(q12), -1.1 * math.sin(q12)],
                  [math.cos(q[0]) + 1.1 * math.cos(q12), 1.1 * math.cos(q12)]])
    V = kin.get_output_port_V_WE().Eval(context)
    np.testing.assert_allclose(V[[3, 5]], J @ w, atol=1e-12)
    # The vertical arm turns about world -y.
    np.testing.assert_allclose(V[:3], [0.0, -w.sum(), 0.0], atol=1e-12)


def test_servo_law():
    task = OperationalTask(axes=("rz", "x", "y"))
    servo = TaskSpaceServo(task, kp=[4.0, 9.0, 16.0], kv=[1.0, 2.0, 3.0])
    context = servo.CreateDefaultContext()
    theta = 0.3
    X = np.concatenate([RotationMatrix.MakeZRotation(theta).ToQuaternion().wxyz(), [1.0, 2.0, 3.0]])
    Xd = np.array([1.0, 0.0, 0.0, 0.0, 0.5, 2.5, -1.0])
    V = np.array([0.0, 0.0, 0.7, 0.1, -0.2, 0.3])
    Vd = np.array([0.0, 0.0, 0.2, 0.0, 0.1, 0.0])
    Ad = np.array([0.0, 0.0, 0.5, 1.0, 2.0, 3.0])
    for port, value in zip(("X_WE", "V_WE", "X_WE_desired", "V_WE_desired", "A_WE_desired"),
                           (X, V, Xd, Vd, Ad)):
        servo.GetInputPort(port).FixValue(context, value)
    e = np.array([theta, 0.5, -0.5])
    edot = np.array([0.5, 0.1, -0.3])
    expected = Ad[[2, 3, 4]] - np.array([1.0, 2.0, 3.0]) * edot - np.array([4.0, 9.0, 16.0]) * e
    np.testing.assert_allclose(servo.get_output_port_commanded_acceleration().Eval(context),
                               expected, atol=1e-12)
    assert servo.ToAutoDiffXd() is not None


def test_straight_line_and_circle():
    line = straight_line(0.5, 2.0, [0.0, 0.0, 1.0], [0.3, -0.4, 1.0])
    for t in np.linspace(0.5, 2.0, 7):
        p = line.value(t).ravel()
        d = p - [0.0, 0.0, 1.0]
        np.testing.assert_allclose(np.cross(d, [0.3, -0.4, 0.0]), 0.0, atol=1e-12)
    np.testing.assert_allclose(line.derivative(1).value(0.5).ravel(), 0.0, atol=1e-12)
    np.testing.assert_allclose(line.derivative(1).value(2.0).ravel(), 0.0, atol=1e-12)
    path = circle([0.5, 0.0, 0.6], 0.1, period=1.0, duration=2.0, axes=((0, 1, 0), (0, 0, 1)),
                  ramp_time=0.5)
    for t in np.linspace(0.0, 2.0, 41):
        p = path.value(t).ravel()
        assert abs(np.linalg.norm(p - [0.5, 0.0, 0.6]) - 0.1) < 1e-6
        assert abs(p[0] - 0.5) < 1e-12
    speed = np.linalg.norm(path.derivative(1).value(1.5).ravel())
    assert abs(speed - 2 * math.pi * 0.1) < 1e-4
    np.testing.assert_allclose(path.derivative(1).value(0.0).ravel(), 0.0, atol=1e-12)
    with pytest.raises(ValueError, match="axes must be two orthonormal vectors"):
        circle([0, 0, 0], 0.1, period=1.0, duration=1.0, axes=((1, 0, 0), (1, 0, 0)))
    with pytest.raises(ValueError, match="radius must be positive"):
        circle([0, 0, 0], -0.1, period=1.0, duration=1.0)


def test_trajectory_source_ports():
    line = straight_line(0.0, 1.0, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0])
    R0, R1 = RotationMatrix(), RotationMatrix.MakeZRotation(1.0)
    slerp = PiecewiseQuaternionSlerp([0.0, 1.0], [R0, R1])
    source = TaskTrajectorySource(line, slerp)
    context = source.CreateDefaultContext()
    context.SetTime(0.5)
    x = source.get_output_port_X_WE_desired().Eval(context)
    np.testing.assert_allclose(x[4:], [0.5, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(x[:4], RotationMatrix.MakeZRotation(0.5).ToQuaternion().wxyz(),
                               atol=1e-12)
    V = source.get_output_port_V_WE_desired().Eval(context)
    np.testing.assert_allclose(V, [0.0, 0.0, 1.0, 1.875, 0.0, 0.0], atol=1e-12)
    A = source.get_output_port_A_WE_desired().Eval(context)
    np.testing.assert_allclose(A, 0.0, atol=1e-12)  # quintic's inflection, constant slerp rate
    context.SetTime(3.0)  # after the end: hold, at rest
    np.testing.assert_allclose(source.get_output_port_X_WE_desired().Eval(context)[4:], [1, 0, 0])
    np.testing.assert_allclose(source.get_output_port_V_WE_desired().Eval(context), 0.0)
    held = TaskTrajectorySource([0.1, 0.2, 0.3], R1)
    c = held.CreateDefaultContext()
    np.testing.assert_allclose(held.get_output_port_X_WE_desired().Eval(c),
                               np.concatenate([R1.ToQuaternion().wxyz(), [0.1, 0.2, 0.3]]))
    assert source.ToAutoDiffXd() is not None
    with pytest.raises(ValueError, match="position must be a 3-row PiecewisePolynomial"):
        TaskTrajectorySource([0.0, 1.0])


def test_constant_orientation_source_is_drakes_cpp_blocks():
    # p_d, p'_d, p''_d of the circle's spline, held (zero rates) before and after its span, with the
    # constant quaternion on its w >= 0 hemisphere; no Python system inside.
    path = circle([0.5, 0.0, 0.6], 0.1, period=1.0, duration=2.0, t0=0.5, ramp_time=0.5)
    R = RotationMatrix.MakeXRotation(3.0)
    source = TaskTrajectorySource(path, R)
    leaves = source.GetSystems()
    assert leaves and all(type(s).__module__.startswith("pydrake") for s in leaves)
    q = R.ToQuaternion().wxyz()
    q = q if q[0] >= 0 else -q
    context = source.CreateDefaultContext()
    for t in np.linspace(0.0, 3.0, 31):
        context.SetTime(t)
        inside = 0.5 <= t <= 2.5
        rate = path.derivative(1).value(t).ravel() if inside else np.zeros(3)
        accel = path.derivative(2).value(t).ravel() if inside else np.zeros(3)
        np.testing.assert_allclose(source.get_output_port_X_WE_desired().Eval(context),
                                   np.concatenate([q, path.value(t).ravel()]), atol=1e-15)
        np.testing.assert_allclose(source.get_output_port_V_WE_desired().Eval(context),
                                   np.concatenate([np.zeros(3), rate]), atol=1e-15)
        np.testing.assert_allclose(source.get_output_port_A_WE_desired().Eval(context),
                                   np.concatenate([np.zeros(3), accel]), atol=1e-15)
        np.testing.assert_allclose(source.pose(t), np.concatenate([q, path.value(t).ravel()]),
                                   atol=1e-15)
    ad = source.ToAutoDiffXd()
    c = ad.CreateDefaultContext()
    c.SetTime(1.2)
    np.testing.assert_allclose([v.value() for v in ad.get_output_port_A_WE_desired().Eval(c)],
                               np.concatenate([np.zeros(3), path.derivative(2).value(1.2).ravel()]),
                               atol=1e-15)


def test_zero_desired_quaternion_is_reported():
    from drake_manip.control.task_space import TaskFrame

    plant, _ = make_plant("iiwa14")
    frame = TaskFrame(plant, OperationalTask.pose())
    X = frame.frame.CalcPoseInWorld(plant.CreateDefaultContext())
    with pytest.raises(RuntimeError, match="X_WE_desired must start with a nonzero quaternion"):
        frame.spatial_error(X, np.zeros(7))


def test_sampled_servo_takes_its_first_sample_at_initialization():
    from pydrake.systems.analysis import Simulator

    task = OperationalTask(axes=("x", "y"))
    servo = TaskSpaceServo(task, kp=[4.0, 9.0], kv=[1.0, 2.0], sampling_period=0.01)
    context = servo.CreateDefaultContext()
    X = np.array([1.0, 0.0, 0.0, 0.0, 1.0, 2.0, 3.0])
    Xd = np.array([1.0, 0.0, 0.0, 0.0, 0.5, 2.5, 3.0])
    V = np.array([0.0, 0.0, 0.0, 0.1, -0.2, 0.0])
    for port, value in zip(("X_WE", "V_WE", "X_WE_desired"), (X, V, Xd)):
        servo.GetInputPort(port).FixValue(context, value)
    # F' = -k'_v x' - k'_p e (7.85), e = (0.5, -0.5), x' = (0.1, -0.2), held from t = 0.
    expected = -np.array([1.0, 2.0]) * [0.1, -0.2] - np.array([4.0, 9.0]) * [0.5, -0.5]
    Simulator(servo, context).Initialize()
    np.testing.assert_allclose(servo.get_output_port_commanded_acceleration().Eval(context),
                               expected, atol=1e-15)
