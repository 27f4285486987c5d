# The figures of section 7.6 on independent joint PD (Fig 7.17, 7.18): every prediction agrees.
"""Figure tests for :mod:`drake_manip.figures.independent_pd`.

Fig 7.17 compares the runs with the rest point k_p (q - q_d) = -g(q) (Newton's
method on the closed-form g of 7.53), the coupled linearization with the full
M(q_d), and the energy claim (7.62); Fig 7.18 the logged coupling torques with
the scalar equations (7.54, 7.55).  Here every comparison must agree, the files
must be written, and the helpers are checked by hand.
"""

import json
import math

import numpy as np
import pytest

from drake_manip.figures import get_figure
from drake_manip.figures.independent_pd import coupled_poles, rest_point
from drake_manip.figures.runner import run_figure

G0 = 9.81


@pytest.mark.parametrize("name", ["fig7_17", "fig7_18"])
def test_figure_predictions_agree_and_files_are_written(name, tmp_path):
    out = run_figure(get_figure(name), tmp_path)
    bad = [(c.quantity, c.predicted, c.measured) for c in out.run.comparisons if not c.agrees]
    assert not bad, f"{name}: disagreeing comparisons {bad}"
    assert len(out.run.comparisons) >= 4
    for kind in ("dot", "svg", "plot", "summary"):
        assert out.files[kind].stat().st_size > 0
    summary = json.loads(out.files["summary"].read_text())
    assert summary["name"] == name and all(c["agrees"] for c in summary["comparisons"])


def test_rest_point_and_coupled_poles_by_hand():
    kp = np.array([80.0, 20.0])
    q_d = np.array([0.5, -0.2])
    q = rest_point(kp, q_d)
    g = G0 * np.array([3 * math.cos(q[0]) + math.cos(q[0] + q[1]), math.cos(q[0] + q[1])])
    np.testing.assert_allclose(kp * (q - q_d), -g, atol=1e-10)
    # A diagonal M gives each joint's own poles: s^2 m + k_v s + k_p = 0.
    poles = np.sort_complex(coupled_poles(np.diag([2.0, 0.5]), [8.0, 2.0], [2.0, 0.5]))
    expected = np.sort_complex(np.concatenate([np.roots([2.0, 2.0, 8.0]), np.roots([0.5, 0.5, 2.0])]))
    np.testing.assert_allclose(poles, expected, atol=1e-12)
