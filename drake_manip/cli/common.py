# The command line's shared pieces: errors, argument types, figure look-up, output folders, progress.
"""Pieces every ``drake-manip`` command uses: :class:`CommandError` (one line on stderr and an
exit status), argument types that name the option, the figure look-up with a suggestion, the
output-folder check and the progress bar."""

from __future__ import annotations

import argparse
import difflib
import math
import os
import re
import sys
import tempfile
import time
from pathlib import Path

__all__ = ['CommandError', 'EXIT_FAILED', 'EXIT_OK', 'EXIT_USAGE', 'PROG', 'Parser', 'Progress', 'add_figure_options', 'comparison_line', 'depth_option', 'figure_options', 'find_entry', 'find_figure', 'heading', 'nonnegative_option', 'one_line', 'parse_number', 'positive_option', 'show_option', 'wall_time_limit', 'writable_dir']

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2

PROG = "drake-manip"


class CommandError(Exception):
    """A failure reported as one line on stderr with an exit status."""

    def __init__(self, message: str, status: int = EXIT_USAGE):
        super().__init__(message)
        self.status = status


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line."""

    def error(self, message):
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def one_line(text) -> str:
    """``text`` (an exception or a string) as one line: its first non-empty line."""
    return " ".join(str(text).split())


def parse_number(text: str, what: str) -> float:
    """``text`` as a finite float; an argparse error naming ``what`` otherwise."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{what} expected, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{what} expected, got {text!r}")
    return value


def positive_option(unit: str):
    """An argparse type for a positive number in ``unit``.

    Args:
        unit: The unit named in the error ("" for a pure number).
    """
    what = f"a positive number [{unit}]" if unit else "a positive number"

    def parse(text: str) -> float:
        value = parse_number(text, what)
        if value <= 0:
            raise argparse.ArgumentTypeError(f"{what} expected, got {text!r}")
        return value
    return parse


def nonnegative_option(text: str) -> float:
    """``text`` as a non-negative float (an argparse type)."""
    value = parse_number(text, "a non-negative number")
    if value < 0:
        raise argparse.ArgumentTypeError(f"a non-negative number expected, got {text!r}")
    return value


def depth_option(text: str):
    """``text`` as a diagram depth: a non-negative integer, or None for 'all'."""
    if text == "all":
        return None
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"a non-negative integer or 'all' expected, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"a non-negative integer or 'all' expected, got {text!r}")
    return value


def show_option(text: str):
    """``text`` as the hidden kinds of block to draw: a comma-separated list."""
    from ..output.diagram_topology import SHOWABLE

    names = tuple(n.strip() for n in text.split(",") if n.strip())
    unknown = [n for n in names if n not in SHOWABLE]
    if unknown:
        raise argparse.ArgumentTypeError(
            f"some of {', '.join(SHOWABLE)} expected, got {', '.join(unknown)}")
    return names


_OPTION_TYPES = {"omega": "positive", "zeta": "nonnegative", "period": "positive",
                 "mass_scale": "positive", "ki": "nonnegative"}
_METAVARS = {"omega": "W", "zeta": "Z", "period": "T", "mass_scale": "S", "ki": "KI"}


def _option_type(name: str, unit: str):
    if _OPTION_TYPES.get(name) == "nonnegative":
        return nonnegative_option
    return positive_option(unit)


def add_figure_options(parser, entry=None):
    """Adds the figure options (``--omega``, ``--zeta``, ``--period``, ``--mass-scale``, ``--ki``).

    Args:
        parser: The sub-command's parser.
        entry: The figure named on the command line (a :class:`~drake_manip.figures.FigureEntry`),
            or None. With a figure, only its own options are shown, with their ranges; the
            others are still parsed (hidden) so that the figure refuses them by name.
    """
    from ..figures import OPTIONS

    if entry is None:
        group = parser.add_argument_group(
            "figure options", "each figure takes only some of these ('drake-manip run FIG --help' "
            "lists a figure's own); an option the figure does not take is refused")
    else:
        group = parser.add_argument_group(f"options of {entry.name}" if entry.options else
                                          f"{entry.name} takes no figure options")
    takers = {}
    if entry is None:
        from ..figures import catalogue

        for e in catalogue():
            for name in e.options:
                takers.setdefault(name, []).append(e.name)
    for option in OPTIONS.values():
        unit = f" [{option.unit}]" if option.unit else ""
        if entry is None:
            text = f"{option.help}{unit}; taken by {', '.join(takers.get(option.name, ['none']))}"
        elif option.name in entry.options:
            low, high = entry.option_range(option.name)
            text = f"{option.help}{unit}; {low:g} to {high:g} (default: the figure's own)"
        else:
            text = argparse.SUPPRESS
        group.add_argument(option.flag, dest=option.name, type=_option_type(option.name, option.unit),
                           metavar=_METAVARS[option.name], help=text)


def figure_options(args) -> dict:
    """The figure options given on the command line (None where not given).

    Args:
        args: The parsed command line.
    """
    from ..figures import OPTION_NAMES

    return {k: getattr(args, k, None) for k in OPTION_NAMES}


def find_entry(name: str):
    """The catalogue entry of the figure called ``name`` (nothing imported); as :func:`find_figure`.

    Args:
        name: The figure's name as typed, e.g. ``fig7_09``.
    """
    from .. import figures
    from ..figures._catalogue import find_entry as entry_in_source

    found = entry_in_source(name)  # only the module whose source names it
    if found is not None:
        return found
    entries = figures.catalogue()
    for entry in entries:
        if entry.name == name:
            return entry
    raise _unknown(name, [e.name for e in entries])


def find_figure(name: str):
    """The figure called ``name``; a CommandError with the closest name otherwise.

    Args:
        name: The figure's name as typed, e.g. ``fig7_09``.
    """
    from .. import figures

    try:
        return figures.get_figure(name)
    except ValueError:
        raise _unknown(name, [f.name for f in figures.catalogue()]) from None


def _unknown(name: str, names: list) -> "CommandError":
    """The CommandError of an unknown figure, with the closest name."""
    padded = re.sub(r"_(\d)$", r"_0\1", name)  # fig7_9 is fig7_09
    close = [padded] if padded in names else difflib.get_close_matches(name, names, n=1)
    hint = f"; did you mean {close[0]}?" if close else ""
    listed = ", ".join(names) if names else "none are registered"
    return CommandError(f"unknown figure {name!r}{hint} (the figures: {listed})")


def writable_dir(path, *, create: bool = True) -> Path:
    """``path`` as a folder that can be written; a CommandError otherwise.

    Args:
        path: The output folder.
        create: Create it (and test a write into it); with False nothing is created: the
            folder, or the closest of its parents that exists, must be a writable folder.
    """
    folder = Path(path)
    if folder.exists() and not folder.is_dir():
        raise CommandError(f"cannot write to output folder {str(folder)!r}: it is a file")
    if not create:
        existing = folder.absolute()
        while not existing.exists():
            existing = existing.parent
        if not existing.is_dir():
            raise CommandError(f"cannot write to output folder {str(folder)!r}: "
                               f"{str(existing)!r} is a file")
        if not os.access(existing, os.W_OK | os.X_OK):
            raise CommandError(f"cannot write to output folder {str(folder)!r}: "
                               f"permission denied on {str(existing)!r}")
        return folder
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as err:
        raise CommandError(
            f"cannot write to output folder {str(folder)!r}: {err.strerror or err}") from None
    return folder


def wall_time_limit(seconds):
    """A context manager stopping the simulations inside it after ``seconds`` of wall-clock time.

    It is :func:`drake_manip.loops.simulation_limits`: a simulation running too long stops with
    :class:`~drake_manip.loops.simulation.SimulationDiverged` (time, reason, logs kept).

    Args:
        seconds: The budget [s], or None for none.
    """
    import contextlib

    if seconds is None:
        return contextlib.nullcontext()
    from ..loops import simulation_limits

    return simulation_limits(max_wall_time=seconds)


def note_lines(run) -> list[str]:
    """The lines a figure's run adds below its table: saturation behind a failed prediction,
    a gain limit of section 7.4.1 that the user's gains pass.

    Args:
        run: The :class:`~drake_manip.figures.FigureRun`.
    """
    return [f"note: {run.notes[key]}" for key in ("saturation", "gain_limits") if run.notes.get(key)]


def comparison_line(c) -> str:
    """One line of a figure's table: quantity, predicted, measured, relation, verdict."""
    eq = f" ({c.equation})" if c.equation else ""
    if c.relation == "=":
        test = (f"|difference| {abs(c.measured - c.predicted):.2g} "
                f"{'<=' if c.agrees else '>'} tolerance {c.tolerance:.2g}")
    else:
        test = f"expected measured {c.relation} predicted"
    verdict = "agrees" if c.agrees else "DISAGREES"
    return (f"{c.quantity}{eq}: predicted {c.predicted:.6g}, measured {c.measured:.6g} "
            f"[{test}] -> {verdict}")


def heading(figure) -> str:
    """The figure's first line: its number and title."""
    eqs = ", ".join(f"({e})" for e in figure.equations)
    return (f"Fig {figure.number} ({figure.name}, section {figure.section}): {figure.title}"
            + (f" [equations {eqs}]" if eqs else ""))


class Progress:
    """A plain-text progress bar on a stream (redrawn in place on a terminal)."""

    def __init__(self, total: int, stream=None, width: int = 24):
        self.total, self.width = total, width
        self.stream = stream if stream is not None else sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.start = time.perf_counter()

    def show(self, done: int, label: str):
        filled = self.width * done // max(self.total, 1)
        bar = "#" * filled + "." * (self.width - filled)
        text = f"[{bar}] {done:>{len(str(self.total))}}/{self.total} {label}"
        if self.tty:
            self.stream.write("\r" + text.ljust(78))
        else:
            self.stream.write(text + "\n")
        self.stream.flush()

    def finish(self):
        self.show(self.total, f"done in {time.perf_counter() - self.start:.1f} s")
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()
