# The parameters of the chapter's robots: one frozen dataclass per model, checked with units.
"""Parameters of the model catalogue, one frozen dataclass per model.

Every field is checked at construction (``ValueError`` naming the field, e.g.
``PrismaticParams.mass must be positive (kg), got 0.0``), masses, lengths, inertias and gear
ratios also against the physical ranges of :mod:`~drake_manip.design.magnitudes` that keep the
mass matrix finite; per-joint fields take a scalar for
every joint or one value per joint and are stored as tuples. :class:`TwoLinkParams` lives in
:mod:`drake_manip.design.two_link` beside the arm's closed forms and is re-exported here.

Example::

    params = RPParams(m2=1.2, plane="horizontal")
    plant, model = make_plant("rp_arm", params=params)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar, Union

from .._checks import ArgumentTypeError, check_choice, check_fields, check_result
from ..design.magnitudes import check_magnitudes
from ..design.two_link import DEFAULT_EFFORT_LIMIT, PLANES, FloatOrSeq, TwoLinkParams

__all__ = [
    "DEFAULT_EFFORT_LIMIT",
    "PLANES",
    "FlexibleJointParams",
    "IIWA14_JOINTS",
    "Iiwa14Params",
    "ModelParams",
    "PrismaticParams",
    "RPParams",
    "TwoLinkParams",
    "flexible_joint_resonance",
]

_PER_JOINT = ("damping", "effort_limit", "rotor_inertia", "gear_ratio")


@dataclass(frozen=True)
class PrismaticParams:
    """Parameters of ``prismatic_1dof``: a mass on a horizontal prismatic joint.

    Args:
        mass: Moving mass m, kg (> 0).
        damping: Viscous joint damping b, N s/m (>= 0), URDF ``<dynamics damping>``.
        stiffness: Spring stiffness k, N/m (>= 0); 0 means no spring element at all.
        spring_reference: Spring rest position x0, m: the spring force is -k (x - x0).
        coulomb: Coulomb friction force magnitude, N (>= 0). Only recorded here: the plant
            has no Coulomb friction; a separate friction system applies it.
        effort_limit: Actuator force limit, N (> 0).
        rotor_inertia: Motor rotor inertia I_m, kg m^2 (>= 0), reflected to the joint as
            gear_ratio^2 I_m (7.50).
        gear_ratio: Reduction eta from motor angle to joint position, rad/m (> 0).
    """

    mass: float = 1.0
    damping: float = 0.0
    stiffness: float = 0.0
    spring_reference: float = 0.0
    coulomb: float = 0.0
    effort_limit: float = DEFAULT_EFFORT_LIMIT
    rotor_inertia: float = 0.0
    gear_ratio: float = 1.0

    _INERTIAL_FIELDS: ClassVar[tuple[str, ...]] = ("mass", "rotor_inertia")
    _FRICTION_FIELDS: ClassVar[tuple[str, ...]] = ("damping", "coulomb")

    _FIELDS: ClassVar[dict] = {
        "mass": ("positive", "kg"), "damping": ("nonnegative", "N s/m"),
        "stiffness": ("nonnegative", "N/m"), "spring_reference": ("finite", "m"),
        "coulomb": ("nonnegative", "N"), "effort_limit": ("positive", "N"),
        "rotor_inertia": ("nonnegative", "kg m^2"), "gear_ratio": ("positive", "rad/m"),
    }

    def __post_init__(self) -> None:
        check_fields(self, self._FIELDS)
        check_magnitudes(self, {"mass": "mass", "spring_reference": "position",
                                "rotor_inertia": "inertia", "gear_ratio": "gear_ratio"},
                         zero_allowed=("rotor_inertia",))


@dataclass(frozen=True)
class RPParams:
    """Parameters of ``rp_arm``: a planar arm, revolute joint 1 then prismatic joint 2 (d2).

    Args:
        m1: Mass of link 1, kg (> 0).
        m2: Mass of link 2, kg (> 0).
        l1: Distance from joint 1 to link 1's centre of mass (L1), m (> 0).
        izz1: Link 1's rotational inertia about its centre of mass, about the axis parallel
            to joint 1, kg m^2 (> 0).
        izz2: The same for link 2, kg m^2 (> 0). Link 2's centre of mass is at distance d2
            (the joint-2 coordinate) from joint 1.
        d2_min: Lower position limit of joint 2, m (finite, < d2_max).
        d2_max: Upper position limit of joint 2, m (finite).
        plane: ``"vertical"`` or ``"horizontal"``, as for :class:`TwoLinkParams`.
        damping: Viscous damping per joint (N m s/rad, N s/m), >= 0; a scalar applies to both.
        effort_limit: Effort limit per joint (N m, N), > 0; a scalar applies to both.
        rotor_inertia: Motor rotor inertia I_m per joint, kg m^2 (>= 0); a scalar applies to
            both. Reflected to the joint as gear_ratio^2 I_m (7.50).
        gear_ratio: Gear ratio eta per joint (dimensionless, rad/m), > 0; a scalar applies to
            both.
    """

    m1: float = 1.0
    m2: float = 0.8
    l1: float = 0.2
    izz1: float = 0.1
    izz2: float = 0.07
    d2_min: float = 0.5
    d2_max: float = 1.0
    plane: str = "vertical"
    damping: FloatOrSeq = (0.0, 0.0)
    effort_limit: FloatOrSeq = (DEFAULT_EFFORT_LIMIT, DEFAULT_EFFORT_LIMIT)
    rotor_inertia: FloatOrSeq = (0.0, 0.0)
    gear_ratio: FloatOrSeq = (1.0, 1.0)

    _INERTIAL_FIELDS: ClassVar[tuple[str, ...]] = ("m1", "m2", "izz1", "izz2", "rotor_inertia")
    _FRICTION_FIELDS: ClassVar[tuple[str, ...]] = ("damping",)

    _FIELDS: ClassVar[dict] = {
        "m1": ("positive", "kg"), "m2": ("positive", "kg"), "l1": ("positive", "m"),
        "izz1": ("positive", "kg m^2"), "izz2": ("positive", "kg m^2"),
        "d2_min": ("finite", "m"), "d2_max": ("finite", "m"),
        "damping": ("nonnegative", "N m s/rad, N s/m"), "effort_limit": ("positive", "N m, N"),
        "rotor_inertia": ("nonnegative", "kg m^2"), "gear_ratio": ("positive", "dimensionless, rad/m"),
    }

    def __post_init__(self) -> None:
        check_fields(self, self._FIELDS, per_joint=_PER_JOINT, size=2)
        check_magnitudes(self, {"m1": "mass", "m2": "mass", "l1": "length", "izz1": "inertia",
                                "izz2": "inertia", "d2_min": "position", "d2_max": "position",
                                "rotor_inertia": "inertia", "gear_ratio": "gear_ratio"},
                         zero_allowed=("rotor_inertia",))
        if not self.d2_min < self.d2_max:
            raise ValueError(
                f"RPParams.d2_max must be greater than d2_min = {self.d2_min!r} (m), "
                f"got {self.d2_max!r}"
            )
        check_choice("plane", self.plane, PLANES, owner="RPParams")



@dataclass(frozen=True)
class FlexibleJointParams:
    """Parameters of ``flexible_joint``: motor rotor and link coupled by a torsional spring.

    The defaults give a free two-inertia resonance of exactly 20 rad/s
    (see :func:`flexible_joint_resonance`).

    Args:
        motor_inertia: Rotor inertia I_m about the axis, kg m^2 (> 0).
        link_inertia: Link inertia I_L about the axis, kg m^2 (> 0).
        stiffness: Torsional spring stiffness k of the ``deflection`` joint, N m/rad (> 0).
        damping: Viscous damping of the ``deflection`` joint (structural damping),
            N m s/rad (>= 0).
        effort_limit: Motor torque limit, N m (> 0).
    """

    motor_inertia: float = 0.05
    link_inertia: float = 0.2
    stiffness: float = 16.0
    damping: float = 0.02
    effort_limit: float = DEFAULT_EFFORT_LIMIT

    _INERTIAL_FIELDS: ClassVar[tuple[str, ...]] = ("motor_inertia", "link_inertia")
    _FRICTION_FIELDS: ClassVar[tuple[str, ...]] = ("damping",)

    _FIELDS: ClassVar[dict] = {
        "motor_inertia": ("positive", "kg m^2"), "link_inertia": ("positive", "kg m^2"),
        "stiffness": ("positive", "N m/rad"), "damping": ("nonnegative", "N m s/rad"),
        "effort_limit": ("positive", "N m"),
    }

    def __post_init__(self) -> None:
        check_fields(self, self._FIELDS)
        check_magnitudes(self, {"motor_inertia": "inertia", "link_inertia": "inertia"})

    @property
    def resonant_frequency(self) -> float:
        """The free two-inertia resonance sqrt(k (I_m + I_L) / (I_m I_L)), rad/s."""
        return flexible_joint_resonance(self)


IIWA14_JOINTS = tuple(f"iiwa_joint_{i}" for i in range(1, 8))
"""Joint names of ``iiwa14``, base to flange (actuator ``<joint>_actuator`` each)."""


@dataclass(frozen=True)
class Iiwa14Params:
    """Parameters of ``iiwa14``: the 7-DOF arm (KUKA LBR iiwa 14 R820 inertial data).

    The link masses and inertias are fixed by the file (scale them with
    :func:`make_control_model`'s ``mass_scale``); these are the joint-side parameters.

    Args:
        damping: Viscous damping per joint, N m s/rad (>= 0); a scalar applies to all seven.
        effort_limit: Torque limit per joint, N m (> 0); the published 320, 320, 176, 176,
            110, 40, 40 by default.
        rotor_inertia: Motor rotor inertia I_m per joint, kg m^2 (>= 0), reflected to the
            joint as gear_ratio^2 I_m (7.50); 0 by default (Drake's description has none).
        gear_ratio: Gear ratio eta per joint (> 0).
    """

    damping: FloatOrSeq = (0.5,) * 7
    effort_limit: FloatOrSeq = (320.0, 320.0, 176.0, 176.0, 110.0, 40.0, 40.0)
    rotor_inertia: FloatOrSeq = (0.0,) * 7
    gear_ratio: FloatOrSeq = (1.0,) * 7

    _INERTIAL_FIELDS: ClassVar[tuple[str, ...]] = ("rotor_inertia",)
    _FRICTION_FIELDS: ClassVar[tuple[str, ...]] = ("damping",)

    _FIELDS: ClassVar[dict] = {
        "damping": ("nonnegative", "N m s/rad"), "effort_limit": ("positive", "N m"),
        "rotor_inertia": ("nonnegative", "kg m^2"), "gear_ratio": ("positive", "dimensionless"),
    }

    def __post_init__(self) -> None:
        check_fields(self, self._FIELDS, per_joint=_PER_JOINT, size=7)
        check_magnitudes(self, {"rotor_inertia": "inertia", "gear_ratio": "gear_ratio"},
                         zero_allowed=("rotor_inertia",))


ModelParams = Union[PrismaticParams, TwoLinkParams, RPParams, FlexibleJointParams, Iiwa14Params]
"""Any of the models' parameter classes."""


def flexible_joint_resonance(
    params: FlexibleJointParams | None = None, *, clamped_motor: bool = False
) -> float:
    """Natural frequency of the flexible joint's structural mode, rad/s (undamped).

    By default the free two-inertia mode (motor unactuated, neither inertia held),
    omega_res = sqrt(k (I_m + I_L) / (I_m I_L)): the nonzero eigenvalue of M^-1 K with
    M = [[I_m + I_L, I_L], [I_L, I_L]], K = diag(0, k) in the model's coordinates. This is the
    resonance of the torque-driven (open-loop) joint. With ``clamped_motor=True``, the mode
    with the rotor held still, sqrt(k / I_L): the frequency the link's mode approaches as a
    motor position servo is made very stiff (the anti-resonance of motor torque to motor
    angle). The free frequency is the higher of the two.

    Args:
        params: The model's parameters; ``None`` means the defaults.
        clamped_motor: Return the clamped-rotor frequency instead of the free one.

    Returns:
        The frequency in rad/s.
    """
    if params is None:
        params = FlexibleJointParams()
    if not isinstance(params, FlexibleJointParams):
        raise ArgumentTypeError(f"params must be a FlexibleJointParams, got {type(params).__name__}")
    k, i_m, i_l = params.stiffness, params.motor_inertia, params.link_inertia
    given = {"stiffness": k, "motor_inertia": i_m, "link_inertia": i_l}
    if clamped_motor:
        return check_result("resonant_frequency", math.sqrt(k / i_l), given)
    # k / I_m + k / I_L is k (I_m + I_L) / (I_m I_L) without the product of the inertias.
    return check_result("resonant_frequency", math.sqrt(k / i_m + k / i_l), given)

