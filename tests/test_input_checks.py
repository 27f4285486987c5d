# Issue 12's own bad inputs, and the bounds the checks draw, tested against the chapter's numbers.
"""The bad inputs issue 12 found, each a clear error naming its argument, and the checks' boundaries.

Every case runs under a 5 s alarm (SIGALRM): a case that hung or ended in ``SystemExit`` (a
Drake assertion) fails instead of stopping the suite.
"""

from __future__ import annotations

import math
import signal

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlant
from pydrake.trajectories import PiecewisePolynomial

from drake_manip.control.servo import UnitMassServo
from drake_manip.design import gains, limits, second_order
from drake_manip.design.magnitudes import MAGNITUDE_RANGES
from drake_manip.design.two_link import TwoLinkParams, two_link_terms
from drake_manip.loops.task_trajectories import MAX_CIRCLE_KNOTS, circle
from drake_manip.loops.trajectories import (MIN_SEGMENT_DURATION, DesiredTrajectorySource, check_trajectory,
                                            cubic_segment, quintic_segment, via_points)
from drake_manip.robots import models, scenes


class _Alarm(BaseException):
    """The case ran past its alarm."""


@pytest.fixture(autouse=True)
def alarm():
    """Every test of this file under a 5 s alarm."""
    def ring(signum, frame):
        raise _Alarm("the case ran past its 5 s alarm")
    previous = signal.signal(signal.SIGALRM, ring)
    signal.setitimer(signal.ITIMER_REAL, 5.0)
    yield
    signal.setitimer(signal.ITIMER_REAL, 0.0)
    signal.signal(signal.SIGALRM, previous)


ISSUE_CASES = [
    # (call, the names its message must contain)
    (lambda: gains.unit_mass_gains(1e200), ("omega",)),
    (lambda: gains.physical_gains(1e300, 1e200), ("mass", "omega")),
    (lambda: gains.scale_gains(1e308, 1, 10), ("kp_prime",)),
    (lambda: second_order.pd_closed_loop(1e-320, 1, 1), ("mass",)),
    (lambda: second_order.analyze_second_order(1, 1e300, 1e-300), ("zeta", "b", "k")),
    (lambda: gains.effective_inertia(1, 1, 1e200), ("gear_ratio",)),
    (lambda: gains.motor_side_inertia(1, 1, 1e-200), ("gear_ratio",)),
    (lambda: second_order.disturbance_steady_state_error(1e308, 1e-10), ("f_dist", "kp")),
    (lambda: limits.max_admissible_omega(delay=1e-320), ("delay",)),
    (lambda: second_order.pid_characteristic_roots(1e300, 1e300, 1e300), ("ki_prime",)),
    (lambda: UnitMassServo(2, omega=1e200), ("omega",)),
    (lambda: limits.check_gain_limits([], sampling_period=1e-3), ("omega",)),
    (lambda: models.make_plant("two_link_arm", l1=1e200), ("l1",)),
    (lambda: models.make_plant("two_link_arm", time_step=1e-300), ("time_step",)),
    (lambda: quintic_segment(0, 1, 0, 1e308), ("x1",)),
    (lambda: quintic_segment(0, 1e-300, 0, 1), ("t1",)),
    (lambda: cubic_segment(0, 1e-300, 0, 1), ("t1",)),
    (lambda: via_points([0.0, 1e-300, 1.0], [0.0, 1.0, 0.0]), ("times",)),
    (lambda: quintic_segment(0, 1, [0.0, math.nan], [1.0, 1.0]), ("x0",)),
    (lambda: via_points([0.0, 1.0, 2.0], [[0.0, 1.0, math.nan]]), ("positions",)),
    (lambda: circle([0.0, 0.0, 0.0], 0.1, period=1e-300, duration=1.0), ("period",)),
    (lambda: models.add_model_to_builder(None, "two_link_arm"), ("builder",)),
    # geometry on a plant without a SceneGraph is a Drake assertion (SystemExit) unless refused first
    (lambda: scenes.add_wall(MultibodyPlant(0.0), [1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]), ("plant", "SceneGraph")),
    (lambda: scenes.add_tool(MultibodyPlant(0.0), None), ("plant", "SceneGraph")),
]


@pytest.mark.parametrize("call, names", ISSUE_CASES, ids=[str(i) for i in range(len(ISSUE_CASES))])
def test_the_issue_cases_raise_and_name_their_arguments(call, names):
    with pytest.raises((ValueError, TypeError)) as error:
        call()
    for name in names:
        assert name in str(error.value), f"the message does not name {name!r}: {error.value}"


def test_analyze_second_order_resolves_what_does_not_overflow():
    """m = 1e-300, b = 1, k = 1e300: omega_n = sqrt(k / m) = 1e300 and zeta = b / (2 sqrt(k m)) = 0.5
    (7.5, 7.12) are representable, and so is the period 2 pi / omega_d, omega_d = omega_n sqrt(1 - 0.25)."""
    r = second_order.analyze_second_order(1e-300, 1.0, 1e300)
    assert r.omega_n == pytest.approx(1e300, rel=1e-12)
    assert r.zeta == pytest.approx(0.5, rel=1e-12)
    assert r.period == pytest.approx(2 * math.pi / (1e300 * math.sqrt(0.75)), rel=1e-12)


def test_pid_roots_give_back_their_polynomial_and_routh_needs_no_product():
    """(s + 1)(s + 2)(s + 3) = s^3 + 6 s^2 + 11 s + 6 (7.45): roots -1, -2, -3, stable. For
    s^3 + 1e300 s^2 + 1e300 s + 1e300, k'v k'p = 1e600 > k'i (Routh-Hurwitz): stable, though the
    product overflows, while its roots (-1e300 and about -0.5 +- 0.87i) span more than double
    precision resolves, which pid_characteristic_roots says rather than return a root at 0."""
    np.testing.assert_allclose(second_order.pid_characteristic_roots(11.0, 6.0, 6.0), [-3.0, -2.0, -1.0],
                               rtol=1e-12)
    assert second_order.pid_is_stable(11.0, 6.0, 6.0)
    assert second_order.pid_is_stable(1e300, 1e300, 1e300)
    assert not second_order.pid_is_stable(1.0, 1e300, 1e301)   # k'v k'p = 1e300 < k'i = 1e301


def test_the_parameter_ranges_are_inclusive_and_keep_the_mass_matrix_finite():
    """At the ranges' ends, m11 = m1 l1^2 + m2 (l1 + l2)^2 + eta^2 I_m at q2 = 0 (7.53, 7.50) is finite."""
    low, high, _ = MAGNITUDE_RANGES["mass"]
    big = TwoLinkParams(m1=high, m2=high, l1=high, l2=high, gear_ratio=MAGNITUDE_RANGES["gear_ratio"][1],
                        rotor_inertia=MAGNITUDE_RANGES["inertia"][1])
    m11 = 1e6 * 1e12 + 1e6 * (2e6) ** 2 + 1e12 * 1e12
    assert two_link_terms([0.0, 0.0], params=big).M[0, 0] == pytest.approx(m11, rel=1e-12)
    TwoLinkParams(m1=low, l1=MAGNITUDE_RANGES["length"][0])
    for field, value in (("m1", high * 1.001), ("m1", low / 1.001), ("l2", 1.001e6)):
        with pytest.raises(ValueError, match=f"TwoLinkParams.{field} must lie between"):
            TwoLinkParams(**{field: value})


def test_the_shortest_segment_is_accepted_and_holds_the_quintic():
    """A rest-to-rest quintic over T = MIN_SEGMENT_DURATION: x0 + (x1 - x0)(10 tau^3 - 15 tau^4 + 6 tau^5),
    (x0 + x1) / 2 at tau = 1/2, with the peak velocity 15/8 (x1 - x0) / T there."""
    T = MIN_SEGMENT_DURATION
    q = quintic_segment(0.0, T, 0.0, 1.0)
    assert q.value(T / 2)[0, 0] == pytest.approx(0.5, rel=1e-9)
    assert q.derivative(1).value(T / 2)[0, 0] == pytest.approx(15.0 / 8.0 / T, rel=1e-9)
    with pytest.raises(ValueError, match="t1 must be greater than t0 by at least"):
        quintic_segment(0.0, 0.999 * T, 0.0, 1.0)


def test_a_trajectory_whose_derivatives_overflow_is_refused_where_it_is_built():
    """x1 = 1e300 over T = 10 us: the rest-to-rest quintic's s^3 coefficient 10 x1 / T^3 = 1e316
    overflows. A knot that is NaN in a trajectory built elsewhere is refused where it is handed in."""
    with pytest.raises(ValueError, match="x1 = 1e\\+300"):
        quintic_segment(0.0, 1e-5, 0.0, 1e300)
    nan_knot = PiecewisePolynomial.FirstOrderHold([0.0, 1.0], np.array([[0.0, math.nan]]))
    with pytest.raises(ValueError, match="trajectory must be finite"):
        DesiredTrajectorySource(nan_knot)
    with pytest.raises(ValueError, match="position must be finite"):
        check_trajectory("position", nan_knot)


def test_circle_refuses_more_knots_than_its_limit_and_says_the_longest_duration():
    """period 1 ms, 80 knots a revolution: MAX_CIRCLE_KNOTS knots last MAX_CIRCLE_KNOTS / 80 * 1 ms."""
    longest = MAX_CIRCLE_KNOTS / 80 * 1e-3
    with pytest.raises(ValueError, match=f"duration must be at most {longest:.6g} s"):
        circle([0.0, 0.0, 0.0], 0.1, period=1e-3, duration=2 * longest)
