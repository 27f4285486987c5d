# Tests of the control model on discrete plants: joint damping applied implicitly, (M + h D) a = tau - c - D v.
"""Joint damping on a discrete plant.

A discrete MultibodyPlant of step h solved by SAP (Drake's default ``lagged``)
applies joint damping implicitly: M (v+ - v)/h = tau - c(q, v) - D v+ (c = v + g of
7.64), so one step realizes a = (v+ - v)/h with (M + h D) a = tau - c(q, v) - D v.  A
continuous control model's tau = M a_d + c + D v therefore gives
(M + h D) a = M a_d; the control model of
:func:`~drake_manip.robots.control_model.add_implicit_damping` gives a = a_d.
TAMSI applies the damping explicitly (M a = tau - c - D v).

The targets run on tests/data/damped_wrist/damped_wrist_arm.urdf: the library's
7-DOF arm with joint 7 (inertia 0.001 kg m^2 about its axis) damped by
2 N m s/rad, so h D = 0.002 kg m^2 at 1 kHz.
"""

import functools
from pathlib import Path

import numpy as np
import pytest
from pydrake.multibody.plant import DiscreteContactApproximation, MultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.controllers import InverseDynamics
from pydrake.trajectories import PiecewisePolynomial

from drake_manip.control.computed_torque import ComputedTorqueController
from drake_manip.control.operational_space import OperationalSpaceController
from drake_manip.control.operational_task import OperationalTask
from drake_manip.loops.joint_loops import build_computed_torque_loop
from drake_manip.loops.simulation import LoopBuilder
from drake_manip.loops.task_trajectories import TaskTrajectorySource, circle
from drake_manip.loops.trajectories import DesiredTrajectorySource
from drake_manip.robots.control_model import (add_implicit_damping, implicit_damping_step,
                                              match_discrete_plant)
from drake_manip.robots.models import add_model, frame_pose, make_control_model, make_plant
from drake_manip.robots.user_robot import make_user_plant

H = 1e-3
WRIST_URDF = Path(__file__).parent / "data" / "damped_wrist" / "damped_wrist_arm.urdf"
Q0 = np.array([0.1, 0.6, -0.1, -1.3, 0.2, 0.9, 0.3])
Q = np.array([0.3, 0.5, -0.2, -1.2, 0.4, 0.8, 0.1])
V = np.array([0.5, -0.3, 0.2, 0.4, -0.6, 1.0, 2.0])
A_D = np.array([1.0, -2.0, 3.0, -1.0, 2.0, -3.0, 5.0])
JOINT_BOUND = 0.05               # rad, computed torque, max |q - q_d| on every joint
ORIENTATION_BOUND = np.radians(0.5)  # rad, the OSC's orientation error on the circle

APPROXIMATIONS = {"lagged": DiscreteContactApproximation.kLagged,
                  "similar": DiscreteContactApproximation.kSimilar,
                  "sap": DiscreteContactApproximation.kSap,
                  "tamsi": DiscreteContactApproximation.kTamsi}


def _discrete_plant(approximation="lagged", **params):
    plant = MultibodyPlant(time_step=H)
    plant.set_discrete_contact_approximation(APPROXIMATIONS[approximation])
    add_model(plant, "iiwa14", **params)
    plant.Finalize()
    return plant


def _mass_matrix(plant, q):
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    return plant.CalcMassMatrix(context)


def _step_acceleration(plant, tau):
    """(v+ - v)/h of one step of ``plant`` from (Q, V) under the actuation ``tau``."""
    context = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(context, np.concatenate([Q, V]))
    plant.get_actuation_input_port().FixValue(context, tau)
    Simulator(plant, context).AdvanceTo(plant.time_step())
    return (plant.GetVelocities(context) - V) / plant.time_step()


def _inverse_dynamics(control_model, a_d):
    """Drake's C++ InverseDynamics of ``control_model`` at (Q, V): what the computed torque applies."""
    law = InverseDynamics(control_model, InverseDynamics.InverseDynamicsMode.kInverseDynamics)
    context = law.CreateDefaultContext()
    law.get_input_port_estimated_state().FixValue(context, np.concatenate([Q, V]))
    law.get_input_port_desired_acceleration().FixValue(context, a_d)
    return law.get_output_port().Eval(context)


GEARED = dict(rotor_inertia=(2e-4,) * 7, gear_ratio=(50.0,) * 7,
              damping=(0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 2.0))


@pytest.mark.parametrize("approximation", ["lagged", "similar", "sap"])
def test_a_sap_step_applies_damping_implicitly_and_the_matched_model_inverts_it(approximation):
    plant = _discrete_plant(approximation, **GEARED)
    assert implicit_damping_step(plant) == H
    plain, _ = make_control_model("iiwa14", **GEARED)
    matched, _ = make_control_model("iiwa14", time_step=H, **GEARED)
    D = np.diag(GEARED["damping"])
    M = _mass_matrix(plant, Q)  # includes the plant's own reflected inertia eta^2 I_m
    # The matched model's M^ is the plant's M (with its reflected inertia) plus h D, no more.
    np.testing.assert_allclose(_mass_matrix(matched, Q), M + H * D, rtol=0, atol=1e-12)
    np.testing.assert_allclose(_mass_matrix(plain, Q), M, rtol=0, atol=1e-12)
    # One step under the matched torque realizes a_d exactly.
    a = _step_acceleration(plant, _inverse_dynamics(matched, A_D))
    np.testing.assert_allclose(a, A_D, rtol=0, atol=1e-9)
    # Under the continuous model's torque, (M + h D) a = M a_d: the step lags by h D.
    a_plain = _step_acceleration(plant, _inverse_dynamics(plain, A_D))
    np.testing.assert_allclose(a_plain, np.linalg.solve(M + H * D, M @ A_D), rtol=0, atol=1e-9)
    # The geared joints' reflected inertia eta^2 I_m = 0.5 kg m^2 dwarfs h D = 0.002 kg m^2.
    assert 1e-3 < abs(a_plain[6] - A_D[6]) / A_D[6] < 1e-2


def test_tamsi_and_continuous_plants_need_no_correction():
    plant = _discrete_plant("tamsi", **GEARED)
    assert implicit_damping_step(plant) == 0.0
    plain, _ = make_control_model("iiwa14", **GEARED)
    # TAMSI: M a = tau - c - D v, so the continuous model's torque realizes a_d.
    a = _step_acceleration(plant, _inverse_dynamics(plain, A_D))
    np.testing.assert_allclose(a, A_D, rtol=0, atol=1e-9)
    continuous, _ = make_plant("iiwa14")
    assert implicit_damping_step(continuous) == 0.0
    model, _ = make_plant("iiwa14")
    before = _mass_matrix(model, Q)
    np.testing.assert_array_equal(match_discrete_plant(model, continuous), np.zeros(7))
    np.testing.assert_array_equal(_mass_matrix(model, Q), before)


def test_added_inertia_is_h_times_the_models_damping():
    model, _ = make_plant("iiwa14", damping=(0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 2.0))
    before = _mass_matrix(model, Q)
    added = add_implicit_damping(model, 2e-3)
    np.testing.assert_allclose(added, 2e-3 * np.array([0.5] * 6 + [2.0]), rtol=1e-15)
    np.testing.assert_allclose(_mass_matrix(model, Q) - before, np.diag(added), atol=1e-15)
    # A scalar-converted copy (AutoDiffXd: Linearize, the AutoDiff laws) carries it too.
    ad = model.ToAutoDiffXd()
    ad_context = ad.CreateDefaultContext()
    ad.SetPositions(ad_context, Q)
    M_ad = np.array([[e.value() for e in row] for row in ad.CalcMassMatrix(ad_context)])
    np.testing.assert_allclose(M_ad - before, np.diag(added), atol=1e-15)
    # The same step again adds nothing more; another step is refused.
    np.testing.assert_array_equal(add_implicit_damping(model, 2e-3), added)
    np.testing.assert_allclose(_mass_matrix(model, Q) - before, np.diag(added), atol=1e-15)
    with pytest.raises(ValueError, match=r"already carries h D for time_step = 0\.002 s.*0\.001"):
        add_implicit_damping(model, 1e-3)
    # A model without damping (include_damping=False: D^ = 0) gets nothing.
    undamped, _ = make_control_model("iiwa14", include_damping=False, time_step=H)
    reference, _ = make_control_model("iiwa14", include_damping=False)
    np.testing.assert_array_equal(_mass_matrix(undamped, Q), _mass_matrix(reference, Q))


def test_bad_time_steps_and_unactuated_damped_joints_are_refused():
    model, _ = make_plant("iiwa14")
    with pytest.raises(ValueError, match=r"time_step.*-0\.001"):
        add_implicit_damping(model, -1e-3)
    with pytest.raises(ValueError, match=r"time_step.*at least 1e-06 s"):
        add_implicit_damping(model, 1e-8)
    with pytest.raises(ValueError, match=r"make_control_model.*time_step.*at least 1e-06 s"):
        make_control_model("iiwa14", time_step=1e-9)
    # flexible_joint's passive deflection joint is damped and has no actuator.
    with pytest.raises(ValueError, match=r"joint 'deflection' has damping .* no 1-DOF actuator"):
        make_control_model("flexible_joint", time_step=H)
    flexible = MultibodyPlant(time_step=0.0)
    add_model(flexible, "flexible_joint")
    flexible.GetJointByName("motor").set_default_damping(0.3)  # a damped, actuated joint first
    flexible.Finalize()
    before = _mass_matrix(flexible, [0.0, 0.0])
    with pytest.raises(ValueError, match="deflection"):
        add_implicit_damping(flexible, H)
    np.testing.assert_array_equal(_mass_matrix(flexible, [0.0, 0.0]), before)  # left unchanged
    with pytest.raises(ValueError, match="finalized"):
        add_implicit_damping(MultibodyPlant(time_step=0.0), H)
    with pytest.raises(ValueError, match="MultibodyPlant"):
        implicit_damping_step("plant")


# --- The targets: the damped-wrist arm at 1 kHz. ---------------------------------------------

FREQUENCY = 1.5                                                  # Hz of the joint motion
AMPLITUDE = np.array([0.2, 0.1, 0.2, 0.1, 0.3, 0.3, 1.0])       # rad; the wrist swings 1 rad


def _joint_trajectory(duration):
    t = np.linspace(0.0, duration, 201)
    w = 2 * np.pi * FREQUENCY
    q = Q0[:, None] + AMPLITUDE[:, None] * np.sin(w * t)[None, :]
    v0 = (AMPLITUDE * w)[:, None]
    v1 = (AMPLITUDE * w * np.cos(w * duration))[:, None]
    return PiecewisePolynomial.CubicWithContinuousSecondDerivatives(t, q, v0, v1)


def _wrist_arm_text(damping):
    text = WRIST_URDF.read_text()
    return text.replace('damping="2.0"', f'damping="{damping}"')


def _plants(time_step, compensate, urdf):
    plant, _ = make_user_plant(urdf, time_step=time_step)
    model, _ = make_user_plant(urdf)
    added = match_discrete_plant(model, plant) if compensate else np.zeros(7)
    return plant, model, added


@functools.lru_cache(maxsize=None)
def _computed_torque_error(time_step, compensate, urdf=WRIST_URDF, duration=2.0):
    plant, model, added = _plants(time_step, compensate, urdf)
    loop = LoopBuilder("computed torque, damped wrist")
    loop.add("plant", plant)
    trajectory = _joint_trajectory(duration)
    source = loop.add("q_d(t)", DesiredTrajectorySource(trajectory))
    controller = loop.add("computed torque", ComputedTorqueController(model, omega=20.0))
    loop.connect(plant.get_state_output_port(), controller.get_input_port_estimated_state())
    loop.connect(source.get_output_port_desired_state(), controller.get_input_port_desired_state())
    loop.connect(source.get_output_port_desired_acceleration(),
                 controller.get_input_port_desired_acceleration())
    loop.connect(controller.get_output_port_actuation(), plant.get_actuation_input_port())
    loop.log("state", plant.get_state_output_port(), publish_period=1e-3)
    loop.log("desired", source.get_output_port_desired_state(), publish_period=1e-3)
    result = loop.build(plant).simulate(duration, positions=Q0,
                                        velocities=trajectory.derivative(1).value(0.0).ravel(),
                                        max_step=1e-3)
    error = result["state"].values[:, :7] - result["desired"].values[:, :7]
    return np.max(np.abs(error), axis=0), added


@functools.lru_cache(maxsize=None)
def _osc_error(time_step, compensate, duration=2.0):
    plant, model, _ = _plants(time_step, compensate, WRIST_URDF)
    loop = LoopBuilder("operational space, damped wrist")
    loop.add("plant", plant)
    X0 = frame_pose(model, Q0)
    path = circle(X0.translation() + [0.0, -0.05, 0.0], 0.05, period=1.0, duration=duration,
                  axes=((0, 1, 0), (0, 0, 1)), ramp_time=0.3)
    source = loop.add("x_d(t): 5 cm circle", TaskTrajectorySource(path, X0.rotation()))
    osc = loop.add("osc", OperationalSpaceController(model, OperationalTask.pose(), omega=25.0,
                                                     zeta=0.9, posture=Q0, posture_omega=6.0,
                                                     torque_limits=None))
    loop.connect(plant.get_state_output_port(), osc.get_input_port_estimated_state())
    for name in ("X_WE_desired", "V_WE_desired", "A_WE_desired"):
        loop.connect(source.GetOutputPort(name), osc.GetInputPort(name))
    loop.connect(osc.get_output_port_actuation(), plant.get_actuation_input_port())
    loop.log("task_error", osc.get_output_port_task_error(), publish_period=1e-3)
    result = loop.build(plant).simulate(duration, positions=Q0, velocities=np.zeros(7),
                                        max_step=1e-3)
    assert osc.task.labels[:3] == ("rx", "ry", "rz")
    error = result["task_error"].values
    return np.max(np.abs(error[:, :3])), np.max(np.abs(error[:, 3:6]))


def test_computed_torque_tracks_the_damped_wrist_at_1khz():
    before, _ = _computed_torque_error(H, False)
    after, added = _computed_torque_error(H, True)
    np.testing.assert_allclose(added, H * np.array([0.5] * 6 + [2.0]), rtol=1e-15)
    # Uncompensated, the wrist answers with (M + h D)^-1 M of its commanded acceleration.
    assert before[6] > JOINT_BOUND
    assert np.max(after) <= JOINT_BOUND
    # On a continuous plant with the exact model the error is the integrator's (7.68 from e = 0).
    continuous, _ = _computed_torque_error(0.0, True)
    assert np.max(continuous) < 1e-4


def test_operational_space_control_tracks_the_circle_on_the_damped_wrist_at_1khz():
    rotation_before, _ = _osc_error(H, False)
    rotation_after, position_after = _osc_error(H, True)
    assert rotation_before > ORIENTATION_BOUND
    assert rotation_after <= ORIENTATION_BOUND
    assert position_after < 1e-3


def test_without_damping_the_compensation_changes_nothing(tmp_path):
    urdf = tmp_path / "undamped_wrist_arm.urdf"
    urdf.write_text(_wrist_arm_text(0.0).replace('damping="0.5"', 'damping="0.0"'))
    plain, _ = _computed_torque_error(H, False, urdf)
    matched, added = _computed_torque_error(H, True, urdf)
    np.testing.assert_array_equal(added, np.zeros(7))
    np.testing.assert_array_equal(plain, matched)
    assert np.max(plain) <= JOINT_BOUND


def test_the_computed_torque_builder_tells_its_control_model_the_step():
    damping = (0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 2.0)
    loop = build_computed_torque_loop("iiwa14", plant_params=dict(damping=damping), time_step=H,
                                      omega=20.0, desired=_joint_trajectory(1.0))
    M_model = _mass_matrix(loop.info["control_model"], Q0)
    M_plant = _mass_matrix(loop.plant, Q0)
    np.testing.assert_allclose(M_model - M_plant, H * np.diag(damping), atol=1e-12)
