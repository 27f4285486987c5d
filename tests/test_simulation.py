# Tests of LoopBuilder, ControlLoop.simulate, SimulationResult files and divergence reports.
"""Tests of :mod:`drake_manip.loops.simulation`.

Expected responses are closed forms: the critically damped PD loop on a
mass (7.22), x(t) = (x0 + (v0 + w x0) t) exp(-w t), and the positive-feedback
loop x'' = x, x(t) = x0 cosh t, which passes a limit L at t = acosh(L / x0).
"""

import csv
import math

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import LeafSystem
from pydrake.systems.primitives import ConstantVectorSource, MatrixGain

from drake_manip.control.pd import PDController
from drake_manip.loops.simulation import (LoopBuilder, NonFiniteInput, Signal, SimulationDiverged,
                                          SimulationResult)
from drake_manip.loops.wiring import connect_actuation, connect_applied_forces
from plants import add_prismatic_mass


def _prismatic(mass=1.0):
    plant = MultibodyPlant(0.0)
    add_prismatic_mass(plant, mass)
    return plant


def _pd_loop(omega=3.0, mass=2.0, goal=(0.0, 0.0), publish_period=None):
    """PD on a mass with k_p = m w^2, k_v = 2 m w (critical damping)."""
    lb = LoopBuilder("pd on a mass")
    plant = lb.add("plant", _prismatic(mass))
    pd = lb.add("pd", PDController(mass * omega**2, 2 * mass * omega, num_dofs=1))
    src = lb.add("goal", ConstantVectorSource(np.array(goal, dtype=float)))
    lb.connect(plant.get_state_output_port(), pd.get_input_port_estimated_state())
    lb.connect(src.get_output_port(), pd.get_input_port_desired_state())
    connect_actuation(lb.builder, plant, pd.get_output_port_generalized_force())
    lb.log("state", plant.get_state_output_port(), ["x", "xdot"], publish_period=publish_period)
    lb.log("force", pd.get_output_port_generalized_force())
    return lb.build(plant, omega=omega)


def _critical(t, x0, v0, w):
    return (x0 + (v0 + w * x0) * t) * np.exp(-w * t)


def _positive_feedback_loop():
    """u = x on a unit mass: x'' = x."""
    lb = LoopBuilder("positive feedback")
    plant = lb.add("plant", _prismatic(1.0))
    gain = lb.add("feedback", MatrixGain(np.array([[1.0, 0.0]])))
    lb.connect(plant.get_state_output_port(), gain.get_input_port())
    connect_actuation(lb.builder, plant, gain.get_output_port())
    lb.log("state", plant.get_state_output_port(), ["x", "xdot"])
    return lb.build(plant)


class _SqrtForce(LeafSystem):
    """f = sqrt(1 - x): finite for x <= 1, NaN past it."""

    def __init__(self):
        super().__init__()
        self._x = self.DeclareVectorInputPort("estimated_state", 2)
        self.DeclareVectorOutputPort("generalized_force", 1, self._calc)

    def _calc(self, context, output):
        output.SetFromVector([math.sqrt(1.0 - x) if (x := self._x.Eval(context)[0]) <= 1 else math.nan])


# ----------------------------------------------------------------------------- simulate

def test_simulate_matches_the_critically_damped_closed_form():
    w, x0, v0 = 3.0, 0.4, -0.5
    loop = _pd_loop(omega=w)
    assert loop.info == {"omega": w}
    assert loop.diagram.get_name() == "pd on a mass"
    result = loop.simulate(2.0, positions=[x0], velocities=[v0], accuracy=1e-9)
    state = result["state"]
    assert state.labels == ("x", "xdot")
    assert state.time[0] == 0.0 and result.final_time == pytest.approx(2.0)
    np.testing.assert_allclose(state["x"], _critical(state.time, x0, v0, w), atol=1e-7)
    np.testing.assert_allclose(state.final[0], _critical(2.0, x0, v0, w), atol=1e-7)
    force = result["force"]
    assert force.labels == ("generalized_force[0]",)
    np.testing.assert_allclose(force.values[0], [-2.0 * 9.0 * x0 - 2 * 2.0 * 3.0 * v0], rtol=1e-12)


def test_simulate_twice_starts_afresh():
    loop = _pd_loop()
    first = loop.simulate(0.5, positions=[1.0])
    second = loop.simulate(0.5, positions=[1.0])
    np.testing.assert_array_equal(first["state"].values, second["state"].values)
    assert second["state"].time[0] == 0.0


def test_simulate_from_a_prepared_context():
    loop = _pd_loop(omega=2.0)
    context = loop.create_context(positions=[0.3], velocities=[0.1])
    context.SetTime(1.0)
    result = loop.simulate(1.0, context=context, accuracy=1e-9)
    assert result["state"].time[0] == 1.0 and result.final_time == pytest.approx(2.0)
    np.testing.assert_allclose(result["state"].final[0], _critical(1.0, 0.3, 0.1, 2.0), atol=1e-7)


def test_publish_period_and_fixed_step():
    loop = _pd_loop(publish_period=0.1)
    result = loop.simulate(1.0, positions=[1.0], integrator="runge_kutta2", max_step=1e-3)
    np.testing.assert_allclose(result["state"].time, np.arange(11) * 0.1, atol=1e-12)
    np.testing.assert_allclose(result["state"]["x"], _critical(result["state"].time, 1.0, 0.0, 3.0), atol=1e-5)


def test_system_by_name():
    loop = _pd_loop()
    assert loop.system("pd").get_name() == "pd"


# ----------------------------------------------------------------------------- divergence

def test_divergence_names_time_and_state_and_keeps_the_logs():
    x0, limit = 0.1, 1e3
    loop = _positive_feedback_loop()
    with pytest.raises(SimulationDiverged) as info:
        loop.simulate(20.0, positions=[x0], divergence_limit=limit)
    err = info.value
    t_cross = math.acosh(limit / x0)  # x = x0 cosh t reaches the limit first (v = x0 sinh t < x)
    assert t_cross - 1e-6 <= err.time <= t_cross + 0.1  # detected within one step
    assert err.signal == "x_x"
    assert err.value > limit and err.value == pytest.approx(x0 * math.cosh(err.time), rel=1e-4)
    message = str(err)
    assert "'positive feedback'" in message and "x_x" in message
    assert f"t = {err.time:.6g} s" in message and "divergence limit 1000" in message
    state = err.result["state"]
    assert state.time[-1] == pytest.approx(err.time)
    assert err.result.final_time == pytest.approx(err.time)
    np.testing.assert_allclose(state["x"], x0 * np.cosh(state.time), rtol=1e-4)


def test_nan_in_the_loop_names_time_and_state():
    """f = sqrt(1 - x) from x0 = 0: the mass passes x = 1 and the force turns NaN."""
    lb = LoopBuilder("nan force")
    plant = lb.add("plant", _prismatic(1.0))
    sqrt = lb.add("sqrt force", _SqrtForce())
    zero = lb.add("zero", ConstantVectorSource(np.zeros(1)))
    lb.connect(zero.get_output_port(), plant.get_actuation_input_port())
    lb.connect(plant.get_state_output_port(), sqrt.get_input_port())
    connect_applied_forces(lb.builder, plant, [sqrt.get_output_port()])
    lb.log("state", plant.get_state_output_port())
    loop = lb.build(plant)
    with pytest.raises(SimulationDiverged) as info:
        loop.simulate(3.0)
    err = info.value
    message = str(err)
    assert "'nan force'" in message and f"t = {err.time:.6g} s" in message
    assert "x_x = " in message and "x_v = " in message and "NaN" in message
    state = err.result["state"]
    assert state.time[-1] <= err.time
    assert np.all(state.values[:, 0] <= 1.0)  # logged up to the last finite step
    assert state.values[-1, 0] > 0.99


def test_nan_actuation_at_the_start():
    loop = _pd_loop(goal=(math.nan, 0.0))
    with pytest.raises(NonFiniteInput, match=r"input port 'desired_state' of system ::pd on a mass::pd "
                                             r"fed by output 'y0' of ::pd on a mass::goal"):
        loop.simulate(1.0, positions=[0.25])


# ----------------------------------------------------------------------------- results and files

def _result():
    a = Signal(np.array([0.0, 0.5, 1.0]), np.array([[1.0, 2.0], [3.0, -4.0], [5.0, 1e-17]]), ("q", "v"))
    b = Signal(np.array([0.0, 1.0]), np.array([[0.125], [np.pi]]), ("u",))
    return SimulationResult({"state": a, "control/u": b}, final_time=1.25)


def test_signal_access_and_interpolation():
    s = _result()["state"]
    np.testing.assert_array_equal(s["v"], [2.0, -4.0, 1e-17])
    np.testing.assert_allclose(s.at(0.25), [2.0, -1.0])  # halfway between the first two samples
    np.testing.assert_allclose(s.at([0.75, 1.0]), [[4.0, -2.0], [5.0, 1e-17]])
    np.testing.assert_array_equal(s.final, [5.0, 1e-17])
    with pytest.raises(KeyError, match=r"no column 'w'; the columns are \['q', 'v'\]"):
        s["w"]


def test_result_access():
    result = _result()
    assert result.names == ["state", "control/u"]
    assert "state" in result and "other" not in result
    with pytest.raises(KeyError, match=r"no signal 'other'; logged are \['control/u', 'state'\]"):
        result["other"]


def test_npz_round_trip(tmp_path):
    result = _result()
    path = result.save_npz(tmp_path / "sub" / "run.npz")
    assert path == tmp_path / "sub" / "run.npz" and path.is_file()
    loaded = SimulationResult.load_npz(path)
    assert sorted(loaded.names) == sorted(result.names)
    assert loaded.final_time == 1.25
    for name in result.names:
        np.testing.assert_array_equal(loaded[name].time, result[name].time)
        np.testing.assert_array_equal(loaded[name].values, result[name].values)
        assert loaded[name].labels == result[name].labels


def test_npz_suffix_is_added_and_returned(tmp_path):
    path = _result().save_npz(tmp_path / "run")
    assert path == tmp_path / "run.npz" and path.is_file()


def test_npz_of_a_simulation(tmp_path):
    result = _pd_loop(publish_period=0.1).simulate(0.95, positions=[1.0])
    loaded = SimulationResult.load_npz(result.save_npz(tmp_path / "pd.npz"))
    assert loaded.final_time == pytest.approx(0.95)  # the last sample is at 0.9
    np.testing.assert_array_equal(loaded["state"].values, result["state"].values)


def test_csv_content(tmp_path):
    result = _result()
    paths = result.save_csv(tmp_path / "csv")
    assert paths == [tmp_path / "csv" / "state.csv", tmp_path / "csv" / "control" / "u.csv"]
    with paths[1].open() as f:
        assert list(csv.reader(f)) == [["time", "u"], ["0.0", "0.125"], ["1.0", repr(np.pi)]]
    with (tmp_path / "csv" / "state.csv").open() as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["time", "q", "v"]
    table = np.array(rows[1:], dtype=float)
    np.testing.assert_array_equal(table[:, 0], result["state"].time)
    np.testing.assert_array_equal(table[:, 1:], result["state"].values)  # repr round-trips exactly


# ----------------------------------------------------------------------------- bad arguments

def test_bad_simulate_arguments():
    loop = _pd_loop()
    with pytest.raises(ValueError, match="duration must be positive"):
        loop.simulate(0.0)
    with pytest.raises(ValueError, match="duration must be positive"):
        loop.simulate(-1.0)
    with pytest.raises(ValueError, match=r"positions must have length 1, got shape \(2,\)"):
        loop.simulate(1.0, positions=[0.0, 1.0])
    with pytest.raises(ValueError, match=r"velocities must have length 1"):
        loop.simulate(1.0, velocities=[])
    with pytest.raises(ValueError, match="positions must be finite"):
        loop.simulate(1.0, positions=[math.nan])
    with pytest.raises(ValueError, match="accuracy must be positive"):
        loop.simulate(1.0, accuracy=0.0)
    with pytest.raises(ValueError, match="max_step must be positive"):
        loop.simulate(1.0, max_step=-0.1)
    with pytest.raises(ValueError, match="divergence_limit must be positive"):
        loop.simulate(1.0, divergence_limit=0.0)
    with pytest.raises(ValueError, match="integrator must be one of .*'runge_kutta3'.*got 'rk4'"):
        loop.simulate(1.0, integrator="rk4")
    with pytest.raises(ValueError, match="give either context or positions/velocities, not both"):
        loop.simulate(1.0, context=loop.create_context(), positions=[0.0])


def test_bad_builder_arguments():
    with pytest.raises(ValueError, match="name must be a non-empty string"):
        LoopBuilder("")
    lb = LoopBuilder("loop")
    src = lb.add("src", ConstantVectorSource(np.zeros(2)))
    lb.log("a", src.get_output_port())
    with pytest.raises(ValueError, match="a log named 'a' exists already"):
        lb.log("a", src.get_output_port())
    with pytest.raises(ValueError, match="labels must have 2 entries"):
        lb.log("b", src.get_output_port(), ["only one"])
    with pytest.raises(ValueError, match="publish_period must be positive"):
        lb.log("c", src.get_output_port(), publish_period=0.0)
