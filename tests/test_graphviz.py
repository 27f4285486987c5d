# Tests of the Graphviz export: DOT text of named diagrams, SVG and PNG files through pygraphviz.
"""Tests of :mod:`drake_manip.output.graphviz`."""

import xml.etree.ElementTree as ET

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Gain

from drake_manip.output.graphviz import diagram_dot, render_dot, save_diagram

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


def test_save_dot(tmp_path):
    diagram = _diagram()
    path = save_diagram(diagram, tmp_path / "out" / "loop.dot")
    assert path == tmp_path / "out" / "loop.dot"
    assert path.read_text() == diagram_dot(diagram)


def test_save_svg_is_valid_svg(tmp_path):
    path = save_diagram(_diagram(), tmp_path / "loop.svg")
    data = path.read_bytes()
    assert data.startswith(b"<?xml") and b"<svg" in data
    root = ET.fromstring(data)
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    text = " ".join(t for t in root.itertext())
    assert "goal source" in text and "feedback gain" in text


def test_save_png(tmp_path):
    path = save_diagram(_diagram(), tmp_path / "loop.png")
    assert path.read_bytes()[:8] == PNG_MAGIC
    assert path.stat().st_size > 1000


def test_explicit_format_overrides_the_suffix(tmp_path):
    path = save_diagram(_diagram(), tmp_path / "picture.out", fmt="png")
    assert path.read_bytes()[:8] == PNG_MAGIC
    path = save_diagram(_diagram(), tmp_path / "LOOP.SVG")
    assert b"<svg" in path.read_bytes()
    path = save_diagram(_diagram(), tmp_path / "upper", fmt="SVG")
    assert b"<svg" in path.read_bytes()


def test_render_dot():
    dot = diagram_dot(_diagram())
    assert render_dot(dot, "png")[:8] == PNG_MAGIC
    assert b"<svg" in render_dot(dot, "svg")


def test_bad_arguments(tmp_path):
    with pytest.raises(ValueError, match=r"fmt must be one of \('dot', 'svg', 'png'\).*got 'pdf'"):
        save_diagram(_diagram(), tmp_path / "loop.pdf")
    with pytest.raises(ValueError, match="fmt must be one of .*got ''"):
        save_diagram(_diagram(), tmp_path / "no_suffix")
    with pytest.raises(ValueError, match="fmt must be 'svg' or 'png', got 'jpg'"):
        render_dot("digraph {}", "jpg")
    with pytest.raises(ValueError, match="max_depth must be a non-negative integer or None, got -1"):
        diagram_dot(_diagram(), max_depth=-1)
    with pytest.raises(ValueError, match="max_depth must be a non-negative integer or None, got 1.5"):
        diagram_dot(_diagram(), max_depth=1.5)
    assert not (tmp_path / "loop.pdf").exists()


def test_the_plant_is_split_into_its_outputs_and_its_inputs():
    """Drake draws a split system's inputs and outputs as two boxes: one node more in the DOT."""
    from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource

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
