# Fig 7.15's --mass-scale and --period through the command line, against (7.50-7.52) solved here.
"""``drake-manip run fig7_15`` with ``--mass-scale`` and ``--period`` (in process), checked against
the chapter's equations solved in the test (scipy), never against a previous run of the code.

The numbers of Fig 7.15: I_L = 1 kg, I_m = 2e-6 kg m^2, a 5 mm lead (eta = 2 pi / 0.005 rad/m),
b_m = 2e-6 N m s/rad, a 1 cm step, omega = 8 rad/s and zeta = 0.5 by default."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from drake_manip import cli

from cli_runs import log, run_cli

TIGHT = dict(rtol=1e-11, atol=1e-14)
I_L, I_M, ETA, B_M, STEP = 1.0, 2e-6, 2 * math.pi / 0.005, 2e-6, 0.01
I_EFF = I_L + ETA**2 * I_M  # (7.50)
OMEGA, ZETA = 8.0, 0.5


def step_response(t, inertia, damping, kp, kv):
    """I x'' + (b + k_v) x' + k_p (x - x_d) = 0 from rest at 0 (7.50 with the PD), by scipy."""
    def rate(_, y):
        return [y[1], -((damping + kv) * y[1] + kp * (y[0] - STEP)) / inertia]

    return solve_ivp(rate, (0.0, float(t[-1])), [0.0, 0.0], t_eval=t, **TIGHT).y[0]


def test_mass_scale_of_fig7_15_scales_every_design_and_the_loop_runs_at_omega_sqrt_s(tmp_path):
    """I^ = s I for both inertias: k_p = s I_eff omega^2, k_v = 2 s I_eff zeta omega on the true
    I_eff, i.e. x'' + 2 zeta omega s x' + s omega^2 (x - x_d) = 0: omega sqrt(s), zeta sqrt(s)."""
    s = 1.5
    status, summary, folder = run_cli(tmp_path, "fig7_15", "--mass-scale", str(s))
    assert status == 0 and summary["notes"]["mass_scale"] == s
    assert all(c["agrees"] for c in summary["comparisons"])
    x = log(folder, "effective", "state")
    kp, kv = s * I_EFF * OMEGA**2, 2 * s * I_EFF * ZETA * OMEGA  # (7.51, 7.52) with I^ = s I
    assert np.max(np.abs(x["x"] - step_response(x.time, I_EFF, 0.0, kp, kv))) < 1e-9
    # The same loop written with omega sqrt(s), zeta sqrt(s) (7.23, 7.24): the closed form.
    w, z = OMEGA * math.sqrt(s), ZETA * math.sqrt(s)
    wd = w * math.sqrt(1 - z * z)
    closed = STEP * (1 - np.exp(-z * w * x.time) * (np.cos(wd * x.time) + z * w / wd * np.sin(wd * x.time)))
    assert np.max(np.abs(x["x"] - closed)) < 1e-9
    unscaled = step_response(x.time, I_EFF, 0.0, I_EFF * OMEGA**2, 2 * I_EFF * ZETA * OMEGA)
    assert np.max(np.abs(x["x"] - unscaled)) > 1e-4  # the design without the error moves otherwise
    link = log(folder, "link_only", "state")  # gains from s I_L alone, on I_eff
    assert np.max(np.abs(link["x"] - step_response(link.time, I_EFF, 0.0, s * I_L * OMEGA**2,
                                                   2 * s * I_L * ZETA * OMEGA))) < 1e-9
    damped = log(folder, "motor_damping", "state")  # b_eff = eta^2 b_m (7.50)
    assert np.max(np.abs(damped["x"] - step_response(damped.time, I_EFF, ETA**2 * B_M, kp, kv))) < 1e-9


def _held(times, inertia, damping, kp, kv, period):
    """x at the samples k T of I x'' + b x' = tau_k, tau_k = -k_p (x_k - x_d) - k_v x'_k held:
    the exact discretization of [x, x', tau] over one period (the matrix exponential)."""
    phi = expm(np.array([[0.0, 1.0, 0.0], [0.0, -damping / inertia, 1.0 / inertia],
                         [0.0, 0.0, 0.0]]) * period)
    x, v, out = 0.0, 0.0, [0.0]
    for _ in range(int(round(times[-1] / period))):
        x, v, _ = phi @ [x, v, -kp * (x - STEP) - kv * v]
        out.append(x)
    return np.array(out)


def test_period_of_fig7_15_holds_the_pd_force_and_gives_the_exact_sampled_motion(tmp_path):
    """T = 0.02 s: the motor command is constant between samples and x at t_k = k T is the exact
    discretization of (7.50) under the held force, for the undamped and the damped runs."""
    T = 0.02
    status, summary, folder = run_cli(tmp_path, "fig7_15", "--period", str(T))
    assert status == 0 and summary["notes"]["sampling_period"] == T
    assert all(c["agrees"] for c in summary["comparisons"])
    tau = log(folder, "effective", "motor_torque")
    k = np.ceil(tau.time / T - 1e-9).astype(int) - 1  # the log at k T shows the value held before
    held = [tau["tau_m"][k == i] for i in range(k.max())]
    assert max(np.ptp(v) for v in held if v.size) < 1e-12
    kp, kv = I_EFF * OMEGA**2, 2 * I_EFF * ZETA * OMEGA
    for run, damping in (("effective", 0.0), ("motor_damping", ETA**2 * B_M)):
        x = log(folder, run, "state")
        samples = np.arange(int(round(x.time[-1] / T)) + 1) * T
        predicted = _held(samples, I_EFF, damping, kp, kv, T)
        assert np.max(np.abs(np.interp(samples, x.time, x["x"]) - predicted)) < 1e-9
        continuous = step_response(samples, I_EFF, damping, kp, kv)
        assert np.max(np.abs(predicted - continuous)) > 1e-5  # the hold is visible at this T


@pytest.mark.parametrize("argv, word", [(["--period", "0"], "period"),
                                        (["--mass-scale", "-1"], "mass"),
                                        (["--mass-scale", "5"], "mass")])
def test_fig7_15_refuses_a_period_or_mass_scale_outside_its_range(tmp_path, capsys, argv, word):
    status = cli.main(["run", "fig7_15", *argv, "--out", str(tmp_path)])
    assert status == 2 and word in capsys.readouterr().err
    assert not (tmp_path / "fig7_15").exists()
