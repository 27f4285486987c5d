"""Packages whose public names are imported from their modules on first use.

A package lists each public name beside the module that holds it and lets
:func:`lazy_exports` make its module-level ``__getattr__`` and ``__dir__``, so that
``import drake_manip`` (or a subpackage) imports only what a command uses.

Example::

    _HOMES = {"PDController": "pd", "UnitMassServo": "servo"}
    __getattr__, __dir__ = lazy_exports(__name__, _HOMES)
"""

from __future__ import annotations

import importlib
import sys

__all__ = ["lazy_exports"]


def lazy_exports(package: str, homes: dict):
    """The ``(__getattr__, __dir__)`` pair of a package whose names are imported on first use.

    Args:
        package: The package's ``__name__``.
        homes: Public name -> the module (relative to ``package``) that defines it.
    """

    def __getattr__(name):
        home = homes.get(name)
        if home is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f"{package}.{home}"), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__():
        return sorted(set(vars(sys.modules[package])) | set(homes))

    return __getattr__, __dir__
