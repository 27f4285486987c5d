# Gain design, second-order response analysis and gain limits of chapter 7 (numpy only, no Drake).
"""Pure functions for the arithmetic of chapter 7 that a student would otherwise do by hand.

Everything here is plain numpy, so it can be used at design time (choosing gains before a
Drake diagram is built) and in tests. Equation numbers refer to Khatib's CS223A chapter 7,
"Manipulator Control" (``reference/chapter7-equations.md``).

- Unit-mass gain design: k'p = omega^2, k'v = 2 zeta omega (7.27, 7.28), scaled to a mass or an
  effective inertia: kp = m k'p, kv = m k'v (7.25, 7.26); through a gear reduction with the
  effective link-side inertia I_L + eta^2 I_m (7.46-7.52).
- Back from gains to the closed-loop frequency and damping ratio (7.23, 7.24).
- The free response of m x'' + b x' + k x = 0 (7.4-7.14) in closed form, for all four kinds.
- Steady-state errors under a constant disturbance, with PD (7.40, 7.41) and PID (7.43-7.45),
  and the PID characteristic polynomial with its Routh-Hurwitz stability test.
- The rules of thumb of section 7.4.1 limiting the closed-loop frequency omega, with
  omega_delay = 1 / delay and omega_sampling = 1 / T (see ``max_admissible_omega``).

Conventions: frequencies are in rad/s; masses, inertias, damping coefficients and gains are in
consistent SI units. Functions taking per-joint values broadcast numpy arrays; they return Python
floats when every argument is a scalar and numpy arrays otherwise. Every argument is checked: a
value outside its domain (a non-positive mass or frequency, a negative damping ratio or gain, NaN,
inf) raises a ``ValueError`` whose message names the argument and the expected value, e.g.
``omega must be positive and finite, got -1.0``; a value that is not a real number raises
``TypeError``.
"""

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "CRITICAL_DAMPING_RTOL",
    "unit_mass_gains",
    "scale_gains",
    "physical_gains",
    "effective_inertia",
    "effective_damping",
    "motor_side_inertia",
    "motor_side_damping",
    "geared_gains",
    "pd_closed_loop",
    "SecondOrderResponse",
    "analyze_second_order",
    "disturbance_steady_state_error",
    "pid_steady_state_error",
    "pid_characteristic_roots",
    "pid_is_stable",
    "GainLimit",
    "GainLimitError",
    "GainLimitWarning",
    "max_admissible_omega",
    "check_gain_limits",
]

#: Relative tolerance on |zeta - 1| under which a system is classified as critically damped.
CRITICAL_DAMPING_RTOL = 1e-12

_EXPECTED = {
    "positive": "positive and finite",
    "nonnegative": "non-negative and finite",
    "finite": "finite",
}


# ----------------------------------------------------------------------------------------------
# Argument checking
# ----------------------------------------------------------------------------------------------
def _check(name: str, value, domain: str = "positive", *, scalar: bool = False) -> np.ndarray:
    """Return ``value`` as a float array after checking it lies in ``domain``.

    Args:
        name: The argument's name, used in the error message.
        value: A real scalar or array-like.
        domain: ``"positive"`` (> 0), ``"nonnegative"`` (>= 0) or ``"finite"``; all exclude NaN
            and inf.
        scalar: If True, only a scalar (0-d) value is accepted.

    Returns:
        ``np.asarray(value, dtype=float)`` (0-d for a scalar).

    Raises:
        TypeError: If ``value`` is not a real number (or array of real numbers), e.g. a string,
            a bool, None or a complex number.
        ValueError: If ``value`` is outside ``domain``, or is an array where a scalar is expected.
    """
    expected = _EXPECTED[domain]
    raw = np.asarray(value)
    if raw.dtype.kind not in "iuf":
        raise TypeError(f"{name} must be a real number or an array of real numbers, got {value!r}")
    arr = raw.astype(float)
    if scalar and arr.ndim != 0:
        raise ValueError(f"{name} must be a scalar ({expected}), got an array of shape {arr.shape}")
    ok = np.isfinite(arr)
    if domain == "positive":
        ok &= arr > 0
    elif domain == "nonnegative":
        ok &= arr >= 0
    if not np.all(ok):
        if arr.ndim == 0:
            raise ValueError(f"{name} must be {expected}, got {float(arr)!r}")
        index = tuple(int(i) for i in np.argwhere(~ok)[0])
        where = index[0] if len(index) == 1 else index
        raise ValueError(f"{name} must be {expected}, got {float(arr[index])!r} at index {where}")
    return arr


def _broadcast(**arrays: np.ndarray) -> list[np.ndarray]:
    """Broadcast the arrays together; raise a ValueError naming them if their shapes do not."""
    try:
        return np.broadcast_arrays(*arrays.values())
    except ValueError:
        shapes = ", ".join(f"{n} {a.shape}" for n, a in arrays.items())
        raise ValueError(f"arguments must broadcast to a common shape, got shapes {shapes}") from None


def _out(x, *inputs):
    """Return ``x`` as a Python float if every input is a scalar, else as a numpy array."""
    if all(np.ndim(v) == 0 for v in inputs):
        return float(x)
    return np.asarray(x, dtype=float)


# ----------------------------------------------------------------------------------------------
# Gain design (7.23-7.28) and gear reduction (7.46-7.52)
# ----------------------------------------------------------------------------------------------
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
            or the shapes do not broadcast.
    """
    w = _check("omega", omega, "positive")
    z = _check("zeta", zeta, "nonnegative")
    w, z = _broadcast(omega=w, zeta=z)
    return _out(w**2, omega, zeta), _out(2.0 * z * w, omega, zeta)


def scale_gains(kp_prime: ArrayLike, kv_prime: ArrayLike, mass: ArrayLike):
    """Scale unit-mass gains to physical gains for a mass or inertia (7.25, 7.26).

    The unit-mass design is used on a system of mass m by f = m f', i.e.::

        kp = m k'p               (7.25 with 7.27)
        kv = m k'v               (7.26 with 7.28)

    ``mass`` may be a per-joint array, e.g. the diagonal inertias m11, m22 of the independent joint
    design (7.56, 7.57), or the effective inertia through a gear (``effective_inertia``, 7.51, 7.52).

    Args:
        kp_prime: Unit-mass stiffness gain k'p in 1/s^2, >= 0.
        kv_prime: Unit-mass damping gain k'v in 1/s, >= 0.
        mass: Mass (kg) or inertia (kg m^2), > 0.

    Returns:
        ``(kp, kv)``: floats if every argument is a scalar, else broadcast arrays.

    Raises:
        ValueError: If a gain is negative or not finite, ``mass`` is not positive and finite, or
            the shapes do not broadcast.
    """
    kp_ = _check("kp_prime", kp_prime, "nonnegative")
    kv_ = _check("kv_prime", kv_prime, "nonnegative")
    m = _check("mass", mass, "positive")
    kp_, kv_, m = _broadcast(kp_prime=kp_, kv_prime=kv_, mass=m)
    args = (kp_prime, kv_prime, mass)
    return _out(m * kp_, *args), _out(m * kv_, *args)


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
            not finite, or the shapes do not broadcast.
    """
    m = _check("mass", mass, "positive")
    w = _check("omega", omega, "positive")
    z = _check("zeta", zeta, "nonnegative")
    m, w, z = _broadcast(mass=m, omega=w, zeta=z)
    args = (mass, omega, zeta)
    return _out(m * w**2, *args), _out(2.0 * m * z * w, *args)


def effective_inertia(link_inertia: ArrayLike, motor_inertia: ArrayLike, gear_ratio: ArrayLike):
    """Inertia seen at the link through a gear reduction (7.50).

    With theta_L = theta_m / eta (7.46) and tau_L = eta tau_m (7.47)::

        I_eff = I_L + eta^2 I_m  (7.50)

    Args:
        link_inertia: Link inertia I_L about the joint axis, >= 0.
        motor_inertia: Motor rotor inertia I_m, >= 0.
        gear_ratio: Gear ratio eta = R / r (motor turns per link turn), > 0.

    Returns:
        The effective inertia: a float if every argument is a scalar, else a broadcast array.

    Raises:
        ValueError: If an inertia is negative or not finite, ``gear_ratio`` is not positive and
            finite, or the shapes do not broadcast.
    """
    il = _check("link_inertia", link_inertia, "nonnegative")
    im = _check("motor_inertia", motor_inertia, "nonnegative")
    eta = _check("gear_ratio", gear_ratio, "positive")
    _broadcast(link_inertia=il, motor_inertia=im, gear_ratio=eta)
    return _out(il + eta**2 * im, link_inertia, motor_inertia, gear_ratio)


def effective_damping(link_damping: ArrayLike, motor_damping: ArrayLike, gear_ratio: ArrayLike):
    """Viscous damping seen at the link through a gear reduction (7.50).

    ::

        b_eff = b_L + eta^2 b_m  (7.50)

    Args:
        link_damping: Link-side viscous damping b_L, >= 0.
        motor_damping: Motor viscous damping b_m, >= 0.
        gear_ratio: Gear ratio eta, > 0.

    Returns:
        The effective damping: a float if every argument is a scalar, else a broadcast array.

    Raises:
        ValueError: If a damping is negative or not finite, ``gear_ratio`` is not positive and
            finite, or the shapes do not broadcast.
    """
    bl = _check("link_damping", link_damping, "nonnegative")
    bm = _check("motor_damping", motor_damping, "nonnegative")
    eta = _check("gear_ratio", gear_ratio, "positive")
    _broadcast(link_damping=bl, motor_damping=bm, gear_ratio=eta)
    return _out(bl + eta**2 * bm, link_damping, motor_damping, gear_ratio)


def motor_side_inertia(link_inertia: ArrayLike, motor_inertia: ArrayLike, gear_ratio: ArrayLike):
    """Inertia seen at the motor through a gear reduction (7.49).

    ::

        I_motor_side = I_m + I_L / eta^2   (7.49)

    Args:
        link_inertia: Link inertia I_L, >= 0.
        motor_inertia: Motor rotor inertia I_m, >= 0.
        gear_ratio: Gear ratio eta, > 0.

    Returns:
        The motor-side inertia: a float if every argument is a scalar, else a broadcast array.

    Raises:
        ValueError: If an inertia is negative or not finite, ``gear_ratio`` is not positive and
            finite, or the shapes do not broadcast.
    """
    il = _check("link_inertia", link_inertia, "nonnegative")
    im = _check("motor_inertia", motor_inertia, "nonnegative")
    eta = _check("gear_ratio", gear_ratio, "positive")
    _broadcast(link_inertia=il, motor_inertia=im, gear_ratio=eta)
    return _out(im + il / eta**2, link_inertia, motor_inertia, gear_ratio)


def motor_side_damping(link_damping: ArrayLike, motor_damping: ArrayLike, gear_ratio: ArrayLike):
    """Viscous damping seen at the motor through a gear reduction (7.49).

    ::

        b_motor_side = b_m + b_L / eta^2   (7.49)

    Args:
        link_damping: Link-side viscous damping b_L, >= 0.
        motor_damping: Motor viscous damping b_m, >= 0.
        gear_ratio: Gear ratio eta, > 0.

    Returns:
        The motor-side damping: a float if every argument is a scalar, else a broadcast array.

    Raises:
        ValueError: If a damping is negative or not finite, ``gear_ratio`` is not positive and
            finite, or the shapes do not broadcast.
    """
    bl = _check("link_damping", link_damping, "nonnegative")
    bm = _check("motor_damping", motor_damping, "nonnegative")
    eta = _check("gear_ratio", gear_ratio, "positive")
    _broadcast(link_damping=bl, motor_damping=bm, gear_ratio=eta)
    return _out(bm + bl / eta**2, link_damping, motor_damping, gear_ratio)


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
        link_inertia: Link inertia I_L, >= 0.
        motor_inertia: Motor rotor inertia I_m, >= 0.
        gear_ratio: Gear ratio eta, > 0.
        omega: Desired closed-loop frequency in rad/s, > 0.
        zeta: Desired damping ratio, >= 0 (default 1.0).

    Returns:
        ``(kp, kv)``: floats if every argument is a scalar, else broadcast arrays.

    Raises:
        ValueError: If an argument is outside its domain, the effective inertia is zero (both
            inertias zero), or the shapes do not broadcast.
    """
    i_eff = np.asarray(effective_inertia(link_inertia, motor_inertia, gear_ratio))
    if not np.all(i_eff > 0):
        raise ValueError(
            "the effective inertia I_L + eta^2 I_m must be positive, got 0.0 "
            "(link_inertia and motor_inertia are both zero)"
        )
    w = _check("omega", omega, "positive")
    z = _check("zeta", zeta, "nonnegative")
    i_eff, w, z = _broadcast(effective_inertia=i_eff, omega=w, zeta=z)
    args = (link_inertia, motor_inertia, gear_ratio, omega, zeta)
    return _out(i_eff * w**2, *args), _out(2.0 * i_eff * z * w, *args)


def pd_closed_loop(mass: ArrayLike, kp: ArrayLike, kv: ArrayLike):
    """Closed-loop natural frequency and damping ratio of a mass under PD control (7.23, 7.24).

    m x'' + kv x' + kp x = kp x_d (7.21) has::

        omega = sqrt(kp / m)                 (7.23)
        zeta  = kv / (2 sqrt(kp m))          (7.24)

    Args:
        mass: Mass or inertia, > 0.
        kp: Proportional (stiffness) gain, > 0 (with kp = 0 there is no closed-loop frequency).
        kv: Derivative (damping) gain, >= 0.

    Returns:
        ``(omega, zeta)``: floats if every argument is a scalar, else broadcast arrays.

    Raises:
        ValueError: If ``mass`` or ``kp`` is not positive and finite, ``kv`` is negative or not
            finite, or the shapes do not broadcast.
    """
    m = _check("mass", mass, "positive")
    kp_ = _check("kp", kp, "positive")
    kv_ = _check("kv", kv, "nonnegative")
    m, kp_, kv_ = _broadcast(mass=m, kp=kp_, kv=kv_)
    args = (mass, kp, kv)
    return _out(np.sqrt(kp_ / m), *args), _out(kv_ / (2.0 * np.sqrt(kp_ * m)), *args)


# ----------------------------------------------------------------------------------------------
# Second-order free response (7.4-7.14)
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SecondOrderResponse:
    """Characteristics of m x'' + b x' + k x = 0 (7.9) and its closed-form free response.

    Build it with ``analyze_second_order(m, b, k)``.

    Attributes:
        omega_n: Natural frequency sqrt(k / m) in rad/s (7.5).
        zeta: Damping ratio b / (2 sqrt(k m)) (7.12).
        omega_d: Damped natural frequency omega_n sqrt(1 - zeta^2) in rad/s (after 7.14), or
            ``None`` when the system does not oscillate (critically damped or overdamped). For the
            undamped system it equals ``omega_n``.
        period: Period of the oscillations 2 pi / omega_d in s, or ``None`` when ``omega_d`` is
            ``None``.
        kind: ``"undamped"`` (zeta == 0, b == 0), ``"oscillatory"`` (0 < zeta < 1),
            ``"critically damped"`` (|zeta - 1| <= 1e-12, see ``CRITICAL_DAMPING_RTOL``) or
            ``"overdamped"`` (zeta > 1).
        poles: The two roots of m s^2 + b s + k as a read-only complex array: for a complex pair
            ``[-zeta omega_n + i omega_d, -zeta omega_n - i omega_d]``; for the critically damped
            system ``[-omega_n, -omega_n]``; for the overdamped system the slow pole first,
            ``[-omega_n / (zeta + sqrt(zeta^2 - 1)), -omega_n (zeta + sqrt(zeta^2 - 1))]``.
            Not part of equality comparisons.
    """

    omega_n: float
    zeta: float
    omega_d: float | None
    period: float | None
    kind: str
    poles: np.ndarray = field(compare=False, repr=True)

    def amplitude_phase(self, x0: float, v0: float, x_eq: float = 0.0) -> tuple[float, float]:
        """The constants c and phi of (7.7) and (7.14) for given initial conditions.

        ``x(t) - x_eq = c exp(-zeta omega_n t) cos(omega_d t + phi)`` with x(0) = x0, x'(0) = v0,
        so ``c cos(phi) = x0 - x_eq`` and ``-c omega_d sin(phi) = v0 + zeta omega_n (x0 - x_eq)``.

        Args:
            x0: Initial position.
            v0: Initial velocity.
            x_eq: Equilibrium (rest) position, e.g. x_d under PD control (7.21).

        Returns:
            ``(c, phi)`` with c >= 0 and phi in (-pi, pi].

        Raises:
            ValueError: If the system does not oscillate (critically damped or overdamped), or an
                argument is not finite.
        """
        if self.omega_d is None:
            raise ValueError(
                f"amplitude_phase needs an oscillating system (zeta < 1), got a {self.kind} "
                f"system with zeta = {self.zeta!r}"
            )
        y0 = _check("x0", x0, "finite", scalar=True) - _check("x_eq", x_eq, "finite", scalar=True)
        c, phi = self._c_phi(y0, _check("v0", v0, "finite", scalar=True))
        return float(c), float(phi)

    def _c_phi(self, y0, v0):
        """c, phi of (7.7)/(7.14): c cos(phi) = y0, -c sin(phi) = (v0 + sigma y0) / omega_d."""
        a = y0
        b = (v0 + self.zeta * self.omega_n * y0) / self.omega_d
        return np.hypot(a, b), np.arctan2(-b, a)

    def _terms(self, t, x0, v0, x_eq):
        tt = _check("t", t, "finite")
        x0_ = _check("x0", x0, "finite")
        v0_ = _check("v0", v0, "finite")
        xe = _check("x_eq", x_eq, "finite")
        tt, x0_, v0_, xe = _broadcast(t=tt, x0=x0_, v0=v0_, x_eq=xe)
        return tt, x0_ - xe, v0_, xe

    def response(self, t: ArrayLike, x0: ArrayLike, v0: ArrayLike, x_eq: ArrayLike = 0.0):
        """Closed-form position x(t) of m x'' + b x' + k (x - x_eq) = 0 from x(0) = x0, x'(0) = v0.

        With y = x - x_eq, y0 = x0 - x_eq, sigma = zeta omega_n:

        - undamped (7.7): ``y = c cos(omega_n t + phi)``;
        - oscillatory (7.14): ``y = c exp(-sigma t) cos(omega_d t + phi)``, with c and phi from
          ``amplitude_phase``;
        - critically damped: ``y = (A + B t) exp(-omega_n t)``, A = y0, B = v0 + omega_n y0;
        - overdamped: ``y = C1 exp(s1 t) + C2 exp(s2 t)`` with the real poles s1, s2,
          C1 = (v0 - s2 y0) / (s1 - s2), C2 = (s1 y0 - v0) / (s1 - s2); evaluated in the
          equivalent form ``exp(s1 t) [y0 (1 + E) / 2 + (v0 + sigma y0) (1 - E) / (2 mu)]``,
          E = exp(-2 mu t), mu = omega_n sqrt(zeta^2 - 1), which stays accurate near zeta = 1.

        Args:
            t: Time(s) in s, finite (the closed form also holds for t < 0).
            x0: Initial position x(0).
            v0: Initial velocity x'(0).
            x_eq: Equilibrium position (default 0.0), e.g. the goal x_d of a PD loop (7.21).

        Returns:
            x(t): a float if every argument is a scalar, else a broadcast array.

        Raises:
            ValueError: If an argument is not finite or the shapes do not broadcast.
        """
        tt, y0, v0_, xe = self._terms(t, x0, v0, x_eq)
        wn, sigma = self.omega_n, self.zeta * self.omega_n
        if self.omega_d is not None:  # undamped (7.7) or oscillatory (7.14)
            wd = self.omega_d
            c, phi = self._c_phi(y0, v0_)
            y = c * np.exp(-sigma * tt) * np.cos(wd * tt + phi)
        elif self.kind == "critically damped":
            y = (y0 + (v0_ + wn * y0) * tt) * np.exp(-wn * tt)
        else:  # overdamped
            mu = wn * math.sqrt(self.zeta**2 - 1.0)
            s1 = self.poles[0].real
            one_minus_e = -np.expm1(-2.0 * mu * tt)  # 1 - E, accurate for small mu t
            y = np.exp(s1 * tt) * (
                y0 * (1.0 - one_minus_e / 2.0) + (v0_ + sigma * y0) * one_minus_e / (2.0 * mu)
            )
        return _out(y + xe, t, x0, v0, x_eq)

    def velocity(self, t: ArrayLike, x0: ArrayLike, v0: ArrayLike, x_eq: ArrayLike = 0.0):
        """Closed-form velocity x'(t), the time derivative of ``response``.

        With y0 = x0 - x_eq, sigma = zeta omega_n:

        - undamped / oscillatory: ``x' = -c exp(-sigma t) [sigma cos(omega_d t + phi)
          + omega_d sin(omega_d t + phi)]``;
        - critically damped: ``x' = (B - omega_n (A + B t)) exp(-omega_n t)``;
        - overdamped: ``x' = C1 s1 exp(s1 t) + C2 s2 exp(s2 t)``, evaluated as
          ``exp(s1 t) [v0 (1 + E) / 2 - (sigma v0 + omega_n^2 y0) (1 - E) / (2 mu)]``.

        Args:
            t: Time(s) in s, finite.
            x0: Initial position x(0).
            v0: Initial velocity x'(0).
            x_eq: Equilibrium position (default 0.0).

        Returns:
            x'(t): a float if every argument is a scalar, else a broadcast array.

        Raises:
            ValueError: If an argument is not finite or the shapes do not broadcast.
        """
        tt, y0, v0_, _ = self._terms(t, x0, v0, x_eq)
        wn, sigma = self.omega_n, self.zeta * self.omega_n
        if self.omega_d is not None:
            wd = self.omega_d
            c, phi = self._c_phi(y0, v0_)
            theta = wd * tt + phi
            v = -c * np.exp(-sigma * tt) * (sigma * np.cos(theta) + wd * np.sin(theta))
        elif self.kind == "critically damped":
            b = v0_ + wn * y0
            v = (b - wn * (y0 + b * tt)) * np.exp(-wn * tt)
        else:
            mu = wn * math.sqrt(self.zeta**2 - 1.0)
            s1 = self.poles[0].real
            one_minus_e = -np.expm1(-2.0 * mu * tt)
            v = np.exp(s1 * tt) * (
                v0_ * (1.0 - one_minus_e / 2.0) - (sigma * v0_ + wn**2 * y0) * one_minus_e / (2.0 * mu)
            )
        return _out(v, t, x0, v0, x_eq)


def analyze_second_order(m: float, b: float, k: float) -> SecondOrderResponse:
    """Natural frequency, damping ratio, kind and poles of m x'' + b x' + k x = 0 (7.4-7.14).

    ::

        omega_n = sqrt(k / m)                         (7.5)
        zeta    = b / (2 sqrt(k m))                   (7.12)
        omega_d = omega_n sqrt(1 - zeta^2)            (after 7.14; None if zeta >= 1)
        period  = 2 pi / omega_d                      (None if zeta >= 1)
        poles   = -zeta omega_n +- omega_n sqrt(zeta^2 - 1)

    The text's example m = 2, b = 4.8, k = 8 gives omega_n = 2, zeta = 0.6, omega_d = 1.6.

    Args:
        m: Mass, > 0.
        b: Viscous damping coefficient, >= 0 (0 is the conservative system 7.4).
        k: Stiffness, > 0: without a restoring force there is no natural frequency.

    Returns:
        A ``SecondOrderResponse``; its ``response`` and ``velocity`` methods give the free motion
        from initial conditions.

    Raises:
        ValueError: If ``m`` or ``k`` is not positive and finite, or ``b`` is negative or not
            finite, or an argument is not a scalar.
    """
    m_ = float(_check("m", m, "positive", scalar=True))
    b_ = float(_check("b", b, "nonnegative", scalar=True))
    if np.ndim(k) == 0 and np.asarray(k).dtype.kind in "iuf" and k == 0:
        raise ValueError(
            "k must be positive and finite, got 0.0: without a restoring force there is no "
            "natural frequency or damping ratio"
        )
    k_ = float(_check("k", k, "positive", scalar=True))
    omega_n = math.sqrt(k_ / m_)
    zeta = b_ / (2.0 * math.sqrt(k_ * m_))
    sigma = zeta * omega_n
    if zeta == 0.0:
        kind = "undamped"
    elif abs(zeta - 1.0) <= CRITICAL_DAMPING_RTOL:
        kind = "critically damped"
    elif zeta < 1.0:
        kind = "oscillatory"
    else:
        kind = "overdamped"
    if kind in ("undamped", "oscillatory"):
        omega_d = omega_n * math.sqrt(1.0 - zeta**2)
        period = 2.0 * math.pi / omega_d
        poles = np.array([complex(-sigma, omega_d), complex(-sigma, -omega_d)])
    elif kind == "critically damped":
        omega_d = period = None
        poles = np.array([complex(-omega_n), complex(-omega_n)])
    else:
        omega_d = period = None
        root = math.sqrt(zeta**2 - 1.0)
        poles = np.array([complex(-omega_n / (zeta + root)), complex(-omega_n * (zeta + root))])
    poles.setflags(write=False)
    return SecondOrderResponse(
        omega_n=omega_n, zeta=zeta, omega_d=omega_d, period=period, kind=kind, poles=poles
    )


# ----------------------------------------------------------------------------------------------
# Disturbance rejection (7.38-7.45)
# ----------------------------------------------------------------------------------------------
def disturbance_steady_state_error(
    f_dist: ArrayLike,
    kp: ArrayLike | None = None,
    *,
    mass: ArrayLike | None = None,
    kp_prime: ArrayLike | None = None,
):
    """Steady-state error of a PD loop under a constant disturbance force (7.40, 7.41).

    At rest (all derivatives zero) the closed loop e'' + k'v e' + k'p e = f_dist / m (7.39) gives::

        e = x - x_d = f_dist / (m k'p) = f_dist / kp     (7.40, 7.41)

    so the arm comes to rest at x = x_d + f_dist / kp (Fig 7.14). Give either ``kp`` or both
    ``mass`` and ``kp_prime``.

    Args:
        f_dist: Constant disturbance force (or torque) at the plant input, finite, any sign.
        kp: Physical proportional gain, > 0.
        mass: Mass or inertia, > 0 (keyword only, with ``kp_prime``).
        kp_prime: Unit-mass proportional gain, > 0 (keyword only, with ``mass``).

    Returns:
        The steady-state error e = x - x_d: a float if every argument is a scalar, else an array.

    Raises:
        ValueError: If not exactly one of ``kp`` or (``mass`` and ``kp_prime``) is given, or an
            argument is outside its domain.
    """
    f = _check("f_dist", f_dist, "finite")
    if kp is not None and mass is None and kp_prime is None:
        k = _check("kp", kp, "positive")
        f, k = _broadcast(f_dist=f, kp=k)
        return _out(f / k, f_dist, kp)
    if kp is None and mass is not None and kp_prime is not None:
        m = _check("mass", mass, "positive")
        k = _check("kp_prime", kp_prime, "positive")
        _broadcast(f_dist=f, mass=m, kp_prime=k)
        return _out(f / (m * k), f_dist, mass, kp_prime)
    given = [n for n, v in (("kp", kp), ("mass", mass), ("kp_prime", kp_prime)) if v is not None]
    raise ValueError(
        "give exactly one of kp, or mass together with kp_prime; got "
        + (", ".join(given) if given else "none of them")
    )


def pid_steady_state_error(f_dist: ArrayLike, kp: ArrayLike, ki: ArrayLike):
    """Steady-state error under a constant disturbance with PID control (7.43-7.45).

    Differentiating (7.44) removes the constant disturbance: e''' + k'v e'' + k'p e' + k'i e = 0
    (7.45), so if that closed loop is stable and ki > 0 the error goes to zero. With ki = 0 the
    controller is PD and the error is f_dist / kp (7.41)::

        e_ss = 0                if ki > 0   (7.45)
        e_ss = f_dist / kp      if ki == 0  (7.41)

    This assumes the closed loop is stable; check it with ``pid_is_stable``.

    Args:
        f_dist: Constant disturbance force, finite, any sign.
        kp: Proportional gain, > 0.
        ki: Integral gain, >= 0.

    Returns:
        The steady-state error: a float if every argument is a scalar, else a broadcast array.

    Raises:
        ValueError: If ``f_dist`` is not finite, ``kp`` is not positive and finite, ``ki`` is
            negative or not finite, or the shapes do not broadcast.
    """
    f = _check("f_dist", f_dist, "finite")
    k = _check("kp", kp, "positive")
    i = _check("ki", ki, "nonnegative")
    _broadcast(f_dist=f, kp=k, ki=i)
    return _out(np.where(i > 0, 0.0, f / k), f_dist, kp, ki)


def _pid_coefficients(kp_prime, kv_prime, ki_prime) -> tuple[float, float, float]:
    return (
        float(_check("kp_prime", kp_prime, "nonnegative", scalar=True)),
        float(_check("kv_prime", kv_prime, "nonnegative", scalar=True)),
        float(_check("ki_prime", ki_prime, "nonnegative", scalar=True)),
    )


def pid_characteristic_roots(kp_prime: float, kv_prime: float, ki_prime: float) -> np.ndarray:
    """Roots of the PID closed-loop characteristic polynomial (7.45).

    e''' + k'v e'' + k'p e' + k'i e = 0 (7.45) has the characteristic polynomial::

        s^3 + k'v s^2 + k'p s + k'i

    Args:
        kp_prime: Unit-mass proportional gain k'p, >= 0.
        kv_prime: Unit-mass derivative gain k'v, >= 0.
        ki_prime: Unit-mass integral gain k'i, >= 0.

    Returns:
        The three roots as a complex array, sorted by real part then imaginary part.

    Raises:
        ValueError: If a gain is negative, not finite, or not a scalar.
    """
    kp_, kv_, ki_ = _pid_coefficients(kp_prime, kv_prime, ki_prime)
    roots = np.roots([1.0, kv_, kp_, ki_]).astype(complex)
    roots = np.concatenate([roots, np.zeros(3 - roots.size, dtype=complex)])  # np.roots drops zero roots
    return np.sort_complex(roots)


def pid_is_stable(kp_prime: float, kv_prime: float, ki_prime: float) -> bool:
    """Routh-Hurwitz test for the PID closed loop s^3 + k'v s^2 + k'p s + k'i (7.45).

    A monic cubic s^3 + a2 s^2 + a1 s + a0 has all roots in the open left half-plane if and only
    if::

        a2 > 0, a1 > 0, a0 > 0  and  a2 a1 > a0,   i.e.  k'v k'p > k'i with all gains positive.

    ki_prime = 0 leaves a root at s = 0 and so returns False (the PD loop itself is stable for
    k'p, k'v > 0; see ``analyze_second_order``). On the boundary k'v k'p = k'i the loop has a pair
    of imaginary roots and the result is False.

    Args:
        kp_prime: Unit-mass proportional gain k'p, >= 0.
        kv_prime: Unit-mass derivative gain k'v, >= 0.
        ki_prime: Unit-mass integral gain k'i, >= 0.

    Returns:
        True if the closed loop is asymptotically stable.

    Raises:
        ValueError: If a gain is negative, not finite, or not a scalar.
    """
    kp_, kv_, ki_ = _pid_coefficients(kp_prime, kv_prime, ki_prime)
    return bool(kp_ > 0 and kv_ > 0 and ki_ > 0 and kv_ * kp_ > ki_)


# ----------------------------------------------------------------------------------------------
# Gain limits (7.4.1)
# ----------------------------------------------------------------------------------------------
class GainLimitError(ValueError):
    """A closed-loop frequency omega exceeds one of the limits of section 7.4.1."""


class GainLimitWarning(UserWarning):
    """Warning form of ``GainLimitError``, issued by ``check_gain_limits(..., mode="warn")``."""


@dataclass(frozen=True)
class GainLimit:
    """One rule of thumb of section 7.4.1 evaluated for a closed-loop frequency omega.

    Attributes:
        name: The argument the limit comes from: ``"resonant_frequency"``, ``"delay"`` or
            ``"sampling_period"``.
        label: The limit as written in messages: ``"omega_resonant/2"``, ``"omega_delay/3"`` or
            ``"omega_sampling/5"``.
        value: The argument's value (rad/s for the resonant frequency, s for the others).
        frequency: The limiting frequency, compared with omega in rad/s: omega_resonant (rad/s),
            omega_delay = 1 / delay (1/s), or omega_sampling = 1 / sampling_period, the sampling
            rate in samples per second (not 2 pi / sampling_period; see ``max_admissible_omega``).
        divisor: 2, 3 or 5.
        omega_max: ``frequency / divisor``, the largest omega this rule admits.
        satisfied: ``omega <= omega_max``.
    """

    name: str
    label: str
    value: float
    frequency: float
    divisor: int
    omega_max: float
    satisfied: bool


def _limits(resonant_frequency, delay, sampling_period) -> list[tuple[str, str, float, str, float, int]]:
    rows = []
    if resonant_frequency is not None:
        w = float(_check("resonant_frequency", resonant_frequency, "positive", scalar=True))
        rows.append(("resonant_frequency", "omega_resonant/2", w, "rad/s", w, 2))
    if delay is not None:
        d = float(_check("delay", delay, "positive", scalar=True))
        rows.append(("delay", "omega_delay/3", d, "s", 1.0 / d, 3))
    if sampling_period is not None:
        ts = float(_check("sampling_period", sampling_period, "positive", scalar=True))
        rows.append(("sampling_period", "omega_sampling/5", ts, "s", 1.0 / ts, 5))
    if not rows:
        raise ValueError("give at least one of resonant_frequency, delay or sampling_period")
    return rows


def max_admissible_omega(
    *,
    resonant_frequency: float | None = None,
    delay: float | None = None,
    sampling_period: float | None = None,
) -> tuple[float, str]:
    """Largest closed-loop frequency allowed by the rules of thumb of section 7.4.1.

    The chapter's rules (typical choices, not hard bounds)::

        omega < omega_resonant / 2    first unmodeled structural resonance
        omega < omega_delay / 3       largest time delay in actuation or sensing
        omega < omega_sampling / 5    controller sampling rate

    The chapter does not define omega_delay and omega_sampling precisely; this module uses, each
    compared with omega in rad/s:

    - omega_resonant = ``resonant_frequency``, given in rad/s (multiply a frequency in Hz by 2 pi);
    - omega_delay = 1 / ``delay``, the corner frequency of a delay of ``delay`` seconds (the
      frequency whose time constant is the delay);
    - omega_sampling = 1 / ``sampling_period``, the sampling rate itself in samples per second,
      "the frequency associated with the sampling rate" of the text, read like omega_delay: the
      rule admits omega T <= 1/5.

    Why 1 / T and not 2 pi / T: with a zero-order hold on the command, the unit-mass PD loop
    x'' = -k'v x' - k'p (x - x_d) sampled every T seconds maps (e, e') from one sample to the next
    by A = [[1 - k'p T^2/2, T - k'v T^2/2], [-k'p T, 1 - k'v T]], which is stable if and only if
    k'v T < 2 and k'v > k'p T / 2 (Jury), i.e. omega T < min(1 / zeta, 4 zeta). With zeta = 1 the
    loop is unstable from omega T = 1 (an eigenvalue at z = -1). Reading omega_sampling as
    2 pi / T would admit omega T up to 2 pi / 5 = 1.26, past that boundary (it is 0.80 of the
    bound), and the response strays by more than 10 % of a step from the design (7.22) from
    omega T = 0.47 (0.37 of that bound) on. With 1 / T the rule admits omega T <= 0.2, a factor
    5 below the stability boundary: at the bound the zeta = 1 loop has its sample-to-sample poles
    at |z| = 0.854 and its step response within 4 % of the step of the design (7.22). The rules stay
    rules of thumb for a damping ratio near 1: the boundary min(1 / zeta, 4 zeta) falls to
    omega T = 0.4 at zeta = 0.1 or 2.5, and to the bound itself at zeta = 0.05 or 5.

    Args:
        resonant_frequency: Lowest unmodeled resonant frequency in rad/s, > 0.
        delay: Largest time delay in actuation or sensing in s, > 0.
        sampling_period: Controller sampling period in s, > 0.

    Returns:
        ``(omega_max, limiting_name)``: the smallest of the given limits in rad/s, and the name of
        the argument that sets it (``"resonant_frequency"``, ``"delay"`` or ``"sampling_period"``;
        on a tie the first in that order).

    Raises:
        ValueError: If no limit is given, or a given one is not positive, finite and scalar.
    """
    rows = _limits(resonant_frequency, delay, sampling_period)
    name, _, _, _, freq, div = min(rows, key=lambda r: r[4] / r[5])
    return freq / div, name


def check_gain_limits(
    omega: ArrayLike,
    *,
    resonant_frequency: float | None = None,
    delay: float | None = None,
    sampling_period: float | None = None,
    mode: str = "raise",
) -> list[GainLimit]:
    """Check a closed-loop frequency against the limits of section 7.4.1.

    See ``max_admissible_omega`` for the rules and for how omega_resonant, omega_delay and
    omega_sampling are defined. A limit is violated when omega > omega_max; omega equal to the
    bound is accepted, so ``max_admissible_omega(...)[0]`` passes. For a per-joint array of
    frequencies the largest one is checked.

    Args:
        omega: Closed-loop natural frequency in rad/s, > 0 (scalar or per joint).
        resonant_frequency: Lowest unmodeled resonant frequency in rad/s, > 0.
        delay: Largest time delay in s, > 0.
        sampling_period: Controller sampling period in s, > 0.
        mode: ``"raise"`` (default) raises ``GainLimitError`` on a violation; ``"warn"`` issues a
            ``GainLimitWarning`` and returns.

    Returns:
        One ``GainLimit`` per given limit, in the order resonant_frequency, delay,
        sampling_period, each with its ``omega_max`` and whether it is ``satisfied``.

    Raises:
        GainLimitError: In mode ``"raise"``, if omega exceeds a limit. The message names every
            violated limit, e.g. ``omega = 8 rad/s exceeds omega_sampling/5 = 5 rad/s
            (sampling_period = 0.04 s)``, and the largest admissible omega.
        ValueError: If ``omega`` or a limit is outside its domain, no limit is given, or ``mode``
            is not ``"raise"`` or ``"warn"``.
    """
    if mode not in ("raise", "warn"):
        raise ValueError(f"mode must be 'raise' or 'warn', got {mode!r}")
    w_arr = _check("omega", omega, "positive")
    rows = _limits(resonant_frequency, delay, sampling_period)
    w = float(np.max(w_arr)) if w_arr.size else 0.0
    what = "omega" if w_arr.ndim == 0 else "max(omega)"
    limits = [
        GainLimit(name=n, label=lab, value=v, frequency=f, divisor=d, omega_max=f / d, satisfied=w <= f / d)
        for n, lab, v, _, f, d in rows
    ]
    violated = []
    for lim, (_, _, _, unit, _, _) in zip(limits, rows):
        if not lim.satisfied:
            digits = 3  # enough significant digits that omega and the bound print differently
            while digits < 17 and f"{w:.{digits}g}" == f"{lim.omega_max:.{digits}g}":
                digits += 1
            violated.append(
                f"{what} = {w:.{digits}g} rad/s exceeds {lim.label} = {lim.omega_max:.{digits}g} rad/s "
                f"({lim.name} = {lim.value:.3g} {unit})"
            )
    if violated:
        best = min(limits, key=lambda lim: lim.omega_max)
        message = "; ".join(violated) + (
            f"; the largest admissible omega is {best.omega_max:.3g} rad/s (set by {best.name})"
        )
        if mode == "raise":
            raise GainLimitError(message)
        warnings.warn(message, GainLimitWarning, stacklevel=2)
    return limits
