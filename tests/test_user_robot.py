# Tests of loading a user's own arm: a vendor-style URDF (no transmissions, unresolvable meshes) and SDF.
"""Tests of :mod:`drake_manip.robots.user_robot`.

Expected values: forward kinematics of the vendor-style arm by a numpy
product of its Denavit-Hartenberg transforms, its gravity torques as the
numerical gradient of the potential sum m_i g z_i of the link centres of mass
placed by the same product, the effort limits written in the file, and the
point-mass two-link arm's M(q) and g(q) in closed form (7.53).
"""

import math
from pathlib import Path

import numpy as np
import pytest
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, MultibodyPlant
from pydrake.systems.framework import DiagramBuilder

from drake_manip.control.operational_space import OperationalSpaceDecoupling, operational_space_terms
from drake_manip.control.task_space import OperationalTask
from drake_manip.robots.user_robot import (
    add_user_robot,
    add_user_robot_to_builder,
    make_user_plant,
)

DATA = Path(__file__).parent / "data" / "vendor_arm"
URDF = DATA / "urdf" / "vendor_arm.urdf"
SDF = DATA / "sdf" / "two_link.sdf"
G0 = 9.81

# The file's DH table (d, a, alpha), link masses and centres of mass in the link (pre-rotation) frames.
DH = [(0.089159, 0.0, math.pi / 2), (0.0, -0.425, 0.0), (0.0, -0.39225, 0.0),
      (0.10915, 0.0, math.pi / 2), (0.09465, 0.0, -math.pi / 2), (0.0823, 0.0, 0.0)]
MASSES = [3.7, 8.393, 2.275, 1.219, 1.219, 0.1879]
COMS = [(0, -0.00193, 0.063549), (-0.2125, 0, 0.11336), (-0.24225, 0, 0.0265),
        (0, -0.01634, 0.10735), (0, 0.01634, 0.09285), (0, 0, 0.081141)]
JOINTS = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
          "wrist_2_joint", "wrist_3_joint"]
EFFORTS = [150.0, 150.0, 150.0, 28.0, 28.0, 28.0]


def _rz(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _fixed(d, a, alpha):
    c, s = math.cos(alpha), math.sin(alpha)
    return np.array([[1, 0, 0, a], [0, c, -s, 0], [0, s, c, d], [0, 0, 0, 1.0]])


def dh_frames(q):
    """World poses of the link frames L_1..L_6 (after each joint's rotation) and of tool0."""
    T = np.eye(4)
    frames = []
    for qi, row in zip(q, DH):
        T = T @ _rz(qi)
        frames.append(T.copy())
        T = T @ _fixed(*row)
    return frames, T


def dh_potential(q):
    frames, _ = dh_frames(q)
    return sum(m * G0 * (L @ np.array([*c, 1.0]))[2] for m, c, L in zip(MASSES, COMS, frames))


def test_vendor_urdf_cannot_be_controlled_as_it_is():
    plant = MultibodyPlant(0.0)
    Parser(plant).AddModels(str(URDF))
    plant.Finalize()
    assert plant.num_actuators() == 0  # no transmissions
    assert plant.num_positions() == 6 + 7  # a free-floating base
    builder = DiagramBuilder()
    with_geometry, _ = AddMultibodyPlantSceneGraph(builder, 0.0)
    with pytest.raises(Exception, match="ur_description"):
        Parser(with_geometry).AddModels(str(URDF))


def test_vendor_urdf_loads_for_control():
    plant, robot = make_user_plant(URDF)
    assert plant.num_positions() == plant.num_velocities() == 6
    assert plant.num_actuators() == 6
    assert robot.added_actuators == tuple(f"{j}_actuator" for j in JOINTS)
    assert robot.welded_base == "base_link"
    for joint, effort in zip(JOINTS, EFFORTS):
        actuator = plant.GetJointActuatorByName(f"{joint}_actuator", robot.instance)
        assert actuator.joint().name() == joint
        assert actuator.effort_limit() == effort
    np.testing.assert_array_equal(plant.MakeActuationMatrix(), np.eye(6))
    # A dynamics-only load drops every visual and collision (8 visuals, 8 collisions).
    assert len(robot.dropped_geometry) == 16
    assert all(line.endswith("dynamics-only load") for line in robot.dropped_geometry)


def test_kinematics_and_gravity_match_the_dh_model():
    plant, robot = make_user_plant(URDF)
    context = plant.CreateDefaultContext()
    tool = robot.frame(plant, "tool0")
    rng = np.random.default_rng(5)
    for q in rng.uniform(-math.pi, math.pi, size=(5, 6)):
        plant.SetPositions(context, q)
        _, T_tool = dh_frames(q)
        np.testing.assert_allclose(tool.CalcPoseInWorld(context).GetAsMatrix4(), T_tool, atol=1e-12)
        h = 1e-6
        grad = np.array([(dh_potential(q + h * e) - dh_potential(q - h * e)) / (2 * h)
                         for e in np.eye(6)])
        np.testing.assert_allclose(plant.CalcGravityGeneralizedForces(context), -grad, atol=1e-6)
    with pytest.raises(ValueError, match="frame 'flange' is not in robot 'vendor_arm'"):
        robot.frame(plant, "flange")


def test_readable_geometry_keeps_primitives_and_drops_what_drake_cannot_read():
    builder = DiagramBuilder()
    plant, scene_graph, robot = add_user_robot_to_builder(builder, URDF)
    reasons = "\n".join(robot.dropped_geometry)
    assert "unknown package 'ur_description'" in reasons
    assert "base_link/visual 'base_local': ../meshes/base.stl (Drake reads .obj, .gltf, .dae" in reasons
    assert "base_link/collision 'base_local': ../meshes/base.stl (Drake reads .obj, .vtk, .gltf" in reasons
    assert len(robot.dropped_geometry) == 15
    # Only the primitive collision cylinder of the base remains.
    assert scene_graph.model_inspector().num_geometries() == 1
    assert plant.num_actuators() == 6
    diagram = builder.Build()
    assert diagram.CreateDefaultContext() is not None


def test_control_model_with_scaled_masses():
    plant, _ = make_user_plant(URDF)
    heavy, _ = make_user_plant(URDF, mass_scale=1.2)
    c, ch = plant.CreateDefaultContext(), heavy.CreateDefaultContext()
    q = np.array([0.3, -1.0, 1.2, -0.4, 0.8, 0.1])
    plant.SetPositions(c, q)
    heavy.SetPositions(ch, q)
    np.testing.assert_allclose(heavy.CalcMassMatrix(ch), 1.2 * plant.CalcMassMatrix(c), rtol=1e-12,
                               atol=1e-15)
    np.testing.assert_allclose(heavy.CalcGravityGeneralizedForces(ch),
                               1.2 * plant.CalcGravityGeneralizedForces(c), rtol=1e-12, atol=1e-12)


def test_operational_space_control_of_the_user_robot():
    plant, robot = make_user_plant(URDF)
    task = OperationalTask.pose(frame="tool0")
    decoupling = OperationalSpaceDecoupling(plant, task, torque_limits=None)
    context = decoupling.CreateDefaultContext()
    x = np.array([0.3, -1.0, 1.2, -0.4, 0.8, 0.1, 0.2, -0.3, 0.5, 0.1, -0.2, 0.4])
    decoupling.get_input_port_estimated_state().FixValue(context, x)
    f_prime = np.array([0.5, -0.2, 0.1, 1.0, -2.0, 0.5])
    decoupling.get_input_port_commanded_acceleration().FixValue(context, f_prime)
    tau = decoupling.get_output_port_actuation().Eval(context)
    pc = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(pc, x)
    plant.get_actuation_input_port().FixValue(pc, tau)
    vdot = plant.EvalTimeDerivatives(pc).CopyToVector()[6:]
    terms = operational_space_terms(plant, pc, task)
    np.testing.assert_allclose(terms.J @ vdot + terms.Jdot_v, f_prime, atol=1e-9)


def test_gazebo_sdf_loads_with_the_two_link_dynamics():
    plant, robot = make_user_plant(SDF, geometry="readable")
    assert robot.welded_base == "base"
    assert robot.added_actuators == ()  # Drake's SDF parser made them from <effort>
    assert [plant.get_joint_actuator(i).effort_limit() for i in plant.GetJointActuatorIndices()] == [80.0, 40.0]
    assert len(robot.dropped_geometry) == 3
    assert all("unknown package 'gazebo_two_link'" in line for line in robot.dropped_geometry)
    context = plant.CreateDefaultContext()
    for q in ([0.3, 0.7], [-1.0, 2.0]):
        plant.SetPositions(context, q)
        c2 = math.cos(q[1])
        M = np.array([[2 + 1 * (2 + 2 * c2), 1 + c2], [1 + c2, 1.0]])
        g = G0 * np.array([3 * math.cos(q[0]) + math.cos(q[0] + q[1]), math.cos(q[0] + q[1])])
        np.testing.assert_allclose(plant.CalcMassMatrix(context), M, atol=1e-5)
        np.testing.assert_allclose(plant.CalcGravityGeneralizedForces(context), -g, atol=1e-9)


def test_bad_arguments(tmp_path):
    with pytest.raises(ValueError, match="path must be an existing URDF or SDF file"):
        make_user_plant(tmp_path / "missing.urdf")
    text_file = tmp_path / "arm.xml"
    text_file.write_text("<robot/>")
    with pytest.raises(ValueError, match="path must be a .urdf or .sdf file"):
        make_user_plant(text_file)
    with pytest.raises(ValueError, match="geometry must be one of"):
        make_user_plant(URDF, geometry="some")
    with pytest.raises(ValueError, match="mass_scale must be positive"):
        make_user_plant(URDF, mass_scale=0.0)
    plant = MultibodyPlant(0.0)
    plant.Finalize()
    with pytest.raises(ValueError, match="plant must not be finalized"):
        add_user_robot(plant, URDF)
    ball = tmp_path / "ball.urdf"
    ball.write_text(
        '<robot name="b"><link name="base"/><link name="l"><inertial><mass value="1"/>'
        '<inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>'
        '<joint name="j" type="planar"><parent link="base"/><child link="l"/><axis xyz="0 0 1"/></joint></robot>')
    with pytest.raises(ValueError, match="joint 'j' .* has 3 degrees of freedom"):
        make_user_plant(ball)
