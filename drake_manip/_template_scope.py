# pydrake's template classes: their defining module from one frame, and a real name and signature.
"""The module of a pydrake template class, found from one frame; each
system's name and signature for ``help`` and ``inspect.signature``.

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

pydrake names each instantiation ``X_𝓣float𝓤`` and gives it the constructor
``__init__(self, *args, **kwargs)``, which calls the class's ``_construct``.
:func:`describe_instantiation`, installed in ``TemplateSystem``, gives
``__init__`` and the class the signature of ``_construct`` without
``converter``, and the default instantiation (``X = X_[None]``) the name ``X``.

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

__all__ = ["construct_signature", "describe_instantiation", "module_from_frame"]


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


def construct_signature(cls) -> inspect.Signature:
    """The signature of ``cls._construct`` without ``self`` and ``converter``."""
    sig = inspect.signature(cls.__dict__["_construct"])
    params = [p for name, p in sig.parameters.items() if name not in ("self", "converter")]
    return sig.replace(parameters=params)


def describe_instantiation(template, param, cls) -> None:
    """Gives ``cls`` (``template[param]``) the signature of its ``_construct``.

    The default instantiation (the first parameter, ``template[None]``) is also
    named after the template without its trailing underscore.
    """
    sig = construct_signature(cls)
    self_param = inspect.Parameter("self", inspect.Parameter.POSITIONAL_OR_KEYWORD)
    init = cls.__init__
    init.__signature__ = sig.replace(parameters=[self_param, *sig.parameters.values()])
    init.__doc__ = cls.__dict__["_construct"].__doc__ or cls.__doc__
    init.__qualname__ = f"{template.name.rstrip('_')}.__init__"
    cls.__signature__ = sig
    if tuple(param) == tuple(template.param_list[0]) and template.name.rstrip("_"):
        cls.__name__ = cls.__qualname__ = template.name.rstrip("_")


_template_system_on_add = _scalar_conversion.TemplateSystem._on_add


def _on_add(self, param, cls, skip_rename):
    cls = _template_system_on_add(self, param, cls, skip_rename)
    describe_instantiation(self, param, cls)
    return cls


_scalar_conversion.TemplateSystem._on_add = _on_add
