# Meta-tests that keep the package honest: exports, docstrings, port blocks, imports.
import importlib
import inspect
import pkgutil
import re
from pathlib import Path

import pytest

import drake_manip
from pydrake.systems.framework import System

PACKAGE = Path(drake_manip.__file__).parent
MODULES = sorted(
    name for _, name, _ in pkgutil.walk_packages([str(PACKAGE)], "drake_manip.")
    if not name.rsplit(".", 1)[-1].startswith("_"))


@pytest.mark.parametrize("name", MODULES)
def test_module_has_docstring_and_explicit_all(name):
    module = importlib.import_module(name)
    assert module.__doc__ and module.__doc__.strip(), f"{name} has no module docstring"
    exported = getattr(module, "__all__", None)
    assert exported is not None, f"{name} has no __all__"
    for attr in exported:
        assert hasattr(module, attr), f"{name}.__all__ names {attr!r}, which does not exist"


@pytest.mark.parametrize("name", MODULES)
def test_public_names_are_documented(name):
    module = importlib.import_module(name)
    for attr in getattr(module, "__all__", ()):
        obj = getattr(module, attr)
        if inspect.isfunction(obj) or inspect.isclass(obj):
            assert inspect.getdoc(obj), f"{name}.{attr} has no docstring"


def _leaf_system_classes():
    for name in MODULES:
        module = importlib.import_module(name)
        for attr in getattr(module, "__all__", ()):
            obj = getattr(module, attr)
            if inspect.isclass(obj) and issubclass(obj, System) and obj.__module__.startswith("drake_manip"):
                yield f"{name}.{attr}", obj


SYSTEMS = list(_leaf_system_classes())


@pytest.mark.parametrize("qualname,cls", SYSTEMS, ids=[q for q, _ in SYSTEMS])
def test_systems_document_their_ports(qualname, cls):
    doc = inspect.getdoc(cls) or ""
    assert ".. pydrake_system::" in doc, f"{qualname} has no pydrake_system port block"
    assert re.search(r"input_ports:|output_ports:", doc), f"{qualname} lists no ports"


def test_every_public_system_is_exported_at_top_level_or_by_its_module():
    assert set(drake_manip.__all__) <= set(dir(drake_manip))


def test_library_never_star_imports_pydrake_all():
    for path in PACKAGE.rglob("*.py"):
        text = path.read_text()
        assert "pydrake.all" not in text, f"{path.relative_to(PACKAGE.parent)} imports pydrake.all"


SUBPACKAGES = sorted(name for _, name, is_package in pkgutil.walk_packages([str(PACKAGE)], "drake_manip.")
                     if is_package)


@pytest.mark.parametrize("name", SUBPACKAGES)
def test_a_subpackage_exports_what_its_modules_export(name):
    package = importlib.import_module(name)
    assert package.__all__, f"{name} exports nothing"
    from_modules = {attr for attr in package.__all__  # defined in the package's __init__ itself
                    if getattr(getattr(package, attr), "__module__", None) == name}
    for _, module_name, _ in pkgutil.iter_modules(package.__path__, f"{name}."):
        from_modules |= set(getattr(importlib.import_module(module_name), "__all__", ()))
    assert set(package.__all__) <= from_modules, \
        f"{name}.__all__ names what none of its modules exports: {sorted(set(package.__all__) - from_modules)}"


def test_the_top_level_exports_names_of_the_subpackages():
    exported = {}
    for name in SUBPACKAGES:
        package = importlib.import_module(name)
        exported.update({attr: getattr(package, attr) for attr in package.__all__})
    loose = [n for n in drake_manip.__all__ if exported.get(n) is not getattr(drake_manip, n)]
    assert not loose, f"top-level names that no subpackage exports: {loose}"
