# Running a figure through the command line in a test, and reading back what it wrote.
"""``run_cli`` and ``log``: the option tests' way into ``drake-manip run``."""

import json

from drake_manip import cli
from drake_manip.loops.simulation import SimulationResult


def run_cli(tmp_path, *argv):
    """``drake-manip run *argv --out tmp_path``: (exit status, summary.json, the figure's folder)."""
    status = cli.main(["run", *argv, "--out", str(tmp_path)])
    folder = tmp_path / argv[0]
    return status, json.loads((folder / "summary.json").read_text()), folder


def log(folder, run, signal):
    """The logged ``signal`` of ``run`` (``<run>.npz`` in the figure's folder)."""
    return SimulationResult.load_npz(folder / f"{run}.npz")[signal]
