# Tests of the task transformations of Fig 7.3 and 7.4 against the two-link arm's closed-form kinematics.
"""Tests of :mod:`drake_manip.control.task_transformation`.

Expected values: the closed-form f(q) = (l1 c1 + l2 c12, l1 s1 + l2 s12) and
its Jacobian (det J = l1 l2 sin q2), written out here; the damped
least-squares gain sigma / (sigma^2 + lambda^2) <= 1 / (2 lambda); and the
straight-line path of the figures, measured through the closed-form f(q).
"""

import math

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd

from drake_manip.figures.task_space_commands import (
    METHODS,
    build_task_loop,
    path_error,
    simulate_task_loop,
    singular_line,
    straight_line,
)
from drake_manip.robots.models import END_EFFECTOR_FRAME, make_plant
from drake_manip.control.task_transformation import (
    InverseKinematicsTransformation,
    ResolvedMotionRateTransformation,
    ResolvedMotionRateTransformation_,
    damped_pseudoinverse,
    singularity_damping,
)

L1 = L2 = 1.0


def f(q):
    return np.array([L1 * math.cos(q[0]) + L2 * math.cos(q[0] + q[1]),
                     L1 * math.sin(q[0]) + L2 * math.sin(q[0] + q[1])])


def jacobian(q):
    s1, c1, s12, c12 = math.sin(q[0]), math.cos(q[0]), math.sin(q[0] + q[1]), math.cos(q[0] + q[1])
    return np.array([[-L1 * s1 - L2 * s12, -L2 * s12], [L1 * c1 + L2 * c12, L2 * c12]])


def test_forward_kinematics_closed_form_matches_the_plant():
    plant, _ = make_plant("two_link_arm")
    frame = plant.GetFrameByName(END_EFFECTOR_FRAME)
    context = plant.CreateDefaultContext()
    for q in ([0.3, 0.4], [-1.0, 2.0], [2.5, -0.3]):
        plant.SetPositions(context, q)
        p = plant.CalcPointsPositions(context, frame, np.zeros(3), plant.world_frame())[:, 0]
        np.testing.assert_allclose(p[[0, 2]], f(q), atol=1e-12)
        assert abs(p[1]) < 1e-12
        assert np.linalg.det(jacobian(q)) == pytest.approx(L1 * L2 * math.sin(q[1]))


def test_damped_pseudoinverse_is_the_inverse_away_from_singularities():
    J = jacobian([0.3, 1.2])
    J_plus, lam = damped_pseudoinverse(J, 0.1, 0.1)
    assert lam == 0.0
    np.testing.assert_allclose(J_plus, np.linalg.inv(J), atol=1e-12)


def test_damping_is_scale_free_and_bounded_at_a_singularity():
    J = jacobian([0.3, 0.0])  # stretched out: rank 1
    J_plus, lam = damped_pseudoinverse(J, 0.1, 0.1)
    s = np.linalg.svd(J, compute_uv=False)
    assert lam == pytest.approx(0.1 * s[0])  # r = 0: the full damping
    assert np.all(np.isfinite(J_plus))
    assert np.linalg.norm(J_plus, 2) <= 1.0 / (2 * lam) + 1e-12
    # Scaling the task coordinates (m -> mm) scales the inverse, nothing else changes.
    J_mm_plus, lam_mm = damped_pseudoinverse(1000.0 * J, 0.1, 0.1)
    np.testing.assert_allclose(J_mm_plus, J_plus / 1000.0, rtol=1e-10, atol=1e-15)
    assert lam_mm == pytest.approx(1000.0 * lam)


def test_damping_window_is_smooth_at_the_threshold():
    r0, lam_max = 0.1, 0.2
    for r in (0.0, 0.05, 0.099999, 0.1, 0.5):
        expected = lam_max * (1 - (r / r0) ** 2) ** 2 if r < r0 else 0.0
        assert singularity_damping([1.0, r], lam_max, r0) == pytest.approx(expected, abs=1e-15)
    h = 1e-6  # the slope vanishes at r0 from below as from above
    slope = (singularity_damping([1.0, r0], lam_max, r0)
             - singularity_damping([1.0, r0 - h], lam_max, r0)) / h
    assert abs(slope) < 1e-4


def _rmrc_context(system, q, v, p_d, v_task=None):
    context = system.CreateDefaultContext()
    system.get_input_port_estimated_state().FixValue(context, np.concatenate([q, v]))
    system.get_input_port_p_WE_desired().FixValue(context, p_d)
    if v_task is not None:
        system.get_input_port_v_WE_desired().FixValue(context, v_task)
    return context


def test_resolved_rate_law_7_1_7_2():
    plant, _ = make_plant("two_link_arm")
    frame = plant.GetFrameByName(END_EFFECTOR_FRAME)
    rmrc = ResolvedMotionRateTransformation(plant, frame, axes=(0, 2))
    q = np.array([0.2, 1.1])
    x_d = f(q) + np.array([0.03, -0.02])
    p_d = np.array([x_d[0], 0.7, x_d[1]])  # y is not controlled
    v_task = np.array([0.2, 5.0, -0.1])
    context = _rmrc_context(rmrc, q, [0.0, 0.0], p_d, v_task)
    out = rmrc.get_output_port_desired_state().Eval(context)
    J_inv = np.linalg.inv(jacobian(q))
    np.testing.assert_allclose(out[:2], q + J_inv @ (x_d - f(q)), atol=1e-12)  # (7.1, 7.2)
    np.testing.assert_allclose(out[2:], J_inv @ v_task[[0, 2]], atol=1e-12)
    # Without a task velocity, v_d = 0.
    context = _rmrc_context(rmrc, q, [0.0, 0.0], p_d)
    np.testing.assert_array_equal(rmrc.get_output_port_desired_state().Eval(context)[2:], 0.0)
    # The AutoDiffXd version gives the same values.
    ad = rmrc.ToAutoDiffXd()
    assert isinstance(ad, ResolvedMotionRateTransformation_[AutoDiffXd])
    context = _rmrc_context(ad, q, [0.0, 0.0], p_d, v_task)
    values = np.array([x.value() for x in ad.get_output_port_desired_state().Eval(context)])
    np.testing.assert_allclose(values[:2], q + J_inv @ (x_d - f(q)), atol=1e-12)


def test_sampled_resolved_rate_holds_its_output():
    plant, _ = make_plant("two_link_arm")
    rmrc = ResolvedMotionRateTransformation(plant, plant.GetFrameByName(END_EFFECTOR_FRAME),
                                            axes=(0, 2), sampling_period=0.01)
    assert rmrc.get_output_port_desired_state().size() == 4
    assert rmrc.GetUniquePeriodicDiscreteUpdateAttribute().period_sec() == 0.01


def test_sampled_transformations_take_their_first_sample_at_initialization():
    from pydrake.systems.analysis import Simulator
    plant, _ = make_plant("two_link_arm")
    frame = plant.GetFrameByName(END_EFFECTOR_FRAME)
    q, p_d = np.array([0.3, 1.2]), np.array([1.1, 0.0, 0.9])
    rmrc = ResolvedMotionRateTransformation(plant, frame, axes=(0, 2), sampling_period=0.01)
    context = _rmrc_context(rmrc, q, [0.0, 0.0], p_d)
    Simulator(rmrc, context).Initialize()
    held = rmrc.get_output_port_desired_state().Eval(context)
    np.testing.assert_allclose(held[:2], q + np.linalg.solve(jacobian(q), p_d[[0, 2]] - f(q)), atol=1e-12)
    ik = InverseKinematicsTransformation(plant, frame, axes=(0, 2), initial_positions=[0.0, 1.0])
    context = ik.CreateDefaultContext()
    ik.get_input_port_p_WE_desired().FixValue(context, [1.2, 0.0, 0.8])
    Simulator(ik, context).Initialize()
    np.testing.assert_allclose(f(ik.get_output_port_desired_state().Eval(context)[:2]), [1.2, 0.8], atol=1e-9)
    assert ik.failures(context) == 0


def test_inverse_kinematics_solves_on_the_same_branch():
    plant, _ = make_plant("two_link_arm")
    frame = plant.GetFrameByName(END_EFFECTOR_FRAME)
    ik = InverseKinematicsTransformation(plant, frame, axes=(0, 2), initial_positions=[0.0, 1.0])
    target = np.array([1.2, 0.0, 0.8])
    for guess, sign in (([0.0, 1.0], 1.0), ([1.0, -1.0], -1.0)):
        ok, q = ik.solve(target, np.array(guess))
        assert ok
        np.testing.assert_allclose(f(q), target[[0, 2]], atol=1e-9)
        assert math.copysign(1.0, q[1]) == sign
        # Law of cosines: |x|^2 = l1^2 + l2^2 + 2 l1 l2 cos q2.
        assert math.cos(q[1]) == pytest.approx((1.2**2 + 0.8**2 - 2.0) / 2.0, abs=1e-9)
    ok, _ = ik.solve(np.array([2.5, 0.0, 0.0]), np.array([0.0, 0.5]))  # out of reach
    assert not ok


def test_inverse_kinematics_keeps_q_d_when_out_of_reach():
    from pydrake.systems.analysis import Simulator
    plant, _ = make_plant("two_link_arm")
    ik = InverseKinematicsTransformation(plant, plant.GetFrameByName(END_EFFECTOR_FRAME),
                                         axes=(0, 2), initial_positions=[0.3, 0.6])
    context = ik.CreateDefaultContext()
    ik.get_input_port_p_WE_desired().FixValue(context, [3.0, 0.0, 0.0])
    Simulator(ik, context).AdvanceTo(0.025)
    assert ik.failures(context) == 3  # samples at 0, 0.01, 0.02
    np.testing.assert_allclose(ik.get_output_port_desired_state().Eval(context), [0.3, 0.6, 0, 0])


@pytest.fixture(scope="module")
def straight_runs():
    params = make_plant("two_link_arm")[1].params
    q0 = np.array([-0.2, 1.6])
    p0, p1 = f(q0), np.array([1.5, 0.9])
    path = straight_line([p0[0], 0.0, p0[1]], [p1[0], 0.0, p1[1]], 2.0)
    runs = {}
    for method in METHODS:
        result, _ = simulate_task_loop(build_task_loop(method, path, q_start=q0), 2.6)
        q = result["state"].values[:, :2]
        runs[method] = dict(result=result, tip=np.array([f(qk) for qk in q]))
    return runs, p0, p1, params


def test_each_method_keeps_the_end_effector_on_the_straight_line(straight_runs):
    runs, p0, p1, _ = straight_runs
    errors = {m: float(np.max(path_error(r["tip"], p0, p1))) for m, r in runs.items()}
    print("path error per method [m]:", errors)
    for method, err in errors.items():
        assert err < 2e-3, f"{method}: path error {err:.3g} m"
        assert np.linalg.norm(runs[method]["tip"][-1] - p1) < 1e-4
    # Inverse kinematics and resolved rate command the same line; both transform exactly
    # to first order, so their path errors (the joint servo's lag) agree closely.
    assert errors["resolved_rate"] == pytest.approx(errors["inverse_kinematics"], rel=0.05)


def test_commanded_joint_goals_lie_on_the_line(straight_runs):
    runs, p0, p1, _ = straight_runs
    for method in ("inverse_kinematics", "resolved_rate"):
        q_d = runs[method]["result"]["desired"].values[:, :2]
        commanded = np.array([f(qk) for qk in q_d])
        assert np.max(path_error(commanded, p0, p1)) < 1e-5


def test_damped_resolved_rate_stays_bounded_into_the_singularity():
    params = make_plant("two_link_arm")[1].params
    path, q_start = singular_line(params)
    loop = build_task_loop("resolved_rate", path, q_start=q_start, damping=0.1,
                           singularity_threshold=0.1)
    result, _ = simulate_task_loop(loop, 2.5)
    q, q_d = result["state"].values[:, :2], result["desired"].values[:, :2]
    assert np.all(np.isfinite(result["state"].values)) and np.all(np.isfinite(q_d))
    assert abs(q[-1, 1]) < 1e-3  # stretched out: the arm reached the singular configuration
    dx = result["task_desired"].values[:, [0, 2]] - np.array([f(qk) for qk in q])
    # Gain of the damped inverse: max over r in [0, 1] of r / (r^2 + lambda(r)^2) (and 1 / (1 + lambda^2)),
    # lambda(r) = 0.1 (1 - (r / 0.1)^2)^2 below r = 0.1, over the smallest sigma_max of the run.
    r = np.linspace(1e-6, 1.0, 400001)
    lam = np.where(r < 0.1, 0.1 * (1 - (r / 0.1) ** 2) ** 2, 0.0)
    gain = max(np.max(r / (r * r + lam * lam)), 1.0)
    sigma_max = min(np.linalg.svd(jacobian(qk), compute_uv=False)[0] for qk in q)
    bound = gain / sigma_max * np.max(np.linalg.norm(dx, axis=1))
    assert np.max(np.linalg.norm(q_d - q, axis=1)) < bound
    # The undamped inverse at the same states asks for far more, unbounded as sin q2 -> 0.
    undamped = max(np.linalg.norm(np.linalg.solve(jacobian(qk), dxk)) for qk, dxk in zip(q[:-1], dx[:-1])
                   if abs(math.sin(qk[1])) > 0)
    assert undamped > 100 * np.max(np.linalg.norm(q_d - q, axis=1))


def test_bad_arguments():
    plant, _ = make_plant("two_link_arm")
    frame = plant.GetFrameByName(END_EFFECTOR_FRAME)
    other, _ = make_plant("rp_arm")
    with pytest.raises(ValueError, match="axes must be distinct world axes"):
        ResolvedMotionRateTransformation(plant, frame, axes=(0, 3))
    with pytest.raises(ValueError, match="axes must be distinct world axes"):
        ResolvedMotionRateTransformation(plant, frame, axes=(0, 0))
    with pytest.raises(ValueError, match="damping must be non-negative"):
        ResolvedMotionRateTransformation(plant, frame, damping=-0.1)
    with pytest.raises(ValueError, match="singularity_threshold must be positive"):
        ResolvedMotionRateTransformation(plant, frame, singularity_threshold=0.0)
    with pytest.raises(ValueError, match="frame_E must be a Frame"):
        ResolvedMotionRateTransformation(plant, "end_effector")
    with pytest.raises(ValueError, match="is not a frame of this plant"):
        ResolvedMotionRateTransformation(plant, other.GetFrameByName("link2"))
    with pytest.raises(ValueError, match="initial_positions must be 2 finite numbers"):
        InverseKinematicsTransformation(plant, frame, initial_positions=[0.0])
    with pytest.raises(ValueError, match="sampling_period must be positive"):
        InverseKinematicsTransformation(plant, frame, sampling_period=0.0)
    with pytest.raises(ValueError, match="method must be one of"):
        build_task_loop("jacobian_transpose", straight_line([1, 0, 0], [1, 0, 1], 1.0))
