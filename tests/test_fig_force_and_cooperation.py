# Tests of the force and cooperation figures of section 7.7: Fig 7.28 (hybrid position/force) and Fig 7.20 (two arms).
"""Tests of :mod:`drake_manip.figures.hybrid_force` and
:mod:`drake_manip.figures.cooperative_manipulation`.

Each figure is run once with its default settings and written with
``run_figure``; every comparison with the prediction must agree, the files
(block diagram, plot, logs, summary, and for Fig 7.20 the offline Meshcat
replay) must be there, the block diagram must show the chapter's boxes, and
the scripts must be thin wrappers around the library.
"""

import json
import re

import pygraphviz
import pytest

from drake_manip import cli
from drake_manip.figures import all_figures, get_figure
from drake_manip.figures.runner import run_figure

NAMES = ["fig7_28", "fig7_20"]


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("out")
    return {name: run_figure(get_figure(name), out) for name in NAMES}


@pytest.mark.parametrize("name", NAMES)
def test_every_comparison_agrees(written, name):
    run = written[name].run
    assert len(run.comparisons) >= 8
    disagreeing = [(c.quantity, c.predicted, c.measured) for c in run.comparisons if not c.agrees]
    assert not disagreeing
    summary = json.loads(written[name].files["summary"].read_text())
    assert summary["name"] == name and all(c["agrees"] for c in summary["comparisons"])


def test_fig7_28_states_its_claims(written):
    comparisons = {c.quantity: c for c in written["fig7_28"].run.comparisons}
    force = comparisons["PI force loop: largest |F_m - F_d| / F_d while sliding"]
    assert force.tolerance == 0.02 and force.measured < 0.02
    bound = comparisons["PI force loop: largest |e_t| while sliding [m], against max Lambda_tt^-1 F_t / k'_p"]
    assert 0.0 < bound.predicted < 0.01  # mu F_d / (Lambda_tt k'_p): millimetres
    notes = written["fig7_28"].run.notes
    assert notes["contact_approximation"] == "lagged" and notes["time_step"] == 1e-3
    assert "wrist" in notes["force_measured_by"]


def test_fig7_20_writes_an_offline_replay(written):
    files = written["fig7_20"].files
    assert files["attachment:replay.html"].name == "replay.html"
    text = files["attachment:replay.html"].read_text(encoding="utf-8")
    assert len(text) > 1_000_000 and "meshcat" in text.lower()
    assert not re.search(r"<script[^>]+src=", text)
    assert not re.search(r"<link[^>]+href=[\"']https?:", text)
    for kind in ("dot", "svg", "plot", "log:regulation", "log:move"):
        assert files[kind].stat().st_size > 0


@pytest.mark.parametrize("name,boxes", [
    ("fig7_28", ("x_d(t): slide along the wall", "motion servo F' = x''_d - k'_v e' - k'_p e (7.85)",
                 "S (Omega)", "S-bar (Omega-bar)",
                 "F = Lambda^ (Omega F') + Omega_bar F_force + mu^ + p^, tau = J^T F",
                 "wrist force sensor F_m", "F_d", "two-link arm, tool and wall (contact)")),
    ("fig7_20", ("object servo F' (7.85), F_+ = Lambda_+ F' + mu_+ + p_+, shares",
                 "x_d (object pose)", "two arms and the bar (weld + weld constraint)")),
])
def test_diagrams_read_like_the_chapter(written, name, boxes):
    graph = pygraphviz.AGraph(string=written[name].files["dot"].read_text())
    titles = {n.attr["title"] for n in graph.nodes()}
    for box in boxes:
        assert box in titles, box


def test_figures_are_in_the_demo_table():
    names = [f.name for f in all_figures()]
    assert set(NAMES) <= set(names)
    # Chapter order: both are section 7.7 figures, numbered 7.20 and 7.28 around 7.21.
    assert names.index("fig7_20") < names.index("fig7_28")
    assert any("fig7_28" in line for line in cli.figures_markdown().splitlines())


def test_a_run_too_short_to_slide_is_refused_by_name():
    from drake_manip.figures.hybrid_force import run

    with pytest.raises(ValueError, match=r"duration must be at least 1.3 s for fig7_28: .* from t = 1.2 s"):
        run(duration=0.5)  # slide at 0.9 s + settle 6 / (zeta omega) = 0.3 s, plus 0.1 s of sliding
