# pydrake's template classes record the module that defines them, found from one frame.
import inspect
import os
import subprocess
import sys
from pathlib import Path

import pytest

import pydrake.common.cpp_template as cpp_template
import pydrake.systems.scalar_conversion as scalar_conversion

import drake_manip  # noqa: F401  (installs the frame lookup)
from drake_manip._template_scope import module_from_frame
from drake_manip.control.pd import PDController_
from drake_manip.control.servo import UnitMassServo_

ROOT = Path(__file__).resolve().parents[1]


def _from_stack(frame=2):
    """pydrake's own lookup, the reference."""
    return inspect.getmodule(inspect.stack()[frame][0])


def _both():
    return _from_stack(), module_from_frame()


def test_the_lookup_finds_the_module_inspect_stack_finds():
    assert _both() == (sys.modules[__name__], sys.modules[__name__])
    assert module_from_frame(1) is sys.modules[__name__]
    assert cpp_template._get_module_from_stack is module_from_frame
    assert scalar_conversion._get_module_from_stack is module_from_frame


def test_library_templates_record_their_defining_module():
    assert PDController_._scope is sys.modules["drake_manip.control.pd"]
    assert UnitMassServo_._scope is sys.modules["drake_manip.control.servo"]


def test_a_template_defined_here_records_this_module():
    from pydrake.systems.framework import LeafSystem_
    from pydrake.systems.scalar_conversion import TemplateSystem

    @TemplateSystem.define("Here_")
    def Here_(T):
        class Impl(LeafSystem_[T]):
            def _construct(self, converter=None):
                LeafSystem_[T].__init__(self, converter)

            def _construct_copy(self, other, converter=None):
                Impl._construct(self, converter=converter)

        return Impl

    assert Here_._scope is sys.modules[__name__]
    assert isinstance(Here_[float](), LeafSystem_[float])



@pytest.mark.parametrize("module, name", [("drake_manip.robots.friction", "JointFriction"),
                                          ("drake_manip.control.pd", "PDController"),
                                          ("drake_manip.loops.trajectories",
                                           "DesiredTrajectorySource")])
def test_a_system_module_imported_first_has_the_lookup_and_real_names(module, name):
    """``import drake_manip`` no longer installs the lookup: each package of systems does."""
    check = (f"import {module} as m, pydrake.common.cpp_template as t\n"
             f"print(t._get_module_from_stack.__module__, m.{name}.__name__, m.{name}_._scope is m)")
    out = subprocess.run([sys.executable, "-c", check], capture_output=True, text=True, timeout=120,
                         check=True, env=dict(os.environ, PYTHONPATH=str(ROOT))).stdout.split()
    assert out == ["drake_manip._template_scope", name, "True"]


def test_every_module_that_defines_templates_installs_the_lookup_first():
    package = ROOT / "drake_manip"
    defining = [p for p in package.rglob("*.py")
                if 'define("' in p.read_text() and p.name != "_template_scope.py"]
    assert len(defining) >= 16
    for path in defining:
        text = path.read_text()
        assert "from .. import _template_scope" in text, path
        assert text.index("from .. import _template_scope") < text.index('define("'), path
