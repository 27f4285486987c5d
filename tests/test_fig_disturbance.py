"""Fig 7.13 and 7.14: a constant disturbance leaves f_dist / k_p under PD (7.41) and nothing under PID (7.45)."""


import numpy as np
import pytest

from drake_manip.robots.disturbance import Constant, Step
from drake_manip.figures import get_figure
from drake_manip.figures.runner import run_figure
from figure_fixtures import figure_svg_text
from drake_manip.robots.friction import FrictionModel
from drake_manip.loops.one_dof import build_one_dof_loop

MASS, DAMPING, F_DIST, GOAL = 1.5, 0.4, -3.0, 0.2
# Poles at -12 (zeta = 1): the transient (1 + 12 t) exp(-12 t) is below 1e-10 after 2.5 s.
OMEGA = 12.0
SETTINGS = dict(integrator="runge_kutta5", accuracy=1e-9)


def _servo(**gains):
    return build_one_dof_loop(controller="servo", plant_params=dict(mass=MASS, damping=DAMPING),
                              friction_estimate=FrictionModel(viscous=DAMPING), desired=GOAL,
                              disturbance=(Constant(F_DIST),), **gains)


def test_pd_steady_state_error_is_f_dist_over_kp():
    loop = _servo(omega=OMEGA, zeta=1.0)
    s = loop.simulate(2.5, positions=[GOAL], velocities=[0.0], **SETTINGS)["state"]
    kp = MASS * OMEGA**2  # (7.25)
    assert s["x"][-1] - GOAL == pytest.approx(F_DIST / kp, abs=1e-6)  # (7.41)
    assert abs(s["xdot"][-1]) < 1e-6


def test_physical_pd_rests_at_x_d_plus_f_dist_over_kp():
    loop = build_one_dof_loop(controller="pd", plant_params=dict(mass=MASS), omega=OMEGA, zeta=1.0,
                              desired=GOAL, disturbance=(Step(0.2, F_DIST),))
    s = loop.simulate(2.7, positions=[GOAL], velocities=[0.0], **SETTINGS)["state"]
    assert s["x"][-1] == pytest.approx(GOAL + F_DIST / (MASS * OMEGA**2), abs=1e-6)  # Fig 7.14


def test_pid_steady_state_error_is_zero():
    # Roots of s^3 + k'_v s^2 + k'_p s + k'_i (7.45) at -p, -p, -p: k'_v = 3p, k'_p = 3p^2, k'_i = p^3.
    p = 10.0
    loop = _servo(kp=3 * p**2, kv=3 * p, ki=p**3)
    s = loop.simulate(3.0, positions=[GOAL], velocities=[0.0], **SETTINGS)["state"]
    e = s["x"] - GOAL
    assert np.max(np.abs(e)) > 1e-3  # the disturbance did move the mass
    assert abs(e[-1]) < 1e-6


def test_disturbance_is_its_own_signal_not_the_actuation():
    loop = _servo(omega=OMEGA, zeta=1.0)
    r = loop.simulate(1.0, positions=[GOAL], velocities=[0.0], **SETTINGS)
    assert np.allclose(r["disturbance"]["f_dist"], F_DIST)
    # At rest the actuator pushes back with -f_dist (the friction term is zero at rest).
    assert r["force"]["f"][-1] == pytest.approx(-F_DIST, abs=1e-3)


@pytest.mark.parametrize("name", ["fig7_13", "fig7_14"])
def test_figure_runs_agree_and_name_their_blocks(name):
    out = run_figure(get_figure(name), None, duration=3.0, omega=10.0)  # files written: test_figure_registry.py, the demo
    assert all(c.agrees for c in out.run.comparisons), [c for c in out.run.comparisons if not c.agrees]
    svg = figure_svg_text(out.run)
    for block in ("servo", "model-based portion", "disturbance f_dist", "plant"):
        assert block in svg
