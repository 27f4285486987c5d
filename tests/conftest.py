# The test suite's set-up: Drake's template-module lookup made cheap, and the slow tier.
"""Test-suite configuration.

- Each ``TemplateSystem`` instantiation names its module through
  ``pydrake.common.cpp_template._get_module_from_stack``, which calls ``inspect.stack()``: it reads
  every frame's source and scans ``sys.modules`` once per frame. Under pytest the stack is deep and
  importing ``drake_manip`` spent seconds there; the lookup below returns the same module (the
  one whose code runs ``frame`` levels up) from the frame's globals.
- ``slow``: the long simulations (the figures' full runs, the 7-DOF loops), listed in
  :data:`SLOW` by test id. ``pytest -m "not slow"`` (``make test-fast``) leaves them out.
"""

import sys

import pytest
from pydrake.common import cpp_template
from pydrake.systems import scalar_conversion


def _module_from_stack(frame=2):
    return sys.modules.get(sys._getframe(frame).f_globals.get("__name__"))


for _module in (cpp_template, scalar_conversion):
    if hasattr(_module, "_get_module_from_stack"):
        _module._get_module_from_stack = _module_from_stack


# Test ids ("file::test", without parameters) of the tests that take seconds each: whole-figure
# runs and long closed-loop simulations. A test of a listed file that is not there fails collection.
SLOW = frozenset()


def pytest_collection_modifyitems(config, items):
    modules = {}
    for item in items:
        file = item.nodeid.split("::", 1)[0].rsplit("/", 1)[-1]
        modules[file] = getattr(item, "module", None)
        if f"{file}::{getattr(item, 'originalname', item.name)}" in SLOW:
            item.add_marker(pytest.mark.slow)
    stale = sorted(test_id for test_id in SLOW
                   if (file_test := test_id.split("::", 1))[0] in modules
                   and not hasattr(modules[file_test[0]], file_test[1]))
    if stale:
        raise pytest.UsageError("tests/conftest.py SLOW names tests that do not exist: " + ", ".join(stale))
