# The package's layers: no module imports a module of a higher layer (read from the source with ast).
"""Every ``import`` and ``from ... import`` statement of the package, relative ones resolved and
those inside functions included (``if TYPE_CHECKING:`` blocks left out), goes to the same or a
lower layer:

    base (_checks, _files, _lazy, _template_scope, _version) < design < robots < control < loops < analysis < studies < output
    < figures < the top level (cli, __main__, __init__)

A subpackage's ``__init__`` belongs to its subpackage; a module may import its own subpackage.
"""

import ast
from pathlib import Path

import pytest

PACKAGE_DIR = Path(__file__).resolve().parent.parent / "drake_manip"
PACKAGE = "drake_manip"
LAYERS = ("base", "design", "robots", "control", "loops", "analysis", "studies", "output", "figures",
          "top")
BASE_MODULES = ("_checks", "_files", "_lazy", "_template_scope", "_version")


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE_DIR.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_module_name(p): p for p in sorted(PACKAGE_DIR.rglob("*.py"))}


def layer(module: str) -> str:
    """The layer of a module of the package, by its dotted name."""
    parts = module.split(".")
    if parts[0] != PACKAGE:
        raise ValueError(f"{module} is not in {PACKAGE}")
    if len(parts) == 1 or parts[1] in ("cli", "__main__"):
        return "top"
    if parts[1] in BASE_MODULES:
        return "base"
    if parts[1] not in LAYERS:
        raise ValueError(f"{module}: {parts[1]!r} is in no layer; add it to LAYERS")
    return parts[1]


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING"
            or isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


class _Imports(ast.NodeVisitor):
    """The package's modules a module imports: ``(line, target)`` pairs."""

    def __init__(self, module: str, is_package: bool):
        self.package = module if is_package else module.rpartition(".")[0]
        self.found: list[tuple[int, str]] = []

    def visit_If(self, node: ast.If):
        if _is_type_checking(node.test):
            for child in node.orelse:
                self.visit(child)
            return
        self.generic_visit(node)

    def visit_Import(self, node: ast.Import):
        for alias in node.names:
            if alias.name.split(".")[0] == PACKAGE:
                self.found.append((node.lineno, alias.name))

    def visit_ImportFrom(self, node: ast.ImportFrom):
        if node.level:
            base = self.package.split(".")
            if node.level > 1:
                base = base[:-(node.level - 1)]
            source = ".".join(base + ([node.module] if node.module else []))
        else:
            source = node.module or ""
        if source.split(".")[0] != PACKAGE:
            return
        for alias in node.names:
            submodule = f"{source}.{alias.name}"
            self.found.append((node.lineno, submodule if submodule in MODULES else source))


def imports(module: str) -> list[tuple[int, str]]:
    """``(line, imported module)`` for each import of the package's modules in ``module``."""
    path = MODULES[module]
    visitor = _Imports(module, path.name == "__init__.py")
    visitor.visit(ast.parse(path.read_text(), filename=str(path)))
    return visitor.found


def violations() -> list[str]:
    """Each import of a higher layer, as ``module:line imports target (layer < layer)``."""
    rank = {name: i for i, name in enumerate(LAYERS)}
    found = []
    for module in MODULES:
        own = layer(module)
        for line, target in imports(module):
            if rank[layer(target)] > rank[own]:
                found.append(f"{module}:{line} ({own}) imports {target} ({layer(target)})")
    return found


def test_every_module_is_in_a_layer():
    for module in MODULES:
        assert layer(module) in LAYERS


def test_the_resolver_reads_relative_function_level_and_type_checking_imports():
    source = (
        "from __future__ import annotations\n"
        "from typing import TYPE_CHECKING\n"
        "import drake_manip.design.gains\n"
        "from . import gains\n"
        "from .. import _checks\n"
        "from ..robots import make_plant\n"
        "if TYPE_CHECKING:\n"
        "    from ..figures import Figure\n"
        "def f():\n"
        "    from .. import loops, __version__\n"
        "    from ..output.export import save\n"
    )
    visitor = _Imports("drake_manip.design.two_link", is_package=False)
    visitor.visit(ast.parse(source))
    assert [target for _, target in visitor.found] == [
        "drake_manip.design.gains", "drake_manip.design.gains", "drake_manip._checks",
        "drake_manip.robots", "drake_manip.loops", "drake_manip", "drake_manip.output.export"]
    assert layer("drake_manip.design") == layer("drake_manip.design.gains") == "design"
    assert layer("drake_manip") == layer("drake_manip.cli") == "top"


def test_no_module_imports_a_higher_layer():
    found = violations()
    assert not found, "imports of a higher layer:\n" + "\n".join(found)


@pytest.mark.parametrize("module", sorted(MODULES))
def test_imports_resolve_to_modules_of_the_package(module):
    for line, target in imports(module):
        assert target in MODULES, f"{module}:{line} imports {target}, which is not a module"
