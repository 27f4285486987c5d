# Second-order responses of chapter 7: the closed loop of a PD-controlled mass, the free response, disturbances and PID.
"""Second-order responses (7.4-7.14, 7.21-7.24) and disturbance rejection (7.36-7.45), plain numpy.

- Back from gains to the closed-loop frequency and damping ratio (7.23, 7.24): ``pd_closed_loop``.
- The free response of m x'' + b x' + k x = 0 (7.4-7.14) in closed form, for all four kinds:
  ``analyze_second_order`` and its ``SecondOrderResponse``.
- Steady-state errors under a constant disturbance, with PD (7.40, 7.41) and PID (7.43-7.45),
  and the PID characteristic polynomial with its Routh-Hurwitz stability test.

Units, broadcasting and argument checks are as in :mod:`drake_manip.design.gains`.

Example::

    r = analyze_second_order(m=2.0, b=4.8, k=8.0)    # omega_n = 2, zeta = 0.6, omega_d = 1.6
    x = r.response(t=1.0, x0=1.0, v0=0.0)
"""

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from .._checks import (check_array, check_broadcast, check_nonnegative, check_number, check_positive,
                      check_result, overflow_checked)

__all__ = [
    "SecondOrderResponse",
    "analyze_second_order",
    "disturbance_steady_state_error",
    "pid_characteristic_roots",
    "pid_is_stable",
    "pole_tolerance",
]

#: Relative tolerance on |zeta - 1| under which a system is classified as critically damped.
CRITICAL_DAMPING_RTOL = 1e-12


@overflow_checked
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
    m = check_array("mass", mass, "positive", unit="kg or kg m^2")
    kp_ = check_array("kp", kp, "positive", unit="N/m or N m/rad")
    kv_ = check_array("kv", kv, "nonnegative", unit="N s/m or N m s/rad")
    m, kp_, kv_ = check_broadcast(mass=m, kp=kp_, kv=kv_)
    given = {"mass": mass, "kp": kp, "kv": kv}
    return (check_result("omega", np.sqrt(kp_ / m), given),
            check_result("zeta", kv_ / (2.0 * np.sqrt(kp_ * m)), given))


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
        y0 = check_number("x0", x0, "finite") - check_number("x_eq", x_eq, "finite")
        c, phi = self._c_phi(y0, check_number("v0", v0, "finite"))
        return float(c), float(phi)

    def _c_phi(self, y0, v0):
        """c, phi of (7.7)/(7.14): c cos(phi) = y0, -c sin(phi) = (v0 + sigma y0) / omega_d."""
        a = y0
        b = (v0 + self.zeta * self.omega_n * y0) / self.omega_d
        return np.hypot(a, b), np.arctan2(-b, a)

    def _terms(self, t, x0, v0, x_eq):
        tt = check_array("t", t, "finite", unit="s")
        x0_ = check_array("x0", x0, "finite")
        v0_ = check_array("v0", v0, "finite")
        xe = check_array("x_eq", x_eq, "finite")
        tt, x0_, v0_, xe = check_broadcast(t=tt, x0=x0_, v0=v0_, x_eq=xe)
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
            mu = wn * _sqrt_zeta2_minus_1(self.zeta)
            s1 = self.poles[0].real
            one_minus_e = -np.expm1(-2.0 * mu * tt)  # 1 - E, accurate for small mu t
            y = np.exp(s1 * tt) * (
                y0 * (1.0 - one_minus_e / 2.0) + (v0_ + sigma * y0) * one_minus_e / (2.0 * mu)
            )
        return check_result("x", y + xe, {"t": t, "x0": x0, "v0": v0, "x_eq": x_eq})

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
            mu = wn * _sqrt_zeta2_minus_1(self.zeta)
            s1 = self.poles[0].real
            one_minus_e = -np.expm1(-2.0 * mu * tt)
            v = np.exp(s1 * tt) * (
                v0_ * (1.0 - one_minus_e / 2.0) - (sigma * v0_ + wn**2 * y0) * one_minus_e / (2.0 * mu)
            )
        return check_result("v", v, {"t": t, "x0": x0, "v0": v0, "x_eq": x_eq})


def _sqrt_zeta2_minus_1(zeta: float) -> float:
    """sqrt(zeta^2 - 1) for zeta >= 1, without overflowing zeta^2 for a very large zeta."""
    return math.sqrt(zeta**2 - 1.0) if zeta < 1e150 else zeta


def _sqrt_of(a: float, b: float, *, divide: bool) -> float:
    """sqrt(a / b) or sqrt(a b), taken apart as sqrt(a) / sqrt(b) or sqrt(a) sqrt(b) only when the
    quotient or product itself would leave the normal floating-point range."""
    value = a / b if divide else a * b
    if 1e-300 < value < 1e300:
        return math.sqrt(value)
    return math.sqrt(a) / math.sqrt(b) if divide else math.sqrt(a) * math.sqrt(b)


def _positive_result(name: str, value: float, inputs: dict) -> float:
    """``value`` after checking it is finite and has not underflowed to 0 (see ``check_result``)."""
    value = check_result(name, value, inputs)
    if value <= 0.0:
        given = ", ".join(f"{k} = {v!r}" for k, v in inputs.items())
        raise ValueError(f"{name} must be positive, got {value!r} from {given} (the arguments underflow)")
    return value


@overflow_checked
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
            finite, or an argument is not a scalar, or a result (omega_n, zeta, omega_d, the
            period or a pole) overflows or underflows to 0.
    """
    m_ = check_number("m", m, "positive", unit="kg")
    b_ = check_number("b", b, "nonnegative", unit="N s/m")
    if np.ndim(k) == 0 and np.asarray(k).dtype.kind in "iuf" and k == 0:
        raise ValueError(
            "k must be positive (N/m), got 0.0: without a restoring force there is no "
            "natural frequency or damping ratio"
        )
    k_ = check_number("k", k, "positive", unit="N/m")
    given = {"m": m, "b": b, "k": k}
    omega_n = _positive_result("omega_n", _sqrt_of(k_, m_, divide=True), given)
    zeta = check_result("zeta", b_ / (2.0 * _sqrt_of(k_, m_, divide=False)), given)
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
        omega_d = _positive_result("omega_d", omega_n * math.sqrt(1.0 - zeta**2), given)
        period = _positive_result("period", 2.0 * math.pi / omega_d, given)
        poles = np.array([complex(-sigma, omega_d), complex(-sigma, -omega_d)])
    elif kind == "critically damped":
        omega_d = period = None
        poles = np.array([complex(-omega_n), complex(-omega_n)])
    else:
        omega_d = period = None
        root = _sqrt_zeta2_minus_1(zeta)
        fast = check_result("poles", -omega_n * (zeta + root), given)
        slow = _positive_result("poles", omega_n / (zeta + root), given)
        poles = np.array([complex(-slow), complex(fast)])
    poles.setflags(write=False)
    return SecondOrderResponse(
        omega_n=omega_n, zeta=zeta, omega_d=omega_d, period=period, kind=kind, poles=poles
    )


# ----------------------------------------------------------------------------------------------
# Disturbance rejection (7.38-7.45)
# ----------------------------------------------------------------------------------------------
@overflow_checked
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
    f = check_array("f_dist", f_dist, "finite", unit="N or N m")
    if kp is not None and mass is None and kp_prime is None:
        k = check_array("kp", kp, "positive", unit="N/m or N m/rad")
        f, k = check_broadcast(f_dist=f, kp=k)
        return check_result("e", f / k, {"f_dist": f_dist, "kp": kp})
    if kp is None and mass is not None and kp_prime is not None:
        m = check_array("mass", mass, "positive", unit="kg or kg m^2")
        k = check_array("kp_prime", kp_prime, "positive", unit="1/s^2")
        check_broadcast(f_dist=f, mass=m, kp_prime=k)
        return check_result("e", f / (m * k), {"f_dist": f_dist, "mass": mass, "kp_prime": kp_prime})
    given = [n for n, v in (("kp", kp), ("mass", mass), ("kp_prime", kp_prime)) if v is not None]
    raise ValueError(
        "give exactly one of kp, or mass together with kp_prime; got "
        + (", ".join(given) if given else "none of them")
    )


@overflow_checked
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
    f = check_array("f_dist", f_dist, "finite", unit="N or N m")
    k = check_array("kp", kp, "positive", unit="N/m or N m/rad")
    i = check_array("ki", ki, "nonnegative", unit="N/(m s) or N m/(rad s)")
    check_broadcast(f_dist=f, kp=k, ki=i)
    return check_result("e_ss", np.where(i > 0, 0.0, f / k), {"f_dist": f_dist, "kp": kp, "ki": ki})


def _pid_coefficients(kp_prime, kv_prime, ki_prime) -> tuple[float, float, float]:
    return (
        check_number("kp_prime", kp_prime, "nonnegative", unit="1/s^2"),
        check_number("kv_prime", kv_prime, "nonnegative", unit="1/s"),
        check_number("ki_prime", ki_prime, "nonnegative", unit="1/s^3"),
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
        ValueError: If a gain is negative, not finite, or not a scalar, or the gains span so
            many orders of magnitude that the roots computed in double precision do not give
            the coefficients back (Vieta's formulas, relative tolerance ``VIETA_RTOL``).
    """
    kp_, kv_, ki_ = _pid_coefficients(kp_prime, kv_prime, ki_prime)
    roots = np.roots([1.0, kv_, kp_, ki_]).astype(complex)
    roots = np.concatenate([roots, np.zeros(3 - roots.size, dtype=complex)])  # np.roots drops zero roots
    _check_vieta(roots, kv_, kp_, ki_)
    return np.sort_complex(roots)


#: Relative tolerance of the check that computed PID roots reproduce the polynomial's coefficients.
VIETA_RTOL = 1e-8


@overflow_checked
def _check_vieta(roots: np.ndarray, kv: float, kp: float, ki: float) -> None:
    """Raise if the roots do not give back k'v, k'p, k'i by Vieta's formulas (double precision lost them).

    For s^3 + k'v s^2 + k'p s + k'i: r1 + r2 + r3 = -k'v, r1 r2 + r1 r3 + r2 r3 = k'p and
    r1 r2 r3 = -k'i, each within ``VIETA_RTOL`` of the size of its terms.
    """
    r1, r2, r3 = roots
    pairs = (r1 * r2, r1 * r3, r2 * r3)
    checks = (
        ("kv_prime", kv, -(r1 + r2 + r3), sum(abs(r) for r in roots)),
        ("kp_prime", kp, sum(pairs), sum(abs(p) for p in pairs)),
        ("ki_prime", ki, -(r1 * r2 * r3), abs(r1) * abs(r2) * abs(r3)),
    )
    for name, coefficient, value, size in checks:
        scale = size + abs(coefficient)
        if not (np.isfinite(value) and np.isfinite(scale)
                and abs(value - coefficient) <= VIETA_RTOL * scale):
            raise ValueError(
                f"{name} = {coefficient!r}: the roots of s^3 + {kv!r} s^2 + {kp!r} s + {ki!r} "
                f"cannot be resolved in double precision (the computed roots {roots} give "
                f"{name} = {complex(value).real + 0.0!r}); kv_prime, kp_prime and ki_prime must keep "
                "the roots' magnitudes within the floating-point range")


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
    # k'v > k'i / k'p is k'v k'p > k'i without the product overflowing.
    return bool(kp_ > 0 and kv_ > 0 and ki_ > 0 and kv_ > ki_ / kp_)


def pole_tolerance(omega: float, zeta: float) -> float:
    """How closely an eigenvalue solver gives the poles of a second-order design [rad/s].

    The design's poles are -zeta omega +- omega sqrt(zeta^2 - 1) (7.22-7.24).  A simple pole
    comes to about machine epsilon times the loop's scale: 1e-9 rad/s is accepted.  A double
    pole (zeta within 1e-3 of 1: the critically damped design) comes only to about the square
    root of machine epsilon relative, since a perturbation d of the matrix moves it by sqrt(d):
    1e-6 omega is accepted.

    Args:
        omega: The design's closed-loop frequency [rad/s], positive.
        zeta: Its damping ratio, non-negative.

    Returns:
        The accepted distance between a computed pole and the design's [rad/s].

    Raises:
        ValueError: A non-positive omega or a negative zeta.

    Example::

        pole_tolerance(4.0, 0.5)   # 1e-9
        pole_tolerance(4.0, 1.0)   # 4e-6
    """
    omega = check_positive("omega", omega, unit="rad/s")
    zeta = check_nonnegative("zeta", zeta)
    return 1e-6 * omega if abs(zeta - 1.0) <= 1e-3 else 1e-9
