# Tests for drake_manip.design's gains, second_order and limits: expected values from chapter 7's math or independent numerics.
"""Tests for ``drake_manip.design.gains``, ``.second_order`` and ``.limits``.

Expected numbers come from the chapter (the worked example of 7.2.2, the gain formulas) or from
computations independent of the module: an RK4 integration of m x'' + b x' + k x = 0, the matrix
exponential of the state matrix by eigendecomposition, ``numpy.roots`` and Vieta's formulas, and
for the sampling limit the exact zero-order-hold discretization of the sampled PD loop (the matrix
exponential by its series) beside Jury's stability test worked by hand.
"""

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drake_manip.design import (
    GainLimit,
    GainLimitError,
    GainLimitWarning,
    SecondOrderResponse,
    analyze_second_order,
    check_gain_limits,
    disturbance_steady_state_error,
    effective_damping,
    effective_inertia,
    gains,
    geared_gains,
    limits,
    max_admissible_omega,
    physical_gains,
    pid_characteristic_roots,
    pid_is_stable,
    second_order,
    unit_mass_gains,
)
from drake_manip.design.gains import motor_side_damping, motor_side_inertia, scale_gains
from drake_manip.design.second_order import pd_closed_loop, pid_steady_state_error

DESIGN_MODULES = (gains, second_order, limits)


# ----------------------------------------------------------------------------------------------
# Independent references
# ----------------------------------------------------------------------------------------------
def rk4_free_response(m, b, k, x0, v0, t_end, x_eq=0.0, h=1e-3):
    """Integrate m x'' + b x' + k (x - x_eq) = 0 with classical RK4; return (t, x, v) samples."""
    n = int(round(t_end / h))
    a = np.array([[0.0, 1.0], [-k / m, -b / m]])
    state = np.array([x0 - x_eq, v0], dtype=float)
    out = np.empty((n + 1, 2))
    out[0] = state
    for i in range(n):
        k1 = a @ state
        k2 = a @ (state + 0.5 * h * k1)
        k3 = a @ (state + 0.5 * h * k2)
        k4 = a @ (state + h * k3)
        state = state + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        out[i + 1] = state
    t = h * np.arange(n + 1)
    return t, out[:, 0] + x_eq, out[:, 1]


def expm_free_response(m, b, k, x0, v0, t):
    """exp(A t) [x0; v0] with A = [[0, 1], [-k/m, -b/m]] via eigendecomposition (A diagonalizable)."""
    a = np.array([[0.0, 1.0], [-k / m, -b / m]])
    lam, vec = np.linalg.eig(a)
    coeff = np.linalg.solve(vec, np.array([x0, v0], dtype=complex))
    states = np.array([vec @ (np.exp(lam * ti) * coeff) for ti in np.atleast_1d(t)])
    return states[:, 0].real, states[:, 1].real


# ----------------------------------------------------------------------------------------------
# Module surface
# ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("module", DESIGN_MODULES, ids=lambda m: m.__name__)
def test_all_lists_public_names_and_they_exist(module):
    assert module.__all__, "__all__ must not be empty"
    for name in module.__all__:
        assert hasattr(module, name), name
        assert not name.startswith("_")


@pytest.mark.parametrize("module", DESIGN_MODULES, ids=lambda m: m.__name__)
def test_every_public_function_cites_a_chapter_equation(module):
    import re

    for name in module.__all__:
        obj = getattr(module, name)
        if callable(obj) and not isinstance(obj, type):
            doc = obj.__doc__ or ""
            assert "Args:" in doc and "Returns:" in doc and "Raises:" in doc, name
            assert re.search(r"\(7\.\d+", doc) or "7.4.1" in doc, name


# ----------------------------------------------------------------------------------------------
# Gain design (7.23-7.28)
# ----------------------------------------------------------------------------------------------
def test_unit_mass_gains_scalar():
    kp, kv = unit_mass_gains(10.0, 0.7)
    assert kp == pytest.approx(100.0, rel=1e-15)  # omega^2 (7.27)
    assert kv == pytest.approx(14.0, rel=1e-15)  # 2 zeta omega (7.28)
    assert type(kp) is float and type(kv) is float


def test_unit_mass_gains_default_is_critical_damping():
    kp, kv = unit_mass_gains(3.0)
    assert (kp, kv) == (9.0, 6.0)


def test_unit_mass_gains_arrays_broadcast():
    kp, kv = unit_mass_gains(np.array([1.0, 2.0, 4.0]), 0.5)
    assert isinstance(kp, np.ndarray) and isinstance(kv, np.ndarray)
    np.testing.assert_allclose(kp, [1.0, 4.0, 16.0])
    np.testing.assert_allclose(kv, [1.0, 2.0, 4.0])
    kp, kv = unit_mass_gains(2.0, [0.0, 1.0])
    np.testing.assert_allclose(kp, [4.0, 4.0])
    np.testing.assert_allclose(kv, [0.0, 4.0])


def test_unit_mass_gains_shape_mismatch_names_arguments():
    with pytest.raises(ValueError, match=r"omega \(2,\).*zeta \(3,\)"):
        unit_mass_gains([1.0, 2.0], [0.1, 0.2, 0.3])


def test_scale_gains_and_physical_gains():
    kp, kv = scale_gains(100.0, 20.0, 2.5)  # kp = m k'p, kv = m k'v
    assert (kp, kv) == (pytest.approx(250.0), pytest.approx(50.0))
    kp, kv = physical_gains(2.5, 10.0, 1.0)  # m omega^2, 2 m zeta omega
    assert (kp, kv) == (pytest.approx(250.0), pytest.approx(50.0))


def test_scale_gains_per_joint_masses():
    # Independent joint design (7.56, 7.57): one unit-mass design scaled by m11, m22.
    kp, kv = scale_gains(*unit_mass_gains(5.0, 1.0), mass=np.array([3.0, 0.5]))
    np.testing.assert_allclose(kp, [75.0, 12.5])
    np.testing.assert_allclose(kv, [30.0, 5.0])


def test_pd_closed_loop_known_values():
    omega, zeta = pd_closed_loop(2.0, 8.0, 4.8)  # the text's example as a PD loop
    assert omega == pytest.approx(2.0, rel=1e-15)
    assert zeta == pytest.approx(0.6, rel=1e-15)
    omega, zeta = pd_closed_loop(1.0, 4.0, 0.0)
    assert (omega, zeta) == (2.0, 0.0)


@settings(max_examples=150, deadline=None)
@given(
    omega=st.floats(1e-2, 1e3),
    zeta=st.one_of(st.just(0.0), st.floats(1e-6, 5.0)),
    mass=st.floats(1e-3, 1e3),
)
def test_gain_design_round_trip(omega, zeta, mass):
    kp_prime, kv_prime = unit_mass_gains(omega, zeta)
    kp, kv = scale_gains(kp_prime, kv_prime, mass)
    kp2, kv2 = physical_gains(mass, omega, zeta)
    assert kp == pytest.approx(kp2, rel=1e-14)
    assert kv == pytest.approx(kv2, rel=1e-14, abs=0.0)
    omega_back, zeta_back = pd_closed_loop(mass, kp, kv)
    assert omega_back == pytest.approx(omega, rel=1e-13)
    assert zeta_back == pytest.approx(zeta, rel=1e-13, abs=0.0)
    # The designed closed loop m x'' + kv x' + kp x = 0 has the designed frequency and damping.
    r = analyze_second_order(mass, kv, kp)
    assert r.omega_n == pytest.approx(omega, rel=1e-13)
    assert r.zeta == pytest.approx(zeta, rel=1e-13, abs=0.0)


# ----------------------------------------------------------------------------------------------
# Gear reduction (7.46-7.52)
# ----------------------------------------------------------------------------------------------
def test_effective_and_motor_side_values():
    i_l, i_m, eta = 0.5, 1e-4, 100.0
    assert effective_inertia(i_l, i_m, eta) == pytest.approx(0.5 + 1e4 * 1e-4)  # I_L + eta^2 I_m
    assert motor_side_inertia(i_l, i_m, eta) == pytest.approx(1e-4 + 0.5 / 1e4)  # I_m + I_L/eta^2
    assert effective_damping(0.2, 1e-3, eta) == pytest.approx(0.2 + 10.0)
    assert motor_side_damping(0.2, 1e-3, eta) == pytest.approx(1e-3 + 0.2 / 1e4)


def test_link_and_motor_side_are_consistent():
    # Energy/power is the same on both sides: I_link_side = eta^2 I_motor_side (7.49 vs 7.50).
    i_l, i_m, eta = np.array([0.3, 2.0]), np.array([2e-5, 1e-4]), np.array([50.0, 160.0])
    np.testing.assert_allclose(effective_inertia(i_l, i_m, eta), eta**2 * motor_side_inertia(i_l, i_m, eta))
    np.testing.assert_allclose(effective_damping(i_l, i_m, eta), eta**2 * motor_side_damping(i_l, i_m, eta))


def test_geared_gains():
    i_l, i_m, eta, omega, zeta = 0.5, 1e-4, 100.0, 20.0, 0.8
    i_eff = 1.5
    kp, kv = geared_gains(i_l, i_m, eta, omega, zeta)
    assert kp == pytest.approx(i_eff * omega**2)  # (7.51)
    assert kv == pytest.approx(i_eff * 2 * zeta * omega)  # (7.52)
    # The gains give the designed closed loop on the effective inertia.
    omega_back, zeta_back = pd_closed_loop(i_eff, kp, kv)
    assert (omega_back, zeta_back) == (pytest.approx(omega), pytest.approx(zeta))


def test_geared_gains_direct_drive_and_arrays():
    # eta = 1 with no motor inertia is the plain physical design.
    assert geared_gains(2.0, 0.0, 1.0, 3.0, 0.5) == pytest.approx(physical_gains(2.0, 3.0, 0.5))
    kp, kv = geared_gains([1.0, 0.0], [0.0, 1e-3], [1.0, 100.0], 2.0)
    np.testing.assert_allclose(kp, [4.0, 40.0])
    np.testing.assert_allclose(kv, [4.0, 40.0])


def test_geared_gains_zero_inertia_rejected():
    with pytest.raises(ValueError, match=r"effective inertia .* must be positive"):
        geared_gains(0.0, 0.0, 10.0, 1.0)


# ----------------------------------------------------------------------------------------------
# Second-order analysis (7.4-7.14)
# ----------------------------------------------------------------------------------------------
def test_text_example():
    r = analyze_second_order(2.0, 4.8, 8.0)
    assert r.omega_n == 2.0
    assert r.zeta == 0.6
    assert r.omega_d == 1.6
    assert r.period == pytest.approx(2 * math.pi / 1.6, rel=1e-15)
    assert r.kind == "oscillatory"
    np.testing.assert_allclose(np.sort_complex(r.poles), np.sort_complex(np.roots([2.0, 4.8, 8.0])), atol=1e-14)


@pytest.mark.parametrize(
    ("m", "b", "k", "kind"),
    [
        (1.0, 0.0, 4.0, "undamped"),
        (2.0, 4.8, 8.0, "oscillatory"),
        (1.0, 2.0, 1.0, "critically damped"),
        (2.0, 8.0, 8.0, "critically damped"),
        (1.0, 5.0, 4.0, "overdamped"),
    ],
)
def test_kinds_and_poles(m, b, k, kind):
    r = analyze_second_order(m, b, k)
    assert isinstance(r, SecondOrderResponse)
    assert r.kind == kind
    assert r.poles.dtype == complex and r.poles.shape == (2,)
    expected = np.sort_complex(np.roots([m, b, k]).astype(complex))
    np.testing.assert_allclose(np.sort_complex(r.poles), expected, atol=1e-7)  # np.roots: double root ~1e-8
    if kind in ("undamped", "oscillatory"):
        assert r.omega_d == pytest.approx(r.omega_n * math.sqrt(1 - r.zeta**2))
        assert r.period == pytest.approx(2 * math.pi / r.omega_d)
    else:
        assert r.omega_d is None and r.period is None
    if kind == "undamped":
        assert r.zeta == 0.0 and r.omega_d == r.omega_n


def test_critical_damping_tolerance():
    k, m = 3.0, 7.0
    b_crit = 2 * math.sqrt(k * m)
    assert analyze_second_order(m, b_crit, k).kind == "critically damped"
    assert analyze_second_order(m, b_crit * (1 + 1e-13), k).kind == "critically damped"
    assert analyze_second_order(m, b_crit * (1 + 1e-9), k).kind == "overdamped"
    assert analyze_second_order(m, b_crit * (1 - 1e-9), k).kind == "oscillatory"


def test_overdamped_poles_are_accurate_for_large_zeta():
    r = analyze_second_order(1.0, 2e8, 1.0)  # zeta = 1e8: slow pole ~ -1/(2 zeta)
    slow, fast = r.poles
    assert slow.real == pytest.approx(-1.0 / 2e8, rel=1e-12)
    assert fast.real == pytest.approx(-2e8, rel=1e-12)
    assert slow.real * fast.real == pytest.approx(1.0, rel=1e-12)  # product = k/m


def test_result_is_frozen_and_poles_read_only():
    r = analyze_second_order(2.0, 4.8, 8.0)
    with pytest.raises(AttributeError):
        r.zeta = 0.1
    with pytest.raises(ValueError):
        r.poles[0] = 0.0
    assert r == analyze_second_order(2.0, 4.8, 8.0)


CASES = [
    # (m, b, k, x0, v0, x_eq)
    (1.0, 0.0, 4.0, 1.0, 0.0, 0.0),  # undamped (7.7)
    (2.0, 0.0, 8.0, 0.3, -1.5, 0.2),
    (2.0, 4.8, 8.0, 1.0, 0.0, 0.0),  # the text's example (7.14)
    (2.0, 4.8, 8.0, -0.5, 2.0, 1.0),
    (1.0, 2.0, 1.0, 1.0, 0.0, 0.0),  # critically damped
    (1.0, 2.0, 1.0, 0.0, 1.0, -0.3),
    (1.0, 5.0, 4.0, 1.0, 0.0, 0.0),  # overdamped, poles -1 and -4
    (0.5, 6.0, 2.0, -1.0, 3.0, 0.5),
]


@pytest.mark.parametrize(("m", "b", "k", "x0", "v0", "x_eq"), CASES)
def test_response_matches_rk4(m, b, k, x0, v0, x_eq):
    r = analyze_second_order(m, b, k)
    t, x_ref, v_ref = rk4_free_response(m, b, k, x0, v0, t_end=4.0, x_eq=x_eq)
    np.testing.assert_allclose(r.response(t, x0, v0, x_eq), x_ref, atol=1e-10)
    np.testing.assert_allclose(r.velocity(t, x0, v0, x_eq), v_ref, atol=1e-10)


@pytest.mark.parametrize(("m", "b", "k", "x0", "v0", "x_eq"), [c for c in CASES if c[1] ** 2 != 4 * c[0] * c[2]])
def test_response_matches_matrix_exponential(m, b, k, x0, v0, x_eq):
    r = analyze_second_order(m, b, k)
    t = np.linspace(0.0, 10.0, 41)
    y_ref, v_ref = expm_free_response(m, b, k, x0 - x_eq, v0, t)
    np.testing.assert_allclose(r.response(t, x0, v0, x_eq), y_ref + x_eq, atol=1e-12)
    np.testing.assert_allclose(r.velocity(t, x0, v0, x_eq), v_ref, atol=1e-12)


@pytest.mark.parametrize(("m", "b", "k", "x0", "v0", "x_eq"), CASES)
def test_response_satisfies_ode_and_initial_conditions(m, b, k, x0, v0, x_eq):
    r = analyze_second_order(m, b, k)
    assert r.response(0.0, x0, v0, x_eq) == pytest.approx(x0, abs=1e-14)
    assert r.velocity(0.0, x0, v0, x_eq) == pytest.approx(v0, abs=1e-14)
    t = np.linspace(0.1, 3.0, 30)
    h = 1e-4
    x = r.response(t, x0, v0, x_eq)
    xd_fd = (r.response(t + h, x0, v0, x_eq) - r.response(t - h, x0, v0, x_eq)) / (2 * h)
    v = r.velocity(t, x0, v0, x_eq)
    np.testing.assert_allclose(v, xd_fd, atol=1e-7)
    xdd_fd = (r.velocity(t + h, x0, v0, x_eq) - r.velocity(t - h, x0, v0, x_eq)) / (2 * h)
    scale = max(1.0, float(np.max(np.abs(m * xdd_fd))))
    np.testing.assert_allclose(m * xdd_fd + b * v + k * (x - x_eq), 0.0, atol=1e-6 * scale)


def test_response_forms_of_the_text():
    # (7.7): x = c cos(omega_n t + phi); released from rest at x0: c = x0, phi = 0.
    r = analyze_second_order(1.0, 0.0, 4.0)
    t = np.linspace(0, 5, 11)
    np.testing.assert_allclose(r.response(t, 0.7, 0.0), 0.7 * np.cos(2.0 * t), atol=1e-15)
    # Critically damped from rest at 1: (1 + omega_n t) exp(-omega_n t).
    r = analyze_second_order(1.0, 2.0, 1.0)
    np.testing.assert_allclose(r.response(t, 1.0, 0.0), (1 + t) * np.exp(-t), atol=1e-15)
    # Overdamped with poles -1, -4 from rest at 1: (4 e^-t - e^-4t) / 3.
    r = analyze_second_order(1.0, 5.0, 4.0)
    np.testing.assert_allclose(r.response(t, 1.0, 0.0), (4 * np.exp(-t) - np.exp(-4 * t)) / 3, atol=1e-15)


def test_amplitude_phase():
    r = analyze_second_order(2.0, 4.8, 8.0)
    c, phi = r.amplitude_phase(1.0, 0.0)
    # c cos(phi) = 1, -c omega_d sin(phi) = zeta omega_n = 1.2.
    assert c * math.cos(phi) == pytest.approx(1.0)
    assert -c * 1.6 * math.sin(phi) == pytest.approx(1.2)
    t = np.linspace(0, 4, 9)
    np.testing.assert_allclose(r.response(t, 1.0, 0.0), c * np.exp(-1.2 * t) * np.cos(1.6 * t + phi), atol=1e-15)
    with pytest.raises(ValueError, match="oscillating system"):
        analyze_second_order(1.0, 5.0, 4.0).amplitude_phase(1.0, 0.0)


def test_response_is_continuous_across_critical_damping():
    m, k = 1.5, 6.0
    b_crit = 2 * math.sqrt(k * m)
    t = np.linspace(0, 5, 51)
    ref = analyze_second_order(m, b_crit, k)
    for factor in (1 - 1e-8, 1 + 1e-8):
        near = analyze_second_order(m, b_crit * factor, k)
        assert near.kind != "critically damped"
        np.testing.assert_allclose(near.response(t, 1.0, -0.5), ref.response(t, 1.0, -0.5), atol=1e-7)
        np.testing.assert_allclose(near.velocity(t, 1.0, -0.5), ref.velocity(t, 1.0, -0.5), atol=1e-7)


def test_overdamped_response_large_time_no_overflow():
    r = analyze_second_order(1.0, 200.0, 1.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        x = r.response(np.array([0.0, 10.0, 1e4]), 1.0, 0.0)
    assert np.all(np.isfinite(x))
    s1, s2 = r.poles.real
    c1 = -s2 / (s1 - s2)  # x0 = 1, v0 = 0: C1 = (v0 - s2 x0) / (s1 - s2); the fast mode is gone
    assert x[1] == pytest.approx(c1 * math.exp(s1 * 10.0), rel=1e-12)
    assert x[2] == pytest.approx(c1 * math.exp(s1 * 1e4), rel=1e-9)


def test_response_scalar_and_array_return_types():
    r = analyze_second_order(2.0, 4.8, 8.0)
    assert type(r.response(1.0, 1.0, 0.0)) is float
    assert type(r.velocity(1.0, 1.0, 0.0)) is float
    assert r.response([0.0, 1.0], 1.0, 0.0).shape == (2,)


# ----------------------------------------------------------------------------------------------
# Disturbance rejection (7.38-7.45)
# ----------------------------------------------------------------------------------------------
def test_disturbance_steady_state_error():
    assert disturbance_steady_state_error(5.0, 100.0) == pytest.approx(0.05)  # f_dist / kp
    assert disturbance_steady_state_error(5.0, mass=2.0, kp_prime=25.0) == pytest.approx(0.1)  # f/(m k'p)
    assert disturbance_steady_state_error(-5.0, 100.0) == pytest.approx(-0.05)
    np.testing.assert_allclose(disturbance_steady_state_error([1.0, 2.0], [10.0, 40.0]), [0.1, 0.05])


def test_disturbance_error_matches_simulated_rest_point():
    # m x'' + kv x' + kp (x - x_d) = f_dist comes to rest at x_d + f_dist / kp (Fig 7.14).
    m, omega, zeta, f_dist, x_d = 2.0, 3.0, 1.0, 4.0, 0.5
    kp, kv = physical_gains(m, omega, zeta)
    x_rest = x_d + f_dist / kp  # equilibrium of the disturbed loop
    t, x, _ = rk4_free_response(m, kv, kp, x0=0.0, v0=0.0, t_end=20.0, x_eq=x_rest, h=1e-2)
    assert x[-1] - x_d == pytest.approx(disturbance_steady_state_error(f_dist, kp), rel=1e-6)


@pytest.mark.parametrize(
    "kwargs",
    [
        {},
        {"kp": 1.0, "mass": 1.0},
        {"kp": 1.0, "kp_prime": 1.0},
        {"mass": 1.0},
        {"kp_prime": 1.0},
        {"kp": 1.0, "mass": 1.0, "kp_prime": 1.0},
    ],
)
def test_disturbance_error_needs_exactly_one_form(kwargs):
    with pytest.raises(ValueError, match="exactly one of kp, or mass together with kp_prime"):
        disturbance_steady_state_error(1.0, **kwargs)


def test_pid_steady_state_error():
    assert pid_steady_state_error(5.0, 100.0, 10.0) == 0.0
    assert pid_steady_state_error(5.0, 100.0, 0.0) == pytest.approx(0.05)
    np.testing.assert_allclose(pid_steady_state_error(5.0, 100.0, [0.0, 1.0]), [0.05, 0.0])


def test_pid_roots_match_numpy_and_vieta():
    # (s + 1)(s + 2)(s + 3) = s^3 + 6 s^2 + 11 s + 6.
    roots = pid_characteristic_roots(kp_prime=11.0, kv_prime=6.0, ki_prime=6.0)
    assert roots.dtype == complex and roots.shape == (3,)
    np.testing.assert_allclose(roots, [-3.0, -2.0, -1.0], atol=1e-12)
    for kp_, kv_, ki_ in [(100.0, 20.0, 50.0), (1.0, 0.5, 3.0), (4.0, 0.0, 1.0)]:
        roots = pid_characteristic_roots(kp_, kv_, ki_)
        np.testing.assert_allclose(np.sort_complex(roots), np.sort_complex(np.roots([1, kv_, kp_, ki_])), atol=1e-9)
        assert roots.sum() == pytest.approx(-kv_, abs=1e-9)  # Vieta
        assert np.prod(roots) == pytest.approx(-ki_, abs=1e-9)
        np.testing.assert_allclose(np.polyval([1, kv_, kp_, ki_], roots), 0.0, atol=1e-8)


def test_pid_roots_with_zero_integral_gain_keep_three_roots():
    roots = pid_characteristic_roots(4.0, 4.0, 0.0)  # s (s + 2)^2
    assert roots.shape == (3,)
    np.testing.assert_allclose(np.sort_complex(roots), [-2.0, -2.0, 0.0], atol=1e-6)


def test_pid_is_stable_examples():
    assert pid_is_stable(11.0, 6.0, 6.0)
    assert not pid_is_stable(1.0, 0.5, 3.0)  # kv' kp' = 0.5 < 3
    assert not pid_is_stable(4.0, 4.0, 0.0)  # root at 0
    assert not pid_is_stable(4.0, 0.0, 1.0)
    # Boundary kv' kp' = ki': (s + a)(s^2 + b) has roots +- i sqrt(b): not asymptotically stable.
    assert not pid_is_stable(2.0, 3.0, 6.0)
    np.testing.assert_allclose(np.sort(pid_characteristic_roots(2.0, 3.0, 6.0).real), [-3.0, 0.0, 0.0], atol=1e-12)


@settings(max_examples=200, deadline=None)
@given(kp_=st.floats(1e-2, 1e3), kv_=st.floats(1e-2, 1e2), ki_=st.floats(1e-2, 1e4))
def test_pid_is_stable_agrees_with_roots(kp_, kv_, ki_):
    margin = kv_ * kp_ - ki_
    if abs(margin) < 1e-3 * max(kv_ * kp_, ki_):
        return  # too close to the boundary for the numerical roots to decide
    stable_by_roots = bool(np.all(pid_characteristic_roots(kp_, kv_, ki_).real < 0))
    assert pid_is_stable(kp_, kv_, ki_) == stable_by_roots


# ----------------------------------------------------------------------------------------------
# Gain limits (7.4.1)
# ----------------------------------------------------------------------------------------------
def test_max_admissible_omega_each_rule():
    assert max_admissible_omega(resonant_frequency=100.0) == (50.0, "resonant_frequency")
    omega, name = max_admissible_omega(delay=0.01)
    assert (omega, name) == (pytest.approx(100.0 / 3), "delay")  # omega_delay = 1 / delay
    omega, name = max_admissible_omega(sampling_period=0.001)
    assert (omega, name) == (pytest.approx(1000.0 / 5), "sampling_period")  # omega_sampling = 1 / T


def test_max_admissible_omega_takes_the_smallest():
    omega, name = max_admissible_omega(resonant_frequency=100.0, delay=0.01, sampling_period=0.001)
    assert (omega, name) == (pytest.approx(100.0 / 3), "delay")
    omega, name = max_admissible_omega(resonant_frequency=50.0, delay=0.01, sampling_period=0.001)
    assert (omega, name) == (25.0, "resonant_frequency")
    omega, name = max_admissible_omega(resonant_frequency=100.0, delay=0.01, sampling_period=0.01)
    assert (omega, name) == (pytest.approx(20.0), "sampling_period")  # 1 / 0.01 / 5


def test_check_gain_limits_raises_with_message():
    # 1 / 0.04 s / 5 = 5 rad/s.
    expected = r"omega = 8 rad/s exceeds omega_sampling/5 = 5 rad/s \(sampling_period = 0\.04 s\)"
    with pytest.raises(ValueError, match=expected):
        check_gain_limits(8.0, sampling_period=0.04)
    with pytest.raises(GainLimitError, match=r"largest admissible omega is 5 rad/s \(set by sampling_period\)"):
        check_gain_limits(8.0, sampling_period=0.04)
    assert issubclass(GainLimitError, ValueError)


def test_check_gain_limits_names_every_violated_limit():
    with pytest.raises(GainLimitError) as info:
        check_gain_limits(40.0, resonant_frequency=1000.0, delay=0.02, sampling_period=0.01)
    msg = str(info.value)
    assert "omega_delay/3 = 16.7 rad/s (delay = 0.02 s)" in msg
    assert "omega_sampling/5 = 20 rad/s (sampling_period = 0.01 s)" in msg
    assert "omega_resonant/2" not in msg
    assert "largest admissible omega is 16.7 rad/s (set by delay)" in msg


def test_check_gain_limits_resonance_message():
    expected = r"omega = 60 rad/s exceeds omega_resonant/2 = 50 rad/s \(resonant_frequency = 100 rad/s\)"
    with pytest.raises(GainLimitError, match=expected):
        check_gain_limits(60.0, resonant_frequency=100.0)


def test_check_gain_limits_warn_mode():
    with pytest.warns(GainLimitWarning, match=r"omega = 8 rad/s exceeds omega_sampling/5 = 5 rad/s"):
        limits = check_gain_limits(8.0, sampling_period=0.04, mode="warn")
    assert [lim.satisfied for lim in limits] == [False]
    assert issubclass(GainLimitWarning, UserWarning)


def test_check_gain_limits_returns_records_when_satisfied():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        limits = check_gain_limits(10.0, resonant_frequency=100.0, sampling_period=0.01)
    assert [lim.name for lim in limits] == ["resonant_frequency", "sampling_period"]
    assert all(isinstance(lim, GainLimit) and lim.satisfied for lim in limits)
    assert limits[0].omega_max == 50.0 and limits[0].divisor == 2
    assert limits[1].label == "omega_sampling/5" and limits[1].divisor == 5
    assert limits[1].frequency == pytest.approx(100.0)  # 1 / 0.01 s: the sampling rate
    assert limits[1].omega_max == pytest.approx(20.0)


def test_max_admissible_omega_passes_check():
    kwargs = {"resonant_frequency": 80.0, "delay": 0.005, "sampling_period": 0.002}
    omega_max, _ = max_admissible_omega(**kwargs)
    check_gain_limits(omega_max, **kwargs)
    with pytest.raises(GainLimitError):
        check_gain_limits(omega_max * (1 + 1e-9), **kwargs)


def test_check_gain_limits_message_separates_close_values():
    # 6.67 and 1 / 0.03 / 5 = 6.6666... both round to 6.67 at 3 digits.
    with pytest.raises(GainLimitError, match=r"omega = 6\.67 rad/s exceeds omega_sampling/5 = 6\.667 rad/s"):
        check_gain_limits(6.67, sampling_period=0.03)


def test_check_gain_limits_per_joint_array():
    with pytest.raises(GainLimitError, match=r"max\(omega\) = 8 rad/s"):
        check_gain_limits([1.0, 8.0], sampling_period=0.04)
    assert check_gain_limits([1.0, 4.0], sampling_period=0.04)[0].satisfied


def _expm_series(M, terms=30):
    """exp(M) by its Taylor series (exact here: the matrices below are nilpotent)."""
    out, term = np.eye(len(M)), np.eye(len(M))
    for k in range(1, terms):
        term = term @ M / k
        out = out + term
    return out


def _held_pd(omega, zeta, period):
    """The unit mass x'' = u under the sampled PD command u_k = -k'v x'_k - k'p (x_k - x_d), held.

    Exact zero-order-hold discretization: over a period the augmented state z = [e, e', u] obeys
    z' = F z with F = [[0, 1, 0], [0, 0, 1], [0, 0, 0]] (the command is held), so
    z(t_k + s) = exp(F s) z_k. Returns ``(A, flow)``: the sample-to-sample map of (e, e') and
    ``flow(s)``, the 3 x 3 matrix exp(F s).
    """
    kp, kv = omega**2, 2.0 * zeta * omega  # (7.27), (7.28)
    F = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]])
    K = np.array([[1.0, 0.0], [0.0, 1.0], [-kp, -kv]])  # z_k = K [e_k, e'_k]
    return _expm_series(F * period)[:2] @ K, lambda s: _expm_series(F * s) @ K


def _spectral_radius(omega, zeta, period):
    return float(np.max(np.abs(np.linalg.eigvals(_held_pd(omega, zeta, period)[0]))))


def _boundary_omega_t(zeta, period=0.02):
    """omega T at which the held PD loop loses stability, by bisection on its spectral radius."""
    lo, hi = 1e-3, 20.0
    assert _spectral_radius(lo / period, zeta, period) < 1.0 <= _spectral_radius(hi / period, zeta, period)
    while hi - lo > 1e-9:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _spectral_radius(mid / period, zeta, period) < 1.0 else (lo, mid)
    return 0.5 * (lo + hi)


@pytest.mark.parametrize("zeta", [0.3, 0.5, 1.0, 2.0])
def test_held_pd_stability_boundary_is_the_jury_bound(zeta):
    # Jury on z^2 - tr A z + det A: stable iff k'v T < 2 and k'v > k'p T / 2,
    # i.e. omega T < min(1 / zeta, 4 zeta) (the bound quoted in max_admissible_omega).
    assert _boundary_omega_t(zeta) == pytest.approx(min(1.0 / zeta, 4.0 * zeta), abs=1e-6)


def test_sampling_bound_lies_inside_the_stable_region_and_two_pi_over_t_does_not():
    T, zeta = 0.02, 1.0
    boundary = _boundary_omega_t(zeta, T)
    assert boundary == pytest.approx(1.0, abs=1e-6)  # the zeta = 1 loop: a pole at z = -1

    omega_max, _ = max_admissible_omega(sampling_period=T)
    assert omega_max * T == pytest.approx(0.2)
    assert omega_max * T < boundary / 4  # a factor 5 inside the stable region
    assert _spectral_radius(omega_max, zeta, T) < 0.86  # 0.854

    two_pi = 2 * math.pi / T / 5  # the reading omega_sampling = 2 pi / T
    assert two_pi * T == pytest.approx(1.2566, abs=1e-4)
    assert two_pi * T > boundary and _spectral_radius(two_pi, zeta, T) > 1.0
    assert boundary / (two_pi * T) == pytest.approx(5 / (2 * math.pi), abs=1e-6)  # unstable from 0.80 of it


def _deviation_from_design(omega, period, duration_in_omega_t=15.0, per_period=20):
    """max |x(t) - x_design(t)| of the held PD loop (zeta = 1) for a unit step from rest,
    intersample motion included; x_design = 1 - (1 + omega t) exp(-omega t) (7.22)."""
    A, flow = _held_pd(omega, 1.0, period)
    s = np.linspace(0.0, period, per_period, endpoint=False)
    flows = [flow(si) for si in s]
    e, worst = np.array([-1.0, 0.0]), 0.0
    for k in range(int(math.ceil(duration_in_omega_t / (omega * period)))):
        t = k * period + s
        x = 1.0 + np.array([(f @ e)[0] for f in flows])
        worst = max(worst, float(np.max(np.abs(x - (1.0 - (1.0 + omega * t) * np.exp(-omega * t))))))
        e = A @ e
    return worst


def test_sampling_bound_keeps_the_response_as_designed():
    T = 0.02
    omega_max, _ = max_admissible_omega(sampling_period=T)
    assert _deviation_from_design(omega_max, T) < 0.05  # 0.039 of the step at omega T = 0.2
    assert _deviation_from_design(0.5 * omega_max, T) < 0.025
    # Half way to the 2 pi / T reading's bound the response already strays by more than 10 %.
    assert _deviation_from_design(0.5 * 2 * math.pi / T / 5, T) > 0.1


@pytest.mark.parametrize("fn", [max_admissible_omega, lambda **kw: check_gain_limits(1.0, **kw)])
def test_gain_limits_need_at_least_one_limit(fn):
    with pytest.raises(ValueError, match="at least one of resonant_frequency, delay or sampling_period"):
        fn()


def test_check_gain_limits_bad_mode():
    with pytest.raises(ValueError, match=r"mode must be 'raise' or 'warn', got 'ignore'"):
        check_gain_limits(1.0, delay=0.1, mode="ignore")


# ----------------------------------------------------------------------------------------------
# Argument checking: every bad argument gives a ValueError naming it and the expected value
# ----------------------------------------------------------------------------------------------
UNIT = r"(?: \(.+\))?"  # the argument's unit, where it has one
POS = rf"must be positive{UNIT}"
NONNEG = rf"must be non-negative{UNIT}"
FIN = rf"must be finite{UNIT}"

BAD_ARGS = [
    (lambda: unit_mass_gains(-1.0), rf"omega {POS}, got -1\.0"),
    (lambda: unit_mass_gains(0.0), rf"omega {POS}, got 0\.0"),
    (lambda: unit_mass_gains(float("nan")), rf"omega {FIN}, got nan"),
    (lambda: unit_mass_gains(float("inf")), rf"omega {FIN}, got inf"),
    (lambda: unit_mass_gains([1.0, -2.0]), rf"omega {POS}, got -2\.0 at index 1"),
    (lambda: unit_mass_gains(1.0, -0.1), rf"zeta {NONNEG}, got -0\.1"),
    (lambda: unit_mass_gains(1.0, float("inf")), rf"zeta {FIN}, got inf"),
    (lambda: scale_gains(-1.0, 1.0, 1.0), rf"kp_prime {NONNEG}, got -1\.0"),
    (lambda: scale_gains(1.0, -1.0, 1.0), rf"kv_prime {NONNEG}, got -1\.0"),
    (lambda: scale_gains(1.0, 1.0, 0.0), rf"mass {POS}, got 0\.0"),
    (lambda: scale_gains(1.0, 1.0, [1.0, -1.0]), rf"mass {POS}, got -1\.0 at index 1"),
    (lambda: physical_gains(-2.0, 1.0), rf"mass {POS}, got -2\.0"),
    (lambda: physical_gains(1.0, -1.0), rf"omega {POS}, got -1\.0"),
    (lambda: physical_gains(1.0, 1.0, -1.0), rf"zeta {NONNEG}, got -1\.0"),
    (lambda: effective_inertia(-1.0, 1.0, 1.0), rf"link_inertia {NONNEG}, got -1\.0"),
    (lambda: effective_inertia(1.0, -1.0, 1.0), rf"motor_inertia {NONNEG}, got -1\.0"),
    (lambda: effective_inertia(1.0, 1.0, 0.0), rf"gear_ratio {POS}, got 0\.0"),
    (lambda: effective_damping(-1.0, 1.0, 1.0), rf"link_damping {NONNEG}, got -1\.0"),
    (lambda: effective_damping(1.0, float("nan"), 1.0), rf"motor_damping {FIN}, got nan"),
    (lambda: motor_side_inertia(1.0, 1.0, -3.0), rf"gear_ratio {POS}, got -3\.0"),
    (lambda: motor_side_damping(1.0, -1.0, 2.0), rf"motor_damping {NONNEG}, got -1\.0"),
    (lambda: geared_gains(1.0, 1.0, 1.0, 0.0), rf"omega {POS}, got 0\.0"),
    (lambda: geared_gains(1.0, 1.0, 1.0, 1.0, -1.0), rf"zeta {NONNEG}, got -1\.0"),
    (lambda: pd_closed_loop(0.0, 1.0, 1.0), rf"mass {POS}, got 0\.0"),
    (lambda: pd_closed_loop(1.0, 0.0, 1.0), rf"kp {POS}, got 0\.0"),
    (lambda: pd_closed_loop(1.0, 1.0, -1.0), rf"kv {NONNEG}, got -1\.0"),
    (lambda: analyze_second_order(0.0, 1.0, 1.0), rf"m {POS}, got 0\.0"),
    (lambda: analyze_second_order(1.0, -1.0, 1.0), rf"b {NONNEG}, got -1\.0"),
    (lambda: analyze_second_order(1.0, 1.0, 0.0), rf"k {POS}, got 0\.0: without a restoring force"),
    (lambda: analyze_second_order(1.0, 1.0, -4.0), rf"k {POS}, got -4\.0"),
    (lambda: analyze_second_order(1.0, 1.0, float("nan")), rf"k {FIN}, got nan"),
    (lambda: analyze_second_order([1.0, 2.0], 1.0, 1.0), r"m must be a scalar"),
    (lambda: analyze_second_order(1.0, 1.0, 1.0).response(float("nan"), 1.0, 0.0), rf"t {FIN}, got nan"),
    (lambda: analyze_second_order(1.0, 1.0, 1.0).response(1.0, float("inf"), 0.0), r"x0 must be finite, got inf"),
    (lambda: analyze_second_order(1.0, 1.0, 1.0).velocity(1.0, 0.0, float("nan")), r"v0 must be finite, got nan"),
    (lambda: analyze_second_order(1.0, 1.0, 1.0).response(1.0, 0.0, 0.0, float("inf")), r"x_eq must be finite"),
    (lambda: disturbance_steady_state_error(float("nan"), 1.0), rf"f_dist {FIN}, got nan"),
    (lambda: disturbance_steady_state_error(1.0, 0.0), rf"kp {POS}, got 0\.0"),
    (lambda: disturbance_steady_state_error(1.0, mass=-1.0, kp_prime=1.0), rf"mass {POS}, got -1\.0"),
    (lambda: disturbance_steady_state_error(1.0, mass=1.0, kp_prime=0.0), rf"kp_prime {POS}, got 0\.0"),
    (lambda: pid_steady_state_error(1.0, -1.0, 1.0), rf"kp {POS}, got -1\.0"),
    (lambda: pid_steady_state_error(1.0, 1.0, -1.0), rf"ki {NONNEG}, got -1\.0"),
    (lambda: pid_characteristic_roots(-1.0, 1.0, 1.0), rf"kp_prime {NONNEG}, got -1\.0"),
    (lambda: pid_characteristic_roots(1.0, -1.0, 1.0), rf"kv_prime {NONNEG}, got -1\.0"),
    (lambda: pid_is_stable(1.0, 1.0, -1.0), rf"ki_prime {NONNEG}, got -1\.0"),
    (lambda: pid_is_stable(1.0, float("inf"), 1.0), rf"kv_prime {FIN}, got inf"),
    (lambda: max_admissible_omega(resonant_frequency=0.0), rf"resonant_frequency {POS}, got 0\.0"),
    (lambda: max_admissible_omega(delay=-0.1), rf"delay {POS}, got -0\.1"),
    (lambda: max_admissible_omega(sampling_period=float("nan")), rf"sampling_period {FIN}, got nan"),
    (lambda: check_gain_limits(-1.0, delay=0.1), rf"omega {POS}, got -1\.0"),
    (lambda: check_gain_limits(1.0, sampling_period=0.0), rf"sampling_period {POS}, got 0\.0"),
]


@pytest.mark.parametrize(
    ("call", "match"), BAD_ARGS, ids=[f"{m.split(' ')[0]}-{i}" for i, (_, m) in enumerate(BAD_ARGS)]
)
def test_bad_arguments(call, match):
    with pytest.raises(ValueError, match=match):
        call()


@pytest.mark.parametrize("value", ["2.0", None, 1j, True])
def test_non_real_arguments_raise_type_error(value):
    with pytest.raises(TypeError, match=r"omega must be a real number"):
        unit_mass_gains(value)


def test_design_imports_only_numpy_the_standard_library_and_the_checks():
    # design is the lowest layer above _checks: no Drake, no other subpackage.
    import ast
    import pathlib
    import sys

    folder = pathlib.Path(gains.__file__).parent
    allowed = {"numpy", "numpy.typing"} | set(sys.stdlib_module_names)
    for path in folder.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names = [node.module]
            elif isinstance(node, ast.ImportFrom):
                assert node.level == 1 or node.module == "_checks", (path.name, node.module)
                continue
            else:
                continue
            for name in names:
                assert name in allowed or name.split(".")[0] in allowed, (path.name, name)


def test_overflowing_results_and_bad_joint_vectors_raise():
    from drake_manip.design import two_link_position, two_link_terms

    # 1 / 1e-320 = 1e320 is past the largest double (about 1.8e308).
    with pytest.raises(ValueError, match=r"omega_delay must be finite, got inf from delay = 1e-320"):
        max_admissible_omega(delay=1e-320)
    with pytest.raises(ValueError, match=r"kp must be finite, got inf"):
        physical_gains(1e300, 1e10)
    with pytest.raises(ValueError, match=r"q must be finite \(rad\), got nan at index 1"):
        two_link_terms([0.1, math.nan])
    with pytest.raises(ValueError, match=r"q must be 2 numbers \(rad\), got shape \(3,\)"):
        two_link_position([0.1, 0.2, 0.3])
