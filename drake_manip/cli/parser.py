# The drake-manip argument parser: one sub-parser per command.
"""The ``drake-manip`` argument parser (see :mod:`drake_manip.cli` for the commands)."""

from __future__ import annotations

import argparse

from .common import PROG, Parser, add_figure_options, depth_option, positive_option, show_option

__all__ = ['DEFAULT_MAX_WALL_TIME', 'build_parser']

DEFAULT_MAX_WALL_TIME = 600.0
"""Seconds of wall-clock time a figure's run may take unless ``--max-wall-time`` says otherwise."""


def build_parser(entry=None) -> argparse.ArgumentParser:
    """The argument parser of every ``drake-manip`` command.

    Args:
        entry: The figure named on the command line (a
            :class:`~drake_manip.figures.FigureEntry`), or None: ``run``, ``diagram`` and
            ``analyze`` then offer that figure's own options and duration range.
    """
    from .._version import __version__

    parser = Parser(prog=PROG, description="Khatib's Manipulator Control (CS223A chapter 7) "
                     "as executable Drake block diagrams.",
                     epilog="Exit status: 0 all predictions met, 1 a prediction not met or a "
                     "simulation failed, 2 a bad command line.")
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)

    p = sub.add_parser("list", help="every figure with its title, section and equations")
    p.add_argument("--format", choices=("text", "markdown"), default="text",
                   help="plain text (default) or a Markdown table")

    p = sub.add_parser("run", help="simulate one figure, write its files, compare with the chapter")
    p.add_argument("figure", metavar="FIG", help="figure name, e.g. fig7_09 (see 'list')")
    duration = ("simulated time [s] (default: the figure's own)" if entry is None else
                f"simulated time [s], {entry.min_duration:g} to {entry.max_duration:g} "
                f"(default {entry.default_duration:g})")
    p.add_argument("--duration", type=positive_option("s"), metavar="S", help=duration)
    p.add_argument("--out", default="out", metavar="DIR",
                   help="output folder; the figure writes DIR/FIG/ (default: out)")
    p.add_argument("--csv", action="store_true",
                   help="also write every logged signal as CSV in DIR/FIG/csv/<run>/")
    p.add_argument("--analysis", action="store_true",
                   help="also write the loop analysis: analysis.json, bode.png, poles.png "
                   "(as 'analyze' does)")
    p.add_argument("--max-wall-time", type=positive_option("s"), default=DEFAULT_MAX_WALL_TIME,
                   metavar="SECONDS", help="stop a run that takes longer than this [s] of "
                   f"wall-clock time (default {DEFAULT_MAX_WALL_TIME:g})")
    add_figure_options(p, entry)

    p = sub.add_parser("diagram", help="the figure's control structure alone, as a picture")
    p.add_argument("figure", metavar="FIG", help="figure name, e.g. fig7_09 (see 'list')")
    p.add_argument("--format", choices=("svg", "png", "pdf", "dot", "mermaid"),
                   help="picture format (default: from the --out suffix, else svg)")
    p.add_argument("--depth", type=depth_option, default=1, metavar="N",
                   help="levels of nested diagrams to expand, or 'all' (default: 1)")
    p.add_argument("--show", type=show_option, default=(), metavar="WHAT",
                   help="hidden blocks to draw, comma-separated: logs, scene, wiring")
    p.add_argument("--style", choices=("control", "drake"), default="control",
                   help="'control': the control structure (default); 'drake': Drake's own picture")
    p.add_argument("--out", metavar="PATH",
                   help="output file, '-' for stdout (default: FIG.<format> here)")
    add_figure_options(p, entry)

    p = sub.add_parser("analyze", help="the figure's loop linearized: poles against the design, "
                       "margins, bode.png and poles.png")
    p.add_argument("figure", metavar="FIG", help="figure name, e.g. fig7_09 (see 'list')")
    p.add_argument("--at", type=float, metavar="TIME",
                   help="time [s] of the operating point (default 0: the goal at rest)")
    p.add_argument("--format", choices=("text", "json"), default="text",
                   help="plain text (default) or a JSON object")
    p.add_argument("--out", default=".", metavar="DIR",
                   help="folder for bode.png, poles.png, analysis.json (default: here)")
    add_figure_options(p, entry)

    p = sub.add_parser("demo", help="run every figure, print the summary table, write the gallery")
    p.add_argument("figures", nargs="*", metavar="FIG", help="figures to run (default: all)")
    p.add_argument("--out", default="out", metavar="DIR",
                   help="output folder; also gets index.html (default: out)")
    p.add_argument("--no-studies", dest="studies", action="store_false",
                   help="skip the studies page (run when no FIG is named)")
    p.add_argument("--max-wall-time", type=positive_option("s"), default=DEFAULT_MAX_WALL_TIME,
                   metavar="SECONDS", help="stop a figure's run that takes longer than this [s] "
                   f"of wall-clock time (default {DEFAULT_MAX_WALL_TIME:g})")

    p = sub.add_parser("sweep", help="a parameter sweep or Monte Carlo study of a scenario")
    p.add_argument("scenario", metavar="SCENARIO", help="scenario name (see 'scenarios')")
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUES",
                   help="e.g. omega=2:40:20, period=1e-3..1e-1:15, mass_scale=0.8,1.0,1.2, "
                   "mass_scale=uniform(0.8,1.2), x0=normal(0,0.01)")
    p.add_argument("--samples", type=int, metavar="N", help="Monte Carlo samples per grid point")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="the study's seed (default 0)")
    p.add_argument("--duration", type=positive_option("s"), metavar="S",
                   help="simulated time of each run [s] (default: the scenario's)")
    p.add_argument("--executor", choices=("serial", "processes", "dask"), default=None,
                   help="default: serial for one worker, dask otherwise")
    p.add_argument("--workers", type=int, metavar="N", help="worker processes (default: the cores)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="tcp://HOST:PORT of a running Dask scheduler")
    p.add_argument("--resume", action="store_true", help="re-run only what DIR is missing")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder")

    sub.add_parser("scenarios", help="every scenario with its parameters, units and ranges")
    return parser
