# A user's robot file as edited XML that keeps its line numbers, its package:// resolution, and Drake's messages cited at the user's file and line.
"""Robot description files read, edited and parsed so that every message cites the user's file.

- :func:`read_source` parses a URDF or SDF file into an ``ElementTree`` (tags and
  prefixes such as ``drake:`` kept as written) and records the line of every
  element; :func:`write_source` serializes the edited tree so that every element
  that remains starts on its line in the user's file. Drake's messages about the
  edited text then carry the user's line numbers.
- :class:`PackageResolver` resolves ``package://NAME/...`` and ``model://NAME/...``:
  from the ``package_map`` argument (name to folder), the parser's package map,
  then the package folders around the file: the nearest folder above it with a
  ``package.xml`` that declares NAME or is itself called NAME, a sibling package
  folder called NAME, and last the nearest package folder above the file whatever
  its ``package.xml`` calls itself.
- :func:`parse_models` hands the text to Drake's parser and turns Drake's
  warnings (its ``drake`` logger) into Python warnings and its errors into a
  ``ValueError``, both citing ``<user file>:<line>`` instead of
  ``<literal-string>.urdf`` (or sdformat's ``<data-string>``).

Example::

    root, lines = read_source(path)
    instances = parse_models(parser, write_source(root, lines), "urdf", path)
"""

from __future__ import annotations

import logging
import os
import re
import warnings
import xml.etree.ElementTree as ET
from pathlib import Path
from xml.parsers import expat
from xml.sax.saxutils import escape, quoteattr

__all__ = [
    "PackageResolver",
    "UserRobotWarning",
    "cite",
    "check_masses",
    "local_name",
    "merge_duplicate_materials",
    "parse_models",
    "read_source",
    "write_source",
]


class UserRobotWarning(UserWarning):
    """A warning about a user's robot file: it names the file and the line."""


def local_name(tag: str) -> str:
    """The tag without its namespace prefix (``drake:rotor_inertia`` -> ``rotor_inertia``).

    Args:
        tag: An element's tag.
    """
    return tag.rsplit("}", 1)[-1].rsplit(":", 1)[-1]


def read_source(path: Path):
    """``(root, lines)``: the file's XML tree and the line each element starts on.

    Args:
        path: A URDF or SDF file.

    Raises:
        ValueError: The file is not well-formed XML (the message names the file and line).
    """
    builder = ET.TreeBuilder()
    parser = expat.ParserCreate()
    lines = {}

    def start(tag, attrs):
        lines[builder.start(tag, attrs)] = parser.CurrentLineNumber

    parser.StartElementHandler = start
    parser.EndElementHandler = builder.end
    parser.CharacterDataHandler = builder.data
    parser.ordered_attributes = False
    try:
        parser.Parse(Path(path).read_bytes(), True)
        root = builder.close()
    except (expat.ExpatError, AssertionError) as err:
        raise ValueError(f"{path} is not a valid XML file: {err}") from None
    return root, lines


def cite(path, lines, element) -> str:
    """``"<path>:<line>"`` of ``element`` (just the path when its line is unknown).

    Args:
        path: The user's file.
        lines: The line table of :func:`read_source`.
        element: An element of that file's tree.
    """
    line = lines.get(element)
    return f"{path}:{line}" if line else str(path)


def _text(value: str) -> str:
    return escape(value.replace("\r", " ").replace("\n", " "))


def write_source(root, lines) -> str:
    """The XML text of ``root`` with every element starting on its line in ``lines``.

    Whitespace between elements is replaced by the newlines that put each element
    on its original line; comments are dropped. Text content is kept (newlines in
    it become spaces).

    Args:
        root: The (edited) tree of :func:`read_source`.
        lines: Its line table.
    """
    out = []
    line = 1

    def emit(text):
        nonlocal line
        out.append(text)
        line += text.count("\n")

    def visit(element):
        target = lines.get(element)
        if target is not None and line < target:
            emit("\n" * (target - line))
        attrs = "".join(f" {key}={quoteattr(value)}" for key, value in element.attrib.items())
        text = element.text if element.text and element.text.strip() else ""
        if len(element) == 0 and not text:
            emit(f"<{element.tag}{attrs}/>")
        else:
            emit(f"<{element.tag}{attrs}>{_text(text)}")
            for child in element:
                visit(child)
                if child.tail and child.tail.strip():
                    emit(_text(child.tail))
            emit(f"</{element.tag}>")

    visit(root)
    return "".join(out) + "\n"


def _package_name(package_xml: Path) -> str | None:
    try:
        root = ET.parse(package_xml).getroot()
    except (ET.ParseError, OSError):
        return None
    name = root.findtext("name")
    return name.strip() if name else None


class PackageResolver:
    """Finds the folders of the packages a robot file names in its ``package://`` URIs.

    Args:
        path: The robot file.
        drake_map: The parser's PackageMap (consulted after ``package_map``).
        package_map: Mapping of package name to folder, consulted first.
    """

    def __init__(self, path: Path, drake_map, package_map=None):
        self.path = Path(path).resolve()
        self.drake_map = drake_map
        self.package_map = {name: Path(folder).resolve() for name, folder in (package_map or {}).items()}
        self.enclosing = []  # (folder, declared name), nearest first
        for folder in self.path.parents:
            if (folder / "package.xml").is_file():
                self.enclosing.append((folder, _package_name(folder / "package.xml")))

    def folder(self, name: str) -> tuple[Path | None, str]:
        """``(folder, how)`` of package ``name``, or ``(None, reason)``.

        Args:
            name: The package name of a ``package://name/...`` URI.
        """
        if name in self.package_map:
            return self.package_map[name], "package_map"
        if self.drake_map is not None and self.drake_map.Contains(name):
            return Path(self.drake_map.GetPath(name)), "the parser's package map"
        for folder, declared in self.enclosing:
            if declared == name or folder.name == name:
                return folder, f"the package folder {folder}"
        for folder, _ in self.enclosing:
            sibling = folder.parent / name
            if (sibling / "package.xml").is_file():
                return sibling, f"the package folder {sibling}"
        if self.enclosing:
            folder, declared = self.enclosing[0]
            return folder, f"the package folder {folder} that holds the file (its package.xml names {declared!r})"
        return None, f"unknown package {name!r}"

    def resolve(self, uri: str) -> tuple[str | None, str]:
        """``(absolute file path or None, reason)`` for a mesh or texture URI of the file.

        Args:
            uri: ``package://``, ``model://``, ``file://``, absolute or relative (to the file).
        """
        for scheme in ("package://", "model://"):
            if uri.startswith(scheme):
                package, _, rest = uri[len(scheme):].partition("/")
                folder, how = self.folder(package)
                if folder is None:
                    return None, how
                path = folder / rest
                return (str(path), "") if path.is_file() else (None, f"no file {path} (package {package!r} from {how})")
        if uri.startswith("file://"):
            path = Path(uri[len("file://"):])
        elif re.match(r"^[A-Za-z][A-Za-z0-9+.-]*://", uri):
            return None, f"unsupported URI scheme in {uri!r}"
        else:
            path = Path(uri) if os.path.isabs(uri) else self.path.parent / uri
        return (str(path), "") if path.is_file() else (None, f"no file {path}")


_LITERAL = re.compile(r"<literal-string>\.(urdf|sdf)|<data-string>")


class _Capture(logging.Filter):
    """Holds back the ``drake`` logger's warnings and errors while a file is parsed."""

    def __init__(self):
        super().__init__()
        self.records = []

    def filter(self, record):
        if record.levelno < logging.WARNING:
            return True
        self.records.append(record)
        return False


def parse_models(parser, text: str | None, file_type: str, path: Path) -> list:
    """Drake's ``AddModels`` of ``text`` (or of ``path`` itself when ``text`` is None).

    Drake's warnings are re-issued as :class:`UserRobotWarning` and its errors as
    ``ValueError``, with ``<literal-string>.urdf`` (``<data-string>`` for SDF) replaced
    by ``path`` (the text keeps the file's line numbers, see :func:`write_source`).

    Args:
        parser: A Drake Parser.
        text: The edited file text, or None to parse ``path`` unchanged.
        file_type: ``"urdf"`` or ``"sdf"``.
        path: The user's file.

    Returns:
        The model instances added.
    """
    logger = logging.getLogger("drake")
    capture = _Capture()
    logger.addFilter(capture)
    try:
        if text is None:
            return parser.AddModels(str(path))
        return parser.AddModelsFromString(text, file_type)
    except RuntimeError as err:
        message = _LITERAL.sub(str(path), str(err))
        raise ValueError(message if str(path) in message else f"{path}: {message}") from None
    finally:
        logger.removeFilter(capture)
        for record in capture.records:
            warnings.warn(_LITERAL.sub(str(path), record.getMessage()), UserRobotWarning, stacklevel=3)


def _material_signature(material):
    color = material.find("color")
    texture = material.find("texture")
    rgba = tuple(float(v) for v in color.get("rgba", "").split()) if color is not None else None
    return rgba, texture.get("filename") if texture is not None else None


def merge_duplicate_materials(root, lines, path) -> list[str]:
    """Keeps the first definition of each URDF ``<material name=...>``; returns the names redefined.

    A later definition of the same name with a different colour or texture (which
    Drake refuses) becomes a reference to the first, with one
    :class:`UserRobotWarning` per material naming it, the file and the line of the
    redefinition. Identical redefinitions become references silently.

    Args:
        root: A URDF tree (edited in place).
        lines: Its line table.
        path: The user's file.
    """
    first = {}
    redefined = []
    for material in root.iter("material"):
        name = material.get("name")
        if name is None or not any(c.tag in ("color", "texture") for c in material):
            continue
        signature = _material_signature(material)
        if name not in first:
            first[name] = (material, signature)
            continue
        if signature != first[name][1] and name not in redefined:
            redefined.append(name)
            warnings.warn(f"{cite(path, lines, material)}: material {name!r} is defined again, "
                          f"differently (first at {cite(path, lines, first[name][0])}); the first "
                          "definition is kept", UserRobotWarning, stacklevel=3)
        for child in list(material):
            material.remove(child)
    return redefined


def check_masses(root, lines, file_type: str, path) -> None:
    """Refuses a link whose mass is negative or not finite (Drake would load its absolute value).

    Args:
        root: The file's tree.
        lines: Its line table.
        file_type: ``"urdf"`` or ``"sdf"``.
        path: The user's file.

    Raises:
        ValueError: The message names the link, the file and the line.
    """
    for link in root.iter():
        if local_name(link.tag) != "link":
            continue
        inertial = next((e for e in link if local_name(e.tag) == "inertial"), None)
        mass = None if inertial is None else next((e for e in inertial if local_name(e.tag) == "mass"), None)
        if mass is None:
            continue
        text = mass.get("value") if file_type == "urdf" else mass.text
        try:
            value = float(text)
        except (TypeError, ValueError):
            raise ValueError(f"{cite(path, lines, mass)}: link {link.get('name')!r} has mass {text!r}; "
                             "a mass must be a number >= 0 (kg)") from None
        if not (value >= 0.0 and value != float("inf")):
            raise ValueError(f"{cite(path, lines, mass)}: link {link.get('name')!r} has mass "
                             f"{value!r}; a mass must be finite and >= 0 (kg)")
