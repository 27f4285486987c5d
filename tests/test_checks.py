# Tests for drake_manip._checks: the one argument checker's values, messages and error types.
"""Tests for :mod:`drake_manip._checks`."""

import math

import numpy as np
import pytest

from drake_manip._checks import (
    ArgumentTypeError,
    as_gain_vector,
    check_array,
    check_broadcast,
    check_choice,
    check_fields,
    check_nonnegative,
    check_number,
    check_per_joint,
    check_positive,
    check_result,
    check_sampling_period,
    check_size,
)
from drake_manip.design import unit_mass_gains


def test_scalars_come_back_as_floats():
    assert check_positive("omega", 2) == 2.0 and type(check_positive("omega", 2)) is float
    assert check_nonnegative("zeta", 0) == 0.0
    assert check_number("x0", -3.5) == -3.5
    assert check_number("m", np.float32(1.5), "positive") == 1.5
    assert check_number("m", np.array(4.0), "positive") == 4.0


@pytest.mark.parametrize("call, message", [
    (lambda: check_positive("omega", -1.0, unit="rad/s"), r"^omega must be positive \(rad/s\), got -1\.0$"),
    (lambda: check_positive("omega", 0.0), r"^omega must be positive, got 0\.0$"),
    (lambda: check_nonnegative("zeta", -0.5), r"^zeta must be non-negative, got -0\.5$"),
    (lambda: check_positive("omega", math.nan, unit="rad/s"), r"^omega must be finite \(rad/s\), got nan$"),
    (lambda: check_number("x0", math.inf), r"^x0 must be finite, got inf$"),
    (lambda: check_positive("m1", 0.0, unit="kg", owner="TwoLinkParams"),
     r"^TwoLinkParams\.m1 must be positive \(kg\), got 0\.0$"),
    (lambda: check_number("m", [1.0, 2.0], "positive"), r"^m must be a scalar, got an array of shape \(2,\)$"),
    (lambda: check_array("omega", [1.0, -2.0], "positive", unit="rad/s"),
     r"^omega must be positive \(rad/s\), got -2\.0 at index 1$"),
    (lambda: check_array("M", [[1.0, 2.0], [3.0, -4.0]], "nonnegative"),
     r"^M must be non-negative, got -4\.0 at index \(1, 1\)$"),
    (lambda: check_per_joint("damping", (0.1, 0.2, 0.3), 2), r"^damping must be a scalar or have length 2, got shape \(3,\)$"),
    (lambda: check_per_joint("damping", (0.1, -0.2), 2, unit="N m s/rad"),
     r"^damping must be non-negative \(N m s/rad\), got -0\.2 at index 1$"),
    (lambda: as_gain_vector("kp", -1.0, 3), r"^kp must be non-negative, got -1\.0$"),
    (lambda: as_gain_vector("kp", [1.0, 0.0], 2, positive=True), r"^kp must be positive, got 0\.0 at index 1$"),
    (lambda: check_size("num_dofs", 0), r"^num_dofs must be a positive integer, got 0$"),
    (lambda: check_size("num_dofs", 2.0), r"^num_dofs must be a positive integer, got 2\.0$"),
    (lambda: check_sampling_period(0.0), r"^sampling_period must be positive \(s\), got 0\.0$"),
    (lambda: check_choice("plane", "sideways", ("vertical", "horizontal")),
     r"^plane must be one of \('vertical', 'horizontal'\), got 'sideways'$"),
    (lambda: check_broadcast(omega=np.ones(2), zeta=np.ones(3)),
     r"^arguments must broadcast to a common shape, got shapes omega \(2,\), zeta \(3,\)$"),
    (lambda: check_positive("x", 10**400), r"^x must be finite"),
])
def test_messages_name_the_argument_the_expectation_and_the_unit(call, message):
    with pytest.raises(ValueError, match=message):
        call()


@pytest.mark.parametrize("value", ["2.0", None, 1j, True, np.bool_(False), [1.0, None], [1.0, "a"], [[1.0], [1.0, 2.0]]])
@pytest.mark.parametrize("check", [
    lambda v: check_positive("gain", v),
    lambda v: check_array("gain", v),
    lambda v: check_per_joint("gain", v, 2),
])
def test_a_wrong_type_is_both_a_type_error_and_a_value_error(check, value):
    with pytest.raises(ArgumentTypeError, match=r"^gain must be a real number") as info:
        check(value)
    assert isinstance(info.value, TypeError) and isinstance(info.value, ValueError)


def test_per_joint_broadcasts_a_scalar_and_checks_a_sequence():
    np.testing.assert_array_equal(check_per_joint("d", 0.5, 3), [0.5, 0.5, 0.5])
    np.testing.assert_array_equal(as_gain_vector("kp", (1, 2), 2, positive=True), [1.0, 2.0])
    assert check_sampling_period(None) is None and check_sampling_period(0.01) == 0.01
    assert check_size("n", np.int64(3)) == 3
    assert check_choice("plane", "vertical", ("vertical", "horizontal")) == "vertical"


def test_results_that_overflow_raise():
    # omega = 1e200 gives omega^2 = 1e400, beyond the largest double (about 1.8e308).
    with pytest.raises(ValueError, match=r"^kp_prime must be finite, got inf from omega = 1e\+200"):
        unit_mass_gains(1e200)
    assert check_result("e", 2.0, {"a": 1.0}) == 2.0 and type(check_result("e", 2.0, {"a": 1.0})) is float
    assert isinstance(check_result("e", np.array([1.0, 2.0]), {"a": [1.0, 2.0]}), np.ndarray)


def test_fields_of_a_frozen_dataclass_are_checked_and_stored():
    from dataclasses import dataclass

    @dataclass(frozen=True)
    class Arm:
        mass: float = 1
        damping: object = 0.0

    arm = Arm()
    check_fields(arm, {"mass": ("positive", "kg"), "damping": ("nonnegative", "N m s/rad")},
                 per_joint=("damping",), size=2)
    assert arm.mass == 1.0 and type(arm.mass) is float and arm.damping == (0.0, 0.0)
    with pytest.raises(ValueError, match=r"^Arm\.damping must be non-negative \(N m s/rad\), got -1\.0 at index 1$"):
        check_fields(Arm(damping=(0.0, -1.0)), {"damping": ("nonnegative", "N m s/rad")},
                     per_joint=("damping",), size=2)


def test_an_overflowing_design_raises_without_a_numpy_warning():
    import warnings

    from drake_manip.design import physical_gains, unit_mass_gains

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a RuntimeWarning before the error would fail here
        with pytest.raises(ValueError, match="kp_prime must be finite"):
            unit_mass_gains(1e200)
        with pytest.raises(ValueError, match="kp must be finite"):
            physical_gains(1e300, 1e200)
