# Tests of operational space control (Fig 7.21): task inertia, decoupling, poles, redundancy, singularities.
"""Tests of :mod:`drake_manip.control.operational_space`.

Expected values come from the two-link arm in closed form (point masses
m1 = 2, m2 = 1, l1 = l2 = 1: M, v, g of 7.53, the Jacobian and its
derivative of the end-effector position), the closed-form solution of
e'' + k'_v e' + k'_p e = 0 per task axis (7.84, 7.85), and the designed poles
-zeta omega +- i omega sqrt(1 - zeta^2).
"""

import math

import numpy as np
import pytest
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Linearize, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from drake_manip.robots.models import make_plant
from drake_manip.control.operational_space import (
    OperationalSpaceController,
    OperationalSpaceDecoupling,
    effort_limits,
    operational_space_terms,
    singularity_damping,
)
from drake_manip.loops.simulation import LoopBuilder
from drake_manip.control.task_space import OperationalTask, TaskKinematics, TaskSpaceServo
from drake_manip.loops.task_trajectories import TaskTrajectorySource, circle, straight_line
from plants import (two_link_hand_terms, two_link_tip as fk, two_link_tip_jacobian as jacobian,
                    two_link_tip_jacobian_dot as jacobian_dot)

M1, M2 = 2.0, 1.0
PLANE = OperationalTask(axes=("x", "z"))
IDENTITY = np.array([1.0, 0.0, 0.0, 0.0])


# ----------------------------------------------------------------------------- closed forms
def dynamics(q, w):
    """M, v (Coriolis and centrifugal), g of 7.53 for the vertical arm."""
    return two_link_hand_terms(q, w, M1, M2)


def closed_form_error(t, e0, de0, kp, kv):
    """Solution of e'' + kv e' + kp e = 0 (underdamped)."""
    a = kv / 2.0
    wd = math.sqrt(kp - a * a)
    return np.exp(-a * t) * (e0 * np.cos(wd * t) + (de0 + a * e0) / wd * np.sin(wd * t))


def pose(p, q=IDENTITY):
    return np.concatenate([q, p])


def plane_pose(xz):
    return pose([xz[0], 0.0, xz[1]])


def osc_loop(plant, controller, source=None, goal=None, *, posture_source=None,
             publish_period=None):
    loop = LoopBuilder("operational space control")
    loop.add("plant", plant)
    osc = loop.add("controller", controller)
    loop.connect(plant.get_state_output_port(), osc.get_input_port_estimated_state())
    if source is None:
        source = loop.add("x_goal", ConstantVectorSource(goal))
        loop.connect(source.get_output_port(), osc.get_input_port_X_WE_desired())
    else:
        loop.add("x_d(t)", source)
        for name in ("X_WE_desired", "V_WE_desired", "A_WE_desired"):
            loop.connect(source.GetOutputPort(name), osc.GetInputPort(name))
    if posture_source is not None:
        loop.add("q_0(t)", posture_source)
        loop.connect(posture_source.get_output_port(), osc.get_input_port_desired_posture())
    loop.connect(osc.get_output_port_actuation(), plant.get_actuation_input_port())
    loop.log("state", plant.get_state_output_port(), publish_period=publish_period)
    loop.log("task_error", osc.get_output_port_task_error(), publish_period=publish_period)
    loop.log("tau", osc.get_output_port_generalized_force(), publish_period=publish_period)
    return loop.build(plant)


# ----------------------------------------------------------------------------- task dynamics
@pytest.mark.parametrize("q, w", [([0.4, 1.1], [0.7, -1.2]), ([-0.9, -0.6], [1.5, 0.3]),
                                  ([2.0, 2.5], [-0.4, 0.9])])
def test_two_link_task_dynamics_match_closed_form(q, w):
    q, w = np.array(q), np.array(w)
    plant, _ = make_plant("two_link_arm")
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    plant.SetVelocities(context, w)
    terms = operational_space_terms(plant, context, PLANE)
    M, v, g = dynamics(q, w)
    J = jacobian(q)
    Jinv = np.linalg.inv(J)
    Lambda = Jinv.T @ M @ Jinv  # (7.79)
    np.testing.assert_allclose(terms.J, J, atol=1e-12)
    np.testing.assert_allclose(terms.Jdot_v, jacobian_dot(q, w) @ w, atol=1e-12)
    np.testing.assert_allclose(terms.Lambda, Lambda, rtol=1e-10)
    np.testing.assert_allclose(terms.mu, Jinv.T @ v - Lambda @ jacobian_dot(q, w) @ w,
                               rtol=1e-9, atol=1e-10)  # (7.81)
    np.testing.assert_allclose(terms.p, Jinv.T @ g, rtol=1e-10)  # (7.82)
    assert terms.damping == 0.0
    # Square J: the null space is empty and Jbar = J^-1.
    np.testing.assert_allclose(terms.Jbar, Jinv, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(terms.N, np.zeros((2, 2)), atol=1e-12)


def test_decoupling_makes_every_task_axis_a_unit_mass():
    # x'' = F' exactly for any F' (7.84), on the two-link arm and the 7-DOF arm.
    for name, task, x in [
        ("two_link_arm", PLANE, np.array([0.3, 0.8, 0.5, -1.0])),
        ("iiwa14", OperationalTask.pose(),
         np.array([0.1, 0.6, 0.2, -1.2, 0.3, 0.9, 0.1, 0.4, -0.3, 0.8, 0.2, -0.5, 1.0, 0.7])),
        ("iiwa14", OperationalTask.position(point=(0.0, 0.0, 0.1)),
         np.array([0.1, 0.6, 0.2, -1.2, 0.3, 0.9, 0.1, 0.4, -0.3, 0.8, 0.2, -0.5, 1.0, 0.7])),
    ]:
        plant, _ = make_plant(name)
        model, _ = make_plant(name)
        decoupling = OperationalSpaceDecoupling(model, task, torque_limits=None)
        context = decoupling.CreateDefaultContext()
        decoupling.get_input_port_estimated_state().FixValue(context, x)
        f_prime = np.linspace(-2.0, 3.0, task.num_axes)
        decoupling.get_input_port_commanded_acceleration().FixValue(context, f_prime)
        tau = decoupling.get_output_port_generalized_force().Eval(context)
        plant_context = plant.CreateDefaultContext()
        plant.SetPositionsAndVelocities(plant_context, x)
        plant.get_actuation_input_port().FixValue(plant_context, tau)
        vdot = plant.EvalTimeDerivatives(plant_context).CopyToVector()[plant.num_positions():]
        terms = operational_space_terms(plant, plant_context, task)
        np.testing.assert_allclose(terms.J @ vdot + terms.Jdot_v, f_prime, atol=1e-10)
        # The same torque as J^T (Lambda F' + mu + p) + N^T tau_0 of the analysis terms.
        q0 = model.GetPositions(model.CreateDefaultContext())
        nq = plant.num_positions()
        a0 = -25.0 * (x[:nq] - q0) - 10.0 * x[nq:]
        tau0 = terms.M @ a0 + terms.h
        np.testing.assert_allclose(tau, terms.torque(f_prime, tau0), rtol=1e-9, atol=1e-9)


OMEGA = np.array([6.0, 9.0])
ZETA = np.array([0.5, 0.3])
KP, KV = OMEGA**2, 2 * ZETA * OMEGA


def test_each_task_axis_follows_its_own_error_dynamics():
    plant, _ = make_plant("two_link_arm", damping=(0.4, 0.25))
    model, _ = make_plant("two_link_arm", damping=(0.4, 0.25))
    goal = np.array([1.2, 0.6])
    osc = OperationalSpaceController(model, PLANE, omega=OMEGA, zeta=ZETA, torque_limits=None)
    loop = osc_loop(plant, osc, goal=plane_pose(goal))
    q0, w0 = np.array([0.9, 1.2]), np.array([0.5, -0.8])
    result = loop.simulate(2.0, positions=q0, velocities=w0, integrator="runge_kutta5",
                           accuracy=1e-11, max_step=5e-3)
    t = result["state"].time
    x = np.array([fk(q) for q in result["state"].values[:, :2]])
    e0, de0 = fk(q0) - goal, jacobian(q0) @ w0
    for axis in range(2):
        expected = closed_form_error(t, e0[axis], de0[axis], KP[axis], KV[axis])
        np.testing.assert_allclose(x[:, axis] - goal[axis], expected, atol=1e-6)
    np.testing.assert_allclose(result["task_error"].values[:, :2], x - goal, atol=1e-12)


def test_end_effector_moves_on_a_straight_line():
    plant, _ = make_plant("two_link_arm")
    model, _ = make_plant("two_link_arm")
    q0 = np.array([-0.5, 1.9])
    p0 = fk(q0)
    p1 = np.array([1.4, 0.9])
    line = straight_line(0.0, 1.5, [p0[0], 0.0, p0[1]], [p1[0], 0.0, p1[1]])
    osc = OperationalSpaceController(model, PLANE, omega=10.0, zeta=1.0)
    loop = osc_loop(plant, osc, source=TaskTrajectorySource(line))
    result = loop.simulate(2.0, positions=q0, velocities=[0.0, 0.0], integrator="runge_kutta5",
                           accuracy=1e-10, max_step=5e-3)
    x = np.array([fk(q) for q in result["state"].values[:, :2]])
    u = (p1 - p0) / np.linalg.norm(p1 - p0)
    off_line = (x - p0) @ np.array([-u[1], u[0]])
    along = (x - p0) @ u
    assert np.max(np.abs(off_line)) < 1e-6
    assert np.all(along > -1e-6) and np.all(along < np.linalg.norm(p1 - p0) + 1e-6)
    np.testing.assert_allclose(x[-1], p1, atol=1e-6)


def test_linearized_closed_loop_has_the_designed_task_poles():
    plant, _ = make_plant("two_link_arm")
    model, _ = make_plant("two_link_arm")
    q_star = np.array([0.5, 1.3])
    osc = OperationalSpaceController(model, PLANE, omega=OMEGA, zeta=ZETA)
    loop = osc_loop(plant, osc, goal=plane_pose(fk(q_star)))
    context = loop.create_context(positions=q_star, velocities=[0.0, 0.0])
    lin = Linearize(loop.diagram, context, equilibrium_check_tolerance=1e-9)
    designed = np.concatenate([-ZETA * OMEGA + 1j * OMEGA * np.sqrt(1 - ZETA**2),
                               -ZETA * OMEGA - 1j * OMEGA * np.sqrt(1 - ZETA**2)])
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(lin.A())),
                               np.sort_complex(designed), atol=1e-9)


def test_seven_dof_linearization_has_task_and_posture_poles():
    # Pose task (6 axes, each its own omega and zeta) on the 7-DOF arm: 12 task poles, and the
    # one-dimensional self-motion gets the posture servo's double pole -omega_0 (zeta_0 = 1).
    plant, _ = make_plant("iiwa14")
    model, _ = make_plant("iiwa14")
    q0 = np.array([0.1, 0.6, -0.1, -1.3, 0.2, 0.9, 0.3])
    context = model.CreateDefaultContext()
    model.SetPositions(context, q0)
    X0 = model.GetFrameByName("end_effector").CalcPoseInWorld(context)
    omega = np.array([10.0, 11.0, 12.0, 13.0, 14.0, 15.0])
    zeta = np.array([0.5, 0.6, 0.7, 0.8, 0.9, 0.4])
    osc = OperationalSpaceController(model, OperationalTask.pose(), omega=omega, zeta=zeta,
                                     posture=q0, posture_omega=3.0)
    goal = np.concatenate([X0.rotation().ToQuaternion().wxyz(), X0.translation()])
    loop = osc_loop(plant, osc, goal=goal)
    lin = Linearize(loop.diagram, loop.create_context(positions=q0, velocities=np.zeros(7)),
                    equilibrium_check_tolerance=1e-9)
    poles = list(np.linalg.eigvals(lin.A()))
    assert len(poles) == 14
    for p in np.concatenate([-zeta * omega + 1j * omega * np.sqrt(1 - zeta**2),
                             -zeta * omega - 1j * omega * np.sqrt(1 - zeta**2)]):
        i = int(np.argmin(np.abs(np.array(poles) - p)))
        assert abs(poles.pop(i) - p) < 1e-9
    # The double pole of the posture servo (it splits by ~sqrt(rounding error)).
    np.testing.assert_allclose(poles, [-3.0, -3.0], atol=1e-5)


def test_servo_kinematics_and_decoupling_wired_equal_the_controller():
    model, _ = make_plant("iiwa14")
    task = OperationalTask.pose(point=(0.0, 0.0, 0.05))
    kw = dict(posture=np.array([0.0, 0.5, 0.0, -1.0, 0.0, 0.8, 0.0]), posture_omega=4.0)
    builder = DiagramBuilder()
    kin = builder.AddSystem(TaskKinematics(model, task))
    servo = builder.AddSystem(TaskSpaceServo(task, omega=12.0, zeta=0.8))
    dec = builder.AddSystem(OperationalSpaceDecoupling(model, task, **kw))
    builder.Connect(kin.get_output_port_X_WE(), servo.get_input_port_X_WE())
    builder.Connect(kin.get_output_port_V_WE(), servo.get_input_port_V_WE())
    builder.Connect(servo.get_output_port_commanded_acceleration(),
                    dec.get_input_port_commanded_acceleration())
    builder.ExportInput(kin.get_input_port_estimated_state(), "kin_state")
    builder.ExportInput(dec.get_input_port_estimated_state(), "dec_state")
    for name in ("X_WE_desired", "V_WE_desired", "A_WE_desired"):
        builder.ExportInput(servo.GetInputPort(name), name)
    builder.ExportOutput(dec.get_output_port_generalized_force(), "tau")
    diagram = builder.Build()
    osc = OperationalSpaceController(model, task, omega=12.0, zeta=0.8, **kw)
    rng = np.random.default_rng(3)
    for _ in range(3):
        x = np.concatenate([rng.uniform(-1.5, 1.5, 7), rng.normal(size=7)])
        desired = [pose(rng.normal(size=3) * 0.3, (lambda q: q / np.linalg.norm(q))(rng.normal(size=4))),
                   rng.normal(size=6), rng.normal(size=6)]
        c1 = diagram.CreateDefaultContext()
        diagram.GetInputPort("kin_state").FixValue(c1, x)
        diagram.GetInputPort("dec_state").FixValue(c1, x)
        c2 = osc.CreateDefaultContext()
        osc.get_input_port_estimated_state().FixValue(c2, x)
        for name, value in zip(("X_WE_desired", "V_WE_desired", "A_WE_desired"), desired):
            diagram.GetInputPort(name).FixValue(c1, value)
            osc.GetInputPort(name).FixValue(c2, value)
        np.testing.assert_allclose(diagram.GetOutputPort("tau").Eval(c1),
                                   osc.get_output_port_generalized_force().Eval(c2),
                                   rtol=1e-10, atol=1e-10)


# ----------------------------------------------------------------------------- redundancy
def _seven_dof_circle_run(posture_source, q0, X0):
    plant, _ = make_plant("iiwa14")
    model, _ = make_plant("iiwa14")
    center = X0.translation() + np.array([0.0, -0.08, 0.0])
    path = circle(center, 0.08, period=1.0, duration=1.2, axes=((0, 1, 0), (0, 0, 1)),
                  ramp_time=0.3)
    source = TaskTrajectorySource(path, X0.rotation())
    osc = OperationalSpaceController(model, OperationalTask.pose(), omega=25.0, zeta=0.9,
                                     posture=q0, posture_omega=6.0, torque_limits=None)
    loop = osc_loop(plant, osc, source=source, posture_source=posture_source,
                    publish_period=0.01)
    # The arm starts off the path (joints 2, 4, 6 offset by 0.02-0.05 rad): a transient both
    # runs must share.
    return loop.simulate(1.2, positions=q0 + np.array([0.0, 0.02, 0.0, -0.02, 0.0, 0.05, 0.0]),
                         velocities=np.zeros(7), integrator="runge_kutta5", accuracy=1e-10,
                         max_step=1e-2)


def test_posture_target_leaves_the_task_error_unchanged():
    q0 = np.array([0.1, 0.6, -0.1, -1.3, 0.2, 0.9, 0.3])
    model, _ = make_plant("iiwa14")
    c = model.CreateDefaultContext()
    model.SetPositions(c, q0)
    X0 = model.GetFrameByName("end_effector").CalcPoseInWorld(c)
    held = TrajectorySource(PiecewisePolynomial(q0.reshape(7, 1)))
    t = np.linspace(0.0, 1.2, 13)
    swing = q0[:, None] + np.outer([0.8, 0.0, 0.8, 0.0, 0.0, 0.0, 0.0], np.sin(2 * np.pi * t / 1.2))
    moving = TrajectorySource(PiecewisePolynomial.CubicShapePreserving(t, swing))
    a = _seven_dof_circle_run(held, q0, X0)
    b = _seven_dof_circle_run(moving, q0, X0)
    ea, eb = a["task_error"].values, b["task_error"].values
    assert ea.shape == eb.shape
    assert np.max(np.abs(ea[:, :6])) > 5e-3  # a real transient
    np.testing.assert_allclose(ea, eb, atol=1e-6)
    # ... while the joints took different paths (the posture task moved the elbow).
    qa, qb = a["state"].values[:, :7], b["state"].values[:, :7]
    assert np.max(np.abs(qa - qb)) > 0.05
    # The circle is tracked with the orientation held once the transient is over.
    late = a["task_error"].time > 0.6
    assert np.max(np.abs(ea[late, :6])) < 1e-4


# ----------------------------------------------------------------------------- singularities
def test_regularized_task_inertia_at_a_singular_configuration():
    # Stretched two-link arm (q2 = 0): J M^-1 J^T has rank 1; Lambda's eigenvalues become
    # 1 / (lambda_i + delta^2) with delta^2 = r0^2 lambda_max.
    plant, _ = make_plant("two_link_arm")
    context = plant.CreateDefaultContext()
    q = np.array([0.7, 0.0])
    plant.SetPositions(context, q)
    M, _, _ = dynamics(q, [0.0, 0.0])
    J = jacobian(q)
    lam = np.linalg.eigvalsh(J @ np.linalg.solve(M, J.T))
    assert lam[0] < 1e-12 * lam[1]
    for r0 in (0.01, 0.1):
        terms = operational_space_terms(plant, context, PLANE, singularity_threshold=r0)
        delta2 = r0**2 * lam[1] * (1 - lam[0] / lam[1] / r0**2) ** 2
        assert math.isclose(terms.damping, delta2, rel_tol=1e-9)
        np.testing.assert_allclose(np.linalg.eigvalsh(terms.Lambda), np.sort(1 / (lam + delta2)),
                                   rtol=1e-9)
    assert singularity_damping([0.5, 1.0], 0.1) == 0.0  # r = 0.71: no damping


def test_torques_stay_bounded_through_a_singularity():
    # The goal runs out along x to the edge of the workspace (reach 2 m), touching it at t = 1 s
    # (x = 2 - c (t - 1)^2), and back: the elbow passes through the stretched configuration
    # q2 = 0 and comes out on the other side.  With the regularization the torque stays what
    # the motion needs elsewhere; without it, it spikes at the singular instant.
    t = np.linspace(0.0, 2.0, 81)
    points = np.vstack([1.2 + 0.8 * np.sin(np.pi * t / 2) ** 2, 0 * t, 0 * t])
    path = PiecewisePolynomial.CubicWithContinuousSecondDerivatives(
        t, points, np.zeros((3, 1)), np.zeros((3, 1)))
    q0 = np.array([-math.acos(0.6), 2 * math.acos(0.6)])  # x = (1.2, 0)
    runs = {}
    for r0 in (0.01, 1e-9):
        plant, _ = make_plant("two_link_arm", plane="horizontal")
        model, _ = make_plant("two_link_arm", plane="horizontal")
        osc = OperationalSpaceController(model, OperationalTask(axes=("x", "y")), omega=8.0,
                                         singularity_threshold=r0, torque_limits=None,
                                         singularity_handling=None)
        loop = osc_loop(plant, osc, source=TaskTrajectorySource(path))
        runs[r0] = loop.simulate(2.0, positions=q0, velocities=[0.0, 0.0], accuracy=1e-6,
                                 max_step=2e-3)
    result = runs[0.01]
    tau = result["tau"].values
    q2 = result["state"].values[:, 1]
    assert np.all(np.isfinite(tau))
    assert q2[0] > 1.8 and q2[-1] < -1.8  # through q2 = 0
    away = np.abs(q2) > 0.3
    assert np.max(np.abs(tau)) < 1.5 * np.max(np.abs(tau[away]))
    assert np.max(np.abs(result["task_error"].values[:, :2])) < 1e-4
    assert np.max(np.abs(runs[1e-9]["tau"].values)) > 100.0 * np.max(np.abs(tau))


def _regularized_inverse(A, r0, d=None):
    """(J M^-1 J^T + delta^2 D^-2)^-1 and delta^2 by the module docstring's eigenvalue formula (numpy)."""
    d = np.ones(len(A)) if d is None else d
    lam = np.linalg.eigvalsh(A * np.outer(d, d))
    r2 = max(lam[0], 0.0) / lam[-1]
    delta2 = 0.0 if r2 >= r0**2 else r0**2 * lam[-1] * (1 - r2 / r0**2) ** 2
    return np.linalg.inv(A + delta2 * np.diag(1 / d**2)), delta2, math.sqrt(r2)


def test_regularized_law_equals_the_eigenvalue_formula_on_both_sides_of_the_threshold():
    # The controllers prove delta^2 = 0 from tr(A) tr(A^-1) and decompose only near the
    # singularity: along a path into the stretched two-link arm (r from 0.5 to 1e-5) the torque
    # is h + J^T Lambda (F' - J' q') with Lambda from the eigenvalue formula, in every band
    # (r >= m r_0, r_0 <= r < m r_0 where the bound cannot prove it, r < r_0).
    model, _ = make_plant("two_link_arm")
    r0 = 0.05
    dec = OperationalSpaceDecoupling(model, PLANE, torque_limits=None, singularity_threshold=r0,
                                     singularity_handling=None)
    context = dec.CreateDefaultContext()
    f_prime = np.array([0.7, -1.3])
    bands = set()
    for q2 in np.geomspace(1.0, 1e-5, 40):
        q, w = np.array([0.4, q2]), np.array([0.3, -0.2])
        dec.get_input_port_estimated_state().FixValue(context, np.concatenate([q, w]))
        dec.get_input_port_commanded_acceleration().FixValue(context, f_prime)
        M, v, g = dynamics(q, w)
        J = jacobian(q)
        Lambda, delta2, r = _regularized_inverse(J @ np.linalg.solve(M, J.T), r0)
        bands.add(0 if r < r0 else 1 if r < 2 * r0 else 2)
        expected = v + g + J.T @ (Lambda @ (f_prime - jacobian_dot(q, w) @ w))
        np.testing.assert_allclose(dec.get_output_port_generalized_force().Eval(context), expected,
                                   rtol=1e-8, atol=1e-8 * np.max(np.abs(expected)))
    assert bands == {0, 1, 2}
    # The 7-DOF pose task (rotational axes scaled by L, 7.79's units) into its upright singularity.
    model, _ = make_plant("iiwa14")
    task = OperationalTask.pose()
    dec = OperationalSpaceDecoupling(model, task, torque_limits=None, posture_omega=None,
                                     singularity_handling=None)
    context = dec.CreateDefaultContext()
    c = model.CreateDefaultContext()
    damping = np.zeros(7)  # joint damping b^ q', part of h^
    for index in model.GetJointIndices():
        joint = model.get_joint(index)
        if joint.num_velocities() == 1:
            damping[joint.velocity_start()] = joint.default_damping_vector()[0]
    f_prime = np.linspace(-1.0, 1.5, 6)
    rs = []
    for s in np.geomspace(1.0, 1e-6, 30):
        x = np.concatenate([s * np.array([0.3, 0.6, -0.4, -1.0, 0.5, 0.8, 0.2]), np.full(7, 0.1)])
        dec.get_input_port_estimated_state().FixValue(context, x)
        dec.get_input_port_commanded_acceleration().FixValue(context, f_prime)
        model.SetPositionsAndVelocities(c, x)
        M = model.CalcMassMatrix(c)
        frame = model.GetFrameByName("end_effector")
        W = model.world_frame()
        J = model.CalcJacobianSpatialVelocity(c, JacobianWrtVariable.kV, frame, [0, 0, 0], W, W)
        Jdot_v = model.CalcBiasSpatialAcceleration(c, JacobianWrtVariable.kV, frame, [0, 0, 0],
                                                   W, W).get_coeffs()
        h = model.CalcBiasTerm(c) - model.CalcGravityGeneralizedForces(c) + damping * x[7:]
        A = J @ np.linalg.solve(M, J.T)
        L = math.sqrt(np.mean(np.diag(A)[3:]) / np.mean(np.diag(A)[:3]))
        Lambda, _, r = _regularized_inverse(A, 0.01, np.array([L, L, L, 1, 1, 1]))
        rs.append(r)
        expected = h + J.T @ (Lambda @ (f_prime - Jdot_v))
        np.testing.assert_allclose(dec.get_output_port_generalized_force().Eval(context), expected,
                                   rtol=1e-8, atol=1e-8 * np.max(np.abs(expected)))
    assert min(rs) < 0.01 < 0.06 < max(rs)


def test_seven_dof_at_its_singular_upright_configuration():
    # q = 0: joints 1, 3, 5, 7 are collinear and the arm is stretched: J loses rank.
    model, _ = make_plant("iiwa14")
    osc = OperationalSpaceController(model, OperationalTask.pose(), omega=10.0)
    context = osc.CreateDefaultContext()
    osc.get_input_port_estimated_state().FixValue(context, np.zeros(14))
    osc.get_input_port_X_WE_desired().FixValue(context, pose([0.1, 0.0, 1.2]))
    tau = osc.get_output_port_generalized_force().Eval(context)
    assert np.all(np.isfinite(tau))
    np.testing.assert_array_less(np.abs(tau), effort_limits(model) + 1e-12)
    c = model.CreateDefaultContext()
    terms = operational_space_terms(model, c, OperationalTask.pose())
    assert terms.damping > 0.0 and np.all(np.isfinite(terms.Lambda))


# ----------------------------------------------------------------------------- other features
def test_effort_limits_saturate_the_torque():
    model, _ = make_plant("two_link_arm", effort_limit=(5.0, 3.0))
    osc = OperationalSpaceController(model, PLANE, omega=30.0)
    np.testing.assert_array_equal(osc.torque_limits, [5.0, 3.0])
    context = osc.CreateDefaultContext()
    osc.get_input_port_estimated_state().FixValue(context, [0.3, 0.9, 0.0, 0.0])
    osc.get_input_port_X_WE_desired().FixValue(context, plane_pose([0.0, 1.5]))
    np.testing.assert_array_equal(np.abs(osc.get_output_port_actuation().Eval(context)), [5.0, 3.0])
    free = OperationalSpaceController(model, PLANE, omega=30.0, torque_limits=None)
    assert free.torque_limits is None


def test_force_axes_apply_the_desired_force():
    # x under motion control, z under force control: tau = h + J^T (Lambda (Omega F' - J' v) + Omega_bar F_d)
    # so x'' = Omega F' + Lambda^-1 Omega_bar F_d.
    plant, _ = make_plant("two_link_arm")
    model, _ = make_plant("two_link_arm")
    dec = OperationalSpaceDecoupling(model, PLANE, force_axes=("z",), torque_limits=None)
    context = dec.CreateDefaultContext()
    q, w = np.array([0.4, 1.1]), np.array([0.3, -0.6])
    dec.get_input_port_estimated_state().FixValue(context, np.concatenate([q, w]))
    dec.get_input_port_commanded_acceleration().FixValue(context, [1.5, 99.0])  # z ignored
    dec.get_input_port_desired_force().FixValue(context, [-12.0])
    tau = dec.get_output_port_generalized_force().Eval(context)
    M, v, g = dynamics(q, w)
    J, Jdv = jacobian(q), jacobian_dot(q, w) @ w
    Lambda = np.linalg.inv(J @ np.linalg.solve(M, J.T))
    expected = v + g + J.T @ (Lambda @ (np.array([1.5, 0.0]) - Jdv) + np.array([0.0, -12.0]))
    np.testing.assert_allclose(tau, expected, rtol=1e-10)
    pc = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(pc, np.concatenate([q, w]))
    plant.get_actuation_input_port().FixValue(pc, tau)
    xdd = J @ plant.EvalTimeDerivatives(pc).CopyToVector()[2:] + Jdv
    np.testing.assert_allclose(xdd, [1.5, 0.0] + np.linalg.solve(Lambda, [0.0, -12.0]), rtol=1e-9)


def test_sampled_controller_holds_the_continuous_torque():
    model, _ = make_plant("iiwa14")
    x = np.concatenate([[0.1, 0.6, 0.2, -1.2, 0.3, 0.9, 0.1], np.full(7, 0.2)])
    outputs = []
    for period in (None, 1e-3):
        osc = OperationalSpaceController(model, OperationalTask.pose(), omega=10.0,
                                         sampling_period=period)
        context = osc.CreateDefaultContext()
        osc.get_input_port_estimated_state().FixValue(context, x)
        osc.get_input_port_X_WE_desired().FixValue(context, pose([0.5, 0.1, 0.6]))
        if period is not None:  # the initialization event takes the first sample
            Simulator(osc, context).Initialize()
        outputs.append(osc.get_output_port_actuation().Eval(context))
    np.testing.assert_allclose(outputs[1], outputs[0], rtol=1e-12)


def test_autodiff_matches_float():
    model, _ = make_plant("iiwa14")
    osc = OperationalSpaceController(model, OperationalTask.pose(), omega=10.0)
    osc_ad = osc.ToAutoDiffXd()
    x = np.concatenate([[0.1, 0.6, 0.2, -1.2, 0.3, 0.9, 0.1], np.full(7, 0.2)])
    taus = []
    for system in (osc, osc_ad):
        context = system.CreateDefaultContext()
        system.get_input_port_estimated_state().FixValue(context, x)
        system.get_input_port_X_WE_desired().FixValue(context, pose([0.5, 0.1, 0.6]))
        tau = system.get_output_port_generalized_force().Eval(context)
        taus.append([t.value() if hasattr(t, "value") else t for t in tau])
    np.testing.assert_allclose(taus[1], taus[0], rtol=1e-10)


def test_terms_on_autodiff_match_float():
    plant, _ = make_plant("iiwa14")
    plant_ad = plant.ToAutoDiffXd()
    x = np.concatenate([[0.1, 0.6, 0.2, -1.2, 0.3, 0.9, 0.1], np.full(7, 0.3)])
    c, c_ad = plant.CreateDefaultContext(), plant_ad.CreateDefaultContext()
    plant.SetPositionsAndVelocities(c, x)
    plant_ad.SetPositionsAndVelocities(c_ad, x)
    task = OperationalTask.pose()
    a = operational_space_terms(plant, c, task)
    b = operational_space_terms(plant_ad, c_ad, task)
    value = np.vectorize(lambda z: z.value())
    for name in ("Lambda", "mu", "p", "Jbar", "N"):
        np.testing.assert_allclose(value(getattr(b, name)), getattr(a, name), rtol=1e-9, atol=1e-11)


def test_bad_arguments():
    two_link, _ = make_plant("two_link_arm")
    with pytest.raises(ValueError, match="task has 6 axes but the control model only 2 velocities"):
        OperationalSpaceController(two_link, OperationalTask.pose(), omega=5.0)
    with pytest.raises(ValueError, match=r"singularity_threshold must be in \(0, 1\)"):
        OperationalSpaceController(two_link, PLANE, omega=5.0, singularity_threshold=1.5)
    with pytest.raises(ValueError, match="torque_limits must be 'model', None or 2 positive"):
        OperationalSpaceController(two_link, PLANE, omega=5.0, torque_limits=[1.0, -1.0])
    with pytest.raises(ValueError, match="force_axes entry 'y' is not an axis of the task"):
        OperationalSpaceDecoupling(two_link, PLANE, force_axes=("y",))
    with pytest.raises(ValueError, match="give either omega"):
        OperationalSpaceController(two_link, PLANE)
    with pytest.raises(ValueError, match="omega must be positive"):
        OperationalSpaceController(two_link, PLANE, omega=-1.0)
    iiwa, _ = make_plant("iiwa14")
    with pytest.raises(ValueError, match="posture must be 7 finite joint positions"):
        OperationalSpaceController(iiwa, omega=5.0, posture=[0.0, 1.0])
    with pytest.raises(ValueError, match="control_model must be finalized"):
        from pydrake.multibody.plant import MultibodyPlant
        OperationalSpaceController(MultibodyPlant(0.0), omega=5.0)


def test_true_is_not_a_force_axis_for_either_user():
    # True == 1 in Python: an index it must not pass for, in the decoupling and in a hybrid task.
    from drake_manip.control.hybrid_force import HybridTask

    two_link, _ = make_plant("two_link_arm")
    for make in (lambda: OperationalSpaceDecoupling(two_link, PLANE, force_axes=(True,)),
                 lambda: HybridTask(PLANE, (True,))):
        with pytest.raises(ValueError, match="force_axes entry True is not an axis of the task"):
            make()
    # An index and a label of the same axis name the same row in both.
    assert OperationalSpaceDecoupling(two_link, PLANE, force_axes=(1,)).options.force_axes == (1,)
    assert HybridTask(PLANE, ("z",)).force_rows == (1,)


def test_scalar_conversion_keeps_the_checked_options():
    iiwa, _ = make_plant("iiwa14")
    osc = OperationalSpaceController(iiwa, OperationalTask.pose(), kp=25.0, kv=7.0,
                                     posture_omega=None, posture_kp=4.0, posture_kv=3.0,
                                     force_axes=("z",),
                                     torque_limits=50.0, sampling_period=2e-3)
    converted = osc.ToAutoDiffXd()
    assert converted.options is osc.options
    np.testing.assert_array_equal(converted.gains[0], np.full(6, 25.0))
    np.testing.assert_array_equal(converted.gains[1], np.full(6, 7.0))
    np.testing.assert_array_equal(converted.options.posture_kp, np.full(7, 4.0))
    np.testing.assert_array_equal(converted.torque_limits, np.full(7, 50.0))
    assert converted.sampling_period == 2e-3
    assert converted.get_input_port_desired_force().size() == 1
    with pytest.raises(TypeError, match="posture_omga"):
        OperationalSpaceDecoupling(iiwa, posture_omga=3.0)


def test_posture_input_on_autodiff_matches_float():
    # a_0 = -k'_p0 (q - q_0) - k'_v0 q' with q_0 from the desired_posture input, on both scalars.
    model, _ = make_plant("iiwa14")
    osc = OperationalSpaceController(model, OperationalTask.pose(), omega=10.0, posture_omega=4.0)
    x = np.concatenate([[0.1, 0.6, 0.2, -1.2, 0.3, 0.9, 0.1], np.full(7, 0.2)])
    q0 = np.array([0.3, 0.2, -0.1, -1.0, 0.2, 0.5, 0.0])
    taus = []
    for system in (osc, osc.ToAutoDiffXd()):
        context = system.CreateDefaultContext()
        system.get_input_port_estimated_state().FixValue(context, x)
        system.get_input_port_X_WE_desired().FixValue(context, pose([0.5, 0.1, 0.6]))
        system.get_input_port_desired_posture().FixValue(context, q0)
        tau = system.get_output_port_generalized_force().Eval(context)
        taus.append([t.value() if hasattr(t, "value") else t for t in tau])
    np.testing.assert_allclose(taus[1], taus[0], rtol=1e-10)
