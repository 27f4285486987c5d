# The analyze command: a figure's loop linearized, its poles and margins.
"""``drake-manip analyze``: the loop analysis of :mod:`drake_manip.analysis` for a figure."""

from __future__ import annotations

import json

from .common import EXIT_OK, CommandError, find_figure, heading, figure_options, writable_dir

__all__ = ['cmd_analyze']

def cmd_analyze(args) -> int:
    """``drake-manip analyze FIG``: the figure's loop analysis, printed and written to ``--out``."""
    from ..output.loop_report import report_text, write_loop_report

    figure = find_figure(args.figure)
    if figure.diagram is None:
        raise CommandError(f"figure {figure.name} builds no Diagram without simulating")
    diagram = figure.diagram(**figure.given_options(figure_options(args)))
    out = writable_dir(args.out)
    report = write_loop_report(diagram, out, at=args.at)
    if args.format == "json":
        print(json.dumps(dict(figure=figure.name, loops=[report]), indent=2))
    else:
        print(heading(figure))
        print(report_text(report))
        print(f"wrote {out}/: {' '.join(report['files'])}")
    return EXIT_OK
