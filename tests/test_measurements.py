"""drake_manip.analysis.measurements against closed forms.

The signal is the free response of (7.14), x(t) = exp(-zeta omega_n t) cos(omega_d t) with
omega_d = omega_n sqrt(1 - zeta^2), sampled every millisecond: its zeros, extrema, damped
frequency and damping ratio are known analytically.
"""

import math

import numpy as np
import pytest

from drake_manip.analysis import (crossing_times, damped_frequency, damping_ratio_from_extrema,
                                  extrema, interpolate_cubic, overshoot)

OMEGA_N, ZETA = 5.0, 0.2
SIGMA = ZETA * OMEGA_N
OMEGA_D = OMEGA_N * math.sqrt(1.0 - ZETA**2)
T = np.arange(0.0, 4.0 + 1e-12, 1e-3)


def _x(t):
    return np.exp(-SIGMA * t) * np.cos(OMEGA_D * t)


def _xdot(t):
    return -np.exp(-SIGMA * t) * (SIGMA * np.cos(OMEGA_D * t) + OMEGA_D * np.sin(OMEGA_D * t))


def _zeros():
    """cos(omega_d t) = 0: t = (pi/2 + k pi) / omega_d, inside the sampled time."""
    k = np.arange(0, 20)
    t = (math.pi / 2 + k * math.pi) / OMEGA_D
    return t[t < T[-1]]


def _extrema():
    """x' = 0: tan(omega_d t) = -sigma / omega_d, t = (k pi - atan(sigma / omega_d)) / omega_d, k >= 1."""
    k = np.arange(1, 20)
    t = (k * math.pi - math.atan(SIGMA / OMEGA_D)) / OMEGA_D
    t = t[t < T[-1]]
    return t, _x(t)


def test_interpolate_cubic_is_exact_on_a_cubic():
    t = np.array([0.0, 0.3, 0.7, 1.0, 1.6, 2.1, 2.5])  # unevenly spaced

    def cubic(s):
        return 2.0 - s + 3.0 * s**2 - 0.5 * s**3

    tq = np.array([0.1, 0.5, 1.3, 2.0, 2.4])
    np.testing.assert_allclose(interpolate_cubic(t, cubic(t), tq), cubic(tq), rtol=0, atol=1e-12)
    # A scalar query time gives one value.
    assert interpolate_cubic(t, cubic(t), 0.5).shape == (1,)


def test_crossing_times_are_the_zeros_of_the_damped_cosine():
    measured = crossing_times(T, _x(T))
    expected = _zeros()
    assert measured.shape == expected.shape
    np.testing.assert_allclose(measured, expected, rtol=0, atol=1e-8)


def test_crossing_times_of_a_level_by_direction():
    t = np.arange(0.0, 13.0, 1e-3)
    y = np.sin(t)
    a = math.asin(0.5)
    rising = np.array([a, a + 2 * math.pi])  # sin rises through 1/2 at asin(1/2) + 2 k pi
    falling = np.array([math.pi - a, 3 * math.pi - a])  # and falls at pi - asin(1/2) + 2 k pi
    np.testing.assert_allclose(crossing_times(t, y, 0.5, direction=1), rising, rtol=0, atol=1e-9)
    np.testing.assert_allclose(crossing_times(t, y, 0.5, direction=-1), falling, rtol=0, atol=1e-9)
    np.testing.assert_allclose(crossing_times(t, y, 0.5), np.sort(np.r_[rising, falling]),
                               rtol=0, atol=1e-9)


def test_crossing_times_counts_a_sample_on_the_level_once():
    t = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    y = t - 2.0  # the sample at t = 2 lies exactly on the level
    np.testing.assert_allclose(crossing_times(t, y), [2.0], rtol=0, atol=1e-12)


def test_extrema_of_the_damped_cosine():
    times, values = extrema(T, _x(T), _xdot(T))
    t_expected, x_expected = _extrema()
    assert times.shape == t_expected.shape
    np.testing.assert_allclose(times, t_expected, rtol=0, atol=1e-8)
    np.testing.assert_allclose(values, x_expected, rtol=0, atol=1e-10)
    # Extrema alternate in sign: minima first (the response starts at a maximum at t = 0).
    assert np.all(values[::2] < 0) and np.all(values[1::2] > 0)


def test_extrema_of_a_monotonic_signal_are_empty():
    times, values = extrema(T, T, np.ones_like(T))
    assert times.size == 0 and values.size == 0


def test_damped_frequency_from_the_zeros():
    # The exact zeros are pi / omega_d apart.
    assert damped_frequency(_zeros()) == pytest.approx(OMEGA_D, rel=1e-12)
    # and the zeros measured on the sampled response give omega_d (7.14).
    assert damped_frequency(crossing_times(T, _x(T))) == pytest.approx(OMEGA_D, rel=1e-8)


def test_damping_ratio_from_the_extrema():
    _, values = _extrema()
    assert damping_ratio_from_extrema(values) == pytest.approx(ZETA, rel=1e-12)
    # About a rest position other than zero.
    assert damping_ratio_from_extrema(values + 0.3, rest=0.3) == pytest.approx(ZETA, rel=1e-12)
    _, measured = extrema(T, _x(T), _xdot(T))
    assert damping_ratio_from_extrema(measured[:3]) == pytest.approx(ZETA, rel=1e-8)


def test_overshoot_of_an_underdamped_step_response():
    # x = 1 - exp(-sigma t) (cos omega_d t + sigma / omega_d sin omega_d t), the step response of
    # (7.22) from rest, overshoots by exp(-pi zeta / sqrt(1 - zeta^2)) at t = pi / omega_d.
    t = np.linspace(0.0, 4.0, 4001)
    t = np.sort(np.r_[t, math.pi / OMEGA_D])  # the peak time is a sample
    x = 1.0 - np.exp(-SIGMA * t) * (np.cos(OMEGA_D * t) + SIGMA / OMEGA_D * np.sin(OMEGA_D * t))
    expected = math.exp(-math.pi * ZETA / math.sqrt(1.0 - ZETA**2))
    assert overshoot(x, 0.0, 1.0) == pytest.approx(expected, rel=1e-12)
    # The same response stepping down from 3 to 2, and one that never passes its target.
    assert overshoot(3.0 - x, 3.0, 2.0) == pytest.approx(expected, rel=1e-12)
    assert overshoot(1.0 - np.exp(-t), 0.0, 1.0) == 0.0


@pytest.mark.parametrize("call, message", [
    (lambda: crossing_times([0.0, 1.0, 2.0], [0.0, 1.0, 2.0]), "at least 4 samples"),
    (lambda: crossing_times([0.0, 1.0, 2.0, 3.0], [0.0, 1.0]), "same length"),
    (lambda: crossing_times([0.0, 1.0, 1.0, 3.0], [0.0, 1.0, 2.0, 3.0]), "strictly increasing"),
    (lambda: crossing_times(T, _x(T), direction=2), "direction must be -1, 0 or 1"),
    (lambda: interpolate_cubic([[0.0, 1.0, 2.0, 3.0]], [[0.0, 1.0, 2.0, 3.0]], 0.5), "1-D arrays"),
    (lambda: extrema(T, _x(T), _xdot(T)[:-1]), "same length"),
    (lambda: damped_frequency([1.0]), "at least 2 times"),
    (lambda: damping_ratio_from_extrema([0.5]), "at least 2 extrema"),
    (lambda: damping_ratio_from_extrema([0.5, 0.0]), "away from the rest position"),
    (lambda: overshoot([0.0, 1.0], 1.0, 1.0), "target must differ from start"),
])
def test_bad_input_is_refused(call, message):
    with pytest.raises(ValueError, match=message):
        call()
