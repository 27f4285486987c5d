# Tests of the energy monitor and of the chapter's PD stability argument (7.59-7.62).
"""Tests of :mod:`drake_manip.control.energy`.

Expected values: the point-mass energies of the two-link arm written out by
hand, the chapter's claim that K + V_gravity + V_d never increases under PD
(checked over random gains and initial states with hypothesis), the energy
balance dE/dt = -(k_v + b) q'^2, and the rest point k_p (q - q_d) + g(q) = 0
found by Newton's method on the hand-derived g(q).
"""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pydrake.systems.primitives import ConstantVectorSource

from drake_manip.control.energy import ENERGY_LABELS, EnergyMonitor
from drake_manip.robots.models import make_plant
from drake_manip.control.pd import PDController
from drake_manip.loops.simulation import LoopBuilder

G0 = 9.81
M1, M2, L1, L2 = 2.0, 1.0, 1.0, 1.0


def gravity(q):
    q1, q2 = q
    return G0 * np.array([(M1 + M2) * L1 * math.cos(q1) + M2 * L2 * math.cos(q1 + q2),
                          M2 * L2 * math.cos(q1 + q2)])


def gravity_jacobian(q):
    q1, q2 = q
    s1, s12 = math.sin(q1), math.sin(q1 + q2)
    return -G0 * np.array([[(M1 + M2) * L1 * s1 + M2 * L2 * s12, M2 * L2 * s12],
                           [M2 * L2 * s12, M2 * L2 * s12]])


def hand_energies(q, w, q_d, kp):
    q1, q2 = q
    c2 = math.cos(q2)
    M = np.array([[M1 * L1**2 + M2 * (L1**2 + L2**2 + 2 * L1 * L2 * c2), M2 * (L2**2 + L1 * L2 * c2)],
                  [M2 * (L2**2 + L1 * L2 * c2), M2 * L2**2]])
    K = 0.5 * w @ M @ w
    V = G0 * (M1 * L1 * math.sin(q1) + M2 * (L1 * math.sin(q1) + L2 * math.sin(q1 + q2)))
    Vd = 0.5 * np.sum(kp * (q - q_d) ** 2)
    return np.array([K, V, Vd, K + V + Vd])


def pd_loop(kp, kv, q_d, damping=(0.0, 0.0)):
    plant, _ = make_plant("two_link_arm", damping=damping)
    loop = LoopBuilder("PD with energy monitor")
    loop.add("plant", plant)
    pd = loop.add("PD", PDController(kp, kv))
    goal = loop.add("q_d", ConstantVectorSource(np.concatenate([q_d, [0.0, 0.0]])))
    energy = loop.add("energy", EnergyMonitor(make_plant("two_link_arm")[0], kp))
    loop.connect(plant.get_state_output_port(), pd.get_input_port_estimated_state())
    loop.connect(goal.get_output_port(), pd.get_input_port_desired_state())
    loop.connect(pd.get_output_port_generalized_force(), plant.get_actuation_input_port())
    loop.connect(plant.get_state_output_port(), energy.get_input_port_estimated_state())
    loop.connect(goal.get_output_port(), energy.get_input_port_desired_state())
    loop.log("energy", energy.get_output_port_energy(), ENERGY_LABELS)
    loop.log("state", plant.get_state_output_port())
    return loop.build(plant)


def test_energies_match_the_hand_derived_ones():
    plant, _ = make_plant("two_link_arm")
    kp = np.array([30.0, 12.0])
    monitor = EnergyMonitor(plant, kp)
    rng = np.random.default_rng(60)
    for _ in range(5):
        q, w, q_d = rng.uniform(-3, 3, 2), rng.uniform(-2, 2, 2), rng.uniform(-1, 1, 2)
        context = monitor.CreateDefaultContext()
        monitor.get_input_port_estimated_state().FixValue(context, np.concatenate([q, w]))
        monitor.get_input_port_desired_state().FixValue(context, np.concatenate([q_d, [0.3, 0.0]]))
        np.testing.assert_allclose(monitor.get_output_port_energy().Eval(context),
                                   hand_energies(q, w, q_d, kp), atol=1e-10)
    assert monitor.labels == ENERGY_LABELS


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(kp=st.tuples(st.floats(5.0, 150.0), st.floats(2.0, 80.0)),
       kv=st.tuples(st.floats(0.2, 20.0), st.floats(0.1, 10.0)),
       q0=st.tuples(st.floats(-math.pi, math.pi), st.floats(-math.pi, math.pi)),
       v0=st.tuples(st.floats(-3.0, 3.0), st.floats(-3.0, 3.0)),
       q_d=st.tuples(st.floats(-1.5, 1.5), st.floats(-1.5, 1.5)))
def test_total_energy_never_increases_under_pd(kp, kv, q0, v0, q_d):
    loop = pd_loop(np.array(kp), np.array(kv), np.array(q_d), damping=(0.1, 0.05))
    result = loop.simulate(1.5, positions=q0, velocities=v0, integrator="runge_kutta3",
                           accuracy=1e-9)
    total = result["energy"]["total"]
    scale = 1.0 + np.max(np.abs(result["energy"].values))
    assert np.max(np.diff(total)) <= 1e-7 * scale
    # The balance dE/dt = -(k_v + b) q'^2, integrated with the trapezoid rule.
    t, w = result["state"].time, result["state"].values[:, 2:]
    rate = -(w**2) @ (np.array(kv) + np.array([0.1, 0.05]))
    dissipated = np.sum(0.5 * (rate[1:] + rate[:-1]) * np.diff(t))
    assert total[-1] - total[0] == pytest.approx(dissipated, rel=2e-3, abs=1e-6 * scale)


def newton_rest_point(kp, q_d, q=None):
    """Solves k_p (q - q_d) + g(q) = 0, the rest point of PD without gravity compensation."""
    q = np.array(q_d if q is None else q, dtype=float)
    for _ in range(50):
        r = kp * (q - q_d) + gravity(q)
        step = np.linalg.solve(np.diag(kp) + gravity_jacobian(q), r)
        q = q - step
        if np.max(np.abs(step)) < 1e-14:
            break
    return q


def test_pd_without_gravity_compensation_rests_where_kp_balances_gravity():
    kp, kv = np.array([150.0, 60.0]), np.array([40.0, 15.0])
    q_d = np.array([0.6, -0.4])
    rest = newton_rest_point(kp, q_d)
    np.testing.assert_allclose(kp * (rest - q_d), -gravity(rest), atol=1e-10)
    assert np.min(np.abs(rest - q_d)) > 0.02  # a visible steady-state error
    loop = pd_loop(kp, kv, q_d)
    result = loop.simulate(12.0, positions=[0.0, 0.0], integrator="runge_kutta3", accuracy=1e-10)
    np.testing.assert_allclose(result["state"].final[:2], rest, atol=1e-6)
    np.testing.assert_allclose(result["state"].final[2:], 0.0, atol=1e-6)


def test_bad_arguments():
    plant, _ = make_plant("two_link_arm")
    with pytest.raises(ValueError, match="kp must be a scalar or have length 2"):
        EnergyMonitor(plant, [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="kp must be non-negative"):
        EnergyMonitor(plant, -1.0)
    with pytest.raises(ValueError, match="plant must be a MultibodyPlant"):
        EnergyMonitor(None, 1.0)
    assert EnergyMonitor(plant, 2.0).ToAutoDiffXd() is not None
