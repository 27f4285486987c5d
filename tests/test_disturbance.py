# Tests of the disturbance sources f_dist(t) (7.38): values against numpy, noise statistics.
"""Tests of :mod:`drake_manip.robots.disturbance`."""

import math

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from drake_manip.robots.disturbance import Constant, DisturbanceSource, Noise, Sinusoid, Step
from plants import add_prismatic_mass


def _port_value(source, t):
    context = source.CreateDefaultContext()
    context.SetTime(t)
    return np.asarray(source.get_output_port_generalized_force().Eval(context))


def test_constant():
    source = DisturbanceSource(2, Constant([1.5, -2.0]))
    for t in (0.0, 0.3, 100.0):
        np.testing.assert_array_equal(_port_value(source, t), [1.5, -2.0])
        np.testing.assert_array_equal(source.value(t), [1.5, -2.0])


def test_scalar_value_applies_to_every_coordinate():
    np.testing.assert_array_equal(DisturbanceSource(3, Constant(0.5)).value(1.0), [0.5, 0.5, 0.5])


def test_step_before_and_after():
    source = DisturbanceSource(2, Step(1.0, [3.0, -1.0]))
    np.testing.assert_array_equal(_port_value(source, 0.0), [0.0, 0.0])
    np.testing.assert_array_equal(_port_value(source, 0.999), [0.0, 0.0])
    np.testing.assert_array_equal(_port_value(source, 1.0), [3.0, -1.0])
    np.testing.assert_array_equal(_port_value(source, 7.0), [3.0, -1.0])


def test_sinusoid_against_numpy():
    amplitude, w, phi = np.array([2.0, 0.5]), 3.0, 0.4
    source = DisturbanceSource(2, Sinusoid(amplitude, w, phi))
    for t in np.linspace(0.0, 4.0, 9):
        np.testing.assert_allclose(_port_value(source, t), amplitude * np.sin(w * t + phi), atol=1e-15)


def test_components_are_summed():
    source = DisturbanceSource(1, Constant(1.0), Step(0.5, 2.0), Sinusoid(1.0, math.pi))
    np.testing.assert_allclose(source.value(0.25), [1.0 + math.sin(math.pi / 4)], atol=1e-15)
    np.testing.assert_allclose(source.value(1.5), [1.0 + 2.0 + math.sin(1.5 * math.pi)], atol=1e-15)
    np.testing.assert_array_equal(DisturbanceSource(2).value(3.0), [0.0, 0.0])
    assert len(source.components) == 3


def test_noise_reproducible_and_seed_dependent():
    a, b, c = (DisturbanceSource(2, Noise(1.0, period=0.01, seed=s)) for s in (4, 4, 5))
    times = np.linspace(0.0, 1.0, 37)
    va = np.array([a.value(t) for t in times])
    np.testing.assert_array_equal(va, [b.value(t) for t in times])
    assert not np.allclose(va, [c.value(t) for t in times])
    np.testing.assert_array_equal(_port_value(a, 0.123), a.value(0.123))


def test_noise_is_piecewise_constant_over_its_period():
    period = 0.02
    source = DisturbanceSource(1, Noise(1.0, period=period, seed=9))
    for k in (0, 1, 2, 15, 16):
        inside = [source.value((k + f) * period)[0] for f in (0.0, 0.3, 0.7, 0.999)]
        assert inside == [inside[0]] * 4, k
        assert inside[0] != source.value((k + 1.0) * period)[0]  # a new draw next period


def test_noise_mean_and_std():
    """Over N periods the sample mean is within 5 std/sqrt(N), the sample std within 5/sqrt(2N)."""
    std, period, n = np.array([0.3, 2.0]), 0.01, 8000
    source = DisturbanceSource(2, Noise(std, period=period, seed=11))
    samples = np.array([source.value((k + 0.5) * period) for k in range(n)])
    np.testing.assert_array_less(np.abs(samples.mean(axis=0)), 5 * std / math.sqrt(n))
    np.testing.assert_array_less(np.abs(samples.std(axis=0, ddof=1) / std - 1), 5 / math.sqrt(2 * n))
    # The coordinates are independent draws.
    assert abs(np.corrcoef(samples.T)[0, 1]) < 5 / math.sqrt(n)


def test_autodiff_matches_float():
    source = DisturbanceSource(2, Step(0.2, 1.0), Sinusoid([1.0, 2.0], 5.0), Noise(0.1, seed=2))
    source_ad = source.ToAutoDiffXd()
    context = source_ad.CreateDefaultContext()
    context.SetTime(AutoDiffXd(0.7))
    y_ad = source_ad.get_output_port_generalized_force().Eval(context)
    np.testing.assert_array_equal([e.value() for e in y_ad], source.value(0.7))


def test_step_force_on_a_mass():
    """f = F for t >= t0 on a free mass: x(t) = F (t - t0)^2 / (2 m) after the step."""
    m, force, t0, t = 2.0, 3.0, 0.4, 1.0
    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(0.0))
    add_prismatic_mass(plant, m)
    source = builder.AddSystem(DisturbanceSource(1, Step(t0, force)))
    zero = builder.AddSystem(ConstantVectorSource(np.zeros(1)))
    builder.Connect(source.get_output_port_generalized_force(),
                    plant.get_applied_generalized_force_input_port())
    builder.Connect(zero.get_output_port(), plant.get_actuation_input_port())
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.get_mutable_integrator().set_target_accuracy(1e-10)
    simulator.get_mutable_integrator().set_maximum_step_size(0.01)
    simulator.AdvanceTo(t)
    x = plant.GetPositions(plant.GetMyContextFromRoot(simulator.get_context()))
    np.testing.assert_allclose(x, [force * (t - t0) ** 2 / (2 * m)], rtol=1e-6)


# ----------------------------------------------------------------------------- bad arguments

@pytest.mark.parametrize("components, message", [
    ((Constant([1.0, 2.0, 3.0]),), "value has 3 values; the disturbance has size 2"),
    ((Step(0.0, [1.0, 2.0, 3.0]),), "value has 3 values; the disturbance has size 2"),
    ((Sinusoid([1.0, 2.0, 3.0], 1.0),), "amplitude has 3 values; the disturbance has size 2"),
    ((Noise([0.1, 0.2, 0.3]),), "std has 3 values; the disturbance has size 2"),
    ((1.0,), "components must be Constant, Step, Sinusoid or Noise, got float"),
])
def test_wrong_components(components, message):
    with pytest.raises(ValueError, match=message):
        DisturbanceSource(2, *components)


@pytest.mark.parametrize("make, message", [
    (lambda: Step(-1.0, 1.0), "time must be non-negative"),
    (lambda: Constant(math.nan), "Constant.value must be finite"),
    (lambda: Sinusoid(1.0, -2.0), "frequency must be non-negative"),
    (lambda: Noise(1.0, period=0.0), "period must be positive"),
    (lambda: Noise(-1.0), "std must be non-negative"),
    (lambda: Noise(1.0, seed=-3), "seed must be a non-negative integer"),
    (lambda: Noise(1.0, seed=1.5), "seed must be a non-negative integer"),
    (lambda: DisturbanceSource(0), "size must be a positive integer"),
])
def test_bad_arguments(make, message):
    with pytest.raises(ValueError, match=message):
        make()
