# Tests of the picture files: formats by suffix, Drake's own picture kept as style="drake".
"""Tests of :mod:`drake_manip.output.graphviz`."""

import xml.etree.ElementTree as ET

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Gain

from drake_manip.output.graphviz import (diagram_dot, diagram_picture, format_of, render_dot,
                                         save_diagram)

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _inner():
    builder = DiagramBuilder()
    gain = builder.AddNamedSystem("inner gain", Gain(3.0, 1))
    builder.ExportInput(gain.get_input_port(), "u")
    builder.ExportOutput(gain.get_output_port(), "y")
    inner = builder.Build()
    inner.set_name("servo block")
    return inner


def _diagram():
    builder = DiagramBuilder()
    source = builder.AddNamedSystem("goal source", ConstantVectorSource(np.zeros(1)))
    gain = builder.AddNamedSystem("feedback gain", Gain(2.0, 1))
    inner = builder.AddSystem(_inner())
    builder.Connect(source.get_output_port(), gain.get_input_port())
    builder.Connect(gain.get_output_port(), inner.get_input_port())
    diagram = builder.Build()
    diagram.set_name("tiny loop")
    return diagram


def svg_text(data: bytes) -> str:
    root = ET.fromstring(data)
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    return " ".join(root.itertext())


# --- the drake style: Drake's own picture --------------------------------------------------------

def test_dot_names_the_systems():
    dot = diagram_dot(_diagram())
    assert dot.lstrip().startswith("digraph")
    for name in ("tiny loop", "goal source", "feedback gain", "servo block"):
        assert f"name={name}" in dot
    assert "inner gain" not in dot  # max_depth=1: the nested diagram is one box


def test_max_depth():
    assert "name=inner gain" in diagram_dot(_diagram(), max_depth=None)
    assert "name=inner gain" in diagram_dot(_diagram(), max_depth=2)
    shallow = diagram_dot(_diagram(), max_depth=0)
    assert "name=tiny loop" in shallow and "goal source" not in shallow


def test_the_drake_style_is_drakes_dot(tmp_path):
    diagram = _diagram()
    path = save_diagram(diagram, tmp_path / "out" / "loop.dot", style="drake", depth=2)
    assert path == tmp_path / "out" / "loop.dot"
    assert path.read_text() == diagram_dot(diagram, max_depth=2)
    assert diagram_picture(diagram, "dot", style="drake").decode() == diagram_dot(diagram)
    text = svg_text(diagram_picture(diagram, "svg", style="drake"))
    assert "goal source" in text and "feedback gain" in text


def test_render_dot():
    dot = diagram_dot(_diagram())
    assert render_dot(dot, "png")[:8] == PNG_MAGIC
    assert render_dot(dot, "pdf")[:5] == b"%PDF-"
    assert b"<svg" in render_dot(dot, "svg")


def test_the_plant_is_split_into_its_outputs_and_its_inputs():
    """Drake draws a split system's inputs and outputs as two boxes: one node more in the DOT."""
    from pydrake.multibody.plant import AddMultibodyPlantSceneGraph

    from drake_manip.robots.models import add_model

    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, 0.0)
    add_model(plant, "prismatic_1dof")
    plant.Finalize()
    zero = builder.AddNamedSystem("zero force", ConstantVectorSource([0.0]))
    builder.Connect(zero.get_output_port(), plant.get_actuation_input_port())
    diagram = builder.Build()
    split = diagram_dot(diagram)
    joined = diagram_dot(diagram, split=())
    assert "(split)" in split and "(split)" not in joined
    with pytest.raises(ValueError, match="split must be a sequence of system names"):
        diagram_dot(diagram, split="plant")


# --- the control style (the default) in every format ----------------------------------------------

def test_save_svg_is_the_control_picture(tmp_path):
    path = save_diagram(_diagram(), tmp_path / "loop.svg")
    text = svg_text(path.read_bytes())
    # Blocks by name, the nested Diagram expanded one level (it has an input), no class paths.
    for name in ("tiny loop", "goal source", "feedback gain", "servo block", "inner gain"):
        assert name in text
    assert "Gain" not in text and "ConstantVectorSource" not in text


@pytest.mark.parametrize("suffix, magic", [(".png", PNG_MAGIC), (".pdf", b"%PDF-"),
                                           (".svg", b"<?xml"), (".dot", b"digraph"),
                                           (".gv", b"digraph"), (".mmd", b"---\ntitle: tiny loop")])
def test_the_suffix_gives_the_format(tmp_path, suffix, magic):
    path = save_diagram(_diagram(), tmp_path / f"loop{suffix}")
    assert path.read_bytes().lstrip().startswith(magic)
    upper = save_diagram(_diagram(), tmp_path / f"LOOP{suffix.upper()}")
    assert upper.read_bytes().lstrip().startswith(magic)


def test_explicit_format(tmp_path):
    path = save_diagram(_diagram(), tmp_path / "picture.out", fmt="png")
    assert path.read_bytes()[:8] == PNG_MAGIC
    path = save_diagram(_diagram(), tmp_path / "upper", fmt="PDF")
    assert path.read_bytes()[:5] == b"%PDF-"
    assert save_diagram(_diagram(), tmp_path / "m.mmd", fmt="mermaid").read_text().find("flowchart LR") > 0


def test_depth_zero_draws_the_nested_diagram_as_one_block(tmp_path):
    text = svg_text(diagram_picture(_diagram(), "svg", depth=0))
    assert "servo block" in text and "inner gain" not in text


def test_bad_arguments(tmp_path):
    with pytest.raises(ValueError, match=r"cannot tell the picture format of '.*loop.jpg'"):
        save_diagram(_diagram(), tmp_path / "loop.jpg")
    with pytest.raises(ValueError, match="cannot tell the picture format of '.*no_suffix'"):
        save_diagram(_diagram(), tmp_path / "no_suffix")
    with pytest.raises(ValueError, match=r"fmt 'png' contradicts the suffix of '.*loop.pdf' \(pdf\)"):
        save_diagram(_diagram(), tmp_path / "loop.pdf", fmt="png")
    with pytest.raises(ValueError, match=r"fmt must be one of \('svg', 'png', 'pdf', 'dot', 'mermaid'\), got 'jpg'"):
        diagram_picture(_diagram(), "jpg")
    with pytest.raises(ValueError, match=r"style must be one of \('control', 'drake'\), got 'simulink'"):
        save_diagram(_diagram(), tmp_path / "loop.svg", style="simulink")
    with pytest.raises(ValueError, match="the 'drake' style has no Mermaid form"):
        diagram_picture(_diagram(), "mermaid", style="drake")
    with pytest.raises(ValueError, match="show applies to the 'control' style only"):
        diagram_picture(_diagram(), "svg", style="drake", show="logs")
    with pytest.raises(ValueError, match="fmt must be 'svg', 'png' or 'pdf', got 'jpg'"):
        render_dot("digraph {}", "jpg")
    with pytest.raises(ValueError, match="max_depth must be a non-negative integer or None, got -1"):
        diagram_dot(_diagram(), max_depth=-1)
    with pytest.raises(ValueError, match="depth must be a non-negative integer or None, got -1"):
        save_diagram(_diagram(), tmp_path / "loop.svg", depth=-1)
    assert list(tmp_path.iterdir()) == []  # nothing written in a wrong format


def test_format_of():
    assert format_of("a/b.PNG") == "png"
    assert format_of("fig.mermaid") == "mermaid"
    assert format_of(None, "svg") == "svg"
    assert format_of("noext", "dot") == "dot"
