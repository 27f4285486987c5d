# Tests of cooperative manipulation: object dynamics, grasp matrix, the augmented object law and two arms moving a bar.
"""Tests for :mod:`drake_manip.control.cooperative` and the two-arm scene of Fig 7.20.

Independent answers: Drake's inverse dynamics of a free body (the object's
Newton-Euler terms); Drake's SpatialInertia of a box; the closed chain's
constrained dynamics solved by hand with numpy (KKT system of the two-arm
tree's M, h and the grasp's constraint Jacobian from Drake), which gives the
object's acceleration and the grasp force the controller's torques produce;
and the closed form e(t) = e0 (1 + omega t) exp(-omega t) of
e'' + 2 omega e' + omega^2 e = 0 (7.14 at zeta = 1) per axis.
"""

import re

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable, MultibodyForces, SpatialInertia, WeldJoint

from drake_manip.control.cooperative import (CooperatingArm, CooperativeController, GraspedObject,
                                     augmented_object_terms, distribute_wrench, grasp_matrix,
                                     grasping_positions, object_dynamics)
from drake_manip.figures import cooperative_manipulation as fig
from drake_manip.robots.models import make_plant
from drake_manip.robots.scenes import add_arm, make_arm_control_model
from drake_manip.control.task_space import pose_vector

RNG = np.random.default_rng(20)


@pytest.fixture(scope="module")
def arms_and_positions():
    return fig.setup()


# ----------------------------------------------------------------------------- the object
def test_object_dynamics_is_drake_free_body_inverse_dynamics():
    obj = GraspedObject(1.7, [[0.05, 0.004, -0.002], [0.004, 0.03, 0.001], [-0.002, 0.001, 0.04]],
                        com=(0.03, -0.05, 0.02))
    plant = MultibodyPlant(0.0)
    body = plant.AddRigidBody("object", obj.spatial_inertia())
    plant.Finalize()
    context = plant.CreateDefaultContext()
    X_WO = RigidTransform(RollPitchYaw(0.3, -0.5, 1.1), [0.2, 0.1, 0.4])
    plant.SetFreeBodyPose(context, body, X_WO)
    V = np.array([0.7, -1.2, 0.4, 0.3, 0.2, -0.5])
    plant.SetVelocities(context, V)
    A = np.array([2.0, -1.0, 0.5, 0.3, -4.0, 1.5])
    forces = MultibodyForces(plant)
    plant.CalcForceElementsContribution(context, forces)
    expected = plant.CalcInverseDynamics(context, A, forces)  # [moment about O; force], world
    Lambda, mu, p = object_dynamics(obj, X_WO.rotation(), V[:3], plant.gravity_field().gravity_vector())
    np.testing.assert_allclose(Lambda @ A + mu + p, expected, rtol=1e-12, atol=1e-12)
    M_O = obj.spatial_inertia().ReExpress(X_WO.rotation()).CopyToFullMatrix6()
    np.testing.assert_allclose(Lambda, M_O, atol=1e-14)


def test_box_inertia_is_drakes():
    obj = GraspedObject.box(2.0, (0.08, 0.5, 0.06))
    expected = SpatialInertia.SolidBoxWithMass(2.0, 0.08, 0.5, 0.06).CopyToFullMatrix6()
    np.testing.assert_allclose(obj.spatial_inertia().CopyToFullMatrix6(), expected, atol=1e-15)


def test_object_rejects_bad_arguments():
    with pytest.raises(ValueError, match="mass must be positive"):
        GraspedObject(0.0, np.eye(3))
    with pytest.raises(ValueError, match="inertia must be a symmetric 3 x 3 matrix"):
        GraspedObject(1.0, [[1, 2, 0], [0, 1, 0], [0, 0, 1]])
    with pytest.raises(ValueError, match="inertia must be positive semi-definite"):
        GraspedObject(1.0, -np.eye(3))


# ----------------------------------------------------------------------------- the grasp matrix
def test_grasp_matrix_moves_wrenches_to_the_object_frame():
    p_O, p_G = np.array([0.6, 0.0, 0.45]), np.array([0.6, 0.2, 0.49])
    f, m = np.array([1.0, -2.0, 3.0]), np.array([0.1, 0.2, -0.3])
    W = grasp_matrix(p_O, [p_G]) @ np.concatenate([m, f])
    np.testing.assert_allclose(W, np.concatenate([m + np.cross(p_G - p_O, f), f]))


def test_min_norm_shares_carry_the_weight_without_internal_force():
    # Holding a bar of weight m g at two points symmetric about O: each grasp pushes up with
    # m g / 2 and no moment at the grasp point (by hand); at O each share has the moment of
    # its force about O.
    p_O = np.zeros(3)
    points = np.array([[0.0, 0.2, 0.04], [0.0, -0.2, 0.04]])
    mg = 2.0 * 9.81
    W_O = np.array([0, 0, 0, 0, 0, mg])
    shares = distribute_wrench(W_O, p_O, points)
    for share, p in zip(shares, points):
        np.testing.assert_allclose(share[3:], [0, 0, mg / 2], atol=1e-12)
        np.testing.assert_allclose(share[:3], np.cross(p, [0, 0, mg / 2]), atol=1e-12)
    # For any wrench: the shares sum to it, and the grasp-point wrenches are orthogonal to the
    # internal wrenches (the null space of G) and the least-norm ones that produce it.
    W = RNG.normal(size=6)
    G = grasp_matrix(p_O, points)
    shares = distribute_wrench(W, p_O, points)
    np.testing.assert_allclose(shares.sum(axis=0), W, atol=1e-12)
    W_G = np.concatenate([np.linalg.solve(G[:, 6 * i:6 * i + 6], s) for i, s in enumerate(shares)])
    null = np.linalg.svd(G)[2][6:]
    np.testing.assert_allclose(null @ W_G, 0.0, atol=1e-12)
    equal = distribute_wrench(W, p_O, points, "equal")
    np.testing.assert_allclose(equal, np.tile(W / 2, (2, 1)))
    W_G_equal = np.concatenate([np.linalg.solve(G[:, 6 * i:6 * i + 6], s) for i, s in enumerate(equal)])
    assert np.linalg.norm(W_G) <= np.linalg.norm(W_G_equal) + 1e-12
    with pytest.raises(ValueError, match="method must be one of"):
        distribute_wrench(W, p_O, points, "squeeze")


# ----------------------------------------------------------------------------- the augmented object
def _closed_chain(arms):
    """The two-arm tree of the figure (object welded to the left flange), continuous."""
    plant = MultibodyPlant(0.0)
    models = {a.name: add_arm(plant, "iiwa14", instance_name=a.name, base_pose=fig.BASES[a.name])
              for a in arms}
    body = plant.AddRigidBody("object", plant.AddModelInstance("object"), fig.BAR.spatial_inertia())
    left = arms[0]
    plant.AddJoint(WeldJoint("grasp", plant.GetFrameByName("end_effector", models[left.name].instance),
                             body.body_frame(), left.X_EO))
    plant.Finalize()
    return plant, models, body


def test_torques_give_the_object_the_unit_mass_acceleration(arms_and_positions):
    # Solve the closed chain's constrained dynamics by hand,
    #   M q'' + h = tau + J_c^T lambda,   J_c q'' + J_c' q' = 0,
    # with J_c the right flange's grasp point O minus the object's, and check
    # that the object's acceleration is the servo's F' on every axis (7.84) and that the
    # right grasp transmits exactly the right arm's share of the object's wrench.
    arms, positions = arms_and_positions
    plant, models, body = _closed_chain(arms)
    context = plant.CreateDefaultContext()
    # The left arm away from the start, the right arm closing exactly on the moved object.
    plant.SetPositions(context, models["left"].instance, positions["left"] + 0.05 * RNG.normal(size=7))
    left_model = arms[0].control_model
    lc = left_model.CreateDefaultContext()
    left_model.SetPositions(lc, plant.GetPositions(context, models["left"].instance))
    X_WO = left_model.GetFrameByName("end_effector").CalcPoseInWorld(lc) @ arms[0].X_EO
    plant.SetPositions(context, models["right"].instance,
                       grasping_positions(arms[1], X_WO, positions["right"]))
    world = plant.world_frame()
    right_E = plant.GetFrameByName("end_effector", models["right"].instance)
    p_EO = arms[1].X_EO.translation()

    def jac(frame, p):
        return plant.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kV, frame, p, world, world)

    def bias(frame, p):
        return plant.CalcBiasSpatialAcceleration(context, JacobianWrtVariable.kV, frame, p, world,
                                                 world).get_coeffs()

    # Velocities consistent with the closed chain: v_right solves J_right v_right = V_O.
    v_left = 0.3 * RNG.normal(size=7)
    plant.SetVelocities(context, models["left"].instance, v_left)
    J_obj = jac(body.body_frame(), np.zeros(3))
    V_O = J_obj @ plant.GetVelocities(context)
    J_right_full = jac(right_E, p_EO)
    J_right = J_right_full[:, 7:]
    null = np.linalg.svd(J_right)[2][6:]
    v_right = np.linalg.lstsq(J_right, V_O, rcond=None)[0] + 0.2 * null[0]
    plant.SetVelocities(context, models["right"].instance, v_right)
    J_c = jac(right_E, p_EO) - jac(body.body_frame(), np.zeros(3))
    np.testing.assert_allclose(J_c @ plant.GetVelocities(context), 0.0, atol=1e-12)

    controller = CooperativeController(arms, fig.BAR, kp=[90, 110, 100, 120, 80, 95],
                                       kv=[19, 21, 20, 22, 18, 19.5], torque_limits=None)
    c = controller.CreateDefaultContext()
    for a in arms:
        x = np.concatenate([plant.GetPositions(context, models[a.name].instance),
                            plant.GetVelocities(context, models[a.name].instance)])
        controller.get_input_port_estimated_state(a.name).FixValue(c, x)
    X_d = RigidTransform(RollPitchYaw(0.05, -0.04, 0.1), X_WO.translation() + [0.02, -0.03, 0.01])
    controller.get_input_port_X_WO_desired().FixValue(c, pose_vector(X_d))
    controller.get_input_port_V_WO_desired().FixValue(c, [0.1, 0, -0.2, 0.05, 0.0, 0.1])
    controller.get_input_port_A_WO_desired().FixValue(c, [0.3, -0.2, 0.1, 0.5, 0.2, -0.4])
    law = controller.law(c)
    tau = np.concatenate([controller.get_output_port_generalized_force(a.name).Eval(c) for a in arms])

    M = plant.CalcMassMatrix(context)
    forces = MultibodyForces(plant)
    plant.CalcForceElementsContribution(context, forces)
    h = plant.CalcInverseDynamics(context, np.zeros(14), forces)
    Jc_dot_v = bias(right_E, p_EO) - bias(body.body_frame(), np.zeros(3))
    K = np.block([[M, -J_c.T], [J_c, np.zeros((6, 6))]])
    solution = np.linalg.solve(K, np.concatenate([tau - h, -Jc_dot_v]))
    vdot, lam = solution[:14], solution[14:]
    A_O = J_obj @ vdot + bias(body.body_frame(), np.zeros(3))
    np.testing.assert_allclose(A_O, law["F_prime"], rtol=1e-8, atol=1e-8)
    # lambda acts on the right flange at O; the right arm applies -lambda on the object.
    np.testing.assert_allclose(-lam, law["shares"][1], rtol=1e-7, atol=1e-8)


def test_augmented_inertia_is_the_sum_of_the_task_inertias(arms_and_positions):
    arms, positions = arms_and_positions
    contexts = []
    for a in arms:
        c = a.control_model.CreateDefaultContext()
        a.control_model.SetPositions(c, positions[a.name])
        contexts.append(c)
    terms = augmented_object_terms(arms, contexts, fig.BAR)
    np.testing.assert_allclose(terms.X_WO.translation(), fig.X_WO_START.translation(), atol=1e-12)
    # Each arm's Lambda at O is (J M^-1 J^T)^-1 of its own Jacobian at O (7.79, redundant form).
    total = terms.object_terms[0].copy()
    for a, c in zip(arms, contexts):
        J = a.control_model.CalcJacobianSpatialVelocity(
            c, JacobianWrtVariable.kV, a.control_model.GetFrameByName("end_effector"),
            a.X_EO.translation(), a.control_model.world_frame(), a.control_model.world_frame())
        M = a.control_model.CalcMassMatrix(c)
        total += np.linalg.inv(J @ np.linalg.solve(M, J.T))
    np.testing.assert_allclose(terms.Lambda, total, rtol=1e-9)
    # At rest mu_+ = 0; the object's p_L is its weight, held up (+z) at its centre O.
    np.testing.assert_allclose(terms.mu, 0.0, atol=1e-9)
    np.testing.assert_allclose(terms.object_terms[2], [0, 0, 0, 0, 0, fig.BAR.mass * 9.81], atol=1e-12)


# ----------------------------------------------------------------------------- two arms moving a bar
@pytest.fixture(scope="module")
def regulation(arms_and_positions):
    arms, positions = arms_and_positions
    e0 = fig.INITIAL_ERROR
    X_d = RigidTransform(RotationMatrix.MakeZRotation(-e0[2]), fig.X_WO_START.translation() - e0[3:])
    runs = {}
    for dt, duration in ((1e-3, 1.0), (5e-4, 0.3)):
        loop, _ = fig.build(pose_vector(X_d), arms=arms, time_step=dt)
        runs[dt] = (loop, loop.simulate(duration, context=fig.start_context(loop, positions)))
    return runs


def test_object_pose_error_follows_the_unit_mass_dynamics(regulation, arms_and_positions):
    # Tolerance: 1 % of the largest initial error.  The plant steps at dt = 1 ms with a
    # first-order scheme, the controller's torque held over each step: the response departs
    # from the continuous closed form by a fraction of omega dt = 1 % of its amplitude.  The
    # grasp is a weld constraint that stays closed to a micrometre (checked below), so its
    # compliance adds nothing visible.
    _, result = regulation[1e-3]
    t = result["object_error"].time
    e = result["object_error"].values[:, :6]
    e0 = fig.INITIAL_ERROR
    predicted = fig.closed_form_error(t, e0, fig.OMEGA)
    np.testing.assert_allclose(e[0], e0, atol=1e-9)
    np.testing.assert_allclose(e, predicted, atol=0.01 * np.max(np.abs(e0)))
    # ... and the error rate too: e' = -omega^2 t e0 exp(-omega t).
    edot = result["object_error"].values[:, 6:]
    np.testing.assert_allclose(edot, np.outer(-fig.OMEGA**2 * t * np.exp(-fig.OMEGA * t), e0),
                               atol=0.01 * fig.OMEGA * np.max(np.abs(e0)))
    arms, _ = arms_and_positions
    states = {n: result[f"state_{n}"].values for n in fig.ARM_NAMES}
    assert np.max(fig.grasp_violation(arms, states)) < 1e-5


def test_departure_from_the_closed_form_is_the_time_step(regulation):
    # Halving dt halves the departure: it is the first-order stepping, not the grasp model.
    e0 = fig.INITIAL_ERROR
    departure = {}
    for dt, (_, result) in regulation.items():
        t = result["object_error"].time
        keep = t <= 0.3
        e = result["object_error"].values[keep, :6]
        departure[dt] = np.max(np.abs(e - fig.closed_form_error(t[keep], e0, fig.OMEGA)))
    assert departure[5e-4] / departure[1e-3] == pytest.approx(0.5, abs=0.1)


def test_left_grasp_carries_its_share(regulation):
    _, result = regulation[1e-3]
    grasp = result["grasp_left"].values[3:]
    share = result["shares"].values[2:-1, :6]
    mg = fig.BAR.mass * 9.81
    np.testing.assert_allclose(grasp[:, 3:], share[:, 3:], atol=0.01 * mg)
    # At rest at the goal the left arm holds half the bar's weight.
    np.testing.assert_allclose(grasp[-1, 3:], [0.0, 0.0, mg / 2], atol=1e-3 * mg)


def test_two_arm_replay_is_a_self_contained_html(arms_and_positions, tmp_path):
    arms, positions = arms_and_positions
    loop, replay = fig.build(pose_vector(fig.X_WO_START), arms=arms, with_replay=True)
    with replay.recording():
        loop.simulate(0.1, context=fig.start_context(loop, positions))
    path = replay.write(tmp_path / "replay.html")
    html = path.read_text(encoding="utf-8")
    assert len(html) > 1_000_000 and "meshcat" in html.lower()
    assert not re.search(r"<script[^>]+src=", html)
    assert not re.search(r"<link[^>]+href=[\"']https?:", html)


# ----------------------------------------------------------------------------- arguments
def test_cooperative_arguments_are_checked(arms_and_positions):
    arms, _ = arms_and_positions
    model, _ = make_plant("iiwa14")
    with pytest.raises(ValueError, match="name must be an identifier"):
        CooperatingArm("left arm", model, RigidTransform())
    with pytest.raises(ValueError, match="frame 'tool' is not a frame of the plant"):
        CooperatingArm("left", model, RigidTransform(), frame="tool")
    with pytest.raises(ValueError, match="arms must have distinct names"):
        CooperativeController([arms[0], arms[0]], fig.BAR, omega=10.0)
    with pytest.raises(ValueError, match="distribution must be one of"):
        CooperativeController(arms, fig.BAR, omega=10.0, distribution="squeeze")
    with pytest.raises(ValueError, match="obj must be a GraspedObject"):
        CooperativeController(arms, 2.0, omega=10.0)
    controller = CooperativeController(arms, fig.BAR, omega=10.0)
    with pytest.raises(ValueError, match="arm must be one of"):
        controller.get_input_port_estimated_state("middle")
    assert controller.get_output_port_actuation("right").size() == 7


def test_arms_are_placed_at_their_bases():
    model, _ = make_arm_control_model("iiwa14", base_pose=RigidTransform(RollPitchYaw(0, 0, 0.5), [0.1, 0.4, 0.0]))
    reference, _ = make_plant("iiwa14")
    q = np.array([0.2, 0.5, -0.3, -1.4, 0.4, 0.8, 0.1])
    c, r = model.CreateDefaultContext(), reference.CreateDefaultContext()
    model.SetPositions(c, q)
    reference.SetPositions(r, q)
    X = model.GetFrameByName("end_effector").CalcPoseInWorld(c)
    X_ref = RigidTransform(RollPitchYaw(0, 0, 0.5), [0.1, 0.4, 0.0]) @ \
        reference.GetFrameByName("end_effector").CalcPoseInWorld(r)
    np.testing.assert_allclose(X.GetAsMatrix4(), X_ref.GetAsMatrix4(), atol=1e-12)
    with pytest.raises(ValueError, match="name must be one of"):
        make_arm_control_model("flexible_joint")
    builder_plant = MultibodyPlant(0.0)
    add_arm(builder_plant, "iiwa14", instance_name="left")
    with pytest.raises(ValueError, match="instance_name 'left' is in the plant already"):
        add_arm(builder_plant, "iiwa14", instance_name="left")
