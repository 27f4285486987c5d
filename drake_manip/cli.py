# The drake-manip command line: list, run, draw and demo the chapter's figures.
"""Command line interface (``drake-manip`` and ``python -m drake_manip``).

Commands:

``drake-manip list [--format text|markdown]``
    Every registered figure with its title, chapter section and equations.
``drake-manip run FIG [--duration S] [--out DIR] [--period S] [--omega W] [--zeta Z] [--model NAME] [--csv]``
    Builds and simulates one figure, writes ``DIR/FIG/`` (diagram.dot,
    diagram.svg, response.png, the logs as .npz, summary.json) and prints the
    chapter's predictions against the measurements.
``drake-manip diagram FIG [--format svg|png|pdf|dot|mermaid] [--depth N|all] [--show logs,scene,wiring] [--style control|drake] [--out PATH]``
    The figure's control structure alone, as a picture (the format from
    ``--format``, else from the suffix of ``--out``, else SVG).
``drake-manip analyze FIG [--at TIME] [--format text|json] [--out DIR] [--omega W] [--zeta Z] [--period S]``
    The figure's loop linearized at the operating point: the closed-loop poles
    as (omega_n, zeta) against the design, the gain, phase and delay margins
    at the plant's actuation, and ``bode.png``, ``poles.png`` and
    ``analysis.json`` in DIR.
``drake-manip demo [FIG ...] [--out DIR] [--no-studies]``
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
Errors are one line on stderr.
"""

from __future__ import annotations

import argparse
import difflib
import json
import math
import sys
import tempfile
import time
from pathlib import Path

__all__ = ["figures_markdown", "main"]

PROG = "drake-manip"
EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2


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


# ---------------------------------------------------------------------------------------------
# Argument types: each rejects a bad value with a message naming what was expected.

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
    from .output.diagram_topology import SHOWABLE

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


def _parser() -> argparse.ArgumentParser:
    from ._version import __version__

    parser = _Parser(prog=PROG, description="Khatib's Manipulator Control (CS223A chapter 7) "
                     "as executable Drake block diagrams.",
                     epilog="Exit status: 0 all predictions met, 1 a prediction not met or a "
                     "simulation failed, 2 a bad command line.")
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    p = sub.add_parser("list", help="every figure with its title, section and equations")
    p.add_argument("--format", choices=("text", "markdown"), default="text",
                   help="plain text (default) or a Markdown table")

    p = sub.add_parser("run", help="simulate one figure, write its files, compare with the chapter")
    p.add_argument("figure", metavar="FIG", help="figure name, e.g. fig7_09 (see 'list')")
    p.add_argument("--duration", type=_positive("s"), metavar="S",
                   help="simulated time [s] (default: the figure's own)")
    p.add_argument("--out", default="out", metavar="DIR",
                   help="output folder; the figure writes DIR/FIG/ (default: out)")
    p.add_argument("--csv", action="store_true",
                   help="also write every logged signal as CSV in DIR/FIG/csv/<run>/")
    _add_figure_options(p)

    p = sub.add_parser("diagram", help="the figure's control structure alone, as a picture")
    p.add_argument("figure", metavar="FIG", help="figure name, e.g. fig7_09 (see 'list')")
    p.add_argument("--format", choices=("svg", "png", "pdf", "dot", "mermaid"),
                   help="picture format (default: from the --out suffix, else svg)")
    p.add_argument("--depth", type=_depth, default=1, metavar="N",
                   help="levels of nested diagrams to expand, or 'all' (default: 1)")
    p.add_argument("--show", type=_show, default=(), metavar="WHAT",
                   help="hidden blocks to draw, comma-separated: logs, scene, wiring")
    p.add_argument("--style", choices=("control", "drake"), default="control",
                   help="'control': the control structure (default); 'drake': Drake's own picture")
    p.add_argument("--out", metavar="PATH",
                   help="output file, '-' for stdout (default: FIG.<format> here)")
    _add_figure_options(p)

    p = sub.add_parser("analyze", help="the figure's loop linearized: poles against the design, "
                       "margins, bode.png and poles.png")
    p.add_argument("figure", metavar="FIG", help="figure name, e.g. fig7_09 (see 'list')")
    p.add_argument("--at", type=float, metavar="TIME",
                   help="time [s] of the operating point (default 0: the goal at rest)")
    p.add_argument("--format", choices=("text", "json"), default="text",
                   help="plain text (default) or a JSON object")
    p.add_argument("--out", default=".", metavar="DIR",
                   help="folder for bode.png, poles.png, analysis.json (default: here)")
    _add_figure_options(p)

    p = sub.add_parser("demo", help="run every figure, print the summary table, write the gallery")
    p.add_argument("figures", nargs="*", metavar="FIG", help="figures to run (default: all)")
    p.add_argument("--out", default="out", metavar="DIR",
                   help="output folder; also gets index.html (default: out)")
    p.add_argument("--no-studies", dest="studies", action="store_false",
                   help="skip the studies page (run when no FIG is named)")

    p = sub.add_parser("sweep", help="a parameter sweep or Monte Carlo study of a scenario")
    p.add_argument("scenario", metavar="SCENARIO", help="scenario name (see 'scenarios')")
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUES",
                   help="e.g. omega=2:40:20, period=1e-3..1e-1:15, mass_scale=0.8,1.0,1.2, "
                   "mass_scale=uniform(0.8,1.2), x0=normal(0,0.01)")
    p.add_argument("--samples", type=int, metavar="N", help="Monte Carlo samples per grid point")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="the study's seed (default 0)")
    p.add_argument("--duration", type=_positive("s"), metavar="S",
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


# ---------------------------------------------------------------------------------------------
# Shared pieces.

def _figure(name: str):
    from . import figures

    try:
        return figures.get_figure(name)
    except ValueError:
        names = [f.name for f in figures.all_figures()]
        close = difflib.get_close_matches(name, names, n=1)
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


# ---------------------------------------------------------------------------------------------
# Commands.

def figures_markdown(figures=None) -> str:
    """The Markdown table of the figures (the one README.md shows).

    Args:
        figures: The figures to list (default: every registered figure).
    """
    if figures is None:
        from . import figures as registry

        figures = registry.all_figures()
    lines = ["| Figure | Name | Section | Equations | What it shows |",
             "|---|---|---|---|---|"]
    for f in figures:
        eqs = ", ".join(f"({e})" for e in f.equations)
        lines.append(f"| {f.number} | `{f.name}` | {f.section} | {eqs} | {f.title} |")
    return "\n".join(lines) + "\n"


def _cmd_list(args) -> int:
    from . import figures

    figs = figures.all_figures()
    if args.format == "markdown":
        sys.stdout.write(figures_markdown(figs))
        return EXIT_OK
    if not figs:
        print("no figures are registered")
        return EXIT_OK
    width = max(len(f.name) for f in figs)
    for f in figs:
        print(f"{f.name:<{width}}  Fig {f.number}: {f.title}")
        eqs = ", ".join(f"({e})" for e in f.equations) or "none"
        opts = " ".join(f"--{o}" for o in f.options) or "none"
        print(f"{'':<{width}}  section {f.section}; equations {eqs}; options {opts}; "
              f"default duration {f.default_duration:g} s")
    return EXIT_OK


def _cmd_run(args) -> int:
    from .figures.runner import run_figure

    figure = _figure(args.figure)
    out = _writable_dir(args.out)
    output = run_figure(figure, out, duration=args.duration, **_options(args))
    folder = out / figure.name
    written = [Path(p).name for p in output.files.values()]
    if args.csv:
        for name, result in output.run.results.items():
            result.save_csv(folder / "csv" / name)
            written.append(f"csv/{name}/")
    print(_heading(figure))
    for c in output.run.comparisons:
        print("  " + _comparison_line(c))
    print(f"wrote {folder}/: {' '.join(written)} (simulated in {output.seconds:.2f} s)")
    return EXIT_OK if all(c.agrees for c in output.run.comparisons) else EXIT_FAILED


def _cmd_diagram(args) -> int:
    from .output.export import figure_picture
    from .output.graphviz import format_of

    figure = _figure(args.figure)
    fmt, path = args.format, None
    if args.out != "-":
        path = Path(args.out) if args.out else Path(f"{figure.name}{_suffix(fmt or 'svg')}")
        if path.is_dir():
            path = path / f"{figure.name}{_suffix(fmt or 'svg')}"
        try:
            fmt = format_of(path, fmt)
        except ValueError as err:
            raise CommandError(f"--out: {err}") from None
    fmt = fmt or "svg"
    data = figure_picture(figure, fmt, style=args.style, depth=args.depth, show=args.show,
                          **_options(args))
    if args.out == "-":
        sys.stdout.flush()
        sys.stdout.buffer.write(data)
        sys.stdout.buffer.flush()
        return EXIT_OK
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(data)
    except OSError as err:
        raise CommandError(f"cannot write {str(path)!r}: {err.strerror or err}") from None
    print(f"wrote {path} ({fmt})")
    return EXIT_OK


def _suffix(fmt: str) -> str:
    return ".mmd" if fmt == "mermaid" else f".{fmt}"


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


def _table(rows) -> list[str]:
    """The summary table's lines: figure, quantity, predicted, measured, agrees."""
    head = ("figure", "quantity", "predicted", "measured", "agrees")
    cells = [head] + [tuple(r) for r in rows]
    w = [max(len(c[i]) for c in cells) for i in range(5)]

    def line(c):
        return f"{c[0]:<{w[0]}}  {c[1]:<{w[1]}}  {c[2]:>{w[2]}}  {c[3]:>{w[3]}}  {c[4]}".rstrip()

    return [line(head), "  ".join("-" * x for x in w)] + [line(c) for c in cells[1:]]


def _cmd_demo(args) -> int:
    from . import figures
    from .figures.runner import run_figure
    from .output.gallery import write_gallery

    figs = [_figure(n) for n in args.figures] if args.figures else figures.all_figures()
    out = _writable_dir(args.out)
    if not figs:
        raise CommandError("no figures are registered", EXIT_FAILED)
    progress = _Progress(len(figs))
    rows, failed, written = [], [], []
    for i, figure in enumerate(figs):
        progress.show(i, f"running {figure.name}")
        try:
            output = run_figure(figure, out)
        except Exception as err:  # one figure's failure is reported, the others still run
            failed.append(figure.name)
            rows.append((figure.name, f"failed: {type(err).__name__}: {_one_line(err)}",
                         "-", "-", "NO"))
            continue
        written.append(figure.name)
        if not output.run.comparisons:
            rows.append((figure.name, "(no prediction to compare)", "-", "-", "-"))
        for c in output.run.comparisons:
            rows.append((figure.name, c.quantity, f"{c.predicted:.6g}", f"{c.measured:.6g}",
                         "yes" if c.agrees else "NO"))
    progress.finish()
    for line in _table(rows):
        print(line)
    compared = [r for r in rows if r[4] in ("yes", "NO") and not r[1].startswith("failed:")]
    met = sum(r[4] == "yes" for r in compared)
    print(f"{met} of {len(compared)} predictions met; {len(written)} of {len(figs)} figures ran"
          + (f" (failed: {', '.join(failed)})" if failed else ""))
    studies_ok = True
    if args.studies and not args.figures:  # the whole demo: also the studies page
        studies_ok = _demo_studies(out)
    if written:
        print(f"gallery: {write_gallery(out, names=written)}")
    return EXIT_OK if not failed and met == len(compared) and studies_ok else EXIT_FAILED


def _cmd_analyze(args) -> int:
    from .output.loop_report import report_text, write_loop_report

    figure = _figure(args.figure)
    if figure.diagram is None:
        raise CommandError(f"figure {figure.name} builds no Diagram without simulating")
    diagram = figure.diagram(**figure.given_options(_options(args)))
    out = _writable_dir(args.out)
    report = write_loop_report(diagram, out, at=args.at)
    if args.format == "json":
        print(json.dumps(dict(figure=figure.name, loops=[report]), indent=2))
    else:
        print(_heading(figure))
        print(report_text(report))
        print(f"wrote {out}/: {' '.join(report['files'])}")
    return EXIT_OK


def _demo_studies(out) -> bool:
    import json

    from .output.gallery import write_studies_page
    from .studies.demo import DEMO_STUDIES, run_demo_studies

    progress = _Progress(len(DEMO_STUDIES))
    names = list(DEMO_STUDIES)
    paths = run_demo_studies(out, progress=lambda name: progress.show(names.index(name),
                                                                       f"study {name}"))
    progress.finish()
    ok = True
    for path in paths:
        summary = json.loads(path.read_text())
        comps = summary["comparisons"]
        met = sum(bool(c["agrees"]) for c in comps)
        ok = ok and met == len(comps)
        print(f"study {summary['name']}: {summary['runs']} runs, {met} of {len(comps)} "
              f"comparisons with the chapter met")
    print(f"studies: {write_studies_page(out)}")
    return ok


def _cmd_scenarios(args) -> int:
    from .studies.report import scenarios_text

    print(scenarios_text())
    return EXIT_OK


def _cmd_sweep(args) -> int:
    from .studies import Study
    from .studies.report import summary_lines, write_plots

    params = {}
    for item in args.param:
        name, sep, values = item.partition("=")
        if not sep or not name or not values:
            raise CommandError(f"--param expects NAME=VALUES, got {item!r}")
        if name in params:
            raise CommandError(f"--param {name} is given twice")
        params[name] = values
    if args.workers is not None and args.workers < 1:
        raise CommandError(f"--workers must be a positive integer, got {args.workers}")
    executor = args.executor or ("dask" if args.scheduler or (args.workers or 1) > 1 else "serial")
    study = Study(args.scenario, params, duration=args.duration, samples=args.samples,
                  seed=args.seed)
    out = _writable_dir(args.out)
    progress = _Progress(len(study))
    table = study.run(executor=executor, workers=args.workers, scheduler=args.scheduler, out=out,
                      resume=args.resume,
                      progress=lambda done, total: progress.show(done, f"runs of {study.scenario.name}"))
    progress.finish()
    for line in summary_lines(study, table):
        print(line)
    plots = write_plots(study, table, out)
    print(f"wrote {out}/: results.parquet study.json " + " ".join(p.name for p in plots))
    return EXIT_OK if not table["error"].astype(bool).any() else EXIT_FAILED


_COMMANDS = {"list": _cmd_list, "run": _cmd_run, "diagram": _cmd_diagram, "analyze": _cmd_analyze,
             "demo": _cmd_demo, "sweep": _cmd_sweep, "scenarios": _cmd_scenarios}


def main(argv=None) -> int:
    """Runs the command line; returns the exit status (see the module docstring)."""
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as stop:  # --help, --version, or a usage error already printed
        return stop.code if isinstance(stop.code, int) else EXIT_USAGE
    if args.command is None:
        parser.print_help(sys.stderr)
        return EXIT_USAGE
    from .loops.simulation import SimulationDiverged

    try:
        return _COMMANDS[args.command](args)
    except CommandError as err:
        message, status = str(err), err.status
    except ValueError as err:
        message, status = _one_line(err), EXIT_USAGE
    except SimulationDiverged as err:
        message, status = _one_line(err), EXIT_FAILED
    except OSError as err:
        where = f": {err.filename}" if err.filename else ""
        message, status = f"{err.strerror or _one_line(err)}{where}", EXIT_USAGE
    except KeyboardInterrupt:
        message, status = "interrupted", 130
    except Exception as err:  # any other failure: one line, never a traceback
        message, status = f"{type(err).__name__}: {_one_line(err)}", EXIT_FAILED
    sys.stdout.flush()
    print(f"{PROG} {args.command}: error: {message}", file=sys.stderr)
    return status


if __name__ == "__main__":
    sys.exit(main())
