# Tests of hybrid position/force control: selection, force servo, sensors, and the arm pressing on a sliding wall.
"""Tests for :mod:`drake_manip.control.hybrid_force`, :mod:`drake_manip.robots.force_sensing` and the wall scene.

Expected values come from the unified law written out by hand with
numpy (Lambda = (J M^-1 J^T)^-1 of the two-link closed forms of 7.53), from
statics (a 1-DOF arm pushing a wall with a known actuation), and from the
steady-state analysis of the rigid contact in the module docstring of
:mod:`drake_manip.control.hybrid_force` (7.40, 7.41 with the task inertia).
"""

import numpy as np
import pytest
from pydrake.geometry import AddCompliantHydroelasticProperties, AddRigidHydroelasticProperties, Box, Sphere
from pydrake.math import RigidTransform
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, ContactModel
from pydrake.multibody.tree import SpatialInertia, WeldJoint
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from drake_manip.figures import hybrid_force as fig
from drake_manip.robots.force_sensing import ContactForceSensor, WristForceSensor
from drake_manip.control.hybrid_force import (ForceServo, HybridForceMotionController, HybridTask,
                                      contact_task_force, steady_normal_force,
                                      steady_tangential_error)
from drake_manip.robots.models import add_model, make_plant
from drake_manip.robots.scenes import ContactParams, add_tool, add_wall, make_wall_scene
from drake_manip.design.two_link import two_link_terms
from plants import two_link_tip_jacobian as jacobian, two_link_tip_jacobian_dot

WALL_TASK = HybridTask.surface(normal=[1.0, 0.0, 0.0], tangents=[[0.0, 0.0, 1.0]])


def jacobian_dot_v(q, w):
    return two_link_tip_jacobian_dot(q, w) @ w


# ----------------------------------------------------------------------------- the selection
def test_surface_task_rows_and_selection_matrices():
    assert WALL_TASK.task.labels == ("z", "x")
    assert WALL_TASK.force_rows == (1,) and WALL_TASK.motion_rows == (0,)
    np.testing.assert_array_equal(WALL_TASK.Omega_bar, [[0.0, 0.0], [0.0, 1.0]])
    np.testing.assert_array_equal(WALL_TASK.Omega + WALL_TASK.Omega_bar, np.eye(2))
    np.testing.assert_array_equal(WALL_TASK.force_selection, [[0, 0, 0, 1, 0, 0]])
    tilted = HybridTask.surface(normal=[1.0, 0.0, 1.0], tangents=[[-1.0, 0.0, 1.0]])
    s = np.sqrt(0.5)
    np.testing.assert_allclose(tilted.task.selection, [[0, 0, 0, -s, 0, s], [0, 0, 0, s, 0, s]])
    assert tilted.force_labels == ("s1",)
    by_label = HybridTask(WALL_TASK.task, ("x",))
    assert by_label.force_rows == (1,)


def test_hybrid_task_rejects_bad_arguments():
    with pytest.raises(ValueError, match="normal and tangents must be mutually orthogonal"):
        HybridTask.surface(normal=[1, 0, 0], tangents=[[1, 0, 1]])
    with pytest.raises(ValueError, match="normal must be a non-zero 3-vector"):
        HybridTask.surface(normal=[0, 0, 0], tangents=[[0, 0, 1]])
    with pytest.raises(ValueError, match="leave at least one axis under motion control"):
        HybridTask(WALL_TASK.task, ("x", "z"))
    with pytest.raises(ValueError, match="force_axes must name axes of the task"):
        HybridTask(WALL_TASK.task, ("y",))
    with pytest.raises(ValueError, match="task must be an OperationalTask"):
        HybridTask("x", ("x",))


# ----------------------------------------------------------------------------- the force servo
def _servo_context(servo, measured, velocity, desired=None):
    context = servo.CreateDefaultContext()
    servo.get_input_port_measured_force().FixValue(context, measured)
    servo.get_input_port_V_WE().FixValue(context, velocity)
    if desired is not None:
        servo.get_input_port_desired_force().FixValue(context, desired)
    return context


def test_force_servo_law():
    # F_force = F_d - k_f (F_m - F_d) - k_i z - k_vf x'_n, F_m the x force of the wrench.
    servo = ForceServo(WALL_TASK, kf=0.5, ki=20.0, kvf=30.0, desired_force=10.0)
    W = np.array([0.1, -0.2, 0.3, 12.0, -4.0, 2.0])
    V = np.array([0.0, 0.5, 0.0, -0.02, 0.7, 0.3])
    context = _servo_context(servo, W, V)
    context.SetContinuousState([0.05])
    expected = 10.0 - 0.5 * (12.0 - 10.0) - 20.0 * 0.05 - 30.0 * (-0.02)
    np.testing.assert_allclose(servo.get_output_port_commanded_force().Eval(context), [expected])
    np.testing.assert_allclose(servo.EvalTimeDerivatives(context).CopyToVector(), [2.0])
    servo.get_input_port_desired_force().FixValue(context, [8.0])  # the input overrides the constant
    expected = 8.0 - 0.5 * (12.0 - 8.0) - 20.0 * 0.05 + 30.0 * 0.02
    np.testing.assert_allclose(servo.get_output_port_commanded_force().Eval(context), [expected])
    assert servo.ToAutoDiffXd() is not None


def test_force_servo_anti_windup_and_sampling():
    servo = ForceServo(WALL_TASK, kf=0.0, ki=10.0, desired_force=5.0, integral_limit=0.2)
    context = _servo_context(servo, np.zeros(6), np.zeros(6))
    context.SetContinuousState([-0.5])  # beyond the limit: clamped to -0.2, no further winding
    np.testing.assert_allclose(servo.get_output_port_commanded_force().Eval(context), [5.0 + 2.0])
    np.testing.assert_allclose(servo.EvalTimeDerivatives(context).CopyToVector(), [0.0])
    sampled = ForceServo(WALL_TASK, kf=0.5, ki=10.0, desired_force=5.0, sampling_period=0.01)
    context = _servo_context(sampled, np.array([0, 0, 0, 7.0, 0, 0]), np.zeros(6))
    simulator = Simulator(sampled, context)
    simulator.Initialize()  # first sample at initialization: z = 0, held F = 5 - 0.5 * 2
    np.testing.assert_allclose(sampled.get_output_port_commanded_force().Eval(context), [4.0])
    simulator.AdvanceTo(0.015)  # held from t = 0.01, after one integration z = 0.01 * 2 (at t = 0)
    np.testing.assert_allclose(sampled.get_output_port_commanded_force().Eval(context),
                               [5.0 - 1.0 - 10.0 * 0.02])


def test_force_servo_rejects_bad_arguments():
    with pytest.raises(ValueError, match="hybrid_task must be a HybridTask"):
        ForceServo(WALL_TASK.task)
    with pytest.raises(ValueError, match="kf must be non-negative"):
        ForceServo(WALL_TASK, kf=-1.0)
    with pytest.raises(ValueError, match="desired_force must be a number or 1 finite numbers"):
        ForceServo(WALL_TASK, desired_force=[1.0, 2.0])
    with pytest.raises(ValueError, match="integral_limit must be positive"):
        ForceServo(WALL_TASK, ki=1.0, integral_limit=0.0)


# ----------------------------------------------------------------------------- the unified law
def test_controller_torque_is_the_unified_law_by_hand():
    model, _ = make_plant("two_link_arm")
    ctrl = HybridForceMotionController(model, WALL_TASK, kp=100.0, kv=20.0, kf=0.5, kvf=40.0,
                                       desired_force=10.0, torque_limits=None)
    q, w = np.array([0.9, -1.4]), np.array([0.3, -0.5])
    context = ctrl.CreateDefaultContext()
    ctrl.get_input_port_estimated_state().FixValue(context, np.concatenate([q, w]))
    pd = np.array([1.45, 0.0, 0.40])
    ctrl.get_input_port_X_WE_desired().FixValue(context, np.concatenate([[1, 0, 0, 0], pd]))
    ctrl.get_input_port_V_WE_desired().FixValue(context, [0, 0, 0, 0.0, 0.0, -0.2])
    ctrl.get_input_port_A_WE_desired().FixValue(context, [0, 0, 0, 0.0, 0.0, 0.3])
    W = np.array([0.0, 0.0, 0.0, 11.0, 0.0, -3.0])
    ctrl.get_input_port_measured_force().FixValue(context, W)
    tau = ctrl.get_output_port_generalized_force().Eval(context)
    # By hand, task rows (z, x): J from the closed forms, Lambda = (J M^-1 J^T)^-1 (7.79).
    terms = two_link_terms(q, w)
    M, h = terms.M, terms.v + terms.g
    Jxz = jacobian(q)
    J = Jxz[[1, 0]]
    Jdv = jacobian_dot_v(q, w)[[1, 0]]
    Lambda = np.linalg.inv(J @ np.linalg.solve(M, J.T))
    p = np.array([np.cos(q[0]) + np.cos(q[0] + q[1]), np.sin(q[0]) + np.sin(q[0] + q[1])])
    v = Jxz @ w
    F_motion = 0.3 - 20.0 * (v[1] + 0.2) - 100.0 * (p[1] - pd[2])
    F_force = 10.0 - 0.5 * (11.0 - 10.0) - 40.0 * v[0]
    # F = Lambda (Omega F' - J' q') + Omega_bar F_force + J^-T h  (mu + p = J^-T h - Lambda J' q').
    F = Lambda @ (np.array([F_motion, 0.0]) - Jdv) + np.array([0.0, F_force]) + np.linalg.solve(J.T, h)
    np.testing.assert_allclose(tau, J.T @ F, rtol=1e-10)
    np.testing.assert_allclose(ctrl.get_output_port_commanded_force().Eval(context), [F_force])


def test_controller_holds_the_selections_as_blocks():
    """Fig 7.28: S = Omega on F' and S-bar = Omega_bar on F_force are blocks of the Diagram."""
    from drake_manip.control.hybrid_force import SELECTION_NAMES, selection_blocks

    model, _ = make_plant("two_link_arm")
    ctrl = HybridForceMotionController(model, WALL_TASK, kp=100.0, kv=20.0, torque_limits=None)
    S = ctrl.GetSubsystemByName("S (Omega)")
    S_bar = ctrl.GetSubsystemByName("S-bar (Omega-bar)")
    # Rows (z, x), x (the wall normal) force controlled: Omega = diag(1, 0), Omega_bar = 1 on x.
    np.testing.assert_array_equal(S.D(), [[1.0, 0.0], [0.0, 0.0]])
    np.testing.assert_array_equal(S_bar.D(), [[1.0]])
    assert SELECTION_NAMES == ("S (Omega)", "S-bar (Omega-bar)")
    with pytest.raises(ValueError, match="hybrid_task must be a HybridTask"):
        selection_blocks(WALL_TASK.task)


def test_steady_state_predictions_by_hand():
    # Frictionless, contact at the task point: g = (0, -1), F_m = F_d whatever k_f, no tangential error.
    Lambda = np.array([[1.9, -1.0], [-1.0, 2.1]])
    assert steady_normal_force(10.0, 0.5, Lambda, WALL_TASK, [0.0, -1.0]) == pytest.approx(10.0)
    # Friction mu F_m along the tangent: F_m = (1 + k_f) F_d / (1 + k_f + Lambda_nt mu / Lambda_tt).
    mu = 0.3
    expected = 1.5 * 10.0 / (1.5 + (-1.0) * mu / 1.9)
    F = steady_normal_force(10.0, 0.5, Lambda, WALL_TASK, [mu, -1.0])
    assert F == pytest.approx(expected, rel=1e-12)
    np.testing.assert_allclose(steady_tangential_error(F, Lambda, WALL_TASK, [mu, -1.0], 400.0),
                               [mu * F / (1.9 * 400.0)], rtol=1e-12)


def test_contact_task_force_is_the_jacobian_transpose_map():
    # On the square two-link task, Jbar^T = J^-T: a force at the task point maps to itself,
    # and at a point r off it along x it adds the moment r x f through J^-T J_w^T.
    model, _ = make_plant("two_link_arm")
    context = model.CreateDefaultContext()
    q = np.array([0.9, -1.4])
    model.SetPositions(context, q)
    p = model.GetFrameByName("end_effector").CalcPoseInWorld(context).translation()
    f = np.array([-10.0, 0.0, 3.0])
    np.testing.assert_allclose(contact_task_force(model, context, WALL_TASK.task, p, f), [3.0, -10.0],
                               rtol=1e-10)
    r = 0.01
    J = jacobian(q)[[1, 0]]
    # The world y-moment of f at p + r x about p is (r x) x f = -r f_z y; joint axes are -y.
    tau_moment = -(-r * f[2]) * np.ones(2)
    expected = np.array([3.0, -10.0]) + np.linalg.solve(J.T, tau_moment)
    np.testing.assert_allclose(contact_task_force(model, context, WALL_TASK.task, p + [r, 0, 0], f),
                               expected, rtol=1e-10)


# ----------------------------------------------------------------------------- the sensors
def _pusher(contact_model="point", push=5.0):
    """prismatic_1dof (horizontal, along +x) with a massless sphere pushing a wall at x = 0.3."""
    builder = DiagramBuilder()
    params = ContactParams(stiffness=2e4, dissipation=20.0, friction=0.5)
    plant, _ = AddMultibodyPlantSceneGraph(builder, time_step=1e-3)
    arm = add_model(plant, "prismatic_1dof")
    frame = arm.end_effector_frame(plant)
    if contact_model == "point":
        tool, wrist = add_tool(plant, frame, radius=0.02, contact=params)
        add_wall(plant, [0.3, 0.0, 0.0], [-1.0, 0.0, 0.0], contact=params)
        params.configure(plant)
    else:
        tool = plant.AddRigidBody("tool", arm.instance, SpatialInertia.Zero())
        wrist = plant.AddJoint(WeldJoint("wrist", frame, tool.body_frame(), RigidTransform()))
        soft = params.proximity_properties()
        AddCompliantHydroelasticProperties(0.01, 1e6, soft)
        plant.RegisterCollisionGeometry(tool, RigidTransform(), Sphere(0.02), "tool", soft)
        hard = params.proximity_properties()
        AddRigidHydroelasticProperties(hard)
        plant.RegisterCollisionGeometry(plant.world_body(), RigidTransform([0.35, 0.0, 0.0]),
                                        Box(0.1, 1.0, 1.0), "wall", hard)
        plant.set_contact_model(ContactModel.kHydroelastic)
    plant.Finalize()
    u = builder.AddSystem(ConstantVectorSource([push]))
    builder.Connect(u.get_output_port(), plant.get_actuation_input_port())
    wrist_sensor = builder.AddSystem(WristForceSensor(plant, wrist))
    contact_sensor = builder.AddSystem(ContactForceSensor(plant, tool))
    for sensor, port in ((wrist_sensor, plant.get_reaction_forces_output_port()),
                         (contact_sensor, plant.get_contact_results_output_port())):
        builder.Connect(port, sensor.get_input_port(0))
        builder.Connect(plant.get_body_poses_output_port(), sensor.get_input_port_body_poses())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant.SetPositions(plant.GetMyMutableContextFromRoot(context), [0.3 - 0.02 - 0.001])
    return diagram, context, wrist_sensor, contact_sensor


@pytest.mark.parametrize("contact_model", ["point", "hydroelastic"])
def test_sensors_read_the_static_push(contact_model):
    # At rest the wall holds the actuation: the robot pushes it with +5 N along x, no moment
    # about the sphere's centre (the force passes through it).
    diagram, context, wrist, contact = _pusher(contact_model)
    Simulator(diagram, context).AdvanceTo(1.0)
    for sensor in (wrist, contact):
        np.testing.assert_allclose(sensor.get_output_port_F_W().Eval(
            sensor.GetMyContextFromRoot(context)), [0, 0, 0, 5.0, 0, 0], atol=1e-5)
    # The sensor frame is the tool's, here aligned with the world.
    np.testing.assert_allclose(wrist.get_output_port_F_S().Eval(wrist.GetMyContextFromRoot(context)),
                               [0, 0, 0, 5.0, 0, 0], atol=1e-5)


def test_sensors_reject_bad_arguments():
    plant, _ = make_plant("two_link_arm", time_step=1e-3)
    with pytest.raises(ValueError, match="joint 'wrist' is not a joint of the plant"):
        WristForceSensor(plant, "wrist")
    with pytest.raises(ValueError, match="joint 'joint2' must be a weld joint"):
        WristForceSensor(plant, "joint2")
    with pytest.raises(ValueError, match="body 'tool' is not a body of the plant"):
        ContactForceSensor(plant, "tool")
    with pytest.raises(ValueError, match="ContactParams.friction must be non-negative"):
        ContactParams(friction=-0.1)
    with pytest.raises(ValueError, match="ContactParams.approximation must be one of"):
        ContactParams(approximation="rigid")


def test_wall_scene_geometry():
    builder = DiagramBuilder()
    scene = make_wall_scene(builder, wall_point=[1.5, 0.0, 0.0], wall_normal=[-1.0, 0.0, 0.0])
    plant = scene.plant
    assert plant.time_step() == scene.contact.time_step
    assert plant.get_contact_model() == ContactModel.kPoint
    assert scene.wrist.name() == "wrist" and scene.tool.default_mass() == 0.0
    inspector = scene.scene_graph.model_inspector()
    X_WG = inspector.GetPoseInFrame(scene.wall)
    # The face x = 1.5 faces the arm: the box centre is half a thickness behind it.
    np.testing.assert_allclose(X_WG.translation(), [1.55, 0.0, 0.0], atol=1e-12)


# ----------------------------------------------------------------------------- pressing while sliding
@pytest.fixture(scope="module")
def slides():
    q0 = fig.start_configuration()
    runs = {}
    for key, ki in (("P", 0.0), ("PI", fig.KI)):
        loop = fig.build(ki=ki)
        runs[key] = (loop, loop.simulate(fig.T_PRESS + fig.T_ACCEL + 1.2, positions=q0))
    return runs


def _steady(result):
    _, (t1, _) = fig.slide()
    t = result["wrist"].time
    return (t >= t1 + 6.0 / (fig.ZETA * fig.OMEGA)) & (t <= t1 + 0.8)


def test_pressing_while_sliding_holds_the_normal_force_within_2_percent(slides):
    loop, result = slides["PI"]
    window = _steady(result)
    assert window.sum() > 300
    Fm = result["wrist"]["fx"][window]
    assert np.max(np.abs(Fm - fig.DESIRED_FORCE)) < 0.02 * fig.DESIRED_FORCE
    # The tool slides (at the commanded speed) and stays on the wall (penetration F_m / k).
    speed = np.gradient(result["pose"]["z"][window], result["pose"].time[window])
    np.testing.assert_allclose(speed, fig.SPEED, atol=0.01 * abs(fig.SPEED))
    depth = result["pose"]["x"][window] - (fig.WALL_X - fig.TOOL_RADIUS)
    np.testing.assert_allclose(depth, fig.DESIRED_FORCE / fig.CONTACT.stiffness, rtol=0.05)
    # Tangential error bound: friction mu F_d, the servo's steady error Lambda_tt^-1 F_t / k'_p
    # (7.40, 7.41) at the configurations passed, plus the ramp lag k'_v / k'_p of its change.
    q = result["state"].values[window, :2]
    _, e_steady = fig.predictions(loop.info["model"], q, kp=fig.OMEGA**2, integral=True)
    e_t = result["pose"]["z"][window] - result["desired"]["z"][window]
    t = result["pose"].time[window]
    e_pred = e_steady - (2.0 * fig.ZETA / fig.OMEGA) * np.gradient(e_steady, t)
    bound = np.max(np.abs(e_steady))
    # By hand: mu F_d / (Lambda_zz k'_p) with Lambda from the closed forms; the tool's radius
    # (the friction's moment about the task point) is the small rest.
    Lambda_zz = [np.linalg.inv(J @ np.linalg.solve(two_link_terms(qi).M, J.T))[1, 1]
                 for qi in q for J in [jacobian(qi)]]
    by_hand = fig.FRICTION * fig.DESIRED_FORCE / (np.array(Lambda_zz) * fig.OMEGA**2)
    np.testing.assert_allclose(np.abs(e_steady), by_hand, rtol=0.03)
    np.testing.assert_allclose(e_t, e_pred, atol=0.01 * bound)
    # The wrist sensor reads what the contact results say (massless tool).
    np.testing.assert_allclose(result["wrist"].values[window], result["contact"].values[window],
                               atol=1e-3 * fig.DESIRED_FORCE)


def test_proportional_force_loop_offset_from_the_task_inertia_coupling(slides):
    loop, result = slides["P"]
    window = _steady(result)
    q = result["state"].values[window, :2]
    F_pred, _ = fig.predictions(loop.info["model"], q, integral=False)
    Fm = result["wrist"]["fx"][window]
    assert np.min(F_pred) > 1.05 * fig.DESIRED_FORCE  # the coupling matters here ...
    np.testing.assert_allclose(Fm, F_pred, rtol=2e-3)  # ... and is what the analysis says
