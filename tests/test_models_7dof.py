# Tests of the 7-DOF iiwa14 model: published inertial data and limits, kinematics, actuators, parameters.
"""Tests of the ``iiwa14`` model of :mod:`drake_manip.robots.models`.

Expected values: the KUKA LBR iiwa 14 R820 data as published in Drake's
``iiwa14_no_collision.urdf`` (masses, centres of mass, inertias, limits),
and the kinematics of a spherical-shoulder, spherical-wrist (S-R-S) arm:
shoulder at d_bs = 0.36 m, elbow after d_se = 0.42 m, wrist centre after
d_ew = 0.40 m, flange d_wf = 0.126 m beyond the wrist centre.
"""

import math

import numpy as np
import pytest
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant

from drake_manip.robots import models
from drake_manip.robots import IIWA14_JOINTS, Iiwa14Params, make_control_model, make_plant

# Link: (mass, centre of mass in the link frame, (ixx, iyy, izz)).
PUBLISHED = {
    "iiwa_link_0": (5.0, (-0.1, 0.0, 0.07), (0.05, 0.06, 0.03)),
    "iiwa_link_1": (5.76, (0.0, -0.03, 0.12), (0.033, 0.0333, 0.0123)),
    "iiwa_link_2": (6.35, (0.0003, 0.059, 0.042), (0.0305, 0.0304, 0.011)),
    "iiwa_link_3": (3.5, (0.0, 0.03, 0.13), (0.025, 0.0238, 0.0076)),
    "iiwa_link_4": (3.5, (0.0, 0.067, 0.034), (0.017, 0.0164, 0.006)),
    "iiwa_link_5": (3.5, (0.0001, 0.021, 0.076), (0.01, 0.0087, 0.00449)),
    "iiwa_link_6": (1.8, (0.0, 0.0006, 0.0004), (0.0049, 0.0047, 0.0036)),
    "iiwa_link_7": (1.2, (0.0, 0.0, 0.02), (0.001, 0.001, 0.001)),
}
EFFORT = [320, 320, 176, 176, 110, 40, 40]
VELOCITY_DEG = [85, 85, 100, 75, 130, 135, 135]
POSITION_DEG = [170, 120, 170, 120, 170, 120, 175]
D_BS, D_SE, D_EW, D_WF = 0.36, 0.42, 0.40, 0.126


def _ry(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rz(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def test_catalog_entry_and_file():
    assert "iiwa14" in models.model_names()
    path = models.model_path("iiwa14")
    assert path.name == "iiwa14.urdf" and "<mesh" not in path.read_text()
    assert "<collision" not in path.read_text()
    assert models.default_params("iiwa14") == Iiwa14Params()


def test_published_inertial_parameters():
    plant, model = make_plant("iiwa14")
    context = plant.CreateDefaultContext()
    for name, (mass, com, moments) in PUBLISHED.items():
        body = plant.GetBodyByName(name, model.instance)
        assert body.default_mass() == mass
        M = body.CalcSpatialInertiaInBodyFrame(context)
        np.testing.assert_allclose(M.get_com(), com, atol=1e-15)
        I_com = M.Shift(M.get_com()).CalcRotationalInertia().CopyToFullMatrix3()
        np.testing.assert_allclose(np.diag(I_com), moments, atol=1e-15)
        np.testing.assert_allclose(I_com - np.diag(np.diag(I_com)), 0.0, atol=1e-15)
    assert math.isclose(plant.CalcTotalMass(context), 30.61, rel_tol=1e-14)


def test_published_limits_and_actuators():
    plant, model = make_plant("iiwa14")
    assert plant.num_positions() == plant.num_velocities() == plant.num_actuators() == 7
    np.testing.assert_array_equal(plant.MakeActuationMatrix(), np.eye(7))
    for i, joint_name in enumerate(IIWA14_JOINTS):
        joint = plant.GetJointByName(joint_name, model.instance)
        actuator = plant.GetJointActuatorByName(f"{joint_name}_actuator", model.instance)
        assert actuator.joint().index() == joint.index()
        assert actuator.effort_limit() == EFFORT[i]
        np.testing.assert_allclose(joint.velocity_upper_limits(), math.radians(VELOCITY_DEG[i]),
                                   rtol=1e-12)
        np.testing.assert_allclose(joint.position_upper_limits(), math.radians(POSITION_DEG[i]),
                                   rtol=1e-10)
        np.testing.assert_allclose(joint.position_lower_limits(), -math.radians(POSITION_DEG[i]),
                                   rtol=1e-10)
        np.testing.assert_array_equal(joint.default_damping_vector(), [0.5])


def test_srs_kinematics():
    plant, model = make_plant("iiwa14")
    context = plant.CreateDefaultContext()
    ee = model.end_effector_frame(plant)
    wrist = plant.GetFrameByName("iiwa_link_6", model.instance)
    np.testing.assert_allclose(ee.CalcPoseInWorld(context).translation(),
                               [0, 0, D_BS + D_SE + D_EW + D_WF], atol=1e-14)
    rng = np.random.default_rng(14)
    for q in rng.uniform(-2.0, 2.0, size=(6, 7)):
        plant.SetPositions(context, q)
        # Axes z, y, z, -y: the wrist centre depends on q1..q4 only.
        shoulder = np.array([0.0, 0.0, D_BS])
        R2 = _rz(q[0]) @ _ry(q[1])
        w = shoulder + R2 @ (np.array([0, 0, D_SE]) + _rz(q[2]) @ _ry(-q[3]) @ [0, 0, D_EW])
        np.testing.assert_allclose(wrist.CalcPoseInWorld(context).translation(), w, atol=1e-12)
        X = ee.CalcPoseInWorld(context)
        np.testing.assert_allclose(X.translation() - w, D_WF * X.rotation().matrix()[:, 2],
                                   atol=1e-12)


def test_raw_file_holds_the_defaults():
    raw = MultibodyPlant(0.0)
    Parser(raw).AddModels(str(models.model_path("iiwa14")))
    raw.Finalize()
    plant, _ = make_plant("iiwa14")
    q = np.array([0.3, -0.5, 0.8, -1.1, 0.2, 0.9, -0.4])
    c_raw, c = raw.CreateDefaultContext(), plant.CreateDefaultContext()
    raw.SetPositions(c_raw, q)
    plant.SetPositions(c, q)
    np.testing.assert_allclose(raw.CalcMassMatrix(c_raw), plant.CalcMassMatrix(c), atol=1e-14)
    np.testing.assert_allclose(raw.CalcGravityGeneralizedForces(c_raw),
                               plant.CalcGravityGeneralizedForces(c), atol=1e-12)


def test_parameters_and_control_model():
    plant, model = make_plant("iiwa14", effort_limit=100.0, damping=(0.0,) * 7,
                              rotor_inertia=1e-4, gear_ratio=160.0)
    for joint_name in IIWA14_JOINTS:
        assert plant.GetJointActuatorByName(f"{joint_name}_actuator").effort_limit() == 100.0
        assert plant.GetJointByName(joint_name).default_damping_vector()[0] == 0.0
    base, _ = make_plant("iiwa14")
    c, cb = plant.CreateDefaultContext(), base.CreateDefaultContext()
    # Reflected rotor inertia eta^2 I_m = 2.56 kg m^2 on the diagonal (7.50).
    np.testing.assert_allclose(plant.CalcMassMatrix(c) - base.CalcMassMatrix(cb),
                               2.56 * np.eye(7), atol=1e-12)
    heavy, estimate = make_control_model("iiwa14", mass_scale=1.1, include_damping=False)
    ch = heavy.CreateDefaultContext()
    np.testing.assert_allclose(heavy.CalcMassMatrix(ch), 1.1 * base.CalcMassMatrix(cb), rtol=1e-12)
    assert estimate.params.damping == (0.0,) * 7
    with pytest.raises(ValueError, match=r"Iiwa14Params.effort_limit must be a scalar or have length 7"):
        Iiwa14Params(effort_limit=(1.0, 2.0))
    with pytest.raises(ValueError, match=r"Iiwa14Params.damping must be non-negative"):
        Iiwa14Params(damping=-1.0)


def test_frame_pose_is_the_end_effector_at_the_given_positions():
    from drake_manip.robots import frame_pose

    plant, _ = make_plant("iiwa14")
    np.testing.assert_allclose(frame_pose(plant, np.zeros(7)).translation(),
                               [0, 0, D_BS + D_SE + D_EW + D_WF], atol=1e-14)
    q = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0])  # only the wrist pitch (about y) moves
    X = frame_pose(plant, q)
    wrist = np.array([0.0, 0.0, D_BS + D_SE + D_EW])
    np.testing.assert_allclose(X.translation(), wrist + D_WF * _ry(0.5) @ [0, 0, 1], atol=1e-12)
    with pytest.raises(ValueError, match="nope"):
        frame_pose(plant, np.zeros(7), frame="nope")
