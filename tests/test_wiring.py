# Tests of connect_actuation and connect_applied_forces: what reaches the plant, checked by its accelerations.
"""Tests of :mod:`drake_manip.loops.wiring`.

Each test builds a Diagram, then checks the plant's generalized acceleration
against M^-1 (sum of forces) with M from the plant itself (a point mass:
v' = F / m), which is what the wiring must deliver.
"""

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, ConstantVectorSource, MatrixGain

from drake_manip.loops.wiring import connect_actuation, connect_applied_forces
from plants import add_prismatic_mass, add_two_revolute


def _prismatic(builder, mass=2.0):
    plant = builder.AddNamedSystem("plant", MultibodyPlant(0.0))
    add_prismatic_mass(plant, mass)
    return plant


def _source(builder, name, value):
    return builder.AddNamedSystem(name, ConstantVectorSource(np.asarray(value, dtype=float)))


def _vdot(diagram, plant):
    """v' of the plant, the only system with state: the Diagram's derivatives are [q'; v']."""
    context = diagram.CreateDefaultContext()
    xdot = diagram.EvalTimeDerivatives(context).CopyToVector()
    assert xdot.size == plant.num_multibody_states()
    return xdot[plant.num_positions():]


def test_one_applied_force_is_connected_directly():
    builder = DiagramBuilder()
    plant = _prismatic(builder, mass=2.0)
    force = _source(builder, "disturbance", [3.0])
    builder.Connect(_source(builder, "zero", [0.0]).get_output_port(), plant.get_actuation_input_port())
    assert connect_applied_forces(builder, plant, [force.get_output_port()]) is None
    diagram = builder.Build()
    np.testing.assert_allclose(_vdot(diagram, plant), [1.5], rtol=1e-15)


def test_several_applied_forces_are_summed_by_a_named_adder():
    builder = DiagramBuilder()
    plant = _prismatic(builder, mass=2.0)
    ports = [_source(builder, f"f{i}", [f]).get_output_port() for i, f in enumerate((3.0, -1.0, 0.5))]
    builder.Connect(_source(builder, "zero", [0.0]).get_output_port(), plant.get_actuation_input_port())
    adder = connect_applied_forces(builder, plant, ports, name="forces sum")
    assert isinstance(adder, Adder) and adder.get_name() == "forces sum"
    assert adder.num_input_ports() == 3
    diagram = builder.Build()
    np.testing.assert_allclose(_vdot(diagram, plant), [(3.0 - 1.0 + 0.5) / 2.0], rtol=1e-15)


def test_actuation_identity_is_connected_directly():
    builder = DiagramBuilder()
    plant = _prismatic(builder, mass=4.0)
    tau = _source(builder, "controller", [2.0])
    assert connect_actuation(builder, plant, tau.get_output_port()) is None
    diagram = builder.Build()
    assert diagram.GetSubsystemByName("plant") is plant
    assert not any(isinstance(s, MatrixGain) for s in diagram.GetSystems())
    np.testing.assert_allclose(_vdot(diagram, plant), [0.5], rtol=1e-15)


def test_actuation_with_a_permuted_b_goes_through_b_pseudoinverse():
    builder = DiagramBuilder()
    plant = add_two_revolute(builder.AddNamedSystem("plant", MultibodyPlant(0.0)), actuated=("j2", "j1"))
    tau = np.array([0.7, -0.2])
    src = _source(builder, "controller", tau)
    gain = connect_actuation(builder, plant, src.get_output_port(), name="B+")
    assert isinstance(gain, MatrixGain) and gain.get_name() == "B+"
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    u = gain.get_output_port().Eval(gain.GetMyContextFromRoot(context))
    np.testing.assert_allclose(u, tau[::-1], atol=1e-15)  # u = B^+ tau, B a swap
    M = plant.CalcMassMatrix(plant.GetMyContextFromRoot(context))
    np.testing.assert_allclose(_vdot(diagram, plant), np.linalg.solve(M, tau), rtol=1e-12)


def test_bad_arguments():
    builder = DiagramBuilder()
    plant = _prismatic(builder)
    two = _source(builder, "two", [1.0, 2.0])
    with pytest.raises(ValueError, match="generalized_force_port has size 2, the plant has 1 velocities"):
        connect_actuation(builder, plant, two.get_output_port())
    with pytest.raises(ValueError, match=r"port 'y0' has size 2, the plant has 1 velocities"):
        connect_applied_forces(builder, plant, [two.get_output_port()])
    with pytest.raises(ValueError, match="ports must name at least one output port"):
        connect_applied_forces(builder, plant, [])

    under = DiagramBuilder()
    underactuated = add_two_revolute(under.AddNamedSystem("plant", MultibodyPlant(0.0)), actuated=("j1",))
    src = _source(under, "controller", [1.0, 2.0])
    with pytest.raises(ValueError, match="the plant has 1 actuators for 2 velocities"):
        connect_actuation(under, underactuated, src.get_output_port())
