# Tests of the element-wise functions the control laws share: clamping and the singularity window.
"""Tests of :mod:`drake_manip.control._elementwise`.

Expected values: the bounds themselves, and w(r) = (1 - (r / r_0)^2)^2 worked
out by hand at r = 0, r_0 / 2 and r_0.
"""

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd

from drake_manip.control._elementwise import clamp, singularity_window


def test_clamp_floats_to_symmetric_limits():
    out = clamp(np.array([3.0, -5.0, 0.5, -7.0]), np.array([1.0, 2.0, 1.0, np.inf]))
    np.testing.assert_array_equal(out, [1.0, -2.0, 0.5, -7.0])


def test_clamp_does_not_change_its_argument():
    x = np.array([3.0, -3.0])
    clamp(x, np.array([1.0, 1.0]))
    np.testing.assert_array_equal(x, [3.0, -3.0])


def test_clamp_autodiff_keeps_the_type_and_zeroes_clamped_derivatives():
    x = np.array([AutoDiffXd(3.0, [1.0, 2.0]), AutoDiffXd(0.5, [1.0, 2.0]), AutoDiffXd(-4.0, [1.0, 0.0])])
    out = clamp(x, np.array([1.0, 1.0, np.inf]))
    assert all(isinstance(v, AutoDiffXd) for v in out)
    assert [v.value() for v in out] == [1.0, 0.5, -4.0]
    assert out[0].derivatives().tolist() == [0.0, 0.0]
    assert out[1].derivatives().tolist() == [1.0, 2.0]
    assert out[2].derivatives().tolist() == [1.0, 0.0]


@pytest.mark.parametrize("r, expected", [(0.0, 1.0), (0.05, 0.5625), (0.1, 0.0), (0.3, 0.0)])
def test_singularity_window_values(r, expected):
    # r_0 = 0.1: w(r_0 / 2) = (1 - 1/4)^2 = 9/16.
    assert singularity_window(r * r, 0.1 * 0.1) == pytest.approx(expected, abs=1e-15)


def test_singularity_window_enters_with_zero_slope():
    # dw/dr = -4 r / r_0^2 (1 - r^2 / r_0^2) is 0 at r_0: the window is flat where damping starts.
    r0, h = 0.1, 1e-6
    w = singularity_window((r0 - h) ** 2, r0 * r0)
    assert 0.0 < w < 1e-9
