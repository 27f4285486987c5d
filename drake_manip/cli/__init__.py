# The drake-manip command line: list, run, draw, analyze and demo the chapter's figures; run studies.
"""Command line interface (``drake-manip`` and ``python -m drake_manip``).

Commands:

``drake-manip list [--format text|markdown]``
    Every registered figure with its title, chapter section, equations and
    options (read from the figure modules' source: no figure is imported).
``drake-manip run FIG [--duration S] [--out DIR] [FIGURE OPTIONS] [--csv] [--analysis] [--max-wall-time SECONDS]``
    Builds and simulates one figure, writes ``DIR/FIG/`` (diagram.dot,
    diagram.svg, response.png, the logs as .npz, summary.json, written into a
    temporary folder that replaces ``DIR/FIG`` when complete) and prints the
    chapter's predictions against the measurements.  The figure options are
    those the figure takes (``drake-manip run FIG --help``): ``--omega``,
    ``--zeta``, ``--period`` (a sampled controller), ``--mass-scale`` (model
    error), ``--ki`` (the integral gain), each within the figure's range; a
    duration outside the figure's range is refused before anything runs.
``drake-manip diagram FIG [--format svg|png|pdf|dot|mermaid] [--depth N|all] [--show logs,scene,wiring] [--style control|drake] [--out PATH]``
    The figure's control structure alone, as a picture (the format from
    ``--format``, else from the suffix of ``--out``, else SVG).
``drake-manip analyze FIG [--at TIME] [--format text|json] [--out DIR] [--omega W] [--zeta Z] [--period S]``
    The figure's loop linearized at the operating point: the closed-loop poles
    as (omega_n, zeta) against the design, the gain, phase and delay margins
    at the plant's actuation, and ``bode.png``, ``poles.png`` and
    ``analysis.json`` in DIR.
``drake-manip demo [FIG ...] [--out DIR] [--no-studies] [--max-wall-time SECONDS]``
    Every figure (or the ones named), with a progress bar on stderr, then the
    summary table and the gallery ``DIR/index.html``; with no FIG named, also
    the studies of :mod:`drake_manip.studies.demo` and ``DIR/studies.html``.
``drake-manip sweep SCENARIO --param NAME=VALUES ... [--samples N] [--seed S] [--duration S] [--executor serial|processes|dask] [--workers N] [--scheduler ADDRESS] [--resume] --out DIR``
    A study (:mod:`drake_manip.studies`): writes ``DIR/results.parquet``,
    ``DIR/study.json`` and its plots, with a progress bar on stderr.
``drake-manip scenarios``
    Every scenario a study can run, with its parameters, their units and ranges.

Exit status: 0 when everything ran and every prediction was met, 1 when a
prediction was not met or a simulation failed, 2 for a bad command line (an
unknown figure, a bad number, an output folder that cannot be written).
Errors are one line on stderr.  Output read only in part (``| head``) ends the
command quietly.
"""

from __future__ import annotations

import os
import select
import sys
from typing import NoReturn

from .analysis_commands import cmd_analyze
from .common import EXIT_FAILED, EXIT_OK, EXIT_USAGE, PROG, CommandError, one_line
from .figure_commands import cmd_demo, cmd_diagram, cmd_list, cmd_run, figures_markdown
from .parser import build_parser
from .study_commands import cmd_scenarios, cmd_sweep

__all__ = ["figures_markdown", "main", "main_process"]

_COMMANDS = {"list": cmd_list, "run": cmd_run, "diagram": cmd_diagram, "analyze": cmd_analyze,
             "demo": cmd_demo, "sweep": cmd_sweep, "scenarios": cmd_scenarios}


def main(argv=None) -> int:
    """Runs the command line; returns the exit status (see the module docstring).

    Args:
        argv: The arguments after the program's name (default: ``sys.argv[1:]``).
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(_named_figure(argv))
    try:
        args = parser.parse_args(argv)
    except SystemExit as stop:  # --help, --version, or a usage error already printed
        return stop.code if isinstance(stop.code, int) else EXIT_USAGE
    if args.command is None:
        parser.print_help(sys.stderr)
        return EXIT_USAGE
    try:
        return _COMMANDS[args.command](args)
    except CommandError as err:
        message, status = str(err), err.status
    except ValueError as err:
        message, status = one_line(err), EXIT_USAGE
    except OSError as err:
        if isinstance(err, BrokenPipeError) and _reader_gone(sys.stdout):
            return EXIT_OK  # the reader (``| head``) has what it wanted
        where = f": {err.filename}" if err.filename else ""
        message, status = f"{err.strerror or one_line(err)}{where}", EXIT_USAGE
    except KeyboardInterrupt:
        message, status = "interrupted", 130
    except Exception as err:  # any other failure: one line, never a traceback
        if _is_divergence(err):
            message, status = one_line(err), EXIT_FAILED
        else:
            message, status = f"{type(err).__name__}: {one_line(err)}", EXIT_FAILED
    sys.stdout.flush()
    print(f"{PROG} {args.command}: error: {message}", file=sys.stderr)
    return status


def main_process() -> NoReturn:
    """The ``drake-manip`` program: :func:`main`, then the process ends with its status.

    Everything a command writes is complete when :func:`main` returns (each file written and
    closed, the plot worker reaped), so the process ends with ``os._exit`` after flushing
    stdout and stderr instead of tearing the interpreter down: unloading Drake's and numpy's
    modules takes 0.1 to 0.2 s, a fifth of a short ``run``.  An exception out of :func:`main`
    ends the process the usual way.
    """
    status = main()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe (``| head``): nothing more can be written
            pass
    os._exit(status)


def _reader_gone(stream) -> bool:
    """Whether ``stream`` is a pipe whose reader has closed it (``drake-manip list | head``)."""
    try:
        poll = select.poll()
        poll.register(stream.fileno(), select.POLLOUT)
        return any(events & select.POLLERR for _, events in poll.poll(0))
    except (AttributeError, OSError, ValueError):  # no descriptor (captured), or no poll()
        return False


def _named_figure(argv):
    """The catalogue entry of the figure a ``run``, ``diagram`` or ``analyze`` names, else None."""
    if len(argv) < 2 or argv[0] not in ("run", "diagram", "analyze"):
        return None
    from .. import figures
    from ..figures._catalogue import find_entry

    word = next((w for w in argv[1:] if not w.startswith("-")), None)
    if word is not None and (entry := find_entry(word)) is not None:  # one module's source
        return entry
    entries = {e.name: e for e in figures.catalogue()}
    return next((entries[word] for word in argv[1:] if word in entries), None)


def _is_divergence(err) -> bool:
    """Whether ``err`` is a SimulationDiverged (its module is loaded if one was raised)."""
    simulation = sys.modules.get("drake_manip.loops.simulation")
    return simulation is not None and isinstance(err, simulation.SimulationDiverged)


if __name__ == "__main__":
    sys.exit(main())
