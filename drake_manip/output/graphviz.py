# Graphviz pictures of any Drake Diagram: DOT text, SVG and PNG through pygraphviz.
"""Graphviz export.

DOT text comes from Drake's ``GetGraphvizString``; SVG and PNG are rendered
by pygraphviz, whose wheels bundle Graphviz, so no system package is needed.

A closed loop reads like the chapter's block diagrams when the plant's outputs
are drawn on the left and its inputs on the right, so that the signals flow
from the plant through the controller back to the plant: by default the
subsystem named ``plant`` is split that way (Drake's ``"<name>/split": "I/O"``
Graphviz option).
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["diagram_dot", "render_dot", "save_diagram"]

_FORMATS = ("dot", "svg", "png")


def diagram_dot(diagram, *, max_depth: int | None = 1, split=("plant",)) -> str:
    """Returns the DOT text of a Drake system.

    Args:
        diagram: Any Drake System (usually a Diagram).
        max_depth: How many levels of nested diagrams to expand (None: all).
        split: Names of subsystems whose input and output ports are drawn as
            two separate boxes (names that are not subsystems are ignored).
    """
    if max_depth is not None and (not isinstance(max_depth, int) or max_depth < 0):
        raise ValueError(f"max_depth must be a non-negative integer or None, got {max_depth!r}")
    if isinstance(split, str):
        raise ValueError(f"split must be a sequence of system names, got the string {split!r}")
    options = {f"{name}/split": "I/O" for name in split if _has_subsystem(diagram, name)}
    if max_depth is None:
        return diagram.GetGraphvizString(options=options)
    return diagram.GetGraphvizString(max_depth=max_depth, options=options)


def _has_subsystem(diagram, name: str) -> bool:
    has = getattr(diagram, "HasSubsystemNamed", None)
    return bool(has and has(name))


def render_dot(dot: str, fmt: str) -> bytes:
    """Renders DOT text with pygraphviz's ``dot``.

    Args:
        dot: Graphviz DOT text (e.g. from :func:`diagram_dot`).
        fmt: "svg" or "png".

    Returns:
        The picture's bytes.
    """
    if fmt not in ("svg", "png"):
        raise ValueError(f"fmt must be 'svg' or 'png', got {fmt!r}")
    import pygraphviz  # heavy; only when a picture is wanted

    graph = pygraphviz.AGraph(string=dot)
    return graph.draw(format=fmt, prog="dot")


def save_diagram(diagram, path, *, fmt: str | None = None, max_depth: int | None = 1,
                 split=("plant",)) -> Path:
    """Writes a picture of ``diagram`` as DOT, SVG or PNG.

    Args:
        diagram: Any Drake System.
        path: Output file; its suffix gives the format unless ``fmt`` does.
        fmt: "dot", "svg" or "png".
        max_depth: Levels of nested diagrams to expand (None: all).
        split: Subsystems drawn with inputs and outputs apart (see :func:`diagram_dot`).

    Returns:
        The written path.

    Raises:
        ValueError: An unknown format or a bad ``max_depth``.
    """
    path = Path(path)
    fmt = (fmt or path.suffix.lstrip(".")).lower()
    if fmt not in _FORMATS:
        raise ValueError(f"fmt must be one of {_FORMATS} (or a path with that suffix), got {fmt!r}")
    dot = diagram_dot(diagram, max_depth=max_depth, split=split)
    path.parent.mkdir(parents=True, exist_ok=True)
    if fmt == "dot":
        path.write_text(dot)
    else:
        path.write_bytes(render_dot(dot, fmt))
    return path
