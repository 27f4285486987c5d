# Closed-form kinematics and dynamics of the chapter's two-link arm with point masses (Fig 7.16, 7.53-7.55).
"""The two-link arm of Fig 7.16 in closed form.

The model ``two_link_arm`` (:mod:`drake_manip.robots`), with parameters
:class:`TwoLinkParams`, has point masses m1 at the end of link 1 and m2 at the
end of link 2, link lengths l1, l2, and q2 measured from link 1.  Lagrange's equations give the chapter's (7.53):

.. math::

    \\begin{bmatrix} m_{11} & m_{12} \\\\ m_{21} & m_{22} \\end{bmatrix} \\ddot q
    + \\begin{bmatrix} m_{112} \\\\ 0 \\end{bmatrix} \\dot q_1 \\dot q_2
    + \\begin{bmatrix} 0 & m_{122} \\\\ -m_{112}/2 & 0 \\end{bmatrix}
      \\begin{bmatrix} \\dot q_1^2 \\\\ \\dot q_2^2 \\end{bmatrix}
    + \\begin{bmatrix} g_1 \\\\ g_2 \\end{bmatrix} = \\tau

with

- m11 = m1 l1^2 + m2 (l1^2 + l2^2 + 2 l1 l2 cos q2) (+ eta1^2 I_m1),
  m12 = m21 = m2 (l2^2 + l1 l2 cos q2), m22 = m2 l2^2 (+ eta2^2 I_m2);
- m112 = -2 m2 l1 l2 sin q2, m122 = -m2 l1 l2 sin q2;
- in the vertical plane (q = 0 horizontal, positive q raising the arm)
  g1 = (m1 + m2) g0 l1 cos q1 + m2 g0 l2 cos(q1 + q2), g2 = m2 g0 l2 cos(q1 + q2);
  in the horizontal plane g = 0.

These are the chapter's formulas, written independently of Drake, for the
predictions the figures and tests compare Drake's MultibodyPlant against.

Example::

    terms = two_link_terms(q=[0.3, 0.5], qdot=[0.0, 1.0], params=TwoLinkParams(m2=1.5))
    tau = terms.M @ qddot + terms.v + terms.g                            # (7.53)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar, Union

import numpy as np

from .._checks import (ArgumentTypeError, check_array, check_choice, check_fields, check_nonnegative,
                       check_result, overflow_checked)
from .magnitudes import check_magnitudes

__all__ = ["DEFAULT_EFFORT_LIMIT", "PLANES", "STANDARD_GRAVITY", "TwoLinkParams", "TwoLinkTerms",
           "two_link_terms", "two_link_position", "two_link_jacobian", "two_link_potential_energy"]

STANDARD_GRAVITY = 9.81
"""Drake's default gravity magnitude [m/s^2]."""

DEFAULT_EFFORT_LIMIT = 1000.0
"""Default joint effort limit, N m or N: generous, so it never binds unless asked to."""

PLANES = ("vertical", "horizontal")
"""Valid values of the planar arms' ``plane`` parameter."""

FloatOrSeq = Union[float, Sequence[float]]
"""A scalar (for every joint) or one value per joint."""


@dataclass(frozen=True)
class TwoLinkParams:
    """Parameters of ``two_link_arm``: the planar RR arm of Fig 7.16 with point masses.

    Masses, lengths, the rotor inertia and the gear ratio are held to the physical ranges of
    :mod:`~drake_manip.design.magnitudes` (e.g. 1e-6 to 1e6 kg), which keep M(q) finite.

    Args:
        m1: Point mass at the end of link 1, kg (> 0).
        m2: Point mass at the end of link 2 (the end effector), kg (> 0).
        l1: Length of link 1, m (> 0).
        l2: Length of link 2, m (> 0).
        plane: ``"vertical"`` (world x-z plane, gravity in the plane) or ``"horizontal"``
            (world x-y plane, no gravity torque).
        damping: Viscous damping per joint, N m s/rad (>= 0); a scalar applies to both.
        effort_limit: Torque limit per joint, N m (> 0); a scalar applies to both.
        rotor_inertia: Motor rotor inertia I_m per joint, kg m^2 (>= 0); a scalar applies to
            both. Reflected to the joint as gear_ratio^2 I_m (7.50).
        gear_ratio: Gear ratio eta per joint (> 0); a scalar applies to both.

    Example::

        params = TwoLinkParams(m2=1.5, plane="horizontal")
    """

    m1: float = 2.0
    m2: float = 1.0
    l1: float = 1.0
    l2: float = 1.0
    plane: str = "vertical"
    damping: FloatOrSeq = (0.0, 0.0)
    effort_limit: FloatOrSeq = (DEFAULT_EFFORT_LIMIT, DEFAULT_EFFORT_LIMIT)
    rotor_inertia: FloatOrSeq = (0.0, 0.0)
    gear_ratio: FloatOrSeq = (1.0, 1.0)

    _INERTIAL_FIELDS: ClassVar[tuple[str, ...]] = ("m1", "m2", "rotor_inertia")
    _FRICTION_FIELDS: ClassVar[tuple[str, ...]] = ("damping",)
    _FIELDS: ClassVar[dict] = {
        "m1": ("positive", "kg"), "m2": ("positive", "kg"),
        "l1": ("positive", "m"), "l2": ("positive", "m"),
        "damping": ("nonnegative", "N m s/rad"), "effort_limit": ("positive", "N m"),
        "rotor_inertia": ("nonnegative", "kg m^2"), "gear_ratio": ("positive", "dimensionless"),
    }
    _PER_JOINT: ClassVar[tuple[str, ...]] = ("damping", "effort_limit", "rotor_inertia", "gear_ratio")

    def __post_init__(self) -> None:
        check_fields(self, self._FIELDS, per_joint=self._PER_JOINT, size=2)
        check_magnitudes(self, {"m1": "mass", "m2": "mass", "l1": "length", "l2": "length",
                                "rotor_inertia": "inertia", "gear_ratio": "gear_ratio"},
                         zero_allowed=("rotor_inertia",))
        check_choice("plane", self.plane, PLANES, owner="TwoLinkParams")


@dataclass(frozen=True)
class TwoLinkTerms:
    """The terms of (7.53) at one state.

    Attributes:
        M: Mass matrix [[m11, m12], [m21, m22]] [kg m^2].
        m112: Coefficient of q1' q2' in joint 1's equation [kg m^2].
        m122: Coefficient of q2'^2 in joint 1's equation [kg m^2].
        v: Coriolis and centrifugal torques [N m].
        g: Gravity torques [N m].
    """

    M: np.ndarray
    m112: float
    m122: float
    v: np.ndarray
    g: np.ndarray


def _pair(name, value, unit):
    """(q1, q2)-like argument: two finite numbers."""
    if type(value) is np.ndarray and value.dtype == np.float64 and value.shape == (2,):
        arr = value.copy()
        if np.isfinite(arr).all():  # already two finite floats: check_array's result
            return arr
    arr = check_array(name, value, unit=unit)
    if arr.shape != (2,):
        raise ValueError(f"{name} must be 2 numbers ({unit}), got shape {arr.shape}")
    return arr


_DEFAULT_PARAMS = TwoLinkParams()
"""The model's default parameters (the dataclass is frozen, so one instance serves every call)."""


def _gravity(gravity):
    """The gravity argument checked as by ``check_nonnegative``, a finite float as it is."""
    if type(gravity) is float and 0.0 <= gravity < math.inf:
        return gravity
    return check_nonnegative("gravity", gravity, unit="m/s^2")


def _params(params):
    if params is None:
        return _DEFAULT_PARAMS
    if not isinstance(params, TwoLinkParams):
        raise ArgumentTypeError(f"params must be a TwoLinkParams, got {type(params).__name__}")
    return params


@overflow_checked
def two_link_terms(q, qdot=(0.0, 0.0), params: TwoLinkParams | None = None, *,
                   gravity: float = STANDARD_GRAVITY) -> TwoLinkTerms:
    """M(q), the Coriolis/centrifugal vector and g(q) of (7.53), in closed form.

    Args:
        q: Joint angles (q1, q2) [rad].
        qdot: Joint rates [rad/s].
        params: The arm's parameters (default: the model's defaults);
            rotor inertia and gear ratio add eta^2 I_m to m11 and m22 (7.50).
        gravity: Magnitude of gravity [m/s^2] (used in the vertical plane).

    Raises:
        ValueError: ``q`` or ``qdot`` not two finite numbers, ``gravity`` negative or not
            finite, or a term that overflows (e.g. the centrifugal torques of a huge ``qdot``).
    """
    p = _params(params)
    q1, q2 = _pair("q", q, "rad")
    w1, w2 = _pair("qdot", qdot, "rad/s")
    gravity = _gravity(gravity)
    m1, m2, l1, l2 = p.m1, p.m2, p.l1, p.l2
    c2, s2 = np.cos(q2), np.sin(q2)
    rotor = np.asarray(p.gear_ratio) ** 2 * np.asarray(p.rotor_inertia)
    m11 = m1 * l1**2 + m2 * (l1**2 + l2**2 + 2 * l1 * l2 * c2) + rotor[0]
    m12 = m2 * (l2**2 + l1 * l2 * c2)
    m22 = m2 * l2**2 + rotor[1]
    M = np.array([[m11, m12], [m12, m22]])
    m112 = -2.0 * m2 * l1 * l2 * s2
    m122 = -m2 * l1 * l2 * s2
    v = np.array([m112 * w1 * w2 + m122 * w2**2, -0.5 * m112 * w1**2])
    if p.plane == "vertical":
        c1, c12 = np.cos(q1), np.cos(q1 + q2)
        g = gravity * np.array([(m1 + m2) * l1 * c1 + m2 * l2 * c12, m2 * l2 * c12])
    else:
        g = np.zeros(2)
    if not (np.isfinite(v).all() and np.isfinite(g).all()):  # an overflow: check_result names it
        given = {"q": q, "qdot": qdot, "gravity": gravity}
        v = np.asarray(check_result("v", v, {**given, "qdot": np.asarray(qdot)}))
        g = np.asarray(check_result("g", g, {**given, "q": np.asarray(q)}))
    return TwoLinkTerms(M=M, m112=float(m112), m122=float(m122), v=v, g=g)


def two_link_potential_energy(q, params: TwoLinkParams | None = None, *,
                              gravity: float = STANDARD_GRAVITY) -> float:
    """V_gravity(q) [J], zero with the arm horizontal (g(q) = dV/dq).

    Args:
        q: Joint angles (q1, q2) [rad].
        params: The arm's parameters (default: the model's defaults).
        gravity: Magnitude of gravity [m/s^2] (used in the vertical plane).
    """
    p = _params(params)
    q1, q2 = _pair("q", q, "rad")
    gravity = _gravity(gravity)
    if p.plane != "vertical":
        return 0.0
    return float(gravity * (p.m1 * p.l1 * np.sin(q1)
                            + p.m2 * (p.l1 * np.sin(q1) + p.l2 * np.sin(q1 + q2))))


def two_link_position(q, params: TwoLinkParams | None = None) -> np.ndarray:
    """End-effector position f(q) in the arm's plane, (l1 c1 + l2 c12, l1 s1 + l2 s12) [m].

    In the vertical plane these are world (x, z); in the horizontal plane (x, y).

    Args:
        q: Joint angles (q1, q2) [rad].
        params: The arm's parameters (default: the model's defaults).
    """
    p = _params(params)
    q1, q2 = _pair("q", q, "rad")
    return np.array([p.l1 * np.cos(q1) + p.l2 * np.cos(q1 + q2),
                     p.l1 * np.sin(q1) + p.l2 * np.sin(q1 + q2)])


def two_link_jacobian(q, params: TwoLinkParams | None = None) -> np.ndarray:
    """The 2x2 Jacobian of :func:`two_link_position`; det J = l1 l2 sin q2.

    Args:
        q: Joint angles (q1, q2) [rad].
        params: The arm's parameters (default: the model's defaults).
    """
    p = _params(params)
    q1, q2 = _pair("q", q, "rad")
    s1, c1 = np.sin(q1), np.cos(q1)
    s12, c12 = np.sin(q1 + q2), np.cos(q1 + q2)
    return np.array([[-p.l1 * s1 - p.l2 * s12, -p.l2 * s12],
                     [p.l1 * c1 + p.l2 * c12, p.l2 * c12]])
