# Every registered figure's Graphviz picture renders and names the figure's blocks.
import re
import xml.etree.ElementTree as ET

import pytest
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, ConstantVectorSource, Gain

from drake_manip import figures as registry
from drake_manip.figures import Figure
from drake_manip.output.export import PREVIEW_DURATION, export_figure_diagram, figure_diagram
from drake_manip.output.graphviz import diagram_dot, render_dot
from figure_fixtures import BLOCKS, build_pd_goal, leaf_system_names, pd_goal_figure, subsystem_names

FIGURES = registry.all_figures()

# Drake names a system nobody named after its class and address, e.g. "drake/systems/Adder@0000...".
DEFAULT_NAME = re.compile(r"@[0-9a-f]{8,}")


def svg_text(data: bytes) -> str:
    """Every text of an SVG document (XML entities resolved), one per line."""
    return "\n".join(ET.fromstring(data).itertext())


def test_the_registry_holds_figures():
    assert FIGURES, "no figure is registered in drake_manip.figures"


@pytest.mark.parametrize("figure", FIGURES, ids=[f.name for f in FIGURES])
def test_the_svg_of_every_figure_names_its_blocks(figure):
    diagram = figure_diagram(figure)
    blocks = subsystem_names(diagram)
    leaves = leaf_system_names(diagram)
    unnamed = [n for n in leaves if DEFAULT_NAME.search(n)]
    assert not unnamed, f"{figure.name}: systems without a name: {unnamed}"
    # The picture the runner writes (one level) shows every block of the Diagram ...
    text = svg_text(render_dot(diagram_dot(diagram, max_depth=1), "svg"))
    assert diagram.get_name() in text
    missing = [n for n in blocks if n not in text]
    assert not missing, f"{figure.name}: blocks missing from the SVG: {missing}"
    # ... and the fully expanded one every leaf system inside nested diagrams.
    text = svg_text(render_dot(diagram_dot(diagram, max_depth=None), "svg"))
    missing = [n for n in leaves if n not in text]
    assert not missing, f"{figure.name}: systems missing from the expanded SVG: {missing}"


# --- drake_manip.output.export on test-only figures -------------------------------------------------

def _must_not_run(duration=None, **options):
    raise AssertionError("figure_diagram must not simulate a figure that has a diagram function")


def _buildable_figure():
    return Figure("test_buildable", "7.9", "t", "7.3", (), run=_must_not_run, options=("omega",),
                  diagram=lambda omega=4.0: build_pd_goal(omega=omega).diagram)


def test_figure_diagram_uses_the_figures_diagram_function():
    diagram = figure_diagram(_buildable_figure(), omega=5.0, zeta=None)
    assert set(BLOCKS) <= set(subsystem_names(diagram))


def test_figure_diagram_runs_a_short_simulation_otherwise():
    calls = []
    base = pd_goal_figure()

    def run(duration=None, **options):
        calls.append((duration, options))
        return base.run(duration=duration, **options)

    figure = pd_goal_figure()
    object.__setattr__(figure, "run", run)
    diagram = figure_diagram(figure, omega=3.0, period=None)
    assert calls == [(PREVIEW_DURATION, {"omega": 3.0})]
    assert diagram.get_name() == "test PD goal control"


def test_figure_diagram_rejects_options_the_figure_does_not_take():
    with pytest.raises(ValueError, match=r"figure test_pd_goal does not take model \(it takes omega, zeta, period\)"):
        figure_diagram(pd_goal_figure(), model="two_link_arm")


def test_leaf_and_subsystem_names_of_a_nested_diagram():
    inner = DiagramBuilder()
    gain = inner.AddNamedSystem("k'_p", Gain(2.0, 1))
    adder = inner.AddNamedSystem("sum", Adder(2, 1))
    inner.Connect(gain.get_output_port(), adder.get_input_port(0))
    inner.ExportInput(gain.get_input_port(), "u")
    inner.ExportInput(adder.get_input_port(1), "w")
    inner.ExportOutput(adder.get_output_port(), "y")
    outer = DiagramBuilder()
    sub = outer.AddNamedSystem("servo", inner.Build())
    src = outer.AddNamedSystem("goal", ConstantVectorSource([1.0]))
    outer.Connect(src.get_output_port(), sub.GetInputPort("u"))
    outer.Connect(src.get_output_port(), sub.GetInputPort("w"))
    diagram = outer.Build()
    assert sorted(subsystem_names(diagram)) == ["goal", "servo"]
    assert sorted(leaf_system_names(diagram)) == ["goal", "k'_p", "sum"]
    shallow = svg_text(render_dot(diagram_dot(diagram, max_depth=1), "svg"))
    assert "servo" in shallow and "k'_p" not in shallow
    deep = svg_text(render_dot(diagram_dot(diagram, max_depth=None), "svg"))
    assert "k'_p" in deep and "sum" in deep


def test_export_figure_diagram_writes_each_format(tmp_path):
    figure = _buildable_figure()
    svg = export_figure_diagram(figure, tmp_path / "d.svg")
    assert all(b in svg_text(svg.read_bytes()) for b in BLOCKS)
    png = export_figure_diagram(figure, tmp_path / "d.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    dot = export_figure_diagram(figure, tmp_path / "picture", fmt="dot", max_depth=0)
    assert dot.read_text().startswith("digraph") and "goal x_d" not in dot.read_text()
    with pytest.raises(ValueError, match="fmt must be 'dot', 'svg' or 'png'"):
        export_figure_diagram(figure, tmp_path / "d.jpg")
