# Graphviz pictures of any Drake Diagram: DOT text, SVG and PNG through pygraphviz.
"""Graphviz export.

DOT text comes from Drake's ``GetGraphvizString``; SVG and PNG are rendered
by pygraphviz, whose wheels bundle Graphviz, so no system package is needed.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["diagram_dot", "render_dot", "save_diagram"]

_FORMATS = ("dot", "svg", "png")


def diagram_dot(diagram, *, max_depth: int | None = 1) -> str:
    """Returns the DOT text of a Drake system.

    Args:
        diagram: Any Drake System (usually a Diagram).
        max_depth: How many levels of nested diagrams to expand (None: all).
    """
    if max_depth is not None and (not isinstance(max_depth, int) or max_depth < 0):
        raise ValueError(f"max_depth must be a non-negative integer or None, got {max_depth!r}")
    if max_depth is None:
        return diagram.GetGraphvizString()
    return diagram.GetGraphvizString(max_depth=max_depth)


def render_dot(dot: str, fmt: str) -> bytes:
    """Renders DOT text to ``fmt`` ("svg" or "png") with pygraphviz."""
    if fmt not in ("svg", "png"):
        raise ValueError(f"fmt must be 'svg' or 'png', got {fmt!r}")
    import pygraphviz  # heavy; only when a picture is wanted

    graph = pygraphviz.AGraph(string=dot)
    return graph.draw(format=fmt, prog="dot")


def save_diagram(diagram, path, *, fmt: str | None = None, max_depth: int | None = 1) -> Path:
    """Writes a picture of ``diagram`` as DOT, SVG or PNG.

    Args:
        diagram: Any Drake System.
        path: Output file; its suffix gives the format unless ``fmt`` does.
        fmt: "dot", "svg" or "png".
        max_depth: Levels of nested diagrams to expand (None: all).

    Returns:
        The written path.

    Raises:
        ValueError: An unknown format or a bad ``max_depth``.
    """
    path = Path(path)
    fmt = (fmt or path.suffix.lstrip(".")).lower()
    if fmt not in _FORMATS:
        raise ValueError(f"fmt must be one of {_FORMATS} (or a path with that suffix), got {fmt!r}")
    dot = diagram_dot(diagram, max_depth=max_depth)
    path.parent.mkdir(parents=True, exist_ok=True)
    if fmt == "dot":
        path.write_text(dot)
    else:
        path.write_bytes(render_dot(dot, fmt))
    return path
