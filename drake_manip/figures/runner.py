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
import os
import time
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..design.limits import GainLimitError, GainLimitWarning, check_gain_limits
from ..loops.divergence import ActuatorSaturationWarning
from ..loops.results import percent
from ..output.control_picture import control_diagram
from ..output.plot_worker import draw_png
from . import Figure, FigureRun

__all__ = ["DIAGRAM_DEPTH", "FigureOutput", "run_figure", "saturation_note", "write_figure"]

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

    Actuator saturation does not pass silently: the simulations' saturation warnings are
    gathered into the run, and a figure whose prediction fails while actuators saturated says
    so in ``run.notes["saturation"]``.  With user gains (``omega``, ``zeta`` or ``period``
    given) the closed-loop frequency is checked against the gain limits of section 7.4.1 that
    the figure's loop has (its sampling period, delay or resonance): a violated limit is a
    :class:`~drake_manip.design.limits.GainLimitWarning` naming it, also kept in
    ``run.notes["gain_limits"]``.  A figure whose ``period`` is not its servo's (an outer
    inverse-kinematics loop) states its servo loop's limits in ``run.notes["loop_limits"]``
    (``{}``: a continuous servo without delay).

    Args:
        figure: The :class:`~drake_manip.figures.Figure`.
        out_dir: Root output folder (the figure writes to ``out_dir/<name>``),
            or None to write nothing.
        duration: Simulated time [s] (default: the figure's own).
        **options: ``omega``, ``zeta``, ``period``, ``model`` where the figure takes them.

    Raises:
        ValueError: An option the figure does not take.

    Example::

        output = run_figure(get_figure("fig7_19"), omega=100.0)
        output.run.notes.get("saturation")  # "actuators saturated 62 % of the run: ..."
    """
    given = figure.given_options(options)
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ActuatorSaturationWarning)  # gathered below instead
        run = figure.run(duration=duration, **given)
    seconds = time.perf_counter() - start
    warned = None
    if given:
        if "loop_limits" in run.notes:  # the figure says which limits its servo loop has
            warned = _check_gain_limits(run.notes.get("omega"), dict(run.notes["loop_limits"]))
        else:
            warned = _check_gain_limits(given.get("omega"), dict(sampling_period=given.get("period")))
            if warned is None:
                warned = _check_gain_limits(run.notes.get("omega"), _loop_limits(run))
    if warned is not None:
        run.notes["gain_limits"] = warned
    note = saturation_note(run)
    if note is not None:
        run.notes["saturation"] = note
    files = {} if out_dir is None else write_figure(figure, run, Path(out_dir) / figure.name)
    return FigureOutput(figure, run, files, seconds)


def saturation_note(run: FigureRun) -> str | None:
    """The note of a run whose prediction fails while actuators saturated, or None.

    Args:
        run: The :class:`~drake_manip.figures.FigureRun`.

    Example::

        saturation_note(run)   # "actuators saturated 62 % of the run: the prediction ..."
    """
    saturated = run.saturation
    if not saturated or run.agrees:
        return None
    worst = max(saturated, key=saturated.get)
    which = "" if len(saturated) == 1 else f" ({worst} the most)"
    return (f"actuators saturated {percent(saturated[worst])} % of the run{which}: "
            "the prediction assumes unsaturated torques")


def _loop_limits(run: FigureRun) -> dict:
    """The sampling period, delay and resonance a run's loop has, from its notes and diagram."""
    notes = run.notes
    limits = {k: notes.get(k) for k in ("sampling_period", "delay", "resonant_frequency")}
    if limits["sampling_period"] is None:
        periods = [e.period_sec() for s in _leaves(run.diagram)
                   if type(s).__name__ != "DiscreteTimeDelay"
                   and (e := s.GetUniquePeriodicDiscreteUpdateAttribute()) is not None]
        limits["sampling_period"] = max(periods, default=None)
    return limits


def _leaves(system):
    if hasattr(system, "GetSystems"):
        for child in system.GetSystems():
            yield from _leaves(child)
    else:
        yield system


def _check_gain_limits(omega, limits: dict) -> str | None:
    """Warns (GainLimitWarning) when ``omega`` passes one of ``limits``; returns the message."""
    limits = {k: v for k, v in limits.items() if isinstance(v, (int, float)) and v > 0}
    if not isinstance(omega, (int, float)) or not omega > 0 or not limits:
        return None
    try:
        check_gain_limits(float(omega), **limits)
    except GainLimitError as err:
        warnings.warn(GainLimitWarning(str(err)), stacklevel=3)
        return str(err)
    return None


def write_figure(figure: Figure, run: FigureRun, folder: Path, *, analysis: bool = True,
                 csv: bool = False, plot_worker=None) -> dict:
    """Writes the files of one figure run into ``folder``; returns them by kind.

    The files are written into a temporary folder beside ``folder``, each through
    :func:`~drake_manip._files.atomic_path`, ``summary.json`` last; the finished folder then
    replaces ``folder`` by a rename.  An interrupted write leaves ``folder`` as it was: never
    some files without their summary.

    Args:
        figure: The :class:`~drake_manip.figures.Figure` that ran.
        run: Its :class:`~drake_manip.figures.FigureRun`.
        folder: The figure's folder, e.g. ``out/fig7_09``.
        analysis: Also write the loop analysis (``analysis.json``, ``bode.png``, ``poles.png``)
            of a loop Drake can linearize.
        csv: Also write every logged signal as CSV in ``csv/<run>/``.
        plot_worker: A :class:`~drake_manip.output.plot_worker.PlotWorker` that draws
            ``response.png`` while the other files are written (None: drawn here).  A plot it
            cannot take or fails to draw is drawn here instead, so the files are the same.
    """
    import shutil
    import tempfile

    folder = Path(folder)
    folder.parent.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=f".{folder.name}.", suffix=".partial", dir=folder.parent))
    try:
        names = _write_files(figure, run, work, analysis=analysis, csv=csv, plot_worker=plot_worker)
        if folder.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{folder.name}.", suffix=".old",
                                        dir=folder.parent))
            os.replace(folder, old / folder.name)
            os.replace(work, folder)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(work, folder)
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise
    return {kind: folder / name for kind, name in names.items()}


def _write_files(figure: Figure, run: FigureRun, folder: Path, *, analysis: bool, csv: bool,
                 plot_worker) -> dict:
    """Writes the run's files into the existing ``folder``, the summary last; their names by kind."""
    from .._files import atomic_path, atomic_write_bytes, atomic_write_text

    files = {}
    png, title = folder / "response.png", f"Fig {figure.number}: {figure.title}"
    drawing = plot_worker is not None and plot_worker.submit(run.plot, png, title=title)
    if not drawing:
        draw_png(run.plot, png, title=title)

    picture = control_diagram(run.diagram, depth=DIAGRAM_DEPTH)
    files["dot"] = atomic_write_text(folder / "diagram.dot", picture.string())
    files["svg"] = atomic_write_bytes(folder / "diagram.svg", picture.draw(format="svg", prog="dot"))
    files["plot"] = png

    for name, result in run.results.items():
        files[f"log:{name}"] = folder / f"{name}.npz"
        with atomic_path(files[f"log:{name}"]) as tmp:
            result.save_npz(tmp)
        if csv:
            result.save_csv(folder / "csv" / name)
            files[f"csv:{name}"] = folder / "csv" / name

    if analysis:  # the loop analysis: analysis.json, bode.png, poles.png
        from ..output.loop_report import ANALYSIS_FILE, write_loop_report

        try:  # a loop Drake cannot linearize has none
            write_loop_report(run.diagram, folder)
            files.update(analysis=folder / ANALYSIS_FILE, bode=folder / "bode.png",
                         poles=folder / "poles.png")
        except (ValueError, RuntimeError):
            pass

    for name, content in run.attachments.items():
        path = folder / name
        if isinstance(content, bytes):
            atomic_write_bytes(path, content)
        else:
            atomic_write_text(path, content)
        files[f"attachment:{name}"] = path

    if drawing and plot_worker.wait() is not None:  # the worker could not draw it: draw it here
        draw_png(run.plot, png, title=title)

    summary = dict(name=figure.name, number=figure.number, title=figure.title,
                   section=figure.section, equations=list(figure.equations),
                   comparisons=[c.as_dict() for c in run.comparisons], notes=run.notes,
                   files={k: p.name for k, p in files.items()})
    files["summary"] = atomic_write_text(folder / "summary.json",
                                         json.dumps(summary, indent=2, default=_json_value))
    return {kind: path.relative_to(folder) for kind, path in files.items()}


def _json_value(value):
    """JSON form of the numpy values a figure's notes and comparisons may hold."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    return float(value)
