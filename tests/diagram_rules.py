# The rules every control-structure picture obeys, checked on the pygraphviz graph object.
"""Checks of a :func:`drake_manip.output.control_picture.control_diagram` graph against its Diagram.

The expected connections are worked out here from the Diagram alone
(``connection_map()`` of every Diagram drawn expanded, traced through the
exported-port locators, pass-throughs bypassed, logs, SceneGraph and
zero-size ports dropped), independently of the renderer's own tracing.
"""

from __future__ import annotations

import re

from pydrake.systems.framework import (Diagram, InputPortIndex, OutputPortIndex, PortDataType)

HIDDEN = ("VectorLogSink", "SceneGraph")
FORBIDDEN = re.compile(r"\[float\]|_𝓣|𝓤|drake_manip\.|pydrake\.|drake/systems|WorldModelInstance"
                       r"|DefaultModelInstance|VectorLogSink")


def kind(graph, node) -> str:
    return graph.get_node(node).attr["kind"]


def drawn_blocks(graph) -> set:
    """Titles of the drawn blocks (the plant included; bars, terminals, branch points not)."""
    return {n.attr["title"] for n in graph.nodes() if n.attr["kind"] in ("block", "plant")}


def drawn_connections(graph) -> set:
    """("block:port", "block:port") pairs the picture draws, through its branch points."""
    direct, trunks, branches = set(), {}, {}
    for e in graph.edges():
        source, target = e.attr["signal_from"], e.attr["signal_to"]
        if source and target:
            direct.add((source, target))
        else:
            junction = next(n for n in e if kind(graph, n) == "junction")
            if source:
                trunks.setdefault(junction, []).append(source)
            else:
                branches.setdefault(junction, []).append(target)
    for junction, sources in trunks.items():
        assert len(sources) == 1, f"branch point {junction} has {len(sources)} trunks"
        assert branches[junction], f"branch point {junction} leads nowhere"
        direct |= {(sources[0], t) for t in branches[junction]}
    return direct


def arrows(graph) -> dict:
    """node -> nodes its drawn arrows point to (an edge drawn with dir=back points to its tail)."""
    out = {n: set() for n in graph.nodes()}
    for e in graph.edges():
        u, v = e
        if e.attr.get("dir") == "back":
            u, v = v, u
        out[u].add(v)
    return out


def reaches(out, start, goal) -> bool:
    seen, todo = {start}, [start]
    while todo:
        node = todo.pop()
        if node == goal:
            return True
        for nxt in out.get(node, ()):
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    return False


def expected_connections(diagram, drawn_ids, hidden=HIDDEN) -> set:
    """The connections between drawn blocks, from the Diagram's own topology."""
    leaves, raw = {}, []

    def name(prefix, system):
        return f"{prefix}/{system.get_name()}" if prefix else system.get_name()

    def walk(d, prefix):
        expanded = {}
        for s in d.GetSystems():
            sid = name(prefix, s)
            if isinstance(s, Diagram) and sid not in drawn_ids and type(s).__name__ != "MultibodyPlant":
                expanded[id(s)] = (s, walk(s, sid))
            else:
                leaves[id(s)] = (sid, s)
        return expanded

    def source(sys_, index, scope):
        while id(sys_) in scope:
            inner, scope = scope[id(sys_)]
            sys_, index = inner.get_output_port_locator(OutputPortIndex(index))
            index = int(index)
        return leaves[id(sys_)], index

    def targets(sys_, index, scope):
        if id(sys_) not in scope:
            return [(leaves[id(sys_)], index)]
        inner, inner_scope = scope[id(sys_)]
        found = []
        for s, i in inner.GetInputPortLocators(InputPortIndex(index)):
            found += targets(s, int(i), inner_scope)
        return found

    def connections(d, scope):
        for (t, ti), (s, si) in d.connection_map().items():
            (sid, ssys), sport = source(s, int(si), scope)
            for (tid, tsys), tport in targets(t, int(ti), scope):
                raw.append((sid, ssys, sport, tid, tsys, tport))
        for inner, inner_scope in scope.values():
            connections(inner, inner_scope)

    top = walk(diagram, "")
    connections(diagram, top)
    # Pass-throughs are bypassed: a -> pass -> b becomes a -> b.
    passes = {r[3] for r in raw if type(r[4]).__name__ == "PassThrough"}
    for p in passes:
        into = [r for r in raw if r[3] == p]
        out = [r for r in raw if r[0] == p]
        raw = [r for r in raw if p not in (r[0], r[3])] + [a[:3] + b[3:] for a in into for b in out]
    result = set()
    for sid, ssys, sport, tid, tsys, tport in raw:
        if any(type(x).__name__ in hidden for x in (ssys, tsys)):
            continue
        port = ssys.get_output_port(sport)
        if port.get_data_type() == PortDataType.kVectorValued and port.size() == 0:
            continue
        result.add((f"{sid}:{sport}", f"{tid}:{tport}"))
    return result


def labels(graph) -> list:
    """Every text drawn: graph, cluster, node and edge labels."""
    texts = [graph.graph_attr.get("label") or ""]
    texts += [sub.graph_attr.get("label") or "" for sub in graph.subgraphs_iter()]
    texts += [n.attr.get("label") or "" for n in graph.nodes()]
    texts += [e.attr.get("label") or "" for e in graph.edges()]
    return texts


def check_picture(graph, diagram, blocks, hidden=HIDDEN):
    """Asserts every rule of the picture; returns the drawn connections."""
    assert drawn_blocks(graph) == set(blocks), (sorted(drawn_blocks(graph)), sorted(blocks))
    ids = {n for n in graph.nodes()}
    terminals = {n for n in ids if kind(graph, n) == "terminal"}
    drawn = {c for c in drawn_connections(graph)
             if not {c[0].rsplit(":", 1)[0], c[1].rsplit(":", 1)[0]} & terminals}
    expected = expected_connections(diagram, ids, hidden)
    expected = {c for c in expected if c[0].rsplit(":", 1)[0] in ids and c[1].rsplit(":", 1)[0] in ids}
    assert drawn == expected, (sorted(drawn - expected), sorted(expected - drawn))
    # Every cycle of the Diagram is a cycle of the drawn arrows.
    out = arrows(graph)
    follows = {}
    for s, t in expected:
        follows.setdefault(s.rsplit(":", 1)[0], set()).add(t.rsplit(":", 1)[0])
    for s, t in expected:
        a, b = s.rsplit(":", 1)[0], t.rsplit(":", 1)[0]
        if reaches(follows, b, a):
            assert reaches(out, a, b) and reaches(out, b, a), f"the loop through {a} -> {b} is not drawn closed"
    bad = [t for t in labels(graph) if FORBIDDEN.search(t)]
    assert not bad, bad
    return drawn
