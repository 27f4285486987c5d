"""Fig 7.9: PD goal control against (7.22); Linearize poles against the design; the 1-DOF builder's checks."""

import html
import math

import numpy as np
import pytest
from pydrake.systems.framework import InputPortSelection, OutputPortSelection
from pydrake.systems.primitives import Linearize

from drake_manip.figures import get_figure
from drake_manip.figures.pd_goal import build
from drake_manip.figures.runner import run_figure
from drake_manip.robots.friction import FrictionModel
from drake_manip.output.graphviz import diagram_dot, render_dot
from drake_manip.loops.one_dof import build_one_dof_loop

TIGHT = dict(integrator="runge_kutta5", accuracy=1e-10)


def _closed_form_722(t, omega, zeta, x0, x_d):
    """x(t) of x'' + 2 zeta omega x' + omega^2 x = omega^2 x_d from rest at x0 (zeta < 1), by hand."""
    wd = omega * math.sqrt(1 - zeta**2)
    a = x0 - x_d
    return x_d + np.exp(-zeta * omega * t) * (a * np.cos(wd * t) + zeta * omega * a / wd * np.sin(wd * t))


def _poles(loop, x_d):
    context = loop.create_context(positions=[x_d], velocities=[0.0])
    linear = Linearize(loop.diagram, context, InputPortSelection.kNoInput, OutputPortSelection.kNoOutput)
    return np.sort_complex(np.linalg.eigvals(linear.A()))


@pytest.mark.parametrize("mass, omega, zeta", [(3.0, 5.0, 0.3), (0.5, 12.0, 0.8)])
def test_pd_response_equals_closed_form_722(mass, omega, zeta):
    x0, x_d = -0.2, 0.7
    loop = build_one_dof_loop(controller="pd", plant_params=dict(mass=mass), omega=omega, zeta=zeta,
                              desired=x_d)
    # The designed physical gains (7.25, 7.26).
    assert loop.info["kp"] == pytest.approx(mass * omega**2)
    assert loop.info["kv"] == pytest.approx(2 * mass * zeta * omega)
    s = loop.simulate(2.0, positions=[x0], velocities=[0.0], **TIGHT)["state"]
    assert np.max(np.abs(s["x"] - _closed_form_722(s.time, omega, zeta, x0, x_d))) < 1e-6


@pytest.mark.parametrize("controller", ["pd", "servo"])
@pytest.mark.parametrize("omega, zeta", [(4.0, 0.5), (7.0, 0.9)])
def test_linearized_closed_loop_has_the_design_poles(controller, omega, zeta):
    loop = build_one_dof_loop(controller=controller, plant_params=dict(mass=2.5, damping=0.3),
                              omega=omega, zeta=zeta, desired=1.0,
                              friction_estimate=FrictionModel(viscous=0.3) if controller == "servo" else None)
    poles = _poles(loop, 1.0)
    if controller == "pd":  # the joint damping adds to k_v: zeta = (k_v + b) / (2 sqrt(k_p m)) (7.24)
        kp, kv, m = loop.info["kp"], loop.info["kv"] + 0.3, 2.5
        omega, zeta = math.sqrt(kp / m), kv / (2 * math.sqrt(kp * m))
    wd = omega * math.sqrt(1 - zeta**2)
    expected = np.sort_complex(np.array([-zeta * omega - 1j * wd, -zeta * omega + 1j * wd]))
    assert np.max(np.abs(poles - expected)) < 1e-9


def test_spring_only_is_stable_but_not_asymptotically_stable():
    omega = 4.0
    loop = build(omega, 0.0, spring_only=True)
    poles = _poles(loop, 1.0)
    assert np.max(np.abs(poles.real)) < 1e-12  # (7.16): on the imaginary axis
    assert np.sort(poles.imag) == pytest.approx([-omega, omega], abs=1e-9)


def test_figure_run_agrees(tmp_path):
    out = run_figure(get_figure("fig7_09"), tmp_path, duration=3.0, omega=5.0, zeta=0.4)
    assert all(c.agrees for c in out.run.comparisons), [c for c in out.run.comparisons if not c.agrees]
    assert any("Linearize" in c.quantity and c.tolerance == 1e-9 for c in out.run.comparisons)
    svg = html.unescape(out.files["svg"].read_text())
    for name in ("PD controller", "goal x_d", "plant"):
        assert name in svg


@pytest.mark.parametrize("omega", [0.5, 4.0, 20.0])
def test_pole_tolerance_holds_the_eigenvalues_of_the_design(omega):
    """s^2 + 2 zeta omega s + omega^2 as a matrix in other coordinates (T A T^-1, as a
    linearization gives it), eigenvalues by numpy: a simple pair within 1e-9 rad/s, the double
    pole of zeta = 1 (about 3e-8 off at omega = 4) within 1e-6 omega."""
    from drake_manip.design import pole_tolerance

    t = np.array([[1.0, 0.3], [0.7, 2.0]])
    for zeta in (0.3, 0.9, 1.0, 1.0005, 2.0):
        a = t @ np.array([[0.0, 1.0], [-omega**2, -2.0 * zeta * omega]]) @ np.linalg.inv(t)
        root = np.sqrt(complex(zeta**2 - 1.0))
        expected = np.sort_complex([-zeta * omega - omega * root, -zeta * omega + omega * root])
        error = np.max(np.abs(np.sort_complex(np.linalg.eigvals(a)) - expected))
        assert error <= pole_tolerance(omega, zeta), (zeta, error)
    assert pole_tolerance(omega, 0.5) == 1e-9 and pole_tolerance(omega, 1.0) == 1e-6 * omega


def test_the_critically_damped_design_meets_every_prediction():
    """zeta = 1, the chapter's usual design: the Linearize poles meet the double pole -omega."""
    run = get_figure("fig7_09").run(3.0, zeta=1.0)
    assert all(c.agrees for c in run.comparisons), [c for c in run.comparisons if not c.agrees]
    pole = next(c for c in run.comparisons if "Linearize" in c.quantity)
    assert pole.tolerance == pytest.approx(4e-6)


def test_servo_loop_names_its_blocks():
    loop = build_one_dof_loop(controller="servo", omega=3.0, friction=FrictionModel(coulomb=1.0),
                              friction_estimate=FrictionModel(coulomb=1.0), disturbance=(),
                              delay=0.01)
    svg = html.unescape(render_dot(diagram_dot(loop.diagram), "svg").decode())
    for name in ("servo", "model-based portion", "friction b(x, x')", "time delay", "goal x_d", "plant"):
        assert name in svg


@pytest.mark.parametrize("kwargs, message", [
    (dict(model="two_link_arm"), "model must be one of"),
    (dict(controller="pid"), "controller must be one of"),
    (dict(controller=None, omega=2.0), "passive loop .* takes no omega"),
    (dict(controller="pd", omega=2.0, ki=1.0), "need controller='servo'"),
    (dict(omega=2.0, delay=-0.1), "delay must be positive"),
    (dict(omega=2.0, delay=0.1, delay_steps=0), "delay_steps must be a positive integer"),
    (dict(omega=2.0, sampling_period=0.0), "sampling_period must be positive"),
    (dict(omega=2.0, mass_estimate=-1.0), "mass_estimate must be positive"),
    (dict(omega=2.0, desired="far"), "desired must be a number"),
    (dict(omega=2.0, friction=0.3), "friction must be a FrictionModel"),
    (dict(omega=2.0, friction_estimate=0.3), "friction_estimate must be a FrictionModel"),
    (dict(controller="pd", omega=2.0, kp=1.0, kv=1.0), "either omega .* or kp and kv"),
    (dict(omega=-2.0), "omega must be positive"),
    (dict(omega=2.0, plant_params=dict(mass=0.0)), "mass must be positive"),
])
def test_builder_rejects_bad_arguments(kwargs, message):
    with pytest.raises(ValueError, match=message):
        build_one_dof_loop(**kwargs)
