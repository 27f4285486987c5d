# Every chapter figure's diagram function builds, without simulating, the Diagram its run returns.
"""Tests of the ``diagram`` functions of the registered figures.

``Figure.diagram(**options)`` must give the Diagram that ``Figure.run(...)``
returns as ``FigureRun.diagram`` (same systems, same names) without
simulating, and must take the options ``run`` takes, with the same defaults
and the same checks.  The Diagrams are compared by their names and the names
of their leaf systems (what the Graphviz picture shows).
"""

import dataclasses
import inspect

import pytest
from pydrake.systems.framework import Diagram

from drake_manip import figures as registry
from drake_manip.output.export import figure_diagram
from figure_fixtures import leaf_system_names
from drake_manip.loops.simulation import ControlLoop

FIGURES = registry.all_figures()
WITH_DIAGRAM = [f for f in FIGURES if f.diagram is not None]

# Figures of these modules are still being written; their runs need seconds of simulated time
# (the analysis window of the hybrid force figure) or seconds of wall time (two arms).
IN_PROGRESS = ("hybrid_force", "cooperative_manipulation")

SHORT = 0.05
"""Simulated time [s] of the runs compared: a few samples of every figure's slowest clock."""

OTHER_OPTIONS = dict(omega=5.0, zeta=0.8, period=0.01)
"""Option values other than every figure's default, so that names carrying them differ."""


def _other_options(figure, options=OTHER_OPTIONS):
    """``options`` that ``figure`` takes, each moved into the figure's own range."""
    given = {}
    for name, value in options.items():
        if name in figure.options:
            low, high = figure.option_range(name)
            given[name] = min(max(value, low), high)
    return given


def _module(figure) -> str:
    return figure.run.__module__.rsplit(".", 1)[-1]


COMPARED = [f for f in WITH_DIAGRAM if _module(f) not in IN_PROGRESS]


def _names(diagram):
    return diagram.get_name(), leaf_system_names(diagram)


def _must_not_run(duration=None, **options):
    raise AssertionError("a figure's diagram function must not run the figure")


def _must_not_simulate(self, *args, **kwargs):
    raise AssertionError("a figure's diagram function must not simulate")


def test_every_finished_figure_has_a_diagram_function():
    missing = [f.name for f in FIGURES if f.diagram is None and _module(f) not in IN_PROGRESS]
    assert not missing, f"figures without a diagram function: {missing}"
    # Sections 7.1-7.7 hold 17 finished figures: an empty registry must not pass for a full one.
    assert len(COMPARED) >= 17, [f.name for f in COMPARED]


@pytest.mark.parametrize("figure", WITH_DIAGRAM, ids=[f.name for f in WITH_DIAGRAM])
def test_the_diagram_function_takes_the_options_of_run_with_its_defaults(figure):
    run = inspect.signature(figure.run).parameters
    diagram = inspect.signature(figure.diagram).parameters
    assert list(diagram) == [name for name in run if name != "duration"]
    assert set(diagram) == set(figure.options)
    assert {n: p.default for n, p in diagram.items()} == {n: run[n].default for n in diagram}


@pytest.mark.parametrize("figure", WITH_DIAGRAM, ids=[f.name for f in WITH_DIAGRAM])
def test_the_diagram_is_built_without_simulating(figure, monkeypatch):
    monkeypatch.setattr(ControlLoop, "simulate", _must_not_simulate)
    unrun = dataclasses.replace(figure, run=_must_not_run)
    diagram = figure_diagram(unrun)
    assert isinstance(diagram, Diagram)
    assert leaf_system_names(diagram), f"{figure.name}: an empty Diagram"
    options = _other_options(figure)
    assert isinstance(figure_diagram(unrun, **options), Diagram)


@pytest.mark.parametrize("options", [{}, OTHER_OPTIONS], ids=["defaults", "other_options"])
@pytest.mark.parametrize("figure", COMPARED, ids=[f.name for f in COMPARED])
def test_the_diagram_names_the_systems_of_the_run_diagram(figure, options):
    given = _other_options(figure, options)
    built = figure.diagram(**given)
    ran = figure.run(duration=min(SHORT, figure.default_duration), **given).diagram
    assert _names(built) == _names(ran)


BAD_OPTIONS = [(f, name, value) for f in WITH_DIAGRAM
               for name, value in (("omega", -1.0), ("zeta", -0.5), ("period", 0.0))
               if name in f.options]


@pytest.mark.parametrize("figure, name, value", BAD_OPTIONS,
                         ids=[f"{f.name}-{n}" for f, n, _ in BAD_OPTIONS])
def test_the_diagram_function_rejects_a_bad_option_as_run_does(figure, name, value, monkeypatch):
    monkeypatch.setattr(ControlLoop, "simulate", _must_not_simulate)
    with pytest.raises(ValueError, match=name) as from_run:
        figure.run(duration=SHORT, **{name: value})
    with pytest.raises(ValueError, match=name) as from_diagram:
        figure.diagram(**{name: value})
    assert str(from_diagram.value) == str(from_run.value)
