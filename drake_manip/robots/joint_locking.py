# Joints of a user's robot file locked at a value (rewritten as fixed joints), free joints welded, and the constraints (mimic joints) a file asks for.
"""Edits of a robot file's joints before Drake parses it.

- Locking: a URDF joint locked at ``q`` becomes ``type="fixed"`` with its origin
  moved by ``q`` along its axis, ``X_PC = X_PJ(origin) X_JC(q)``: a rotation
  ``R(axis, q)`` for a revolute or continuous joint, a translation ``q axis`` for a
  prismatic one. The plant then has neither a degree of freedom nor a constraint
  for it, and its ``<transmission>`` goes too. A joint whose ``<mimic>`` leader
  is locked is locked at the mimic relation's value ``multiplier q + offset``. An
  SDF joint can be locked at 0 (its link poses are given at q = 0).
- A URDF ``type="floating"`` joint from ``world`` becomes a fixed joint (the
  base welded at the joint's origin); a floating joint between two links is
  refused: a free body cannot be actuated.
- :func:`constrained_joints` lists the joint couplings a file asks for
  (``<mimic>``: Drake's coupler constraints; ``drake:*_constraint`` elements), which
  only a discrete plant with a SAP-family contact approximation can simulate.

Example::

    locked = lock_joints(root, lines, "urdf", {"panda_finger_joint1": 0.02}, path)
    # {'panda_finger_joint1': 0.02, 'panda_finger_joint2': 0.02}
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from .._checks import check_number
from .urdf_sources import cite, local_name

__all__ = ["LOCKABLE_TYPES", "constrained_joints", "file_joints", "lock_joints", "weld_floating_joints"]

LOCKABLE_TYPES = ("revolute", "continuous", "prismatic")
"""Joint types that can be locked at a value."""

_MOTION_CHILDREN = ("axis", "limit", "dynamics", "mimic", "safety_controller", "calibration")


def file_joints(root, file_type: str) -> dict:
    """The file's joints: name to element, in file order.

    Args:
        root: The file's XML tree.
        file_type: ``"urdf"`` or ``"sdf"``.
    """
    model = root
    if file_type == "sdf":
        model = root.find("model") if local_name(root.tag) == "sdf" else root
    if model is None:
        return {}
    return {j.get("name"): j for j in model.iter() if local_name(j.tag) == "joint"
            and j.get("name") is not None and j.get("type") is not None}


def _floats(text: str | None, default, path, lines, element, what) -> np.ndarray:
    if text is None:
        return np.array(default, dtype=float)
    try:
        values = np.array([float(v) for v in text.split()])
    except ValueError:
        raise ValueError(f"{cite(path, lines, element)}: {what} must be numbers, got {text!r}") from None
    if values.shape != (len(default),) or not np.all(np.isfinite(values)):
        raise ValueError(f"{cite(path, lines, element)}: {what} must be {len(default)} finite numbers, "
                         f"got {text!r}")
    return values


def _mimic(joint):
    for element in joint.iter():
        if local_name(element.tag) == "mimic" and element.get("joint"):
            return element
    return None


def _limits(joint) -> tuple[float, float]:
    if joint.get("type") == "continuous":
        return -math.inf, math.inf
    limit = joint.find("limit")
    if limit is None:
        limit = joint.find("axis/limit")
        if limit is not None:
            lower, upper = limit.findtext("lower"), limit.findtext("upper")
            return (float(lower) if lower else -math.inf, float(upper) if upper else math.inf)
        return -math.inf, math.inf
    lower, upper = limit.get("lower"), limit.get("upper")
    return (float(lower) if lower is not None else -math.inf,
            float(upper) if upper is not None else math.inf)


def _lock_targets(joints, locks, path, lines) -> dict:
    """The requested locks plus the mimic followers of locked leaders, at their values."""
    targets = dict(locks)
    changed = True
    while changed:
        changed = False
        for name, joint in joints.items():
            mimic = _mimic(joint)
            if name in targets or mimic is None or mimic.get("joint") not in targets:
                continue
            multiplier = float(mimic.get("multiplier", "1"))
            offset = float(mimic.get("offset", "0"))
            targets[name] = multiplier * targets[mimic.get("joint")] + offset
            changed = True
    for name, value in targets.items():
        lower, upper = _limits(joints[name])
        if not lower <= value <= upper:
            how = "" if name in locks else f" (mimic of {_mimic(joints[name]).get('joint')!r})"
            raise ValueError(f"lock_joints[{name!r}] must lie within the joint's limits [{lower!r}, "
                             f"{upper!r}] ({cite(path, lines, joints[name])}), got {value!r}{how}")
    return targets


def _fix_urdf_joint(joint, value, path, lines):
    origin = joint.find("origin")
    if origin is None:
        origin = ET.SubElement(joint, "origin")
    xyz = _floats(origin.get("xyz"), (0.0, 0.0, 0.0), path, lines, joint, "origin xyz")
    rpy = _floats(origin.get("rpy"), (0.0, 0.0, 0.0), path, lines, joint, "origin rpy")
    axis_element = joint.find("axis")
    axis = _floats(axis_element.get("xyz") if axis_element is not None else None, (1.0, 0.0, 0.0),
                   path, lines, joint, "axis xyz")
    if np.linalg.norm(axis) == 0.0:
        raise ValueError(f"{cite(path, lines, joint)}: joint {joint.get('name')!r} has a zero axis")
    axis = axis / np.linalg.norm(axis)
    X_PJ = RigidTransform(RollPitchYaw(rpy), xyz)
    if joint.get("type") == "prismatic":
        X_JC = RigidTransform(value * axis)
    else:
        X_JC = RigidTransform(RotationMatrix(AngleAxis(value, axis)), np.zeros(3))
    X_PC = X_PJ @ X_JC
    origin.set("xyz", " ".join(repr(float(v)) for v in X_PC.translation()))
    origin.set("rpy", " ".join(repr(float(v)) for v in RollPitchYaw(X_PC.rotation()).vector()))
    joint.set("type", "fixed")
    for child in list(joint):
        if local_name(child.tag) in _MOTION_CHILDREN:
            joint.remove(child)


def _fix_sdf_joint(joint):
    joint.set("type", "fixed")
    for child in list(joint):
        if local_name(child.tag) in ("axis", "axis2"):
            joint.remove(child)


def lock_joints(root, lines, file_type: str, locks, path) -> dict:
    """Rewrites the locked joints (and mimic followers of locked leaders) as fixed joints.

    Args:
        root: The file's XML tree (edited in place).
        lines: Its line table (:func:`~drake_manip.robots.urdf_sources.read_source`).
        file_type: ``"urdf"`` or ``"sdf"``.
        locks: Mapping of joint name to its locked value [rad or m].
        path: The file, for messages.

    Returns:
        Every joint locked, name to value (the mimic followers included).

    Raises:
        ValueError: A name that is not a joint of the file (the message lists them), a
            joint that is not revolute, continuous or prismatic, a value outside the
            joint's limits, or an SDF joint locked away from 0.
    """
    if not hasattr(locks, "items"):
        raise ValueError(f"lock_joints must be a mapping of joint name to value, got {locks!r}")
    joints = file_joints(root, file_type)
    checked = {}
    for name, value in locks.items():
        if name not in joints:
            raise ValueError(f"lock_joints names {name!r}, which is not a joint of {path}; "
                             f"its joints are {list(joints)}")
        if joints[name].get("type") not in LOCKABLE_TYPES:
            raise ValueError(f"lock_joints[{name!r}]: joint {name!r} is {joints[name].get('type')!r} "
                             f"({cite(path, lines, joints[name])}); only {LOCKABLE_TYPES} joints can be locked")
        checked[name] = check_number(f"lock_joints[{name!r}]", value, unit="rad or m")
    targets = _lock_targets(joints, checked, path, lines)
    for name, value in targets.items():
        if file_type == "urdf":
            _fix_urdf_joint(joints[name], value, path, lines)
        elif value == 0.0:
            _fix_sdf_joint(joints[name])
        else:
            raise ValueError(f"lock_joints[{name!r}] must be 0 for an SDF file (its link poses are "
                             f"given at q = 0), got {value!r}")
    for transmission in [t for t in root if local_name(t.tag) == "transmission"]:
        names = {j.get("name") for j in transmission.iter() if local_name(j.tag) == "joint"}
        if names & set(targets):
            root.remove(transmission)
    return targets


def weld_floating_joints(root, lines, file_type: str, weld_base: bool, path) -> str | None:
    """Rewrites a URDF floating joint from ``world`` as a fixed joint; returns the welded link.

    Args:
        root: The file's XML tree (edited in place).
        lines: Its line table.
        file_type: ``"urdf"`` or ``"sdf"``.
        weld_base: Whether a free base may be welded to the world.
        path: The file, for messages.

    Raises:
        ValueError: A floating joint between two links, or one from ``world`` with
            ``weld_base=False``.
    """
    if file_type != "urdf":
        return None
    welded = None
    for name, joint in file_joints(root, file_type).items():
        if joint.get("type") != "floating":
            continue
        parent = joint.find("parent")
        child = joint.find("child")
        parent = parent.get("link") if parent is not None else None
        child = child.get("link") if child is not None else None
        if parent != "world" or not weld_base:
            raise ValueError(
                f"{cite(path, lines, joint)}: joint {name!r} is a floating joint (6 degrees of freedom) "
                f"between {parent!r} and {child!r}; a free body cannot be actuated by joint torques. "
                "Make it a fixed joint" + ("" if parent != "world" else ", or pass weld_base=True"))
        joint.set("type", "fixed")
        welded = child
    return welded


def constrained_joints(root, file_type: str) -> list[str]:
    """The couplings a file asks for, one description each (mimic joints, closed chains).

    Args:
        root: The file's (edited) XML tree.
        file_type: ``"urdf"`` or ``"sdf"``.
    """
    found = []
    for name, joint in file_joints(root, file_type).items():
        mimic = _mimic(joint)
        if mimic is not None and joint.get("type") != "fixed":
            found.append(f"{name!r} mimics {mimic.get('joint')!r}")
    for element in root.iter():
        if element.tag.startswith("drake:") and element.tag.endswith("_constraint"):
            bodies = [e.get("name") or (e.text or "").strip() for e in element
                      if "_body_" in local_name(e.tag)]
            found.append(f"a closed chain ({element.tag} between links {', '.join(map(repr, bodies))})")
    return found
