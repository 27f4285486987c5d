"""Fig 7.12: tracking a quintic; the error equation (7.37) and the estimation errors of (7.65)."""

import math

import numpy as np
import pytest

from drake_manip.figures import get_figure
from drake_manip.figures.runner import run_figure
from figure_fixtures import figure_svg_text
from drake_manip.robots.friction import FrictionModel
from drake_manip.robots.models import make_control_model
from drake_manip.loops.one_dof import build_one_dof_loop
from drake_manip.loops.trajectories import quintic_segment

TIGHT = dict(integrator="runge_kutta5", accuracy=1e-10)
MASS, DAMPING, OMEGA = 2.0, 0.5, 6.0
T1 = 1.5  # the quintic runs from 0 to 1 m over [0, T1]


def _xdd_d(t):
    """x''_d of x_d = 10 s^3 - 15 s^4 + 6 s^5, s = t / T1, by hand; zero after T1."""
    s = t / T1
    return (60 * s - 180 * s**2 + 120 * s**3) / T1**2 if t <= T1 else 0.0


def _xd_d(t):
    s = min(t / T1, 1.0)
    return (30 * s**2 - 60 * s**3 + 30 * s**4) / T1


def _loop(*, mass_estimate=MASS, friction_estimate=FrictionModel(viscous=DAMPING)):
    return build_one_dof_loop(controller="servo", plant_params=dict(mass=MASS, damping=DAMPING),
                              omega=OMEGA, zeta=1.0, mass_estimate=mass_estimate,
                              friction_estimate=friction_estimate,
                              desired=quintic_segment(0.0, T1, 0.0, 1.0))


def _error(result):
    s, d = result["state"], result["desired"]
    return s.time, s["x"] - d["x_d"]


def test_perfect_model_tracks_with_zero_error():
    t, e = _error(_loop().simulate(2.0, positions=[0.0], velocities=[0.0], **TIGHT))
    assert np.max(np.abs(e)) < 1e-8


def test_initial_error_decays_as_737():
    e0 = 0.15
    t, e = _error(_loop().simulate(2.0, positions=[e0], velocities=[0.0], **TIGHT))
    # e'' + 2 omega e' + omega^2 e = 0 (zeta = 1) from e(0) = e0, e'(0) = 0: e = e0 (1 + omega t) exp(-omega t).
    assert np.max(np.abs(e - e0 * (1 + OMEGA * t) * np.exp(-OMEGA * t))) < 1e-6


def test_mass_error_and_missing_friction_match_765():
    # The control model of the issue: masses scaled by 1.2, friction left out.
    _, estimate = make_control_model("prismatic_1dof", mass_scale=1.2, include_damping=False,
                                     mass=MASS, damping=DAMPING)
    m_hat, b_hat = estimate.params.mass, estimate.params.damping
    assert (m_hat, b_hat) == pytest.approx((1.2 * MASS, 0.0))
    t, e = _error(_loop(mass_estimate=m_hat, friction_estimate=None).simulate(
        2.5, positions=[0.0], velocities=[0.0], **TIGHT))

    # (7.65) for one axis: x'' = (m^/m) f' + (b^ - b) x' / m, with f' = x''_d - k'_v e' - k'_p e; e = x - x_d.
    kp, kv = OMEGA**2, 2 * OMEGA

    def rate(tau, y):
        err, derr = y
        f_prime = _xdd_d(tau) - kv * derr - kp * err
        xdd = (m_hat / MASS) * f_prime + (b_hat - DAMPING) * (derr + _xd_d(tau)) / MASS
        return np.array([derr, xdd - _xdd_d(tau)])

    h, times, ys = 1e-3, [0.0], [np.zeros(2)]
    for segment_end in (T1, 2.5):  # land a step on the quintic's end, where x''_d jumps to zero
        a = times[-1]
        n = int(round((segment_end - a) / h))
        step = (segment_end - a) / n
        for i in range(n):
            tau, y = a + i * step, ys[-1]
            # Evaluate at the segment's own side of its ends.
            t_end = segment_end - 1e-12 if i == n - 1 else tau + step
            k1 = rate(tau, y)
            k2 = rate(tau + step / 2, y + step / 2 * k1)
            k3 = rate(tau + step / 2, y + step / 2 * k2)
            k4 = rate(t_end, y + step * k3)
            ys.append(y + step / 6 * (k1 + 2 * k2 + 2 * k3 + k4))
            times.append(tau + step)
    predicted = np.interp(t, times, np.array(ys)[:, 0])
    assert np.max(np.abs(e)) > 1e-3  # the estimation errors do show
    assert np.max(np.abs(e - predicted)) < 1e-6


def test_figure_run_agrees_and_names_its_blocks():
    out = run_figure(get_figure("fig7_12"), None, duration=2.5, omega=8.0)  # files written: test_figure_registry.py, the demo
    assert all(c.agrees for c in out.run.comparisons), [c for c in out.run.comparisons if not c.agrees]
    svg = figure_svg_text(out.run)
    for name in ("servo", "model-based portion", "desired trajectory", "plant"):
        assert name in svg
    assert math.isclose(out.run.notes["kp_prime"], 64.0)
