# The task-transformation figures (Fig 7.3, 7.4): every prediction agrees, files are written.
"""Figure tests for :mod:`drake_manip.figures.task_space_commands`.

The figures compare the commanded and the actual end-effector paths with the
straight line (through the closed-form f(q) of the arm), the resolved-rate
commands with the second-order Taylor bound of f, and the damped commands
into the singular configuration with the damped least-squares bound.
"""

import json

import pytest

from drake_manip.figures import get_figure
from drake_manip.figures.runner import run_figure
from drake_manip.figures.task_space_commands import dls_gain_bound


@pytest.mark.parametrize("name", ["fig7_03", "fig7_04"])
def test_figure_predictions_agree_and_files_are_written(name, tmp_path):
    out = run_figure(get_figure(name), tmp_path)
    bad = [(c.quantity, c.predicted, c.measured) for c in out.run.comparisons if not c.agrees]
    assert not bad, f"{name}: disagreeing comparisons {bad}"
    for kind in ("dot", "svg", "plot", "summary"):
        assert out.files[kind].stat().st_size > 0
    summary = json.loads(out.files["summary"].read_text())
    assert summary["name"] == name and all(c["agrees"] for c in summary["comparisons"])
    if name == "fig7_04":
        quantities = " ".join(c.quantity for c in out.run.comparisons)
        for method in ("inverse kinematics", "resolved motion rate",
                       "Drake's DifferentialInverseKinematicsIntegrator"):
            assert f"path error, {method}" in quantities


def test_dls_gain_bound_by_hand():
    # Without damping the gain is 1 / sigma_min: unbounded as the grid reaches r -> 0.
    assert dls_gain_bound(0.0, 0.1, 2.0) > 1e4
    # With damping: the largest of r / (r^2 + (d (1 - (r / r0)^2)^2)^2) over r in (0, r0), and 1.
    d, r0 = 0.1, 0.1
    best = 1.0
    for k in range(1, 100000):
        r = r0 * k / 100000
        best = max(best, r / (r * r + (d * (1 - (r / r0) ** 2) ** 2) ** 2))
    assert dls_gain_bound(d, r0, 1.0) == pytest.approx(best, rel=1e-6)
    assert dls_gain_bound(d, r0, 4.0) == pytest.approx(best / 4.0, rel=1e-6)  # 1 / sigma_max scaling
