# Tests of the model-based portion f = m^ f' + b^(v) (7.30-7.32).
"""Tests of :mod:`drake_manip.control.compensation`.

Expected values are the formula f = m^ f' + b_v v + f_c tanh(v / v_s) with
numpy, and the chapter's claim that with perfect estimates the plant seen
from f' is a unit mass (x'' = f' exactly).
"""

import math

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from drake_manip.control.compensation import MassFrictionCompensation
from drake_manip.robots.friction import FrictionModel, JointFriction
from plants import add_prismatic_mass


def _fixed(system, x, fprime):
    context = system.CreateDefaultContext()
    system.get_input_port_estimated_state().FixValue(context, x)
    system.get_input_port_commanded_acceleration().FixValue(context, fprime)
    return context


def _out(system, context):
    return np.asarray(system.get_output_port_generalized_force().Eval(context))


def test_mass_only():
    system = MassFrictionCompensation(2.5)
    np.testing.assert_allclose(_out(system, _fixed(system, [1.0, 3.0], [-4.0])), [-10.0], rtol=0)


def test_mass_and_friction_exactly():
    friction = FrictionModel(viscous=(0.5, 1.5), coulomb=(2.0, 0.3), smoothing_velocity=0.05)
    mass = np.array([3.0, 0.7])
    system = MassFrictionCompensation(mass, friction)
    x, fprime = np.array([0.1, -0.2, 0.02, -1.3]), np.array([1.5, -2.0])
    v = x[2:]
    expected = mass * fprime + np.array([0.5, 1.5]) * v + np.array([2.0, 0.3]) * np.tanh(v / 0.05)
    np.testing.assert_allclose(_out(system, _fixed(system, x, fprime)), expected, rtol=1e-15)
    np.testing.assert_array_equal(_out(system, _fixed(system, x, fprime)),
                                  mass * fprime + friction.force(v))


def test_scalar_mass_broadcasts_with_num_dofs():
    system = MassFrictionCompensation(2.0, num_dofs=3)
    out = _out(system, _fixed(system, np.zeros(6), [1.0, 2.0, 3.0]))
    np.testing.assert_allclose(out, [2.0, 4.0, 6.0])


def test_autodiff_matches_float():
    system = MassFrictionCompensation(1.7, FrictionModel(viscous=0.4, coulomb=1.1))
    system_ad = system.ToAutoDiffXd()
    x, fprime = np.array([0.0, 0.004]), np.array([2.2])
    y = _out(system, _fixed(system, x, fprime))
    y_ad = system_ad.get_output_port_generalized_force().Eval(_fixed(system_ad, x, fprime))
    assert isinstance(y_ad[0], AutoDiffXd)
    np.testing.assert_array_equal([e.value() for e in y_ad], y)


def test_sampled_holds_the_force():
    system = MassFrictionCompensation(2.0, sampling_period=0.1)
    context = _fixed(system, [0.0, 0.0], [3.0])
    np.testing.assert_array_equal(_out(system, context), [0.0])  # nothing sampled yet
    update = system.EvalUniquePeriodicDiscreteUpdate(context)
    np.testing.assert_allclose(update.get_vector(0).CopyToVector(), [6.0])


def test_sampled_takes_its_first_sample_at_initialization():
    system = MassFrictionCompensation(2.0, sampling_period=0.1)
    context = _fixed(system, [0.0, 0.0], [3.0])
    simulator = Simulator(system, context)
    simulator.Initialize()
    np.testing.assert_allclose(_out(system, context), [6.0])  # m^ f' = 2 * 3 before any step


def test_perfect_estimates_make_a_unit_mass():
    """m x'' + b(x') = f with f = m f' + b(x'): x'' = f', so x(t) = x0 + v0 t + f' t^2 / 2."""
    m, fprime, v0, t = 3.0, 0.8, 0.25, 1.2
    friction = FrictionModel(viscous=2.0, coulomb=1.5, smoothing_velocity=0.05)
    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(0.0))
    add_prismatic_mass(plant, m)
    real_friction = builder.AddSystem(JointFriction(friction, 1))
    comp = builder.AddSystem(MassFrictionCompensation(m, friction))
    command = builder.AddSystem(ConstantVectorSource([fprime]))
    builder.Connect(plant.get_state_output_port(), real_friction.get_input_port_estimated_state())
    builder.Connect(real_friction.get_output_port_generalized_force(),
                    plant.get_applied_generalized_force_input_port())
    builder.Connect(plant.get_state_output_port(), comp.get_input_port_estimated_state())
    builder.Connect(command.get_output_port(), comp.get_input_port_commanded_acceleration())
    builder.Connect(comp.get_output_port_generalized_force(), plant.get_actuation_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant.SetVelocities(plant.GetMyMutableContextFromRoot(context), [v0])
    simulator = Simulator(diagram, context)
    simulator.get_mutable_integrator().set_target_accuracy(1e-10)
    simulator.AdvanceTo(t)
    x = plant.GetPositionsAndVelocities(plant.GetMyContextFromRoot(context))
    np.testing.assert_allclose(x, [v0 * t + 0.5 * fprime * t**2, v0 + fprime * t], rtol=1e-8)


@pytest.mark.parametrize("args, kwargs, message", [
    ((0.0,), {}, "mass must be positive"),
    ((-1.0,), {}, "mass must be positive"),
    (([1.0, 2.0],), dict(num_dofs=3), "mass must be a scalar or have length 3"),
    ((1.0, "viscous"), {}, "friction must be a FrictionModel or None, got str"),
    ((1.0, FrictionModel(viscous=(1.0, 2.0))), {}, "viscous must be a scalar or have length 1"),
    ((1.0,), dict(num_dofs=0), "num_dofs must be a positive integer"),
    ((1.0,), dict(sampling_period=-0.1), "sampling_period must be positive"),
    ((math.nan,), {}, "mass must be finite"),
])
def test_bad_arguments(args, kwargs, message):
    with pytest.raises(ValueError, match=message):
        MassFrictionCompensation(*args, **kwargs)
