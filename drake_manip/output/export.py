# A figure's control structure alone: its Diagram without a long simulation, and its pictures.
"""Exports of a registered figure's block diagram.

:func:`figure_diagram` returns the Diagram of a
:class:`~drake_manip.figures.Figure` without simulating it for its full
duration: through the figure's ``diagram(**options)`` when it has one, else from
a run of :data:`PREVIEW_DURATION` seconds.  :func:`export_figure_diagram`
writes its picture (SVG, PNG, PDF, DOT or Mermaid) with
:mod:`drake_manip.output.graphviz`, and
:func:`leaf_system_names` lists the blocks a picture of it must show.
"""

from __future__ import annotations

from pathlib import Path

from .graphviz import diagram_picture, format_of

__all__ = ["PREVIEW_DURATION", "export_figure_diagram", "figure_diagram", "figure_picture",
           "leaf_system_names", "subsystem_names"]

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
    """The picture of ``figure``'s Diagram as bytes (see :func:`~drake_manip.output.graphviz.diagram_picture`)."""
    format_of(None, fmt)
    return diagram_picture(figure_diagram(figure, **options), fmt, style=style, depth=depth,
                           show=show)


def subsystem_names(diagram) -> list[str]:
    """Names of the systems directly inside ``diagram`` (its blocks at depth 1)."""
    return [s.get_name() for s in diagram.GetSystems()]


def leaf_system_names(diagram) -> list[str]:
    """Names of every leaf system inside ``diagram``, at any depth of nesting."""
    from pydrake.systems.framework import Diagram

    names = []
    for system in diagram.GetSystems():
        if isinstance(system, Diagram):
            names.extend(leaf_system_names(system))
        else:
            names.append(system.get_name())
    return names
