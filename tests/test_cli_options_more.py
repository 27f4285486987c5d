# The per-figure options of the command line on the task-space and operational-space figures.
"""``--period`` of Fig 7.3 and ``--mass-scale`` of Fig 7.21, each through ``drake-manip run`` (in
process) and against the chapter's equations solved here independently (closed forms, scipy),
never against a previous run of the code."""

import json
import math

import numpy as np
from scipy.integrate import solve_ivp

from drake_manip import cli
from drake_manip.design.two_link import TwoLinkParams
from drake_manip.loops.simulation import SimulationResult

TIGHT = dict(rtol=1e-11, atol=1e-13)
ARM = TwoLinkParams()  # the two_link_arm model: l1 = l2 = 1 m, point masses m1 = 2, m2 = 1 kg


def run_cli(tmp_path, *argv):
    status = cli.main(["run", *argv, "--out", str(tmp_path)])
    folder = tmp_path / argv[0]
    return status, json.loads((folder / "summary.json").read_text()), folder


def log(folder, run, signal):
    return SimulationResult.load_npz(folder / f"{run}.npz")[signal]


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
