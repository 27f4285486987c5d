# Tests of diagrams/: one script per registered figure, each running that figure through the CLI.
import re
import subprocess
import sys
from pathlib import Path

from drake_manip.figures import all_figures

DIAGRAMS = Path(__file__).resolve().parent.parent / "diagrams"
SCRIPT_RUNS = re.compile(r'main\(\["run", "([a-z0-9_]+)", \*sys\.argv\[1:\]\]\)')


def _scripts():
    return {p: SCRIPT_RUNS.search(p.read_text()) for p in sorted(DIAGRAMS.glob("*.py"))}


def test_every_figure_has_exactly_one_script():
    scripts = _scripts()
    unmatched = [p.name for p, m in scripts.items() if m is None]
    assert not unmatched, f"scripts that do not run a figure through drake_manip.cli: {unmatched}"
    named = sorted(m.group(1) for m in scripts.values())
    assert named == sorted(f.name for f in all_figures())


def test_a_script_runs_its_figure(tmp_path):
    script = next(p for p, m in _scripts().items() if m.group(1) == "fig7_09")
    done = subprocess.run([sys.executable, str(script), "--duration", "2", "--out", str(tmp_path)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "agrees" in done.stdout
    for name in ("diagram.dot", "diagram.svg", "response.png", "summary.json"):
        assert (tmp_path / "fig7_09" / name).is_file()
