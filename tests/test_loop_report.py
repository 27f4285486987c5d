"""The analyze command, the loop report and its pictures, the gallery's loop section, the gain-limit rule against the exact limit."""

import json
import math

import numpy as np
import pytest
from matplotlib.figure import Figure as PlotFigure

from drake_manip import cli
from drake_manip.analysis import design_check, loop_transfer, margins, rule_against_exact
from drake_manip.figures import get_figure
from drake_manip.loops import build_one_dof_loop
from drake_manip.output.gallery import gallery_html
from drake_manip.output.loop_plots import plot_bode, plot_nyquist, plot_poles
from drake_manip.output.loop_report import loop_report, write_loop_report


def test_analyze_json_has_poles_design_and_margins(tmp_path, capsys):
    omega, zeta = 6.0, 0.5
    status = cli.main(["analyze", "fig7_09", "--omega", str(omega), "--zeta", str(zeta), "--format", "json",
                       "--out", str(tmp_path)])
    assert status == 0
    data = json.loads(capsys.readouterr().out)
    assert data["figure"] == "fig7_09"
    (loop,) = data["loops"]
    poles = np.sort_complex([complex(re, im) for re, im in loop["poles"]])
    wd = omega * math.sqrt(1 - zeta**2)
    assert np.allclose(poles, [complex(-zeta * omega, -wd), complex(-zeta * omega, wd)], atol=1e-8)
    assert loop["design"] == {"omega": pytest.approx(omega), "zeta": pytest.approx(zeta)}
    # PD on the unit-mass design: L = (k'_v s + k'_p) / s^2, the closed forms of the margins.
    kp, kv = omega**2, 2 * zeta * omega
    wc = math.sqrt((kv**2 + math.sqrt(kv**4 + 4 * kp**2)) / 2)
    m = loop["margins"]
    assert set(m) == {"gain_margin", "phase_margin_deg", "delay_margin_s", "gain_crossover_rad_s",
                      "phase_crossover_rad_s"}
    assert m["gain_crossover_rad_s"] == pytest.approx(wc, rel=1e-6)
    assert m["phase_margin_deg"] == pytest.approx(math.degrees(math.atan2(kv * wc, kp)), rel=1e-6)
    assert m["gain_margin"] is None and m["phase_crossover_rad_s"] is None  # infinite, none
    for name in ("bode.png", "poles.png", "analysis.json"):
        assert (tmp_path / name).stat().st_size > 1000 or name == "analysis.json"


def test_analyze_text_and_bad_input(tmp_path, capsys):
    assert cli.main(["analyze", "limit_sampling", "--out", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert "discrete, T = 0.02 s" in text and "margins, channel 0" in text
    assert cli.main(["analyze", "no_such_figure", "--out", str(tmp_path)]) == 2
    assert cli.main(["analyze", "fig7_09", "--period", "0.01", "--out", str(tmp_path)]) == 2


def test_loop_report_of_a_two_joint_loop_has_per_channel_margins(tmp_path):
    report = write_loop_report(get_figure("fig7_19").diagram(omega=6.0, zeta=0.7), tmp_path)
    assert len(report["channel_margins"]) == 2
    assert report["margins"]["phase_margin_deg"] == min(m["phase_margin_deg"] for m in report["channel_margins"])
    # One channel cut, the other closed through the arm's coupling: each is stable with its own margin.
    for k, m in enumerate(report["channel_margins"]):
        assert m["phase_margin_deg"] > 0 and math.isfinite(m["gain_crossover_rad_s"])
        L = loop_transfer(get_figure("fig7_19").diagram(omega=6.0, zeta=0.7), channel=k)
        assert abs(complex(np.squeeze(L(1j * m["gain_crossover_rad_s"])))) == pytest.approx(1.0, rel=1e-6)
    html = gallery_html_for(tmp_path, report)
    assert "Loop analysis" in html and "bode.png" in html and "poles.png" in html


def gallery_html_for(folder, report):
    """A gallery of one figure folder holding the report and a minimal summary."""
    out = folder.parent / "gallery"
    fig = out / "fig7_19"
    fig.mkdir(parents=True)
    for name in ("analysis.json", "bode.png", "poles.png"):
        (fig / name).write_bytes((folder / name).read_bytes())
    (fig / "summary.json").write_text(json.dumps(dict(name="fig7_19", number="7.19", title="t",
                                                      section="7.5", comparisons=[])))
    page = gallery_html(out)
    omega_cells = page.count('<td class="num">6</td>')
    assert omega_cells >= 2  # the design omega beside each mode
    return page


def test_plots_draw_their_marks():
    loop = build_one_dof_loop(controller="servo", omega=5.0, zeta=0.7, plant_params=dict(damping=0.0))
    L = loop_transfer(loop)
    (m,) = margins(loop)
    fig = PlotFigure()
    ax_m, ax_p = plot_bode(fig, L, m)
    assert any(abs(line.get_xdata()[0] - m.gain_crossover_rad_s) < 1e-12 for line in ax_p.lines
               if len(line.get_xdata()) == 2)
    fig = PlotFigure()
    ax = plot_poles(fig, design_check(loop))
    design = [line for line in ax.lines if line.get_label().startswith("design")]
    assert np.allclose(sorted(design[0].get_ydata()), [-5 * math.sqrt(1 - 0.49), 5 * math.sqrt(1 - 0.49)])
    fig = PlotFigure()
    ax = plot_nyquist(fig, L)
    assert any(line.get_label() == "-1" for line in ax.lines)


def test_rule_against_exact_for_the_sampled_loop():
    T = 0.02
    out = rule_against_exact(lambda w: build_one_dof_loop(controller="servo", omega=w, zeta=1.0,
                                                          sampling_period=T, desired=1.0,
                                                          plant_params=dict(damping=0.0)), 1 / (5 * T))
    # zeta = 1: the held-command loop is stable up to omega T = 1, five times the rule 1 / (5 T).
    assert out["exact_omega"] == pytest.approx(1 / T, rel=1e-6)
    assert out["exact_over_rule"] == pytest.approx(5.0, rel=1e-6)
    assert out["margins_at_rule"]["phase_margin_deg"] > 0
    report = loop_report(build_one_dof_loop(controller="servo", omega=1 / (5 * T), zeta=1.0, sampling_period=T,
                                            plant_params=dict(damping=0.0)))
    assert report["dt"] == T
