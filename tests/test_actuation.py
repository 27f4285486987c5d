# Tests of the gear-reduction actuator and of gains designed through it (7.46-7.52).
"""Tests of :mod:`drake_manip.robots.actuation` and figure fig7_15's loop.

Expected values: the hand-derived M(q) of the two-link arm plus eta^2 I_m on
its diagonal (7.50), tau_L = eta tau_m - eta^2 b_m theta'_L (7.47, 7.48),
and the closed-form step response of I_eff x'' + (k_v + b_eff) x' + k_p x =
k_p x_d, written out here.
"""

import math

import numpy as np
import pytest

from drake_manip.robots.actuation import (
    GearReduction,
    actuator_gear_ratios,
    actuator_rotor_inertias,
    reflected_inertias,
)
from drake_manip.figures import gear_reduction
from drake_manip.robots import make_plant


def step_response(t, m, b, k, x_d):
    """x(t) of m x'' + b x' + k x = k x_d from rest at 0 (underdamped)."""
    a = b / (2 * m)
    wd = math.sqrt(k / m - a * a)
    return x_d * (1 - np.exp(-a * t) * (np.cos(wd * t) + a / wd * np.sin(wd * t)))


def test_reflected_inertia_appears_on_the_diagonal_of_M():
    eta, im = (120.0, 80.0), (3e-5, 5e-5)
    plant, _ = make_plant("two_link_arm", gear_ratio=eta, rotor_inertia=im)
    np.testing.assert_array_equal(actuator_gear_ratios(plant), eta)
    np.testing.assert_array_equal(actuator_rotor_inertias(plant), im)
    np.testing.assert_allclose(reflected_inertias(plant), [120.0**2 * 3e-5, 80.0**2 * 5e-5])
    context = plant.CreateDefaultContext()
    for q2 in (0.0, 0.7, 2.0):
        plant.SetPositions(context, [0.3, q2])
        c2 = math.cos(q2)
        M_link = np.array([[2 + (1 + 1 + 2 * c2), 1 + c2], [1 + c2, 1.0]])
        np.testing.assert_allclose(plant.CalcMassMatrix(context),
                                   M_link + np.diag([0.432, 0.32]), atol=1e-12)


def test_gear_reduction_output():
    plant, _ = make_plant("two_link_arm", gear_ratio=(100.0, 50.0), rotor_inertia=1e-4)
    gear = GearReduction(plant, motor_damping=(1e-3, 2e-3))
    np.testing.assert_array_equal(gear.gear_ratio, [100.0, 50.0])
    np.testing.assert_allclose(gear.reflected_damping, [10.0, 5.0])
    for system in (gear, gear.ToAutoDiffXd()):
        context = system.CreateDefaultContext()
        system.get_input_port_motor_torque().FixValue(context, [0.3, -0.2])
        system.get_input_port_estimated_state().FixValue(context, [0.1, 0.2, 1.5, -2.0])
        u = system.get_output_port_actuation().Eval(context)
        u = np.array([x.value() if hasattr(x, "value") else x for x in u])
        np.testing.assert_allclose(u, [100 * 0.3 - 10.0 * 1.5, 50 * -0.2 - 5.0 * -2.0], atol=1e-12)
    # Without motor damping the state input is not needed; a ratio equal to the plant's is accepted.
    undamped = GearReduction(plant, gear_ratio=(100.0, 50.0))
    context = undamped.CreateDefaultContext()
    undamped.get_input_port_motor_torque().FixValue(context, [1.0, 1.0])
    np.testing.assert_allclose(undamped.get_output_port_actuation().Eval(context), [100.0, 50.0])


def test_gear_ratio_comes_from_the_plant_and_a_different_one_is_refused():
    plant, _ = make_plant("two_link_arm", gear_ratio=(100.0, 50.0), rotor_inertia=1e-4)
    np.testing.assert_array_equal(GearReduction(plant).gear_ratio, [100.0, 50.0])
    with pytest.raises(ValueError, match=r"gear_ratio \[10.0, 20.0\] differs from the plant's "
                                         r"actuators' gear ratio \[100.0, 50.0\]"):
        GearReduction(plant, gear_ratio=(10.0, 20.0))
    with pytest.raises(ValueError, match=r"gear_ratio \[50.0, 50.0\] differs .* \[100.0, 50.0\]"):
        GearReduction(plant, gear_ratio=50.0)
    ungeared, _ = make_plant("two_link_arm")  # Drake's default ratio is 1
    np.testing.assert_array_equal(GearReduction(ungeared).gear_ratio, [1.0, 1.0])
    with pytest.raises(ValueError, match=r"gear_ratio \[30.0, 30.0\] differs .* \[1.0, 1.0\]"):
        GearReduction(ungeared, gear_ratio=30.0)


OMEGA, ZETA = 8.0, 0.5


def test_gains_with_reflected_inertia_give_the_designed_response():
    i_eff = gear_reduction.LINK_INERTIA + gear_reduction.GEAR_RATIO**2 * gear_reduction.ROTOR_INERTIA
    kp, kv = i_eff * OMEGA**2, i_eff * 2 * ZETA * OMEGA  # (7.51, 7.52)
    loop = gear_reduction.build(kp, kv)
    assert loop.info["effective_inertia"] == pytest.approx(i_eff, rel=1e-12)
    result = loop.simulate(3.0, positions=[0.0], integrator="runge_kutta5", accuracy=1e-10)
    s = result["state"]
    designed = step_response(s.time, 1.0, 2 * ZETA * OMEGA, OMEGA**2, gear_reduction.STEP)
    np.testing.assert_allclose(s["x"], designed, atol=1e-8)


def test_gains_without_reflected_inertia_do_not():
    i_l = gear_reduction.LINK_INERTIA
    i_eff = i_l + gear_reduction.GEAR_RATIO**2 * gear_reduction.ROTOR_INERTIA
    kp, kv = i_l * OMEGA**2, i_l * 2 * ZETA * OMEGA
    result = gear_reduction.build(kp, kv).simulate(3.0, positions=[0.0],
                                                   integrator="runge_kutta5", accuracy=1e-10)
    s = result["state"]
    designed = step_response(s.time, 1.0, 2 * ZETA * OMEGA, OMEGA**2, gear_reduction.STEP)
    actual = step_response(s.time, i_eff, kv, kp, gear_reduction.STEP)  # (7.50)
    np.testing.assert_allclose(s["x"], actual, atol=1e-8)
    assert np.max(np.abs(s["x"] - designed)) > 0.3 * gear_reduction.STEP


def test_motor_damping_is_reflected_as_eta_squared_b_m():
    i_eff = gear_reduction.LINK_INERTIA + gear_reduction.GEAR_RATIO**2 * gear_reduction.ROTOR_INERTIA
    kp, kv = i_eff * OMEGA**2, i_eff * 2 * ZETA * OMEGA
    b_m = 2e-6
    loop = gear_reduction.build(kp, kv, motor_damping=b_m)
    b_eff = gear_reduction.GEAR_RATIO**2 * b_m
    assert loop.info["effective_damping"] == pytest.approx(b_eff, rel=1e-12)
    s = loop.simulate(3.0, positions=[0.0], integrator="runge_kutta5", accuracy=1e-10)["state"]
    np.testing.assert_allclose(s["x"], step_response(s.time, i_eff, kv + b_eff, kp,
                                                     gear_reduction.STEP), atol=1e-8)


def test_bad_arguments():
    plant, _ = make_plant("two_link_arm")
    with pytest.raises(ValueError, match="motor_damping must be non-negative"):
        GearReduction(plant, motor_damping=-1.0)
    with pytest.raises(ValueError, match="gear_ratio must be positive"):
        GearReduction(plant, gear_ratio=(1.0, 0.0))
    with pytest.raises(ValueError, match="gear_ratio must be a scalar or have length 2"):
        GearReduction(plant, gear_ratio=(1.0, 1.0, 1.0))
    with pytest.raises(ValueError, match="plant must be a MultibodyPlant"):
        GearReduction(3)
    with pytest.raises(ValueError, match=r"TwoLinkParams.gear_ratio must be positive.*at index 1"):
        make_plant("two_link_arm", gear_ratio=(1.0, -2.0))
    with pytest.raises(ValueError, match=r"TwoLinkParams.rotor_inertia must be non-negative.*at index 0"):
        make_plant("two_link_arm", rotor_inertia=(-1.0, 0.0))
