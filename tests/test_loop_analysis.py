"""Loop analysis (drake_manip.analysis): closed loops, loop transfers, margins, design checks, step metrics.

Every expected number comes from a closed form or an independent computation (numpy, scipy).
"""

import math

import control
import numpy as np
import pytest
import scipy.linalg
from pydrake.systems.controllers import PidController
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Linearize
from scipy.optimize import brentq

from drake_manip.analysis import (Design, closed_loop, design_check, design_of, loop_transfer, margins,
                                  mode_of, spectral_abscissa, stability_limit, step_metrics)
from drake_manip.control.operational_space import OperationalSpaceController
from drake_manip.control.task_space import OperationalTask
from drake_manip.figures import get_figure
from drake_manip.loops import LoopBuilder, SimulationDiverged, build_computed_torque_loop, build_one_dof_loop
from drake_manip.robots.models import FlexibleJointParams, flexible_joint_resonance, make_plant

NO_DAMPING = dict(damping=0.0, effort_limit=1e12)


def unit_mass_loop(omega, zeta, **kw):
    return build_one_dof_loop(controller="servo", omega=omega, zeta=zeta, desired=1.0,
                              plant_params=NO_DAMPING, **kw)


def design_poles(omega, zeta):
    wd = omega * np.sqrt(1 - zeta**2 + 0j)
    return np.sort_complex(np.array([-zeta * omega + 1j * wd, -zeta * omega - 1j * wd]))


def assert_same_poles(actual, expected, atol=1e-8):
    """Every expected pole matched by its own actual pole within atol (order-free)."""
    actual = list(np.asarray(actual, dtype=complex))
    assert len(actual) == len(expected), (actual, expected)
    for p in np.asarray(expected, dtype=complex):
        i = int(np.argmin(np.abs(np.array(actual) - p)))
        assert abs(actual[i] - p) < atol, (actual, expected)
        actual.pop(i)


# ----------------------------------------------------------------------------- PD loop transfer
@pytest.mark.parametrize("omega, zeta", [(2.0, 0.3), (5.0, 0.7), (10.0, 1.0), (25.0, 1.5)])
def test_unit_mass_pd_margins_equal_the_closed_forms(omega, zeta):
    kp, kv = omega**2, 2 * zeta * omega
    loop = unit_mass_loop(omega, zeta)
    L = loop_transfer(loop)
    # L(s) = (k'_v s + k'_p) / s^2 at every frequency.
    for w in (0.3, 1.0, 7.0, 40.0):
        s = 1j * w
        assert complex(np.squeeze(L(s))) == pytest.approx((kv * s + kp) / s**2, rel=1e-12)
    # omega_c^4 = k'_v^2 omega_c^2 + k'_p^2; PM = atan(k'_v omega_c / k'_p); DM = PM / omega_c.
    wc = math.sqrt((kv**2 + math.sqrt(kv**4 + 4 * kp**2)) / 2)
    pm = math.atan2(kv * wc, kp)
    (m,) = margins(loop)
    assert m.gain_crossover_rad_s == pytest.approx(wc, rel=1e-6)
    assert m.phase_margin_deg == pytest.approx(math.degrees(pm), rel=1e-6)
    assert m.delay_margin_s == pytest.approx(pm / wc, rel=1e-6)
    assert m.gain_margin == math.inf and math.isnan(m.phase_crossover_rad_s)
    assert margins(control.tf([kv, kp], [1, 0, 0])).phase_margin_deg == pytest.approx(math.degrees(pm), rel=1e-6)


def test_closed_loop_names_its_signals_and_closes_the_loop_transfer():
    loop = unit_mass_loop(6.0, 0.5)
    cl = closed_loop(loop)
    assert "goal x_d:desired_state[0]" in cl.input_labels
    assert cl.output_labels[:2] == ["plant:state[0]", "plant:state[1]"]
    # x / x_d = k'_p / (s^2 + k'_v s + k'_p) (7.22, the servo without feed-forward of x'_d = 0).
    G = cl[cl.output_index["plant:state[0]"], cl.input_index["goal x_d:desired_state[0]"]]
    for w in (0.5, 6.0, 30.0):
        s = 1j * w
        assert complex(np.squeeze(G(s))) == pytest.approx(36.0 / (s * s + 6.0 * s + 36.0), rel=1e-12)
    # Drake's own Linearize of the whole (continuous) Diagram gives the same poles.
    context = loop.create_context(positions=[1.0], velocities=[0.0])
    drake_poles = np.linalg.eigvals(Linearize(loop.diagram, context).A())
    assert_same_poles(control.poles(cl), drake_poles, atol=1e-12)


# ----------------------------------------------------------------------------- figures against the design
def _char_poly_close(poles, design):
    """The characteristic polynomials agree (robust for repeated poles)."""
    np.testing.assert_allclose(np.real(np.poly(poles)), np.real(np.poly(design)), rtol=1e-8, atol=1e-8)


@pytest.mark.parametrize("name", ["fig7_09", "fig7_12", "fig7_13", "fig7_15"])
@pytest.mark.parametrize("omega, zeta", [(4.0, 0.5), (9.0, 0.8)])
def test_linear_figures_have_the_designed_poles(name, omega, zeta):
    check = design_check(get_figure(name).diagram(omega=omega, zeta=zeta))
    assert check.design.omega == pytest.approx((omega,), rel=1e-12)
    assert check.design.zeta == pytest.approx((zeta,), rel=1e-12)
    assert_same_poles(check.poles, design_poles(omega, zeta), atol=1e-8)
    assert check.max_error < 1e-8
    (mode,) = [m for m in check.modes if m.pole.imag > 0]
    assert mode.omega_n == pytest.approx(omega, rel=1e-9) and mode.zeta == pytest.approx(zeta, rel=1e-9)


def test_fig7_11_without_friction_and_fig7_14_with_and_without_ki():
    omega, zeta = 7.0, 0.6
    check = design_check(unit_mass_loop(omega, zeta))  # Fig 7.11 without friction
    assert_same_poles(check.poles, design_poles(omega, zeta), atol=1e-8)
    pd = build_one_dof_loop(controller="servo", omega=omega, zeta=zeta, plant_params=NO_DAMPING)
    assert_same_poles(design_check(pd).poles, design_poles(omega, zeta), atol=1e-8)
    ki = 40.0
    pid = build_one_dof_loop(controller="servo", omega=omega, zeta=zeta, ki=ki, plant_params=NO_DAMPING)
    check = design_check(pid)
    assert check.design.ki == (ki,)
    # s^3 + k'_v s^2 + k'_p s + k'_i (7.43)
    _char_poly_close(check.poles, np.roots([1.0, 2 * zeta * omega, omega**2, ki]))
    assert check.max_error < 1e-8
    # The figure's own PID Diagram: its poles are the roots of its cubic (a repeated root).
    fig = design_check(get_figure("fig7_14").diagram(omega=omega, zeta=zeta))
    _char_poly_close(fig.poles, fig.design.poles)


@pytest.mark.parametrize("state", [dict(time=0.0, positions=[0.1, 0.2], velocities=[0.0, 0.0]),
                                   dict(time=0.7, positions=[1.2, -0.4], velocities=[0.5, -1.0]),
                                   dict(time=1.5, positions=[-0.8, 2.0], velocities=[-2.0, 0.3])])
def test_fig7_19_computed_torque_has_the_designed_poles_at_any_state(state):
    omega, zeta = 6.0, 0.7
    check = design_check(get_figure("fig7_19").diagram(omega=omega, zeta=zeta), at=state)
    expected = np.sort_complex(np.concatenate([design_poles(omega, zeta)] * 2))
    assert_same_poles(check.poles, expected, atol=1e-8)


@pytest.mark.parametrize("q_star", [[0.5, 1.3], [-0.3, 0.9], [1.1, -1.6]])
def test_fig7_21_operational_space_has_the_designed_task_poles_at_several_poses(q_star):
    omega, zeta = np.array([6.0, 9.0]), np.array([0.5, 0.3])
    plant, _ = make_plant("two_link_arm")
    task = OperationalTask(axes=("x", "z"))
    osc = OperationalSpaceController(make_plant("two_link_arm")[0], task, omega=omega, zeta=zeta)
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q_star)
    p = plant.GetFrameByName("end_effector").CalcPoseInWorld(context).translation()
    lb = LoopBuilder("operational space")
    lb.add("plant", plant)
    lb.add("controller", osc)
    goal = lb.add("x_goal", ConstantVectorSource(np.concatenate([[1.0, 0.0, 0.0, 0.0], p])))
    lb.connect(plant.get_state_output_port(), osc.get_input_port_estimated_state())
    lb.connect(goal.get_output_port(), osc.get_input_port_X_WE_desired())
    lb.connect(osc.get_output_port_actuation(), plant.get_actuation_input_port())
    loop = lb.build(plant)
    check = design_check(loop, at=dict(positions=q_star, velocities=[0.0, 0.0]))
    assert check.design.omega == pytest.approx(tuple(omega)) and check.design.zeta == pytest.approx(tuple(zeta))
    expected = np.concatenate([design_poles(w, z) for w, z in zip(omega, zeta)])
    assert_same_poles(check.poles, expected, atol=1e-8)


@pytest.mark.parametrize("ratio", [0.8, 1.2])
def test_computed_torque_with_a_mass_error_has_the_roots_of_765(ratio):
    # 1 x'' = (m^ / m) f' (7.65 at rest): s^2 + (m^/m) k'_v s + (m^/m) k'_p.
    omega, zeta, mass = 5.0, 0.6, 2.0
    loop = build_one_dof_loop(controller="servo", omega=omega, zeta=zeta, mass_estimate=ratio * mass,
                              plant_params=dict(NO_DAMPING, mass=mass))
    check = design_check(loop)
    expected = np.roots([1.0, ratio * 2 * zeta * omega, ratio * omega**2])
    assert_same_poles(check.poles, expected, atol=1e-8)


@pytest.mark.parametrize("ratio", [0.8, 1.2])
@pytest.mark.parametrize("q_rest", [[0.3, 1.1], [-1.0, -0.4]])
def test_two_link_computed_torque_with_a_mass_error_has_the_roots_of_765(ratio, q_rest):
    # Horizontal plane (g = 0), point masses, no rotor inertia: M^ = ratio M, and at rest (v = 0)
    # M q'' = M^ tau' (7.65), so each joint is s^2 + ratio k'_v s + ratio k'_p.
    omega, zeta = 6.0, 0.7
    loop = build_computed_torque_loop("two_link_arm", plant_params=dict(plane="horizontal"),
                                      mass_scale=ratio, omega=omega, zeta=zeta, desired=q_rest)
    check = design_check(loop, at=dict(positions=q_rest, velocities=[0.0, 0.0]))
    expected = np.roots([1.0, ratio * 2 * zeta * omega, ratio * omega**2])
    assert_same_poles(check.poles, np.concatenate([expected, expected]), atol=1e-8)


# ----------------------------------------------------------------------------- sampled loop
def _zoh_loop_matrix(kp, kv, T):
    """The sampled servo on the unit mass: x_{k+1} = (Ad + Bd K) x_k, the force held (scipy expm)."""
    Ac = np.array([[0.0, 1.0], [0.0, 0.0]])
    Bc = np.array([[0.0], [1.0]])
    big = scipy.linalg.expm(np.block([[Ac, Bc], [np.zeros((1, 3))]]) * T)
    Ad, Bd = big[:2, :2], big[:2, 2:]
    return Ad + Bd @ np.array([[-kp, -kv]])


@pytest.mark.parametrize("omega, zeta, T", [(5.0, 1.0, 0.02), (12.0, 0.5, 0.01), (30.0, 0.7, 0.02)])
def test_sampled_loop_poles_are_the_exact_zoh_eigenvalues(omega, zeta, T):
    loop = unit_mass_loop(omega, zeta, sampling_period=T)
    cl = closed_loop(loop)
    assert cl.dt == T
    z = np.asarray(control.poles(cl))
    expected = np.linalg.eigvals(_zoh_loop_matrix(omega**2, 2 * zeta * omega, T))
    nonzero = z[np.abs(z) > 1e-12]
    assert_same_poles(nonzero, expected, atol=1e-10)
    assert np.sum(np.abs(z) <= 1e-12) == cl.nstates - 2  # the held command's sample


@pytest.mark.parametrize("zeta, T", [(1.0, 0.02), (0.6, 0.01)])
def test_sampled_loop_stability_limit_equals_the_exact_discrete_boundary(zeta, T):
    def rho(omega):
        return np.max(np.abs(np.linalg.eigvals(_zoh_loop_matrix(omega**2, 2 * zeta * omega, T)))) - 1.0

    exact = brentq(rho, 0.1 / T, 3.0 / T, xtol=1e-14)
    found = stability_limit(lambda w: unit_mass_loop(w, zeta, sampling_period=T), 0.1 / T, 3.0 / T)
    assert found == pytest.approx(exact, rel=1e-6)
    if zeta == 1.0:
        assert found == pytest.approx(1.0 / T, rel=1e-6)  # omega T = 1
    # At the limit the margins vanish: gain margin one.
    (m,) = margins(unit_mass_loop(found * (1 - 1e-7), zeta, sampling_period=T))
    assert m.gain_margin == pytest.approx(1.0, abs=1e-5) or m.phase_margin_deg == pytest.approx(0.0, abs=1e-3)


# ----------------------------------------------------------------------------- delayed loop
def _converges(delay, omega, zeta, steps=50, duration=9.0):
    """The simulated error's late oscillation is smaller than its early one (a diverged run: no)."""
    loop = unit_mass_loop(omega, zeta, delay=delay, delay_steps=steps)
    try:
        x = loop.simulate(duration, positions=[0.0], divergence_limit=1e6)["state"]
    except SimulationDiverged:
        return False
    e = np.abs(x["x"] - 1.0)
    early = np.max(e[(x.time > 2.0) & (x.time < 3.5)])
    late = np.max(e[x.time > duration - 1.5])
    return late < early


def test_delay_margin_predicts_where_the_simulated_loop_stops_converging():
    omega, zeta = 10.0, 0.7
    (m,) = margins(unit_mass_loop(omega, zeta))
    lo, hi = 0.9 * m.delay_margin_s, 1.1 * m.delay_margin_s
    assert _converges(lo, omega, zeta) and not _converges(hi, omega, zeta)
    for _ in range(4):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _converges(mid, omega, zeta) else (lo, mid)
    assert 0.5 * (lo + hi) == pytest.approx(m.delay_margin_s, rel=0.02)


def test_delay_line_is_exact_in_discrete_time_and_pade_keeps_it_continuous():
    omega, zeta, delay, steps = 8.0, 0.7, 0.04, 8
    loop = unit_mass_loop(omega, zeta, delay=delay, delay_steps=steps)
    h = delay / steps
    cl = closed_loop(loop)
    assert cl.dt == pytest.approx(h)
    # Independent model: the plant's ZOH with the force sampled and delayed N samples.
    kp, kv = omega**2, 2 * zeta * omega
    Ac = np.array([[0.0, 1.0], [0.0, 0.0]])
    big = scipy.linalg.expm(np.block([[Ac, np.array([[0.0], [1.0]])], [np.zeros((1, 3))]]) * h)
    Ad, Bd = big[:2, :2], big[:2, 2:]
    n = 2 + steps
    A = np.zeros((n, n))
    A[:2, :2] = Ad
    A[:2, 2:3] = Bd  # the oldest buffered force acts over the period
    for i in range(2, n - 1):
        A[i, i + 1] = 1.0
    A[n - 1, :2] = [-kp, -kv]
    expected = np.linalg.eigvals(A)
    z = np.asarray(control.poles(cl))
    for p in expected:
        assert np.min(np.abs(z - p)) < 1e-7
    continuous = closed_loop(loop, pade=6)
    assert continuous.dt == 0
    # The Pade loop transfer equals L(s) e^{-s tau} at low frequency.
    L = loop_transfer(loop, pade=6)
    for w in (1.0, 5.0, 10.0):
        s = 1j * w
        assert complex(np.squeeze(L(s))) == pytest.approx((kv * s + kp) / s**2 * np.exp(-s * delay), rel=1e-6)


# ----------------------------------------------------------------------------- flexible joint
def test_flexible_joint_resonance_sits_at_the_model_frequencies():
    params = FlexibleJointParams()
    loop = build_one_dof_loop(model="flexible_joint", controller="servo", omega=6.0, zeta=1.0,
                              desired=1.0, plant_params=dict(effort_limit=1e12))
    L = loop_transfer(loop)
    pole_modes = [mode_of(p) for p in control.poles(L) if abs(p) > 1e-6]
    zero_modes = [mode_of(z) for z in control.zeros(L) if abs(z.imag) > 1e-6]
    peak = min(pole_modes, key=lambda m: m.zeta)  # the lightly damped structural mode
    notch = min(zero_modes, key=lambda m: m.zeta)
    assert peak.omega_n == pytest.approx(flexible_joint_resonance(params), rel=1e-6)
    assert notch.omega_n == pytest.approx(flexible_joint_resonance(params, clamped_motor=True), rel=1e-6)
    # |L| peaks near the free resonance (lightly damped): above the neighbouring frequencies.
    w = flexible_joint_resonance(params)
    assert abs(np.squeeze(L(1j * w))) > 5 * abs(np.squeeze(L(1j * 0.8 * w)))


# ----------------------------------------------------------------------------- a user's Diagram
def test_users_diagram_with_drake_pid_controller():
    m, kp, ki, kd = 1.5, 40.0, 30.0, 9.0
    builder = DiagramBuilder()
    plant, _ = make_plant("prismatic_1dof", mass=m, damping=0.0, effort_limit=1e12)
    builder.AddNamedSystem("plant", plant)
    pid = builder.AddNamedSystem("pid", PidController([kp], [ki], [kd]))
    goal = builder.AddNamedSystem("goal", ConstantVectorSource([0.5, 0.0]))
    builder.Connect(plant.get_state_output_port(), pid.get_input_port_estimated_state())
    builder.Connect(goal.get_output_port(), pid.get_input_port_desired_state())
    builder.Connect(pid.get_output_port_control(), plant.get_actuation_input_port())
    diagram = builder.Build()
    cl = closed_loop(diagram, at=dict(positions=[0.5], velocities=[0.0]))
    _char_poly_close(control.poles(cl), np.roots([m, kd, kp, ki]))
    L = loop_transfer(diagram)
    # L = (k_d s^2 + k_p s + k_i) / (m s^3): |L| = 1 where (k_i - k_d w^2)^2 + k_p^2 w^2 = m^2 w^6.
    roots = np.roots([m**2, -kd**2, -(kp**2 - 2 * ki * kd), -ki**2])
    wc = math.sqrt(max(r.real for r in roots if abs(r.imag) < 1e-9 and r.real > 0))
    s = 1j * wc
    pm = 180.0 + math.degrees(np.angle((kd * s * s + kp * s + ki) / (m * s**3)))
    (mg,) = margins(diagram)
    assert mg.gain_crossover_rad_s == pytest.approx(wc, rel=1e-6)
    assert mg.phase_margin_deg == pytest.approx(pm, rel=1e-6)
    assert design_of(diagram) is None  # Drake's PidController carries no chapter design


# ----------------------------------------------------------------------------- step metrics
def test_step_metrics_equal_step_info_of_the_linear_model():
    omega, zeta = 6.0, 0.4
    loop = build_one_dof_loop(controller="servo", omega=omega, zeta=zeta, desired=1.0, plant_params=NO_DAMPING,
                              log_period=1e-3)
    result = loop.simulate(4.0, positions=[0.0], integrator="runge_kutta5", accuracy=1e-10)
    metrics = step_metrics(result, goal=1.0)
    cl = closed_loop(loop)
    G = cl[cl.output_index["plant:state[0]"], cl.input_index["goal x_d:desired_state[0]"]]
    t = result["state"].time
    info = control.step_info(G, T=t)
    for key in ("RiseTime", "SettlingTime", "Overshoot", "Peak", "PeakTime"):
        assert metrics[key] == pytest.approx(info[key], rel=1e-6, abs=2e-3)
    # The overshoot of (7.22): 100 exp(-pi zeta / sqrt(1 - zeta^2)) %.
    assert metrics["Overshoot"] == pytest.approx(100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)),
                                                 rel=1e-4)


# ----------------------------------------------------------------------------- bad input
def test_bad_arguments_name_the_argument():
    loop = unit_mass_loop(5.0, 0.7)
    with pytest.raises(TypeError, match="loop"):
        closed_loop("not a loop")
    with pytest.raises(TypeError, match="at"):
        closed_loop(loop, at=[1.0])
    with pytest.raises(ValueError, match="at positions"):
        closed_loop(loop, at=dict(positions=[1.0, 2.0]))
    with pytest.raises(ValueError, match="at takes"):
        closed_loop(loop, at=dict(speed=1.0))
    with pytest.raises(ValueError, match="pade"):
        closed_loop(loop, pade=0)
    with pytest.raises(ValueError, match="break_at"):
        loop_transfer(loop, ("no such system", "u"))
    with pytest.raises(ValueError, match="break_at"):
        loop_transfer(loop, ("plant", "no such port"))
    with pytest.raises(ValueError, match="channel"):
        loop_transfer(loop, channel=3)
    with pytest.raises(ValueError, match="L must be single-input"):
        margins(control.ss(np.zeros((1, 1)), np.zeros((1, 2)), np.zeros((2, 1)), np.zeros((2, 2))))
    with pytest.raises(ValueError, match="lo"):
        stability_limit(lambda w: unit_mass_loop(w, 1.0, sampling_period=0.02), 10.0, 5.0)
    with pytest.raises(ValueError, match="stable at lo"):
        stability_limit(lambda w: unit_mass_loop(w, 1.0, sampling_period=0.02), 1.0, 10.0)
    with pytest.raises(TypeError, match="design"):
        design_check(loop, design=dict(omega=1.0))
    with pytest.raises(ValueError, match="zero size"):
        step_metrics(loop.simulate(0.1, positions=[1.0]), goal=1.0)
    assert spectral_abscissa(control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]])) == -1.0
    assert isinstance(design_of(loop), Design)
