# The figure commands: list, run, diagram and demo.
"""``drake-manip list``, ``run``, ``diagram`` and ``demo``: the chapter's figures."""

from __future__ import annotations

import math
import os
import sys
from pathlib import Path

from .common import (EXIT_FAILED, EXIT_OK, CommandError, comparison_line, find_entry, find_figure, heading,
                     note_lines, one_line, figure_options, Progress, wall_time_limit, writable_dir)
from .study_commands import demo_studies

__all__ = ['cmd_demo', 'cmd_diagram', 'cmd_list', 'cmd_run', 'figures_markdown', 'criterion', 'format_suffix', 'table_lines']

def figures_markdown(figures=None) -> str:
    """The Markdown table of the figures (the one README.md shows).

    Args:
        figures: The figures to list (default: every figure of the catalogue).
    """
    if figures is None:
        from .. import figures as registry

        figures = registry.catalogue()
    lines = ["| Figure | Name | Section | Equations | What it shows |",
             "|---|---|---|---|---|"]
    for f in figures:
        eqs = ", ".join(f"({e})" for e in f.equations)
        lines.append(f"| {f.number} | `{f.name}` | {f.section} | {eqs} | {f.title} |")
    return "\n".join(lines) + "\n"


def cmd_list(args) -> int:
    """``drake-manip list``: every figure, as text or a Markdown table (no figure is imported)."""
    from .. import figures

    figs = figures.catalogue()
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
        opts = " ".join(figures.OPTIONS[o].flag for o in f.options) or "none"
        print(f"{'':<{width}}  section {f.section}; equations {eqs}; options {opts}; "
              f"default duration {f.default_duration:g} s (at least {f.min_duration:g} s)")
    return EXIT_OK


def cmd_run(args) -> int:
    """``drake-manip run FIG``: simulates one figure, writes its files, prints its table.

    Every check (the figure, its options and their ranges, the duration, the output folder)
    comes before anything runs or is created.
    """
    entry = find_entry(args.figure)  # refusals read the catalogue: nothing is imported or built
    options = entry.given_options(figure_options(args))
    duration = entry.check_duration(args.duration)
    out = writable_dir(args.out, create=False)
    from ..output.plot_worker import PlotWorker

    # One BLAS thread (unless the user chose), in a process whose numpy is still to start: a
    # figure's matrices are at most 14 x 14, and the thread pools numpy starts in this process
    # and in the plot worker spin about 0.1 s of CPU each, taken from the other on 2 cores.
    if "numpy" not in sys.modules:
        os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    worker = PlotWorker.start()  # imports matplotlib while this process imports Drake and simulates
    try:
        from ..figures.runner import run_figure, write_figure

        figure = find_figure(args.figure)
        with wall_time_limit(args.max_wall_time):
            output = run_figure(figure, None, duration=duration, **options)
        folder = out / figure.name
        files = write_figure(figure, output.run, folder, analysis=args.analysis, csv=args.csv,
                             plot_worker=worker)
    finally:
        if worker is not None:
            worker.close()
    written = [f"csv/{k[4:]}/" if k.startswith("csv:") else Path(p).name for k, p in files.items()]
    print(heading(figure))
    for c in output.run.comparisons:
        print("  " + comparison_line(c))
    for line in note_lines(output.run):
        print("  " + line)
    print(f"wrote {folder}/: {' '.join(written)} (simulated in {output.seconds:.2f} s)")
    return EXIT_OK if all(c.agrees for c in output.run.comparisons) else EXIT_FAILED


def cmd_diagram(args) -> int:
    """``drake-manip diagram FIG``: the figure's picture, written or printed."""
    from ..output.export import figure_picture
    from ..output.graphviz import format_of

    figure = find_figure(args.figure)
    fmt, path = args.format, None
    if args.out != "-":
        path = Path(args.out) if args.out else Path(f"{figure.name}{format_suffix(fmt or 'svg')}")
        if path.is_dir():
            path = path / f"{figure.name}{format_suffix(fmt or 'svg')}"
        try:
            fmt = format_of(path, fmt)
        except ValueError as err:
            raise CommandError(f"--out: {err}") from None
    fmt = fmt or "svg"
    data = figure_picture(figure, fmt, style=args.style, depth=args.depth, show=args.show,
                          **figure_options(args))
    if args.out == "-":
        sys.stdout.flush()
        sys.stdout.buffer.write(data)
        sys.stdout.buffer.flush()
        return EXIT_OK
    from .._files import atomic_write_bytes

    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_bytes(path, data)
    except OSError as err:
        raise CommandError(f"cannot write {str(path)!r}: {err.strerror or err}") from None
    print(f"wrote {path} ({fmt})")
    return EXIT_OK


def format_suffix(fmt: str) -> str:
    """The file suffix of a picture format (``mermaid`` is ``.mmd``)."""
    return ".mmd" if fmt == "mermaid" else f".{fmt}"


def criterion(comparison) -> str:
    """How a comparison is judged: ``<`` or ``>`` (measured against predicted) or ``~ tol``.

    A relation ``"="`` reads as the tolerance relative to the prediction (``~ 1 %``), or as
    the absolute tolerance (``~ 1e-06``) when the prediction is zero.
    """
    if comparison.relation in ("<", ">"):
        return comparison.relation
    predicted = abs(float(comparison.predicted))
    if predicted > 0 and math.isfinite(predicted):
        return f"~ {100.0 * comparison.tolerance / predicted:.2g} %"
    return f"~ {comparison.tolerance:.2g}"


def table_lines(rows) -> list[str]:
    """The summary table's lines: figure, quantity, predicted, criterion, measured, agrees.

    The criterion is the relation the measured value must have to the predicted one.
    """
    head = ("figure", "quantity", "predicted", "criterion", "measured", "agrees")
    cells = [head] + [tuple(r) for r in rows]
    w = [max(len(c[i]) for c in cells) for i in range(6)]

    def line(c):
        return (f"{c[0]:<{w[0]}}  {c[1]:<{w[1]}}  {c[2]:>{w[2]}}  {c[3]:^{w[3]}}  "
                f"{c[4]:>{w[4]}}  {c[5]}").rstrip()

    return [line(head), "  ".join("-" * x for x in w)] + [line(c) for c in cells[1:]]


def cmd_demo(args) -> int:
    """``drake-manip demo``: every figure (and the studies), the table and the gallery."""
    from .. import figures
    from ..figures.runner import run_figure
    from ..output.gallery import write_gallery

    figs = [find_figure(n) for n in args.figures] if args.figures else figures.all_figures()
    out = writable_dir(args.out)
    if not figs:
        raise CommandError("no figures are registered", EXIT_FAILED)
    progress = Progress(len(figs))
    rows, failed, written, notes = [], [], [], []
    for i, figure in enumerate(figs):
        progress.show(i, f"running {figure.name}")
        try:
            with wall_time_limit(args.max_wall_time):
                output = run_figure(figure, out)
        except Exception as err:  # one figure's failure is reported, the others still run
            failed.append(figure.name)
            rows.append((figure.name, f"failed: {type(err).__name__}: {one_line(err)}",
                         "-", "-", "-", "NO"))
            continue
        written.append(figure.name)
        notes.extend(f"{figure.name}: {line}" for line in note_lines(output.run))
        if not output.run.comparisons:
            rows.append((figure.name, "(no prediction to compare)", "-", "-", "-", "-"))
        for c in output.run.comparisons:
            rows.append((figure.name, c.quantity, f"{c.predicted:.6g}", criterion(c),
                         f"{c.measured:.6g}", "yes" if c.agrees else "NO"))
    progress.finish()
    for line in table_lines(rows):
        print(line)
    for line in notes:
        print(line)
    compared = [r for r in rows if r[5] in ("yes", "NO") and not r[1].startswith("failed:")]
    met = sum(r[5] == "yes" for r in compared)
    print(f"{met} of {len(compared)} predictions met; {len(written)} of {len(figs)} figures ran"
          + (f" (failed: {', '.join(failed)})" if failed else ""))
    studies_ok = True
    if args.studies and not args.figures:  # the whole demo: also the studies page
        studies_ok = demo_studies(out)
    if written:
        print(f"gallery: {write_gallery(out, names=written)}")
    return EXIT_OK if not failed and met == len(compared) and studies_ok else EXIT_FAILED
