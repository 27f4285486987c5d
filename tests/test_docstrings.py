# Every public function's and constructor's arguments are named in its docstring.
"""The names in the top level's and each subpackage's ``__all__``: a function's parameters, and a
class's constructor parameters (a TemplateSystem's ``_construct``, else ``__init__``), appear in
the docstring of the function or of the class or its constructor. ``self``, ``converter`` and
``*args`` / ``**kwargs`` are left out.
"""

import collections
import importlib
import inspect
import pkgutil
import re
from pathlib import Path

import drake_manip

PACKAGE = Path(drake_manip.__file__).parent
SKIPPED = {"self", "cls", "converter"}
SUBPACKAGES = ["drake_manip"] + sorted(
    name for _, name, is_package in pkgutil.walk_packages([str(PACKAGE)], "drake_manip.")
    if is_package)


def _constructor(cls):
    """The function whose parameters a user passes when constructing ``cls``, or None."""
    for klass in cls.__mro__:
        if not klass.__module__.startswith("drake_manip"):
            continue
        for name in ("_construct", "__init__"):
            function = klass.__dict__.get(name)
            if inspect.isfunction(function):
                return function
    return None


def _parameters(function):
    return [p.name for p in inspect.signature(function).parameters.values()
            if p.name not in SKIPPED and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]


def _public_objects():
    """``{(defining module, qualified name): object}`` over every subpackage's ``__all__``."""
    found = {}
    for package in SUBPACKAGES:
        module = importlib.import_module(package)
        for name in getattr(module, "__all__", ()):
            obj = getattr(module, name)
            if (inspect.isfunction(obj) or inspect.isclass(obj)) and \
                    getattr(obj, "__module__", "").startswith("drake_manip"):
                found[(obj.__module__, obj.__qualname__)] = obj
    return found


def missing_arguments() -> dict[str, list[str]]:
    """``{module: ["name(argument, ...)", ...]}``: the public arguments no docstring names."""
    missing = collections.defaultdict(list)
    for (module, qualname), obj in sorted(_public_objects().items()):
        if inspect.isclass(obj):
            function = _constructor(obj)
            if function is None:
                continue
            doc = (inspect.getdoc(obj) or "") + "\n" + (inspect.getdoc(function) or "")
        else:
            function, doc = obj, inspect.getdoc(obj) or ""
        absent = [p for p in _parameters(function) if not re.search(rf"\b{re.escape(p)}\b", doc)]
        if absent:
            missing[module].append(f"{qualname}({', '.join(absent)})")
    return dict(missing)


def test_the_public_api_is_found():
    objects = _public_objects().values()
    assert {"LoopBuilder", "make_plant", "crossing_times", "register"} <= {o.__name__ for o in objects}
    assert drake_manip.PDController in objects


def test_the_constructor_of_a_template_system_is_its_construct():
    assert _parameters(_constructor(drake_manip.PDController))[:2] == ["kp", "kv"]


def test_every_public_argument_is_in_its_docstring():
    missing = missing_arguments()
    report = "\n".join(f"{module}: {'; '.join(entries)}" for module, entries in missing.items())
    count = sum(len(entries) for entries in missing.values())
    print(report)
    assert not missing, f"{count} public callables leave arguments out of their docstrings:\n{report}"
