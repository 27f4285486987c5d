# Loading a user's own arm (URDF or SDF, e.g. a vendor's file) into a MultibodyPlant ready for control.
"""Load any fully actuated arm a user brings, for control.

Vendor robot descriptions are written for ROS tools, and their habits stop
Drake from controlling them as they are:

- no ``<transmission>`` elements, so Drake creates no actuators and the plant
  has no ``actuation`` input to drive;
- visual and collision meshes Drake cannot use (STL or COLLADA collision
  meshes; STL visuals, which Meshcat does not draw), or ``package://`` URIs of
  ROS packages that are not installed here, or whose name differs from what the
  package's ``package.xml`` declares;
- a root link left free (a floating base, or an explicit ``floating`` joint from
  ``world``) where the arm is bolted down;
- gripper fingers coupled by ``<mimic>`` (coupler constraints, which a continuous
  plant cannot simulate), and materials defined twice.

:func:`add_user_robot` edits the file's XML before parsing, keeping every
element on its line so that Drake's messages cite the user's file and line: it
locks the joints named in ``lock_joints`` (fixed joints at the given values, see
:mod:`~drake_manip.robots.joint_locking`), drops the geometry Drake cannot read
(``geometry="readable"``, the default) or all geometry (``geometry="none"``: a
dynamics-only load, enough for a control model), makes the remaining mesh paths
absolute (``package://`` resolved as :class:`~drake_manip.robots.urdf_sources.PackageResolver`
says), keeps the first definition of a material defined twice (with a warning),
and after parsing adds an actuator ``<joint>_actuator`` to every
single-degree-of-freedom joint that has none (its effort limit taken from the
file's ``<limit effort>`` / ``<effort>``, else ``default_effort_limit``) and welds
a free root link to the world. A file with coupled joints is refused on a plant
that cannot simulate the coupling. The inertial parameters are untouched (a
negative mass is refused), unless ``mass_scale`` multiplies every mass and
rotational inertia (a control model with estimation errors, 7.65).

Example::

    plant, robot = make_user_plant("ur5.urdf")           # dynamics only, continuous
    arm, panda = make_user_plant("panda.urdf", lock_joints={"panda_finger_joint1": 0.02})
    print(robot.added_actuators, robot.dropped_geometry)
    controller = OperationalSpaceController(plant, OperationalTask.pose(frame="tool0"), omega=10)
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, DiscreteContactApproximation, MultibodyPlant
from pydrake.systems.framework import DiagramBuilder

from .._checks import ArgumentTypeError, check_choice, check_nonnegative, check_period, check_positive
from .frame_names import find_frame
from .geometry_edits import COLLISION_MESH_EXTENSIONS, GEOMETRY_MODES, VISUAL_MESH_EXTENSIONS, edit_geometry
from .joint_locking import constrained_joints, weld_floating_joints
from .joint_locking import lock_joints as _lock_joints
from .urdf_sources import (PackageResolver, UserRobotWarning, check_masses, local_name,
                           merge_duplicate_materials, parse_models, read_source, write_source)

__all__ = [
    "COLLISION_MESH_EXTENSIONS",
    "GEOMETRY_MODES",
    "UserRobot",
    "UserRobotWarning",
    "VISUAL_MESH_EXTENSIONS",
    "add_user_robot",
    "add_user_robot_to_builder",
    "make_user_plant",
]

_SAP_APPROXIMATIONS = (DiscreteContactApproximation.kSap, DiscreteContactApproximation.kSimilar,
                       DiscreteContactApproximation.kLagged)
_INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


@dataclass(frozen=True)
class UserRobot:
    """A user's robot added to a plant.

    Args:
        instance: The model instance the parser created.
        name: Its model instance name.
        path: The file it came from.
        added_actuators: Names of the actuators added (joints without a transmission).
        dropped_geometry: One line per visual or collision element left out, with the reason.
        welded_base: Name of the root link welded to the world, or None.
        locked_joints: The joints locked (fixed in the model), name to value [rad, m].
    """

    instance: object
    name: str
    path: Path
    added_actuators: tuple
    dropped_geometry: tuple
    welded_base: str | None
    locked_joints: dict = field(default_factory=dict)

    def frame(self, plant, name: str):
        """The frame (or body frame) called ``name`` in this model instance.

        Args:
            plant: The plant the robot was added to.
            name: The frame's name.

        Raises:
            ValueError: No such frame; the message lists the model's frames.
        """
        return find_frame(plant, name, instance=self.instance, where=f"in robot {self.name!r}")


def _check_time_step(time_step, owner) -> float:
    """0 (a continuous plant) or a discrete step of at least MIN_PERIOD."""
    dt = check_nonnegative("time_step", time_step, unit="s", owner=owner)
    return 0.0 if dt == 0.0 else check_period("time_step", dt, owner=owner)


def _check_flag(name, value) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise ArgumentTypeError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def _check_path(path) -> Path:
    if not isinstance(path, (str, os.PathLike)) or isinstance(path, bytes):
        raise ArgumentTypeError(f"path must be a file path (str or os.PathLike) of a .urdf or .sdf file, "
                                f"got {path!r}")
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"path must be an existing URDF or SDF file, got {str(path)!r}")
    return path


def _file_type(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix == ".xacro":
        raise ValueError(f"path must be a .urdf or .sdf file, got the xacro macro file {str(path)!r}: "
                         f"expand it first (xacro {path.name} > {path.stem.removesuffix('.urdf')}.urdf)")
    if suffix not in (".urdf", ".sdf"):
        raise ValueError(f"path must be a .urdf or .sdf file, got {str(path)!r}")
    return suffix[1:]


def _check_root(root, file_type, path):
    expected = ("robot",) if file_type == "urdf" else ("sdf",)
    if local_name(root.tag) not in expected:
        raise ValueError(f"path {str(path)!r} is not a {file_type.upper()} file: its root element is "
                         f"<{root.tag}>, not <{expected[0]}>")


def _check_package_map(package_map) -> dict:
    if package_map is None:
        return {}
    if not hasattr(package_map, "items"):
        raise ValueError(f"package_map must be a mapping of package name to folder, got {package_map!r}")
    for name, folder in package_map.items():
        if not isinstance(name, str) or not name or "/" in name:
            raise ValueError(f"package_map keys must be package names, got {name!r}")
        if not isinstance(folder, (str, os.PathLike)) or not Path(folder).is_dir():
            raise ValueError(f"package_map[{name!r}] must be an existing folder, got {folder!r}")
    return dict(package_map)


def _scale_inertias(root, scale):
    for inertial in root.iter():
        if local_name(inertial.tag) != "inertial":
            continue
        for element in inertial.iter():
            tag = local_name(element.tag)
            if tag == "mass":
                if element.get("value") is not None:
                    element.set("value", repr(float(element.get("value")) * scale))
                elif element.text:
                    element.text = repr(float(element.text) * scale)
            elif tag == "inertia":
                for key in _INERTIA_KEYS:
                    if key in element.attrib:
                        element.set(key, repr(float(element.get(key)) * scale))
            elif tag in _INERTIA_KEYS and element.text:
                element.text = repr(float(element.text) * scale)
    for element in [e for e in root.iter() if e.tag.startswith("drake:") and local_name(e.tag) == "rotor_inertia"]:
        element.set("value", repr(float(element.get("value", "0")) * scale))


def _effort_limits(root, file_type) -> dict:
    limits = {}
    for joint in root.iter():
        if local_name(joint.tag) != "joint" or joint.get("name") is None:
            continue
        value = None
        if file_type == "urdf":
            limit = joint.find("limit")
            if limit is not None and limit.get("effort") is not None:
                value = float(limit.get("effort"))
        else:
            effort = joint.find("axis/limit/effort")
            if effort is not None and effort.text:
                value = float(effort.text)
        if value is not None and value > 0.0 and math.isfinite(value):
            limits[joint.get("name")] = value
    return limits


def _root_link(root, file_type):
    """The link no joint has as child, if the file does not attach the model to the world."""
    if file_type == "urdf":
        model = root
        joints = [j for j in model.findall("joint")]
        parents = {j.find("parent").get("link") for j in joints if j.find("parent") is not None}
        children = {j.find("child").get("link") for j in joints if j.find("child") is not None}
        links = [link.get("name") for link in model.findall("link")]
    else:
        model = root.find("model") if local_name(root.tag) == "sdf" else root
        if model is None:
            return None
        joints = model.findall("joint")
        parents = {(j.findtext("parent") or "").strip() for j in joints}
        children = {(j.findtext("child") or "").strip() for j in joints}
        links = [link.get("name") for link in model.findall("link")]
    if "world" in parents:
        return None
    free = [name for name in links if name not in children and name != "world"]
    return free[0] if len(free) == 1 else None


def _check_constraints(plant, couplings, path):
    """Refuses couplings the plant cannot simulate, naming the joints and the two remedies."""
    if not couplings:
        return
    if plant.time_step() == 0.0:
        reason = "a continuous plant (time_step=0) does not support constraints"
    elif plant.get_discrete_contact_approximation() not in _SAP_APPROXIMATIONS:
        reason = ("a discrete plant with the TAMSI contact approximation does not support constraints "
                  "(it needs kSap, kSimilar or kLagged)")
    else:
        return
    leaders = [c.split(" mimics ")[1].strip("'") for c in couplings if " mimics " in c]
    example = ", ".join(f"{name!r}: 0.0" for name in dict.fromkeys(leaders))
    discrete = ("a discrete plant (time_step > 0, e.g. 1e-3, whose default contact approximation "
                "kLagged supports them)")
    remedies = (f"Either lock the joints (lock_joints={{{example}}}) or use {discrete}" if leaders
                else f"Use {discrete}")
    raise ValueError(f"{path} couples joints ({'; '.join(couplings)}), and {reason}. {remedies}")


def add_user_robot(plant, path, *, parser=None, geometry="readable", add_actuators=True,
                   weld_base=True, mass_scale=1.0, default_effort_limit=math.inf, lock_joints=None,
                   package_map=None) -> UserRobot:
    """Adds a user's URDF or SDF arm to an unfinalized plant, ready for control.

    Drake's warnings about the file become :class:`UserRobotWarning` and its errors
    ``ValueError``, both citing the user's file and line.

    Args:
        plant: An unfinalized MultibodyPlant (registered with a SceneGraph for visuals).
        path: The .urdf or .sdf file.
        parser: A Parser of ``plant`` whose package map resolves the file's
            ``package://`` URIs (default: a new Parser).
        geometry: ``"readable"`` (drop meshes Drake cannot read or find),
            ``"none"`` (dynamics only: drop every visual and collision), or
            ``"keep"`` (keep every visual and collision; resolvable URIs made absolute).
        add_actuators: Add ``<joint>_actuator`` to every 1-DOF joint without one.
        weld_base: Weld the root link to the world when the file leaves it free
            (a URDF ``floating`` joint from ``world`` is made fixed).
        mass_scale: Factor on every mass and rotational inertia (> 0).
        default_effort_limit: Effort limit of an added actuator whose joint has none
            (> 0 or ``math.inf``) [N m, N].
        lock_joints: Mapping of joint name to the value it is locked at [rad, m]; those
            joints (and the mimic followers of locked leaders) become fixed joints.
        package_map: Mapping of package name to folder for ``package://`` URIs,
            consulted before the parser's package map and the package folders around
            the file.

    Returns:
        A :class:`UserRobot`.

    Raises:
        TypeError: ``plant``, ``path`` or ``parser`` of the wrong type, or a flag that is not a bool.
        ValueError: A missing file, a wrong suffix, root element or geometry mode, a
            finalized plant, a negative mass, an unknown or out-of-range locked joint,
            joint couplings (``<mimic>``) on a plant that cannot simulate them, a floating
            joint between two links, a robot without movable joints, or one that
            cannot be fully actuated (a joint with several degrees of freedom).
    """
    if not isinstance(plant, MultibodyPlant):
        raise ArgumentTypeError(f"plant must be a MultibodyPlant, got {plant!r}")
    path = _check_path(path)
    file_type = _file_type(path)
    check_choice("geometry", geometry, GEOMETRY_MODES)
    add_actuators = _check_flag("add_actuators", add_actuators)
    weld_base = _check_flag("weld_base", weld_base)
    scale = check_positive("mass_scale", mass_scale)
    if not (default_effort_limit == math.inf):
        check_positive("default_effort_limit", default_effort_limit, unit="N m or N")
    packages = _check_package_map(package_map)
    if plant.is_finalized():
        raise ValueError("plant must not be finalized to add a robot")
    if parser is None:
        parser = Parser(plant)
    elif not isinstance(parser, Parser):
        raise ArgumentTypeError(f"parser must be a Parser of the given plant, got {parser!r}")
    elif parser.plant() is not plant:
        raise ValueError("parser must be a Parser of the given plant (parser.plant() is plant)")

    root, lines = read_source(path)
    _check_root(root, file_type, path)
    check_masses(root, lines, file_type, path)
    locked = _lock_joints(root, lines, file_type, lock_joints, path) if lock_joints is not None else {}
    welded = weld_floating_joints(root, lines, file_type, weld_base, path)
    resolver = PackageResolver(path, parser.package_map(), packages)
    dropped, rewritten = edit_geometry(root, file_type, geometry, resolver)
    merged = merge_duplicate_materials(root, lines, path) if file_type == "urdf" else []
    if scale != 1.0:
        _scale_inertias(root, scale)
    _check_constraints(plant, constrained_joints(root, file_type), path)
    edited = geometry != "keep" or rewritten or locked or welded or merged or scale != 1.0
    before = plant.num_constraints()
    instances = parse_models(parser, write_source(root, lines) if edited else None, file_type, path)
    if len(instances) != 1:
        raise ValueError(f"{path} must hold one model, it holds {len(instances)}")
    instance = instances[0]
    if plant.num_constraints() > before:
        _check_constraints(plant, [f"{plant.num_constraints() - before} constraint(s) added by Drake"], path)

    base = _root_link(root, file_type) if weld_base else None
    if base is not None:
        body = plant.GetBodyByName(base, instance)
        plant.WeldFrames(plant.world_frame(), body.body_frame())
        welded = base

    movable = [plant.get_joint(i) for i in plant.GetJointIndices(instance)
               if plant.get_joint(i).num_velocities() > 0]
    if not movable:
        how = f" (locked: {sorted(locked)})" if locked else ""
        raise ValueError(f"robot {plant.GetModelInstanceName(instance)!r} in {path} has no movable joints"
                         f"{how}: every joint is fixed, so there is nothing to control")

    added = []
    if add_actuators:
        limits = _effort_limits(root, file_type)
        actuated = {plant.get_joint_actuator(i).joint().index()
                    for i in plant.GetJointActuatorIndices()}
        for joint in movable:
            if joint.index() in actuated:
                continue
            if joint.num_velocities() != 1:
                raise ValueError(
                    f"joint {joint.name()!r} ({joint.type_name()}) has {joint.num_velocities()} "
                    "degrees of freedom; only 1-DOF joints can be actuated")
            name = f"{joint.name()}_actuator"
            plant.AddJointActuator(name, joint, limits.get(joint.name(), default_effort_limit))
            added.append(name)
    return UserRobot(instance=instance, name=plant.GetModelInstanceName(instance), path=path,
                     added_actuators=tuple(added), dropped_geometry=tuple(dropped),
                     welded_base=welded, locked_joints=dict(locked))


def make_user_plant(path, *, time_step=0.0, geometry="none", **kwargs):
    """A standalone finalized plant (no SceneGraph) holding the user's robot: a control model.

    Args:
        path: The .urdf or .sdf file.
        time_step: 0 for a continuous plant, else the discrete step (at least 1 us) [s].
        geometry: As :func:`add_user_robot` (default ``"none"``: dynamics only).
        **kwargs: ``parser`` is not accepted; other arguments of :func:`add_user_robot`
            (``lock_joints``, ``package_map``, ``mass_scale``, ...).

    Returns:
        ``(plant, robot)``.

    Raises:
        TypeError, ValueError: As :func:`add_user_robot`; a time step below 1 us.

    Example::

        hand_locked, panda = make_user_plant("panda.urdf", lock_joints={"panda_finger_joint1": 0.0})
        with_fingers, _ = make_user_plant("panda.urdf", time_step=1e-3)  # mimic: a coupler constraint
    """
    if "parser" in kwargs:
        raise ArgumentTypeError("make_user_plant makes its own plant and parser; parser is not accepted "
                                "(use add_user_robot with a plant of your own)")
    dt = _check_time_step(time_step, "make_user_plant")
    _file_type(_check_path(path))
    plant = MultibodyPlant(time_step=dt)
    robot = add_user_robot(plant, path, geometry=geometry, **kwargs)
    plant.Finalize()
    return plant, robot


def add_user_robot_to_builder(builder, path, *, time_step=0.0, geometry="readable",
                              package_xml=(), **kwargs):
    """Adds a plant and SceneGraph with the user's robot to a DiagramBuilder, finalized.

    Args:
        builder: A DiagramBuilder.
        path: The .urdf or .sdf file.
        time_step: 0 for a continuous plant, else the discrete step (at least 1 us) [s].
        geometry: As :func:`add_user_robot` (default ``"readable"``).
        package_xml: package.xml files (or one) to register, so ``package://`` URIs resolve.
        **kwargs: Other arguments of :func:`add_user_robot`.

    Returns:
        ``(plant, scene_graph, robot)``.
    """
    if not isinstance(builder, DiagramBuilder):
        raise ArgumentTypeError(f"builder must be a DiagramBuilder, got {builder!r}")
    dt = _check_time_step(time_step, "add_user_robot_to_builder")
    _file_type(_check_path(path))
    if isinstance(package_xml, (str, os.PathLike)):
        package_xml = (package_xml,)
    for xml in package_xml:
        if not isinstance(xml, (str, os.PathLike)) or not Path(xml).is_file():
            raise ValueError(f"package_xml must name existing package.xml files, got {xml!r}")
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=dt)
    parser = Parser(plant)
    for xml in package_xml:
        parser.package_map().AddPackageXml(str(xml))
    robot = add_user_robot(plant, path, parser=parser, geometry=geometry, **kwargs)
    plant.Finalize()
    return plant, scene_graph, robot
