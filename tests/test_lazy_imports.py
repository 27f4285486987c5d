# `import drake_manip` loads no subpackage until one of its names is used; every public name resolves.
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

# One fresh interpreter answers both subprocess checks in turn: what `import drake_manip` loads,
# then which figure modules `get_figure` imports (no figure module is loaded before it, the
# first check asserts so).
CHECK = """
import sys
import drake_manip
before = sorted(m for m in sys.modules if m.startswith("drake_manip."))
drake_before = sorted(m for m in sys.modules if m.startswith(("pydrake", "matplotlib")))
from drake_manip import PDController, build_one_dof_loop
print(before)
print("drake_manip.control" in sys.modules, "drake_manip.figures" in sys.modules)
from drake_manip.figures import get_figure
get_figure('fig7_09')
print(sorted(m for m in sys.modules if m.startswith('drake_manip.figures.')
             and not m.split('.')[-1].startswith('_')))
print(drake_before)
"""


@pytest.fixture(scope="module")
def fresh_interpreter():
    """The lines CHECK prints in a new Python process that imports this checkout."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-c", CHECK], capture_output=True, text=True, env=env,
                          timeout=300, check=True).stdout.splitlines()


def test_importing_the_package_loads_only_what_a_name_needs(fresh_interpreter):
    out = fresh_interpreter
    assert out[0] == "['drake_manip._lazy', 'drake_manip._version']"
    assert out[1] == "True False"
    assert out[3] == "[]"  # no pydrake, no matplotlib: `run` can fork its plot worker before Drake


def test_every_public_name_resolves_to_its_subpackage_object():
    import importlib

    import drake_manip

    for name in drake_manip.__all__:
        value = getattr(drake_manip, name)
        home = importlib.import_module(f"drake_manip.{drake_manip._HOMES[name]}")
        assert value is getattr(home, name), name
    assert set(drake_manip._HOMES) == set(drake_manip.__all__)


def test_a_figure_is_found_by_importing_only_its_own_module(fresh_interpreter):
    assert fresh_interpreter[1].split()[1] == "False"  # no figure module before get_figure
    assert fresh_interpreter[2] == "['drake_manip.figures.pd_goal']"


def test_the_source_scan_names_the_module_of_every_registered_figure():
    from drake_manip import figures

    for figure in figures.all_figures():
        assert figures._module_registering(figure.name) == figure.run.__module__.rsplit(".", 1)[-1]
        assert figures.get_figure(figure.name) is figure
