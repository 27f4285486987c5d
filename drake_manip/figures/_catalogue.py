# The figures' identities read from the figure modules' source, without importing them.
"""The ``Figure(...)`` calls of a figure module, read with :mod:`ast`.

A figure module registers its figures with ``register(Figure(name=..., ...))``.
:func:`read_entries` evaluates the identity keywords of those calls (``name``,
``number``, ``title``, ``section``, ``equations``, ``options``, the durations,
``ranges``) from literals, the module's own top-level constants and arithmetic
on them, so that ``drake-manip list`` and ``--help`` need no Drake import.

Example::

    from pathlib import Path
    entries = read_entries(Path("drake_manip/figures/pd_goal.py"), "pd_goal")
    entries[0].name            # "fig7_09"
"""

from __future__ import annotations

import ast
import functools
import operator
from pathlib import Path

__all__ = ["IDENTITY_FIELDS", "find_entry", "read_entries"]

IDENTITY_FIELDS = ("name", "number", "title", "section", "equations", "options",
                   "default_duration", "min_duration", "max_duration", "ranges")
"""The keywords of ``Figure`` read from the source; ``run``, ``diagram``, ``blocks`` are not."""

_POSITIONAL = ("name", "number", "title", "section", "equations", "run", "options",
               "default_duration", "diagram", "blocks")

_OPERATORS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
              ast.Div: operator.truediv, ast.Pow: operator.pow, ast.USub: operator.neg,
              ast.UAdd: operator.pos}


class NotLiteral(Exception):
    """An expression this reader does not evaluate (a call, an attribute, an unknown name)."""


def _value(node, names: dict):
    if isinstance(node, ast.Constant):
        return node.value
    if isinstance(node, (ast.Tuple, ast.List)):
        return tuple(_value(e, names) for e in node.elts)
    if isinstance(node, ast.Name) and node.id in names:
        return names[node.id]
    if isinstance(node, ast.BinOp) and type(node.op) in _OPERATORS:
        return _OPERATORS[type(node.op)](_value(node.left, names), _value(node.right, names))
    if isinstance(node, ast.UnaryOp) and type(node.op) in _OPERATORS:
        return _OPERATORS[type(node.op)](_value(node.operand, names))
    raise NotLiteral(ast.dump(node)[:80])


def _constants(tree) -> dict:
    """The module's top-level ``NAME = literal`` assignments (later ones win)."""
    names = {}
    for node in tree.body:
        targets = (node.targets if isinstance(node, ast.Assign)
                   else [node.target] if isinstance(node, ast.AnnAssign) and node.value else [])
        for target in targets:
            if isinstance(target, ast.Tuple) and isinstance(node.value, ast.Tuple):
                pairs = list(zip(target.elts, node.value.elts))  # A, B = 1, 2
            else:
                pairs = [(target, node.value)]
            for name, value in pairs:
                if isinstance(name, ast.Name):
                    try:
                        names[name.id] = _value(value, names)
                    except NotLiteral:
                        names.pop(name.id, None)
    return names


def read_entries(path: Path, module: str):
    """The :class:`~drake_manip.figures.FigureEntry` of every ``Figure(...)`` call in ``path``.

    Args:
        path: The figure module's source file.
        module: Its name in :mod:`drake_manip.figures` (e.g. ``"pd_goal"``).

    Returns:
        The entries in source order, or None when an identity keyword is not literal
        (the caller imports the module instead).
    """
    path = Path(path)
    found = _read(str(path), module, path.stat().st_mtime_ns)
    return None if found is None else list(found)


@functools.lru_cache(maxsize=None)
def _read(path: str, module: str, mtime_ns: int):
    """:func:`read_entries` of one version of a file (its modification time in the key)."""
    from . import FigureEntry

    tree = ast.parse(Path(path).read_text(encoding="utf-8"))
    names = _constants(tree)
    entries = []
    for node in ast.walk(tree):
        if not (isinstance(node, ast.Call) and getattr(node.func, "id", None) == "Figure"):
            continue
        given = dict(zip(_POSITIONAL, node.args))
        given.update((k.arg, k.value) for k in node.keywords if k.arg is not None)
        if any(k.arg is None for k in node.keywords) or "name" not in given:
            return None
        try:
            fields = {k: _value(v, names) for k, v in given.items() if k in IDENTITY_FIELDS}
        except NotLiteral:
            return None
        entries.append(FigureEntry(module=module, **fields))
    return tuple(entries)


def find_entry(name: str):
    """The :class:`~drake_manip.figures.FigureEntry` called ``name``, or None.

    Only the figure modules whose source holds the literal ``"name"`` are read (a figure
    named through a constant, or registered from elsewhere, gives None: the caller reads the
    whole :func:`~drake_manip.figures.catalogue`).

    Args:
        name: The figure's name, e.g. ``"fig7_09"``.
    """
    from . import __path__ as folders, _figure_modules

    for module in _figure_modules():
        path = Path(folders[0], f"{module}.py")
        if not path.is_file() or f'"{name}"' not in path.read_text(encoding="utf-8"):
            continue
        for entry in read_entries(path, module) or ():
            if entry.name == name:
                return entry
    return None
