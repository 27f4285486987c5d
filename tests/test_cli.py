# Tests of the drake-manip command line: list, run, diagram, demo, and its error lines.
import html
import json
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from drake_manip import SimulationDiverged, cli
from drake_manip import figures as registry
from drake_manip.loops.simulation import SimulationResult
from figure_fixtures import BLOCKS, pd_goal_figure, predicted_position


@pytest.fixture
def toys(monkeypatch):
    """Replaces the registry by the test figures added with the returned function."""
    figs = {}

    def all_figures():
        return sorted(figs.values(), key=lambda f: f.sort_key)

    def get_figure(name):
        if name not in figs:
            raise ValueError(f"unknown figure {name!r}")
        return figs[name]

    monkeypatch.setattr(registry, "all_figures", all_figures)
    monkeypatch.setattr(registry, "get_figure", get_figure)
    monkeypatch.setattr(registry, "catalogue", lambda: [registry.entry_of(f) for f in all_figures()])

    def add(figure):
        figs[figure.name] = figure
        return figure

    return add


def one_error_line(capsys):
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


def svg_text(data: bytes) -> str:
    root = ET.fromstring(data)
    return "\n".join(t for t in root.itertext())


# --- list ------------------------------------------------------------------------------------

def test_list_shows_every_registered_figure(capsys):
    figs = registry.all_figures()
    assert figs
    assert cli.main(["list"]) == 0
    out = capsys.readouterr().out
    for f in figs:
        assert f.name in out and f.title in out and f"section {f.section}" in out
        for eq in f.equations:
            assert f"({eq})" in out


def test_list_markdown_is_one_row_per_figure(toys, capsys):
    toys(pd_goal_figure("test_b", "7.12", title="second"))
    toys(pd_goal_figure("test_a", "7.9", title="first"))
    assert cli.main(["list", "--format", "markdown"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("| Figure | Name | Section")
    assert lines[2] == "| 7.9 | `test_a` | 7.3 | (7.27), (7.28), (7.36) | first |"
    assert lines[3] == "| 7.12 | `test_b` | 7.3 | (7.27), (7.28), (7.36) | second |"
    assert len(lines) == 4


# --- run -------------------------------------------------------------------------------------

def test_run_writes_the_files_and_prints_the_comparison(toys, tmp_path, capsys):
    toys(pd_goal_figure())
    assert cli.main(["run", "test_pd_goal", "--out", str(tmp_path), "--duration", "0.5"]) == 0
    out = capsys.readouterr().out
    folder = tmp_path / "test_pd_goal"
    for name in ("diagram.dot", "diagram.svg", "response.png", "pd.npz", "summary.json"):
        assert (folder / name).is_file(), name
        assert name in out
    predicted = predicted_position(0.5, 4.0, 1.0)  # critically damped, from rest at 0
    assert math.isclose(predicted, 0.1 * critically_damped_step(4.0, 0.5), rel_tol=1e-12)
    assert f"predicted {predicted:.6g}" in out and "-> agrees" in out
    result = SimulationResult.load_npz(folder / "pd.npz")
    assert result["x"].time[-1] == pytest.approx(0.5)
    summary = json.loads((folder / "summary.json").read_text())
    (c,) = summary["comparisons"]
    assert c["agrees"] is True
    assert c["measured"] == pytest.approx(result["x"]["x"][-1], abs=0)


def critically_damped_step(omega, t):
    """1 - (1 + omega t) exp(-omega t): the critically damped step response from rest."""
    return 1.0 - (1.0 + omega * t) * math.exp(-omega * t)


def test_run_passes_the_options_to_the_figure(toys, tmp_path, capsys):
    toys(pd_goal_figure())
    argv = ["run", "test_pd_goal", "--out", str(tmp_path), "--omega", "8", "--zeta", "0.5"]
    assert cli.main(argv) == 0
    out = capsys.readouterr().out
    summary = json.loads((tmp_path / "test_pd_goal" / "summary.json").read_text())
    assert summary["notes"]["omega"] == 8.0 and summary["notes"]["zeta"] == 0.5
    # Underdamped (7.14): x = x_d - x_d exp(-zeta w t) (cos wd t + zeta w / wd sin wd t).
    w, z, t = 8.0, 0.5, 1.0
    wd = w * math.sqrt(1 - z * z)
    expected = 0.1 * (1 - math.exp(-z * w * t) * (math.cos(wd * t) + z * w / wd * math.sin(wd * t)))
    assert f"predicted {expected:.6g}" in out


def test_run_csv_writes_one_file_per_signal(toys, tmp_path):
    toys(pd_goal_figure())
    assert cli.main(["run", "test_pd_goal", "--out", str(tmp_path), "--csv", "--duration", "0.2"]) == 0
    path = tmp_path / "test_pd_goal" / "csv" / "pd" / "x.csv"
    rows = path.read_text().splitlines()
    assert rows[0] == "time,x,xdot"
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    npz = SimulationResult.load_npz(tmp_path / "test_pd_goal" / "pd.npz")["x"]
    np.testing.assert_array_equal(data[:, 0], npz.time)
    np.testing.assert_array_equal(data[:, 1:], npz.values)


def test_run_exits_1_when_a_prediction_is_not_met(toys, tmp_path, capsys):
    toys(pd_goal_figure(wrong_by=0.05))
    assert cli.main(["run", "test_pd_goal", "--out", str(tmp_path)]) == 1
    assert "-> DISAGREES" in capsys.readouterr().out


@pytest.mark.parametrize("argv, message", [
    (["run", "nope"], "unknown figure 'nope'"),
    (["run", "test_pd_gaol"], "did you mean test_pd_goal?"),
    (["run", "test_pd_goal", "--duration", "-1"], "--duration: a positive number [s] expected, got '-1'"),
    (["run", "test_pd_goal", "--duration", "0"], "--duration: a positive number [s] expected, got '0'"),
    (["run", "test_pd_goal", "--duration", "abc"], "--duration: a positive number [s] expected, got 'abc'"),
    (["run", "test_pd_goal", "--duration", "nan"], "--duration: a positive number [s] expected, got 'nan'"),
    (["run", "test_pd_goal", "--zeta", "-0.5"], "--zeta: a non-negative number expected, got '-0.5'"),
    (["run", "test_pd_goal", "--omega", "0"], "--omega: a positive number [rad/s] expected, got '0'"),
    (["run", "test_pd_goal", "--period", "-0.01"], "--period: a positive number [s] expected"),
    (["run", "test_pd_goal", "--model", "two_link_arm"], "unrecognized arguments: --model"),
    (["run"], "the following arguments are required: FIG"),
    (["diagram", "test_pd_goal", "--depth", "-1"], "--depth: a non-negative integer or 'all' expected"),
    (["diagram", "test_pd_goal", "--format", "jpg"], "argument --format: invalid choice: 'jpg'"),
    (["demo", "nope"], "unknown figure 'nope'"),
    (["frobnicate"], "invalid choice: 'frobnicate'"),
])
def test_bad_command_lines_give_one_line_and_status_2(toys, tmp_path, monkeypatch, capsys, argv,
                                                     message):
    toys(pd_goal_figure())
    monkeypatch.chdir(tmp_path)
    assert cli.main(argv) == 2
    line = one_error_line(capsys)
    assert message in line
    assert line.startswith("drake-manip")
    assert not list(tmp_path.glob("**/test_pd_goal*"))


def test_an_output_folder_that_cannot_be_written(toys, tmp_path, capsys):
    toys(pd_goal_figure())
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    assert cli.main(["run", "test_pd_goal", "--out", str(blocker)]) == 2
    assert f"cannot write to output folder '{blocker}': it is a file" in one_error_line(capsys)
    assert cli.main(["run", "test_pd_goal", "--out", str(blocker / "sub")]) == 2
    assert f"cannot write to output folder '{blocker / 'sub'}'" in one_error_line(capsys)
    assert cli.main(["demo", "--out", str(blocker / "sub")]) == 2
    assert "cannot write to output folder" in one_error_line(capsys)
    assert cli.main(["diagram", "test_pd_goal", "--out", str(blocker / "d.svg")]) == 2
    assert f"cannot write '{blocker / 'd.svg'}'" in one_error_line(capsys)


def test_a_failing_simulation_is_one_line_with_status_1(toys, tmp_path, capsys):
    diverged = SimulationDiverged("simulation of 'x' diverged at t = 0.5 s: plant state x = inf",
                                  time=0.5, signal="x", value=math.inf, result=None)
    toys(pd_goal_figure("test_diverges", fail_with=diverged))
    toys(pd_goal_figure("test_crashes", fail_with=RuntimeError("solver failed\n  at step 3")))
    assert cli.main(["run", "test_diverges", "--out", str(tmp_path)]) == 1
    assert one_error_line(capsys).endswith("diverged at t = 0.5 s: plant state x = inf")
    assert cli.main(["run", "test_crashes", "--out", str(tmp_path)]) == 1
    assert one_error_line(capsys).endswith("RuntimeError: solver failed at step 3")


def test_help_and_version(capsys):
    assert cli.main(["--help"]) == 0
    assert "drake-manip" in capsys.readouterr().out
    assert cli.main(["--version"]) == 0
    from drake_manip import __version__
    assert capsys.readouterr().out.strip() == f"drake-manip {__version__}"
    assert cli.main([]) == 2
    assert "COMMAND" in capsys.readouterr().err


# --- diagram ---------------------------------------------------------------------------------

def test_diagram_writes_svg_png_pdf_dot_and_mermaid(toys, tmp_path, capsys, monkeypatch):
    toys(pd_goal_figure())
    monkeypatch.chdir(tmp_path)
    assert cli.main(["diagram", "test_pd_goal"]) == 0
    assert "wrote test_pd_goal.svg (svg)" in capsys.readouterr().out
    text = svg_text((tmp_path / "test_pd_goal.svg").read_bytes())
    for block in BLOCKS + ("plant",):
        assert block in text
    assert "scene_graph" not in text and "log x" not in text
    assert cli.main(["diagram", "test_pd_goal", "--format", "png", "--out", "pics/d.png"]) == 0
    assert (tmp_path / "pics" / "d.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert cli.main(["diagram", "test_pd_goal", "--out", "pics/d.pdf"]) == 0
    assert "wrote pics/d.pdf (pdf)" in capsys.readouterr().out
    assert (tmp_path / "pics" / "d.pdf").read_bytes()[:5] == b"%PDF-"
    assert cli.main(["diagram", "test_pd_goal", "--format", "dot", "--out", "pics"]) == 0
    dot = html.unescape((tmp_path / "pics" / "test_pd_goal.dot").read_text())
    assert dot.startswith("digraph")
    for block in BLOCKS:
        assert f"title=\"{block}\"" in dot or f"title={block}" in dot
    assert cli.main(["diagram", "test_pd_goal", "--format", "mermaid", "--out", "pics"]) == 0
    assert "flowchart LR" in (tmp_path / "pics" / "test_pd_goal.mmd").read_text()
    assert cli.main(["diagram", "test_pd_goal", "--show", "logs,scene", "--out", "all.svg"]) == 0
    text = svg_text((tmp_path / "all.svg").read_bytes())
    assert "scene_graph" in text and "log x" in text


def test_diagram_never_writes_a_file_in_the_wrong_format(toys, tmp_path, capsys, monkeypatch):
    toys(pd_goal_figure())
    monkeypatch.chdir(tmp_path)
    assert cli.main(["diagram", "test_pd_goal", "--out", "fig.jpg"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cannot tell the picture format of 'fig.jpg'" in err[0]
    assert cli.main(["diagram", "test_pd_goal", "--format", "png", "--out", "fig.pdf"]) == 2
    assert "fmt 'png' contradicts the suffix of 'fig.pdf'" in capsys.readouterr().err
    assert cli.main(["diagram", "test_pd_goal", "--show", "bogus"]) == 2
    assert "--show: some of logs, scene, wiring expected, got bogus" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_diagram_depth_zero_is_one_block(toys, capsysbinary):
    toys(pd_goal_figure())
    assert cli.main(["diagram", "test_pd_goal", "--style", "drake", "--format", "dot", "--depth", "0",
                     "--out", "-"]) == 0
    dot = capsysbinary.readouterr().out.decode()
    assert "name=test PD goal control" in dot
    assert "goal x_d" not in dot
    assert cli.main(["diagram", "test_pd_goal", "--style", "drake", "--format", "dot", "--depth",
                     "all", "--out", "-"]) == 0
    assert "goal x_d" in capsysbinary.readouterr().out.decode()


# --- demo ------------------------------------------------------------------------------------

def test_demo_runs_every_figure_prints_the_table_and_writes_the_gallery(toys, tmp_path, capsys):
    toys(pd_goal_figure("test_a", "7.9"))
    toys(pd_goal_figure("test_b", "7.12"))
    assert cli.main(["demo", "--no-studies", "--out", str(tmp_path)]) == 0
    captured = capsys.readouterr()
    lines = captured.out.splitlines()
    assert lines[0].split() == ["figure", "quantity", "predicted", "criterion", "measured", "agrees"]
    rows = [line for line in lines if line.startswith("test_")]
    assert [r.split()[0] for r in rows] == ["test_a", "test_b"]
    predicted = predicted_position(1.0, 4.0, 1.0)
    # The fixture's tolerance 1e-5 relative to its prediction, in per cent.
    relative = f"~ {100 * 1e-5 / predicted:.2g} %"
    assert all(f"{predicted:.6g}  {relative}" in r and r.endswith("yes") for r in rows)
    assert "2 of 2 predictions met; 2 of 2 figures ran" in captured.out
    assert "2/2 done" in captured.err and "running test_b" in captured.err
    index = (tmp_path / "index.html").read_text()
    assert 'id="test_a"' in index and 'id="test_b"' in index


@pytest.mark.parametrize("comparison, text", [
    (registry.Comparison("peak", 0.048, 6.3e15, relation=">"), ">"),
    (registry.Comparison("error", 0.1, 0.01, relation="<"), "<"),
    (registry.Comparison("x", 2.0, 2.01, tolerance=0.02), "~ 1 %"),
    (registry.Comparison("x", 0.0, 1e-7, tolerance=1e-6), "~ 1e-06"),
])
def test_the_criterion_column_names_the_relation_measured_must_have(comparison, text):
    from drake_manip.cli.figure_commands import criterion, table_lines
    assert criterion(comparison) == text
    head, rule, row = table_lines([("f", comparison.quantity, f"{comparison.predicted:.6g}",
                                    criterion(comparison), f"{comparison.measured:.6g}", "yes")])
    assert head.split()[3] == "criterion"
    assert row.split(None, 3)[3].startswith(text)


def test_demo_exits_1_on_a_disagreement_or_a_failure_and_runs_the_rest(toys, tmp_path, capsys):
    toys(pd_goal_figure("test_a", "7.9"))
    toys(pd_goal_figure("test_wrong", "7.12", wrong_by=0.5))
    toys(pd_goal_figure("test_fails", "7.13", fail_with=RuntimeError("no luck")))
    assert cli.main(["demo", "--no-studies", "--out", str(tmp_path)]) == 1
    out = capsys.readouterr().out
    rows = {line.split()[0]: line for line in out.splitlines() if line.startswith("test_")}
    assert rows["test_a"].endswith("yes")
    assert rows["test_wrong"].endswith("NO")
    assert "failed: RuntimeError: no luck" in rows["test_fails"]
    assert "1 of 2 predictions met; 2 of 3 figures ran (failed: test_fails)" in out
    index = (tmp_path / "index.html").read_text()
    assert 'id="test_wrong"' in index and 'id="test_fails"' not in index


def test_demo_of_named_figures_only(toys, tmp_path, capsys):
    toys(pd_goal_figure("test_a", "7.9"))
    toys(pd_goal_figure("test_b", "7.12"))
    assert cli.main(["demo", "test_b", "--out", str(tmp_path)]) == 0
    assert not (tmp_path / "test_a").exists() and (tmp_path / "test_b" / "summary.json").is_file()


# --- entry points ----------------------------------------------------------------------------

def test_python_dash_m_and_the_console_script():
    done = subprocess.run([sys.executable, "-m", "drake_manip", "list"], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    for f in registry.all_figures():
        assert f.name in done.stdout
    script = Path(sys.executable).parent / "drake-manip"
    done = subprocess.run([str(script), "run", "no_such_figure"], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 2
    assert done.stderr.strip().splitlines()[-1].startswith(
        "drake-manip run: error: unknown figure 'no_such_figure'")
    assert "Traceback" not in done.stderr


def test_an_unpadded_figure_number_suggests_the_padded_name(capsys):
    # fig7_9 is Fig 7.9, registered as fig7_09; the closest spelling (fig7_19) is another figure.
    assert cli.main(["run", "fig7_9"]) == 2
    assert "did you mean fig7_09?" in one_error_line(capsys)


def test_run_hands_its_plot_to_a_worker_started_first_and_closes_it(toys, tmp_path, monkeypatch):
    from drake_manip.output import plot_worker

    events = []

    class RecordingWorker:
        def submit(self, plot, path, *, title):
            events.append(("submit", Path(path).name, title))
            return False  # drawn by the command itself

        def close(self):
            events.append(("close",))

    monkeypatch.setattr(plot_worker.PlotWorker, "start", classmethod(
        lambda cls: events.append(("start",)) or RecordingWorker()))
    figure = toys(pd_goal_figure())
    assert cli.main(["run", figure.name, "--out", str(tmp_path), "--duration", "0.5"]) == 0
    assert events == [("start",), ("submit", "response.png", f"Fig {figure.number}: {figure.title}"),
                      ("close",)]
    assert (tmp_path / figure.name / "response.png").is_file()


@pytest.mark.parametrize("given, expected", [(None, "1"), ("2", "2")])
def test_run_asks_for_one_blas_thread_unless_the_user_chose(tmp_path, given, expected):
    """In a fresh process (numpy not yet imported) `run` sets OPENBLAS_NUM_THREADS=1 if unset."""
    check = ("import os\nfrom drake_manip.cli import main\n"
             f"status = main(['run', 'fig7_09', '--duration', '2', '--out', {str(tmp_path)!r}])\n"
             "print(status, os.environ.get('OPENBLAS_NUM_THREADS'))")
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    env["PYTHONPATH"] = str(Path(__file__).resolve().parents[1])
    if given is not None:
        env["OPENBLAS_NUM_THREADS"] = given
    out = subprocess.run([sys.executable, "-c", check], capture_output=True, text=True, env=env,
                         timeout=300, check=True).stdout.split()
    assert out[-2:] == ["0", expected]
