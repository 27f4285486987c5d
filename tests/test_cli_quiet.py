# The command line in a fresh process: nothing on stderr but what the user must read.
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOISE = ("Fontconfig", "Meshcat listening", "INFO:drake")


def drake_manip(*argv, cwd):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "drake_manip", *argv], capture_output=True,
                          text=True, timeout=600, cwd=cwd, env=env)


def assert_quiet(done):
    for word in NOISE:
        assert word not in done.stderr, done.stderr


def test_run_of_a_figure_with_a_3d_replay_prints_no_fontconfig_or_meshcat_line(tmp_path):
    from drake_manip.figures import catalogue

    shortest = next(e.min_duration for e in catalogue() if e.name == "fig7_02")
    done = drake_manip("run", "fig7_02", "--duration", f"{shortest:g}", "--out", str(tmp_path),
                       cwd=tmp_path)
    assert done.returncode in (0, 1), done.stderr
    assert_quiet(done)
    assert (tmp_path / "fig7_02" / "diagram.svg").is_file()


@pytest.mark.parametrize("style", ["control", "drake"])
def test_diagram_prints_no_fontconfig_line_and_its_png_has_text(tmp_path, style):
    done = drake_manip("diagram", "fig7_09", "--style", style, "--out", "d.png", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert_quiet(done)
    assert done.stderr == ""
    assert (tmp_path / "d.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_demo_of_one_figure_is_quiet_and_its_table_has_the_criterion_column(tmp_path):
    done = drake_manip("demo", "fig7_09", "--out", str(tmp_path), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert_quiet(done)
    head = done.stdout.splitlines()[0].split()
    assert head == ["figure", "quantity", "predicted", "criterion", "measured", "agrees"]
    rows = [line for line in done.stdout.splitlines() if line.startswith("fig7_09")]
    assert rows and all(r.endswith("yes") for r in rows)


def test_run_suggests_the_zero_padded_name(tmp_path):
    done = drake_manip("run", "fig7_9", cwd=tmp_path)
    assert done.returncode == 2
    assert "did you mean fig7_09?" in done.stderr


def test_options_are_offered_and_taken_exactly_where_a_figure_takes_them(tmp_path):
    from drake_manip import figures

    help_text = drake_manip("run", "--help", cwd=tmp_path).stdout
    assert "--omega" in help_text and "--period" in help_text and "--model" not in help_text
    offered = set(figures.OPTION_NAMES)
    for figure in figures.all_figures():
        assert set(figure.options) <= offered
    assert {o for f in figures.all_figures() for o in f.options} == offered  # each works somewhere
    takes_period = [f.name for f in figures.all_figures() if "period" in f.options]
    assert takes_period == ["fig7_03", "fig7_04", "fig7_12", "fig7_13", "limit_sampling", "fig7_15"]
    refused = drake_manip("run", "fig7_09", "--period", "0.01", "--out", str(tmp_path), cwd=tmp_path)
    assert refused.returncode == 2
    assert refused.stderr.strip().splitlines() == [
        "drake-manip run: error: figure fig7_09 does not take period (it takes omega, zeta)"]
    model = drake_manip("run", "fig7_09", "--model", "two_link_arm", cwd=tmp_path)
    assert model.returncode == 2 and "unrecognized arguments: --model" in model.stderr
    assert not (tmp_path / "fig7_09").exists()


def test_output_read_in_part_ends_the_command_quietly():
    """`drake-manip list | head`: the reader closes the pipe first; no error line, status 0."""
    env = dict(os.environ, PYTHONPATH=str(ROOT), PYTHONUNBUFFERED="1")  # every line written at once: the write fails
    proc = subprocess.Popen([sys.executable, "-m", "drake_manip", "list"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, env=env)
    proc.stdout.close()  # before the command writes its first line
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 0
    assert err == ""
