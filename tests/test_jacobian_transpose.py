# Tests of Jacobian-transpose potential-field control (Fig 7.2): torque law, energy decrease, poles.
"""Tests of :mod:`drake_manip.control.jacobian_transpose`.

Expected values: the two-link arm's kinematics, energies and Jacobian in
closed form (point masses, l1 = l2 = 1), the dissipation equation
dE/dt = -x'^T K_v x' (7.74), and the closed-loop poles of the linearization
M dq'' = -J^T K_p J dq - J^T K_v J dq' computed with numpy.
"""

import math

import numpy as np
import pytest
from pydrake.systems.primitives import ConstantVectorSource, Linearize

from drake_manip.control.jacobian_transpose import JacobianTransposeController
from drake_manip.robots.models import make_control_model, make_plant
from drake_manip.loops.simulation import LoopBuilder
from drake_manip.control.task_space import OperationalTask
from plants import two_link_points as fk, two_link_tip_jacobian as jacobian

G0 = 9.81
M1, M2 = 2.0, 1.0
PLANE_TASK = OperationalTask(axes=("x", "z"))
IDENTITY_POSE = np.array([1.0, 0.0, 0.0, 0.0])


def energies(q, v, goal, kp):
    """(K, V_gravity, V_goal) of the two-link arm in closed form."""
    p1, p2 = fk(q)
    v1 = np.array([-math.sin(q[0]), math.cos(q[0])]) * v[0]
    v2 = jacobian(q) @ v
    K = 0.5 * M1 * v1 @ v1 + 0.5 * M2 * v2 @ v2
    Vg = G0 * (M1 * p1[1] + M2 * p2[1])
    e = p2 - goal
    return K, Vg, 0.5 * e @ (kp * e)


def goal_pose(p):
    return np.concatenate([IDENTITY_POSE, p])


def jt_loop(plant, controller, goal):
    loop = LoopBuilder("Jacobian transpose")
    loop.add("plant", plant)
    jt = loop.add("controller", controller)
    source = loop.add("x_goal", ConstantVectorSource(goal))
    loop.connect(plant.get_state_output_port(), jt.get_input_port_estimated_state())
    loop.connect(source.get_output_port(), jt.get_input_port_X_WE_desired())
    loop.connect(jt.get_output_port_actuation(), plant.get_actuation_input_port())
    loop.log("state", plant.get_state_output_port())
    loop.log("V_goal", jt.get_output_port_goal_potential())
    return loop.build(plant)


def test_torque_is_jacobian_transpose_of_the_spring_damper_force():
    model, _ = make_plant("two_link_arm")
    kp, kv = np.array([40.0, 25.0]), np.array([6.0, 4.0])
    jt = JacobianTransposeController(model, PLANE_TASK, kp=kp, kv=kv, gravity_compensation=True)
    context = jt.CreateDefaultContext()
    q, v = np.array([0.4, 0.9]), np.array([-0.7, 1.3])
    goal = np.array([0.8, 1.1])
    jt.get_input_port_estimated_state().FixValue(context, np.concatenate([q, v]))
    jt.get_input_port_X_WE_desired().FixValue(context, goal_pose([goal[0], 0.0, goal[1]]))
    J = jacobian(q)
    F = -kp * (fk(q)[1] - goal) - kv * (J @ v)
    g = G0 * np.array([(M1 + M2) * math.cos(q[0]) + M2 * math.cos(q[0] + q[1]),
                       M2 * math.cos(q[0] + q[1])])
    np.testing.assert_allclose(jt.get_output_port_generalized_force().Eval(context), J.T @ F + g,
                               rtol=1e-12, atol=1e-12)
    e = fk(q)[1] - goal
    np.testing.assert_allclose(jt.get_output_port_goal_potential().Eval(context)[0],
                               0.5 * e @ (kp * e), rtol=1e-12)
    # The same law on AutoDiffXd.
    jt_ad = jt.ToAutoDiffXd()
    c_ad = jt_ad.CreateDefaultContext()
    jt_ad.get_input_port_estimated_state().FixValue(c_ad, np.concatenate([q, v]))
    jt_ad.get_input_port_X_WE_desired().FixValue(c_ad, goal_pose([goal[0], 0.0, goal[1]]))
    tau_ad = jt_ad.get_output_port_generalized_force().Eval(c_ad)
    np.testing.assert_allclose([t.value() for t in tau_ad], J.T @ F + g, rtol=1e-12)


@pytest.mark.parametrize("compensate", [False, True])
def test_two_link_energy_decreases_by_the_dissipated_power(compensate):
    # E = K + V_goal (+ V_gravity without compensation) never increases, and
    # E(0) - E(t) = integral of x'^T K_v x' dt (7.74).
    plant, _ = make_plant("two_link_arm")
    model, _ = make_plant("two_link_arm")
    kp, kv = np.array([60.0, 60.0]), np.array([8.0, 8.0])
    goal = np.array([0.6, 1.2])
    jt = JacobianTransposeController(model, PLANE_TASK, kp=kp, kv=kv,
                                     gravity_compensation=compensate)
    loop = jt_loop(plant, jt, goal_pose([goal[0], 0.0, goal[1]]))
    result = loop.simulate(4.0, positions=[-0.3, 1.2], velocities=[1.0, -0.5],
                           accuracy=1e-9, max_step=2e-3, integrator="runge_kutta5")
    x = result["state"].values
    t = result["state"].time
    E, power = [], []
    for q, v in zip(x[:, :2], x[:, 2:]):
        K, Vg, Vgoal = energies(q, v, goal, kp)
        E.append(K + Vgoal + (0.0 if compensate else Vg))
        xdot = jacobian(q) @ v
        power.append(xdot @ (kv * xdot))
    E, power = np.array(E), np.array(power)
    assert np.all(np.diff(E) <= 1e-8 * abs(E[0]))
    assert E[0] - E[-1] > 5.0  # J: most of the initial kinetic and spring energy
    dissipated = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(t))])
    # (trapezoidal quadrature over 2 ms steps: about 1e-4 relative)
    np.testing.assert_allclose(E[0] - E, dissipated, atol=5e-4 * (E[0] - E[-1]))
    # V_goal from the controller's own output agrees with the closed form.
    np.testing.assert_allclose(
        result["V_goal"].values[-1, 0], energies(x[-1, :2], x[-1, 2:], goal, kp)[2], rtol=1e-9)
    if compensate:  # the gravity-free spring-damper comes to rest at the goal
        np.testing.assert_allclose(fk(x[-1, :2])[1], goal, atol=1e-3)


def test_seven_dof_energy_never_increases():
    plant, _ = make_plant("iiwa14", damping=0.0)
    model, _ = make_plant("iiwa14", damping=0.0)
    task = OperationalTask.position()
    kp, kv = 400.0, 40.0
    jt = JacobianTransposeController(model, task, kp=kp, kv=kv, gravity_compensation=True,
                                     joint_damping=0.5)
    goal = np.array([0.5, 0.2, 0.6])
    loop = jt_loop(plant, jt, goal_pose(goal))
    q0 = np.array([0.2, 0.5, -0.3, -1.4, 0.4, 0.8, 0.1])
    result = loop.simulate(1.5, positions=q0, velocities=np.zeros(7), accuracy=1e-8,
                           max_step=5e-3)
    context = plant.CreateDefaultContext()
    E = []
    frame = plant.GetFrameByName("end_effector")
    for q, v in zip(result["state"].values[:, :7], result["state"].values[:, 7:]):
        plant.SetPositions(context, q)
        M = plant.CalcMassMatrix(context)
        e = frame.CalcPoseInWorld(context).translation() - goal
        E.append(0.5 * v @ M @ v + 0.5 * kp * e @ e)
    E = np.array(E)
    assert np.all(np.diff(E) <= 1e-7 * E[0])
    assert E[-1] < 0.05 * E[0]


def test_linearized_closed_loop_has_the_spring_damper_poles():
    # About the goal (horizontal plane, no gravity): M dq'' + J^T K_v J dq' + J^T K_p J dq = 0.
    plant, _ = make_plant("two_link_arm", plane="horizontal")
    model, _ = make_plant("two_link_arm", plane="horizontal")
    task = OperationalTask(axes=("x", "y"))
    kp, kv = np.array([50.0, 30.0]), np.array([5.0, 9.0])
    q_star = np.array([0.3, 1.1])
    goal = np.array([math.cos(q_star[0]) + math.cos(q_star.sum()),
                     math.sin(q_star[0]) + math.sin(q_star.sum()), 0.0])
    jt = JacobianTransposeController(model, task, kp=kp, kv=kv)
    loop = jt_loop(plant, jt, goal_pose(goal))
    context = loop.create_context(positions=q_star, velocities=[0.0, 0.0])
    lin = Linearize(loop.diagram, context, equilibrium_check_tolerance=1e-9)
    c2 = math.cos(q_star[1])
    M = np.array([[M1 + M2 * (2 + 2 * c2), M2 * (1 + c2)], [M2 * (1 + c2), M2]])
    J = jacobian(q_star)
    A = np.block([[np.zeros((2, 2)), np.eye(2)],
                  [-np.linalg.solve(M, J.T @ np.diag(kp) @ J),
                   -np.linalg.solve(M, J.T @ np.diag(kv) @ J)]])
    expected = np.sort_complex(np.linalg.eigvals(A))
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(lin.A())), expected, atol=1e-8)


def test_imperfect_gravity_compensation_keeps_the_energy_of_the_difference():
    # With a 20 % heavy control model, E = K + V_goal + V_g - V^_g = K + V_goal - 0.2 V_g.
    plant, _ = make_plant("two_link_arm")
    model, _ = make_control_model("two_link_arm", mass_scale=1.2)
    kp, kv = np.array([80.0, 80.0]), np.array([10.0, 10.0])
    goal = np.array([0.9, 0.9])
    jt = JacobianTransposeController(model, PLANE_TASK, kp=kp, kv=kv, gravity_compensation=True)
    loop = jt_loop(plant, jt, goal_pose([goal[0], 0.0, goal[1]]))
    result = loop.simulate(2.0, positions=[0.2, 0.4], velocities=[0.0, 2.0],
                           accuracy=1e-9, max_step=5e-3, integrator="runge_kutta5")
    E = []
    for q, v in zip(result["state"].values[:, :2], result["state"].values[:, 2:]):
        K, Vg, Vgoal = energies(q, v, goal, kp)
        E.append(K + Vgoal - 0.2 * Vg)
    E = np.array(E)
    assert np.all(np.diff(E) <= 1e-8 * abs(E[0]))


def test_bad_arguments():
    model, _ = make_plant("two_link_arm")
    with pytest.raises(ValueError, match="kp must be a scalar or have length 2"):
        JacobianTransposeController(model, PLANE_TASK, kp=[1.0, 2.0, 3.0], kv=1.0)
    with pytest.raises(ValueError, match="kv must be non-negative"):
        JacobianTransposeController(model, PLANE_TASK, kp=1.0, kv=-1.0)
    with pytest.raises(ValueError, match="task.frame 'tool' is not a frame of the plant"):
        JacobianTransposeController(model, OperationalTask(frame="tool"), kp=1.0, kv=1.0)
    with pytest.raises(ValueError, match="task must be an OperationalTask"):
        JacobianTransposeController(model, "end_effector", kp=1.0, kv=1.0)
