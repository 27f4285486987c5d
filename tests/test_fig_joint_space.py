# The figures of sections 7.5 and 7.6.2 (Fig 7.15, 7.19): every prediction agrees, files are written.
"""Figure tests for :mod:`drake_manip.figures.gear_reduction` and ``joint_space_control``.

Each figure compares its simulation with the chapter's closed forms (7.50-7.52,
7.65-7.68), an RK4 integration of (7.65) and Drake's
``InverseDynamicsController``; here every comparison must agree, the pictures
and logs must be written, and a few numbers are re-derived by hand.  Fig 7.17
and 7.18 are in ``test_fig_independent_pd.py``.
"""

import json
import math

import pytest

from drake_manip.figures import get_figure
from drake_manip.figures.runner import run_figure


_OUTPUTS = {}


def figure_output(name, folder):
    """Runs a figure once per test session and writes its files under ``folder``."""
    if name not in _OUTPUTS:
        _OUTPUTS[name] = run_figure(get_figure(name), folder)
    return _OUTPUTS[name]


@pytest.mark.parametrize("name", ["fig7_15", "fig7_19"])
def test_figure_predictions_agree_and_files_are_written(name, tmp_path_factory):
    out = figure_output(name, tmp_path_factory.mktemp("out"))
    bad = [(c.quantity, c.predicted, c.measured) for c in out.run.comparisons if not c.agrees]
    assert not bad, f"{name}: disagreeing comparisons {bad}"
    assert len(out.run.comparisons) >= 4
    for kind in ("dot", "svg", "plot", "summary"):
        assert out.files[kind].stat().st_size > 0
    summary = json.loads(out.files["summary"].read_text())
    assert summary["name"] == name and all(c["agrees"] for c in summary["comparisons"])


def test_gear_reduction_numbers_by_hand(tmp_path_factory):
    run = figure_output("fig7_15", tmp_path_factory.mktemp("out")).run
    rows = {c.quantity.split(" (")[0]: c for c in run.comparisons}
    eta, i_m, i_l = 2 * math.pi / 0.005, 2e-6, 1.0
    i_eff = i_l + eta**2 * i_m
    assert rows["effective inertia M = I_L + eta^2 I_m [kg]"].predicted == pytest.approx(i_eff)
    # Gains from I_L alone: omega' = omega sqrt(I_L / I_eff), zeta' = zeta sqrt(I_L / I_eff).
    assert rows["gains from I_L alone: omega [rad/s]"].measured == pytest.approx(
        8.0 * math.sqrt(i_l / i_eff), rel=1e-6)
    assert rows["gains from I_L alone: zeta"].measured == pytest.approx(
        0.5 * math.sqrt(i_l / i_eff), rel=1e-6)
    # The designed overshoot exp(-pi zeta / sqrt(1 - zeta^2)) at zeta = 0.5.
    assert rows["gains from I_eff: overshoot [%]"].measured == pytest.approx(
        100 * math.exp(-math.pi * 0.5 / math.sqrt(0.75)), abs=1e-5)
