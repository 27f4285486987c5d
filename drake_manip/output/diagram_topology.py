# The control structure of a Drake Diagram: its blocks, its signals and which of them run back.
"""The blocks and signals a control-structure picture draws.

:func:`control_topology` reads a Diagram's topology (``GetSystems()``,
``connection_map()``, the exported-port locators of nested Diagrams, port
names and sizes) and returns a :class:`Topology`:

- one :class:`Block` per drawn system: leaf systems, the MultibodyPlant as
  one block, collapsed sub-Diagrams; Multiplexers and Demultiplexers are
  drawn as bars (``kind="bar"``), exported ports of the top Diagram as
  terminals;
- one :class:`Signal` per connection between drawn blocks, traced through
  the ports of expanded sub-Diagrams and through hidden pass-throughs;
- the expanded sub-Diagrams as :class:`Cluster` s;
- which signals run back (``Signal.back``): the feedback edges of a depth-first
  walk from the references, so that a picture can draw them right to left.

Hidden unless named in ``show``: ``"logs"`` (VectorLogSink), ``"scene"``
(the SceneGraph and its geometry wiring), ``"wiring"`` (PassThrough).
Unconnected and zero-size ports are never drawn.

Example:
    >>> topology = control_topology(diagram)            # doctest: +SKIP
    >>> sorted(b.title for b in topology.blocks if b.kind == "block")  # doctest: +SKIP
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .block_laws import class_name, law_of, signal_name, type_path

__all__ = ["SHOWABLE", "Block", "Cluster", "Signal", "Topology", "check_depth", "check_show",
           "control_topology", "feedback_path"]

SHOWABLE = ("logs", "scene", "wiring")
"""What ``show`` may bring back: log sinks, the SceneGraph, pass-throughs."""

_HIDDEN = {"logs": ("VectorLogSink",), "scene": ("SceneGraph",), "wiring": ("PassThrough",)}
_BARS = ("Multiplexer", "Demultiplexer")


@dataclass
class Block:
    """One drawn block.

    Args:
        id: Unique node id (the system's path of names).
        title: The system's name.
        law: Its law with the equation number, or None.
        kind: "block", "plant", "bar" (Multiplexer, Demultiplexer) or "terminal".
        tooltip: Its class (``module.Class``).
        cluster: Id of the expanded sub-Diagram it is drawn in, or None.
        system: The Drake system (None for a terminal).
        inputs, outputs: Indices of its drawn (connected) input and output ports.
    """

    id: str
    title: str
    law: str | None
    kind: str
    tooltip: str
    cluster: str | None = None
    system: object = None
    inputs: list = field(default_factory=list)
    outputs: list = field(default_factory=list)


@dataclass
class Cluster:
    """An expanded sub-Diagram: its id, its name, its law and the cluster it is drawn in."""

    id: str
    title: str
    law: str | None
    parent: str | None
    tooltip: str


@dataclass
class Signal:
    """One connection between drawn blocks.

    Args:
        source, source_port: The block and output port index it leaves.
        target, target_port: The block and input port index it enters.
        label: The signal's name and width, e.g. ``tau [2]``.
        back: Whether it runs back (a feedback edge).
    """

    source: str
    source_port: int
    target: str
    target_port: int
    label: str
    back: bool = False


@dataclass
class Topology:
    """What :func:`control_topology` returns: blocks, signals, clusters, the Diagram's name."""

    title: str
    blocks: list
    signals: list
    clusters: list

    def block(self, block_id: str) -> Block:
        """The block with id ``block_id``."""
        return {b.id: b for b in self.blocks}[block_id]


def check_depth(depth):
    """``depth`` checked: a non-negative integer or None (expand all).

    Raises:
        ValueError: Anything else, naming ``depth``.
    """
    if depth is not None and (isinstance(depth, bool) or not isinstance(depth, int) or depth < 0):
        raise ValueError(f"depth must be a non-negative integer or None, got {depth!r}")
    return depth


def check_show(show) -> frozenset:
    """``show`` as a set of :data:`SHOWABLE` names (from a sequence or a comma-separated string).

    Raises:
        ValueError: A name that is not in :data:`SHOWABLE`, naming ``show``.
    """
    if isinstance(show, str):
        show = [s for s in show.split(",") if s]
    show = frozenset(show)
    unknown = show - set(SHOWABLE)
    if unknown:
        raise ValueError(f"show must name some of {SHOWABLE}, got {sorted(unknown)}")
    return show


def control_topology(diagram, *, depth: int | None = 1, show=()) -> Topology:
    """The blocks and signals of ``diagram``'s picture.

    Args:
        diagram: A Drake Diagram (or any System: a leaf system is one block).
        depth: Levels of nested Diagrams drawn expanded as clusters: 0 draws
            every sub-Diagram as one block, None expands all.  At a finite
            depth a sub-Diagram without inputs (a reference source) stays one block.
        show: Hidden kinds to draw: some of ``"logs"``, ``"scene"``, ``"wiring"``
            (a sequence or a comma-separated string).

    Raises:
        ValueError: A bad ``depth`` or ``show``.
    """
    from pydrake.systems.framework import Diagram

    depth = check_depth(depth)
    show = check_show(show)
    hidden_kinds = {name for kind, names in _HIDDEN.items() if kind not in show for name in names}
    walker = _Walker(depth, hidden_kinds)
    if isinstance(diagram, Diagram):
        walker.walk(diagram, "", None, 0)
        walker.terminals(diagram)
    else:
        walker.leaf(diagram, "", None)
    walker.bypass()
    blocks = [b for b in walker.blocks.values() if b.id not in walker.hidden]
    signals = walker.signals()
    _mark_feedback(blocks, signals)
    for block in blocks:
        block.inputs = sorted({s.target_port for s in signals if s.target == block.id})
        block.outputs = sorted({s.source_port for s in signals if s.source == block.id})
    return Topology(diagram.get_name(), blocks, signals, walker.clusters)


class _Walker:
    """Collects drawn blocks and raw connections of one Diagram, recursively."""

    def __init__(self, depth, hidden_kinds):
        self.depth, self.hidden_kinds = depth, hidden_kinds
        self.blocks = {}        # id -> Block
        self.hidden = set()     # ids of blocks not drawn
        self.ids = {}           # id(system) -> block id, for drawn (not expanded) systems
        self.expanded = {}      # id(system) -> cluster id
        self.clusters = []
        self.raw = []           # (source id, port, target id, port, output port)

    def expands(self, system, level) -> bool:
        from pydrake.systems.framework import Diagram

        if not isinstance(system, Diagram) or class_name(system) == "MultibodyPlant":
            return False
        if self.depth is None:
            return True
        return level < self.depth and system.num_input_ports() > 0

    def leaf(self, system, prefix, cluster):
        block_id = f"{prefix}/{system.get_name()}" if prefix else system.get_name()
        kind = class_name(system)
        block = Block(block_id, system.get_name(), law_of(system),
                      "plant" if kind == "MultibodyPlant" else "bar" if kind in _BARS else "block",
                      type_path(system), cluster, system)
        if kind in self.hidden_kinds:
            self.hidden.add(block_id)
        self.blocks[block_id] = block
        self.ids[id(system)] = block_id

    def walk(self, diagram, prefix, cluster, level):
        for system in diagram.GetSystems():
            if self.expands(system, level):
                cid = f"{prefix}/{system.get_name()}" if prefix else system.get_name()
                self.clusters.append(Cluster(cid, system.get_name(), law_of(system), cluster,
                                             type_path(system)))
                self.expanded[id(system)] = system
                self.walk(system, cid, cid, level + 1)
            else:
                self.leaf(system, prefix, cluster)
        for (target, tport), (source, sport) in diagram.connection_map().items():
            for s_id, s_port, port in self.sources(source, int(sport)):
                for t_id, t_port in self.targets(target, int(tport)):
                    self.raw.append((s_id, s_port, t_id, t_port, port))

    def sources(self, system, index):
        """The drawn (block, output index, port) an output of ``system`` comes from."""
        from pydrake.systems.framework import OutputPortIndex

        while id(system) in self.expanded:
            system, index = system.get_output_port_locator(OutputPortIndex(index))
            index = int(index)
        return [(self.ids[id(system)], index, system.get_output_port(index))]

    def targets(self, system, index):
        """The drawn (block, input index) pairs an input of ``system`` goes to."""
        from pydrake.systems.framework import InputPortIndex

        if id(system) not in self.expanded:
            return [(self.ids[id(system)], index)]
        found = []
        for inner, inner_index in system.GetInputPortLocators(InputPortIndex(index)):
            found.extend(self.targets(inner, int(inner_index)))
        return found

    def terminals(self, diagram):
        """Exported ports of the top Diagram, drawn as terminals."""
        from pydrake.systems.framework import InputPortIndex

        for i in range(diagram.num_input_ports()):
            port = diagram.get_input_port(i)
            tid = f"in:{port.get_name()}"
            self.blocks[tid] = _terminal(tid, port.get_name())
            self.ids[tid] = tid
            for inner, inner_index in diagram.GetInputPortLocators(InputPortIndex(i)):
                for t_id, t_port in self.targets(inner, int(inner_index)):
                    self.raw.append((tid, 0, t_id, t_port, port))
        for i in range(diagram.num_output_ports()):
            port = diagram.get_output_port(i)
            tid = f"out:{port.get_name()}"
            self.blocks[tid] = _terminal(tid, port.get_name())
            source, index = _locate_output(diagram, i)
            for s_id, s_port, inner_port in self.sources(source, index):
                self.raw.append((s_id, s_port, tid, 0, inner_port))

    def bypass(self):
        """Replaces the connections through hidden pass-throughs by direct ones."""
        for block in [b for b in self.blocks.values() if b.id in self.hidden
                      and class_name(b.system) == "PassThrough"]:
            into = [r for r in self.raw if r[2] == block.id]
            out = [r for r in self.raw if r[0] == block.id]
            self.raw = [r for r in self.raw if block.id not in (r[0], r[2])]
            self.raw += [(a[0], a[1], b[2], b[3], a[4]) for a in into for b in out]

    def signals(self):
        from pydrake.systems.framework import PortDataType

        drawn = []
        for s_id, s_port, t_id, t_port, port in self.raw:
            if s_id in self.hidden or t_id in self.hidden:
                continue
            if port.get_data_type() == PortDataType.kVectorValued and port.size() == 0:
                continue
            label = port.get_name() if s_id.startswith("in:") else signal_name(port)
            drawn.append(Signal(s_id, s_port, t_id, t_port, label))
        return sorted(drawn, key=lambda s: (s.source, s.source_port, s.target, s.target_port))


def _terminal(tid, name):
    return Block(tid, name, None, "terminal", "exported port", None, None)


def _locate_output(diagram, index):
    from pydrake.systems.framework import OutputPortIndex

    system, inner = diagram.get_output_port_locator(OutputPortIndex(index))
    return system, int(inner)


def feedback_path(blocks, signals) -> set:
    """The blocks on the feedback path: those whose every input comes from a plant or from them.

    A sensor, the forward kinematics of the measured state, an encoder: what
    the plant's outputs go through before they reach a controller.  A block
    that feeds a plant (friction b(x, x'), a contact model) is on the plant's
    input side, not on its feedback path.
    """
    plants = {b.id for b in blocks if b.kind == "plant"}
    sources = {}
    for s in signals:
        sources.setdefault(s.target, set()).add(s.source)
    path = set()
    grown = True
    while grown:
        grown = False
        for block in blocks:
            feeds = sources.get(block.id)
            if (block.id not in plants and block.id not in path and feeds
                    and feeds <= plants | path):
                path.add(block.id)
                grown = True
    return path - {s.source for s in signals if s.target in plants}


def _mark_feedback(blocks, signals):
    """Marks as ``back`` the signals drawn right to left: the feedback of every loop.

    A signal from a plant or from the feedback path (:func:`feedback_path`)
    to any other block runs back.  The cycles left (none in a plain loop) are
    broken by a depth-first walk from the references.
    """
    plants = {b.id for b in blocks if b.kind == "plant"}
    measured = plants | feedback_path(blocks, signals)
    for s in signals:
        if s.source in measured and s.target not in measured:
            s.back = True
        elif s.source in plants and s.target in plants:
            s.back = s.source >= s.target
    out = {b.id: [] for b in blocks}
    has_input = set()
    for s in signals:
        if not s.back:
            out[s.source].append(s)
            has_input.add(s.target)
    order = ([b.id for b in blocks if b.id not in has_input]
             + [b.id for b in blocks if b.id in has_input])
    state = {}
    for root in order:
        if root in state:
            continue
        state[root] = "open"
        stack = [(root, iter(out[root]))]
        while stack:
            node, edges = stack[-1]
            edge = next(edges, None)
            if edge is None:
                state[node] = "done"
                stack.pop()
                continue
            seen = state.get(edge.target)
            if seen == "open":
                edge.back = True
            elif seen is None:
                state[edge.target] = "open"
                stack.append((edge.target, iter(out[edge.target])))
