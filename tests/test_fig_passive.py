"""Fig 7.5-7.8: the passive mass-spring-damper against the chapter's closed forms (7.4-7.14)."""

import html
import math

import numpy as np
import pytest

from drake_manip.figures import get_figure
from drake_manip.figures.passive import build
from drake_manip.figures.runner import run_figure
from drake_manip.output.graphviz import diagram_dot, render_dot
from drake_manip.analysis.measurements import (crossing_times, damped_frequency, damping_ratio_from_extrema,
                                      extrema)

M, B, K = 2.0, 4.8, 8.0  # the text's example
TIGHT = dict(integrator="runge_kutta5", accuracy=1e-10)


def _released(b, duration, x0=1.0):
    loop = build(b, m=M, k=K)
    return loop.simulate(duration, positions=[x0], velocities=[0.0], **TIGHT)["state"]


def test_text_example_omega_d_and_zeta_from_the_logged_response():
    omega_n = math.sqrt(K / M)  # (7.5): 2
    zeta = B / (2.0 * math.sqrt(K * M))  # (7.12): 0.6
    omega_d = omega_n * math.sqrt(1.0 - zeta**2)  # 1.6
    assert (omega_n, zeta, omega_d) == pytest.approx((2.0, 0.6, 1.6), abs=1e-12)

    s = _released(B, 6.0)
    zeros = crossing_times(s.time, s["x"])
    _, peaks = extrema(s.time, s["x"], s["xdot"])
    assert zeros.size >= 3 and peaks.size >= 2
    assert damped_frequency(zeros[:3]) == pytest.approx(omega_d, abs=1e-4)
    assert damping_ratio_from_extrema(peaks[:3]) == pytest.approx(zeta, abs=1e-4)
    # Successive zeros are exactly half a damped period apart (7.14).
    assert np.diff(zeros[:3]) == pytest.approx(math.pi / omega_d, abs=1e-6)


def _closed_forms(t):
    """x(t) from x(0) = 1, x'(0) = 0 for the four kinds, by hand from (7.7), (7.14) and the real roots."""
    wn = math.sqrt(K / M)
    sigma, wd = B / (2 * M), math.sqrt(K / M - (B / (2 * M)) ** 2)
    b_crit = 2 * math.sqrt(K * M)
    s1, s2 = np.roots([M, 2 * b_crit, K])  # overdamped, b = 2 b_crit: zeta = 2
    return {
        0.0: np.cos(wn * t),
        B: np.exp(-sigma * t) * (np.cos(wd * t) + sigma / wd * np.sin(wd * t)),
        b_crit: (1 + wn * t) * np.exp(-wn * t),
        2 * b_crit: (s2 * np.exp(s1 * t) - s1 * np.exp(s2 * t)) / (s2 - s1),
    }


@pytest.mark.parametrize("kind", range(4), ids=["undamped", "oscillatory", "critical", "overdamped"])
def test_each_kind_matches_its_closed_form(kind):
    b = list(_closed_forms(np.zeros(1)))[kind]
    s = _released(b, 3.0)
    assert np.max(np.abs(s["x"] - _closed_forms(s.time)[b])) < 1e-6


def test_undamped_energy_is_conserved():
    s = _released(0.0, 3.0)
    energy = 0.5 * M * s["xdot"] ** 2 + 0.5 * K * s["x"] ** 2  # K + V of 7.2.1
    assert np.ptp(energy) < 1e-8


def test_figure_run_agrees_and_writes_its_files(tmp_path):
    out = run_figure(get_figure("fig7_05"), tmp_path, duration=6.0)
    quantities = {c.quantity: c for c in out.run.comparisons}
    assert all(c.agrees for c in out.run.comparisons), [c for c in out.run.comparisons if not c.agrees]
    omega_d = next(c for q, c in quantities.items() if q.startswith("damped frequency"))
    assert omega_d.predicted == 1.6 and omega_d.tolerance == 1e-4
    for key in ("dot", "svg", "plot", "summary"):
        assert out.files[key].stat().st_size > 0
    assert set(out.run.results) == {"undamped", "oscillatory", "critically_damped", "overdamped"}


def test_svg_names_the_plant():
    svg = html.unescape(render_dot(diagram_dot(build(B).diagram), "svg").decode())
    assert "plant" in svg and "mass-spring-damper" in svg


def test_figure_rejects_options_it_does_not_take():
    with pytest.raises(ValueError, match="does not take omega"):
        run_figure(get_figure("fig7_05"), None, omega=3.0)
    with pytest.raises(ValueError, match="duration must be positive"):
        get_figure("fig7_05").run(duration=-1.0)
