# A figure's control structure alone: its Diagram without a long simulation, and its pictures.
"""Exports of a registered figure's block diagram.

:func:`figure_diagram` returns the Diagram of a
:class:`~drake_manip.figures.Figure` without simulating it for its full
duration: through the figure's ``diagram(**options)`` when it has one, else from
a run of :data:`PREVIEW_DURATION` seconds.  :func:`export_figure_diagram`
writes its picture (SVG, PNG, PDF, DOT or Mermaid) with
:mod:`drake_manip.output.graphviz`, and :func:`figure_picture` returns the
picture's bytes.
"""

from __future__ import annotations

from pathlib import Path

from .graphviz import diagram_picture, format_of

__all__ = ["PREVIEW_DURATION", "export_figure_diagram", "figure_diagram", "figure_picture"]

PREVIEW_DURATION = 0.01
"""Simulated time [s] of the run that yields a figure's Diagram when it has no ``build``."""


def figure_diagram(figure, **options):
    """The Diagram of ``figure``, built with ``options``.

    Args:
        figure: A :class:`~drake_manip.figures.Figure`.
        **options: ``omega``, ``zeta``, ``period``, ``model`` where the figure
            takes them (None values are ignored).

    Returns:
        The Diagram the figure's picture shows.

    Raises:
        ValueError: An option the figure does not take, or one the figure rejects.
    """
    given = figure.given_options(options)
    if figure.diagram is not None:
        return figure.diagram(**given)
    duration = min(PREVIEW_DURATION, figure.default_duration)
    return figure.run(duration=duration, **given).diagram


def export_figure_diagram(figure, path, *, fmt: str | None = None, style: str = "control",
                          depth: int | None = 1, show=(), **options) -> Path:
    """Writes the picture of ``figure``'s Diagram to ``path``.

    Args:
        figure: A :class:`~drake_manip.figures.Figure`.
        path: Output file; its suffix (.svg, .png, .pdf, .dot, .mmd) gives the
            format unless ``fmt`` does.
        fmt: "svg", "png", "pdf", "dot" or "mermaid".
        style: "control" (the control structure) or "drake" (Drake's own picture).
        depth: Levels of nested Diagrams expanded (None: all).
        show: Hidden kinds to draw: some of "logs", "scene", "wiring".
        **options: As :func:`figure_diagram`.

    Returns:
        The written path.

    Raises:
        ValueError: An unknown format or suffix (nothing is written), or a bad option.
    """
    path = Path(path)
    data = figure_picture(figure, format_of(path, fmt), style=style, depth=depth, show=show,
                          **options)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data)
    return path


def figure_picture(figure, fmt: str, *, style: str = "control", depth: int | None = 1, show=(),
                   **options) -> bytes:
    """The picture of ``figure``'s Diagram as bytes.

    Args:
        figure: A :class:`~drake_manip.figures.Figure`.
        fmt: "svg", "png", "pdf", "dot" or "mermaid".
        style: "control" (the chapter's block diagram) or "drake" (Drake's own picture).
        depth: Levels of nested Diagrams drawn open (None: all).
        show: Hidden kinds of block to draw anyway, e.g. ("logs", "scene").
        **options: The figure's options (omega, zeta, ...), as :func:`figure_diagram` takes them.
    """
    format_of(None, fmt)
    return diagram_picture(figure_diagram(figure, **options), fmt, style=style, depth=depth,
                           show=show)
