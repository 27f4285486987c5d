# Loading the chapter's robots: the model catalogue and the loaders into a MultibodyPlant.
"""The model catalogue and its loaders into Drake's MultibodyPlant.

Five models ship as URDF files (:mod:`drake_manip.robots.urdf`), each with a parameter class
(:mod:`drake_manip.robots.parameters`); a loader applies parameters or overrides to the file's
text, parses it, welds the model to the world and adds its springs.

``prismatic_1dof`` (Fig 7.9, 7.14), :class:`PrismaticParams`
    Body ``mass`` on the horizontal prismatic joint ``x`` along world +x (actuator
    ``x_actuator``), frame ``end_effector`` at the mass. A spring ``-stiffness (x -
    spring_reference)`` is a Drake ``PrismaticSpring`` when ``stiffness > 0``. Coulomb friction
    is only recorded in the parameters; a friction system applies it.
``two_link_arm`` (Fig 7.16), :class:`TwoLinkParams`
    Planar RR arm: joints ``joint1``, ``joint2`` (q2 relative to link 1), actuators
    ``joint<i>_actuator``, point masses ``m1``, ``m2`` at the link ends, frame ``end_effector``
    at ``m2``.
``rp_arm``, :class:`RPParams`
    Planar arm, ``joint1`` revolute, ``joint2`` prismatic along link 1 with ``d2`` in
    ``[d2_min, d2_max]`` (default position: the middle); frame ``end_effector`` at link 2's
    centre of mass. Drake enforces position limits only in discrete plants.
``flexible_joint`` (section 7.4.1), :class:`FlexibleJointParams`
    Joint ``motor`` (actuated) and the passive coaxial joint ``deflection`` with a
    ``RevoluteSpring``: q = [motor angle, deflection], link angle ``q[0] + q[1]``; one actuator
    for two velocities (the unmodelled structural mode of 7.4.1), no gravity effect.
``iiwa14`` (section 7.7), :class:`Iiwa14Params`
    A 7-DOF arm with the kinematics and inertias of Drake's KUKA LBR iiwa 14 description:
    joints ``iiwa_joint_1`` ... ``iiwa_joint_7`` (actuators ``<joint>_actuator``), frame
    ``end_effector`` at the flange. At q = 0 the arm points straight up (singular).

Planar arms with ``plane="vertical"`` (default) move in the world x-z plane with q = 0 along +x
and gravity in the plane; ``plane="horizontal"`` puts them in the x-y plane. Every actuated joint
has an effort limit; a rotor inertia I_m and gear ratio eta add eta^2 I_m to M(q) (7.50), the
actuation staying the link-side torque.

Example::

    plant, model = make_plant("two_link_arm", m2=1.5, plane="horizontal")
    frame_E = plant.GetFrameByName(END_EFFECTOR_FRAME, model.instance)
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, MultibodyPlant
from pydrake.multibody.tree import ModelInstanceIndex, PrismaticSpring, RevoluteSpring

from pydrake.systems.framework import DiagramBuilder_

from .._checks import ArgumentTypeError, check_array, check_nonnegative, check_period, check_positive
from .control_model import add_implicit_damping
from .frame_names import find_frame
from .parameters import FlexibleJointParams, Iiwa14Params, ModelParams, PrismaticParams, RPParams, TwoLinkParams
# The catalogue's constants and the resonance helper stay importable from this module too.
from .parameters import DEFAULT_EFFORT_LIMIT, IIWA14_JOINTS, PLANES, flexible_joint_resonance  # noqa: F401
from .urdf import END_EFFECTOR_FRAME, MODELS_DIR, PACKAGE_NAME, apply_params, base_link_to_weld, scale_inertias_in_urdf

__all__ = [
    "LoadedModel",
    "add_model",
    "frame_pose",
    "add_model_to_builder",
    "default_params",
    "make_control_model",
    "make_plant",
    "model_names",
    "model_path",
    "model_urdf",
]

_CATALOG: dict[str, type] = {
    "prismatic_1dof": PrismaticParams,
    "two_link_arm": TwoLinkParams,
    "rp_arm": RPParams,
    "flexible_joint": FlexibleJointParams,
    "iiwa14": Iiwa14Params,
}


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


def model_names() -> tuple[str, ...]:
    """Return the names of the shipped models."""
    return tuple(_CATALOG)


def _params_type(name: str) -> type:
    try:
        return _CATALOG[name]
    except (KeyError, TypeError):
        raise ValueError(
            f"unknown model {name!r}; the models are: {', '.join(model_names())} "
            "(name must be one of them)"
        ) from None


def model_path(name: str) -> Path:
    """Return the path of a model's URDF file (holding its default parameters).

    Args:
        name: One of :func:`model_names`.

    Raises:
        ValueError: ``name`` is not a model.
    """
    _params_type(name)
    return MODELS_DIR / f"{name}.urdf"


def default_params(name: str) -> ModelParams:
    """Return a model's default parameters (those its file holds).

    Args:
        name: One of :func:`model_names`.
    """
    return _params_type(name)()


def _param_fields(params_type: type) -> tuple[str, ...]:
    return tuple(f.name for f in dataclasses.fields(params_type))


def _resolve_params(name: str, params: ModelParams | None, overrides: dict[str, Any]):
    params_type = _params_type(name)
    if params is None:
        params = params_type()
    elif not isinstance(params, params_type):
        raise ValueError(
            f"params for model {name!r} must be a {params_type.__name__}, "
            f"got {type(params).__name__}"
        )
    valid = _param_fields(params_type)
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
    return apply_params(model_path(name).read_text(), params)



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




def _time_step(value, owner: str) -> float:
    """0 (a continuous plant) or a discrete plant's period, at least ``MIN_PERIOD``."""
    dt = check_nonnegative("time_step", value, unit="s", owner=owner)
    return dt if dt == 0.0 else check_period("time_step", dt, owner=owner)


def _check_plant(plant, owner: str, *, finalized: bool) -> None:
    if not isinstance(plant, MultibodyPlant):
        raise ArgumentTypeError(f"{owner}.plant must be a MultibodyPlant, got {type(plant).__name__}")
    if finalized and not plant.is_finalized():
        raise ValueError(f"{owner}.plant must be finalized (call plant.Finalize())")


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
    elif not isinstance(parser, Parser):
        raise ArgumentTypeError(f"parser must be a Parser of the plant, got {type(parser).__name__}")
    elif parser.plant() is not plant:
        raise ValueError("parser must be a Parser of the given plant (parser.plant() is plant)")
    package_map = parser.package_map()
    if not package_map.Contains(PACKAGE_NAME):
        package_map.AddPackageXml(str(MODELS_DIR / "package.xml"))

    text = _urdf_text(name, params)
    if mass_scale != 1.0:
        text = scale_inertias_in_urdf(text, mass_scale)
    (instance,) = parser.AddModelsFromString(text, "urdf")
    base = base_link_to_weld(text)
    if base is not None:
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
    _check_plant(plant, "add_model", finalized=False)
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
        ValueError: As :func:`add_model`, or a ``time_step`` that is negative or positive but
            below ``MIN_PERIOD`` (1e-6 s).
    """
    dt = _time_step(time_step, "make_plant")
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
    time_step: float = 0.0,
    params: ModelParams | None = None,
    **overrides: Any,
) -> tuple[MultibodyPlant, LoadedModel]:
    """Build a continuous finalized plant whose estimates differ from the true model.

    Every mass and rotational inertia in the model (:func:`scale_inertias_in_urdf`) is
    multiplied by ``mass_scale``, so the controller's M^ = mass_scale M and g^ = mass_scale g:
    the estimation errors of (7.65). The returned parameters are the estimates (their masses
    and inertias scaled, friction zeroed if dropped). Springs are kept.

    For a discrete simulated plant of step h (Drake's default SAP-family solvers) pass
    ``time_step=h``: the plant applies joint damping implicitly, (M + h D) a = tau - c - D v,
    and the model's actuators get the reflected inertia h D^ on top of their own
    (:func:`~drake_manip.robots.control_model.add_implicit_damping`), so M^ + h D^ is what
    the controllers use. The returned parameters keep the physical rotor inertias.

    Args:
        name: One of :func:`model_names`.
        mass_scale: Positive factor on every mass and rotational inertia.
        include_damping: False drops the friction estimates: viscous joint damping (and, for
            ``prismatic_1dof``, the recorded Coulomb friction) become 0.
        time_step: The simulated plant's step h [s] when it applies damping implicitly
            (0: a continuous or TAMSI plant, nothing added).
        params: Base (true) parameters (default: the model's defaults).
        **overrides: Fields of the model's parameter class to change, before scaling.

    Returns:
        ``(plant, loaded_model)``.

    Raises:
        ValueError: As :func:`add_model`, a non-positive ``mass_scale``, a negative or too
            short ``time_step``, or a damped joint without an actuator when ``time_step > 0``.

    Example::

        model, est = make_control_model("iiwa14", mass_scale=1.1, time_step=1e-3)
    """
    s = check_positive("mass_scale", mass_scale, owner="make_control_model")
    if check_nonnegative("time_step", time_step, unit="s", owner="make_control_model") > 0.0:
        check_period("time_step", time_step, owner="make_control_model")
    p = _resolve_params(name, params, overrides)
    # Friction is dropped in the parameters the file is built from; masses are scaled in the
    # URDF text (every mass in the file, including ones no parameter names).
    unscaled = _scaled_params(p, 1.0, bool(include_damping))
    plant = MultibodyPlant(time_step=0.0)
    loaded = _add(plant, name, unscaled, None, mass_scale=s)
    plant.Finalize()
    add_implicit_damping(plant, time_step)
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
        TypeError: ``builder`` is not a ``DiagramBuilder`` (an ``ArgumentTypeError``).
    """
    dt = _time_step(time_step, "add_model_to_builder")
    if not isinstance(builder, tuple(DiagramBuilder_[T] for T in DiagramBuilder_.param_list)):
        raise ArgumentTypeError(
            f"add_model_to_builder.builder must be a DiagramBuilder, got {type(builder).__name__}")
    p = _resolve_params(name, params, overrides)
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=dt)
    loaded = _add(plant, name, p, None)
    plant.Finalize()
    return plant, scene_graph, loaded


def frame_pose(plant, positions, frame: str = END_EFFECTOR_FRAME):
    """The pose X_WF of ``frame`` in the world at the joint positions ``positions``.

    Args:
        plant: A finalized MultibodyPlant (a control model, e.g. from :func:`make_plant`).
        positions: Its q [rad or m], of length ``plant.num_positions()``.
        frame: The frame's name (default: the catalogue's ``end_effector``).

    Raises:
        ValueError: ``positions`` is not finite or has the wrong length, or ``frame`` is not a
            frame of the plant (the message lists its frames, closest first;
            ``ArgumentTypeError``, also a ``TypeError``, for a ``plant`` that is not a
            MultibodyPlant).

    Example:
        >>> model, _ = make_plant("iiwa14")
        >>> X0 = frame_pose(model, [0.1, 0.6, -0.1, -1.3, 0.2, 0.9, 0.3])
    """
    _check_plant(plant, "frame_pose", finalized=True)
    q = check_array("positions", positions, unit="rad or m", owner="frame_pose")
    if q.shape != (plant.num_positions(),):
        raise ValueError(f"frame_pose.positions must have length {plant.num_positions()} "
                         f"(plant.num_positions()), got shape {q.shape}")
    frame_F = find_frame(plant, frame, name="frame_pose.frame")
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    return frame_F.CalcPoseInWorld(context)
