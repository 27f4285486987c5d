# Tests of desired trajectories (7.35): boundary conditions and closed forms of cubic and quintic segments.
"""Tests of :mod:`drake_manip.loops.trajectories`.

Closed forms: the cubic Hermite basis, the rest-to-rest quintic
x0 + (x1 - x0)(10 s^3 - 15 s^4 + 6 s^5), and the clamped spline through
(0, 0), (1, 1), (2, 0), which by symmetry is two rest-to-rest cubics.
"""

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd
from pydrake.trajectories import PiecewisePolynomial

from drake_manip.loops.trajectories import (DesiredTrajectorySource, cubic_segment, quintic_segment,
                                      set_point, via_points)


def _derivatives(pp, t):
    """(x, x', x'') of a PiecewisePolynomial at t, as flat arrays."""
    return tuple(pp.derivative(k).value(t).ravel() if k else pp.value(t).ravel() for k in range(3))


def test_set_point_is_constant():
    pp = set_point([1.0, -2.0])
    for t in (0.0, 3.0, 1e3):
        x, v, a = _derivatives(pp, t)
        np.testing.assert_array_equal(x, [1.0, -2.0])
        np.testing.assert_array_equal(v, [0.0, 0.0])
        np.testing.assert_array_equal(a, [0.0, 0.0])


@pytest.mark.parametrize("t0, t1", [(0.0, 1.0), (2.0, 2.5), (100.0, 103.0)])
def test_cubic_boundary_conditions_and_midpoint(t0, t1):
    x0, x1, v0, v1 = np.array([0.2, -1.0]), np.array([1.5, 0.5]), np.array([0.3, 0.0]), np.array([-0.4, 1.0])
    pp = cubic_segment(t0, t1, x0, x1, v0, v1)
    T = t1 - t0
    xs, vs, _ = _derivatives(pp, t0)
    xe, ve, _ = _derivatives(pp, t1)
    np.testing.assert_allclose(xs, x0, atol=1e-9)
    np.testing.assert_allclose(vs, v0, atol=1e-9)
    np.testing.assert_allclose(xe, x1, atol=1e-9)
    np.testing.assert_allclose(ve, v1, atol=1e-9)
    # Hermite basis at s = 1/2: h00 = h01 = 1/2, h10 = 1/8, h11 = -1/8.
    mid = 0.5 * x0 + 0.125 * T * v0 + 0.5 * x1 - 0.125 * T * v1
    np.testing.assert_allclose(pp.value(t0 + T / 2).ravel(), mid, atol=1e-9)


def test_cubic_rest_to_rest_closed_form():
    pp = cubic_segment(1.0, 3.0, 0.5, 2.5)
    for s in (0.1, 0.5, 0.8):
        expected = 0.5 + 2.0 * (3 * s**2 - 2 * s**3)
        np.testing.assert_allclose(pp.value(1.0 + 2.0 * s).ravel(), [expected], atol=1e-12)


@pytest.mark.parametrize("t0, t1", [(0.0, 1.0), (10.0, 10.5), (1000.0, 1002.0), (0.0, 50.0)])
def test_quintic_boundary_conditions(t0, t1):
    x0, x1 = np.array([0.0, 1.0]), np.array([2.0, -1.0])
    v0, v1, a0, a1 = np.array([0.5, -1.0]), np.array([0.0, 2.0]), np.array([1.0, 0.0]), np.array([-3.0, 0.5])
    pp = quintic_segment(t0, t1, x0, x1, v0, v1, a0, a1)
    for t, expected in ((t0, (x0, v0, a0)), (t1, (x1, v1, a1))):
        for got, want in zip(_derivatives(pp, t), expected):
            np.testing.assert_allclose(got, want, atol=1e-9)


@pytest.mark.parametrize("t0, t1", [(0.0, 1.0), (3.0, 5.0), (1e4, 1e4 + 0.5)])
def test_quintic_rest_to_rest_closed_form(t0, t1):
    x0, x1 = np.array([0.25, -1.0]), np.array([1.75, 2.0])
    pp = quintic_segment(t0, t1, x0, x1)
    T = t1 - t0
    for s in (0.5, 0.2, 0.9):
        shape = 10 * s**3 - 15 * s**4 + 6 * s**5
        dshape = (30 * s**2 - 60 * s**3 + 30 * s**4) / T
        ddshape = (60 * s - 180 * s**2 + 120 * s**3) / T**2
        x, v, a = _derivatives(pp, t0 + s * T)
        np.testing.assert_allclose(x, x0 + (x1 - x0) * shape, atol=1e-9)
        np.testing.assert_allclose(v, (x1 - x0) * dshape, atol=1e-9)
        np.testing.assert_allclose(a, (x1 - x0) * ddshape, atol=1e-9 * max(1.0, 1.0 / T**2))
    np.testing.assert_allclose(pp.value(t0 + T / 2).ravel(), (x0 + x1) / 2, atol=1e-9)


def test_via_points_clamped_closed_form():
    pp = via_points([0.0, 1.0, 2.0], [0.0, 1.0, 0.0])
    for t, x in ((0.0, 0.0), (1.0, 1.0), (2.0, 0.0), (0.5, 0.5), (1.5, 0.5), (0.25, 3 / 16 - 2 / 64)):
        np.testing.assert_allclose(pp.value(t).ravel(), [x], atol=1e-12)
    for t in (0.0, 1.0, 2.0):  # at rest at both ends, and at the peak by symmetry
        np.testing.assert_allclose(pp.derivative(1).value(t).ravel(), [0.0], atol=1e-12)
    accel = pp.derivative(2)
    np.testing.assert_allclose(accel.value(1.0 - 1e-9).ravel(), accel.value(1.0 + 1e-9).ravel(), atol=1e-6)
    np.testing.assert_allclose(accel.value(1.0).ravel(), [-6.0], atol=1e-9)


def test_via_points_several_axes_pass_through_the_points():
    times = [0.0, 0.5, 1.5, 2.0]
    positions = np.array([[0.0, 1.0, -1.0, 0.5], [2.0, 2.0, 3.0, 1.0]])
    pp = via_points(times, positions)
    for k, t in enumerate(times):
        np.testing.assert_allclose(pp.value(t).ravel(), positions[:, k], atol=1e-12)
    natural = via_points(times, positions, zero_end_velocities=False)
    for k, t in enumerate(times):
        np.testing.assert_allclose(natural.value(t).ravel(), positions[:, k], atol=1e-12)


# ----------------------------------------------------------------------------- the source

def _eval(source, t):
    context = source.CreateDefaultContext()
    context.SetTime(t)
    return (np.asarray(source.get_output_port_desired_state().Eval(context)),
            np.asarray(source.get_output_port_desired_acceleration().Eval(context)))


def test_source_outputs_inside_the_trajectory():
    pp = quintic_segment(1.0, 2.0, [0.0, 1.0], [1.0, 3.0])
    source = DesiredTrajectorySource(pp)
    assert source.trajectory is pp
    s = 0.3
    state, accel = _eval(source, 1.0 + s)
    delta = np.array([1.0, 2.0])
    np.testing.assert_allclose(state[:2], [0.0, 1.0] + delta * (10 * s**3 - 15 * s**4 + 6 * s**5), atol=1e-12)
    np.testing.assert_allclose(state[2:], delta * (30 * s**2 - 60 * s**3 + 30 * s**4), atol=1e-12)
    np.testing.assert_allclose(accel, delta * (60 * s - 180 * s**2 + 120 * s**3), atol=1e-12)
    x, v, a = source.desired(1.0 + s)
    np.testing.assert_allclose(np.concatenate([x, v]), state, atol=0)
    np.testing.assert_allclose(a, accel, atol=0)


@pytest.mark.parametrize("t, x", [(0.0, [0.0]), (0.99, [0.0]), (2.5, [4.0]), (30.0, [4.0])])
def test_source_holds_the_ends_at_rest(t, x):
    source = DesiredTrajectorySource(cubic_segment(1.0, 2.0, 0.0, 4.0, v0=3.0, v1=-2.0))
    state, accel = _eval(source, t)
    np.testing.assert_allclose(state, x + [0.0], atol=1e-12)
    np.testing.assert_allclose(accel, [0.0], atol=0)


def test_source_of_a_set_point():
    state, accel = _eval(DesiredTrajectorySource(set_point([0.5, -0.5])), 2.0)
    np.testing.assert_array_equal(state, [0.5, -0.5, 0.0, 0.0])
    np.testing.assert_array_equal(accel, [0.0, 0.0])


def test_source_autodiff_matches_float():
    source = DesiredTrajectorySource(quintic_segment(0.0, 1.0, 0.0, 1.0))
    source_ad = source.ToAutoDiffXd()
    context = source_ad.CreateDefaultContext()
    context.SetTime(AutoDiffXd(0.4))
    state_ad = source_ad.get_output_port_desired_state().Eval(context)
    state, _ = _eval(source, 0.4)
    np.testing.assert_array_equal([e.value() for e in state_ad], state)


# ----------------------------------------------------------------------------- bad arguments

@pytest.mark.parametrize("make, message", [
    (lambda: cubic_segment(1.0, 1.0, 0.0, 1.0), "t1 must be greater than t0"),
    (lambda: quintic_segment(2.0, 1.0, 0.0, 1.0), "t1 must be greater than t0"),
    (lambda: quintic_segment(0.0, np.inf, 0.0, 1.0), "t1 must be greater than t0"),
    (lambda: cubic_segment(0.0, 1.0, [0.0, 1.0], [1.0]), r"x1 must have the size of x0 \(2\)"),
    (lambda: quintic_segment(0.0, 1.0, [0.0, 1.0], [1.0, 2.0, 3.0]), r"x1 must have the size of x0 \(2\)"),
    (lambda: quintic_segment(0.0, 1.0, 0.0, np.nan), "x1 must be a finite scalar or vector"),
    (lambda: set_point([[1.0, 2.0]]), "x_d must be a finite scalar or vector"),
    (lambda: via_points([0.0, 1.0, 1.0], [0.0, 1.0, 2.0]), "times must be increasing"),
    (lambda: via_points([0.0], [0.0]), "times must be increasing with at least 2 entries"),
    (lambda: via_points([0.0, 1.0, 2.0], [0.0, 1.0]), "positions must have 3 columns"),
    (lambda: via_points([0.0, 1.0], [0.0, np.nan]), "positions must be finite"),
    (lambda: via_points([0.0, 1.0], [0.0, 1.0], zero_end_velocities=False),
     "times must have at least 3 entries when zero_end_velocities=False"),
    (lambda: DesiredTrajectorySource([0.0, 1.0]), "trajectory must be a PiecewisePolynomial, got list"),
    (lambda: DesiredTrajectorySource(PiecewisePolynomial(np.ones((2, 2)))),
     "trajectory must be a column vector, got 2 columns"),
])
def test_bad_arguments(make, message):
    with pytest.raises(ValueError, match=message):
        make()
