# Loading a user's own arm (URDF or SDF, e.g. a vendor's file) into a MultibodyPlant ready for control.
"""Load any fully actuated arm a user brings, for control.

Vendor robot descriptions are written for ROS tools, and three habits of
theirs stop Drake from controlling them as they are:

- no ``<transmission>`` elements, so Drake creates no actuators and the plant
  has no ``actuation`` input to drive;
- visual and collision meshes Drake cannot use (STL or COLLADA collision
  meshes; STL visuals, which Meshcat does not draw), or ``package://`` URIs of
  ROS packages that are not installed here;
- a root link left free (a floating base) where the arm is bolted down.

:func:`add_user_robot` edits the file's XML before parsing: it drops the
geometry Drake cannot read (``geometry="readable"``, the default) or all
geometry (``geometry="none"``: a dynamics-only load, enough for a control
model), makes the remaining relative mesh paths absolute, and after parsing
adds an actuator ``<joint>_actuator`` to every single-degree-of-freedom joint
that has none (its effort limit taken from the file's ``<limit effort>`` /
``<effort>``, infinite when absent) and welds a free root link to the world.
The inertial parameters are untouched, unless ``mass_scale`` multiplies
every mass and rotational inertia (a control model with estimation errors,
7.65).

Example::

    plant, robot = make_user_plant("ur5.urdf")           # dynamics only, continuous
    print(robot.added_actuators, robot.dropped_geometry)
    controller = OperationalSpaceController(plant, OperationalTask.pose(frame="tool0"), omega=10)
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, MultibodyPlant

from .._checks import check_choice, check_nonnegative, check_positive

__all__ = [
    "COLLISION_MESH_EXTENSIONS",
    "GEOMETRY_MODES",
    "UserRobot",
    "VISUAL_MESH_EXTENSIONS",
    "add_user_robot",
    "add_user_robot_to_builder",
    "make_user_plant",
]

GEOMETRY_MODES = ("readable", "none", "keep")
"""``readable``: drop what Drake cannot read; ``none``: drop all geometry; ``keep``: parse as is."""

COLLISION_MESH_EXTENSIONS = (".obj", ".vtk", ".gltf")
"""Mesh files Drake's proximity geometry accepts."""

VISUAL_MESH_EXTENSIONS = (".obj", ".gltf", ".dae")
"""Mesh files Drake's Meshcat draws."""

_DRAKE_NS = "http://drake.mit.edu"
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
    """

    instance: object
    name: str
    path: Path
    added_actuators: tuple
    dropped_geometry: tuple
    welded_base: str | None

    def frame(self, plant, name: str):
        """The frame (or body frame) called ``name`` in this model instance.

        Args:
            plant: The plant the robot was added to.
            name: The frame's name.

        Raises:
            ValueError: No such frame; the message lists the model's frames.
        """
        if plant.HasFrameNamed(name, self.instance):
            return plant.GetFrameByName(name, self.instance)
        names = sorted(plant.get_frame(i).name() for i in plant.GetFrameIndices(self.instance))
        raise ValueError(f"frame {name!r} is not in robot {self.name!r}; its frames are {names}")


def _file_type(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix not in (".urdf", ".sdf"):
        raise ValueError(f"path must be a .urdf or .sdf file, got {str(path)!r}")
    return suffix[1:]


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


def _resolve_uri(uri: str, base_dir: Path, package_map) -> tuple[str | None, str]:
    """(absolute file path or None, reason) for a mesh URI."""
    for scheme in ("package://", "model://"):
        if uri.startswith(scheme):
            package, _, rest = uri[len(scheme):].partition("/")
            if not package_map.Contains(package):
                return None, f"unknown package {package!r}"
            path = Path(package_map.GetPath(package)) / rest
            return (str(path), "") if path.is_file() else (None, f"no file {path}")
    if uri.startswith("file://"):
        path = Path(uri[len("file://"):])
    elif "://" in uri:
        return None, f"unsupported URI scheme in {uri!r}"
    else:
        path = Path(uri) if os.path.isabs(uri) else base_dir / uri
    return (str(path), "") if path.is_file() else (None, f"no file {path}")


def _mesh_elements(geometry_owner, file_type):
    """(element, uri, set_uri) of the mesh inside a <visual>/<collision>, or None."""
    for element in geometry_owner.iter():
        if _local(element.tag) != "mesh":
            continue
        if file_type == "urdf":
            uri = element.get("filename")
            if uri is not None:
                return element, uri, lambda value, e=element: e.set("filename", value)
        else:
            for child in element:
                if _local(child.tag) == "uri" and child.text:
                    return element, child.text.strip(), lambda value, c=child: setattr(c, "text", value)
    return None


def _edit_geometry(root, file_type, mode, base_dir, package_map):
    """Drops unreadable (or all) visual/collision elements; returns the dropped descriptions."""
    dropped = []
    for link in root.iter():
        if _local(link.tag) != "link":
            continue
        for element in list(link):
            role = _local(element.tag)
            if role not in ("visual", "collision"):
                continue
            label = f"{link.get('name')}/{role}" + (f" {element.get('name')!r}" if element.get("name") else "")
            if mode == "none":
                link.remove(element)
                dropped.append(f"{label}: dynamics-only load")
                continue
            mesh = _mesh_elements(element, file_type)
            if mesh is None:
                continue  # a primitive shape
            _, uri, set_uri = mesh
            path, reason = _resolve_uri(uri, base_dir, package_map)
            allowed = COLLISION_MESH_EXTENSIONS if role == "collision" else VISUAL_MESH_EXTENSIONS
            if path is None:
                link.remove(element)
                dropped.append(f"{label}: {uri} ({reason})")
            elif Path(path).suffix.lower() not in allowed:
                link.remove(element)
                dropped.append(f"{label}: {uri} (Drake reads {', '.join(allowed)} for {role} meshes)")
            else:
                set_uri("file://" + path)
    return dropped


def _scale_inertias(root, scale):
    for inertial in root.iter():
        if _local(inertial.tag) != "inertial":
            continue
        for element in inertial.iter():
            tag = _local(element.tag)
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
    for element in root.iter(f"{{{_DRAKE_NS}}}rotor_inertia"):
        element.set("value", repr(float(element.get("value", "0")) * scale))


def _effort_limits(root, file_type) -> dict:
    limits = {}
    for joint in root.iter():
        if _local(joint.tag) != "joint" or joint.get("name") is None:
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
        model = root.find("model") if _local(root.tag) == "sdf" else root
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


def add_user_robot(plant, path, *, parser=None, geometry="readable", add_actuators=True,
                   weld_base=True, mass_scale=1.0, default_effort_limit=math.inf) -> UserRobot:
    """Adds a user's URDF or SDF arm to an unfinalized plant, ready for control.

    Args:
        plant: An unfinalized MultibodyPlant (registered with a SceneGraph for visuals).
        path: The .urdf or .sdf file.
        parser: A Parser of ``plant`` whose package map resolves the file's
            ``package://`` URIs (default: a new Parser).
        geometry: ``"readable"`` (drop meshes Drake cannot read or find),
            ``"none"`` (dynamics only: drop every visual and collision), or
            ``"keep"`` (parse the file unchanged).
        add_actuators: Add ``<joint>_actuator`` to every 1-DOF joint without one.
        weld_base: Weld the root link to the world when the file leaves it free.
        mass_scale: Factor on every mass and rotational inertia (> 0).
        default_effort_limit: Effort limit of an added actuator whose joint has none [N m, N].

    Returns:
        A :class:`UserRobot`.

    Raises:
        ValueError: A missing file, a wrong suffix or geometry mode, a finalized
            plant, or a robot that cannot be fully actuated (a joint with
            several degrees of freedom).
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"path must be an existing URDF or SDF file, got {str(path)!r}")
    file_type = _file_type(path)
    check_choice("geometry", geometry, GEOMETRY_MODES)
    scale = check_positive("mass_scale", mass_scale)
    if not (default_effort_limit == math.inf):
        check_nonnegative("default_effort_limit", default_effort_limit, unit="N m or N")
    if plant.is_finalized():
        raise ValueError("plant must not be finalized to add a robot")
    if parser is None:
        parser = Parser(plant)
    elif parser.plant() is not plant:
        raise ValueError("parser must be a Parser of the given plant (parser.plant() is plant)")

    try:
        root = ET.fromstring(path.read_text())
    except ET.ParseError as err:
        raise ValueError(f"{path} is not valid XML: {err}") from None
    dropped = []
    if geometry != "keep":
        dropped = _edit_geometry(root, file_type, geometry, path.parent.resolve(),
                                 parser.package_map())
    if scale != 1.0:
        _scale_inertias(root, scale)
    ET.register_namespace("drake", _DRAKE_NS)
    if geometry == "keep" and scale == 1.0:
        instances = parser.AddModels(str(path))
    else:
        instances = parser.AddModelsFromString(ET.tostring(root, encoding="unicode"), file_type)
    if len(instances) != 1:
        raise ValueError(f"{path} must hold one model, it holds {len(instances)}")
    instance = instances[0]

    welded = None
    base = _root_link(root, file_type) if weld_base else None
    if base is not None:
        body = plant.GetBodyByName(base, instance)
        plant.WeldFrames(plant.world_frame(), body.body_frame())
        welded = base

    added = []
    if add_actuators:
        limits = _effort_limits(root, file_type)
        actuated = {plant.get_joint_actuator(i).joint().index()
                    for i in plant.GetJointActuatorIndices()}
        for index in plant.GetJointIndices(instance):
            joint = plant.get_joint(index)
            if joint.num_velocities() == 0 or joint.index() in actuated:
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
                     welded_base=welded)


def make_user_plant(path, *, time_step=0.0, geometry="none", **kwargs):
    """A standalone finalized plant (no SceneGraph) holding the user's robot: a control model.

    Args:
        path: The .urdf or .sdf file.
        time_step: 0 for a continuous plant, else the discrete step [s].
        geometry: As :func:`add_user_robot` (default ``"none"``: dynamics only).
        **kwargs: ``parser`` is not accepted; other arguments of :func:`add_user_robot`.

    Returns:
        ``(plant, robot)``.
    """
    dt = check_nonnegative("time_step", time_step, unit="s")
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
        time_step: 0 for a continuous plant, else the discrete step [s].
        geometry: As :func:`add_user_robot` (default ``"readable"``).
        package_xml: package.xml files to register, so ``package://`` URIs resolve.
        **kwargs: Other arguments of :func:`add_user_robot`.

    Returns:
        ``(plant, scene_graph, robot)``.
    """
    dt = check_nonnegative("time_step", time_step, unit="s")
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=dt)
    parser = Parser(plant)
    for xml in package_xml:
        parser.package_map().AddPackageXml(str(xml))
    robot = add_user_robot(plant, path, parser=parser, geometry=geometry, **kwargs)
    plant.Finalize()
    return plant, scene_graph, robot
