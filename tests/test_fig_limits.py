"""Section 7.4.1: sampling, delay and an unmodelled resonance limit omega; a diverging run says when and what."""

import html
import math

import numpy as np
import pytest
from pydrake.systems.framework import InputPortSelection, OutputPortSelection
from pydrake.systems.primitives import Linearize

from drake_manip.figures import get_figure
from drake_manip.figures.runner import run_figure
from drake_manip.design import max_admissible_omega
from drake_manip.analysis.measurements import crossing_times, damped_frequency
from drake_manip.loops.one_dof import build_one_dof_loop
from drake_manip.loops.simulation import SimulationDiverged

SETTINGS = dict(integrator="runge_kutta5", accuracy=1e-10)
UNLIMITED = dict(effort_limit=1e12)  # the chapter's loops have no actuator saturation


def _design(t, omega):
    """The design (7.22) with zeta = 1 from rest at 0 to the goal 1: 1 - (1 + omega t) exp(-omega t)."""
    return 1.0 - (1.0 + omega * t) * np.exp(-omega * t)


def _zoh_samples(omega, period, n, delay_steps=0):
    """The unit mass under f' = -omega^2 (x - 1) - 2 omega x' computed at t_k, applied over
    [t_{k+N}, t_{k+N+1}) and held: exact positions x_k at the samples (by hand, numpy)."""
    kp, kv = omega**2, 2 * omega
    x, v, f = [0.0], [0.0], []
    for k in range(n):
        f.append(-kp * (x[k] - 1.0) - kv * v[k])
        u = f[k - delay_steps] if k >= delay_steps else 0.0
        x.append(x[k] + period * v[k] + 0.5 * period**2 * u)
        v.append(v[k] + period * u)
    return np.array(x)


def _sampled(omega, period, **kwargs):
    return build_one_dof_loop(controller="servo", omega=omega, desired=1.0, sampling_period=period,
                              log_period=period / 10, plant_params=UNLIMITED, **kwargs)


def test_sampled_servo_matches_the_exact_zero_order_hold_recursion():
    T = 0.02
    omega = max_admissible_omega(sampling_period=T)[0]  # at the rule: omega T = 0.2
    s = _sampled(omega, T).simulate(1.0, positions=[0.0], **SETTINGS)["state"]
    x_k = _zoh_samples(omega, T, 50)
    assert s.time[::10] == pytest.approx(np.arange(51) * T, abs=1e-12)
    assert np.max(np.abs(s["x"][::10] - x_k)) < 1e-9


def test_sampled_controller_within_beyond_and_far_beyond_the_limit():
    T = 0.02
    omega_max = max_admissible_omega(sampling_period=T)[0]
    assert omega_max == pytest.approx(1 / T / 5)  # omega_sampling / 5 with omega_sampling = 1 / T

    def run(ratio, duration):
        loop = _sampled(ratio * omega_max, T)
        try:
            s = loop.simulate(duration, positions=[0.0], **SETTINGS)["state"]
        except SimulationDiverged as err:
            return None, err
        n = int(round(duration / T))
        x_k = _zoh_samples(ratio * omega_max, T, n)
        on_samples = float(np.max(np.abs(x_k - _design(np.arange(n + 1) * T, ratio * omega_max))))
        return (float(np.max(np.abs(s["x"] - _design(s.time, ratio * omega_max)))), on_samples), None

    # The exact held-command samples: 0.039 of the step at the limit, 0.107 at 2.5 times it.
    (within, within_samples), _ = run(1.0, 1.5)
    (beyond, beyond_samples), _ = run(2.5, 1.5)
    assert within_samples <= within < 0.05
    assert 0.1 < beyond_samples <= beyond
    assert beyond > 2 * within
    # 5.5 times the limit is omega T = 1.1, past the zeta = 1 boundary omega T = 1: |z| = 1.27.
    result, err = run(5.5, 2.0)
    assert result is None
    assert err is not None and err.signal in ("x_x", "x_v") and 0.0 < err.time < 2.0
    assert f"t = {err.time:.6g} s" in str(err) and err.signal in str(err)


def test_limit_sampling_reports_the_diverged_run_and_the_stability_boundary():
    T = 0.05
    run = get_figure("limit_sampling").run(period=T)
    notes = run.notes
    assert notes["omega_sampling"] == pytest.approx(1 / T)
    assert notes["omega_max"] == pytest.approx(1 / (5 * T))
    assert notes["ratios"] == (0.5, 1.0, 2.5, 5.5)
    # zeta = 1: the held PD loop is stable iff omega T < 1 (Jury: k'v T < 2), 5 times the limit.
    assert notes["stable_up_to_omega_T"] == pytest.approx(1.0, abs=1e-5)
    assert notes["stable_up_to_ratio"] == pytest.approx(5.0, abs=1e-4)
    diverged = notes["diverged"]
    assert [diverged[k] for k in ("0.5", "1.0", "2.5")] == [None, None, None]
    assert 0.0 < diverged["5.5"] < 2.0
    assert set(run.results) == {"ratio_0_5", "ratio_1", "ratio_2_5", "ratio_5_5"}
    x = run.results["ratio_5_5"]["state"]["x"]
    assert x.size > 10 and np.all(np.isfinite(x))  # what was logged until it stopped
    by_name = {c.quantity: c for c in run.comparisons}
    at = by_name["deviation at the limit, omega = 1 omega_s/5 (design band 0.1)"]
    past = by_name["deviation beyond the limit, omega = 2.5 omega_s/5 (design band 0.1)"]
    assert at.measured < 0.1 < past.measured and at.agrees and past.agrees


def test_diverging_run_stops_with_time_and_signal_in_the_message():
    delay = 0.05
    omega = 3.0 * max_admissible_omega(delay=delay)[0]  # 3 x omega_delay / 3: far beyond
    loop = build_one_dof_loop(controller="servo", omega=omega, desired=1.0, delay=delay,
                              plant_params=UNLIMITED)
    with pytest.raises(SimulationDiverged, match=r"diverged at t = [0-9.]+ s: plant state x_[xv] = ") as info:
        loop.simulate(5.0, positions=[0.0], divergence_limit=1e3)
    err = info.value
    assert 0.0 < err.time < 5.0 and err.signal in ("x_x", "x_v")
    assert abs(err.value) > 1e3 and np.isfinite(err.value)
    # What was logged until then is kept, and is finite: no NaN returned.
    x = err.result["state"]["x"]
    assert x.size > 10 and np.all(np.isfinite(x))


@pytest.mark.parametrize("ratio, beyond", [(0.5, False), (1.5, True)])
def test_delay_below_and_beyond_omega_delay_over_3(ratio, beyond):
    delay, steps = 0.05, 20
    omega = ratio * max_admissible_omega(delay=delay)[0]  # omega_delay = 1 / delay
    assert omega == pytest.approx(ratio / (3 * delay))
    loop = build_one_dof_loop(controller="servo", omega=omega, desired=1.0, delay=delay,
                              delay_steps=steps, plant_params=UNLIMITED, log_period=delay / steps)
    s = loop.simulate(12.0 / omega, positions=[0.0], **SETTINGS)["state"]
    x_k = _zoh_samples(omega, delay / steps, s.time.size - 1, delay_steps=steps)
    assert np.max(np.abs(s["x"] - x_k)) < 1e-9  # DiscreteTimeDelay: exactly the delayed, held command
    deviation = np.max(np.abs(s["x"] - _design(s.time, omega)))
    assert (deviation > 0.1) == beyond


def _flexible_matrices():
    # flexible_joint defaults: I_m = 0.05, I_L = 0.2, k = 16, c = 0.02; q = [motor, deflection].
    im, il, k, c = 0.05, 0.2, 16.0, 0.02
    return np.array([[im + il, il], [il, il]]), np.diag([0.0, c]), np.diag([0.0, k]), im + il


@pytest.mark.parametrize("omega", [2.0, 8.9])
def test_flexible_joint_loop_linearizes_to_the_two_inertia_model(omega):
    M, C, K, inertia = _flexible_matrices()
    loop = build_one_dof_loop(model="flexible_joint", controller="servo", omega=omega, desired=0.0)
    context = loop.create_context(positions=[0.0, 0.0], velocities=[0.0, 0.0])
    A = Linearize(loop.diagram, context, InputPortSelection.kNoInput, OutputPortSelection.kNoOutput).A()
    kp, kv = inertia * omega**2, inertia * 2 * omega  # the rigid design on I_m + I_L
    Minv = np.linalg.inv(M)
    expected = np.block([[np.zeros((2, 2)), np.eye(2)],
                         [-Minv @ (K + np.diag([kp, 0])), -Minv @ (C + np.diag([kv, 0]))]])
    assert np.max(np.abs(A - expected)) < 1e-9


def test_flexible_link_rings_near_the_resonance_but_not_below():
    M, C, K, inertia = _flexible_matrices()
    omega_res = math.sqrt(16.0 / 0.2)  # the link against a held motor: sqrt(k / I_L)
    omega_max = max_admissible_omega(resonant_frequency=omega_res)[0]
    deviation = {}
    for ratio in (0.5, 2.0):
        omega = ratio * omega_max
        loop = build_one_dof_loop(model="flexible_joint", controller="servo", omega=omega, desired=1.0)
        r = loop.simulate(4.0, positions=[0.0, 0.0], integrator="runge_kutta5", accuracy=1e-9)
        link = r["link"]
        deviation[ratio] = np.max(np.abs(link["theta_L"] - _design(link.time, omega)))
        if ratio == 2.0:
            kp, kv = inertia * omega**2, inertia * 2 * omega
            Minv = np.linalg.inv(M)
            A = np.block([[np.zeros((2, 2)), np.eye(2)],
                          [-Minv @ (K + np.diag([kp, 0])), -Minv @ (C + np.diag([kv, 0]))]])
            lam = np.linalg.eigvals(A)
            ringing = lam[np.argmin(-lam.real / np.abs(lam))]
            deflection = link["theta_L"] - r["state"]["x"]
            late = link.time > 2.0
            zeros = crossing_times(link.time[late], deflection[late])
            assert zeros.size >= 3
            assert damped_frequency(zeros) == pytest.approx(abs(ringing.imag), rel=1e-3)
    assert deviation[0.5] < 0.1 < deviation[2.0]


@pytest.mark.parametrize("name, options", [("limit_sampling", dict(period=0.05)), ("limit_delay", {})])
def test_limit_figures_agree_and_name_their_blocks(tmp_path, name, options):
    out = run_figure(get_figure(name), tmp_path, **options)
    assert all(c.agrees for c in out.run.comparisons), [c for c in out.run.comparisons if not c.agrees]
    svg = html.unescape(out.files["svg"].read_text())
    for block in ("servo", "model-based portion", "goal x_d", "plant"):
        assert block in svg
    if name == "limit_delay":
        assert "time delay" in svg
    assert get_figure(name).number == "7.4.1"


def test_limit_resonance_figure_names_the_motor_encoder():
    figure = get_figure("limit_resonance")
    assert figure.number == "7.4.1" and figure.options == ("zeta",)
    loop = build_one_dof_loop(model="flexible_joint", controller="servo", omega=2.0)
    names = {loop.diagram.GetSystems()[i].get_name() for i in range(len(loop.diagram.GetSystems()))}
    assert {"motor encoder", "link angle", "servo", "model-based portion", "plant"} <= names
