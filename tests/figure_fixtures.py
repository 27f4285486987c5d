# Test-only figures: small, deterministic Figure objects for the CLI, gallery and export tests.
"""Figures that exist only in the tests.

:func:`pd_goal_figure` is PD goal control of a 2 kg mass (the servo of 7.27,
7.28 plus the mass compensation alpha = m^ of 7.30, 7.31): with a perfect
estimate the closed loop is e'' + 2 zeta omega e' + omega^2 e = 0 (7.36), whose
closed-form response (7.14 and its critically damped and overdamped forms)
from :func:`drake_manip.design.gains.analyze_second_order` is the prediction.  It is
never registered globally: tests put it into the registry with ``monkeypatch``.
"""

from __future__ import annotations

from pydrake.systems.framework import Diagram

from drake_manip import (DesiredTrajectorySource, LoopBuilder, MassFrictionCompensation,
                         UnitMassServo, connect_actuation, set_point)
from drake_manip.figures import Comparison, Figure, FigureRun
from drake_manip.design import analyze_second_order
from drake_manip.robots.models import add_model_to_builder

MASS = 2.0  # kg
GOAL = 0.1  # m
BLOCKS = ("goal x_d", "servo f'", "alpha = m^")


def build_pd_goal(*, omega=4.0, zeta=1.0, period=None):
    """The closed loop of the test figure (a ControlLoop)."""
    loop = LoopBuilder("test PD goal control")
    plant, _, _ = add_model_to_builder(loop.builder, "prismatic_1dof", mass=MASS)
    goal = loop.add(BLOCKS[0], DesiredTrajectorySource(set_point(GOAL)))
    servo = loop.add(BLOCKS[1], UnitMassServo(1, omega=omega, zeta=zeta, sampling_period=period))
    alpha = loop.add(BLOCKS[2], MassFrictionCompensation(mass=MASS))
    state = plant.get_state_output_port()
    loop.connect(state, servo.get_input_port_estimated_state())
    loop.connect(goal.get_output_port_desired_state(), servo.get_input_port_desired_state())
    loop.connect(servo.get_output_port_commanded_acceleration(),
                 alpha.get_input_port_commanded_acceleration())
    loop.connect(state, alpha.get_input_port_estimated_state())
    connect_actuation(loop.builder, plant, alpha.get_output_port_generalized_force())
    loop.log("x", state, ["x", "xdot"])
    return loop.build(plant)


def predicted_position(t, omega, zeta):
    """x(t) from x(0) = 0, x'(0) = 0 toward GOAL under e'' + 2 zeta omega e' + omega^2 e = 0."""
    return analyze_second_order(1.0, 2.0 * zeta * omega, omega**2).response(t, 0.0, 0.0, GOAL)


def pd_goal_figure(name="test_pd_goal", number="7.9", *, title="Test: PD goal control of a 2 kg mass",
                   wrong_by=0.0, fail_with=None, default_duration=1.0):
    """A Figure whose run simulates :func:`build_pd_goal`.

    Args:
        name, number, title: The Figure's identity.
        wrong_by: Added to the prediction, to make a figure whose comparison fails.
        fail_with: An exception instance the run raises instead of simulating.
        default_duration: The Figure's default simulated time [s].
    """

    def run(duration=None, *, omega=4.0, zeta=1.0, period=None):
        if fail_with is not None:
            raise fail_with
        duration = default_duration if duration is None else duration
        loop = build_pd_goal(omega=omega, zeta=zeta, period=period)
        result = loop.simulate(duration, positions=[0.0], accuracy=1e-9)
        x = result["x"]
        predicted = float(predicted_position(x.time[-1], omega, zeta)) + wrong_by
        comparisons = [Comparison(f"x at t = {x.time[-1]:g} s [m]", predicted, float(x["x"][-1]),
                                  tolerance=1e-5 if period is None else 1e-2, equation="7.36")]

        def plot(fig):
            ax = fig.add_subplot()
            ax.plot(x.time, x["x"], label="simulated x")
            ax.plot(x.time, predicted_position(x.time, omega, zeta), "--", label="predicted (7.36)")
            ax.set_xlabel("time [s]")
            ax.set_ylabel("x [m]")
            ax.legend()

        return FigureRun(loop.diagram, {"pd": result}, comparisons, plot,
                         notes=dict(omega=omega, zeta=zeta, period=period))

    return Figure(name=name, number=number, title=title, section="7.3",
                  equations=("7.27", "7.28", "7.36"), run=run,
                  options=("omega", "zeta", "period"), default_duration=default_duration)


__all__ = ["BLOCKS", "GOAL", "MASS", "build_pd_goal", "figure_svg_text", "leaf_system_names", "pd_goal_figure",
           "predicted_position", "subsystem_names"]


def figure_svg_text(run) -> str:
    """The text of a figure run's ``diagram.svg`` as ``write_figure`` draws it, and its response plot
    built on a matplotlib Figure (the run's ``plot`` is called; nothing is rendered to PNG or written).

    Args:
        run: A :class:`~drake_manip.figures.FigureRun`.
    """
    import html

    from matplotlib.figure import Figure as PlotFigure

    from drake_manip.figures.runner import DIAGRAM_DEPTH
    from drake_manip.output.control_picture import control_diagram

    run.plot(PlotFigure(figsize=(8, 5)))
    svg = control_diagram(run.diagram, depth=DIAGRAM_DEPTH).draw(format="svg", prog="dot")
    return html.unescape(svg.decode())


def subsystem_names(diagram) -> list[str]:
    """Names of the systems directly inside ``diagram`` (its blocks at depth 1)."""
    return [s.get_name() for s in diagram.GetSystems()]


def leaf_system_names(diagram) -> list[str]:
    """Names of every leaf system inside ``diagram``, at any depth of nesting."""
    names = []
    for system in diagram.GetSystems():
        if isinstance(system, Diagram):
            names.extend(leaf_system_names(system))
        else:
            names.append(system.get_name())
    return names
