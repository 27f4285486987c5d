# Tests of conditional integration, the anti-windup driven by the actuator's saturation (7.43).
"""Conditional integration in :class:`~drake_manip.control.servo.UnitMassServo`.

The PID term -k'_i z of f' (7.43) enters the force as -alpha k'_i z with
alpha > 0, and dz/dt = e, so integrating moves f by -alpha k'_i e dt: it pushes
a saturated force further out exactly when f k'_i e < 0.  Conditional
integration stops z then, and only then.
"""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import InputPortSelection, OutputPortSelection
from pydrake.systems.primitives import Linearize

from drake_manip.control.servo import UnitMassServo
from drake_manip.figures.disturbance_rejection import (GOAL, MASS, SATURATION_LIMIT, build_saturated_pid,
                                                       pid_gains, recovery_time)
from drake_manip.loops.one_dof import build_one_dof_loop
from drake_manip.robots.disturbance import Step

LIMIT, KI = 20.0, 2.0


def _servo(**kwargs):
    return UnitMassServo(1, kp=4.0, kv=4.0, ki=KI, anti_windup="conditional", effort_limit=LIMIT,
                         **kwargs)


def _fix(servo, force, x=0.0, x_d=1.0):
    context = servo.CreateDefaultContext()
    servo.get_input_port_estimated_state().FixValue(context, [x, 0.0])
    servo.get_input_port_desired_state().FixValue(context, [x_d, 0.0])
    servo.get_input_port_commanded_force().FixValue(context, [force])
    return context


# e = x - x_d = -1: integrating drives f up (-k'_i e > 0).
@pytest.mark.parametrize("force, rate", [
    (25.0, 0.0),    # beyond +f_max and pushed further up: stopped
    (LIMIT, 0.0),   # at the limit, pushed outward: stopped
    (-25.0, -1.0),  # beyond -f_max, the integral pulls it back: integrates e
    (10.0, -1.0),   # within the limit: integrates e
])
def test_continuous_integral_stops_only_when_pushing_a_saturated_force(force, rate):
    servo = _servo()
    derivatives = servo.AllocateTimeDerivatives()
    servo.CalcTimeDerivatives(_fix(servo, force), derivatives)
    assert derivatives.CopyToVector()[0] == rate


@pytest.mark.parametrize("force, step", [(25.0, 0.0), (-25.0, -1.0), (0.0, -1.0)])
def test_sampled_integral_stops_only_when_pushing_a_saturated_force(force, step):
    h = 0.01
    servo = _servo(sampling_period=h)
    context = _fix(servo, force)
    simulator = Simulator(servo, context)
    simulator.Initialize()
    simulator.AdvanceTo(2.5 * h)  # periodic samples at t = 0, h, 2h: z = 3 h e unless stopped
    z = context.get_discrete_state(1).CopyToVector()[0]
    assert z == pytest.approx(3 * h * step, abs=1e-15)


def test_commanded_acceleration_does_not_depend_on_the_force_input():
    servo = _servo()
    force = servo.get_input_port_commanded_force().get_index()
    out = servo.get_output_port_commanded_acceleration().get_index()
    assert not servo.HasDirectFeedthrough(force, out)
    assert servo.HasDirectFeedthrough(servo.get_input_port_estimated_state().get_index(), out)


def test_autodiff_keeps_conditional_integration():
    ad = _servo().ToAutoDiffXd()
    assert ad.anti_windup == "conditional"
    assert ad.effort_limit.tolist() == [LIMIT]
    assert ad.get_input_port_commanded_force().size() == 1


@pytest.mark.parametrize("kwargs, message", [
    (dict(ki=1.0, anti_windup="conditional"), "effort_limit"),
    (dict(anti_windup="conditional", effort_limit=10.0), "ki"),
    (dict(ki=1.0, effort_limit=10.0), "effort_limit"),
    (dict(ki=1.0, anti_windup="back-calculation"), "anti_windup"),
    (dict(ki=1.0, anti_windup="conditional", effort_limit=-1.0), "effort_limit"),
])
def test_bad_arguments(kwargs, message):
    with pytest.raises(ValueError, match=message):
        UnitMassServo(1, omega=2.0, **kwargs)


def test_clamping_servo_has_no_force_input():
    servo = UnitMassServo(1, omega=2.0, ki=1.0, integral_limit=0.5)
    assert servo.anti_windup == "clamp" and servo.num_input_ports() == 3
    with pytest.raises(RuntimeError, match="commanded_force"):
        servo.get_input_port_commanded_force()


def test_loop_refuses_conditional_integration_without_an_integral():
    with pytest.raises(ValueError, match="anti_windup"):
        build_one_dof_loop(controller="servo", omega=4.0, anti_windup="conditional")
    with pytest.raises(ValueError, match="anti_windup"):
        build_one_dof_loop(controller="pd", omega=4.0, anti_windup="conditional")


def test_unsaturated_loop_is_the_plain_pid():
    # With f far below f_max the condition never holds: the same PID law (7.43) as without anti-windup.
    kp1, kv1, ki1 = pid_gains(8.0, 1.0)
    runs = {}
    for anti_windup in ("clamp", "conditional"):
        loop = build_one_dof_loop(controller="servo", plant_params=dict(mass=MASS, effort_limit=1e6),
                                  kp=kp1, kv=kv1, ki=ki1, anti_windup=anti_windup, desired=GOAL,
                                  disturbance=(Step(0.1, 4.0),))
        runs[anti_windup] = loop.simulate(1.0, positions=[0.0], velocities=[0.0],
                                          integrator="runge_kutta5", accuracy=1e-10)["state"]
    t = runs["clamp"].time
    np.testing.assert_allclose(runs["conditional"].at(t)[:, 0], runs["clamp"]["x"], atol=1e-8)


def test_conditional_integration_recovers_sooner_from_a_saturated_start():
    # The servo first asks for m k'_p x_d = 2 * 192 * 0.5 = 192 N, far beyond f_max = 20 N.
    kp1, _, _ = pid_gains(8.0, 1.0)
    assert MASS * kp1 * GOAL > SATURATION_LIMIT
    settings = dict(integrator="runge_kutta5", accuracy=1e-9)
    band = 0.01 * GOAL
    times, finals = {}, {}
    for anti_windup in ("clamp", "conditional"):
        s = build_saturated_pid(8.0, 1.0, anti_windup).simulate(
            4.0, positions=[0.0], velocities=[0.0], **settings)["state"]
        times[anti_windup] = recovery_time(s.time, s["x"] - GOAL, band)
        finals[anti_windup] = s["x"][-1] - GOAL
    assert times["conditional"] < times["clamp"] < 4.0
    # Either way the PID rests at e = 0 under the constant disturbance (7.45).
    assert abs(finals["clamp"]) < 1e-6 and abs(finals["conditional"]) < 1e-6


def test_recovery_time():
    t = np.linspace(0.0, 1.0, 11)
    e = np.array([1.0, 0.5, -0.3, 0.05, 0.2, 0.01, 0.0, -0.01, 0.0, 0.0, 0.0])
    assert recovery_time(t, e, 0.1) == pytest.approx(0.5)
    assert recovery_time(t, np.zeros(11), 0.1) == 0.0
    assert recovery_time(t, np.ones(11), 0.1) == float("inf")


def test_conditional_loop_linearizes_to_the_pid_characteristic_polynomial():
    # Unsaturated at rest: Linearize (AutoDiffXd) gives s^3 + k'_v s^2 + k'_p s + k'_i (7.45).
    kp1, kv1, ki1 = pid_gains(8.0, 1.0)
    loop = build_one_dof_loop(controller="servo", plant_params=dict(mass=MASS), kp=kp1, kv=kv1,
                              ki=ki1, anti_windup="conditional", desired=GOAL)
    context = loop.create_context(positions=[GOAL], velocities=[0.0])
    linear = Linearize(loop.diagram, context, InputPortSelection.kNoInput,
                       OutputPortSelection.kNoOutput)
    np.testing.assert_allclose(np.real(np.poly(np.linalg.eigvals(linear.A()))),
                               [1.0, kv1, kp1, ki1], rtol=1e-9)
