# The chapter's robots: URDF files in models/, their parameters, and loaders into MultibodyPlant.
"""Robot models of CS223A chapter 7 ("Manipulator Control") for Drake.

Five models ship as URDF files in the repository's ``models/`` directory (registered as the
ROS package ``drake_manip`` by ``models/package.xml``). They hold no meshes, only primitive
visual geometry, and no collision geometry. The files hold the default parameters; the loaders
here edit the XML text (``xml.etree.ElementTree``) before parsing to apply overrides, so no
override ever needs the files to change.

``prismatic_1dof`` (Fig 7.9, 7.14), :class:`PrismaticParams`
    Body ``mass`` on the prismatic joint ``x`` along world +x (actuator ``x_actuator``),
    frame ``end_effector`` at the mass. The joint is horizontal, so gravity does no work.
    A spring ``-stiffness (x - spring_reference)`` is a Drake ``PrismaticSpring`` added after
    parsing when ``stiffness > 0``. Coulomb friction is only recorded in the parameters
    (MultibodyPlant has none); a friction system applies it.
``two_link_arm`` (Fig 7.16), :class:`TwoLinkParams`
    Planar RR arm: bodies ``base``, ``link1``, ``link2``; joints ``joint1`` (base to link1)
    and ``joint2`` (link1 to link2), actuators ``joint1_actuator``, ``joint2_actuator``.
    Point masses ``m1`` at the end of link 1 and ``m2`` at the end of link 2 (zero rotational
    inertia), frame ``end_effector`` on ``link2`` at the point mass ``m2``. q2 is relative to
    link 1.
``rp_arm``, :class:`RPParams`
    Planar RP arm: ``joint1`` revolute, ``joint2`` prismatic along link 1 with position
    ``d2`` limited to ``[d2_min, d2_max]``. Link 1's centre of mass is at ``l1`` from joint 1;
    link 2's centre of mass is at the ``link2`` frame origin, i.e. at distance ``d2`` from
    joint 1 along the link (joint 2's origin coincides with joint 1). ``izz1``, ``izz2`` are
    about each link's centre of mass, about the axis parallel to joint 1. Frame
    ``end_effector`` is at link 2's centre of mass. The default position of ``joint2`` is the
    middle of its range (0 would violate the limits). Drake enforces position limits only in
    discrete plants (``time_step > 0``); a continuous plant ignores them.
``flexible_joint`` (section 7.4.1), :class:`FlexibleJointParams`
    Bodies ``rotor`` and ``link``; joint ``motor`` (base to rotor, actuated by
    ``motor_actuator``) and the passive joint ``deflection`` (rotor to link, coaxial) with a
    Drake ``RevoluteSpring`` of ``stiffness`` and viscous ``damping``. q = [motor angle,
    deflection], so the link angle is ``q[0] + q[1]``. Deliberately *not* fully actuated
    (1 actuator, 2 velocities): the spring is the unmodelled structural mode of section
    7.4.1. Both axes are world z and both centres of mass lie on the axis: no gravity effect.
    Frame ``end_effector`` is at the tip of the drawn bar, on ``link``.
``iiwa14`` (section 7.7), :class:`Iiwa14Params`
    A 7-DOF spatial arm in the style of the KUKA LBR iiwa 14 R820, standing at the world
    origin with joint 1 vertical: bodies ``iiwa_link_0`` (fixed base) to ``iiwa_link_7``,
    revolute joints ``iiwa_joint_1`` ... ``iiwa_joint_7`` with actuators
    ``iiwa_joint_<i>_actuator``; frame ``end_effector`` at the centre of the flange on
    ``iiwa_link_7`` (z out of the flange). Kinematics, masses, centres of mass, rotational
    inertias, position limits, effort limits (320, 320, 176, 176, 110, 40, 40 N m), velocity
    limits and joint damping (0.5 N m s/rad) are those of Drake's iiwa14 description
    (``manipulation/models/iiwa_description/urdf/iiwa14_no_collision.urdf``). At q = 0 the arm
    points straight up (a singular configuration: joints 1, 3, 5, 7 are collinear).

Planar arms (``two_link_arm``, ``rp_arm``) are built in the x-y plane of their ``base`` body
with joint axes along ``base`` z; the fixed joint ``world_to_base`` places that plane in the
world. ``plane="vertical"`` (default) rotates it by rpy = (pi/2, 0, 0): the arm moves in the
world x-z plane, the joint axes point along world -y, gravity (-z) acts in the plane, q = 0
points the arm along +x (horizontal) and a positive q1 raises it (counter-clockwise seen with x
to the right and z up). ``plane="horizontal"``: the world x-y plane, axes along +z, gravity
does no work on the joints.

Every actuated joint has a URDF ``<transmission>`` (Drake ``JointActuator``, actuation in N or
N m) and an effort limit (``effort_limit``, generous by default). ``prismatic_1dof``,
``two_link_arm`` and ``rp_arm`` take a motor ``rotor_inertia`` I_m and ``gear_ratio`` eta per
actuator (default 0 and 1), written as ``<drake:rotor_inertia>`` and ``<drake:gear_ratio>`` in the
transmission's ``<actuator>``: the plant then adds the reflected inertia eta^2 I_m to the diagonal
of M(q) (7.50). The actuation stays the joint (link-side) torque.

Example::

    plant, model = make_plant("two_link_arm", m2=1.5, plane="horizontal")
    frame_E = plant.GetFrameByName(END_EFFECTOR_FRAME, model.instance)
"""

from __future__ import annotations

import dataclasses
import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar, Union

from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, MultibodyPlant
from pydrake.multibody.tree import ModelInstanceIndex, PrismaticSpring, RevoluteSpring

__all__ = [
    "DEFAULT_EFFORT_LIMIT",
    "END_EFFECTOR_FRAME",
    "MODELS_DIR",
    "PACKAGE_NAME",
    "PLANES",
    "FlexibleJointParams",
    "IIWA14_JOINTS",
    "Iiwa14Params",
    "LoadedModel",
    "ModelParams",
    "PrismaticParams",
    "RPParams",
    "TwoLinkParams",
    "add_model",
    "add_model_to_builder",
    "default_params",
    "flexible_joint_resonance",
    "make_control_model",
    "make_plant",
    "model_names",
    "model_path",
    "model_urdf",
    "scale_inertias_in_urdf",
]


def _find_models_dir() -> Path:
    """Locate the models: the checkout's ``models/``, else a copy shipped inside the package."""
    package = Path(__file__).resolve().parents[1]
    candidates = (package.parent / "models", package / "models")
    for candidate in candidates:
        if (candidate / "package.xml").is_file():
            return candidate
    return candidates[0]


MODELS_DIR: Path = _find_models_dir()
"""Directory holding the model files and their ``package.xml``."""

PACKAGE_NAME = "drake_manip"
"""The ROS package name declared by ``models/package.xml`` (for ``package://`` URIs)."""

END_EFFECTOR_FRAME = "end_effector"
"""Name of the end-effector frame every model defines (scoped to its model instance)."""

PLANES = ("vertical", "horizontal")
"""Valid values of the planar arms' ``plane`` parameter."""

DEFAULT_EFFORT_LIMIT = 1000.0
"""Default joint effort limit, N m or N: generous, so it never binds unless asked to."""

_PLANE_RPY = {"vertical": (math.pi / 2, 0.0, 0.0), "horizontal": (0.0, 0.0, 0.0)}

_FloatOrSeq = Union[float, Sequence[float]]


# --------------------------------------------------------------------------------------------
# Parameter validation helpers.


def _check_number(cls_name: str, name: str, value: Any, kind: str, unit: str) -> float:
    """Return ``value`` as float after checking it against ``kind`` (positive, nonneg, finite)."""
    expected = {
        "positive": "a positive finite number",
        "nonnegative": "a non-negative finite number",
        "finite": "a finite number",
    }[kind]
    if isinstance(value, bool):
        ok = False
    else:
        try:
            number = float(value)
            ok = math.isfinite(number)
        except (TypeError, ValueError):
            ok = False
        if ok and kind == "positive":
            ok = number > 0.0
        elif ok and kind == "nonnegative":
            ok = number >= 0.0
    if not ok:
        raise ValueError(f"{cls_name}.{name} must be {expected} ({unit}), got {value!r}")
    return number


def _check_per_joint(
    cls_name: str, name: str, value: Any, n: int, kind: str, unit: str
) -> tuple[float, ...]:
    """Broadcast a scalar to ``n`` joints or check a length-``n`` sequence, element by element."""
    if isinstance(value, (str, bytes)):
        raise ValueError(
            f"{cls_name}.{name} must be a number or {n} numbers ({unit}), got {value!r}"
        )
    try:
        items = list(value)
    except TypeError:
        items = [value] * n
    if len(items) != n:
        raise ValueError(
            f"{cls_name}.{name} must be a number or {n} numbers ({unit}), got {len(items)} "
            f"values: {value!r}"
        )
    return tuple(
        _check_number(cls_name, f"{name}[{i}]", item, kind, unit) for i, item in enumerate(items)
    )


def _check_plane(cls_name: str, value: Any) -> str:
    if value not in PLANES:
        raise ValueError(f"{cls_name}.plane must be one of {PLANES}, got {value!r}")
    return value


def _set(obj: Any, name: str, value: Any) -> None:
    object.__setattr__(obj, name, value)


def _fix(obj: Any, name: str, kind: str, unit: str) -> None:
    """Check the scalar field ``name`` of a frozen dataclass and store it as a float."""
    _set(obj, name, _check_number(type(obj).__name__, name, getattr(obj, name), kind, unit))


def _fix_per_joint(obj: Any, name: str, n: int, kind: str, unit: str) -> None:
    """Check the per-joint field ``name`` of a frozen dataclass and store it as a tuple."""
    value = getattr(obj, name)
    _set(obj, name, _check_per_joint(type(obj).__name__, name, value, n, kind, unit))


# --------------------------------------------------------------------------------------------
# Parameters, one frozen dataclass per model.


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

    def __post_init__(self) -> None:
        _fix(self, "mass", "positive", "kg")
        _fix(self, "damping", "nonnegative", "N s/m")
        _fix(self, "stiffness", "nonnegative", "N/m")
        _fix(self, "spring_reference", "finite", "m")
        _fix(self, "coulomb", "nonnegative", "N")
        _fix(self, "effort_limit", "positive", "N")
        _fix(self, "rotor_inertia", "nonnegative", "kg m^2")
        _fix(self, "gear_ratio", "positive", "rad/m")


@dataclass(frozen=True)
class TwoLinkParams:
    """Parameters of ``two_link_arm``: the planar RR arm of Fig 7.16 with point masses.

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
    """

    m1: float = 2.0
    m2: float = 1.0
    l1: float = 1.0
    l2: float = 1.0
    plane: str = "vertical"
    damping: _FloatOrSeq = (0.0, 0.0)
    effort_limit: _FloatOrSeq = (DEFAULT_EFFORT_LIMIT, DEFAULT_EFFORT_LIMIT)
    rotor_inertia: _FloatOrSeq = (0.0, 0.0)
    gear_ratio: _FloatOrSeq = (1.0, 1.0)

    _INERTIAL_FIELDS: ClassVar[tuple[str, ...]] = ("m1", "m2", "rotor_inertia")
    _FRICTION_FIELDS: ClassVar[tuple[str, ...]] = ("damping",)

    def __post_init__(self) -> None:
        _fix(self, "m1", "positive", "kg")
        _fix(self, "m2", "positive", "kg")
        _fix(self, "l1", "positive", "m")
        _fix(self, "l2", "positive", "m")
        _set(self, "plane", _check_plane(type(self).__name__, self.plane))
        _fix_per_joint(self, "damping", 2, "nonnegative", "N m s/rad")
        _fix_per_joint(self, "effort_limit", 2, "positive", "N m")
        _fix_per_joint(self, "rotor_inertia", 2, "nonnegative", "kg m^2")
        _fix_per_joint(self, "gear_ratio", 2, "positive", "dimensionless")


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
    damping: _FloatOrSeq = (0.0, 0.0)
    effort_limit: _FloatOrSeq = (DEFAULT_EFFORT_LIMIT, DEFAULT_EFFORT_LIMIT)
    rotor_inertia: _FloatOrSeq = (0.0, 0.0)
    gear_ratio: _FloatOrSeq = (1.0, 1.0)

    _INERTIAL_FIELDS: ClassVar[tuple[str, ...]] = ("m1", "m2", "izz1", "izz2", "rotor_inertia")
    _FRICTION_FIELDS: ClassVar[tuple[str, ...]] = ("damping",)

    def __post_init__(self) -> None:
        _fix(self, "m1", "positive", "kg")
        _fix(self, "m2", "positive", "kg")
        _fix(self, "l1", "positive", "m")
        _fix(self, "izz1", "positive", "kg m^2")
        _fix(self, "izz2", "positive", "kg m^2")
        _fix(self, "d2_min", "finite", "m")
        _fix(self, "d2_max", "finite", "m")
        if not self.d2_min < self.d2_max:
            raise ValueError(
                f"RPParams.d2_max must be greater than d2_min = {self.d2_min!r}, "
                f"got {self.d2_max!r}"
            )
        _set(self, "plane", _check_plane(type(self).__name__, self.plane))
        _fix_per_joint(self, "damping", 2, "nonnegative", "N m s/rad, N s/m")
        _fix_per_joint(self, "effort_limit", 2, "positive", "N m, N")
        _fix_per_joint(self, "rotor_inertia", 2, "nonnegative", "kg m^2")
        _fix_per_joint(self, "gear_ratio", 2, "positive", "dimensionless, rad/m")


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

    def __post_init__(self) -> None:
        _fix(self, "motor_inertia", "positive", "kg m^2")
        _fix(self, "link_inertia", "positive", "kg m^2")
        _fix(self, "stiffness", "positive", "N m/rad")
        _fix(self, "damping", "nonnegative", "N m s/rad")
        _fix(self, "effort_limit", "positive", "N m")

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

    damping: _FloatOrSeq = (0.5,) * 7
    effort_limit: _FloatOrSeq = (320.0, 320.0, 176.0, 176.0, 110.0, 40.0, 40.0)
    rotor_inertia: _FloatOrSeq = (0.0,) * 7
    gear_ratio: _FloatOrSeq = (1.0,) * 7

    _INERTIAL_FIELDS: ClassVar[tuple[str, ...]] = ("rotor_inertia",)
    _FRICTION_FIELDS: ClassVar[tuple[str, ...]] = ("damping",)

    def __post_init__(self) -> None:
        _fix_per_joint(self, "damping", 7, "nonnegative", "N m s/rad")
        _fix_per_joint(self, "effort_limit", 7, "positive", "N m")
        _fix_per_joint(self, "rotor_inertia", 7, "nonnegative", "kg m^2")
        _fix_per_joint(self, "gear_ratio", 7, "positive", "dimensionless")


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
        raise ValueError(
            f"params must be a FlexibleJointParams, got {type(params).__name__}"
        )
    k, i_m, i_l = params.stiffness, params.motor_inertia, params.link_inertia
    if clamped_motor:
        return math.sqrt(k / i_l)
    return math.sqrt(k * (i_m + i_l) / (i_m * i_l))


# --------------------------------------------------------------------------------------------
# The loaded-model record.


@dataclass(frozen=True)
class LoadedModel:
    """A model added to a plant.

    Args:
        instance: The model instance the parser created.
        name: The catalog name (one of :func:`model_names`).
        params: The parameters the plant was built with (for a control model from
            :func:`make_control_model`: the estimates, i.e. scaled masses and inertias).
    """

    instance: ModelInstanceIndex
    name: str
    params: ModelParams

    def end_effector_frame(self, plant: MultibodyPlant):
        """Return this model's ``end_effector`` frame in ``plant``."""
        return plant.GetFrameByName(END_EFFECTOR_FRAME, self.instance)


# --------------------------------------------------------------------------------------------
# XML editing.


def _fmt(x: float) -> str:
    return repr(float(x))


def _xyz(x: float, y: float = 0.0, z: float = 0.0) -> str:
    return f"{_fmt(x)} {_fmt(y)} {_fmt(z)}"


def _el(root: ET.Element, path: str) -> ET.Element:
    element = root.find(path)
    if element is None:
        raise ValueError(
            f"model file of robot {root.get('name')!r} has no element {path!r}; "
            f"was it edited? (models are read from {MODELS_DIR})"
        )
    return element


def _edit_joint(
    root: ET.Element,
    joint: str,
    *,
    damping: float | None = None,
    effort: float | None = None,
    lower: float | None = None,
    upper: float | None = None,
) -> None:
    j = _el(root, f"joint[@name='{joint}']")
    if damping is not None:
        _el(j, "dynamics").set("damping", _fmt(damping))
    for attr, value in (("effort", effort), ("lower", lower), ("upper", upper)):
        if value is not None:
            _el(j, "limit").set(attr, _fmt(value))


def _edit_inertial(
    root: ET.Element,
    link: str,
    *,
    mass: float | None = None,
    xyz: str | None = None,
    **moments: float,
) -> None:
    inertial = _el(root, f"link[@name='{link}']/inertial")
    if mass is not None:
        _el(inertial, "mass").set("value", _fmt(mass))
    if xyz is not None:
        _el(inertial, "origin").set("xyz", xyz)
    inertia = _el(inertial, "inertia")
    for name, value in moments.items():
        inertia.set(name, _fmt(value))


def _edit_actuator(root: ET.Element, joint: str, rotor_inertia: float, gear_ratio: float) -> None:
    """Write the motor's rotor inertia and gear ratio into the joint's transmission.

    Drake reads ``<drake:rotor_inertia>`` and ``<drake:gear_ratio>`` inside ``<actuator>``;
    ``<mechanicalReduction>`` stays 1 (Drake ignores it and warns on other values). Default
    values (0, 1) leave the file as it is.
    """
    if rotor_inertia == 0.0 and gear_ratio == 1.0:
        return
    transmission = next(
        (t for t in root.findall("transmission")
         if _el(t, "joint").get("name") == joint),
        None,
    )
    if transmission is None:
        raise ValueError(f"model file of robot {root.get('name')!r} has no transmission for {joint!r}")
    actuator = _el(transmission, "actuator")
    for tag, value in (("rotor_inertia", rotor_inertia), ("gear_ratio", gear_ratio)):
        element = actuator.find(f"{{{_DRAKE_NS}}}{tag}")
        if element is None:
            element = ET.SubElement(actuator, f"{{{_DRAKE_NS}}}{tag}")
        element.set("value", _fmt(value))


def _set_plane(root: ET.Element, plane: str) -> None:
    rpy = _PLANE_RPY[plane]
    _el(root, "joint[@name='world_to_base']/origin").set("rpy", _xyz(*rpy))


def _edit_prismatic(root: ET.Element, p: PrismaticParams) -> None:
    _edit_inertial(root, "mass", mass=p.mass)
    _edit_joint(root, "x", damping=p.damping, effort=p.effort_limit)
    _edit_actuator(root, "x", p.rotor_inertia, p.gear_ratio)


def _edit_two_link(root: ET.Element, p: TwoLinkParams) -> None:
    _set_plane(root, p.plane)
    for i, (mass, length) in enumerate(((p.m1, p.l1), (p.m2, p.l2)), start=1):
        link = f"link{i}"
        _edit_inertial(root, link, mass=mass, xyz=_xyz(length))
        rod = _el(root, f"link[@name='{link}']/visual[@name='{link}_rod']")
        _el(rod, "origin").set("xyz", _xyz(length / 2))
        _el(rod, "geometry/cylinder").set("length", _fmt(length))
        ball = _el(root, f"link[@name='{link}']/visual[@name='{link}_mass']")
        _el(ball, "origin").set("xyz", _xyz(length))
        _edit_joint(root, f"joint{i}", damping=p.damping[i - 1], effort=p.effort_limit[i - 1])
        _edit_actuator(root, f"joint{i}", p.rotor_inertia[i - 1], p.gear_ratio[i - 1])
    _el(root, "joint[@name='joint2']/origin").set("xyz", _xyz(p.l1))
    _el(root, f"frame[@name='{END_EFFECTOR_FRAME}']").set("xyz", _xyz(p.l2))


def _edit_rp(root: ET.Element, p: RPParams) -> None:
    _set_plane(root, p.plane)
    # Thin links along x: ixx = 0, iyy = izz keeps the rotational inertia physically valid.
    _edit_inertial(root, "link1", mass=p.m1, xyz=_xyz(p.l1), ixx=0.0, iyy=p.izz1, izz=p.izz1)
    _edit_inertial(root, "link2", mass=p.m2, xyz=_xyz(0.0), ixx=0.0, iyy=p.izz2, izz=p.izz2)
    _edit_joint(root, "joint1", damping=p.damping[0], effort=p.effort_limit[0])
    _edit_joint(
        root,
        "joint2",
        damping=p.damping[1],
        effort=p.effort_limit[1],
        lower=p.d2_min,
        upper=p.d2_max,
    )
    for i in (0, 1):
        _edit_actuator(root, f"joint{i + 1}", p.rotor_inertia[i], p.gear_ratio[i])


def _edit_flexible(root: ET.Element, p: FlexibleJointParams) -> None:
    # Balanced disks/bars about z: ixx = iyy = izz / 2.
    i_m, i_l = p.motor_inertia, p.link_inertia
    _edit_inertial(root, "rotor", ixx=i_m / 2, iyy=i_m / 2, izz=i_m)
    _edit_inertial(root, "link", ixx=i_l / 2, iyy=i_l / 2, izz=i_l)
    _edit_joint(root, "motor", effort=p.effort_limit)
    _edit_joint(root, "deflection", damping=p.damping)


def _edit_iiwa14(root: ET.Element, p: Iiwa14Params) -> None:
    for i, joint in enumerate(IIWA14_JOINTS):
        _edit_joint(root, joint, damping=p.damping[i], effort=p.effort_limit[i])
        _edit_actuator(root, joint, p.rotor_inertia[i], p.gear_ratio[i])


@dataclass(frozen=True)
class _Spec:
    params_type: type
    edit: Any


_CATALOG: dict[str, _Spec] = {
    "prismatic_1dof": _Spec(PrismaticParams, _edit_prismatic),
    "two_link_arm": _Spec(TwoLinkParams, _edit_two_link),
    "rp_arm": _Spec(RPParams, _edit_rp),
    "flexible_joint": _Spec(FlexibleJointParams, _edit_flexible),
    "iiwa14": _Spec(Iiwa14Params, _edit_iiwa14),
}

_DRAKE_NS = "http://drake.mit.edu"
ET.register_namespace("drake", _DRAKE_NS)


# --------------------------------------------------------------------------------------------
# Catalog.


def model_names() -> tuple[str, ...]:
    """Return the names of the shipped models."""
    return tuple(_CATALOG)


def _spec(name: str) -> _Spec:
    try:
        return _CATALOG[name]
    except (KeyError, TypeError):
        raise ValueError(
            f"unknown model {name!r}; the models are: {', '.join(model_names())}"
        ) from None


def model_path(name: str) -> Path:
    """Return the path of a model's URDF file (holding its default parameters).

    Args:
        name: One of :func:`model_names`.

    Raises:
        ValueError: ``name`` is not a model.
    """
    _spec(name)
    return MODELS_DIR / f"{name}.urdf"


def default_params(name: str) -> ModelParams:
    """Return a model's default parameters (those its file holds)."""
    return _spec(name).params_type()


def _param_fields(params_type: type) -> tuple[str, ...]:
    return tuple(f.name for f in dataclasses.fields(params_type))


def _resolve_params(name: str, params: ModelParams | None, overrides: dict[str, Any]):
    spec = _spec(name)
    if params is None:
        params = spec.params_type()
    elif not isinstance(params, spec.params_type):
        raise ValueError(
            f"params for model {name!r} must be a {spec.params_type.__name__}, "
            f"got {type(params).__name__}"
        )
    valid = _param_fields(spec.params_type)
    for key in overrides:
        if key not in valid:
            raise ValueError(
                f"unknown override {key!r} for model {name!r}; valid keys: {', '.join(valid)}"
            )
    return dataclasses.replace(params, **overrides) if overrides else params


def model_urdf(name: str, *, params: ModelParams | None = None, **overrides: Any) -> str:
    """Return a model's URDF text with parameters applied (what :func:`add_model` parses).

    Args:
        name: One of :func:`model_names`.
        params: Base parameters (default: the model's defaults).
        **overrides: Fields of the model's parameter class to change.

    Raises:
        ValueError: Unknown model, unknown override key, or invalid parameter value.
    """
    p = _resolve_params(name, params, overrides)
    return _urdf_text(name, p)


def _urdf_text(name: str, params: ModelParams) -> str:
    root = ET.fromstring(model_path(name).read_text())
    _CATALOG[name].edit(root, params)
    return ET.tostring(root, encoding="unicode")


def scale_inertias_in_urdf(text: str, scale: float) -> str:
    """Scale every mass and rotational inertia in URDF text by ``scale``.

    Multiplies each ``<inertial>``'s ``<mass value>`` and ``<inertia>`` moments and products
    (ixx, ixy, ixz, iyy, iyz, izz), and each ``<drake:rotor_inertia value>``. Centres of mass
    are unchanged, so M(q) and g(q) scale by ``scale`` exactly. XML comments are dropped.

    Args:
        text: URDF text.
        scale: Positive finite factor.

    Returns:
        The edited URDF text.

    Raises:
        ValueError: ``scale`` is not positive and finite, or ``text`` is not XML.
    """
    s = _check_number("scale_inertias_in_urdf", "scale", scale, "positive", "dimensionless")
    try:
        root = ET.fromstring(text)
    except ET.ParseError as e:
        raise ValueError(f"scale_inertias_in_urdf: text is not valid XML: {e}") from None
    for inertial in root.iter("inertial"):
        for mass in inertial.iter("mass"):
            mass.set("value", _fmt(float(mass.get("value", "0")) * s))
        for inertia in inertial.iter("inertia"):
            for key in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"):
                if key in inertia.attrib:
                    inertia.set(key, _fmt(float(inertia.get(key)) * s))
    for rotor in root.iter(f"{{{_DRAKE_NS}}}rotor_inertia"):
        rotor.set("value", _fmt(float(rotor.get("value", "0")) * s))
    return ET.tostring(root, encoding="unicode")


def _scaled_params(params: ModelParams, mass_scale: float, include_damping: bool):
    def scaled(value):
        if isinstance(value, tuple):
            return tuple(x * mass_scale for x in value)
        return value * mass_scale

    changes: dict[str, Any] = {f: scaled(getattr(params, f)) for f in type(params)._INERTIAL_FIELDS}
    if not include_damping:
        for f in type(params)._FRICTION_FIELDS:
            value = getattr(params, f)
            changes[f] = tuple(0.0 for _ in value) if isinstance(value, tuple) else 0.0
    return dataclasses.replace(params, **changes)


# --------------------------------------------------------------------------------------------
# Loaders.


def _add(
    plant: MultibodyPlant,
    name: str,
    params: ModelParams,
    parser: Parser | None,
    mass_scale: float = 1.0,
) -> LoadedModel:
    if plant.is_finalized():
        raise ValueError(f"plant must not be finalized to add model {name!r}")
    if parser is None:
        parser = Parser(plant)
    elif parser.plant() is not plant:
        raise ValueError("parser must be a Parser of the given plant (parser.plant() is plant)")
    package_map = parser.package_map()
    if not package_map.Contains(PACKAGE_NAME):
        package_map.AddPackageXml(str(MODELS_DIR / "package.xml"))

    text = _urdf_text(name, params)
    if mass_scale != 1.0:
        text = scale_inertias_in_urdf(text, mass_scale)
    root = ET.fromstring(text)
    (instance,) = parser.AddModelsFromString(text, "urdf")

    # Weld the root link if the file does not attach the model to the world itself.
    joints = root.findall("joint")  # not the <joint> references inside <transmission>
    if "world" not in {_el(j, "parent").get("link") for j in joints}:
        children = {_el(j, "child").get("link") for j in joints}
        links = [link.get("name") for link in root.findall("link")]
        base = next(link for link in links if link not in children)
        plant.WeldFrames(plant.world_frame(), plant.GetFrameByName(base, instance))

    if isinstance(params, PrismaticParams) and params.stiffness > 0.0:
        joint = plant.GetJointByName("x", instance)
        plant.AddForceElement(PrismaticSpring(joint, params.spring_reference, params.stiffness))
    elif isinstance(params, FlexibleJointParams):
        joint = plant.GetJointByName("deflection", instance)
        plant.AddForceElement(RevoluteSpring(joint, 0.0, params.stiffness))
    elif isinstance(params, RPParams):
        plant.GetJointByName("joint2", instance).set_default_translation(
            0.5 * (params.d2_min + params.d2_max)
        )
    return LoadedModel(instance=instance, name=name, params=params)


def add_model(
    plant: MultibodyPlant,
    name: str,
    *,
    parser: Parser | None = None,
    params: ModelParams | None = None,
    **overrides: Any,
) -> LoadedModel:
    """Add one of the chapter's robots to an unfinalized plant.

    Reads the model's URDF file, applies ``params``/``overrides`` by editing its XML text,
    parses it with ``parser.AddModelsFromString`` (after registering the ``drake_manip``
    package on the parser's package map), welds it to the world, and adds the model's spring
    force elements (``PrismaticSpring`` for ``prismatic_1dof`` with ``stiffness > 0``,
    ``RevoluteSpring`` for ``flexible_joint``). The plant is not finalized.

    Args:
        plant: The plant to add to; registered with a SceneGraph, the visuals are added too.
        name: One of :func:`model_names`.
        parser: A Parser of ``plant`` to use (e.g. one with a model name prefix or
            auto-renaming, to add the same model twice); default ``Parser(plant)``.
        params: Base parameters (default: the model's defaults).
        **overrides: Fields of the model's parameter class to change, e.g. ``m2=1.5``.

    Returns:
        The model instance, name and parameters.

    Raises:
        ValueError: Unknown model (the message lists the models), unknown override key
            (the message lists the valid keys), invalid parameter value, finalized plant, or a
            parser of another plant.
    """
    p = _resolve_params(name, params, overrides)
    return _add(plant, name, p, parser)


def make_plant(
    name: str, *, time_step: float = 0.0, params: ModelParams | None = None, **overrides: Any
) -> tuple[MultibodyPlant, LoadedModel]:
    """Build a standalone finalized MultibodyPlant holding one model (no SceneGraph).

    This is what a controller takes as its control model.

    Args:
        name: One of :func:`model_names`.
        time_step: 0 for a continuous plant, > 0 for a discrete one, s.
        params: Base parameters (default: the model's defaults).
        **overrides: Fields of the model's parameter class to change.

    Returns:
        ``(plant, loaded_model)``.

    Raises:
        ValueError: As :func:`add_model`, or a negative ``time_step``.
    """
    dt = _check_number("make_plant", "time_step", time_step, "nonnegative", "s")
    p = _resolve_params(name, params, overrides)
    plant = MultibodyPlant(time_step=dt)
    loaded = _add(plant, name, p, None)
    plant.Finalize()
    return plant, loaded


def make_control_model(
    name: str,
    *,
    mass_scale: float = 1.0,
    include_damping: bool = True,
    params: ModelParams | None = None,
    **overrides: Any,
) -> tuple[MultibodyPlant, LoadedModel]:
    """Build a continuous finalized plant whose estimates differ from the true model.

    Every mass and rotational inertia in the model (:func:`scale_inertias_in_urdf`) is
    multiplied by ``mass_scale``, so the controller's M^ = mass_scale M and g^ = mass_scale g:
    the estimation errors of (7.65). The returned parameters are the estimates (their masses
    and inertias scaled, friction zeroed if dropped). Springs are kept.

    Args:
        name: One of :func:`model_names`.
        mass_scale: Positive factor on every mass and rotational inertia.
        include_damping: False drops the friction estimates: viscous joint damping (and, for
            ``prismatic_1dof``, the recorded Coulomb friction) become 0.
        params: Base (true) parameters (default: the model's defaults).
        **overrides: Fields of the model's parameter class to change, before scaling.

    Returns:
        ``(plant, loaded_model)``.

    Raises:
        ValueError: As :func:`add_model`, or a non-positive ``mass_scale``.
    """
    s = _check_number("make_control_model", "mass_scale", mass_scale, "positive", "dimensionless")
    p = _resolve_params(name, params, overrides)
    # Friction is dropped in the parameters the file is built from; masses are scaled in the
    # URDF text (every mass in the file, including ones no parameter names).
    unscaled = _scaled_params(p, 1.0, bool(include_damping))
    plant = MultibodyPlant(time_step=0.0)
    loaded = _add(plant, name, unscaled, None, mass_scale=s)
    plant.Finalize()
    estimates = _scaled_params(unscaled, s, True)
    return plant, dataclasses.replace(loaded, params=estimates)


def add_model_to_builder(
    builder,
    name: str,
    *,
    time_step: float = 0.0,
    params: ModelParams | None = None,
    **overrides: Any,
):
    """Add a plant and SceneGraph holding one model to a DiagramBuilder, finalized.

    Uses ``AddMultibodyPlantSceneGraph``; the plant system keeps its default name ``"plant"``
    and the visual geometry is registered (for Meshcat).

    Args:
        builder: A ``DiagramBuilder``.
        name: One of :func:`model_names`.
        time_step: 0 for a continuous plant, > 0 for a discrete one, s.
        params: Base parameters (default: the model's defaults).
        **overrides: Fields of the model's parameter class to change.

    Returns:
        ``(plant, scene_graph, loaded_model)``.

    Raises:
        ValueError: As :func:`make_plant`.
    """
    dt = _check_number("add_model_to_builder", "time_step", time_step, "nonnegative", "s")
    p = _resolve_params(name, params, overrides)
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=dt)
    loaded = _add(plant, name, p, None)
    plant.Finalize()
    return plant, scene_graph, loaded
