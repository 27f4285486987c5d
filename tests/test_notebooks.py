# Every notebook in notebooks/ runs top to bottom, shortened by DRAKE_MANIP_TEST=1, on this interpreter.
import json
import os
import sys
from pathlib import Path

import nbformat
import pytest
from jupyter_client.kernelspec import KernelSpecManager
from jupyter_client.manager import KernelManager
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
KERNEL = "drake-manip-test"
CHECK = ("import os, sys, drake_manip\nprint(sys.executable)\nprint(os.environ.get('DRAKE_MANIP_TEST'))\n"
         "print(drake_manip.__file__)")


@pytest.fixture(scope="module")
def kernel_specs(tmp_path_factory):
    """A kernel spec of this very interpreter (whatever other kernels the machine has)."""
    kernels = tmp_path_factory.mktemp("jupyter") / "kernels"
    spec = kernels / KERNEL
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "drake_manip tests", "language": "python",
        # The kernel imports this checkout's drake_manip, as the tests do.
        "env": {"DRAKE_MANIP_TEST": "1",
                "PYTHONPATH": os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")]))},
    }))
    return KernelSpecManager(kernel_dirs=[str(kernels)])


def test_the_notebooks_are_there():
    names = [p.name for p in NOTEBOOKS]
    assert names == ["01_one_dof_control.ipynb", "02_joint_space_control.ipynb",
                     "03_operational_space_control.ipynb"]
    for path in NOTEBOOKS:
        text = path.read_text()
        assert "DRAKE_MANIP_TEST" in text, f"{path.name} does not shorten its runs under test"
        nb = nbformat.read(path, as_version=4)
        nbformat.validate(nb)
        assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code"), (
            f"{path.name} is stored with outputs")


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_the_notebook_runs(path, kernel_specs, tmp_path):
    nb = nbformat.read(path, as_version=4)
    nb.cells.append(nbformat.v4.new_code_cell(CHECK))
    km = KernelManager(kernel_name=KERNEL, kernel_spec_manager=kernel_specs)
    client = NotebookClient(nb, km=km, timeout=300, allow_errors=False,
                            resources={"metadata": {"path": str(tmp_path)}})
    client.execute()  # raises CellExecutionError naming the failing cell
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    executable, flag, package = nb.cells[-1].outputs[0]["text"].split()
    assert (executable, flag) == (sys.executable, "1")
    assert Path(package).resolve() == (ROOT / "drake_manip" / "__init__.py").resolve()
    kinds = {k for o in outputs if o.output_type == "display_data" for k in o.data}
    assert "image/svg+xml" in kinds, f"{path.name} shows no Graphviz picture"
    assert "image/png" in kinds, f"{path.name} shows no plot"
