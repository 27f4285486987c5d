# Tests of the joint-space loop builders (7.43, 7.59, 7.64-7.67) at rest, from the closed-form dynamics.
"""Tests of :mod:`drake_manip.loops.joint_loops`.

Independent answers: the two-link arm's M(q) and G(q) derived by hand
(``tests/plants.py``), rest configurations solved here by Newton's method or a
fixed-point iteration on them, and the slowest mode of the loop linearized by
hand at the goal (which bounds how far from rest a finite simulation still is).
"""

import numpy as np
import pytest

from drake_manip import Constant, build_computed_torque_loop, build_independent_pd_loop
from plants import two_link_hand_terms

M1, M2 = 2.0, 1.0          # the two_link_arm model's default point masses [kg], links 1 m
KP, KV = np.array([400.0, 100.0]), np.array([60.0, 20.0])
Q_D = np.array([0.5, 0.3])
TAU_DIST = np.array([5.0, -3.0])
ACCURACY = 1e-10           # error-controlled runge_kutta5


def _gravity(q):
    return two_link_hand_terms(q, (0.0, 0.0), M1, M2)[2]


def _gravity_jacobian(q, g=9.81):
    s1, s12 = np.sin(q[0]), np.sin(q[0] + q[1])
    return -g * np.array([[(M1 + M2) * s1 + M2 * s12, M2 * s12], [M2 * s12, M2 * s12]])


def _final(result):
    s = result["state"]
    return np.array([s["q1"][-1], s["q2"][-1]]), np.array([s["v1"][-1], s["v2"][-1]])


def _slowest_decay(M, kp, kv, ki=None):
    """-max Re(lambda) of M e'' + K_v e' + K_p e (+ K_i z, z' = e) = 0 linearized at rest."""
    n = len(kp)
    Minv = np.linalg.inv(M)
    Z, I = np.zeros((n, n)), np.eye(n)
    if ki is None:
        A = np.block([[Z, I], [-Minv @ np.diag(kp), -Minv @ np.diag(kv)]])
    else:
        A = np.block([[Z, I, Z], [-Minv @ np.diag(kp), -Minv @ np.diag(kv), -Minv @ np.diag(ki)],
                      [I, Z, Z]])
    return -np.max(np.linalg.eigvals(A).real)


def test_physical_pd_without_gravity_compensation_rests_where_kp_error_balances_gravity():
    # Rest of q'' = 0 under tau = K_p (q_d - q) - K_v q': K_p (q_d - q) = G(q) (7.59, 7.53).
    q = Q_D.copy()
    for _ in range(50):   # Newton on F(q) = K_p (q_d - q) - G(q)
        step = np.linalg.solve(-np.diag(KP) - _gravity_jacobian(q), KP * (Q_D - q) - _gravity(q))
        q = q - step
        if np.max(np.abs(step)) < 1e-15:
            break
    np.testing.assert_allclose(KP * (Q_D - q), _gravity(q), atol=1e-12)
    assert np.min(np.abs(q - Q_D)) > 0.05   # gravity visibly sags the arm

    loop = build_independent_pd_loop(kp=KP, kv=KV, desired=Q_D, coupling=False)
    np.testing.assert_array_equal(loop.info["kp"], KP)
    np.testing.assert_array_equal(loop.info["kv"], KV)
    duration = 8.0
    result = loop.simulate(duration, positions=[0.0, 0.0], integrator="runge_kutta5",
                           accuracy=ACCURACY)
    q_end, v_end = _final(result)
    # At the rest point the loop is M(q*) e'' + K_v e' + (K_p + dG/dq) e = 0; its slowest mode
    # leaves |e(0)| ~ 1 rad at most exp(-sigma T) after T, far below the integration accuracy.
    M_rest = two_link_hand_terms(q, (0.0, 0.0), M1, M2)[0]
    stiffness = np.diag(KP) + _gravity_jacobian(q)
    A = np.block([[np.zeros((2, 2)), np.eye(2)],
                  [-np.linalg.solve(M_rest, stiffness), -np.linalg.solve(M_rest, np.diag(KV))]])
    sigma = -np.max(np.linalg.eigvals(A).real)
    tol = 10 * np.exp(-sigma * duration) + 1e-7
    assert tol < 1e-6
    np.testing.assert_allclose(q_end, q, atol=tol)
    np.testing.assert_allclose(v_end, 0.0, atol=tol * 10)


@pytest.mark.parametrize("sampling_period", [None, 1e-3])
def test_joint_space_pid_removes_a_constant_joint_disturbance(sampling_period):
    ki = np.array([800.0, 200.0])
    params = dict(plane="horizontal")   # G = 0: the disturbance is the only constant load
    pid = build_independent_pd_loop(plant_params=params, kp=KP, kv=KV, ki=ki, desired=Q_D,
                                    disturbance=[Constant(TAU_DIST)], coupling=False,
                                    sampling_period=sampling_period)
    assert "independent PID (7.43)" in [s.get_name() for s in pid.diagram.GetSystems()]
    np.testing.assert_array_equal(pid.info["ki"], ki)
    # The error left after T is the slowest mode of the loop linearized at q_d, at most
    # exp(-sigma T) times ten initial offset-sized errors, plus the integration accuracy; a law
    # sampled at h = 1 ms moves the poles by O(h sigma) (hence 0.9 sigma) and adds nothing at rest.
    offset = np.max(np.abs(TAU_DIST / KP))
    M_d = two_link_hand_terms(Q_D, (0.0, 0.0), M1, M2, vertical=False)[0]
    sigma = _slowest_decay(M_d, KP, KV, ki)
    duration = np.log(10 * offset / 1e-7) / (0.9 * sigma)
    tol = 10 * offset * np.exp(-0.9 * sigma * duration) + 1e-7
    assert tol < 1e-5 < np.min(np.abs(TAU_DIST / KP)) / 100
    kwargs = dict(positions=Q_D, integrator="runge_kutta5", accuracy=ACCURACY)
    result = pid.simulate(duration, **kwargs)
    q_pid, v_pid = _final(result)
    np.testing.assert_allclose(result["disturbance"]["tau1_dist"], TAU_DIST[0])
    np.testing.assert_allclose(q_pid, Q_D, atol=tol)
    np.testing.assert_allclose(v_pid, 0.0, atol=10 * tol)
    if sampling_period is None:
        # PD alone: K_p (q_d - q) + tau_dist = 0, an offset K_p^-1 tau_dist (7.39 per joint).
        pd = build_independent_pd_loop(plant_params=params, kp=KP, kv=KV, desired=Q_D,
                                       disturbance=[Constant(TAU_DIST)], coupling=False)
        q_pd, _ = _final(pd.simulate(duration, **kwargs))
        np.testing.assert_allclose(q_pd - Q_D, TAU_DIST / KP, atol=tol)


def test_computed_torque_with_a_constant_disturbance_rests_at_inverse_mhat_kp_times_it():
    # tau = M^(q)(-K'_p e - K'_v e') + v^ + g^; at rest M^(q) K'_p e = tau_dist (7.64, 7.67),
    # so q = q_d + (M^(q) K'_p)^-1 tau_dist, M^ from 20 % heavier masses, solved here.
    omega, scale = 10.0, 1.2
    kp_prime = omega**2
    q = Q_D.copy()
    for _ in range(100):
        M_hat = two_link_hand_terms(q, (0.0, 0.0), scale * M1, scale * M2, vertical=False)[0]
        q_next = Q_D + np.linalg.solve(M_hat * kp_prime, TAU_DIST)
        if np.max(np.abs(q_next - q)) < 1e-15:
            break
        q = q_next
    M_hat = two_link_hand_terms(q, (0.0, 0.0), scale * M1, scale * M2, vertical=False)[0]
    np.testing.assert_allclose(M_hat @ (kp_prime * (q - Q_D)), TAU_DIST, atol=1e-12)

    loop = build_computed_torque_loop(plant_params=dict(plane="horizontal"), mass_scale=scale,
                                      omega=omega, desired=Q_D, disturbance=[Constant(TAU_DIST)])
    assert loop.info["disturbance"] is not None
    duration = 5.0
    q_end, v_end = _final(loop.simulate(duration, positions=Q_D, integrator="runge_kutta5",
                                        accuracy=ACCURACY))
    # Near rest the loop is e'' = M^-1 M^ (-K'_p e - K'_v e') = 1.2 (-K'_p e - K'_v e') (7.65).
    sigma = _slowest_decay(np.eye(2) / scale, [kp_prime] * 2, [2 * omega] * 2)
    tol = 10 * np.max(np.abs(q - Q_D)) * np.exp(-0.9 * sigma * duration) + 1e-7
    assert tol < 1e-6
    np.testing.assert_allclose(q_end, q, atol=tol)
    np.testing.assert_allclose(v_end, 0.0, atol=10 * tol)
    # The true mass matrix would put the arm elsewhere: the test tells M^ from M.
    M_true = two_link_hand_terms(q, (0.0, 0.0), M1, M2, vertical=False)[0]
    assert np.max(np.abs(np.linalg.solve(M_true * kp_prime, TAU_DIST) - (q - Q_D))) > 100 * tol


def test_delay_and_sampling_options_build_the_blocks_and_keep_the_rest():
    loop = build_independent_pd_loop(plant_params=dict(plane="horizontal"), kp=KP, kv=KV,
                                     desired=Q_D, sampling_period=2e-3, delay=4e-3,
                                     delay_steps=4, coupling=False)
    names = [s.get_name() for s in loop.diagram.GetSystems()]
    assert "time delay" in names
    assert loop.info["pd"].sampling_period == 2e-3 and loop.info["delay"] == 4e-3
    ct = build_computed_torque_loop(plant_params=dict(plane="horizontal"), omega=10.0,
                                    desired=Q_D, delay=4e-3)
    assert "time delay" in [s.get_name() for s in ct.diagram.GetSystems()]
    for built in (loop, ct):   # no load: delayed and sampled loops still rest at the goal
        q_end, _ = _final(built.simulate(6.0, positions=[0.3, 0.1]))
        np.testing.assert_allclose(q_end, Q_D, atol=1e-6)


def test_bad_gain_arguments_name_what_is_wrong():
    with pytest.raises(ValueError, match="either omega .* or physical kp and kv, not both"):
        build_independent_pd_loop(omega=5.0, kp=KP, kv=KV)
    with pytest.raises(ValueError, match="give both physical kp and kv .* got only kp"):
        build_independent_pd_loop(kp=KP)
    with pytest.raises(ValueError, match="kv must be a scalar or have length 2"):
        build_independent_pd_loop(kp=KP, kv=[1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="delay must be"):
        build_independent_pd_loop(delay=-1.0)
    with pytest.raises(ValueError, match="delay must be"):
        build_computed_torque_loop(omega=10.0, delay=0.0)
    with pytest.raises(ValueError, match="sampling_period"):
        build_independent_pd_loop(sampling_period=-1e-3)
