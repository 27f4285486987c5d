# The command line's shared pieces: errors, argument types, figure look-up, output folders, progress.
"""Pieces every ``drake-manip`` command uses: :class:`CommandError` (one line on stderr and an
exit status), argument types that name the option, the figure look-up with a suggestion, the
output-folder check and the progress bar."""

from __future__ import annotations

import argparse
import difflib
import math
import re
import sys
import tempfile
import time
from pathlib import Path

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2

PROG = "drake-manip"


class CommandError(Exception):
    """A failure reported as one line on stderr with an exit status."""

    def __init__(self, message: str, status: int = EXIT_USAGE):
        super().__init__(message)
        self.status = status


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line."""

    def error(self, message):
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def _one_line(text) -> str:
    return " ".join(str(text).split())


def _number(text: str, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{what} expected, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{what} expected, got {text!r}")
    return value


def _positive(unit: str):
    def parse(text: str) -> float:
        value = _number(text, f"a positive number [{unit}]")
        if value <= 0:
            raise argparse.ArgumentTypeError(f"a positive number [{unit}] expected, got {text!r}")
        return value
    return parse


def _nonnegative(text: str) -> float:
    value = _number(text, "a non-negative number")
    if value < 0:
        raise argparse.ArgumentTypeError(f"a non-negative number expected, got {text!r}")
    return value


def _depth(text: str):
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


def _show(text: str):
    from ..output.diagram_topology import SHOWABLE

    names = tuple(n.strip() for n in text.split(",") if n.strip())
    unknown = [n for n in names if n not in SHOWABLE]
    if unknown:
        raise argparse.ArgumentTypeError(
            f"some of {', '.join(SHOWABLE)} expected, got {', '.join(unknown)}")
    return names


def _add_figure_options(parser):
    group = parser.add_argument_group("figure options (where the figure takes them)")
    group.add_argument("--omega", type=_positive("rad/s"), metavar="W",
                       help="closed-loop natural frequency omega [rad/s] (7.27, 7.28)")
    group.add_argument("--zeta", type=_nonnegative, metavar="Z",
                       help="closed-loop damping ratio zeta (7.28)")
    group.add_argument("--period", type=_positive("s"), metavar="S",
                       help="controller sampling period [s] (default: a continuous law)")
    group.add_argument("--model", metavar="NAME", help="robot model to control")


def _options(args) -> dict:
    return {k: getattr(args, k) for k in ("omega", "zeta", "period", "model")}


def _figure(name: str):
    from .. import figures

    try:
        return figures.get_figure(name)
    except ValueError:
        names = [f.name for f in figures.all_figures()]
        padded = re.sub(r"_(\d)$", r"_0\1", name)  # fig7_9 is fig7_09
        close = [padded] if padded in names else difflib.get_close_matches(name, names, n=1)
        hint = f"; did you mean {close[0]}?" if close else ""
        listed = ", ".join(names) if names else "none are registered"
        raise CommandError(f"unknown figure {name!r}{hint} (the figures: {listed})") from None


def _writable_dir(path) -> Path:
    folder = Path(path)
    if folder.exists() and not folder.is_dir():
        raise CommandError(f"cannot write to output folder {str(folder)!r}: it is a file")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as err:
        raise CommandError(
            f"cannot write to output folder {str(folder)!r}: {err.strerror or err}") from None
    return folder


def _comparison_line(c) -> str:
    eq = f" ({c.equation})" if c.equation else ""
    if c.relation == "=":
        test = (f"|difference| {abs(c.measured - c.predicted):.2g} "
                f"{'<=' if c.agrees else '>'} tolerance {c.tolerance:.2g}")
    else:
        test = f"expected measured {c.relation} predicted"
    verdict = "agrees" if c.agrees else "DISAGREES"
    return (f"{c.quantity}{eq}: predicted {c.predicted:.6g}, measured {c.measured:.6g} "
            f"[{test}] -> {verdict}")


def _heading(figure) -> str:
    eqs = ", ".join(f"({e})" for e in figure.equations)
    return (f"Fig {figure.number} ({figure.name}, section {figure.section}): {figure.title}"
            + (f" [equations {eqs}]" if eqs else ""))


class _Progress:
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
