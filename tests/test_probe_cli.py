# The command line probed as a careless user would: every refusal is exit 2 and one line, writes nothing.
"""Subprocess tests of the ``drake-manip`` refusals (issue 12) and of what a command imports.

Each bad command line runs as its own process under a timeout: it must exit with status 2,
print exactly one line on stderr (no traceback), print nothing on stdout and create nothing,
and it must be refused before anything runs (so well within the timeout).
"""

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TIMEOUT = 120  # s: a refusal comes before any simulation


def drake_manip(*argv, cwd, timeout=TIMEOUT):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "drake_manip", *argv], capture_output=True,
                          text=True, timeout=timeout, cwd=cwd, env=env)


def refused(done, *words):
    """The run exited 2 with one error line naming ``words``; returns that line."""
    assert done.returncode == 2, (done.returncode, done.stdout, done.stderr)
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    assert "Traceback" not in done.stderr
    assert lines[0].startswith("drake-manip")
    for word in words:
        assert word in lines[0], lines[0]
    return lines[0]


def nothing_written(folder: Path):
    assert sorted(p.name for p in folder.iterdir()) == []


CASES = [
    # durations: beyond the maximum, too short for the predictions, not numbers
    (["run", "fig7_09", "--duration", "1e9"], ["duration 1e+09 s is beyond its maximum 100 s"]),
    (["run", "fig7_09", "--duration", "1e-300"], ["duration 1e-300 s is too short",
                                                  "at least 2 s"]),
    (["run", "fig7_09", "--duration", "0.5"], ["too short", "at least 2 s"]),
    (["run", "fig7_19", "--duration", "1"], ["fig7_19", "at least 3 s"]),
    (["run", "fig7_09", "--duration", "inf"], ["--duration", "'inf'"]),
    (["run", "fig7_09", "--duration", "nan"], ["--duration", "'nan'"]),
    (["run", "fig7_09", "--duration", "-3"], ["--duration", "'-3'"]),
    (["run", "fig7_09", "--duration", "three"], ["--duration", "'three'"]),
    # options: out of the figure's range, not taken by the figure, not numbers
    (["run", "fig7_19", "--omega", "1e4"], ["fig7_19 takes omega in [0.1, 40] rad/s", "10000"]),
    (["run", "fig7_09", "--omega", "1e300"], ["omega in [0.1, 100] rad/s"]),
    (["run", "fig7_09", "--zeta", "1e6"], ["zeta in [0, 10]"]),
    (["run", "fig7_13", "--period", "1e-300"], ["period in [0.0001, 0.05] s"]),
    (["run", "fig7_13", "--period", "5"], ["period in [0.0001, 0.05] s"]),
    (["run", "fig7_13", "--mass-scale", "0"], ["--mass-scale", "'0'"]),
    (["run", "fig7_13", "--mass-scale", "1e9"], ["mass_scale in [0.8, 1.25]"]),
    (["run", "fig7_12", "--mass-scale", "1e9"], ["mass_scale in [0.1, 10]"]),
    (["run", "fig7_13", "--duration", "3"], ["at least 4 s"]),
    (["run", "fig7_19", "--mass-scale", "3"], ["mass_scale in [0.8, 1.5]"]),
    (["run", "fig7_14", "--ki", "-1"], ["--ki", "'-1'"]),
    (["run", "fig7_14", "--ki", "1e9"], ["ki in [450, 1000]"]),
    (["run", "fig7_09", "--period", "0.01"], ["figure fig7_09 does not take period",
                                              "it takes omega, zeta"]),
    (["run", "fig7_05", "--omega", "3"], ["figure fig7_05 does not take omega",
                                          "it takes no options"]),
    (["run", "fig7_09", "--ki", "10"], ["does not take ki"]),
    (["run", "fig7_09", "--mass-scale", "1.2"], ["does not take mass_scale"]),
    (["run", "fig7_09", "--model", "two_link_arm"], ["unrecognized arguments: --model"]),
    # the wall-clock budget
    (["run", "fig7_09", "--max-wall-time", "0"], ["--max-wall-time", "'0'"]),
    (["run", "fig7_09", "--max-wall-time", "-5"], ["--max-wall-time", "'-5'"]),
    (["demo", "fig7_09", "--max-wall-time", "nan"], ["--max-wall-time", "'nan'"]),
    # names
    (["run", "fig7_9"], ["unknown figure 'fig7_9'", "did you mean fig7_09?"]),
    (["run", "fig7_1"], ["unknown figure 'fig7_1'"]),
    (["demo", "nope"], ["unknown figure 'nope'"]),
    (["analyze", "fig7_09", "--omega", "1e4"], ["omega in [0.1, 100]"]),
    (["diagram", "fig7_13", "--period", "1"], ["period in [0.0001, 0.05]"]),
]


@pytest.mark.parametrize("argv, words", CASES, ids=[" ".join(a) for a, _ in CASES])
def test_a_bad_command_line_is_refused_with_one_line_and_writes_nothing(tmp_path, argv, words):
    out = tmp_path / "out"
    done = drake_manip(*argv, *(["--out", str(out)] if argv[0] in ("run", "demo") else []),
                       cwd=tmp_path)
    refused(done, *words)
    assert done.stdout == ""
    nothing_written(tmp_path)


def test_an_output_folder_under_a_file_is_refused_before_running(tmp_path):
    (tmp_path / "a_file").write_text("")
    done = drake_manip("run", "fig7_09", "--out", str(tmp_path / "a_file" / "sub"), cwd=tmp_path)
    refused(done, "cannot write to output folder", "is a file")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file"]


def test_a_refused_option_leaves_an_earlier_output_untouched(tmp_path):
    folder = tmp_path / "out" / "fig7_09"
    folder.mkdir(parents=True)
    (folder / "summary.json").write_text("earlier")
    refused(drake_manip("run", "fig7_09", "--duration", "1e9", "--out", str(tmp_path / "out"),
                        cwd=tmp_path))
    assert [p.name for p in folder.iterdir()] == ["summary.json"]
    assert (folder / "summary.json").read_text() == "earlier"


def test_a_run_beyond_its_wall_time_stops_with_one_line_and_keeps_the_earlier_output(tmp_path):
    """Fig 7.12 takes seconds of wall time; a 0.5 s budget stops it with exit 1, writing nothing."""
    out = tmp_path / "out"
    (out / "fig7_12").mkdir(parents=True)
    (out / "fig7_12" / "summary.json").write_text("earlier")
    done = drake_manip("run", "fig7_12", "--max-wall-time", "0.5", "--out", str(out),
                       cwd=tmp_path, timeout=300)
    assert done.returncode == 1, (done.stdout, done.stderr)
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in done.stderr, done.stderr
    assert "wall" in lines[0].lower(), lines[0]  # the budget is named
    assert sorted(p.name for p in out.iterdir()) == ["fig7_12"]  # no temporary folder left
    assert [p.name for p in (out / "fig7_12").iterdir()] == ["summary.json"]
    assert (out / "fig7_12" / "summary.json").read_text() == "earlier"


FIGURE_HELP = [("fig7_09", ["--omega", "--zeta"]), ("fig7_05", []),
               ("fig7_13", ["--omega", "--zeta", "--period", "--mass-scale"]),
               ("fig7_14", ["--omega", "--zeta", "--ki"]),
               ("fig7_19", ["--omega", "--zeta", "--mass-scale"])]


@pytest.mark.parametrize("name, flags", FIGURE_HELP, ids=[n for n, _ in FIGURE_HELP])
def test_run_fig_help_lists_exactly_the_figures_own_options_with_their_ranges(tmp_path, name, flags):
    from drake_manip.figures import OPTIONS, catalogue

    entry = next(e for e in catalogue() if e.name == name)
    done = drake_manip("run", name, "--help", cwd=tmp_path)
    assert done.returncode == 0 and done.stderr == "", done.stderr
    offered = {o.flag for o in OPTIONS.values() if f"  {o.flag} " in done.stdout}
    assert offered == set(flags)
    for option in entry.options:
        low, high = entry.option_range(option)
        assert f"{low:g} to {high:g}" in " ".join(done.stdout.split())
    assert f"{entry.min_duration:g} to {entry.max_duration:g}" in " ".join(done.stdout.split())
    nothing_written(tmp_path)


IMPORTS = """
import sys
from drake_manip.cli import main
status = main(sys.argv[1:])
loaded = sorted(m for m in sys.modules if m.startswith("drake_manip.figures.")
                and not m.rsplit(".", 1)[-1].startswith("_"))
print(status, "pydrake.multibody.plant" in sys.modules, "control" in sys.modules, loaded)
"""


@pytest.mark.parametrize("argv", [["list"], ["list", "--format", "markdown"],
                                  ["run", "fig7_13", "--help"], ["run", "--help"],
                                  ["run", "fig7_09", "--duration", "1e9"]])
def test_list_help_and_refusals_import_no_figure_and_no_drake_plant(tmp_path, argv):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    done = subprocess.run([sys.executable, "-c", IMPORTS, *argv], capture_output=True, text=True,
                          timeout=TIMEOUT, cwd=tmp_path, env=env)
    last = done.stdout.strip().splitlines()[-1]
    status = 2 if "1e9" in argv else 0
    assert last == f"{status} False False []", (last, done.stderr)


def test_run_imports_only_its_figure_module_and_not_python_control(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    done = subprocess.run([sys.executable, "-c", IMPORTS, "run", "fig7_09", "--duration", "2",
                           "--out", str(tmp_path)], capture_output=True, text=True,
                          timeout=300, cwd=tmp_path, env=env)
    assert done.stdout.strip().splitlines()[-1] == "0 True False ['drake_manip.figures.pd_goal', " \
        "'drake_manip.figures.runner']", done.stderr
