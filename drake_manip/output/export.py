# A figure's control structure alone: its Diagram without a long simulation, and its pictures.
"""Exports of a registered figure's block diagram.

:func:`figure_diagram` returns the Diagram of a
:class:`~drake_manip.figures.Figure` without simulating it for its full
duration: through the figure's ``diagram(**options)`` when it has one, else from
a run of :data:`PREVIEW_DURATION` seconds.  :func:`export_figure_diagram`
writes it as DOT, SVG or PNG with :mod:`drake_manip.output.graphviz`, and
:func:`figure_picture` returns the picture's bytes.
"""

from __future__ import annotations

from pathlib import Path

from .graphviz import diagram_dot, render_dot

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


def export_figure_diagram(figure, path, *, fmt: str | None = None, max_depth: int | None = 1,
                          **options) -> Path:
    """Writes the picture of ``figure``'s Diagram to ``path``.

    Args:
        figure: A :class:`~drake_manip.figures.Figure`.
        path: Output file; its suffix gives the format unless ``fmt`` does.
        fmt: "dot", "svg" or "png".
        max_depth: Levels of nested diagrams to expand (None: all).
        **options: As :func:`figure_diagram`.

    Returns:
        The written path.

    Raises:
        ValueError: An unknown format or a bad option.
    """
    path = Path(path)
    fmt = (fmt or path.suffix.lstrip(".")).lower()
    if fmt not in ("dot", "svg", "png"):
        raise ValueError(f"fmt must be 'dot', 'svg' or 'png' (or a path with that suffix), got {fmt!r}")
    data = figure_picture(figure, fmt, max_depth=max_depth, **options)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data)
    return path


def figure_picture(figure, fmt: str, *, max_depth: int | None = 1, **options) -> bytes:
    """The picture of ``figure``'s Diagram as bytes: DOT text (UTF-8), SVG or PNG.

    Args:
        figure: A :class:`~drake_manip.figures.Figure`.
        fmt: "dot", "svg" or "png".
        max_depth: Levels of nested Diagrams drawn open (None: all).
        **options: The figure's options (omega, zeta, ...), as :func:`figure_diagram` takes them.
    """
    if fmt not in ("dot", "svg", "png"):
        raise ValueError(f"fmt must be 'dot', 'svg' or 'png', got {fmt!r}")
    dot = diagram_dot(figure_diagram(figure, **options), max_depth=max_depth)
    return dot.encode() if fmt == "dot" else render_dot(dot, fmt)
