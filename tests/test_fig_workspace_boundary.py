# Tests of the workspace-boundary figure: the 7-DOF arm driven past its reach, with and without the handling.
"""Tests of :mod:`drake_manip.figures.workspace_boundary`.

The figure is run once and written with ``run_figure``: every comparison must
agree, the files (block diagram, plot, logs, summary, offline Meshcat replay)
must be there and the diagram must show the figure's blocks.
"""

import json
import re

import numpy as np
import pytest

from drake_manip.figures import get_figure
from drake_manip.figures import workspace_boundary as wb
from drake_manip.figures.runner import run_figure
from drake_manip.robots import frame_pose, make_plant


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    return run_figure(get_figure("workspace_boundary"), tmp_path_factory.mktemp("out"))


def test_every_comparison_agrees(written):
    comparisons = written.run.comparisons
    assert len(comparisons) == 5
    assert not [(c.quantity, c.predicted, c.measured) for c in comparisons if not c.agrees]


def test_files_and_offline_replay(written):
    files = written.files
    for key in ("dot", "svg", "plot", "summary", "attachment:replay.html"):
        assert files[key].is_file() and files[key].stat().st_size > 0
    html = files["attachment:replay.html"].read_text(encoding="utf-8")
    assert "meshcat" in html.lower() and not re.search(r"<script[^>]+src=", html)
    summary = json.loads(files["summary"].read_text())
    assert all(c["agrees"] for c in summary["comparisons"])
    dot = files["dot"].read_text()
    for block in get_figure("workspace_boundary").blocks:
        assert block in dot


def test_the_target_is_five_centimetres_past_full_stretch():
    # Full stretch of the iiwa (q = 0): link offsets 0.42 + 0.40 + 0.126 m above the shoulder.
    model, _ = make_plant("iiwa14")
    shoulder, reach = wb.iiwa_reach(model)
    assert reach == pytest.approx(0.42 + 0.40 + 0.126, abs=1e-9)
    loop, _ = wb.build()
    p0 = frame_pose(model, wb.IIWA_Q0).translation()
    target = loop.info["target"]
    assert np.linalg.norm(target - shoulder) == pytest.approx(reach + 0.05, abs=1e-12)
    np.testing.assert_allclose(np.cross(target - shoulder, p0 - shoulder), 0.0, atol=1e-12)


def test_registry_entry():
    figure = get_figure("workspace_boundary")
    assert (figure.number, figure.section) == ("7.21b", "7.7")
    assert figure.options == ("omega", "zeta") and "7.83" in figure.equations
