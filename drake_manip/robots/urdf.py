# URDF writing: the model files' location and the edits that apply a model's parameters to its XML text.
"""URDF writing for the model catalogue.

The models are URDF files in the repository's ``models/`` directory (the ROS package
``drake_manip`` of ``models/package.xml``) holding the default parameters. A model's parameters
are applied by editing the file's XML text (``xml.etree.ElementTree``) before parsing, so no
parameter ever needs the files to change. Planar arms are drawn in their ``base`` x-y plane; the
fixed joint ``world_to_base`` is rotated by rpy = (pi/2, 0, 0) for ``plane="vertical"`` (the world
x-z plane). A motor's rotor inertia and gear ratio are written as ``<drake:rotor_inertia>`` and
``<drake:gear_ratio>`` in the transmission's ``<actuator>``, so the plant adds eta^2 I_m to the
diagonal of M(q) (7.50).

Example::

    text = model_urdf("two_link_arm", l1=0.25)          # via the catalogue
    heavier = scale_inertias_in_urdf(text, 1.2)
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

from .._checks import ArgumentTypeError, check_positive
from .parameters import (IIWA14_JOINTS, FlexibleJointParams, Iiwa14Params, ModelParams, PrismaticParams,
                         RPParams, TwoLinkParams)

__all__ = [
    "END_EFFECTOR_FRAME",
    "MODELS_DIR",
    "PACKAGE_NAME",
    "apply_params",
    "base_link_to_weld",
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


_PLANE_RPY = {"vertical": (math.pi / 2, 0.0, 0.0), "horizontal": (0.0, 0.0, 0.0)}

_DRAKE_NS = "http://drake.mit.edu"
ET.register_namespace("drake", _DRAKE_NS)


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


_EDITORS = {
    PrismaticParams: _edit_prismatic,
    TwoLinkParams: _edit_two_link,
    RPParams: _edit_rp,
    FlexibleJointParams: _edit_flexible,
    Iiwa14Params: _edit_iiwa14,
}


def apply_params(text: str, params: ModelParams) -> str:
    """Return a model file's URDF text with ``params`` written into it.

    Args:
        text: The model's URDF text (its file's contents).
        params: The model's parameters, e.g. a :class:`TwoLinkParams`.

    Raises:
        ValueError: ``params`` is not a model parameter class, or the file lacks an element
            the parameters are written to.
    """
    try:
        edit = _EDITORS[type(params)]
    except KeyError:
        raise ArgumentTypeError(f"params must be a model parameter class, got {type(params).__name__}") from None
    root = _parse(text, "apply_params")
    edit(root, params)
    return ET.tostring(root, encoding="unicode")


def base_link_to_weld(text: str) -> str | None:
    """The root link of a URDF model to weld to the world, or None if the file attaches itself.

    Args:
        text: URDF text.
    """
    root = _parse(text, "base_link_to_weld")
    joints = root.findall("joint")  # not the <joint> references inside <transmission>
    if "world" in {_el(j, "parent").get("link") for j in joints}:
        return None
    children = {_el(j, "child").get("link") for j in joints}
    links = [link.get("name") for link in root.findall("link")]
    return next(link for link in links if link not in children)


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
    s = check_positive("scale", scale, owner="scale_inertias_in_urdf")
    root = _parse(text, "scale_inertias_in_urdf")

    def scaled(value: str) -> str:
        product = float(value) * s
        if not math.isfinite(product) or (product == 0.0 and float(value) != 0.0):
            raise ValueError(f"scale_inertias_in_urdf.scale = {s!r} takes the file's mass or inertia "
                             f"{value} out of the float range (to {product!r})")
        return _fmt(product)

    for inertial in root.iter("inertial"):
        for mass in inertial.iter("mass"):
            mass.set("value", scaled(mass.get("value", "0")))
        for inertia in inertial.iter("inertia"):
            for key in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"):
                if key in inertia.attrib:
                    inertia.set(key, scaled(inertia.get(key)))
    for rotor in root.iter(f"{{{_DRAKE_NS}}}rotor_inertia"):
        rotor.set("value", scaled(rotor.get("value", "0")))
    return ET.tostring(root, encoding="unicode")


def _parse(text, owner: str) -> ET.Element:
    """The root element of URDF ``text``, or a named error for text that is not XML."""
    if not isinstance(text, str):
        raise ArgumentTypeError(f"{owner}.text must be URDF text (a str), got {type(text).__name__}")
    try:
        return ET.fromstring(text)
    except ET.ParseError as e:
        raise ValueError(f"{owner}: text is not valid XML: {e}") from None

