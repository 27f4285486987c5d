# The visual and collision geometry of a user's robot file: what Drake can read is kept with absolute mesh paths, the rest is dropped with the reason.
"""Visual and collision geometry of a user's robot file, edited before Drake parses it.

``geometry="readable"`` keeps primitive shapes and the meshes Drake can read
(:data:`COLLISION_MESH_EXTENSIONS`, :data:`VISUAL_MESH_EXTENSIONS`) and can find,
with their URIs made absolute ``file://`` paths; ``"none"`` drops every visual
and collision (a dynamics-only load); ``"keep"`` keeps everything, with the URIs
that resolve made absolute. A URDF material's texture is resolved the same way
(one that cannot be found is dropped, the material drawn in its colour, or
white); a dynamics-only load drops the file's materials with its visuals.

Example::

    dropped, _ = edit_geometry(root, "urdf", "readable", PackageResolver(path, None))
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from .urdf_sources import local_name

__all__ = ["COLLISION_MESH_EXTENSIONS", "GEOMETRY_MODES", "VISUAL_MESH_EXTENSIONS", "edit_geometry"]

GEOMETRY_MODES = ("readable", "none", "keep")
"""``readable``: drop what Drake cannot read; ``none``: drop all geometry; ``keep``: keep all geometry."""

COLLISION_MESH_EXTENSIONS = (".obj", ".vtk", ".gltf")
"""Mesh files Drake's proximity geometry accepts."""

VISUAL_MESH_EXTENSIONS = (".obj", ".gltf", ".dae")
"""Mesh files Drake's Meshcat draws."""


def _mesh_elements(geometry_owner, file_type):
    """(element, uri, set_uri) of the mesh inside a <visual>/<collision>, or None."""
    for element in geometry_owner.iter():
        if local_name(element.tag) != "mesh":
            continue
        if file_type == "urdf":
            uri = element.get("filename")
            if uri is not None:
                return element, uri, lambda value, e=element: e.set("filename", value)
        else:
            for child in element:
                if local_name(child.tag) == "uri" and child.text:
                    return element, child.text.strip(), lambda value, c=child: setattr(c, "text", value)
    return None


def edit_geometry(root, file_type: str, mode: str, resolver):
    """Drops unreadable (or all) visual/collision elements and makes mesh and texture URIs absolute.

    Args:
        root: The file's XML tree (edited in place).
        file_type: ``"urdf"`` or ``"sdf"``.
        mode: One of :data:`GEOMETRY_MODES`.
        resolver: The file's :class:`~drake_manip.robots.urdf_sources.PackageResolver`.

    Returns:
        ``(dropped, rewritten)``: one line per element left out, with the reason, and
        whether a ``package://`` or ``model://`` URI was rewritten.
    """
    dropped = []
    rewritten = False
    for link in root.iter():
        if local_name(link.tag) != "link":
            continue
        for element in list(link):
            role = local_name(element.tag)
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
            path, reason = resolver.resolve(uri)
            allowed = COLLISION_MESH_EXTENSIONS if role == "collision" else VISUAL_MESH_EXTENSIONS
            if mode == "keep":
                if path is not None:
                    set_uri("file://" + path)
                    rewritten = rewritten or "://" in uri and not uri.startswith("file://")
            elif path is None:
                link.remove(element)
                dropped.append(f"{label}: {uri} ({reason})")
            elif Path(path).suffix.lower() not in allowed:
                link.remove(element)
                dropped.append(f"{label}: {uri} (Drake reads {', '.join(allowed)} for {role} meshes)")
            else:
                set_uri("file://" + path)
    if file_type == "urdf":
        for material in [m for m in root if m.tag == "material"] if mode == "none" else []:
            root.remove(material)  # no visual is left to use it
        for material in root.iter("material"):
            for texture in [t for t in material if t.tag == "texture" and t.get("filename")]:
                path, reason = resolver.resolve(texture.get("filename"))
                if path is not None:
                    texture.set("filename", "file://" + path)
                    rewritten = True
                elif mode != "keep":
                    material.remove(texture)
                    plain = material.find("color") is None
                    if plain:
                        ET.SubElement(material, "color", rgba="1 1 1 1")
                    dropped.append(f"material {material.get('name')!r} texture: {texture.get('filename')} "
                                   f"({reason})" + ("; drawn white" if plain else ""))
    return dropped, rewritten
