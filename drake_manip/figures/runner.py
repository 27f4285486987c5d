# Running a figure and writing its files: DOT, SVG, plot, logs, summary.
"""Writes a figure's outputs under ``<out>/<figure name>/``:

- ``diagram.dot`` and ``diagram.svg``: the control structure
  (:func:`~drake_manip.output.control_picture.control_diagram`);
- ``response.png``: the simulated response against the chapter's prediction;
- ``<run>.npz``: the logged signals of every run;
- ``summary.json``: the prediction-against-measurement table;
- ``analysis.json``, ``bode.png``, ``poles.png``: the loop analysis (poles against the
  design, margins), for a loop Drake can linearize;
- the run's attachments, e.g. ``replay.html`` (a Meshcat replay).
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..output.control_picture import control_diagram
from ..output.loop_report import ANALYSIS_FILE, write_loop_report
from . import Figure, FigureRun

__all__ = ["DIAGRAM_DEPTH", "FigureOutput", "run_figure", "write_figure"]

#: Nesting depth of the written diagram: the composite controllers drawn with
#: their inside (servo and decoupling of computed torque, for instance).
DIAGRAM_DEPTH = 1


@dataclass
class FigureOutput:
    figure: Figure
    run: FigureRun
    files: dict
    seconds: float


def run_figure(figure: Figure, out_dir=None, *, duration=None, **options) -> FigureOutput:
    """Runs ``figure`` and, when ``out_dir`` is given, writes its files.

    Args:
        figure: The :class:`~drake_manip.figures.Figure`.
        out_dir: Root output folder (the figure writes to ``out_dir/<name>``),
            or None to write nothing.
        duration: Simulated time [s] (default: the figure's own).
        **options: ``omega``, ``zeta``, ``period``, ``model`` where the figure takes them.

    Raises:
        ValueError: An option the figure does not take.
    """
    given = figure.given_options(options)
    start = time.perf_counter()
    run = figure.run(duration=duration, **given)
    seconds = time.perf_counter() - start
    files = {} if out_dir is None else write_figure(figure, run, Path(out_dir) / figure.name)
    return FigureOutput(figure, run, files, seconds)


def write_figure(figure: Figure, run: FigureRun, folder: Path) -> dict:
    """Writes the files of one figure run into ``folder``; returns them by kind."""
    # A bare matplotlib Figure draws with the Agg canvas without touching
    # pyplot's global backend, so a notebook's inline plots keep working.
    from matplotlib.figure import Figure as PlotFigure

    folder.mkdir(parents=True, exist_ok=True)
    files = {}
    picture = control_diagram(run.diagram, depth=DIAGRAM_DEPTH)
    files["dot"] = folder / "diagram.dot"
    files["dot"].write_text(picture.string())
    files["svg"] = folder / "diagram.svg"
    files["svg"].write_bytes(picture.draw(format="svg", prog="dot"))

    fig = PlotFigure(figsize=(8, 5))
    run.plot(fig)
    fig.suptitle(f"Fig {figure.number}: {figure.title}", fontsize=11)
    fig.tight_layout()
    files["plot"] = folder / "response.png"
    fig.savefig(files["plot"], dpi=110)

    for name, result in run.results.items():
        files[f"log:{name}"] = result.save_npz(folder / f"{name}.npz")

    try:  # the loop analysis: analysis.json, bode.png, poles.png (a loop Drake cannot linearize has none)
        write_loop_report(run.diagram, folder)
        files.update(analysis=folder / ANALYSIS_FILE, bode=folder / "bode.png", poles=folder / "poles.png")
    except (ValueError, RuntimeError):
        pass

    for name, content in run.attachments.items():
        path = folder / name
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content, encoding="utf-8")
        files[f"attachment:{name}"] = path

    summary = dict(name=figure.name, number=figure.number, title=figure.title,
                   section=figure.section, equations=list(figure.equations),
                   comparisons=[c.as_dict() for c in run.comparisons], notes=run.notes,
                   files={k: p.name for k, p in files.items()})
    files["summary"] = folder / "summary.json"
    files["summary"].write_text(json.dumps(summary, indent=2, default=_json_value))
    return files


def _json_value(value):
    """JSON form of the numpy values a figure's notes and comparisons may hold."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    return float(value)
