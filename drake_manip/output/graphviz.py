# Pictures of any Drake Diagram: the control structure (default) or Drake's own Graphviz dump.
"""Pictures of a Diagram, written as SVG, PNG, PDF, DOT or Mermaid.

Two styles:

- ``"control"`` (the default): the control structure as the chapter draws
  it, from :mod:`drake_manip.output.control_picture`: one block per system
  with its law, signals named on the arrows, feedback drawn back.
- ``"drake"``: Drake's own debugging picture (``GetGraphvizString``, every
  port of every system), for looking at the wiring itself.  Its plant is split
  into an output half and an input half (Drake's ``"<name>/split": "I/O"``).

pygraphviz's wheels bundle Graphviz, so no system package is needed.

Example:
    >>> save_diagram(loop.diagram, "loop.png")                    # doctest: +SKIP
    >>> save_diagram(loop.diagram, "wiring.svg", style="drake")   # doctest: +SKIP
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["FORMATS", "STYLES", "SUFFIXES", "diagram_dot", "diagram_picture", "format_of",
           "render_dot", "save_diagram"]

STYLES = ("control", "drake")
FORMATS = ("svg", "png", "pdf", "dot", "mermaid")
SUFFIXES = {".svg": "svg", ".png": "png", ".pdf": "pdf", ".dot": "dot", ".gv": "dot",
            ".mmd": "mermaid", ".mermaid": "mermaid"}
"""File suffix -> picture format."""


def diagram_dot(diagram, *, max_depth: int | None = 1, split=("plant",)) -> str:
    """Drake's own DOT text of a system (the ``"drake"`` style).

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
        fmt: "svg", "png" or "pdf".

    Returns:
        The picture's bytes.
    """
    if fmt not in ("svg", "png", "pdf"):
        raise ValueError(f"fmt must be 'svg', 'png' or 'pdf', got {fmt!r}")
    from .fontconfig import quiet_pygraphviz

    pygraphviz = quiet_pygraphviz()  # heavy; only when a picture is wanted

    graph = pygraphviz.AGraph(string=dot)
    return graph.draw(format=fmt, prog="dot")


def format_of(path=None, fmt: str | None = None) -> str:
    """The picture format named by ``fmt``, else by the suffix of ``path``.

    Raises:
        ValueError: An unknown format or suffix, or a ``fmt`` the suffix contradicts.
    """
    suffix = Path(path).suffix.lower() if path is not None else ""
    by_suffix = SUFFIXES.get(suffix)
    if fmt is not None:
        fmt = str(fmt).lower()
        if fmt not in FORMATS:
            raise ValueError(f"fmt must be one of {FORMATS}, got {fmt!r}")
        if by_suffix is not None and by_suffix != fmt:
            raise ValueError(f"fmt {fmt!r} contradicts the suffix of {str(path)!r} ({by_suffix})")
        return fmt
    if by_suffix is None:
        known = ", ".join(SUFFIXES)
        raise ValueError(f"cannot tell the picture format of {str(path)!r}: "
                         f"its suffix must be one of {known} (or name the format)")
    return by_suffix


def diagram_picture(diagram, fmt: str, *, style: str = "control", depth: int | None = 1,
                    show=()) -> bytes:
    """The picture of ``diagram`` as bytes in ``fmt``.

    Args:
        diagram: A Drake Diagram.
        fmt: "svg", "png", "pdf", "dot" or "mermaid" (the control style only).
        style: "control" (the control structure) or "drake" (Drake's own picture).
        depth: Levels of nested Diagrams expanded (None: all).
        show: Control style: hidden kinds to draw, some of "logs", "scene", "wiring".

    Raises:
        ValueError: An unknown format or style, or a bad ``depth`` or ``show``.
    """
    from .control_picture import render

    if style not in STYLES:
        raise ValueError(f"style must be one of {STYLES}, got {style!r}")
    fmt = format_of(None, fmt)
    if style == "control":
        return render(diagram, fmt, depth=depth, show=show)
    if fmt == "mermaid":
        raise ValueError("the 'drake' style has no Mermaid form; use style='control'")
    if show:
        raise ValueError("show applies to the 'control' style only")
    dot = diagram_dot(diagram, max_depth=depth)
    return dot.encode() if fmt == "dot" else render_dot(dot, fmt)


def save_diagram(diagram, path, *, fmt: str | None = None, style: str = "control",
                 depth: int | None = 1, show=()) -> Path:
    """Writes a picture of ``diagram``.

    Args:
        diagram: A Drake Diagram.
        path: Output file; its suffix (.svg, .png, .pdf, .dot, .mmd) gives the
            format unless ``fmt`` does.
        fmt: "svg", "png", "pdf", "dot" or "mermaid".
        style: "control" or "drake" (see :func:`diagram_picture`).
        depth: Levels of nested Diagrams expanded (None: all).
        show: Hidden kinds to draw (control style): "logs", "scene", "wiring".

    Returns:
        The written path.

    Raises:
        ValueError: An unknown format or suffix (nothing is written), a bad style,
            ``depth`` or ``show``.
    """
    path = Path(path)
    data = diagram_picture(diagram, format_of(path, fmt), style=style, depth=depth, show=show)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data)
    return path
