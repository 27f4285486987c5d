# pydrake's template classes find their defining module from the caller's frame, without inspect.stack().
"""The module of a pydrake template class, found from one frame.

``TemplateSystem.define`` (every ``LeafSystem_[T]`` of this library),
``TemplateClass`` and ``TemplateMethod`` record the module that defines them.
Without an explicit ``scope`` pydrake finds it with
``inspect.getmodule(inspect.stack()[frame][0])``: ``inspect.stack()`` builds
a ``FrameInfo`` with source lines for *every* frame of the call stack, then
keeps one frame of it.  :func:`module_from_frame` takes that same frame with
``sys._getframe`` and its module from ``sys.modules`` by the frame's
``__name__`` (``inspect.getmodule`` when the name is not a loaded module),
so the recorded module is the same.  Importing this module installs it in
pydrake's ``cpp_template`` and ``scalar_conversion``, before any of the
library's systems is defined.

Example:
    >>> import sys
    >>> module_from_frame(1) is sys.modules[__name__]   # the caller's module
    True
"""

from __future__ import annotations

import inspect
import sys

import pydrake.common.cpp_template as _cpp_template
import pydrake.systems.scalar_conversion as _scalar_conversion

__all__ = ["module_from_frame"]


def module_from_frame(frame: int = 2):
    """The module of the frame ``frame`` levels up the call stack.

    Args:
        frame: Counted as ``inspect.stack()`` counts (pydrake's
            ``_get_module_from_stack``): 0 is this function, 1 its caller, 2 the
            caller's caller (the module that defines a template).
    """
    target = sys._getframe(frame)
    module = sys.modules.get(target.f_globals.get("__name__"))
    if module is not None and getattr(module, "__dict__", None) is target.f_globals:
        return module
    return inspect.getmodule(target)


_cpp_template._get_module_from_stack = module_from_frame
_scalar_conversion._get_module_from_stack = module_from_frame
