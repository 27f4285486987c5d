# The per-figure options of the command line on the task-space and operational-space figures.
"""``--period`` of Fig 7.3 and 7.4 and ``--mass-scale`` of Fig 7.21, each through ``drake-manip
run`` (in process) and against the chapter's equations solved here independently (closed forms,
scipy), never against a previous run of the code."""

import math

import numpy as np
from scipy.integrate import solve_ivp

from drake_manip.design.two_link import TwoLinkParams

from cli_runs import log, run_cli

TIGHT = dict(rtol=1e-11, atol=1e-13)
ARM = TwoLinkParams()  # the two_link_arm model: l1 = l2 = 1 m, point masses m1 = 2, m2 = 1 kg


def tip(q):
    """f(q) = (l1 c1 + l2 c12, l1 s1 + l2 s12), rows of q."""
    q = np.atleast_2d(q)
    q1, q12 = q[:, 0], q[:, 0] + q[:, 1]
    return np.column_stack([ARM.l1 * np.cos(q1) + ARM.l2 * np.cos(q12),
                            ARM.l1 * np.sin(q1) + ARM.l2 * np.sin(q12)])


def jacobian(q):
    q1, q12 = q[0], q[0] + q[1]
    return np.array([[-ARM.l1 * math.sin(q1) - ARM.l2 * math.sin(q12), -ARM.l2 * math.sin(q12)],
                     [ARM.l1 * math.cos(q1) + ARM.l2 * math.cos(q12), ARM.l2 * math.cos(q12)]])


def quintic(t, t1):
    """s, s', s'' of the rest-to-rest quintic 0 -> 1 in t1 (held at 1 after t1)."""
    s = np.clip(t / t1, 0.0, 1.0)
    moving = t < t1
    return (10 * s**3 - 15 * s**4 + 6 * s**5,
            np.where(moving, (30 * s**2 - 60 * s**3 + 30 * s**4) / t1, 0.0),
            np.where(moving, (60 * s - 180 * s**2 + 120 * s**3) / t1**2, 0.0))


def test_period_of_fig7_03_holds_each_inverse_kinematics_solution_for_one_period(tmp_path):
    """Solved every T = 0.05 s: q_d is constant over each (kT, (k+1)T], f(q_d) is the line's point
    x_d(kT) = p0 + s(kT) (p1 - p0), and q'_d = J(q_d)^-1 x'_d(kT) (Fig 7.3)."""
    T, t_move = 0.05, 2.0
    q_start, p1 = np.array([-0.2, 1.6]), np.array([1.5, 0.9])  # the figure's line
    status, summary, folder = run_cli(tmp_path, "fig7_03", "--period", str(T))
    assert status == 0 and summary["notes"]["sampling_period"] == T
    desired = log(folder, "inverse_kinematics", "desired")
    t, qd, vd = desired.time, desired.values[:, :2], desired.values[:, 2:]
    k = np.ceil(t / T - 1e-9).astype(int) - 1  # the log at kT still shows the previous sample
    samples = [i for i in range(k.max()) if np.any(k == i)]
    assert len(samples) == int(round(3.0 / T)) - 1
    assert max(np.ptp(qd[k == i], axis=0).max() for i in samples) < 1e-12  # held between samples
    first = np.array([np.flatnonzero(k == i)[0] for i in samples])
    tk = np.array(samples) * T
    p0 = tip(q_start)[0]
    s, ds, _ = quintic(tk, t_move)
    line = p0 + s[:, None] * (p1 - p0)
    assert np.max(np.linalg.norm(tip(qd[first]) - line, axis=1)) < 1e-6
    rates = np.array([np.linalg.solve(jacobian(q), d * (p1 - p0)) for q, d in zip(qd[first], ds)])
    assert np.max(np.abs(vd[first] - rates)) < 1e-6
    # A 50 ms staircase: far from the line's point at the log instants between samples.
    s_now = quintic(t, t_move)[0]
    assert np.max(np.linalg.norm(tip(qd) - (p0 + s_now[:, None] * (p1 - p0)), axis=1)) > 1e-2


def test_mass_scale_of_fig7_21_gives_the_765_motion_in_the_task(tmp_path):
    """M^ = 1.4 M, so Lambda^ = 1.4 Lambda, mu^ = 1.4 mu, p^ = 1.4 p (7.83): Lambda x'' + mu + p =
    s (Lambda F' + mu + p), i.e. x'' = s F' + (s - 1) Lambda^-1 (mu + p) with
    Lambda^-1 (mu + p) = J M^-1 (v + g) - J' q' (7.65 in the task), solved here in x and mapped to
    q'' = J^-1 (x'' - J' q'); F' = x''_d - k'_v e' - k'_p e with k'_p = omega^2, k'_v = omega
    (zeta = 0.5) at omega = 8 (x) and 12 (z) rad/s."""
    from drake_manip.design.two_link import two_link_terms
    from drake_manip.figures.operational_space import INITIAL_ERROR_Q, P_END, Q_START, T_MOVE

    s, duration = 1.4, 1.2
    status, summary, folder = run_cli(tmp_path, "fig7_21", "--duration", str(duration),
                                      "--mass-scale", str(s))
    assert status == 0 and summary["notes"]["mass_scale"] == s
    omega = np.array([8.0, 12.0])
    kp, kv = omega**2, 2 * 0.5 * omega
    p0 = tip(Q_START)[0]

    def rate(t, y):
        q, w = y[:2], y[2:]
        J = jacobian(q)
        q1, q12, w1, w12 = q[0], q[0] + q[1], w[0], w[0] + w[1]
        bias = -np.array([ARM.l1 * math.cos(q1) * w1**2 + ARM.l2 * math.cos(q12) * w12**2,
                          ARM.l1 * math.sin(q1) * w1**2 + ARM.l2 * math.sin(q12) * w12**2])
        r, dr, ddr = (float(v) for v in quintic(np.array(t), T_MOVE))
        e, de = tip(q)[0] - (p0 + r * (P_END - p0)), J @ w - dr * (P_END - p0)
        f_prime = ddr * (P_END - p0) - kv * de - kp * e
        m = two_link_terms(q, w)  # M, v, g of the arm (7.53)
        x_dd = s * f_prime + (s - 1) * (J @ np.linalg.solve(m.M, m.v + m.g) - bias)
        return np.concatenate([w, np.linalg.solve(J, x_dd - bias)])

    for run, q0 in (("initial_error", Q_START + INITIAL_ERROR_Q), ("straight_line", Q_START)):
        state = log(folder, run, "state")
        y0 = np.concatenate([q0, [0.0, 0.0]])
        # The move lasts 1.5 s > duration: one smooth segment.
        solution = solve_ivp(rate, (0.0, duration), y0, dense_output=True, **TIGHT)
        assert np.max(np.abs(state.values - solution.sol(state.time).T)) < 1e-6
    # The exact model keeps the tip on the line (7.84); this one leaves it.
    x = tip(log(folder, "straight_line", "state").values[:, :2])
    u = (P_END - p0) / np.linalg.norm(P_END - p0)
    assert np.max(np.abs((x - p0) @ np.array([-u[1], u[0]]))) > 1e-3
    assert all(c["agrees"] for c in summary["comparisons"])
    assert not any(c["quantity"].startswith("max relative difference, det(sI - A)")
                   for c in summary["comparisons"])


def test_period_of_fig7_04_samples_drakes_differential_ik_and_differences_it(tmp_path):
    """Drake's DifferentialInverseKinematicsIntegrator every T = 0.02 s: q_d = q_k is held over
    each (kT, (k+1)T] and q'_d is the backward difference of the samples the
    StateInterpolatorWithDiscreteDerivative took at kT, (q_k-1 - q_k-2) / T (at kT it samples the
    integrator's output before that instant's update); resolved rate (7.2) stays continuous."""
    T = 0.02
    status, summary, folder = run_cli(tmp_path, "fig7_04", "--period", str(T))
    assert status == 0 and summary["notes"]["sampling_period"] == T
    assert all(c["agrees"] for c in summary["comparisons"])  # path errors within 2 mm at T
    desired = log(folder, "drake_diff_ik", "desired")
    t, qd, vd = desired.time, desired.values[:, :2], desired.values[:, 2:]
    k = np.ceil(t / T - 1e-9).astype(int) - 1
    clear = np.abs(t / T - np.round(t / T)) > 1e-6  # log instants not on a sample
    samples = [i for i in range(1, k.max()) if np.any(clear & (k == i))]
    assert len(samples) > 0.9 * 3.0 / T
    held_q = {i: qd[clear & (k == i)] for i in samples}
    held_v = {i: vd[clear & (k == i)] for i in samples}
    assert max(np.ptp(v, axis=0).max() for v in held_q.values()) < 1e-12
    assert max(np.ptp(v, axis=0).max() for v in held_v.values()) < 1e-12
    steps = [i for i in samples if i - 1 in held_q and i - 2 in held_q]
    difference = np.array([(held_q[i - 1][0] - held_q[i - 2][0]) / T for i in steps])
    assert np.max(np.abs(np.array([held_v[i][0] for i in steps]) - difference)) < 1e-9
    assert np.count_nonzero(np.abs(difference).max(axis=1) > 1e-3) > 0.5 * T_MOVE_7_3 / T
    rate = log(folder, "resolved_rate", "desired").values[:, :2]
    assert np.count_nonzero(np.abs(np.diff(rate, axis=0)).max(axis=1) > 0) > 0.9 * len(rate)


T_MOVE_7_3 = 2.0  # the line's duration in Fig 7.3 and 7.4 [s]
