# Frames looked up by name: the error for a name the plant does not have lists the frames it has, closest first.
"""Frames looked up by name.

A frame name that is not in the plant (or model instance) is an error whose
message lists the frames that are there, the closest matches first
(:func:`difflib.get_close_matches`), then the others in alphabetical order.

Example::

    frame = find_frame(plant, "tool0", name="task.frame")
    # ValueError: task.frame 'tool' is not a frame of the plant; its frames, closest first: 'tool0', ...
"""

from __future__ import annotations

import difflib

from pydrake.multibody.tree import FrameIndex, JointIndex

__all__ = ["find_frame", "frame_names", "frame_not_found_message"]

_SHOWN = 12


def frame_names(plant, instance=None) -> list[str]:
    """The names of the frames of ``plant`` (of model instance ``instance`` if given).

    The body frames and the file's own frames come first, then those Drake makes
    for joints and model instances, each group in alphabetical order.

    Args:
        plant: A MultibodyPlant.
        instance: A ModelInstanceIndex, or None for every frame of the plant.
    """
    if instance is None:
        indices = [FrameIndex(i) for i in range(plant.num_frames())]
    else:
        indices = plant.GetFrameIndices(instance)
    joint_frames = set()
    for j in range(plant.num_joints()):
        joint = plant.get_joint(JointIndex(j))
        joint_frames |= {joint.frame_on_parent().index(), joint.frame_on_child().index()}
    frames = [plant.get_frame(i) for i in indices]
    implicit = {f.name() for f in frames if not f.is_body_frame()
                and (f.index() in joint_frames or f.name().startswith("__model__"))}
    return sorted({f.name() for f in frames} - implicit) + sorted(implicit)


def frame_not_found_message(plant, name: str, frame, instance=None, *, where: str | None = None) -> str:
    """The message for a frame name ``frame`` (argument ``name``) that ``plant`` does not hold.

    Args:
        plant: The MultibodyPlant searched.
        name: The argument that named the frame (e.g. ``task.frame``).
        frame: The name asked for.
        instance: The ModelInstanceIndex searched, or None for the whole plant.
        where: What the frame is not, in words (default ``"a frame of the plant"`` or
            ``"a frame of model instance '<name>'"``).

    Returns:
        ``"<name> '<frame>' is not a frame of the plant; its frames, closest first: ..."``
        (the closest matches, then the order of :func:`frame_names`; at most 12 shown).
    """
    names = frame_names(plant, instance)
    if where is None:
        where = ("a frame of the plant" if instance is None
                 else f"a frame of model instance {plant.GetModelInstanceName(instance)!r}")
    close = difflib.get_close_matches(str(frame), names, n=5, cutoff=0.4)
    ordered = close + [n for n in names if n not in close]
    shown = ", ".join(repr(n) for n in ordered[:_SHOWN])
    more = f" and {len(ordered) - _SHOWN} more" if len(ordered) > _SHOWN else ""
    listed = "its frames, closest first:" if close else "its frames are"
    return f"{name} {frame!r} is not {where}; {listed} {shown}{more}"


def find_frame(plant, frame: str, *, name: str = "frame", instance=None, where: str | None = None):
    """The frame called ``frame`` in ``plant`` (in ``instance`` if given).

    Args:
        plant: A MultibodyPlant.
        frame: The frame's name.
        name: The argument that named it, for the error message.
        instance: A ModelInstanceIndex, or None to search the whole plant.
        where: As :func:`frame_not_found_message`.

    Raises:
        ValueError: No such frame (the message lists the frames there are, closest
            first), or the name is in several model instances.
    """
    if not isinstance(frame, str):
        raise ValueError(f"{name} must be a frame name (str), got {frame!r}")
    found = plant.HasFrameNamed(frame) if instance is None else plant.HasFrameNamed(frame, instance)
    if not found:
        raise ValueError(frame_not_found_message(plant, name, frame, instance, where=where))
    try:
        return plant.GetFrameByName(frame) if instance is None else plant.GetFrameByName(frame, instance)
    except RuntimeError as err:  # the name is in several model instances
        raise ValueError(f"{name} {frame!r}: {err}") from None
