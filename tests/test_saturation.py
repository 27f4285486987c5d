# Tests of saturation made visible: the time each actuator sat at its effort limit, the warning, the figure's note.
"""Saturation and the gain limits of a figure run with user gains.

The actuation is a known function of time (a force F switched off at t1, from a
DisturbanceSource wired to the actuation input), so the time at the effort limit E < F is
t1 and the clamped motion from rest is x = E t^2 / 2 (the unclamped one F t^2 / 2).
The gain limit omega_sampling / 5 = 1 / (5 T) is section 7.4.1's.
"""

import warnings

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import PrismaticJoint, RevoluteJoint, SpatialInertia, UnitInertia

from drake_manip.design.limits import GainLimitWarning
from drake_manip.figures import Comparison, Figure, FigureRun
from drake_manip.figures.runner import run_figure, saturation_note
from drake_manip.loops import ActuatorSaturationWarning, build_one_dof_loop
from drake_manip.loops.simulation import LoopBuilder
from drake_manip.robots.disturbance import Constant, DisturbanceSource, Step

EFFORT, FORCE, T_OFF, DURATION, MASS = 10.0, 25.0, 0.3, 1.0, 2.0


def _slide(effort=EFFORT):
    plant = MultibodyPlant(0.0)
    body = plant.AddRigidBody("mass", SpatialInertia(MASS, np.zeros(3), UnitInertia(0, 0, 0)))
    joint = plant.AddJoint(PrismaticJoint("x", plant.world_frame(), body.body_frame(), [1, 0, 0]))
    plant.AddJointActuator("x_actuator", joint, effort_limit=effort)
    plant.Finalize()
    return plant


def _switched_force_loop(force=FORCE, effort=EFFORT):
    """u(t) = force for t < T_OFF, 0 after, on a mass whose actuator is limited to ``effort``."""
    lb = LoopBuilder("switched force")
    plant = lb.add("plant", _slide(effort))
    command = lb.add("command", DisturbanceSource(1, Constant(force), Step(T_OFF, -force)))
    lb.connect(command.get_output_port(), plant.get_actuation_input_port())
    lb.log("state", plant.get_state_output_port(), ["x", "xdot"])
    return lb.build(plant)


def test_the_time_at_the_effort_limit_is_recorded_and_warned_once():
    with pytest.warns(ActuatorSaturationWarning) as caught:
        result = _switched_force_loop().simulate(DURATION, max_step=1e-3)
    assert len(caught) == 1
    assert "x_actuator 30 %" in str(caught[0].message)
    assert result.saturation.keys() == {"x_actuator"}
    # read every 1 ms of simulated time: within two readings of T_OFF / DURATION
    assert result.saturation["x_actuator"] == pytest.approx(T_OFF / DURATION, abs=2e-3)
    assert result.saturated == result.saturation
    state = result["state"]
    before = state.time <= T_OFF
    # the plant clamps: x = E t^2 / (2 m), not F t^2 / (2 m)
    np.testing.assert_allclose(state["x"][before], EFFORT * state.time[before] ** 2 / (2 * MASS),
                               rtol=1e-6, atol=1e-12)


def test_an_actuator_below_its_limit_records_zero_and_does_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error", ActuatorSaturationWarning)
        result = _switched_force_loop(force=0.5 * EFFORT).simulate(DURATION)
    assert result.saturation == {"x_actuator": 0.0} and result.saturated == {}


def test_each_actuator_is_recorded_by_name():
    plant = MultibodyPlant(0.0)
    inertia = SpatialInertia.SolidSphereWithMass(1.0, 0.1)
    b1, b2 = plant.AddRigidBody("b1", inertia), plant.AddRigidBody("b2", inertia)
    j1 = plant.AddJoint(RevoluteJoint("j1", plant.world_frame(), b1.body_frame(), [0, 0, 1]))
    j2 = plant.AddJoint(RevoluteJoint("j2", b1.body_frame(), b2.body_frame(), [0, 0, 1]))
    plant.AddJointActuator("shoulder", j1, effort_limit=1.0)
    plant.AddJointActuator("elbow", j2, effort_limit=1.0)
    plant.Finalize()
    lb = LoopBuilder("two joints")
    lb.add("plant", plant)
    command = lb.add("command", DisturbanceSource(2, Constant([-3.0, 0.5])))
    lb.connect(command.get_output_port(), plant.get_actuation_input_port())
    lb.log("state", plant.get_state_output_port())
    with pytest.warns(ActuatorSaturationWarning, match="shoulder 100 %"):
        result = lb.build(plant).simulate(0.5)
    assert result.saturation == {"shoulder": 1.0, "elbow": 0.0}


def test_an_unwatched_run_records_nothing():
    result = _switched_force_loop().simulate(DURATION, monitor=False)
    assert result.saturation == {}


# ----------------------------------------------------------------------------- a figure's run

def _figure(run, options=("omega", "zeta", "period")):
    return Figure(name="saturation_probe", number="0", title="probe", section="7.4", equations=(),
                  run=run, options=options)


def _switched_run(predicted_force):
    def run(duration=None, omega=None, zeta=None, period=None):
        loop = _switched_force_loop()
        result = loop.simulate(DURATION, max_step=1e-3)
        x = float(result["state"].at(T_OFF)[0])
        comparison = Comparison("x(t1) [m]", predicted=predicted_force * T_OFF**2 / (2 * MASS),
                                measured=x, tolerance=1e-4)
        return FigureRun(diagram=loop.diagram, results={"run": result}, comparisons=[comparison],
                         plot=lambda fig: None, notes=dict(omega=omega))
    return run


def test_a_failed_prediction_while_saturated_says_so_and_the_warning_does_not_escape():
    with warnings.catch_warnings():
        warnings.simplefilter("error", ActuatorSaturationWarning)
        output = run_figure(_figure(_switched_run(FORCE)))  # predicts the unclamped force
    run = output.run
    assert not run.agrees
    assert run.saturation["x_actuator"] == pytest.approx(0.3, abs=2e-3)
    assert run.notes["saturation"] == ("actuators saturated 30 % of the run: "
                                       "the prediction assumes unsaturated torques")


def test_an_agreeing_prediction_while_saturated_has_no_note():
    output = run_figure(_figure(_switched_run(EFFORT)))  # predicts the clamped force
    assert output.run.agrees and output.run.saturation
    assert "saturation" not in output.run.notes


@pytest.mark.parametrize("omega, warns", [(50.0, True), (20.0, False), (10.0, False)])
def test_user_gains_past_the_sampling_limit_warn_naming_it(omega, warns):
    figure = _figure(_switched_run(EFFORT))
    period = 0.01  # omega_sampling / 5 = 1 / (5 T) = 20 rad/s
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        output = run_figure(figure, omega=omega, period=period)
    limit_warnings = [w for w in caught if issubclass(w.category, GainLimitWarning)]
    assert len(limit_warnings) == int(warns)
    if warns:
        message = str(limit_warnings[0].message)
        assert "omega_sampling/5 = 20 rad/s" in message and "sampling_period = 0.01 s" in message
        assert output.run.notes["gain_limits"] == message
    else:
        assert "gain_limits" not in output.run.notes


def _sampled_servo_run(duration=None, omega=None, zeta=None, period=None):
    loop = build_one_dof_loop(controller="servo", omega=omega or 5.0, zeta=zeta or 1.0,
                              desired=0.1, sampling_period=0.02)
    result = loop.simulate(0.2)
    return FigureRun(diagram=loop.diagram, results={"run": result}, comparisons=[],
                     plot=lambda fig: None, notes=dict(omega=omega or 5.0))


def test_the_sampling_period_of_the_figure_loop_is_checked_against_user_gains():
    """The servo samples every 20 ms: omega_sampling / 5 = 10 rad/s."""
    figure = _figure(_sampled_servo_run, options=("omega", "zeta"))
    with pytest.warns(GainLimitWarning, match=r"omega_sampling/5 = 10 rad/s \(sampling_period = 0.02 s\)"):
        output = run_figure(figure, omega=30.0)
    assert "omega_sampling/5" in output.run.notes["gain_limits"]
    with warnings.catch_warnings():
        warnings.simplefilter("error", GainLimitWarning)
        assert "gain_limits" not in run_figure(figure, omega=8.0).run.notes
        assert "gain_limits" not in run_figure(figure).run.notes  # the figure's own gains


def test_fig7_19_with_omega_100_says_its_actuators_saturated():
    """The figure's arm starts off its trajectory: omega = 100 commands more than the 1000 N m limit.

    The time at the limit is read off the logged torque (1 ms samples) independently of the monitor.
    """
    from drake_manip.figures import get_figure
    from drake_manip.robots.parameters import DEFAULT_EFFORT_LIMIT

    figure = get_figure("fig7_19")
    with pytest.raises(ValueError, match=r"takes omega in \[0.1, 40\] rad/s"):
        run_figure(figure, omega=100.0)  # the command line's range: refused before it runs
    with pytest.warns(ActuatorSaturationWarning):
        run = figure.run(omega=100.0)  # the figure's own run takes it
    run.notes["saturation"] = saturation_note(run)
    assert not run.agrees
    tau = run.results["perfect"]["tau"]
    at_limit = np.any(np.abs(tau.values) >= DEFAULT_EFFORT_LIMIT, axis=1)
    assert np.max(np.abs(tau.values)) > DEFAULT_EFFORT_LIMIT
    logged_fraction = at_limit.mean()
    recorded = max(run.results["perfect"].saturation.values())
    assert recorded == pytest.approx(logged_fraction, abs=3e-3)
    assert run.notes["saturation"].startswith("actuators saturated ")
    assert run.notes["saturation"].endswith(" % of the run: the prediction assumes unsaturated torques")


def test_a_period_that_is_not_the_servos_is_not_checked_against_its_gains():
    """The figure states its servo's limits (none: continuous) although the user gives a period."""
    def run(duration=None, omega=None, zeta=None, period=None):
        return FigureRun(diagram=None, results={}, comparisons=[], plot=lambda fig: None,
                         notes=dict(omega=omega, loop_limits={}))

    figure = _figure(run)
    with warnings.catch_warnings():
        warnings.simplefilter("error", GainLimitWarning)
        assert "gain_limits" not in run_figure(figure, omega=50.0, period=0.01).run.notes
    stated = _figure(lambda duration=None, omega=None, zeta=None, period=None: FigureRun(
        diagram=None, results={}, comparisons=[], plot=lambda fig: None,
        notes=dict(omega=omega, loop_limits=dict(delay=0.02))))
    with pytest.warns(GainLimitWarning, match="omega_delay"):
        run_figure(stated, omega=50.0, period=0.01)  # 1 / (3 delay) = 16.7 rad/s < 50
