# Gain design of chapter 7: unit-mass gains from omega and zeta, scaled to a mass, and through a gear reduction.
"""Gain design (7.23-7.28) and gear reduction (7.46-7.52), plain numpy.

- Unit-mass gains: k'p = omega^2, k'v = 2 zeta omega (7.27, 7.28), scaled to a mass or an
  effective inertia: kp = m k'p, kv = m k'v (7.25, 7.26).
- Through a gear reduction: the link-side inertia I_L + eta^2 I_m and damping (7.50), the
  motor-side ones (7.49), and the link-side gains (7.51, 7.52).

Frequencies are in rad/s, masses, inertias, damping coefficients and gains in consistent SI
units. Per-joint arrays broadcast; a function returns floats when every argument is a scalar and
arrays otherwise. Arguments are checked by :mod:`drake_manip._checks` (``ValueError`` naming the
argument and its unit; a value that is not a real number raises ``ArgumentTypeError``, a
``TypeError``), and a result that overflows raises ``ValueError`` instead of returning inf.

Example::

    kp_prime, kv_prime = unit_mass_gains(omega=10.0)          # 100.0, 20.0
    kp, kv = geared_gains(0.1, 1e-4, 50.0, omega=10.0)        # I_eff = 0.35 kg m^2
"""

from numpy.typing import ArrayLike

from .._checks import check_array, check_broadcast, check_result, overflow_checked

__all__ = [
    "unit_mass_gains",
    "physical_gains",
    "effective_inertia",
    "effective_damping",
    "geared_gains",
]

_MASS_UNIT = "kg or kg m^2"


@overflow_checked
def unit_mass_gains(omega: ArrayLike, zeta: ArrayLike = 1.0):
    """Unit-mass PD gains for a desired closed-loop frequency and damping ratio (7.27, 7.28).

    With the unit-mass law f' = -k'v x' - k'p (x - x_d) the closed loop is
    x'' + k'v x' + k'p x = k'p x_d, which matches x'' + 2 zeta omega x' + omega^2 x = omega^2 x_d
    (7.22) when::

        k'p = omega^2            (7.27)
        k'v = 2 zeta omega       (7.28)

    Args:
        omega: Desired closed-loop natural frequency in rad/s, > 0; scalar or per joint.
        zeta: Desired damping ratio, >= 0 (1.0, the default, is critical damping); scalar or per
            joint.

    Returns:
        ``(kp_prime, kv_prime)``: floats if both arguments are scalars, else arrays broadcast to a
        common shape.

    Raises:
        ValueError: If ``omega`` is not positive and finite, ``zeta`` is negative or not finite,
            the shapes do not broadcast, or a gain overflows.
    """
    w = check_array("omega", omega, "positive", unit="rad/s")
    z = check_array("zeta", zeta, "nonnegative")
    w, z = check_broadcast(omega=w, zeta=z)
    given = {"omega": omega, "zeta": zeta}
    return check_result("kp_prime", w**2, given), check_result("kv_prime", 2.0 * z * w, given)


@overflow_checked
def scale_gains(kp_prime: ArrayLike, kv_prime: ArrayLike, mass: ArrayLike):
    """Scale unit-mass gains to physical gains for a mass or inertia (7.25, 7.26).

    The unit-mass design is used on a system of mass m by f = m f', i.e.::

        kp = m k'p               (7.25 with 7.27)
        kv = m k'v               (7.26 with 7.28)

    Args:
        kp_prime: Unit-mass stiffness gain k'p in 1/s^2, >= 0.
        kv_prime: Unit-mass damping gain k'v in 1/s, >= 0.
        mass: Mass (kg) or inertia (kg m^2), > 0; e.g. the diagonal inertias m11, m22 of the
            independent joint design (7.56, 7.57).

    Returns:
        ``(kp, kv)``: floats if every argument is a scalar, else broadcast arrays.

    Raises:
        ValueError: If a gain is negative or not finite, ``mass`` is not positive and finite,
            the shapes do not broadcast, or a gain overflows.
    """
    kp_ = check_array("kp_prime", kp_prime, "nonnegative", unit="1/s^2")
    kv_ = check_array("kv_prime", kv_prime, "nonnegative", unit="1/s")
    m = check_array("mass", mass, "positive", unit=_MASS_UNIT)
    kp_, kv_, m = check_broadcast(kp_prime=kp_, kv_prime=kv_, mass=m)
    given = {"kp_prime": kp_prime, "kv_prime": kv_prime, "mass": mass}
    return check_result("kp", m * kp_, given), check_result("kv", m * kv_, given)


@overflow_checked
def physical_gains(mass: ArrayLike, omega: ArrayLike, zeta: ArrayLike = 1.0):
    """Physical PD gains giving a mass the desired closed-loop frequency and damping (7.25, 7.26).

    For m x'' = f with f = -kp (x - x_d) - kv x' (7.20)::

        kp = m omega^2           (7.25)
        kv = 2 m zeta omega      (7.26)

    Args:
        mass: Mass (kg) or inertia (kg m^2), > 0; scalar or per joint.
        omega: Desired closed-loop natural frequency in rad/s, > 0.
        zeta: Desired damping ratio, >= 0 (default 1.0, critical damping).

    Returns:
        ``(kp, kv)``: floats if every argument is a scalar, else broadcast arrays.

    Raises:
        ValueError: If ``mass`` or ``omega`` is not positive and finite, ``zeta`` is negative or
            not finite, the shapes do not broadcast, or a gain overflows.
    """
    m = check_array("mass", mass, "positive", unit=_MASS_UNIT)
    w = check_array("omega", omega, "positive", unit="rad/s")
    z = check_array("zeta", zeta, "nonnegative")
    m, w, z = check_broadcast(mass=m, omega=w, zeta=z)
    given = {"mass": mass, "omega": omega, "zeta": zeta}
    return check_result("kp", m * w**2, given), check_result("kv", 2.0 * m * z * w, given)


@overflow_checked
def _through_gear(result: str, names: tuple[str, str], link, motor, gear_ratio, unit: str,
                  *, motor_side: bool):
    """I_L + eta^2 I_m (link side, 7.50) or I_m + I_L / eta^2 (motor side, 7.49), checked."""
    link_name, motor_name = names
    lk = check_array(link_name, link, "nonnegative", unit=unit)
    mt = check_array(motor_name, motor, "nonnegative", unit=unit)
    eta = check_array("gear_ratio", gear_ratio, "positive")
    check_broadcast(**{link_name: lk, motor_name: mt, "gear_ratio": eta})
    value = mt + lk / eta**2 if motor_side else lk + eta**2 * mt
    return check_result(result, value, {link_name: link, motor_name: motor, "gear_ratio": gear_ratio})


_INERTIAS = ("link_inertia", "motor_inertia")
_DAMPINGS = ("link_damping", "motor_damping")


def effective_inertia(link_inertia: ArrayLike, motor_inertia: ArrayLike, gear_ratio: ArrayLike):
    """Inertia seen at the link through a gear reduction (7.50).

    With theta_L = theta_m / eta (7.46) and tau_L = eta tau_m (7.47)::

        I_eff = I_L + eta^2 I_m  (7.50)

    Args:
        link_inertia: Link inertia I_L about the joint axis in kg m^2, >= 0.
        motor_inertia: Motor rotor inertia I_m in kg m^2, >= 0.
        gear_ratio: Gear ratio eta = R / r (motor turns per link turn), > 0.

    Returns:
        The effective inertia: a float if every argument is a scalar, else a broadcast array.

    Raises:
        ValueError: If an inertia is negative or not finite, ``gear_ratio`` is not positive and
            finite, or the shapes do not broadcast.
    """
    return _through_gear("effective_inertia", _INERTIAS, link_inertia, motor_inertia, gear_ratio,
                         "kg m^2", motor_side=False)


def effective_damping(link_damping: ArrayLike, motor_damping: ArrayLike, gear_ratio: ArrayLike):
    """Viscous damping seen at the link through a gear reduction, b_eff = b_L + eta^2 b_m (7.50).

    Args:
        link_damping: Link-side viscous damping b_L in N m s/rad, >= 0.
        motor_damping: Motor viscous damping b_m in N m s/rad, >= 0.
        gear_ratio: Gear ratio eta, > 0.

    Returns:
        b_eff, broadcast like :func:`effective_inertia`.

    Raises:
        ValueError: As :func:`effective_inertia`, for the dampings.
    """
    return _through_gear("effective_damping", _DAMPINGS, link_damping, motor_damping, gear_ratio,
                         "N m s/rad", motor_side=False)


def motor_side_inertia(link_inertia: ArrayLike, motor_inertia: ArrayLike, gear_ratio: ArrayLike):
    """Inertia seen at the motor, I_m + I_L / eta^2 (7.49), for ``link_inertia`` I_L,
    ``motor_inertia`` I_m (kg m^2, >= 0) and ``gear_ratio`` eta (> 0); checked and broadcast as
    :func:`effective_inertia`."""
    return _through_gear("motor_side_inertia", _INERTIAS, link_inertia, motor_inertia, gear_ratio,
                         "kg m^2", motor_side=True)


def motor_side_damping(link_damping: ArrayLike, motor_damping: ArrayLike, gear_ratio: ArrayLike):
    """Viscous damping seen at the motor, b_m + b_L / eta^2 (7.49), for ``link_damping`` b_L,
    ``motor_damping`` b_m (N m s/rad, >= 0) and ``gear_ratio`` eta (> 0); checked and broadcast
    as :func:`effective_inertia`."""
    return _through_gear("motor_side_damping", _DAMPINGS, link_damping, motor_damping, gear_ratio,
                         "N m s/rad", motor_side=True)


@overflow_checked
def geared_gains(
    link_inertia: ArrayLike,
    motor_inertia: ArrayLike,
    gear_ratio: ArrayLike,
    omega: ArrayLike,
    zeta: ArrayLike = 1.0,
):
    """Link-side PD gains for a geared joint (7.51, 7.52).

    The unit-mass gains (7.27, 7.28) are scaled by the effective link-side inertia (7.50)::

        kp = (I_L + eta^2 I_m) k'p = (I_L + eta^2 I_m) omega^2        (7.51)
        kv = (I_L + eta^2 I_m) k'v = (I_L + eta^2 I_m) 2 zeta omega   (7.52)

    The gains act on the link angle and produce a link torque tau_L = eta tau_m.

    Args:
        link_inertia: Link inertia I_L in kg m^2, >= 0.
        motor_inertia: Motor rotor inertia I_m in kg m^2, >= 0.
        gear_ratio: Gear ratio eta, > 0.
        omega: Desired closed-loop frequency in rad/s, > 0.
        zeta: Desired damping ratio, >= 0 (default 1.0).

    Returns:
        ``(kp, kv)``: floats if every argument is a scalar, else broadcast arrays.

    Raises:
        ValueError: If an argument is outside its domain, the effective inertia is zero (both
            inertias zero), or the shapes do not broadcast.
    """
    i_eff = check_array("effective_inertia", effective_inertia(link_inertia, motor_inertia, gear_ratio))
    if not (i_eff > 0).all():
        raise ValueError(
            "the effective inertia I_L + eta^2 I_m must be positive, got 0.0 "
            "(link_inertia and motor_inertia are both zero)"
        )
    w = check_array("omega", omega, "positive", unit="rad/s")
    z = check_array("zeta", zeta, "nonnegative")
    i_eff, w, z = check_broadcast(effective_inertia=i_eff, omega=w, zeta=z)
    given = {"link_inertia": link_inertia, "motor_inertia": motor_inertia, "gear_ratio": gear_ratio,
             "omega": omega, "zeta": zeta}
    return check_result("kp", i_eff * w**2, given), check_result("kv", 2.0 * i_eff * z * w, given)
