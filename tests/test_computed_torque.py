# Tests of the computed-torque controller (Fig 7.19): decoupled error dynamics, poles, model errors, Drake's controller.
"""Tests of :mod:`drake_manip.control.computed_torque`.

Expected values: the closed-form solution of each joint's
e'' + k'_v e' + k'_p e = 0 (7.68), the designed poles
-zeta omega +- i omega sqrt(1 - zeta^2), an independent numpy RK4
integration of (7.65) with the hand-derived two-link dynamics, and Drake's
C++ ``InverseDynamicsController``.
"""

import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.controllers import InverseDynamics, InverseDynamicsController
from pydrake.systems.primitives import ConstantVectorSource, Linearize, MatrixGain

from drake_manip.control.computed_torque import (
    ComputedTorqueController,
    actuator_effort_limits,
    integral_authority_limit,
)
from drake_manip.robots.models import make_control_model, make_plant
from drake_manip.control.servo import UnitMassServo
from drake_manip.loops.simulation import LoopBuilder
from drake_manip.loops.trajectories import DesiredTrajectorySource, quintic_segment, set_point
from plants import two_link_hand_terms

DAMPING = (0.4, 0.25)


def closed_form_error(t, e0, de0, kp, kv):
    """Solution of e'' + kv e' + kp e = 0 with e(0) = e0, e'(0) = de0 (underdamped, kv^2 < 4 kp)."""
    a = kv / 2.0
    wd = math.sqrt(kp - a * a)
    return np.exp(-a * t) * (e0 * np.cos(wd * t) + (de0 + a * e0) / wd * np.sin(wd * t))


def tracking_loop(controller, plant, trajectory, *, publish_period=None):
    loop = LoopBuilder("computed torque")
    loop.add("plant", plant)
    ct = loop.add("controller", controller)
    source = loop.add("q_d(t)", DesiredTrajectorySource(trajectory))
    loop.connect(plant.get_state_output_port(), ct.get_input_port_estimated_state())
    loop.connect(source.get_output_port_desired_state(), ct.get_input_port_desired_state())
    loop.connect(source.get_output_port_desired_acceleration(),
                 ct.get_input_port_desired_acceleration())
    loop.connect(ct.get_output_port_actuation(), plant.get_actuation_input_port())
    loop.log("state", plant.get_state_output_port(), publish_period=publish_period)
    loop.log("desired", source.get_output_port_desired_state(), publish_period=publish_period)
    loop.log("u", ct.get_output_port_actuation())
    return loop.build(plant)


OMEGA = np.array([6.0, 9.0])
ZETA = np.array([0.5, 0.3])
KP, KV = OMEGA**2, 2 * ZETA * OMEGA


def test_perfect_model_gives_each_joint_its_own_error_dynamics():
    plant, _ = make_plant("two_link_arm", damping=DAMPING)
    model, _ = make_plant("two_link_arm", damping=DAMPING)
    q0, q1 = np.array([-0.4, 0.9]), np.array([0.8, -0.5])
    trajectory = quintic_segment(0.0, 1.5, q0, q1)
    ct = ComputedTorqueController(model, omega=OMEGA, zeta=ZETA)
    loop = tracking_loop(ct, plant, trajectory)
    e0, de0 = np.array([0.15, -0.2]), np.array([0.5, 1.0])
    result = loop.simulate(2.5, positions=q0 + e0, velocities=de0, integrator="runge_kutta5",
                           accuracy=1e-11)
    x, xd, t = result["state"].values, result["desired"].values, result["state"].time
    for i in range(2):
        e = x[:, i] - xd[:, i]
        np.testing.assert_allclose(e, closed_form_error(t, e0[i], de0[i], KP[i], KV[i]), atol=1e-6)


def test_error_of_one_joint_does_not_disturb_the_other():
    """With only joint 1 off its trajectory, joint 2's error stays zero (decoupling, 7.66)."""
    plant, _ = make_plant("two_link_arm")
    ct = ComputedTorqueController(make_plant("two_link_arm")[0], omega=OMEGA, zeta=ZETA)
    q0 = np.array([0.2, 1.0])
    loop = tracking_loop(ct, plant, quintic_segment(0.0, 1.0, q0, q0 + [1.0, -1.0]))
    result = loop.simulate(1.5, positions=q0 + [0.3, 0.0], integrator="runge_kutta5",
                           accuracy=1e-11)
    e2 = result["state"].values[:, 1] - result["desired"].values[:, 1]
    assert np.max(np.abs(e2)) < 1e-6
    e1 = result["state"].values[:, 0] - result["desired"].values[:, 0]
    assert np.max(np.abs(e1)) == pytest.approx(0.3, abs=1e-9)


def test_linearized_closed_loop_has_the_designed_poles():
    plant, _ = make_plant("two_link_arm", damping=DAMPING)
    ct = ComputedTorqueController(make_plant("two_link_arm", damping=DAMPING)[0],
                                  omega=OMEGA, zeta=ZETA)
    loop = LoopBuilder("linearize")
    loop.add("plant", plant)
    loop.add("controller", ct)
    q_d = np.array([0.3, -0.7])
    goal = loop.add("goal", ConstantVectorSource(np.concatenate([q_d, [0.0, 0.0]])))
    loop.connect(plant.get_state_output_port(), ct.get_input_port_estimated_state())
    loop.connect(goal.get_output_port(), ct.get_input_port_desired_state())
    loop.connect(ct.get_output_port_actuation(), plant.get_actuation_input_port())
    closed = loop.build(plant)
    context = closed.create_context(positions=q_d, velocities=[0.0, 0.0])
    linear = Linearize(closed.diagram, context)
    poles = np.sort_complex(np.linalg.eigvals(linear.A()))
    designed = []
    for w, z in zip(OMEGA, ZETA):
        designed += [complex(-z * w, s * w * math.sqrt(1 - z * z)) for s in (-1, 1)]
    designed = np.sort_complex(np.array(designed))
    np.testing.assert_allclose(poles, designed, atol=1e-9)


def rk4(f, x0, t_end, dt):
    x, t, out = np.array(x0, dtype=float), 0.0, [np.array(x0, dtype=float)]
    steps = int(round(t_end / dt))
    for k in range(steps):
        t = k * dt
        k1 = f(t, x)
        k2 = f(t + dt / 2, x + dt / 2 * k1)
        k3 = f(t + dt / 2, x + dt / 2 * k2)
        k4 = f(t + dt, x + dt * k3)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        out.append(x)
    return np.arange(steps + 1) * dt, np.array(out)


def test_wrong_control_model_follows_7_65():
    """Masses 20% high and friction left out: q'' = M^-1 [M^ tau' + (v^ - v) + (g^ - g)] - M^-1 b q'."""
    plant, _ = make_plant("two_link_arm", damping=DAMPING)
    model, loaded = make_control_model("two_link_arm", mass_scale=1.2, include_damping=False,
                                       damping=DAMPING)
    assert loaded.params.m1 == pytest.approx(2.4) and loaded.params.damping == (0.0, 0.0)
    q0, q1 = np.array([-0.3, 0.6]), np.array([0.9, -0.4])
    trajectory = quintic_segment(0.0, 1.0, q0, q1)
    ct = ComputedTorqueController(model, omega=OMEGA, zeta=ZETA)
    loop = tracking_loop(ct, plant, trajectory, publish_period=1e-2)
    x0 = np.concatenate([q0 + [0.1, -0.1], [0.0, 0.5]])
    result = loop.simulate(1.6, positions=x0[:2], velocities=x0[2:], integrator="runge_kutta5",
                           accuracy=1e-11)

    velocity, acceleration = trajectory.derivative(1), trajectory.derivative(2)
    b = np.array(DAMPING)

    def f(t, x):
        q, w = x[:2], x[2:]
        if t <= 1.0:
            qd = trajectory.value(t).ravel()
            wd, ad = velocity.value(t).ravel(), acceleration.value(t).ravel()
        else:
            qd, wd, ad = q1, np.zeros(2), np.zeros(2)
        tau_prime = ad - KV * (w - wd) - KP * (q - qd)
        M, v, g = two_link_hand_terms(q, w, 2.0, 1.0)
        Mh, vh, gh = two_link_hand_terms(q, w, 2.4, 1.2)
        rhs = Mh @ tau_prime + (vh - v) + (gh - g) - b * w
        return np.concatenate([w, np.linalg.solve(M, rhs)])

    t, predicted = rk4(f, x0, 1.6, 1e-3)
    samples = result["state"]
    np.testing.assert_allclose(samples.time, t[::10], atol=1e-12)
    simulated = samples.values
    predicted, t = predicted[::10], t[::10]
    np.testing.assert_allclose(simulated, predicted, atol=1e-6)
    # The model error is visible: the tracking is not the perfect-model one.
    perfect = np.stack([closed_form_error(t, 0.1, 0.0, KP[0], KV[0]),
                        closed_form_error(t, -0.1, 0.5, KP[1], KV[1])], axis=1)
    desired = result["desired"].values[:, :2]
    assert np.max(np.abs(simulated[:, :2] - desired - perfect)) > 1e-2


@pytest.mark.parametrize("with_integral", [False, True])
def test_same_output_as_drakes_inverse_dynamics_controller(with_integral):
    plant, _ = make_plant("two_link_arm", damping=DAMPING)
    ki = np.array([3.0, 5.0]) if with_integral else np.zeros(2)
    ours = ComputedTorqueController(plant, kp=KP, kv=KV, ki=ki if with_integral else None)
    drake = InverseDynamicsController(plant, KP, ki, KV, True)
    rng = np.random.default_rng(19)
    for _ in range(5):
        x, xd = rng.uniform(-2, 2, 4), rng.uniform(-2, 2, 4)
        a, z = rng.uniform(-3, 3, 2), rng.uniform(-1, 1, 2)
        c1, c2 = ours.CreateDefaultContext(), drake.CreateDefaultContext()
        for system, context in ((ours, c1), (drake, c2)):
            system.get_input_port_estimated_state().FixValue(context, x)
            system.get_input_port_desired_state().FixValue(context, xd)
            system.get_input_port_desired_acceleration().FixValue(context, a)
        # Drake integrates q_d - q, the servo q - q_d.
        c2.SetContinuousState(-z)
        if with_integral:
            c1.SetContinuousState(z)
        np.testing.assert_allclose(ours.get_output_port_generalized_force().Eval(c1),
                                   drake.get_output_port_generalized_force().Eval(c2), atol=1e-9)
        np.testing.assert_allclose(ours.get_output_port_actuation().Eval(c1),
                                   drake.get_output_port_control().Eval(c2), atol=1e-9)


def test_effort_limits_saturate_the_command():
    limits = (20.0, 8.0)
    plant, _ = make_plant("two_link_arm", effort_limit=limits, plane="horizontal")
    np.testing.assert_array_equal(actuator_effort_limits(plant), limits)
    ct = ComputedTorqueController(plant, omega=10.0, effort_limits="model")
    free = ComputedTorqueController(plant, omega=10.0)
    np.testing.assert_array_equal(ct.effort_limits, limits)
    for x, xd in (([0.0, 0.0, 0.0, 0.0], [2.0, -2.0, 0.0, 0.0]),
                  ([0.1, 0.2, 0.0, 0.0], [0.1, 0.2, 0.0, 0.0])):
        contexts = []
        for system in (ct, free):
            context = system.CreateDefaultContext()
            system.get_input_port_estimated_state().FixValue(context, x)
            system.get_input_port_desired_state().FixValue(context, xd)
            contexts.append(context)
        raw = free.get_output_port_actuation().Eval(contexts[1])
        expected = np.clip(raw, -np.array(limits), np.array(limits))
        saturating = bool(np.any(np.abs(raw) > limits))
        assert saturating == (x != xd)
        np.testing.assert_allclose(ct.get_output_port_actuation().Eval(contexts[0]), expected,
                                   atol=1e-12)
        np.testing.assert_allclose(ct.get_output_port_generalized_force().Eval(contexts[0]),
                                   expected, atol=1e-12)


def test_integral_authority_limit_closed_form():
    plant, _ = make_plant("two_link_arm", effort_limit=(30.0, 10.0))
    bound = integral_authority_limit(plant, (30.0, 10.0), (4.0, 0.0))
    # M at q = 0 (arm stretched): m11 = 2 + 1 * (1 + 1 + 2) = 6.
    np.testing.assert_allclose(bound, [30.0 / (4.0 * 6.0), np.inf])


def test_integral_does_not_wind_up_against_the_limits():
    """A 2 rad step saturates joint 1 for most of a second; the PID integral stays bounded."""
    limits = np.array([20.0, 15.0])
    ki = np.array([20.0, 20.0])
    runs = {}
    for name, anti_windup in (("clamped", True), ("free", False)):
        model, _ = make_plant("two_link_arm", plane="horizontal", effort_limit=limits)
        ct = ComputedTorqueController(model, omega=6.0, zeta=1.0, ki=ki, effort_limits="model",
                                      anti_windup=anti_windup)
        plant, _ = make_plant("two_link_arm", plane="horizontal", effort_limit=limits)
        loop = tracking_loop(ct, plant, set_point([2.0, 1.0]))
        context = loop.create_context(positions=[0.0, 1.0])
        simulator = Simulator(loop.diagram, context)
        servo_context = ct.servo.GetMyContextFromRoot(context)
        ct_context = ct.GetMyContextFromRoot(context)
        plant_context = plant.GetMyContextFromRoot(context)
        integral, q1, u_max = [], [], 0.0
        for t in np.linspace(0.0, 3.0, 301)[1:]:
            simulator.AdvanceTo(t)
            integral.append(servo_context.get_continuous_state_vector().CopyToVector())
            q1.append(plant.GetPositions(plant_context)[0])
            u = ct.get_output_port_actuation().Eval(ct_context)
            assert np.all(np.abs(u) <= limits + 1e-12)
            u_max = max(u_max, float(np.max(np.abs(u) / limits)))
        runs[name] = dict(integral=np.array(integral), overshoot=max(q1) - 2.0, u_max=u_max,
                          bound=ct.integral_limit)
    bound = runs["clamped"]["bound"]
    # M11 at the default q = 0 is 6, so z_max,1 = 20 / (20 * 6).
    assert bound[0] == pytest.approx(20.0 / (20.0 * 6.0))
    assert runs["free"]["bound"] is None
    # The continuous integral may pass the clamp by one integration step; the law uses the clamp.
    assert np.max(np.abs(runs["clamped"]["integral"][:, 0])) <= bound[0] * (1 + 1e-3)
    # Without anti-windup the same step winds the integral far past that bound ...
    assert np.max(np.abs(runs["free"]["integral"][:, 0])) > 3 * bound[0]
    # ... the actuators saturated in both runs ...
    assert runs["clamped"]["u_max"] == pytest.approx(1.0)
    assert runs["free"]["u_max"] == pytest.approx(1.0)
    # ... and the wound-up integral overshoots the goal many times further.
    assert runs["free"]["overshoot"] > 5 * runs["clamped"]["overshoot"] > 0


def test_sampled_controller_holds_the_law_of_the_sample():
    plant, _ = make_plant("two_link_arm")
    sampled = ComputedTorqueController(plant, omega=OMEGA, zeta=ZETA, sampling_period=0.01)
    continuous = ComputedTorqueController(plant, omega=OMEGA, zeta=ZETA)
    x, xd, a = np.array([0.1, 0.2, 0.3, -0.4]), np.array([0.5, 0.0, 0.1, 0.2]), np.array([1.0, -1.0])
    contexts = []
    for system in (sampled, continuous):
        context = system.CreateDefaultContext()
        system.get_input_port_estimated_state().FixValue(context, x)
        system.get_input_port_desired_state().FixValue(context, xd)
        system.get_input_port_desired_acceleration().FixValue(context, a)
        contexts.append(context)
    assert sampled.sampling_period == 0.01
    np.testing.assert_array_equal(sampled.get_output_port_actuation().Eval(contexts[0]), [0, 0])
    Simulator(sampled, contexts[0]).AdvanceTo(0.005)
    np.testing.assert_allclose(sampled.get_output_port_actuation().Eval(contexts[0]),
                               continuous.get_output_port_actuation().Eval(contexts[1]), atol=1e-12)


def test_sampled_loop_tracks_with_the_designed_dynamics_at_a_fast_rate():
    """At 1 kHz with omega = 6-9 rad/s (far below omega_s / 5) the error stays near (7.68)'s."""
    plant, _ = make_plant("two_link_arm")
    ct = ComputedTorqueController(make_plant("two_link_arm")[0], omega=OMEGA, zeta=ZETA,
                                  sampling_period=1e-3)
    q0 = np.array([0.2, 0.4])
    loop = tracking_loop(ct, plant, quintic_segment(0.0, 1.0, q0, q0))
    result = loop.simulate(1.0, positions=q0 + [0.1, -0.1], integrator="runge_kutta3",
                           accuracy=1e-8, max_step=1e-3)
    t = result["state"].time
    e = result["state"].values[:, :2] - result["desired"].values[:, :2]
    for i, e0 in enumerate((0.1, -0.1)):
        assert np.max(np.abs(e[:, i] - closed_form_error(t, e0, 0.0, KP[i], KV[i]))) < 5e-3


def test_accessors_and_ports():
    plant, _ = make_plant("two_link_arm")
    ct = ComputedTorqueController(plant, omega=5.0, zeta=0.8, ki=1.0)
    for name in ("estimated_state", "desired_state", "desired_acceleration"):
        assert getattr(ct, f"get_input_port_{name}")().get_name() == name
    assert ct.get_output_port_generalized_force().size() == 2
    assert ct.get_output_port_actuation().get_name() == "actuation"
    kp, kv, ki = ct.gains
    np.testing.assert_allclose(kp, 25.0)
    np.testing.assert_allclose(kv, 8.0)
    np.testing.assert_allclose(ki, 1.0)
    assert ct.control_model is plant and ct.saturation is None and ct.integral_limit is None
    assert ct.ToAutoDiffXd() is not None


def test_bad_arguments():
    plant, _ = make_plant("two_link_arm")
    with pytest.raises(ValueError, match="omega must be positive"):
        ComputedTorqueController(plant, omega=-1.0)
    with pytest.raises(ValueError, match="effort_limits must be None, 'model'"):
        ComputedTorqueController(plant, omega=1.0, effort_limits="max")
    with pytest.raises(ValueError, match="effort_limits must be a scalar or have length 2"):
        ComputedTorqueController(plant, omega=1.0, effort_limits=[1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="effort_limits must be positive"):
        ComputedTorqueController(plant, omega=1.0, effort_limits=[1.0, 0.0])
    with pytest.raises(ValueError, match="control_model must be a MultibodyPlant"):
        ComputedTorqueController(None, omega=1.0)


def test_effort_limits_need_a_fully_actuated_model():
    plant, _ = make_plant("flexible_joint")
    with pytest.raises(ValueError, match="effort_limits need a fully actuated control_model"):
        ComputedTorqueController(plant, omega=1.0, effort_limits="model")
    ct = ComputedTorqueController(plant, omega=1.0)
    with pytest.raises(RuntimeError, match="not fully actuated"):
        ct.get_output_port_actuation()


def test_servo_is_drakes_matrix_gain_without_an_integral_and_the_leaf_system_with_one():
    plant, _ = make_plant("two_link_arm")
    x, xd, a = np.array([0.1, 0.2, 0.3, -0.4]), np.array([0.5, 0.0, 0.1, 0.2]), np.array([1.0, -1.0])
    for kwargs in (dict(), dict(ki=0.0), dict(ki=[0.0, 0.0]), dict(sampling_period=1e-3)):
        ct = ComputedTorqueController(plant, omega=OMEGA, zeta=ZETA, **kwargs)
        assert isinstance(ct.servo, MatrixGain)
        assert isinstance(ct.decoupling, InverseDynamics)
        assert ct.num_continuous_states() == 0
        np.testing.assert_allclose(ct.gains[0], KP)
        np.testing.assert_array_equal(ct.gains[2], [0.0, 0.0])
        # The blocks named by servo and decoupling compute tau' (7.67) and tau (7.64).
        context = ct.CreateDefaultContext()
        ct.get_input_port_estimated_state().FixValue(context, x)
        ct.get_input_port_desired_state().FixValue(context, xd)
        ct.get_input_port_desired_acceleration().FixValue(context, a)
        tau_prime = a - KV * (x[2:] - xd[2:]) - KP * (x[:2] - xd[:2])
        np.testing.assert_allclose(
            ct.servo.get_output_port().Eval(ct.servo.GetMyContextFromRoot(context)), tau_prime,
            atol=1e-12)
        law_context = ct.decoupling.GetMyContextFromRoot(context)
        np.testing.assert_allclose(
            ct.decoupling.get_input_port_desired_acceleration().Eval(law_context), tau_prime,
            atol=1e-12)
    ct = ComputedTorqueController(plant, omega=OMEGA, zeta=ZETA, ki=[0.0, 2.0])
    assert isinstance(ct.servo, UnitMassServo)
    assert ct.num_continuous_states() == 2


def test_seven_dof_closed_loop_linearizes_to_the_designed_poles():
    """iiwa14 under computed torque with its own model: 7 decoupled e'' + k'_v e' + k'_p e = 0 (7.68)."""
    omega = np.linspace(4.0, 10.0, 7)
    zeta = np.linspace(0.3, 0.9, 7)
    plant, _ = make_plant("iiwa14")
    ct = ComputedTorqueController(make_plant("iiwa14")[0], omega=omega, zeta=zeta)
    loop = LoopBuilder("linearize 7-DOF")
    loop.add("plant", plant)
    loop.add("controller", ct)
    q_d = np.array([0.1, 0.6, -0.2, -1.2, 0.3, 0.8, 0.0])
    goal = loop.add("goal", ConstantVectorSource(np.concatenate([q_d, np.zeros(7)])))
    loop.connect(plant.get_state_output_port(), ct.get_input_port_estimated_state())
    loop.connect(goal.get_output_port(), ct.get_input_port_desired_state())
    loop.connect(ct.get_output_port_actuation(), plant.get_actuation_input_port())
    closed = loop.build(plant)
    context = closed.create_context(positions=q_d, velocities=np.zeros(7))
    poles = np.sort_complex(np.linalg.eigvals(Linearize(closed.diagram, context).A()))
    designed = []
    for w, z in zip(omega, zeta):
        designed += [complex(-z * w, s * w * math.sqrt(1 - z * z)) for s in (-1, 1)]
    np.testing.assert_allclose(poles, np.sort_complex(np.array(designed)), atol=1e-9)
