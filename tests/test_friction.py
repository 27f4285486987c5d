# Tests of the friction model b(v) = b_v v + f_c tanh(v / v_s) and of JointFriction (7.29).
"""Tests of :mod:`drake_manip.robots.friction`; expected values are the formula written with math/numpy."""

import math

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from drake_manip.robots.friction import FrictionModel, JointFriction
from plants import add_prismatic_mass


def test_viscous_only():
    model = FrictionModel(viscous=2.5)
    np.testing.assert_allclose(model.force(np.array([0.4, -1.0])), [1.0, -2.5], rtol=1e-15)


def test_coulomb_is_tanh_smoothed():
    vs = 0.02
    model = FrictionModel(coulomb=3.0, smoothing_velocity=vs)
    # Documented smoothing: f_c tanh(v / v_s); at v = v_s it is tanh(1) = 0.7616 of f_c.
    np.testing.assert_allclose(model.force(np.array([vs])), [3.0 * math.tanh(1.0)], rtol=1e-15)
    np.testing.assert_allclose(model.force(np.array([0.0])), [0.0])
    # Far outside the band it is Coulomb friction, f_c sign(v).
    np.testing.assert_allclose(model.force(np.array([1.0, -1.0])), [3.0, -3.0], rtol=1e-15)


def test_viscous_plus_coulomb_per_joint():
    model = FrictionModel(viscous=(1.0, 0.5), coulomb=(2.0, 4.0), smoothing_velocity=0.1)
    v = np.array([0.05, -0.3])
    expected = np.array([1.0, 0.5]) * v + np.array([2.0, 4.0]) * np.tanh(v / 0.1)
    np.testing.assert_allclose(model.force(v), expected, rtol=1e-15)
    bv, fc = model.coefficients(2)
    np.testing.assert_array_equal(bv, [1.0, 0.5])
    np.testing.assert_array_equal(fc, [2.0, 4.0])


def test_force_of_autodiff_velocity_has_the_derivative():
    model = FrictionModel(viscous=1.0, coulomb=2.0, smoothing_velocity=0.01)
    v = np.array([AutoDiffXd(0.01, [1.0])])
    f = model.force(v)[0]
    assert f.value() == pytest.approx(0.01 + 2.0 * math.tanh(1.0), rel=1e-15)
    # d/dv [b_v v + f_c tanh(v / v_s)] = b_v + f_c / v_s (1 - tanh^2(v / v_s))
    assert f.derivatives()[0] == pytest.approx(1.0 + 2.0 / 0.01 * (1 - math.tanh(1.0) ** 2), rel=1e-12)


@pytest.mark.parametrize("kwargs, message", [
    (dict(viscous=-1.0), "viscous must be non-negative"),
    (dict(coulomb=-0.1), "coulomb must be non-negative"),
    (dict(viscous=(1.0, -1.0)), "viscous must be non-negative"),
    (dict(coulomb=math.inf), "coulomb must be finite"),
    (dict(smoothing_velocity=0.0), "smoothing_velocity must be positive"),
    (dict(smoothing_velocity=-1.0), "smoothing_velocity must be positive"),
])
def test_friction_model_bad_arguments(kwargs, message):
    with pytest.raises(ValueError, match=message):
        FrictionModel(**kwargs)


def test_coefficients_of_the_wrong_size():
    with pytest.raises(ValueError, match="viscous must be a scalar or have length 3"):
        FrictionModel(viscous=(1.0, 2.0)).coefficients(3)


# ----------------------------------------------------------------------------- the system

def _fixed(system, x):
    context = system.CreateDefaultContext()
    system.get_input_port_estimated_state().FixValue(context, x)
    return context


def test_joint_friction_outputs_minus_b_of_v():
    model = FrictionModel(viscous=(0.5, 2.0), coulomb=(1.0, 0.2), smoothing_velocity=0.05)
    system = JointFriction(model, 2)
    x = np.array([10.0, -3.0, 0.04, -0.7])  # positions do not matter
    out = system.get_output_port_generalized_force().Eval(_fixed(system, x))
    np.testing.assert_allclose(out, -model.force(x[2:]), rtol=1e-15)
    assert system.friction is model


def test_joint_friction_with_more_positions_than_velocities():
    system = JointFriction(FrictionModel(viscous=3.0), num_positions=3, num_velocities=2)
    assert system.get_input_port_estimated_state().size() == 5
    out = system.get_output_port_generalized_force().Eval(_fixed(system, [1, 2, 3, 0.5, -1.0]))
    np.testing.assert_allclose(out, [-1.5, 3.0])


def test_joint_friction_autodiff_matches_float():
    model = FrictionModel(viscous=0.5, coulomb=1.0)
    system = JointFriction(model, 1)
    system_ad = system.ToAutoDiffXd()
    x = np.array([0.0, 0.003])
    y = system.get_output_port_generalized_force().Eval(_fixed(system, x))
    y_ad = system_ad.get_output_port_generalized_force().Eval(_fixed(system_ad, x))
    np.testing.assert_array_equal([e.value() for e in y_ad], y)


def test_viscous_friction_decays_velocity_exponentially():
    """m v' = -b v on a free prismatic mass: v(t) = v0 exp(-b t / m)."""
    m, b, v0, t = 2.0, 3.0, 1.5, 0.8
    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(0.0))
    add_prismatic_mass(plant, m)
    friction = builder.AddSystem(JointFriction(FrictionModel(viscous=b), 1))
    zero = builder.AddSystem(ConstantVectorSource(np.zeros(1)))
    builder.Connect(plant.get_state_output_port(), friction.get_input_port_estimated_state())
    builder.Connect(friction.get_output_port_generalized_force(),
                    plant.get_applied_generalized_force_input_port())
    builder.Connect(zero.get_output_port(), plant.get_actuation_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant.SetVelocities(plant.GetMyMutableContextFromRoot(context), [v0])
    simulator = Simulator(diagram, context)
    simulator.get_mutable_integrator().set_target_accuracy(1e-10)
    simulator.AdvanceTo(t)
    v = plant.GetVelocities(plant.GetMyContextFromRoot(context))
    np.testing.assert_allclose(v, [v0 * math.exp(-b * t / m)], rtol=1e-7)


def test_joint_friction_bad_arguments():
    with pytest.raises(ValueError, match="friction must be a FrictionModel, got float"):
        JointFriction(1.0, 1)
    with pytest.raises(ValueError, match="num_positions must be a positive integer"):
        JointFriction(FrictionModel(), 0)
    with pytest.raises(ValueError, match="num_velocities must be a positive integer"):
        JointFriction(FrictionModel(), 1, 0)
    with pytest.raises(ValueError, match="coulomb must be a scalar or have length 3"):
        JointFriction(FrictionModel(coulomb=(1.0, 2.0)), 3)
