# The per-figure options of the command line change each run the way the chapter predicts.
"""``--mass-scale``, ``--period`` and ``--ki``, each through ``drake-manip run`` (in process) and
against the chapter's equations solved here independently (scipy, by hand), never against a
previous run of the code."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from drake_manip.design.two_link import two_link_terms
from drake_manip.figures import catalogue, get_figure

from cli_runs import log, run_cli

TIGHT = dict(rtol=1e-11, atol=1e-13)


def test_every_option_is_offered_where_a_figure_takes_it():
    takes = {o: sorted(e.name for e in catalogue() if o in e.options)
             for o in ("period", "mass_scale", "ki")}
    assert takes == {"period": ["fig7_03", "fig7_04", "fig7_12", "fig7_13", "fig7_15", "limit_sampling"],
                     "mass_scale": ["fig7_11", "fig7_12", "fig7_13", "fig7_15", "fig7_19", "fig7_20",
                                    "fig7_21", "fig7_28"],
                     "ki": ["fig7_14"]}


def _quintic_acceleration(t, t1=2.0, dx=1.0):
    """x''_d of the rest-to-rest quintic 0 -> dx in t1: dx (60 s - 180 s^2 + 120 s^3) / t1^2."""
    s = t / t1
    return np.where(t <= t1, dx * (60 * s - 180 * s**2 + 120 * s**3) / t1**2, 0.0)


def test_mass_scale_of_fig7_12_sets_the_mass_error_run_to_765(tmp_path):
    """m^ = 1.5 m, b^ = b: e'' = (r - 1) x''_d - r (k'_v e' + k'_p e) with r = 1.5 (7.65)."""
    status, summary, folder = run_cli(tmp_path, "fig7_12", "--duration", "2.5", "--mass-scale", "1.5")
    assert status == 0 and summary["notes"]["mass_scale"] == 1.5
    kp, kv = 6.0**2, 2 * 1.0 * 6.0  # the figure's omega = 6, zeta = 1 (7.27, 7.28)
    x, xd = log(folder, "mass_error", "state"), log(folder, "mass_error", "desired")
    e = x["x"] - xd["x_d"]

    def solve(r):
        def rate(t, y):
            return [y[1], (r - 1) * _quintic_acceleration(t) - r * (kv * y[1] + kp * y[0])]

        first = solve_ivp(rate, (0.0, 2.0), [0.0, 0.0], dense_output=True, **TIGHT)
        second = solve_ivp(rate, (2.0, 2.5), first.y[:, -1], dense_output=True, **TIGHT)
        return np.where(x.time <= 2.0, first.sol(np.minimum(x.time, 2.0))[0],
                        second.sol(np.maximum(x.time, 2.0))[0])

    assert np.max(np.abs(e - solve(1.5))) < 1e-6
    assert np.max(np.abs(e - solve(1.2))) > 1e-3  # the default 20 % error is another motion


def test_mass_scale_of_fig7_19_gives_the_765_motion_of_computed_torque(tmp_path):
    """Every mass and inertia of the control model x 1.3, no friction in it: (7.65) with (7.53)."""
    status, summary, folder = run_cli(tmp_path, "fig7_19", "--mass-scale", "1.3")
    assert status == 0 and summary["notes"]["mass_scale"] == 1.3
    figure = get_figure("fig7_19")
    from drake_manip.figures.joint_space_control import DAMPING, Q_GOAL, Q_START, T_MOVE
    from drake_manip.design.two_link import TwoLinkParams
    import dataclasses

    true = TwoLinkParams(damping=DAMPING)  # point masses m1 = 2, m2 = 1 kg (Fig 7.16)
    scaled = dataclasses.replace(true, m1=1.3 * true.m1, m2=1.3 * true.m2, damping=(0.0, 0.0))
    kp, kv = 36.0, 2 * 0.7 * 6.0  # omega = 6, zeta = 0.7
    dq = Q_GOAL - Q_START

    def desired(t):
        s = min(t / T_MOVE, 1.0)
        p = 10 * s**3 - 15 * s**4 + 6 * s**5
        dp = (30 * s**2 - 60 * s**3 + 30 * s**4) / T_MOVE if t < T_MOVE else 0.0
        ddp = (60 * s - 180 * s**2 + 120 * s**3) / T_MOVE**2 if t < T_MOVE else 0.0
        return Q_START + p * dq, dp * dq, ddp * dq

    def rate(t, y):  # q'' = M^-1 [M^ tau' + (v^ - v) + (g^ - g) - b q'] (7.65)
        q, w = y[:2], y[2:]
        qd, wd, ad = desired(t)
        tau_prime = ad - kv * (w - wd) - kp * (q - qd)
        m, mh = two_link_terms(q, w, true), two_link_terms(q, w, scaled)
        rhs = mh.M @ tau_prime + (mh.v - m.v) + (mh.g - m.g) - np.asarray(DAMPING) * w
        return np.concatenate([w, np.linalg.solve(m.M, rhs)])

    state = log(folder, "model_error", "state")
    y0 = np.concatenate([Q_START, [0.0, 0.0]])
    first = solve_ivp(rate, (0.0, T_MOVE), y0, dense_output=True, **TIGHT)
    second = solve_ivp(rate, (T_MOVE, 3.0), first.y[:, -1], dense_output=True, **TIGHT)
    t = state.time
    predicted = np.where((t <= T_MOVE)[:, None], first.sol(np.minimum(t, T_MOVE)).T,
                         second.sol(np.maximum(t, T_MOVE)).T)
    assert np.max(np.abs(state.values - predicted)) < 1e-6
    assert figure.option_range("mass_scale") == (0.8, 1.5)


def test_period_of_fig7_13_samples_the_servo_and_keeps_the_rest_error(tmp_path):
    """Held every T = 0.02 s: f' is constant over each [kT, (k+1)T), the motion is the exact
    discretization of x'' = f'_k + f_dist / m, and the rest error is still f_dist / k_p (7.41)."""
    T, m, f_dist, goal, step = 0.02, 2.0, 4.0, 0.5, 1.0
    kp, kv = 8.0**2, 2 * 8.0  # omega = 8, zeta = 1
    status, summary, folder = run_cli(tmp_path, "fig7_13", "--period", str(T))
    assert status == 0 and summary["notes"]["sampling_period"] == T
    command = log(folder, "omega", "commanded_acceleration")
    # The log at t_k = k T still shows the command held before it: one value over (kT, (k+1)T].
    k = np.ceil(command.time / T - 1e-9).astype(int) - 1
    held = [command["f_prime"][k == i] for i in range(k.max())]
    assert max(np.ptp(v) for v in held if v.size) < 1e-9  # constant between samples
    assert np.count_nonzero(np.abs(np.diff([v[0] for v in held if v.size])) > 1e-6) > 50
    # The exact discretization: [x, v, u] over one period, u held (expm of the augmented system).
    phi = expm(np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]]) * T)
    x, v, samples = 0.0, 0.0, [0.0]
    for i in range(int(round(4.0 / T))):
        u = -kp * (x - goal) - kv * v + (f_dist / m if i * T >= step - 1e-12 else 0.0)
        x, v, _ = phi @ [x, v, u]
        samples.append(x)
    state = log(folder, "omega", "state")
    at_samples = np.interp(np.arange(len(samples)) * T, state.time, state["x"])
    assert np.max(np.abs(at_samples - samples)) < 1e-6
    assert state["x"][-1] - goal == pytest.approx(f_dist / (m * kp), abs=1e-6)  # (7.41)


def test_mass_scale_of_fig7_13_scales_the_physical_gain_of_741(tmp_path):
    """m^ = 1.25 m: e'' + s k'_v e' + s k'_p e = f_dist / m rests at f_dist / (m^ k'_p)."""
    status, summary, folder = run_cli(tmp_path, "fig7_13", "--mass-scale", "1.25")
    assert status == 0
    for run, w in (("omega", 8.0), ("two_omega", 16.0)):
        x = log(folder, run, "state")["x"]
        assert x[-1] - 0.5 == pytest.approx(4.0 / (1.25 * 2.0 * w**2), abs=1e-6)


def test_ki_of_fig7_14_is_the_integral_gain_of_744(tmp_path):
    """k'_i = 800 with k'_p = 3 omega^2, k'_v = 3 omega (zeta = 1): e''' + k'_v e'' + k'_p e' + k'_i e
    = f_dist' / m (7.44), solved here from rest at the goal with the step at 0.5 s."""
    ki, kp, kv, m, f_dist, t_step = 800.0, 3 * 64.0, 3 * 8.0, 2.0, 4.0, 0.5
    status, summary, folder = run_cli(tmp_path, "fig7_14", "--duration", "3", "--ki", str(ki))
    assert status == 0 and summary["notes"]["ki_prime"] == ki

    def rate(t, y):  # (integral of e, e, e')
        return [y[1], y[2], (f_dist if t >= t_step else 0.0) / m - kv * y[2] - kp * y[1] - ki * y[0]]

    state = log(folder, "pid", "state")
    after = solve_ivp(rate, (t_step, 3.0), [0.0, 0.0, 0.0], dense_output=True, **TIGHT)
    e = state["x"] - 0.5
    predicted = np.where(state.time < t_step, 0.0, after.sol(np.maximum(state.time, t_step))[1])
    assert np.max(np.abs(e - predicted)) < 1e-6
    default = 8.0**3  # the design's k'_i = omega^3 gives another motion
    other = solve_ivp(lambda t, y: [y[1], y[2], f_dist / m - kv * y[2] - kp * y[1] - default * y[0]],
                      (t_step, 3.0), [0.0, 0.0, 0.0], dense_output=True, **TIGHT)
    assert np.max(np.abs(e - np.where(state.time < t_step, 0.0,
                                      other.sol(np.maximum(state.time, t_step))[1]))) > 1e-4
    assert math.isclose(summary["notes"]["kp_prime"], kp) and math.isclose(summary["notes"]["kv_prime"], kv)


def test_mass_scale_of_fig7_11_makes_the_compensated_loop_x_dd_s_f_prime(tmp_path):
    """m^ = 0.8 m, beta = b^: x'' = 0.8 f', i.e. omega' = sqrt(0.8) omega, zeta' = sqrt(0.8) zeta;
    from rest at 0 toward x_d = 1 (underdamped): x = 1 - e^(-zeta' omega' t) (cos w_d t +
    zeta' omega' / w_d sin w_d t)."""
    status, summary, folder = run_cli(tmp_path, "fig7_11", "--mass-scale", "0.8")
    assert status == 0 and summary["notes"]["mass_scale"] == 0.8
    w, z = 4.0 * math.sqrt(0.8), 0.7 * math.sqrt(0.8)  # omega = 4, zeta = 0.7
    wd = w * math.sqrt(1 - z * z)
    state = log(folder, "compensated", "state")
    t = state.time
    x = 1.0 - np.exp(-z * w * t) * (np.cos(wd * t) + z * w / wd * np.sin(wd * t))
    assert np.max(np.abs(state["x"] - x)) < 1e-6
    unscaled = 1.0 - np.exp(-0.7 * 4.0 * t) * (np.cos(4.0 * math.sqrt(0.51) * t)
                                               + 0.7 / math.sqrt(0.51) * np.sin(4.0 * math.sqrt(0.51) * t))
    assert np.max(np.abs(state["x"] - unscaled)) > 1e-2


def test_period_of_fig7_12_samples_the_tracking_servo_with_its_feedforward(tmp_path):
    """Held every T = 0.025 s: f'_k = x''_d(t_k) - k'_v (x'_k - x'_d(t_k)) - k'_p (x_k - x_d(t_k));
    b^ = b cancels the friction, so x'' = f'_k over each period: the exact discretization, with the
    quintic 0 -> 1 m in 2 s written out here."""
    T, kp, kv = 0.025, 36.0, 12.0  # omega = 6, zeta = 1
    status, summary, folder = run_cli(tmp_path, "fig7_12", "--duration", "2.5", "--period", str(T))
    assert status == 0 and summary["notes"]["sampling_period"] == T
    command = log(folder, "tracking", "commanded_acceleration")
    k = np.ceil(command.time / T - 1e-9).astype(int) - 1  # one value over (kT, (k+1)T]
    held = [command["f_prime"][k == i] for i in range(k.max())]
    assert max(np.ptp(v) for v in held if v.size) < 1e-9

    def desired(t):
        s = min(t / 2.0, 1.0)
        return (10 * s**3 - 15 * s**4 + 6 * s**5, (30 * s**2 - 60 * s**3 + 30 * s**4) / 2.0,
                (60 * s - 180 * s**2 + 120 * s**3) / 4.0 if t < 2.0 else 0.0)

    phi = expm(np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]]) * T)
    x, v, samples = 0.0, 0.0, [0.0]
    for i in range(int(round(2.5 / T))):
        xd, vd, ad = desired(i * T)
        x, v, _ = phi @ [x, v, ad - kv * (v - vd) - kp * (x - xd)]
        samples.append(x)
    state = log(folder, "tracking", "state")
    at_samples = np.interp(np.arange(len(samples)) * T, state.time, state["x"])
    assert np.max(np.abs(at_samples - samples)) < 1e-6
    # Sampling leaves a tracking error the continuous law does not have (7.37: e = 0).
    assert np.max(np.abs(state["x"] - log(folder, "tracking", "desired")["x_d"])) > 1e-4
