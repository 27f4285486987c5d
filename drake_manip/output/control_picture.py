# The chapter's block diagrams drawn as the chapter draws them: a control-structure picture of a Diagram.
"""Signal-flow pictures of any Drake Diagram.

:func:`control_diagram` draws the :class:`~drake_manip.output.diagram_topology.Topology`
of a Diagram with pygraphviz, as control textbooks draw block diagrams:

- one block per system, titled by its name, with the law and equation number
  of the library's blocks on a second line (its class is the SVG tooltip);
  the MultibodyPlant is one block showing only its connected ports;
- one arrow per connection, labelled with the signal's name and width
  (``x [4]``, ``tau [2]``, ``f'``); a signal that goes to several blocks
  leaves its source once and branches at a point (a take-off point, also
  where a feedback signal turns back);
- references on the left, the plant on the right, and the feedback signals
  drawn as arrows running back, so that every loop of the Diagram is a loop
  of the picture; on a first layout each feedback is routed around the
  outside (above for a block above the plant, else below), several into one
  block enter it side by side, and the plant's outputs are ordered as their
  signals run, so that loops do not cross; a disturbance (an ``applied_*``
  input) enters the plant above its actuation;
- composite controllers expanded as a cluster titled by their name.

:func:`render` turns the picture into SVG, PNG, PDF or DOT bytes, and
:func:`mermaid` writes it as Mermaid text (rendered by GitHub Markdown and
Jupyter).

Example:
    >>> graph = control_diagram(diagram)              # doctest: +SKIP
    >>> render(diagram, "png")[:4]                     # doctest: +SKIP
    b'\\x89PNG'
"""

from __future__ import annotations

from html import escape

from .diagram_topology import control_topology

__all__ = ["FORMATS", "control_diagram", "mermaid", "render"]

FORMATS = ("svg", "png", "pdf", "dot", "mermaid")
"""Formats :func:`render` writes."""

_FONT = "Helvetica"
_FILL = {"block": "#eef3fb", "plant": "#fcefdc"}
_PNG_DPI = 110


def control_diagram(diagram, *, depth: int | None = 1, show=()):
    """The control-structure picture of ``diagram`` as a ``pygraphviz.AGraph``.

    Every node has a ``kind`` attribute ("block", "plant", "bar", "terminal"
    or "junction") and blocks a ``title``; every edge has ``signal_from`` and
    ``signal_to`` (``block:port`` in the direction the signal flows, one side
    empty at a branch point), whatever way it is drawn.

    Args:
        diagram: A Drake Diagram.
        depth: Levels of nested Diagrams drawn as clusters (0: none, None: all).
        show: Hidden kinds to draw: some of "logs", "scene", "wiring".

    Raises:
        ValueError: A bad ``depth`` or ``show``.
    """
    topology = control_topology(diagram, depth=depth, show=show)
    graph = _graph(topology)
    sides = _feedback_sides(graph)
    orders = _plant_output_orders(graph, topology) if sides else {}
    return _graph(topology, sides, orders) if sides else graph


def _graph(topology, sides=None, orders=None):
    """The picture of ``topology``.

    ``sides`` maps feedback edge keys to where they enter their block,
    ``orders`` a plant's id to its drawn outputs top to bottom.
    """
    from .fontconfig import quiet_pygraphviz

    pygraphviz = quiet_pygraphviz()

    graph = pygraphviz.AGraph(directed=True, strict=False, name="control")
    graph.graph_attr.update(rankdir="LR", label=_html_label(topology.title, None, 14),
                            labelloc="t", fontname=_FONT, nodesep="0.35", ranksep="0.45",
                            newrank="true", splines="spline", pad="0.2")
    graph.node_attr.update(fontname=_FONT, fontsize="11", shape="plain")
    graph.edge_attr.update(fontname=_FONT, fontsize="10", arrowsize="0.7", color="#303030",
                           penwidth="1.1")
    parents = {None: graph}
    for cluster in topology.clusters:
        parent = parents[cluster.parent]
        parents[cluster.id] = parent.add_subgraph(
            name=f"cluster_{len(parents)}", label=_html_label(cluster.title, cluster.law, 11),
            style="rounded,dashed", color="#7a7a7a", fontname=_FONT, tooltip=cluster.tooltip,
            labeljust="l")
    for block in topology.blocks:
        parents[block.cluster].add_node(block.id, **_node_attrs(block, (orders or {}).get(block.id)))
    references = _references(topology)
    if references:
        graph.add_subgraph(references, name="references", rank="min")
    sinks = [b.id for b in topology.blocks if b.kind == "block" and b.system is not None
             and b.system.num_output_ports() == 0]
    if sinks:
        graph.add_subgraph(sinks, name="sinks", rank="max")
    _add_signals(graph, topology, parents, sides or {})
    return graph


#: Where feedback edges into one block enter it, innermost route first: from below, from above.
_BELOW = {1: ("s",), 2: ("se", "sw"), 3: ("se", "s", "sw")}
_ABOVE = {1: ("n",), 2: ("ne", "nw"), 3: ("ne", "n", "nw")}


def _feedback_sides(graph) -> dict:
    """The side each feedback edge enters its block from, chosen on a layout of ``graph``.

    A block whose middle is drawn above the plant's takes its feedback from
    above, any other from below, so that the loop runs around the outside of the
    picture.  Several feedback edges into one block enter it side by side,
    the one taken off highest innermost, so that they nest
    instead of crossing where they meet.
    """
    backs = [e for e in graph.edges() if e.attr.get("dir") == "back"]
    plants = [n for n in graph.nodes() if n.attr["kind"] == "plant"]
    if not backs or not plants:
        return {}
    graph.layout(prog="dot")

    def box(name):
        node = graph.get_node(name)
        y = float(node.attr["pos"].split(",")[1])
        half = 36.0 * float(node.attr["height"])  # inches -> points, half height
        return y - half, y, y + half

    plant_middle = max(box(p)[1] for p in plants)
    into, sides = {}, {}
    for e in backs:
        into.setdefault(e[0], []).append(e)
    for head, edges in into.items():
        above = box(head)[1] > plant_middle
        edges.sort(key=lambda e: box(e[1])[1], reverse=True)  # take-off points top to bottom
        for i, e in enumerate(edges):
            entries = (_ABOVE if above else _BELOW).get(len(edges))
            sides[e.key] = entries[i] if entries else ("n" if above else "s")
    return sides


def _references(topology) -> list:
    """Top-level blocks without inputs that do not enter a plant directly: the left column."""
    kinds = {b.id: b.kind for b in topology.blocks}
    fed = {s.target for s in topology.signals}
    into_plant = {s.source for s in topology.signals if kinds[s.target] == "plant"}
    return [b.id for b in topology.blocks if b.cluster is None and b.kind in ("block", "terminal")
            and b.id not in fed and b.id not in into_plant
            and any(s.source == b.id for s in topology.signals)]


def _plant_output_orders(graph, topology) -> dict:
    """Each plant's drawn outputs, top to bottom as their signals run on a layout of ``graph``.

    The output a signal takes upwards is drawn above the one it takes
    downwards, so that the signals leaving the plant do not cross.
    """
    def height(name):
        return float(graph.get_node(name).attr["pos"].split(",")[1])

    orders = {}
    for block in topology.blocks:
        if block.kind != "plant" or len(block.outputs) < 2:
            continue
        ends = {}
        for e in graph.edges():
            source = e.attr["signal_from"]
            if source.rsplit(":", 1)[0] == block.id:
                far = e[0] if e[1] == block.id else e[1]
                ends.setdefault(int(source.rsplit(":", 1)[1]), []).append(height(far))
        orders[block.id] = sorted(block.outputs, key=lambda i: (-max(ends.get(i, [0.0])), i))
    return orders


def _add_signals(graph, topology, parents, sides):
    blocks = {b.id: b for b in topology.blocks}
    fans = {}
    for signal in topology.signals:
        fans.setdefault((signal.source, signal.source_port), []).append(signal)
    for (source, port), signals in fans.items():
        tail = _port(blocks[source], "o", port)
        if len(signals) == 1 and not signals[0].back:
            s = signals[0]
            _edge(graph, s.source, tail, s.target, _entry(blocks[s.target], s),
                  s.back, label=s.label, tooltip=s.label, signal_from=f"{source}:{port}",
                  signal_to=f"{s.target}:{s.target_port}")
            continue
        junction = f"{source}:{port}:branch"
        clusters = {blocks[s.target].cluster for s in signals} | {blocks[source].cluster}
        home = parents[clusters.pop()] if len(clusters) == 1 else graph
        home.add_node(junction, kind="junction", shape="point", width="0.07", label="",
                      tooltip=signals[0].label)
        _edge(graph, source, tail, junction, "c", False, label=signals[0].label,
              tooltip=signals[0].label,
              signal_from=f"{source}:{port}", signal_to="", arrowhead="none")
        for s in signals:
            entry = sides.get(f"{junction}>{s.target}:{s.target}:{s.target_port}", _entry(blocks[s.target], s))
            _edge(graph, junction, "c", s.target, entry,
                  s.back, signal_from="", signal_to=f"{s.target}:{s.target_port}",
                  tooltip=s.label)


def _edge(graph, tail, tailport, head, headport, back, **attrs):
    """Adds the edge tail -> head.

    A feedback edge is added head -> tail and drawn with ``dir=back``, so that
    the layout keeps the head left of the tail (its ``headport`` is :func:`_entry`).
    """
    key = f"{tail}>{head}:{attrs.get('signal_to')}"
    if back:
        graph.add_edge(head, tail, key=key, tailport=headport or "s", headport=tailport or "e", dir="back",
                       **attrs)
    else:
        graph.add_edge(tail, head, key=key, tailport=tailport or "e", headport=headport or "w",
                       **attrs)


def _entry(block, signal) -> str:
    """Where ``signal`` enters ``block``: its input port, or from below when it runs back."""
    if signal.back:
        return "s"
    return _port(block, "i", signal.target_port)


def _port(block, side, index) -> str:
    """The port of ``block`` an edge attaches to: its cell when it has several on that side."""
    compass = "w" if side == "i" else "e"
    if block.kind == "bar":
        system = block.system
        many = (system.num_input_ports() if side == "i" else system.num_output_ports()) > 1
    else:
        many = block.kind == "plant" or len(block.inputs if side == "i" else block.outputs) > 1
    return f"{side}{index}:{compass}" if many else compass


def _node_attrs(block, outputs=None) -> dict:
    attrs = dict(kind=block.kind, title=block.title, tooltip=block.tooltip)
    if block.kind == "terminal":
        attrs.update(shape="cds", label=block.title, style="filled", fillcolor="#ffffff",
                     fontsize="10", margin="0.05")
        return attrs
    if block.kind == "bar":
        attrs.update(label=_bar_label(block), tooltip=f"{block.title} ({block.tooltip})")
        return attrs
    attrs["label"] = _block_label(block, outputs)
    return attrs


def _block_label(block, outputs=None) -> str:
    plant = block.kind == "plant"
    cells = []
    for side, ports in (("i", block.inputs), ("o", block.outputs)):
        if not ports or not (plant or len(ports) > 1):
            cells.append("")
            continue
        rows = []
        if plant and side == "i":
            ports = _plant_input_order(block.system, ports)
        elif plant and outputs:
            ports = outputs
        for index in ports:
            text = ""
            if plant:
                port = (block.system.get_input_port(index) if side == "i"
                        else block.system.get_output_port(index))
                text = f'<FONT POINT-SIZE="9" COLOR="#555555">{escape(port.get_name(), quote=False)}</FONT>'
            rows.append(f'<TR><TD PORT="{side}{index}" HEIGHT="18" ALIGN="{"LEFT" if side == "i" else "RIGHT"}">'
                        f"{text}</TD></TR>")
        cells.append('<TD><TABLE BORDER="0" CELLBORDER="0" CELLSPACING="0" CELLPADDING="1">'
                     + "".join(rows) + "</TABLE></TD>")
    title = _title_cell(block.title, None if _law_in_name(block) else block.law, plant)
    fill = _FILL["plant" if plant else "block"]
    return (f'<<TABLE BORDER="1" CELLBORDER="0" CELLSPACING="0" CELLPADDING="4" STYLE="ROUNDED" '
            f'BGCOLOR="{fill}" COLOR="#2b4a7a"><TR>{cells[0]}{title}{cells[1]}</TR></TABLE>>')


def _plant_input_order(plant, ports) -> list:
    """The plant's drawn inputs top to bottom: applied forces (disturbances) above the actuation.

    A disturbance drawn above the loop then enters the plant from the top
    without crossing the actuation coming from the controller below it.
    """
    return sorted(ports, key=lambda i: (not plant.get_input_port(i).get_name().startswith("applied_"), i))


def _law_in_name(block) -> bool:
    """Whether the block's name already states a law (an equation, or the law's number)."""
    if not block.law or " = " in block.title:
        return True
    number = block.law.rsplit("  ", 1)[-1] if "  (" in block.law else None
    return block.law in block.title or bool(number and number in block.title)


def _title_cell(title, law, bold) -> str:
    text = escape(title, quote=False)
    text = f"<B>{text}</B>" if bold else text
    if law:
        text += f'<BR/><FONT POINT-SIZE="9" COLOR="#333333">{escape(law, quote=False)}</FONT>'
    return f'<TD CELLPADDING="6">{text}</TD>'


def _bar_label(block) -> str:
    system = block.system
    many_in = system.num_input_ports() > 1
    count = system.num_input_ports() if many_in else system.num_output_ports()
    side = "i" if many_in else "o"
    rows = "".join(f'<TR><TD PORT="{side}{k}" WIDTH="5" HEIGHT="16" BGCOLOR="black"></TD></TR>'
                   for k in range(count))
    return f'<<TABLE BORDER="0" CELLBORDER="0" CELLSPACING="0" CELLPADDING="0">{rows}</TABLE>>'


def _html_label(title, law, size) -> str:
    text = f'<FONT POINT-SIZE="{size}">{escape(title, quote=False)}</FONT>'
    if law:
        text += f'<BR/><FONT POINT-SIZE="9">{escape(law, quote=False)}</FONT>'
    return f"<{text}>"


def render(diagram, fmt: str, *, depth: int | None = 1, show=()) -> bytes:
    """The picture of ``diagram`` as bytes.

    Args:
        diagram: A Drake Diagram.
        fmt: One of :data:`FORMATS`: "svg" (with tooltips), "png", "pdf",
            "dot" (the DOT text) or "mermaid" (Mermaid flowchart text).
        depth, show: As :func:`control_diagram`.

    Raises:
        ValueError: An unknown format, a bad ``depth`` or ``show``.
    """
    fmt = str(fmt).lower()
    if fmt not in FORMATS:
        raise ValueError(f"fmt must be one of {FORMATS}, got {fmt!r}")
    if fmt == "mermaid":
        return mermaid(diagram, depth=depth, show=show).encode()
    graph = control_diagram(diagram, depth=depth, show=show)
    if fmt == "dot":
        return graph.string().encode()
    if fmt == "png":
        graph.graph_attr["dpi"] = str(_PNG_DPI)
    return graph.draw(format=fmt, prog="dot")


def mermaid(diagram, *, depth: int | None = 1, show=()) -> str:
    """The picture of ``diagram`` as a Mermaid flowchart (left to right).

    Blocks and clusters as :func:`control_diagram` draws them; each signal is
    one labelled arrow.

    Args:
        diagram: A Drake Diagram.
        depth, show: As :func:`control_diagram`.
    """
    topology = control_topology(diagram, depth=depth, show=show)
    ids = {b.id: f"b{k}" for k, b in enumerate(topology.blocks)}
    cids = {c.id: f"c{k}" for k, c in enumerate(topology.clusters)}
    lines = ["---", f"title: {_mermaid_text(topology.title)}", "---", "flowchart LR"]

    def emit(cluster, indent):
        for c in topology.clusters:
            if c.parent == cluster:
                lines.append(f'{indent}subgraph {cids[c.id]}["{_mermaid_text(c.title)}"]')
                emit(c.id, indent + "  ")
                lines.append(f"{indent}end")
        for b in topology.blocks:
            if b.cluster == cluster:
                lines.append(f"{indent}{ids[b.id]}{_mermaid_node(b)}")

    emit(None, "  ")
    for s in topology.signals:
        lines.append(f'  {ids[s.source]} -->|"{_mermaid_text(s.label)}"| {ids[s.target]}')
    return "\n".join(lines) + "\n"


def _mermaid_node(block) -> str:
    if block.kind == "bar":
        return '[" "]'
    text = _mermaid_text(block.title)
    if block.law and not _law_in_name(block):
        text += "<br/><small>" + _mermaid_text(block.law) + "</small>"
    if block.kind == "terminal":
        return f'>"{text}"]'
    return f'("{text}")' if block.kind == "plant" else f'["{text}"]'


def _mermaid_text(text: str) -> str:
    return escape(text, quote=False).replace('"', "#quot;")
