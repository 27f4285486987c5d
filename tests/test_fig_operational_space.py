# Tests of the figures of section 7.7: Fig 7.2 (potential field) and Fig 7.21 (operational space control).
"""Tests of :mod:`drake_manip.figures.potential_field` and
:mod:`drake_manip.figures.operational_space`.

Each figure is run once (shortened), written with ``run_figure``, and every
comparison with the chapter's prediction must agree; the files (block
diagram, plot, logs, summary and the offline Meshcat replay) must be there,
the block diagram must show the chapter's boxes, and the scripts must be thin
wrappers around the library.
"""

import json
import re
from pathlib import Path

import pytest

from drake_manip.figures import get_figure
from drake_manip.figures.runner import run_figure

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("out")
    return {
        "fig7_02": run_figure(get_figure("fig7_02"), out, duration=5.0),
        "fig7_21": run_figure(get_figure("fig7_21"), out, duration=1.2),
    }


@pytest.mark.parametrize("name", ["fig7_02", "fig7_21"])
def test_every_comparison_agrees_with_the_chapter(written, name):
    run = written[name].run
    assert len(run.comparisons) >= 7
    disagreeing = [(c.quantity, c.predicted, c.measured) for c in run.comparisons if not c.agrees]
    assert not disagreeing


@pytest.mark.parametrize("name", ["fig7_02", "fig7_21"])
def test_files_and_offline_replay(written, name):
    files = written[name].files
    folder = files["summary"].parent
    assert folder.name == name
    for key in ("dot", "svg", "plot", "summary", "attachment:replay.html"):
        assert files[key].is_file() and files[key].stat().st_size > 0
    html = (folder / "replay.html").read_text(encoding="utf-8")
    assert len(html) > 1_000_000 and "meshcat" in html.lower()
    # Self-contained: no script or style is fetched from a server.
    assert not re.search(r"<script[^>]+src=", html)
    assert not re.search(r"<link[^>]+href=[\"']https?:", html)
    summary = json.loads(files["summary"].read_text())
    assert summary["files"]["attachment:replay.html"] == "replay.html"
    assert all(c["agrees"] for c in summary["comparisons"])


def test_fig7_21_diagram_reads_like_the_chapter(written):
    dot = written["fig7_21"].files["dot"].read_text()
    for box in ("x_d, x'_d, x''_d (straight line)", "x = f(q), x' = J q'",
                "servo F' = x''_d - k'_v e' - k'_p e (7.85)",
                "F = Lambda^ F' + mu^ + p^, tau = J^T F (7.83)", "plant"):
        assert box in dot
    assert "label=\"F' [2]\"" in dot and "label=\"x_d [7]\"" in dot  # signals F' (7.85), x_d


def test_fig7_02_diagram_and_notes(written):
    dot = written["fig7_02"].files["dot"].read_text()
    assert "tau = J^T(-k_p (x - x_goal) - k_v x') + g^" in dot and "x_goal" in dot
    notes = written["fig7_02"].run.notes
    assert len(notes["rest_point"]) == 2


@pytest.mark.parametrize("script, name", [("fig7_02_potential_field.py", "fig7_02"),
                                          ("fig7_21_operational_space.py", "fig7_21")])
def test_scripts_are_thin_wrappers(script, name):
    text = (ROOT / "diagrams" / script).read_text()
    assert f'"{name}"' in text
    assert len(text.splitlines()) < 45


def test_registry_entries():
    fig2, fig21 = get_figure("fig7_02"), get_figure("fig7_21")
    assert (fig2.number, fig2.section) == ("7.2", "7.7")
    assert (fig21.number, fig21.section) == ("7.21", "7.7")
    assert fig21.options == ("omega", "zeta", "mass_scale")
    assert "7.83" in fig21.equations and "7.74" in fig2.equations
