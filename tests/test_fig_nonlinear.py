"""Fig 7.11: a mass with viscous and Coulomb friction under f = m^ f' + b^(x') behaves as the unit mass (7.33)."""

import math

import numpy as np
import pytest

from drake_manip.figures import get_figure
from drake_manip.figures.runner import run_figure
from figure_fixtures import figure_svg_text
from drake_manip.robots.friction import FrictionModel
from drake_manip.loops.one_dof import build_one_dof_loop

TIGHT = dict(integrator="runge_kutta5", accuracy=1e-10)
MASS, OMEGA, ZETA, GOAL = 3.0, 5.0, 0.6, 0.8
FRICTION = FrictionModel(viscous=1.2, coulomb=2.0, smoothing_velocity=0.02)


def _loop(friction_estimate):
    return build_one_dof_loop(controller="servo", plant_params=dict(mass=MASS), friction=FRICTION,
                              omega=OMEGA, zeta=ZETA, friction_estimate=friction_estimate,
                              desired=GOAL)


def _unit_mass(t):
    """x'' + 2 zeta omega x' + omega^2 (x - x_d) = 0 from rest at 0, by hand."""
    wd = OMEGA * math.sqrt(1 - ZETA**2)
    return GOAL - GOAL * np.exp(-ZETA * OMEGA * t) * (np.cos(wd * t) + ZETA * OMEGA / wd * np.sin(wd * t))


def _rk4_uncompensated(t_end, h):
    """(7.33) with beta = 0: m x'' + b(x') = m f', f' = -k'_v x' - k'_p (x - x_d); classical RK4."""
    kp, kv = OMEGA**2, 2 * ZETA * OMEGA

    def rate(y):
        x, v = y
        b = 1.2 * v + 2.0 * math.tanh(v / 0.02)
        return np.array([v, (MASS * (-kv * v - kp * (x - GOAL)) - b) / MASS])

    n = int(round(t_end / h))
    ys = [np.zeros(2)]
    for _ in range(n):
        y = ys[-1]
        k1 = rate(y)
        k2 = rate(y + h / 2 * k1)
        k3 = rate(y + h / 2 * k2)
        k4 = rate(y + h * k3)
        ys.append(y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4))
    return np.arange(n + 1) * h, np.array(ys)


def test_friction_compensated_mass_behaves_as_the_unit_mass():
    s = _loop(FRICTION).simulate(2.0, positions=[0.0], velocities=[0.0], **TIGHT)["state"]
    assert np.max(np.abs(s["x"] - _unit_mass(s.time))) < 1e-6


def test_without_beta_the_loop_follows_733_not_the_unit_mass():
    s = _loop(None).simulate(2.0, positions=[0.0], velocities=[0.0], **TIGHT)["state"]
    t, y = _rk4_uncompensated(2.0, 2e-4)
    assert np.max(np.abs(s["x"] - np.interp(s.time, t, y[:, 0]))) < 1e-6
    assert np.max(np.abs(s["x"] - _unit_mass(s.time))) > 1e-2


def test_figure_run_agrees_and_names_its_blocks():
    out = run_figure(get_figure("fig7_11"), None, duration=2.0)  # files written: test_figure_registry.py, the demo
    assert all(c.agrees for c in out.run.comparisons), [c for c in out.run.comparisons if not c.agrees]
    svg = figure_svg_text(out.run)
    for name in ("servo", "model-based portion", "friction b(x, x')", "goal x_d", "plant"):
        assert name in svg


def test_figure_rejects_a_negative_zeta():
    with pytest.raises(ValueError, match="zeta must be non-negative"):
        get_figure("fig7_11").run(duration=1.0, zeta=-0.5)
