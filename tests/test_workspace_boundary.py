# Operational space control at the workspace boundary and at joint limits: the targets of the handling.
"""The OSC's singular-direction handling and joint-limit handling against their targets.

Closest reachable points are found independently of the controller: by
scipy's bounded minimization of |p(q) - target| over the joint box, from
several starts, on the forward kinematics of a fresh plant.
"""

import math

import numpy as np
import pytest
from pathlib import Path
from pydrake.systems.primitives import ConstantVectorSource
from scipy.optimize import minimize

from drake_manip.control.joint_limits import JointLimitHandling, mid_range_posture
from drake_manip.control.operational_space import OperationalSpaceController, OperationalSpaceOptions
from drake_manip.control.singularity import SingularityHandling, blend_weights, smooth_step
from drake_manip.control.task_space import OperationalTask
from drake_manip.figures import workspace_boundary as wb
from drake_manip.loops.simulation import LoopBuilder
from drake_manip.loops.task_trajectories import TaskTrajectorySource, circle, straight_line
from drake_manip.robots import frame_pose, make_plant
from drake_manip.robots.user_robot import make_user_plant

VENDOR_URDF = Path(__file__).parent / "data" / "vendor_arm" / "urdf" / "vendor_arm.urdf"


def _point(plant, frame_name):
    context = plant.CreateDefaultContext()
    frame = plant.GetFrameByName(frame_name)

    def point(q):
        plant.SetPositions(context, q)
        return frame.CalcPoseInWorld(context).translation()

    return point


def _closest_reachable(plant, frame_name, target, starts):
    """argmin_q |p(q) - target| over the joint box (scipy, several starts): the closest point."""
    point = _point(plant, frame_name)
    bounds = list(zip(plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()))
    best = None
    for q in starts:
        res = minimize(lambda q: float(np.sum((point(q) - target) ** 2)), q, bounds=bounds,
                       method="L-BFGS-B", options=dict(ftol=1e-15, gtol=1e-12, maxiter=2000))
        if best is None or res.fun < best.fun:
            best = res
    return point(best.x)


def _check_run(plant, frame_name, result, t_boundary, closest):
    t, x = result["state"].time, result["state"].values
    n = plant.num_positions()
    q, v = x[:, :n], x[:, n:]
    speed = np.max(np.abs(v), axis=1)
    lower, upper = plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()
    assert np.max(speed[t >= t_boundary]) <= 3.0
    assert np.all(q > lower) and np.all(q < upper)
    assert speed[-1] < 0.05
    assert np.linalg.norm(_point(plant, frame_name)(q[-1]) - closest) < 0.01


# ----------------------------------------------------------------------------- the 7-DOF arm
@pytest.mark.parametrize("beyond", [0.05, 0.0])
def test_iiwa_driven_past_and_to_its_reach_stops_at_the_boundary(beyond):
    loop, _ = wb.build(beyond=beyond)
    result = loop.simulate(4.0, positions=wb.IIWA_Q0, velocities=np.zeros(7), accuracy=1e-6,
                           max_step=2e-3)
    model, _ = make_plant("iiwa14")
    target = loop.info["target"]
    rng = np.random.default_rng(1)
    starts = [wb.IIWA_Q0] + [wb.IIWA_Q0 + rng.uniform(-0.5, 0.5, 7) for _ in range(3)]
    closest = _closest_reachable(model, "end_effector", target, starts)
    # The shoulder-centred sphere of full stretch holds the closest point (to the optimizer's 1 mm).
    assert np.linalg.norm(closest - loop.info["closest"]) < 1e-3
    _check_run(model, "end_effector", result, loop.info["t_boundary"], closest)


def test_without_the_handling_the_iiwa_whips_past_its_reach():
    loop, _ = wb.build(handled=False)
    result = loop.simulate(3.0, positions=wb.IIWA_Q0, velocities=np.zeros(7), accuracy=1e-4,
                           max_step=2e-3)
    t, v = result["state"].time, result["state"].values[:, 7:]
    assert np.max(np.abs(v[t >= loop.info["t_boundary"]])) > 10.0


# ----------------------------------------------------------------------------- vendor-style arms
PANDA_URDF = Path(__file__).parent / "data" / "boundary" / "panda_like.urdf"
VENDOR_ARMS = {  # file, task frame, start, shoulder point, a second start for the farthest point
    "ur5_like": (VENDOR_URDF, "tool0", [0.3, -1.2, 1.6, -1.9, -1.57, 0.0], [0.0, 0.0, 0.089159],
                 [0.3, -0.6, 0.4, -1.0, -1.57, 0.0]),
    "panda_like": (PANDA_URDF, "panda_link8", [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8],
                   [0.0, 0.0, 0.333], [0.0, 0.3, 0.0, -0.3, 0.0, 0.5, 0.8]),
}


@pytest.mark.parametrize("arm", sorted(VENDOR_ARMS))
def test_vendor_arm_driven_past_its_reach_stops_at_the_boundary(arm):
    path, frame, q0, shoulder, other = VENDOR_ARMS[arm]
    q0, shoulder, other = np.array(q0), np.array(shoulder), np.array(other)
    plant, _ = make_user_plant(path)
    model, _ = make_user_plant(path)
    n = model.num_positions()
    point = _point(model, frame)
    p0 = point(q0)
    u = (p0 - shoulder) / np.linalg.norm(p0 - shoulder)
    # Full stretch along u: the farthest tool point along the ray's direction (scipy, max u . p).
    bounds = list(zip(model.GetPositionLowerLimits(), model.GetPositionUpperLimits()))
    far = min((minimize(lambda q: -float(u @ point(q)), s, bounds=bounds, method="L-BFGS-B")
               for s in (q0, other)), key=lambda r: r.fun)
    target = point(far.x) + 0.05 * u
    loop = LoopBuilder(f"{arm} past its reach")
    loop.add("plant", plant)
    source = loop.add("x_d", TaskTrajectorySource(straight_line(0.0, 2.0, p0, target)))
    osc = loop.add("osc", OperationalSpaceController(model, OperationalTask.position(frame=frame),
                                                     omega=20.0, posture=q0))
    loop.connect(plant.get_state_output_port(), osc.get_input_port_estimated_state())
    for name in ("X_WE_desired", "V_WE_desired", "A_WE_desired"):
        loop.connect(source.GetOutputPort(name), osc.GetInputPort(name))
    loop.connect(osc.get_output_port_actuation(), plant.get_actuation_input_port())
    loop.log("state", plant.get_state_output_port(), publish_period=0.005)
    result = loop.build(plant).simulate(4.0, positions=q0, velocities=np.zeros(n), accuracy=1e-6,
                                        max_step=2e-3)
    closest = _closest_reachable(model, frame, target, [q0, far.x])
    # The line first leaves the reachable set where its closest reachable point falls behind it.
    s = np.linspace(0.0, 1.0, 11)
    gap = [np.linalg.norm(_closest_reachable(model, frame, p0 + si * (target - p0), [q0, far.x]) -
                          (p0 + si * (target - p0))) for si in s]
    t_boundary = 2.0 * s[int(np.argmax(np.array(gap) > 1e-3))]
    _check_run(model, frame, result, t_boundary, closest)


# ----------------------------------------------------------------------------- joint limits
def _posture_run(q_posture):
    plant, _ = make_plant("iiwa14")
    model, _ = make_plant("iiwa14")
    X0 = frame_pose(model, wb.IIWA_Q0)
    path = circle(X0.translation() + [0.0, -0.05, 0.0], 0.05, period=1.0, duration=2.0,
                  axes=((0, 1, 0), (0, 0, 1)), ramp_time=0.3)
    loop = LoopBuilder("posture beyond a joint limit")
    loop.add("plant", plant)
    source = loop.add("x_d", TaskTrajectorySource(path))
    osc = loop.add("osc", OperationalSpaceController(model, OperationalTask.position(), omega=20.0,
                                                     posture=q_posture, torque_limits=None))
    loop.connect(plant.get_state_output_port(), osc.get_input_port_estimated_state())
    for name in ("X_WE_desired", "V_WE_desired", "A_WE_desired"):
        loop.connect(source.GetOutputPort(name), osc.GetInputPort(name))
    loop.connect(osc.get_output_port_actuation(), plant.get_actuation_input_port())
    loop.log("state", plant.get_state_output_port(), publish_period=0.01)
    loop.log("task_error", osc.get_output_port_task_error(), publish_period=0.01)
    offset = np.array([0.0, 0.02, 0.0, -0.02, 0.0, 0.0, 0.0])  # a transient the task must remove
    return loop.build(plant).simulate(2.0, positions=wb.IIWA_Q0 + offset, velocities=np.zeros(7),
                                      integrator="runge_kutta5", accuracy=1e-9, max_step=1e-2), model


@pytest.fixture(scope="module")
def held_posture_run():
    """The run with the posture at the start (inside every limit), shared by the cases below."""
    return _posture_run(wb.IIWA_Q0)


@pytest.mark.parametrize("joint, side", [(6, "lower"), (6, "upper")])
def test_posture_beyond_a_joint_limit_stops_inside_and_leaves_the_task_unchanged(joint, side,
                                                                                 held_posture_run):
    held, model = held_posture_run
    sign = 1.0 if side == "upper" else -1.0
    limit = (model.GetPositionUpperLimits() if side == "upper" else model.GetPositionLowerLimits())[joint]
    asked = wb.IIWA_Q0.copy()
    asked[joint] = limit + sign * 0.3                        # 0.3 rad beyond the limit
    beyond, _ = _posture_run(asked)
    q = sign * beyond["state"].values[:, joint]
    assert q.max() < sign * limit                            # stops inside the limit
    zone = JointLimitHandling().avoidance_zone
    assert q[-1] > sign * limit - zone                       # the posture task took it near
    # Avoidance and posture act through N^T only: the task error is the held run's.
    np.testing.assert_allclose(beyond["task_error"].values, held["task_error"].values, atol=1e-6)


def test_the_guard_keeps_a_joint_inside_when_the_task_drives_it_out():
    # Two-link arm with a 1 rad elbow limit: a goal on the x axis at 1.2 m needs q2 = 2 acos(0.6) =
    # 1.85 rad; the guard stops the elbow inside [-1, 1] on a continuous plant, which does not
    # (the goal stays out of reach: the task keeps turning the shoulder, the elbow stays inside).
    plant, _ = make_plant("two_link_arm", plane="horizontal")
    model_limited = _limited_two_link()
    osc = OperationalSpaceController(model_limited, OperationalTask(axes=("x", "y")), omega=8.0,
                                     torque_limits=None)
    loop = LoopBuilder("the guard")
    loop.add("plant", plant)
    goal = loop.add("goal", ConstantVectorSource([1.0, 0.0, 0.0, 0.0, 1.2, 0.0, 0.0]))
    loop.add("osc", osc)
    loop.connect(plant.get_state_output_port(), osc.get_input_port_estimated_state())
    loop.connect(goal.get_output_port(), osc.get_input_port_X_WE_desired())
    loop.connect(osc.get_output_port_actuation(), plant.get_actuation_input_port())
    loop.log("state", plant.get_state_output_port(), publish_period=0.01)
    result = loop.build(plant).simulate(3.0, positions=[0.3, 0.5], velocities=[0.0, 0.0],
                                        accuracy=1e-6, max_step=2e-3)
    q2 = result["state"].values[:, 1]
    assert q2.max() < 1.0 and q2.min() > -1.0
    assert q2.max() > 1.0 - JointLimitHandling().guard_zone   # it did go into the guard zone


def _limited_two_link():
    from pydrake.multibody.plant import MultibodyPlant
    from drake_manip.robots.models import add_model
    plant = MultibodyPlant(0.0)
    add_model(plant, "two_link_arm", plane="horizontal")
    plant.GetJointByName("joint2").set_position_limits([-1.0], [1.0])
    plant.Finalize()
    return plant


def test_a_path_through_the_wrist_singularity_keeps_the_bounds_and_the_designed_error_dynamics():
    # Pose task on the iiwa along the pose path of q(t) with q6 from 0.4 to -0.4 rad (joints 5 and
    # 7 align at q6 = 0), started off the path: the joint-speed and limit bounds hold, and each
    # translational axis (not a singular direction: the lost direction is a rotation) follows
    # e'' + k'_v e' + k'_p e = 0 with k'_p = omega^2, k'_v = 2 zeta omega (7.27, 7.28, 7.84).
    from pydrake.trajectories import PiecewisePolynomial, PiecewiseQuaternionSlerp
    omega, zeta = 20.0, 1.0
    q_start = np.array([0.1, 0.6, -0.1, -1.3, 0.2, 0.4, 0.3])
    model, _ = make_plant("iiwa14")
    ts = np.linspace(0.0, 2.0, 41)
    s = 3 * (ts / 2) ** 2 - 2 * (ts / 2) ** 3
    poses = [frame_pose(model, q_start - np.array([0, 0, 0, 0, 0, 0.8, 0]) * si) for si in s]
    pos = PiecewisePolynomial.CubicWithContinuousSecondDerivatives(
        ts, np.array([X.translation() for X in poses]).T, np.zeros((3, 1)), np.zeros((3, 1)))
    rot = PiecewiseQuaternionSlerp(list(ts), [X.rotation().ToQuaternion() for X in poses])
    plant, _ = make_plant("iiwa14")
    loop = LoopBuilder("through the wrist singularity")
    loop.add("plant", plant)
    source = loop.add("x_d", TaskTrajectorySource(pos, rot))
    osc = loop.add("osc", OperationalSpaceController(model, OperationalTask.pose(), omega=omega,
                                                     zeta=zeta, posture=q_start))
    loop.connect(plant.get_state_output_port(), osc.get_input_port_estimated_state())
    for name in ("X_WE_desired", "V_WE_desired", "A_WE_desired"):
        loop.connect(source.GetOutputPort(name), osc.GetInputPort(name))
    loop.connect(osc.get_output_port_actuation(), plant.get_actuation_input_port())
    loop.log("state", plant.get_state_output_port(), publish_period=0.005)
    loop.log("task_error", osc.get_output_port_task_error(), publish_period=0.005)
    offset = np.array([0.0, 0.02, 0.0, -0.02, 0.0, 0.0, 0.0])
    result = loop.build(plant).simulate(3.0, positions=q_start + offset, velocities=np.zeros(7),
                                        integrator="runge_kutta5", accuracy=1e-9, max_step=2e-3)
    t, x = result["state"].time, result["state"].values
    q6 = x[:, 5]
    assert q6.max() > 0.3 and q6.min() < -0.3                 # through q6 = 0
    assert np.max(np.abs(x[:, 7:])) <= 3.0 and np.max(np.abs(x[-1, 7:])) < 0.05
    assert np.all(x[:, :7] > model.GetPositionLowerLimits()) and np.all(x[:, :7] < model.GetPositionUpperLimits())
    e = result["task_error"].values[:, 3:6]
    e0 = e[0]
    expected = np.exp(-omega * t)[:, None] * (e0 + omega * e0 * t[:, None])  # critically damped, e'(0) = 0
    np.testing.assert_allclose(e, expected, atol=1e-6)


# ----------------------------------------------------------------------------- exactness, options
def test_far_from_singularities_and_limits_the_torque_is_the_exact_law():
    model, _ = make_plant("iiwa14")
    on = OperationalSpaceController(model, OperationalTask.pose(), omega=25.0, posture=wb.IIWA_Q0)
    off = OperationalSpaceController(model, OperationalTask.pose(), omega=25.0, posture=wb.IIWA_Q0,
                                     singularity_handling=None, joint_limits=None)
    rng = np.random.default_rng(3)
    X0 = frame_pose(model, wb.IIWA_Q0)
    goal = np.concatenate([X0.rotation().ToQuaternion().wxyz(), X0.translation() + [0.05, 0, 0]])
    for _ in range(5):
        x = np.concatenate([wb.IIWA_Q0 + rng.uniform(-0.2, 0.2, 7), rng.uniform(-0.5, 0.5, 7)])
        taus = []
        for osc in (on, off):
            context = osc.CreateDefaultContext()
            osc.get_input_port_estimated_state().FixValue(context, x)
            osc.GetInputPort("X_WE_desired").FixValue(context, goal)
            taus.append(osc.get_output_port_generalized_force().Eval(context))
        np.testing.assert_allclose(taus[0], taus[1], rtol=1e-9, atol=1e-9)


def test_blend_weights_are_the_quintic_smooth_step():
    assert smooth_step(0.5) == pytest.approx(0.5)
    assert smooth_step(0.25) == pytest.approx(6 / 4**5 - 15 / 4**4 + 10 / 4**3)
    assert smooth_step(-1.0) == 0.0 and smooth_step(2.0) == 1.0
    # r_i = sqrt(lambda_i / lambda_max): 0.01 (below r_low), 0.07 (halfway), 1.
    w = blend_weights(np.array([1e-4, 0.07**2, 1.0]), 0.04, 0.1)
    np.testing.assert_allclose(w, [0.0, 0.5, 1.0])


def test_default_posture_is_the_middle_of_each_joint_range():
    rp, _ = make_plant("rp_arm")
    q = mid_range_posture(rp)
    assert q[1] == pytest.approx(0.75)  # d2 in [0.5, 1.0]
    options = OperationalSpaceOptions.check(rp, OperationalTask(axes=("x",)))
    np.testing.assert_allclose(options.posture, q)


def test_a_task_axis_the_arm_cannot_move_is_refused():
    two_link, _ = make_plant("two_link_arm")  # the vertical x-z plane
    with pytest.raises(ValueError, match=r"task axis y of frame 'end_effector' cannot be moved"):
        OperationalSpaceController(two_link, OperationalTask(axes=("x", "y")), omega=5.0)
    with pytest.raises(ValueError, match=r"task axis y "):
        OperationalSpaceOptions.check(two_link, OperationalTask(axes=("y",)))


def test_bad_handling_arguments():
    model, _ = make_plant("iiwa14")
    with pytest.raises(ValueError, match="singularity_handling must be"):
        OperationalSpaceController(model, omega=5.0, singularity_handling="on")
    with pytest.raises(ValueError, match="joint_limits must be"):
        OperationalSpaceController(model, omega=5.0, joint_limits="yes")
    with pytest.raises(ValueError, match=r"blend must be \(r_low, r_high\)"):
        SingularityHandling(blend=(0.2, 0.1))
    with pytest.raises(ValueError, match="speed_guard"):
        SingularityHandling(speed_guard=(3.0, 2.0))
    with pytest.raises(ValueError, match="guard_zone must be smaller"):
        JointLimitHandling(avoidance_zone=0.1, guard_zone=0.2)
    with pytest.raises(ValueError, match="damping"):
        SingularityHandling(damping=-1.0)
    assert math.isfinite(SingularityHandling().thresholds(True)[1])


def test_near_a_singularity_a_direction_is_faded_by_the_joint_speed():
    # Single-kind task: r_low, r_high = 0.04, 0.1, r_s = 2 r_high = 0.2, v_1, v_2 = 2.0, 2.8.
    from drake_manip.control.singularity import SingularDirections
    directions = SingularDirections(SingularityHandling(), mixed=False)
    lam = np.array([0.15**2, 0.3**2, 1.0])           # r = 0.15 (inside r_s), 0.3 (outside), 1
    never = lambda step: pytest.fail("the exit test runs only where the ratio blend is below 1")  # noqa: E731

    def weights(speed):
        return directions.weights(lam, np.ones(3), np.ones(3), np.eye(3), np.eye(3), never, speed)

    np.testing.assert_allclose(weights(1.0), [1.0, 1.0, 1.0])   # slower than v_1: the exact law
    np.testing.assert_allclose(weights(2.4), [0.5, 1.0, 1.0])   # halfway from v_1 to v_2: s(1/2)
    np.testing.assert_allclose(weights(3.0), [0.0, 1.0, 1.0])   # past v_2: faded out
    # Directions are examined below r_high^2 = 0.01 while every joint is slower than v_1,
    # below r_s^2 = 0.04 once one is faster.
    assert directions.bound2(np.array([1.5, -1.9])) == pytest.approx(0.01)
    assert directions.bound2(np.array([1.5, -2.1])) == pytest.approx(0.04)
    with pytest.raises(ValueError, match="speed_zone must be at least 1"):
        SingularityHandling(speed_zone=0.5)
