# Tests of what stops a simulation: the limits, step collapse, the wall-clock budget, bad inputs, short periods.
"""Divergence that cannot be outrun, and failures that are not divergences.

Closed forms: the positive-feedback loop u = k x on a unit mass, x'' = k x, from rest at x0 has
x = x0 cosh(sqrt(k) t), v = x0 sqrt(k) sinh(sqrt(k) t) and u = k x; each passes a limit L at the
time the inverse hyperbolic function gives.
"""

import math
import time

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import LeafSystem
from pydrake.systems.primitives import ConstantVectorSource, MatrixGain

from drake_manip.control.pd import PDController
from drake_manip.loops import (NonFiniteInput, SimulationDiverged, UnconnectedInput,
                               build_computed_torque_loop, build_independent_pd_loop,
                               build_one_dof_loop, simulation_limits)
from drake_manip.loops.divergence import SimulationLimits, current_limits
from drake_manip.loops.simulation import LoopBuilder
from drake_manip.loops.wiring import connect_actuation, connect_applied_forces
from drake_manip.robots.disturbance import Noise, Sinusoid
from plants import add_prismatic_mass


def _feedback_loop(k):
    """u = k x on a unit mass."""
    lb = LoopBuilder("positive feedback")
    plant = lb.add("plant", add_prismatic_mass(MultibodyPlant(0.0), 1.0))
    gain = lb.add("feedback", MatrixGain(np.array([[k, 0.0]])))
    lb.connect(plant.get_state_output_port(), gain.get_input_port())
    connect_actuation(lb.builder, plant, gain.get_output_port())
    lb.log("state", plant.get_state_output_port(), ["x", "xdot"])
    return lb.build(plant)


def test_the_rate_limit_stops_a_run_whose_state_stays_small():
    k, x0, rate = 4.0, 0.1, 50.0
    with pytest.raises(SimulationDiverged) as info:
        _feedback_loop(k).simulate(10.0, positions=[x0], rate_limit=rate, divergence_limit=1e9,
                                   torque_limit=1e9)
    err = info.value
    t_cross = math.asinh(rate / (x0 * math.sqrt(k))) / math.sqrt(k)
    assert err.reason == "rate limit" and err.signal == "x_v"
    assert t_cross - 1e-9 <= err.time <= t_cross + 0.2  # within one step (max_step = 0.1 s)
    assert err.value == pytest.approx(x0 * math.sqrt(k) * math.sinh(math.sqrt(k) * err.time), rel=1e-4)
    assert "rate limit 50" in str(err) and f"t = {err.time:.6g} s" in str(err)
    assert err.result["state"].time[-1] == pytest.approx(err.time)


def test_the_torque_limit_stops_a_run_on_its_actuation():
    k, x0, torque = 4.0, 0.1, 100.0
    with pytest.raises(SimulationDiverged) as info:
        _feedback_loop(k).simulate(10.0, positions=[x0], torque_limit=torque, rate_limit=1e9,
                                   divergence_limit=1e9)
    err = info.value
    t_cross = math.acosh(torque / (k * x0)) / math.sqrt(k)
    assert err.reason == "torque limit" and err.signal == "x_actuator[0]"
    assert t_cross <= err.time <= t_cross + 0.2
    assert err.value == pytest.approx(k * x0 * math.cosh(math.sqrt(k) * err.time), rel=1e-4)
    assert "actuation x_actuator[0]" in str(err) and "torque limit 100" in str(err)


def test_the_torque_limit_watches_the_applied_generalized_forces_too():
    """f = k x into applied_generalized_force, zero actuation: x'' = k x as above."""
    k, x0, torque = 4.0, 0.1, 100.0
    lb = LoopBuilder("pushed")
    plant = lb.add("plant", add_prismatic_mass(MultibodyPlant(0.0), 1.0))
    zero = lb.add("zero", ConstantVectorSource(np.zeros(1)))
    push = lb.add("push", MatrixGain(np.array([[k, 0.0]])))
    lb.connect(zero.get_output_port(), plant.get_actuation_input_port())
    lb.connect(plant.get_state_output_port(), push.get_input_port())
    connect_applied_forces(lb.builder, plant, [push.get_output_port()])
    lb.log("state", plant.get_state_output_port(), ["x", "xdot"])
    with pytest.raises(SimulationDiverged) as info:
        lb.build(plant).simulate(10.0, positions=[x0], torque_limit=torque, rate_limit=1e9,
                                 divergence_limit=1e9)
    err = info.value
    t_cross = math.acosh(torque / (k * x0)) / math.sqrt(k)
    assert err.reason == "torque limit" and err.signal == "applied_generalized_force[0]"
    assert t_cross <= err.time <= t_cross + 0.2
    assert err.value == pytest.approx(k * x0 * math.cosh(math.sqrt(k) * err.time), rel=1e-4)


def test_the_issue_case_a_stiff_sampled_pd_stops_on_step_collapse():
    """Two-link PD, k_p = 1e6 sampled at 10 ms, limits out of reach: the step collapses, |v| stays small."""
    loop = build_independent_pd_loop(plant_params=dict(effort_limit=1e12), kp=[1e6, 1e6],
                                     kv=[1e3, 1e3], sampling_period=0.01, desired=[0.5, 0.3],
                                     coupling=False)
    duration = 1.0
    with pytest.raises(SimulationDiverged) as info:
        loop.simulate(duration, positions=[0.0, 0.0], max_wall_time=300.0)
    err = info.value
    assert err.reason == "step collapse" and err.signal == "step size"
    assert err.value < 1e-6 * duration  # the default floor
    assert 0 < err.time < 0.1 * duration
    assert "the last 2000 steps averaged" in str(err) and "min_step = 1e-06 s" in str(err)
    state = err.result["state"]
    assert state.time[-1] <= err.time and np.all(np.isfinite(state.values))
    assert np.max(np.abs(state.values)) < 1e4  # no state, rate or torque limit was near


def test_a_fixed_step_below_the_floor_is_not_a_collapse():
    """The floor stays under half the largest step: 10,000 steps of 1e-7 s against min_step 1e-6 s."""
    loop = _feedback_loop(-1.0)  # x'' = -x: a harmonic oscillator, x = x0 cos t
    result = loop.simulate(1e-3, positions=[0.5], max_step=1e-7, fixed_step=True,
                           integrator="runge_kutta2", min_step=1e-6)
    np.testing.assert_allclose(result["state"]["x"][-1], 0.5 * math.cos(1e-3), rtol=1e-9)


class _Slow(LeafSystem):
    """y = 0, computed slowly (each evaluation sleeps 20 ms)."""

    def __init__(self):
        super().__init__()
        self.DeclareVectorOutputPort("y", 1, self._calc)
        self.DeclareContinuousState(1)

    def _calc(self, context, output):
        time.sleep(0.02)
        output.SetFromVector([0.0])

    def DoCalcTimeDerivatives(self, context, derivatives):
        derivatives.get_mutable_vector().SetFromVector([1.0])


def _slow_loop():
    lb = LoopBuilder("slow")
    plant = lb.add("plant", add_prismatic_mass(MultibodyPlant(0.0), 1.0))
    slow = lb.add("slow", _Slow())
    lb.connect(slow.get_output_port(), plant.get_actuation_input_port())
    lb.log("state", plant.get_state_output_port(), ["x", "xdot"])
    return lb.build(plant)


def test_the_wall_clock_budget_stops_the_run_and_keeps_the_logs():
    with pytest.raises(SimulationDiverged) as info:
        _slow_loop().simulate(100.0, max_wall_time=0.3)
    err = info.value
    assert err.reason == "wall time" and err.signal == "wall time" and err.value > 0.3
    assert err.time < 100.0
    assert "past max_wall_time = 0.3 s" in str(err) and "was stopped" in str(err)
    assert err.result["state"].time.size > 0


def test_simulation_limits_sets_the_defaults_inside_the_block_only():
    assert current_limits() == SimulationLimits()
    with simulation_limits(rate_limit=1.0) as limits:
        assert current_limits() is limits and limits.rate_limit == 1.0
        with pytest.raises(SimulationDiverged, match="rate limit 1"):
            _feedback_loop(-1.0).simulate(1.0, positions=[2.0])  # |v| = 2 sin t passes 1
        # an argument of simulate() wins over the block's default
        result = _feedback_loop(-1.0).simulate(1.0, positions=[2.0], rate_limit=10.0)
        np.testing.assert_allclose(result["state"]["x"][-1], 2 * math.cos(1.0), rtol=1e-5)
        with simulation_limits(min_step=1e-3):
            assert current_limits().rate_limit == 1.0 and current_limits().min_step == 1e-3
        assert current_limits().min_step is None
    assert current_limits() == SimulationLimits()


def test_the_wall_clock_budget_of_a_block_is_shared_by_its_runs():
    start = time.perf_counter()
    with simulation_limits(max_wall_time=0.5):
        with pytest.raises(SimulationDiverged) as first:
            _slow_loop().simulate(100.0, max_wall_time=60.0)  # the block's end comes first
        assert "the wall-clock budget of its simulation_limits block" in str(first.value)
        with pytest.raises(SimulationDiverged) as second:
            _slow_loop().simulate(100.0)  # starts with the budget used up: stops at once
        assert second.value.reason == "wall time"
        with simulation_limits(max_wall_time=100.0):  # a nested block keeps the earlier end
            with pytest.raises(SimulationDiverged):
                _slow_loop().simulate(100.0)
    assert first.value.reason == "wall time" and 0.5 <= time.perf_counter() - start
    assert second.value.result["state"].time.size <= 3
    assert current_limits().deadline is None


@pytest.mark.parametrize("kwargs, message", [
    (dict(max_wall_time=0.0), "max_wall_time must be positive"),
    (dict(rate_limit=-1.0), "rate_limit must be positive"),
    (dict(torque_limit=math.nan), "torque_limit must be finite"),
    (dict(min_step=0.0), "min_step must be positive"),
])
def test_bad_limits_are_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        _feedback_loop(-1.0).simulate(1.0, **kwargs)
    with pytest.raises(ValueError, match=message):
        with simulation_limits(**kwargs):
            pass


# ----------------------------------------------------------------------------- not divergences

def _pd(goal, connect_state=True):
    lb = LoopBuilder("pd")
    plant = lb.add("plant", add_prismatic_mass(MultibodyPlant(0.0), 1.0))
    pd = lb.add("pd", PDController(4.0, 4.0, num_dofs=1))
    src = lb.add("goal", ConstantVectorSource(np.array(goal, dtype=float)))
    if connect_state:
        lb.connect(plant.get_state_output_port(), pd.get_input_port_estimated_state())
    lb.connect(src.get_output_port(), pd.get_input_port_desired_state())
    connect_actuation(lb.builder, plant, pd.get_output_port_generalized_force())
    lb.log("state", plant.get_state_output_port(), ["x", "xdot"])
    return lb.build(plant)


def test_a_nan_desired_state_is_a_non_finite_input_naming_system_port_and_source():
    with pytest.raises(NonFiniteInput) as info:
        _pd([0.0, math.inf]).simulate(1.0)
    err = info.value
    assert isinstance(err, ValueError) and not isinstance(err, SimulationDiverged)
    assert err.system == "::pd::pd" and err.port == "desired_state"
    assert "fed by output 'y0' of ::pd::goal" in str(err) and "entry 1 is inf" in str(err)


def test_an_unconnected_estimated_state_is_named_before_the_first_step():
    with pytest.raises(UnconnectedInput) as info:
        _pd([0.0, 0.0], connect_state=False).simulate(1.0)
    err = info.value
    assert isinstance(err, ValueError) and not isinstance(err, SimulationDiverged)
    assert err.system == "::pd::pd" and err.port == "estimated_state"
    assert "input port 'estimated_state' of system ::pd::pd" in str(err)


def test_a_nan_sinusoid_phase_is_refused_at_construction():
    with pytest.raises(ValueError, match=r"Sinusoid.phase must be finite \(rad\), got nan"):
        Sinusoid(1.0, 2.0, phase=math.nan)


# ----------------------------------------------------------------------------- periods

TINY = 1e-300


@pytest.mark.parametrize("build, name", [
    (lambda: build_one_dof_loop(sampling_period=TINY), "sampling_period"),
    (lambda: build_one_dof_loop(delay=TINY), "delay"),
    (lambda: build_one_dof_loop(log_period=TINY), "log_period"),
    (lambda: build_one_dof_loop(controller="pd", omega=5.0, delay=0.01, delay_steps=100_000),
     "delay / delay_steps"),
    (lambda: build_independent_pd_loop(sampling_period=TINY), "sampling_period"),
    (lambda: build_independent_pd_loop(delay=TINY), "delay"),
    (lambda: build_independent_pd_loop(log_period=TINY), "log_period"),
    (lambda: build_computed_torque_loop(sampling_period=TINY), "sampling_period"),
    (lambda: build_computed_torque_loop(delay=TINY), "delay"),
    (lambda: build_computed_torque_loop(log_period=TINY), "log_period"),
    (lambda: Noise(1.0, period=TINY), "Noise.period"),
])
def test_a_period_below_one_microsecond_is_refused_at_construction(build, name):
    with pytest.raises(ValueError, match=rf"{name} must be at least 1e-06 s, got (.* = )?1e-(300|07)"):
        build()


def test_a_max_step_that_would_need_over_1e8_steps_is_refused():
    loop = _feedback_loop(-1.0)
    with pytest.raises(ValueError, match=r"max_step must be at least duration / 1e\+08 = 2e-08 s, "
                                         r"got 1e-300: the run would take over 1e\+08 steps"):
        loop.simulate(2.0, max_step=TINY)


def test_a_log_period_below_one_microsecond_is_refused_by_the_builder():
    lb = LoopBuilder("loop")
    src = lb.add("src", ConstantVectorSource(np.zeros(1)))
    with pytest.raises(ValueError, match="publish_period must be at least 1e-06 s, got 1e-300"):
        lb.log("a", src.get_output_port(), publish_period=TINY)
    lb.log("b", src.get_output_port(), publish_period=1e-6)  # the floor itself is accepted


def test_a_control_model_of_another_robot_is_named_when_connected():
    """A 7-DOF control model's controller on the two-link plant: 14 state entries against 4."""
    from drake_manip import ComputedTorqueController, make_plant

    iiwa, _ = make_plant("iiwa14")
    loop = LoopBuilder("7-DOF model on a two-link arm")
    plant = loop.add("plant", make_plant("two_link_arm")[0])
    ct = loop.add("computed torque", ComputedTorqueController(iiwa, omega=5.0))
    with pytest.raises(ValueError, match=r"cannot connect plant.state \(size 4\) to computed "
                                         r"torque.estimated_state \(size 14\).*control model"):
        loop.connect(plant.get_state_output_port(), ct.get_input_port_estimated_state())
