# Every template system the package exports has its own name and its constructor's signature.
import importlib
import inspect
import pkgutil
import pydoc

import pytest
from pydrake.systems.framework import LeafSystem

import drake_manip


def exported_systems():
    found = {}
    for info in pkgutil.walk_packages(drake_manip.__path__, "drake_manip."):
        if info.name == "drake_manip.__main__":
            continue
        module = importlib.import_module(info.name)
        for name in getattr(module, "__all__", ()):
            obj = getattr(module, name, None)
            if (isinstance(obj, type) and issubclass(obj, LeafSystem)
                    and "_construct" in obj.__dict__):
                found[name] = obj
    return sorted(found.items())


SYSTEMS = exported_systems()


def test_the_package_exports_template_systems():
    assert "PDController" in dict(SYSTEMS) and len(SYSTEMS) > 10


@pytest.mark.parametrize("name, cls", SYSTEMS, ids=[n for n, _ in SYSTEMS])
def test_signature_and_name_come_from_the_constructor(name, cls):
    code = cls.__dict__["_construct"].__code__
    count = code.co_argcount + code.co_kwonlyargcount
    count += bool(code.co_flags & inspect.CO_VARARGS) + bool(code.co_flags & inspect.CO_VARKEYWORDS)
    expected = [a for a in code.co_varnames[:count] if a not in ("self", "converter")]
    assert list(inspect.signature(cls).parameters) == expected
    assert list(inspect.signature(cls.__init__).parameters) == ["self", *expected]
    assert cls.__name__ == cls.__qualname__ == name
    header = pydoc.render_doc(cls, renderer=pydoc.plaintext).splitlines()[2]
    assert header.startswith(f"class {name}(") and "\U0001d4e3" not in header
