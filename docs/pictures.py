# Writes the pictures docs/ and the README show: Fig 7.19 and the README's hand-wired loop.
"""Regenerates ``docs/fig7_19.png``, ``docs/by_hand.png`` and the Mermaid text in ``docs/diagrams.md``.

Run from the repository root::

    python docs/pictures.py
"""

from pathlib import Path

from drake_manip import (DesiredTrajectorySource, LoopBuilder, MassFrictionCompensation,
                         UnitMassServo, connect_actuation, save_diagram, set_point)
from drake_manip.figures import get_figure
from drake_manip.output.control_picture import mermaid
from drake_manip.output.export import figure_diagram
from drake_manip.robots.models import add_model_to_builder

DOCS = Path(__file__).resolve().parent
BEGIN, END = "<!-- mermaid fig7_19: begin -->", "<!-- mermaid fig7_19: end -->"


def by_hand():
    """The README's loop wired by hand: goal x_d, servo f', alpha = m^, a 2 kg mass."""
    hand = LoopBuilder("goal control of a 2 kg mass, by hand")
    plant, _, _ = add_model_to_builder(hand.builder, "prismatic_1dof", mass=2.0)
    goal = hand.add("goal x_d", DesiredTrajectorySource(set_point(0.1)))
    servo = hand.add("servo f'", UnitMassServo(1, omega=10.0, zeta=1.0))
    alpha = hand.add("alpha = m^", MassFrictionCompensation(mass=2.0))
    x = plant.get_state_output_port()
    hand.connect(x, servo.get_input_port_estimated_state())
    hand.connect(x, alpha.get_input_port_estimated_state())
    hand.connect(goal.get_output_port_desired_state(), servo.get_input_port_desired_state())
    hand.connect(servo.get_output_port_commanded_acceleration(),
                 alpha.get_input_port_commanded_acceleration())
    connect_actuation(hand.builder, plant, alpha.get_output_port_generalized_force())
    hand.log("x", x, ["x", "xdot"])
    return hand.build(plant).diagram


def main():
    fig7_19 = figure_diagram(get_figure("fig7_19"))
    save_diagram(fig7_19, DOCS / "fig7_19.png")
    save_diagram(by_hand(), DOCS / "by_hand.png")
    page = DOCS / "diagrams.md"
    text = page.read_text()
    start, stop = text.index(BEGIN) + len(BEGIN), text.index(END)
    block = "\n```mermaid\n" + mermaid(fig7_19) + "```\n"
    page.write_text(text[:start] + block + text[stop:])


if __name__ == "__main__":
    main()
