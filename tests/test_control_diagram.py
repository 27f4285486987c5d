# The control-structure picture of every figure and of users' own Diagrams, checked on the graph object.
"""Tests of :mod:`drake_manip.output.control_picture`.

For every registered figure the drawn blocks are the figure's ``blocks``
(read off the chapter's figure), the drawn edges are the Diagram's
connections between them, every loop of the Diagram is a loop of the arrows,
and no label holds a class path or a port of the plant nobody connected
(:mod:`diagram_rules`).  The same rules hold for a user's own Diagrams.
"""

import html
import re

import numpy as np
import pytest
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.controllers import PidController
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, FirstOrderLowPassFilter, Gain

from diagram_rules import arrows, check_picture, drawn_blocks, drawn_connections, labels, reaches
from drake_manip import figures as registry
from drake_manip.output.control_picture import control_diagram, mermaid, render
from drake_manip.output.export import figure_diagram

FIGURES = registry.all_figures()
IDS = [f.name for f in FIGURES]


@pytest.fixture(scope="module")
def diagrams():
    cache = {}

    def get(figure):
        if figure.name not in cache:
            cache[figure.name] = figure_diagram(figure)
        return cache[figure.name]

    return get


def test_every_figure_lists_the_blocks_of_the_chapters_figure():
    assert len(FIGURES) >= 19
    for figure in FIGURES:
        assert figure.blocks, f"{figure.name} lists no blocks"
        assert len(set(figure.blocks)) == len(figure.blocks), figure.name


@pytest.mark.parametrize("figure", FIGURES, ids=IDS)
def test_the_picture_of_every_figure_draws_its_blocks_its_connections_and_its_loops(figure, diagrams):
    diagram = diagrams(figure)
    graph = control_diagram(diagram)
    check_picture(graph, diagram, figure.blocks)


@pytest.mark.parametrize("figure", FIGURES, ids=IDS)
def test_the_picture_reads_left_to_right_and_the_feedback_runs_back(figure, diagrams):
    graph = control_diagram(diagrams(figure))
    graph.layout(prog="dot")
    x = {n: float(n.attr["pos"].split(",")[0]) for n in graph.nodes()}
    for u, v in graph.edges():
        assert x[u] < x[v], f"{figure.name}: the edge {u} -> {v} does not run left to right"
    plants = [n for n in graph.nodes() if n.attr["kind"] == "plant"]
    out = arrows(graph)
    closed = [p for p in plants if any(reaches(out, q, p) for q in out[p])]
    if len(figure.blocks) > 1:
        assert closed, f"{figure.name}: no loop through the plant"
    backs = [e for e in graph.edges() if e.attr.get("dir") == "back"]
    assert bool(backs) == bool(closed)
    for e in backs:  # drawn from the head (the plant's side) back to the tail
        assert x[e[1]] > x[e[0]]
    sources = [n for n in graph.nodes() if n.attr["kind"] == "block"
               and not any(n in out[m] for m in out)
               and not any(p in out[n] for p in plants)]
    for s in sources:
        assert all(x[s] < x[p] for p in plants), f"{figure.name}: reference {s} right of the plant"


def test_computed_torque_is_drawn_with_its_servo_and_its_model_based_portion():
    """Fig 7.19: the servo (7.67) and alpha = M^, beta = v^ + g^ (7.64) inside the controller."""
    diagram = figure_diagram(registry.get_figure("fig7_19"))
    graph = control_diagram(diagram)
    (cluster,) = [s for s in graph.subgraphs() if s.name.startswith("cluster")]
    assert "computed torque (Fig 7.19)" in cluster.graph_attr["label"]
    assert "(7.64)" in cluster.graph_attr["label"]
    inside = {graph.get_node(n).attr["title"] for n in cluster.nodes()
              if graph.get_node(n).attr["kind"] == "block"}
    assert inside == {"servo tau' = q''_d - k'_v e' - k'_p e (7.67)",
                      "decoupling M^ tau' + v^ + g^ (7.64)"}
    collapsed = control_diagram(diagram, depth=0)
    assert drawn_blocks(collapsed) == {"desired trajectory q_d(t)", "computed torque (Fig 7.19)",
                                       "plant"}
    check_picture(collapsed, diagram, drawn_blocks(collapsed))
    label = collapsed.get_node("computed torque (Fig 7.19)").attr["label"]
    assert "M^(q) tau' + v^ + g^  (7.64)" in html.unescape(label)


def test_depth_none_expands_the_reference_sources_too():
    diagram = figure_diagram(registry.get_figure("fig7_21"))
    shallow, deep = drawn_blocks(control_diagram(diagram)), drawn_blocks(control_diagram(diagram, depth=None))
    assert "x_d, x'_d, x''_d (straight line)" in shallow
    assert "x_d, x'_d, x''_d (straight line)" not in deep
    assert {"p_d(t), p'_d(t), p''_d(t)", "X_WE_desired = [q_WD; p_d]"} <= deep
    check_picture(control_diagram(diagram, depth=None), diagram, deep)


def test_show_brings_back_the_logs_and_the_scene_graph():
    figure = registry.get_figure("fig7_28")
    diagram = figure_diagram(figure)
    logs = {s.get_name() for s in diagram.GetSystems() if type(s).__name__ == "VectorLogSink"}
    graph = control_diagram(diagram, show="logs,scene")
    assert drawn_blocks(graph) == set(figure.blocks) | logs | {"scene_graph"}
    check_picture(graph, diagram, drawn_blocks(graph), hidden=())
    assert drawn_blocks(control_diagram(diagram, show=["logs"])) == set(figure.blocks) | logs


def test_signals_carry_the_chapters_names_and_their_widths():
    """Fig 7.11: x = (x, x') has width 2, the servo makes f', the model-based portion f (7.30)."""
    graph = control_diagram(figure_diagram(registry.get_figure("fig7_11")))
    named = {e.attr["label"] for e in graph.edges() if e.attr.get("label")}
    assert named == {"x [2]", "x_d [2]", "x''_d", "f'", "f"}
    two_link = control_diagram(figure_diagram(registry.get_figure("fig7_19")))
    named = {e.attr["label"] for e in two_link.edges() if e.attr.get("label")}
    assert {"x [4]", "x_d [4]", "x''_d [2]", "tau' [2]", "tau [2]"} <= named


def test_a_signal_to_several_blocks_leaves_its_source_once():
    """Fig 7.11: the plant's state goes to the servo, the model-based portion and the friction."""
    graph = control_diagram(figure_diagram(registry.get_figure("fig7_11")))
    from_state = [e for e in graph.edges() if e.attr["signal_from"].startswith("plant:")]
    assert len(from_state) == 1 and from_state[0].attr["label"] == "x [2]"
    junction = from_state[0][1]
    assert graph.get_node(junction).attr["kind"] == "junction"
    branches = [e for e in graph.edges() if junction in e and e.attr["signal_to"]]
    assert {e.attr["signal_to"].rsplit(":", 1)[0] for e in branches} == {
        "servo", "model-based portion", "friction b(x, x')"}
    assert not any(e.attr.get("label") for e in branches)


def test_the_plant_is_one_block_with_its_connected_ports_only():
    diagram = figure_diagram(registry.get_figure("fig7_09"))
    system = diagram.GetSubsystemByName("plant")
    graph = control_diagram(diagram)  # a node lives as long as its graph
    plant = graph.get_node("plant")
    ports = re.findall(r'PORT="([io]\d+)"', plant.attr["label"])
    names = re.findall(r">(\w+)</FONT>", plant.attr["label"])
    assert sorted(ports) == [f"i{int(system.get_actuation_input_port().get_index())}",
                             f"o{int(system.get_state_output_port().get_index())}"]
    assert sorted(names) == ["actuation", "state"]


def test_library_blocks_state_their_law_once():
    goal = control_diagram(figure_diagram(registry.get_figure("fig7_09")))
    pd = goal.get_node("PD controller")
    assert "f = -k_p (x - x_d) - k_v x'  (7.20)" in html.unescape(pd.attr["label"])
    graph = control_diagram(figure_diagram(registry.get_figure("fig7_11")))
    assert "(7.35)" in graph.get_node("servo").attr["label"]
    assert "(7.30)" in graph.get_node("model-based portion").attr["label"]
    arm = control_diagram(figure_diagram(registry.get_figure("fig7_17")))
    assert arm.get_node("independent PD (7.59)").attr["label"].count("7.59") == 1


def test_svg_has_class_tooltips_and_no_class_in_its_text():
    svg = render(figure_diagram(registry.get_figure("fig7_11")), "svg").decode()
    assert 'xlink:title="drake_manip.control.servo.UnitMassServo"' in svg
    assert 'xlink:title="pydrake.multibody.plant.MultibodyPlant"' in svg
    texts = re.findall(r"<text[^>]*>([^<]*)</text>", svg)
    assert "servo" in texts and "plant" in texts
    assert not [t for t in texts if "drake_manip" in t or "[float]" in t or "VectorLogSink" in t]


def test_formats():
    diagram = figure_diagram(registry.get_figure("fig7_19"))
    assert render(diagram, "png")[:8] == b"\x89PNG\r\n\x1a\n"
    assert render(diagram, "pdf")[:5] == b"%PDF-"
    assert render(diagram, "PDF")[:5] == b"%PDF-"
    assert render(diagram, "dot").decode().lstrip().startswith("digraph")
    text = mermaid(diagram)
    assert render(diagram, "mermaid").decode() == text
    lines = text.splitlines()
    assert lines[:4] == ["---", "title: Fig 7.19 computed torque", "---", "flowchart LR"]
    edges = [line for line in lines if "-->" in line]
    assert len(edges) == len(drawn_connections(control_diagram(diagram)))
    assert any(line.strip().startswith('subgraph c0["computed torque (Fig 7.19)"]') for line in lines)


@pytest.mark.parametrize("kwargs, message", [
    (dict(depth=-1), "depth must be a non-negative integer or None, got -1"),
    (dict(depth=1.5), "depth must be a non-negative integer or None, got 1.5"),
    (dict(depth=True), "depth must be a non-negative integer or None, got True"),
    (dict(show="logs,bogus"), r"show must name some of \('logs', 'scene', 'wiring'\), got \['bogus'\]"),
])
def test_bad_arguments(kwargs, message):
    diagram = _hand_wired()
    with pytest.raises(ValueError, match=message):
        control_diagram(diagram, **kwargs)
    with pytest.raises(ValueError, match=r"fmt must be one of \('svg', 'png', 'pdf', 'dot', 'mermaid'\), got 'jpg'"):
        render(diagram, "jpg")


# --- users' own Diagrams --------------------------------------------------------------------------

def _hand_wired():
    """A mass under Drake's PidController, its reference through a nested sub-Diagram."""
    from drake_manip.robots.models import add_model_to_builder

    inner = DiagramBuilder()
    scale = inner.AddNamedSystem("scale", Gain(1.0, 2))
    smooth = inner.AddNamedSystem("smooth", FirstOrderLowPassFilter(0.1, 2))
    inner.Connect(scale.get_output_port(), smooth.get_input_port())
    inner.ExportInput(scale.get_input_port(), "u")
    inner.ExportOutput(smooth.get_output_port(), "y")
    shaping = inner.Build()
    shaping.set_name("reference shaping")

    builder = DiagramBuilder()
    plant, _, _ = add_model_to_builder(builder, "prismatic_1dof", mass=2.0)
    goal = builder.AddNamedSystem("x_d", ConstantVectorSource(np.array([0.1, 0.0])))
    builder.AddSystem(shaping)
    pid = builder.AddNamedSystem("PID", PidController(kp=[100.0], ki=[10.0], kd=[20.0]))
    builder.Connect(goal.get_output_port(), shaping.get_input_port())
    builder.Connect(shaping.get_output_port(), pid.get_input_port_desired_state())
    builder.Connect(plant.get_state_output_port(), pid.get_input_port_estimated_state())
    builder.Connect(pid.get_output_port_control(), plant.get_actuation_input_port())
    diagram = builder.Build()
    diagram.set_name("hand-wired PID")
    return diagram


def test_a_hand_wired_diagram_with_a_sub_diagram_and_a_drake_pid():
    diagram = _hand_wired()
    graph = control_diagram(diagram)
    check_picture(graph, diagram, {"x_d", "scale", "smooth", "PID", "plant"})
    (cluster,) = [s for s in graph.subgraphs() if s.name.startswith("cluster")]
    assert "reference shaping" in cluster.graph_attr["label"]
    collapsed = control_diagram(diagram, depth=0)
    check_picture(collapsed, diagram, {"x_d", "reference shaping", "PID", "plant"})
    named = {e.attr["label"] for e in collapsed.edges() if e.attr.get("label")}
    assert named == {"x_d [2]", "y [2]", "control", "x [2]"}
    pid = graph.get_node("PID")
    assert pid.attr["tooltip"] == "pydrake.systems.controllers.PidController"
    assert "<BR/>" not in pid.attr["label"]  # Drake's own blocks have no law line


def test_the_exported_ports_of_a_diagram_drawn_alone_are_terminals():
    diagram = _hand_wired()
    shaping = diagram.GetSubsystemByName("reference shaping")
    graph = control_diagram(shaping)
    kinds = {n: graph.get_node(n).attr["kind"] for n in graph.nodes()}
    assert kinds == {"in:u": "terminal", "out:y": "terminal", "scale": "block", "smooth": "block"}
    assert drawn_connections(graph) == {("in:u:0", "scale:0"), ("scale:0", "smooth:0"),
                                        ("smooth:0", "out:y:0")}


def test_the_readmes_own_robot_loop():
    """README, "Bring your own robot": PD with gravity compensation from a 20 % heavy model (7.59)."""
    from drake_manip import (DesiredTrajectorySource, LoopBuilder, PDController, add_user_robot,
                             make_user_plant, set_point)
    from drake_manip.robots.models import model_path

    my_robot = model_path("two_link_arm")
    arm = LoopBuilder("my arm: PD with gravity compensation from a 20 % heavy model")
    plant, _ = AddMultibodyPlantSceneGraph(arm.builder, time_step=0.0)
    add_user_robot(plant, my_robot)
    plant.Finalize()
    estimate, _ = make_user_plant(my_robot, mass_scale=1.2)
    pd = arm.add("PD + g^(q)", PDController(kp=100.0, kv=20.0, control_model=estimate,
                                            gravity_compensation=True, sampling_period=0.002))
    goal = arm.add("goal q_d", DesiredTrajectorySource(set_point([0.5, -0.3])))
    arm.connect(plant.get_state_output_port(), pd.get_input_port_estimated_state())
    arm.connect(goal.get_output_port_desired_state(), pd.get_input_port_desired_state())
    arm.connect(pd.get_output_port_actuation(), plant.get_actuation_input_port())
    arm.log("state", plant.get_state_output_port(), ["q1", "q2", "v1", "v2"])
    diagram = arm.build(plant).diagram
    graph = control_diagram(diagram)
    check_picture(graph, diagram, {"PD + g^(q)", "goal q_d", "plant"})
    assert "(7.59)" in graph.get_node("PD + g^(q)").attr["label"]
    assert {e.attr["label"] for e in graph.edges()} - {""} == {"x [4]", "x_d [4]", "tau [2]"}
    assert not [t for t in labels(graph) if "geometry" in t or "scene" in t]


def test_the_pid_servo_states_the_pid_law_and_the_disturbance_enters_from_the_top():
    """Fig 7.14: the servo with k'_i != 0 is f' = ... - k'_i int(e dt) (7.43); f_dist enters above tau."""
    graph = control_diagram(figure_diagram(registry.get_figure("fig7_14")))
    law = html.unescape(graph.get_node("servo").attr["label"])
    assert "f' = x''_d - k'_v e' - k'_p e - k'_i int(e dt)  (7.43)" in law
    assert "(7.35)" not in law
    pd = control_diagram(figure_diagram(registry.get_figure("fig7_13")))
    assert "f' = x''_d - k'_v e' - k'_p e  (7.35)" in html.unescape(pd.get_node("servo").attr["label"])
    into_plant = {e.attr["signal_from"].split(":")[0]: e.attr["label"] for e in graph.edges()
                  if e.attr["signal_to"].startswith("plant:")}
    assert into_plant == {"disturbance f_dist": "f_dist", "model-based portion": "f"}
    names = re.findall(r">(\w+)</FONT>", graph.get_node("plant").attr["label"])
    assert names.index("applied_generalized_force") < names.index("actuation")


def test_the_hybrid_picture_draws_the_selections_between_the_servos_and_the_portion():
    """Fig 7.28: F' -> S (Omega) -> portion, F_force -> S-bar (Omega-bar) -> portion."""
    from drake_manip.figures.hybrid_force import HYBRID_TASK

    diagram = figure_diagram(registry.get_figure("fig7_28"))
    graph = control_diagram(diagram)
    portion = "F = Lambda^ (Omega F') + Omega_bar F_force + mu^ + p^, tau = J^T F"
    assert {"S (Omega)", "S-bar (Omega-bar)", portion} <= drawn_blocks(graph)
    pairs = {(e.attr["signal_from"].split(":")[0], e.attr["signal_to"].split(":")[0]): e.attr.get("label")
             for e in graph.edges() if e.attr["signal_from"] and e.attr["signal_to"]}
    motion = "motion servo F' = x''_d - k'_v e' - k'_p e (7.85)"
    force = "F_force = F_d - k_f (F_m - F_d) - k_i int(F_m - F_d) - k_vf x'"
    assert pairs[(motion, "S (Omega)")] == "F' [2]"
    assert pairs[("S (Omega)", portion)] == "Omega F' [2]"
    assert pairs[(force, "S-bar (Omega-bar)")] == "F_force"
    assert pairs[("S-bar (Omega-bar)", portion)] == "Omega_bar F_force"
    # Rows (z, x) with x into the wall under force control: Omega = diag(1, 0), Omega_bar = 1 on x.
    S = diagram.GetSubsystemByName("S (Omega)")
    S_bar = diagram.GetSubsystemByName("S-bar (Omega-bar)")
    np.testing.assert_array_equal(S.D(), [[1.0, 0.0], [0.0, 0.0]])
    np.testing.assert_array_equal(S_bar.D(), [[1.0]])
    assert HYBRID_TASK.task.labels[HYBRID_TASK.force_rows[0]] == "x"


def test_feedback_into_one_block_enters_it_side_by_side():
    """Fig 7.20: the left and right arms' states enter the object servo at two points, not one."""
    graph = control_diagram(figure_diagram(registry.get_figure("fig7_20")))
    backs = [e for e in graph.edges() if e.attr.get("dir") == "back"]
    into = {}
    for e in backs:
        into.setdefault(e[0], []).append(e.attr["tailport"])
    servo = "object servo F' (7.85), F_+ = Lambda_+ F' + mu_+ + p_+, shares"
    assert len(into[servo]) == 2 and len(set(into[servo])) == 2
    assert all(side in ("n", "ne", "nw", "s", "se", "sw") for sides in into.values() for side in sides)
