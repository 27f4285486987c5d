# Tests of the orientation error: rotation vector of R_WE R_WD^T at and across 180 degrees, q and -q.
"""Tests of :mod:`drake_manip.control.orientation`.

Expected values: the rotation vector phi k of a rotation by phi about a unit
axis k (|phi| < pi), the log map of SO(3) computed with numpy from the trace
and the skew part of the matrix, and the rate d e / dt = w of a rotation at
constant angular velocity w.
"""

import math

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd, InitializeAutoDiff
from pydrake.common.eigen_geometry import AngleAxis, Quaternion
from pydrake.math import RollPitchYaw, RotationMatrix

from drake_manip.control.orientation import (
    orientation_error,
    quaternion_error,
    relative_rotation_vector,
    rotation_vector_from_quaternion,
)
from drake_manip.control.task_space import OperationalTask, TaskFrame, pose_error

RNG = np.random.default_rng(223)
R_D = RotationMatrix(RollPitchYaw(0.3, -0.7, 1.9))


def rotation(axis, angle):
    axis = np.asarray(axis, dtype=float)
    return RotationMatrix(AngleAxis(angle, axis / np.linalg.norm(axis)))


def numpy_log(R):
    """theta k of a rotation matrix with theta < pi, from its trace and skew part."""
    theta = math.acos(np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0))
    if theta < 1e-12:
        return np.zeros(3)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return theta * w / (2.0 * math.sin(theta))


@pytest.mark.parametrize("degrees", [0.0, 1e-6, 1.0, 45.0, 90.0, 135.0, 179.0, 179.9,
                                     -179.9, -90.0, -1e-4])
def test_error_is_the_rotation_vector_of_the_offset(degrees):
    k = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    phi = math.radians(degrees)
    R = rotation(k, phi) @ R_D  # E is R_D rotated by phi about the world axis k
    np.testing.assert_allclose(orientation_error(R_D, R), phi * k, atol=1e-9)
    np.testing.assert_allclose(quaternion_error(R_D.ToQuaternion(), R.ToQuaternion()), phi * k,
                               atol=1e-9)


def test_random_rotations_match_the_numpy_log_map():
    for _ in range(50):
        q = RNG.normal(size=4)
        R = RotationMatrix(Quaternion(q / np.linalg.norm(q)))
        Rd = RotationMatrix(RollPitchYaw(*RNG.uniform(-3, 3, 3)))
        expected = numpy_log(R.matrix() @ Rd.matrix().T)
        np.testing.assert_allclose(orientation_error(Rd, R), expected, atol=1e-9)


def test_both_quaternion_hemispheres_give_the_same_error():
    for _ in range(20):
        qd = RNG.normal(size=4)
        qd /= np.linalg.norm(qd)
        qe = RNG.normal(size=4)
        qe /= np.linalg.norm(qe)
        e = quaternion_error(qd, qe)
        for a, b in ((-qd, qe), (qd, -qe), (-qd, -qe)):
            np.testing.assert_allclose(quaternion_error(a, b), e, atol=1e-12)
        np.testing.assert_allclose(
            orientation_error(RotationMatrix(Quaternion(qd)), RotationMatrix(Quaternion(qe))),
            e, atol=1e-9)
        # Pose vectors carry quaternions of either sign, too.
        x, xd = np.concatenate([qe, [0.1, 0.2, 0.3]]), np.concatenate([qd, [0.0, 0.0, 0.0]])
        np.testing.assert_allclose(pose_error(x, xd)[:3], e, atol=1e-12)
        np.testing.assert_allclose(pose_error(np.concatenate([-qe, x[4:]]), xd)[:3], e, atol=1e-12)
        np.testing.assert_allclose(pose_error(x, xd)[3:], [0.1, 0.2, 0.3])


def test_continuous_while_the_orientations_pass_through_180_degrees():
    # End effector and goal both turn about z through 180 degrees, 0.1 rad apart: the error
    # stays 0.1 about z (a difference of yaw angles would jump by 2 pi at 180 degrees).
    for degrees in np.linspace(170.0, 190.0, 41):
        theta = math.radians(degrees)
        R = RotationMatrix.MakeZRotation(theta)
        Rd = RotationMatrix.MakeZRotation(theta - 0.1)
        np.testing.assert_allclose(orientation_error(Rd, R), [0.0, 0.0, 0.1], atol=1e-12)
        np.testing.assert_allclose(
            quaternion_error(Rd.ToQuaternion(), R.ToQuaternion()), [0.0, 0.0, 0.1], atol=1e-12)
        yaw = RollPitchYaw(R).yaw_angle() - RollPitchYaw(Rd).yaw_angle()
        if 180.0 < degrees < 180.0 + math.degrees(0.1):
            assert abs(yaw + 2 * math.pi - 0.1) < 1e-9  # the wrap the rotation vector avoids


def test_at_and_across_a_relative_rotation_of_180_degrees():
    k = np.array([1.0, 2.0, -2.0]) / 3.0
    # Exactly 180 degrees: one of the two shortest rotations, magnitude pi along +-k.
    e = orientation_error(R_D, rotation(k, math.pi) @ R_D)
    assert math.isclose(np.linalg.norm(e), math.pi, rel_tol=1e-12)
    assert math.isclose(abs(e @ k), math.pi, rel_tol=1e-9)
    # Across it the error is the shorter way round: its magnitude, the angle between the two
    # orientations, is continuous and never exceeds pi.
    magnitudes = []
    for degrees in np.linspace(175.0, 185.0, 101):
        phi = math.radians(degrees)
        e = orientation_error(R_D, rotation(k, phi) @ R_D)
        expected = phi * k if phi <= math.pi else (phi - 2 * math.pi) * k
        if abs(degrees - 180.0) > 1e-9:
            np.testing.assert_allclose(e, expected, atol=1e-9)
        magnitudes.append(np.linalg.norm(e))
    assert max(magnitudes) <= math.pi + 1e-12
    assert np.max(np.abs(np.diff(magnitudes))) < math.radians(0.1) + 1e-9


def skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def test_rate_is_the_angular_velocity_error():
    # d e / dt = J_l(e)^-1 w for R_WE turning at w (world), J_l the left Jacobian of SO(3):
    # J_l^-1(e) = I - [e]/2 + (1/th^2 - (1 + cos th) / (2 th sin th)) [e]^2; = w at e = 0.
    w = np.array([0.4, -1.1, 0.7])
    h = 1e-6
    for offset in (0.0, 0.5, 2.5):
        R0 = rotation([0.0, 1.0, 1.0], offset) @ R_D
        rate = (orientation_error(R_D, rotation(w, np.linalg.norm(w) * h) @ R0)
                - orientation_error(R_D, rotation(w, -np.linalg.norm(w) * h) @ R0)) / (2 * h)
        e = orientation_error(R_D, R0)
        th = np.linalg.norm(e)
        Jinv = np.eye(3)
        if th > 0.0:
            Jinv = (np.eye(3) - 0.5 * skew(e)
                    + (1 / th**2 - (1 + math.cos(th)) / (2 * th * math.sin(th))) * skew(e) @ skew(e))
        np.testing.assert_allclose(rate, Jinv @ w, atol=1e-7)


def test_autodiff_derivative_at_zero_error():
    # e = 2 v / w near the identity: d e / d v = 2 I, d e / d w = 0.
    q = InitializeAutoDiff(np.array([1.0, 0.0, 0.0, 0.0])).ravel()
    e = rotation_vector_from_quaternion(q[0], q[1:])
    grad = np.array([ei.derivatives() for ei in e])
    np.testing.assert_allclose(grad[:, 1:], 2.0 * np.eye(3), atol=1e-14)
    np.testing.assert_allclose(grad[:, 0], 0.0, atol=1e-14)
    # Away from the identity the AutoDiffXd value equals the float one.
    qa = np.array([0.6, 0.48, 0.0, 0.64])
    qd = np.array([1.0, 0.0, 0.0, 0.0])
    ad = relative_rotation_vector(InitializeAutoDiff(qa).ravel(), qd)
    np.testing.assert_allclose([x.value() for x in ad], relative_rotation_vector(qa, qd),
                               rtol=1e-14)
    R_ad = RotationMatrix(Quaternion(qa)).matrix().astype(object) * AutoDiffXd(1.0)
    np.testing.assert_allclose([x.value() for x in orientation_error(np.eye(3), R_ad)],
                               relative_rotation_vector(qa, qd), rtol=1e-12)


def test_task_frame_errors_use_the_same_orientation_error():
    from drake_manip.robots.models import make_plant

    plant, _ = make_plant("iiwa14")
    task = OperationalTask.pose()
    frame = TaskFrame(plant, task)
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, [0.3, 0.5, -0.2, -1.1, 0.4, 0.9, 2.9])
    X = frame.frame.CalcPoseInWorld(context)
    goal_R = rotation([0.0, 0.0, 1.0], 3.0) @ X.rotation()
    goal = np.concatenate([-goal_R.ToQuaternion().wxyz(), [0.4, 0.1, 0.5]])
    e6 = frame.spatial_error(X, goal)
    np.testing.assert_allclose(e6[:3], orientation_error(goal_R, X.rotation()), atol=1e-9)
    np.testing.assert_allclose(e6[:3], [0.0, 0.0, -3.0], atol=1e-9)
    np.testing.assert_allclose(e6[3:], X.translation() - [0.4, 0.1, 0.5], atol=1e-12)
