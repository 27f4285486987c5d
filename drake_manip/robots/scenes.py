# Simulated scenes of section 7.7's force and cooperation figures: a wall to press on, arms placed in the world.
"""Scenes for force control (Fig 7.28) and cooperative manipulation (Fig 7.20).

The chapter's robots (:mod:`drake_manip.robots.models`) carry no collision geometry
and stand at the world origin.  This module adds what the two figures need,
all built in code from Drake primitives:

- :func:`add_wall`: a box welded to the world, one face through a given
  point with a given outward normal, with contact properties;
- :func:`add_tool`: a massless spherical tool welded at a robot frame by a
  weld joint, the "wrist" whose reaction a force/torque sensor reads;
- :func:`make_wall_scene`: a discrete plant with an arm, its tool and a wall;
- :func:`add_arm`, :func:`make_arm_control_model`: one of the chapter's
  robots placed at a base pose (two arms side by side), and the matching
  control model;
- :func:`make_cooperative_scene`: arms holding one object rigidly, the
  object welded to the first arm's end effector (a weld joint, part of the
  tree) and closed to the others by weld constraints.

The grasp is closed by MultibodyPlant's ``AddWeldConstraint``, which the SAP
solver of a discrete plant imposes implicitly at every step. Contact is Drake's
point contact on a discrete plant (:class:`ContactParams`), by default with the
"lagged" discrete approximation, whose friction does not lift a sliding tool off
the surface.

Example::

    scene = make_wall_scene(builder, wall_point=[1.2, 0, 0], wall_normal=[-1, 0, 0])
"""

from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np
from pydrake.geometry import AddContactMaterial, Box, ProximityProperties, Sphere
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (AddMultibodyPlantSceneGraph, ContactModel, CoulombFriction,
                                     DiscreteContactApproximation, MultibodyPlant)
from pydrake.multibody.tree import SpatialInertia, WeldJoint

from pydrake.multibody.tree import Frame
from pydrake.systems.framework import DiagramBuilder_

from .._checks import (ArgumentTypeError, check_array, check_choice, check_nonnegative, check_period,
                       check_positive)
from .models import LoadedModel, add_model, default_params, model_urdf
from .urdf import scale_inertias_in_urdf

__all__ = [
    "ContactParams",
    "CooperativeScene",
    "WallScene",
    "add_arm",
    "add_tool",
    "add_wall",
    "make_arm_control_model",
    "make_cooperative_scene",
    "make_wall_scene",
]

_PLACEABLE = ("iiwa14", "two_link_arm", "rp_arm")

_APPROXIMATIONS = {
    "lagged": DiscreteContactApproximation.kLagged,
    "similar": DiscreteContactApproximation.kSimilar,
    "sap": DiscreteContactApproximation.kSap,
    "tamsi": DiscreteContactApproximation.kTamsi,
}


@dataclass(frozen=True)
class ContactParams:
    """Point contact between a tool and a wall (compliant, with friction).

    Args:
        stiffness: Effective normal stiffness of the pair [N/m] (each of the
            two geometries gets twice this value; Drake combines them in series).
        dissipation: Hunt-Crossley dissipation d [s/m]: the normal force is
            k x (1 + d x') for a penetration x.
        friction: Coulomb coefficient mu (static and dynamic).
        approximation: Drake's discrete contact approximation: ``"lagged"``
            (default), ``"similar"``, ``"sap"`` or ``"tamsi"``.
        time_step: The discrete plant's period [s], at least ``MIN_PERIOD`` (1e-6 s).

    Raises:
        ValueError: A value outside its range, or an unknown ``approximation``.
    """

    stiffness: float = 1e5
    dissipation: float = 10.0
    friction: float = 0.3
    approximation: str = "lagged"
    time_step: float = 1e-3

    def __post_init__(self):
        check_positive("stiffness", self.stiffness, unit="N/m", owner="ContactParams")
        check_nonnegative("dissipation", self.dissipation, unit="s/m", owner="ContactParams")
        check_nonnegative("friction", self.friction, owner="ContactParams")
        check_period("time_step", self.time_step, owner="ContactParams")
        check_choice("approximation", self.approximation, tuple(sorted(_APPROXIMATIONS)),
                     owner="ContactParams")

    def proximity_properties(self) -> ProximityProperties:
        """The properties of one geometry of the pair."""
        props = ProximityProperties()
        AddContactMaterial(dissipation=self.dissipation, point_stiffness=2.0 * self.stiffness,
                           friction=CoulombFriction(self.friction, self.friction),
                           properties=props)
        return props

    def configure(self, plant):
        """Point contact with this approximation on ``plant`` (before Finalize)."""
        plant.set_contact_model(ContactModel.kPoint)
        plant.set_discrete_contact_approximation(_APPROXIMATIONS[self.approximation])


def _direction(name, v):
    v = check_array(name, v)
    if v.shape != (3,) or not np.any(v != 0.0):
        raise ValueError(f"{name} must be a non-zero 3-vector, got {v!r}")
    v = v / np.max(np.abs(v))  # scaled first, so that the norm of a huge vector cannot overflow
    return v / np.linalg.norm(v)


def _scene_plant(plant, owner: str):
    """An unfinalized MultibodyPlant registered with a SceneGraph (geometry can be added)."""
    if not isinstance(plant, MultibodyPlant):
        raise ArgumentTypeError(f"{owner}.plant must be a MultibodyPlant, got {type(plant).__name__}")
    if plant.is_finalized():
        raise ValueError(f"{owner}.plant must not be finalized")
    if not plant.geometry_source_is_registered():
        raise ValueError(f"{owner}.plant must be registered with a SceneGraph (build it with "
                         "AddMultibodyPlantSceneGraph) to take geometry")
    return plant


def _builder(builder, owner: str):
    if not isinstance(builder, tuple(DiagramBuilder_[T] for T in DiagramBuilder_.param_list)):
        raise ArgumentTypeError(f"{owner}.builder must be a DiagramBuilder, got {type(builder).__name__}")
    return builder


def _color(color):
    rgba = check_array("color", color, "nonnegative")
    if rgba.shape != (4,) or np.any(rgba > 1.0):
        raise ValueError(f"color must be 4 numbers (RGBA) in [0, 1], got {color!r}")
    return rgba


def _contact(contact):
    if contact is None:
        return ContactParams()
    if not isinstance(contact, ContactParams):
        raise ArgumentTypeError(f"contact must be a ContactParams, got {type(contact).__name__}")
    return contact


def add_wall(plant, point, normal, *, size=(0.1, 1.0, 2.0), contact=None, name="wall",
             color=(0.55, 0.55, 0.6, 0.6)):
    """Welds a box to the world whose face passes through ``point`` with outward ``normal``.

    Args:
        plant: An unfinalized MultibodyPlant registered with a SceneGraph.
        point: A point of the wall's face, world frame [m].
        normal: The face's outward normal (pointing out of the wall, towards the robot).
        size: (thickness along the normal, width, height) [m].
        contact: :class:`ContactParams` (default ones).
        name: Geometry name.
        color: RGBA of the visual.

    Returns:
        The collision GeometryId.

    Raises:
        ValueError: ``plant`` finalized or without a SceneGraph, ``point`` or ``normal`` not
            3 finite numbers (``normal`` non-zero), ``size`` not 3 positive numbers, or
            ``color`` not 4 numbers in [0, 1] (ArgumentTypeError, also a TypeError, for a
            ``plant`` or ``contact`` of the wrong type).
    """
    _scene_plant(plant, "add_wall")
    n = _direction("normal", normal)
    point = check_array("point", point, unit="m")
    if point.shape != (3,):
        raise ValueError(f"point must be 3 numbers, got {point!r}")
    size = check_array("size", size, "positive", unit="m")
    if size.shape != (3,):
        raise ValueError(f"size must be 3 positive numbers (thickness, width, height) (m), got {size!r}")
    thickness, width, height = size
    contact = _contact(contact)
    color = _color(color)
    R = RotationMatrix.MakeFromOneVector(-n, 0)  # box x axis into the wall
    X_WB = RigidTransform(R, point - 0.5 * thickness * n)
    box = Box(thickness, width, height)
    plant.RegisterVisualGeometry(plant.world_body(), X_WB, box, f"{name}_visual", np.asarray(color))
    return plant.RegisterCollisionGeometry(plant.world_body(), X_WB, box, name,
                                           contact.proximity_properties())


def add_tool(plant, frame, *, radius=0.02, contact=None, name="tool", joint_name="wrist",
             color=(0.15, 0.3, 0.8, 1.0)):
    """A massless sphere welded at ``frame`` (its centre at the frame's origin).

    The weld joint ``joint_name`` is the wrist; its reaction is what a wrist
    force/torque sensor reads (:class:`~drake_manip.robots.force_sensing.WristForceSensor`).
    Massless, the tool leaves the arm's dynamics, and so its control model,
    unchanged.

    Args:
        plant: An unfinalized MultibodyPlant registered with a SceneGraph.
        frame: The robot frame to weld the tool at (e.g. its ``end_effector``).
        radius: Sphere radius [m].
        contact: :class:`ContactParams` (default ones).
        name: Body and geometry name.
        joint_name: Name of the weld joint.
        color: RGBA of the visual.

    Returns:
        ``(tool body, wrist joint)``.

    Raises:
        ValueError: As :func:`add_wall` for ``plant``, ``contact`` and ``color``; a ``radius``
            not positive; a ``frame`` of another plant or of the world.
    """
    _scene_plant(plant, "add_tool")
    if not isinstance(frame, Frame):
        raise ArgumentTypeError(f"add_tool.frame must be a Frame of the plant, got {type(frame).__name__}")
    if frame.GetParentPlant() is not plant:
        raise ValueError(f"add_tool.frame {frame.name()!r} must be a frame of the plant")
    if frame.model_instance() == plant.world_frame().model_instance():
        raise ValueError("add_tool.frame must be a frame of a robot, got one of the world "
                         "(a tool is welded at a robot frame)")
    r = check_positive("radius", radius, unit="m")
    contact = _contact(contact)
    color = _color(color)
    tool = plant.AddRigidBody(name, frame.model_instance(), SpatialInertia.Zero())
    wrist = plant.AddJoint(WeldJoint(joint_name, frame, tool.body_frame(), RigidTransform()))
    plant.RegisterVisualGeometry(tool, RigidTransform(), Sphere(r), f"{name}_visual", np.asarray(color))
    plant.RegisterCollisionGeometry(tool, RigidTransform(), Sphere(r), name,
                                    contact.proximity_properties())
    return tool, wrist


@dataclass
class WallScene:
    """A discrete plant with an arm, a tool at its end effector and a wall.

    Attributes:
        plant: The finalized plant.
        scene_graph: Its SceneGraph.
        arm: The :class:`~drake_manip.robots.models.LoadedModel`.
        tool: The tool body.
        wrist: The weld joint between the end effector and the tool.
        wall: The wall's collision GeometryId.
        contact: The :class:`ContactParams`.
        tool_radius: [m].
    """

    plant: MultibodyPlant
    scene_graph: object
    arm: LoadedModel
    tool: object
    wrist: object
    wall: object
    contact: ContactParams
    tool_radius: float


def make_wall_scene(builder, *, model="two_link_arm", wall_point, wall_normal, tool_radius=0.02,
                    wall_size=(0.1, 1.0, 2.0), contact=None, **overrides) -> WallScene:
    """Adds a plant with ``model``, a tool at its end effector and a wall to ``builder``.

    Args:
        builder: A DiagramBuilder.
        model: One of :func:`~drake_manip.robots.models.model_names`.
        wall_point, wall_normal: The wall's face (:func:`add_wall`).
        tool_radius: The tool's radius [m].
        wall_size: The wall box (:func:`add_wall`).
        contact: :class:`ContactParams` (default ones); its time step is the plant's.
        **overrides: Parameters of the model (e.g. ``m2=1.5``).

    Returns:
        A :class:`WallScene` (plant finalized).

    Raises:
        ValueError: As :func:`add_model`, :func:`add_tool` and :func:`add_wall`, checked before
            anything is added (ArgumentTypeError, also a TypeError, for a ``builder`` that is
            not a DiagramBuilder).
    """
    _builder(builder, "make_wall_scene")
    contact = _contact(contact)
    check_positive("tool_radius", tool_radius, unit="m")
    _direction("wall_normal", wall_normal)
    if check_array("wall_point", wall_point, unit="m").shape != (3,):
        raise ValueError(f"wall_point must be 3 numbers (m), got {wall_point!r}")
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=contact.time_step)
    arm = add_model(plant, model, **overrides)
    frame = arm.end_effector_frame(plant)
    tool, wrist = add_tool(plant, frame, radius=tool_radius, contact=contact)
    wall = add_wall(plant, wall_point, wall_normal, size=wall_size, contact=contact)
    contact.configure(plant)
    plant.Finalize()
    return WallScene(plant, scene_graph, arm, tool, wrist, wall, contact, float(tool_radius))


def _pose(name, pose) -> RigidTransform:
    """A RigidTransform, or a 3-vector translation checked finite."""
    if isinstance(pose, RigidTransform):
        return pose
    p = check_array(name, pose, unit="m")
    if p.shape != (3,):
        raise ValueError(f"{name} must be a RigidTransform or a 3-vector translation (m), got {pose!r}")
    return RigidTransform(p)


def _placed_urdf(name, base_pose, overrides):
    """The model's URDF with its world joint (or a new one) at ``base_pose``."""
    root = ET.fromstring(model_urdf(name, **overrides))
    X = _pose("base_pose", base_pose)
    joint = next((j for j in root.findall("joint")
                  if j.find("parent") is not None and j.find("parent").get("link") == "world"), None)
    if joint is None:
        raise ValueError(f"model {name!r} is not attached to the world in its file")
    origin = joint.find("origin")
    if origin is None:
        origin = ET.SubElement(joint, "origin")
    # Compose with the file's own placement of the base (e.g. a planar arm's plane).
    xyz0 = np.array([float(v) for v in origin.get("xyz", "0 0 0").split()])
    rpy0 = np.array([float(v) for v in origin.get("rpy", "0 0 0").split()])
    X0 = RigidTransform(RollPitchYaw(rpy0), xyz0)
    X_new = X @ X0
    origin.set("xyz", " ".join(repr(float(v)) for v in X_new.translation()))
    origin.set("rpy", " ".join(repr(float(v)) for v in X_new.rotation().ToRollPitchYaw().vector()))
    return ET.tostring(root, encoding="unicode")


def add_arm(plant, name="iiwa14", *, instance_name, base_pose=None, mass_scale=1.0,
            **overrides) -> LoadedModel:
    """Adds one of the chapter's robots to ``plant`` at ``base_pose``, as model instance ``instance_name``.

    Its frames (``end_effector``, ...) are then scoped to the instance.

    Args:
        plant: An unfinalized MultibodyPlant.
        name: One of :func:`~drake_manip.robots.models.model_names`.
        instance_name: Model instance name (e.g. ``"left"``).
        base_pose: X_W(base), a RigidTransform or a 3-vector translation (default identity).
        mass_scale: s, every mass and inertia of the file times s (> 0; default 1).
        **overrides: The model's parameters.

    Returns:
        The :class:`~drake_manip.robots.models.LoadedModel`.

    Raises:
        ValueError: A finalized plant, an unknown ``name``, an empty or taken
            ``instance_name``, a non-positive ``mass_scale``, or a ``base_pose`` that is not a
            RigidTransform or 3 finite numbers (ArgumentTypeError, also a TypeError, for a
            ``plant`` of the wrong type).
    """
    mass_scale = check_positive("mass_scale", mass_scale, owner="add_arm")
    if not isinstance(plant, MultibodyPlant):
        raise ArgumentTypeError(f"add_arm.plant must be a MultibodyPlant, got {type(plant).__name__}")
    if plant.is_finalized():
        raise ValueError("add_arm.plant must not be finalized")
    if not isinstance(instance_name, str) or not instance_name:
        raise ValueError(f"instance_name must be a non-empty string, got {instance_name!r}")
    if name not in _PLACEABLE:
        raise ValueError(f"name must be one of {_PLACEABLE} (arms without added force elements), got {name!r}")
    if plant.HasModelInstanceNamed(instance_name):
        raise ValueError(f"instance_name {instance_name!r} is in the plant already")
    X = RigidTransform() if base_pose is None else base_pose
    text = _placed_urdf(name, X, overrides)
    if mass_scale != 1.0:
        text = scale_inertias_in_urdf(text, mass_scale)
    parser = Parser(plant)
    (instance,) = parser.AddModelsFromString(text, "urdf")
    plant.RenameModelInstance(instance, instance_name)
    params = default_params(name) if not overrides else _params(name, overrides)
    if name == "rp_arm":  # the middle of the prismatic joint's range, as add_model does
        plant.GetJointByName("joint2", instance).set_default_translation(
            0.5 * (params.d2_min + params.d2_max))
    return LoadedModel(instance=instance, name=name, params=params)


def _params(name, overrides):
    return dataclasses.replace(default_params(name), **overrides)


def make_arm_control_model(name="iiwa14", *, base_pose=None, instance_name="arm", mass_scale=1.0,
                           **overrides):
    """A continuous, finalized plant holding only ``name`` at ``base_pose``: a control model.

    ``mass_scale`` s gives M^ = s M, g^ = s g and in a task Lambda^ = s Lambda, p^ = s p (7.65),
    the joint damping the arm's; e.g. ``make_arm_control_model(base_pose=[0, 0.45, 0], mass_scale=1.2)``.

    Args:
        name: One of the placeable models, as for :func:`add_arm`.
        base_pose: The base's pose in the world (a RigidTransform; default the identity).
        instance_name: The model instance's name.
        mass_scale: s, the model's masses and inertias over the arm's (> 0; default 1).
        **overrides: Fields of the model's parameter class to change.

    Returns:
        ``(plant, loaded_model)``.
    """
    plant = MultibodyPlant(time_step=0.0)
    loaded = add_arm(plant, name, instance_name=instance_name, base_pose=base_pose,
                     mass_scale=check_positive("mass_scale", mass_scale, owner="make_arm_control_model"),
                     **overrides)
    plant.Finalize()
    return plant, loaded


@dataclass
class CooperativeScene:
    """Arms rigidly holding one object, in a discrete plant.

    Attributes:
        plant: The finalized plant (time step ``time_step``, SAP).
        scene_graph: Its SceneGraph.
        arms: Each arm's :class:`~drake_manip.robots.models.LoadedModel`, by name.
        object_body: The object's body (frame O).
        grasp: The weld joint from the first arm's end effector to the object.
        constraints: The weld constraint ids closing the grasp of the other arms.
        X_EO: Each arm's grasp (O in its end-effector frame), by name.
    """

    plant: MultibodyPlant
    scene_graph: object
    arms: dict
    object_body: object
    grasp: object
    constraints: tuple
    X_EO: dict


def make_cooperative_scene(builder, *, base_poses, X_EO, obj, arm_model="iiwa14", object_size=None,
                           time_step=1e-3, color=(0.1, 0.6, 0.3, 1.0)) -> CooperativeScene:
    """Adds arms holding one object to ``builder``: a discrete plant with SAP.

    Args:
        builder: A DiagramBuilder.
        base_poses: Arm name -> base pose (RigidTransform or translation); the
            first arm carries the object on a weld joint, the others close on it
            with weld constraints.
        X_EO: Arm name -> the object frame O in that arm's end-effector frame.
        obj: The object's :class:`~drake_manip.control.cooperative.GraspedObject`.
        arm_model: The chapter's robot used for every arm.
        object_size: (lx, ly, lz) of the box drawn for the object [m] (default: none drawn).
        time_step: The plant's period [s].
        color: RGBA of the object's box.

    Returns:
        A :class:`CooperativeScene`.

    Raises:
        ValueError: ``base_poses`` and ``X_EO`` naming different arms or fewer than two, a
            pose that is not a RigidTransform or 3 finite numbers, a ``time_step`` below
            ``MIN_PERIOD``, or a bad ``object_size`` or ``color`` (ArgumentTypeError, also a
            TypeError, for a ``builder`` or ``obj`` of the wrong type).
    """
    _builder(builder, "make_cooperative_scene")
    if not isinstance(base_poses, dict) or not isinstance(X_EO, dict):
        raise ArgumentTypeError("base_poses and X_EO must be dicts from arm name to pose, got "
                                f"{type(base_poses).__name__} and {type(X_EO).__name__}")
    names = list(base_poses)
    if len(names) < 2 or set(names) != set(X_EO):
        raise ValueError("base_poses and X_EO must name the same two or more arms, "
                         f"got {names} and {list(X_EO)}")
    if not hasattr(obj, "spatial_inertia"):
        raise ArgumentTypeError(f"obj must be a GraspedObject, got {type(obj).__name__}")
    if object_size is not None:
        object_size = check_array("object_size", object_size, "positive", unit="m")
        if object_size.shape != (3,):
            raise ValueError(f"object_size must be 3 positive numbers (m), got {object_size!r}")
    color = _color(color)
    grasps = {name: _pose(f"X_EO[{name!r}]", X) for name, X in X_EO.items()}
    plant, scene_graph = AddMultibodyPlantSceneGraph(
        builder, time_step=check_period("time_step", time_step, owner="make_cooperative_scene"))
    arms = {name: add_arm(plant, arm_model, instance_name=name, base_pose=base_poses[name])
            for name in names}
    instance = plant.AddModelInstance("object")
    body = plant.AddRigidBody("object", instance, obj.spatial_inertia())
    if object_size is not None:
        plant.RegisterVisualGeometry(body, RigidTransform(), Box(*object_size), "object_visual",
                                     np.asarray(color))
    frames = {name: arms[name].end_effector_frame(plant) for name in names}
    first = names[0]
    grasp = plant.AddJoint(WeldJoint(f"{first}_grasp", frames[first], body.body_frame(), grasps[first]))
    constraints = []
    for name in names[1:]:
        frame = frames[name]
        X_BP = frame.GetFixedPoseInBodyFrame() @ grasps[name]
        constraints.append(plant.AddWeldConstraint(frame.body(), X_BP, body, RigidTransform()))
    plant.set_discrete_contact_approximation(DiscreteContactApproximation.kSap)
    plant.Finalize()
    return CooperativeScene(plant, scene_graph, arms, body, grasp, tuple(constraints), grasps)
