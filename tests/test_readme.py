# README.md is executed: its Python blocks run, its commands run, its figure list is the registry's.
import re
import shlex
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from drake_manip import cli

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
BLOCKS = [(m.group(1), m.group(2)) for m in
          re.finditer(r"^```(\w*)\n(.*?)^```", README, flags=re.MULTILINE | re.DOTALL)]
PYTHON = [code for lang, code in BLOCKS if lang == "python"]
SHELL = [code for lang, code in BLOCKS if lang in ("sh", "bash", "shell", "console")]
BEGIN = "<!-- figures: begin (drake-manip list --format markdown) -->"
END = "<!-- figures: end -->"


def shell_commands():
    for code in SHELL:
        for line in code.splitlines():
            line = line.split("#", 1)[0].strip()
            if line:
                yield line


def test_readme_opens_with_the_two_commands():
    assert BLOCKS[0][0] == "sh"
    assert README.index("```sh") < README.index("\n## ")
    assert [line.split("#")[0].strip() for line in BLOCKS[0][1].splitlines()] == ["make demo", "make test"]


def test_every_block_is_python_or_shell():
    assert [lang for lang, _ in BLOCKS if lang not in ("python", "sh")] == []
    assert len(PYTHON) >= 4


def test_the_python_blocks_run(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "readme"}
    for i, code in enumerate(PYTHON):
        exec(compile(code, f"README.md python block {i + 1}", "exec"), namespace)
    out = capsys.readouterr().out
    # The first example prints its simulated x(1 s) beside the chapter's closed form (7.22).
    simulated, chapter = re.search(r"x\(1 s\) = ([\d.]+) m, chapter: ([\d.]+) m", out).groups()
    assert simulated == chapter
    svg = "\n".join(ET.parse(tmp_path / "goal_control.svg").getroot().itertext())
    for block in ("goal x_d", "servo", "model-based portion", "plant"):
        assert block in svg
    # The loop wired by hand is the same loop: the same x(1 s), its own block names.
    by_hand = re.search(r"by hand: x\(1 s\) = ([\d.]+) m", out).group(1)
    assert by_hand == chapter
    svg = "\n".join(ET.parse(tmp_path / "by_hand.svg").getroot().itertext())
    for block in ("goal x_d", "servo f'", "alpha = m^", "plant"):
        assert block in svg
    assert "log x" not in svg  # log sinks are not blocks of the chapter's figure
    assert (tmp_path / "pid.svg").is_file()
    assert (tmp_path / "logs" / "goal_control.npz").is_file()
    assert (tmp_path / "logs" / "csv" / "state.csv").read_text().startswith("time,x,xdot\n")
    assert "'state/labels', 'state/time', 'state/values'" in out
    # Loop analysis: the phase margin of L = (k'_v s + k'_p) / s^2 against its closed form.
    measured, closed_form = re.search(r"phase margin ([\d.]+) deg, closed form ([\d.]+) deg", out).groups()
    assert measured == closed_form
    # Studies: the runs below the exact boundary of the held loop are stable, those above are not.
    boundary = float(re.search(r"omega < ([\d.]+) rad/s", out).group(1))
    rows = re.findall(r"^\s*([\d.]+)\s+(True|False)$", out, flags=re.MULTILINE)
    assert len(rows) == 6
    for omega, stable in rows:
        assert (stable == "True") == (float(omega) < boundary)


def test_the_shell_commands_run(tmp_path, monkeypatch, capsys):
    makefile = (ROOT / "Makefile").read_text()
    targets = set(re.findall(r"^([\w-]+):", makefile, flags=re.MULTILINE))
    targets |= set(re.search(r"^\.PHONY:(.*)$", makefile, flags=re.MULTILINE).group(1).split())
    monkeypatch.chdir(tmp_path)
    ran = 0
    for line in shell_commands():
        words = shlex.split(line)
        if words[0] == "make":
            assert words[1] in targets, f"README shows '{line}' but the Makefile has no {words[1]}"
        elif words[0] == "drake-manip":
            status = cli.main(words[1:])
            assert status == 0, f"'{line}' exited {status}: {capsys.readouterr().err}"
            ran += 1
        else:
            pytest.fail(f"README shows a command this test does not know how to check: {line}")
    assert ran >= 3
    assert (tmp_path / "out" / "fig7_09" / "summary.json").is_file()
    assert (tmp_path / "fig7_09.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "fig7_09.dot").read_text().startswith("digraph")
    assert (tmp_path / "analysis" / "bode.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "sweep" / "results.parquet").is_file()


def test_the_figure_list_is_the_registry():
    start, stop = README.index(BEGIN) + len(BEGIN), README.index(END)
    listed = README[start:stop].strip()
    expected = cli.figures_markdown().strip()
    assert listed == expected, (
        "README.md's figure list is out of date: replace the lines between the 'figures' markers "
        "with the output of `.venv/bin/python -m drake_manip list --format markdown`")
